//! Chiral maps (docs/design.md §15): Conder's chiral entries as their rotation groups
//! G⁺ = ⟨x, y⟩, enumerated on the darts (arcs) of the map, not on flags.
//!
//! A chiral map has no reflection among its symmetries, so the reflections a, b, c of the
//! reflexible path (§2) do not exist in its group: adding them collapses the group. Its darts are
//! the elements of G⁺, with x reversing a dart (order 2), y turning it about its face (order p)
//! and z = (xy)⁻¹ about its vertex (order q), so
//!
//!   V = |G⁺|/q, E = |G⁺|/2, F = |G⁺|/p,
//!
//! the same counts as |G|/2q, |G|/4, |G|/2p for a reflexible map with |G| = 2|G⁺|. The map is
//! reflexible exactly when x ↦ x, y ↦ y⁻¹ (conjugation by the reflection a) extends to an
//! automorphism of G⁺; [`ChiralMap::has_orientation_reversing_automorphism`] tries to build it on
//! the Cayley graph. The code path also runs on reflexible entries (their G⁺ from the same
//! relators), which is how the tests check these conventions against the flag groups.

use crate::catalog::conder::parse_relator;
use crate::catalog::{MapRef, Source};
use crate::colouring::{FaceColouring, coset_colourings};
use crate::group::isomorphism::extend;
use crate::group::{
    Element, EnumerationError, EnumerationLimits, Fingerprint, Gen, Group, Partition, Word,
    enumerate_with_inverses,
};
use crate::plane::Flags;
use crate::regular::MapFacts;
use thiserror::Error;

/// Column of x, the half-turn about an edge midpoint.
pub const X: Gen = 0;
/// Column of y, the rotation about a face centre (order p).
pub const Y: Gen = 1;
/// Column of y⁻¹.
pub const Y_INV: Gen = 2;
/// The inverse of each column: x is an involution, y and y⁻¹ are each other's.
pub const INVERSES: [Gen; 3] = [X, Y_INV, Y];
/// z = (xy)⁻¹ = y⁻¹x over the columns: the rotation about a vertex (order q).
pub const Z: [Gen; 2] = [Y_INV, X];
/// z⁻¹ = xy.
pub const Z_INV: [Gen; 2] = [X, Y];
/// Letters to print words over the columns.
pub const COLUMN_LETTERS: [&str; 3] = ["x", "y", "Y"];

/// Why a chiral entry's rotation group could not be built as listed.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum ChiralError {
    /// The entry carries no relators in x, y, z (it is not from Conder's list).
    #[error("{name} has no presentation in x, y, z: only Conder's entries have one")]
    NoPresentation {
        /// The map's name.
        name: String,
    },
    /// A relator in x, y, z that does not parse.
    #[error("{name}: relator {relator:?}: {message}")]
    Relator {
        /// The map's name.
        name: String,
        /// The relator as written.
        relator: String,
        /// What was wrong with it.
        message: String,
    },
    /// The coset enumeration failed.
    #[error("{name}: {source}")]
    Enumeration {
        /// The map's name.
        name: String,
        /// The enumerator's error.
        source: EnumerationError,
    },
    /// The relators define a group of another order than the list gives.
    #[error(
        "{name} (tgq {tgq}): its relators define a rotation group of order {found}, but the list \
         gives {listed}"
    )]
    Order {
        /// The map's name.
        name: String,
        /// The entry's index in the triangle-group-quotient list.
        tgq: String,
        /// |G⁺| as listed.
        listed: u64,
        /// |G⁺| as enumerated.
        found: usize,
    },
    /// y or z has another order than the listed type {p,q} says.
    #[error(
        "{name}: the face rotation y has order {face} and the vertex rotation z order {vertex}, \
         but the type is {{{p},{q}}}"
    )]
    Type {
        /// The map's name.
        name: String,
        /// Listed p.
        p: u32,
        /// Listed q.
        q: u32,
        /// Order of y in the group.
        face: u32,
        /// Order of z in the group.
        vertex: u32,
    },
}

/// A letter of a word in Conder's x, y, z with its exponent sign (as `parse_relator` gives it).
type Syllable = (char, bool);

