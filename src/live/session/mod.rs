//! One stream's tracking: each received line through the parser, the track and the estimator of
//! its beacon, with every rejection counted. Pure (lines in, reports out); the sources and the
//! recording are the callers' business.
//!
//! **Beacons.** Every fix carries its beacon (transponder) id, and each beacon has its own
//! track and estimator, so a second transponder in the water (a CTD rosette's) never enters
//! the lander's fit. The lander is `[live] beacon` (or `--beacon`), or else the first beacon
//! heard; [`Session::cycle_beacon`] follows the next one. Ship sentences go to every track.
//!
//! **Ranges.** A deck box's reply ([`crate::live::sentence::RangeReply`]) becomes a slant range
//! `(t_two_way − t_turn)·c/2`, then a depth `√(r² − h²)` with `h` the horizontal distance
//! between the ship (its last GGA) and the lander's predicted position
//! ([`Estimator::predicted_en`]: the drop point plus the predicted drift). No-replies are
//! counted; a range the track rejects as too deep is a late (multipath) reply.
//!
//! **Operators.** A release command ([`Session::release_at`], the `r` key or an event line of a
//! recording) takes effect when the feed's clock reaches it; [`OperatorEvent::line`] is what
//! the recorder writes, so followers of the recording see the same estimates.

use std::collections::BTreeMap;

use serde::Serialize;

use super::estimate::{Alarm, Estimate, Estimator, Nominal, NominalAscent, Settings, State};
use super::sentence::{self, Fix, FixTime, OperatorEvent, Reject, Sentence};
use super::track::{FilterBounds, Track, TrackedFix, Verdict};
use crate::live::relocate::{self, RelocateSettings, Relocator};
use crate::mission::{Design, Mission};

mod clock;
mod output;
mod range;
mod roles;
pub use clock::{AGREE_S, RECENT, TOUCHDOWN_WAIT_S};
pub use output::{BeaconSummary, FixRecord, Summary};
pub use range::RangeSettings;
pub use roles::{
    ROLE_FIXES, ROLE_INTERCEPT, ROLE_INTERCEPT_MIN_S, ROLE_MIN_DEPTH_M, ROLE_TIME_SCALE,
    ROLE_WINDOW, Role, descends_like,
};

/// Most beacons tracked; fixes of further beacons are counted, not tracked.
pub const MAX_BEACONS: usize = 16;

/// What happened to one fix.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The beacon.
    pub beacon: String,
    /// Its role ([`roles`]): another beacon's report has no predictions and no alarms.
    pub role: Role,
    /// The fix on the track (`None` for a fix sentence the system marked not valid).
    pub fix: Option<TrackedFix>,
    /// Why it was rejected: (word, words with numbers); `None` when accepted or waiting.
    pub rejected: Option<(&'static str, String)>,
    /// Heard before the drop: shown, not used.
    pub before_drop: bool,
    /// The slant range of a deck-box reply, m.
    pub slant_range_m: Option<f64>,
    /// The state after it.
    pub state: State,
    /// The estimate after it.
    pub estimate: Estimate,
    /// The alarms after it (at the fix's time).
    pub alarms: Vec<Alarm>,
    /// UTC time of day of the drop of this beacon's track, s.
    pub drop_utc_s: Option<f64>,
}

impl Report {
    /// The UTC time of day of `t_s` since the drop, s.
    pub fn utc_of(&self, t_s: f64) -> Option<f64> {
        self.drop_utc_s.map(|d| (d + t_s).rem_euclid(86_400.0))
    }
}

/// Counts of everything received.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counts {
    /// Lines received.
    pub lines: u64,
    /// Fix sentences and range replies (accepted, rejected or before the drop).
    pub fixes: u64,
    /// Fixes accepted.
    pub accepted: u64,
    /// Fixes rejected (by the system's own flag or by the track).
    pub rejected: u64,
    /// Fixes before the drop.
    pub waiting: u64,
    /// Ship positions and headings read.
    pub ship_sentences: u64,
    /// Deck-box range replies read (with a reply or not).
    pub ranges: u64,
    /// Operator events read (release, drop).
    pub operator_events: u64,
    /// Lines skipped, by reason (not fixes: garbage, other sentences, bad checksums).
    pub skipped: BTreeMap<&'static str, u64>,
    /// Fixes rejected, by reason.
    pub rejected_by: BTreeMap<&'static str, u64>,
    /// Fixes by beacon.
    pub by_beacon: BTreeMap<String, u64>,
}

