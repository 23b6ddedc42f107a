//! One way in, one way out, one voice: every input read through the bounded reader, every
//! output through one writer, every diagnostic `lander: error|warning|hint: …` on standard
//! error, with echoed input escaped.

mod common;
use common::run;

use std::path::Path;

const DECK: &str = "missions/western-pacific-2021-deck.toml";
const STATIONS: &str = "assets/cruise/western-pacific-2021-stations.csv";

/// Every line of standard error is one of the program's message forms.
fn one_voice(err: &str) {
    for l in err.lines() {
        assert!(
            l.starts_with("lander: ") || l.starts_with("  "),
            "not a lander message: {l:?}\n{err}"
        );
    }
    assert!(
        !err.chars().any(|c| c.is_control() && c != '\n'),
        "raw control characters: {err:?}"
    );
}

#[test]
fn endless_inputs_are_refused_by_every_command() {
    let cases: Vec<Vec<&str>> = vec![
        vec!["ctd", "/dev/zero"],
        vec!["cruise", "/dev/zero", DECK],
        vec!["import-track", "/dev/zero", "--out", "/dev/null"],
    ];
    for args in cases {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert!(
            err.starts_with("lander: error: /dev/zero: is larger than"),
            "{args:?}: {err}"
        );
        one_voice(&err);
    }
}

#[test]
fn a_missing_argument_is_named() {
    for (args, name) in [
        (vec!["sweep"], "--x <X>"),
        (vec!["completions"], "<SHELL>"),
        (vec!["live"], "--udp"),
        (vec!["cruise"], "<STATIONS.csv>"),
        (vec!["migrate"], "<FILE>"),
        (vec!["ctd"], "<FILE.cnv>"),
        (vec!["import-track"], "--out <LOG.csv>"),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        let command = format!("lander {}", args[0]);
        assert!(
            err.starts_with(&format!("lander: error: {command}: missing the required")),
            "{err}"
        );
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(err.contains(&format!("(see {command} --help)")), "{err}");
    }
}

#[test]
fn warnings_go_to_standard_error_and_into_json() {
    for command in ["check", "simulate"] {
        let (code, out, err) = run(&[command, "--plate", "1.5"]);
        assert!(code == 0 || code == 1, "{err}");
        assert!(!out.contains("warning"), "{command}: {out}");
        assert!(
            err.contains("lander: warning: plate area 1.5 m² is outside"),
            "{command}: {err}"
        );
        one_voice(&err);
        let (_, json, _) = run(&[command, "--plate", "1.5", "--format", "json"]);
        let v: serde_json::Value = serde_json::from_str(&json).expect("json");
        let warnings = v["warnings"].as_array().expect("warnings");
        assert!(
            warnings
                .iter()
                .any(|w| w.as_str().is_some_and(|w| w.contains("plate area 1.5 m²"))),
            "{command}: {json}"
        );
    }
}

#[test]
fn control_bytes_of_the_input_never_reach_the_terminal() {
    let dir = tempfile::tempdir().expect("tmp");
    let cnv = dir.path().join("bad.cnv");
    std::fs::write(&cnv, b"\x01\x1b[31mred\x07\n* NUL\x00inside 1\x002\n").expect("write");
    let (code, _, err) = run(&["ctd", cnv.to_str().expect("utf8")]);
    assert_eq!(code, 2);
    assert!(err.contains("\\u{1b}[31mred\\u{7}"), "{err}");
    one_voice(&err);
    let csv = dir.path().join("st.csv");
    std::fs::write(
        &csv,
        b"name,latitude,longitude,depth_m\nst1,1\x002,3,3000\n",
    )
    .expect("write");
    let (code, _, err) = run(&["cruise", csv.to_str().expect("utf8"), DECK]);
    assert_eq!(code, 2);
    assert!(err.contains("\\u{0}"), "{err}");
    one_voice(&err);
}

