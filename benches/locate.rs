//! Relocation from ranges: `lander locate`'s solver on a generated 50-reply survey (the plan's
//! circle and legs at 4750 m, 1.5 ms timing noise, 2 m GPS noise, two multipath replies).
//!
//! `bootstrap_1000_runs_50_pings`: the robust fit, its covariance and 1000 bootstrap refits, as
//! `lander locate` runs them (OBSrange's Python solve takes 0.7–0.9 s for the same; goal
//! ≤ 10 ms for the whole process). `parse_and_fit_50_pings`: the SIO text parsed and fitted,
//! no bootstrap. `LANDER_WRITE_SURVEY=FILE` writes the survey to FILE (to time
//! `target/release/lander locate FILE` as a whole process).
//!
//! `cargo bench --bench locate -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lander::locate::solve::{self, Settings};
use lander::locate::survey;
use lander::locate::synth::{self, SurveySpec};

/// The SIO text of a survey with 50 replies.
fn survey_text() -> String {
    let spec = SurveySpec {
        ping_interval_s: 62,
        no_reply_fraction: 0.0,
        multipath_fraction: 0.04,
        ..SurveySpec::example()
    };
    let mut s = synth::generate(&spec);
    s.pings.truncate(50);
    synth::to_sio(&s)
}

fn bench(c: &mut Criterion) {
    let text = survey_text();
    if let Some(path) = std::env::var_os("LANDER_WRITE_SURVEY") {
        std::fs::write(path, &text).expect("write the survey");
    }
    let s = survey::parse_sio(&text).expect("the generated survey parses");
    assert_eq!(s.pings.len(), 50, "a 50-ping survey");
    let settings = Settings {
        tat_ms: 13.0,
        sound_speed_m_s: 1500.0,
        bootstrap: 1000,
        seed: 1,
        drop: None,
        depth_m: None,
        ship_motion: false,
    };
    let mut g = c.benchmark_group("locate");
    g.bench_function("bootstrap_1000_runs_50_pings", |b| {
        b.iter(|| solve::locate(black_box(&s), &settings).expect("located"))
    });
    let no_bootstrap = Settings {
        bootstrap: 0,
        ..settings
    };
    g.bench_function("parse_and_fit_50_pings", |b| {
        b.iter(|| {
            let s = survey::parse_sio(black_box(&text)).expect("parses");
            solve::locate(&s, &no_bootstrap).expect("located")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