/// One beacon's track and estimator.
#[derive(Debug, Clone)]
struct Dive {
    beacon: String,
    track: Track,
    estimator: Estimator,
    /// The deck box's relocation of this release.
    relocator: Relocator,
}

/// The tracking of one stream.
#[derive(Debug, Clone)]
pub struct Session {
    /// A dive of no beacon yet, cloned for each new beacon.
    fresh: Dive,
    dives: Vec<Dive>,
    /// The lander's beacon when named or recognised ([`roles`]).
    lander: Option<String>,
    /// Why it is the lander.
    lander_why: Option<String>,
    /// The followed dive.
    selected: Option<usize>,
    /// The last ship position, heading and CSV header, for tracks of beacons heard later.
    ship_memory: Vec<Sentence>,
    /// A release command's UTC time of day, s, waiting for the feed's clock.
    pending_release_tod_s: Option<f64>,
    /// Why the release command was refused (a mid-water one).
    release_refused: Option<String>,
    /// The recent times of day, voting on the feed's clock.
    clock: clock::FeedClock,
    /// Whether the lander's drop was given to every track.
    drop_shared: bool,
    ranges: RangeSettings,
    counts: Counts,
    mission: Mission,
    design: Design,
    depth_m: f64,
    /// Last UTC time of day seen on a fix, s.
    last_utc_s: Option<f64>,
}

impl Session {
    /// Tracks `design` of `mission` to a seabed at `depth_m`, dropped at `drop_time_of_day_s`
    /// (UTC s since midnight) when known. Fails, in words, when the mission's design does not
    /// land.
    pub fn new(
        mission: &Mission,
        design: &Design,
        depth_m: f64,
        drop_time_of_day_s: Option<f64>,
    ) -> Result<Self, String> {
        let nominal = Nominal::new(mission, design, depth_m)?;
        let ascent = NominalAscent::new(mission, design, depth_m).ok();
        let steady = crate::physics::steady(&crate::physics::Model::new(mission), design, depth_m);
        let v_t = steady
            .terminal_velocity_m_s
            .unwrap_or(nominal.landing_velocity_m_s);
        let mass = crate::physics::lander::total_mass_kg(mission, design);
        let start_acceleration = steady.net_force_n.max(0.0) / mass.max(1.0);
        let mut bounds = FilterBounds::for_lander(v_t, start_acceleration, depth_m);
        if let Some(a) = &ascent {
            // After the release the lander rises at its ascent speed: allow three times it.
            bounds.max_ascent_m_s = bounds.max_ascent_m_s.max(3.0 * a.start_velocity_m_s());
        }
        let settings = Settings::from_mission(mission);
        let ranges = RangeSettings::from_mission(mission, depth_m);
        let mut s = Session {
            fresh: Dive {
                beacon: String::new(),
                track: Track::new(bounds, drop_time_of_day_s),
                estimator: Estimator::with_ascent(nominal, ascent, settings),
                relocator: Relocator::new(RelocateSettings {
                    turn_time_s: ranges.turn_time_s,
                    sound_speed_m_s: ranges.sound_speed_m_s,
                    seabed_m: depth_m,
                }),
            },
            dives: Vec::new(),
            lander: mission.live.beacon.clone(),
            lander_why: None,
            selected: None,
            ship_memory: Vec::new(),
            pending_release_tod_s: None,
            release_refused: None,
            clock: clock::FeedClock::default(),
            drop_shared: false,
            ranges,
            counts: Counts::default(),
            mission: mission.clone(),
            design: *design,
            depth_m,
            last_utc_s: None,
        };
        s.named("[live] beacon in the mission");
        Ok(s)
    }

    /// Follows the beacon `id` as the lander (`--beacon`), overriding `[live] beacon`.
    pub fn set_beacon(&mut self, id: Option<String>) {
        if id.is_some() {
            self.lander = id;
            self.selected = None;
            self.named("--beacon");
        }
    }

    /// Overrides how ranges are made.
    pub fn set_ranges(&mut self, ranges: RangeSettings) {
        self.ranges = ranges;
        for d in self
            .dives
            .iter_mut()
            .chain(std::iter::once(&mut self.fresh))
        {
            d.relocator
                .set_range_settings(ranges.turn_time_s, ranges.sound_speed_m_s);
        }
    }

