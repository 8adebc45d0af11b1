//! `regmap search --build`: the print census. Every model the run realized is printed with a
//! profile, each by `regmap build` in a child process of its own (so a print's peak memory is
//! its own, and one that dies takes nothing else with it), and the outcome joins the map's
//! result: passed, style, print size, the checks that failed, seconds and peak MiB.

use super::CliError;
use super::search::SearchResult;
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use regmap::fabricate::manifold::backend;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Instant, SystemTime};

/// A check of `regmap build` that a print failed, by the name its report gives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailedCheck {
    /// Manifold refused a body.
    Manifold,
    /// A body is not a closed, consistently oriented 2-manifold.
    NotClosed,
    /// A body's components have other genera than its construction predicts.
    Genus,
    /// A body has other than the expected number of boundary components (a sealed cavity its
    /// profile forbids).
    Boundaries,
    /// A body's triangles cross each other.
    SelfIntersections,
    /// The union or the frame has walls under the profile's minimum.
    ThinWalls,
    /// The colour bodies overlap.
    Overlap,
    /// `regmap build` wrote no report: no space model, or the build failed before checking.
    NoReport,
    /// `regmap build` ran longer than the census's limit per print and was killed.
    TimedOut,
}

impl fmt::Display for FailedCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = serde_json::to_value(self).expect("a unit variant serializes");
        f.write_str(text.as_str().expect("as a string"))
    }
}

/// The outcome of one map's print.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PrintResult {
    /// Every check passed.
    pub passed: bool,
    /// The body style printed (the profile's, or painted where tubes found no room).
    pub style: Option<String>,
    /// The longest side of the print, mm.
    pub size_mm: Option<f64>,
    /// The checks that failed, each once.
    pub failed: Vec<FailedCheck>,
    /// Wall-clock seconds of the whole `regmap build`, space model included.
    pub seconds: f64,
    /// The build's peak resident memory, MiB.
    pub peak_mib: Option<f64>,
    /// The place of the layout printed among the map's layouts, from 1 (absent for a map of
    /// genus 0 or 1, and in results written before it was recorded).
    #[serde(default)]
    pub layout_place: Option<usize>,
    /// The prints made to find it, those that failed included.
    #[serde(default)]
    pub prints: Option<usize>,
    /// What `regmap build` said on standard error when it failed (its last line).
    pub message: Option<String>,
}

/// The parts of `report.json` the census reads.
#[derive(Deserialize)]
struct Report {
    style: String,
    profile: ReportProfile,
    bodies: Vec<ReportBody>,
    union: ReportBody,
    overlap_volume: f64,
    passed: bool,
    timings: ReportTimings,
    #[serde(default)]
    layout: Option<ReportLayout>,
}

#[derive(Deserialize)]
struct ReportLayout {
    place: usize,
    prints: usize,
}

#[derive(Deserialize)]
struct ReportProfile {
    print: ReportPrint,
}

#[derive(Deserialize)]
struct ReportPrint {
    size: f64,
}

#[derive(Deserialize)]
struct ReportTimings {
    peak_memory_mib: std::collections::BTreeMap<String, f64>,
}

#[derive(Deserialize)]
struct ReportBody {
    role: String,
    manifold_status: String,
    watertight: bool,
    two_manifold: bool,
    oriented: bool,
    genus_ok: bool,
    /// Absent from reports written before the boundary check, which all passed it.
    #[serde(default = "passed_by_default")]
    boundaries_ok: bool,
    self_intersections: usize,
    wall: ReportWall,
    volume: f64,
}

#[derive(Deserialize)]
struct ReportWall {
    thin_triangles: usize,
}

fn passed_by_default() -> bool {
    true
}

impl Report {
    /// The failed checks by name, in the order the report lists them.
    fn failed(&self) -> Vec<FailedCheck> {
        let mut failed = Vec::new();
        for b in self.bodies.iter().chain([&self.union]) {
            let judged_walls = b.role == "frame" || b.role == "union";
            for (fails, check) in [
                (b.manifold_status != "ok", FailedCheck::Manifold),
                (
                    !(b.watertight && b.two_manifold && b.oriented),
                    FailedCheck::NotClosed,
                ),
                (!b.genus_ok, FailedCheck::Genus),
                (!b.boundaries_ok, FailedCheck::Boundaries),
                (b.self_intersections > 0, FailedCheck::SelfIntersections),
                (
                    judged_walls && b.wall.thin_triangles > 0,
                    FailedCheck::ThinWalls,
                ),
            ] {
                if fails && !failed.contains(&check) {
                    failed.push(check);
                }
            }
        }
        // Overlap beyond rounding, judged as the report does.
        if regmap::fabricate::report::overlapping(self.overlap_volume, self.union.volume) {
            failed.push(FailedCheck::Overlap);
        }
        failed
    }
}

/// What the census needs to run a print.
pub struct CensusPlan<'a> {
    /// Profile name or TOML path, passed to `regmap build --profile`.
    pub profile: &'a str,
    /// Where the prints go: `OUT/NAME/`.
    pub out: &'a Path,
    /// Worker threads, each running one child at a time.
    pub jobs: Option<usize>,
    /// Wall-clock limit of one print: a build still running then is killed and recorded as
    /// [`FailedCheck::TimedOut`].
    pub print_seconds: f64,
}

