//! Calibration from dive logs: a least-squares fit of the drag scale, a net-weight trim (and
//! optionally the added mass) that makes the model's depth match one or several logs at every
//! logged time.
//!
//! The fit is Levenberg–Marquardt on the residuals `model depth − logged depth` at the fixes of
//! every dive (each dive simulated with its own design and depth), with a central-difference
//! Jacobian. The drag scale and the added mass are fitted as logarithms relative to their
//! starting values, so they stay positive; the weight trim (kg, either sign) is fitted as it is.
//!
//! The fit is refused (never silently returned) when it does not converge within
//! [`MAX_ITERATIONS`], when the normal matrix, normalised to unit diagonal, has a condition
//! number above [`MAX_CONDITION`], when two fitted parameters are correlated beyond
//! [`MAX_CORRELATION`] (the logs cannot tell them apart), when a parameter's standard error
//! exceeds [`MAX_RELATIVE_STD_ERROR`] of its scale, or when a fitted value is not physical.
//!
//! **Drag against weight.** At steady speed `v = sqrt(g·W/D_q)`, so one dive at one net weight
//! shows only the ratio W/D_q: a drag scale `s` and a trim `ΔW` that keep `(W + ΔW)/s` fixed
//! predict the same descent (through a water column almost the same: W changes a little with
//! depth). Dives at two or more net weights (another ballast mass) break the tie, since the
//! trim shifts every dive's weight by the same kilograms while the drag scale stretches them
//! in proportion (DESIGN.md §2, error 2).

mod judge;
mod solve;

use super::compare::{self, Comparison};
use crate::divelog::DiveLog;
pub use crate::mission::schema::FitKind;
use crate::mission::{Design, Mission};
use crate::physics::Model;

/// Most Levenberg–Marquardt iterations before the fit is declared non-converging.
pub const MAX_ITERATIONS: usize = 100;

/// Largest accepted condition number of the normal matrix JᵀJ scaled to unit diagonal.
pub const MAX_CONDITION: f64 = 1e10;

/// Largest accepted |correlation| between two fitted parameters. Above it the logs determine
/// only a combination of them (for drag and weight: one dive at one net weight).
pub const MAX_CORRELATION: f64 = 0.98;

/// Largest accepted standard error of a fitted parameter, as a fraction of its value (for the
/// weight trim: of the larger of the trim and the design's net weight).
pub const MAX_RELATIVE_STD_ERROR: f64 = 0.5;

/// Step of the central-difference Jacobian in the log-parameters (a relative step).
const JACOBIAN_STEP: f64 = 1e-4;

/// Step of the central-difference Jacobian in the weight trim, kg.
const TRIM_JACOBIAN_STEP_KG: f64 = 0.02;

/// Converged when an iteration lowers the cost by less than this fraction and the step is small.
const COST_TOLERANCE: f64 = 1e-12;

/// Converged when every log-parameter moves less than this in an accepted step (the trim:
/// this many kg times 100).
const STEP_TOLERANCE: f64 = 1e-9;

/// Significant digits the fitted values are rounded to before they are written and judged, so a
/// calibrated file is the same on every machine and the "after" figures describe that file.
pub const SIGNIFICANT_DIGITS: i32 = 4;

/// The weight trim is rounded to this many kg (a tenth of a kilogram is below any deck scale).
pub const TRIM_RESOLUTION_KG: f64 = 0.1;

/// One fitted parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// `drag.scale`, dimensionless.
    DragScale,
    /// `lander.added_mass_kg`, kg.
    AddedMass,
    /// `lander.weight_trim_kg`, kg.
    WeightTrim,
}

