//! End to end: `regmap targets` lists the seed's worked targets, as text and as JSON.

use crate::common::stdout_of as regmap;

#[test]
fn json_lists_the_tetrus_with_its_signature() {
    let text = regmap(&["targets", "--genus", "3", "--json"]);
    let targets: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let list = targets.as_array().expect("an array");
    assert!(list.iter().all(|t| t["genus"] == 3));
    for field in [
        "id",
        "base",
        "chops",
        "genus",
        "h_order",
        "signature",
        "tiles_per_face",
    ] {
        assert!(list.iter().all(|t| !t[field].is_null()), "{field}");
    }
    let tetrus = list
        .iter()
        .find(|t| t["id"] == "tetrahedron+d/M/24a")
        .expect("the tetrus");
    assert_eq!(tetrus["base"], "tetrahedron");
    assert_eq!(tetrus["chops"], "M");
    assert_eq!(tetrus["h_order"], 24);
    assert_eq!(tetrus["signature"], "(0; 2, 2, 2, 3)");
    assert_eq!(tetrus["tiles_per_face"], 2);
    assert_eq!(tetrus["faces"], 24);
}

#[test]
fn the_table_lists_the_seed_target_of_r5_6() {
    let text = regmap(&["targets", "--genus", "5"]);
    let line = text
        .lines()
        .find(|l| l.starts_with("hosohedron-4+d/MN/16a "))
        .expect("the seed's target");
    let fields: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(&fields[1..4], ["5", "32", "16"]);
    assert!(line.contains("(0; 2^5)"), "{line}");
    assert!(line.ends_with("16 × 2"), "{line}");
}

/// Recursive targets (#27 §2) from the command line: every target `regmap match --base`
/// offers a map is one `regmap targets --base` lists on that base in the map's genus, and
/// `regmap align --base` proves one, and `regmap model` builds a space model on it (meshed on
/// the base's own space model) that `regmap verify` proves from its file.
#[test]
fn recursive_targets_are_listed_matched_and_aligned() {
    use crate::common::{json, outcome};
    // The catalogue run gives up on R27.1's library targets; R4.4′ has a space model.
    let (map, base, genus) = ("R27.1", "R4.4'", "27");
    // One text field of every object of a JSON array.
    let field = |v: &serde_json::Value, name: &str| -> Vec<String> {
        let list = v.as_array().expect("an array");
        list.iter()
            .map(|t| t[name].as_str().expect("a text field").to_string())
            .collect()
    };
    let ids = field(
        &json(&["targets", "--base", base, "--genus", genus, "--json"]),
        "id",
    );
    assert!(!ids.is_empty());
    assert!(ids.iter().all(|id| id.starts_with("R4.4'+d/")), "{ids:?}");
    let matched = field(&json(&["match", map, "--base", base, "--json"]), "target");
    assert!(!matched.is_empty());
    assert!(matched.iter().all(|id| ids.contains(id)), "{matched:?}");
    let svg = std::env::temp_dir().join(format!("regmap-recursive-{}.svg", std::process::id()));
    let svg = svg.to_str().expect("a UTF-8 path");
    let aligned = json(&["align", map, "--base", base, "--json", "--svg", svg]);
    let _ = std::fs::remove_file(svg);
    let target = aligned["target"].as_str().expect("an aligned target");
    assert!(matched.iter().any(|m| m == target), "{target}");
    let out = std::env::temp_dir().join(format!("regmap-recursive-{}", std::process::id()));
    let out_text = out.to_str().expect("a UTF-8 path");
    let (code, _, err) = outcome(&["model", map, "--target", target, "--out", out_text]);
    assert_eq!(code, 0, "{err}");
    let obj = out.join(map).join("surface.obj");
    let (code, stdout, err) = outcome(&["verify", obj.to_str().unwrap(), "--map", map]);
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains(&format!("carries {map}: proved")),
        "{stdout}"
    );
}
