//! `regmap align NAME`: a matched target's fundamental region placed in the map's hyperbolic
//! plane, proven by the isomorphism H_T → H_S, printed and drawn over the map's plane model.

use super::write_atomically;
use super::{CliError, print_json, print_text};
use regmap::align::driver::{DriverLimits, MapSide, TargetAlignment, align_on_matches};
use regmap::align::matching::{TargetIndex, dart_matches, matches};
use regmap::catalog::Catalogue;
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
    let (p, q) = map.pq();
    let index = TargetIndex::of_genus(catalogue, map.genus() as i64);
    let found = match (&groups, &surface) {
        (MapGroups::Darts(chiral, _), _) => dart_matches(chiral, &index),
        (_, Some(surface)) => matches(surface, &index),
        (MapGroups::Flags(_), None) => unreachable!("a reflexible map has its surface"),
    };
    if let Some(id) = &args.target {
        if !index.targets.iter().any(|t| &t.id == id) {
            return Err(CliError::input(format!(
                "no target {id} of genus {}; `regmap targets --genus {}` lists them",
                map.genus(),
                map.genus()
            )));
        }
        if !found.iter().any(|m| &m.target == id) {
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
    let mut limits = DriverLimits::default();
    limits.search.radius = args.radius;
    limits.search.max_nodes = args.max_nodes;
    limits.region_steps = args.region_steps;
    let side = match &surface {
        Some(surface) => MapSide::flags(surface, p, q),
        None => MapSide {
            surface: None,
            tiles: groups.tiles(),
            p,
            q,
        },
    };
    let attempts = align_on_matches(
        catalogue,
        &side,
        &index,
        &found,
        args.target.as_deref(),
        &limits,
    );
    let Some(aligned) = attempts.found else {
        if args.json {
            print_json(&attempts.failures)?;
        }
        let mut message = format!(
            "{} aligned on none of {} matched target(s):",
            map.name(),
            attempts.failures.len()
        );
        for f in &attempts.failures {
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
        return Err(CliError::failure(message));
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
    let generators: Vec<Generator> = aligned
        .vector
        .iter()
        .zip(&aligned.alignment.cones)
        .map(|(h, c)| Generator {
            target: h.clone(),
            map: c.image.clone(),
            order: c.order,
        })
        .collect();
    let group = groups.tiles().rotations();
    let mut prefix = 0;
    let mut pairings = Vec::new();
    for c in &aligned.alignment.cones[..aligned.alignment.cones.len().saturating_sub(1)] {
        prefix = group.mul(prefix, c.element);
        pairings.push(match &groups {
            MapGroups::Flags(_) => group.word(prefix).to_string(),
            MapGroups::Darts(..) => column_word(&group.word(prefix)),
        });
    }
    let report = Report {
        map: map.name(),
        found: &aligned,
        generators,
        pairings,
        overlapping_samples: overlapping,
        samples,
        svg: svg_path.display().to_string(),
    };
    if args.json {
        return print_json(&report);
    }
    print_text(&report_text(&report, &attempts.failures))
}

/// The report as text, written once: a reader that stops early (`| head`) is no error.
fn report_text(report: &Report, failures: &[regmap::align::driver::TargetFailure]) -> String {
    let mut text = String::new();
    let a = report.found;
    let s = &a.alignment.stats;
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
    let braid = if a.braid.is_empty() {
        "the region's own chain vector".to_string()
    } else {
        let moves: Vec<String> = a
            .braid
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
    };
    let _ = writeln!(text, "  cone vector ({}, {braid}):", a.method);
    let _ = writeln!(text, "  base points:");
    for (k, (c, g)) in a.alignment.cones.iter().zip(&report.generators).enumerate() {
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
    let _ = writeln!(
        text,
        "  copies of the region: {} of {} sample points lie in two copies",
        report.overlapping_samples, report.samples
    );
    let _ = writeln!(text, "  SVG → {}", report.svg);
    text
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
