//! The input of fabrication: a closed triangle mesh decorated with a map — each triangle's map
//! face and colour, the map's edges as polylines of mesh vertices and its vertices as mesh
//! vertices (docs/design.md §10). Built here for the genus-0 and genus-1 maps whose space models are
//! the sphere and the torus themselves; the space-model stage produces the same structure.

use crate::mesh::{MeshCheck, TriMesh};
use glam::DVec3;
use serde::Serialize;
use std::collections::{BTreeSet, HashMap};
use std::f64::consts::{FRAC_PI_4, TAU};
use thiserror::Error;

/// A named sRGB colour.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Colour {
    /// The colour's name, such as `red` or `white`.
    pub name: String,
    /// The sRGB channels, 0–255.
    pub rgb: [u8; 3],
}

impl Colour {
    /// The colour as `#RRGGBB` hex.
    pub fn hex(&self) -> String {
        format!("#{:02X}{:02X}{:02X}", self.rgb[0], self.rgb[1], self.rgb[2])
    }

    /// The sRGB channels scaled to 0–1 (not gamma-linearised).
    pub fn linear(&self) -> [f64; 3] {
        self.rgb.map(|c| c as f64 / 255.0)
    }
}

/// The palette faces are painted from, in order: distinct, printable filament colours.
pub const PALETTE: [(&str, [u8; 3]); 16] = [
    ("red", [0xD6, 0x27, 0x28]),
    ("blue", [0x1F, 0x5F, 0xBF]),
    ("yellow", [0xF2, 0xC1, 0x2E]),
    ("green", [0x2C, 0xA0, 0x2C]),
    ("orange", [0xFF, 0x7F, 0x0E]),
    ("purple", [0x80, 0x4C, 0xB0]),
    ("cyan", [0x17, 0xBE, 0xCF]),
    ("magenta", [0xE3, 0x4F, 0xA8]),
    ("lime", [0xA6, 0xD8, 0x54]),
    ("brown", [0x8C, 0x56, 0x4B]),
    ("navy", [0x1A, 0x23, 0x5E]),
    ("teal", [0x00, 0x80, 0x80]),
    ("pink", [0xF7, 0xB6, 0xD2]),
    ("olive", [0x80, 0x80, 0x20]),
    ("grey", [0x80, 0x80, 0x80]),
    ("maroon", [0x80, 0x10, 0x20]),
];

/// The colour of the edge network (tubes and balls).
pub const EDGE_COLOUR: (&str, [u8; 3]) = ("white", [0xF4, 0xF4, 0xF0]);

/// A closed surface in space carrying a map.
#[derive(Clone, Debug)]
pub struct DecoratedSurface {
    /// The map's name as the catalogue spells it.
    pub name: String,
    /// Genus of the surface (from the construction; checked against the mesh).
    pub genus: u32,
    /// Map type {p, q}: face degree p, vertex degree q.
    pub p: u32,
    /// Vertex degree: faces (and edges) at each map vertex.
    pub q: u32,
    /// The closed triangle mesh of the surface.
    pub mesh: TriMesh,
    /// Map face of each triangle.
    pub face_of_triangle: Vec<u32>,
    /// Colour (index into `palette`) of each triangle.
    pub colour_of_triangle: Vec<u32>,
    /// The colours the faces are painted with, indexed by `colour_of_triangle`.
    pub palette: Vec<Colour>,
    /// Map edges: polylines of mesh vertex indices from one map vertex to another (equal for a
    /// loop), each consecutive pair a mesh edge.
    pub edges: Vec<Vec<u32>>,
    /// Map vertices as mesh vertex indices.
    pub vertices: Vec<u32>,
}

/// Why a decorated surface could not be built or is malformed.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum DecoratedError {
    /// This module builds no surface for the name `.0`: it covers `cube` and `T44-<b>-0` only.
    #[error("no space model yet for {0}: fabrication covers T44-b-0 and cube so far")]
    NoSpaceModel(String),
    /// The surface breaks a structural rule (see [`DecoratedSurface::validate`]).
    #[error("decorated surface {name}: {message}")]
    Invalid {
        /// The surface's map name.
        name: String,
        /// Which rule it breaks.
        message: String,
    },
}

/// Combinatorial summary read back from a decorated surface.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct MapCounts {
    /// V, the map vertices found.
    pub vertices: usize,
    /// E, the map edges (polylines).
    pub edges: usize,
    /// F, the map faces labelled on the triangles.
    pub faces: usize,
    /// Edges around each face (sorted, distinct values).
    pub face_degrees: Vec<usize>,
    /// Edge ends at each vertex (sorted, distinct values).
    pub vertex_degrees: Vec<usize>,
    /// Euler characteristic of each face region (1 for a disk... when it is a disk).
    pub face_euler_characteristics: Vec<i64>,
    /// Genus of the whole mesh.
    pub genus: Option<i64>,
}

