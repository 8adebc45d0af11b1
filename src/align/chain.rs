//! A target region read as a chain polygon: its boundary walked counter-clockwise, the cone
//! points on it, and the rotations h₁ … h_n about them with h₁⋯h_n = 1 — the cone vector the
//! alignment search places in a map's plane.
//!
//! A chain polygon has its cone vertices in the order B₁ B₂ … B_n B′_{n−1} … B′₂, where B₁ and B_n
//! appear once and B′_k = (h₁⋯h_{k−1})·B_k. (The region {I, b} of the tetrus is the hexagon
//! V3 V4 V1 V2 bV1 bV4 of docs/design.md §8.)

use super::search::ConeVector;
use crate::group::{Element, Partition, Subgroup, Word};
use crate::surface::Surface;
use std::cell::Cell;
use thiserror::Error;

/// Why a region could not be read as a chain polygon (docs/design.md §8).
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum ChainError {
    /// The region's boundary is not a single cycle of tile sides, so the region is not a disk.
    #[error("the region's boundary is not one cycle of tile sides")]
    NotADisk,
    /// The region is a disk, but its cone points do not run B₁ … B_n B′_(n−1) … B′₂ around it.
    #[error("the region's cone points do not form a chain polygon B₁ … B_n B′_(n−1) … B′₂")]
    NotAChain,
}

/// A corner of the region's boundary: the point at corner `corner` of `tile`.
#[derive(Clone, Debug)]
pub struct BoundaryVertex {
    /// The boundary tile on whose corner the point lies.
    pub tile: Element,
    /// The corner of `tile` (an index into the polygon's corners) at which the point lies.
    pub corner: usize,
    /// Order of the point's stabiliser in H (1: no cone point).
    pub cone_order: u32,
    /// The H-orbit of the point (equal for the copies B_k and B′_k).
    pub orbit: (usize, u32),
    /// The tiles of the region around the point.
    pub tiles_inside: usize,
}

/// The boundary of a region, counter-clockwise: side `sides[i]` (tile, side index) runs from
/// vertex i − 1 to vertex i.
#[derive(Clone, Debug)]
pub struct Boundary {
    /// The boundary sides in counter-clockwise order, each as (tile, side index).
    pub sides: Vec<(Element, usize)>,
    /// The boundary's corners; vertex i is the end of side i.
    pub vertices: Vec<BoundaryVertex>,
}

/// A region as a chain: the boundary, which boundary vertices are the cone points in chain order
/// (B₁ … B_n B′_(n−1) … B′₂), and the rotations h_k with their orders.
#[derive(Clone, Debug)]
pub struct Chain {
    /// The region's boundary, counter-clockwise.
    pub boundary: Boundary,
    /// Indices into `boundary.vertices` of the cone points, in chain order B₁ … B_n B′_(n−1) … B′₂.
    pub cone_vertices: Vec<usize>,
    /// The rotations h_k ∈ H about B₁ … B_n, as group elements (their product is the identity).
    pub rotations: Vec<Element>,
    /// The order m_k of each rotation h_k: the cone order of B_k.
    pub orders: Vec<u32>,
}

impl Chain {
    /// The chain's cone vector h₁ … h_n on `surface`'s group, as the alignment search takes it.
    pub fn cone_vector<'a>(&self, surface: &'a Surface) -> ConeVector<'a> {
        ConeVector {
            group: &surface.group,
            rotations: self.rotations.clone(),
            orders: self.orders.clone(),
        }
    }
}

fn parity(surface: &Surface, t: Element) -> bool {
    surface.group.length(t) % 2 == 1
}

/// Reads a region as a chain polygon, trying every starting cone vertex.
pub fn chain(surface: &Surface, h: &Subgroup, region: &[Element]) -> Result<Chain, ChainError> {
    Regions::new(surface, h).chain(region)
}

/// Reads many regions of one surface and subgroup H: the points of each corner type (cosets
/// t<u, v>) and their H-orbits are partitions of the whole group, found once here rather than
/// for each of the thousands of regions an enumeration reads.
pub struct Regions<'a> {
    surface: &'a Surface,
    h: &'a Subgroup,
    points: Vec<Partition>,
    orbits: Vec<Partition>,
    /// Per corner type, the cone order of each H-orbit of points, found when first met (0: not
    /// yet): the stabiliser's order is the same all along an orbit.
    cone_orders: Vec<Vec<Cell<u32>>>,
}

