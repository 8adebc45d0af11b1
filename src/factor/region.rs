//! Fundamental regions of H ≤ G⁺ on a Coxeter-polygon surface: sets of tiles, one per right coset
//! Hg, connected through shared sides, forming a closed disk that is hyperbolically convex. The
//! faces of the H-tiling are the images h·A, so there are |H| faces of |G:H| tiles each.
//!
//! Convexity is decided combinatorially: at a point of a corner of order k the tiles of A form one
//! arc of at most k tiles (inner angle ≤ π) or all 2k tiles (an interior point), and the region is
//! a disk (χ = 1). A locally convex disk develops into the hyperbolic plane as a convex polygon.
//!
//! Enumeration grows regions breadth first from the identity tile (every region has an H-image
//! holding it): layer by layer, each tile next to the last layer is taken or left out for good,
//! so every region comes out exactly once, and partial regions whose corners can no longer be
//! convex are cut off early.

use crate::allowance::{past, spend};
use crate::group::{Element, IDENTITY, Subgroup};
use crate::surface::Surface;
use serde::Serialize;
use std::time::Instant;
use thiserror::Error;

/// A fundamental region: its tiles in the order they were grown (identity first).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Region {
    /// The region's tiles, one from each right coset Hg, identity first.
    pub tiles: Vec<Element>,
}

/// Bounds on one enumeration.
#[derive(Clone, Copy, Debug)]
pub struct RegionLimits {
    /// Stop after this many regions.
    pub max_regions: usize,
    /// Stop after this many take-or-leave decisions (the search is exponential in |A|).
    pub max_steps: u64,
    /// Stop then, whatever the steps (read every 1024 steps, which spend as many work units).
    pub deadline: Option<Instant>,
}

impl Default for RegionLimits {
    fn default() -> Self {
        RegionLimits {
            max_regions: 1,
            max_steps: 2_000_000,
            deadline: None,
        }
    }
}

/// The regions found, and whether the search ran to its end (no region missed).
#[derive(Clone, Debug)]
pub struct RegionSearch {
    /// The convex fundamental regions found, in the order found.
    pub regions: Vec<Region>,
    /// The search ran to its end, so no region was missed.
    pub exhausted: bool,
    /// Search steps spent (tiles taken or left out).
    pub steps: u64,
}

/// Why a set of tiles is not a convex fundamental region.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum RegionDefect {
    /// The set does not hold one tile per right coset of H.
    #[error("holds {found} tiles, |G:H| = {needed}")]
    WrongSize {
        /// Tiles in the set.
        found: usize,
        /// Tiles a region needs: the index |G:H|.
        needed: usize,
    },
    /// Two tiles (`.0`, `.1`) of the set lie in one right coset of H.
    #[error("tiles {0} and {1} lie in the same right coset of H")]
    SameCoset(Element, Element),
    /// Tile `.0` is outside the allowed tiles (a target's region must lie on one wall).
    #[error("tile {0} is not allowed")]
    NotAllowed(Element),
    /// The tiles are not connected through shared sides.
    #[error("not connected through shared sides")]
    Disconnected,
    /// At some corner point the region's tiles form neither one arc of angle ≤ π nor a full
    /// disk about it.
    #[error("at corner {corner} of tile {tile} the region is not one arc of angle ≤ π")]
    NotConvex {
        /// The corner (polygon corner index) of `tile` at the offending point.
        corner: usize,
        /// A region tile at the point.
        tile: Element,
    },
    /// The region's Euler characteristic (`.0`) is not 1.
    #[error("not a disk: χ = {0}")]
    NotDisk(i64),
}

/// Tile state during the search (tiles outside the allowed ones are left from the start).
#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    Open,
    Taken,
    Left,
}

/// Where each tile sits around the points of each corner type.
struct CornerCycles {
    /// `point[c][t]`: the point of corner c at tile t.
    point: Vec<Vec<u32>>,
    /// `cycle[c][point]`: the 2k tiles around it in cyclic order.
    cycle: Vec<Vec<Vec<Element>>>,
    /// `position[c][t]`: where tile t sits in the cycle of its point of corner c.
    position: Vec<Vec<u32>>,
    /// Order k of each corner.
    order: Vec<usize>,
}

