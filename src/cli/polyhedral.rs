//! `regmap polyhedral NAME` (search for a polyhedral realization of a triangle map) and
//! `regmap verify-polyhedral FILE --map NAME` (check a certificate alone).

use super::{CliError, print_json, write_atomically};
use regmap::catalog::{Catalogue, MapRef};
use regmap::polyhedral::certificate::{self, Certificate, Summary};
use regmap::polyhedral::search::{
    SearchOptions, SearchReport, Start, TEMPERATURE, start_from_model, untangle,
};
use regmap::polyhedral::symmetry::SymmetryChoice;
use regmap::polyhedral::{Complex, PolyhedralError, map_complex};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Search for a polyhedral realization of a triangle map {3,q}: flat triangles, straight edges,
/// no two faces meeting except in a common side or corner, proven by exact predicates.
///
/// Stops with exit status 2 when the map is not a simplicial complex (it then has no
/// realization). Otherwise starts from the map vertices of its space model, straightens the
/// faces, and moves vertices (seeded) until no pair of triangles meets improperly or the budget
/// ends. On success writes DIR/NAME/polyhedron.obj and DIR/NAME/certificate.json; otherwise
/// DIR/NAME/best.obj and exit status 1.
#[derive(clap::Args)]
pub struct PolyhedralArgs {
    /// Map name, e.g. R3.1.
    name: String,
    /// Directory for the files (a subdirectory per map).
    #[arg(long, default_value = "output/polyhedral")]
    out: PathBuf,
    /// Seed of the random moves.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seconds the untangling may take (the space model is built first, outside it).
    #[arg(long, default_value_t = 60.0)]
    budget: f64,
    #[command(flatten)]
    search: SearchArgs,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// How the search runs, for `regmap polyhedral` and `regmap bench polyhedral` alike.
#[derive(clap::Args)]
pub(super) struct SearchArgs {
    /// The rotation the moves keep: `off`, `auto` (the highest order the space model carries,
    /// if any), or an order such as 7.
    #[arg(long, default_value_t = SymmetryChoice::Off)]
    symmetry: SymmetryChoice,
    /// Target id (see `regmap targets`) whose space model is the start; by default the best
    /// model over the targets of the map's genus.
    #[arg(long)]
    target: Option<String>,
    /// How far a move may raise the tangle (Metropolis, in pair weights per moved vertex);
    /// 0 keeps only moves that do not raise it.
    #[arg(long, default_value_t = TEMPERATURE)]
    temperature: f64,
}

impl SearchArgs {
    /// The search's options with this seed and budget, or an input error naming the value
    /// that is not a number of seconds or not a temperature.
    pub(super) fn options(&self, seed: u64, budget: f64) -> Result<SearchOptions, CliError> {
        if !(budget.is_finite() && budget >= 0.0) {
            let message = format!("--budget {budget} is not a number of seconds");
            return Err(CliError::input(message));
        }
        let temperature = self.temperature;
        if !(temperature.is_finite() && temperature >= 0.0) {
            let message = format!("--temperature {temperature} is not a number 0 or more");
            return Err(CliError::input(message));
        }
        Ok(SearchOptions {
            seed,
            budget: Duration::from_secs_f64(budget),
            symmetry: self.symmetry,
            temperature,
        })
    }

