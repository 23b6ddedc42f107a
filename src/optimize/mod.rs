//! Multi-objective optimisation of the design (paper Sec. 5). Pure: no I/O.

use crate::mission::Design;

/// One design of a Pareto set with its objective values (descent time, Eq. 11; subsidence,
/// Eq. 12) and the terminal velocity both derive from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParetoPoint {
    /// The design (the sphere count is always whole).
    pub design: Design,
    /// Terminal velocity, m/s (Appendix B).
    pub terminal_velocity_m_s: f64,
    /// Steady descent time, h (Eq. 11).
    pub descent_time_h: f64,
    /// Subsidence depth, mm (Eq. 12).
    pub subsidence_mm: f64,
}
