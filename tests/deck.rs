//! The deck: the buoyancy budget, the inventory, `lander migrate`, `lander cruise`.

mod common;

use common::run;
use serde_json::Value;

/// The embedded default rewritten by hand as a schema-2 component list: the `[lander]` masses
/// and buoyancies become the frame, the sphere and the ballast entries.
fn paper_as_components() -> String {
    let text = common::default_text();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        if [
            "frame_mass_kg",
            "frame_net_buoyancy_kg",
            "sphere_buoyancy_kg",
            "ballast_density_kg_m3",
        ]
        .contains(&key)
        {
            continue;
        }
        if line.trim() == "schema = 1" {
            out.push_str("schema = 2\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out.push_str(
        "\n[[component]]\nname = \"frame\"\nrole = \"fixed\"\nweight_in_air_kg = 211.0\n\
         weight_in_water_kg = -85.0\nmeasured_in_density_kg_m3 = 1000.0\ndepth_rating_m = 7000.0\n\
         \n[[component]]\nname = \"glass sphere\"\nrole = \"sphere\"\nweight_in_air_kg = 17.0\n\
         weight_in_water_kg = -26.0\nmeasured_in_density_kg_m3 = 1000.0\ndepth_rating_m = 6700.0\n\
         \n[[component]]\nname = \"steel\"\nrole = \"ballast\"\ndensity_kg_m3 = 2869.69\n\
         depth_rating_m = 11000.0\n",
    );
    out
}

/// Whether `k` of a `simulate` report depends on the mission's dive log being found (a copy
/// in a temporary folder does not find the shipped log by its relative path): the calibrated
/// model's column and the log-miss warning.
fn needs_the_log(k: &str) -> bool {
    k == "calibrated" || k == "warnings"
}

/// The warnings other than the log-miss line.
fn plain_warnings(v: &Value) -> Vec<Value> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter(|w| {
                    !w.as_str()
                        .unwrap_or("")
                        .starts_with("the model misses its dive log")
                })
                .cloned()
                .collect()
        })
        .unwrap_or_default()
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn the_papers_lander_as_a_component_list_reproduces_every_schema_1_figure_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let two = write(&dir, "paper2.toml", &paper_as_components());
    let one = json(&["simulate", "--format", "json"]);
    let two = json(&["simulate", &two, "--format", "json"]);
    let one = one.as_object().unwrap();
    assert!(one.len() > 20);
    for (k, v) in one {
        if k == "mission_file" || needs_the_log(k) {
            continue;
        }
        assert_eq!(&two[k], v, "figure {k} differs");
    }
    assert_eq!(
        plain_warnings(&two["warnings"]),
        plain_warnings(&one["warnings"])
    );
    // The component list adds the deck checks beside the paper's.
    let deck = two["deck"]["checks"].as_array().unwrap();
    assert!(
        deck.iter()
            .any(|c| c["name"].as_str().unwrap().contains("glass sphere"))
    );
}

#[test]
fn migrate_keeps_comments_and_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "western-pacific-2021",
        "western-pacific-2021-seawater",
        "western-pacific-2021-calibrated",
    ] {
        let src = format!("missions/{name}.toml");
        let out = dir
            .path()
            .join(format!("{name}-2.toml"))
            .display()
            .to_string();
        let (code, _, err) = run(&["migrate", &src, "--write", &out]);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains("schema = 2"));
        assert!(text.contains("[[component]]"));
        // The frame's comment moved with its number.
        assert!(text.contains("`m_frame = 211`"), "{name}: comment lost");
        let a = json(&["simulate", &src, "--format", "json"]);
        let b = json(&["simulate", &out, "--format", "json"]);
        assert_eq!(
            plain_warnings(&b["warnings"]),
            plain_warnings(&a["warnings"])
        );
        for (k, v) in a.as_object().unwrap() {
            if k == "mission_file" || needs_the_log(k) {
                continue;
            }
            if (k == "verdict" || k == "verdict_line") && a["verdict"] == "ready" {
                // The migrated file's depth ratings are placeholders (the site depth, to be
                // replaced from the data sheets): a design that was ready waits for its deck.
                assert_eq!(b["verdict"], "deck_not_ready", "{name}: migrated verdict");
                continue;
            }
            match (v.as_f64(), b[k].as_f64()) {
                (Some(x), Some(y)) => assert!(
                    (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                    "{name}: {k} {x} vs {y}"
                ),
                _ => assert_eq!(&b[k], v, "{name}: {k}"),
            }
        }
    }
    let (code, _, err) = run(&["migrate", "missions/western-pacific-2021-deck.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("already schema 2"), "{err}");
}

#[test]
fn a_sphere_rated_6700_m_fails_at_7000_m_and_the_check_names_it() {
    let (code, out, _) = run(&[
        "check",
        "missions/western-pacific-2021-deck.toml",
        "--depth",
        "7000",
    ]);
    assert_eq!(code, 1);
    // A long check name has its figures on the line under it (80 columns).
    let lines: Vec<&str> = out.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.contains("depth rating: glass sphere"))
        .expect("the sphere's rating check");
    let line = format!("{} {}", lines[at], lines.get(at + 1).unwrap_or(&""));
    assert!(line.contains("FAIL") && line.contains("6700 m"), "{line}");
    assert!(line.contains("margin -1000 m"), "{line}");
}

fn deck_text() -> String {
    std::fs::read_to_string("missions/western-pacific-2021-deck.toml").unwrap()
}

fn bad_mission(edit: impl Fn(&str) -> String, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "bad.toml", &edit(&deck_text()));
    let (code, out, err) = run(&["simulate", &path]);
    assert_eq!(code, 2, "{out}");
    for e in expect {
        assert!(err.contains(e), "expected {e:?} in {err}");
    }
}

