//! The Monte Carlo: reproducible, independent of the thread count, and its quasi-steady
//! evaluation agrees with the full simulation.

mod common;

use lander::mission::{self, Mission};
use lander::montecarlo::{self, Options, percentiles};
use lander::physics;

const SEAWATER: &str = include_str!("../missions/western-pacific-2021-seawater.toml");

fn seawater() -> Mission {
    mission::parse(SEAWATER, "seawater.toml").expect("valid")
}

fn opts(samples: usize, seed: u64, threads: usize) -> Options {
    Options {
        samples,
        seed,
        threads,
    }
}

#[test]
fn same_seed_same_result_for_any_thread_count() {
    let m = seawater();
    let one = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(3000, 7, 1),
    )
    .expect("runs");
    for threads in [2, 3, 8] {
        let many = montecarlo::run(
            &lander::physics::Model::new(&m),
            &m.design,
            5133.0,
            &opts(3000, 7, threads),
        )
        .expect("runs");
        assert_eq!(one, many, "threads = {threads}");
    }
    let other = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(3000, 8, 2),
    )
    .expect("runs");
    assert_ne!(one.descent_time_h, other.descent_time_h);
    // A smaller run is a prefix of a larger one: sample i does not depend on the count.
    let a = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(1, 7, 1),
    )
    .expect("runs");
    let b = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(1, 7, 2),
    )
    .expect("runs");
    assert_eq!(a, b);
}

/// With no uncertainty every sample is the nominal design, which must be what the full ODE
/// gives: this is the check of the quasi-steady evaluation, for several designs and waters.
#[test]
fn quasi_steady_evaluation_agrees_with_the_full_simulation() {
    let mut cases: Vec<Mission> = Vec::new();
    let paper = mission::embedded();
    cases.push(paper.clone());
    let mut calibrated = paper.clone();
    calibrated.drag.scale = 0.56;
    cases.push(calibrated);
    let mut sea = seawater();
    sea.uncertainty = Default::default();
    cases.push(sea.clone());
    let mut heavy = sea.clone();
    heavy.design.ballast_kg = 540.0;
    heavy.design.spheres = 4;
    cases.push(heavy);
    for m in &cases {
        let mc = montecarlo::run(
            &lander::physics::Model::new(m),
            &m.design,
            5133.0,
            &opts(4, 1, 1),
        )
        .expect("runs");
        let d = physics::simulate(&lander::physics::Model::new(m), &m.design, 5133.0, 60.0);
        let t = d.outcome.landing_time_s().expect("lands") / 3600.0;
        let v = d.outcome.landing_velocity_m_s().expect("lands");
        let q = mc.descent_time_h.expect("lands");
        let qv = mc.landing_velocity_m_s.expect("lands");
        assert_eq!(q.p5, q.p95, "no spread without uncertainty");
        // Quasi-steady lags the lander's own deceleration as the water thickens by a few
        // seconds in hours: agreement to 5e-4.
        assert!((q.p50 - t).abs() / t < 5e-4, "{}: {} vs {t}", m.name, q.p50);
        assert!(
            (qv.p50 - v).abs() / v < 1e-3,
            "{}: {} vs {v}",
            m.name,
            qv.p50
        );
        let a = physics::ascent::simulate_ascent(
            &lander::physics::Model::new(m),
            &m.design,
            5133.0,
            60.0,
        );
        let ta = a.outcome.landing_time_s().expect("surfaces") / 3600.0;
        let qa = mc.ascent_time_h.expect("rises").p50;
        assert!((qa - ta).abs() / ta < 5e-4, "{qa} vs {ta}");
        // The band's last point is the landing.
        let last = mc.band.last().expect("band");
        assert_eq!(last.depth_m, 5133.0);
        assert!((last.time_s.p50 / 3600.0 - q.p50).abs() < 1e-9);
        // The band starts at the surface at t = 0 and matches the simulation's time at every
        // level (to a second, or 1e-3 relative at depth).
        assert_eq!(mc.band[0].depth_m, 0.0);
        assert_eq!(
            mc.band[0].time_s.p50, 0.0,
            "{}: no time to reach the surface",
            m.name
        );
        for level in &mc.band[1..] {
            let t_sim = d
                .samples
                .windows(2)
                .find(|w| w[1].depth_m >= level.depth_m)
                .map(|w| {
                    let u = (level.depth_m - w[0].depth_m) / (w[1].depth_m - w[0].depth_m);
                    w[0].t_s + u * (w[1].t_s - w[0].t_s)
                })
                .expect("reaches the level");
            let err = (level.time_s.p50 - t_sim).abs();
            assert!(
                err < 1.0_f64.max(1e-3 * t_sim),
                "{} at {} m: {} vs {t_sim}",
                m.name,
                level.depth_m,
                level.time_s.p50
            );
        }
    }
}

