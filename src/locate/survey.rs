//! Relocation-survey files parsed into pings: the SIO layout (`msec.` lines after a `Key: value`
//! header), the WHOI layout (`#` header, comma-separated pings) and the program's own deck-box
//! recordings (`RNG:` replies with the ship's `$--GGA`, in one file or two merged by time).
//! Layouts as described in OBSrange's sample files (Russell et al. 2019) and the deck box's
//! serial output as ob_inst_survey reads it. Pure: text in, pings or an error naming the line.

use thiserror::Error;

use crate::geo::{self, Axis, LatLon};
use crate::live::sentence::{self, Reject, Sentence};

/// Longest two-way travel time accepted, ms (30 s: a slant range of 22 km at 1500 m/s, twice the
/// deepest ocean).
pub const MAX_TWTT_MS: f64 = 30_000.0;
/// Most pings read from one survey (a survey at one ping every 10 s for a day is 8640).
pub const MAX_PINGS: usize = 20_000;
/// Longest gap between two GPS fixes a ping's ship position is interpolated across, s.
pub const MAX_GPS_GAP_S: f64 = 30.0;

/// A bad survey file: the 1-based line (0 for the whole file) and what is wrong.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}{message}", if *line == 0 { String::new() } else { format!("line {line}: ") })]
pub struct SurveyError {
    /// 1-based line number, 0 when the problem is the whole file.
    pub line: usize,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl SurveyError {
    /// An error at `line`.
    fn at(line: usize, message: impl Into<String>) -> Self {
        SurveyError {
            line,
            message: message.into(),
        }
    }
}

/// Which layout a survey file is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Scripps (SIO) ranging program: `6372 msec. Lat: … Lon: … Alt: … Time(UTC): …`.
    Sio,
    /// WHOI ranging program: `#` header, `date time, rng m, rng ms, lat, lon, GPS time, heading`.
    Whoi,
    /// The program's own recording of the deck box's `RNG:` lines and the ship's GGA.
    Recording,
}

pub use crate::ranging::pings::{Ping, Survey};

impl Survey {
    /// An empty survey of `station`.
    fn new(station: &str) -> Self {
        Survey {
            station: station.to_string(),
            drop: None,
            depth_m: None,
            tat_ms: None,
            sound_speed_m_s: None,
            pings: Vec::new(),
            no_reply: 0,
            no_position: 0,
        }
    }

    /// Appends a ping, refusing more than [`MAX_PINGS`].
    fn push(&mut self, ping: Ping) -> Result<(), SurveyError> {
        if self.pings.len() >= MAX_PINGS {
            return Err(SurveyError::at(
                ping.line,
                format!("more than {MAX_PINGS} pings in one survey"),
            ));
        }
        self.pings.push(ping);
        Ok(())
    }
}

/// The layout of a survey file from its first lines, or `None` when it is none of them.
pub fn detect(text: &str) -> Option<Layout> {
    for line in text.lines().take(400) {
        let t = line.trim();
        if t.starts_with("Ranging data taken on") || t.contains(" msec.") {
            return Some(Layout::Sio);
        }
        if t.starts_with("# Drop-Point") || (!t.starts_with('#') && t.matches(',').count() == 6) {
            return Some(Layout::Whoi);
        }
        if t.contains("RNG:") || t.contains("GGA,") {
            return Some(Layout::Recording);
        }
    }
    None
}

/// A travel time in ms checked against (0, [`MAX_TWTT_MS`]], as seconds.
fn twtt_from_ms(text: &str, line: usize) -> Result<f64, SurveyError> {
    let ms: f64 = text.trim().parse().map_err(|_| {
        SurveyError::at(
            line,
            format!("travel time `{}` is not a number", short(text)),
        )
    })?;
    if !(ms > 0.0 && ms <= MAX_TWTT_MS) {
        return Err(SurveyError::at(
            line,
            format!("travel time {ms} ms: allowed above 0 and at most {MAX_TWTT_MS} ms"),
        ));
    }
    Ok(ms / 1000.0)
}

/// At most 40 characters of `text`, escaped, for a message.
fn short(text: &str) -> String {
    crate::input::echo(text.trim())
}

/// A header number checked against `lo..=hi`.
fn header_number(
    value: &str,
    line: usize,
    what: &str,
    lo: f64,
    hi: f64,
) -> Result<f64, SurveyError> {
    let v: f64 = value
        .split_whitespace()
        .next()
        .unwrap_or("")
        .parse()
        .map_err(|_| SurveyError::at(line, format!("{what} `{}` is not a number", short(value))))?;
    if !(lo..=hi).contains(&v) {
        return Err(SurveyError::at(
            line,
            format!("{what} {v} is outside {lo} to {hi}"),
        ));
    }
    Ok(v)
}

