//! Exports: binary STL, OBJ + MTL with one `usemtl` group per colour, GLB, and 3MF with per-triangle
//! colour for slicers (`paint_color` for Bambu Studio and OrcaSlicer,
//! `slic3rpe:mmu_segmentation` for PrusaSlicer) and for viewers (`m:colorgroup` with `p1`).

use crate::decorated::Colour;
use crate::mesh::TriMesh;
use crate::mesh::obj::ObjWriter;
use std::fmt::Write as _;
use std::io::{self, Write};
use zip::write::SimpleFileOptions;

/// Most colours a slicer's paint encoding takes (extruders 1..=16).
pub const MAX_PAINT_COLOURS: usize = 16;

/// A mesh with a colour per triangle (indices into `colours`).
pub struct ColouredMesh<'a> {
    /// The mesh, mm.
    pub mesh: &'a TriMesh,
    /// The colour of each triangle, as an index into `colours`.
    pub colour_of_triangle: &'a [usize],
    /// The colours the triangles use.
    pub colours: &'a [Colour],
}

/// Binary STL (positions as f32, normals from the triangles).
pub fn write_stl(out: &mut impl Write, mesh: &TriMesh) -> io::Result<()> {
    let triangles: Vec<stl_io::Triangle> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let n = (b - a).cross(c - a).normalize_or_zero();
            let v = |p: glam::DVec3| stl_io::Vertex::new(p.as_vec3().to_array());
            stl_io::Triangle {
                normal: stl_io::Normal::new(n.as_vec3().to_array()),
                vertices: [v(a), v(b), v(c)],
            }
        })
        .collect();
    stl_io::write_stl(out, triangles.iter())
}

/// A file-safe material name for a colour.
fn material_name(c: &Colour) -> String {
    c.name
        .chars()
        .map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' })
        .collect()
}

/// One material of an MTL file: a name an OBJ's `usemtl` refers to, and a diffuse colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The material's name (letters, digits and `_`).
    pub name: String,
    /// Its diffuse colour, sRGB channels scaled to 0–1.
    pub diffuse: [f64; 3],
}

impl Material {
    /// A material of a `#rrggbb` colour; an unreadable one is black.
    pub fn of_hex(name: String, hex: &str) -> Material {
        Material {
            name,
            diffuse: hex_channels(hex),
        }
    }
}

/// The channels of a `#rrggbb` colour scaled to 0–1; an unreadable colour is black.
pub fn hex_channels(hex: &str) -> [f64; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap_or(0);
    [(v >> 16) & 255, (v >> 8) & 255, v & 255].map(|c| c as f64 / 255.0)
}

/// MTL text: every material matte, opaque and lit without specular highlights — the one MTL
/// form regmap writes, for prints, space models and target surfaces alike.
pub fn mtl_text(materials: &[Material]) -> String {
    let mut mtl = String::from("# regmap colours\n");
    for Material { name, diffuse } in materials {
        let [r, g, b] = diffuse;
        let _ = writeln!(
            mtl,
            "\nnewmtl {name}\nKd {r:.4} {g:.4} {b:.4}\nKa 0 0 0\nd 1\nillum 1"
        );
    }
    mtl
}

/// Digits after the point of a print's coordinates in millimetres: a micrometre, finer than
/// any printer places a nozzle.
const PRINT_DECIMALS: usize = 6;

/// OBJ text (referring to `mtl_name`) and MTL text, one material and group per colour used.
pub fn obj_and_mtl(m: &ColouredMesh, mtl_name: &str, heading: &Heading) -> (String, String) {
    let mut obj = ObjWriter::new();
    obj.comment(&format!(
        "regmap: {} triangles, units mm",
        m.mesh.triangles.len()
    ));
    obj.comment(heading.description);
    obj.mtllib(mtl_name);
    for p in &m.mesh.positions {
        obj.vertex(p.to_array(), PRINT_DECIMALS);
    }
    let mut materials = Vec::new();
    for (c, colour) in m.colours.iter().enumerate() {
        let tris: Vec<&[u32; 3]> = m
            .mesh
            .triangles
            .iter()
            .zip(m.colour_of_triangle)
            .filter(|(_, k)| **k == c)
            .map(|(t, _)| t)
            .collect();
        if tris.is_empty() {
            continue;
        }
        let name = material_name(colour);
        obj.group(&name, Some(&name));
        for &t in tris {
            obj.triangle(t);
        }
        materials.push(Material {
            name,
            diffuse: colour.linear(),
        });
    }
    (obj.finish(), mtl_text(&materials))
}