/// Prints every realized map of `results` and records each outcome in its result.
pub fn print_realized(results: &mut [SearchResult], plan: &CensusPlan) -> Result<(), CliError> {
    let exe = std::env::current_exe()
        .map_err(|e| CliError::failure(format!("cannot find this binary: {e}")))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::failure(format!("cannot start workers: {e}")))?;
    let realized: Vec<&mut SearchResult> = results.iter_mut().filter(|r| r.realized).collect();
    let bar = ProgressBar::new(realized.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} prints ({elapsed}, eta {eta})")
            .expect("constant template"),
    );
    pool.install(|| {
        realized
            .into_par_iter()
            .progress_with(bar.clone())
            .for_each(|r| r.print = Some(print_one(&exe, &r.name, plan)));
    });
    bar.finish_and_clear();
    Ok(())
}

/// How a child build ended.
enum Ended {
    /// It exited, with its standard error.
    Exited(std::process::ExitStatus, Vec<u8>),
    /// It ran past the limit and was killed.
    TimedOut,
}

/// How often a running build is looked at: short beside the seconds a print takes, long
/// enough that waiting costs no CPU worth measuring.
const POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Runs the command to its end or until `limit` seconds have passed, then kills it. Its
/// standard output is dropped and its standard error read on a thread of its own, so a child
/// that writes much never blocks on a full pipe.
fn run_limited(command: &mut Command, limit: f64) -> std::io::Result<Ended> {
    use std::io::Read as _;
    use std::process::Stdio;
    let clock = Instant::now();
    let mut child = command
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()?;
    let mut stderr = child.stderr.take().expect("stderr is piped");
    let reader = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = stderr.read_to_end(&mut text);
        text
    });
    loop {
        if let Some(status) = child.try_wait()? {
            let text = reader.join().unwrap_or_default();
            return Ok(Ended::Exited(status, text));
        }
        if clock.elapsed().as_secs_f64() > limit {
            child.kill()?;
            child.wait()?;
            return Ok(Ended::TimedOut);
        }
        std::thread::sleep(POLL);
    }
}

/// One print, by `regmap build` in a child process.
fn print_one(exe: &PathBuf, name: &str, plan: &CensusPlan) -> PrintResult {
    let (clock, started) = (Instant::now(), SystemTime::now());
    let mut command = Command::new(exe);
    command
        .args(["build", name, "--profile", plan.profile])
        .arg("--out")
        .arg(plan.out)
        .args(["--backend", &backend().to_string()]);
    let ended = run_limited(&mut command, plan.print_seconds);
    let seconds = clock.elapsed().as_secs_f64();
    let message = message_of(&ended, plan.print_seconds);
    // A killed build may have left a report of an earlier stage: it is not this print's.
    let report = match ended {
        Ok(Ended::TimedOut) => Err(FailedCheck::TimedOut),
        _ => fresh_report(&plan.out.join(name).join("report.json"), started)
            .ok_or(FailedCheck::NoReport),
    };
    match report {
        Ok(report) => PrintResult {
            passed: report.passed,
            style: Some(report.style.clone()),
            size_mm: Some(report.profile.print.size),
            failed: report.failed(),
            seconds,
            peak_mib: report
                .timings
                .peak_memory_mib
                .values()
                .copied()
                .reduce(f64::max),
            layout_place: report.layout.as_ref().map(|l| l.place),
            prints: report.layout.as_ref().map(|l| l.prints),
            message,
        },
        Err(failed) => PrintResult {
            passed: false,
            style: None,
            size_mm: None,
            failed: vec![failed],
            seconds,
            peak_mib: None,
            layout_place: None,
            prints: None,
            message,
        },
    }
}

/// What a build that did not succeed said: the last line of its standard error, or why it
/// ended without one.
fn message_of(ended: &std::io::Result<Ended>, limit: f64) -> Option<String> {
    match ended {
        Ok(Ended::Exited(status, _)) if status.success() => None,
        Ok(Ended::Exited(_, stderr)) => String::from_utf8_lossy(stderr)
            .lines()
            .last()
            .map(str::to_string),
        Ok(Ended::TimedOut) => Some(format!("killed after {limit} s, the limit per print")),
        Err(e) => Some(format!("cannot run regmap build: {e}")),
    }
}

