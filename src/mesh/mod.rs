//! Indexed triangle meshes and their combinatorial checks: watertight, 2-manifold, consistently
//! oriented, connected components with their genus, volume, area and bounding box; and (in
//! [`inspect`]) the geometric ones. At the root because every stage that makes a mesh — the
//! target meshes, the decorated surface, the solids — shares it.

pub mod inspect;
pub mod obj;

use glam::DVec3;
use serde::Serialize;
use std::collections::HashMap;

/// A triangle mesh: positions and counter-clockwise (outward) triangles of vertex indices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions (mm for a print, base units for a model surface).
    pub positions: Vec<DVec3>,
    /// Triangles as indices into `positions`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BoundingBox {
    /// The smallest x, y and z of the points.
    pub min: [f64; 3],
    /// The largest x, y and z of the points.
    pub max: [f64; 3],
}

impl BoundingBox {
    /// The box around `points`, or `None` when there are none.
    pub fn of(points: &[DVec3]) -> Option<BoundingBox> {
        let first = *points.first()?;
        let (min, max) = points
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        Some(BoundingBox {
            min: min.to_array(),
            max: max.to_array(),
        })
    }

    /// The extent along x, y and z.
    pub fn size(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| self.max[i] - self.min[i])
    }

    /// The largest extent along any axis.
    pub fn longest_side(&self) -> f64 {
        self.size().into_iter().fold(0.0, f64::max)
    }
}