/// The images of x, y, z under a change of distinguished generators, as words in x, y, z.
fn variant_images(map: MapRef<'_>) -> [Vec<Syllable>; 3] {
    let (x, y, z) = (('x', true), ('y', true), ('z', true));
    let inv = |(c, s): Syllable| (c, !s);
    // The dual swaps a and c: y = ab ↦ cb = z⁻¹, z = bc ↦ ba = y⁻¹, x = ca ↦ ac = x.
    let mut images = if map.dual {
        [vec![x], vec![inv(z)], vec![inv(y)]]
    } else {
        [vec![x], vec![y], vec![z]]
    };
    if map.mirror {
        // The mirror image is conjugation by b: y ↦ y⁻¹, z ↦ z⁻¹, x = ca ↦ bcab = zy; applied
        // to the (possibly dual) images, letter by letter.
        let mirror = |w: &Vec<Syllable>| -> Vec<Syllable> {
            w.iter()
                .flat_map(|&(c, s)| {
                    let image: Vec<Syllable> = match c {
                        'x' => vec![z, y],
                        'y' => vec![inv(y)],
                        _ => vec![inv(z)],
                    };
                    if s {
                        image
                    } else {
                        image.into_iter().rev().map(inv).collect()
                    }
                })
                .collect()
        };
        images = [mirror(&images[0]), mirror(&images[1]), mirror(&images[2])];
    }
    images
}

/// A word in x, y, z over the columns x, y, y⁻¹ (z = y⁻¹x, z⁻¹ = xy).
fn columns(word: &[Syllable]) -> Vec<Gen> {
    word.iter()
        .flat_map(|&(c, positive)| match (c, positive) {
            ('x', _) => vec![X],
            ('y', true) => vec![Y],
            ('y', false) => vec![Y_INV],
            (_, true) => Z.to_vec(),
            (_, false) => Z_INV.to_vec(),
        })
        .collect()
}

/// The relators of G⁺ over the columns x, y, y⁻¹: x², y^p, z^q and the entry's own, for the map,
/// its dual or its mirror image as `map` asks.
pub fn rotation_relators(map: MapRef<'_>) -> Result<Vec<Word>, ChiralError> {
    let Source::Conder { relators, .. } = &map.entry.source else {
        return Err(ChiralError::NoPresentation { name: map.name() });
    };
    let (p, q) = (map.entry.p as usize, map.entry.q as usize);
    // The type relators of the listed entry; the substitution below turns them with the rest.
    let mut xyz: Vec<Vec<Syllable>> = vec![
        vec![('x', true); 2],
        vec![('y', true); p],
        vec![('z', true); q],
    ];
    for text in relators.split(',') {
        let text = text.trim();
        xyz.push(parse_relator(text).map_err(|message| ChiralError::Relator {
            name: map.name(),
            relator: text.to_string(),
            message,
        })?);
    }
    let images = variant_images(map);
    let letter = |c: char| match c {
        'x' => 0,
        'y' => 1,
        _ => 2,
    };
    let mut out: Vec<Word> = Vec::new();
    for w in xyz {
        let substituted: Vec<Syllable> = w
            .iter()
            .flat_map(|&(c, s)| {
                let image = images[letter(c)].clone();
                if s {
                    image
                } else {
                    image.into_iter().rev().map(|(c, s)| (c, !s)).collect()
                }
            })
            .collect();
        let word = Word(crate::group::enumerate::cyclically_reduce(
            &columns(&substituted),
            &INVERSES,
        ));
        if !word.is_empty() && !out.contains(&word) {
            out.push(word);
        }
    }
    Ok(out)
}

/// Prints a word over the columns x, y, y⁻¹ (y⁻¹ as Y).
pub fn column_word(word: &Word) -> String {
    if word.is_empty() {
        return "1".to_string();
    }
    word.0.iter().map(|&g| COLUMN_LETTERS[g as usize]).collect()
}

/// A map with the permutation group G⁺ on its darts (generator columns x, y, y⁻¹).
pub struct ChiralMap<'a> {
    /// The map as named.
    pub map: MapRef<'a>,
    /// G⁺ acting regularly on the darts: dart g·x is g reversed, g·y the next dart about g's face.
    pub group: Group,
}

