//! The search for a polyhedral realization of a triangle map: start from the map vertices of its
//! verified space model, straighten every face into the triangle on its corners, then remove the
//! improper pairs by seeded random moves of their vertices, kept by the tangle they leave (the
//! improper pairs weighted by their crossings' lengths), with a repulsion step between
//! non-adjacent vertices now and then to open up crowded places. At a temperature above 0,
//! moves that raise the tangle are kept now and then too (simulated annealing in repeated
//! coolings); under a kept rotation a vertex moves with its orbit (see [`super::symmetry`]). A
//! polyhedron with no improper pair is rounded to the grid and certified there (see
//! [`super::certificate`]).

use super::certificate::Certificate;
use super::check::Polyhedron;
use super::exact::{self, Point};
use super::functional::intersection_length;
use super::symmetry::{Rotation, SymmetryChoice, SymmetryReport, symmetric_start};
use crate::catalog::MapRef;
use crate::mapping::SpaceModel;
use crate::mapping::model::{ModelError, ModelOptions, build_on_target, targets_of_genus};
use crate::selection::build_on_some_target;
use glam::DVec3;
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::time::{Duration, Instant};
use thiserror::Error;

/// Why no start could be had from a space model.
#[derive(Debug, Error)]
pub enum StartError {
    /// No target of the map's genus gave a space model.
    #[error("{map} has no space model to start from: {error}")]
    NoModel {
        /// The map's name.
        map: String,
        /// What ended the model builder's attempt.
        #[source]
        error: ModelError,
    },
    /// The model's faces do not read as triangles on three map vertices.
    #[error("face {face} of the space model has {corners} map vertices, not 3")]
    NotTriangle {
        /// The face label.
        face: u32,
        /// Map vertices found on it.
        corners: usize,
    },
    /// A map edge of the model borders no labelled pair of faces.
    #[error("map edge {edge} of the space model does not lie between two labelled faces")]
    Unlabelled {
        /// The edge's number among the model's polylines.
        edge: usize,
    },
}

/// Limits of a search.
#[derive(Clone, Copy, Debug)]
pub struct SearchOptions {
    /// Seed of the random moves.
    pub seed: u64,
    /// Wall-clock time the untangling may take.
    pub budget: Duration,
    /// The rotation the moves keep, if the space model carries one.
    pub symmetry: SymmetryChoice,
    /// How far a move may raise the tangle, in pair weights per moved vertex, at the start of
    /// each cooling (see [`COOLING_MOVES`]): a move that raises it by d is kept with
    /// probability e^(−d / t) (Metropolis) at temperature t; 0 keeps only moves that do not
    /// raise it.
    pub temperature: f64,
}

/// The temperature a search runs at unless told: 0, only moves that do not raise the tangle.
/// Warm moves (0.1 in coolings of [`COOLING_MOVES`]) were measured against it on R7.1 from its
/// wheel model over seeds (300 s each, docs/results.md) and on R3.1 and R3.2 (30 s, seeds 1–6):
/// the spread between seeds was larger than any difference between the two, so the default
/// stays the plain descent.
pub const TEMPERATURE: f64 = 0.0;

/// What a search reached.
#[derive(Clone, Debug, Serialize)]
pub struct SearchReport {
    /// Improper pairs of the straightened space model.
    pub start_improper: usize,
    /// The fewest improper pairs reached.
    pub best_improper: usize,
    /// Moves tried and moves kept.
    pub moves_tried: u64,
    /// Moves kept.
    pub moves_kept: u64,
    /// Seconds spent untangling.
    pub seconds: f64,
    /// Whether a certificate was made (no improper pair, also after rounding to the grid).
    pub certified: bool,
    /// The rotation the moves kept, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub symmetry: Option<SymmetryReport>,
}

/// Where a search starts: the straightened space model.
#[derive(Clone, Debug)]
pub struct Start {
    /// The map vertices of the space model, each face the triangle on its corners.
    pub polyhedron: Polyhedron,
    /// The id of the target surface the space model was built on.
    pub target: String,
}

