//! Clearance of a decorated surface at print scale: how close the frame's centre lines come
//! where the map wants them apart. Tubes of radius r fuse where two edges without a common end
//! come within 2r, and a face's hole closes where no point of the face is more than r from its
//! boundary — either changes the frame's genus, whatever the tube construction does.

use crate::decorated::DecoratedSurface;
use glam::DVec3;
use serde::Serialize;
use std::collections::HashMap;

/// Where two map edges without a common end come closest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgeGap {
    /// mm between the centre lines.
    pub distance: f64,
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
    pub face: u32,
    /// That point.
    pub at: [f64; 3],
}

/// The two clearances the frame needs, in the surface's units (mm once scaled for the print).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Clearance {
    /// None when every two edges share an end (a single face, say).
    pub edge_gap: Option<EdgeGap>,
    pub face_opening: Option<FaceOpening>,
}

impl Clearance {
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
    let eps = 1e-18;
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
    let segments: Vec<(usize, u32, u32)> = surface
        .edges
        .iter()
        .enumerate()
        .flat_map(|(k, l)| l.windows(2).map(move |w| (k, w[0], w[1])))
        .collect();
    let bb = surface.mesh.bounding_box()?;
    let diagonal = DVec3::from_array(bb.size()).length();
    let mut cell = diagonal / 512.0;
    while cell <= 2.0 * diagonal {
        let key = |x: DVec3| (x / cell).floor().as_ivec3();
        let mut grid: HashMap<glam::IVec3, Vec<usize>> = HashMap::new();
        for (i, &(_, a, b)) in segments.iter().enumerate() {
            let (a, b) = (p[a as usize], p[b as usize]);
            let (lo, hi) = (key(a.min(b)), key(a.max(b)));
            for x in lo.x..=hi.x {
                for y in lo.y..=hi.y {
                    for z in lo.z..=hi.z {
                        grid.entry(glam::IVec3::new(x, y, z)).or_default().push(i);
                    }
                }
            }
        }
        // Pairs within `cell` of each other share a cell of the grid or neighbour one.
        let mut best: Option<(f64, usize, usize, DVec3, DVec3)> = None;
        for (i, &(k, u, v)) in segments.iter().enumerate() {
            let (a, b) = (p[u as usize], p[v as usize]);
            let (lo, hi) = (key(a.min(b) - cell), key(a.max(b) + cell));
            let mut seen: Vec<usize> = Vec::new();
            for x in lo.x..=hi.x {
                for y in lo.y..=hi.y {
                    for z in lo.z..=hi.z {
                        if let Some(list) = grid.get(&glam::IVec3::new(x, y, z)) {
                            seen.extend(list.iter().copied().filter(|&j| j > i));
                        }
                    }
                }
            }
            seen.sort_unstable();
            seen.dedup();
            for j in seen {
                let (l, c, d) = segments[j];
                if !apart(k, l) {
                    continue;
                }
                let (c, d) = (p[c as usize], p[d as usize]);
                let (distance, x, y) = segment_distance(a, b, c, d);
                if distance <= cell && best.is_none_or(|g| distance < g.0) {
                    best = Some((distance, i, j, x, y));
                }
            }
        }
        if let Some((distance, i, j, x, y)) = best {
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

/// Length of the shortest path from vertex u to vertex v along the mesh's edges (Dijkstra).
fn path_length(mesh: &crate::fabricate::mesh::TriMesh, u: u32, v: u32) -> f64 {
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
