//! Rasterising a picture: SVG text to PNG bytes through resvg, at a requested square size.

use resvg::{tiny_skia, usvg};

/// Renders SVG text to a PNG of `size` × `size` pixels (the picture scaled to fit).
pub fn render_png(svg: &str, size: u32) -> Result<Vec<u8>, String> {
    let mut options = usvg::Options::default();
    if svg.contains("<text") {
        options.fontdb_mut().load_system_fonts();
    }
    let tree =
        usvg::Tree::from_str(svg, &options).map_err(|e| format!("cannot read the SVG: {e}"))?;
    let mut pixmap = tiny_skia::Pixmap::new(size, size)
        .ok_or_else(|| format!("cannot make a {size}×{size} image"))?;
    let (w, h) = (tree.size().width(), tree.size().height());
    let transform = tiny_skia::Transform::from_scale(size as f32 / w, size as f32 / h);
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode the PNG: {e}"))
}
