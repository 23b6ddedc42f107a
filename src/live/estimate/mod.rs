//! Re-prediction of the whole dive: after each accepted fix, the descent refitted to the fixes so
//! far, the landing time with a p5–p95 interval, the landing point with an error ellipse,
//! touchdown, then the release, the lift-off, the ascent refitted ([`super::ascent`]) with the
//! surfacing time and point, the surfacing, and the alarms.
//!
//! **The descent fit.** The mission's descent is simulated once ([`Nominal`], the same
//! `physics::simulate` the planner and `lander calibrate` use) and tabulated by depth
//! ([`DepthTable`]): a lander whose speed at every depth is the nominal's times `1/(a − b·z/H)`
//! reaches depth `z` at `t(z) = a·A(z) − b·B(z)`. `a` is the uniform scale a wrong drag (or a
//! wrong weight) gives (`a = √(s/s₀)` for drag scale `s`); `b` is what a net weight changing
//! with depth adds (compressible flotation, denser deep water). Both are fitted by weighted
//! linear least squares of the fixes' times (weights `v²/σ²`, σ the fix's own accuracy or
//! [`super::track::noise_floor_m`], `v` the fitted speed at the fix's depth), on at most
//! [`MAX_FIT_POINTS`] fixes spread evenly over the dive, with a normal prior on `b` of standard
//! deviation [`DEPTH_TREND_PRIOR`]·a: with few or shallow fixes `b` stays near 0 and the fit is
//! the one-scale fit; the deeper the fixes reach, the more they say about `b`. The fit is
//! closed-form (no iteration, a pass over at most 200 fixes). The reported drag scale is the
//! mission's times `(T/T₀)²` (the uniform drag scale with the same landing time).
//!
//! **Landing time.** `T = a·A(H) − b·B(H)`; its standard deviation combines the fit's
//! covariance (χ²-scaled, at least 1) and a fix's noise at the seabed over the landing speed;
//! p5 and p95 are ±1.645 σ (normal). Before [`MIN_FIT_FIXES`] fixes below [`MIN_FIT_DEPTH_M`]
//! the prediction is the mission's own with the declared drag-scale uncertainty (at least
//! [`PRIOR_DRAG_SCALE_REL`]).
//!
//! **Landing point.** [`super::place`]: the position now plus the drift still to come (the
//! mission's current profile along the fitted descent, or the observed drift).
//!
//! **Touchdown.** Dense fixes: the last fixes over at least [`STILL_WINDOW_S`] (and at least
//! [`STILL_MIN_FIXES`] of them) with a depth slope that is, with two standard errors to spare,
//! below half the fitted landing speed: within 5 % of the seabed that is a landing, shallower
//! a stall. The landing time is where a line through the descent fixes before it meets the
//! bottom depth. Sparse fixes (more than [`SPARSE_GAP_S`] apart): a fix at the seabed depth
//! within two standard deviations is the landing, at the predicted landing time kept between
//! that fix and the one before. Eq. 12 gives the subsidence from the landing speed.
//!
//! **Release and ascent.** A release command ([`Estimator::release`]) after the touchdown makes
//! the state `releasing`; the lift-off ([`super::ascent::lifted_off`]) makes it `ascending`,
//! with or without a command; a fix within [`SURFACED_M`] of the surface after that is the
//! surfacing.

use super::ascent::AscentFit;
pub use super::nominal::{DepthTable, Nominal, NominalAscent};
use super::place::{self, Placed};
pub use super::state::{Alarm, Ellipse, SLOW_ASCENT_RATIO, State};
use super::track::{SURFACE_M, TrackedFix, noise_floor_m};

mod detect;
mod fit;
// The deck box's relocation hooks (the live view's relocator).
mod ranged;
use crate::mission::Mission;
pub use fit::FIT_NAMES;
use fit::{DescentFit, Selection};

