//! Aligning a map on a matched target: which cone vectors to hand the search, and in what order.
//!
//! A target region read as a chain gives a cone vector (h₁ … h_n) of H_T, but a map realises only
//! some vectors as convex chains in its plane. Two actions of H with one signature are the same
//! up to homeomorphism exactly when their vectors lie in one orbit of the braid (Hurwitz) moves
//! σ_i: (h_i, h_{i+1}) ↦ (h_{i+1}, h_{i+1}⁻¹ h_i h_{i+1}) and of Aut(H). So the driver reads the
//! map's own genus-0 subgroup H_S as a chain too (which the map always realises, around its own
//! region), looks for a braid of the target's vector that extends to an isomorphism onto the
//! map's vector, and hands the braided vector to the search — which proves the alignment
//! independently. When the orbit holds no such vector the actions differ and no alignment exists;
//! when a region is no chain, the target's vectors go to the search directly.

use super::chain::{Chain, Regions, chain, star_vector};
use super::cut::{CutLimits, cut_chains};
use super::search::{AlignFailure, Alignment, ConeVector, FailureReason, SearchLimits, align_on};
use super::transport::{OwnVector, StarCheck, own_vectors};
use crate::allowance::{past, spend};
use crate::factor::{RegionLimits, regions_where};
use crate::geometry::Triangle;
use crate::group::isomorphism::extend;
use crate::group::{Element, Group, Subgroup};
use crate::surface::Surface;
use crate::target::{Target, TargetSurface};
use crate::tiles::MapTiles;
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};
use std::time::Instant;

/// How much to try per target.
#[derive(Clone, Copy, Debug)]
pub struct DriverLimits {
    /// Per search of one cone vector.
    pub search: SearchLimits,
    /// Chain regions read on each side (target and map).
    pub regions: usize,
    /// Take-or-leave steps per region enumeration.
    pub region_steps: u64,
    /// Vectors visited in one braid orbit.
    pub braid_states: usize,
    /// Target vectors searched as they are, when no braid reached the map's vector.
    pub direct_vectors: usize,
}

impl DriverLimits {
    /// The limits of one braid walk: its states, and the search's deadline.
    fn walk(&self) -> WalkLimits {
        WalkLimits {
            states: self.braid_states,
            deadline: self.search.deadline,
        }
    }
}

impl Default for DriverLimits {
    fn default() -> Self {
        DriverLimits {
            search: SearchLimits {
                radius: 4.0,
                max_nodes: 300_000,
                deadline: None,
            },
            regions: 4,
            region_steps: 300_000,
            braid_states: 200_000,
            direct_vectors: 4,
        }
    }
}

/// An alignment on a target, with the cone vector that was used.
#[derive(Clone, Debug, Serialize)]
pub struct TargetAlignment {
    /// The target's id.
    pub target: String,
    /// |H_T|, the order of the target's face group.
    pub h_order: usize,
    /// The target's signature (0; m₁ … m_n), as text.
    pub signature: String,
    /// The target's cone vector handed to the search, words in a, b, c, d (the chain region's
    /// vector moved by `braid`).
    pub vector: Vec<String>,
    /// The cone orders of `vector`, in the same order.
    pub orders: Vec<u32>,
    /// The braid applied to the region's chain vector: i for σ_i, −i for σ_i⁻¹ (1-based), left
    /// to right. Empty: the stored region's own vector.
    pub braid: Vec<i32>,
    /// The target's chain region (tiles as words) whose vector was braided.
    pub region: Vec<String>,
    /// How the vector was found: braided onto the map's own, or searched directly.
    pub method: Method,
    /// The alignment found: the placed cone points, the polygon and the isomorphism.
    pub alignment: Alignment,
    /// The rotations of `vector` as elements of the target's group G_T.
    #[serde(skip)]
    pub rotations: Vec<Element>,
}

/// How a target's cone vector was chosen for the alignment search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The region's vector braided until it matched the map's own subgroup H_S's vector.
    Braid,
    /// A vector of the target's regions searched as it is.
    Direct,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::Braid => "braid",
            Method::Direct => "direct",
        })
    }
}

/// Why a target did not align, with what was tried.
#[derive(Clone, Debug, Serialize)]
pub struct TargetFailure {
    /// The target's id.
    pub target: String,
    /// The last search's reason for failing (or why no search ran).
    pub reason: FailureReason,
    /// A sentence on what was tried, for reports.
    pub detail: String,
    /// Searches run and their summed statistics.
    pub searches: usize,
    /// Search nodes summed over all searches.
    pub nodes: u64,
    /// The most tiling corners any one search had to choose from.
    pub candidates: usize,
    /// Backtracks summed over all searches.
    pub backtracks: u64,
    /// Closed choices of cone points, summed over all searches.
    pub closed: u64,
    /// Closed polygons rejected as non-convex, summed over all searches.
    pub not_convex: u64,
    /// Closed convex polygons that gave no isomorphism, summed over all searches.
    pub isomorphism_failures: u64,
    /// Braid vectors visited by the walks over braid orbits.
    pub braid_states: usize,
    /// The braid orbits showed that the actions differ: no alignment exists at all.
    pub proven_inequivalent: bool,
    /// Wall-clock time spent on the target, in seconds.
    pub seconds: f64,
}

