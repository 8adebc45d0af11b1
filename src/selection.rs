//! Which of a map's space models is printed, and in which style: the policy every caller of a
//! print shares (`regmap build`, the gallery, the benchmarks, a library user).
//!
//! The mapping stage gives a map one model per target that aligns ([`build_candidates`]); here
//! they are ranked by how well they print (the clearance their edges leave, measured on the
//! decorated surface at print scale), judged before any boolean (a layout whose edges crowd
//! closer than the profile's tubes cannot pass), printed best first until one passes, and,
//! when no layout leaves room for a tiled style's tubes, printed painted instead.
//!
//! A chiral map's models come from its matched targets, in both hands' tilings
//! ([`crate::mapping::chiral::chiral_candidates`]), each turned into the hand its name says; from
//! there they are ranked and printed like any other map's.

use crate::catalog::MapRef;
use crate::chiral::{ChiralError, ChiralMap};
use crate::clearance::{Clearance, FrameTouches};
use crate::decorated::{DecoratedError, DecoratedSurface};
use crate::fabricate::bodies::{FabricateError, Fabrication, fabricate, print_scale};
use crate::fabricate::drain::Drainage;
use crate::fabricate::package::{Timings, elapsed_ms, peak_memory_mib};
use crate::fabricate::profile::{Profile, Style};
use crate::fabricate::report::FabricationReport;
use crate::mapping::chiral::{Hand, chiral_candidates, in_hand};
use crate::mapping::model::{
    Attempt, AttemptError, BuiltModel, LayoutScore, ModelError, ModelOptions, NoModel,
    TargetOnSurface, TargetProgress, build_candidates, ranked_layouts, targets_of_genus,
};
use crate::mapping::{MappingError, SpaceModel};
use crate::regular::MapFacts;
use crate::tolerance::DIVISOR_FLOOR;
use crate::verify::ExpectedMap;
use std::time::Instant;
use thiserror::Error;

/// A layout's score with the clearance measured on its decorated surface (most of a second for
/// a model of 30k triangles): the widest tube over the longest side, with the angles of
/// [`LayoutScore::angles`].
pub fn clearance_score(model: &SpaceModel, (p, q): (u32, u32)) -> LayoutScore {
    let decorated = DecoratedSurface::from_space_model("", 0, (p, q), model, 1);
    let longest = decorated
        .mesh
        .bounding_box()
        .map_or(0.0, |b| b.longest_side())
        .max(DIVISOR_FLOOR);
    LayoutScore {
        clearance: Clearance::of(&decorated).max_tube_radius() / longest,
        ..LayoutScore::angles(model, q)
    }
}

/// A map's models, best layout first.
pub struct Ranked {
    /// The models, best first (never empty), each with its score when there were several.
    pub models: Vec<BuiltModel>,
    /// The targets that gave no model before the best one's target, in the order tried.
    pub attempts: Vec<Attempt>,
}

/// The models of up to `options.targets` targets ranked by [`clearance_score`], best first, with
/// the failures met before the best one's target (a chiral map's: see [`chiral_in_hand`]).
/// `progress` hears of each target before it is tried.
pub fn build_ranked(
    map: MapRef,
    options: ModelOptions,
    targets: &[TargetOnSurface],
    progress: &dyn Fn(TargetProgress),
) -> Result<Ranked, NoModel> {
    if map.is_chiral() {
        return chiral_in_hand(map, options, targets, progress);
    }
    let found = build_candidates(map, options, targets, progress)?;
    let tagged = found
        .models
        .into_iter()
        .map(|c| (c.built, c.failed_before))
        .collect();
    let ranked = rank_by_clearance(map, tagged);
    let failed_before = ranked.first().map_or(0, |(_, failed)| *failed);
    let models = ranked.into_iter().map(|(built, _)| built).collect();
    // The failures met before the kept model's target, as when it was the first.
    let mut attempts = found.attempts;
    attempts.truncate(failed_before);
    Ok(Ranked { models, attempts })
}

