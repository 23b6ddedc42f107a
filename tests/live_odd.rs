//! `lander live` on the shipped feeds and odd inputs: counts that add up, the dive log's drop
//! line, one time base per text line, release commands, ship clocks, replay speeds and the
//! beacons' roles.

mod common;

const WHOLE_DIVE: &str = "assets/live/whole-dive.nmea";
const FEEDS: [&str; 3] = [
    "assets/live/descent-2021.nmea",
    "assets/live/whole-dive.nmea",
    "assets/live/no-release.nmea",
];

/// The JSON lines of a run that must succeed: the fix records and the summary.
fn json(args: &[&str]) -> (Vec<serde_json::Value>, serde_json::Value) {
    let (code, out, err) = common::run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    let mut lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let summary = lines.pop().expect("a summary");
    assert_eq!(summary["type"], "summary");
    (lines, summary)
}

fn text(args: &[&str]) -> String {
    let (code, out, err) = common::run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

#[test]
fn the_fix_count_is_the_sum_by_beacon_and_the_number_of_fix_lines() {
    let feeds = FEEDS.map(|f| vec![f]);
    let deck = vec![
        "assets/live/whole-dive-deckbox.log",
        "assets/live/whole-dive-gga.nmea",
    ];
    for files in feeds.iter().chain(std::iter::once(&deck)) {
        let mut args = vec!["live", "--speed", "0", "--format", "json", "--replay"];
        args.extend(files.iter().copied());
        let (fixes, summary) = json(&args);
        let c = &summary["counts"];
        let by_beacon: u64 = c["by_beacon"]
            .as_object()
            .expect("by_beacon")
            .values()
            .map(|v| v.as_u64().expect("a count"))
            .sum();
        let n = fixes.iter().filter(|f| f["type"] == "fix").count() as u64;
        assert_eq!(c["fixes"].as_u64(), Some(n), "{files:?}");
        assert_eq!(by_beacon, n, "{files:?}");
        let parts = ["accepted", "rejected", "waiting"].map(|k| c[k].as_u64().expect(k));
        assert_eq!(parts.iter().sum::<u64>(), n, "{files:?}");
    }
}

#[test]
fn the_dive_logs_drop_line_is_written_once_the_drop_is_known() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rec = dir.path().display().to_string();
    let (_, summary) = json(&[
        "live", "--replay", WHOLE_DIVE, "--speed", "0", "--format", "json", "--record", &rec,
    ]);
    let drop = summary["drop_utc"].as_str().expect("a drop");
    let log = std::fs::read_to_string(dir.path().join("live-dive.csv")).expect("a dive log");
    assert!(
        log.lines().any(|l| l == format!("# drop (UTC): {drop}")),
        "{}",
        &log[..400.min(log.len())]
    );
    assert!(!log.contains("not yet known"));
    let parsed = lander::divelog::parse(&log, "live-dive.csv").expect("a dive log");
    assert!(parsed.points.len() > 100, "{}", parsed.points.len());
}

/// Whether a time in a text line is UTC (`HH:MM:SS`) or since the drop (`T+…`).
fn base(word: &str) -> &'static str {
    if word.starts_with("T+") || word.starts_with("T-") {
        "T"
    } else {
        "UTC"
    }
}