/// A cone vector read off a chain region.
#[derive(Clone, Debug)]
pub struct ChainVector {
    /// The rotations h₁ … h_n about the region's cone points, in the target's group.
    pub rotations: Vec<Element>,
    /// The cone orders m₁ … m_n of the rotations.
    pub orders: Vec<u32>,
    /// The region's tiles, whose boundary gave the vector.
    pub region: Vec<Element>,
    /// Read as a chain polygon (which the surface realises convexly around its own region),
    /// else as a star from inside any region.
    pub chain: bool,
}

impl ChainVector {
    /// The vector a region read as a chain gives.
    fn of_chain(c: Chain, region: Vec<Element>) -> ChainVector {
        ChainVector {
            rotations: c.rotations,
            orders: c.orders,
            region,
            chain: true,
        }
    }
}

/// The cone vectors of up to `limits.regions` chain regions of H (allowed tiles only), the
/// given region first if it is one; each vector once.
pub fn chain_vectors(
    surface: &Surface,
    h: &Subgroup,
    first: Option<&[Element]>,
    allowed: Option<&[bool]>,
    limits: &DriverLimits,
) -> Vec<ChainVector> {
    let mut out: Vec<ChainVector> = Vec::new();
    let reader = Regions::new(surface, h);
    let push = |region: &[Element], out: &mut Vec<ChainVector>| {
        if let Ok(c) = reader.chain(region)
            && !out.iter().any(|v| v.rotations == c.rotations)
        {
            out.push(ChainVector::of_chain(c, region.to_vec()));
        }
    };
    if let Some(r) = first {
        push(r, &mut out);
    }
    let accept = |tiles: &[Element]| reader.chain(tiles).is_ok();
    let search = regions_where(
        surface,
        h,
        allowed,
        RegionLimits {
            max_regions: limits.regions,
            max_steps: limits.region_steps,
            deadline: limits.search.deadline,
        },
        &accept,
    );
    for r in &search.regions {
        if out.len() >= limits.regions {
            break;
        }
        push(&r.tiles, &mut out);
    }
    out
}

/// Standard generating vectors read off any region (chain or not), one per starting cone
/// vertex of its boundary: the given region first, then the first regions found.
pub fn star_vectors(
    surface: &Surface,
    h: &Subgroup,
    first: Option<&[Element]>,
    allowed: Option<&[bool]>,
    limits: &DriverLimits,
) -> Vec<ChainVector> {
    let mut regions: Vec<Vec<Element>> = first.map(|r| vec![r.to_vec()]).unwrap_or_default();
    if regions.is_empty() {
        let found = regions_where(
            surface,
            h,
            allowed,
            RegionLimits {
                max_regions: 1,
                max_steps: limits.region_steps,
                deadline: limits.search.deadline,
            },
            &|_| true,
        );
        regions.extend(found.regions.into_iter().map(|r| r.tiles));
    }
    let mut out: Vec<ChainVector> = Vec::new();
    let reader = Regions::new(surface, h);
    for region in regions {
        let Ok(b) = reader.boundary(&region) else {
            continue;
        };
        let cones = b.vertices.iter().filter(|v| v.cone_order > 1).count();
        for start in 0..cones {
            if let Some((rotations, orders)) = star_vector(surface, h, &b, start)
                && !out.iter().any(|v| v.rotations == rotations)
            {
                out.push(ChainVector {
                    rotations,
                    orders,
                    region: region.clone(),
                    chain: false,
                });
            }
        }
    }
    out
}

/// One braid move on a vector: σ_i (positive) or σ_i⁻¹, i 0-based.
pub(super) fn braid_move<C: Conjugation>(
    group: &C,
    v: &mut [Element],
    orders: &mut [u32],
    i: usize,
    inverse: bool,
) {
    let (x, y) = (v[i], v[i + 1]);
    if inverse {
        // (x, y) ↦ (x y x⁻¹, x)
        v[i] = group.conjugate(y, x);
        v[i + 1] = x;
    } else {
        // (x, y) ↦ (y, y⁻¹ x y)
        v[i] = y;
        v[i + 1] = group.conjugate(x, group.inverse(y));
    }
    orders.swap(i, i + 1);
}

/// What a braid walk needs of a group: conjugates, inverses and the orders of products.
pub(super) trait Conjugation {
    /// y·x·y⁻¹.
    fn conjugate(&self, x: Element, y: Element) -> Element;
    fn inverse(&self, x: Element) -> Element;
    fn product_order(&self, x: Element, y: Element) -> u32;
    /// Replaces a vector by one representative of its class under simultaneous conjugation,
    /// where the walk may identify conjugate vectors (by default it does not).
    fn canonical(&self, _v: &mut [Element]) {}
}

