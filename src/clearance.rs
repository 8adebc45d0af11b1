//! Clearance of a decorated surface at print scale: how close the frame's centre lines come
//! where the map wants them apart. Tubes of radius r fuse where two edges without a common end
//! come within 2r, and a face's hole closes where no point of the face is more than r from its
//! boundary — either changes the frame's genus, whatever the tube construction does; so do two
//! edges with a common end whose tubes part beyond its ball and touch again, and an edge passing
//! the ball of a vertex it does not end at.

use crate::decorated::DecoratedSurface;
use crate::tolerance::DEGENERATE_SEGMENT;
use glam::{DVec3, IVec3};
use serde::Serialize;
use std::collections::HashMap;

/// Where two map edges without a common end come closest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgeGap {
    /// mm between the centre lines.
    pub distance: f64,
    /// The two edges, by index into the surface's edge polylines (smaller first).
    pub edges: [usize; 2],
    /// Midpoint of the closest pair of points.
    pub at: [f64; 3],
    /// Shortest path over the mesh between the two points (through its vertices): near the
    /// distance where faces crowd, far above it where two sheets of the surface pass close.
    pub along_surface: f64,
}

/// The narrowest map face: the largest distance from a point of the face to its boundary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FaceOpening {
    /// mm from the face's most inward point to its boundary edges.
    pub distance: f64,
    /// The face, by its face label.
    pub face: u32,
    /// That point.
    pub at: [f64; 3],
}

/// The two clearances the frame needs, in the surface's units (mm once scaled for the print).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Clearance {
    /// None when every two edges share an end (a single face, say).
    pub edge_gap: Option<EdgeGap>,
    /// The narrowest face opening, or `None` when no face has a boundary edge.
    pub face_opening: Option<FaceOpening>,
}

impl Clearance {
    /// Measures both clearances on the surface, in its own units.
    pub fn of(surface: &DecoratedSurface) -> Clearance {
        Clearance {
            edge_gap: edge_gap(surface),
            face_opening: face_opening(surface),
        }
    }

    /// Largest tube radius the frame keeps its topology with: half the edge gap, and less
    /// than every face's opening.
    pub fn max_tube_radius(&self) -> f64 {
        let gap = self.edge_gap.map_or(f64::INFINITY, |g| g.distance / 2.0);
        let opening = self.face_opening.map_or(f64::INFINITY, |f| f.distance);
        gap.min(opening)
    }

    /// About the smallest print size (measured at `size`) at which tubes of radius `r_tube`
    /// neither fuse nor close a face: clearances grow with the model while tubes keep their
    /// radius (the tube and ball margins of the fit make it approximate).
    pub fn smallest_size(&self, size: f64, r_tube: f64) -> f64 {
        size * (r_tube / self.max_tube_radius()).max(1.0)
    }
}

