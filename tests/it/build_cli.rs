//! `regmap build` as a user runs it.

use crate::common::outcome as regmap;

#[test]
fn build_writes_the_print_folder() {
    let out = std::env::temp_dir().join(format!("regmap-build-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let dir = out.to_str().unwrap();
    let (code, stdout, stderr) = regmap(&[
        "build",
        "T44-3-0",
        "--profile",
        "preview",
        "--style",
        "wire",
        "--out",
        dir,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("frame") && stdout.contains("genus [10] (expected [10])"),
        "{stdout}"
    );
    let mut files: Vec<String> = std::fs::read_dir(out.join("T44-3-0"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "model.3mf",
            "model.glb",
            "model.mtl",
            "model.obj",
            "model.stl",
            "model_frame.stl",
            "model_parts.3mf",
            "preview.png",
            "report.json",
            "report.md"
        ]
    );
    // Building again replaces the folder; no temporary folder is left behind.
    let (code, _, stderr) = regmap(&["build", "T44-3-0", "--profile", "preview", "--out", dir]);
    assert_eq!(code, 0, "{stderr}");
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["T44-3-0"]);
    assert!(out.join("T44-3-0/model_red.stl").exists());
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn maps_without_a_space_model_and_bad_options_are_clear_errors() {
    let (code, _, stderr) = regmap(&["build", "tetrahedron"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("no space model yet for tetrahedron"),
        "{stderr}"
    );
    let (code, _, stderr) = regmap(&["build", "cube", "--profile", "laser"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no profile named \"laser\""), "{stderr}");
    let (code, _, stderr) = regmap(&["build", "cube", "--style", "lattice"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("possible values: shell, solid, wire, painted"),
        "{stderr}"
    );
    let (code, _, stderr) = regmap(&["build", "R3.1", "--target", "tetrus/no-such"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--target tetrus/no-such") && stderr.contains("regmap targets --genus 3"),
        "{stderr}"
    );
    let (code, _, stderr) = regmap(&["build", "cube", "--target", "tetrus/no-such"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cube has genus 0"), "{stderr}");
}

/// `--target` prints from that target's layouts alone: R2.2 on a doubled hosohedron rather than
/// the torus its ranking would pick.
#[test]
fn a_build_on_a_named_target_prints_its_layouts_alone() {
    let target = "hosohedron-3+d/M/12a";
    let (out, stderr) = built_with_the_preview_and("R2.2", "target", &["--target", target]);
    let layouts: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("layout "))
        .collect();
    assert!(!layouts.is_empty(), "{stderr}");
    for line in layouts {
        assert!(line.contains(&format!(" on {target}:")), "{line}");
    }
    assert!(out.join("R2.2/model.3mf").exists());
    std::fs::remove_dir_all(&out).unwrap();
}

/// Builds `name` with the preview profile into a fresh folder (tagged `tag`), which it returns
/// with the build's stderr; the build must exit 0.
fn built_with_the_preview(name: &str, tag: &str) -> (std::path::PathBuf, String) {
    built_with_the_preview_and(name, tag, &[])
}

/// [`built_with_the_preview`] with more options.
fn built_with_the_preview_and(
    name: &str,
    tag: &str,
    options: &[&str],
) -> (std::path::PathBuf, String) {
    let out = std::env::temp_dir().join(format!("regmap-build-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let out_dir = out.to_str().unwrap().to_string();
    let mut args = vec!["build", name, "--profile", "preview", "--out", &out_dir];
    args.extend(options);
    let (code, _, stderr) = regmap(&args);
    assert_eq!(code, 0, "{name}: {stderr}");
    (out, stderr)
}

/// Builds `name` with the preview profile; its report, once it passed, and the build's stderr.
fn passed_with_the_preview(name: &str) -> (serde_json::Value, String) {
    let (out, stderr) = built_with_the_preview(name, name);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join(name).join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["passed"], true);
    no_frame_touches(name, &report);
    layout_as_told(name, &report, &stderr);
    std::fs::remove_dir_all(&out).unwrap();
    (report, stderr)
}

/// The report's layout is the one the build said passed, and its prints are the layouts it said
/// it printed (a skipped layout is not printed).
fn layout_as_told(name: &str, report: &serde_json::Value, stderr: &str) {
    let printed: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("layout ") && !l.contains(": skipped: "))
        .collect();
    let layout = &report["layout"];
    assert_eq!(
        layout["prints"].as_u64(),
        Some(printed.len() as u64),
        "{name}: {stderr}"
    );
    let told = printed
        .iter()
        .rev()
        .find(|l| l.ends_with(": passes"))
        .unwrap();
    let place = layout["place"].as_u64().unwrap();
    let target = layout["target"].as_str().unwrap();
    assert!(
        told.starts_with(&format!("layout {place} on {target}: ")),
        "{name}: {layout} vs {told}"
    );
}

/// A print that passed has no touch of tubes and balls the map does not have: each would have
/// given its frame a handle too many.
fn no_frame_touches(name: &str, report: &serde_json::Value) {
    let touches = &report["touches"];
    for kind in ["refusions", "balls"] {
        let list = touches[kind]
            .as_array()
            .unwrap_or_else(|| panic!("{name}: {touches}"));
        assert!(list.is_empty(), "{name}: {kind} {list:?}");
    }
}

/// The connected pieces of all the tile bodies of a build's report.
fn tile_components(report: &serde_json::Value) -> u64 {
    report["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["role"] == "tiles")
        .map(|b| b["components"].as_u64().unwrap())
        .sum()
}

/// A genus-3 print from the mapping stage: Klein's quartic on the tetrus passes every check —
/// one tile body component per map face, the frame a single body of genus E − V + 1, the union
/// the two boundary surfaces of genus 3.
#[test]
fn kleins_quartic_prints_and_passes_its_checks() {
    let (report, _) = passed_with_the_preview("R3.1");
    let bodies = report["bodies"].as_array().unwrap();
    assert_eq!(tile_components(&report), 56, "one tile per face of R3.1");
    let frame = bodies.iter().find(|b| b["role"] == "frame").unwrap();
    assert_eq!(frame["genus_measured"], serde_json::json!([84 - 24 + 1]));
    assert_eq!(report["union"]["genus_measured"], serde_json::json!([3, 3]));
}

/// R5.6 prints with the coarse preview too, on the layout it is best drawn on: its 8-sided joint
/// balls once let the tubes' end caps poke out as slivers, which gave tiles handles on every
/// layout. Its frame has the genus of its edges and vertices.
#[test]
fn r5_6_prints_with_the_preview_profile() {
    let (report, stderr) = passed_with_the_preview("R5.6");
    let first = stderr.lines().find(|l| l.starts_with("layout ")).unwrap();
    assert!(
        first.starts_with("layout 1 ") && first.ends_with(": passes"),
        "{stderr}"
    );
    let map = &report["map"];
    let (e, v) = (
        map["edges"].as_i64().unwrap(),
        map["vertices"].as_i64().unwrap(),
    );
    let bodies = report["bodies"].as_array().unwrap();
    let frame = bodies.iter().find(|b| b["role"] == "frame").unwrap();
    assert_eq!(frame["genus_measured"], serde_json::json!([e - v + 1]));
    assert_eq!(frame["self_intersections"], 0);
    let g = map["genus"].as_i64().unwrap();
    assert_eq!(report["union"]["genus_measured"], serde_json::json!([g, g]));
}

/// Builds a map with the default profile into a fresh folder; its report, once it passed.
fn passes_with_the_default_profile(name: &str) -> serde_json::Value {
    let out = std::env::temp_dir().join(format!("regmap-build-{name}-fdm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let (code, _, stderr) = regmap(&["build", name, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{name}: {stderr}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join(name).join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["passed"], true);
    no_frame_touches(name, &report);
    files_name_the_map_and_its_hand(name, &out.join(name), &report);
    assert_eq!(report["profile"]["name"], "fdm-0.4mm");
    // The layouts tried, in order: each one before the kept one failed or was skipped, and the
    // build stopped at the first that passed.
    let layouts: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("layout "))
        .collect();
    let (last, before) = layouts.split_last().expect("a layout line");
    assert!(last.ends_with(": passes"), "{name}: {stderr}");
    assert!(
        before
            .iter()
            .all(|l| l.contains(": fails: ") || l.contains(": skipped: ")),
        "{name}: {stderr}"
    );
    std::fs::remove_dir_all(&out).unwrap();
    report
}

/// A print's files say what it carries: report.json's `hand` (a chiral map's alone, naming it and
/// its mirror image), the 3MF's standard `Description` metadata and the OBJ's header, each
/// naming the map, and for a chiral map the hand.
fn files_name_the_map_and_its_hand(name: &str, dir: &std::path::Path, report: &serde_json::Value) {
    let map = regmap::catalog::Catalogue::shipped().find(name).unwrap();
    let mut said = vec![format!("{name} {{")];
    if map.is_chiral() {
        let mirror = map.mirror_image().name();
        assert_ne!(mirror, name);
        assert_eq!(report["hand"]["map"], name);
        assert_eq!(report["hand"]["mirror_image"], mirror.as_str());
        said.push(format!("this hand; its mirror image is {mirror}"));
    } else {
        assert!(report.get("hand").is_none(), "{name}: {}", report["hand"]);
    }
    let file = std::fs::File::open(dir.join("model.3mf")).unwrap();
    let mut package = zip::ZipArchive::new(file).unwrap();
    let mut model = String::new();
    std::io::Read::read_to_string(
        &mut package.by_name("3D/3dmodel.model").unwrap(),
        &mut model,
    )
    .unwrap();
    let description = model
        .lines()
        .find(|l| l.contains("<metadata name=\"Description\">"))
        .expect("a Description in the 3MF");
    let obj = std::fs::read_to_string(dir.join("model.obj")).unwrap();
    let header: Vec<&str> = obj.lines().take_while(|l| l.starts_with('#')).collect();
    for text in &said {
        assert!(description.contains(text.as_str()), "{name}: {description}");
        assert!(
            header.iter().any(|l| l.contains(text.as_str())),
            "{name}: {header:?}"
        );
    }
}

/// Klein's quartic prints with the default FDM profile: its frame has the genus of its 84 edges
/// and 24 vertices (its first, sheared layout grew 48 extra handles where edges left vertices a
/// few degrees apart).
#[test]
fn kleins_quartic_prints_with_the_default_profile() {
    let report = passes_with_the_default_profile("R3.1");
    let bodies = report["bodies"].as_array().unwrap();
    let frame = bodies.iter().find(|b| b["role"] == "frame").unwrap();
    assert_eq!(frame["genus_measured"], serde_json::json!([84 - 24 + 1]));
    assert_eq!(frame["self_intersections"], 0);
}

/// The seed's running example R5.6 (genus 5) prints with the default FDM profile and passes.
#[test]
fn r5_6_prints_with_the_default_profile() {
    let report = passes_with_the_default_profile("R5.6");
    assert_eq!(report["union"]["genus_measured"], serde_json::json!([5, 5]));
}

/// The chiral map C7.1 prints through the same policy as every map: its layouts (both hands'
/// tilings on the tori its rotation group matches, each model turned into the hand C7.1) have no
/// room for tubes at 100 mm, so it prints painted, and a print passes every check: a tile
/// component per face, a ball per vertex, and the union of genus 7, with the counts of its
/// darts (V 6, E 27, F 9), not of a collapsed flag group.
#[test]
fn the_chiral_map_c7_1_prints_and_passes_its_checks() {
    let report = passes_with_the_default_profile("C7.1");
    assert_eq!(report["style"], "painted");
    let map = &report["map"];
    assert_eq!(map["reflexible"], false);
    let counts = ["vertices", "edges", "faces"].map(|k| map[k].as_u64().unwrap());
    assert_eq!(counts, [6, 27, 9]);
    assert_eq!(tile_components(&report), 9, "one tile per face of C7.1");
    let bodies = report["bodies"].as_array().unwrap();
    let vertices = bodies.iter().find(|b| b["role"] == "frame").unwrap();
    assert_eq!(vertices["genus_measured"], serde_json::json!(vec![0; 6]));
    assert_eq!(report["union"]["genus_measured"], serde_json::json!([7]));
}

/// Two builds of a map of genus ≥ 2, in two processes, write the same files byte for byte (the
/// layout's sums once ran in hash-map order, which changes from run to run).
#[test]
fn a_print_is_the_same_in_every_run() {
    let dirs: Vec<std::path::PathBuf> = (0..2)
        .map(|k| built_with_the_preview("R2.2", &format!("same-{k}")).0)
        .collect();
    for file in [
        "model.stl",
        "model.3mf",
        "model_parts.3mf",
        "model.obj",
        "model.glb",
        "preview.png",
    ] {
        let [a, b] = [0, 1].map(|k| std::fs::read(dirs[k].join("R2.2").join(file)).unwrap());
        assert!(a == b, "{file} differs between two runs");
    }
    for dir in dirs {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

/// The genus-7 Hurwitz surface with the default profile, as the README's quick start builds it:
/// no layout leaves room for the shell's tubes at 100 mm, nor at any size the bed takes, so the
/// build says so and prints it painted — every one of its 168 faces a tile of its colour over the core, its 72 vertices
/// apart as balls — and that print passes every check.
#[test]
fn the_hurwitz_surface_prints_painted_where_tubes_do_not_fit() {
    let out = std::env::temp_dir().join(format!("regmap-build-R7.1-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let (code, _, stderr) = regmap(&["build", "R7.1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("printing it painted"), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("R7.1").join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["passed"], true);
    assert_eq!(report["style"], "painted");
    let bodies = report["bodies"].as_array().unwrap();
    assert_eq!(tile_components(&report), 168, "one tile per face");
    let vertices = bodies.iter().find(|b| b["role"] == "frame").unwrap();
    assert_eq!(vertices["genus_measured"], serde_json::json!(vec![0; 72]));
    let core = bodies.iter().find(|b| b["role"] == "core").unwrap();
    assert_eq!(core["genus_measured"], serde_json::json!([7]));
    assert_eq!(report["union"]["genus_measured"], serde_json::json!([7]));
    std::fs::remove_dir_all(&out).unwrap();
}

/// With the resin profile, which forbids sealed cavities, the shells of R3.1 and R5.6 get escape
/// holes: every cavity at least the profile's number, each at least its diameter, the union one
/// boundary component with no cavity left, and every check passes (stderr says what was drilled).
#[test]
fn resin_prints_have_no_sealed_cavity() {
    for name in ["R3.1", "R5.6"] {
        let out =
            std::env::temp_dir().join(format!("regmap-build-{name}-resin-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let dir = out.to_str().unwrap();
        let (code, stdout, stderr) = regmap(&["build", name, "--profile", "resin", "--out", dir]);
        assert_eq!(code, 0, "{name}: {stderr}");
        assert!(
            stderr.contains("drilled 2 escape holes of 3.5 mm"),
            "{name}: {stderr}"
        );
        assert!(
            stdout.contains("boundaries 1 (expected 1)"),
            "{name}: {stdout}"
        );
        let report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join(name).join("report.json")).unwrap())
                .unwrap();
        assert_eq!(report["passed"], true, "{name}");
        let (holes, diameter) = (
            report["profile"]["cavities"]["holes"].as_u64().unwrap(),
            report["profile"]["cavities"]["hole_diameter"]
                .as_f64()
                .unwrap(),
        );
        let union = &report["union"];
        assert_eq!(union["boundaries"], 1, "{name}");
        assert_eq!(union["boundaries_expected"], 1, "{name}");
        assert_eq!(union["cavities"], serde_json::json!([]), "{name}");
        let drainage = &report["drainage"];
        assert_eq!(drainage["action"], "drilled", "{name}");
        let cavities = drainage["cavities"].as_array().unwrap();
        assert!(!cavities.is_empty(), "{name}");
        for cavity in cavities {
            assert!(cavity["volume"].as_f64().unwrap() > 0.0, "{name}");
            assert!(
                cavity["holes"].as_array().unwrap().len() as u64 >= holes,
                "{name}"
            );
        }
        for hole in drainage["holes"].as_array().unwrap() {
            assert!(
                hole["diameter"].as_f64().unwrap() >= diameter,
                "{name}: {hole}"
            );
        }
        let md = std::fs::read_to_string(out.join(name).join("report.md")).unwrap();
        assert!(md.contains("| hole | position mm |"), "{name}");
        std::fs::remove_dir_all(&out).unwrap();
    }
}
