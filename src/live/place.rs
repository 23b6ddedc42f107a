//! Where the lander will be: its horizontal position now from the recent fixes, the observed
//! drift, and the projection of both to a later time (the landing or the surfacing) with a 95 %
//! error ellipse. Shared by the descent and the ascent.
//!
//! The position now and the velocity are a least-squares line through the fixes with positions
//! of the last [`DRIFT_WINDOW_S`]. The drift still to come is the mission's current profile
//! when it has one (integrated along the predicted motion by the caller), otherwise the
//! observed velocity times the time left. The ellipse (χ²₂ = 5.991) adds the position's and the
//! velocity's scatter, the time's uncertainty times the drift rate and, with a profile, the
//! difference between the observed drift and the profile's over the time left.

use super::state::Ellipse;
use super::track::noise_floor_m;

/// Window of the observed horizontal drift, s.
pub const DRIFT_WINDOW_S: f64 = 600.0;

/// A fix with a time, a depth and maybe a horizontal position.
pub trait Placed {
    /// Time since the drop, s.
    fn t_s(&self) -> f64;
    /// Depth, m.
    fn depth_m(&self) -> f64;
    /// East and north of the drop point, m.
    fn en(&self) -> Option<(f64, f64)>;
}

/// The position now and the velocity with their covariances, each as (ee, en, nn).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    /// East and north now, m.
    pub position_m: (f64, f64),
    /// East and north velocity, m/s.
    pub velocity_m_s: (f64, f64),
    /// Covariance of the position, m².
    pub var_position: [f64; 3],
    /// Covariance of the velocity, m²/s².
    pub var_velocity: [f64; 3],
}

/// The drift from the fixes of `points` within [`DRIFT_WINDOW_S`] of `now_s` (newest last);
/// `None` without a position among them.
pub fn observed<P: Placed>(points: &[P], now_s: f64) -> Option<Drift> {
    let mut recent: Vec<(f64, f64, f64)> = Vec::new();
    for p in points.iter().rev() {
        if now_s - p.t_s() > DRIFT_WINDOW_S {
            break;
        }
        if let Some((e, n)) = p.en() {
            recent.push((p.t_s(), e, n));
        }
    }
    let n = recent.len();
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let mt = recent.iter().map(|p| p.0).sum::<f64>() / nf;
    let me = recent.iter().map(|p| p.1).sum::<f64>() / nf;
    let mn = recent.iter().map(|p| p.2).sum::<f64>() / nf;
    let sxx: f64 = recent.iter().map(|p| (p.0 - mt).powi(2)).sum();
    if n < 3 || sxx <= 0.0 {
        let floor = noise_floor_m(points.last().map_or(0.0, Placed::depth_m));
        let f2 = floor * floor;
        return Some(Drift {
            position_m: (me, mn),
            velocity_m_s: (0.0, 0.0),
            var_position: [f2, 0.0, f2],
            var_velocity: [0.0; 3],
        });
    }
    let ve = recent.iter().map(|p| (p.0 - mt) * (p.1 - me)).sum::<f64>() / sxx;
    let vn = recent.iter().map(|p| (p.0 - mt) * (p.2 - mn)).sum::<f64>() / sxx;
    let (mut cee, mut cen, mut cnn) = (0.0, 0.0, 0.0);
    for p in &recent {
        let re = p.1 - (me + ve * (p.0 - mt));
        let rn = p.2 - (mn + vn * (p.0 - mt));
        cee += re * re;
        cen += re * rn;
        cnn += rn * rn;
    }
    let dof = (nf - 2.0).max(1.0);
    let res = [cee / dof, cen / dof, cnn / dof];
    let at = now_s - mt;
    let f = 1.0 / nf + at * at / sxx;
    Some(Drift {
        position_m: (me + ve * at, mn + vn * at),
        velocity_m_s: (ve, vn),
        var_position: [res[0] * f, res[1] * f, res[2] * f],
        var_velocity: [res[0] / sxx, res[1] / sxx, res[2] / sxx],
    })
}

/// The point `remaining_s` ahead of `drift` (the profile's drift `profile_ahead_m` when given,
/// else the observed velocity), with its 95 % ellipse for a time uncertainty `time_sd_s`.
pub fn project(
    drift: &Drift,
    remaining_s: f64,
    profile_ahead_m: Option<(f64, f64)>,
    time_sd_s: f64,
) -> ((f64, f64), Ellipse) {
    let remaining = remaining_s.max(0.0);
    let vel = drift.velocity_m_s;
    let ahead = profile_ahead_m.unwrap_or((vel.0 * remaining, vel.1 * remaining));
    let r2 = remaining * remaining;
    let (vp, vv) = (drift.var_position, drift.var_velocity);
    let mut cov = [vp[0] + vv[0] * r2, vp[1] + vv[1] * r2, vp[2] + vv[2] * r2];
    let rate = if remaining > 0.0 {
        (ahead.0 / remaining, ahead.1 / remaining)
    } else {
        vel
    };
    let s2 = time_sd_s * time_sd_s;
    cov[0] += rate.0 * rate.0 * s2;
    cov[1] += rate.0 * rate.1 * s2;
    cov[2] += rate.1 * rate.1 * s2;
    if profile_ahead_m.is_some() {
        let de = vel.0 * remaining - ahead.0;
        let dn = vel.1 * remaining - ahead.1;
        cov[0] += de * de;
        cov[1] += de * dn;
        cov[2] += dn * dn;
    }
    let p = drift.position_m;
    (
        (p.0 + ahead.0, p.1 + ahead.1),
        Ellipse::from_covariance(cov[0], cov[1], cov[2]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    struct P(f64, f64, Option<(f64, f64)>);
    impl Placed for P {
        fn t_s(&self) -> f64 {
            self.0
        }
        fn depth_m(&self) -> f64 {
            self.1
        }
        fn en(&self) -> Option<(f64, f64)> {
            self.2
        }
    }

    #[test]
    fn a_steady_drift_projects_ahead() {
        let pts: Vec<P> = (0..60)
            .map(|i| {
                let t = f64::from(i) * 10.0;
                P(t, 100.0, Some((0.1 * t, -0.05 * t)))
            })
            .collect();
        let d = observed(&pts, 590.0).expect("drift");
        assert!((d.velocity_m_s.0 - 0.1).abs() < 1e-9);
        let ((e, n), el) = project(&d, 1000.0, None, 0.0);
        assert!(
            (e - 159.0).abs() < 1e-6 && (n + 79.5).abs() < 1e-6,
            "{e} {n}"
        );
        assert!(el.semi_major_m < 1e-6);
        let ((e, _), el) = project(&d, 1000.0, Some((20.0, 0.0)), 100.0);
        assert!((e - 79.0).abs() < 1e-6, "{e}");
        assert!(el.semi_major_m > 10.0, "{el:?}");
        assert!(observed(&[P(0.0, 5.0, None)], 0.0).is_none());
    }
}
