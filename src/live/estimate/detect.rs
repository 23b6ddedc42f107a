//! The events of the dive the fixes show: touchdown (dense or sparse fixes), lift-off and
//! surfacing (module docs of [`super`] and [`super::super::ascent`]).

use super::super::ascent::{self, Rising};
use super::{
    Estimator, Kept, MIN_ASCENT_FIXES, SPARSE_GAP_S, STILL_MIN_FIXES, STILL_WINDOW_S, SURFACED_M,
    State, Touchdown,
};
use crate::live::track::noise_floor_m;

impl Estimator {
    /// Sets the state after a touchdown.
    fn landed(&mut self, td: Touchdown) {
        self.touchdown = Some(td);
        self.state = if self.release_cmd_t_s.is_some() {
            State::Releasing
        } else {
            State::Landed
        };
    }

    /// A sparse fix at the seabed depth within its noise (module docs); true when it landed.
    fn sparse_touchdown(&mut self) -> bool {
        let n = self.kept.len();
        if n < 2 {
            return false;
        }
        let (last, prev) = (self.kept[n - 1], self.kept[n - 2]);
        let seabed = self.nominal.seabed_m;
        let sigma = last.sigma_m.max(noise_floor_m(seabed));
        if last.t_s - prev.t_s < SPARSE_GAP_S || last.depth_m < seabed - 2.0 * sigma {
            return false;
        }
        // The predicted landing, or where the fitted landing speed from the fix before reaches
        // this fix's depth when that is sooner, kept between the two fixes.
        let v = self.fitted_speed_m_s(seabed);
        let reach = prev.t_s + (last.depth_m - prev.depth_m).max(0.0) / v.max(1e-3);
        let predicted = self.estimate.eta_s.unwrap_or(last.t_s);
        let t_land = predicted.min(reach).clamp(prev.t_s, last.t_s);
        self.landed(Touchdown {
            t_s: t_land,
            depth_m: last.depth_m,
            velocity_m_s: v,
            east_m: last.en.map(|p| p.0),
            north_m: last.en.map(|p| p.1),
            subsidence_mm: self.settings.subsidence_mm(v),
        });
        true
    }

    /// Looks for the lander at rest in the last fixes (module docs); sets the state.
    pub(super) fn detect_touchdown(&mut self) {
        if self.touchdown.is_some() || self.sparse_touchdown() {
            return;
        }
        let Some(last) = self.kept.last().copied() else {
            return;
        };
        let n_min = STILL_MIN_FIXES;
        let mut start = self.kept.len();
        while start > 0
            && (last.t_s - self.kept[start - 1].t_s <= STILL_WINDOW_S
                || self.kept.len() - start < n_min)
        {
            start -= 1;
        }
        let window = &self.kept[start..];
        if window.len() < n_min || last.t_s - window[0].t_s < STILL_WINDOW_S * 0.5 {
            self.state = State::Descending;
            return;
        }
        let Some((slope, se)) = slope_m_s(window) else {
            return;
        };
        // Still: moving at less than half the fitted landing speed, with two standard errors
        // to spare.
        let v_ref = self.fitted_speed_m_s(self.nominal.seabed_m);
        if slope.abs() + 2.0 * se >= 0.5 * v_ref {
            self.state = State::Descending;
            return;
        }
        let mut depths: Vec<f64> = window.iter().map(|p| p.depth_m).collect();
        depths.sort_by(f64::total_cmp);
        let bottom = depths[depths.len() / 2];
        let seabed = self.nominal.seabed_m;
        if bottom < seabed - 0.05 * seabed {
            self.state = State::Stalled;
            return;
        }
        // Walk back to where the lander reached the bottom.
        let tol = 3.0 * noise_floor_m(bottom);
        let mut first = self.kept.len();
        while first > 0 && (self.kept[first - 1].depth_m - bottom).abs() <= tol {
            first -= 1;
        }
        let reached = self.kept.get(first).map_or(last.t_s, |p| p.t_s);
        let before: Vec<Kept> = self.kept[..first]
            .iter()
            .rev()
            .take_while(|p| reached - p.t_s <= 600.0)
            .copied()
            .collect();
        let (t_land, v_land) = match slope_m_s(&before) {
            Some((v, _)) if v > 0.0 && before.len() >= 3 => {
                let n = before.len() as f64;
                let mt = before.iter().map(|p| p.t_s).sum::<f64>() / n;
                let mz = before.iter().map(|p| p.depth_m).sum::<f64>() / n;
                let earliest = before.last().map_or(reached, |p| p.t_s);
                ((mt + (bottom - mz) / v).clamp(earliest, last.t_s), v)
            }
            _ => (reached, v_ref),
        };
        let mut at_rest: Vec<(f64, f64)> = self.kept[first..]
            .iter()
            .filter(|p| p.t_s >= t_land)
            .filter_map(|p| p.en)
            .collect();
        if at_rest.is_empty() {
            at_rest.extend(last.en);
        }
        let mean = |f: fn(&(f64, f64)) -> f64| {
            (!at_rest.is_empty()).then(|| at_rest.iter().map(f).sum::<f64>() / at_rest.len() as f64)
        };
        let (east, north) = (mean(|p| p.0), mean(|p| p.1));
        self.landed(Touchdown {
            t_s: t_land,
            depth_m: bottom,
            velocity_m_s: v_land,
            east_m: east,
            north_m: north,
            subsidence_mm: self.settings.subsidence_mm(v_land),
        });
    }

