//! The whole dive at a glance: descent through the mission's water, the seabed, the ascent after
//! release (and, when the mission has one, the drift in the current). Pure and cheap (a few
//! microseconds: no ODE, the quasi-steady passages of [`crate::physics::dive`]), so the TUI can
//! call [`plan`] on every keystroke; the CLI and the pre-dive sheet use the same figures.
//!
//! What a front end (the TUI) calls for the whole dive, with costs measured by
//! `cargo bench --bench dive` on the sea-water mission:
//! - [`plan`] → [`DivePlan`]: steady figures over the column, quasi-steady landing, ascent,
//!   surfacing time and drift (east/north offsets for a plan view): ~8 µs.
//! - [`crate::physics::simulate`]: the descent curve (~0.1 ms in the paper's water, ~0.3 ms
//!   through the TEOS-10 column).
//! - [`crate::montecarlo::run`] → percentiles, failure probability per check and an
//!   arrival-time band every 5 % of the depth (`band`, for a band around the curve): ~13 ms for
//!   10 000 samples on two cores, so a few hundred or a thousand samples per keystroke.
//! - the pre-dive sheet (`report::prepare` + `report::render`, a face above that builds on
//!   these) as a `String` (written with [`crate::fsutil::write_atomic`]): ~0.6 ms plus the
//!   Monte Carlo.
//! - [`crate::mission::dive::covers_depth`] checks an edited depth against the profiles.

use crate::mission::Design;
use crate::physics::ascent::{self, Ascent};
use crate::physics::dive::{self, DepthGrid, DiveSteady, Passage};
use crate::physics::drift::{self, CurrentGrid, Drift};
use crate::physics::{Kind, Model, lander};

/// The figures of one planned dive.
#[derive(Debug, Clone, PartialEq)]
pub struct DivePlan {
    /// The design.
    pub design: Design,
    /// Seabed depth, m.
    pub depth_m: f64,
    /// Steady descent figures (the checks' values).
    pub steady: DiveSteady,
    /// Quasi-steady descent from rest (linear drag and start-up lag included): landing time and
    /// velocity; `None` if it does not reach the seabed.
    pub descent: Option<Passage>,
    /// The ascent after release from the seabed.
    pub ascent: Ascent,
    /// Planned time on the seabed before release, h (`ascent.release_after_h` or an override).
    pub release_after_h: Option<f64>,
    /// Drift in the mission's current; `None` without a current profile or if it does not land.
    pub drift: Option<Drift>,
}

impl DivePlan {
    /// Time from the drop to the landing, h (quasi-steady).
    pub fn landing_time_h(&self) -> Option<f64> {
        self.descent.map(|p| p.time_s / 3600.0)
    }

    /// Time from the drop to the surfacing, h: `landing` (default the quasi-steady landing
    /// time; the CLI passes the simulated one), the planned bottom time and the ascent.
    /// `None` without a planned release or if it does not land or rise.
    pub fn surfacing_time_h(&self, landing_time_h: Option<f64>) -> Option<f64> {
        let landing = landing_time_h.or(self.landing_time_h())?;
        Some(landing + self.release_after_h? + self.ascent.time_h?)
    }
}

/// Plans the dive of `design` to `depth_m` in `mission`'s water, released `release_after_h`
/// hours after landing (`None`: the mission's `ascent.release_after_h`).
pub fn plan(
    model: &Model,
    design: &Design,
    depth_m: f64,
    release_after_h: Option<f64>,
) -> DivePlan {
    plan_on(model, design, &model.grid(depth_m), release_after_h)
}

/// [`plan`] on a depth grid of the model's water built beforehand.
pub fn plan_on(
    model: &Model,
    design: &Design,
    grid: &DepthGrid,
    release_after_h: Option<f64>,
) -> DivePlan {
    let mission = model.mission();
    let steady = match model.kind() {
        Kind::Paper => dive::dive_steady(model, design, grid.seabed_m()),
        Kind::Column => dive::steady_on(mission, design, grid),
    };
    let g = mission.environment.gravity_m_s2;
    let law = dive::descent_law(mission, design);
    let drag = lander::drag_coefficients(mission, design);
    let mass = lander::total_mass_kg(mission, design);
    let descent = dive::passage(&law, grid, g, &drag, mass, 0.0, false);
    let drift = CurrentGrid::new(&mission.current, grid).and_then(|current| {
        let landing = drift::passage_offset(&law, grid, &current, g, &drag, mass, false)?;
        let surfacing = drift::passage_offset(
            &ascent::ascent_law(mission, design),
            grid,
            &current,
            g,
            &ascent::ascent_drag(mission, design),
            ascent::ascent_mass_kg(mission),
            true,
        );
        Some(Drift { landing, surfacing })
    });
    DivePlan {
        design: *design,
        depth_m: grid.seabed_m(),
        steady,
        descent,
        ascent: ascent::ascent_on(mission, design, grid),
        release_after_h: release_after_h.or(mission.ascent.release_after_h),
        drift,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::embedded;
    use crate::physics;

    #[test]
    fn quasi_steady_landing_matches_the_simulation() {
        let m = embedded();
        let model = Model::new(&m);
        let p = plan(&model, &m.design, 5133.0, Some(2.0));
        let d = physics::simulate(&model, &m.design, 5133.0, 60.0);
        let t = d.outcome.landing_time_s().expect("lands") / 3600.0;
        let q = p.landing_time_h().expect("lands");
        assert!((t - q).abs() / t < 2e-4, "{t} vs {q}");
        let v = d.outcome.landing_velocity_m_s().expect("lands");
        let pv = p.descent.expect("lands").end_velocity_m_s;
        assert!((v - pv).abs() / v < 1e-3, "{v} vs {pv}");
    }

    #[test]
    fn surfacing_is_landing_plus_bottom_time_plus_ascent() {
        let m = embedded();
        let model = Model::new(&m);
        let p = plan(&model, &m.design, 5133.0, Some(2.0));
        let s = p.surfacing_time_h(Some(2.5)).expect("planned");
        assert!((s - (2.5 + 2.0 + p.ascent.time_h.expect("rises"))).abs() < 1e-12);
        let none = plan(&model, &m.design, 5133.0, None);
        assert_eq!(none.surfacing_time_h(None), None);
    }
}
