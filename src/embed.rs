//! Genus-0 and genus-1 maps embedded in 3D: every flag's triangle on the unit sphere, or on a torus
//! of revolution through an affine map of the flat torus onto its isothermal coordinates
//! (docs/design.md §6). These are the bases of the target surfaces and the space models of the small
//! maps themselves.
//!
//! Points live in the base surface's own coordinates: unit vectors for the sphere, the Euclidean
//! plane (z = 0) for the torus; `to_space` takes them into 3D with a unit normal.

use crate::group::{Group, Word};
use crate::tolerance::{ROUNDING, SAME_MATRIX};
use glam::{DMat2, DMat3, DVec2, DVec3};
use std::f64::consts::PI;
use thiserror::Error;

/// Why a map could not be put on a sphere or torus.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum EmbedError {
    /// The map {p, q} is hyperbolic, so it lies on neither a sphere nor a torus.
    #[error("{{{p},{q}}} is hyperbolic: only genus-0 and genus-1 maps embed as a sphere or torus")]
    Hyperbolic {
        /// Sides of each face.
        p: u32,
        /// Faces at each vertex.
        q: u32,
    },
    /// The Coxeter relators alone give an infinite torus group: no lattice to quotient by.
    #[error("the torus map has no translation relator beyond the Coxeter relators")]
    NoLattice,
    /// Relator `.0` acts on the Euclidean plane as something other than a translation.
    #[error("relator {0} of the torus map is not a translation of the plane")]
    NotATranslation(String),
}

/// The surface a base map lies on.
#[derive(Clone, Debug)]
pub enum BaseSurface {
    /// The unit sphere, for the genus-0 maps.
    Sphere,
    /// The flat torus R²/L, with `to_lattice` = the inverse of L's basis, drawn on a torus of
    /// revolution with radii `major` and `minor` = `major`/√2, whose isothermal coordinates have
    /// equal periods: conformal for {4,4}, and {3,6}/{6,3} cells stretched by √3, the least a torus
    /// of revolution allows (angle coordinates stretched them 3–4× into slivers that folded).
    Torus {
        /// Plane coordinates to lattice coordinates: the inverse of the matrix of L's basis.
        to_lattice: DMat2,
        /// The torus of revolution's major radius (1 for every base).
        major: f64,
        /// Its minor radius, `major`/√2.
        minor: f64,
    },
}

/// A map on its base surface: the corners M, N, O of every flag's triangle.
#[derive(Clone, Debug)]
pub struct Embedding {
    /// The base surface the corners lie on.
    pub surface: BaseSurface,
    /// corners[g] = [M, N, O] of flag g, in base coordinates.
    pub corners: Vec<[DVec3; 3]>,
}

/// An isometry of the base geometry as x ↦ linear·x + shift (shift = 0 on the sphere).
#[derive(Clone, Copy, Debug)]
struct Motion {
    linear: DMat3,
    shift: DVec3,
}

impl Motion {
    fn then(&self, next: &Motion) -> Motion {
        Motion {
            linear: self.linear * next.linear,
            shift: self.linear * next.shift + self.shift,
        }
    }

    fn apply(&self, x: DVec3) -> DVec3 {
        self.linear * x + self.shift
    }
}

fn reflection_through(normal: DVec3, point: DVec3) -> Motion {
    let n = normal.normalize();
    let linear = DMat3::IDENTITY - 2.0 * DMat3::from_cols(n * n.x, n * n.y, n * n.z);
    Motion {
        linear,
        shift: point - linear * point,
    }
}

