//! The fundamental triangle MNO of type (p, q, 2) (docs/design.md §2, §5): M a face centre at the
//! origin (angle π/p), N a map vertex on the positive real axis (angle π/q), O an edge midpoint
//! at angle π/p from M (angle π/2), with its three mirrors a (side OM), b (side MN), c (side NO).

use super::{Complex, Geometry, Isometry};
use crate::group::Gen;
use std::f64::consts::PI;

/// A geodesic line with a chosen side: `to_axis` takes it onto the real axis and its inner side
/// (the one holding the triangle) into the upper half.
#[derive(Clone, Copy, Debug)]
pub struct Mirror {
    /// The isometry taking the mirror onto the real axis, inner side up.
    pub to_axis: Isometry,
    /// The reflection in the mirror.
    pub reflection: Isometry,
}

impl Mirror {
    fn new(to_axis: Isometry) -> Mirror {
        let g = to_axis.geometry;
        let reflection = to_axis
            .inverse()
            .compose(&Isometry::line_reflection(g, 0.0))
            .compose(&to_axis);
        Mirror {
            to_axis,
            reflection,
        }
    }

    /// Positive on the inner side, negative on the outer, zero on the line (not a distance).
    pub fn side(&self, z: Complex) -> f64 {
        self.to_axis.apply(z).im
    }
}

/// The fundamental triangle MNO of a (p, q) map in its model plane: M at 0, N on the positive
/// real axis, O at angle π/p from M (docs/design.md §5).
#[derive(Clone, Debug)]
pub struct Triangle {
    /// The geometry the triangle's angles put it in.
    pub geometry: Geometry,
    /// The order of the rotation about M: the angle at M is π/p.
    pub p: u32,
    /// The order of the rotation about N: the angle at N is π/q.
    pub q: u32,
    /// Corners M, N, O.
    pub m: Complex,
    /// Corner N, a map vertex, on the positive real axis.
    pub n: Complex,
    /// Corner O, an edge midpoint (a right angle).
    pub o: Complex,
    /// Mirrors indexed by generator: a (OM), b (MN), c (NO).
    pub mirrors: [Mirror; 3],
    /// A point well inside (the centre of mass of the corners): what "the triangle's centre" means.
    pub centre: Complex,
}

impl Triangle {
    /// The triangle of a (p, q) map, with |MN| = 1 in the Euclidean case.
    pub fn new(p: u32, q: u32) -> Triangle {
        let geometry = Geometry::of(p, q);
        let (ap, aq) = (PI / p as f64, PI / q as f64);
        // cosh (or cos) of |MN| and |MO| from the right-angled triangle (docs/design.md §5).
        let cos_mn = 1.0 / (ap.tan() * aq.tan());
        let cos_mo = aq.cos() / ap.sin();
        let radius = |c: f64| match geometry {
            // tanh(d/2) = √((cosh d − 1)/(cosh d + 1)), tan(d/2) = √((1 − cos d)/(1 + cos d)).
            Geometry::Hyperbolic => ((c - 1.0) / (c + 1.0)).sqrt(),
            Geometry::Spherical => ((1.0 - c) / (1.0 + c)).sqrt(),
            Geometry::Euclidean => unreachable!(),
        };
        let (r_mn, r_mo) = match geometry {
            Geometry::Euclidean => (1.0, ap.cos()),
            _ => (radius(cos_mn), radius(cos_mo)),
        };
        let m = Complex::ZERO;
        let n = Complex::new(r_mn, 0.0);
        let o = Complex::from_polar(r_mo, ap);
        let mirror_a = Mirror::new(Isometry::rotation(geometry, PI - ap));
        let mirror_b = Mirror::new(Isometry::identity(geometry));
        let to_n = geometry.to_origin(n);
        let mut to_axis_c = Isometry::rotation(geometry, -to_n.apply(o).arg()).compose(&to_n);
        if to_axis_c.apply(m).im < 0.0 {
            to_axis_c = Isometry::rotation(geometry, PI).compose(&to_axis_c);
        }
        let mirror_c = Mirror::new(to_axis_c);
        Triangle {
            geometry,
            p,
            q,
            m,
            n,
            o,
            mirrors: [mirror_a, mirror_b, mirror_c],
            centre: geometry.centroid(&[m, n, o]),
        }
    }

