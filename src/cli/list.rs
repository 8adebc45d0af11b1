//! `regmap list`: one line per map, computed from each map's flag group (reflexible maps) or
//! rotation group on darts (chiral maps).

use super::{CliError, print_json, print_text};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use regmap::catalog::{Catalogue, MapRef};
use regmap::regular::MapFacts;

/// List the catalogue: name, genus, {p,q}, Petrie length, V/E/F.
///
/// Names: Rg.i for Conder's reflexible maps of genus 2–101 (the i-th of genus g); Cg.i for his
/// chiral maps (the i-th chiral entry of genus g in the list's order; shown with --chiral);
/// tetrahedron, octahedron, cube, icosahedron, dodecahedron; hosohedron-n {2,n} and dihedron-n
/// {n,2} for 2 ≤ n ≤ 102; T<p><q>-<b>-<c> for the torus maps {4,4}_(b,c), {3,6}_(b,c), {6,3}_(b,c)
/// with c = 0 or c = b, 1 ≤ b ≤ 10. A trailing ' names the dual ({q,p}): R3.1'. A trailing ~ names
/// the mirror image of a chiral map (C7.1~; C7.1~' is its dual). With --duals each map that is
/// not self-dual is followed by its dual; with --mirrors each chiral map by its mirror image.
///
/// Counts: Conder's list has 3378 reflexible entries, 6104 maps once duals are counted unless
/// self-dual, and 594 chiral entries, each standing for a mirror pair. A chiral map's dual is
/// counted unless it is the map itself (Conder's flag n, 19 entries) or its mirror image (127
/// entries, noted dual=mirror), and a mirror pair once: 1042 chiral maps, 2084 counting mirror
/// images apart. The summary line under the table counts the rows shown.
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
    /// Also list the mirror image of every chiral map (implies --chiral).
    #[arg(long)]
    mirrors: bool,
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
    let wanted = wanted_maps(Catalogue::shipped(), &args);
    let mut rows = map_facts(&wanted)?;
    // A self-dual map's dual is the map itself, and a dual that is the mirror image is already
    // listed as the mirror image (or, without --mirrors, stands for the same mirror pair): drop
    // those rows.
    if args.duals {
        rows.retain(|f| !(f.name.ends_with('\'') && (f.self_dual || f.dual_is_mirror)));
    }
    if args.json {
        return print_json(&rows);
    }
    print_text(&table_text(&rows))
}

/// The maps the options select, in catalogue order, each followed by its mirror image, dual and
/// mirror image's dual when those are asked for.
fn wanted_maps<'a>(catalogue: &'a Catalogue, args: &ListArgs) -> Vec<MapRef<'a>> {
    let mut wanted: Vec<MapRef> = Vec::new();
    let chiral = args.chiral || args.mirrors;
    for entry in &catalogue.entries {
        if !chiral && !entry.listed_reflexible {
            continue;
        }
        if args.genus.is_some_and(|g| g != entry.genus) {
            continue;
        }
        for (mirror, dual) in [(false, false), (true, false), (false, true), (true, true)] {
            let map = MapRef {
                entry,
                dual,
                mirror,
            };
            if (dual && !args.duals) || (mirror && !(args.mirrors && map.is_chiral())) {
                continue;
            }
            if args.map_type.is_none_or(|t| t == map.pq()) {
                wanted.push(map);
            }
        }
    }
    wanted
}

/// The facts of each map, enumerated in parallel under a progress bar; the first failure in
/// the list's order is the error.
fn map_facts(wanted: &[MapRef]) -> Result<Vec<MapFacts>, CliError> {
    let bar = ProgressBar::new(wanted.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} maps enumerated ({eta})")
            .expect("constant template"),
    );
    let facts: Vec<Result<MapFacts, String>> = wanted
        .par_iter()
        .progress_with(bar.clone())
        .map(|&map| MapFacts::of(map).map_err(|e| e.to_string()))
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::with_capacity(facts.len());
    for f in facts {
        rows.push(f.map_err(CliError::failure)?);
    }
    Ok(rows)
}

/// The table: a heading, one line per map, and the summary counting the rows shown.
fn table_text(rows: &[MapFacts]) -> String {
    let mut table = format!(
        "{:<16} {:>5} {:>9} {:>6} {:>6} {:>6} {:>6}  notes\n",
        "name", "genus", "type", "petrie", "V", "E", "F"
    );
    for f in rows {
        table.push_str(&format!(
            "{:<16} {:>5} {:>9} {:>6} {:>6} {:>6} {:>6}  {}\n",
            f.name,
            f.genus,
            format!("{{{},{}}}", f.p, f.q),
            f.petrie,
            f.vertices,
            f.edges,
            f.faces,
            notes(f).join(" ")
        ));
    }
    let chiral_rows = rows.iter().filter(|f| !f.reflexible).count();
    table.push_str(&format!(
        "{} maps: {} reflexible, {} chiral\n",
        rows.len(),
        rows.len() - chiral_rows,
        chiral_rows
    ));
    table
}

/// A row's notes: chiral, self-dual, dual=mirror.
fn notes(f: &MapFacts) -> Vec<&'static str> {
    let mut notes = Vec::new();
    if !f.reflexible {
        notes.push("chiral");
    }
    if f.self_dual {
        notes.push("self-dual");
    }
    if !f.reflexible && f.dual_is_mirror {
        notes.push("dual=mirror");
    }
    notes
}
