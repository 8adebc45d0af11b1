//! The one OBJ writer: the statements regmap writes (`mtllib`, `v`, `g` with `usemtl`, `f`, `l`),
//! each spelled in one place. What goes into a file — a space model's faces and edge polylines
//! (`verify::obj`), a print's colour groups (`fabricate::export`) — is its caller's; the syntax is
//! this module's.

use std::fmt::Write as _;

/// OBJ text being written, statement by statement. Indices passed in count from 0; OBJ counts
/// from 1, and the writer adds the one.
#[derive(Debug, Default)]
pub struct ObjWriter {
    text: String,
}

impl ObjWriter {
    /// An empty file.
    pub fn new() -> Self {
        Self::default()
    }

    /// A `#` comment line.
    pub fn comment(&mut self, text: &str) {
        let _ = writeln!(self.text, "# {text}");
    }

    /// The `mtllib` statement naming the material file.
    pub fn mtllib(&mut self, file: &str) {
        let _ = writeln!(self.text, "mtllib {file}");
    }

    /// A vertex with `decimals` digits after the point in each coordinate.
    pub fn vertex(&mut self, [x, y, z]: [f64; 3], decimals: usize) {
        let _ = writeln!(self.text, "v {x:.decimals$} {y:.decimals$} {z:.decimals$}");
    }

    /// A vertex in the shortest decimals that read back as the same `f64`s (for coordinates
    /// that must survive the file exactly, such as a certified polyhedron's).
    pub fn exact_vertex(&mut self, [x, y, z]: [f64; 3]) {
        let _ = writeln!(self.text, "v {x} {y} {z}");
    }

    /// A group, and the material its faces take when there is one.
    pub fn group(&mut self, name: &str, material: Option<&str>) {
        let _ = writeln!(self.text, "g {name}");
        if let Some(material) = material {
            let _ = writeln!(self.text, "usemtl {material}");
        }
    }

    /// A triangle of vertex indices.
    pub fn triangle(&mut self, [a, b, c]: [u32; 3]) {
        let _ = writeln!(self.text, "f {} {} {}", a + 1, b + 1, c + 1);
    }

    /// A polyline through vertex indices.
    pub fn polyline(&mut self, vertices: &[u32]) {
        let ids: Vec<String> = vertices.iter().map(|v| (v + 1).to_string()).collect();
        let _ = writeln!(self.text, "l {}", ids.join(" "));
    }

    /// The text written.
    pub fn finish(self) -> String {
        self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statements_count_vertices_from_one_and_round_as_asked() {
        let mut obj = ObjWriter::new();
        obj.mtllib("m.mtl");
        obj.vertex([0.5, -1.0, 2.0 / 3.0], 3);
        obj.exact_vertex([0.1, 2.0, -0.25]);
        obj.group("face_0", Some("red"));
        obj.triangle([0, 1, 2]);
        obj.group("edge_0", None);
        obj.polyline(&[2, 0]);
        assert_eq!(
            obj.finish(),
            "mtllib m.mtl\nv 0.500 -1.000 0.667\nv 0.1 2 -0.25\ng face_0\nusemtl red\nf 1 2 3\ng edge_0\nl 3 1\n"
        );
    }
}
