//! `regmap bench enumerate`: coset enumeration of the whole list, timed against GAP and
//! libsemigroups on the same presentations in the same run.

use super::{CliError, print_json};
use regmap::catalog::{Catalogue, MapEntry, Source};
use regmap::group::{EnumerationLimits, enumerate};
use serde::Serialize;
use std::time::Instant;

/// Benchmarks (timings for the README; never run by the tests).
#[derive(clap::Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchKind,
}

#[derive(clap::Subcommand)]
enum BenchKind {
    /// Enumerate all presentations of Conder's list (full groups over a, b, c).
    Enumerate(EnumerateArgs),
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
    error: Option<String>,
}

pub fn run(args: BenchArgs) -> Result<(), CliError> {
    match args.what {
        BenchKind::Enumerate(a) => run_enumerate(a),
    }
}

fn run_enumerate(args: EnumerateArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let entries: Vec<&MapEntry> = catalogue
        .entries
        .iter()
        .filter(|e| matches!(e.source, Source::Conder { .. }))
        .collect();
    let mut times = Vec::with_capacity(entries.len());
    let mut defined = 0;
    let start = Instant::now();
    for e in &entries {
        let t = Instant::now();
        let table = enumerate(3, &e.relators, EnumerationLimits::default())
            .map_err(|err| CliError::failure(format!("{}: {err}", e.name)))?;
        defined += table.defined;
        times.push((e.name.clone(), t.elapsed().as_secs_f64(), table.defined));
    }
    let regmap_seconds = start.elapsed().as_secs_f64();
    times.sort_by(|a, b| b.1.total_cmp(&a.1));
    times.truncate(args.slowest);
    let peers = args
        .peers
        .iter()
        .map(|p| {
            let result = super::bench_peers::time_peer(p, &entries);
            PeerTime {
                peer: p.clone(),
                seconds: result.as_ref().ok().copied(),
                ratio_to_regmap: result.as_ref().ok().map(|s| s / regmap_seconds),
                error: result.err(),
            }
        })
        .collect();
    let report = EnumerateReport {
        presentations: entries.len(),
        regmap_seconds,
        regmap_cosets_defined: defined,
        regmap_peak_memory_mib: peak_memory_mib(),
        slowest: times,
        peers,
    };
    if args.json {
        return print_json(&report);
    }
    println!("{} presentations (Conder's list, full groups over a, b, c)", report.presentations);
    println!(
        "  regmap            {:>9.3} s   ({} cosets defined, peak memory {} MiB)",
        report.regmap_seconds,
        report.regmap_cosets_defined,
        report
            .regmap_peak_memory_mib
            .map_or("?".to_string(), |m| format!("{m:.0}"))
    );
    for p in &report.peers {
        match (&p.seconds, &p.error) {
            (Some(s), _) => println!(
                "  {:<17} {:>9.3} s   ({:.1}× regmap)",
                p.peer,
                s,
                p.ratio_to_regmap.unwrap_or(f64::NAN)
            ),
            (None, Some(e)) => println!("  {:<17} not run: {e}", p.peer),
            _ => {}
        }
    }
    println!("  slowest for regmap:");
    for (name, s, d) in &report.slowest {
        println!("    {name:<10} {:>8.2} ms  {d} cosets defined", s * 1e3);
    }
    Ok(())
}

/// Peak resident memory of this process (Linux), in MiB.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
