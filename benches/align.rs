//! Criterion benchmark of the alignment search: R5.6 on the seed's doubled 4-hosohedron and
//! R7.1 (Hurwitz) on the S3 torus target it aligns on, each with the cone vector the driver
//! chose (found once, outside the timing). Prints the nodes each search visits.
//!
//! `cargo bench --bench align`.

use criterion::{Criterion, criterion_group, criterion_main};
use regmap::align::driver::{DriverLimits, MapSide, align_on_matches};
use regmap::align::matching::{TargetIndex, matches};
use regmap::align::{ConeVector, align};
use regmap::catalog::Catalogue;
use regmap::surface::Surface;
use regmap::target::{TargetLimits, target_by_id};
use std::hint::black_box;

fn bench_case(c: &mut Criterion, map: &str, target: &str) {
    let cat = Catalogue::shipped();
    let m = cat.find(map).expect("in the catalogue");
    let surface = Surface::regular(m).expect("enumerates");
    let (p, q) = m.pq();
    let index = TargetIndex::of_genus(cat, m.genus() as i64);
    let found = matches(&surface, &index);
    let side = MapSide::flags(&surface, p, q);
    let limits = DriverLimits::default();
    let aligned = align_on_matches(cat, &side, &index, &found, Some(target), &limits)
        .found
        .expect("the case aligns");
    let (ts, _) = target_by_id(cat, target, &TargetLimits::default()).expect("target");
    let cone = ConeVector {
        group: &ts.surface.group,
        rotations: aligned.rotations.clone(),
        orders: aligned.orders.clone(),
    };
    println!(
        "{map} on {target}: {} nodes, {} candidates, {} backtracks per search",
        aligned.alignment.stats.nodes,
        aligned.alignment.stats.candidates,
        aligned.alignment.stats.backtracks
    );
    c.bench_function(&format!("align {map} on {target}"), |b| {
        b.iter(|| {
            align(&surface.group, p, q, black_box(&cone), limits.search)
                .expect("aligns")
                .stats
                .nodes
        })
    });
    c.bench_function(&format!("driver {map} on {target}"), |b| {
        b.iter(|| {
            align_on_matches(cat, &side, &index, &found, Some(target), &limits)
                .found
                .expect("aligns")
                .alignment
                .stats
                .nodes
        })
    });
}

fn bench_align(c: &mut Criterion) {
    bench_case(c, "R5.6", "hosohedron-4+d/MN/16a");
    bench_case(c, "R7.1", "T36-1-1+d/M/6a");
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench_align
}
criterion_main!(benches);
