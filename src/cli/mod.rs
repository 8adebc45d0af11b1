//! Command-line parsing and dispatch. Each subcommand lives in its own file and only turns library
//! results into text, JSON or files.

/// `println!` through [`print_text`]: a reader that stops early is no error, a full disk is.
macro_rules! say {
    ($($arg:tt)*) => {
        crate::regmap_cli::print_text(&format!("{}\n", format_args!($($arg)*)))
    };
}

mod align;
mod bench;
mod bench_peers;
mod bench_polyhedral;
mod bench_targets;
mod build;
mod census;
mod check;
mod gallery;
mod info;
mod list;
mod matches;
mod model;
mod plane;
mod polyhedral;
mod polyhedral_print;
mod search;
mod target;
mod targets;
mod verify;

use clap::{Parser, Subcommand};
use regmap::fabricate::manifold::{Backend, set_backend};
use std::fs;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "regmap",
    version,
    about = "Regular maps from Conder's catalogue: flag groups, plane models, space models, prints",
    long_about = "Regular maps from Marston Conder's catalogue (genus 2–101) and the genus-0 and \
                  genus-1 maps, each enumerated as a permutation group on its flags.\n\n\
                  Names: Rg.i (reflexible maps of Conder's list, the i-th of genus g), Cg.i (its \
                  chiral maps, the i-th chiral entry of genus g, enumerated as rotation groups on \
                  darts), tetrahedron, octahedron, cube, icosahedron, dodecahedron, hosohedron-n, \
                  dihedron-n, T<p><q>-<b>-<c> for the torus map {p,q}_(b,c). Append ' for the \
                  dual (R3.1'), ~ for the mirror image of a chiral map (C7.1~), or both (C7.1~')."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Which Manifold builds the solids: `rust` (the pure-Rust port, always built) or `c`
    /// (Manifold's C API, in binaries built with `--features manifold-c`).
    #[arg(long, global = true, value_enum, default_value_t = Backend::default())]
    backend: Backend,
}

#[derive(Subcommand)]
enum Command {
    List(list::ListArgs),
    Info(info::InfoArgs),
    Model(model::ModelArgs),
    Search(search::SearchArgs),
    Verify(verify::VerifyArgs),
    Bench(bench::BenchArgs),
    Plane(plane::PlaneArgs),
    Targets(targets::TargetsArgs),
    Target(target::TargetArgs),
    Build(build::BuildArgs),
    Check(check::CheckArgs),
    Match(matches::MatchArgs),
    Align(align::AlignArgs),
    Gallery(gallery::GalleryArgs),
    Polyhedral(polyhedral::PolyhedralArgs),
    VerifyPolyhedral(polyhedral::VerifyPolyhedralArgs),
    PolyhedralPrint(polyhedral_print::PolyhedralPrintArgs),
}

/// A failure to report: the message and the exit status.
pub struct CliError {
    pub message: String,
    pub status: u8,
}

impl CliError {
    /// Bad input from the user (unknown name, bad value): exit status 2.
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            status: 2,
        }
    }

    /// A computation or I/O that failed: exit status 1.
    pub fn failure(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            status: 1,
        }
    }
}

impl From<regmap::catalog::CatalogueError> for CliError {
    fn from(e: regmap::catalog::CatalogueError) -> Self {
        CliError::input(e.to_string())
    }
}

impl From<regmap::group::EnumerationError> for CliError {
    fn from(e: regmap::group::EnumerationError) -> Self {
        CliError::failure(e.to_string())
    }
}

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = set_backend(cli.backend) {
        eprintln!("regmap: {e}");
        return ExitCode::from(2);
    }
    let result = match cli.command {
        Command::List(args) => list::run(args),
        Command::Info(args) => info::run(args),
        Command::Model(args) => model::run(args),
        Command::Search(args) => search::run(args),
        Command::Verify(args) => verify::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Plane(args) => plane::run(args),
        Command::Targets(args) => targets::run(args),
        Command::Target(args) => target::run(args),
        Command::Build(args) => build::run(args),
        Command::Check(args) => check::run(args),
        Command::Match(args) => matches::run(args),
        Command::Align(args) => align::run(args),
        Command::Gallery(args) => gallery::run(args),
        Command::Polyhedral(args) => polyhedral::run(args),
        Command::VerifyPolyhedral(args) => polyhedral::run_verify(args),
        Command::PolyhedralPrint(args) => polyhedral_print::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("regmap: {}", e.message);
            ExitCode::from(e.status)
        }
    }
}

/// Prints a value as pretty JSON on standard output.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::failure(format!("cannot write JSON: {e}")))?;
    print_text(&format!("{text}\n"))
}

/// Writes to standard output; a reader that stops early (`regmap list | head`) is no error.
pub fn print_text(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::failure(format!(
            "cannot write to standard output: {e}"
        ))),
        _ => Ok(()),
    }
}

/// Writes to a temporary file beside the target, then renames it over the target, so a reader
/// never sees half a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let fail =
        |e: std::io::Error| CliError::failure(format!("cannot write {}: {e}", path.display()));
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir).map_err(fail)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = fs::File::create(&temporary)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| fs::rename(&temporary, path));
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result.map_err(fail)
}

/// Runs `work` with a spinner on standard error (hidden when it is not a terminal) that names
/// each target `work` reports trying: comparing targets can take minutes.
pub fn showing_targets<T>(
    map: &str,
    work: impl FnOnce(&dyn Fn(regmap::mapping::model::TargetProgress)) -> T,
) -> T {
    let spinner = indicatif::ProgressBar::new_spinner().with_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            .expect("constant template"),
    );
    spinner.set_message(format!("{map}: matching targets"));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let out = work(&|at| {
        spinner.set_message(format!(
            "{map}: target {}/{} {}",
            at.place, at.of, at.target
        ))
    });
    spinner.finish_and_clear();
    out
}

/// The targets of one genus a map is matched with: the library's, or with `--base` those
/// doubled from the named bases (recursive targets where a base has genus ≥ 2).
pub fn target_index(
    catalogue: &regmap::catalog::Catalogue,
    bases: &[String],
    genus: i64,
) -> Result<regmap::align::matching::TargetIndex, CliError> {
    use regmap::align::matching::TargetIndex;
    if bases.is_empty() {
        return Ok(TargetIndex::of_genus(catalogue, genus));
    }
    Ok(TargetIndex::on_bases(&base_maps(catalogue, bases)?, genus))
}

/// The maps `--base` names, each reflexible (a chiral map has no reflections to double).
pub fn base_maps<'c>(
    catalogue: &'c regmap::catalog::Catalogue,
    names: &[String],
) -> Result<Vec<regmap::catalog::MapRef<'c>>, CliError> {
    let mut maps = Vec::new();
    for name in names {
        let map = catalogue.find(name)?;
        if map.is_chiral() {
            return Err(CliError::input(format!(
                "--base {name}: a chiral map has no reflections to double; give a reflexible map"
            )));
        }
        maps.push(map);
    }
    Ok(maps)
}
