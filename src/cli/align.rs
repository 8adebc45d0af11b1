//! `regmap align NAME`: a matched target's fundamental region placed in the map's hyperbolic
//! plane, proven by the isomorphism H_T → H_S, printed and drawn over the map's plane model.

use super::write_atomically;
use super::{CliError, print_json, print_text};
use regmap::align::driver::{
    DriverLimits, MapSide, TargetAlignment, TargetFailure, align_on_matches,
};
use regmap::align::matching::{Match, TargetIndex, dart_matches, matches};
use regmap::align::search::SearchStats;
use regmap::catalog::{Catalogue, MapRef};
use regmap::chiral::column_word;
use regmap::colouring::face_colourings;
use regmap::geometry::{Complex, Geometry};
use regmap::plane::PlaneModel;
use regmap::plane::svg::{Overlay, OverlayPolygon, SvgOptions, plane_svg_with};
use regmap::surface::Surface;
use regmap::tiles::MapGroups;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Align a map on a target: cone points of the target's region placed at corners of the map's
/// tiling, with rotations whose images give an isomorphism H_T → H_S.
///
/// Without --target every matched target is tried (fewest cone points first) until one aligns.
#[derive(clap::Args)]
pub struct AlignArgs {
    /// Map name, e.g. R7.1, R5.6, R4.2' (dual), C7.1 (chiral).
    name: String,
    /// Only this target (an id from `regmap match NAME`).
    #[arg(long)]
    target: Option<String>,
    /// Align on the targets doubled from these bases (repeatable) instead of the library's: a
    /// reflexible map of genus ≥ 2 gives recursive targets, as `regmap match --base` lists.
    #[arg(long = "base", value_name = "NAME")]
    bases: Vec<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// SVG file to write [default: output/NAME/align.svg, a dual's NAME ending in -dual].
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Also render the picture to this PNG file (1000 × 1000).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Hyperbolic distance from the origin within which cone points are sought.
    #[arg(long, default_value_t = DriverLimits::default().search.radius)]
    radius: f64,
    /// Search nodes per cone vector before giving up.
    #[arg(long, default_value_t = DriverLimits::default().search.max_nodes)]
    max_nodes: u64,
    /// Take-or-leave steps per fundamental-region enumeration (target and map).
    #[arg(long, default_value_t = DriverLimits::default().region_steps)]
    region_steps: u64,
}

#[derive(Serialize)]
struct Generator {
    target: String,
    map: String,
    order: u32,
}

#[derive(Serialize)]
struct Report<'a> {
    map: String,
    #[serde(flatten)]
    found: &'a TargetAlignment,
    /// h_k ↦ π(y_k) on the target's cone rotations, as words.
    generators: Vec<Generator>,
    /// π(P_k) = π(y₁⋯y_k) in the map's group, k = 1 … n−1: the side pairings as words.
    pairings: Vec<String>,
    overlapping_samples: usize,
    samples: usize,
    svg: String,
}

pub fn run(args: AlignArgs) -> Result<(), CliError> {
    if !(args.radius > 0.0 && args.radius <= 8.0) {
        return Err(CliError::input("--radius must lie in (0, 8]"));
    }
    let catalogue = Catalogue::shipped();
    let map = catalogue.find(&args.name)?;
    let groups = MapGroups::build(map).map_err(|e| CliError::failure(e.to_string()))?;
    // The braid walk reads the map's own vectors off its Coxeter surface, which a chiral map
    // lacks: its targets' vectors are searched as they are.
    let surface = match &groups {
        MapGroups::Flags(_) => Some(Surface::regular(map)?),
        MapGroups::Darts(..) => None,
    };
    let index = super::target_index(catalogue, &args.bases, map.genus() as i64)?;
    let found = matched_targets(&groups, surface.as_ref(), &index);
    check_matched(map, &index, &found, args.target.as_deref())?;
    let attempts = align_on_matches(
        catalogue,
        &map_side(map, &groups, surface.as_ref()),
        &index,
        &found,
        args.target.as_deref(),
        &limits(&args),
    );
    let Some(aligned) = attempts.found else {
        if args.json {
            print_json(&attempts.failures)?;
        }
        return Err(no_alignment(map, &attempts.failures));
    };
    let svg_path = args.svg.clone().unwrap_or_else(|| {
        Path::new("output")
            .join(map.name().replace('\'', "-dual"))
            .join("align.svg")
    });
    let svg = picture(&groups, &aligned, map.name())?;
    write_atomically(&svg_path, svg.as_bytes())?;
    if let Some(png_path) = &args.png {
        let png = regmap::plane::png::render_png(&svg, 1000).map_err(CliError::failure)?;
        write_atomically(png_path, &png)?;
    }
    let (overlapping, samples) = aligned.alignment.overlapping_samples(200);
    let report = Report {
        map: map.name(),
        found: &aligned,
        generators: generators(&aligned),
        pairings: pairings(&groups, &aligned),
        overlapping_samples: overlapping,
        samples,
        svg: svg_path.display().to_string(),
    };
    if args.json {
        return print_json(&report);
    }
    print_text(&report_text(&report, &attempts.failures))
}

