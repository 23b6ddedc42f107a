//! Levenberg–Marquardt on the depth residuals of every dive, with a central-difference
//! Jacobian; the parameters as fit coordinates (logarithms of scales relative to their start,
//! the weight trim in kg as it is).

use nalgebra::{DMatrix, DVector};

use super::{
    COST_TOLERANCE, Dive, FitError, FitKind, JACOBIAN_STEP, Parameter, STEP_TOLERANCE,
    TRIM_JACOBIAN_STEP_KG, Why, compare,
};
use crate::mission::Mission;
use crate::physics::Model;

/// What is fitted: the mission, its model, the dives, the fit and its starting values.
pub(super) struct Problem<'a> {
    pub mission: &'a Mission,
    pub base_model: &'a Model,
    pub dives: &'a [Dive<'a>],
    pub fit: FitKind,
    pub p0: &'a [f64],
}

impl Problem<'_> {
    fn residuals(&self, x: &DVector<f64>) -> Option<DVector<f64>> {
        residuals(
            self.mission,
            self.base_model,
            self.dives,
            self.fit,
            self.p0,
            x,
        )
    }
}

/// A converged fit: coordinates, residuals, cost, iterations and the Jacobian at the fit with
/// its at-the-limit flags.
pub(super) struct Solved {
    pub x: DVector<f64>,
    pub cost: f64,
    pub iterations: usize,
    pub jacobian: DMatrix<f64>,
    pub at_limit: Vec<bool>,
}

/// Runs Levenberg–Marquardt from `x = 0` (the starting values) for at most `max_iterations`;
/// refuses a fit that does not converge or cannot be evaluated. `fixes` counts the residuals.
pub(super) fn levenberg_marquardt(
    problem: &Problem<'_>,
    max_iterations: usize,
    fixes: usize,
    why: &Why<'_>,
) -> Result<Solved, FitError> {
    let n_par = problem.p0.len();
    let res = |x: &DVector<f64>| problem.residuals(x);
    let steps = jacobian_steps(problem.fit);
    let mut x = DVector::from_element(n_par, 0.0);
    let mut r = res(&x)
        .ok_or_else(|| why.not_converged(0, "the starting values are not physical".into()))?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut jac = jacobian(&res, &x, &r, &steps).map(|j| j.0).ok_or_else(|| {
        why.not_converged(
            0,
            "the model cannot be evaluated near the starting values".into(),
        )
    })?;
    let mut converged = false;
    while iterations < max_iterations {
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
                let small_step = step
                    .iter()
                    .zip(&steps)
                    .all(|(s, h)| s.abs() <= STEP_TOLERANCE * h / JACOBIAN_STEP);
                x = trial;
                r = rt;
                cost = new_cost;
                lambda = (lambda / 3.0).max(1e-12);
                if small_gain || small_step {
                    converged = true;
                    break;
                }
                jac = jacobian(&res, &x, &r, &steps).map(|j| j.0).ok_or_else(|| {
                    why.not_converged(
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
        return Err(why.not_converged(
            iterations,
            format!(
                "the cost was still falling; RMS {:.1} m",
                (cost / fixes as f64).sqrt()
            ),
        ));
    }
    let (jacobian, at_limit) = jacobian(&res, &x, &r, &steps).ok_or_else(|| {
        why.not_converged(
            iterations,
            "the model cannot be evaluated at the fit".into(),
        )
    })?;
    Ok(Solved {
        x,
        cost,
        iterations,
        jacobian,
        at_limit,
    })
}

/// The fitted value of `p` at coordinate `x` from start `p0`, rounded as it is reported.
pub(super) fn fitted_value(p: Parameter, p0: f64, x: f64) -> f64 {
    p.round(value_of(p, p0, x))
}

/// The value of parameter `p` at fit coordinate `x` from start `p0`.
pub(super) fn value_of(p: Parameter, p0: f64, x: f64) -> f64 {
    if p.multiplicative() {
        p0 * x.exp()
    } else {
        p0 + x
    }
}

/// The mission with the fitted parameters at coordinates `x` (starts `p0`).
fn with_parameters(base: &Mission, fit: FitKind, p0: &[f64], x: &DVector<f64>) -> Mission {
    let mut m = base.clone();
    for (i, p) in fit.fitted().iter().enumerate() {
        p.set(&mut m, value_of(*p, p0[i], x[i]));
    }
    m
}

/// Residuals model − log at the fixes of every dive, m; `None` when the parameters are not
/// physical.
fn residuals(
    base: &Mission,
    base_model: &Model,
    dives: &[Dive<'_>],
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
    let trial = base_model.with_mission(&m);
    let mut out = Vec::with_capacity(dives.iter().map(|d| d.log.points.len()).sum());
    for d in dives {
        let model = compare::model_depths_in(&trial, &d.design, d.depth_m, d.log);
        out.extend(model.iter().zip(&d.log.points).map(|(z, p)| z - p.depth_m));
    }
    if out.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(DVector::from_vec(out))
}

/// The correlation of a two-parameter fit at its starting values (for the message refusing it):
/// `None` when it cannot be evaluated.
pub(super) fn correlation_probe(
    mission: &Mission,
    base_model: &Model,
    dives: &[Dive<'_>],
    fit: FitKind,
) -> Option<f64> {
    let p0: Vec<f64> = fit.fitted().iter().map(|p| p.get(mission)).collect();
    let steps = jacobian_steps(fit);
    let res = |x: &DVector<f64>| residuals(mission, base_model, dives, fit, &p0, x);
    let x = DVector::from_element(p0.len(), 0.0);
    let r = res(&x)?;
    let (jac, _) = jacobian(&res, &x, &r, &steps)?;
    let inverse = (jac.transpose() * &jac).try_inverse()?;
    let rho = inverse[(0, 1)] / (inverse[(0, 0)] * inverse[(1, 1)]).sqrt();
    rho.is_finite().then_some(rho)
}

/// Central-difference Jacobian of `res` at `x` (steps `steps` per coordinate), one-sided where a
/// probe leaves the physical range, with a flag per parameter saying it did (the parameter sits
/// at the edge of its allowed range); `None` if the model cannot be evaluated on either side.
fn jacobian(
    res: &impl Fn(&DVector<f64>) -> Option<DVector<f64>>,
    x: &DVector<f64>,
    r: &DVector<f64>,
    steps: &[f64],
) -> Option<(DMatrix<f64>, Vec<bool>)> {
    let mut j = DMatrix::zeros(r.len(), x.len());
    let mut at_limit = vec![false; x.len()];
    for k in 0..x.len() {
        let h = steps[k];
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

/// The finite-difference step of each parameter `fit` fits: [`JACOBIAN_STEP`] for a
/// multiplicative parameter (a scale), [`TRIM_JACOBIAN_STEP_KG`] for the weight trim (kg).
fn jacobian_steps(fit: FitKind) -> Vec<f64> {
    fit.fitted()
        .iter()
        .map(|p| {
            if p.multiplicative() {
                JACOBIAN_STEP
            } else {
                TRIM_JACOBIAN_STEP_KG
            }
        })
        .collect()
}
