//! The gallery: every model of a catalogue run on one static web site that opens from its folder
//! (file://, no server, no network). Pure functions from collected model records to the HTML, CSS
//! and JavaScript of the site; gathering the records and writing the files is the CLI's work.
//!
//! The 3D view is a small WebGL viewer written here (`viewer.js`). Chromium refuses fetch() of a
//! local file under file://, so each model's GLB travels base64-encoded inside a `.js` file that
//! the page loads with `<script src>`, which file:// allows.

use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The shared files of every site: name and contents.
pub const ASSETS: [(&str, &str); 4] = [
    ("gallery.css", include_str!("gallery.css")),
    ("capture.js", include_str!("capture.js")),
    ("index.js", include_str!("index.js")),
    ("viewer.js", include_str!("viewer.js")),
];

/// One realized map: the numbers of its group and space model, and its print when built.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ModelRecord {
    /// The map's name, such as `R3.1` (a trailing `'` for a dual).
    pub name: String,
    /// The genus of the map's surface.
    pub genus: i64,
    /// Sides of each face.
    pub p: u32,
    /// Faces at each vertex.
    pub q: u32,
    /// V, the number of map vertices.
    pub vertices: usize,
    /// E, the number of map edges.
    pub edges: usize,
    /// F, the number of map faces.
    pub faces: usize,
    /// |G|: flags.
    pub flags: usize,
    /// The Petrie length: the order of abc.
    pub petrie: u32,
    /// The surface the space model lies on: a target id, or the sphere / torus of the map itself.
    pub target: String,
    /// |H| and the signature of H on the target, when known.
    pub h_order: Option<usize>,
    /// The signature (0; m₁ … m_n) of H on the target, when known.
    pub signature: Option<String>,
    /// File name (inside the model's folder) of the GLB shown in the 3D view.
    pub glb: Option<String>,
    /// The print `regmap build` reported, when one was built.
    pub print: Option<PrintRecord>,
    /// Why a piece is missing (no print built yet, no plane model), shown on the page.
    pub notes: Vec<String>,
}

/// A print as `regmap build` reported it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PrintRecord {
    /// The name of the printer profile the print was built with.
    pub profile: String,
    /// The print style: shell, solid, wire or painted.
    pub style: String,
    /// Whether every check of the report passed.
    pub passed: bool,
    /// Colours of the face tiles.
    pub colours: usize,
    /// mm³ of the union.
    pub volume: f64,
    /// Bounding box of the union, mm.
    pub size: [f64; 3],
    /// The watertightness table: each body, then the union.
    pub bodies: Vec<BodyRow>,
}

/// One row of the watertightness table (read from a body of `report.json`, whose fields it
/// shares; the thinnest wall is filled in by the reader from `wall.min`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct BodyRow {
    /// The body's name, such as `frame` or `union`.
    pub name: String,
    /// The body's colour as hex, or "per triangle" for the union.
    pub colour: String,
    /// Triangles in the body's mesh.
    pub triangles: u64,
    /// Every edge in exactly two triangles.
    pub watertight: bool,
    /// Watertight, and every vertex link one cycle.
    pub two_manifold: bool,
    /// Every edge run once in each direction.
    pub oriented: bool,
    /// The genus of each component, sorted (−1 for a component that is not closed).
    pub genus_measured: Vec<i64>,
    /// The genus each component should have, sorted.
    pub genus_expected: Vec<i64>,
    /// Triangle pairs that cross or touch (pairs sharing a vertex skipped).
    pub self_intersections: u64,
    /// The thinnest wall by inward rays, mm (absent where none was measured).
    #[serde(default)]
    pub min_wall: Option<f64>,
    /// The body's volume from its mesh, mm³.
    pub volume: f64,
}

/// A file of the model, linked from its page.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FileLink {
    /// The file name, inside the model's folder.
    pub name: String,
    /// The file's size in bytes.
    pub bytes: u64,
}

