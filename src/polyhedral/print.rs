//! Prints of polyhedral realizations (issue #29, item 4): a proven polyhedron of a triangle map
//! as the decorated surface fabrication takes — each map face one flat triangle, numbered by
//! its face coset and coloured as the map's other prints are, its sides as straight two-point edges, its corners the map's
//! vertices — and its bodies and checks through the same fabrication as every other print.

use super::certificate::Certificate;
use super::complex::{Complex, sorted};
use crate::decorated::{DecoratedError, DecoratedSurface};
use crate::fabricate::bodies::{FabricateError, Fabrication, fabricate};
use crate::fabricate::package::{Timings, elapsed_ms, peak_memory_mib};
use crate::fabricate::profile::{Profile, Style};
use crate::fabricate::report::FabricationReport;
use crate::mesh::TriMesh;
use crate::regular::{MapFacts, RegularMap};
use glam::DVec3;
use std::collections::{HashMap, VecDeque};
use std::time::Instant;
use thiserror::Error;

/// Why a certificate's polyhedron could not be made into a print.
#[derive(Debug, Error)]
pub enum PolyhedronPrintError {
    /// No relabelling of the certificate's vertices carries its triangles onto the map's faces.
    #[error("{map}: the certificate's triangles are not the map's faces")]
    NotTheMapsFaces {
        /// The map's name.
        map: String,
    },
    /// The triangles cannot be oriented consistently (the surface is not orientable).
    #[error("{map}: the triangles cannot be oriented consistently")]
    NotOrientable {
        /// The map's name.
        map: String,
    },
    /// The decorated surface broke one of its structural rules.
    #[error(transparent)]
    Surface(#[from] DecoratedError),
    /// The bodies could not be built.
    #[error(transparent)]
    Fabricate(#[from] FabricateError),
}

/// A polyhedron's print: the decorated surface, its bodies, their checks, the time spent.
pub struct PolyhedronPrint {
    /// The map's facts.
    pub facts: MapFacts,
    /// The polyhedron as a decorated surface (in the certificate's real coordinates).
    pub surface: DecoratedSurface,
    /// The bodies.
    pub fabrication: Fabrication,
    /// Their checks.
    pub checks: FabricationReport,
    /// Time and peak memory per stage.
    pub timings: Timings,
}

/// The polyhedron of a certificate (already verified against `complex`, the map's complex) as
/// a decorated surface. Its faces are numbered by face coset, as a space model's are, and
/// coloured as every print's are ([`DecoratedSurface::colour_faces`] with at most
/// `colour_limit` colours), so the polyhedron's colours are those of the map's space-model
/// print. Not the coset colourings themselves: the fewest colours by cosets the search finds for
/// Klein's map is 28 (its face stabiliser S3 lies in no proper subgroup of PGL(2,7) larger than D12), beyond the palette.
pub fn polyhedron_surface(
    map: &RegularMap,
    complex: &Complex,
    certificate: &Certificate,
    colour_limit: usize,
) -> Result<DecoratedSurface, PolyhedronPrintError> {
    let name = map.map.name();
    let found = Complex {
        vertex_count: certificate.points.len(),
        triangles: certificate.triangles.clone(),
    };
    let face_of_triangle = faces_of(complex, &found)
        .ok_or_else(|| PolyhedronPrintError::NotTheMapsFaces { map: name.clone() })?;
    let at_side = found.edge_triangles();
    let triangles = oriented(&found.triangles, &at_side)
        .ok_or_else(|| PolyhedronPrintError::NotOrientable { map: name.clone() })?;
    let polyhedron = certificate.real_polyhedron();
    let mut mesh = TriMesh {
        positions: polyhedron.points.iter().map(|&p| DVec3::from(p)).collect(),
        triangles,
    };
    turn_outward(&mut mesh);
    // Every side once, as a two-point edge (lower vertex first), in order.
    let mut edges: Vec<Vec<u32>> = at_side.into_keys().map(|s| s.to_vec()).collect();
    edges.sort_unstable();
    let (p, q) = map.map.pq();
    let mut surface = DecoratedSurface {
        name,
        genus: map.map.genus(),
        p,
        q,
        colour_of_triangle: Vec::new(),
        face_of_triangle,
        palette: Vec::new(),
        edges,
        vertices: (0..mesh.positions.len() as u32).collect(),
        mesh,
    };
    surface.colour_faces(colour_limit);
    surface.validate()?;
    Ok(surface)
}

/// The map face (face coset of the flag group, the complex's triangle number) of each of the
/// certificate's triangles (`found`), through the relabelling that carries them onto the
/// complex.
fn faces_of(complex: &Complex, found: &Complex) -> Option<Vec<u32>> {
    let relabel = found.isomorphism_to(complex)?;
    let face: HashMap<[u32; 3], u32> = complex
        .triangles
        .iter()
        .enumerate()
        .map(|(f, &t)| (sorted(t), f as u32))
        .collect();
    found
        .triangles
        .iter()
        .map(|t| face.get(&sorted(t.map(|v| relabel[v as usize]))).copied())
        .collect()
}

/// The triangles turned so that each side is walked one way by one triangle and the other way
/// by the other (breadth first from the first triangle), `at_side` giving the triangles at each
/// side; None when no such turning exists.
fn oriented(
    triangles: &[[u32; 3]],
    at_side: &HashMap<[u32; 2], Vec<u32>>,
) -> Option<Vec<[u32; 3]>> {
    let mut turned: Vec<Option<[u32; 3]>> = vec![None; triangles.len()];
    for start in 0..triangles.len() {
        if turned[start].is_some() {
            continue;
        }
        turned[start] = Some(triangles[start]);
        let mut queue = VecDeque::from([start]);
        while let Some(t) = queue.pop_front() {
            let [a, b, c] = turned[t]?;
            for [u, v] in [[a, b], [b, c], [c, a]] {
                for &n in &at_side[&[u.min(v), u.max(v)]] {
                    let n = n as usize;
                    // The neighbour must walk this side as v → u.
                    let want = agreeing(triangles[n], [v, u]);
                    match turned[n] {
                        Some(done) if n != t && done != want => return None,
                        Some(_) => {}
                        None => {
                            turned[n] = Some(want);
                            queue.push_back(n);
                        }
                    }
                }
            }
        }
    }
    turned.into_iter().collect()
}

/// The triangle, reversed if needed, so that it walks from `side[0]` to `side[1]`.
fn agreeing(t: [u32; 3], side: [u32; 2]) -> [u32; 3] {
    let walks = |[a, b, c]: [u32; 3]| [[a, b], [b, c], [c, a]].contains(&side);
    if walks(t) { t } else { [t[0], t[2], t[1]] }
}

/// Turns a consistently oriented mesh over when its enclosed volume is negative, so that the
/// normals point outward, as the fabrication's offsets expect.
fn turn_outward(mesh: &mut TriMesh) {
    if mesh.volume() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
}

/// The print of a verified certificate's polyhedron with a profile (`style` overrides the
/// profile's): the surface, the bodies through [`fabricate`], and their checks, timed.
pub fn print_polyhedron(
    map: &RegularMap,
    complex: &Complex,
    certificate: &Certificate,
    profile: &Profile,
    style: Option<Style>,
) -> Result<PolyhedronPrint, PolyhedronPrintError> {
    let mut timings = Timings::default();
    let started = Instant::now();
    let facts = map.facts();
    timings.group_ms = elapsed_ms(started);
    timings.peak_memory_mib.group = peak_memory_mib();
    let started = Instant::now();
    let surface = polyhedron_surface(map, complex, certificate, profile.colours.limit as usize)?;
    timings.surface_ms = elapsed_ms(started);
    timings.peak_memory_mib.surface = peak_memory_mib();
    let started = Instant::now();
    let fabrication = fabricate(&surface, profile, style)?;
    timings.bodies_ms = elapsed_ms(started);
    timings.peak_memory_mib.bodies = peak_memory_mib();
    let started = Instant::now();
    let checks = FabricationReport::of(&fabrication, profile);
    timings.checks_ms = elapsed_ms(started);
    timings.peak_memory_mib.checks = peak_memory_mib();
    Ok(PolyhedronPrint {
        facts,
        surface,
        fabrication,
        checks,
        timings,
    })
}