impl Conjugation for Group {
    fn conjugate(&self, x: Element, y: Element) -> Element {
        Group::conjugate(self, x, y)
    }

    fn inverse(&self, x: Element) -> Element {
        Group::inverse(self, x)
    }

    fn product_order(&self, x: Element, y: Element) -> u32 {
        self.element_order(self.mul(x, y))
    }
}

/// A small subgroup as a multiplication table, its elements numbered 0..|H|: the braid walk
/// conjugates millions of times, a lookup each instead of a walk up the group's tree.
pub(super) struct Cayley {
    pub(super) elements: Vec<Element>,
    pub(super) number: HashMap<Element, Element>,
    product: Vec<Element>,
    inverse: Vec<Element>,
    order: Vec<u32>,
}

impl Cayley {
    /// Largest subgroup tabulated (the table has |H|² entries).
    const MAX_ORDER: usize = 1024;

    pub(super) fn of(group: &Group, generators: &[Element]) -> Option<Cayley> {
        let elements = group.subgroup(generators).elements;
        let m = elements.len();
        if m > Self::MAX_ORDER {
            return None;
        }
        let number: HashMap<Element, Element> = elements
            .iter()
            .enumerate()
            .map(|(i, &x)| (x, i as Element))
            .collect();
        let mut product = Vec::with_capacity(m * m);
        for &x in &elements {
            product.extend(elements.iter().map(|&y| number[&group.mul(x, y)]));
        }
        let inverse = elements
            .iter()
            .map(|&x| number[&group.inverse(x)])
            .collect();
        let order = elements.iter().map(|&x| group.element_order(x)).collect();
        Some(Cayley {
            elements,
            number,
            product,
            inverse,
            order,
        })
    }

    fn mul(&self, x: Element, y: Element) -> Element {
        self.product[x as usize * self.elements.len() + y as usize]
    }
}

impl Conjugation for Cayley {
    fn conjugate(&self, x: Element, y: Element) -> Element {
        self.mul(self.mul(y, x), self.inverse[y as usize])
    }

    fn inverse(&self, x: Element) -> Element {
        self.inverse[x as usize]
    }

    fn product_order(&self, x: Element, y: Element) -> u32 {
        self.order[self.mul(x, y) as usize]
    }
}

/// A braid walk up to simultaneous conjugation by H: an isomorphism onto the map's vector
/// extends from a vector exactly when it extends from its conjugates, so the walk keeps one of
/// each class and covers |H : Z(H)| times as much of the orbit in the same states.
pub(super) struct UpToConjugacy<'a> {
    table: &'a Cayley,
    /// Per element, the elements conjugating it to the least of its conjugates, one per coset of
    /// the centre (the others conjugate every vector alike).
    to_least: Vec<Vec<Element>>,
}

impl<'a> UpToConjugacy<'a> {
    pub(super) fn new(table: &'a Cayley) -> Self {
        let m = table.elements.len() as Element;
        let centre: Vec<Element> = (0..m)
            .filter(|&z| (0..m).all(|x| table.mul(z, x) == table.mul(x, z)))
            .collect();
        let mut to_least = Vec::new();
        for x in 0..m {
            let conjugates: Vec<Element> = (0..m).map(|g| table.conjugate(x, g)).collect();
            let low = *conjugates.iter().min().expect("a group is not empty");
            let mut covered = vec![false; m as usize];
            let mut by = Vec::new();
            for g in (0..m).filter(|&g| conjugates[g as usize] == low) {
                if !covered[g as usize] {
                    by.push(g);
                    for &z in &centre {
                        covered[table.mul(g, z) as usize] = true;
                    }
                }
            }
            to_least.push(by);
        }
        UpToConjugacy { table, to_least }
    }
}

impl Conjugation for UpToConjugacy<'_> {
    fn conjugate(&self, x: Element, y: Element) -> Element {
        self.table.conjugate(x, y)
    }

    fn inverse(&self, x: Element) -> Element {
        self.table.inverse(x)
    }

    fn product_order(&self, x: Element, y: Element) -> u32 {
        self.table.product_order(x, y)
    }

    /// The lexicographically least conjugate: its first entry is the least of its class, and
    /// only the elements taking it there need comparing on the rest.
    fn canonical(&self, v: &mut [Element]) {
        let Some(&first) = v.first() else {
            return;
        };
        let by = &self.to_least[first as usize];
        let mut best = by[0];
        for &g in &by[1..] {
            for &x in &v[1..] {
                let (a, b) = (self.table.conjugate(x, g), self.table.conjugate(x, best));
                if a != b {
                    if a < b {
                        best = g;
                    }
                    break;
                }
            }
        }
        for x in v.iter_mut() {
            *x = self.table.conjugate(*x, best);
        }
    }
}