    /// The corners M, N, O.
    pub fn corners(&self) -> [Complex; 3] {
        [self.m, self.n, self.o]
    }

    /// The reflection σ_s in the side of type s.
    pub fn reflection(&self, s: Gen) -> Isometry {
        self.mirrors[s as usize].reflection
    }

    /// The two corners on the side of type s, in a fixed order: a = OM → (M, O), b = MN → (M, N),
    /// c = NO → (N, O). Corner indices into [`Triangle::corners`].
    pub fn side_corners(s: Gen) -> [usize; 2] {
        match s {
            0 => [0, 2],
            1 => [0, 1],
            _ => [1, 2],
        }
    }

    /// The corner angles π/p, π/q, π/2 as the model's corners make them.
    pub fn angles(&self) -> [f64; 3] {
        let g = self.geometry;
        [
            g.angle_at(self.m, self.n, self.o),
            g.angle_at(self.n, self.o, self.m),
            g.angle_at(self.o, self.m, self.n),
        ]
    }

    /// The area from the angle defect (π − π/p − π/q − π/2, or its excess on the sphere).
    pub fn area(&self) -> f64 {
        match self.geometry {
            Geometry::Euclidean => self.geometry.area(self.m, self.n, self.o),
            g => {
                let sum = PI / self.p as f64 + PI / self.q as f64 + PI / 2.0;
                (sum - PI) * g.kappa()
            }
        }
    }

    /// Whether a point lies in the closed triangle, with a small tolerance.
    pub fn contains(&self, z: Complex, tol: f64) -> bool {
        self.mirrors.iter().all(|m| m.side(z) >= -tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TYPES: [(u32, u32); 12] = [
        (3, 7),
        (7, 3),
        (4, 5),
        (8, 8),
        (202, 202),
        (3, 3),
        (3, 5),
        (2, 9),
        (9, 2),
        (4, 4),
        (3, 6),
        (6, 3),
    ];

    #[test]
    fn angles_are_pi_over_p_q_and_2() {
        for (p, q) in TYPES {
            let t = Triangle::new(p, q);
            let [am, an, ao] = t.angles();
            assert!((am - PI / p as f64).abs() < 1e-9, "{p} {q} M {am}");
            assert!((an - PI / q as f64).abs() < 1e-9, "{p} {q} N {an}");
            assert!((ao - PI / 2.0).abs() < 1e-9, "{p} {q} O {ao}");
        }
    }

    #[test]
    fn mirrors_fix_their_sides_and_hold_the_triangle_inside() {
        for (p, q) in TYPES {
            let t = Triangle::new(p, q);
            let corners = t.corners();
            for s in 0..3u8 {
                let sigma = t.reflection(s);
                for i in Triangle::side_corners(s) {
                    assert!((sigma.apply(corners[i]) - corners[i]).abs() < 1e-12);
                    assert!(t.mirrors[s as usize].side(corners[i]).abs() < 1e-12);
                }
                assert!(t.mirrors[s as usize].side(t.centre) > 0.0);
                assert!(t.mirrors[s as usize].side(sigma.apply(t.centre)) < 0.0);
            }
            assert!(t.contains(t.centre, 0.0));
        }
    }

    #[test]
    fn area_from_the_corners_matches_the_angle_defect() {
        for (p, q) in TYPES {
            let t = Triangle::new(p, q);
            let from_corners = t.geometry.area(t.m, t.n, t.o);
            assert!((from_corners - t.area()).abs() < 1e-9, "{p} {q}");
        }
    }
}