/// Distance between segments [p0, p1] and [q0, q1], with the closest points.
pub fn segment_distance(p0: DVec3, p1: DVec3, q0: DVec3, q1: DVec3) -> (f64, DVec3, DVec3) {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let eps = DEGENERATE_SEGMENT;
    let (s, t) = if a <= eps && e <= eps {
        (0.0, 0.0)
    } else if a <= eps {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= eps {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            // Closest points of the lines, clamped to the segments (Ericson, §5.1.9).
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s = if denom > eps {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let (x, y) = (p0 + d1 * s, q0 + d2 * t);
    ((x - y).length(), x, y)
}

/// Distance from a point to the segment [a, b].
fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    let l = d.length_squared();
    let s = if l > 0.0 {
        ((p - a).dot(d) / l).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * s)).length()
}

/// A grid key padding, as a fraction of the cell: piece ends and closest points are rounded by
/// a few ulps, so a pair whose closest point lies on a cell boundary could fall one cell beside
/// the piece that holds it; a pad far below any gap keeps it found (a candidate more costs only
/// a distance, so the pad changes no result).
const CELL_PAD: f64 = 1e-9;

/// One straight piece of a map edge's polyline: (edge index, from, to) as mesh vertices.
type Segment = (usize, u32, u32);

/// The grid cells (of side `cell`) that come within `margin` of the segment [a, b], sorted
/// once each: the segment is cut into pieces no longer than a cell and each piece's box,
/// widened by the margin, is walked, so a long segment lands in the cells along it rather than
/// in every cell of its bounding box.
fn cells_near(a: DVec3, b: DVec3, cell: f64, margin: f64, out: &mut Vec<IVec3>) {
    out.clear();
    let key = |x: DVec3| (x / cell).floor().as_ivec3();
    let pieces = ((b - a).length() / cell).ceil().max(1.0);
    let pad = margin + CELL_PAD * cell;
    for k in 0..pieces as usize {
        let (x, y) = (
            a.lerp(b, k as f64 / pieces),
            a.lerp(b, (k + 1) as f64 / pieces),
        );
        let (lo, hi) = (key(x.min(y) - pad), key(x.max(y) + pad));
        for x in lo.x..=hi.x {
            for y in lo.y..=hi.y {
                out.extend((lo.z..=hi.z).map(|z| IVec3::new(x, y, z)));
            }
        }
    }
    out.sort_unstable_by_key(|c| c.to_array());
    out.dedup();
}

/// The closest pair of segments of edges without a common end that are at most `cell` apart:
/// (distance, segment, segment, closest point on each), the first segment smaller; among equal
/// distances the pair first in segment order.
fn closest_within(
    p: &[DVec3],
    segments: &[Segment],
    apart: &impl Fn(usize, usize) -> bool,
    cell: f64,
) -> Option<(f64, usize, usize, DVec3, DVec3)> {
    let ends = |s: &Segment| (p[s.1 as usize], p[s.2 as usize]);
    // The grid as (cell, segment) sorted by cell: looked up by bisection, which is faster here
    // than hashing every cell (a tenth of a model build went to the hasher).
    let mut grid: Vec<([i32; 3], usize)> = Vec::new();
    let mut cells = Vec::new();
    for (i, s) in segments.iter().enumerate() {
        let (a, b) = ends(s);
        cells_near(a, b, cell, 0.0, &mut cells);
        grid.extend(cells.iter().map(|c| (c.to_array(), i)));
    }
    grid.sort_unstable();
    // Pairs within `cell` of each other: the closest point of the second lies in a cell of its
    // own and within `cell` of the first segment.
    let mut best: Option<(f64, usize, usize, DVec3, DVec3)> = None;
    let mut seen: Vec<usize> = Vec::new();
    for (i, s) in segments.iter().enumerate() {
        let (a, b) = ends(s);
        cells_near(a, b, cell, cell, &mut cells);
        seen.clear();
        for c in &cells {
            let c = c.to_array();
            let start = grid.partition_point(|&(k, _)| k < c);
            let here = grid[start..].iter().take_while(|&&(k, _)| k == c);
            seen.extend(here.map(|&(_, j)| j).filter(|&j| j > i));
        }
        seen.sort_unstable();
        seen.dedup();
        for &j in &seen {
            if !apart(s.0, segments[j].0) {
                continue;
            }
            let (c, d) = ends(&segments[j]);
            let (distance, x, y) = segment_distance(a, b, c, d);
            if distance <= cell && best.is_none_or(|g| distance < g.0) {
                best = Some((distance, i, j, x, y));
            }
        }
    }
    best
}

/// The smallest distance between two map edges with no common end vertex: segments are binned
/// in a grid of cells as large as the distance sought, which doubles until a pair is found.
pub fn edge_gap(surface: &DecoratedSurface) -> Option<EdgeGap> {
    let p = &surface.mesh.positions;
    let ends: Vec<[u32; 2]> = surface
        .edges
        .iter()
        .map(|l| [l[0], l[l.len() - 1]])
        .collect();
    let apart = |a: usize, b: usize| {
        let (x, y) = (ends[a], ends[b]);
        !x.iter().any(|v| y.contains(v))
    };
    let segments: Vec<Segment> = surface
        .edges
        .iter()
        .enumerate()
        .flat_map(|(k, l)| l.windows(2).map(move |w| (k, w[0], w[1])))
        .collect();
    let bb = surface.mesh.bounding_box()?;
    let diagonal = DVec3::from_array(bb.size()).length();
    let mut cell = diagonal / 512.0;
    while cell <= 2.0 * diagonal {
        if let Some((distance, i, j, x, y)) = closest_within(p, &segments, &apart, cell) {
            let nearer = |s: usize, x: DVec3| {
                let (_, u, v) = segments[s];
                if (p[u as usize] - x).length() < (p[v as usize] - x).length() {
                    u
                } else {
                    v
                }
            };
            let (u, v) = (nearer(i, x), nearer(j, y));
            let along_surface = (x - p[u as usize]).length()
                + path_length(&surface.mesh, u, v)
                + (y - p[v as usize]).length();
            let (k, l) = (segments[i].0, segments[j].0);
            return Some(EdgeGap {
                distance,
                edges: [k.min(l), k.max(l)],
                at: ((x + y) / 2.0).to_array(),
                along_surface,
            });
        }
        cell *= 2.0;
    }
    None
}

/// Where the tubes of two edges with a common end touch again after parting beyond the ball at
/// that end: the touch closes a loop the map does not have, a handle of the frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Refusion {
    /// Closest distance between the centre lines in the touch (at print scale).
    pub distance: f64,
    /// The two edges with the common end, by index into the edge polylines (smaller first).
    pub edges: [usize; 2],
    /// The point of the first edge there.
    pub at: [f64; 3],
}