/// The result of a walk over a braid orbit.
pub struct BraidSearch {
    /// The braided vector that extends to an isomorphism, with its orders and the braid that made
    /// it (i for σ_i, −i for σ_i⁻¹), or `None`.
    pub found: Option<(Vec<Element>, Vec<u32>, Vec<i32>)>,
    /// How many vectors of the orbit were visited.
    pub states: usize,
    /// The orbit was walked to the end without a match: the two actions differ.
    pub exhausted: bool,
}

/// Breadth first over the braid orbit of `h` (in `source`), for a vector w whose entries extend
/// to an isomorphism w_k ↦ v_k onto the map's vector `v` (in `target`).
pub fn braid_to(
    source: &Group,
    h: &[Element],
    h_orders: &[u32],
    target: &Group,
    v: &[Element],
    v_orders: &[u32],
    limits: WalkLimits,
) -> BraidSearch {
    braid_to_any(source, h, h_orders, target, &[(v, v_orders)], limits).0
}

/// [`braid_to`] onto whichever of the map's vectors `vs` (each with its orders) the walk meets
/// first, in one walk for all: the walk's result, and which vector it met.
pub fn braid_to_any(
    source: &Group,
    h: &[Element],
    h_orders: &[u32],
    target: &Group,
    vs: &[(&[Element], &[u32])],
    limits: WalkLimits,
) -> (BraidSearch, Option<usize>) {
    let mut sorted_h = h_orders.to_vec();
    sorted_h.sort_unstable();
    // The vectors by their orders, each with its neighbouring products' orders (kept by an
    // isomorphism: a cheap test before extend).
    let mut by_orders: HashMap<&[u32], Vec<(usize, Vec<u32>)>> = HashMap::new();
    for (j, &(v, orders)) in vs.iter().enumerate() {
        let mut sorted = orders.to_vec();
        sorted.sort_unstable();
        if v.len() == h.len() && sorted == sorted_h {
            let pairs = v
                .windows(2)
                .map(|p| target.product_order(p[0], p[1]))
                .collect();
            by_orders.entry(orders).or_default().push((j, pairs));
        }
    }
    if by_orders.is_empty() {
        let walk = BraidSearch {
            found: None,
            states: 0,
            exhausted: true,
        };
        return (walk, None);
    }
    let met = std::cell::Cell::new(None);
    let meets = |group: &dyn Fn(Element, Element) -> u32,
                 w: &[Element],
                 elements: &[Element],
                 orders: &[u32]| {
        let Some(candidates) = by_orders.get(orders) else {
            return false;
        };
        candidates.iter().any(|(j, pairs)| {
            let hit = w
                .windows(2)
                .zip(pairs)
                .all(|(p, &m)| group(p[0], p[1]) == m)
                && extend(source, elements, target, vs[*j].0).is_ok();
            if hit {
                met.set(Some(*j));
            }
            hit
        })
    };
    let walk = match Cayley::of(source, h) {
        Some(table) => {
            let start: Vec<Element> = h.iter().map(|x| table.number[x]).collect();
            let order = |x, y| table.product_order(x, y);
            let mut walk = walk_orbit_until(
                &UpToConjugacy::new(&table),
                &start,
                h_orders,
                limits,
                |w, orders| {
                    let elements: Vec<Element> =
                        w.iter().map(|&i| table.elements[i as usize]).collect();
                    meets(&order, w, &elements, orders)
                },
            );
            // The walk found a conjugate of the braided vector: report the braided vector itself.
            if let Some((w, orders, braid)) = &mut walk.found {
                (*w, *orders) = (h.to_vec(), h_orders.to_vec());
                for &mv in braid.iter() {
                    braid_move(source, w, orders, mv.unsigned_abs() as usize - 1, mv < 0);
                }
            }
            walk
        }
        None => {
            let order = |x, y| source.product_order(x, y);
            walk_orbit_until(source, h, h_orders, limits, |w, orders| {
                meets(&order, w, w, orders)
            })
        }
    };
    (walk, met.get())
}

/// How far a braid walk goes: at most `states` vectors, and not past the deadline (read every
/// 4096 states; the walk then stops neither found nor exhausted).
#[derive(Clone, Copy, Debug)]
pub struct WalkLimits {
    /// The most vectors to visit.
    pub states: usize,
    /// The time at which to stop, if any.
    pub deadline: Option<Instant>,
}

impl WalkLimits {
    /// Limits of `states` vectors and no deadline.
    pub fn states(states: usize) -> WalkLimits {
        WalkLimits {
            states,
            deadline: None,
        }
    }
}

