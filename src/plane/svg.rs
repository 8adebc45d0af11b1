//! The plane model as an SVG picture: the disk boundary (or the sphere's equator), each flag's
//! triangle filled in its face's colour — light for even flags, dark for odd ones, the two
//! triangle types of the barycentric subdivision — geodesic sides as circular arcs, map edges
//! (sides NO, mirror c) heavier than the subdivision, and optionally the side pairings as numbered
//! arrows. A pure function: the caller writes the text.

use super::Flags;
use super::PlaneModel;
use crate::colouring::FaceColouring;
use crate::geometry::{Complex, Geometry, Isometry};
use crate::group::Gen;
use crate::tolerance::{COLLINEAR, SAME_PAIRING, STRAIGHT_ARC};
use std::fmt::Write;

/// How an SVG picture of a plane model is drawn.
#[derive(Clone, Debug)]
pub struct SvgOptions {
    /// Width and height in pixels.
    pub size: f64,
    /// Draw numbered arrows on paired boundary sides.
    pub pairings: bool,
    /// Text for the `<title>` element.
    pub title: String,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            size: 1000.0,
            pairings: false,
            title: String::new(),
        }
    }
}

/// Chart points at least this far out stand for the sphere's pole at ∞.
const AT_INFINITY: f64 = 1e6;

/// Where model points land on the page.
struct View {
    geometry: Geometry,
    centre: Complex,
    scale: f64,
    half: f64,
    /// Radius (in model units) beyond which the sphere's unbounded triangles are cut.
    far: f64,
}

impl View {
    fn of(model: &PlaneModel, size: f64) -> View {
        let half = size / 2.0;
        let (centre, radius) = match model.geometry {
            Geometry::Hyperbolic => (Complex::ZERO, 1.0),
            // The near hemisphere (inside the dashed equator) fills over half the picture.
            Geometry::Spherical => (Complex::ZERO, (model.extent() * 1.05).clamp(1.2, 1.8)),
            Geometry::Euclidean => {
                let (mut lo, mut hi) = (
                    Complex::new(f64::MAX, f64::MAX),
                    Complex::new(f64::MIN, f64::MIN),
                );
                for z in model.tiles.iter().flat_map(|t| t.corners) {
                    lo = Complex::new(lo.re.min(z.re), lo.im.min(z.im));
                    hi = Complex::new(hi.re.max(z.re), hi.im.max(z.im));
                }
                let r = 0.5 * (hi.re - lo.re).max(hi.im - lo.im);
                ((lo + hi).scale(0.5), r)
            }
        };
        View {
            geometry: model.geometry,
            centre,
            scale: 0.96 * half / radius,
            half,
            far: 4.0 * radius,
        }
    }

    fn page(&self, z: Complex) -> (f64, f64) {
        let w = (z - self.centre).scale(self.scale);
        (self.half + w.re, self.half - w.im)
    }

    /// The page length of a short model length at z, relative to the origin's.
    fn local_scale(&self, z: Complex) -> f64 {
        match self.geometry {
            Geometry::Hyperbolic => (1.0 - z.norm_sqr()).max(0.0),
            _ => 1.0,
        }
    }

    /// Path commands from `from` (the current point) along the geodesic to `to`.
    fn geodesic(&self, out: &mut String, from: Complex, to: Complex) {
        let mid = self.geometry.midpoint(from, to);
        let (p1, pm, p2) = (self.page(from), self.page(mid), self.page(to));
        let chord = (p2.0 - p1.0, p2.1 - p1.1);
        let turn = cross((pm.0 - p1.0, pm.1 - p1.1), (p2.0 - pm.0, p2.1 - pm.1));
        let length2 = chord.0 * chord.0 + chord.1 * chord.1;
        // A straight segment when the three points are (nearly) collinear.
        let circle = circumcircle(p1, pm, p2)
            .filter(|&(_, r)| turn.abs() > COLLINEAR * length2 && r < STRAIGHT_ARC * self.half);
        if let Some((c, r)) = circle {
            // Large when the arc's middle lies on the same side of the chord as the centre.
            let large = cross(chord, (pm.0 - p1.0, pm.1 - p1.1)).signum()
                == cross(chord, (c.0 - p1.0, c.1 - p1.1)).signum();
            let _ = write!(
                out,
                "A{r:.3} {r:.3} 0 {} {} {:.3} {:.3}",
                u8::from(large),
                u8::from(turn > 0.0),
                p2.0,
                p2.1
            );
            return;
        }
        let _ = write!(out, "L{:.3} {:.3}", p2.0, p2.1);
    }

