//! The integration tests, one module per part of the product, in one test binary. Each binary
//! links the whole library and its dependencies, so one binary instead of twenty saves most of
//! the test build's time (docs/benchmarks.md, "CI time"). Run one part with
//! `cargo test --release --test it -- gallery::` (a module path filter).

mod common;

mod align;
mod architecture;
mod build_cli;
mod catalogue;
mod check_cli;
mod chiral;
mod chiral_models;
mod cli;
mod exports;
mod fabricate;
mod gallery;
mod model;
mod plane;
mod polyhedral;
mod polyhedral_symmetry;
mod print_size;
mod search;
mod target_meshes;
mod targets;
mod verify;
