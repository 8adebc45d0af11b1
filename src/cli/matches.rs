//! `regmap match NAME`: the targets a map (or dual) could be drawn on, found by looking its
//! genus-0 subgroups up in the index of targets of its genus.

use super::{CliError, print_json, print_text};
use regmap::align::matching::{dart_matches, matches};
use regmap::catalog::Catalogue;
use regmap::chiral::ChiralMap;
use regmap::surface::Surface;
use std::fmt::Write as _;

/// List the targets a map could be drawn on: target id, |H|, signature, structure of H.
///
/// A match means genus, |H|, the signature and the fingerprint of H agree between a subgroup H_S
/// of the map's rotation group (up to conjugacy) and a target's H_T; `regmap align` proves it.
/// A chiral map (Cg.i) is matched in its rotation group on darts, H_S given in x, y and Y = y⁻¹;
/// its alignment is not built yet.
#[derive(clap::Args)]
pub struct MatchArgs {
    /// Map name, e.g. R7.1, R3.1' (dual).
    name: String,
    /// Print a JSON array instead of a table.
    #[arg(long)]
    json: bool,
    /// Match against the targets doubled from these bases (repeatable) instead of the library's:
    /// a reflexible map of genus ≥ 2 gives recursive targets (`R5.4+d/M/16a`), which align but
    /// have no 3D mesh yet.
    #[arg(long = "base", value_name = "NAME")]
    bases: Vec<String>,
}

pub fn run(args: MatchArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let map = catalogue.find(&args.name)?;
    let index = super::target_index(catalogue, &args.bases, map.genus() as i64)?;
    let found = if map.is_chiral() {
        let chiral = ChiralMap::build(map).map_err(|e| CliError::failure(e.to_string()))?;
        dart_matches(&chiral, &index)
    } else {
        matches(&Surface::regular(map)?, &index)
    };
    if args.json {
        return print_json(&found);
    }
    // Built whole, then written once: a reader that stops early (`| head`) is no error.
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{:<34} {:>6}  {:<28} {:<16} H_S class",
        "target", "|H|", "signature", "structure"
    );
    for m in &found {
        let structure = m.structure.clone().unwrap_or_else(|| {
            format!(
                "orders {:?}, centre {}, derived {}",
                m.fingerprint.element_orders, m.fingerprint.centre, m.fingerprint.derived
            )
        });
        let _ = writeln!(
            text,
            "{:<34} {:>6}  {:<28} {:<16} <{}> ({} conjugates)",
            m.target,
            m.h_order,
            m.signature,
            structure,
            m.map_subgroup.join(", "),
            m.conjugates
        );
    }
    print_text(&text)?;
    eprintln!(
        "{} matches of {} among {} targets of genus {}",
        found.len(),
        map.name(),
        index.targets.len(),
        map.genus()
    );
    Ok(())
}
