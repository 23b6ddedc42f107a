//! Deck-box replies as ranges and depths (the module docs of [`super`]: the slant range
//! `(t_two_way − t_turn)·c/2`, the depth `√(r² − h²)`), relocated on the seabed as they come
//! ([`crate::live::relocate`]).

use serde::Serialize;

use super::{Report, Role, Session};
use crate::live::relocate;
use crate::live::sentence::{Fix, FixKind, FixTime, Position, RangeReply, Sentence};
use crate::live::track::noise_floor_m;
use crate::mission::Mission;

/// How deck-box replies become ranges.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RangeSettings {
    /// The release's turn-around time, s.
    pub turn_time_s: f64,
    /// Sound speed, m/s.
    pub sound_speed_m_s: f64,
}

impl RangeSettings {
    /// The settings of `mission`: `[live] turn_time_ms`, and `sound_speed_m_s`, or the harmonic
    /// mean from its cast, or 1500 m/s.
    pub fn from_mission(mission: &Mission, depth_m: f64) -> Self {
        RangeSettings {
            turn_time_s: mission.live.turn_time_ms / 1000.0,
            sound_speed_m_s: mission
                .live
                .sound_speed_m_s
                .or_else(|| crate::live::sound::harmonic_mean_m_s(mission, depth_m))
                .unwrap_or(crate::mission::live::DEFAULT_SOUND_SPEED_M_S),
        }
    }

    /// Slant range of a two-way travel time, m.
    pub fn slant_m(&self, two_way_s: f64) -> f64 {
        (two_way_s - self.turn_time_s) * self.sound_speed_m_s / 2.0
    }
}

impl Session {
    /// A deck-box reply: counted, turned into a depth (module docs) and tracked.
    pub(super) fn range(&mut self, r: RangeReply) -> Option<Report> {
        self.counts.ranges += 1;
        let beacon = r.beacon();
        let Some(two_way) = r.two_way_s else {
            self.counts.fixes += 1;
            self.counts.rejected += 1;
            *self.counts.by_beacon.entry(beacon.clone()).or_insert(0) += 1;
            *self.counts.rejected_by.entry("no-reply").or_insert(0) += 1;
            let Some(i) = self.dive_index(&beacon) else {
                let why = "no reply to the ping (TIME = --.---)".into();
                return Some(self.untracked(&beacon, "no-reply", why));
            };
            let d = &mut self.dives[i];
            relocate::hooks::no_reply(
                &mut d.relocator,
                &mut d.estimator,
                &d.track,
                r.time_of_day_s,
            );
            let d = &self.dives[i];
            return Some(Report {
                beacon,
                role: Role::Lander,
                fix: None,
                rejected: Some(("no-reply", "no reply to the ping (TIME = --.---)".into())),
                before_drop: false,
                slant_range_m: None,
                state: d.estimator.state(),
                estimate: d.estimator.estimate().clone(),
                alarms: d.estimator.alarms(d.track.since_drop_s(r.time_of_day_s)),
                drop_utc_s: d.track.drop_utc_s(),
            });
        };
        let Some(i) = self.dive_index(&beacon) else {
            // Past MAX_BEACONS: `fix` counts and shows it, untracked.
            let slant = self.ranges.slant_m(two_way);
            return self.fix(&beacon, &Sentence::Blank, Some(slant));
        };
        let slant = self.relocate_reply(i, r.time_of_day_s, two_way);
        let slant = if slant > -5.0 { slant.max(0.0) } else { slant };
        let d = &self.dives[i];
        let t = d.track.since_drop_s(r.time_of_day_s);
        let lander = t.map_or((0.0, 0.0), |t| d.estimator.ranged_en(t));
        let h = d
            .track
            .ship_en()
            .map_or(0.0, |s| (s.0 - lander.0).hypot(s.1 - lander.1));
        if slant < h - 3.0 * noise_floor_m(h) || slant < 0.0 {
            self.counts.fixes += 1;
            self.counts.rejected += 1;
            *self.counts.by_beacon.entry(beacon.clone()).or_insert(0) += 1;
            *self.counts.rejected_by.entry("short-range").or_insert(0) += 1;
            return Some(Report {
                beacon,
                role: Role::Lander,
                fix: None,
                rejected: Some((
                    "short-range",
                    format!(
                        "slant range {slant:.0} m is shorter than the {h:.0} m from the ship to the lander's predicted position"
                    ),
                )),
                before_drop: false,
                slant_range_m: Some(slant),
                state: d.estimator.state(),
                estimate: d.estimator.estimate().clone(),
                alarms: Vec::new(),
                drop_utc_s: d.track.drop_utc_s(),
            });
        }
        let depth = (slant * slant - h * h).max(0.0).sqrt();
        let fix = Sentence::Fix(Fix {
            kind: FixKind::Range,
            beacon: beacon.clone(),
            time: FixTime::TimeOfDay(r.time_of_day_s),
            position: Position::None,
            depth_m: depth,
            accuracy_m: None,
        });
        let e = d.estimator.estimate();
        let surface_before = e.surface_east_m.zip(e.surface_north_m);
        let report = self.fix(&beacon, &fix, Some(slant));
        let d = &mut self.dives[i];
        relocate::hooks::after_fix(&mut d.estimator, surface_before);
        report.map(|mut r| {
            r.state = d.estimator.state();
            r.estimate = d.estimator.estimate().clone();
            r
        })
    }

    /// The relocation's part of a reply of beacon `i` at UTC time of day `tod_s`: refit, set
    /// the drop a lander found at rest implies, tell the estimator; the slant range, m, at the
    /// fitted sound speed once located.
    fn relocate_reply(&mut self, i: usize, tod_s: f64, two_way: f64) -> f64 {
        // The relocation: refit, set the drop a lander found at rest implies, tell the
        // estimator; slant ranges then at the fitted sound speed, to the located lander.
        let d = &mut self.dives[i];
        let drop = relocate::hooks::reply(&mut d.relocator, &d.estimator, &d.track, tod_s, two_way);
        if let Some(tod) = drop {
            self.drop_at(tod);
        }
        let d = &mut self.dives[i];
        relocate::hooks::sync(&d.relocator, &mut d.estimator, &d.track);
        // A reply within a few metres of zero is the release at the transducer (the drop).
        relocate::hooks::slant_m(
            &d.relocator,
            self.ranges.turn_time_s,
            self.ranges.sound_speed_m_s,
            two_way,
        )
    }
}
