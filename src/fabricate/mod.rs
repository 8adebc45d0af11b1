//! Fabrication (DESIGN.md §10): from a decorated surface and a print profile to checked solids
//! in millimetres and the files a slicer reads.

pub mod bodies;
pub mod export;
pub mod import;
pub mod inspect;
pub mod manifold;
pub mod mesh;
pub mod package;
pub mod profile;
pub mod render;
pub mod report;
