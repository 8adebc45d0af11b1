//! Flag charts on a verified space model: the base surface of a recursive target (#27 §2,
//! docs/design.md §6).
//!
//! Each map face of the model, cut out along the map's edges, is laid out by Tutte's method in a
//! regular p-gon: its map vertices at the corners, its boundary at arc-length positions along
//! the sides, so the two faces of an edge put each of its points at the same place of the side.
//! A flag's chart is then the triangle (centre M, corner N, side midpoint O) of its face's
//! polygon, and a point of the chart goes to space through the face's layout. The base group's
//! flags are matched with the model's by the involutions a, b, c that `verify` rebuilds
//! (docs/design.md §9), from a model flag whose triangle M, N, O turns counter-clockwise seen
//! from outside, the orientation the doubled mesh gives the identity flag.

use crate::group::{Group, IDENTITY};
use crate::verify::SurfaceCells;
use crate::verify::topology::{FanError, Fans};
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// Why a space model gives no flag charts.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// The model's mesh or its edges are not a closed oriented surface cut by a map.
    #[error("the base model is not a map on a closed surface: {0}")]
    Surface(#[from] FanError),
    /// A face cut out by the edges is not a disk bounded by one cycle.
    #[error("face {0} of the base model is not a disk bounded by one cycle of map edges")]
    FaceNotDisk(usize),
    /// The model's flags are not the base group's: counts or a relator differ.
    #[error("the base model's {model} flags are not the {group} flags of the base map")]
    NotTheMap {
        /// Flags rebuilt from the model.
        model: usize,
        /// |G| of the base map.
        group: usize,
    },
}

/// A point of a chart counts as inside a layout triangle down to this barycentric coordinate:
/// points on a shared side lie on it to rounding, and a negative coordinate this small moves
/// the point by far less than a mesh step.
const INSIDE: f64 = -1e-9;

/// Tutte's sweeps stop after this many even when not converged: the relaxation (SOR, ω =
/// [`RELAXATION`]) converges in a few hundred sweeps on faces of thousands of vertices.
const MOST_SWEEPS: usize = 20_000;

/// The over-relaxation factor of Tutte's sweeps.
const RELAXATION: f64 = 1.8;

/// The charts of every flag of the base group on the base's space model.
pub struct FlagCharts {
    /// Chart triangle [M, N, O] of every base flag, in its face's polygon (z = 0).
    corners: Vec<[DVec3; 3]>,
    /// The face layout of every base flag.
    face_of_flag: Vec<u32>,
    faces: Vec<FaceLayout>,
}

/// One map face laid out in the regular polygon: its own copy of every mesh vertex it holds
/// (a vertex the face's boundary passes twice has two), in the plane and in space.
struct FaceLayout {
    plane: Vec<DVec2>,
    space: Vec<DVec3>,
    normals: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    grid: LocateGrid,
}

/// The model flag (edge, end, side) as `verify` numbers it.
fn model_flag(edge: usize, end: usize, side: usize) -> usize {
    4 * edge + 2 * end + side
}

impl FlagCharts {
    /// The charts of `group`'s flags on the surface `positions`, `cells` (a verified model of
    /// the map whose flag group `group` is).
    pub fn new(
        group: &Group,
        positions: &[[f64; 3]],
        cells: &SurfaceCells,
    ) -> Result<FlagCharts, ChartError> {
        let surface = OrientedSurface::of(positions, cells);
        let fans = Fans::new(positions.len(), &surface.triangles, &cells.edges)?;
        fans.check_ends()?;
        let face_of_triangle = fans.cut_faces().face_of_triangle;
        let cut = CutIndex::of(&surface, &cells.edges, &face_of_triangle);
        let mut faces = Vec::new();
        let mut model_charts = vec![None; 4 * cells.edges.len()];
        for face in 0..cut.faces {
            let outline = cut.outline(face, &surface, &cells.edges)?;
            for (flag, chart) in outline.flag_charts() {
                model_charts[flag] = Some((face as u32, chart));
            }
            faces.push(outline.layout(&surface));
        }
        let involutions =
            crate::verify::involutions(cells, &fans).map_err(|_| not_the_map(group, cells))?;
        let model_of = match_flags(group, &involutions, &model_charts)
            .ok_or_else(|| not_the_map(group, cells))?;
        let (corners, face_of_flag) = model_of
            .iter()
            .map(|&f| {
                let (face, chart) = model_charts[f].expect("every model flag lies in a face");
                (chart, face)
            })
            .unzip();
        Ok(FlagCharts {
            corners,
            face_of_flag,
            faces,
        })
    }