impl Parameter {
    /// Name in words.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::DragScale => "drag scale",
            Parameter::AddedMass => "added mass",
            Parameter::WeightTrim => "weight trim",
        }
    }

    /// The mission key it sets.
    pub fn key(self) -> &'static str {
        match self {
            Parameter::DragScale => "drag.scale",
            Parameter::AddedMass => "lander.added_mass_kg",
            Parameter::WeightTrim => "lander.weight_trim_kg",
        }
    }

    /// Unit suffix for printing (` kg` or nothing).
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::DragScale => "",
            Parameter::AddedMass | Parameter::WeightTrim => " kg",
        }
    }

    /// The value in `mission`.
    pub fn get(self, mission: &Mission) -> f64 {
        match self {
            Parameter::DragScale => mission.drag.scale,
            Parameter::AddedMass => mission.lander.added_mass_kg,
            Parameter::WeightTrim => mission.lander.weight_trim_kg,
        }
    }

    /// Sets the value in `mission`.
    pub fn set(self, mission: &mut Mission, value: f64) {
        match self {
            Parameter::DragScale => mission.drag.scale = value,
            Parameter::AddedMass => mission.lander.added_mass_kg = value,
            Parameter::WeightTrim => mission.lander.weight_trim_kg = value,
        }
    }

    /// Whether it is fitted as a logarithm (positive, multiplicative) or as it is (the trim).
    fn multiplicative(self) -> bool {
        !matches!(self, Parameter::WeightTrim)
    }

    /// The fitted value as written: 4 significant digits, the trim to 0.1 kg.
    pub fn round(self, value: f64) -> f64 {
        match self {
            Parameter::WeightTrim => {
                let r = (value / TRIM_RESOLUTION_KG).round() * TRIM_RESOLUTION_KG;
                // One decimal, printed plainly (and never -0).
                let r = (r * 10.0).round() / 10.0;
                if r == 0.0 { 0.0 } else { r }
            }
            _ => round_significant(value, SIGNIFICANT_DIGITS),
        }
    }

    /// What a log must hold for this parameter to show.
    fn hint(self) -> &'static str {
        match self {
            Parameter::DragScale => " (does the log belong to this design and site depth?)",
            Parameter::AddedMass => {
                "; the added mass shows only while the lander accelerates, in the first seconds, \
                 so a log needs fixes there"
            }
            Parameter::WeightTrim => " (does the log belong to this design and site depth?)",
        }
    }
}

impl FitKind {
    /// The parameters fitted, in order.
    pub fn fitted(self) -> &'static [Parameter] {
        match self {
            FitKind::Drag => &[Parameter::DragScale],
            FitKind::WeightTrim => &[Parameter::WeightTrim],
            FitKind::DragWeightTrim => &[Parameter::DragScale, Parameter::WeightTrim],
            FitKind::DragAddedMass => &[Parameter::DragScale, Parameter::AddedMass],
        }
    }

    /// Number of parameters fitted.
    pub fn parameters(self) -> usize {
        self.fitted().len()
    }
}

/// Why a calibration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Not enough fixes for the parameters.
    #[error("{log} has {fixes} fixes; fitting {fit} needs at least {needed}")]
    TooFewPoints {
        /// The log(s).
        log: String,
        /// What was fitted.
        fit: &'static str,
        /// Fixes in the log(s).
        fixes: usize,
        /// Fixes needed.
        needed: usize,
    },
    /// No dive to fit.
    #[error("no dive log to fit")]
    NoLogs,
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
        /// The log(s).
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
        /// The log(s).
        log: String,
        /// What was fitted.
        fit: &'static str,
        /// Why, in words.
        reason: String,
    },
}

/// One logged dive: the design it was made with, the water depth and its log.
#[derive(Debug, Clone, Copy)]
pub struct Dive<'a> {
    /// The design the log was recorded with.
    pub design: Design,
    /// Water depth of the dive, m.
    pub depth_m: f64,
    /// The log.
    pub log: &'a DiveLog,
}

/// One dive's figures before and after a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct DiveFit {
    /// The design the log was recorded with.
    pub design: Design,
    /// Water depth of the dive, m.
    pub depth_m: f64,
    /// The model against the log before calibration.
    pub before: Comparison,
    /// The calibrated model against the log.
    pub after: Comparison,
}

/// A finished calibration: the fitted values, the figures before and after, and the mission with
/// the fitted values in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// What was fitted.
    pub fit: FitKind,
    /// The log's name (several joined with `+`).
    pub log: String,
    /// Drag scale before, dimensionless.
    pub drag_scale_before: f64,
    /// Fitted drag scale, rounded to [`SIGNIFICANT_DIGITS`] (unchanged when not fitted).
    pub drag_scale: f64,
    /// Added mass before, kg.
    pub added_mass_before_kg: f64,
    /// Added mass after (fitted, rounded; unchanged when not fitted), kg.
    pub added_mass_kg: f64,
    /// Weight trim before, kg.
    pub weight_trim_before_kg: f64,
    /// Weight trim after (fitted, rounded to [`TRIM_RESOLUTION_KG`]; unchanged when not
    /// fitted), kg.
    pub weight_trim_kg: f64,
    /// Standard error of each fitted parameter, in [`FitKind::fitted`] order, in its unit.
    pub std_errors: Vec<f64>,
    /// Correlation between the two fitted parameters (a two-parameter fit), from the covariance
    /// σ²·(JᵀJ)⁻¹.
    pub correlation: Option<f64>,
    /// Condition number of JᵀJ scaled to unit diagonal.
    pub condition_number: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// The first dive's model against its log before calibration.
    pub before: Comparison,
    /// The first dive's calibrated model against its log.
    pub after: Comparison,
    /// Every dive, before and after (the first is `before`/`after`).
    pub dives: Vec<DiveFit>,
    /// The calibrated mission (the input with the fitted values; no provenance table, which
    /// [`super::calibrated_text`] adds to the file).
    pub mission: Mission,
}

