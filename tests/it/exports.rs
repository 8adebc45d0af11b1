//! Every export is read back (stl_io, tobj, zip + quick-xml): triangle counts, colours and
//! volumes agree with what was written.

use glam::DVec3;
use quick_xml::events::Event;
use regmap::catalog::Catalogue;
use regmap::decorated::DecoratedSurface;
use regmap::fabricate::bodies::{Fabrication, fabricate};
use regmap::fabricate::export::extruder_of_paint_code;
use regmap::fabricate::package::{BuildReport, Timings, union_colours, write_print};
use regmap::fabricate::profile::{Profile, Style};
use regmap::fabricate::report::FabricationReport;
use regmap::mesh::TriMesh;
use regmap::regular::RegularMap;
use std::collections::BTreeMap;
use std::io::Read;
use std::path::PathBuf;

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("regmap-exports-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn build(name: &str, style: Style, tag: &str) -> (Fabrication, PathBuf, BuildReport) {
    let profile = Profile::load("preview").unwrap();
    let map = Catalogue::shipped().find(name).unwrap();
    let facts = RegularMap::build(map).unwrap().facts();
    let surface = DecoratedSurface::for_map(name, profile.tessellation.face_subdivision).unwrap();
    let f = fabricate(&surface, &profile, Some(style)).unwrap();
    let checks = FabricationReport::of(&f, &profile);
    let mut report = BuildReport {
        map: facts,
        hand: None,
        profile,
        grown: None,
        layout: None,
        checks,
        timings: Timings::default(),
        files: Vec::new(),
    };
    let out = scratch(tag);
    let dir = write_print(&out, name, &f, &mut report, std::time::Instant::now()).unwrap();
    assert_eq!(dir, out.join(name));
    (f, dir, report)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1.0)
}

fn read_stl(path: &PathBuf) -> TriMesh {
    let mut file = std::fs::File::open(path).unwrap();
    let stl = stl_io::read_stl(&mut file).unwrap();
    TriMesh::new(
        stl.vertices
            .iter()
            .map(|v| DVec3::from_array(v.0.map(f64::from)))
            .collect(),
        stl.faces
            .iter()
            .map(|f| f.vertices.map(|v| v as u32))
            .collect(),
    )
}

#[test]
fn stl_files_read_back_with_their_triangles_and_volumes() {
    let (f, dir, report) = build("cube", Style::Shell, "stl");
    let union = read_stl(&dir.join("model.stl"));
    assert_eq!(union.triangles.len(), f.union.mesh.triangles.len());
    assert!(close(union.volume(), f.union.mesh.volume(), 1e-5));
    assert!(union.check().is_closed_manifold());
    for (body, file) in f.bodies.iter().zip([
        "model_red.stl",
        "model_blue.stl",
        "model_yellow.stl",
        "model_frame.stl",
    ]) {
        let back = read_stl(&dir.join(file));
        assert_eq!(back.triangles.len(), body.mesh.triangles.len(), "{file}");
        assert!(close(back.volume(), body.mesh.volume(), 1e-5), "{file}");
    }
    // The preview shows the print in its colours.
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(dir.join("preview.png")).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (960, 720));
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(3).collect();
    let reddish = pixels
        .iter()
        .filter(|p| p[0] > 100 && p[1] < 80 && p[2] < 80)
        .count();
    let background = pixels.iter().filter(|p| p == &&[0xEE, 0xEE, 0xEA]).count();
    assert!(
        reddish > 1000 && background > pixels.len() / 4,
        "{reddish} {background}"
    );
    // The reports are there and agree.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["passed"], true);
    assert_eq!(json["map"]["faces"], 6);
    assert_eq!(json["union"]["genus_measured"], serde_json::json!([0, 0]));
    assert_eq!(json["files"].as_array().unwrap().len(), report.files.len());
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("**Checks: passed.**") && md.contains("| frame |"));
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}

