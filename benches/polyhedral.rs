//! Criterion benchmark of the polyhedral search: the straightened space model of R3.1 (Klein's
//! quartic, built once outside the timing) untangled with seed 1 and a 60 s budget. Prints, per
//! run, whether a certificate was made, the improper pairs at the start and at best, and the
//! seconds.
//!
//! `cargo bench --bench polyhedral`.

use criterion::{Criterion, criterion_group, criterion_main};
use regmap::catalog::Catalogue;
use regmap::polyhedral::search::{SearchOptions, TEMPERATURE, start_from_model, untangle};
use regmap::polyhedral::symmetry::SymmetryChoice;
use std::hint::black_box;
use std::time::Duration;

fn bench_klein(c: &mut Criterion) {
    let map = Catalogue::shipped().find("R3.1").expect("in the catalogue");
    let start = start_from_model(map, None).expect("a space model");
    let target = &start.target;
    let options = SearchOptions {
        seed: 1,
        budget: Duration::from_secs(60),
        symmetry: SymmetryChoice::Off,
        temperature: TEMPERATURE,
    };
    let mut group = c.benchmark_group("polyhedral");
    group.sample_size(10);
    group.bench_function("R3.1 untangle", |b| {
        b.iter(|| {
            let outcome = untangle("R3.1", black_box(start.polyhedron.clone()), options);
            let (cert, report) = (outcome.certificate, outcome.report);
            println!(
                "R3.1 from {target}: certified {}, improper pairs {} -> {}, {:.2} s",
                cert.is_some(),
                report.start_improper,
                report.best_improper,
                report.seconds
            );
        })
    });
    group.finish();
}

criterion_group!(benches, bench_klein);
criterion_main!(benches);
