//! The alignment search (docs/design.md §8): choose cone points B₁ … B_n of a map's tiling with
//! rotations y_k (by 2π/m_k, counter-clockwise) such that y₁⋯y_n = 1 as isometries and
//! h_k ↦ π(y_k) is an isomorphism from the target's H_T onto a subgroup of the map's G⁺.
//!
//! B₁ sits at a corner of the base triangle (the group is transitive on corners of each kind);
//! B₂ … B_{n−1} are chosen depth first among tiling corners near the origin, nearest first, with the
//! partial images checked to extend to an isomorphism as soon as they are chosen; B_n is forced
//! (y_n = (y₁⋯y_{n−1})⁻¹ must be a rotation about a corner). The region is the chain polygon
//! B₁ B₂ … B_n B′_{n−1} … B′₂ with B′_k = (y₁⋯y_{k−1})(B_k), required convex in the Klein model.

use crate::allowance::{past, spend};
use crate::geometry::{Complex, Geometry, Isometry, Triangle, locate};
use crate::group::isomorphism::{Isomorphism, extend};
use crate::group::{Element, Group, Word};
use crate::tiles::MapTiles;
use crate::tolerance::{
    CORNER_KEY, DIVISOR_FLOOR, EXACT_ZERO, RADIUS_SLACK, ROUNDING, SAME_ISOMETRY, STRICT_MARGIN,
};
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::time::Instant;

/// What the target asks for: rotations h_k of orders m_k about its cone points, in the order of
/// its region's chain, with h₁⋯h_n = 1; they generate H_T.
#[derive(Clone, Debug)]
pub struct ConeVector<'a> {
    /// The target surface's group G_T, in which the rotations are elements.
    pub group: &'a Group,
    /// The rotations h₁ … h_n about the cone points, in chain order.
    pub rotations: Vec<Element>,
    /// The cone orders m₁ … m_n, the orders of the rotations.
    pub orders: Vec<u32>,
}

/// How far and how long to search.
#[derive(Clone, Copy, Debug)]
pub struct SearchLimits {
    /// Hyperbolic distance from the origin within which cone points are sought.
    pub radius: f64,
    /// Most search nodes before giving up.
    pub max_nodes: u64,
    /// When to give up whatever the nodes: the catalogue run's budget per map.
    pub deadline: Option<Instant>,
}

impl Default for SearchLimits {
    fn default() -> Self {
        SearchLimits {
            radius: 3.5,
            max_nodes: 20_000_000,
            deadline: None,
        }
    }
}

/// A corner of the tiling where a cone point may sit.
#[derive(Clone, Debug)]
pub struct CornerPoint {
    /// The corner's position in the model plane (the Poincaré disk).
    pub point: Complex,
    /// Which corner of its triangle: face centre M, vertex N or edge midpoint O.
    pub kind: Corner,
    /// Order of the corner's rotation (p, q or 2).
    pub order: u32,
    /// A flag (a map triangle, see [`MapTiles`]) whose triangle has this corner, and that
    /// triangle's transform.
    pub flag: Element,
    /// The isometry carrying the base triangle onto `flag`'s triangle.
    pub transform: Isometry,
    /// Hyperbolic distance from the origin; candidates are tried nearest first.
    pub distance: f64,
}

/// One placed cone point.
#[derive(Clone, Debug, Serialize)]
pub struct PlacedCone {
    /// The cone point's position in the Poincaré disk, as (x, y).
    pub position: [f64; 2],
    /// Hyperbolic distance from the origin.
    pub distance: f64,
    /// The cone order m_k: y_k is a rotation by 2π/m_k.
    pub order: u32,
    /// The corner kind it sits on: M, N or O.
    pub corner: char,
    /// π(y_k) in the map's group, as a word over a, b, c (over x, y, Y = y⁻¹ for a chiral map).
    pub image: String,
    /// π(y_k) as an element of the map's group.
    #[serde(skip)]
    pub element: Element,
    /// The rotation y_k by 2π/m_k about the point, as an isometry of the disk.
    #[serde(skip)]
    pub rotation: Isometry,
}

/// Search statistics, reported with success and failure alike.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SearchStats {
    /// Tiling corners within the search radius: the places a cone point could be put.
    pub candidates: usize,
    /// Partial choices of cone points visited (the depth-first search's nodes).
    pub nodes: u64,
    /// Choices abandoned: chains made non-convex, or no partial isomorphism.
    pub backtracks: u64,
    /// Full choices whose product forced a last rotation about a corner of fitting order.
    pub closed: u64,
    /// Closed polygons rejected as not convex in the Klein model.
    pub not_convex: u64,
    /// Closed convex polygons whose rotations did not extend to an isomorphism H_T → H_S.
    pub isomorphism_failures: u64,
    /// Wall-clock time of the search, in seconds.
    pub seconds: f64,
    /// The search stopped at its node limit: more nodes might have found more.
    pub node_limited: bool,
}

/// A found alignment: the cone points, the region polygon and the proof.
#[derive(Clone, Debug, Serialize)]
pub struct Alignment {
    /// The placed cone points B₁ … B_n, with their rotations y_k.
    pub cones: Vec<PlacedCone>,
    /// The chain polygon B₁ … B_n B′_{n−1} … B′₂ (Poincaré disk).
    pub polygon: Vec<[f64; 2]>,
    /// The proof: h_k ↦ π(y_k) extended to an isomorphism H_T → H_S.
    pub isomorphism: Isomorphism,
    /// How far the search had got when this alignment was found.
    pub stats: SearchStats,
    /// How the cone points were found: searched for, or transported along a braid.
    pub found_by: FoundBy,
}

