//! The whole chain for one map on one target: groups, the target's chain region, alignment, the
//! target mesh, mapping — as one pure function from names to a decorated surface.

use super::{MappingError, MappingInput, SpaceModel, map_onto_target};
use crate::align::chain::{Chain, chain};
use crate::align::cut::{CutLimits, cut_chains};
use crate::align::driver::{DriverLimits, MapProofs, actions_differ, chain_vectors};
use crate::align::matching::{TargetIndex, matches};
use crate::align::search::{Corner, align_many};
use crate::align::{Alignment, FailureReason, SearchLimits, Tiling};
use crate::allowance::{past, spend};
use crate::catalog::{Catalogue, MapRef};
use crate::fabricate::clearance::Clearance;
use crate::group::Subgroup;
use crate::regular::RegularMap;
use crate::surface::Surface;
use crate::target::{Target, TargetLimits, TargetSurface, target_by_id};
use crate::target_mesh::{MeshParams, TargetMesher};
use crate::verify::{ExpectedMap, verify};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;
use thiserror::Error;

/// Why a space model of a map could not be built.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The target could not be rebuilt from its id.
    #[error(transparent)]
    Target(#[from] crate::target::TargetError),
    /// A group (the map's or a target's) could not be enumerated.
    #[error(transparent)]
    Enumeration(#[from] crate::group::EnumerationError),
    /// The map's name is not in the catalogue.
    #[error(transparent)]
    Catalogue(#[from] crate::catalog::CatalogueError),
    /// No region of the target (`.0`) reads as a chain polygon, so no cone vector was searched.
    #[error("target {0} has no region that reads as a chain polygon")]
    NoChain(String),
    /// Every alignment search of the map on the target failed.
    #[error("{map} does not align on {target}: {reason}")]
    NotAligned {
        /// The map's name.
        map: String,
        /// The target's id.
        target: String,
        /// Why the last alignment search failed.
        reason: FailureReason,
    },
    /// An alignment was found but could not be mapped to a verified model.
    #[error(transparent)]
    Mapping(#[from] MappingError),
    /// No target of the map's genus (`.0` names the map) both aligned and mapped.
    #[error("no target of {0}'s genus aligned and mapped")]
    NoTarget(String),
}

/// Seconds spent in each stage.
#[derive(Clone, Debug, Default, Serialize)]
pub struct StageTimes {
    /// Enumerating the map's group and its expected counts.
    pub groups: f64,
    /// Finding the target's chain regions, convex and cut.
    pub regions: f64,
    /// The alignment searches.
    pub align: f64,
    /// Building the target surface's 3D mesh.
    pub target_mesh: f64,
    /// Laying out, cutting, copying and verifying the model.
    pub mapping: f64,
}

/// A built model with what it was built from.
pub struct BuiltModel {
    /// The verified space model: 3D positions, face-labelled triangles and edge polylines.
    pub model: SpaceModel,
    /// The target the model lies on.
    pub target: Target,
    /// The alignment the layout was built from.
    pub alignment: Alignment,
    /// The target region read as a chain, whose cone points the alignment placed.
    pub chain: Chain,
    /// Seconds spent in each stage.
    pub times: StageTimes,
    /// The target mesh's grid resolution the model was built at.
    pub resolution: usize,
    /// The layout's score, when it was ranked against others (see [`build_ranked`]).
    pub score: Option<LayoutScore>,
    /// Some alignment search stopped at its node limit: more nodes might give more alignments.
    pub node_limited: bool,
}

/// Chain regions of the target to try, at most this many.
const CHAIN_REGIONS: usize = 24;

/// How a model is built: the alignment search, the mesh resolution and the smoothing.
#[derive(Clone, Copy, Debug)]
pub struct ModelOptions {
    /// Limits of each alignment search (radius, nodes, deadline).
    pub search: SearchLimits,
    /// Mesh cells along a tile side; None: enough for about 60 cells per map face.
    pub resolution: Option<usize>,
    /// Sweeps of periodic Laplacian smoothing of the layout in the hyperbolic plane.
    pub smoothing_steps: usize,
    /// Chain regions of the target aligned, their alignments mapped and the best layout kept.
    pub candidates: usize,
    /// Alignments of each region mapped, the best layout kept (see [`LayoutScore`]).
    pub alignments: usize,
    /// Targets that give a model compared, the best layout kept (without a target named).
    pub targets: usize,
    /// Farthest search radius tried when the cone points do not close or map within
    /// `search.radius` (see [`build_with`]); among many targets, beyond [`NEAR_RADIUS`] only
    /// once every target failed nearer (see [`build_ranked`]).
    pub max_radius: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            search: SearchLimits::default(),
            resolution: None,
            smoothing_steps: 2000,
            candidates: 1,
            alignments: 8,
            targets: 8,
            max_radius: 6.5,
        }
    }
}

/// Builds the space model of `map` on the target `target_id`.
pub fn build_on_target(
    map: MapRef,
    target_id: &str,
    options: ModelOptions,
) -> Result<BuiltModel, ModelError> {
    let (surface, target) =
        target_by_id(Catalogue::shipped(), target_id, &TargetLimits::default())?;
    build_with(map, &surface, &target, options)
}

/// Builds the space model of `map` on a target already at hand.
pub fn build_with(
    map: MapRef,
    surface: &TargetSurface,
    target: &Target,
    options: ModelOptions,
) -> Result<BuiltModel, ModelError> {
    // Where no rotation product closes about a corner within the radius, or every alignment
    // found maps badly, the cone points may lie farther out: R29.10's on the doubled
    // dodecahedron close only beyond 4.5 and map whole at 5.5.
    let prepared = Prepared::new(map, surface, target, options.search)?;
    let mut radius = options.search.radius;
    loop {
        let at = ModelOptions {
            search: SearchLimits {
                radius,
                ..options.search
            },
            ..options
        };
        let outcome = build_at_radius(&prepared, at);
        let farther = outcome.as_ref().err().is_some_and(farther_may_help);
        if !farther
            || radius + WIDER_RADIUS > options.max_radius + 1e-9
            || past(options.search.deadline)
        {
            return outcome;
        }
        radius += WIDER_RADIUS;
    }
}

/// Whether a wider search radius may turn this failure into a model.
fn farther_may_help(e: &ModelError) -> bool {
    match e {
        ModelError::NotAligned { reason, .. } => *reason == FailureReason::RelationsNeverClosed,
        ModelError::Mapping(_) => true,
        _ => false,
    }
}

/// Work units (see [`crate::allowance::with_work`]) charged per target mesh triangle of
/// each alignment mapped: about what the search does in the time mapping a triangle takes.
const MAPPING_WORK_PER_TRIANGLE: u64 = 150;

/// How much farther each retry of [`build_with`] searches.
const WIDER_RADIUS: f64 = 1.0;

/// Farthest radius [`build_ranked`] retries a target at before it has tried every target:
/// the tiling grows about e-fold with each retry, and going to 6.5 next to each target spent
/// the budget of five maps (R5.15, R17.2, R37.3, R49.3, R49.3′) before their target came.
pub const NEAR_RADIUS: f64 = 5.5;

/// The first radius of `options`' sequence (its search radius, then each retry) beyond
/// `near`, or None when `options.max_radius` stops before it.
fn first_radius_beyond(options: &ModelOptions, near: f64) -> Option<f64> {
    let start = options.search.radius;
    let steps = ((near - start) / WIDER_RADIUS + 1e-9).floor().max(0.0) + 1.0;
    let radius = start + steps * WIDER_RADIUS;
    (radius <= options.max_radius + 1e-9).then_some(radius)
}

/// What a target's searches at every radius share, found once: the map's groups and the
/// target's chain regions (an enumeration of up to 2 000 000 steps, which each wider retry
/// used to repeat).
struct Prepared<'a> {
    map: MapRef<'a>,
    surface: &'a TargetSurface,
    target: &'a Target,
    regular: RegularMap<'a>,
    expected: ExpectedMap,
    regions: Vec<Vec<u32>>,
    times: StageTimes,
}

