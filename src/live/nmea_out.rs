//! NMEA 0183 sentences for chart plotters (OpenCPN, an ECDIS): the lander, its predicted
//! landing point and its predicted surfacing point as `TLL` targets, and the surfacing point
//! as a `WPL` waypoint whenever it moves. Pure: the live session's reports in, sentences out;
//! the UDP sender beside the feed's sources is the thin shell that sends them.
//!
//! Layouts (NMEA 0183 v4.11; the fields as OpenCPN's decoder reads them):
//!
//! ```text
//! $IITLL,01,1657.7050,N,13450.5410,E,LANDER,005940.00,T,*hh     target number 01–99, lat, lon,
//! $IIWPL,1657.7740,N,13450.6430,E,LANDER UP*hh                  name, UTC, status, reference
//! ```
//!
//! Latitude `ddmm.mmmm`, longitude `dddmm.mmmm` (0.0001' is 0.19 m); status `T` tracking (a
//! fitted prediction, or the fix itself), `Q` acquiring (still the mission's prediction);
//! the reference-target field is empty (none of these is a radar reference). The checksum is
//! the XOR of the bytes between `$` and `*` in two upper-case hex digits. At most one sentence
//! per second per target, by the feed's own clock, so a replay at any speed sends what a live
//! feed would.

use super::estimate::State;
use super::position::{Positions, pair};
use super::session::{Report, Session};
use crate::geo::LatLon;

/// The talker of every sentence: `II`, integrated instrumentation (NMEA 0183 talker list),
/// as the program is neither a radar nor a GPS.
pub const TALKER: &str = "II";
/// The lander's `TLL` target number and name.
pub const LANDER: (u8, &str) = (1, "LANDER");
/// The predicted landing point's target number and name.
pub const LANDING: (u8, &str) = (2, "LANDER LANDING");
/// The predicted surfacing point's target number and name.
pub const SURFACING: (u8, &str) = (3, "LANDER SURFACING");
/// The surfacing point's waypoint name (short: old plotters keep 6 to 10 characters).
pub const WAYPOINT: &str = "LANDER UP";
/// Least time between two sentences of one target, s of the feed's clock.
pub const MIN_INTERVAL_S: f64 = 1.0;
/// How far the surfacing point must move for a new `WPL`, m (ten times the sentence's
/// 0.0001' resolution, well below a prediction's tens of metres of uncertainty).
pub const WPL_MOVE_M: f64 = 2.0;
/// A feed clock that goes back further than this (a new day on a feed without dates, a
/// restarted replay) restarts the rate limits, s.
const CLOCK_RESET_S: f64 = 60.0;

/// A `TLL` target's status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `T`: tracking (a fix, or a prediction fitted to fixes).
    Tracking,
    /// `Q`: acquiring (the mission's prediction, not yet fitted).
    Acquiring,
}

impl Status {
    /// The status letter.
    pub fn letter(self) -> char {
        match self {
            Status::Tracking => 'T',
            Status::Acquiring => 'Q',
        }
    }
}

/// What one report says the plotter should show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Targets {
    /// Time of the report since the drop, s (the rate limit's clock).
    pub t_s: f64,
    /// UTC time of day of the data, s, when the feed gives one.
    pub utc_s: Option<f64>,
    /// The lander, when this report placed it.
    pub lander: Option<LatLon>,
    /// The landing point and how sure.
    pub landing: Option<(LatLon, Status)>,
    /// The surfacing point and how sure.
    pub surface: Option<(LatLon, Status)>,
}

impl Targets {
    /// The targets of `r`, a report of the followed beacon of `s` with a time since the drop;
    /// `None` for other beacons, reports without a time and dives without a geographic origin.
    pub fn of(s: &Session, r: &Report) -> Option<Targets> {
        if s.beacon() != Some(r.beacon.as_str()) {
            return None;
        }
        let fix = r.fix.as_ref()?;
        let t_s = fix.t_s?;
        let origin = s.origin_of(&r.beacon)?;
        let e = &r.estimate;
        let lander_en = pair(fix.east_m, fix.north_m).filter(|_| fix.accepted());
        let p = Positions::new(Some(origin), lander_en, e);
        let landing_status = if e.fitted || s.estimator().touchdown().is_some() {
            Status::Tracking
        } else {
            Status::Acquiring
        };
        let surface_status = if e.ascent_scale.is_some() || r.state == State::Surfaced {
            Status::Tracking
        } else {
            Status::Acquiring
        };
        Some(Targets {
            t_s,
            utc_s: fix.utc_s,
            lander: p.lander(),
            landing: p.landing().map(|l| (l, landing_status)),
            surface: p.surface().map(|l| (l, surface_status)),
        })
    }
}

