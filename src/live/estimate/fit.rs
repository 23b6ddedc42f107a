//! The descent fit, with as many parameters as the fixes support (module docs of [`super`]).
//!
//! **Three descents.** Every refit fits three descents to the fixes, each `t(z) = a·A(z) −
//! b·B(z) + w` by a linear Kalman filter (the exact weighted least squares with priors, one
//! pass over at most [`super::MAX_FIT_POINTS`] fixes): the **one-scale** fit (the mission's
//! descent shape scaled, `b = 0`), the **depth-trend** fit (`b` with a normal prior of standard
//! deviation [`DEPTH_TREND_PRIOR`]·a) and the **steady** fit (no shape from the mission: a
//! constant speed, `A(z) = z·T₀/H`, `b = 0`). `w` is the start's offset (the drop time of a
//! log is known to a minute, the first minutes are the start-up), prior standard deviation
//! [`START_SD_S`].
//!
//! **When the sea rejects the model.** Once the one-scale fit's landing time, with its own
//! p5–p95, lies wholly outside the mission's own p5–p95 (the prediction before any fix) at
//! [`MISMATCH_BINS`] depths in a row (judged once the fixes reach an eighth of the seabed
//! depth, past the start-up), the model is wrong by more than its
//! declared uncertainty, and its shape is no better than its scale: the steady fit is used from
//! then on, and the `model-mismatch` alarm tells the watch to recalibrate after the dive.
//!
//! **Model selection by prediction.** Which fit the estimate uses is decided by how well each
//! has predicted fixes it had not seen yet, over the kind of horizon the landing time is
//! predicted over: for each new fix at depth `z`, the fits as they were when the lander was at
//! `z/2` (a checkpoint per [`CHECKPOINTS`]-th of the seabed depth) predict the time the lander
//! reaches `z`, and each fit's squared relative error is summed (prequential validation, Dawid
//! 1984). The one-scale fit — the mission's model with one number the sea corrects — is used
//! unless, after [`MIN_TRIALS`] such predictions, another fit's sum is below
//! [`EVIDENCE_RATIO`] of its own: the data must show that the extra freedom predicts better,
//! not merely that it fits the past better (a sparse log's slow stretch is fitted by a trend
//! that extrapolates it; it does not predict the next fix better). Correlated residuals (a real
//! lander's speed wanders) fool an information criterion built on the fixes' stated noise; they
//! do not fool a prediction of fixes not yet seen.
//!
//! **Dense fixes.** Prediction evidence is slow to come on a dense feed: the early checkpoints
//! fit the trend on a few hundred metres and predict no better than the one-scale fit, while
//! at 40 % of the descent hundreds of fixes already fix `b`. So with at least
//! [`TREND_MIN_FIXES`] fixes the trend also enters when its `b` stands [`TREND_Z`] standard
//! deviations from zero, the variance widened by `(1 + ρ)/(1 − ρ)` for the lag-one correlation
//! `ρ` of its residuals: a wandering lander's correlated residuals carry fewer independent fixes
//! than they number, and the test asks for that many more. A dozen sparse fixes never decide
//! this way.

use super::{DEPTH_TREND_PRIOR, Estimator, MAX_FIT_POINTS, MIN_FIT_DEPTH_M, MIN_FIT_FIXES, Z95};
use crate::live::nominal::DepthTable;
use crate::live::track::noise_floor_m;

/// Checkpoints of the fits over the seabed depth (one per this fraction of it).
pub const CHECKPOINTS: usize = 64;
/// Predictions of unseen fixes the fits must have made before another than the one-scale fit
/// may be used.
pub const MIN_TRIALS: usize = 3;
/// Another fit is used while its predictions' sum of squared errors is below this fraction of
/// the one-scale fit's.
pub const EVIDENCE_RATIO: f64 = 0.5;
/// Checkpoints shallower than this bin (the first 1/16 of the seabed depth, the start-up)
/// predict nothing for the selection.
pub const MIN_TRIAL_BIN: usize = CHECKPOINTS / 16;
/// Checkpoint bins in a row (each deeper than the last) at which the one-scale fit must lie
/// outside the mission's own interval before the model is rejected.
pub const MISMATCH_BINS: usize = 3;
/// Standard deviations from 0 the depth trend's `b` must stand, its covariance widened for the
/// residuals' correlation, for the trend to enter without prediction evidence (about one chance
/// in 10⁴ by noise alone, normal).
pub const TREND_Z: f64 = 2.0;
/// Fewest fixes in the fit set before [`TREND_Z`] may decide (a sparse log's dozen fixes
/// cannot show their residuals' correlation).
pub const TREND_MIN_FIXES: usize = 60;
/// Prior standard deviation of the start's offset `w`, s.
pub const START_SD_S: f64 = 60.0;
/// Prior standard deviation of the scale `a` in the fit: wide, the fixes decide.
pub const PRIOR_SCALE_SD: f64 = 1.0;

