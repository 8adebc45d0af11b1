//! Point location (docs/design.md §5): reflect a point into the fundamental triangle across whichever
//! mirror it lies beyond, recording the mirrors; the word's image in the group is the flag whose
//! triangle holds the point.

use super::{Complex, Isometry, Triangle};
use crate::group::{Element, Group, Word};
use crate::tolerance::MIRROR_SIDE;

/// Where a point lies in the tiling.
#[derive(Clone, Debug)]
pub struct Location {
    /// s₁…s_k with the point = σ_{s₁}∘…∘σ_{s_k}(base point).
    pub word: Word,
    /// The point moved into the fundamental triangle.
    pub base_point: Complex,
    /// σ_{s₁}∘…∘σ_{s_k}: the isometry taking the fundamental triangle to the point's triangle.
    pub transform: Isometry,
}

impl Location {
    /// The flag (group element) whose triangle holds the point.
    pub fn flag(&self, group: &Group) -> Element {
        group.eval(&self.word)
    }
}

/// Enough reflections for any point the models use; a point needing more is treated as lost.
const MAX_REFLECTIONS: usize = 1 << 16;

/// Locates a point of the model plane. Points on a mirror count as inside (a tolerance of
/// `1e-13` on the side test, relative to the chart's scale near the point).
pub fn locate(triangle: &Triangle, z: Complex) -> Option<Location> {
    let mut w = z;
    let mut letters = Vec::new();
    let mut transform = Isometry::identity(triangle.geometry);
    'outer: while letters.len() < MAX_REFLECTIONS {
        for (s, mirror) in triangle.mirrors.iter().enumerate() {
            if mirror.side(w) < -MIRROR_SIDE {
                w = mirror.reflection.apply(w);
                transform = transform.compose(&mirror.reflection);
                letters.push(s as u8);
                continue 'outer;
            }
        }
        return Some(Location {
            word: Word(letters),
            base_point: w,
            transform,
        });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;

    #[test]
    fn a_reflected_point_locates_back_to_its_word() {
        for (p, q) in [(3, 7), (4, 5), (3, 5), (4, 4), (3, 6)] {
            let t = Triangle::new(p, q);
            // A walk of reflections, applied in the order T_w = σ_{s1} ∘ … ∘ σ_{sk}.
            let word: Vec<u8> = [0u8, 1, 2, 1, 0, 2, 0, 1, 2, 0, 2, 1]
                .iter()
                .copied()
                .take(if t.geometry == Geometry::Spherical {
                    5
                } else {
                    12
                })
                .collect();
            let mut f = Isometry::identity(t.geometry);
            for &s in &word {
                f = f.compose(&t.reflection(s));
            }
            let z = f.apply(t.centre);
            let loc = locate(&t, z).unwrap();
            assert!((loc.base_point - t.centre).abs() < 1e-9, "{p} {q}");
            assert!(loc.transform.approx_eq(&f, 1e-9), "{p} {q}");
        }
    }
}
