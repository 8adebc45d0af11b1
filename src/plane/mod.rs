//! Plane models (docs/design.md §5): one triangle of the tiling of the disk, sphere or plane for every
//! flag of a map, chosen by a walk from the identity that always takes the candidate triangle
//! nearest the origin, so the region is compact, connected and close to a Dirichlet domain; and the
//! side pairings that glue its boundary into the surface. The flags are given through [`Flags`]:
//! a reflexible map's flag group, or a chiral map's triangles, two per dart
//! ([`crate::chiral::ChiralTriangles`]), on which the rotation group acts with two orbits.

pub mod png;
pub mod svg;
#[cfg(test)]
mod tests;

use crate::geometry::{Complex, Geometry, Isometry, Triangle, locate};
use crate::group::{Element, Gen, Group, Partition, Word};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use thiserror::Error;

/// Why a group has no plane model.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum PlaneError {
    /// The corner stabilisers are not the dihedral groups of orders 2p, 2q and 4 (or a
    /// generator is trivial): the group is no faithful (p, q, 2) triangle group quotient.
    #[error(
        "the group is not a (p, q, 2) triangle group quotient with faithful corners \
         (face stabiliser {face}, vertex stabiliser {vertex}, edge stabiliser {edge}): \
         a chiral entry's collapsed group has no plane model"
    )]
    Degenerate {
        /// The order of the face stabiliser <a, b> (2p when the corners are faithful).
        face: usize,
        /// The order of the vertex stabiliser <b, c> (2q when faithful).
        vertex: usize,
        /// The order of the edge stabiliser <c, a> (4 when faithful).
        edge: usize,
    },
}

/// The flags of a map as the plane model draws them: the triangles of its barycentric
/// subdivision, flag 0 the base triangle, each with a neighbour across its sides a, b and c.
pub trait Flags {
    /// Number of flags (4E).
    fn flag_count(&self) -> usize;
    /// The flag across side s (0 = a, 1 = b, 2 = c) of a flag.
    fn neighbour(&self, flag: Element, side: Gen) -> Element;
    /// 0 for a flag a rotation carries the base flag onto, 1 for a reflected one.
    fn parity(&self, flag: Element) -> u32;
    /// The flag a word of reflections reaches from the base flag.
    fn walk_from_base(&self, word: &Word) -> Element {
        word.0.iter().fold(0, |f, &s| self.neighbour(f, s))
    }
}

impl Flags for Group {
    fn flag_count(&self) -> usize {
        self.order()
    }

    fn neighbour(&self, flag: Element, side: Gen) -> Element {
        self.right(flag, side)
    }

    fn parity(&self, flag: Element) -> u32 {
        self.length(flag) % 2
    }

    fn walk_from_base(&self, word: &Word) -> Element {
        self.eval(word)
    }
}

/// One triangle of the model: the flag it stands for and where it lies.
#[derive(Clone, Debug)]
pub struct Tile {
    /// The flag the triangle stands for.
    pub flag: Element,
    /// The isometry taking the fundamental triangle onto this one: T_{g·s} = T_g ∘ σ_s.
    pub transform: Isometry,
    /// The tile this one was reached from, and across which of its sides.
    pub parent: Option<(usize, Gen)>,
    /// Images of M, N, O.
    pub corners: [Complex; 3],
    /// Image of the fundamental triangle's centre.
    pub centre: Complex,
}

/// A boundary side of the model: side s of flag g meets flag g·s, whose tile lies elsewhere.
#[derive(Clone, Debug)]
pub struct Pairing {
    /// The flag whose tile has the boundary side.
    pub flag: Element,
    /// The side's type: the generator a, b or c it is the mirror of.
    pub side: Gen,
    /// The flag g·s across the side, whose tile lies elsewhere in the model.
    pub partner: Element,
    /// Orientation-preserving, takes side s of g's tile onto side s of the partner's tile (corner
    /// to corner of the same type) and g's outer neighbour onto the partner's tile. Its entries
    /// grow like e^{L/2} with the translation length L, so near the disk's boundary prefer
    /// [`Pairing::apply`] for points.
    pub isometry: Isometry,
    /// T_g ∘ σ_s, the outer neighbour's transform: `isometry` = T_{g·s} ∘ (T_g ∘ σ_s)⁻¹.
    pub outside: Isometry,
}

