//! Cost of the calibration paths: the log RMS the TUI recomputes on every edit, a full
//! comparison, and the drag-scale fit on the 2021 sea-trial log.

use criterion::{Criterion, criterion_group, criterion_main};
use lander::calibrate::{self, FitKind, compare};
use lander::divelog;
use lander::mission;

fn benches(c: &mut Criterion) {
    let m = mission::embedded();
    let log = match divelog::parse(divelog::SEA_TRIAL_2021, "sea-trial-2021.csv") {
        Ok(l) => l,
        Err(e) => panic!("shipped log: {e}"),
    };
    c.bench_function("log_rms_m sea trial", |b| {
        b.iter(|| compare::log_rms_m(&m, &m.design, m.site.depth_m, std::hint::black_box(&log)))
    });
    c.bench_function("compare sea trial", |b| {
        b.iter(|| {
            compare::compare(
                &m,
                &m.design,
                m.site.depth_m,
                std::hint::black_box(&log),
                None,
            )
        })
    });
    c.bench_function("calibrate drag sea trial", |b| {
        b.iter(|| {
            calibrate::calibrate(
                &m,
                &m.design,
                m.site.depth_m,
                std::hint::black_box(&log),
                FitKind::Drag,
            )
        })
    });
}

criterion_group!(calibration, benches);
criterion_main!(calibration);