/// How an alignment's cone points were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FoundBy {
    /// The depth-first search over tiling corners (this module).
    Search,
    /// The map's own chain moved along a braid ([`super::transport`]).
    Transport,
}

impl std::fmt::Display for FoundBy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FoundBy::Search => "search",
            FoundBy::Transport => "transport",
        })
    }
}

impl Alignment {
    /// The region polygon as disk points.
    pub fn polygon_points(&self) -> Vec<Complex> {
        self.polygon
            .iter()
            .map(|&[x, y]| Complex::new(x, y))
            .collect()
    }

    /// The side pairings P_k = y₁⋯y_k (k = 1 … n−1): P_k maps the side B_k B_{k+1} onto
    /// B′_k B′_{k+1} (B′₁ = B₁, B′_n = B_n).
    pub fn pairings(&self) -> Vec<Isometry> {
        let mut out = Vec::new();
        let Some(first) = self.cones.first() else {
            return out;
        };
        let mut prefix = first.rotation;
        for cone in &self.cones[1..] {
            out.push(prefix);
            prefix = prefix.compose(&cone.rotation);
        }
        out
    }

    /// The isometries taking the region to its neighbours: across each side (P_k and P_k⁻¹)
    /// and around each cone point (the powers of y_k), each once, the identity left out.
    pub fn neighbour_transforms(&self) -> Vec<Isometry> {
        let mut out: Vec<Isometry> = Vec::new();
        let Some(first) = self.cones.first() else {
            return out;
        };
        let geometry = first.rotation.geometry;
        let identity = Isometry::identity(geometry);
        let add = |t: Isometry, out: &mut Vec<Isometry>| {
            if !t.approx_eq(&identity, SAME_ISOMETRY)
                && !out.iter().any(|u| u.approx_eq(&t, SAME_ISOMETRY))
            {
                out.push(t);
            }
        };
        for p in self.pairings() {
            add(p, &mut out);
            add(p.inverse(), &mut out);
        }
        for cone in &self.cones {
            let mut power = cone.rotation;
            for _ in 1..cone.order {
                add(power, &mut out);
                power = power.compose(&cone.rotation);
            }
        }
        out
    }

    /// Sample points strictly inside the region and each of its neighbours: how many lie inside
    /// two copies at once (0 when the copies tile a neighbourhood without overlap), of how many.
    pub fn overlapping_samples(&self, per_copy: usize) -> (usize, usize) {
        let polygon = self.polygon_points();
        let klein_polygon: Vec<(f64, f64)> = polygon.iter().map(|&z| klein(z)).collect();
        let samples = interior_samples(&klein_polygon, per_copy);
        let mut copies = vec![Isometry::identity(match self.cones.first() {
            Some(c) => c.rotation.geometry,
            None => return (0, 0),
        })];
        copies.extend(self.neighbour_transforms());
        let inverses: Vec<Isometry> = copies.iter().map(|t| t.inverse()).collect();
        let mut overlapping = 0;
        let mut total = 0;
        for (i, t) in copies.iter().enumerate() {
            for &s in &samples {
                let z = t.apply(s);
                total += 1;
                let elsewhere = inverses
                    .iter()
                    .enumerate()
                    .any(|(j, u)| j != i && strictly_inside(&klein_polygon, klein(u.apply(z))));
                if elsewhere {
                    overlapping += 1;
                }
            }
        }
        (overlapping, total)
    }
}

/// Points strictly inside a convex Klein polygon (as disk points): weighted averages of its
/// corners pulled a little towards the centroid, with weights from a fixed pseudo-random walk.
fn interior_samples(klein_polygon: &[(f64, f64)], count: usize) -> Vec<Complex> {
    let n = klein_polygon.len() as f64;
    let centroid = klein_polygon
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64) / ((1u64 << 53) as f64)
    };
    (0..count)
        .map(|_| {
            let weights: Vec<f64> = klein_polygon.iter().map(|_| next().powi(3)).collect();
            let sum: f64 = weights.iter().sum::<f64>().max(DIVISOR_FLOOR);
            let (mut x, mut y) = (0.0, 0.0);
            for (w, p) in weights.iter().zip(klein_polygon) {
                x += w / sum * p.0;
                y += w / sum * p.1;
            }
            // 2% towards the centroid: off the boundary, so "strictly inside" stays decidable.
            let (x, y) = (0.98 * x + 0.02 * centroid.0, 0.98 * y + 0.02 * centroid.1);
            let r2 = x * x + y * y;
            Complex::new(x, y).scale(1.0 / (1.0 + (1.0 - r2).max(0.0).sqrt()))
        })
        .collect()
}

/// A Klein point strictly inside a counter-clockwise convex polygon (by a small margin).
fn strictly_inside(polygon: &[(f64, f64)], z: (f64, f64)) -> bool {
    let n = polygon.len();
    (0..n).all(|i| {
        let (p, q) = (polygon[i], polygon[(i + 1) % n]);
        cross(p, q, z) > STRICT_MARGIN * length(p, q).max(ROUNDING)
    })
}

/// Why no alignment was found, with how far the search got.
#[derive(Clone, Debug, Serialize)]
pub struct AlignFailure {
    /// The furthest stage that no choice of cone points got past.
    pub reason: FailureReason,
    /// How far the search got before it gave up.
    pub stats: SearchStats,
}

