//! Cutting the laid-out mesh along the map: every mesh triangle clipped against the map's face
//! polygons near it. Faces are convex polygons with straight sides in the Klein model (map edges
//! are geodesics), so each piece is exact; piece vertices are named by what they lie on — a mesh
//! vertex, a point of a mesh edge, or a map vertex inside a triangle — so pieces sharing a point
//! share a vertex.

use super::layout::{from_klein, to_klein};
use crate::geometry::{Complex, Geometry, Isometry, Triangle, locate};
use crate::group::{Element, Group};
use std::collections::HashMap;

const EPS: f64 = 1e-9;

/// A face polygon of the map's tiling (Poincaré disk, cached; clipped in a local Klein frame),
/// counter-clockwise: its corners alternate
/// edge midpoints O and vertices N; `sides[i]` is the flag whose c-side runs from corner i to i+1.
#[derive(Clone, Debug)]
pub struct FacePolygon {
    pub corners: Vec<Complex>,
    pub sides: Vec<Element>,
    /// Which corners are map vertices (N) rather than edge midpoints (O).
    pub is_vertex: Vec<bool>,
}

/// Where a piece vertex lies, naming it across triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PiecePoint {
    /// A vertex of the mesh.
    Mesh(u32),
    /// On mesh edge (u, v) at parameter t from u (u < v).
    OnEdge(u32, u32, f64),
    /// Inside a mesh triangle: a map vertex, at this Klein point.
    Inside(Complex),
}

/// A convex piece of one mesh triangle inside one map face.
#[derive(Clone, Debug)]
pub struct Piece {
    pub triangle: usize,
    /// The map flag whose triangle holds the piece's centre.
    pub flag: Element,
    pub points: Vec<PiecePoint>,
    /// Barycentric coordinates of each point in the mesh triangle.
    pub weights: Vec<[f64; 3]>,
    /// For the edge from point i to i+1: the flag whose c-side (map edge) it lies on.
    pub on_map_edge: Vec<Option<Element>>,
    /// Points that are map vertices.
    pub map_vertex: Vec<bool>,
    /// The mesh triangle runs clockwise in the plane (pieces always run counter-clockwise).
    pub reversed: bool,
}

/// The map's tiling near the laid-out region, with face polygons cached by face centre.
pub struct Tiling<'a> {
    group: &'a Group,
    triangle: Triangle,
    faces: HashMap<(i64, i64), FacePolygon>,
}

fn key(z: Complex) -> (i64, i64) {
    ((z.re * 1e8).round() as i64, (z.im * 1e8).round() as i64)
}

fn cross(o: Complex, a: Complex, b: Complex) -> f64 {
    (a.re - o.re) * (b.im - o.im) - (a.im - o.im) * (b.re - o.re)
}

impl<'a> Tiling<'a> {
    pub fn new(group: &'a Group, p: u32, q: u32) -> Self {
        Tiling {
            group,
            triangle: Triangle::new(p, q),
            faces: HashMap::new(),
        }
    }

    /// The flag whose triangle holds a disk point, and that triangle's transform.
    pub fn locate(&self, z: Complex) -> Option<(Element, Isometry)> {
        let l = locate(&self.triangle, z)?;
        Some((l.flag(self.group), l.transform))
    }

    /// The face polygon around the face centre of the triangle (flag f, transform t).
    fn face(&mut self, f: Element, t: Isometry) -> (i64, i64) {
        let centre = key(to_klein(t.apply(self.triangle.m)));
        if self.faces.contains_key(&centre) {
            return centre;
        }
        let tri = &self.triangle;
        let p = tri.p as usize;
        let (mut g, mut tr) = (f, t);
        let mut corners = Vec::with_capacity(2 * p);
        let mut sides = Vec::with_capacity(2 * p);
        let mut is_vertex = Vec::with_capacity(2 * p);
        // Around M: flags f, f·b, f·ba, …; each c-side joins its triangle's N and O.
        for i in 0..2 * p {
            let (n, o) = (tr.apply(tri.n), tr.apply(tri.o));
            // Even steps run O → N, odd steps N → O, so consecutive sides share a corner.
            if i % 2 == 0 {
                corners.push(o);
                is_vertex.push(false);
            } else {
                corners.push(n);
                is_vertex.push(true);
            }
            sides.push(g);
            let s = if i % 2 == 0 { 1 } else { 0 };
            g = self.group.right(g, s);
            tr = tr.compose(&tri.reflection(s));
        }
        let area: f64 = (0..corners.len())
            .map(|i| {
                let (a, b) = (corners[i], corners[(i + 1) % corners.len()]);
                cross(Complex::ZERO, to_klein(a), to_klein(b))
            })
            .sum();
        if area < 0.0 {
            // Reverse, keeping side i between corners i and i+1.
            corners.reverse();
            is_vertex.reverse();
            sides.reverse();
            sides.rotate_left(1);
        }
        self.faces.insert(
            centre,
            FacePolygon {
                corners,
                sides,
                is_vertex,
            },
        );
        centre
    }

