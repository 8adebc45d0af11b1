//! `regmap list`: one line per map, computed from each map's flag group.

use super::{CliError, print_json, print_text};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use regmap::catalog::{Catalogue, MapRef};
use regmap::regular::{MapFacts, RegularMap};

/// List the catalogue: name, genus, {p,q}, Petrie length, V/E/F.
///
/// Names: Rg.i for Conder's reflexible maps of genus 2–101 (the i-th of genus g); C<g.i> for the
/// chiral entries of his list (shown with --chiral); tetrahedron, octahedron, cube, icosahedron,
/// dodecahedron; hosohedron-n {2,n} and dihedron-n {n,2} for 2 ≤ n ≤ 24; T<p><q>-<b>-<c> for the
/// torus maps {4,4}_(b,c), {3,6}_(b,c), {6,3}_(b,c) with c = 0 or c = b, 1 ≤ b ≤ 8. A trailing '
/// names the dual ({q,p}): R3.1'. With --duals each map that is not self-dual is followed by its dual.
#[derive(clap::Args)]
pub struct ListArgs {
    /// Only maps of this genus.
    #[arg(long)]
    genus: Option<u32>,
    /// Only maps of this type, as P,Q (e.g. 3,7).
    #[arg(long = "type", value_name = "P,Q", value_parser = parse_type)]
    map_type: Option<(u32, u32)>,
    /// Also list the chiral entries of Conder's list.
    #[arg(long)]
    chiral: bool,
    /// Also list the dual of every map that is not self-dual.
    #[arg(long)]
    duals: bool,
    /// Print a JSON array instead of a table.
    #[arg(long)]
    json: bool,
}

fn parse_type(text: &str) -> Result<(u32, u32), String> {
    let (p, q) = text
        .split_once(',')
        .ok_or_else(|| format!("expected P,Q such as 3,7, found {text:?}"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected P,Q with whole numbers, found {text:?}"))
    };
    Ok((number(p)?, number(q)?))
}

pub fn run(args: ListArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let mut wanted: Vec<MapRef> = Vec::new();
    for entry in &catalogue.entries {
        if !args.chiral && !entry.listed_reflexible {
            continue;
        }
        if args.genus.is_some_and(|g| g != entry.genus) {
            continue;
        }
        for dual in [false, true] {
            if dual && !args.duals {
                continue;
            }
            let map = MapRef { entry, dual };
            if args.map_type.is_none_or(|t| t == map.pq()) {
                wanted.push(map);
            }
        }
    }
    let bar = ProgressBar::new(wanted.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} maps enumerated ({eta})")
            .expect("constant template"),
    );
    let facts: Vec<Result<MapFacts, String>> = wanted
        .par_iter()
        .progress_with(bar.clone())
        .map(|&map| {
            RegularMap::build(map)
                .map(|r| r.facts())
                .map_err(|e| format!("{}: {e}", map.name()))
        })
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::with_capacity(facts.len());
    for f in facts {
        rows.push(f.map_err(CliError::failure)?);
    }
    // A self-dual map's dual is the map itself: drop those rows.
    if args.duals {
        rows.retain(|f| !(f.name.ends_with('\'') && f.self_dual));
    }
    if args.json {
        return print_json(&rows);
    }
    let mut table = format!(
        "{:<16} {:>5} {:>9} {:>6} {:>6} {:>6} {:>6}  notes\n",
        "name", "genus", "type", "petrie", "V", "E", "F"
    );
    for f in &rows {
        let mut notes = Vec::new();
        if !f.reflexible {
            notes.push("chiral");
        }
        if f.self_dual {
            notes.push("self-dual");
        }
        table.push_str(&format!(
            "{:<16} {:>5} {:>9} {:>6} {:>6} {:>6} {:>6}  {}\n",
            f.name,
            f.genus,
            format!("{{{},{}}}", f.p, f.q),
            f.petrie,
            f.vertices,
            f.edges,
            f.faces,
            notes.join(" ")
        ));
    }
    print_text(&table)
}