/// The fits: one-scale, depth trend, steady.
pub const FIT_NAMES: [&str; 3] = ["one-scale", "depth-trend", "steady"];

/// The shape a fit scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Shape {
    /// The mission's descent (the depth table).
    Mission,
    /// A constant speed: `A(z) = z·s_per_m`, `B = 0`.
    Steady {
        /// Nominal landing time over the seabed depth, s/m.
        s_per_m: f64,
    },
}

/// A fitted descent: `t(z) = a·A(z) − b·B(z) + w` and the covariance of `(a, b, w)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct DescentFit {
    pub(super) a: f64,
    pub(super) b: f64,
    /// The start's offset, s.
    pub(super) w: f64,
    /// Covariance of `(a, b, w)`, row by row.
    pub(super) cov: [[f64; 3]; 3],
    pub(super) shape: Shape,
}

impl DescentFit {
    /// The prior: the mission's descent, `a` of standard deviation `sd_a`, `b` of `sd_b`, `w`
    /// of `sd_w`.
    pub(super) fn prior(shape: Shape, sd_a: f64, sd_b: f64, sd_w: f64) -> Self {
        DescentFit {
            a: 1.0,
            b: 0.0,
            w: 0.0,
            cov: [
                [sd_a * sd_a, 0.0, 0.0],
                [0.0, sd_b * sd_b, 0.0],
                [0.0, 0.0, sd_w * sd_w],
            ],
            shape,
        }
    }

    /// `(A, B)` of the shape at `depth_m`, s.
    pub(super) fn ab(&self, table: &DepthTable, depth_m: f64) -> (f64, f64) {
        match self.shape {
            Shape::Mission => table.at(depth_m),
            Shape::Steady { s_per_m } => (depth_m.clamp(0.0, table.seabed_m()) * s_per_m, 0.0),
        }
    }

    /// The row `∂t/∂(a, b, w)` at `depth_m` (the start's offset taken in over the first
    /// [`MIN_FIT_DEPTH_M`], so the descent starts at the drop).
    fn row(&self, table: &DepthTable, depth_m: f64) -> [f64; 3] {
        let (a, b) = self.ab(table, depth_m);
        [a, -b, (depth_m / MIN_FIT_DEPTH_M).clamp(0.0, 1.0)]
    }

    /// Time to `depth_m`, s.
    pub(super) fn time_s(&self, table: &DepthTable, depth_m: f64) -> f64 {
        let h = self.row(table, depth_m);
        h[0] * self.a + h[1] * self.b + h[2] * self.w
    }

    /// Standard deviation of [`Self::time_s`] from the fit alone, s.
    pub(super) fn sd_s(&self, table: &DepthTable, depth_m: f64) -> f64 {
        let h = self.row(table, depth_m);
        let mut var = 0.0;
        for (i, hi) in h.iter().enumerate() {
            for (j, hj) in h.iter().enumerate() {
                var += hi * self.cov[i][j] * hj;
            }
        }
        var.max(0.0).sqrt()
    }

    /// One fix into the filter: time `t_s` at `depth_m`, of standard deviation `sigma_s`; the
    /// squared normalised innovation.
    fn update(&mut self, table: &DepthTable, depth_m: f64, t_s: f64, sigma_s: f64) -> f64 {
        let h = self.row(table, depth_m);
        let ph: [f64; 3] =
            std::array::from_fn(|i| (0..3).map(|j| self.cov[i][j] * h[j]).sum::<f64>());
        let s = h.iter().zip(&ph).map(|(a, b)| a * b).sum::<f64>() + sigma_s * sigma_s;
        if !(s.is_finite() && s > 0.0) {
            return 0.0;
        }
        let nu = t_s - (h[0] * self.a + h[1] * self.b + h[2] * self.w);
        let k = ph.map(|x| x / s);
        self.a += k[0] * nu;
        self.b += k[1] * nu;
        self.w += k[2] * nu;
        for (i, row) in self.cov.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                *c -= k[i] * ph[j];
            }
        }
        nu * nu / s
    }
}

