//! The deck's checks beside the paper's three: every component's depth rating against the
//! site, the weight in air against the ship's crane, and the lift at the surface after release
//! with the top sphere half out of the water. Each has a signed margin (positive passes), like
//! [`crate::physics::Check`]. Pure.

use serde::Serialize;

use super::budget::{self, Budget, Role};
use crate::mission::{Design, Mission};
use crate::physics::ascent;

/// Which deck check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeckCheckKind {
    /// A component's depth rating against the site depth × the safety factor.
    DepthRating,
    /// Weight in air against `[ship] safe_working_load_kg`.
    SafeWorkingLoad,
    /// Lift at the surface after release with the top sphere half out of the water.
    SurfaceLift,
}

impl DeckCheckKind {
    /// Unit of value, limit and margin.
    pub fn unit(self) -> &'static str {
        match self {
            DeckCheckKind::DepthRating => "m",
            DeckCheckKind::SafeWorkingLoad | DeckCheckKind::SurfaceLift => "kg",
        }
    }
}

/// One deck check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeckCheck {
    /// Which check.
    pub kind: DeckCheckKind,
    /// What it is about, e.g. `depth rating: glass sphere` (names the component).
    pub name: String,
    /// The value: rating m, weight in air kg, lift kg.
    pub value: f64,
    /// The limit: site depth × safety factor m, the crane's load kg, 0 kg.
    pub limit: f64,
    /// Signed margin in the unit, positive passes.
    pub margin: f64,
    /// Whether it passes.
    pub pass: bool,
    /// A depth rating that is still the placeholder `lander migrate` writes (the site depth):
    /// not a data-sheet figure, so the check proves nothing until it is replaced.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub placeholder: bool,
}

impl DeckCheck {
    /// Whether the check may be counted as passed: it passes and is not a placeholder.
    pub fn holds(&self) -> bool {
        self.pass && !self.placeholder
    }
}

/// Whether a component's `rating_m` is the placeholder `lander migrate` writes for schema-1
/// files, which have no ratings: the mission's site depth exactly ([`super::migrate`]).
pub fn is_placeholder_rating(mission: &Mission, rating_m: f64) -> bool {
    rating_m == mission.site.depth_m
}

/// Lift at the surface after release, kg, with the top sphere half out of the water: the
/// ascent's net lift at 0 m ([`ascent::ascent_law`]) less half of one sphere's displaced
/// volume times the surface density (the recovery float: the crew must see it).
pub fn surface_lift_kg(
    mission: &Mission,
    budget: &Budget,
    design: &Design,
    surface_density_kg_m3: f64,
) -> f64 {
    let law = ascent::ascent_law(mission, design);
    let half_sphere = if design.spheres > 0 {
        0.5 * budget.parts[budget.sphere].displaced_volume_m3 * surface_density_kg_m3
    } else {
        0.0
    };
    law.at(surface_density_kg_m3, 0.0) - half_sphere
}

/// The design-independent part: every component's depth rating against `depth_m` ×
/// `safety_factor` (spheres only when the design carries some).
pub fn depth_ratings(budget: &Budget, depth_m: f64, safety_factor: f64) -> Vec<DeckCheck> {
    let limit = depth_m * safety_factor;
    budget
        .parts
        .iter()
        .map(|p| {
            let margin = p.depth_rating_m - limit;
            DeckCheck {
                kind: DeckCheckKind::DepthRating,
                name: format!("depth rating: {}", p.name),
                value: p.depth_rating_m,
                limit,
                margin,
                pass: margin >= 0.0,
                placeholder: false,
            }
        })
        .collect()
}

/// Weight in air against the crane's load (`None` without a `[ship]` limit).
pub fn safe_working_load(
    budget: &Budget,
    design: &Design,
    safe_working_load_kg: Option<f64>,
) -> Option<DeckCheck> {
    let swl = safe_working_load_kg?;
    let air = budget::weight_in_air_kg(budget, design.spheres, design.ballast_kg);
    Some(DeckCheck {
        kind: DeckCheckKind::SafeWorkingLoad,
        name: "weight in air vs crane".to_string(),
        value: air,
        limit: swl,
        margin: swl - air,
        pass: air <= swl,
        placeholder: false,
    })
}

/// The surface-lift check.
pub fn surface_lift(
    mission: &Mission,
    budget: &Budget,
    design: &Design,
    surface_density_kg_m3: f64,
) -> DeckCheck {
    let lift = surface_lift_kg(mission, budget, design, surface_density_kg_m3);
    DeckCheck {
        kind: DeckCheckKind::SurfaceLift,
        name: "lift at surface, top sphere half out".to_string(),
        value: lift,
        limit: 0.0,
        margin: lift,
        pass: lift > 0.0,
        placeholder: false,
    }
}

/// Every deck check of `design` at `depth_m`: the ratings (one per component), the crane and
/// the surface lift.
pub fn all(
    mission: &Mission,
    budget: &Budget,
    design: &Design,
    depth_m: f64,
    safety_factor: f64,
    safe_working_load_kg: Option<f64>,
) -> Vec<DeckCheck> {
    let rho0 = crate::physics::water::column(mission).density_kg_m3(0.0);
    let mut checks: Vec<DeckCheck> = depth_ratings(budget, depth_m, safety_factor)
        .into_iter()
        .zip(&budget.parts)
        .filter(|(_, p)| p.role != Role::Sphere || design.spheres > 0)
        .map(|(mut c, p)| {
            c.placeholder = is_placeholder_rating(mission, p.depth_rating_m);
            c
        })
        .collect();
    checks.extend(safe_working_load(budget, design, safe_working_load_kg));
    checks.push(surface_lift(mission, budget, design, rho0));
    checks
}
