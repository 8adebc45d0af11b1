//! How printable a space model's layout is, independent of its size: the edge gap and the
//! narrowest face opening as fractions of the longest side, the spread of the map's face areas
//! and the smallest angle between edges at a vertex:
//! `cargo run --release --example layout_quality -- DIR/NAME/surface.obj P Q`.

use regmap::clearance::Clearance;
use regmap::decorated::DecoratedSurface;
use regmap::mapping::SpaceModel;
use regmap::mapping::model::face_area_spread;
use regmap::mapping::quality::min_vertex_angle_ratio;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: layout_quality FILE.obj P Q");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).expect("read the OBJ");
    let surface = regmap::verify::obj::parse(&text, &args[1]).expect("parse the OBJ");
    let (p, q): (u32, u32) = (args[2].parse().expect("P"), args[3].parse().expect("Q"));
    let model = SpaceModel {
        positions: surface.positions.clone(),
        cells: surface.cells.clone(),
        region_triangles: 0,
        smoothing_sweeps: 0,
    };
    let decorated = DecoratedSurface::from_space_model("model", 0, (p, q), &model, 1);
    let longest = decorated
        .mesh
        .bounding_box()
        .map_or(f64::NAN, |b| b.longest_side());
    let c = Clearance::of(&decorated);
    let gap = c.edge_gap.map_or(f64::NAN, |g| g.distance / longest);
    let opening = c.face_opening.map_or(f64::NAN, |f| f.distance / longest);
    println!(
        "edge gap {:.5}  face opening {:.5}  (of the longest side)  face area spread {:.1}  min vertex angle {:.3} of 360°/q",
        gap,
        opening,
        face_area_spread(&model),
        min_vertex_angle_ratio(&model.positions, &model.cells, q)
    );
}
