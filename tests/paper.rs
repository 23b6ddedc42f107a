//! The paper's figures: Table 5 reproduced by the model, the sea-trial row as the model really
//! gives it, and the simulator against closed forms and the 0.02 s reference.

use lander::mission::{self, Design, Mission};
use lander::physics::{self, lander as forces};

fn default() -> Mission {
    mission::embedded()
}

/// Table 5 rows as printed in the paper (../shared/data/paper-table5-pareto.csv, copied here).
fn table5() -> Vec<(Design, f64, f64)> {
    let text = include_str!("data/paper-table5-pareto.csv");
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    rdr.records()
        .map(|r| {
            let r = r.expect("row");
            let f = |i: usize| r[i].parse::<f64>().expect("number");
            (
                Design {
                    spheres: r[0].parse().expect("spheres"),
                    ballast_kg: f(1),
                    plate_area_m2: f(2),
                },
                f(3),
                f(4),
            )
        })
        .collect()
}

fn is_sea_trial(d: &Design) -> bool {
    d.spheres == 5 && d.ballast_kg == 392.0 && d.plate_area_m2 == 0.96
}

#[test]
fn eleven_rows_of_table5_reproduce_to_one_percent() {
    let m = default();
    let rows = table5();
    assert_eq!(rows.len(), 12);
    let mut checked = 0;
    for (design, time_h, sub_mm) in rows.iter().filter(|(d, _, _)| !is_sea_trial(d)) {
        let s = physics::steady(&lander::physics::Model::new(&m), design, m.site.depth_m);
        let t = s.descent_time_h.expect("sinks");
        let d = s.subsidence_mm.expect("sinks");
        assert!(
            (t - time_h).abs() / time_h < 0.01,
            "{design:?}: T {t:.3} h vs paper {time_h}"
        );
        assert!(
            (d - sub_mm).abs() / sub_mm < 0.01,
            "{design:?}: D {d:.2} mm vs paper {sub_mm}"
        );
        checked += 1;
    }
    assert_eq!(checked, 11);
}

/// The sea-trial row (5, 392 kg, 0.96 m²) prints 1.76 h / 27.5 mm in Table 5, but those are
/// close to what the sea trial *measured* (1.85 h from the mean speed); the model itself gives
/// v = 0.580 m/s, T = 2.46 h, D = 20.4 mm (DESIGN.md §2, point 1). We test what the model gives
/// and that it is not the printed figure.
#[test]
fn sea_trial_row_is_what_the_model_gives_not_what_table5_prints() {
    let m = default();
    let (design, printed_t, printed_d) = table5()
        .into_iter()
        .find(|(d, _, _)| is_sea_trial(d))
        .expect("row present");
    assert_eq!(
        design, m.design,
        "the shipped mission's design is the sea-trial one"
    );
    let s = physics::steady(&lander::physics::Model::new(&m), &design, m.site.depth_m);
    let v = s.terminal_velocity_m_s.expect("sinks");
    let t = s.descent_time_h.expect("sinks");
    let d = s.subsidence_mm.expect("sinks");
    // The linear drag the simulation feels counts (Appendix B's sqrt(F/D_q), which drops it,
    // gives 0.5797 m/s, 2.4596 h and 20.447 mm).
    assert!((v - 0.57876).abs() < 5e-5, "v = {v}");
    assert!((t - 2.4636).abs() < 5e-4, "T = {t}");
    assert!((d - 20.418).abs() < 5e-3, "D = {d}");
    assert!((t - printed_t).abs() / printed_t > 0.3);
    assert!((d - printed_d).abs() / printed_d > 0.2);
    // Net weight in water by hand: 392·(1 − 1000/2869.69) − 26·5 − 85 = 40.40 kg.
    assert!((s.net_weight_kg - 40.3999).abs() < 1e-3);
}

/// With no linear drag the heave ODE from rest has the closed form z = v_t·τ·ln cosh(t/τ),
/// τ = M/sqrt(F·D_q), so at depth L ≫ v_t·τ the landing time is L/v_t + τ·ln 2: the
/// simulator lands after the steady estimate by exactly the acceleration transient.
#[test]
fn simulated_landing_equals_steady_time_plus_transient_closed_form() {
    let mut m = default();
    m.drag.lander_linear_n_s_m = 0.0;
    m.drag.sphere_linear_n_s_m = 0.0;
    for design in [
        m.design,
        Design {
            spheres: 4,
            ballast_kg: 557.7,
            plate_area_m2: 0.89,
        },
        Design {
            spheres: 6,
            ballast_kg: 414.0,
            plate_area_m2: 0.89,
        },
    ] {
        let heave = forces::Heave::new(&m, &design);
        let v_t = (heave.net_force_n / heave.drag.quadratic_n_s2_m2).sqrt();
        let tau_s = heave.mass_kg / (heave.net_force_n * heave.drag.quadratic_n_s2_m2).sqrt();
        let expected_s = m.site.depth_m / v_t + tau_s * std::f64::consts::LN_2;
        for descent in [
            physics::simulate(
                &lander::physics::Model::new(&m),
                &design,
                m.site.depth_m,
                10.0,
            ),
            physics::simulate_reference(
                &lander::physics::Model::new(&m),
                &design,
                m.site.depth_m,
                10.0,
            ),
        ] {
            let t = descent.outcome.landing_time_s().expect("lands");
            assert!(
                (t - expected_s).abs() / expected_s < 1e-8,
                "{design:?}: {t} s vs closed form {expected_s} s"
            );
            let v = descent.outcome.landing_velocity_m_s().expect("lands");
            assert!((v - v_t).abs() < 1e-9, "landing velocity {v} vs v_t {v_t}");
        }
    }
}

