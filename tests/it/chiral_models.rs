//! Space models of chiral maps (docs/design.md §15): every model built is proved from its file
//! alone — darts, rotation relators, one orbit, V/E/F, the hand, and chirality — a reflexible
//! map's model is not taken for a chiral one, and a reflected file is the other hand.

use regmap::allowance::with_work;
use regmap::catalog::{Catalogue, MapRef};
use regmap::chiral::ChiralMap;
use regmap::mapping::SpaceModel;
use regmap::mapping::chiral::{build_chiral, in_hand, mirrored};
use regmap::mapping::model::{ModelOptions, build_on_target, targets_of_genus};
use regmap::selection::build_ranked;
use regmap::verify::{ExpectedMap, Verification, obj, verify, verify_in_space};
use std::sync::OnceLock;

/// Options for a quick model: one alignment.
fn quick() -> ModelOptions {
    ModelOptions {
        alignments: 1,
        ..ModelOptions::default()
    }
}

/// Work units each map of the sweep may spend: what the catalogue run's `--work 2700000` gives,
/// about 2 s a map, counted in units so the same maps build on every machine.
const SWEEP_WORK: u64 = 2_700_000;

fn expected_of(map: MapRef<'_>) -> ExpectedMap {
    ExpectedMap::of_chiral(&ChiralMap::build(map).unwrap()).unwrap()
}

/// The model's file as `regmap model` writes it (hand line first), read back, and verified.
fn through_file(model: &SpaceModel, hand: Option<&str>, expected: &ExpectedMap) -> Verification {
    let mut text = obj::write(&model.positions, &model.cells, &|f| format!("c{f}"), None);
    if let Some(hand) = hand {
        text.insert_str(0, &obj::hand_line(hand));
    }
    let file = obj::parse(&text, "model.obj").unwrap();
    assert_eq!(file.hand.as_deref(), hand);
    verify_in_space(&file.positions, &file.cells, file.hand.as_deref(), expected)
}

/// The chiral maps of genus ≤ 12 with their duals and mirror images (REGMAP_ALL_MAPS: ≤ 30).
fn small_chiral_maps() -> Vec<MapRef<'static>> {
    let top = if std::env::var_os("REGMAP_ALL_MAPS").is_some() {
        30
    } else {
        12
    };
    let mut out = Vec::new();
    for entry in Catalogue::shipped()
        .conder_chiral()
        .filter(|e| e.genus <= top)
    {
        for (dual, mirror) in [(false, false), (true, false), (false, true)] {
            out.push(MapRef {
                entry,
                dual,
                mirror,
            });
        }
    }
    out
}

#[test]
fn every_chiral_model_built_of_small_genus_is_proved_chiral_in_its_hand_from_its_file() {
    let maps = small_chiral_maps();
    assert!(maps.len() >= 30, "only {} maps", maps.len());
    let mut built = Vec::new();
    for map in maps {
        let targets = targets_of_genus(map.genus() as i64);
        let found = with_work(SWEEP_WORK, || build_chiral(map, quick(), &targets, &|_| {}));
        let Ok((model, _)) = found else {
            continue;
        };
        let expected = expected_of(map);
        let (model, in_space) = in_hand(model.built.model, &expected);
        assert!(
            in_space.is_proof(),
            "{}: {:?}",
            map.name(),
            in_space.problems
        );
        let v = through_file(&model, Some(&map.name()), &expected);
        assert!(v.is_proof(), "{}: {:?}", map.name(), v.problems);
        let proof = v.chiral.as_ref().expect("a chiral map's proof");
        assert!(proof.chiral && proof.as_named, "{}", map.name());
        assert_eq!(proof.carries, map.name());
        assert_eq!(v.flags, 2 * ChiralMap::build(map).unwrap().darts());
        // The same file does not carry the mirror image.
        assert!(!through_file(&model, None, &expected_of(map.mirror_image())).is_proof());
        built.push(map.name());
    }
    // C7.1 and its kin align on the tori of genus 7; a sweep that built nothing proves nothing.
    eprintln!("{} chiral models built and proved: {built:?}", built.len());
    assert!(built.len() >= 5, "only {built:?} built");
}

