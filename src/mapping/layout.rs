//! The target region's mesh laid out in the map's hyperbolic plane: boundary vertices pinned to
//! the aligned geodesic polygon, spaced evenly in hyperbolic length so that paired sides match,
//! and the interior placed by a Tutte embedding in the Klein model (one-to-one for a convex
//! boundary).

use crate::geometry::{Complex, Geometry};
use std::collections::HashMap;

/// Disk point → Klein point.
pub fn to_klein(z: Complex) -> Complex {
    z.scale(2.0 / (1.0 + z.norm_sqr()))
}

/// Klein point → disk point.
pub fn from_klein(k: Complex) -> Complex {
    k.scale(1.0 / (1.0 + (1.0 - k.norm_sqr()).max(0.0).sqrt()))
}

/// The point a fraction `f` of the way along the geodesic from z to w, by hyperbolic length.
pub fn along(z: Complex, w: Complex, f: f64) -> Complex {
    let g = Geometry::Hyperbolic;
    let to = g.to_origin(z);
    let u = to.apply(w);
    let r = u.abs();
    if r == 0.0 {
        return z;
    }
    let d = g.distance_at(r);
    to.inverse().apply(u.scale(g.radius_at(f * d) / r))
}

/// Tutte embedding: every free vertex at the mean of its neighbours (Gauss–Seidel in Klein
/// coordinates), pinned vertices fixed. Returns disk positions.
pub fn tutte(
    vertices: &[u32],
    neighbours: &HashMap<u32, Vec<u32>>,
    pinned: &HashMap<u32, Complex>,
) -> HashMap<u32, Complex> {
    let mut klein: HashMap<u32, Complex> = HashMap::with_capacity(vertices.len());
    let centre = pinned
        .values()
        .fold(Complex::ZERO, |s, &z| s + to_klein(z))
        .scale(1.0 / pinned.len().max(1) as f64);
    for &v in vertices {
        klein.insert(v, pinned.get(&v).map_or(centre, |&z| to_klein(z)));
    }
    let free: Vec<u32> = vertices
        .iter()
        .copied()
        .filter(|v| !pinned.contains_key(v))
        .collect();
    for _ in 0..20_000 {
        let mut change: f64 = 0.0;
        for &v in &free {
            let nb = &neighbours[&v];
            let mean = nb
                .iter()
                .fold(Complex::ZERO, |s, w| s + klein[w])
                .scale(1.0 / nb.len() as f64);
            change = change.max((mean - klein[&v]).abs());
            klein.insert(v, mean);
        }
        if change < 1e-13 {
            break;
        }
    }
    klein.into_iter().map(|(v, k)| (v, from_klein(k))).collect()
}
