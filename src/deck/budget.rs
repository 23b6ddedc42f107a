//! The buoyancy budget: the lander as a list of components, each with its weight in air and in
//! water (and the water density it was weighed in), its depth rating and whether it is dropped
//! with the weight stack at release. The components and their check are plain data in
//! [`crate::mission::budget`] (re-exported here); this module computes with them. Pure: no I/O.
//!
//! **Physics.** A part of mass `m` (kg, its weight in air) displacing a volume `V` (m³) weighs
//! `w(ρ) = m − ρ·V` in water of density ρ (Archimedes). Weighed at `ρ_meas` it shows `w_meas`,
//! so `V = (m − w_meas)/ρ_meas` unless the data sheet gives `V`, and at any other density
//! `w(ρ) = w_meas − V·(ρ − ρ_meas)`. Buoyant parts have a negative weight in water.
//!
//! **Reduction to the paper's model.** The paper's three numbers are such a budget: the frame
//! (211 kg in air, −85 kg in water, Sec. 2.1 and Appendix B), one sphere (−26 kg in water) and
//! the weight stack's material (2869.69 kg/m³). [`Equivalent::of`] sums the components into those
//! numbers at the mission's reference density; the physics then uses them unchanged, so a
//! component list with the paper's values reproduces every figure of the schema-1 file exactly
//! (in constant water every `V·(ρ − ρ_ref)` term is zero and is left out).

pub use crate::mission::budget::{
    Budget, Component, MAX_COMPONENT_KG, MAX_COMPONENTS, MAX_COUNT, Part, Role, check,
};

impl Part {
    /// Weight in water of one piece in water of density `rho_kg_m3`, kg (module docs). At the
    /// measured density it is the measured value itself, bit for bit.
    pub fn weight_in_water_at_kg(&self, rho_kg_m3: f64) -> f64 {
        if rho_kg_m3 == self.measured_in_density_kg_m3 {
            self.weight_in_water_kg
        } else {
            self.weight_in_water_kg
                - self.displaced_volume_m3 * (rho_kg_m3 - self.measured_in_density_kg_m3)
        }
    }
}

/// The budget reduced to the numbers the physics uses (the schema-1 `[lander]`, `[buoyancy]`
/// and `[ascent]` values), at the reference density `reference_density_kg_m3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equivalent {
    /// Frame mass in air (every fixed part), kg.
    pub frame_mass_kg: f64,
    /// Net buoyancy of the frame at the reference density, kg of lift.
    pub frame_net_buoyancy_kg: f64,
    /// Net buoyancy of one sphere at the reference density, kg of lift.
    pub sphere_buoyancy_kg: f64,
    /// Weight-stack material density, kg/m³.
    pub ballast_density_kg_m3: f64,
    /// Volume the frame displaces, m³.
    pub frame_volume_m3: f64,
    /// Volume one sphere displaces, m³.
    pub sphere_volume_m3: f64,
    /// Mass in air of the fixed parts dropped at release, kg.
    pub dropped_hardware_mass_kg: f64,
    /// Their weight in water at the reference density, kg.
    pub dropped_hardware_weight_in_water_kg: f64,
}

impl Equivalent {
    /// Sums the budget at `reference_density_kg_m3` (module docs).
    pub fn of(budget: &Budget, reference_density_kg_m3: f64) -> Self {
        let rho = reference_density_kg_m3;
        let mut e = Equivalent {
            frame_mass_kg: 0.0,
            frame_net_buoyancy_kg: 0.0,
            sphere_buoyancy_kg: 0.0,
            ballast_density_kg_m3: budget.ballast_density_kg_m3,
            frame_volume_m3: 0.0,
            sphere_volume_m3: budget.parts[budget.sphere].displaced_volume_m3,
            dropped_hardware_mass_kg: 0.0,
            dropped_hardware_weight_in_water_kg: 0.0,
        };
        e.sphere_buoyancy_kg = -budget.parts[budget.sphere].weight_in_water_at_kg(rho);
        for p in budget.parts.iter().filter(|p| p.role == Role::Fixed) {
            let n = f64::from(p.count);
            let w = p.weight_in_water_at_kg(rho);
            e.frame_mass_kg += n * p.weight_in_air_kg;
            e.frame_net_buoyancy_kg -= n * w;
            e.frame_volume_m3 += n * p.displaced_volume_m3;
            if p.dropped {
                e.dropped_hardware_mass_kg += n * p.weight_in_air_kg;
                e.dropped_hardware_weight_in_water_kg += n * w;
            }
        }
        e
    }
}