/// The per-triangle paint code of PrusaSlicer, Bambu Studio and OrcaSlicer for a whole
/// (unsplit) triangle painted with extruder `extruder` (1-based): the bit stream of the
/// triangle-selector state (2 bits of split sides = 0, then the state: 2 bits if below 3, else
/// `11` and 4 bits of state − 3), written as hex nibbles, last nibble first.
pub fn paint_code(extruder: usize) -> String {
    assert!(
        (1..=MAX_PAINT_COLOURS).contains(&extruder),
        "extruder {extruder}"
    );
    if extruder < 3 {
        format!("{:X}", extruder << 2)
    } else {
        format!("{:X}C", extruder - 3)
    }
}

/// The inverse of [`paint_code`] for whole triangles.
pub fn extruder_of_paint_code(code: &str) -> Option<usize> {
    let nibbles: Vec<u32> = code
        .chars()
        .rev()
        .map(|c| c.to_digit(16))
        .collect::<Option<_>>()?;
    match nibbles.as_slice() {
        [first] if first & 0b11 == 0 && first >> 2 != 3 && first >> 2 != 0 => {
            Some((first >> 2) as usize)
        }
        [0b1100, state] => Some(*state as usize + 3),
        _ => None,
    }
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// What a print's files say it is: its title (the map's name) and a line of description (the
/// map's type and counts, and a chiral map's hand), in the 3MF's `Title` and `Description`
/// metadata and the OBJ's header.
pub struct Heading<'a> {
    /// The print's title: the map's name.
    pub title: &'a str,
    /// One line saying what the print carries.
    pub description: &'a str,
}

/// The 3MF model's standard `Title`, `Description` and `Application` metadata.
fn threemf_metadata(x: &mut String, heading: &Heading) {
    let _ = writeln!(
        x,
        " <metadata name=\"Title\">{}</metadata>",
        xml_escape(heading.title)
    );
    let _ = writeln!(
        x,
        " <metadata name=\"Description\">{}</metadata>",
        xml_escape(heading.description)
    );
    x.push_str(" <metadata name=\"Application\">regmap</metadata>\n");
}

/// The 3MF model part (3D/3dmodel.model): one object, per-triangle colour in all three forms.
pub fn threemf_model(m: &ColouredMesh, heading: &Heading) -> String {
    let paint = m.colours.len() <= MAX_PAINT_COLOURS;
    let mut x = String::with_capacity(64 * m.mesh.triangles.len() + 64 * m.mesh.positions.len());
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(
        "<model unit=\"millimeter\" xml:lang=\"en-US\" \
         xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\" \
         xmlns:m=\"http://schemas.microsoft.com/3dmanufacturing/material/2015/02\" \
         xmlns:slic3rpe=\"http://schemas.slic3r.org/3mf/2017/06\">\n",
    );
    threemf_metadata(&mut x, heading);
    x.push_str(" <resources>\n");
    x.push_str("  <m:colorgroup id=\"1\">\n");
    for c in m.colours {
        let _ = writeln!(x, "   <m:color color=\"{}FF\"/>", c.hex());
    }
    x.push_str("  </m:colorgroup>\n");
    let _ = writeln!(
        x,
        "  <object id=\"2\" type=\"model\" name=\"{}\" pid=\"1\" pindex=\"0\">\n   <mesh>\n    <vertices>",
        xml_escape(heading.title)
    );
    for p in &m.mesh.positions {
        let _ = writeln!(
            x,
            "     <vertex x=\"{:.5}\" y=\"{:.5}\" z=\"{:.5}\"/>",
            p.x, p.y, p.z
        );
    }
    x.push_str("    </vertices>\n    <triangles>\n");
    for (t, &[a, b, c]) in m.mesh.triangles.iter().enumerate() {
        let k = m.colour_of_triangle[t];
        let _ = write!(
            x,
            "     <triangle v1=\"{a}\" v2=\"{b}\" v3=\"{c}\" pid=\"1\" p1=\"{k}\""
        );
        if paint {
            let code = paint_code(k + 1);
            let _ = write!(
                x,
                " paint_color=\"{code}\" slic3rpe:mmu_segmentation=\"{code}\""
            );
        }
        x.push_str("/>\n");
    }
    x.push_str("    </triangles>\n   </mesh>\n  </object>\n </resources>\n");
    x.push_str(" <build>\n  <item objectid=\"2\"/>\n </build>\n</model>\n");
    x
}