impl<'a> Prepared<'a> {
    fn new(
        map: MapRef<'a>,
        surface: &'a TargetSurface,
        target: &'a Target,
        limits: SearchLimits,
    ) -> Result<Prepared<'a>, ModelError> {
        let mut times = StageTimes::default();
        let clock = Instant::now();
        let regular = RegularMap::build(map)?;
        let expected = ExpectedMap::of(&regular);
        times.groups = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let outer: Vec<bool> = surface.wall.iter().map(|&w| w == 0).collect();
        let region_limits = DriverLimits {
            regions: CHAIN_REGIONS + 1,
            region_steps: 2_000_000,
            search: SearchLimits {
                deadline: limits.deadline,
                ..DriverLimits::default().search
            },
            ..Default::default()
        };
        // The stored region first, then other convex chain regions on the outer wall, then
        // chain regions cut along paths through the quotient (convex or not, on either wall):
        // their cone vectors reach other parts of the braid orbit. A cone vector seen once is
        // tried once.
        let mut regions: Vec<Vec<u32>> = chain_vectors(
            &surface.surface,
            &target.subgroup,
            Some(&target.region_tiles),
            Some(&outer),
            &region_limits,
        )
        .into_iter()
        .map(|v| v.region)
        .collect();
        let cut_limits = CutLimits {
            deadline: limits.deadline,
            ..Default::default()
        };
        for (region, _) in cut_chains(&surface.surface, &target.subgroup, cut_limits) {
            if !regions.contains(&region) {
                regions.push(region);
            }
        }
        times.regions = clock.elapsed().as_secs_f64();
        Ok(Prepared {
            map,
            surface,
            target,
            regular,
            expected,
            regions,
            times,
        })
    }
}

fn build_at_radius(prepared: &Prepared, options: ModelOptions) -> Result<BuiltModel, ModelError> {
    let Prepared {
        map,
        surface,
        target,
        ref regular,
        ref expected,
        ref regions,
        ..
    } = *prepared;
    let limits = options.search;
    let target_id = target.id.as_str();
    let mut times = prepared.times.clone();
    let clock = Instant::now();
    let (p, q) = map.pq();
    // One tiling for every region's search: building it is most of a failed search's time.
    let tiling = Tiling::new(&regular.group, p, q, limits.radius);
    let mut last_reason = None;
    let mut node_limited = false;
    let mut found = Vec::new();
    for region in regions {
        if found.len() >= options.candidates.max(1) {
            break;
        }
        if past(limits.deadline) {
            last_reason = Some(FailureReason::OutOfTime);
            break;
        }
        let Ok(ch) = chain(&surface.surface, &target.subgroup, region) else {
            continue;
        };
        match align_many(
            &tiling,
            &regular.group,
            &ch.cone_vector(&surface.surface),
            limits,
            options.alignments,
        ) {
            Ok(all) => {
                node_limited |= all.iter().any(|a| a.stats.node_limited);
                for a in all {
                    found.push((region.clone(), ch.clone(), a));
                }
            }
            Err(f) => {
                node_limited |= f.reason == FailureReason::NodeLimit;
                last_reason = Some(f.reason);
            }
        }
    }
    times.align = clock.elapsed().as_secs_f64();
    if found.is_empty() {
        return Err(match last_reason {
            None => ModelError::NoChain(target_id.to_string()),
            Some(reason) => ModelError::NotAligned {
                map: map.name(),
                target: target_id.to_string(),
                reason,
            },
        });
    }
    let clock = Instant::now();
    // Enough mesh cells per map face that faces come out as smooth patches (every region holds
    // |G_T : H| tiles, so one grid serves them all).
    let faces_per_region = regular.facts().faces as f64 / target.h_order as f64;
    let cells_per_tile = 2.0 * 4.0;
    let resolution = options.resolution.unwrap_or(
        ((faces_per_region * 60.0 / (found[0].0.len() as f64 * cells_per_tile))
            .sqrt()
            .ceil() as usize)
            .clamp(3, 12),
    );
    times.target_mesh = clock.elapsed().as_secs_f64();
    // A map edge can run so close along mesh edges that the cut breaks its curve; a finer grid
    // moves the mesh off it. Retried only when the resolution was not asked for.
    let attempts = if options.resolution.is_some() { 1 } else { 3 };
    let mut best: Option<(SpaceModel, usize, usize)> = None;
    let mut last_error = None;
    let mut mapping_time = 0.0;
    let mut asked = resolution;
    let mesher = TargetMesher::new(surface)?;
    for _ in 0..attempts {
        let clock = Instant::now();
        let params = MeshParams {
            resolution: asked,
            ..Default::default()
        };
        let mesh = mesher.mesh(&params);
        asked = mesh.resolution + 1;
        times.target_mesh += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        // Alignments (of one region or several) whose vectors differ by braids identify the
        // target with the map up to different mapping classes: some shear the faces along
        // closed curves until edges leave their vertices a few degrees apart. Map each distinct
        // one and keep the best layout.
        let tried: Vec<(usize, Result<SpaceModel, MappingError>)> = distinct(&found, &tiling)
            .into_par_iter()
            .map(|k| {
                let (region, ch, alignment) = &found[k];
                let input = MappingInput {
                    map_group: &regular.group,
                    p,
                    q,
                    target: surface,
                    mesh: &mesh,
                    // Small tori need a finer grid than asked; the layout uses the grid as built.
                    resolution: mesh.resolution,
                    region,
                    h: &target.subgroup.elements,
                    chain: ch,
                    alignment,
                    smoothing_steps: options.smoothing_steps,
                };
                // Only a model the file-level proof accepts counts: a cut that went wrong
                // somewhere is a failure like a broken edge, and a finer grid is tried.
                let proved = map_onto_target(&input).and_then(|model| {
                    let v = verify(&model.cells, expected);
                    if v.is_proof() {
                        Ok(model)
                    } else {
                        Err(MappingError::NotProved(v.problems.join("; ")))
                    }
                });
                (k, proved)
            })
            .collect();
        // Mapping is work too: without it a work allowance would let a map whose alignments
        // keep failing the proof try target after target (charged on this thread, where the
        // allowance is, whichever workers mapped).
        spend((tried.len() * mesh.triangles.len()) as u64 * MAPPING_WORK_PER_TRIANGLE);
        let mut models = Vec::new();
        for (k, outcome) in tried {
            match outcome {
                Ok(model) => models.push((k, model)),
                Err(e) => last_error = Some(e),
            }
        }
        if let Some((k, model)) = best_layout(models, |m| LayoutScore::angles(m, q)) {
            best = Some((model, k, mesh.resolution));
        }
        mapping_time += clock.elapsed().as_secs_f64();
        if best.is_some() {
            break;
        }
    }
    times.mapping = mapping_time;
    let Some((model, k, resolution)) = best else {
        return Err(last_error.expect("a mapping was tried").into());
    };
    let (_, ch, alignment) = found.swap_remove(k);
    Ok(BuiltModel {
        model,
        target: target.clone(),
        alignment,
        chain: ch,
        times,
        resolution,
        score: None,
        node_limited,
    })
}

