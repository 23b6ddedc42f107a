//! Criterion benches of the optimiser: the paper's run (100 × 10 000) and how the time grows
//! with population and budget (200 × 100 000, 500 × 1 000 000).
//!
//! `cargo bench --bench optimize -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lander::optimize::{self, nsga2::Settings};

fn paper(c: &mut Criterion) {
    let mission = lander::mission::embedded();
    c.bench_function("optimize 100 x 10k", |b| {
        b.iter(|| optimize::optimize(black_box(&mission), &Settings::new(100, 10_000, 1), |_| {}))
    });
}

fn growth(c: &mut Criterion) {
    let mission = lander::mission::embedded();
    let mut group = c.benchmark_group("optimize growth");
    group.sample_size(10);
    for (population, evaluations) in [(200, 100_000), (500, 1_000_000)] {
        group.bench_function(format!("{population} x {evaluations}"), |b| {
            b.iter(|| {
                optimize::optimize(
                    black_box(&mission),
                    &Settings::new(population, evaluations, 1),
                    |_| {},
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, paper, growth);
criterion_main!(benches);