    /// The number of flags charted: |G| of the base.
    pub fn flag_count(&self) -> usize {
        self.corners.len()
    }

    /// Chart triangle [M, N, O] of flag g.
    pub fn corners(&self, g: u32) -> [DVec3; 3] {
        self.corners[g as usize]
    }

    /// The space point and unit normal at chart point `x` of flag g.
    pub fn to_space(&self, x: DVec3, g: u32) -> (DVec3, DVec3) {
        self.faces[self.face_of_flag[g as usize] as usize].to_space(DVec2::new(x.x, x.y))
    }
}

fn not_the_map(group: &Group, cells: &SurfaceCells) -> ChartError {
    ChartError::NotTheMap {
        model: 4 * cells.edges.len(),
        group: group.order(),
    }
}

/// The base model scaled to the unit sphere's area (4π), so that lengths of the doubled mesh
/// mean what they mean on a genus-0 base, with its triangles turned outward.
struct OrientedSurface {
    space: Vec<DVec3>,
    normals: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    /// The mean length of a map edge in space: every chart polygon's side, so that lengths in
    /// a chart are about those on the surface (a chopped corner's rim and the walls' offset
    /// are compared).
    edge_length: f64,
}

impl OrientedSurface {
    fn of(positions: &[[f64; 3]], cells: &SurfaceCells) -> OrientedSurface {
        let points: Vec<DVec3> = positions.iter().map(|&p| DVec3::from_array(p)).collect();
        let area: f64 = cells
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i as usize]);
                (b - a).cross(c - a).length() / 2.0
            })
            .sum();
        let scale = (4.0 * std::f64::consts::PI / area.max(f64::MIN_POSITIVE)).sqrt();
        let space: Vec<DVec3> = points.iter().map(|&p| p * scale).collect();
        let inward = crate::verify::chiral::enclosed_volume(positions, &cells.triangles) < 0.0;
        let triangles: Vec<[u32; 3]> = cells
            .triangles
            .iter()
            .map(|&[a, b, c]| if inward { [a, c, b] } else { [a, b, c] })
            .collect();
        let mut normals = vec![DVec3::ZERO; space.len()];
        for t in &triangles {
            let [a, b, c] = t.map(|i| space[i as usize]);
            let n = (b - a).cross(c - a);
            for &v in t {
                normals[v as usize] += n;
            }
        }
        let normals = normals.into_iter().map(|n| n.normalize_or_zero()).collect();
        let edge_length = cells
            .edges
            .iter()
            .flat_map(|p| p.windows(2))
            .map(|w| space[w[0] as usize].distance(space[w[1] as usize]))
            .sum::<f64>()
            / cells.edges.len().max(1) as f64;
        OrientedSurface {
            space,
            normals,
            triangles,
            edge_length,
        }
    }
}

/// The mesh cut along the map's edges: every triangle corner's copy of its vertex in its face
/// (corners joined across uncut mesh edges are one copy), and the cut mesh edges.
struct CutIndex {
    faces: usize,
    face_of_triangle: Vec<u32>,
    /// Copy of the vertex at corner i of triangle t: `copy[3 t + i]`, numbered within its face.
    copy: Vec<u32>,
    copies_in_face: Vec<u32>,
    /// Undirected mesh edge → (map edge, segment index) of the cut along it.
    cuts: HashMap<(u32, u32), (usize, usize)>,
    /// Whether each mesh vertex is a map vertex (an end of some edge's polyline).
    map_vertex: Vec<bool>,
}

fn undirected(v: u32, w: u32) -> (u32, u32) {
    (v.min(w), v.max(w))
}

