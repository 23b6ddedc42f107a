//! A design in a real water column: the net weight that changes with density and depth, the
//! densities at which the mission's buoyancies hold, the heave dynamics that integrate it and
//! the depth grid the column integrals use. The formula is in the `dive` module's docs;
//! this file names no module of `physics` but the forces and the water, so the model and the
//! dive's steady figures can both build on it (the `dive` module re-exports it).

use super::lander::{self, DragCoefficients, Dynamics};
use super::water::WaterColumn;
use crate::mission::{Design, Mission};

/// Largest spacing of the depth grid the steady integrals use, m.
pub const GRID_SPACING_M: f64 = 25.0;

/// A net weight in water `W = base + per_density·ρ + per_depth·z`, kg, with ρ in kg/m³ and z in
/// m (positive down). Positive sinks (descent) or lifts (ascent, see the ascent module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightLaw {
    /// Constant part, kg.
    pub base_kg: f64,
    /// Change per kg/m³ of water density, m³ (minus the displaced volume).
    pub per_density_m3: f64,
    /// Change per metre of depth, kg/m.
    pub per_depth_kg_m: f64,
}

impl WeightLaw {
    /// The weight, kg, in water of density `density_kg_m3` at depth `depth_m`.
    #[inline]
    pub fn at(&self, density_kg_m3: f64, depth_m: f64) -> f64 {
        self.base_kg + self.per_density_m3 * density_kg_m3 + self.per_depth_kg_m * depth_m
    }
}

/// The density at which `[lander]`'s net buoyancies hold, kg/m³ (`[buoyancy]`, default the
/// environment's density).
pub fn reference_density_kg_m3(mission: &Mission) -> f64 {
    mission
        .buoyancy
        .reference_density_kg_m3
        .unwrap_or(mission.environment.water_density_kg_m3)
}

/// The density at which `lander.sphere_buoyancy_kg` holds, kg/m³ (`[buoyancy]`'s per-part
/// value, else the common reference density).
pub fn sphere_reference_density_kg_m3(mission: &Mission) -> f64 {
    mission
        .buoyancy
        .sphere_reference_density_kg_m3
        .unwrap_or_else(|| reference_density_kg_m3(mission))
}

/// The density at which `lander.frame_net_buoyancy_kg` holds, kg/m³ (as for the spheres).
pub fn frame_reference_density_kg_m3(mission: &Mission) -> f64 {
    mission
        .buoyancy
        .frame_reference_density_kg_m3
        .unwrap_or_else(|| reference_density_kg_m3(mission))
}

/// Volume of water one kg (in air) of the weight stack displaces, m³/kg: `1/ρ_b`, or with
/// `buoyancy.ballast_reference_density_kg_m3 = ρ_ref` the volume that makes Appendix B's weight
/// in water `1 − ρ_w/ρ_b` per kg hold at ρ_ref: `ρ_w/(ρ_b·ρ_ref)`.
pub fn ballast_volume_m3_per_kg(mission: &Mission) -> f64 {
    let rho_b = mission.lander.ballast_density_kg_m3;
    match mission.buoyancy.ballast_reference_density_kg_m3 {
        Some(rho_ref) => mission.environment.water_density_kg_m3 / (rho_b * rho_ref),
        None => 1.0 / rho_b,
    }
}

/// Whether the mission is the paper's model: constant density and constant buoyancies. Then
/// every figure comes from the closed forms of [`super::lander`] unchanged. Decided once, when
/// the model is built (`Model::new`).
pub fn is_paper_model(mission: &Mission) -> bool {
    mission.water.model == crate::mission::dive::WaterModel::Constant
        && mission.buoyancy == crate::mission::dive::BuoyancySpec::default()
}

/// Net weight of the whole lander on its way down as a [`WeightLaw`] (module docs).
pub fn descent_law(mission: &Mission, design: &Design) -> WeightLaw {
    let l = &mission.lander;
    let b = &mission.buoyancy;
    let n = f64::from(design.spheres);
    let rho_s = sphere_reference_density_kg_m3(mission);
    let rho_f = frame_reference_density_kg_m3(mission);
    WeightLaw {
        base_kg: design.ballast_kg
            - n * (l.sphere_buoyancy_kg - b.sphere_volume_m3 * rho_s)
            - (l.frame_net_buoyancy_kg - b.frame_volume_m3 * rho_f)
            + l.weight_trim_kg,
        per_density_m3: -design.ballast_kg * ballast_volume_m3_per_kg(mission)
            - n * b.sphere_volume_m3
            - b.frame_volume_m3,
        per_depth_kg_m: -n * b.sphere_gain_kg_per_km / 1000.0,
    }
}

