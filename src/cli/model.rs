//! `regmap model NAME`: the space model of a map on a target surface, written as OBJ + MTL with
//! its provenance in model.json, and proved by the same check `regmap verify` runs.

use super::{CliError, print_json, write_atomically};
use glam::DVec3;
use regmap::align::{FailureReason, SearchLimits};
use regmap::catalog::{Catalogue, MapRef};
use regmap::colouring::{FaceColouring, face_colouring};
use regmap::decorated::Colour;
use regmap::fabricate::bodies::{centre_line, tube};
use regmap::fabricate::export::{ColouredMesh, Material, glb, hex_channels, mtl_text};
use regmap::group::Partition;
use regmap::mapping::chiral::{ChiralModel, build_chiral, build_chiral_on_target, in_hand};
use regmap::mapping::model::{
    Attempt, BuiltModel, ModelOptions, NoModel, TargetProgress, build_on_target, targets_of_genus,
};
use regmap::mesh::TriMesh;
use regmap::plane::svg::shades;
use regmap::selection::build_ranked;
use regmap::tiles::MapGroups;
use regmap::verify::{Verification, obj, verify};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Build the space model of a map: align a target's region in the map's hyperbolic plane, map the
/// target mesh onto it, and write DIR/NAME/surface.obj (triangles grouped `g face_<i>` with
/// `usemtl` of the face colour, map edges as `l` polylines grouped `g edge_<j>`), surface.mtl,
/// surface.glb (faces in their colours, edges as thin dark tubes) and model.json. The model is
/// verified before it is written.
///
/// A chiral map (Cg.i) is aligned and mapped on its darts, on the targets its rotation group
/// matches; its OBJ begins with `# hand NAME`, the one of the mirror pair it carries with the
/// surface's outward normal (a layout that came out as the mirror image is reflected in space).
#[derive(clap::Args)]
pub struct ModelArgs {
    /// Map name, e.g. R3.1, R5.6, R7.1', C7.1 (chiral), C7.1~ (its mirror image).
    name: String,
    /// Target id (see `regmap targets`); by default every target of the map's genus is tried.
    #[arg(long)]
    target: Option<String>,
    /// Output folder; the model goes to DIR/NAME/.
    #[arg(long, default_value = "output")]
    out: PathBuf,
    /// Hyperbolic radius searched for cone points.
    #[arg(long, default_value_t = 3.5)]
    radius: f64,
    /// Search nodes per target before giving up.
    #[arg(long, default_value_t = 2_000_000)]
    max_nodes: u64,
    /// Mesh cells along a tile side of the target (default: about 60 cells per map face).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=64))]
    resolution: Option<u32>,
    /// Sweeps of Laplacian smoothing in the hyperbolic plane, periodic across the region's
    /// paired sides (0: the Tutte layout with the boundary on the geodesic polygon).
    #[arg(long, default_value_t = ModelOptions::default().smoothing_steps)]
    smoothing: usize,
    /// Chain regions of the target aligned; their alignments are mapped and the best layout kept.
    #[arg(long, default_value_t = ModelOptions::default().candidates as u32, value_parser = clap::value_parser!(u32).range(1..=256))]
    candidates: u32,
    /// Alignments of each region mapped; the layout that prints best is kept (the widest
    /// tubes the edges leave room for, edges not leaving vertices nearly together).
    #[arg(long, default_value_t = ModelOptions::default().alignments as u32, value_parser = clap::value_parser!(u32).range(1..=256))]
    alignments: u32,
    /// Without --target: targets that give a model compared, the best layout kept.
    #[arg(long, default_value_t = ModelOptions::default().targets as u32, value_parser = clap::value_parser!(u32).range(1..=64))]
    targets: u32,
    /// Seconds the search may take before the map is given up (a model already aligned is still
    /// mapped and verified); 0 for no limit.
    #[arg(long, default_value_t = 0.0, value_name = "SECONDS")]
    budget: f64,
    /// Print model.json to standard output as well.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ModelReport<'a> {
    map: String,
    genus: u32,
    p: u32,
    q: u32,
    target: &'a str,
    /// A chiral map aligned in its mirror image's tiling (the model reflected back): that name.
    #[serde(skip_serializing_if = "Option::is_none")]
    aligned_as: Option<String>,
    h_order: usize,
    signature: &'a str,
    alignment: &'a regmap::align::Alignment,
    resolution: usize,
    smoothing_sweeps: usize,
    /// Largest over smallest 3D face area.
    face_area_spread: f64,
    vertices: usize,
    triangles: usize,
    edges: usize,
    colours: usize,
    seconds: &'a regmap::mapping::model::StageTimes,
    verification: &'a Verification,
    tried: Vec<(String, String)>,
}

