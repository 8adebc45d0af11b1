//! `regmap bench polyhedral`: the polyhedral search from each map's straightened space model,
//! once per seed, with what each run reached (certified or not, improper pairs, seconds).

use super::{CliError, print_json};
use regmap::catalog::Catalogue;
use regmap::polyhedral::search::{SearchOptions, untangle};
use serde::Serialize;
use std::time::Instant;

/// What `regmap bench polyhedral` measures.
#[derive(clap::Args)]
pub struct PolyhedralBenchArgs {
    /// Triangle maps, e.g. R3.1 or R7.1.
    #[arg(default_values = ["R3.1"])]
    names: Vec<String>,
    /// Seeds of the random moves, one run each.
    #[arg(long, value_delimiter = ',', default_values_t = [1u64, 2, 3])]
    seeds: Vec<u64>,
    /// Seconds each run may untangle.
    #[arg(long, default_value_t = 60.0)]
    budget: f64,
    #[command(flatten)]
    search: super::polyhedral::SearchArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// One run: a map, a seed, and what the search reached.
#[derive(Serialize)]
struct PolyhedralRun {
    map: String,
    seed: u64,
    /// Seconds to build and straighten the space model (once per map, shown on each run).
    start_seconds: f64,
    start_improper: usize,
    best_improper: usize,
    moves_tried: u64,
    seconds: f64,
    certified: bool,
    /// Order of the rotation the moves kept, if any.
    rotation: Option<u32>,
}

/// Runs the search for every map and seed and prints one row per run.
pub fn run(args: PolyhedralBenchArgs) -> Result<(), CliError> {
    // Checked once, before any space model is built: every run differs only in its seed.
    let options = args.search.options(0, args.budget)?;
    let mut runs = Vec::new();
    for name in &args.names {
        let map = Catalogue::shipped().find(name)?;
        let clock = Instant::now();
        let start = args.search.start(map)?;
        let start_seconds = clock.elapsed().as_secs_f64();
        for &seed in &args.seeds {
            let options = SearchOptions { seed, ..options };
            let report = untangle(&map.name(), start.polyhedron.clone(), options).report;
            runs.push(PolyhedralRun {
                map: map.name(),
                seed,
                start_seconds,
                start_improper: report.start_improper,
                best_improper: report.best_improper,
                moves_tried: report.moves_tried,
                seconds: report.seconds,
                certified: report.certified,
                rotation: report.symmetry.map(|s| s.order),
            });
        }
    }
    if args.json {
        return print_json(&runs);
    }
    print_runs(&runs, args.budget)
}

fn print_runs(runs: &[PolyhedralRun], budget: f64) -> Result<(), CliError> {
    let mut text = format!(
        "polyhedral search, budget {budget} s per run\nmap       seed  rot  start s  improper  best  moves      s  certified\n"
    );
    for r in runs {
        text.push_str(&format!(
            "{:<9} {:>4} {:>4} {:>8.1} {:>9} {:>5} {:>6} {:>6.1}  {}\n",
            r.map,
            r.seed,
            r.rotation.map_or("-".to_string(), |k| format!("C{k}")),
            r.start_seconds,
            r.start_improper,
            r.best_improper,
            r.moves_tried,
            r.seconds,
            if r.certified { "yes" } else { "no" }
        ));
    }
    super::print_text(&text)
}
