//! Cutting the laid-out mesh along the map: every mesh triangle clipped against the map's face
//! polygons near it. Faces are convex polygons with straight sides in the Klein model (map edges
//! are geodesics), so each piece is exact; piece vertices are named by what they lie on — a mesh
//! vertex, a point of a mesh edge, or a map vertex inside a triangle — so pieces sharing a point
//! share a vertex.

use super::layout::{from_klein, to_klein};
use crate::geometry::{Complex, Geometry, Isometry, Triangle, locate};
use crate::group::{Element, Group};
use crate::tiles::MapTiles;
use crate::tolerance::{
    BOUND_SLACK, COVERED, EXACT_ZERO, NEIGHBOUR_REACH, ON_SEGMENT, PIECE_POINT_KEY,
    SAME_FACE_CENTRE, SEGMENT_END, SIDE_GAP, SPLIT_EPS,
};
use std::collections::HashMap;

const EPS: f64 = SPLIT_EPS;

/// A face polygon of the map's tiling (Poincaré disk, cached; clipped in a local Klein frame),
/// counter-clockwise: its corners alternate
/// edge midpoints O and vertices N; `sides[i]` is the flag whose c-side runs from corner i to i+1.
#[derive(Clone, Debug)]
pub struct FacePolygon {
    /// The polygon's corners in the Poincaré disk, counter-clockwise.
    pub corners: Vec<Complex>,
    /// For each corner i, the flag whose c-side (map edge) runs from corner i to corner i + 1.
    pub sides: Vec<Element>,
    /// Which corners are map vertices (N) rather than edge midpoints (O).
    pub is_vertex: Vec<bool>,
    /// The face centre M (Poincaré disk).
    pub centre: Complex,
    /// A Euclidean disk of the Poincaré disk holding the face: the hyperbolic disk about its
    /// centre through its farthest corner.
    pub bound: Bound,
}

/// A Euclidean disk in the Poincaré disk, to tell cheaply that two shapes cannot meet.
#[derive(Clone, Copy, Debug)]
pub struct Bound {
    /// The disk's Euclidean centre in the Poincaré disk.
    pub centre: Complex,
    /// The disk's Euclidean radius.
    pub radius: f64,
}

impl Bound {
    /// The hyperbolic disk of radius `rho` about `c`, which is a Euclidean disk in this model:
    /// its diameter along the ray through c runs between the points rho either side of c.
    fn hyperbolic(c: Complex, rho: f64) -> Bound {
        let (r, t) = (c.abs(), (rho / 2.0).tanh());
        let (near, far) = ((r - t) / (1.0 - r * t), (r + t) / (1.0 + r * t));
        let direction = if r > 0.0 {
            c.scale(1.0 / r)
        } else {
            Complex::new(1.0, 0.0)
        };
        Bound {
            centre: direction.scale((near + far) / 2.0),
            radius: (far - near) / 2.0,
        }
    }

    /// The hyperbolic disk about `c` through the farthest of `points`: it holds their convex
    /// hull, since hyperbolic disks are convex.
    fn around(c: Complex, points: &[Complex]) -> Bound {
        let g = Geometry::Hyperbolic;
        let reach = points.iter().map(|&z| g.distance(c, z)).fold(0.0, f64::max);
        Bound::hyperbolic(c, reach)
    }

    /// Whether the disks may meet; the relative slack covers rounding.
    fn may_meet(&self, other: &Bound) -> bool {
        let reach = (self.radius + other.radius) * (1.0 + BOUND_SLACK);
        (self.centre - other.centre).abs() <= reach
    }
}

/// Where a piece vertex lies, naming it across triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PiecePoint {
    /// A vertex of the mesh.
    Mesh(u32),
    /// On mesh edge (u, v) at parameter t from u (u < v).
    OnEdge(u32, u32, f64),
    /// Inside a mesh triangle: a map vertex, at this disk point (far out, distinct Klein points
    /// round alike).
    Inside(Complex),
}

/// A convex piece of one mesh triangle inside one map face.
#[derive(Clone, Debug)]
pub struct Piece {
    /// The mesh triangle the piece was cut from.
    pub triangle: usize,
    /// The map flag whose triangle holds the piece's centre.
    pub flag: Element,
    /// The piece's corners, counter-clockwise, each named by how it was made.
    pub points: Vec<PiecePoint>,
    /// Barycentric coordinates of each point in the mesh triangle, in a Klein frame: each
    /// piece's share of the triangle.
    pub weights: Vec<[f64; 3]>,
    /// Where each point goes on the triangle in space, as barycentric coordinates read from
    /// hyperbolic lengths (`surface_weights_of`), as the points on its sides are.
    pub surface_weights: Vec<[f64; 3]>,
    /// For the edge from point i to i+1: the flag whose c-side (map edge) it lies on.
    pub on_map_edge: Vec<Option<Element>>,
    /// Points that are map vertices.
    pub map_vertex: Vec<bool>,
    /// The mesh triangle runs clockwise in the plane (pieces always run counter-clockwise).
    pub reversed: bool,
}

