//! Proof from a file alone that a decorated surface carries a given map (docs/design.md §9).
//!
//! Input: a closed triangle mesh and the map's edges as polylines of mesh vertices. Faces are
//! rebuilt by cutting the surface along the polylines, vertices are the polylines' ends, and a flag
//! is (edge, end, side). The three involutions — a: other end, b: next edge around the vertex in
//! the same face corner, c: other side — must satisfy every relator of the map, in one orbit of
//! 2 × order flags. Face labels in the file are not trusted; they are only compared at the end.

pub mod chiral;
pub mod obj;
pub mod reference;
pub mod topology;

use crate::group::Word;
use serde::Serialize;
use topology::{FanError, Fans};

/// The combinatorial content of a decorated surface file.
#[derive(Clone, Debug, Default)]
pub struct SurfaceCells {
    /// The number of mesh vertices.
    pub vertex_count: usize,
    /// The mesh triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// The file's face label of each triangle, if it has them.
    pub triangle_face: Vec<Option<u32>>,
    /// Map edges as polylines of mesh vertices, from map vertex to map vertex.
    pub edges: Vec<Vec<u32>>,
}

/// What the map should be: its relators and its counts.
#[derive(Clone, Debug)]
pub struct ExpectedMap {
    /// The map's relators: over a, b, c for a reflexible map, over its rotations for a chiral one.
    pub relators: Relators,
    /// |G|, the number of flags.
    pub flags: usize,
    /// V, the number of map vertices.
    pub vertices: usize,
    /// E, the number of map edges.
    pub edges: usize,
    /// F, the number of map faces.
    pub faces: usize,
}

/// The relators a rebuilt map must satisfy.
#[derive(Clone, Debug)]
pub enum Relators {
    /// A reflexible map's relators over a, b, c, each to act trivially on every rebuilt flag.
    Flags(Vec<Word>),
    /// A chiral map's relators over its rotations x = ca, y = ab and y⁻¹ = ba (the columns of
    /// [`crate::chiral`]), each to act trivially at every flag of one orientation class: the
    /// flags whose triangle N, O, M turns counter-clockwise for the named map, the others for its
    /// mirror image.
    Rotations {
        /// The relators over the columns x, y, y⁻¹.
        relators: Vec<Word>,
        /// The map's name.
        name: String,
        /// Its mirror image's name.
        mirror: String,
    },
}

impl ExpectedMap {
    /// What a chiral map's rotation group says it is.
    pub fn of_chiral(
        map: &crate::chiral::ChiralMap,
    ) -> Result<ExpectedMap, crate::chiral::ChiralError> {
        let [faces, vertices, edges] = map.cells().map(|c| c.classes);
        let mirror = map.map.mirror_image();
        Ok(ExpectedMap {
            relators: Relators::Rotations {
                relators: crate::chiral::rotation_relators(map.map)?,
                name: map.map.name(),
                mirror: mirror.name(),
            },
            flags: 2 * map.darts(),
            vertices,
            edges,
            faces,
        })
    }

    /// What a map's own group says it is.
    pub fn of(map: &crate::regular::RegularMap) -> ExpectedMap {
        let f = map.facts();
        ExpectedMap {
            relators: Relators::Flags(map.map.relators()),
            flags: f.flags,
            vertices: f.vertices,
            edges: f.edges,
            faces: f.faces,
        }
    }
}

/// The outcome: the counts rebuilt from the file and every check, each with its own verdict.
#[derive(Clone, Debug, Serialize)]
pub struct Verification {
    /// Map vertices found: the distinct ends of the edge polylines.
    pub vertices: usize,
    /// Map edges: the polylines in the file.
    pub edges: usize,
    /// Map faces cut out of the mesh by the edges.
    pub faces: usize,
    /// Flags rebuilt: four per edge (two ends, two sides).
    pub flags: usize,
    /// Whether every face cut out is a disk (χ = 1).
    pub faces_are_disks: bool,
    /// Whether every relator acts trivially on every flag.
    pub relators_hold: bool,
    /// Whether the three involutions act transitively on the flags.
    pub one_orbit: bool,
    /// Whether the file's face labels agree with the faces cut out (`None`: the file has none).
    pub labels_agree: Option<bool>,
    /// For a chiral map: which hand the file carries, and whether it is chiral.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chiral: Option<chiral::ChiralProof>,
    /// Every check that failed, in words; empty for a proof.
    pub problems: Vec<String>,
}