impl CutIndex {
    fn of(surface: &OrientedSurface, edges: &[Vec<u32>], face_of_triangle: &[u32]) -> CutIndex {
        let tris = &surface.triangles;
        let mut cuts = HashMap::new();
        for (j, polyline) in edges.iter().enumerate() {
            for (i, pair) in polyline.windows(2).enumerate() {
                cuts.insert(undirected(pair[0], pair[1]), (j, i));
            }
        }
        let half_edges: HashMap<(u32, u32), usize> = tris
            .iter()
            .enumerate()
            .flat_map(|(t, tri)| (0..3).map(move |i| ((tri[i], tri[(i + 1) % 3]), t)))
            .collect();
        let corner_of = |t: usize, v: u32| 3 * t + tris[t].iter().position(|&x| x == v).unwrap();
        let mut parent: Vec<usize> = (0..3 * tris.len()).collect();
        for (t, tri) in tris.iter().enumerate() {
            for i in 0..3 {
                let (v, w) = (tri[i], tri[(i + 1) % 3]);
                if cuts.contains_key(&undirected(v, w)) {
                    continue;
                }
                let u = half_edges[&(w, v)];
                union(&mut parent, 3 * t + i, corner_of(u, v));
                union(&mut parent, 3 * t + (i + 1) % 3, corner_of(u, w));
            }
        }
        let faces = face_of_triangle
            .iter()
            .map(|&f| f as usize + 1)
            .max()
            .unwrap_or(0);
        let mut copies_in_face = vec![0u32; faces];
        let mut number: HashMap<usize, u32> = HashMap::new();
        let copy = (0..3 * tris.len())
            .map(|k| {
                let root = find(&mut parent, k);
                let face = face_of_triangle[k / 3] as usize;
                *number.entry(root).or_insert_with(|| {
                    copies_in_face[face] += 1;
                    copies_in_face[face] - 1
                })
            })
            .collect();
        let mut map_vertex = vec![false; surface.space.len()];
        for p in edges {
            map_vertex[p[0] as usize] = true;
            map_vertex[p[p.len() - 1] as usize] = true;
        }
        CutIndex {
            faces,
            face_of_triangle: face_of_triangle.to_vec(),
            copy,
            copies_in_face,
            cuts,
            map_vertex,
        }
    }

    /// The face's triangles over its own vertex copies, and its boundary split into sides at
    /// the map vertices.
    fn outline(
        &self,
        face: usize,
        surface: &OrientedSurface,
        edges: &[Vec<u32>],
    ) -> Result<FaceOutline, ChartError> {
        let count = self.copies_in_face[face] as usize;
        let mut vertex = vec![u32::MAX; count];
        let mut triangles = Vec::new();
        let mut next = vec![None; count];
        for (t, tri) in surface.triangles.iter().enumerate() {
            if self.face_of_triangle[t] as usize != face {
                continue;
            }
            let local = [0, 1, 2].map(|i| self.copy[3 * t + i]);
            for i in 0..3 {
                vertex[local[i] as usize] = tri[i];
                let (v, w) = (tri[i], tri[(i + 1) % 3]);
                if self.cuts.contains_key(&undirected(v, w)) {
                    let slot = &mut next[local[i] as usize];
                    if slot.is_some() {
                        return Err(ChartError::FaceNotDisk(face));
                    }
                    *slot = Some(local[(i + 1) % 3]);
                }
            }
            triangles.push(local);
        }
        let is_end = |v: u32| self.map_vertex[v as usize];
        let start = (0..count)
            .find(|&c| next[c].is_some() && is_end(vertex[c]))
            .ok_or(ChartError::FaceNotDisk(face))?;
        let mut cycle = vec![start as u32];
        let mut at = start;
        while let Some(n) = next[at] {
            if n as usize == start {
                break;
            }
            if cycle.len() > count {
                return Err(ChartError::FaceNotDisk(face));
            }
            cycle.push(n);
            at = n as usize;
        }
        let on_cycle = cycle.len();
        if next.iter().filter(|n| n.is_some()).count() != on_cycle || next[at].is_none() {
            return Err(ChartError::FaceNotDisk(face));
        }
        let sides = self.sides(&cycle, &vertex, edges);
        let radius = surface.edge_length / 2.0 / (std::f64::consts::PI / sides.len() as f64).sin();
        Ok(FaceOutline {
            vertex,
            triangles,
            sides,
            radius,
        })
    }

