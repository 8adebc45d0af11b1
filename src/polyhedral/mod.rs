//! Polyhedral realizations of triangle maps {3,q} (issue #29): the map's faces as flat triangles
//! in space, straight edges, and no two faces meeting except in a common side or corner.
//!
//! - [`complex`]: the map's faces as vertex triples from its flag group, and whether they form a
//!   simplicial complex (without which no realization exists);
//! - [`exact`]: exact contact tests for pairs of triangles with f64 corners (adaptive-precision
//!   orientation determinants);
//! - [`check`]: the exact check of a whole polyhedron, with a BVH broad phase;
//! - [`functional`]: the intersection segment functional (how long the segment two crossing
//!   triangles share), which guides the search;
//! - [`certificate`]: a polyhedron on an integer grid with the reasons every pair is proper, its
//!   files, and its check from the file alone against the map;
//! - [`search`]: from a space model's map vertices, straightened, to a polyhedron without
//!   crossings by seeded random moves;
//! - [`symmetry`]: a map automorphism the space model carries as a rotation, a start made
//!   exactly symmetric under it, and moves of whole orbits that keep it;
//! - [`print`]: a certificate's polyhedron as a decorated surface (flat faces numbered by
//!   face coset and coloured as other prints, straight edges) and its print through the fabrication.
//!
//! See docs/polyhedral.md.

pub mod certificate;
pub mod check;
pub mod complex;
pub mod exact;
pub mod functional;
pub mod print;
pub mod search;
pub mod symmetry;

pub use check::{Contact, Improper, PairCheck, Polyhedron};
pub use complex::{Complex, NotSimplicial, NotTriangular, TriangleMap};

use crate::catalog::MapRef;
use crate::group::EnumerationError;
use crate::regular::RegularMap;
use thiserror::Error;

/// Why a map's complex could not be had.
#[derive(Debug, Error)]
pub enum PolyhedralError {
    /// A chiral map: its faces are read off a flag group, which a chiral map lacks.
    #[error("{0} is chiral: polyhedral realizations are built for reflexible maps only")]
    Chiral(String),
    /// The map's group could not be enumerated.
    #[error(transparent)]
    Enumeration(#[from] EnumerationError),
    /// The faces are not triangles.
    #[error("{map}: {reason}")]
    NotTriangular {
        /// The map's name.
        map: String,
        /// Why.
        reason: NotTriangular,
    },
    /// The map is no simplicial complex, so no polyhedron realizes it.
    #[error("{map} is not a simplicial complex, so it has no polyhedral realization: {reason}")]
    NotSimplicial {
        /// The map's name.
        map: String,
        /// The structural reason.
        reason: NotSimplicial,
    },
}

/// The simplicial complex of a reflexible triangle map, or why it has none.
pub fn map_complex(map: MapRef) -> Result<Complex, PolyhedralError> {
    let name = map.name();
    if map.is_chiral() {
        return Err(PolyhedralError::Chiral(name));
    }
    let regular = RegularMap::build(map)?;
    let triangles = TriangleMap::of(&regular).map_err(|reason| PolyhedralError::NotTriangular {
        map: name.clone(),
        reason,
    })?;
    triangles
        .simplicial()
        .map_err(|reason| PolyhedralError::NotSimplicial { map: name, reason })
}