/// A drop point's latitude or longitude in decimal degrees (SIO) or degrees and minutes (WHOI).
fn header_coordinate(value: &str, line: usize, axis: Axis) -> Result<f64, SurveyError> {
    let v = value.trim();
    let parsed = match v.parse::<f64>() {
        Ok(d) => match axis {
            Axis::Latitude => LatLon::new(d, 0.0).map(|p| p.latitude_deg),
            Axis::Longitude => LatLon::new(0.0, d).map(|p| p.longitude_deg),
        },
        Err(_) => geo::parse_dm(v, axis),
    };
    parsed.map_err(|e| SurveyError::at(line, format!("drop point: {e}")))
}

/// The drop point once both coordinates are known.
fn drop_point(lat: Option<f64>, lon: Option<f64>) -> Option<LatLon> {
    LatLon::new(lat?, lon?).ok()
}

/// Parses a survey in the SIO layout (see [`Layout::Sio`]).
pub fn parse_sio(text: &str) -> Result<Survey, SurveyError> {
    let mut s = Survey::new("");
    let (mut lat, mut lon) = (None, None);
    let mut in_header = true;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if in_header {
            if line.starts_with("===") {
                in_header = false;
                continue;
            }
            if !line.contains(" msec.") {
                let (key, value) = line.split_once(':').unwrap_or((line, ""));
                match key.trim() {
                    "Site" => s.station = value.trim().to_string(),
                    "Drop Point (Latitude)" => {
                        lat = Some(header_coordinate(value, n, Axis::Latitude)?)
                    }
                    "Drop Point (Longitude)" => {
                        lon = Some(header_coordinate(value, n, Axis::Longitude)?)
                    }
                    "Depth (meters)" => {
                        s.depth_m = Some(header_number(value, n, "depth (m)", 1.0, 11_000.0)?)
                    }
                    _ => {}
                }
                continue;
            }
            in_header = false;
        }
        if line.starts_with("Event skipped") {
            s.no_reply += 1;
            continue;
        }
        let ping = sio_ping(line, n)?;
        s.push(ping)?;
    }
    s.drop = drop_point(lat, lon);
    Ok(s)
}

/// One SIO ping line: ` 6372 msec. Lat: 6 17.5082 S  Lon: 131 54.2578 W  Alt: 13.51
/// Time(UTC): 2018:110:21:16:00`.
fn sio_ping(line: &str, n: usize) -> Result<Ping, SurveyError> {
    let bad = |what: &str| {
        SurveyError::at(
            n,
            format!(
                "`{}` is not a ping: {what} (expected `6372 msec. Lat: 6 17.5082 S  Lon: 131 \
                 54.2578 W  Alt: 13.51 Time(UTC): 2018:110:21:16:00`)",
                short(line)
            ),
        )
    };
    let (ms, rest) = line.split_once("msec.").ok_or_else(|| bad("no `msec.`"))?;
    let twtt_s = twtt_from_ms(ms, n)?;
    let field = |key: &str, next: &str| -> Option<&str> {
        let from = rest.find(key)? + key.len();
        let to = rest[from..].find(next).map_or(rest.len(), |k| from + k);
        Some(rest[from..to].trim())
    };
    let lat = field("Lat:", "Lon:").ok_or_else(|| bad("no `Lat:`"))?;
    let lon = field("Lon:", "Alt:").ok_or_else(|| bad("no `Lon:`"))?;
    let lat = geo::parse_dm(lat, Axis::Latitude).map_err(|e| SurveyError::at(n, e.to_string()))?;
    let lon = geo::parse_dm(lon, Axis::Longitude).map_err(|e| SurveyError::at(n, e.to_string()))?;
    let time = field("Time(UTC):", "\u{0}").ok_or_else(|| bad("no `Time(UTC):`"))?;
    let time_s = sio_time_s(time).ok_or_else(|| bad("the time is not YYYY:DOY:HH:MM:SS"))?;
    Ok(Ping {
        line: n,
        time_s,
        ship: LatLon::new(lat, lon).map_err(|e| SurveyError::at(n, e.to_string()))?,
        twtt_s,
        operator_rejected: false,
    })
}

/// `YYYY:DOY:HH:MM:SS` as seconds since the start of the year.
fn sio_time_s(text: &str) -> Option<f64> {
    let p: Vec<&str> = text.split(':').collect();
    if p.len() != 5 {
        return None;
    }
    let num = |s: &str| s.trim().parse::<f64>().ok();
    let (doy, h, m, sec) = (num(p[1])?, num(p[2])?, num(p[3])?, num(p[4])?);
    let ok = (1.0..=366.0).contains(&doy)
        && (0.0..24.0).contains(&h)
        && (0.0..60.0).contains(&m)
        && (0.0..61.0).contains(&sec);
    ok.then_some((doy - 1.0) * 86_400.0 + h * 3600.0 + m * 60.0 + sec)
}

