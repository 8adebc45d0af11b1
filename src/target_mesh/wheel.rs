//! The 3D mesh of a wheel target: a hub joined by n spokes to a ring (and that ring by n more
//! spokes in line to the next, for r rings), thickened into a closed surface of genus n·r that is
//! symmetric under the wheel's D_n × C2 — its rotations are rotations of space, so H_T moves the
//! target's faces rigidly onto each other.
//!
//! Each tile is laid out in strip coordinates: X the distance from the hub's axis, Y′ from 0 on
//! the mirror a (through the spokes) to 1 on the mirror b (through the holes) or a hole's rim.
//! Drawn as the quarter disk X·e^{iY′π/2} the (2r + 3)-gonal tile is convex, with the hub's
//! centre a true corner, so every tile is meshed there as k quads around its centre like the
//! doubled maps' tiles; the plane point is lifted to the top sheet (the bottom one is its image
//! under d) with a round rim.

use super::{GridPoint, MeshParams, TargetMesh, TileGrid, grid_triangles, smooth};
use crate::group::Element;
use crate::regular::{A, B, C};
use crate::target::{D, TargetSurface};
use crate::tolerance::{DIVISOR_FLOOR, ROUNDING};
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::f64::consts::PI;

/// Half the wheel's thickness: the radius of the rim's round edge, and the height of the hub.
const THICKNESS: f64 = 0.25;
/// Half the width of a spoke, on the circle through the holes' centres.
const SPOKE: f64 = 0.1;
/// Half the width of the ring.
const RING: f64 = 0.12;
/// Half the size of a hole (a rounded square, |ρ|⁴ + |σ|⁴ = HOLE⁴ in local coordinates).
///
/// Small holes in a thick wheel: on wheel-7 R7.1's edges leave 0.033 of the longest side between
/// them, and its faces open 0.017 (0.010 and 0.009 with holes twice the thickness across and
/// round spokes); R5.11′ on wheel-5 goes from 0.051 and 0.16 to 0.12 and 0.25.
const HOLE: f64 = 0.1;
/// Smallest hub radius (for few spokes the holes would reach the axis).
const HUB: f64 = 0.3;
/// Below this, a strip coordinate or an inset is rounding.
const EXACT: f64 = ROUNDING;
/// Samples of the hole's rim for spacing its points by length.
const RIM_SAMPLES: usize = 400;

/// The wheel's proportions for n spokes and r rings.
struct Wheel {
    /// Angle from the mirror a to the mirror b: π/n.
    half_period: f64,
    /// Distance of each ring's holes' centres from the axis, the outermost first.
    holes: Vec<f64>,
    /// Radius of the outermost ring's outer rim.
    outer: f64,
}

impl Wheel {
    fn new(spokes: u32, rings: u32) -> Wheel {
        let half_period = PI / spokes as f64;
        // Along the circle through the innermost holes' centres a half period holds half a
        // spoke and half a hole; each further ring of holes lies one ring's width farther out.
        let innermost = ((SPOKE + HOLE) / half_period).max(HUB + HOLE);
        let mut holes: Vec<f64> = (0..rings)
            .map(|i| innermost + i as f64 * 2.0 * (HOLE + RING))
            .collect();
        holes.reverse();
        Wheel {
            half_period,
            outer: holes[0] + HOLE + 2.0 * RING,
            holes,
        }
    }

    /// How far below the mirror b the hole reaches at distance x from the axis, as an angle (its
    /// arc length along the circle through the hole's centre, over that circle's radius).
    fn bite(&self, x: f64) -> f64 {
        self.holes
            .iter()
            .map(|&centre| {
                let t = (x - centre) / HOLE;
                // The fourth root turns a rounding of t at the hole's ends (1 − 1e-16) into a
                // bite of 1e-5, which moved the corners there off their mirror.
                if t.abs() >= 1.0 - EXACT {
                    0.0
                } else {
                    HOLE * (1.0 - t.powi(4)).powf(0.25) / centre
                }
            })
            .sum()
    }

