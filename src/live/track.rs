//! The track: parsed sentences to fixes in time since the drop and metres east and north of the
//! drop point, each accepted or rejected with its reason.
//!
//! **Time.** Sentences carry a UTC time of day only; the track counts days, so a dive across
//! midnight keeps a time that increases (a time more than 12 h earlier than the last one is the
//! next day). The drop is `--drop-time` (the day is chosen so the drop lies within 12 h of the
//! first sentence), or the first plausible fix within [`SURFACE_M`] of the surface, or
//! [`Track::drop_now`] (a key in the TUI). CSV rows carry their time since the drop.
//!
//! **Place.** Ship-relative fixes (north-up, or heading-up turned by the last `$--HDT`) are
//! added to the ship's last `$--GGA` position; geographic fixes are used as they are; both are
//! then projected east and north of the drop point on a local tangent plane (equirectangular
//! about the drop point, Earth radius [`EARTH_RADIUS_M`]: below a metre of error within 10 km).
//! The drop point is the ship's position at the drop, or, without a ship position, the first
//! accepted fix's. Without any ship position a ship-relative fix is taken relative to the drop
//! point (the ship assumed to stay over it). UTM fixes are taken relative to the first UTM fix.
//!
//! **Outliers** (USBL multipath gives depths and positions far off the track). The mission's
//! model is the prior, the fixes are the evidence: a fix is never rejected for disagreeing with
//! the mission's predicted speed alone. A fix is rejected when (1) it is deeper than the seabed
//! allows or above the surface, (2) the vertical speed from the last accepted fix is beyond what
//! any free-fall lander does ([`FASTEST_VERTICAL_M_S`], or three times the mission's terminal
//! velocity when that is more), allowing six standard deviations of the two fixes' noise,
//! (3) its depth is off a robust (Theil–Sen) line through the last [`WINDOW`] accepted fixes by
//! more than five robust standard deviations plus what the lander's largest acceleration could
//! add over the gap, or (4) the same horizontally. Tests (2)–(4) compare a fix with the other
//! fixes, so a run of fixes that agree with each other wins over the window: after [`RUN_FIXES`]
//! track rejections in a row whose fixes lie on one line within their noise (or after
//! [`REACQUIRE_AFTER`] rejections in a row of any kind), the window restarts from that run, so
//! a filter that locked onto a bad start, or onto one wild fix, recovers.

use std::collections::VecDeque;

use super::sentence::{Fix, FixTime, Position, Sentence};

mod judge;
pub use judge::robust_line;

/// A fix at most this deep starts the dive when no drop time is given, m.
pub const SURFACE_M: f64 = 10.0;
/// Mean Earth radius, m (IUGG, Moritz 2000: R₁ = 6 371 008.8 m).
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;
/// Accepted fixes the robust line is drawn through.
pub const WINDOW: usize = 20;
/// Rejections in a row by the track tests after which the window restarts.
pub const REACQUIRE_AFTER: usize = 10;
/// Track rejections in a row that, lying on one line within their noise, restart the window.
pub const RUN_FIXES: usize = 3;
/// Fastest vertical speed any free-fall lander keeps, m/s: landers descend and rise at
/// 0.3–1.5 m/s; four metres a second is a margin of more than two, whatever the mission's model
/// says (a fix faster than that from the last one is multipath, not a lander).
pub const FASTEST_VERTICAL_M_S: f64 = 4.0;
/// Smallest largest vertical acceleration allowed, m/s² (a lander reaching 1 m/s within 20 s of
/// the drop), whatever the mission's net force says.
pub const MIN_ACCELERATION_M_S2: f64 = 0.05;
/// Seconds in a day.
const DAY_S: f64 = 86_400.0;

/// What the filter allows, from the mission's lander.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterBounds {
    /// Seabed depth, m.
    pub seabed_m: f64,
    /// Fastest plausible descent, m/s.
    pub max_descent_m_s: f64,
    /// Fastest plausible rise during the descent, m/s (USBL noise aside).
    pub max_ascent_m_s: f64,
    /// Largest vertical acceleration, m/s².
    pub max_acceleration_m_s2: f64,
    /// Fastest plausible horizontal speed (the current), m/s.
    pub max_horizontal_m_s: f64,
}