/// The map's tiling near the laid-out region, with face polygons cached by face centre.
pub struct Tiling<'a> {
    tiles: MapTiles<'a>,
    triangle: Triangle,
    faces: HashMap<FaceKey, FacePolygon>,
    /// The faces sharing a corner with each face, once found: a face of {38,38} has about 1400
    /// of them, too many to walk for every mesh triangle.
    neighbourhoods: HashMap<FaceKey, Vec<(FaceKey, Bound)>>,
}

/// A face of the tiling, by its centre's disk coordinates rounded to 1e-8.
type FaceKey = (i64, i64);

fn key(z: Complex) -> FaceKey {
    (
        (z.re * PIECE_POINT_KEY).round() as i64,
        (z.im * PIECE_POINT_KEY).round() as i64,
    )
}

fn cross(o: Complex, a: Complex, b: Complex) -> f64 {
    (a.re - o.re) * (b.im - o.im) - (a.im - o.im) * (b.re - o.re)
}

impl<'a> Tiling<'a> {
    /// An empty tiling of the (p, q) map `group`, whose faces are found and cached as needed.
    pub fn new(group: &'a Group, p: u32, q: u32) -> Self {
        Tiling::on(MapTiles::flags(group), p, q)
    }

    /// An empty tiling of any (p, q) map's triangles (a chiral map's darts too).
    pub fn on(tiles: MapTiles<'a>, p: u32, q: u32) -> Self {
        Tiling {
            tiles,
            triangle: Triangle::new(p, q),
            faces: HashMap::new(),
            neighbourhoods: HashMap::new(),
        }
    }

    /// The flag whose triangle holds a disk point, and that triangle's transform.
    pub fn locate(&self, z: Complex) -> Option<(Element, Isometry)> {
        let l = locate(&self.triangle, z)?;
        Some((self.tiles.walk(0, &l.word.0), l.transform))
    }

    /// The image of `z` under the symmetry of the tiling whose element is `element`, given
    /// `near`, an approximate image (the symmetry's matrix applied to z). A product of rotations
    /// about far cone points is good only to about 1e-5 far out in the disk; the image taken
    /// through the triangle of the wanted flag is as good as `locate`. None when no triangle of
    /// that flag lies next to `near`.
    pub fn carry(&self, element: Element, z: Complex, near: Complex) -> Option<Complex> {
        let from = locate(&self.triangle, z)?;
        let wanted = self.tiles.act(element, self.tiles.walk(0, &from.word.0));
        let start = locate(&self.triangle, near)?;
        let tri = &self.triangle;
        let g = Geometry::Hyperbolic;
        // Triangles whose centre lies within a triangle's diameter of `near` are its neighbours.
        let reach = g.distance(tri.m, tri.n).max(g.distance(tri.m, tri.o)) + NEIGHBOUR_REACH;
        let mut frontier = vec![(self.tiles.walk(0, &start.word.0), start.transform)];
        let mut seen = std::collections::HashSet::from([frontier[0].0]);
        while let Some((f, t)) = frontier.pop() {
            if f == wanted {
                return Some(t.apply(from.base_point));
            }
            for s in 0..3 {
                let next = (self.tiles.neighbour(f, s), t.compose(&tri.reflection(s)));
                if g.distance(next.1.apply(tri.centre), near) < reach && seen.insert(next.0) {
                    frontier.push(next);
                }
            }
        }
        None
    }

    /// An orientation-preserving symmetry of the tiling taking the base triangle next to `z`,
    /// with its element g: it takes the triangle of flag f to that of g·f.
    pub fn rotation_near(&self, z: Complex) -> Option<(Element, Isometry)> {
        let (flag, transform) = self.locate(z)?;
        let (flag, transform) = if transform.is_reflection() {
            // One reflection more: the neighbouring triangle across side a.
            (
                self.tiles.neighbour(flag, 0),
                transform.compose(&self.triangle.reflection(0)),
            )
        } else {
            (flag, transform)
        };
        Some((self.tiles.carrying(0, flag), transform))
    }

    /// The corner (M, N or O) of the tiling nearest a point: where a cone point of the
    /// alignment lies, recomputed from its triangle.
    pub fn corner_near(&self, z: Complex) -> Option<Complex> {
        let l = locate(&self.triangle, z)?;
        let g = Geometry::Hyperbolic;
        [self.triangle.m, self.triangle.n, self.triangle.o]
            .map(|c| l.transform.apply(c))
            .into_iter()
            .min_by(|a, b| g.distance(*a, z).total_cmp(&g.distance(*b, z)))
    }