impl Verification {
    /// Whether the file proves itself the map: no check failed.
    pub fn is_proof(&self) -> bool {
        self.problems.is_empty()
    }
}

/// A flag: (edge, end 0 or 1, side 0 = left of the edge's direction or 1 = right).
type FlagIndex = usize;

fn flag(edge: usize, end: usize, side: usize) -> FlagIndex {
    4 * edge + 2 * end + side
}

/// Rebuilds the map from the cells and checks it against the expected one.
pub fn verify(cells: &SurfaceCells, expected: &ExpectedMap) -> Verification {
    let mut problems = Vec::new();
    if let Some(j) = cells.edges.iter().position(|p| p.len() < 2) {
        return failed(cells, format!("edge {j} has fewer than two mesh vertices"));
    }
    let fans = match Fans::new(cells.vertex_count, &cells.triangles, &cells.edges)
        .and_then(|f| f.check_ends().map(|()| f))
    {
        Ok(f) => f,
        Err(e) => return failed(cells, fan_problem(e)),
    };
    let involutions = match involutions(cells, &fans) {
        Ok(inv) => inv,
        Err(message) => return failed(cells, message),
    };
    let map_vertices = {
        let mut ends: Vec<u32> = cells
            .edges
            .iter()
            .flat_map(|p| [p[0], p[p.len() - 1]])
            .collect();
        ends.sort_unstable();
        ends.dedup();
        ends.len()
    };
    let faces = fans.cut_faces();
    let faces_are_disks = faces.euler_characteristics.iter().all(|&chi| chi == 1);
    if !faces_are_disks {
        let bad = faces
            .euler_characteristics
            .iter()
            .filter(|&&c| c != 1)
            .count();
        problems.push(format!(
            "{bad} faces are not disks (Euler characteristic ≠ 1)"
        ));
    }
    let flags = 4 * cells.edges.len();
    let (relators_hold, chiral) = match &expected.relators {
        Relators::Flags(relators) => {
            let hold = relators.iter().all(|r| {
                (0..flags).all(|f| r.0.iter().fold(f, |x, &s| involutions[s as usize][x]) == f)
            });
            (hold, None)
        }
        Relators::Rotations {
            relators,
            name,
            mirror,
        } => match chiral::prove(&involutions, relators, name, mirror) {
            Ok(proof) => {
                if !proof.chiral {
                    problems.push(format!(
                        "the rebuilt map has an orientation-reversing automorphism: it is not \
                         the chiral map {name}"
                    ));
                }
                (true, Some(proof))
            }
            Err(e) => {
                problems.push(e.to_string());
                (false, None)
            }
        },
    };
    if !relators_hold && chiral.is_none() && matches!(expected.relators, Relators::Flags(_)) {
        problems.push("a relator of the map does not act trivially on the flags".to_string());
    }
    let one_orbit = orbit_size(&involutions) == flags;
    if !one_orbit {
        problems.push("the flags fall into more than one orbit".to_string());
    }
    for (what, found, wanted) in [
        ("flags", flags, expected.flags),
        ("vertices", map_vertices, expected.vertices),
        ("edges", cells.edges.len(), expected.edges),
        ("faces", faces.count, expected.faces),
    ] {
        if found != wanted {
            problems.push(format!("{found} {what}, the map has {wanted}"));
        }
    }
    let labels_agree = faces.labels_agree(&cells.triangle_face);
    if labels_agree == Some(false) {
        problems.push("the file's face labels disagree with the faces cut out by the edges".into());
    }
    Verification {
        vertices: map_vertices,
        edges: cells.edges.len(),
        faces: faces.count,
        flags,
        faces_are_disks,
        relators_hold,
        one_orbit,
        labels_agree,
        chiral,
        problems,
    }
}