    /// Looks for the lift-off in the last fixes after the touchdown (module docs of
    /// [`super::ascent`]).
    pub(super) fn detect_liftoff(&mut self) {
        let Some(td) = self.touchdown else {
            return;
        };
        let n = self.kept.len();
        let recent: Vec<(f64, f64)> = self.kept[n.saturating_sub(ascent::LIFTOFF_FIXES)..]
            .iter()
            .map(|p| (p.t_s, p.depth_m))
            .collect();
        if !ascent::lifted_off(&recent, td.depth_m) {
            return;
        }
        let limit = td.depth_m - 3.0 * noise_floor_m(td.depth_m);
        let mut first = n;
        while first > 0 && self.kept[first - 1].depth_m < limit && self.kept[first - 1].t_s > td.t_s
        {
            first -= 1;
        }
        let on_bottom = if first > 0 {
            self.kept[first - 1].t_s
        } else {
            td.t_s
        };
        let first_rising = self.kept_time(first, on_bottom);
        let t0_min = self
            .release_cmd_t_s
            .map_or(on_bottom, |c| on_bottom.max(c))
            .min(first_rising);
        self.liftoff = Some((first, t0_min));
        self.state = State::Ascending;
        self.refit_ascent();
        self.detect_surfaced();
    }

    /// Refits the ascent to the fixes since the lift-off.
    pub(super) fn refit_ascent(&mut self) {
        let (Some(nom), Some((first, t0_min)), Some(td)) =
            (&self.ascent, self.liftoff, self.touchdown)
        else {
            return;
        };
        let rising: Vec<Rising> = self.kept[first.min(self.kept.len())..]
            .iter()
            .map(|p| Rising {
                t_s: p.t_s,
                depth_m: p.depth_m,
                sigma_m: p.sigma_m,
            })
            .collect();
        if rising.len() < MIN_ASCENT_FIXES {
            return;
        }
        let t0_max = rising.first().map_or(t0_min, |p| p.t_s).max(t0_min);
        let start = self.ascent_fit.map_or((1.0, t0_min), |f| (f.k, f.t0_s));
        if let Some(f) = ascent::fit(nom, td.depth_m, &rising, (t0_min, t0_max), start) {
            self.ascent_fit = Some(f);
        }
    }

    /// A rising fix at the surface is the surfacing.
    pub(super) fn detect_surfaced(&mut self) {
        let n = self.kept.len();
        let Some(last) = self.kept.last().copied() else {
            return;
        };
        if self.state != State::Ascending || last.depth_m > SURFACED_M {
            return;
        }
        let prev = if n >= 2 {
            self.kept[n - 2].t_s
        } else {
            last.t_s
        };
        let predicted = match (self.ascent_fit, &self.ascent) {
            (Some(f), Some(nom)) => f.surfacing_s(nom).0,
            _ => last.t_s,
        };
        self.surfaced = Some((predicted.clamp(prev, last.t_s), last.en));
        self.state = State::Surfaced;
    }
}

/// Least-squares slope of depth against time and its standard error, m/s.
fn slope_m_s(points: &[Kept]) -> Option<(f64, f64)> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mt = points.iter().map(|p| p.t_s).sum::<f64>() / nf;
    let mz = points.iter().map(|p| p.depth_m).sum::<f64>() / nf;
    let sxx: f64 = points.iter().map(|p| (p.t_s - mt).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let b = points
        .iter()
        .map(|p| (p.t_s - mt) * (p.depth_m - mz))
        .sum::<f64>()
        / sxx;
    let ss: f64 = points
        .iter()
        .map(|p| (p.depth_m - mz - b * (p.t_s - mt)).powi(2))
        .sum();
    let sigma2 = (ss / (nf - 2.0)).max(0.0);
    // Never claim to know the slope better than the fixes' noise floor allows.
    let floor = points.iter().map(|p| p.sigma_m * p.sigma_m).sum::<f64>() / nf;
    Some((b, (sigma2.max(floor * 0.25) / sxx).sqrt()))
}
