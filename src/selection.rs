//! Which of a map's space models is printed, and in which style: the policy every caller of a
//! print shares (`regmap build`, the gallery, the benchmarks, a library user).
//!
//! The mapping stage gives a map one model per target that aligns ([`build_candidates`]); here
//! they are ranked by how well they print (the clearance their edges leave, measured on the
//! decorated surface at print scale), judged before any boolean (a layout whose edges crowd
//! closer than the profile's tubes cannot pass), printed best first until one passes. When no
//! layout leaves room for the tubes at the profile's size, the map is printed larger, at the
//! smallest size from which one does, if the print still fits the profile's bed; when none fits
//! the bed, or every layout's print with tubes fails its checks, a tiled style is printed
//! painted instead.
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
use crate::fabricate::package::{
    Grown, LayoutChoice, SIZE_STEP, Timings, elapsed_ms, peak_memory_mib,
};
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
    /// No layout leaves room for the tubes at the profile's size: the map is printed larger.
    Grown(&'a Grown),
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
    /// The profile as printed: the request's, with `print.size` the size printed at.
    pub profile: Profile,
    /// Why the print is larger than the request's profile says (None when it is not).
    pub grown: Option<Grown>,
    /// The layout printed (None for a map of genus 0 or 1: its own tiling).
    pub layout: Option<LayoutChoice>,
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
/// the first target: often the plainest); larger than the profile's size when no layout has
/// room for the tubes there but one has within the bed; painted, for a tiled style, when none
/// has or when every layout with tubes fails.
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
        profile: request.profile.clone(),
        facts: &facts,
        style: request.style,
        grown: None,
        first_found_placed: false,
        prints: 0,
        timings,
        tell,
    };
    let mut layouts = printer.judge(models);
    let first = match layouts.first() {
        Some(layout) => printer.surface_of(&layout.built),
        None => {
            DecoratedSurface::for_map(&facts.name, request.profile.tessellation.face_subdivision)?
        }
    };
    printer.timings.surface_ms = elapsed_ms(started);
    printer.timings.peak_memory_mib.surface = peak_memory_mib();

    let kept = printer.print(&first)?;
    let mut kept = printer.try_others(kept, &mut layouts, targets.as_deref())?;
    if !kept.checks.passed && printer.paint_after_failing(&mut layouts) {
        kept = printer.print(&first)?;
        kept = printer.try_others(kept, &mut layouts, targets.as_deref())?;
    }
    let layout = kept.layout.map(|l| LayoutChoice {
        prints: printer.prints,
        ..l
    });
    let (timings, profile, grown) = (printer.timings, printer.profile, printer.grown);
    Ok(ChosenPrint {
        facts,
        hand: Hand::of(request.map),
        profile,
        grown,
        layout,
        fabrication: kept.fabrication,
        checks: kept.checks,
        timings,
    })
}