/// Weight in air of the whole lander as lifted over the side, kg: the frame, `spheres`
/// spheres and the weight stack of `ballast_kg` (which includes its plate).
pub fn weight_in_air_kg(budget: &Budget, spheres: u32, ballast_kg: f64) -> f64 {
    let frame: f64 = budget
        .parts
        .iter()
        .filter(|p| p.role == Role::Fixed)
        .map(|p| f64::from(p.count) * p.weight_in_air_kg)
        .sum();
    frame + f64::from(spheres) * budget.parts[budget.sphere].weight_in_air_kg + ballast_kg
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn paper() -> Vec<Component> {
        let c = |name: &str, role, air: Option<f64>, water: Option<f64>, rating| Component {
            name: name.into(),
            role,
            count: None,
            weight_in_air_kg: air,
            weight_in_water_kg: water,
            measured_in_density_kg_m3: air.map(|_| 1000.0),
            displaced_volume_m3: None,
            density_kg_m3: None,
            depth_rating_m: Some(rating),
            dropped: false,
        };
        let mut ballast = c("steel", Role::Ballast, None, None, 11000.0);
        ballast.density_kg_m3 = Some(2869.69);
        vec![
            c("frame", Role::Fixed, Some(211.0), Some(-85.0), 6000.0),
            c("sphere", Role::Sphere, Some(17.0), Some(-26.0), 6700.0),
            ballast,
        ]
    }

    #[test]
    fn the_paper_budget_gives_the_paper_numbers_exactly() {
        let b = check(&paper()).unwrap();
        let e = Equivalent::of(&b, 1000.0);
        assert_eq!(e.frame_mass_kg, 211.0);
        assert_eq!(e.frame_net_buoyancy_kg, 85.0);
        assert_eq!(e.sphere_buoyancy_kg, 26.0);
        assert_eq!(e.ballast_density_kg_m3, 2869.69);
        assert!((e.sphere_volume_m3 - 0.043).abs() < 1e-12);
        assert_eq!(weight_in_air_kg(&b, 5, 392.0), 211.0 + 85.0 + 392.0);
    }

    #[test]
    fn sea_water_moves_the_fresh_water_figures_by_the_volume() {
        let b = check(&paper()).unwrap();
        let e = Equivalent::of(&b, 1025.0);
        // Sphere: 0.043 m³ displaced gains 0.043·25 = 1.075 kg of lift.
        assert!((e.sphere_buoyancy_kg - 27.075).abs() < 1e-9);
        // Frame: V = (211 + 85)/1000 = 0.296 m³, gains 7.4 kg.
        assert!((e.frame_net_buoyancy_kg - 92.4).abs() < 1e-9);
    }

    #[test]
    fn bad_components_name_the_field() {
        let mut c = paper();
        c[0].weight_in_air_kg = None;
        let e = check(&c).unwrap_err();
        assert_eq!(e.key, "component[0].weight_in_air_kg");
        let mut c = paper();
        c[0].count = Some(-2);
        let e = check(&c).unwrap_err();
        assert_eq!(e.key, "component[0].count");
        assert!(e.allowed.contains("whole number from 1"), "{e}");
        let mut c = paper();
        c[1].depth_rating_m = Some(0.0);
        assert_eq!(check(&c).unwrap_err().key, "component[1].depth_rating_m");
        let mut c = paper();
        c[1].weight_in_water_kg = Some(30.0);
        assert_eq!(
            check(&c).unwrap_err().key,
            "component[1].weight_in_water_kg"
        );
        let mut c = paper();
        c.remove(1);
        assert!(check(&c).unwrap_err().allowed.contains("sphere"));
        let mut c = paper();
        c.push(c[1].clone());
        assert_eq!(check(&c).unwrap_err().key, "component[3].role");
    }
}
