//! Calibration from a dive log: a least-squares fit of the drag scale (and optionally the added
//! mass) that makes the model's depth match the log at every logged time.
//!
//! The fit is Levenberg–Marquardt on the residuals `model depth − logged depth` at the fixes,
//! with a central-difference Jacobian. The parameters are fitted as logarithms relative to their
//! starting values, so they stay positive and a drag scale near 1 and an added mass of thousands
//! of kg weigh alike. The fit is
//! refused (never silently returned) when it does not converge within [`MAX_ITERATIONS`], when
//! the normal matrix is numerically singular (condition number above [`MAX_CONDITION`]), when a
//! parameter's standard error exceeds [`MAX_RELATIVE_STD_ERROR`] of its value (the log does not
//! determine it), or when a fitted value is not physical.

use nalgebra::{DMatrix, DVector};

use super::compare::{self, Comparison};
use crate::divelog::DiveLog;
use crate::mission::{Design, Mission};

/// Most Levenberg–Marquardt iterations before the fit is declared non-converging.
pub const MAX_ITERATIONS: usize = 100;

/// Largest accepted condition number of the (relative) normal matrix JᵀJ.
pub const MAX_CONDITION: f64 = 1e10;

/// Largest accepted standard error of a fitted parameter, as a fraction of its value.
pub const MAX_RELATIVE_STD_ERROR: f64 = 0.5;

/// Step of the central-difference Jacobian in the log-parameters (a relative step).
const JACOBIAN_STEP: f64 = 1e-4;

/// Converged when an iteration lowers the cost by less than this fraction and the step is small.
const COST_TOLERANCE: f64 = 1e-12;

/// Converged when every log-parameter moves less than this in an accepted step.
const STEP_TOLERANCE: f64 = 1e-9;

/// Significant digits the fitted values are rounded to before they are written and judged, so a
/// calibrated file is the same on every machine and the "after" figures describe that file.
pub const SIGNIFICANT_DIGITS: i32 = 4;

/// What a calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitKind {
    /// Only the drag scale (`drag.scale`).
    #[default]
    Drag,
    /// The drag scale and the added mass (`lander.added_mass_kg`).
    DragAddedMass,
}

impl FitKind {
    /// The name used on the command line and in files: `drag` or `drag+added-mass`.
    pub fn name(self) -> &'static str {
        match self {
            FitKind::Drag => "drag",
            FitKind::DragAddedMass => "drag+added-mass",
        }
    }

    /// Number of parameters fitted.
    pub fn parameters(self) -> usize {
        match self {
            FitKind::Drag => 1,
            FitKind::DragAddedMass => 2,
        }
    }
}

impl std::str::FromStr for FitKind {
    type Err = String;

    /// Parses `drag` or `drag+added-mass`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "drag" => Ok(FitKind::Drag),
            "drag+added-mass" => Ok(FitKind::DragAddedMass),
            other => Err(format!(
                "`{other}`: allowed fits are drag and drag+added-mass"
            )),
        }
    }
}

/// Why a calibration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Not enough fixes for the parameters.
    #[error("{log} has {fixes} fixes; fitting {fit} needs at least {needed}")]
    TooFewPoints {
        /// The log.
        log: String,
        /// What was fitted.
        fit: &'static str,
        /// Fixes in the log.
        fixes: usize,
        /// Fixes needed.
        needed: usize,
    },
    /// The model does not sink, so no fit can make it follow the log.
    #[error("the mission's design does not sink, so its descent cannot be fitted to {log}")]
    DoesNotSink {
        /// The log.
        log: String,
    },
    /// The iteration did not converge.
    #[error(
        "the {fit} fit to {log} did not converge in {iterations} iterations ({reason}); nothing written"
    )]
    NotConverged {
        /// The log.
        log: String,
        /// What was fitted.
        fit: &'static str,
        /// Iterations made.
        iterations: usize,
        /// Why, in words.
        reason: String,
    },
    /// The data do not determine the parameters.
    #[error("the {fit} fit to {log} is ill-conditioned: {reason}; nothing written")]
    IllConditioned {
        /// The log.
        log: String,
        /// What was fitted.
        fit: &'static str,
        /// Why, in words.
        reason: String,
    },
}