/// Embeds a genus-0 or genus-1 map given by its group, type and relators over a, b, c.
pub fn embed(group: &Group, p: u32, q: u32, relators: &[Word]) -> Result<Embedding, EmbedError> {
    let (pf, qf) = (p as f64, q as f64);
    let curvature = 1.0 / pf + 1.0 / qf - 0.5;
    let spherical = curvature > ROUNDING;
    if curvature < -ROUNDING {
        return Err(EmbedError::Hyperbolic { p, q });
    }
    let (m, n, o) = if spherical {
        let mn = ((PI / pf).cos() / (PI / pf).sin() * (PI / qf).cos() / (PI / qf).sin()).acos();
        let mo = ((PI / qf).cos() / (PI / pf).sin()).clamp(-1.0, 1.0).acos();
        (
            DVec3::Z,
            DVec3::new(mn.sin(), 0.0, mn.cos()),
            DVec3::new(
                mo.sin() * (PI / pf).cos(),
                mo.sin() * (PI / pf).sin(),
                mo.cos(),
            ),
        )
    } else {
        let mo = (PI / pf).cos();
        (
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(mo * (PI / pf).cos(), mo * (PI / pf).sin(), 0.0),
        )
    };
    // Mirrors: a in OM, b in MN, c in NO (planes through the origin on the sphere; lines in z = 0
    // for the plane).
    let mirror = |u: DVec3, v: DVec3| {
        if spherical {
            reflection_through(u.cross(v), DVec3::ZERO)
        } else {
            reflection_through(DVec3::Z.cross(v - u), u)
        }
    };
    let reflections = [mirror(o, m), mirror(m, n), mirror(n, o)];
    let motions = flag_motions(group, &reflections);
    let corners = motions
        .iter()
        .map(|t| [t.apply(m), t.apply(n), t.apply(o)])
        .collect();
    let surface = if spherical {
        BaseSurface::Sphere
    } else {
        torus_surface(relators, &reflections, p.max(q))?
    };
    Ok(Embedding { surface, corners })
}

/// T_g for every flag, each from its parent in the breadth-first tree: T_{g·s} = T_g ∘ σ_s.
fn flag_motions(group: &Group, reflections: &[Motion; 3]) -> Vec<Motion> {
    let identity = Motion {
        linear: DMat3::IDENTITY,
        shift: DVec3::ZERO,
    };
    let mut motions = vec![identity; group.order()];
    let mut done = vec![false; group.order()];
    done[0] = true;
    let mut queue = std::collections::VecDeque::from([0u32]);
    while let Some(g) = queue.pop_front() {
        for s in 0..3u8 {
            let h = group.right(g, s);
            if !done[h as usize] {
                done[h as usize] = true;
                motions[h as usize] = motions[g as usize].then(&reflections[s as usize]);
                queue.push_back(h);
            }
        }
    }
    motions
}

/// The lattice of a torus map: its translation relator and that turned by 2π/max(p,q).
fn torus_surface(
    relators: &[Word],
    reflections: &[Motion; 3],
    turn: u32,
) -> Result<BaseSurface, EmbedError> {
    let extra = relators.get(3).ok_or(EmbedError::NoLattice)?;
    let identity = Motion {
        linear: DMat3::IDENTITY,
        shift: DVec3::ZERO,
    };
    let t = extra
        .0
        .iter()
        .fold(identity, |acc, &s| acc.then(&reflections[s as usize]));
    if (t.linear - DMat3::IDENTITY).abs_diff_eq(DMat3::ZERO, SAME_MATRIX) {
        let v = DVec2::new(t.shift.x, t.shift.y);
        let angle = 2.0 * PI / turn as f64;
        let w = DMat2::from_angle(angle) * v;
        Ok(BaseSurface::Torus {
            to_lattice: DMat2::from_cols(v, w).inverse(),
            major: 1.0,
            minor: std::f64::consts::FRAC_1_SQRT_2,
        })
    } else {
        Err(EmbedError::NotATranslation(extra.to_string()))
    }
}

impl BaseSurface {
    /// The point with the given weights of the given points (normalised on the sphere): on a
    /// shared side both neighbours get the same point from the same two ends.
    pub fn blend(&self, points: &[DVec3], weights: &[f64]) -> DVec3 {
        let sum: DVec3 = points.iter().zip(weights).map(|(p, &w)| *p * w).sum();
        match self {
            BaseSurface::Sphere => sum.normalize(),
            BaseSurface::Torus { .. } => sum,
        }
    }

    /// Distance on the base surface (the flat metric for the torus, modulo its lattice).
    pub fn distance(&self, x: DVec3, y: DVec3) -> f64 {
        match self {
            BaseSurface::Sphere => x.cross(y).length().atan2(x.dot(y)),
            BaseSurface::Torus { to_lattice, .. } => {
                let from_lattice = to_lattice.inverse();
                let d = *to_lattice * DVec2::new(x.x - y.x, x.y - y.y);
                let reduced = d - d.round();
                let mut best = f64::INFINITY;
                for i in -1..=1 {
                    for j in -1..=1 {
                        let shift = reduced + DVec2::new(i as f64, j as f64);
                        best = best.min((from_lattice * shift).length());
                    }
                }
                best
            }
        }
    }

