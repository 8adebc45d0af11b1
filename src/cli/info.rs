//! `regmap info NAME`: everything the group says about one map: its flag group for a reflexible
//! map, its rotation group on darts for a chiral one.

use super::{CliError, print_json, print_text};
use regmap::catalog::{Catalogue, MapRef, Source};
use regmap::chiral::{ChiralMap, column_word};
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

/// The group a map is enumerated as.
#[derive(Serialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
enum Enumerated {
    /// The full group <a, b, c> on the flags (reflexible maps).
    Flags,
    /// The rotation group <x, y> on the darts (chiral maps).
    Darts,
}

#[derive(Serialize)]
struct Info {
    #[serde(flatten)]
    facts: MapFacts,
    listed_genus: u32,
    listed_rotation_order: u64,
    source: Source,
    enumerated: Enumerated,
    /// Over a, b, c for a flag group; over x, y and Y = y⁻¹ for a rotation group on darts.
    relators: Vec<String>,
    fingerprint: Fingerprint,
}

pub fn run(args: InfoArgs) -> Result<(), CliError> {
    let catalogue = Catalogue::shipped();
    let map = catalogue.find(&args.name)?;
    let info = if map.is_chiral() {
        chiral_info(map)?
    } else {
        reflexible_info(map)?
    };
    if args.json {
        return print_json(&info);
    }
    // Built whole, then written once: a reader that stops early (`| head`) is no error.
    let mut text = String::new();
    facts_text(&mut text, &info);
    group_text(&mut text, &info);
    print_text(&text)
}

/// A chiral map as its rotation group on darts sees it.
fn chiral_info(map: MapRef) -> Result<Info, CliError> {
    let chiral = ChiralMap::build(map).map_err(|e| CliError::failure(e.to_string()))?;
    Ok(Info {
        facts: chiral.facts(),
        listed_genus: map.genus(),
        listed_rotation_order: map.entry.rotation_order,
        source: map.entry.source.clone(),
        enumerated: Enumerated::Darts,
        relators: regmap::chiral::rotation_relators(map)
            .map_err(|e| CliError::failure(e.to_string()))?
            .iter()
            .map(column_word)
            .collect(),
        fingerprint: chiral.fingerprint(),
    })
}

/// A reflexible map as its flag group sees it.
fn reflexible_info(map: MapRef) -> Result<Info, CliError> {
    let regular = RegularMap::build(map)?;
    Ok(Info {
        facts: regular.facts(),
        listed_genus: map.genus(),
        listed_rotation_order: map.entry.rotation_order,
        source: map.entry.source.clone(),
        enumerated: Enumerated::Flags,
        relators: map.relators().iter().map(|r| r.to_string()).collect(),
        fingerprint: regular.fingerprint(),
    })
}

/// The map's name, type and genus, how it is enumerated, its counts, Petrie length and duality.
fn facts_text(text: &mut String, info: &Info) {
    let f = &info.facts;
    let _ = writeln!(text, "{}  {{{},{}}}  genus {}", f.name, f.p, f.q, f.genus);
    if info.enumerated == Enumerated::Darts {
        let _ = writeln!(
            text,
            "  chiral: rotation group G+ = <x, y> on {} darts{}",
            f.darts,
            if f.reflexible {
                ", but it has an orientation-reversing automorphism: the list's chiral entry is                  reflexible"
            } else {
                "; no automorphism reverses the orientation"
            }
        );
        if let Source::Conder { tgq, .. } = &info.source {
            let _ = writeln!(text, "  listed as tgq {tgq}");
        }
    }
    let _ = writeln!(
        text,
        "  flags {}  darts {}  V {}  E {}  F {}",
        f.flags, f.darts, f.vertices, f.edges, f.faces
    );
    let _ = writeln!(text, "  Petrie length {}", f.petrie);
    let _ = writeln!(
        text,
        "  reflexible {}  self-dual {}{}",
        f.reflexible,
        f.self_dual,
        if !f.reflexible && f.dual_is_mirror {
            "  dual = mirror image"
        } else {
            ""
        }
    );
}

/// The fingerprint of the rotation group and the relators of the group enumerated.
fn group_text(text: &mut String, info: &Info) {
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
    let _ = writeln!(
        text,
        "  relators over {}:",
        match info.enumerated {
            Enumerated::Flags => "a, b, c",
            Enumerated::Darts => "x, y, Y = y^-1 (z = Yx)",
        }
    );
    for r in &info.relators {
        let _ = writeln!(text, "    {r}");
    }
}
