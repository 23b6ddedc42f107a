//! The steady figures of a design in their plain shape ([`Steady`]), Eq. 12's subsidence and the
//! paper's closed forms at constant water density (Appendix B, Eq. 11, 12). A leaf of `physics`
//! below the assessment and the dive's column integrals, which both build on it (the `assess`
//! module re-exports it).

use super::descent::descent_time_h;
use super::lander::{self, DragCoefficients, terminal_velocity_linear_m_s};
use crate::mission::{Design, Mission};

/// Steady-state figures of a design, computed without allocation (the optimiser's inner loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steady {
    /// Net weight in water, kg (positive sinks): with a water profile or depth-dependent
    /// buoyancy, the least over the descent (the column integrals of the
    /// `dive` module).
    pub net_weight_kg: f64,
    /// Net downward force, N.
    pub net_force_n: f64,
    /// Drag coefficients.
    pub drag: DragCoefficients,
    /// Terminal velocity, m/s (Appendix B), `None` if it does not sink; at the seabed with a
    /// water profile.
    pub terminal_velocity_m_s: Option<f64>,
    /// Steady descent time, h (Eq. 11).
    pub descent_time_h: Option<f64>,
    /// Subsidence depth, mm (Eq. 12).
    pub subsidence_mm: Option<f64>,
}

/// Subsidence D = slope·v + intercept, mm, v in m/s (Eq. 12).
pub fn subsidence_mm(mission: &Mission, velocity_m_s: f64) -> f64 {
    mission.subsidence.slope_mm_per_m_s * velocity_m_s + mission.subsidence.intercept_mm
}

/// The paper's closed-form steady figures at constant water density (Appendix B, Eq. 11, 12,
/// 14), ignoring `[water]` and `[buoyancy]`. The terminal velocity is the root of
/// `D_q·v² + D_l·v = F_net`: the linear drag that the simulated descent (Eq. 3) feels counts
/// here too, so the checks and the simulation agree (Appendix B drops it; for Table 5's designs
/// it makes v 0.06–0.26 % slower, `tests/paper.rs`).
pub fn paper_steady(mission: &Mission, design: &Design, depth_m: f64) -> Steady {
    let net_weight_kg = lander::net_weight_kg(mission, design);
    let net_force_n = net_weight_kg * mission.environment.gravity_m_s2;
    let drag = lander::drag_coefficients(mission, design);
    let v = terminal_velocity_linear_m_s(net_force_n, &drag);
    Steady {
        net_weight_kg,
        net_force_n,
        drag,
        terminal_velocity_m_s: v,
        descent_time_h: v.map(|v| descent_time_h(depth_m, v)),
        subsidence_mm: v.map(|v| subsidence_mm(mission, v)),
    }
}