/// A chiral map's models (up to `options.targets`, from both hands' tilings, see
/// [`chiral_candidates`]), each reflected in space where the layout drew the mirror image and
/// proved in the hand its name says (outward normal), ranked by [`clearance_score`]: a print
/// must carry the map its name says, not its mirror image.
fn chiral_in_hand(
    map: MapRef,
    options: ModelOptions,
    targets: &[TargetOnSurface],
    progress: &dyn Fn(TargetProgress),
) -> Result<Ranked, NoModel> {
    let found = chiral_candidates(map, options, targets, progress)?;
    let expected = ChiralMap::build(map)
        .and_then(|c| ExpectedMap::of_chiral(&c))
        .map_err(|e| NoModel {
            error: e.into(),
            attempts: Vec::new(),
        })?;
    let mut attempts = found.attempts;
    let mut tagged = Vec::new();
    for mut candidate in found.models {
        let (model, proof) = in_hand(std::mem::take(&mut candidate.built.model), &expected);
        if proof.is_proof() {
            candidate.built.model = model;
            tagged.push((candidate.built, ()));
        } else {
            let why = MappingError::NotProved(proof.problems.join("; "));
            attempts.push(Attempt {
                target: candidate.built.target.id.clone(),
                error: AttemptError::Model(ModelError::Mapping(why)),
            });
        }
    }
    if tagged.is_empty() {
        return Err(NoModel {
            error: ModelError::NoTarget(map.name()),
            attempts,
        });
    }
    let models = rank_by_clearance(map, tagged)
        .into_iter()
        .map(|(built, ())| built)
        .collect();
    Ok(Ranked { models, attempts })
}

/// Built models ranked by [`clearance_score`], best first, each carrying its score when there
/// were several; `tag` rides along with its model.
fn rank_by_clearance<T: Sync>(map: MapRef, models: Vec<(BuiltModel, T)>) -> Vec<(BuiltModel, T)> {
    let tagged = models
        .into_iter()
        .map(|(mut built, tag)| {
            let model = std::mem::take(&mut built.model);
            ((built, tag), model)
        })
        .collect();
    ranked_layouts(tagged, |m| clearance_score(m, map.pq()))
        .into_iter()
        .map(|((built, tag), model, score)| {
            let built = BuiltModel {
                model,
                score,
                ..built
            };
            (built, tag)
        })
        .collect()
}

/// The best layout over the given targets (those of the map's genus, largest H first), with
/// the failures met before its target.
pub fn build_on_some_target(
    map: MapRef,
    options: ModelOptions,
    targets: &[TargetOnSurface],
) -> Result<(BuiltModel, Vec<Attempt>), NoModel> {
    let mut ranked = build_ranked(map, options, targets, &|_| {})?;
    Ok((ranked.models.swap_remove(0), ranked.attempts))
}

/// What to print: a map, a profile, and which of its space models (genus ≥ 2).
pub struct PrintRequest<'a> {
    /// The map.
    pub map: MapRef<'a>,
    /// The print profile.
    pub profile: &'a Profile,
    /// The body style, overriding the profile's.
    pub style: Option<Style>,
    /// How the space models are built.
    pub options: ModelOptions,
    /// Only this target (genus ≥ 2); None: every target of the map's genus.
    pub target: Option<&'a str>,
}