    /// How ranges are made.
    pub fn ranges(&self) -> &RangeSettings {
        &self.ranges
    }

    /// The release command at UTC time of day `tod_s` (`--release-at`, an event line): it takes
    /// effect when the feed's clock reaches it. False when a release was given already.
    pub fn release_at(&mut self, tod_s: f64) -> bool {
        if self.pending_release_tod_s.is_some() || self.estimator().release_cmd_t_s().is_some() {
            return false;
        }
        self.pending_release_tod_s = Some(tod_s);
        self.apply_release();
        true
    }

    /// The release command now (the `r` key): the event to record, or `None` when no time was
    /// seen yet or a release was given already.
    pub fn release_now(&mut self) -> Option<OperatorEvent> {
        let tod = self.current().track.last_time_of_day_s()?;
        self.release_at(tod).then_some(OperatorEvent::Release(tod))
    }

    /// The followed dive (or the template before any beacon is heard).
    fn current(&self) -> &Dive {
        self.selected.map_or(&self.fresh, |i| &self.dives[i])
    }

    /// The counts so far.
    pub fn counts(&self) -> &Counts {
        &self.counts
    }

    /// The followed beacon's estimator.
    pub fn estimator(&self) -> &Estimator {
        &self.current().estimator
    }

    /// The followed beacon's track.
    pub fn track(&self) -> &Track {
        &self.current().track
    }

    /// The followed beacon, once heard.
    pub fn beacon(&self) -> Option<&str> {
        self.selected.map(|i| self.dives[i].beacon.as_str())
    }

    /// The beacons heard, in the order heard.
    pub fn beacons(&self) -> Vec<&str> {
        self.dives.iter().map(|d| d.beacon.as_str()).collect()
    }

    /// Follows the next beacon heard (the `b` key); its id.
    pub fn cycle_beacon(&mut self) -> Option<&str> {
        if self.dives.is_empty() {
            return None;
        }
        self.selected = Some(self.selected.map_or(0, |i| (i + 1) % self.dives.len()));
        self.beacon()
    }

    /// Last UTC time of day of a fix, s.
    pub fn last_utc_s(&self) -> Option<f64> {
        self.last_utc_s
    }

    /// Marks the drop now (the last time seen) on every track: the event to record, or `None`
    /// if no time was seen or the drop was known.
    pub fn drop_now(&mut self) -> Option<OperatorEvent> {
        if self.current().track.dropped() {
            return None;
        }
        let tod = self
            .current()
            .track
            .last_time_of_day_s()
            .or(self.last_utc_s)?;
        self.drop_at(tod);
        Some(OperatorEvent::Drop(tod))
    }

    /// Sets the drop at UTC time of day `tod_s` on every track that has none.
    fn drop_at(&mut self, tod_s: f64) {
        for d in self
            .dives
            .iter_mut()
            .chain(std::iter::once(&mut self.fresh))
        {
            if d.track.set_drop_time(tod_s) && d.track.dropped() {
                d.estimator.start();
            }
        }
    }

    /// The lander's drop is the dive's: found on its track (its first fix near the surface),
    /// it is given to every track that has none, so every beacon's T+ counts from the same drop.
    fn share_drop(&mut self, i: usize, fix: &TrackedFix) {
        if !self.drop_shared
            && Some(i) == self.selected
            && fix.utc_s.is_some()
            && let Some(tod) = self.dives[i].track.drop_utc_s()
        {
            self.drop_shared = true;
            self.drop_at(tod);
        }
    }

    /// The dive of beacon `id`, made when first heard; `None` past [`MAX_BEACONS`].
    fn dive_index(&mut self, id: &str) -> Option<usize> {
        if let Some(i) = self.dives.iter().position(|d| d.beacon == id) {
            return Some(i);
        }
        if self.dives.len() >= MAX_BEACONS {
            return None;
        }
        let mut d = self.fresh.clone();
        d.beacon = id.to_string();
        for s in &self.ship_memory {
            d.track.feed(s);
        }
        self.dives.push(d);
        let i = self.dives.len() - 1;
        let is_lander = self.lander.as_deref().is_none_or(|l| l == id);
        if self.selected.is_none() && is_lander {
            self.selected = Some(i);
        }
        Some(i)
    }

