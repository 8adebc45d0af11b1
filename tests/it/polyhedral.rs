//! Polyhedral realizations: the simplicial check of every triangle map of genus 2–10, the exact
//! triangle tests against integer arithmetic, and certificates written, read and checked.

use proptest::prelude::*;
use regmap::catalog::{Catalogue, MapRef};
use regmap::polyhedral::certificate::{self, Certificate, CertificateError};
use regmap::polyhedral::complex::{LinkDefect, sorted};
use regmap::polyhedral::exact;
use regmap::polyhedral::functional::intersection_length;
use regmap::polyhedral::search::{SearchOptions, TEMPERATURE, untangle};
use regmap::polyhedral::symmetry::SymmetryChoice;
use regmap::polyhedral::{Complex, Contact, Improper, NotSimplicial, Polyhedron, TriangleMap};
use regmap::regular::RegularMap;
use std::collections::{HashMap, HashSet};
use std::time::Duration;

fn triangle_maps(min: u32, max: u32) -> Vec<MapRef<'static>> {
    Catalogue::shipped()
        .maps_with_duals(min, max)
        .into_iter()
        .filter(|m| m.pq().0 == 3 && !m.is_chiral())
        .collect()
}

/// The link of a vertex as a degree count and a piece count, computed here on its own.
fn link_shape(faces: &[[u32; 3]], vertex: u32) -> (Vec<(u32, usize)>, usize) {
    let mut adjacent: HashMap<u32, Vec<u32>> = HashMap::new();
    for f in faces.iter().filter(|f| f.contains(&vertex)) {
        let others: Vec<u32> = f.iter().copied().filter(|&x| x != vertex).collect();
        if let [a, b] = others[..] {
            adjacent.entry(a).or_default().push(b);
            adjacent.entry(b).or_default().push(a);
        }
    }
    let mut degrees: Vec<(u32, usize)> = adjacent.iter().map(|(&v, n)| (v, n.len())).collect();
    degrees.sort_unstable();
    let mut seen = HashSet::new();
    let mut pieces = 0;
    for &start in adjacent.keys() {
        if seen.insert(start) {
            pieces += 1;
            let mut stack = vec![start];
            while let Some(x) = stack.pop() {
                for &y in &adjacent[&x] {
                    if seen.insert(y) {
                        stack.push(y);
                    }
                }
            }
        }
    }
    (degrees, pieces)
}

/// Asserts that the reason given is true of the map's faces and edges.
fn assert_reason_holds(tm: &TriangleMap, reason: &NotSimplicial, name: &str) {
    match *reason {
        NotSimplicial::RepeatedCorner { face, corners } => {
            assert_eq!(tm.faces[face as usize], corners, "{name}");
            let [a, b, c] = corners;
            assert!(a == b || b == c || a == c, "{name}: {reason}");
        }
        NotSimplicial::Loop { edge, vertex } => {
            assert_eq!(tm.edges[edge as usize], [vertex, vertex], "{name}");
        }
        NotSimplicial::ParallelEdges {
            first,
            second,
            ends,
        } => {
            assert_ne!(first, second, "{name}");
            for e in [first, second] {
                let [a, b] = tm.edges[e as usize];
                assert_eq!([a.min(b), a.max(b)], ends, "{name}: {reason}");
            }
        }
        NotSimplicial::SameCorners {
            first,
            second,
            corners,
        } => {
            assert_ne!(first, second, "{name}");
            assert_eq!(sorted(tm.faces[first as usize]), corners, "{name}");
            assert_eq!(sorted(tm.faces[second as usize]), corners, "{name}");
        }
        NotSimplicial::LinkNotCycle { vertex, defect } => {
            let (degrees, pieces) = link_shape(&tm.faces, vertex);
            match defect {
                LinkDefect::Degree {
                    link_vertex,
                    degree,
                } => {
                    assert!(
                        degrees.contains(&(link_vertex, degree)) && degree != 2,
                        "{name}"
                    )
                }
                LinkDefect::Pieces { pieces: p } => assert!(p == pieces && p != 1, "{name}"),
            }
        }
    }
}