#[test]
fn each_text_line_keeps_one_time_base() {
    let mut checked = 0;
    for feed in FEEDS {
        let out = text(&[
            "live",
            "--replay",
            feed,
            "--speed",
            "0",
            "--format",
            "text",
            "--release-at",
            "01:50:17",
        ]);
        for line in out.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            for (i, w) in words.iter().enumerate() {
                if *w != "(p5-p95" {
                    continue;
                }
                // The band follows the time it qualifies: `ETA 01:10:02 in …` or
                // `surfaces 03:00:38`.
                let at = words[..i]
                    .iter()
                    .rposition(|w| matches!(*w, "ETA" | "surfaces" | "surfaced" | "landed"))
                    .expect("a time before the band");
                let band = words[i + 1].trim_end_matches(')');
                let (p5, _) = band.split_at(band.len() / 2);
                assert_eq!(base(words[at + 1]), base(p5), "{feed}: {line}");
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked}");
}

/// The whole-dive feed's lines with `edit` applied, written to a file in `dir`.
fn edited(dir: &std::path::Path, edit: impl Fn(Vec<String>) -> Vec<String>) -> String {
    let text = std::fs::read_to_string(WHOLE_DIVE).expect("shipped feed");
    let lines = edit(text.lines().map(str::to_string).collect());
    let path = dir.join("edited.nmea");
    std::fs::write(&path, lines.join("\n") + "\n").expect("writes");
    path.display().to_string()
}

#[test]
fn a_release_time_before_the_drop_is_the_next_day_never_before_the_drop() {
    let (fixes, summary) = json(&[
        "live",
        "--replay",
        WHOLE_DIVE,
        "--speed",
        "0",
        "--format",
        "json",
        "--release-at",
        "23:10:00",
    ]);
    // 10 min before the drop is the next day's 23:10, after the feed's end: never sent.
    for r in fixes.iter().chain(std::iter::once(&summary)) {
        assert!(r["release_cmd_t_s"].is_null(), "{r}");
        if let (Some(up), Some(t)) = (r["eta_surface_s"].as_f64(), r["t_s"].as_f64()) {
            assert!(up >= 0.0 && t >= 0.0, "{r}");
        }
    }
    // The lift-off is then found from the fixes alone, after the touchdown.
    let td = summary["touchdown"]["t_s"].as_f64().expect("touchdown");
    let up = summary["liftoff_t_s"].as_f64().expect("lift-off seen");
    assert!(up > td, "{up} vs {td}");
}

#[test]
fn a_release_command_before_the_touchdown_is_refused_in_words() {
    let (fixes, summary) = json(&[
        "live",
        "--replay",
        WHOLE_DIVE,
        "--speed",
        "0",
        "--format",
        "json",
        "--release-at",
        "00:30:00",
    ]);
    let why = summary["release_refused"].as_str().expect("refused");
    assert!(
        why.contains("mid-water") && why.contains("00:30:00"),
        "{why}"
    );
    assert!(fixes.iter().all(|f| f["release_cmd_t_s"].is_null()));
    let td = summary["touchdown"]["t_s"].as_f64().expect("touchdown");
    for f in &fixes {
        if let Some(up) = f["eta_surface_s"].as_f64() {
            assert!(up > td, "a surfacing before the touchdown: {f}");
        }
    }
    let out = text(&[
        "live",
        "--replay",
        WHOLE_DIVE,
        "--speed",
        "0",
        "--format",
        "text",
        "--release-at",
        "00:30:00",
    ]);
    assert!(out.contains("release command not used: "), "{out}");
}

#[test]
fn one_ship_sentence_with_a_wrong_clock_moves_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A GPS sentence stamped 10:00:00 in the middle of the 23:40 stretch: 13 h 40 min earlier,
    // which a feed's clock alone would read as the next day.
    let feed = edited(dir.path(), |mut lines| {
        let at = lines
            .iter()
            .position(|l| l.starts_with("$GPGGA,234000.00"))
            .expect("a GGA at 23:40");
        let body = lines[at][1..lines[at].find('*').expect("a checksum")]
            .replace("234000.00", "100000.00");
        lines.insert(at + 1, lander::live::sentence::with_checksum(&body));
        lines
    });
    let run = |f: &str| {
        json(&[
            "live",
            "--replay",
            f,
            "--speed",
            "0",
            "--format",
            "json",
            "--release-at",
            "01:50:17",
        ])
    };
    let (want, want_summary) = run(WHOLE_DIVE);
    let (got, got_summary) = run(&feed);
    assert_eq!(want.len(), got.len());
    for (i, (a, b)) in want.iter().zip(&got).enumerate() {
        assert_eq!(a, b, "fix record {i}");
    }
    for key in [
        "release_cmd_t_s",
        "liftoff_t_s",
        "eta_surface_s",
        "touchdown",
    ] {
        assert_eq!(want_summary[key], got_summary[key], "{key}");
    }
    assert!(want_summary["release_cmd_t_s"].as_f64().is_some());
}

