//! Forces on the lander in heave: net weight in water, drag and inertia (paper Sec. 2-3,
//! Appendix B). Positive is downward.

use crate::mission::{Design, Mission};

/// Plate factor f(A) = c0 + c1·A + c2·A², dimensionless, A in m² (paper Eq. 9 and 10). It scales
/// both of the lander's drag terms.
pub fn plate_factor(mission: &Mission, plate_area_m2: f64) -> f64 {
    mission.drag.plate_factor_at(plate_area_m2)
}

/// Whether the plate area lies inside the range the plate-factor fit covers (paper Sec. 5).
pub fn plate_area_in_fit(mission: &Mission, plate_area_m2: f64) -> bool {
    (mission.drag.plate_fit_min_m2..=mission.drag.plate_fit_max_m2).contains(&plate_area_m2)
}

/// Drag D(v) = quadratic·v|v| + linear·v of the whole lander, in N with v in m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragCoefficients {
    /// Quadratic coefficient, N·s²/m².
    pub quadratic_n_s2_m2: f64,
    /// Linear coefficient, N·s/m.
    pub linear_n_s_m: f64,
}

impl DragCoefficients {
    /// Drag force opposing motion, N, at velocity `velocity_m_s` (positive down).
    #[inline]
    pub fn force_n(&self, velocity_m_s: f64) -> f64 {
        self.quadratic_n_s2_m2 * velocity_m_s * velocity_m_s.abs()
            + self.linear_n_s_m * velocity_m_s
    }
}

/// Drag coefficients of a design: the lander's (Eq. 6) times the plate factor (Eq. 9, 10) plus
/// each sphere's (Eq. 7), all times the mission's drag scale. Appendix B:
/// `k = k2·N + k1·f(A)`.
pub fn drag_coefficients(mission: &Mission, design: &Design) -> DragCoefficients {
    let d = &mission.drag;
    let f = plate_factor(mission, design.plate_area_m2);
    let n = f64::from(design.spheres);
    DragCoefficients {
        quadratic_n_s2_m2: d.scale
            * (d.lander_quadratic_n_s2_m2 * f + d.sphere_quadratic_n_s2_m2 * n),
        linear_n_s_m: d.scale * (d.lander_linear_n_s_m * f + d.sphere_linear_n_s_m * n),
    }
}

/// Net weight in water of the whole lander, kg (positive: it sinks). Appendix B and Eq. 14:
/// `m_b·(1 − ρ_w/ρ_b) − B_s·N − B_f`, plus the mission's calibrated `lander.weight_trim_kg`
/// (0 in the paper).
pub fn net_weight_kg(mission: &Mission, design: &Design) -> f64 {
    let l = &mission.lander;
    let ballast_in_water_kg = design.ballast_kg
        * (1.0 - mission.environment.water_density_kg_m3 / l.ballast_density_kg_m3);
    ballast_in_water_kg - l.sphere_buoyancy_kg * f64::from(design.spheres) - l.frame_net_buoyancy_kg
        + l.weight_trim_kg
}

/// Net downward force, N: net weight in water times g (Appendix B, `g·(m_frame + m_b)`).
pub fn net_force_n(mission: &Mission, design: &Design) -> f64 {
    net_weight_kg(mission, design) * mission.environment.gravity_m_s2
}

/// Rigid-body mass M_RB = frame + ballast, kg (Appendix B: `m_frame + X(:,2)`).
pub fn rigid_body_mass_kg(mission: &Mission, design: &Design) -> f64 {
    mission.lander.frame_mass_kg + design.ballast_kg
}

/// Inertia in heave M_RB + M_A, kg (Eq. 3, Table 3).
pub fn total_mass_kg(mission: &Mission, design: &Design) -> f64 {
    rigid_body_mass_kg(mission, design) + mission.lander.added_mass_kg
}

/// The heave equation of motion (Eq. 3) for one design with constant forces:
/// `(M_RB + M_A)·dv/dt = F_net − D_q·v|v| − D_l·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heave {
    /// M_RB + M_A, kg.
    pub mass_kg: f64,
    /// Net downward force, N.
    pub net_force_n: f64,
    /// Drag coefficients.
    pub drag: DragCoefficients,
}

impl Heave {
    /// The heave model of `design` in `mission`.
    pub fn new(mission: &Mission, design: &Design) -> Self {
        Heave {
            mass_kg: total_mass_kg(mission, design),
            net_force_n: net_force_n(mission, design),
            drag: drag_coefficients(mission, design),
        }
    }
}

/// Forces of a heave model as functions of the state, so the integrators do not assume the
/// closed form (a depth-varying water density plugs in here).
pub trait Dynamics {
    /// Acceleration dv/dt, m/s², at depth `depth_m` and velocity `velocity_m_s` (down positive).
    fn acceleration_m_s2(&self, depth_m: f64, velocity_m_s: f64) -> f64;
}

impl Dynamics for Heave {
    #[inline]
    fn acceleration_m_s2(&self, _depth_m: f64, velocity_m_s: f64) -> f64 {
        (self.net_force_n - self.drag.force_n(velocity_m_s)) / self.mass_kg
    }
}

/// Terminal velocity with the linear drag term, m/s: the positive root of
/// `D_q·v² + D_l·v = F`. `None` if the force is not positive or there is no quadratic drag.
#[inline]
pub fn terminal_velocity_linear_m_s(force_n: f64, drag: &DragCoefficients) -> Option<f64> {
    let (q, l) = (drag.quadratic_n_s2_m2, drag.linear_n_s_m);
    if force_n.is_nan() || force_n <= 0.0 || q.is_nan() || q <= 0.0 {
        return None;
    }
    let v = 2.0 * force_n / (l + (l * l + 4.0 * q * force_n).sqrt());
    (v.is_finite() && v > 0.0).then_some(v)
}
