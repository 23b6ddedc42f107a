//! The paper's heave model: forces ([`lander`]), the descent ([`descent`]) and the constraint
//! checks ([`assess`]). Pure: no I/O, no terminal.
//!
//! Everything here that predicts takes a [`Model`], built once from a mission
//! ([`Model::new`]): it holds the water column and the one choice of dynamics.

pub mod ascent;
pub mod assess;
pub mod column;
pub mod descent;
pub mod dive;
pub mod drift;
pub mod lander;
pub mod model;
pub mod steady;
pub mod water;

pub use assess::{Assessment, Check, CheckKind, Steady, Warning, assess, steady};
pub use descent::{Descent, Outcome, Sample, SimOptions};
pub use dive::dive_steady;
pub use model::{Kind, Model};

use crate::mission::Design;

/// Options for simulating one design of a model's mission.
fn options(model: &Model, depth_m: f64, sample_interval_s: f64) -> SimOptions {
    SimOptions {
        depth_m,
        max_time_s: model.mission().simulation.max_time_h * 3600.0,
        sample_interval_s,
    }
}

/// Simulates the descent of `design` to `depth_m` with the adaptive integrator (the interactive
/// path), keeping a sample every `sample_interval_s` seconds. The net force follows the
/// model's water column ([`dive`]); for the paper's constant water it is the closed form.
pub fn simulate(model: &Model, design: &Design, depth_m: f64, sample_interval_s: f64) -> Descent {
    simulate_with(model, design, &options(model, depth_m, sample_interval_s))
}

/// Like [`simulate`] with explicit options (e.g. a shorter time limit: a comparison with a dive
/// log needs the descent only as far as the log's last fix).
pub fn simulate_with(model: &Model, design: &Design, opts: &SimOptions) -> Descent {
    descent::simulate(
        &model.dynamics(design),
        model.mission().simulation.tolerance,
        opts,
    )
}

/// Simulates the descent with the fixed-step RK4 reference at the mission's step (0.02 s,
/// the paper's Simulink ode4), keeping a sample about every `sample_interval_s` seconds.
pub fn simulate_reference(
    model: &Model,
    design: &Design,
    depth_m: f64,
    sample_interval_s: f64,
) -> Descent {
    descent::simulate_reference(
        &model.dynamics(design),
        model.mission().simulation.reference_step_s,
        &options(model, depth_m, sample_interval_s),
    )
}