/// A finished calibration: the fitted values, the figures before and after, and the mission with
/// the fitted values in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// What was fitted.
    pub fit: FitKind,
    /// The log's name.
    pub log: String,
    /// Drag scale before, dimensionless.
    pub drag_scale_before: f64,
    /// Fitted drag scale, rounded to [`SIGNIFICANT_DIGITS`], dimensionless.
    pub drag_scale: f64,
    /// Added mass before, kg.
    pub added_mass_before_kg: f64,
    /// Added mass after (fitted, rounded; unchanged for a drag-only fit), kg.
    pub added_mass_kg: f64,
    /// Standard error of each fitted parameter (drag scale; then added mass in kg).
    pub std_errors: Vec<f64>,
    /// Condition number of the relative normal matrix JᵀJ.
    pub condition_number: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// The model against the log before calibration.
    pub before: Comparison,
    /// The calibrated model against the log.
    pub after: Comparison,
    /// The calibrated mission (the input with the fitted values; no provenance table, which
    /// [`super::calibrated_text`] adds to the file).
    pub mission: Mission,
}

impl Calibration {
    /// RMS error before, m.
    pub fn rms_before_m(&self) -> f64 {
        self.before.rms_error_m
    }

    /// RMS error after, m.
    pub fn rms_after_m(&self) -> f64 {
        self.after.rms_error_m
    }
}

/// Rounds `x` to `digits` significant digits.
pub fn round_significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let magnitude = x.abs().log10().floor() as i32;
    let factor = 10f64.powi(digits - 1 - magnitude);
    (x * factor).round() / factor
}

/// The mission with parameters `p0·exp(x)` (x: logarithms relative to the starting values `p0`).
fn with_parameters(base: &Mission, fit: FitKind, p0: &[f64], x: &DVector<f64>) -> Mission {
    let mut m = base.clone();
    m.drag.scale = p0[0] * x[0].exp();
    if fit == FitKind::DragAddedMass {
        m.lander.added_mass_kg = p0[1] * x[1].exp();
    }
    m
}

/// Residuals model − log at the fixes, m; `None` when the parameters are not physical.
fn residuals(
    base: &Mission,
    design: &Design,
    depth_m: f64,
    log: &DiveLog,
    fit: FitKind,
    p0: &[f64],
    x: &DVector<f64>,
) -> Option<DVector<f64>> {
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let m = with_parameters(base, fit, p0, x);
    // A trial outside the mission's allowed ranges (e.g. drag.scale >= 100) is not physical.
    crate::mission::validate::mission(&m).ok()?;
    let model = compare::model_depths_m(&m, design, depth_m, log);
    Some(DVector::from_iterator(
        model.len(),
        model.iter().zip(&log.points).map(|(z, p)| z - p.depth_m),
    ))
}

/// Settings of the Levenberg–Marquardt iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Most iterations before the fit is declared non-converging.
    pub max_iterations: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_iterations: MAX_ITERATIONS,
        }
    }
}

/// Fits `fit` so that the model of `design` at `depth_m` follows `log`, starting from the
/// mission's values (the drag scale from the one matching the observed steady speed when the log
/// has a steady segment). Pure; a few dozen simulations.
pub fn calibrate(
    mission: &Mission,
    design: &Design,
    depth_m: f64,
    log: &DiveLog,
    fit: FitKind,
) -> Result<Calibration, super::CalibrationError> {
    calibrate_with(mission, design, depth_m, log, fit, FitOptions::default())
}

