//! `regmap gallery`: gathers every model — search results, build outputs, plane models — and writes
//! the static web site of `regmap::gallery` into one folder that opens with no server.

use super::build::build_print;
use super::search::{SearchResult, merge};
use super::{CliError, print_json, write_atomically};
use indicatif::{ProgressBar, ProgressStyle};
use regmap::catalog::{Catalogue, MapRef};
use regmap::fabricate::profile::Profile;
use regmap::gallery::{
    ASSETS, BodyRow, FileLink, ModelRecord, PrintRecord, Unrealized, glb_script, index_html,
    model_html, slug,
};
use regmap::mapping::model::targets_of_genus;
use regmap::plane::PlaneModel;
use regmap::plane::svg::{SvgOptions, plane_svg};
use regmap::regular::MapFacts;
use regmap::tiles::MapGroups;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The maps built by `--build` when nothing else names any: those with a print so far.
const DEFAULT_MAPS: [&str; 3] = ["cube", "T44-3-0", "T44-4-0"];

/// Write the gallery: a static web site of every model (index, one page per model with its plane
/// model, 3D view, print preview, checks and files) that opens from its folder, no server needed.
///
/// The models are the realized maps of the `--results` files (shards of `regmap search`, merged)
/// and the `--maps` named; with neither, every model folder found in `--models`. Each model's
/// files are taken from MODELS/NAME/ (written by `regmap build` and `regmap model`); `--build`
/// builds the missing prints. Maps tried and not realized are listed with the reason.
#[derive(clap::Args)]
pub struct GalleryArgs {
    /// Results files of `regmap search`, e.g. the shards of a parallel run; joined as by
    /// `regmap search --merge`.
    #[arg(long, num_args = 1.., value_name = "FILE")]
    results: Vec<PathBuf>,
    /// Further maps to show, e.g. cube T44-3-0.
    #[arg(long, num_args = 1.., value_name = "NAME")]
    maps: Vec<String>,
    /// Folder of build outputs: one MODELS/NAME/ per map.
    #[arg(long, default_value = "output")]
    models: PathBuf,
    /// Build the prints missing from MODELS (into MODELS/NAME/, only where no folder exists).
    #[arg(long)]
    build: bool,
    /// Print profile for `--build`.
    #[arg(long, default_value = "preview")]
    profile: String,
    /// Site folder.
    #[arg(long, default_value = "output/gallery")]
    out: PathBuf,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    json: bool,
}

/// What `--json` prints.
#[derive(Serialize)]
struct Summary {
    site: PathBuf,
    index: PathBuf,
    models: Vec<PageSummary>,
    unrealized: Vec<String>,
    files: usize,
    bytes: u64,
}

#[derive(Serialize)]
struct PageSummary {
    name: String,
    page: PathBuf,
    print: bool,
    passed: Option<bool>,
}

/// The parts of `report.json` (written by `regmap build`) the gallery shows.
#[derive(Deserialize)]
struct ReportFile {
    profile: ProfileName,
    style: String,
    passed: bool,
    bodies: Vec<BodyFile>,
    union: BodyFile,
}

#[derive(Deserialize)]
struct ProfileName {
    name: String,
}

#[derive(Deserialize)]
struct BodyFile {
    #[serde(flatten)]
    row: BodyRow,
    role: String,
    wall: WallFile,
    bounding_box: Option<BoxFile>,
}

#[derive(Deserialize)]
struct WallFile {
    min: Option<f64>,
}

#[derive(Deserialize)]
struct BoxFile {
    min: [f64; 3],
    max: [f64; 3],
}

/// The parts of `model.json` (written by `regmap model`) the gallery shows.
#[derive(Deserialize)]
struct ModelFile {
    target: String,
    h_order: usize,
    signature: String,
}

impl BodyFile {
    fn row(&self) -> BodyRow {
        BodyRow {
            min_wall: self.wall.min,
            ..self.row.clone()
        }
    }
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path, what: &str) -> Result<T, CliError> {
    let text = fs::read_to_string(path)
        .map_err(|e| CliError::failure(format!("cannot read {}: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "{}: not a {what} file (expected the JSON it writes): {e}",
            path.display()
        ))
    })
}

