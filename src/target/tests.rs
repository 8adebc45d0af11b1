//! The worked targets of docs/design.md §6 and §8, and properties of every target up to genus 20.

use super::*;
use crate::factor::check_region;
use crate::group::{EnumerationLimits, IDENTITY};

/// The fingerprint of the Coxeter group with corner orders (ab, bc, ca), built on its own.
fn coxeter_fingerprint(orders: [usize; 3]) -> Fingerprint {
    let rels = [
        Word::dihedral(A, B, orders[0]),
        Word::dihedral(B, C, orders[1]),
        Word::dihedral(C, A, orders[2]),
    ];
    let g = Group::from_presentation(3, &rels, EnumerationLimits::default()).unwrap();
    Fingerprint::of(&g, &g.whole())
}

/// A tile word as printed: `1` for the identity.
fn parse_tile(text: &str) -> Word {
    if text == "1" {
        Word::default()
    } else {
        Word::parse(text).unwrap()
    }
}

fn target_surface(base: &str, chops: &str) -> TargetSurface {
    TargetSurface::named(Catalogue::shipped(), base, chops).unwrap()
}

/// The wheel of n spokes and r rings (up to the most meshed) has genus n·r, and its rotations D_n
/// (order 2n) are a target with the hub's centre as the one cone point of order n and 2r + 2 of
/// order 2 on the axes in the plane (where each axis leaves the wheel, and crosses each ring).
#[test]
fn wheels_carry_their_rotations_as_a_target() {
    let wheels = (1..=MAX_WHEEL_RINGS).flat_map(|r| (2..=most_spokes(r)).map(move |n| (n, r)));
    for (n, r) in wheels {
        let ts = TargetSurface::wheel(n, r).unwrap();
        let name = ts.base.clone();
        assert_eq!(ts.surface.genus(), (n * r) as i64, "{name}");
        assert_eq!(ts.expected_genus(), (n * r) as i64, "{name}");
        assert_eq!(ts.surface.tiles(), 4 * n as usize);
        let found = targets_on(&ts, &TargetLimits::default());
        let rotations = found
            .targets
            .iter()
            .find(|t| t.h_order == 2 * n as usize)
            .unwrap_or_else(|| panic!("{name}: no target of order {}", 2 * n));
        let mut orders = rotations.cone_orders.clone();
        orders.sort_unstable();
        let mut expected = vec![2; 2 * r as usize + 2];
        expected.push(n);
        expected.sort_unstable();
        assert_eq!(orders, expected, "{name}");
        assert_eq!(rotations.id, format!("{name}/{}a", 2 * n));
        let (rebuilt, t) = target_by_id(
            Catalogue::shipped(),
            &rotations.id,
            &TargetLimits::default(),
        )
        .unwrap();
        assert_eq!(
            (rebuilt.shape, t.h_order),
            (
                Shape::Wheel {
                    spokes: n,
                    rings: r
                },
                2 * n as usize
            )
        );
    }
    for bad in [
        "wheel-1/2a",
        "wheel-13/26a",
        "wheel-x/14a",
        "wheel-7",
        "wheel-7x1/14a",
        "wheel-7x3/14a",
        "wheel-7x/14a",
    ] {
        assert!(
            matches!(
                target_by_id(Catalogue::shipped(), bad, &TargetLimits::default()),
                Err(TargetError::BadId(_))
            ),
            "{bad}"
        );
    }
}

#[test]
fn doubled_4_hosohedron_with_m_and_n_chopped_is_the_seed_target_for_r5_6() {
    let ts = target_surface("hosohedron-4", "MN");
    assert_eq!(ts.surface.polygon.sides.len(), 5);
    assert!(ts.surface.polygon.corners.iter().all(|c| c.order == 2));
    assert_eq!(ts.surface.euler_characteristic(), -8);
    assert_eq!(ts.surface.genus(), 5);
    let found = targets_on(&ts, &TargetLimits::default());
    let t = found
        .targets
        .iter()
        .find(|t| t.faces == 16)
        .expect("a target with 16 faces");
    assert_eq!(t.id, "hosohedron-4+d/MN/16a");
    assert_eq!(t.fingerprint, coxeter_fingerprint([4, 2, 2]));
    assert_eq!(t.signature, "(0; 2, 2, 2, 2, 2)");
    assert_eq!(t.tiles_per_face, 2);
    let group = &ts.surface.group;
    let region = [IDENTITY, group.generator(B)];
    check_region(&ts.surface, &t.subgroup, &region, Some(&ts.outer_wall())).unwrap();
}

