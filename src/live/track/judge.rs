//! The track's judgement of one fix against the bounds every lander keeps and against the
//! other fixes (the window of accepted fixes, or a run of rejected fixes that agree with each
//! other): module docs of [`super`].

use super::{FilterBounds, Rejection, SURFACE_M, Track, noise_floor_m};

/// Whether a fix failed a bound (false) or the track tests (true).
pub(super) type Failure = (Rejection, bool);

impl Track {
    /// Whether the run of track rejections is [`super::RUN_FIXES`] fixes on one line within
    /// their noise, each step within the vertical bounds: the other fixes agree with them.
    pub(super) fn run_agrees(&self) -> bool {
        if self.run.len() < super::RUN_FIXES {
            return false;
        }
        let b = &self.bounds;
        let (first, last) = (self.run[0], self.run[self.run.len() - 1]);
        let span = last.t_s - first.t_s;
        if span <= 0.0 {
            return false;
        }
        let steps_ok = self.run.iter().zip(self.run.iter().skip(1)).all(|(p, q)| {
            let dt = q.t_s - p.t_s;
            let sigma = noise_floor_m(q.depth_m);
            let allowance = 6.0 * std::f64::consts::SQRT_2 * sigma / dt.max(1e-9);
            let rate = (q.depth_m - p.depth_m) / dt.max(1e-9);
            dt > 0.0
                && rate <= b.max_descent_m_s + allowance
                && rate >= -(b.max_ascent_m_s + allowance)
        });
        let slope = (last.depth_m - first.depth_m) / span;
        let curvature = bend_m(b, slope.abs(), span);
        steps_ok
            && self.run.iter().all(|p| {
                let line = first.depth_m + slope * (p.t_s - first.t_s);
                (p.depth_m - line).abs() <= 5.0 * noise_floor_m(p.depth_m) + curvature
            })
    }

    /// Judges a fix against the bounds and the window; the flag says the track tests (3, 4 of
    /// the module docs) rejected it.
    pub(super) fn judge(
        &self,
        t_s: f64,
        depth_m: f64,
        en: Option<(f64, f64)>,
        accuracy_m: Option<f64>,
    ) -> Result<(), Failure> {
        let sigma = noise_floor_m(depth_m).max(accuracy_m.unwrap_or(0.0));
        self.judge_depth(depth_m)?;
        let Some(last) = self.window.back() else {
            return Ok(());
        };
        self.judge_rates(last, t_s, depth_m, en, sigma)?;
        if self.window.len() < 4 {
            return Ok(());
        }
        self.judge_depth_track(t_s, depth_m, sigma)?;
        if let Some(en) = en {
            self.judge_position_track(t_s, en, sigma)?;
        }
        Ok(())
    }

    /// The depth against the seabed and the surface (bounds).
    fn judge_depth(&self, depth_m: f64) -> Result<(), Failure> {
        let b = &self.bounds;
        let deepest = b.seabed_m + (0.05 * b.seabed_m).max(100.0);
        if depth_m > deepest {
            return fail(
                "below-seabed",
                format!(
                    "depth {depth_m:.1} m is below the seabed ({:.0} m, allowed to {deepest:.0} m)",
                    b.seabed_m
                ),
                false,
            );
        }
        if depth_m < -SURFACE_M {
            return fail(
                "above-surface",
                format!("depth {depth_m:.1} m is above the surface"),
                false,
            );
        }
        Ok(())
    }

    /// The order and the speeds since the last accepted fix `last` (track tests but the order).
    fn judge_rates(
        &self,
        last: &super::Point,
        t_s: f64,
        depth_m: f64,
        en: Option<(f64, f64)>,
        sigma: f64,
    ) -> Result<(), Failure> {
        let b = &self.bounds;
        let dt = t_s - last.t_s;
        if dt <= 0.0 {
            return fail(
                "out-of-order",
                format!(
                    "time {t_s:.1} s is not after the last accepted fix ({:.1} s)",
                    last.t_s
                ),
                false,
            );
        }
        let allowance = 6.0 * std::f64::consts::SQRT_2 * sigma / dt;
        let rate = (depth_m - last.depth_m) / dt;
        if rate > b.max_descent_m_s + allowance {
            return fail(
                "vertical-speed",
                format!(
                    "descends at {rate:.2} m/s since the last fix; this lander cannot exceed {:.2} m/s",
                    b.max_descent_m_s
                ),
                true,
            );
        }
        if rate < -(b.max_ascent_m_s + allowance) {
            return fail(
                "vertical-speed",
                format!(
                    "rises at {:.2} m/s since the last fix; this lander cannot rise faster than {:.2} m/s",
                    -rate, b.max_ascent_m_s
                ),
                true,
            );
        }
        if let (Some((e, n)), Some((le, ln))) = (en, last.en) {
            let h = (e - le).hypot(n - ln) / dt;
            if h > b.max_horizontal_m_s + allowance {
                return fail(
                    "horizontal-speed",
                    format!(
                        "moves {h:.2} m/s horizontally since the last fix; currents stay below {:.1} m/s",
                        b.max_horizontal_m_s
                    ),
                    true,
                );
            }
        }
        Ok(())
    }