    /// The key of the face centred at `m`. Keyed in the disk: far out, neighbouring faces' Klein
    /// centres lie closer than the key. A face already met within rounding of `m` keeps its key:
    /// two walks to one face can round to neighbouring keys, and the face would be cut twice.
    fn key_of_centre(&self, m: Complex) -> FaceKey {
        let (x, y) = key(m);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let k = (x + dx, y + dy);
                if self
                    .faces
                    .get(&k)
                    .is_some_and(|f| (f.centre - m).abs() < SAME_FACE_CENTRE)
                {
                    return k;
                }
            }
        }
        (x, y)
    }

    /// The face polygon around the face centre of the triangle (flag f, transform t).
    fn face(&mut self, f: Element, t: Isometry) -> FaceKey {
        let m = t.apply(self.triangle.m);
        let centre = self.key_of_centre(m);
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
            g = self.tiles.neighbour(g, s);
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
        let bound = Bound::around(m, &corners);
        self.faces.insert(
            centre,
            FacePolygon {
                corners,
                sides,
                is_vertex,
                centre: m,
                bound,
            },
        );
        centre
    }

    /// The face of a point, with every face sharing a corner with it (itself included) found
    /// and kept in `neighbourhoods`.
    fn neighbourhood(&mut self, z: Complex) -> Option<FaceKey> {
        let (f, t) = self.locate(z)?;
        let home = self.face(f, t);
        if self.neighbourhoods.contains_key(&home) {
            return Some(home);
        }
        let tri = self.triangle.clone();
        let (p, q) = (tri.p as usize, tri.q as usize);
        let mut near = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let (mut g, mut tr) = (f, t);
        for i in 0..2 * p {
            // Around each N of the face, the q faces there.
            let (mut h, mut th) = (g, tr);
            for j in 0..2 * q {
                let k = self.face(h, th);
                if seen.insert(k) {
                    near.push((k, self.faces[&k].bound));
                }
                let s = if j % 2 == 0 { 2 } else { 1 };
                h = self.tiles.neighbour(h, s);
                th = th.compose(&tri.reflection(s));
            }
            let s = if i % 2 == 0 { 1 } else { 0 };
            g = self.tiles.neighbour(g, s);
            tr = tr.compose(&tri.reflection(s));
        }
        self.neighbourhoods.insert(home, near);
        Some(home)
    }

    /// Adds to `into` the faces sharing a corner with the face of `z` that may meet `bound` and
    /// are not in `skip`.
    fn faces_near(&mut self, z: Complex, bound: &Bound, skip: &[FaceKey], into: &mut Vec<FaceKey>) {
        let Some(home) = self.neighbourhood(z) else {
            return;
        };
        for &(k, b) in &self.neighbourhoods[&home] {
            if b.may_meet(bound) && !skip.contains(&k) && !into.contains(&k) {
                into.push(k);
            }
        }
    }

    /// Clips a mesh triangle (vertex ids and Poincaré disk positions) against the faces near it.
    /// Disk positions, as the layout holds them: 11 units out the round trip through Klein
    /// coordinates would move a point by about 2e-7 along its radius.
    ///
    /// Each face is clipped in a Klein frame centred on that face, where it has its natural size
    /// and fixed tolerances mean the same everywhere: a long thin triangle (near a corner of the
    /// layout) can reach many units away from its centroid, and in a frame centred there the
    /// faces at its far end shrink below the clipping tolerances. Coverage and the barycentric
    /// weights are measured in one frame per triangle, centred on its centroid.
    pub fn split(&mut self, triangle: usize, ids: [u32; 3], disk: [Complex; 3]) -> Vec<Piece> {
        let mut candidates = Vec::new();
        // The centroid only picks faces and a frame, so the Klein mean is precise enough.
        let centroid = from_klein(
            disk.map(to_klein)
                .iter()
                .fold(Complex::ZERO, |s, &k| s + k)
                .scale(1.0 / 3.0),
        );
        // A face whose bound misses the triangle's cannot meet it.
        let bound = Bound::around(centroid, &disk);
        for z in [disk[0], disk[1], disk[2], centroid] {
            self.faces_near(z, &bound, &[], &mut candidates);
        }
        let to_local = Geometry::Hyperbolic.to_origin(centroid);
        let klein = disk.map(|z| to_klein(to_local.apply(z)));
        let orientation = cross(klein[0], klein[1], klein[2]).signum();
        let whole = polygon_area(&klein).abs();
        let mut pieces = Vec::new();
        let mut covered = 0.0;
        let mut tried: Vec<FaceKey> = Vec::new();
        // A stretched triangle can reach past the faces around its corners: grow the candidate
        // faces by the neighbours of every face it meets until the pieces cover it.
        while !candidates.is_empty() {
            let mut met = Vec::new();
            for k in std::mem::take(&mut candidates) {
                tried.push(k);
                let face = &self.faces[&k];
                let to_face = Geometry::Hyperbolic.to_origin(face.centre);
                let from_face = to_face.inverse();
                let corners: Vec<Complex> = face
                    .corners
                    .iter()
                    .map(|&c| to_klein(to_face.apply(c)))
                    .collect();
                let framed = disk.map(|z| to_klein(to_face.apply(z)));
                let corner = |i: usize| Cut {
                    z: framed[i],
                    sides: 0b111 & !(1 << i),
                };
                let order = if orientation > 0.0 {
                    [0, 1, 2]
                } else {
                    [0, 2, 1]
                };
                let mut poly: Vec<Cut> = order.map(corner).to_vec();
                let n = corners.len();
                for i in 0..n {
                    poly = clip(&poly, corners[i], corners[(i + 1) % n]);
                    if poly.len() < 3 {
                        break;
                    }
                }
                let cut = poly;
                let poly: Vec<Complex> = cut.iter().map(|c| c.z).collect();
                if poly.len() < 3 || polygon_area(&poly) < EXACT_ZERO {
                    continue;
                }
                let to_disk = |k: Complex| from_face.apply(from_klein(k));
                let centre = poly
                    .iter()
                    .fold(Complex::ZERO, |s, &z| s + z)
                    .scale(1.0 / poly.len() as f64);
                let Some((flag, _)) = self.locate(to_disk(centre)) else {
                    continue;
                };
                let local: Vec<Complex> = poly
                    .iter()
                    .map(|&z| to_klein(to_local.apply(to_disk(z))))
                    .collect();
                covered += polygon_area(&local);
                met.push(to_klein(to_disk(centre)));
                let frame = Frame {
                    triangle: framed,
                    corners: &corners,
                    to_disk: &to_disk,
                };
                let mut piece = describe(triangle, ids, &frame, flag, &cut, klein, &local, face);
                piece.reversed = orientation < 0.0;
                pieces.push(piece);
            }
            if covered >= whole * (1.0 - COVERED) && sides_covered(&pieces, ids) {
                break;
            }
            for z in met {
                self.faces_near(from_klein(z), &bound, &tried, &mut candidates);
            }
        }
        pieces
    }
}