/// A layout at its place among those printed (the prints made are counted at the end).
fn placed(place: usize, built: &BuiltModel) -> LayoutChoice {
    LayoutChoice {
        target: built.target.id.clone(),
        place,
        prints: 0,
    }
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

/// How many layouts a grown print tries before it turns painted (where the profile may): a
/// print at twice the size takes about twice the time and memory, and in the maps of genus 4–17
/// tried (R4.1, R6.6′, R9.3, R9.5′, R10.18, R17.3) a grown print that passed did so on its first
/// or second layout.
const GROWN_TRIES: usize = 2;

/// How much larger than the smallest size its tubes fit from a map is grown: there the frame
/// is still tight, and R9.5′, whose tubes first fit without touching at 135 mm, had 4 frame
/// self-intersections and 40 triangles under the wall there, and passed at 150 mm.
pub const GROWTH_MARGIN: f64 = 1.1;

/// The size a print grows to when its tubes fit from `fits_from` mm: with [`GROWTH_MARGIN`],
/// rounded up to [`SIZE_STEP`] mm.
pub fn grown_size(fits_from: f64) -> f64 {
    step_up(fits_from * GROWTH_MARGIN)
}

/// `size` rounded up to a multiple of [`SIZE_STEP`] mm.
fn step_up(size: f64) -> f64 {
    (size / SIZE_STEP).ceil() * SIZE_STEP
}

/// The size, rounded up to [`SIZE_STEP`] mm, at which edges leaving `room` (tube radius per mm
/// of size) have room for tubes of `r_tube`: the same bound a layout is judged by.
fn size_for_room(room: f64, r_tube: f64) -> f64 {
    step_up(r_tube / room)
}

/// The largest size, in steps of [`SIZE_STEP`] mm, at which a surface's print fits the bed, its
/// sides along the bed's in the order of their lengths (a slicer turns the model as the user
/// likes); `margin` is what the balls add to each side. None when not even the smallest step
/// fits.
fn largest_in_bed(surface: &DecoratedSurface, bed: [f64; 3], margin: f64) -> Option<f64> {
    let bounds = surface.mesh.bounding_box()?;
    let longest = bounds.longest_side().max(DIVISOR_FLOOR);
    let mut bed = bed;
    bed.sort_by(f64::total_cmp);
    let fits = |size: f64| {
        // The fit puts the longest side, balls included, at `size`: the surface gets size less
        // the balls' margin, and each other side that in proportion, plus the margin.
        let mut sides = bounds
            .size()
            .map(|d| (d / longest * (size - margin) + margin).min(size));
        sides.sort_by(f64::total_cmp);
        sides.iter().zip(bed).all(|(side, room)| *side <= room)
    };
    let steps = (bed[2] / SIZE_STEP).floor() as u32;
    (1..=steps)
        .rev()
        .map(|k| f64::from(k) * SIZE_STEP)
        .find(|size| fits(*size))
}

/// The first multiple of [`SIZE_STEP`] mm above `size`.
fn next_step(size: f64) -> f64 {
    ((size / SIZE_STEP).floor() + 1.0) * SIZE_STEP
}

/// The smallest size in steps of [`SIZE_STEP`] mm from `least` to `most` at which `passes`,
/// found by bisection: what touches at a size touches at every smaller one (the tubes keep
/// their radius while the model grows). None when it does not pass even at `most`.
fn smallest_passing(least: f64, most: f64, passes: impl Fn(f64) -> bool) -> Option<f64> {
    if most < least || !passes(most) {
        return None;
    }
    // `lo` is not known to pass, `hi` passes.
    let (mut lo, mut hi) = (least - SIZE_STEP, most);
    while hi - lo > SIZE_STEP * 1.5 {
        let mid = lo + ((hi - lo) / SIZE_STEP / 2.0).floor() * SIZE_STEP;
        if passes(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// A layout to print, with why it cannot pass when that is known before any boolean.
struct Layout {
    built: BuiltModel,
    hopeless: Option<String>,
}

/// A print and its checks, and the layout it is of once that is known.
struct Printed {
    fabrication: Fabrication,
    checks: FabricationReport,
    layout: Option<LayoutChoice>,
}

/// The state of one map's print: the size and style chosen so far and the time spent.
struct Printer<'a> {
    request: &'a PrintRequest<'a>,
    /// The request's profile, with the size chosen.
    profile: Profile,
    facts: &'a MapFacts,
    style: Option<Style>,
    grown: Option<Grown>,
    /// Whether the first layout found was put among the layouts.
    first_found_placed: bool,
    /// The prints made so far.
    prints: usize,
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
            self.profile.colours.limit as usize,
        )
    }

    /// The layout with its score: measured here when the ranking had none to compare (one
    /// model), once, since judging asks for its room at each size tried.
    fn scored(&self, mut built: BuiltModel) -> BuiltModel {
        if built.score.is_none() {
            built.score = Some(clearance_score(&built.model, (self.facts.p, self.facts.q)));
        }
        built
    }

    /// The widest tube radius a layout's edges leave room for, per mm of print size.
    fn room(&self, built: &BuiltModel) -> f64 {
        built
            .score
            .unwrap_or_else(|| clearance_score(&built.model, (self.facts.p, self.facts.q)))
            .clearance
    }

    /// Why a layout cannot pass, seen before any boolean: scaled to the whole print size (more
    /// than its surface gets), its edges leave less room than the tubes; or, at the scale it
    /// prints at, its tubes and balls touch where the map's edges and vertices do not (a handle
    /// the frame must not have).
    fn hopeless(&self, built: &BuiltModel) -> Option<String> {
        let profile = &self.profile;
        if self.style.unwrap_or(profile.print.style) == Style::Painted {
            return None;
        }
        let room = self.room(built) * profile.print.size;
        if room < profile.wire.tube_radius {
            return Some(format!(
                "its edges leave room for tubes of r = {room:.2} mm at most"
            ));
        }
        self.touches_at(&self.surface_of(built), profile.print.size)
    }

    /// Where a surface's tubes and balls would touch, printed at `size`, as the map's edges and
    /// vertices do not (None: nowhere).
    fn touches_at(&self, surface: &DecoratedSurface, size: f64) -> Option<String> {
        let mut profile = self.profile.clone();
        profile.print.size = size;
        let scale = print_scale(surface, &profile, self.style);
        let wire = &profile.wire;
        FrameTouches::of(surface, scale, wire.tube_radius, wire.ball_radius).summary()
    }

    /// The layouts judged, those that can pass first (each kind in the ranking's order). When
    /// none can pass at the profile's size, the print grows ([`Printer::grow`]); when it cannot,
    /// a tiled style in a colour profile turns painted.
    fn judge(&mut self, models: Vec<BuiltModel>) -> Vec<Layout> {
        let models: Vec<BuiltModel> = models.into_iter().map(|b| self.scored(b)).collect();
        let none_can_pass = |v: &[Option<String>]| !v.is_empty() && v.iter().all(Option::is_some);
        let mut verdicts: Vec<Option<String>> = models.iter().map(|b| self.hopeless(b)).collect();
        if none_can_pass(&verdicts)
            && let Some(why) = verdicts.first().and_then(Option::as_ref)
            && let Some(grown) = self.grow(&models, why)
        {
            let at_size = self.profile.print.size;
            self.profile.print.size = grown.to;
            let grown_verdicts: Vec<_> = models.iter().map(|b| self.hopeless(b)).collect();
            if none_can_pass(&grown_verdicts) {
                self.profile.print.size = at_size;
            } else {
                (self.tell)(PrintEvent::Grown(&grown));
                self.grown = Some(grown);
                verdicts = grown_verdicts;
            }
        }
        if self.may_paint_instead()
            && none_can_pass(&verdicts)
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

    /// The size to grow to: for the layout that can pass at the smallest size (its edges leave
    /// room for the tubes and its frame touches nowhere the map does not), that size with
    /// [`GROWTH_MARGIN`], in steps of [`SIZE_STEP`] mm, where the print fits the profile's bed;
    /// None without a bed, or when no layout's does. `why` is why the best layout cannot pass
    /// at the profile's size.
    fn grow(&self, models: &[BuiltModel], why: &str) -> Option<Grown> {
        let bed = self.profile.print.bed?;
        let from = self.profile.print.size;
        let r_tube = self.profile.wire.tube_radius;
        let mut order: Vec<(f64, &BuiltModel)> = models
            .iter()
            .map(|built| (self.room(built), built))
            .filter(|(room, _)| *room > 0.0)
            .map(|(room, built)| (size_for_room(room, r_tube).max(next_step(from)), built))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(f64, f64)> = None;
        for (least, built) in order {
            // A layout whose room asks for a size at least the one found cannot do better.
            let below = best.map_or(f64::INFINITY, |(fits_from, _)| fits_from - SIZE_STEP);
            if least > below {
                break;
            }
            let surface = self.surface_of(built);
            let Some(most) = largest_in_bed(&surface, bed, 2.0 * self.profile.wire.ball_radius)
            else {
                continue;
            };
            let passes = |size: f64| self.touches_at(&surface, size).is_none();
            let Some(fits_from) = smallest_passing(least, most.min(below), passes) else {
                continue;
            };
            let to = grown_size(fits_from);
            if to <= most {
                best = Some((fits_from, to));
            }
        }
        let (fits_from, to) = best?;
        Some(Grown {
            from,
            fits_from,
            to,
            why: why.to_string(),
        })
    }

    /// Whether a print may turn painted when it cannot have tubes: no style was asked for, and
    /// the profile's is of coloured tiles.
    fn may_paint_instead(&self) -> bool {
        let tiled = matches!(self.profile.print.style, Style::Shell | Style::Solid);
        self.style.is_none() && tiled && self.profile.colours.limit > 1
    }

    /// After a print with tubes failed on every layout (grown or not), the painted print at the
    /// profile's size, where the profile may paint instead: every layout again, none hopeless.
    /// Its tubes can have room and still fail: C11.2′'s frame on a dihedron of 40 faces crossed
    /// itself 2460 times. Returns whether the print turned painted.
    fn paint_after_failing(&mut self, layouts: &mut [Layout]) -> bool {
        if !self.may_paint_instead() {
            return false;
        }
        let why = match self.grown.take() {
            Some(grown) => {
                self.profile.print.size = grown.from;
                format!(
                    "grown to {} mm, the size its tubes fit from, no layout passes its checks",
                    grown.to
                )
            }
            None => "no layout passes its checks with tubes".to_string(),
        };
        (self.tell)(PrintEvent::Painted { best: &why });
        self.style = Some(Style::Painted);
        for layout in layouts.iter_mut() {
            layout.hopeless = None;
        }
        true
    }

    /// Bodies and checks of one surface, timed.
    fn print(&mut self, surface: &DecoratedSurface) -> Result<Printed, SelectionError> {
        let profile = &self.profile;
        let started = Instant::now();
        let fabrication = fabricate(surface, profile, self.style)?;
        self.prints += 1;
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
            layout: None,
        })
    }

    /// After the first layout's print, the others in turn until one passes (a grown print: at
    /// most [`GROWN_TRIES`] in all).
    fn try_others(
        &mut self,
        mut kept: Printed,
        layouts: &mut Vec<Layout>,
        targets: Option<&[TargetOnSurface]>,
    ) -> Result<Printed, SelectionError> {
        let Some(first) = layouts.first() else {
            return Ok(kept);
        };
        self.tried(1, &first.built, &kept.checks);
        kept.layout = Some(placed(1, &first.built));
        if let (false, Some(targets)) = (kept.checks.passed, targets) {
            self.put_first_found_next(layouts, targets);
        }
        let mut printed = 1;
        for (k, layout) in layouts.iter().enumerate().skip(1) {
            if kept.checks.passed || (self.grown.is_some() && printed == GROWN_TRIES) {
                break;
            }
            let target = layout.built.target.id.as_str();
            if let Some(why) = &layout.hopeless {
                (self.tell)(PrintEvent::Skipped {
                    place: k + 1,
                    target,
                    why,
                });
                continue;
            }
            let other = self.print(&self.surface_of(&layout.built))?;
            printed += 1;
            self.tried(k + 1, &layout.built, &other.checks);
            if other.checks.passed {
                kept = Printed {
                    layout: Some(placed(k + 1, &layout.built)),
                    ..other
                };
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
    /// is the best one, goes second, before the other ranked layouts: the plainest often prints
    /// where the best-scored does not. Once per print: a second round (painted after growing)
    /// finds it in place.
    fn put_first_found_next(&mut self, layouts: &mut Vec<Layout>, targets: &[TargetOnSurface]) {
        if std::mem::replace(&mut self.first_found_placed, true) {
            return;
        }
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
            let mut rest = layouts.split_off(1);
            rest.retain(|l| !same(&l.built, &found));
            if !same(&layouts[0].built, &found) {
                let hopeless = self.hopeless(&found);
                rest.insert(
                    0,
                    Layout {
                        built: found,
                        hopeless,
                    },
                );
            }
            layouts.append(&mut rest);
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

    /// The bisection finds the first size that passes, for every threshold on the grid of
    /// sizes, below, inside and beyond the range, and asks no size twice.
    #[test]
    fn smallest_passing_finds_the_threshold() {
        for least in [15.0, 100.0, 105.0] {
            for steps in 0..12 {
                let most = least + f64::from(steps) * SIZE_STEP;
                for k in -2..16 {
                    let threshold = least + f64::from(k) * SIZE_STEP;
                    let asked = std::cell::RefCell::new(Vec::new());
                    let found = smallest_passing(least, most, |size| {
                        asked.borrow_mut().push(size);
                        size >= threshold
                    });
                    let expected = (threshold <= most).then(|| threshold.max(least));
                    assert_eq!(found, expected, "least {least} most {most} at {threshold}");
                    let mut asked = asked.into_inner();
                    let n = asked.len();
                    asked.sort_by(f64::total_cmp);
                    asked.dedup();
                    assert_eq!(asked.len(), n, "asked twice: {asked:?}");
                }
            }
        }
    }

    /// Sizes grow to round steps: the smallest multiple of the step at which a room fits the
    /// tubes, and the next step above a size.
    #[test]
    fn grown_sizes_are_the_first_steps_that_fit() {
        for room in [0.003, 0.0101, 0.02, 0.05] {
            let size = size_for_room(room, 1.6);
            assert_eq!(size % SIZE_STEP, 0.0, "{size}");
            assert!(room * size >= 1.6 - 1e-9, "{room}: {size}");
            assert!(room * (size - SIZE_STEP) < 1.6, "{room}: {size}");
        }
        assert_eq!(next_step(100.0), 105.0);
        assert_eq!(next_step(47.0), 50.0);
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
