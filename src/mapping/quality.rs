//! How conformal a space model looks in 3D: at every map vertex, the angles between consecutive
//! edge curves leaving it, measured in the vertex's tangent plane. In the map's hyperbolic plane
//! they are all 2π/q (map edges are geodesics); a conformal layout keeps them so in 3D.

use crate::verify::SurfaceCells;
use glam::DVec3;
use std::collections::HashMap;

/// The angles at one map vertex.
#[derive(Clone, Debug)]
pub struct VertexAngles {
    /// The mesh vertex of the map vertex.
    pub vertex: u32,
    /// Angles between consecutive edge curves around the vertex in its tangent plane, each
    /// edge's direction taken from its first segment (radians, summing to 2π).
    pub first_segment: Vec<f64>,
    /// The same with each edge's direction taken to the point a fraction of the way along it
    /// (`reach` of the edge's 3D length), which a few tiny first segments cannot mislead.
    pub along: Vec<f64>,
}

impl VertexAngles {
    /// The smallest angle between consecutive edges, directions from first segments (radians).
    pub fn min_first_segment(&self) -> f64 {
        self.first_segment.iter().copied().fold(f64::MAX, f64::min)
    }

    /// The smallest angle between consecutive edges, directions taken along them (radians).
    pub fn min_along(&self) -> f64 {
        self.along.iter().copied().fold(f64::MAX, f64::min)
    }
}

/// The angles at every map vertex (the ends of the edge polylines). `reach` is the fraction of
/// each edge's length at which [`VertexAngles::along`] takes its direction.
pub fn vertex_angles(
    positions: &[[f64; 3]],
    cells: &SurfaceCells,
    reach: f64,
) -> Vec<VertexAngles> {
    let at = |v: u32| DVec3::from_array(positions[v as usize]);
    // Area-weighted normals of the triangles around each vertex.
    let mut normal: HashMap<u32, DVec3> = HashMap::new();
    let mut ends: HashMap<u32, Vec<(DVec3, DVec3)>> = HashMap::new();
    for line in &cells.edges {
        if line.len() < 2 {
            continue;
        }
        let length: f64 = line
            .windows(2)
            .map(|w| (at(w[1]) - at(w[0])).length())
            .sum();
        let walk = |order: &mut dyn Iterator<Item = u32>| {
            let order: Vec<u32> = order.collect();
            let first = at(order[1]) - at(order[0]);
            let mut walked = 0.0;
            let mut point = at(order[order.len() - 1]);
            for w in order.windows(2) {
                walked += (at(w[1]) - at(w[0])).length();
                if walked >= reach * length {
                    point = at(w[1]);
                    break;
                }
            }
            (first, point - at(order[0]))
        };
        ends.entry(line[0])
            .or_default()
            .push(walk(&mut line.iter().copied()));
        ends.entry(line[line.len() - 1])
            .or_default()
            .push(walk(&mut line.iter().rev().copied()));
    }
    for t in &cells.triangles {
        let [a, b, c] = t.map(at);
        let n = (b - a).cross(c - a);
        for &v in t {
            if ends.contains_key(&v) {
                *normal.entry(v).or_default() += n;
            }
        }
    }
    let mut out: Vec<VertexAngles> = ends
        .into_iter()
        .map(|(v, dirs)| {
            let n = normal
                .get(&v)
                .copied()
                .unwrap_or(DVec3::Z)
                .normalize_or_zero();
            let x = (dirs[0].0 - n * dirs[0].0.dot(n)).normalize_or_zero();
            let y = n.cross(x);
            let gaps = |pick: &dyn Fn(&(DVec3, DVec3)) -> DVec3| {
                let mut angles: Vec<f64> = dirs
                    .iter()
                    .map(|d| {
                        let d = pick(d);
                        d.dot(y).atan2(d.dot(x))
                    })
                    .collect();
                angles.sort_by(f64::total_cmp);
                let k = angles.len();
                (0..k)
                    .map(|i| {
                        let next = if i + 1 < k {
                            angles[i + 1]
                        } else {
                            angles[0] + std::f64::consts::TAU
                        };
                        next - angles[i]
                    })
                    .collect::<Vec<f64>>()
            };
            VertexAngles {
                vertex: v,
                first_segment: gaps(&|d| d.0),
                along: gaps(&|d| d.1),
            }
        })
        .collect();
    out.sort_by_key(|a| a.vertex);
    out
}

/// The smallest angle between consecutive edges at any map vertex, over 2π/q: 1 for a conformal
/// model, near 0 where two edges leave a vertex almost together.
pub fn min_vertex_angle_ratio(positions: &[[f64; 3]], cells: &SurfaceCells, q: u32) -> f64 {
    let conformal = std::f64::consts::TAU / q as f64;
    vertex_angles(positions, cells, 0.0)
        .iter()
        .map(|a| a.min_first_segment() / conformal)
        .fold(f64::MAX, f64::min)
}
