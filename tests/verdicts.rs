//! What the dive will do, said plainly: the calibrated model's prediction beside the mission's
//! in `check`, `simulate` and the sheet, the logged dive named, the log on the sheet's plot,
//! the Monte Carlo on by default, and verdicts in words (a floating design, a deck that cannot
//! build the design, placeholder ratings, the buildable optimiser's summary).

mod common;

use common::run;

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert!(code == 0 || code == 1, "{args:?}: exit {code}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

#[test]
fn check_json_carries_both_predictions_and_the_warning() {
    let v = json(&["check", "--format", "json"]);
    let warnings = v["warnings"].as_array().expect("warnings");
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap_or("").starts_with(
                "the model misses its dive log sea-trial-2021.csv (5 spheres, ballast 392.0 kg"
            )),
        "{warnings:?}"
    );
    let c = &v["calibrated"];
    assert_eq!(c["log"], "sea-trial-2021.csv");
    assert_eq!(
        c["label"],
        "calibrated to sea-trial-2021.csv, drag scale 0.4507"
    );
    assert_eq!(c["fit"], "drag");
    assert_eq!(c["parameter"], "drag.scale");
    assert_eq!(c["value"], 0.4507);
    assert_eq!(c["log_dive"]["ballast_kg"], 392.0);
    let observed = c["observed_landing_min"].as_f64().unwrap();
    let model = c["model_landing_min"].as_f64().unwrap();
    let calibrated = c["calibrated_landing_min"].as_f64().unwrap();
    assert!((observed - 96.3).abs() < 0.1, "{observed}");
    assert!((model - 147.9).abs() < 0.1, "{model}");
    assert!((calibrated - 99.3).abs() < 0.1, "{calibrated}");
    assert_eq!(
        c["shipped_mission"],
        "missions/western-pacific-2021-calibrated.toml"
    );
    // The calibrated model is faster: the design's descent time is shorter than the mission's.
    let t_mission = v["checks"][1]["value"].as_f64().unwrap();
    let t_cal = c["descent_time_h"].as_f64().unwrap();
    assert!(t_cal < 0.75 * t_mission, "{t_cal} vs {t_mission}");
    assert_eq!(c["verdict_differs"], false);
    assert_eq!(v["feasible"], true);
}

#[test]
fn check_shows_the_calibrated_column_and_whether_the_verdict_would_differ() {
    // 4 spheres, 510 kg, 0.83 m²: fast, 42.2 mm by the paper's model; calibrated it sinks into
    // the seabed (61.6 mm): the verdict stays the mission's (exit 0) and says it would differ.
    let (code, out, err) = run(&[
        "check",
        "--spheres",
        "4",
        "--ballast",
        "510",
        "--plate",
        "0.83",
    ]);
    assert_eq!(code, 0, "{err}");
    // The lines wrap at 80 columns: compare the words.
    let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains(
            "mission's model (gives the verdict); under each check, the model calibrated to \
             sea-trial-2021.csv, drag scale 0.4507"
        ),
        "{out}"
    );
    let subsidence = out
        .lines()
        .position(|l| l.contains("PASS  subsidence"))
        .expect("subsidence line");
    let calibrated = out.lines().nth(subsidence + 1).unwrap_or("");
    assert!(
        calibrated.starts_with("    calibrated ✗")
            && calibrated.contains("61.6 mm")
            && calibrated.ends_with("margin -16.6 mm"),
        "{out}"
    );
    assert!(
        out.contains("\nREADY: all checks pass (the mission declares no uncertainty)\n"),
        "{out}"
    );
    assert!(
        words.contains(
            "This verdict follows the mission's model, the one the mission file declares; the \
             model calibrated to sea-trial-2021.csv, drag scale 0.4507, fitted to one logged \
             dive and not adopted by the mission, would give NOT READY: 1 check fails \
             (subsidence)."
        ),
        "{out}"
    );
    assert!(
        out.contains("missions/western-pacific-2021-calibrated.toml"),
        "{out}"
    );
    // The warning names the logged dive, not the design asked about.
    assert!(
        err.contains(
            "the model misses its dive log sea-trial-2021.csv (5 spheres, ballast 392.0 kg, plate \
             0.96 m², 5133 m): for that dive it lands after 147.9 min"
        ),
        "{err}"
    );
    let v = json(&[
        "check",
        "--spheres",
        "4",
        "--ballast",
        "510",
        "--plate",
        "0.83",
        "--format",
        "json",
    ]);
    assert_eq!(v["calibrated"]["verdict_differs"], true);
    assert_eq!(v["calibrated"]["feasible"], false);
}

