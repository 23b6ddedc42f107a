//! The instrument's position, depth and the mean sound speed from a survey's ranges: a damped
//! Gauss–Newton fit, robust removal of bad pings, bootstrap and covariance bounds and honest
//! geometry checks. One solver for `lander locate` and the live view. Pure: no I/O.
//!
//! Model (Russell, Eilon & Mosher 2019, *OBSrange*, SRL 90(4), eq. 1):
//! `TWTT = 2·r/(Vp + dVp) + TAT`, r the slant distance from the ship's transducer (at the sea
//! surface, in the local east/north frame of [`crate::geo`]) to the instrument; unknowns east,
//! north, depth and the sound speed, the turn-around time TAT fixed. Damping as OBSrange's:
//! 5e-8 s²/(m/s)² on the sound speed (a prior at the given speed), 1e-10 on every unknown;
//! iterations stop when the RMS changes by less than 0.1 ms. Pings are removed for a residual
//! over 500 ms, then over 2.5 × RMS, and the fit repeated.

use nalgebra::{Matrix4, Vector4};
use thiserror::Error;

mod bounds;

use super::Survey;
use crate::geo::LatLon;

/// Damping on the sound speed, s²/(m/s)² (OBSrange's `dvp_norm`).
pub const DAMP_SOUND_SPEED: f64 = 5e-8;
/// Damping on every unknown (OBSrange's global norm).
pub const DAMP_GLOBAL: f64 = 1e-10;
/// Convergence: the change of the RMS residual between iterations, s (0.1 ms, OBSrange).
pub const RMS_TOLERANCE_S: f64 = 1e-4;
/// Most Gauss–Newton iterations of one fit.
pub const MAX_ITERATIONS: usize = 60;
/// A ping whose residual exceeds this is removed before the fine cut, s (OBSrange: 500 ms).
pub const GROSS_RESIDUAL_S: f64 = 0.5;
/// The fine cut: residuals over this many RMS are removed (OBSrange: 2.5).
pub const RMS_CUT: f64 = 2.5;
/// Fewest replies left for a fix: four unknowns and one degree of freedom for the RMS.
pub const MIN_PINGS: usize = 5;
/// Most bootstrap runs.
pub const MAX_BOOTSTRAP: usize = 100_000;
/// Largest ellipse axis or depth bound given, m: beyond it the position is not resolved and
/// the bound is given as this value with a warning.
pub const UNRESOLVED_M: f64 = 20_000.0;
/// Allowed sound speeds, m/s (sea water 1400–1600; the same bound as the CLI's).
pub const SOUND_SPEED_RANGE_M_S: (f64, f64) = (1400.0, 1600.0);

/// Why a survey gives no position.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LocateError {
    /// Too few replies left after removing the bad ones.
    #[error(
        "only {used} usable replies ({removed} removed): at least {MIN_PINGS} are needed to fix a position"
    )]
    TooFewPings {
        /// Replies kept.
        used: usize,
        /// Replies removed.
        removed: usize,
    },
    /// The fit went outside the water or did not settle.
    #[error("the fit does not converge ({0}): the ranges do not fix a position")]
    NoFit(String),
    /// No drop point and no ship positions to place a frame.
    #[error("no position to work from: give --drop LAT,LON")]
    NoOrigin,
}

/// What the solver is told.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Turn-around time of the release, ms.
    pub tat_ms: f64,
    /// Starting (and prior) sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// Bootstrap runs (0: covariance bounds only).
    pub bootstrap: usize,
    /// Seed of the bootstrap's ChaCha8 generator.
    pub seed: u64,
    /// The drop point: the frame's origin and the first guess.
    pub drop: Option<LatLon>,
    /// First guess of the depth, m (default: from the shortest range).
    pub depth_m: Option<f64>,
    /// Whether the ship's positions are those at the interrogation, so that its motion during
    /// the travel time is modelled (the return path ends where the ship has moved to).
    pub ship_motion: bool,
}

/// One reply in the local frame: the ship `east_m`, `north_m` of the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Ship east of the origin, m.
    pub east_m: f64,
    /// Ship north of the origin, m.
    pub north_m: f64,
    /// Two-way travel time, s.
    pub twtt_s: f64,
    /// Where the ship is when the reply comes back, relative to where it interrogated: east
    /// and north, m (its velocity times the travel time; zero when not known).
    pub moved_en_m: (f64, f64),
}