fn print_record(path: &Path) -> Result<PrintRecord, CliError> {
    let r: ReportFile = read_json(path, "regmap build report.json")?;
    let size = r
        .union
        .bounding_box
        .as_ref()
        .map_or([0.0; 3], |b| [0, 1, 2].map(|k| b.max[k] - b.min[k]));
    let mut bodies: Vec<BodyRow> = r.bodies.iter().map(BodyFile::row).collect();
    bodies.push(r.union.row());
    Ok(PrintRecord {
        profile: r.profile.name,
        style: r.style,
        passed: r.passed,
        colours: r.bodies.iter().filter(|b| b.role == "tiles").count(),
        volume: r.union.row.volume,
        size,
        bodies,
    })
}

/// The model folders of MODELS: subfolders holding a print or a space model.
fn found_models(models: &Path) -> Vec<String> {
    let Ok(entries) = fs::read_dir(models) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .filter_map(Result::ok)
        .filter(|e| {
            let dir = e.path();
            dir.join("report.json").is_file() || dir.join("model.json").is_file()
        })
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    names
}

/// The files of one map as the CLI found or built them.
struct Gathered {
    record: ModelRecord,
    files: Vec<(String, PathBuf)>,
    glb: Option<Vec<u8>>,
    plane: Option<String>,
}

/// H and the signature of a target id, looked up among the targets of its genus (built once per
/// genus).
struct TargetBook(HashMap<i64, Vec<regmap::target::Target>>);

impl TargetBook {
    fn find(&mut self, genus: i64, id: &str) -> Option<(usize, String)> {
        let targets = self.0.entry(genus).or_insert_with(|| {
            targets_of_genus(genus)
                .into_iter()
                .map(|(_, t)| t)
                .collect()
        });
        let t = targets.iter().find(|t| t.id == id)?;
        Some((t.h_order, t.signature.clone()))
    }
}

fn plane_picture(map: MapRef, facts: &MapFacts) -> Result<String, String> {
    let groups = MapGroups::build(map).map_err(|e| e.to_string())?;
    let triangles = groups.plane_triangles();
    let model = PlaneModel::build(triangles).map_err(|e| e.to_string())?;
    let colourings = groups.face_colourings();
    let colouring = colourings
        .first()
        .ok_or_else(|| "no face colouring found".to_string())?;
    let options = SvgOptions {
        size: 720.0,
        pairings: false,
        title: format!("{} {{{},{}}} plane model", facts.name, facts.p, facts.q),
    };
    Ok(plane_svg(&model, colouring, triangles, &options))
}

/// A map's model folder under MODELS (its name, or its file-safe slug), built first when
/// missing and `--build` asks; a failed build's message joins `notes`.
fn model_folder(
    facts: &MapFacts,
    args: &GalleryArgs,
    profile: &Profile,
    notes: &mut Vec<String>,
) -> PathBuf {
    let dir = args.models.join(&facts.name);
    if dir.is_dir() {
        return dir;
    }
    let slugged = args.models.join(slug(&facts.name));
    if slugged.is_dir() || !args.build {
        return slugged;
    }
    let built = build_print(
        &facts.name,
        profile.clone(),
        None,
        &args.models,
        &Default::default(),
    );
    if let Err(e) = built {
        notes.push(format!("regmap build failed: {}", e.message));
    }
    dir
}

/// What a model folder holds: the print's report, the space model's provenance, the 3D view.
struct Folder {
    print: Option<PrintRecord>,
    space_model: Option<ModelFile>,
    glb_name: Option<&'static str>,
}

impl Folder {
    fn read(dir: &Path) -> Result<Folder, CliError> {
        let report = dir.join("report.json");
        let space_model = dir.join("model.json");
        Ok(Folder {
            print: match report.is_file() {
                true => Some(print_record(&report)?),
                false => None,
            },
            space_model: match space_model.is_file() {
                true => Some(read_json(&space_model, "regmap model model.json")?),
                false => None,
            },
            glb_name: ["model.glb", "surface.glb"]
                .into_iter()
                .find(|f| dir.join(f).is_file()),
        })
    }

