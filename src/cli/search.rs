//! `regmap search`: the catalogue run — every map and dual up to a genus, each tried on the targets
//! of its genus, every realised model verified, results in output/search/results.json.

use super::{CliError, print_json, print_text, write_atomically};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use regmap::align::search::FoundBy;
use regmap::align::{FailureReason, SearchLimits};
use regmap::allowance::with_work;
use regmap::catalog::{Catalogue, MapRef};
use regmap::mapping::model::{Failure, ModelOptions, TargetOnSurface, targets_of_genus};
use regmap::regular::MapFacts;
use regmap::selection::build_on_some_target;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Try every map and dual of Conder's list up to a genus on the targets of its genus.
///
/// Writes OUT/search/results.json (one object per map: name, genus, type, realized, target,
/// reason, seconds) and prints a summary. `--shard K/N` takes the K-th of N disjoint parts
/// (every N-th map starting at the K-th, 1-based), so GNU parallel or a Slurm array can run
/// the parts on many machines; `regmap search --merge a.json b.json …` joins them.
#[derive(clap::Args)]
pub struct SearchArgs {
    /// Largest genus tried.
    #[arg(long, default_value_t = 101)]
    genus_max: u32,
    /// Smallest genus tried.
    #[arg(long, default_value_t = 2)]
    genus_min: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Try Conder's chiral maps (C7.1, …) too: each, and its dual unless that is the map itself
    /// or its mirror image. A mirror pair is tried once, since the mirror image's model is the
    /// map's reflected in space; each model is proved in its hand. On by default;
    /// `--chiral=false` tries the reflexible maps alone.
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set,
          num_args = 0..=1, require_equals = true, default_missing_value = "true")]
    chiral: bool,
    /// Only these maps (repeatable, e.g. `--map R18.13 --map "R7.1'"`), within the genus range;
    /// with `--merge`, of the joined results (a census of a few maps of a finished run).
    #[arg(long = "map", value_name = "NAME")]
    only: Vec<String>,
    /// Only the K-th of N parts, as K/N.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Join result files of shards instead of searching.
    #[arg(long, num_args = 1.., value_name = "FILE")]
    merge: Vec<PathBuf>,
    /// Search nodes per target.
    #[arg(long, default_value_t = 100_000)]
    max_nodes: u64,
    /// Seconds each map may search before it is given up (its model, once aligned, is still
    /// mapped and verified); 0 for no limit. The default keeps the whole catalogue under half an
    /// hour on two cores.
    #[arg(long, default_value_t = 2.0)]
    budget: f64,
    /// Work units each map may spend instead of seconds (a search candidate tried, a braid
    /// state, a cut-path step or a region enumeration step is one unit, a target mesh triangle
    /// mapped 150): the same maps realize on every machine, where the seconds of --budget
    /// realize more on a faster one. 2700000 takes about as long as --budget 2 up to genus 6,
    /// about 1.4 times as long for the whole catalogue (group and matching work is not charged).
    #[arg(long, value_name = "UNITS", conflicts_with = "budget")]
    work: Option<u64>,
    /// Farthest search radius tried when a target's cone points do not close or map within the
    /// usual 3.5 (each retry 1 farther): up to 5.5 next to each target, beyond it only once
    /// every target failed. 5.5 realizes R29.10 and its dual among some 30 more maps than 3.5,
    /// and 6.5 R14.1, the genus-14 Hurwitz surface, and its dual.
    #[arg(long, default_value_t = ModelOptions::default().max_radius)]
    max_radius: f64,
    /// Continue an interrupted run from OUT/search/results.progress.jsonl.
    #[arg(long)]
    resume: bool,
    /// Output folder.
    #[arg(long, default_value = "output")]
    out: PathBuf,
    /// Results file (default OUT/search/results.json).
    #[arg(long)]
    results: Option<PathBuf>,
    /// Print every model the run realizes (the print census): each by `regmap build` in a
    /// process of its own, into OUT/census/, its outcome (passed, style, size, failed checks,
    /// seconds, peak MiB) in the map's result. Sharded with the search. With `--merge FILE…`,
    /// prints the realized maps of finished runs instead of searching again (with `--shard K/N`
    /// the K-th of N parts of their maps, each part's results file holding its maps alone, so
    /// the parts merge into the whole census).
    #[arg(long)]
    build: bool,
    /// The census's print profile (with --build).
    #[arg(long, default_value = regmap::fabricate::profile::DEFAULT_PROFILE, requires = "build")]
    profile: String,
    /// The census's limit per print, wall-clock seconds (with --build): a build still running
    /// then is killed and recorded as failed, `timed-out`, and the census goes on. The default
    /// is 20 times the median print the issue asks for (15 s), far above any print that passes
    /// in the census sample and below the 18 CPU-minutes C27.2′ ran before it was stopped.
    #[arg(long, default_value_t = 300.0, requires = "build", value_parser = parse_seconds)]
    print_seconds: f64,
    /// Print the results as JSON.
    #[arg(long)]
    json: bool,
}

fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s >= 0.0 && s.is_finite() => Ok(s),
        _ => Err(format!("`{text}` is not a number of seconds")),
    }
}

fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| format!("expected K/N such as 2/8, found {text:?}"))?;
    let (k, n): (usize, usize) = (
        k.parse().map_err(|_| format!("bad K in {text:?}"))?,
        n.parse().map_err(|_| format!("bad N in {text:?}"))?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(format!("expected 1 ≤ K ≤ N, found {text:?}"));
    }
    Ok((k, n))
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SearchResult {
    pub name: String,
    pub genus: u32,
    pub p: u32,
    pub q: u32,
    pub realized: bool,
    pub target: Option<String>,
    pub reason: Option<String>,
    /// Why no model, in one of four words (unrealized maps only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    pub seconds: f64,
    /// A chiral map (one of Conder's chiral entries, its dual or mirror image).
    #[serde(default)]
    pub chiral: bool,
    /// The print of the model, when the run was a census (`--build`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub print: Option<super::census::PrintResult>,
    /// How the realized model's target was aligned (realized maps only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignment: Option<AlignmentRecord>,
}

/// The alignment of a realized map's target, for the table by cone count (#27 §3: alignment
/// time should not grow with the number of cone points).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct AlignmentRecord {
    /// Cone points of the target's signature.
    pub cone_points: usize,
    /// Seconds the model's alignment took on that target (transports and searches).
    pub seconds: f64,
    /// Whether the cone points were searched for or transported.
    pub found_by: FoundBy,
}

/// The genus bands the summaries count by.
pub const GENUS_BANDS: [(u32, u32); 7] = [
    (0, 1),
    (2, 10),
    (11, 20),
    (21, 30),
    (31, 40),
    (41, 50),
    (51, 101),
];

/// The maps of a run, in catalogue order: each reflexible map, then its dual unless self-dual;
/// with `chiral`, then each chiral map and its dual unless self-dual (see [`same_pair`]).
fn maps(min: u32, max: u32, chiral: bool) -> Vec<MapRef<'static>> {
    let catalogue = Catalogue::shipped();
    let mut out = catalogue.maps_with_duals(min, max);
    if chiral {
        out.extend(catalogue.chiral_maps_with_duals(min, max));
    }
    out
}

/// Whether a chiral map's dual is its mirror image, so the pair is already tried as the map.
fn same_pair(map: &MapRef) -> bool {
    map.is_chiral() && map.dual && MapFacts::of(*map).is_ok_and(|f| f.dual_is_mirror)
}

/// How much each map may spend: seconds, work units, or no limit.
#[derive(Clone, Copy, Debug)]
enum Allowance {
    Seconds(Duration),
    Work(u64),
    Unlimited,
}