/// The report at `path` if this build wrote it (not one left by an earlier run).
fn fresh_report(path: &Path, started: SystemTime) -> Option<Report> {
    let written = std::fs::metadata(path).and_then(|m| m.modified()).ok()?;
    if written < started {
        return None;
    }
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// The census lines of the summary: passes by genus band, with tubes and painted apart, and
/// how often each check failed.
pub fn summary(results: &[SearchResult]) -> String {
    use std::fmt::Write as _;
    let printed: Vec<(&SearchResult, &PrintResult)> = results
        .iter()
        .filter_map(|r| r.print.as_ref().map(|p| (r, p)))
        .collect();
    if printed.is_empty() {
        return String::new();
    }
    let passed = printed.iter().filter(|(_, p)| p.passed).count();
    let mut text = format!(
        "prints: {passed} of {} realized models pass every check\n\
         genus    passed/printed  with tubes  painted\n",
        printed.len()
    );
    for (lo, hi) in super::search::GENUS_BANDS {
        let band: Vec<&PrintResult> = printed
            .iter()
            .filter(|(r, _)| (lo..=hi).contains(&r.genus))
            .map(|(_, p)| *p)
            .collect();
        if band.is_empty() {
            continue;
        }
        let pass = |style: Option<&str>| {
            band.iter()
                .filter(|p| p.passed && style.is_none_or(|s| p.style.as_deref() == Some(s)))
                .count()
        };
        let tubes = pass(None) - pass(Some("painted"));
        let _ = writeln!(
            text,
            "{:>7}  {:>6}/{:<7}  {:>10}  {:>7}",
            format!("{lo}–{hi}"),
            pass(None),
            band.len(),
            tubes,
            pass(Some("painted"))
        );
    }
    let mut counts: std::collections::BTreeMap<FailedCheck, usize> = Default::default();
    for (_, p) in &printed {
        for &c in &p.failed {
            *counts.entry(c).or_default() += 1;
        }
    }
    if !counts.is_empty() {
        let list: Vec<String> = counts.iter().map(|(c, n)| format!("{c} {n}")).collect();
        let _ = writeln!(text, "failed checks: {}", list.join(", "));
    }
    let timed_out: Vec<&str> = printed
        .iter()
        .filter(|(_, p)| p.failed.contains(&FailedCheck::TimedOut))
        .map(|(r, _)| r.name.as_str())
        .collect();
    if !timed_out.is_empty() {
        let _ = writeln!(
            text,
            "killed at the limit per print: {}",
            timed_out.join(", ")
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report whose union and one tile body pass everything, as JSON.
    fn passing() -> serde_json::Value {
        let body = |role: &str| {
            serde_json::json!({
                "role": role, "manifold_status": "ok", "watertight": true, "two_manifold": true,
                "oriented": true, "genus_ok": true, "boundaries_ok": true, "self_intersections": 0,
                "wall": { "thin_triangles": 0 }, "volume": 100.0
            })
        };
        serde_json::json!({
            "style": "shell", "profile": { "print": { "size": 100.0 } },
            "bodies": [body("tiles"), body("frame")], "union": body("union"),
            "overlap_volume": 0.0, "passed": true,
            "timings": { "peak_memory_mib": { "bodies": 12.0, "checks": 30.0 } }
        })
    }

    fn failed(report: serde_json::Value) -> Vec<FailedCheck> {
        serde_json::from_value::<Report>(report).unwrap().failed()
    }

    #[test]
    fn each_failure_of_a_report_is_named_once_and_only_it() {
        assert_eq!(failed(passing()), vec![]);
        let cases: [(&str, &str, serde_json::Value, Option<FailedCheck>); 8] = [
            (
                "union",
                "manifold_status",
                "not manifold".into(),
                Some(FailedCheck::Manifold),
            ),
            (
                "tiles",
                "watertight",
                false.into(),
                Some(FailedCheck::NotClosed),
            ),
            (
                "frame",
                "oriented",
                false.into(),
                Some(FailedCheck::NotClosed),
            ),
            ("tiles", "genus_ok", false.into(), Some(FailedCheck::Genus)),
            (
                "union",
                "boundaries_ok",
                false.into(),
                Some(FailedCheck::Boundaries),
            ),
            (
                "union",
                "self_intersections",
                3.into(),
                Some(FailedCheck::SelfIntersections),
            ),
            (
                "frame",
                "wall",
                serde_json::json!({ "thin_triangles": 5 }),
                Some(FailedCheck::ThinWalls),
            ),
            // Tiles end in thin wedges against their tubes: their walls are not judged.
            (
                "tiles",
                "wall",
                serde_json::json!({ "thin_triangles": 5 }),
                None,
            ),
        ];
        for (role, key, value, expected) in cases {
            let mut report = passing();
            let body = if role == "union" {
                &mut report["union"]
            } else {
                let k = usize::from(role == "frame");
                &mut report["bodies"][k]
            };
            body[key] = value.clone();
            // The same failure in two bodies is still one check.
            report["bodies"][0][key] = value;
            assert_eq!(
                failed(report),
                expected.into_iter().collect::<Vec<_>>(),
                "{role} {key}"
            );
        }
        let mut report = passing();
        report["overlap_volume"] = 0.5.into();
        assert_eq!(failed(report), vec![FailedCheck::Overlap]);
    }

    #[test]
    fn check_names_are_their_json_names() {
        for check in [
            FailedCheck::NotClosed,
            FailedCheck::SelfIntersections,
            FailedCheck::NoReport,
        ] {
            let json = serde_json::to_string(&check).unwrap();
            assert_eq!(json, format!("\"{check}\""));
            assert_eq!(serde_json::from_str::<FailedCheck>(&json).unwrap(), check);
        }
    }
}
