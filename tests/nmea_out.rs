//! `lander live --nmea-out HOST:PORT`: a UDP listener on 127.0.0.1 receives the replay of the
//! shipped whole-dive feed; every datagram is checked by a parser written here (checksum,
//! field layout), against the synthetic dive's truth.

mod common;

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use lander::geo::LatLon;
use lander::live::synth::DivePlan;

const WHOLE: &str = "assets/live/whole-dive.nmea";

/// One parsed sentence: the talker, the sentence type and the fields after the address.
#[derive(Debug, Clone)]
struct Parsed {
    kind: String,
    fields: Vec<String>,
}

/// Parses one datagram as one NMEA 0183 sentence, or says why it is not one.
fn parse(datagram: &[u8]) -> Result<Parsed, String> {
    let text = std::str::from_utf8(datagram).map_err(|e| e.to_string())?;
    if text.len() > 82 {
        return Err(format!("{} characters, NMEA allows 82", text.len()));
    }
    let line = text.strip_suffix("\r\n").ok_or("no CR LF at the end")?;
    let line = line.strip_prefix('$').ok_or("no $ at the start")?;
    let (body, sum) = line.rsplit_once('*').ok_or("no checksum")?;
    if sum.len() != 2 || sum.chars().any(|c| c.is_ascii_lowercase()) {
        return Err(format!("checksum `{sum}` is not two upper-case hex digits"));
    }
    let expected = u8::from_str_radix(sum, 16).map_err(|e| e.to_string())?;
    let mut actual = 0u8;
    for b in body.bytes() {
        if !(0x20..0x7f).contains(&b) || b == b'$' || b == b'*' || b == b'!' {
            return Err(format!("character {b:#x} not allowed in a sentence"));
        }
        actual ^= b;
    }
    if actual != expected {
        return Err(format!("checksum {expected:02X}, computed {actual:02X}"));
    }
    let mut fields: Vec<String> = body.split(',').map(str::to_string).collect();
    let address = fields.remove(0);
    if address.len() != 5 || !address.chars().all(|c| c.is_ascii_uppercase()) {
        return Err(format!("address `{address}`"));
    }
    Ok(Parsed {
        kind: address[2..].to_string(),
        fields,
    })
}

/// Degrees of a `ddmm.mmmm` (or `dddmm.mmmm`) field and its hemisphere.
fn degrees(value: &str, hemisphere: &str, longitude: bool) -> Result<f64, String> {
    let digits = if longitude { 5 } else { 4 };
    let (whole, frac) = value.split_once('.').ok_or("no decimal point")?;
    if whole.len() != digits
        || frac.len() != 4
        || !(whole.to_string() + frac)
            .bytes()
            .all(|b| b.is_ascii_digit())
    {
        return Err(format!(
            "`{value}` is not {}mm.mmmm",
            "d".repeat(digits - 2)
        ));
    }
    let d: f64 = whole[..digits - 2].parse().map_err(|_| "degrees")?;
    let m: f64 = value[digits - 2..].parse().map_err(|_| "minutes")?;
    if m >= 60.0 {
        return Err(format!("minutes {m} ≥ 60"));
    }
    let sign = match (longitude, hemisphere) {
        (false, "N") | (true, "E") => 1.0,
        (false, "S") | (true, "W") => -1.0,
        _ => return Err(format!("hemisphere `{hemisphere}`")),
    };
    Ok(sign * (d + m / 60.0))
}

/// A `TLL`: (target number, position, name, UTC field, status).
fn tll(p: &Parsed) -> Result<(u32, LatLon, String, String, String), String> {
    let f = &p.fields;
    if f.len() != 9 {
        return Err(format!("{} fields, TLL has 9: {f:?}", f.len()));
    }
    let n: u32 = f[0].parse().map_err(|_| format!("target `{}`", f[0]))?;
    if f[0].len() != 2 || !(1..=99).contains(&n) {
        return Err(format!("target number `{}`", f[0]));
    }
    let at = LatLon::new(degrees(&f[1], &f[2], false)?, degrees(&f[3], &f[4], true)?)
        .map_err(|e| e.to_string())?;
    let utc = &f[6];
    let utc_ok = utc.is_empty()
        || (utc.len() == 9
            && utc.as_bytes()[6] == b'.'
            && utc[..2].parse::<u32>().is_ok_and(|h| h < 24)
            && utc[2..4].parse::<u32>().is_ok_and(|m| m < 60)
            && utc[4..6].parse::<u32>().is_ok_and(|s| s < 60));
    if !utc_ok {
        return Err(format!("UTC `{utc}`"));
    }
    if !["L", "Q", "T"].contains(&f[7].as_str()) || !["", "R"].contains(&f[8].as_str()) {
        return Err(format!("status `{}` or reference `{}`", f[7], f[8]));
    }
    Ok((n, at, f[5].clone(), utc.clone(), f[7].clone()))
}

/// A `WPL`: (position, name).
fn wpl(p: &Parsed) -> Result<(LatLon, String), String> {
    let f = &p.fields;
    if f.len() != 5 || f[4].is_empty() {
        return Err(format!("{} fields, WPL has 5 with a name: {f:?}", f.len()));
    }
    let at = LatLon::new(degrees(&f[0], &f[1], false)?, degrees(&f[2], &f[3], true)?)
        .map_err(|e| e.to_string())?;
    Ok((at, f[4].clone()))
}

/// Seconds of day of a `hhmmss.ss` field.
fn seconds(utc: &str) -> f64 {
    utc[..2].parse::<f64>().unwrap() * 3600.0
        + utc[2..4].parse::<f64>().unwrap() * 60.0
        + utc[4..].parse::<f64>().unwrap()
}

