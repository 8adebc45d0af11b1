//! Fabrication end to end on the genus-0 and genus-1 maps with the preview profile, and with
//! the resin profile, which drills escape holes into the shell's sealed cavity.

use glam::DVec3;
use regmap::decorated::DecoratedSurface;
use regmap::fabricate::bodies::{Fabrication, Role, fabricate};
use regmap::fabricate::drain::{DrainAction, Hole, winding_number};
use regmap::fabricate::profile::{self, Profile, Style};
use regmap::fabricate::report::{FabricationReport, Failure};

fn build(name: &str, style: Style) -> FabricationReport {
    let profile = Profile::load("preview").unwrap();
    let surface = DecoratedSurface::for_map(name, profile.tessellation.face_subdivision).unwrap();
    let f = fabricate(&surface, &profile, Some(style)).unwrap();
    let r = FabricationReport::of(&f, &profile);
    let bb = r.union.bounding_box.unwrap();
    let longest = (0..3).map(|i| bb.max[i] - bb.min[i]).fold(0.0, f64::max);
    // The print size, up to the tessellation of balls and tubes.
    assert!(
        (longest / profile.print.size - 1.0).abs() < 2e-3,
        "{name}: {longest}"
    );
    assert_eq!(bb.min[2], 0.0, "{name}: on the bed");
    r
}

fn assert_passed(r: &FabricationReport) {
    for b in r.bodies.iter().chain([&r.union]) {
        assert!(b.passed(), "{}: {b:#?}", b.name);
        assert!(
            (b.volume - b.manifold_volume).abs() < 1e-6 * b.volume.max(1.0),
            "{}",
            b.name
        );
    }
    assert!(r.union.walls_ok(), "{:?}", r.union.wall);
    assert!(r.passed, "overlap {}", r.overlap_volume);
}

#[test]
fn cube_shell_has_tiles_frame_and_a_two_sided_union() {
    let r = build("cube", Style::Shell);
    assert_passed(&r);
    // Three colours of two opposite faces each, and the frame of genus E − V + 1 = 5.
    assert_eq!(r.bodies.len(), 4);
    for tiles in &r.bodies[..3] {
        assert_eq!(tiles.genus_measured, vec![0, 0]);
    }
    assert_eq!(r.bodies[3].genus_measured, vec![5]);
    assert_eq!(r.union.genus_measured, vec![0, 0]);
}

#[test]
fn torus_shell_and_wire() {
    let r = build("T44-4-0", Style::Shell);
    assert_passed(&r);
    assert_eq!(r.bodies.len(), 3);
    assert_eq!(r.bodies[0].genus_measured, vec![0; 8]);
    assert_eq!(r.bodies[2].genus_measured, vec![17]);
    assert_eq!(r.union.genus_measured, vec![1, 1]);

    let r = build("T44-3-0", Style::Wire);
    assert_passed(&r);
    assert_eq!(r.union.genus_measured, vec![10]);
}

#[test]
fn cube_solid_has_a_core() {
    let r = build("cube", Style::Solid);
    assert_passed(&r);
    assert!(
        r.bodies
            .iter()
            .any(|b| b.name == "core" && b.genus_measured == vec![0])
    );
    assert_eq!(r.union.genus_measured, vec![0]);
}

/// Painted: the filled surface with one tile of colour per face over the core, no tubes, and
/// the vertices as balls, each apart from the others (V bodies of genus 0).
#[test]
fn painted_prints_have_their_vertices_as_balls_and_no_tubes() {
    for (name, vertices, genus) in [("cube", 8, 0), ("T44-4-0", 16, 1)] {
        let r = build(name, Style::Painted);
        assert_passed(&r);
        let balls = r.bodies.iter().find(|b| b.name == "vertices").unwrap();
        assert_eq!(balls.genus_measured, vec![0; vertices], "{name}");
        assert!(r.bodies.iter().all(|b| b.name != "frame"), "{name}");
        assert_eq!(r.union.genus_measured, vec![genus], "{name}");
    }
}

#[test]
fn a_face_on_both_sides_of_its_edges_is_cut_open_into_one_tile() {
    // {4,4}_(1,0): one vertex, two loops, one face bordering itself along both.
    let r = build("T44-1-0", Style::Shell);
    assert_passed(&r);
    assert_eq!(r.bodies[0].genus_measured, vec![0]);
    assert_eq!(r.bodies[1].genus_measured, vec![2]);
    assert_eq!(r.union.genus_measured, vec![1, 1]);
}

