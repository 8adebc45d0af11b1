//! `regmap verify` end to end, and the verification over the catalogue: the reference surface of
//! every map of genus ≤ 12 and of a seeded sample of the rest proves its map.

use rayon::prelude::*;
use regmap::catalog::{Catalogue, MapRef};
use regmap::regular::RegularMap;
use regmap::verify::{ExpectedMap, obj, reference::reference_surface, verify};

fn expected(r: &RegularMap) -> ExpectedMap {
    ExpectedMap::of(r)
}

#[test]
fn reference_surfaces_of_maps_and_duals_prove_them() {
    let cat = Catalogue::shipped();
    let maps: Vec<_> = cat.entries.iter().filter(|e| e.listed_reflexible).collect();
    let mut chosen: Vec<usize> = (0..maps.len()).filter(|&i| maps[i].genus <= 12).collect();
    chosen.extend(sample(60, maps.len(), 0x5eed));
    let failures: Vec<String> = chosen
        .par_iter()
        .flat_map(|&i| [(i, false), (i, true)])
        .filter_map(|(i, dual)| {
            let map = MapRef {
                entry: maps[i],
                dual,
                mirror: false,
            };
            let r = RegularMap::build(map).unwrap();
            let v = verify(&reference_surface(&r.group), &expected(&r));
            (!v.is_proof()).then(|| format!("{}: {:?}", map.name(), v.problems))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

fn write_reference(name: &str, dir: &std::path::Path) -> std::path::PathBuf {
    let r = RegularMap::build(Catalogue::shipped().find(name).unwrap()).unwrap();
    let cells = reference_surface(&r.group);
    let positions = vec![[0.0; 3]; cells.vertex_count];
    let text = obj::write(&positions, &cells, &|f| format!("colour_{}", f % 6), None);
    let path = dir.join(format!("{name}.obj"));
    std::fs::write(&path, text).unwrap();
    path
}

use crate::common::{regmap, sample};

#[test]
fn verify_command_proves_the_right_map_and_rejects_the_wrong_one() {
    let dir = std::env::temp_dir().join(format!("regmap-verify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = write_reference("R3.1", &dir);
    let file = file.to_str().unwrap();
    let ok = regmap(&["verify", file, "--map", "R3.1"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).contains("proved"));
    let json = regmap(&["verify", file, "--map", "R3.1", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(
        (
            v["vertices"].as_u64(),
            v["edges"].as_u64(),
            v["faces"].as_u64()
        ),
        (Some(24), Some(84), Some(56))
    );
    let wrong = regmap(&["verify", file, "--map", "R3.1'"]);
    assert_eq!(wrong.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("does not carry R3.1'"));
    let missing = regmap(&["verify", "/nonexistent/x.obj", "--map", "R3.1"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/x.obj"));
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
    let bad = regmap(&[
        "verify",
        dir.join("bad.obj").to_str().unwrap(),
        "--map",
        "R3.1",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("bad.obj:2"));
    std::fs::remove_dir_all(&dir).unwrap();
}