/// Breadth first over the braid orbit of `h` until `extends` accepts a vector whose orders and
/// neighbouring products' orders are the map's (the tests compare walks in a group and in its
/// tables with it).
#[cfg(test)]
pub(super) fn walk_orbit<C: Conjugation>(
    group: &C,
    h: &[Element],
    h_orders: &[u32],
    v_orders: &[u32],
    v_pair_orders: &[u32],
    limits: WalkLimits,
    extends: impl Fn(&[Element]) -> bool,
) -> BraidSearch {
    walk_orbit_until(group, h, h_orders, limits, |w, orders| {
        orders == v_orders
            && w.windows(2)
                .zip(v_pair_orders)
                .all(|(p, &m)| group.product_order(p[0], p[1]) == m)
            && extends(w)
    })
}

/// Breadth first over the braid orbit of `h` until `accept` takes a vector (with its orders).
fn walk_orbit_until<C: Conjugation>(
    group: &C,
    h: &[Element],
    h_orders: &[u32],
    limits: WalkLimits,
    mut accept: impl FnMut(&[Element], &[u32]) -> bool,
) -> BraidSearch {
    let (max_states, deadline) = (limits.states, limits.deadline);
    let n = h.len();
    // States flat, n entries each, with the move that reached them; a new vector is copied only
    // once it is known to be new.
    let mut vectors: Vec<Element> = h.to_vec();
    group.canonical(&mut vectors);
    let mut all_orders: Vec<u32> = h_orders.to_vec();
    let mut came_from: Vec<(usize, i32)> = vec![(usize::MAX, 0)];
    let mut seen: HashSet<Vec<Element>, BuildHasherDefault<VectorHasher>> = HashSet::default();
    seen.insert(vectors.clone());
    let (mut next, mut next_orders) = (vec![0; n], vec![0; n]);
    let mut head = 0;
    while head < came_from.len() {
        if head % 4096 == 4095 {
            spend(4096);
            if past(deadline) {
                return BraidSearch {
                    found: None,
                    states: came_from.len(),
                    exhausted: false,
                };
            }
        }
        let (w, orders) = (
            &vectors[head * n..(head + 1) * n],
            &all_orders[head * n..(head + 1) * n],
        );
        if accept(w, orders) {
            let mut braid = Vec::new();
            let mut at = head;
            while came_from[at].0 != usize::MAX {
                braid.push(came_from[at].1);
                at = came_from[at].0;
            }
            braid.reverse();
            return BraidSearch {
                found: Some((w.to_vec(), orders.to_vec(), braid)),
                states: came_from.len(),
                exhausted: false,
            };
        }
        for i in 0..n - 1 {
            for inverse in [false, true] {
                if came_from.len() >= max_states {
                    break;
                }
                next.copy_from_slice(&vectors[head * n..(head + 1) * n]);
                next_orders.copy_from_slice(&all_orders[head * n..(head + 1) * n]);
                braid_move(group, &mut next, &mut next_orders, i, inverse);
                group.canonical(&mut next);
                if !seen.contains(&next[..]) {
                    seen.insert(next.clone());
                    vectors.extend_from_slice(&next);
                    all_orders.extend_from_slice(&next_orders);
                    let mv = if inverse {
                        -(i as i32 + 1)
                    } else {
                        i as i32 + 1
                    };
                    came_from.push((head, mv));
                }
            }
        }
        head += 1;
    }
    BraidSearch {
        found: None,
        exhausted: came_from.len() < max_states,
        states: came_from.len(),
    }
}

/// The entries' (order, size of conjugacy class in H), sorted.
type ClassProfile = Vec<(u32, usize)>;

/// A vector's class profile: the same for every vector of a braid orbit, and kept by
/// isomorphisms.
pub(super) fn class_profile(group: &Group, h: &Subgroup, v: &[Element]) -> ClassProfile {
    let mut profile: ClassProfile = v
        .iter()
        .map(|&x| {
            let class: HashSet<Element> =
                h.elements.iter().map(|&y| group.conjugate(x, y)).collect();
            (group.element_order(x), class.len())
        })
        .collect();
    profile.sort_unstable();
    profile
}

/// A multiply-rotate hash for vectors of elements: the braid walk hashes millions of short
/// integer vectors, where SipHash's resistance to chosen keys buys nothing.
#[derive(Default)]
struct VectorHasher(u64);

impl Hasher for VectorHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// The map side of an alignment: its surface and the genus-0 subgroups that match the target.
pub struct MapSide<'a> {
    /// The map's surface, its flag group on the fundamental triangle, whose own vectors of H_S
    /// the braid walk aims at; None for a chiral map, whose targets' vectors are searched as
    /// they are.
    pub surface: Option<&'a Surface>,
    /// The map's triangles and rotations, where the cone points are sought.
    pub tiles: MapTiles<'a>,
    /// The map's p: the number of sides of a face.
    pub p: u32,
    /// The map's q: the number of faces at a vertex.
    pub q: u32,
}

