//! Properties of the whole catalogue: every presentation enumerated and checked against the list
//! and against facts GAP computed (tests/data/gap-facts-genus2-30.tsv).

use rayon::prelude::*;
use regmap::catalog::small::{MAX_HOSOHEDRON, MAX_TORUS_B};
use regmap::catalog::{Catalogue, MapEntry, MapRef, Source};
use regmap::regular::RegularMap;
use std::collections::HashMap;

fn conder_entries() -> Vec<&'static MapEntry> {
    Catalogue::shipped()
        .entries
        .iter()
        .filter(|e| matches!(e.source, Source::Conder { .. }))
        .collect()
}

fn map(entry: &MapEntry) -> MapRef<'_> {
    MapRef {
        entry,
        dual: false,
        mirror: false,
    }
}

#[test]
fn every_reflexible_map_has_twice_its_order_in_flags_and_its_listed_genus() {
    let entries: Vec<&MapEntry> = conder_entries()
        .into_iter()
        .filter(|e| e.listed_reflexible)
        .collect();
    assert_eq!(entries.len(), 3378);
    let failures: Vec<String> = entries
        .par_iter()
        .filter_map(|e| {
            let r = RegularMap::build(map(e)).expect("enumeration succeeds");
            let f = r.facts();
            let ok = f.flags as u64 == 2 * e.rotation_order
                && f.genus == e.genus as i64
                && f.reflexible
                && f.vertices * 2 * e.q as usize == f.flags
                && f.faces * 2 * e.p as usize == f.flags
                && f.edges * 4 == f.flags;
            (!ok).then(|| format!("{}: {f:?}", e.name))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn counting_duals_unless_self_dual_gives_6104_and_self_duality_matches_the_list() {
    let results: Vec<(bool, bool)> = conder_entries()
        .par_iter()
        .filter(|e| e.listed_reflexible)
        .map(|e| {
            let r = RegularMap::build(map(e)).unwrap();
            (r.is_self_dual(), e.listed_self_dual)
        })
        .collect();
    let count: usize = results.iter().map(|&(sd, _)| if sd { 1 } else { 2 }).sum();
    assert_eq!(count, 6104);
    assert!(results.iter().all(|&(computed, listed)| computed == listed));
}

#[test]
fn chiral_entries_collapse_when_reflections_are_added() {
    let chiral: Vec<&MapEntry> = conder_entries()
        .into_iter()
        .filter(|e| !e.listed_reflexible)
        .collect();
    let flagged_n_only = chiral.iter().filter(|e| e.listed_self_dual).count();
    assert_eq!(flagged_n_only, 19);
    assert_eq!(chiral.len(), 594);
    let not_collapsed: Vec<&str> = chiral
        .par_iter()
        .filter(|e| RegularMap::build(map(e)).unwrap().is_reflexible())
        .map(|e| e.name.as_str())
        .collect();
    assert!(not_collapsed.is_empty(), "{not_collapsed:?}");
}

#[test]
fn small_maps_have_the_flags_of_their_construction_and_genus_0_or_1() {
    let small: Vec<&MapEntry> = Catalogue::shipped()
        .entries
        .iter()
        .filter(|e| !matches!(e.source, Source::Conder { .. }))
        .collect();
    // 5 Platonic, the hosohedra and dihedra from n = 2, 3 types × b sizes × 2 shapes of torus maps
    let (n, b) = (MAX_HOSOHEDRON as usize, MAX_TORUS_B as usize);
    assert_eq!(small.len(), 5 + 2 * (n - 1) + 3 * b * 2);
    for e in small {
        let f = RegularMap::build(map(e)).unwrap().facts();
        assert_eq!(f.flags as u64, 2 * e.rotation_order, "{}", e.name);
        assert_eq!(f.genus, e.genus as i64, "{}", e.name);
        let expected_genus = if e.p as u64 * e.q as u64 == 2 * (e.p + e.q) as u64 {
            1
        } else {
            0
        };
        assert_eq!(f.genus, expected_genus, "{}", e.name);
        assert!(f.reflexible, "{}", e.name);
    }
}

#[test]
fn duals_swap_type_and_keep_flags_vertices_become_faces() {
    let cat = Catalogue::shipped();
    for name in ["R2.1", "R3.1", "R7.1", "cube", "T36-2-2", "R12.3"] {
        let m = RegularMap::build(cat.find(name).unwrap()).unwrap().facts();
        let d = RegularMap::build(cat.find(&format!("{name}'")).unwrap())
            .unwrap()
            .facts();
        assert_eq!((m.p, m.q), (d.q, d.p));
        assert_eq!(
            (m.vertices, m.edges, m.faces),
            (d.faces, d.edges, d.vertices)
        );
        assert_eq!((m.flags, m.genus, m.petrie), (d.flags, d.genus, d.petrie));
    }
}

struct GapFacts {
    flags: usize,
    petrie: u32,
    centre: usize,
    abelian: Vec<u64>,
    derived: usize,
    classes: usize,
}

fn gap_facts() -> HashMap<String, GapFacts> {
    let text = include_str!("../data/gap-facts-genus2-30.tsv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("name"))
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let abelian = f[4]
                .trim_matches(|c| c == '[' || c == ']')
                .split(',')
                .filter(|s| !s.is_empty())
                .map(|s| s.trim().parse().unwrap())
                .collect();
            (
                f[0].to_string(),
                GapFacts {
                    flags: f[1].parse().unwrap(),
                    petrie: f[2].parse().unwrap(),
                    centre: f[3].parse().unwrap(),
                    abelian,
                    derived: f[5].parse().unwrap(),
                    classes: f[6].parse().unwrap(),
                },
            )
        })
        .collect()
}

#[test]
fn every_fact_gap_computed_for_genus_2_to_30_agrees() {
    let facts = gap_facts();
    assert_eq!(facts.len(), 586);
    let cat = Catalogue::shipped();
    let names: Vec<&String> = facts.keys().collect();
    let failures: Vec<String> = names
        .par_iter()
        .filter_map(|name| {
            let gap = &facts[*name];
            let r = RegularMap::build(cat.find(name).unwrap()).unwrap();
            let fp = r.fingerprint();
            let mine = (
                r.group.order(),
                r.petrie_length(),
                fp.centre,
                fp.abelian_invariants.clone(),
                fp.derived,
                fp.classes,
            );
            let theirs = (
                gap.flags,
                gap.petrie,
                gap.centre,
                gap.abelian.clone(),
                gap.derived,
                gap.classes,
            );
            (mine != theirs).then(|| format!("{name}: regmap {mine:?} GAP {theirs:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn known_petrie_lengths() {
    let cat = Catalogue::shipped();
    for (name, petrie) in [("R2.1", 12), ("R3.1", 8), ("R7.1", 18)] {
        let r = RegularMap::build(cat.find(name).unwrap()).unwrap();
        assert_eq!(r.petrie_length(), petrie, "{name}");
    }
}

#[test]
fn fingerprint_histogram_counts_every_element_and_orders_divide_the_group_order() {
    let cat = Catalogue::shipped();
    let entries: Vec<&MapEntry> = cat.conder_reflexible().step_by(97).collect();
    for e in entries {
        let fp = RegularMap::build(map(e)).unwrap().fingerprint();
        assert_eq!(fp.order as u64, e.rotation_order, "{}", e.name);
        let total: usize = fp.element_orders.iter().map(|&(_, n)| n).sum();
        assert_eq!(total, fp.order, "{}", e.name);
        assert!(
            fp.element_orders
                .iter()
                .all(|&(o, _)| fp.order.is_multiple_of(o as usize))
        );
        let abelian: u64 = fp.abelian_invariants.iter().product();
        assert_eq!(abelian as usize * fp.derived, fp.order, "{}", e.name);
        assert_eq!(fp.element_orders[0], (1, 1));
        assert!(fp.order.is_multiple_of(fp.centre) && fp.classes >= fp.centre);
    }
}

#[test]
fn felsch_and_hlt_strategies_agree_on_a_sample_of_the_list() {
    use regmap::group::{EnumerationLimits, Strategy, enumerate};
    let entries = conder_entries();
    // A fixed stride through the list: small and large groups, both kinds of entry.
    let sample: Vec<&&MapEntry> = entries.iter().step_by(37).collect();
    let disagree: Vec<String> = sample
        .par_iter()
        .filter_map(|e| {
            let count = |strategy| {
                let limits = EnumerationLimits {
                    strategy,
                    ..Default::default()
                };
                enumerate(3, &e.relators, limits).unwrap().len()
            };
            let (felsch, hlt) = (count(Strategy::Felsch), count(Strategy::Hlt));
            (felsch != hlt).then(|| format!("{}: Felsch {felsch}, HLT {hlt}", e.name))
        })
        .collect();
    assert!(disagree.is_empty(), "{disagree:?}");
}