impl FilterBounds {
    /// Bounds for a lander of terminal velocity `terminal_m_s` (the mission's, m/s) and largest
    /// acceleration `start_acceleration_m_s2` (net force over inertia at rest, m/s²) at a
    /// seabed of `seabed_m`. The mission's figures only widen bounds that hold for any lander
    /// (the model may be far from the sea): vertical speeds up to [`FASTEST_VERTICAL_M_S`] (or
    /// three times the terminal velocity, a drag scale down to 1/9 of the mission's), an
    /// acceleration of twice the start's but at least [`MIN_ACCELERATION_M_S2`]; currents
    /// faster than 3 m/s are unheard of in the deep ocean.
    pub fn for_lander(terminal_m_s: f64, start_acceleration_m_s2: f64, seabed_m: f64) -> Self {
        FilterBounds {
            seabed_m,
            max_descent_m_s: (3.0 * terminal_m_s).max(FASTEST_VERTICAL_M_S),
            max_ascent_m_s: (0.5 * terminal_m_s).max(FASTEST_VERTICAL_M_S),
            max_acceleration_m_s2: (2.0 * start_acceleration_m_s2).max(MIN_ACCELERATION_M_S2),
            max_horizontal_m_s: 3.0,
        }
    }
}

/// The noise floor assumed for a USBL depth or position at `depth_m`, m (1 σ): 2 m plus
/// 0.5 % of the depth (USBL systems quote 0.2–1 % of the slant range).
pub fn noise_floor_m(depth_m: f64) -> f64 {
    2.0 + 0.005 * depth_m.abs()
}

/// Why a fix was rejected by the track.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    /// One word for counting.
    pub word: &'static str,
    /// The reason in words, with the numbers.
    pub message: String,
}

/// The track's verdict on one fix.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Before the drop: shown, not used.
    Waiting,
    /// Used.
    Accepted,
    /// Not used, and why.
    Rejected(Rejection),
}

/// One fix on the track.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedFix {
    /// UTC time of day, s, when the sentence gives one.
    pub utc_s: Option<f64>,
    /// Time since the drop, s (`None` before a drop is known).
    pub t_s: Option<f64>,
    /// Depth, m.
    pub depth_m: f64,
    /// East of the drop point, m (`None` without a horizontal position).
    pub east_m: Option<f64>,
    /// North of the drop point, m.
    pub north_m: Option<f64>,
    /// Accuracy the system gives, m.
    pub accuracy_m: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

impl TrackedFix {
    /// Whether the fix was accepted.
    pub fn accepted(&self) -> bool {
        self.verdict == Verdict::Accepted
    }
}

/// An accepted fix kept in the window.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    t_s: f64,
    depth_m: f64,
    en: Option<(f64, f64)>,
}

/// The track's state.
#[derive(Debug, Clone)]
pub struct Track {
    bounds: FilterBounds,
    /// `--drop-time`, UTC s of day.
    drop_time_of_day_s: Option<f64>,
    /// Drop time on the track's clock (days counted), s.
    drop_s: Option<f64>,
    /// Last time of day seen and the day count.
    last_tod_s: Option<f64>,
    day: i64,
    ship: Option<(f64, f64)>,
    heading_deg: Option<f64>,
    origin: Option<(f64, f64)>,
    utm_origin: Option<(f64, f64)>,
    csv_seconds_per_unit: f64,
    window: VecDeque<Point>,
    rejected_in_a_row: usize,
    /// The last track rejections in a row (at most [`RUN_FIXES`]).
    run: VecDeque<Point>,
}

