//! Hooks of the deck box's relocation (the live view's relocator) into the estimator: the
//! lander located on the seabed by its ranges (landed, and where), where it is for a slant
//! range during the ascent, and the surfacing the ranges show. Kept apart from the estimator's
//! own detection so that the two stay easy to read (and to merge).

use super::{Estimator, State, Touchdown};

impl Estimator {
    /// The ranges hold the lander on the seabed at `depth_m`, `en` east and north of the drop
    /// point (m), since `t_s` after the drop: landed then, when the fixes have not shown it
    /// yet; the landing point (and depth) refined when they have. Once the lander has lifted
    /// off, only a landing point the fixes never gave is set.
    pub fn located_by_ranges(&mut self, t_s: f64, depth_m: f64, en: Option<(f64, f64)>) {
        if !(t_s.is_finite() && depth_m.is_finite()) {
            return;
        }
        match self.state {
            State::Waiting | State::Descending | State::Stalled => {
                let v = self.fitted_speed_m_s(self.nominal.seabed_m);
                let td = Touchdown {
                    t_s: t_s.max(0.0),
                    depth_m,
                    velocity_m_s: v,
                    east_m: en.map(|p| p.0),
                    north_m: en.map(|p| p.1),
                    subsidence_mm: self.settings.subsidence_mm(v),
                };
                self.touchdown = Some(td);
                self.state = if self.release_cmd_t_s.is_some() {
                    State::Releasing
                } else {
                    State::Landed
                };
            }
            State::Landed | State::Releasing => {
                if let Some(td) = self.touchdown.as_mut() {
                    td.depth_m = depth_m;
                    td.east_m = en.map(|p| p.0).or(td.east_m);
                    td.north_m = en.map(|p| p.1).or(td.north_m);
                }
            }
            // Gone from the seabed: only a landing point the fixes never gave is taken.
            State::Ascending | State::Surfaced => match self.touchdown.as_mut() {
                Some(td) if td.east_m.is_none() && en.is_some() => {
                    td.east_m = en.map(|p| p.0);
                    td.north_m = en.map(|p| p.1);
                }
                _ => return,
            },
        }
        let now = self.last_fix_s().unwrap_or(t_s).max(t_s);
        self.predict(now);
    }

    /// Where the lander is horizontally at `t_s` for a slant range, m east and north of the
    /// drop point: once it has lifted off from a known landing point, that point plus the
    /// mission's current drift since the lift-off (at the refitted ascent speed, as the
    /// surfacing prediction); otherwise [`Estimator::predicted_en`].
    pub fn ranged_en(&self, t_s: f64) -> (f64, f64) {
        let landing = self.touchdown.and_then(|td| td.east_m.zip(td.north_m));
        let (Some((le, ln)), Some(nom)) = (landing, &self.ascent) else {
            return self.predicted_en(t_s);
        };
        let Some(t0) = self.estimate.liftoff_t_s.filter(|t0| t_s > *t0) else {
            return (le, ln);
        };
        let k = self.ascent_fit.map_or(1.0, |f| f.k).max(0.05);
        let (de, dn) = nom.drift_at(k * (t_s - t0)).unwrap_or((0.0, 0.0));
        (le + de / k, ln + dn / k)
    }

    /// The lander is rising and due at the surface: the predicted surfacing's 5th percentile
    /// has passed at `t_s`.
    pub fn due_at_surface(&self, t_s: f64) -> bool {
        self.state == State::Ascending && self.estimate.eta_surface_p5_s.is_some_and(|p5| t_s >= p5)
    }

    /// The ranges show the lander at the surface (replies stopped after the predicted
    /// surfacing): surfaced at the predicted time kept within
    /// `(after_s, by_s)`, at the predicted surfacing point. Only while ascending.
    pub fn surfaced_by_ranges(&mut self, after_s: f64, by_s: f64) {
        if self.state != State::Ascending || !(after_s.is_finite() && by_s.is_finite()) {
            return;
        }
        let eta = self.estimate.eta_surface_s.unwrap_or(by_s);
        let t = eta.clamp(after_s.min(by_s), by_s);
        let en = self
            .estimate
            .surface_east_m
            .zip(self.estimate.surface_north_m);
        self.surfaced = Some((t, en));
        self.state = State::Surfaced;
        self.predict(by_s);
    }

    /// A surfacing seen by a fix without a position takes the predicted surfacing point.
    pub fn place_surfacing(&mut self, en: Option<(f64, f64)>) {
        if let Some((t, None)) = self.surfaced
            && en.is_some()
        {
            self.surfaced = Some((t, en));
            let now = self.last_fix_s().unwrap_or(t);
            self.predict(now);
        }
    }
}
