//! Every target up to genus 10 as a 3D mesh: closed, 2-manifold, consistently oriented, of the
//! target's genus, with one connected patch per face of the target map, no degenerate triangle and
//! no two triangles crossing (parry3d); and above genus 10, to 101, the largest target surface and
//! a seeded sample of the rest, meshed and checked the same way.

use crate::common::sample;
use regmap::catalog::Catalogue;
use regmap::catalog::MapRef;
use regmap::mesh::TriMesh;
use regmap::mesh::inspect::self_intersections;
use regmap::target::{Chops, TargetLimits, TargetSurface, chopped_genus, targets};
use regmap::target_mesh::{MeshParams, target_faces, target_mesh_of};
use regmap::verify::topology::Fans;
use std::collections::{BTreeMap, HashMap};

#[test]
fn every_target_up_to_genus_10_is_a_closed_surface_with_its_faces() {
    let catalogue = Catalogue::shipped();
    let limits = TargetLimits {
        max_genus: 10,
        ..Default::default()
    };
    let (all, _) = targets(catalogue, &limits);
    assert!(all.len() > 500, "{} targets", all.len());
    let mut by_surface: BTreeMap<(String, String), Vec<_>> = BTreeMap::new();
    for t in &all {
        by_surface
            .entry((t.base.clone(), t.chops.clone()))
            .or_default()
            .push(t);
    }
    let params = MeshParams {
        resolution: 2,
        smoothing: 2,
        ..Default::default()
    };
    for ((base, chops), list) in by_surface {
        let surface = TargetSurface::named(catalogue, &base, &chops).unwrap();
        let mesh = closed_mesh(&surface, &params);
        for target in list {
            assert_eq!(
                mesh.euler_characteristic(),
                2 - 2 * target.genus,
                "{}",
                target.id
            );
            let faces = target_faces(&surface, target, &mesh);
            assert!(
                faces.iter().all(|&f| f != u32::MAX),
                "{}: unlabelled",
                target.id
            );
            // One connected patch per face: union triangles of a face across shared edges.
            let mut parent: Vec<usize> = (0..faces.len()).collect();
            fn find(p: &mut [usize], mut x: usize) -> usize {
                while p[x] != x {
                    p[x] = p[p[x]];
                    x = p[x];
                }
                x
            }
            let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
            for (i, t) in mesh.triangles.iter().enumerate() {
                for k in 0..3 {
                    let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                    if let Some(&j) = by_edge.get(&(a, b)) {
                        if faces[i] == faces[j] {
                            let (x, y) = (find(&mut parent, i), find(&mut parent, j));
                            parent[x] = y;
                        }
                    } else {
                        by_edge.insert((a, b), i);
                    }
                }
            }
            let mut patches: Vec<usize> = (0..faces.len()).map(|i| find(&mut parent, i)).collect();
            patches.sort_unstable();
            patches.dedup();
            assert_eq!(patches.len(), target.faces, "{}", target.id);
        }
    }
}

/// The surface's mesh, checked closed, oriented, of the surface's genus, without degenerate or
/// crossing triangles.
fn closed_mesh(surface: &TargetSurface, params: &MeshParams) -> regmap::target_mesh::TargetMesh {
    let label = format!("{}/{}", surface.base, surface.chops_text());
    let mesh = target_mesh_of(surface, params).unwrap();
    Fans::new(mesh.positions.len(), &mesh.triangles, &[])
        .unwrap_or_else(|err| panic!("{label}: {err}"));
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        assert!((b - a).cross(c - a).length() > 1e-12, "{label}: degenerate");
    }
    let solid = TriMesh {
        positions: mesh.positions.clone(),
        triangles: mesh.triangles.clone(),
    };
    assert_eq!(self_intersections(&solid), 0, "{label}: self-intersections");
    assert_eq!(
        mesh.euler_characteristic(),
        2 - 2 * surface.expected_genus(),
        "{label}"
    );
    assert!(mesh.signed_volume() > 0.0, "{label}: faces point inward");
    mesh
}

/// Above genus 10 the library reaches genus 101: the surface of the most tiles and a seeded
/// sample of the rest, each meshed as the targets' meshes are above.
#[test]
fn a_sample_of_target_surfaces_of_genus_11_to_101_mesh_closed_and_apart() {
    let catalogue = Catalogue::shipped();
    let bases = catalogue.entries.iter().filter(|e| e.genus <= 1);
    let mut surfaces: Vec<(MapRef<'_>, Chops)> = bases
        .flat_map(|entry| {
            let map = MapRef {
                entry,
                dual: false,
                mirror: false,
            };
            Chops::all().map(move |chops| (map, chops))
        })
        .filter(|&(map, chops)| (11..=101).contains(&chopped_genus(map, chops).1))
        .collect();
    assert!(surfaces.len() > 500, "{} surfaces", surfaces.len());
    surfaces.sort_by_key(|&(map, chops)| {
        (
            std::cmp::Reverse(map.entry.rotation_order),
            map.entry.name.clone(),
            chops,
        )
    });
    let mut chosen = vec![0];
    chosen.extend(sample(6, surfaces.len(), 0x7a27));
    let params = MeshParams {
        resolution: 2,
        smoothing: 2,
        ..Default::default()
    };
    for i in chosen {
        let (map, chops) = surfaces[i];
        let surface = TargetSurface::build(map, chops).unwrap();
        closed_mesh(&surface, &params);
    }
}

#[test]
fn target_command_writes_obj_and_glb_that_read_back() {
    let dir = std::env::temp_dir().join(format!("regmap-target-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (obj, glb) = (dir.join("tetrus.obj"), dir.join("tetrus.glb"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_regmap"))
        .args(["target", "tetrahedron+d/M/24a", "--resolution", "2"])
        .args([
            "--obj",
            obj.to_str().unwrap(),
            "--glb",
            glb.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&obj).unwrap();
    let surface = regmap::verify::obj::parse(&text, "tetrus.obj").unwrap();
    Fans::new(surface.cells.vertex_count, &surface.cells.triangles, &[]).unwrap();
    let mut faces: Vec<u32> = surface
        .cells
        .triangle_face
        .iter()
        .map(|f| f.unwrap())
        .collect();
    faces.sort_unstable();
    faces.dedup();
    assert_eq!(faces.len(), 24, "the tetrus carries 24 faces");
    let objects = regmap::fabricate::import::read_objects(&glb).unwrap();
    let triangles: usize = objects.iter().map(|o| o.mesh.triangles.len()).sum();
    assert_eq!(triangles, surface.cells.triangles.len());
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_regmap"))
        .args(["target", "tetrahedron+d/M/24a", "--chop", "1.5"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