/// Every pair of edges with a common end whose tubes touch again away from the balls, closest
/// first. Along each edge, its points within 2·r_tube of the other edge or within the ball's
/// reach of a common end are fused; a run of them that reaches no common end is a touch.
fn refusions(frame: &ScaledFrame) -> Vec<Refusion> {
    let ScaledFrame {
        surface,
        r_tube,
        r_ball,
        ..
    } = *frame;
    let p = |v: u32| frame.at(v);
    let ends = |e: usize| {
        let line = &surface.edges[e];
        [line[0], line[line.len() - 1]]
    };
    let mut at_vertex: HashMap<u32, Vec<usize>> = HashMap::new();
    for e in 0..surface.edges.len() {
        let [u, v] = ends(e);
        at_vertex.entry(u).or_default().push(e);
        if v != u {
            at_vertex.entry(v).or_default().push(e);
        }
    }
    let mut pairs: Vec<(usize, usize)> = at_vertex
        .values()
        .flat_map(|list| {
            list.iter()
                .flat_map(move |&a| list.iter().filter(move |&&b| b != a).map(move |&b| (a, b)))
        })
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    let mut closest: HashMap<[usize; 2], Refusion> = HashMap::new();
    for (a, b) in pairs {
        let common: Vec<u32> = ends(a)
            .into_iter()
            .filter(|v| ends(b).contains(v))
            .collect();
        let balls: Vec<DVec3> = common.iter().map(|&v| p(v)).collect();
        let line = &surface.edges[a];
        let other = BoxedPolyline::of(surface.edges[b].iter().map(|&v| p(v)).collect());
        let reach = r_ball + r_tube;
        // Points along the edge at most half a tube radius apart: a touch shorter than a long
        // segment of the polyline is not missed.
        let mut points = vec![p(line[0])];
        for w in line.windows(2) {
            let (x, y) = (p(w[0]), p(w[1]));
            let steps = ((y - x).length() / (0.5 * r_tube)).ceil().max(1.0) as usize;
            points.extend((1..=steps).map(|k| x.lerp(y, k as f64 / steps as f64)));
        }
        let samples: Vec<(DVec3, f64, bool)> = points
            .into_iter()
            .map(|x| {
                // A sample in no ball counts only within 2r of the other edge; one in a ball
                // counts wherever it is, and its distance may be the run's closest.
                let in_ball = balls.iter().any(|&c| (x - c).length() < reach);
                let within = if in_ball { f64::INFINITY } else { 2.0 * r_tube };
                match other.distance_below(x, within) {
                    Some(d) => (x, d, true),
                    None => (x, f64::INFINITY, in_ball),
                }
            })
            .collect();
        let n = samples.len();
        let (first_common, last_common) = (
            common.contains(&line[0]),
            common.contains(&line[line.len() - 1]),
        );
        let mut i = 0;
        while i < n {
            if !samples[i].2 {
                i += 1;
                continue;
            }
            let start = i;
            while i < n && samples[i].2 {
                i += 1;
            }
            let anchored = (start == 0 && first_common) || (i == n && last_common);
            if anchored {
                continue;
            }
            let (x, d, _) = samples[start..i]
                .iter()
                .copied()
                .min_by(|s, t| s.1.total_cmp(&t.1))
                .expect("a run has a sample");
            let key = [a.min(b), a.max(b)];
            let touch = Refusion {
                distance: d,
                edges: key,
                at: x.to_array(),
            };
            if closest.get(&key).is_none_or(|r| d < r.distance) {
                closest.insert(key, touch);
            }
        }
    }
    let mut out: Vec<Refusion> = closest.into_values().collect();
    out.sort_by(|x, y| {
        x.distance
            .total_cmp(&y.distance)
            .then(x.edges.cmp(&y.edges))
    });
    out
}

