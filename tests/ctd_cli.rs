//! `lander ctd` and missions with `[water] model = "cast"` (reading, writing and bad input).

mod common;

use std::path::{Path, PathBuf};

use common::run;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ctd")
        .join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn ctd_text_summary_of_the_gulf_cast() {
    let f = fixture("gulf-of-mexico-small.cnv");
    let (code, out, err) = run(&["ctd", s(&f)]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("salinity from conductivity c0S/m (SP_from_C)"),
        "{out}"
    );
    assert!(
        out.contains("position 28.8497°N 90.5000°W (NMEA header)"),
        "{out}"
    );
    assert!(out.contains("deepest 17."), "{out}");
    assert!(out.contains("ρ kg/m³"), "{out}");
}

#[test]
fn ctd_json_has_the_documented_keys_and_sane_levels() {
    let f = fixture("north-pacific-small.cnv");
    let (code, out, err) = run(&["ctd", s(&f), "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    for key in [
        "latitude_deg",
        "longitude_deg",
        "scans",
        "scans_kept",
        "flagged",
        "despiked",
        "max_pressure_dbar",
        "max_depth_m",
        "levels",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {out}");
    }
    assert!((v["latitude_deg"].as_f64().expect("lat") - 39.2705).abs() < 1e-3);
    assert!((v["longitude_deg"].as_f64().expect("lon") + 150.1057).abs() < 1e-3);
    assert_eq!(v["scans"], 50);
    let levels = v["levels"].as_array().expect("levels");
    assert!(levels.len() >= 8);
    let mut last_depth = -1.0;
    for l in levels {
        let d = l["depth_m"].as_f64().expect("depth");
        assert!(d > last_depth);
        last_depth = d;
        let rho = l["density_kg_m3"].as_f64().expect("rho");
        assert!(rho > 1020.0 && rho < 1030.0, "{l}");
        let sa = l["absolute_salinity_g_kg"].as_f64().expect("sa");
        let sp = l["practical_salinity"].as_f64().expect("sp");
        assert!((sa / sp - 35.16504 / 35.0).abs() < 1e-9);
        for k in [
            "pressure_dbar",
            "temperature_c",
            "conservative_temperature_c",
        ] {
            assert!(l[k].as_f64().is_some_and(f64::is_finite), "{k}: {l}");
        }
    }
}

#[test]
fn ctd_csv_is_the_binned_profile() {
    let f = fixture("north-pacific-small.cnv");
    let (code, out, err) = run(&["ctd", s(&f), "--format", "csv", "--bin-m", "10"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some(
            "depth_m,pressure_dbar,temperature_c,practical_salinity,absolute_salinity_g_kg,conservative_temperature_c,density_kg_m3"
        )
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert!(rows.len() >= 19 && rows.len() <= 21, "{} rows", rows.len());
    assert!(
        rows.windows(2)
            .all(|w| w[1][0] > w[0][0] && w[1][6] > w[0][6] - 0.2)
    );
}

#[test]
fn ctd_bad_input_names_the_file_and_line_and_exits_2() {
    let dir = tempfile::tempdir().expect("tmp");
    let (code, _, err) = run(&["ctd", "no/such/cast.cnv"]);
    assert_eq!(code, 2);
    assert!(err.contains("no/such/cast.cnv"), "{err}");

    let bytes = std::fs::read(fixture("north-pacific-small.cnv")).expect("fixture");
    let cut = dir.path().join("cut.cnv");
    std::fs::write(&cut, &bytes[..bytes.len() - 30]).expect("write");
    let (code, _, err) = run(&["ctd", s(&cut)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cut.cnv: line ") && err.contains("truncated"),
        "{err}"
    );

    let text = String::from_utf8_lossy(&bytes).replace("*END*", "*end*");
    let noend = dir.path().join("noend.cnv");
    std::fs::write(&noend, text).expect("write");
    let out = dir.path().join("m.toml");
    let (code, _, err) = run(&["ctd", s(&noend), "--write", s(&out)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("noend.cnv: line ") && err.contains("*END*"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written on bad input");

    let (code, _, err) = run(&[
        "ctd",
        s(&fixture("north-pacific-small.cnv")),
        "--bin-m",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("0.1–100 m"), "{err}");
}

/// Writes a cast mission into `dir` from the embedded default and returns its path.
fn cast_mission(dir: &Path, cast: &str) -> PathBuf {
    let out = dir.join("cast.toml");
    let (code, _, err) = run(&["ctd", s(&fixture(cast)), "--write", s(&out)]);
    assert_eq!(code, 0, "{err}");
    out
}

#[test]
fn a_cast_mission_plans_a_dive_and_says_where_the_cast_stops() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let text = std::fs::read_to_string(&m).expect("written");
    assert!(text.contains("model = \"cast\""), "{text}");
    // The path is relative to the mission's folder and the mission keeps the base's comments.
    assert!(text.contains("north-pacific-small.cnv\""), "{text}");
    assert!(text.contains("# "));
    let (code, out, err) = run(&["simulate", s(&m)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("CTD cast north-pacific-small.cnv"), "{out}");
    assert!(out.contains("Descent time (from rest)"), "{out}");
    assert!(
        err.contains(
            "lander: warning: cast north-pacific-small.cnv stops at 196 m, above the 5133 m seabed"
        ) && err.contains("0.05 kg/m³ denser"),
        "{err}"
    );
    let (code, out, err) = run(&["check", s(&m)]);
    assert!(code == 0 || code == 1);
    assert!(
        !out.contains("warning"),
        "warnings go to standard error: {out}"
    );
    assert!(
        err.contains("lander: warning: cast north-pacific-small.cnv stops at 196 m"),
        "{err}"
    );
    // A seabed inside the cast: no warning.
    let (code, out, err) = run(&["simulate", s(&m), "--depth", "150"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !out.contains("stops at") && !err.contains("stops at"),
        "{out}{err}"
    );
}

#[test]
fn a_cast_mission_with_a_missing_cast_is_refused_with_both_files() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let text = std::fs::read_to_string(&m).expect("written");
    let moved = text.replace("north-pacific-small.cnv\"", "gone.cnv\"");
    std::fs::write(&m, moved).expect("write");
    let (code, _, err) = run(&["simulate", s(&m)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cast.toml:") && err.contains("water.cast"),
        "{err}"
    );
    assert!(err.contains("gone.cnv: no such file"), "{err}");
}

#[test]
fn the_loader_takes_the_latitude_from_the_mission_when_given() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let (mission, _) = lander::load::mission(Some(&m)).expect("loads");
    let info = mission.water.cast_info.as_ref().expect("cast read");
    assert!(info.latitude_from_cast);
    assert!((mission.water.latitude_deg - 39.2705).abs() < 1e-3);
    assert!(mission.water.depth_m.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(mission.water.depth_m.last().copied(), Some(11_000.0));

    let text = std::fs::read_to_string(&m).expect("written");
    std::fs::write(
        &m,
        text.replace("model = \"cast\"", "model = \"cast\"\nlatitude_deg = 10.0"),
    )
    .expect("write");
    let (mission, _) = lander::load::mission(Some(&m)).expect("loads");
    assert_eq!(mission.water.latitude_deg, 10.0);
    assert!(
        !mission
            .water
            .cast_info
            .as_ref()
            .expect("cast")
            .latitude_from_cast
    );

    // A profile given beside a cast is refused.
    let text = std::fs::read_to_string(&m).expect("written");
    std::fs::write(
        &m,
        text.replace("latitude_deg = 10.0", "depth_m = [0.0, 10.0]"),
    )
    .expect("write");
    let e = lander::load::mission(Some(&m)).expect_err("profile beside a cast");
    assert!(e.to_string().contains("water.depth_m"), "{e}");
}

#[test]
fn the_cast_column_is_the_cast_density_and_denser_deep_water_lands_later() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let (mission, _) = lander::load::mission(Some(&m)).expect("loads");
    let model = lander::physics::Model::new(&mission);
    let bytes = std::fs::read(fixture("north-pacific-small.cnv")).expect("fixture");
    let cast = lander::ctd::cnv::parse(&bytes).expect("parses");
    let profile = lander::ctd::profile::process(&cast, &Default::default()).expect("profile");
    for depth in [0.0, 50.0, 100.0, 150.0] {
        let want = profile.at(depth).expect("level").density_kg_m3;
        let got = model.column().density_kg_m3(depth);
        assert!((got - want).abs() < 0.02, "{depth} m: {got} vs {want}");
    }
    // Below the cast: the deepest values held, density still growing with pressure.
    let (a, b) = (
        model.column().density_kg_m3(1000.0),
        model.column().density_kg_m3(5000.0),
    );
    assert!(b > a + 15.0, "{a} {b}");
    let deep = lander::ctd::water::deep_water(&mission, &mission.design, mission.site.depth_m)
        .expect("cast stops above the seabed");
    let (t0, t1) = (
        deep.landing_s.expect("lands"),
        deep.landing_denser_s.expect("lands"),
    );
    assert!(t1 > t0, "denser water buoys the lander: {t0} → {t1}");
}

#[test]
fn the_planner_names_the_cast_and_where_it_stops() {
    use lander::cli::tui::{TuiArgs, build_app};
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let args = TuiArgs {
        mission: Some(m),
        no_color: true,
        ..TuiArgs::default()
    };
    let app = build_app(&args).expect("cast mission opens");
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).expect("terminal");
    terminal
        .draw(|f| lander::tui::view::render(f, &app))
        .expect("draw");
    let buf = terminal.backend().buffer().clone();
    let screen: String = (0..buf.area.height)
        .map(|y| {
            (0..buf.area.width)
                .map(|x| buf[(x, y)].symbol())
                .collect::<String>()
                + "\n"
        })
        .collect();
    assert!(
        screen.contains("cast north-pacific-small.cnv stops 196 m"),
        "{screen}"
    );
}

#[test]
fn a_cast_key_without_the_cast_model_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let text = std::fs::read_to_string(&m).expect("written");
    std::fs::write(&m, text.replace("model = \"cast\"", "model = \"constant\"")).expect("write");
    let (code, _, err) = run(&["check", s(&m)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("water.cast") && err.contains("only with model"),
        "{err}"
    );
}

#[test]
fn a_cast_mission_calibrates_and_its_calibrated_copy_loads_back() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = cast_mission(dir.path(), "north-pacific-small.cnv");
    let log = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/logs/sea-trial-2021.csv");
    let out = dir.path().join("calibrated.toml");
    let (code, stdout, err) = run(&[
        "calibrate",
        s(&m),
        "--log",
        s(&log),
        "--fit",
        "drag",
        "--write",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!stdout.contains("rote"), "{stdout}");
    assert!(
        err.contains(&format!("lander: wrote {}", out.display())),
        "{err}"
    );
    let (code, out, err) = run(&["simulate", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("CTD cast north-pacific-small.cnv"), "{out}");
}

#[test]
fn ctd_warns_on_stderr_when_a_label_contradicts_a_column_name() {
    let text = std::fs::read_to_string(fixture("variant-psi-t190C-c1mScm.cnv")).expect("fixture");
    let text = text.replace(
        "= prDE: Pressure, Digiquartz [psi]",
        "= prDE: Pressure, Strain Gauge [db]",
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let cast = dir.path().join("prDE-db.cnv");
    std::fs::write(&cast, text).expect("write");
    let (code, out, err) = run(&["ctd", s(&cast)]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with("lander: warning: ") && err.contains("prDE") && err.contains("[db]"),
        "{err}"
    );
    assert!(!out.contains("warning"), "{out}");
    // The JSON summary carries the same warning in its `warnings` array.
    let (code, out, err) = run(&["ctd", s(&cast), "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).expect("json");
    let warnings = json["warnings"].as_array().expect("warnings array");
    assert!(
        warnings.len() == 1 && warnings[0].as_str().is_some_and(|w| w.contains("prDE")),
        "{out}"
    );
}