    /// The boundary cycle cut at its map vertices: each side's copies from corner to corner,
    /// its map edge, and whether it runs along the edge's direction.
    fn sides(&self, cycle: &[u32], vertex: &[u32], edges: &[Vec<u32>]) -> Vec<Side> {
        let mut sides: Vec<Side> = Vec::new();
        for (i, &c) in cycle.iter().enumerate() {
            let following = cycle[(i + 1) % cycle.len()];
            if self.map_vertex[vertex[c as usize] as usize] {
                let (edge, segment) =
                    self.cuts[&undirected(vertex[c as usize], vertex[following as usize])];
                let forward = segment == 0
                    && edges[edge][0] == vertex[c as usize]
                    && edges[edge][1] == vertex[following as usize];
                sides.push(Side {
                    copies: vec![c],
                    edge,
                    forward,
                });
            } else {
                sides
                    .last_mut()
                    .expect("the cycle starts at a map vertex")
                    .copies
                    .push(c);
            }
        }
        for k in 0..sides.len() {
            let corner = sides[(k + 1) % sides.len()].copies[0];
            sides[k].copies.push(corner);
        }
        sides
    }
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

fn union(parent: &mut [usize], x: usize, y: usize) {
    let (rx, ry) = (find(parent, x), find(parent, y));
    parent[rx.max(ry)] = rx.min(ry);
}

/// One side of a face's polygon: its vertex copies from corner k to corner k + 1 (both
/// included), the map edge along it, and whether the edge's polyline runs the same way.
struct Side {
    copies: Vec<u32>,
    edge: usize,
    forward: bool,
}

/// A face cut out: the mesh vertex of each of its copies, its triangles, its polygon's sides
/// and the polygon's circumradius.
struct FaceOutline {
    vertex: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    sides: Vec<Side>,
    radius: f64,
}

impl FaceOutline {
    /// Corner k of the face's regular polygon, counter-clockwise (the boundary cycle runs with
    /// the face on its left). Every face's polygon is the same, so all charts are congruent.
    fn corner(&self, k: usize) -> DVec2 {
        let angle = 2.0 * std::f64::consts::PI * k as f64 / self.sides.len() as f64;
        DVec2::new(angle.cos(), angle.sin()) * self.radius
    }

    /// The model flags of this face with their chart triangles: on side k, the edge's flags of
    /// this side (0 when the face is left of the edge's direction) at its two ends.
    fn flag_charts(&self) -> Vec<(usize, [DVec3; 3])> {
        let p = self.sides.len();
        let mut out = Vec::new();
        for (k, side) in self.sides.iter().enumerate() {
            let (at_k, at_next) = (self.corner(k), self.corner((k + 1) % p));
            let mid = (at_k + at_next) / 2.0;
            let chart = |n: DVec2| [DVec3::ZERO, n.extend(0.0), mid.extend(0.0)];
            let side_index = if side.forward { 0 } else { 1 };
            // The edge's end 0 is its polyline's first vertex: at corner k when forward.
            let (end0, end1) = if side.forward {
                (at_k, at_next)
            } else {
                (at_next, at_k)
            };
            out.push((model_flag(side.edge, 0, side_index), chart(end0)));
            out.push((model_flag(side.edge, 1, side_index), chart(end1)));
        }
        out
    }