/// Segments of a polyline in one box per [`BOX_SEGMENTS`]: a point's distance to the
/// polyline skips every box farther than the nearest segment found, so the pairs of edges at a
/// vertex of high valence (R17.15 has two of valence 68) are not each compared segment by
/// segment along their whole length.
struct BoxedPolyline {
    points: Vec<DVec3>,
    /// Each box's corners, padded by nothing: a point's distance to a box is at most its
    /// distance to any segment in it.
    boxes: Vec<(DVec3, DVec3)>,
}

/// Segments per box of a [`BoxedPolyline`]: small enough that a box hugs its piece of a
/// curved edge, large enough that the boxes are few.
const BOX_SEGMENTS: usize = 8;

impl BoxedPolyline {
    fn of(points: Vec<DVec3>) -> BoxedPolyline {
        let last = points.len().saturating_sub(1);
        let boxes = (0..last)
            .step_by(BOX_SEGMENTS)
            .map(|start| bounds(&points[start..=(start + BOX_SEGMENTS).min(last)]))
            .collect();
        BoxedPolyline { points, boxes }
    }

    /// The distance from `x` to the polyline when it is less than `within` (None otherwise):
    /// the same number as the minimum over every segment.
    fn distance_below(&self, x: DVec3, within: f64) -> Option<f64> {
        let last = self.points.len() - 1;
        let mut best = within;
        for (k, &(lo, hi)) in self.boxes.iter().enumerate() {
            if (lo - x).max(x - hi).max(DVec3::ZERO).length() >= best {
                continue;
            }
            let start = k * BOX_SEGMENTS;
            for i in start..(start + BOX_SEGMENTS).min(last) {
                best = best.min(point_segment_distance(
                    x,
                    self.points[i],
                    self.points[i + 1],
                ));
            }
        }
        (best < within).then_some(best)
    }
}

/// The corners of the box around some points.
fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &x| (lo.min(x), hi.max(x)),
    )
}

