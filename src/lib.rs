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
//! - [`colouring`]: face colourings by cosets of a subgroup over the face stabiliser;
//! - [`surface`]: the Coxeter-polygon model shared by maps and target surfaces;
//! - [`factor`]: subgroups of G⁺ up to conjugacy, Fuchsian signatures, fundamental regions;
//! - [`target`]: target surfaces built by doubling and chopping genus-0 and genus-1 maps;
//! - [`embed`]: genus-0 and genus-1 maps on the sphere and a torus of revolution;
//! - [`target_mesh`]: doubled, chopped base maps as closed 3D meshes (the target surfaces);
//! - [`allowance`]: the deadline or work units a long search may still spend;
//! - [`align`]: target regions placed in a map's hyperbolic plane, proven by an isomorphism;
//! - [`mapping`]: the aligned target mesh cut along the map and copied to every face;
//! - [`verify`]: proof from a space-model file alone that it carries the named map;
//! - [`decorated`]: a closed mesh carrying a map (faces, colours, edge polylines, vertices);
//! - [`fabricate`]: print profiles, solids through Manifold, checks and exports;
//! - [`gallery`]: the static web site of every model (index, pages, WebGL viewer).

pub mod align;
pub mod allowance;
pub mod catalog;
pub mod colouring;
pub mod decorated;
pub mod embed;
pub mod fabricate;
pub mod factor;
pub mod gallery;
pub mod geometry;
pub mod group;
pub mod mapping;
pub mod plane;
pub mod regular;
pub mod surface;
pub mod target;
pub mod target_mesh;
pub mod verify;