impl CornerCycles {
    fn new(surface: &Surface) -> CornerCycles {
        let n = surface.tiles();
        let corners = surface.polygon.corners.len();
        let mut point = vec![vec![u32::MAX; n]; corners];
        let mut position = vec![vec![0; n]; corners];
        let mut cycle = vec![Vec::new(); corners];
        for c in 0..corners {
            for t in 0..n as Element {
                if point[c][t as usize] != u32::MAX {
                    continue;
                }
                let around = surface.tiles_around(t, c);
                let id = cycle[c].len() as u32;
                for (i, &x) in around.iter().enumerate() {
                    point[c][x as usize] = id;
                    position[c][x as usize] = i as u32;
                }
                cycle[c].push(around);
            }
        }
        let order = surface
            .polygon
            .corners
            .iter()
            .map(|c| c.order as usize)
            .collect();
        CornerCycles {
            point,
            cycle,
            position,
            order,
        }
    }
}

/// How the tiles around one point can still end: as one arc of ≤ k tiles (inner angle ≤ π), only
/// as all 2k tiles (an interior point), or not at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PointFate {
    Arc,
    FullCircle,
    Impossible,
}

/// The fate of one point, from the taken and blocked positions around it (blocked tiles can never
/// join the region; open ones may).
#[cfg(test)]
fn point_fate(taken: &[bool], blocked: &[bool], k: usize) -> PointFate {
    point_fate_by(taken.len(), k, |i| taken[i], |i| blocked[i])
}

/// [`point_fate`] over positions 0..len read through `taken` and `blocked`, in one pass: the
/// complement of the arc must be one gap between taken positions holding every blocked one.
fn point_fate_by(
    len: usize,
    k: usize,
    taken: impl Fn(usize) -> bool,
    blocked: impl Fn(usize) -> bool,
) -> PointFate {
    let Some(start) = (0..len).find(|&i| taken(i)) else {
        return PointFate::Arc;
    };
    let (mut count, mut blocked_total, mut blocked_taken) = (0, 0, false);
    let (mut longest_gap, mut blocked_gaps, mut blocked_gap) = (0, 0, 0);
    let (mut gap, mut gap_blocked) = (0, false);
    // from the position after `start` round to `start` itself, so the last gap is closed too
    // (two ranges, not a remainder per position: a division costs more than the rest of a step)
    for i in (start + 1..len).chain(0..=start) {
        let is_blocked = blocked(i);
        blocked_total += is_blocked as usize;
        if !taken(i) {
            gap += 1;
            gap_blocked |= is_blocked;
            continue;
        }
        count += 1;
        blocked_taken |= is_blocked;
        if gap > 0 {
            longest_gap = longest_gap.max(gap);
            if gap_blocked {
                blocked_gaps += 1;
                blocked_gap = gap;
            }
            (gap, gap_blocked) = (0, false);
        }
    }
    let full = if blocked_total == 0 {
        PointFate::FullCircle
    } else {
        PointFate::Impossible
    };
    if count > k {
        return full;
    }
    let best_gap = match (blocked_taken, blocked_gaps) {
        (false, 0) => longest_gap,
        (false, 1) => blocked_gap,
        _ => 0,
    };
    if best_gap > 0 && len - best_gap <= k {
        PointFate::Arc
    } else {
        full
    }
}

/// Can the point still end convex (as an arc or as the full circle)?
#[cfg(test)]
fn arc_feasible(taken: &[bool], blocked: &[bool], k: usize) -> bool {
    point_fate(taken, blocked, k) != PointFate::Impossible
}