/// Asserts, independently of the library, that a complex is a simplicial closed surface.
fn assert_simplicial(tm: &TriangleMap, name: &str) {
    let ends: HashSet<[u32; 2]> = tm
        .edges
        .iter()
        .map(|&[a, b]| [a.min(b), a.max(b)])
        .collect();
    assert_eq!(ends.len(), tm.edges.len(), "{name}: parallel edges");
    assert!(ends.iter().all(|[a, b]| a != b), "{name}: a loop");
    let faces: HashSet<[u32; 3]> = tm.faces.iter().map(|&f| sorted(f)).collect();
    assert_eq!(faces.len(), tm.faces.len(), "{name}: repeated faces");
    for v in 0..tm.vertex_count as u32 {
        let (degrees, pieces) = link_shape(&tm.faces, v);
        assert!(
            degrees.iter().all(|&(_, d)| d == 2) && pieces == 1,
            "{name}: link of {v}"
        );
    }
}

#[test]
fn every_reason_a_triangle_map_is_not_simplicial_is_true() {
    let maps = triangle_maps(2, 10);
    // R2.1, R3.1, R3.2, R7.1 alone are four; the filter must find at least those.
    assert!(
        maps.len() >= 4,
        "{} triangle maps of genus 2-10",
        maps.len()
    );
    let (mut simplicial, mut not) = (0, 0);
    for map in maps {
        let name = map.name();
        let regular = RegularMap::build(map).unwrap();
        let facts = regular.facts();
        let tm = TriangleMap::of(&regular).unwrap();
        assert_eq!(
            (tm.vertex_count, tm.edges.len(), tm.faces.len()),
            (facts.vertices, facts.edges, facts.faces),
            "{name}"
        );
        // Every edge of a face is a map edge: the face's sides are among the edges' end pairs.
        let ends: HashSet<[u32; 2]> = tm
            .edges
            .iter()
            .map(|&[a, b]| [a.min(b), a.max(b)])
            .collect();
        for &[a, b, c] in &tm.faces {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                assert!(ends.contains(&[x.min(y), x.max(y)]), "{name}: side {x}-{y}");
            }
        }
        match tm.simplicial() {
            Ok(complex) => {
                assert_simplicial(&tm, &name);
                assert_eq!(complex.triangles, tm.faces);
                simplicial += 1;
            }
            Err(reason) => {
                assert_reason_holds(&tm, &reason, &name);
                not += 1;
            }
        }
    }
    assert!(
        simplicial > 0 && not > 0,
        "{simplicial} simplicial, {not} not"
    );
}

#[test]
fn r2_1_has_more_edges_than_vertex_pairs_and_is_reported_for_it() {
    let map = Catalogue::shipped().find("R2.1").unwrap();
    let regular = RegularMap::build(map).unwrap();
    let tm = TriangleMap::of(&regular).unwrap();
    let pairs = tm.vertex_count * (tm.vertex_count - 1) / 2;
    assert!(
        tm.edges.len() > pairs,
        "{} edges, {pairs} pairs",
        tm.edges.len()
    );
    // With more edges than pairs of vertices, two edges share their ends (or one is a loop).
    let reason = tm.simplicial().unwrap_err();
    assert!(
        matches!(
            reason,
            NotSimplicial::ParallelEdges { .. } | NotSimplicial::Loop { .. }
        ),
        "{reason}"
    );
    assert_reason_holds(&tm, &reason, "R2.1");
}

