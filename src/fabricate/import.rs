//! Reading meshes back from STL, OBJ, 3MF and GLB, for `regmap check` and the tests: every
//! object as a [`TriMesh`] with coincident vertices welded. Malformed input is an error naming
//! the file, never a panic.

use crate::mesh::TriMesh;
use glam::DVec3;
use quick_xml::events::Event;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;
use thiserror::Error;

/// Why a mesh file could not be read.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("{file}: {message}")]
pub struct ImportError {
    /// The file's path, as given.
    pub file: String,
    /// What went wrong with it.
    pub message: String,
}

/// One object of a file.
#[derive(Clone, Debug)]
pub struct Object {
    /// The object's name in the file (`stl` or `obj` for those formats, `mesh <i>` if unnamed).
    pub name: String,
    /// Its mesh, coincident vertices welded (unless an index is out of range).
    pub mesh: TriMesh,
}

/// Reads every mesh object of an STL, OBJ, 3MF or GLB file (by extension).
pub fn read_objects(path: &Path) -> Result<Vec<Object>, ImportError> {
    let file = path.display().to_string();
    let fail = |message: String| ImportError {
        file: file.clone(),
        message,
    };
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let objects = match ext.as_str() {
        "stl" => read_stl(path).map_err(fail)?,
        "obj" => read_obj(path).map_err(fail)?,
        "3mf" => read_3mf(path).map_err(fail)?,
        "glb" | "gltf" => read_gltf(path).map_err(fail)?,
        _ => {
            return Err(fail(
                "unknown format; expected .stl, .obj, .3mf or .glb".into(),
            ));
        }
    };
    for o in &objects {
        let n = o.mesh.positions.len() as u32;
        if let Some(t) = o.mesh.triangles.iter().find(|t| t.iter().any(|&v| v >= n)) {
            return Err(fail(format!(
                "object {:?}: triangle {t:?} names a vertex beyond the {n} given",
                o.name
            )));
        }
        if o.mesh.positions.iter().any(|p| !p.is_finite()) {
            return Err(fail(format!("object {:?}: a vertex is not finite", o.name)));
        }
    }
    if objects.iter().all(|o| o.mesh.triangles.is_empty()) {
        return Err(fail("no triangles".into()));
    }
    Ok(objects)
}

/// Merges vertices at bit-identical positions (files store shared corners repeatedly).
pub fn weld(positions: &[DVec3], triangles: &[[u32; 3]]) -> TriMesh {
    let mut index: HashMap<[u64; 3], u32> = HashMap::new();
    let mut out = TriMesh::default();
    let map: Vec<u32> = positions
        .iter()
        .map(|p| {
            let key = p.to_array().map(|c| (c + 0.0).to_bits());
            *index.entry(key).or_insert_with(|| {
                out.positions.push(*p);
                out.positions.len() as u32 - 1
            })
        })
        .collect();
    out.triangles = triangles
        .iter()
        .filter(|t| t.iter().all(|&v| (v as usize) < map.len()))
        .map(|t| t.map(|v| map[v as usize]))
        .collect();
    out
}

fn read_stl(path: &Path) -> Result<Vec<Object>, String> {
    let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| format!("not a readable STL: {e}"))?;
    let positions: Vec<DVec3> = stl
        .vertices
        .iter()
        .map(|v| DVec3::from_array(v.0.map(f64::from)))
        .collect();
    let triangles: Vec<[u32; 3]> = stl
        .faces
        .iter()
        .map(|f| f.vertices.map(|v| v as u32))
        .collect();
    Ok(vec![Object {
        name: "stl".into(),
        mesh: weld(&positions, &triangles),
    }])
}

fn read_obj(path: &Path) -> Result<Vec<Object>, String> {
    let options = tobj::LoadOptions {
        triangulate: true,
        ..Default::default()
    };
    let (models, _) =
        tobj::load_obj(path, &options).map_err(|e| format!("not a readable OBJ: {e}"))?;
    // All groups form one object (a print's colours are groups of one surface).
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for m in &models {
        let base = positions.len() as u32;
        positions.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
        );
        triangles.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    Ok(vec![Object {
        name: "obj".into(),
        mesh: weld(&positions, &triangles),
    }])
}

