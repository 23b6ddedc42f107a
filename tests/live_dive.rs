//! `lander live` over a whole dive: the shipped whole-dive feeds (USBL with two beacons, a
//! release that never fires, a deck box's ranges with the ship's GPS), the dive's states, the
//! ascent's prediction, beacons, ranges, the 2021 log's touchdown, and a recorder and a
//! follower that see the same estimates.

mod common;

use lander::live::synth::{DivePlan, whole_dive, whole_dive_ranges};
use lander::mission::live::{DEFAULT_SOUND_SPEED_M_S, DEFAULT_TURN_TIME_MS};

const WHOLE: &str = "assets/live/whole-dive.nmea";
const NO_RELEASE: &str = "assets/live/no-release.nmea";
const DECK: &str = "assets/live/whole-dive-deckbox.log";
const GGA: &str = "assets/live/whole-dive-gga.nmea";

/// Checks `path` holds `text` (rewrites it with LANDER_REGENERATE=1).
fn current(path: &str, text: &str) {
    if std::env::var_os("LANDER_REGENERATE").is_some() {
        std::fs::write(path, text).expect("writes");
    }
    let shipped = std::fs::read_to_string(path).expect("shipped feed");
    assert!(
        shipped == text,
        "{path} is stale: run LANDER_REGENERATE=1 cargo test --test live_dive shipped_feeds_are_current"
    );
}

#[test]
fn shipped_feeds_are_current() {
    let m = lander::mission::embedded();
    current(WHOLE, &whole_dive(&m, &DivePlan::shipped()).expect("dives"));
    current(
        NO_RELEASE,
        &whole_dive(&m, &DivePlan::no_release()).expect("dives"),
    );
    let (deck, gga) = whole_dive_ranges(
        &m,
        &DivePlan::shipped(),
        DEFAULT_SOUND_SPEED_M_S,
        DEFAULT_TURN_TIME_MS / 1000.0,
    )
    .expect("dives");
    current(DECK, &deck);
    current(GGA, &gga);
}

fn json_lines(out: &str) -> Vec<serde_json::Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// `lander live --replay FILES… --speed 0 --format json` and more arguments: the fixes and the
/// summary.
fn replay(files: &[&str], more: &[&str]) -> (Vec<serde_json::Value>, serde_json::Value) {
    let mut args = vec!["live", "--speed", "0", "--format", "json", "--replay"];
    args.extend_from_slice(files);
    args.extend_from_slice(more);
    let (code, out, err) = common::run(&args);
    assert_eq!(code, 0, "{err}");
    let mut lines = json_lines(&out);
    let summary = lines.pop().expect("a summary");
    assert_eq!(summary["type"], "summary");
    (lines, summary)
}