/// Why an alignment search failed: a limit, or the stage that no choice of cone points got past.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureReason {
    /// The map's triangle is spherical or Euclidean; only hyperbolic maps are searched.
    NotHyperbolic,
    /// No tiling corner within the radius has an order the first cone order divides.
    NoCandidatePoint,
    /// No choice of cone points closed: no product was a rotation about a corner.
    RelationsNeverClosed,
    /// Every closed polygon was non-convex.
    NotConvex,
    /// Closed convex polygons were found, but none gave an isomorphism H_T → H_S.
    NoIsomorphism,
    /// The search stopped at its node limit.
    NodeLimit,
    /// The search's deadline or work allowance ran out.
    OutOfTime,
}

impl std::fmt::Display for FailureReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FailureReason::NotHyperbolic => "the map is not hyperbolic",
            FailureReason::NoCandidatePoint => "no corner of the tiling has a suitable order",
            FailureReason::RelationsNeverClosed => {
                "the rotations never closed (no product was a rotation about a corner)"
            }
            FailureReason::NotConvex => "every closed polygon was non-convex",
            FailureReason::NoIsomorphism => "no closed convex polygon gave an isomorphism",
            FailureReason::NodeLimit => "the node limit was reached",
            FailureReason::OutOfTime => "the budget ran out",
        })
    }
}

/// A corner of a triangle of the tiling, in the order [`Triangle::corners`] lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Corner {
    /// The face centre, where the rotation ab of order p turns.
    M,
    /// The map vertex, where the rotation bc of order q turns.
    N,
    /// The edge midpoint, where the half-turn ca turns.
    O,
}

impl Corner {
    /// The three corners, in the order of [`Triangle::corners`].
    pub const ALL: [Corner; 3] = [Corner::M, Corner::N, Corner::O];

    /// The corner's place in [`Triangle::corners`] and in per-corner arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The corner's letter, as the alignment reports print it.
    pub fn letter(self) -> char {
        ['M', 'N', 'O'][self.index()]
    }

    /// The two reflections whose product is the rotation about this corner: M by ab, N by bc,
    /// O by ca.
    fn rotation_generators(self) -> [u8; 2] {
        [[0, 1], [1, 2], [2, 0]][self.index()]
    }
}

/// Corners of the tiling within `radius` of the origin, nearest first.
pub fn corner_candidates(group: &Group, triangle: &Triangle, radius: f64) -> Vec<CornerPoint> {
    corner_candidates_of(&MapTiles::flags(group), triangle, radius)
}

/// [`corner_candidates`] on any map's triangles (a chiral map's darts too).
pub fn corner_candidates_of(
    tiles: &MapTiles,
    triangle: &Triangle,
    radius: f64,
) -> Vec<CornerPoint> {
    // A triangle with a corner within the radius has its centre within the radius plus the
    // centre's distance to its farthest corner; those triangles are connected, so the walk
    // reaches every corner within the radius and no more of the (exponentially growing) rest.
    let farthest = triangle
        .corners()
        .iter()
        .map(|&c| triangle.geometry.distance(triangle.centre, c))
        .fold(0.0, f64::max);
    corners_reached(tiles, triangle, radius, radius + farthest + RADIUS_SLACK)
}

/// Corners within `radius`, walking the triangles whose centres lie within `reach`.
pub(super) fn corners_reached(
    tiles: &MapTiles,
    triangle: &Triangle,
    radius: f64,
    reach: f64,
) -> Vec<CornerPoint> {
    let geometry = triangle.geometry;
    let orders = [triangle.p, triangle.q, 2];
    let key = |z: Complex| {
        (
            (z.re * CORNER_KEY).round() as i64,
            (z.im * CORNER_KEY).round() as i64,
        )
    };
    let mut seen_triangles = std::collections::HashSet::new();
    let mut corners: HashMap<(i64, i64), CornerPoint> = HashMap::new();
    let mut queue = std::collections::VecDeque::new();
    let identity = Isometry::identity(geometry);
    seen_triangles.insert(key(triangle.centre));
    queue.push_back((identity, 0 as Element));
    while let Some((t, g)) = queue.pop_front() {
        for (kind, &c) in Corner::ALL.into_iter().zip(triangle.corners().iter()) {
            let point = t.apply(c);
            let distance = geometry.distance(Complex::ZERO, point);
            if distance <= radius {
                corners.entry(key(point)).or_insert(CornerPoint {
                    point,
                    kind,
                    order: orders[kind.index()],
                    flag: g,
                    transform: t,
                    distance,
                });
            }
        }
        for s in 0..3u8 {
            let next = t.compose(&triangle.reflection(s));
            let centre = next.apply(triangle.centre);
            if geometry.distance(Complex::ZERO, centre) <= reach
                && seen_triangles.insert(key(centre))
            {
                queue.push_back((next, tiles.neighbour(g, s)));
            }
        }
    }
    let mut list: Vec<CornerPoint> = corners.into_values().collect();
    // Position breaks the ties, so the search order (and its statistics) never depends on the
    // hash map's iteration order.
    list.sort_by(|a, b| {
        a.distance
            .total_cmp(&b.distance)
            .then(a.kind.cmp(&b.kind))
            .then(a.point.im.total_cmp(&b.point.im))
            .then(a.point.re.total_cmp(&b.point.re))
    });
    list
}