/// How well a space model's layout will print, whatever its size: the widest tube the map's
/// edges leave room for, and how far apart edges leave their vertices (edges a few degrees
/// apart fuse into one tube and grow handles).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutScore {
    /// The largest tube radius that keeps the frame's topology (half the gap between edges
    /// without a common end, and less than every face's opening), over the longest side.
    pub clearance: f64,
    /// The smallest angle between consecutive edges at a map vertex, over 2π/q.
    pub min_angle_ratio: f64,
    /// See [`face_area_spread`].
    pub face_area_spread: f64,
}

/// Angles between edges at a vertex from this fraction of the conformal 2π/q on do not count
/// against a layout; below it the score falls in proportion.
const ANGLE_FLOOR: f64 = 0.25;

impl LayoutScore {
    /// The angles and face areas only: cheap enough for every alignment of a target, where the
    /// clearance follows the angles (R3.1's, R5.6's and R2.2's alignments: the widest smallest
    /// angle had the widest clearance but for a few per cent).
    pub fn angles(model: &SpaceModel, q: u32) -> LayoutScore {
        LayoutScore {
            clearance: f64::NAN,
            min_angle_ratio: super::quality::min_vertex_angle_ratio(
                &model.positions,
                &model.cells,
                q,
            ),
            face_area_spread: face_area_spread(model),
        }
    }

    /// With the clearance measured too (most of a second for a model of 30k triangles).
    pub fn of(model: &SpaceModel, (p, q): (u32, u32)) -> LayoutScore {
        let decorated =
            crate::decorated::DecoratedSurface::from_space_model("", 0, (p, q), model, 1);
        let longest = decorated
            .mesh
            .bounding_box()
            .map_or(0.0, |b| b.longest_side())
            .max(1e-300);
        LayoutScore {
            clearance: Clearance::of(&decorated).max_tube_radius() / longest,
            ..Self::angles(model, q)
        }
    }

    /// The clearance, cut down where edges leave a vertex at less than [`ANGLE_FLOOR`]; the
    /// angle alone when the clearance was not measured.
    pub fn value(&self) -> f64 {
        if self.clearance.is_nan() {
            self.min_angle_ratio
        } else {
            self.clearance * (self.min_angle_ratio / ANGLE_FLOOR).min(1.0)
        }
    }

    /// The larger value wins; between equal values the more even faces; equal means within
    /// rounding (symmetric images of one layout differ in the last digits).
    pub fn better_than(&self, other: &LayoutScore) -> bool {
        let differ = |a: f64, b: f64| (a - b).abs() > 1e-6 * a.abs().max(b.abs());
        let (a, b) = (self.value(), other.value());
        if differ(a, b) {
            a > b
        } else {
            let (x, y) = (self.face_area_spread, other.face_area_spread);
            differ(x, y) && x < y
        }
    }
}

/// The best of several models by `score`, with its tag; a single model is not scored.
fn best_layout<T: Sync>(
    models: Vec<(T, SpaceModel)>,
    score: impl Fn(&SpaceModel) -> LayoutScore + Sync,
) -> Option<(T, SpaceModel)> {
    let (tag, model, _) = ranked_layouts(models, score).into_iter().next()?;
    Some((tag, model))
}

/// Models by `score`, best first, each with its score; among equals the earlier stays first. A
/// single model is not scored.
fn ranked_layouts<T: Sync>(
    models: Vec<(T, SpaceModel)>,
    score: impl Fn(&SpaceModel) -> LayoutScore + Sync,
) -> Vec<(T, SpaceModel, Option<LayoutScore>)> {
    if models.len() <= 1 {
        return models.into_iter().map(|(t, m)| (t, m, None)).collect();
    }
    let scores: Vec<LayoutScore> = models.par_iter().map(|(_, m)| score(m)).collect();
    // Insertion by "better than" keeps the earlier of two equals first, as the best-of did.
    let mut sorted: Vec<usize> = Vec::with_capacity(models.len());
    for k in 0..models.len() {
        let at = sorted
            .iter()
            .position(|&j| scores[k].better_than(&scores[j]))
            .unwrap_or(sorted.len());
        sorted.insert(at, k);
    }
    let mut slots: Vec<Option<(T, SpaceModel)>> = models.into_iter().map(Some).collect();
    sorted
        .into_iter()
        .map(|k| {
            let (tag, model) = slots[k].take().expect("each model once");
            (tag, model, Some(scores[k]))
        })
        .collect()
}

