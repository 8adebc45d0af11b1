//! A triangle map {3,q} as an abstract complex: its faces as vertex triples and its edges as
//! vertex pairs, read off the flag group; whether that is a simplicial complex (the first
//! condition for a polyhedral realization); and isomorphisms between triangulated surfaces.

use crate::group::Group;
use crate::regular::{A, B, C, RegularMap};
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};
use thiserror::Error;

/// A map with triangular faces, numbered as the group's cosets number them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TriangleMap {
    /// V: vertices are the cosets g<b, c>, numbered by first appearance.
    pub vertex_count: usize,
    /// The two ends of each edge (a coset g<c, a>), in the order of the group's numbering.
    pub edges: Vec<[u32; 2]>,
    /// The three corners of each face (a coset g<a, b>), in the order the face's boundary visits
    /// them.
    pub faces: Vec<[u32; 3]>,
}

/// Why a map's faces cannot be read as triangles.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum NotTriangular {
    /// The faces have `p` sides, not three.
    #[error("the faces have {p} sides; only triangle maps {{3,q}} are handled so far")]
    FaceSides {
        /// Sides of each face.
        p: u32,
    },
}

/// Why a triangle map is not a simplicial complex (and so has no polyhedral realization).
#[derive(Clone, Debug, Error, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NotSimplicial {
    /// A face visits some vertex twice.
    #[error("face {face} has corners {corners:?}: a vertex repeats")]
    RepeatedCorner {
        /// The face's number.
        face: u32,
        /// Its corners in boundary order.
        corners: [u32; 3],
    },
    /// An edge whose two ends are the same vertex.
    #[error("edge {edge} is a loop at vertex {vertex}")]
    Loop {
        /// The edge's number.
        edge: u32,
        /// The vertex at both ends.
        vertex: u32,
    },
    /// Two edges with the same two ends.
    #[error("edges {first} and {second} both join vertices {} and {}", .ends[0], .ends[1])]
    ParallelEdges {
        /// The lower-numbered edge.
        first: u32,
        /// The other edge.
        second: u32,
        /// Their common ends, smaller first.
        ends: [u32; 2],
    },
    /// Two faces with the same three corners.
    #[error("faces {first} and {second} both have corners {corners:?}")]
    SameCorners {
        /// The lower-numbered face.
        first: u32,
        /// The other face.
        second: u32,
        /// Their corners, sorted.
        corners: [u32; 3],
    },
    /// The link of a vertex (the opposite sides of its faces) is not one cycle.
    #[error("the link of vertex {vertex} is not a single cycle: {defect}")]
    LinkNotCycle {
        /// The vertex.
        vertex: u32,
        /// What is wrong with its link.
        defect: LinkDefect,
    },
}

/// How a vertex link fails to be a cycle.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum LinkDefect {
    /// A vertex of the link lies on other than two of its edges.
    #[error("link vertex {link_vertex} lies on {degree} link edges, not 2")]
    Degree {
        /// The vertex of the link.
        link_vertex: u32,
        /// How many link edges meet there.
        degree: usize,
    },
    /// The link falls into several cycles.
    #[error("the link has {pieces} connected pieces")]
    Pieces {
        /// Connected pieces of the link.
        pieces: usize,
    },
}

