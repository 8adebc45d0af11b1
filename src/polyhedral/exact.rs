//! Exact contact tests for triangles in space with f64 corners: every decision is the sign of an
//! adaptive-precision determinant (`robust::orient3d`, `robust::orient2d`), so it is the sign of
//! the exact real value for the given doubles, never a rounding artefact.
//!
//! The tests, for closed triangles t and u:
//! - disjoint pairs (no common corner) must not meet at all: either all of one's corners lie
//!   strictly on one side of the other's plane, or (planes crossing) no edge of one meets the
//!   other, or (coplanar) the two meet in no point of the common plane;
//! - pairs with one common corner v, t = (v, a, b), u = (v, c, d), meet only in v exactly when
//!   segment ab misses u and segment cd misses t (a ray from v in both cones leaves one triangle
//!   first, through its far side, at a point of the other);
//! - pairs with a common side xy, t = (x, y, a), u = (x, y, b), meet only in it unless they are
//!   coplanar with a and b on the same side of xy (folded onto each other).

use robust::{Coord, Coord3D, orient2d, orient3d};
use serde::{Deserialize, Serialize};

/// A point in space.
pub type Point = [f64; 3];

/// The sign (−1, 0, 1) of the exact orientation determinant of four points.
pub fn orient(a: Point, b: Point, c: Point, d: Point) -> i8 {
    let p = |x: Point| Coord3D {
        x: x[0],
        y: x[1],
        z: x[2],
    };
    sign(orient3d(p(a), p(b), p(c), p(d)))
}

fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// The sign of the exact 2D orientation of three points projected along coordinate axis `drop`.
fn orient_flat(a: Point, b: Point, c: Point, drop: usize) -> i8 {
    let (i, j) = ((drop + 1) % 3, (drop + 2) % 3);
    let p = |x: Point| Coord { x: x[i], y: x[j] };
    sign(orient2d(p(a), p(b), p(c)))
}

/// An axis along which the triangle projects to a proper triangle (so the projection is one to
/// one on its plane), or None when its corners are collinear.
pub fn projection_axis([a, b, c]: [Point; 3]) -> Option<usize> {
    (0..3).find(|&k| orient_flat(a, b, c, k) != 0)
}

/// Whether the corners are collinear (or coincide): no triangle at all.
pub fn is_degenerate(t: [Point; 3]) -> bool {
    projection_axis(t).is_none()
}

/// Whether r lies on the closed segment pq, given that it lies on their line (projected).
fn on_segment(p: Point, q: Point, r: Point, drop: usize) -> bool {
    (0..3)
        .filter(|&i| i != drop)
        .all(|i| p[i].min(q[i]) <= r[i] && r[i] <= p[i].max(q[i]))
}

/// Whether closed segments pq and rs meet, all four points in one plane seen along `drop`.
fn segments_meet_flat(p: Point, q: Point, r: Point, s: Point, drop: usize) -> bool {
    let (o1, o2) = (orient_flat(p, q, r, drop), orient_flat(p, q, s, drop));
    let (o3, o4) = (orient_flat(r, s, p, drop), orient_flat(r, s, q, drop));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && on_segment(p, q, r, drop))
        || (o2 == 0 && on_segment(p, q, s, drop))
        || (o3 == 0 && on_segment(r, s, p, drop))
        || (o4 == 0 && on_segment(r, s, q, drop))
}

/// Whether p lies in the closed triangle t, in t's plane seen along `drop` (t proper there).
fn point_in_triangle_flat(p: Point, [a, b, c]: [Point; 3], drop: usize) -> bool {
    let s = [
        orient_flat(a, b, p, drop),
        orient_flat(b, c, p, drop),
        orient_flat(c, a, p, drop),
    ];
    !(s.contains(&1) && s.contains(&-1))
}

/// Whether closed segment pq meets closed triangle t in their common plane.
fn segment_meets_triangle_flat(p: Point, q: Point, t: [Point; 3], drop: usize) -> bool {
    point_in_triangle_flat(p, t, drop)
        || point_in_triangle_flat(q, t, drop)
        || (0..3).any(|i| segments_meet_flat(p, q, t[i], t[(i + 1) % 3], drop))
}

