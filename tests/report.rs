//! The pre-dive sheet: it holds the figures of the design it was made for, escapes text, and
//! refuses bad output paths without writing anything.

mod common;
use common::run;

use lander::mission;
use lander::report::{self, SheetFormat};

fn sheet_for(args: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("sheet.html");
    let o = out.to_str().expect("utf8");
    let mut all = vec!["report"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", o]);
    let (code, stdout, err) = run(&all);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(err.contains(&format!("lander: wrote {o}\n")), "{err}");
    std::fs::read_to_string(&out).expect("written")
}

#[test]
fn page_holds_the_figures_of_its_design() {
    let page = sheet_for(&["--spheres", "4", "--ballast", "510", "--plate", "0.83"]);
    let (_, json, _) = run(&[
        "simulate",
        "--spheres",
        "4",
        "--ballast",
        "510",
        "--plate",
        "0.83",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let f = |k: &str| v[k].as_f64().expect(k);
    for expected in [
        "<td>4</td>".to_string(),
        "510.0 kg".to_string(),
        "0.83 m²".to_string(),
        format!("{:.2} h", f("descent_time_h")),
        format!("{:.2} h", f("simulated_descent_time_h")),
        format!("{:.3} m/s", f("landing_velocity_m_s")),
        format!("{:.1} mm", f("subsidence_mm")),
        format!("{:.2} kg", f("net_weight_kg")),
        format!("{:.3} m/s", f("ascent_velocity_m_s")),
        format!("{:.2} h", f("ascent_time_h")),
        "(planned 4)".to_string(),
        "(planned 510.0 kg)".to_string(),
    ] {
        assert!(page.contains(&expected), "page lacks {expected}");
    }
    // Not the default design's figures (the log-miss line names the logged 392 kg dive, which
    // is not the design on the sheet).
    assert!(!page.contains("<td>392.0 kg</td>") && !page.contains("(planned 392.0 kg)"));
    assert!(page.contains("dive log sea-trial-2021.csv (5 spheres, ballast 392.0 kg"));
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(page.contains("<svg") && page.contains("class=\"descent\""));
    for blank in [
        "Release codes",
        "Drop time (UTC)",
        "Drop position",
        "Sign-off",
        "Acoustic release armed",
        "Acoustic release tested on deck",
        "Ballast weighed",
        "Flotation spheres counted",
    ] {
        assert!(page.contains(blank), "checklist lacks {blank}");
    }
    // Self-contained: nothing loaded from elsewhere.
    assert!(!page.contains("<script") && !page.contains("<link") && !page.contains("src="));
}

#[test]
fn sea_water_page_has_uncertainty_band_and_drift() {
    let page = sheet_for(&["missions/western-pacific-2021-seawater.toml"]);
    let (_, json, _) = run(&[
        "simulate",
        "missions/western-pacific-2021-seawater.toml",
        "--monte-carlo",
        "10000",
        "--seed",
        "1",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let mc = &v["monte_carlo"];
    let p = |k: &str, q: &str| mc[k][q].as_f64().expect("percentile");
    for (k, d) in [
        ("descent_time_h", 2),
        ("landing_velocity_m_s", 3),
        ("subsidence_mm", 1),
        ("ascent_time_h", 2),
    ] {
        for q in ["p5", "p50", "p95"] {
            let cell = format!("<td class=\"num\">{:.d$}</td>", p(k, q));
            assert!(page.contains(&cell), "page lacks {k} {q}: {cell}");
        }
    }
    assert!(page.contains("class=\"band\""));
    let landing = v["landing_offset_m"].as_f64().expect("drift");
    assert!(page.contains(&format!(
        "Landing point: {landing:.0} m from the drop point"
    )));
    assert!(page.contains("NOT READY"));
    assert!(page.contains("TEOS-10 profile"));
}

#[test]
fn mission_text_is_escaped() {
    let text = mission::load::EMBEDDED_DEFAULT
        .replacen(
            "name = \"Western Pacific 2021\"",
            "name = \"<script>alert('x')</script> & \\\"co\\\"\"",
            1,
        )
        .replacen(
            "name = \"Western Pacific, 134.84E 16.96N\"",
            "name = \"<b>site</b> | *bold*\"",
            1,
        );
    let m = mission::parse(&text, "<evil>.toml").expect("valid");
    let sheet = report::prepare(
        &lander::physics::Model::new(&m),
        "<evil>.toml",
        &m.design,
        5133.0,
        None,
        None,
    )
    .expect("ok");
    let html = report::render(&sheet, SheetFormat::Html);
    assert!(!html.contains("<script>"), "unescaped script");
    assert!(!html.contains("<b>site"), "unescaped site");
    assert!(html.contains("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;co&quot;"));
    assert!(html.contains("&lt;evil&gt;.toml"));
    let md = report::render(&sheet, SheetFormat::Markdown);
    assert!(!md.contains("<script>"));
    assert!(md.contains("&lt;b&gt;site&lt;/b&gt; \\| \\*bold\\*"));
}

#[test]
fn markdown_page_has_the_checklist() {
    let (code, out, err) = run(&["report", "--format", "md", "--release-after", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("# Pre-dive sheet: Western Pacific 2021"));
    assert!(out.contains("| Descent time from rest | 2.46 h |"), "{out}");
    assert!(out.contains("- [ ] Release codes"));
    assert!(out.contains("released 2.00 h after landing"));
    assert!(out.contains("<svg"));
}

#[test]
fn output_in_a_missing_folder_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("no/such/folder/sheet.html");
    let o = out.to_str().expect("utf8");
    let (code, stdout, err) = run(&["report", "--out", o]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("does not exist") && err.contains("sheet.html"),
        "{err}"
    );
    assert!(!dir.path().join("no").exists());
    // A folder as the output.
    let (code, _, err) = run(&["report", "--out", dir.path().to_str().expect("utf8")]);
    assert_eq!(code, 2);
    assert!(err.contains("is a folder"), "{err}");
    // Too many samples and a bad mission leave nothing behind either (0 turns it off).
    let target = dir.path().join("sheet.html");
    let t = target.to_str().expect("utf8");
    let (code, _, err) = run(&["report", "--monte-carlo", "1000001", "--out", t]);
    assert_eq!(code, 2);
    assert!(err.contains("from 0 to 1000000"), "{err}");
    let (code, _, _) = run(&["report", "--spheres", "0", "--out", t]);
    assert_eq!(code, 2);
    assert!(!target.exists());
    let leftovers = std::fs::read_dir(dir.path()).expect("dir").count();
    assert_eq!(leftovers, 0);
}