/// Whether the pieces' points along each side of the mesh triangle reach from one corner to the
/// other without a gap. The area alone, summed in one frame, can read whole while the faces along
/// a needle's far stretch are still missing (one reaching 8.9 units from a corner 11.3 out, 1e-5
/// wide there, lacked four faces and read 1 + 2e-7).
fn sides_covered(pieces: &[Piece], ids: [u32; 3]) -> bool {
    (0..3).all(|c| {
        let (a, b) = (ids[(c + 1) % 3], ids[(c + 2) % 3]);
        let (lo, hi) = (a.min(b), a.max(b));
        let mut spans: Vec<(f64, f64)> = pieces
            .iter()
            .filter_map(|piece| {
                let ts: Vec<f64> = piece
                    .points
                    .iter()
                    .filter_map(|point| match *point {
                        PiecePoint::OnEdge(u, v, t) if (u, v) == (lo, hi) => Some(t),
                        PiecePoint::Mesh(v) if v == lo => Some(0.0),
                        PiecePoint::Mesh(v) if v == hi => Some(1.0),
                        _ => None,
                    })
                    .collect();
                let span = ts
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(s, e), &t| (s.min(t), e.max(t)));
                (ts.len() >= 2).then_some(span)
            })
            .collect();
        spans.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut reach = 0.0f64;
        for (start, end) in spans {
            if start > reach + SIDE_GAP {
                return false;
            }
            reach = reach.max(end);
        }
        reach >= 1.0 - SIDE_GAP
    })
}

/// A point of a piece being cut, with the sides of the mesh triangle it lies on (bit c: the side
/// opposite corner c). The sides are known from how the point was made, not measured: in a
/// sliver triangle a point on one long side is also within any tolerance of the other.
#[derive(Clone, Copy, Debug)]
struct Cut {
    z: Complex,
    sides: u8,
}

/// Keeps the part of a convex polygon on the left of the line a → b (Sutherland–Hodgman).
/// Points within EPS of the line are kept as they are; new points are made only where an edge
/// runs from strictly one side to strictly the other, so no point is made twice.
fn clip(poly: &[Cut], a: Complex, b: Complex) -> Vec<Cut> {
    let side = |z: Complex| cross(a, b, z);
    let class = |s: f64| {
        if s > EPS {
            1
        } else if s < -EPS {
            -1
        } else {
            0
        }
    };
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (cur, next) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sc, sn) = (side(cur.z), side(next.z));
        let (cc, cn) = (class(sc), class(sn));
        if cc >= 0 {
            out.push(cur);
        }
        if cc * cn < 0 {
            let t = sc / (sc - sn);
            out.push(Cut {
                z: cur.z + (next.z - cur.z).scale(t),
                // On a side of the triangle only if the edge it cuts runs along that side.
                sides: cur.sides & next.sides,
            });
        }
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

