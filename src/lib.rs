//! regmap: regular maps from Conder's catalogue, turned into space models and printable solids.
//!
//! The pipeline (DESIGN.md §1), one module per stage, each a pure function of the previous one:
//! - [`catalog`]: every map by name, with its presentation over the reflections a, b, c;
//! - [`group`]: coset enumeration into the permutation group on flags, subgroups, cosets,
//!   fingerprints;
//! - [`regular`]: the facts a map's group gives (V, E, F, genus, Petrie length, duality);
//! - [`surface`]: the Coxeter-polygon model shared by maps and target surfaces;
//! - [`factor`]: subgroups of G⁺ up to conjugacy, Fuchsian signatures, fundamental regions;
//! - [`target`]: target surfaces built by doubling and chopping genus-0 and genus-1 maps.

pub mod catalog;
pub mod factor;
pub mod group;
pub mod regular;
pub mod surface;
pub mod target;
