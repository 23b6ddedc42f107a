//! The lander found on the seabed from the deck box's ranges while the ship moves: every reply
//! (its two-way travel time and the ship's GGA position at the interrogation) is kept, and the
//! replies since the lander stopped are fitted by the one relocation solver of `lander locate`
//! ([`crate::ranging::solve::locate`]: east, north, depth and the mean sound speed, the TAT
//! fixed, bad replies removed, covariance bounds) at every reply. Pure: no I/O.
//!
//! **Which replies.** Only replies of a lander at rest fit one point. The replies are kept from
//! a start that moves forward: when the fit of the replies since the start does not hold (an
//! RMS over [`HOLD_RMS_MS`], or more than half of them removed), the oldest quarter is
//! dropped (a descent's replies, shorter than those at rest, leave first). The fit holds the
//! lander **located** once at least [`MIN_LOCATE_REPLIES`] replies over [`MIN_SPAN_S`] fit with
//! a 95 % semi-major axis under [`LOCATED_ELLIPSE_M`], a depth within [`SEABED_TOLERANCE`]
//! of the seabed's and none of the solver's warnings (a ship on a straight line, on one side,
//! too few replies for sound bounds): ranges that hold at the seabed depth are a lander on the seabed, whether
//! the descent was seen or not (a survey run after the landing, a view started late, a
//! restart mid-dive). Once located, a reply that does not fit (more than [`LEFT_RESIDUAL_MS`]
//! off) [`LEFT_IN_A_ROW`] times in a row is the lander leaving: the position is kept as the
//! landing point and no longer refined.
//!
//! **Frames.** The fit works in its own east/north frame ([`crate::geo`]) round the first ship
//! position; positions for the track (east and north of its drop point) go through the last
//! ship position known in both frames.

use crate::geo::LatLon;
use crate::ranging::solve::{self, Ellipse, Settings};
use crate::ranging::{Ping, Survey};

pub mod hooks;
pub mod synth;

/// Fewest replies that can locate the lander (four unknowns, and enough left after removals
/// to judge the fit).
pub const MIN_LOCATE_REPLIES: usize = 8;
/// Shortest time the replies that locate it must span, s (the ship must have moved).
pub const MIN_SPAN_S: f64 = 180.0;
/// Largest 95 % semi-major axis of a located lander, m.
pub const LOCATED_ELLIPSE_M: f64 = 100.0;
/// The fitted depth is the seabed's within this fraction of it (a mission's charted depth is
/// good to a few per cent; OBSrange's EC03 sits 1.8 % above its drop-point sounding).
pub const SEABED_TOLERANCE: f64 = 0.05;
/// The replies hold one point when their RMS residual is under this, ms (a deck box's timing
/// is good to about 1–2 ms; OBSrange's real surveys give 1.5 ms).
pub const HOLD_RMS_MS: f64 = 5.0;
/// A reply this far from the located fit, ms, does not belong to it (20 ms: 15 m of range).
pub const LEFT_RESIDUAL_MS: f64 = 20.0;
/// Replies in a row that do not fit before the lander counts as gone from the seabed.
pub const LEFT_IN_A_ROW: usize = 3;
/// Most replies fitted (the latest are kept): a fit stays well under a millisecond.
pub const MAX_REPLIES: usize = 300;
/// Longest time a ship position is carried to an interrogation, s (the GGA's gap allowed).
pub const MAX_SHIP_AGE_S: f64 = 30.0;
/// Ship positions kept, s back from the last (a travel time is at most 30 s).
pub const SHIP_HISTORY_S: f64 = 120.0;
/// Most ship positions kept.
pub const MAX_SHIP_FIXES: usize = 512;

/// How replies are turned into ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelocateSettings {
    /// The release's turn-around time, s.
    pub turn_time_s: f64,
    /// Starting (and prior) sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// The seabed's depth (the mission's or `--depth`), m.
    pub seabed_m: f64,
}

/// The lander located by its ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    /// Where it is on the seabed.
    pub position: LatLon,
    /// Its depth below the transducer, m.
    pub depth_m: f64,
    /// The fitted mean sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// RMS residual, ms.
    pub rms_ms: f64,
    /// Replies used.
    pub replies_used: usize,
    /// 95 % horizontal ellipse (the fit's covariance).
    pub ellipse95: Ellipse,
    /// 95 % half-width of the depth, m.
    pub depth95_m: f64,
    /// UTC time of day of the first reply fitted (the lander at rest since), s.
    pub since_tod_s: f64,
    /// Whether the lander has left this point (replies stopped fitting).
    pub left: bool,
}