/// The counter-clockwise rotation by 2π/m about a corner, as an isometry and as π of it.
pub(super) fn corner_rotation(
    tiles: &MapTiles,
    geometry: Geometry,
    c: &CornerPoint,
    m: u32,
) -> (Isometry, Element) {
    let to = geometry.to_origin(c.point);
    let rotation = to
        .inverse()
        .compose(&Isometry::rotation(geometry, 2.0 * PI / m as f64))
        .compose(&to);
    // T ∘ ρ^j ∘ T⁻¹ turns counter-clockwise when T preserves orientation, clockwise otherwise.
    let j = (c.order / m) as usize;
    let [u, v] = c.kind.rotation_generators();
    let turn = if c.transform.is_reflection() {
        Word::dihedral(v, u, j)
    } else {
        Word::dihedral(u, v, j)
    };
    // The rotation turning the corner's triangle by `turn`: h·f = f·turn.
    let element = tiles.carrying(c.flag, tiles.walk(c.flag, &turn.0));
    (rotation, element)
}

/// The rotations about the candidate corners, found once per search rather than at every node,
/// and the candidates by the image of their rotation: once the images of h₁ … h_k generate a
/// subgroup holding h_{k+1}, its image is known and only the corners with that image can follow.
struct ImageIndex {
    /// One per distinct order of the target's cone points.
    orders: Vec<RotationsOfOrder>,
}

/// The rotations by 2π/m about the candidates, for one m.
struct RotationsOfOrder {
    m: u32,
    /// Per candidate: its rotation and π of it; None where m does not divide its order.
    rotations: Vec<Option<(Isometry, Element)>>,
    /// The candidates m divides the order of, nearest first: the choices where no image is forced.
    usable: Vec<usize>,
    /// The candidates of each image, nearest first.
    by_image: HashMap<Element, Vec<usize>>,
}

impl ImageIndex {
    fn new(
        tiles: &MapTiles,
        geometry: Geometry,
        candidates: &[CornerPoint],
        orders: &[u32],
    ) -> Self {
        let mut distinct: Vec<u32> = orders.to_vec();
        distinct.sort_unstable();
        distinct.dedup();
        let orders = distinct
            .into_iter()
            .map(|m| {
                let rotations: Vec<Option<(Isometry, Element)>> = candidates
                    .iter()
                    .map(|c| {
                        c.order
                            .is_multiple_of(m)
                            .then(|| corner_rotation(tiles, geometry, c, m))
                    })
                    .collect();
                let mut by_image: HashMap<Element, Vec<usize>> = HashMap::new();
                for (i, r) in rotations.iter().enumerate() {
                    if let Some((_, e)) = r {
                        by_image.entry(*e).or_default().push(i);
                    }
                }
                let usable = (0..rotations.len())
                    .filter(|&i| rotations[i].is_some())
                    .collect();
                RotationsOfOrder {
                    m,
                    rotations,
                    usable,
                    by_image,
                }
            })
            .collect();
        ImageIndex { orders }
    }

    fn of(&self, m: u32) -> &RotationsOfOrder {
        self.orders
            .iter()
            .find(|o| o.m == m)
            .expect("every order of the target is indexed")
    }

    /// The rotation by 2π/m about candidate i (m divides its order).
    fn rotation(&self, m: u32, i: usize) -> (Isometry, Element) {
        self.of(m).rotations[i].expect("m divides the corner's order")
    }

    /// The candidates whose rotation by 2π/m has this image, nearest first.
    fn with_image(&self, m: u32, image: Element) -> &[usize] {
        self.of(m).by_image.get(&image).map_or(&[], |v| &v[..])
    }
}

/// The fixed point inside the disk of an elliptic orientation-preserving isometry, if it is one.
pub(super) fn elliptic_fixed_point(y: &Isometry) -> Option<Complex> {
    if y.is_reflection() || y.geometry != Geometry::Hyperbolic {
        return None;
    }
    let (a, b) = (y.alpha, y.beta);
    if a.re.abs() >= 1.0 - ROUNDING {
        return None;
    }
    if b.abs() < EXACT_ZERO {
        return Some(Complex::ZERO);
    }
    // β̄z² + (ᾱ − α)z − β = 0 has the roots i(Im α ± √(Im²α − |β|²))/β̄; take the one inside.
    let root = (a.im * a.im - b.norm_sqr()).max(0.0).sqrt();
    let s = a.im - a.im.signum() * root;
    let z = Complex::new(0.0, s) / b.conj();
    (z.abs() < 1.0).then_some(z)
}

/// The Klein-model image of a disk point, where geodesics are straight.
fn klein(z: Complex) -> (f64, f64) {
    let d = 1.0 + z.norm_sqr();
    (2.0 * z.re / d, 2.0 * z.im / d)
}

fn cross(p: (f64, f64), q: (f64, f64), r: (f64, f64)) -> f64 {
    (q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0)
}

/// The Euclidean length of the Klein segment from p to q.
fn length(p: (f64, f64), q: (f64, f64)) -> f64 {
    ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt()
}

/// Whether an open chain can still be part of a convex counter-clockwise polygon: every point
/// lies on the left of (or on) the line of every edge of the chain.
#[cfg(test)]
fn is_convex_chain(chain: &[Complex]) -> bool {
    let k: Vec<(f64, f64)> = chain.iter().map(|&z| klein(z)).collect();
    k.windows(2).all(|e| {
        let length = length(e[0], e[1]);
        length > 1e-12 && k.iter().all(|&r| cross(e[0], e[1], r) >= -1e-9 * length)
    })
}

/// The search's chain B′_k … B′₂ B₁ B₂ … B_k in the Klein model, grown at both ends one level
/// at a time: a new level checks only what it adds (its two points against the old edges, its
/// two edges against every point), where checking the whole chain again at every node was a
/// third of R14.1's search time.
#[derive(Default)]
struct ConvexChain {
    /// B′₂, B′₃, …: the chain's front, read backwards.
    front: Vec<(f64, f64)>,
    /// B₁, B₂, …: the chain's back.
    back: Vec<(f64, f64)>,
}