    /// A closed geodesic polygon. On the sphere a corner at ∞ is cut off by an arc of radius
    /// `far` between the rays that reach it (lines through ∞ are lines through the origin).
    fn polygon(&self, out: &mut String, corners: &[Complex]) {
        let k = corners.len();
        let finite = |z: Complex| z.abs() < AT_INFINITY;
        let start = (0..k).find(|&i| finite(corners[i])).unwrap_or(0);
        let (x, y) = self.page(corners[start]);
        let _ = write!(out, "M{x:.3} {y:.3}");
        for step in 1..=k {
            let prev = corners[(start + step - 1) % k];
            let z = corners[(start + step) % k];
            if !finite(z) {
                let next = corners[(start + step + 1) % k];
                let (ux, uy) = self.page(prev.scale(self.far / prev.abs()));
                let (wx, wy) = self.page(next.scale(self.far / next.abs()));
                let (ox, oy) = self.page(Complex::ZERO);
                let r = self.far * self.scale;
                // The short way round, as the angle at ∞ is below π.
                let sweep = cross((ux - ox, uy - oy), (wx - ox, wy - oy)) > 0.0;
                let (nx, ny) = self.page(next);
                let _ = write!(
                    out,
                    "L{ux:.3} {uy:.3}A{r:.3} {r:.3} 0 0 {} {wx:.3} {wy:.3}L{nx:.3} {ny:.3}",
                    u8::from(sweep)
                );
            } else if finite(prev) {
                self.geodesic(out, prev, z);
            }
        }
        out.push('Z');
    }

    /// One side as an open path (a ray on the sphere when an end is at ∞).
    fn side(&self, out: &mut String, ends: [Complex; 2]) {
        let [mut u, mut v] = ends;
        if u.abs() >= AT_INFINITY {
            std::mem::swap(&mut u, &mut v);
        }
        let (x, y) = self.page(u);
        let _ = write!(out, "M{x:.3} {y:.3}");
        if v.abs() >= AT_INFINITY {
            let (fx, fy) = self.page(u.scale(self.far / u.abs()));
            let _ = write!(out, "L{fx:.3} {fy:.3}");
        } else {
            self.geodesic(out, u, v);
        }
    }
}

fn cross(u: (f64, f64), v: (f64, f64)) -> f64 {
    u.0 * v.1 - u.1 * v.0
}

