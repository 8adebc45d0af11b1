//! `regmap bench targets`: building every target of one genus, for each genus of a range, as the
//! catalogue run does once per genus before its maps: wall seconds (median of the runs), the
//! process's CPU seconds, and how many surfaces, targets and undecided candidates each genus has.

use super::{CliError, print_json};
use indicatif::{ProgressBar, ProgressStyle};
use regmap::catalog::Catalogue;
use regmap::target::{TargetLimits, surface_targets};
use serde::Serialize;
use std::time::Instant;

/// What `regmap bench targets` measures.
#[derive(clap::Args)]
pub struct TargetsBenchArgs {
    /// Least genus timed.
    #[arg(long, default_value_t = 2)]
    genus_min: i64,
    /// Greatest genus timed.
    #[arg(long, default_value_t = TargetLimits::default().max_genus)]
    genus_max: i64,
    /// Builds timed per genus (the median is reported).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// One genus: what its targets cost and what they are.
#[derive(Serialize)]
struct GenusTargets {
    genus: i64,
    surfaces: usize,
    targets: usize,
    undecided: usize,
    /// Median wall-clock seconds over the runs.
    seconds: f64,
    /// CPU seconds of the process per run (every worker thread), median over the runs.
    cpu_seconds: Option<f64>,
}

/// The whole range, with the slowest genus.
#[derive(Serialize)]
struct TargetsBenchReport {
    threads: usize,
    runs: u32,
    genera: Vec<GenusTargets>,
    total_seconds: f64,
    slowest_genus: Option<i64>,
    slowest_seconds: f64,
}

/// Times the targets of each genus in the range and prints one row per genus.
pub fn run(args: TargetsBenchArgs) -> Result<(), CliError> {
    if args.genus_min > args.genus_max {
        let message = format!(
            "--genus-min {} is above --genus-max {}",
            args.genus_min, args.genus_max
        );
        return Err(CliError::input(message));
    }
    let bar = ProgressBar::new((args.genus_max - args.genus_min + 1) as u64).with_style(
        ProgressStyle::with_template("{bar:40} genus {msg} ({elapsed}, eta {eta})")
            .expect("constant template"),
    );
    let mut genera = Vec::new();
    for genus in args.genus_min..=args.genus_max {
        bar.set_message(genus.to_string());
        genera.push(time_genus(genus, args.runs));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let slowest = genera.iter().max_by(|x, y| x.seconds.total_cmp(&y.seconds));
    let report = TargetsBenchReport {
        threads: rayon::current_num_threads(),
        runs: args.runs,
        total_seconds: genera.iter().map(|g| g.seconds).sum(),
        slowest_genus: slowest.map(|g| g.genus),
        slowest_seconds: slowest.map_or(0.0, |g| g.seconds),
        genera,
    };
    if args.json {
        return print_json(&report);
    }
    print_targets_bench(&report);
    Ok(())
}

/// Builds the targets of one genus `runs` times.
fn time_genus(genus: i64, runs: u32) -> GenusTargets {
    let limits = TargetLimits {
        min_genus: genus,
        max_genus: genus,
        ..TargetLimits::default()
    };
    let mut walls = Vec::new();
    let mut cpus = Vec::new();
    let mut counts = (0, 0, 0);
    for _ in 0..runs {
        let (clock, cpu) = (Instant::now(), process_cpu_seconds());
        let found = surface_targets(Catalogue::shipped(), &limits);
        walls.push(clock.elapsed().as_secs_f64());
        cpus.extend(cpu.zip(process_cpu_seconds()).map(|(a, b)| b - a));
        counts = (
            found.len(),
            found.iter().map(|(_, f)| f.targets.len()).sum(),
            found.iter().map(|(_, f)| f.undecided.len()).sum(),
        );
    }
    GenusTargets {
        genus,
        surfaces: counts.0,
        targets: counts.1,
        undecided: counts.2,
        seconds: super::bench::median(walls.into_iter()),
        cpu_seconds: (!cpus.is_empty()).then(|| super::bench::median(cpus.into_iter())),
    }
}

fn print_targets_bench(report: &TargetsBenchReport) {
    println!("genus  surfaces  targets  undecided  seconds  cpu s");
    for g in &report.genera {
        let cpu = g.cpu_seconds.map_or("-".to_string(), |c| format!("{c:.2}"));
        println!(
            "{:>5}  {:>8}  {:>7}  {:>9}  {:>7.2}  {cpu:>5}",
            g.genus, g.surfaces, g.targets, g.undecided, g.seconds
        );
    }
    println!(
        "{} genera in {:.1} s on {} threads (median of {} runs each); slowest: genus {} in {:.2} s",
        report.genera.len(),
        report.total_seconds,
        report.threads,
        report.runs,
        report
            .slowest_genus
            .map_or("-".to_string(), |g| g.to_string()),
        report.slowest_seconds
    );
}

/// CPU seconds of this process, every thread (Linux `/proc/self/stat`, in clock ticks of 1/100 s,
/// the kernel's USER_HZ on every Linux architecture regmap builds for).
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the fields after the command name, which is in parentheses and may hold spaces
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
    // utime and stime are fields 14 and 15 of the line: 11 and 12 counted from the state (3)
    Some((ticks(11)? + ticks(12)?) / 100.0)
}
