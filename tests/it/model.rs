//! `regmap model` end to end: every model the command writes is proved by `regmap verify`.

use crate::common::regmap;

#[test]
fn models_written_by_the_command_are_proved_by_verify() {
    let out = std::env::temp_dir().join(format!("regmap-model-{}", std::process::id()));
    let dir = out.to_str().unwrap();
    for (map, target) in [
        ("R3.1", "tetrahedron+d/M/24a"),
        ("R5.6", "hosohedron-4+d/MN/16a"),
        // The genus-7 Hurwitz surface, on a region cut along a path through the quotient.
        ("R7.1", "T36-1-1+d/M/6a"),
        // Faces of 40 sides: the region's far sides lie 8 units out, where the pairings'
        // matrices are good only to about 1e-5 (its edges broke before the partner sides were
        // carried through the tiling).
        ("R10.12'", "dihedron-11+d/N/4a"),
    ] {
        let made = regmap(&["model", map, "--target", target, "--out", dir]);
        assert!(
            made.status.success(),
            "{}",
            String::from_utf8_lossy(&made.stderr)
        );
        let obj = out.join(map).join("surface.obj");
        let checked = regmap(&["verify", obj.to_str().unwrap(), "--map", map]);
        assert!(
            checked.status.success(),
            "{}",
            String::from_utf8_lossy(&checked.stderr)
        );
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join(map).join("model.json")).unwrap())
                .unwrap();
        assert_eq!(json["target"], target);
        assert_eq!(
            json["verification"]["problems"].as_array().unwrap().len(),
            0
        );
        // The GLB holds the OBJ's triangles in face colours, and the edges as dark tubes.
        let glb =
            gltf::Gltf::from_slice(&std::fs::read(out.join(map).join("surface.glb")).unwrap())
                .unwrap();
        let (mut faces, mut tubes) = (0, 0);
        for primitive in glb
            .meshes()
            .flat_map(|m| m.primitives().collect::<Vec<_>>())
        {
            let reader = primitive.reader(|_| glb.blob.as_deref());
            let count = reader.read_indices().unwrap().into_u32().count() / 3;
            match primitive.material().name() {
                Some("edges") => tubes += count,
                _ => faces += count,
            }
        }
        let obj_text = std::fs::read_to_string(&obj).unwrap();
        let triangles = obj_text.lines().filter(|l| l.starts_with("f ")).count();
        assert_eq!(faces, triangles);
        let edges = obj_text.lines().filter(|l| l.starts_with("l ")).count();
        assert!(
            tubes >= 2 * 6 * edges,
            "{tubes} tube triangles for {edges} edges"
        );
        let mtl = std::fs::read_to_string(out.join(map).join("surface.mtl")).unwrap();
        assert!(mtl.matches("newmtl").count() >= 2);
        // The surface carries the map, not its dual.
        let dual = format!("{map}'");
        let wrong = regmap(&["verify", obj.to_str().unwrap(), "--map", &dual]);
        assert!(!wrong.status.success());
    }
    let bad = regmap(&["model", "R3.1", "--target", "nonsense", "--out", dir]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("nonsense"));
    std::fs::remove_dir_all(&out).unwrap();
}

/// A budget that runs out gives an error that says so and how to go on, and writes nothing.
#[test]
fn a_spent_budget_is_reported_and_leaves_no_files() {
    let out = std::env::temp_dir().join(format!("regmap-budget-{}", std::process::id()));
    let dir = out.to_str().unwrap();
    let late = regmap(&["model", "R3.10", "--budget", "0.001", "--out", dir]);
    assert_eq!(late.status.code(), Some(1));
    let said = String::from_utf8_lossy(&late.stderr);
    assert!(
        said.contains("budget ran out") && said.contains("--budget"),
        "{said}"
    );
    assert!(!out.exists());
}