impl<'a> MapSide<'a> {
    /// A reflexible map's side: its flags are its surface's tiles.
    pub fn flags(surface: &'a Surface, p: u32, q: u32) -> MapSide<'a> {
        MapSide {
            surface: Some(surface),
            tiles: MapTiles::flags(&surface.group),
            p,
            q,
        }
    }
}

/// Aligns a map on one target: braided target vectors matched to the map's own chain vectors of
/// each matching H_S first, then the target's chain vectors as they are.
pub fn align_on_target(
    map: &MapSide,
    subgroups: &[Subgroup],
    ts: &TargetSurface,
    target: &Target,
    limits: &DriverLimits,
) -> Result<TargetAlignment, Box<TargetFailure>> {
    let start = Instant::now();
    let tg = &ts.surface.group;
    let sg = map.tiles.rotations();
    let mut failure = TargetFailure {
        target: target.id.clone(),
        reason: FailureReason::NoCandidatePoint,
        detail: String::new(),
        searches: 0,
        nodes: 0,
        candidates: 0,
        backtracks: 0,
        closed: 0,
        not_convex: 0,
        isomorphism_failures: 0,
        braid_states: 0,
        proven_inequivalent: false,
        seconds: 0.0,
    };
    // Past the deadline a target is not even prepared: reading its regions can take seconds,
    // and a map with hundreds of targets ran minutes beyond its deadline that way.
    if past(limits.search.deadline) {
        failure.reason = FailureReason::OutOfTime;
        failure.detail = "the deadline passed before this target".to_string();
        return Err(Box::new(failure));
    }
    let target_vectors = target_vectors(ts, target, limits);
    if target_vectors.is_empty() {
        failure.reason = FailureReason::RelationsNeverClosed;
        failure.detail = "the target's region gave no cone vector".to_string();
        failure.seconds = start.elapsed().as_secs_f64();
        return Err(Box::new(failure));
    }
    let success = |v: &ChainVector,
                   rotations: Vec<Element>,
                   orders: Vec<u32>,
                   braid: Vec<i32>,
                   method,
                   alignment: Alignment| TargetAlignment {
        target: target.id.clone(),
        h_order: target.h_order,
        signature: target.signature.clone(),
        vector: rotations.iter().map(|&x| tg.word(x).to_string()).collect(),
        orders,
        braid,
        region: v.region.iter().map(|&t| tg.word(t).to_string()).collect(),
        method,
        alignment,
        rotations,
    };
    let record = |f: &AlignFailure, failure: &mut TargetFailure| {
        failure.searches += 1;
        failure.nodes += f.stats.nodes;
        failure.candidates = failure.candidates.max(f.stats.candidates);
        failure.backtracks += f.stats.backtracks;
        failure.closed += f.stats.closed;
        failure.not_convex += f.stats.not_convex;
        failure.isomorphism_failures += f.stats.isomorphism_failures;
        failure.reason = f.reason;
    };
    // Braid the target's vector onto the map's own vector of each matching class: a chain
    // vector (realised convexly around the map's own region) when there is one.
    let h0 = &target_vectors[0];
    let mut inequivalent_classes = 0;
    // A chiral map has no Coxeter surface to read its own vectors from (docs/design.md §15).
    let braided = if map.surface.is_some() {
        subgroups
    } else {
        &[]
    };
    for h_s in braided {
        let map_vectors = map_vectors(
            map.surface.expect("braided only with a surface"),
            h_s,
            limits,
        );
        for mv in &map_vectors {
            let walk = braid_to(
                tg,
                &h0.rotations,
                &h0.orders,
                sg,
                &mv.rotations,
                &mv.orders,
                limits.walk(),
            );
            failure.braid_states += walk.states;
            let Some((w, orders, braid)) = walk.found else {
                if walk.exhausted {
                    // every standard vector of one action lies in one braid orbit
                    inequivalent_classes += 1;
                    break;
                }
                continue;
            };
            let cone = ConeVector {
                group: tg,
                rotations: w.clone(),
                orders: orders.clone(),
            };
            match align_on(&map.tiles, map.p, map.q, &cone, limits.search) {
                Ok(a) => return Ok(success(h0, w, orders, braid, Method::Braid, a)),
                Err(f) => record(&f, &mut failure),
            }
        }
    }
    if map.surface.is_some() && inequivalent_classes == subgroups.len() {
        failure.reason = FailureReason::NoIsomorphism;
        failure.proven_inequivalent = true;
        failure.detail = inequivalence_detail(subgroups.len());
        failure.seconds = start.elapsed().as_secs_f64();
        return Err(Box::new(failure));
    }
    for v in target_vectors.iter().take(limits.direct_vectors) {
        let cone = ConeVector {
            group: tg,
            rotations: v.rotations.clone(),
            orders: v.orders.clone(),
        };
        match align_on(&map.tiles, map.p, map.q, &cone, limits.search) {
            Ok(a) => {
                return Ok(success(
                    v,
                    v.rotations.clone(),
                    v.orders.clone(),
                    Vec::new(),
                    Method::Direct,
                    a,
                ));
            }
            Err(f) => record(&f, &mut failure),
        }
    }
    failure.detail = format!(
        "{} target cone vector(s) searched directly; {} of {} matching class(es) of H_S proven \
         to act differently",
        target_vectors.len().min(limits.direct_vectors),
        inequivalent_classes,
        subgroups.len()
    );
    failure.seconds = start.elapsed().as_secs_f64();
    Err(Box::new(failure))
}

/// The target's standard vectors of H_T, from regions on its outer wall (its stored region
/// first): chain vectors, then star vectors.
fn target_vectors(ts: &TargetSurface, target: &Target, limits: &DriverLimits) -> Vec<ChainVector> {
    let outer: Vec<bool> = ts.wall.iter().map(|&w| w == 0).collect();
    let first = Some(&target.region_tiles[..]);
    let mut out = chain_vectors(&ts.surface, &target.subgroup, first, Some(&outer), limits);
    out.extend(star_vectors(
        &ts.surface,
        &target.subgroup,
        first,
        Some(&outer),
        limits,
    ));
    out
}

/// The map's own standard vectors of H_S: chain vectors first, then star vectors.
fn map_vectors(surface: &Surface, h_s: &Subgroup, limits: &DriverLimits) -> Vec<ChainVector> {
    let mut out = chain_vectors(surface, h_s, None, None, limits);
    out.extend(star_vectors(surface, h_s, None, None, limits));
    out
}

/// Vectors enough for a braid proof: one standard vector per action suffices. The given region
/// when it reads as a chain, else a cut path through the small quotient S/H (far faster than
/// enumerating regions of a large surface); the enumeration only when neither gives one.
fn proof_vectors(
    surface: &Surface,
    h: &Subgroup,
    region: Option<&[Element]>,
    limits: &DriverLimits,
) -> Vec<ChainVector> {
    if let Some(tiles) = region
        && let Ok(c) = chain(surface, h, tiles)
    {
        return vec![ChainVector::of_chain(c, tiles.to_vec())];
    }
    let cut = cut_chains(
        surface,
        h,
        CutLimits {
            max_regions: 1,
            max_steps: limits.region_steps,
            deadline: limits.search.deadline,
        },
    );
    if cut.is_empty() {
        let mut out = chain_vectors(surface, h, region, None, limits);
        out.extend(star_vectors(surface, h, region, None, limits));
        return out;
    }
    cut.into_iter()
        .map(|(region, c)| ChainVector::of_chain(c, region))
        .collect()
}

fn inequivalence_detail(classes: usize) -> String {
    format!(
        "the target's cone vector and the map's, for each of the {classes} matching class(es) of \
         H_S, lie in different braid orbits: the actions of H differ topologically, so no \
         alignment exists"
    )
}

/// The map's proof vectors for each class of H_S met, computed once per map and shared by all
/// the targets matched to the same class: its placed own vectors (`align::transport`), mirror
/// images included, or where none could be placed, the standard vectors of its regions.
pub struct MapProofs<'a> {
    surface: &'a Surface,
    triangle: Triangle,
    /// Per class (its sorted elements): the vectors, each with its class profile.
    by_class: HashMap<Vec<Element>, Vec<(ProofVector, ClassProfile)>>,
}

