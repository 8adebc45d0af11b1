//! Isometries of the three model planes as 2×2 complex matrices [[α, β], [−κβ̄, ᾱ]] with
//! |α|² + κ|β|² = 1 — SU(1,1) on the disk, SU(2) on the stereographic sphere, and (κ = 0) the
//! rotations and translations z ↦ α²z + βᾱ of the plane — acting as Möbius maps, or as anti-Möbius
//! maps z ↦ (αz̄ + β)/(−κβ̄z̄ + ᾱ) for reflections and glide reflections.

use super::{Complex, FAR, Geometry};

/// An isometry of the model plane as a matrix [[α, β], [−κβ̄, ᾱ]] with |α|² + κ|β|² = 1,
/// acting as a Möbius map, or as an anti-Möbius map when it reverses orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isometry {
    /// The model plane it acts on, which fixes the curvature sign κ.
    pub geometry: Geometry,
    /// α, the matrix's top-left entry.
    pub alpha: Complex,
    /// β, the matrix's top-right entry.
    pub beta: Complex,
    /// Orientation-reversing: the map conjugates its argument first.
    pub reflection: bool,
}

impl Isometry {
    /// The identity map of the model plane of `geometry`.
    pub fn identity(geometry: Geometry) -> Isometry {
        Isometry {
            geometry,
            alpha: Complex::ONE,
            beta: Complex::ZERO,
            reflection: false,
        }
    }

    /// The Möbius map of the (rescaled) matrix [[α, β], [−κβ̄, ᾱ]].
    pub fn mobius(geometry: Geometry, alpha: Complex, beta: Complex) -> Isometry {
        Isometry {
            geometry,
            alpha,
            beta,
            reflection: false,
        }
        .renormalised()
    }

    /// The anti-Möbius map z ↦ (αz̄ + β)/(−κβ̄z̄ + ᾱ).
    pub fn anti_mobius(geometry: Geometry, alpha: Complex, beta: Complex) -> Isometry {
        Isometry {
            reflection: true,
            ..Isometry::mobius(geometry, alpha, beta)
        }
    }

    /// Rotation about the origin by θ.
    pub fn rotation(geometry: Geometry, theta: f64) -> Isometry {
        Isometry::mobius(geometry, Complex::cis(theta / 2.0), Complex::ZERO)
    }

    /// Reflection in the line through the origin at angle θ: z ↦ e^{2iθ}z̄.
    pub fn line_reflection(geometry: Geometry, theta: f64) -> Isometry {
        Isometry::anti_mobius(geometry, Complex::cis(theta), Complex::ZERO)
    }

    /// Whether the isometry reverses orientation (a reflection or glide reflection).
    pub fn is_reflection(&self) -> bool {
        self.reflection
    }

    /// Rescales the matrix to determinant 1 and restores its shape, so that long products stay
    /// isometries.
    pub fn renormalised(self) -> Isometry {
        let k = self.geometry.kappa();
        let det = self.alpha.norm_sqr() + k * self.beta.norm_sqr();
        let s = 1.0 / det.sqrt();
        Isometry {
            alpha: self.alpha.scale(s),
            beta: self.beta.scale(s),
            ..self
        }
    }

    /// The image of a point. On the sphere, the image of the pole at ∞ is a point of modulus
    /// [`FAR`] (see [`Geometry::lift`]).
    pub fn apply(&self, z: Complex) -> Complex {
        let k = self.geometry.kappa();
        let w = if self.reflection { z.conj() } else { z };
        let (num, den) = if w.norm_sqr() > FAR {
            // w = ∞: the quotient of the first column.
            (self.alpha, self.beta.conj().scale(-k))
        } else {
            (
                self.alpha * w + self.beta,
                self.beta.conj().scale(-k) * w + self.alpha.conj(),
            )
        };
        // Squared moduli: two square roots per point were a fifth of a model build.
        if den.norm_sqr() <= num.norm_sqr() / (FAR * FAR) {
            let n = num.abs();
            return if n == 0.0 {
                Complex::new(FAR, 0.0)
            } else {
                num.scale(FAR / n)
            };
        }
        num / den
    }