/// Most fixes a refit uses (spread evenly over the dive).
pub const MAX_FIT_POINTS: usize = 200;
/// Fixes below [`MIN_FIT_DEPTH_M`] needed before the fit replaces the mission's prediction.
pub const MIN_FIT_FIXES: usize = 3;
/// Fixes shallower than this, m, carry little about the drag (the start-up dominates).
pub const MIN_FIT_DEPTH_M: f64 = 30.0;
/// Relative standard deviation of the drag scale assumed before any fit, at least.
pub const PRIOR_DRAG_SCALE_REL: f64 = 0.5;
/// Prior standard deviation of the depth trend `b` relative to `a` (a speed 10 % different at
/// the seabed than at the surface; a 12 % change of net weight changes the speed by about 6 %).
pub const DEPTH_TREND_PRIOR: f64 = 0.1;
/// Shortest stretch of fixes that can show the lander has stopped, s.
pub const STILL_WINDOW_S: f64 = 120.0;
/// Fewest fixes that can show the lander has stopped (with [`STILL_WINDOW_S`], whichever
/// spans longer).
pub const STILL_MIN_FIXES: usize = 20;
/// Fixes farther apart than this, s, are sparse: one at the seabed depth is the touchdown.
pub const SPARSE_GAP_S: f64 = 60.0;
/// A rising lander this close to the surface, m, has surfaced (the drop test's [`SURFACE_M`]).
pub const SURFACED_M: f64 = SURFACE_M;
/// Rising fixes before the ascent is refitted (until then: the plan from the lift-off).
pub const MIN_ASCENT_FIXES: usize = 5;
/// Rising fixes the ascent fit needs before `slow-ascent` and `surfacing-far` may be raised
/// (four times [`MIN_ASCENT_FIXES`]: a fit of 3–15 fixes just after the lift-off, still
/// accelerating and in the fixes' noise, reads as up to ten times too slow).
pub const ASCENT_ALARM_FIXES: usize = 4 * MIN_ASCENT_FIXES;
/// Most accepted fixes kept; past it every other one is dropped (memory stays bounded).
pub const MAX_STORED: usize = 200_000;
/// Latest gaps between accepted fixes the feed's cadence is the median of.
pub const CADENCE_GAPS: usize = 9;
/// `no-fix` waits this many of the feed's typical gaps when that is longer than the mission's
/// limit (a log with fixes minutes apart is not silent between them).
pub const NO_FIX_CADENCE: f64 = 3.0;
/// Fastest landing speed any free-fall lander reaches, m/s: benthic landers are ballasted to
/// land at well under 2 m/s (the paper's designs 0.5–1.5 m/s, Eq. 12's subsidence grows with
/// it), so a fitted speed above this is a track that is not a descent to the seabed (a stall,
/// a rise, another beacon), not a landing: its landing figures are withheld.
pub const MAX_LANDING_SPEED_M_S: f64 = 4.0;
/// A track whose latest fixes stand this many fix σ above those six before, before the seabed,
/// is rising.
pub const RISING_SIGMAS: f64 = 3.0;
/// One-sided normal quantile of 95 % (p5 and p95 are ±1.645 σ).
const Z95: f64 = 1.644_853_6;

/// Settings of the estimator from the mission.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Raise `no-fix` after this long without an accepted fix, s.
    pub no_fix_alarm_s: f64,
    /// Raise `outside-radius` when the predicted landing is farther from the drop point, m.
    pub landing_radius_m: Option<f64>,
    /// Longest acceptable descent, s (the mission's limit).
    pub max_descent_time_s: f64,
    /// Deepest acceptable subsidence, mm (the mission's limit).
    pub max_subsidence_mm: f64,
    /// Eq. 12 slope, mm per m/s.
    pub subsidence_slope_mm_per_m_s: f64,
    /// Eq. 12 intercept, mm.
    pub subsidence_intercept_mm: f64,
    /// Relative standard deviation of the drag scale before any fix.
    pub prior_drag_scale_rel: f64,
    /// Raise `not-rising` this long after the release command without a lift-off, s.
    pub release_alarm_s: f64,
    /// Raise `surfacing-far` when the predicted surfacing is farther from the ship, m.
    pub surfacing_radius_m: f64,
}

impl Settings {
    /// The settings of `mission` (its `[live]` table, limits and subsidence law).
    pub fn from_mission(mission: &Mission) -> Self {
        Settings {
            no_fix_alarm_s: mission.live.no_fix_alarm_s,
            landing_radius_m: mission.live.landing_radius_m,
            max_descent_time_s: mission.limits.max_descent_time_h * 3600.0,
            max_subsidence_mm: mission.limits.max_subsidence_mm,
            subsidence_slope_mm_per_m_s: mission.subsidence.slope_mm_per_m_s,
            subsidence_intercept_mm: mission.subsidence.intercept_mm,
            prior_drag_scale_rel: mission.uncertainty.drag_scale_rel.max(PRIOR_DRAG_SCALE_REL),
            release_alarm_s: mission.live.release_alarm_s,
            surfacing_radius_m: mission.live.surfacing_radius_m,
        }
    }

    /// Subsidence for landing speed `v` m/s, mm (Eq. 12).
    pub fn subsidence_mm(&self, velocity_m_s: f64) -> f64 {
        self.subsidence_slope_mm_per_m_s * velocity_m_s + self.subsidence_intercept_mm
    }
}

/// The touchdown as observed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Touchdown {
    /// Landing time since the drop, s.
    pub t_s: f64,
    /// Depth of the seabed as found, m.
    pub depth_m: f64,
    /// Landing speed, m/s (the descent line's slope; the fitted model's when no line fits).
    pub velocity_m_s: f64,
    /// Landing point east of the drop point, m (`None` without positions).
    pub east_m: Option<f64>,
    /// Landing point north, m.
    pub north_m: Option<f64>,
    /// Subsidence for the landing speed, mm (Eq. 12).
    pub subsidence_mm: f64,
}

