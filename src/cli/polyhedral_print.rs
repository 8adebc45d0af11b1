//! `regmap polyhedral-print FILE --map NAME`: the print of a proven polyhedral realization,
//! checked and exported into `DIR/NAME-polyhedron/` with the files of `regmap build`.

use super::build::{PrintChoice, checks_failed, say_bodies};
use super::polyhedral::verified_certificate;
use super::{CliError, print_json};
use regmap::fabricate::package::{BuildReport, write_print};
use regmap::polyhedral::print::{PolyhedronPrintError, print_polyhedron};
use regmap::regular::RegularMap;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Print a polyhedral realization: each map face a flat triangle, coloured as the map's
/// space-model print is (neighbours differ), the edges straight, the vertices balls, built and checked as
/// `regmap build` does (STL, OBJ + MTL, 3MF, GLB, preview.png, report.json and report.md).
///
/// The certificate is proved against the map first (as `verify-polyhedral` does); a file that
/// cannot be read, is not a certificate, or does not realize the map is refused with exit
/// status 2. The files go to OUT/NAME-polyhedron/, written through a temporary folder. Exit
/// status 1 when a check of the print fails (the files are still written, for inspection).
#[derive(clap::Args)]
pub struct PolyhedralPrintArgs {
    /// The certificate, e.g. tests/data/polyhedral-R3.1.json.
    file: PathBuf,
    /// The map it realizes.
    #[arg(long)]
    map: String,
    #[command(flatten)]
    print: PrintChoice,
    /// Output folder; the files go to OUT/NAME-polyhedron/.
    #[arg(long, default_value = "output")]
    out: PathBuf,
    /// Print the report as JSON (report.json's contents and the folder).
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct PrintOutput<'a> {
    folder: String,
    #[serde(flatten)]
    report: &'a BuildReport,
}

pub fn run(args: PolyhedralPrintArgs) -> Result<(), CliError> {
    let profile = args.print.profile()?;
    let verified = verified_certificate(&args.file, &args.map)?;
    let name = verified.map.name();
    if !args.json {
        say!("{} realizes {name}: proved", args.file.display())?;
    }
    let regular = RegularMap::build(verified.map)?;
    let print = print_polyhedron(
        &regular,
        &verified.complex,
        &verified.certificate,
        &profile,
        args.print.style,
    )
    .map_err(|e| match e {
        PolyhedronPrintError::Fabricate(_) => CliError::failure(e.to_string()),
        other => CliError::input(other.to_string()),
    })?;
    let mut report = BuildReport {
        map: print.facts,
        // Polyhedral realizations are of reflexible maps only (`polyhedral::map_complex`).
        hand: None,
        profile,
        grown: None,
        layout: None,
        checks: print.checks,
        timings: print.timings,
        files: Vec::new(),
    };
    let folder = format!("{name}-polyhedron");
    let dir = write_print(
        &args.out,
        &folder,
        &print.fabrication,
        &mut report,
        Instant::now(),
    )
    .map_err(|e| CliError::failure(format!("cannot write {}: {e}", args.out.display())))?;
    if args.json {
        print_json(&PrintOutput {
            folder: dir.display().to_string(),
            report: &report,
        })?;
    } else {
        say_stages(&report)?;
        say_bodies(&report)?;
        say!("wrote {}", dir.display())?;
    }
    if report.checks.passed {
        Ok(())
    } else {
        Err(checks_failed(&report, &dir))
    }
}

/// The style, size, verdict, time and peak memory, on one line.
fn say_stages(report: &BuildReport) -> Result<(), CliError> {
    let t = &report.timings;
    let verdict = if report.checks.passed {
        "every check passes".to_string()
    } else {
        format!("fails: {}", report.checks.failures())
    };
    say!(
        "{} polyhedron, {} style, {} mm, {} profile: {verdict}; bodies {:.1} s, checks {:.1} s, \
         export {:.1} s, peak {:.0} MiB",
        report.map.name,
        report.checks.style,
        report.profile.print.size,
        report.profile.name,
        t.bodies_ms / 1e3,
        t.checks_ms / 1e3,
        t.export_ms / 1e3,
        t.peak_memory_mib.export
    )
}
