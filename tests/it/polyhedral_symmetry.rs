//! The symmetric polyhedral search: the automorphisms of a map's complex (one per flag), the
//! rotation found in a moved and shaken solid, the start made exactly symmetric under it, and a
//! search that keeps it.

use regmap::catalog::Catalogue;
use regmap::polyhedral::Polyhedron;
use regmap::polyhedral::TriangleMap;
use regmap::polyhedral::complex::sorted;
use regmap::polyhedral::search::{SearchOptions, TEMPERATURE, untangle};
use regmap::polyhedral::symmetry::{ROTATION_FIT, Rotation, SymmetryChoice, symmetric_start};
use regmap::regular::RegularMap;
use std::collections::HashSet;
use std::time::Duration;

#[test]
fn a_simplicial_maps_complex_has_one_automorphism_per_flag() {
    let maps = Catalogue::shipped().maps_with_duals(2, 5);
    let mut checked = 0;
    for map in maps.into_iter().filter(|m| m.pq().0 == 3 && !m.is_chiral()) {
        let regular = RegularMap::build(map).unwrap();
        let Ok(complex) = TriangleMap::of(&regular).unwrap().simplicial() else {
            continue;
        };
        let automorphisms = complex.automorphisms();
        assert_eq!(automorphisms.len(), regular.group.order(), "{}", map.name());
        let faces: HashSet<[u32; 3]> = complex.triangles.iter().map(|&t| sorted(t)).collect();
        let distinct: HashSet<&Vec<u32>> = automorphisms.iter().collect();
        assert_eq!(distinct.len(), automorphisms.len(), "{}", map.name());
        for image in &automorphisms {
            for t in &complex.triangles {
                let moved = sorted(t.map(|v| image[v as usize]));
                assert!(faces.contains(&moved), "{}", map.name());
            }
        }
        checked += 1;
    }
    assert!(
        checked >= 3,
        "only {checked} simplicial triangle maps of genus 2-5"
    );
}

/// The icosahedron: 12 points (0, ±1, ±φ) and their cyclic shifts, a triangle on every three
/// at mutual distance 2.
fn icosahedron() -> Polyhedron {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points = Vec::new();
    for shift in 0..3 {
        for (a, b) in [(1.0, phi), (1.0, -phi), (-1.0, phi), (-1.0, -phi)] {
            let mut p = [0.0; 3];
            p[(shift + 1) % 3] = a;
            p[(shift + 2) % 3] = b;
            points.push(p);
        }
    }
    let close = |i: usize, j: usize| {
        let d: f64 = (0..3).map(|k| (points[i][k] - points[j][k]).powi(2)).sum();
        (d - 4.0).abs() < 1e-9
    };
    let mut triangles = Vec::new();
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if close(i, j) && close(j, k) && close(i, k) {
                    triangles.push([i as u32, j as u32, k as u32]);
                }
            }
        }
    }
    Polyhedron { points, triangles }
}

