//! The exact check of a polyhedron: every triangle proper, every pair of triangles meeting only
//! where the complex says (nowhere, in the common corner, or in the common side). Pairs without
//! a common corner come from a BVH over the triangles' boxes (a pair whose boxes are apart
//! cannot meet); pairs with one come from the vertex stars.

use super::exact::{self, Point, Separation};
use crate::mesh::obj::ObjWriter;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use thiserror::Error;

/// Vertex positions and triangles: a candidate polyhedral realization.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    /// The position of each vertex.
    pub points: Vec<Point>,
    /// Triangles as vertex triples.
    pub triangles: Vec<[u32; 3]>,
}

/// How one pair of triangles was found to meet properly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Contact {
    /// No common corner, and no common point.
    Apart {
        /// The reason they are apart.
        by: Separation,
    },
    /// One common corner, and only that point in common.
    Corner,
    /// One common side, and only that side in common.
    Side,
}

/// A pair of triangles that meet where they may not.
#[derive(Clone, Debug, Error, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Improper {
    /// A triangle's corners are collinear.
    #[error("triangle {triangle} is degenerate: its corners are collinear")]
    Degenerate {
        /// The triangle.
        triangle: u32,
    },
    /// Two triangles with no common corner have a common point.
    #[error("triangles {first} and {second} have no common corner but meet")]
    Cross {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
    },
    /// Two triangles meet beyond their one common corner.
    #[error("triangles {first} and {second} meet beyond their common corner {corner}")]
    BeyondCorner {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
        /// Their common corner.
        corner: u32,
    },
    /// Two triangles with a common side lie in one plane on the same side of it.
    #[error("triangles {first} and {second} fold onto each other along side {side:?}")]
    Folded {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
        /// Their common side.
        side: [u32; 2],
    },
    /// Two triangles with the same three corners.
    #[error("triangles {first} and {second} have the same corners")]
    Repeated {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
    },
}

/// One checked pair of triangles, lower number first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PairCheck {
    /// The lower-numbered triangle.
    pub first: u32,
    /// The other.
    pub second: u32,
    /// How they were found to meet properly.
    pub contact: Contact,
}

impl Polyhedron {
    /// The corners of triangle t.
    pub fn corners(&self, t: u32) -> [Point; 3] {
        self.triangles[t as usize].map(|v| self.points[v as usize])
    }

    /// The polyhedron as Wavefront OBJ text (1-based faces) under a comment line.
    pub fn obj(&self, header: &str) -> String {
        let mut obj = ObjWriter::new();
        obj.comment(header);
        for &point in &self.points {
            obj.exact_vertex(point);
        }
        for &triangle in &self.triangles {
            obj.triangle(triangle);
        }
        obj.finish()
    }

    /// Checks every pair of triangles exactly. On success, the pairs whose boxes meet or that
    /// share a corner, with how each was settled; every other pair is apart by its boxes.
    pub fn check(&self) -> Result<Vec<PairCheck>, Improper> {
        let mut improper = Vec::new();
        let pairs = self.check_all(&mut improper);
        match improper.into_iter().min_by_key(improper_order) {
            Some(e) => Err(e),
            None => Ok(pairs),
        }
    }

    /// Every improper pair (and degenerate triangle), for a search to count.
    pub fn improper_pairs(&self) -> Vec<Improper> {
        let mut improper = Vec::new();
        self.check_all(&mut improper);
        improper
    }

    fn check_all(&self, improper: &mut Vec<Improper>) -> Vec<PairCheck> {
        for t in 0..self.triangles.len() as u32 {
            if exact::is_degenerate(self.corners(t)) {
                improper.push(Improper::Degenerate { triangle: t });
            }
        }
        if !improper.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::new();
        for (first, second) in self.candidate_pairs() {
            match self.check_pair(first, second) {
                Ok(contact) => out.push(PairCheck {
                    first,
                    second,
                    contact,
                }),
                Err(e) => improper.push(e),
            }
        }
        out
    }

    /// Pairs of triangles with meeting boxes or a common corner, each once, lower first.
    pub fn candidate_pairs(&self) -> BTreeSet<(u32, u32)> {
        let mut pairs = BTreeSet::new();
        if self.triangles.is_empty() {
            return pairs;
        }
        let boxes: Vec<Aabb> = (0..self.triangles.len() as u32)
            .map(|t| triangle_box(self.corners(t)))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        pairs.extend(
            bvh.leaf_pairs(&bvh, |a, b| a.intersects(b))
                .filter(|&(i, j)| i < j),
        );
        let mut star: Vec<Vec<u32>> = vec![Vec::new(); self.points.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &v in tri {
                star[v as usize].push(t as u32);
            }
        }
        for ts in &star {
            for (k, &i) in ts.iter().enumerate() {
                pairs.extend(ts[k + 1..].iter().map(|&j| (i.min(j), i.max(j))));
            }
        }
        pairs
    }

    /// Checks one pair of proper triangles (first < second) by their common corners.
    pub fn check_pair(&self, first: u32, second: u32) -> Result<Contact, Improper> {
        let (t, u) = (
            self.triangles[first as usize],
            self.triangles[second as usize],
        );
        let common: Vec<u32> = t.iter().copied().filter(|v| u.contains(v)).collect();
        let point = |v: u32| self.points[v as usize];
        match common[..] {
            [] => match exact::separation(self.corners(first), self.corners(second)) {
                Some(by) => Ok(Contact::Apart { by }),
                None => Err(Improper::Cross { first, second }),
            },
            [corner] => {
                let t_pts = starting_with(t, &[corner]).map(point);
                let u_pts = starting_with(u, &[corner]).map(point);
                exact::meet_only_in_corner(t_pts, u_pts)
                    .then_some(Contact::Corner)
                    .ok_or(Improper::BeyondCorner {
                        first,
                        second,
                        corner,
                    })
            }
            [x, y] => {
                let t_pts = starting_with(t, &[x, y]).map(point);
                let u_pts = starting_with(u, &[x, y]).map(point);
                exact::meet_only_in_side(t_pts, u_pts)
                    .then_some(Contact::Side)
                    .ok_or(Improper::Folded {
                        first,
                        second,
                        side: [x, y],
                    })
            }
            _ => Err(Improper::Repeated { first, second }),
        }
    }
}

/// The corners of a triangle with the given common ones first, in the order given.
fn starting_with(t: [u32; 3], first: &[u32]) -> [u32; 3] {
    let mut out = [0; 3];
    out[..first.len()].copy_from_slice(first);
    let rest = t.iter().filter(|v| !first.contains(v));
    for (slot, &v) in out[first.len()..].iter_mut().zip(rest) {
        *slot = v;
    }
    out
}

/// Reports degenerate triangles before pairs, then by the pair's numbers.
fn improper_order(e: &Improper) -> (u32, u32) {
    match *e {
        Improper::Degenerate { triangle } => (0, triangle),
        Improper::Cross { first, second }
        | Improper::BeyondCorner { first, second, .. }
        | Improper::Folded { first, second, .. }
        | Improper::Repeated { first, second } => (first + 1, second),
    }
}

/// The bounding box of a triangle, in parry's vector type.
fn triangle_box(t: [Point; 3]) -> Aabb {
    let v = |i: usize, f: fn(f64, f64) -> f64| f(f(t[0][i], t[1][i]), t[2][i]);
    Aabb::new(
        Vector::new(v(0, f64::min), v(1, f64::min), v(2, f64::min)),
        Vector::new(v(0, f64::max), v(1, f64::max), v(2, f64::max)),
    )
}