    /// Tutte's layout of the face: the boundary at arc-length positions along the polygon's
    /// sides, every other copy at the mean of its neighbours.
    fn layout(&self, surface: &OrientedSurface) -> FaceLayout {
        let p = self.sides.len();
        let count = self.vertex.len();
        let space: Vec<DVec3> = self
            .vertex
            .iter()
            .map(|&v| surface.space[v as usize])
            .collect();
        let mut plane = vec![DVec2::ZERO; count];
        let mut pinned = vec![false; count];
        for (k, side) in self.sides.iter().enumerate() {
            let (from, to) = (self.corner(k), self.corner((k + 1) % p));
            let lengths: Vec<f64> = side
                .copies
                .windows(2)
                .map(|w| space[w[0] as usize].distance(space[w[1] as usize]))
                .collect();
            let total: f64 = lengths.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            let mut run = 0.0;
            for (i, &c) in side.copies.iter().enumerate() {
                plane[c as usize] = from.lerp(to, run / total);
                pinned[c as usize] = true;
                run += lengths.get(i).copied().unwrap_or(0.0);
            }
        }
        tutte(&mut plane, &pinned, &self.triangles, &space);
        let normals = self
            .vertex
            .iter()
            .map(|&v| surface.normals[v as usize])
            .collect();
        let grid = LocateGrid::new(&plane, &self.triangles);
        FaceLayout {
            plane,
            space,
            normals,
            triangles: self.triangles.clone(),
            grid,
        }
    }
}

/// Every unpinned point moved to the weighted mean of its neighbours until none moves. The
/// weights are Floater's mean-value weights of the face in space, which keep the layout an
/// embedding (the boundary is convex) and near conformal: uniform weights crowded a face's
/// fine parts into slivers whose grid cells then folded in space.
fn tutte(plane: &mut [DVec2], pinned: &[bool], triangles: &[[u32; 3]], space: &[DVec3]) {
    let mut weights: Vec<HashMap<u32, f64>> = vec![HashMap::new(); plane.len()];
    for t in triangles {
        for i in 0..3 {
            let (v, a, b) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
            let (p, pa, pb) = (space[v as usize], space[a as usize], space[b as usize]);
            let (da, db) = (pa - p, pb - p);
            let angle = da.angle_between(db);
            let half_tan = (angle / 2.0).tan();
            for (w, d) in [(a, da), (b, db)] {
                *weights[v as usize].entry(w).or_default() +=
                    half_tan / d.length().max(f64::MIN_POSITIVE);
            }
        }
    }
    // (vertex, its neighbours with their weights, the weights' sum) for every free vertex.
    type Star = (usize, Vec<(usize, f64)>, f64);
    let stars: Vec<Star> = (0..plane.len())
        .filter(|&v| !pinned[v])
        .map(|v| {
            let mut star: Vec<(usize, f64)> =
                weights[v].iter().map(|(&w, &x)| (w as usize, x)).collect();
            // Hash order would change the sweeps' rounding from run to run.
            star.sort_unstable_by_key(|s| s.0);
            let total = star.iter().map(|s| s.1).sum();
            (v, star, total)
        })
        .collect();
    for _ in 0..MOST_SWEEPS {
        let mut moved: f64 = 0.0;
        for (v, star, total) in &stars {
            let mean = star.iter().map(|&(w, x)| plane[w] * x).sum::<DVec2>() / *total;
            let step = (mean - plane[*v]) * RELAXATION;
            plane[*v] += step;
            moved = moved.max(step.length_squared());
        }
        if moved < crate::tolerance::TUTTE_CONVERGED {
            break;
        }
    }
}

impl FaceLayout {
    fn to_space(&self, x: DVec2) -> (DVec3, DVec3) {
        let (t, weights) = self.grid.locate(x, &self.plane, &self.triangles);
        let tri = self.triangles[t];
        let point = (0..3)
            .map(|i| self.space[tri[i] as usize] * weights[i])
            .sum();
        let normal = (0..3)
            .map(|i| self.normals[tri[i] as usize] * weights[i])
            .sum::<DVec3>()
            .normalize_or_zero();
        (point, normal)
    }
}

/// Barycentric coordinates of x in the plane triangle (a, b, c); None when it is degenerate.
fn barycentric(x: DVec2, [a, b, c]: [DVec2; 3]) -> Option<[f64; 3]> {
    let area = (b - a).perp_dot(c - a);
    if area.abs() < f64::MIN_POSITIVE {
        return None;
    }
    let u = (b - x).perp_dot(c - x) / area;
    let v = (c - x).perp_dot(a - x) / area;
    Some([u, v, 1.0 - u - v])
}

/// Triangles of a face's layout by the cells of a square grid their bounding boxes meet.
struct LocateGrid {
    origin: DVec2,
    cell: f64,
    size: usize,
    cells: Vec<Vec<u32>>,
}

impl LocateGrid {
    fn new(plane: &[DVec2], triangles: &[[u32; 3]]) -> LocateGrid {
        let (lo, hi) = plane.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let size = ((triangles.len() as f64).sqrt().ceil() as usize).max(1);
        let cell = ((hi - lo).max_element() / size as f64).max(f64::MIN_POSITIVE);
        let mut grid = LocateGrid {
            origin: lo,
            cell,
            size,
            cells: vec![Vec::new(); size * size],
        };
        for (t, tri) in triangles.iter().enumerate() {
            let corners = tri.map(|v| plane[v as usize]);
            let (a, b) = (
                grid.cell_of(corners[0].min(corners[1]).min(corners[2])),
                grid.cell_of(corners[0].max(corners[1]).max(corners[2])),
            );
            for i in a.0..=b.0 {
                for j in a.1..=b.1 {
                    grid.cells[i * size + j].push(t as u32);
                }
            }
        }
        grid
    }

