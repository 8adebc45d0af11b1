//! The catalogue: every map the program knows, by name, with its presentation over a, b, c.
//!
//! Names: Conder's `Rg.i` for the reflexible maps of genus 2–101, `Cg.i` for the chiral ones (the
//! i-th chiral entry of genus g in the list's order, as Conder numbers them; the list's own
//! triangle-group-quotient index stays in [`Source::Conder`]), and for genus 0 and 1
//! `tetrahedron`, `octahedron`, `cube`, `icosahedron`, `dodecahedron`, `hosohedron-n` {2,n},
//! `dihedron-n` {n,2} and `T<p><q>-<b>-<c>` for the torus map {p,q}_(b,c). A trailing prime
//! (`R3.1'`) asks for the dual, a trailing tilde (`C7.1~`) for the mirror image of a chiral map,
//! and both (`C7.1~'`) for the dual of the mirror image.

pub mod conder;
pub mod small;

use crate::group::{Gen, Word};
use serde::Serialize;
use std::sync::OnceLock;
use thiserror::Error;

/// Why the catalogue could not be read or a name not resolved.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum CatalogueError {
    /// A line of a list that does not parse.
    #[error("{file}:{line}: {message}")]
    Line {
        /// The list's file name, as given to the parser.
        file: String,
        /// Its 1-based line number.
        line: usize,
        /// What was wrong with it.
        message: String,
    },
    /// A name that no entry has.
    #[error("no map is named {name:?}{}", suggestion_text(.suggestions))]
    UnknownName {
        /// The name as given.
        name: String,
        /// The nearest names of the catalogue.
        suggestions: Vec<String>,
    },
    /// A mirror suffix `~` on a map that is its own mirror image.
    #[error(
        "{name:?} asks for a mirror image, but {base} is reflexible and so its own mirror image;          `~` is for chiral maps (Cg.i~)"
    )]
    MirrorOfReflexible {
        /// The name as given.
        name: String,
        /// The entry it named.
        base: String,
    },
}

/// The suffix of a name that asks for the dual.
pub const DUAL_SUFFIX: char = '\'';
/// The suffix of a name that asks for the mirror image of a chiral map.
pub const MIRROR_SUFFIX: char = '~';

fn suggestion_text(suggestions: &[String]) -> String {
    if suggestions.is_empty() {
        "; `regmap list` shows every name".to_string()
    } else {
        format!("; did you mean {}?", suggestions.join(", "))
    }
}

/// Where an entry comes from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Source {
    /// A line of Conder's list: its triangle-group-quotient index and relators as written there.
    Conder {
        /// The entry's index in the triangle-group-quotient list, as g.i (the `tgq` column).
        tgq: String,
        /// The relators in x, y, z as the list writes them.
        relators: String,
    },
    /// One of the genus-0 maps: the finite triangle group alone, no extra relator.
    Spherical,
    /// One of the torus maps {4,4}, {3,6}, {6,3} with (b, c), given by their translation relator.
    Toroidal,
}

/// One entry of the catalogue, as listed (the group is computed from it, not stored).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapEntry {
    /// The name: `Rg.i`, `Cg.i` for a chiral entry, or a small map's name such as `cube`.
    pub name: String,
    /// The genus of the surface.
    pub genus: u32,
    /// Sides of each face.
    pub p: u32,
    /// Faces at each vertex.
    pub q: u32,
    /// Listed order of the rotation group G⁺ (darts); a reflexible map has twice as many flags.
    pub rotation_order: u64,
    /// Whether the list calls the entry reflexible (chiral entries are not).
    pub listed_reflexible: bool,
    /// Conder's `n` flag (or p = q for the small maps): the list's claim, checked by the group.
    pub listed_self_dual: bool,
    /// Relators over the reflections a, b, c, the Coxeter relators (ab)^p, (bc)^q, (ca)² first.
    pub relators: Vec<Word>,
    /// Where the entry comes from: Conder's list or the small maps.
    pub source: Source,
}