impl Pairing {
    /// The image of a point near the side, applied through the base triangle: a long
    /// translation's matrix has large entries and loses digits near the disk's boundary, while
    /// both factors here are well conditioned near their tiles.
    pub fn apply(&self, model: &PlaneModel, z: Complex) -> Complex {
        let there = model.tile(self.partner).transform;
        there.apply(self.outside.inverse().apply(z))
    }
}

/// A plane model of a map: one triangle of the tiling for every flag, and the side pairings
/// that glue its boundary into the surface (docs/design.md §5).
#[derive(Clone, Debug)]
pub struct PlaneModel {
    /// The model plane: Poincaré disk, sphere chart or Euclidean plane.
    pub geometry: Geometry,
    /// The map's fundamental triangle MNO.
    pub triangle: Triangle,
    /// In the order of the walk; `tiles[0]` is the identity's, the fundamental triangle.
    pub tiles: Vec<Tile>,
    /// Index into `tiles` of each flag's tile.
    pub tile_of_flag: Vec<u32>,
    /// Every boundary side, once from each side (so g's side s and g·s's side s both appear).
    pub pairings: Vec<Pairing>,
    /// For each flag and side type: index into `pairings`, or `u32::MAX` for an inner side.
    pairing_of_side: Vec<[u32; 3]>,
}

/// Tiles whose neighbour across a side agrees with the model's within this tolerance share
/// that side (relative to the size of the isometry's matrix).
const SAME_TILE: f64 = crate::tolerance::SAME_ISOMETRY;

impl PlaneModel {
    /// The plane model of a map's flags (a flag group with generators a, b, c, or a chiral map's
    /// triangles).
    pub fn build<F: Flags + ?Sized>(group: &F) -> Result<PlaneModel, PlaneError> {
        let (p, q) = flag_corner_orders(group)?;
        let triangle = Triangle::new(p, q);
        let geometry = triangle.geometry;
        let reflections = [0, 1, 2].map(|s| triangle.reflection(s));
        let n = group.flag_count();
        let mut tiles: Vec<Tile> = Vec::with_capacity(n);
        let mut tile_of_flag = vec![u32::MAX; n];
        // Candidates by distance of their centre from the origin (the chart radius is monotone in
        // it); the sequence number breaks ties in the order candidates appear.
        let mut heap: BinaryHeap<Reverse<(u64, u64, Element)>> = BinaryHeap::new();
        let mut candidates: Vec<(Isometry, Option<(usize, Gen)>)> = Vec::new();
        let identity = Isometry::identity(geometry);
        candidates.push((identity, None));
        heap.push(Reverse((0, 0, 0)));
        while let Some(Reverse((_, seq, flag))) = heap.pop() {
            if tile_of_flag[flag as usize] != u32::MAX {
                continue;
            }
            let (transform, parent) = candidates[seq as usize];
            let index = tiles.len();
            tile_of_flag[flag as usize] = index as u32;
            tiles.push(Tile {
                flag,
                transform,
                parent,
                corners: triangle.corners().map(|z| transform.apply(z)),
                centre: transform.apply(triangle.centre),
            });
            for s in 0..3u8 {
                let next = group.neighbour(flag, s);
                if tile_of_flag[next as usize] != u32::MAX {
                    continue;
                }
                let t = transform.compose(&reflections[s as usize]);
                let radius = t.apply(triangle.centre).abs();
                heap.push(Reverse((radius.to_bits(), candidates.len() as u64, next)));
                candidates.push((t, Some((index, s))));
            }
        }
        let mut model = PlaneModel {
            geometry,
            triangle,
            tiles,
            tile_of_flag,
            pairings: Vec::new(),
            pairing_of_side: vec![[u32::MAX; 3]; n],
        };
        model.find_pairings(group, &reflections);
        Ok(model)
    }

    fn find_pairings<F: Flags + ?Sized>(&mut self, group: &F, reflections: &[Isometry; 3]) {
        for i in 0..self.tiles.len() {
            let flag = self.tiles[i].flag;
            for s in 0..3u8 {
                let partner = group.neighbour(flag, s);
                let outside = self.tiles[i].transform.compose(&reflections[s as usize]);
                let there = self.tile(partner).transform;
                if outside.approx_eq(&there, SAME_TILE) {
                    continue;
                }
                self.pairing_of_side[flag as usize][s as usize] = self.pairings.len() as u32;
                self.pairings.push(Pairing {
                    flag,
                    side: s,
                    partner,
                    isometry: there.compose(&outside.inverse()),
                    outside,
                });
            }
        }
    }

