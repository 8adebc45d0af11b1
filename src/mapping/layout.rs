//! The target region's mesh laid out in the map's hyperbolic plane: boundary vertices pinned to
//! the aligned geodesic polygon, spaced evenly in hyperbolic length so that paired sides match,
//! and the interior placed by a Tutte embedding in the Klein model (one-to-one for a convex
//! boundary).

use crate::geometry::{Complex, Geometry, Isometry};
use crate::tolerance::{ROUNDING, SMOOTHING_CONVERGED, TUTTE_CONVERGED};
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

/// Floater's mean-value weights from the 3D mesh: for each triangle corner at v with angle θ,
/// tan(θ/2)/|v − w| toward each of the other two corners. Positive, so the Tutte embedding with
/// these weights is one-to-one for a convex boundary, and close to conformal.
pub fn mean_value_weights(
    triangles: &[[u32; 3]],
    position: &dyn Fn(u32) -> [f64; 3],
) -> HashMap<u32, Vec<(u32, f64)>> {
    let mut weights: HashMap<u32, HashMap<u32, f64>> = HashMap::new();
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    for t in triangles {
        for i in 0..3 {
            let (v, a, b) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
            let (pv, pa, pb) = (position(v), position(a), position(b));
            let (ea, eb) = (sub(pa, pv), sub(pb, pv));
            let (la, lb) = (norm(ea), norm(eb));
            let cos =
                ((ea[0] * eb[0] + ea[1] * eb[1] + ea[2] * eb[2]) / (la * lb)).clamp(-1.0, 1.0);
            let half = (cos.acos() / 2.0).tan();
            let w = weights.entry(v).or_default();
            *w.entry(a).or_default() += half / la.max(ROUNDING);
            *w.entry(b).or_default() += half / lb.max(ROUNDING);
        }
    }
    // Each star in vertex order: the sweeps sum it in this order, and a hash map's order changes
    // from run to run (and with it the last digits of the layout).
    weights
        .into_iter()
        .map(|(v, w)| {
            let mut star: Vec<(u32, f64)> = w.into_iter().collect();
            star.sort_unstable_by_key(|&(w, _)| w);
            (v, star)
        })
        .collect()
}

/// Tutte embedding: every free vertex at the weighted mean of its neighbours (Gauss–Seidel in
/// Klein coordinates), pinned vertices fixed. Returns disk positions.
pub fn tutte(
    weights: &HashMap<u32, Vec<(u32, f64)>>,
    pinned: &HashMap<u32, Complex>,
) -> HashMap<u32, Complex> {
    let centre = pinned
        .values()
        .fold(Complex::ZERO, |s, &z| s + to_klein(z))
        .scale(1.0 / pinned.len().max(1) as f64);
    // Dense indices: the sweeps below run thousands of times over every vertex.
    let mut ids: Vec<u32> = weights.keys().copied().collect();
    ids.sort_unstable();
    let index: HashMap<u32, usize> = ids.iter().enumerate().map(|(i, &v)| (v, i)).collect();
    let mut klein: Vec<Complex> = ids
        .iter()
        .map(|v| pinned.get(v).map_or(centre, |&z| to_klein(z)))
        .collect();
    // (vertex, its neighbours with their weights, the weights' sum) for every free vertex.
    type Star = (usize, Vec<(usize, f64)>, f64);
    let stars: Vec<Star> = ids
        .iter()
        .enumerate()
        .filter(|(_, v)| !pinned.contains_key(v))
        .map(|(i, v)| {
            let star: Vec<(usize, f64)> = weights[v].iter().map(|&(w, x)| (index[&w], x)).collect();
            let total = star.iter().map(|s| s.1).sum();
            (i, star, total)
        })
        .collect();
    for _ in 0..20_000 {
        let mut change: f64 = 0.0;
        for (i, star, total) in &stars {
            let sum = star
                .iter()
                .fold(Complex::ZERO, |s, &(w, x)| s + klein[w].scale(x));
            let mean = sum.scale(1.0 / total);
            change = change.max((mean - klein[*i]).norm_sqr());
            klein[*i] = mean;
        }
        if change < TUTTE_CONVERGED {
            break;
        }
    }
    ids.iter()
        .zip(klein)
        .map(|(&v, k)| (v, from_klein(k)))
        .collect()
}

