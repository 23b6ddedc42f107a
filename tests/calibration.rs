//! Calibration and coefficient fits through the library: the shipped calibrated mission is what
//! its command makes, it round-trips through save and load, and the paper's own tables give the
//! paper's coefficients back.

use std::path::Path;

use clap::Parser;
use lander::calibrate::{self, coeffs, compare};
use lander::cli::{Cli, Command};
use lander::divelog;
use lander::mission::{self, save};

const CALIBRATED: &str = "missions/western-pacific-2021-calibrated.toml";

/// The command the README gives for the shipped calibrated mission.
const README_COMMAND: [&str; 4] = ["lander", "calibrate", "--write", CALIBRATED];

fn sea_trial() -> divelog::DiveLog {
    divelog::parse(divelog::SEA_TRIAL_2021, "sea-trial-2021.csv").expect("shipped log")
}

#[test]
fn shipped_calibrated_mission_is_what_its_command_makes() {
    let cli = Cli::try_parse_from(README_COMMAND).expect("the README command parses");
    let Some(Command::Calibrate(args)) = cli.command else {
        panic!("not a calibrate command");
    };
    let prepared = lander::cli::calibrate::prepare(&args).expect("calibrates");
    let shipped = std::fs::read_to_string(CALIBRATED).expect("shipped file");
    assert_eq!(
        prepared.text, shipped,
        "{CALIBRATED} is stale: rerun `cargo run -- calibrate --write {CALIBRATED}`"
    );
    // The fit cuts the RMS depth error on the 2021 log at least fivefold.
    let c = &prepared.calibration;
    assert!(
        c.rms_after_m() * 5.0 <= c.rms_before_m(),
        "{} -> {}",
        c.rms_before_m(),
        c.rms_after_m()
    );
    assert!(
        (c.rms_before_m() - 830.0).abs() < 15.0,
        "{}",
        c.rms_before_m()
    );
}

#[test]
fn calibrated_mission_loads_keeps_comments_and_round_trips_through_save() {
    let (m, source) = lander::load::mission(Some(Path::new(CALIBRATED))).expect("loads");
    assert!(m.name.ends_with("(calibrated)"));
    let rec = m.calibration.clone().expect("has a [calibration] table");
    assert_eq!(rec.fit, "drag");
    assert_eq!(rec.fixes, 12);
    assert_eq!(rec.drag_scale_before, 1.0);
    assert_eq!(
        rec.base_fingerprint,
        mission::embedded().model_fingerprint()
    );
    assert!(rec.rms_after_m * 5.0 <= rec.rms_before_m);
    // The original's comments are all still there.
    for line in mission::load::EMBEDDED_DEFAULT
        .lines()
        .filter(|l| l.starts_with('#'))
    {
        assert!(source.text.contains(line), "lost comment: {line}");
    }
    assert!(
        source
            .text
            .contains("scale = 0.4507 # calibrated by `lander calibrate --fit drag`")
    );
    // The recorded RMS is what the file's model gives against the log it names.
    let logs = lander::load::dive_logs(&m, &source).expect("its log loads");
    let rms = compare::log_rms_m(&m, &m.design, m.site.depth_m, &logs[0]);
    assert!(
        (rms - rec.rms_after_m).abs() < 0.05,
        "{rms} vs {}",
        rec.rms_after_m
    );
    // Save (a design edit) and load again: calibration and model intact.
    let mut design = m.design;
    design.ballast_kg = 450.0;
    let text = save::apply(
        &source.text,
        &save::design_edits(&design, 5133.0),
        CALIBRATED,
    )
    .expect("saves");
    let again = mission::parse(&text, CALIBRATED).expect("reloads");
    assert_eq!(again.calibration, m.calibration);
    assert_eq!(again.drag, m.drag);
    assert_eq!(again.design, design);
    // Recalibrating a calibrated mission updates the table instead of adding a second one.
    let job = calibrate::Job {
        mission: &m,
        design: m.design,
        depth_m: m.site.depth_m,
        log: &logs[0],
        fit: calibrate::FitKind::Drag,
        options: calibrate::FitOptions::default(),
    };
    let prov = calibrate::Provenance {
        base_file: CALIBRATED.into(),
        log: "sea-trial-2021.csv".into(),
        command: "lander calibrate missions/western-pacific-2021-calibrated.toml".into(),
    };
    let (_, twice) = calibrate::calibrate_to_text(&source.text, CALIBRATED, &job, &prov, &|t| {
        lander::load::parse(t, CALIBRATED).map_err(|e| e.to_string())
    })
    .unwrap();
    assert_eq!(twice.matches("[calibration]").count(), 1);
    assert!(twice.contains("\nname = \"Western Pacific 2021 (calibrated)\"\n"));
    assert!(!twice.contains("(calibrated) (calibrated)"));
    let twice = mission::parse(&twice, CALIBRATED).unwrap();
    // Already fitted: the scale stays within its standard error.
    assert!((twice.drag.scale - m.drag.scale).abs() < 0.01);
}