#[test]
fn drag_uncertainty_spreads_the_descent_time_as_its_square_root() {
    let mut m = mission::embedded();
    m.uncertainty.drag_scale_rel = 0.1;
    let mc = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(20_000, 3, 2),
    )
    .expect("runs");
    let q = mc.descent_time_h.expect("lands");
    // T ∝ sqrt(drag): a 10 % drag error is about a 5 % time error; p95/p50 ≈ 1 + 1.645·0.05.
    let ratio = q.p95 / q.p50;
    assert!((ratio - 1.082).abs() < 0.01, "{ratio}");
    assert!(q.p5 < q.p50 && q.p50 < q.p95);
    assert_eq!(mc.failure_probability.sinks, 0.0);
}

#[test]
fn a_design_on_the_time_limit_fails_it_about_half_the_time() {
    // 6 spheres, 410.4 kg, 0.89 m² takes 3.00 h in the paper's model (Table 5).
    let mut m = mission::embedded();
    m.design.spheres = 6;
    m.design.ballast_kg = 410.4;
    m.design.plate_area_m2 = 0.89;
    m.uncertainty.ballast_kg = 2.0;
    let mc = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(10_000, 1, 2),
    )
    .expect("runs");
    let p = mc.failure_probability.descent_time;
    assert!((0.3..0.7).contains(&p), "{p}");
    assert_eq!(mc.failure_probability.subsidence, 0.0);
}

#[test]
fn a_design_that_floats_fails_every_landing_check() {
    let mut m = mission::embedded();
    m.design.ballast_kg = 200.0;
    m.uncertainty.ballast_kg = 1.0;
    let mc = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(500, 1, 2),
    )
    .expect("runs");
    assert_eq!(mc.landed, 0);
    assert_eq!(mc.descent_time_h, None);
    assert!(mc.band.is_empty());
    let f = mc.failure_probability;
    assert_eq!((f.sinks, f.descent_time, f.subsidence), (1.0, 1.0, 1.0));
    assert_eq!(f.rises, 0.0);
}

#[test]
fn zero_samples_is_an_error() {
    let m = mission::embedded();
    let e = montecarlo::run(
        &lander::physics::Model::new(&m),
        &m.design,
        5133.0,
        &opts(0, 1, 1),
    )
    .expect_err("zero");
    assert!(e.to_string().contains("samples = 0"));
}

#[test]
fn percentiles_interpolate_between_order_statistics() {
    let mut v: Vec<f64> = (0..=100).rev().map(f64::from).collect();
    let p = percentiles(&mut v).expect("values");
    assert_eq!((p.p5, p.p50, p.p95), (5.0, 50.0, 95.0));
    let mut w = vec![1.0, 2.0];
    let q = percentiles(&mut w).expect("values");
    assert!((q.p5 - 1.05).abs() < 1e-12 && (q.p95 - 1.95).abs() < 1e-12);
    assert_eq!(percentiles(&mut []), None);
}