#[test]
fn written_files_are_reported_one_way() {
    let dir = tempfile::tempdir().expect("tmp");
    let p = |name: &str| dir.path().join(name).display().to_string();
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec!["man".into(), "--out".into(), p("lander.1")],
            p("lander.1"),
        ),
        (
            vec![
                "migrate".into(),
                "missions/western-pacific-2021.toml".into(),
                "--write".into(),
                p("m2.toml"),
            ],
            p("m2.toml"),
        ),
        (
            vec!["report".into(), "--out".into(), p("sheet.html")],
            p("sheet.html"),
        ),
        (
            vec!["simulate".into(), "--trace".into(), p("trace.csv")],
            p("trace.csv"),
        ),
        (
            vec![
                "fit-plate".into(),
                "tests/data/plate-factor-eq9.csv".into(),
                "--write".into(),
                p("fit.toml"),
            ],
            p("fit.toml"),
        ),
    ];
    for (args, path) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(
            err.lines().any(|l| l == format!("lander: wrote {path}")),
            "{args:?}: {err}"
        );
        assert!(!out.to_lowercase().contains("wrote"), "{args:?}: {out}");
        assert!(Path::new(&path).exists());
        one_voice(&err);
    }
}

#[test]
fn buildable_csv_obeys_force_and_standard_output() {
    let dir = tempfile::tempdir().expect("tmp");
    let ro = dir.path().join("ro.csv");
    std::fs::write(&ro, "old").expect("write");
    let mut perms = std::fs::metadata(&ro).expect("meta").permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&ro, perms).expect("chmod");
    let ro_s = ro.to_str().expect("utf8");
    let base = [
        "optimize",
        DECK,
        "--buildable",
        "--evaluations",
        "600",
        "--population",
        "20",
    ];
    let mut args = base.to_vec();
    args.extend(["--out", ro_s]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("read-only") && err.contains("--force"),
        "{err}"
    );
    args.push("--force");
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read_to_string(&ro)
            .expect("read")
            .starts_with("spheres,ballast_kg"),
        "forced"
    );
    let mut args = base.to_vec();
    args.extend(["--out", "-"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("spheres,ballast_kg,"), "{out}");
    let mut rows = csv::Reader::from_reader(out.as_bytes());
    let width = rows.headers().expect("header").len();
    for r in rows.records() {
        assert_eq!(
            r.expect("a CSV row").len(),
            width,
            "only CSV on stdout: {out}"
        );
    }
    assert!(!err.is_empty(), "the summary goes to standard error");
}

/// A deck mission whose text is edited by `edit`, written into `dir`.
fn deck_with(dir: &Path, edit: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(DECK).expect("deck");
    let path = dir.join("m.toml");
    std::fs::write(&path, edit(&text)).expect("write");
    path.display().to_string()
}

#[test]
fn repeated_names_are_refused_with_their_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = deck_with(dir.path(), |t| {
        t.replace(
            "name = \"steel weight stack\"",
            "name = \"glass sphere NMS-FS-6700-17RO\"",
        )
    });
    let (code, _, err) = run(&["check", &m]);
    assert_eq!(code, 2, "{err}");
    let text = std::fs::read_to_string(&m).expect("read");
    let line = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("name = \"glass sphere NMS-FS-6700-17RO\""))
        .nth(1)
        .map(|(i, _)| i + 1)
        .expect("two");
    assert!(
        err.starts_with(&format!("lander: error: {m}:{line}:"))
            && err.contains("component[2].name"),
        "{err}"
    );
    assert!(err.contains("component[1] has this name already"), "{err}");

    let m = deck_with(dir.path(), |t| {
        t.replace(
            "name = \"5 kg steel weight\"",
            "name = \"25 kg steel weight\"",
        )
    });
    let (code, _, err) = run(&["check", &m]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("inventory.weight[1].name"), "{err}");
    assert!(err.contains(&format!("lander: error: {m}:")), "{err}");
}

#[test]
fn gravity_out_of_range_names_its_line_and_column() {
    let dir = tempfile::tempdir().expect("tmp");
    for mission in std::fs::read_dir("missions").expect("missions") {
        let mission = mission.expect("entry").path();
        let text = std::fs::read_to_string(&mission).expect("read");
        let bad = text.replace("gravity_m_s2 = 9.8", "gravity_m_s2 = 0");
        assert_ne!(bad, text, "{}", mission.display());
        let path = dir.path().join("g.toml");
        std::fs::write(&path, bad).expect("write");
        let shown = path.display().to_string();
        let (code, _, err) = run(&["check", &shown]);
        assert_eq!(code, 2);
        let prefix = format!("lander: error: {shown}:");
        let rest = err.strip_prefix(&prefix).unwrap_or_else(|| panic!("{err}"));
        let mut parts = rest.splitn(3, ':');
        let line: usize = parts.next().and_then(|l| l.parse().ok()).expect("line");
        let column: usize = parts.next().and_then(|c| c.parse().ok()).expect("column");
        assert!(line > 1 && column > 1, "{err}");
        assert!(err.contains("environment.gravity_m_s2 = 0"), "{err}");
    }
}