    /// The plane point of strip coordinates (x, y′).
    fn plane(&self, x: f64, y: f64) -> DVec2 {
        let theta = y * (self.half_period - self.bite(x));
        DVec2::new(x * theta.cos(), x * theta.sin())
    }

    /// Distance of a plane point of the first tile (between the two mirrors) from the wheel's
    /// outline: the outer circle or a hole.
    fn inset(&self, p: DVec2) -> f64 {
        let (r, theta) = (p.length(), p.y.atan2(p.x));
        let hole = self
            .holes
            .iter()
            .map(|&centre| {
                let rho = r - centre;
                let sigma = centre * (theta - self.half_period);
                (rho.powi(4) + sigma.powi(4)).powf(0.25) - HOLE
            })
            .fold(f64::INFINITY, f64::min);
        (self.outer - r).min(hole).max(0.0)
    }

    /// The top sheet over a plane point: flat at height THICKNESS, bending down to the outline
    /// in a quarter circle (an ellipse across the ring and the spokes, narrower than that).
    fn lift(&self, p: DVec2) -> DVec3 {
        // On the outline the inset is 0 but for rounding, which the square root would make 1e-9.
        let t = (self.inset(p) / THICKNESS).min(1.0);
        let t = if t < EXACT { 0.0 } else { t };
        let z = THICKNESS * (1.0 - (1.0 - t) * (1.0 - t)).max(0.0).sqrt();
        DVec3::new(p.x, p.y, z)
    }

    /// Strip points along the rim of the hole centred at `centre` from its far end to its near
    /// end on the mirror b, spaced evenly in the plane.
    fn rim_xs(&self, centre: f64, steps: usize) -> Vec<f64> {
        // The rim as the bite curve, walked by the hole's own angle so its steep ends are dense.
        let at = |s: f64| {
            let c = (s * PI).cos();
            centre + HOLE * c.signum() * c.abs().sqrt()
        };
        let points: Vec<(f64, DVec2)> = (0..=RIM_SAMPLES)
            .map(|i| {
                let x = at(i as f64 / RIM_SAMPLES as f64);
                (x, self.plane(x, 1.0))
            })
            .collect();
        let mut length = vec![0.0];
        for w in points.windows(2) {
            length.push(length[length.len() - 1] + (w[1].1 - w[0].1).length());
        }
        let total = length[RIM_SAMPLES];
        let mut k = 0;
        (0..=steps)
            .map(|j| {
                let s = total * j as f64 / steps as f64;
                while k + 1 < RIM_SAMPLES && length[k + 1] < s {
                    k += 1;
                }
                let f = ((s - length[k]) / (length[k + 1] - length[k]).max(DIVISOR_FLOOR))
                    .clamp(0.0, 1.0);
                points[k].0 + f * (points[k + 1].0 - points[k].0)
            })
            .collect()
    }
}

/// The quarter disk point of strip coordinates, and back.
fn to_quarter(strip: DVec2) -> DVec2 {
    let phi = strip.y * PI / 2.0;
    DVec2::new(strip.x * phi.cos(), strip.x * phi.sin())
}

fn from_quarter(q: DVec2) -> DVec2 {
    DVec2::new(q.length(), (q.y.atan2(q.x) / (PI / 2.0)).clamp(0.0, 1.0))
}

/// A point moved by the motion of a tile: its word's mirrors applied right to left.
fn moved(word: &[u8], half_period: f64, p: DVec3) -> DVec3 {
    let (c2, s2) = ((2.0 * half_period).cos(), (2.0 * half_period).sin());
    word.iter().rev().fold(p, |q, &s| match s {
        A | C => DVec3::new(q.x, -q.y, q.z),
        B => DVec3::new(c2 * q.x + s2 * q.y, s2 * q.x - c2 * q.y, q.z),
        D => DVec3::new(q.x, q.y, -q.z),
        _ => q,
    })
}

