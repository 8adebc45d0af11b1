//! The space-model file: OBJ with triangles grouped `g face_<i>` (with `usemtl` of the face's
//! colour) and every map edge one `l` polyline grouped `g edge_<j>`. Reading and writing it here
//! keeps the format in one place.

use super::SurfaceCells;
use crate::mesh::obj::ObjWriter;
use thiserror::Error;

/// A line of an OBJ file that could not be read.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("{file}:{line}: {message}")]
pub struct ObjError {
    /// The file's name, as given.
    pub file: String,
    /// The line number, from 1.
    pub line: usize,
    /// What is wrong with the line.
    pub message: String,
}

/// A parsed file: vertex positions and the cells.
#[derive(Clone, Debug, Default)]
pub struct ObjSurface {
    /// The vertex positions of the `v` lines.
    pub positions: Vec<[f64; 3]>,
    /// The triangles, their face labels and the edge polylines.
    pub cells: SurfaceCells,
    /// The chiral map the file says it carries (its [`HAND`] line), if it says one.
    pub hand: Option<String>,
}

/// The comment that names the hand of a chiral map's model, `# hand C7.1` (or `C7.1~` for the
/// mirror image): the map it carries with the surface oriented by its outward normal.
pub const HAND: &str = "# hand ";

/// The line stating which hand of a chiral map a file carries.
pub fn hand_line(name: &str) -> String {
    format!("{HAND}{name}\n")
}

/// Reads the OBJ text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<ObjSurface, ObjError> {
    let mut out = ObjSurface::default();
    let mut face: Option<u32> = None;
    for (index, raw) in text.lines().enumerate() {
        let err = |message: String| ObjError {
            file: file.to_string(),
            line: index + 1,
            message,
        };
        if let Some(hand) = raw.strip_prefix(HAND) {
            out.hand = Some(hand.trim().to_string());
            continue;
        }
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let rest: Vec<&str> = words.collect();
        match keyword {
            "v" => {
                if rest.len() < 3 {
                    return Err(err(format!("a vertex needs x y z, found {line:?}")));
                }
                let mut p = [0.0; 3];
                for (k, w) in rest[..3].iter().enumerate() {
                    p[k] = w
                        .parse()
                        .map_err(|_| err(format!("vertex coordinate {w:?} is not a number")))?;
                }
                out.positions.push(p);
            }
            "g" | "o" => {
                let name = rest.first().copied().unwrap_or("");
                face = match name.strip_prefix("face_") {
                    Some(i) => Some(
                        i.parse()
                            .map_err(|_| err(format!("group {name:?}: expected face_<number>")))?,
                    ),
                    None => None,
                };
            }
            "f" => {
                let ids = vertex_indices(&rest, out.positions.len()).map_err(err)?;
                if ids.len() < 3 {
                    return Err(err(format!("a face needs 3 vertices, found {}", ids.len())));
                }
                for k in 1..ids.len() - 1 {
                    out.cells.triangles.push([ids[0], ids[k], ids[k + 1]]);
                    out.cells.triangle_face.push(face);
                }
            }
            "l" => {
                let ids = vertex_indices(&rest, out.positions.len()).map_err(err)?;
                if ids.len() < 2 {
                    return Err(err("a polyline needs at least 2 vertices".to_string()));
                }
                out.cells.edges.push(ids);
            }
            "vn" | "vt" | "s" | "usemtl" | "mtllib" => {}
            other => return Err(err(format!("unknown OBJ statement {other:?}"))),
        }
    }
    out.cells.vertex_count = out.positions.len();
    Ok(out)
}

/// The vertex references of an `f` or `l` statement.
fn vertex_indices(words: &[&str], count: usize) -> Result<Vec<u32>, String> {
    words.iter().map(|w| vertex_index(w, count)).collect()
}

/// An OBJ vertex reference (`7`, `7/2`, `7//3`, or `-1` counting back), as a 0-based index.
fn vertex_index(word: &str, count: usize) -> Result<u32, String> {
    let first = word.split('/').next().unwrap_or("");
    let i: i64 = first
        .parse()
        .map_err(|_| format!("vertex reference {word:?} is not a number"))?;
    let index = if i > 0 { i - 1 } else { count as i64 + i };
    if i == 0 || index < 0 || index >= count as i64 {
        return Err(format!(
            "vertex reference {word:?} is outside the {count} vertices defined so far"
        ));
    }
    Ok(index as u32)
}

/// Digits after the point of a model's coordinates: a model is about two units across, so
/// nine keep it exact to well below the verifier's tolerances when read back.
const MODEL_DECIMALS: usize = 9;

/// Writes the file. `material` names the material of a face (its colour), `mtllib` the MTL file.
pub fn write(
    positions: &[[f64; 3]],
    cells: &SurfaceCells,
    material: &dyn Fn(u32) -> String,
    mtllib: Option<&str>,
) -> String {
    let mut out = ObjWriter::new();
    if let Some(lib) = mtllib {
        out.mtllib(lib);
    }
    for &p in positions {
        out.vertex(p, MODEL_DECIMALS);
    }
    let mut by_face: Vec<(u32, usize)> = cells
        .triangle_face
        .iter()
        .enumerate()
        .map(|(t, f)| (f.unwrap_or(u32::MAX), t))
        .collect();
    by_face.sort_unstable();
    let mut current = None;
    for (f, t) in by_face {
        if current != Some(f) {
            current = Some(f);
            out.group(&format!("face_{f}"), Some(&material(f)));
        }
        out.triangle(cells.triangles[t]);
    }
    for (j, polyline) in cells.edges.iter().enumerate() {
        out.group(&format!("edge_{j}"), None);
        out.polyline(polyline);
    }
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_lines_are_named() {
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "m.obj").unwrap_err();
        assert_eq!(e.line, 4);
        assert!(e.to_string().starts_with("m.obj:4:"), "{e}");
        let e = parse("v 0 0\n", "m.obj").unwrap_err();
        assert_eq!(e.line, 1);
        let e = parse("v 0 0 0\nq 1\n", "m.obj").unwrap_err();
        assert!(e.message.contains("unknown OBJ statement"));
    }

    #[test]
    fn faces_groups_and_lines_round_trip() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\ng face_3\nusemtl c1\nf 1 2 3 4\ng edge_0\nl 1 2 -1\n";
        let s = parse(text, "x.obj").unwrap();
        assert_eq!(s.cells.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(s.cells.triangle_face, vec![Some(3), Some(3)]);
        assert_eq!(s.cells.edges, vec![vec![0, 1, 3]]);
        let again = parse(
            &write(&s.positions, &s.cells, &|f| format!("m{f}"), None),
            "y",
        )
        .unwrap();
        assert_eq!(again.cells.triangles, s.cells.triangles);
        assert_eq!(again.cells.edges, s.cells.edges);
        assert_eq!(again.cells.triangle_face, s.cells.triangle_face);
    }
}