    fn cell_of(&self, x: DVec2) -> (usize, usize) {
        let at = |c: f64| ((c / self.cell).floor().max(0.0) as usize).min(self.size - 1);
        let d = x - self.origin;
        (at(d.x), at(d.y))
    }

    /// The triangle holding x, with x's weights in it: the one where x is deepest inside among
    /// those of x's cell (x on a shared side is in both), or of every cell when x is outside
    /// them all by more than rounding.
    fn locate(&self, x: DVec2, plane: &[DVec2], triangles: &[[u32; 3]]) -> (usize, [f64; 3]) {
        let (i, j) = self.cell_of(x);
        let deepest = |candidates: &mut dyn Iterator<Item = usize>| {
            candidates
                .filter_map(|t| {
                    barycentric(x, triangles[t].map(|v| plane[v as usize])).map(|w| (t, w))
                })
                .max_by(|a, b| min3(a.1).total_cmp(&min3(b.1)))
        };
        let found = deepest(&mut self.cells[i * self.size + j].iter().map(|&t| t as usize));
        let (t, w) = match found {
            Some(f) if min3(f.1) >= INSIDE => f,
            _ => deepest(&mut (0..triangles.len())).expect("a face has a triangle"),
        };
        // Outside every triangle only by rounding, or past a sliver: clamp onto the nearest.
        let clamped = w.map(|c| c.max(0.0));
        let sum: f64 = clamped.iter().sum();
        (t, clamped.map(|c| c / sum))
    }
}

fn min3(w: [f64; 3]) -> f64 {
    w[0].min(w[1]).min(w[2])
}

/// The model flag of every base flag: the identity at a model flag whose chart triangle turns
/// counter-clockwise, then g·s at involution s of g's flag. None unless this is a bijection
/// under which every generator acts as its involution.
fn match_flags(
    group: &Group,
    involutions: &[Vec<usize>; 3],
    charts: &[Option<(u32, [DVec3; 3])>],
) -> Option<Vec<usize>> {
    if charts.len() != group.order() || charts.iter().any(|c| c.is_none()) {
        return None;
    }
    let turns_left = |f: usize| {
        let [m, n, o] = charts[f].unwrap().1;
        (n - m).cross(o - m).z > 0.0
    };
    let start = (0..charts.len()).find(|&f| turns_left(f))?;
    let mut model_of = vec![usize::MAX; group.order()];
    model_of[IDENTITY as usize] = start;
    let mut queue = std::collections::VecDeque::from([IDENTITY]);
    while let Some(g) = queue.pop_front() {
        for s in 0..3u8 {
            let (h, f) = (
                group.right(g, s),
                involutions[s as usize][model_of[g as usize]],
            );
            if model_of[h as usize] == usize::MAX {
                model_of[h as usize] = f;
                queue.push_back(h);
            } else if model_of[h as usize] != f {
                return None;
            }
        }
    }
    let mut seen = vec![false; charts.len()];
    for &f in &model_of {
        if f == usize::MAX || std::mem::replace(&mut seen[f], true) {
            return None;
        }
    }
    Some(model_of)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;

    /// Two flags across a side put the side's points at the same place in space, from their
    /// own charts: its two corners and the points between them. On every genus-2 reflexible
    /// map with a space model, over every flag and side.
    #[test]
    fn neighbouring_flags_agree_on_their_shared_side() {
        let catalogue = Catalogue::shipped();
        let mut charted = 0;
        for base in catalogue.maps_with_duals(2, 2) {
            if base.is_chiral() {
                continue;
            }
            let Ok(model) = crate::mapping::model::base_model(base) else {
                continue;
            };
            let group = RegularMap::build(base).unwrap().group;
            let charts = FlagCharts::new(&group, &model.positions, &model.cells).unwrap();
            for g in 0..group.order() as u32 {
                for s in 0..3u8 {
                    let h = group.right(g, s);
                    let (from, to) = ((s as usize + 2) % 3, s as usize);
                    for w in [0.0, 0.3, 0.5, 1.0] {
                        let at = |f: u32| {
                            let t = charts.corners(f);
                            charts.to_space(t[from].lerp(t[to], w), f).0
                        };
                        let gap = at(g).distance(at(h));
                        assert!(gap < 1e-9, "{}: flags {g}, {h} at {w}: {gap}", base.name());
                    }
                }
            }
            charted += 1;
        }
        assert!(charted >= 2, "only {charted} genus-2 maps charted");
    }
}
