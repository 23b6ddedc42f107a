//! The descent through a real water column: a net weight that changes with density and depth,
//! the heave dynamics that integrate it, and the steady figures generalised to a varying force.
//!
//! **Net weight.** In water of density ρ at depth z (positive down), kg:
//! `W(ρ, z) = m_b·(1 − ρ/ρ_b) − N·(B_s + V_s·(ρ − ρ_ref) + G_s·z/1000) − (B_f + V_f·(ρ − ρ_ref))`,
//! with the paper's net buoyancies B_s, B_f holding at `ρ_ref`, displaced volumes V_s, V_f and
//! the per-sphere gain G_s (kg per 1000 m) from `[buoyancy]`. It is affine in ρ and z
//! ([`WeightLaw`]), which keeps every evaluation a handful of flops.
//!
//! **"Sinks" with a varying force.** The lander reaches the seabed only if the net weight stays
//! positive all the way down, so the sinks check's value is the *minimum* net weight over the
//! column from the surface to the seabed, reported with the depth where it occurs.
//!
//! **Steady descent time.** Eq. 11's `L / v_t` generalises to `T = ∫₀ᴸ dz / v_t(z)` with the
//! local terminal velocity `v_t(z) = sqrt(g·W(z) / D_q)` (linear drag neglected, as in
//! Appendix B), by Simpson's rule on a grid of at most [`GRID_SPACING_M`]. The steady landing
//! velocity (and so Eq. 12's subsidence) is `v_t` at the seabed. With constant density and
//! no gain this is exactly Eq. 11.

pub use super::column::{
    DepthGrid, DiveHeave, GRID_SPACING_M, WeightLaw, ballast_volume_m3_per_kg, descent_law,
    frame_reference_density_kg_m3, is_paper_model, reference_density_kg_m3,
    sphere_reference_density_kg_m3,
};
pub use super::lander::terminal_velocity_linear_m_s;
use super::lander::{self, DragCoefficients};
use super::model::{Kind, Model};
use super::steady::{Steady, paper_steady, subsidence_mm};
use super::water::WaterColumn;
use crate::mission::{Design, Mission};

/// The lowest value of a weight law over a grid and where it is: (kg, depth m). The density
/// offset `density_offset_kg_m3` shifts the whole column (Monte Carlo).
pub fn minimum_weight(law: &WeightLaw, grid: &DepthGrid, density_offset_kg_m3: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for (z, rho) in grid.depth_m.iter().zip(&grid.density_kg_m3) {
        let w = law.at(rho + density_offset_kg_m3, *z);
        // NaN (an unusable column) counts as the worst.
        if w.is_nan() {
            return (f64::NAN, *z);
        }
        if w < best.0 {
            best = (w, *z);
        }
    }
    best
}

/// `∫ dz / v_t(z)` over the grid, s, with `v_t` the local terminal velocity of
/// `D_q·v² + D_l·v = g·W(z)` (linear drag included, as in the simulation); `None` if the
/// weight is not positive everywhere.
pub fn steady_time_s(
    law: &WeightLaw,
    grid: &DepthGrid,
    gravity_m_s2: f64,
    drag: &DragCoefficients,
    density_offset_kg_m3: f64,
) -> Option<f64> {
    let (q, l) = (drag.quadratic_n_s2_m2, drag.linear_n_s_m);
    if q.is_nan() || q <= 0.0 {
        return None;
    }
    let mut sum = 0.0;
    for ((z, rho), w) in grid
        .depth_m
        .iter()
        .zip(&grid.density_kg_m3)
        .zip(&grid.weight_m)
    {
        let weight = law.at(rho + density_offset_kg_m3, *z);
        if weight.is_nan() || weight <= 0.0 {
            return None;
        }
        let f = gravity_m_s2 * weight;
        // 1/v for the positive root of q·v² + l·v = f.
        sum += w * (l + (l * l + 4.0 * q * f).sqrt()) / (2.0 * f);
    }
    Some(sum)
}

/// A quasi-steady passage through the column: the body moves at the local terminal velocity
/// (quadratic and linear drag) everywhere, after starting from rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passage {
    /// Time for the passage, s: `∫ dz / v(z)` plus the start-up lag `τ·ln 2` of a start from
    /// rest under quadratic drag, `τ = M / (D_q·v₀)` (from `v = v₀·tanh(t/τ)`).
    pub time_s: f64,
    /// Terminal velocity where the passage starts, m/s.
    pub start_velocity_m_s: f64,
    /// Terminal velocity where it ends (the landing velocity of a descent), m/s.
    pub end_velocity_m_s: f64,
}

