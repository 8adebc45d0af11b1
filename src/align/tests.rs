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