/// The sentence builder's memory: when each target was last sent and where the waypoint is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NmeaOut {
    /// Feed time of the last sentence of the lander, landing, surfacing target and waypoint.
    last_s: [Option<f64>; 4],
    /// The last waypoint sent.
    waypoint: Option<LatLon>,
}

impl NmeaOut {
    /// A builder that has sent nothing yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether slot `i` may send at `t_s` (and marks it sent when so).
    fn allow(&mut self, i: usize, t_s: f64) -> bool {
        let ok = match self.last_s[i] {
            None => true,
            Some(last) => t_s >= last + MIN_INTERVAL_S || t_s < last - CLOCK_RESET_S,
        };
        if ok {
            self.last_s[i] = Some(t_s);
        }
        ok
    }

    /// The sentences (each ending in CR LF) for `targets`, within the rate limits.
    pub fn sentences(&mut self, targets: &Targets) -> Vec<String> {
        let mut out = Vec::new();
        if !targets.t_s.is_finite() {
            return out;
        }
        if let Some(p) = targets.lander
            && self.allow(0, targets.t_s)
        {
            out.push(tll(LANDER, p, targets.utc_s, Status::Tracking));
        }
        if let Some((p, status)) = targets.landing
            && self.allow(1, targets.t_s)
        {
            out.push(tll(LANDING, p, targets.utc_s, status));
        }
        if let Some((p, status)) = targets.surface {
            if self.allow(2, targets.t_s) {
                out.push(tll(SURFACING, p, targets.utc_s, status));
            }
            let moved = self.waypoint.is_none_or(|w| w.distance_m(p) >= WPL_MOVE_M);
            if moved && self.allow(3, targets.t_s) {
                self.waypoint = Some(p);
                out.push(wpl(p, WAYPOINT));
            }
        }
        out
    }
}

/// The checksum of a sentence's body (the text between `$` and `*`): XOR of its bytes.
pub fn checksum(body: &str) -> u8 {
    body.bytes().fold(0, |c, b| c ^ b)
}

/// `$body*hh` and CR LF.
fn sentence(body: &str) -> String {
    format!("${body}*{:02X}\r\n", checksum(body))
}

/// A latitude as `ddmm.mmmm,H` or a longitude as `dddmm.mmmm,H`, rounded once so that
/// 59.99996' carries into the next degree.
pub fn ddmm(value_deg: f64, longitude: bool) -> String {
    let total = (value_deg.abs() * 600_000.0).round() as u64;
    let (d, m) = (total / 600_000, total % 600_000);
    let h = match (longitude, value_deg < 0.0 && total > 0) {
        (false, false) => 'N',
        (false, true) => 'S',
        (true, false) => 'E',
        (true, true) => 'W',
    };
    let width = if longitude { 3 } else { 2 };
    format!("{d:0width$}{:02}.{:04},{h}", m / 10_000, m % 10_000)
}

/// UTC time of day as `hhmmss.ss`.
pub fn hhmmss(tod_s: f64) -> String {
    let centi = (tod_s.rem_euclid(86_400.0) * 100.0).round() as u64 % 8_640_000;
    let (h, rest) = (centi / 360_000, centi % 360_000);
    let (m, rest) = (rest / 6000, rest % 6000);
    format!("{h:02}{m:02}{:02}.{:02}", rest / 100, rest % 100)
}