impl ConvexChain {
    fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.front.iter().rev().chain(&self.back).copied()
    }

    /// Whether every point lies on the left of (or on) the line from `p` to `q`.
    fn left_of(&self, p: (f64, f64), q: (f64, f64), new: [(f64, f64); 2]) -> bool {
        let length = length(p, q);
        length > 1e-12
            && self
                .points()
                .chain(new)
                .all(|r| cross(p, q, r) >= -1e-9 * length)
    }

    /// Adds B′_k (`front`) and B_k (`back`) if the chain stays convex, or B₁ alone to an
    /// empty chain; false leaves it as it was.
    fn extend(&mut self, front: Complex, back: Complex) -> bool {
        let (f, b) = (klein(front), klein(back));
        let (Some(&first), Some(&last)) =
            (self.front.last().or(self.back.first()), self.back.last())
        else {
            self.back.push(b);
            return true;
        };
        let old_edges_hold = self.points().zip(self.points().skip(1)).all(|(p, q)| {
            let length = length(p, q);
            cross(p, q, f) >= -1e-9 * length && cross(p, q, b) >= -1e-9 * length
        });
        if !(old_edges_hold && self.left_of(f, first, [f, b]) && self.left_of(last, b, [f, b])) {
            return false;
        }
        self.front.push(f);
        self.back.push(b);
        true
    }

    /// Takes off the last level added.
    fn retract(&mut self) {
        if self.back.pop().is_some() && !self.back.is_empty() {
            self.front.pop();
        }
    }
}

/// Whether the polygon (Poincaré disk) is convex, simple and counter-clockwise, as its Klein
/// image is.
pub(super) fn is_convex(polygon: &[Complex]) -> bool {
    let klein: Vec<(f64, f64)> = polygon.iter().map(|&z| klein(z)).collect();
    let n = klein.len();
    if n < 3 {
        return false;
    }
    let mut turning = 0.0;
    let mut area = 0.0;
    let mut sign = 0.0f64;
    for i in 0..n {
        let (p, q, r) = (klein[i], klein[(i + 1) % n], klein[(i + 2) % n]);
        let (ux, uy, vx, vy) = (q.0 - p.0, q.1 - p.1, r.0 - q.0, r.1 - q.1);
        let cross = ux * vy - uy * vx;
        let scale = (ux.hypot(uy) * vx.hypot(vy)).max(1e-300);
        if cross.abs() > 1e-9 * scale {
            if sign == 0.0 {
                sign = cross.signum();
            } else if cross.signum() != sign {
                return false;
            }
        }
        turning += cross.atan2(ux * vx + uy * vy);
        area += p.0 * q.1 - p.1 * q.0;
    }
    area > 1e-12 && (turning - 2.0 * PI).abs() < 1e-6
}

struct Search<'a> {
    target: &'a ConeVector<'a>,
    /// The map's triangles, where the corners lie and rotations act.
    tiles: &'a MapTiles<'a>,
    /// The group of the map's rotations, where H_T's images lie.
    group: &'a Group,
    triangle: &'a Triangle,
    candidates: &'a [CornerPoint],
    /// The candidates by the image of their rotation, for the levels whose image is forced.
    by_image: &'a ImageIndex,
    limits: SearchLimits,
    stats: SearchStats,
    chosen: Vec<(usize, Isometry, Element)>,
    /// prefixes[i] = y₁⋯y_{i+1}, so B′_k = prefixes[k − 2](B_k).
    prefixes: Vec<Isometry>,
    chain: ConvexChain,
    /// The partial isomorphisms of the levels that were not forced, innermost last.
    partial: Vec<Isomorphism>,
    found: Vec<(Vec<PlacedCone>, Vec<Complex>, Isomorphism, SearchStats)>,
    /// Alignments wanted, and the nodes after which the search stops once it has one.
    wanted: usize,
    node_cap: u64,
    saw_closed_convex: bool,
    out_of_time: bool,
    /// Work spent from the allowance so far (see [`crate::allowance::spend`]).
    spent: u64,
}

/// A map's tiling around the origin: its fundamental triangle and the corners within a radius,
/// built once and shared by every search of the same map.
pub struct Tiling {
    /// The map's fundamental triangle MNO in its model plane.
    pub triangle: Triangle,
    /// The tiling corners within the radius, nearest first.
    pub corners: Vec<CornerPoint>,
}

impl Tiling {
    /// The tiling of the (p, q) map `group` out to distance `radius` (no corners unless the map
    /// is hyperbolic).
    pub fn new(group: &Group, p: u32, q: u32, radius: f64) -> Tiling {
        Tiling::of(&MapTiles::flags(group), p, q, radius)
    }

    /// [`Tiling::new`] on any map's triangles (a chiral map's darts too).
    pub fn of(tiles: &MapTiles, p: u32, q: u32, radius: f64) -> Tiling {
        let triangle = Triangle::new(p, q);
        let corners = if triangle.geometry == Geometry::Hyperbolic {
            corner_candidates_of(tiles, &triangle, radius)
        } else {
            Vec::new()
        };
        Tiling { triangle, corners }
    }
}

/// [`align`] on any map's triangles (a chiral map's darts too).
pub fn align_on(
    tiles: &MapTiles,
    p: u32,
    q: u32,
    target: &ConeVector,
    limits: SearchLimits,
) -> Result<Alignment, AlignFailure> {
    let tiling = Tiling::of(tiles, p, q, limits.radius);
    let mut found = align_many(&tiling, tiles, target, limits, 1)?;
    Ok(found.swap_remove(0))
}

