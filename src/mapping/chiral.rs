//! Space models of chiral maps (docs/design.md §15). Alignment and mapping run on the map's
//! darts through [`crate::tiles::MapTiles`], as [`super::model::build_with`] does for every map;
//! what differs is which targets are tried and the hand. The targets are those a subgroup of G⁺
//! matches ([`dart_matches`]), tried in the order the alignment driver uses (fewest cone points,
//! then largest H), and the first that aligns and maps gives the model (a print chooses among
//! up to `targets` of them, [`chiral_candidates`]). Where the map's own tiling gives none on a
//! target, its mirror image's is tried: the target's region meets it elsewhere, as it would
//! meet the map's tiling reflected. The layout's orientation is the
//! target's, so the model may come out as the mirror image; [`in_hand`] then reflects it in
//! space, which turns it into the map asked for.

use super::SpaceModel;
use super::model::{
    Attempt, BuiltModel, ModelError, ModelOptions, NoModel, TargetOnSurface, TargetProgress,
};
use super::sweep::{Try, sweep};
use crate::align::matching::{TargetIndex, dart_matches};
use crate::catalog::{Catalogue, MapRef};
use crate::chiral::ChiralMap;
use crate::target::{TargetLimits, target_by_id};
use crate::verify::{ExpectedMap, Verification, verify_in_space};
use std::sync::Arc;

/// The targets of `candidates` that a subgroup of the chiral map's G⁺ matches, in the order they
/// are tried: fewest cone points first, then largest H, then by id.
pub fn matched_targets<'t>(
    map: &ChiralMap<'_>,
    candidates: &'t [TargetOnSurface],
) -> Vec<&'t TargetOnSurface> {
    let fitting: Vec<&TargetOnSurface> = candidates
        .iter()
        .filter(|(_, t)| t.genus == map.map.genus() as i64 && map.darts().is_multiple_of(t.h_order))
        .collect();
    let index = TargetIndex::new(fitting.iter().map(|(_, t)| t.clone()).collect());
    let mut matched: Vec<usize> = dart_matches(map, &index)
        .iter()
        .map(|m| m.target_index)
        .collect();
    matched.sort_unstable();
    matched.dedup();
    let mut out: Vec<&TargetOnSurface> = matched.into_iter().map(|i| fitting[i]).collect();
    out.sort_by(|a, b| {
        (
            a.1.cone_orders.len(),
            std::cmp::Reverse(a.1.h_order),
            &a.1.id,
        )
            .cmp(&(
                b.1.cone_orders.len(),
                std::cmp::Reverse(b.1.h_order),
                &b.1.id,
            ))
    });
    out
}

/// A chiral map's model and the hand it was aligned in: the map itself, or its mirror image,
/// whose tiling is the mirror image of the map's and so meets the target's region in other
/// places (the model is reflected back by [`in_hand`]).
pub struct ChiralModel {
    /// The model as aligned and mapped.
    pub built: BuiltModel,
    /// The name of the map it was aligned and mapped as: the map's or its mirror image's.
    pub aligned_as: String,
}

/// The first model of a chiral map on the target `target_id` (see [`chiral_candidates`]),
/// which its rotation group must match.
pub fn build_chiral_on_target(
    map: MapRef,
    target_id: &str,
    options: ModelOptions,
) -> Result<ChiralModel, NoModel> {
    let (surface, target) = target_by_id(Catalogue::shipped(), target_id, &TargetLimits::default())
        .map_err(|e| NoModel {
            error: ModelError::Target(e),
            attempts: Vec::new(),
        })?;
    Ok(build_chiral(map, options, &[(Arc::new(surface), target)], &|_| {})?.0)
}

/// The first model of a chiral map on its matched targets, with the targets that failed before
/// it. `progress` hears of each target before it is tried.
pub fn build_chiral(
    map: MapRef,
    options: ModelOptions,
    candidates: &[TargetOnSurface],
    progress: &dyn Fn(TargetProgress),
) -> Result<(ChiralModel, Vec<Attempt>), NoModel> {
    let first = ModelOptions {
        targets: 1,
        ..options
    };
    let mut found = chiral_candidates(map, first, candidates, progress)?;
    Ok((found.models.swap_remove(0), found.attempts))
}