fn circumcircle(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<((f64, f64), f64)> {
    let d = 2.0 * (a.0 * (b.1 - c.1) + b.0 * (c.1 - a.1) + c.0 * (a.1 - b.1));
    if d == 0.0 {
        return None;
    }
    let (a2, b2, c2) = (
        a.0 * a.0 + a.1 * a.1,
        b.0 * b.0 + b.1 * b.1,
        c.0 * c.0 + c.1 * c.1,
    );
    let x = (a2 * (b.1 - c.1) + b2 * (c.1 - a.1) + c2 * (a.1 - b.1)) / d;
    let y = (a2 * (c.0 - b.0) + b2 * (a.0 - c.0) + c2 * (b.0 - a.0)) / d;
    Some(((x, y), ((a.0 - x).powi(2) + (a.1 - y).powi(2)).sqrt()))
}

/// The light and dark shade of colour k out of `count`: hues spread by the golden angle, so
/// neighbouring colour numbers differ clearly whatever the count.
pub fn shades(k: usize, count: usize) -> (String, String) {
    let hue = if count <= 6 {
        [210.0, 35.0, 120.0, 350.0, 270.0, 55.0][k]
    } else {
        (k as f64 * 137.507_764) % 360.0
    };
    let band = (k / 12) % 3;
    let saturation = [0.62, 0.48, 0.75][band];
    (
        hsl(hue, saturation, [0.80, 0.74, 0.84][band]),
        hsl(hue, saturation, [0.58, 0.50, 0.64][band]),
    )
}

fn hsl(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let m = l - c / 2.0;
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A geodesic polygon drawn over the model (an aligned region and its copies).
#[derive(Clone, Debug)]
pub struct OverlayPolygon {
    /// The polygon's corners in the model plane, joined by geodesics.
    pub corners: Vec<Complex>,
    /// The fill colour, as an SVG colour (`#rrggbb` or a name).
    pub fill: String,
    /// The fill's opacity, 0–1.
    pub fill_opacity: f64,
    /// The outline's colour, as an SVG colour.
    pub stroke: String,
    /// Stroke width as a fraction of the picture's size.
    pub stroke_width: f64,
}

/// What is drawn over a plane model: polygons (in order, later ones on top) and labelled points.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// The polygons, drawn in order (later ones on top).
    pub polygons: Vec<OverlayPolygon>,
    /// Points in the model plane, each with its label.
    pub points: Vec<(Complex, String)>,
}

/// The picture of a plane model with a face colouring.
pub fn plane_svg<F: Flags + ?Sized>(
    model: &PlaneModel,
    colouring: &FaceColouring,
    group: &F,
    options: &SvgOptions,
) -> String {
    plane_svg_with(model, colouring, group, options, &Overlay::default())
}

/// The picture of a plane model with a face colouring and an overlay on top.
pub fn plane_svg_with<F: Flags + ?Sized>(
    model: &PlaneModel,
    colouring: &FaceColouring,
    group: &F,
    options: &SvgOptions,
    overlay: &Overlay,
) -> String {
    let size = options.size;
    let view = View::of(model, size);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" viewBox="0 0 {size} {size}">"#
    );
    let _ = writeln!(out, "<title>{}</title>", escape(&options.title));
    let _ = writeln!(
        out,
        r##"<rect width="100%" height="100%" fill="#ffffff"/>"##
    );
    let (cx, cy) = view.page(Complex::ZERO);
    let unit = view.scale;
    if model.geometry == Geometry::Hyperbolic {
        let _ = writeln!(
            out,
            r##"<circle cx="{cx:.3}" cy="{cy:.3}" r="{unit:.3}" fill="#f4f4f4" stroke="none"/>"##
        );
    }

    // Fills: one path per colour and shade; a hairline of the fill colour hides the seams.
    let colours = colouring.colours;
    let mut fills = vec![[String::new(), String::new()]; colours];
    for tile in &model.tiles {
        let colour = colouring.colour_of_flag[tile.flag as usize] as usize;
        let shade = group.parity(tile.flag) as usize;
        view.polygon(&mut fills[colour][shade], &tile.corners);
    }
    for (k, pair) in fills.iter().enumerate() {
        let (light, dark) = shades(k % colours.max(1), colours);
        for (d, fill) in pair.iter().zip([light, dark]) {
            if !d.is_empty() {
                let _ = writeln!(
                    out,
                    r#"<path d="{d}" fill="{fill}" stroke="{fill}" stroke-width="0.4" stroke-linejoin="round"/>"#
                );
            }
        }
    }

    // Sides: the subdivision (a, b) thin, map edges (c) heavy; each inner side once.
    let edge_width = size / 350.0;
    let thin_width = size / 1600.0;
    for s in [0u8, 1, 2] {
        let mut by_width: Vec<(f64, String)> = Vec::new();
        for tile in &model.tiles {
            let partner = group.neighbour(tile.flag, s);
            let boundary = model.pairing(tile.flag, s).is_some();
            if !boundary && partner < tile.flag {
                continue;
            }
            let ends = model.side_ends(tile.flag, s);
            let mid = if ends.iter().all(|z| z.abs() < AT_INFINITY) {
                model.geometry.midpoint(ends[0], ends[1])
            } else {
                Complex::ZERO
            };
            let base = if s == 2 { edge_width } else { thin_width };
            // Width classes so that long paths share one element.
            let w = quantise(base * view.local_scale(mid).max(0.03));
            let entry = match by_width.iter_mut().find(|(x, _)| *x == w) {
                Some(e) => e,
                None => {
                    by_width.push((w, String::new()));
                    by_width.last_mut().unwrap()
                }
            };
            view.side(&mut entry.1, ends);
        }
        let stroke = if s == 2 { "#1a1a1a" } else { "#3c3c3c" };
        let opacity = if s == 2 { 1.0 } else { 0.55 };
        for (w, d) in by_width {
            let _ = writeln!(
                out,
                r#"<path d="{d}" fill="none" stroke="{stroke}" stroke-opacity="{opacity}" stroke-width="{w:.3}" stroke-linecap="round" class="side-{}"/>"#,
                crate::group::word::GENERATOR_LETTERS[s as usize]
            );
        }
    }

    match model.geometry {
        Geometry::Hyperbolic => {
            let _ = writeln!(
                out,
                r##"<circle cx="{cx:.3}" cy="{cy:.3}" r="{unit:.3}" fill="none" stroke="#000000" stroke-width="{:.2}"/>"##,
                size / 400.0
            );
        }
        Geometry::Spherical => {
            let _ = writeln!(
                out,
                r##"<circle cx="{cx:.3}" cy="{cy:.3}" r="{unit:.3}" fill="none" stroke="#000000" stroke-opacity="0.35" stroke-dasharray="6 6" stroke-width="1"/>"##
            );
        }
        Geometry::Euclidean => {}
    }

    if options.pairings {
        draw_pairings(&mut out, model, &view);
    }
    draw_overlay(&mut out, &view, overlay, size);
    out.push_str("</svg>\n");
    out
}