impl<'a> ChiralMap<'a> {
    /// Enumerates G⁺ from the entry's relators and checks it against the listed order and type.
    pub fn build(map: MapRef<'a>) -> Result<ChiralMap<'a>, ChiralError> {
        let relators = rotation_relators(map)?;
        let table = enumerate_with_inverses(&INVERSES, &relators, EnumerationLimits::default())
            .map_err(|source| ChiralError::Enumeration {
                name: map.name(),
                source,
            })?;
        let group = Group::from_table_with_inverses(table, INVERSES.to_vec());
        let chiral = ChiralMap { map, group };
        if chiral.group.order() as u64 != map.entry.rotation_order {
            let tgq = match &map.entry.source {
                Source::Conder { tgq, .. } => tgq.clone(),
                _ => String::new(),
            };
            return Err(ChiralError::Order {
                name: map.name(),
                tgq,
                listed: map.entry.rotation_order,
                found: chiral.group.order(),
            });
        }
        let (p, q) = map.pq();
        let (face, vertex) = (
            chiral.group.element_order(chiral.y()),
            chiral.group.element_order(chiral.z()),
        );
        if (face, vertex) != (p, q) || chiral.x() == crate::group::IDENTITY {
            return Err(ChiralError::Type {
                name: map.name(),
                p,
                q,
                face,
                vertex,
            });
        }
        Ok(chiral)
    }

    /// The element x (reverses a dart).
    pub fn x(&self) -> Element {
        self.group.generator(X)
    }

    /// The element y (the next dart about the face).
    pub fn y(&self) -> Element {
        self.group.generator(Y)
    }

    /// The element z = y⁻¹x (the next dart about the vertex).
    pub fn z(&self) -> Element {
        self.group.eval(&Word(Z.to_vec()))
    }

    /// Number of darts, |G⁺| = 2E.
    pub fn darts(&self) -> usize {
        self.group.order()
    }

    /// Faces, vertices and edges: the left cosets g⟨y⟩, g⟨z⟩, g⟨x⟩, as a class per dart.
    pub fn cells(&self) -> [Partition; 3] {
        let right_z = self.group.right_permutation(self.z());
        [
            self.group.generator_cosets(&[Y]),
            Partition::orbits(self.darts(), &[right_z]),
            self.group.generator_cosets(&[X]),
        ]
    }

    /// Petrie length: the Petrie walk's step is abc, and (abc)² = ab·ca·bc = yxz lies in G⁺. An
    /// orientable map's Petrie length is even (abc is odd), so it is twice the order of yxz.
    pub fn petrie_length(&self) -> u32 {
        let yxz = self.group.eval(&Word(vec![Y, X, Y_INV, X]));
        2 * self.group.element_order(yxz)
    }

    /// Whether x ↦ x, y ↦ y⁻¹ extends to an automorphism of G⁺ (built on the Cayley graph): then
    /// the map is reflexible, and a listed chiral entry is not chiral.
    pub fn has_orientation_reversing_automorphism(&self) -> bool {
        let (x, y) = (self.x(), self.y());
        extend(
            &self.group,
            &[x, y],
            &self.group,
            &[x, self.group.inverse(y)],
        )
        .is_ok()
    }

    /// Whether the dual is this map itself: x ↦ x, y ↦ z⁻¹ extends to an automorphism.
    pub fn is_self_dual(&self) -> bool {
        let (x, y) = (self.x(), self.y());
        let (p, q) = self.map.pq();
        p == q
            && extend(
                &self.group,
                &[x, y],
                &self.group,
                &[x, self.group.inverse(self.z())],
            )
            .is_ok()
    }

    /// Whether the dual is this map's mirror image: x ↦ x, y ↦ z extends to an automorphism.
    pub fn dual_is_mirror(&self) -> bool {
        let (x, y) = (self.x(), self.y());
        let (p, q) = self.map.pq();
        p == q && extend(&self.group, &[x, y], &self.group, &[x, self.z()]).is_ok()
    }

    /// The facts, in the same form as a reflexible map's ([`crate::regular::RegularMap::facts`]).
    pub fn facts(&self) -> MapFacts {
        let (p, q) = self.map.pq();
        let [faces, vertices, edges] = self.cells().map(|c| c.classes);
        let chi = vertices as i64 - edges as i64 + faces as i64;
        let reflexible = self.has_orientation_reversing_automorphism();
        let self_dual = self.is_self_dual();
        MapFacts {
            name: self.map.name(),
            genus: (2 - chi) / 2,
            p,
            q,
            flags: 2 * self.darts(),
            darts: self.darts(),
            vertices,
            edges,
            faces,
            petrie: self.petrie_length(),
            reflexible,
            self_dual,
            // A reflexible map is its own mirror image.
            dual_is_mirror: if reflexible {
                self_dual
            } else {
                self.dual_is_mirror()
            },
        }
    }

    /// The fingerprint of G⁺ (the whole group here).
    pub fn fingerprint(&self) -> Fingerprint {
        Fingerprint::of(&self.group, &self.group.whole())
    }
}

/// The triangles of a chiral map's barycentric subdivision, the flags a plane model draws: two per
/// dart. Triangle 2g is the base triangle moved by g ∈ G⁺, and 2g + 1 its mirror image across
/// side b (the same face and vertex). With ab = y, bc = z, ca = x:
///
///   (g,0)·a = (gy,1), (g,0)·b = (g,1), (g,0)·c = (gz⁻¹,1),
///   (g,1)·a = (gy⁻¹,0), (g,1)·b = (g,0), (g,1)·c = (gz,0),
///
/// so G⁺ acts on the left with two orbits (the parities), and nothing swaps them.
pub struct ChiralTriangles {
    /// The neighbours of each triangle across a, b, c.
    neighbours: Vec<[Element; 3]>,
}

impl ChiralTriangles {
    /// The triangles of a chiral map.
    pub fn of(map: &ChiralMap<'_>) -> ChiralTriangles {
        let g = &map.group;
        let n = g.order() as Element;
        let z = map.z();
        let right_z = g.right_permutation(z);
        let right_z_inv = g.right_permutation(g.inverse(z));
        let mut neighbours = Vec::with_capacity(2 * n as usize);
        for d in 0..n {
            let i = d as usize;
            neighbours.push([2 * g.right(d, Y) + 1, 2 * d + 1, 2 * right_z_inv[i] + 1]);
            neighbours.push([2 * g.right(d, Y_INV), 2 * d, 2 * right_z[i]]);
        }
        ChiralTriangles { neighbours }
    }