/// A 95 % horizontal confidence ellipse.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Ellipse {
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Azimuth of the major axis, degrees clockwise from north (0–180).
    pub azimuth_deg: f64,
}

/// Where a bound comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundsFrom {
    /// The bootstrap's spread (it was the larger).
    Bootstrap,
    /// The fit's covariance (no bootstrap, or it was the larger).
    Covariance,
}

/// Why pings were removed, with counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Removed {
    /// Interrogations without a reply.
    pub no_reply: usize,
    /// Replies without a GPS fix near them.
    pub no_position: usize,
    /// Marked bad by the operator.
    pub operator: usize,
    /// More than 500 ms late: a multipath or another release.
    pub multipath: usize,
    /// More than 500 ms early, or over 2.5 × RMS.
    pub residual: usize,
}

impl Removed {
    /// All removed pings.
    pub fn total(&self) -> usize {
        self.no_reply + self.no_position + self.operator + self.multipath + self.residual
    }

    /// The non-zero reasons as `(word, count)`.
    pub fn reasons(&self) -> Vec<(&'static str, usize)> {
        [
            ("no-reply", self.no_reply),
            ("no-position", self.no_position),
            ("operator", self.operator),
            ("multipath", self.multipath),
            ("residual", self.residual),
        ]
        .into_iter()
        .filter(|(_, n)| *n > 0)
        .collect()
    }
}

/// A fit in the local frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalFit {
    /// East, north, depth (m) and sound speed (m/s).
    pub m: [f64; 4],
    /// RMS residual, s.
    pub rms_s: f64,
    /// Residuals of the observations fitted, s (observed − modelled).
    pub residuals_s: Vec<f64>,
    /// Iterations taken.
    pub iterations: usize,
}

/// The located instrument.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The frame's origin (the drop point, or the survey's centre without one).
    pub origin: LatLon,
    /// Whether the origin is the drop point.
    pub from_drop: bool,
    /// Where the instrument is.
    pub position: LatLon,
    /// East of the origin, m.
    pub east_m: f64,
    /// North of the origin, m.
    pub north_m: f64,
    /// Depth of the instrument below the transducer, m.
    pub depth_m: f64,
    /// Mean sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// Turn-around time used, ms.
    pub tat_ms: f64,
    /// RMS residual, ms.
    pub rms_ms: f64,
    /// Replies used in the final fit.
    pub pings_used: usize,
    /// What was removed and why.
    pub removed: Removed,
    /// 95 % horizontal ellipse.
    pub ellipse95: Ellipse,
    /// 95 % half-width of the depth, m.
    pub depth95_m: f64,
    /// Where the bounds come from.
    pub bounds_from: BoundsFrom,
    /// Geometry and fit warnings, in words.
    pub warnings: Vec<String>,
}

/// Modelled TWTT of one observation for `m`, s, and its partial derivatives: the path out
/// from where the ship interrogated plus the path back to where it is when the reply arrives.
fn model(o: &Observation, m: &[f64; 4], tat_s: f64) -> (f64, Vector4<f64>) {
    let leg = |east_m: f64, north_m: f64| {
        let (dx, dy, dz) = (m[0] - east_m, m[1] - north_m, m[2]);
        let r = (dx * dx + dy * dy + dz * dz).sqrt().max(1e-6);
        (r, dx / r, dy / r, dz / r)
    };
    let (r1, x1, y1, z1) = leg(o.east_m, o.north_m);
    let (r2, x2, y2, z2) = leg(o.east_m + o.moved_en_m.0, o.north_m + o.moved_en_m.1);
    let v = m[3];
    let t = (r1 + r2) / v + tat_s;
    let g = Vector4::new(
        (x1 + x2) / v,
        (y1 + y2) / v,
        (z1 + z2) / v,
        -(r1 + r2) / (v * v),
    );
    (t, g)
}

/// RMS of `obs` residuals for `m`, s.
fn rms_of(obs: &[Observation], m: &[f64; 4], tat_s: f64) -> f64 {
    let ss: f64 = obs
        .iter()
        .map(|o| (o.twtt_s - model(o, m, tat_s).0).powi(2))
        .sum();
    (ss / obs.len().max(1) as f64).sqrt()
}