/// The estimate after a fix; the live JSON records carry it field for field (its names are
/// their keys).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Estimate {
    /// The fitted drag scale (the mission's before a fit).
    pub drag_scale: Option<f64>,
    /// Its standard deviation.
    pub drag_scale_sd: Option<f64>,
    /// Whether the fixes were fitted (false: the mission's prediction).
    pub fitted: bool,
    /// RMS depth residual of the fit, m.
    pub rms_m: Option<f64>,
    /// Predicted (or observed) landing time since the drop, s.
    pub eta_s: Option<f64>,
    /// Its 5th percentile, s.
    pub eta_p5_s: Option<f64>,
    /// Its 95th percentile, s.
    pub eta_p95_s: Option<f64>,
    /// Predicted landing speed, m/s.
    pub landing_velocity_m_s: Option<f64>,
    /// Predicted subsidence, mm (Eq. 12).
    pub subsidence_mm: Option<f64>,
    /// Predicted landing point east of the drop point, m.
    pub landing_east_m: Option<f64>,
    /// North, m.
    pub landing_north_m: Option<f64>,
    /// Its 95 % ellipse.
    pub ellipse: Option<Ellipse>,
    /// Release command time since the drop, s.
    pub release_cmd_t_s: Option<f64>,
    /// Lift-off time since the drop, s (fitted once rising).
    pub liftoff_t_s: Option<f64>,
    /// Refitted ascent speed over the planned one.
    pub ascent_scale: Option<f64>,
    /// Predicted (or observed) surfacing time since the drop, s.
    pub eta_surface_s: Option<f64>,
    /// Its 5th percentile, s.
    pub eta_surface_p5_s: Option<f64>,
    /// Its 95th percentile, s.
    pub eta_surface_p95_s: Option<f64>,
    /// Predicted surfacing point east of the drop point, m.
    pub surface_east_m: Option<f64>,
    /// North, m.
    pub surface_north_m: Option<f64>,
    /// Its 95 % ellipse.
    pub surface_ellipse: Option<Ellipse>,
    /// Why the landing time, speed and subsidence are withheld (`stalled`, `rising`,
    /// `speed-out-of-bounds`), absent when they are given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub withheld: Option<&'static str>,
}

/// An accepted fix kept for the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kept {
    /// Time since the drop, s.
    pub t_s: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// 1 σ, m.
    pub sigma_m: f64,
    /// East and north of the drop point, m.
    pub en: Option<(f64, f64)>,
}

impl Placed for Kept {
    fn t_s(&self) -> f64 {
        self.t_s
    }
    fn depth_m(&self) -> f64 {
        self.depth_m
    }
    fn en(&self) -> Option<(f64, f64)> {
        self.en
    }
}

/// The estimator's state.
#[derive(Debug, Clone)]
pub struct Estimator {
    nominal: Nominal,
    table: DepthTable,
    ascent: Option<NominalAscent>,
    settings: Settings,
    kept: Vec<Kept>,
    fit: DescentFit,
    fitted: bool,
    rms_m: f64,
    state: State,
    touchdown: Option<Touchdown>,
    release_cmd_t_s: Option<f64>,
    /// Index in `kept` of the first fix after the lift-off, and the fit.
    liftoff: Option<(usize, f64)>,
    ascent_fit: Option<AscentFit>,
    surfaced: Option<(f64, Option<(f64, f64)>)>,
    /// The ship east and north of the drop point, m.
    ship_en: Option<(f64, f64)>,
    estimate: Estimate,
    /// Scratch for the thinned fit set.
    thin: Vec<Kept>,
    /// Both fits and the evidence for the depth trend.
    selection: Selection,
}

impl Estimator {
    /// An estimator for the descent `nominal` with `settings`, without an ascent model.
    pub fn new(nominal: Nominal, settings: Settings) -> Self {
        Self::with_ascent(nominal, None, settings)
    }

    /// An estimator for the descent `nominal`, the ascent `ascent` (when the design rises) and
    /// `settings`.
    pub fn with_ascent(
        nominal: Nominal,
        ascent: Option<NominalAscent>,
        settings: Settings,
    ) -> Self {
        let sd_a = 0.5 * settings.prior_drag_scale_rel;
        let prior = DescentFit::prior(fit::Shape::Mission, sd_a, DEPTH_TREND_PRIOR, 0.0);
        let mut e = Estimator {
            table: DepthTable::new(&nominal),
            nominal,
            ascent,
            fit: prior,
            selection: Selection::new(prior),
            settings,
            kept: Vec::new(),
            fitted: false,
            rms_m: f64::NAN,
            state: State::Waiting,
            touchdown: None,
            release_cmd_t_s: None,
            liftoff: None,
            ascent_fit: None,
            surfaced: None,
            ship_en: None,
            estimate: Estimate::default(),
            thin: Vec::with_capacity(MAX_FIT_POINTS),
        };
        e.predict(0.0);
        e.selection.mission_p5_p95_s = (
            e.estimate.eta_p5_s.unwrap_or(0.0),
            e.estimate.eta_p95_s.unwrap_or(f64::INFINITY),
        );
        e
    }