impl Track {
    /// A track with `bounds` and, if known, the drop's UTC time of day in seconds.
    pub fn new(bounds: FilterBounds, drop_time_of_day_s: Option<f64>) -> Self {
        Track {
            bounds,
            drop_time_of_day_s,
            drop_s: None,
            last_tod_s: None,
            day: 0,
            ship: None,
            heading_deg: None,
            origin: None,
            utm_origin: None,
            csv_seconds_per_unit: 1.0,
            window: VecDeque::with_capacity(WINDOW + 1),
            rejected_in_a_row: 0,
            run: VecDeque::with_capacity(RUN_FIXES + 1),
        }
    }

    /// The filter's bounds.
    pub fn bounds(&self) -> &FilterBounds {
        &self.bounds
    }

    /// Whether the drop time is known.
    pub fn dropped(&self) -> bool {
        self.drop_s.is_some()
    }

    /// The drop's UTC time of day, s, when known and the feed has UTC times.
    pub fn drop_utc_s(&self) -> Option<f64> {
        self.drop_s.map(|d| d.rem_euclid(DAY_S))
    }

    /// Marks the drop at the last time seen (a key in the TUI); false if no time was seen yet.
    pub fn drop_now(&mut self) -> bool {
        match self.last_tod_s {
            Some(tod) if self.drop_s.is_none() => {
                self.drop_s = Some(self.day as f64 * DAY_S + tod);
                self.origin = self.origin.or(self.ship);
                true
            }
            _ => false,
        }
    }

    /// Sets the drop's UTC time of day (an operator's event in a recording); false when the
    /// drop is known already.
    pub fn set_drop_time(&mut self, tod_s: f64) -> bool {
        if self.drop_s.is_some() {
            return false;
        }
        match self.last_tod_s {
            None => self.drop_time_of_day_s = Some(tod_s),
            Some(_) => {
                let c = self.preview_clock(tod_s);
                self.drop_s = Some(c);
                self.origin = self.origin.or(self.ship);
            }
        }
        true
    }

    /// The track clock of a time of day without moving the clock (the day nearest the last
    /// time seen).
    fn preview_clock(&self, tod: f64) -> f64 {
        let base = self.day as f64 * DAY_S;
        match self.last_tod_s {
            Some(last) if tod < last - DAY_S / 2.0 => base + DAY_S + tod,
            Some(last) if tod > last + DAY_S / 2.0 => base - DAY_S + tod,
            _ => base + tod,
        }
    }

    /// Time since the drop of a UTC time of day, s, when the drop is known.
    pub fn since_drop_s(&self, tod_s: f64) -> Option<f64> {
        self.drop_s.map(|d| self.preview_clock(tod_s) - d)
    }

    /// Time since the drop of the last time seen, s.
    pub fn now_s(&self) -> Option<f64> {
        self.last_tod_s.and_then(|t| self.since_drop_s(t))
    }

    /// The last UTC time of day seen, s.
    pub fn last_time_of_day_s(&self) -> Option<f64> {
        self.last_tod_s
    }

    /// The geographic origin of the track's east and north (the ship's GPS at the drop, or
    /// the first geographic fix), degrees; `None` when not known or when the fixes come in UTM
    /// (their east and north are then relative to the first UTM fix, not to this point).
    pub fn origin(&self) -> Option<crate::geo::LatLon> {
        if self.utm_origin.is_some() {
            return None;
        }
        let (lat, lon) = self.origin?;
        crate::geo::LatLon::new(lat, lon).ok()
    }

    /// The ship's last position east and north of the drop point, m, once both are known.
    pub fn ship_en(&self) -> Option<(f64, f64)> {
        let (lat0, lon0) = self.origin?;
        let (lat, lon) = self.ship?;
        let dlon = (lon - lon0 + 540.0).rem_euclid(360.0) - 180.0;
        Some((
            EARTH_RADIUS_M * dlon.to_radians() * lat0.to_radians().cos(),
            EARTH_RADIUS_M * (lat - lat0).to_radians(),
        ))
    }

