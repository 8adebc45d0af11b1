//! Face colourings (docs/design.md §9): faces coloured by the left cosets gK of a subgroup K that
//! contains the face stabiliser <a, b>. Faces across an edge (flags g and g·c) get the colours gK
//! and gcK, which differ exactly when c ∉ K, i.e. when K is proper (G = <a, b, c>): so every proper
//! K ⊇ <a, b> colours properly, and the fewest colours come from the largest such K. The search
//! tries <a, b, x> for one x from each double coset of <a, b>, then grows the best few greedily.
//! A pure function of the group, shared by every later stage.

use crate::group::{Element, Group, Subgroup};
use std::collections::HashSet;

/// A colour for every face and flag.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaceColouring {
    /// The number of colours: the index |G : K|.
    pub colours: usize,
    /// By face number: the class of `group.generator_cosets(&[a, b])`.
    pub colour_of_face: Vec<u32>,
    /// By flag: the number of its coset gK, the colour of the face it lies in.
    pub colour_of_flag: Vec<u32>,
    /// Generators of K (a, b and the elements added to them).
    pub subgroup_generators: Vec<Element>,
    /// |K|, the order of the colouring subgroup.
    pub subgroup_order: usize,
}

/// How many of the largest subgroups <a, b, x> are grown further.
const GROWN: usize = 6;
/// A bound on the subgroups generated in one search (each costs O(|G|)).
const BUDGET: usize = 6000;

/// The colouring with the fewest colours the search finds (one colour per face if the face
/// stabiliser is maximal or the whole group).
pub fn face_colouring(group: &Group) -> FaceColouring {
    face_colourings(group).swap_remove(0)
}

/// Colourings with different numbers of colours the search met, fewest colours first; the last
/// is one colour per face.
pub fn face_colourings(group: &Group) -> Vec<FaceColouring> {
    let n = group.order();
    let (a, b) = (group.generator(0), group.generator(1));
    let face = group.subgroup(&[a, b]);
    let mut found: Vec<Subgroup> = Vec::new();
    if face.order() < n {
        let mut seen: HashSet<Vec<Element>> = HashSet::new();
        let mut budget = BUDGET;
        let mut singles: Vec<Subgroup> = Vec::new();
        for x in double_coset_representatives(group, &face) {
            if budget == 0 {
                break;
            }
            budget -= 1;
            let k = group.subgroup(&[a, b, x]);
            if k.order() < n && seen.insert(key(&k)) {
                singles.push(k);
            }
        }
        singles.sort_by_key(|k| std::cmp::Reverse(k.order()));
        for start in singles.iter().take(GROWN) {
            let mut k = start.clone();
            while budget > 0 {
                let Some(bigger) = grow(group, &k, &mut budget) else {
                    break;
                };
                if seen.insert(key(&bigger)) {
                    found.push(bigger.clone());
                }
                k = bigger;
            }
        }
        found.extend(singles);
    }
    found.push(face);
    found.sort_by_key(|k| std::cmp::Reverse(k.order()));
    found.dedup_by_key(|k| k.order());
    let faces = group.generator_cosets(&[0, 1]);
    found
        .into_iter()
        .map(|k| colouring_by(group, &k, &faces.class_of))
        .collect()
}

/// The largest proper subgroup <K, y> over one y from each double coset KyK outside K.
fn grow(group: &Group, k: &Subgroup, budget: &mut usize) -> Option<Subgroup> {
    let n = group.order();
    let mut best: Option<Subgroup> = None;
    for y in double_coset_representatives(group, k) {
        if *budget == 0 {
            break;
        }
        *budget -= 1;
        let mut gens = k.generators.clone();
        gens.push(y);
        let bigger = group.subgroup(&gens);
        if bigger.order() < n && best.as_ref().is_none_or(|b| bigger.order() > b.order()) {
            best = Some(bigger);
        }
    }
    best
}

/// One element from each double coset HgH other than H itself.
fn double_coset_representatives(group: &Group, h: &Subgroup) -> Vec<Element> {
    let classes = group.double_cosets(h, h);
    let mut first = vec![false; classes.classes];
    let mut reps = Vec::new();
    for (x, &c) in classes.class_of.iter().enumerate() {
        if !first[c as usize] {
            first[c as usize] = true;
            if !h.contains(x as Element) {
                reps.push(x as Element);
            }
        }
    }
    reps
}

