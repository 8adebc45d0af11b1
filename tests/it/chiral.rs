//! Conder's chiral entries as rotation groups on darts (docs/design.md §15): every one of the 594
//! has its listed order and genus, none is reflexible, and the rotation path agrees with the flag
//! path and with GAP on the reflexible maps.

use rayon::prelude::*;
use regmap::catalog::{Catalogue, MapEntry, MapRef};
use regmap::chiral::ChiralMap;
use regmap::regular::RegularMap;

fn chiral_entries() -> Vec<&'static MapEntry> {
    Catalogue::shipped().conder_chiral().collect()
}

fn map(entry: &MapEntry) -> MapRef<'_> {
    MapRef {
        entry,
        dual: false,
        mirror: false,
    }
}

#[test]
fn every_chiral_entry_has_its_listed_order_genus_and_type_on_darts() {
    let entries = chiral_entries();
    assert_eq!(entries.len(), 594);
    let failures: Vec<String> = entries
        .par_iter()
        .filter_map(|e| {
            let f = match ChiralMap::build(map(e)) {
                Ok(c) => c.facts(),
                Err(err) => return Some(err.to_string()),
            };
            let n = e.rotation_order as usize;
            let ok = f.darts == n
                && f.flags == 2 * n
                && f.genus == e.genus as i64
                && (f.p, f.q) == (e.p, e.q)
                && f.vertices * e.q as usize == n
                && f.faces * e.p as usize == n
                && f.edges * 2 == n
                && f.petrie % 2 == 0;
            (!ok).then(|| format!("{}: {f:?}", e.name))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn no_listed_chiral_entry_has_an_orientation_reversing_automorphism() {
    let reflexible: Vec<String> = chiral_entries()
        .par_iter()
        .filter(|e| {
            ChiralMap::build(map(e))
                .unwrap()
                .has_orientation_reversing_automorphism()
        })
        .map(|e| e.name.clone())
        .collect();
    assert!(
        reflexible.is_empty(),
        "listed chiral but reflexible: {reflexible:?}"
    );
}

#[test]
fn the_n_flag_is_self_duality_and_the_counts_follow() {
    // A chiral map's dual is the map itself, its mirror image, or neither; in the first two cases
    // the dual's mirror pair is the entry's own. Conder's n flag on a chiral entry is the first.
    let results: Vec<(String, bool, bool, bool)> = chiral_entries()
        .par_iter()
        .map(|e| {
            let f = ChiralMap::build(map(e)).unwrap().facts();
            (
                e.name.clone(),
                f.self_dual,
                f.dual_is_mirror,
                e.listed_self_dual,
            )
        })
        .collect();
    let disagree: Vec<&String> = results
        .iter()
        .filter(|(_, self_dual, _, listed)| self_dual != listed)
        .map(|r| &r.0)
        .collect();
    assert!(
        disagree.is_empty(),
        "n flag against self-duality: {disagree:?}"
    );
    // Both would make the map its own mirror image, which a chiral map is not.
    assert!(results.iter().all(|r| !(r.1 && r.2)));
    let dual_is_mirror = results.iter().filter(|r| r.2).count();
    eprintln!("dual = mirror image: {dual_is_mirror}");
    // Each entry, and its dual's mirror pair unless it is the entry's own: the count stated in
    // `regmap list --help` (mirror pairs once; twice as many with mirror images apart).
    let maps: usize = results.iter().map(|r| if r.1 || r.2 { 1 } else { 2 }).sum();
    assert_eq!(maps, 1042);
}

#[test]
fn the_rotation_path_agrees_with_the_flag_path_on_every_reflexible_map() {
    let cat = Catalogue::shipped();
    let entries: Vec<&MapEntry> = cat.conder_reflexible().collect();
    let failures: Vec<String> = entries
        .par_iter()
        .filter_map(|e| {
            let darts = ChiralMap::build(map(e)).unwrap();
            let flags = RegularMap::build(map(e)).unwrap();
            let (d, f) = (darts.facts(), flags.facts());
            (d != f).then(|| format!("{}: darts {d:?} flags {f:?}", e.name))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_rotation_groups_fingerprint_agrees_with_the_flag_groups_on_a_sample() {
    let cat = Catalogue::shipped();
    let entries: Vec<&MapEntry> = cat.conder_reflexible().step_by(23).collect();
    for e in entries {
        let darts = ChiralMap::build(map(e)).unwrap().fingerprint();
        let flags = RegularMap::build(map(e)).unwrap().fingerprint();
        assert_eq!(darts, flags, "{}", e.name);
    }
}

#[test]
fn matching_in_the_rotation_group_on_darts_agrees_with_the_flag_group_on_reflexible_maps() {
    use regmap::align::matching::{TargetIndex, dart_matches, matches_of};
    let cat = Catalogue::shipped();
    for genus in 2..=3 {
        let index = TargetIndex::of_genus(cat, genus as i64);
        for entry in cat.conder_reflexible().filter(|e| e.genus == genus) {
            for dual in [false, true] {
                let map = MapRef {
                    entry,
                    dual,
                    mirror: false,
                };
                let key = |m: &regmap::align::matching::Match| {
                    (
                        m.target.clone(),
                        m.h_order,
                        m.signature.clone(),
                        m.conjugates,
                        format!("{:?}", m.fingerprint),
                    )
                };
                let (_, _, flags) = matches_of(cat, map).unwrap();
                let darts = dart_matches(&ChiralMap::build(map).unwrap(), &index);
                let mut a: Vec<_> = flags.iter().map(key).collect();
                let mut b: Vec<_> = darts.iter().map(key).collect();
                a.sort();
                b.sort();
                assert_eq!(a, b, "{}", map.name());
            }
        }
    }
}

#[test]
fn chiral_signatures_satisfy_riemann_hurwitz() {
    // The signature's genus comes from the quotient's own Euler characteristic, so
    // Riemann–Hurwitz is an independent check of the cone orders.
    use regmap::align::matching::dart_genus_zero_classes;
    for e in chiral_entries().into_iter().filter(|e| e.genus <= 12) {
        let c = ChiralMap::build(map(e)).unwrap();
        let chi = 2 - 2 * e.genus as i64;
        let classes = dart_genus_zero_classes(&c, c.darts());
        assert!(!classes.is_empty(), "{}", e.name);
        for (class, signature) in classes {
            assert!(
                signature.satisfies_riemann_hurwitz(chi, class.subgroup.order()),
                "{}: {signature} for |H| = {}",
                e.name,
                class.subgroup.order()
            );
        }
    }
}