impl<'a> Regions<'a> {
    /// Finds the corner points of `surface` and their H-orbits, once for all regions to be read.
    pub fn new(surface: &'a Surface, h: &'a Subgroup) -> Regions<'a> {
        let group = &surface.group;
        let points = surface
            .polygon
            .corners
            .iter()
            .map(|c| group.generator_cosets(&[c.u, c.v]))
            .collect();
        let orbits = point_orbits(surface, h);
        let cone_orders = orbits
            .iter()
            .map(|o| vec![Cell::new(0); o.classes])
            .collect();
        Regions {
            surface,
            h,
            points,
            orbits,
            cone_orders,
        }
    }

    /// The cone order of the point at corner c of tile t (see [`cone_order`]).
    pub(super) fn cone_order(&self, t: Element, c: usize) -> u32 {
        let known = &self.cone_orders[c][self.orbits[c].class_of[t as usize] as usize];
        if known.get() == 0 {
            known.set(cone_order(self.surface, self.h, t, c));
        }
        known.get()
    }

    /// For each corner type, the H-orbits of its points.
    pub fn point_orbits(&self) -> &[Partition] {
        &self.orbits
    }

    /// Walks the boundary of a region (a disk of tiles) with the region on the left.
    pub fn boundary(&self, region: &[Element]) -> Result<Boundary, ChainError> {
        let (surface, orbits) = (self.surface, &self.orbits);
        let group = &surface.group;
        let sides = &surface.polygon.sides;
        let corners = &surface.polygon.corners;
        let l = sides.len();
        let mut inside = vec![false; group.order()];
        for &t in region {
            inside[t as usize] = true;
        }
        let boundary_sides: Vec<(Element, usize)> = region
            .iter()
            .flat_map(|&t| (0..l).map(move |i| (t, i)))
            .filter(|&(t, i)| !inside[group.right(t, sides[i]) as usize])
            .collect();
        let Some(&first) = boundary_sides.first() else {
            return Err(ChainError::NotADisk);
        };
        let mut walk = Vec::new();
        let mut vertices = Vec::new();
        let (mut t, mut i) = first;
        loop {
            walk.push((t, i));
            // Counter-clockwise, side i of an even tile runs from corner i − 1 to corner i.
            let c = if parity(surface, t) {
                (i + l - 1) % l
            } else {
                i
            };
            let mut tiles_inside = 1;
            let mut side = i;
            let mut tile = t;
            loop {
                // Cross the other side of corner c while the next tile is in the region.
                let other = if side == c { (c + 1) % l } else { c };
                let next = group.right(tile, sides[other]);
                if !inside[next as usize] {
                    side = other;
                    break;
                }
                tile = next;
                side = other;
                tiles_inside += 1;
                if tiles_inside > 2 * corners[c].order as usize {
                    return Err(ChainError::NotADisk);
                }
            }
            vertices.push(BoundaryVertex {
                tile: t,
                corner: c,
                cone_order: self.cone_order(t, c),
                orbit: (c, orbits[c].class_of[t as usize]),
                tiles_inside,
            });
            (t, i) = (tile, side);
            if (t, i) == first {
                break;
            }
            if walk.len() > boundary_sides.len() {
                return Err(ChainError::NotADisk);
            }
        }
        if walk.len() != boundary_sides.len() {
            return Err(ChainError::NotADisk);
        }
        // A closed disk meets each point of its boundary once; a region whose two boundary corners
        // are one point of the surface is pinched there, and its polygon cannot be laid out.
        let points = &self.points;
        let mut met = std::collections::HashSet::new();
        for v in &vertices {
            if !met.insert((v.corner, points[v.corner].class_of[v.tile as usize])) {
                return Err(ChainError::NotADisk);
            }
        }
        Ok(Boundary {
            sides: walk,
            vertices,
        })
    }

    /// Reads a region as a chain polygon, trying every starting cone vertex.
    pub fn chain(&self, region: &[Element]) -> Result<Chain, ChainError> {
        let surface = self.surface;
        let boundary = self.boundary(region)?;
        let cones: Vec<usize> = (0..boundary.vertices.len())
            .filter(|&i| boundary.vertices[i].cone_order > 1)
            .collect();
        let count = cones.len();
        if count < 2 || !count.is_multiple_of(2) {
            return Err(ChainError::NotAChain);
        }
        let n = count / 2 + 1;
        let group = &surface.group;
        let vertex = |j: usize| &boundary.vertices[cones[j % count]];
        for start in 0..count {
            let at = |k: usize| vertex(start + k);
            // B_1 = at(0), B_k = at(k − 1), B_n = at(n − 1), B′_k = at(2n − 1 − k).
            let mirrored = (2..n).all(|k| at(k - 1).orbit == at(2 * n - 1 - k).orbit);
            let singles = [0, n - 1].iter().all(|&k| {
                (0..count)
                    .filter(|&j| vertex(j).orbit == at(k).orbit)
                    .count()
                    == 1
            });
            if !mirrored || !singles {
                continue;
            }
            let orders: Vec<u32> = (0..n).map(|k| at(k).cone_order).collect();
            let rotations: Vec<Element> = (0..n)
                .map(|k| rotation(surface, at(k).tile, at(k).corner, orders[k]))
                .collect();
            let product = rotations.iter().fold(0, |x, &y| group.mul(x, y));
            if product != 0 {
                continue;
            }
            // B′_k is the image of B_k under h₁⋯h_{k−1}: the same point of the surface.
            let mut prefix = 0;
            let mut images_agree = true;
            for k in 2..n {
                prefix = group.mul(prefix, rotations[k - 2]);
                let (b, b_primed) = (at(k - 1), at(2 * n - 1 - k));
                let moved = group.mul(prefix, b.tile);
                let points = &self.points[b.corner];
                if b_primed.corner != b.corner
                    || points.class_of[moved as usize] != points.class_of[b_primed.tile as usize]
                {
                    images_agree = false;
                    break;
                }
            }
            if images_agree {
                return Ok(Chain {
                    cone_vertices: (0..count).map(|j| cones[(start + j) % count]).collect(),
                    boundary,
                    rotations,
                    orders,
                });
            }
        }
        Err(ChainError::NotAChain)
    }
}