/// Where an edge's tube touches the ball of a map vertex that is not one of its ends (closer
/// than r_ball + r_tube), closest first, one per vertex and edge.
fn ball_touches(frame: &ScaledFrame) -> Vec<BallTouch> {
    let surface = frame.surface;
    let p = |v: u32| frame.at(v);
    let reach = frame.r_ball + frame.r_tube;
    let mut out = Vec::new();
    for (e, line) in surface.edges.iter().enumerate() {
        let ends = [line[0], line[line.len() - 1]];
        let points: Vec<DVec3> = line.iter().map(|&v| p(v)).collect();
        let (lo, hi) = bounds(&points);
        for &v in &surface.vertices {
            let x = p(v);
            if ends.contains(&v) || x.cmplt(lo - reach).any() || x.cmpgt(hi + reach).any() {
                continue;
            }
            let distance = points
                .windows(2)
                .map(|w| point_segment_distance(x, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            if distance < reach {
                out.push(BallTouch {
                    distance,
                    edge: e,
                    vertex: v,
                    at: x.to_array(),
                });
            }
        }
    }
    out.sort_by(|x, y| x.distance.total_cmp(&y.distance));
    out
}

/// A surface's frame at print scale: its points scaled, with the tube and ball radii.
#[derive(Clone, Copy)]
struct ScaledFrame<'a> {
    surface: &'a DecoratedSurface,
    scale: f64,
    r_tube: f64,
    r_ball: f64,
}

impl ScaledFrame<'_> {
    fn at(&self, v: u32) -> DVec3 {
        self.surface.mesh.positions[v as usize] * self.scale
    }
}

/// Where the frame's tubes and balls touch as the map's edges and vertices do not: each touch
/// closes a loop the map does not have, so the frame would have a handle too many.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FrameTouches {
    /// Touches of two edges with a common end that meet again beyond its ball.
    pub refusions: Vec<Refusion>,
    /// Edges passing too close to a vertex they do not end at.
    pub balls: Vec<BallTouch>,
}

impl FrameTouches {
    /// The touches of tubes of radius `r_tube` and balls of `r_ball`, the surface scaled by
    /// `scale`.
    pub fn of(surface: &DecoratedSurface, scale: f64, r_tube: f64, r_ball: f64) -> FrameTouches {
        let frame = ScaledFrame {
            surface,
            scale,
            r_tube,
            r_ball,
        };
        FrameTouches {
            refusions: refusions(&frame),
            balls: ball_touches(&frame),
        }
    }

    /// What touches, in a line (None when nothing does).
    pub fn summary(&self) -> Option<String> {
        let mut parts = Vec::new();
        if let Some(r) = self.refusions.first() {
            parts.push(format!(
                "the tubes of {} pairs of edges with a common end touch again away from its ball \
                 (closest: edges {} and {}, {:.2} mm apart)",
                self.refusions.len(),
                r.edges[0],
                r.edges[1],
                r.distance
            ));
        }
        if let Some(b) = self.balls.first() {
            parts.push(format!(
                "{} edges pass the ball of a vertex they do not end at (closest: edge {}, {:.2} mm \
                 from its centre)",
                self.balls.len(),
                b.edge,
                b.distance
            ));
        }
        (!parts.is_empty()).then(|| parts.join("; "))
    }
}

/// An edge passing a map vertex that is not its end closer than tube and ball allow.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BallTouch {
    /// Distance from the vertex to the edge's centre line (at print scale).
    pub distance: f64,
    /// The edge, by index into the edge polylines.
    pub edge: usize,
    /// The vertex as a mesh vertex index.
    pub vertex: u32,
    /// The vertex's position (at print scale).
    pub at: [f64; 3],
}

/// Length of the shortest path from vertex u to vertex v along the mesh's edges (Dijkstra).
fn path_length(mesh: &crate::mesh::TriMesh, u: u32, v: u32) -> f64 {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let mut next: Vec<Vec<u32>> = vec![Vec::new(); mesh.positions.len()];
    for t in &mesh.triangles {
        for i in 0..3 {
            next[t[i] as usize].push(t[(i + 1) % 3]);
            next[t[(i + 1) % 3] as usize].push(t[i]);
        }
    }
    let mut dist = vec![f64::INFINITY; mesh.positions.len()];
    let mut heap = BinaryHeap::new();
    dist[u as usize] = 0.0;
    // Distances as ordered bits: non-negative floats order like their bit patterns.
    heap.push(Reverse((0u64, u)));
    while let Some(Reverse((d, w))) = heap.pop() {
        let d = f64::from_bits(d);
        if w == v {
            return d;
        }
        if d > dist[w as usize] {
            continue;
        }
        for &x in &next[w as usize] {
            let e = d + (mesh.positions[x as usize] - mesh.positions[w as usize]).length();
            if e < dist[x as usize] {
                dist[x as usize] = e;
                heap.push(Reverse((e.to_bits(), x)));
            }
        }
    }
    f64::INFINITY
}