/// One body of a multi-part print: its mesh and its colour index.
pub struct Part<'a> {
    /// The body's name, shown in the slicer.
    pub name: &'a str,
    /// The body's mesh, mm.
    pub mesh: &'a TriMesh,
    /// Its colour's index in the colour group, also its Cura extruder number.
    pub colour: usize,
}

/// The 3MF model of a print as parts: one object per body, coloured through the colour group
/// and assigned to extruder `colour` (0-based) with Cura's `cura:extruder_nr`, assembled as
/// components of one object so that slicers keep the parts together. For Cura, and for more
/// colours than the paint encoding takes.
pub fn threemf_parts_model(parts: &[Part], colours: &[Colour], heading: &Heading) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(
        "<model unit=\"millimeter\" xml:lang=\"en-US\" \
         xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\" \
         xmlns:m=\"http://schemas.microsoft.com/3dmanufacturing/material/2015/02\" \
         xmlns:cura=\"http://software.ultimaker.com/xml/cura/3mf/2015/10\">\n",
    );
    threemf_metadata(&mut x, heading);
    x.push_str(" <resources>\n");
    x.push_str("  <m:colorgroup id=\"1\">\n");
    for c in colours {
        let _ = writeln!(x, "   <m:color color=\"{}FF\"/>", c.hex());
    }
    x.push_str("  </m:colorgroup>\n");
    for (k, part) in parts.iter().enumerate() {
        let _ = writeln!(
            x,
            "  <object id=\"{}\" type=\"model\" name=\"{}\" pid=\"1\" pindex=\"{}\">\n   \
             <metadatagroup>\n    <metadata name=\"cura:extruder_nr\">{}</metadata>\n   \
             </metadatagroup>\n   <mesh>\n    <vertices>",
            k + 2,
            xml_escape(part.name),
            part.colour,
            part.colour
        );
        for p in &part.mesh.positions {
            let _ = writeln!(
                x,
                "     <vertex x=\"{:.5}\" y=\"{:.5}\" z=\"{:.5}\"/>",
                p.x, p.y, p.z
            );
        }
        x.push_str("    </vertices>\n    <triangles>\n");
        for &[a, b, c] in &part.mesh.triangles {
            let _ = writeln!(x, "     <triangle v1=\"{a}\" v2=\"{b}\" v3=\"{c}\"/>");
        }
        x.push_str("    </triangles>\n   </mesh>\n  </object>\n");
    }
    let assembly = parts.len() + 2;
    let _ = writeln!(
        x,
        "  <object id=\"{assembly}\" type=\"model\" name=\"{}\">\n   <components>",
        xml_escape(heading.title)
    );
    for k in 0..parts.len() {
        let _ = writeln!(x, "    <component objectid=\"{}\"/>", k + 2);
    }
    x.push_str("   </components>\n  </object>\n </resources>\n");
    let _ = writeln!(
        x,
        " <build>\n  <item objectid=\"{assembly}\"/>\n </build>\n</model>"
    );
    x
}

const CONTENT_TYPES: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n \
<Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n \
<Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n\
</Types>\n";

const RELS: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n \
<Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" \
Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n\
</Relationships>\n";

/// A 3MF package (zip) holding [`threemf_model`].
pub fn write_3mf(
    out: impl Write + io::Seek,
    m: &ColouredMesh,
    heading: &Heading,
) -> io::Result<()> {
    write_3mf_package(out, threemf_model(m, heading))
}

/// A 3MF package (zip) holding [`threemf_parts_model`].
pub fn write_3mf_parts(
    out: impl Write + io::Seek,
    parts: &[Part],
    colours: &[Colour],
    heading: &Heading,
) -> io::Result<()> {
    write_3mf_package(out, threemf_parts_model(parts, colours, heading))
}

