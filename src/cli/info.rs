//! `regmap info NAME`: everything the group says about one map.

use super::{CliError, print_json};
use regmap::catalog::{Catalogue, Source};
use regmap::group::Fingerprint;
use regmap::regular::{MapFacts, RegularMap};
use serde::Serialize;

/// Show one map: counts, Petrie length, duality and the fingerprint of its rotation group.
#[derive(clap::Args)]
pub struct InfoArgs {
    /// Map name, e.g. R7.1, R3.1' (dual), cube, T44-2-0.
    name: String,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Info {
    #[serde(flatten)]
    facts: MapFacts,
    listed_genus: u32,
    listed_rotation_order: u64,
    source: Source,
    relators: Vec<String>,
    fingerprint: Fingerprint,
}

pub fn run(args: InfoArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let map = catalogue.find(&args.name)?;
    let regular = RegularMap::build(map)?;
    let info = Info {
        facts: regular.facts(),
        listed_genus: map.genus(),
        listed_rotation_order: map.entry.rotation_order,
        source: map.entry.source.clone(),
        relators: map.relators().iter().map(|r| r.to_string()).collect(),
        fingerprint: regular.fingerprint(),
    };
    if args.json {
        return print_json(&info);
    }
    let f = &info.facts;
    println!("{}  {{{},{}}}  genus {}", f.name, f.p, f.q, f.genus);
    if !f.reflexible {
        println!(
            "  chiral: the full group collapses to {} elements (listed rotation group: {})",
            f.flags, info.listed_rotation_order
        );
    }
    println!(
        "  flags {}  V {}  E {}  F {}",
        f.flags, f.vertices, f.edges, f.faces
    );
    println!("  Petrie length {}", f.petrie);
    println!("  reflexible {}  self-dual {}", f.reflexible, f.self_dual);
    let fp = &info.fingerprint;
    println!("  rotation group G+: order {}", fp.order);
    let histogram: Vec<String> = fp
        .element_orders
        .iter()
        .map(|(o, n)| format!("{o}:{n}"))
        .collect();
    println!("    element orders {}", histogram.join(" "));
    println!(
        "    abelian invariants {:?}  centre {}  derived {}  classes {}",
        fp.abelian_invariants, fp.centre, fp.derived, fp.classes
    );
    println!("  relators over a, b, c:");
    for r in &info.relators {
        println!("    {r}");
    }
    Ok(())
}