/// A small seeded generator for the moves and the shaking.
fn next(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// The icosahedron turned about a seeded axis, moved, and each point shaken by up to `shake`.
fn moved_icosahedron(seed: u64, shake: f64) -> Polyhedron {
    let mut state = seed;
    let mut poly = icosahedron();
    let axis = glam::DVec3::new(next(&mut state), next(&mut state), next(&mut state)) - 0.5;
    let turn = glam::DMat3::from_axis_angle(axis.normalize(), 6.0 * next(&mut state));
    let offset = glam::DVec3::splat(10.0 * next(&mut state));
    for p in &mut poly.points {
        let wobble = glam::DVec3::new(next(&mut state), next(&mut state), next(&mut state)) - 0.5;
        *p = (turn * glam::DVec3::from_array(*p) + offset + wobble * shake).to_array();
    }
    poly
}

/// The largest distance between a point turned and its image's point.
fn asymmetry(poly: &Polyhedron, rotation: &Rotation) -> f64 {
    (0..poly.points.len())
        .map(|v| {
            let turned = glam::DVec3::from_array(rotation.turn(poly.points[v], 1));
            turned.distance(glam::DVec3::from_array(
                poly.points[rotation.image[v] as usize],
            ))
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_shaken_icosahedron_is_made_exactly_symmetric_under_its_fivefold_rotation() {
    let edge = 2.0;
    for seed in 1..=20 {
        let poly = moved_icosahedron(seed, 0.05);
        let (symmetric, rotation, report) =
            symmetric_start(&poly, SymmetryChoice::Auto, edge).expect("a rotation");
        assert_eq!(report.order, 5, "seed {seed}");
        assert_eq!(rotation.order, 5, "seed {seed}");
        assert!(report.misfit <= ROTATION_FIT, "seed {seed}: {report:?}");
        // 12 vertices: two on the axis, two orbits of five.
        assert_eq!(report.orbits, 4, "seed {seed}");
        assert_eq!(symmetric.triangles, poly.triangles, "seed {seed}");
        assert!(asymmetry(&symmetric, &rotation) < 1e-9, "seed {seed}");
        assert!(symmetric.improper_pairs().is_empty(), "seed {seed}");
        // The three-fold rotation is found when asked for, and none of order 4 exists.
        let (_, three, _) = symmetric_start(&poly, SymmetryChoice::Order(3), edge).unwrap();
        assert_eq!(three.order, 3, "seed {seed}");
        assert!(symmetric_start(&poly, SymmetryChoice::Order(4), edge).is_none());
        assert!(symmetric_start(&poly, SymmetryChoice::Off, edge).is_none());
    }
}

#[test]
fn the_misfit_grows_with_the_shake_and_past_the_fit_no_rotation_is_kept() {
    let misfit = |seed: u64, shake: f64| {
        symmetric_start(
            &moved_icosahedron(seed, shake),
            SymmetryChoice::Order(5),
            2.0,
        )
        .map(|(_, _, report)| report.misfit)
    };
    let (mut small, mut large) = (0.0, 0.0);
    for seed in 1..=10 {
        // Moved rigidly only: carried exactly.
        assert!(misfit(seed, 0.0).unwrap() < 1e-9, "seed {seed}");
        small += misfit(seed, 0.02).unwrap();
        large += misfit(seed, 0.2).unwrap();
        // Shaken by up to two edges, about one edge on average: far beyond a quarter edge.
        assert_eq!(misfit(seed, 4.0), None, "seed {seed}");
    }
    assert!(
        small < large,
        "mean misfits {small} and {large} over ten seeds"
    );
}

#[test]
fn a_symmetric_search_keeps_its_rotation_and_certifies() {
    for seed in 1..=3 {
        let (mut start, rotation, _) =
            symmetric_start(&moved_icosahedron(seed, 0.05), SymmetryChoice::Auto, 2.0).unwrap();
        // Both axis vertices pushed through to the far side: every triangle at them crosses.
        for v in 0..start.points.len() {
            if rotation.orbit(v as u32).len() == 1 {
                start.points[v][2] *= -0.5;
            }
        }
        assert!(!start.improper_pairs().is_empty(), "seed {seed}");
        let options = SearchOptions {
            seed,
            budget: Duration::from_secs(20),
            symmetry: SymmetryChoice::Order(5),
            temperature: TEMPERATURE,
        };
        let outcome = untangle("icosahedron", start.clone(), options);
        let report = outcome.report.symmetry.expect("the rotation kept");
        assert_eq!(report.order, 5, "seed {seed}");
        // The end is carried by a rotation of order 5 exactly (to rounding).
        let (_, _, end) = symmetric_start(&outcome.last, SymmetryChoice::Order(5), 2.0).unwrap();
        assert!(end.misfit < 1e-9, "seed {seed}: {end:?}");
        assert!(
            outcome.report.best_improper < outcome.report.start_improper,
            "seed {seed}: {:?}",
            outcome.report
        );
        if outcome.report.certified {
            assert!(outcome.last.improper_pairs().is_empty(), "seed {seed}");
        }
    }
}