/// A `TLL` target sentence: number and name, the position, the UTC of the data (empty when
/// the feed has none), the status and an empty reference-target field.
pub fn tll((number, name): (u8, &str), p: LatLon, utc_s: Option<f64>, status: Status) -> String {
    sentence(&format!(
        "{TALKER}TLL,{number:02},{},{},{name},{},{},",
        ddmm(p.latitude_deg, false),
        ddmm(p.longitude_deg, true),
        utc_s.map_or_else(String::new, hhmmss),
        status.letter()
    ))
}

/// A `WPL` waypoint sentence.
pub fn wpl(p: LatLon, name: &str) -> String {
    sentence(&format!(
        "{TALKER}WPL,{},{},{name}",
        ddmm(p.latitude_deg, false),
        ddmm(p.longitude_deg, true)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(lat: f64, lon: f64) -> LatLon {
        LatLon::new(lat, lon).expect("a position")
    }

    #[test]
    fn sentences_have_the_layout_and_checksum_plotters_read() {
        let s = tll(
            LANDER,
            at(16.96175, 134.84235),
            Some(3580.0),
            Status::Tracking,
        );
        assert_eq!(
            s,
            "$IITLL,01,1657.7050,N,13450.5410,E,LANDER,005940.00,T,*24\r\n"
        );
        // The checksum of a published example (OpenCPN's decoder comments).
        assert_eq!(
            checksum("RATLL,01,5603.370,N,01859.976,E,ALPHA,015200.36,T,"),
            0x75
        );
        let w = wpl(at(-6.29162, -131.91041), WAYPOINT);
        assert_eq!(w, "$IIWPL,0617.4972,S,13154.6246,W,LANDER UP*6A\r\n");
        assert!(w.len() <= 82, "NMEA's longest sentence: {}", w.len());
        // No UTC: the field is empty, the layout the same.
        let q = tll(SURFACING, at(0.0, -0.5), None, Status::Acquiring);
        assert!(
            q.starts_with("$IITLL,03,0000.0000,N,00030.0000,W,LANDER SURFACING,,Q,*"),
            "{q}"
        );
        assert_eq!(q.matches(',').count(), 9);
    }

    #[test]
    fn minutes_round_into_the_next_degree() {
        assert_eq!(ddmm(10.0 + 59.99996 / 60.0, false), "1100.0000,N");
        assert_eq!(ddmm(-179.999_999_9, true), "18000.0000,W");
        assert_eq!(ddmm(-0.0, false), "0000.0000,N");
        assert_eq!(hhmmss(86_399.999), "000000.00");
        assert_eq!(hhmmss(45_296.5), "123456.50");
    }

    #[test]
    fn one_sentence_per_second_per_target_by_the_feeds_clock() {
        let mut out = NmeaOut::new();
        let p = at(16.96, 134.84);
        let mut t = Targets {
            t_s: 100.0,
            utc_s: Some(3600.0),
            lander: Some(p),
            landing: Some((p, Status::Acquiring)),
            surface: Some((p, Status::Acquiring)),
        };
        // Lander, landing, surfacing and the first waypoint.
        assert_eq!(out.sentences(&t).len(), 4);
        t.t_s = 100.5;
        assert!(out.sentences(&t).is_empty());
        t.t_s = 101.0;
        // The surfacing point has not moved: no new waypoint.
        let s = out.sentences(&t);
        assert_eq!(s.len(), 3, "{s:?}");
        assert!(s.iter().all(|s| s.starts_with("$IITLL")));
        // It moves 50 m north: a waypoint, once.
        t.t_s = 102.0;
        t.surface = Some((p.offset_m(0.0, 50.0), Status::Tracking));
        let s = out.sentences(&t);
        assert_eq!(s.iter().filter(|s| s.starts_with("$IIWPL")).count(), 1);
        assert!(
            s.iter()
                .any(|s| s.contains("LANDER SURFACING,010000.00,T,"))
        );
        t.t_s = 103.0;
        assert!(!out.sentences(&t).iter().any(|s| s.starts_with("$IIWPL")));
        // A clock that restarts far back starts the limits again; NaN sends nothing.
        t.t_s = 10.0;
        assert_eq!(out.sentences(&t).len(), 3);
        t.t_s = f64::NAN;
        assert!(out.sentences(&t).is_empty());
    }
}
