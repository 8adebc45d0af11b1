//! How far recursive targets (#27 §2) would reach, measured from a catalogue run's results:
//! `cargo run --release --example recursive_reach -- RESULTS.json [SAMPLE SEED SECONDS]`.
//!
//! Every reflexible map the run realized is a base (up to the library's 1200 flags); each
//! unrealized reflexible map of a genus those bases reach is matched against their doubled
//! surfaces' targets. Prints one line per matched map (name, genus, the run's failure, the
//! targets matched) and a summary by failure on standard error. With SAMPLE, a seeded sample of
//! that many matched maps of genus ≤ 40 is aligned by the driver (proofs, then the search, each
//! map stopped after SECONDS), and each aligned map's space model is built on the target it
//! aligned on (meshed on the base's own model), printing each outcome.

use rayon::prelude::*;
use regmap::align::driver::{DriverLimits, MapSide, align_on_matches};
use regmap::align::matching::{TargetIndex, matches};
use regmap::catalog::{Catalogue, MapRef};
use regmap::mapping::model::{ModelOptions, build_on_target};
use regmap::surface::Surface;
use regmap::target::{TargetLimits, doubled_surface_targets};
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// One unrealized map of the run with the recursive targets it matches.
struct Matched<'c> {
    map: MapRef<'c>,
    genus: i64,
    failure: String,
    targets: Vec<String>,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 2 && args.len() != 5 {
        eprintln!("usage: recursive_reach RESULTS.json [SAMPLE SEED SECONDS]");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).expect("read the results");
    let rows: Vec<serde_json::Value> = serde_json::from_str(&text).expect("a results array");
    let cat = Catalogue::shipped();
    let clock = Instant::now();
    let reflexible = |realized: bool| {
        rows.iter()
            .filter(move |r| r["realized"] == realized && r["chiral"] == false)
    };
    let bases: Vec<MapRef> = reflexible(true)
        .map(|r| {
            cat.find(r["name"].as_str().expect("a name"))
                .expect("a map")
        })
        .collect();
    let indexes = indexes(&bases);
    eprintln!(
        "{} bases: recursive targets in {:.0} s",
        bases.len(),
        clock.elapsed().as_secs_f64()
    );
    let unrealized: Vec<&serde_json::Value> = reflexible(false)
        .filter(|r| indexes.contains_key(&r["genus"].as_i64().expect("a genus")))
        .collect();
    let matched: Vec<Matched> = unrealized
        .par_iter()
        .filter_map(|r| {
            let map = cat.find(r["name"].as_str()?).ok()?;
            let genus = r["genus"].as_i64()?;
            let found = matches(&Surface::regular(map).ok()?, &indexes[&genus]);
            let targets: Vec<String> = found.into_iter().map(|m| m.target).collect();
            let failure = r["failure"].as_str().unwrap_or("").to_string();
            (!targets.is_empty()).then_some(Matched {
                map,
                genus,
                failure,
                targets,
            })
        })
        .collect();
    let mut by_failure: BTreeMap<&str, usize> = BTreeMap::new();
    for m in &matched {
        *by_failure.entry(&m.failure).or_default() += 1;
        println!(
            "{}\t{}\t{}\t{}",
            m.map.name(),
            m.genus,
            m.failure,
            m.targets.join(" ")
        );
    }
    eprintln!(
        "matched {} of {} unrealized maps of those genera: {by_failure:?}, {:.0} s",
        matched.len(),
        unrealized.len(),
        clock.elapsed().as_secs_f64()
    );
    if args.len() == 5 {
        let count = args[2].parse().expect("SAMPLE is a count");
        let seed = args[3].parse().expect("SEED is a number");
        let seconds = args[4].parse().expect("SECONDS is a number");
        align_sample(cat, &matched, &indexes, (count, seed, seconds));
    }
}

/// The recursive targets of every genus the bases reach, indexed by genus.
fn indexes(bases: &[MapRef]) -> BTreeMap<i64, TargetIndex> {
    let mut by_genus: BTreeMap<i64, Vec<_>> = BTreeMap::new();
    let limits = TargetLimits::default();
    for (_, on) in doubled_surface_targets(bases.iter().copied(), &limits) {
        for t in on.targets {
            by_genus.entry(t.genus).or_default().push(t);
        }
    }
    by_genus
        .into_iter()
        .map(|(g, ts)| (g, TargetIndex::new(ts)))
        .collect()
}

/// Aligns a seeded sample of the matched maps of genus ≤ 40, each within `seconds`.
fn align_sample(
    cat: &Catalogue,
    matched: &[Matched],
    indexes: &BTreeMap<i64, TargetIndex>,
    (count, mut seed, seconds): (usize, u64, f64),
) {
    let mut pool: Vec<&Matched> = matched.iter().filter(|m| m.genus <= 40).collect();
    let mut sample = Vec::new();
    while sample.len() < count && !pool.is_empty() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        sample.push(pool.swap_remove((seed >> 33) as usize % pool.len()));
    }
    let aligned: (usize, usize) = sample
        .par_iter()
        .map(|m| {
            let clock = Instant::now();
            let index = &indexes[&m.genus];
            let surface = Surface::regular(m.map).expect("a reflexible map's surface");
            let found = matches(&surface, index);
            let (p, q) = m.map.pq();
            let mut limits = DriverLimits::default();
            limits.search.deadline = Some(Instant::now() + Duration::from_secs_f64(seconds));
            let side = MapSide::flags(&surface, p, q);
            let attempts = align_on_matches(cat, &side, index, &found, None, &limits);
            let s = clock.elapsed().as_secs_f64();
            let (outcome, modelled) = match &attempts.found {
                Some(a) => {
                    let (model, ok) = model_on(m.map, &a.target);
                    (format!("aligned on {}; {model}", a.target), ok)
                }
                None => (
                    format!("not aligned ({} targets failed)", attempts.failures.len()),
                    false,
                ),
            };
            println!(
                "{}\t{}\t{}\t{s:.1}\t{outcome}",
                m.map.name(),
                m.genus,
                m.failure
            );
            (usize::from(attempts.found.is_some()), usize::from(modelled))
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    eprintln!(
        "aligned {} of {} sampled; {} of them with a verified space model",
        aligned.0,
        sample.len(),
        aligned.1
    );
}

/// The space model of `map` on the recursive target `target`: what happened, and whether a
/// verified model was built.
fn model_on(map: MapRef, target: &str) -> (String, bool) {
    let clock = Instant::now();
    let built = build_on_target(map, target, ModelOptions::default());
    let s = clock.elapsed().as_secs_f64();
    match built {
        Ok(b) => (
            format!(
                "model verified, {} triangles, {s:.1} s",
                b.model.cells.triangles.len()
            ),
            true,
        ),
        Err(e) => (format!("no model ({e}), {s:.1} s"), false),
    }
}