#[test]
fn the_tui_calls_find_the_calibrated_model() {
    let m = mission::embedded();
    let log = sea_trial();
    let before = compare::log_rms_m(&m, &m.design, m.site.depth_m, &log);
    let calibrated = calibrate::calibrated_mission(&m, &log).expect("fits");
    let after = compare::log_rms_m(&calibrated, &m.design, m.site.depth_m, &log);
    assert!(after * 5.0 <= before, "{before} -> {after}");
    let (shipped, _) = lander::load::mission(Some(Path::new(CALIBRATED))).unwrap();
    assert_eq!(calibrated.drag, shipped.drag);
    // And back: the calibrated file's pre-calibration model is the paper's.
    let paper = calibrate::uncalibrated(&shipped).expect("it is calibrated");
    assert_eq!(paper.drag, m.drag);
    assert_eq!(paper.lander, m.lander);
    assert_eq!(paper.model_fingerprint(), m.model_fingerprint());
    assert!(calibrate::uncalibrated(&m).is_none());
}

/// The mesh study's rows for one mesh as a `velocity_m_s,force_n` table.
fn mesh_table(study: &str, keep: impl Fn(f64) -> bool) -> String {
    let mut out = String::from("velocity_m_s,force_n\n");
    for line in study.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cells: Vec<f64> = line.split(',').map(|c| c.trim().parse().unwrap()).collect();
        if keep(cells[0]) {
            out.push_str(&format!("0.1,{}\n1.0,{}\n", cells[2], cells[3]));
        }
    }
    out
}

#[test]
fn paper_mesh_study_gives_the_papers_drag() {
    let study = std::fs::read_to_string("tests/data/paper-mesh-study.csv").unwrap();
    // The mesh the paper chose (basic size 0.09 m) gives Eq. 6 back: 686.5 v² − 0.3 v.
    let chosen =
        coeffs::fit_drag(&mesh_table(&study, |m| (m - 0.09).abs() < 1e-9), "0.09").unwrap();
    assert!(
        (chosen.quadratic_n_s2_m2 - 686.5).abs() < 0.1,
        "{}",
        chosen.quadratic_n_s2_m2
    );
    assert!(
        (chosen.linear_n_s_m + 0.3).abs() < 0.1,
        "{}",
        chosen.linear_n_s_m
    );
    // Every mesh together still gives a sensible coefficient, drag at 1 m/s ≈ 686 N.
    let all = coeffs::fit_drag(&mesh_table(&study, |_| true), "all").unwrap();
    assert!(
        (all.force_at_n(1.0) - 686.0).abs() < 15.0,
        "{}",
        all.force_at_n(1.0)
    );
    assert!(all.fit.r_squared > 0.99 && all.fit.r_squared < 1.0);
    // The shipped example table (the three converged meshes).
    let shipped = std::fs::read_to_string("tests/data/mesh-study-drag.csv").unwrap();
    let f = coeffs::fit_drag(&shipped, "mesh-study-drag.csv").unwrap();
    assert!(
        (f.force_at_n(1.0) - 686.0).abs() < 5.0,
        "{}",
        f.force_at_n(1.0)
    );
}

#[test]
fn table_3_ramp_runs_give_the_papers_added_mass() {
    let t3 = std::fs::read_to_string("tests/data/paper-added-mass.csv").unwrap();
    let mut table = String::from("acceleration_m_s2,force_difference_n\n");
    for line in t3.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let a: f64 = c[2].parse().unwrap();
        let m_a: f64 = c[4].parse().unwrap();
        table.push_str(&format!("{a},{}\n", a * m_a));
    }
    let f = coeffs::fit_added_mass(&table, "t3").unwrap();
    // Table 3's mean is 4103.5 kg; the least-squares fit weighs the faster ramps more.
    assert!(
        (f.added_mass_kg - 4103.5).abs() / 4103.5 < 0.01,
        "{}",
        f.added_mass_kg
    );
    let shipped = std::fs::read_to_string("tests/data/table3-added-mass.csv").unwrap();
    let g = coeffs::fit_added_mass(&shipped, "table3-added-mass.csv").unwrap();
    assert!((g.added_mass_kg - f.added_mass_kg).abs() < 0.01);
}

/// The comparison runs through the mission's water column, like every other prediction: the
/// sea-water mission's model depths are those of `physics::simulate` on that mission.
#[test]
fn comparison_follows_the_water_column() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let (sea, source) = lander::load::mission(Some(
        &root.join("missions/western-pacific-2021-seawater.toml"),
    ))
    .expect("sea-water mission loads");
    let log = lander::load::dive_logs(&sea, &source).expect("log")[0].clone();
    let depths = lander::calibrate::compare::model_depths_m(&sea, &sea.design, 5133.0, &log);
    let descent =
        lander::physics::simulate(&lander::physics::Model::new(&sea), &sea.design, 5133.0, 1.0);
    for (p, d) in log.points.iter().zip(&depths) {
        let direct = lander::calibrate::compare::depth_at_m(&descent.samples, p.t_s);
        assert!((d - direct).abs() < 0.5, "t {} s: {d} vs {direct}", p.t_s);
    }
    let paper = lander::mission::embedded();
    let rms_sea = lander::calibrate::compare::log_rms_m(&sea, &sea.design, 5133.0, &log);
    let rms_paper = lander::calibrate::compare::log_rms_m(&paper, &paper.design, 5133.0, &log);
    assert!(rms_sea > rms_paper + 100.0, "{rms_sea} vs {rms_paper}");
}