pub fn run(args: ModelArgs) -> Result<(), CliError> {
    let map = Catalogue::shipped().find(&args.name)?;
    let options = model_options(&args);
    let Found {
        mut built,
        aligned_as,
        tried,
    } = super::showing_targets(&map.name(), |progress| {
        build(map, args.target.as_deref(), options, args.budget, progress)
    })?;
    let groups = MapGroups::build(map).map_err(|e| CliError::failure(e.to_string()))?;
    let verification = verified(map, &groups, &mut built)?;
    let colours = FaceColours::of(&groups);
    let dir = args.out.join(map.name());
    write_surface(&dir, &built, &verification, &colours)?;
    let report = ModelReport {
        map: map.name(),
        genus: map.genus(),
        p: map.pq().0,
        q: map.pq().1,
        target: &built.target.id,
        aligned_as,
        h_order: built.target.h_order,
        signature: &built.target.signature,
        alignment: &built.alignment,
        resolution: built.resolution,
        smoothing_sweeps: built.model.smoothing_sweeps,
        face_area_spread: regmap::mapping::model::face_area_spread(&built.model),
        vertices: built.model.positions.len(),
        triangles: built.model.cells.triangles.len(),
        edges: built.model.cells.edges.len(),
        colours: colours.colouring.colours,
        seconds: &built.times,
        verification: &verification,
        tried: tried
            .iter()
            .map(|a| (a.target.clone(), a.error.to_string()))
            .collect(),
    };
    let json = serde_json::to_string_pretty(&report)
        .map_err(|e| CliError::failure(format!("cannot write JSON: {e}")))?;
    write_atomically(&dir.join("model.json"), json.as_bytes())?;
    if args.json {
        return print_json(&report);
    }
    say!(
        "{} on {} ({} , |H| = {}): {} triangles, V {} E {} F {} — verified → {}",
        map.name(),
        built.target.id,
        built.target.signature,
        built.target.h_order,
        report.triangles,
        verification.vertices,
        verification.edges,
        verification.faces,
        dir.display()
    )
}

/// The search, layout and ranking options the arguments ask for.
fn model_options(args: &ModelArgs) -> ModelOptions {
    ModelOptions {
        search: SearchLimits {
            radius: args.radius,
            max_nodes: args.max_nodes,
            deadline: (args.budget > 0.0).then(|| {
                std::time::Instant::now() + std::time::Duration::from_secs_f64(args.budget)
            }),
        },
        resolution: args.resolution.map(|r| r as usize),
        smoothing_steps: args.smoothing,
        candidates: args.candidates as usize,
        alignments: args.alignments as usize,
        targets: args.targets as usize,
        max_radius: ModelOptions::default().max_radius.max(args.radius),
    }
}