/// The quasi-steady passage of a body of inertia `mass_kg` driven by `g·law` against `drag`
/// through `grid` (offset by `density_offset_kg_m3`), downward from the surface or, with
/// `upward`, from the seabed to the surface. `None` if the driving weight is not positive
/// everywhere on the way. This is the Monte Carlo's evaluation: the time constant τ ≈ 7 s is
/// tiny against a descent of hours, so the body is at its local terminal velocity except in
/// the first few τ (tested against the full simulation).
pub fn passage(
    law: &WeightLaw,
    grid: &DepthGrid,
    gravity_m_s2: f64,
    drag: &DragCoefficients,
    mass_kg: f64,
    density_offset_kg_m3: f64,
    upward: bool,
) -> Option<Passage> {
    let (q, l) = (drag.quadratic_n_s2_m2, drag.linear_n_s_m);
    if q.is_nan() || q <= 0.0 {
        return None;
    }
    let mut sum = 0.0;
    for ((z, rho), w) in grid
        .depth_m
        .iter()
        .zip(&grid.density_kg_m3)
        .zip(&grid.weight_m)
    {
        let f = gravity_m_s2 * law.at(rho + density_offset_kg_m3, *z);
        if f.is_nan() || f <= 0.0 {
            return None;
        }
        // 1/v for the positive root of q·v² + l·v = f.
        sum += w * (l + (l * l + 4.0 * q * f).sqrt()) / (2.0 * f);
    }
    let at = |i: usize| {
        let f = gravity_m_s2
            * law.at(
                grid.density_kg_m3[i] + density_offset_kg_m3,
                grid.depth_m[i],
            );
        terminal_velocity_linear_m_s(f, drag)
    };
    let last = grid.depth_m.len().checked_sub(1)?;
    let (top, bottom) = (at(0)?, at(last)?);
    let (start, end) = if upward { (bottom, top) } else { (top, bottom) };
    let lag_s = mass_kg / (q * start) * std::f64::consts::LN_2;
    Some(Passage {
        time_s: sum + lag_s,
        start_velocity_m_s: start,
        end_velocity_m_s: end,
    })
}

/// Steady figures of a descent through a water column, with the extra facts a varying force
/// brings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiveSteady {
    /// The figures in the shape of [`Steady`]: `net_weight_kg` is the minimum over the column
    /// (the sinks check), `terminal_velocity_m_s` the seabed's, `descent_time_h` the integral.
    pub steady: Steady,
    /// Depth of the minimum net weight, m.
    pub min_net_weight_depth_m: f64,
    /// Net weight at the surface, kg.
    pub surface_net_weight_kg: f64,
    /// Net weight at the seabed, kg.
    pub seabed_net_weight_kg: f64,
    /// Water density at the surface, kg/m³.
    pub surface_density_kg_m3: f64,
    /// Water density at the seabed, kg/m³.
    pub seabed_density_kg_m3: f64,
}

/// Steady figures of `design` descending to `depth_m` through `column` (module docs).
pub fn steady_in(
    mission: &Mission,
    design: &Design,
    depth_m: f64,
    column: &WaterColumn,
) -> DiveSteady {
    let grid = DepthGrid::new(column, depth_m);
    steady_on(mission, design, &grid)
}

/// [`steady_in`] on a grid built beforehand (the interactive and Monte Carlo paths reuse it).
pub fn steady_on(mission: &Mission, design: &Design, grid: &DepthGrid) -> DiveSteady {
    let g = mission.environment.gravity_m_s2;
    let law = descent_law(mission, design);
    let drag = lander::drag_coefficients(mission, design);
    let (min_w, min_z) = minimum_weight(&law, grid, 0.0);
    let seabed = grid.seabed_m();
    let rho_top = grid.density_kg_m3.first().copied().unwrap_or(f64::NAN);
    let rho_bottom = grid.density_kg_m3.last().copied().unwrap_or(f64::NAN);
    let seabed_w = law.at(rho_bottom, seabed);
    let reaches = min_w > 0.0;
    let v = if reaches {
        terminal_velocity_linear_m_s(seabed_w * g, &drag)
    } else {
        None
    };
    let time_h = if reaches {
        steady_time_s(&law, grid, g, &drag, 0.0).map(|t| t / 3600.0)
    } else {
        None
    };
    DiveSteady {
        steady: Steady {
            net_weight_kg: min_w,
            net_force_n: min_w * g,
            drag,
            terminal_velocity_m_s: v,
            descent_time_h: time_h,
            subsidence_mm: v.map(|v| subsidence_mm(mission, v)),
        },
        min_net_weight_depth_m: min_z,
        surface_net_weight_kg: law.at(rho_top, 0.0),
        seabed_net_weight_kg: seabed_w,
        surface_density_kg_m3: rho_top,
        seabed_density_kg_m3: rho_bottom,
    }
}