/// The targets whose |H|, signature and fingerprint a subgroup of the map's rotation group
/// matches: on darts for a chiral map, on its Coxeter surface for a reflexible one.
fn matched_targets(
    groups: &MapGroups,
    surface: Option<&Surface>,
    index: &TargetIndex,
) -> Vec<Match> {
    match (groups, surface) {
        (MapGroups::Darts(chiral, _), _) => dart_matches(chiral, index),
        (_, Some(surface)) => matches(surface, index),
        (MapGroups::Flags(_), None) => unreachable!("a reflexible map has its surface"),
    }
}

/// The input errors before any search: --target names no target of the genus, or one the map
/// does not match; and the failure of a map that matches no target at all.
fn check_matched(
    map: MapRef,
    index: &TargetIndex,
    found: &[Match],
    target: Option<&str>,
) -> Result<(), CliError> {
    if let Some(id) = target {
        if !index.targets.iter().any(|t| t.id == id) {
            return Err(CliError::input(format!(
                "no target {id} of genus {}; `regmap targets --genus {}` lists them",
                map.genus(),
                map.genus()
            )));
        }
        if !found.iter().any(|m| m.target == id) {
            return Err(CliError::input(format!(
                "{id} does not match {}: no subgroup of its rotation group has that |H|, \
                 signature and fingerprint (`regmap match {}`)",
                map.name(),
                map.name()
            )));
        }
    }
    if found.is_empty() {
        return Err(CliError::failure(format!(
            "{} matches none of the {} targets of genus {}",
            map.name(),
            index.targets.len(),
            map.genus()
        )));
    }
    Ok(())
}

/// The search limits the options ask for, the rest as the driver's defaults.
fn limits(args: &AlignArgs) -> DriverLimits {
    let mut limits = DriverLimits::default();
    limits.search.radius = args.radius;
    limits.search.max_nodes = args.max_nodes;
    limits.region_steps = args.region_steps;
    limits
}

/// The map's side of the alignment: its flags on the Coxeter surface when it has one, else its
/// tiles on darts.
fn map_side<'a>(map: MapRef, groups: &'a MapGroups, surface: Option<&'a Surface>) -> MapSide<'a> {
    let (p, q) = map.pq();
    match surface {
        Some(surface) => MapSide::flags(surface, p, q),
        None => MapSide {
            surface: None,
            tiles: groups.tiles(),
            p,
            q,
        },
    }
}

/// Why no matched target aligned, target by target.
fn no_alignment(map: MapRef, failures: &[TargetFailure]) -> CliError {
    let mut message = format!(
        "{} aligned on none of {} matched target(s):",
        map.name(),
        failures.len()
    );
    for f in failures {
        if f.proven_inequivalent {
            message.push_str(&format!(
                "\n  {}: different actions — {} ({} braid vectors, {:.2} s)",
                f.target, f.detail, f.braid_states, f.seconds
            ));
            continue;
        }
        message.push_str(&format!(
            "\n  {}: {} — {}; {} search(es), {} nodes, {} backtracks, {} closed, {} not \
             convex, {} isomorphism failures, {} braid vectors, {:.2} s",
            f.target,
            f.reason,
            f.detail,
            f.searches,
            f.nodes,
            f.backtracks,
            f.closed,
            f.not_convex,
            f.isomorphism_failures,
            f.braid_states,
            f.seconds
        ));
    }
    CliError::failure(message)
}

/// h_k ↦ π(y_k): each cone rotation of the target with its image in the map's group.
fn generators(aligned: &TargetAlignment) -> Vec<Generator> {
    aligned
        .vector
        .iter()
        .zip(&aligned.alignment.cones)
        .map(|(h, c)| Generator {
            target: h.clone(),
            map: c.image.clone(),
            order: c.order,
        })
        .collect()
}

/// The side pairings π(P_k) = π(y₁⋯y_k), k = 1 … n−1, as words (over x, y for a chiral map).
fn pairings(groups: &MapGroups, aligned: &TargetAlignment) -> Vec<String> {
    let group = groups.tiles().rotations();
    let cones = &aligned.alignment.cones;
    let mut prefix = 0;
    let mut pairings = Vec::new();
    for c in &cones[..cones.len().saturating_sub(1)] {
        prefix = group.mul(prefix, c.element);
        pairings.push(match groups {
            MapGroups::Flags(_) => group.word(prefix).to_string(),
            MapGroups::Darts(..) => column_word(&group.word(prefix)),
        });
    }
    pairings
}