impl TriMesh {
    /// The closed box with opposite corners lo and hi, outward facing (a test fixture, public for
    /// tests/backends.rs).
    pub fn cuboid(lo: DVec3, hi: DVec3) -> TriMesh {
        let p = |i: u32| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        };
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        TriMesh::new(
            (0..8).map(p).collect(),
            quads
                .iter()
                .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
                .collect(),
        )
    }

    /// A mesh of these positions and triangles.
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> TriMesh {
        TriMesh {
            positions,
            triangles,
        }
    }

    /// Appends another mesh (its indices shifted); returns the index of its first triangle.
    pub fn append(&mut self, other: &TriMesh) -> usize {
        let shift = self.positions.len() as u32;
        let first = self.triangles.len();
        self.positions.extend_from_slice(&other.positions);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|v| v + shift)));
        first
    }

    /// The three corner positions of triangle t.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|v| self.positions[v as usize])
    }

    /// Signed volume by the divergence theorem (positive for an outward-oriented closed mesh).
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.signed_volume(t))
            .sum()
    }

    /// Triangle t's share of the enclosed volume (the tetrahedron it spans with the origin).
    pub fn signed_volume(&self, t: usize) -> f64 {
        let [a, b, c] = self.corners(t);
        a.dot(b.cross(c)) / 6.0
    }

    /// The total surface area of the triangles.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (b - a).cross(c - a).length() / 2.0
            })
            .sum()
    }

    /// The box around all positions, or `None` for an empty mesh.
    pub fn bounding_box(&self) -> Option<BoundingBox> {
        BoundingBox::of(&self.positions)
    }

    /// Area-weighted vertex normals (unit length; zero for unused vertices).
    pub fn vertex_normals(&self) -> Vec<DVec3> {
        let mut normals = vec![DVec3::ZERO; self.positions.len()];
        for (tri, n) in self.triangles.iter().zip(self.facets()) {
            for &v in tri {
                normals[v as usize] += n;
            }
        }
        normals.into_iter().map(|n| n.normalize_or_zero()).collect()
    }

    /// Each triangle's normal scaled by twice its area, (b − a) × (c − a): outward for an
    /// outward mesh, zero for a degenerate triangle.
    pub fn facets(&self) -> Vec<DVec3> {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (b - a).cross(c - a)
            })
            .collect()
    }

    /// Vertex normals at a length scale: the area-weighted normal of every triangle meeting a
    /// vertex within `radius` (through the mesh) of this one. Where a mesh was cut finely along
    /// curves, vertices a hair apart on either side of a crease would otherwise get normals from
    /// different facets, and surfaces offset along them by more than that hair fold; at the
    /// offset's own scale the normal field is as smooth as the offset needs.
    pub fn normals_at_scale(&self, radius: f64) -> Vec<DVec3> {
        let n = self.positions.len();
        let mut around: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &v in tri {
                around[v as usize].push(t as u32);
            }
        }
        let facet = self.facets();
        let (mut seen_vertex, mut seen_triangle) =
            (vec![usize::MAX; n], vec![usize::MAX; facet.len()]);
        let mut normals = Vec::with_capacity(n);
        let mut stack = Vec::new();
        for v in 0..n {
            let centre = self.positions[v];
            let mut sum = DVec3::ZERO;
            stack.clear();
            stack.push(v);
            seen_vertex[v] = v;
            while let Some(w) = stack.pop() {
                for &t in &around[w] {
                    if seen_triangle[t as usize] == v {
                        continue;
                    }
                    seen_triangle[t as usize] = v;
                    sum += facet[t as usize];
                    for &u in &self.triangles[t as usize] {
                        let u = u as usize;
                        if seen_vertex[u] != v && (self.positions[u] - centre).length() <= radius {
                            seen_vertex[u] = v;
                            stack.push(u);
                        }
                    }
                }
            }
            normals.push(sum.normalize_or_zero());
        }
        normals
    }

    /// Scales and translates in place: `p ↦ p·factor + shift`.
    pub fn transform(&mut self, factor: f64, shift: DVec3) {
        for p in &mut self.positions {
            *p = *p * factor + shift;
        }
    }

    /// The triangles selected, with only the vertices they use (renumbered in order of use).
    pub fn submesh(&self, keep: impl Fn(usize) -> bool) -> TriMesh {
        let mut map = vec![u32::MAX; self.positions.len()];
        let mut out = TriMesh::default();
        for (t, tri) in self.triangles.iter().enumerate() {
            if !keep(t) {
                continue;
            }
            out.triangles.push(tri.map(|v| {
                let slot = &mut map[v as usize];
                if *slot == u32::MAX {
                    *slot = out.positions.len() as u32;
                    out.positions.push(self.positions[v as usize]);
                }
                *slot
            }));
        }
        out
    }

    /// The triangles of each connected component (joined through shared vertices).
    pub fn components(&self) -> Vec<Vec<usize>> {
        let mut uf = UnionFind::new(self.positions.len());
        for t in &self.triangles {
            uf.union(t[0] as usize, t[1] as usize);
            uf.union(t[0] as usize, t[2] as usize);
        }
        let mut index: HashMap<usize, usize> = HashMap::new();
        let mut out: Vec<Vec<usize>> = Vec::new();
        for (k, t) in self.triangles.iter().enumerate() {
            let root = uf.find(t[0] as usize);
            let c = *index.entry(root).or_insert_with(|| {
                out.push(Vec::new());
                out.len() - 1
            });
            out[c].push(k);
        }
        out
    }

    /// The combinatorial and metric checks of this mesh.
    pub fn check(&self) -> MeshCheck {
        MeshCheck::of(self)
    }
}

/// One connected component (triangles joined through shared edges).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Component {
    /// Triangles in the component.
    pub triangles: usize,
    /// Vertices the component's triangles use.
    pub vertices: usize,
    /// Distinct edges of the component's triangles.
    pub edges: usize,
    /// χ = V − E + F of the component.
    pub euler_characteristic: i64,
    /// (2 − χ)/2 for a closed orientable component; `None` when the component is not closed.
    pub genus: Option<i64>,
    /// The component's signed volume by the divergence theorem.
    pub volume: f64,
}

