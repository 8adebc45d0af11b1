//! `regmap info NAME`: everything the group says about one map.

use super::{CliError, print_json, print_text};
use regmap::catalog::{Catalogue, Source};
use regmap::group::Fingerprint;
use regmap::regular::{MapFacts, RegularMap};
use serde::Serialize;
use std::fmt::Write;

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
    // Built whole, then written once: a reader that stops early (`| head`) is no error.
    let mut text = String::new();
    let f = &info.facts;
    let _ = writeln!(text, "{}  {{{},{}}}  genus {}", f.name, f.p, f.q, f.genus);
    if !f.reflexible {
        let _ = writeln!(
            text,
            "  chiral: the full group collapses to {} elements (listed rotation group: {})",
            f.flags, info.listed_rotation_order
        );
    }
    let _ = writeln!(
        text,
        "  flags {}  V {}  E {}  F {}",
        f.flags, f.vertices, f.edges, f.faces
    );
    let _ = writeln!(text, "  Petrie length {}", f.petrie);
    let _ = writeln!(
        text,
        "  reflexible {}  self-dual {}",
        f.reflexible, f.self_dual
    );
    let fp = &info.fingerprint;
    let _ = writeln!(text, "  rotation group G+: order {}", fp.order);
    let histogram: Vec<String> = fp
        .element_orders
        .iter()
        .map(|(o, n)| format!("{o}:{n}"))
        .collect();
    let _ = writeln!(text, "    element orders {}", histogram.join(" "));
    let _ = writeln!(
        text,
        "    abelian invariants {:?}  centre {}  derived {}  classes {}",
        fp.abelian_invariants, fp.centre, fp.derived, fp.classes
    );
    let _ = writeln!(text, "  relators over a, b, c:");
    for r in &info.relators {
        let _ = writeln!(text, "    {r}");
    }
    print_text(&text)
}
