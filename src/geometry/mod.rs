//! The three geometries of a regular map's universal cover, in one model plane each: the Poincaré
//! disk (hyperbolic, 1/p + 1/q < 1/2), the stereographic chart of the unit sphere (spherical,
//! genus 0) and the Euclidean plane (genus 1). Points are complex numbers; every formula is written
//! once with the curvature sign κ = −1, +1, 0 (docs/design.md §5).

pub mod complex;
pub mod isometry;
pub mod locate;
pub mod triangle;

pub use complex::Complex;
pub use isometry::Isometry;
pub use locate::{Location, locate};
pub use triangle::{Mirror, Triangle};

use std::f64::consts::PI;

/// Points farther out than this stand for the sphere's north pole (∞ of the chart).
pub const FAR: f64 = 1e100;

/// Which geometry a (p, q) map lives in, by the curvature sign κ: −1, +1 or 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// 1/p + 1/q < 1/2: the hyperbolic plane (κ = −1), drawn in the Poincaré disk.
    Hyperbolic,
    /// 1/p + 1/q > 1/2: the sphere (κ = +1), drawn in its stereographic chart; genus 0.
    Spherical,
    /// 1/p + 1/q = 1/2: the Euclidean plane (κ = 0); genus 1.
    Euclidean,
}

impl Geometry {
    /// The geometry of the (p, q, 2) triangle group.
    pub fn of(p: u32, q: u32) -> Geometry {
        let (p, q) = (p as u64, q as u64);
        match (p * q).cmp(&(2 * (p + q))) {
            std::cmp::Ordering::Greater => Geometry::Hyperbolic,
            std::cmp::Ordering::Equal => Geometry::Euclidean,
            std::cmp::Ordering::Less => Geometry::Spherical,
        }
    }

    /// The curvature sign κ in the matrices [[α, β], [−κβ̄, ᾱ]] of orientation-preserving maps.
    pub fn kappa(self) -> f64 {
        match self {
            Geometry::Hyperbolic => -1.0,
            Geometry::Spherical => 1.0,
            Geometry::Euclidean => 0.0,
        }
    }

    /// The chart radius of a point at distance d from the origin.
    pub fn radius_at(self, d: f64) -> f64 {
        match self {
            Geometry::Hyperbolic => (d / 2.0).tanh(),
            Geometry::Spherical => (d / 2.0).tan(),
            Geometry::Euclidean => d,
        }
    }

    /// The distance from the origin of a point of chart radius r.
    pub fn distance_at(self, r: f64) -> f64 {
        match self {
            Geometry::Hyperbolic => 2.0 * r.atanh(),
            Geometry::Spherical => 2.0 * r.atan(),
            Geometry::Euclidean => r,
        }
    }

    /// The orientation-preserving isometry z ↦ (z − a)/(1 + κāz) taking a to the origin.
    pub fn to_origin(self, a: Complex) -> Isometry {
        Isometry::mobius(self, Complex::ONE, -a)
    }

    /// The geodesic distance between two points.
    pub fn distance(self, z: Complex, w: Complex) -> f64 {
        self.distance_at(self.to_origin(z).apply(w).abs())
    }

    /// The angle at a of the geodesic triangle a, b, c.
    pub fn angle_at(self, a: Complex, b: Complex, c: Complex) -> f64 {
        let t = self.to_origin(a);
        (t.apply(c) / t.apply(b)).arg().abs()
    }

    /// The area of the geodesic triangle a, b, c (from its angles; Heron's for the plane).
    pub fn area(self, a: Complex, b: Complex, c: Complex) -> f64 {
        match self {
            Geometry::Euclidean => 0.5 * ((b - a).conj() * (c - a)).im.abs(),
            _ => {
                let sum = self.angle_at(a, b, c) + self.angle_at(b, c, a) + self.angle_at(c, a, b);
                (sum - PI) * self.kappa()
            }
        }
    }

    /// The point halfway along the geodesic from z to w.
    pub fn midpoint(self, z: Complex, w: Complex) -> Complex {
        let t = self.to_origin(z);
        let u = t.apply(w);
        let r = u.abs();
        if r == 0.0 {
            return z;
        }
        // Half the distance: ρ(d/2) = ρ/(1 + √(1 + κρ²)), the half-angle formula in all three.
        let half = r / (1.0 + (1.0 + self.kappa() * r * r).max(0.0).sqrt());
        t.inverse().apply(u.scale(half / r))
    }

    /// The point as a vector of the hyperboloid (t, x, y), the unit sphere (z, x, y) or the plane
    /// (1, x, y): where sums of points mean something.
    pub fn lift(self, z: Complex) -> [f64; 3] {
        if self == Geometry::Euclidean {
            return [1.0, z.re, z.im];
        }
        let k = self.kappa();
        let n = z.norm_sqr();
        if !n.is_finite() || n > FAR {
            return [-1.0, 0.0, 0.0];
        }
        let d = 1.0 + k * n;
        [(1.0 - k * n) / d, 2.0 * z.re / d, 2.0 * z.im / d]
    }

    /// Inverse of [`Geometry::lift`] for any positive multiple of a lifted point.
    pub fn project(self, v: [f64; 3]) -> Complex {
        let norm = match self {
            Geometry::Euclidean => v[0],
            Geometry::Hyperbolic => (v[0] * v[0] - v[1] * v[1] - v[2] * v[2]).sqrt(),
            Geometry::Spherical => (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
        };
        let (t, x, y) = (v[0] / norm, v[1] / norm, v[2] / norm);
        match self {
            Geometry::Euclidean => Complex::new(x, y),
            _ => Complex::new(x, y).scale(1.0 / (1.0 + t)),
        }
    }

    /// The centre of mass of points (inside their geodesic convex hull).
    pub fn centroid(self, points: &[Complex]) -> Complex {
        let mut sum = [0.0; 3];
        for &z in points {
            let v = self.lift(z);
            for i in 0..3 {
                sum[i] += v[i];
            }
        }
        self.project(sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [Geometry; 3] = [
        Geometry::Hyperbolic,
        Geometry::Spherical,
        Geometry::Euclidean,
    ];

    #[test]
    fn classification_follows_the_angle_sum() {
        assert_eq!(Geometry::of(3, 7), Geometry::Hyperbolic);
        assert_eq!(Geometry::of(4, 4), Geometry::Euclidean);
        assert_eq!(Geometry::of(6, 3), Geometry::Euclidean);
        assert_eq!(Geometry::of(3, 5), Geometry::Spherical);
        assert_eq!(Geometry::of(2, 9), Geometry::Spherical);
    }

    #[test]
    fn distances_along_rays_match_the_chart_radius() {
        for g in ALL {
            for d in [0.1, 0.7, 1.3] {
                let z = Complex::from_polar(g.radius_at(d), 0.4);
                assert!((g.distance(Complex::ZERO, z) - d).abs() < 1e-12);
                let m = g.midpoint(Complex::ZERO, z);
                assert!((g.distance(Complex::ZERO, m) - d / 2.0).abs() < 1e-12);
                assert!((g.distance(m, z) - d / 2.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn lift_and_project_are_inverse() {
        for g in ALL {
            let z = Complex::new(0.3, -0.2);
            let w = g.project(g.lift(z).map(|x| 3.0 * x));
            assert!((w - z).abs() < 1e-14, "{g:?}");
        }
    }
}