/// The stages run side by side on the cores, and the print does not depend on which finishes
/// first: two fabrications of each genus-0/1 surface, in every style, give the same bodies,
/// triangle for triangle, and the same checks.
#[test]
fn fabrication_is_the_same_every_time() {
    let profile = Profile::load("preview").unwrap();
    for name in ["cube", "T44-3-0"] {
        let surface =
            DecoratedSurface::for_map(name, profile.tessellation.face_subdivision).unwrap();
        for style in [Style::Shell, Style::Solid, Style::Wire, Style::Painted] {
            let [a, b] = [0, 1].map(|_| fabricate(&surface, &profile, Some(style)).unwrap());
            for (x, y) in a
                .bodies
                .iter()
                .chain([&a.union])
                .zip(b.bodies.iter().chain([&b.union]))
            {
                assert_eq!(x.name, y.name);
                assert_eq!(
                    x.mesh.triangles, y.mesh.triangles,
                    "{name} {style:?} {}",
                    x.name
                );
                assert_eq!(
                    x.mesh.positions, y.mesh.positions,
                    "{name} {style:?} {}",
                    x.name
                );
            }
            assert_eq!(a.union_body_of_triangle, b.union_body_of_triangle);
            let (ra, rb) = (
                FabricationReport::of(&a, &profile),
                FabricationReport::of(&b, &profile),
            );
            assert_eq!(
                serde_json::to_string(&ra).unwrap(),
                serde_json::to_string(&rb).unwrap()
            );
        }
    }
}

/// The resin profile (no sealed cavities, policy drill) on the genus-0 and genus-1 shells: each
/// had one sealed cavity; it gets at least the profile's number of escape holes of at least its
/// diameter, the lowest near the bottom of the print and the highest near its top, where the
/// union is empty all across the hole's width; the union is one boundary component of genus
/// 2g + holes − 1; the hole walls keep the colour of the tiles they cut; every check passes.
#[test]
fn resin_shells_get_escape_holes_into_every_cavity() {
    let profile = Profile::load("resin").unwrap();
    let cavities = &profile.cavities;
    for name in ["cube", "T44-1-0", "T44-3-0", "T44-4-0"] {
        let surface =
            DecoratedSurface::for_map(name, profile.tessellation.face_subdivision).unwrap();
        let genus = surface.genus as i64;
        let f = fabricate(&surface, &profile, Some(Style::Shell)).unwrap();
        let r = FabricationReport::of(&f, &profile);
        assert_passed(&r);
        let d = &r.drainage;
        assert_eq!(d.action, DrainAction::Drilled, "{name}");
        assert_eq!(d.cavities.len(), 1, "{name}");
        for cavity in &d.cavities {
            assert!(
                cavity.volume > 0.0 && cavity.genus == genus,
                "{name}: {cavity:?}"
            );
            assert!(
                cavity.holes.len() >= cavities.holes as usize,
                "{name}: {cavity:?}"
            );
        }
        let holes = &d.holes;
        assert!(holes.iter().all(|h| h.diameter >= cavities.hole_diameter));
        assert_eq!(r.union.boundaries, 1, "{name}");
        assert!(r.union.cavities.is_empty(), "{name}");
        let g = 2 * genus + holes.len() as i64 - 1;
        assert_eq!(r.union.genus_measured, vec![g], "{name}");
        let height = r.union.bounding_box.unwrap().max[2];
        let zs: Vec<f64> = holes.iter().map(|h| h.position[2]).collect();
        let (low, high) = (
            zs.iter().copied().fold(f64::INFINITY, f64::min),
            zs.iter().copied().fold(0.0, f64::max),
        );
        assert!(
            low < height / 4.0 && high > 3.0 * height / 4.0,
            "{name}: {zs:?} of {height}"
        );
        for hole in holes {
            hole_is_open(&f, hole, name);
        }
    }
}

