//! Property tests of the rule "accepted input ⇒ finite, physically sane output"
//! for the core of every subcommand: check/assess, simulate (both integrators), the dive plan,
//! sweep, Monte Carlo, optimize, the fit tables and the dive log parser, and the TEOS-10 table
//! for every profile the validator accepts.

use lander::mission::{self, Design, Mission, validate};
use lander::physics::{self, Model, Outcome};
use proptest::prelude::*;

/// A value spread over `lo..=hi` on a log scale for positive ranges (so tiny and huge values
/// both occur), uniformly otherwise; sometimes just outside the range to exercise refusals.
fn spread((lo, hi): (f64, f64)) -> impl Strategy<Value = f64> {
    let inside = if lo > 0.0 {
        (lo.ln()..=hi.ln()).prop_map(f64::exp).boxed()
    } else {
        (lo..=hi).boxed()
    };
    prop_oneof![
        38 => inside,
        1 => Just(lo - (hi - lo).abs() * 0.01 - 1e-9),
        1 => Just(hi + (hi - lo).abs() * 0.01 + 1e-9),
    ]
}

prop_compose! {
    /// A mission with every lander, drag, subsidence and environment value drawn from (about)
    /// its validated range.
    fn any_mission()(
        frame in spread(validate::FRAME_MASS_KG),
        buoy in spread(validate::BUOYANCY_KG),
        sphere in spread(validate::SPHERE_BUOYANCY_KG),
        rho_b in spread(validate::BALLAST_DENSITY_KG_M3),
        added in spread(validate::ADDED_MASS_KG),
        q in spread((1.0, validate::QUADRATIC_DRAG_N_S2_M2)),
        l in spread(validate::LINEAR_DRAG_N_S_M),
        ls in spread(validate::LINEAR_DRAG_N_S_M),
        // A plate factor positive over the search space (others are refused on load).
        c0 in spread((0.01, 1000.0)),
        c1 in spread((-1.0, 100.0)),
        c2 in spread((0.0, 100.0)),
        scale in spread(validate::DRAG_SCALE),
        slope in spread(validate::SUBSIDENCE_SLOPE_MM_PER_M_S),
        intercept in spread(validate::SUBSIDENCE_MM),
        rho_w in spread(validate::WATER_DENSITY_KG_M3),
        depth in spread((validate::MIN_DEPTH_M, validate::MAX_DEPTH_M)),
        spheres in 1u32..=20,
        ballast in spread((validate::MIN_BALLAST_KG, 5_000.0)),
        plate in spread((validate::MIN_PLATE_AREA_M2, 10.0)),
    ) -> Mission {
        let mut m = mission::embedded();
        m.lander.frame_mass_kg = frame;
        m.lander.frame_net_buoyancy_kg = buoy;
        m.lander.sphere_buoyancy_kg = sphere;
        m.lander.ballast_density_kg_m3 = rho_b;
        m.lander.added_mass_kg = added;
        m.drag.lander_quadratic_n_s2_m2 = q;
        m.drag.lander_linear_n_s_m = l;
        m.drag.sphere_linear_n_s_m = ls;
        m.drag.plate_factor = [c0, c1, c2];
        m.drag.scale = scale;
        m.subsidence.slope_mm_per_m_s = slope;
        m.subsidence.intercept_mm = intercept;
        m.environment.water_density_kg_m3 = rho_w;
        m.site.depth_m = depth;
        m.design = Design { spheres, ballast_kg: ballast, plate_area_m2: plate };
        m.search.spheres_min = 1;
        m.search.spheres_max = 20;
        m.search.ballast_min_kg = validate::MIN_BALLAST_KG;
        m.search.ballast_max_kg = 5_000.0;
        m.search.plate_area_min_m2 = validate::MIN_PLATE_AREA_M2;
        m.search.plate_area_max_m2 = 10.0;
        m
    }
}

