//! `regmap bench enumerate`: coset enumeration of the whole list, timed against GAP and
//! libsemigroups on the same presentations in the same run. `regmap bench model`: the stages of
//! one space model, repeated.

use super::{CliError, print_json};
use regmap::catalog::{Catalogue, MapEntry, Source};
use regmap::fabricate::manifold::{Backend, BackendUnavailable, set_backend};
use regmap::group::{EnumerationLimits, enumerate};
use serde::Serialize;
use std::time::Instant;

/// Benchmarks (the timings of docs/benchmarks.md; never run by the tests).
#[derive(clap::Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchKind,
}

#[derive(clap::Subcommand)]
enum BenchKind {
    /// Enumerate all presentations of Conder's list (full groups over a, b, c).
    Enumerate(EnumerateArgs),
    /// Build one space model several times and report the median seconds of each stage
    /// (groups, regions, alignment, target mesh, mapping) and the peak memory.
    Model(ModelBenchArgs),
    /// Build prints several times into a temporary folder and report the median milliseconds
    /// of each stage (group, surface, bodies, checks, export) and the peak memory; with several
    /// maps or backends, each pair in its own process (so each has its own peak memory), and a
    /// table with the ratio of each backend's total to the C API's.
    Build(BuildBenchArgs),
    /// Search for a polyhedral realization of triangle maps, once per seed, from each map's
    /// straightened space model, and report what each run reached and how long it took.
    Polyhedral(super::bench_polyhedral::PolyhedralBenchArgs),
    /// Build every target of each genus of a range, as the catalogue run does once per genus,
    /// and report the seconds and counts of each genus.
    Targets(super::bench_targets::TargetsBenchArgs),
}

