//! `regmap check FILE...`: the fabrication checks on any STL, OBJ, 3MF or GLB.

use super::{CliError, print_json};
use regmap::fabricate::import::read_objects;
use regmap::fabricate::profile::{DEFAULT_PROFILE, Profile};
use regmap::fabricate::report::ObjectReport;
use std::path::PathBuf;

/// Check printable meshes: watertight, 2-manifold, oriented, genus, self-intersections, walls.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// STL, OBJ, 3MF or GLB files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Profile whose minimum wall the walls are measured against.
    #[arg(long, default_value = DEFAULT_PROFILE)]
    profile: String,
    /// Print one JSON array instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: CheckArgs) -> Result<(), CliError> {
    let profile = Profile::load(&args.profile).map_err(|e| CliError::input(e.to_string()))?;
    let mut reports = Vec::new();
    let mut unreadable = Vec::new();
    for path in &args.files {
        match read_objects(path) {
            Ok(objects) => {
                for o in objects {
                    let file = path.display().to_string();
                    reports.push(ObjectReport::of(
                        &file,
                        &o.name,
                        &o.mesh,
                        profile.limits.min_wall,
                    ));
                }
            }
            Err(e) => unreadable.push(e.to_string()),
        }
    }
    if args.json {
        print_json(&reports)?;
    } else {
        for r in &reports {
            say!(
                "{} [{}]: {} triangles, {} component(s), genus {:?}, watertight {}, 2-manifold {}, \
                 oriented {}, Manifold {}, self-intersections {}, min wall {}, volume {:.1} mm³ — {}",
                r.file,
                r.object,
                r.triangles,
                r.components,
                r.genus,
                r.watertight,
                r.two_manifold,
                r.oriented,
                r.manifold_status,
                r.self_intersections,
                r.wall.min.map_or("–".to_string(), |w| format!("{w:.3} mm")),
                r.volume,
                if r.passed { "ok" } else { "FAILED" }
            )?;
            for d in r.diagnosis() {
                say!("  - {d}")?;
            }
        }
    }
    for e in &unreadable {
        eprintln!("regmap: {e}");
    }
    if !unreadable.is_empty() {
        return Err(CliError::input(format!(
            "{} file(s) could not be read",
            unreadable.len()
        )));
    }
    if reports.iter().all(|r| r.passed) {
        Ok(())
    } else {
        Err(CliError::failure("some checks failed"))
    }
}
