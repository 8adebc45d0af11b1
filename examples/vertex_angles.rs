//! Angles between consecutive map edges at every map vertex of a space model, in 3D:
//! `cargo run --release --example vertex_angles -- DIR/NAME/surface.obj Q [REACH]`.
//! Prints, per vertex, the smallest angle from the edges' first segments and from the points a
//! fraction REACH (default 0.1) along them, against the conformal 360°/Q.

use regmap::mapping::quality::vertex_angles;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: vertex_angles FILE.obj Q [REACH]");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).expect("read the OBJ");
    let surface = regmap::verify::obj::parse(&text, &args[1]).expect("parse the OBJ");
    let q: f64 = args[2].parse().expect("Q");
    let reach: f64 = args.get(3).map_or(0.1, |r| r.parse().expect("REACH"));
    let angles = vertex_angles(&surface.positions, &surface.cells, reach);
    let deg = |x: f64| x.to_degrees();
    let (mut lo_first, mut lo_along) = (f64::MAX, f64::MAX);
    for a in &angles {
        println!(
            "vertex {:6}  degree {}  min first {:6.2}°  min along {:6.2}°  [{}]",
            a.vertex,
            a.first_segment.len(),
            deg(a.min_first_segment()),
            deg(a.min_along()),
            a.first_segment
                .iter()
                .map(|&x| format!("{:.1}", deg(x)))
                .collect::<Vec<_>>()
                .join(" ")
        );
        lo_first = lo_first.min(a.min_first_segment());
        lo_along = lo_along.min(a.min_along());
    }
    println!(
        "{} vertices: min angle {:.2}° (first segments), {:.2}° (at {reach} of the edge) against {:.2}°",
        angles.len(),
        deg(lo_first),
        deg(lo_along),
        360.0 / q
    );
}