/// What [`TriMesh::check`] finds: each property a number or a flag, never an assertion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshCheck {
    /// Vertices used by some triangle.
    pub vertices: usize,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Distinct (undirected) edges.
    pub edges: usize,
    /// Edges with one incident triangle.
    pub boundary_edges: usize,
    /// Edges with more than two incident triangles.
    pub nonmanifold_edges: usize,
    /// Interior edges whose two triangles run them in the same direction.
    pub misoriented_edges: usize,
    /// Vertices whose incident triangles form more than one fan (pinched), or none closing up.
    pub nonmanifold_vertices: usize,
    /// Triangles with a repeated vertex index or zero area.
    pub degenerate_triangles: usize,
    /// Every edge in exactly two triangles.
    pub watertight: bool,
    /// Watertight, and every vertex link one cycle.
    pub two_manifold: bool,
    /// Every edge run once in each direction.
    pub oriented: bool,
    /// The connected components, with their genus and volume.
    pub components: Vec<Component>,
    /// Signed volume by the divergence theorem (positive for an outward mesh).
    pub volume: f64,
    /// Total surface area.
    pub area: f64,
    /// The box around the vertices, or `None` for an empty mesh.
    pub bounding_box: Option<BoundingBox>,
}

impl MeshCheck {
    /// The genus of each component (`None` where it is not closed).
    pub fn genera(&self) -> Vec<Option<i64>> {
        self.components.iter().map(|c| c.genus).collect()
    }

    /// Watertight, 2-manifold and oriented.
    pub fn is_closed_manifold(&self) -> bool {
        self.watertight && self.two_manifold && self.oriented && self.degenerate_triangles == 0
    }

    /// Checks `mesh`: edge and vertex manifoldness, orientation, components and their genus.
    pub fn of(mesh: &TriMesh) -> MeshCheck {
        let n = mesh.positions.len();
        // Directed edge (a, b) → how many triangles run it.
        let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
        let mut degenerate = 0;
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let [a, b, c] = *tri;
            let [pa, pb, pc] = mesh.corners(t);
            if a == b || b == c || c == a || (pb - pa).cross(pc - pa).length_squared() == 0.0 {
                degenerate += 1;
            }
            for (u, v) in [(a, b), (b, c), (c, a)] {
                *directed.entry((u, v)).or_default() += 1;
            }
        }
        let mut undirected: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
        for (&(u, v), &k) in &directed {
            let entry = undirected.entry((u.min(v), u.max(v))).or_default();
            if u < v {
                entry.0 += k;
            } else {
                entry.1 += k;
            }
        }
        let (mut boundary, mut nonmanifold, mut misoriented) = (0, 0, 0);
        for &(fwd, back) in undirected.values() {
            match fwd + back {
                1 => boundary += 1,
                2 if fwd != 1 => misoriented += 1,
                2 => {}
                _ => nonmanifold += 1,
            }
        }
        let watertight = boundary == 0 && nonmanifold == 0;