fn draw_overlay(out: &mut String, view: &View, overlay: &Overlay, size: f64) {
    for p in &overlay.polygons {
        let mut d = String::new();
        view.polygon(&mut d, &p.corners);
        let _ = writeln!(
            out,
            r#"<path d="{d}" fill="{}" fill-opacity="{:.3}" stroke="{}" stroke-width="{:.3}" stroke-linejoin="round" class="overlay"/>"#,
            p.fill,
            p.fill_opacity,
            p.stroke,
            p.stroke_width * size
        );
    }
    let radius = size / 220.0;
    for (z, label) in &overlay.points {
        let (x, y) = view.page(*z);
        let _ = writeln!(
            out,
            r##"<circle cx="{x:.3}" cy="{y:.3}" r="{radius:.3}" fill="#000000" class="cone"/>"##
        );
        let _ = writeln!(
            out,
            r##"<text x="{:.3}" y="{:.3}" font-family="DejaVu Sans, sans-serif" font-size="{:.1}" fill="#000000">{}</text>"##,
            x + 1.5 * radius,
            y - 1.5 * radius,
            4.0 * radius,
            escape(label)
        );
    }
}

fn quantise(w: f64) -> f64 {
    (w * 8.0).round().max(0.5) / 8.0
}

/// Numbered arrows: the boundary sides grouped by their pairing isometry (one group per side of
/// the model's polygon); one arrow on a middle side of each group and one on its image.
fn draw_pairings(out: &mut String, model: &PlaneModel, view: &View) {
    let mut groups: Vec<(Isometry, Vec<usize>)> = Vec::new();
    for (i, pairing) in model.pairings.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|(iso, _)| iso.approx_eq(&pairing.isometry, SAME_PAIRING))
        {
            Some((_, members)) => members.push(i),
            None => groups.push((pairing.isometry, vec![i])),
        }
    }
    let mut done = vec![false; groups.len()];
    let mut label = 0;
    for g in 0..groups.len() {
        if done[g] {
            continue;
        }
        done[g] = true;
        let inverse = groups[g].0.inverse();
        if let Some(h) = groups
            .iter()
            .position(|(iso, _)| iso.approx_eq(&inverse, SAME_PAIRING))
        {
            done[h] = true;
        }
        label += 1;
        let members = &groups[g].1;
        let mids: Vec<Complex> = members
            .iter()
            .map(|&i| side_mid(model, model.pairings[i].flag, model.pairings[i].side))
            .collect();
        let mean = mids
            .iter()
            .fold(Complex::ZERO, |a, &z| a + z)
            .scale(1.0 / mids.len() as f64);
        let pick = (0..mids.len())
            .min_by(|&i, &j| (mids[i] - mean).abs().total_cmp(&(mids[j] - mean).abs()))
            .unwrap();
        let pairing = &model.pairings[members[pick]];
        let hue = (label as f64 * 137.507_764) % 360.0;
        let colour = hsl(hue, 0.85, 0.35);
        for (flag, side) in [
            (pairing.flag, pairing.side),
            (pairing.partner, pairing.side),
        ] {
            arrow(out, model, view, flag, side, label, &colour);
        }
    }
}