struct Search<'a> {
    surface: &'a Surface,
    accept: &'a dyn Fn(&[Element]) -> bool,
    cycles: CornerCycles,
    coset_of: Vec<u32>,
    /// `neighbours[t * sides + j]`: the tile across side j of tile t, read once per walk step.
    neighbours: Vec<Element>,
    needed: usize,
    state: Vec<State>,
    coset_taken: Vec<bool>,
    taken: usize,
    order: Vec<Element>,
    limits: RegionLimits,
    steps: u64,
    aborted: bool,
    found: Vec<Region>,
    /// Taken tiles around each point of each corner.
    taken_at: Vec<Vec<u32>>,
    /// Runs of consecutive taken tiles around each point of each corner: a point whose taken
    /// tiles are one run of ≤ k is an arc whatever is blocked, so its 2k tiles need no scan.
    runs_at: Vec<Vec<u32>>,
    /// Stamps of the reachability walk: per tile and per coset (also read by the full-circle
    /// test); and of a leaf's check, per point of each corner.
    seen: Vec<u32>,
    coset_seen: Vec<u32>,
    point_seen: Vec<Vec<u32>>,
    generation: u32,
    /// The reachability walk's stack, kept between walks so no walk allocates.
    scratch_stack: Vec<Element>,
    /// Stamps of the frontier being built (per tile), so building one is linear in its size.
    in_frontier: Vec<u32>,
    frontier_generation: u32,
    /// Frontier and next-layer buffers, one pair per layer depth in use, reused across layers.
    layer_buffers: Vec<(Vec<Element>, Vec<Element>)>,
}