fn try_map(
    map: MapRef,
    (limits, max_radius): (SearchLimits, f64),
    allowance: Allowance,
    targets: &[TargetOnSurface],
) -> SearchResult {
    let clock = Instant::now();
    let (p, q) = map.pq();
    let options = ModelOptions {
        search: SearchLimits {
            deadline: match allowance {
                Allowance::Seconds(b) => Some(clock + b),
                _ => None,
            },
            ..limits
        },
        // The catalogue asks whether a model exists, not for its best layout.
        alignments: 1,
        targets: 1,
        max_radius,
        ..Default::default()
    };
    let outcome = match allowance {
        Allowance::Work(units) => with_work(units, || build_on_some_target(map, options, targets)),
        _ => build_on_some_target(map, options, targets),
    };
    let (realized, target, reason, failure, alignment) = match outcome {
        // The mapping keeps only models its file-level proof accepts.
        Ok((built, _)) => {
            let alignment = AlignmentRecord {
                cone_points: built.target.cone_orders.len(),
                seconds: built.times.align,
                found_by: built.alignment.found_by,
            };
            (true, Some(built.target.id), None, None, Some(alignment))
        }
        Err(no) => {
            let reason = if no.out_of_time() {
                format!("{}: {}", no.error, FailureReason::OutOfTime)
            } else {
                no.error.to_string()
            };
            (false, None, Some(reason), Some(no.failure()), None)
        }
    };
    SearchResult {
        name: map.name(),
        genus: map.genus(),
        p,
        q,
        realized,
        target,
        reason,
        failure,
        seconds: clock.elapsed().as_secs_f64(),
        chiral: map.is_chiral(),
        print: None,
        alignment,
    }
}

pub fn run(args: SearchArgs) -> Result<(), CliError> {
    let results_path = args
        .results
        .clone()
        .unwrap_or_else(|| args.out.join("search").join("results.json"));
    let mut results = match (args.merge.is_empty(), args.shard) {
        (true, _) => search(&args, &results_path.with_extension("progress.jsonl"))?,
        // A census of finished runs, sharded as a search would be.
        (false, Some(shard)) if args.build => in_shard(merge(&args.merge)?, shard),
        (false, _) => merge(&args.merge)?,
    };
    if !args.merge.is_empty() {
        let wanted = wanted_names(&args)?;
        let in_range = args.genus_min..=args.genus_max;
        results.retain(|r| {
            in_range.contains(&r.genus) && wanted.as_ref().is_none_or(|w| w.contains(&r.name))
        });
    }
    if args.build {
        let plan = super::census::CensusPlan {
            profile: &args.profile,
            out: &args.out.join("census"),
            jobs: args.jobs,
            print_seconds: args.print_seconds,
        };
        super::census::print_realized(&mut results, &plan)?;
    }
    let json = serde_json::to_string_pretty(&results)
        .map_err(|e| CliError::failure(format!("cannot write JSON: {e}")))?;
    write_atomically(&results_path, json.as_bytes())?;
    if args.merge.is_empty() {
        // The run is whole in results.json: its progress log has served.
        let _ = std::fs::remove_file(results_path.with_extension("progress.jsonl"));
    }
    if args.json {
        return print_json(&results);
    }
    summary(&results, &results_path)
}

/// The maps an interrupted run finished, one JSON object a line; a torn last line is dropped.
fn finished_maps(progress: &Path) -> Result<Vec<SearchResult>, CliError> {
    let file = std::fs::File::open(progress)
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", progress.display())))?;
    let lines: Vec<String> = std::io::BufReader::new(file)
        .lines()
        .collect::<Result<_, _>>()
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", progress.display())))?;
    let mut done = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        match serde_json::from_str::<SearchResult>(line) {
            Ok(r) => done.push(r),
            Err(_) if i + 1 == lines.len() => {}
            Err(e) => {
                return Err(CliError::input(format!(
                    "{}:{}: not a result line of regmap search: {e}",
                    progress.display(),
                    i + 1
                )));
            }
        }
    }
    Ok(done)
}

/// The maps `--map` names, as the catalogue spells them (None: every map).
fn wanted_names(args: &SearchArgs) -> Result<Option<Vec<String>>, CliError> {
    if args.only.is_empty() {
        return Ok(None);
    }
    let mut wanted = Vec::new();
    for name in &args.only {
        let map = Catalogue::shipped().find(name)?;
        if map.is_chiral() && !args.chiral {
            return Err(CliError::input(format!(
                "--map {name}: a chiral map, and --chiral=false leaves chiral maps out"
            )));
        }
        wanted.push(map.name());
    }
    Ok(Some(wanted))
}

