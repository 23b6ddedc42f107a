//! `lander compare`, `calibrate`, `fit-drag`, `fit-plate`, `fit-added-mass` end to end: every
//! format, the exit codes, and bad input (exit 2, one message naming the place, nothing written).

use std::path::Path;

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

fn lander() -> Command {
    assert_cmd::cargo_bin_cmd!("lander")
}

fn json(args: &[&str]) -> Value {
    let out = lander()
        .args(args)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).expect("valid JSON")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn compare_default_reports_the_papers_miss_in_every_format() {
    let v = json(&["compare", "--format", "json"]);
    assert!((num(&v, "rms_error_m") - 830.0).abs() < 15.0);
    assert!(num(&v, "max_error_m") > num(&v, "rms_error_m"));
    assert!((num(&v, "observed_steady_velocity_m_s") - 0.77).abs() < 0.01);
    assert!((num(&v, "model_terminal_velocity_m_s") - 0.579).abs() < 0.001);
    assert!((num(&v, "model_landing_min") - 148.0).abs() < 1.0);
    let obs = num(&v, "observed_landing_min");
    assert!(obs > 95.0 && obs <= 105.0, "{obs}");
    assert_eq!(v["points"].as_array().map(Vec::len), Some(12));
    assert_eq!(v["log"], "../assets/logs/sea-trial-2021.csv");

    lander()
        .arg("compare")
        .assert()
        .success()
        .stdout(predicate::str::contains("RMS error      826.4 m"))
        .stdout(predicate::str::contains("4-70 min, 8 fixes, detected"));
    let csv = lander()
        .args(["compare", "--format", "csv"])
        .assert()
        .success();
    let out = String::from_utf8(csv.get_output().stdout.clone()).unwrap();
    assert_eq!(
        out.lines().next(),
        Some("t_min,log_depth_m,model_depth_m,error_m")
    );
    assert_eq!(out.lines().count(), 13);
}

#[test]
fn compare_window_and_explicit_log_in_seconds() {
    let v = json(&["compare", "--window", "6..70", "--format", "json"]);
    assert_eq!(v["steady_segment"]["detected"], false);
    assert_eq!(v["steady_segment"]["start_min"], 6.0);
    let w = num(&v, "observed_steady_velocity_m_s");
    assert!((w - 0.77).abs() < 0.02, "{w}");

    let dir = tempfile::tempdir().unwrap();
    let log = write(
        dir.path(),
        "s.csv",
        "# a log in seconds\ndepth_m,time_s\n0,0\n600,700\n1200,1400\n1800,2100\n",
    );
    let v = json(&["compare", "--log", &log, "--format", "json"]);
    assert!((num(&v, "observed_steady_velocity_m_s") - 600.0 / 700.0).abs() < 1e-9);
    assert!(v["observed_landing_min"].is_null());
    assert_eq!(v["log"], log.as_str());
}

#[test]
fn bad_logs_exit_2_naming_the_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "order.csv",
            "time_min,depth_m\n0,0\n5,10\n4,20\n",
            ":4: time_min = 4: times must increase",
        ),
        (
            "neg.csv",
            "time_min,depth_m\n0,0\n5,-3\n",
            ":3: depth_m = -3",
        ),
        ("missing.csv", "time_min\n0\n1\n", ":1: no `depth_m` column"),
        (
            "unknown.csv",
            "time_min,depth_m,temp_c\n0,0,1\n1,1,1\n",
            "unknown column `temp_c`",
        ),
        (
            "unit.csv",
            "time,depth_m\n0,0\n1,1\n",
            "time unit must be declared",
        ),
        ("few.csv", "time_s,depth_m\n0,0\n", "at least 2"),
        (
            "cell.csv",
            "time_s,depth_m\n0,0\n1,abc\n",
            ":3: depth_m = `abc` is not a finite number",
        ),
    ];
    for (name, text, message) in cases {
        let log = write(dir.path(), name, text);
        lander()
            .args(["compare", "--log", &log])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains(message).and(predicate::str::contains(name)));
    }
    lander()
        .args(["compare", "--log", "no/such.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no/such.csv: no such file"));
    lander()
        .args(["compare", "--window", "70..6"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("START..END"));
    lander()
        .args(["compare", "--window", "200..300"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("holds 0 fixes"));
}

#[test]
fn calibrate_fits_prints_and_writes_a_commented_mission() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cal.toml");
    let out_s = out.display().to_string();
    let v = json(&["calibrate", "--write", &out_s, "--format", "json"]);
    let (before, after) = (num(&v, "rms_before_m"), num(&v, "rms_after_m"));
    assert!(after * 5.0 <= before, "{before} -> {after}");
    assert_eq!(num(&v, "drag_scale"), 0.4507);
    assert_eq!(v["converged"], true);
    assert_eq!(v["fit"], "drag");
    assert_eq!(v["written"], out_s.as_str());
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string("missions/western-pacific-2021-calibrated.toml").unwrap()
    );
    // The calibrated file is a mission every command reads.
    lander().args(["check", &out_s]).assert().success();
    // Written away from the original's folder, its relative dive-log path no longer resolves.
    lander()
        .args(["calibrate", "--write", &out_s])
        .assert()
        .success()
        .stderr(predicate::str::contains("site.dive_logs do not resolve"));
    lander()
        .args(["calibrate", "--write", "/dev/null/x.toml"])
        .assert()
        .code(2);

    lander()
        .arg("calibrate")
        .assert()
        .success()
        .stdout(predicate::str::contains("Drag scale   1.0 -> 0.4507"))
        .stdout(predicate::str::contains(
            "RMS error    826.4 -> 112.6 m (7.3x smaller)",
        ))
        .stdout(predicate::str::contains("Not written"));
}

