//! The certificate of a polyhedral realization: the vertices on an integer grid (so the file's
//! own numbers are checked, not a rounding of them), the triangles, and how every pair of
//! triangles whose boxes meet was found proper. [`verify`] checks a certificate alone against a
//! map's simplicial complex; [`Summary`] gives the smallest dihedral angle and the smallest
//! distance between faces that do not touch.

use super::check::{Contact, Improper, PairCheck, Polyhedron};
use super::complex::Complex;
use super::exact::{self, Point, Separation};
use crate::clearance::segment_distance;
use crate::fabricate::drain::point_triangle_distance;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use thiserror::Error;

/// The `format` field of every certificate this version writes and reads.
pub const FORMAT: &str = "regmap-polyhedral-certificate/1";

/// Grid coordinates stay below 2^GRID_BITS in size: fine enough (about 10⁻⁹ of the model's
/// extent) that rounding rarely undoes a realization, and far inside the 2^53 below which every
/// integer is a double, so the checks read the grid values exactly.
pub const GRID_BITS: i32 = 30;

/// Largest grid coordinate a certificate may hold: every integer up to it is exactly a double.
pub const MAX_COORDINATE: i64 = 1 << 53;

/// A polyhedral realization with the reasons it is one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// Always [`FORMAT`].
    pub format: String,
    /// The map's name.
    pub map: String,
    /// A point's coordinates are its grid values divided by 2^scale_bits.
    pub scale_bits: i32,
    /// Each vertex on the grid.
    pub points: Vec<[i64; 3]>,
    /// Triangles as vertex triples.
    pub triangles: Vec<[u32; 3]>,
    /// Every pair of triangles whose boxes meet or that share a corner, with how it is proper;
    /// every other pair is apart by its boxes.
    pub pairs: Vec<PairCheck>,
    /// Summary numbers, in the real coordinates.
    pub summary: Summary,
}

/// What a certificate shows, in numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Vertices.
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
    /// Pairs of triangles settled by each kind of contact (`boxes` counts also the pairs the
    /// list leaves out).
    pub contacts: BTreeMap<String, usize>,
    /// The smallest angle between the two triangles at a common side, in degrees.
    pub min_dihedral_degrees: f64,
    /// The smallest distance between two triangles without a common corner (real units).
    pub min_distance: f64,
    /// The smallest distance relative to the largest extent of the vertices' bounding box.
    pub min_distance_relative: f64,
}

/// Why a certificate does not prove a realization of the map.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum CertificateError {
    /// The text is not a certificate.
    #[error("{file}: not a polyhedral certificate: {message}")]
    Parse {
        /// The file's name.
        file: String,
        /// What the JSON reader said.
        message: String,
    },
    /// Another format or version.
    #[error("format is {found:?}, expected {FORMAT:?}")]
    Format {
        /// The format field found.
        found: String,
    },
    /// A triangle names a vertex that is not there.
    #[error("triangle {triangle} names vertex {vertex}, but there are {count} vertices")]
    VertexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// The vertex it names.
        vertex: u32,
        /// How many points there are.
        count: usize,
    },
    /// A grid coordinate beyond [`MAX_COORDINATE`].
    #[error("point {point} has coordinate {value}, beyond ±2^53")]
    CoordinateTooLarge {
        /// The point.
        point: usize,
        /// The coordinate.
        value: i64,
    },
    /// A scale beyond what a double can hold.
    #[error("scale_bits {0} is outside -1000..=1000")]
    Scale(i32),
    /// The triangles are not the map's faces under any relabelling of the vertices.
    #[error(
        "the triangles are not the map's faces: {vertices} vertices and {triangles} triangles \
         against the map's {map_vertices} and {map_triangles}{}",
        if *.counts_match { ", and no relabelling of the vertices matches them" } else { "" }
    )]
    NotTheMap {
        /// Vertices in the certificate.
        vertices: usize,
        /// Triangles in the certificate.
        triangles: usize,
        /// The map's vertices.
        map_vertices: usize,
        /// The map's faces.
        map_triangles: usize,
        /// Whether the counts agree (and only the relabelling failed).
        counts_match: bool,
    },
    /// Two triangles meet improperly, or a triangle is degenerate.
    #[error(transparent)]
    Improper(#[from] Improper),
    /// A pair's stated contact does not hold.
    #[error("triangles {first} and {second}: the stated contact {claimed:?} does not hold")]
    ClaimFails {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
        /// What the certificate says.
        claimed: Contact,
    },
    /// A pair whose boxes meet, or that shares a corner, is not in the list.
    #[error("triangles {first} and {second} are not apart by boxes and not in the list")]
    Unlisted {
        /// The lower-numbered triangle.
        first: u32,
        /// The other.
        second: u32,
    },
}