/// A map as the user names it: an entry, its dual, and for a chiral entry its mirror image and
/// the mirror image's dual.
#[derive(Clone, Copy, Debug)]
pub struct MapRef<'a> {
    /// The catalogue entry.
    pub entry: &'a MapEntry,
    /// The dual map (faces and vertices swapped).
    pub dual: bool,
    /// The mirror image (orientation reversed): a different map only for a chiral entry.
    pub mirror: bool,
}

/// Swapping a and c turns a map into its dual.
pub const DUALITY: [Gen; 3] = [2, 1, 0];

impl<'a> MapRef<'a> {
    /// The name: the entry's, then `~` for the mirror image and `'` for the dual.
    pub fn name(&self) -> String {
        let mut name = self.entry.name.clone();
        if self.mirror {
            name.push(MIRROR_SUFFIX);
        }
        if self.dual {
            name.push(DUAL_SUFFIX);
        }
        name
    }

    /// The map with its hand turned: C7.1~ for C7.1 and back.
    pub fn mirror_image(&self) -> MapRef<'a> {
        MapRef {
            mirror: !self.mirror,
            ..*self
        }
    }

    /// Whether the entry is listed as chiral (its rotation group is the map's whole group).
    pub fn is_chiral(&self) -> bool {
        matches!(self.entry.source, Source::Conder { .. }) && !self.entry.listed_reflexible
    }

    /// Face size p and vertex degree q of this map (swapped for a dual).
    pub fn pq(&self) -> (u32, u32) {
        if self.dual {
            (self.entry.q, self.entry.p)
        } else {
            (self.entry.p, self.entry.q)
        }
    }

    /// The genus of the surface (a dual's is the same).
    pub fn genus(&self) -> u32 {
        self.entry.genus
    }

    /// The relators over a, b, c of this map (a ↔ c for a dual).
    pub fn relators(&self) -> Vec<Word> {
        if self.dual {
            self.entry
                .relators
                .iter()
                .map(|r| r.substitute(&DUALITY))
                .collect()
        } else {
            self.entry.relators.clone()
        }
    }
}

/// All entries: the small maps first, then Conder's list in its order.
pub struct Catalogue {
    /// Every entry: the small maps first, then Conder's list.
    pub entries: Vec<MapEntry>,
}

