use super::isomorphism::extend;
use super::*;
use crate::catalog::Catalogue;
use crate::group::{EnumerationLimits, Group, Word};
use crate::regular::RegularMap;

/// The doubled base group G₀ × C2 = <a, b, c, d> of a spherical map {p, q}.
fn doubled(p: usize, q: usize) -> Group {
    let rels = [
        Word::dihedral(0, 1, p),
        Word::dihedral(1, 2, q),
        Word::dihedral(2, 0, 2),
        Word::dihedral(0, 3, 2),
        Word::dihedral(1, 3, 2),
        Word::dihedral(2, 3, 2),
    ];
    Group::from_presentation(4, &rels, EnumerationLimits::default()).unwrap()
}

fn vector<'a>(group: &'a Group, words: &[&str], orders: &[u32]) -> ConeVector<'a> {
    ConeVector {
        group,
        rotations: words
            .iter()
            .map(|w| group.eval(&Word::parse(w).unwrap()))
            .collect(),
        orders: orders.to_vec(),
    }
}

fn check_alignment(map: &str, target: &ConeVector, limits: SearchLimits) -> Alignment {
    let m = Catalogue::shipped().find(map).unwrap();
    let r = RegularMap::build(m).unwrap();
    let (p, q) = m.pq();
    let found = align(&r.group, p, q, target, limits)
        .unwrap_or_else(|f| panic!("{map}: {} after {:?}", f.reason, f.stats));
    // The proof, rebuilt from the reported images alone.
    let images: Vec<_> = found.cones.iter().map(|c| c.element).collect();
    let phi = extend(target.group, &target.rotations, &r.group, &images).unwrap();
    let h = target.group.subgroup(&target.rotations);
    assert_eq!(phi.order(), h.order());
    for &x in h.elements.iter().step_by(3) {
        for &y in h.elements.iter().step_by(5) {
            let xy = target.group.mul(x, y);
            assert_eq!(
                phi.apply(xy),
                Some(r.group.mul(phi.image[&x], phi.image[&y]))
            );
        }
    }
    // Each image has the order of its cone point and they multiply to the identity.
    let mut product = 0;
    for (c, &m) in found.cones.iter().zip(&target.orders) {
        assert_eq!(r.group.element_order(c.element), m);
        product = r.group.mul(product, c.element);
    }
    assert_eq!(product, 0);
    found
}

#[test]
fn kleins_quartic_aligns_on_the_tetrus() {
    let g = doubled(3, 3);
    let target = vector(&g, &["bc", "ca", "ad", "db"], &[3, 2, 2, 2]);
    assert_eq!(g.subgroup(&target.rotations).order(), 24);
    let found = check_alignment("R3.1", &target, SearchLimits::default());
    assert_eq!(found.polygon.len(), 6);
}

#[test]
fn r5_6_aligns_on_the_doubled_4_hosohedron() {
    let g = doubled(2, 4);
    let target = vector(&g, &["ca", "ad", "db", "bd", "dc"], &[2, 2, 2, 2, 2]);
    assert_eq!(g.subgroup(&target.rotations).order(), 16);
    let limits = SearchLimits {
        radius: 3.0,
        ..Default::default()
    };
    let found = check_alignment("R5.6", &target, limits);
    assert_eq!(found.polygon.len(), 8);
}

use crate::target::{Chops, TargetLimits, TargetSurface, targets_on};

fn target_surface(base: &str, chops: &str) -> TargetSurface {
    let map = Catalogue::shipped().find(base).unwrap();
    TargetSurface::build(map, Chops::parse(chops).unwrap()).unwrap()
}

#[test]
fn target_regions_read_as_chains_give_cone_vectors_of_their_signature() {
    let mut chains = 0;
    for (base, chops) in [
        ("tetrahedron", "M"),
        ("tetrahedron", "MN"),
        ("hosohedron-4", "MN"),
        ("hosohedron-8", "M"),
        ("cube", "N"),
        ("octahedron", "M"),
    ] {
        let ts = target_surface(base, chops);
        for t in targets_on(&ts, &TargetLimits::default()).targets {
            let Ok(chain) = chain::chain(&ts.surface, &t.subgroup, &t.region_tiles) else {
                continue;
            };
            chains += 1;
            let g = &ts.surface.group;
            let mut orders = chain.orders.clone();
            orders.sort_unstable();
            assert_eq!(orders, t.cone_orders, "{}", t.id);
            assert_eq!(g.subgroup(&chain.rotations).order(), t.h_order, "{}", t.id);
            for (&r, &m) in chain.rotations.iter().zip(&chain.orders) {
                assert_eq!(g.element_order(r), m, "{}", t.id);
            }
            assert_eq!(chain.rotations.iter().fold(0, |x, &y| g.mul(x, y)), 0);
        }
    }
    assert!(chains > 10, "only {chains} regions read as chains");
}

fn aligned_on(map: &str, base: &str, chops: &str, id: &str, limits: SearchLimits) -> Alignment {
    let ts = target_surface(base, chops);
    let t = targets_on(&ts, &TargetLimits::default())
        .targets
        .into_iter()
        .find(|t| t.id == id)
        .unwrap();
    let chain = chain::chain(&ts.surface, &t.subgroup, &t.region_tiles).unwrap();
    check_alignment(map, &chain.cone_vector(&ts.surface), limits)
}

#[test]
fn kleins_quartic_aligns_on_the_tetrus_target() {
    aligned_on(
        "R3.1",
        "tetrahedron",
        "M",
        "tetrahedron+d/M/24a",
        SearchLimits::default(),
    );
}

#[test]
fn r5_6_aligns_on_the_doubled_4_hosohedron_target() {
    aligned_on(
        "R5.6",
        "hosohedron-4",
        "MN",
        "hosohedron-4+d/MN/16a",
        SearchLimits::default(),
    );
}
