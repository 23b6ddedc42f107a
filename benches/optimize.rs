//! Criterion benches of the optimiser: the paper's run (100 × 10 000) and how the time grows
//! with population and budget (200 × 100 000, 500 × 1 000 000); the exact front and the metrics.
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

fn measure(c: &mut Criterion) {
    let mission = lander::mission::embedded();
    let set = optimize::set_for(&mission).expect("the embedded mission has a set");
    let reference = (
        mission.limits.max_descent_time_h,
        mission.limits.max_subsidence_mm,
    );
    c.bench_function("exact front", |b| {
        b.iter(|| optimize::front::ExactFront::of(black_box(&mission)))
    });
    let front = optimize::front::ExactFront::of(&mission).expect("a front");
    c.bench_function("metrics of 100 points", |b| {
        b.iter(|| optimize::metrics::measure(black_box(&set.points), &front, reference))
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

criterion_group!(benches, paper, measure, growth);
criterion_main!(benches);
