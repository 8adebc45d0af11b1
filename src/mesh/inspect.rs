//! Geometric checks with parry3d: self-intersections (BVH broad phase, triangle–triangle
//! crossing test on orientation predicates, pairs sharing a vertex skipped) and the minimum wall thickness by
//! casting a ray inward from every triangle.

use crate::mesh::TriMesh;
use crate::tolerance::{COPLANAR, RAY_START, THIN_WALL};
use glam::DVec3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::query::{Ray, RayCast};
use rayon::prelude::*;
use serde::Serialize;

/// The same point in parry's vector type (parry builds on a newer glam than the crate's).
fn pv(p: DVec3) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// Triangle pairs that cross (see [`triangles_intersect`]), other than pairs sharing a vertex.
pub fn self_intersections(mesh: &TriMesh) -> usize {
    intersecting_pairs(mesh).len()
}

/// The pairs counted by [`self_intersections`].
pub fn intersecting_pairs(mesh: &TriMesh) -> Vec<(u32, u32)> {
    let aabbs: Vec<Aabb> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            Aabb::new(pv(a.min(b).min(c)), pv(a.max(b).max(c)))
        })
        .collect();
    if aabbs.is_empty() {
        return Vec::new();
    }
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
    let candidates: Vec<(u32, u32)> = bvh
        .leaf_pairs(&bvh, |a, b| a.intersects(b))
        .filter(|&(i, j)| i < j)
        .collect();
    // The exact tests, the costly part, side by side.
    candidates
        .into_par_iter()
        .filter(|&(i, j)| {
            let (ti, tj) = (mesh.triangles[i as usize], mesh.triangles[j as usize]);
            !ti.iter().any(|v| tj.contains(v))
                && aabbs[i as usize].intersects(&aabbs[j as usize])
                && triangles_intersect(mesh.corners(i as usize), mesh.corners(j as usize))
        })
        .collect()
}

/// Sign of the volume of the tetrahedron (a, b, c, d); zero within rounding (relative 1e-10 of
/// the edge lengths' product), where a sign would be noise.
fn orient(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    let v = (b - a).cross(c - a).dot(d - a);
    if v.abs() <= COPLANAR * (b - a).length() * (c - a).length() * (d - a).length() {
        0.0
    } else {
        v.signum()
    }
}

/// Whether segment pq passes through the interior of triangle t, crossing its plane.
fn segment_pierces_triangle(p: DVec3, q: DVec3, [a, b, c]: [DVec3; 3]) -> bool {
    if orient(a, b, c, p) * orient(a, b, c, q) >= 0.0 {
        return false;
    }
    let s = [orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a)];
    s.iter().all(|&x| x > 0.0) || s.iter().all(|&x| x < 0.0)
}

/// Whether two triangles cross: an edge of one passes through the interior of the other, with
/// every orientation decided beyond rounding. Touching (a vertex on the other's plane, shared
/// edges, coplanar neighbours) is not a crossing: Manifold's output touches like that often,
/// within its tolerance, and the slicer does not care.
pub fn triangles_intersect(t: [DVec3; 3], u: [DVec3; 3]) -> bool {
    let su = u.map(|p| orient(t[0], t[1], t[2], p));
    if su.iter().all(|&s| s >= 0.0) || su.iter().all(|&s| s <= 0.0) {
        return false;
    }
    let st = t.map(|p| orient(u[0], u[1], u[2], p));
    if st.iter().all(|&s| s >= 0.0) || st.iter().all(|&s| s <= 0.0) {
        return false;
    }
    (0..3).any(|i| segment_pierces_triangle(t[i], t[(i + 1) % 3], u))
        || (0..3).any(|i| segment_pierces_triangle(u[i], u[(i + 1) % 3], t))
}

/// Wall thickness measured by rays cast inward from the centre of every triangle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WallThickness {
    /// Thinnest wall found, mm (`None` when no ray hit: an empty mesh).
    pub min: Option<f64>,
    /// Share of the surface area whose inward ray is shorter than the limit.
    pub thin_area_fraction: f64,
    /// Triangles whose inward ray is shorter than the limit.
    pub thin_triangles: usize,
    /// The minimum wall the rays were measured against, mm.
    pub limit: f64,
}

