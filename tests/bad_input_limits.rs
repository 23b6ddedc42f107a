//! Panics, hangs and unbounded memory, files written and messages: inputs that once broke
//! the program, run through the binary.

mod common;
use std::path::Path;

use common::{default_text, run};

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p.to_str().expect("utf8").to_string()
}

/// Exit 2, nothing on stdout, one line on stderr holding every fragment.
fn refused((code, out, err): (i32, String, String), fragments: &[&str]) {
    assert_eq!(code, 2, "exit code; stdout: {out} stderr: {err}");
    assert!(out.is_empty(), "stdout should be empty: {out}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.starts_with("lander: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for f in fragments {
        assert!(err.contains(f), "missing {f:?} in: {err}");
    }
}

const SEAWATER: &str = include_str!("../missions/western-pacific-2021-seawater.toml");

// §4 Panics.

#[test]
fn a_runaway_state_in_a_teos10_column_is_refused_not_a_panic() {
    let dir = tempfile::tempdir().expect("tmp");
    for (from, to, key) in [
        (
            "lander_linear_n_s_m = -0.3",
            "lander_linear_n_s_m = -3e11",
            "drag.lander_linear_n_s_m = -3e11",
        ),
        (
            "frame_net_buoyancy_kg = 85.0",
            "frame_net_buoyancy_kg = -1e308",
            "lander.frame_net_buoyancy_kg = -1e308",
        ),
    ] {
        assert!(SEAWATER.contains(from), "fixture {from}");
        let m = write(dir.path(), "sea.toml", &SEAWATER.replacen(from, to, 1));
        refused(run(&["simulate", &m]), &[key]);
    }
}

#[test]
fn a_huge_velocity_or_area_in_a_fit_table_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let drag = write(
        dir.path(),
        "drag.csv",
        "velocity_m_s,force_n\n0.5,100\n1.0,400\n1e200,5\n",
    );
    refused(
        run(&["fit-drag", &drag]),
        &["drag.csv:4", "`velocity_m_s` = 1e200", "-100 to 100 m/s"],
    );
    let plate = write(
        dir.path(),
        "plate.csv",
        "plate_area_m2,drag_factor\n0.8,1.2\n1.0,1.0\n1e200,0.9\n",
    );
    refused(
        run(&["fit-plate", &plate]),
        &["plate.csv:4", "`plate_area_m2` = 1e200", "0.01 to 100 m²"],
    );
}

// §4 Hangs and memory.

#[test]
fn a_tiny_report_depth_is_refused() {
    refused(
        run(&["report", "--depth", "1e-20"]),
        &["--depth = 1e-20", "[1, 11000] m"],
    );
}

#[test]
fn a_trace_interval_that_would_fill_the_memory_is_refused() {
    refused(
        run(&["simulate", "--trace-interval", "1e-6"]),
        &[
            "--trace-interval = 1e-6",
            "at least 0.1728 s",
            "1000000 samples",
        ],
    );
}