#[test]
fn bad_budgets_and_inventories_name_file_line_and_field() {
    bad_mission(
        |t| t.replacen("weight_in_air_kg = 211.0\n", "", 1),
        &["bad.toml:", "component[0].weight_in_air_kg", "is required"],
    );
    bad_mission(
        |t| t.replacen("count = 1\n", "count = -3\n", 1),
        &["component[0].count = -3", "whole number from 1"],
    );
    bad_mission(
        |t| t.replacen("depth_rating_m = 6700.0", "depth_rating_m = 0.0", 1),
        &["component[1].depth_rating_m = 0"],
    );
    bad_mission(
        |t| t.replacen("count = 80", "count = 2", 1),
        &["inventory", "bring more weights"],
    );
    bad_mission(
        |t| t.replacen("spheres = 6\n", "spheres = 2\n", 1),
        &["inventory", "at least 4 spheres", "2 are on hand"],
    );
    bad_mission(
        |t| t.replacen("count = 30", "count = -1", 1),
        &["inventory.weight[1].count = -1"],
    );
    // A line number points into the file.
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        &dir,
        "bad.toml",
        &deck_text().replacen("depth_rating_m = 6700.0", "depth_rating_m = 0.0", 1),
    );
    let (_, _, err) = run(&["check", &path]);
    let line = deck_text()
        .lines()
        .position(|l| l == "depth_rating_m = 6700.0")
        .unwrap()
        + 1;
    assert!(err.contains(&format!("bad.toml:{line}:")), "{err}");
}

const STATIONS: &str = "assets/cruise/western-pacific-2021-stations.csv";

#[test]
fn the_shipped_cruise_prints_its_plan() {
    let (code, out, err) = run(&["cruise", STATIONS, "--monte-carlo", "500"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("5 stations"), "{out}");
    for name in ["WP21-01", "WP21-02", "WP21-03", "WP21-04", "WP21-05"] {
        assert!(out.contains(name));
    }
    assert!(out.contains("25 kg steel weight"));
    assert!(!out.contains("NOT PLANNED"), "{out}");
    let v = json(&[
        "cruise",
        STATIONS,
        "--format",
        "json",
        "--monte-carlo",
        "200",
    ]);
    let stations = v["stations"].as_array().unwrap();
    assert_eq!(stations.len(), 5);
    for s in stations {
        for k in ["name", "depth_m", "spheres", "ballast_kg", "plate_area_m2"] {
            assert!(!s[k].is_null(), "{k} missing in {s}");
        }
        let b = s["ballast_kg"].as_f64().unwrap();
        let loaded: f64 = s["loading"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["mass_kg"].as_f64().unwrap())
            .sum();
        assert!((b - loaded).abs() < 1e-9, "loading {loaded} != ballast {b}");
    }
    // Station 3 asks for a 1.2 h descent: its design is the buildable one nearest it.
    let t = stations[2]["descent_time_h"].as_f64().unwrap();
    assert!((t - 1.2).abs() < 0.1, "{t}");
}

#[test]
fn the_stock_runs_out_and_the_first_station_it_cannot_load_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let mission = write(
        &dir,
        "m.toml",
        &deck_text().replacen("count = 80", "count = 50", 1),
    );
    let (code, out, err) = run(&["cruise", STATIONS, &mission, "--monte-carlo", "0"]);
    // A station it cannot plan: exit 1, as `check` for a failed check.
    assert_eq!(code, 1, "{err}");
    let warn = out
        .lines()
        .find(|l| l.starts_with("warning: the deck cannot load station"))
        .expect(&out);
    assert!(warn.contains("bring more weights"), "{warn}");
    let (_, ok, _) = run(&["cruise", STATIONS, "--monte-carlo", "0"]);
    assert!(!ok.contains("cannot load"), "{ok}");
}

#[test]
fn the_html_has_a_page_per_station_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cruise.html");
    let (code, _, err) = run(&[
        "cruise",
        STATIONS,
        "--monte-carlo",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&out).unwrap();
    assert_eq!(html.matches("<section class=\"page\">").count(), 6);
    assert!(html.contains("Timeline"));
    assert!(
        html.contains("Load 1 × plate"),
        "loading list on the checklist"
    );
}

#[test]
fn bad_station_lists_name_file_line_and_field_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.html");
    let cases = [
        (
            "name,latitude,longitude,depth_m\nA,16,134,deep\n",
            "s.csv:2: depth_m = 'deep': is not a number",
        ),
        (
            "name,latitude,depth_m\nA,16,5000\n",
            "s.csv:1: longitude: column missing",
        ),
        (
            "name,latitude,longitude,depth_m\nA,16,134,5000\nA,16,134,4000\n",
            "s.csv:3: name = 'A': duplicate",
        ),
        (
            "name,latitude,longitude,depth_m\nA,95,134,5000\n",
            "s.csv:2: latitude = '95'",
        ),
    ];
    for (text, expect) in cases {
        let path = write(&dir, "s.csv", text);
        let (code, _, err) = run(&["cruise", &path, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 2, "{text}");
        assert!(err.contains(expect), "expected {expect:?} in {err}");
        assert!(!out.exists());
    }
    // A mission without an inventory cannot plan a cruise.
    let path = write(
        &dir,
        "s.csv",
        "name,latitude,longitude,depth_m\nA,16,134,5000\n",
    );
    let (code, _, err) = run(&["cruise", &path, "missions/western-pacific-2021.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("buoyancy budget"), "{err}");
}