#[test]
fn a_calibrated_mission_has_no_second_column() {
    let (code, out, _) = run(&["check", "missions/western-pacific-2021-calibrated.toml"]);
    assert_eq!(code, 0);
    assert!(!out.contains("calibrated to"), "{out}");
    let v = json(&[
        "check",
        "missions/western-pacific-2021-calibrated.toml",
        "--format",
        "json",
    ]);
    assert!(v.get("calibrated").is_none());
}

#[test]
fn simulate_puts_the_calibrated_prediction_beside_the_mission_s() {
    let (code, out, _) = run(&["simulate"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("Prediction                mission's model     calibrated\n"),
        "{out}"
    );
    let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains(
            "Beside the mission's model: the model calibrated to sea-trial-2021.csv, drag scale \
             0.4507, for the log's dive: 5 spheres, ballast 392.0 kg, plate 0.96 m², 5133 m"
        ),
        "{out}"
    );
    assert!(
        out.contains("Descent time (steady)     2.46 h              1.65 h"),
        "{out}"
    );
    assert!(
        out.contains("Log's dive, landing       147.9 min           99.3 min (the log: 96.3 min)"),
        "{out}"
    );
    let v = json(&["simulate", "--format", "json"]);
    assert!(
        v["calibrated"]["simulated_descent_time_h"]
            .as_f64()
            .unwrap()
            < 1.7
    );
    assert!(
        v["warnings"][0]
            .as_str()
            .unwrap()
            .contains("sea-trial-2021.csv")
    );
}

#[test]
fn a_floating_design_says_it_will_not_sink() {
    let (code, out, _) = run(&["check", "--spheres", "6", "--ballast", "200"]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = out.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.contains("net weight in water"))
        .expect("sinks line");
    assert!(lines[at].contains("✗ FAIL"), "{out}");
    assert!(lines[at].ends_with("margin -110.7 kg"), "{out}");
    assert_eq!(lines[at + 1].trim(), "it floats: it will not sink", "{out}");
}