    /// The straightened space model the search starts from.
    pub(super) fn start(&self, map: MapRef) -> Result<Start, CliError> {
        start_from_model(map, self.target.as_deref()).map_err(|e| CliError::failure(e.to_string()))
    }
}

/// Check a polyhedral certificate alone against a map: the triangles are the map's faces up to
/// relabelling the vertices, and every pair of triangles meets only where the map says (exact
/// tests on the certificate's integer coordinates). Exit status 2 on any failure.
#[derive(clap::Args)]
pub struct VerifyPolyhedralArgs {
    /// The certificate, e.g. output/polyhedral/R3.1/certificate.json.
    file: PathBuf,
    /// The map it should realize.
    #[arg(long)]
    map: String,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct SearchOutput {
    map: String,
    target: String,
    #[serde(flatten)]
    report: SearchReport,
    summary: Option<Summary>,
    files: Vec<String>,
}

/// The complex of a named map, or an input error: unknown, not triangles, not simplicial.
fn named_complex(map: MapRef) -> Result<Complex, CliError> {
    map_complex(map).map_err(|e| match e {
        PolyhedralError::Enumeration(e) => CliError::failure(e.to_string()),
        other => CliError::input(other.to_string()),
    })
}

pub fn run(args: PolyhedralArgs) -> Result<(), CliError> {
    let map = Catalogue::shipped().find(&args.name)?;
    named_complex(map)?;
    let options = args.search.options(args.seed, args.budget)?;
    let start = args.search.start(map)?;
    let name = map.name();
    let outcome = untangle(&name, start.polyhedron, options);
    let dir = args.out.join(&name);
    let mut files = Vec::new();
    let mut write = |file: &str, text: String| -> Result<(), CliError> {
        let path = dir.join(file);
        write_atomically(&path, text.as_bytes())?;
        files.push(path.display().to_string());
        Ok(())
    };
    let summary = match &outcome.certificate {
        Some(cert) => {
            write("polyhedron.obj", cert.obj())?;
            let json = serde_json::to_string_pretty(cert)
                .map_err(|e| CliError::failure(format!("cannot write JSON: {e}")))?;
            write("certificate.json", json)?;
            Some(cert.summary.clone())
        }
        None => {
            let header = format!("{name}: best attempt (not a realization)");
            write("best.obj", outcome.last.obj(&header))?;
            None
        }
    };
    let output = SearchOutput {
        map: name,
        target: start.target,
        report: outcome.report,
        summary,
        files,
    };
    print_search(&output, args.json)?;
    if output.report.certified {
        Ok(())
    } else {
        Err(CliError::failure(format!(
            "{}: no realization within {} s; the fewest improper pairs reached: {}",
            output.map, args.budget, output.report.best_improper
        )))
    }
}

fn print_search(output: &SearchOutput, json: bool) -> Result<(), CliError> {
    if json {
        return print_json(output);
    }
    let r = &output.report;
    say!(
        "{} (start from the space model on {}): {} improper pairs at the start, {} at best, \
         {} of {} moves kept, {:.1} s",
        output.map,
        output.target,
        r.start_improper,
        r.best_improper,
        r.moves_kept,
        r.moves_tried,
        r.seconds
    )?;
    if let Some(s) = &r.symmetry {
        say!(
            "{}: the moves kept a rotation of order {} ({} vertex orbits; the space model was \
             {:.3} edge lengths from it)",
            output.map,
            s.order,
            s.orbits,
            s.misfit
        )?;
    }
    if let Some(s) = &output.summary {
        print_summary(&output.map, s)?;
    }
    for f in &output.files {
        say!("wrote {f}")?;
    }
    Ok(())
}

fn print_summary(map: &str, s: &Summary) -> Result<(), CliError> {
    let contacts: Vec<String> = s.contacts.iter().map(|(k, n)| format!("{k} {n}")).collect();
    say!(
        "{map}: a polyhedral realization, {} vertices, {} triangles; pairs: {}; smallest \
         dihedral angle {:.2}°, smallest distance between faces that do not touch {:.4} \
         ({:.4} of the extent)",
        s.vertices,
        s.triangles,
        contacts.join(", "),
        s.min_dihedral_degrees,
        s.min_distance,
        s.min_distance_relative
    )
}

pub fn run_verify(args: VerifyPolyhedralArgs) -> Result<(), CliError> {
    let verified = verified_certificate(&args.file, &args.map)?;
    let name = verified.map.name();
    if args.json {
        print_json(&verified.summary)
    } else {
        print_summary(&name, &verified.summary)?;
        say!("{} realizes {name}: proved", args.file.display())
    }
}

/// A certificate read and proved against a named map, with the map's complex.
pub(super) struct Verified<'a> {
    pub map: MapRef<'a>,
    pub complex: Complex,
    pub certificate: Certificate,
    pub summary: Summary,
}

/// Reads `file` and proves it realizes the map `name`; any failure is an input error (exit
/// status 2) naming the file.
pub(super) fn verified_certificate(file: &Path, name: &str) -> Result<Verified<'static>, CliError> {
    let map = Catalogue::shipped().find(name)?;
    let complex = named_complex(map)?;
    let shown = file.display().to_string();
    let text = std::fs::read_to_string(file)
        .map_err(|e| CliError::input(format!("cannot read {shown}: {e}")))?;
    let certificate =
        Certificate::parse(&text, &shown).map_err(|e| CliError::input(e.to_string()))?;
    let summary = certificate::verify(&certificate, &complex).map_err(|e| {
        CliError::input(format!(
            "{shown} is not a realization of {}: {e}",
            map.name()
        ))
    })?;
    Ok(Verified {
        map,
        complex,
        certificate,
        summary,
    })
}