/// What names a mesh vertex, so that every tile holding it finds the same one.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
enum Key {
    Corner { corner: u8, coset: u32 },
    Side { side: u8, pair: Element, index: u32 },
    Inner { tile: Element, index: u32 },
}

/// Builds the 3D mesh of the wheel of `spokes` spokes and `rings` rings; tile x of the surface is
/// mesh tile x.
pub fn wheel_mesh(
    surface: &TargetSurface,
    spokes: u32,
    rings: u32,
    params: &MeshParams,
) -> TargetMesh {
    let wheel = Wheel::new(spokes, rings);
    let group = &surface.surface.group;
    let polygon = &surface.surface.polygon;
    let n = params.resolution.clamp(1, MAX_RESOLUTION);
    let k = polygon.sides.len();
    let cosets: Vec<Vec<u32>> = polygon
        .corners
        .iter()
        .map(|c| group.generator_cosets(&[c.u, c.v]).class_of)
        .collect();
    // The first tile in strip coordinates, drawn as the quarter disk. Mesh side i runs from
    // corner i to corner i + 1 and is the polygon's side i + 1: the outer rim, then across each
    // ring and along its hole's rim, across the hub, along the spokes' mirror; the hub's centre
    // is the disk's.
    let w = &wheel;
    let steps = 2 * n;
    let along = |a: f64, b: f64, j: usize| a + (b - a) * j as f64 / steps as f64;
    let straight = |from: DVec2, to: DVec2| -> Vec<DVec2> {
        (0..=steps)
            .map(|j| DVec2::new(along(from.x, to.x, j), along(from.y, to.y, j)))
            .collect()
    };
    let mut strip_corners = vec![DVec2::new(w.outer, 0.0), DVec2::new(w.outer, 1.0)];
    let mut strip_sides = vec![straight(strip_corners[0], strip_corners[1])];
    for &centre in &w.holes {
        // Where the hole's rim leaves the mirror b, away from the hub and next to it.
        let (far, near) = (centre + HOLE, centre - HOLE);
        strip_sides.push(straight(
            strip_corners[strip_corners.len() - 1],
            DVec2::new(far, 1.0),
        ));
        strip_sides.push(
            w.rim_xs(centre, steps)
                .iter()
                .map(|&x| DVec2::new(x, 1.0))
                .collect(),
        );
        strip_corners.extend([DVec2::new(far, 1.0), DVec2::new(near, 1.0)]);
    }
    // Across the hub along the mirror b (y′ = 1 down to the axis, where every y′ is the centre).
    strip_sides.push(straight(
        strip_corners[strip_corners.len() - 1],
        DVec2::new(0.0, 1.0),
    ));
    strip_corners.push(DVec2::ZERO);
    strip_sides.push(straight(DVec2::ZERO, strip_corners[0]));
    debug_assert_eq!((strip_corners.len(), strip_sides.len()), (k, k));
    let corners: Vec<DVec2> = strip_corners.iter().map(|&p| to_quarter(p)).collect();
    let sides: Vec<Vec<DVec2>> = strip_sides
        .iter()
        .map(|side| side.iter().map(|&p| to_quarter(p)).collect())
        .collect();
    // Halfway between the mirrors, among the holes: the hub's centre and the holes' corners stay
    // in view of it.
    let among = w.holes.iter().sum::<f64>() / w.holes.len() as f64;
    let centre = to_quarter(DVec2::new(among, 0.5));
    let frame = TileGrid {
        spokes: (0..k)
            .map(|i| {
                (0..=n)
                    .map(|t| sides[i][n].lerp(centre, t as f64 / n as f64))
                    .collect()
            })
            .collect(),
        corners,
        sides,
        centre,
        n,
    };
    // Every grid point of every tile as a quarter disk point, with the key that names it.
    let mut ids: HashMap<Key, u32> = HashMap::new();
    let mut positions: Vec<DVec3> = Vec::new();
    let mut triangles = Vec::new();
    let mut tile_of_triangle = Vec::new();
    let mut tile_grids = Vec::with_capacity(group.order());
    for g in 0..group.order() as Element {
        let word = group.word(g).0;
        let mut grid = Vec::with_capacity(k * (n + 1) * (n + 1));
        for i in 0..k {
            for u in 0..=n {
                for v in 0..=n {
                    let (point, strip) = frame.point(i, u, v);
                    let key = match point {
                        GridPoint::Corner(c) => Key::Corner {
                            corner: c as u8,
                            coset: cosets[c][g as usize],
                        },
                        GridPoint::Side(side, index) => Key::Side {
                            side: side as u8,
                            pair: g.min(group.right(g, polygon.sides[(side + 1) % k])),
                            index: index as u32,
                        },
                        GridPoint::Inner { index, .. } => Key::Inner {
                            tile: g,
                            index: index as u32,
                        },
                    };
                    let id = *ids.entry(key).or_insert_with(|| {
                        let strip = from_quarter(strip);
                        let p = wheel.lift(wheel.plane(strip.x, strip.y));
                        positions.push(moved(&word, wheel.half_period, p));
                        (positions.len() - 1) as u32
                    });
                    grid.push(id);
                }
            }
        }
        // The first tile faces up (+z, outward); a motion of odd length turns a tile over.
        let reversed = group.length(g) % 2 == 1;
        let before = triangles.len();
        grid_triangles(&grid, k, n, reversed, &mut triangles);
        tile_of_triangle.extend(std::iter::repeat_n(g, triangles.len() - before));
        tile_grids.push(grid);
    }
    let mut mesh = TargetMesh {
        positions,
        triangles,
        resolution: n,
        tile_of_triangle,
        tile_grids,
    };
    smooth(&mut mesh, params.smoothing.max(LEAST_SMOOTHING));
    mesh
}

