//! Chain regions cut along paths: a fundamental region of H is the lift of the quotient sphere
//! S/H cut open along a tree through its cone points, and it reads as a chain polygon exactly
//! when that tree is a path. So walking simple paths through all cone points of the quotient's
//! tile graph yields every chain region made of whole tiles, convex or not — including the ones
//! whose cone vectors lie elsewhere in the braid orbit than the convex regions' vectors do.

use super::chain::{Chain, Regions, cone_order};
use crate::allowance::{past, spend};
use crate::group::{Element, Partition, Subgroup};
use crate::surface::Surface;
use std::collections::HashSet;
use std::time::Instant;

/// Bounds on the path walk (simple paths can be exponentially many).
#[derive(Clone, Copy, Debug)]
pub struct CutLimits {
    /// Most regions returned.
    pub max_regions: usize,
    /// Most path extensions tried.
    pub max_steps: u64,
    /// When to stop walking, whatever the steps.
    pub deadline: Option<Instant>,
}

impl Default for CutLimits {
    fn default() -> Self {
        CutLimits {
            max_regions: 256,
            max_steps: 2_000_000,
            deadline: None,
        }
    }
}

/// The quotient S/H as a graph: its points (H-orbits of tile corners) and sides (H-orbits of
/// tile sides), each side with its two end points.
struct Quotient {
    /// `side_of[i].class_of[t]`: the quotient side of side i of tile t (numbered per side).
    side_of: Vec<Partition>,
    side_base: Vec<usize>,
    /// Per quotient point, the (side, other end) pairs leaving it.
    adjacent: Vec<Vec<(usize, usize)>>,
    /// Per quotient point, whether it is a cone point (non-trivial stabiliser in H).
    cone: Vec<bool>,
    /// Right cosets Hg: a region holds one tile of each.
    cosets: Partition,
}

impl Quotient {
    /// S/H from the H-orbits of the points of each corner type (`point_of`).
    fn new(surface: &Surface, h: &Subgroup, point_of: &[Partition]) -> Quotient {
        let group = &surface.group;
        let corners = &surface.polygon.corners;
        let sides = &surface.polygon.sides;
        let l = sides.len();
        let side_of: Vec<Partition> = sides
            .iter()
            .map(|&s| group.double_cosets(h, &group.subgroup(&[group.generator(s)])))
            .collect();
        let bases = |parts: &[Partition]| -> Vec<usize> {
            parts
                .iter()
                .scan(0, |acc, p| {
                    let b = *acc;
                    *acc += p.classes;
                    Some(b)
                })
                .collect()
        };
        let point_base = bases(point_of);
        let side_base = bases(&side_of);
        let points: usize = point_of.iter().map(|p| p.classes).sum();
        let mut cone = vec![false; points];
        let mut checked = vec![false; points];
        let mut adjacent = vec![Vec::new(); points];
        let mut seen_side = HashSet::new();
        for t in 0..group.order() as Element {
            for k in 0..corners.len() {
                let p = point_base[k] + point_of[k].class_of[t as usize] as usize;
                if !checked[p] {
                    checked[p] = true;
                    cone[p] = cone_order(surface, h, t, k) > 1;
                }
            }
            for i in 0..l {
                let s = side_base[i] + side_of[i].class_of[t as usize] as usize;
                if !seen_side.insert(s) {
                    continue;
                }
                // Side i lies between corner i − 1 (sides i − 1, i) and corner i (sides i, i + 1).
                let before = (i + l - 1) % l;
                let a = point_base[before] + point_of[before].class_of[t as usize] as usize;
                let b = point_base[i] + point_of[i].class_of[t as usize] as usize;
                adjacent[a].push((s, b));
                if a != b {
                    adjacent[b].push((s, a));
                }
            }
        }
        Quotient {
            side_of,
            side_base,
            adjacent,
            cone,
            cosets: group.right_cosets(h),
        }
    }

    fn side(&self, t: Element, i: usize) -> usize {
        self.side_base[i] + self.side_of[i].class_of[t as usize] as usize
    }
}

/// Chain regions of H from simple paths through every cone point of S/H, each cone vector once.
pub fn cut_chains(
    surface: &Surface,
    h: &Subgroup,
    limits: CutLimits,
) -> Vec<(Vec<Element>, Chain)> {
    let reader = Regions::new(surface, h);
    let quotient = Quotient::new(surface, h, reader.point_orbits());
    let cones: Vec<usize> = (0..quotient.cone.len())
        .filter(|&p| quotient.cone[p])
        .collect();
    let mut out: Vec<(Vec<Element>, Chain)> = Vec::new();
    if cones.len() < 2 {
        return out;
    }
    let mut walk = PathWalk {
        quotient: &quotient,
        surface,
        reader: &reader,
        cones_total: cones.len(),
        on_path: vec![false; quotient.cone.len()],
        path_sides: Vec::new(),
        steps: 0,
        limits,
        seen_vectors: HashSet::new(),
        out: &mut out,
    };
    for &start in &cones {
        walk.on_path[start] = true;
        walk.extend(start, start, 1);
        walk.on_path[start] = false;
        if walk.done() {
            break;
        }
    }
    out
}