    /// Takes one received line; returns a report when it was a fix or a range reply.
    pub fn line(&mut self, bytes: &[u8]) -> Option<Report> {
        let r = self.line_unmasked(bytes)?;
        Some(self.by_role(r))
    }

    /// [`Session::line`] before the report is cut to its beacon's role.
    fn line_unmasked(&mut self, bytes: &[u8]) -> Option<Report> {
        self.counts.lines += 1;
        let sentence = match sentence::parse(bytes) {
            Ok(s) => s,
            Err(r) => return self.rejected_sentence(&r),
        };
        let sentence = self.vote(sentence);
        match sentence {
            Sentence::ShipPosition { .. }
            | Sentence::ShipHeading { .. }
            | Sentence::CsvHeader { .. } => {
                if !matches!(sentence, Sentence::CsvHeader { .. }) {
                    self.counts.ship_sentences += 1;
                }
                self.ship(sentence);
                None
            }
            Sentence::Operator(ev) => {
                self.counts.operator_events += 1;
                match ev {
                    OperatorEvent::Release(t) => {
                        self.release_at(t);
                    }
                    OperatorEvent::Drop(t) => self.drop_at(t),
                }
                None
            }
            Sentence::Blank => None,
            Sentence::Range(r) => self.range(r),
            Sentence::Fix(f) => {
                let beacon = f.beacon.clone();
                self.fix(&beacon, &Sentence::Fix(f), None)
            }
        }
    }

    /// Counts a sentence's time of day on the feed's clock; a ship position whose time
    /// disagrees with the majority loses its time ([`clock`]).
    fn vote(&mut self, sentence: Sentence) -> Sentence {
        let tod = match &sentence {
            Sentence::ShipPosition { time_of_day_s, .. } => *time_of_day_s,
            Sentence::Fix(Fix {
                time: FixTime::TimeOfDay(t),
                ..
            }) => Some(*t),
            Sentence::Range(r) => Some(r.time_of_day_s),
            _ => None,
        };
        let Some(tod) = tod else {
            return sentence;
        };
        let agrees = self.clock.agrees(tod);
        self.clock.heard(tod);
        match sentence {
            Sentence::ShipPosition {
                lat_deg, lon_deg, ..
            } if !agrees => Sentence::ShipPosition {
                time_of_day_s: None,
                lat_deg,
                lon_deg,
            },
            s => s,
        }
    }

    /// A ship sentence: to every track (and remembered for beacons heard later).
    fn ship(&mut self, sentence: Sentence) {
        for d in self
            .dives
            .iter_mut()
            .chain(std::iter::once(&mut self.fresh))
        {
            d.track.feed(&sentence);
            let en = d.track.ship_en();
            d.estimator.set_ship(en);
            relocate::hooks::ship(&mut d.relocator, &sentence, &d.track);
        }
        let same = |s: &Sentence| std::mem::discriminant(s) == std::mem::discriminant(&sentence);
        self.ship_memory.retain(|s| !same(s));
        self.ship_memory.push(sentence);
        self.apply_release();
    }