#[test]
fn obj_reads_back_with_one_material_per_colour() {
    let (f, dir, _) = build("T44-4-0", Style::Shell, "obj");
    let (colours, per_triangle) = union_colours(&f);
    let (models, materials) = tobj::load_obj(
        dir.join("model.obj"),
        &tobj::LoadOptions {
            triangulate: false,
            single_index: true,
            ..Default::default()
        },
    )
    .unwrap();
    let materials = materials.unwrap();
    assert_eq!(materials.len(), colours.len());
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut total = 0;
    for m in &models {
        let name = materials[m.mesh.material_id.unwrap()].name.clone();
        let tris = m.mesh.indices.len() / 3;
        *counts.entry(name).or_default() += tris;
        total += tris;
    }
    assert_eq!(total, f.union.mesh.triangles.len());
    for (k, c) in colours.iter().enumerate() {
        let written = per_triangle.iter().filter(|&&x| x == k).count();
        assert_eq!(counts[&c.name], written, "{}", c.name);
        let kd = materials
            .iter()
            .find(|m| m.name == c.name)
            .unwrap()
            .diffuse
            .unwrap();
        for (read, written) in kd.iter().zip(c.linear()) {
            assert!((*read as f64 - written).abs() < 1e-3);
        }
    }
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}

#[test]
fn threemf_reads_back_with_paint_and_colour_group() {
    let (f, dir, _) = build("cube", Style::Shell, "3mf");
    let (colours, per_triangle) = union_colours(&f);
    let mut archive =
        zip::ZipArchive::new(std::fs::File::open(dir.join("model.3mf")).unwrap()).unwrap();
    for part in ["[Content_Types].xml", "_rels/.rels"] {
        assert!(archive.by_name(part).is_ok(), "{part}");
    }
    let mut xml = String::new();
    archive
        .by_name("3D/3dmodel.model")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert_prefixes_declared(&xml, "model.3mf");
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut vertices, mut triangles, mut group) = (Vec::new(), Vec::new(), Vec::new());
    let mut unit = String::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.try_get_attribute(k).unwrap().map(|a| {
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .unwrap()
                            .into_owned()
                    })
                };
                match e.name().as_ref() {
                    "model" => unit = attr("unit").unwrap(),
                    "vertex" => vertices.push(DVec3::new(
                        attr("x").unwrap().parse().unwrap(),
                        attr("y").unwrap().parse().unwrap(),
                        attr("z").unwrap().parse().unwrap(),
                    )),
                    "triangle" => {
                        let v = |k: &str| attr(k).unwrap().parse::<u32>().unwrap();
                        let p1: usize = attr("p1").unwrap().parse().unwrap();
                        let paint = extruder_of_paint_code(&attr("paint_color").unwrap()).unwrap();
                        let prusa =
                            extruder_of_paint_code(&attr("slic3rpe:mmu_segmentation").unwrap());
                        assert_eq!(attr("pid").as_deref(), Some("1"));
                        assert_eq!(paint, p1 + 1);
                        assert_eq!(prusa, Some(paint));
                        triangles.push(([v("v1"), v("v2"), v("v3")], p1));
                    }
                    "m:color" => group.push(attr("color").unwrap()),
                    _ => {}
                }
            }
            _ => {}
        }
    }
    assert_eq!(unit, "millimeter");
    assert_eq!(
        group,
        colours
            .iter()
            .map(|c| format!("{}FF", c.hex()))
            .collect::<Vec<_>>()
    );
    assert_eq!(triangles.len(), f.union.mesh.triangles.len());
    assert_eq!(
        triangles.iter().map(|t| t.1).collect::<Vec<_>>(),
        per_triangle
    );
    let back = TriMesh::new(vertices, triangles.iter().map(|t| t.0).collect());
    assert!(close(back.volume(), f.union.mesh.volume(), 1e-5));
    assert!(back.check().is_closed_manifold());
    // Every body shows on the surface of the union, the frame and each colour of tiles.
    for k in 0..colours.len() {
        assert!(
            per_triangle.contains(&k),
            "colour {k} missing from the union"
        );
    }
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}

/// Every namespace prefix the 3MF model uses — in element and attribute names and in metadata
/// names, which the 3MF core specification also qualifies — is declared on its `<model>`;
/// strict readers (lib3mf) reject the file otherwise.
fn assert_prefixes_declared(xml: &str, file: &str) {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut declared: Vec<String> = vec!["xml".into(), "xmlns".into()];
    let mut used: Vec<String> = Vec::new();
    let prefix = |name: &str| name.split_once(':').map(|(p, _)| p.to_string());
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let element = e.name().as_ref().to_string();
                used.extend(prefix(&element));
                for a in e.attributes() {
                    let a = a.unwrap();
                    let key = a.key.as_ref().to_string();
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                        .unwrap()
                        .into_owned();
                    match key.split_once(':') {
                        Some(("xmlns", p)) => declared.push(p.to_string()),
                        Some((p, _)) => used.push(p.to_string()),
                        None if element == "metadata" && key == "name" => {
                            used.extend(prefix(&value))
                        }
                        None => {}
                    }
                }
            }
            _ => {}
        }
    }
    for p in used {
        assert!(declared.contains(&p), "{file}: prefix {p}: is not declared");
    }
}