/// The alignments worth mapping, by index, in order: one of each region and placement of the
/// polygon on the map's tiling. The map's symmetries carry an alignment to others whose polygon
/// has the same side lengths in the same order and the same face centres and vertices at the
/// same places in it, and those give the same layout moved; a polygon of that shape elsewhere on
/// the tiling gives another.
fn distinct(
    found: &[(Vec<crate::group::Element>, Chain, Alignment)],
    tiling: &Tiling,
) -> Vec<usize> {
    let g = crate::geometry::Geometry::Hyperbolic;
    let rounded = |d: f64| (d * 1e6).round() as i64;
    let mut seen = std::collections::HashSet::new();
    (0..found.len())
        .filter(|&k| {
            let (region, _, alignment) = &found[k];
            let polygon = alignment.polygon_points();
            let n = polygon.len();
            let sides: Vec<i64> = (0..n)
                .map(|i| rounded(g.distance(polygon[i], polygon[(i + 1) % n])))
                .collect();
            let reach = polygon
                .iter()
                .map(|&z| g.distance(polygon[0], z))
                .fold(0.0, f64::max);
            // Distances to three corners: two would not tell a placement from its mirror image.
            let mut marks: Vec<(Corner, [i64; 3])> = tiling
                .corners
                .iter()
                .filter(|c| c.kind != Corner::O && g.distance(polygon[0], c.point) <= reach)
                .map(|c| {
                    (
                        c.kind,
                        [0, 1, 2].map(|i| rounded(g.distance(polygon[i % n], c.point))),
                    )
                })
                .collect();
            marks.sort_unstable();
            marks.dedup();
            seen.insert((region.clone(), sides, marks))
        })
        .collect()
}

/// Largest over smallest 3D area of the map's faces: 1 when every face is as large as every
/// other, as the map's symmetry would have them.
pub fn face_area_spread(model: &SpaceModel) -> f64 {
    let mut area: std::collections::HashMap<u32, f64> = std::collections::HashMap::new();
    for (t, face) in model.cells.triangles.iter().zip(&model.cells.triangle_face) {
        let [a, b, c] = t.map(|v| glam::DVec3::from_array(model.positions[v as usize]));
        *area.entry(face.unwrap_or(u32::MAX)).or_default() += (b - a).cross(c - a).length() / 2.0;
    }
    let (lo, hi) = area
        .values()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    if lo > 0.0 { hi / lo } else { f64::INFINITY }
}

/// A target [`build_ranked`] tried, and why it gave no model.
#[derive(Debug)]
pub struct Attempt {
    /// The target's id.
    pub target: String,
    /// Why it gave no model.
    pub error: AttemptError,
}

/// Why one target gave a map no model.
#[derive(Debug, Error)]
pub enum AttemptError {
    /// The map's budget ran out before this target's turn.
    #[error("{}", FailureReason::OutOfTime)]
    NotReached,
    /// No subgroup class H_S of the map's G⁺ has the target's |H|, signature and fingerprint.
    #[error("no subgroup of G⁺ has its |H|, signature and fingerprint")]
    NoSubgroup,
    /// The braid orbits prove that H acts differently on the map and on the target (the text
    /// says how many classes of H_S were compared).
    #[error("{0}")]
    ActionsDiffer(String),
    /// The target matched but its alignment or mapping failed.
    #[error(transparent)]
    Model(ModelError),
}

impl AttemptError {
    /// Whether the map's budget ended this attempt (before it began, or during its search).
    pub fn out_of_time(&self) -> bool {
        matches!(
            self,
            AttemptError::NotReached
                | AttemptError::Model(ModelError::NotAligned {
                    reason: FailureReason::OutOfTime,
                    ..
                })
        )
    }
}

/// Why a map has no space model, in one of four words: how far its best target got.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Failure {
    /// No target of the library matches: none has the map's genus, an |H| dividing |G⁺|, and a
    /// subgroup class of G⁺ with its |H|, signature and fingerprint.
    NoTarget,
    /// Targets matched, but the braid orbits prove that no alignment exists on any of them.
    ActionsDiffer,
    /// A target matched, but the search ended (budget, node limit or radius) without an
    /// alignment that mapped.
    SearchGaveUp,
    /// A target aligned, but no mapping of it passed verification.
    NotVerified,
}

impl Failure {
    /// The failure of a map from its attempts: the farthest stage any target reached.
    pub fn of(attempts: &[Attempt]) -> Failure {
        attempts
            .iter()
            .map(|a| match &a.error {
                AttemptError::NoSubgroup => Failure::NoTarget,
                AttemptError::ActionsDiffer(_) => Failure::ActionsDiffer,
                AttemptError::NotReached => Failure::SearchGaveUp,
                AttemptError::Model(ModelError::Mapping(_)) => Failure::NotVerified,
                AttemptError::Model(_) => Failure::SearchGaveUp,
            })
            .max()
            .unwrap_or(Failure::NoTarget)
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Failure::NoTarget => "no-target",
            Failure::ActionsDiffer => "actions-differ",
            Failure::SearchGaveUp => "search-gave-up",
            Failure::NotVerified => "not-verified",
        })
    }
}

/// A map with no space model: why, and every target tried.
#[derive(Debug, Error)]
#[error("{error}")]
pub struct NoModel {
    /// What ended the attempt as a whole.
    pub error: ModelError,
    /// Each target tried and why it gave no model, in the order tried.
    pub attempts: Vec<Attempt>,
}

impl NoModel {
    /// Why, in one of four words.
    pub fn failure(&self) -> Failure {
        Failure::of(&self.attempts)
    }

    /// Whether the map's budget ended some target's attempt.
    pub fn out_of_time(&self) -> bool {
        self.attempts.iter().any(|a| a.error.out_of_time())
    }
}