/// Casts a ray inward (against the outward normal) from each triangle's centre and measures
/// the distance to the next surface.
pub fn wall_thickness(mesh: &TriMesh, limit: f64) -> WallThickness {
    let mut out = WallThickness {
        min: None,
        thin_area_fraction: 0.0,
        thin_triangles: 0,
        limit,
    };
    let Ok(shape) = parry3d_f64::shape::TriMesh::new(
        mesh.positions.iter().map(|&p| pv(p)).collect(),
        mesh.triangles.clone(),
    ) else {
        return out;
    };
    let reach = mesh.bounding_box().map_or(1.0, |b| b.longest_side()) * 2.0;
    let eps = RAY_START * reach;
    // Per triangle: its area and the wall its inward ray meets, rays cast side by side.
    let walls: Vec<(f64, Option<f64>)> = (0..mesh.triangles.len())
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let cross = (b - a).cross(c - a);
            let tri_area = cross.length() / 2.0;
            if tri_area <= eps * eps {
                return (tri_area, None);
            }
            let n = cross.normalize();
            let centre = (a + b + c) / 3.0;
            let ray = Ray::new(pv(centre - n * eps), pv(-n));
            (
                tri_area,
                shape
                    .cast_local_ray(&ray, reach, false)
                    .map(|toi| toi + eps),
            )
        })
        .collect();
    let (mut thin_area, mut area) = (0.0, 0.0);
    for (tri_area, wall) in walls {
        area += tri_area;
        if let Some(d) = wall {
            out.min = Some(out.min.map_or(d, |m: f64| m.min(d)));
            if d < limit * (1.0 - THIN_WALL) {
                out.thin_triangles += 1;
                thin_area += tri_area;
            }
        }
    }
    out.thin_area_fraction = if area > 0.0 { thin_area / area } else { 0.0 };
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn box_mesh(lo: DVec3, hi: DVec3) -> TriMesh {
        TriMesh::cuboid(lo, hi)
    }

    #[test]
    fn crossing_touching_and_apart_triangles() {
        let t = [DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 2.0];
        let through = [
            DVec3::new(0.5, 0.5, -1.0),
            DVec3::new(0.5, 0.5, 1.0),
            DVec3::new(3.0, 3.0, 0.0),
        ];
        assert!(triangles_intersect(t, through));
        let above = through.map(|p| p + DVec3::Z * 2.0);
        assert!(!triangles_intersect(t, above));
        // Touching is not crossing: a vertex on the plane, or coplanar overlap.
        let touching = [
            DVec3::new(0.5, 0.5, 0.0),
            DVec3::new(0.5, 0.5, 1.0),
            DVec3::new(3.0, 3.0, 1.0),
        ];
        assert!(!triangles_intersect(t, touching));
        let coplanar = t.map(|p| p + DVec3::new(0.5, 0.5, 0.0));
        assert!(!triangles_intersect(t, coplanar));
        // A thin sliver piercing near a corner still counts.
        let sliver = [
            DVec3::new(0.01, 0.01, -1e-3),
            DVec3::new(0.01, 0.02, 1e-3),
            DVec3::new(-1.0, -1.0, 0.0),
        ];
        assert!(triangles_intersect(t, sliver));
    }

    #[test]
    fn a_box_is_clean_and_two_boxes_overlapping_are_not() {
        let a = box_mesh(DVec3::ZERO, DVec3::splat(2.0));
        assert_eq!(self_intersections(&a), 0);
        let mut both = a.clone();
        both.append(&box_mesh(
            DVec3::new(1.1, 0.7, 1.3),
            DVec3::new(3.3, 2.6, 3.1),
        ));
        assert!(self_intersections(&both) > 0);
        let mut apart = a.clone();
        apart.append(&box_mesh(DVec3::splat(5.0), DVec3::splat(6.0)));
        assert_eq!(self_intersections(&apart), 0);
    }

    #[test]
    fn wall_thickness_of_a_slab() {
        let slab = box_mesh(DVec3::ZERO, DVec3::new(10.0, 10.0, 0.6));
        let w = wall_thickness(&slab, 0.8);
        assert!((w.min.unwrap() - 0.6).abs() < 1e-9, "{w:?}");
        // The top and bottom (200 of 240 mm²) are thinner than 0.8 mm; the sides are not.
        assert!((w.thin_area_fraction - 200.0 / 224.0).abs() < 1e-9, "{w:?}");
        let w = wall_thickness(&slab, 0.5);
        assert_eq!(w.thin_triangles, 0);
    }
}