impl Certificate {
    /// Rounds a polyhedron to the grid and checks it there: the certificate, or the first
    /// improper pair of the rounded polyhedron.
    pub fn build(map: &str, polyhedron: &Polyhedron) -> Result<Certificate, Improper> {
        let scale_bits = scale_bits_for(&polyhedron.points);
        let scale = 2f64.powi(scale_bits);
        let points: Vec<[i64; 3]> = polyhedron
            .points
            .iter()
            .map(|p| p.map(|x| (x * scale).round() as i64))
            .collect();
        let grid = grid_polyhedron(&points, &polyhedron.triangles);
        let pairs = grid.check()?;
        let summary = Summary::of(&grid, &pairs, scale_bits);
        Ok(Certificate {
            format: FORMAT.to_string(),
            map: map.to_string(),
            scale_bits,
            points,
            triangles: polyhedron.triangles.clone(),
            pairs,
            summary,
        })
    }

    /// Reads a certificate from JSON text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Certificate, CertificateError> {
        serde_json::from_str(text).map_err(|e| CertificateError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })
    }

    /// The polyhedron in real coordinates (grid values over 2^scale_bits, exact in f64).
    pub fn real_polyhedron(&self) -> Polyhedron {
        let scale = 2f64.powi(-self.scale_bits);
        Polyhedron {
            points: self
                .points
                .iter()
                .map(|p| p.map(|x| x as f64 * scale))
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// The polyhedron as Wavefront OBJ text (1-based faces), in real coordinates.
    pub fn obj(&self) -> String {
        let header = format!(
            "{}: polyhedral realization, {} vertices, {} triangles (regmap)",
            self.map,
            self.points.len(),
            self.triangles.len()
        );
        self.real_polyhedron().obj(&header)
    }
}

/// The largest scale 2^k that keeps every grid coordinate below 2^GRID_BITS.
fn scale_bits_for(points: &[Point]) -> i32 {
    let extent = points
        .iter()
        .flat_map(|p| p.iter().map(|x| x.abs()))
        .fold(f64::MIN_POSITIVE, f64::max);
    GRID_BITS - extent.log2().ceil() as i32
}

/// The polyhedron with the grid values themselves as coordinates (exact doubles).
fn grid_polyhedron(points: &[[i64; 3]], triangles: &[[u32; 3]]) -> Polyhedron {
    Polyhedron {
        points: points.iter().map(|p| p.map(|x| x as f64)).collect(),
        triangles: triangles.to_vec(),
    }
}

/// Checks a certificate alone: well formed, its triangles the map's faces up to relabelling,
/// every stated contact true on the grid values, and every unlisted pair apart by its boxes.
/// Returns the summary recomputed from the file.
pub fn verify(certificate: &Certificate, map: &Complex) -> Result<Summary, CertificateError> {
    check_form(certificate)?;
    let found = Complex {
        vertex_count: certificate.points.len(),
        triangles: certificate.triangles.clone(),
    };
    if found.isomorphism_to(map).is_none() {
        return Err(CertificateError::NotTheMap {
            vertices: found.vertex_count,
            triangles: found.triangles.len(),
            map_vertices: map.vertex_count,
            map_triangles: map.triangles.len(),
            counts_match: found.vertex_count == map.vertex_count
                && found.triangles.len() == map.triangles.len(),
        });
    }
    let grid = grid_polyhedron(&certificate.points, &certificate.triangles);
    for t in 0..grid.triangles.len() as u32 {
        if exact::is_degenerate(grid.corners(t)) {
            return Err(Improper::Degenerate { triangle: t }.into());
        }
    }
    let listed = check_listed(&grid, &certificate.pairs)?;
    check_unlisted(&grid, &listed)?;
    Ok(Summary::of(
        &grid,
        &certificate.pairs,
        certificate.scale_bits,
    ))
}

fn check_form(certificate: &Certificate) -> Result<(), CertificateError> {
    if certificate.format != FORMAT {
        let found = certificate.format.clone();
        return Err(CertificateError::Format { found });
    }
    if !(-1000..=1000).contains(&certificate.scale_bits) {
        return Err(CertificateError::Scale(certificate.scale_bits));
    }
    for (point, p) in certificate.points.iter().enumerate() {
        if let Some(&value) = p.iter().find(|x| x.unsigned_abs() > MAX_COORDINATE as u64) {
            return Err(CertificateError::CoordinateTooLarge { point, value });
        }
    }
    let count = certificate.points.len();
    for (triangle, t) in certificate.triangles.iter().enumerate() {
        if let Some(&vertex) = t.iter().find(|&&v| v as usize >= count) {
            return Err(CertificateError::VertexOutOfRange {
                triangle,
                vertex,
                count,
            });
        }
    }
    Ok(())
}

/// Checks each listed pair's stated contact; returns the listed pairs.
fn check_listed(
    grid: &Polyhedron,
    pairs: &[PairCheck],
) -> Result<std::collections::HashSet<(u32, u32)>, CertificateError> {
    let n = grid.triangles.len() as u32;
    let mut listed = std::collections::HashSet::new();
    for pair in pairs {
        let (first, second, claimed) = (pair.first, pair.second, pair.contact);
        let fails = CertificateError::ClaimFails {
            first,
            second,
            claimed,
        };
        if first >= second || second >= n {
            return Err(fails);
        }
        if !contact_holds(grid, first, second, claimed)? {
            return Err(fails);
        }
        listed.insert((first, second));
    }
    Ok(listed)
}

/// Whether a stated contact holds; an improper pair is reported as such.
fn contact_holds(
    grid: &Polyhedron,
    first: u32,
    second: u32,
    claimed: Contact,
) -> Result<bool, Improper> {
    let actual = grid.check_pair(first, second)?;
    Ok(match (claimed, actual) {
        (Contact::Apart { by }, Contact::Apart { .. }) => {
            separation_holds(by, grid.corners(first), grid.corners(second))
        }
        (claimed, actual) => claimed == actual,
    })
}

/// Whether the stated separation of two corner-disjoint triangles holds.
fn separation_holds(by: Separation, t: [Point; 3], u: [Point; 3]) -> bool {
    let one_side = |plane: [Point; 3], pts: [Point; 3]| {
        let s = pts.map(|p| exact::orient(plane[0], plane[1], plane[2], p));
        s.iter().all(|&x| x > 0) || s.iter().all(|&x| x < 0)
    };
    match by {
        Separation::Boxes => exact::boxes_apart(t, u),
        Separation::PlaneOfFirst => one_side(t, u),
        Separation::PlaneOfSecond => one_side(u, t),
        Separation::Edges => exact::separation(t, u).is_some(),
    }
}

/// Every pair not listed must share no corner and have disjoint boxes.
fn check_unlisted(
    grid: &Polyhedron,
    listed: &std::collections::HashSet<(u32, u32)>,
) -> Result<(), CertificateError> {
    let n = grid.triangles.len() as u32;
    for first in 0..n {
        let t = grid.triangles[first as usize];
        for second in first + 1..n {
            if listed.contains(&(first, second)) {
                continue;
            }
            let u = grid.triangles[second as usize];
            let shares = t.iter().any(|v| u.contains(v));
            if shares || !exact::boxes_apart(grid.corners(first), grid.corners(second)) {
                return Err(CertificateError::Unlisted { first, second });
            }
        }
    }
    Ok(())
}

impl Summary {
    /// The numbers of a checked polyhedron on the grid.
    pub fn of(grid: &Polyhedron, pairs: &[PairCheck], scale_bits: i32) -> Summary {
        let n = grid.triangles.len();
        let mut contacts: BTreeMap<String, usize> = BTreeMap::new();
        for pair in pairs {
            *contacts.entry(contact_name(pair.contact)).or_default() += 1;
        }
        let unlisted = n * n.saturating_sub(1) / 2 - pairs.len();
        *contacts.entry("boxes".to_string()).or_default() += unlisted;
        let scale = 2f64.powi(-scale_bits);
        let points: Vec<DVec3> = grid
            .points
            .iter()
            .map(|p| DVec3::from_array(*p) * scale)
            .collect();
        let min_distance = min_distance(&points, &grid.triangles);
        let extent = bounding_extent(&points);
        Summary {
            vertices: grid.points.len(),
            triangles: n,
            contacts,
            min_dihedral_degrees: min_dihedral(&points, &grid.triangles),
            min_distance,
            min_distance_relative: min_distance / extent,
        }
    }
}

fn contact_name(contact: Contact) -> String {
    match contact {
        Contact::Apart { by } => match by {
            Separation::Boxes => "boxes",
            Separation::PlaneOfFirst | Separation::PlaneOfSecond => "plane_of_a_triangle",
            Separation::Edges => "edges",
        },
        Contact::Corner => "common_corner",
        Contact::Side => "common_side",
    }
    .to_string()
}

fn bounding_extent(points: &[DVec3]) -> f64 {
    let lo = points.iter().fold(DVec3::INFINITY, |a, &p| a.min(p));
    let hi = points.iter().fold(DVec3::NEG_INFINITY, |a, &p| a.max(p));
    (hi - lo).max_element()
}

/// The smallest angle between the two triangles on a common side, in degrees.
pub fn min_dihedral(points: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    let complex = Complex {
        vertex_count: points.len(),
        triangles: triangles.to_vec(),
    };
    let mut smallest = 180f64;
    for ([x, y], ts) in complex.edge_triangles() {
        let [s, t] = ts[..] else { continue };
        let (px, py) = (points[x as usize], points[y as usize]);
        let axis = (py - px).normalize();
        let off = |tri: u32| {
            let v = triangles[tri as usize]
                .into_iter()
                .find(|&v| v != x && v != y)
                .expect("three corners");
            let d = points[v as usize] - px;
            (d - axis * d.dot(axis)).normalize()
        };
        smallest = smallest.min(off(s).angle_between(off(t)).to_degrees());
    }
    smallest
}

/// The smallest distance between two triangles with no common corner (infinite if none).
pub fn min_distance(points: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    let mut smallest = f64::INFINITY;
    for (i, t) in triangles.iter().enumerate() {
        for u in &triangles[i + 1..] {
            if t.iter().any(|v| u.contains(v)) {
                continue;
            }
            let corners = |tri: &[u32; 3]| tri.map(|v| points[v as usize]);
            smallest = smallest.min(triangle_distance(corners(t), corners(u)));
        }
    }
    smallest
}

/// The distance between two disjoint triangles: the nearest of corner–triangle and side–side
/// distances (one of them is attained when they do not meet).
pub fn triangle_distance(t: [DVec3; 3], u: [DVec3; 3]) -> f64 {
    let corners = t
        .iter()
        .map(|&p| point_triangle_distance(p, u))
        .chain(u.iter().map(|&p| point_triangle_distance(p, t)));
    let sides = (0..9).map(|k| {
        let (i, j) = (k / 3, k % 3);
        segment_distance(t[i], t[(i + 1) % 3], u[j], u[(j + 1) % 3]).0
    });
    corners.chain(sides).fold(f64::INFINITY, f64::min)
}
