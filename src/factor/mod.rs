//! Factorisation of a Coxeter-polygon surface by a subgroup H of its rotation group G⁺
//! (docs/design.md §4): the Fuchsian signature of H read off double cosets, fundamental regions (one
//! tile per right coset Hg, connected, hyperbolically convex), and the subgroups of G⁺ up to
//! conjugacy that the targets and matching need.

pub mod region;
pub mod subgroups;

pub use region::{
    Region, RegionDefect, RegionLimits, RegionSearch, check_region, regions, regions_where,
};
pub use subgroups::{SubgroupClass, SubgroupLimits, conjugate_by_word, subgroup_classes};

use crate::group::{Element, Partition, Subgroup};
use crate::surface::Surface;
use serde::Serialize;
use std::fmt;

/// An H-orbit of corner points with a non-trivial stabiliser: a cone point of the quotient.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ConePoint {
    /// Index of the polygon corner whose points this orbit holds.
    pub corner: usize,
    /// The corner's label, such as M, N, O or `Ma` for a chopped corner.
    pub label: String,
    /// m = |H ∩ g K⁺ g⁻¹|, a divisor of the corner's order.
    pub order: u32,
    /// A tile g whose corner of this type is a point of the orbit.
    pub tile: Element,
}

/// The Fuchsian signature (g_F; m₁ … m_n) of H acting on a surface.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Signature {
    /// g_F, the genus of the quotient surface (0 for every target).
    pub genus: i64,
    /// Cone orders, ascending.
    pub orders: Vec<u32>,
    /// The cone points in corner order (then by first tile), with their corners.
    pub cone_points: Vec<ConePoint>,
}

impl fmt::Display for Signature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let orders: Vec<String> = self.orders.iter().map(|m| m.to_string()).collect();
        if orders.is_empty() {
            write!(f, "({})", self.genus)
        } else {
            write!(f, "({}; {})", self.genus, orders.join(", "))
        }
    }
}

impl Signature {
    /// Riemann–Hurwitz: χ(surface) = |H|·(2 − 2g_F − Σ (1 − 1/m_i)), in integers (m_i divides |H|).
    pub fn satisfies_riemann_hurwitz(&self, chi: i64, h_order: usize) -> bool {
        let h = h_order as i64;
        let cones: i64 = self.orders.iter().map(|&m| h - h / m as i64).sum();
        chi == h * (2 - 2 * self.genus) - cones
    }
}

/// The signature of H ≤ G⁺: for each corner type X the H-orbits on its points (the double cosets
/// H g K_X); an orbit of |H|/m points has stabiliser order m. The genus comes from the quotient's
/// own Euler characteristic (orbits of points − orbits of edges + orbits of tiles), so
/// Riemann–Hurwitz stays an independent check.
pub fn signature(surface: &Surface, h: &Subgroup) -> Signature {
    let group = &surface.group;
    assert!(
        h.elements.iter().all(|&x| surface.parity(x) == 0),
        "H must lie in the rotation group G⁺"
    );
    let lefts: Vec<Vec<Element>> = h
        .generators
        .iter()
        .map(|&g| group.left_permutation(g))
        .collect();
    let h_order = h.order();
    let mut point_orbits = 0usize;
    let mut cone_points = Vec::new();
    for corner in 0..surface.polygon.corners.len() {
        let points = surface.corner_cosets(corner);
        let orbits = point_orbits_of(&points, &lefts);
        let sizes = orbits.sizes();
        point_orbits += orbits.classes;
        // first tile of each orbit, in tile order: a stable representative
        let mut first_tile = vec![u32::MAX; orbits.classes];
        for (tile, &point) in points.class_of.iter().enumerate() {
            let orbit = orbits.class_of[point as usize] as usize;
            if first_tile[orbit] == u32::MAX {
                first_tile[orbit] = tile as u32;
            }
        }
        for (orbit, &size) in sizes.iter().enumerate() {
            let m = h_order / size;
            if m > 1 {
                cone_points.push(ConePoint {
                    corner,
                    label: surface.polygon.corners[corner].label.clone(),
                    order: m as u32,
                    tile: first_tile[orbit],
                });
            }
        }
    }
    let tiles = surface.tiles();
    // H ≤ G⁺ fixes no tile and no side: tiles and sides fall into free orbits.
    let tile_orbits = tiles / h_order;
    let edge_orbits = surface.edges() / h_order;
    let quotient_chi = point_orbits as i64 - edge_orbits as i64 + tile_orbits as i64;
    let mut orders: Vec<u32> = cone_points.iter().map(|c| c.order).collect();
    orders.sort_unstable();
    Signature {
        genus: (2 - quotient_chi) / 2,
        orders,
        cone_points,
    }
}

/// Orbits of H (acting on the left) on the points of one corner type.
pub(crate) fn point_orbits_of(points: &Partition, lefts: &[Vec<Element>]) -> Partition {
    let mut representative = vec![u32::MAX; points.classes];
    for (tile, &point) in points.class_of.iter().enumerate() {
        if representative[point as usize] == u32::MAX {
            representative[point as usize] = tile as u32;
        }
    }
    let perms: Vec<Vec<Element>> = lefts
        .iter()
        .map(|left| {
            representative
                .iter()
                .map(|&t| points.class_of[left[t as usize] as usize])
                .collect()
        })
        .collect();
    Partition::orbits(points.classes, &perms)
}

/// The rotation group G⁺ of a surface: generated by s₀·sᵢ for the other generators sᵢ.
pub fn rotation_group(surface: &Surface) -> Subgroup {
    let group = &surface.group;
    let s0 = group.generator(0);
    let gens: Vec<Element> = (1..group.generators() as u8)
        .map(|s| group.right(s0, s))
        .collect();
    group.subgroup(&gens)
}

#[cfg(test)]
mod tests;