    /// Faces of the triangles sharing a corner with the face of a point: the face itself and
    /// every face meeting it along an edge or at a vertex.
    fn faces_near(&mut self, z: Complex) -> Vec<(i64, i64)> {
        let Some((f, t)) = self.locate(z) else {
            return Vec::new();
        };
        let tri = self.triangle.clone();
        let (p, q) = (tri.p as usize, tri.q as usize);
        let mut out = Vec::new();
        let (mut g, mut tr) = (f, t);
        for i in 0..2 * p {
            // Around each N of the face, the q faces there.
            let (mut h, mut th) = (g, tr);
            for j in 0..2 * q {
                let k = self.face(h, th);
                if !out.contains(&k) {
                    out.push(k);
                }
                let s = if j % 2 == 0 { 2 } else { 1 };
                h = self.group.right(h, s);
                th = th.compose(&tri.reflection(s));
            }
            let s = if i % 2 == 0 { 1 } else { 0 };
            g = self.group.right(g, s);
            tr = tr.compose(&tri.reflection(s));
        }
        out
    }

    /// Clips a mesh triangle (vertex ids and Klein positions) against the faces near it.
    ///
    /// The clipping runs in a Klein frame centred on the triangle: near the disk's rim triangles
    /// and faces shrink to a few 1e-5 in global Klein coordinates, where fixed tolerances would
    /// let neighbouring faces overlap.
    pub fn split(&mut self, triangle: usize, ids: [u32; 3], global: [Complex; 3]) -> Vec<Piece> {
        let mut candidates = Vec::new();
        let centroid = (global[0] + global[1] + global[2]).scale(1.0 / 3.0);
        for z in [global[0], global[1], global[2], centroid] {
            for k in self.faces_near(from_klein(z)) {
                if !candidates.contains(&k) {
                    candidates.push(k);
                }
            }
        }
        let to_local = Geometry::Hyperbolic.to_origin(from_klein(centroid));
        let to_global = to_local.inverse();
        let local = |disk: Complex| to_klein(to_local.apply(disk));
        let klein = global.map(|k| local(from_klein(k)));
        let back = |k: Complex| to_klein(to_global.apply(from_klein(k)));
        let orientation = cross(klein[0], klein[1], klein[2]).signum();
        let whole = polygon_area(&klein).abs();
        let mut pieces = Vec::new();
        let mut covered = 0.0;
        let mut tried: Vec<(i64, i64)> = Vec::new();
        // A stretched triangle can reach past the faces around its corners: grow the candidate
        // faces by the neighbours of every face it meets until the pieces cover it.
        while !candidates.is_empty() {
            let mut met = Vec::new();
            for k in std::mem::take(&mut candidates) {
                tried.push(k);
                let mut face = self.faces[&k].clone();
                for c in &mut face.corners {
                    *c = local(*c);
                }
                let mut poly: Vec<Complex> = if orientation > 0.0 {
                    klein.to_vec()
                } else {
                    vec![klein[0], klein[2], klein[1]]
                };
                let n = face.corners.len();
                for i in 0..n {
                    let (a, b) = (face.corners[i], face.corners[(i + 1) % n]);
                    poly = clip(&poly, a, b);
                    if poly.len() < 3 {
                        break;
                    }
                }
                if poly.len() < 3 || polygon_area(&poly) < 1e-14 {
                    continue;
                }
                let centre = poly
                    .iter()
                    .fold(Complex::ZERO, |s, &z| s + z)
                    .scale(1.0 / poly.len() as f64);
                let Some((flag, _)) = self.locate(from_klein(back(centre))) else {
                    continue;
                };
                covered += polygon_area(&poly);
                met.push(back(centre));
                let mut piece = describe(triangle, ids, klein, flag, &poly, &face, &back);
                piece.reversed = orientation < 0.0;
                pieces.push(piece);
            }
            if covered >= whole * (1.0 - 1e-9) {
                break;
            }
            for z in met {
                for k in self.faces_near(from_klein(z)) {
                    if !tried.contains(&k) && !candidates.contains(&k) {
                        candidates.push(k);
                    }
                }
            }
        }
        pieces
    }
}