/// An object read back: name, extruder, vertices, triangles.
type PartRead = (String, Option<usize>, Vec<DVec3>, Vec<[u32; 3]>);

#[test]
fn threemf_parts_read_back_one_object_per_body_with_extruders() {
    let (f, dir, _) = build("T44-4-0", Style::Shell, "parts");
    let (colours, body_colour) = regmap::fabricate::package::body_colours(&f);
    let mut archive =
        zip::ZipArchive::new(std::fs::File::open(dir.join("model_parts.3mf")).unwrap()).unwrap();
    let mut xml = String::new();
    archive
        .by_name("3D/3dmodel.model")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert_prefixes_declared(&xml, "model_parts.3mf");
    let mut reader = quick_xml::Reader::from_str(&xml);
    // Per object: name, extruder, vertices, triangles; and the assembly's components.
    let mut objects: Vec<PartRead> = Vec::new();
    let (mut components, mut in_extruder, mut group) = (0, false, 0);
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.try_get_attribute(k).unwrap().map(|a| {
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .unwrap()
                            .into_owned()
                    })
                };
                match e.name().as_ref() {
                    "object" => objects.push((attr("name").unwrap(), None, Vec::new(), Vec::new())),
                    "metadata" => in_extruder = attr("name").as_deref() == Some("cura:extruder_nr"),
                    "m:color" => group += 1,
                    "component" => components += 1,
                    "vertex" => objects.last_mut().unwrap().2.push(DVec3::new(
                        attr("x").unwrap().parse().unwrap(),
                        attr("y").unwrap().parse().unwrap(),
                        attr("z").unwrap().parse().unwrap(),
                    )),
                    "triangle" => {
                        let v = |k: &str| attr(k).unwrap().parse::<u32>().unwrap();
                        objects
                            .last_mut()
                            .unwrap()
                            .3
                            .push([v("v1"), v("v2"), v("v3")]);
                    }
                    _ => {}
                }
            }
            Event::Text(t) if in_extruder => {
                let text: &str = t.as_ref();
                objects.last_mut().unwrap().1 = Some(text.trim().parse().unwrap());
                in_extruder = false;
            }
            _ => {}
        }
    }
    assert_eq!(group, colours.len());
    assert_eq!(objects.len(), f.bodies.len() + 1);
    assert_eq!(components, f.bodies.len());
    for (k, body) in f.bodies.iter().enumerate() {
        let (name, extruder, vertices, triangles) = &objects[k];
        assert_eq!(name, &body.name);
        assert_eq!(*extruder, Some(body_colour[k]));
        assert_eq!(triangles.len(), body.mesh.triangles.len());
        let back = TriMesh::new(vertices.clone(), triangles.clone());
        assert!(close(back.volume(), body.mesh.volume(), 1e-5), "{name}");
    }
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}

#[test]
fn glb_reads_back_with_one_primitive_per_colour() {
    let (f, dir, _) = build("cube", Style::Shell, "glb");
    let (colours, per_triangle) = union_colours(&f);
    let bytes = std::fs::read(dir.join("model.glb")).unwrap();
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = gltf.blob.clone().unwrap();
    let mesh = gltf.document.meshes().next().unwrap();
    let mut total = 0;
    let mut volume = 0.0;
    for (k, primitive) in mesh.primitives().enumerate() {
        let reader = primitive.reader(|_| Some(&blob[..]));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(positions.len(), f.union.mesh.positions.len());
        let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        let written = per_triangle.iter().filter(|&&c| c == k).count();
        assert_eq!(indices.len(), 3 * written, "colour {k}");
        total += indices.len() / 3;
        // Back to mm and z up.
        let p = |i: u32| {
            let q = positions[i as usize];
            DVec3::new(q[0] as f64, -q[2] as f64, q[1] as f64) * 1e3
        };
        for t in indices.chunks(3) {
            volume += p(t[0]).dot(p(t[1]).cross(p(t[2]))) / 6.0;
        }
        let material = primitive.material();
        assert_eq!(material.name(), Some(colours[k].name.as_str()));
    }
    assert_eq!(total, f.union.mesh.triangles.len());
    assert!(close(volume, f.union.mesh.volume(), 1e-4), "{volume}");
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}