fn side_mid(model: &PlaneModel, flag: u32, side: Gen) -> Complex {
    let [u, v] = model.side_ends(flag, side);
    if u.abs() >= AT_INFINITY || v.abs() >= AT_INFINITY {
        return Complex::ZERO;
    }
    model.geometry.midpoint(u, v)
}

fn arrow(
    out: &mut String,
    model: &PlaneModel,
    view: &View,
    flag: u32,
    side: Gen,
    label: usize,
    colour: &str,
) {
    let [u, v] = model.side_ends(flag, side);
    let mid = side_mid(model, flag, side);
    let (a, b) = (view.page(u), view.page(v));
    let (m, len) = (
        view.page(mid),
        ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt(),
    );
    if len == 0.0 || !len.is_finite() {
        return;
    }
    let (dx, dy) = ((b.0 - a.0) / len, (b.1 - a.1) / len);
    let h = (0.35 * len).clamp(2.0, view.half / 40.0);
    let tip = (m.0 + dx * h, m.1 + dy * h);
    let left = (m.0 - dx * h - dy * h * 0.6, m.1 - dy * h + dx * h * 0.6);
    let right = (m.0 - dx * h + dy * h * 0.6, m.1 - dy * h - dx * h * 0.6);
    let _ = writeln!(
        out,
        r#"<path d="M{:.3} {:.3}L{:.3} {:.3}L{:.3} {:.3}Z" fill="{colour}" class="pairing"/>"#,
        tip.0, tip.1, left.0, left.1, right.0, right.1
    );
    // The label sits on the side of the arrow away from the tile's centre (outside the model).
    let c = view.page(model.tile(flag).centre);
    let normal = (-dy, dx);
    let sign = if (c.0 - m.0) * normal.0 + (c.1 - m.1) * normal.1 > 0.0 {
        -1.0
    } else {
        1.0
    };
    let font = (1.6 * h).max(6.0);
    let _ = writeln!(
        out,
        r#"<text x="{:.3}" y="{:.3}" font-family="DejaVu Sans, sans-serif" font-size="{font:.1}" fill="{colour}" text-anchor="middle" dominant-baseline="central">{label}</text>"#,
        m.0 + sign * normal.0 * 1.6 * h,
        m.1 + sign * normal.1 * 1.6 * h
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The centre and the angular span of an SVG arc with equal radii and no rotation, by the
    /// SVG specification's endpoint-to-centre conversion (implementation notes, F.6.5).
    fn arc_centre(
        p1: (f64, f64),
        p2: (f64, f64),
        r: f64,
        large: bool,
        sweep: bool,
    ) -> ((f64, f64), f64, f64) {
        let (x1, y1) = ((p1.0 - p2.0) / 2.0, (p1.1 - p2.1) / 2.0);
        let d2 = x1 * x1 + y1 * y1;
        let coef = ((r * r - d2).max(0.0) / d2).sqrt() * if large != sweep { 1.0 } else { -1.0 };
        let (cx1, cy1) = (coef * y1, -coef * x1);
        let centre = (cx1 + (p1.0 + p2.0) / 2.0, cy1 + (p1.1 + p2.1) / 2.0);
        let theta1 = (y1 - cy1).atan2(x1 - cx1);
        let theta2 = (-y1 - cy1).atan2(-x1 - cx1);
        let mut delta = (theta2 - theta1).rem_euclid(std::f64::consts::TAU);
        if !sweep {
            delta -= std::f64::consts::TAU;
        }
        (centre, theta1, delta)
    }

    #[test]
    fn arcs_pass_through_the_geodesic_midpoint() {
        let triangle_of = |p, q| crate::geometry::Triangle::new(p, q);
        let mut arcs = 0;
        for (p, q) in [(3, 7), (3, 5)] {
            let t = triangle_of(p, q);
            let geometry = t.geometry;
            let view = View {
                geometry,
                centre: Complex::ZERO,
                scale: 400.0,
                half: 500.0,
                far: 8.0,
            };
            let points = [
                Complex::new(0.3, 0.1),
                Complex::new(-0.5, 0.45),
                Complex::new(0.1, -0.8),
                Complex::new(0.7, 0.6),
                Complex::new(-0.2, -0.1),
            ];
            for &z in &points {
                for &w in &points {
                    if z == w {
                        continue;
                    }
                    let mut d = String::new();
                    view.geodesic(&mut d, z, w);
                    let mid = view.page(geometry.midpoint(z, w));
                    let numbers: Vec<f64> = d[1..].split(' ').map(|x| x.parse().unwrap()).collect();
                    if d.starts_with('L') {
                        continue;
                    }
                    let (r, large, sweep) = (numbers[0], numbers[3] == 1.0, numbers[4] == 1.0);
                    let end = (numbers[5], numbers[6]);
                    let (c, theta1, delta) = arc_centre(view.page(z), end, r, large, sweep);
                    let dm = ((mid.0 - c.0).powi(2) + (mid.1 - c.1).powi(2)).sqrt();
                    assert!(
                        (dm - r).abs() < 1e-2,
                        "{geometry:?} {z:?} {w:?}: {dm} vs {r}"
                    );
                    let theta_m = (mid.1 - c.1).atan2(mid.0 - c.0);
                    let along = if sweep {
                        (theta_m - theta1).rem_euclid(std::f64::consts::TAU)
                    } else {
                        -(theta1 - theta_m).rem_euclid(std::f64::consts::TAU)
                    };
                    assert!(along.abs() < delta.abs(), "{geometry:?} {z:?} {w:?}: {d}");
                    arcs += 1;
                }
            }
        }
        assert!(arcs >= 30, "{arcs} arcs checked");
    }

    #[test]
    fn shades_are_distinct_colours() {
        for count in [2, 6, 28, 60] {
            let mut all: Vec<String> = (0..count)
                .flat_map(|k| {
                    let (l, d) = shades(k, count);
                    [l, d]
                })
                .collect();
            all.sort();
            all.dedup();
            assert_eq!(all.len(), 2 * count);
        }
    }
}
