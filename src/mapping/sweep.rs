//! The sweeps over a map's targets (docs/design.md §9): which target is tried with which search,
//! in what order, and which are tried again. Every map goes through them, reflexible or chiral;
//! a reflexible map tries each fitting target once, a chiral map each matched target in both
//! hands (its own tiling and its mirror image's, [`super::chiral`]).
//!
//! A first sweep gives every try the shorter search: one that will not align can take half a
//! minute at the full node count (R3.10's eight dihedron-2 targets, before its tetrahedron target
//! aligns in a second; C11.1's 104 tries, each hand on 52 matched targets). Only if no try gave a
//! model does a farther sweep retry those that might close or map farther out, and then those
//! that ran out of nodes get the full search, in order, until one gives a model.

use super::model::{
    Attempt, AttemptError, Candidate, Candidates, ModelError, ModelOptions, NEAR_RADIUS, NoModel,
    TargetProgress, build_matched, farther_may_help, first_radius_beyond,
};
use crate::align::{FailureReason, SearchLimits};
use crate::allowance::past;
use crate::catalog::MapRef;
use crate::group::Subgroup;
use crate::target::{Target, TargetSurface};

/// Search nodes for each try in the first sweep.
pub const FIRST_SWEEP_NODES: u64 = 200_000;

/// One thing a sweep tries: a map (for a chiral map, one of its two hands) on one target.
#[derive(Clone, Copy)]
pub struct Try<'t> {
    /// The map as aligned: a reflexible map, or one hand of a chiral one.
    pub map: MapRef<'t>,
    /// The target's surface.
    pub surface: &'t TargetSurface,
    /// The target.
    pub target: &'t Target,
    /// The target's place among the targets that fit the map, from 0.
    pub place: usize,
}

/// What rules a try out before any search: Ok with the matching subgroup classes of H_S to
/// transport alignments from (none: search only), or why it cannot align.
pub type Screen<'s> = dyn FnMut(&Try) -> Result<Vec<Subgroup>, AttemptError> + 's;

/// Up to `options.targets` models of `map` from `tries`, unranked, with the tries that gave
/// none, by the sweeps this module describes. `of` is the number of targets that fit the map,
/// for the progress, which hears of each try before it runs.
pub fn sweep(
    map: MapRef,
    tries: &[Try],
    screen: &mut Screen,
    options: ModelOptions,
    of: usize,
    progress: &dyn Fn(TargetProgress),
) -> Result<Candidates, NoModel> {
    let sweep = Sweep { of, progress };
    let mut tally = Tally::default();
    let retries = sweep.first(tries, screen, &SweepOptions::of(options), &mut tally);
    if let (true, Some(farther)) = (tally.built.is_empty(), retries.farther) {
        sweep.retry(retries.beyond, farther, &mut tally);
    }
    if tally.built.is_empty() {
        sweep.retry(retries.out_of_nodes, options, &mut tally);
    }
    if tally.built.is_empty() {
        return Err(NoModel {
            error: ModelError::NoTarget(map.name()),
            attempts: tally.failures,
        });
    }
    Ok(Candidates {
        models: tally.built,
        attempts: tally.failures,
    })
}

/// The options of the first sweep and of the farther one.
struct SweepOptions {
    /// As asked.
    full: ModelOptions,
    /// The first sweep's: at most [`FIRST_SWEEP_NODES`] nodes, and no farther than
    /// [`NEAR_RADIUS`] (or the search radius asked, if larger).
    shorter: ModelOptions,
    /// The farther sweep's, where the first stopped short of the radius asked for.
    farther: Option<ModelOptions>,
}

impl SweepOptions {
    /// The sweeps' options for a search asked with `options` (see the module's first lines).
    fn of(options: ModelOptions) -> SweepOptions {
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
        // Where the first sweep stopped short of the radius asked for, a farther sweep retries
        // the tries that might close or map farther out.
        let farther =
            first_radius_beyond(&options, shorter.max_radius).map(|radius| ModelOptions {
                search: SearchLimits {
                    radius,
                    ..shorter.search
                },
                max_radius: options.max_radius,
                ..shorter
            });
        SweepOptions {
            full: options,
            shorter,
            farther,
        }
    }

    fn more_nodes(&self) -> bool {
        self.shorter.search.max_nodes < self.full.search.max_nodes
    }
}

/// The models built so far, each with the number of failures met before it, and the failures.
#[derive(Default)]
struct Tally {
    built: Vec<Candidate>,
    failures: Vec<Attempt>,
}

impl Tally {
    fn fail(&mut self, t: &Target, error: AttemptError) {
        self.failures.push(Attempt {
            target: t.id.clone(),
            error,
        });
    }
}

/// The tries a first sweep leaves for later sweeps.
struct Retries<'t> {
    /// Those that might align farther out, with the farther sweep's options.
    beyond: Vec<Retry<'t>>,
    farther: Option<ModelOptions>,
    /// Those that ran out of nodes.
    out_of_nodes: Vec<Retry<'t>>,
}

/// A try made again after the first sweep.
#[derive(Clone, Copy)]
struct Retry<'t> {
    again: Try<'t>,
    /// Where its failure is in the tally's failures.
    failure_at: usize,
}

/// The sweeps of [`sweep`] over the tries.
struct Sweep<'p> {
    /// The number of fitting targets, for the progress.
    of: usize,
    progress: &'p dyn Fn(TargetProgress),
}