/// The three fits, their checkpoints and their prediction scores.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Selection {
    /// One-scale, depth trend, steady ([`FIT_NAMES`]).
    pub(super) fits: [DescentFit; 3],
    /// The fits as they were when the lander first reached each depth bin.
    checkpoints: Vec<Option<[DescentFit; 3]>>,
    /// Sum of squared relative errors of each fit's predictions.
    sse: [f64; 3],
    /// Predictions scored.
    trials: usize,
    /// The fit in use (an index of [`FIT_NAMES`]).
    pub(super) chosen: usize,
    /// The mission's own p5 and p95 of the landing time, s.
    pub(super) mission_p5_p95_s: (f64, f64),
    /// Whether the one-scale fit's landing time has left them.
    pub(super) mismatch: bool,
    /// Whether the depth trend's fitted `b` stands [`TREND_Z`] standard deviations from 0 with
    /// the covariance widened for correlated residuals.
    trend_significant: bool,
    /// Depth bins in a row where it lay outside them, and the last such bin.
    outside: (usize, Option<usize>),
}

impl Selection {
    /// No fit yet: all are `prior`.
    pub(super) fn new(prior: DescentFit) -> Self {
        Selection {
            fits: [prior; 3],
            checkpoints: vec![None; CHECKPOINTS],
            sse: [0.0; 3],
            trials: 0,
            chosen: 0,
            mission_p5_p95_s: (0.0, f64::INFINITY),
            mismatch: false,
            trend_significant: false,
            outside: (0, None),
        }
    }

    /// Scores each fit's checkpoint at half the depth on a fix at `depth_m` (bin `bin`)
    /// reached at `t_s`; then the evidence decides the fit in use.
    fn score(&mut self, table: &DepthTable, bin: usize, depth_m: f64, t_s: f64) {
        let half = bin / 2;
        if half < MIN_TRIAL_BIN || t_s <= 0.0 {
            return;
        }
        let Some(then) = self.checkpoints[..=half]
            .iter()
            .rev()
            .flatten()
            .next()
            .copied()
        else {
            return;
        };
        for (sse, f) in self.sse.iter_mut().zip(&then) {
            let e = (t_s - f.time_s(table, depth_m)) / t_s;
            *sse += e * e;
        }
        self.trials += 1;
        self.choose();
    }

    /// The fit in use: the steady fit once the mission's model is rejected, else the depth
    /// trend when its predictions have been better by [`EVIDENCE_RATIO`] or its `b` is
    /// significant on dense fixes, else the one-scale.
    fn choose(&mut self) {
        let predicted = self.trials >= MIN_TRIALS && self.sse[1] < EVIDENCE_RATIO * self.sse[0];
        let trend = predicted || self.trend_significant;
        self.chosen = if self.mismatch { 2 } else { usize::from(trend) };
    }
}

impl Estimator {
    /// The checkpoint bin of `depth_m`.
    fn bin(&self, depth_m: f64) -> usize {
        let u = (depth_m / self.nominal.seabed_m).clamp(0.0, 1.0);
        ((u * CHECKPOINTS as f64) as usize).min(CHECKPOINTS - 1)
    }