fn search(args: &SearchArgs, progress: &Path) -> Result<Vec<SearchResult>, CliError> {
    let mut all = maps(args.genus_min, args.genus_max, args.chiral);
    if let Some(wanted) = wanted_names(args)? {
        all.retain(|m| wanted.contains(&m.name()));
    }
    if let Some(shard) = args.shard {
        all = in_shard(all, shard);
    }
    let done = match (progress.exists(), args.resume) {
        (true, true) => finished_maps(progress)?,
        (true, false) => {
            return Err(CliError::input(format!(
                "{} holds an unfinished run: pass --resume to continue it, or remove the file",
                progress.display()
            )));
        }
        (false, _) => Vec::new(),
    };
    all.retain(|m| !done.iter().any(|r| r.name == m.name()));
    all.retain(|m| !same_pair(m));
    if let Some(dir) = progress.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::failure(format!("cannot create {}: {e}", dir.display())))?;
    }
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(progress)
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", progress.display())))?;
    let log = Mutex::new(log);
    let limits = SearchLimits {
        max_nodes: args.max_nodes,
        ..Default::default()
    };
    let allowance = match args.work {
        Some(units) => Allowance::Work(units),
        None if args.budget > 0.0 => Allowance::Seconds(Duration::from_secs_f64(args.budget)),
        None => Allowance::Unlimited,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::failure(format!("cannot start workers: {e}")))?;
    let bar = ProgressBar::new(all.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} maps ({elapsed}, eta {eta})")
            .expect("constant template"),
    );
    let fresh: Vec<SearchResult> = pool.install(|| {
        // The targets of each genus, built once for all its maps.
        let mut genera: Vec<u32> = all.iter().map(|m| m.genus()).collect();
        genera.dedup();
        let targets: HashMap<u32, Vec<TargetOnSurface>> = genera
            .par_iter()
            .map(|&g| (g, targets_of_genus(g as i64)))
            .collect();
        all.par_iter()
            .progress_with(bar.clone())
            .map(|&m| {
                let result = try_map(
                    m,
                    (limits, args.max_radius),
                    allowance,
                    &targets[&m.genus()],
                );
                // Each result is kept as it comes, so an interrupted run can resume.
                if let Ok(line) = serde_json::to_string(&result) {
                    let mut log = log.lock().expect("no worker panics holding the log");
                    let _ = writeln!(log, "{line}").and_then(|()| log.flush());
                }
                result
            })
            .collect()
    });
    bar.finish_and_clear();
    let mut results = done;
    results.extend(fresh);
    in_catalogue_order(&mut results);
    Ok(results)
}

/// The K-th of N parts of a list: every N-th item starting at the K-th (1-based).
fn in_shard<T>(items: Vec<T>, (k, n): (usize, usize)) -> Vec<T> {
    items
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % n == k - 1)
        .map(|(_, item)| item)
        .collect()
}

/// Sorts results as the catalogue lists their maps, whatever order the workers finished in.
fn in_catalogue_order(results: &mut [SearchResult]) {
    let order: HashMap<String, usize> = maps(0, u32::MAX, true)
        .iter()
        .enumerate()
        .map(|(i, m)| (m.name(), i))
        .collect();
    results.sort_by_key(|r| order.get(&r.name).copied().unwrap_or(usize::MAX));
}

pub(super) fn merge(files: &[PathBuf]) -> Result<Vec<SearchResult>, CliError> {
    let mut all: Vec<SearchResult> = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f)
            .map_err(|e| CliError::input(format!("cannot read {}: {e}", f.display())))?;
        let part: Vec<SearchResult> = serde_json::from_str(&text).map_err(|e| {
            CliError::input(format!(
                "{}: not a results file of regmap search: {e}",
                f.display()
            ))
        })?;
        all.extend(part);
    }
    // Files written before results said whether their map is chiral: the catalogue tells.
    let catalogue = Catalogue::shipped();
    for r in &mut all {
        r.chiral = catalogue.find(&r.name).is_ok_and(|m| m.is_chiral());
    }
    in_catalogue_order(&mut all);
    all.dedup_by(|a, b| a.name == b.name);
    Ok(all)
}

fn summary(results: &[SearchResult], results_path: &Path) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let realized = results.iter().filter(|r| r.realized).count();
    let mut text = format!(
        "{realized} of {} maps (duals counted) have a verified space model\ngenus  realized/tried\n",
        results.len()
    );
    let mut by_genus: std::collections::BTreeMap<u32, (usize, usize)> = Default::default();
    for r in results {
        let e = by_genus.entry(r.genus).or_default();
        e.1 += 1;
        if r.realized {
            e.0 += 1;
        }
    }
    for (g, (ok, all)) in by_genus {
        let _ = writeln!(text, "{g:>5}  {ok}/{all}");
    }
    text += &realized_by_band(results);
    text += &failures_by_band(results);
    text += &alignments_by_cones(results);
    text += &super::census::summary(results);
    let _ = writeln!(text, "results → {}", results_path.display());
    print_text(&text)
}