/// Every target of one genus with its surface, built once and shared by the maps of that genus.
pub fn targets_of_genus(genus: i64) -> Vec<(TargetSurface, Target)> {
    let catalogue = Catalogue::shipped();
    let limits = TargetLimits {
        min_genus: genus,
        max_genus: genus,
        ..Default::default()
    };
    let (targets, _) = crate::target::targets(catalogue, &limits);
    let mut surfaces: Vec<TargetSurface> = Vec::new();
    let mut out = Vec::new();
    for t in targets {
        let index = match surfaces
            .iter()
            .position(|s| s.base == t.base && s.chops_text() == t.chops)
        {
            Some(i) => i,
            None => {
                let (surface, _) = match target_by_id(catalogue, &t.id, &limits) {
                    Ok(x) => x,
                    Err(_) => continue,
                };
                surfaces.push(surface);
                surfaces.len() - 1
            }
        };
        out.push((index, t));
    }
    out.into_iter()
        .map(|(i, t)| (surfaces[i].clone(), t))
        .collect()
}

/// Tries the given targets (those of the map's genus), largest H first, until one aligns and
/// maps. Returns the failures met on the way with the model.
pub fn build_on_some_target(
    map: MapRef,
    options: ModelOptions,
    candidates: &[(TargetSurface, Target)],
) -> Result<(BuiltModel, Vec<Attempt>), NoModel> {
    let (mut ranked, failures) = build_ranked(map, options, candidates, &|_| {})?;
    Ok((ranked.swap_remove(0), failures))
}

/// Models best layout first (never empty), with the failures met before the best one's target.
pub type RankedModels = (Vec<BuiltModel>, Vec<Attempt>);

/// Where [`build_ranked`] has got to: the target about to be tried, its place among the
/// targets that fit the map, and their number.
#[derive(Clone, Copy, Debug)]
pub struct TargetProgress<'a> {
    /// The id of the target about to be tried.
    pub target: &'a str,
    /// Its place among the targets that fit the map, from 1.
    pub place: usize,
    /// How many targets fit the map.
    pub of: usize,
}

/// The models of up to `options.targets` targets, best layout first, with the failures met
/// before the best one's target. `progress` hears of each target before it is tried.
pub fn build_ranked(
    map: MapRef,
    options: ModelOptions,
    candidates: &[(TargetSurface, Target)],
    progress: &dyn Fn(TargetProgress),
) -> Result<RankedModels, NoModel> {
    let order = map.entry.rotation_order as usize;
    let mut failures: Vec<Attempt> = Vec::new();
    let mut fitting: Vec<&(TargetSurface, Target)> = candidates
        .iter()
        .filter(|(_, t)| t.genus == map.genus() as i64 && order.is_multiple_of(t.h_order))
        .collect();
    fitting.sort_by(|a, b| b.1.h_order.cmp(&a.1.h_order).then(a.1.id.cmp(&b.1.id)));
    let surface = match Surface::regular(map) {
        Ok(s) => s,
        Err(e) => {
            return Err(NoModel {
                error: e.into(),
                attempts: failures,
            });
        }
    };
    // Only targets with a matching H_S, and only where the braid orbits leave the actions of H
    // possibly equal: the others cannot align, whatever region is tried.
    let index = TargetIndex::new(fitting.iter().map(|(_, t)| t.clone()).collect());
    let found = matches(&surface, &index);
    // The budget bounds the braid walks and region enumerations of the proofs too.
    let mut driver = DriverLimits::default();
    driver.search.deadline = options.search.deadline;
    let mut proofs = MapProofs::new(&surface);
    // Models built, each with the number of failures met before it.
    let mut built: Vec<(BuiltModel, usize)> = Vec::new();
    // A first sweep gives every target the shorter search: one that will not align can take
    // half a minute at the full node count (R3.10's eight dihedron-2 targets, before its
    // tetrahedron target aligns in a second). Only if no target gave a model do those that ran
    // out of nodes get the full search, in order, until one does.
    let shorter = ModelOptions {
        search: SearchLimits {
            max_nodes: options.search.max_nodes.min(FIRST_SWEEP_NODES),
            ..options.search
        },
        max_radius: options
            .max_radius
            .min(NEAR_RADIUS.max(options.search.radius)),
        ..options
    };
    // Where the first sweep stopped short of the radius asked for, a farther sweep retries the
    // targets that might close or map farther out.
    let farther = first_radius_beyond(&options, shorter.max_radius).map(|radius| ModelOptions {
        search: SearchLimits {
            radius,
            ..shorter.search
        },
        max_radius: options.max_radius,
        ..shorter
    });
    // Targets that might align farther out, and those that ran out of nodes.
    let mut beyond: Vec<Retry> = Vec::new();
    let more_nodes = shorter.search.max_nodes < options.search.max_nodes;
    let mut out_of_nodes: Vec<Retry> = Vec::new();
    let of = fitting.len();
    for (i, (ts, t)) in fitting.into_iter().enumerate() {
        if past(options.search.deadline) {
            failures.push(Attempt {
                target: t.id.clone(),
                error: AttemptError::NotReached,
            });
            continue;
        }
        progress(TargetProgress {
            target: &t.id,
            place: i + 1,
            of,
        });
        let subgroups: Vec<Subgroup> = found
            .iter()
            .filter(|m| m.target_index == i)
            .map(|m| m.subgroup.clone())
            .collect();
        if subgroups.is_empty() {
            failures.push(Attempt {
                target: t.id.clone(),
                error: AttemptError::NoSubgroup,
            });
            continue;
        }
        if let Some(why) = actions_differ(&mut proofs, &subgroups, ts, t, &driver) {
            failures.push(Attempt {
                target: t.id.clone(),
                error: AttemptError::ActionsDiffer(why),
            });
            continue;
        }
        match build_with(map, ts, t, shorter) {
            Ok(model) => {
                // The first target to give a model gets the full search where the shorter one
                // stopped at its limit: more alignments to choose its layout from.
                let model = if built.is_empty() && more_nodes && model.node_limited {
                    build_with(map, ts, t, options).unwrap_or(model)
                } else {
                    model
                };
                built.push((model, failures.len()));
                if built.len() >= options.targets.max(1) {
                    break;
                }
            }
            Err(e) => {
                if more_nodes && ran_out_of_nodes(&e) {
                    out_of_nodes.push((ts, t, failures.len(), i));
                }
                // build_with stopped at the sweep's farthest radius, or at the deadline, which
                // ends the farther sweep too.
                if farther_may_help(&e) {
                    beyond.push((ts, t, failures.len(), i));
                }
                failures.push(Attempt {
                    target: t.id.clone(),
                    error: AttemptError::Model(e),
                });
            }
        }
    }
    let sweep = Sweep { map, of, progress };
    if let (true, Some(farther)) = (built.is_empty(), farther) {
        sweep.retry(beyond, farther, &mut failures, &mut built);
    }
    if built.is_empty() {
        sweep.retry(out_of_nodes, options, &mut failures, &mut built);
    }
    let models: Vec<((BuiltModel, usize), SpaceModel)> = built
        .into_iter()
        .map(|(mut b, tried)| {
            let model = std::mem::take(&mut b.model);
            ((b, tried), model)
        })
        .collect();
    let ranked: Vec<(BuiltModel, usize)> = ranked_layouts(models, |m| LayoutScore::of(m, map.pq()))
        .into_iter()
        .map(|((mut built, tried), model, score)| {
            built.model = model;
            built.score = score;
            (built, tried)
        })
        .collect();
    let Some(&(_, tried)) = ranked.first() else {
        return Err(NoModel {
            error: ModelError::NoTarget(map.name()),
            attempts: failures,
        });
    };
    // The failures met before the kept model's target, as when it was the first.
    failures.truncate(tried);
    Ok((ranked.into_iter().map(|(b, _)| b).collect(), failures))
}

