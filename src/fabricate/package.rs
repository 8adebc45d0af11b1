//! Writing one print's files into `DIR/NAME/`: built in a temporary folder beside it and renamed
//! into place, so a reader never sees half a print.

use crate::decorated::Colour;
use crate::fabricate::bodies::Fabrication;
use crate::fabricate::drain::DrainAction;
use crate::fabricate::export::{
    ColouredMesh, Heading, Part, glb, obj_and_mtl, write_3mf, write_3mf_parts, write_stl,
};
use crate::fabricate::profile::{Profile, Style};
use crate::fabricate::render::{render, write_png};
use crate::fabricate::report::FabricationReport;
use crate::mapping::chiral::Hand;
use crate::regular::MapFacts;
use serde::Serialize;
use std::fmt::Write as _;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Milliseconds spent per stage.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Timings {
    /// Enumerating the map's group and its facts, ms.
    pub group_ms: f64,
    /// Building the decorated surface (the space model, for genus ≥ 2), ms.
    pub surface_ms: f64,
    /// Building the bodies with Manifold, over every layout tried, ms.
    pub bodies_ms: f64,
    /// Checking the bodies, over every layout tried, ms.
    pub checks_ms: f64,
    /// Writing the export files, ms.
    pub export_ms: f64,
    /// Peak resident memory of the process after each stage, MiB (Linux; 0 elsewhere).
    pub peak_memory_mib: PeakMemory,
}

/// Peak resident memory of the process after each stage, MiB (0 where not measured).
#[derive(Clone, Debug, Default, Serialize)]
pub struct PeakMemory {
    /// After enumerating the group.
    pub group: f64,
    /// After building the decorated surface.
    pub surface: f64,
    /// After building the bodies.
    pub bodies: f64,
    /// After the checks.
    pub checks: f64,
    /// After writing the exports.
    pub export: f64,
}

/// The process's peak resident memory so far, MiB (`VmHWM` of /proc/self/status).
pub fn peak_memory_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
            let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kb / 1024.0)
        })
        .unwrap_or(0.0)
}

/// One file written for the print, as `report.json` lists it.
#[derive(Clone, Debug, Serialize)]
pub struct FileEntry {
    /// The file's name inside the print's folder.
    pub name: String,
    /// The file's size in bytes.
    pub bytes: u64,
}

/// Why a print is larger than its profile's `print.size`: no layout left room for the tubes
/// there, and one does at a size the profile's bed still takes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grown {
    /// The profile's size, mm.
    pub from: f64,
    /// The smallest size, mm, in steps of [`SIZE_STEP`], from which the chosen layout's edges
    /// leave room for the tubes and its tubes and balls touch nowhere the map does not.
    pub fits_from: f64,
    /// The size printed at, mm: `fits_from` with a margin (`selection::GROWTH_MARGIN`),
    /// rounded up to a step, within the bed.
    pub to: f64,
    /// Why the best layout cannot have tubes at the profile's size.
    pub why: String,
}

/// Which layout a print is of: the target its space model lies on, its place among the
/// map's layouts in the order they were printed (ranked, the first found second), and how many
/// prints were made to find it, those with tubes that failed included.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayoutChoice {
    /// The target's id, as `regmap targets` lists it.
    pub target: String,
    /// The layout's place, from 1.
    pub place: usize,
    /// The prints made, this one included.
    pub prints: usize,
}

/// Sizes grow in steps of this many mm: a round size a user can set with `print.size`, and
/// judging a layout at a few sizes rather than at every one.
pub const SIZE_STEP: f64 = 5.0;

/// Everything `report.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct BuildReport {
    /// The map's name, type and counts.
    pub map: MapFacts,
    /// Which of a chiral map's mirror pair the print carries (absent for a reflexible map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hand: Option<Hand>,
    /// The printer profile the print was built with (its `print.size` the size printed at).
    pub profile: Profile,
    /// Why the print is larger than the profile's size (absent when it is not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grown: Option<Grown>,
    /// The layout printed (absent for a map of genus 0 or 1, printed from its own tiling, and
    /// for a polyhedron).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layout: Option<LayoutChoice>,
    /// The checks of every body and the union, flattened into the report's top level.
    #[serde(flatten)]
    pub checks: FabricationReport,
    /// Time and peak memory per stage.
    pub timings: Timings,
    /// The files written, with their sizes.
    pub files: Vec<FileEntry>,
}

