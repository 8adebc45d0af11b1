//! The genus-0 and genus-1 regular maps, which Conder's list does not hold.
//!
//! Spherical maps are the finite triangle groups themselves (no extra relator). Torus maps
//! {4,4}_(b,c), {3,6}_(b,c), {6,3}_(b,c) are quotients of the Euclidean triangle group by a
//! translation lattice; the extra relator is the translation by (b,c), whose conjugates span the
//! lattice when it is invariant under reflections — the cases (b,0) and (b,b) taken here.

use super::{MapEntry, Source};
use crate::group::Word;

/// Largest n of the hosohedra {2,n} and dihedra {n,2}: doubled and chopped at its n faces (or
/// edges), hosohedron-n is a target surface of genus n − 1, so genus 101 needs n = 102.
pub const MAX_HOSOHEDRON: u32 = 102;
/// Largest b of the torus maps {4,4}_(b,0), (b,b) and the like: {4,4}_(10,0) chopped at its 100
/// faces and {3,6}_(10,0) at its 100 vertices are target surfaces of genus 101, and every torus
/// map with b = 11 has more than 100 of each corner type.
pub const MAX_TORUS_B: u32 = 10;

/// A translation word for one lattice step of the plane tiling of type {p,q} (checked
/// numerically: each is a pure translation by one step, in the named direction).
fn translation(p: u32, diagonal: bool) -> Word {
    let text = match (p, diagonal) {
        (4, false) => "abcb",      // to the next face centre of {4,4}
        (4, true) => "abacbc",     // R²S²: to the diagonal face centre of {4,4}
        (3, false) => "abcbcb",    // R·S⁻²: one edge of {3,6}
        (3, true) => "abcbacbcbc", // (1,1): three edges' length across {3,6}
        (6, false) => "ababcb",    // dual of (3, false)
        (6, true) => "ababacbabc", // dual of (3, true)
        _ => unreachable!("torus maps have p in {{3, 4, 6}}"),
    };
    Word::parse(text).expect("constant word")
}

fn entry(name: String, genus: u32, p: u32, q: u32, flags: u64, extra: Option<Word>) -> MapEntry {
    let mut relators = vec![
        Word::dihedral(0, 1, p as usize),
        Word::dihedral(1, 2, q as usize),
        Word::dihedral(2, 0, 2),
    ];
    relators.extend(extra);
    MapEntry {
        name,
        genus,
        p,
        q,
        rotation_order: flags / 2,
        listed_reflexible: true,
        listed_self_dual: false,
        relators,
        source: if genus == 0 {
            Source::Spherical
        } else {
            Source::Toroidal
        },
    }
}

/// Flags of a spherical map {p,q}: χ = 2 = |G|·(1/2p + 1/2q − 1/4).
fn spherical_flags(p: u32, q: u32) -> u64 {
    let (p, q) = (p as u64, q as u64);
    8 * p * q / (2 * p + 2 * q - p * q)
}

/// Every genus-0 and genus-1 map, with the flag count expected from its construction.
pub fn small_maps() -> Vec<MapEntry> {
    let mut maps = Vec::new();
    for (name, p, q) in [
        ("tetrahedron", 3, 3),
        ("octahedron", 3, 4),
        ("cube", 4, 3),
        ("icosahedron", 3, 5),
        ("dodecahedron", 5, 3),
    ] {
        maps.push(entry(
            name.to_string(),
            0,
            p,
            q,
            spherical_flags(p, q),
            None,
        ));
    }
    for n in 2..=MAX_HOSOHEDRON {
        maps.push(entry(
            format!("hosohedron-{n}"),
            0,
            2,
            n,
            4 * n as u64,
            None,
        ));
    }
    for n in 2..=MAX_HOSOHEDRON {
        maps.push(entry(format!("dihedron-{n}"), 0, n, 2, 4 * n as u64, None));
    }
    for (p, q) in [(4u32, 4u32), (3, 6), (6, 3)] {
        for b in 1..=MAX_TORUS_B {
            for diagonal in [false, true] {
                let c = if diagonal { b } else { 0 };
                let step = translation(p, diagonal);
                let (b64, c64) = (b as u64, c as u64);
                // Faces of {4,4}_(b,c): b² + c²; vertices of {3,6}_(b,c): b² + bc + c².
                let flags = if p == 4 {
                    8 * (b64 * b64 + c64 * c64)
                } else {
                    12 * (b64 * b64 + b64 * c64 + c64 * c64)
                };
                let name = format!("T{p}{q}-{b}-{c}");
                maps.push(entry(name, 1, p, q, flags, Some(step.pow(b as usize))));
            }
        }
    }
    for m in &mut maps {
        m.listed_self_dual = is_listed_self_dual(m);
    }
    maps
}

/// Self-dual by construction: the tetrahedron, {2,2}, and the {4,4} tori.
fn is_listed_self_dual(m: &MapEntry) -> bool {
    m.p == m.q
}

/// The conventional notation of a small map, e.g. {4,4}_(2,0).
pub fn notation(m: &MapEntry) -> String {
    if let Some(rest) = m.name.strip_prefix('T') {
        let parts: Vec<&str> = rest.split('-').collect();
        if parts.len() == 3 {
            return format!("{{{},{}}}_({},{})", m.p, m.q, parts[1], parts[2]);
        }
    }
    format!("{{{},{}}}", m.p, m.q)
}