impl DecoratedSurface {
    /// The decorated surface for a catalogue name, where this module has one.
    pub fn for_map(name: &str, subdivision: u32) -> Result<DecoratedSurface, DecoratedError> {
        let none = || DecoratedError::NoSpaceModel(name.to_string());
        if name == "cube" {
            return Ok(Self::cube(subdivision));
        }
        let b = name
            .strip_prefix("T44-")
            .and_then(|rest| rest.strip_suffix("-0"))
            .and_then(|b| b.parse::<u32>().ok())
            .filter(|b| (1..=64).contains(b))
            .ok_or_else(none)?;
        Ok(Self::torus_44(b, subdivision))
    }

    /// A space model from the mapping stage as a decorated surface, its faces coloured with at
    /// most `colours` colours (neighbours differ where the search manages).
    pub fn from_space_model(
        name: &str,
        genus: u32,
        (p, q): (u32, u32),
        model: &crate::mapping::SpaceModel,
        colours: usize,
    ) -> DecoratedSurface {
        let positions = model
            .positions
            .iter()
            .map(|v| DVec3::new(v[0], v[1], v[2]))
            .collect();
        let mut vertices: Vec<u32> = model
            .cells
            .edges
            .iter()
            .flat_map(|e| [e[0], e[e.len() - 1]])
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        let mut surface = DecoratedSurface {
            name: name.to_string(),
            genus,
            p,
            q,
            mesh: TriMesh {
                positions,
                triangles: model.cells.triangles.clone(),
            },
            face_of_triangle: model
                .cells
                .triangle_face
                .iter()
                .map(|f| f.unwrap_or(0))
                .collect(),
            colour_of_triangle: Vec::new(),
            palette: Vec::new(),
            edges: model.cells.edges.clone(),
            vertices,
        };
        surface.colour_faces(colours);
        surface
    }

    /// The map {4,4}_(b,0): a b×b grid of faces on a torus of revolution (major radius 2,
    /// minor radius 1), each face cut into n×n quads of two triangles (n raised so that there
    /// are at least 16 cells around).
    pub fn torus_44(b: u32, n: u32) -> DecoratedSurface {
        // At least 16 cells around each way, so that the torus is round enough to thicken
        // along its normals (and quads never repeat vertices).
        let n = n.max(16u32.div_ceil(b.max(1)));
        let grid = b * n;
        let (major, minor) = (2.0, 1.0);
        let index = |i: u32, j: u32| (i % grid) * grid + (j % grid);
        let mut positions = Vec::with_capacity((grid * grid) as usize);
        for i in 0..grid {
            let u = TAU * i as f64 / grid as f64;
            for j in 0..grid {
                let v = TAU * j as f64 / grid as f64;
                let r = major + minor * v.cos();
                positions.push(DVec3::new(r * u.cos(), r * u.sin(), minor * v.sin()));
            }
        }
        let mut triangles = Vec::new();
        let mut faces = Vec::new();
        for i in 0..grid {
            for j in 0..grid {
                let (a, b1, c, d) = (
                    index(i, j),
                    index(i + 1, j),
                    index(i + 1, j + 1),
                    index(i, j + 1),
                );
                let face = (i / n) * b + j / n;
                triangles.push([a, b1, c]);
                triangles.push([a, c, d]);
                faces.extend([face, face]);
            }
        }
        let mut vertices = Vec::new();
        let mut edges = Vec::new();
        for bi in 0..b {
            for bj in 0..b {
                let (i, j) = (bi * n, bj * n);
                vertices.push(index(i, j));
                edges.push((0..=n).map(|k| index(i + k, j)).collect());
                edges.push((0..=n).map(|k| index(i, j + k)).collect());
            }
        }
        Self::assemble(
            format!("T44-{b}-0"),
            1,
            (4, 4),
            TriMesh::new(positions, triangles),
            faces,
            edges,
            vertices,
        )
    }

