//! The triangles of a map's (p, q, 2) tiling taken modulo the map, and the rotations of the map
//! acting on them (docs/design.md §15): what alignment and mapping need of a map, written once
//! for reflexible and chiral maps.
//!
//! A reflexible map's triangles are its flags, the elements of its flag group G, and a rotation
//! h ∈ G⁺ ⊂ G acts on them by left multiplication. A chiral map's triangles are
//! [`ChiralTriangles`], two per dart, and its rotation group G⁺ acts on them on the left,
//! h·(g, ε) = (hg, ε); no group element walks the tiling, so walks use the neighbour table and
//! products of rotations use G⁺. In both cases the rotation carrying one triangle onto another of
//! the same parity is unique, which is how a rotation of the plane is read as an element.

use crate::catalog::MapRef;
use crate::chiral::{ChiralError, ChiralMap, ChiralTriangles};
use crate::colouring::{FaceColouring, face_colourings};
use crate::group::{Element, EnumerationError, Gen, Group, Partition};
use crate::plane::Flags;
use crate::regular::RegularMap;
use crate::verify::ExpectedMap;
use thiserror::Error;

/// A map's triangles (flags) and the group of its rotations acting on them; cheap to copy.
#[derive(Clone, Copy)]
pub struct MapTiles<'a> {
    /// The group whose elements name the rotations: G (flags) or G⁺ (darts).
    group: &'a Group,
    /// A chiral map's triangles; None when the triangles are the elements of `group`.
    darts: Option<&'a ChiralTriangles>,
}

