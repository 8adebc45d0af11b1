//! The whole chain for one map on one target: groups, the target's chain region, alignment, the
//! target mesh, mapping — as one pure function from names to a decorated surface.

use super::sweep::{Try, sweep};
use super::{MappingError, MappingInput, SpaceModel, map_onto_target};
use crate::align::chain::{Chain, chain};
use crate::align::cut::{CutLimits, cut_chains};
use crate::align::driver::WalkLimits;
use crate::align::driver::{DriverLimits, MapProofs, actions_differ, chain_vectors};
use crate::align::matching::{TargetIndex, matches};
use crate::align::search::{Corner, align_many};
use crate::align::transport::{OwnVector, StarCheck, own_vectors, transported};
use crate::align::{Alignment, FailureReason, SearchLimits, Tiling};
use crate::allowance::{past, spend};
use crate::catalog::{Catalogue, MapRef};
use crate::geometry::Triangle;
use crate::group::{Element, Subgroup};
use crate::surface::{Polygon, Surface};
use crate::target::{Target, TargetLimits, TargetSurface, target_by_id};
use crate::target_mesh::{MeshParams, TargetMesh, TargetMesher};
use crate::tiles::MapGroups;
use crate::tolerance::{LENGTH_KEY, RADIUS_SLACK, SAME_SCORE};
use crate::verify::{ExpectedMap, verify};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