/// A simplicial complex of triangles: vertices 0..vertex_count, each triangle three distinct
/// vertices, no triangle twice.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Complex {
    /// Number of vertices.
    pub vertex_count: usize,
    /// Triangles as vertex triples.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMap {
    /// Reads the faces and edges of a triangle map off its flag group.
    pub fn of(map: &RegularMap) -> Result<TriangleMap, NotTriangular> {
        let (p, _) = map.map.pq();
        if p != 3 {
            return Err(NotTriangular::FaceSides { p });
        }
        Ok(TriangleMap::of_group(&map.group))
    }

    /// The faces and edges of a flag group whose faces are triangles (p = 3).
    pub fn of_group(group: &Group) -> TriangleMap {
        let vertex = group.generator_cosets(&[B, C]);
        let v = |x| vertex.class_of[x as usize];
        let edges = first_flags(group, &[C, A])
            .into_iter()
            .map(|x| [v(x), v(group.right(x, A))])
            .collect();
        // Along the boundary: x, then across its edge (a), then to the next edge (b) and across it.
        let faces = first_flags(group, &[A, B])
            .into_iter()
            .map(|x| [v(x), v(group.right(x, A)), v(group.walk(x, &[A, B, A]))])
            .collect();
        TriangleMap {
            vertex_count: vertex.classes,
            edges,
            faces,
        }
    }

    /// The complex when the map is simplicial, or the first reason it is not: repeated corners,
    /// loops, parallel edges, repeated faces, then vertex links.
    pub fn simplicial(&self) -> Result<Complex, NotSimplicial> {
        self.check_corners_and_edges()?;
        let complex = Complex {
            vertex_count: self.vertex_count,
            triangles: self.faces.clone(),
        };
        for vertex in 0..self.vertex_count as u32 {
            if let Some(defect) = complex.link_defect(vertex) {
                return Err(NotSimplicial::LinkNotCycle { vertex, defect });
            }
        }
        Ok(complex)
    }

    fn check_corners_and_edges(&self) -> Result<(), NotSimplicial> {
        for (face, &corners) in self.faces.iter().enumerate() {
            let [a, b, c] = corners;
            if a == b || b == c || c == a {
                let face = face as u32;
                return Err(NotSimplicial::RepeatedCorner { face, corners });
            }
        }
        let mut ends_seen: HashMap<[u32; 2], u32> = HashMap::new();
        for (edge, &[a, b]) in self.edges.iter().enumerate() {
            let edge = edge as u32;
            if a == b {
                return Err(NotSimplicial::Loop { edge, vertex: a });
            }
            let ends = [a.min(b), a.max(b)];
            if let Some(&first) = ends_seen.get(&ends) {
                let second = edge;
                return Err(NotSimplicial::ParallelEdges {
                    first,
                    second,
                    ends,
                });
            }
            ends_seen.insert(ends, edge);
        }
        let mut corners_seen: HashMap<[u32; 3], u32> = HashMap::new();
        for (face, corners) in self.faces.iter().enumerate() {
            let corners = sorted(*corners);
            if let Some(&first) = corners_seen.get(&corners) {
                let second = face as u32;
                return Err(NotSimplicial::SameCorners {
                    first,
                    second,
                    corners,
                });
            }
            corners_seen.insert(corners, face as u32);
        }
        Ok(())
    }
}

/// The first flag of each left coset of a generator subgroup, by coset number.
fn first_flags(group: &Group, gens: &[crate::group::Gen]) -> Vec<u32> {
    let cosets = group.generator_cosets(gens);
    let mut first = vec![u32::MAX; cosets.classes];
    for (x, &c) in cosets.class_of.iter().enumerate().rev() {
        first[c as usize] = x as u32;
    }
    first
}

/// A triple in increasing order.
pub fn sorted([a, b, c]: [u32; 3]) -> [u32; 3] {
    let mut t = [a, b, c];
    t.sort_unstable();
    t
}

impl Complex {
    /// The link of a vertex: for each triangle at it, the opposite side.
    pub fn link(&self, vertex: u32) -> Vec<[u32; 2]> {
        self.triangles
            .iter()
            .filter_map(|t| {
                let i = t.iter().position(|&x| x == vertex)?;
                Some([t[(i + 1) % 3], t[(i + 2) % 3]])
            })
            .collect()
    }

    /// What keeps a vertex's link from being a single cycle, if anything.
    pub fn link_defect(&self, vertex: u32) -> Option<LinkDefect> {
        let link = self.link(vertex);
        let mut degree: HashMap<u32, usize> = HashMap::new();
        for &[a, b] in &link {
            *degree.entry(a).or_default() += 1;
            *degree.entry(b).or_default() += 1;
        }
        let mut by_vertex: Vec<(u32, usize)> = degree.into_iter().collect();
        by_vertex.sort_unstable();
        if let Some(&(link_vertex, degree)) = by_vertex.iter().find(|(_, d)| *d != 2) {
            return Some(LinkDefect::Degree {
                link_vertex,
                degree,
            });
        }
        let pieces = pieces(&link);
        (pieces != 1).then_some(LinkDefect::Pieces { pieces })
    }

