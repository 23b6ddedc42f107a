//! Beacons have roles: the lander's beacon gets the predictions, the checks and the alarms;
//! every other beacon (a CTD rosette's, a second mooring's release) is tracked and shown as a
//! position only.
//!
//! The lander is the beacon named by `--beacon` or `[live] beacon`; when none is named, the
//! first beacon whose accepted fixes descend like the mission's model: over its last
//! [`ROLE_WINDOW`] accepted fixes deeper than [`ROLE_MIN_DEPTH_M`] (at least [`ROLE_FIXES`]),
//! each deeper than the one before (within three times the USBL noise), the mission's own time
//! to each depth `T₀(z)` is a line through the drop in the fix's time, `T₀(z) = k·t`: a
//! least-squares line `a + k·t` has `k` within [`ROLE_TIME_SCALE`] and an intercept `|a|` within
//! [`ROLE_INTERCEPT`] of `k·t̄` (the mean time) or [`ROLE_INTERCEPT_MIN_S`]. A lander dropped at
//! the drop and falling faster or slower than the model passes (its `k` is the time scale); a
//! CTD rosette lowered later, or at a winch's steady speed, or going up and down, does not.
//! Until a beacon passes, the first beacon heard is taken as the lander.

use serde::Serialize;

use super::{Report, Session};
use crate::live::estimate::{Estimate, Kept, Nominal};
use crate::live::track::noise_floor_m;

/// Accepted fixes deeper than [`ROLE_MIN_DEPTH_M`] a beacon needs to be recognised as the lander.
pub const ROLE_FIXES: usize = 8;
/// Most recent such fixes judged.
pub const ROLE_WINDOW: usize = 30;
/// Depth below which fixes are judged, m (the USBL noise, 2 m + 0.5 %, is then a few percent of
/// the depth).
pub const ROLE_MIN_DEPTH_M: f64 = 100.0;
/// The time scales `k` a lander may have against its mission (a dive 5× faster or slower than
/// the model, drag scales 1/25 to 25: beyond any mis-modelled lander).
pub const ROLE_TIME_SCALE: (f64, f64) = (0.2, 5.0);
/// Largest intercept of the line, as a fraction of `k·t̄`.
pub const ROLE_INTERCEPT: f64 = 0.1;
/// Largest intercept allowed however early the fixes, s (USBL noise over a short span).
pub const ROLE_INTERCEPT_MIN_S: f64 = 60.0;

/// The mission's time to `depth_m` (the inverse of [`Nominal::at`], by bisection), s.
fn nominal_time_s(nominal: &Nominal, depth_m: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, nominal.landing_s);
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if nominal.at(mid).0 < depth_m {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Whether `kept` fixes descend like `nominal` (module docs): the time scale and the
/// intercept when they do.
pub fn descends_like(nominal: &Nominal, kept: &[Kept]) -> Option<(f64, f64)> {
    let deep: Vec<&Kept> = kept
        .iter()
        .filter(|p| p.depth_m >= ROLE_MIN_DEPTH_M && p.depth_m < nominal.seabed_m)
        .collect();
    let deep = &deep[deep.len().saturating_sub(ROLE_WINDOW)..];
    if deep.len() < ROLE_FIXES {
        return None;
    }
    let monotone = deep
        .windows(2)
        .all(|w| w[1].depth_m >= w[0].depth_m - 3.0 * noise_floor_m(w[0].depth_m));
    if !monotone {
        return None;
    }
    let pts: Vec<(f64, f64)> = deep
        .iter()
        .map(|p| (p.t_s, nominal_time_s(nominal, p.depth_m)))
        .collect();
    let n = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let sxx: f64 = pts.iter().map(|(t, _)| (t - mt).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|(t, y)| (t - mt) * (y - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let k = sxy / sxx;
    let a = my - k * mt;
    let ok = (ROLE_TIME_SCALE.0..=ROLE_TIME_SCALE.1).contains(&k)
        && a.abs() <= (ROLE_INTERCEPT * k * mt).max(ROLE_INTERCEPT_MIN_S);
    ok.then_some((k, a))
}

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
        let Some((k, _)) = descends_like(d.estimator.nominal(), kept) else {
            return;
        };
        let last = kept.last().map_or(0.0, |p| p.depth_m);
        self.lander = Some(d.beacon.clone());
        self.lander_why = Some(format!(
            "{}: the first beacon whose fixes descend like the mission's model ({} fixes to \
             {last:.0} m, falling {k:.2}× as fast as the model)",
            d.beacon,
            kept.len(),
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
