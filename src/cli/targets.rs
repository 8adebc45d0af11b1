//! `regmap targets`: the target surfaces (doubled, chopped genus-0 and genus-1 maps with a
//! subgroup H_T and a convex face region A_T), one line each.

use super::{CliError, print_json, print_text};
use regmap::catalog::Catalogue;
use regmap::target::{self, TargetLimits};
use std::fmt::Write as _;

/// List target surfaces: id, genus, |H_T|, signature, faces × tiles per face.
///
/// Ids read `<base>+d/<chops>/<|H_T|><letter>`: the base map doubled with the wall reflection d,
/// the chopped corner types (M face centres, N vertices, O edge midpoints), then the order of H_T
/// and a letter among the classes of that order (ordered by signature, then by a shortlex key).
/// `wheel-<n>/<|H_T|><letter>` is the thickened wheel of n spokes (a hub, n spokes, a ring), of
/// genus n, whose rotations D_n are rotations of space; `wheel-<n>x2/…` has a second ring outside
/// the first, joined to it by n more spokes, and genus 2n.
#[derive(clap::Args)]
pub struct TargetsArgs {
    /// Only targets of this genus.
    #[arg(long)]
    genus: Option<i64>,
    /// Largest genus listed (without --genus).
    #[arg(long, default_value_t = 30)]
    max_genus: i64,
    /// Largest flag count of a base map.
    #[arg(long, default_value_t = TargetLimits::default().max_base_flags)]
    max_base_flags: usize,
    /// Largest fundamental region searched, in tiles (|G_T : H_T|).
    #[arg(long, default_value_t = TargetLimits::default().max_tiles_per_face)]
    max_tiles_per_face: usize,
    /// Take-or-leave decisions allowed per region search before a subgroup counts as undecided.
    #[arg(long, default_value_t = TargetLimits::default().region.max_steps)]
    region_steps: u64,
    /// Print a JSON array instead of a table.
    #[arg(long)]
    json: bool,
    /// Only the targets doubled from these bases (repeatable): a genus-0 or genus-1 map, or a
    /// reflexible map of genus ≥ 2, whose recursive targets align but have no 3D mesh yet.
    #[arg(long = "base", value_name = "NAME")]
    bases: Vec<String>,
}

pub fn run(args: TargetsArgs) -> Result<(), CliError> {
    let mut limits = TargetLimits {
        max_base_flags: args.max_base_flags,
        max_genus: args.max_genus,
        max_tiles_per_face: args.max_tiles_per_face,
        ..TargetLimits::default()
    };
    if let Some(g) = args.genus {
        limits.min_genus = g;
        limits.max_genus = g;
    }
    limits.region.max_steps = args.region_steps;
    let (targets, undecided) = if args.bases.is_empty() {
        target::targets(Catalogue::shipped(), &limits)
    } else {
        on_bases(&args.bases, &limits)?
    };
    if !undecided.is_empty() {
        eprintln!(
            "regmap: {} candidate subgroups left undecided (region search out of steps; raise \
             --region-steps):",
            undecided.len()
        );
        for u in &undecided {
            eprintln!(
                "  {}+d/{} |H_T| = {} {} after {} steps",
                u.base, u.chops, u.h_order, u.signature, u.steps
            );
        }
    }
    if args.json {
        return print_json(&targets);
    }
    // Built whole, then written once: a reader that stops early (`| head`) is no error.
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{:<34} {:>5} {:>6} {:>6}  {:<28} faces",
        "id", "genus", "|G_T|", "|H_T|", "signature"
    );
    for t in &targets {
        let _ = writeln!(
            text,
            "{:<34} {:>5} {:>6} {:>6}  {:<28} {} × {}",
            t.id,
            t.genus,
            t.group_order,
            t.h_order,
            short_signature(&t.cone_orders),
            t.faces,
            t.tiles_per_face
        );
    }
    print_text(&text)?;
    eprintln!("{} targets", targets.len());
    Ok(())
}

/// A genus-0 signature with repeated orders as powers, (0; 2^7, 3), to keep the table narrow.
fn short_signature(orders: &[u32]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < orders.len() {
        let run = orders[i..].iter().take_while(|&&m| m == orders[i]).count();
        parts.push(if run > 2 {
            format!("{}^{run}", orders[i])
        } else {
            vec![orders[i].to_string(); run].join(", ")
        });
        i += run;
    }
    format!("(0; {})", parts.join(", "))
}

/// The targets doubled from the named bases, and the candidates left undecided.
fn on_bases(
    bases: &[String],
    limits: &TargetLimits,
) -> Result<(Vec<target::Target>, Vec<target::Undecided>), CliError> {
    let maps = super::base_maps(Catalogue::shipped(), bases)?;
    let (mut targets, mut undecided) = (Vec::new(), Vec::new());
    for (_, on) in target::doubled_surface_targets(maps, limits) {
        targets.extend(on.targets);
        undecided.extend(on.undecided);
    }
    Ok((targets, undecided))
}
