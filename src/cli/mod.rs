//! Command-line parsing and dispatch. Each subcommand lives in its own file and only turns library
//! results into text, JSON or files.

mod align;
mod bench;
mod bench_peers;
mod info;
mod list;
mod matches;
mod plane;
mod targets;
mod verify;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "regmap",
    version,
    about = "Regular maps from Conder's catalogue: flag groups, plane models, space models, prints",
    long_about = "Regular maps from Marston Conder's catalogue (genus 2–101) and the genus-0 and \
                  genus-1 maps, each enumerated as a permutation group on its flags.\n\n\
                  Names: Rg.i (reflexible maps of Conder's list), C<g.i> (its chiral entries), \
                  tetrahedron, octahedron, cube, icosahedron, dodecahedron, hosohedron-n, dihedron-n, \
                  T<p><q>-<b>-<c> for the torus map {p,q}_(b,c). Append ' for the dual: R3.1'."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    List(list::ListArgs),
    Info(info::InfoArgs),
    Verify(verify::VerifyArgs),
    Bench(bench::BenchArgs),
    Plane(plane::PlaneArgs),
    Targets(targets::TargetsArgs),
    Match(matches::MatchArgs),
    Align(align::AlignArgs),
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
    let result = match cli.command {
        Command::List(args) => list::run(args),
        Command::Info(args) => info::run(args),
        Command::Verify(args) => verify::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Plane(args) => plane::run(args),
        Command::Targets(args) => targets::run(args),
        Command::Match(args) => matches::run(args),
        Command::Align(args) => align::run(args),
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
    println!("{text}");
    Ok(())
}