impl<'a> Search<'a> {
    /// A search with nothing taken yet: tiles outside `allowed` left from the start.
    fn new(
        surface: &'a Surface,
        h: &Subgroup,
        allowed: Option<&[bool]>,
        limits: RegionLimits,
        accept: &'a dyn Fn(&[Element]) -> bool,
    ) -> Search<'a> {
        let n = surface.tiles();
        let cosets = surface.group.right_cosets(h);
        let state = match allowed {
            None => vec![State::Open; n],
            Some(a) => a
                .iter()
                .map(|&ok| if ok { State::Open } else { State::Left })
                .collect(),
        };
        let neighbours = (0..n as Element)
            .flat_map(|t| {
                surface
                    .polygon
                    .sides
                    .iter()
                    .map(move |&s| surface.group.right(t, s))
            })
            .collect();
        let mut search = Search {
            surface,
            accept,
            cycles: CornerCycles::new(surface),
            coset_of: cosets.class_of,
            neighbours,
            needed: cosets.classes,
            state,
            coset_taken: vec![false; cosets.classes],
            taken: 0,
            order: Vec::new(),
            limits,
            steps: 0,
            aborted: false,
            found: Vec::new(),
            taken_at: Vec::new(),
            runs_at: Vec::new(),
            seen: vec![0; n],
            coset_seen: vec![0; cosets.classes],
            point_seen: Vec::new(),
            generation: 0,
            scratch_stack: Vec::new(),
            in_frontier: vec![0; n],
            frontier_generation: 0,
            layer_buffers: Vec::new(),
        };
        search.taken_at = search
            .cycles
            .cycle
            .iter()
            .map(|c| vec![0; c.len()])
            .collect();
        search.runs_at = search.taken_at.clone();
        search.point_seen = search.taken_at.clone();
        search
    }

    fn count_taken(&mut self, t: Element, delta: i32) {
        for c in 0..self.cycles.order.len() {
            let point = self.cycles.point[c][t as usize] as usize;
            self.taken_at[c][point] = (self.taken_at[c][point] as i32 + delta) as u32;
            // t's neighbours around the point: with both untaken t is a run of its own, with
            // one taken it lengthens a run, with both it joins two
            let around = &self.cycles.cycle[c][point];
            let (len, i) = (around.len(), self.cycles.position[c][t as usize] as usize);
            let taken = |j: usize| self.state[around[j] as usize] == State::Taken;
            let before = if i == 0 { len - 1 } else { i - 1 };
            let after = if i + 1 == len { 0 } else { i + 1 };
            let joined = taken(before) as i32 + taken(after) as i32;
            let runs = &mut self.runs_at[c][point];
            *runs = (*runs as i32 + delta * (1 - joined)) as u32;
        }
    }

    fn blocked(&self, t: Element) -> bool {
        let s = self.state[t as usize];
        s == State::Left
            || (s == State::Open && self.coset_taken[self.coset_of[t as usize] as usize])
    }

    /// The tiles across the sides of tile t.
    fn neighbours(&self, t: Element) -> &[Element] {
        let sides = self.surface.polygon.sides.len();
        &self.neighbours[t as usize * sides..(t as usize + 1) * sides]
    }

    /// Every point at tile t can still become convex.
    fn corners_feasible(&mut self, t: Element) -> bool {
        for c in 0..self.cycles.order.len() {
            let point = self.cycles.point[c][t as usize] as usize;
            // no taken tile, or one run of ≤ k, is an arc: only other points need a look
            let (taken, k) = (self.taken_at[c][point] as usize, self.cycles.order[c]);
            let one_arc = taken == 0 || (self.runs_at[c][point] == 1 && taken <= k);
            // past k tiles only the full circle is left, which a tile left out there rules out
            if taken > k && self.state[t as usize] == State::Left {
                return false;
            }
            if !one_arc && !self.point_feasible(c, point) {
                return false;
            }
        }
        true
    }

    fn point_feasible(&mut self, c: usize, point: usize) -> bool {
        let k = self.cycles.order[c];
        let around = &self.cycles.cycle[c][point];
        let fate = point_fate_by(
            around.len(),
            k,
            |i| self.state[around[i] as usize] == State::Taken,
            |i| self.blocked(around[i]),
        );
        if fate != PointFate::FullCircle {
            return fate == PointFate::Arc;
        }
        // the full circle: the open tiles must lie in distinct untaken cosets
        self.generation += 1;
        let around = &self.cycles.cycle[c][point];
        around
            .iter()
            .filter(|&&x| self.state[x as usize] == State::Open)
            .all(|&x| {
                let coset = self.coset_of[x as usize] as usize;
                std::mem::replace(&mut self.coset_seen[coset], self.generation) != self.generation
            })
    }

    fn decide(&mut self, frontier: &[Element], i: usize, added: &mut Vec<Element>) {
        if self.aborted || self.found.len() >= self.limits.max_regions {
            return;
        }
        self.steps += 1;
        if self.steps > self.limits.max_steps {
            self.aborted = true;
            return;
        }
        if self.steps.is_multiple_of(1024) {
            spend(1024);
            if past(self.limits.deadline) {
                self.aborted = true;
                return;
            }
        }
        if i == frontier.len() {
            self.next_layer(added);
            return;
        }
        let t = frontier[i];
        let coset = self.coset_of[t as usize] as usize;
        if !self.coset_taken[coset] && self.taken < self.needed {
            self.state[t as usize] = State::Taken;
            self.coset_taken[coset] = true;
            self.taken += 1;
            self.order.push(t);
            self.count_taken(t, 1);
            if self.corners_feasible(t) {
                added.push(t);
                self.decide(frontier, i + 1, added);
                added.pop();
            }
            self.count_taken(t, -1);
            self.order.pop();
            self.taken -= 1;
            self.coset_taken[coset] = false;
        }
        self.state[t as usize] = State::Left;
        if self.corners_feasible(t) {
            self.decide(frontier, i + 1, added);
        }
        self.state[t as usize] = State::Open;
    }

    fn next_layer(&mut self, added: &[Element]) {
        if added.is_empty() {
            if self.taken == self.needed && self.is_disk() && (self.accept)(&self.order) {
                self.found.push(Region {
                    tiles: self.order.clone(),
                });
            }
            return;
        }
        if !self.enough_cosets_reachable(added) {
            return;
        }
        let (mut frontier, mut next) = self.layer_buffers.pop().unwrap_or_default();
        frontier.clear();
        next.clear();
        self.frontier_generation += 1;
        for &t in added {
            for j in 0..self.surface.polygon.sides.len() {
                let x = self.neighbours(t)[j];
                if self.state[x as usize] == State::Open
                    && self.in_frontier[x as usize] != self.frontier_generation
                {
                    self.in_frontier[x as usize] = self.frontier_generation;
                    frontier.push(x);
                }
            }
        }
        self.decide(&frontier, 0, &mut next);
        self.layer_buffers.push((frontier, next));
    }

    /// Can the region still grow to every coset? Only open tiles reachable from the last layer
    /// through open tiles of untaken cosets can join.
    fn enough_cosets_reachable(&mut self, added: &[Element]) -> bool {
        let missing = self.needed - self.taken;
        if missing == 0 {
            return true;
        }
        self.generation += 1;
        let mut stack = std::mem::take(&mut self.scratch_stack);
        stack.clear();
        stack.extend_from_slice(added);
        for &t in added {
            self.seen[t as usize] = self.generation;
        }
        let enough = self.walk_to_cosets(&mut stack, missing);
        self.scratch_stack = stack;
        enough
    }

    /// Stamps tile x seen in this walk: true when it is an open tile of an untaken coset (the
    /// walk goes on through it), whose coset is counted the first time.
    fn visit(&mut self, x: usize, cosets: &mut usize) -> bool {
        let generation = self.generation;
        // a tile of a taken coset is stamped too, so it is looked at once
        if std::mem::replace(&mut self.seen[x], generation) == generation
            || self.state[x] != State::Open
        {
            return false;
        }
        let coset = self.coset_of[x] as usize;
        if self.coset_taken[coset] {
            return false;
        }
        if std::mem::replace(&mut self.coset_seen[coset], generation) != generation {
            *cosets += 1;
        }
        true
    }

    /// The walk of [`Search::enough_cosets_reachable`] from the tiles on `stack`: true as soon
    /// as `missing` untaken cosets have been seen.
    fn walk_to_cosets(&mut self, stack: &mut Vec<Element>, missing: usize) -> bool {
        let sides = self.surface.polygon.sides.len();
        let mut cosets = 0;
        while let Some(t) = stack.pop() {
            for j in 0..sides {
                let x = self.neighbours[t as usize * sides + j];
                if self.visit(x as usize, &mut cosets) {
                    if cosets >= missing {
                        return true;
                    }
                    stack.push(x);
                }
            }
        }
        false
    }

    /// The finished region is convex at every corner and χ = 1, read from the counts kept per
    /// point (so a leaf costs the region's size, not the surface's): with nothing open, a
    /// point's taken tiles are one arc of ≤ k tiles or all 2k.
    fn is_disk(&mut self) -> bool {
        self.generation += 1;
        let generation = self.generation;
        let mut points = 0i64;
        for &t in &self.order {
            for c in 0..self.cycles.order.len() {
                let point = self.cycles.point[c][t as usize] as usize;
                if std::mem::replace(&mut self.point_seen[c][point], generation) == generation {
                    continue;
                }
                points += 1;
                let (taken, k) = (self.taken_at[c][point] as usize, self.cycles.order[c]);
                let arc = self.runs_at[c][point] == 1 && taken <= k;
                if !arc && taken != 2 * k {
                    return false;
                }
            }
        }
        let tiles = self.order.len();
        let shared = self
            .order
            .iter()
            .flat_map(|&t| self.neighbours(t))
            .filter(|&&x| self.state[x as usize] == State::Taken)
            .count();
        let edges = tiles * self.surface.polygon.sides.len() - shared / 2;
        points - edges as i64 + tiles as i64 == 1
    }
}

