//! The paper's heave model: forces ([`lander`]), the descent ([`descent`]) and the constraint
//! checks ([`assess`]). Pure: no I/O, no terminal.

pub mod ascent;
pub mod assess;
pub mod descent;
pub mod dive;
pub mod drift;
pub mod lander;
pub mod water;

pub use assess::{Assessment, Check, CheckKind, Steady, Warning, assess, steady};
pub use descent::{Descent, Outcome, Sample, SimOptions};

use crate::mission::{Design, Mission};

/// Options for simulating one design of a mission.
fn options(mission: &Mission, depth_m: f64, sample_interval_s: f64) -> SimOptions {
    SimOptions {
        depth_m,
        max_time_s: mission.simulation.max_time_h * 3600.0,
        sample_interval_s,
    }
}

/// Simulates the descent of `design` to `depth_m` with the adaptive integrator (the interactive
/// path), keeping a sample every `sample_interval_s` seconds. The net force follows the
/// mission's water column ([`dive`]); for the paper's constant water it is the closed form.
pub fn simulate(
    mission: &Mission,
    design: &Design,
    depth_m: f64,
    sample_interval_s: f64,
) -> Descent {
    simulate_with(
        mission,
        design,
        &options(mission, depth_m, sample_interval_s),
    )
}

/// Like [`simulate`] with explicit options (e.g. a shorter time limit: a comparison with a dive
/// log needs the descent only as far as the log's last fix).
pub fn simulate_with(mission: &Mission, design: &Design, opts: &SimOptions) -> Descent {
    if dive::is_paper_model(mission) {
        let heave = lander::Heave::new(mission, design);
        descent::simulate(&heave, mission.simulation.tolerance, opts)
    } else {
        let heave = dive::DiveHeave::new(mission, design, water::column(mission));
        descent::simulate(&heave, mission.simulation.tolerance, opts)
    }
}

/// Simulates the descent with the fixed-step RK4 reference at the mission's step (0.02 s,
/// the paper's Simulink ode4), keeping a sample about every `sample_interval_s` seconds.
pub fn simulate_reference(
    mission: &Mission,
    design: &Design,
    depth_m: f64,
    sample_interval_s: f64,
) -> Descent {
    let opts = options(mission, depth_m, sample_interval_s);
    let step = mission.simulation.reference_step_s;
    if dive::is_paper_model(mission) {
        let heave = lander::Heave::new(mission, design);
        descent::simulate_reference(&heave, step, &opts)
    } else {
        let heave = dive::DiveHeave::new(mission, design, water::column(mission));
        descent::simulate_reference(&heave, step, &opts)
    }
}
