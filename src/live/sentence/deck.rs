//! The deck box's range replies (`RNG:`) and the operator-event lines `lander live` writes in a
//! recording (`# lander: …`). Pure, like the rest of the parser.

use super::{Fields, Reject, Sentence, short};

/// One range reply of an EdgeTech-style deck box, as a logger writes it:
/// `YYYY-MM-DD HH:MM:SS.ffffff RNG: TX = 12.00 RX = 12.00 TIME = 6.8375`. The reply is split on
/// single spaces from `RNG:` on: field 3 the transmit frequency, field 6 the receive frequency
/// (kHz), field 9 the two-way travel time (s) or `--.---` (no reply) — the layout
/// ob_inst_survey's `ranging_surv_stream.py` reads.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RangeReply {
    /// UTC time of day of the logger's stamp, s.
    pub time_of_day_s: f64,
    /// Transmit frequency, kHz.
    pub tx_khz: f64,
    /// Receive frequency, kHz (which release answered).
    pub rx_khz: f64,
    /// Two-way travel time, s; `None` when no reply came.
    pub two_way_s: Option<f64>,
}

impl RangeReply {
    /// The beacon id of the release that answers on `rx_khz`: `RNG12.00`.
    pub fn beacon(&self) -> String {
        format!("RNG{:.2}", self.rx_khz)
    }
}

/// Prefix of the operator-event lines `lander live` writes in its raw log.
pub const OPERATOR_PREFIX: &str = "# lander: ";

/// What an operator did, with its UTC time of day, s: `# lander: release-at HH:MM:SS.ss` or
/// `# lander: drop-at HH:MM:SS.ss`, so every follower of a recording sees it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum OperatorEvent {
    /// The release command was sent.
    Release(f64),
    /// The lander was dropped.
    Drop(f64),
}

impl OperatorEvent {
    /// The line that records it.
    pub fn line(&self) -> String {
        let (word, t) = match *self {
            OperatorEvent::Release(t) => ("release-at", t),
            OperatorEvent::Drop(t) => ("drop-at", t),
        };
        let c = (t.rem_euclid(86_400.0) * 100.0).round() as u64 % 8_640_000;
        format!(
            "{OPERATOR_PREFIX}{word} {:02}:{:02}:{:02}.{:02}",
            c / 360_000,
            c / 6000 % 60,
            c / 100 % 60,
            c % 100
        )
    }
}

/// `HH:MM:SS[.fff…]` as seconds since midnight.
pub fn clock_s(s: &str) -> Option<f64> {
    let mut parts = s.split(':');
    let (h, m, sec) = (parts.next()?, parts.next()?, parts.next()?);
    if parts.next().is_some() || h.len() != 2 || m.len() != 2 || sec.len() < 2 {
        return None;
    }
    if !h.bytes().chain(m.bytes()).all(|b| b.is_ascii_digit())
        || !sec.bytes().all(|b| b.is_ascii_digit() || b == b'.')
        || !sec.as_bytes()[..2].iter().all(u8::is_ascii_digit)
    {
        return None;
    }
    let (h, m): (u32, u32) = (h.parse().ok()?, m.parse().ok()?);
    let sec: f64 = sec.parse().ok()?;
    (h < 24 && m < 60 && (0.0..61.0).contains(&sec)).then(|| f64::from(h * 3600 + m * 60) + sec)
}

/// A deck box's `RNG:` line (see [`RangeReply`]).
pub(super) fn range_reply(line: &str, at: usize) -> Result<Sentence, Reject> {
    let reply = &line[at..];
    let f: Vec<&str> = reply.split(' ').collect();
    let r = Fields { kind: "RNG", f: &f };
    let stamp = line[..at].trim();
    let time = stamp.rsplit(' ').next().and_then(clock_s).ok_or_else(|| {
        r.bad(
            0,
            "time",
            format!(
                "`{}` before RNG: is not a logger's HH:MM:SS time",
                short(stamp)
            ),
        )
    })?;
    if f.len() < 10 || f[1] != "TX" || f[4] != "RX" || f[7] != "TIME" {
        return Err(r.bad(0, "layout", "expected `RNG: TX = f RX = f TIME = t`".into()));
    }
    let khz = |i: usize, name: &'static str| {
        f[i].parse::<f64>()
            .ok()
            .filter(|v| (1.0..=100.0).contains(v))
            .ok_or_else(|| r.bad(i, name, format!("`{}`: allowed 1 to 100 kHz", short(f[i]))))
    };
    let (tx_khz, rx_khz) = (khz(3, "TX")?, khz(6, "RX")?);
    let two_way_s = if f[9].starts_with("--") {
        None
    } else {
        Some(
            f[9].parse::<f64>()
                .ok()
                .filter(|v| *v > 0.0 && *v <= 30.0)
                .ok_or_else(|| {
                    r.bad(
                        9,
                        "TIME",
                        format!("`{}`: allowed (0, 30] s or --.---", short(f[9])),
                    )
                })?,
        )
    };
    Ok(Sentence::Range(RangeReply {
        time_of_day_s: time,
        tx_khz,
        rx_khz,
        two_way_s,
    }))
}

/// An operator's event line (see [`OperatorEvent`]); other comments are blank.
pub(super) fn operator(line: &str) -> Sentence {
    let Some(rest) = line.strip_prefix(OPERATOR_PREFIX) else {
        return Sentence::Blank;
    };
    let mut words = rest.split_whitespace();
    let (word, time) = (words.next(), words.next().and_then(clock_s));
    match (word, time) {
        (Some("release-at"), Some(t)) => Sentence::Operator(OperatorEvent::Release(t)),
        (Some("drop-at"), Some(t)) => Sentence::Operator(OperatorEvent::Drop(t)),
        _ => Sentence::Blank,
    }
}