fn f(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// `HH:MM:SS` of a UTC time of day, s.
fn hms(tod: f64) -> String {
    let t = tod.rem_euclid(86_400.0).round() as u64;
    format!("{:02}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
}

#[test]
fn the_whole_dive_goes_through_every_state_and_predicts_the_surfacing() {
    let m = lander::mission::embedded();
    let plan = DivePlan::shipped();
    let tl = plan.timeline(&m).expect("dives");
    let cmd = hms(plan.base.drop_utc_s + tl.release_cmd_s);
    let (fixes, summary) = replay(&[WHOLE], &["--release-at", &cmd]);
    let lander: Vec<_> = fixes.iter().filter(|r| r["beacon"] == "B01").collect();
    // The states in order, each once.
    let mut states: Vec<&str> = Vec::new();
    for r in &lander {
        let s = r["state"].as_str().expect("state");
        if states.last() != Some(&s) {
            states.push(s);
        }
    }
    assert_eq!(
        states,
        ["descending", "landed", "releasing", "ascending", "surfaced"],
        "{states:?}"
    );
    let liftoff = tl.liftoff_s.expect("fires");
    let surfacing = tl.surfacing_s.expect("surfaces");
    assert!(
        (f(&summary, "liftoff_t_s") - liftoff).abs() < 60.0,
        "{summary}"
    );
    assert!((f(&summary, "release_cmd_t_s") - tl.release_cmd_s).abs() < 1.0);
    assert!((f(&summary["touchdown"], "t_s") - tl.landing_s).abs() < 60.0);
    // After 30 % of the ascent the surfacing time is within 2 % of the ascent time and the
    // p5–p95 band holds it; the alarms stay quiet (the ascent is 7 % slow: within 20 %).
    let ascent = surfacing - liftoff;
    let late: Vec<_> = lander
        .iter()
        .filter(|r| r["state"] == "ascending" && f(r, "t_s") > liftoff + 0.3 * ascent)
        .collect();
    assert!(late.len() > 100, "{}", late.len());
    for r in &late {
        let eta = f(r, "eta_surface_s");
        assert!(
            (eta - surfacing).abs() < 0.02 * ascent,
            "{eta} vs {surfacing}: {r}"
        );
        assert!(f(r, "eta_surface_p5_s") <= eta && eta <= f(r, "eta_surface_p95_s"));
        assert!(r["eta_surface_utc"].is_string());
        assert!(
            (f(r, "ascent_scale") - plan.true_ascent_scale).abs() < 0.03,
            "{r}"
        );
        assert!(r["surface_ellipse"]["semi_major_m"].is_number());
        assert!(r["alarms"].as_array().expect("alarms").is_empty(), "{r}");
    }
    // The surfacing point: the landing point plus the drift on the way up (0.04, 0.03 m/s).
    let up_e = 0.04 * (tl.landing_s + ascent);
    let up_n = 0.03 * (tl.landing_s + ascent);
    let (se, sn) = (
        f(&summary, "surface_east_m"),
        f(&summary, "surface_north_m"),
    );
    assert!(
        (se - up_e).abs() < 60.0 && (sn - up_n).abs() < 60.0,
        "{se} {sn} vs {up_e} {up_n}"
    );
    assert!(
        (f(&summary, "eta_surface_s") - surfacing).abs() < 30.0,
        "{summary}"
    );
    // Without --release-at the lift-off is found from the fixes alone.
    let (fixes, summary) = replay(&[WHOLE], &[]);
    assert!(
        (f(&summary, "liftoff_t_s") - liftoff).abs() < 60.0,
        "{summary}"
    );
    assert!(summary["release_cmd_t_s"].is_null());
    assert!(!fixes.iter().any(|r| r["state"] == "releasing"));
}

#[test]
fn a_second_beacon_never_enters_the_landers_fit() {
    let (fixes, summary) = replay(&[WHOLE], &[]);
    assert!(fixes.iter().all(|r| r["beacon"].is_string()));
    let rosette: Vec<_> = fixes.iter().filter(|r| r["beacon"] == "B07").collect();
    let lander: Vec<_> = fixes.iter().filter(|r| r["beacon"] == "B01").collect();
    assert!(rosette.len() > 500 && lander.len() > 500);
    // The lander's rejections are the feed's outliers and no-replies, not the rosette.
    let rejected = lander.iter().filter(|r| r["accepted"] == false).count();
    assert!(rejected < 30, "{rejected}");
    assert_eq!(summary["beacon"], "B01");
    assert!(
        (f(&summary, "drag_scale") - 0.556).abs() < 0.01,
        "{summary}"
    );
    let b: Vec<&str> = summary["beacons"]
        .as_array()
        .expect("beacons")
        .iter()
        .map(|b| b["beacon"].as_str().expect("id"))
        .collect();
    assert_eq!(b, ["B01", "B07"]);
    // --beacon follows the rosette instead: it never lands.
    let (_, summary) = replay(&[WHOLE], &["--beacon", "B07"]);
    assert_eq!(summary["beacon"], "B07");
    assert_ne!(summary["state"], "surfaced");
    assert!(summary["touchdown"].is_null(), "{summary}");
}

#[test]
fn a_release_that_never_fires_raises_not_rising() {
    let m = lander::mission::embedded();
    let plan = DivePlan::no_release();
    let tl = plan.timeline(&m).expect("dives");
    let cmd = hms(plan.base.drop_utc_s + tl.release_cmd_s);
    let (fixes, summary) = replay(&[NO_RELEASE], &["--release-at", &cmd]);
    assert_eq!(summary["state"], "releasing");
    assert!(summary["liftoff_t_s"].is_null());
    let lander: Vec<_> = fixes.iter().filter(|r| r["accepted"] == true).collect();
    let alarmed = |r: &&&serde_json::Value| {
        r["alarms"]
            .as_array()
            .is_some_and(|a| a.iter().any(|w| w == "not-rising"))
    };
    // Quiet for the first 300 s after the command ([live] release_alarm_s), then raised.
    let first = lander
        .iter()
        .find(alarmed)
        .map(|r| f(r, "t_s"))
        .expect("a not-rising alarm");
    assert!(
        first > tl.release_cmd_s + 300.0 && first < tl.release_cmd_s + 340.0,
        "{first} vs {}",
        tl.release_cmd_s
    );
    assert!(
        summary["alarms"]
            .as_array()
            .expect("alarms")
            .iter()
            .any(|w| w == "not-rising")
    );
    // Without a command there is nothing to miss.
    let (_, summary) = replay(&[NO_RELEASE], &[]);
    assert_eq!(summary["state"], "landed");
    assert!(
        summary["alarms"].as_array().expect("alarms").is_empty(),
        "{summary}"
    );
}

#[test]
fn deck_box_ranges_with_the_ships_gps_follow_the_whole_dive() {
    let m = lander::mission::embedded();
    let plan = DivePlan::shipped();
    let tl = plan.timeline(&m).expect("dives");
    let drop = hms(plan.base.drop_utc_s);
    let (fixes, summary) = replay(
        &[DECK, GGA],
        &["--drop-time", &drop, "--beacon", "RNG12.00"],
    );
    assert_eq!(summary["beacon"], "RNG12.00");
    let c = &summary["counts"];
    assert!(f(c, "ranges") > 700.0, "{c}");
    assert!(f(&c["rejected_by"], "no-reply") >= 10.0, "{c}");
    assert!(f(&c["rejected_by"], "multipath") >= 10.0, "{c}");
    assert!(
        fixes
            .iter()
            .filter(|r| r["accepted"] == true)
            .all(|r| r["slant_range_m"].is_number())
    );
    assert_eq!(summary["state"], "surfaced", "{summary}");
    assert!(
        (f(&summary["touchdown"], "t_s") - tl.landing_s).abs() < 90.0,
        "{summary}"
    );
    let surfacing = tl.surfacing_s.expect("surfaces");
    assert!(
        (f(&summary, "eta_surface_s") - surfacing).abs() < 60.0,
        "{summary}"
    );
    // The depths: the slant range less the horizontal distance, within a few metres deep down.
    let deep: Vec<_> = fixes
        .iter()
        .filter(|r| r["accepted"] == true && r["beacon"] == "RNG12.00" && f(r, "t_s") > 1800.0)
        .filter(|r| f(r, "t_s") < tl.landing_s)
        .collect();
    assert!(deep.len() > 100);
    for r in &deep {
        assert!(f(r, "depth_m") <= f(r, "slant_range_m") + 1e-6);
    }
    // The rosette's release answers on another frequency: its own beacon.
    assert!(fixes.iter().any(|r| r["beacon"] == "RNG11.50"));
    // One file holding both streams gives the same estimates.
    let dir = tempfile::tempdir().expect("tempdir");
    let both = dir.path().join("both.log");
    let (deck, gga) = (
        std::fs::read_to_string(DECK).expect("deck"),
        std::fs::read_to_string(GGA).expect("gga"),
    );
    // Interleave by time: each GGA before the ranges of its 10 s.
    let mut lines: Vec<(f64, &str)> = Vec::new();
    for l in deck.lines().chain(gga.lines()) {
        let t = lander::live::sentence::timestamp_s(l.as_bytes()).expect("timed");
        let t = if t < 43_200.0 { t + 86_400.0 } else { t };
        lines.push((t, l));
    }
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    let text: String = lines.iter().map(|(_, l)| format!("{l}\n")).collect();
    std::fs::write(&both, text).expect("writes");
    let (_, one) = replay(
        &[&both.display().to_string()],
        &["--drop-time", &drop, "--beacon", "RNG12.00"],
    );
    assert_eq!(one["touchdown"], summary["touchdown"]);
    assert_eq!(one["eta_surface_s"], summary["eta_surface_s"]);
}

#[test]
fn the_2021_log_declares_its_touchdown_from_sparse_fixes() {
    let (fixes, summary) = replay(&["assets/logs/sea-trial-2021.csv"], &[]);
    assert_eq!(fixes.len(), 12);
    let last = fixes.last().expect("the 105-min fix");
    assert_eq!(f(last, "t_s"), 6300.0);
    assert_eq!(last["state"], "landed", "{last}");
    let td = f(&summary["touchdown"], "t_s");
    // Between the 95-min fix (5071 m) and the 105-min fix at the seabed: the last 62 m at the
    // fitted landing speed (about 0.8 m/s) after the 95-min fix.
    assert!((5720.0..=5900.0).contains(&td), "{td}");
    assert!(
        fixes[..11].iter().all(|r| r["state"] == "descending"),
        "{fixes:?}"
    );
}

#[test]
fn fixes_before_the_drop_are_reported_as_such() {
    let (fixes, summary) = replay(&[WHOLE], &["--drop-time", "23:30:00"]);
    let early: Vec<_> = fixes.iter().filter(|r| r["before_drop"] == true).collect();
    assert!(!early.is_empty());
    for r in &early {
        assert_eq!(r["rejected_word"], "before-drop");
        assert!(
            r["rejected_because"]
                .as_str()
                .is_some_and(|m| m.contains("before the drop (the drop is at 23:30:00")),
            "{r}"
        );
        assert!(f(r, "t_s") < 0.0);
    }
    assert_eq!(f(&summary["counts"], "waiting"), early.len() as f64);
}

#[test]
fn a_follower_of_the_recording_sees_the_recorders_estimates() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rec = dir.path().display().to_string();
    let m = lander::mission::embedded();
    let plan = DivePlan::shipped();
    let tl = plan.timeline(&m).expect("dives");
    let cmd = hms(plan.base.drop_utc_s + tl.release_cmd_s);
    let (code, out, err) = common::run(&[
        "live",
        "--replay",
        WHOLE,
        "--speed",
        "0",
        "--format",
        "json",
        "--record",
        &rec,
        "--release-at",
        &cmd,
    ]);
    assert_eq!(code, 0, "{err}");
    let recorded: Vec<&str> = out
        .lines()
        .filter(|l| l.contains("\"type\":\"fix\""))
        .collect();
    // The dive log carries the design and the site for `lander calibrate`.
    let log = std::fs::read_to_string(dir.path().join("live-dive.csv")).expect("dive log");
    let parsed = lander::divelog::parse(&log, "live-dive.csv").expect("a dive log");
    assert_eq!(parsed.dive.spheres, Some(m.design.spheres));
    assert_eq!(parsed.dive.depth_m, Some(m.site.depth_m));
    assert_eq!(parsed.dive.ballast_kg, Some(m.design.ballast_kg));
    // The follower: no --release-at; the recording says it.
    let raw = dir.path().join("live-raw.log");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lander"))
        .args([
            "live",
            "--follow",
            &raw.display().to_string(),
            "--format",
            "json",
        ])
        .env("NO_COLOR", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("follower starts");
    let stdout = child.stdout.take().expect("stdout");
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for l in std::io::BufReader::new(stdout)
            .lines()
            .map_while(Result::ok)
        {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    let mut followed = Vec::new();
    while followed.len() < recorded.len() {
        match rx.recv_timeout(std::time::Duration::from_secs(60)) {
            Ok(l) if l.contains("\"type\":\"fix\"") => followed.push(l),
            Ok(_) => {}
            Err(_) => break,
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!(followed.len(), recorded.len());
    for (a, b) in recorded.iter().zip(&followed) {
        assert_eq!(a, b);
    }
    assert!(
        recorded
            .iter()
            .any(|l| l.contains("\"state\":\"releasing\""))
    );
}

/// The worst and the median relative landing-ETA error at the fixes after 40 % of the
/// descent (by time) on the generated descent of `plan`.
fn eta_errors(plan: &DivePlan) -> Vec<f64> {
    let m = lander::mission::embedded();
    let tl = plan.timeline(&m).expect("dives");
    let text = whole_dive(&m, plan).expect("dives");
    let mut s =
        lander::live::session::Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let mut errors = Vec::new();
    for l in text.lines() {
        let Some(r) = s.line(l.as_bytes()) else {
            continue;
        };
        let Some(fix) = r.fix.as_ref().filter(|f| f.accepted()) else {
            continue;
        };
        let t = fix.t_s.expect("t");
        if r.state != lander::live::estimate::State::Descending || t < 0.4 * tl.landing_s {
            continue;
        }
        let eta = r.estimate.eta_s.expect("eta");
        errors.push((eta - tl.landing_s).abs() / tl.landing_s);
    }
    errors
}

#[test]
fn a_net_weight_that_changes_with_depth_keeps_the_eta_within_2_percent() {
    let mut all = Vec::new();
    for (i, w) in [-0.12, -0.10, 0.0, 0.10, 0.12].into_iter().enumerate() {
        for seed in 0..2u64 {
            let mut plan = DivePlan::no_release();
            plan.weight_change = w;
            plan.bottom_s = 300.0;
            plan.after_s = 0.0;
            plan.base.seed = 100 + 10 * i as u64 + seed;
            plan.base.fix_interval_s = 10.0;
            plan.base.ship_interval_s = 10.0;
            let e = eta_errors(&plan);
            assert!(e.len() > 300, "{w}: {} fixes", e.len());
            let worst = e.iter().copied().fold(0.0, f64::max);
            eprintln!(
                "weight change {w:+.2} seed {seed}: worst {:.2} % over {} fixes",
                100.0 * worst,
                e.len()
            );
            assert!(
                worst < 0.02,
                "weight change {w}, seed {seed}: worst {:.2} %",
                100.0 * worst
            );
            all.extend(e);
        }
    }
    all.sort_by(f64::total_cmp);
    let median = all[all.len() / 2];
    eprintln!("median {:.2} % over {} fixes", 100.0 * median, all.len());
    assert!(median < 0.01, "median {:.2} %", 100.0 * median);
}