/// The heave equation (Eq. 3) with a net force that follows the water column:
/// `(M_RB + M_A)·dv/dt = g·W(ρ(z), z) − D_q·v|v| − D_l·v`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiveHeave {
    /// M_RB + M_A, kg.
    pub mass_kg: f64,
    /// g, m/s².
    pub gravity_m_s2: f64,
    /// Net weight law.
    pub law: WeightLaw,
    /// Drag coefficients.
    pub drag: DragCoefficients,
    /// The water.
    pub column: WaterColumn,
}

impl DiveHeave {
    /// The descent dynamics of `design` in `mission`'s water.
    pub fn new(mission: &Mission, design: &Design, column: WaterColumn) -> Self {
        DiveHeave {
            mass_kg: lander::total_mass_kg(mission, design),
            gravity_m_s2: mission.environment.gravity_m_s2,
            law: descent_law(mission, design),
            drag: lander::drag_coefficients(mission, design),
            column,
        }
    }
}

impl Dynamics for DiveHeave {
    #[inline]
    fn acceleration_m_s2(&self, depth_m: f64, velocity_m_s: f64) -> f64 {
        let w = self.law.at(self.column.density_kg_m3(depth_m), depth_m);
        (self.gravity_m_s2 * w - self.drag.force_n(velocity_m_s)) / self.mass_kg
    }
}

/// Nodes of a uniform depth grid from the surface to a depth, with the water density at each
/// and Simpson weights, so the integrals over the column are dot products.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthGrid {
    /// Node depths, m, from 0 to the seabed (an odd count ≥ 3).
    pub depth_m: Vec<f64>,
    /// Water density at each node, kg/m³.
    pub density_kg_m3: Vec<f64>,
    /// Simpson weights, m (they sum to the seabed depth).
    pub weight_m: Vec<f64>,
}

impl DepthGrid {
    /// A grid from 0 to `depth_m` with spacing at most [`GRID_SPACING_M`].
    pub fn new(column: &WaterColumn, depth_m: f64) -> Self {
        let depth_m = if depth_m.is_finite() && depth_m > 0.0 {
            depth_m
        } else {
            0.0
        };
        let mut intervals = ((depth_m / GRID_SPACING_M).ceil() as usize).max(2);
        if intervals % 2 == 1 {
            intervals += 1;
        }
        let h = depth_m / intervals as f64;
        let mut z = Vec::with_capacity(intervals + 1);
        let mut rho = Vec::with_capacity(intervals + 1);
        let mut w = Vec::with_capacity(intervals + 1);
        for i in 0..=intervals {
            let zi = i as f64 * h;
            z.push(zi);
            rho.push(column.density_kg_m3(zi));
            let k = if i == 0 || i == intervals {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w.push(k * h / 3.0);
        }
        DepthGrid {
            depth_m: z,
            density_kg_m3: rho,
            weight_m: w,
        }
    }

    /// A grid from 0 through every depth of `stops_m` (ascending, positive; others are
    /// skipped): composite Simpson on each stretch between two stops, with an even number of
    /// intervals (at least two) of at most [`GRID_SPACING_M`]. Also returns, per stop kept,
    /// its node (on the stop, to rounding) and the end weight there (a third of the spacing
    /// just above it, m): the integral down to a stop is the weighted sum over the nodes
    /// above it plus that end weight times the value at the stop. Through one stop it is
    /// [`DepthGrid::new`]'s grid.
    pub fn through(column: &WaterColumn, stops_m: &[f64]) -> (Self, Vec<(usize, f64)>) {
        let mut g = DepthGrid {
            depth_m: vec![0.0],
            density_kg_m3: vec![column.density_kg_m3(0.0)],
            weight_m: vec![0.0],
        };
        let mut stops = Vec::with_capacity(stops_m.len());
        let mut top = 0.0;
        for &bottom in stops_m {
            if !(bottom.is_finite() && bottom > top) {
                continue;
            }
            let span = bottom - top;
            let mut intervals = ((span / GRID_SPACING_M).ceil() as usize).max(2);
            if intervals % 2 == 1 {
                intervals += 1;
            }
            let h = span / intervals as f64;
            let first = g.depth_m.len() - 1;
            g.weight_m[first] += h / 3.0;
            for i in 1..=intervals {
                let zi = top + i as f64 * h;
                g.depth_m.push(zi);
                g.density_kg_m3.push(column.density_kg_m3(zi));
                let k = if i == intervals {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                g.weight_m.push(k * h / 3.0);
            }
            stops.push((g.depth_m.len() - 1, h / 3.0));
            top = bottom;
        }
        (g, stops)
    }

    /// The seabed depth, m.
    pub fn seabed_m(&self) -> f64 {
        self.depth_m.last().copied().unwrap_or(0.0)
    }
}
