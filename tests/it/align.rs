//! End to end: `regmap match` and `regmap align` as a user runs them, and the reported
//! isomorphism rebuilt from the printed words alone, independently of the search.

use regmap::catalog::Catalogue;
use regmap::group::{Element, Group, Word};
use regmap::regular::RegularMap;
use regmap::target::{TargetLimits, target_by_id};
use std::collections::HashMap;

use crate::common::{json, regmap};

#[test]
fn match_lists_the_seed_target_of_r5_6_with_its_structure() {
    let rows = json(&["match", "R5.6", "--json"]);
    let rows = rows.as_array().unwrap();
    for row in rows {
        for key in ["target", "h_order", "signature"] {
            assert!(!row[key].is_null(), "missing {key} in {row}");
        }
    }
    let seed = rows
        .iter()
        .find(|r| r["target"] == "hosohedron-4+d/MN/16a")
        .expect("the seed's target");
    assert_eq!(seed["h_order"], 16);
    assert_eq!(seed["signature"], "(0; 2, 2, 2, 2, 2)");
    assert_eq!(seed["structure"], "C2 × D8");
}

/// h_k ↦ g_k extended over H_T by our own breadth-first walk, then checked to be a bijective
/// homomorphism on every pair of elements.
fn check_isomorphism(source: &Group, h: &[Element], target: &Group, g: &[Element]) -> usize {
    let mut image: HashMap<Element, Element> = HashMap::from([(0, 0)]);
    let mut queue = vec![0];
    while let Some(x) = queue.pop() {
        for (&hk, &gk) in h.iter().zip(g) {
            let y = source.mul(x, hk);
            let fy = target.mul(image[&x], gk);
            match image.get(&y) {
                Some(&known) => assert_eq!(known, fy, "not well defined"),
                None => {
                    image.insert(y, fy);
                    queue.push(y);
                }
            }
        }
    }
    let elements: Vec<Element> = image.keys().copied().collect();
    for &x in &elements {
        for &y in &elements {
            let xy = source.mul(x, y);
            assert_eq!(
                image[&xy],
                target.mul(image[&x], image[&y]),
                "not a homomorphism"
            );
        }
    }
    let mut values: Vec<Element> = image.values().copied().collect();
    values.sort_unstable();
    values.dedup();
    assert_eq!(values.len(), elements.len(), "not injective");
    assert_eq!(target.subgroup(g).order(), elements.len(), "not onto <g_k>");
    elements.len()
}

fn aligned_and_rebuilt(map: &str, target: Option<&str>) -> serde_json::Value {
    // A folder per call: the tests share one process, and two of them call this at once, so a
    // folder named by the process alone was removed under the other's feet.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("regmap-align-{}-{call}", std::process::id()));
    let svg = dir.join(format!("{}.svg", map.replace('\'', "-dual")));
    let svg_arg = svg.to_string_lossy().into_owned();
    let mut args = vec!["align", map, "--json", "--svg", &svg_arg];
    if let Some(t) = target {
        args.extend(["--target", t]);
    }
    let report = json(&args);
    let cat = Catalogue::shipped();
    let map_group = RegularMap::build(cat.find(map).unwrap()).unwrap().group;
    let id = report["target"].as_str().unwrap();
    let (ts, t) = target_by_id(cat, id, &TargetLimits::default()).unwrap();
    let word =
        |g: &Group, w: &serde_json::Value| g.eval(&Word::parse(w.as_str().unwrap()).unwrap());
    let generators = report["generators"].as_array().unwrap();
    let h: Vec<Element> = generators
        .iter()
        .map(|x| word(&ts.surface.group, &x["target"]))
        .collect();
    let g: Vec<Element> = generators
        .iter()
        .map(|x| word(&map_group, &x["map"]))
        .collect();
    assert_eq!(ts.surface.group.subgroup(&h).order(), t.h_order);
    assert_eq!(
        check_isomorphism(&ts.surface.group, &h, &map_group, &g),
        t.h_order
    );
    // The rotations close up and have the cone orders.
    assert_eq!(g.iter().fold(0, |x, &y| map_group.mul(x, y)), 0);
    for (x, &gk) in generators.iter().zip(&g) {
        assert_eq!(
            u64::from(map_group.element_order(gk)),
            x["order"].as_u64().unwrap()
        );
    }
    assert_eq!(report["overlapping_samples"], 0);
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    assert!(text.starts_with("<svg") && text.contains(r#"class="overlay""#));
    let mut reader = quick_xml::Reader::from_str(&text);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("{map}: bad SVG: {e}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    report
}

#[test]
fn r5_6_aligns_on_the_seed_target_and_the_proof_rebuilds() {
    let r = aligned_and_rebuilt("R5.6", Some("hosohedron-4+d/MN/16a"));
    assert_eq!(r["target"], "hosohedron-4+d/MN/16a");
    assert_eq!(r["alignment"]["cones"].as_array().unwrap().len(), 5);
    assert!(r["alignment"]["stats"]["nodes"].as_u64().unwrap() > 0);
}

#[test]
fn kleins_quartic_aligns_on_the_tetrus_and_r7_1_on_some_target() {
    aligned_and_rebuilt("R3.1", Some("tetrahedron+d/M/24a"));
    let r = aligned_and_rebuilt("R7.1", None);
    assert_eq!(r["map"], "R7.1");
    aligned_and_rebuilt("R29.10'", None);
}

#[test]
fn a_failure_says_why_and_exits_non_zero() {
    let out = regmap(&["align", "R7.1", "--target", "hosohedron-8+d/M/8a"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("hosohedron-8+d/M/8a"), "{err}");
    assert!(err.contains("braid orbits"), "{err}");
    let out = regmap(&["align", "R7.1", "--target", "tetrahedron+d/M/24a"]);
    assert_eq!(out.status.code(), Some(2));
}