#[test]
fn calibrate_refusals_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cal.toml");
    let out_s = out.display().to_string();
    lander()
        .args(["calibrate", "--fit", "drag+added-mass", "--write", &out_s])
        .assert()
        .code(2)
        .stdout("")
        .stderr(
            predicate::str::contains("ill-conditioned")
                .and(predicate::str::contains("added mass is not determined")),
        );
    assert!(!out.exists());
    let few = write(dir.path(), "few.csv", "time_min,depth_m\n0,0\n10,500\n");
    lander()
        .args([
            "calibrate",
            "--log",
            &few,
            "--fit",
            "drag+added-mass",
            "--write",
            &out_s,
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "few.csv has 2 fixes; fitting drag+added-mass needs at least 3",
        ));
    assert!(!out.exists());
    lander()
        .args(["calibrate", "--max-iterations", "1", "--write", &out_s])
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("did not converge in 1 iterations")
                .and(predicate::str::contains("nothing written")),
        );
    assert!(!out.exists());
    // A log the design cannot follow: the lander never leaves the surface.
    let flat = write(
        dir.path(),
        "flat.csv",
        "time_min,depth_m\n0,0\n10,0\n20,0\n",
    );
    lander()
        .args(["calibrate", "--log", &flat, "--write", &out_s])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "drag scale runs to the edge of its allowed range",
        ));
    // A log deeper than the site: the model sits on the seabed at every fix whatever the drag.
    let deep = write(
        dir.path(),
        "deep.csv",
        "time_min,depth_m\n0,0\n10,3000\n20,9000\n30,11000\n",
    );
    lander()
        .args(["calibrate", "--log", &deep, "--write", &out_s])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "drag scale is not determined by this log",
        ));
    assert!(!out.exists());
    // A mission without dive logs and no --log.
    let plain = mission_without_logs(dir.path());
    lander()
        .args(["calibrate", &plain])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "names no site.dive_logs; give --log FILE",
        ));
    lander()
        .args(["calibrate", "--fit", "mass"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("drag+added-mass"));
    lander()
        .args(["calibrate", "--write", "/no/such/folder/x.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("does not exist"));
}

fn mission_without_logs(dir: &Path) -> String {
    let text = lander::mission::load::EMBEDDED_DEFAULT
        .replace("dive_logs = [\"../assets/logs/sea-trial-2021.csv\"]", "");
    write(dir, "plain.toml", &text)
}

#[test]
fn fit_drag_reads_the_mesh_study_and_writes_into_a_mission() {
    let v = json(&[
        "fit-drag",
        "tests/data/mesh-study-drag.csv",
        "--format",
        "json",
    ]);
    let (q, l) = (num(&v, "quadratic"), num(&v, "linear"));
    assert!((q + l - 686.0).abs() < 5.0, "{q} {l}");
    assert!(num(&v, "r_squared") > 0.999);
    assert_eq!(v["rows"].as_array().map(Vec::len), Some(6));
    lander()
        .args(["fit-drag", "tests/data/mesh-study-drag.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "quadratic      688.140741 N·s²/m²",
        ))
        .stdout(predicate::str::contains("Drag at 1 m/s 688.03 N"));
    let csv = lander()
        .args([
            "fit-drag",
            "tests/data/mesh-study-drag.csv",
            "--format",
            "csv",
        ])
        .assert()
        .success();
    let csv = String::from_utf8(csv.get_output().stdout.clone()).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("velocity_m_s,force_n,fitted,residual")
    );

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.toml").display().to_string();
    let v = json(&[
        "fit-drag",
        "tests/data/mesh-study-drag.csv",
        "--target",
        "sphere",
        "--mission",
        "missions/western-pacific-2021-calibrated.toml",
        "--write",
        &out,
        "--format",
        "json",
    ]);
    assert_eq!(v["written"], out.as_str());
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("sphere_quadratic_n_s2_m2 = 688.141 # fitted by `lander fit-drag tests/data/mesh-study-drag.csv`"), "{text}");
    assert!(
        text.contains("[calibration]"),
        "started from the calibrated mission"
    );
    assert!(text.contains("lander_quadratic_n_s2_m2 = 686.5\n"));
    lander().args(["simulate", &out]).assert().success();
}

