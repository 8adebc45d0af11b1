//! End to end: `regmap plane` writes an SVG that parses as XML and a PNG of the requested size
//! that is not blank, for a map of each geometry.

use quick_xml::Reader;
use quick_xml::events::Event;
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("regmap-plane-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

use crate::common::regmap_in as regmap;

/// Element names of an XML document, failing on any syntax error.
fn element_names(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut reader = Reader::from_str(&text);
    let mut names = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                names.push(e.name().into_inner().to_string())
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("{}: not XML: {e}", path.display()),
        }
    }
    names
}

#[test]
fn pictures_of_each_geometry_are_valid_svg_and_png() {
    let dir = scratch("pictures");
    for name in ["R3.1", "cube", "T44-2-0", "R2.2'"] {
        let svg = dir.join(format!("{name}.svg"));
        let png = dir.join(format!("{name}.png"));
        let out = regmap(
            &dir,
            &[
                "plane",
                name,
                "-o",
                svg.to_str().unwrap(),
                "--png",
                png.to_str().unwrap(),
                "--size",
                "300",
                "--pairings",
            ],
        );
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let names = element_names(&svg);
        assert_eq!(names.first().map(String::as_str), Some("svg"), "{name}");
        assert!(names.iter().filter(|n| *n == "path").count() > 3, "{name}");
        let pixmap = resvg::tiny_skia::Pixmap::load_png(&png).expect("a PNG");
        assert_eq!((pixmap.width(), pixmap.height()), (300, 300), "{name}");
        let mut colours: Vec<[u8; 4]> = pixmap
            .pixels()
            .iter()
            .map(|p| [p.red(), p.green(), p.blue(), p.alpha()])
            .collect();
        colours.sort_unstable();
        colours.dedup();
        assert!(
            colours.len() > 8,
            "{name}: {} colours, blank?",
            colours.len()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_default_path_is_under_output_and_bad_requests_fail() {
    let dir = scratch("default");
    let out = regmap(&dir, &["plane", "R3.1'"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = dir.join("output").join("R3.1-dual").join("plane.svg");
    assert!(!element_names(&svg).is_empty());
    // No stray temporary files beside it.
    let entries = std::fs::read_dir(svg.parent().unwrap()).unwrap().count();
    assert_eq!(entries, 1);

    let bad = regmap(&dir, &["plane", "R3.1", "--colours", "100000"]);
    assert_eq!(bad.status.code(), Some(2));
    let unknown = regmap(&dir, &["plane", "no-such-map"]);
    assert_eq!(unknown.status.code(), Some(2));
    // A chiral map's mirror image is drawn from its rotation group, two triangles per dart.
    let chiral = regmap(&dir, &["plane", "C7.1~"]);
    assert!(
        chiral.status.success(),
        "{}",
        String::from_utf8_lossy(&chiral.stderr)
    );
    let said = String::from_utf8_lossy(&chiral.stdout);
    assert!(
        said.contains("C7.1~ {6,9} Hyperbolic: 108 triangles"),
        "{said}"
    );
    let svg = dir.join("output").join("C7.1-mirror").join("plane.svg");
    assert!(!element_names(&svg).is_empty());
    // A reflexible map is its own mirror image: asking for one is an error naming it.
    let mirror = regmap(&dir, &["plane", "R3.1~"]);
    assert_eq!(mirror.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&mirror.stderr).contains("R3.1 is reflexible"));
    let _ = std::fs::remove_dir_all(&dir);
}
