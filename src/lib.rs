//! regmap: regular maps from Conder's catalogue, turned into space models and printable solids.
//!
//! The pipeline (DESIGN.md §1), one module per stage, each a pure function of the previous one:
//! - [`catalog`]: every map by name, with its presentation over the reflections a, b, c;
//! - [`group`]: coset enumeration into the permutation group on flags, subgroups, cosets,
//!   fingerprints;
//! - [`regular`]: the facts a map's group gives (V, E, F, genus, Petrie length, duality);
//! - [`embed`]: genus-0 and genus-1 maps on the sphere and a torus of revolution;
//! - [`target_mesh`]: doubled, chopped base maps as closed 3D meshes (the target surfaces);
//! - [`verify`]: proof from a space-model file alone that it carries the named map.

pub mod align;
pub mod catalog;
pub mod embed;
pub mod group;
pub mod regular;
pub mod target_mesh;
pub mod verify;
