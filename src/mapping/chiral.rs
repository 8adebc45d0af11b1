//! Space models of chiral maps (docs/design.md §15). Alignment and mapping run on the map's
//! darts through [`crate::tiles::MapTiles`], as [`super::model::build_with`] does for every map;
//! what differs is which targets are tried and the hand. The targets are those a subgroup of G⁺
//! matches ([`dart_matches`]), tried in the order the alignment driver uses (fewest cone points,
//! then largest H), and the first that aligns and maps gives the model. Where the map's own
//! tiling gives none on a target, its mirror image's is tried: the target's region meets it
//! elsewhere, as it would meet the map's tiling reflected. The layout's orientation is the
//! target's, so the model may come out as the mirror image; [`in_hand`] then reflects it in
//! space, which turns it into the map asked for.

use super::SpaceModel;
use super::model::{
    Attempt, AttemptError, BuiltModel, ModelError, ModelOptions, NoModel, TargetProgress,
    build_with,
};
use crate::align::matching::{TargetIndex, dart_matches};
use crate::allowance::past;
use crate::catalog::{Catalogue, MapRef};
use crate::chiral::ChiralMap;
use crate::target::{Target, TargetLimits, TargetSurface, target_by_id};
use crate::verify::{ExpectedMap, Verification, verify_in_space};

/// The targets of `candidates` that a subgroup of the chiral map's G⁺ matches, in the order they
/// are tried: fewest cone points first, then largest H, then by id.
pub fn matched_targets<'t>(
    map: &ChiralMap<'_>,
    candidates: &'t [(TargetSurface, Target)],
) -> Vec<&'t (TargetSurface, Target)> {
    let fitting: Vec<&(TargetSurface, Target)> = candidates
        .iter()
        .filter(|(_, t)| t.genus == map.map.genus() as i64 && map.darts() % t.h_order == 0)
        .collect();
    let index = TargetIndex::new(fitting.iter().map(|(_, t)| t.clone()).collect());
    let mut matched: Vec<usize> = dart_matches(map, &index)
        .iter()
        .map(|m| m.target_index)
        .collect();
    matched.sort_unstable();
    matched.dedup();
    let mut out: Vec<&(TargetSurface, Target)> = matched.into_iter().map(|i| fitting[i]).collect();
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

/// The map with its hand turned: C7.1 for C7.1~ and back.
fn mirror_of(map: MapRef<'_>) -> MapRef<'_> {
    MapRef {
        mirror: !map.mirror,
        ..map
    }
}

/// The model of a chiral map on one target: aligned in the map's own tiling, or failing that
/// in its mirror image's. Both failures are returned, the map's first.
pub fn build_chiral_with(
    map: MapRef,
    surface: &TargetSurface,
    target: &Target,
    options: ModelOptions,
) -> Result<ChiralModel, Vec<ModelError>> {
    let mut errors = Vec::new();
    for hand in [map, mirror_of(map)] {
        match build_with(hand, surface, target, options) {
            Ok(built) => {
                return Ok(ChiralModel {
                    built,
                    aligned_as: hand.name(),
                });
            }
            Err(e) => errors.push(e),
        }
        if past(options.search.deadline) {
            break;
        }
    }
    Err(errors)
}

/// [`build_chiral_with`] on the target `target_id`.
pub fn build_chiral_on_target(
    map: MapRef,
    target_id: &str,
    options: ModelOptions,
) -> Result<ChiralModel, Vec<ModelError>> {
    let (surface, target) = target_by_id(Catalogue::shipped(), target_id, &TargetLimits::default())
        .map_err(|e| vec![ModelError::Target(e)])?;
    build_chiral_with(map, &surface, &target, options)
}

/// The first model of a chiral map on its matched targets, with the targets that failed before
/// it. `progress` hears of each target before it is tried.
pub fn build_chiral(
    map: MapRef,
    options: ModelOptions,
    candidates: &[(TargetSurface, Target)],
    progress: &dyn Fn(TargetProgress),
) -> Result<(ChiralModel, Vec<Attempt>), NoModel> {
    let chiral = ChiralMap::build(map).map_err(|e| NoModel {
        error: ModelError::Chiral(e),
        attempts: Vec::new(),
    })?;
    let targets = matched_targets(&chiral, candidates);
    let mut attempts = Vec::new();
    let of = targets.len();
    for (i, (surface, target)) in targets.into_iter().enumerate() {
        if past(options.search.deadline) {
            attempts.push(Attempt {
                target: target.id.clone(),
                error: AttemptError::NotReached,
            });
            continue;
        }
        progress(TargetProgress {
            target: &target.id,
            place: i + 1,
            of,
        });
        match build_chiral_with(map, surface, target, options) {
            Ok(model) => return Ok((model, attempts)),
            Err(errors) => attempts.extend(errors.into_iter().map(|e| Attempt {
                target: target.id.clone(),
                error: AttemptError::Model(e),
            })),
        }
    }
    Err(NoModel {
        error: ModelError::NoTarget(map.name()),
        attempts,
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