/// Runs `lander live` on `args` with `--nmea-out` to a listener; the datagrams received and
/// the JSON summary.
fn listen(args: &[&str]) -> (Vec<Vec<u8>>, serde_json::Value) {
    let socket = UdpSocket::bind("127.0.0.1:0").expect("binds");
    socket
        .set_read_timeout(Some(Duration::from_millis(100)))
        .expect("timeout");
    let port = socket.local_addr().expect("addr").port();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_reader = stop.clone();
    let reader = std::thread::spawn(move || {
        let mut got = Vec::new();
        let mut buf = [0u8; 2048];
        loop {
            match socket.recv(&mut buf) {
                Ok(n) => got.push(buf[..n].to_vec()),
                Err(_) if stop_reader.load(Ordering::Relaxed) => break,
                Err(_) => {}
            }
        }
        got
    });
    let dest = format!("127.0.0.1:{port}");
    let mut all = vec![
        "live",
        "--speed",
        "0",
        "--format",
        "json",
        "--nmea-out",
        &dest,
    ];
    all.extend_from_slice(args);
    let (code, out, err) = common::run(&all);
    stop.store(true, Ordering::Relaxed);
    let got = reader.join().expect("reader");
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(out.lines().last().expect("a summary")).expect("json");
    (got, summary)
}

#[test]
fn a_plotter_receives_valid_targets_and_the_surfacing_waypoint() {
    let (got, summary) = listen(&["--replay", WHOLE]);
    assert_eq!(summary["type"], "summary");
    let sent = summary["nmea_sent"].as_u64().expect("nmea_sent");
    assert_eq!(summary["nmea_send_errors"], 0);
    // Loopback may drop a datagram when the reader lags; nearly all arrive.
    assert!(
        got.len() as u64 <= sent && got.len() as u64 >= sent * 99 / 100,
        "{} of {sent}",
        got.len()
    );
    let parsed: Vec<Parsed> = got
        .iter()
        .map(|d| parse(d).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(d))))
        .collect();
    let mut targets: std::collections::BTreeMap<u32, Vec<(LatLon, String, String, String)>> =
        Default::default();
    let mut waypoints = Vec::new();
    for p in &parsed {
        match p.kind.as_str() {
            "TLL" => {
                let (n, at, name, utc, status) = tll(p).unwrap_or_else(|e| panic!("{e}: {p:?}"));
                targets.entry(n).or_default().push((at, name, utc, status));
            }
            "WPL" => waypoints.push(wpl(p).unwrap_or_else(|e| panic!("{e}: {p:?}"))),
            other => panic!("unexpected sentence {other}"),
        }
    }
    // The lander and both predicted points, each under one fixed name.
    assert_eq!(targets.keys().copied().collect::<Vec<_>>(), [1, 2, 3]);
    for (n, name) in [
        (1, "LANDER"),
        (2, "LANDER LANDING"),
        (3, "LANDER SURFACING"),
    ] {
        assert!(targets[&n].iter().all(|t| t.1 == name), "target {n}");
        // At most one per second of the feed's clock (times of day, across midnight).
        for w in targets[&n].windows(2) {
            let dt = (seconds(&w[1].2) - seconds(&w[0].2)).rem_euclid(86_400.0);
            assert!(dt >= 1.0, "target {n}: {} then {}", w[0].2, w[1].2);
        }
    }
    assert!(targets[&1].len() > 500, "{}", targets[&1].len());
    assert!(waypoints.iter().all(|w| w.1 == "LANDER UP"));
    // The truth: the lander drifts with the current while it moves, from the drop point.
    let m = lander::mission::embedded();
    let plan = DivePlan::shipped();
    let tl = plan.timeline(&m).expect("dives");
    let moving = tl.landing_s + (tl.surfacing_s.unwrap() - tl.liftoff_s.unwrap());
    let (lat0, lon0) = plan.base.ship_start_deg;
    let drop = LatLon::new(lat0, lon0).unwrap();
    let (ce, cn) = plan.base.current_m_s;
    let surfaced = drop.offset_m(ce * moving, cn * moving);
    let landed = drop.offset_m(ce * tl.landing_s, cn * tl.landing_s);
    let last = waypoints.last().expect("a waypoint");
    assert!(
        last.0.distance_m(surfaced) < 150.0,
        "last WPL {:?} is {:.0} m from where the lander surfaced",
        last.0,
        last.0.distance_m(surfaced)
    );
    // The waypoint moves with the prediction, and only when it moves.
    assert!(waypoints.len() >= 2 && waypoints.len() < targets[&3].len());
    let landing = targets[&2].last().expect("a landing target");
    assert!(
        landing.0.distance_m(landed) < 100.0 && landing.3 == "T",
        "{landing:?}"
    );
    // The lander's last target is where it surfaced, and tracked.
    let lander = targets[&1].last().expect("the lander");
    assert!(lander.0.distance_m(surfaced) < 100.0 && lander.3 == "T");
}

#[test]
fn bad_destinations_are_refused_with_the_allowed_range() {
    for bad in ["plotter", "127.0.0.1:0", "127.0.0.1:99999", ":10110"] {
        let (code, _, err) = common::run(&[
            "live",
            "--speed",
            "0",
            "--format",
            "json",
            "--replay",
            WHOLE,
            "--nmea-out",
            bad,
        ]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(
            err.starts_with("lander: error: --nmea-out") && err.contains("1 to 65535"),
            "{err}"
        );
    }
}