/// Searches for an alignment of the target's cone vector in a hyperbolic map's tiling.
pub fn align(
    group: &Group,
    p: u32,
    q: u32,
    target: &ConeVector,
    limits: SearchLimits,
) -> Result<Alignment, AlignFailure> {
    align_in(
        &Tiling::new(group, p, q, limits.radius),
        group,
        target,
        limits,
    )
}

/// [`align`] in a tiling already at hand (the radius it was built with bounds the corners).
pub fn align_in(
    tiling: &Tiling,
    group: &Group,
    target: &ConeVector,
    limits: SearchLimits,
) -> Result<Alignment, AlignFailure> {
    let mut found = align_many(tiling, &MapTiles::flags(group), target, limits, 1)?;
    Ok(found.swap_remove(0))
}

/// Least search nodes spent looking for more alignments after the first.
pub const MORE_ALIGNMENTS_NODES: u64 = 20_000;

/// Up to `wanted` alignments of the same cone vector, in the order found. All are proofs, but
/// they differ by braids that fix the vector: other regions of the map's plane, some sheared
/// along closed curves, and the layout inherits the shear. After the first, the search goes on
/// for as many nodes again as it took (at least [`MORE_ALIGNMENTS_NODES`]).
pub fn align_many(
    tiling: &Tiling,
    tiles: &MapTiles,
    target: &ConeVector,
    limits: SearchLimits,
    wanted: usize,
) -> Result<Vec<Alignment>, AlignFailure> {
    let start = Instant::now();
    let triangle = &tiling.triangle;
    let fail = |reason, mut stats: SearchStats| {
        stats.seconds = start.elapsed().as_secs_f64();
        AlignFailure { reason, stats }
    };
    if triangle.geometry != Geometry::Hyperbolic {
        return Err(fail(FailureReason::NotHyperbolic, SearchStats::default()));
    }
    let candidates = &tiling.corners[..];
    let group = tiles.rotations();
    let by_image = ImageIndex::new(tiles, triangle.geometry, candidates, &target.orders);
    let mut search = Search {
        target,
        tiles,
        group,
        triangle,
        stats: SearchStats {
            candidates: candidates.len(),
            ..Default::default()
        },
        candidates,
        by_image: &by_image,
        limits,
        chosen: Vec::new(),
        prefixes: Vec::new(),
        chain: ConvexChain::default(),
        partial: Vec::new(),
        found: Vec::new(),
        wanted: wanted.max(1),
        node_cap: limits.max_nodes,
        saw_closed_convex: false,
        out_of_time: false,
        spent: 0,
    };
    let n = target.orders.len();
    let usable = |c: &CornerPoint, m: u32| c.order.is_multiple_of(m);
    if (0..n).any(|k| {
        !search
            .candidates
            .iter()
            .any(|c| usable(c, target.orders[k]))
    }) {
        return Err(fail(FailureReason::NoCandidatePoint, search.stats));
    }
    // B₁ at a base corner of each suitable kind in turn.
    let firsts: Vec<usize> = (0..search.candidates.len())
        .filter(|&i| is_base_corner(&search, i))
        .filter(|&i| usable(&search.candidates[i], target.orders[0]))
        .collect();
    for first in firsts {
        if search.stopped() {
            break;
        }
        let (rotation, element) = by_image.rotation(target.orders[0], first);
        // h₁ ↦ π(y₁) alone must already be an isomorphism of the cyclic groups.
        let Ok(phi) = extend(target.group, &target.rotations[..1], group, &[element]) else {
            continue;
        };
        let point = search.candidates[first].point;
        search.chain.extend(point, point);
        search.chosen.push((first, rotation, element));
        search.prefixes.push(rotation);
        search.partial.push(phi);
        search.descend(rotation);
        search.partial.pop();
        search.prefixes.pop();
        search.chosen.pop();
        search.chain.retract();
    }
    let mut stats = search.stats.clone();
    stats.seconds = start.elapsed().as_secs_f64();
    if !search.found.is_empty() {
        return Ok(search
            .found
            .into_iter()
            .map(|(cones, polygon, isomorphism, mut at)| {
                at.seconds = stats.seconds;
                at.node_limited = stats.nodes >= limits.max_nodes;
                Alignment {
                    cones,
                    polygon: polygon.iter().map(|z| [z.re, z.im]).collect(),
                    isomorphism,
                    stats: at,
                    found_by: FoundBy::Search,
                }
            })
            .collect());
    }
    let reason = if search.out_of_time {
        FailureReason::OutOfTime
    } else if stats.nodes >= limits.max_nodes {
        FailureReason::NodeLimit
    } else if stats.closed == 0 {
        FailureReason::RelationsNeverClosed
    } else if !search.saw_closed_convex {
        FailureReason::NotConvex
    } else {
        FailureReason::NoIsomorphism
    };
    Err(fail(reason, stats))
}

/// The corners M, N, O of the fundamental triangle itself.
fn is_base_corner(search: &Search, i: usize) -> bool {
    let c = &search.candidates[i];
    let base = search.triangle.corners()[c.kind.index()];
    (c.point - base).abs() < 1e-9
}