    /// The dart a triangle belongs to.
    pub fn dart(triangle: Element) -> Element {
        triangle / 2
    }
}

impl Flags for ChiralTriangles {
    fn flag_count(&self) -> usize {
        self.neighbours.len()
    }

    fn neighbour(&self, flag: Element, side: Gen) -> Element {
        self.neighbours[flag as usize][side as usize]
    }

    fn parity(&self, flag: Element) -> u32 {
        flag % 2
    }
}

impl ChiralMap<'_> {
    /// Face colourings by cosets gK of subgroups K ⊇ ⟨y⟩ of G⁺, fewest colours first, with a
    /// colour for each triangle of [`ChiralTriangles`] (its dart's face colour). Faces across an
    /// edge (darts g and gx) differ exactly when x ∉ K, which holds for every proper K.
    pub fn face_colourings(&self) -> Vec<FaceColouring> {
        let faces = self.group.generator_cosets(&[Y]);
        coset_colourings(&self.group, &[self.y()], &faces)
            .into_iter()
            .map(|mut c| {
                c.colour_of_flag = (0..2 * self.darts())
                    .map(|t| c.colour_of_flag[t / 2])
                    .collect();
                c
            })
            .collect()
    }
}

impl ChiralMap<'_> {
    /// The rotations about points of the map: every power of y, z and x, closed under
    /// conjugation by x and y. A subgroup with a genus-0 quotient is generated by such elements
    /// (as for a flag group, [`crate::surface::Surface::rotations_about_points`]).
    pub fn rotations_about_points(&self) -> Vec<Element> {
        let g = &self.group;
        let mut member = vec![false; g.order()];
        let mut pool = Vec::new();
        for r in [self.y(), self.z(), self.x()] {
            let mut power = r;
            while power != crate::group::IDENTITY {
                if !member[power as usize] {
                    member[power as usize] = true;
                    pool.push(power);
                }
                power = g.mul(power, r);
            }
        }
        let conjugators = [self.x(), self.y()];
        let mut head = 0;
        while head < pool.len() {
            let e = pool[head];
            head += 1;
            for &c in &conjugators {
                let image = g.conjugate(e, c);
                if !member[image as usize] {
                    member[image as usize] = true;
                    pool.push(image);
                }
            }
        }
        pool.sort_unstable();
        pool
    }

    /// The signature of H ≤ G⁺ acting on the map: its orbits on faces, vertices and edges (the
    /// left cosets g⟨y⟩, g⟨z⟩, g⟨x⟩; an orbit of |H|/m of them is a cone point of order m), and
    /// the quotient's genus from its own Euler characteristic in the barycentric subdivision,
    /// whose 2|G⁺| triangles and 3|G⁺| sides H permutes freely. Cone points are labelled M, N, O
    /// and carry a dart of theirs, as a flag group's carry a flag.
    pub fn signature(&self, h: &crate::group::Subgroup) -> crate::factor::Signature {
        let g = &self.group;
        let lefts: Vec<Vec<Element>> = h
            .generators
            .iter()
            .map(|&e| g.left_permutation(e))
            .collect();
        let mut point_orbits = 0usize;
        let mut cone_points = Vec::new();
        for (corner, (points, label)) in self.cells().iter().zip(["M", "N", "O"]).enumerate() {
            // H acts on the cells through any dart of each: h·(g⟨r⟩) = (hg)⟨r⟩.
            let mut dart_of = vec![u32::MAX; points.classes];
            for (dart, &cell) in points.class_of.iter().enumerate() {
                if dart_of[cell as usize] == u32::MAX {
                    dart_of[cell as usize] = dart as u32;
                }
            }
            let orbits = crate::factor::point_orbits_of(points, &lefts);
            point_orbits += orbits.classes;
            let mut first = vec![u32::MAX; orbits.classes];
            for (cell, &orbit) in orbits.class_of.iter().enumerate() {
                if first[orbit as usize] == u32::MAX {
                    first[orbit as usize] = dart_of[cell];
                }
            }
            for (orbit, &size) in orbits.sizes().iter().enumerate() {
                let m = h.order() / size;
                if m > 1 {
                    cone_points.push(crate::factor::ConePoint {
                        corner,
                        label: label.to_string(),
                        order: m as u32,
                        tile: first[orbit],
                    });
                }
            }
        }
        let n = self.darts();
        let quotient_chi =
            point_orbits as i64 - (3 * n / h.order()) as i64 + (2 * n / h.order()) as i64;
        let mut orders: Vec<u32> = cone_points.iter().map(|c| c.order).collect();
        orders.sort_unstable();
        crate::factor::Signature {
            genus: (2 - quotient_chi) / 2,
            orders,
            cone_points,
        }
    }
}

