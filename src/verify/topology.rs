//! The triangle fans around mesh vertices of a closed, consistently oriented mesh, with the map's
//! edges marked as cuts: rotation to the next cut edge, and the faces the cuts leave.

use std::collections::HashMap;
use thiserror::Error;

/// Why a mesh and its edge polylines do not form a closed surface cut along map edges.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum FanError {
    /// Triangle `.0` uses a vertex index beyond the `.1` vertices of the file.
    #[error("triangle {0} uses a vertex index outside the file's {1} vertices")]
    VertexOutOfRange(usize, usize),
    /// Triangle `.0` repeats a vertex.
    #[error("triangle {0} is degenerate (a repeated vertex)")]
    Degenerate(usize),
    /// Mesh edge `.0`–`.1` runs the same way in two triangles: not 2-manifold, or not
    /// consistently oriented.
    #[error(
        "mesh edge {0}–{1} runs the same way in two triangles: not 2-manifold or not consistently oriented"
    )]
    Orientation(u32, u32),
    /// Mesh edge `.0`–`.1` has a triangle on one side only: the surface is not closed.
    #[error("mesh edge {0}–{1} has a triangle on one side only: the surface is not closed")]
    Open(u32, u32),
    /// The triangles at vertex `.0` form more than one fan: the vertex is not a disk.
    #[error("vertex {0} is not a disk: its triangles form more than one fan")]
    NonManifoldVertex(u32),
    /// Edge polyline `.0` runs along `.1`–`.2`, which is not a mesh edge.
    #[error("edge polyline {0} runs along {1}–{2}, which is not an edge of the mesh")]
    NotOnMesh(usize, u32, u32),
    /// Mesh edge `.0`–`.1` lies on two map edges, or twice on one.
    #[error("mesh edge {0}–{1} lies on two map edges (or twice on one)")]
    SharedSegment(u32, u32),
    /// Map edge `.0` passes through vertex `.1`, where another map edge ends.
    #[error("map edge {0} passes through vertex {1}, where another map edge ends")]
    ThroughVertex(usize, u32),
}

/// Half-edges of the mesh and the map edges as cuts.
pub struct Fans<'a> {
    triangles: &'a [[u32; 3]],
    edges: &'a [Vec<u32>],
    /// Directed mesh edge (v, w) → the triangle whose boundary runs v → w.
    half_edges: HashMap<(u32, u32), usize>,
    /// Undirected mesh edge → (polyline, segment index) of the map edge along it.
    cuts: HashMap<(u32, u32), (usize, usize)>,
    /// One outgoing half-edge per vertex that has triangles.
    outgoing: Vec<Option<u32>>,
    incident: Vec<u32>,
}

fn undirected(v: u32, w: u32) -> (u32, u32) {
    (v.min(w), v.max(w))
}

/// The faces left by cutting along the map edges.
pub struct CutFaces {
    /// The number of faces.
    pub count: usize,
    /// The face of each mesh triangle, numbered from 0.
    pub face_of_triangle: Vec<u32>,
    /// The Euler characteristic of each face (1 for a disk).
    pub euler_characteristics: Vec<i64>,
}

impl CutFaces {
    /// Whether the file's labels are a bijection onto the cut faces (None if any is missing).
    pub fn labels_agree(&self, labels: &[Option<u32>]) -> Option<bool> {
        if labels.len() != self.face_of_triangle.len() || labels.iter().any(|l| l.is_none()) {
            return None;
        }
        let mut label_of_face: HashMap<u32, u32> = HashMap::new();
        let mut face_of_label: HashMap<u32, u32> = HashMap::new();
        for (t, label) in labels.iter().enumerate() {
            let (face, label) = (self.face_of_triangle[t], label.unwrap());
            if *label_of_face.entry(face).or_insert(label) != label
                || *face_of_label.entry(label).or_insert(face) != face
            {
                return Some(false);
            }
        }
        Some(true)
    }
}

impl<'a> Fans<'a> {
    /// Indexes the half-edges of a closed, oriented mesh and its map edges as cuts, checking both.
    pub fn new(
        vertex_count: usize,
        triangles: &'a [[u32; 3]],
        edges: &'a [Vec<u32>],
    ) -> Result<Self, FanError> {
        let mut half_edges = HashMap::with_capacity(3 * triangles.len());
        let mut outgoing = vec![None; vertex_count];
        let mut incident = vec![0u32; vertex_count];
        for (t, tri) in triangles.iter().enumerate() {
            if tri.iter().any(|&v| v as usize >= vertex_count) {
                return Err(FanError::VertexOutOfRange(t, vertex_count));
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(FanError::Degenerate(t));
            }
            for i in 0..3 {
                let (v, w) = (tri[i], tri[(i + 1) % 3]);
                if half_edges.insert((v, w), t).is_some() {
                    return Err(FanError::Orientation(v, w));
                }
                outgoing[v as usize] = Some(w);
                incident[v as usize] += 1;
            }
        }
        if let Some(&(v, w)) = half_edges
            .keys()
            .find(|&&(v, w)| !half_edges.contains_key(&(w, v)))
        {
            return Err(FanError::Open(v, w));
        }
        let mut cuts = HashMap::new();
        for (j, polyline) in edges.iter().enumerate() {
            for (i, pair) in polyline.windows(2).enumerate() {
                let (v, w) = (pair[0], pair[1]);
                if !half_edges.contains_key(&(v, w)) {
                    return Err(FanError::NotOnMesh(j, v, w));
                }
                if cuts.insert(undirected(v, w), (j, i)).is_some() {
                    return Err(FanError::SharedSegment(v, w));
                }
            }
        }
        let fans = Fans {
            triangles,
            edges,
            half_edges,
            cuts,
            outgoing,
            incident,
        };
        fans.check_vertex_links()?;
        Ok(fans)
    }