/// A vector of H_S a proof compares with: its rotations and their orders.
pub(super) struct ProofVector {
    pub(super) rotations: Vec<Element>,
    pub(super) orders: Vec<u32>,
}

/// The placed own vectors that may stand in a proof: the certain ones alone (chains, and stars
/// that passed the margin check), whatever policy read them. A star read unchecked may be no
/// standard vector of H_S, and an orbit that misses it proves nothing.
pub(super) fn proof_vectors_of(own: Vec<OwnVector>) -> Vec<ProofVector> {
    own.into_iter()
        .filter(OwnVector::certain)
        .map(|v| ProofVector {
            rotations: v.rotations,
            orders: v.orders,
        })
        .collect()
}

/// Cut chains of a class read for its placed own vectors in a proof: one standard vector per
/// orientation of the action suffices, the rest only shorten the walks.
pub(super) const PROOF_CHAINS: usize = 1;

impl<'a> MapProofs<'a> {
    /// An empty cache of the map's vectors for `surface`, the map's flag surface of a {p, q}
    /// map.
    pub fn new(surface: &'a Surface, p: u32, q: u32) -> Self {
        MapProofs {
            surface,
            triangle: Triangle::new(p, q),
            by_class: HashMap::new(),
        }
    }

    /// The vectors a proof compares a class with, each with its class profile: read once.
    pub(super) fn vectors(
        &mut self,
        h_s: &Subgroup,
        limits: &DriverLimits,
    ) -> &[(ProofVector, ClassProfile)] {
        let mut key = h_s.elements.clone();
        key.sort_unstable();
        let (surface, triangle) = (self.surface, &self.triangle);
        self.by_class.entry(key).or_insert_with(|| {
            let tiles = MapTiles::flags(&surface.group);
            let cut = CutLimits {
                max_regions: PROOF_CHAINS,
                max_steps: limits.region_steps,
                deadline: limits.search.deadline,
            };
            let own = own_vectors(surface, &tiles, triangle, h_s, (cut, StarCheck::Proof));
            let placed = proof_vectors_of(own);
            let vectors = if placed.is_empty() {
                proof_vectors(surface, h_s, None, limits)
                    .into_iter()
                    .map(|v| ProofVector {
                        rotations: v.rotations,
                        orders: v.orders,
                    })
                    .collect()
            } else {
                placed
            };
            vectors
                .into_iter()
                .map(|v| {
                    // A mirror image's rotations lie in a conjugate of H_S: classes in the
                    // subgroup the vector generates.
                    let generated = surface.group.subgroup(&v.rotations);
                    let profile = class_profile(&surface.group, &generated, &v.rotations);
                    (v, profile)
                })
                .collect()
        })
    }
}