/// A target [`build_ranked`] tries again after its first sweep: the place of its failure in the
/// failures, and its own place among the fitting targets.
type Retry<'t> = (&'t TargetSurface, &'t Target, usize, usize);

/// A later sweep of [`build_ranked`] over targets that failed the first.
struct Sweep<'a, 'p> {
    map: MapRef<'a>,
    /// The number of fitting targets, for the progress.
    of: usize,
    progress: &'p dyn Fn(TargetProgress),
}

impl Sweep<'_, '_> {
    /// Tries each target again with `options`, in order, until one gives a model; the model
    /// keeps the failures met before the target's own first one, and a target failing again
    /// has its failure replaced.
    fn retry(
        &self,
        retries: Vec<Retry>,
        options: ModelOptions,
        failures: &mut Vec<Attempt>,
        built: &mut Vec<(BuiltModel, usize)>,
    ) {
        for (ts, t, at, i) in retries {
            if past(options.search.deadline) {
                break;
            }
            (self.progress)(TargetProgress {
                target: &t.id,
                place: i + 1,
                of: self.of,
            });
            match build_with(self.map, ts, t, options) {
                Ok(model) => {
                    failures.remove(at);
                    built.push((model, at));
                    return;
                }
                Err(e) => failures[at].error = AttemptError::Model(e),
            }
        }
    }
}

/// Search nodes for each target in the first sweep of [`build_ranked`].
const FIRST_SWEEP_NODES: u64 = 200_000;