/// With the paper's linear terms the simulated landing time differs from the steady estimate
/// only by the transient (a few τ) and the small linear drag: within 1 % here.
#[test]
fn simulated_time_agrees_with_steady_estimate_within_the_transient() {
    let m = default();
    let s = physics::steady(&lander::physics::Model::new(&m), &m.design, m.site.depth_m);
    let steady_s = s.descent_time_h.expect("sinks") * 3600.0;
    let d = physics::simulate(
        &lander::physics::Model::new(&m),
        &m.design,
        m.site.depth_m,
        10.0,
    );
    let t = d.outcome.landing_time_s().expect("lands");
    assert!(t > steady_s, "starting from rest can only be slower");
    assert!((t - steady_s) / steady_s < 0.01, "{t} vs {steady_s}");
    // About 148 minutes: the paper's model is ~40 % slow for its own sea trial (~100 min).
    assert!((147.0..149.0).contains(&(t / 60.0)), "{} min", t / 60.0);
}

#[test]
fn fast_path_agrees_with_the_fixed_step_reference_to_1e6() {
    let m = default();
    for design in [
        m.design,
        Design {
            spheres: 4,
            ballast_kg: 580.0,
            plate_area_m2: 0.8,
        },
        Design {
            spheres: 6,
            ballast_kg: 380.0,
            plate_area_m2: 1.2,
        },
    ] {
        let fast = physics::simulate(
            &lander::physics::Model::new(&m),
            &design,
            m.site.depth_m,
            60.0,
        );
        let reference = physics::simulate_reference(
            &lander::physics::Model::new(&m),
            &design,
            m.site.depth_m,
            60.0,
        );
        let tf = fast.outcome.landing_time_s().expect("fast lands");
        let tr = reference.outcome.landing_time_s().expect("reference lands");
        assert!((tf - tr).abs() / tr < 1e-6, "{design:?}: {tf} vs {tr}");
        assert!(
            fast.steps * 100 < reference.steps,
            "the fast path is much shorter"
        );
        let vf = fast.outcome.landing_velocity_m_s().expect("v");
        let vr = reference.outcome.landing_velocity_m_s().expect("v");
        assert!((vf - vr).abs() < 1e-6);
    }
}