    /// The cube map {4,3} on the unit sphere: each cube face cut into n×n quads, projected
    /// radially (with the tangent warp that evens out the cells).
    pub fn cube(n: u32) -> DecoratedSurface {
        let n = n.max(1);
        let mut index: HashMap<[u32; 3], u32> = HashMap::new();
        let mut positions = Vec::new();
        let mut vertex = |key: [u32; 3]| {
            *index.entry(key).or_insert_with(|| {
                let c = key.map(|k| (FRAC_PI_4 * (2.0 * k as f64 / n as f64 - 1.0)).tan());
                positions.push(DVec3::from_array(c).normalize());
                positions.len() as u32 - 1
            })
        };
        let mut triangles = Vec::new();
        let mut faces = Vec::new();
        for axis in 0..3 {
            for (side, level) in [(0u32, 0u32), (1, n)] {
                // (first, second) with first × second = ± e_axis, outward on either side.
                let (x, y) = ((axis + 1) % 3, (axis + 2) % 3);
                let (first, second) = if side == 1 { (x, y) } else { (y, x) };
                let key = |i: u32, j: u32| {
                    let mut k = [0; 3];
                    k[axis] = level;
                    k[first] = i;
                    k[second] = j;
                    k
                };
                let face = 2 * axis as u32 + side;
                for i in 0..n {
                    for j in 0..n {
                        let a = vertex(key(i, j));
                        let b = vertex(key(i + 1, j));
                        let c = vertex(key(i + 1, j + 1));
                        let d = vertex(key(i, j + 1));
                        triangles.push([a, b, c]);
                        triangles.push([a, c, d]);
                        faces.extend([face, face]);
                    }
                }
            }
        }
        let mut vertices = Vec::new();
        for corner in 0..8u32 {
            vertices.push(vertex([0, 1, 2].map(|b| (corner >> b & 1) * n)));
        }
        let mut edges = Vec::new();
        for axis in 0..3 {
            for combo in 0..4u32 {
                let (x, y) = ((axis + 1) % 3, (axis + 2) % 3);
                edges.push(
                    (0..=n)
                        .map(|k| {
                            let mut key = [0; 3];
                            key[axis] = k;
                            key[x] = (combo & 1) * n;
                            key[y] = (combo >> 1 & 1) * n;
                            vertex(key)
                        })
                        .collect(),
                );
            }
        }
        Self::assemble(
            "cube".to_string(),
            0,
            (4, 3),
            TriMesh::new(positions, triangles),
            faces,
            edges,
            vertices,
        )
    }

    fn assemble(
        name: String,
        genus: u32,
        (p, q): (u32, u32),
        mesh: TriMesh,
        face_of_triangle: Vec<u32>,
        edges: Vec<Vec<u32>>,
        vertices: Vec<u32>,
    ) -> DecoratedSurface {
        let mut s = DecoratedSurface {
            name,
            genus,
            p,
            q,
            mesh,
            colour_of_triangle: vec![0; face_of_triangle.len()],
            face_of_triangle,
            palette: Vec::new(),
            edges,
            vertices,
        };
        s.colour_faces(PALETTE.len());
        s
    }

    /// The number of map faces: one more than the largest face label.
    pub fn face_count(&self) -> usize {
        self.face_of_triangle
            .iter()
            .map(|&f| f as usize + 1)
            .max()
            .unwrap_or(0)
    }

    /// The faces on the two sides of each map edge (read off its first segment).
    pub fn edge_sides(&self) -> Vec<Option<(u32, u32)>> {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for (t, &[a, b, c]) in self.mesh.triangles.iter().enumerate() {
            for e in [(a, b), (b, c), (c, a)] {
                directed.insert(e, t);
            }
        }
        self.edges
            .iter()
            .map(|line| {
                let (u, v) = (*line.first()?, *line.get(1)?);
                let left = *directed.get(&(u, v))?;
                let right = *directed.get(&(v, u))?;
                Some((self.face_of_triangle[left], self.face_of_triangle[right]))
            })
            .collect()
    }

    /// Colours faces so that faces across an edge differ, with as few colours as a bounded
    /// backtracking search finds (at most `limit`; beyond that, greedily, and neighbours may
    /// then share a colour).
    pub fn colour_faces(&mut self, limit: usize) {
        let faces = self.face_count();
        let mut neighbours = vec![BTreeSet::new(); faces];
        for (l, r) in self.edge_sides().into_iter().flatten() {
            if l != r {
                neighbours[l as usize].insert(r as usize);
                neighbours[r as usize].insert(l as usize);
            }
        }
        let neighbours: Vec<Vec<usize>> = neighbours
            .into_iter()
            .map(|n| n.into_iter().collect())
            .collect();
        let limit = limit.clamp(1, PALETTE.len());
        let colour = (1..=limit)
            .find_map(|k| colour_with(&neighbours, k, 200_000))
            .unwrap_or_else(|| {
                let mut colour: Vec<usize> = vec![usize::MAX; faces];
                for f in 0..faces {
                    let taken: BTreeSet<usize> = neighbours[f].iter().map(|&g| colour[g]).collect();
                    colour[f] = (0..limit).find(|c| !taken.contains(c)).unwrap_or(f % limit);
                }
                colour
            });
        let used = colour.iter().copied().max().map_or(0, |m| m + 1);
        self.palette = PALETTE[..used]
            .iter()
            .map(|(name, rgb)| Colour {
                name: name.to_string(),
                rgb: *rgb,
            })
            .collect();
        self.colour_of_triangle = self
            .face_of_triangle
            .iter()
            .map(|&f| colour[f as usize] as u32)
            .collect();
    }