    /// Refits the three fits to the kept fixes below [`MIN_FIT_DEPTH_M`] and selects one
    /// (module docs); the newest fix is first scored against the checkpoints.
    pub(super) fn refit(&mut self) {
        if let Some(last) = self.kept.last().copied()
            && last.depth_m >= MIN_FIT_DEPTH_M
            && self.fitted
        {
            let z = last.depth_m.min(self.nominal.seabed_m);
            let bin = self.bin(z);
            self.selection.score(&self.table, bin, z, last.t_s);
        }
        if !self.gather() {
            return;
        }
        let a_prev = self.fit.a.max(0.05);
        let steady = Shape::Steady {
            s_per_m: self.nominal.landing_s / self.nominal.seabed_m.max(1.0),
        };
        let priors = [
            DescentFit::prior(Shape::Mission, PRIOR_SCALE_SD, 0.0, START_SD_S),
            DescentFit::prior(
                Shape::Mission,
                PRIOR_SCALE_SD,
                DEPTH_TREND_PRIOR * a_prev,
                START_SD_S,
            ),
            DescentFit::prior(steady, PRIOR_SCALE_SD, 0.0, START_SD_S),
        ];
        let mut fits = self.selection.fits;
        let mut rms = [0.0; 3];
        for (i, prior) in priors.into_iter().enumerate() {
            let Some((f, r)) = self.filter(prior) else {
                return;
            };
            fits[i] = f;
            rms[i] = r;
        }
        self.selection.fits = fits;
        let (p5, p95) = self.selection.mission_p5_p95_s;
        let seabed = self.nominal.seabed_m;
        let t1 = fits[0].time_s(&self.table, seabed);
        let sd1 = fits[0].sd_s(&self.table, seabed);
        let deep_enough = self
            .kept
            .last()
            .is_some_and(|p| self.bin(p.depth_m) >= 2 * MIN_TRIAL_BIN);
        let bin = self.kept.last().map_or(0, |p| self.bin(p.depth_m));
        let outside = deep_enough && (t1 + Z95 * sd1 < p5 || t1 - Z95 * sd1 > p95);
        let sel = &mut self.selection;
        if !outside {
            sel.outside = (0, None);
        } else if sel.outside.1 != Some(bin) {
            sel.outside = (sel.outside.0 + 1, Some(bin));
            sel.mismatch |= sel.outside.0 >= MISMATCH_BINS;
        }
        self.selection.trend_significant = self.trend_significant(&fits[1]);
        self.selection.choose();
        let chosen = self.selection.chosen;
        self.fit = fits[chosen];
        self.rms_m = rms[chosen];
        self.fitted = true;
        if let Some(last) = self.kept.last() {
            let bin = self.bin(last.depth_m);
            let s = &mut self.selection;
            if s.checkpoints[bin].is_none() {
                s.checkpoints[bin] = Some(s.fits);
            }
        }
    }

    /// Whether the depth trend `f`'s `b` stands [`TREND_Z`] standard deviations from 0 on at
    /// least [`TREND_MIN_FIXES`] fixes, its variance widened by `(1 + ρ)/(1 − ρ)` for the lag-one
    /// correlation `ρ` of its time residuals (an AR(1) series carries that many times fewer
    /// independent fixes; Bartlett 1946).
    fn trend_significant(&self, f: &DescentFit) -> bool {
        let n = self.thin.len();
        if n < TREND_MIN_FIXES {
            return false;
        }
        let seabed = self.nominal.seabed_m;
        let r: Vec<f64> = self
            .thin
            .iter()
            .map(|p| p.t_s - f.time_s(&self.table, p.depth_m.min(seabed)))
            .collect();
        let mean = r.iter().sum::<f64>() / n as f64;
        let var: f64 = r.iter().map(|x| (x - mean) * (x - mean)).sum();
        let lag: f64 = r.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum();
        let rho = if var > 0.0 {
            (lag / var).clamp(0.0, 0.95)
        } else {
            0.0
        };
        let var_b = f.cov[1][1] * (1.0 + rho) / (1.0 - rho);
        var_b > 0.0 && f.b.abs() > TREND_Z * var_b.sqrt()
    }

    /// Gathers the fit set: at most [`MAX_FIT_POINTS`] kept fixes below [`MIN_FIT_DEPTH_M`],
    /// spread evenly over the dive; false when there are fewer than [`MIN_FIT_FIXES`].
    fn gather(&mut self) -> bool {
        let usable = self
            .kept
            .iter()
            .filter(|p| p.depth_m >= MIN_FIT_DEPTH_M)
            .count();
        if usable < MIN_FIT_FIXES {
            return false;
        }
        self.thin.clear();
        if usable > MAX_FIT_POINTS {
            // Spread MAX_FIT_POINTS over the kept fixes by time order, always with the last.
            let n = self.kept.len();
            let m = MAX_FIT_POINTS;
            for j in 0..m {
                let p = self.kept[(j * (n - 1)) / (m - 1)];
                if p.depth_m >= MIN_FIT_DEPTH_M {
                    self.thin.push(p);
                }
            }
        } else {
            let kept = &self.kept;
            self.thin.extend(
                kept.iter()
                    .filter(|p| p.depth_m >= MIN_FIT_DEPTH_M)
                    .copied(),
            );
        }
        true
    }

