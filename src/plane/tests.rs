//! Properties of plane models over many maps: areas, pairings, no overlaps, point location; for
//! reflexible maps (flag groups) and chiral maps (triangles of the rotation group on darts).

use super::*;
use crate::catalog::{Catalogue, MapRef, Source};
use crate::chiral::{ChiralMap, ChiralTriangles};
use crate::geometry::locate;
use crate::regular::{MapFacts, RegularMap};
use std::f64::consts::PI;

/// A small deterministic generator (xorshift64*), so samples are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The four maps of a chiral entry: itself, its mirror image, and their duals.
fn chiral_variants(entry: &'static crate::catalog::MapEntry) -> [MapRef<'static>; 4] {
    [(false, false), (false, true), (true, false), (true, true)].map(|(dual, mirror)| MapRef {
        entry,
        dual,
        mirror,
    })
}

/// The genus-0 and genus-1 maps, every reflexible map of genus ≤ 10 with its dual, every chiral
/// map of genus ≤ 12 with its dual and mirror images, and a seeded sample of the larger ones of
/// both kinds. With REGMAP_ALL_MAPS set: every map of Conder's list, duals and mirror images too.
fn sample_maps() -> Vec<MapRef<'static>> {
    if std::env::var_os("REGMAP_ALL_MAPS").is_some() {
        let cat = Catalogue::shipped();
        return cat
            .conder_reflexible()
            .flat_map(|entry| {
                [false, true].map(|dual| MapRef {
                    entry,
                    dual,
                    mirror: false,
                })
            })
            .chain(cat.conder_chiral().flat_map(chiral_variants))
            .collect();
    }
    let cat = Catalogue::shipped();
    let mut maps: Vec<MapRef> = Vec::new();
    for entry in &cat.entries {
        let wanted = match entry.source {
            Source::Spherical | Source::Toroidal => true,
            Source::Conder { .. } => entry.listed_reflexible && entry.genus <= 10,
        };
        if wanted {
            maps.push(MapRef {
                entry,
                dual: false,
                mirror: false,
            });
            maps.push(MapRef {
                entry,
                dual: true,
                mirror: false,
            });
        }
    }
    let rest: Vec<_> = cat.conder_reflexible().filter(|e| e.genus > 10).collect();
    let mut rng = Rng(0x5eed_0003);
    for _ in 0..16 {
        let entry = rest[rng.below(rest.len())];
        maps.push(MapRef {
            entry,
            dual: rng.next() % 2 == 1,
            mirror: false,
        });
    }
    let chiral: Vec<_> = cat.conder_chiral().collect();
    maps.extend(
        chiral
            .iter()
            .filter(|e| e.genus <= 12)
            .flat_map(|&e| chiral_variants(e)),
    );
    let rest: Vec<_> = chiral.iter().filter(|e| e.genus > 12).collect();
    for _ in 0..16 {
        let entry = rest[rng.below(rest.len())];
        maps.push(chiral_variants(entry)[rng.below(4)]);
    }
    maps
}

/// The largest distance of a corner from the origin (∞ on the sphere excluded).
fn g_extent(model: &PlaneModel) -> f64 {
    model.geometry.distance_at(model.extent())
}

/// The flags of a map (its flag group, or a chiral map's triangles), its facts and its model.
fn model_of(map: MapRef<'_>) -> (Box<dyn Flags>, MapFacts, PlaneModel) {
    let (flags, facts): (Box<dyn Flags>, MapFacts) = if map.is_chiral() {
        let chiral = ChiralMap::build(map).unwrap();
        (Box::new(ChiralTriangles::of(&chiral)), chiral.facts())
    } else {
        let regular = RegularMap::build(map).unwrap();
        let facts = regular.facts();
        (Box::new(regular.group), facts)
    };
    let model = PlaneModel::build(flags.as_ref()).unwrap();
    (flags, facts, model)
}

#[test]
fn every_flag_has_one_tile_and_the_areas_add_up() {
    for map in sample_maps() {
        let (flags, facts, model) = model_of(map);
        let name = map.name();
        let n = flags.flag_count();
        assert_eq!(model.tiles.len(), n, "{name}");
        assert_eq!((model.p(), model.q()), map.pq(), "{name}");
        for (i, tile) in model.tiles.iter().enumerate() {
            assert_eq!(model.tile_of_flag[tile.flag as usize] as usize, i);
        }
        let chi = facts.vertices as f64 - facts.edges as f64 + facts.faces as f64;
        let expected = match model.geometry {
            Geometry::Hyperbolic => -2.0 * PI * chi,
            Geometry::Spherical => 4.0 * PI,
            Geometry::Euclidean => n as f64 * model.triangle.area(),
        };
        if std::env::var_os("REGMAP_ALL_MAPS").is_some() {
            let far = g_extent(&model);
            eprintln!(
                "extent {name} {{{},{}}} {} flags: {far:.2}",
                model.p(),
                model.q(),
                n
            );
        }
        let angles = model.triangle.angles();
        let wanted = [PI / model.p() as f64, PI / model.q() as f64, PI / 2.0];
        for (got, want) in angles.iter().zip(wanted) {
            assert!((got - want).abs() < 1e-9, "{name}: angle {got} for {want}");
        }
        let area = model.area();
        assert!(
            (area - expected).abs() < 1e-8 * expected.max(1.0),
            "{name}: area {area} expected {expected}"
        );
    }
}