/// Realized of tried by genus band, reflexible and chiral maps apart (a mirror pair counts once):
/// a table, one row per band that has any map tried.
fn realized_by_band(results: &[SearchResult]) -> String {
    use std::fmt::Write as _;
    let cell = |band: &[&SearchResult], chiral: bool| {
        let tried: Vec<_> = band.iter().filter(|r| r.chiral == chiral).collect();
        let realized = tried.iter().filter(|r| r.realized).count();
        match tried.len() {
            0 => "–".to_string(),
            n => format!("{realized}/{n}"),
        }
    };
    let mut text = format!("{:>15}  {:>12}  {:>12}\n", "genus", "reflexible", "chiral");
    for (lo, hi) in GENUS_BANDS {
        let band: Vec<&SearchResult> = results
            .iter()
            .filter(|r| (lo..=hi).contains(&r.genus))
            .collect();
        if band.is_empty() {
            continue;
        }
        let _ = writeln!(
            text,
            "{:>15}  {:>12}  {:>12}",
            format!("{lo}–{hi}"),
            cell(&band, false),
            cell(&band, true)
        );
    }
    text
}

/// Cone-point counts the alignment table groups by (the last band open above).
const CONE_BANDS: [(usize, usize); 6] =
    [(3, 4), (5, 6), (7, 9), (10, 14), (15, 24), (25, usize::MAX)];

/// The realized maps by their target's number of cone points: how many, the median seconds of
/// their alignment, and how many were transported; one row per band that has any.
fn alignments_by_cones(results: &[SearchResult]) -> String {
    use std::fmt::Write as _;
    let mut text = String::new();
    for (lo, hi) in CONE_BANDS {
        let mut band: Vec<&AlignmentRecord> = results
            .iter()
            .filter_map(|r| r.alignment.as_ref())
            .filter(|a| (lo..=hi).contains(&a.cone_points))
            .collect();
        if band.is_empty() {
            continue;
        }
        band.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
        let median = band[band.len() / 2].seconds;
        let moved = band
            .iter()
            .filter(|a| a.found_by == FoundBy::Transport)
            .count();
        let cones = if hi == usize::MAX {
            format!("{lo}+")
        } else {
            format!("{lo}–{hi}")
        };
        let _ = writeln!(
            text,
            "{cones:>15}  {:>8}  {median:>14.3}  {moved:>11}",
            band.len()
        );
    }
    if text.is_empty() {
        return text;
    }
    let head = format!(
        "{:>15}  {:>8}  {:>14}  {:>11}\n",
        "cone points", "realized", "median align s", "transported"
    );
    head + &text
}

/// The unrealized maps by genus band and failure: a table, one row per band that has any.
fn failures_by_band(results: &[SearchResult]) -> String {
    use std::fmt::Write as _;
    const KINDS: [Failure; 4] = [
        Failure::NoTarget,
        Failure::ActionsDiffer,
        Failure::SearchGaveUp,
        Failure::NotVerified,
    ];
    let mut text = String::from("failures  genus");
    for kind in KINDS {
        let _ = write!(text, "  {kind:>14}");
    }
    text.push('\n');
    let mut any = false;
    for (lo, hi) in GENUS_BANDS {
        let band = results
            .iter()
            .filter(|r| (lo..=hi).contains(&r.genus) && !r.realized);
        let mut counts = [0usize; KINDS.len()];
        for r in band {
            if let Some(k) = r.failure.and_then(|f| KINDS.iter().position(|&x| x == f)) {
                counts[k] += 1;
            }
        }
        if counts.iter().all(|&n| n == 0) {
            continue;
        }
        any = true;
        let _ = write!(text, "{:>15}", format!("{lo}–{hi}"));
        for n in counts {
            let _ = write!(text, "  {n:>14}");
        }
        text.push('\n');
    }
    if any { text } else { String::new() }
}