fn read_3mf(path: &Path) -> Result<Vec<Object>, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("not a zip archive: {e}"))?;
    let mut xml = String::new();
    archive
        .by_name("3D/3dmodel.model")
        .map_err(|_| "no 3D/3dmodel.model in the package".to_string())?
        .read_to_string(&mut xml)
        .map_err(|e| format!("3D/3dmodel.model: {e}"))?;
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut objects: Vec<(String, Vec<DVec3>, Vec<[u32; 3]>)> = Vec::new();
    loop {
        let event = reader.read_event().map_err(|e| {
            format!(
                "3D/3dmodel.model: bad XML at byte {}: {e}",
                reader.buffer_position()
            )
        })?;
        match event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| -> Result<Option<String>, String> {
                    match e.try_get_attribute(k) {
                        Ok(Some(a)) => a
                            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .map(|v| Some(v.into_owned()))
                            .map_err(|e| e.to_string()),
                        Ok(None) => Ok(None),
                        Err(e) => Err(e.to_string()),
                    }
                };
                let number = |k: &str| -> Result<f64, String> {
                    attr(k)?
                        .ok_or_else(|| format!("a <{}> has no {k}", e.name().as_ref()))?
                        .parse::<f64>()
                        .map_err(|err| format!("{k}: {err}"))
                };
                match e.name().as_ref() {
                    "object" => {
                        let name = attr("name")?.or(attr("id")?).unwrap_or_default();
                        objects.push((name, Vec::new(), Vec::new()));
                    }
                    "vertex" => {
                        let p = DVec3::new(number("x")?, number("y")?, number("z")?);
                        objects
                            .last_mut()
                            .ok_or("a vertex outside any object")?
                            .1
                            .push(p);
                    }
                    "triangle" => {
                        let v = |k: &str| -> Result<u32, String> {
                            let x = number(k)?;
                            if x >= 0.0 && x.fract() == 0.0 && x < u32::MAX as f64 {
                                Ok(x as u32)
                            } else {
                                Err(format!("triangle {k} = {x} is not a vertex index"))
                            }
                        };
                        let t = [v("v1")?, v("v2")?, v("v3")?];
                        objects
                            .last_mut()
                            .ok_or("a triangle outside any object")?
                            .2
                            .push(t);
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    Ok(objects
        .into_iter()
        .filter(|o| !o.2.is_empty())
        .map(|(name, positions, triangles)| {
            let n = positions.len() as u32;
            if triangles.iter().flatten().any(|&v| v >= n) {
                // Keep the raw indices so that the caller reports the bad triangle.
                return Object {
                    name,
                    mesh: TriMesh::new(positions, triangles),
                };
            }
            Object {
                name,
                mesh: weld(&positions, &triangles),
            }
        })
        .collect())
}

fn read_gltf(path: &Path) -> Result<Vec<Object>, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let gltf = gltf::Gltf::from_slice(&bytes).map_err(|e| format!("not a readable glTF: {e}"))?;
    let blob = gltf.blob.clone().unwrap_or_default();
    let mut objects = Vec::new();
    for mesh in gltf.document.meshes() {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = primitive.reader(|b| match b.source() {
                gltf::buffer::Source::Bin => Some(&blob[..]),
                gltf::buffer::Source::Uri(_) => None,
            });
            let Some(read) = reader.read_positions() else {
                return Err("a primitive without positions".into());
            };
            let base = positions.len() as u32;
            // glTF is y up in metres; prints are z up in millimetres.
            positions
                .extend(read.map(|q| DVec3::new(q[0] as f64, -q[2] as f64, q[1] as f64) * 1e3));
            let count = positions.len() as u32 - base;
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..count).collect(),
            };
            triangles.extend(
                indices
                    .chunks_exact(3)
                    .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
            );
        }
        let n = positions.len() as u32;
        let welded = if triangles.iter().flatten().any(|&v| v >= n) {
            TriMesh::new(positions, triangles)
        } else {
            weld(&positions, &triangles)
        };
        objects.push(Object {
            name: match mesh.name() {
                Some(name) if !name.is_empty() => name.to_string(),
                _ => format!("mesh {}", objects.len()),
            },
            mesh: welded,
        });
    }
    Ok(objects)
}