    /// self ∘ other: first other, then self.
    pub fn compose(&self, other: &Isometry) -> Isometry {
        let k = self.geometry.kappa();
        let (a2, b2) = if self.reflection {
            (other.alpha.conj(), other.beta.conj())
        } else {
            (other.alpha, other.beta)
        };
        Isometry {
            geometry: self.geometry,
            alpha: self.alpha * a2 - (self.beta * b2.conj()).scale(k),
            beta: self.alpha * b2 + self.beta * a2.conj(),
            reflection: self.reflection != other.reflection,
        }
        .renormalised()
    }

    /// The inverse isometry.
    pub fn inverse(&self) -> Isometry {
        let (alpha, beta) = if self.reflection {
            (self.alpha, -self.beta.conj())
        } else {
            (self.alpha.conj(), -self.beta)
        };
        Isometry {
            alpha,
            beta,
            ..*self
        }
    }

    /// self ∘ other ∘ self⁻¹.
    pub fn conjugate(&self, other: &Isometry) -> Isometry {
        self.compose(other).compose(&self.inverse())
    }

    /// Equal as maps (the matrix is defined up to sign), within a relative tolerance.
    pub fn approx_eq(&self, other: &Isometry, tol: f64) -> bool {
        if self.reflection != other.reflection {
            return false;
        }
        let scale = self.alpha.abs() + self.beta.abs();
        let same = (self.alpha - other.alpha).abs() + (self.beta - other.beta).abs();
        let opposite = (self.alpha + other.alpha).abs() + (self.beta + other.beta).abs();
        same.min(opposite) <= tol * scale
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

    /// A few isometries of each kind, mixing translations, rotations and reflections.
    fn samples(g: Geometry) -> Vec<Isometry> {
        let t = g.to_origin(Complex::new(0.3, 0.25));
        let r = Isometry::rotation(g, 1.1);
        let s = Isometry::line_reflection(g, 0.7);
        vec![t, r, s, t.compose(&s), s.compose(&t).compose(&r)]
    }

    #[test]
    fn composition_applies_in_order_and_inverse_undoes() {
        let z = Complex::new(-0.2, 0.4);
        for g in ALL {
            for f in samples(g) {
                assert!((f.inverse().apply(f.apply(z)) - z).abs() < 1e-13);
                for h in samples(g) {
                    let fh = f.compose(&h);
                    assert!((fh.apply(z) - f.apply(h.apply(z))).abs() < 1e-13, "{g:?}");
                    assert_eq!(fh.is_reflection(), f.is_reflection() != h.is_reflection());
                }
            }
        }
    }

    #[test]
    fn isometries_preserve_distance() {
        let (z, w) = (Complex::new(0.1, -0.5), Complex::new(0.45, 0.3));
        for g in ALL {
            for f in samples(g) {
                let d = g.distance(z, w);
                assert!(
                    (g.distance(f.apply(z), f.apply(w)) - d).abs() < 1e-12,
                    "{g:?}"
                );
            }
        }
    }

    #[test]
    fn reflections_are_involutions_fixing_their_line() {
        for g in ALL {
            let s = Isometry::line_reflection(g, 0.9);
            assert!(s.compose(&s).approx_eq(&Isometry::identity(g), 1e-14));
            let on = Complex::from_polar(0.4, 0.9);
            assert!((s.apply(on) - on).abs() < 1e-15);
            let conj = g.to_origin(Complex::new(0.2, 0.1));
            let t = conj.inverse().conjugate(&s);
            assert!(t.compose(&t).approx_eq(&Isometry::identity(g), 1e-13));
        }
    }

    #[test]
    fn long_products_stay_normalised() {
        let g = Geometry::Hyperbolic;
        let step = g
            .to_origin(Complex::new(0.05, 0.02))
            .compose(&Isometry::rotation(g, 0.3));
        let mut f = Isometry::identity(g);
        for _ in 0..10_000 {
            f = f.compose(&step);
        }
        let det = f.alpha.norm_sqr() - f.beta.norm_sqr();
        assert!((det - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_sphere_pole_maps_like_any_point() {
        let g = Geometry::Spherical;
        let f = g.to_origin(Complex::new(0.5, 0.0));
        // z ↦ (z − ½)/(1 + z/2) sends ∞ to 2.
        assert!((f.apply(Complex::new(FAR, 0.0)) - Complex::new(2.0, 0.0)).abs() < 1e-12);
        assert!(f.inverse().apply(Complex::new(2.0, 0.0)).abs() >= FAR * 0.99);
    }
}
