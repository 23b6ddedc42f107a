//! Live tracking speed: one fix through parse, filter, refit and re-prediction with every beacon
//! tracked (target 0.1 ms), and a four-hour whole dive with two beacons (about 28 000 lines:
//! descent, bottom, release, ascent; a CTD rosette's beacon beside the lander's) through the
//! session and JSON Lines (the whole process is timed in docs/src/live.md, target 0.5 s).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use lander::live::session::Session;
use lander::live::synth::{DivePlan, whole_dive};

fn benches(c: &mut Criterion) {
    let m = lander::mission::embedded();
    let text = whole_dive(&m, &DivePlan::four_hours()).expect("dives");
    let lines: Vec<&str> = text.lines().collect();
    // A session a quarter of the way in (mid-descent, both beacons heard), and the lander's
    // next fix sentence.
    let at = lines.len() / 4;
    let mut warm = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    for l in &lines[..at] {
        warm.line(l.as_bytes());
    }
    assert_eq!(warm.beacons().len(), 2, "both beacons tracked");
    let next = lines[at..]
        .iter()
        .find(|l| l.starts_with("$PSIMSSB") && l.contains(",B01,A,,"))
        .expect("a fix")
        .as_bytes()
        .to_vec();
    c.bench_function("live_one_fix_two_beacons", |b| {
        b.iter_batched(
            || warm.clone(),
            |mut s| {
                let r = s.line(&next).expect("a fix");
                std::hint::black_box(s.record(&r));
            },
            BatchSize::SmallInput,
        )
    });
    // The same during the ascent (the ascent refit on top of the landed descent).
    let up = lines.len() * 7 / 8;
    let mut rising = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    for l in &lines[..up] {
        rising.line(l.as_bytes());
    }
    let next_up = lines[up..]
        .iter()
        .find(|l| l.starts_with("$PSIMSSB") && l.contains(",B01,A,,"))
        .expect("a fix")
        .as_bytes()
        .to_vec();
    c.bench_function("live_one_fix_ascending", |b| {
        b.iter_batched(
            || rising.clone(),
            |mut s| {
                let r = s.line(&next_up).expect("a fix");
                std::hint::black_box(s.record(&r));
            },
            BatchSize::SmallInput,
        )
    });
    let mut group = c.benchmark_group("live_replay");
    group.sample_size(10);
    group.bench_function("four_hours_two_beacons_json", |b| {
        b.iter(|| {
            let mut s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
            let mut out = Vec::with_capacity(16 << 20);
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