#[test]
fn a_stiff_linear_drag_ends_as_not_integrable() {
    let text = default_text()
        .replacen("frame_mass_kg = 211.0", "frame_mass_kg = 1.0", 1)
        .replacen("added_mass_kg = 4103.5", "added_mass_kg = 0.0", 1)
        .replacen(
            "lander_linear_n_s_m = -0.3",
            "lander_linear_n_s_m = 100.0",
            1,
        )
        .replacen(
            "sphere_linear_n_s_m = 0.5",
            "sphere_linear_n_s_m = 100.0",
            1,
        )
        .replacen("scale = 1.0", "scale = 10.0", 1)
        .replacen("sphere_buoyancy_kg = 26.0", "sphere_buoyancy_kg = 0.0", 1)
        .replacen("spheres = 5", "spheres = 1000", 1)
        .replacen("spheres_max = 6", "spheres_max = 1000", 1);
    let dir = tempfile::tempdir().expect("tmp");
    let m = write(dir.path(), "stiff.toml", &text);
    for extra in [None, Some("--reference")] {
        let mut args = vec!["simulate", "--format", "json", &m];
        args.extend(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert!(v["simulated_descent_time_h"].is_null(), "{out}");
        assert!(v["landing_velocity_m_s"].is_null(), "{out}");
        assert!(
            v["outcome"]
                .as_str()
                .is_some_and(|o| o.starts_with("not integrable")),
            "{out}"
        );
    }
}

#[test]
fn huge_budgets_are_refused_before_any_work() {
    refused(
        run(&["optimize", "--evaluations", "1000000000000"]),
        &["--evaluations = 1000000000000", "from 1 to 10000000"],
    );
    refused(
        run(&[
            "sweep",
            "--x",
            "ballast",
            "--y",
            "plate",
            "--steps",
            "10000,10000",
        ]),
        &["--steps = 10000,10000", "100000000 cells", "at most 250000"],
    );
    refused(
        run(&["simulate", "--monte-carlo", "10000000"]),
        &["--monte-carlo = 10000000", "from 1 to 1000000 samples"],
    );
    // The largest Monte Carlo allowed fits in a stated, bounded amount of memory.
    let bytes = lander::montecarlo::MAX_SAMPLES * lander::montecarlo::BYTES_PER_SAMPLE;
    assert!(bytes <= 256 * 1024 * 1024, "{bytes} bytes");
}

#[test]
fn an_endless_input_is_read_with_a_limit() {
    refused(
        run(&["simulate", "/dev/zero"]),
        &["/dev/zero", "larger than", "or endless"],
    );
    refused(
        run(&["fit-drag", "/dev/zero"]),
        &["/dev/zero", "larger than"],
    );
}

// §5 Writing files.

#[test]
fn a_full_device_is_a_failed_write_and_stays_a_device() {
    use std::os::unix::fs::FileTypeExt;
    refused(
        run(&["report", "--out", "/dev/full"]),
        &["--out /dev/full", "No space left on device"],
    );
    let t = std::fs::metadata("/dev/full").expect("exists").file_type();
    assert!(t.is_char_device());
}

#[test]
fn a_symlink_is_written_through_to_its_target() {
    let dir = tempfile::tempdir().expect("tmp");
    let target = dir.path().join("set.csv");
    std::fs::write(&target, "old").expect("write");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).expect("symlink");
    let (code, _, err) = run(&[
        "optimize",
        "--evaluations",
        "400",
        "--out",
        link.to_str().expect("utf8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let meta = std::fs::symlink_metadata(&link).expect("link");
    assert!(meta.file_type().is_symlink(), "the link is kept");
    let written = std::fs::read_to_string(&target).expect("target");
    assert!(written.starts_with("# lander Pareto set"), "{written}");
}

#[test]
fn a_read_only_mission_is_not_replaced_without_force() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("calibrated.toml");
    std::fs::write(&out, "keep me").expect("write");
    let mut perms = std::fs::metadata(&out).expect("meta").permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&out, perms).expect("chmod");
    let out_s = out.to_str().expect("utf8");
    refused(
        run(&["calibrate", "--write", out_s]),
        &["--write", "read-only", "--force"],
    );
    assert_eq!(std::fs::read_to_string(&out).expect("read"), "keep me");
    let (code, _, err) = run(&["calibrate", "--write", out_s, "--force"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).expect("read");
    assert!(text.contains("[calibration]"), "{text}");
}

#[test]
fn a_dash_means_standard_output() {
    let (code, out, err) = run(&["report", "--out", "-"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("<!DOCTYPE html>"),
        "{}",
        &out[..out.len().min(80)]
    );
    let (code, out, err) = run(&["simulate", "--trace", "-", "--trace-interval", "600"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("t_s,depth_m,velocity_m_s\n"), "{out}");
    assert!(
        err.contains("READY"),
        "the summary goes to standard error: {err}"
    );
    let (code, out, err) = run(&["optimize", "--evaluations", "400", "--out", "-"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("# lander Pareto set"), "{out}");
}

// §6 Messages.

#[test]
fn argument_errors_are_one_line_with_the_missions_range() {
    for n in ["99999999999", "-1", "0", "2.5"] {
        refused(
            run(&["check", "--spheres", n]),
            &[&format!("--spheres = {n}"), "from 1 to 1000"],
        );
    }
    refused(
        run(&["simulate", "--format", "xml"]),
        &["xml", "possible values"],
    );
    refused(run(&["check", "--no-such-flag"]), &["--no-such-flag"]);
    refused(
        run(&["calibrate", "--max-iterations", "0"]),
        &["--max-iterations = 0", "from 1 to 10000"],
    );
}

#[test]
fn a_mission_type_error_names_its_key_line_and_column() {
    let dir = tempfile::tempdir().expect("tmp");
    let text = default_text().replacen("depth_m = 5133.0", "depth_m = \"deep\"", 1);
    let line = text
        .lines()
        .position(|l| l.starts_with("depth_m = \"deep\""))
        .expect("line")
        + 1;
    let m = write(dir.path(), "bad.toml", &text);
    refused(
        run(&["check", &m]),
        &[&format!("bad.toml:{line}:"), "site.depth_m", "invalid type"],
    );
}

#[test]
fn echoed_input_is_short_and_escaped() {
    let dir = tempfile::tempdir().expect("tmp");
    let cell = "9".repeat(1_000_000);
    let log = write(
        dir.path(),
        "log.csv",
        &format!("time_min,depth_m\n0,0\n1,{cell}x\n2,\u{1b}[31m\n"),
    );
    let (code, _, err) = run(&["compare", "--log", &log]);
    assert_eq!(code, 2);
    assert!(err.len() < 400, "{} bytes", err.len());
    assert!(err.contains("characters)"), "{err}");
    let log = write(
        dir.path(),
        "esc.csv",
        "time_min,depth_m\n0,0\n2,\u{1b}[31m\n",
    );
    let (code, _, err) = run(&["compare", "--log", &log]);
    assert_eq!(code, 2);
    assert!(!err.contains('\u{1b}') && err.contains("\\u{1b}"), "{err}");
}

#[test]
fn a_log_that_is_not_comma_separated_csv_says_what_it_is() {
    let dir = tempfile::tempdir().expect("tmp");
    for (name, text, what) in [
        (
            "semi.csv",
            "time_min;depth_m\n0;0\n5;300\n",
            "semicolon-separated",
        ),
        (
            "tab.csv",
            "time_min\tdepth_m\n0\t0\n5\t300\n",
            "tab-separated",
        ),
        ("cr.csv", "time_min,depth_m\r0,0\r5,300\r", "CR alone"),
    ] {
        let log = write(dir.path(), name, text);
        refused(run(&["compare", "--log", &log]), &[name, what]);
    }
    // A byte-order mark is read past.
    let log = write(
        dir.path(),
        "bom.csv",
        "\u{feff}time_min,depth_m\n0,0\n10,700\n20,1400\n",
    );
    let (code, _, err) = run(&["compare", "--log", &log]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn an_integer_above_i64_max_keeps_line_and_column() {
    let dir = tempfile::tempdir().expect("tmp");
    let text = default_text().replacen("seed = 1", "seed = 99999999999999999999", 1);
    let line = text
        .lines()
        .position(|l| l.starts_with("seed = 9"))
        .expect("line")
        + 1;
    let m = write(dir.path(), "big.toml", &text);
    refused(
        run(&["check", &m]),
        &[&format!("big.toml:{line}:"), "search.seed"],
    );
    // A float key given a huge integer: its place and key too.
    let text = default_text().replacen("depth_m = 5133.0", "depth_m = 99999999999999999999", 1);
    let line = text
        .lines()
        .position(|l| l.starts_with("depth_m = 9"))
        .expect("line")
        + 1;
    let m = write(dir.path(), "big2.toml", &text);
    refused(
        run(&["check", &m]),
        &[&format!("big2.toml:{line}:"), "site.depth_m"],
    );
}

#[test]
fn a_dive_log_time_of_1e308_minutes_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let log = write(
        dir.path(),
        "far.csv",
        "time_min,depth_m\n0,0\n10,700\n1e308,5133\n",
    );
    refused(
        run(&["calibrate", "--log", &log]),
        &["far.csv:4", "time_min = 1e308", "1000 h"],
    );
}