impl BuildReport {
    /// What the print is, in a line for the files' descriptions: the map, its type and counts,
    /// and for a chiral map its hand.
    pub fn description(&self) -> String {
        let m = &self.map;
        let mut line = format!(
            "{} {{{},{}}} of genus {}: V = {}, E = {}, F = {}",
            m.name, m.p, m.q, m.genus, m.vertices, m.edges, m.faces
        );
        if let Some(hand) = &self.hand {
            line += "; ";
            line += &hand.line();
        }
        line
    }
}

/// The distinct colours of the bodies, and each body's index into them.
pub fn body_colours(f: &Fabrication) -> (Vec<Colour>, Vec<usize>) {
    let mut colours: Vec<Colour> = Vec::new();
    let body_colour: Vec<usize> = f
        .bodies
        .iter()
        .map(|b| match colours.iter().position(|c| c == &b.colour) {
            Some(k) => k,
            None => {
                colours.push(b.colour.clone());
                colours.len() - 1
            }
        })
        .collect();
    (colours, body_colour)
}

/// The union's colours: the distinct colours of the bodies, and each triangle's index into them.
pub fn union_colours(f: &Fabrication) -> (Vec<Colour>, Vec<usize>) {
    let (colours, body_colour) = body_colours(f);
    let per_triangle = f
        .union_body_of_triangle
        .iter()
        .map(|&b| body_colour[b])
        .collect();
    (colours, per_triangle)
}

/// The file stem of a body: `model_<colour>` for tiles, `model_<name>` otherwise.
fn body_file(name: &str) -> String {
    format!("model_{}.stl", name.strip_prefix("tiles_").unwrap_or(name))
}

fn write_file(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    let mut out = BufWriter::new(fs::File::create(path)?);
    write(&mut out)?;
    out.flush()
}