#[derive(clap::Args)]
struct BuildBenchArgs {
    /// Map names, e.g. T44-8-0 or R7.1.
    #[arg(default_values = ["R3.1", "R5.6", "R7.1"])]
    names: Vec<String>,
    /// Backends to measure (default: every one this binary was built with).
    #[arg(long = "backends", value_enum, value_delimiter = ',')]
    backends: Vec<Backend>,
    /// Print profile (shipped name or TOML path).
    #[arg(long, default_value = regmap::fabricate::profile::DEFAULT_PROFILE)]
    profile: String,
    /// Builds timed.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize, serde::Deserialize)]
struct BuildBenchReport {
    map: String,
    backend: String,
    profile: String,
    runs: u32,
    passed: bool,
    triangles: usize,
    /// Median milliseconds per stage over the runs.
    median_ms: [f64; 5],
    stages: [String; 5],
    peak_memory_mib: f64,
}

#[derive(clap::Args)]
struct ModelBenchArgs {
    /// Map name, e.g. R7.1.
    name: String,
    /// Target id (default: the first target of the map's genus that gives a model).
    #[arg(long)]
    target: Option<String>,
    /// Builds timed.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    runs: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ModelBenchReport {
    map: String,
    target: String,
    runs: u32,
    resolution: usize,
    triangles: usize,
    /// Median seconds per stage over the runs.
    median: regmap::mapping::model::StageTimes,
    peak_memory_mib: f64,
}

#[derive(clap::Args)]
struct EnumerateArgs {
    /// Also time these peers on the same presentations: gap, libsemigroups-hlt, libsemigroups-felsch.
    #[arg(long, value_delimiter = ',')]
    peers: Vec<String>,
    /// Show the slowest presentations for regmap.
    #[arg(long, default_value_t = 5)]
    slowest: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct EnumerateReport {
    presentations: usize,
    regmap_seconds: f64,
    /// CPU time of regmap's loop (this thread, Linux), steadier than wall clock on a shared machine.
    regmap_cpu_seconds: Option<f64>,
    regmap_cosets_defined: usize,
    regmap_peak_memory_mib: Option<f64>,
    slowest: Vec<(String, f64, usize)>,
    peers: Vec<PeerTime>,
}

#[derive(Serialize)]
struct PeerTime {
    peer: String,
    seconds: Option<f64>,
    ratio_to_regmap: Option<f64>,
    cpu_seconds: Option<f64>,
    cpu_ratio_to_regmap: Option<f64>,
    /// The peer's slowest presentations, as it timed them: name and seconds.
    slowest: Vec<(String, f64)>,
    error: Option<String>,
}

pub fn run(args: BenchArgs) -> Result<(), CliError> {
    match args.what {
        BenchKind::Enumerate(a) => run_enumerate(a),
        BenchKind::Model(a) => run_model(a),
        BenchKind::Build(a) => run_build(a),
        BenchKind::Polyhedral(a) => super::bench_polyhedral::run(a),
        BenchKind::Targets(a) => super::bench_targets::run(a),
    }
}

/// The median of some timings (the upper one of an even count).
pub(super) fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn run_build(args: BuildBenchArgs) -> Result<(), CliError> {
    let backends = if args.backends.is_empty() {
        Backend::available()
    } else {
        args.backends.clone()
    };
    if let Some(&missing) = backends.iter().find(|b| !b.is_available()) {
        return Err(CliError::input(BackendUnavailable(missing).to_string()));
    }
    if let ([name], [backend]) = (args.names.as_slice(), backends.as_slice()) {
        let out = bench_one_build(name, *backend, &args)?;
        return if args.json {
            print_json(&out)
        } else {
            print_build_bench(&out)
        };
    }
    let mut reports = Vec::new();
    for name in &args.names {
        for &backend in &backends {
            reports.push(bench_build_in_child(name, backend, &args)?);
        }
    }
    if args.json {
        return print_json(&reports);
    }
    print_backend_table(&reports)
}

/// One map on one backend, in this process: `runs` builds, the median of each stage.
fn bench_one_build(
    name: &str,
    backend: Backend,
    args: &BuildBenchArgs,
) -> Result<BuildBenchReport, CliError> {
    set_backend(backend).map_err(|e| CliError::input(e.to_string()))?;
    let profile = regmap::fabricate::profile::Profile::load(&args.profile)
        .map_err(|e| CliError::input(e.to_string()))?;
    let scratch = std::env::temp_dir().join(format!("regmap-bench-build-{}", std::process::id()));
    let mut stages: Vec<[f64; 5]> = Vec::new();
    let mut last = None;
    for _ in 0..args.runs {
        let built =
            super::build::build_print(name, profile.clone(), None, &scratch, &Default::default());
        let _ = std::fs::remove_dir_all(&scratch);
        let (report, _) = built?;
        let t = &report.timings;
        stages.push([
            t.group_ms,
            t.surface_ms,
            t.bodies_ms,
            t.checks_ms,
            t.export_ms,
        ]);
        last = Some(report);
    }
    let report = last.expect("at least one run");
    Ok(BuildBenchReport {
        map: report.map.name.clone(),
        backend: backend.to_string(),
        profile: report.profile.name.clone(),
        runs: args.runs,
        passed: report.checks.passed,
        triangles: report.checks.union.triangles,
        median_ms: std::array::from_fn(|k| median(stages.iter().map(|s| s[k]))),
        stages: ["group", "surface", "bodies", "checks", "export"].map(String::from),
        peak_memory_mib: regmap::fabricate::package::peak_memory_mib(),
    })
}

/// One map on one backend in a child process of this binary, so that its peak memory is its
/// own; with a progress line on standard error, since each takes seconds to minutes.
fn bench_build_in_child(
    name: &str,
    backend: Backend,
    args: &BuildBenchArgs,
) -> Result<BuildBenchReport, CliError> {
    eprintln!(
        "bench build: {name} on the {backend} backend ({} runs)",
        args.runs
    );
    let exe = std::env::current_exe()
        .map_err(|e| CliError::failure(format!("cannot find this binary: {e}")))?;
    let runs = args.runs.to_string();
    let output = std::process::Command::new(exe)
        .args(["bench", "build", name, "--json", "--runs", &runs])
        .args([
            "--profile",
            &args.profile,
            "--backends",
            &backend.to_string(),
        ])
        .output()
        .map_err(|e| CliError::failure(format!("cannot run the benchmark of {name}: {e}")))?;
    if !output.status.success() {
        return Err(CliError::failure(format!(
            "the benchmark of {name} on the {backend} backend failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    serde_json::from_slice(&output.stdout)
        .map_err(|e| CliError::failure(format!("unreadable benchmark output for {name}: {e}")))
}

fn print_build_bench(out: &BuildBenchReport) -> Result<(), CliError> {
    let m = &out.median_ms;
    super::print_text(&format!(
        "{} with {} on {} ({} runs, union {} triangles, checks {}), median ms:\n  group {:.0}  surface {:.0}  bodies {:.0}  checks {:.0}  export {:.0}  (total {:.0})\n  peak memory {:.0} MiB\n",
        out.map,
        out.profile,
        out.backend,
        out.runs,
        out.triangles,
        if out.passed { "passed" } else { "FAILED" },
        m[0],
        m[1],
        m[2],
        m[3],
        m[4],
        m.iter().sum::<f64>(),
        out.peak_memory_mib
    ))
}

/// The index of the bodies stage (the booleans) in [`BuildBenchReport::median_ms`].
const BODIES: usize = 2;

/// A Markdown table, one row per map and backend, with each total as a ratio to the C API's
/// total for the same map (where the C API was measured).
fn print_backend_table(reports: &[BuildBenchReport]) -> Result<(), CliError> {
    let total = |r: &BuildBenchReport| r.median_ms.iter().sum::<f64>();
    let mut text = String::from(
        "| map | backend | checks | bodies ms | × C API | total ms | × C API | peak MiB |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let bodies = |r: &BuildBenchReport| r.median_ms[BODIES];
    for r in reports {
        let c = reports
            .iter()
            .find(|c| c.map == r.map && c.backend == Backend::C.to_string());
        let ratio = |of: &dyn Fn(&BuildBenchReport) -> f64| {
            c.map_or("–".to_string(), |c| format!("{:.2}", of(r) / of(c)))
        };
        text += &format!(
            "| {} | {} | {} | {:.0} | {} | {:.0} | {} | {:.0} |\n",
            r.map,
            r.backend,
            if r.passed { "pass" } else { "FAIL" },
            bodies(r),
            ratio(&bodies),
            total(r),
            ratio(&total),
            r.peak_memory_mib
        );
    }
    super::print_text(&text)
}

fn run_model(args: ModelBenchArgs) -> Result<(), CliError> {
    use regmap::mapping::chiral::build_chiral_on_target;
    use regmap::mapping::model::{ModelOptions, StageTimes, build_on_target, targets_of_genus};
    use regmap::selection::build_on_some_target;
    let map = Catalogue::shipped().find(&args.name)?;
    let options = ModelOptions::default();
    let target = match &args.target {
        Some(id) => id.clone(),
        None => {
            // A chiral map's target too: the selection gives its first matched one.
            let (built, _) =
                build_on_some_target(map, options, &targets_of_genus(map.genus() as i64))
                    .map_err(|no| CliError::failure(no.error.to_string()))?;
            built.target.id
        }
    };
    let mut times: Vec<StageTimes> = Vec::new();
    let mut last = None;
    for _ in 0..args.runs {
        // A chiral map may align only in its mirror image's tiling: the same path as `model`.
        let built = if map.is_chiral() {
            build_chiral_on_target(map, &target, options)
                .map(|chiral| chiral.built)
                .map_err(|no| CliError::failure(no.error.to_string()))?
        } else {
            build_on_target(map, &target, options).map_err(|e| CliError::failure(e.to_string()))?
        };
        times.push(built.times.clone());
        last = Some(built);
    }
    let built = last.expect("at least one run");
    let median = |f: fn(&StageTimes) -> f64| median(times.iter().map(f));
    let report = ModelBenchReport {
        map: map.name(),
        target,
        runs: args.runs,
        resolution: built.resolution,
        triangles: built.model.cells.triangles.len(),
        median: StageTimes {
            groups: median(|t| t.groups),
            regions: median(|t| t.regions),
            align: median(|t| t.align),
            target_mesh: median(|t| t.target_mesh),
            mapping: median(|t| t.mapping),
        },
        peak_memory_mib: regmap::fabricate::package::peak_memory_mib(),
    };
    if args.json {
        return print_json(&report);
    }
    let m = &report.median;
    super::print_text(&format!(
        "{} on {} ({} runs, resolution {}, {} triangles), median seconds:\n  groups {:.3}  regions {:.3}  align {:.3}  target mesh {:.3}  mapping {:.3}\n  peak memory {:.0} MiB\n",
        report.map,
        report.target,
        report.runs,
        report.resolution,
        report.triangles,
        m.groups,
        m.regions,
        m.align,
        m.target_mesh,
        m.mapping,
        report.peak_memory_mib
    ))
}

fn run_enumerate(args: EnumerateArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let entries: Vec<&MapEntry> = catalogue
        .entries
        .iter()
        .filter(|e| matches!(e.source, Source::Conder { .. }))
        .collect();
    let regmap = time_regmap(&entries, args.slowest)?;
    let peers = args
        .peers
        .iter()
        .map(|p| time_peer(p, &entries, args.slowest, &regmap))
        .collect();
    let report = EnumerateReport {
        presentations: entries.len(),
        regmap_seconds: regmap.seconds,
        regmap_cpu_seconds: regmap.cpu_seconds,
        regmap_cosets_defined: regmap.cosets_defined,
        regmap_peak_memory_mib: regmap.peak_memory_mib,
        slowest: regmap.slowest,
        peers,
    };
    if args.json {
        return print_json(&report);
    }
    print_enumerate(&report)
}

/// regmap's own enumeration of the presentations, timed.
struct RegmapTimes {
    /// Wall-clock seconds of the whole loop.
    seconds: f64,
    /// CPU seconds of the loop (this thread, Linux).
    cpu_seconds: Option<f64>,
    /// Cosets defined over all presentations.
    cosets_defined: usize,
    /// Peak memory after the loop, before any peer ran.
    peak_memory_mib: Option<f64>,
    /// The slowest presentations: name, seconds and cosets defined, slowest first.
    slowest: Vec<(String, f64, usize)>,
}

/// Enumerates every presentation once, timing the loop and each presentation.
fn time_regmap(entries: &[&MapEntry], slowest: usize) -> Result<RegmapTimes, CliError> {
    let mut times = Vec::with_capacity(entries.len());
    let mut defined = 0;
    let cpu_start = thread_cpu_seconds();
    let start = Instant::now();
    for e in entries {
        let t = Instant::now();
        let table = enumerate(3, &e.relators, EnumerationLimits::default())
            .map_err(|err| CliError::failure(format!("{}: {err}", e.name)))?;
        defined += table.defined;
        times.push((e.name.clone(), t.elapsed().as_secs_f64(), table.defined));
    }
    let seconds = start.elapsed().as_secs_f64();
    let cpu_seconds = thread_cpu_seconds()
        .zip(cpu_start)
        .map(|(end, start)| end - start);
    // Measured before the peers run, so their scripts do not count towards regmap's memory.
    let peak_memory_mib = peak_memory_mib();
    times.sort_by(|a, b| b.1.total_cmp(&a.1));
    times.truncate(slowest);
    Ok(RegmapTimes {
        seconds,
        cpu_seconds,
        cosets_defined: defined,
        peak_memory_mib,
        slowest: times,
    })
}

/// One peer on the same presentations, with its ratios to regmap's times (or why it did not run).
fn time_peer(peer: &str, entries: &[&MapEntry], slowest: usize, regmap: &RegmapTimes) -> PeerTime {
    let result = super::bench_peers::time_peer(peer, entries, slowest);
    let seconds = result.as_ref().ok().map(|r| r.seconds);
    let cpu_seconds = result.as_ref().ok().map(|r| r.cpu_seconds);
    PeerTime {
        peer: peer.to_string(),
        seconds,
        ratio_to_regmap: seconds.map(|s| s / regmap.seconds),
        cpu_seconds,
        cpu_ratio_to_regmap: cpu_seconds.zip(regmap.cpu_seconds).map(|(p, r)| p / r),
        error: result.as_ref().err().cloned(),
        slowest: result.map(|r| r.slowest).unwrap_or_default(),
    }
}

/// A number to `digits` places, or ? when it was not measured.
fn cell(x: Option<f64>, digits: usize) -> String {
    x.map_or("?".to_string(), |v| format!("{v:.digits$}"))
}

/// The enumeration benchmark as a table: regmap and each peer, then the slowest presentations.
fn print_enumerate(report: &EnumerateReport) -> Result<(), CliError> {
    say!(
        "{} presentations (Conder's list, full groups over a, b, c)",
        report.presentations
    )?;
    say!(
        "  {:<20} {:>9} {:>9} {:>13} {:>12}",
        "",
        "wall s",
        "cpu s",
        "wall÷regmap",
        "cpu÷regmap"
    )?;
    say!(
        "  {:<20} {:>9.3} {:>9} {:>13} {:>12}",
        "regmap",
        report.regmap_seconds,
        cell(report.regmap_cpu_seconds, 3),
        "1.0",
        "1.0"
    )?;
    for p in &report.peers {
        match (&p.seconds, &p.error) {
            (Some(s), _) => say!(
                "  {:<20} {:>9.3} {:>9} {:>13} {:>12}",
                p.peer,
                s,
                cell(p.cpu_seconds, 3),
                cell(p.ratio_to_regmap, 1),
                cell(p.cpu_ratio_to_regmap, 1)
            )?,
            (None, Some(e)) => say!("  {:<20} not run: {e}", p.peer)?,
            _ => {}
        }
    }
    say!(
        "  regmap: {} cosets defined, peak memory {} MiB",
        report.regmap_cosets_defined,
        cell(report.regmap_peak_memory_mib, 0)
    )?;
    print_slowest(report)
}

/// The slowest presentations for regmap, then for each peer that timed its own.
fn print_slowest(report: &EnumerateReport) -> Result<(), CliError> {
    if !report.slowest.is_empty() {
        say!("  slowest for regmap:")?;
    }
    for (name, s, d) in &report.slowest {
        say!("    {name:<10} {:>8.2} ms  {d} cosets defined", s * 1e3)?;
    }
    for p in report.peers.iter().filter(|p| !p.slowest.is_empty()) {
        say!("  slowest for {}:", p.peer)?;
        for (name, s) in &p.slowest {
            say!("    {name:<10} {:>8.2} ms", s * 1e3)?;
        }
    }
    Ok(())
}

/// CPU time this thread has run (Linux scheduler statistics, nanosecond resolution), in seconds.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanoseconds: f64 = stat.split_whitespace().next()?.parse().ok()?;
    Some(nanoseconds * 1e-9)
}

/// Peak resident memory of this process (Linux), in MiB.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