/// At every corner point of the region its tiles form one arc of ≤ k tiles, or all 2k.
fn convex_at_every_corner(
    cycles: &CornerCycles,
    tiles: &[Element],
    inside: &[bool],
) -> Result<(), RegionDefect> {
    // each point once, at the first of its tiles: a point of order k has up to 2k of them
    let mut checked: Vec<Vec<bool>> = cycles.cycle.iter().map(|c| vec![false; c.len()]).collect();
    for &t in tiles {
        for (c, &order) in cycles.order.iter().enumerate() {
            let point = cycles.point[c][t as usize] as usize;
            if std::mem::replace(&mut checked[c][point], true) {
                continue;
            }
            let around = &cycles.cycle[c][point];
            let inside_at = |i: usize| inside[around[i] as usize];
            let fate = point_fate_by(around.len(), order, inside_at, |i| !inside_at(i));
            if fate == PointFate::Impossible {
                return Err(RegionDefect::NotConvex { corner: c, tile: t });
            }
        }
    }
    Ok(())
}

/// χ of the closed region made of the given tiles: points − sides + tiles.
fn region_euler_characteristic(
    surface: &Surface,
    cycles: &CornerCycles,
    tiles: &[Element],
    inside: &[bool],
) -> i64 {
    let sides = &surface.polygon.sides;
    let mut shared = 0usize;
    for &t in tiles {
        for &s in sides {
            if inside[surface.group.right(t, s) as usize] {
                shared += 1;
            }
        }
    }
    let edges = tiles.len() * sides.len() - shared / 2;
    let mut points = 0usize;
    for point in &cycles.point {
        let mut seen: Vec<u32> = tiles.iter().map(|&t| point[t as usize]).collect();
        seen.sort_unstable();
        seen.dedup();
        points += seen.len();
    }
    points as i64 - edges as i64 + tiles.len() as i64
}