/// C7.1's model, built once for the tests that reflect it.
fn c7_1() -> &'static SpaceModel {
    static MODEL: OnceLock<SpaceModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let map = Catalogue::shipped().find("C7.1").unwrap();
        let (built, _) = build_chiral(map, quick(), &targets_of_genus(7), &|_| {}).unwrap();
        in_hand(built.built.model, &expected_of(map)).0
    })
}

/// The models a print chooses from (`regmap build`'s, the catalogue run's) are in the hand the
/// name says, from both hands' tilings: each of C7.1's is proved C7.1 with the outward normal,
/// each of C7.1~'s C7.1~, and the two tori C7.1 matches both give some.
#[test]
fn the_models_a_print_chooses_from_are_in_the_hand_named() {
    let targets = targets_of_genus(7);
    for name in ["C7.1", "C7.1~"] {
        let map = Catalogue::shipped().find(name).unwrap();
        let ranked = build_ranked(map, quick(), &targets, &|_| {}).unwrap();
        let mut on: Vec<&str> = ranked.models.iter().map(|b| b.target.id.as_str()).collect();
        on.sort_unstable();
        on.dedup();
        assert!(on.len() >= 2, "{name}: only on {on:?}");
        for built in &ranked.models {
            let (positions, cells) = (&built.model.positions, &built.model.cells);
            let v = verify_in_space(positions, cells, None, &expected_of(map));
            assert!(v.is_proof(), "{name}: {:?}", v.problems);
            assert_eq!(v.chiral.unwrap().carries, name);
        }
    }
}

#[test]
fn a_reflected_file_is_recognised_as_the_other_hand() {
    let cat = Catalogue::shipped();
    let (named, mirror) = (cat.find("C7.1").unwrap(), cat.find("C7.1~").unwrap());
    let model = c7_1();
    let v = through_file(model, Some("C7.1"), &expected_of(named));
    assert!(v.is_proof(), "{:?}", v.problems);
    // Reflected in space with its winding kept (the normals now point in): the hand is read
    // with the outward normal, so the file carries the mirror image.
    let mut reflected = model.clone();
    for p in &mut reflected.positions {
        p[0] = -p[0];
    }
    let as_named = through_file(&reflected, None, &expected_of(named));
    assert!(!as_named.is_proof());
    assert_eq!(as_named.chiral.as_ref().unwrap().carries, "C7.1~");
    assert!(through_file(&reflected, None, &expected_of(mirror)).is_proof());
    // Reflected with the winding turned outward again: the same, and a file still saying it
    // carries C7.1 is caught.
    let turned = mirrored(model);
    assert!(through_file(&turned, None, &expected_of(mirror)).is_proof());
    // The same file saying it carries C7.1: only the stated hand differs, and it is refused.
    let lying = through_file(&turned, Some("C7.1"), &expected_of(mirror));
    assert!(!lying.is_proof());
    assert_eq!(lying.chiral.as_ref().unwrap().carries, "C7.1~");
    // The winding alone, read without positions, is the combinatorial hand: turning it flips it.
    let hand = |m: &SpaceModel| {
        verify(&m.cells, &expected_of(named))
            .chiral
            .unwrap()
            .as_named
    };
    assert_ne!(hand(&turned), hand(model));
}

#[test]
fn a_reflexible_maps_model_is_not_reported_chiral() {
    let map = Catalogue::shipped().find("R3.1").unwrap();
    let built = build_on_target(map, "tetrahedron+d/M/24a", ModelOptions::default()).unwrap();
    // Read through its rotation group on darts, as a chiral map would be, the model satisfies
    // the rotation relators at both orientation classes and has a reflection among its
    // automorphisms: the check refuses to call it chiral.
    let rotations = expected_of(map);
    let v = verify(&built.model.cells, &rotations);
    let proof = v.chiral.as_ref().expect("read as a chiral map");
    assert!(!proof.chiral);
    assert!(!v.is_proof());
    // Verified as the reflexible map it is, no hand is claimed.
    let flags = verify(
        &built.model.cells,
        &ExpectedMap::of(&regmap::regular::RegularMap::build(map).unwrap()),
    );
    assert!(flags.is_proof() && flags.chiral.is_none());
}