/// The normal matrix GᵀG of `obs` at `m` (undamped).
pub(super) fn normal_matrix(obs: &[Observation], m: &[f64; 4], tat_s: f64) -> Matrix4<f64> {
    obs.iter().fold(Matrix4::zeros(), |acc, o| {
        let g = model(o, m, tat_s).1;
        acc + g * g.transpose()
    })
}

/// The damped Gauss–Newton fit from `start`, with `v0` the prior sound speed, m/s.
pub fn fit(
    obs: &[Observation],
    start: [f64; 4],
    v0: f64,
    tat_s: f64,
) -> Result<LocalFit, LocateError> {
    let mut m = start;
    let mut rms = rms_of(obs, &m, tat_s);
    let mut iterations = 0;
    let damp = Matrix4::from_diagonal(&Vector4::new(
        DAMP_GLOBAL,
        DAMP_GLOBAL,
        DAMP_GLOBAL,
        DAMP_GLOBAL + DAMP_SOUND_SPEED,
    ));
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let mut a = damp;
        let mut b = Vector4::zeros();
        for o in obs {
            let (t, g) = model(o, &m, tat_s);
            a += g * g.transpose();
            b += g * (o.twtt_s - t);
        }
        b[3] -= DAMP_SOUND_SPEED * (m[3] - v0);
        let Some(step) = a.lu().solve(&b) else {
            return Err(LocateError::NoFit("singular normal equations".into()));
        };
        // Trust region: at most 2 km horizontally and 1 km in depth per step.
        let h = step[0].hypot(step[1]);
        let scale = if h > 2000.0 { 2000.0 / h } else { 1.0 };
        m[0] += step[0] * scale;
        m[1] += step[1] * scale;
        m[2] = (m[2] + step[2].clamp(-1000.0, 1000.0)).clamp(1.0, 12_000.0);
        m[3] = (m[3] + step[3]).clamp(1300.0, 1700.0);
        let new_rms = rms_of(obs, &m, tat_s);
        if !new_rms.is_finite() || m.iter().any(|v| !v.is_finite()) {
            return Err(LocateError::NoFit("not finite".into()));
        }
        let change = (rms - new_rms).abs();
        rms = new_rms;
        if change < RMS_TOLERANCE_S && step.norm() < 1e-3 {
            break;
        }
        if change < RMS_TOLERANCE_S * 1e-3 {
            break;
        }
    }
    let residuals_s = obs
        .iter()
        .map(|o| o.twtt_s - model(o, &m, tat_s).0)
        .collect();
    Ok(LocalFit {
        m,
        rms_s: rms,
        residuals_s,
        iterations,
    })
}

/// Most rounds of the clear-outlier cut.
pub const MAX_OUTLIER_ROUNDS: usize = 20;
/// Clear outliers are further than this many robust standard deviations from the median.
pub const OUTLIER_SIGMAS: f64 = 6.0;
/// A standard deviation per median absolute deviation, for normal errors (1/Φ⁻¹(3/4)).
const MAD_TO_SIGMA: f64 = 1.4826;
/// The clear-outlier cut is never tighter than this, s (10 ms: a deck box's timing is good to
/// about 1 ms, and 10 ms is 7.5 m of range).
pub const OUTLIER_FLOOR_S: f64 = 0.010;
/// Rounds of the fine cut. One: OBSrange repeats its whole check (`QC_iter`), but on its
/// ray-bending-corrected times later rounds find nothing; on straight-ray times each further
/// round of a 2.5 × RMS cut only takes the next tail of good replies (on the real EC03 survey
/// a second round removes two more and moves the fix 2.7 m south, away from OBSrange's).
pub const MAX_CUT_ROUNDS: usize = 1;