impl Sweep<'_> {
    fn announce(&self, t: &Try) {
        (self.progress)(TargetProgress {
            target: &t.target.id,
            place: t.place + 1,
            of: self.of,
        });
    }

    /// Every try with the shorter search, until `options.targets` gave a model; returns those
    /// worth a later sweep.
    fn first<'t>(
        &self,
        tries: &[Try<'t>],
        screen: &mut Screen,
        sweeps: &SweepOptions,
        tally: &mut Tally,
    ) -> Retries<'t> {
        let (options, shorter) = (sweeps.full, sweeps.shorter);
        let more_nodes = sweeps.more_nodes();
        let mut retries = Retries {
            beyond: Vec::new(),
            farther: sweeps.farther,
            out_of_nodes: Vec::new(),
        };
        for t in tries {
            if past(options.search.deadline) {
                tally.fail(t.target, AttemptError::NotReached);
                continue;
            }
            self.announce(t);
            let subgroups = match screen(t) {
                Ok(subgroups) => subgroups,
                Err(why) => {
                    tally.fail(t.target, why);
                    continue;
                }
            };
            match build_matched(t.map, t.surface, t.target, &subgroups, shorter) {
                Ok(model) => {
                    // The first try to give a model gets the full search where the shorter one
                    // stopped at its limit: more alignments to choose its layout from.
                    let model = if tally.built.is_empty() && more_nodes && model.node_limited {
                        build_matched(t.map, t.surface, t.target, &subgroups, options)
                            .unwrap_or(model)
                    } else {
                        model
                    };
                    tally.built.push(Candidate {
                        built: model,
                        aligned_as: t.map.name(),
                        failed_before: tally.failures.len(),
                    });
                    if tally.built.len() >= options.targets.max(1) {
                        break;
                    }
                }
                Err(e) => {
                    let retry = Retry {
                        again: *t,
                        failure_at: tally.failures.len(),
                    };
                    if more_nodes && ran_out_of_nodes(&e) {
                        retries.out_of_nodes.push(retry);
                    }
                    // build_matched stopped at the sweep's farthest radius, or at the deadline,
                    // which ends the farther sweep too.
                    if farther_may_help(&e) {
                        retries.beyond.push(retry);
                    }
                    tally.fail(t.target, AttemptError::Model(e));
                }
            }
        }
        retries
    }

    /// Makes each try again with `options`, in order, until one gives a model; the model
    /// keeps the failures met before the try's own first one, and a try failing again has its
    /// failure replaced.
    fn retry(&self, retries: Vec<Retry>, options: ModelOptions, tally: &mut Tally) {
        for Retry {
            again: t,
            failure_at: at,
        } in retries
        {
            if past(options.search.deadline) {
                break;
            }
            self.announce(&t);
            // No transport: the first sweep tried it, and neither nodes nor radius change it.
            match build_matched(t.map, t.surface, t.target, &[], options) {
                Ok(model) => {
                    tally.failures.remove(at);
                    tally.built.push(Candidate {
                        built: model,
                        aligned_as: t.map.name(),
                        failed_before: at,
                    });
                    return;
                }
                Err(e) => tally.failures[at].error = AttemptError::Model(e),
            }
        }
    }
}

/// Whether a try's alignment stopped at the node limit (more nodes might align it).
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
    use crate::tolerance::RADIUS_SLACK;
    use proptest::prelude::*;

    proptest! {
        /// The first sweep searches no more than asked, with at most [`FIRST_SWEEP_NODES`] nodes
        /// and no farther than [`NEAR_RADIUS`] unless the search radius asked is farther; the
        /// farther sweep exists exactly when a retry radius lies between the first sweep's last
        /// and the farthest asked, and starts there with the first sweep's nodes.
        #[test]
        fn the_sweeps_keep_to_the_search_asked(
            radius in 2.0f64..8.0,
            beyond in 0.0f64..4.0,
            max_nodes in 1_000u64..30_000_000,
        ) {
            let asked = ModelOptions {
                search: SearchLimits { radius, max_nodes, ..Default::default() },
                max_radius: radius + beyond,
                ..Default::default()
            };
            let sweeps = SweepOptions::of(asked);
            let first = sweeps.shorter;
            prop_assert_eq!(first.search.max_nodes, max_nodes.min(FIRST_SWEEP_NODES));
            prop_assert_eq!(sweeps.more_nodes(), max_nodes > FIRST_SWEEP_NODES);
            prop_assert_eq!(first.search.radius, radius);
            prop_assert!(first.max_radius <= asked.max_radius);
            prop_assert!(first.max_radius <= NEAR_RADIUS.max(radius));
            // The retry radii of the search asked: its radius, then 1 farther each time.
            let retries: Vec<f64> = (0..)
                .map(|k| radius + k as f64)
                .take_while(|&r| r <= asked.max_radius + RADIUS_SLACK)
                .collect();
            let beyond_first: Vec<f64> = retries
                .iter()
                .copied()
                .filter(|&r| r > first.max_radius + RADIUS_SLACK)
                .collect();
            match sweeps.farther {
                None => prop_assert!(beyond_first.is_empty(), "{:?}", beyond_first),
                Some(farther) => {
                    prop_assert!((farther.search.radius - beyond_first[0]).abs() < RADIUS_SLACK);
                    prop_assert_eq!(farther.max_radius, asked.max_radius);
                    prop_assert_eq!(farther.search.max_nodes, first.search.max_nodes);
                }
            }
        }
    }
}