/// [`calibrate`] with explicit iteration settings.
pub fn calibrate_with(
    mission: &Mission,
    design: &Design,
    depth_m: f64,
    log: &DiveLog,
    fit: FitKind,
    options: FitOptions,
) -> Result<Calibration, super::CalibrationError> {
    let before = compare::compare(mission, design, depth_m, log, None)?;
    let fixes = log.points.len();
    let needed = fit.parameters() + 1;
    if fixes < needed {
        return Err(FitError::TooFewPoints {
            log: log.name.clone(),
            fit: fit.name(),
            fixes,
            needed,
        }
        .into());
    }
    if before.model_terminal_velocity_m_s.is_none() {
        return Err(FitError::DoesNotSink {
            log: log.name.clone(),
        }
        .into());
    }
    let scale0 = before
        .steady_match_drag_scale
        .filter(|s| {
            let mut trial = mission.clone();
            trial.drag.scale = *s;
            crate::mission::validate::mission(&trial).is_ok()
        })
        .unwrap_or(mission.drag.scale);
    let mut p0 = vec![scale0];
    if fit == FitKind::DragAddedMass {
        // A zero added mass cannot be scaled relatively; start such a fit from the rigid mass.
        let start = if mission.lander.added_mass_kg > 0.0 {
            mission.lander.added_mass_kg
        } else {
            crate::physics::lander::rigid_body_mass_kg(mission, design)
        };
        p0.push(start);
    }
    let n_par = p0.len();
    let res = |x: &DVector<f64>| residuals(mission, design, depth_m, log, fit, &p0, x);
    let not_converged = |iterations: usize, reason: String| FitError::NotConverged {
        log: log.name.clone(),
        fit: fit.name(),
        iterations,
        reason,
    };
    let mut x = DVector::from_element(n_par, 0.0);
    let mut r =
        res(&x).ok_or_else(|| not_converged(0, "the starting values are not physical".into()))?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut jac = jacobian(&res, &x, &r).map(|j| j.0).ok_or_else(|| {
        not_converged(
            0,
            "the model cannot be evaluated near the starting values".into(),
        )
    })?;
    let mut converged = false;
    while iterations < options.max_iterations {
        iterations += 1;
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let mut damped = jtj.clone();
        for i in 0..n_par {
            damped[(i, i)] += lambda * jtj[(i, i)].max(1e-12);
        }
        let Some(step) = damped.lu().solve(&(-&g)) else {
            lambda *= 10.0;
            continue;
        };
        let trial = &x + &step;
        match res(&trial) {
            Some(rt) if rt.norm_squared() <= cost => {
                let new_cost = rt.norm_squared();
                let small_gain = cost - new_cost <= COST_TOLERANCE * cost.max(1e-300);
                let small_step = step.amax() <= STEP_TOLERANCE;
                x = trial;
                r = rt;
                cost = new_cost;
                lambda = (lambda / 3.0).max(1e-12);
                if small_gain || small_step {
                    converged = true;
                    break;
                }
                jac = jacobian(&res, &x, &r).map(|j| j.0).ok_or_else(|| {
                    not_converged(
                        iterations,
                        "the model cannot be evaluated near the fit".into(),
                    )
                })?;
            }
            _ => {
                lambda *= 4.0;
                if lambda > 1e12 {
                    // No step in any direction lowers the cost: a (local) minimum.
                    converged = true;
                    break;
                }
            }
        }
    }
    if !converged {
        return Err(not_converged(
            iterations,
            format!(
                "the cost was still falling; RMS {:.1} m",
                (cost / fixes as f64).sqrt()
            ),
        )
        .into());
    }
    let (jac, at_limit) = jacobian(&res, &x, &r).ok_or_else(|| {
        not_converged(
            iterations,
            "the model cannot be evaluated at the fit".into(),
        )
    })?;
    let jtj = jac.transpose() * &jac;
    let ill = |reason: String| FitError::IllConditioned {
        log: log.name.clone(),
        fit: fit.name(),
        reason,
    };
    if let Some(k) = at_limit.iter().position(|l| *l) {
        let name = ["drag scale", "added mass"][k];
        return Err(ill(format!(
            "the {name} runs to the edge of its allowed range (fitted {}); the log does not look \
             like a descent of this design (RMS {:.1} m there)",
            round_significant(p0[k] * x[k].exp(), SIGNIFICANT_DIGITS),
            (cost / fixes as f64).sqrt()
        ))
        .into());
    }
    let hints = [
        " (does the log belong to this design and site depth?)",
        "; the added mass shows only while the lander accelerates, in the first seconds, so a log \
         needs fixes there",
    ];
    let norms: Vec<f64> = jac.column_iter().map(|c| c.norm()).collect();
    let largest = norms.iter().copied().fold(0.0_f64, f64::max);
    if let Some(k) = norms
        .iter()
        .position(|n| largest == 0.0 || *n <= 1e-6 * largest)
    {
        return Err(ill(format!(
            "the {} is not determined by this log: the depths at its fixes do not change with it \
             near the fit (fitted {}){}",
            ["drag scale", "added mass"][k],
            round_significant(p0[k] * x[k].exp(), SIGNIFICANT_DIGITS),
            hints[k]
        ))
        .into());
    }
    let eig = jtj.clone().symmetric_eigen();
    let (emin, emax) = eig
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), e| {
            (lo.min(*e), hi.max(*e))
        });
    let condition_number = if emin > 0.0 {
        emax / emin
    } else {
        f64::INFINITY
    };
    if condition_number.is_nan() || condition_number > MAX_CONDITION {
        return Err(ill(format!(
            "condition number {condition_number:.3e} exceeds {MAX_CONDITION:.0e}: the log cannot tell the parameters apart"
        ))
        .into());
    }
    let dof = fixes.saturating_sub(n_par).max(1) as f64;
    let sigma2 = cost / dof;
    let inverse = jtj
        .try_inverse()
        .ok_or_else(|| ill("the normal matrix is singular".into()))?;
    let names = [
        ("drag scale", "", ""),
        (
            "added mass",
            " kg",
            "; the added mass shows only while the lander accelerates, in the first seconds, so a log needs fixes there",
        ),
    ];
    let mut std_errors = Vec::with_capacity(n_par);
    for i in 0..n_par {
        let value = p0[i] * x[i].exp();
        // x is the logarithm of the parameter over its start: its error is the relative error.
        let rel = (sigma2 * inverse[(i, i)]).max(0.0).sqrt();
        if rel.is_nan() || rel > MAX_RELATIVE_STD_ERROR {
            let (name, unit, hint) = names[i];
            return Err(ill(format!(
                "the {name} is not determined by this log: fitted {} ± {}{unit}, a standard error above {:.0} % of the value{hint}",
                round_significant(value, SIGNIFICANT_DIGITS),
                round_significant(rel * value, 2),
                MAX_RELATIVE_STD_ERROR * 100.0
            ))
            .into());
        }
        std_errors.push(rel * value);
    }
    let drag_scale = round_significant(p0[0] * x[0].exp(), SIGNIFICANT_DIGITS);
    let added_mass_kg = if fit == FitKind::DragAddedMass {
        round_significant(p0[1] * x[1].exp(), SIGNIFICANT_DIGITS)
    } else {
        mission.lander.added_mass_kg
    };
    let mut calibrated = mission.clone();
    calibrated.drag.scale = drag_scale;
    calibrated.lander.added_mass_kg = added_mass_kg;
    if let Err(e) = crate::mission::validate::mission(&calibrated) {
        return Err(ill(format!("the fitted mission is not valid: {e}")).into());
    }
    let after = compare::compare(&calibrated, design, depth_m, log, None)?;
    Ok(Calibration {
        fit,
        log: log.name.clone(),
        drag_scale_before: mission.drag.scale,
        drag_scale,
        added_mass_before_kg: mission.lander.added_mass_kg,
        added_mass_kg,
        std_errors,
        condition_number,
        iterations,
        before,
        after,
        mission: calibrated,
    })
}

