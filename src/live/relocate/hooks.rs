//! What the session does with the relocation ([`super::Relocator`]), one call at each place:
//! ship positions in, each reply in (and the drop a lander found at rest implies), the
//! estimator told where the lander is, the horizontal position a slant range is measured to,
//! the surfacing the ranges show, and what the relocation found for every fix record and the
//! summary.

use serde::Serialize;

use super::{Located, Relocator};
use crate::live::estimate::{Ellipse, Estimator, State};
use crate::live::sentence::Sentence;
use crate::live::track::Track;

/// No-replies in a row, once the lander is due at the surface, that mean it is there (its
/// transducer out of the water).
pub const SILENT_REPLIES: usize = 2;

/// A ship sentence: its GGA position to the relocation, with where the track has the ship.
pub fn ship(r: &mut Relocator, sentence: &Sentence, track: &Track) {
    if let Sentence::ShipPosition {
        time_of_day_s,
        lat_deg,
        lon_deg,
    } = sentence
    {
        r.ship(*time_of_day_s, *lat_deg, *lon_deg, track.ship_en());
    }
}

/// A reply at UTC time of day `tod_s`: refits. When the lander is found at rest and the track
/// knows no drop (no `--drop-time`, the descent not heard), the drop's UTC time of day that
/// puts the landing at the mission's predicted descent time before the first reply at rest.
pub fn reply(
    r: &mut Relocator,
    est: &Estimator,
    track: &Track,
    tod_s: f64,
    twtt_s: f64,
) -> Option<f64> {
    r.replied(tod_s);
    let located = r.reply(tod_s, twtt_s);
    if !located || track.dropped() {
        return None;
    }
    let since = r.located()?.since_tod_s;
    Some((since - est.nominal().landing_s).rem_euclid(86_400.0))
}

/// Tells the estimator where the ranges hold the lander (until it leaves the seabed).
pub fn sync(r: &Relocator, est: &mut Estimator, track: &Track) {
    let Some(l) = r.located().filter(|l| !l.left) else {
        return;
    };
    let Some(t) = track.since_drop_s(l.since_tod_s) else {
        return;
    };
    est.located_by_ranges(t, l.depth_m, r.located_track_en());
}

/// The slant range of a two-way travel time, m, for a release's turn-around time
/// `turn_time_s` (s): at the fitted sound speed once located, else at `sound_speed_m_s`.
pub fn slant_m(r: &Relocator, turn_time_s: f64, sound_speed_m_s: f64, two_way_s: f64) -> f64 {
    let c = r.located().map_or(sound_speed_m_s, |l| l.sound_speed_m_s);
    (two_way_s - turn_time_s) * c / 2.0
}

/// A no-reply at `t_s` since the drop: after [`SILENT_REPLIES`] in a row with the lander due at
/// the surface, surfaced (between the last reply and now).
pub fn no_reply(r: &mut Relocator, est: &mut Estimator, track: &Track, tod_s: f64) {
    r.heard_nothing();
    let silent = r.silent();
    let (Some(now), Some(last)) = (
        track.since_drop_s(tod_s),
        r.last_reply_tod_s().and_then(|t| track.since_drop_s(t)),
    ) else {
        return;
    };
    if silent >= SILENT_REPLIES && est.due_at_surface(now) {
        est.surfaced_by_ranges(last, now);
    }
}

/// After a fix: a surfacing seen without a position takes the surfacing point predicted
/// before it (`surface_before`, east and north of the drop point, m).
pub fn after_fix(est: &mut Estimator, surface_before: Option<(f64, f64)>) {
    if est.state() == State::Surfaced {
        est.place_surfacing(surface_before);
    }
}

/// What the relocation found, for every fix record and the summary (the landing point itself
/// is the estimate's, in degrees beside it: the relocated point once located).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Placement {
    /// Whether the ranges hold the lander at rest on the seabed (located).
    pub located: bool,
    /// The seabed depth the ranges fit, m.
    pub located_depth_m: Option<f64>,
    /// The mean sound speed they fit, m/s.
    pub located_sound_speed_m_s: Option<f64>,
    /// RMS residual of the relocation, ms.
    pub located_rms_ms: Option<f64>,
    /// Replies the relocation used.
    pub located_replies: Option<usize>,
    /// 95 % ellipse of the relocated landing point (the fit's covariance), m.
    pub located_ellipse95: Option<Ellipse>,
}

/// The placement of the relocation `r`.
pub fn placement(r: &Relocator) -> Placement {
    let located: Option<&Located> = r.located();
    Placement {
        located: located.is_some(),
        located_depth_m: located.map(|l| l.depth_m),
        located_sound_speed_m_s: located.map(|l| l.sound_speed_m_s),
        located_rms_ms: located.map(|l| l.rms_ms),
        located_replies: located.map(|l| l.replies_used),
        located_ellipse95: located.map(|l| Ellipse {
            semi_major_m: l.ellipse95.semi_major_m,
            semi_minor_m: l.ellipse95.semi_minor_m,
            bearing_deg: l.ellipse95.azimuth_deg,
        }),
    }
}