    /// Sides of each face.
    pub fn p(&self) -> u32 {
        self.triangle.p
    }

    /// Faces at each vertex.
    pub fn q(&self) -> u32 {
        self.triangle.q
    }

    /// The tile of a flag.
    pub fn tile(&self, flag: Element) -> &Tile {
        &self.tiles[self.tile_of_flag[flag as usize] as usize]
    }

    /// The pairing on side s of flag g, if that side is on the boundary of the model.
    pub fn pairing(&self, flag: Element, side: Gen) -> Option<&Pairing> {
        let k = self.pairing_of_side[flag as usize][side as usize];
        (k != u32::MAX).then(|| &self.pairings[k as usize])
    }

    /// The two ends of side s of a tile (see [`Triangle::side_corners`]).
    pub fn side_ends(&self, flag: Element, side: Gen) -> [Complex; 2] {
        let corners = self.tile(flag).corners;
        Triangle::side_corners(side).map(|i| corners[i])
    }

    /// The flag whose triangle of the tiling holds a point (by point location, so also for
    /// points outside the model's region).
    pub fn flag_at<F: Flags + ?Sized>(&self, group: &F, z: Complex) -> Option<Element> {
        locate(&self.triangle, z).map(|l| group.walk_from_base(&l.word))
    }

    /// Sum of the tiles' areas, each measured from its corners.
    pub fn area(&self) -> f64 {
        self.tiles
            .iter()
            .map(|t| {
                let [m, n, o] = t.corners;
                self.geometry.area(m, n, o)
            })
            .sum()
    }

    /// The largest chart radius of a corner (∞ on the sphere excluded).
    pub fn extent(&self) -> f64 {
        self.tiles
            .iter()
            .flat_map(|t| t.corners)
            .map(|z| z.abs())
            .filter(|r| *r < 1e6)
            .fold(0.0, f64::max)
    }
}

/// The orders p of ab and q of bc, after checking that the corner stabilisers are the dihedral
/// groups of orders 2p, 2q and 4 (else the group is no flag group of a map).
pub fn corner_orders(group: &Group) -> Result<(u32, u32), PlaneError> {
    let n = group.order();
    let stabiliser = |gens: &[Gen]| n / group.generator_cosets(gens).classes;
    let (face, vertex, edge) = (
        stabiliser(&[0, 1]),
        stabiliser(&[1, 2]),
        stabiliser(&[2, 0]),
    );
    let ab = group.mul(group.generator(0), group.generator(1));
    let bc = group.mul(group.generator(1), group.generator(2));
    let (p, q) = (group.element_order(ab), group.element_order(bc));
    let distinct = (0..3).all(|s| group.generator(s) != 0);
    if !distinct || face != 2 * p as usize || vertex != 2 * q as usize || edge != 4 {
        return Err(PlaneError::Degenerate { face, vertex, edge });
    }
    Ok((p, q))
}

/// The orders p of ab and q of bc on any flags, after checking that every face, vertex and edge
/// has 2p, 2q and 4 flags (else they are no flags of a map of type {p,q}).
pub fn flag_corner_orders<F: Flags + ?Sized>(flags: &F) -> Result<(u32, u32), PlaneError> {
    let n = flags.flag_count();
    let side =
        |s: Gen| -> Vec<Element> { (0..n as Element).map(|f| flags.neighbour(f, s)).collect() };
    let sides = [side(0), side(1), side(2)];
    let orbits = |u: usize, v: usize| Partition::orbits(n, &[sides[u].clone(), sides[v].clone()]);
    let uniform = |p: &Partition| {
        let sizes = p.sizes();
        if sizes.iter().all(|&s| s == sizes[0]) {
            sizes[0]
        } else {
            0
        }
    };
    let (face, vertex, edge) = (
        uniform(&orbits(0, 1)),
        uniform(&orbits(1, 2)),
        uniform(&orbits(2, 0)),
    );
    let fixed = (0..3).any(|s| sides[s][0] == 0);
    if fixed || face % 2 != 0 || vertex % 2 != 0 || edge != 4 || face < 4 || vertex < 4 {
        return Err(PlaneError::Degenerate { face, vertex, edge });
    }
    Ok(((face / 2) as u32, (vertex / 2) as u32))
}