#[test]
fn klein_quartic_is_simplicial_and_isomorphic_to_a_relabelling_of_itself() {
    let map = Catalogue::shipped().find("R3.1").unwrap();
    let complex = TriangleMap::of(&RegularMap::build(map).unwrap())
        .unwrap()
        .simplicial()
        .unwrap();
    let n = complex.vertex_count as u32;
    // A relabelling (multiplication by a unit mod n keeps it a bijection) and a reversed order.
    let relabel = |v: u32| (v * 5 + 3) % n;
    assert_eq!(gcd(5, n), 1);
    let mut moved = Complex {
        vertex_count: complex.vertex_count,
        triangles: complex.triangles.iter().map(|t| t.map(relabel)).collect(),
    };
    moved.triangles.reverse();
    let image = moved.isomorphism_to(&complex).expect("an isomorphism");
    let faces: HashSet<[u32; 3]> = complex.triangles.iter().map(|&t| sorted(t)).collect();
    for t in &moved.triangles {
        assert!(faces.contains(&sorted(t.map(|v| image[v as usize]))));
    }
    // Two triangles on a common side exchanging their far corners: no longer the map.
    let (s, t) = first_adjacent_pair(&moved);
    let (a, b) = (
        third_of(moved.triangles[s], moved.triangles[t]),
        third_of(moved.triangles[t], moved.triangles[s]),
    );
    let common: Vec<u32> = moved.triangles[s]
        .iter()
        .copied()
        .filter(|v| moved.triangles[t].contains(v))
        .collect();
    moved.triangles[s] = [common[0], a, b];
    moved.triangles[t] = [common[1], a, b];
    assert!(moved.isomorphism_to(&complex).is_none());
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn first_adjacent_pair(c: &Complex) -> (usize, usize) {
    for (i, t) in c.triangles.iter().enumerate() {
        for (j, u) in c.triangles.iter().enumerate().skip(i + 1) {
            if t.iter().filter(|v| u.contains(v)).count() == 2 {
                return (i, j);
            }
        }
    }
    panic!("no adjacent triangles")
}

fn third_of(t: [u32; 3], u: [u32; 3]) -> u32 {
    *t.iter().find(|v| !u.contains(v)).unwrap()
}

// ---- The exact tests against integer arithmetic ----

type I3 = [i128; 3];

fn sub(a: I3, b: I3) -> I3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: I3, b: I3) -> I3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: I3, b: I3) -> i128 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Whether the convex hulls of two point sets (segments or triangles) meet, by separating axes:
/// two convex polytopes are apart exactly when some axis among the cross products of their edge
/// directions and normals separates their projections strictly.
fn hulls_meet(p: &[I3], q: &[I3]) -> bool {
    let directions = |s: &[I3]| -> Vec<I3> {
        let mut d: Vec<I3> = (0..s.len())
            .map(|i| sub(s[(i + 1) % s.len()], s[i]))
            .collect();
        if s.len() == 3 {
            d.push(cross(d[0], d[1]));
        }
        d
    };
    let mut dirs = directions(p);
    dirs.extend(directions(q));
    let mut axes: Vec<I3> = dirs.clone();
    for (i, &a) in dirs.iter().enumerate() {
        for &b in &dirs[i + 1..] {
            axes.push(cross(a, b));
        }
    }
    let span = |s: &[I3], axis: I3| {
        let v: Vec<i128> = s.iter().map(|&x| dot(x, axis)).collect();
        (*v.iter().min().unwrap(), *v.iter().max().unwrap())
    };
    !axes.iter().any(|&axis| {
        let ((plo, phi), (qlo, qhi)) = (span(p, axis), span(q, axis));
        phi < qlo || qhi < plo
    })
}

fn proper(t: &[I3; 3]) -> bool {
    cross(sub(t[1], t[0]), sub(t[2], t[0])) != [0, 0, 0]
}

fn to_f64(t: &[I3; 3]) -> [[f64; 3]; 3] {
    t.map(|p| p.map(|x| x as f64))
}

fn coordinates(range: i64) -> impl Strategy<Value = [I3; 3]> {
    let point =
        [-range..=range, -range..=range, -range..=range].prop_map(|p: [i64; 3]| p.map(i128::from));
    [point.clone(), point.clone(), point]
}