    /// Counts the map back from the decoration: V, E, F, face and vertex degrees, whether each
    /// face region is a disk, and the genus of the mesh.
    pub fn counts(&self) -> MapCounts {
        let faces = self.face_count();
        let mut face_degree = vec![0usize; faces];
        for (l, r) in self.edge_sides().into_iter().flatten() {
            face_degree[l as usize] += 1;
            face_degree[r as usize] += 1;
        }
        let mut vertex_degree: HashMap<u32, usize> =
            self.vertices.iter().map(|&v| (v, 0)).collect();
        for line in &self.edges {
            for end in [line[0], line[line.len() - 1]] {
                if let Some(d) = vertex_degree.get_mut(&end) {
                    *d += 1;
                }
            }
        }
        let face_euler_characteristics = (0..faces as u32)
            .map(|f| {
                let region = self.mesh.submesh(|t| self.face_of_triangle[t] == f);
                let c = region.check();
                c.vertices as i64 - c.edges as i64 + c.triangles as i64
            })
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let check = self.mesh.check();
        MapCounts {
            vertices: self.vertices.len(),
            edges: self.edges.len(),
            faces,
            face_degrees: face_degree
                .into_iter()
                .collect::<BTreeSet<_>>()
                .into_iter()
                .collect(),
            vertex_degrees: vertex_degree
                .into_values()
                .collect::<BTreeSet<_>>()
                .into_iter()
                .collect(),
            face_euler_characteristics,
            genus: match check.genera().as_slice() {
                [g] => *g,
                _ => None,
            },
        }
    }

    /// Structural validity: lengths agree, indices in range, the mesh closed and oriented with
    /// one component, every polyline made of mesh edges and ending at map vertices.
    pub fn validate(&self) -> Result<MeshCheck, DecoratedError> {
        let fail = |message: String| DecoratedError::Invalid {
            name: self.name.clone(),
            message,
        };
        let t = self.mesh.triangles.len();
        if self.face_of_triangle.len() != t || self.colour_of_triangle.len() != t {
            return Err(fail(
                "per-triangle labels do not match the triangle count".into(),
            ));
        }
        let n = self.mesh.positions.len() as u32;
        if self.mesh.triangles.iter().flatten().any(|&v| v >= n) {
            return Err(fail("a triangle names a vertex out of range".into()));
        }
        if let Some(&c) = self
            .colour_of_triangle
            .iter()
            .find(|&&c| c as usize >= self.palette.len())
        {
            return Err(fail(format!("colour {c} is not in the palette")));
        }
        let check = self.mesh.check();
        if !check.is_closed_manifold() || check.components.len() != 1 {
            return Err(fail(format!(
                "the mesh is not one closed oriented 2-manifold ({} boundary, {} non-manifold, \
                 {} misoriented edges, {} components)",
                check.boundary_edges,
                check.nonmanifold_edges,
                check.misoriented_edges,
                check.components.len()
            )));
        }
        let mut mesh_edges = BTreeSet::new();
        for &[a, b, c] in &self.mesh.triangles {
            for (u, v) in [(a, b), (b, c), (c, a)] {
                mesh_edges.insert((u.min(v), u.max(v)));
            }
        }
        let ends: BTreeSet<u32> = self.vertices.iter().copied().collect();
        for (k, line) in self.edges.iter().enumerate() {
            if line.len() < 2 {
                return Err(fail(format!("edge {k} has fewer than two points")));
            }
            if !ends.contains(&line[0]) || !ends.contains(&line[line.len() - 1]) {
                return Err(fail(format!("edge {k} does not end at map vertices")));
            }
            if let Some(w) = line
                .windows(2)
                .find(|w| !mesh_edges.contains(&(w[0].min(w[1]), w[0].max(w[1]))))
            {
                return Err(fail(format!(
                    "edge {k} steps {}→{}, not a mesh edge",
                    w[0], w[1]
                )));
            }
        }
        Ok(check)
    }