impl<'a> MapTiles<'a> {
    /// A reflexible map's flags: the elements of its flag group.
    pub fn flags(group: &'a Group) -> MapTiles<'a> {
        MapTiles { group, darts: None }
    }

    /// A chiral map's triangles, two per dart, with G⁺ acting on them.
    pub fn darts(map: &'a ChiralMap<'_>, triangles: &'a ChiralTriangles) -> MapTiles<'a> {
        MapTiles {
            group: &map.group,
            darts: Some(triangles),
        }
    }

    /// Whether the triangles are a chiral map's (darts), not a flag group's elements.
    pub fn is_chiral(&self) -> bool {
        self.darts.is_some()
    }

    /// The group in which rotations of the map are elements: G for flags, G⁺ for darts. A
    /// target's H_T is proved isomorphic to a subgroup of it.
    pub fn rotations(&self) -> &'a Group {
        self.group
    }

    /// Number of triangles.
    pub fn count(&self) -> usize {
        match self.darts {
            None => self.group.order(),
            Some(t) => t.flag_count(),
        }
    }

    /// The triangle across side s (a = 0, b = 1, c = 2) of a triangle.
    pub fn neighbour(&self, tile: Element, side: Gen) -> Element {
        match self.darts {
            None => self.group.right(tile, side),
            Some(t) => t.neighbour(tile, side),
        }
    }

    /// The triangle a walk across the sides in `word` reaches from `tile`.
    pub fn walk(&self, tile: Element, word: &[Gen]) -> Element {
        word.iter().fold(tile, |t, &s| self.neighbour(t, s))
    }

    /// h·t: the triangle the rotation h moves t onto.
    pub fn act(&self, h: Element, tile: Element) -> Element {
        match self.darts {
            None => self.group.mul(h, tile),
            Some(_) => {
                let dart = ChiralTriangles::dart(tile);
                2 * self.group.mul(h, dart) + tile % 2
            }
        }
    }

    /// The rotation h with h·from = to; `from` and `to` have the same parity (a rotation keeps
    /// it), as for the triangles a walk by an even word joins.
    pub fn carrying(&self, from: Element, to: Element) -> Element {
        match self.darts {
            None => self.group.mul(to, self.group.inverse(from)),
            Some(_) => {
                debug_assert_eq!(from % 2, to % 2, "a rotation keeps a triangle's parity");
                let (f, t) = (ChiralTriangles::dart(from), ChiralTriangles::dart(to));
                self.group.mul(t, self.group.inverse(f))
            }
        }
    }

    /// The cells the sides `sides` go around, as a class per triangle: faces for a and b, map
    /// vertices for b and c, edges for c and a.
    pub fn cells(&self, sides: &[Gen]) -> Partition {
        match self.darts {
            None => self.group.generator_cosets(sides),
            Some(t) => {
                let perms: Vec<Vec<Element>> = sides
                    .iter()
                    .map(|&s| {
                        (0..t.flag_count() as Element)
                            .map(|x| t.neighbour(x, s))
                            .collect()
                    })
                    .collect();
                Partition::orbits(t.flag_count(), &perms)
            }
        }
    }
}

/// A map's groups as alignment and mapping need them, owned: the flag group of a reflexible map,
/// or a chiral map's rotation group on darts with its triangles. [`MapTiles`] borrows from it.
pub enum MapGroups<'a> {
    /// A reflexible map: its flags are its flag group's elements.
    Flags(RegularMap<'a>),
    /// A chiral map: G⁺ on darts, two triangles per dart.
    Darts(ChiralMap<'a>, ChiralTriangles),
}

/// Why a map's groups could not be built.
#[derive(Debug, Error)]
pub enum MapGroupsError {
    /// The flag group of a reflexible map.
    #[error(transparent)]
    Enumeration(#[from] EnumerationError),
    /// The rotation group of a chiral map.
    #[error(transparent)]
    Chiral(#[from] ChiralError),
}

impl<'a> MapGroups<'a> {
    /// The groups of a catalogue map: on darts when it is chiral, on flags otherwise.
    pub fn build(map: MapRef<'a>) -> Result<MapGroups<'a>, MapGroupsError> {
        Ok(if map.is_chiral() {
            let chiral = ChiralMap::build(map)?;
            let triangles = ChiralTriangles::of(&chiral);
            MapGroups::Darts(chiral, triangles)
        } else {
            MapGroups::Flags(RegularMap::build(map)?)
        })
    }

    /// The map's triangles and rotations.
    pub fn tiles(&self) -> MapTiles<'_> {
        match self {
            MapGroups::Flags(r) => MapTiles::flags(&r.group),
            MapGroups::Darts(c, t) => MapTiles::darts(c, t),
        }
    }

    /// What the map's file must prove it is.
    pub fn expected(&self) -> Result<ExpectedMap, ChiralError> {
        match self {
            MapGroups::Flags(r) => Ok(ExpectedMap::of(r)),
            MapGroups::Darts(c, _) => ExpectedMap::of_chiral(c),
        }
    }

    /// The map's triangles as a plane model draws them: its flags, or two triangles per dart
    /// with the neighbours of the (p, q, 2) tiling (docs/design.md §15).
    pub fn plane_triangles(&self) -> &dyn Flags {
        match self {
            MapGroups::Flags(r) => &r.group,
            MapGroups::Darts(_, t) => t,
        }
    }

    /// The map's face colourings by cosets, fewest colours first, one colour per triangle of
    /// [`MapGroups::plane_triangles`]: pictures and prints colour a map by the first.
    pub fn face_colourings(&self) -> Vec<FaceColouring> {
        match self {
            MapGroups::Flags(r) => face_colourings(&r.group),
            MapGroups::Darts(c, _) => c.face_colourings(),
        }
    }

    /// The number of the map's faces.
    pub fn faces(&self) -> usize {
        let tiles = self.tiles();
        tiles.count() / (2 * self.map().pq().0 as usize)
    }

    /// The map these are the groups of.
    pub fn map(&self) -> MapRef<'a> {
        match self {
            MapGroups::Flags(r) => r.map,
            MapGroups::Darts(c, _) => c.map,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::group::Word;

    /// Left action by G⁺ commutes with every walk, and `carrying` inverts `act`: the two facts the
    /// alignment's reading of rotations as elements rests on.
    #[test]
    fn rotations_act_on_a_chiral_maps_triangles_as_symmetries_of_the_tiling() {
        let cat = Catalogue::shipped();
        for name in ["C7.1", "C7.1~", "C8.1'"] {
            let map = ChiralMap::build(cat.find(name).unwrap()).unwrap();
            let triangles = ChiralTriangles::of(&map);
            let tiles = MapTiles::darts(&map, &triangles);
            let n = tiles.count() as Element;
            assert_eq!(n as usize, 2 * map.darts());
            let word = Word(vec![0, 1, 2, 1, 0, 2, 2, 1]);
            for h in (0..map.darts() as Element).step_by(5) {
                for t in (0..n).step_by(7) {
                    let moved = tiles.act(h, t);
                    assert_eq!(moved % 2, t % 2, "{name}");
                    assert_eq!(tiles.carrying(t, moved), h, "{name}");
                    assert_eq!(
                        tiles.walk(moved, &word.0),
                        tiles.act(h, tiles.walk(t, &word.0)),
                        "{name}"
                    );
                }
            }
            let faces = tiles.cells(&[0, 1]);
            assert_eq!(
                faces.classes,
                map.darts() / map.map.pq().0 as usize,
                "{name}"
            );
        }
    }
}
