//! What a converged fit is worth: refused when a parameter runs to the edge of its range, is
//! not determined by the logs, when the normal matrix is ill-conditioned, when two parameters
//! are correlated beyond [`MAX_CORRELATION`] or a standard error is too large.

use nalgebra::DMatrix;

use super::solve::{Solved, fitted_value, value_of};
use super::{
    FitError, FitKind, MAX_CONDITION, MAX_CORRELATION, MAX_RELATIVE_STD_ERROR, Parameter, Why,
    round_significant, two_weights_hint,
};

/// The statistics of an accepted fit.
pub(super) struct Judged {
    /// Standard error of each fitted parameter, in its unit.
    pub std_errors: Vec<f64>,
    /// Correlation of the two parameters of a two-parameter fit.
    pub correlation: Option<f64>,
    /// Condition number of the normal matrix scaled to unit diagonal.
    pub condition_number: f64,
}

/// Judges the fit `solved` (starts `p0`, `fixes` residuals); `net_weight_kg` is the yardstick
/// of the weight trim's error, `weights` the dives' distinct net weights (for the hint).
pub(super) fn judge(
    solved: &Solved,
    p0: &[f64],
    fit: FitKind,
    fixes: usize,
    net_weight_kg: f64,
    weights: &[f64],
    why: &Why<'_>,
) -> Result<Judged, FitError> {
    let (jac, x, cost) = (&solved.jacobian, &solved.x, solved.cost);
    let n_par = p0.len();
    let params = fit.fitted();
    let fitted = |k: usize| fitted_value(params[k], p0[k], x[k]);
    if let Some(k) = solved.at_limit.iter().position(|l| *l) {
        return Err(why.ill(format!(
            "the {} runs to the edge of its allowed range (fitted {}{}); the log does not look \
             like a descent of this design (RMS {:.1} m there)",
            params[k].name(),
            fitted(k),
            params[k].unit(),
            (cost / fixes as f64).sqrt()
        )));
    }
    let norms: Vec<f64> = jac.column_iter().map(|c| c.norm()).collect();
    let largest = norms.iter().copied().fold(0.0_f64, f64::max);
    if let Some(k) = norms
        .iter()
        .position(|n| largest == 0.0 || *n <= 1e-6 * largest)
    {
        return Err(why.ill(format!(
            "the {} is not determined by this log: the depths at its fixes do not change with it \
             near the fit (fitted {}{}){}",
            params[k].name(),
            fitted(k),
            params[k].unit(),
            params[k].hint()
        )));
    }
    let jtj = jac.transpose() * jac;
    // Scaled to unit diagonal, the normal matrix's conditioning does not depend on the units
    // (log-scale against kilograms); for two parameters it is (1 + |r|)/(1 − |r|).
    let scale: Vec<f64> = (0..n_par).map(|i| jtj[(i, i)].sqrt()).collect();
    let normalised = DMatrix::from_fn(n_par, n_par, |i, j| jtj[(i, j)] / (scale[i] * scale[j]));
    let eig = normalised.symmetric_eigen();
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
        return Err(why.ill(format!(
            "condition number {condition_number:.3e} exceeds {MAX_CONDITION:.0e}: the log cannot tell the parameters apart"
        )));
    }
    let dof = fixes.saturating_sub(n_par).max(1) as f64;
    let sigma2 = cost / dof;
    let inverse = jtj
        .try_inverse()
        .ok_or_else(|| why.ill("the normal matrix is singular".into()))?;
    let correlation = (n_par == 2).then(|| {
        let r = inverse[(0, 1)] / (inverse[(0, 0)] * inverse[(1, 1)]).sqrt();
        r.clamp(-1.0, 1.0)
    });
    if let Some(rho) = correlation
        && (rho.is_nan() || rho.abs() > MAX_CORRELATION)
    {
        let hint = if params.contains(&Parameter::WeightTrim) {
            two_weights_hint(weights)
        } else {
            Parameter::AddedMass
                .hint()
                .trim_start_matches("; ")
                .to_string()
        };
        return Err(why.ill(format!(
            "the {} and the {} are correlated {rho:+.4} (more than ±{MAX_CORRELATION}): the logs \
             determine only a combination of them; {hint}",
            params[0].name(),
            params[1].name(),
        )));
    }
    let mut std_errors = Vec::with_capacity(n_par);
    for (i, p) in params.iter().enumerate() {
        let value = value_of(*p, p0[i], x[i]);
        let se_x = (sigma2 * inverse[(i, i)]).max(0.0).sqrt();
        // For a log-parameter x's error is the relative error; the trim's is in kg, judged
        // against the net weight it corrects.
        let (se, yardstick) = if p.multiplicative() {
            (se_x * value, value.abs())
        } else {
            (se_x, value.abs().max(net_weight_kg))
        };
        if se.is_nan() || se > MAX_RELATIVE_STD_ERROR * yardstick {
            return Err(why.ill(format!(
                "the {} is not determined by this log: fitted {} ± {}{}, a standard error above {:.0} % of {}{}",
                p.name(),
                p.round(value),
                round_significant(se, 2),
                p.unit(),
                MAX_RELATIVE_STD_ERROR * 100.0,
                if p.multiplicative() { "the value" } else { "the net weight" },
                p.hint()
            )));
        }
        std_errors.push(se);
    }
    Ok(Judged {
        std_errors,
        correlation,
        condition_number,
    })
}
