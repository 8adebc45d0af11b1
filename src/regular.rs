//! A catalogue map with its flag group, and the facts read off the group: V, E, F, genus, Petrie
//! length, reflexibility, self-duality and the fingerprint of the rotation group.

use crate::catalog::{DUALITY, MapRef};
use crate::group::{EnumerationError, EnumerationLimits, Fingerprint, Group, Subgroup, Word};
use serde::Serialize;

/// The reflection a, in side OM of the fundamental triangle.
pub const A: u8 = 0;
/// The reflection b, in side MN.
pub const B: u8 = 1;
/// The reflection c, in side NO, which lies along a map edge.
pub const C: u8 = 2;

/// A map together with the permutation group on its flags.
pub struct RegularMap<'a> {
    /// The catalogue entry (or its dual) the map was built from.
    pub map: MapRef<'a>,
    /// The flag group G = <a, b, c>, acting regularly on the flags.
    pub group: Group,
}

/// What the group says about a map.
#[derive(Clone, Debug, Serialize, PartialEq, Eq)]
pub struct MapFacts {
    /// The map's name as the catalogue spells it (`'` for a dual).
    pub name: String,
    /// The genus, from V − E + F = 2 − 2g.
    pub genus: i64,
    /// Sides of each face.
    pub p: u32,
    /// Faces at each vertex.
    pub q: u32,
    /// Number of flags, 4E: the order of the full group <a, b, c> of a reflexible map; twice the
    /// rotation group's order for a chiral one.
    pub flags: usize,
    /// Number of darts (arcs), 2E: the order of the rotation group G⁺.
    pub darts: usize,
    /// Vertices: V = |G⁺|/q (the cosets of <b, c> among the flags).
    pub vertices: usize,
    /// Edges: E = |G⁺|/2 (the cosets of <c, a> among the flags).
    pub edges: usize,
    /// Faces: F = |G⁺|/p (the cosets of <a, b> among the flags).
    pub faces: usize,
    /// Order of abc.
    pub petrie: u32,
    /// The full group has twice the listed order of the rotation group.
    pub reflexible: bool,
    /// a ↔ c extends to an automorphism of the group (p = q needed); for a chiral map, the dual is
    /// the map itself.
    pub self_dual: bool,
    /// The dual is the map's mirror image (for a reflexible map, its own mirror image: the same
    /// as `self_dual`). A chiral map whose dual is its mirror image is counted once with it.
    pub dual_is_mirror: bool,
}

impl<'a> RegularMap<'a> {
    /// Enumerates the flag group of a map.
    pub fn build(map: MapRef<'a>) -> Result<RegularMap<'a>, EnumerationError> {
        let group = Group::from_presentation(3, &map.relators(), EnumerationLimits::default())?;
        Ok(RegularMap { map, group })
    }

    /// The rotation group G⁺ = <ab, bc>.
    pub fn rotation_group(&self) -> Subgroup {
        self.group
            .subgroup_of_words(&[Word(vec![A, B]), Word(vec![B, C])])
    }

    /// Whether the map is reflexible: the group has twice the catalogue's rotation order.
    pub fn is_reflexible(&self) -> bool {
        self.group.order() as u64 == 2 * self.map.entry.rotation_order
    }

    /// Self-dual when the duality a ↔ c maps every relator to the identity (then it defines an
    /// automorphism, as the group is finite and the map is onto).
    pub fn is_self_dual(&self) -> bool {
        let (p, q) = self.map.pq();
        p == q
            && self
                .map
                .relators()
                .iter()
                .all(|r| self.group.eval(&r.substitute(&DUALITY)) == 0)
    }

    /// The Petrie length: the order of abc.
    pub fn petrie_length(&self) -> u32 {
        self.group
            .element_order(self.group.eval(&Word(vec![A, B, C])))
    }

    /// Counts, genus, Petrie length, reflexibility and self-duality, from the group.
    pub fn facts(&self) -> MapFacts {
        let (p, q) = self.map.pq();
        let vertices = self.group.generator_cosets(&[B, C]).classes;
        let edges = self.group.generator_cosets(&[C, A]).classes;
        let faces = self.group.generator_cosets(&[A, B]).classes;
        let chi = vertices as i64 - edges as i64 + faces as i64;
        let self_dual = self.is_self_dual();
        MapFacts {
            name: self.map.name(),
            genus: (2 - chi) / 2,
            p,
            q,
            flags: self.group.order(),
            darts: self.group.order() / 2,
            vertices,
            edges,
            faces,
            petrie: self.petrie_length(),
            reflexible: self.is_reflexible(),
            self_dual,
            dual_is_mirror: self_dual,
        }
    }

    /// The fingerprint of the rotation group G⁺.
    pub fn fingerprint(&self) -> Fingerprint {
        Fingerprint::of(&self.group, &self.rotation_group())
    }
}