#[test]
fn cli_monte_carlo_json_and_bad_counts() {
    let (code, out, err) = common::run(&[
        "simulate",
        "missions/western-pacific-2021-seawater.toml",
        "--monte-carlo",
        "2000",
        "--seed",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let mc = &v["monte_carlo"];
    assert_eq!(mc["samples"], 2000);
    for key in [
        "descent_time_h",
        "landing_velocity_m_s",
        "subsidence_mm",
        "ascent_time_h",
    ] {
        let p = &mc[key];
        let (a, b, c) = (
            p["p5"].as_f64().expect("p5"),
            p["p50"].as_f64().expect("p50"),
            p["p95"].as_f64().expect("p95"),
        );
        assert!(a < b && b < c, "{key}: {p}");
    }
    for check in ["sinks", "descent_time", "subsidence", "rises"] {
        let p = mc["failure_probability"][check]
            .as_f64()
            .expect("probability");
        assert!((0.0..=1.0).contains(&p));
    }
    // The sea-water design is slow: it fails the time limit in nearly every sample.
    assert!(
        mc["failure_probability"]["descent_time"]
            .as_f64()
            .expect("p")
            > 0.9
    );
    // The same command twice gives the same numbers.
    let (_, again, _) = common::run(&[
        "simulate",
        "missions/western-pacific-2021-seawater.toml",
        "--monte-carlo",
        "2000",
        "--seed",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(out, again);
    let (code, out, err) = common::run(&["simulate", "--monte-carlo", "0"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("--monte-carlo = 0") && err.contains("from 1 to"),
        "{err}"
    );
    // No uncertainty declared: a warning, not an error.
    let (code, out, err) = common::run(&["simulate", "--monte-carlo", "10"]);
    assert_eq!(code, 0);
    assert!(!out.contains("declares no [uncertainty]"), "{out}");
    assert!(
        err.contains("lander: warning: Monte Carlo: the mission declares no [uncertainty]"),
        "{err}"
    );
}

#[test]
fn readme_monte_carlo_block_matches_the_command() {
    let readme = include_str!("../docs/src/whole-dive.md");
    let (code, out, _) = common::run(&[
        "simulate",
        "missions/western-pacific-2021-seawater.toml",
        "--monte-carlo",
        "10000",
        "--seed",
        "1",
    ]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.starts_with("Monte Carlo"))
        .expect("block");
    let block = lines[i..i + 6].join("\n");
    assert!(readme.contains(&block), "README lacks\n{block}");
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// Without uncertainty the Monte Carlo's evaluation is the dive plan's, for any design
        /// of the search space in sea water.
        #[test]
        fn nominal_sample_is_the_plan(spheres in 4u32..=6, ballast in 370.0f64..580.0, plate in 0.8f64..1.2) {
            let mut m = seawater();
            m.uncertainty = Default::default();
            let d = lander::mission::Design { spheres, ballast_kg: ballast, plate_area_m2: plate };
            let p = lander::plan::plan(&lander::physics::Model::new(&m), &d, 5133.0, None);
            let mc = montecarlo::run(&lander::physics::Model::new(&m), &d, 5133.0, &opts(2, 9, 1)).expect("runs");
            match (p.landing_time_h(), mc.descent_time_h) {
                (Some(t), Some(q)) => {
                    prop_assert!((t - q.p50).abs() <= 1e-9 * t);
                    let v = p.descent.expect("lands").end_velocity_m_s;
                    prop_assert!((v - mc.landing_velocity_m_s.expect("lands").p50).abs() <= 1e-9 * v);
                    prop_assert_eq!(mc.failure_probability.sinks, 0.0);
                }
                (None, None) => prop_assert_eq!(mc.failure_probability.sinks, 1.0),
                (a, b) => prop_assert!(false, "plan {:?} vs Monte Carlo {:?}", a, b),
            }
            let ta = p.ascent.time_h.expect("rises");
            prop_assert!((ta - mc.ascent_time_h.expect("rises").p50).abs() <= 1e-9 * ta);
        }
    }
}

/// The Monte Carlo of `design` at `depth_m`, run alone.
fn alone(
    model: &physics::Model,
    design: &mission::Design,
    depth_m: f64,
    o: &Options,
) -> montecarlo::MonteCarlo {
    montecarlo::run(model, design, depth_m, o).expect("runs")
}

/// `a` and `b` agree to `rel` of `a`'s size (and to 1e-9 absolutely).
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-9
}

#[test]
fn stations_sharing_a_design_give_the_figures_of_a_run_each() {
    // The sea-water mission (TEOS-10 column, every uncertainty declared): three stations of
    // one design at different depths, one of another ballast, one of another plate (so its
    // ascent is its own), one deeper than the others of its design.
    let m = seawater();
    let model = physics::Model::new(&m);
    let d = m.design;
    let heavier = mission::Design {
        ballast_kg: d.ballast_kg + 20.0,
        ..d
    };
    let other_plate = mission::Design {
        plate_area_m2: d.plate_area_m2 + 0.1,
        ..d
    };
    let stations = [
        (d, 5133.0),
        (heavier, 4100.0),
        (d, 3000.0),
        (other_plate, 5133.0),
        (d, 3061.0),
        (heavier, 5816.0),
    ];
    let requests: Vec<montecarlo::shared::Request<'_>> = stations
        .iter()
        .map(|&(design, depth_m)| montecarlo::shared::Request {
            model: &model,
            design,
            depth_m,
        })
        .collect();
    let o = opts(4000, 5, 2);
    let shared = montecarlo::shared::run_many(&requests, &o).expect("runs");
    assert_eq!(shared.len(), stations.len());
    // The sampling noise of a median: its standard error is about 1.25 σ/√N, σ the spread
    // (p95 − p5 ≈ 3.3 σ). The shared run differs only by its quadrature nodes (a relative
    // 1e-6 where the thermocline bends the integrand): a hundred times below the noise.
    for (&(design, depth_m), s) in stations.iter().zip(&shared) {
        let a = alone(&model, &design, depth_m, &o);
        assert_eq!((s.samples, s.seed, s.landed), (a.samples, a.seed, a.landed));
        let fa = a.failure_probability;
        let fs = s.failure_probability;
        for (x, y) in [
            (fa.sinks, fs.sinks),
            (fa.descent_time, fs.descent_time),
            (fa.subsidence, fs.subsidence),
            (fa.rises, fs.rises),
            (fa.any, fs.any),
        ] {
            assert!((x - y).abs() <= 1.0 / o.samples as f64, "{x} vs {y}");
        }
        let t = a.descent_time_h.expect("lands");
        let noise = 1.25 * (t.p95 - t.p5) / 3.3 / (o.samples as f64).sqrt();
        let ts = s.descent_time_h.expect("lands");
        for (x, y) in [(t.p5, ts.p5), (t.p50, ts.p50), (t.p95, ts.p95)] {
            assert!(close(x, y, 1e-5), "{x} vs {y} at {depth_m} m");
            assert!(
                (x - y).abs() < 1e-2 * noise,
                "{x} vs {y}: not far below the noise {noise}"
            );
        }
        for (pa, ps) in [
            (a.landing_velocity_m_s, s.landing_velocity_m_s),
            (a.subsidence_mm, s.subsidence_mm),
            (a.ascent_time_h, s.ascent_time_h),
        ] {
            let (pa, ps) = (pa.expect("figure"), ps.expect("figure"));
            for (x, y) in [(pa.p5, ps.p5), (pa.p50, ps.p50), (pa.p95, ps.p95)] {
                assert!(close(x, y, 1e-5), "{x} vs {y} at {depth_m} m");
            }
        }
        assert_eq!(a.band.len(), s.band.len());
        for (ba, bs) in a.band.iter().zip(&s.band) {
            assert_eq!(
                ba.depth_m, bs.depth_m,
                "band levels at the station's own depths"
            );
            assert!(
                close(ba.time_s.p50, bs.time_s.p50, 1e-5),
                "{ba:?} vs {bs:?}"
            );
            assert!(close(ba.time_s.p95, bs.time_s.p95, 1e-5));
        }
    }
    // Alone in its group, a station's figures are a run of its own on the same nodes.
    let one = montecarlo::shared::run_many(&requests[3..4], &o).expect("runs");
    assert_eq!(one[0].descent_time_h, shared[3].descent_time_h);
    assert!(montecarlo::shared::run_many(&requests, &opts(0, 1, 1)).is_err());
}

#[test]
fn percentiles_are_those_of_the_sorted_values() {
    // Against the definition on a sorted copy, for every length up to 40 and repeated values.
    for n in 1..40usize {
        let mut v: Vec<f64> = (0..n).map(|i| ((i * 7919) % 13) as f64 * 0.5).collect();
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        let at = |p: f64| {
            let x = p * (n - 1) as f64;
            let k = x.floor() as usize;
            let hi = sorted.get(k + 1).copied().unwrap_or(sorted[k]);
            sorted[k] + (x - k as f64) * (hi - sorted[k])
        };
        let got = percentiles(&mut v).expect("values");
        assert_eq!(
            (got.p5, got.p50, got.p95),
            (at(0.05), at(0.5), at(0.95)),
            "n = {n}"
        );
    }
}
