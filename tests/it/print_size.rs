//! The size a map is printed at: the profile's, or, when no layout leaves room for the tubes
//! there, the smallest step from which one does within the profile's bed — and never larger
//! without a bed; and the painted fallback when the tubes cannot pass.

use crate::common::sample;
use regmap::catalog::{Catalogue, MapRef};
use regmap::decorated::DecoratedSurface;
use regmap::fabricate::package::SIZE_STEP;
use regmap::fabricate::profile::{Profile, Style};
use regmap::mapping::model::ModelOptions;
use regmap::selection::{ChosenPrint, PrintRequest, SelectionError, grown_size, print_map};

/// The preview profile at `size`, with `bed`.
fn preview(size: f64, bed: Option<[f64; 3]>) -> Profile {
    let mut profile = Profile::load("preview").unwrap();
    profile.print.size = size;
    profile.print.bed = bed;
    profile
}

/// The map printed with `profile` and no style asked for (None: the map has no space model).
fn print(map: MapRef, profile: &Profile) -> Option<ChosenPrint> {
    print_or_why(map, profile, None).ok()
}

/// The map printed with `profile` in `style` (None: the profile's, or the fallback), or why
/// not.
fn print_or_why(
    map: MapRef,
    profile: &Profile,
    style: Option<Style>,
) -> Result<ChosenPrint, SelectionError> {
    let request = PrintRequest {
        map,
        profile,
        style,
        options: ModelOptions::default(),
        target: None,
    };
    print_map(&request, &|_| {})
}

/// Over a seeded sample of the maps of genus 2–3, printed with the preview profile at 20 mm
/// (where tubes of 1.2 mm fit few layouts): a print that grows is printed at the size it grew
/// to, the step its tubes fit from with the margin, within the bed, in the profile's style, and
/// passes; printed from one step below where they fit, it grows from the same step (the
/// smallest); a print that does not grow keeps 20 mm.
#[test]
fn a_print_grows_to_the_smallest_size_its_tubes_fit_within_the_bed() {
    let bed = [250.0, 210.0, 220.0];
    let maps: Vec<MapRef> = Catalogue::shipped().maps_with_duals(2, 3);
    let mut grown = 0;
    for k in sample(3, maps.len(), 31) {
        let map = maps[k];
        let Some(chosen) = print(map, &preview(20.0, Some(bed))) else {
            continue;
        };
        let name = map.name();
        let Some(g) = chosen.grown else {
            assert_eq!(chosen.profile.print.size, 20.0, "{name}");
            continue;
        };
        assert_eq!((g.from, chosen.profile.print.size), (20.0, g.to), "{name}");
        assert!(g.fits_from > 20.0 && g.to <= 250.0, "{name}: {g:?}");
        assert_eq!(g.fits_from % SIZE_STEP, 0.0, "{name}: {g:?}");
        assert_eq!(g.to, grown_size(g.fits_from), "{name}: {g:?}");
        assert_eq!(chosen.checks.style, Style::Shell, "{name}");
        assert!(chosen.checks.passed, "{name}: {}", chosen.checks.failures());
        // From one step below, no layout can have its tubes: the print grows from the same size.
        let again = print(map, &preview(g.fits_from - SIZE_STEP, Some(bed))).unwrap();
        assert_eq!(
            again.grown.map(|g| g.fits_from),
            Some(g.fits_from),
            "{name}"
        );
        grown += 1;
    }
    assert!(grown >= 1, "no print of the sample grew");
}

/// Without a bed a print keeps the profile's size, however little room its layouts leave.
#[test]
fn without_a_bed_a_print_keeps_its_size() {
    let map = Catalogue::shipped().find("R2.1").unwrap();
    let chosen = print(map, &preview(20.0, None)).unwrap();
    assert!(chosen.grown.is_none());
    assert_eq!(chosen.profile.print.size, 20.0);
    assert_eq!(chosen.checks.style, Style::Painted);
}

/// Where no print with tubes passes, a print with no style asked for turns painted at the
/// profile's size; asked for the shell style, it stays a failed shell. Over a seeded sample of
/// the genus-0 and genus-1 maps at the preview's size, with a minimum wall above the shell's
/// thickness (1.6 mm), so that every print with tubes fails its walls.
#[test]
fn a_print_whose_tubes_fail_turns_painted() {
    let mut profile = preview(50.0, None);
    profile.limits.min_wall = 2.0;
    let catalogue = Catalogue::shipped();
    // Those with a surface in space (not the dihedra and hosohedra).
    let small: Vec<String> = regmap::catalog::small::small_maps()
        .into_iter()
        .map(|entry| entry.name)
        .filter(|name| DecoratedSurface::for_map(name, 1).is_ok())
        .collect();
    for k in sample(2, small.len(), 23) {
        let name = &small[k];
        let map = catalogue.find(name).unwrap();
        let shell = print_or_why(map, &profile, Some(Style::Shell)).unwrap();
        assert_eq!(shell.checks.style, Style::Shell, "{name}");
        assert!(!shell.checks.passed, "{name}: a shell passed walls of 2 mm");
        let chosen = print_or_why(map, &profile, None).unwrap();
        assert_eq!(chosen.checks.style, Style::Painted, "{name}");
        assert_eq!(chosen.profile.print.size, 50.0, "{name}");
    }
}