#[test]
fn cruise_html_goes_through_the_writer() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("cruise.html");
    let out_s = out.to_str().expect("utf8");
    let (code, stdout, err) = run(&[
        "cruise",
        STATIONS,
        DECK,
        "--monte-carlo",
        "0",
        "--out",
        out_s,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains(&format!("lander: wrote {out_s}")), "{err}");
    assert!(!stdout.contains("wrote"));
    let mut perms = std::fs::metadata(&out).expect("meta").permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&out, perms).expect("chmod");
    let (code, _, err) = run(&[
        "cruise",
        STATIONS,
        DECK,
        "--monte-carlo",
        "0",
        "--out",
        out_s,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--force"), "{err}");
    let (code, _, err) = run(&[
        "cruise",
        STATIONS,
        DECK,
        "--monte-carlo",
        "0",
        "--out",
        out_s,
        "--force",
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn help_lists_the_commands_as_a_dive_goes() {
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    let names: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(
        names,
        [
            "tui",
            "simulate",
            "check",
            "sweep",
            "optimize",
            "report",
            "ctd",
            "live",
            "import-track",
            "locate",
            "compare",
            "calibrate",
            "fit-drag",
            "fit-plate",
            "fit-added-mass",
            "cruise",
            "migrate",
            "completions",
            "man",
            "help"
        ]
    );
    let calibrate = out
        .lines()
        .find(|l| l.trim_start().starts_with("calibrate "))
        .expect("calibrate");
    assert!(
        calibrate.contains("weight trim") && !calibrate.contains("optionally"),
        "{calibrate}"
    );
}

#[test]
fn a_copy_written_elsewhere_keeps_its_dive_logs() {
    let dir = tempfile::tempdir().expect("tmp");
    let other = dir.path().join("other");
    std::fs::create_dir(&other).expect("dir");
    let x = other.join("x.toml");
    let x_s = x.to_str().expect("utf8");
    let m = "missions/western-pacific-2021.toml";
    let writes: Vec<Vec<&str>> = vec![
        vec![
            "ctd",
            "tests/data/ctd/north-pacific-small.cnv",
            "--mission",
            m,
            "--write",
            x_s,
        ],
        vec!["migrate", m, "--write", x_s],
        vec!["calibrate", m, "--write", x_s],
        vec![
            "fit-plate",
            "tests/data/plate-factor-eq9.csv",
            "--mission",
            m,
            "--write",
            x_s,
        ],
    ];
    for args in writes {
        let _ = std::fs::remove_file(&x);
        let (code, _, err) = run(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(!err.contains("do not resolve"), "{args:?}: {err}");
        let (code, out, err) = run(&["compare", x_s]);
        assert_eq!(code, 0, "{args:?}: compare the copy: {err}");
        assert!(out.contains("sea-trial-2021.csv"), "{out}");
        let text = std::fs::read_to_string(&x).expect("read");
        assert!(text.contains("\"../../"), "{args:?}: {text}");
    }
}

#[test]
fn csv_is_read_one_way_with_quotes_and_line_numbers() {
    let log =
        "# dive: spheres = 5\n\"time_s\",\"depth_m\"\n\n# a note\n\"0\",\"0\"\n60, 45\n120,90\n";
    let l = lander::divelog::parse(log, "q.csv").expect("quoted fields read");
    assert_eq!(l.points.len(), 3);
    assert_eq!(l.dive.spheres, Some(5));
    let bad = "time_s,depth_m\n# a note\n\n0,0\n60,\"4,5\"\n";
    let e = lander::divelog::parse(bad, "q.csv").expect_err("a quoted comma is one field");
    assert_eq!(e.line, Some(5), "{e}");
    assert!(e.message.contains("`4,5` is not a finite number"), "{e}");
    let table = "# plate factor\n\"plate_area_m2\",\"drag_factor\"\n0.8,1.2\n0.9,1.05\n1.0,1.0\n\"1.1\",1.04\n1.2,1.16\n";
    lander::calibrate::coeffs::fit_plate(table, "t.csv").expect("quoted fields read");
    let e = lander::calibrate::coeffs::fit_plate(
        "plate_area_m2,drag_factor\n\n# c\n0.8,\"1,2\"\n",
        "t.csv",
    )
    .expect_err("bad cell");
    let e = e.to_string();
    assert!(e.starts_with("t.csv:4:"), "{e}");
}

#[test]
fn names_with_control_characters_are_refused_before_they_are_shown() {
    let dir = tempfile::tempdir().expect("tmp");
    let text = std::fs::read_to_string("missions/western-pacific-2021.toml").expect("read");
    let bad = text.replacen(
        "name = \"Western Pacific 2021\"",
        "name = \"W\\u001b[31mP\"",
        1,
    );
    assert_ne!(bad, text);
    let m = dir.path().join("n.toml");
    std::fs::write(&m, bad).expect("write");
    let m_s = m.to_str().expect("utf8");
    let (code, out, err) = run(&["check", m_s]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.is_empty());
    assert!(
        err.starts_with(&format!("lander: error: {m_s}:10:")),
        "{err}"
    );
    assert!(err.contains("printable"), "{err}");
    one_voice(&err);
    let csv = dir.path().join("st.csv");
    std::fs::write(
        &csv,
        b"name,latitude,longitude,depth_m\nst\x1b[31m1,16.9,134.8,3000\n",
    )
    .expect("write");
    let (code, out, err) = run(&[
        "cruise",
        csv.to_str().expect("utf8"),
        DECK,
        "--monte-carlo",
        "0",
    ]);
    assert_eq!(code, 2, "{out}");
    assert!(!out.contains('\u{1b}'), "{out:?}");
    assert!(
        err.contains(":2: name") && err.contains("control characters"),
        "{err}"
    );
    one_voice(&err);
}

#[test]
fn calibrate_json_carries_its_warning() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("x.toml");
    let out_s = out.to_str().expect("utf8");
    // The embedded default's logs are built in: a copy on disk cannot find them.
    let (code, json, err) = run(&["calibrate", "--write", out_s, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let w = v["warnings"].as_array().expect("warnings");
    assert_eq!(w.len(), 1, "{json}");
    let w = w[0].as_str().expect("text");
    assert!(w.contains("do not resolve"), "{w}");
    assert!(err.contains(&format!("lander: warning: {w}")), "{err}");
}

#[test]
fn a_mission_written_to_standard_output_is_alone_there() {
    for args in [
        vec![
            "ctd",
            "tests/data/ctd/north-pacific-small.cnv",
            "--write",
            "-",
        ],
        vec![
            "fit-plate",
            "tests/data/plate-factor-eq9.csv",
            "--write",
            "-",
        ],
        vec![
            "migrate",
            "missions/western-pacific-2021.toml",
            "--write",
            "-",
        ],
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        out.parse::<toml_edit::DocumentMut>()
            .unwrap_or_else(|e| panic!("{args:?}: standard output is not only TOML: {e}\n{out}"));
        assert!(!err.contains("wrote"), "{args:?}: {err}");
    }
}

#[test]
fn station_lines_count_comments_and_blank_lines() {
    let text = "name,latitude,longitude,depth_m\nA,16.9,134.8,3000\n# comment\n\nB,99,134.8,3000\n";
    let e = lander::deck::stations::parse(text, "s.csv").expect_err("latitude 99");
    assert_eq!(e.line, 5, "{e}");
    let semi = "Name;Lat;Lon;Type;Comment;Depth\n# c\n\nA;16,9;134,8;;;3000\nB;99;1;;;3000\n";
    let e = lander::deck::stations::parse(semi, "s.csv").expect_err("latitude 99");
    assert_eq!(e.line, 5, "{e}");
}

#[test]
fn an_endless_cast_named_by_a_mission_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = dir.path().join("cast.toml");
    let m_s = m.to_str().expect("utf8");
    let (code, _, err) = run(&[
        "ctd",
        "tests/data/ctd/north-pacific-small.cnv",
        "--write",
        m_s,
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&m).expect("read");
    let start = text.find("cast = \"").expect("cast key") + "cast = \"".len();
    let end = start + text[start..].find('"').expect("closing quote");
    let endless = format!("{}/dev/zero{}", &text[..start], &text[end..]);
    std::fs::write(&m, endless).expect("write");
    let (code, out, err) = run(&["check", m_s]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("/dev/zero: is larger than"), "{err}");
    one_voice(&err);
}
