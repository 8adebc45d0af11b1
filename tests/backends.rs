//! The Manifold wrapper's guarantees (`regmap::fabricate::manifold`), checked on every backend
//! built in: the rust backend alone by default, and the C API too when built with
//! `--features manifold-c`, as CI does. A small test binary of its own (not a module of
//! `tests/it`, nor the library's unit tests): building it builds the `regmap` binary from the
//! same build of the library, so CI checks both backends and gets the binary its fabrication
//! sets run with one compile of the library.

use glam::DVec3;
use regmap::fabricate::manifold::{
    Backend, BackendUnavailable, Manifold, ManifoldError, backend, set_backend,
};
use regmap::mesh::TriMesh;

fn cube_mesh(lo: f64, hi: f64) -> TriMesh {
    TriMesh::cuboid(DVec3::splat(lo), DVec3::splat(hi))
}

/// Runs `check` once per available backend, naming the backend when it fails.
fn on_every_backend(mut check: impl FnMut(Backend)) {
    for backend in Backend::available() {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(backend)));
        if let Err(panic) = outcome {
            eprintln!("failed on the {backend} backend");
            std::panic::resume_unwind(panic);
        }
    }
}

#[test]
fn booleans_of_two_cubes() {
    on_every_backend(|backend| {
        let a = Manifold::from_mesh_in(backend, &cube_mesh(0.0, 2.0)).unwrap();
        let b = Manifold::from_mesh_in(backend, &cube_mesh(1.0, 3.0)).unwrap();
        assert_eq!(a.backend(), backend);
        assert!((a.volume() - 8.0).abs() < 1e-9);
        assert!((a.union(&b).unwrap().volume() - 15.0).abs() < 1e-9);
        assert!((a.difference(&b).unwrap().volume() - 7.0).abs() < 1e-9);
        assert!((a.intersection(&b).unwrap().volume() - 1.0).abs() < 1e-9);
        let p = a.properties();
        assert_eq!(p.genus, 0);
        assert!((p.surface_area - 24.0).abs() < 1e-9);
        assert_eq!(p.max, DVec3::splat(2.0));
    });
}

#[test]
fn original_ids_survive_a_union() {
    on_every_backend(|backend| {
        let a = Manifold::from_mesh_in(backend, &cube_mesh(0.0, 2.0))
            .unwrap()
            .as_original();
        let b = Manifold::from_mesh_in(backend, &cube_mesh(1.0, 3.0))
            .unwrap()
            .as_original();
        let (ia, ib) = (a.original_id().unwrap(), b.original_id().unwrap());
        assert_ne!(ia, ib);
        let u = Manifold::union_all(&[a, b]).unwrap();
        assert_eq!(u.original_id(), None);
        let out = u.to_mesh();
        assert!(out.mesh.check().is_closed_manifold());
        let ids: std::collections::BTreeSet<u32> = out.original_id.iter().copied().collect();
        assert_eq!(ids, [ia, ib].into_iter().collect());
        // The triangles of each input bound (with the others') the union; those of a alone
        // are a's surface less the three unit squares inside b.
        let area_a = out.mesh.submesh(|t| out.original_id[t] == ia).area();
        assert!((area_a - (24.0 - 3.0)).abs() < 1e-9, "{area_a}");
    });
}

#[test]
fn labels_become_original_ids_that_survive_a_difference() {
    on_every_backend(|backend| {
        let cube = cube_mesh(0.0, 2.0);
        let labels: Vec<u32> = (0..12).map(|t| (t / 2 % 2) as u32 + 7).collect();
        let (a, ids) = Manifold::from_labelled_mesh_in(backend, &cube, &labels).unwrap();
        assert_eq!(ids.iter().map(|p| p.1).collect::<Vec<_>>(), vec![7, 8]);
        let b = Manifold::from_mesh_in(backend, &cube_mesh(1.0, 3.0))
            .unwrap()
            .as_original();
        let out = a.difference(&b).unwrap().to_mesh();
        let label = |id: u32| ids.iter().find(|p| p.0 == id).map(|p| p.1);
        let from_a: f64 = out
            .mesh
            .submesh(|t| label(out.original_id[t]).is_some())
            .area();
        assert!((from_a - 21.0).abs() < 1e-9, "{from_a}");
        assert!(
            out.original_id
                .iter()
                .all(|&id| label(id).is_some() || id == b.original_id().unwrap())
        );
    });
}

#[test]
fn open_meshes_are_refused_with_a_status() {
    on_every_backend(|backend| {
        let mut m = cube_mesh(0.0, 1.0);
        m.triangles.pop();
        assert_eq!(
            Manifold::from_mesh_in(backend, &m).err(),
            Some(ManifoldError::NotManifold)
        );
        let mut m = cube_mesh(0.0, 1.0);
        m.positions[0].x = f64::NAN;
        assert_eq!(
            Manifold::from_mesh_in(backend, &m).err(),
            Some(ManifoldError::NonFiniteVertex)
        );
    });
}

#[test]
fn spheres_are_closed_and_round() {
    on_every_backend(|backend| {
        let s = Manifold::sphere_in(backend, DVec3::new(1.0, 2.0, 3.0), 2.0, 48);
        let p = s.properties();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 8.0;
        assert!((p.volume - exact).abs() / exact < 0.02, "{}", p.volume);
        assert!((p.min - DVec3::new(-1.0, 0.0, 1.0)).length() < 1e-9);
        assert!(s.to_mesh().mesh.check().is_closed_manifold());
    });
}

/// Many overlapping and disjoint balls: the batch union is one closed solid whose volume the
/// two backends agree on, and which every ball's triangles still name by original ID.
#[test]
fn batch_unions_of_many_balls_agree_across_backends() {
    let centres: Vec<DVec3> = (0..40)
        .map(|k| {
            let t = k as f64 * 0.7;
            DVec3::new(t.cos() * 3.0, t.sin() * 3.0, 0.15 * k as f64)
        })
        .collect();
    let mut volumes = Vec::new();
    on_every_backend(|backend| {
        let balls: Vec<Manifold> = centres
            .iter()
            .map(|&c| Manifold::sphere_in(backend, c, 0.9, 24).as_original())
            .collect();
        let ids: Vec<u32> = balls.iter().map(|b| b.original_id().unwrap()).collect();
        let union = Manifold::union_all(&balls).unwrap();
        let out = union.to_mesh();
        assert!(out.mesh.check().is_closed_manifold());
        assert!(out.original_id.iter().all(|id| ids.contains(id)));
        let one = balls[0].volume();
        let v = union.volume();
        assert!(v > one && v < one * centres.len() as f64, "{v}");
        volumes.push(v);
    });
    for v in &volumes {
        assert!((v - volumes[0]).abs() / volumes[0] < 1e-9, "{volumes:?}");
    }
}

#[test]
fn backend_names_round_trip_and_unbuilt_backends_are_refused() {
    // Only refusals and the default are tried: the backend is the process's, and the other
    // tests build solids meanwhile.
    for b in Backend::ALL {
        assert_eq!(b.to_string().parse::<Backend>(), Ok(b));
        if !b.is_available() {
            assert_eq!(set_backend(b), Err(BackendUnavailable(b)));
        }
    }
    assert_eq!(set_backend(Backend::default()), Ok(()));
    assert_eq!(backend(), Backend::Rust);
    assert!("cpp".parse::<Backend>().is_err());
    assert!(Backend::available().contains(&Backend::Rust));
}
