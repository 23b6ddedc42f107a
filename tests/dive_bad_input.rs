//! Bad input for the whole-dive features: one line naming file, place, key and range; exit 2.

mod common;
use common::run;

const SEAWATER: &str = include_str!("../missions/western-pacific-2021-seawater.toml");

fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(needle))
        .expect("fixture")
        + 1
}

/// Runs `args` with a mission file made from the sea-water mission with `from` replaced by `to`
/// (the file is the first argument after the subcommand).
fn run_with(sub: &[&str], from: &str, to: &str) -> (i32, String, String, String) {
    assert!(SEAWATER.contains(from), "fixture: {from}");
    let text = SEAWATER.replacen(from, to, 1);
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, &text).expect("write");
    let p = path.to_str().expect("utf8");
    let mut args: Vec<&str> = vec![sub[0], p];
    args.extend_from_slice(&sub[1..]);
    let (code, out, err) = run(&args);
    (code, out, err, text)
}

fn assert_error(code: i32, out: &str, err: &str, fragments: &[&str]) {
    assert_eq!(code, 2, "exit code; stderr: {err}");
    assert!(out.is_empty(), "stdout: {out}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for f in fragments {
        assert!(err.contains(f), "missing {f:?} in: {err}");
    }
}

const DEPTHS: &str = "depth_m =       [0.0,   50.0,  100.0,";

#[test]
fn profile_depths_out_of_order() {
    let (code, out, err, text) = run_with(
        &["simulate"],
        DEPTHS,
        "depth_m =       [0.0,   150.0,  100.0,",
    );
    let line = line_of(&text, "depth_m =       [0.0,   150.0");
    assert_error(
        code,
        &out,
        &err,
        &[
            &format!("bad.toml:{line}:"),
            "water.depth_m[2] = 100",
            "greater than water.depth_m[1] = 150",
        ],
    );
}

#[test]
fn profile_not_starting_at_the_surface() {
    let (code, out, err, _) =
        run_with(&["check"], DEPTHS, "depth_m =       [10.0,   50.0,  100.0,");
    assert_error(code, &out, &err, &["water.depth_m[0] = 10", "must be 0"]);
}

#[test]
fn profile_not_reaching_the_seabed() {
    let (code, out, err, _) = run_with(
        &["simulate"],
        "4000.0, 5000.0, 5500.0]",
        "4000.0, 4500.0, 5000.0]",
    );
    assert_error(
        code,
        &out,
        &err,
        &[
            "water.depth_m[15] = 5000",
            "must reach the seabed",
            "5133 m",
        ],
    );
}

#[test]
fn salinity_and_temperature_outside_teos10() {
    let (code, out, err, _) = run_with(
        &["simulate"],
        "salinity =      [34.40,",
        "salinity =      [44.0,",
    );
    assert_error(
        code,
        &out,
        &err,
        &["water.salinity[0] = 44", "[0, 42]", "TEOS-10 range"],
    );
    let (code, out, err, _) = run_with(
        &["simulate"],
        "temperature_c = [28.8,",
        "temperature_c = [-5.0,",
    );
    assert_error(
        code,
        &out,
        &err,
        &["water.temperature_c[0] = -5", "[-2, 40] °C"],
    );
}

#[test]
fn profile_arrays_of_different_lengths() {
    let (code, out, err, _) = run_with(&["simulate"], "1.45,   1.45]", "1.45]");
    assert_error(
        code,
        &out,
        &err,
        &["water.temperature_c = 15 values", "one value per depth"],
    );
}

#[test]
fn bad_latitude_volume_and_model() {
    let (code, out, err, _) =
        run_with(&["simulate"], "latitude_deg = 16.96", "latitude_deg = 96.0");
    assert_error(code, &out, &err, &["water.latitude_deg = 96", "[-90, 90]"]);
    let (code, out, err, _) = run_with(
        &["simulate"],
        "sphere_volume_m3 = 0.0422",
        "sphere_volume_m3 = -0.1",
    );
    assert_error(
        code,
        &out,
        &err,
        &["buoyancy.sphere_volume_m3 = -0.1", "[0, 100] m³"],
    );
    let (code, out, err, _) = run_with(&["simulate"], "model = \"teos10\"", "model = \"eos80\"");
    assert_error(code, &out, &err, &["bad.toml:", "unknown variant `eos80`"]);
}

#[test]
fn bad_release_time_and_dropped_hardware() {
    let (code, out, err) = run(&["simulate", "--release-after", "nan"]);
    assert_error(code, &out, &err, &["--release-after = nan", "[0, 1000] h"]);
    let (code, out, err, _) = run_with(
        &["simulate"],
        "release_after_h = 2.0",
        "release_after_h = -2.0",
    );
    assert_error(
        code,
        &out,
        &err,
        &["bad.toml:", "ascent.release_after_h = -2", "[0, 1000] h"],
    );
    let (code, out, err, _) = run_with(
        &["simulate"],
        "dropped_hardware_weight_in_water_kg = 0.0",
        "dropped_hardware_weight_in_water_kg = 5.0",
    );
    assert_error(
        code,
        &out,
        &err,
        &[
            "ascent.dropped_hardware_weight_in_water_kg = 5",
            "at most ascent.dropped_hardware_mass_kg",
        ],
    );
}

#[test]
fn bad_current_profile() {
    let (code, out, err, _) = run_with(
        &["simulate"],
        "depth_m =    [0.0,   100.0, 300.0,",
        "depth_m =    [0.0,   300.0, 100.0,",
    );
    assert_error(
        code,
        &out,
        &err,
        &["current.depth_m[2] = 100", "increasing order"],
    );
    let (code, out, err, _) = run_with(
        &["simulate"],
        "toward_deg = [270.0,",
        "toward_deg = [360.0,",
    );
    assert_error(
        code,
        &out,
        &err,
        &["current.toward_deg[0] = 360", "[0, 360)"],
    );
    let (code, out, err, _) =
        run_with(&["simulate"], "speed_m_s =  [0.25,", "speed_m_s =  [-0.25,");
    assert_error(code, &out, &err, &["current.speed_m_s[0] = -0.25", "m/s"]);
    let (code, out, err, _) = run_with(
        &["simulate"],
        "4000.0, 5500.0]\nspeed_m_s",
        "4000.0, 5000.0]\nspeed_m_s",
    );
    assert_error(
        code,
        &out,
        &err,
        &["current.depth_m[7] = 5000", "must reach the seabed"],
    );
}

#[test]
fn negative_uncertainties() {
    let (code, out, err, _) = run_with(
        &["simulate"],
        "drag_scale_rel = 0.10",
        "drag_scale_rel = -0.10",
    );
    assert_error(
        code,
        &out,
        &err,
        &["bad.toml:", "uncertainty.drag_scale_rel = -0.1", "[0, 1]"],
    );
    let (code, out, err, _) = run_with(&["simulate"], "ballast_kg = 2.0", "ballast_kg = -2.0");
    assert_error(
        code,
        &out,
        &err,
        &["uncertainty.ballast_kg = -2", "[0, 1000] kg"],
    );
    let (code, out, err, _) = run_with(
        &["simulate"],
        "water_density_kg_m3 = 0.5",
        "water_density_kg_m3 = nan",
    );
    assert_error(code, &out, &err, &["uncertainty.water_density_kg_m3 = nan"]);
}