/// Small grids give many coplanar, collinear and touching pairs; wide ones generic ones.
fn triangle() -> impl Strategy<Value = [I3; 3]> {
    prop_oneof![coordinates(2), coordinates(1_000_000)].prop_filter("proper", proper)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn disjoint_pairs_meet_exactly_when_integer_arithmetic_says(t in triangle(), u in triangle()) {
        prop_assert_eq!(exact::triangles_meet(to_f64(&t), to_f64(&u)), hulls_meet(&t, &u));
    }

    #[test]
    fn segments_meet_triangles_exactly_when_integer_arithmetic_says(
        t in triangle(), s in coordinates(2)
    ) {
        let (p, q) = (s[0], s[1]);
        let f = |x: I3| x.map(|c| c as f64);
        prop_assert_eq!(
            exact::segment_meets_triangle(f(p), f(q), to_f64(&t)),
            hulls_meet(&[p, q], &t)
        );
    }

    #[test]
    fn pairs_with_a_common_corner_meet_beyond_it_as_integer_arithmetic_says(
        t in triangle(), c in coordinates(2)
    ) {
        // u = (v, c, d) on t's first corner v.
        let u = [t[0], c[0], c[1]];
        prop_assume!(proper(&u) && !t[1..].contains(&u[1]) && !t[1..].contains(&u[2]));
        // Beyond v exactly when t's far side meets u or u's far side meets t (see exact.rs).
        let expected = hulls_meet(&[t[1], t[2]], &u) || hulls_meet(&[u[1], u[2]], &t);
        prop_assert_eq!(!exact::meet_only_in_corner(to_f64(&t), to_f64(&u)), expected);
    }

    #[test]
    fn pairs_with_a_common_side_fold_exactly_when_coplanar_on_one_side(
        t in triangle(), b in coordinates(2)
    ) {
        let u = [t[0], t[1], b[0]];
        prop_assume!(proper(&u));
        let edge = sub(t[1], t[0]);
        let (na, nb) = (cross(edge, sub(t[2], t[0])), cross(edge, sub(u[2], t[0])));
        let folded = dot(na, sub(u[2], t[0])) == 0 && dot(na, nb) > 0;
        prop_assert_eq!(!exact::meet_only_in_side(to_f64(&t), to_f64(&u)), folded);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn the_crossing_length_is_zero_for_apart_pairs(t in triangle(), u in triangle()) {
        let (t, u) = (to_f64(&t), to_f64(&u));
        let length = intersection_length(t, u);
        prop_assert!(length >= 0.0 && length.is_finite());
        if !exact::triangles_meet(t, u) {
            // Zero but for the rounding of the sections' ends, far below the coordinates' size.
            let extent = t.iter().chain(&u).flatten().fold(1.0f64, |m, x| m.max(x.abs()));
            prop_assert!(length <= 1e-9 * extent, "{} apart but {}", extent, length);
        }
    }
}

#[test]
fn a_triangle_pierced_by_another_shares_the_segment_inside_both() {
    // t in the plane z = 0; u upright in the plane y = 1, from x = -1 to x = 3 at z = 0, so
    // their common line is y = 1, z = 0 and t (x + y <= 4, x, y >= 0) covers x in [0, 3].
    let t = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    let u = [[-1.0, 1.0, -1.0], [3.0, 1.0, -1.0], [1.0, 1.0, 3.0]];
    // u meets z = 0 where its sides from the base to the apex cross it: x = -0.5 and x = 2.5.
    assert!(
        (intersection_length(t, u) - 2.5).abs() < 1e-12,
        "{}",
        intersection_length(t, u)
    );
    // Lifted above t, it no longer meets it.
    let lifted = u.map(|p| [p[0], p[1], p[2] + 1.5]);
    assert_eq!(intersection_length(t, lifted), 0.0);
}

#[test]
fn a_segment_through_a_triangle_corner_meets_it_and_one_past_its_side_does_not() {
    let t = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    assert!(exact::segment_meets_triangle(
        [4.0, 0.0, -1.0],
        [4.0, 0.0, 1.0],
        t
    ));
    assert!(!exact::segment_meets_triangle(
        [2.0, 2.0 + 1e-15, -1.0],
        [2.0, 2.0 + 1e-15, 1.0],
        t
    ));
    assert!(exact::segment_meets_triangle(
        [2.0, 2.0, -1.0],
        [2.0, 2.0, 1.0],
        t
    ));
}

// ---- Certificates ----

/// The octahedron ±e_i: a convex, so proper, realization of the map `octahedron`.
fn octahedron() -> Polyhedron {
    let points: Vec<[f64; 3]> = (0..6)
        .map(|i| {
            let mut p = [0.0; 3];
            p[i % 3] = if i < 3 { 1.0 } else { -1.0 };
            p
        })
        .collect();
    let mut triangles = Vec::new();
    for sx in [0, 3] {
        for sy in [1, 4] {
            for sz in [2, 5] {
                triangles.push([sx, sy, sz]);
            }
        }
    }
    Polyhedron { points, triangles }
}

fn map_complex(name: &str) -> Complex {
    let map = Catalogue::shipped().find(name).unwrap();
    TriangleMap::of(&RegularMap::build(map).unwrap())
        .unwrap()
        .simplicial()
        .unwrap()
}

#[test]
fn a_certificate_survives_json_and_is_checked_against_the_map() {
    let cert = Certificate::build("octahedron", &octahedron()).unwrap();
    let text = serde_json::to_string(&cert).unwrap();
    let read = Certificate::parse(&text, "octahedron.json").unwrap();
    // The integers and the claims come back as written (the summary's doubles may differ in
    // their last bit through the JSON text, and the verifier recomputes them anyway).
    assert_eq!(
        (
            &read.map,
            read.scale_bits,
            &read.points,
            &read.triangles,
            &read.pairs
        ),
        (
            &cert.map,
            cert.scale_bits,
            &cert.points,
            &cert.triangles,
            &cert.pairs
        )
    );
    let summary = certificate::verify(&read, &map_complex("octahedron")).unwrap();
    assert_eq!((summary.vertices, summary.triangles), (6, 8));
    // The octahedron's dihedral angle is arccos(−1/3), about 109.47°.
    assert!(
        (summary.min_dihedral_degrees - 109.4712).abs() < 1e-3,
        "{summary:?}"
    );
    // Opposite faces are 2/√3 apart.
    assert!(
        (summary.min_distance - 2.0 / 3f64.sqrt()).abs() < 1e-6,
        "{summary:?}"
    );
    assert!(cert.obj().lines().filter(|l| l.starts_with("f ")).count() == 8);
    // The same octahedron is not the tetrahedron, nor the icosahedron.
    for other in ["tetrahedron", "icosahedron"] {
        let e = certificate::verify(&read, &map_complex(other)).unwrap_err();
        assert!(matches!(e, CertificateError::NotTheMap { .. }), "{e}");
    }
}

#[test]
fn a_tampered_certificate_is_refused_with_the_reason() {
    let cert = Certificate::build("octahedron", &octahedron()).unwrap();
    let map = map_complex("octahedron");
    // A vertex moved onto the opposite one: triangles without a common corner meet there.
    let mut moved = cert.clone();
    moved.points[0] = moved.points[3];
    let e = certificate::verify(&moved, &map).unwrap_err();
    assert!(
        matches!(
            e,
            CertificateError::Improper(_) | CertificateError::ClaimFails { .. }
        ),
        "{e}"
    );
    // A listed pair removed.
    let mut dropped = cert.clone();
    dropped.pairs.pop();
    let e = certificate::verify(&dropped, &map).unwrap_err();
    assert!(matches!(e, CertificateError::Unlisted { .. }), "{e}");
    // A false separation stated.
    let mut false_claim = cert.clone();
    let side = false_claim
        .pairs
        .iter()
        .position(|p| p.contact == Contact::Side)
        .unwrap();
    false_claim.pairs[side].contact = Contact::Corner;
    let e = certificate::verify(&false_claim, &map).unwrap_err();
    assert!(matches!(e, CertificateError::ClaimFails { .. }), "{e}");
    // A vertex out of range.
    let mut out = cert.clone();
    out.triangles[0][0] = 17;
    let e = certificate::verify(&out, &map).unwrap_err();
    assert!(
        matches!(e, CertificateError::VertexOutOfRange { vertex: 17, .. }),
        "{e}"
    );
}

#[test]
fn a_flattened_octahedron_is_found_improper() {
    let mut flat = octahedron();
    // Both apexes onto the equator's plane: the upper and lower fans fold onto each other.
    flat.points[2] = [0.1, 0.1, 0.0];
    flat.points[5] = [-0.1, 0.1, 0.0];
    let e = flat.check().unwrap_err();
    assert!(!matches!(e, Improper::Degenerate { .. }), "{e}");
    assert!(Certificate::build("octahedron", &flat).is_err());
}

/// The octahedron with the positions of vertices 0 and 1 (+x and +y) exchanged: faces (0, 4, 2)
/// and (3, 1, 2) now both hold the segment from +z to the origin.
fn tangled_octahedron() -> Polyhedron {
    let mut tangled = octahedron();
    tangled.points.swap(0, 1);
    for (i, p) in tangled.points.iter_mut().enumerate() {
        // Off the symmetric positions, so no pair starts coplanar by accident.
        p[i % 3] += 0.01 * i as f64;
    }
    tangled
}

#[test]
fn a_search_reports_what_it_reached_and_certifies_only_what_verifies() {
    let start = tangled_octahedron();
    let start_improper = start.improper_pairs().len();
    assert!(
        start_improper > 0,
        "the exchanged vertices tangle the faces"
    );
    let map = map_complex("octahedron");
    for seed in 1..=3 {
        let options = SearchOptions {
            seed,
            budget: Duration::from_secs(20),
            symmetry: SymmetryChoice::Off,
            temperature: TEMPERATURE,
        };
        let outcome = untangle("octahedron", start.clone(), options);
        let report = &outcome.report;
        assert_eq!(report.start_improper, start_improper, "seed {seed}");
        assert!(
            report.best_improper <= report.start_improper,
            "seed {seed}: {report:?}"
        );
        assert!(
            report.moves_kept <= report.moves_tried,
            "seed {seed}: {report:?}"
        );
        assert_eq!(
            report.certified,
            outcome.certificate.is_some(),
            "seed {seed}"
        );
        assert_eq!(outcome.last.triangles, start.triangles, "seed {seed}");
        if let Some(cert) = &outcome.certificate {
            assert_eq!(report.best_improper, 0, "seed {seed}");
            certificate::verify(cert, &map).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        }
    }
}

#[test]
fn a_search_that_ends_in_a_certificate_is_fixed_by_its_seed() {
    let start = tangled_octahedron();
    let run = |seed| {
        let options = SearchOptions {
            seed,
            budget: Duration::from_secs(20),
            symmetry: SymmetryChoice::Off,
            temperature: TEMPERATURE,
        };
        untangle("octahedron", start.clone(), options)
    };
    let (first, second) = (run(7), run(7));
    // A run that ends at a budget stops wherever the clock says; one that ends in a certificate
    // stops where the seed says, so a second run must make the same moves to the same end.
    if first.report.certified {
        assert!(second.report.certified);
        assert_eq!(first.report.moves_tried, second.report.moves_tried);
        assert_eq!(first.last, second.last);
        assert_eq!(first.certificate, second.certificate);
    }
}

// ---- Shipped certificates, re-checked by the verifier alone ----

/// The certificates in tests/data, each with the map it claims to realize.
const SHIPPED: &[(&str, &str)] = &[
    ("R3.1", "tests/data/polyhedral-R3.1.json"),
    ("R3.2", "tests/data/polyhedral-R3.2.json"),
];

#[test]
fn shipped_certificates_are_proved_by_the_verifier_alone() {
    for &(name, file) in SHIPPED {
        let text = std::fs::read_to_string(file).unwrap();
        let cert = Certificate::parse(&text, file).unwrap();
        assert_eq!(cert.map, name);
        let complex = map_complex(name);
        let summary =
            certificate::verify(&cert, &complex).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(summary.triangles, complex.triangles.len(), "{file}");
        assert!(summary.min_distance > 0.0, "{file}: {summary:?}");
        let (code, out, err) = crate::common::outcome(&["verify-polyhedral", file, "--map", name]);
        assert_eq!(code, 0, "{file}: {err}");
        assert!(out.contains("proved"), "{out}");
    }
}

/// A fresh temporary folder for this process, holding `garbage.json`: JSON that is no
/// certificate.
fn folder_with_garbage(prefix: &str) -> (std::path::PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("{prefix}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let garbage = dir.join("garbage.json");
    std::fs::write(&garbage, "{\"format\": 3}").unwrap();
    (dir, garbage.to_str().unwrap().to_string())
}

#[test]
fn verify_polyhedral_exits_2_with_the_reason_for_bad_input() {
    let (dir, garbage) = folder_with_garbage("regmap-polyhedral");
    let garbage = garbage.as_str();
    let (file, _) = SHIPPED[0];
    let shipped = SHIPPED[0].1;
    let cases: [(&[&str], &str); 4] = [
        (
            &["verify-polyhedral", garbage, "--map", file],
            "not a polyhedral certificate",
        ),
        (
            &["verify-polyhedral", shipped, "--map", "R3.2"],
            "not the map's faces",
        ),
        (
            &["verify-polyhedral", shipped, "--map", "R2.1"],
            "not a simplicial complex",
        ),
        (
            &["verify-polyhedral", "no/such/file.json", "--map", file],
            "cannot read",
        ),
    ];
    for (args, reason) in cases {
        let (code, _, err) = crate::common::outcome(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(reason), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---- Prints of the shipped polyhedra ----

/// A shipped certificate's map, complex and certificate, the certificate proved first.
fn shipped_print_input(name: &str, file: &str) -> (RegularMap<'static>, Complex, Certificate) {
    let text = std::fs::read_to_string(file).unwrap();
    let cert = Certificate::parse(&text, file).unwrap();
    let complex = map_complex(name);
    certificate::verify(&cert, &complex).unwrap_or_else(|e| panic!("{file}: {e}"));
    let map = Catalogue::shipped().find(name).unwrap();
    (RegularMap::build(map).unwrap(), complex, cert)
}

/// The decorated surface of each shipped polyhedron is its map: V, E, F and the genus of the
/// group, each face a single triangle (so flat) of positive area, normals outward, and a
/// colouring of at most 16 colours under which faces across every edge differ.
#[test]
fn a_polyhedron_surface_is_its_map_with_flat_faces_coloured_properly() {
    use regmap::polyhedral::print::polyhedron_surface;
    for &(name, file) in SHIPPED {
        let (map, complex, cert) = shipped_print_input(name, file);
        let facts = map.facts();
        let surface = polyhedron_surface(&map, &complex, &cert, 16).unwrap();
        let counts = surface.counts();
        assert_eq!(
            (counts.vertices, counts.edges, counts.faces),
            (facts.vertices, facts.edges, facts.faces),
            "{name}"
        );
        assert_eq!(counts.genus, Some(facts.genus), "{name}");
        assert_eq!(counts.face_degrees, vec![3], "{name}");
        assert_eq!(counts.vertex_degrees, vec![facts.q as usize], "{name}");
        assert_eq!(
            counts.face_euler_characteristics,
            vec![1],
            "{name}: faces are disks"
        );
        // One triangle per face: each face is its own flat triangle.
        let faces: HashSet<u32> = surface.face_of_triangle.iter().copied().collect();
        assert_eq!(faces.len(), surface.mesh.triangles.len(), "{name}");
        for t in 0..surface.mesh.triangles.len() {
            let [a, b, c] = surface.mesh.corners(t);
            assert!((b - a).cross(c - a).length() > 0.0, "{name}: triangle {t}");
        }
        assert!(surface.mesh.volume() > 0.0, "{name}: normals point outward");
        let colour = |f: u32| {
            let t = surface.face_of_triangle.iter().position(|&g| g == f);
            surface.colour_of_triangle[t.unwrap()]
        };
        let sides = surface.edge_sides();
        assert_eq!(sides.len(), surface.edges.len(), "{name}");
        for (l, r) in sides.into_iter().map(Option::unwrap) {
            assert_ne!(
                colour(l),
                colour(r),
                "{name}: faces {l} and {r} share an edge"
            );
        }
        assert!(
            surface.palette.len() <= 16,
            "{name}: {} colours",
            surface.palette.len()
        );
    }
}

/// Each shipped polyhedron goes through the whole fabrication with the preview profile: every
/// body comes out a closed oriented manifold, and the checks judge the print. They fail it, and
/// for the reason the certificates' summaries foretell: at 50 mm the polyhedra's edges come
/// closer than the tubes' diameter (their smallest gaps are about 10⁻⁴ of the extent), which no
/// construction of tubes can pass. A certificate with wider gaps must turn this test around.
#[test]
fn shipped_polyhedra_print_and_their_checks_find_the_edges_too_close() {
    use regmap::fabricate::profile::Profile;
    use regmap::polyhedral::print::print_polyhedron;
    let profile = Profile::load("preview").unwrap();
    let r = profile.wire.tube_radius;
    for &(name, file) in SHIPPED {
        let (map, complex, cert) = shipped_print_input(name, file);
        let print = print_polyhedron(&map, &complex, &cert, &profile, None).unwrap();
        let checks = &print.checks;
        for b in checks.bodies.iter().chain([&checks.union]) {
            assert!(
                b.watertight && b.two_manifold && b.oriented,
                "{name}: {}",
                b.name
            );
        }
        let room = checks.clearance.max_tube_radius();
        assert!(room < r, "{name}: edges leave room for tubes of {room} mm");
        assert!(!checks.passed, "{name}: passed with edges {room} mm apart");
        assert!(!checks.failure_list().is_empty(), "{name}");
    }
}

/// `polyhedral-print` proves the certificate first: a missing file, a file that is not a
/// certificate, and a certificate of another map exit with status 2 and name the file, and
/// write nothing.
#[test]
fn polyhedral_print_exits_2_naming_a_bad_certificate() {
    let (dir, garbage) = folder_with_garbage("regmap-polyprint");
    let garbage = garbage.as_str();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let (r31, r32) = (SHIPPED[0].1, SHIPPED[1].1);
    let cases: [(&str, &str, &str); 3] = [
        ("no/such/file.json", "R3.1", "cannot read"),
        (garbage, "R3.1", "not a polyhedral certificate"),
        (r31, "R3.2", "is not a realization of R3.2"),
    ];
    for (file, map, reason) in cases {
        let args = ["polyhedral-print", file, "--map", map, "--out", out];
        let (code, _, err) = crate::common::outcome(&args);
        assert_eq!(code, 2, "{file}: {err}");
        assert!(err.contains(file) && err.contains(reason), "{file}: {err}");
    }
    assert!(!std::path::Path::new(out).exists(), "nothing written");
    // A good certificate prints into OUT/NAME-polyhedron with the files of `regmap build`.
    let args = ["polyhedral-print", r32, "--map", "R3.2"];
    let (code, stdout, err) =
        crate::common::outcome(&[&args[..], &["--profile", "preview", "--out", out]].concat());
    assert_eq!(code, 1, "the checks fail (see above): {err}");
    assert!(stdout.contains("realizes R3.2: proved"), "{stdout}");
    let folder = std::path::Path::new(out).join("R3.2-polyhedron");
    for f in [
        "model.stl",
        "model.3mf",
        "model_parts.3mf",
        "model.obj",
        "model.mtl",
    ] {
        assert!(folder.join(f).is_file(), "{f}");
    }
    for f in ["model.glb", "preview.png", "report.json", "report.md"] {
        assert!(folder.join(f).is_file(), "{f}");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(folder.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["map"]["name"], "R3.2");
    assert_eq!(report["passed"], false);
    std::fs::remove_dir_all(&dir).unwrap();
}