/// A ship position: when (UTC time of day, s, unwrapped) and where.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ShipFix {
    t_s: f64,
    at: LatLon,
}

/// The relocation of one release.
#[derive(Debug, Clone)]
pub struct Relocator {
    settings: RelocateSettings,
    /// The ship's positions of the last [`SHIP_HISTORY_S`], in time order.
    ship: std::collections::VecDeque<ShipFix>,
    /// The last ship position and where the track has it (east, north of its drop point, m).
    ship_in_track: Option<(LatLon, (f64, f64))>,
    /// Replies (interrogation time, ship position, TWTT s) since the start.
    replies: Vec<Ping>,
    located: Option<Located>,
    misfits_in_a_row: usize,
    /// Time-of-day unwrapping across midnight.
    day_s: f64,
    last_tod_s: Option<f64>,
    /// UTC time of day of the last reply, s, and the no-replies since.
    last_reply_tod_s: Option<f64>,
    silent: usize,
}

impl Relocator {
    /// A relocator with `settings` and no replies.
    pub fn new(settings: RelocateSettings) -> Self {
        Relocator {
            settings,
            ship: std::collections::VecDeque::new(),
            ship_in_track: None,
            replies: Vec::new(),
            located: None,
            misfits_in_a_row: 0,
            day_s: 0.0,
            last_tod_s: None,
            last_reply_tod_s: None,
            silent: 0,
        }
    }

    /// A reply came at UTC time of day `tod_s`.
    pub fn replied(&mut self, tod_s: f64) {
        self.last_reply_tod_s = Some(tod_s);
        self.silent = 0;
    }

    /// An interrogation went unanswered.
    pub fn heard_nothing(&mut self) {
        self.silent += 1;
    }

    /// No-replies since the last reply.
    pub fn silent(&self) -> usize {
        self.silent
    }

    /// UTC time of day of the last reply, s.
    pub fn last_reply_tod_s(&self) -> Option<f64> {
        self.last_reply_tod_s
    }

    /// Changes how ranges are made (keeps the replies).
    pub fn set_range_settings(&mut self, turn_time_s: f64, sound_speed_m_s: f64) {
        self.settings.turn_time_s = turn_time_s;
        self.settings.sound_speed_m_s = sound_speed_m_s;
    }

    /// The lander, once located.
    pub fn located(&self) -> Option<&Located> {
        self.located.as_ref()
    }

    /// The time of day unwrapped across midnight, s.
    fn unwrap(&mut self, tod_s: f64) -> f64 {
        if let Some(last) = self.last_tod_s {
            if tod_s < last - 43_200.0 {
                self.day_s += 86_400.0;
            } else if tod_s > last + 43_200.0 {
                return self.day_s - 86_400.0 + tod_s;
            }
        }
        self.last_tod_s = Some(tod_s);
        self.day_s + tod_s
    }

    /// The ship's GGA position at UTC time of day `tod_s` (when the fix has one), and where the
    /// track puts the ship (east and north of its drop point, m) when it knows.
    pub fn ship(
        &mut self,
        tod_s: Option<f64>,
        lat_deg: f64,
        lon_deg: f64,
        track_en: Option<(f64, f64)>,
    ) {
        let Ok(at) = LatLon::new(lat_deg, lon_deg) else {
            return;
        };
        if let Some(en) = track_en {
            self.ship_in_track = Some((at, en));
        }
        let last = self.ship.back().copied();
        let t_s = match tod_s {
            Some(t) => self.unwrap(t),
            None => last.map_or(0.0, |s| s.t_s),
        };
        if last.is_some_and(|s| t_s <= s.t_s) {
            // A fix without a later time replaces the last one.
            self.ship.pop_back();
        }
        self.ship.push_back(ShipFix { t_s, at });
        while self
            .ship
            .front()
            .is_some_and(|f| t_s - f.t_s > SHIP_HISTORY_S)
            || self.ship.len() > MAX_SHIP_FIXES
        {
            self.ship.pop_front();
        }
    }

    /// The ship's position at `t_s` (unwrapped): interpolated between the fixes around it, or
    /// the nearest fix within [`MAX_SHIP_AGE_S`].
    fn ship_at(&self, t_s: f64) -> Option<LatLon> {
        let i = self.ship.partition_point(|f| f.t_s < t_s);
        let after = self.ship.get(i).copied();
        let before = i.checked_sub(1).and_then(|j| self.ship.get(j)).copied();
        match (before, after) {
            (Some(a), Some(b)) if b.t_s - a.t_s <= 2.0 * MAX_SHIP_AGE_S && b.t_s > a.t_s => {
                let (e, n) = a.at.en_of(b.at);
                let k = (t_s - a.t_s) / (b.t_s - a.t_s);
                Some(a.at.offset_m(e * k, n * k))
            }
            (_, Some(f)) | (Some(f), None) if (t_s - f.t_s).abs() <= MAX_SHIP_AGE_S => Some(f.at),
            _ => None,
        }
    }