#[test]
fn fit_plate_and_added_mass_recover_the_paper_and_write() {
    let v = json(&[
        "fit-plate",
        "tests/data/plate-factor-eq9.csv",
        "--format",
        "json",
    ]);
    for (k, want) in [("c0", 9.92), ("c1", -23.17), ("c2", 14.29)] {
        assert!((num(&v, k) - want).abs() < 1e-6, "{k}");
    }
    let v = json(&[
        "fit-added-mass",
        "tests/data/table3-added-mass.csv",
        "--format",
        "json",
    ]);
    assert!((num(&v, "added_mass_kg") - 4103.5).abs() < 41.0);
    lander()
        .args(["fit-added-mass", "tests/data/table3-added-mass.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains("added_mass_kg  4122.472053 kg"));

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.toml").display().to_string();
    lander()
        .args([
            "fit-plate",
            "tests/data/plate-factor-eq9.csv",
            "--write",
            &out,
        ])
        .assert()
        .success()
        .stderr(predicate::str::contains(format!("lander: wrote {out}")));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("plate_factor = [9.92, -23.17, 14.29] # fitted by `lander fit-plate"),
        "{text}"
    );
    assert!(text.contains("# Plate factor f(A) = c0 + c1*A + c2*A^2 that multiplies"));
    lander()
        .args([
            "fit-added-mass",
            "tests/data/table3-added-mass.csv",
            "--mission",
            &out,
            "--write",
            &out,
        ])
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("added_mass_kg = 4122.47 # fitted by"),
        "{text}"
    );
    assert!(
        text.contains("plate_factor = [9.92, -23.17, 14.29]"),
        "kept the earlier fit"
    );
    lander().args(["check", &out]).assert().success();
}

#[test]
fn bad_tables_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.toml");
    let out_s = out.display().to_string();
    let cases: [(&str, &str, &str, &str); 6] = [
        (
            "fit-drag",
            "u.csv",
            "velocity_m_s,drag_n\n1,2\n",
            ":1: unknown column 2 `drag_n`",
        ),
        (
            "fit-drag",
            "m.csv",
            "velocity_m_s\n1\n",
            "missing column `force_n`",
        ),
        (
            "fit-drag",
            "ill.csv",
            "velocity_m_s,force_n\n1,2\n1,3\n",
            "ill-conditioned",
        ),
        (
            "fit-drag",
            "cell.csv",
            "velocity_m_s,force_n\n1,2\n2,\n",
            ":3: column `force_n` = `` is not a finite number",
        ),
        (
            "fit-plate",
            "few.csv",
            "plate_area_m2,drag_factor\n1,1\n1.1,1.2\n",
            "2 rows; fitting plate-factor needs at least 3",
        ),
        (
            "fit-added-mass",
            "neg.csv",
            "acceleration_m_s2,force_difference_n\n0.1,-10\n0.2,-20\n",
            "must be >= 0",
        ),
    ];
    for (cmd, name, text, message) in cases {
        let file = write(dir.path(), name, text);
        lander()
            .args([cmd, &file, "--write", &out_s])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains(message).and(predicate::str::contains(name)));
        assert!(!out.exists(), "{cmd} {name} wrote a file");
    }
    // A fit that makes an invalid mission (negative quadratic drag) is refused too.
    let neg = write(
        dir.path(),
        "negdrag.csv",
        "velocity_m_s,force_n\n0.5,-100\n1,-400\n",
    );
    lander()
        .args(["fit-drag", &neg, "--write", &out_s])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("do not make a valid mission"));
    assert!(!out.exists());
    lander()
        .args([
            "fit-plate",
            "tests/data/plate-factor-eq9.csv",
            "--mission",
            "x.toml",
        ])
        .assert()
        .code(2);
}

#[test]
fn every_new_subcommand_has_help() {
    for cmd in [
        "compare",
        "calibrate",
        "fit-drag",
        "fit-plate",
        "fit-added-mass",
    ] {
        lander().args([cmd, "--help"]).assert().success().stdout(
            predicate::str::contains("Usage: lander ").and(predicate::str::contains("--format")),
        );
    }
}
