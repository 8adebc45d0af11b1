//! regmap: regular maps from Conder's catalogue, turned into space models and printable solids.
//!
//! The pipeline (DESIGN.md §1), one module per stage, each a pure function of the previous one:
//! - [`catalog`]: every map by name, with its presentation over the reflections a, b, c;
//! - [`group`]: coset enumeration into the permutation group on flags, subgroups, cosets,
//!   fingerprints;
//! - [`regular`]: the facts a map's group gives (V, E, F, genus, Petrie length, duality);
//! - [`geometry`]: isometries of the disk, sphere and plane, the fundamental triangle, point
//!   location;
//! - [`plane`]: plane models (one triangle per flag, side pairings) and their pictures;
//! - [`colouring`]: face colourings by cosets of a subgroup over the face stabiliser.

pub mod catalog;
pub mod colouring;
pub mod geometry;
pub mod group;
pub mod plane;
pub mod regular;
