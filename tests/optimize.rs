//! The optimiser end to end: determinism, quality against the exact front, the shipped set,
//! and `lander optimize` on the command line (formats, exit codes, bad input).

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use lander::mission::{self, Mission};
use lander::optimize::front::ExactFront;
use lander::optimize::nsga2::Settings;
use lander::optimize::{self, metrics, pareto_file, settings_of};
use lander::physics;
use predicates::prelude::*;

fn paper() -> Mission {
    mission::embedded()
}

fn lander() -> Command {
    Command::cargo_bin("lander").expect("the lander binary is built")
}

/// A mission file in `dir`: the embedded default with `(from, to)` text replacements.
fn mission_file(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = mission::load::EMBEDDED_DEFAULT.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "the default mission has no `{from}`");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_seed_gives_the_same_set_and_another_seed_another() {
    let m = paper();
    let s = Settings::new(40, 3000, 11);
    let a = optimize::optimize(&m, &s, |_| {}).unwrap();
    let b = optimize::optimize(&m, &s, |_| {}).unwrap();
    assert_eq!(a, b);
    assert_eq!(pareto_file::to_csv(&a), pareto_file::to_csv(&b));
    let c = optimize::optimize(&m, &Settings::new(40, 3000, 12), |_| {}).unwrap();
    assert_ne!(a.points, c.points);
}

#[test]
fn seeds_one_to_five_reach_the_exact_front() {
    let m = paper();
    let front = ExactFront::of(&m).unwrap();
    let reference = (m.limits.max_descent_time_h, m.limits.max_subsidence_mm);
    for seed in 1..=5 {
        let s = Settings::new(100, 10_000, seed);
        let set = optimize::optimize(&m, &s, |_| {}).unwrap();
        assert!(
            set.points.len() >= 95,
            "seed {seed}: {} points",
            set.points.len()
        );
        let q = metrics::measure(&set.points, &front, reference);
        assert!(
            q.hypervolume_ratio >= 0.990,
            "seed {seed}: hypervolume ratio {}",
            q.hypervolume_ratio
        );
        assert!(q.hypervolume_ratio <= 1.0);
        assert!(q.igd.unwrap() < 0.01, "seed {seed}: IGD {:?}", q.igd);
        for w in set.points.windows(2) {
            assert!(
                w[0].descent_time_h <= w[1].descent_time_h,
                "not sorted by time"
            );
        }
        for p in &set.points {
            let a = physics::assess(&lander::physics::Model::new(&m), &p.design, m.site.depth_m);
            assert!(a.feasible(), "seed {seed}: infeasible {p:?}");
            assert!(m.search.contains(&p.design), "seed {seed}: outside {p:?}");
            let on_curve = front.subsidence_at_time_mm(p.descent_time_h);
            assert!(
                (p.subsidence_mm - on_curve).abs() <= 1e-9 * on_curve,
                "seed {seed}: {p:?} is off the curve ({on_curve})"
            );
            assert!(front.contains(p.descent_time_h, p.subsidence_mm, 1e-9));
            assert_eq!(a.steady.descent_time_h, Some(p.descent_time_h));
        }
    }
}

#[test]
fn the_shipped_set_is_what_the_tool_makes_now() {
    let m = paper();
    let fresh = optimize::optimize(&m, &settings_of(&m), |_| {}).unwrap();
    let text = pareto_file::to_csv(&fresh);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(pareto_file::SHIPPED_DEFAULT_PATH);
    let shipped = std::fs::read_to_string(&path).unwrap();
    assert!(
        shipped == text,
        "{} is stale: regenerate it with \
         `cargo run --release -- optimize --out {}`",
        path.display(),
        pareto_file::SHIPPED_DEFAULT_PATH
    );
    let embedded = pareto_file::shipped_for(&m).expect("the embedded set matches its mission");
    assert_eq!(embedded, fresh);
}

/// Every shipped set `assets/pareto/NAME.csv` is what `lander optimize missions/NAME.toml`
/// makes now, and is the one the planner picks for that mission.
#[test]
fn every_shipped_set_matches_a_fresh_run_of_its_mission() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert!(pareto_file::SHIPPED.len() >= 3);
    for (path, text) in pareto_file::SHIPPED {
        let name = Path::new(path).file_stem().unwrap().to_str().unwrap();
        let mission_path = root.join("missions").join(format!("{name}.toml"));
        let (m, _) = lander::load::mission(Some(&mission_path)).unwrap();
        let fresh = optimize::optimize(&m, &settings_of(&m), |_| {}).unwrap();
        assert!(
            pareto_file::to_csv(&fresh) == *text,
            "{path} is stale: regenerate it with \
             `cargo run --release -- optimize missions/{name}.toml --out {path}`"
        );
        assert_eq!(pareto_file::shipped_for(&m), Some(fresh), "{path}");
    }
}