/// Steady figures of `design` at `depth_m` in the model's water: the paper's closed form for
/// [`Kind::Paper`], the column integrals otherwise.
pub fn dive_steady(model: &Model, design: &Design, depth_m: f64) -> DiveSteady {
    let mission = model.mission();
    match model.kind() {
        Kind::Paper => {
            let s = paper_steady(mission, design, depth_m);
            let rho = mission.environment.water_density_kg_m3;
            DiveSteady {
                steady: s,
                min_net_weight_depth_m: 0.0,
                surface_net_weight_kg: s.net_weight_kg,
                seabed_net_weight_kg: s.net_weight_kg,
                surface_density_kg_m3: rho,
                seabed_density_kg_m3: rho,
            }
        }
        Kind::Column => steady_in(mission, design, depth_m, model.column()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::embedded;

    #[test]
    fn constant_water_law_is_the_papers_net_weight() {
        let m = embedded();
        let law = descent_law(&m, &m.design);
        let w = law.at(m.environment.water_density_kg_m3, 1234.0);
        assert!((w - lander::net_weight_kg(&m, &m.design)).abs() < 1e-9);
    }

    #[test]
    fn column_integral_reduces_to_eq_11_in_constant_water() {
        let m = embedded();
        let column = super::super::water::column(&m);
        let s = steady_in(&m, &m.design, 5133.0, &column);
        let paper = super::paper_steady(&m, &m.design, 5133.0);
        let (a, b) = (
            s.steady.descent_time_h.expect("sinks"),
            paper.descent_time_h.expect("sinks"),
        );
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
        assert!((s.steady.net_weight_kg - paper.net_weight_kg).abs() < 1e-9);
    }

    #[test]
    fn displaced_volume_and_denser_water_lift_the_lander() {
        let mut m = embedded();
        m.buoyancy.sphere_volume_m3 = 0.04;
        m.buoyancy.frame_volume_m3 = 0.3;
        m.buoyancy.reference_density_kg_m3 = Some(1000.0);
        let law = descent_law(&m, &m.design);
        let at_ref = law.at(1000.0, 0.0);
        let denser = law.at(1040.0, 0.0);
        // 40 kg/m³ more: ballast loses 392·40/2869.69 = 5.46 kg, 5 spheres and the frame gain
        // (5·0.04 + 0.3)·40 = 20 kg of lift.
        assert!((at_ref - denser - (392.0 * 40.0 / 2869.69 + 20.0)).abs() < 1e-9);
    }

    #[test]
    fn buoyancy_gain_with_depth_lowers_the_deep_net_weight() {
        let mut m = embedded();
        m.buoyancy.sphere_gain_kg_per_km = 1.0;
        let s = dive_steady(&Model::new(&m), &m.design, 5000.0);
        assert!((s.surface_net_weight_kg - s.seabed_net_weight_kg - 25.0).abs() < 1e-9);
        assert_eq!(s.min_net_weight_depth_m, 5000.0);
        assert_eq!(s.steady.net_weight_kg, s.seabed_net_weight_kg);
        // Slower than the paper's constant weight.
        let paper = super::paper_steady(&m, &m.design, 5000.0);
        assert!(s.steady.descent_time_h > paper.descent_time_h);
    }

    #[test]
    fn a_lander_that_stops_sinking_on_the_way_has_no_descent_time() {
        let mut m = embedded();
        // 40.4 kg at the surface, losing 5 spheres · 10 kg per km: zero near 808 m.
        m.buoyancy.sphere_gain_kg_per_km = 10.0;
        let s = dive_steady(&Model::new(&m), &m.design, 5133.0);
        assert!(s.surface_net_weight_kg > 0.0);
        assert!(s.steady.net_weight_kg < 0.0);
        assert_eq!(s.steady.descent_time_h, None);
        assert_eq!(s.steady.terminal_velocity_m_s, None);
    }
}