    /// The point at distance `radius` from `centre`, in the direction of `toward` turned by
    /// `fraction` of the angle toward `then` (for arcs around a chopped corner).
    pub fn around(
        &self,
        centre: DVec3,
        toward: DVec3,
        then: DVec3,
        fraction: f64,
        radius: f64,
    ) -> DVec3 {
        let tangent = |x: DVec3| match self {
            BaseSurface::Sphere => (x - centre * x.dot(centre)).normalize(),
            BaseSurface::Torus { .. } => (x - centre).normalize(),
        };
        let (t0, t1) = (tangent(toward), tangent(then));
        let across = t1 - t0 * t0.dot(t1);
        let dir = if across.length() < ROUNDING {
            t0
        } else {
            let angle = across.length().atan2(t0.dot(t1)) * fraction;
            t0 * angle.cos() + across.normalize() * angle.sin()
        };
        match self {
            BaseSurface::Sphere => centre * radius.cos() + dir * radius.sin(),
            BaseSurface::Torus { .. } => centre + dir * radius,
        }
    }

    /// The 3D position and outward unit normal of a base point.
    pub fn to_space(&self, x: DVec3) -> (DVec3, DVec3) {
        match self {
            BaseSurface::Sphere => (x, x),
            BaseSurface::Torus {
                to_lattice,
                major,
                minor,
            } => {
                let st = *to_lattice * DVec2::new(x.x, x.y);
                let (theta, u) = (2.0 * PI * st.x, 2.0 * PI * st.y);
                // The isothermal coordinate u = ∫ minor dφ / (major + minor·cos φ), inverted; its
                // period is 2π exactly when minor = major/√2.
                let k = ((major + minor) / (major - minor)).sqrt();
                let phi = 2.0 * (k * (u / 2.0).sin()).atan2((u / 2.0).cos());
                let normal =
                    DVec3::new(phi.cos() * theta.cos(), phi.cos() * theta.sin(), phi.sin());
                let centre = DVec3::new(major * theta.cos(), major * theta.sin(), 0.0);
                (centre + normal * *minor, normal)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;

    fn embedding(name: &str) -> (RegularMap<'static>, Embedding) {
        let map = Catalogue::shipped().find(name).unwrap();
        let r = RegularMap::build(map).unwrap();
        let (p, q) = map.pq();
        let e = embed(&r.group, p, q, &map.relators()).unwrap();
        (r, e)
    }

    #[test]
    fn corners_of_one_coset_meet_in_one_point_and_distinct_cosets_do_not() {
        for entry in Catalogue::shipped().entries.iter().filter(|e| e.genus <= 1) {
            let name = &entry.name;
            let (r, e) = embedding(name);
            for (k, gens) in [[0u8, 1], [1, 2], [2, 0]].iter().enumerate() {
                let cosets = r.group.generator_cosets(gens);
                let mut first: Vec<Option<DVec3>> = vec![None; cosets.classes];
                for g in 0..r.group.order() {
                    let x = e.corners[g][k];
                    let c = cosets.class_of[g] as usize;
                    match first[c] {
                        None => first[c] = Some(x),
                        Some(y) => assert!(e.surface.distance(x, y) < 1e-9, "{name} corner {k}"),
                    }
                }
                for i in 0..first.len() {
                    for j in i + 1..first.len().min(i + 40) {
                        let d = e.surface.distance(first[i].unwrap(), first[j].unwrap());
                        assert!(d > 1e-6, "{name}: corners {i} and {j} of type {k} coincide");
                    }
                }
            }
        }
    }

    #[test]
    fn spherical_triangles_tile_the_sphere() {
        for entry in Catalogue::shipped().entries.iter().filter(|e| e.genus == 0) {
            let (_, e) = embedding(&entry.name);
            // tan(E/2) = |a·(b×c)| / (1 + a·b + b·c + c·a) for the spherical excess E.
            let total: f64 = e
                .corners
                .iter()
                .map(|[a, b, c]| {
                    let num = a.dot(b.cross(*c)).abs();
                    let den = 1.0 + a.dot(*b) + b.dot(*c) + c.dot(*a);
                    2.0 * num.atan2(den)
                })
                .sum();
            assert!((total - 4.0 * PI).abs() < 1e-9, "{}: {total}", entry.name);
            for c in &e.corners {
                assert!(c.iter().all(|x| (x.length() - 1.0).abs() < 1e-9));
            }
        }
    }
}