impl Search<'_> {
    /// Found, or out of nodes or time; the clock is read once every 1024 nodes.
    fn stopped(&mut self) -> bool {
        if self.found.len() >= self.wanted
            || self.out_of_time
            || self.stats.nodes >= self.limits.max_nodes
            || (!self.found.is_empty() && self.stats.nodes >= self.node_cap)
        {
            return true;
        }
        // Candidates tried (descended or not) since the last reading, read at the start and
        // then every 1024.
        let work = self.stats.nodes + self.stats.backtracks;
        if work == 0 || work - self.spent >= 1024 {
            spend(work - self.spent);
            self.spent = work;
            self.out_of_time = past(self.limits.deadline);
        }
        self.out_of_time
    }

    /// Chooses the next cone point after the partial product `product` = y₁⋯y_k.
    fn descend(&mut self, product: Isometry) {
        if self.stopped() {
            return;
        }
        self.stats.nodes += 1;
        let k = self.chosen.len();
        let n = self.target.orders.len();
        if k == n - 1 {
            self.close(product);
            return;
        }
        let m = self.target.orders[k];
        // See ImageIndex: a forced image needs no isomorphism check either.
        let forced = self
            .partial
            .last()
            .and_then(|phi| phi.apply(self.target.rotations[k]));
        let choices: &[usize] = match forced {
            Some(e) => self.by_image.with_image(m, e),
            None => &self.by_image.of(m).usable,
        };
        for &i in choices {
            if self.chosen.iter().any(|c| c.0 == i) {
                continue;
            }
            // B_k and B′_k = y₁⋯y_{k−1}(B_k) must keep the chain convex.
            let point = self.candidates[i].point;
            if !self.chain.extend(product.apply(point), point) {
                self.stats.backtracks += 1;
                if self.stopped() {
                    return;
                }
                continue;
            }
            let (rotation, element) = self.by_image.rotation(m, i);
            self.chosen.push((i, rotation, element));
            let next = product.compose(&rotation);
            self.prefixes.push(next);
            if forced.is_some() {
                self.descend(next);
            } else if let Some(phi) = self.partial_isomorphism() {
                self.partial.push(phi);
                self.descend(next);
                self.partial.pop();
            } else {
                self.stats.backtracks += 1;
            }
            self.prefixes.pop();
            self.chosen.pop();
            self.chain.retract();
            if self.stopped() {
                return;
            }
        }
    }

    /// h_1 … h_k ↦ π(y_1) … π(y_k) extends to an isomorphism of the generated subgroups.
    fn partial_isomorphism(&self) -> Option<Isomorphism> {
        let k = self.chosen.len();
        let images: Vec<Element> = self.chosen.iter().map(|c| c.2).collect();
        extend(
            self.target.group,
            &self.target.rotations[..k],
            self.group,
            &images,
        )
        .ok()
    }

    /// y_n is forced: it must be a counter-clockwise rotation by 2π/m_n about a corner.
    fn close(&mut self, product: Isometry) {
        let n = self.target.orders.len();
        let m = self.target.orders[n - 1];
        let y = product.inverse();
        let Some(fixed) = elliptic_fixed_point(&y) else {
            return;
        };
        let geometry = self.triangle.geometry;
        let to = geometry.to_origin(fixed);
        let expected = to
            .inverse()
            .compose(&Isometry::rotation(geometry, 2.0 * PI / m as f64))
            .compose(&to);
        if !expected.approx_eq(&y, 1e-7) {
            return;
        }
        let Some(corner) = self.corner_at(fixed) else {
            return;
        };
        if !corner.order.is_multiple_of(m) {
            return;
        }
        self.stats.closed += 1;
        let (_, element) = corner_rotation(self.tiles, geometry, &corner, m);
        // The chain polygon B₁ … B_n B′_{n−1} … B′₂.
        let points: Vec<Complex> = self
            .chosen
            .iter()
            .map(|c| self.candidates[c.0].point)
            .chain(std::iter::once(fixed))
            .collect();
        let rotations: Vec<Isometry> = self.chosen.iter().map(|c| c.1).collect();
        let polygon = chain_polygon(geometry, &points, &rotations);
        if !is_convex(&polygon) {
            self.stats.not_convex += 1;
            return;
        }
        self.saw_closed_convex = true;
        let mut images: Vec<Element> = self.chosen.iter().map(|c| c.2).collect();
        images.push(element);
        match extend(
            self.target.group,
            &self.target.rotations,
            self.group,
            &images,
        ) {
            Ok(iso) => {
                let mut cones: Vec<PlacedCone> = self
                    .chosen
                    .iter()
                    .zip(&self.target.orders)
                    .map(|(c, &m)| {
                        let corner = &self.candidates[c.0];
                        placed_cone(
                            self.tiles,
                            self.triangle.geometry,
                            corner.point,
                            m,
                            corner.kind,
                            c.2,
                            c.1,
                        )
                    })
                    .collect();
                cones.push(placed_cone(
                    self.tiles,
                    self.triangle.geometry,
                    fixed,
                    m,
                    corner.kind,
                    element,
                    y,
                ));
                if self.found.is_empty() {
                    let more = self.stats.nodes.max(MORE_ALIGNMENTS_NODES);
                    self.node_cap = self.stats.nodes.saturating_add(more);
                }
                self.found.push((cones, polygon, iso, self.stats.clone()));
            }
            Err(_) => self.stats.isomorphism_failures += 1,
        }
    }

    /// The tiling corner at a point (by point location), if the point is one.
    fn corner_at(&self, z: Complex) -> Option<CornerPoint> {
        corner_at(self.tiles, self.triangle, z)
    }
}