impl Calibration {
    /// RMS error before over every fix of every dive, m.
    pub fn rms_before_m(&self) -> f64 {
        compare::rms(
            self.dives
                .iter()
                .flat_map(|d| d.before.fixes.iter().map(|f| f.error_m)),
        )
    }

    /// RMS error after over every fix of every dive, m.
    pub fn rms_after_m(&self) -> f64 {
        compare::rms(
            self.dives
                .iter()
                .flat_map(|d| d.after.fixes.iter().map(|f| f.error_m)),
        )
    }

    /// Fixes fitted, over every dive.
    pub fn fixes(&self) -> usize {
        self.dives.iter().map(|d| d.before.fixes.len()).sum()
    }

    /// The fitted value of `p` (as written).
    pub fn value(&self, p: Parameter) -> f64 {
        p.get(&self.mission)
    }

    /// The standard error of `p`, if it was fitted.
    pub fn std_error(&self, p: Parameter) -> Option<f64> {
        self.fit
            .fitted()
            .iter()
            .position(|q| *q == p)
            .and_then(|i| self.std_errors.get(i).copied())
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

/// Iteration settings of a calibration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    let dive = Dive {
        design: *design,
        depth_m,
        log,
    };
    calibrate_dives(mission, &[dive], fit, options)
}