impl MapFacts {
    /// The facts of any catalogue map: from the flag group for a reflexible one, from the
    /// rotation group on darts for a chiral one.
    pub fn of(map: MapRef<'_>) -> Result<MapFacts, ChiralError> {
        if map.is_chiral() {
            return Ok(ChiralMap::build(map)?.facts());
        }
        crate::regular::RegularMap::build(map)
            .map(|r| r.facts())
            .map_err(|source| ChiralError::Enumeration {
                name: map.name(),
                source,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::regular::RegularMap;

    fn chiral(name: &str) -> ChiralMap<'static> {
        ChiralMap::build(Catalogue::shipped().find(name).unwrap()).unwrap()
    }

    #[test]
    fn the_first_chiral_map_of_genus_7_has_its_listed_counts() {
        let c = chiral("C7.1");
        let f = c.facts();
        assert_eq!((f.p, f.q, f.genus), (6, 9, 7));
        assert_eq!((f.darts, f.vertices, f.edges, f.faces), (54, 6, 27, 9));
        assert!(!f.reflexible);
    }

    #[test]
    fn reflexible_maps_through_the_rotation_path_agree_with_their_flag_groups() {
        let cat = Catalogue::shipped();
        for entry in cat.conder_reflexible().filter(|e| e.genus <= 6) {
            for dual in [false, true] {
                let map = MapRef {
                    entry,
                    dual,
                    mirror: false,
                };
                let rotations = ChiralMap::build(map).unwrap().facts();
                let flags = RegularMap::build(map).unwrap().facts();
                assert_eq!(rotations, flags, "{}", map.name());
            }
        }
    }

    #[test]
    fn the_mirror_image_and_the_dual_keep_the_group_and_swap_what_they_should() {
        let cat = Catalogue::shipped();
        let entry = cat.find("C7.1").unwrap().entry;
        let variants = [(false, false), (true, false), (false, true), (true, true)];
        let facts: Vec<MapFacts> = variants
            .iter()
            .map(|&(dual, mirror)| {
                ChiralMap::build(MapRef {
                    entry,
                    dual,
                    mirror,
                })
                .unwrap()
                .facts()
            })
            .collect();
        for (f, &(dual, _)) in facts.iter().zip(&variants) {
            assert_eq!(f.darts, 54);
            assert_eq!(f.genus, 7);
            let expected = if dual { (9, 6, 6, 9) } else { (6, 9, 9, 6) };
            assert_eq!((f.p, f.q, f.faces, f.vertices), expected, "{}", f.name);
            assert!(!f.reflexible);
        }
        // The mirror image is a different presentation of an isomorphic group whose identity
        // map on (x, y) is no isomorphism of maps: C7.1's (x, y) ↦ C7.1~'s (x, y) must fail.
        let map = ChiralMap::build(cat.find("C7.1").unwrap()).unwrap();
        let mirror = ChiralMap::build(cat.find("C7.1~").unwrap()).unwrap();
        let (x, y) = (map.x(), map.y());
        assert!(
            extend(
                &map.group,
                &[x, y],
                &mirror.group,
                &[mirror.x(), mirror.y()]
            )
            .is_err()
        );
        // …while x ↦ z̄ȳ, y ↦ ȳ⁻¹ (the substitution that made the mirror's relators) is one.
        let g = &mirror.group;
        let images = [g.mul(mirror.z(), mirror.y()), g.inverse(mirror.y())];
        assert!(extend(&map.group, &[x, y], g, &images).is_ok());
    }

    #[test]
    fn a_corrupted_entry_is_named_in_a_typed_error() {
        let cat = Catalogue::shipped();
        let mut entry = cat.find("C7.1").unwrap().entry.clone();
        // A listed order the relators do not give is an order error naming the entry and both
        // orders.
        entry.rotation_order = 108;
        let map = MapRef {
            entry: &entry,
            dual: false,
            mirror: false,
        };
        match ChiralMap::build(map) {
            Err(e @ ChiralError::Order { .. }) => {
                let text = e.to_string();
                assert!(
                    text.contains("C7.1") && text.contains("108") && text.contains("54"),
                    "{text}"
                );
            }
            other => panic!("expected an order error, got {:?}", other.err()),
        }
        let mut entry = cat.find("C7.1").unwrap().entry.clone();
        entry.source = Source::Conder {
            tgq: "7.6".to_string(),
            relators: "x^2, x * y * z, y^6, y * z^-1 * y^2 * x * w".to_string(),
        };
        let map = MapRef {
            entry: &entry,
            dual: false,
            mirror: false,
        };
        assert!(matches!(
            ChiralMap::build(map),
            Err(ChiralError::Relator { .. })
        ));
        // A relator that collapses the group: y = 1.
        let mut entry = cat.find("C7.1").unwrap().entry.clone();
        entry.source = Source::Conder {
            tgq: "7.6".to_string(),
            relators: "x^2, x * y * z, y".to_string(),
        };
        let map = MapRef {
            entry: &entry,
            dual: false,
            mirror: false,
        };
        match ChiralMap::build(map) {
            Err(ChiralError::Order { found, .. }) => assert!(found < 54),
            other => panic!("expected an order error, got {:?}", other.err()),
        }
    }
}