        // Vertex links: around each vertex, the triangles' opposite edges (b → c for corner a)
        // must chain into exactly one cycle.
        let mut link: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n];
        for &[a, b, c] in &mesh.triangles {
            link[a as usize].push((b, c));
            link[b as usize].push((c, a));
            link[c as usize].push((a, b));
        }
        let nonmanifold_vertices = link
            .iter()
            .filter(|l| !l.is_empty() && !is_single_cycle(l))
            .count();

        // Components by union–find over vertices of triangles.
        let mut uf = UnionFind::new(n);
        for &[a, b, c] in &mesh.triangles {
            uf.union(a as usize, b as usize);
            uf.union(a as usize, c as usize);
        }
        let mut index: HashMap<usize, usize> = HashMap::new();
        let mut comps: Vec<(usize, usize, usize, f64)> = Vec::new(); // tris, verts, edges, volume
        let mut comp_of = |root: usize, comps: &mut Vec<(usize, usize, usize, f64)>| {
            let next = comps.len();
            let k = *index.entry(root).or_insert(next);
            if k == comps.len() {
                comps.push((0, 0, 0, 0.0));
            }
            k
        };
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let k = comp_of(uf.find(tri[0] as usize), &mut comps);
            let [a, b, c] = mesh.corners(t);
            comps[k].0 += 1;
            comps[k].3 += a.dot(b.cross(c)) / 6.0;
        }
        let mut used = vec![false; n];
        for tri in &mesh.triangles {
            for &v in tri {
                used[v as usize] = true;
            }
        }
        for (v, _) in used.iter().enumerate().filter(|(_, u)| **u) {
            let k = comp_of(uf.find(v), &mut comps);
            comps[k].1 += 1;
        }
        for &(u, _) in undirected.keys() {
            let k = comp_of(uf.find(u as usize), &mut comps);
            comps[k].2 += 1;
        }
        let closed = watertight && nonmanifold_vertices == 0 && misoriented == 0;
        let components = comps
            .into_iter()
            .map(|(triangles, vertices, edges, volume)| {
                let chi = vertices as i64 - edges as i64 + triangles as i64;
                Component {
                    triangles,
                    vertices,
                    edges,
                    euler_characteristic: chi,
                    genus: (closed && chi % 2 == 0).then_some((2 - chi) / 2),
                    volume,
                }
            })
            .collect();
        MeshCheck {
            vertices: used.iter().filter(|u| **u).count(),
            triangles: mesh.triangles.len(),
            edges: undirected.len(),
            boundary_edges: boundary,
            nonmanifold_edges: nonmanifold,
            misoriented_edges: misoriented,
            nonmanifold_vertices,
            degenerate_triangles: degenerate,
            watertight,
            two_manifold: watertight && nonmanifold_vertices == 0,
            oriented: misoriented == 0 && nonmanifold == 0,
            components,
            volume: mesh.volume(),
            area: mesh.area(),
            bounding_box: mesh.bounding_box(),
        }
    }
}

/// Whether directed edges form exactly one cycle (each start and each end once).
fn is_single_cycle(edges: &[(u32, u32)]) -> bool {
    let mut next: HashMap<u32, u32> = HashMap::with_capacity(edges.len());
    for &(u, v) in edges {
        if next.insert(u, v).is_some() {
            return false;
        }
    }
    let start = edges[0].0;
    let mut at = start;
    for step in 1..=edges.len() {
        match next.get(&at) {
            Some(&v) => at = v,
            None => return false,
        }
        if at == start {
            return step == edges.len();
        }
    }
    false
}

/// Union–find with path halving.
pub struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    /// n singleton sets, 0 … n − 1.
    pub fn new(n: usize) -> UnionFind {
        UnionFind {
            parent: (0..n).collect(),
        }
    }

    /// The representative of x's set (the smallest element of the set).
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    /// Merges the sets of a and b.
    pub fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetrahedron() -> TriMesh {
        TriMesh::new(
            vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
    }

    #[test]
    fn tetrahedron_is_a_closed_sphere() {
        let c = tetrahedron().check();
        assert!(c.is_closed_manifold(), "{c:?}");
        assert_eq!(c.genera(), vec![Some(0)]);
        assert!((c.volume - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn flipped_triangle_and_hole_are_found() {
        let mut m = tetrahedron();
        m.triangles[0] = [0, 1, 2];
        let c = m.check();
        assert!(c.watertight && !c.oriented);
        assert_eq!(c.misoriented_edges, 3);
        m.triangles.pop();
        let c = m.check();
        assert!(!c.watertight);
        assert_eq!(c.boundary_edges, 3);
        assert_eq!(c.genera(), vec![None]);
    }

    #[test]
    fn two_tetrahedra_touching_at_a_vertex_are_pinched() {
        let mut m = tetrahedron();
        let mut other = tetrahedron();
        other.transform(-1.0, DVec3::ZERO);
        // Reflect back to outward orientation after the point reflection (det −1).
        for t in &mut other.triangles {
            t.swap(1, 2);
        }
        m.append(&other);
        // Weld the two origins.
        let shift = 4;
        for t in &mut m.triangles {
            for v in t.iter_mut() {
                if *v == shift {
                    *v = 0;
                }
            }
        }
        let c = m.check();
        assert!(c.watertight && c.oriented);
        assert_eq!(c.nonmanifold_vertices, 1);
        assert!(!c.two_manifold);
    }
}