/// A map that was tried and not realized, with the reason the search (or build) gave.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Unrealized {
    /// The map's name.
    pub name: String,
    /// The genus of the map's surface.
    pub genus: i64,
    /// Sides of each face.
    pub p: u32,
    /// Faces at each vertex.
    pub q: u32,
    /// Why no model (or no print) was made, as the search or build reported it.
    pub reason: String,
}

/// The folder name of a model: the map name with a dual's `'` spelled `-dual`, and nothing a URL
/// or a file system would read specially.
pub fn slug(name: &str) -> String {
    name.replace('\'', "-dual")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Text made safe for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 with padding (RFC 4648), for embedding a GLB in a script.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The script that hands a model's GLB to the viewer: `window.regmapGlb = "<base64>"`.
pub fn glb_script(glb: &[u8]) -> String {
    format!(
        "// The model's GLB, base64: pages opened from file:// may not fetch() it.\n\
         window.regmapGlb = \"{}\";\n",
        base64(glb)
    )
}

fn page_head(title: &str, root: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<link rel=\"icon\" href=\"data:,\">\n\
         <link rel=\"stylesheet\" href=\"{root}gallery.css\">\n\
         <script src=\"{root}capture.js\"></script>\n</head>\n",
        escape(title)
    )
}

fn pq(p: u32, q: u32) -> String {
    format!("{{{p},{q}}}")
}

fn size_text(size: [f64; 3]) -> String {
    format!("{:.0} × {:.0} × {:.0} mm", size[0], size[1], size[2])
}

fn volume_text(mm3: f64) -> String {
    format!("{:.1} cm³", mm3 / 1000.0)
}

