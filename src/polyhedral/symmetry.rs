//! Rotational symmetry for the polyhedral search. A regular map's automorphisms permute its
//! vertices; when the straightened space model carries one of them nearly as a rotation of
//! space, the start is made exactly symmetric under it and the search moves whole orbits. A
//! rotation of order k leaves about a k-th of the unknowns, and a move that removes a crossing
//! removes its k images with it. The symmetry only shapes the search: the certificate is
//! checked pair by pair as any other.

use super::check::Polyhedron;
use super::complex::{Complex, sorted};
use super::exact::Point;
use glam::{DMat3, DVec3};
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

/// How far the space model may be from carrying an automorphism as a rotation, in mean edge
/// lengths (root mean square over the vertices), and still be made symmetric under it: a
/// quarter edge is small enough that averaging each orbit keeps the model's shape, and so
/// roughly its crossings; large enough for the wobble of the model and its straightening.
pub const ROTATION_FIT: f64 = 0.25;

/// Which symmetry the search keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SymmetryChoice {
    /// None: every vertex moves alone.
    #[default]
    Off,
    /// The rotation of highest order the space model carries within [`ROTATION_FIT`], if any.
    Auto,
    /// A rotation of this order, if the space model carries one within [`ROTATION_FIT`].
    Order(u32),
}

impl FromStr for SymmetryChoice {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "off" => Ok(SymmetryChoice::Off),
            "auto" => Ok(SymmetryChoice::Auto),
            _ => match s.parse::<u32>() {
                Ok(k) if k >= 2 => Ok(SymmetryChoice::Order(k)),
                _ => Err(format!(
                    "`{s}` is no symmetry: expected off, auto, or a rotation order of 2 or more"
                )),
            },
        }
    }
}

impl fmt::Display for SymmetryChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SymmetryChoice::Off => write!(f, "off"),
            SymmetryChoice::Auto => write!(f, "auto"),
            SymmetryChoice::Order(k) => write!(f, "{k}"),
        }
    }
}

/// A rotation of space about the z axis that carries a map automorphism: the point of vertex v
/// turned by `angle` is the point of vertex `image[v]`.
#[derive(Clone, Debug)]
pub struct Rotation {
    /// The automorphism on vertices.
    pub image: Vec<u32>,
    /// The automorphism on triangles: triangle t's corners go to triangle `triangle_image[t]`'s.
    pub triangle_image: Vec<u32>,
    /// Its order k.
    pub order: u32,
    /// The angle about z, 2π m / k for some m prime to k.
    pub angle: f64,
}

/// The symmetry a search kept, for its report.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct SymmetryReport {
    /// Order of the rotation.
    pub order: u32,
    /// How far the space model was from it, in mean edge lengths (root mean square).
    pub misfit: f64,
    /// Vertex orbits: the points the search moves.
    pub orbits: usize,
}