fn write_3mf_package(out: impl Write + io::Seek, model: String) -> io::Result<()> {
    let mut zip = zip::ZipWriter::new(out);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let parts = [
        ("[Content_Types].xml", CONTENT_TYPES.to_string()),
        ("_rels/.rels", RELS.to_string()),
        ("3D/3dmodel.model", model),
    ];
    for (name, text) in parts {
        zip.start_file(name, options).map_err(io::Error::other)?;
        zip.write_all(text.as_bytes())?;
    }
    zip.finish().map_err(io::Error::other)?;
    Ok(())
}

/// Binary glTF 2.0 (GLB): one mesh, one primitive and one material per colour, positions in
/// metres with y up (the print's z), normals left to the viewer (flat, as the spec says).
pub fn glb(m: &ColouredMesh, title: &str) -> Vec<u8> {
    let mut bin: Vec<u8> = Vec::new();
    let to_gltf = |p: glam::DVec3| [p.x * 1e-3, p.z * 1e-3, -p.y * 1e-3].map(|c| c as f32);
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for &p in &m.mesh.positions {
        let q = to_gltf(p);
        for i in 0..3 {
            lo[i] = lo[i].min(q[i]);
            hi[i] = hi[i].max(q[i]);
            bin.extend_from_slice(&q[i].to_le_bytes());
        }
    }
    let positions_len = bin.len();
    let mut views = vec![format!(
        "{{\"buffer\":0,\"byteOffset\":0,\"byteLength\":{positions_len},\"target\":34962}}"
    )];
    let mut accessors = vec![format!(
        "{{\"bufferView\":0,\"componentType\":5126,\"count\":{},\"type\":\"VEC3\",\
         \"min\":[{},{},{}],\"max\":[{},{},{}]}}",
        m.mesh.positions.len(),
        lo[0],
        lo[1],
        lo[2],
        hi[0],
        hi[1],
        hi[2]
    )];
    let (mut primitives, mut materials) = (Vec::new(), Vec::new());
    for (c, colour) in m.colours.iter().enumerate() {
        let start = bin.len();
        let mut count = 0;
        for (t, tri) in m.mesh.triangles.iter().enumerate() {
            if m.colour_of_triangle[t] == c {
                for v in tri {
                    bin.extend_from_slice(&v.to_le_bytes());
                }
                count += 3;
            }
        }
        if count == 0 {
            continue;
        }
        views.push(format!(
            "{{\"buffer\":0,\"byteOffset\":{start},\"byteLength\":{},\"target\":34963}}",
            bin.len() - start
        ));
        accessors.push(format!(
            "{{\"bufferView\":{},\"componentType\":5125,\"count\":{count},\"type\":\"SCALAR\"}}",
            views.len() - 1
        ));
        let linear = colour.linear().map(|s| s.powf(2.2));
        materials.push(format!(
            "{{\"name\":\"{}\",\"pbrMetallicRoughness\":{{\"baseColorFactor\":[{:.4},{:.4},{:.4},1],\
             \"metallicFactor\":0,\"roughnessFactor\":0.6}}}}",
            material_name(colour), linear[0], linear[1], linear[2]
        ));
        primitives.push(format!(
            "{{\"attributes\":{{\"POSITION\":0}},\"indices\":{},\"material\":{}}}",
            accessors.len() - 1,
            materials.len() - 1
        ));
    }
    let json = format!(
        "{{\"asset\":{{\"version\":\"2.0\",\"generator\":\"regmap\"}},\"scene\":0,\
         \"scenes\":[{{\"nodes\":[0]}}],\"nodes\":[{{\"mesh\":0,\"name\":{}}}],\
         \"meshes\":[{{\"primitives\":[{}]}}],\"materials\":[{}],\"accessors\":[{}],\
         \"bufferViews\":[{}],\"buffers\":[{{\"byteLength\":{}}}]}}",
        serde_json::Value::String(title.to_string()),
        primitives.join(","),
        materials.join(","),
        accessors.join(","),
        views.join(","),
        bin.len()
    );
    let mut json = json.into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paint_codes_match_the_slicers_encoding() {
        let codes: Vec<String> = (1..=6).map(paint_code).collect();
        assert_eq!(codes, ["4", "8", "0C", "1C", "2C", "3C"]);
        assert_eq!(paint_code(16), "DC");
        for k in 1..=16 {
            assert_eq!(extruder_of_paint_code(&paint_code(k)), Some(k));
        }
        assert_eq!(extruder_of_paint_code("C"), None);
        assert_eq!(extruder_of_paint_code(""), None);
    }
}