#[test]
fn a_set_for_another_mission_is_refused() {
    let m = paper();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("set.csv");
    std::fs::write(&path, pareto_file::SHIPPED[0].1).unwrap();
    let mut other = m.clone();
    other.name = "Mariana Trench 2030".to_string();
    let e = pareto_file::load(&path, &other).unwrap_err().to_string();
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    assert!(
        e.contains("belongs to another mission: 'Western Pacific 2021'"),
        "{e}"
    );
    let mut denser = m.clone();
    denser.environment.water_density_kg_m3 = 1025.0;
    let e = pareto_file::load(&path, &denser).unwrap_err().to_string();
    assert!(e.contains("another model of mission"), "{e}");
    assert!(pareto_file::load(&path, &m).is_ok());
}

#[test]
fn cli_json_has_the_set_and_metrics() {
    let out = lander()
        .args(["optimize", "--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let front = v["front"].as_array().unwrap();
    assert!(front.len() >= 95);
    for key in [
        "spheres",
        "ballast_kg",
        "plate_area_m2",
        "terminal_velocity_m_s",
        "descent_time_h",
        "subsidence_mm",
    ] {
        assert!(front[0][key].is_number(), "front[0].{key}");
    }
    for p in front {
        assert!(p["spheres"].is_u64(), "a fractional sphere count: {p}");
    }
    assert!(v["hypervolume_ratio"].as_f64().unwrap() >= 0.990);
    let (hv, hx) = (
        v["hypervolume"].as_f64().unwrap(),
        v["hypervolume_exact"].as_f64().unwrap(),
    );
    assert!((hv / hx - v["hypervolume_ratio"].as_f64().unwrap()).abs() < 1e-12);
    assert!(v["igd"].as_f64().unwrap() > 0.0);
    assert!(v["spread"].as_f64().unwrap() > 0.0);
    assert_eq!(v["evaluations"], 10_000);
    assert_eq!(v["population"], 100);
    assert_eq!(v["seed"], 1);
    assert!(v["elapsed_ms"].as_f64().unwrap() >= 0.0);
    assert!((v["exact_front"]["t_max_h"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    assert!(v["knee"]["descent_time_h"].is_number());
}

#[test]
fn cli_csv_text_and_out_file() {
    let csv = lander()
        .args(["optimize", "--format", "csv"])
        .output()
        .unwrap();
    assert!(csv.status.success());
    let text = String::from_utf8(csv.stdout).unwrap();
    assert_eq!(
        text,
        pareto_file::SHIPPED[0].1,
        "the CSV is the shipped set"
    );
    assert!(text.contains(&format!(
        "# model_fingerprint: {}\n",
        paper().model_fingerprint()
    )));
    for row in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let spheres = row.split(',').next().unwrap();
        assert!(
            spheres.parse::<u32>().is_ok(),
            "fractional sphere count in `{row}`"
        );
    }

    lander()
        .args(["optimize", "--population", "20", "--evaluations", "500"])
        .args(["--target-time", "2", "--target-subsidence", "30"])
        .assert()
        .success()
        .stdout(predicate::str::contains("hypervolume"))
        .stdout(predicate::str::contains("knee point:"))
        .stdout(predicate::str::contains("nearest 2 h:"))
        .stdout(predicate::str::contains("nearest 30 mm:"));

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("set.csv");
    lander()
        .args(["optimize", "--seed", "3", "--evaluations", "2000", "--out"])
        .arg(&out)
        .assert()
        .success();
    let written = std::fs::read_to_string(&out).unwrap();
    let m = paper();
    let set = pareto_file::parse(&written, "set.csv", &m).unwrap();
    assert_eq!(set.provenance.seed, 3);
    assert_eq!(set.provenance.evaluations, 2000);
    // Reading it back through the CLI.
    lander()
        .args(["optimize", "--format", "json", "--from"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("\"seed\": 3"));
}

#[test]
fn cli_targets_pick_the_nearest_designs() {
    let out = lander()
        .args(["optimize", "--format", "json", "--target-time", "2.0"])
        .args(["--target-subsidence", "20"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let near = v["target_time"]["nearest"].as_array().unwrap();
    assert_eq!(near.len(), 3);
    let gap = |p: &serde_json::Value| (p["descent_time_h"].as_f64().unwrap() - 2.0).abs();
    assert!(gap(&near[0]) < 0.03, "{}", near[0]);
    assert!(gap(&near[0]) <= gap(&near[1]) && gap(&near[1]) <= gap(&near[2]));
    let all = v["front"].as_array().unwrap();
    assert!(all.iter().all(|p| gap(p) >= gap(&near[0])));
    let near = v["target_subsidence"]["nearest"].as_array().unwrap();
    assert!((near[0]["subsidence_mm"].as_f64().unwrap() - 20.0).abs() < 0.3);
}

#[test]
fn cli_bad_settings_exit_2() {
    lander()
        .args(["optimize", "--population", "3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--population = 3: must be a whole number from 4 to 100000",
        ));
    lander()
        .args(["optimize", "--evaluations", "0"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--evaluations = 0: must be a whole number from 1 to 10000000",
        ));
    lander()
        .args(["optimize", "--target-time", "-1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--target-time = -1"));
    lander()
        .args(["optimize", "--depth", "0"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--depth"));
}

#[test]
fn cli_reversed_or_empty_bounds_exit_2_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let reversed = mission_file(
        dir.path(),
        "reversed.toml",
        &[("ballast_min_kg = 370.0", "ballast_min_kg = 600.0")],
    );
    lander()
        .arg("optimize")
        .arg(&reversed)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("reversed.toml:"))
        .stderr(predicate::str::contains("search.ballast_max_kg"));
    let empty = mission_file(
        dir.path(),
        "empty.toml",
        &[("spheres_min = 4", "spheres_min = 7")],
    );
    lander()
        .arg("optimize")
        .arg(&empty)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("search.spheres_max"));
}

#[test]
fn cli_infeasible_space_exits_1_with_the_least_violation_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let slow = mission_file(
        dir.path(),
        "hurry.toml",
        &[("max_descent_time_h = 3.0", "max_descent_time_h = 0.5")],
    );
    let out = dir.path().join("keep.csv");
    std::fs::write(&out, "precious\n").unwrap();
    lander()
        .arg("optimize")
        .arg(&slow)
        .args(["--evaluations", "400", "--out"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "no feasible design in the search space",
        ))
        .stderr(predicate::str::contains("least violation found: 4 spheres"))
        .stderr(predicate::str::contains("> 0.500 h"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");

    let floats = mission_file(
        dir.path(),
        "floats.toml",
        &[
            ("sphere_buoyancy_kg = 26.0", "sphere_buoyancy_kg = 200.0"),
            // keep the design itself valid: validation does not check sinking
        ],
    );
    lander()
        .arg("optimize")
        .arg(&floats)
        .args(["--evaluations", "200"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("does not sink"));
}

#[test]
fn cli_bad_pareto_csv_exits_2_naming_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = pareto_file::SHIPPED[0].1;
    let mut lines: Vec<String> = shipped.lines().map(str::to_string).collect();
    let fields: Vec<String> = lines[10].split(',').map(str::to_string).collect();
    lines[10] = format!("{},{},x,{}", fields[0], fields[1], fields[3..].join(","));
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, lines.join("\n") + "\n").unwrap();
    let column = fields[0].len() + fields[1].len() + 3;
    lander()
        .args(["optimize", "--from"])
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(format!(
            "bad.csv:11:{column}: plate_area_m2 = 'x': must be a finite number"
        )));

    let good = dir.path().join("good.csv");
    std::fs::write(&good, shipped).unwrap();
    lander()
        .args(["optimize", "--depth", "6000", "--from"])
        .arg(&good)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "another model of mission 'Western Pacific 2021'",
        ));
    let renamed = mission_file(
        dir.path(),
        "other.toml",
        &[(
            "name = \"Western Pacific 2021\"",
            "name = \"Kermadec 2031\"",
        )],
    );
    lander()
        .arg("optimize")
        .arg(&renamed)
        .arg("--from")
        .arg(&good)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("belongs to another mission"));
    lander()
        .args(["optimize", "--from"])
        .arg(dir.path().join("missing.csv"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("missing.csv: no such file"));
}

#[test]
fn cli_out_into_a_missing_folder_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    lander()
        .args(["optimize", "--evaluations", "200", "--out"])
        .arg(dir.path().join("no/such/set.csv"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("does not exist"));
}

#[test]
fn a_changed_depth_moves_the_front() {
    let mut m = paper();
    m.site.depth_m = 6000.0;
    let set = optimize::optimize(&m, &settings_of(&m), |_| {}).unwrap();
    let front = ExactFront::of(&m).unwrap();
    let q = metrics::measure(
        &set.points,
        &front,
        (m.limits.max_descent_time_h, m.limits.max_subsidence_mm),
    );
    assert!(q.hypervolume_ratio >= 0.99, "{}", q.hypervolume_ratio);
    assert_eq!(set.provenance.model_fingerprint, m.model_fingerprint());
    assert!(pareto_file::shipped_for(&m).is_none());
    assert_eq!(optimize::set_for(&m).unwrap(), set);
    assert_eq!(
        optimize::set_for(&paper()).unwrap(),
        pareto_file::shipped_for(&paper()).unwrap()
    );
    // Deeper water needs a faster lander for the same time limit.
    assert!(front.segments[0].min_m_s > ExactFront::of(&paper()).unwrap().segments[0].min_m_s);
}

/// With a water profile the front is not the closed-form curve: the metrics that need it are
/// left out (null), never computed against the wrong curve.
#[test]
fn a_water_profile_mission_has_no_closed_form_front() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("missions/western-pacific-2021-seawater.toml");
    let (m, _) = lander::load::mission(Some(&path)).unwrap();
    assert_eq!(
        lander::optimize::front::ExactFront::of(&m).unwrap_err(),
        lander::optimize::front::FrontError::NotClosedForm
    );
    let out = assert_cmd::Command::cargo_bin("lander")
        .unwrap()
        .args(["optimize", path.to_str().unwrap(), "--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["hypervolume_ratio"].is_null() && v["igd"].is_null());
    assert!(
        v["exact_front_note"]
            .as_str()
            .unwrap()
            .contains("no closed-form front")
    );
    assert_eq!(v["front"].as_array().unwrap().len(), 100);
}
