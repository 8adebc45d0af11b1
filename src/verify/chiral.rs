//! A chiral map proved from its file (docs/design.md §15). The flags rebuilt from the mesh fall
//! into two orientation classes, swapped by each of a, b and c: a flag whose triangle N, O, M
//! (map vertex, edge midpoint, face centre) turns counter-clockwise with the triangles' winding,
//! and the rest. The rotations x = ca, y = ab, y⁻¹ = ba keep each class. The named map's relators
//! hold at every flag of one class: the counter-clockwise one if the file carries the map as
//! named, the other if it carries the mirror image (conjugating by b turns y into y⁻¹). The map is
//! chiral when no automorphism of the rebuilt flags (a permutation commuting with a, b and c)
//! takes one class onto the other, that is, none inverts both rotations.

use crate::group::Word;
use serde::Serialize;
use thiserror::Error;

/// What the file proves about a chiral map.
#[derive(Clone, Debug, Serialize)]
pub struct ChiralProof {
    /// The map the file carries: the named map or its mirror image, the surface oriented by its
    /// triangles' winding ([`super::verify`]) or by its outward normal
    /// ([`super::verify_in_space`]).
    pub carries: String,
    /// Whether that is the named map (false: its mirror image).
    pub as_named: bool,
    /// Whether no automorphism of the rebuilt map reverses its orientation.
    pub chiral: bool,
}

/// Why the rebuilt flags are not a chiral map of either hand.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum ChiralProofError {
    /// Some involution keeps a flag's orientation class: the mesh is not consistently oriented.
    #[error("flag {0}'s neighbour keeps its orientation class: the flags are not oriented")]
    NotOriented(usize),
    /// The relators fail at some flag of each class.
    #[error(
        "a rotation relator fails at flags of both orientation classes: the file carries neither \
         {name} nor {mirror}"
    )]
    Relators {
        /// The map's name.
        name: String,
        /// Its mirror image's name.
        mirror: String,
    },
}

/// Whether a flag (4·edge + 2·end + side, side 0 left of the edge's direction) lies in the
/// counter-clockwise class: N at the edge's start with the face on its left, or at its end with
/// the face on its right.
fn counter_clockwise(flag: usize) -> bool {
    let (end, side) = ((flag / 2) % 2, flag % 2);
    (side == 0) == (end == 0)
}

/// The rotations x, y, y⁻¹ over the flags, in the columns of [`crate::chiral`]: x = ca, y = ab,
/// y⁻¹ = ba (letters applied left to right, as the relators act).
fn rotations(involutions: &[Vec<usize>; 3]) -> [Vec<usize>; 3] {
    let [a, b, c] = involutions;
    let then = |first: &Vec<usize>, second: &Vec<usize>| -> Vec<usize> {
        first.iter().map(|&f| second[f]).collect()
    };
    [then(c, a), then(a, b), then(b, a)]
}

/// Whether every relator acts trivially at every flag of the class.
fn hold_on(rotations: &[Vec<usize>; 3], relators: &[Word], counter: bool) -> bool {
    let n = rotations[0].len();
    relators.iter().all(|r| {
        (0..n)
            .filter(|&f| counter_clockwise(f) == counter)
            .all(|f| r.0.iter().fold(f, |x, &s| rotations[s as usize][x]) == f)
    })
}

/// The hand the rebuilt flags carry and whether they are chiral.
pub fn prove(
    involutions: &[Vec<usize>; 3],
    relators: &[Word],
    name: &str,
    mirror: &str,
) -> Result<ChiralProof, ChiralProofError> {
    let n = involutions[0].len();
    for inv in involutions {
        if let Some(f) = (0..n).find(|&f| counter_clockwise(inv[f]) == counter_clockwise(f)) {
            return Err(ChiralProofError::NotOriented(f));
        }
    }
    let rotations = rotations(involutions);
    let as_named = if hold_on(&rotations, relators, true) {
        true
    } else if hold_on(&rotations, relators, false) {
        false
    } else {
        return Err(ChiralProofError::Relators {
            name: name.to_string(),
            mirror: mirror.to_string(),
        });
    };
    Ok(ChiralProof {
        carries: if as_named { name } else { mirror }.to_string(),
        as_named,
        chiral: !has_orientation_reversing_automorphism(involutions),
    })
}

/// Whether some automorphism of the flag graph takes flag 0 into the other class: tried for
/// each flag of that class, built along the graph and dropped at its first conflict.
pub fn has_orientation_reversing_automorphism(involutions: &[Vec<usize>; 3]) -> bool {
    let n = involutions[0].len();
    if n == 0 {
        return false;
    }
    let base_class = counter_clockwise(0);
    let mut image = vec![usize::MAX; n];
    let mut queue = Vec::with_capacity(n);
    (0..n)
        .filter(|&f| counter_clockwise(f) != base_class)
        .any(|target| {
            image.fill(usize::MAX);
            extends(involutions, target, &mut image, &mut queue)
        })
}

/// Whether 0 ↦ `target` extends to a permutation commuting with the involutions.
fn extends(
    involutions: &[Vec<usize>; 3],
    target: usize,
    image: &mut [usize],
    queue: &mut Vec<usize>,
) -> bool {
    queue.clear();
    queue.push(0);
    image[0] = target;
    let mut head = 0;
    while head < queue.len() {
        let u = queue[head];
        head += 1;
        for inv in involutions {
            let (v, wanted) = (inv[u], inv[image[u]]);
            if image[v] == usize::MAX {
                image[v] = wanted;
                queue.push(v);
            } else if image[v] != wanted {
                return false;
            }
        }
    }
    // The flags are one orbit (checked apart), so every flag got an image; a map commuting
    // with the involutions on a connected graph that is onto one flag's orbit is a bijection.
    true
}

/// The volume a closed triangle mesh encloses, signed by its winding: positive when the triangles
/// turn counter-clockwise seen from outside.
pub fn enclosed_volume(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [p, q, r] = t.map(|v| positions[v as usize]);
            let cross = [
                q[1] * r[2] - q[2] * r[1],
                q[2] * r[0] - q[0] * r[2],
                q[0] * r[1] - q[1] * r[0],
            ];
            (p[0] * cross[0] + p[1] * cross[1] + p[2] * cross[2]) / 6.0
        })
        .sum()
}