struct PathWalk<'a> {
    quotient: &'a Quotient,
    surface: &'a Surface,
    reader: &'a Regions<'a>,
    cones_total: usize,
    on_path: Vec<bool>,
    path_sides: Vec<usize>,
    steps: u64,
    limits: CutLimits,
    seen_vectors: HashSet<Vec<Element>>,
    out: &'a mut Vec<(Vec<Element>, Chain)>,
}

impl PathWalk<'_> {
    fn done(&self) -> bool {
        self.steps >= self.limits.max_steps
            || self.out.len() >= self.limits.max_regions
            || (self.steps.is_multiple_of(1024) && past(self.limits.deadline))
    }

    fn extend(&mut self, start: usize, at: usize, cones_on_path: usize) {
        if cones_on_path == self.cones_total {
            // Each path is met from both ends; keep the walk from the smaller end.
            if start < at {
                self.record();
            }
            return;
        }
        let q = self.quotient;
        for &(side, next) in &q.adjacent[at] {
            if self.done() {
                return;
            }
            if self.on_path[next] {
                continue;
            }
            self.steps += 1;
            if self.steps.is_multiple_of(1024) {
                spend(1024);
            }
            self.on_path[next] = true;
            self.path_sides.push(side);
            self.extend(start, next, cones_on_path + usize::from(q.cone[next]));
            self.path_sides.pop();
            self.on_path[next] = false;
        }
    }

    /// Lifts the quotient cut along the current path to tiles, and reads it as a chain.
    fn record(&mut self) {
        let group = &self.surface.group;
        let sides = &self.surface.polygon.sides;
        let cut: HashSet<usize> = self.path_sides.iter().copied().collect();
        let cosets = &self.quotient.cosets;
        let mut taken = vec![false; cosets.classes];
        let mut region: Vec<Element> = vec![0];
        taken[cosets.class_of[0] as usize] = true;
        let mut head = 0;
        while head < region.len() {
            let t = region[head];
            head += 1;
            for (i, &s) in sides.iter().enumerate() {
                if cut.contains(&self.quotient.side(t, i)) {
                    continue;
                }
                let next = group.right(t, s);
                let class = cosets.class_of[next as usize] as usize;
                if !taken[class] {
                    taken[class] = true;
                    region.push(next);
                }
            }
        }
        if region.len() != cosets.classes {
            return;
        }
        if let Ok(c) = self.reader.chain(&region)
            && self.seen_vectors.insert(c.rotations.clone())
        {
            self.out.push((region, c));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::target::{TargetLimits, target_by_id, targets};

    /// Every cut region of every target up to genus 5 is a fundamental region that closes as a
    /// chain: one tile per right coset, a boundary meeting each point once, rotations of the
    /// signature's orders whose product is 1 and which generate H.
    #[test]
    fn cut_regions_are_chain_fundamental_regions() {
        let catalogue = Catalogue::shipped();
        let limits = TargetLimits {
            min_genus: 2,
            max_genus: 5,
            ..Default::default()
        };
        let (all, _) = targets(catalogue, &limits);
        assert!(all.len() > 50, "{} targets", all.len());
        let mut regions = 0;
        for t in &all {
            let (ts, target) = target_by_id(catalogue, &t.id, &limits).unwrap();
            let h = &target.subgroup;
            let group = &ts.surface.group;
            let cosets = group.right_cosets(h);
            let found = cut_chains(
                &ts.surface,
                h,
                CutLimits {
                    max_regions: 8,
                    max_steps: 20_000,
                    deadline: None,
                },
            );
            for (region, c) in &found {
                let mut classes: Vec<u32> = region
                    .iter()
                    .map(|&x| cosets.class_of[x as usize])
                    .collect();
                classes.sort_unstable();
                classes.dedup();
                assert_eq!(classes.len(), cosets.classes, "{}", t.id);
                assert_eq!(region.len(), cosets.classes, "{}", t.id);
                let mut orders = c.orders.clone();
                orders.sort_unstable();
                let mut expected = target.cone_orders.clone();
                expected.sort_unstable();
                assert_eq!(orders, expected, "{}", t.id);
                let product = c.rotations.iter().fold(0, |x, &y| group.mul(x, y));
                assert_eq!(product, 0, "{}", t.id);
                assert_eq!(group.subgroup(&c.rotations).order(), h.order(), "{}", t.id);
                regions += 1;
            }
        }
        assert!(regions > 100, "{regions} cut regions");
    }
}
