//! `lander live` and `lander import-track`: the shipped replay, every source on the loopback
//! address / a pseudo-terminal / a followed file, recording and bad input.

mod common;

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, UdpSocket};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

use lander::live::sentence::with_checksum;

const REPLAY: &str = "assets/live/descent-2021.nmea";

/// The shipped replay is what the generator makes (regenerate with LANDER_REGENERATE=1).
#[test]
fn shipped_replay_is_current() {
    let text = lander::live::synth::feed(
        &lander::mission::embedded(),
        &lander::live::synth::Plan::shipped(),
    )
    .expect("the default design lands");
    if std::env::var_os("LANDER_REGENERATE").is_some() {
        std::fs::write(REPLAY, &text).expect("writes");
    }
    let shipped = std::fs::read_to_string(REPLAY).expect("shipped replay");
    assert!(
        shipped == text,
        "{REPLAY} is stale: run LANDER_REGENERATE=1 cargo test --test live shipped_replay_is_current"
    );
}

fn json_lines(out: &str) -> Vec<serde_json::Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn replay_prints_the_track_and_re_predictions() {
    let (code, out, err) = common::run(&[
        "live", "--replay", REPLAY, "--speed", "0", "--format", "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    let (summary, fixes) = lines.split_last().expect("lines");
    assert_eq!(summary["type"], "summary");
    assert!(fixes.iter().all(|f| f["type"] == "fix"));
    assert!(fixes.len() > 600, "{}", fixes.len());
    // The planning mission's drag scale is 1.0; the lander really has 0.556 (synth.rs).
    let last = fixes.last().expect("a fix");
    let drag = last["drag_scale"].as_f64().expect("drag");
    assert!((drag - 0.556).abs() < 0.01, "{drag}");
    assert_eq!(summary["state"], "landed");
    // The true landing: the nominal landing time over k = sqrt(1.0 / 0.556).
    let m = lander::mission::embedded();
    let nominal =
        lander::live::estimate::Nominal::new(&m, &m.design, m.site.depth_m).expect("lands");
    let truth = nominal.landing_s * 0.556f64.sqrt();
    let landed = summary["touchdown"]["t_s"].as_f64().expect("touchdown");
    assert!((landed - truth).abs() < 60.0, "{landed} vs {truth}");
    // Early on the prediction is the mission's, and it is wrong by more than its band says
    // once the fit knows better; after a few hundred fixes the band holds the truth.
    let mid = &fixes[300];
    let (p5, p95) = (
        mid["eta_p5_s"].as_f64().expect("p5"),
        mid["eta_p95_s"].as_f64().expect("p95"),
    );
    assert!(
        p5 < truth + 30.0 && truth - 30.0 < p95,
        "{p5}..{p95} vs {truth}"
    );
    assert!(mid["fitted"].as_bool().expect("bool"));
    // The feed crosses midnight: times since the drop keep increasing.
    let ts: Vec<f64> = fixes.iter().filter_map(|f| f["t_s"].as_f64()).collect();
    assert!(ts.windows(2).all(|w| w[1] > w[0]));
    assert!(
        fixes
            .iter()
            .any(|f| f["utc"].as_str().is_some_and(|u| u.starts_with("00:")))
    );
    // Outliers and no-reply sentences are rejected with reasons; garbage is counted.
    let rejected: Vec<_> = fixes.iter().filter(|f| f["accepted"] == false).collect();
    assert!(rejected.iter().all(|f| f["rejected_because"].is_string()));
    assert!(
        rejected
            .iter()
            .any(|f| f["rejected_word"] == "vertical-speed")
    );
    assert!(rejected.iter().any(|f| f["rejected_word"] == "no-reply"));
    assert_eq!(summary["counts"]["skipped"]["bad-checksum"], 1);
    // The landing point follows the drift: the current is 0.04 east, 0.03 north (synth.rs).
    let (e, n) = (
        summary["touchdown"]["east_m"].as_f64().expect("east"),
        summary["touchdown"]["north_m"].as_f64().expect("north"),
    );
    assert!(
        (e - 0.04 * truth).abs() < 40.0 && (n - 0.03 * truth).abs() < 40.0,
        "{e} {n}"
    );
}

#[test]
fn text_format_is_one_line_per_fix_and_a_summary() {
    let (code, out, err) = common::run(&[
        "live", "--replay", REPLAY, "--speed", "0", "--format", "text",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("✗ rejected: descends at"), "{out}");
    assert!(out.contains("ETA 01:1"), "{}", &out[..2000]);
    assert!(out.contains("summary: 2174 lines"), "{out}");
    assert!(out.contains("state: landed"));
}

/// A child `lander` whose standard output lines arrive on a channel.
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

    /// The next JSON object, or a failure after a generous wait (a hang, not a timing check).
    fn next(&self) -> serde_json::Value {
        let line = self
            .lines
            .recv_timeout(Duration::from_secs(60))
            .expect("lander printed a line");
        serde_json::from_str(&line).unwrap_or_else(|e| panic!("{e}: {line}"))
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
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

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

#[test]
fn udp_source_on_loopback() {
    let port = free_port();
    let addr = format!("127.0.0.1:{port}");
    let lander = Running::start(&[
        "live",
        "--udp",
        &addr,
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    let tx = UdpSocket::bind("127.0.0.1:0").expect("binds");
    let lines = fixes(0, 6);
    // The listener may not be up yet: send the first datagram until it answers.
    let first = loop {
        tx.send_to(format!("{}\r\n", lines[0]).as_bytes(), &addr)
            .expect("sends");
        if let Ok(l) = lander.lines.recv_timeout(Duration::from_millis(300)) {
            break l;
        }
    };
    let first: serde_json::Value = serde_json::from_str(&first).expect("json");
    assert_eq!(first["t_s"], 0.0);
    // Two sentences in one datagram, then garbage, then the rest.
    tx.send_to(format!("{}\n{}\n", lines[1], lines[2]).as_bytes(), &addr)
        .expect("sends");
    tx.send_to(b"\xff\xfe not a sentence", &addr)
        .expect("sends");
    for l in &lines[3..] {
        tx.send_to(l.as_bytes(), &addr).expect("sends");
    }
    let mut got = Vec::new();
    while got.len() < 5 {
        let v = lander.next();
        if v["t_s"] != 0.0 {
            got.push(v);
        }
    }
    let ts: Vec<f64> = got.iter().map(|v| v["t_s"].as_f64().expect("t")).collect();
    assert_eq!(ts, vec![10.0, 20.0, 30.0, 40.0, 50.0]);
    assert!(got.iter().all(|v| v["accepted"] == true));
    // SIGTERM ends the input: the summary still comes, with the garbage counted.
    let pid = lander.child.id().to_string();
    let killed = Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let summary = lander.next();
    assert_eq!(summary["type"], "summary");
    assert_eq!(summary["counts"]["skipped"]["invalid-utf8"], 1);
}

#[test]
fn tcp_source_reconnects_after_the_link_drops() {
    let server = TcpListener::bind("127.0.0.1:0").expect("binds");
    let addr = server.local_addr().expect("addr").to_string();
    let lander = Running::start(&[
        "live",
        "--tcp",
        &addr,
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    let lines = fixes(0, 6);
    {
        let (mut conn, _) = server.accept().expect("lander connects");
        for l in &lines[..3] {
            writeln!(conn, "{l}").expect("writes");
        }
    } // the link drops here
    for want in [0.0, 10.0, 20.0] {
        assert_eq!(lander.next()["t_s"], want);
    }
    let (mut conn, _) = server.accept().expect("lander reconnects");
    for l in &lines[3..] {
        write!(conn, "{l}\r\n").expect("writes");
    }
    for want in [30.0, 40.0, 50.0] {
        assert_eq!(lander.next()["t_s"], want);
    }
}

#[test]
fn follow_reads_what_another_program_appends() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("feed.nmea");
    let lines = fixes(0, 4);
    std::fs::write(&path, format!("{}\n{}\n", lines[0], lines[1])).expect("writes");
    let shown = path.display().to_string();
    let lander = Running::start(&[
        "live",
        "--follow",
        &shown,
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    assert_eq!(lander.next()["t_s"], 0.0);
    assert_eq!(lander.next()["t_s"], 10.0);
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .expect("opens");
    write!(f, "{}\n{}", lines[2], &lines[3][..20]).expect("appends");
    assert_eq!(lander.next()["t_s"], 20.0);
    // The half-written line is completed later.
    writeln!(f, "{}", &lines[3][20..]).expect("appends");
    assert_eq!(lander.next()["t_s"], 30.0);
}

#[cfg(target_os = "linux")]
#[test]
fn serial_source_through_a_pseudo_terminal() {
    use std::os::fd::FromRawFd;
    let (mut master, mut slave) = (0, 0);
    // SAFETY: openpty fills two file descriptors it opened; no buffers are passed.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(rc, 0, "openpty");
    // The slave descriptor stays open for the test's life, so the terminal never hangs up.
    // SAFETY: ptsname on a master descriptor openpty returned; the string is copied at once.
    let name = unsafe {
        let p = libc::ptsname(master);
        assert!(!p.is_null());
        std::ffi::CStr::from_ptr(p).to_string_lossy().into_owned()
    };
    // SAFETY: `master` is an open descriptor this test owns from here on.
    let mut tty = unsafe { std::fs::File::from_raw_fd(master) };
    let lander = Running::start(&[
        "live",
        "--serial",
        &name,
        "--baud",
        "4800",
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    let lines = fixes(0, 3);
    // Keep writing until the port is open and the first line comes through.
    let first = loop {
        write!(tty, "{}\r\n", lines[0]).expect("writes");
        if let Ok(l) = lander.lines.recv_timeout(Duration::from_millis(500)) {
            break l;
        }
    };
    assert!(first.contains("\"t_s\":0.0"), "{first}");
    write!(tty, "{}\r\n{}\r\n", lines[1], lines[2]).expect("writes");
    let mut ts = Vec::new();
    while ts.len() < 2 {
        let v = lander.next();
        if v["t_s"] != 0.0 {
            ts.push(v["t_s"].as_f64().expect("t"));
        }
    }
    assert_eq!(ts, vec![10.0, 20.0]);
}

#[test]
fn recording_never_overwrites_and_the_log_feeds_compare() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rec = dir.path().display().to_string();
    let args = [
        "live", "--replay", REPLAY, "--speed", "0", "--format", "json", "--record", &rec,
    ];
    let (code, _, err) = common::run(&args);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = common::run(&args);
    assert_eq!(code, 0, "{err}");
    let raw = std::fs::read_to_string(dir.path().join("live-raw.log")).expect("raw log");
    let raw2 = std::fs::read_to_string(dir.path().join("live-raw-2.log")).expect("second raw log");
    let replay = std::fs::read_to_string(REPLAY).expect("replay");
    assert_eq!(raw, replay, "every line received is in the raw log");
    assert_eq!(raw2, replay);
    let log = dir.path().join("live-dive.csv");
    let log_text = std::fs::read_to_string(&log).expect("dive log");
    let parsed = lander::divelog::parse(&log_text, "live-dive.csv").expect("a dive log");
    // The descent's accepted fixes: the ones on the seabed after the touchdown stay out.
    assert!(
        (650..700).contains(&parsed.points.len()),
        "{}",
        parsed.points.len()
    );
    let shown = log.display().to_string();
    let (code, out, err) = common::run(&["compare", "--log", &shown, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("rms"), "{out}");
    let (code, out, err) = common::run(&["calibrate", "--log", &shown]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("0.55"), "{out}");
    // --append adds to the first recording.
    let (code, _, err) = common::run(&[
        "live", "--replay", REPLAY, "--speed", "0", "--format", "json", "--record", &rec,
        "--append",
    ]);
    assert_eq!(code, 0, "{err}");
    let raw = std::fs::read_to_string(dir.path().join("live-raw.log")).expect("raw log");
    assert_eq!(raw.len(), 2 * replay.len());
    assert!(!dir.path().join("live-raw-3.log").exists());
}

#[test]
fn import_track_writes_a_dive_log() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_path = dir.path().join("dive.csv");
    let out = out_path.display().to_string();
    let (code, text, err) = common::run(&["import-track", REPLAY, "--out", &out]);
    assert_eq!(code, 0, "{err}");
    assert!(!text.contains("wrote"), "{text}");
    assert!(
        err.contains(&format!("lander: wrote {out}: ")) && err.contains(" fixes"),
        "{err}"
    );
    let log = lander::divelog::parse(&std::fs::read_to_string(&out_path).expect("log"), "x")
        .expect("a dive log");
    assert_eq!(log.points.len(), 700);
    let (code, _, err) = common::run(&["import-track", "/no/such/feed", "--out", &out]);
    assert_eq!(code, 2);
    assert!(err.contains("/no/such/feed: no such file"), "{err}");
    let garbage = dir.path().join("garbage.txt");
    std::fs::write(&garbage, b"\xff\xfe\n hello\n").expect("writes");
    let g = garbage.display().to_string();
    let (code, _, err) = common::run(&["import-track", &g, "--out", &out]);
    assert_eq!(code, 2);
    assert!(err.contains("no dive log written"), "{err}");
}

#[test]
fn bad_input_is_a_clear_message_and_exit_2() {
    let held = UdpSocket::bind("127.0.0.1:0").expect("binds");
    let addr = held.local_addr().expect("addr").to_string();
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec![
                "live".into(),
                "--udp".into(),
                addr.clone(),
                "--format".into(),
                "json".into(),
            ],
            format!("--udp {addr}: the port is in use"),
        ),
        (
            vec![
                "live".into(),
                "--replay".into(),
                "/no/such/file".into(),
                "--format".into(),
                "json".into(),
            ],
            "--replay /no/such/file: no such file".into(),
        ),
        (
            vec![
                "live".into(),
                "--follow".into(),
                "/no/such/file".into(),
                "--format".into(),
                "json".into(),
            ],
            "--follow /no/such/file: no such file".into(),
        ),
        (
            vec![
                "live".into(),
                "--serial".into(),
                "/dev/no-such-tty".into(),
                "--format".into(),
                "json".into(),
            ],
            "--serial /dev/no-such-tty: cannot open".into(),
        ),
        (
            vec![
                "live".into(),
                "--replay".into(),
                REPLAY.into(),
                "--drop-time".into(),
                "25:00".into(),
            ],
            "--drop-time `25:00`: expected HH:MM:SS in UTC".into(),
        ),
        (
            vec![
                "live".into(),
                "--replay".into(),
                REPLAY.into(),
                "--speed".into(),
                "-1".into(),
            ],
            "--speed -1".into(),
        ),
        (
            vec!["live".into(), "--tcp".into(), "no-port".into()],
            "--tcp no-port: not HOST:PORT".into(),
        ),
    ];
    for (args, want) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = common::run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(&want), "{args:?}: {err}");
    }
}

#[test]
fn garbage_and_huge_lines_in_a_replay_are_counted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.nmea");
    let mut bytes = Vec::new();
    for l in fixes(0, 3) {
        bytes.extend_from_slice(l.as_bytes());
        bytes.push(b'\n');
    }
    bytes.extend_from_slice(&[0xff, 0x00, 0xfe, b'\n']);
    bytes.extend(std::iter::repeat_n(b'$', 100_000));
    bytes.push(b'\n');
    for l in fixes(3, 3) {
        bytes.extend_from_slice(l.as_bytes());
        bytes.push(b'\n');
    }
    std::fs::write(&path, &bytes).expect("writes");
    let p = path.display().to_string();
    let (code, out, err) = common::run(&[
        "live",
        "--replay",
        &p,
        "--speed",
        "0",
        "--format",
        "json",
        "--drop-time",
        "10:00:00",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    let summary = lines.last().expect("summary");
    assert_eq!(summary["counts"]["accepted"], 6);
    assert_eq!(summary["counts"]["skipped"]["too-long"], 1);
    assert_eq!(summary["counts"]["skipped"]["invalid-utf8"], 1);
}