/// Milliseconds since `since`: a stage's time in [`Timings`].
pub fn elapsed_ms(since: std::time::Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Writes the model files and the reports; returns the final folder. `report.files` is filled
/// in here.
pub fn write_print(
    out_dir: &Path,
    name: &str,
    f: &Fabrication,
    report: &mut BuildReport,
    export_started: std::time::Instant,
) -> io::Result<PathBuf> {
    fs::create_dir_all(out_dir)?;
    let target = out_dir.join(name);
    let tmp = out_dir.join(format!(".{name}.tmp-{}", std::process::id()));
    if tmp.exists() {
        fs::remove_dir_all(&tmp)?;
    }
    fs::create_dir_all(&tmp)?;
    let result = (|| {
        let (colours, per_triangle) = union_colours(f);
        let coloured = ColouredMesh {
            mesh: &f.union.mesh,
            colour_of_triangle: &per_triangle,
            colours: &colours,
        };
        let description = report.description();
        let heading = Heading {
            title: name,
            description: &description,
        };
        // Three groups of files written side by side: the meshes, the 3MF models, the glTF and
        // the picture.
        let meshes = || -> io::Result<()> {
            write_file(&tmp.join("model.stl"), |w| write_stl(w, &f.union.mesh))?;
            for body in &f.bodies {
                write_file(&tmp.join(body_file(&body.name)), |w| {
                    write_stl(w, &body.mesh)
                })?;
            }
            let (obj, mtl) = obj_and_mtl(&coloured, "model.mtl", &heading);
            fs::write(tmp.join("model.obj"), obj)?;
            fs::write(tmp.join("model.mtl"), mtl)
        };
        let threemf = || -> io::Result<()> {
            write_3mf(
                fs::File::create(tmp.join("model.3mf"))?,
                &coloured,
                &heading,
            )?;
            let (_, body_colour) = body_colours(f);
            let parts: Vec<Part> = f
                .bodies
                .iter()
                .zip(&body_colour)
                .map(|(b, &colour)| Part {
                    name: &b.name,
                    mesh: &b.mesh,
                    colour,
                })
                .collect();
            let file = fs::File::create(tmp.join("model_parts.3mf"))?;
            write_3mf_parts(file, &parts, &colours, &heading)
        };
        let pictures = || -> io::Result<()> {
            fs::write(tmp.join("model.glb"), glb(&coloured, name))?;
            let image = render(&f.union.mesh, |t| colours[per_triangle[t]].rgb, 960, 720);
            write_file(&tmp.join("preview.png"), |w| write_png(w, &image))
        };
        let (a, (b, c)) = rayon::join(meshes, || rayon::join(threemf, pictures));
        a?;
        b?;
        c?;
        report.timings.export_ms = elapsed_ms(export_started);
        report.timings.peak_memory_mib.export = peak_memory_mib();
        let mut files = Vec::new();
        let mut names: Vec<String> = fs::read_dir(&tmp)?
            .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect::<io::Result<_>>()?;
        names.sort();
        for n in names {
            let bytes = fs::metadata(tmp.join(&n))?.len();
            files.push(FileEntry { name: n, bytes });
        }
        report.files = files;
        let json = serde_json::to_string_pretty(report).map_err(io::Error::other)?;
        fs::write(tmp.join("report.json"), json + "\n")?;
        fs::write(tmp.join("report.md"), markdown(report))?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if target.exists() {
        fs::remove_dir_all(&target)?;
    }
    fs::rename(&tmp, &target)?;
    Ok(target)
}

/// The sealed cavities and escape holes, when the print had any.
fn drainage(s: &mut String, r: &BuildReport) {
    let d = &r.checks.drainage;
    if d.cavities.is_empty() {
        return;
    }
    let c = &r.profile.cavities;
    let what = match d.action {
        DrainAction::Kept => "kept: the process prints them".to_string(),
        DrainAction::Drilled => format!(
            "escape holes drilled (the profile asks for {} of at least {} mm into each)",
            c.holes, c.hole_diameter
        ),
        DrainAction::NoRoom => format!(
            "**sealed**: no room for {} escape holes of {} mm clear of the frame",
            c.holes, c.hole_diameter
        ),
        DrainAction::Solid => format!(
            "printed in the solid style instead of {}",
            d.replaced_style.map_or("–".to_string(), |s| s.to_string())
        ),
    };
    let _ = writeln!(
        s,
        "\nSealed cavities of the {} style: {what}.\n",
        d.replaced_style.unwrap_or(r.checks.style)
    );
    s.push_str("| cavity | volume mm³ | wall genus | holes |\n|---:|---:|---:|---|\n");
    for (k, cavity) in d.cavities.iter().enumerate() {
        let holes: Vec<String> = cavity.holes.iter().map(|h| h.to_string()).collect();
        let _ = writeln!(
            s,
            "| {k} | {:.1} | {} | {} |",
            cavity.volume,
            cavity.genus,
            holes.join(", ")
        );
    }
    if d.holes.is_empty() {
        return;
    }
    s.push_str("\n| hole | position mm | axis | diameter mm | rim diameter mm | length mm | face | cavity |\n|---:|---|---|---:|---:|---:|---:|---:|\n");
    for (k, h) in d.holes.iter().enumerate() {
        let [x, y, z] = h.position;
        let [a, b, c] = h.axis;
        let _ = writeln!(
            s,
            "| {k} | ({x:.2}, {y:.2}, {z:.2}) | ({a:.3}, {b:.3}, {c:.3}) | {:.2} | {:.2} | {:.2} | {} | {} |",
            h.diameter, h.rim_diameter, h.length, h.face, h.cavity
        );
    }
}

/// "2.4 mm", or "1.25–1.6 mm (each under half the distance to the nearest other vertex)" where
/// the balls differ.
fn ball_radii_text([smallest, largest]: [f64; 2]) -> String {
    if largest - smallest < 0.005 {
        format!("{largest} mm")
    } else {
        format!(
            "{smallest:.2}–{largest} mm (each under half the distance to the nearest other vertex)"
        )
    }
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "**no**" }
}

/// The human-readable report.
pub fn markdown(r: &BuildReport) -> String {
    let mut s = String::new();
    let m = &r.map;
    let _ = writeln!(
        s,
        "# {} — {{{},{}}}, genus {}: V = {}, E = {}, F = {}\n",
        m.name, m.p, m.q, m.genus, m.vertices, m.edges, m.faces
    );
    if let Some(hand) = &r.hand {
        let _ = writeln!(
            s,
            "Chiral: this print carries **{}**, not its mirror image {} (proved by {}).\n",
            hand.map, hand.mirror_image, hand.proved_by
        );
    }
    let _ = writeln!(
        s,
        "Profile `{}` ({}), style `{}`, size {} mm, shell {} mm, tubes r = {} mm, balls r = {}.\n",
        r.profile.name,
        r.profile.description,
        r.checks.style,
        r.profile.print.size,
        r.profile.shell.thickness,
        r.profile.wire.tube_radius,
        ball_radii_text(r.checks.ball_radii)
    );
    if let Some(g) = &r.grown {
        let _ = writeln!(
            s,
            "Printed at {} mm, not the profile's {} mm: there no layout can have tubes of \
             r = {} mm (the best: {}). From {} mm one can (the smallest size in steps of \
             {SIZE_STEP} mm); {} mm leaves a margin, and the print fits the bed.\n",
            g.to, g.from, r.profile.wire.tube_radius, g.why, g.fits_from, g.to
        );
    }
    let painted = r.checks.style == Style::Painted;
    let _ = writeln!(
        s,
        "**Checks: {}.** Overlap between bodies (Σ volumes − union volume): {:.4} mm³. \
         Walls are judged on the union and the {}\n",
        if r.checks.passed { "passed" } else { "FAILED" },
        r.checks.overlap_volume,
        if painted {
            "vertex balls; the tiles are a skin of paint over the core, printed fused to it."
        } else {
            "frame; tiles end in thin wedges against the tubes they are printed fused to."
        }
    );
    let c = &r.checks.clearance;
    let _ = writeln!(
        s,
        "{}Clearance at print scale: edges without a common end {} apart (tubes fuse below {:.2} mm), \
         narrowest face opening {} (its hole closes below {:.2} mm); tubes fit from about {:.0} mm.\n",
        if painted {
            "Painted: no tubes; for a framed style, as follows. "
        } else {
            ""
        },
        c.edge_gap.map_or("–".to_string(), |g| format!(
            "{:.2} mm (edges {} and {}, {:.1} mm apart along the surface)",
            g.distance, g.edges[0], g.edges[1], g.along_surface
        )),
        2.0 * r.profile.wire.tube_radius,
        c.face_opening.map_or("–".to_string(), |f| format!(
            "{:.2} mm (face {})",
            f.distance, f.face
        )),
        r.profile.wire.tube_radius,
        c.smallest_size(r.profile.print.size, r.profile.wire.tube_radius)
    );
    if let Some(touches) = r.checks.touches.summary() {
        let _ = writeln!(
            s,
            "Frame touches the map does not have (each a handle too many): {touches}.\n"
        );
    }
    s.push_str(
        "| body | colour | triangles | Manifold | watertight | 2-manifold | oriented | genus expected | genus measured | boundaries expected | boundaries measured | self-intersections | min wall mm (thin area) | volume mm³ | area mm² | size mm |\n\
         |---|---|---:|---|---|---|---|---|---|---:|---:|---:|---|---:|---:|---|\n",
    );
    for b in r.checks.bodies.iter().chain([&r.checks.union]) {
        let size = b
            .bounding_box
            .map(|bb| {
                let d = bb.size();
                format!("{:.1} × {:.1} × {:.1}", d[0], d[1], d[2])
            })
            .unwrap_or_default();
        let wall = match b.wall.min {
            Some(w) => format!(
                "{w:.2} ({:.1} % < {})",
                100.0 * b.wall.thin_area_fraction,
                b.wall.limit
            ),
            None => "–".to_string(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {:?} | {:?} | {} | {} | {} | {} | {:.1} | {:.1} | {} |",
            b.name,
            b.colour,
            b.triangles,
            b.manifold_status,
            yes(b.watertight),
            yes(b.two_manifold),
            yes(b.oriented),
            b.genus_expected,
            b.genus_measured,
            b.boundaries_expected,
            b.boundaries,
            b.self_intersections,
            wall,
            b.volume,
            b.area,
            size
        );
    }
    drainage(&mut s, r);
    let t = &r.timings;
    let _ = writeln!(
        s,
        "\nTimings: group {:.0} ms, surface {:.0} ms, bodies {:.0} ms, checks {:.0} ms, export {:.0} ms; \
         peak memory {:.0} MiB.\n",
        t.group_ms, t.surface_ms, t.bodies_ms, t.checks_ms, t.export_ms, t.peak_memory_mib.export
    );
    s.push_str("| file | bytes |\n|---|---:|\n");
    for file in &r.files {
        let _ = writeln!(s, "| {} | {} |", file.name, file.bytes);
    }
    s
}