fn bytes_text(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 20 => format!("{:.1} MiB", b as f64 / (1 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.0} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}

/// H and its signature in one cell: `|H| = 24, (0; 2, 2, 2, 3)`.
fn h_text(m: &ModelRecord) -> String {
    match (&m.h_order, &m.signature) {
        (Some(h), Some(s)) => format!("|H| = {h}, {s}"),
        (Some(h), None) => format!("|H| = {h}"),
        (None, Some(s)) => s.clone(),
        (None, None) => "–".to_string(),
    }
}

/// The index: a filterable, sortable table of every model, then the maps not realized.
pub fn index_html(models: &[ModelRecord], unrealized: &[Unrealized]) -> String {
    let mut s = page_head("regmap gallery", "");
    let realized = models.len();
    let _ = write!(
        s,
        "<body>\n<h1>regmap gallery</h1>\n<p>{realized} realized maps, {} tried and not realized. \
         Click a column heading to sort; the fields below narrow the list.</p>\n\
         <form id=\"filters\" onsubmit=\"return false\">\n\
         <label>Search <input id=\"filter\" type=\"search\" placeholder=\"name, type or target\"></label>\n\
         <label>Genus <select id=\"filter-genus\"><option value=\"\">all</option></select></label>\n\
         <label>Type <select id=\"filter-type\"><option value=\"\">all</option></select></label>\n\
         <label>Colours <select id=\"filter-colours\"><option value=\"\">all</option></select></label>\n\
         <label>Target <select id=\"filter-target\"><option value=\"\">all</option></select></label>\n\
         <span id=\"shown\"></span>\n</form>\n",
        unrealized.len()
    );
    s.push_str(
        "<table id=\"models\" class=\"sortable\">\n<thead><tr>\
         <th>preview</th><th data-key=\"name\">map</th><th data-key=\"genus\" data-numeric>genus</th>\
         <th data-key=\"type\">type</th><th data-key=\"v\" data-numeric>V</th>\
         <th data-key=\"e\" data-numeric>E</th><th data-key=\"f\" data-numeric>F</th>\
         <th data-key=\"order\" data-numeric>|G|</th><th data-key=\"petrie\" data-numeric>Petrie</th>\
         <th data-key=\"target\">target</th><th>H, signature</th>\
         <th data-key=\"colours\" data-numeric>colours</th>\
         <th data-key=\"volume\" data-numeric>volume</th><th>size</th><th>checks</th>\
         </tr></thead>\n<tbody>\n",
    );
    for m in models {
        model_row(&mut s, m);
    }
    s.push_str("</tbody>\n</table>\n");
    unrealized_section(&mut s, unrealized);
    s.push_str("<script src=\"index.js\"></script>\n</body>\n</html>\n");
    s
}

/// One row of the models table: its data- attributes for sorting and filtering, then its cells.
fn model_row(s: &mut String, m: &ModelRecord) {
    let page = format!("models/{}/index.html", slug(&m.name));
    let type_ = pq(m.p, m.q);
    let colours = m.print.as_ref().map(|p| p.colours);
    let _ = write!(
        s,
        "<tr data-name=\"{name}\" data-genus=\"{genus}\" data-type=\"{type_}\" data-v=\"{v}\" \
         data-e=\"{e}\" data-f=\"{f}\" data-order=\"{order}\" data-petrie=\"{petrie}\" \
         data-target=\"{target}\" data-colours=\"{colours}\" data-volume=\"{volume}\">",
        name = escape(&m.name),
        genus = m.genus,
        v = m.vertices,
        e = m.edges,
        f = m.faces,
        order = m.flags,
        petrie = m.petrie,
        target = escape(&m.target),
        colours = colours.map_or(String::new(), |c| c.to_string()),
        volume = m
            .print
            .as_ref()
            .map_or(String::new(), |p| format!("{:.3}", p.volume)),
    );
    let thumbnail = thumbnail(m, &page);
    let (volume, size, checks) = match &m.print {
        Some(p) => (
            volume_text(p.volume),
            size_text(p.size),
            if p.passed {
                "<span class=\"pass\">pass</span>"
            } else {
                "<span class=\"fail\">fail</span>"
            },
        ),
        None => ("–".to_string(), "–".to_string(), "–"),
    };
    let _ = writeln!(
        s,
        "<td>{thumbnail}</td><td><a href=\"{page}\">{}</a></td><td>{}</td><td>{type_}</td>\
         <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
         <td>{}</td><td>{volume}</td><td>{size}</td><td>{checks}</td></tr>",
        escape(&m.name),
        m.genus,
        m.vertices,
        m.edges,
        m.faces,
        m.flags,
        m.petrie,
        escape(&m.target),
        escape(&h_text(m)),
        colours.map_or("–".to_string(), |c| c.to_string()),
    );
}

/// The print preview linked to the model's page, or a note that the model has no print.
fn thumbnail(m: &ModelRecord, page: &str) -> String {
    match &m.print {
        Some(_) => format!(
            "<a href=\"{page}\"><img class=\"thumb\" src=\"models/{}/files/preview.png\" \
             alt=\"print preview of {}\"></a>",
            slug(&m.name),
            escape(&m.name)
        ),
        None => "<span class=\"none\">no print</span>".to_string(),
    }
}

/// The heading and table of the maps tried and not realized, with the reason for each.
fn unrealized_section(s: &mut String, unrealized: &[Unrealized]) {
    let _ = writeln!(
        s,
        "<h2 id=\"unrealized-heading\">Tried and not realized ({})</h2>",
        unrealized.len()
    );
    if unrealized.is_empty() {
        s.push_str("<p>None.</p>\n");
    } else {
        s.push_str(
            "<table id=\"unrealized\" class=\"sortable\">\n<thead><tr><th data-key=\"name\">map</th>\
             <th data-key=\"genus\" data-numeric>genus</th><th data-key=\"type\">type</th>\
             <th>reason</th></tr></thead>\n<tbody>\n",
        );
        for u in unrealized {
            let _ = writeln!(
                s,
                "<tr data-name=\"{name}\" data-genus=\"{genus}\" data-type=\"{type_}\"><td>{name}</td>\
                 <td>{genus}</td><td>{type_}</td><td class=\"reason\">{reason}</td></tr>",
                name = escape(&u.name),
                genus = u.genus,
                type_ = pq(u.p, u.q),
                reason = escape(&u.reason)
            );
        }
        s.push_str("</tbody>\n</table>\n");
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "<strong>no</strong>" }
}

fn genus_list(g: &[i64]) -> String {
    let parts: Vec<String> = g.iter().map(i64::to_string).collect();
    parts.join(", ")
}

/// The watertightness report as a table.
fn checks_table(print: &PrintRecord) -> String {
    let mut s = String::from(
        "<table id=\"checks\">\n<thead><tr><th>body</th><th>colour</th><th>triangles</th>\
         <th>watertight</th><th>2-manifold</th><th>oriented</th><th>genus (expected)</th>\
         <th>self-intersections</th><th>min wall</th><th>volume</th></tr></thead>\n<tbody>\n",
    );
    for b in &print.bodies {
        let swatch = if b.colour.starts_with('#') {
            format!(
                "<span class=\"swatch\" style=\"background:{}\"></span>",
                escape(&b.colour)
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{swatch}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{} ({})</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&b.name),
            escape(&b.colour),
            b.triangles,
            yes_no(b.watertight),
            yes_no(b.two_manifold),
            yes_no(b.oriented),
            genus_list(&b.genus_measured),
            genus_list(&b.genus_expected),
            b.self_intersections,
            b.min_wall.map_or("–".to_string(), |w| format!("{w:.2} mm")),
            volume_text(b.volume),
        );
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// The page of one model, written to `models/<slug>/index.html`: numbers, plane model, 3D view,
/// print preview, watertightness table and links to its files (under `files/`).
pub fn model_html(m: &ModelRecord, files: &[FileLink], has_plane: bool) -> String {
    let type_ = pq(m.p, m.q);
    let mut s = page_head(&format!("{} {type_} — regmap gallery", m.name), "../../");
    numbers_list(&mut s, m, &type_);
    for n in &m.notes {
        let _ = writeln!(s, "<p class=\"note\">{}</p>", escape(n));
    }
    views(&mut s, m, has_plane);
    if let Some(p) = &m.print {
        s.push_str("<h2>Watertightness</h2>\n");
        s.push_str(&checks_table(p));
    }
    files_list(&mut s, files);
    if m.glb.is_some() {
        s.push_str(
            "<script src=\"model.glb.js\"></script>\n<script src=\"../../viewer.js\"></script>\n\
             <script>regmapView(document.getElementById('view'), window.regmapGlb);</script>\n",
        );
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// The page's back link and heading, and the list of its numbers.
fn numbers_list(s: &mut String, m: &ModelRecord, type_: &str) {
    let _ = write!(
        s,
        "<body>\n<p><a href=\"../../index.html\">← all models</a></p>\n\
         <h1>{} {type_}, genus {}</h1>\n<dl class=\"numbers\">\n\
         <dt>V</dt><dd>{}</dd><dt>E</dt><dd>{}</dd><dt>F</dt><dd>{}</dd>\
         <dt>|G|</dt><dd>{}</dd><dt>Petrie length</dt><dd>{}</dd>\n\
         <dt>target</dt><dd>{}</dd><dt>H, signature</dt><dd>{}</dd>\n",
        escape(&m.name),
        m.genus,
        m.vertices,
        m.edges,
        m.faces,
        m.flags,
        m.petrie,
        escape(&m.target),
        escape(&h_text(m)),
    );
    if let Some(p) = &m.print {
        let _ = writeln!(
            s,
            "<dt>print</dt><dd>{} ({}, {} style), {} colours</dd><dt>volume</dt><dd>{}</dd>\
             <dt>size</dt><dd>{}</dd>",
            if p.passed {
                "<span class=\"pass\">checks pass</span>"
            } else {
                "<span class=\"fail\">checks fail</span>"
            },
            escape(&p.profile),
            escape(&p.style),
            p.colours,
            volume_text(p.volume),
            size_text(p.size)
        );
    }
    s.push_str("</dl>\n");
}

/// The figures: plane model, 3D view and print preview, as far as the model has them.
fn views(s: &mut String, m: &ModelRecord, has_plane: bool) {
    s.push_str("<div class=\"views\">\n");
    if has_plane {
        let _ = writeln!(
            s,
            "<figure><img id=\"plane\" src=\"plane.svg\" alt=\"plane model of {}\">\
             <figcaption>Plane model: one triangle per flag.</figcaption></figure>",
            escape(&m.name)
        );
    }
    if m.glb.is_some() {
        s.push_str(
            "<figure><canvas id=\"view\" width=\"640\" height=\"480\"></canvas>\
             <figcaption>Space model: drag to rotate, wheel to zoom.</figcaption></figure>\n",
        );
    }
    if m.print.is_some() {
        let _ = writeln!(
            s,
            "<figure><img id=\"preview\" src=\"files/preview.png\" alt=\"print preview of {}\">\
             <figcaption>Print preview.</figcaption></figure>",
            escape(&m.name)
        );
    }
    s.push_str("</div>\n");
}

/// The links to the model's files, with their sizes.
fn files_list(s: &mut String, files: &[FileLink]) {
    s.push_str("<h2>Files</h2>\n<ul id=\"files\">\n");
    for f in files {
        let _ = writeln!(
            s,
            "<li><a href=\"files/{name}\">{name}</a> ({})</li>",
            bytes_text(f.bytes),
            name = escape(&f.name)
        );
    }
    s.push_str("</ul>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> ModelRecord {
        ModelRecord {
            name: "cube".into(),
            genus: 0,
            p: 4,
            q: 3,
            vertices: 8,
            edges: 12,
            faces: 6,
            flags: 48,
            petrie: 6,
            target: "sphere".into(),
            h_order: Some(24),
            signature: Some("(0; 2, 3, 4)".into()),
            glb: Some("model.glb".into()),
            print: Some(PrintRecord {
                profile: "preview".into(),
                style: "shell".into(),
                passed: true,
                colours: 3,
                volume: 11348.9,
                size: [50.0, 50.0, 50.0],
                bodies: vec![BodyRow {
                    name: "tiles_red".into(),
                    colour: "#d62728".into(),
                    triangles: 100,
                    watertight: true,
                    two_manifold: true,
                    oriented: true,
                    genus_measured: vec![0, 0],
                    genus_expected: vec![0, 0],
                    self_intersections: 0,
                    min_wall: Some(1.5),
                    volume: 900.0,
                }],
            }),
            notes: vec![],
        }
    }

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded, "{plain:?}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    #[test]
    fn slugs_spell_duals_and_keep_names_readable() {
        assert_eq!(slug("R3.1'"), "R3.1-dual");
        assert_eq!(slug("T44-3-0"), "T44-3-0");
        assert_eq!(slug("a/b c"), "a_b_c");
    }

    #[test]
    fn index_rows_carry_the_filter_keys_and_link_the_page_and_thumbnail() {
        let failure = Unrealized {
            name: "R2.1<x>".into(),
            genus: 2,
            p: 3,
            q: 8,
            reason: "no target matched".into(),
        };
        let html = index_html(&[cube()], &[failure]);
        assert!(html.contains("data-genus=\"0\""));
        assert!(html.contains("data-type=\"{4,3}\""));
        assert!(html.contains("data-colours=\"3\""));
        assert!(html.contains("src=\"models/cube/files/preview.png\""));
        assert!(html.contains("href=\"models/cube/index.html\""));
        assert!(html.contains("R2.1&lt;x&gt;"), "names are escaped");
        assert!(html.contains("no target matched"));
        assert!(html.contains("|H| = 24, (0; 2, 3, 4)"));
    }

    #[test]
    fn model_page_links_every_file_and_starts_the_viewer() {
        let files = [
            FileLink {
                name: "model.3mf".into(),
                bytes: 2048,
            },
            FileLink {
                name: "model_red.stl".into(),
                bytes: 10,
            },
        ];
        let html = model_html(&cube(), &files, true);
        assert!(html.contains("href=\"files/model.3mf\""));
        assert!(html.contains("href=\"files/model_red.stl\""));
        assert!(html.contains("<canvas id=\"view\""));
        assert!(html.contains("src=\"model.glb.js\""));
        assert!(html.contains("src=\"plane.svg\""));
        assert!(html.contains("<table id=\"checks\">"));
        let mut bare = cube();
        bare.print = None;
        bare.glb = None;
        let html = model_html(&bare, &[], false);
        assert!(!html.contains("<canvas"));
        assert!(!html.contains("preview.png"));
    }
}