/// The models [`chiral_candidates`] gave a chiral map (never empty), and the tries that gave
/// none.
pub struct ChiralCandidates {
    /// The models in the order tried.
    pub models: Vec<ChiralModel>,
    /// Each target and hand tried that gave no model, in the order tried.
    pub attempts: Vec<Attempt>,
}

/// Up to `options.targets` models of a chiral map, unranked, by the sweeps of
/// [`super::sweep`]: on each matched target in turn, the map's own tiling, then its mirror
/// image's, each a model when it aligns and maps (the two meet the target's region in
/// different places, so both are layouts to choose from). `progress` hears of each target
/// before it is tried.
pub fn chiral_candidates(
    map: MapRef,
    options: ModelOptions,
    candidates: &[TargetOnSurface],
    progress: &dyn Fn(TargetProgress),
) -> Result<ChiralCandidates, NoModel> {
    let chiral = ChiralMap::build(map).map_err(|e| NoModel {
        error: e.into(),
        attempts: Vec::new(),
    })?;
    let targets = matched_targets(&chiral, candidates);
    let tries: Vec<Try> = targets
        .iter()
        .enumerate()
        .flat_map(|(place, (surface, target))| {
            [map, map.mirror_image()].map(|hand| Try {
                map: hand,
                surface,
                target,
                place,
            })
        })
        .collect();
    // The matched targets are screened already, and a chiral map's alignments are searched,
    // never transported (docs/design.md §15).
    let found = sweep(
        map,
        &tries,
        &mut |_| Ok(Vec::new()),
        options,
        targets.len(),
        progress,
    )?;
    Ok(ChiralCandidates {
        models: found
            .models
            .into_iter()
            .map(|c| ChiralModel {
                built: c.built,
                aligned_as: c.aligned_as,
            })
            .collect(),
        attempts: found.attempts,
    })
}

/// The model reflected in space (x ↦ −x, every triangle turned so the winding stays outward):
/// the same cells, carrying the mirror image of the map it carried.
pub fn mirrored(model: &SpaceModel) -> SpaceModel {
    let mut out = model.clone();
    for p in &mut out.positions {
        p[0] = -p[0];
    }
    for t in &mut out.cells.triangles {
        t.swap(1, 2);
    }
    out
}

/// The model in the hand `expected` names, reflected if it came out as the mirror image, with its
/// proof in space. A model of a reflexible map is returned as it is.
pub fn in_hand(model: SpaceModel, expected: &ExpectedMap) -> (SpaceModel, Verification) {
    let v = verify_in_space(&model.positions, &model.cells, None, expected);
    match &v.chiral {
        Some(proof) if !proof.as_named => {
            let reflected = mirrored(&model);
            let v = verify_in_space(&reflected.positions, &reflected.cells, None, expected);
            (reflected, v)
        }
        _ => (model, v),
    }
}

/// Which of a chiral map's mirror pair a print carries. Every model a chiral map's print is
/// chosen from was proved in this hand on its verified space model (`selection::build_ranked`, through [`in_hand`]), and
/// fabrication only scales and offsets it, so the print keeps the hand: reflected in a plane it
/// would carry `mirror_image`.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Hand {
    /// The map the print carries, as named: `C7.1`, or its mirror image `C7.1~`.
    pub map: String,
    /// The other map of the pair, which the print's reflection carries.
    pub mirror_image: String,
    /// How the hand was proved.
    pub proved_by: &'static str,
}

impl Hand {
    /// The hand of a print of `map`: None for a reflexible map, which is its own mirror image.
    pub fn of(map: MapRef) -> Option<Hand> {
        map.is_chiral().then(|| Hand {
            map: map.name(),
            mirror_image: map.mirror_image().name(),
            proved_by: "the outward normal of the verified space model against the map's \
                        rotations R and S (regmap verify)",
        })
    }

    /// One line for a file's description: which map of the pair, and the other.
    pub fn line(&self) -> String {
        format!(
            "chiral map {}: this hand; its mirror image is {}",
            self.map, self.mirror_image
        )
    }
}