#[test]
fn ids_rebuild_their_targets() {
    let cat = Catalogue::shipped();
    let limits = TargetLimits::default();
    let (ts, t) = target_by_id(cat, "tetrahedron+d/M/24a", &limits).unwrap();
    assert_eq!((ts.surface.genus(), t.h_order), (3, 24));
    assert!(matches!(
        target_by_id(cat, "tetrahedron+d/M/25a", &limits),
        Err(TargetError::Unknown { .. })
    ));
    assert!(matches!(
        target_by_id(cat, "tetrahedron/M", &limits),
        Err(TargetError::BadId(_))
    ));
    assert!(matches!(
        target_by_id(cat, "C7.1+d/M/24a", &limits),
        Err(TargetError::NotABase(_))
    ));
}

#[test]
fn the_tetrus_carries_s4_with_24_faces_of_2_tiles() {
    let ts = target_surface("tetrahedron", "M");
    assert_eq!(ts.surface.tiles(), 48);
    let orders: Vec<u32> = ts.surface.polygon.corners.iter().map(|c| c.order).collect();
    assert_eq!(orders, vec![2, 2, 3, 2]);
    assert_eq!(ts.surface.genus(), 3);
    let found = targets_on(&ts, &TargetLimits::default());
    let t = found
        .targets
        .iter()
        .find(|t| t.h_order == 24)
        .expect("H_T = G_T⁺");
    assert_eq!(t.fingerprint, coxeter_fingerprint([3, 3, 2]));
    assert_eq!(t.signature, "(0; 2, 2, 2, 3)");
    assert_eq!((t.faces, t.tiles_per_face), (24, 2));
    assert!(t.mirror_face);
    assert_eq!(t.sides, "adbc");
    assert_eq!(t.corners, ["Ma:2", "Mb:2", "N:3", "O:2"]);
}

#[test]
fn the_genus_7_targets_of_r7_1() {
    let c2_cubed = coxeter_fingerprint([2, 2, 2]);
    for (base, chops) in [
        ("hosohedron-8", "M"),
        ("dihedron-8", "O"),
        ("hosohedron-6", "MN"),
        ("cube", "N"),
        ("octahedron", "M"),
    ] {
        let ts = target_surface(base, chops);
        assert_eq!(ts.surface.genus(), 7, "{base}/{chops}");
        let found = targets_on(&ts, &TargetLimits::default());
        assert!(
            found
                .targets
                .iter()
                .any(|t| t.fingerprint == c2_cubed && t.signature == "(0; 2, 2, 2, 2, 2, 2, 2)"),
            "{base}/{chops}: {:?}",
            found
                .targets
                .iter()
                .map(|t| (&t.id, &t.signature))
                .collect::<Vec<_>>()
        );
    }
    // S3 (0; 2,2,2,2,3,3,3) on the doubled {3,6}_(1,1) with face centres chopped
    let s3 = {
        let rels = [Word::dihedral(A, B, 3)];
        let g = Group::from_presentation(2, &rels, EnumerationLimits::default()).unwrap();
        Fingerprint::of(&g, &g.whole())
    };
    let ts = target_surface("T36-1-1", "M");
    assert_eq!(ts.surface.genus(), 7);
    let found = targets_on(&ts, &TargetLimits::default());
    assert!(
        found
            .targets
            .iter()
            .any(|t| t.fingerprint == s3 && t.signature == "(0; 2, 2, 2, 2, 3, 3, 3)")
    );
}

#[test]
fn rotations_about_points_generate_every_subgroup_with_a_genus_0_quotient() {
    for (base, chops) in [
        ("tetrahedron", "M"),
        ("cube", "N"),
        ("hosohedron-4", "MN"),
        ("hosohedron-3", "MNO"),
        ("T44-2-0", "M"),
        ("T36-1-1", "M"),
    ] {
        let ts = target_surface(base, chops);
        let group = &ts.surface.group;
        let conjugators: Vec<Word> = [A, B, C].iter().map(|&s| Word(vec![s])).collect();
        let genus_0 = |pool: &[Element]| {
            let mut keys: Vec<Vec<u32>> =
                subgroup_classes(group, pool, &conjugators, SubgroupLimits::default())
                    .into_iter()
                    .filter(|c| {
                        c.subgroup.order() > 1
                            && factor::signature(&ts.surface, &c.subgroup).genus == 0
                    })
                    .map(|c| c.key)
                    .collect();
            keys.sort();
            keys
        };
        let everything = genus_0(&factor::rotation_group(&ts.surface).elements);
        assert!(!everything.is_empty());
        assert_eq!(
            genus_0(&ts.surface.rotations_about_points()),
            everything,
            "{base}/{chops}"
        );
    }
}

