use super::*;
use crate::catalog::Catalogue;
use crate::group::isomorphism::extend;
use crate::group::{Element, EnumerationLimits, Group, Word};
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

/// A passed deadline, or a spent work allowance, stops a search that would succeed.
#[test]
fn a_passed_deadline_or_spent_work_stops_a_search_that_would_succeed() {
    use crate::allowance::with_work;
    let g = doubled(3, 3);
    let target = vector(&g, &["bc", "ca", "ad", "db"], &[3, 2, 2, 2]);
    let m = Catalogue::shipped().find("R3.1").unwrap();
    let r = RegularMap::build(m).unwrap();
    let (p, q) = m.pq();
    let limits = SearchLimits {
        deadline: Some(std::time::Instant::now()),
        ..Default::default()
    };
    let failure = align(&r.group, p, q, &target, limits).unwrap_err();
    assert_eq!(failure.reason, FailureReason::OutOfTime);
    let limits = SearchLimits::default();
    assert!(align(&r.group, p, q, &target, limits).is_ok());
    let failure = with_work(0, || align(&r.group, p, q, &target, limits)).unwrap_err();
    assert_eq!(failure.reason, FailureReason::OutOfTime);
    assert!(with_work(10_000_000, || align(&r.group, p, q, &target, limits)).is_ok());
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

use crate::target::{Target, TargetLimits, TargetSurface, targets_on};

fn target_surface(base: &str, chops: &str) -> TargetSurface {
    TargetSurface::named(Catalogue::shipped(), base, chops).unwrap()
}

/// The targets on these bases whose stored regions read as chains, with their chains.
fn chained_targets(bases: &[(&str, &str)]) -> Vec<(TargetSurface, Vec<(Target, chain::Chain)>)> {
    bases
        .iter()
        .map(|&(base, chops)| {
            let ts = target_surface(base, chops);
            let chained = targets_on(&ts, &TargetLimits::default())
                .targets
                .into_iter()
                .filter_map(|t| {
                    let c = chain::chain(&ts.surface, &t.subgroup, &t.region_tiles).ok()?;
                    Some((t, c))
                })
                .collect();
            (ts, chained)
        })
        .collect()
}

/// One seeded random braid move.
fn random_braid_move(g: &Group, v: &mut [Element], orders: &mut [u32], seed: &mut u64) {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let i = (*seed >> 33) as usize % (v.len() - 1);
    super::driver::braid_move(g, v, orders, i, *seed & 1 == 1);
}

#[test]
fn target_regions_read_as_chains_give_cone_vectors_of_their_signature() {
    let mut chains = 0;
    for (ts, chained) in chained_targets(&[
        ("tetrahedron", "M"),
        ("tetrahedron", "MN"),
        ("hosohedron-4", "MN"),
        ("hosohedron-8", "M"),
        ("cube", "N"),
        ("octahedron", "M"),
    ]) {
        for (t, chain) in chained {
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

use crate::align::cut::CutLimits;
use crate::align::driver::{
    DriverLimits, MapSide, WalkLimits, align_on_matches, align_on_target, braid_to, chain_vectors,
    star_vectors,
};
use crate::align::matching::{TargetIndex, genus_zero_classes, matches};
use crate::align::transport::StarCheck;

/// Cut chains at most `max_regions`, the walk otherwise as by default.
fn chains(max_regions: usize) -> CutLimits {
    CutLimits {
        max_regions,
        ..Default::default()
    }
}
use crate::catalog::MapRef;
use crate::group::Subgroup;
use crate::surface::Surface;

/// A deadline that has passed stops the driver before it prepares any target: every matched
/// target of the maps of genus 2–3 fails as out of time, with no search run.
#[test]
fn the_driver_prepares_no_target_after_its_deadline() {
    let cat = Catalogue::shipped();
    let mut tried = 0;
    for m in cat.maps_with_duals(2, 3) {
        let surface = Surface::regular(m).unwrap();
        let (p, q) = m.pq();
        let index = TargetIndex::of_genus(cat, m.genus() as i64);
        let found = matches(&surface, &index);
        let mut limits = DriverLimits::default();
        limits.search.deadline = Some(std::time::Instant::now());
        let side = MapSide::flags(&surface, p, q);
        let attempts = align_on_matches(cat, &side, &index, &found, None, &limits);
        assert!(attempts.found.is_none(), "{}", m.name());
        for f in &attempts.failures {
            assert_eq!(f.reason, FailureReason::OutOfTime, "{}", f.target);
            assert_eq!((f.searches, f.braid_states), (0, 0), "{}", f.target);
        }
        tried += attempts.failures.len();
    }
    assert!(tried > 20, "{tried} targets");
}

/// Aligns a map on its matches (one target when given) and checks the proof and the tiling.
fn drive(map: &str, only: Option<&str>) -> crate::align::driver::TargetAlignment {
    let cat = Catalogue::shipped();
    let m = cat.find(map).unwrap();
    let surface = Surface::regular(m).unwrap();
    let (p, q) = m.pq();
    let index = TargetIndex::of_genus(cat, m.genus() as i64);
    let found = matches(&surface, &index);
    let side = MapSide::flags(&surface, p, q);
    let attempts = align_on_matches(cat, &side, &index, &found, only, &DriverLimits::default());
    let aligned = attempts
        .found
        .unwrap_or_else(|| panic!("{map}: {:?}", attempts.failures));
    // The proof, rebuilt from the reported rotations and images.
    let target = index
        .targets
        .iter()
        .find(|t| t.id == aligned.target)
        .unwrap();
    let ts = target_surface(&target.base, &target.chops);
    let cone = ConeVector {
        group: &ts.surface.group,
        rotations: aligned.rotations.clone(),
        orders: aligned.orders.clone(),
    };
    let images: Vec<_> = aligned.alignment.cones.iter().map(|c| c.element).collect();
    let phi = extend(&ts.surface.group, &cone.rotations, &surface.group, &images).unwrap();
    assert_eq!(phi.order(), target.h_order, "{map}");
    assert_eq!(
        ts.surface.group.subgroup(&cone.rotations).order(),
        target.h_order
    );
    let (overlapping, samples) = aligned.alignment.overlapping_samples(100);
    assert_eq!(overlapping, 0, "{map}: copies overlap ({samples} samples)");
    assert!(samples >= 100 * (1 + 2 * (aligned.orders.len() - 1)));
    aligned
}

#[test]
fn the_must_show_maps_align_with_non_overlapping_copies() {
    let cases = [
        ("R5.6", Some("hosohedron-4+d/MN/16a")),
        ("R3.1", Some("tetrahedron+d/M/24a")),
        ("R7.1", None),
        ("R4.2", None),
        ("R4.2'", None),
        ("R9.16", None),
        ("R9.16'", None),
        ("R19.3", None),
        ("R19.3'", None),
        ("R29.10", None),
        ("R29.10'", None),
    ];
    for (map, only) in cases {
        let a = drive(map, only);
        if let Some(id) = only {
            assert_eq!(a.target, id);
        }
    }
}

#[test]
fn hurwitz_map_aligns_on_the_wheel_and_the_s3_torus_target_but_not_on_the_c2_cubed_ones() {
    // Fewest cone points first: the 7-spoked wheel's D7 has 5, the torus target's S3 has 7.
    let a = drive("R7.1", None);
    assert_eq!(a.target, "wheel-7/14a");
    assert_eq!(a.orders.len(), 5);
    let a = drive("R7.1", Some("T36-1-1+d/M/6a"));
    assert_eq!(a.orders.len(), 7);
    // The C2³ targets of genus 7 act differently: each involution of R7.1's C2³ fixes one
    // orbit of edge midpoints, while these targets repeat involutions among their cone points.
    let cat = Catalogue::shipped();
    let m = cat.find("R7.1").unwrap();
    let surface = Surface::regular(m).unwrap();
    let index = TargetIndex::of_genus(cat, 7);
    let found = matches(&surface, &index);
    let side = MapSide::flags(&surface, 3, 7);
    let id = "hosohedron-8+d/M/8a";
    let target = index.targets.iter().find(|t| t.id == id).unwrap();
    let ts = target_surface("hosohedron-8", "M");
    let subgroups: Vec<_> = found
        .iter()
        .filter(|x| x.target == id)
        .map(|x| x.subgroup.clone())
        .collect();
    let failure = align_on_target(&side, &subgroups, &ts, target, &DriverLimits::default())
        .expect_err("different actions cannot align");
    assert_eq!(failure.reason, FailureReason::NoIsomorphism);
    assert_eq!(failure.searches, 0, "proven before any search");
}

#[test]
fn braid_moves_keep_the_product_and_the_group() {
    let ts = target_surface("tetrahedron", "M");
    let t = targets_on(&ts, &TargetLimits::default())
        .targets
        .into_iter()
        .find(|t| t.id == "tetrahedron+d/M/24a")
        .unwrap();
    let g = &ts.surface.group;
    let v = &chain_vectors(
        &ts.surface,
        &t.subgroup,
        Some(&t.region_tiles),
        None,
        &DriverLimits::default(),
    )[0];
    // The orbit walk to its own vector finds it at once; to a conjugate it needs no move either
    // (an inner automorphism), and every vector it visits keeps product 1 and generates H_T.
    let found = braid_to(
        g,
        &v.rotations,
        &v.orders,
        g,
        &v.rotations,
        &v.orders,
        WalkLimits::states(10),
    );
    assert_eq!(found.found.unwrap().2, Vec::<i32>::new());
    let rotated: Vec<_> = v.rotations[1..]
        .iter()
        .chain(&v.rotations[..1])
        .copied()
        .collect();
    let orders: Vec<u32> = v.orders[1..]
        .iter()
        .chain(&v.orders[..1])
        .copied()
        .collect();
    let walk = braid_to(
        g,
        &v.rotations,
        &v.orders,
        g,
        &rotated,
        &orders,
        WalkLimits::states(100_000),
    );
    let (w, w_orders, braid) = walk
        .found
        .expect("a cyclic shift is a braid up to conjugacy");
    assert!(!braid.is_empty());
    assert_eq!(w.iter().fold(0, |x, &y| g.mul(x, y)), 0);
    assert_eq!(g.subgroup(&w).order(), 24);
    for (&x, &m) in w.iter().zip(&w_orders) {
        assert_eq!(g.element_order(x), m);
    }
}

#[test]
fn a_chain_region_read_as_a_star_gives_its_chain_vector() {
    let ts = target_surface("hosohedron-4", "MN");
    let t = targets_on(&ts, &TargetLimits::default())
        .targets
        .into_iter()
        .find(|t| t.id == "hosohedron-4+d/MN/16a")
        .unwrap();
    let limits = DriverLimits::default();
    let chains = chain_vectors(
        &ts.surface,
        &t.subgroup,
        Some(&t.region_tiles),
        None,
        &limits,
    );
    let stars = star_vectors(
        &ts.surface,
        &t.subgroup,
        Some(&t.region_tiles),
        None,
        &limits,
    );
    assert!(!stars.is_empty());
    assert!(
        stars.iter().any(|s| s.rotations == chains[0].rotations),
        "the star from B₁ is the chain"
    );
}

/// Maps of genus 2..=max_genus (and their duals), reflexible ones only (392 genus-0 chain
/// self-alignments up to genus 4).
fn maps_up_to(max_genus: u32) -> Vec<MapRef<'static>> {
    Catalogue::shipped()
        .entries
        .iter()
        .filter(|e| (2..=max_genus).contains(&e.genus) && e.listed_reflexible)
        .flat_map(|entry| {
            [false, true].into_iter().map(move |dual| MapRef {
                entry,
                dual,
                mirror: false,
            })
        })
        .collect()
}

#[test]
fn every_small_map_aligns_on_itself_through_its_chain_regions() {
    let limits = DriverLimits {
        regions: 1,
        region_steps: 20_000,
        ..DriverLimits::default()
    };
    let mut cases = 0;
    for map in maps_up_to(4) {
        let surface = Surface::regular(map).unwrap();
        let (p, q) = map.pq();
        let whole = surface.tiles() / 2;
        for (class, _) in genus_zero_classes(&surface, whole) {
            let h = &class.subgroup;
            let Some(v) = chain_vectors(&surface, h, None, None, &limits)
                .into_iter()
                .next()
            else {
                continue;
            };
            let cone = ConeVector {
                group: &surface.group,
                rotations: v.rotations.clone(),
                orders: v.orders.clone(),
            };
            let found = align(&surface.group, p, q, &cone, limits.search)
                .unwrap_or_else(|f| panic!("{}: |H| = {}: {:?}", map.name(), h.order(), f));
            let images: Vec<_> = found.cones.iter().map(|c| c.element).collect();
            let phi = extend(&surface.group, &v.rotations, &surface.group, &images).unwrap();
            assert_eq!(phi.order(), h.order());
            assert_eq!(found.overlapping_samples(20).0, 0, "{}", map.name());
            cases += 1;
        }
    }
    assert!(cases > 300, "only {cases} cases");
}

#[test]
fn the_tight_corner_walk_finds_every_corner_a_generous_walk_finds() {
    use super::search::{corner_candidates, corners_reached};
    use crate::geometry::Triangle;
    let mut shapes = std::collections::BTreeSet::new();
    for entry in Catalogue::shipped().conder_reflexible() {
        if entry.genus <= 10 {
            shapes.insert((entry.p, entry.q));
        }
    }
    assert!(shapes.len() > 20, "{} shapes", shapes.len());
    for &(p, q) in &shapes {
        let m = Catalogue::shipped()
            .conder_reflexible()
            .find(|e| (e.p, e.q) == (p, q))
            .unwrap();
        let r = RegularMap::build(crate::catalog::MapRef {
            entry: m,
            dual: false,
            mirror: false,
        })
        .unwrap();
        let triangle = Triangle::new(p, q);
        let radius = 1.5;
        let points = |list: Vec<super::search::CornerPoint>| -> Vec<(i64, i64)> {
            let mut v: Vec<_> = list
                .iter()
                .map(|c| {
                    (
                        (c.point.re * 1e7).round() as i64,
                        (c.point.im * 1e7).round() as i64,
                    )
                })
                .collect();
            v.sort_unstable();
            v
        };
        let tight = points(corner_candidates(&r.group, &triangle, radius));
        // Twice the bound the tight walk uses, and then some.
        let farthest = [triangle.m, triangle.n, triangle.o]
            .iter()
            .map(|&c| triangle.geometry.distance(triangle.centre, c))
            .fold(0.0, f64::max);
        let reach = radius + 2.0 * farthest + 0.5;
        let generous = points(corners_reached(
            &crate::tiles::MapTiles::flags(&r.group),
            &triangle,
            radius,
            reach,
        ));
        assert!(!tight.is_empty());
        assert_eq!(tight, generous, "{{{p},{q}}}");
    }
}

#[test]
fn class_profiles_are_kept_by_braid_moves() {
    use super::driver::class_profile;
    let mut walked = 0;
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    for (ts, chained) in chained_targets(&[
        ("tetrahedron", "M"),
        ("hosohedron-4", "MN"),
        ("cube", "N"),
        ("dihedron-6", "NO"),
    ]) {
        for (t, c) in chained {
            let g = &ts.surface.group;
            let profile = class_profile(g, &t.subgroup, &c.rotations);
            let (mut v, mut orders) = (c.rotations.clone(), c.orders.clone());
            for _ in 0..40 {
                random_braid_move(g, &mut v, &mut orders, &mut seed);
                assert_eq!(class_profile(g, &t.subgroup, &v), profile, "{}", t.id);
            }
            walked += 1;
        }
    }
    assert!(walked > 10, "only {walked} vectors walked");
}

/// Calls `f` with each chain vector of the small targets' regions (in its target's group) and a
/// vector of the same braid orbit, six seeded random moves away, with its orders.
fn with_braided_vectors(
    seed: u64,
    mut f: impl FnMut(&Group, &Target, &chain::Chain, Vec<Element>, Vec<u32>),
) {
    let mut seed = seed;
    for (ts, chained) in
        chained_targets(&[("tetrahedron", "M"), ("cube", "N"), ("hosohedron-4", "MN")])
    {
        for (t, c) in chained {
            let g = &ts.surface.group;
            let (mut v, mut v_orders) = (c.rotations.clone(), c.orders.clone());
            for _ in 0..6 {
                random_braid_move(g, &mut v, &mut v_orders, &mut seed);
            }
            f(g, &t, &c, v, v_orders);
        }
    }
}

#[test]
fn braid_walks_in_a_multiplication_table_match_walks_in_the_group() {
    use super::driver::{Cayley, WalkLimits, walk_orbit};
    let mut compared = 0;
    with_braided_vectors(12345, |g, t, c, v, v_orders| {
        let pairs: Vec<u32> = v
            .windows(2)
            .map(|p| g.element_order(g.mul(p[0], p[1])))
            .collect();
        let in_group = walk_orbit(
            g,
            &c.rotations,
            &c.orders,
            &v_orders,
            &pairs,
            WalkLimits::states(5000),
            |w| w == &v[..],
        );
        let table = Cayley::of(g, &c.rotations).unwrap();
        let start: Vec<_> = c.rotations.iter().map(|x| table.number[x]).collect();
        let in_table = walk_orbit(
            &table,
            &start,
            &c.orders,
            &v_orders,
            &pairs,
            WalkLimits::states(5000),
            |w| {
                w.iter()
                    .map(|&i| table.elements[i as usize])
                    .eq(v.iter().copied())
            },
        );
        assert_eq!(in_group.states, in_table.states, "{}", t.id);
        let (a, b) = (in_group.found.unwrap(), in_table.found.unwrap());
        assert_eq!(a.2, b.2, "{}: the same braid", t.id);
        compared += 1;
    });
    assert!(compared > 10, "only {compared} walks compared");
}

#[test]
fn braid_walks_up_to_conjugacy_reach_the_same_vectors_in_fewer_states() {
    use super::driver::{Cayley, Conjugation, UpToConjugacy, WalkLimits, braid_move, walk_orbit};
    let mut compared = 0;
    with_braided_vectors(777, |g, t, c, v, v_orders| {
        let table = Cayley::of(g, &c.rotations).unwrap();
        let m = table.elements.len() as Element;
        // The braided vector conjugated too, by an element of H picked from the vector.
        let by = v.iter().fold(0, |s: u64, &x| s.wrapping_mul(31) + x as u64) % m as u64;
        let v: Vec<Element> = v
            .iter()
            .map(|x| table.conjugate(table.number[x], by as Element))
            .collect();
        let pairs: Vec<u32> = v
            .windows(2)
            .map(|p| table.product_order(p[0], p[1]))
            .collect();
        let conjugate_of_v = |w: &[Element]| {
            (0..m).any(|h| w.iter().zip(&v).all(|(&x, &y)| table.conjugate(x, h) == y))
        };
        let start: Vec<_> = c.rotations.iter().map(|x| table.number[x]).collect();
        let limits = WalkLimits::states(20_000);
        let plain = walk_orbit(
            &table,
            &start,
            &c.orders,
            &v_orders,
            &pairs,
            limits,
            conjugate_of_v,
        );
        let classes = UpToConjugacy::new(&table);
        let quotient = walk_orbit(
            &classes,
            &start,
            &c.orders,
            &v_orders,
            &pairs,
            limits,
            conjugate_of_v,
        );
        assert!(plain.found.is_some(), "{}", t.id);
        let (_, _, braid) = quotient
            .found
            .expect("the walk up to conjugacy reaches v too");
        assert!(
            quotient.states <= plain.states,
            "{}: {} > {}",
            t.id,
            quotient.states,
            plain.states
        );
        // Its braid, applied to the start itself, gives a conjugate of v.
        let (mut w, mut w_orders) = (start.clone(), c.orders.clone());
        for &mv in &braid {
            braid_move(
                &table,
                &mut w,
                &mut w_orders,
                mv.unsigned_abs() as usize - 1,
                mv < 0,
            );
        }
        assert!(
            conjugate_of_v(&w),
            "{}: the braid reaches v up to conjugacy",
            t.id
        );
        assert_eq!(w_orders, v_orders);
        compared += 1;
    });
    assert!(compared > 10, "only {compared} walks compared");
}

/// The own vectors of every genus-0 subgroup H of the maps up to genus `max_genus` (and their
/// duals), read from the cut chains `limits` allow and the stars as `check` says: per map, its surface,
/// and per class its subgroup and placed vectors.
fn own_vectors_up_to(
    max_genus: u32,
    (limits, check): (CutLimits, StarCheck),
    mut each: impl FnMut(MapRef, &Surface, &Subgroup, &[super::transport::OwnVector]),
) {
    use super::transport::own_vectors;
    use crate::geometry::Triangle;
    use crate::tiles::MapTiles;
    for map in maps_up_to(max_genus) {
        let surface = Surface::regular(map).unwrap();
        let (p, q) = map.pq();
        let triangle = Triangle::new(p, q);
        let tiles = MapTiles::flags(&surface.group);
        let whole = surface.tiles() / 2;
        for (class, _) in genus_zero_classes(&surface, whole) {
            let h = &class.subgroup;
            let own = own_vectors(&surface, &tiles, &triangle, h, (limits, check));
            each(map, &surface, h, &own);
        }
    }
}

#[test]
fn every_own_vector_is_a_standard_vector_of_its_subgroup_or_of_its_mirror_image() {
    let mut vectors = 0;
    own_vectors_up_to(3, (chains(1), StarCheck::Proof), |map, surface, h, own| {
        let g = &surface.group;
        assert!(
            !own.is_empty(),
            "{}: |H| = {}: no own vector",
            map.name(),
            h.order()
        );
        for v in own {
            assert_eq!(v.rotations.iter().fold(0, |x, &y| g.mul(x, y)), 0);
            assert_eq!(
                g.subgroup(&v.rotations).order(),
                h.order(),
                "{}",
                map.name()
            );
            // In H_S, or for a mirror image in its conjugate by the mirror a.
            let a = g.eval(&Word(vec![0]));
            let mirrored = |x: Element| g.mul(g.mul(a, x), a);
            let direct = v.rotations.iter().all(|&x| h.contains(x));
            let mirror = v.rotations.iter().all(|&x| h.contains(mirrored(x)));
            assert!(direct || mirror, "{}", map.name());
            for (&x, &m) in v.rotations.iter().zip(&v.orders) {
                assert_eq!(g.element_order(x), m);
            }
            vectors += 1;
        }
    });
    assert!(vectors > 500, "only {vectors} vectors");
}

/// A map's own vector braided at random is a target vector whose alignment is the own one's
/// points moved back: it must close and give the isomorphism whenever its polygon is convex.
#[test]
fn own_vectors_braided_at_random_are_transported_back_into_alignments() {
    use super::transport::{TransportFailure, transported};
    use crate::geometry::Triangle;
    use crate::tiles::MapTiles;
    let (mut tried, mut aligned) = (0, 0);
    let mut seed = 2026u64;
    // Read as the model builder reads them for transport: unchecked stars too.
    own_vectors_up_to(
        3,
        (chains(1), StarCheck::Transport),
        |map, surface, h, own| {
            let (p, q) = map.pq();
            let triangle = Triangle::new(p, q);
            let tiles = MapTiles::flags(&surface.group);
            let v = &own[(seed % own.len() as u64) as usize];
            let (mut w, mut orders) = (v.rotations.clone(), v.orders.clone());
            for _ in 0..(seed >> 40) % 6 {
                random_braid_move(&surface.group, &mut w, &mut orders, &mut seed);
            }
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            let cone = ConeVector {
                group: &surface.group,
                rotations: w,
                orders,
            };
            let walk = WalkLimits::states(20_000);
            tried += 1;
            match transported(&tiles, &triangle, (surface, own), &cone, walk) {
                Ok(a) => {
                    let images: Vec<_> = a.cones.iter().map(|c| c.element).collect();
                    let phi =
                        extend(&surface.group, &cone.rotations, &surface.group, &images).unwrap();
                    assert_eq!(phi.order(), h.order());
                    assert_eq!(a.overlapping_samples(20).0, 0, "{}", map.name());
                    aligned += 1;
                }
                Err(TransportFailure::NotConvex) => {}
                Err(e) => panic!("{}: |H| = {}: {e}", map.name(), h.order()),
            }
        },
    );
    assert!(tried > 100, "only {tried} tried");
    assert!(aligned * 10 >= tried * 9, "{aligned} of {tried} aligned");
}

/// The stars a transport reads unchecked are there wherever the checked ones of a proof are: a
/// class with a checked star has an unchecked one (a star that does not generate H_S looks
/// farther, as one not read does). Stars alone, no chains, so that the chains do not hide a
/// class without stars. (Up to genus 4 no class has unchecked stars alone; R8.8's class on
/// `wheel-4x2/8a` does, see `mapping::model`'s tests.)
#[test]
fn unchecked_stars_are_read_wherever_checked_ones_are() {
    let mut checked = Vec::new();
    own_vectors_up_to(4, (chains(0), StarCheck::Proof), |map, _, h, own| {
        checked.push((map.name(), h.order(), !own.is_empty()));
    });
    let mut classes = 0;
    own_vectors_up_to(4, (chains(0), StarCheck::Transport), |map, _, h, own| {
        let (name, order, proof) = &checked[classes];
        assert_eq!(
            (name, *order),
            (&map.name(), h.order()),
            "the same classes in turn"
        );
        assert!(
            !proof || !own.is_empty(),
            "{name}: |H| = {order}: checked stars only"
        );
        classes += 1;
    });
    assert_eq!(classes, checked.len());
    assert!(classes > 500, "only {classes} classes");
}

/// No vector read off an unchecked star stands in a proof that actions differ: the checked
/// policy reads only certain vectors, the proofs' filter drops every uncertain one read
/// unchecked, and the screen's vectors of each class are those of the checked policy.
#[test]
fn an_unchecked_star_never_stands_in_a_proof_that_actions_differ() {
    use super::driver::{MapProofs, PROOF_CHAINS, proof_vectors_of};
    let mut uncertain = 0;
    own_vectors_up_to(4, (chains(0), StarCheck::Transport), |map, _, h, own| {
        let certain: Vec<&[Element]> = own
            .iter()
            .filter(|v| v.certain())
            .map(|v| &v.rotations[..])
            .collect();
        uncertain += own.len() - certain.len();
        let proof = proof_vectors_of(own.to_vec());
        let kept: Vec<&[Element]> = proof.iter().map(|v| &v.rotations[..]).collect();
        assert_eq!(kept, certain, "{}: |H| = {}", map.name(), h.order());
    });
    assert!(uncertain > 0, "the sample has no unchecked star to refuse");
    let limits = DriverLimits::default();
    // Read as the screen reads them: its chains, its walk's steps.
    let read = CutLimits {
        max_regions: PROOF_CHAINS,
        max_steps: limits.region_steps,
        deadline: None,
    };
    own_vectors_up_to(4, (read, StarCheck::Proof), |map, surface, h, own| {
        assert!(own.iter().all(|v| v.certain()), "{}", map.name());
        if own.is_empty() {
            return;
        }
        let (p, q) = map.pq();
        let mut proofs = MapProofs::new(surface, p, q);
        let screened: Vec<&[Element]> = proofs
            .vectors(h, &limits)
            .iter()
            .map(|(v, _)| &v.rotations[..])
            .collect();
        let own: Vec<&[Element]> = own.iter().map(|v| &v.rotations[..]).collect();
        assert_eq!(screened, own, "{}: |H| = {}", map.name(), h.order());
    });
}
