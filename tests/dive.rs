//! The whole dive: sea water, and the paper's figures left untouched by it.

mod common;

use lander::mission::{self, Mission};
use lander::physics::{self, dive, water};

const SEAWATER: &str = include_str!("../missions/western-pacific-2021-seawater.toml");

fn seawater() -> Mission {
    mission::parse(SEAWATER, "seawater.toml").expect("the shipped sea-water mission is valid")
}

#[test]
fn seawater_mission_is_the_default_plus_water_and_buoyancy() {
    let sea = seawater();
    let paper = mission::embedded();
    assert_eq!(sea.lander, paper.lander);
    assert_eq!(sea.drag, paper.drag);
    assert_eq!(sea.design, paper.design);
    assert_eq!(sea.site, paper.site);
    assert!(!dive::is_paper_model(&sea));
    assert!(dive::is_paper_model(&paper));
    assert_ne!(sea.model_fingerprint(), paper.model_fingerprint());
}

#[test]
fn default_tables_leave_the_fingerprint_and_figures_unchanged() {
    let paper = mission::embedded();
    let explicit = format!(
        "{}\n[water]\nmodel = \"constant\"\n\n[buoyancy]\n",
        mission::load::EMBEDDED_DEFAULT
    );
    let m = mission::parse(&explicit, "explicit.toml").expect("valid");
    assert_eq!(m.model_fingerprint(), paper.model_fingerprint());
    assert_eq!(
        physics::steady(&lander::physics::Model::new(&m), &m.design, 5133.0),
        physics::steady(&lander::physics::Model::new(&paper), &paper.design, 5133.0)
    );
}

#[test]
fn profile_density_is_realistic_sea_water() {
    let sea = seawater();
    let c = water::column(&sea);
    let top = c.density_kg_m3(0.0);
    let bottom = c.density_kg_m3(5133.0);
    // Warm tropical surface water ~1021-1023, abyssal water at 5 km ~1050-1052 (in situ).
    assert!((1020.5..1023.5).contains(&top), "{top}");
    assert!((1049.0..1053.0).contains(&bottom), "{bottom}");
    // Stable column: in-situ density never decreases with depth.
    let mut last = 0.0;
    for i in 0..=5133 {
        let rho = c.density_kg_m3(f64::from(i));
        assert!(rho >= last - 1e-9, "density falls at {i} m");
        last = rho;
    }
}

#[test]
fn seawater_descent_simulation_agrees_with_the_column_integral() {
    let sea = seawater();
    let s = dive::dive_steady(&lander::physics::Model::new(&sea), &sea.design, 5133.0);
    let steady_s = s.steady.descent_time_h.expect("sinks") * 3600.0;
    let d = physics::simulate(
        &lander::physics::Model::new(&sea),
        &sea.design,
        5133.0,
        10.0,
    );
    let sim_s = d.outcome.landing_time_s().expect("lands");
    // The simulation starts from rest: it lags the steady integral by the transient only
    // (a few tens of seconds at most at this low speed), never leads it.
    assert!(
        sim_s > steady_s && sim_s - steady_s < 60.0,
        "{sim_s} vs {steady_s}"
    );
    let v = d.outcome.landing_velocity_m_s().expect("lands");
    let vt = s.steady.terminal_velocity_m_s.expect("sinks");
    assert!((v - vt).abs() / vt < 5e-3, "{v} vs {vt}");
}

#[test]
fn adaptive_and_reference_integrators_agree_in_a_water_column() {
    let sea = seawater();
    let depth = 5133.0;
    let a = physics::simulate(&lander::physics::Model::new(&sea), &sea.design, depth, 10.0);
    let r =
        physics::simulate_reference(&lander::physics::Model::new(&sea), &sea.design, depth, 10.0);
    let (ta, tr) = (
        a.outcome.landing_time_s().expect("lands"),
        r.outcome.landing_time_s().expect("lands"),
    );
    assert!((ta - tr).abs() < 1e-5, "{ta} vs {tr}");
}