#[test]
fn every_chopped_double_up_to_genus_30_has_genus_2g_plus_k_minus_1() {
    let cat = Catalogue::shipped();
    for entry in cat.entries.iter().filter(|e| e.genus <= 1) {
        let map = MapRef {
            entry,
            dual: false,
            mirror: false,
        };
        for chops in Chops::all() {
            let (_, genus) = chopped_genus(map, chops);
            if genus > 30 {
                continue;
            }
            let ts = TargetSurface::build(map, chops).unwrap();
            assert_eq!(ts.surface.tiles(), 2 * 2 * entry.rotation_order as usize);
            assert_eq!(
                ts.surface.genus(),
                ts.expected_genus(),
                "{}/{chops}",
                entry.name
            );
            assert_eq!(ts.expected_genus(), genus);
        }
    }
}

#[test]
fn every_target_up_to_genus_20_is_a_face_transitive_map_of_its_signature() {
    let limits = TargetLimits {
        max_genus: 20,
        ..TargetLimits::default()
    };
    let (all, undecided) = targets(Catalogue::shipped(), &limits);
    assert!(undecided.is_empty(), "{undecided:?}");
    assert!(all.len() > 20, "{}", all.len());
    let mut ids: Vec<&str> = all.iter().map(|t| t.id.as_str()).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), all.len(), "ids are unique");
    for t in &all {
        check_target(&target_surface(&t.base, &t.chops), t);
    }
}

/// A target is a face-transitive map of its signature on its surface: the genus 2g + k − 1,
/// |H_T| faces of |A_T| tiles, H_T (rebuilt from its words) even, swapping the walls, with a
/// genus-0 quotient, and A_T a convex region on the outer wall.
fn check_target(ts: &TargetSurface, t: &Target) {
    {
        assert_eq!(t.genus, ts.expected_genus(), "{}", t.id);
        assert_eq!(t.h_order * t.tiles_per_face, t.group_order, "{}", t.id);
        assert!(
            t.signature_full
                .satisfies_riemann_hurwitz(ts.surface.euler_characteristic(), t.h_order),
            "{}",
            t.id
        );
        assert_eq!(t.signature_full.genus, 0);
        // rebuild H_T from its generator words on a fresh enumeration
        let words: Vec<Word> = t
            .h_generators
            .iter()
            .map(|w| Word::parse(w).unwrap())
            .collect();
        let h = ts.surface.group.subgroup_of_words(&words);
        assert_eq!(h.order(), t.h_order);
        assert!(
            h.elements.iter().all(|&x| ts.surface.parity(x) == 0),
            "{}: even",
            t.id
        );
        assert!(
            h.elements.iter().any(|&x| ts.wall[x as usize] == 1),
            "{}: swaps walls",
            t.id
        );
        let tiles: Vec<Element> = t
            .region
            .iter()
            .map(|w| ts.surface.group.eval(&parse_tile(w)))
            .collect();
        check_region(&ts.surface, &h, &tiles, Some(&ts.outer_wall()))
            .unwrap_or_else(|e| panic!("{}: {e}", t.id));
        assert_eq!(factor::signature(&ts.surface, &h).to_string(), t.signature);
    }
}

/// Recursive targets (#27 §2): every reflexible map of genus 2 and every dual, doubled with each
/// chop set up to genus 12, has genus 2g + k − 1, and each of its targets is a face-transitive
/// map of its signature whose id rebuilds it; asking for its mesh says that it is recursive.
#[test]
fn recursive_targets_on_genus_2_bases_are_face_transitive_maps_of_their_signature() {
    let cat = Catalogue::shipped();
    let bases: Vec<MapRef> = cat
        .entries
        .iter()
        .filter(|e| e.genus == 2 && e.listed_reflexible)
        .flat_map(|entry| {
            [false, true].map(|dual| MapRef {
                entry,
                dual,
                mirror: false,
            })
        })
        .collect();
    let limits = TargetLimits {
        max_genus: 12,
        ..TargetLimits::default()
    };
    let found = doubled_surface_targets(bases.iter().copied(), &limits);
    let mut targets = 0;
    for (ts, on) in &found {
        assert_eq!(ts.surface.genus(), ts.expected_genus(), "{}", ts.base);
        assert!(ts.expected_genus() <= 12, "{}", ts.base);
        assert!(on.undecided.is_empty(), "{}: {:?}", ts.base, on.undecided);
        for t in &on.targets {
            check_target(ts, t);
            targets += 1;
        }
        if let Some(t) = on.targets.first() {
            let (again, rebuilt) = target_by_id(cat, &t.id, &limits).unwrap();
            assert_eq!(rebuilt.key, t.key, "{}", t.id);
            assert!(matches!(
                crate::target_mesh::TargetMesher::new(&again),
                Err(crate::target_mesh::MeshError::RecursiveMesh(_))
            ));
        }
    }
    // Every genus-2 map has a corner type with at most 9 points (R2.1, with the most, has 6
    // vertices), so each base has a surface within genus 4 + 9 − 1 = 12.
    let mut with_surface: Vec<String> = found.iter().map(|(ts, _)| ts.base.clone()).collect();
    with_surface.dedup();
    assert_eq!(
        with_surface,
        bases.iter().map(|m| m.name()).collect::<Vec<_>>()
    );
    assert!(
        targets > found.len(),
        "{targets} targets on {} surfaces",
        found.len()
    );
}

