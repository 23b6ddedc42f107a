//! The ascent, refitted as the descent is: the mission's ascent ([`NominalAscent`]) is the
//! prior, the rising fixes the data.
//!
//! **Lift-off.** After the touchdown, the last [`LIFTOFF_FIXES`] accepted fixes all above the
//! bottom by more than three standard deviations of a fix there ([`noise_floor_m`]), the
//! newest the shallowest, show the lander has left the seabed.
//!
//! **The fit.** The depth after lift-off at `t0` is `z(t) = bottom − h₀(k·(t − t0))`, with `h₀`
//! the nominal height risen: an ascent at `k` times the planned speed (a drag scaled by `1/k²`),
//! exact for the steady rise. Both `k` (the `ascent_scale`) and `t0` are fitted by weighted
//! Gauss–Newton (weights 1/σ², at most [`MAX_ITERATIONS`] steps, on at most
//! [`MAX_FIT_POINTS`] rising fixes spread over the ascent), `t0` kept between the last fix on
//! the bottom and the first rising one. The surfacing time is `t0 + T₀/k` with `T₀` the nominal
//! ascent time; its standard deviation from the fit's covariance (χ²-scaled, at least 1),
//! p5 and p95 at ±1.645 σ.

use super::nominal::NominalAscent;
use super::track::noise_floor_m;

/// Rising fixes in a row that declare the lift-off.
pub const LIFTOFF_FIXES: usize = 3;
/// Most Gauss–Newton steps per refit.
pub const MAX_ITERATIONS: usize = 8;
/// Most rising fixes a refit uses.
pub const MAX_FIT_POINTS: usize = 200;

/// One rising fix for the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rising {
    /// Time since the drop, s.
    pub t_s: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// 1 σ, m.
    pub sigma_m: f64,
}

/// The fitted ascent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AscentFit {
    /// Speed over the planned speed.
    pub k: f64,
    /// Lift-off time since the drop, s.
    pub t0_s: f64,
    /// Covariance of (k, t0): kk, kt, tt.
    pub cov: [f64; 3],
    /// RMS depth residual, m.
    pub rms_m: f64,
    /// Fixes fitted.
    pub n: usize,
}

impl AscentFit {
    /// Surfacing time since the drop and its standard deviation, s.
    pub fn surfacing_s(&self, nominal: &NominalAscent) -> (f64, f64) {
        let t = self.t0_s + nominal.surface_s / self.k;
        let dk = -nominal.surface_s / (self.k * self.k);
        let var = dk * dk * self.cov[0] + 2.0 * dk * self.cov[1] + self.cov[2];
        (t, var.max(0.0).sqrt())
    }

    /// Depth predicted at `t_s` since the drop from a bottom at `bottom_m`, m.
    pub fn depth_at(&self, nominal: &NominalAscent, bottom_m: f64, t_s: f64) -> f64 {
        (bottom_m - nominal.at(self.k * (t_s - self.t0_s)).0).max(0.0)
    }
}

/// Whether `recent` (the newest accepted fixes, oldest first) show a lift-off from `bottom_m`.
pub fn lifted_off(recent: &[(f64, f64)], bottom_m: f64) -> bool {
    if recent.len() < LIFTOFF_FIXES {
        return false;
    }
    let tail = &recent[recent.len() - LIFTOFF_FIXES..];
    let limit = bottom_m - 3.0 * noise_floor_m(bottom_m);
    let shallowest = tail.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    tail.iter().all(|p| p.1 < limit) && tail.last().is_some_and(|p| p.1 <= shallowest)
}

