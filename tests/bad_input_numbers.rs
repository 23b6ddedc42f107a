//! Bad numbers: every mission value and every override has a physical range,
//! checked on load for the whole file, and a result that is not finite and sane is refused.

mod common;
use common::{default_text, run};

/// Writes `text` as a mission file and runs `lander ARGS... FILE`.
fn run_text(args: &[&str], text: &str) -> (i32, String, String) {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).expect("write");
    let mut all: Vec<&str> = args.to_vec();
    all.push(path.to_str().expect("utf8"));
    run(&all)
}

fn replaced(from: &str, to: &str) -> String {
    let text = default_text();
    assert!(text.contains(from), "fixture: {from}");
    text.replacen(from, to, 1)
}

/// Exit 2, nothing on stdout, one line on stderr holding every fragment.
fn refused((code, out, err): (i32, String, String), fragments: &[&str]) {
    assert_eq!(code, 2, "exit code; stdout: {out} stderr: {err}");
    assert!(out.is_empty(), "stdout should be empty: {out}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for f in fragments {
        assert!(err.contains(f), "missing {f:?} in: {err}");
    }
}

#[test]
fn a_subsidence_law_that_goes_negative_is_refused() {
    for cmd in ["check", "simulate", "optimize"] {
        refused(
            run_text(
                &[cmd],
                &replaced("intercept_mm = 2.65", "intercept_mm = -1000"),
            ),
            &["subsidence.intercept_mm = -1000", "[0, 10000] mm"],
        );
    }
    refused(
        run_text(
            &["check"],
            &replaced("slope_mm_per_m_s = 30.7", "slope_mm_per_m_s = -30.7"),
        ),
        &["subsidence.slope_mm_per_m_s = -30.7"],
    );
}

#[test]
fn huge_masses_and_buoyancies_are_refused() {
    for (from, to, key) in [
        (
            "sphere_buoyancy_kg = 26.0",
            "sphere_buoyancy_kg = 1e308",
            "lander.sphere_buoyancy_kg",
        ),
        (
            "frame_net_buoyancy_kg = 85.0",
            "frame_net_buoyancy_kg = -1e308",
            "lander.frame_net_buoyancy_kg",
        ),
        (
            "frame_mass_kg = 211.0",
            "frame_mass_kg = 1e308",
            "lander.frame_mass_kg",
        ),
        (
            "added_mass_kg = 4103.5",
            "added_mass_kg = 1e308",
            "lander.added_mass_kg",
        ),
        (
            "ballast_density_kg_m3 = 2869.69",
            "ballast_density_kg_m3 = 1e-300",
            "lander.ballast_density_kg_m3",
        ),
    ] {
        refused(run_text(&["check"], &replaced(from, to)), &[key, "kg"]);
    }
}

#[test]
fn a_vanishing_drag_scale_is_refused() {
    refused(
        run_text(&["simulate"], &replaced("scale = 1.0", "scale = 1e-300")),
        &["drag.scale = 1e-300", "[0.01, 10]"],
    );
}

#[test]
fn a_denormal_depth_is_refused() {
    refused(
        run(&["simulate", "--depth", "5e-324"]),
        &["--depth = 5e-324", "[1, 11000] m"],
    );
    refused(
        run_text(&["check"], &replaced("depth_m = 5133.0", "depth_m = 1e-20")),
        &["site.depth_m = 1e-20", "[1, 11000] m"],
    );
}

#[test]
fn extra_plate_factor_coefficients_are_refused() {
    refused(
        run_text(
            &["check"],
            &replaced(
                "plate_factor = [9.92, -23.17, 14.29]",
                "plate_factor = [9.92, -23.17, 14.29, 3.0]",
            ),
        ),
        &["drag.plate_factor", "4 coefficients", "exactly 3"],
    );
}

#[test]
fn the_whole_file_is_validated_on_load() {
    // `check` and `simulate` never run the optimiser, yet refuse its impossible settings.
    for cmd in ["check", "simulate"] {
        refused(
            run_text(
                &[cmd],
                &replaced("population = 100", "population = 1000000000000"),
            ),
            &["search.population = 1000000000000", "from 4 to 100000"],
        );
        refused(
            run_text(
                &[cmd],
                &replaced("evaluations = 10000", "evaluations = 1000000000000"),
            ),
            &["search.evaluations", "from 1 to 10000000"],
        );
    }
}

#[test]
fn check_and_simulate_share_one_model_with_linear_drag() {
    let text = replaced("lander_linear_n_s_m = -0.3", "lander_linear_n_s_m = 100.0");
    let (code, out, err) = run_text(&["simulate", "--format", "json"], &text);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let steady = v["descent_time_h"].as_f64().expect("steady time");
    let simulated = v["simulated_descent_time_h"].as_f64().expect("lands");
    // The steady figure is the simulation's, less the few seconds of start-up.
    assert!(
        simulated >= steady && simulated - steady < 0.01,
        "{steady} {simulated}"
    );
    // Without the linear term the steady time would be 2.46 h; with it the lander is slower.
    assert!(steady > 2.6, "{steady}");
    let (code, out, _) = run_text(&["check"], &text);
    assert_eq!(code, 0);
    assert!(out.contains(&format!("{steady:.2} h <= 3.00 h")), "{out}");
}