/// Why a space model of a map could not be built.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The target could not be rebuilt from its id.
    #[error(transparent)]
    Target(#[from] crate::target::TargetError),
    /// The target surface got no 3D mesh.
    #[error(transparent)]
    Mesh(#[from] crate::target_mesh::MeshError),
    /// A group (the map's or a target's) could not be enumerated.
    #[error(transparent)]
    Enumeration(#[from] crate::group::EnumerationError),
    /// The map's name is not in the catalogue.
    #[error(transparent)]
    Catalogue(#[from] crate::catalog::CatalogueError),
    /// A map's groups (a chiral map's rotation group among them) could not be built (boxed: the
    /// chiral errors name their map and relators, and every result of a model carries this).
    #[error(transparent)]
    Groups(Box<crate::tiles::MapGroupsError>),
    /// A chiral map's relators could not be read (boxed, as [`ModelError::Groups`]).
    #[error(transparent)]
    Chiral(Box<crate::chiral::ChiralError>),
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

impl From<crate::tiles::MapGroupsError> for ModelError {
    fn from(e: crate::tiles::MapGroupsError) -> Self {
        ModelError::Groups(Box::new(e))
    }
}

impl From<crate::chiral::ChiralError> for ModelError {
    fn from(e: crate::chiral::ChiralError) -> Self {
        ModelError::Chiral(Box::new(e))
    }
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
    /// The layout's score, when it was ranked against others (see [`crate::selection::build_ranked`]).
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
    /// once every target failed nearer (see [`build_candidates`]).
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
    let subgroups = matching_subgroups(map, target)?;
    build_matched(map, surface, target, &subgroups, options)
}

/// The classes of genus-0 subgroups H_S of the map's G⁺ that match the target (none for a
/// chiral map, whose alignments are searched, never transported).
fn matching_subgroups(map: MapRef, target: &Target) -> Result<Vec<Subgroup>, ModelError> {
    if map.is_chiral() {
        return Ok(Vec::new());
    }
    let surface = Surface::regular(map)?;
    let index = TargetIndex::new(vec![target.clone()]);
    Ok(matches(&surface, &index)
        .into_iter()
        .map(|m| m.subgroup)
        .collect())
}

/// [`build_with`] where the matching classes of H_S are known: alignments are transported from
/// the map's own chains of `subgroups` first (`align::transport`), then searched.
pub(super) fn build_matched(
    map: MapRef,
    surface: &TargetSurface,
    target: &Target,
    subgroups: &[Subgroup],
    options: ModelOptions,
) -> Result<BuiltModel, ModelError> {
    // Where no rotation product closes about a corner within the radius, or every alignment
    // found maps badly, the cone points may lie farther out: R29.10's on the doubled
    // dodecahedron close only beyond 4.5 and map whole at 5.5.
    let prepared = Prepared::new(
        map,
        surface,
        target,
        subgroups,
        options.search,
        options.alignments,
    )?;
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
            || radius + WIDER_RADIUS > options.max_radius + RADIUS_SLACK
            || past(options.search.deadline)
        {
            return outcome;
        }
        radius += WIDER_RADIUS;
    }
}

/// Whether a wider search radius may turn this failure into a model.
pub(super) fn farther_may_help(e: &ModelError) -> bool {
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

/// Farthest radius [`build_candidates`] retries a target at before it has tried every target:
/// the tiling grows about e-fold with each retry, and going to 6.5 next to each target spent
/// the budget of five maps (R5.15, R17.2, R37.3, R49.3, R49.3′) before their target came.
pub const NEAR_RADIUS: f64 = 5.5;

/// The first radius of `options`' sequence (its search radius, then each retry) beyond
/// `near`, or None when `options.max_radius` stops before it.
pub(super) fn first_radius_beyond(options: &ModelOptions, near: f64) -> Option<f64> {
    let start = options.search.radius;
    let steps = ((near - start) / WIDER_RADIUS + RADIUS_SLACK)
        .floor()
        .max(0.0)
        + 1.0;
    let radius = start + steps * WIDER_RADIUS;
    (radius <= options.max_radius + RADIUS_SLACK).then_some(radius)
}

/// What a target's searches at every radius share, found once: the map's groups and the
/// target's chain regions (an enumeration of up to 2 000 000 steps, which each wider retry
/// used to repeat).
struct Prepared<'a> {
    map: MapRef<'a>,
    surface: &'a TargetSurface,
    target: &'a Target,
    groups: MapGroups<'a>,
    expected: ExpectedMap,
    regions: Vec<Vec<u32>>,
    /// Per region (the first [`TRANSPORTED_REGIONS`]), its alignment transported from one of
    /// the map's own chains, if any: found once, whatever the search radius.
    moved: Vec<Option<Alignment>>,
    times: StageTimes,
}

/// A reflexible map's placed own vectors of the classes of H_S that match one target (a chiral
/// map has no Coxeter surface to read them from, docs/design.md §15).
struct OwnVectors {
    /// The map's flag group as a surface of triangles.
    surface: Surface,
    vectors: Vec<OwnVector>,
}

/// Cut chains of each matching class of H_S read for transport (besides the Dirichlet stars):
/// more give more parts of the braid orbit to aim at, for a little more work per walk state.
const OWN_CHAINS: usize = 2;

/// Target regions whose vectors are transported: each costs a braid walk.
const TRANSPORTED_REGIONS: usize = 4;

/// Vectors visited by each braid walk of a transport (as many as the driver's proofs visit).
const TRANSPORT_STATES: usize = 200_000;

impl OwnVectors {
    fn of(groups: &MapGroups, subgroups: &[Subgroup], limits: SearchLimits) -> Option<OwnVectors> {
        let MapGroups::Flags(regular) = groups else {
            return None;
        };
        if subgroups.is_empty() {
            return None;
        }
        let (p, q) = regular.map.pq();
        let triangle = Triangle::new(p, q);
        let tiles = groups.tiles();
        let group = regular.group.clone();
        let polygon = Polygon::triangle(&group);
        let surface = Surface::new(group, polygon);
        let cut = CutLimits {
            max_regions: OWN_CHAINS,
            deadline: limits.deadline,
            ..Default::default()
        };
        let vectors = subgroups
            .iter()
            // Unchecked stars: whatever a transport makes of one is proved before it is used.
            .flat_map(|h_s| {
                own_vectors(
                    &surface,
                    &tiles,
                    &triangle,
                    h_s,
                    (cut, StarCheck::Transport),
                )
            })
            .collect();
        Some(OwnVectors { surface, vectors })
    }

    /// Per region (the first [`TRANSPORTED_REGIONS`]; None where it reads as no chain or no
    /// transport reached it), its vector's alignment transported from one of these vectors.
    fn transport(
        &self,
        groups: &MapGroups,
        surface: &TargetSurface,
        target: &Target,
        regions: &[Vec<Element>],
        (p, q): (u32, u32),
        limits: SearchLimits,
    ) -> Vec<Option<Alignment>> {
        let tiles = groups.tiles();
        let triangle = Triangle::new(p, q);
        let walk = WalkLimits {
            states: TRANSPORT_STATES,
            deadline: limits.deadline,
        };
        let transport = |region: &Vec<Element>| {
            let ch = chain(&surface.surface, &target.subgroup, region).ok()?;
            let vector = ch.cone_vector(&surface.surface);
            transported(
                &tiles,
                &triangle,
                (&self.surface, &self.vectors),
                &vector,
                walk,
            )
            .ok()
        };
        regions
            .iter()
            .take(TRANSPORTED_REGIONS)
            .map(transport)
            .collect()
    }
}

impl<'a> Prepared<'a> {
    fn new(
        map: MapRef<'a>,
        surface: &'a TargetSurface,
        target: &'a Target,
        subgroups: &[Subgroup],
        limits: SearchLimits,
        wanted: usize,
    ) -> Result<Prepared<'a>, ModelError> {
        let mut times = StageTimes::default();
        let clock = Instant::now();
        let groups = MapGroups::build(map)?;
        let expected = groups.expected()?;
        times.groups = clock.elapsed().as_secs_f64();
        // The stored region's vector transported first: where one alignment is wanted and it
        // transports, the other regions need not be enumerated at all.
        let clock = Instant::now();
        let own = OwnVectors::of(&groups, subgroups, limits);
        let transport = |regions: &[Vec<Element>]| match &own {
            Some(own) => own.transport(&groups, surface, target, regions, map.pq(), limits),
            None => vec![None; regions.len()],
        };
        let stored = vec![target.region_tiles.clone()];
        let mut moved = transport(&stored);
        times.align += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let regions = if wanted <= 1 && moved[0].is_some() {
            stored
        } else {
            target_regions(surface, target, limits)
        };
        times.regions = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        if regions.first() != Some(&target.region_tiles) {
            moved.clear();
        }
        let more = regions
            .len()
            .min(TRANSPORTED_REGIONS)
            .saturating_sub(moved.len());
        let from = moved.len();
        moved.extend(transport(&regions[from..from + more]));
        times.align += clock.elapsed().as_secs_f64();
        Ok(Prepared {
            map,
            surface,
            target,
            groups,
            expected,
            regions,
            moved,
            times,
        })
    }
}

/// The target's chain regions to align: the stored region first, then other convex chain
/// regions on the outer wall, then chain regions cut along paths through the quotient (convex or
/// not, on either wall), whose cone vectors reach other parts of the braid orbit. A cone vector
/// seen once is tried once.
fn target_regions(
    surface: &TargetSurface,
    target: &Target,
    limits: SearchLimits,
) -> Vec<Vec<Element>> {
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
    regions
}

/// One try at one search radius: every region aligned on one tiling, then the distinct
/// alignments mapped and proved, on a finer grid where a cut broke; the best layout by angles.
fn build_at_radius(prepared: &Prepared, options: ModelOptions) -> Result<BuiltModel, ModelError> {
    let mut times = prepared.times.clone();
    let clock = Instant::now();
    let (p, q) = prepared.map.pq();
    // One tiling for every region's search: building it is most of a failed search's time.
    let tiling = Tiling::of(&prepared.groups.tiles(), p, q, options.search.radius);
    let aligned = align_regions(prepared, &tiling, options)?;
    // Added to the transports' seconds, which the preparation counted.
    times.align += clock.elapsed().as_secs_f64();
    let mut found = aligned.found;
    // A map edge can run so close along mesh edges that the cut breaks its curve; a finer grid
    // moves the mesh off it. Retried only when the resolution was not asked for.
    let attempts = if options.resolution.is_some() { 1 } else { 3 };
    let mut asked = mesh_resolution(prepared, options, &found[0]);
    let mesher = target_mesher(prepared.surface)?;
    let mut last_error = None;
    for _ in 0..attempts {
        let clock = Instant::now();
        let mesh = mesher.mesh(&MeshParams {
            resolution: asked,
            ..Default::default()
        })?;
        asked = mesh.resolution + 1;
        times.target_mesh += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let (models, error) = map_alignments(prepared, &tiling, &found, &mesh, options);
        last_error = error.or(last_error);
        let best = best_layout(models, |m| LayoutScore::angles(m, q));
        times.mapping += clock.elapsed().as_secs_f64();
        if let Some((k, model)) = best {
            let FoundAlignment {
                chain, alignment, ..
            } = found.swap_remove(k);
            return Ok(BuiltModel {
                model,
                target: prepared.target.clone(),
                alignment,
                chain,
                times,
                resolution: mesh.resolution,
                score: None,
                node_limited: aligned.node_limited,
            });
        }
    }
    Err(last_error.expect("a mapping was tried").into())
}

/// An alignment of one of the target's chain regions.
struct FoundAlignment {
    /// The region's tiles.
    region: Vec<Element>,
    /// The region read as a chain.
    chain: Chain,
    alignment: Alignment,
}

/// The alignments of a target's regions at one radius (never empty), and whether a search
/// stopped at its node limit.
struct Aligned {
    found: Vec<FoundAlignment>,
    node_limited: bool,
}

/// Each region's alignments, region by region until `options.candidates` regions aligned.
fn align_regions(
    prepared: &Prepared,
    tiling: &Tiling,
    options: ModelOptions,
) -> Result<Aligned, ModelError> {
    let (surface, target, tiles) = (prepared.surface, prepared.target, prepared.groups.tiles());
    let limits = options.search;
    let mut last_reason = None;
    let mut node_limited = false;
    let mut found = Vec::new();
    for (k, region) in prepared.regions.iter().enumerate() {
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
        let vector = ch.cone_vector(&surface.surface);
        if let Some(alignment) = prepared.moved.get(k).cloned().flatten() {
            found.push(FoundAlignment {
                region: region.clone(),
                chain: ch.clone(),
                alignment,
            });
            // Where one alignment is asked for, the transported one is it: no search.
            if options.alignments <= 1 {
                continue;
            }
        }
        match align_many(tiling, &tiles, &vector, limits, options.alignments) {
            Ok(all) => {
                node_limited |= all.iter().any(|a| a.stats.node_limited);
                found.extend(all.into_iter().map(|alignment| FoundAlignment {
                    region: region.clone(),
                    chain: ch.clone(),
                    alignment,
                }));
            }
            Err(f) => {
                node_limited |= f.reason == FailureReason::NodeLimit;
                last_reason = Some(f.reason);
            }
        }
    }
    if !found.is_empty() {
        return Ok(Aligned {
            found,
            node_limited,
        });
    }
    Err(match last_reason {
        None => ModelError::NoChain(target.id.clone()),
        Some(reason) => ModelError::NotAligned {
            map: prepared.map.name(),
            target: target.id.clone(),
            reason,
        },
    })
}

/// Mesh cells along a tile side: as asked, or enough that faces come out as smooth patches
/// (about 60 cells per map face; every region holds |G_T : H| tiles, so one grid serves all).
fn mesh_resolution(prepared: &Prepared, options: ModelOptions, first: &FoundAlignment) -> usize {
    let faces_per_region = prepared.groups.faces() as f64 / prepared.target.h_order as f64;
    let cells_per_tile = 2.0 * 4.0;
    options.resolution.unwrap_or(
        ((faces_per_region * 60.0 / (first.region.len() as f64 * cells_per_tile))
            .sqrt()
            .ceil() as usize)
            .clamp(3, 12),
    )
}

/// Every distinct alignment mapped onto one target mesh and proved from its cells, in
/// parallel: the models by alignment index, and the last failure. Alignments (of one region or
/// several) whose vectors differ by braids identify the target with the map up to different
/// mapping classes: some shear the faces along closed curves until edges leave their vertices
/// a few degrees apart, so each distinct one is mapped and the best layout kept.
fn map_alignments(
    prepared: &Prepared,
    tiling: &Tiling,
    found: &[FoundAlignment],
    mesh: &TargetMesh,
    options: ModelOptions,
) -> (Vec<(usize, SpaceModel)>, Option<MappingError>) {
    let (p, q) = prepared.map.pq();
    let tried: Vec<(usize, Result<SpaceModel, MappingError>)> = distinct(found, tiling)
        .into_par_iter()
        .map(|k| {
            let f = &found[k];
            let input = MappingInput {
                map: prepared.groups.tiles(),
                p,
                q,
                target: prepared.surface,
                mesh,
                // Small tori need a finer grid than asked; the layout uses the grid as built.
                resolution: mesh.resolution,
                region: &f.region,
                h: &prepared.target.subgroup.elements,
                chain: &f.chain,
                alignment: &f.alignment,
                smoothing_steps: options.smoothing_steps,
            };
            // Only a model the file-level proof accepts counts: a cut that went wrong
            // somewhere is a failure like a broken edge, and a finer grid is tried.
            let proved = map_onto_target(&input).and_then(|model| {
                let v = verify(&model.cells, &prepared.expected);
                if v.is_proof() {
                    Ok(model)
                } else {
                    Err(MappingError::NotProved(v.problems.join("; ")))
                }
            });
            (k, proved)
        })
        .collect();
    // Mapping is work too: without it a work allowance would let a map whose alignments keep
    // failing the proof try target after target (charged on this thread, where the allowance
    // is, whichever workers mapped).
    spend((tried.len() * mesh.triangles.len()) as u64 * MAPPING_WORK_PER_TRIANGLE);
    let mut models = Vec::new();
    let mut last_error = None;
    for (k, outcome) in tried {
        match outcome {
            Ok(model) => models.push((k, model)),
            Err(e) => last_error = Some(e),
        }
    }
    (models, last_error)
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
        let differ = |a: f64, b: f64| (a - b).abs() > SAME_SCORE * a.abs().max(b.abs());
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
pub fn ranked_layouts<T: Sync>(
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
fn distinct(found: &[FoundAlignment], tiling: &Tiling) -> Vec<usize> {
    let g = crate::geometry::Geometry::Hyperbolic;
    let rounded = |d: f64| (d * LENGTH_KEY).round() as i64;
    let mut seen = std::collections::HashSet::new();
    (0..found.len())
        .filter(|&k| {
            let FoundAlignment {
                region, alignment, ..
            } = &found[k];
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

/// A target [`build_candidates`] tried, and why it gave no model.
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

/// The mesher of a target: a recursive target's is built on its base's space model
/// ([`base_model`]), every other's from the target alone.
pub fn target_mesher(surface: &TargetSurface) -> Result<TargetMesher<'_>, ModelError> {
    if surface.base_genus < 2 {
        return Ok(TargetMesher::new(surface)?);
    }
    let base = Catalogue::shipped().find(&surface.base)?;
    let model = base_model(base)?;
    Ok(TargetMesher::on_base_model(
        surface,
        &model.positions,
        &model.cells,
    )?)
}

/// The space model a recursive target on `base` is meshed on: the first verified model of the
/// base over the library's targets of its genus, with the default options, built once per
/// process (the maps of a genus share their bases, and a base takes seconds to build).
pub fn base_model(base: MapRef) -> Result<Arc<SpaceModel>, ModelError> {
    type Cache = std::sync::Mutex<HashMap<String, Arc<SpaceModel>>>;
    static BUILT: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
    let cache = BUILT.get_or_init(Default::default);
    if let Some(model) = cache.lock().unwrap().get(&base.name()) {
        return Ok(Arc::clone(model));
    }
    let options = ModelOptions {
        targets: 1,
        ..Default::default()
    };
    let targets = targets_of_genus(base.genus() as i64);
    let found = build_candidates(base, options, &targets, &|_| {}).map_err(|no| no.error)?;
    let model = Arc::new(
        found
            .models
            .into_iter()
            .next()
            .expect("never empty")
            .built
            .model,
    );
    cache
        .lock()
        .unwrap()
        .insert(base.name(), Arc::clone(&model));
    Ok(model)
}

/// A target with its surface, which the surface's other targets share.
pub type TargetOnSurface = (Arc<TargetSurface>, Target);

/// Every target of one genus with its surface, built once and shared by the maps of that genus
/// and by the surface's targets (one surface carries tens of targets, and holds its base's
/// flag group and tiles, so a copy per target multiplied a catalogue run's memory).
pub fn targets_of_genus(genus: i64) -> Vec<TargetOnSurface> {
    let limits = TargetLimits {
        min_genus: genus,
        max_genus: genus,
        ..Default::default()
    };
    crate::target::surface_targets(Catalogue::shipped(), &limits)
        .into_iter()
        .flat_map(|(surface, found)| {
            let surface = Arc::new(surface);
            found
                .targets
                .into_iter()
                .map(move |t| (Arc::clone(&surface), t))
        })
        .collect()
}

/// The models the targets gave a map, in the order their targets were tried (never empty), and
/// the targets that gave none.
pub struct Candidates {
    /// Each model with the number of [`Candidates::attempts`] that failed before its target.
    pub models: Vec<Candidate>,
    /// Each target tried that gave no model, in the order tried.
    pub attempts: Vec<Attempt>,
}

/// One model of [`Candidates`].
pub struct Candidate {
    /// The verified model, with its target and alignment.
    pub built: BuiltModel,
    /// The name of the map it was aligned and mapped as: the map's, or a chiral map's mirror
    /// image's (see [`super::chiral`]).
    pub aligned_as: String,
    /// How many of the attempts failed before its target was tried.
    pub failed_before: usize,
}

/// Where [`build_candidates`] has got to: the target about to be tried, its place among the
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

/// The models of up to `options.targets` targets (each the best of its target's layouts by
/// [`LayoutScore::angles`]), unranked: ranking them needs the print-scale clearance, which
/// [`crate::selection::build_ranked`] measures. `progress` hears of each target before it is
/// tried.
pub fn build_candidates(
    map: MapRef,
    options: ModelOptions,
    candidates: &[TargetOnSurface],
    progress: &dyn Fn(TargetProgress),
) -> Result<Candidates, NoModel> {
    let fitting = fitting_targets(map, candidates);
    let surface = Surface::regular(map).map_err(|e| NoModel {
        error: e.into(),
        attempts: Vec::new(),
    })?;
    // Only targets with a matching H_S, and only where the braid orbits leave the actions of H
    // possibly equal: the others cannot align, whatever region is tried.
    let index = TargetIndex::new(fitting.iter().map(|(_, t)| t.clone()).collect());
    let mut screen = Screen {
        found: matches(&surface, &index),
        proofs: MapProofs::new(&surface, map.pq().0, map.pq().1),
        // The budget bounds the braid walks and region enumerations of the proofs too.
        driver: DriverLimits {
            search: SearchLimits {
                deadline: options.search.deadline,
                ..DriverLimits::default().search
            },
            ..Default::default()
        },
    };
    let tries: Vec<Try> = fitting
        .iter()
        .enumerate()
        .map(|(place, (surface, target))| Try {
            map,
            surface,
            target,
            place,
        })
        .collect();
    sweep(
        map,
        &tries,
        &mut |t| screen.screen(t.place, t.surface, t.target),
        options,
        fitting.len(),
        progress,
    )
}

/// The targets of the map's genus whose |H| divides |G⁺|, largest H first (then by id).
fn fitting_targets<'t>(map: MapRef, candidates: &'t [TargetOnSurface]) -> Vec<&'t TargetOnSurface> {
    let order = map.entry.rotation_order as usize;
    let mut fitting: Vec<&TargetOnSurface> = candidates
        .iter()
        .filter(|(_, t)| t.genus == map.genus() as i64 && order.is_multiple_of(t.h_order))
        .collect();
    fitting.sort_by(|a, b| b.1.h_order.cmp(&a.1.h_order).then(a.1.id.cmp(&b.1.id)));
    fitting
}

/// What rules a target out before any search: the matching subgroup classes of G⁺, and the
/// braid-orbit proofs that H acts differently.
struct Screen<'s> {
    found: Vec<crate::align::matching::Match>,
    proofs: MapProofs<'s>,
    driver: DriverLimits,
}

impl Screen<'_> {
    /// The matching classes of H_S of target `i` (of the fitting ones), or why it cannot align
    /// where the screen can tell.
    fn screen(
        &mut self,
        i: usize,
        ts: &TargetSurface,
        t: &Target,
    ) -> Result<Vec<Subgroup>, AttemptError> {
        let subgroups: Vec<Subgroup> = self
            .found
            .iter()
            .filter(|m| m.target_index == i)
            .map(|m| m.subgroup.clone())
            .collect();
        if subgroups.is_empty() {
            return Err(AttemptError::NoSubgroup);
        }
        match actions_differ(&mut self.proofs, &subgroups, ts, t, &self.driver) {
            Some(why) => Err(AttemptError::ActionsDiffer(why)),
            None => Ok(subgroups),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regular::RegularMap;
    use crate::verify::{ExpectedMap, verify};

    /// The model of the first target that gives one (as with `targets: 1`, nothing to rank).
    fn first_model(
        map: MapRef,
        options: ModelOptions,
        targets: &[TargetOnSurface],
    ) -> Option<BuiltModel> {
        let mut found = build_candidates(map, options, targets, &|_| {}).ok()?;
        Some(found.models.swap_remove(0).built)
    }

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

    /// The layout's angle score, once the model is proved to be its map.
    fn proved_angles(map: MapRef, built: &BuiltModel) -> LayoutScore {
        let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
        let v = verify(&built.model.cells, &expected);
        assert!(v.is_proof(), "{}: {:?}", map.name(), v.problems);
        LayoutScore::angles(&built.model, map.pq().1)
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

    /// Edges leave R3.1's vertices spread out on the tetrus: its first alignment is sheared
    /// (polygon corners of 11° where the tetrus has 90°) and put two edges 4° apart at every
    /// vertex (a ratio of 0.08), and its tubes grew 48 extra handles.
    #[test]
    fn kleins_quartic_keeps_an_unsheared_alignment() {
        let map = Catalogue::shipped().find("R3.1").unwrap();
        let built = build_on_target(map, "tetrahedron+d/M/24a", ModelOptions::default()).unwrap();
        let s = proved_angles(map, &built);
        assert!(s.min_angle_ratio > 0.3, "{s:?}");
    }

    /// R29.10 and its dual: their cone points on the doubled dodecahedron close only beyond the
    /// usual radius, so they fail there and are proved once the search reaches farther.
    /// R14.5's C2 × C2 on the doubled 15-dihedron has 17 cone points, too many for the search
    /// within the catalogue run's budget; the transported alignment maps and is proved.
    #[test]
    fn a_transported_alignment_with_many_cone_points_is_proved_from_its_mesh() {
        let map = Catalogue::shipped().find("R14.5").unwrap();
        let options = ModelOptions {
            alignments: 1,
            ..Default::default()
        };
        let built = build_on_target(map, "dihedron-15+d/N/4a", options).unwrap();
        assert_eq!(
            built.alignment.found_by,
            crate::align::search::FoundBy::Transport
        );
        assert!(built.chain.orders.len() > 8, "{:?}", built.chain.orders);
        proved_angles(map, &built);
    }

    /// R8.8 on the two-ring wheel `wheel-4x2/8a`: its class of H_S has no cut chain and no
    /// Dirichlet star certain within radius 8, only unchecked ones; transported from one, its
    /// alignment maps and is proved. With the margin check on the transport's stars too, no own
    /// vector was found and the search gave up (issue #27).
    #[test]
    fn r8_8_is_transported_from_an_unchecked_star() {
        let map = Catalogue::shipped().find("R8.8").unwrap();
        let options = ModelOptions {
            alignments: 1,
            ..Default::default()
        };
        let built = build_on_target(map, "wheel-4x2/8a", options).unwrap();
        assert_eq!(
            built.alignment.found_by,
            crate::align::search::FoundBy::Transport
        );
        proved_angles(map, &built);
    }

    /// The search placed R29.10's cone points on the doubled dodecahedron only beyond 4.5 and
    /// mapped them at 5.5; transported, they map at the usual radius.
    #[test]
    fn r29_10_and_its_dual_are_transported_where_the_search_needed_a_wider_radius() {
        for name in ["R29.10", "R29.10'"] {
            let map = Catalogue::shipped().find(name).unwrap();
            let options = ModelOptions {
                alignments: 1,
                max_radius: SearchLimits::default().radius,
                ..Default::default()
            };
            let built = build_on_target(map, "dodecahedron+d/O/120a", options).unwrap();
            assert_eq!(
                built.alignment.found_by,
                crate::align::search::FoundBy::Transport
            );
            proved_angles(map, &built);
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
        let first = || first_model(map, options, &targets);
        match work {
            Some(units) => crate::allowance::with_work(units, first),
            None => first(),
        }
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
            .filter_map(|map| Some((map, first_model(map, options, &targets)?)))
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
