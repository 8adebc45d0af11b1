//! Matching (docs/design.md §7): which targets a map could be drawn on. Targets are indexed by
//! (genus, |H|, signature, fingerprint); a map's subgroups H_S of G_S⁺ (up to conjugacy in G_S⁺)
//! are looked up in that index. A match is only a promise: the alignment proves it.

use crate::catalog::{Catalogue, MapRef};
use crate::chiral::{ChiralMap, X, Y, column_word};
use crate::factor::{self, SubgroupLimits, subgroup_classes};
use crate::group::{EnumerationLimits, Fingerprint, Gen, Group, Subgroup, Word};
use crate::surface::Surface;
use crate::target::{self, Target, TargetLimits};
use serde::Serialize;
use std::collections::HashMap;

/// The targets of one genus, by (|H|, sorted cone orders, fingerprint of H).
pub struct TargetIndex {
    /// The targets of the genus, in the order the index's positions refer to.
    pub targets: Vec<Target>,
    by_key: HashMap<(usize, Vec<u32>, Fingerprint), Vec<usize>>,
}

impl TargetIndex {
    /// Indexes `targets` by (|H_T|, sorted cone orders, fingerprint of H_T).
    pub fn new(targets: Vec<Target>) -> TargetIndex {
        let mut by_key: HashMap<_, Vec<usize>> = HashMap::new();
        for (i, t) in targets.iter().enumerate() {
            by_key
                .entry((t.h_order, t.cone_orders.clone(), t.fingerprint.clone()))
                .or_default()
                .push(i);
        }
        TargetIndex { targets, by_key }
    }

    /// Every target of one genus (default target limits otherwise).
    pub fn of_genus(catalogue: &Catalogue, genus: i64) -> TargetIndex {
        let limits = TargetLimits {
            min_genus: genus,
            max_genus: genus,
            ..TargetLimits::default()
        };
        TargetIndex::new(target::targets(catalogue, &limits).0)
    }

