//! regmap: regular maps from Conder's catalogue, turned into space models and printable solids.
//!
//! The pipeline (DESIGN.md §1), one module per stage, each a pure function of the previous one:
//! - [`catalog`]: every map by name, with its presentation over the reflections a, b, c;
//! - [`group`]: coset enumeration into the permutation group on flags, subgroups, cosets,
//!   fingerprints;
//! - [`regular`]: the facts a map's group gives (V, E, F, genus, Petrie length, duality);
//! - [`decorated`]: a closed mesh carrying a map (faces, colours, edge polylines, vertices);
//! - [`fabricate`]: print profiles, solids through Manifold, checks and exports.

pub mod catalog;
pub mod decorated;
pub mod fabricate;
pub mod group;
pub mod regular;
