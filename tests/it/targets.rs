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