    /// The track clock (days counted) of a UTC time of day, s; advances the day at midnight.
    fn clock(&mut self, tod: f64) -> f64 {
        match self.last_tod_s {
            None => {
                if let Some(d) = self.drop_time_of_day_s {
                    let offset = if d - tod > DAY_S / 2.0 {
                        -DAY_S
                    } else if tod - d > DAY_S / 2.0 {
                        DAY_S
                    } else {
                        0.0
                    };
                    self.drop_s = Some(d + offset);
                }
            }
            Some(last) => {
                if tod < last - DAY_S / 2.0 {
                    self.day += 1;
                } else if tod > last + DAY_S / 2.0 {
                    // A late sentence from before midnight: count it on the previous day.
                    self.last_tod_s = Some(last);
                    return (self.day - 1) as f64 * DAY_S + tod;
                }
            }
        }
        self.last_tod_s = Some(tod);
        self.day as f64 * DAY_S + tod
    }

    /// Feeds one parsed sentence; returns the fix on the track when it was a fix.
    pub fn feed(&mut self, sentence: &Sentence) -> Option<TrackedFix> {
        match sentence {
            Sentence::ShipPosition {
                time_of_day_s,
                lat_deg,
                lon_deg,
            } => {
                if let Some(t) = time_of_day_s {
                    self.clock(*t);
                }
                self.ship = Some((*lat_deg, *lon_deg));
                if self.drop_s.is_some() && self.origin.is_none() && self.window.is_empty() {
                    self.origin = self.ship;
                }
                None
            }
            Sentence::ShipHeading { heading_deg } => {
                self.heading_deg = Some(*heading_deg);
                None
            }
            Sentence::CsvHeader { seconds_per_unit } => {
                self.csv_seconds_per_unit = *seconds_per_unit;
                None
            }
            Sentence::Blank | Sentence::Range(_) | Sentence::Operator(_) => None,
            Sentence::Fix(fix) => Some(self.fix(fix)),
        }
    }

    /// Local east and north of the drop point of a geographic position, m; sets the drop point
    /// from it when none is known.
    fn local(&mut self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (lat0, lon0) = *self.origin.get_or_insert((lat_deg, lon_deg));
        let dlon = (lon_deg - lon0 + 540.0).rem_euclid(360.0) - 180.0;
        let east = EARTH_RADIUS_M * dlon.to_radians() * lat0.to_radians().cos();
        let north = EARTH_RADIUS_M * (lat_deg - lat0).to_radians();
        (east, north)
    }

    /// Geographic position `east_m`, `north_m` from a ship position.
    fn offset_from(lat_deg: f64, lon_deg: f64, east_m: f64, north_m: f64) -> (f64, f64) {
        let lat = lat_deg + (north_m / EARTH_RADIUS_M).to_degrees();
        let lon = lon_deg + (east_m / (EARTH_RADIUS_M * lat_deg.to_radians().cos())).to_degrees();
        (lat, lon)
    }

    /// East and north of the drop point of a fix, or why it cannot be placed.
    fn place(&mut self, position: &Position) -> Result<Option<(f64, f64)>, Rejection> {
        let relative = |me: &mut Self, east_m: f64, north_m: f64| match me.ship {
            Some((lat, lon)) => {
                let (la, lo) = Self::offset_from(lat, lon, east_m, north_m);
                Some(me.local(la, lo))
            }
            None => Some((east_m, north_m)),
        };
        Ok(match *position {
            Position::None => None,
            Position::NorthUp { east_m, north_m } => relative(self, east_m, north_m),
            Position::HeadingUp {
                starboard_m,
                forward_m,
            } => {
                let Some(h) = self.heading_deg else {
                    return Err(Rejection {
                        word: "no-heading",
                        message: "a heading-up fix before any $--HDT heading".into(),
                    });
                };
                let (s, c) = h.to_radians().sin_cos();
                let east = starboard_m * c + forward_m * s;
                let north = -starboard_m * s + forward_m * c;
                relative(self, east, north)
            }
            Position::Geographic { lat_deg, lon_deg } => Some(self.local(lat_deg, lon_deg)),
            Position::Utm {
                easting_m,
                northing_m,
            } => {
                let (e0, n0) = *self.utm_origin.get_or_insert((easting_m, northing_m));
                Some((easting_m - e0, northing_m - n0))
            }
        })
    }