    /// The depth against the robust line through the window.
    fn judge_depth_track(&self, t_s: f64, depth_m: f64, sigma: f64) -> Result<(), Failure> {
        let first = self.window[0].t_s;
        let span = t_s - first;
        let ts: Vec<f64> = self.window.iter().map(|p| p.t_s).collect();
        let zs: Vec<f64> = self.window.iter().map(|p| p.depth_m).collect();
        let (predicted, spread) = robust_line(&ts, &zs, t_s);
        let slope = (predicted - robust_line(&ts, &zs, first).0) / span.max(1e-9);
        let curvature = bend_m(&self.bounds, slope.abs(), span);
        let tol = 5.0 * spread.max(sigma) + curvature;
        let off = depth_m - predicted;
        if off.abs() > tol {
            return fail(
                "depth-jump",
                format!(
                    "depth {depth_m:.1} m is {:.0} m off the track (allowed {tol:.0} m)",
                    off.abs()
                ),
                true,
            );
        }
        Ok(())
    }

    /// The position against the robust lines through the window's positions.
    fn judge_position_track(
        &self,
        t_s: f64,
        (e, n): (f64, f64),
        sigma: f64,
    ) -> Result<(), Failure> {
        let with_en: Vec<(f64, f64, f64)> = self
            .window
            .iter()
            .filter_map(|p| p.en.map(|(e, n)| (p.t_s, e, n)))
            .collect();
        if with_en.len() < 4 {
            return Ok(());
        }
        let span = t_s - self.window[0].t_s;
        let ts: Vec<f64> = with_en.iter().map(|p| p.0).collect();
        let es: Vec<f64> = with_en.iter().map(|p| p.1).collect();
        let ns: Vec<f64> = with_en.iter().map(|p| p.2).collect();
        let (pe, se) = robust_line(&ts, &es, t_s);
        let (pn, sn) = robust_line(&ts, &ns, t_s);
        let tol = 5.0 * se.hypot(sn).max(sigma) + 0.05 * span;
        let off = (e - pe).hypot(n - pn);
        if off > tol {
            return fail(
                "horizontal-jump",
                format!("position is {off:.0} m off the track (allowed {tol:.0} m)"),
                true,
            );
        }
        Ok(())
    }
}

/// A rejection with `word` and `message`; `track` when the track tests (not a bound) failed.
fn fail(word: &'static str, message: String, track: bool) -> Result<(), Failure> {
    Err((Rejection { word, message }, track))
}

/// How far a lander's depth may leave a straight line over `span_s`, m: what the largest
/// acceleration gives from rest (`a·span²/8`), but at most 15 % of the speed `speed_m_s` seen
/// on the track (at least 0.3 m/s) over the span: once started, a lander changes its speed by a
/// fraction, not by multiples (the 2021 log's slowest and fastest stretches differ by 25 %).
fn bend_m(b: &FilterBounds, speed_m_s: f64, span_s: f64) -> f64 {
    let from_rest = 0.125 * b.max_acceleration_m_s2 * span_s * span_s;
    let cruising = 0.15 * speed_m_s.max(0.3) * span_s;
    from_rest.min(cruising)
}

/// Median of `v` (reorders it); 0 for none.
pub(super) fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// Theil–Sen line through `(ts, ys)`: its value at `at` and the robust standard deviation of
/// the points about it (1.4826 × the median absolute residual). Sen (1968), Theil (1950).
pub fn robust_line(ts: &[f64], ys: &[f64], at: f64) -> (f64, f64) {
    let n = ts.len().min(ys.len());
    let mut slopes = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            let dt = ts[j] - ts[i];
            if dt > 0.0 {
                slopes.push((ys[j] - ys[i]) / dt);
            }
        }
    }
    let slope = median(&mut slopes);
    let mut intercepts: Vec<f64> = (0..n).map(|i| ys[i] - slope * ts[i]).collect();
    let intercept = median(&mut intercepts);
    let mut residuals: Vec<f64> = (0..n)
        .map(|i| (ys[i] - intercept - slope * ts[i]).abs())
        .collect();
    let spread = 1.4826 * median(&mut residuals);
    (intercept + slope * at, spread)
}