#[test]
fn a_design_the_inventory_cannot_build_is_not_deck_ready() {
    let (code, out, _) = run(&[
        "check",
        "missions/western-pacific-2021-deck.toml",
        "--spheres",
        "7",
        "--ballast",
        "500",
    ]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("DECK NOT READY: the inventory cannot build it"),
        "{out}"
    );
    assert!(!out.contains("DECK READY"), "{out}");
    // Its own design the deck can build: ready, exit 0.
    let (code, out, _) = run(&["check", "missions/western-pacific-2021-deck.toml"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("DECK READY: all"), "{out}");
}

#[test]
fn placeholder_depth_ratings_are_said_to_be_placeholders() {
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("migrated.toml");
    let out_path = out_file.to_str().unwrap();
    let (code, _, err) = run(&[
        "migrate",
        "missions/western-pacific-2021.toml",
        "--write",
        out_path,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, _) = run(&["check", out_path]);
    assert_eq!(
        code, 1,
        "placeholder ratings do not make a deck ready:\n{out}"
    );
    assert!(
        out.contains("? PLACEHOLDER  depth rating: frame  5133 m >= 5133 m"),
        "{out}"
    );
    assert!(
        out.contains("the site depth `lander migrate` wrote, not a rating"),
        "{out}"
    );
    assert!(
        out.contains("DECK NOT READY: 2 depth ratings are placeholders"),
        "{out}"
    );
    // A real rating (the weight stack's 11000 m) still passes as such.
    assert!(out.contains("✓ PASS  depth rating: weight stack"), "{out}");
    let v = json(&["check", out_path, "--format", "json"]);
    let deck = v["deck"]["checks"].as_array().unwrap();
    assert_eq!(deck.iter().filter(|c| c["placeholder"] == true).count(), 2);
    // The sheet marks them too.
    let (code, page, _) = run(&["report", out_path, "--format", "md", "--monte-carlo", "0"]);
    assert_eq!(code, 0);
    assert!(page.contains("? PLACEHOLDER"), "{page}");
    assert!(page.contains("NOT READY"), "{page}");
}

#[test]
fn the_sheet_shows_the_two_columns_the_log_and_the_monte_carlo_by_default() {
    let (code, page, _) = run(&["report", "--format", "md"]);
    assert_eq!(code, 0);
    assert!(
        page.contains(
            "| Figure | Mission's model | calibrated to sea-trial-2021.csv, drag scale 0.4507 | p5 | p50 | p95 |"
        ),
        "{page}"
    );
    assert!(
        page.contains("| Descent time, steady (Eq. 11) | 2.46 h | 1.65 h |"),
        "{page}"
    );
    assert!(
        page.contains("Monte Carlo p5 / p50 / p95 (10000 samples, seed 1)"),
        "{page}"
    );
    assert!(!page.contains("no Monte Carlo"), "{page}");
    assert!(
        page.contains("--monte-carlo 0\\` leaves the columns out"),
        "{page}"
    );
    assert!(
        page.contains(
            "\n# READY: all checks pass (the mission declares no uncertainty)\n\nThe verdict \
             follows the mission's model; the model calibrated to sea-trial-2021.csv, drag scale \
             0.4507 gives the same verdict.\n"
        ),
        "{page}"
    );
    assert!(
        page.contains("missions/western-pacific-2021-calibrated.toml"),
        "{page}"
    );
    // The plot: the log's twelve fixes, the calibrated descent, and a legend naming both.
    assert_eq!(
        page.matches("<circle cx=").count(),
        12 + 1,
        "fixes + the legend's mark"
    );
    assert!(page.contains("<polyline class=\"calibrated\""), "{page}");
    assert!(page.contains("<g class=\"legend\""), "{page}");
    assert!(
        page.contains("dive log sea-trial-2021.csv (5 spheres, 392.0 kg dive)"),
        "{page}"
    );
    // Off: no Monte Carlo columns at all.
    let (code, page, _) = run(&["report", "--format", "md", "--monte-carlo", "0"]);
    assert_eq!(code, 0);
    assert!(!page.contains("p50"), "{page}");
    assert!(!page.contains("P(fail)"), "{page}");
    let (code, _, err) = run(&["report", "--monte-carlo", "-1"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn buildable_optimize_names_the_knee_and_the_nearest_design_in_their_own_column() {
    let (code, out, err) = run(&[
        "optimize",
        "missions/western-pacific-2021-deck.toml",
        "--buildable",
        "--target-time",
        "2.5",
    ]);
    assert_eq!(code, 0, "{err}");
    let knee = out
        .lines()
        .find(|l| l.starts_with("knee "))
        .expect("knee row");
    // The mark does not touch the sphere count.
    let cells: Vec<&str> = knee.split_whitespace().collect();
    assert_eq!(cells[0], "knee");
    assert!(matches!(cells[1], "4" | "5" | "6"), "{knee}");
    assert!(out.lines().any(|l| l.starts_with("target ")), "{out}");
    let nearest = out
        .lines()
        .find(|l| l.starts_with("nearest 2.5 h: "))
        .expect("nearest summary");
    let t: f64 = nearest
        .split("T ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .expect("a descent time");
    assert!((t - 2.5).abs() < 0.05, "{nearest}");
    assert!(out.lines().any(|l| l.starts_with("knee point: ")), "{out}");
    assert!(out.contains("Target design loading list"), "{out}");
}

#[test]
fn the_shipped_calibrated_missions_table_is_current() {
    for (fingerprint, path) in lander::calibrate::miss::SHIPPED_CALIBRATED {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let recorded = text
            .lines()
            .find_map(|l| l.strip_prefix("base_fingerprint = "))
            .unwrap_or_else(|| panic!("{path}: no base_fingerprint"))
            .trim_matches('"');
        assert_eq!(recorded, fingerprint, "{path}");
    }
    assert_eq!(
        lander::calibrate::miss::shipped_calibrated(&lander::mission::embedded()),
        Some("missions/western-pacific-2021-calibrated.toml")
    );
}

#[test]
fn the_sheet_chapter_s_two_column_table_is_what_report_prints() {
    let chapter = include_str!("../docs/src/sheet.md");
    let rows: Vec<&str> = chapter
        .lines()
        .skip_while(|l| !l.starts_with("| Figure | Mission's model | calibrated"))
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert!(rows.len() >= 4, "{rows:?}");
    let (code, page, _) = run(&["report", "--format", "md", "--monte-carlo", "0"]);
    assert_eq!(code, 0);
    for row in rows {
        // The manual marks figures it quotes (`<!--f NAME-->0.4507<!--/f-->`, checked by the
        // docs test); the sheet prints the bare figure.
        let row = common::without_figure_marks(row);
        assert!(
            page.contains(&row),
            "the chapter shows `{row}`; the sheet:\n{page}"
        );
    }
}

#[test]
fn check_and_simulate_fit_an_80_column_terminal() {
    let cases: [&[&str]; 7] = [
        &["check"],
        &[
            "check",
            "--spheres",
            "4",
            "--ballast",
            "510",
            "--plate",
            "0.83",
        ],
        &["check", "missions/western-pacific-2021-deck.toml"],
        &["check", "--spheres", "6", "--ballast", "200"],
        &["simulate"],
        &["simulate", "missions/western-pacific-2021-deck.toml"],
        &["simulate", "missions/western-pacific-2021-seawater.toml"],
    ];
    for args in cases {
        let (code, out, err) = run(args);
        assert!(code == 0 || code == 1, "{args:?}: exit {code}: {err}");
        // The calibrated model is shown in these: it must be in the narrow layout too.
        if args != ["check", "--spheres", "6", "--ballast", "200"] {
            assert!(out.contains("calibrated ✓"), "{args:?}:\n{out}");
        }
        for line in out.lines() {
            assert!(
                line.chars().count() <= 80,
                "{args:?}: a line of {} characters:\n{line}\n{out}",
                line.chars().count()
            );
        }
    }
}

/// The sea-water mission at 412 kg: every check passes by a hair (2.99 h of 3), but half the
/// Monte Carlo's dives take longer than 3 h.
const AT_RISK: [&str; 4] = [
    "check",
    "missions/western-pacific-2021-seawater.toml",
    "--ballast",
    "412",
];

#[test]
fn a_design_whose_checks_pass_but_whose_dives_often_fail_is_at_risk_and_check_exits_1() {
    let (code, out, err) = run(&AT_RISK);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("✓ PASS  descent time             2.99 h"),
        "{out}"
    );
    assert!(
        out.contains(
            "\nAT RISK: the descent takes longer than 3 h in 49.4 % of dives (5 % allowed)\n"
        ),
        "{out}"
    );
    assert!(!out.contains("\nREADY"), "{out}");
    // The calibrated model lands in 1.56 h: it would give READY, and the line says which
    // verdict is given and why.
    let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains(
            "This verdict follows the mission's model, the one the mission file declares; the \
             model calibrated to sea-trial-2021.csv, weight trim +72.3 kg, fitted to one logged \
             dive and not adopted by the mission, would give READY"
        ),
        "{out}"
    );
    let mut args = AT_RISK.to_vec();
    args.extend(["--format", "json"]);
    let v = json(&args);
    assert_eq!(v["verdict"], "at_risk");
    assert_eq!(v["feasible"], true, "the checks themselves pass");
    assert_eq!(v["max_failure_probability"], 0.05);
    assert_eq!(v["verdict_samples"], 10000);
    let p = v["failure_probability"]
        .as_f64()
        .expect("failure_probability");
    assert!((p - 0.494).abs() < 0.001, "{p}");
    let checks = v["checks"].as_array().expect("checks");
    assert_eq!(checks[1]["name"], "descent_time");
    assert_eq!(checks[1]["failure_probability"], p);
    assert_eq!(checks[0]["failure_probability"], 0.0);
    assert_eq!(checks[2]["failure_probability"], 0.0);
    assert_eq!(v["rises_failure_probability"], 0.0);
    assert_eq!(v["calibrated"]["verdict"], "ready");
    assert_eq!(v["calibrated"]["verdict_differs"], true);
    // Seeded: the same figures on every run.
    assert_eq!(json(&args)["failure_probability"], v["failure_probability"]);
}

#[test]
fn the_sheet_gives_the_verdict_of_check_first_as_big_as_its_title_and_says_which_it_follows() {
    let mut args = AT_RISK.to_vec();
    args.extend(["--format", "json"]);
    let v = json(&args);
    let line = v["verdict_line"].as_str().expect("verdict_line");
    assert!(line.starts_with("AT RISK: "), "{line}");
    let mut sheet = AT_RISK.to_vec();
    sheet[0] = "report";
    // Other samples and seed on the sheet's columns: the verdict is still check's.
    sheet.extend(["--monte-carlo", "500", "--seed", "7"]);
    let (code, page, err) = run(&sheet);
    assert_eq!(code, 0, "{err}");
    let verdict = format!(
        "<p class=\"verdict at_risk\">{}</p>",
        lander::report::escape_html(line)
    );
    let at = page.find(&verdict).expect("the verdict line");
    assert!(
        at < page.find("<h2>").expect("sections"),
        "before the first section"
    );
    assert!(
        page.contains("h1, .verdict { font-size: 15pt;"),
        "the title's size"
    );
    let follows = lander::report::escape_html(
        "This verdict follows the mission's model, the one the mission file declares; the \
         model calibrated to sea-trial-2021.csv, weight trim +72.3 kg, fitted to one logged \
         dive and not adopted by the mission, would give READY",
    );
    assert!(page[at..].contains(&follows), "{page}");
    assert!(!page.contains("would differ"), "{page}");
    sheet.extend(["--format", "md"]);
    let (code, md, err) = run(&sheet);
    assert_eq!(code, 0, "{err}");
    let heading = format!("\n# {}\n", lander::report::escape_markdown(line));
    assert!(md.contains(&heading), "{md}");
    assert!(md.find(&heading) < md.find("\n## "), "{md}");
}

#[test]
fn the_mission_key_sets_the_threshold_and_is_range_checked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string("missions/western-pacific-2021-seawater.toml")
        .expect("shipped mission");
    let at = |limit: &str| {
        let path = dir.path().join(format!("m{limit}.toml"));
        // Without its dive log (the path is relative to the shipped file): the verdict needs
        // none.
        let body = text
            .replace(
                "max_failure_probability = 0.05",
                &format!("max_failure_probability = {limit}"),
            )
            .replace(
                "dive_logs = [\"../assets/logs/sea-trial-2021.csv\"]",
                "dive_logs = []",
            );
        assert_ne!(body, text, "the key is in the shipped mission");
        std::fs::write(&path, body).expect("write");
        let p = path.to_string_lossy().into_owned();
        let (code, out, err) = run(&["check", &p, "--ballast", "412", "--format", "json"]);
        (code, out, err)
    };
    let (code, out, err) = at("0.6");
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["verdict"], "ready");
    assert_eq!(v["max_failure_probability"], 0.6);
    let (code, _, err) = at("1.5");
    assert_eq!(code, 2);
    assert!(
        err.contains("limits.max_failure_probability") && err.contains("1.5"),
        "{err}"
    );
}