#[test]
fn a_replay_speed_that_never_moves_is_refused_with_the_range() {
    for bad in ["1e-300", "0.001", "-1", "1e6", "NaN"] {
        let (code, _, err) = common::run(&["live", "--replay", WHOLE_DIVE, "--speed", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("0.01 to 100000"), "{bad}: {err}");
    }
}

#[test]
fn a_passed_eta_is_overdue_not_negative() {
    let mut overdue = 0;
    for feed in FEEDS {
        let out = text(&["live", "--replay", feed, "--speed", "0", "--format", "text"]);
        for line in out.lines() {
            assert!(!line.contains(" in -"), "{feed}: {line}");
            overdue += usize::from(line.contains(" overdue by "));
        }
    }
    assert!(overdue > 0);
}

#[test]
fn only_the_lander_gets_predictions_checks_and_alarms() {
    let (fixes, summary) = json(&[
        "live", "--replay", WHOLE_DIVE, "--speed", "0", "--format", "json",
    ]);
    assert_eq!(summary["lander"], "B01");
    let why = summary["lander_why"].as_str().expect("why");
    assert!(why.contains("descend like the mission"), "{why}");
    let mut others = 0;
    for f in &fixes {
        match f["beacon"].as_str() {
            Some("B01") => assert_eq!(f["role"], "lander", "{f}"),
            _ => {
                others += 1;
                assert_eq!(f["role"], "other", "{f}");
                for key in [
                    "eta_s",
                    "eta_p5_s",
                    "landing_velocity_m_s",
                    "subsidence_mm",
                    "landing_east_m",
                    "eta_surface_s",
                    "drag_scale",
                ] {
                    assert!(f[key].is_null(), "{key} of another beacon: {f}");
                }
                assert_eq!(f["alarms"], serde_json::json!([]), "{f}");
                // Its position is still shown.
                if f["accepted"] == true {
                    assert!(f["depth_m"].is_number() && f["latitude_deg"].is_number());
                }
            }
        }
    }
    assert!(others > 100, "{others}");
    // Every beacon's time counts from the lander's drop (23:20:00): the rosette's first fix,
    // at 23:40:00, is 20 min after it, not its own zero.
    let first_b07 = fixes.iter().find(|f| f["beacon"] == "B07").expect("B07");
    assert_eq!(first_b07["utc"], "23:40:00.00");
    assert_eq!(first_b07["t_s"], 1200.0);
    let roles: Vec<_> = summary["beacons"]
        .as_array()
        .expect("beacons")
        .iter()
        .map(|b| (b["beacon"].clone(), b["role"].clone()))
        .collect();
    assert_eq!(
        roles,
        [
            (serde_json::json!("B01"), serde_json::json!("lander")),
            (serde_json::json!("B07"), serde_json::json!("other"))
        ]
    );
    let out = text(&[
        "live", "--replay", WHOLE_DIVE, "--speed", "0", "--format", "text", "--beacon", "B01",
    ]);
    let fix_lines: Vec<&str> = out
        .lines()
        .take_while(|l| !l.starts_with("summary:"))
        .collect();
    assert!(fix_lines.len() > 600, "{}", fix_lines.len());
    assert!(fix_lines.iter().all(|l| l.contains(" B01 ")), "{out}");
}

#[test]
fn the_lander_is_the_beacon_that_descends_like_the_mission_not_the_first_heard() {
    let dir = tempfile::tempdir().expect("tempdir");
    // The lander's beacon unheard for its first 40 minutes: the rosette's is heard first.
    let feed = edited(dir.path(), |lines| {
        lines
            .into_iter()
            .filter(|l| {
                !(l.starts_with("$PSIMSSB,23") && l.contains(",B01,")
                    || l.starts_with("$PSIMSSB,00") && l.contains(",B01,") && l[9..13] < *"0001")
            })
            .collect()
    });
    let (fixes, summary) = json(&[
        "live",
        "--replay",
        &feed,
        "--speed",
        "0",
        "--format",
        "json",
        "--drop-time",
        "23:20:00",
    ]);
    assert_eq!(
        fixes.first().map(|f| f["beacon"].clone()),
        Some("B07".into())
    );
    assert_eq!(summary["lander"], "B01", "{}", summary["lander_why"]);
    assert_eq!(summary["beacon"], "B01");
    assert!(summary["touchdown"]["t_s"].is_number(), "{summary}");
    let last_b07 = fixes
        .iter()
        .rev()
        .find(|f| f["beacon"] == "B07")
        .expect("B07");
    assert_eq!(last_b07["role"], "other");
}

/// Fastest landing speed a free-fall lander reaches, m/s (the estimator's bound).
const MAX_LANDING_SPEED_M_S: f64 = 4.0;

/// Every fix record's estimate keeps its physical bounds: no landing time or p5 before the drop,
/// no landing p5 before the fix unless the ETA itself has passed, no surfacing before the
/// touchdown, a landing speed no faster than a lander reaches; a withheld landing says why.
fn assert_bounded(name: &str, fixes: &[serde_json::Value]) -> usize {
    let mut withheld = 0;
    for f in fixes.iter().filter(|f| f["type"] == "fix") {
        let num = |k: &str| f[k].as_f64();
        let now = num("t_s").unwrap_or(0.0);
        for k in [
            "eta_s",
            "eta_p5_s",
            "eta_p95_s",
            "eta_surface_s",
            "eta_surface_p5_s",
        ] {
            if let Some(t) = num(k) {
                assert!(t >= 0.0, "{name}: {k} {t} before the drop: {f}");
            }
        }
        if let (Some(p5), Some(eta)) = (num("eta_p5_s"), num("eta_s")) {
            assert!(
                p5 >= now.min(eta) - 1e-6,
                "{name}: p5 {p5} before now {now}: {f}"
            );
        }
        if let (Some(up), Some(down)) = (num("eta_surface_s"), num("eta_s")) {
            assert!(
                up >= down,
                "{name}: surfaces {up} before the touchdown {down}: {f}"
            );
        }
        if let Some(v) = num("landing_velocity_m_s") {
            assert!(v <= MAX_LANDING_SPEED_M_S, "{name}: landing speed {v}: {f}");
        }
        if f["withheld"].is_string() {
            withheld += 1;
            assert!(
                f["eta_s"].is_null() && f["subsidence_mm"].is_null(),
                "{name}: {f}"
            );
        }
    }
    withheld
}

#[test]
fn no_estimate_leaves_its_physical_bounds() {
    let dir = tempfile::tempdir().expect("tmp");
    let m = lander::mission::embedded();
    let plans = [
        (
            "generated whole dive",
            lander::live::synth::DivePlan::shipped(),
        ),
        (
            "generated no release",
            lander::live::synth::DivePlan::no_release(),
        ),
    ];
    let mut feeds: Vec<(String, Vec<&str>)> = FEEDS
        .iter()
        .map(|f| (f.to_string(), vec![]))
        .chain([("assets/logs/sea-trial-2021.csv".to_string(), vec![])])
        .collect();
    for (name, plan) in plans {
        let path = dir.path().join(format!("{}.nmea", name.replace(' ', "-")));
        let feed = lander::live::synth::whole_dive(&m, &plan).expect("dives");
        std::fs::write(&path, feed).expect("write");
        feeds.push((path.to_string_lossy().into_owned(), vec![]));
    }
    feeds.push((WHOLE_DIVE.to_string(), vec!["--beacon", "B07"]));
    let mut withheld = 0;
    for (feed, extra) in &feeds {
        let mut args = vec!["live", "--replay", feed, "--speed", "0", "--format", "json"];
        args.extend(extra);
        let (fixes, _) = json(&args);
        let n = assert_bounded(feed, &fixes);
        if !extra.is_empty() {
            withheld += n;
        }
    }
    // The rosette's beacon taken for the lander stops and rises before the seabed.
    assert!(withheld > 0, "the rosette's track is never withheld");
}

#[test]
fn ascent_alarms_wait_for_the_fit_and_not_rising_leaves_the_surfacing_unknown() {
    let (fixes, _) = json(&[
        "live",
        "--replay",
        WHOLE_DIVE,
        "--release-at",
        "01:50:17",
        "--speed",
        "0",
        "--format",
        "json",
    ]);
    let lander: Vec<_> = fixes.iter().filter(|f| f["role"] == "lander").collect();
    let rising = |f: &serde_json::Value| f["state"] == "ascending";
    let early = lander.iter().filter(|f| rising(f)).take(10);
    for f in early {
        let alarms = f["alarms"].to_string();
        assert!(!alarms.contains("slow-ascent"), "{f}");
        assert!(!alarms.contains("surfacing-far"), "{f}");
    }
    assert!(lander.iter().any(|f| rising(f)), "no ascent");
    let (fixes, _) = json(&[
        "live",
        "--replay",
        "assets/live/no-release.nmea",
        "--release-at",
        "01:30:00",
        "--speed",
        "0",
        "--format",
        "json",
    ]);
    let mut unknown = 0;
    for f in fixes.iter().filter(|f| f["role"] == "lander") {
        if f["alarms"].to_string().contains("not-rising") && f["liftoff_t_s"].is_null() {
            assert!(f["eta_surface_s"].is_null(), "{f}");
            unknown += 1;
        }
    }
    assert!(unknown > 0, "no not-rising");
    let out = text(&[
        "live",
        "--replay",
        "assets/live/no-release.nmea",
        "--release-at",
        "01:30:00",
        "--speed",
        "0",
        "--format",
        "text",
    ]);
    assert!(out.contains("surfacing unknown"));
}