/// What a search ends with.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The certificate, when the search found a realization.
    pub certificate: Option<Certificate>,
    /// The realization before rounding, when found; else the positions with the fewest
    /// improper pairs.
    pub last: Polyhedron,
    /// What it reached.
    pub report: SearchReport,
}

/// The straightened polyhedron of a map's space model, and the target it lies on: the model on
/// `target` when one is named, else the best of the targets of the map's genus.
pub fn start_from_model(map: MapRef, target: Option<&str>) -> Result<Start, StartError> {
    let no_model = |error| StartError::NoModel {
        map: map.name(),
        error,
    };
    let built = match target {
        Some(id) => build_on_target(map, id, ModelOptions::default()).map_err(no_model)?,
        None => {
            let candidates = targets_of_genus(map.genus() as i64);
            build_on_some_target(map, ModelOptions::default(), &candidates)
                .map_err(|e| no_model(e.error))?
                .0
        }
    };
    Ok(Start {
        polyhedron: straighten(&built.model)?,
        target: built.target.id.clone(),
    })
}

/// The map vertices of a space model (the ends of its edge polylines) with each face as the
/// triangle on its three map vertices.
pub fn straighten(model: &SpaceModel) -> Result<Polyhedron, StartError> {
    let cells = &model.cells;
    let mut index: HashMap<u32, u32> = HashMap::new();
    let mut points = Vec::new();
    for e in &cells.edges {
        for v in [e[0], e[e.len() - 1]] {
            index.entry(v).or_insert_with(|| {
                points.push(model.positions[v as usize]);
                (points.len() - 1) as u32
            });
        }
    }
    // The two faces along each map edge: the labels of the mesh triangles on its first segment.
    let mut on_segment: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    let wanted: HashSet<[u32; 2]> = cells.edges.iter().map(|e| key(e[0], e[1])).collect();
    for (t, &[a, b, c]) in cells.triangles.iter().enumerate() {
        for (x, y) in [(a, b), (b, c), (c, a)] {
            if let (true, Some(face)) = (wanted.contains(&key(x, y)), cells.triangle_face[t]) {
                on_segment.entry(key(x, y)).or_default().push(face);
            }
        }
    }
    let mut corners: HashMap<u32, HashSet<u32>> = HashMap::new();
    for (edge, e) in cells.edges.iter().enumerate() {
        let faces = on_segment.get(&key(e[0], e[1])).filter(|f| f.len() == 2);
        let faces = faces.ok_or(StartError::Unlabelled { edge })?;
        for &face in faces {
            let ends = [index[&e[0]], index[&e[e.len() - 1]]];
            corners.entry(face).or_default().extend(ends);
        }
    }
    let mut faces: Vec<(u32, HashSet<u32>)> = corners.into_iter().collect();
    faces.sort_unstable_by_key(|(f, _)| *f);
    let triangles = faces
        .into_iter()
        .map(|(face, vs)| {
            // Sorted: a hash set's order would give each run its own corner order.
            let mut v: Vec<u32> = vs.into_iter().collect();
            v.sort_unstable();
            let corners = v.len();
            <[u32; 3]>::try_from(v).map_err(|_| StartError::NotTriangle { face, corners })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Polyhedron { points, triangles })
}

fn key(a: u32, b: u32) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

/// A small seeded generator (SplitMix64): the search needs reproducible, not strong, numbers
/// (the region search's tests draw their random tile sets from it too).
pub(crate) struct Random(pub(crate) u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in 0..n.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// Uniform in the unit ball.
    fn in_ball(&mut self) -> DVec3 {
        loop {
            let p = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0;
            if p.length_squared() <= 1.0 {
                return p;
            }
        }
    }
}

/// Move sizes, as fractions of the mean edge length: large ones get a vertex out of a tangle,
/// small ones settle the last crossings without making new ones.
const STEP_SCALES: [f64; 4] = [0.5, 0.2, 0.05, 0.01];

/// A repulsion sweep after this many random moves: often enough to spread crowded vertices,
/// rarely enough that the moves (which do the untangling) have most of the time.
const MOVES_PER_REPULSION: u64 = 2000;

/// A repulsion sweep moves a vertex this fraction of the overlap (mean edge length less the
/// distance) away from each nearby non-neighbour: a tenth spreads a crowd over a few sweeps
/// without flinging vertices through faces, which the exact count would refuse anyway.
const REPULSION_STEP: f64 = 0.1;

/// What one improper pair weighs in a move's energy, against the length of its crossing in mean
/// edge lengths.
const PAIR_WEIGHT: f64 = 1.0;

/// Moves in one cooling of a warm search: the temperature falls from the search's to 0 over
/// this many moves, then starts again; about 100 s of R7.1's moves, a warm phase long enough to
/// leave a plateau and a cold one long enough to settle what it found. (Coolings of 100 000 and
/// 1 000 000 moves ended no better on seed 1; see docs/results.md.)
pub const COOLING_MOVES: u64 = 300_000;

/// The temperature at the `tried`-th move of a search run at `temperature`.
fn warmth(temperature: f64, tried: u64) -> f64 {
    temperature * (1.0 - (tried % COOLING_MOVES) as f64 / COOLING_MOVES as f64)
}

/// The polyhedron with its improper pairs, kept up to date as vertices move.
struct Tangle {
    poly: Polyhedron,
    star: Vec<Vec<u32>>,
    improper: HashSet<(u32, u32)>,
    edge_length: f64,
    /// The rotation every move keeps, if any: a vertex then moves with its orbit.
    rotation: Option<Rotation>,
}

impl Tangle {
    fn new(poly: Polyhedron, rotation: Option<Rotation>) -> Tangle {
        let mut star = vec![Vec::new(); poly.points.len()];
        for (t, tri) in poly.triangles.iter().enumerate() {
            for &v in tri {
                star[v as usize].push(t as u32);
            }
        }
        let improper = all_improper(&poly);
        let edge_length = mean_edge_length(&poly);
        Tangle {
            poly,
            star,
            improper,
            edge_length,
            rotation,
        }
    }

    /// The improper pairs that involve a triangle at one of the vertices, a degenerate
    /// triangle t counted as the pair (t, t). Under a kept rotation the vertices are an orbit:
    /// the pairs at its first vertex are checked and their images stand for the rest.
    fn improper_at(&self, vertices: &[u32]) -> HashSet<(u32, u32)> {
        let mut star: Vec<u32> = vertices
            .iter()
            .flat_map(|&v| self.star[v as usize].iter().copied())
            .collect();
        star.sort_unstable();
        star.dedup();
        let star = &star;
        let degenerate: HashSet<(u32, u32)> = star
            .iter()
            .filter(|&&t| exact::is_degenerate(self.poly.corners(t)))
            .map(|&t| (t, t))
            .collect();
        let mut out = degenerate.clone();
        let checked = match &self.rotation {
            Some(_) => &self.star[vertices[0] as usize],
            None => star,
        };
        let n = self.poly.triangles.len() as u32;
        for &t in checked.iter().filter(|&&t| !degenerate.contains(&(t, t))) {
            let others = (0..n).filter(|&u| u != t && !self.is_degenerate(u, star, &degenerate));
            for u in others {
                let (a, b) = (t.min(u), t.max(u));
                if self.poly.check_pair(a, b).is_err() {
                    out.insert((a, b));
                }
            }
        }
        match &self.rotation {
            Some(rotation) => rotation.close(out),
            None => out,
        }
    }

    /// Whether triangle u is degenerate: as found now if it is at the moving vertex, as
    /// recorded otherwise (it has not moved).
    fn is_degenerate(&self, u: u32, star: &[u32], now: &HashSet<(u32, u32)>) -> bool {
        if star.contains(&u) {
            now.contains(&(u, u))
        } else {
            self.improper.contains(&(u, u))
        }
    }

    /// Moves v to p (with its orbit, under a kept rotation) if that does not raise the tangle
    /// (see [`Tangle::energy`]) of the pairs at the moved vertices; whether it moved.
    fn try_move(&mut self, v: u32, p: Point, slack: f64) -> bool {
        let moves = match &self.rotation {
            Some(rotation) => rotation.orbit_moves(v, p),
            None => vec![(v, p)],
        };
        let vertices: Vec<u32> = moves.iter().map(|&(w, _)| w).collect();
        let old_points: Vec<Point> = vertices
            .iter()
            .map(|&w| self.poly.points[w as usize])
            .collect();
        let before = self.improper_at(&vertices);
        let energy_before = self.energy(&before);
        for &(w, q) in &moves {
            self.poly.points[w as usize] = q;
        }
        let after = self.improper_at(&vertices);
        if self.energy(&after) <= energy_before + slack * vertices.len() as f64 {
            self.improper.retain(|pair| !before.contains(pair));
            self.improper.extend(after);
            true
        } else {
            for (&w, q) in vertices.iter().zip(old_points) {
                self.poly.points[w as usize] = q;
            }
            false
        }
    }

    /// One seeded move: a troubled vertex by a random step of a random size, kept as
    /// [`Tangle::try_move`] says with the slack a Metropolis draw at `temperature` allows.
    fn random_move(&mut self, random: &mut Random, temperature: f64) -> bool {
        let v = self.troubled_vertex(random);
        let scale = STEP_SCALES[random.below(STEP_SCALES.len())] * self.edge_length;
        let here = DVec3::from_array(self.poly.points[v as usize]);
        let to = (here + random.in_ball() * scale).to_array();
        let slack = -temperature * (1.0 - random.unit()).ln();
        self.try_move(v, to, slack)
    }

    /// The vertices a sweep moves: one per orbit under a kept rotation, else all.
    fn movers(&self) -> Vec<u32> {
        match &self.rotation {
            Some(rotation) => rotation.representatives(),
            None => (0..self.poly.points.len() as u32).collect(),
        }
    }

    /// How tangled a set of improper pairs is: for each, a unit plus the length of the segment
    /// its triangles share in mean edge lengths (Hougardy–Lutz–Zelke): a move may trade a
    /// crossing for a shorter one, or loosen one without removing it; a degenerate triangle
    /// counts as a pair with a whole edge length of crossing.
    fn energy(&self, pairs: &HashSet<(u32, u32)>) -> f64 {
        // Summed in the pairs' order, not the hash set's: a sum's last bit, and so a move's fate
        // on a tie, would otherwise differ from run to run with the same seed.
        let mut sorted: Vec<(u32, u32)> = pairs.iter().copied().collect();
        sorted.sort_unstable();
        sorted
            .into_iter()
            .map(|(s, t)| {
                let crossing = if s == t {
                    self.edge_length
                } else {
                    intersection_length(self.poly.corners(s), self.poly.corners(t))
                };
                PAIR_WEIGHT + crossing / self.edge_length
            })
            .sum()
    }

    /// A vertex of a random improper pair (or any vertex when there is none).
    fn troubled_vertex(&self, random: &mut Random) -> u32 {
        if self.improper.is_empty() {
            return random.below(self.poly.points.len()) as u32;
        }
        // A hash set's order differs from run to run: sorted, the seed alone fixes the pick.
        let mut pairs: Vec<&(u32, u32)> = self.improper.iter().collect();
        pairs.sort_unstable();
        let &(s, t) = pairs[random.below(pairs.len())];
        let tri = self.poly.triangles[if random.below(2) == 0 { s } else { t } as usize];
        tri[random.below(3)]
    }

    /// One sweep: every vertex pushed away from nearby non-neighbours, each push kept only when
    /// it does not raise the count.
    fn repel(&mut self) {
        let reach = self.edge_length;
        let n = self.poly.points.len();
        for v in self.movers() {
            let neighbours: HashSet<u32> = self.star[v as usize]
                .iter()
                .flat_map(|&t| self.poly.triangles[t as usize])
                .collect();
            let here = DVec3::from_array(self.poly.points[v as usize]);
            let mut push = DVec3::ZERO;
            for w in (0..n as u32).filter(|w| !neighbours.contains(w)) {
                let d = here - DVec3::from_array(self.poly.points[w as usize]);
                let dist = d.length();
                if dist < reach && dist > 0.0 {
                    push += d / dist * (reach - dist) * REPULSION_STEP;
                }
            }
            if push != DVec3::ZERO {
                self.try_move(v, (here + push).to_array(), 0.0);
            }
        }
    }
}

fn all_improper(poly: &Polyhedron) -> HashSet<(u32, u32)> {
    let mut out: HashSet<(u32, u32)> = (0..poly.triangles.len() as u32)
        .filter(|&t| exact::is_degenerate(poly.corners(t)))
        .map(|t| (t, t))
        .collect();
    for (first, second) in poly.candidate_pairs() {
        let degenerate = out.contains(&(first, first)) || out.contains(&(second, second));
        if !degenerate && poly.check_pair(first, second).is_err() {
            out.insert((first, second));
        }
    }
    out
}

fn mean_edge_length(poly: &Polyhedron) -> f64 {
    let mut total = 0.0;
    for t in 0..poly.triangles.len() as u32 {
        let [a, b, c] = poly.corners(t).map(DVec3::from_array);
        total += a.distance(b) + b.distance(c) + c.distance(a);
    }
    total / (3 * poly.triangles.len().max(1)) as f64
}

/// Untangles a straightened polyhedron within the budget: the certificate when one is found,
/// and what was reached. The start must have proper triangles.
pub fn untangle(map: &str, start: Polyhedron, options: SearchOptions) -> Outcome {
    let clock = Instant::now();
    let mut random = Random(options.seed);
    let edge_length = mean_edge_length(&start);
    let (start, rotation, symmetry) = match symmetric_start(&start, options.symmetry, edge_length) {
        Some((symmetric, rotation, report)) => (symmetric, Some(rotation), Some(report)),
        None => (start, None, None),
    };
    let mut tangle = Tangle::new(start, rotation);
    let start_improper = tangle.improper.len();
    let (mut tried, mut kept, mut best) = (0u64, 0u64, start_improper);
    let mut certificate = None;
    let temperature = options.temperature;
    let mut best_points = tangle.poly.points.clone();
    while clock.elapsed() < options.budget {
        if tangle.improper.is_empty() {
            match Certificate::build(map, &tangle.poly) {
                Ok(c) => {
                    certificate = Some(c);
                    break;
                }
                // Rounding made a crossing: the next moves will open it up again.
                Err(_) => tangle.repel(),
            }
        }
        tried += 1;
        if tangle.random_move(&mut random, warmth(temperature, tried)) {
            kept += 1;
        }
        if tried % MOVES_PER_REPULSION == 0 {
            tangle.repel();
        }
        if tangle.improper.len() < best {
            best = tangle.improper.len();
            best_points.clone_from(&tangle.poly.points);
        }
    }
    if certificate.is_none() {
        // A warm search may have climbed since its best: report the best.
        tangle.poly.points = best_points;
    }
    let report = SearchReport {
        start_improper,
        best_improper: best,
        moves_tried: tried,
        moves_kept: kept,
        seconds: clock.elapsed().as_secs_f64(),
        certified: certificate.is_some(),
        symmetry,
    };
    Outcome {
        certificate,
        last: tangle.poly,
        report,
    }
}