/// Parses a survey in the WHOI layout (see [`Layout::Whoi`]).
pub fn parse_whoi(text: &str) -> Result<Survey, SurveyError> {
    let mut s = Survey::new("");
    let (mut lat, mut lon) = (None, None);
    let mut day0: Option<f64> = None;
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(h) = line.strip_prefix('#') {
            let Some((key, value)) = h.split_once(':') else {
                continue;
            };
            match key.trim() {
                "Instrument" => s.station = value.trim().to_string(),
                "Drop-Point Latitude" => lat = Some(header_coordinate(value, n, Axis::Latitude)?),
                "Drop-Point Longitude" => lon = Some(header_coordinate(value, n, Axis::Longitude)?),
                "Drop-Point Depth (m)" => {
                    s.depth_m = Some(header_number(value, n, "depth (m)", 1.0, 11_000.0)?)
                }
                "TAT" => s.tat_ms = Some(header_number(value, n, "TAT (ms)", 0.0, 1000.0)?),
                "Speed of Sound" => {
                    s.sound_speed_m_s = Some(header_number(
                        value,
                        n,
                        "sound speed (m/s)",
                        1400.0,
                        1600.0,
                    )?)
                }
                _ => {}
            }
            continue;
        }
        let ping = whoi_ping(line, n, &mut day0)?;
        s.push(ping)?;
    }
    s.drop = drop_point(lat, lon);
    Ok(s)
}

/// One WHOI ping line: `2023-04-06 05:10:05,  2329,  3106, 01 35.6648 N, 091 48.5082 W,
/// 05:10:03.00, 84.1`; a `*` anywhere marks it rejected by the operator. `day0` is the first
/// ping's date as days since 2000-01-01, for a time base that crosses midnight.
fn whoi_ping(line: &str, n: usize, day0: &mut Option<f64>) -> Result<Ping, SurveyError> {
    let operator_rejected = line.contains('*');
    let cleaned = line.replace('*', "");
    let f: Vec<&str> = cleaned.split(',').map(str::trim).collect();
    if f.len() < 5 {
        return Err(SurveyError::at(
            n,
            format!(
                "`{}` is not a ping: expected `date time, rng m, rng ms, latitude, longitude, GPS \
                 time, heading`",
                short(line)
            ),
        ));
    }
    let twtt_s = twtt_from_ms(f[2], n)?;
    let lat = geo::parse_dm(f[3], Axis::Latitude).map_err(|e| SurveyError::at(n, e.to_string()))?;
    let lon =
        geo::parse_dm(f[4], Axis::Longitude).map_err(|e| SurveyError::at(n, e.to_string()))?;
    let (date, clock) = f[0].split_once(' ').unwrap_or(("", f[0]));
    let tod = sentence::clock_s(clock.trim()).ok_or_else(|| {
        SurveyError::at(
            n,
            format!("`{}` is not a YYYY-MM-DD HH:MM:SS time", short(f[0])),
        )
    })?;
    let day = days_of(date.trim()).unwrap_or(0.0);
    let d0 = *day0.get_or_insert(day);
    Ok(Ping {
        line: n,
        time_s: (day - d0) * 86_400.0 + tod,
        ship: LatLon::new(lat, lon).map_err(|e| SurveyError::at(n, e.to_string()))?,
        twtt_s,
        operator_rejected,
    })
}

/// `YYYY-MM-DD` as a day count (30.6-day months: only differences of a few days matter).
fn days_of(date: &str) -> Option<f64> {
    let mut p = date.split('-').map(|s| s.parse::<f64>().ok());
    let (y, m, d) = (p.next()??, p.next()??, p.next()??);
    Some(y * 365.25 + (m * 30.6).floor() + d)
}

/// A deck-box reply or a GPS fix from one recorded file, with its line and unwrapped time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// A range reply: `rx_khz` the release that answered, `twtt_s` `None` for no reply.
    Range {
        /// 1-based line.
        line: usize,
        /// Logger time at the reply, s (time of day, unwrapped across midnight).
        time_s: f64,
        /// Receive frequency, kHz.
        rx_khz: f64,
        /// Two-way travel time, s.
        twtt_s: Option<f64>,
    },
    /// The ship's GPS position.
    Ship {
        /// GPS time, s (time of day, unwrapped across midnight).
        time_s: f64,
        /// Where.
        at: LatLon,
    },
}