    fn third(&self, v: u32, w: u32) -> u32 {
        let t = self.triangles[self.half_edges[&(v, w)]];
        t[0] ^ t[1] ^ t[2] ^ v ^ w
    }

    /// The next neighbour of v counter-clockwise after w (through the triangle left of v → w).
    fn ccw(&self, v: u32, w: u32) -> u32 {
        self.third(v, w)
    }

    /// The next neighbour of v clockwise after w (through the triangle right of v → w).
    fn cw(&self, v: u32, w: u32) -> u32 {
        self.third(w, v)
    }

    /// Every vertex's triangles form one fan (its link is a single cycle).
    fn check_vertex_links(&self) -> Result<(), FanError> {
        for (v, start) in self.outgoing.iter().enumerate() {
            let Some(start) = *start else { continue };
            let v = v as u32;
            let mut w = start;
            let mut steps = 0;
            loop {
                w = self.ccw(v, w);
                steps += 1;
                if w == start || steps > self.incident[v as usize] {
                    break;
                }
            }
            if steps != self.incident[v as usize] {
                return Err(FanError::NonManifoldVertex(v));
            }
        }
        Ok(())
    }

    /// From the map edge leaving v along v → w, rotate into the sector on its left (or right) to
    /// the next map edge at v. Returns (edge, which end is at v, whether the sector is on the left
    /// of that edge's outgoing segment).
    pub fn neighbour_end(&self, v: u32, w: u32, left: bool) -> Option<(usize, usize, bool)> {
        let mut u = w;
        for _ in 0..=self.incident[v as usize] {
            u = if left { self.ccw(v, u) } else { self.cw(v, u) };
            if let Some(&(k, segment)) = self.cuts.get(&undirected(v, u)) {
                let polyline = &self.edges[k];
                let last = polyline.len() - 2;
                let end = if segment == 0 && polyline[0] == v {
                    0
                } else if segment == last && polyline[last + 1] == v {
                    1
                } else {
                    return None;
                };
                return Some((k, end, !left));
            }
        }
        None
    }

    /// A map edge through a vertex where another ends is not a map (checked before rotating).
    pub fn check_ends(&self) -> Result<(), FanError> {
        let mut is_end = vec![false; self.outgoing.len()];
        for p in self.edges {
            is_end[p[0] as usize] = true;
            is_end[p[p.len() - 1] as usize] = true;
        }
        for (j, p) in self.edges.iter().enumerate() {
            if let Some(&v) = p[1..p.len() - 1].iter().find(|&&v| is_end[v as usize]) {
                return Err(FanError::ThroughVertex(j, v));
            }
        }
        Ok(())
    }

    /// Cuts the surface along the map edges: the components, and the Euler characteristic of
    /// each as a surface with boundary (1 for a disk).
    pub fn cut_faces(&self) -> CutFaces {
        let n = self.triangles.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            for i in 0..3 {
                let (v, w) = (tri[i], tri[(i + 1) % 3]);
                if !self.cuts.contains_key(&undirected(v, w)) {
                    let other = self.half_edges[&(w, v)];
                    let (ra, rb) = (find(&mut parent, t), find(&mut parent, other));
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut number = vec![u32::MAX; n];
        let mut face_of_triangle = vec![0u32; n];
        let mut count = 0u32;
        for (t, face) in face_of_triangle.iter_mut().enumerate() {
            let root = find(&mut parent, t);
            if number[root] == u32::MAX {
                number[root] = count;
                count += 1;
            }
            *face = number[root];
        }
        // Twice the Euler characteristic: +2 per triangle, −1 per half-edge (an uncut edge has
        // two in the face, a cut edge one per side), +2 per arc of a vertex fan between cuts.
        let mut chi2 = vec![0i64; count as usize];
        for (t, tri) in self.triangles.iter().enumerate() {
            let f = face_of_triangle[t] as usize;
            chi2[f] += 2;
            for i in 0..3 {
                let (v, w) = (tri[i], tri[(i + 1) % 3]);
                chi2[f] -= if self.cuts.contains_key(&undirected(v, w)) {
                    2
                } else {
                    1
                };
            }
        }
        for (v, start) in self.outgoing.iter().enumerate() {
            let Some(start) = *start else { continue };
            let v = v as u32;
            let mut w = start;
            let mut arcs = Vec::new();
            let mut any_cut = false;
            for _ in 0..self.incident[v as usize] {
                let t = self.half_edges[&(v, w)];
                let next = self.ccw(v, w);
                if self.cuts.contains_key(&undirected(v, w)) {
                    any_cut = true;
                    arcs.push(face_of_triangle[t]);
                }
                w = next;
            }
            if !any_cut {
                arcs.push(face_of_triangle[self.half_edges[&(v, start)]]);
            }
            for f in arcs {
                chi2[f as usize] += 2;
            }
        }
        CutFaces {
            count: count as usize,
            face_of_triangle,
            euler_characteristics: chi2.into_iter().map(|c| c / 2).collect(),
        }
    }
}
