//! The intersection segment functional of Hougardy, Lutz and Zelke: how badly a pair of
//! triangles crosses, as the length of the segment they have in common. Unlike the count of
//! improper pairs it shrinks as a crossing is pulled apart, so small moves that loosen a crossing
//! without removing it are seen as progress. Plain doubles suffice: the functional only guides
//! the search; the exact check in [`super::check`] decides.

use super::exact::Point;
use glam::DVec3;

/// The length of the segment where two triangles meet (0 when they are coplanar or apart;
/// their planes' common line carries it otherwise).
pub fn intersection_length(t: [Point; 3], u: [Point; 3]) -> f64 {
    let (t, u) = (t.map(DVec3::from_array), u.map(DVec3::from_array));
    let (nt, nu) = (normal(t), normal(u));
    let line = nt.cross(nu);
    let length = line.length();
    if length == 0.0 {
        return 0.0;
    }
    let (Some(on_t), Some(on_u)) = (
        plane_section(t, u[0], nu, line),
        plane_section(u, t[0], nt, line),
    ) else {
        return 0.0;
    };
    let overlap = on_t.hi.min(on_u.hi) - on_t.lo.max(on_u.lo);
    overlap.max(0.0) / length
}

/// The part of a line's parameter range (along `line`, unnormalised) covered by a triangle.
struct Interval {
    lo: f64,
    hi: f64,
}

fn normal([a, b, c]: [DVec3; 3]) -> DVec3 {
    (b - a).cross(c - a)
}

/// Where triangle t meets the plane through `origin` with normal `n`, as an interval of the
/// parameter `line · x`; None when all of t lies strictly on one side.
fn plane_section(t: [DVec3; 3], origin: DVec3, n: DVec3, line: DVec3) -> Option<Interval> {
    let side = t.map(|p| (p - origin).dot(n));
    let mut interval: Option<Interval> = None;
    let mut add = |x: DVec3| {
        let s = line.dot(x);
        interval = Some(match interval.take() {
            None => Interval { lo: s, hi: s },
            Some(i) => Interval {
                lo: i.lo.min(s),
                hi: i.hi.max(s),
            },
        });
    };
    for i in 0..3 {
        let j = (i + 1) % 3;
        if side[i] == 0.0 {
            add(t[i]);
        }
        if side[i] * side[j] < 0.0 {
            add(t[i] + (t[j] - t[i]) * (side[i] / (side[i] - side[j])));
        }
    }
    interval
}
