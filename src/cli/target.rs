//! `regmap target ID`: the 3D surface of one target, each face of the target map in its colour.

use super::{CliError, write_atomically};
use regmap::catalog::Catalogue;
use regmap::decorated::{Colour, PALETTE};
use regmap::fabricate::export::{ColouredMesh, Material, glb, mtl_text};
use regmap::mapping::model::target_mesher;
use regmap::mesh::TriMesh;
use regmap::plane::svg::shades;
use regmap::target::{TargetLimits, target_by_id};
use regmap::target_mesh::{MeshParams, TargetModel, target_model};
use regmap::verify::{SurfaceCells, obj};
use std::path::{Path, PathBuf};

/// Write the 3D mesh of a target surface: outer and inner walls, tunnels at the chopped corners,
/// each face h·A_T of the target map in its colour.
#[derive(clap::Args)]
pub struct TargetArgs {
    /// Target id, e.g. tetrahedron+d/M/24a (see `regmap targets`).
    id: String,
    /// Write OBJ (+ MTL beside it).
    #[arg(long)]
    obj: Option<PathBuf>,
    /// Write binary glTF for any viewer.
    #[arg(long)]
    glb: Option<PathBuf>,
    /// Grid cells along each half side of a tile.
    #[arg(long, default_value_t = 3)]
    resolution: usize,
    /// Wall offset from the base surface (unit sphere / torus of major radius 1).
    #[arg(long, default_value_t = 0.12)]
    offset: f64,
    /// Chop radius as a fraction of the largest that keeps the tunnels apart.
    #[arg(long, default_value_t = 0.6)]
    chop: f64,
    /// Smoothing steps.
    #[arg(long, default_value_t = 10)]
    smoothing: usize,
}

pub fn run(args: TargetArgs) -> Result<(), CliError> {
    check_options(&args)?;
    let (surface, target) = target_by_id(Catalogue::shipped(), &args.id, &TargetLimits::default())
        .map_err(|e| CliError::input(e.to_string()))?;
    let params = MeshParams {
        resolution: args.resolution,
        wall_offset: args.offset,
        chop_fraction: args.chop,
        smoothing: args.smoothing,
    };
    let failure = |e: &dyn std::fmt::Display| CliError::failure(e.to_string());
    // A recursive target is meshed on its base's space model, which this builds first.
    let mesher = target_mesher(&surface).map_err(|e| failure(&e))?;
    let model = target_model(&mesher, &target, &params).map_err(|e| failure(&e))?;
    say!(
        "{}: genus {}, {} faces of {} tiles, {} triangles",
        target.id,
        target.genus,
        model.faces,
        target.tiles_per_face,
        model.mesh.triangles.len()
    )?;
    if let Some(path) = &args.obj {
        write_obj(path, &model)?;
        say!("  OBJ → {}", path.display())?;
    }
    if let Some(path) = &args.glb {
        write_glb(path, &model, &target.id)?;
        say!("  GLB → {}", path.display())?;
    }
    Ok(())
}

/// The input errors: --chop outside (0, 1), --offset outside (0, 0.5) or --resolution 0.
fn check_options(args: &TargetArgs) -> Result<(), CliError> {
    if !(args.chop > 0.0 && args.chop < 1.0) {
        return Err(CliError::input(format!(
            "--chop must lie strictly between 0 and 1, found {}",
            args.chop
        )));
    }
    if !(args.offset > 0.0 && args.offset < 0.5) || args.resolution == 0 {
        return Err(CliError::input(
            "--offset must lie in (0, 0.5) and --resolution be at least 1",
        ));
    }
    Ok(())
}

/// The OBJ at `path`, faces grouped and coloured by at most 12 materials, and its MTL beside it.
fn write_obj(path: &Path, model: &TargetModel) -> Result<(), CliError> {
    let cells = SurfaceCells {
        vertex_count: model.mesh.positions.len(),
        triangles: model.mesh.triangles.clone(),
        triangle_face: model.face_of_triangle.iter().map(|&f| Some(f)).collect(),
        edges: Vec::new(),
    };
    let positions: Vec<[f64; 3]> = model
        .mesh
        .positions
        .iter()
        .map(|p| [p.x, p.y, p.z])
        .collect();
    let colours = model.faces.min(12);
    let mtl_name = path.with_extension("mtl");
    let mtl_file = mtl_name
        .file_name()
        .map(|n| n.to_string_lossy().into_owned());
    let text = obj::write(
        &positions,
        &cells,
        &|f| format!("colour_{}", f as usize % colours),
        mtl_file.as_deref(),
    );
    write_atomically(path, text.as_bytes())?;
    let materials: Vec<Material> = (0..colours)
        .map(|k| Material::of_hex(format!("colour_{k}"), &shades(k, colours).0))
        .collect();
    write_atomically(&mtl_name, mtl_text(&materials).as_bytes())
}

/// The GLB at `path`: each face of the target map in a palette colour, in millimetres.
fn write_glb(path: &Path, model: &TargetModel, id: &str) -> Result<(), CliError> {
    let colours: Vec<Colour> = PALETTE
        .iter()
        .map(|(name, rgb)| Colour {
            name: name.to_string(),
            rgb: *rgb,
        })
        .collect();
    let colour_of_triangle: Vec<usize> = model
        .face_of_triangle
        .iter()
        .map(|&f| f as usize % colours.len())
        .collect();
    // The GLB writer takes millimetres; the target is in units of the unit sphere.
    let mesh = TriMesh {
        positions: model.mesh.positions.iter().map(|p| *p * 50.0).collect(),
        triangles: model.mesh.triangles.clone(),
    };
    let coloured = ColouredMesh {
        mesh: &mesh,
        colour_of_triangle: &colour_of_triangle,
        colours: &colours,
    };
    write_atomically(path, &glb(&coloured, id))
}