    /// A reply of two-way travel time `twtt_s` logged at UTC time of day `tod_s`. Refits; true
    /// when the lander is located after it.
    pub fn reply(&mut self, tod_s: f64, twtt_s: f64) -> bool {
        if !(twtt_s.is_finite() && twtt_s > 0.0 && tod_s.is_finite()) {
            return self.located.is_some();
        }
        let t_reply = self.unwrap(tod_s);
        let t_sent = t_reply - twtt_s;
        let Some(ship) = self.ship_at(t_sent) else {
            return self.located.is_some();
        };
        let ping = Ping {
            line: 0,
            time_s: t_sent,
            ship,
            twtt_s,
            operator_rejected: false,
        };
        if let Some(l) = self.located.as_mut()
            && !l.left
        {
            let r_ms = residual_ms(l, &ping, &self.settings);
            if r_ms.abs() > LEFT_RESIDUAL_MS {
                self.misfits_in_a_row += 1;
                if self.misfits_in_a_row >= LEFT_IN_A_ROW {
                    l.left = true;
                }
                return true;
            }
            self.misfits_in_a_row = 0;
        }
        if self.located.is_some_and(|l| l.left) {
            return true;
        }
        self.replies.push(ping);
        if self.replies.len() > MAX_REPLIES {
            self.replies.remove(0);
        }
        self.refit();
        self.located.is_some()
    }

    /// The fit of the replies kept (module docs), moving their start forward while it does
    /// not hold.
    fn refit(&mut self) {
        while self.replies.len() >= MIN_LOCATE_REPLIES {
            match self.fit() {
                Some(f) if f.holds => {
                    if f.locates {
                        self.located = Some(f.located);
                    } else if let Some(l) = self.located.as_mut() {
                        // A fit that holds but is no better: keep the last located point.
                        l.replies_used = l.replies_used.max(f.located.replies_used);
                    }
                    return;
                }
                _ => {
                    let drop = (self.replies.len() / 4).max(1);
                    self.replies.drain(..drop);
                }
            }
        }
    }

    /// The solver's fit of the replies kept.
    fn fit(&self) -> Option<Fit> {
        let first = self.replies.first()?;
        let survey = Survey {
            station: String::new(),
            drop: Some(first.ship),
            depth_m: Some(self.settings.seabed_m),
            tat_ms: None,
            sound_speed_m_s: None,
            pings: self.replies.clone(),
            no_reply: 0,
            no_position: 0,
        };
        let settings = Settings {
            tat_ms: self.settings.turn_time_s * 1000.0,
            sound_speed_m_s: self.settings.sound_speed_m_s,
            bootstrap: 0,
            seed: 1,
            drop: None,
            depth_m: None,
            ship_motion: true,
        };
        let s = solve::locate(&survey, &settings).ok()?;
        let n = self.replies.len();
        let holds = s.rms_ms <= HOLD_RMS_MS && s.removed.total() * 2 <= n;
        let span = self.replies.last().map_or(0.0, |l| l.time_s) - first.time_s;
        let seabed = self.settings.seabed_m;
        let locates = holds
            && s.pings_used >= MIN_LOCATE_REPLIES
            && span >= MIN_SPAN_S
            && s.ellipse95.semi_major_m <= LOCATED_ELLIPSE_M
            && s.warnings.is_empty()
            && (s.depth_m - seabed).abs() <= SEABED_TOLERANCE * seabed;
        let since = first.time_s.rem_euclid(86_400.0);
        Some(Fit {
            holds,
            locates,
            located: Located {
                position: s.position,
                depth_m: s.depth_m,
                sound_speed_m_s: s.sound_speed_m_s,
                rms_ms: s.rms_ms,
                replies_used: s.pings_used,
                ellipse95: s.ellipse95,
                depth95_m: s.depth95_m,
                since_tod_s: since,
                left: false,
            },
        })
    }

    /// East and north of the track's drop point of `at`, m (through the last ship position
    /// known in both frames).
    pub fn track_en(&self, at: LatLon) -> Option<(f64, f64)> {
        let (ship, (se, sn)) = self.ship_in_track?;
        let (e, n) = ship.en_of(at);
        Some((se + e, sn + n))
    }