/// Whether the closed segment pq meets the closed (proper) triangle t.
pub fn segment_meets_triangle(p: Point, q: Point, t: [Point; 3]) -> bool {
    let [a, b, c] = t;
    let (sp, sq) = (orient(a, b, c, p), orient(a, b, c, q));
    if sp == sq && sp != 0 {
        return false;
    }
    if sp == 0 && sq == 0 {
        let drop = projection_axis(t).expect("a proper triangle");
        return segment_meets_triangle_flat(p, q, t, drop);
    }
    // The line pq crosses t's plane in one point of the segment; it lies in t exactly when the
    // line passes all three sides of t the same way round.
    let s = [orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a)];
    !(s.contains(&1) && s.contains(&-1))
}

/// How a pair of triangles with no common corner was found apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Separation {
    /// Their bounding boxes are disjoint.
    Boxes,
    /// The corners of the second lie strictly on one side of the first's plane.
    PlaneOfFirst,
    /// The corners of the first lie strictly on one side of the second's plane.
    PlaneOfSecond,
    /// Their planes cross (or coincide) and no edge of one meets the other.
    Edges,
}

/// Whether two closed triangles' boxes are disjoint (exact comparisons of the coordinates).
pub fn boxes_apart(t: [Point; 3], u: [Point; 3]) -> bool {
    (0..3).any(|i| {
        let (t_lo, t_hi) = span(t, i);
        let (u_lo, u_hi) = span(u, i);
        t_hi < u_lo || u_hi < t_lo
    })
}

fn span(t: [Point; 3], i: usize) -> (f64, f64) {
    (
        t[0][i].min(t[1][i]).min(t[2][i]),
        t[0][i].max(t[1][i]).max(t[2][i]),
    )
}

/// Why two closed proper triangles are disjoint, or None when they meet.
pub fn separation(t: [Point; 3], u: [Point; 3]) -> Option<Separation> {
    if boxes_apart(t, u) {
        return Some(Separation::Boxes);
    }
    let su = u.map(|p| orient(t[0], t[1], t[2], p));
    if strictly_one_side(su) {
        return Some(Separation::PlaneOfFirst);
    }
    let st = t.map(|p| orient(u[0], u[1], u[2], p));
    if strictly_one_side(st) {
        return Some(Separation::PlaneOfSecond);
    }
    let meet = if su == [0, 0, 0] {
        let drop = projection_axis(t).expect("a proper triangle");
        (0..3).any(|i| segment_meets_triangle_flat(t[i], t[(i + 1) % 3], u, drop))
            || point_in_triangle_flat(u[0], t, drop)
    } else {
        // The meeting of two non-coplanar triangles, when not empty, is a segment of their
        // planes' common line whose ends lie on the boundary of one or the other.
        (0..3).any(|i| segment_meets_triangle(t[i], t[(i + 1) % 3], u))
            || (0..3).any(|i| segment_meets_triangle(u[i], u[(i + 1) % 3], t))
    };
    (!meet).then_some(Separation::Edges)
}

fn strictly_one_side(s: [i8; 3]) -> bool {
    s.iter().all(|&x| x > 0) || s.iter().all(|&x| x < 0)
}

/// Whether two closed proper triangles have a point in common.
pub fn triangles_meet(t: [Point; 3], u: [Point; 3]) -> bool {
    separation(t, u).is_none()
}

/// Whether t = (v, a, b) and u = (v, c, d), proper triangles with the common corner v (first in
/// both), meet only in v.
pub fn meet_only_in_corner(t: [Point; 3], u: [Point; 3]) -> bool {
    !segment_meets_triangle(t[1], t[2], u) && !segment_meets_triangle(u[1], u[2], t)
}

/// Whether t = (x, y, a) and u = (x, y, b), proper triangles with the common side xy (first in
/// both), meet only in that side: they may not lie in one plane on the same side of it.
pub fn meet_only_in_side(t: [Point; 3], u: [Point; 3]) -> bool {
    let [x, y, a] = t;
    let b = u[2];
    if orient(x, y, a, b) != 0 {
        return true;
    }
    let drop = projection_axis(t).expect("a proper triangle");
    orient_flat(x, y, a, drop) != orient_flat(x, y, b, drop)
}