/// The model checked against the map its group describes; a chiral model drawn as the mirror
/// image is reflected in space first. A model that fails its own check is an error.
fn verified(
    map: MapRef,
    groups: &MapGroups,
    built: &mut BuiltModel,
) -> Result<Verification, CliError> {
    let expected = groups
        .expected()
        .map_err(|e| CliError::failure(e.to_string()))?;
    let verification = if map.is_chiral() {
        // The layout may have drawn the mirror image: reflected in space, it is the map.
        let (model, v) = in_hand(std::mem::take(&mut built.model), &expected);
        built.model = model;
        v
    } else {
        verify(&built.model.cells, &expected)
    };
    if !verification.is_proof() {
        return Err(CliError::failure(format!(
            "the model of {} on {} failed its own verification: {}",
            map.name(),
            built.target.id,
            verification.problems.join("; ")
        )));
    }
    Ok(verification)
}

/// The map's face colouring read by face number, as the model numbers its faces.
struct FaceColours {
    /// The first face colouring of the map's group, indexed by flag.
    colouring: FaceColouring,
    /// The faces: the cells of the tiles' sides 0 and 1, numbered as the model numbers them.
    faces: Partition,
}

impl FaceColours {
    /// The colouring of a reflexible map's flag group or a chiral map's first on darts.
    fn of(groups: &MapGroups) -> FaceColours {
        let colouring = match groups {
            MapGroups::Flags(regular) => face_colouring(&regular.group),
            MapGroups::Darts(chiral, _) => chiral.face_colourings().swap_remove(0),
        };
        FaceColours {
            colouring,
            faces: groups.tiles().cells(&[0, 1]),
        }
    }

    /// The colour of face `f`: face numbers in the model are face cosets, and the colouring is
    /// indexed the same way.
    fn of_face(&self, f: u32) -> u32 {
        let flag = self
            .faces
            .class_of
            .iter()
            .position(|&c| c == f)
            .unwrap_or(0);
        self.colouring.colour_of_flag[flag]
    }
}

/// surface.obj (with its hand line for a chiral map), surface.mtl and surface.glb in `dir`.
fn write_surface(
    dir: &Path,
    built: &BuiltModel,
    verification: &Verification,
    colours: &FaceColours,
) -> Result<(), CliError> {
    let mut text = obj::write(
        &built.model.positions,
        &built.model.cells,
        &|f| format!("colour_{}", colours.of_face(f)),
        Some("surface.mtl"),
    );
    if let Some(proof) = &verification.chiral {
        text.insert_str(0, &obj::hand_line(&proof.carries));
    }
    write_atomically(&dir.join("surface.obj"), text.as_bytes())?;
    let count = colours.colouring.colours;
    let materials: Vec<Material> = (0..count)
        .map(|k| Material::of_hex(format!("colour_{k}"), &shades(k, count).1))
        .collect();
    write_atomically(&dir.join("surface.mtl"), mtl_text(&materials).as_bytes())?;
    write_atomically(
        &dir.join("surface.glb"),
        &surface_glb(built, &|f| colours.of_face(f), count),
    )
}

/// A model `regmap model` found, and how.
struct Found {
    built: BuiltModel,
    /// A chiral map aligned as its mirror image (the model reflected back): that name.
    aligned_as: Option<String>,
    /// The targets that gave no model before it.
    tried: Vec<Attempt>,
}

impl Found {
    /// A reflexible map's model.
    fn reflexible(built: BuiltModel, tried: Vec<Attempt>) -> Found {
        Found {
            built,
            aligned_as: None,
            tried,
        }
    }

    /// A chiral map's model, with the mirror image's name if it was aligned as that.
    fn chiral(map: MapRef, model: ChiralModel, tried: Vec<Attempt>) -> Found {
        let mirrored = model.aligned_as != map.name();
        Found {
            built: model.built,
            aligned_as: mirrored.then_some(model.aligned_as),
            tried,
        }
    }
}