    /// The position `east_m`, `north_m` of the track's drop point.
    pub fn lat_lon_of_track(&self, east_m: f64, north_m: f64) -> Option<LatLon> {
        let (ship, (se, sn)) = self.ship_in_track?;
        Some(ship.offset_m(east_m - se, north_m - sn))
    }

    /// The located lander east and north of the track's drop point, m.
    pub fn located_track_en(&self) -> Option<(f64, f64)> {
        self.track_en(self.located?.position)
    }
}

/// A fit of the replies kept.
struct Fit {
    /// The replies fit one point.
    holds: bool,
    /// And they locate the lander on the seabed.
    locates: bool,
    located: Located,
}

/// Observed less modelled travel time of `ping` for the located lander, ms (straight rays, the
/// ship still during the travel time).
fn residual_ms(l: &Located, ping: &Ping, s: &RelocateSettings) -> f64 {
    let h = ping.ship.distance_m(l.position);
    let r = h.hypot(l.depth_m);
    let model = 2.0 * r / l.sound_speed_m_s + s.turn_time_s;
    (ping.twtt_s - model) * 1000.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::locate::synth::{self, SurveySpec};

    fn settings() -> RelocateSettings {
        RelocateSettings {
            turn_time_s: 0.013,
            sound_speed_m_s: 1500.0,
            seabed_m: 4800.0,
        }
    }

    /// Feeds a synthetic survey's GPS and replies in time order.
    fn feed(r: &mut Relocator, s: &synth::Synthetic) -> Vec<bool> {
        let mut out = Vec::new();
        let mut gps = s.gps.iter().peekable();
        for p in &s.pings {
            let Some(t) = p.twtt_s else { continue };
            let at = f64::from(p.sent_utc_s) + t;
            while let Some((tg, pos)) = gps.next_if(|(tg, _)| f64::from(*tg) <= at) {
                r.ship(
                    Some(f64::from(*tg)),
                    pos.latitude_deg,
                    pos.longitude_deg,
                    None,
                );
            }
            out.push(r.reply(at, t));
        }
        out
    }

    #[test]
    fn a_survey_circle_locates_the_lander_within_metres() {
        let spec = SurveySpec::example();
        let s = synth::generate(&spec);
        let mut r = Relocator::new(settings());
        let located = feed(&mut r, &s);
        assert!(
            located.last().copied().unwrap_or(false),
            "located at the end"
        );
        let l = r.located().expect("located");
        let miss = l.position.distance_m(spec.lander());
        assert!(miss < 10.0, "{miss:.1} m off");
        // The live fit takes the replies heard since the lander came to rest, with the sound
        // speed free: its depth is held to its own 95 % bound (the batch `lander locate` on
        // the whole survey is held to 10 m in tests/locate.rs).
        assert!((l.depth_m - spec.depth_m).abs() <= l.depth95_m, "{l:?}");
        assert!(l.ellipse95.semi_major_m < LOCATED_ELLIPSE_M, "{l:?}");
        // Not located from the first few replies.
        assert!(!located[..MIN_LOCATE_REPLIES - 1].iter().any(|x| *x));
    }

    #[test]
    fn a_seabed_far_from_the_fitted_depth_is_not_a_lander_at_rest() {
        let s = synth::generate(&SurveySpec::example());
        let mut r = Relocator::new(RelocateSettings {
            seabed_m: 3000.0,
            ..settings()
        });
        let located = feed(&mut r, &s);
        assert!(
            !located.iter().any(|x| *x),
            "3000 m is not where 4750 m ranges hold"
        );
    }

    #[test]
    fn replies_that_stop_fitting_mark_the_lander_gone() {
        let s = synth::generate(&SurveySpec::example());
        let mut r = Relocator::new(settings());
        feed(&mut r, &s);
        let before = *r.located().expect("located");
        let last = s
            .pings
            .iter()
            .rev()
            .find_map(|p| p.twtt_s.map(|t| (p.sent_utc_s, t)));
        let (sent, t) = last.expect("a reply");
        for k in 1..=LEFT_IN_A_ROW {
            // Rising: 0.2 s shorter each time.
            let tod = f64::from(sent) + 10.0 * k as f64;
            let ship = s.gps.last().expect("gps").1;
            r.ship(Some(tod - 1.0), ship.latitude_deg, ship.longitude_deg, None);
            r.reply(tod, t - 0.2 * k as f64);
        }
        let after = r.located().expect("still located");
        assert!(after.left);
        assert_eq!(after.position, before.position);
    }
}
