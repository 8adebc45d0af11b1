//! `preview.png`: the print rendered on the CPU — a perspective view from above the front,
//! z-buffered triangles, Lambert shading with a key and a fill light, each triangle in its
//! colour, on a light background.

use crate::mesh::TriMesh;
use crate::tolerance::{ROUNDING, SMALLEST_VIEW};
use glam::{DVec2, DVec3};
use std::io::{self, Write};

/// An RGB image, row-major, top row first.
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// The pixels' sRGB colours, `width` per row, top row first.
    pub pixels: Vec<[u8; 3]>,
}

/// Renders a mesh with per-triangle sRGB colours.
pub fn render(
    mesh: &TriMesh,
    colour: impl Fn(usize) -> [u8; 3],
    width: usize,
    height: usize,
) -> Image {
    let background = [0xEE, 0xEE, 0xEA];
    let mut image = Image {
        width,
        height,
        pixels: vec![background; width * height],
    };
    let Some(bb) = mesh.bounding_box() else {
        return image;
    };
    let lo = DVec3::from_array(bb.min);
    let hi = DVec3::from_array(bb.max);
    let centre = (lo + hi) / 2.0;
    let radius = ((hi - lo).length() / 2.0).max(SMALLEST_VIEW);
    // Camera: from the front-right, above (z is up), looking at the centre.
    let forward = DVec3::new(-0.55, 0.75, -0.62).normalize();
    let eye = centre - forward * radius * 3.2;
    let right = forward.cross(DVec3::Z).normalize();
    let up = right.cross(forward);
    // The bounding sphere would fill the frame at 3.2 / 1; the model itself is smaller.
    let focal = 0.5 * width.min(height) as f64 * 3.2 * 1.3;
    let project = |p: DVec3| {
        let d = p - eye;
        let z = d.dot(forward);
        let s = DVec2::new(d.dot(right), d.dot(up)) * (focal / z);
        (
            DVec2::new(width as f64 / 2.0 + s.x, height as f64 / 2.0 - s.y),
            z,
        )
    };
    let key = DVec3::new(-0.4, 0.5, -0.75).normalize();
    let fill = DVec3::new(0.7, 0.2, -0.2).normalize();
    let mut depth = vec![f64::INFINITY; width * height];
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        if normal.dot(a - eye) >= 0.0 {
            continue; // facing away
        }
        let light = 0.25 + 0.65 * (-normal.dot(key)).max(0.0) + 0.2 * (-normal.dot(fill)).max(0.0);
        let rgb = colour(t).map(|c| {
            let linear = (c as f64 / 255.0).powf(2.2) * light;
            (linear.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8
        });
        let [(pa, za), (pb, zb), (pc, zc)] = [a, b, c].map(project);
        let min = pa.min(pb).min(pc).floor().max(DVec2::ZERO);
        let max = pa
            .max(pb)
            .max(pc)
            .ceil()
            .min(DVec2::new(width as f64 - 1.0, height as f64 - 1.0));
        let area = (pb - pa).perp_dot(pc - pa);
        if area.abs() < ROUNDING || min.x > max.x || min.y > max.y {
            continue;
        }
        for y in min.y as usize..=max.y as usize {
            for x in min.x as usize..=max.x as usize {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let w0 = (pc - pb).perp_dot(p - pb) / area;
                let w1 = (pa - pc).perp_dot(p - pc) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * za + w1 * zb + w2 * zc;
                let k = y * width + x;
                if z < depth[k] {
                    depth[k] = z;
                    image.pixels[k] = rgb;
                }
            }
        }
    }
    image
}

/// Writes an image as PNG.
pub fn write_png(out: impl Write, image: &Image) -> io::Result<()> {
    let mut encoder = png::Encoder::new(out, image.width as u32, image.height as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    let data: Vec<u8> = image.pixels.iter().flatten().copied().collect();
    writer.write_image_data(&data).map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)
}