#[test]
fn series_starts_at_rest_ends_on_the_seabed_and_is_monotonic() {
    let m = default();
    let d = physics::simulate(
        &lander::physics::Model::new(&m),
        &m.design,
        m.site.depth_m,
        30.0,
    );
    let first = d.samples.first().expect("samples");
    let last = d.samples.last().expect("samples");
    assert_eq!(
        (first.t_s, first.depth_m, first.velocity_m_s),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(last.depth_m, m.site.depth_m);
    assert_eq!(Some(last.t_s), d.outcome.landing_time_s());
    assert!(
        d.samples
            .windows(2)
            .all(|w| w[1].t_s > w[0].t_s && w[1].depth_m >= w[0].depth_m)
    );
    // One sample every 30 s plus the touchdown.
    let expected = (last.t_s / 30.0).floor() as usize + 2;
    assert!(
        d.samples.len().abs_diff(expected) <= 1,
        "{} samples",
        d.samples.len()
    );
}

#[test]
fn a_floating_design_gets_a_verdict_not_a_loop() {
    let m = default();
    let floats = Design {
        spheres: 20,
        ..m.design
    };
    let a = physics::assess(&lander::physics::Model::new(&m), &floats, m.site.depth_m);
    assert!(!a.checks[0].pass);
    assert!(a.steady.terminal_velocity_m_s.is_none());
    assert!(!a.feasible());
    assert_eq!(a.failures(), 3);
    let d = physics::simulate(
        &lander::physics::Model::new(&m),
        &floats,
        m.site.depth_m,
        1.0,
    );
    assert_eq!(d.outcome, physics::Outcome::DoesNotSink);
    let d = physics::simulate_reference(
        &lander::physics::Model::new(&m),
        &floats,
        m.site.depth_m,
        1.0,
    );
    assert_eq!(d.outcome, physics::Outcome::DoesNotSink);
}

#[test]
fn a_nearly_neutral_design_times_out_cleanly() {
    let mut m = default();
    m.simulation.max_time_h = 1.0;
    // 6 spheres and 370 kg: 0.06 kg net weight, about 64 h to the seabed.
    let slow = Design {
        spheres: 6,
        ballast_kg: 370.0,
        plate_area_m2: 0.96,
    };
    let d = physics::simulate(
        &lander::physics::Model::new(&m),
        &slow,
        m.site.depth_m,
        60.0,
    );
    match d.outcome {
        physics::Outcome::TimedOut { time_s, depth_m } => {
            assert!(time_s >= 3600.0 && depth_m > 0.0 && depth_m < m.site.depth_m);
        }
        other => panic!("expected a time-out, got {other:?}"),
    }
}

#[test]
fn warnings_flag_plates_outside_the_fit_and_designs_outside_the_search_space() {
    let m = default();
    let wide = Design {
        plate_area_m2: 1.5,
        ..m.design
    };
    let a = physics::assess(&lander::physics::Model::new(&m), &wide, m.site.depth_m);
    assert_eq!(a.warnings.len(), 2);
    assert!(a.warnings[0].to_string().contains("outside the drag fit"));
    assert!(
        physics::assess(&lander::physics::Model::new(&m), &m.design, m.site.depth_m)
            .warnings
            .is_empty()
    );
}

#[test]
fn margins_are_signed_distances_to_the_limits() {
    let m = default();
    let a = physics::assess(&lander::physics::Model::new(&m), &m.design, m.site.depth_m);
    let [sinks, time, sub] = a.checks;
    assert_eq!(sinks.margin, sinks.value);
    assert!((time.margin.expect("m") - (3.0 - time.value.expect("v"))).abs() < 1e-12);
    assert!((sub.margin.expect("m") - (45.0 - sub.value.expect("v"))).abs() < 1e-12);
    let heavy = Design {
        spheres: 4,
        ballast_kg: 580.0,
        plate_area_m2: 0.8,
    };
    let a = physics::assess(&lander::physics::Model::new(&m), &heavy, m.site.depth_m);
    assert!(!a.checks[2].pass && a.checks[2].margin.expect("m") < 0.0);
}

#[test]
fn model_fingerprint_changes_with_the_model_not_the_design() {
    let m = default();
    let mut other_design = m.clone();
    other_design.design.spheres = 4;
    assert_eq!(m.model_fingerprint(), other_design.model_fingerprint());
    let mut other_model = m.clone();
    other_model.drag.scale = 0.56;
    assert_ne!(m.model_fingerprint(), other_model.model_fingerprint());
    assert_eq!(m.model_fingerprint().len(), 16);
}

/// Appendix B's terminal velocity `sqrt(F_net / D_q)` leaves out the linear drag; `lander`
/// solves `D_q·v² + D_l·v = F_net` (the speed at which the simulated descent stops
/// accelerating). Over Table 5's twelve designs the two differ by the figures the model chapter
/// quotes (`cargo test --test paper appendix_b -- --nocapture` prints them).
#[test]
fn appendix_b_velocity_differs_from_the_linear_drag_root_by_the_documented_amount() {
    let m = default();
    let model = lander::physics::Model::new(&m);
    let mut diffs = Vec::new();
    for (design, _, _) in table5() {
        let s = physics::steady(&model, &design, m.site.depth_m);
        let v = s.terminal_velocity_m_s.expect("sinks");
        let v_b = (s.net_force_n / s.drag.quadratic_n_s2_m2).sqrt();
        let t = physics::descent::descent_time_h(m.site.depth_m, v);
        let t_b = physics::descent::descent_time_h(m.site.depth_m, v_b);
        diffs.push(((v - v_b) / v_b, (t - t_b) / t_b, design));
    }
    let (lo, hi) = diffs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), d| {
            (a.min(d.0.abs()), b.max(d.0.abs()))
        });
    let sign = diffs.iter().map(|d| d.0.signum()).sum::<f64>();
    let t_hi = diffs.iter().map(|d| d.1.abs()).fold(0.0, f64::max);
    println!(
        "v (linear drag included) vs sqrt(F/D_q): {:.2}–{:.2} % ({}), T by at most {:.2} %",
        100.0 * lo,
        100.0 * hi,
        if sign > 0.0 { "faster" } else { "slower" },
        100.0 * t_hi
    );
    // docs/src/model.md: 0.06–0.26 % slower, the descent time as much longer.
    assert!(diffs.iter().all(|d| d.0 < 0.0), "the linear drag slows");
    assert!(hi < 0.003 && lo > 0.0005, "{lo} {hi}");
}
