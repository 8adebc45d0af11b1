//! End-to-end tests of the `regmap` binary: list, info, errors.

use std::process::Command;

use crate::common::{json, regmap};

#[test]
fn list_json_has_the_promised_fields_and_respects_filters() {
    let rows = json(&["list", "--genus", "3", "--json"]);
    let rows = rows.as_array().unwrap();
    assert!(!rows.is_empty());
    for row in rows {
        for key in [
            "name",
            "genus",
            "p",
            "q",
            "reflexible",
            "self_dual",
            "petrie",
            "vertices",
        ] {
            assert!(row.get(key).is_some(), "missing {key} in {row}");
        }
        assert_eq!(row["genus"], 3);
        assert!(row["name"].as_str().unwrap().starts_with("R3."));
    }
    let typed = json(&["list", "--type", "3,7", "--json"]);
    for row in typed.as_array().unwrap() {
        assert_eq!((row["p"].as_u64(), row["q"].as_u64()), (Some(3), Some(7)));
    }
    assert!(
        typed
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r["name"] == "R7.1")
    );
}

#[test]
fn list_with_duals_adds_exactly_the_non_self_dual_maps() {
    let plain = json(&["list", "--genus", "4", "--json"]);
    let with_duals = json(&["list", "--genus", "4", "--duals", "--json"]);
    let non_self_dual = plain
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["self_dual"] == false)
        .count();
    assert_eq!(
        with_duals.as_array().unwrap().len(),
        plain.as_array().unwrap().len() + non_self_dual
    );
}

#[test]
fn info_json_reports_counts_that_agree_with_each_other() {
    for name in ["R7.1", "R3.1'", "cube", "T44-2-0", "R5.6"] {
        let info = json(&["info", name, "--json"]);
        for key in [
            "name",
            "genus",
            "p",
            "q",
            "petrie",
            "flags",
            "vertices",
            "edges",
            "faces",
            "reflexible",
            "self_dual",
            "fingerprint",
        ] {
            assert!(info.get(key).is_some(), "{name}: missing {key}");
        }
        let n = |k: &str| info[k].as_i64().unwrap();
        assert_eq!(
            n("vertices") - n("edges") + n("faces"),
            2 - 2 * n("genus"),
            "{name}"
        );
        assert_eq!(n("flags"), 4 * n("edges"), "{name}");
        assert_eq!(
            info["fingerprint"]["order"].as_i64().unwrap() * 2,
            n("flags"),
            "{name}"
        );
    }
}

#[test]
fn info_text_names_the_map() {
    let out = regmap(&["info", "R3.1"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("R3.1  {3,7}  genus 3"), "{text}");
}

#[test]
fn unknown_name_exits_2_and_suggests_near_names() {
    let out = regmap(&["info", "R7.100"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("no map is named \"R7.100\""), "{err}");
    assert!(
        err.contains("did you mean") && err.contains("R7.1"),
        "{err}"
    );
    let out = regmap(&["info", "octahedrn"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("octahedron")
    );
}

#[test]
fn bad_type_filter_is_a_clear_error() {
    let out = regmap(&["list", "--type", "3-7"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("expected P,Q")
    );
}

#[test]
fn every_command_has_help() {
    for cmd in [
        vec!["--help"],
        vec!["list", "--help"],
        vec!["info", "--help"],
        vec!["bench", "--help"],
    ] {
        let out = regmap(&cmd);
        assert!(out.status.success(), "{cmd:?}");
        assert!(!out.stdout.is_empty());
    }
    let out = regmap(&["list", "--help"]);
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("hosohedron-n")
    );
}

#[test]
fn a_reader_that_stops_early_is_no_error() {
    // The whole list with duals is far more than a pipe holds, so the writer meets the close.
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_regmap"))
        .args(["list", "--duals"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child
        .stdout
        .as_mut()
        .unwrap()
        .read_exact(&mut first)
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

#[test]
fn commands_that_print_a_few_lines_survive_a_closed_pipe() {
    // The reader is gone before the command has written anything: every line meets the close.
    let dir = std::env::temp_dir().join(format!("regmap-pipe-{}", std::process::id()));
    let out_dir = dir.to_string_lossy().to_string();
    let commands: [&[&str]; 3] = [
        &["plane", "R2.1", "--output", &format!("{out_dir}/R2.1.svg")],
        &["target", "tetrahedron+d/M/6a"],
        &["model", "R2.1", "--out", &out_dir],
    ];
    for args in commands {
        let mut child = Command::new(env!("CARGO_BIN_EXE_regmap"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn chiral_maps_are_listed_and_shown_from_their_rotation_groups() {
    let rows = json(&["list", "--chiral", "--genus", "7", "--json"]);
    let rows = rows.as_array().unwrap();
    let c71 = rows
        .iter()
        .find(|r| r["name"] == "C7.1")
        .expect("C7.1 listed");
    let n = |k: &str| c71[k].as_i64().unwrap();
    assert_eq!((n("p"), n("q"), n("genus")), (6, 9, 7));
    assert_eq!((n("vertices"), n("edges"), n("faces")), (6, 27, 9));
    assert_eq!((n("darts"), n("flags")), (54, 108));
    assert_eq!(c71["reflexible"], false);
    // Without --chiral only reflexible maps; with --mirrors each chiral map's mirror image too.
    let plain = json(&["list", "--genus", "7", "--json"]);
    assert!(
        plain
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["reflexible"] == true)
    );
    let mirrors = json(&["list", "--mirrors", "--genus", "7", "--json"]);
    let chiral_rows = rows.iter().filter(|r| r["reflexible"] == false).count();
    assert_eq!(mirrors.as_array().unwrap().len(), rows.len() + chiral_rows);
    assert!(
        mirrors
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r["name"] == "C7.1~")
    );

    let info = json(&["info", "C7.1'", "--json"]);
    assert_eq!(info["enumerated"], "darts");
    assert_eq!((info["p"].as_i64(), info["q"].as_i64()), (Some(9), Some(6)));
    assert_eq!(info["fingerprint"]["order"], 54);
    assert_eq!(info["source"]["tgq"], "7.6");
    let out = regmap(&["info", "C7.1"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("C7.1  {6,9}  genus 7"), "{text}");
    assert!(text.contains("V 6  E 27  F 9"), "{text}");
}

#[test]
fn the_model_benchmark_builds_a_chiral_map_in_either_hand_on_the_target_its_model_takes() {
    // C12.2's model comes from its mirror image's tiling; the benchmark must take that path.
    for name in ["C12.2", "C12.2~"] {
        let out = scratch(name);
        let model = json(&["model", name, "--out", &out, "--json"]);
        std::fs::remove_dir_all(&out).unwrap();
        let target = model["target"].as_str().unwrap();
        let bench = json(&[
            "bench", "model", name, "--target", target, "--runs", "1", "--json",
        ]);
        assert_eq!(bench["map"], name);
        assert_eq!(bench["target"], target, "{name}");
        assert!(bench["triangles"].as_u64().unwrap() > 0, "{name}");
    }
}

/// A fresh directory under the system's temporary directory for one test's files.
fn scratch(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("regmap-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.display().to_string()
}
