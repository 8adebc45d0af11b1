//! `regmap plane NAME`: the plane model of a map as an SVG picture (and optionally a PNG): the
//! triangles of a reflexible map's flag group, or of a chiral map's rotation group on darts (two
//! triangles per dart).

use super::{CliError, write_atomically};
use regmap::catalog::Catalogue;
use regmap::plane::png::render_png;
use regmap::plane::svg::{SvgOptions, plane_svg};
use regmap::plane::{PlaneError, PlaneModel};
use regmap::tiles::MapGroups;
use std::path::{Path, PathBuf};

/// Draw a map's plane model: one triangle per flag in the Poincaré disk, on the sphere
/// (stereographic picture) or in the plane, faces coloured by cosets of a subgroup. A chiral map
/// (Cg.i, Cg.i~ its mirror image) is drawn from its rotation group: two triangles per dart,
/// faces coloured by cosets of a subgroup over the face rotation.
#[derive(clap::Args)]
pub struct PlaneArgs {
    /// Map name, e.g. R7.1, R3.1' (dual), cube, T44-2-0.
    name: String,
    /// SVG file to write [default: output/NAME/plane.svg, a dual's NAME ending in -dual, a mirror
    /// image's in -mirror].
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also render the picture to this PNG file.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Width and height of the picture in pixels.
    #[arg(long, default_value_t = 1024)]
    size: u32,
    /// Use a colouring with exactly this many face colours (default: the fewest found).
    #[arg(long, value_name = "K")]
    colours: Option<usize>,
    /// Draw numbered arrows on the paired boundary sides.
    #[arg(long)]
    pairings: bool,
}

impl From<PlaneError> for CliError {
    fn from(e: PlaneError) -> Self {
        CliError::input(e.to_string())
    }
}

pub fn run(args: PlaneArgs) -> Result<(), CliError> {
    if !(16..=16384).contains(&args.size) {
        return Err(CliError::input(
            "--size must be between 16 and 16384 pixels",
        ));
    }
    let map = Catalogue::shipped().find(&args.name)?;
    let groups = MapGroups::build(map).map_err(|e| CliError::failure(e.to_string()))?;
    let flags = groups.plane_triangles();
    let candidates = groups.face_colourings();
    let model = PlaneModel::build(flags)?;
    let colouring = match args.colours {
        None => &candidates[0],
        Some(k) => candidates.iter().find(|c| c.colours == k).ok_or_else(|| {
            let counts: Vec<String> = candidates.iter().map(|c| c.colours.to_string()).collect();
            CliError::input(format!(
                "no colouring of {} by cosets with {k} colours was found; available: {}",
                map.name(),
                counts.join(", ")
            ))
        })?,
    };
    let (p, q) = map.pq();
    let options = SvgOptions {
        size: args.size as f64,
        pairings: args.pairings,
        title: format!("{} {{{p},{q}}} plane model", map.name()),
    };
    let svg = plane_svg(&model, colouring, flags, &options);
    let svg_path = args.output.clone().unwrap_or_else(|| {
        Path::new("output")
            .join(map.name().replace('~', "-mirror").replace('\'', "-dual"))
            .join("plane.svg")
    });
    write_atomically(&svg_path, svg.as_bytes())?;
    say!(
        "{} {{{p},{q}}} {:?}: {} triangles, {} boundary sides, {} colours → {}",
        map.name(),
        model.geometry,
        model.tiles.len(),
        model.pairings.len(),
        colouring.colours,
        svg_path.display()
    )?;
    let counts: Vec<String> = candidates.iter().map(|c| c.colours.to_string()).collect();
    say!(
        "  colourings by cosets found with {} colours",
        counts.join(", ")
    )?;
    if let Some(png_path) = &args.png {
        let png = render_png(&svg, args.size).map_err(CliError::failure)?;
        write_atomically(png_path, &png)?;
        say!("  PNG {}×{} → {}", args.size, args.size, png_path.display())?;
    }
    Ok(())
}