/// What [`print_map`] tells its caller as it goes.
pub enum PrintEvent<'a> {
    /// A target about to be tried for a space model.
    Target(TargetProgress<'a>),
    /// No layout leaves room for the tiled style's tubes (`best` says why for the best one):
    /// the map is printed painted instead.
    Painted {
        /// Why the best layout cannot have tubes.
        best: &'a str,
    },
    /// The sealed cavities of a print and what became of them.
    Drainage(&'a Drainage),
    /// Layout `place` (from 1) was printed and checked.
    Tried {
        /// The layout's place in the order tried.
        place: usize,
        /// Its target's id.
        target: &'a str,
        /// Its checks.
        checks: &'a FabricationReport,
    },
    /// Layout `place` was not printed: it cannot pass, for the reason given.
    Skipped {
        /// The layout's place in the order tried.
        place: usize,
        /// Its target's id.
        target: &'a str,
        /// Why it cannot pass.
        why: &'a str,
    },
}

/// The print chosen for a map: the first that passed, or the best layout's when none did.
pub struct ChosenPrint {
    /// The map's facts.
    pub facts: MapFacts,
    /// Which of a chiral map's mirror pair the print carries (None for a reflexible map).
    pub hand: Option<Hand>,
    /// The bodies.
    pub fabrication: Fabrication,
    /// Their checks.
    pub checks: FabricationReport,
    /// Time and peak memory of each stage, over every layout tried.
    pub timings: Timings,
}

/// Why a map could not be printed at all (a print that fails a check is no error: it is
/// returned for inspection).
#[derive(Debug, Error)]
pub enum SelectionError {
    /// The map's group (flags, or a chiral map's darts) could not be enumerated.
    #[error(transparent)]
    Group(#[from] ChiralError),
    /// A target was named for a map of genus 0 or 1, which prints from its own tiling.
    #[error(
        "--target: {map} has genus {genus}, printed from its own tiling; targets are for maps \
         of genus 2 and more"
    )]
    TargetOnOwnTiling {
        /// The map's name.
        map: String,
        /// Its genus.
        genus: u32,
    },
    /// The target named is not among those of the map's genus.
    #[error(
        "--target {id}: no target of genus {genus} has this id; `regmap targets --genus {genus}` \
         lists them"
    )]
    UnknownTarget {
        /// The id given.
        id: String,
        /// The map's genus.
        genus: u32,
    },
    /// No target gave the map a space model.
    #[error("{map} has no space model: {}", no.error)]
    NoModel {
        /// The map's name.
        map: String,
        /// Why, target by target.
        no: NoModel,
    },
    /// A genus-0 or genus-1 map's own surface could not be made.
    #[error(transparent)]
    Surface(#[from] DecoratedError),
    /// The bodies could not be built.
    #[error(transparent)]
    Fabricate(#[from] FabricateError),
}

impl SelectionError {
    /// Whether the request itself was at fault (a name, a target, a map without a model),
    /// rather than the work.
    pub fn is_input(&self) -> bool {
        !matches!(
            self,
            SelectionError::Group(_) | SelectionError::Fabricate(_)
        )
    }
}

/// Builds and checks the print of a map: for genus ≥ 2 its layouts best first until one passes
/// (those that cannot pass skipped), after the best the first layout found (one alignment on
/// the first target: often the plainest); painted when no layout has room for a tiled style's
/// tubes.
pub fn print_map(
    request: &PrintRequest,
    tell: &dyn Fn(PrintEvent),
) -> Result<ChosenPrint, SelectionError> {
    let mut timings = Timings::default();
    let started = Instant::now();
    let facts = MapFacts::of(request.map)?;
    timings.group_ms = elapsed_ms(started);
    timings.peak_memory_mib.group = peak_memory_mib();

    let started = Instant::now();
    let targets = targets_for(request)?;
    let models = match &targets {
        Some(targets) => {
            build_ranked(request.map, request.options, targets, &|p| {
                tell(PrintEvent::Target(p))
            })
            .map_err(|no| SelectionError::NoModel {
                map: request.map.name(),
                no,
            })?
            .models
        }
        None => Vec::new(),
    };
    let mut printer = Printer {
        request,
        facts: &facts,
        style: request.style,
        timings,
        tell,
    };
    let layouts = printer.judge(models);
    let first = match layouts.first() {
        Some(layout) => printer.surface_of(&layout.built),
        None => {
            DecoratedSurface::for_map(&facts.name, request.profile.tessellation.face_subdivision)?
        }
    };
    printer.timings.surface_ms = elapsed_ms(started);
    printer.timings.peak_memory_mib.surface = peak_memory_mib();

    let kept = printer.print(&first)?;
    let kept = printer.try_others(kept, layouts, targets.as_deref())?;
    let timings = printer.timings;
    Ok(ChosenPrint {
        facts,
        hand: Hand::of(request.map),
        fabrication: kept.fabrication,
        checks: kept.checks,
        timings,
    })
}

/// The targets a print's models come from: None for a map of genus 0 or 1 (its own tiling);
/// every target of its genus, or the one named.
fn targets_for(request: &PrintRequest) -> Result<Option<Vec<TargetOnSurface>>, SelectionError> {
    let map = request.map;
    match map.genus() {
        genus @ (0 | 1) => match request.target {
            Some(_) => Err(SelectionError::TargetOnOwnTiling {
                map: map.name(),
                genus,
            }),
            None => Ok(None),
        },
        genus => {
            let mut targets = targets_of_genus(genus as i64);
            if let Some(id) = request.target {
                targets.retain(|(_, t)| t.id == id);
                if targets.is_empty() {
                    return Err(SelectionError::UnknownTarget {
                        id: id.to_string(),
                        genus,
                    });
                }
            }
            Ok(Some(targets))
        }
    }
}

/// A layout to print, with why it cannot pass when that is known before any boolean.
struct Layout {
    built: BuiltModel,
    hopeless: Option<String>,
}

/// A print and its checks.
struct Printed {
    fabrication: Fabrication,
    checks: FabricationReport,
}

/// The state of one map's print: the style chosen so far and the time spent.
struct Printer<'a> {
    request: &'a PrintRequest<'a>,
    facts: &'a MapFacts,
    style: Option<Style>,
    timings: Timings,
    tell: &'a dyn Fn(PrintEvent),
}