/// Successive over-relaxation factor of the smoothing sweeps (1: plain Gauss–Seidel).
const OVER_RELAXATION: f64 = 1.45;

/// A boundary vertex that is the image of another under a side pairing: its position is always
/// `pairing(position of rep)`, so the two move as one vertex of the closed surface.
#[derive(Clone, Copy, Debug)]
pub struct Partner {
    /// The vertex whose position this one copies.
    pub rep: u32,
    /// The side pairing that carries `rep`'s position onto this vertex.
    pub pairing: Isometry,
}

/// Laplacian smoothing in the hyperbolic plane with periodic boundary conditions: every vertex
/// that is neither pinned nor a partner moves to the weighted hyperbolic mean of its neighbours —
/// taken in a Klein frame centred on it, with a boundary vertex's star completed by its
/// partners' neighbours carried back through their pairings. Up to `steps` Gauss–Seidel sweeps,
/// stopping when no vertex moves by 1e-10. Returns the sweeps run.
pub fn smooth_periodic(
    weights: &HashMap<u32, Vec<(u32, f64)>>,
    plane: &mut HashMap<u32, Complex>,
    partners: &HashMap<u32, Partner>,
    pinned: &dyn Fn(u32) -> bool,
    steps: usize,
) -> usize {
    let g = Geometry::Hyperbolic;
    let mut ids: Vec<u32> = weights.keys().copied().collect();
    ids.sort_unstable();
    let index: HashMap<u32, usize> = ids.iter().enumerate().map(|(i, &v)| (v, i)).collect();
    let mut at: Vec<Complex> = ids.iter().map(|v| plane[v]).collect();
    // The star of each moving vertex: (neighbour, pairing carrying it into the vertex's copy
    // of the plane, or None for the identity, weight).
    let mut stars: Vec<Vec<(usize, Option<Isometry>, f64)>> = vec![Vec::new(); ids.len()];
    for (i, &v) in ids.iter().enumerate() {
        if pinned(v) || partners.contains_key(&v) {
            continue;
        }
        stars[i].extend(weights[&v].iter().map(|&(w, x)| (index[&w], None, x)));
    }
    let mut partner_list: Vec<(u32, &Partner)> = partners.iter().map(|(&v, p)| (v, p)).collect();
    partner_list.sort_unstable_by_key(|&(v, _)| v);
    for (v, p) in partner_list {
        let rep = index[&p.rep];
        if pinned(p.rep) {
            continue;
        }
        let back = p.pairing.inverse();
        stars[rep].extend(weights[&v].iter().map(|&(w, x)| (index[&w], Some(back), x)));
    }
    let moving: Vec<usize> = (0..ids.len()).filter(|&i| !stars[i].is_empty()).collect();
    let mut partners_of: Vec<Vec<(usize, Isometry)>> = vec![Vec::new(); ids.len()];
    for (v, p) in partners {
        partners_of[index[&p.rep]].push((index[v], p.pairing));
    }
    let mut sweeps = 0;
    for _ in 0..steps {
        sweeps += 1;
        let mut change: f64 = 0.0;
        for &i in &moving {
            let frame = g.to_origin(at[i]);
            let (sum, total) =
                stars[i]
                    .iter()
                    .fold((Complex::ZERO, 0.0), |(s, t), &(w, pairing, x)| {
                        let z = pairing.map_or(at[w], |p| p.apply(at[w]));
                        (s + to_klein(frame.apply(z)).scale(x), t + x)
                    });
            // Over-relaxed along the geodesic to the mean: the same fixed point, fewer sweeps —
            // unless that would leave the plane (neighbours far out in a stretched layout).
            let mean = sum.scale(1.0 / total);
            let relaxed = mean.scale(OVER_RELAXATION);
            let local = from_klein(if relaxed.norm_sqr() < 0.98 {
                relaxed
            } else {
                mean
            });
            change = change.max(g.distance(Complex::ZERO, local));
            at[i] = frame.inverse().apply(local);
            for &(v, pairing) in &partners_of[i] {
                at[v] = pairing.apply(at[i]);
            }
        }
        if change < SMOOTHING_CONVERGED {
            break;
        }
    }
    for (i, &v) in ids.iter().enumerate() {
        plane.insert(v, at[i]);
    }
    sweeps
}