/// The union has no material within the hole's radius of its axis where the axis crosses the
/// surface, and the triangles lining the hole belong to the tiles body they cut.
fn hole_is_open(f: &Fabrication, hole: &Hole, name: &str) {
    let mesh = &f.union.mesh;
    let all: Vec<usize> = (0..mesh.triangles.len()).collect();
    let (centre, axis) = (
        DVec3::from_array(hole.position),
        DVec3::from_array(hole.axis),
    );
    let (u, w) = axis.any_orthonormal_pair();
    let r = hole.diameter / 2.0;
    for k in 0..12 {
        let theta = std::f64::consts::TAU * k as f64 / 12.0;
        for depth in [-0.5, 0.0, 0.5] {
            let x = centre + (u * theta.cos() + w * theta.sin()) * (0.98 * r) + axis * depth;
            let inside = winding_number(mesh, &all, x);
            assert!(
                inside.abs() < 0.5,
                "{name}: material in hole at {x} ({inside})"
            );
        }
    }
    // The hole's walls: near the axis, facing it.
    let lining = (0..mesh.triangles.len()).filter(|&t| {
        let [a, b, c] = mesh.corners(t);
        let d = (a + b + c) / 3.0 - centre;
        let radial = d - axis * d.dot(axis);
        let facing = (b - a).cross(c - a).normalize().dot(radial.normalize());
        radial.length() < 1.05 * hole.rim_diameter / 2.0
            && d.dot(axis).abs() < hole.length / 2.0
            && facing < -0.5
    });
    let mut lined = 0;
    for t in lining {
        let body = &f.bodies[f.union_body_of_triangle[t]];
        assert_eq!(
            body.role,
            Role::Tiles,
            "{name}: a hole wall named {}",
            body.name
        );
        lined += 1;
    }
    assert!(lined > 0, "{name}: no wall lines the hole");
}

/// A profile that forbids sealed cavities with the solid policy prints the solid style instead,
/// which has one boundary component and passes; with holes too wide for any face the cavity
/// stays sealed and the boundary check fails, naming the cavity.
#[test]
fn solid_policy_and_holes_with_no_room() {
    let text = profile::SHIPPED
        .iter()
        .find(|(n, _)| *n == "resin")
        .unwrap()
        .1;
    let solid = Profile::parse(
        &text.replace("policy = \"drill\"", "policy = \"solid\""),
        "s.toml",
    )
    .unwrap();
    let surface = DecoratedSurface::for_map("cube", solid.tessellation.face_subdivision).unwrap();
    let f = fabricate(&surface, &solid, None).unwrap();
    assert_eq!(
        (f.style, f.drainage.action),
        (Style::Solid, DrainAction::Solid)
    );
    assert_eq!(f.drainage.replaced_style, Some(Style::Shell));
    assert_eq!(f.drainage.cavities.len(), 1);
    let r = FabricationReport::of(&f, &solid);
    assert_passed(&r);
    assert_eq!(r.union.boundaries, 1);

    let wide = Profile::parse(
        &text.replace("hole_diameter = 3.5", "hole_diameter = 20.0"),
        "w.toml",
    )
    .unwrap();
    let surface = DecoratedSurface::for_map("T44-4-0", wide.tessellation.face_subdivision).unwrap();
    let f = fabricate(&surface, &wide, None).unwrap();
    assert_eq!(f.drainage.action, DrainAction::NoRoom);
    assert!(f.drainage.holes.is_empty());
    let r = FabricationReport::of(&f, &wide);
    assert!(!r.passed);
    let failures = r.failure_list();
    assert!(
        failures.iter().any(|x| matches!(x, Failure::Boundaries { body, measured: 2, expected: 1, cavities } if body == "union" && cavities.len() == 1)),
        "{failures:?}"
    );
    assert!(
        r.failures()
            .contains("union: 2 boundary components for 1 (sealed cavities of"),
        "{}",
        r.failures()
    );
}

/// Profiles that print sealed cavities keep them: the shell's union has two boundary components,
/// as expected, one of them the cavity, and nothing is drilled.
#[test]
fn fdm_shells_keep_their_cavity() {
    let r = build("T44-3-0", Style::Shell);
    assert_passed(&r);
    assert_eq!((r.union.boundaries, r.union.boundaries_expected), (2, 2));
    assert_eq!(r.union.cavities.len(), 1);
    assert_eq!(r.drainage.action, DrainAction::Kept);
    assert!(r.drainage.holes.is_empty());
}