    /// Scales and centres the surface in place so that the longest side of its bounding box is
    /// `size`, centred on the origin in x and y and resting on z = `floor`.
    pub fn fit(&mut self, size: f64, floor: f64) {
        let Some(bb) = self.mesh.bounding_box() else {
            return;
        };
        let factor = size / bb.longest_side().max(f64::MIN_POSITIVE);
        let centre = DVec3::new(
            (bb.min[0] + bb.max[0]) / 2.0,
            (bb.min[1] + bb.max[1]) / 2.0,
            bb.min[2],
        );
        self.mesh
            .transform(factor, DVec3::new(0.0, 0.0, floor) - centre * factor);
    }
}

/// A proper colouring with `k` colours by backtracking in face order (colour 0 first), or `None`
/// when there is none or the search takes more than `budget` steps.
fn colour_with(neighbours: &[Vec<usize>], k: usize, budget: usize) -> Option<Vec<usize>> {
    let n = neighbours.len();
    let mut colour = vec![usize::MAX; n];
    let mut steps = 0;
    let mut f = 0;
    while f < n {
        steps += 1;
        if steps > budget {
            return None;
        }
        let start = if colour[f] == usize::MAX {
            0
        } else {
            colour[f] + 1
        };
        let free = (start..k).find(|&c| neighbours[f].iter().all(|&g| g >= f || colour[g] != c));
        match free {
            Some(c) => {
                colour[f] = c;
                f += 1;
            }
            None => {
                colour[f] = usize::MAX;
                f = f.checked_sub(1)?;
            }
        }
    }
    Some(colour)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;

    fn assert_is_map(s: &DecoratedSurface) {
        let map = Catalogue::shipped().find(&s.name).expect("catalogued");
        let facts = RegularMap::build(map).expect("group").facts();
        s.validate().expect("valid");
        let counts = s.counts();
        assert_eq!(counts.vertices, facts.vertices, "{}: V", s.name);
        assert_eq!(counts.edges, facts.edges, "{}: E", s.name);
        assert_eq!(counts.faces, facts.faces, "{}: F", s.name);
        assert_eq!(counts.face_degrees, vec![facts.p as usize], "{}", s.name);
        assert_eq!(counts.vertex_degrees, vec![facts.q as usize], "{}", s.name);
        assert_eq!(
            counts.face_euler_characteristics,
            vec![1],
            "{}: disks",
            s.name
        );
        assert_eq!(counts.genus, Some(facts.genus), "{}: genus", s.name);
        assert!(s.mesh.volume() > 0.0, "{}: outward", s.name);
        // A proper colouring: faces across an edge differ unless it is the same face.
        for (l, r) in s.edge_sides().into_iter().flatten() {
            let colour = |f: u32| {
                let t = s.face_of_triangle.iter().position(|&g| g == f).unwrap();
                s.colour_of_triangle[t]
            };
            assert!(
                l == r || colour(l) != colour(r),
                "{}: faces {l}, {r}",
                s.name
            );
        }
    }

    #[test]
    fn torus_grids_are_the_maps_44_b_0() {
        for b in 2..=5 {
            for n in [1, 3] {
                assert_is_map(&DecoratedSurface::torus_44(b, n));
            }
        }
    }

    #[test]
    fn cube_on_the_sphere_is_the_cube_map() {
        for n in [1, 2, 5] {
            let s = DecoratedSurface::cube(n);
            assert_is_map(&s);
            assert_eq!(s.palette.len(), 3);
        }
    }

    #[test]
    fn torus_grids_get_the_fewest_colours() {
        assert_eq!(DecoratedSurface::torus_44(4, 2).palette.len(), 2);
        assert_eq!(DecoratedSurface::torus_44(3, 2).palette.len(), 3);
        assert_eq!(DecoratedSurface::torus_44(5, 2).palette.len(), 3);
        let mut s = DecoratedSurface::torus_44(3, 2);
        s.colour_faces(1);
        assert_eq!(s.palette.len(), 1);
    }

    #[test]
    fn names_without_a_space_model_are_refused() {
        let e = DecoratedSurface::for_map("R7.1", 4).unwrap_err();
        assert_eq!(
            e.to_string().split(':').next(),
            Some("no space model yet for R7.1")
        );
        assert!(DecoratedSurface::for_map("T44-3-0", 2).is_ok());
        assert!(DecoratedSurface::for_map("T44-3-3", 2).is_err());
    }

    #[test]
    fn fit_scales_to_the_print_size() {
        let mut s = DecoratedSurface::torus_44(3, 2);
        s.fit(80.0, 0.0);
        let bb = s.mesh.bounding_box().unwrap();
        assert!((bb.longest_side() - 80.0).abs() < 1e-9);
        assert!(bb.min[2].abs() < 1e-9);
    }
}