/// The narrowest face: for each face, the largest distance from a corner of its triangles (or
/// a triangle's centroid) to the edges around it; the smallest of those over the faces.
pub fn face_opening(surface: &DecoratedSurface) -> Option<FaceOpening> {
    let p = &surface.mesh.positions;
    let faces = surface.face_count();
    let mut boundary: Vec<Vec<(DVec3, DVec3)>> = vec![Vec::new(); faces];
    for (line, sides) in surface.edges.iter().zip(surface.edge_sides()) {
        let Some((left, right)) = sides else { continue };
        for w in line.windows(2) {
            let s = (p[w[0] as usize], p[w[1] as usize]);
            boundary[left as usize].push(s);
            if right != left {
                boundary[right as usize].push(s);
            }
        }
    }
    let mut points: Vec<Vec<DVec3>> = vec![Vec::new(); faces];
    for (t, tri) in surface.mesh.triangles.iter().enumerate() {
        let c = tri.map(|v| p[v as usize]);
        let list = &mut points[surface.face_of_triangle[t] as usize];
        list.extend(c);
        list.push((c[0] + c[1] + c[2]) / 3.0);
    }
    let mut narrowest: Option<FaceOpening> = None;
    for (f, (segments, points)) in boundary.iter().zip(&points).enumerate() {
        if segments.is_empty() {
            continue;
        }
        let mut widest = (0.0, DVec3::ZERO);
        for &x in points {
            // Only the nearest boundary point matters; stop early once it is nearer than the
            // widest point so far.
            let mut nearest = f64::INFINITY;
            for &(a, b) in segments {
                nearest = nearest.min(point_segment_distance(x, a, b));
                if nearest <= widest.0 {
                    break;
                }
            }
            if nearest > widest.0 {
                widest = (nearest, x);
            }
        }
        if narrowest.is_none_or(|n| widest.0 < n.distance) {
            narrowest = Some(FaceOpening {
                distance: widest.0,
                face: f as u32,
                at: widest.1.to_array(),
            });
        }
    }
    narrowest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_of_skew_parallel_and_touching_segments() {
        let d = |a: [f64; 3], b: [f64; 3], c: [f64; 3], e: [f64; 3]| {
            segment_distance(
                DVec3::from_array(a),
                DVec3::from_array(b),
                DVec3::from_array(c),
                DVec3::from_array(e),
            )
            .0
        };
        assert!((d([0., 0., 0.], [1., 0., 0.], [0.5, -1., 2.], [0.5, 1., 2.]) - 2.0).abs() < 1e-12);
        assert!(
            (d([0., 0., 0.], [1., 0., 0.], [3., 1., 0.], [5., 1., 0.]) - 5f64.sqrt()).abs() < 1e-12
        );
        assert!(d([0., 0., 0.], [1., 1., 0.], [1., 0., 0.], [0., 1., 0.]) < 1e-12);
    }

    /// Map edges 0 and 1 leave vertex (0, 0, 0); edge 1 bulges away from edge 0 along the x
    /// axis and comes back to `back` mm from it at x = 30 before ending at its own vertex.
    /// A fourth map vertex, on no edge, sits `aside` mm beside the middle of edge 0.
    fn lens(back: f64, aside: f64) -> DecoratedSurface {
        let mut positions: Vec<DVec3> = (0..=40).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let bulge = |x: f64| {
            if x <= 30.0 {
                back + (10.0 - back) * (std::f64::consts::PI * x / 30.0).sin()
            } else {
                back + (x - 30.0)
            }
        };
        let start = positions.len() as u32;
        positions.extend((1..=40).map(|i| {
            let x = i as f64;
            // Edge 1 starts at the common vertex, rising steeply to its bulge.
            DVec3::new(x, bulge(x) * (x / 2.0).min(1.0), 0.0)
        }));
        positions.push(DVec3::new(20.0, aside, 0.0));
        let edge0: Vec<u32> = (0..=40).collect();
        let edge1: Vec<u32> = std::iter::once(0).chain(start..start + 40).collect();
        let far_vertex = positions.len() as u32 - 1;
        let vertices = vec![0, 40, start + 39, far_vertex];
        edges_alone("lens", positions, vec![edge0, edge1], vertices)
    }

    /// A surface of map edges alone, with no triangles: what the clearances of edges read.
    fn edges_alone(
        name: &str,
        positions: Vec<DVec3>,
        edges: Vec<Vec<u32>>,
        vertices: Vec<u32>,
    ) -> DecoratedSurface {
        DecoratedSurface {
            name: name.into(),
            genus: 0,
            p: 3,
            q: 3,
            mesh: crate::mesh::TriMesh {
                positions,
                triangles: Vec::new(),
            },
            face_of_triangle: Vec::new(),
            colour_of_triangle: Vec::new(),
            palette: Vec::new(),
            edges,
            vertices,
        }
    }

    /// The touches of the lens (see [`lens`]) at a scale, with tubes and balls of these radii.
    fn lens_touches(back: f64, aside: f64, scale: f64, r: f64, ball: f64) -> FrameTouches {
        FrameTouches::of(&lens(back, aside), scale, r, ball)
    }

    #[test]
    fn edges_with_a_common_end_touch_again_only_where_their_tubes_meet_away_from_its_ball() {
        // Tubes of r = 1.6 (2r = 3.2) meet again where edge 1 comes back to 1 mm.
        let refusions = |back, scale, r, ball| lens_touches(back, 50.0, scale, r, ball).refusions;
        let touches = refusions(1.0, 1.0, 1.6, 2.4);
        assert_eq!(touches.len(), 1, "{touches:?}");
        assert_eq!(touches[0].edges, [0, 1]);
        assert!((touches[0].distance - 1.0).abs() < 0.05, "{touches:?}");
        assert!((touches[0].at[0] - 30.0).abs() < 1.0, "{touches:?}");
        // Thinner tubes pass by, and so do tubes that never come back closer than 2r.
        assert!(refusions(1.0, 1.0, 0.4, 0.6).is_empty());
        assert!(refusions(4.0, 1.0, 1.6, 2.4).is_empty());
        // Scaled up 4 times, 1 mm becomes 4 mm, more than 2r.
        assert!(refusions(1.0, 4.0, 1.6, 2.4).is_empty());
    }

    #[test]
    fn an_edge_touches_the_ball_of_a_vertex_it_passes_closer_than_tube_and_ball() {
        // Vertex 3 is 3.5 mm from edge 0, under r_tube + r_ball = 4.
        let touches = lens_touches(4.0, 3.5, 1.0, 1.6, 2.4).balls;
        assert_eq!(touches.len(), 1, "{touches:?}");
        assert_eq!((touches[0].edge, touches[0].distance), (0, 3.5));
        assert!(lens_touches(4.0, 4.5, 1.0, 1.6, 2.4).balls.is_empty());
    }

    /// Map edges as polylines in space, with no triangles: each joins two of `pool` map
    /// vertices through its own interior points.
    fn wires(pool: &[[f64; 3]], edges: &[(usize, usize, Vec<[f64; 3]>)]) -> DecoratedSurface {
        let mut positions: Vec<DVec3> = pool.iter().map(|&x| DVec3::from_array(x)).collect();
        let mut lines = Vec::new();
        for (a, b, inner) in edges {
            let (a, b) = (*a % pool.len(), *b % pool.len());
            let mut line = vec![a as u32];
            for &x in inner {
                line.push(positions.len() as u32);
                positions.push(DVec3::from_array(x));
            }
            line.push(b as u32);
            lines.push(line);
        }
        let vertices = (0..pool.len() as u32).collect();
        edges_alone("wires", positions, lines, vertices)
    }

    /// Every pair of segments of edges without a common end, in segment order: the distance,
    /// the two edges and the closest points' midpoint of the first closest pair.
    fn all_pairs_gap(surface: &DecoratedSurface) -> Option<(f64, [usize; 2], [f64; 3])> {
        let p = &surface.mesh.positions;
        let segments: Vec<(usize, DVec3, DVec3, [u32; 2])> = surface
            .edges
            .iter()
            .enumerate()
            .flat_map(|(k, l)| {
                let ends = [l[0], l[l.len() - 1]];
                l.windows(2)
                    .map(move |w| (k, p[w[0] as usize], p[w[1] as usize], ends))
            })
            .collect();
        let mut best: Option<(f64, [usize; 2], [f64; 3])> = None;
        for (i, &(k, a, b, x)) in segments.iter().enumerate() {
            for &(l, c, d, y) in &segments[i + 1..] {
                if x.iter().any(|v| y.contains(v)) {
                    continue;
                }
                let (distance, u, w) = segment_distance(a, b, c, d);
                if best.is_none_or(|g| distance < g.0) {
                    best = Some((distance, [k.min(l), k.max(l)], ((u + w) / 2.0).to_array()));
                }
            }
        }
        best
    }

    proptest::proptest! {
        /// The grid finds the closest pair that comparing every pair finds, long segments
        /// (across the whole box) and short ones alike.
        #[test]
        fn the_edge_gap_is_the_closest_pair_of_all(
            pool in proptest::collection::vec(proptest::array::uniform3(-50.0..50.0f64), 3..8),
            edges in proptest::collection::vec(
                (0..8usize, 0..8usize, proptest::collection::vec(
                    proptest::array::uniform3(-50.0..50.0f64), 0..4)),
                2..14,
            ),
        ) {
            let surface = wires(&pool, &edges);
            let grid = edge_gap(&surface).map(|g| (g.distance, g.edges, g.at));
            proptest::prop_assert_eq!(grid, all_pairs_gap(&surface));
        }

        /// The boxed distance to a polyline is the least over every segment, below a bound and
        /// with none, for polylines of one segment to several boxes.
        #[test]
        fn the_boxed_distance_is_the_least_over_every_segment(
            points in proptest::collection::vec(proptest::array::uniform3(-50.0..50.0f64), 2..40),
            x in proptest::array::uniform3(-60.0..60.0f64),
            within in 0.0..80.0f64,
        ) {
            let points: Vec<DVec3> = points.into_iter().map(DVec3::from_array).collect();
            let x = DVec3::from_array(x);
            let all = points
                .windows(2)
                .map(|w| point_segment_distance(x, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            let boxed = BoxedPolyline::of(points);
            proptest::prop_assert_eq!(boxed.distance_below(x, f64::INFINITY), Some(all));
            proptest::prop_assert_eq!(boxed.distance_below(x, within), (all < within).then_some(all));
        }
    }

    #[test]
    fn the_cube_on_the_sphere_has_the_clearances_of_its_geometry() {
        let c = Clearance::of(&DecoratedSurface::cube(8));
        // Two edges of a face with no common end are a chord 2/√3 apart at their ends.
        let gap = c.edge_gap.unwrap();
        assert!((gap.distance - 2.0 / 3f64.sqrt()).abs() < 0.01, "{gap:?}");
        // A face's centre (0, 0, 1) is nearest its edges' midpoints (±1, 0, 1)/√2.
        let opening = c.face_opening.unwrap();
        let exact = (0.5 + (1.0 - 0.5f64.sqrt()).powi(2)).sqrt();
        assert!((opening.distance - exact).abs() < 0.01, "{opening:?}");
        // Neighbouring edges lie on the sphere, so the shortest path is about the chord.
        assert!(gap.along_surface >= gap.distance && gap.along_surface < 1.3 * gap.distance);
        // Half the gap limits first: tubes of that radius fit, twice as thick ones at twice the
        // size.
        let r = c.max_tube_radius();
        assert_eq!(r, gap.distance / 2.0);
        assert_eq!(c.smallest_size(100.0, r / 2.0), 100.0);
        assert!((c.smallest_size(100.0, 2.0 * r) - 200.0).abs() < 1e-9);
    }
}