    /// Runs the filter from `prior` over the fit set (weights `v²/σ²`: a fix's depth noise
    /// over the fitted speed at its depth): the fit, its covariance scaled by the innovations'
    /// χ² per fix when above 1, and the RMS depth residual, m; `None` when the scale leaves
    /// (0.05, 20].
    fn filter(&self, prior: DescentFit) -> Option<(DescentFit, f64)> {
        let seabed = self.nominal.seabed_m;
        let mut weights_from = prior;
        let mut f = prior;
        let mut chi = 0.0;
        // Twice: the second pass weighs every fix by the speeds of the first pass's fit.
        for _ in 0..2 {
            f = prior;
            chi = 0.0;
            for p in &self.thin {
                let z = p.depth_m.min(seabed);
                let sigma = p.sigma_m / self.speed_of(&weights_from, z).max(0.02);
                chi += f.update(&self.table, z, p.t_s, sigma);
            }
            weights_from = f;
        }
        let m = self.thin.len();
        let scale = (chi / m.max(1) as f64).max(1.0);
        for row in &mut f.cov {
            for c in row.iter_mut() {
                *c *= scale;
            }
        }
        if !(f.a.is_finite() && f.a > 0.05 && f.a <= 20.0 && f.b.is_finite() && f.w.is_finite()) {
            return None;
        }
        let mut ss = 0.0;
        for p in &self.thin {
            let z = p.depth_m.min(seabed);
            let r = p.t_s - f.time_s(&self.table, z);
            let v = self.speed_of(&f, z);
            ss += (v * r) * (v * r);
        }
        Some((f, (ss / m.max(1) as f64).sqrt()))
    }

    /// The landing time's standard deviation, s: the fit's and a fix's noise at the seabed.
    pub(super) fn landing_sd_s(&self) -> f64 {
        let seabed = self.nominal.seabed_m;
        let v_land = self.fitted_speed_m_s(seabed);
        let noise = noise_floor_m(seabed) / v_land.max(1e-3);
        self.fit.sd_s(&self.table, seabed).hypot(noise)
    }

    /// The fitted landing time, s.
    pub(super) fn fitted_landing_s(&self) -> f64 {
        self.fit.time_s(&self.table, self.nominal.seabed_m)
    }

    /// The fitted time to `depth_m`, s.
    pub(super) fn fitted_time_s(&self, depth_m: f64) -> f64 {
        self.fit.time_s(&self.table, depth_m)
    }

    /// The landing time of each fit ([`FIT_NAMES`]), s: what the estimate would say with it.
    pub fn landing_by_fit_s(&self) -> [f64; 3] {
        let seabed = self.nominal.seabed_m;
        self.selection.fits.map(|f| f.time_s(&self.table, seabed))
    }

    /// The fitted landing time over the mission's, when the one-scale fit has left the
    /// mission's own p5–p95 (the model and the sea disagree).
    pub fn mismatch_ratio(&self) -> Option<f64> {
        let t = self.fitted_landing_s();
        (self.selection.mismatch && t > 0.0).then(|| t / self.nominal.landing_s)
    }

    /// The fit in use ([`FIT_NAMES`]).
    pub fn fit_name(&self) -> &'static str {
        FIT_NAMES[self.selection.chosen]
    }

    /// The fitted speed at `depth_m`, m/s.
    pub(super) fn fitted_speed_m_s(&self, depth_m: f64) -> f64 {
        self.speed_of(&self.fit, depth_m)
    }

    /// The speed of fit `f` at `depth_m`, m/s.
    fn speed_of(&self, f: &DescentFit, depth_m: f64) -> f64 {
        match f.shape {
            Shape::Mission => {
                let (a0, _) = self.table.at(depth_m);
                let v0 = self.nominal.at(a0).1;
                let u = (depth_m / self.nominal.seabed_m).clamp(0.0, 1.0);
                v0 / (f.a - f.b * u).max(1e-3)
            }
            Shape::Steady { s_per_m } => 1.0 / (f.a * s_per_m).max(1e-6),
        }
    }
}