impl Rotation {
    /// Point p turned `times` times about z.
    pub fn turn(&self, p: Point, times: u32) -> Point {
        let (s, c) = (self.angle * times as f64).sin_cos();
        [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
    }

    /// Vertex v moved to p and its orbit moved with it, so that the rotation still carries the
    /// polyhedron; a vertex its rotation's powers fix before the k-th goes onto the axis.
    pub fn orbit_moves(&self, v: u32, p: Point) -> Vec<(u32, Point)> {
        let orbit = self.orbit(v);
        let p = if orbit.len() < self.order as usize {
            [0.0, 0.0, p[2]]
        } else {
            p
        };
        (0..)
            .zip(orbit)
            .map(|(times, w)| (w, self.turn(p, times)))
            .collect()
    }

    /// v, its image, its image's image, … up to v again.
    pub fn orbit(&self, v: u32) -> Vec<u32> {
        let mut out = vec![v];
        let mut w = self.image[v as usize];
        while w != v {
            out.push(w);
            w = self.image[w as usize];
        }
        out
    }

    /// A set of pairs of triangles with every image of each under the rotation's powers.
    pub fn close(&self, pairs: HashSet<(u32, u32)>) -> HashSet<(u32, u32)> {
        let mut out = HashSet::with_capacity(pairs.len() * self.order as usize);
        for (s, t) in pairs {
            let (mut s, mut t) = (s, t);
            for _ in 0..self.order {
                out.insert((s.min(t), s.max(t)));
                (s, t) = (
                    self.triangle_image[s as usize],
                    self.triangle_image[t as usize],
                );
            }
        }
        out
    }

    /// The least vertex of each orbit.
    pub fn representatives(&self) -> Vec<u32> {
        (0..self.image.len() as u32)
            .filter(|&v| self.orbit(v).iter().all(|&w| w >= v))
            .collect()
    }
}

/// How well an automorphism is carried by a rotation about an axis through the centroid.
struct Fit {
    centre: DVec3,
    axis: DVec3,
    angle: f64,
    misfit: f64,
}

/// The order of a permutation (the least common multiple of its cycle lengths).
fn order(image: &[u32]) -> u32 {
    let gcd = |mut a: u32, mut b: u32| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let mut seen = vec![false; image.len()];
    let mut lcm = 1;
    for v in 0..image.len() {
        let mut length = 0;
        let mut w = v;
        while !seen[w] {
            seen[w] = true;
            w = image[w] as usize;
            length += 1;
        }
        if length > 0 {
            lcm = lcm / gcd(lcm, length) * length;
        }
    }
    lcm
}

/// The rotation of order k that best carries each point to its image's: the axis from the
/// sum of x × R x (which is along the axis for an exact rotation, the orbit centroids lying
/// on it), the angle snapped to the nearest multiple of 2π / k, and the misfit it leaves.
fn fit(points: &[DVec3], image: &[u32], k: u32, edge_length: f64) -> Option<Fit> {
    let centre = points.iter().sum::<DVec3>() / points.len() as f64;
    let pairs =
        || (0..points.len()).map(|v| (points[v] - centre, points[image[v] as usize] - centre));
    let axis = pairs()
        .map(|(x, y)| x.cross(y))
        .sum::<DVec3>()
        .try_normalize()?;
    let flat = |x: DVec3| x - axis * axis.dot(x);
    let (cos, sin) = pairs().fold((0.0, 0.0), |(c, s), (x, y)| {
        let (x, y) = (flat(x), flat(y));
        (c + x.dot(y), s + axis.dot(x.cross(y)))
    });
    let step = TAU / k as f64;
    let angle = ((sin.atan2(cos) / step).round().max(1.0)) * step;
    let turn = DMat3::from_axis_angle(axis, angle);
    let square: f64 = pairs().map(|(x, y)| (turn * x - y).length_squared()).sum();
    let misfit = (square / points.len() as f64).sqrt() / edge_length;
    Some(Fit {
        centre,
        axis,
        angle,
        misfit,
    })
}

/// The rotation the search keeps under `choice`, and the polyhedron made exactly symmetric
/// under it (moved so that its axis is z), with its report; None when the choice is off or
/// the space model carries no such rotation.
pub fn symmetric_start(
    poly: &Polyhedron,
    choice: SymmetryChoice,
    edge_length: f64,
) -> Option<(Polyhedron, Rotation, SymmetryReport)> {
    let wanted = |k: u32| match choice {
        SymmetryChoice::Off => false,
        SymmetryChoice::Auto => k >= 2,
        SymmetryChoice::Order(order) => k == order,
    };
    let points: Vec<DVec3> = poly.points.iter().map(|&p| DVec3::from_array(p)).collect();
    let complex = Complex {
        vertex_count: poly.points.len(),
        triangles: poly.triangles.clone(),
    };
    let (image, k, fit) = complex
        .automorphisms()
        .into_iter()
        .map(|image| (order(&image), image))
        .filter(|(k, _)| wanted(*k))
        .filter_map(|(k, image)| Some((fit(&points, &image, k, edge_length)?, k, image)))
        .filter(|(fit, _, _)| fit.misfit <= ROTATION_FIT)
        // Highest order first, then the closest fit; the first such in the automorphisms'
        // order, so a seed fixes the run.
        .min_by(|a, b| b.1.cmp(&a.1).then(a.0.misfit.total_cmp(&b.0.misfit)))
        .map(|(fit, k, image)| (image, k, fit))?;
    let triangle_image = triangle_image(&poly.triangles, &image);
    let rotation = Rotation {
        triangle_image,
        image,
        order: k,
        angle: fit.angle,
    };
    let symmetric = averaged(poly, &points, &rotation, &fit);
    let report = SymmetryReport {
        order: k,
        misfit: fit.misfit,
        orbits: rotation.representatives().len(),
    };
    Some((symmetric, rotation, report))
}

/// Where an automorphism of the vertices takes each triangle.
fn triangle_image(triangles: &[[u32; 3]], image: &[u32]) -> Vec<u32> {
    let index: HashMap<[u32; 3], u32> = (0..)
        .zip(triangles)
        .map(|(t, &corners)| (sorted(corners), t))
        .collect();
    triangles
        .iter()
        .map(|t| index[&sorted(t.map(|v| image[v as usize]))])
        .collect()
}

/// The points in the frame whose z axis is the rotation's, each orbit replaced by the orbit of
/// the mean of its points turned back to its representative.
fn averaged(poly: &Polyhedron, points: &[DVec3], rotation: &Rotation, fit: &Fit) -> Polyhedron {
    let (x, y) = fit.axis.any_orthonormal_pair();
    let frame = DMat3::from_cols(x, y, fit.axis).transpose();
    let local: Vec<Point> = points
        .iter()
        .map(|&p| (frame * (p - fit.centre)).to_array())
        .collect();
    let mut out = local.clone();
    for r in rotation.representatives() {
        let orbit = rotation.orbit(r);
        let turns = orbit.len() as u32;
        let back = |(times, &w): (u32, &u32)| {
            let p = local[w as usize];
            // Turned back by `times`: forward by the rest of the full turn.
            DVec3::from_array(rotation.turn(p, rotation.order - times % rotation.order))
        };
        let mean = (0..).zip(&orbit).map(back).sum::<DVec3>() / turns as f64;
        for (w, p) in rotation.orbit_moves(r, mean.to_array()) {
            out[w as usize] = p;
        }
    }
    Polyhedron {
        points: out,
        triangles: poly.triangles.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_read_back_as_written() {
        for choice in [
            SymmetryChoice::Off,
            SymmetryChoice::Auto,
            SymmetryChoice::Order(7),
        ] {
            assert_eq!(choice.to_string().parse::<SymmetryChoice>(), Ok(choice));
        }
        for bad in ["1", "0", "seven", ""] {
            let error = bad.parse::<SymmetryChoice>().unwrap_err();
            assert!(error.contains(&format!("`{bad}`")), "{error}");
        }
    }

    #[test]
    fn orders_are_the_cycle_lengths_lcm() {
        assert_eq!(order(&[0, 1, 2]), 1);
        assert_eq!(order(&[1, 2, 0, 4, 3]), 6);
        assert_eq!(order(&[1, 0, 3, 2]), 2);
    }
}