/// Fits the ascent to `rising` (time order) from `bottom_m`, lift-off between `t0_min` and
/// `t0_max`, warm-started at `start` (k, t0). `None` with fewer than two fixes.
pub fn fit(
    nominal: &NominalAscent,
    bottom_m: f64,
    rising: &[Rising],
    (t0_min, t0_max): (f64, f64),
    start: (f64, f64),
) -> Option<AscentFit> {
    if rising.len() < 2 {
        return None;
    }
    let step = rising.len().div_ceil(MAX_FIT_POINTS).max(1);
    let pts: Vec<Rising> = rising
        .iter()
        .step_by(step)
        .chain(rising.last())
        .copied()
        .collect();
    let (mut k, mut t0) = (start.0.clamp(0.1, 10.0), start.1.clamp(t0_min, t0_max));
    let mut normal = [0.0; 3];
    let mut cost = 0.0;
    for _ in 0..MAX_ITERATIONS {
        let (mut g0, mut g1, mut h00, mut h01, mut h11, mut c) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for p in &pts {
            let dt = (p.t_s - t0).max(0.0);
            let (h, v) = nominal.at(k * dt);
            let r = bottom_m - h - p.depth_m;
            let w = 1.0 / (p.sigma_m * p.sigma_m);
            // ∂r/∂k = −v·dt, ∂r/∂t0 = v·k.
            let (j0, j1) = (-v * dt, v * k);
            g0 += w * j0 * r;
            g1 += w * j1 * r;
            h00 += w * j0 * j0;
            h01 += w * j0 * j1;
            h11 += w * j1 * j1;
            c += w * r * r;
        }
        normal = [h00, h01, h11];
        cost = c;
        let det = h00 * h11 - h01 * h01;
        if !(det.is_finite() && det > 0.0) {
            // Not enough spread for two parameters: fit the speed alone.
            if h00 <= 0.0 || h00.is_nan() {
                return None;
            }
            let next = (k - g0 / h00).clamp(0.1, 10.0);
            let done = (next - k).abs() <= 1e-9 * k;
            k = next;
            if done {
                break;
            }
            continue;
        }
        let dk = -(h11 * g0 - h01 * g1) / det;
        let dt0 = -(h00 * g1 - h01 * g0) / det;
        let nk = (k + dk).clamp(0.1, 10.0);
        let nt = (t0 + dt0).clamp(t0_min, t0_max);
        let done = (nk - k).abs() <= 1e-9 * k && (nt - t0).abs() <= 1e-6;
        k = nk;
        t0 = nt;
        if done {
            break;
        }
    }
    let dof = pts.len().saturating_sub(2).max(1) as f64;
    let chi2 = (cost / dof).max(1.0);
    let det = normal[0] * normal[2] - normal[1] * normal[1];
    let cov = if det.is_finite() && det > 0.0 {
        [
            chi2 * normal[2] / det,
            -chi2 * normal[1] / det,
            chi2 * normal[0] / det,
        ]
    } else if normal[0] > 0.0 {
        let w = (t0_max - t0_min) / 12f64.sqrt();
        [chi2 / normal[0], 0.0, w * w]
    } else {
        return None;
    };
    let ss: f64 = pts
        .iter()
        .map(|p| {
            let r = bottom_m - nominal.at(k * (p.t_s - t0).max(0.0)).0 - p.depth_m;
            r * r
        })
        .sum();
    Some(AscentFit {
        k,
        t0_s: t0,
        cov,
        rms_m: (ss / pts.len() as f64).sqrt(),
        n: pts.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::embedded;

    #[test]
    fn the_fit_recovers_a_slow_ascent_and_its_lift_off() {
        let m = embedded();
        let a = NominalAscent::new(&m, &m.design, m.site.depth_m).expect("rises");
        assert!(a.surface_s > 600.0, "{}", a.surface_s);
        let (k, t0, bottom) = (0.7, 9000.0, 5120.0);
        let rising: Vec<Rising> = (1..120)
            .map(|i| {
                let t = t0 + f64::from(i) * 20.0;
                let z = bottom - a.at(k * (t - t0)).0 + 3.0 * (f64::from(i) * 1.3).sin();
                Rising {
                    t_s: t,
                    depth_m: z,
                    sigma_m: noise_floor_m(z),
                }
            })
            .collect();
        let f = fit(&a, bottom, &rising, (8900.0, t0 + 20.0), (1.0, 8900.0)).expect("fits");
        assert!((f.k - k).abs() < 0.01, "{f:?}");
        assert!((f.t0_s - t0).abs() < 30.0, "{f:?}");
        let (eta, sd) = f.surfacing_s(&a);
        let truth = t0 + a.surface_s / k;
        assert!((eta - truth).abs() < 60.0, "{eta} vs {truth}");
        assert!(sd > 0.0 && sd < 600.0, "{sd}");
        assert!(fit(&a, bottom, &rising[..1], (0.0, 1.0), (1.0, 0.0)).is_none());
    }

    #[test]
    fn lift_off_needs_three_rising_fixes_beyond_the_noise() {
        let b = 5000.0;
        assert!(!lifted_off(
            &[(0.0, b), (10.0, b - 10.0), (20.0, b - 20.0)],
            b
        ));
        assert!(lifted_off(
            &[(0.0, b - 200.0), (10.0, b - 210.0), (20.0, b - 220.0)],
            b
        ));
        assert!(!lifted_off(&[(10.0, b - 210.0), (20.0, b - 220.0)], b));
    }
}