/// The fit with bad pings removed: first those more than 500 ms off the starting model (late
/// ones counted as multipath; skipped when that would remove most replies, as after a long
/// drift), then, after a fit, those still more than 500 ms off, then, round by round,
/// those further than [`OUTLIER_SIGMAS`] robust standard deviations (at least
/// [`OUTLIER_FLOOR_S`]) from the median residual, then (in [`MAX_CUT_ROUNDS`] rounds) those further than 2.5 × RMS from the median residual. Returns the fit and the
/// observations kept; the counts are added to `removed`.
pub fn robust_fit(
    obs: &[Observation],
    start: [f64; 4],
    v0: f64,
    tat_s: f64,
    removed: &mut Removed,
) -> Result<(LocalFit, Vec<Observation>), LocateError> {
    let too_few = |kept: usize, removed: &Removed| LocateError::TooFewPings {
        used: kept,
        removed: removed.total(),
    };
    if obs.len() < MIN_PINGS {
        return Err(too_few(obs.len(), removed));
    }
    let from_start: Vec<f64> = obs
        .iter()
        .map(|o| o.twtt_s - model(o, &start, tat_s).0)
        .collect();
    let gross = from_start
        .iter()
        .filter(|r| r.abs() > GROSS_RESIDUAL_S)
        .count();
    let mut kept: Vec<Observation> = obs.to_vec();
    if gross * 2 < obs.len() {
        kept = gross_cut(obs, &from_start, removed);
    }
    if kept.len() < MIN_PINGS {
        return Err(too_few(kept.len(), removed));
    }
    let mut best = fit(&kept, start, v0, tat_s)?;
    let after = gross_cut(&kept, &best.residuals_s, removed);
    if after.len() != kept.len() {
        kept = after;
        if kept.len() < MIN_PINGS {
            return Err(too_few(kept.len(), removed));
        }
        best = fit(&kept, best.m, v0, tat_s)?;
    }
    // Clear outliers (a multipath that arrived 20–500 ms late), round by round against a
    // robust scale, so that they do not inflate the RMS the fine cut is measured by.
    for _ in 0..MAX_OUTLIER_ROUNDS {
        let (median, mad) = median_mad(&best.residuals_s);
        let cut = (OUTLIER_SIGMAS * MAD_TO_SIGMA * mad).max(OUTLIER_FLOOR_S);
        let n = kept.len();
        kept = cut_around(&kept, &best.residuals_s, median, cut, removed);
        if kept.len() == n {
            break;
        }
        if kept.len() < MIN_PINGS {
            return Err(too_few(kept.len(), removed));
        }
        best = fit(&kept, best.m, v0, tat_s)?;
    }
    for _ in 0..MAX_CUT_ROUNDS {
        let (median, _) = median_mad(&best.residuals_s);
        let n = kept.len();
        kept = cut_around(
            &kept,
            &best.residuals_s,
            median,
            RMS_CUT * best.rms_s,
            removed,
        );
        if kept.len() == n {
            break;
        }
        if kept.len() < MIN_PINGS {
            return Err(too_few(kept.len(), removed));
        }
        best = fit(&kept, best.m, v0, tat_s)?;
    }
    Ok((best, kept))
}

/// The median of `values` and their median absolute deviation from it.
fn median_mad(values: &[f64]) -> (f64, f64) {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let median = v.get(v.len() / 2).copied().unwrap_or(0.0);
    let mut d: Vec<f64> = v.iter().map(|x| (x - median).abs()).collect();
    d.sort_by(f64::total_cmp);
    (median, d.get(d.len() / 2).copied().unwrap_or(0.0))
}

/// `obs` without those whose residual is more than `cut_s` from `median_s` (late ones counted
/// as multipath, early ones as residual).
fn cut_around(
    obs: &[Observation],
    residuals_s: &[f64],
    median_s: f64,
    cut_s: f64,
    removed: &mut Removed,
) -> Vec<Observation> {
    let mut kept = Vec::with_capacity(obs.len());
    for (o, r) in obs.iter().zip(residuals_s) {
        let d = r - median_s;
        if d.abs() <= cut_s {
            kept.push(*o);
        } else if d > 0.0 {
            removed.multipath += 1;
        } else {
            removed.residual += 1;
        }
    }
    kept
}

/// `obs` without those whose residual is over 500 ms (late: multipath; early: residual).
fn gross_cut(obs: &[Observation], residuals_s: &[f64], removed: &mut Removed) -> Vec<Observation> {
    let mut kept = Vec::with_capacity(obs.len());
    for (o, r) in obs.iter().zip(residuals_s) {
        if *r > GROSS_RESIDUAL_S {
            removed.multipath += 1;
        } else if *r < -GROSS_RESIDUAL_S {
            removed.residual += 1;
        } else {
            kept.push(*o);
        }
    }
    kept
}

