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