#[test]
fn pairings_take_each_boundary_side_onto_its_partner() {
    for map in sample_maps() {
        let (flags, _, model) = model_of(map);
        let name = map.name();
        let g = model.geometry;
        if g == Geometry::Spherical {
            // The whole sphere is one region: no side is on a boundary.
            assert!(model.pairings.is_empty(), "{name}");
        } else {
            assert!(!model.pairings.is_empty(), "{name}");
        }
        for pairing in &model.pairings {
            let p = &pairing.isometry;
            assert!(!p.is_reflection(), "{name}");
            assert_eq!(pairing.partner, flags.neighbour(pairing.flag, pairing.side));
            let from = model.side_ends(pairing.flag, pairing.side);
            let to = model.side_ends(pairing.partner, pairing.side);
            // Through the base triangle to 1e-9; by the matrix as well as its size allows (the
            // entries of a translation of length L are near e^{L/2}).
            let size = p.alpha.norm_sqr();
            for (u, v) in from.iter().zip(&to) {
                let by_factors = (pairing.apply(&model, *u) - *v).abs();
                assert!(
                    by_factors < 1e-9,
                    "{name}: {u:?} ↦ {v:?} off by {by_factors:e}"
                );
                let by_matrix = (p.apply(*u) - *v).abs();
                assert!(
                    by_matrix < 1e-9 + 1e-15 * size,
                    "{name}: {by_matrix:e}, |α|² {size:e}"
                );
            }
            let back = model
                .pairing(pairing.partner, pairing.side)
                .expect("partner on the boundary");
            // Inverse pairings (compared on points, applied through the base triangle).
            for z in model.tile(pairing.partner).corners {
                let there_and_back = pairing.apply(&model, back.apply(&model, z));
                assert!((there_and_back - z).abs() < 1e-9, "{name}");
            }
            // The whole tile goes onto the partner's outer neighbour across the same side.
            let tile = model.tile(pairing.flag);
            let points = [
                tile.corners[0],
                tile.corners[1],
                tile.corners[2],
                tile.centre,
            ];
            let images = points.map(|z| p.apply(z));
            let beyond = model
                .tile(pairing.partner)
                .transform
                .compose(&model.triangle.reflection(pairing.side));
            let base = model.triangle.corners();
            for (image, z) in images
                .iter()
                .zip(base.iter().chain([&model.triangle.centre]))
            {
                assert!(
                    (*image - beyond.apply(*z)).abs() < 1e-9 + 1e-15 * size,
                    "{name}"
                );
            }
            // Distances are kept. Measured on the matrix's images they are only as good as
            // 1 − |z|² allows (a long translation has large entries: up to 1e-4 for genus 99);
            // applied through the base triangle they are kept to 1e-8.
            let exact = points.map(|z| pairing.apply(&model, z));
            for i in 0..4 {
                assert!((exact[i] - images[i]).abs() < 1e-9 + 1e-15 * size, "{name}");
                for j in 0..i {
                    let d = g.distance(points[i], points[j]);
                    let e = g.distance(exact[i], exact[j]);
                    assert!((d - e).abs() < 1e-8, "{name}: {d} vs {e} through the base");
                }
            }
        }
    }
}

/// The Klein model of the disk (geodesics straight) or the plane itself: where a tile's corners'
/// bounding box holds the tile.
fn flat(g: Geometry, z: Complex) -> Complex {
    match g {
        Geometry::Hyperbolic => z.scale(2.0 / (1.0 + z.norm_sqr())),
        _ => z,
    }
}

