//! `regmap build NAME`: the printable solids of a map, checked and exported into `DIR/NAME/`.

use super::CliError;
use regmap::catalog::Catalogue;
use regmap::fabricate::drain::{DrainAction, Drainage};
use regmap::fabricate::package::{BuildReport, write_print};
use regmap::fabricate::profile::{DEFAULT_PROFILE, Profile, Style};
use regmap::mapping::model::ModelOptions;
use regmap::selection::{PrintEvent, PrintRequest, print_map};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Build the printable model of a map: STL, OBJ + MTL, 3MF and a report of every check.
///
/// For a map of genus ≥ 2 the space model's layouts are printed best first until one passes
/// (one line per layout tried on standard error); the files are those of the first that passes,
/// or of the best layout when none does, and the exit status says which.
///
/// When no layout leaves room for the profile's tubes at its size, the map is printed larger:
/// at the smallest size (in steps of 5 mm) from which a layout's tubes fit, if the print still
/// fits the profile's bed (`print.bed`), as standard error and report.md say. When none fits
/// the bed and --style is not given, a profile of coloured tiles (shell or solid, more than one
/// colour) prints the map painted instead: each face's colour on the filled handlebody, the
/// edges where colours meet, the vertices as balls.
#[derive(clap::Args)]
pub struct BuildArgs {
    /// Map name: a catalogue map with a space model (R3.1, R5.6, …, chiral C7.1 and its mirror
    /// image C7.1~), or the genus-0/1 maps cube and T44-b-0.
    name: String,
    #[command(flatten)]
    print: PrintChoice,
    /// Output folder; the files go to OUT/NAME/.
    #[arg(long, default_value = "output")]
    out: PathBuf,
    #[command(flatten)]
    models: ModelChoice,
}

/// The profile and style a print is built with (`regmap build`, `regmap polyhedral-print`).
#[derive(clap::Args)]
pub struct PrintChoice {
    /// Print profile: fdm-0.4mm (default), resin, sls-pa12, preview, or a path to a .toml file.
    #[arg(long, default_value = DEFAULT_PROFILE)]
    profile: String,
    /// Body style, overriding the profile's.
    #[arg(long, value_enum)]
    pub style: Option<Style>,
}

impl PrintChoice {
    /// The profile named, or an input error naming it.
    pub fn profile(&self) -> Result<Profile, CliError> {
        Profile::load(&self.profile).map_err(|e| CliError::input(e.to_string()))
    }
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

pub fn run(args: BuildArgs) -> Result<(), CliError> {
    let profile = args.print.profile()?;
    let style = args.print.style;
    let (report, dir) = build_print(&args.name, profile, style, &args.out, &args.models)?;
    let passed = report.checks.passed;
    say_bodies(&report)?;
    say!("wrote {}", dir.display())?;
    if passed {
        return Ok(());
    }
    Err(checks_failed(&report, &dir))
}

/// The error of a print whose checks failed: where the map's own edges crowd closer than the
/// tubes (no construction can pass), with the size that would; where the frame touches.
pub(super) fn checks_failed(report: &BuildReport, dir: &Path) -> CliError {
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
    CliError::failure(format!(
        "checks failed{crowded}{touching}; see {}",
        dir.join("report.md").display()
    ))
}

/// One line per body and one for the union: the watertightness table CI prints.
pub(super) fn say_bodies(report: &BuildReport) -> Result<(), CliError> {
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
    Ok(())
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

/// Builds, checks and writes the print of one map into `out/NAME/`, telling on standard error
/// which layouts were tried; the report says whether the checks passed (a failed check is no
/// error here: the files are written for inspection).
pub(super) fn build_print(
    name: &str,
    profile: Profile,
    style: Option<Style>,
    out: &Path,
    choice: &ModelChoice,
) -> Result<(BuildReport, PathBuf), CliError> {
    let map = Catalogue::shipped().find(name)?;
    let request = PrintRequest {
        map,
        profile: &profile,
        style,
        options: choice.options(),
        target: choice.target.as_deref(),
    };
    let spinner = indicatif::ProgressBar::new_spinner().with_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            .expect("constant template"),
    );
    spinner.set_message(format!("{name}: matching targets"));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let chosen = print_map(&request, &|event| match event {
        PrintEvent::Target(at) => spinner.set_message(format!(
            "{name}: target {}/{} {}",
            at.place, at.of, at.target
        )),
        other => spinner.suspend(|| tell(name, &profile, other)),
    });
    spinner.finish_and_clear();
    let chosen = chosen.map_err(|e| match e.is_input() {
        true => CliError::input(e.to_string()),
        false => CliError::failure(e.to_string()),
    })?;
    let mut report = BuildReport {
        map: chosen.facts,
        hand: chosen.hand,
        profile: chosen.profile,
        grown: chosen.grown,
        layout: chosen.layout,
        checks: chosen.checks,
        timings: chosen.timings,
        files: Vec::new(),
    };
    let name = report.map.name.clone();
    let dir = write_print(out, &name, &chosen.fabrication, &mut report, Instant::now())
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", out.display())))?;
    Ok((report, dir))
}

/// One event of a print on standard error: the painted fallback, cavities, each layout tried.
fn tell(name: &str, profile: &Profile, event: PrintEvent) {
    match event {
        PrintEvent::Target(_) => {}
        PrintEvent::Painted { best } => eprintln!(
            "no layout of {name} has room for the {} style's tubes at {} mm (the best: {best}); \
             printing it painted (--style painted) instead",
            profile.print.style, profile.print.size
        ),
        PrintEvent::Grown(g) => eprintln!(
            "no layout of {name} can have the {} style's tubes at {} mm (the best: {}); one can \
             from {} mm: printing it at {} mm, with a margin, within the bed",
            profile.print.style, g.from, g.why, g.fits_from, g.to
        ),
        PrintEvent::Drainage(d) => tell_drainage(d, profile),
        PrintEvent::Tried {
            place,
            target,
            checks,
        } => {
            let verdict = if checks.passed {
                "passes".to_string()
            } else {
                format!("fails: {}", checks.failures())
            };
            eprintln!("layout {place} on {target}: {verdict}");
        }
        PrintEvent::Skipped { place, target, why } => {
            eprintln!("layout {place} on {target}: skipped: {why}")
        }
    }
}