/// The chain polygon B₁ … B_n B′_(n−1) … B′₂ of cone points B_k with rotations y_k, where
/// B′_k = (y₁⋯y_(k−1))(B_k); only y₁ … y_(n−2) are read.
pub(super) fn chain_polygon(
    geometry: Geometry,
    points: &[Complex],
    rotations: &[Isometry],
) -> Vec<Complex> {
    let n = points.len();
    let mut prefix = Isometry::identity(geometry);
    let mut primed = Vec::new();
    for (y, &point) in rotations.iter().zip(&points[1..n.saturating_sub(1)]) {
        prefix = prefix.compose(y);
        primed.push(prefix.apply(point));
    }
    let mut polygon = points.to_vec();
    polygon.extend(primed.iter().rev());
    polygon
}

/// A cone point as an alignment reports it: at z, of order m on a corner of `kind`, turned by
/// `rotation`, whose image in the map's group is e.
pub(super) fn placed_cone(
    tiles: &MapTiles,
    geometry: Geometry,
    z: Complex,
    m: u32,
    kind: Corner,
    e: Element,
    rotation: Isometry,
) -> PlacedCone {
    let group = tiles.rotations();
    PlacedCone {
        position: [z.re, z.im],
        distance: geometry.distance(Complex::ZERO, z),
        order: m,
        corner: kind.letter(),
        image: if tiles.is_chiral() {
            crate::chiral::column_word(&group.word(e))
        } else {
            group.word(e).to_string()
        },
        element: e,
        rotation,
    }
}

/// The tiling corner at a point (by point location), if the point is one; its `point` is z.
pub(super) fn corner_at(tiles: &MapTiles, triangle: &Triangle, z: Complex) -> Option<CornerPoint> {
    let location = locate(triangle, z)?;
    let orders = [triangle.p, triangle.q, 2];
    let corners = triangle.corners();
    let geometry = triangle.geometry;
    let kind = Corner::ALL
        .into_iter()
        .find(|k| geometry.distance(location.base_point, corners[k.index()]) < 1e-6)?;
    Some(CornerPoint {
        point: z,
        kind,
        order: orders[kind.index()],
        flag: tiles.walk(0, &location.word.0),
        transform: location.transform,
        distance: geometry.distance(Complex::ZERO, z),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{Catalogue, MapRef};
    use crate::regular::RegularMap;

    proptest::proptest! {
        /// Growing the chain a level at a time decides as checking the whole chain would:
        /// points roughly counter-clockwise about the centre, so that some chains stay convex
        /// for several levels and others fail at any of them.
        #[test]
        fn the_chain_grown_level_by_level_is_convex_exactly_when_the_whole_chain_is(
            levels in proptest::collection::vec(
                ((0.05f64..0.7, 0.2f64..0.95), (0.05f64..0.7, 0.2f64..0.95)),
                1..9,
            ),
        ) {
            let at = |angle: f64, radius: f64| Complex::new(radius * angle.cos(), radius * angle.sin());
            let mut chain = ConvexChain::default();
            let mut whole = vec![at(0.0, 0.5)];
            proptest::prop_assert!(chain.extend(whole[0], whole[0]));
            let (mut ahead, mut behind) = (0.0, 0.0);
            for ((step_b, radius_b), (step_f, radius_f)) in levels {
                ahead += step_b;
                behind -= step_f;
                let (f, b) = (at(behind, radius_f), at(ahead, radius_b));
                let mut grown = vec![f];
                grown.extend(&whole);
                grown.push(b);
                let convex = is_convex_chain(&grown);
                proptest::prop_assert_eq!(chain.extend(f, b), convex);
                if !convex {
                    break;
                }
                whole = grown;
            }
            // Retracting every level empties the chain.
            for _ in 0..whole.len().div_ceil(2) {
                chain.retract();
            }
            proptest::prop_assert!(chain.front.is_empty() && chain.back.is_empty());
        }
    }

    #[test]
    fn the_image_index_lists_every_usable_corner_once_under_its_rotations_image() {
        let catalogue = Catalogue::shipped();
        let mut checked = 0;
        for entry in catalogue
            .entries
            .iter()
            .filter(|e| (2..=4).contains(&e.genus) && e.listed_reflexible)
        {
            let map = MapRef {
                entry,
                dual: false,
                mirror: false,
            };
            let (p, q) = map.pq();
            let group = RegularMap::build(map).unwrap().group;
            let tiling = Tiling::new(&group, p, q, 2.5);
            let mut orders = vec![2, p, q];
            orders.extend((2..p.max(q)).filter(|d| p % d == 0 || q % d == 0));
            let tiles = MapTiles::flags(&group);
            let index = ImageIndex::new(&tiles, tiling.triangle.geometry, &tiling.corners, &orders);
            for &m in &orders {
                let of = index.of(m);
                let mut listed = vec![0; tiling.corners.len()];
                for (&image, list) in &of.by_image {
                    assert!(list.windows(2).all(|w| w[0] < w[1]), "nearest first");
                    for &i in list {
                        listed[i] += 1;
                        let (rotation, element) = index.rotation(m, i);
                        assert_eq!(element, image);
                        assert_eq!(group.element_order(element), m);
                        // The rotation turns about the corner, by 2π/m.
                        let c = &tiling.corners[i];
                        assert!((rotation.apply(c.point) - c.point).abs() < 1e-9);
                        let mut power = Isometry::identity(tiling.triangle.geometry);
                        for _ in 0..m {
                            power = power.compose(&rotation);
                        }
                        assert!(power.approx_eq(&Isometry::identity(power.geometry), 1e-7));
                    }
                }
                for (i, c) in tiling.corners.iter().enumerate() {
                    assert_eq!(
                        listed[i],
                        usize::from(c.order.is_multiple_of(m)),
                        "{}",
                        map.name()
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > 20, "only {checked} maps");
    }
}