/// Tiles whose interior holds the centre of another tile, found through a grid of bounding
/// boxes (all pairs on the sphere, whose tilings are small).
fn overlapping_tiles(model: &PlaneModel) -> Vec<(Element, Element)> {
    let g = model.geometry;
    let strictly_inside = |tile: &Tile, z: Complex| {
        let w = tile.transform.inverse().apply(z);
        model.triangle.mirrors.iter().all(|m| m.side(w) > 1e-9)
    };
    let mut found = Vec::new();
    if g == Geometry::Spherical {
        for a in &model.tiles {
            for b in &model.tiles {
                if a.flag != b.flag && strictly_inside(b, a.centre) {
                    found.push((a.flag, b.flag));
                }
            }
        }
        return found;
    }
    let boxes: Vec<(Complex, Complex)> = model
        .tiles
        .iter()
        .map(|t| {
            let f = t.corners.map(|z| flat(g, z));
            let lo = Complex::new(
                f.iter().map(|z| z.re).fold(f64::MAX, f64::min),
                f.iter().map(|z| z.im).fold(f64::MAX, f64::min),
            );
            let hi = Complex::new(
                f.iter().map(|z| z.re).fold(f64::MIN, f64::max),
                f.iter().map(|z| z.im).fold(f64::MIN, f64::max),
            );
            (lo, hi)
        })
        .collect();
    let lo = boxes.iter().fold(Complex::new(f64::MAX, f64::MAX), |a, b| {
        Complex::new(a.re.min(b.0.re), a.im.min(b.0.im))
    });
    let hi = boxes.iter().fold(Complex::new(f64::MIN, f64::MIN), |a, b| {
        Complex::new(a.re.max(b.1.re), a.im.max(b.1.im))
    });
    let cells = ((model.tiles.len() as f64).sqrt().ceil() as usize).max(1);
    let cell_of = |x: f64, lo: f64, hi: f64| {
        (((x - lo) / (hi - lo + 1e-12)) * cells as f64)
            .floor()
            .clamp(0.0, cells as f64 - 1.0) as usize
    };
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cells * cells];
    for (i, (a, b)) in boxes.iter().enumerate() {
        for x in cell_of(a.re, lo.re, hi.re)..=cell_of(b.re, lo.re, hi.re) {
            for y in cell_of(a.im, lo.im, hi.im)..=cell_of(b.im, lo.im, hi.im) {
                grid[x * cells + y].push(i);
            }
        }
    }
    for (i, tile) in model.tiles.iter().enumerate() {
        let c = flat(g, tile.centre);
        let cell = cell_of(c.re, lo.re, hi.re) * cells + cell_of(c.im, lo.im, hi.im);
        for &j in &grid[cell] {
            if j != i && strictly_inside(&model.tiles[j], tile.centre) {
                found.push((tile.flag, model.tiles[j].flag));
            }
        }
    }
    found
}

#[test]
fn no_two_tiles_overlap() {
    for map in sample_maps() {
        let (_, _, model) = model_of(map);
        for tile in &model.tiles {
            let w = tile.transform.inverse().apply(tile.centre);
            assert!(model.triangle.contains(w, 1e-9));
        }
        let overlaps = overlapping_tiles(&model);
        assert!(
            overlaps.is_empty(),
            "{}: {:?}",
            map.name(),
            &overlaps[..overlaps.len().min(5)]
        );
    }
}

#[test]
fn point_location_finds_the_flag_of_random_points() {
    let mut rng = Rng(0x10ca7e);
    let mut geometries = std::collections::HashSet::new();
    for map in sample_maps() {
        let (flags, _, model) = model_of(map);
        let g = model.geometry;
        geometries.insert(g);
        let corners = model.triangle.corners().map(|z| g.lift(z));
        for _ in 0..40 {
            let tile = &model.tiles[rng.below(model.tiles.len())];
            // A random point strictly inside the fundamental triangle (a positive combination of
            // the lifted corners), moved into the tile.
            let w = [rng.unit() + 0.02, rng.unit() + 0.02, rng.unit() + 0.02];
            let v = [0, 1, 2].map(|i| (0..3).map(|k| w[k] * corners[k][i]).sum::<f64>());
            let z = tile.transform.apply(g.project(v));
            assert_eq!(model.flag_at(flags.as_ref(), z), Some(tile.flag));
            let location = locate(&model.triangle, z).expect("located");
            assert_eq!(
                flags.walk_from_base(&location.word),
                tile.flag,
                "{}",
                map.name()
            );
            assert!((location.transform.apply(location.base_point) - z).abs() < 1e-9);
        }
    }
    if std::env::var_os("REGMAP_ALL_MAPS").is_none() {
        assert_eq!(geometries.len(), 3);
    }
}

/// Not a test: with REGMAP_ALL_MAPS set, prints how far each model's tiles are from congruent
/// (the largest error of a side length, and the largest distance from the origin).
#[test]
#[ignore]
fn report_tile_accuracy() {
    let mut worst = (0.0f64, String::new());
    for map in sample_maps() {
        let (_, _, model) = model_of(map);
        if model.geometry != Geometry::Hyperbolic {
            continue;
        }
        // cosh d = 1 + 2|z − w|²/((1 − |z|²)(1 − |w|²)), stable for points near each other.
        let d = |z: Complex, w: Complex| {
            (1.0 + 2.0 * (z - w).norm_sqr() / ((1.0 - z.norm_sqr()) * (1.0 - w.norm_sqr()))).acosh()
        };
        let [m, n, o] = model.triangle.corners();
        let sides = [d(m, n), d(n, o), d(o, m)];
        let mut err = 0.0f64;
        for t in &model.tiles {
            let [m, n, o] = t.corners;
            for (x, y) in [d(m, n), d(n, o), d(o, m)].iter().zip(&sides) {
                err = err.max((x - y).abs());
            }
        }
        if err > worst.0 {
            worst = (err, map.name());
        }
        eprintln!(
            "accuracy {} {err:e} extent {:.2}",
            map.name(),
            g_extent(&model)
        );
    }
    eprintln!("worst side-length error {:e} in {}", worst.0, worst.1);
}