impl Catalogue {
    /// Parses the shipped list (once per process) and adds the small maps.
    pub fn shipped() -> &'static Catalogue {
        static CATALOGUE: OnceLock<Catalogue> = OnceLock::new();
        CATALOGUE.get_or_init(|| {
            let conder = conder::parse_list(conder::CONDER_TSV, "data/conder-2pq-genus2-101.tsv")
                .expect("the shipped list parses (checked by the tests)");
            let mut entries = small::small_maps();
            entries.extend(conder);
            Catalogue { entries }
        })
    }

    /// Conder's reflexible maps of genus `min..=max` in catalogue order, each followed by its
    /// dual unless self-dual.
    pub fn maps_with_duals(&self, min: u32, max: u32) -> Vec<MapRef<'_>> {
        let mut out = Vec::new();
        for entry in self.conder_reflexible() {
            if (min..=max).contains(&entry.genus) {
                out.push(MapRef {
                    entry,
                    dual: false,
                    mirror: false,
                });
                if !entry.listed_self_dual {
                    out.push(MapRef {
                        entry,
                        dual: true,
                        mirror: false,
                    });
                }
            }
        }
        out
    }

    /// Conder's chiral maps of genus `min..=max` in catalogue order, each followed by its dual
    /// unless listed self-dual; a mirror image is not listed (its model is the map's reflected).
    pub fn chiral_maps_with_duals(&self, min: u32, max: u32) -> Vec<MapRef<'_>> {
        let mut out = Vec::new();
        for entry in self.conder_chiral() {
            if !(min..=max).contains(&entry.genus) {
                continue;
            }
            for dual in [false, true] {
                if !dual || !entry.listed_self_dual {
                    out.push(MapRef {
                        entry,
                        dual,
                        mirror: false,
                    });
                }
            }
        }
        out
    }

    /// Looks a name up; a trailing `'` asks for the dual and a trailing `~` for the mirror image
    /// of a chiral map (`C7.1~'` and `C7.1'~` both name the mirror image's dual).
    pub fn find(&self, name: &str) -> Result<MapRef<'_>, CatalogueError> {
        let mut base = name.trim();
        let (mut dual, mut mirror) = (false, false);
        loop {
            if !dual && let Some(b) = base.strip_suffix(DUAL_SUFFIX) {
                (base, dual) = (b, true);
            } else if !mirror && let Some(b) = base.strip_suffix(MIRROR_SUFFIX) {
                (base, mirror) = (b, true);
            } else {
                break;
            }
        }
        let entry = self
            .entries
            .iter()
            .find(|e| e.name.eq_ignore_ascii_case(base))
            .ok_or_else(|| CatalogueError::UnknownName {
                name: name.to_string(),
                suggestions: self.nearest_names(base, 5),
            })?;
        let map = MapRef {
            entry,
            dual,
            mirror,
        };
        if mirror && !map.is_chiral() {
            return Err(CatalogueError::MirrorOfReflexible {
                name: name.to_string(),
                base: entry.name.clone(),
            });
        }
        Ok(map)
    }

    /// The names closest to a mistyped one (edit distance, then catalogue order).
    pub fn nearest_names(&self, name: &str, count: usize) -> Vec<String> {
        let wanted = name.to_ascii_lowercase();
        let mut scored: Vec<(usize, usize, &str)> = self
            .entries
            .iter()
            .enumerate()
            .map(|(i, e)| {
                (
                    edit_distance(&wanted, &e.name.to_ascii_lowercase()),
                    i,
                    e.name.as_str(),
                )
            })
            .collect();
        scored.sort();
        let best = scored.first().map_or(0, |s| s.0);
        scored
            .into_iter()
            .take_while(|s| s.0 <= best + 1 && s.0 <= wanted.len().max(2))
            .take(count)
            .map(|s| s.2.to_string())
            .collect()
    }

    /// The reflexible entries of Conder's list.
    pub fn conder_reflexible(&self) -> impl Iterator<Item = &MapEntry> {
        self.entries
            .iter()
            .filter(|e| matches!(e.source, Source::Conder { .. }) && e.listed_reflexible)
    }

    /// The chiral entries of Conder's list (one per mirror pair), in its order.
    pub fn conder_chiral(&self) -> impl Iterator<Item = &MapEntry> {
        self.entries
            .iter()
            .filter(|e| matches!(e.source, Source::Conder { .. }) && !e.listed_reflexible)
    }
}

/// Levenshtein distance.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_list_parses_with_the_expected_counts() {
        let cat = Catalogue::shipped();
        let conder: Vec<&MapEntry> = cat
            .entries
            .iter()
            .filter(|e| matches!(e.source, Source::Conder { .. }))
            .collect();
        assert_eq!(conder.len(), 3972);
        assert_eq!(cat.conder_reflexible().count(), 3378);
    }

    #[test]
    fn names_resolve_with_duals_and_suggestions() {
        let cat = Catalogue::shipped();
        let r = cat.find("R3.1'").unwrap();
        assert!(r.dual);
        assert_eq!(r.pq(), (7, 3));
        assert_eq!(cat.find("r3.1").unwrap().pq(), (3, 7));
        match cat.find("R3.100").unwrap_err() {
            CatalogueError::UnknownName { suggestions, .. } => {
                assert!(
                    suggestions.iter().any(|s| s.starts_with("R3.1")),
                    "{suggestions:?}"
                )
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn every_name_is_unique() {
        let cat = Catalogue::shipped();
        let mut names: Vec<String> = cat.entries.iter().map(|e| e.name.to_lowercase()).collect();
        names.sort();
        let before = names.len();
        names.dedup();
        assert_eq!(before, names.len());
    }
}
