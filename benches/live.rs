//! Live tracking speed: one fix through parse, filter, refit and re-prediction (target: under
//! 1 ms), and a three-hour feed at one fix per second (about 10 800 fixes and 21 600 ship
//! sentences) through the session and JSON Lines (under 2 s; the real command is timed in
//! docs/src/live.md).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use lander::live::session::Session;
use lander::live::synth::{Plan, feed};

fn benches(c: &mut Criterion) {
    let m = lander::mission::embedded();
    let text = feed(&m, &Plan::three_hours()).expect("lands");
    let lines: Vec<&str> = text.lines().collect();
    // A session half-way down, and the next fix sentence.
    let half = lines.len() / 2;
    let mut warm = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    for l in &lines[..half] {
        warm.line(l.as_bytes());
    }
    let next = lines[half..]
        .iter()
        .find(|l| l.starts_with("$PSIMSSB") && l.contains(",A,,"))
        .expect("a fix")
        .as_bytes()
        .to_vec();
    c.bench_function("live_one_fix_mid_descent", |b| {
        b.iter_batched(
            || warm.clone(),
            |mut s| {
                let r = s.line(&next).expect("a fix");
                std::hint::black_box(s.record(&r));
            },
            BatchSize::SmallInput,
        )
    });
    let mut group = c.benchmark_group("live_replay");
    group.sample_size(10);
    group.bench_function("three_hours_1hz_json", |b| {
        b.iter(|| {
            let mut s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
            let mut out = Vec::with_capacity(8 << 20);
            for l in &lines {
                if let Some(r) = s.line(l.as_bytes()) {
                    serde_json::to_writer(&mut out, &s.record(&r)).expect("json");
                    out.push(b'\n');
                }
            }
            serde_json::to_writer(&mut out, &s.summary()).expect("json");
            std::hint::black_box(out.len())
        })
    });
    group.finish();
}

criterion_group!(live, benches);
criterion_main!(live);