/// Keeps the part of a convex polygon on the left of the line a → b (Sutherland–Hodgman).
fn clip(poly: &[Complex], a: Complex, b: Complex) -> Vec<Complex> {
    let side = |z: Complex| cross(a, b, z);
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (cur, next) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sc, sn) = (side(cur), side(next));
        if sc >= -EPS {
            out.push(cur);
        }
        if (sc >= -EPS) != (sn >= -EPS) {
            let t = sc / (sc - sn);
            out.push(cur + (next - cur).scale(t));
        }
    }
    out.dedup_by(|x, y| (*x - *y).abs() < EPS);
    while out.len() > 1 && (out[0] - out[out.len() - 1]).abs() < EPS {
        out.pop();
    }
    out
}

fn polygon_area(poly: &[Complex]) -> f64 {
    (0..poly.len())
        .map(|i| cross(Complex::ZERO, poly[i], poly[(i + 1) % poly.len()]))
        .sum::<f64>()
        / 2.0
}

/// Barycentric coordinates of z in the triangle.
fn barycentric(k: [Complex; 3], z: Complex) -> [f64; 3] {
    let d = cross(k[0], k[1], k[2]);
    let w0 = cross(z, k[1], k[2]) / d;
    let w1 = cross(k[0], z, k[2]) / d;
    [w0, w1, 1.0 - w0 - w1]
}

fn on_segment(z: Complex, a: Complex, b: Complex) -> bool {
    let ab = b - a;
    let len = ab.abs();
    if len < EPS {
        return false;
    }
    let t = ((z - a).re * ab.re + (z - a).im * ab.im) / (len * len);
    t > -1e-7 && t < 1.0 + 1e-7 && cross(a, b, z).abs() / len < 1e-8
}

/// Names the points of a clipped piece and marks the edges that lie on map edges.
fn describe(
    triangle: usize,
    ids: [u32; 3],
    klein: [Complex; 3],
    flag: Element,
    poly: &[Complex],
    face: &FacePolygon,
    to_global: &dyn Fn(Complex) -> Complex,
) -> Piece {
    let mut points = Vec::with_capacity(poly.len());
    let mut weights = Vec::with_capacity(poly.len());
    let mut map_vertex = Vec::with_capacity(poly.len());
    for &z in poly {
        let w = barycentric(klein, z);
        let near = |i: usize| w[i] > 1.0 - 1e-7;
        let point = if let Some(i) = (0..3).find(|&i| near(i)) {
            PiecePoint::Mesh(ids[i])
        } else if let Some(i) = (0..3).find(|&i| w[i].abs() < 1e-7) {
            // On the edge opposite corner i, between the other two; the parameter is the
            // fraction of hyperbolic length, which the pairings preserve (Klein ratios do not).
            let (a, b) = ((i + 1) % 3, (i + 2) % 3);
            let g = crate::geometry::Geometry::Hyperbolic;
            let (za, zb, zz) = (from_klein(klein[a]), from_klein(klein[b]), from_klein(z));
            let t = g.distance(za, zz) / g.distance(za, zb);
            if ids[a] < ids[b] {
                PiecePoint::OnEdge(ids[a], ids[b], t)
            } else {
                PiecePoint::OnEdge(ids[b], ids[a], 1.0 - t)
            }
        } else {
            PiecePoint::Inside(to_global(z))
        };
        let is_n = face
            .corners
            .iter()
            .zip(&face.is_vertex)
            .any(|(&c, &v)| v && (c - z).abs() < 1e-8);
        points.push(point);
        weights.push(w);
        map_vertex.push(is_n);
    }
    let n = poly.len();
    let on_map_edge = (0..n)
        .map(|i| {
            // A whole map edge runs N → O → N′ across two sides of the face polygon.
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let m = face.corners.len();
            (0..m)
                .filter(|&o| !face.is_vertex[o])
                .find(|&o| {
                    let (c, d) = (face.corners[(o + m - 1) % m], face.corners[(o + 1) % m]);
                    on_segment(a, c, d) && on_segment(b, c, d)
                })
                .map(|o| face.sides[o])
        })
        .collect();
    Piece {
        triangle,
        flag,
        points,
        weights,
        on_map_edge,
        map_vertex,
        reversed: false,
    }
}