/// Barycentric coordinates of z in the Klein triangle `k` that agree with the sides' parameters,
/// fractions of hyperbolic length: z lies on the geodesic from corner 0 to a point q of the
/// opposite side, a fraction s of that side's length from corner 1, and a fraction u of the
/// geodesic's length from corner 0. Klein barycentrics do not agree with the sides: three edges
/// of a map vertex of R14.1 crossed a stretched mesh edge within 2 µm of each other 28 µm from
/// where the vertex was placed, and the pieces between those edges folded over their neighbours.
fn surface_weights_of(k: [Complex; 3], z: Complex) -> [f64; 3] {
    let g = Geometry::Hyperbolic;
    let d = z - k[0];
    let side = k[2] - k[1];
    let across = side.re * d.im - side.im * d.re;
    if d.abs() < EPS || across.abs() < EXACT_ZERO {
        return barycentric(k, z);
    }
    let lambda = -cross(k[1], k[2], k[0]) / across;
    let q = k[0] + d.scale(lambda);
    let ratio = |a: Complex, b: Complex, c: Complex| {
        let (a, b, c) = (from_klein(a), from_klein(b), from_klein(c));
        let whole = g.distance(a, c);
        if whole < EXACT_ZERO {
            0.0
        } else {
            (g.distance(a, b) / whole).clamp(0.0, 1.0)
        }
    };
    let s = ratio(k[1], q, k[2]);
    let u = ratio(k[0], z, q);
    [1.0 - u, u * (1.0 - s), u * s]
}

fn on_segment(z: Complex, a: Complex, b: Complex) -> bool {
    let ab = b - a;
    let len = ab.abs();
    if len < EPS {
        return false;
    }
    let t = ((z - a).re * ab.re + (z - a).im * ab.im) / (len * len);
    t > -SEGMENT_END && t < 1.0 + SEGMENT_END && cross(a, b, z).abs() / len < ON_SEGMENT
}

/// A face's clipping frame: the mesh triangle and the face corners in it, and the way back to
/// the disk.
struct Frame<'a> {
    triangle: [Complex; 3],
    corners: &'a [Complex],
    to_disk: &'a dyn Fn(Complex) -> Complex,
}

