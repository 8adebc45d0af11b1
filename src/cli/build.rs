//! `regmap build NAME`: the printable solids of a map, checked and exported into `DIR/NAME/`.

use super::CliError;
use regmap::catalog::Catalogue;
use regmap::decorated::DecoratedSurface;
use regmap::fabricate::bodies::{fabricate, print_scale};
use regmap::fabricate::clearance::FrameTouches;
use regmap::fabricate::drain::{DrainAction, Drainage};
use regmap::fabricate::package::{BuildReport, Timings, peak_memory_mib, write_print};
use regmap::fabricate::profile::{DEFAULT_PROFILE, Profile, Style};
use regmap::fabricate::report::FabricationReport;
use regmap::mapping::model::{
    BuiltModel, LayoutScore, ModelOptions, build_on_some_target, build_ranked, targets_of_genus,
};
use regmap::regular::RegularMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Build the printable model of a map: STL, OBJ + MTL, 3MF and a report of every check.
///
/// For a map of genus ≥ 2 the space model's layouts are printed best first until one passes
/// (one line per layout tried on standard error); the files are those of the first that passes,
/// or of the best layout when none does, and the exit status says which.
///
/// When no layout leaves room for the profile's tubes at its size and --style is not given, a
/// profile of coloured tiles (shell or solid, more than one colour) prints the map painted
/// instead, as standard error says: each face's colour on the filled handlebody, the edges where
/// colours meet, the vertices as balls.
#[derive(clap::Args)]
pub struct BuildArgs {
    /// Map name: a catalogue map with a space model (R3.1, R5.6, …), or the genus-0/1 maps cube
    /// and T44-b-0.
    name: String,
    /// Print profile: fdm-0.4mm (default), resin, sls-pa12, preview, or a path to a .toml file.
    #[arg(long, default_value = DEFAULT_PROFILE)]
    profile: String,
    /// Body style, overriding the profile's.
    #[arg(long, value_enum)]
    style: Option<Style>,
    /// Output folder; the files go to OUT/NAME/.
    #[arg(long, default_value = "output")]
    out: PathBuf,
    #[command(flatten)]
    models: ModelChoice,
}

/// Which space models a print is made from (genus ≥ 2).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ModelChoice {
    /// Only this target (see `regmap targets --genus G`); by default the layouts of every target
    /// of the map's genus are ranked.
    #[arg(long)]
    target: Option<String>,
    /// Farthest search radius tried when a target's cone points do not close or map (each retry
    /// 1 farther than the usual 3.5).
    #[arg(long, default_value_t = ModelOptions::default().max_radius)]
    max_radius: f64,
}