/// Enumerates the convex fundamental regions of H holding the identity tile, breadth first;
/// `allowed` restricts the tiles (a target's region lies on one wall).
pub fn regions(
    surface: &Surface,
    h: &Subgroup,
    allowed: Option<&[bool]>,
    limits: RegionLimits,
) -> RegionSearch {
    regions_where(surface, h, allowed, limits, &|_| true)
}

/// As [`regions`], keeping only the regions `accept` takes (in growth order, identity first).
pub fn regions_where(
    surface: &Surface,
    h: &Subgroup,
    allowed: Option<&[bool]>,
    limits: RegionLimits,
    accept: &dyn Fn(&[Element]) -> bool,
) -> RegionSearch {
    let mut search = Search::new(surface, h, allowed, limits, accept);
    if search.state[IDENTITY as usize] == State::Open {
        let mut added = Vec::new();
        search.decide(&[IDENTITY], 0, &mut added);
    }
    let full = search.found.len() >= limits.max_regions;
    RegionSearch {
        exhausted: !search.aborted && !full,
        steps: search.steps,
        regions: search.found,
    }
}

/// Checks that the tiles form a convex fundamental region of H (within the allowed tiles).
pub fn check_region(
    surface: &Surface,
    h: &Subgroup,
    tiles: &[Element],
    allowed: Option<&[bool]>,
) -> Result<(), RegionDefect> {
    let n = surface.tiles();
    let cosets = surface.group.right_cosets(h);
    if tiles.len() != cosets.classes {
        return Err(RegionDefect::WrongSize {
            found: tiles.len(),
            needed: cosets.classes,
        });
    }
    let mut owner = vec![None; cosets.classes];
    let mut inside = vec![false; n];
    for &t in tiles {
        if allowed.is_some_and(|a| !a[t as usize]) {
            return Err(RegionDefect::NotAllowed(t));
        }
        let c = cosets.class_of[t as usize] as usize;
        if let Some(other) = owner[c] {
            return Err(RegionDefect::SameCoset(other, t));
        }
        owner[c] = Some(t);
        inside[t as usize] = true;
    }
    // connected through shared sides
    let mut reached = vec![false; n];
    let mut stack = vec![tiles[0]];
    reached[tiles[0] as usize] = true;
    let mut count = 1;
    while let Some(t) = stack.pop() {
        for &s in &surface.polygon.sides {
            let x = surface.group.right(t, s);
            if inside[x as usize] && !reached[x as usize] {
                reached[x as usize] = true;
                count += 1;
                stack.push(x);
            }
        }
    }
    if count != tiles.len() {
        return Err(RegionDefect::Disconnected);
    }
    let cycles = CornerCycles::new(surface);
    convex_at_every_corner(&cycles, tiles, &inside)?;
    let chi = region_euler_characteristic(surface, &cycles, tiles, &inside);
    if chi != 1 {
        return Err(RegionDefect::NotDisk(chi));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::{Catalogue, MapRef};
    use crate::polyhedral::search::Random;
    use proptest::prelude::*;

    /// A connected set of `size` tiles grown from tile 0 by seeded random steps across sides.
    fn random_connected_tiles(surface: &Surface, size: usize, seed: u64) -> Vec<Element> {
        let mut random = Random(seed);
        let mut tiles = vec![IDENTITY];
        while tiles.len() < size {
            let t = tiles[random.below(tiles.len())];
            let sides = &surface.polygon.sides;
            let x = surface.group.right(t, sides[random.below(sides.len())]);
            if !tiles.contains(&x) {
                tiles.push(x);
            }
        }
        tiles
    }

    /// The search's leaf check, read from the counts it keeps per point, agrees with the
    /// from-scratch check (convex at every corner, χ = 1) on random connected tile sets of the
    /// maps of genus 2 and 3, and both answers occur.
    #[test]
    fn the_leaf_check_from_counts_agrees_with_the_check_from_scratch() {
        let (mut disks, mut others) = (0, 0);
        let maps = Catalogue::shipped()
            .entries
            .iter()
            .filter(|e| (2..=3).contains(&e.genus));
        for (m, entry) in maps.enumerate() {
            let map = MapRef {
                entry,
                dual: false,
                mirror: false,
            };
            let surface = Surface::regular(map).unwrap();
            let trivial = surface.group.subgroup(&[]);
            for seed in 0..40u64 {
                let size = 1 + (seed as usize * 7 + m) % 16;
                let tiles = random_connected_tiles(&surface, size, seed + 1000 * m as u64);
                let accept = |_: &[Element]| true;
                let limits = RegionLimits::default();
                let mut search = Search::new(&surface, &trivial, None, limits, &accept);
                for &t in &tiles {
                    search.state[t as usize] = State::Taken;
                    search.count_taken(t, 1);
                    search.order.push(t);
                }
                let inside: Vec<bool> = search.state.iter().map(|&s| s == State::Taken).collect();
                let cycles = &search.cycles;
                let from_scratch = convex_at_every_corner(cycles, &tiles, &inside).is_ok()
                    && region_euler_characteristic(&surface, cycles, &tiles, &inside) == 1;
                assert_eq!(
                    search.is_disk(),
                    from_scratch,
                    "{} tiles {tiles:?}",
                    entry.name
                );
                *if from_scratch {
                    &mut disks
                } else {
                    &mut others
                } += 1;
            }
        }
        assert!(disks > 0 && others > 0, "{disks} disks, {others} others");
    }

    /// Brute force: some way of taking open tiles leaves one arc of ≤ k tiles, or the full circle.
    fn completable(taken: &[bool], blocked: &[bool], k: usize) -> bool {
        let len = taken.len();
        let open: Vec<usize> = (0..len).filter(|&i| !taken[i] && !blocked[i]).collect();
        (0u32..1 << open.len()).any(|choice| {
            let mut inside = taken.to_vec();
            for (bit, &i) in open.iter().enumerate() {
                if choice & (1 << bit) != 0 {
                    inside[i] = true;
                }
            }
            let count = inside.iter().filter(|&&x| x).count();
            // one arc: at most one place where the circle steps from outside to inside
            let starts = (0..len)
                .filter(|&i| inside[i] && !inside[(i + len - 1) % len])
                .count();
            count == len || count == 0 || (starts == 1 && count <= k)
        })
    }

    proptest! {
        #[test]
        fn arc_test_agrees_with_brute_force(k in 2usize..=6, bits in any::<u32>(), block in any::<u32>()) {
            let len = 2 * k;
            let taken: Vec<bool> = (0..len).map(|i| bits & (1 << i) != 0).collect();
            let blocked: Vec<bool> = (0..len).map(|i| !taken[i] && block & (1 << i) != 0).collect();
            prop_assert_eq!(arc_feasible(&taken, &blocked, k), completable(&taken, &blocked, k));
        }
    }

    fn bits(s: &str) -> Vec<bool> {
        s.chars().map(|c| c == '1').collect()
    }

    #[test]
    fn arcs_of_at_most_k_tiles_or_the_full_circle() {
        // k = 3: six tiles around the point
        assert!(arc_feasible(&bits("111000"), &bits("000111"), 3));
        assert!(!arc_feasible(&bits("111100"), &bits("000011"), 3));
        assert!(arc_feasible(&bits("111111"), &bits("000000"), 3));
        // two arcs that cannot join without a blocked tile
        assert!(!arc_feasible(&bits("101000"), &bits("010111"), 3));
        // two arcs that can still join through an open tile
        assert!(arc_feasible(&bits("101000"), &bits("000111"), 3));
        // more than k taken and one blocked: no full circle
        assert!(!arc_feasible(&bits("111100"), &bits("000010"), 3));
        assert!(arc_feasible(&bits("000000"), &bits("111111"), 3));
    }
}