/// For each corner type, the H-orbits of its points: double cosets H t <u, v>.
fn point_orbits(surface: &Surface, h: &Subgroup) -> Vec<Partition> {
    let group = &surface.group;
    surface
        .polygon
        .corners
        .iter()
        .map(|c| {
            let k = group.subgroup(&[group.generator(c.u), group.generator(c.v)]);
            group.double_cosets(h, &k)
        })
        .collect()
}

/// m = #{i < k : t (uv)^i t⁻¹ ∈ H} for the point at corner c of tile t.
pub(super) fn cone_order(surface: &Surface, h: &Subgroup, t: Element, c: usize) -> u32 {
    let corner = &surface.polygon.corners[c];
    let group = &surface.group;
    let tw = group.word(t);
    (0..corner.order as usize)
        .filter(|&i| {
            let w = tw
                .then(&Word::dihedral(corner.u, corner.v, i))
                .then(&tw.inverse());
            h.contains(group.eval(&w))
        })
        .count() as u32
}

/// The counter-clockwise rotation by 2π/m about the point at corner c of tile t.
fn rotation(surface: &Surface, t: Element, c: usize, m: u32) -> Element {
    let corner = &surface.polygon.corners[c];
    let group = &surface.group;
    let j = (corner.order / m) as usize;
    // (uv) turns counter-clockwise in an even tile; a reflected tile turns it the other way.
    let turn = if parity(surface, t) {
        Word::dihedral(corner.v, corner.u, j)
    } else {
        Word::dihedral(corner.u, corner.v, j)
    };
    let tw = group.word(t);
    group.eval(&tw.then(&turn).then(&tw.inverse()))
}

/// A cone vector read off any region, chain or not: one boundary copy of each cone point, in
/// counter-clockwise boundary order from boundary cone vertex `start`, with the rotations about
/// those copies. Arcs from a point inside the region to the chosen copies are disjoint and leave
/// it in that order, so they form a standard generating system of the quotient orbifold and
/// h₁⋯h_n = 1 (checked). Braid moves relate the vectors of different choices.
pub fn star_vector(
    surface: &Surface,
    h: &Subgroup,
    boundary: &Boundary,
    start: usize,
) -> Option<(Vec<Element>, Vec<u32>)> {
    let copies = star_copies(boundary, start);
    if copies.is_empty() {
        return None;
    }
    let group = &surface.group;
    let orders: Vec<u32> = copies
        .iter()
        .map(|&i| boundary.vertices[i].cone_order)
        .collect();
    let rotations: Vec<Element> = copies
        .iter()
        .map(|&i| {
            let v = &boundary.vertices[i];
            rotation(surface, v.tile, v.corner, v.cone_order)
        })
        .collect();
    let product = rotations.iter().fold(0, |x, &y| group.mul(x, y));
    let generated = group.subgroup(&rotations).order() == h.order();
    (product == 0 && generated).then_some((rotations, orders))
}

/// The boundary vertices [`star_vector`] turns about: the first copy of each cone point in
/// counter-clockwise boundary order from boundary cone vertex `start`.
pub fn star_copies(boundary: &Boundary, start: usize) -> Vec<usize> {
    let cones: Vec<usize> = (0..boundary.vertices.len())
        .filter(|&i| boundary.vertices[i].cone_order > 1)
        .collect();
    let mut seen = Vec::new();
    let mut copies = Vec::new();
    for j in 0..cones.len() {
        let i = cones[(start + j) % cones.len()];
        let v = &boundary.vertices[i];
        if !seen.contains(&v.orbit) {
            seen.push(v.orbit);
            copies.push(i);
        }
    }
    copies
}