fn key(k: &Subgroup) -> Vec<Element> {
    let mut elements = k.elements.clone();
    elements.sort_unstable();
    elements
}

fn colouring_by(group: &Group, k: &Subgroup, face_of_flag: &[u32]) -> FaceColouring {
    let cosets = group.left_cosets(k);
    let faces = face_of_flag
        .iter()
        .map(|&f| f as usize)
        .max()
        .map_or(0, |m| m + 1);
    let mut colour_of_face = vec![0; faces];
    for (flag, &f) in face_of_flag.iter().enumerate() {
        colour_of_face[f as usize] = cosets.class_of[flag];
    }
    FaceColouring {
        colours: cosets.classes,
        colour_of_face,
        colour_of_flag: cosets.class_of,
        subgroup_generators: k.generators.clone(),
        subgroup_order: k.order(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;

    fn group(name: &str) -> Group {
        RegularMap::build(Catalogue::shipped().find(name).unwrap())
            .unwrap()
            .group
    }

    /// Proper, constant on faces, and coloured by cosets of a subgroup holding a and b.
    fn check(g: &Group, c: &FaceColouring, name: &str) {
        let faces = g.generator_cosets(&[0, 1]);
        assert_eq!(c.colour_of_flag.len(), g.order());
        for x in 0..g.order() as Element {
            let colour = c.colour_of_flag[x as usize];
            assert_eq!(
                colour,
                c.colour_of_face[faces.class_of[x as usize] as usize]
            );
            if faces.classes > 1 {
                assert_ne!(colour, c.colour_of_flag[g.right(x, 2) as usize], "{name}");
            }
        }
        let k = g.subgroup(&c.subgroup_generators);
        assert!(k.contains(g.generator(0)) && k.contains(g.generator(1)));
        assert_eq!(c.colours * k.order(), g.order(), "{name}");
    }

    #[test]
    fn colourings_are_proper_across_many_maps() {
        let cat = Catalogue::shipped();
        let names: Vec<String> = cat
            .conder_reflexible()
            .filter(|e| e.genus <= 6)
            .map(|e| e.name.clone())
            .chain(["cube", "tetrahedron", "T44-2-0", "T36-1-1", "dihedron-5"].map(String::from))
            .collect();
        for name in &names {
            let g = group(name);
            let all = face_colourings(&g);
            for c in &all {
                check(&g, c, name);
            }
            let faces = g.generator_cosets(&[0, 1]).classes;
            assert_eq!(all.last().unwrap().colours, faces);
            assert!(all.windows(2).all(|w| w[0].colours < w[1].colours));
        }
    }

    #[test]
    fn the_greedy_search_matches_an_exhaustive_one_on_small_maps() {
        // Every K = <a, b, x, y> over all pairs of double coset representatives, then grown to
        // a maximal subgroup: the fewest colours must equal the greedy search's.
        let cat = Catalogue::shipped();
        for entry in cat.conder_reflexible().filter(|e| e.genus <= 4) {
            for dual in [false, true] {
                let map = crate::catalog::MapRef { entry, dual };
                let g = RegularMap::build(map).unwrap().group;
                let n = g.order();
                let (a, b) = (g.generator(0), g.generator(1));
                let face = g.subgroup(&[a, b]);
                let reps = double_coset_representatives(&g, &face);
                let mut best = face.order();
                for (i, &x) in reps.iter().enumerate() {
                    for &y in &reps[i..] {
                        let mut k = g.subgroup(&[a, b, x, y]);
                        if k.order() == n {
                            continue;
                        }
                        let mut budget = usize::MAX;
                        while let Some(bigger) = grow(&g, &k, &mut budget) {
                            k = bigger;
                        }
                        best = best.max(k.order());
                    }
                }
                assert_eq!(face_colouring(&g).colours, n / best, "{}", map.name());
            }
        }
    }

    #[test]
    fn the_hurwitz_map_of_genus_7_needs_28_colours() {
        // R7.1 (Hurwitz, PSL(2,8)): the largest subgroup over <a, b> ≅ S3 is D18 × C2, index 28.
        assert_eq!(face_colouring(&group("R7.1")).colours, 28);
    }
}
