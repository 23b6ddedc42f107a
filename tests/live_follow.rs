//! `lander live --follow`: a follower reads a file whole, whenever it starts, and shows what
//! the recorder (or a replay of the same lines) shows, fix for fix; it follows the file by name
//! through a log rotation.

mod common;

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

use lander::live::sentence::with_checksum;

const WHOLE_DIVE: &str = "assets/live/whole-dive.nmea";

/// A `lander live` that keeps running, read line by line.
struct Running {
    child: Child,
    lines: Receiver<String>,
}

impl Running {
    fn start(args: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_lander"))
            .args(args)
            .env("NO_COLOR", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("starts");
        let out = child.stdout.take().expect("stdout");
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    return;
                }
            }
        });
        Running { child, lines }
    }

    /// The next `n` fix records (other lines, such as a silence alarm, skipped), or a failure
    /// after a generous wait for each (a hang, not a timing check).
    fn fixes(&self, n: usize) -> Vec<serde_json::Value> {
        let mut out = Vec::with_capacity(n);
        while out.len() < n {
            let line = self
                .lines
                .recv_timeout(Duration::from_secs(120))
                .unwrap_or_else(|_| panic!("only {} of {n} fix lines", out.len()));
            let v: serde_json::Value =
                serde_json::from_str(&line).unwrap_or_else(|e| panic!("{e}: {line}"));
            if v["type"] == "fix" {
                out.push(v);
            }
        }
        out
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The fix records and the summary of a run that ends.
fn records(args: &[&str]) -> (Vec<serde_json::Value>, serde_json::Value) {
    let (code, out, err) = common::run(args);
    assert_eq!(code, 0, "{err}");
    let mut lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    let summary = lines.pop().expect("a summary");
    assert_eq!(summary["type"], "summary");
    (lines, summary)
}

/// Compares two runs' fix records one by one, naming the first that differs.
fn assert_same(a: &[serde_json::Value], b: &[serde_json::Value]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x, y, "fix record {i} differs");
    }
}

#[test]
fn a_follower_started_after_the_recording_ended_sees_every_fix_and_estimate() {
    // A feed longer than the sources' channel holds, so a reader that drops lines when the
    // channel is full would lose most of it.
    let m = lander::mission::embedded();
    let feed = lander::live::synth::whole_dive(&m, &lander::live::synth::DivePlan::four_hours())
        .expect("the default design lands");
    assert!(feed.lines().count() > 2 * lander::live::source::CHANNEL_CAPACITY);
    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("four-hours.nmea");
    std::fs::write(&input, &feed).expect("writes");
    let rec = dir.path().join("rec");
    let (recorded, summary) = records(&[
        "live",
        "--replay",
        &input.display().to_string(),
        "--speed",
        "0",
        "--format",
        "json",
        "--record",
        &rec.display().to_string(),
        "--drop-time",
        "23:20:00",
    ]);
    assert!(recorded.len() > 1000, "{}", recorded.len());
    assert_eq!(summary["type"], "summary");
    let raw = rec.join("live-raw.log");
    let follower = Running::start(&[
        "live",
        "--follow",
        &raw.display().to_string(),
        "--format",
        "json",
    ]);
    let followed = follower.fixes(recorded.len());
    assert_same(&recorded, &followed);
}

/// Writes `text` to `path` in one go, then flushes it.
fn append(path: &Path, text: &str) {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .expect("opens");
    f.write_all(text.as_bytes()).expect("appends");
    f.flush().expect("flushes");
}

#[test]
fn a_follower_started_during_the_dive_shows_what_a_replay_shows() {
    let (replayed, _) = records(&[
        "live",
        "--replay",
        WHOLE_DIVE,
        "--speed",
        "0",
        "--format",
        "json",
        "--release-at",
        "01:50:17",
    ]);
    let text = std::fs::read_to_string(WHOLE_DIVE).expect("shipped feed");
    let lines: Vec<&str> = text.lines().collect();
    let half = lines.len() / 2;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("feed.nmea");
    append(&path, &(lines[..half].join("\n") + "\n"));
    let shown = path.display().to_string();
    let follower = Running::start(&[
        "live",
        "--follow",
        &shown,
        "--format",
        "json",
        "--release-at",
        "01:50:17",
    ]);
    // What the first half holds (as many fix lines as a replay of it gives), then the rest as
    // a recorder writes it.
    let (first_half, _) = records(&[
        "live",
        "--replay",
        &shown,
        "--speed",
        "0",
        "--format",
        "json",
        "--release-at",
        "01:50:17",
    ]);
    let first = first_half.len();
    assert!(0 < first && first < replayed.len());
    let mut followed = follower.fixes(first);
    for chunk in lines[half..].chunks(97) {
        append(&path, &(chunk.join("\n") + "\n"));
    }
    followed.extend(follower.fixes(replayed.len() - first));
    assert_same(&replayed, &followed);
}

/// Fix sentences of a descent at 0.75 m/s, one every 10 s from `from` on.
fn fixes(from: usize, n: usize) -> Vec<String> {
    (from..from + n)
        .map(|i| {
            let t = 10 * i;
            with_checksum(&format!(
                "PSIMSSB,10{:02}{:02}.00,B01,A,,C,N,M,1.0,2.0,{:.1},2.0,N,,",
                t / 60,
                t % 60,
                0.75 * t as f64
            ))
        })
        .collect()
}

#[test]
fn a_follower_goes_on_with_the_new_file_after_a_rotation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("feed.nmea");
    let lines = fixes(0, 8);
    append(&path, &format!("{}\n{}\n", lines[0], lines[1]));
    let shown = path.display().to_string();
    let follower = Running::start(&[
        "live",
        "--follow",
        &shown,
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    let t = |v: &[serde_json::Value]| v.iter().map(|f| f["t_s"].clone()).collect::<Vec<_>>();
    assert_eq!(t(&follower.fixes(2)), [0.0, 10.0]);
    // The rotation: the file is renamed, the writer finishes a line in it (half of it was
    // written before), and a new file takes the name.
    append(&path, &lines[2][..15]);
    let rotated = dir.path().join("feed.nmea.1");
    std::fs::rename(&path, &rotated).expect("renames");
    append(&rotated, &format!("{}\n", &lines[2][15..]));
    append(&path, &format!("{}\n{}\n", lines[3], lines[4]));
    assert_eq!(t(&follower.fixes(3)), [20.0, 30.0, 40.0]);
    // The old file is no longer read; the new one is.
    append(&rotated, &format!("{}\n", lines[7]));
    append(&path, &format!("{}\n", lines[5]));
    assert_eq!(t(&follower.fixes(1)), [50.0]);
    // A truncation of the new file is still read from its start.
    std::fs::write(&path, "").expect("truncates");
    append(&path, &format!("{}\n", lines[6]));
    assert_eq!(t(&follower.fixes(1)), [60.0]);
}