    /// The surface the model lies on, and H with its signature: from the space model, the
    /// search's target, or for genus 0 and 1 the map's own surface.
    fn surface_and_h(
        &self,
        facts: &MapFacts,
        searched: Option<&SearchResult>,
        book: &mut TargetBook,
    ) -> (String, Option<(usize, String)>) {
        match (&self.space_model, searched.and_then(|r| r.target.clone())) {
            (Some(m), _) => (m.target.clone(), Some((m.h_order, m.signature.clone()))),
            (None, Some(id)) => {
                let h = book.find(facts.genus, &id);
                (id, h)
            }
            // Genus 0: the map on its own sphere, all of G⁺ acting with cone points p, q, 2.
            (None, None) if facts.genus == 0 => {
                let mut cones = [2, facts.p, facts.q];
                cones.sort_unstable();
                let signature = format!("(0; {}, {}, {})", cones[0], cones[1], cones[2]);
                ("sphere".to_string(), Some((facts.flags / 2, signature)))
            }
            (None, None) if facts.genus == 1 => ("torus of revolution".to_string(), None),
            (None, None) => ("–".to_string(), None),
        }
    }
}

/// The files of a folder to copy, by name, in name order (hidden ones left out).
fn folder_files(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut files = Vec::new();
    if let Ok(entries) = fs::read_dir(dir) {
        for e in entries.filter_map(Result::ok) {
            let file_name = e.file_name().to_string_lossy().into_owned();
            if e.path().is_file() && !file_name.starts_with('.') {
                files.push((file_name, e.path()));
            }
        }
    }
    files.sort();
    files
}

fn gather(
    name: &str,
    searched: Option<&SearchResult>,
    args: &GalleryArgs,
    profile: &Profile,
    book: &mut TargetBook,
) -> Result<Result<Gathered, Unrealized>, CliError> {
    let map = Catalogue::shipped().find(name)?;
    let facts = MapFacts::of(map).map_err(|e| CliError::failure(e.to_string()))?;
    let mut notes = Vec::new();
    let dir = model_folder(&facts, args, profile, &mut notes);
    let folder = Folder::read(&dir)?;
    let realized = searched.is_some_and(|r| r.realized);
    if folder.print.is_none() && folder.glb_name.is_none() && !realized {
        let reason = notes.pop().unwrap_or_else(|| {
            format!(
                "no model files in {} (run regmap build {} or pass --build)",
                dir.display(),
                facts.name
            )
        });
        return Ok(Err(Unrealized {
            name: facts.name,
            genus: facts.genus,
            p: facts.p,
            q: facts.q,
            reason,
        }));
    }
    if folder.print.is_none() {
        notes.push(format!(
            "No print in {}: run `regmap build {}`.",
            dir.display(),
            facts.name
        ));
    }
    let (target, h) = folder.surface_and_h(&facts, searched, book);
    let glb = match folder.glb_name {
        Some(f) => Some(
            fs::read(dir.join(f))
                .map_err(|e| CliError::failure(format!("cannot read {}: {e}", dir.display())))?,
        ),
        None => None,
    };
    let plane = plane_picture(map, &facts)
        .map_err(|e| notes.push(format!("No plane model: {e}.")))
        .ok();
    let record = ModelRecord {
        name: facts.name.clone(),
        genus: facts.genus,
        p: facts.p,
        q: facts.q,
        vertices: facts.vertices,
        edges: facts.edges,
        faces: facts.faces,
        flags: facts.flags,
        petrie: facts.petrie,
        target,
        h_order: h.as_ref().map(|h| h.0),
        signature: h.map(|h| h.1),
        glb: folder.glb_name.map(str::to_string),
        print: folder.print,
        notes,
    };
    Ok(Ok(Gathered {
        record,
        files: folder_files(&dir),
        glb,
        plane,
    }))
}

/// Which maps to show, in order, each with its search result if any.
fn chosen(args: &GalleryArgs, results: &[SearchResult]) -> Result<Vec<String>, CliError> {
    let mut names: Vec<String> = results
        .iter()
        .filter(|r| r.realized)
        .map(|r| r.name.clone())
        .chain(args.maps.iter().cloned())
        .collect();
    if args.results.is_empty() && args.maps.is_empty() {
        names = found_models(&args.models);
        if names.is_empty() {
            if !args.build {
                return Err(CliError::input(format!(
                    "no model folders in {}: run `regmap build NAME` first, or pass --build \
                     (builds {} with the preview profile), --maps or --results",
                    args.models.display(),
                    DEFAULT_MAPS.join(", ")
                )));
            }
            names = DEFAULT_MAPS.iter().map(|s| s.to_string()).collect();
        }
    }
    let mut seen = std::collections::HashSet::new();
    names.retain(|n| seen.insert(n.clone()));
    Ok(names)
}