/// Whether a target's alignment stopped at the node limit (more nodes might align it).
fn ran_out_of_nodes(e: &ModelError) -> bool {
    matches!(
        e,
        ModelError::NotAligned {
            reason: FailureReason::NodeLimit,
            ..
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::{ExpectedMap, verify};

    /// The model of `name` on `target`, asserted to be its map.
    fn proved(name: &str, target: &str) -> BuiltModel {
        let map = Catalogue::shipped().find(name).unwrap();
        let built = build_on_target(map, target, ModelOptions::default())
            .unwrap_or_else(|e| panic!("{name} on {target}: {e}"));
        let r = RegularMap::build(map).unwrap();
        let expected = ExpectedMap::of(&r);
        let v = verify(&built.model.cells, &expected);
        assert!(v.is_proof(), "{name} on {target}: {:?}", v.problems);
        built
    }

    /// Proved, and with the periodic smoothing kept.
    fn proves(name: &str, target: &str) {
        let built = proved(name, target);
        // The periodic smoothing converged without folding a triangle, so it was kept.
        let steps = ModelOptions::default().smoothing_steps;
        assert!(
            (1..steps).contains(&built.model.smoothing_sweeps),
            "{name}: {} sweeps",
            built.model.smoothing_sweeps
        );
    }

    /// A failure is the farthest stage any attempt reached, whatever the order of the attempts.
    #[test]
    fn a_maps_failure_is_the_farthest_stage_its_attempts_reached() {
        let attempt = |k: usize| Attempt {
            target: format!("t{k}"),
            error: match k {
                0 => AttemptError::NoSubgroup,
                1 => AttemptError::ActionsDiffer("differ".into()),
                2 => AttemptError::NotReached,
                3 => AttemptError::Model(ModelError::NotAligned {
                    map: "m".into(),
                    target: "t".into(),
                    reason: FailureReason::NodeLimit,
                }),
                _ => AttemptError::Model(ModelError::Mapping(MappingError::Lost)),
            },
        };
        let stage = [
            Failure::NoTarget,
            Failure::ActionsDiffer,
            Failure::SearchGaveUp,
            Failure::SearchGaveUp,
            Failure::NotVerified,
        ];
        assert_eq!(Failure::of(&[]), Failure::NoTarget);
        // Every subset of the five kinds, in both orders.
        for subset in 1u32..32 {
            let kinds: Vec<usize> = (0..5).filter(|k| subset & (1 << k) != 0).collect();
            let expected = kinds.iter().map(|&k| stage[k]).max().unwrap();
            let forward: Vec<Attempt> = kinds.iter().map(|&k| attempt(k)).collect();
            let backward: Vec<Attempt> = kinds.iter().rev().map(|&k| attempt(k)).collect();
            assert_eq!(Failure::of(&forward), expected, "{kinds:?}");
            assert_eq!(Failure::of(&backward), expected, "{kinds:?}");
            let timed_out = kinds.contains(&2);
            let no = NoModel {
                error: ModelError::NoTarget("m".into()),
                attempts: forward,
            };
            assert_eq!(no.out_of_time(), timed_out, "{kinds:?}");
        }
        for f in stage {
            let json = serde_json::to_string(&f).unwrap();
            assert_eq!(json, format!("\"{f}\""));
        }
    }

    #[test]
    fn kleins_quartic_on_the_tetrus_is_proved_from_its_mesh() {
        proves("R3.1", "tetrahedron+d/M/24a");
    }

    #[test]
    fn r5_6_on_the_doubled_hosohedron_is_proved_from_its_mesh() {
        proves("R5.6", "hosohedron-4+d/MN/16a");
    }

    fn score(map: MapRef, built: &BuiltModel) -> LayoutScore {
        let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
        assert!(
            verify(&built.model.cells, &expected).is_proof(),
            "{}",
            map.name()
        );
        LayoutScore::of(&built.model, map.pq())
    }

    /// More alignments (on one target) and more targets never give a layout that prints worse
    /// than the first, the layouts of several targets come best first, and every model is still
    /// its map: every map and dual of genus 2.
    #[test]
    fn more_alignments_and_targets_never_give_a_worse_layout() {
        let targets = targets_of_genus(2);
        let options = |alignments, targets| ModelOptions {
            alignments,
            targets,
            ..Default::default()
        };
        let mut compared = 0;
        for map in Catalogue::shipped().maps_with_duals(2, 2) {
            let Ok((one, _)) = build_on_some_target(map, options(1, 1), &targets) else {
                continue;
            };
            let (ts, t) = targets.iter().find(|(_, t)| t.id == one.target.id).unwrap();
            let more = build_with(map, ts, t, options(8, 1)).unwrap();
            let q = map.pq().1;
            let (a, b) = (
                LayoutScore::angles(&one.model, q),
                LayoutScore::angles(&more.model, q),
            );
            assert!(!a.better_than(&b), "{}: {b:?} kept over {a:?}", map.name());
            let (ranked, _) = build_ranked(map, options(1, 4), &targets, &|_| {}).unwrap();
            let scores: Vec<LayoutScore> = ranked.iter().map(|b| score(map, b)).collect();
            let (a, b) = (score(map, &one), scores[0]);
            assert!(!a.better_than(&b), "{}: {b:?} kept over {a:?}", map.name());
            // Best first: no later layout scores better than an earlier one.
            for (k, w) in scores.windows(2).enumerate() {
                assert!(
                    !w[1].better_than(&w[0]),
                    "{}: layout {k} ranked",
                    map.name()
                );
            }
            compared += 1;
        }
        assert!(compared >= 6, "{compared} maps of genus 2 have a model");
    }

    /// Edges leave R3.1's vertices spread out on the tetrus: its first alignment is sheared
    /// (polygon corners of 11° where the tetrus has 90°) and put two edges 4° apart at every
    /// vertex (a ratio of 0.08), and its tubes grew 48 extra handles.
    #[test]
    fn kleins_quartic_keeps_an_unsheared_alignment() {
        let map = Catalogue::shipped().find("R3.1").unwrap();
        let built = build_on_target(map, "tetrahedron+d/M/24a", ModelOptions::default()).unwrap();
        let s = score(map, &built);
        assert!(s.min_angle_ratio > 0.3, "{s:?}");
    }

    /// R29.10 and its dual: their cone points on the doubled dodecahedron close only beyond the
    /// usual radius, so they fail there and are proved once the search reaches farther.
    #[test]
    fn r29_10_and_its_dual_need_and_get_a_wider_search() {
        for name in ["R29.10", "R29.10'"] {
            let map = Catalogue::shipped().find(name).unwrap();
            let options = |max_radius| ModelOptions {
                alignments: 1,
                max_radius,
                ..Default::default()
            };
            let usual = SearchLimits::default().radius;
            assert!(build_on_target(map, "dodecahedron+d/O/120a", options(usual)).is_err());
            let built = build_on_target(map, "dodecahedron+d/O/120a", options(5.5)).unwrap();
            score(map, &built);
        }
    }

    #[test]
    fn the_hurwitz_surface_r7_1_is_proved_from_its_mesh() {
        proves("R7.1", "T36-1-1+d/M/6a");
    }

    /// On the 7-spoked wheel, whose D7 the model carries as rotations of space; and R5.8 on the
    /// 5-spoked one, which no doubled map realizes. The smoothing is kept on both (on the wheel
    /// its over-relaxed steps once left the plane and the layout fell back to Tutte's).
    #[test]
    fn maps_are_proved_on_wheels() {
        proves("R7.1", "wheel-7/14a");
        proves("R5.8", "wheel-5/10a");
    }

    /// On wheels of two rings, where R6.10's and R10.3's edges broke until the alignment was
    /// recentred before the layout (their polygons reach far out in the disk). Both smoothed
    /// layouts fold a triangle and fall back to Tutte's.
    #[test]
    fn maps_are_proved_on_two_ring_wheels() {
        proved("R6.10", "wheel-3x2/6a");
        proved("R10.3", "wheel-5x2/10a");
    }

    /// R14.1, the next Hurwitz surface after R7.1 (PSL(2,13), 2184 flags, 364 triangles, 156
    /// vertices of degree 7), on the two-ring wheel of 7 spokes, whose D7 is R14.1's of
    /// signature (0; 2⁶, 7): its cone points close only at radius 6.5, and its polygon reaches 11
    /// from the origin.
    #[test]
    fn the_hurwitz_surface_r14_1_is_proved_on_the_two_ring_wheel() {
        let map = Catalogue::shipped().find("R14.1").unwrap();
        let options = ModelOptions {
            search: SearchLimits {
                radius: 6.5,
                ..ModelOptions::default().search
            },
            max_radius: 6.5,
            ..Default::default()
        };
        let built = build_on_target(map, "wheel-7x2/14a", options).unwrap();
        let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
        let v = verify(&built.model.cells, &expected);
        assert!(v.is_proof(), "R14.1: {:?}", v.problems);
        // From the file's cells alone: the counts of the Hurwitz surface of genus 14.
        assert_eq!(
            (v.vertices, v.edges, v.faces, v.flags),
            (156, 546, 364, 2184)
        );
    }

    #[test]
    fn the_farther_sweep_starts_where_the_near_sweeps_radii_stop() {
        let at = |radius, max_radius| ModelOptions {
            search: SearchLimits {
                radius,
                ..Default::default()
            },
            max_radius,
            ..Default::default()
        };
        assert_eq!(first_radius_beyond(&at(3.5, 6.5), 5.5), Some(6.5));
        assert_eq!(first_radius_beyond(&at(4.0, 9.0), 5.5), Some(6.0));
        assert_eq!(first_radius_beyond(&at(6.5, 8.0), 6.5), Some(7.5));
        assert_eq!(first_radius_beyond(&at(3.5, 5.5), 5.5), None);
        assert_eq!(first_radius_beyond(&at(3.5, 6.4), 5.5), None);
    }

    /// The catalogue's settings: one alignment on the first target that gives a model, and the
    /// search's node limit; with a work allowance (the same on every machine) or without one.
    fn as_in_the_catalogue(map: MapRef, max_radius: f64, work: Option<u64>) -> Option<BuiltModel> {
        let options = ModelOptions {
            search: SearchLimits {
                max_nodes: 100_000,
                ..Default::default()
            },
            alignments: 1,
            targets: 1,
            max_radius,
            ..Default::default()
        };
        let targets = targets_of_genus(map.genus() as i64);
        let first = || build_on_some_target(map, options, &targets).ok();
        match work {
            Some(units) => crate::allowance::with_work(units, first),
            None => first(),
        }
        .map(|(built, _)| built)
    }

    /// The farther sweep only adds: every map and dual of genus 2–4 with a model when no target
    /// goes beyond the near radius keeps its target and polygon when the farther sweep is
    /// allowed (the near sweep comes first and is the same), and whatever it adds is proved.
    #[test]
    fn the_farther_sweep_keeps_every_model_found_nearer() {
        let mut kept = 0;
        for map in Catalogue::shipped().maps_with_duals(2, 4) {
            let near = as_in_the_catalogue(map, NEAR_RADIUS, Some(2_700_000));
            let far = as_in_the_catalogue(map, ModelOptions::default().max_radius, Some(2_700_000));
            match (near, far) {
                (Some(near), Some(far)) => {
                    assert_eq!(near.target.id, far.target.id, "{}", map.name());
                    assert_eq!(
                        near.alignment.polygon,
                        far.alignment.polygon,
                        "{}",
                        map.name()
                    );
                    kept += 1;
                }
                (Some(_), None) => panic!("{}: lost by the farther sweep", map.name()),
                (None, Some(far)) => {
                    let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
                    assert!(
                        verify(&far.model.cells, &expected).is_proof(),
                        "{}",
                        map.name()
                    );
                }
                (None, None) => {}
            }
        }
        assert!(kept >= 30, "only {kept} maps of genus 2–4 have a model");
    }

    /// R14.1 and its dual in the catalogue run (without an allowance: R14.1 needs more than 5.4
    /// million work units, where its 2 s budget suffices): every genus-14 target fails within
    /// the near radius (the paper's 13-hosohedron among them), and the farther sweep realizes both (on
    /// the two-ring wheel of 7 spokes).
    #[test]
    fn the_farther_sweep_realizes_the_hurwitz_surface_r14_1_and_its_dual() {
        for name in ["R14.1", "R14.1'"] {
            let map = Catalogue::shipped().find(name).unwrap();
            assert!(
                as_in_the_catalogue(map, NEAR_RADIUS, None).is_none(),
                "{name}"
            );
            let built = as_in_the_catalogue(map, ModelOptions::default().max_radius, None)
                .unwrap_or_else(|| panic!("{name}: no model"));
            let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
            let v = verify(&built.model.cells, &expected);
            assert!(v.is_proof() && v.flags == 2184, "{name}: {:?}", v.problems);
        }
    }

    /// Recentring moves an alignment by a rotation of the map's tiling: each moved cone's
    /// rotation fixes its moved point and takes the triangle of a flag f there to that of
    /// y′·f, y′ its conjugated element (as the cone's own rotation does with y), and the polygon
    /// ends within its diameter plus a triangle of the origin. Every map and dual of genus 2 on
    /// its first target, and the two-ring wheels' models of genus 6 and 10.
    #[test]
    fn recentring_moves_an_alignment_by_a_rotation_of_the_tiling() {
        let g = crate::geometry::Geometry::Hyperbolic;
        let targets = targets_of_genus(2);
        let options = ModelOptions {
            alignments: 1,
            targets: 1,
            ..Default::default()
        };
        let mut built: Vec<(MapRef, BuiltModel)> = Catalogue::shipped()
            .maps_with_duals(2, 2)
            .into_iter()
            .filter_map(|map| Some((map, build_on_some_target(map, options, &targets).ok()?.0)))
            .collect();
        for (name, target) in [("R6.10", "wheel-3x2/6a"), ("R10.3", "wheel-5x2/10a")] {
            let map = Catalogue::shipped().find(name).unwrap();
            built.push((map, build_on_target(map, target, options).unwrap()));
        }
        let mut cones = 0;
        for (map, model) in &built {
            let name = map.name();
            let group = RegularMap::build(*map).unwrap().group;
            let (p, q) = map.pq();
            let tiling = crate::mapping::split::Tiling::new(&group, p, q);
            let triangle = crate::geometry::Triangle::new(p, q);
            let reach = g
                .distance(triangle.m, triangle.n)
                .max(g.distance(triangle.m, triangle.o));
            let (moved, _) = crate::mapping::recentred(&model.alignment, &group, &tiling);
            for (before, after) in [(&model.alignment, false), (&moved, true)] {
                for cone in &before.cones {
                    let at = crate::geometry::Complex::new(cone.position[0], cone.position[1]);
                    let fixed = g.distance(cone.rotation.apply(at), at);
                    // Far out a cone's rotation is good only to about 1e-5 (see `Tiling::carry`).
                    assert!(
                        fixed < 1e-4,
                        "{name} (moved {after}): the rotation moves its cone {fixed}"
                    );
                    // A point off the cone, in general position.
                    let off = g.midpoint(at, crate::geometry::Complex::new(0.1234, 0.0567));
                    let (f, _) = tiling.locate(off).unwrap();
                    let (image, _) = tiling.locate(cone.rotation.apply(off)).unwrap();
                    assert_eq!(image, group.mul(cone.element, f), "{name} (moved {after})");
                    cones += 1;
                }
            }
            let points = model.alignment.polygon_points();
            let diameter = points
                .iter()
                .flat_map(|&z| points.iter().map(move |&w| g.distance(z, w)))
                .fold(0.0, f64::max);
            let origin = crate::geometry::Complex::new(0.0, 0.0);
            let farthest = moved
                .polygon_points()
                .iter()
                .map(|&z| g.distance(origin, z))
                .fold(0.0, f64::max);
            assert!(
                farthest <= diameter + reach + 1e-9,
                "{name}: {farthest} from the origin, diameter {diameter}"
            );
        }
        assert!(
            cones > 2 * built.len(),
            "{cones} cones in {} models",
            built.len()
        );
    }
}