/// Names the points of a clipped piece and marks the edges that lie on map edges. The piece is
/// named in its face's frame; `local` is the same piece in the triangle's frame (`klein`), which
/// gives the weights.
#[allow(clippy::too_many_arguments)]
fn describe(
    triangle: usize,
    ids: [u32; 3],
    frame: &Frame,
    flag: Element,
    cut: &[Cut],
    klein: [Complex; 3],
    local: &[Complex],
    face: &FacePolygon,
) -> Piece {
    let poly: Vec<Complex> = cut.iter().map(|c| c.z).collect();
    let corners = frame.corners;
    let tri = frame.triangle;
    let mut points = Vec::with_capacity(poly.len());
    let mut weights = Vec::with_capacity(poly.len());
    let mut surface_weights = Vec::with_capacity(poly.len());
    let mut map_vertex = Vec::with_capacity(poly.len());
    for (&Cut { z, sides }, &l) in cut.iter().zip(local) {
        let point = match sides.count_ones() {
            0 => PiecePoint::Inside((frame.to_disk)(z)),
            1 => {
                // On the side opposite corner c, between the other two; the parameter is the
                // fraction of hyperbolic length, which the pairings preserve (Klein ratios do not).
                let c = sides.trailing_zeros() as usize;
                let (a, b) = ((c + 1) % 3, (c + 2) % 3);
                let g = crate::geometry::Geometry::Hyperbolic;
                let (za, zb, zz) = (from_klein(tri[a]), from_klein(tri[b]), from_klein(z));
                let t = g.distance(za, zz) / g.distance(za, zb);
                if ids[a] < ids[b] {
                    PiecePoint::OnEdge(ids[a], ids[b], t)
                } else {
                    PiecePoint::OnEdge(ids[b], ids[a], 1.0 - t)
                }
            }
            _ => {
                // The corner off one side; on all three only if the triangle is degenerate.
                let w = barycentric(tri, z);
                let c = (0..3)
                    .filter(|&c| sides & (1 << c) == 0 || sides == 0b111)
                    .max_by(|&i, &j| w[i].total_cmp(&w[j]))
                    .unwrap_or(0);
                PiecePoint::Mesh(ids[c])
            }
        };
        let is_n = corners
            .iter()
            .zip(&face.is_vertex)
            .any(|(&c, &v)| v && (c - z).abs() < ON_SEGMENT);
        points.push(point);
        weights.push(barycentric(klein, l));
        surface_weights.push(surface_weights_of(tri, z));
        map_vertex.push(is_n);
    }
    let n = poly.len();
    let on_map_edge = (0..n)
        .map(|i| {
            // A whole map edge runs N → O → N′ across two sides of the face polygon.
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let m = corners.len();
            (0..m)
                .filter(|&o| !face.is_vertex[o])
                .find(|&o| {
                    let (c, d) = (corners[(o + m - 1) % m], corners[(o + 1) % m]);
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
        surface_weights,
        on_map_edge,
        map_vertex,
        reversed: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;
    use proptest::prelude::*;

    /// The point at distance `d` from `z` in direction `angle` (seen from z).
    fn step(z: Complex, d: f64, angle: f64) -> Complex {
        let back = Geometry::Hyperbolic.to_origin(z).inverse();
        back.apply(Complex::from_polar((d / 2.0).tanh(), angle))
    }

    /// The mirror image of `z` in the geodesic through `a` and `b`.
    fn mirror(z: Complex, a: Complex, b: Complex) -> Complex {
        let to = Geometry::Hyperbolic.to_origin(a);
        let (b, z) = (to.apply(b), to.apply(z));
        let u = b.scale(1.0 / b.abs());
        to.inverse().apply(u * (z * u.conj()).conj())
    }

    /// The pieces' share of the triangle, from their barycentric weights.
    fn covered(pieces: &[Piece]) -> f64 {
        pieces
            .iter()
            .map(|p| {
                let w: Vec<Complex> = p.weights.iter().map(|w| Complex::new(w[1], w[2])).collect();
                2.0 * polygon_area(&w).abs()
            })
            .sum()
    }

    /// How far a triangle's share of its pieces can be off from the precision of its corners
    /// alone: one ulp of a disk coordinate at its farthest corner, in hyperbolic length, over
    /// its smallest altitude (a corner moved by ε changes the area by about ε × the opposite
    /// side, against an area of half that side × the altitude).
    fn share_precision(z: [Complex; 3]) -> f64 {
        let g = Geometry::Hyperbolic;
        let ulp = z
            .iter()
            .map(|w| 2.0 * f64::EPSILON / (1.0 - w.norm_sqr()))
            .fold(0.0, f64::max);
        let altitude = (0..3)
            .map(|i| {
                // From corner i to the geodesic through corners j and k, in a frame at j.
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let to = g.to_origin(z[j]);
                let (u, v) = (to.apply(z[i]), to.apply(z[k]));
                let sine = (u * v.conj()).im.abs() / (u.abs() * v.abs());
                (g.distance(Complex::ZERO, u).sinh() * sine).asinh()
            })
            .fold(f64::MAX, f64::min);
        ulp / altitude
    }

    /// Where map edges cross the mesh edge (u, v) as seen from one triangle: the parameters of
    /// its points on that edge that end a piece side on a map edge, each once.
    fn crossings(pieces: &[Piece], u: u32, v: u32) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for p in pieces {
            let m = p.points.len();
            for (k, point) in p.points.iter().enumerate() {
                let on_edge =
                    p.on_map_edge[k].is_some() || p.on_map_edge[(k + m - 1) % m].is_some();
                if let PiecePoint::OnEdge(a, b, t) = *point
                    && (a, b) == (u.min(v), u.max(v))
                    && on_edge
                    && !out.iter().any(|&s| (s - t).abs() < 1e-9)
                {
                    out.push(t);
                }
            }
        }
        out.sort_by(f64::total_cmp);
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// A point's place on the triangle in space agrees with the sides' parameters and with
        /// itself in every frame: on a side it is that side's fraction of hyperbolic length, and
        /// the weights of a point just inside a side (a map vertex next to a mesh edge) name it
        /// by hyperbolic lengths, as the Klein barycentrics of a stretched triangle do not: u of
        /// the way from corner 0 to the point s of the way along the opposite side. (Not close
        /// to the side's weights: a long thin triangle turns 1e-7 inward into 1e-5 of weight, as
        /// the geodesic from corner 0 swings along the opposite side. In frames near the
        /// triangle, as `split` measures it: Klein coordinates lose digits far out.)
        #[test]
        fn surface_weights_agree_with_the_sides_in_every_frame(
            far in 0.0f64..1.5,
            angle in 0.0f64..std::f64::consts::TAU,
            lengths in (0.01f64..4.0, 0.01f64..4.0),
            opening in 0.001f64..3.0,
            side in 0usize..3,
            t in 0.0f64..1.0,
            inward in 1e-10f64..1e-7,
            mover in (0.0f64..0.6, 0.0f64..std::f64::consts::TAU),
        ) {
            let g = Geometry::Hyperbolic;
            let a = Complex::from_polar((far / 2.0).tanh(), angle);
            let corners = [a, step(a, lengths.0, 0.3), step(a, lengths.1, 0.3 + opening)];
            let (i, j) = ((side + 1) % 3, (side + 2) % 3);
            // The point a fraction t of the way from one point to another.
            let along = |from: Complex, to: Complex, t: f64| {
                let towards = g.to_origin(from).apply(to);
                step(from, t * g.distance(from, to), towards.arg())
            };
            let on_side = along(corners[i], corners[j], t);
            let inside = along(on_side, corners[side], inward);
            let weights = |z: Complex, frame: &Isometry| {
                surface_weights_of(corners.map(|c| to_klein(frame.apply(c))), to_klein(frame.apply(z)))
            };
            let moved = g.to_origin(Complex::from_polar(mover.0, mover.1));
            let here = weights(on_side, &Isometry::identity(g));
            prop_assert!(here[side].abs() < 1e-9, "off the side by {}", here[side]);
            prop_assert!((here[j] - t).abs() < 1e-7, "{} along the side, not {t}", here[j]);
            let w = weights(on_side, &moved);
            prop_assert!((0..3).all(|k| (w[k] - here[k]).abs() < 1e-5), "{w:?} vs {here:?}");
            let w = weights(inside, &Isometry::identity(g));
            prop_assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            prop_assert!(w.iter().all(|&x| x >= 0.0), "{w:?}");
            let u = 1.0 - w[0];
            let s = if u > 0.0 { w[2] / u } else { 0.0 };
            let named = along(corners[0], along(corners[1], corners[2], s), u);
            prop_assert!(g.distance(named, inside) < 1e-8, "{w:?} name a point {:e} away", g.distance(named, inside));
        }

        /// Long thin triangles reaching far out into the plane, as the layout makes next to a
        /// far corner of the aligned polygon (R8.1's reaches 11.4): each is covered exactly by
        /// its pieces, and two triangles sharing a side see the same map edges cross it, so
        /// every map edge runs on unbroken from one triangle into the next.
        #[test]
        fn needles_are_cut_whole_and_agree_on_their_shared_sides(
            far in 2.0f64..11.4,
            angle in 0.0f64..std::f64::consts::TAU,
            short in 0.05f64..0.6,
            flat in 1.0f64..6.5,
            turn in prop::bool::ANY,
            long in 1.0f64..9.0,
            lean in -0.2f64..0.2,
        ) {
            let map = Catalogue::shipped().find("R8.1").unwrap();
            let r = RegularMap::build(map).unwrap();
            let (p, q) = map.pq();
            let mut tiling = Tiling::new(&r.group, p, q);
            let a = Complex::from_polar((far / 2.0).tanh(), angle);
            // The short side and the long one both run back toward the origin, at an angle of
            // 1e-1 to 3e-7: the layout's needles are flat (R8.1's: 4e-6 at its far corner).
            let toward = Geometry::Hyperbolic.to_origin(a).apply(Complex::ZERO).arg();
            let angle_at_a = if turn { 1.0 } else { -1.0 } * 10f64.powf(-flat);
            let b = step(a, short, toward + lean + angle_at_a);
            let c = step(a, long.min(far + 1.0), toward + lean);
            // Across each side of it; where the mirror image would lie farther out than the
            // layout reaches (double precision in Klein coordinates ends not far beyond), a
            // second needle on the same side, which sees the side's crossings just the same.
            let within = |z: Complex, or: Complex| {
                if Geometry::Hyperbolic.distance(Complex::ZERO, z) <= 11.6 { z } else { or }
            };
            let d = within(mirror(c, a, b), step(a, long / 2.0, toward - lean));
            let e = within(mirror(b, a, c), step(a, short / 2.0, toward + 1.0));
            let cut = |tiling: &mut Tiling, t: usize, ids: [u32; 3], z: [Complex; 3]| {
                let pieces = tiling.split(t, ids, z);
                let share = covered(&pieces);
                // Beyond 1e-4 only by what the corners' own precision leaves open: 11 units out
                // a needle 1e-8 wide is known to a few parts in 1e4 (one ulp there is 1e-11).
                let open = share_precision(z);
                prop_assert!(
                    (share - 1.0).abs() < 1e-4 + 4.0 * open,
                    "triangle {t} covered {share} (its corners' precision: {open:.1e})"
                );
                Ok(pieces)
            };
            let first = cut(&mut tiling, 0, [0, 1, 2], [a, b, c])?;
            let across_short = cut(&mut tiling, 1, [1, 0, 3], [b, a, d])?;
            let across_long = cut(&mut tiling, 2, [2, 0, 4], [c, a, e])?;
            for (other, (u, v)) in [(&across_short, (0, 1)), (&across_long, (0, 2))] {
                let (mine, theirs) = (crossings(&first, u, v), crossings(other, u, v));
                prop_assert_eq!(mine.len(), theirs.len(), "side {}-{}: {:?} vs {:?}", u, v, mine, theirs);
                for (s, t) in mine.iter().zip(&theirs) {
                    prop_assert!((s - t).abs() < 1e-7, "side {}-{}: {} vs {}", u, v, s, t);
                }
            }
        }

        /// However many walks reach a face (around each of its corners, from each face near a
        /// point), it is kept once: no two faces kept have centres nearer than a face's width.
        /// R12.10 is {26,26}, where a face meets some 700 others at its corners.
        #[test]
        fn each_face_near_a_point_is_kept_once(
            which in 0usize..2,
            far in 0.0f64..11.4,
            angle in 0.0f64..std::f64::consts::TAU,
        ) {
            let map = Catalogue::shipped().find(["R8.1", "R12.10"][which]).unwrap();
            let r = RegularMap::build(map).unwrap();
            let (p, q) = map.pq();
            let mut tiling = Tiling::new(&r.group, p, q);
            let z = Complex::from_polar((far / 2.0).tanh(), angle);
            prop_assert!(tiling.neighbourhood(z).is_some());
            let g = Geometry::Hyperbolic;
            let width = g.distance(tiling.triangle.m, tiling.triangle.o);
            let centres: Vec<Complex> = tiling.faces.values().map(|f| f.centre).collect();
            for (i, a) in centres.iter().enumerate() {
                for b in &centres[i + 1..] {
                    prop_assert!(g.distance(*a, *b) > width, "two faces {:e} apart", g.distance(*a, *b));
                }
            }
        }

        /// A hyperbolic disk's Euclidean bound holds every point of it, and is no larger: the
        /// disk's farthest point from the origin lies on the bound's circle.
        #[test]
        fn a_bound_holds_its_hyperbolic_disk_and_no_more(
            far in 0.0f64..11.4,
            angle in 0.0f64..std::f64::consts::TAU,
            rho in 1e-4f64..4.0,
            share in 0.0f64..=1.0,
            towards in 0.0f64..std::f64::consts::TAU,
        ) {
            let c = Complex::from_polar((far / 2.0).tanh(), angle);
            let bound = Bound::hyperbolic(c, rho);
            let z = step(c, rho * share, towards);
            let off = (z - bound.centre).abs() - bound.radius;
            prop_assert!(off <= 1e-9 * bound.radius, "{off:e} outside a bound of {:e}", bound.radius);
            let away = Geometry::Hyperbolic.to_origin(c).apply(Complex::ZERO).arg() + std::f64::consts::PI;
            let rim = (step(c, rho, away) - bound.centre).abs();
            prop_assert!((rim - bound.radius).abs() <= 1e-6 * bound.radius, "rim at {rim:e}, bound {:e}", bound.radius);
        }

        /// A tiling symmetry given by its element and an image 1e-6 off (as a product of
        /// rotations far out gives it) carries a point, and a corner found from a point 1e-6
        /// off, exactly: to the image the symmetry's reflections give one by one.
        #[test]
        fn a_symmetry_carries_a_point_exactly_from_an_image_that_is_off(
            which in 0usize..3,
            word in prop::collection::vec(0u8..3, 0..40),
            r in 0.0f64..3.0,
            angle in 0.0f64..std::f64::consts::TAU,
            off in 0.0f64..std::f64::consts::TAU,
            corner in 0usize..3,
        ) {
            let map = Catalogue::shipped().find(["R3.1", "R8.1", "R10.12'"][which]).unwrap();
            let r_map = RegularMap::build(map).unwrap();
            let (p, q) = map.pq();
            let tiling = Tiling::new(&r_map.group, p, q);
            let tri = &tiling.triangle;
            let element = r_map.group.eval(&crate::group::Word(word.clone()));
            // The image one reflection at a time, innermost first: exact to the last few ulps.
            let image = |z: Complex| word.iter().rev().fold(z, |w, &s| tri.reflection(s).apply(w));
            let z = Complex::from_polar((r / 2.0).tanh(), angle);
            let truth = image(z);
            let g = Geometry::Hyperbolic;
            // Where layouts reach (R8.1's 11.4); farther, a disk coordinate's ulp nears 1e-9.
            prop_assume!(g.distance(Complex::ZERO, truth) < 12.0);
            let near = step(truth, 1e-6, off);
            let carried = tiling.carry(element, z, near);
            prop_assert!(carried.is_some(), "no triangle of the image's flag next to it");
            let error = g.distance(carried.unwrap(), truth);
            prop_assert!(error < 1e-9, "carried {error:e} from the exact image");
            let c = image([tri.m, tri.n, tri.o][corner]);
            let found = tiling.corner_near(step(c, 1e-6, off)).unwrap();
            prop_assert!(g.distance(found, c) < 1e-9, "corner {:e} off", g.distance(found, c));
        }
    }
}