/// The logs' names joined with `+`, for messages.
fn joined_names(dives: &[Dive<'_>]) -> String {
    dives
        .iter()
        .map(|d| d.log.name.as_str())
        .collect::<Vec<_>>()
        .join(" + ")
}

/// Distinct net weights among the dives, kg at the surface (two within 0.5 kg are one).
fn distinct_net_weights(model: &Model, dives: &[Dive<'_>]) -> Vec<f64> {
    let mut weights: Vec<f64> = Vec::new();
    for d in dives {
        let w = crate::physics::steady(model, &d.design, d.depth_m).net_weight_kg;
        if !weights.iter().any(|v| (v - w).abs() < 0.5) {
            weights.push(w);
        }
    }
    weights
}

/// Fits `fit` so that the model follows every dive in `dives` at once (each with its own design
/// and depth). Pure; a few dozen simulations per dive.
///
/// The steps: each dive compared before the fit, the fit refused when the dives cannot
/// determine it (too few fixes, one net weight for drag against trim), the starting values,
/// Levenberg–Marquardt ([`solve`]), the checks of what it found ([`judge`]), then every dive
/// compared again with the calibrated mission.
pub fn calibrate_dives(
    mission: &Mission,
    dives: &[Dive<'_>],
    fit: FitKind,
    options: FitOptions,
) -> Result<Calibration, super::CalibrationError> {
    let Some(first) = dives.first() else {
        return Err(FitError::NoLogs.into());
    };
    let names = joined_names(dives);
    let mut befores = Vec::with_capacity(dives.len());
    for d in dives {
        let before = compare::compare(mission, &d.design, d.depth_m, d.log, None)?;
        if before.model_terminal_velocity_m_s.is_none()
            && !fit.fitted().contains(&Parameter::WeightTrim)
        {
            return Err(FitError::DoesNotSink {
                log: d.log.name.clone(),
            }
            .into());
        }
        befores.push(before);
    }
    let fixes: usize = dives.iter().map(|d| d.log.points.len()).sum();
    let needed = fit.parameters() + 1;
    if fixes < needed {
        return Err(FitError::TooFewPoints {
            log: names,
            fit: fit.name(),
            fixes,
            needed,
        }
        .into());
    }
    let why = Why { names: &names, fit };
    let base_model = Model::new(mission);
    let weights = distinct_net_weights(&base_model, dives);
    if fit == FitKind::DragWeightTrim && weights.len() < 2 {
        // One net weight shows only W/D_q at steady speed: refuse before fitting, and say why.
        // (Through a water column W changes a little with depth, which the correlation test
        // of `judge` judges when the dives do differ.)
        let probe = solve::correlation_probe(mission, &base_model, dives, fit);
        return Err(why
            .ill(format!(
                "the drag scale and the weight trim cannot be told apart{}: {}",
                probe.map_or_else(String::new, |r| format!(" (correlation {r:+.4})")),
                two_weights_hint(&weights)
            ))
            .into());
    }
    let p0 = starting_values(mission, &befores[0], &first.design, fit);
    let problem = solve::Problem {
        mission,
        base_model: &base_model,
        dives,
        fit,
        p0: &p0,
    };
    let solved = solve::levenberg_marquardt(&problem, options.max_iterations, fixes, &why)?;
    let net_weight_kg = crate::physics::steady(&base_model, &first.design, first.depth_m)
        .net_weight_kg
        .abs();
    let judged = judge::judge(&solved, &p0, fit, fixes, net_weight_kg, &weights, &why)?;
    let params = fit.fitted();
    let mut calibrated = mission.clone();
    for (i, p) in params.iter().enumerate() {
        p.set(&mut calibrated, solve::fitted_value(*p, p0[i], solved.x[i]));
    }
    if let Err(e) = crate::mission::validate::mission(&calibrated) {
        return Err(why
            .ill(format!("the fitted mission is not valid: {e}"))
            .into());
    }
    let mut dive_fits = Vec::with_capacity(dives.len());
    for (d, before) in dives.iter().zip(befores) {
        let after = compare::compare(&calibrated, &d.design, d.depth_m, d.log, None)?;
        dive_fits.push(DiveFit {
            design: d.design,
            depth_m: d.depth_m,
            before,
            after,
        });
    }
    Ok(Calibration {
        fit,
        log: names.clone(),
        drag_scale_before: mission.drag.scale,
        drag_scale: calibrated.drag.scale,
        added_mass_before_kg: mission.lander.added_mass_kg,
        added_mass_kg: calibrated.lander.added_mass_kg,
        weight_trim_before_kg: mission.lander.weight_trim_kg,
        weight_trim_kg: calibrated.lander.weight_trim_kg,
        std_errors: judged.std_errors,
        correlation: judged.correlation,
        condition_number: judged.condition_number,
        iterations: solved.iterations,
        before: dive_fits[0].before.clone(),
        after: dive_fits[0].after.clone(),
        dives: dive_fits,
        mission: calibrated,
    })
}

/// Starting values: the drag scale matching the first dive's observed steady speed (a
/// drag-only fit whose match is a valid mission); the mission's trim and added mass (a zero
/// added mass cannot be scaled relatively: start from the rigid mass).
fn starting_values(
    mission: &Mission,
    first_before: &Comparison,
    first_design: &Design,
    fit: FitKind,
) -> Vec<f64> {
    fit.fitted()
        .iter()
        .map(|p| match p {
            Parameter::DragScale => first_before
                .steady_match_drag_scale
                .filter(|s| {
                    let mut trial = mission.clone();
                    trial.drag.scale = *s;
                    fit == FitKind::Drag && crate::mission::validate::mission(&trial).is_ok()
                })
                .unwrap_or(mission.drag.scale),
            Parameter::AddedMass => {
                if mission.lander.added_mass_kg > 0.0 {
                    mission.lander.added_mass_kg
                } else {
                    crate::physics::lander::rigid_body_mass_kg(mission, first_design)
                }
            }
            Parameter::WeightTrim => mission.lander.weight_trim_kg,
        })
        .collect()
}

/// What a refusal names: the logs and the fit.
struct Why<'a> {
    names: &'a str,
    fit: FitKind,
}

impl Why<'_> {
    /// The logs cannot determine the fit.
    fn ill(&self, reason: String) -> FitError {
        FitError::IllConditioned {
            log: self.names.to_string(),
            fit: self.fit.name(),
            reason,
        }
    }

    /// The iteration stopped without a fit after `iterations`.
    fn not_converged(&self, iterations: usize, reason: String) -> FitError {
        FitError::NotConverged {
            log: self.names.to_string(),
            fit: self.fit.name(),
            iterations,
            reason,
        }
    }
}

/// Why drag and trim cannot be told apart at these net weights, and what would separate them.
fn two_weights_hint(weights: &[f64]) -> String {
    format!(
        "{} at {}; a dive at another net weight (e.g. the same lander with 50 kg more or less \
         ballast) would separate them: give it with another --log",
        if weights.len() == 1 {
            "every dive is at one net weight".to_string()
        } else {
            "the dives' net weights differ too little to tell them apart".to_string()
        },
        weights
            .iter()
            .map(|w| format!("{w:.1} kg"))
            .collect::<Vec<_>>()
            .join(", ")
    )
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
            dive: Default::default(),
            points: times_s
                .iter()
                .map(|&t_s| LogPoint { t_s, depth_m: 0.0 })
                .collect(),
        };
        let depths = compare::model_depths_m(&m, &m.design, m.site.depth_m, &log);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        DiveLog {
            name: "synthetic".into(),
            dive: Default::default(),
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
            dive: Default::default(),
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