/// [`verify`] for a surface in space: a chiral map's hand is read with the outward normal (the
/// winding turned if the mesh encloses negative volume), and must be the named map's. `declared`
/// is the hand the file names (see [`obj::HAND`]), which must be the one proved.
pub fn verify_in_space(
    positions: &[[f64; 3]],
    cells: &SurfaceCells,
    declared: Option<&str>,
    expected: &ExpectedMap,
) -> Verification {
    let mut v = verify(cells, expected);
    let Relators::Rotations { name, mirror, .. } = &expected.relators else {
        return v;
    };
    let Some(proof) = &mut v.chiral else {
        return v;
    };
    if chiral::enclosed_volume(positions, &cells.triangles) < 0.0 {
        proof.as_named = !proof.as_named;
    }
    proof.carries = if proof.as_named { name } else { mirror }.clone();
    if !proof.as_named {
        v.problems.push(format!(
            "the file carries {mirror}, the mirror image of {name}"
        ));
    }
    if let Some(hand) = declared
        && hand != proof.carries
    {
        v.problems.push(format!(
            "the file says it carries {hand}, but it carries {}",
            proof.carries
        ));
    }
    v
}

fn fan_problem(e: FanError) -> String {
    e.to_string()
}

fn failed(cells: &SurfaceCells, problem: String) -> Verification {
    Verification {
        vertices: 0,
        edges: cells.edges.len(),
        faces: 0,
        flags: 4 * cells.edges.len(),
        faces_are_disks: false,
        relators_hold: false,
        one_orbit: false,
        labels_agree: None,
        chiral: None,
        problems: vec![problem],
    }
}

/// The permutations a, b, c of the flags.
pub(crate) fn involutions(cells: &SurfaceCells, fans: &Fans) -> Result<[Vec<usize>; 3], String> {
    let n = 4 * cells.edges.len();
    let mut a = vec![0; n];
    let mut b = vec![0; n];
    let mut c = vec![0; n];
    for j in 0..cells.edges.len() {
        for end in 0..2 {
            for side in 0..2 {
                a[flag(j, end, side)] = flag(j, 1 - end, side);
                c[flag(j, end, side)] = flag(j, end, 1 - side);
            }
        }
    }
    // b: around the map vertex at this end, to the next edge end bounding the same sector.
    for (j, polyline) in cells.edges.iter().enumerate() {
        for end in 0..2 {
            let (v, w) = if end == 0 {
                (polyline[0], polyline[1])
            } else {
                (polyline[polyline.len() - 1], polyline[polyline.len() - 2])
            };
            for side in 0..2 {
                // Sides are named along the edge's direction; at end 1 the outgoing segment
                // runs against it, so left and right swap.
                let left_of_outgoing = (side == 0) == (end == 0);
                let (k, k_end, k_left_of_outgoing) = fans
                    .neighbour_end(v, w, left_of_outgoing)
                    .ok_or_else(|| format!("edge {j} leaves vertex {v} along no mesh edge"))?;
                let k_side = if k_left_of_outgoing == (k_end == 0) {
                    0
                } else {
                    1
                };
                b[flag(j, end, side)] = flag(k, k_end, k_side);
            }
        }
    }
    Ok([a, b, c])
}

fn orbit_size(involutions: &[Vec<usize>; 3]) -> usize {
    let n = involutions[0].len();
    if n == 0 {
        return 0;
    }
    let mut seen = vec![false; n];
    let mut stack = vec![0];
    seen[0] = true;
    let mut count = 1;
    while let Some(x) = stack.pop() {
        for inv in involutions {
            let y = inv[x];
            if !seen[y] {
                seen[y] = true;
                count += 1;
                stack.push(y);
            }
        }
    }
    count
}

#[cfg(test)]
mod tests;