    /// The nominal descent.
    pub fn nominal(&self) -> &Nominal {
        &self.nominal
    }

    /// The nominal ascent, when the design rises.
    pub fn nominal_ascent(&self) -> Option<&NominalAscent> {
        self.ascent.as_ref()
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The touchdown, once observed.
    pub fn touchdown(&self) -> Option<&Touchdown> {
        self.touchdown.as_ref()
    }

    /// The latest estimate.
    pub fn estimate(&self) -> &Estimate {
        &self.estimate
    }

    /// Accepted fixes kept.
    pub fn kept(&self) -> &[Kept] {
        &self.kept
    }

    /// The uniform time scale with the fitted landing time, `T₀/T` (drag scale `s₀/k²`).
    pub fn time_scale(&self) -> f64 {
        let t = self.fitted_landing_s();
        if t > 0.0 {
            self.nominal.landing_s / t
        } else {
            1.0
        }
    }

    /// The fitted descent as `(t_s, depth_m)` about every `step_m` of depth (for charts).
    pub fn descent_curve(&self, step_m: f64) -> Vec<(f64, f64)> {
        self.table
            .rows(step_m)
            .map(|(z, _, _)| (self.fitted_time_s(z), z))
            .collect()
    }

    /// The fitted ascent as `(t_s, depth_m)` every `step_s` (for charts); empty before it.
    pub fn ascent_curve(&self, step_s: f64) -> Vec<(f64, f64)> {
        let (Some(fit), Some(nom), Some(td)) = (self.ascent_fit, &self.ascent, self.touchdown)
        else {
            return Vec::new();
        };
        let (end, _) = fit.surfacing_s(nom);
        let n = (((end - fit.t0_s) / step_s.max(1.0)).ceil().max(0.0) as usize).min(10_000);
        (0..=n)
            .map(|i| {
                let t = fit.t0_s + i as f64 * step_s.max(1.0);
                (t, fit.depth_at(nom, td.depth_m, t))
            })
            .collect()
    }

    /// Time of the last accepted fix since the drop, s.
    pub fn last_fix_s(&self) -> Option<f64> {
        self.kept.last().map(|p| p.t_s)
    }

    /// How long without an accepted fix raises `no-fix`, s: the mission's limit, or
    /// [`NO_FIX_CADENCE`] times the median of the feed's last [`CADENCE_GAPS`] gaps between
    /// accepted fixes when longer.
    pub fn no_fix_limit_s(&self) -> f64 {
        let n = self.kept.len();
        let mut gaps: Vec<f64> = self.kept[n.saturating_sub(CADENCE_GAPS + 1)..]
            .windows(2)
            .map(|w| w[1].t_s - w[0].t_s)
            .filter(|g| g.is_finite())
            .collect();
        gaps.sort_by(f64::total_cmp);
        let typical = gaps.get(gaps.len() / 2).copied().unwrap_or(0.0);
        self.settings.no_fix_alarm_s.max(NO_FIX_CADENCE * typical)
    }

    /// Marks the dive started (the drop is known) without a fix yet.
    pub fn start(&mut self) {
        if self.state == State::Waiting {
            self.state = State::Descending;
        }
    }

    /// The ship's position east and north of the drop point, m (for `surfacing-far`).
    pub fn set_ship(&mut self, en: Option<(f64, f64)>) {
        self.ship_en = en;
    }

    /// The release command at `t_s` since the drop; false when one was given already.
    pub fn release(&mut self, t_s: f64) -> bool {
        if self.release_cmd_t_s.is_some() || !t_s.is_finite() {
            return false;
        }
        self.release_cmd_t_s = Some(t_s);
        if self.state == State::Landed {
            self.state = State::Releasing;
        }
        let now = self.last_fix_s().unwrap_or(t_s);
        self.predict(now);
        true
    }

    /// The release command time since the drop, s.
    pub fn release_cmd_t_s(&self) -> Option<f64> {
        self.release_cmd_t_s
    }

    /// Where the lander is predicted to be horizontally at `t_s`, m east and north of the drop
    /// point: the drop point plus the mission's current drift along the fitted descent (zero
    /// without a profile), or the landing point once down. For slant ranges, which have no
    /// bearing.
    pub fn predicted_en(&self, t_s: f64) -> (f64, f64) {
        if let Some(td) = self.touchdown
            && let (Some(e), Some(n)) = (td.east_m, td.north_m)
        {
            return (e, n);
        }
        let k = self.time_scale();
        self.nominal
            .drift_at(k * t_s.max(0.0))
            .map_or((0.0, 0.0), |(e, n)| (e / k, n / k))
    }

    /// Takes one fix from the track and updates the estimate (refit when it was accepted).
    pub fn update(&mut self, fix: &TrackedFix) {
        let Some(t_s) = fix.t_s.filter(|t| *t >= 0.0) else {
            return;
        };
        if self.state == State::Waiting {
            self.state = State::Descending;
        }
        if !fix.accepted() {
            return;
        }
        let sigma = noise_floor_m(fix.depth_m).max(fix.accuracy_m.unwrap_or(0.0));
        self.kept.push(Kept {
            t_s,
            depth_m: fix.depth_m,
            sigma_m: sigma,
            en: fix.east_m.zip(fix.north_m),
        });
        if self.kept.len() > MAX_STORED {
            // The first rising fix's time, taken before the thinning moves the indices.
            let first_rising = self
                .liftoff
                .map(|(first, t0)| (self.kept_time(first, t0), t0));
            let mut i = 0;
            self.kept.retain(|_| {
                i += 1;
                i % 2 == 1
            });
            if let Some((t_first, t0)) = first_rising {
                let idx = self.kept.partition_point(|p| p.t_s < t_first);
                self.liftoff = Some((idx, t0));
            }
        }
        match self.state {
            State::Waiting | State::Descending | State::Stalled => {
                self.detect_touchdown();
                if self.touchdown.is_none() {
                    self.refit();
                }
            }
            State::Landed | State::Releasing => self.detect_liftoff(),
            State::Ascending => {
                self.refit_ascent();
                self.detect_surfaced();
            }
            State::Surfaced => {}
        }
        self.predict(t_s);
    }

    /// Time of `kept[i]`, or `fallback` past the end.
    fn kept_time(&self, i: usize, fallback: f64) -> f64 {
        self.kept.get(i).map_or(fallback, |p| p.t_s)
    }

    /// The alarms at time `now_s` since the drop (the feed's clock or the wall clock).
    pub fn alarms(&self, now_s: Option<f64>) -> Vec<Alarm> {
        let mut out = Vec::new();
        let s = &self.settings;
        let watched = matches!(
            self.state,
            State::Descending | State::Releasing | State::Ascending | State::Stalled
        );
        if watched
            && let (Some(now), Some(last)) = (now_s, self.last_fix_s().or(Some(0.0)))
            && now - last > self.no_fix_limit_s()
        {
            out.push(Alarm::NoFix {
                age_s: now - last,
                limit_s: self.no_fix_limit_s(),
            });
        }
        if self.state == State::Stalled
            && let Some(last) = self.kept.last()
        {
            out.push(Alarm::Stalled {
                depth_m: last.depth_m,
            });
        }
        if self.state == State::Waiting {
            return out;
        }
        if let Some(ratio) = self.mismatch_ratio() {
            out.push(Alarm::ModelMismatch { time_ratio: ratio });
        }
        let e = &self.estimate;
        if let Some(d) = e.subsidence_mm
            && d > s.max_subsidence_mm
        {
            out.push(Alarm::LandingSpeed {
                subsidence_mm: d,
                limit_mm: s.max_subsidence_mm,
            });
        }
        if let (Some(r), Some(east), Some(north)) =
            (s.landing_radius_m, e.landing_east_m, e.landing_north_m)
        {
            let distance = east.hypot(north);
            if distance > r {
                out.push(Alarm::OutsideRadius {
                    distance_m: distance,
                    radius_m: r,
                });
            }
        }
        if let Some(eta) = e.eta_s
            && eta > s.max_descent_time_s
        {
            out.push(Alarm::DescentTime {
                eta_s: eta,
                limit_s: s.max_descent_time_s,
            });
        }
        self.ascent_alarms(now_s, &mut out);
        out
    }

    /// `not-rising`, `slow-ascent` and `surfacing-far`.
    fn ascent_alarms(&self, now_s: Option<f64>, out: &mut Vec<Alarm>) {
        let s = &self.settings;
        let e = &self.estimate;
        if let (Some(cmd), Some(now), None) = (self.release_cmd_t_s, now_s, self.liftoff)
            && now - cmd > s.release_alarm_s
        {
            out.push(Alarm::NotRising {
                since_s: now - cmd,
                limit_s: s.release_alarm_s,
            });
        }
        let fitted = self.ascent_fit.is_some()
            && self.liftoff.is_some_and(|(first, _)| {
                self.kept.len().saturating_sub(first) >= ASCENT_ALARM_FIXES
            });
        if self.state == State::Ascending
            && fitted
            && let Some(k) = e.ascent_scale
            && 1.0 / k > SLOW_ASCENT_RATIO
        {
            out.push(Alarm::SlowAscent { ratio: 1.0 / k });
        }
        if self.state != State::Surfaced
            && fitted
            && let (Some(ship), Some(east), Some(north)) =
                (self.ship_en, e.surface_east_m, e.surface_north_m)
        {
            let distance = (east - ship.0).hypot(north - ship.1);
            if distance > s.surfacing_radius_m {
                out.push(Alarm::SurfacingFar {
                    distance_m: distance,
                    radius_m: s.surfacing_radius_m,
                });
            }
        }
    }

    /// Recomputes the estimate after the last fix at `now_s`.
    fn predict(&mut self, now_s: f64) {
        let nominal = &self.nominal;
        let s0 = nominal.drag_scale;
        let eta = self.fitted_landing_s();
        let k = self.time_scale();
        let sd_fit = self.fit.sd_s(&self.table, nominal.seabed_m);
        let drag = s0 / (k * k);
        let mut e = Estimate {
            drag_scale: Some(drag),
            drag_scale_sd: Some(2.0 * drag * sd_fit / eta.max(1.0)),
            fitted: self.fitted,
            rms_m: self.fitted.then_some(self.rms_m),
            release_cmd_t_s: self.release_cmd_t_s,
            ..Estimate::default()
        };
        if let Some(td) = self.touchdown {
            e.eta_s = Some(td.t_s);
            e.eta_p5_s = Some(td.t_s);
            e.eta_p95_s = Some(td.t_s);
            e.landing_velocity_m_s = Some(td.velocity_m_s);
            e.subsidence_mm = Some(td.subsidence_mm);
            e.landing_east_m = td.east_m;
            e.landing_north_m = td.north_m;
        } else {
            let v_land = self.fitted_speed_m_s(nominal.seabed_m);
            let sd = self.landing_sd_s();
            e.eta_s = Some(eta);
            e.eta_p5_s = Some(eta - Z95 * sd);
            e.eta_p95_s = Some(eta + Z95 * sd);
            e.landing_velocity_m_s = Some(v_land);
            e.subsidence_mm = Some(self.settings.subsidence_mm(v_land));
            if let Some(drift) = place::observed(&self.kept, now_s) {
                let profile = nominal
                    .drift_at(nominal.landing_s)
                    .zip(nominal.drift_at(k * now_s))
                    .map(|(end, now)| ((end.0 - now.0) / k, (end.1 - now.1) / k));
                let (p, ellipse) = place::project(&drift, eta - now_s, profile, sd);
                e.landing_east_m = Some(p.0);
                e.landing_north_m = Some(p.1);
                e.ellipse = Some(ellipse);
            }
        }
        self.bound_landing(&mut e, now_s);
        self.predict_ascent(&mut e, now_s);
        self.estimate = e;
    }

    /// Keeps the landing figures inside their physical bounds: withheld (with the reason) when
    /// the lander is stalled or rising before the seabed or the landing speed is above
    /// [`MAX_LANDING_SPEED_M_S`]; before the touchdown the ETA never before the drop and its p5
    /// never before now or the drop unless the ETA itself has passed (the interval clipped to
    /// what can still happen).
    fn bound_landing(&self, e: &mut Estimate, now_s: f64) {
        let too_fast = e
            .landing_velocity_m_s
            .is_some_and(|v| !(v.is_finite() && v <= MAX_LANDING_SPEED_M_S));
        let reason = if too_fast {
            Some("speed-out-of-bounds")
        } else if self.touchdown.is_some() {
            None
        } else if self.state == State::Stalled {
            Some("stalled")
        } else if self.rising_before_seabed() {
            Some("rising")
        } else {
            None
        };
        if let Some(r) = reason {
            e.withheld = Some(r);
            e.eta_s = None;
            e.eta_p5_s = None;
            e.eta_p95_s = None;
            e.landing_velocity_m_s = None;
            e.subsidence_mm = None;
            return;
        }
        if self.touchdown.is_none() {
            let floor = now_s.max(0.0);
            // The ETA never before the drop; once passed it stays (the watch reads "overdue").
            let eta = e.eta_s.map(|t| t.max(0.0));
            e.eta_s = eta;
            e.eta_p5_s = e.eta_p5_s.zip(eta).map(|(p, t)| p.max(floor).min(t));
            e.eta_p95_s = e.eta_p95_s.zip(eta).map(|(p, t)| p.max(t));
        }
    }

    /// Whether the track, not yet down, is rising: the median of its last 3 accepted fixes
    /// [`RISING_SIGMAS`] fix σ above the median of the 3 fixes six before them (medians, so one
    /// multipath outlier is not a rise).
    fn rising_before_seabed(&self) -> bool {
        let n = self.kept.len();
        if n < 9 {
            return false;
        }
        let median3 = |w: &[Kept]| {
            let mut d = [w[0].depth_m, w[1].depth_m, w[2].depth_m];
            d.sort_by(f64::total_cmp);
            d[1]
        };
        let (old, new) = (
            median3(&self.kept[n - 9..n - 6]),
            median3(&self.kept[n - 3..]),
        );
        let sigma = self.kept[n - 9..]
            .iter()
            .map(|p| p.sigma_m)
            .fold(noise_floor_m(old), f64::max);
        old - new > RISING_SIGMAS * sigma
    }

    /// The surfacing part of the estimate (module docs of [`super::ascent`]).
    fn predict_ascent(&self, e: &mut Estimate, now_s: f64) {
        let Some(nom) = &self.ascent else {
            return;
        };
        let prior_sd = 0.5 * self.settings.prior_drag_scale_rel * nom.surface_s;
        if let Some(fit) = self.ascent_fit {
            e.liftoff_t_s = Some(fit.t0_s);
            e.ascent_scale = Some(fit.k);
        } else if let Some((_, t0)) = self.liftoff {
            e.liftoff_t_s = Some(t0);
        }
        if let Some((t, en)) = self.surfaced {
            e.eta_surface_s = Some(t);
            e.eta_surface_p5_s = Some(t);
            e.eta_surface_p95_s = Some(t);
            e.surface_east_m = en.map(|p| p.0);
            e.surface_north_m = en.map(|p| p.1);
            return;
        }
        let landing = e.landing_east_m.zip(e.landing_north_m);
        let (eta, sd) = match (self.ascent_fit, self.liftoff, self.release_cmd_t_s) {
            (Some(fit), Some((first, _)), _) => {
                let (eta, sd) = fit.surfacing_s(nom);
                let rising = &self.kept[first.min(self.kept.len())..];
                if let Some(drift) = place::observed(rising, now_s) {
                    let k = fit.k;
                    let profile = nom
                        .drift_at(nom.surface_s)
                        .zip(nom.drift_at(k * (now_s - fit.t0_s)))
                        .map(|(end, now)| ((end.0 - now.0) / k, (end.1 - now.1) / k));
                    let (p, ellipse) = place::project(&drift, eta - now_s, profile, sd);
                    e.surface_east_m = Some(p.0);
                    e.surface_north_m = Some(p.1);
                    e.surface_ellipse = Some(ellipse);
                }
                (eta, sd)
            }
            (None, Some((_, t0)), _) => (t0 + nom.surface_s, prior_sd),
            // After `not-rising` the surfacing is unknown until a lift-off is seen.
            (None, None, Some(cmd))
                if self.touchdown.is_some() && now_s - cmd <= self.settings.release_alarm_s =>
            {
                let start = cmd.max(now_s.min(cmd + self.settings.release_alarm_s));
                (start + nom.surface_s, prior_sd)
            }
            _ => return,
        };
        if e.surface_east_m.is_none()
            && let Some((le, ln)) = landing
        {
            let (de, dn) = nom.drift_at(nom.surface_s).unwrap_or((0.0, 0.0));
            e.surface_east_m = Some(le + de);
            e.surface_north_m = Some(ln + dn);
        }
        // Never before the touchdown; the p5 not before now either.
        let touchdown = self.touchdown.map_or(0.0, |td| td.t_s);
        let eta = eta.max(touchdown);
        e.eta_surface_s = Some(eta);
        e.eta_surface_p5_s = Some((eta - Z95 * sd).max(touchdown.max(now_s.min(eta))));
        e.eta_surface_p95_s = Some(eta + Z95 * sd);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::track::Verdict;
    use crate::mission::embedded;

    fn fix(t_s: f64, depth_m: f64, en: Option<(f64, f64)>) -> TrackedFix {
        TrackedFix {
            utc_s: None,
            t_s: Some(t_s),
            depth_m,
            east_m: en.map(|p| p.0),
            north_m: en.map(|p| p.1),
            accuracy_m: None,
            verdict: Verdict::Accepted,
        }
    }

    fn estimator() -> Estimator {
        let m = embedded();
        let nominal = Nominal::new(&m, &m.design, m.site.depth_m).expect("lands");
        Estimator::new(nominal, Settings::from_mission(&m))
    }

    #[test]
    fn nominal_table_matches_the_simulation() {
        let m = embedded();
        let n = Nominal::new(&m, &m.design, m.site.depth_m).expect("lands");
        let d = crate::physics::simulate(
            &crate::physics::Model::new(&m),
            &m.design,
            m.site.depth_m,
            1.0,
        );
        let landing = d.outcome.landing_time_s().expect("lands");
        assert_eq!(n.landing_s, landing);
        for t in [30.0, 600.0, 3000.0, 8000.0] {
            let z = crate::calibrate::compare::depth_at_m(&d.samples, t);
            assert!((n.at(t).0 - z).abs() < 0.05, "{t}: {} vs {z}", n.at(t).0);
        }
        assert_eq!(n.at(-5.0), (0.0, 0.0));
        assert_eq!(n.at(landing + 100.0), (m.site.depth_m, 0.0));
    }

    #[test]
    fn the_fit_recovers_a_faster_descent() {
        // A lander at drag scale 0.45 (time scale k = 1/√0.45 against the mission's 1.0).
        let mut e = estimator();
        let k_true = 1.0 / 0.45f64.sqrt();
        let n = e.nominal().clone();
        for i in 0..300 {
            let t = f64::from(i) * 10.0;
            let noise = 5.0 * ((f64::from(i) * 1.7).sin());
            e.update(&fix(t, (n.at(k_true * t).0 + noise).max(0.0), None));
        }
        let est = e.estimate().clone();
        let s = est.drag_scale.expect("fitted");
        assert!((s - 0.45).abs() < 0.01, "drag scale {s}");
        let eta = est.eta_s.expect("eta");
        let truth = n.landing_s / k_true;
        assert!((eta - truth).abs() < 60.0, "{eta} vs {truth}");
        let (p5, p95) = (est.eta_p5_s.expect("p5"), est.eta_p95_s.expect("p95"));
        assert!(p5 < eta && eta < p95, "{p5} {eta} {p95}");
        assert!(est.fitted);
        assert_eq!(e.state(), State::Descending);
    }

    #[test]
    fn touchdown_gives_time_speed_and_subsidence() {
        let mut e = estimator();
        let k = 1.3;
        let n = e.nominal().clone();
        let land = n.landing_s / k;
        let mut t: f64 = 0.0;
        while t < land + 400.0 {
            e.update(&fix(t, n.at(k * t).0, Some((0.05 * t.min(land), 0.0))));
            t += 5.0;
        }
        assert_eq!(e.state(), State::Landed);
        let td = *e.touchdown().expect("touchdown");
        assert!((td.t_s - land).abs() < 30.0, "{} vs {land}", td.t_s);
        let v = n.landing_velocity_m_s * k;
        assert!(
            (td.velocity_m_s - v).abs() < 0.05 * v,
            "{} vs {v}",
            td.velocity_m_s
        );
        assert!((td.subsidence_mm - (30.7 * td.velocity_m_s + 2.65)).abs() < 1e-9);
        assert!((td.east_m.expect("east") - 0.05 * land).abs() < 1.0);
        assert_eq!(e.estimate().eta_s, Some(td.t_s));
    }

    #[test]
    fn a_stop_in_mid_water_is_a_stall_and_raises_alarms() {
        let mut e = estimator();
        let n = e.nominal().clone();
        let mut t: f64 = 0.0;
        while t < 3000.0 {
            let z = n.at(t.min(1500.0)).0;
            e.update(&fix(t, z, None));
            t += 10.0;
        }
        assert_eq!(e.state(), State::Stalled);
        let alarms = e.alarms(Some(3000.0));
        assert!(alarms.iter().any(|a| a.word() == "stalled"), "{alarms:?}");
        let late = e.alarms(Some(3000.0 + 120.0));
        assert!(late.iter().any(|a| a.word() == "no-fix"), "{late:?}");
        assert!(late.iter().all(|a| !a.describe().is_empty()));
        assert!(
            late.iter().all(|a| a.short().chars().count() <= 25),
            "{late:?}"
        );
    }

    #[test]
    fn limits_raise_alarms() {
        let m = embedded();
        let nominal = Nominal::new(&m, &m.design, m.site.depth_m).expect("lands");
        let mut settings = Settings::from_mission(&m);
        settings.landing_radius_m = Some(100.0);
        settings.max_descent_time_s = 3600.0;
        settings.max_subsidence_mm = 10.0;
        let mut e = Estimator::new(nominal, settings);
        for i in 0..50 {
            let t = f64::from(i) * 30.0;
            e.update(&fix(t, e.nominal().at(t).0, Some((0.2 * t, 0.0))));
        }
        let words: Vec<&str> = e.alarms(Some(1470.0)).iter().map(|a| a.word()).collect();
        assert!(words.contains(&"outside-radius"), "{words:?}");
        assert!(words.contains(&"descent-time"), "{words:?}");
        assert!(words.contains(&"landing-speed"), "{words:?}");
        // The landing point follows the observed drift: 0.2 m/s east for the whole descent.
        let est = e.estimate();
        let eta = est.eta_s.expect("eta");
        let east = est.landing_east_m.expect("east");
        assert!((east - 0.2 * eta).abs() < 5.0, "{east} vs {}", 0.2 * eta);
        assert!(est.ellipse.expect("ellipse").semi_major_m > 0.0);
    }

    #[test]
    fn a_current_profile_predicts_the_drift() {
        let mut m = embedded();
        m.current = crate::mission::dive::CurrentSpec {
            depth_m: vec![0.0, 6000.0],
            speed_m_s: vec![0.1, 0.1],
            toward_deg: vec![0.0, 0.0],
        };
        let nominal = Nominal::new(&m, &m.design, m.site.depth_m).expect("lands");
        let mut e = Estimator::new(nominal, Settings::from_mission(&m));
        for i in 0..40 {
            let t = f64::from(i) * 30.0;
            e.update(&fix(t, e.nominal().at(t).0, Some((0.0, 0.1 * t))));
        }
        let est = e.estimate();
        let north = est.landing_north_m.expect("north");
        let eta = est.eta_s.expect("eta");
        assert!(
            (north - 0.1 * eta).abs() < 0.02 * 0.1 * eta,
            "{north} vs {}",
            0.1 * eta
        );
    }
}