#[test]
fn sea_water_makes_the_sea_trial_design_lighter_and_slower() {
    let sea = seawater();
    let paper = mission::embedded();
    let ps = physics::assess(&lander::physics::Model::new(&paper), &paper.design, 5133.0);
    let ss = physics::assess(&lander::physics::Model::new(&sea), &sea.design, 5133.0);
    assert!(ss.steady.net_weight_kg < ps.steady.net_weight_kg - 20.0);
    assert!(ss.steady.descent_time_h > ps.steady.descent_time_h);
    // The least net weight is at the seabed, where the water is densest.
    let d = dive::dive_steady(&lander::physics::Model::new(&sea), &sea.design, 5133.0);
    assert_eq!(d.min_net_weight_depth_m, 5133.0);
    assert!(d.surface_net_weight_kg > d.steady.net_weight_kg);
}

#[test]
fn ballast_only_density_effect_is_the_ballast_weight_in_water() {
    // Without displaced volumes only the ballast's weight in water changes with density.
    let mut sea = seawater();
    sea.buoyancy = Default::default();
    let paper = mission::embedded();
    let d = dive::dive_steady(&lander::physics::Model::new(&sea), &sea.design, 5133.0);
    let rho = d.seabed_density_kg_m3;
    let expected = physics::lander::net_weight_kg(&paper, &paper.design)
        - sea.design.ballast_kg * (rho - 1000.0) / sea.lander.ballast_density_kg_m3;
    assert!((d.seabed_net_weight_kg - expected).abs() < 1e-9);
}

#[test]
fn simulate_json_reports_the_water() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/missions/western-pacific-2021-seawater.toml"
    );
    let (code, out, err) = common::run(&["simulate", path, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["water_model"], "TEOS-10 profile");
    assert_eq!(v["min_net_weight_depth_m"], 5133.0);
    let top = v["surface_density_kg_m3"].as_f64().expect("number");
    assert!(top > 1020.0);
    let (code, _, err) = common::run(&["simulate", path, "--depth", "6000"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--depth = 6000") && err.contains("water.depth_m"),
        "{err}"
    );
}

/// The README's sea-water table: every row recomputed from the library.
#[test]
fn readme_seawater_table_and_capture_match_the_model() {
    // The chapter marks the figures it quotes (`<!--f NAME-->174.36<!--/f-->`, each checked
    // against its command by the docs test); the rows are compared without the marks.
    let readme = common::without_figure_marks(include_str!("../docs/src/whole-dive.md"));
    let readme = readme.as_str();
    let sea = seawater();
    let paper = mission::embedded();
    let landing = |m: &Mission, d: &lander::mission::Design| match physics::simulate(
        &lander::physics::Model::new(m),
        d,
        5133.0,
        60.0,
    )
    .outcome
    {
        physics::Outcome::Landed { time_s, .. } => format!("{:.2} h", time_s / 3600.0),
        physics::Outcome::Stalled { depth_m, .. } => format!("stops at {depth_m:.0} m"),
        other => format!("{other:?}"),
    };
    let table = include_str!("data/paper-table5-pareto.csv");
    let mut rows = 0;
    for line in table.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse().expect("num"))
            .collect();
        let d = lander::mission::Design {
            spheres: f[0] as u32,
            ballast_kg: f[1],
            plate_area_m2: f[2],
        };
        let row = format!(
            "| {} | {:.1} | {:.2} | {:.2} | {:.2} | {} | {} |",
            d.spheres,
            d.ballast_kg,
            d.plate_area_m2,
            physics::steady(&lander::physics::Model::new(&paper), &d, 5133.0).net_weight_kg,
            physics::steady(&lander::physics::Model::new(&sea), &d, 5133.0).net_weight_kg,
            landing(&paper, &d),
            landing(&sea, &d)
        );
        assert!(readme.contains(&row), "README lacks {row}");
        rows += 1;
    }
    assert_eq!(rows, 12);
    // The capture of `lander simulate missions/western-pacific-2021-seawater.toml`.
    let (code, out, _) = common::run(&["simulate", "missions/western-pacific-2021-seawater.toml"]);
    assert_eq!(code, 0);
    assert!(readme.contains(&out), "README lacks the capture:\n{out}");
    // Volumes set to 0: the ballast alone, 7.0 kg lighter and 2.65 h.
    let mut ballast_only = seawater();
    ballast_only.buoyancy.sphere_volume_m3 = 0.0;
    ballast_only.buoyancy.frame_volume_m3 = 0.0;
    let d = dive::dive_steady(
        &lander::physics::Model::new(&ballast_only),
        &ballast_only.design,
        5133.0,
    );
    let lighter = physics::steady(&lander::physics::Model::new(&paper), &paper.design, 5133.0)
        .net_weight_kg
        - d.seabed_net_weight_kg;
    assert!(readme.contains(&format!("{lighter:.1} kg lighter at the seabed")));
    assert!(readme.contains(&format!(
        "lands after {}.",
        landing(&ballast_only, &ballast_only.design)
    )));
}