    /// A fix sentence of `beacon` (a range's when `slant_m` is given) through its track and
    /// estimator.
    fn fix(&mut self, beacon: &str, sentence: &Sentence, slant_m: Option<f64>) -> Option<Report> {
        self.counts.fixes += 1;
        *self.counts.by_beacon.entry(beacon.to_string()).or_insert(0) += 1;
        let Some(i) = self.dive_index(beacon) else {
            self.counts.rejected += 1;
            *self
                .counts
                .rejected_by
                .entry("too-many-beacons")
                .or_insert(0) += 1;
            return Some(self.untracked(
                beacon,
                "too-many-beacons",
                format!("more than {MAX_BEACONS} beacons heard: not tracked"),
            ));
        };
        let d = &mut self.dives[i];
        let last_depth = d.estimator.kept().last().map(|p| p.depth_m);
        let fix = d.track.feed(sentence)?;
        if let Some(u) = fix.utc_s {
            self.last_utc_s = Some(u);
        }
        self.share_drop(i, &fix);
        let d = &mut self.dives[i];
        let mut before_drop = false;
        let rejected = match &fix.verdict {
            Verdict::Accepted => {
                self.counts.accepted += 1;
                None
            }
            Verdict::Waiting => {
                self.counts.waiting += 1;
                before_drop = true;
                let when = d.track.drop_utc_s().map_or_else(
                    || "the drop is not known yet".to_string(),
                    |u| format!("the drop is at {}", format_utc(u)),
                );
                Some(("before-drop", format!("heard before the drop ({when})")))
            }
            Verdict::Rejected(r) => {
                let deeper = last_depth.is_some_and(|z| fix.depth_m > z);
                let track_test = matches!(r.word, "depth-jump" | "vertical-speed" | "below-seabed");
                let (word, message) = if slant_m.is_some() && deeper && track_test {
                    (
                        "multipath",
                        format!("a late (multipath) reply: {}", r.message),
                    )
                } else {
                    (r.word, r.message.clone())
                };
                self.counts.rejected += 1;
                *self.counts.rejected_by.entry(word).or_insert(0) += 1;
                Some((word, message))
            }
        };
        // The gap before this fix, for the no-fix alarm at its time.
        let previous = d.estimator.last_fix_s();
        d.estimator.update(&fix);
        if fix.accepted() {
            self.recognise(i);
        }
        if Some(i) == self.selected {
            self.apply_release();
        }
        let d = &self.dives[i];
        let mut alarms = d.estimator.alarms(fix.t_s);
        if let (Some(t), Some(p), true) = (fix.t_s, previous, fix.accepted()) {
            let limit = d.estimator.no_fix_limit_s();
            if t - p > limit && !alarms.iter().any(|a| a.word() == "no-fix") {
                alarms.insert(
                    0,
                    Alarm::NoFix {
                        age_s: t - p,
                        limit_s: limit,
                    },
                );
            }
        }
        Some(Report {
            beacon: beacon.to_string(),
            role: Role::Lander,
            drop_utc_s: d.track.drop_utc_s().filter(|_| fix.utc_s.is_some()),
            fix: Some(fix),
            rejected,
            before_drop,
            slant_range_m: slant_m,
            state: d.estimator.state(),
            estimate: d.estimator.estimate().clone(),
            alarms,
        })
    }

    /// The followed beacon's relocation by the deck box's ranges.
    pub fn relocator(&self) -> &Relocator {
        &self.current().relocator
    }

    /// The report of a fix of a beacon past [`MAX_BEACONS`]: counted and shown, not tracked.
    fn untracked(&self, beacon: &str, word: &'static str, message: String) -> Report {
        Report {
            beacon: beacon.to_string(),
            role: Role::Other,
            fix: None,
            rejected: Some((word, message)),
            before_drop: false,
            slant_range_m: None,
            state: self.fresh.estimator.state(),
            estimate: Estimate::default(),
            alarms: Vec::new(),
            drop_utc_s: None,
        }
    }

    /// A line that is not a fix: a fix sentence the system marked as no fix is counted and
    /// reported under the followed beacon (its own id is not read from it), anything else is
    /// counted as skipped.
    fn rejected_sentence(&mut self, r: &Reject) -> Option<Report> {
        if r.is_fix_sentence() {
            self.counts.fixes += 1;
            self.counts.rejected += 1;
            *self.counts.rejected_by.entry(r.word()).or_insert(0) += 1;
            let shown = match &self.current().beacon {
                b if b.is_empty() => self.lander.clone().unwrap_or_default(),
                b => b.clone(),
            };
            *self.counts.by_beacon.entry(shown.clone()).or_insert(0) += 1;
            let d = self.current();
            return Some(Report {
                beacon: shown,
                role: Role::Lander,
                fix: None,
                rejected: Some((r.word(), r.to_string())),
                before_drop: false,
                slant_range_m: None,
                state: d.estimator.state(),
                estimate: d.estimator.estimate().clone(),
                alarms: d.estimator.alarms(None),
                drop_utc_s: d.track.drop_utc_s(),
            });
        }
        *self.counts.skipped.entry(r.word()).or_insert(0) += 1;
        None
    }
}

/// `HH:MM:SS.ss` of a time of day, s.
pub fn format_utc(tod_s: f64) -> String {
    let t = tod_s.rem_euclid(86_400.0);
    let centi = (t * 100.0).round() as u64;
    let (h, rest) = (centi / 360_000, centi % 360_000);
    let (m, rest) = (rest / 6000, rest % 6000);
    format!("{:02}:{:02}:{:02}.{:02}", h % 24, m, rest / 100, rest % 100)
}

