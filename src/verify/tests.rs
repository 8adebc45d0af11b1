use super::reference::reference_surface;
use super::*;
use crate::catalog::Catalogue;
use crate::regular::RegularMap;

fn expected(r: &RegularMap) -> ExpectedMap {
    ExpectedMap::of(r)
}

fn build(name: &str) -> RegularMap<'static> {
    RegularMap::build(Catalogue::shipped().find(name).unwrap()).unwrap()
}

#[test]
fn reference_surfaces_prove_their_maps() {
    for name in [
        "R2.6",
        "R2.1",
        "R3.1",
        "R5.6",
        "R7.1'",
        "cube",
        "T44-1-0",
        "hosohedron-3",
    ] {
        let r = build(name);
        let v = verify(&reference_surface(&r.group), &expected(&r));
        assert!(v.is_proof(), "{name}: {:?}", v.problems);
        assert_eq!(v.labels_agree, Some(true));
    }
}

#[test]
fn a_surface_does_not_prove_another_map() {
    // Same type and genus, different groups: R3.1 and R3.2 have different orders anyway, so
    // compare maps of the same order too (R2.2 {4,6} and its dual R2.2' {6,4}).
    for (surface, claimed) in [("R3.1", "R3.2"), ("R2.2", "R2.2'"), ("R5.6", "R5.7")] {
        let s = build(surface);
        let m = build(claimed);
        let v = verify(&reference_surface(&s.group), &expected(&m));
        assert!(!v.is_proof(), "{surface} claimed as {claimed}");
    }
}

#[test]
fn damaged_surfaces_are_caught() {
    let r = build("R3.1");
    let exp = expected(&r);
    let good = reference_surface(&r.group);

    let mut missing_edge = good.clone();
    missing_edge.edges.pop();
    assert!(!verify(&missing_edge, &exp).is_proof());

    let mut flipped = good.clone();
    flipped.triangles[0].swap(1, 2);
    let v = verify(&flipped, &exp);
    assert!(!v.is_proof());
    assert!(
        v.problems[0].contains("consistently oriented"),
        "{:?}",
        v.problems
    );

    let mut open = good.clone();
    open.triangles.pop();
    open.triangle_face.pop();
    assert!(verify(&open, &exp).problems[0].contains("not closed"));

    let mut relabelled = good.clone();
    relabelled.triangle_face[0] = Some(9999);
    let v = verify(&relabelled, &exp);
    assert_eq!(v.labels_agree, Some(false));
    assert!(!v.is_proof());
}