    /// For each edge (smaller vertex first), the triangles that have it as a side.
    pub fn edge_triangles(&self) -> HashMap<[u32; 2], Vec<u32>> {
        let mut out: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
        for (t, &[a, b, c]) in self.triangles.iter().enumerate() {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                out.entry([x.min(y), x.max(y)]).or_default().push(t as u32);
            }
        }
        out
    }

    /// A relabelling of this complex's vertices that carries its triangles exactly onto
    /// `other`'s, if there is one. Both must be closed surfaces (each edge on two triangles).
    pub fn isomorphism_to(&self, other: &Complex) -> Option<Vec<u32>> {
        self.isomorphisms_to(other).next()
    }

    /// Every relabelling of the vertices that carries the triangles onto themselves, the
    /// identity among them; for a closed connected surface. A regular map's complex has one for
    /// each of its flags (one triangle's corners go to any triangle's, in any order).
    pub fn automorphisms(&self) -> Vec<Vec<u32>> {
        self.isomorphisms_to(self).collect()
    }

    /// Every isomorphism onto `other`, found one by one (none when the two differ in size or
    /// either is no closed surface).
    fn isomorphisms_to<'a>(&'a self, other: &'a Complex) -> impl Iterator<Item = Vec<u32>> + 'a {
        let (mine, theirs) = (self.edge_triangles(), other.edge_triangles());
        let closed = |e: &HashMap<[u32; 2], Vec<u32>>| e.values().all(|ts| ts.len() == 2);
        let comparable = self.vertex_count == other.vertex_count
            && self.triangles.len() == other.triangles.len()
            && !self.triangles.is_empty()
            && closed(&mine)
            && closed(&theirs);
        let candidates: &[[u32; 3]] = if comparable { &other.triangles } else { &[] };
        let target: HashSet<[u32; 3]> = other.triangles.iter().map(|&t| sorted(t)).collect();
        let [a, b, c] = self.triangles.first().copied().unwrap_or_default();
        // A connected surface's isomorphism is fixed by where one triangle's corners go.
        candidates
            .iter()
            .flat_map(|&[x, y, z]| {
                [
                    [x, y, z],
                    [y, z, x],
                    [z, x, y],
                    [x, z, y],
                    [z, y, x],
                    [y, x, z],
                ]
            })
            .filter_map(move |image| {
                let start = [(a, image[0]), (b, image[1]), (c, image[2])];
                self.extend(other, &mine, &theirs, &target, start)
            })
    }

    /// Extends a map of one triangle's corners across edges to the whole complex, or fails.
    fn extend(
        &self,
        other: &Complex,
        mine: &HashMap<[u32; 2], Vec<u32>>,
        theirs: &HashMap<[u32; 2], Vec<u32>>,
        target: &HashSet<[u32; 3]>,
        start: [(u32, u32); 3],
    ) -> Option<Vec<u32>> {
        let mut image = vec![u32::MAX; self.vertex_count];
        let mut used = vec![false; self.vertex_count];
        for (v, w) in start {
            image[v as usize] = w;
            used[w as usize] = true;
        }
        let mut done = vec![false; self.triangles.len()];
        let mut queue = vec![0u32];
        done[0] = true;
        while let Some(t) = queue.pop() {
            let [a, b, c] = self.triangles[t as usize];
            for (x, y) in [(a, b), (b, c), (c, a)] {
                let across = other_triangle(mine, [x, y], t);
                let corner = third(self.triangles[across as usize], x, y);
                let (fx, fy) = (image[x as usize], image[y as usize]);
                let their_tri = theirs.get(&[fx.min(fy), fx.max(fy)])?;
                let here = sorted([
                    fx,
                    fy,
                    image[third(self.triangles[t as usize], x, y) as usize],
                ]);
                let &beyond = their_tri
                    .iter()
                    .find(|&&s| sorted(other.triangles[s as usize]) != here)?;
                let w = third(other.triangles[beyond as usize], fx, fy);
                match image[corner as usize] {
                    u32::MAX if !used[w as usize] => {
                        image[corner as usize] = w;
                        used[w as usize] = true;
                    }
                    mapped if mapped == w => {}
                    _ => return None,
                }
                if !done[across as usize] {
                    done[across as usize] = true;
                    queue.push(across);
                }
            }
        }
        let complete = done.iter().all(|&d| d) && image.iter().all(|&w| w != u32::MAX);
        let onto = self
            .triangles
            .iter()
            .all(|t| target.contains(&sorted(t.map(|v| image[v as usize]))));
        (complete && onto).then_some(image)
    }
}

/// The triangle other than `t` on an edge of a closed surface.
fn other_triangle(edges: &HashMap<[u32; 2], Vec<u32>>, [x, y]: [u32; 2], t: u32) -> u32 {
    let ts = &edges[&[x.min(y), x.max(y)]];
    if ts[0] == t { ts[1] } else { ts[0] }
}

/// The corner of a triangle other than x and y.
fn third(t: [u32; 3], x: u32, y: u32) -> u32 {
    *t.iter()
        .find(|&&v| v != x && v != y)
        .expect("a triangle has three distinct corners")
}

/// Connected pieces of a graph given by its edges.
fn pieces(edges: &[[u32; 2]]) -> usize {
    let mut parent: HashMap<u32, u32> = HashMap::new();
    fn root(parent: &mut HashMap<u32, u32>, x: u32) -> u32 {
        let p = *parent.entry(x).or_insert(x);
        if p == x {
            return x;
        }
        let r = root(parent, p);
        parent.insert(x, r);
        r
    }
    for &[a, b] in edges {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        parent.insert(ra, rb);
    }
    let keys: Vec<u32> = parent.keys().copied().collect();
    let roots: HashSet<u32> = keys.into_iter().map(|x| root(&mut parent, x)).collect();
    roots.len()
}
