//! Beacons have roles: the lander's beacon gets the predictions, the checks and the alarms;
//! every other beacon (a CTD rosette's, a second mooring's release) is tracked and shown as a
//! position only.
//!
//! The lander is the beacon named by `--beacon` or `[live] beacon`; when none is named, the
//! first beacon whose first [`ROLE_FIXES`] accepted fixes descend like the mission's model: the
//! estimator's fit to them (through the surface at the drop, any drag scale within
//! [`ROLE_DRAG_RANGE`]) leaves an RMS residual within three times the USBL noise at their depth
//! plus [`ROLE_RMS_SLACK_M`], over at least [`ROLE_DESCENT_M`] of descent. Until then the first
//! beacon heard is taken as the lander.

use serde::Serialize;

use super::{Report, Session};
use crate::live::estimate::Estimate;
use crate::live::track::noise_floor_m;

/// Accepted fixes a beacon needs before it can be recognised as the lander.
pub const ROLE_FIXES: usize = 8;
/// The drag scales a lander's fit may take and still descend like the mission (a dive 4.5×
/// faster or slower than the model: beyond any mis-modelled lander, far from a winch's).
pub const ROLE_DRAG_RANGE: (f64, f64) = (0.05, 20.0);
/// RMS slack over three times the noise floor, m.
pub const ROLE_RMS_SLACK_M: f64 = 5.0;
/// Descent the recognising fixes must span, m.
pub const ROLE_DESCENT_M: f64 = 20.0;

/// A beacon's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// The lander: predictions, checks and alarms.
    Lander,
    /// Any other beacon: its position only.
    Other,
}

impl Session {
    /// The lander's beacon: named, recognised, or (provisionally) the first heard.
    pub fn lander(&self) -> Option<&str> {
        self.lander.as_deref().or_else(|| self.beacon())
    }

    /// Why that beacon is the lander, in words.
    pub fn lander_why(&self) -> Option<String> {
        match (&self.lander_why, self.lander()) {
            (Some(why), _) => Some(why.clone()),
            (None, Some(b)) => Some(format!(
                "{b}: the first beacon heard (no beacon's fixes have shown a descent like the \
                 mission's yet)"
            )),
            (None, None) => None,
        }
    }

    /// The role of beacon `id`.
    pub fn role(&self, id: &str) -> Role {
        if self.lander() == Some(id) {
            Role::Lander
        } else {
            Role::Other
        }
    }

    /// Marks who named the lander (`--beacon` or the mission's `[live] beacon`).
    pub(super) fn named(&mut self, by: &str) {
        if let Some(b) = &self.lander {
            self.lander_why = Some(format!("{b}: named by {by}"));
        }
    }

    /// When no lander is named or recognised yet, recognises beacon `i`'s dive as the lander
    /// if its fixes descend like the mission (module docs), and follows it.
    pub(super) fn recognise(&mut self, i: usize) {
        if self.lander.is_some() {
            return;
        }
        let d = &self.dives[i];
        let kept = d.estimator.kept();
        let e = d.estimator.estimate();
        let (Some(first), Some(last), Some(k), Some(rms)) =
            (kept.first(), kept.last(), e.drag_scale, e.rms_m)
        else {
            return;
        };
        let like = kept.len() >= ROLE_FIXES
            && e.fitted
            && (ROLE_DRAG_RANGE.0..=ROLE_DRAG_RANGE.1).contains(&k)
            && rms <= 3.0 * noise_floor_m(last.depth_m) + ROLE_RMS_SLACK_M
            && last.depth_m - first.depth_m >= ROLE_DESCENT_M;
        if !like {
            return;
        }
        self.lander = Some(d.beacon.clone());
        self.lander_why = Some(format!(
            "{}: the first beacon whose fixes descend like the mission's model ({} fixes to \
             {:.0} m, drag scale {k:.2}, RMS {rms:.1} m)",
            d.beacon,
            kept.len(),
            last.depth_m
        ));
        if self.selected != Some(i) {
            self.selected = Some(i);
            self.apply_release();
        }
    }

    /// A report as its beacon's role allows: another beacon's keeps its position and state,
    /// without predictions, checks or alarms.
    pub(super) fn by_role(&self, mut r: Report) -> Report {
        r.role = self.role(&r.beacon);
        if r.role == Role::Other {
            r.estimate = Estimate::default();
            r.alarms.clear();
        }
        r
    }
}
