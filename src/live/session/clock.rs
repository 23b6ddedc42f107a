//! The feed's clock and the operator's release command.
//!
//! **The feed's date follows the majority of its clocks.** Sentences carry a time of day only,
//! and the track counts days from the order of those times (a time 12 h earlier than the last
//! is the next day). One ship sentence with a wrong clock (a GPS that restarted, a logger's
//! stale buffer) would move that count by a day; so a ship sentence whose time of day is more
//! than [`AGREE_S`] from at least half of the last [`RECENT`] times heard keeps its position
//! but loses its time. A real jump of the feed's clock is followed once most of the recent
//! times agree with it.
//!
//! **The release command** is a UTC time of day: it is the first moment at or after the drop
//! with that time (never up to 12 h before it), and it takes effect when the feed's clock
//! reaches it. A command before the touchdown would be a mid-water release, which the
//! estimator does not model: it is refused, with the reason in the summary, and the lift-off
//! is then found from the fixes alone. A command sent just after the landing waits up to
//! [`TOUCHDOWN_WAIT_S`] for the touchdown to be recognised.

use std::collections::VecDeque;

use super::{Session, format_utc};
use crate::format::since_drop;

/// How many recent times of day vote on the feed's clock.
pub const RECENT: usize = 15;
/// How far a time of day may be from the others and still agree with them, s (an hour: a
/// feed's sentences are seconds apart, and a gap of more than an hour in a live feed is a
/// restart the majority then follows).
pub const AGREE_S: f64 = 3600.0;
/// How long after a release command the touchdown may still be recognised, s (the touchdown
/// detector needs a few fixes on the seabed; 10 min is several fixes at the slowest cadence of
/// the shipped feeds).
pub const TOUCHDOWN_WAIT_S: f64 = 600.0;
/// Seconds in a day.
const DAY_S: f64 = 86_400.0;

/// The last times of day heard (fixes, ranges and ship sentences).
#[derive(Debug, Clone, Default)]
pub struct FeedClock {
    recent: VecDeque<f64>,
}

/// Distance between two times of day across midnight, s.
fn apart_s(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(DAY_S);
    d.min(DAY_S - d)
}

impl FeedClock {
    /// Whether `tod_s` agrees with the majority of the recent times (true while fewer than
    /// three are known).
    pub fn agrees(&self, tod_s: f64) -> bool {
        if self.recent.len() < 3 {
            return true;
        }
        let near = self
            .recent
            .iter()
            .filter(|&&t| apart_s(t, tod_s) <= AGREE_S)
            .count();
        2 * near >= self.recent.len()
    }

    /// Counts `tod_s` as heard.
    pub fn heard(&mut self, tod_s: f64) {
        if self.recent.len() == RECENT {
            self.recent.pop_front();
        }
        self.recent.push_back(tod_s);
    }
}

impl Session {
    /// Applies a pending release once the followed track's clock has reached it (module docs);
    /// refuses a mid-water one.
    pub(super) fn apply_release(&mut self) {
        let Some(tod) = self.pending_release_tod_s else {
            return;
        };
        let Some(i) = self.selected else {
            return;
        };
        let d = &mut self.dives[i];
        let (Some(drop), Some(now)) = (d.track.drop_utc_s(), d.track.now_s()) else {
            return;
        };
        let t = (tod - drop).rem_euclid(DAY_S);
        if now < t - 1e-6 {
            return;
        }
        let touchdown = d.estimator.touchdown().map(|td| td.t_s);
        match touchdown {
            Some(td) if td <= t + 1e-6 => {
                d.estimator.release(t);
                self.pending_release_tod_s = None;
            }
            None if now < t + TOUCHDOWN_WAIT_S => {}
            _ => {
                let landed = touchdown.map_or_else(
                    || "no touchdown was seen".to_string(),
                    |td| format!("the lander landed at {}", since_drop(td)),
                );
                self.release_refused = Some(format!(
                    "the release command at {} ({}) came before the touchdown ({landed}): a \
                     mid-water release is not modelled, so the lift-off is found from the fixes",
                    &format_utc(tod)[..8],
                    since_drop(t)
                ));
                self.pending_release_tod_s = None;
            }
        }
    }

    /// Why the release command was not used, when it was refused.
    pub fn release_refused(&self) -> Option<&str> {
        self.release_refused.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_wrong_clock_does_not_outvote_the_feed() {
        let mut c = FeedClock::default();
        for i in 0..10 {
            c.heard(86_390.0 + 2.0 * f64::from(i));
        }
        // Across midnight the times agree; nine hours off does not.
        assert!(c.agrees(5.0));
        assert!(!c.agrees(86_390.0 - 9.0 * 3600.0));
        // A real jump of the feed is followed once most recent times agree with it.
        for i in 0..8 {
            c.heard(30_000.0 + f64::from(i));
        }
        assert!(c.agrees(30_010.0));
    }
}