/// Locates the instrument of `survey` (see the module's documentation).
pub fn locate(survey: &Survey, settings: &Settings) -> Result<Solution, LocateError> {
    let mut removed = Removed {
        no_reply: survey.no_reply,
        no_position: survey.no_position,
        ..Removed::default()
    };
    let usable: Vec<_> = survey
        .pings
        .iter()
        .filter(|p| !p.operator_rejected)
        .collect();
    removed.operator = survey.pings.len() - usable.len();
    let drop = settings.drop.or(survey.drop);
    let origin = match drop {
        Some(d) => d,
        None => centre(&usable.iter().map(|p| p.ship).collect::<Vec<_>>())
            .ok_or(LocateError::NoOrigin)?,
    };
    let en: Vec<(f64, f64)> = usable.iter().map(|p| origin.en_of(p.ship)).collect();
    let obs: Vec<Observation> = (0..usable.len())
        .map(|i| {
            let (ve, vn) = if settings.ship_motion {
                ship_velocity(&usable, &en, i)
            } else {
                (0.0, 0.0)
            };
            let t = usable[i].twtt_s;
            Observation {
                east_m: en[i].0,
                north_m: en[i].1,
                twtt_s: t,
                moved_en_m: (ve * t, vn * t),
            }
        })
        .collect();
    let tat_s = settings.tat_ms / 1000.0;
    let v0 = settings.sound_speed_m_s;
    let depth0 = settings.depth_m.or(survey.depth_m).unwrap_or_else(|| {
        let min = obs.iter().map(|o| o.twtt_s).fold(f64::INFINITY, f64::min);
        ((min - tat_s) * v0 / 2.0).clamp(10.0, 11_000.0)
    });
    let (best, kept) = robust_fit(&obs, [0.0, 0.0, depth0, v0], v0, tat_s, &mut removed)?;
    let [east_m, north_m, depth_m, sound_speed_m_s] = best.m;
    if !(0.0..=11_000.0).contains(&depth_m) {
        return Err(LocateError::NoFit(format!("depth {depth_m:.0} m")));
    }
    let bounds = bounds::bounds(&kept, &best, v0, tat_s, settings);
    let mut warnings = bounds::geometry_warnings(&kept, &best);
    warnings.extend(bounds.warnings.iter().cloned());
    if drop.is_none() {
        warnings.push(
            "no drop point (give --drop LAT,LON): east, north and drift are from the survey's \
             centre"
                .into(),
        );
    }
    let (lo, hi) = SOUND_SPEED_RANGE_M_S;
    if !(lo..=hi).contains(&sound_speed_m_s) {
        warnings.push(format!(
            "the fitted sound speed {sound_speed_m_s:.1} m/s is outside sea water's {lo}-{hi} m/s: check the TAT and the ranges"
        ));
    }
    Ok(Solution {
        origin,
        from_drop: drop.is_some(),
        position: origin.offset_m(east_m, north_m),
        east_m,
        north_m,
        depth_m,
        sound_speed_m_s,
        tat_ms: settings.tat_ms,
        rms_ms: best.rms_s * 1000.0,
        pings_used: kept.len(),
        removed,
        ellipse95: bounds.ellipse,
        depth95_m: bounds.depth95_m,
        bounds_from: bounds.from,
        warnings,
    })
}

/// Longest gap between pings the ship's velocity is taken across, s.
pub const MAX_VELOCITY_GAP_S: f64 = 180.0;

/// The ship's velocity at ping `i`, m/s east and north: the difference of its neighbours'
/// positions (those within [`MAX_VELOCITY_GAP_S`]); zero without one.
fn ship_velocity(pings: &[&super::Ping], en: &[(f64, f64)], i: usize) -> (f64, f64) {
    let near = |j: usize| (pings[j].time_s - pings[i].time_s).abs() <= MAX_VELOCITY_GAP_S;
    let a = if i > 0 && near(i - 1) { i - 1 } else { i };
    let b = if i + 1 < pings.len() && near(i + 1) {
        i + 1
    } else {
        i
    };
    let dt = pings[b].time_s - pings[a].time_s;
    if a == b || dt <= 0.0 {
        return (0.0, 0.0);
    }
    ((en[b].0 - en[a].0) / dt, (en[b].1 - en[a].1) / dt)
}

/// The mean of `points` (through the local frame of the first), `None` when empty.
fn centre(points: &[LatLon]) -> Option<LatLon> {
    let first = *points.first()?;
    let (mut e, mut n) = (0.0, 0.0);
    for p in points {
        let (pe, pn) = first.en_of(*p);
        e += pe;
        n += pn;
    }
    let k = points.len() as f64;
    Some(first.offset_m(e / k, n / k))
}