/// The report as text, written once: a reader that stops early (`| head`) is no error.
fn report_text(report: &Report, failures: &[TargetFailure]) -> String {
    let mut text = String::new();
    let a = report.found;
    for f in failures {
        let why = if f.proven_inequivalent {
            "the actions differ".to_string()
        } else {
            f.reason.to_string()
        };
        let _ = writeln!(text, "  ({} did not align: {why})", f.target);
    }
    let _ = writeln!(
        text,
        "{} on {}  |H| = {}  {}",
        report.map, a.target, a.h_order, a.signature
    );
    let _ = writeln!(
        text,
        "  cone vector ({}, {}):",
        a.method,
        braid_text(&a.braid)
    );
    base_points_text(&mut text, report);
    let _ = writeln!(
        text,
        "  pairings: P_k = y1⋯y_k maps side B_k B_(k+1) onto B'_k B'_(k+1):"
    );
    for (k, w) in report.pairings.iter().enumerate() {
        let _ = writeln!(text, "    P{} = {w}", k + 1);
    }
    let _ = writeln!(
        text,
        "  isomorphism H_T → H_S: {} elements, checked on every edge of H_T's Cayley graph",
        a.alignment.isomorphism.order()
    );
    search_text(&mut text, &a.alignment.stats);
    let _ = writeln!(
        text,
        "  copies of the region: {} of {} sample points lie in two copies",
        report.overlapping_samples, report.samples
    );
    let _ = writeln!(text, "  SVG → {}", report.svg);
    text
}

/// How the cone vector came from the region's chain vector: as it is, or by braid moves σ_k
/// (σ_k⁻¹ for a negative move).
fn braid_text(braid: &[i32]) -> String {
    if braid.is_empty() {
        return "the region's own chain vector".to_string();
    }
    let moves: Vec<String> = braid
        .iter()
        .map(|&m| {
            if m > 0 {
                format!("σ{m}")
            } else {
                format!("σ{}⁻¹", -m)
            }
        })
        .collect();
    format!("the region's chain vector braided by {}", moves.join(" "))
}

/// One line per cone point B_k: its order, corner, position, distance and generator image.
fn base_points_text(text: &mut String, report: &Report) {
    let _ = writeln!(text, "  base points:");
    let cones = &report.found.alignment.cones;
    for (k, (c, g)) in cones.iter().zip(&report.generators).enumerate() {
        let _ = writeln!(
            text,
            "    B{}  order {}  at {} ({:+.6}, {:+.6})  distance {:.4}   {} ↦ {}",
            k + 1,
            c.order,
            c.corner,
            c.position[0],
            c.position[1],
            c.distance,
            g.target,
            g.map
        );
    }
}

/// The line on what the cone-point search did.
fn search_text(text: &mut String, s: &SearchStats) {
    let _ = writeln!(
        text,
        "  search: {} candidates, {} nodes, {} backtracks, {} closed, {} not convex, {} \
         isomorphism failures, {:.3} s",
        s.candidates,
        s.nodes,
        s.backtracks,
        s.closed,
        s.not_convex,
        s.isomorphism_failures,
        s.seconds
    );
}

/// The map's plane model with the region polygon on top and its neighbouring copies lighter.
fn picture(
    groups: &MapGroups,
    aligned: &TargetAlignment,
    name: String,
) -> Result<String, CliError> {
    let (model, colouring) = match groups {
        MapGroups::Flags(regular) => (
            PlaneModel::build(&regular.group)?,
            face_colourings(&regular.group).swap_remove(0),
        ),
        MapGroups::Darts(chiral, triangles) => (
            PlaneModel::build(triangles)?,
            chiral.face_colourings().swap_remove(0),
        ),
    };
    let polygon = aligned.alignment.polygon_points();
    let mut overlay = Overlay::default();
    for t in aligned.alignment.neighbour_transforms() {
        let corners: Vec<Complex> = polygon.iter().map(|&z| t.apply(z)).collect();
        overlay.polygons.push(OverlayPolygon {
            corners,
            fill: "#d03030".into(),
            fill_opacity: 0.12,
            stroke: "#d03030".into(),
            stroke_width: 0.0015,
        });
    }
    overlay.polygons.push(OverlayPolygon {
        corners: polygon,
        fill: "#d03030".into(),
        fill_opacity: 0.35,
        stroke: "#900000".into(),
        stroke_width: 0.003,
    });
    for (k, c) in aligned.alignment.cones.iter().enumerate() {
        overlay.points.push((
            Complex::new(c.position[0], c.position[1]),
            format!("B{} ({})", k + 1, c.order),
        ));
    }
    debug_assert_eq!(model.geometry, Geometry::Hyperbolic);
    let options = SvgOptions {
        size: 1000.0,
        pairings: false,
        title: format!("{name} aligned on {}", aligned.target),
    };
    Ok(match groups {
        MapGroups::Flags(regular) => {
            plane_svg_with(&model, &colouring, &regular.group, &options, &overlay)
        }
        MapGroups::Darts(_, triangles) => {
            plane_svg_with(&model, &colouring, triangles, &options, &overlay)
        }
    })
}
