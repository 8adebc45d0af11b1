//! regmap: regular maps from Conder's catalogue, turned into space models and printable solids.
//!
//! The pipeline (docs/design.md §1), one module per stage, each a pure function of the previous one:
//! - [`catalog`]: every map by name, with its presentation over the reflections a, b, c;
//! - [`group`]: coset enumeration into the permutation group on flags, subgroups, cosets,
//!   fingerprints;
//! - [`regular`]: the facts a map's group gives (V, E, F, genus, Petrie length, duality);
//! - [`chiral`]: chiral maps as their rotation groups on darts, and their chirality;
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
//! - [`tiles`]: a map's triangles (flags, or a chiral map's darts) and its rotations acting on
//!   them, as alignment and mapping see every map;
//! - [`align`]: target regions placed in a map's hyperbolic plane, proven by an isomorphism;
//! - [`mapping`]: the aligned target mesh cut along the map and copied to every face;
//! - [`verify`]: proof from a space-model file alone that it carries the named map (a chiral
//!   map: in its hand, and chiral);
//! - [`mesh`]: indexed triangle meshes and their checks (closed, oriented, genus,
//!   self-intersections), shared by the target meshes, the decorated surface and the solids;
//! - [`decorated`]: a closed mesh carrying a map (faces, colours, edge polylines, vertices);
//! - [`clearance`]: how close a decorated surface's edges and faces come at print scale;
//! - [`fabricate`]: print profiles, solids through Manifold, checks and exports;
//! - [`polyhedral`]: triangle maps as polyhedra with flat faces, checked with exact predicates;
//! - [`selection`]: which of a map's space models is printed, and in which style: layouts
//!   ranked by clearance, tried in turn, painted when no frame fits;
//! - [`gallery`]: the static web site of every model (index, pages, WebGL viewer);
//! - [`tolerance`]: every tolerance, each with why it has its size.
//!
//! # Example
//!
//! A map from the catalogue, its space model, and a proof from the written file alone:
//!
//! ```rust
//! use regmap::catalog::Catalogue;
//! use regmap::mapping::model::{ModelOptions, build_on_target};
//! use regmap::regular::RegularMap;
//! use regmap::verify::{ExpectedMap, obj, verify};
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     // Klein's quartic from Conder's list, its flag group enumerated.
//!     let map = Catalogue::shipped().find("R3.1")?;
//!     let klein = RegularMap::build(map)?;
//!     let facts = klein.facts();
//!     assert_eq!((facts.genus, facts.flags), (3, 336));
//!     assert_eq!((facts.vertices, facts.edges, facts.faces), (24, 84, 56));
//!
//!     // Its space model on the tetrus: aligned, mapped, and verified before it is returned.
//!     let built = build_on_target(map, "tetrahedron+d/M/24a", ModelOptions::default())?;
//!
//!     // Proved again from the OBJ text alone, as `regmap verify` does.
//!     let cells = &built.model.cells;
//!     let text = obj::write(&built.model.positions, cells, &|f| format!("face{f}"), None);
//!     let surface = obj::parse(&text, "R3.1.obj")?;
//!     let proof = verify(&surface.cells, &ExpectedMap::of(&klein));
//!     assert!(proof.is_proof(), "{:?}", proof.problems);
//!     assert_eq!((proof.vertices, proof.edges, proof.faces), (24, 84, 56));
//!     println!("{} on {}: {} triangles", facts.name, built.target.id, cells.triangles.len());
//!     Ok(())
//! }
//! ```

#![warn(missing_docs)]

pub mod align;
pub mod allowance;
pub mod catalog;
pub mod chiral;
pub mod clearance;
pub mod colouring;
pub mod decorated;
pub mod embed;
pub mod fabricate;
pub mod factor;
pub mod gallery;
pub mod geometry;
pub mod group;
pub mod mapping;
pub mod mesh;
pub mod plane;
pub mod polyhedral;
pub mod regular;
pub mod selection;
pub mod surface;
pub mod target;
pub mod target_mesh;
pub mod tiles;
pub mod tolerance;
pub mod verify;