impl ModelChoice {
    fn options(&self) -> ModelOptions {
        ModelOptions {
            max_radius: self.max_radius,
            ..Default::default()
        }
    }
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

pub fn run(args: BuildArgs) -> Result<(), CliError> {
    let profile = Profile::load(&args.profile).map_err(|e| CliError::input(e.to_string()))?;
    let (report, dir) = build_print(&args.name, profile, args.style, &args.out, &args.models)?;
    let passed = report.checks.passed;
    // One line per body: the watertightness table CI prints.
    for b in report.checks.bodies.iter().chain([&report.checks.union]) {
        say!(
            "{:<10} {:<6} {:<14} {:>8} triangles  watertight {:<5} genus {:?} (expected {:?})  \
             boundaries {} (expected {})  self-intersections {}  min wall {}  {:.1} mm³",
            report.map.name,
            report.checks.style,
            b.name,
            b.triangles,
            b.watertight && b.two_manifold && b.oriented,
            b.genus_measured,
            b.genus_expected,
            b.boundaries,
            b.boundaries_expected,
            b.self_intersections,
            b.wall.min.map_or("–".to_string(), |w| format!("{w:.2} mm")),
            b.volume
        )?;
    }
    say!("wrote {}", dir.display())?;
    if passed {
        return Ok(());
    }
    // Where the map's own edges crowd closer than the tubes, no construction can pass: say so,
    // with the size that would.
    let clearance = &report.checks.clearance;
    let (size, r) = (report.profile.print.size, report.profile.wire.tube_radius);
    let framed = report.checks.style != Style::Painted;
    let crowded = if framed && clearance.max_tube_radius() < r {
        format!(
            " (at {size} mm the map's edges crowd closer than tubes of r = {r} mm allow — \
             edge gap {}, narrowest face opening {}; from about {:.0} mm they fit)",
            clearance
                .edge_gap
                .map_or("–".to_string(), |g| format!("{:.2} mm", g.distance)),
            clearance
                .face_opening
                .map_or("–".to_string(), |f| format!("{:.2} mm", f.distance)),
            clearance.smallest_size(size, r)
        )
    } else {
        String::new()
    };
    let touching = report
        .checks
        .touches
        .summary()
        .map_or(String::new(), |t| format!(" ({t})"));
    Err(CliError::failure(format!(
        "checks failed{crowded}{touching}; see {}",
        dir.join("report.md").display()
    )))
}

/// What became of a print's sealed cavities, on standard error, when it had any its profile
/// forbids.
fn tell_drainage(d: &Drainage, profile: &Profile) {
    let volumes: Vec<String> = d
        .cavities
        .iter()
        .map(|c| format!("{:.0} mm³", c.volume))
        .collect();
    let cavities = format!(
        "{} sealed {} ({})",
        d.cavities.len(),
        if d.cavities.len() == 1 {
            "cavity"
        } else {
            "cavities"
        },
        volumes.join(", ")
    );
    let c = &profile.cavities;
    match d.action {
        DrainAction::Kept => {}
        DrainAction::Drilled => eprintln!(
            "{cavities}, which the {} profile cannot print: drilled {} escape holes of {} mm",
            profile.name,
            d.holes.len(),
            c.hole_diameter
        ),
        DrainAction::NoRoom => eprintln!(
            "{cavities}, which the {} profile cannot print, and no room for {} escape holes of {} \
             mm clear of the frame",
            profile.name, c.holes, c.hole_diameter
        ),
        DrainAction::Solid => eprintln!(
            "{cavities} in the {} style, which the {} profile cannot print: printing the solid \
             style instead (cavities.policy = \"solid\")",
            d.replaced_style.map_or("–".to_string(), |s| s.to_string()),
            profile.name
        ),
    }
}

/// Builds, checks and writes the print of one map into `out/NAME/`; the report says whether the
/// checks passed (a failed check is no error here: the files are written for inspection).
pub(super) fn build_print(
    name: &str,
    profile: Profile,
    mut style: Option<Style>,
    out: &Path,
    choice: &ModelChoice,
) -> Result<(BuildReport, PathBuf), CliError> {
    let mut timings = Timings::default();
    let started = Instant::now();
    let map = Catalogue::shipped().find(name)?;
    super::refuse_chiral(map, "a print")?;
    let facts = RegularMap::build(map)?.facts();
    timings.group_ms = ms(started);
    timings.peak_memory_mib.group = peak_memory_mib();

    let started = Instant::now();
    // Genus ≥ 2: the space models of the mapping stage, best layout first, and should a print
    // fail a check, others (the layout score sees clearance and angles, not where tubes pass
    // through the tiles of a narrow tunnel or bend tighter than their radius).
    let targets = match map.genus() {
        genus @ (0 | 1) => {
            if choice.target.is_some() {
                return Err(CliError::input(format!(
                    "--target: {name} has genus {genus}, printed from its own tiling; targets \
                     are for maps of genus 2 and more"
                )));
            }
            None
        }
        genus => {
            let mut targets = targets_of_genus(genus as i64);
            if let Some(id) = &choice.target {
                targets.retain(|(_, t)| &t.id == id);
                if targets.is_empty() {
                    return Err(CliError::input(format!(
                        "--target {id}: no target of genus {genus} has this id; \
                         `regmap targets --genus {genus}` lists them"
                    )));
                }
            }
            Some(targets)
        }
    };
    let layouts: Vec<BuiltModel> = match &targets {
        Some(targets) => {
            super::showing_targets(name, |progress| {
                build_ranked(map, choice.options(), targets, progress)
            })
            .map_err(|no| CliError::input(format!("{name} has no space model: {}", no.error)))?
            .0
        }
        None => Vec::new(),
    };
    let surface_of = |built: &BuiltModel| {
        DecoratedSurface::from_space_model(
            &facts.name,
            map.genus(),
            (facts.p, facts.q),
            &built.model,
            profile.colours.limit as usize,
        )
    };
    // Why a layout cannot pass, seen before any boolean: scaled to the whole print size (more
    // than its surface gets), its edges leave less room than the tubes; or, at the scale it
    // prints at, its tubes and balls touch where the map's edges and vertices do not (a handle
    // the frame must not have).
    let (r_tube, r_ball) = (profile.wire.tube_radius, profile.wire.ball_radius);
    let hopeless = |built: &BuiltModel, style: Option<Style>| -> Option<String> {
        if style.unwrap_or(profile.print.style) == Style::Painted {
            return None;
        }
        let room = built
            .score
            .unwrap_or_else(|| LayoutScore::of(&built.model, (facts.p, facts.q)))
            .clearance;
        if room * profile.print.size < r_tube {
            return Some(format!(
                "its edges leave room for tubes of r = {:.2} mm at most",
                room * profile.print.size
            ));
        }
        let surface = surface_of(built);
        let scale = print_scale(&surface, &profile, style);
        FrameTouches::of(&surface, scale, r_tube, r_ball).summary()
    };
    let mut verdicts: Vec<Option<String>> = layouts.iter().map(|b| hopeless(b, style)).collect();
    // No frame fits: a colour print of coloured tiles can still show the map, painted.
    let tiled = style.is_none() && matches!(profile.print.style, Style::Shell | Style::Solid);
    if tiled
        && profile.colours.limit > 1
        && verdicts.iter().all(Option::is_some)
        && let Some(why) = verdicts.first().and_then(Option::as_ref)
    {
        eprintln!(
            "no layout of {name} has room for the {} style's tubes at {} mm (the best: {why}); \
             printing it painted (--style painted) instead",
            profile.print.style, profile.print.size
        );
        style = Some(Style::Painted);
        verdicts = vec![None; layouts.len()];
    }
    // Those that can pass first, each kind in the ranking's order.
    let mut layouts: Vec<(BuiltModel, Option<String>)> =
        layouts.into_iter().zip(verdicts).collect();
    layouts.sort_by_key(|(_, why)| why.is_some());
    let first = match layouts.first() {
        Some((built, _)) => surface_of(built),
        None => DecoratedSurface::for_map(&facts.name, profile.tessellation.face_subdivision)
            .map_err(|e| CliError::input(e.to_string()))?,
    };
    timings.surface_ms = ms(started);
    timings.peak_memory_mib.surface = peak_memory_mib();

    let mut print = |surface: &DecoratedSurface| -> Result<_, CliError> {
        let started = Instant::now();
        let fabrication =
            fabricate(surface, &profile, style).map_err(|e| CliError::failure(e.to_string()))?;
        timings.bodies_ms += ms(started);
        timings.peak_memory_mib.bodies = peak_memory_mib();
        let started = Instant::now();
        tell_drainage(&fabrication.drainage, &profile);
        let checks = FabricationReport::of(&fabrication, &profile);
        timings.checks_ms += ms(started);
        timings.peak_memory_mib.checks = peak_memory_mib();
        Ok((fabrication, checks))
    };
    // Each layout tried, on standard error: which target, and what failed.
    let tell = |k: usize, built: &BuiltModel, checks: &FabricationReport| {
        let verdict = if checks.passed {
            "passes".to_string()
        } else {
            format!("fails: {}", checks.failures())
        };
        eprintln!("layout {k} on {}: {verdict}", built.target.id);
    };
    // The first print that passes; the best layout's when none does. After the best, the first
    // layout found (with one alignment on the first target: often the plainest), then the rest.
    let mut kept = print(&first)?;
    let mut layouts = layouts.into_iter();
    if let Some((built, _)) = layouts.next() {
        tell(1, &built, &kept.1);
        let mut rest: Vec<(BuiltModel, Option<String>)> = layouts.collect();
        if let (false, Some(targets)) = (kept.1.passed, &targets) {
            let started = Instant::now();
            let first_found = ModelOptions {
                alignments: 1,
                targets: 1,
                ..choice.options()
            };
            let same = |a: &BuiltModel, b: &BuiltModel| {
                a.target.id == b.target.id && a.alignment.polygon == b.alignment.polygon
            };
            if let Ok((found, _)) = build_on_some_target(map, first_found, targets) {
                rest.retain(|(m, _)| !same(m, &found));
                if !same(&built, &found) {
                    let why = hopeless(&found, style);
                    rest.insert(0, (found, why));
                }
            }
            timings.surface_ms += ms(started);
        }
        for (k, (built, why)) in rest.iter().enumerate() {
            if kept.1.passed {
                break;
            }
            if let Some(why) = why {
                eprintln!("layout {} on {}: skipped: {why}", k + 2, built.target.id);
                continue;
            }
            let other = print(&surface_of(built))?;
            tell(k + 2, built, &other.1);
            if other.1.passed {
                kept = other;
            }
        }
    }
    let (fabrication, checks) = kept;

    let mut report = BuildReport {
        map: facts,
        profile,
        checks,
        timings,
        files: Vec::new(),
    };
    let name = report.map.name.clone();
    let dir = write_print(out, &name, &fabrication, &mut report, Instant::now())
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", out.display())))?;
    Ok((report, dir))
}
