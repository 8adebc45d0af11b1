//! Geometric checks with parry3d: self-intersections (BVH broad phase, triangle–triangle
//! crossing test on orientation predicates, pairs sharing a vertex skipped) and the minimum wall thickness by
//! casting a ray inward from every triangle.

use crate::mesh::TriMesh;
use crate::tolerance::{COPLANAR, RAY_START, THIN_WALL};
use glam::DVec3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::query::{PointQuery, Ray};
use parry3d_f64::shape::{CompositeShapeRef, Triangle};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashSet;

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
/// the distance to the next surface. A hit that the surface joins to the ray's start close by
/// ([`crease_not_wall`]) is the far face of a crease, not the other side of a wall, and is not
/// counted.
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
    let thin = limit * (1.0 - THIN_WALL);
    // Per triangle: its area and the wall its inward ray meets (with the triangle hit), rays
    // cast side by side.
    let hits: Vec<(f64, Option<(f64, usize)>)> = (0..mesh.triangles.len())
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let tri_area = (b - a).cross(c - a).length() / 2.0;
            if tri_area <= eps * eps {
                return (tri_area, None);
            }
            (tri_area, inward_hit(&shape, mesh, t, eps, reach))
        })
        .collect();
    // Only a thin reading can be a crease: the adjacency is built when there is one.
    let thin_hit = |hit: &Option<(f64, usize)>| hit.is_some_and(|(wall, _)| wall < thin);
    let triangles_at = if hits.iter().any(|(_, hit)| thin_hit(hit)) {
        triangles_at_vertices(mesh)
    } else {
        Vec::new()
    };
    let walls: Vec<(f64, Option<f64>)> = hits
        .into_par_iter()
        .enumerate()
        .map(|(t, (tri_area, hit))| {
            let crease = thin_hit(&hit)
                && hit.is_some_and(|(_, u)| crease_not_wall(mesh, &triangles_at, [t, u], limit));
            (tri_area, hit.filter(|_| !crease).map(|(wall, _)| wall))
        })
        .collect();
    let (mut thin_area, mut area) = (0.0, 0.0);
    for (tri_area, wall) in walls {
        area += tri_area;
        if let Some(d) = wall {
            out.min = Some(out.min.map_or(d, |m: f64| m.min(d)));
            if d < thin {
                out.thin_triangles += 1;
                thin_area += tri_area;
            }
        }
    }
    out.thin_area_fraction = if area > 0.0 { thin_area / area } else { 0.0 };
    out
}

/// The distance from triangle `t`'s centre inward (against its normal, from `eps` inside it)
/// to the next surface, and the triangle hit there.
fn inward_hit(
    shape: &parry3d_f64::shape::TriMesh,
    mesh: &TriMesh,
    t: usize,
    eps: f64,
    reach: f64,
) -> Option<(f64, usize)> {
    let [a, b, c] = mesh.corners(t);
    let n = (b - a).cross(c - a).normalize();
    let centre = (a + b + c) / 3.0;
    let ray = Ray::new(pv(centre - n * eps), pv(-n));
    let (hit, intersection) =
        CompositeShapeRef(shape).cast_local_ray_and_get_normal(&ray, reach, false)?;
    Some((intersection.time_of_impact + eps, hit as usize))
}

/// The triangles at each vertex.
fn triangles_at_vertices(mesh: &TriMesh) -> Vec<Vec<u32>> {
    let mut at = vec![Vec::new(); mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            at[v as usize].push(t as u32);
        }
    }
    at
}