    /// A fix on the track: its time since the drop, its place and the verdict.
    fn fix(&mut self, fix: &Fix) -> TrackedFix {
        let (utc_s, clock_s) = match fix.time {
            FixTime::TimeOfDay(tod) => (Some(tod), Some(self.clock(tod))),
            FixTime::SinceDrop(t) => {
                self.drop_s.get_or_insert(0.0);
                (None, Some(t * self.csv_seconds_per_unit))
            }
        };
        let mut out = TrackedFix {
            utc_s,
            t_s: None,
            depth_m: fix.depth_m,
            east_m: None,
            north_m: None,
            accuracy_m: fix.accuracy_m,
            verdict: Verdict::Waiting,
        };
        let reject = |mut out: TrackedFix, r: Rejection| {
            out.verdict = Verdict::Rejected(r);
            out
        };
        // Before a drop is known, a fix near the surface starts the dive.
        if self.drop_s.is_none() {
            if fix.depth_m <= SURFACE_M
                && fix.depth_m >= -SURFACE_M
                && self.drop_time_of_day_s.is_none()
                && let Some(c) = clock_s
            {
                self.drop_s = Some(c);
                self.origin = self.origin.or(self.ship);
            } else {
                return out;
            }
        }
        let (Some(c), Some(drop)) = (clock_s, self.drop_s) else {
            return out;
        };
        let t_s = if utc_s.is_some() { c - drop } else { c };
        out.t_s = Some(t_s);
        if t_s < 0.0 {
            return out;
        }
        let en = match self.place(&fix.position) {
            Ok(en) => en,
            Err(r) => return reject(out, r),
        };
        out.east_m = en.map(|p| p.0);
        out.north_m = en.map(|p| p.1);
        let point = Point {
            t_s,
            depth_m: fix.depth_m,
            en,
        };
        match self.judge(t_s, fix.depth_m, en, fix.accuracy_m) {
            Ok(()) => {
                out.verdict = Verdict::Accepted;
                self.rejected_in_a_row = 0;
                self.run.clear();
                self.push(point);
                out
            }
            Err((r, track_test)) => {
                if track_test {
                    self.rejected_in_a_row += 1;
                    if self.run.len() == RUN_FIXES {
                        self.run.pop_front();
                    }
                    self.run.push_back(point);
                    if self.run_agrees() || self.rejected_in_a_row >= REACQUIRE_AFTER {
                        // The window no longer describes the lander: start again from the run.
                        self.window.clear();
                        self.window.extend(self.run.drain(..));
                        self.rejected_in_a_row = 0;
                        out.verdict = Verdict::Accepted;
                        return out;
                    }
                }
                reject(out, r)
            }
        }
    }