/// The range replies and GGA fixes of one recorded file (other lines are skipped; an `RNG:`
/// or GGA line that does not parse is an error naming its line).
pub fn recording_events(text: &str) -> Result<Vec<Event>, SurveyError> {
    let mut out = Vec::new();
    let mut unwrap = Unwrap::default();
    for (i, raw) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw.trim_end_matches('\r');
        let is_range = line.contains("RNG:");
        let is_gga = line.contains("GGA,");
        if !is_range && !is_gga {
            continue;
        }
        match sentence::parse(line.as_bytes()) {
            Ok(Sentence::Range(r)) => out.push(Event::Range {
                line: n,
                time_s: unwrap.time(r.time_of_day_s),
                rx_khz: r.rx_khz,
                twtt_s: r.two_way_s,
            }),
            Ok(Sentence::ShipPosition {
                time_of_day_s: Some(t),
                lat_deg,
                lon_deg,
            }) => {
                let at = LatLon::new(lat_deg, lon_deg)
                    .map_err(|e| SurveyError::at(n, format!("GGA: {e}")))?;
                out.push(Event::Ship {
                    time_s: unwrap.time(t),
                    at,
                });
            }
            Ok(_) | Err(Reject::NotValid) => {}
            Err(e) => return Err(SurveyError::at(n, e.to_string())),
        }
        if out.len() > 64 * MAX_PINGS {
            return Err(SurveyError::at(n, "too many lines for one survey"));
        }
    }
    Ok(out)
}

/// Times of day made monotonic across midnight (a drop of more than 12 h adds a day).
#[derive(Debug, Default)]
struct Unwrap {
    last_s: Option<f64>,
    offset_s: f64,
}

impl Unwrap {
    /// The unwrapped time of `time_of_day_s`.
    fn time(&mut self, time_of_day_s: f64) -> f64 {
        if self.last_s.is_some_and(|l| time_of_day_s < l - 43_200.0) {
            self.offset_s += 86_400.0;
        }
        self.last_s = Some(time_of_day_s);
        time_of_day_s + self.offset_s
    }
}

/// The surveys of recorded files merged by time: one per release (receive frequency), named
/// `RNG12.00`, each reply paired with the ship's position at the interrogation (the logger's
/// time less the travel time), interpolated between the GPS fixes around it.
pub fn merge_recording(files: &[Vec<Event>]) -> Result<Vec<Survey>, SurveyError> {
    let mut ships: Vec<(f64, LatLon)> = Vec::new();
    let mut ranges: Vec<(usize, f64, f64, Option<f64>)> = Vec::new();
    for e in files.iter().flatten() {
        match *e {
            Event::Ship { time_s, at } => ships.push((time_s, at)),
            Event::Range {
                line,
                time_s,
                rx_khz,
                twtt_s,
            } => ranges.push((line, time_s, rx_khz, twtt_s)),
        }
    }
    if ranges.is_empty() {
        return Err(SurveyError::at(0, "no `RNG:` range replies"));
    }
    ships.sort_by(|a, b| a.0.total_cmp(&b.0));
    ranges.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut surveys: Vec<Survey> = Vec::new();
    for (line, time_s, rx_khz, twtt) in ranges {
        let station = format!("RNG{rx_khz:.2}");
        let idx = match surveys.iter().position(|s| s.station == station) {
            Some(i) => i,
            None => {
                surveys.push(Survey::new(&station));
                surveys.len() - 1
            }
        };
        let s = &mut surveys[idx];
        let Some(twtt_s) = twtt else {
            s.no_reply += 1;
            continue;
        };
        let sent_s = time_s - twtt_s;
        match ship_at(&ships, sent_s) {
            Some(ship) => s.push(Ping {
                line,
                time_s: sent_s,
                ship,
                twtt_s,
                operator_rejected: false,
            })?,
            None => s.no_position += 1,
        }
    }
    Ok(surveys)
}

/// The ship's position at `time_s`, interpolated between the fixes around it when they are at
/// most [`MAX_GPS_GAP_S`] apart (or the nearest fix within 2 s at either end).
fn ship_at(ships: &[(f64, LatLon)], time_s: f64) -> Option<LatLon> {
    let k = ships.partition_point(|(t, _)| *t <= time_s);
    match (k.checked_sub(1).map(|i| ships[i]), ships.get(k).copied()) {
        (Some((t0, p0)), Some((t1, p1))) if t1 - t0 <= MAX_GPS_GAP_S => {
            let f = if t1 > t0 {
                (time_s - t0) / (t1 - t0)
            } else {
                0.0
            };
            let (e, n) = p0.en_of(p1);
            Some(p0.offset_m(f * e, f * n))
        }
        (Some((t0, p0)), None) if time_s - t0 <= 2.0 => Some(p0),
        (None, Some((t1, p1))) if t1 - time_s <= 2.0 => Some(p1),
        _ => None,
    }
}