/// Whether the surface joins a ray's start triangle to the triangle it hit through triangles
/// that each come within `limit` of the ray's start, the start triangle's centre. Then the hit
/// is the far face of a crease: near an edge where two faces meet at less than a right angle, a ray cast into one
/// leaves through the other at once, so a cube whose edge has a sliver triangle along it would
/// measure as thin as the sliver is narrow. The two sides of a real wall are joined only around
/// its rim, and a wall's triangles farther than the limit from its rim still count: a wall
/// under the limit is found wherever it is more than twice the limit across.
fn crease_not_wall(
    mesh: &TriMesh,
    triangles_at: &[Vec<u32>],
    [from, to]: [usize; 2],
    limit: f64,
) -> bool {
    let [a, b, c] = mesh.corners(from);
    let centre = (a + b + c) / 3.0;
    let near = |t: usize| {
        let [a, b, c] = mesh.corners(t);
        Triangle::new(pv(a), pv(b), pv(c)).distance_to_local_point(pv(centre), true) <= limit
    };
    let mut seen = HashSet::from([from]);
    let mut queue = vec![from];
    while let Some(t) = queue.pop() {
        if t == to {
            return true;
        }
        for &v in &mesh.triangles[t] {
            for &u in &triangles_at[v as usize] {
                let u = u as usize;
                if !seen.contains(&u) && near(u) {
                    seen.insert(u);
                    queue.push(u);
                }
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;
    use std::f64::consts::TAU;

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

    /// A prism over the convex polygon `section` (counter-clockwise in the xy plane), from z = 0
    /// to `height`: each side cut at the fractions `cuts` of its length and the height at the
    /// fractions `levels`, each cap a fan around its centre. Cuts close to 0 and 1 put sliver
    /// triangles along the prism's long edges.
    fn prism(section: &[DVec2], cuts: &[f64], height: f64, levels: &[f64]) -> TriMesh {
        let along: Vec<f64> = [0.0].into_iter().chain(cuts.iter().copied()).collect();
        let ring: Vec<DVec2> = (0..section.len())
            .flat_map(|i| {
                let (p, q) = (section[i], section[(i + 1) % section.len()]);
                along.iter().map(move |&f| p + (q - p) * f)
            })
            .collect();
        let zs: Vec<f64> = [0.0]
            .into_iter()
            .chain(levels.iter().map(|&f| f * height))
            .chain([height])
            .collect();
        let n = ring.len() as u32;
        let mut positions: Vec<DVec3> = zs
            .iter()
            .flat_map(|&z| ring.iter().map(move |p| DVec3::new(p.x, p.y, z)))
            .collect();
        let at = |j: usize, r: u32| j as u32 * n + r % n;
        let mut triangles = Vec::new();
        for j in 0..zs.len() - 1 {
            for r in 0..n {
                let (a, b, c, d) = (at(j, r), at(j, r + 1), at(j + 1, r + 1), at(j + 1, r));
                triangles.extend([[a, b, c], [a, c, d]]);
            }
        }
        let middle = ring.iter().sum::<DVec2>() / ring.len() as f64;
        let top = zs.len() - 1;
        for (j, z) in [(0, 0.0), (top, height)] {
            let centre = positions.len() as u32;
            positions.push(DVec3::new(middle.x, middle.y, z));
            for r in 0..n {
                let (a, b) = (at(j, r), at(j, r + 1));
                triangles.push(if j == 0 {
                    [centre, b, a]
                } else {
                    [centre, a, b]
                });
            }
        }
        TriMesh::new(positions, triangles)
    }

    /// Sorted fractions in (0, 1) with one `sliver` from each end.
    fn cuts_with_slivers(sliver: f64, inner: &[f64]) -> Vec<f64> {
        let mut cuts = vec![sliver, 1.0 - sliver];
        cuts.extend(inner.iter().map(|f| 0.05 + 0.9 * f));
        cuts.sort_by(f64::total_cmp);
        cuts
    }

    fn equilateral(side: f64) -> Vec<DVec2> {
        (0..3)
            .map(|k| DVec2::from_angle(k as f64 * TAU / 3.0) * side / 3f64.sqrt())
            .collect()
    }

    proptest! {
        /// An equilateral prism whose inscribed circle is at least the limit across has no
        /// wall under it, however thin the slivers along its 60° edges — though rays from
        /// those slivers leave through the next face sooner than the limit (checked, so the
        /// property is not vacuous).
        #[test]
        fn a_prism_thicker_than_the_limit_has_no_thin_wall_at_its_edges(
            across in 1.0..4.0f64,
            height in 1.0..8.0f64,
            sliver in 1e-4..0.05f64,
            inner in proptest::collection::vec(0.0..1.0f64, 0..4),
            levels in proptest::collection::vec(0.0..1.0f64, 0..3),
        ) {
            let limit = 0.8;
            let mut levels = levels;
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            let levels: Vec<f64> = levels.into_iter().filter(|&f| f > 1e-3 && f < 1.0 - 1e-3).collect();
            let side = across * limit * 3f64.sqrt();
            let mesh = prism(&equilateral(side), &cuts_with_slivers(sliver, &inner), height * limit, &levels);
            let check = mesh.check();
            prop_assert!(check.is_closed_manifold() && check.volume > 0.0, "{:?}", check);
            let w = wall_thickness(&mesh, limit);
            prop_assert_eq!(w.thin_triangles, 0, "{:?}", w);
            let shape = parry3d_f64::shape::TriMesh::new(
                mesh.positions.iter().map(|&p| pv(p)).collect(),
                mesh.triangles.clone(),
            ).unwrap();
            let reach = 2.0 * mesh.bounding_box().unwrap().longest_side();
            let short = (0..mesh.triangles.len())
                .filter_map(|t| inward_hit(&shape, &mesh, t, RAY_START * reach, reach))
                .any(|(wall, _)| wall < limit);
            prop_assert!(short);
        }

        /// A square slab thinner than the limit is thin at every cap triangle whose centre is
        /// farther than the limit from its rim; one at least as thick is thin nowhere.
        #[test]
        fn a_slab_under_the_limit_is_thin_away_from_its_rim(
            width in 7.0..12.0f64,
            thickness in 0.2..2.0f64,
            sliver in 1e-4..0.05f64,
            inner in proptest::collection::vec(0.0..1.0f64, 0..4),
        ) {
            let limit = 0.8;
            let (w, t) = (width * limit, thickness * limit);
            let square = [DVec2::ZERO, DVec2::X * w, DVec2::splat(w), DVec2::Y * w];
            let mesh = prism(&square, &cuts_with_slivers(sliver, &inner), t, &[]);
            let walls = wall_thickness(&mesh, limit);
            if t >= limit {
                prop_assert_eq!(walls.thin_triangles, 0, "{:?}", walls);
            } else {
                let inside = (0..mesh.triangles.len())
                    .filter(|&k| {
                        let [a, b, c] = mesh.corners(k);
                        let centre = (a + b + c) / 3.0;
                        let rim = centre.x.min(centre.y).min(w - centre.x).min(w - centre.y);
                        (b - a).cross(c - a).z.abs() > 0.0 && rim > limit * 1.001
                    })
                    .count();
                prop_assert!(inside > 0);
                prop_assert!(walls.thin_triangles >= inside, "{} of {}: {:?}", walls.thin_triangles, inside, walls);
            }
        }
    }
}
