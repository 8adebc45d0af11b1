//! `regmap check` on good files, on broken ones, and on files that are not meshes at all.

use std::path::{Path, PathBuf};

use crate::common::outcome as regmap;

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("regmap-check-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const TETRA_OBJ: &str =
    "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

fn write(dir: &Path, name: &str, text: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn every_export_of_a_build_passes() {
    let dir = scratch("exports");
    let out = dir.to_str().unwrap();
    let (code, _, stderr) = regmap(&["build", "cube", "--profile", "preview", "--out", out]);
    assert_eq!(code, 0, "{stderr}");
    let files: Vec<String> = ["model.stl", "model.obj", "model.3mf", "model.glb"]
        .iter()
        .map(|f| dir.join("cube").join(f).display().to_string())
        .collect();
    let mut args = vec!["check", "--profile", "preview", "--json"];
    args.extend(files.iter().map(String::as_str));
    let (code, stdout, stderr) = regmap(&args);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let reports: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let reports = reports.as_array().unwrap();
    assert_eq!(reports.len(), 4);
    for r in reports {
        assert_eq!(r["passed"], true, "{r}");
        assert_eq!(r["genus"], serde_json::json!([0, 0]));
        assert_eq!(r["triangles"], reports[0]["triangles"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn broken_meshes_get_a_diagnosis() {
    let dir = scratch("broken");
    let good = write(&dir, "tetra.obj", TETRA_OBJ.as_bytes());
    let holed = write(
        &dir,
        "holed.obj",
        TETRA_OBJ.trim_end().rsplit_once('\n').unwrap().0.as_bytes(),
    );
    let flipped = write(
        &dir,
        "flipped.obj",
        TETRA_OBJ.replace("f 1 3 2", "f 1 2 3").as_bytes(),
    );
    let (code, stdout, _) = regmap(&["check", &good]);
    assert_eq!(code, 0, "{stdout}");
    assert!(
        stdout.contains("genus [0]") && stdout.contains("— ok"),
        "{stdout}"
    );
    let (code, stdout, _) = regmap(&["check", &holed, &flipped]);
    assert_eq!(code, 1);
    assert!(
        stdout.contains("not watertight: 3 edges border one triangle"),
        "{stdout}"
    );
    assert!(stdout.contains("flipped normals"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unreadable_files_are_errors_not_panics() {
    let dir = scratch("unreadable");
    let not_zip = write(&dir, "fake.3mf", b"this is not a zip");
    let empty = write(&dir, "empty.stl", &[0u8; 84]);
    let mut header = vec![0u8; 80];
    header.extend_from_slice(&5u32.to_le_bytes());
    let truncated = write(&dir, "short.stl", &header);
    let odd = write(&dir, "mesh.ply", b"ply\n");
    let bad_index = write(&dir, "bad.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    for (file, expect) in [
        (&not_zip, "not a zip archive"),
        (&empty, "no triangles"),
        (&truncated, "STL"),
        (&odd, "unknown format"),
        (&bad_index, "bad.obj"),
    ] {
        let (code, _, stderr) = regmap(&["check", file]);
        assert_eq!(code, 2, "{file}: {stderr}");
        assert!(stderr.contains(expect), "{file}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
