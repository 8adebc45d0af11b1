//! Fabrication (docs/design.md §10): from a decorated surface and a print profile to checked solids
//! in millimetres and the files a slicer reads.
//!
//! - [`profile`]: `profiles/*.toml`, range-checked;
//! - [`manifold`]: Manifold's booleans, on its pure-Rust port or (feature `manifold-c`) its C
//!   API, the crate's only `unsafe` code;
//! - [`bodies`]: frame (tubes and balls), face tiles minus the frame, core, and their union
//!   with each triangle's body through Manifold's original IDs;
//! - [`drain`]: escape holes into sealed cavities, for processes that cannot print those;
//! - [`report`]: the checks of [`crate::mesh`] and [`crate::clearance`] (watertight,
//!   2-manifold, oriented, genus, self-intersections, wall thickness) as numbers per body;
//! - [`export`], [`render`], [`package`]: STL, OBJ + MTL, 3MF, GLB, preview.png and the
//!   reports, written into `DIR/NAME/` through a temporary folder;
//! - [`import`]: reading STL, OBJ, 3MF and GLB back, for `regmap check` and the tests.

pub mod bodies;
pub mod drain;
pub mod export;
pub mod import;
pub mod manifold;
pub mod package;
pub mod profile;
pub mod render;
pub mod report;
