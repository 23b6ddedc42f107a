//! `lander sweep`: formats, the paper's qualitative findings through the CLI, bad input.

mod common;
use common::run;

#[test]
fn csv_has_one_row_per_cell_and_marks_failures() {
    let (code, out, err) = run(&[
        "sweep", "--x", "ballast", "--y", "spheres", "--steps", "8,3", "--format", "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "ballast_kg,spheres,terminal_velocity_m_s,descent_time_h,subsidence_mm,feasible,failed"
    );
    assert_eq!(lines.len(), 1 + 8 * 3);
    // 6 spheres, 370 kg: barely sinks, descent time far over 3 h (paper Figure 6).
    let six_lightest = lines
        .iter()
        .find(|l| l.starts_with("370,6,"))
        .expect("cell present");
    assert!(
        six_lightest.ends_with(",false,descent_time"),
        "{six_lightest}"
    );
}

#[test]
fn json_has_axes_and_cells() {
    let (code, out, _) = run(&[
        "sweep",
        "--x",
        "plate",
        "--y",
        "depth",
        "--steps",
        "3,2",
        "--format",
        "json",
        "--y-range",
        "1000..5000",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["x"]["values"], serde_json::json!([0.8, 1.0, 1.2]));
    assert_eq!(v["y"]["values"], serde_json::json!([1000.0, 5000.0]));
    let cells = v["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 6);
    let t1000 = cells[0]["descent_time_h"].as_f64().expect("t");
    let t5000 = cells[3]["descent_time_h"].as_f64().expect("t");
    assert!(
        (t5000 / t1000 - 5.0).abs() < 1e-9,
        "Eq. 11 is linear in depth"
    );
}

#[test]
fn text_fits_80_columns_and_has_a_legend() {
    let (code, out, _) = run(&["sweep", "--x", "ballast", "--y", "plate"]);
    assert_eq!(code, 0);
    for line in out.lines() {
        assert!(line.chars().count() <= 80, "too wide: {line}");
    }
    assert!(out.contains("T descent time > 3.00 h"));
    assert!(out.contains("of 72 cells pass every check"));
    assert!(out.contains("  0.95  3.03T"), "{out}");
}

#[test]
fn bad_sweeps_exit_2_with_a_message() {
    for (args, fragment) in [
        (
            vec!["--x", "ballast", "--y", "ballast"],
            "both `ballast_kg`",
        ),
        (
            vec!["--x", "ballast", "--y", "plate", "--steps", "0,5"],
            "--steps = 0,5",
        ),
        (
            vec!["--x", "ballast", "--y", "plate", "--steps", "10001,5"],
            "from 1 to 10000",
        ),
        (
            vec!["--x", "ballast", "--y", "plate", "--x-range", "400..400"],
            "no width",
        ),
        (
            vec!["--x", "ballast", "--y", "plate", "--x-range", "abc"],
            "`LO..HI`",
        ),
        (
            vec!["--x", "depth", "--y", "plate", "--x-range", "10..20000"],
            "11000",
        ),
        (vec!["--x", "mass", "--y", "plate"], "invalid value 'mass'"),
    ] {
        let mut full = vec!["sweep"];
        full.extend(args.iter());
        let (code, out, err) = run(&full);
        assert_eq!(code, 2, "{full:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(fragment), "{full:?}: {err}");
    }
}