/// The model on the target asked for, or on the best (for a chiral map: the first) of the
/// map's genus.
fn build(
    map: MapRef,
    target: Option<&str>,
    options: ModelOptions,
    budget: f64,
    progress: &dyn Fn(TargetProgress),
) -> Result<Found, CliError> {
    if let Some(id) = target {
        progress(TargetProgress {
            target: id,
            place: 1,
            of: 1,
        });
    }
    let targets = || targets_of_genus(map.genus() as i64);
    match (target, map.is_chiral()) {
        (Some(id), true) => build_chiral_on_target(map, id, options)
            .map(|model| Found::chiral(map, model, Vec::new()))
            .map_err(|no| no_model(no, budget)),
        (Some(id), false) => build_on_target(map, id, options)
            .map(|built| Found::reflexible(built, Vec::new()))
            .map_err(|e| CliError::failure(e.to_string())),
        // The ranking reads a reflexible map's flag group; a chiral map takes its first
        // matched target that aligns and maps.
        (None, true) => build_chiral(map, options, &targets(), progress)
            .map(|(model, tried)| Found::chiral(map, model, tried))
            .map_err(|no| no_model(no, budget)),
        (None, false) => build_ranked(map, options, &targets(), progress)
            .map(|mut ranked| Found::reflexible(ranked.models.swap_remove(0), ranked.attempts))
            .map_err(|no| no_model(no, budget)),
    }
}

/// Why no target gave a model, target by target, those the budget cut short counted together.
fn no_model(no: NoModel, budget: f64) -> CliError {
    let mut lines: Vec<String> = no
        .attempts
        .iter()
        .filter(|a| !a.error.out_of_time())
        .map(|a| format!("  {}: {}", a.target, a.error))
        .collect();
    let late = no.attempts.len() - lines.len();
    if late > 0 {
        lines.push(format!(
            "  {late} target(s): {} after {budget} s; pass a larger --budget, or 0 for no limit",
            FailureReason::OutOfTime,
        ));
    }
    CliError::failure(format!("{}\n{}", no.error, lines.join("\n")))
}

/// The surface as binary glTF, faces in their colours and the map's edges as thin dark tubes
/// (the GLB writer takes millimetres: the model, about two units across, is drawn 100 mm wide).
fn surface_glb(built: &BuiltModel, colour_of_face: &dyn Fn(u32) -> u32, colours: usize) -> Vec<u8> {
    let mut mesh = TriMesh {
        positions: built
            .model
            .positions
            .iter()
            .map(|p| DVec3::new(p[0], p[1], p[2]) * 50.0)
            .collect(),
        triangles: built.model.cells.triangles.clone(),
    };
    let mut colour_of_triangle: Vec<usize> = built
        .model
        .cells
        .triangle_face
        .iter()
        .map(|f| colour_of_face(f.unwrap_or(0)) as usize)
        .collect();
    let mut palette: Vec<Colour> = (0..colours)
        .map(|k| {
            let rgb = hex_channels(&shades(k, colours).1).map(|c| (c * 255.0).round() as u8);
            Colour {
                name: format!("colour_{k}"),
                rgb,
            }
        })
        .collect();
    palette.push(Colour {
        name: EDGE_TUBES.to_string(),
        rgb: [40, 40, 40],
    });
    let normals = mesh.vertex_normals();
    let mut tubes = TriMesh::default();
    for line in &built.model.cells.edges {
        let points: Vec<DVec3> = line.iter().map(|&v| mesh.positions[v as usize]).collect();
        let ups: Vec<DVec3> = line.iter().map(|&v| normals[v as usize]).collect();
        let (points, ups) = centre_line(&points, &ups, EDGE_TUBE_RADIUS);
        tubes.append(&tube(&points, &ups, EDGE_TUBE_RADIUS, 6));
    }
    colour_of_triangle.extend(std::iter::repeat_n(colours, tubes.triangles.len()));
    mesh.append(&tubes);
    glb(
        &ColouredMesh {
            mesh: &mesh,
            colour_of_triangle: &colour_of_triangle,
            colours: &palette,
        },
        &built.target.id,
    )
}

/// The material of the edge tubes in surface.glb, and their radius (mm of the 100 mm model).
pub const EDGE_TUBES: &str = "edges";
const EDGE_TUBE_RADIUS: f64 = 0.5;
