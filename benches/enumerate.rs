//! Criterion benchmark of regmap's coset enumeration: a fixed spread of Conder's list (every 40th
//! entry), the Hurwitz map R7.1 and the entry with the largest flag group.
//!
//! `cargo bench --bench enumerate`; the whole-list comparison with GAP and libsemigroups is
//! `regmap bench enumerate --peers …`.

use criterion::{Criterion, criterion_group, criterion_main};
use regmap::catalog::{Catalogue, MapEntry, Source};
use regmap::group::{EnumerationLimits, enumerate};
use std::hint::black_box;
use std::time::Duration;

/// Every this many entries of the list goes into the spread.
const SPREAD_STEP: usize = 40;

fn conder_entries() -> Vec<&'static MapEntry> {
    Catalogue::shipped()
        .entries
        .iter()
        .filter(|e| matches!(e.source, Source::Conder { .. }))
        .collect()
}

/// Number of flags: the full group of a reflexible entry is twice its rotation group.
fn listed_flags(e: &MapEntry) -> u64 {
    if e.listed_reflexible {
        2 * e.rotation_order
    } else {
        e.rotation_order
    }
}

fn enumerate_all(entries: &[&MapEntry]) -> usize {
    entries
        .iter()
        .map(|e| {
            enumerate(3, &e.relators, EnumerationLimits::default())
                .expect("every catalogue entry enumerates")
                .len()
        })
        .sum()
}

fn bench_enumerate(c: &mut Criterion) {
    let conder = conder_entries();
    let spread: Vec<&MapEntry> = conder.iter().step_by(SPREAD_STEP).copied().collect();
    let hurwitz = Catalogue::shipped()
        .find("R7.1")
        .expect("R7.1 is in the list")
        .entry;
    // The first of the largest: max_by_key keeps the last maximum, so search from the end.
    let largest = *conder
        .iter()
        .rev()
        .max_by_key(|e| listed_flags(e))
        .expect("the list is not empty");

    let mut group = c.benchmark_group("enumerate");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(3));
    group.bench_function(format!("spread-{}-entries", spread.len()), |b| {
        b.iter(|| enumerate_all(black_box(&spread)))
    });
    group.bench_function("R7.1", |b| b.iter(|| enumerate_all(black_box(&[hurwitz]))));
    group.bench_function(format!("largest-{}", largest.name), |b| {
        b.iter(|| enumerate_all(black_box(&[largest])))
    });
    group.finish();
}

criterion_group!(benches, bench_enumerate);
criterion_main!(benches);