/// Central-difference Jacobian of `res` at `x` (relative parameters), one-sided where a probe
/// leaves the physical range, with a flag per parameter saying it did (the parameter sits at
/// the edge of its allowed range); `None` if the model cannot be evaluated on either side.
fn jacobian(
    res: &impl Fn(&DVector<f64>) -> Option<DVector<f64>>,
    x: &DVector<f64>,
    r: &DVector<f64>,
) -> Option<(DMatrix<f64>, Vec<bool>)> {
    let mut j = DMatrix::zeros(r.len(), x.len());
    let mut at_limit = vec![false; x.len()];
    for k in 0..x.len() {
        let h = JACOBIAN_STEP;
        let mut up = x.clone();
        up[k] += h;
        let mut down = x.clone();
        down[k] -= h;
        let column = match (res(&up), res(&down)) {
            (Some(ru), Some(rd)) => (ru - rd) / (2.0 * h),
            (Some(ru), None) => {
                at_limit[k] = true;
                (ru - r) / h
            }
            (None, Some(rd)) => {
                at_limit[k] = true;
                (r - rd) / h
            }
            (None, None) => return None,
        };
        j.set_column(k, &column);
    }
    Some((j, at_limit))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::divelog::{self, LogPoint, SEA_TRIAL_2021};
    use crate::mission::embedded;

    /// A log generated by the model itself with `scale` and `added_mass_kg`, at `times_s`, with
    /// seeded Gaussian-ish noise of `noise_m` (sum of uniforms, portable).
    fn synthetic(scale: f64, added_mass_kg: f64, times_s: &[f64], noise_m: f64) -> DiveLog {
        use rand::{RngExt, SeedableRng};
        let mut m = embedded();
        m.drag.scale = scale;
        m.lander.added_mass_kg = added_mass_kg;
        let log = DiveLog {
            name: "synthetic".into(),
            points: times_s
                .iter()
                .map(|&t_s| LogPoint { t_s, depth_m: 0.0 })
                .collect(),
        };
        let depths = compare::model_depths_m(&m, &m.design, m.site.depth_m, &log);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        DiveLog {
            name: "synthetic".into(),
            points: times_s
                .iter()
                .zip(depths)
                .map(|(&t_s, z)| {
                    let n: f64 = (0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0;
                    LogPoint {
                        t_s,
                        depth_m: (z + if t_s > 0.0 { noise_m * n } else { 0.0 }).max(0.0),
                    }
                })
                .collect(),
        }
    }

    #[test]
    fn recovers_a_known_drag_scale_exactly_and_with_noise() {
        let m = embedded();
        let times: Vec<f64> = (0..40).map(|i| f64::from(i) * 150.0).collect();
        let exact = calibrate(
            &m,
            &m.design,
            m.site.depth_m,
            &synthetic(0.6, 4103.5, &times, 0.0),
            FitKind::Drag,
        )
        .expect("fits");
        assert!(
            (exact.drag_scale - 0.6).abs() < 1e-4,
            "{}",
            exact.drag_scale
        );
        assert!(exact.rms_after_m() < 0.5, "{}", exact.rms_after_m());
        let noisy = calibrate(
            &m,
            &m.design,
            m.site.depth_m,
            &synthetic(0.6, 4103.5, &times, 20.0),
            FitKind::Drag,
        )
        .expect("fits");
        assert!(
            (noisy.drag_scale - 0.6).abs() < 0.01,
            "{}",
            noisy.drag_scale
        );
        assert!(noisy.rms_after_m() > 5.0 && noisy.rms_after_m() < 40.0);
    }

    #[test]
    fn recovers_drag_and_added_mass_from_a_dense_early_log() {
        let m = embedded();
        // One fix a second for the first minute shows the transient, then one every 5 min.
        let mut times: Vec<f64> = (0..60).map(f64::from).collect();
        times.extend((1..20).map(|i| f64::from(i) * 300.0));
        let log = synthetic(0.7, 3000.0, &times, 0.0);
        let c =
            calibrate(&m, &m.design, m.site.depth_m, &log, FitKind::DragAddedMass).expect("fits");
        assert!((c.drag_scale - 0.7).abs() < 1e-3, "{}", c.drag_scale);
        assert!(
            (c.added_mass_kg - 3000.0).abs() < 10.0,
            "{}",
            c.added_mass_kg
        );
        assert_eq!(c.std_errors.len(), 2);
    }

    #[test]
    fn sea_trial_drag_fit_cuts_the_rms_fivefold() {
        let m = embedded();
        let log = divelog::parse(SEA_TRIAL_2021, "sea-trial-2021.csv").unwrap();
        let c = calibrate(&m, &m.design, m.site.depth_m, &log, FitKind::Drag).expect("fits");
        assert!(
            (c.rms_before_m() - 830.0).abs() < 15.0,
            "{}",
            c.rms_before_m()
        );
        assert!(
            c.rms_after_m() * 5.0 <= c.rms_before_m(),
            "{} -> {}",
            c.rms_before_m(),
            c.rms_after_m()
        );
        assert!(c.drag_scale > 0.4 && c.drag_scale < 0.6, "{}", c.drag_scale);
        assert_eq!(c.mission.drag.scale, c.drag_scale);
        assert_eq!(c.added_mass_kg, m.lander.added_mass_kg);
        assert!(c.after.model_landing_min.unwrap() < c.before.model_landing_min.unwrap());
    }

    #[test]
    fn sea_trial_cannot_determine_the_added_mass() {
        let m = embedded();
        let log = divelog::parse(SEA_TRIAL_2021, "sea-trial-2021.csv").unwrap();
        let e = calibrate(&m, &m.design, m.site.depth_m, &log, FitKind::DragAddedMass).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("ill-conditioned") || text.contains("did not converge"),
            "{text}"
        );
    }

    #[test]
    fn a_fit_cut_short_is_refused_as_not_converged() {
        let m = embedded();
        let log = divelog::parse(SEA_TRIAL_2021, "sea-trial-2021.csv").unwrap();
        let e = calibrate_with(
            &m,
            &m.design,
            m.site.depth_m,
            &log,
            FitKind::Drag,
            FitOptions { max_iterations: 1 },
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("the drag fit to sea-trial-2021.csv did not converge in 1 iterations"),
            "{e}"
        );
    }

    #[test]
    fn too_few_points_and_names() {
        let m = embedded();
        let log = DiveLog {
            name: "two.csv".into(),
            points: vec![
                LogPoint {
                    t_s: 0.0,
                    depth_m: 0.0,
                },
                LogPoint {
                    t_s: 60.0,
                    depth_m: 40.0,
                },
            ],
        };
        let e = calibrate(&m, &m.design, m.site.depth_m, &log, FitKind::DragAddedMass).unwrap_err();
        assert_eq!(
            e.to_string(),
            "two.csv has 2 fixes; fitting drag+added-mass needs at least 3"
        );
        assert_eq!(
            "drag+added-mass".parse::<FitKind>(),
            Ok(FitKind::DragAddedMass)
        );
        assert!("mass".parse::<FitKind>().is_err());
        assert_eq!(round_significant(0.452_345, 4), 0.4523);
        assert_eq!(round_significant(4103.46, 4), 4103.0);
    }
}