    /// Adds an accepted fix to the window (the oldest leaves past [`WINDOW`]).
    fn push(&mut self, p: Point) {
        if self.window.len() == WINDOW {
            self.window.pop_front();
        }
        self.window.push_back(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::sentence::{FixKind, parse};

    fn bounds() -> FilterBounds {
        FilterBounds::for_lander(0.77, 0.08, 5133.0)
    }

    fn at(tod: f64, depth: f64, east: f64, north: f64) -> Sentence {
        Sentence::Fix(Fix {
            kind: FixKind::Psimssb,
            beacon: "B1".into(),
            time: FixTime::TimeOfDay(tod),
            position: Position::NorthUp {
                east_m: east,
                north_m: north,
            },
            depth_m: depth,
            accuracy_m: None,
        })
    }

    #[test]
    fn drop_from_the_first_fix_near_the_surface() {
        let mut t = Track::new(bounds(), None);
        let deep = t.feed(&at(100.0, 500.0, 0.0, 0.0)).expect("a fix");
        assert_eq!(deep.verdict, Verdict::Waiting);
        assert_eq!(deep.t_s, None);
        let drop = t.feed(&at(110.0, 3.0, 0.0, 0.0)).expect("a fix");
        assert!(drop.accepted());
        assert_eq!(drop.t_s, Some(0.0));
        let next = t.feed(&at(120.0, 10.0, 0.0, 0.0)).expect("a fix");
        assert_eq!(next.t_s, Some(10.0));
        assert!(next.accepted());
    }

    #[test]
    fn drop_time_across_midnight() {
        // Dropped at 23:59:00; fixes run past midnight.
        let mut t = Track::new(bounds(), Some(86_340.0));
        let a = t.feed(&at(86_350.0, 5.0, 0.0, 0.0)).expect("fix");
        assert_eq!(a.t_s, Some(10.0));
        let b = t.feed(&at(20.0, 40.0, 0.0, 0.0)).expect("fix");
        assert_eq!(b.t_s, Some(80.0));
        assert!(b.accepted(), "{b:?}");
        // The feed starts after midnight, the drop was before it.
        let mut t = Track::new(bounds(), Some(86_340.0));
        let c = t.feed(&at(60.0, 60.0, 0.0, 0.0)).expect("fix");
        assert_eq!(c.t_s, Some(120.0));
        // A fix before the drop waits.
        let mut t = Track::new(bounds(), Some(1000.0));
        let w = t.feed(&at(990.0, 0.0, 0.0, 0.0)).expect("fix");
        assert_eq!(w.verdict, Verdict::Waiting);
        assert_eq!(w.t_s, Some(-10.0));
    }

    #[test]
    fn heading_up_needs_a_heading_and_turns_with_it() {
        let mut t = Track::new(bounds(), Some(0.0));
        let f = Sentence::Fix(Fix {
            kind: FixKind::Psimssb,
            beacon: "B1".into(),
            time: FixTime::TimeOfDay(10.0),
            position: Position::HeadingUp {
                starboard_m: 10.0,
                forward_m: 20.0,
            },
            depth_m: 5.0,
            accuracy_m: None,
        });
        let r = t.feed(&f).expect("fix");
        assert!(matches!(&r.verdict, Verdict::Rejected(r) if r.word == "no-heading"));
        t.feed(&Sentence::ShipHeading { heading_deg: 90.0 });
        let r = t.feed(&f).expect("fix");
        // Heading east: forward is east, starboard is south.
        assert!((r.east_m.expect("east") - 20.0).abs() < 1e-9);
        assert!((r.north_m.expect("north") + 10.0).abs() < 1e-9);
    }

    #[test]
    fn ship_position_moves_relative_fixes() {
        let mut t = Track::new(bounds(), Some(0.0));
        let gga = |tod: f64, lat: f64| Sentence::ShipPosition {
            time_of_day_s: Some(tod),
            lat_deg: lat,
            lon_deg: 134.84,
        };
        t.feed(&gga(1.0, 16.96));
        let a = t.feed(&at(2.0, 2.0, 0.0, 0.0)).expect("fix");
        assert!(a.north_m.expect("n").abs() < 1e-6);
        // The ship steams 100 m north; the lander is 100 m south of it: still over the drop.
        t.feed(&gga(60.0, 16.96 + (100.0 / EARTH_RADIUS_M).to_degrees()));
        let b = t.feed(&at(61.0, 40.0, 0.0, -100.0)).expect("fix");
        assert!(b.north_m.expect("n").abs() < 1e-3, "{b:?}");
        assert!(b.accepted(), "{b:?}");
    }

    #[test]
    fn outliers_are_rejected_with_reasons() {
        let mut t = Track::new(bounds(), Some(0.0));
        for i in 0..30 {
            let s = f64::from(i);
            let r = t.feed(&at(s, 0.75 * s, 0.1 * s, 0.0)).expect("fix");
            assert!(r.accepted(), "{i}: {r:?}");
        }
        let jump = t.feed(&at(30.0, 322.5, 3.0, 0.0)).expect("fix");
        let Verdict::Rejected(r) = &jump.verdict else {
            panic!("{jump:?}")
        };
        assert_eq!(r.word, "vertical-speed", "{}", r.message);
        let mild = t.feed(&at(30.5, 22.875 + 16.0, 3.05, 0.0)).expect("fix");
        let Verdict::Rejected(r) = &mild.verdict else {
            panic!("{mild:?}")
        };
        assert_eq!(r.word, "depth-jump", "{}", r.message);
        let side = t.feed(&at(31.0, 23.25, 3.1, 400.0)).expect("fix");
        let Verdict::Rejected(r) = &side.verdict else {
            panic!("{side:?}")
        };
        assert!(r.word.starts_with("horizontal"), "{}", r.message);
        let deep = t.feed(&at(32.0, 9000.0, 3.2, 0.0)).expect("fix");
        assert!(matches!(&deep.verdict, Verdict::Rejected(r) if r.word == "below-seabed"));
        let old = t.feed(&at(10.0, 7.5, 1.0, 0.0)).expect("fix");
        assert!(matches!(&old.verdict, Verdict::Rejected(r) if r.word == "out-of-order"));
        let good = t.feed(&at(33.0, 24.75, 3.3, 0.0)).expect("fix");
        assert!(good.accepted(), "{good:?}");
    }

    #[test]
    fn a_bad_start_is_recovered() {
        let mut t = Track::new(bounds(), Some(0.0));
        // Four fixes of a wrong track (a multipath ghost), then the real one.
        for i in 0..5 {
            t.feed(&at(f64::from(i), 1.0, 0.0, 0.0));
        }
        let mut accepted = 0;
        for i in 5..40 {
            let s = f64::from(i) * 5.0;
            if t.feed(&at(s, 0.7 * s + 300.0, 0.0, 0.0))
                .expect("fix")
                .accepted()
            {
                accepted += 1;
            }
        }
        assert!(accepted >= 20, "{accepted}");
    }

    #[test]
    fn fixes_that_agree_are_accepted_however_far_the_model_is() {
        // The mission says 0.25 m/s; the lander falls at 0.85 m/s, a fix every two minutes.
        let mut t = Track::new(FilterBounds::for_lander(0.25, 0.005, 5133.0), Some(0.0));
        for i in 0..40 {
            let s = 120.0 * f64::from(i);
            let r = t.feed(&at(s, 0.85 * s, 0.0, 0.0)).expect("fix");
            assert!(r.accepted(), "{i}: {r:?}");
        }
        // A lander that speeds up by half after a sparse stretch: the window first rejects
        // the new speed, then the run of fixes that agree with each other wins.
        let mut t = Track::new(bounds(), Some(0.0));
        let mut rejected = 0;
        for i in 0..30 {
            let s = 30.0 * f64::from(i);
            let z = if i < 20 {
                0.6 * s
            } else {
                360.0 + 1.6 * (s - 600.0)
            };
            let r = t.feed(&at(s, z, 0.0, 0.0)).expect("fix");
            rejected += usize::from(!r.accepted());
        }
        assert!(rejected < RUN_FIXES, "{rejected}");
    }

    #[test]
    fn csv_rows_use_the_header_unit() {
        let mut t = Track::new(bounds(), None);
        for line in ["time_min,depth_m", "0,0", "2,88"] {
            let s = parse(line.as_bytes()).expect("parses");
            if let Some(f) = t.feed(&s) {
                assert!(f.accepted(), "{f:?}");
                if f.depth_m == 88.0 {
                    assert_eq!(f.t_s, Some(120.0));
                }
            }
        }
    }

    #[test]
    fn theil_sen_ignores_one_wild_point() {
        let ts: Vec<f64> = (0..10).map(f64::from).collect();
        let mut ys: Vec<f64> = ts.iter().map(|t| 2.0 * t + 1.0).collect();
        ys[4] = 500.0;
        let (y, spread) = robust_line(&ts, &ys, 20.0);
        assert!((y - 41.0).abs() < 1e-9, "{y}");
        assert!(spread < 1e-9);
    }
}