    /// The targets of one genus on the surfaces doubled from `bases` (recursive targets where
    /// a base has genus ≥ 2), instead of the library's.
    pub fn on_bases(bases: &[MapRef<'_>], genus: i64) -> TargetIndex {
        let limits = TargetLimits {
            min_genus: genus,
            max_genus: genus,
            ..TargetLimits::default()
        };
        let targets = target::doubled_surface_targets(bases.iter().copied(), &limits)
            .into_iter()
            .flat_map(|(_, on)| on.targets)
            .collect();
        TargetIndex::new(targets)
    }

    /// The targets whose H_T has this order, signature and fingerprint.
    pub fn lookup(&self, order: usize, cone_orders: &[u32], fp: &Fingerprint) -> &[usize] {
        self.by_key
            .get(&(order, cone_orders.to_vec(), fp.clone()))
            .map_or(&[], |v| v.as_slice())
    }

    /// The orders of H_T that occur.
    pub fn orders(&self) -> Vec<usize> {
        let mut o: Vec<usize> = self.targets.iter().map(|t| t.h_order).collect();
        o.sort_unstable();
        o.dedup();
        o
    }
}

/// One target a map could be drawn on, with the subgroup H_S that corresponds.
#[derive(Clone, Debug, Serialize)]
pub struct Match {
    /// The target's id, such as `tetrahedron+d/M/24a`.
    pub target: String,
    /// |H|, the order of H_T and of H_S.
    pub h_order: usize,
    /// The common signature (0; m₁ … m_n), as text.
    pub signature: String,
    /// The structure of H where the fingerprint recognises it (C6, D14, C2 × D8, S4, …).
    pub structure: Option<String>,
    /// The invariants of H_S that matched those of H_T (docs/design.md §4).
    pub fingerprint: Fingerprint,
    /// Generators of H_S as words in a, b, c, and the size of its conjugacy class in G_S⁺.
    pub map_subgroup: Vec<String>,
    /// The size of H_S's conjugacy class in G_S⁺.
    pub conjugates: usize,
    /// The target's position in `TargetIndex::targets`.
    #[serde(skip)]
    pub target_index: usize,
    /// The map's subgroup H_S itself.
    #[serde(skip)]
    pub subgroup: Subgroup,
}

/// The genus-0 subgroup classes of a map's G⁺ up to order `max_order`, with their signatures.
pub fn genus_zero_classes(
    surface: &Surface,
    max_order: usize,
) -> Vec<(factor::SubgroupClass, factor::Signature)> {
    let group = &surface.group;
    let pool = surface.rotations_about_points();
    // Conjugacy in G⁺: mirror-image subgroups are told apart (R3.1's two classes of S4).
    let conjugators: Vec<Word> = (1..group.generators() as Gen)
        .map(|s| Word(vec![0, s]))
        .collect();
    let limits = SubgroupLimits {
        max_order: Some(max_order),
        max_generators: None,
    };
    subgroup_classes(group, &pool, &conjugators, limits)
        .into_iter()
        .filter(|c| c.subgroup.order() > 1)
        .filter_map(|c| {
            let s = factor::signature(surface, &c.subgroup);
            (s.genus == 0).then_some((c, s))
        })
        .collect()
}

/// Every target of `index` a map could be drawn on: same genus (the index's), and a subgroup
/// H_S of G_S⁺ with the target's |H|, signature and fingerprint. Ordered by target id.
pub fn matches(surface: &Surface, index: &TargetIndex) -> Vec<Match> {
    let Some(&max_order) = index.orders().last() else {
        return Vec::new();
    };
    let group = &surface.group;
    let classes = genus_zero_classes(surface, max_order);
    matches_among(group, classes, index, |x| group.word(x).to_string())
}

/// The targets of `index` that one of `classes` (subgroups of `group` with their signatures)
/// matches by |H|, signature and fingerprint, each H_S's generators spelled by `word`; ordered by
/// target id.
fn matches_among(
    group: &Group,
    classes: Vec<(factor::SubgroupClass, factor::Signature)>,
    index: &TargetIndex,
    word: impl Fn(crate::group::Element) -> String,
) -> Vec<Match> {
    let orders = index.orders();
    let mut found = Vec::new();
    for (class, signature) in classes {
        let h = &class.subgroup;
        if orders.binary_search(&h.order()).is_err() {
            continue;
        }
        let fp = Fingerprint::of(group, h);
        for &i in index.lookup(h.order(), &signature.orders, &fp) {
            let t = &index.targets[i];
            found.push(Match {
                target: t.id.clone(),
                h_order: t.h_order,
                signature: t.signature.clone(),
                structure: structure(&fp),
                fingerprint: fp.clone(),
                map_subgroup: h.generators.iter().map(|&x| word(x)).collect(),
                conjugates: class.conjugates,
                target_index: i,
                subgroup: h.clone(),
            });
        }
    }
    found.sort_by(|a, b| a.target.cmp(&b.target));
    found
}

/// The genus-0 subgroup classes of a map's G⁺ on darts (a chiral map, or a reflexible one through
/// its rotation group) up to order `max_order`, up to conjugacy in G⁺, with their signatures.
pub fn dart_genus_zero_classes(
    map: &ChiralMap<'_>,
    max_order: usize,
) -> Vec<(factor::SubgroupClass, factor::Signature)> {
    let pool = map.rotations_about_points();
    let conjugators = [Word(vec![X]), Word(vec![Y])];
    let limits = SubgroupLimits {
        max_order: Some(max_order),
        max_generators: None,
    };
    subgroup_classes(&map.group, &pool, &conjugators, limits)
        .into_iter()
        .filter(|c| c.subgroup.order() > 1)
        .filter_map(|c| {
            let s = map.signature(&c.subgroup);
            (s.genus == 0).then_some((c, s))
        })
        .collect()
}

/// Every target of `index` a map's rotation group on darts could be drawn on: as [`matches`],
/// with H_S ≤ G⁺ = ⟨x, y⟩ and its generators as words in x, y, Y = y⁻¹. Only the promise: the
/// alignment of a chiral map is not built (docs/design.md §15).
pub fn dart_matches(map: &ChiralMap<'_>, index: &TargetIndex) -> Vec<Match> {
    let Some(&max_order) = index.orders().last() else {
        return Vec::new();
    };
    let group = &map.group;
    let classes = dart_genus_zero_classes(map, max_order);
    matches_among(group, classes, index, |x| column_word(&group.word(x)))
}

/// The matches of a catalogue map (or dual) on the targets of its genus.
pub fn matches_of(
    catalogue: &Catalogue,
    map: MapRef<'_>,
) -> Result<(Surface, TargetIndex, Vec<Match>), crate::group::EnumerationError> {
    let surface = Surface::regular(map)?;
    let index = TargetIndex::of_genus(catalogue, map.genus() as i64);
    let found = matches(&surface, &index);
    Ok((surface, index, found))
}

/// A name for the group with this fingerprint, where it is one of the familiar ones: abelian
/// groups (from their invariants), dihedral groups D_{2m}, C2 × D_{2m}, A4, S4, A5, C2 × S4 and
/// C2 × A5. Fingerprints can coincide for different groups of larger orders, so only these
/// families are named; anything else is left to the fingerprint.
pub fn structure(fp: &Fingerprint) -> Option<String> {
    let n = fp.order;
    if n == 1 {
        return Some("1".into());
    }
    if fp.centre == n {
        return Some(abelian_name(&fp.abelian_invariants));
    }
    let coxeter = |relators: Vec<Word>, gens: usize, even: bool| -> Option<Fingerprint> {
        let g = Group::from_presentation(gens, &relators, EnumerationLimits::default()).ok()?;
        let h = if even {
            g.subgroup_of_words(&[Word(vec![0, 1]), Word(vec![1, 2])])
        } else {
            g.whole()
        };
        Some(Fingerprint::of(&g, &h))
    };
    let dihedral = |m: usize, doubled: bool| {
        let mut r = vec![Word::dihedral(0, 1, m)];
        if doubled {
            r.extend([Word::dihedral(0, 2, 2), Word::dihedral(1, 2, 2)]);
        }
        coxeter(r, if doubled { 3 } else { 2 }, false)
    };
    if n.is_multiple_of(2) && dihedral(n / 2, false).as_ref() == Some(fp) {
        return Some(format!("D{n}"));
    }
    if n.is_multiple_of(4) && dihedral(n / 4, true).as_ref() == Some(fp) {
        return Some(format!("C2 × D{}", n / 2));
    }
    let triangle = |q: usize| {
        vec![
            Word::dihedral(0, 1, 3),
            Word::dihedral(1, 2, q),
            Word::dihedral(2, 0, 2),
        ]
    };
    let named = [
        (12, 3, true, "A4"),
        (24, 3, false, "S4"),
        (24, 4, true, "S4"),
        (60, 5, true, "A5"),
        (48, 4, false, "C2 × S4"),
        (120, 5, false, "C2 × A5"),
    ];
    for (order, q, even, name) in named {
        if n == order && coxeter(triangle(q), 3, even).as_ref() == Some(fp) {
            return Some(name.into());
        }
    }
    None
}

/// C_n for a cyclic group, else the product of the prime-power factors: C2 × C2 × C4.
fn abelian_name(invariants: &[u64]) -> String {
    let primes: Vec<u64> = invariants.iter().map(|&q| smallest_prime(q)).collect();
    let mut distinct = primes.clone();
    distinct.sort_unstable();
    distinct.dedup();
    if distinct.len() == primes.len() {
        return format!("C{}", invariants.iter().product::<u64>());
    }
    let parts: Vec<String> = invariants.iter().map(|q| format!("C{q}")).collect();
    parts.join(" × ")
}

fn smallest_prime(q: u64) -> u64 {
    (2..=q).find(|d| q.is_multiple_of(*d)).unwrap_or(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fingerprint_of(relators: Vec<Word>, gens: usize) -> Fingerprint {
        let g = Group::from_presentation(gens, &relators, EnumerationLimits::default()).unwrap();
        Fingerprint::of(&g, &g.whole())
    }

    #[test]
    fn familiar_groups_are_named() {
        let d = |m| fingerprint_of(vec![Word::dihedral(0, 1, m)], 2);
        assert_eq!(structure(&d(7)).as_deref(), Some("D14"));
        assert_eq!(structure(&d(2)).as_deref(), Some("C2 × C2"));
        let c2d8 = fingerprint_of(
            vec![
                Word::dihedral(0, 1, 4),
                Word::dihedral(0, 2, 2),
                Word::dihedral(1, 2, 2),
            ],
            3,
        );
        assert_eq!(structure(&c2d8).as_deref(), Some("C2 × D8"));
        assert_eq!(abelian_name(&[2, 3]), "C6");
        assert_eq!(abelian_name(&[2, 2, 2]), "C2 × C2 × C2");
    }

    #[test]
    fn r5_6_matches_the_doubled_4_hosohedron_and_r3_1_the_tetrus() {
        let cat = Catalogue::shipped();
        let (_, _, found) = matches_of(cat, cat.find("R5.6").unwrap()).unwrap();
        let m = found
            .iter()
            .find(|m| m.target == "hosohedron-4+d/MN/16a")
            .expect("R5.6 matches its seed target");
        assert_eq!(m.structure.as_deref(), Some("C2 × D8"));
        assert_eq!(m.signature, "(0; 2, 2, 2, 2, 2)");
        let (_, _, found) = matches_of(cat, cat.find("R3.1").unwrap()).unwrap();
        let tetrus: Vec<&Match> = found
            .iter()
            .filter(|m| m.target == "tetrahedron+d/M/24a")
            .collect();
        // Two classes of S4 in PSL(2,7), both with signature (0; 2, 2, 2, 3).
        assert_eq!(tetrus.len(), 2);
        assert!(tetrus.iter().all(|m| m.structure.as_deref() == Some("S4")));
    }
}
