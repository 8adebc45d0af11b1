//! The `regmap` command line: a thin layer over the library; see `regmap --help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    regmap_cli::run()
}

#[path = "cli/mod.rs"]
mod regmap_cli;
