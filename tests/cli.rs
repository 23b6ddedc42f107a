//! The command line: every subcommand, format and exit code.

mod common;
use common::run;

#[test]
fn simulate_json_has_the_documented_keys_and_the_sea_trial_figures() {
    let (code, out, err) = run(&["simulate", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    for key in [
        "mission",
        "depth_m",
        "spheres",
        "ballast_kg",
        "plate_area_m2",
        "net_force_n",
        "terminal_velocity_m_s",
        "descent_time_h",
        "simulated_descent_time_h",
        "landing_velocity_m_s",
        "subsidence_mm",
        "checks",
        "feasible",
        "warnings",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["mission"], "Western Pacific 2021");
    assert_eq!(v["spheres"], 5);
    assert_eq!(v["depth_m"], 5133.0);
    let t = v["descent_time_h"].as_f64().expect("number");
    assert!((t - 2.4636).abs() < 1e-3, "{t}");
    let sim = v["simulated_descent_time_h"].as_f64().expect("number");
    assert!(sim > t && sim - t < 0.01);
    let checks = v["checks"].as_array().expect("array");
    assert_eq!(checks.len(), 3);
    for c in checks {
        for key in ["name", "value", "limit", "margin", "pass"] {
            assert!(c.get(key).is_some(), "check lacks {key}: {c}");
        }
    }
    assert_eq!(checks[1]["name"], "descent_time");
    assert_eq!(v["feasible"], true);
}

#[test]
fn simulate_text_is_a_readable_summary() {
    let (code, out, _) = run(&["simulate"]);
    assert_eq!(code, 0);
    assert!(out.contains("Terminal velocity         0.579 m/s"), "{out}");
    assert!(out.contains("Descent time (steady)     2.46 h"), "{out}");
    assert!(out.contains("✓ PASS  descent time"), "{out}");
    assert!(
        out.contains("READY: all checks pass (the mission declares no uncertainty)"),
        "{out}"
    );
}

#[test]
fn simulate_csv_is_one_header_and_one_row() {
    let (code, out, _) = run(&["simulate", "--format", "csv", "--spheres", "4"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0].starts_with("mission,depth_m,spheres,"));
    let header: Vec<&str> = lines[0].split(',').collect();
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(header.len(), row.len());
    let i = header.iter().position(|h| *h == "spheres").expect("col");
    assert_eq!(row[i], "4");
}

#[test]
fn overrides_change_the_design_and_depth() {
    let (_, out, _) = run(&[
        "simulate",
        "--depth",
        "2000",
        "--spheres",
        "4",
        "--ballast",
        "500",
        "--plate",
        "1.0",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["depth_m"], 2000.0);
    assert_eq!(v["spheres"], 4);
    assert_eq!(v["ballast_kg"], 500.0);
    assert_eq!(v["plate_area_m2"], 1.0);
    let vt = v["terminal_velocity_m_s"].as_f64().expect("v");
    let t = v["descent_time_h"].as_f64().expect("t");
    assert!((t - 2000.0 / (3600.0 * vt)).abs() < 1e-12, "Eq. 11");
}

#[test]
fn trace_writes_the_series_as_csv() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("trace.csv");
    let p = path.to_str().expect("utf8");
    let (code, _, err) = run(&["simulate", "--trace", p, "--trace-interval", "60"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).expect("written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,depth_m,velocity_m_s"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows[0], vec![0.0, 0.0, 0.0]);
    assert_eq!(rows[1][0], 60.0);
    let last = rows.last().expect("rows");
    assert_eq!(last[1], 5133.0);
    assert!((last[0] / 60.0 - 147.9).abs() < 0.1);
}

#[test]
fn trace_into_a_missing_folder_fails_cleanly() {
    let (code, _, err) = run(&["simulate", "--trace", "/nonexistent/dir/t.csv"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("/nonexistent/dir/t.csv") && err.contains("does not exist"),
        "{err}"
    );
}

#[test]
fn reference_integrator_gives_the_same_landing_time() {
    let (_, fast, _) = run(&["simulate", "--format", "json"]);
    let (_, reference, _) = run(&["simulate", "--format", "json", "--reference"]);
    let f: serde_json::Value = serde_json::from_str(&fast).expect("json");
    let r: serde_json::Value = serde_json::from_str(&reference).expect("json");
    let tf = f["simulated_descent_time_h"].as_f64().expect("t");
    let tr = r["simulated_descent_time_h"].as_f64().expect("t");
    assert!((tf - tr).abs() / tr < 1e-6);
    assert_eq!(r["integrator"], "rk4-fixed-step");
}

#[test]
fn check_exits_0_when_all_pass_and_1_when_one_fails() {
    let (code, out, _) = run(&["check"]);
    assert_eq!(code, 0);
    assert!(out.contains("READY"));
    let (code, out, _) = run(&[
        "check",
        "--spheres",
        "4",
        "--ballast",
        "580",
        "--plate",
        "0.8",
    ]);
    assert_eq!(code, 1);
    assert!(out.contains("✗ FAIL  subsidence"), "{out}");
    assert!(out.contains("NOT READY: 1 check fails"), "{out}");
}

#[test]
fn check_json_and_csv() {
    let (code, out, _) = run(&[
        "check",
        "--format",
        "json",
        "--spheres",
        "6",
        "--ballast",
        "370",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["feasible"], false);
    assert_eq!(v["verdict"], "fails");
    assert_eq!(v["checks"][1]["pass"], false);
    let (code, out, _) = run(&["check", "--format", "csv"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "name,value,limit,margin,pass,unit,failure_probability"
    );
    assert_eq!(lines.len(), 4);
    assert!(lines[2].starts_with("descent_time,"));
}

#[test]
fn a_design_that_floats_is_a_verdict_not_an_input_error() {
    let (code, out, _) = run(&["simulate", "--spheres", "20", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["feasible"], false);
    assert!(v["terminal_velocity_m_s"].is_null());
    assert!(v["outcome"].as_str().expect("s").contains("does not sink"));
    let (code, out, _) = run(&["check", "--spheres", "20"]);
    assert_eq!(code, 1);
    assert!(out.contains("✗ FAIL  net weight in water"), "{out}");
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        vec!["--help"],
        vec!["simulate", "--help"],
        vec!["check", "--help"],
    ] {
        let (code, out, _) = run(&args);
        assert_eq!(code, 0, "{args:?}");
        assert!(out.contains("Usage: lander"), "{args:?}: {out}");
    }
    let (_, out, _) = run(&["simulate", "--help"]);
    assert!(out.contains("--ballast <KG>") && out.contains("--trace <FILE.csv>"));
}

#[test]
fn a_mission_file_path_is_read() {
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("m.toml");
    let text = common::default_text().replace("depth_m = 5133.0", "depth_m = 3000.0");
    std::fs::write(&path, text).expect("write");
    let (code, out, err) = run(&["simulate", path.to_str().expect("utf8"), "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["depth_m"], 3000.0);
    assert_eq!(v["mission_file"], path.to_str().expect("utf8"));
}