/// Taubin steps a wheel's mesh needs: the strip coordinates straighten the right angles where the
/// hole's rim leaves the mirror b (and widen the hub's centre to a right angle), and the grid
/// folds there until smoothed; 10 steps leave no fold up to 12 spokes at resolutions 2–5.
const LEAST_SMOOTHING: usize = 10;

/// Finest grid a wheel is meshed at: finer grids fold at those corners in ways smoothing does not
/// undo (160 crossing pairs on 10 spokes at resolution 6; more smoothing made it worse).
pub const MAX_RESOLUTION: usize = 5;

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tile is the first one moved by its word's mirrors, point for point: H_T's rotations
    /// move the target's faces rigidly (the corners where a hole's rim leaves its mirror were once
    /// 4e-5 off it, a rounding the fourth root of the hole's outline had magnified).
    #[test]
    fn every_tile_is_the_first_moved_by_its_mirrors() {
        let wheels = (1..=crate::target::MAX_WHEEL_RINGS).flat_map(|rings| {
            (2..=crate::target::most_spokes(rings)).map(move |spokes| (spokes, rings))
        });
        for (spokes, rings) in wheels {
            let surface = TargetSurface::wheel(spokes, rings).unwrap();
            let wheel = Wheel::new(spokes, rings);
            for resolution in 2..=MAX_RESOLUTION {
                let params = MeshParams {
                    resolution,
                    ..Default::default()
                };
                let mesh = wheel_mesh(&surface, spokes, rings, &params);
                let first = &mesh.tile_grids[0];
                for (g, grid) in mesh.tile_grids.iter().enumerate() {
                    let word = surface.surface.group.word(g as Element).0;
                    for (&v, &f) in grid.iter().zip(first) {
                        let want = moved(&word, wheel.half_period, mesh.positions[f as usize]);
                        let got = mesh.positions[v as usize];
                        assert!(
                            (want - got).length() < 1e-9,
                            "{} at resolution {resolution}, tile {g}: {got} for {want}",
                            surface.base
                        );
                    }
                }
            }
        }
    }
}