impl Printer<'_> {
    fn surface_of(&self, built: &BuiltModel) -> DecoratedSurface {
        DecoratedSurface::from_space_model(
            &self.facts.name,
            self.request.map.genus(),
            (self.facts.p, self.facts.q),
            &built.model,
            self.request.profile.colours.limit as usize,
        )
    }

    /// Why a layout cannot pass, seen before any boolean: scaled to the whole print size (more
    /// than its surface gets), its edges leave less room than the tubes; or, at the scale it
    /// prints at, its tubes and balls touch where the map's edges and vertices do not (a handle
    /// the frame must not have).
    fn hopeless(&self, built: &BuiltModel) -> Option<String> {
        let profile = self.request.profile;
        if self.style.unwrap_or(profile.print.style) == Style::Painted {
            return None;
        }
        let (r_tube, r_ball) = (profile.wire.tube_radius, profile.wire.ball_radius);
        let room = built
            .score
            .unwrap_or_else(|| clearance_score(&built.model, (self.facts.p, self.facts.q)))
            .clearance;
        if room * profile.print.size < r_tube {
            return Some(format!(
                "its edges leave room for tubes of r = {:.2} mm at most",
                room * profile.print.size
            ));
        }
        let surface = self.surface_of(built);
        let scale = print_scale(&surface, profile, self.style);
        FrameTouches::of(&surface, scale, r_tube, r_ball).summary()
    }

    /// The layouts judged, those that can pass first (each kind in the ranking's order); when
    /// none has room for a tiled style's tubes in a colour profile, the style turns painted.
    fn judge(&mut self, models: Vec<BuiltModel>) -> Vec<Layout> {
        let profile = self.request.profile;
        let mut verdicts: Vec<Option<String>> = models.iter().map(|b| self.hopeless(b)).collect();
        let tiled =
            self.style.is_none() && matches!(profile.print.style, Style::Shell | Style::Solid);
        if tiled
            && profile.colours.limit > 1
            && verdicts.iter().all(Option::is_some)
            && let Some(why) = verdicts.first().and_then(Option::as_ref)
        {
            (self.tell)(PrintEvent::Painted { best: why });
            self.style = Some(Style::Painted);
            verdicts = vec![None; models.len()];
        }
        let mut layouts: Vec<Layout> = models
            .into_iter()
            .zip(verdicts)
            .map(|(built, hopeless)| Layout { built, hopeless })
            .collect();
        layouts.sort_by_key(|l| l.hopeless.is_some());
        layouts
    }

    /// Bodies and checks of one surface, timed.
    fn print(&mut self, surface: &DecoratedSurface) -> Result<Printed, SelectionError> {
        let profile = self.request.profile;
        let started = Instant::now();
        let fabrication = fabricate(surface, profile, self.style)?;
        self.timings.bodies_ms += elapsed_ms(started);
        self.timings.peak_memory_mib.bodies = peak_memory_mib();
        let started = Instant::now();
        (self.tell)(PrintEvent::Drainage(&fabrication.drainage));
        let checks = FabricationReport::of(&fabrication, profile);
        self.timings.checks_ms += elapsed_ms(started);
        self.timings.peak_memory_mib.checks = peak_memory_mib();
        Ok(Printed {
            fabrication,
            checks,
        })
    }

    /// After the first layout's print, the others in turn until one passes.
    fn try_others(
        &mut self,
        mut kept: Printed,
        layouts: Vec<Layout>,
        targets: Option<&[TargetOnSurface]>,
    ) -> Result<Printed, SelectionError> {
        let mut layouts = layouts.into_iter();
        let Some(first) = layouts.next() else {
            return Ok(kept);
        };
        self.tried(1, &first.built, &kept.checks);
        let mut rest: Vec<Layout> = layouts.collect();
        if let (false, Some(targets)) = (kept.checks.passed, targets) {
            self.put_first_found_next(&first.built, &mut rest, targets);
        }
        for (k, layout) in rest.iter().enumerate() {
            if kept.checks.passed {
                break;
            }
            let target = layout.built.target.id.as_str();
            if let Some(why) = &layout.hopeless {
                (self.tell)(PrintEvent::Skipped {
                    place: k + 2,
                    target,
                    why,
                });
                continue;
            }
            let other = self.print(&self.surface_of(&layout.built))?;
            self.tried(k + 2, &layout.built, &other.checks);
            if other.checks.passed {
                kept = other;
            }
        }
        Ok(kept)
    }

    fn tried(&self, place: usize, built: &BuiltModel, checks: &FabricationReport) {
        (self.tell)(PrintEvent::Tried {
            place,
            target: &built.target.id,
            checks,
        });
    }

    /// The first layout found (one alignment on the first target that gives a model), unless it
    /// is the best one, goes before the other ranked layouts: the plainest often prints where
    /// the best-scored does not.
    fn put_first_found_next(
        &mut self,
        best: &BuiltModel,
        rest: &mut Vec<Layout>,
        targets: &[TargetOnSurface],
    ) {
        let started = Instant::now();
        let first_found = ModelOptions {
            alignments: 1,
            targets: 1,
            ..self.request.options
        };
        let same = |a: &BuiltModel, b: &BuiltModel| {
            a.target.id == b.target.id && a.alignment.polygon == b.alignment.polygon
        };
        if let Ok((found, _)) = build_on_some_target(self.request.map, first_found, targets) {
            rest.retain(|l| !same(&l.built, &found));
            if !same(best, &found) {
                let hopeless = self.hopeless(&found);
                rest.insert(
                    0,
                    Layout {
                        built: found,
                        hopeless,
                    },
                );
            }
        }
        self.timings.surface_ms += elapsed_ms(started);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::mapping::model::build_with;
    use crate::regular::RegularMap;
    use crate::verify::verify;

    fn score(map: MapRef, built: &BuiltModel) -> LayoutScore {
        let expected = ExpectedMap::of(&RegularMap::build(map).unwrap());
        assert!(
            verify(&built.model.cells, &expected).is_proof(),
            "{}",
            map.name()
        );
        clearance_score(&built.model, map.pq())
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
            let ranked = build_ranked(map, options(1, 4), &targets, &|_| {}).unwrap();
            let scores: Vec<LayoutScore> = ranked.models.iter().map(|b| score(map, b)).collect();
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
}
