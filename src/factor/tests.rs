//! The worked cases of docs/design.md §4 and §6, checked against independently built groups.

use super::*;
use crate::catalog::Catalogue;
use crate::group::{EnumerationLimits, Fingerprint, Group, Word};

/// The fingerprint of a finite Coxeter group given by its corner orders (ab, bc, ca).
fn coxeter_fingerprint(orders: [usize; 3]) -> Fingerprint {
    let rels = [
        Word::dihedral(0, 1, orders[0]),
        Word::dihedral(1, 2, orders[1]),
        Word::dihedral(2, 0, orders[2]),
    ];
    let g = Group::from_presentation(3, &rels, EnumerationLimits::default()).unwrap();
    Fingerprint::of(&g, &g.whole())
}

fn words(texts: &[&str]) -> Vec<Word> {
    texts.iter().map(|t| Word::parse(t).unwrap()).collect()
}

#[test]
fn r5_6_factors_by_c2_times_d8_into_16_faces_of_8_triangles() {
    let map = Catalogue::shipped().find("R5.6").unwrap();
    assert_eq!(map.pq(), (4, 8));
    let surface = Surface::regular(map).unwrap();
    assert_eq!(surface.tiles(), 128);
    // H = <R², S⁴, RS> with R = ab, S = bc
    let h = surface
        .group
        .subgroup_of_words(&words(&["abab", "bcbcbcbc", "abbc"]));
    assert_eq!(h.order(), 16);
    // C2 × D8: <a,b> dihedral of order 8, c commuting with both
    assert_eq!(
        Fingerprint::of(&surface.group, &h),
        coxeter_fingerprint([4, 2, 2])
    );
    let sig = signature(&surface, &h);
    assert_eq!(sig.to_string(), "(0; 2, 2, 2, 2, 2)");
    assert!(sig.satisfies_riemann_hurwitz(surface.euler_characteristic(), h.order()));
    let search = regions(&surface, &h, None, RegionLimits::default());
    let region = &search.regions[0];
    assert_eq!(region.tiles.len(), 8, "tiles per face");
    assert_eq!(surface.tiles() / region.tiles.len(), 16, "faces");
    check_region(&surface, &h, &region.tiles, None).unwrap();
}

#[test]
fn klein_quartic_has_two_classes_of_s4_with_signature_0_2223() {
    let map = Catalogue::shipped().find("R3.1").unwrap();
    let surface = Surface::regular(map).unwrap();
    let plus = rotation_group(&surface);
    assert_eq!(plus.order(), 168);
    let conjugators = words(&["ab", "bc"]);
    let classes = subgroup_classes(
        &surface.group,
        &plus.elements,
        &conjugators,
        SubgroupLimits::default(),
    );
    // PSL(2,7) has 15 classes of subgroups
    assert_eq!(classes.len(), 15);
    let s4 = coxeter_fingerprint([3, 3, 2]);
    let found: Vec<&SubgroupClass> = classes
        .iter()
        .filter(|c| Fingerprint::of(&surface.group, &c.subgroup) == s4)
        .collect();
    assert_eq!(found.len(), 2);
    for class in found {
        assert_eq!(class.conjugates, 7);
        let sig = signature(&surface, &class.subgroup);
        assert_eq!(sig.to_string(), "(0; 2, 2, 2, 3)");
        let search = regions(&surface, &class.subgroup, None, RegionLimits::default());
        assert_eq!(search.regions[0].tiles.len(), 14);
    }
}

#[test]
fn every_signature_satisfies_riemann_hurwitz() {
    let map = Catalogue::shipped().find("R3.1").unwrap();
    let surface = Surface::regular(map).unwrap();
    let plus = rotation_group(&surface);
    let classes = subgroup_classes(
        &surface.group,
        &plus.elements,
        &words(&["ab", "bc"]),
        SubgroupLimits::default(),
    );
    for class in &classes {
        let sig = signature(&surface, &class.subgroup);
        assert!(
            sig.satisfies_riemann_hurwitz(surface.euler_characteristic(), class.subgroup.order()),
            "{sig} for |H| = {}",
            class.subgroup.order()
        );
    }
}

/// docs/design.md §8 (checked in GAP): the subgroups of PSL(2,8) with a genus-0 quotient of R7.1.
#[test]
fn r7_1_has_the_genus_0_subgroups_listed_for_its_targets() {
    let map = Catalogue::shipped().find("R7.1").unwrap();
    let surface = Surface::regular(map).unwrap();
    let plus = rotation_group(&surface);
    assert_eq!(plus.order(), 504);
    let classes = subgroup_classes(
        &surface.group,
        &plus.elements,
        &words(&["ab", "bc"]),
        SubgroupLimits::default(),
    );
    let mut genus_0: Vec<(usize, String)> = classes
        .iter()
        .filter(|c| c.subgroup.order() > 1)
        .map(|c| (c.subgroup.order(), signature(&surface, &c.subgroup)))
        .filter(|(_, sig)| sig.genus == 0)
        .map(|(order, sig)| (order, sig.to_string()))
        .collect();
    genus_0.sort();
    let expected = [
        (6, "(0; 2, 2, 2, 2, 3, 3, 3)"),
        (8, "(0; 2, 2, 2, 2, 2, 2, 2)"),
        (14, "(0; 2, 2, 2, 2, 7)"),
        (18, "(0; 2, 2, 2, 2, 3)"),
        (56, "(0; 2, 7, 7)"),
        (504, "(0; 2, 3, 7)"),
    ];
    let expected: Vec<(usize, String)> =
        expected.iter().map(|&(o, s)| (o, s.to_string())).collect();
    assert_eq!(genus_0, expected);
}