pub fn run(args: GalleryArgs) -> Result<(), CliError> {
    let results = if args.results.is_empty() {
        Vec::new()
    } else {
        merge(&args.results)?
    };
    let profile = Profile::load(&args.profile).map_err(|e| CliError::input(e.to_string()))?;
    let names = chosen(&args, &results)?;
    let by_name: HashMap<&str, &SearchResult> =
        results.iter().map(|r| (r.name.as_str(), r)).collect();
    let mut unrealized: Vec<Unrealized> = results
        .iter()
        .filter(|r| !r.realized && !names.contains(&r.name))
        .map(|r| Unrealized {
            name: r.name.clone(),
            genus: r.genus as i64,
            p: r.p,
            q: r.q,
            reason: r
                .reason
                .clone()
                .unwrap_or_else(|| "no reason recorded".to_string()),
        })
        .collect();
    let bar = ProgressBar::new(names.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} models ({elapsed}) {msg}")
            .expect("constant template"),
    );
    let mut book = TargetBook(HashMap::new());
    let mut gathered = Vec::new();
    for name in &names {
        bar.set_message(name.clone());
        match gather(
            name,
            by_name.get(name.as_str()).copied(),
            &args,
            &profile,
            &mut book,
        )? {
            Ok(g) => gathered.push(g),
            Err(u) => unrealized.push(u),
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let summary = write_site(&args.out, &gathered, &unrealized)?;
    if args.json {
        return print_json(&summary);
    }
    let prints = summary.models.iter().filter(|m| m.print).count();
    say!(
        "{} models ({prints} with a print), {} not realized; {} files, {:.1} MiB → {}",
        summary.models.len(),
        summary.unrealized.len(),
        summary.files,
        summary.bytes as f64 / (1 << 20) as f64,
        summary.index.display()
    )?;
    Ok(())
}

/// Writes the site: shared assets, the index, and per model its page and files.
fn write_site(
    out: &Path,
    gathered: &[Gathered],
    unrealized: &[Unrealized],
) -> Result<Summary, CliError> {
    let mut files = 0;
    let mut bytes = 0;
    let mut write = |path: &Path, data: &[u8]| {
        files += 1;
        bytes += data.len() as u64;
        write_atomically(path, data)
    };
    for (name, text) in ASSETS {
        write(&out.join(name), text.as_bytes())?;
    }
    let mut pages = Vec::new();
    for g in gathered {
        let folder = out.join("models").join(slug(&g.record.name));
        let mut links = Vec::new();
        for (name, source) in &g.files {
            let data = fs::read(source)
                .map_err(|e| CliError::failure(format!("cannot read {}: {e}", source.display())))?;
            write(&folder.join("files").join(name), &data)?;
            links.push(FileLink {
                name: name.clone(),
                bytes: data.len() as u64,
            });
        }
        if let Some(glb) = &g.glb {
            write(&folder.join("model.glb.js"), glb_script(glb).as_bytes())?;
        }
        if let Some(svg) = &g.plane {
            write(&folder.join("plane.svg"), svg.as_bytes())?;
        }
        let page = folder.join("index.html");
        let html = model_html(&g.record, &links, g.plane.is_some());
        write(&page, html.as_bytes())?;
        pages.push(PageSummary {
            name: g.record.name.clone(),
            page,
            print: g.record.print.is_some(),
            passed: g.record.print.as_ref().map(|p| p.passed),
        });
    }
    let records: Vec<ModelRecord> = gathered.iter().map(|g| g.record.clone()).collect();
    let index = out.join("index.html");
    write(&index, index_html(&records, unrealized).as_bytes())?;
    Ok(Summary {
        site: out.to_path_buf(),
        index,
        models: pages,
        unrealized: unrealized.iter().map(|u| u.name.clone()).collect(),
        files,
        bytes,
    })
}