/// Candidates counted with GAP 4.12: ConjugacyClassesSubgroups of G_T⁺ merged under conjugation
/// in G_T, keeping those not inside the wall-preserving <a,b,c> with a genus-0 quotient. (How many
/// of them have a convex region on one wall is this program's own finding.)
#[test]
fn candidate_subgroups_agree_with_gap() {
    for (base, chops, candidates, targets) in [
        ("tetrahedron", "M", 4, 4),
        ("cube", "N", 9, 9),
        ("octahedron", "M", 9, 9),
        ("hosohedron-4", "MN", 8, 8),
        ("T44-2-0", "M", 21, 19),
        ("icosahedron", "M", 3, 3),
        ("hosohedron-8", "M", 14, 13),
        ("dihedron-8", "O", 14, 13),
        ("T36-1-1", "M", 5, 5),
        ("dihedron-6", "MO", 9, 9),
        ("hosohedron-5", "MNO", 3, 3),
        ("T63-2-0", "N", 7, 7),
        ("dodecahedron", "N", 3, 3),
        ("T44-1-1", "MNO", 4, 4),
    ] {
        let ts = target_surface(base, chops);
        let found = targets_on(&ts, &TargetLimits::default());
        assert_eq!(found.candidates, candidates, "{base}/{chops}");
        assert!(found.undecided.is_empty());
        assert_eq!(
            found.targets.len(),
            targets,
            "{base}/{chops}: convex regions"
        );
    }
}

/// The dual of a hosohedron is a dihedron (a ↔ c, M ↔ N): chopping dual corner types must give
/// the same targets, though the region search walks them differently.
#[test]
fn hosohedra_and_dihedra_give_dual_targets() {
    let summary = |base: &str, chops: &str| {
        let found = targets_on(&target_surface(base, chops), &TargetLimits::default());
        assert!(found.undecided.is_empty(), "{base}/{chops}");
        let mut s: Vec<(usize, String, usize)> = found
            .targets
            .iter()
            .map(|t| (t.h_order, t.signature.clone(), t.fingerprint.classes))
            .collect();
        s.sort();
        s
    };
    for n in 2..=8 {
        for (chops, dual) in [
            ("M", "N"),
            ("O", "O"),
            ("MN", "MN"),
            ("MO", "NO"),
            ("MNO", "MNO"),
        ] {
            let (hoso, di) = (format!("hosohedron-{n}"), format!("dihedron-{n}"));
            let (_, genus) = chopped_genus(
                Catalogue::shipped().find(&hoso).unwrap(),
                Chops::parse(chops).unwrap(),
            );
            if genus < 2 {
                continue;
            }
            assert_eq!(summary(&hoso, chops), summary(&di, dual), "{hoso}/{chops}");
        }
    }
}

/// Every target id up to genus 6 reads back as the parts it was written from, and the parts
/// name its surface: the id is a type, not a string taken apart by hand.
#[test]
fn target_ids_round_trip_through_their_parts() {
    let limits = TargetLimits {
        max_genus: 6,
        ..Default::default()
    };
    let (targets, _) = targets(Catalogue::shipped(), &limits);
    assert!(targets.len() > 50, "{} targets", targets.len());
    for t in &targets {
        let id: TargetId = t.id.parse().unwrap_or_else(|e| panic!("{}: {e}", t.id));
        assert_eq!(id.to_string(), t.id);
        assert_eq!(
            (&id.base, &id.chops, id.h_order),
            (&t.base, &t.chops, t.h_order)
        );
    }
    for bad in [
        "tetrahedron+d/M/24",
        "tetrahedron+d/M/a",
        "+d/M/24a",
        "wheel-7/14A",
        "cube",
    ] {
        assert!(
            matches!(bad.parse::<TargetId>(), Err(TargetError::BadId(_))),
            "{bad}"
        );
    }
}