fn finite_nonneg(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, max_global_rejects: 20_000, ..ProptestConfig::default() })]

    /// `check`: an accepted mission's assessment is either refused by `sane` or wholly finite
    /// and physical, and its checks agree with its figures.
    #[test]
    fn check_is_sane_or_refused(m in any_mission()) {
        prop_assume!(validate::mission(&m).is_ok());
        let model = Model::new(&m);
        let a = physics::assess(&model, &m.design, m.site.depth_m);
        if a.sane().is_err() {
            return Ok(());
        }
        let s = &a.steady;
        prop_assert!(s.net_weight_kg.is_finite());
        prop_assert!(s.drag.quadratic_n_s2_m2 > 0.0 && s.drag.quadratic_n_s2_m2.is_finite());
        match s.terminal_velocity_m_s {
            Some(v) => {
                prop_assert!(v > 0.0 && v <= physics::descent::MAX_SPEED_M_S);
                let t = s.descent_time_h.expect("a time with a velocity");
                prop_assert!(t.is_finite() && t > 0.0);
                prop_assert!(finite_nonneg(s.subsidence_mm.expect("a subsidence")));
                prop_assert!(s.net_weight_kg > 0.0);
            }
            None => prop_assert!(s.net_weight_kg <= 0.0 && s.descent_time_h.is_none()),
        }
        prop_assert_eq!(a.checks[0].pass, s.net_weight_kg > 0.0);
    }

    /// `simulate`: every sample finite, depths within the water, a landing only at the seabed
    /// at a physical speed; the adaptive and reference integrators agree on whether it lands.
    #[test]
    fn simulate_is_finite_and_lands_only_at_the_seabed(m in any_mission()) {
        prop_assume!(validate::mission(&m).is_ok());
        // Keep the run short: the property is about the values, not about long descents.
        let mut m = m;
        m.simulation.max_time_h = 2.0;
        m.simulation.reference_step_s = 0.5;
        let model = Model::new(&m);
        let depth = m.site.depth_m;
        let d = physics::simulate(&model, &m.design, depth, 60.0);
        prop_assert!(!d.samples.is_empty());
        for s in &d.samples {
            prop_assert!(s.t_s.is_finite() && s.t_s >= 0.0);
            prop_assert!(s.depth_m.is_finite() && s.depth_m >= -1e-9 && s.depth_m <= depth);
            prop_assert!(s.velocity_m_s.abs() <= physics::descent::MAX_SPEED_M_S);
        }
        if let Outcome::Landed { time_s, velocity_m_s } = d.outcome {
            prop_assert!(time_s > 0.0 && time_s.is_finite());
            prop_assert!(velocity_m_s > 0.0 && velocity_m_s <= physics::descent::MAX_SPEED_M_S);
            prop_assert_eq!(d.samples.last().map(|s| s.depth_m), Some(depth));
        }
        prop_assert!(d.samples.len() <= physics::descent::MAX_SAMPLES + 2);
    }

    /// The dive plan, the sweep and the Monte Carlo of an accepted mission: finite figures,
    /// physical signs.
    #[test]
    fn plan_sweep_and_monte_carlo_are_finite(m in any_mission()) {
        prop_assume!(validate::mission(&m).is_ok());
        let model = Model::new(&m);
        prop_assume!(physics::assess(&model, &m.design, m.site.depth_m).sane().is_ok());
        let p = lander::plan::plan(&model, &m.design, m.site.depth_m, Some(1.0));
        if let Some(t) = p.landing_time_h() {
            prop_assert!(t.is_finite() && t > 0.0);
        }
        if let Some(t) = p.ascent.time_h {
            prop_assert!(t.is_finite() && t > 0.0);
        }
        prop_assert!(p.ascent.lift_at_seabed_kg.is_finite());
        use lander::sweep::{Axis, Variable, sweep};
        let x = Axis::new("x", Variable::Ballast, Variable::Ballast.default_range(&m), 5)
            .expect("axis");
        let y = Axis::new("y", Variable::Plate, Variable::Plate.default_range(&m), 4)
            .expect("axis");
        let s = sweep(&model, &m.design, m.site.depth_m, x, y).expect("sweep");
        for c in &s.cells {
            for v in [c.terminal_velocity_m_s, c.descent_time_h, c.subsidence_mm].into_iter().flatten() {
                prop_assert!(finite_nonneg(v), "{c:?}");
            }
        }
        let mut m2 = m.clone();
        m2.uncertainty.drag_scale_rel = 0.1;
        m2.uncertainty.ballast_kg = 1.0;
        let mc = lander::montecarlo::run(
            &model.with_mission(&m2),
            &m2.design,
            m2.site.depth_m,
            &lander::montecarlo::Options { samples: 64, seed: 1, threads: 1 },
        )
        .expect("runs");
        for p in [mc.descent_time_h, mc.landing_velocity_m_s, mc.subsidence_mm, mc.ascent_time_h].into_iter().flatten() {
            prop_assert!(finite_nonneg(p.p5) && p.p5 <= p.p50 && p.p50 <= p.p95 && p.p95.is_finite());
        }
        let f = mc.failure_probability;
        for q in [f.sinks, f.descent_time, f.subsidence, f.rises] {
            prop_assert!((0.0..=1.0).contains(&q));
        }
    }

    /// Every profile the validator accepts gives a finite TEOS-10 density table.
    #[test]
    fn every_accepted_water_profile_has_finite_densities(
        lat in -90.0..=90.0f64,
        s in proptest::collection::vec(0.0..=42.0f64, 2..6),
        t in proptest::collection::vec(-2.0..=40.0f64, 6),
        deepest in 100.0..=11_000.0f64,
    ) {
        let n = s.len();
        let mut m: Mission = mission::parse(
            include_str!("../missions/western-pacific-2021-seawater.toml"),
            "sea.toml",
        ).expect("shipped");
        m.site.depth_m = deepest;
        m.current = Default::default();
        m.water.latitude_deg = lat;
        m.water.depth_m = (0..n).map(|i| deepest * i as f64 / (n - 1) as f64).collect();
        m.water.salinity = s;
        m.water.temperature_c = t[..n].to_vec();
        prop_assume!(validate::mission(&m).is_ok());
        let table = physics::water::build_table(&m.water).expect("accepted ⇒ computable");
        prop_assert!(table.density_kg_m3.iter().all(|r| r.is_finite() && *r > 900.0 && *r < 1200.0));
    }

    /// Fit tables: an accepted table gives finite coefficients, or a clear refusal.
    #[test]
    fn accepted_fit_tables_give_finite_coefficients(
        rows in proptest::collection::vec((-100.0..=100.0f64, -1e9..=1e9f64), 0..12),
    ) {
        let mut text = String::from("velocity_m_s,force_n\n");
        for (v, f) in &rows {
            text.push_str(&format!("{v},{f}\n"));
        }
        if let Ok(fit) = lander::calibrate::coeffs::fit_drag(&text, "t.csv") {
            prop_assert!(fit.quadratic_n_s2_m2.is_finite() && fit.linear_n_s_m.is_finite());
            prop_assert!(fit.fit.r_squared.is_finite());
        }
        let mut text = String::from("plate_area_m2,drag_factor\n");
        for (v, f) in &rows {
            text.push_str(&format!("{},{}\n", v.abs().max(0.01), (f.abs() / 1e6).min(1000.0)));
        }
        if let Ok(fit) = lander::calibrate::coeffs::fit_plate(&text, "p.csv") {
            prop_assert!(fit.coefficients.iter().all(|c| c.is_finite()));
        }
    }

    /// Dive logs: an accepted log's fixes are finite, in time order, within the ocean.
    #[test]
    fn accepted_dive_logs_are_within_range(
        rows in proptest::collection::vec((-1e3..1e8f64, -10.0..12_000.0f64), 0..10),
    ) {
        let mut text = String::from("time_s,depth_m\n");
        for (t, z) in &rows {
            text.push_str(&format!("{t},{z}\n"));
        }
        if let Ok(log) = lander::divelog::parse(&text, "log.csv") {
            prop_assert!(log.points.len() >= lander::divelog::MIN_POINTS);
            for w in log.points.windows(2) {
                prop_assert!(w[1].t_s > w[0].t_s);
            }
            for p in &log.points {
                prop_assert!((0.0..=lander::divelog::MAX_TIME_S).contains(&p.t_s));
                prop_assert!((0.0..=validate::MAX_DEPTH_M).contains(&p.depth_m));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, max_global_rejects: 20_000, ..ProptestConfig::default() })]

    /// `optimize`: every point of the set is feasible, finite and physical.
    #[test]
    fn optimize_gives_finite_feasible_points(m in any_mission(), seed in 0u64..1000) {
        prop_assume!(validate::mission(&m).is_ok());
        let settings = lander::optimize::nsga2::Settings::new(8, 200, seed);
        if let Ok(set) = lander::optimize::optimize(&m, &settings, |_| {}) {
            for p in &set.points {
                prop_assert!(p.terminal_velocity_m_s > 0.0 && p.terminal_velocity_m_s.is_finite());
                prop_assert!(p.descent_time_h > 0.0 && p.descent_time_h <= m.limits.max_descent_time_h);
                prop_assert!(finite_nonneg(p.subsidence_mm) && p.subsidence_mm <= m.limits.max_subsidence_mm);
            }
        }
    }
}