/// Parses `HH:MM:SS` (optionally with a fraction) as UTC seconds since midnight.
pub fn parse_drop_time(s: &str) -> Result<f64, String> {
    let bad = || format!("--drop-time `{s}`: expected HH:MM:SS in UTC (00:00:00 to 23:59:59)");
    let parts: Vec<&str> = s.trim().split(':').collect();
    if parts.len() != 3 || parts.iter().take(2).any(|p| p.len() != 2) {
        return Err(bad());
    }
    let h: u32 = parts[0].parse().map_err(|_| bad())?;
    let m: u32 = parts[1].parse().map_err(|_| bad())?;
    if !parts[2].starts_with(|c: char| c.is_ascii_digit()) || parts[2].len() < 2 {
        return Err(bad());
    }
    let sec: f64 = parts[2].parse().map_err(|_| bad())?;
    if h > 23 || m > 59 || !(0.0..60.0).contains(&sec) {
        return Err(bad());
    }
    Ok(f64::from(h * 3600 + m * 60) + sec)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::sentence::with_checksum;
    use crate::mission::embedded;

    #[test]
    fn utc_formats_and_drop_times_parse() {
        assert_eq!(format_utc(36912.25), "10:15:12.25");
        assert_eq!(format_utc(86_400.0 + 5.0), "00:00:05.00");
        assert_eq!(parse_drop_time("10:15:12"), Ok(36912.0));
        assert_eq!(parse_drop_time("23:59:59.5"), Ok(86399.5));
        for bad in [
            "24:00:00", "10:60:00", "1:00:00", "10:00", "noon", "10:00:-1", "10:00:60",
        ] {
            let e = parse_drop_time(bad).expect_err(bad);
            assert!(e.contains("HH:MM:SS"), "{e}");
        }
    }

    #[test]
    fn lines_are_counted_and_fixes_reported() {
        let m = embedded();
        let mut s = Session::new(&m, &m.design, m.site.depth_m, Some(36_000.0)).expect("lands");
        assert!(s.line(b"garbage").is_none());
        assert!(s.line(&[0xff, 0xfe]).is_none());
        assert!(
            s.line(with_checksum("GPGGA,100000.00,1657.6,N,13450.4,E,1,9,1,0,M,0,M,,").as_bytes())
                .is_none()
        );
        let r = s
            .line(with_checksum("PSIMSSB,100010.00,B1,A,,C,N,M,1.0,2.0,5.0,1.0,N,,").as_bytes())
            .expect("a fix");
        assert!(r.fix.as_ref().is_some_and(TrackedFix::accepted));
        assert_eq!(r.state, State::Descending);
        let v = s
            .line(with_checksum("PSIMSSB,100020.00,B1,V,,C,N,M,1.0,2.0,5.0,1.0,N,,").as_bytes())
            .expect("a rejected fix");
        assert_eq!(v.rejected.as_ref().map(|r| r.0), Some("not-valid"));
        let rec = s.record(&r);
        assert_eq!(rec.utc.as_deref(), Some("10:00:10.00"));
        assert_eq!(rec.t_s, Some(10.0));
        let json = serde_json::to_value(&rec).expect("json");
        for key in [
            "utc",
            "t_s",
            "depth_m",
            "east_m",
            "north_m",
            "accepted",
            "rejected_because",
            "state",
            "eta_s",
            "eta_p5_s",
            "eta_p95_s",
            "drag_scale",
            "landing_east_m",
            "landing_north_m",
            "alarms",
        ] {
            assert!(json.get(key).is_some(), "{key} missing in {json}");
        }
        assert_eq!(json["state"], "descending");
        let c = s.counts();
        assert_eq!((c.lines, c.fixes, c.accepted, c.rejected), (5, 2, 1, 1));
        assert_eq!(c.skipped.get("not-a-sentence"), Some(&1));
        assert_eq!(c.skipped.get("invalid-utf8"), Some(&1));
        assert_eq!(c.ship_sentences, 1);
        let summary = s.summary();
        assert_eq!(summary.counts.lines, 5);
        assert_eq!(summary.drop_utc.as_deref(), Some("10:00:00.00"));
    }
}