#[test]
fn simulate_json_has_the_ascent_and_the_surfacing_time() {
    let (code, out, err) = common::run(&["simulate", "--format", "json", "--release-after", "3"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let va = v["ascent_velocity_m_s"].as_f64().expect("number");
    let ta = v["ascent_time_h"].as_f64().expect("number");
    // 215 kg of lift against 1178 N·s²/m² of drag: about 1.34 m/s, 5133 m in about 1.07 h.
    assert!(
        (va - (215.0_f64 * 9.8 / 1178.1).sqrt()).abs() < 0.01,
        "{va}"
    );
    assert!((ta - 5133.0 / va / 3600.0).abs() < 0.01, "{ta}");
    let landing = v["simulated_descent_time_h"].as_f64().expect("number");
    let surfacing = v["surfacing_time_h"].as_f64().expect("number");
    assert!((surfacing - (landing + 3.0 + ta)).abs() < 1e-9);
    assert_eq!(v["release_after_h"], 3.0);
    // Without a plan there is no surfacing time.
    let (_, out, _) = common::run(&["simulate", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["surfacing_time_h"].is_null());
    assert!(v["ascent_time_h"].is_number());
}

#[test]
fn readme_ascent_lines_match_the_command() {
    let readme = include_str!("../docs/src/whole-dive.md");
    let (code, out, _) = common::run(&["simulate", "--release-after", "2"]);
    assert_eq!(code, 0);
    for prefix in ["Ascent after release", "Surfaces"] {
        let line = out
            .lines()
            .find(|l| l.starts_with(prefix))
            .expect("line in output");
        assert!(readme.contains(line), "README lacks {line}");
    }
}

#[test]
fn dropped_hardware_slows_the_ascent() {
    let mut m = mission::embedded();
    let light =
        lander::physics::ascent::ascent(&lander::physics::Model::new(&m), &m.design, 5133.0);
    m.ascent.dropped_hardware_mass_kg = 30.0;
    m.ascent.dropped_hardware_weight_in_water_kg = 26.0;
    let heavy =
        lander::physics::ascent::ascent(&lander::physics::Model::new(&m), &m.design, 5133.0);
    assert!((light.lift_at_seabed_kg - heavy.lift_at_seabed_kg - 26.0).abs() < 1e-9);
    assert!(heavy.time_h > light.time_h);
}

#[test]
fn ascent_in_sea_water_matches_its_simulation() {
    let sea = seawater();
    let a =
        lander::physics::ascent::ascent(&lander::physics::Model::new(&sea), &sea.design, 5133.0);
    let sim = lander::physics::ascent::simulate_ascent(
        &lander::physics::Model::new(&sea),
        &sea.design,
        5133.0,
        60.0,
    );
    let t = sim.outcome.landing_time_s().expect("surfaces") / 3600.0;
    let q = a.time_h.expect("rises");
    assert!((t - q).abs() / t < 2e-4, "{t} vs {q}");
    // Denser deep water lifts the spheres and frame more: faster leaving the seabed.
    let v_top = sim.outcome.landing_velocity_m_s().expect("surfaces");
    assert!(a.velocity_m_s.expect("rises") > v_top);
}

/// The current at depth `z` from the mission's profile, (east, north) m/s, interpolated the
/// way the docs say: linearly in components.
fn current_at(m: &Mission, z: f64) -> (f64, f64) {
    let c = &m.current;
    let i = c
        .depth_m
        .windows(2)
        .position(|w| z <= w[1])
        .unwrap_or(c.depth_m.len() - 2);
    let u = ((z - c.depth_m[i]) / (c.depth_m[i + 1] - c.depth_m[i])).clamp(0.0, 1.0);
    let comp = |k: usize| {
        let (s, d) = (c.speed_m_s[k], c.toward_deg[k].to_radians());
        (s * d.sin(), s * d.cos())
    };
    let (a, b) = (comp(i), comp(i + 1));
    (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1))
}

#[test]
fn drift_agrees_with_the_current_integrated_along_the_simulated_descent() {
    let sea = seawater();
    let p = lander::plan::plan(
        &lander::physics::Model::new(&sea),
        &sea.design,
        5133.0,
        None,
    );
    let drift = p.drift.expect("the sea-water mission has a current");
    // Integrate the current over the full simulation's time series (1 s samples).
    let d = physics::simulate(&lander::physics::Model::new(&sea), &sea.design, 5133.0, 1.0);
    let (mut east, mut north) = (0.0, 0.0);
    for w in d.samples.windows(2) {
        let dt = w[1].t_s - w[0].t_s;
        let (e0, n0) = current_at(&sea, w[0].depth_m);
        let (e1, n1) = current_at(&sea, w[1].depth_m);
        east += 0.5 * dt * (e0 + e1);
        north += 0.5 * dt * (n0 + n1);
    }
    let sim = (
        east.hypot(north),
        east.atan2(north).to_degrees().rem_euclid(360.0),
    );
    let got = (drift.landing.distance_m(), drift.landing.bearing_deg());
    assert!((sim.0 - got.0).abs() < 2.0, "{sim:?} vs {got:?}");
    assert!((sim.1 - got.1).abs() < 0.5, "{sim:?} vs {got:?}");
    // The same for the ascent.
    let a = lander::physics::ascent::simulate_ascent(
        &lander::physics::Model::new(&sea),
        &sea.design,
        5133.0,
        1.0,
    );
    let (mut east, mut north) = (0.0, 0.0);
    for w in a.samples.windows(2) {
        let dt = w[1].t_s - w[0].t_s;
        let (e0, n0) = current_at(&sea, w[0].depth_m);
        let (e1, n1) = current_at(&sea, w[1].depth_m);
        east += 0.5 * dt * (e0 + e1);
        north += 0.5 * dt * (n0 + n1);
    }
    let up = drift.surfacing.expect("rises");
    assert!((east.hypot(north) - up.distance_m()).abs() < 1.0);
}

#[test]
fn simulate_json_has_the_drift() {
    let (code, out, err) = common::run(&[
        "simulate",
        "missions/western-pacific-2021-seawater.toml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let d = v["landing_offset_m"].as_f64().expect("number");
    let b = v["landing_bearing_deg"].as_f64().expect("number");
    let s = v["surfacing_offset_m"].as_f64().expect("number");
    // A westward surface current and south-westward deep flow: lands a few hundred metres
    // to the south-west, surfaces further on.
    assert!(d > 100.0 && d < 2000.0, "{d}");
    assert!((180.0..280.0).contains(&b), "{b}");
    assert!(s > 10.0 && s < d, "{s}");
    // No current profile: no drift figures rather than a made-up zero.
    let (_, out, _) = common::run(&["simulate", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["landing_offset_m"].is_null());
}

#[test]
fn readme_drift_lines_match_the_command() {
    let readme = include_str!("../docs/src/whole-dive.md");
    let (_, out, _) = common::run(&["simulate", "missions/western-pacific-2021-seawater.toml"]);
    let lines: Vec<&str> = out.lines().collect();
    let i = lines
        .iter()
        .position(|l| l.starts_with("Drift"))
        .expect("drift line");
    let block = format!("{}\n{}\n", lines[i], lines[i + 1]);
    assert!(readme.contains(&block), "README lacks {block}");
}

#[test]
fn check_judges_the_sea_water_design_by_its_column() {
    let (code, out, _) = common::run(&["check", "missions/western-pacific-2021-seawater.toml"]);
    // 4.17 h through sea water: the time check fails (exit 1); the least net weight is +7.6 kg.
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("✗ FAIL  descent time"), "{out}");
    assert!(out.contains("7.6 kg > 0.0 kg"), "{out}");
    let (code, _, _) = common::run(&[
        "check",
        "missions/western-pacific-2021-seawater.toml",
        "--spheres",
        "4",
        "--ballast",
        "510",
        "--plate",
        "0.83",
    ]);
    assert_eq!(code, 0);
}
