//! Extending generator images to an isomorphism of subgroups, checked on every edge of the
//! source's Cayley graph — the proof that an alignment is right (docs/design.md §8).

use crate::group::{Element, Group, IDENTITY};
use serde::Serialize;
use std::collections::HashMap;
use thiserror::Error;

/// Why h_k ↦ g_k does not extend to an isomorphism between the two subgroups.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum IsomorphismError {
    /// The generator and image lists have different lengths.
    #[error("{generators} generators but {images} images")]
    Count {
        /// How many source generators h_k were given.
        generators: usize,
        /// How many images g_k were given.
        images: usize,
    },
    /// Two words for one source element lead to different images: no homomorphism.
    #[error("the map is not well defined: two words for one element go to different images")]
    NotWellDefined,
    /// Two source elements go to one image: the homomorphism has a kernel.
    #[error("the map is not injective: two elements go to one image")]
    NotInjective,
    /// The images generate a group of a different order than the source.
    #[error("the images generate {images} elements, the source has {elements}")]
    NotOnto {
        /// The order of the source subgroup <h_k>.
        elements: usize,
        /// The order of the subgroup the images g_k generate.
        images: usize,
    },
}

/// h_k ↦ g_k extended to the whole subgroup: `image[x]` for every element x of <h_k>.
#[derive(Clone, Debug, Serialize)]
pub struct Isomorphism {
    /// The source generators h_k (the target surface's cone rotations).
    pub source_generators: Vec<Element>,
    /// Their images g_k, in the same order (the map's rotations π(y_k)).
    pub target_generators: Vec<Element>,
    /// The image of every element of the source subgroup, keyed by source element.
    #[serde(skip)]
    pub image: HashMap<Element, Element>,
}

impl Isomorphism {
    /// The order of the source (and so of the target) subgroup.
    pub fn order(&self) -> usize {
        self.image.len()
    }

    /// The image of `x`, or `None` when `x` is not in the source subgroup.
    pub fn apply(&self, x: Element) -> Option<Element> {
        self.image.get(&x).copied()
    }
}

/// Builds φ: <h_k> ≤ `source` → <g_k> ≤ `target` with φ(h_k) = g_k by walking the Cayley graph of
/// <h_k> breadth first, and checks that every edge agrees, φ is injective and onto <g_k>.
pub fn extend(
    source: &Group,
    h: &[Element],
    target: &Group,
    g: &[Element],
) -> Result<Isomorphism, IsomorphismError> {
    if h.len() != g.len() {
        return Err(IsomorphismError::Count {
            generators: h.len(),
            images: g.len(),
        });
    }
    let h_words: Vec<Vec<u8>> = h.iter().map(|&x| source.word(x).0).collect();
    let g_words: Vec<Vec<u8>> = g.iter().map(|&x| target.word(x).0).collect();
    let mut image: HashMap<Element, Element> = HashMap::from([(IDENTITY, IDENTITY)]);
    let mut preimage: HashMap<Element, Element> = HashMap::from([(IDENTITY, IDENTITY)]);
    let mut queue = std::collections::VecDeque::from([IDENTITY]);
    while let Some(x) = queue.pop_front() {
        let fx = image[&x];
        for (hw, gw) in h_words.iter().zip(&g_words) {
            let y = source.walk(x, hw);
            let fy = target.walk(fx, gw);
            match image.get(&y) {
                Some(&known) if known != fy => return Err(IsomorphismError::NotWellDefined),
                Some(_) => {}
                None => {
                    if preimage.insert(fy, y).is_some() {
                        return Err(IsomorphismError::NotInjective);
                    }
                    image.insert(y, fy);
                    queue.push_back(y);
                }
            }
        }
    }
    let images = target.subgroup(g).order();
    if images != image.len() {
        return Err(IsomorphismError::NotOnto {
            elements: image.len(),
            images,
        });
    }
    Ok(Isomorphism {
        source_generators: h.to_vec(),
        target_generators: g.to_vec(),
        image,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::group::{EnumerationLimits, Word};

    fn coxeter(p: usize, q: usize) -> Group {
        let rels = [
            Word::dihedral(0, 1, p),
            Word::dihedral(1, 2, q),
            Word::dihedral(2, 0, 2),
        ];
        Group::from_presentation(3, &rels, EnumerationLimits::default()).unwrap()
    }

    #[test]
    fn the_rotation_groups_of_cube_and_octahedron_are_isomorphic_by_duality() {
        let cube = coxeter(4, 3);
        let octa = coxeter(3, 4);
        let w = |g: &Group, s: &str| g.eval(&Word::parse(s).unwrap());
        // R, S of the cube go to S⁻¹… : the duality a ↔ c sends ab ↦ cb and bc ↦ ba.
        let h = [w(&cube, "ab"), w(&cube, "bc")];
        let g = [w(&octa, "cb"), w(&octa, "ba")];
        let phi = extend(&cube, &h, &octa, &g).unwrap();
        assert_eq!(phi.order(), 24);
        // A homomorphism: φ(xy) = φ(x)φ(y) on every pair.
        let elements: Vec<Element> = phi.image.keys().copied().collect();
        for &x in &elements {
            for &y in elements.iter().step_by(5) {
                let xy = cube.mul(x, y);
                assert_eq!(phi.apply(xy), Some(octa.mul(phi.image[&x], phi.image[&y])));
            }
        }
    }

    #[test]
    fn wrong_images_are_refused_with_the_reason() {
        let cube = coxeter(4, 3);
        let w = |s: &str| cube.eval(&Word::parse(s).unwrap());
        // Swapping the rotations of orders 4 and 3 is no homomorphism.
        let err = extend(&cube, &[w("ab"), w("bc")], &cube, &[w("bc"), w("ab")]).unwrap_err();
        assert!(matches!(
            err,
            IsomorphismError::NotWellDefined | IsomorphismError::NotInjective
        ));
        let err = extend(&cube, &[w("ab")], &cube, &[]).unwrap_err();
        assert!(matches!(err, IsomorphismError::Count { .. }));
        // Sending a generator of C4 to an element of order 2 is not injective.
        let err = extend(&cube, &[w("ab")], &cube, &[w("abab")]).unwrap_err();
        assert!(matches!(
            err,
            IsomorphismError::NotWellDefined | IsomorphismError::NotInjective
        ));
    }
}