/// Whether the braid orbits prove that H acts differently on the map and on the target, for
/// every matching class of H_S — then no alignment exists and no search is needed. Returns the
/// reason when proven. A class differs when the target's vector's orbit, walked to its end, meets
/// none of the class's vectors (they include both orientations of the map's action where they
/// could be placed: braids never reverse orientation, and the map may carry the target's action
/// only mirrored).
pub fn actions_differ(
    map: &mut MapProofs,
    subgroups: &[Subgroup],
    ts: &TargetSurface,
    target: &Target,
    limits: &DriverLimits,
) -> Option<String> {
    let h0 = &proof_vectors(
        &ts.surface,
        &target.subgroup,
        Some(&target.region_tiles),
        limits,
    )
    .into_iter()
    .next()?;
    let map_group = &map.surface.group;
    let target_classes = class_profile(&ts.surface.group, &target.subgroup, &h0.rotations);
    let mut differs = |h_s: &Subgroup| {
        let vectors = map.vectors(h_s, limits);
        if vectors.is_empty() {
            return false;
        }
        // Braids replace entries by conjugates in H and isomorphisms keep classes, so vectors
        // whose entries' classes differ lie in different orbits: no walk needed.
        let aims: Vec<(&[Element], &[u32])> = vectors
            .iter()
            .filter(|(_, profile)| *profile == target_classes)
            .map(|(v, _)| (&v.rotations[..], &v.orders[..]))
            .collect();
        if aims.is_empty() {
            return true;
        }
        let (walk, _) = braid_to_any(
            &ts.surface.group,
            &h0.rotations,
            &h0.orders,
            map_group,
            &aims,
            limits.walk(),
        );
        walk.found.is_none() && walk.exhausted
    };
    (!subgroups.is_empty() && subgroups.iter().all(&mut differs))
        .then(|| inequivalence_detail(subgroups.len()))
}

/// Every matched target tried in turn (fewest cone points first, then largest H): the first
/// alignment, and why the targets before it failed.
pub struct MapAttempts {
    /// The first alignment found, if any target aligned.
    pub found: Option<TargetAlignment>,
    /// Why each target tried before it (or every target, if none aligned) failed.
    pub failures: Vec<TargetFailure>,
}

/// Aligns a map on its matched targets (only `only` when given), stopping at the first success.
pub fn align_on_matches(
    catalogue: &crate::catalog::Catalogue,
    map: &MapSide,
    index: &super::matching::TargetIndex,
    matches: &[super::matching::Match],
    only: Option<&str>,
    limits: &DriverLimits,
) -> MapAttempts {
    let mut by_target: Vec<(usize, Vec<Subgroup>)> = Vec::new();
    for m in matches {
        if only.is_some_and(|id| id != m.target) {
            continue;
        }
        match by_target.iter_mut().find(|(i, _)| *i == m.target_index) {
            Some((_, hs)) => hs.push(m.subgroup.clone()),
            None => by_target.push((m.target_index, vec![m.subgroup.clone()])),
        }
    }
    by_target.sort_by_key(|(i, _)| {
        let t = &index.targets[*i];
        (
            t.cone_orders.len(),
            std::cmp::Reverse(t.h_order),
            t.id.clone(),
        )
    });
    let mut surfaces: HashMap<(String, String), TargetSurface> = HashMap::new();
    let mut failures = Vec::new();
    for (i, subgroups) in by_target {
        let target = &index.targets[i];
        let key = (target.base.clone(), target.chops.clone());
        if !surfaces.contains_key(&key) {
            let ts = TargetSurface::named(catalogue, &target.base, &target.chops)
                .expect("a target's surface rebuilds from its base and chops");
            surfaces.insert(key.clone(), ts);
        }
        match align_on_target(map, &subgroups, &surfaces[&key], target, limits) {
            Ok(found) => {
                return MapAttempts {
                    found: Some(found),
                    failures,
                };
            }
            Err(f) => failures.push(*f),
        }
    }
    MapAttempts {
        found: None,
        failures,
    }
}
