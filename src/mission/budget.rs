//! The buoyancy budget as the mission file writes it (schema 2, `[[component]]`): each part
//! with its weight in air and in water (and the water density it was weighed in), its depth
//! rating and whether it is dropped with the weight stack at release, and the check that
//! resolves the list into a [`Budget`]. Plain data and validation; what the deck computes with a
//! budget (the physics' equivalent numbers, the weight lifted) lives in `deck::budget`.

use serde::{Deserialize, Serialize};

use super::FieldError;
use super::error::{err, fmt_value, range};

/// Most components in a budget, and most of one component.
pub const MAX_COMPONENTS: usize = 1000;
/// Most pieces of one component.
pub const MAX_COUNT: i64 = 10_000;
/// Heaviest single component accepted, kg in air.
pub const MAX_COMPONENT_KG: f64 = 100_000.0;

/// What a component is in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A fixed part of the frame (structure, foam, release, instruments): `count` pieces.
    #[default]
    Fixed,
    /// One flotation sphere; how many the design's `spheres` says.
    Sphere,
    /// The weight-stack material; how much the design's `ballast_kg` says (always dropped).
    Ballast,
}

impl Role {
    /// The role's name as written in the file.
    pub fn name(self) -> &'static str {
        match self {
            Role::Fixed => "fixed",
            Role::Sphere => "sphere",
            Role::Ballast => "ballast",
        }
    }
}

/// One `[[component]]` entry as written in the mission file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Component {
    /// What it is, e.g. `glass sphere 17" NMS-FS-6700-17RO`.
    pub name: String,
    /// `fixed` (default), `sphere` or `ballast`.
    #[serde(default)]
    pub role: Role,
    /// Pieces of a fixed part (default 1); not given for spheres and ballast.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<i64>,
    /// Weight in air of one piece, kg (not for ballast: give `density_kg_m3`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_in_air_kg: Option<f64>,
    /// Weight in water of one piece, kg; negative for buoyant parts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_in_water_kg: Option<f64>,
    /// Density of the water `weight_in_water_kg` was measured in, kg/m³ (1000 fresh water,
    /// about 1025 sea water at the surface).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_in_density_kg_m3: Option<f64>,
    /// Volume of water one piece displaces, m³; default `(air − water)/measured density`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displaced_volume_m3: Option<f64>,
    /// Density of the weight-stack material, kg/m³ (ballast only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Depth the part is rated to, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_rating_m: Option<f64>,
    /// Whether the part is dropped with the weight stack at release (fixed parts only).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub dropped: bool,
}

/// A checked component with every figure resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Name.
    pub name: String,
    /// Role.
    pub role: Role,
    /// Pieces (1 for spheres and ballast: per sphere / per kg figures).
    pub count: u32,
    /// Weight in air of one piece, kg (ballast: 1 kg, per kg of stack).
    pub weight_in_air_kg: f64,
    /// Weight in water of one piece at `measured_in_density_kg_m3`, kg.
    pub weight_in_water_kg: f64,
    /// Density the weight in water holds at, kg/m³.
    pub measured_in_density_kg_m3: f64,
    /// Displaced volume of one piece, m³.
    pub displaced_volume_m3: f64,
    /// Depth rating, m.
    pub depth_rating_m: f64,
    /// Dropped at release.
    pub dropped: bool,
}

/// A checked buoyancy budget: the fixed parts, the sphere and the ballast material.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Every component, in file order.
    pub parts: Vec<Part>,
    /// Index of the sphere in `parts`.
    pub sphere: usize,
    /// Index of the ballast in `parts`.
    pub ballast: usize,
    /// The weight-stack material's density as written, kg/m³.
    pub ballast_density_kg_m3: f64,
}

fn key(i: usize, field: &str) -> String {
    format!("component[{i}].{field}")
}

fn need(i: usize, field: &str, value: Option<f64>, what: &str) -> Result<f64, FieldError> {
    value.ok_or_else(|| err(&key(i, field), "(missing)", format!("is required: {what}")))
}

fn density(k: &str, v: f64) -> Result<(), FieldError> {
    range(
        k,
        v,
        Some((900.0, false)),
        Some((1100.0, false)),
        "kg/m³ (fresh to sea water)",
    )
}

/// Checks the `[[component]]` list and resolves each entry: every part has a weight in air and
/// in water with its density (or, for ballast, a material density), a positive whole count, a
/// positive depth rating; exactly one sphere and one ballast entry, at least one fixed part.
pub fn check(components: &[Component]) -> Result<Budget, FieldError> {
    if components.len() > MAX_COMPONENTS {
        return Err(err(
            "component",
            format!("{} entries", components.len()),
            format!("at most {MAX_COMPONENTS} components"),
        ));
    }
    let mut parts = Vec::with_capacity(components.len());
    let mut ballast_density_kg_m3 = f64::NAN;
    let (mut sphere, mut ballast) = (None, None);
    for (i, c) in components.iter().enumerate() {
        if c.name.trim().is_empty() {
            return Err(err(&key(i, "name"), "\"\"", "must name the part"));
        }
        let count = count_of(i, c)?;
        let rating = need(
            i,
            "depth_rating_m",
            c.depth_rating_m,
            "the depth the part is rated to, m",
        )?;
        range(
            &key(i, "depth_rating_m"),
            rating,
            Some((0.0, true)),
            Some((20_000.0, false)),
            "m",
        )?;
        let part = if c.role == Role::Ballast {
            let (part, rho_b) = ballast_part(i, c, rating)?;
            ballast_density_kg_m3 = rho_b;
            part
        } else {
            weighed_part(i, c, count, rating)?
        };
        let slot = match c.role {
            Role::Sphere => Some(&mut sphere),
            Role::Ballast => Some(&mut ballast),
            Role::Fixed => None,
        };
        if let Some(slot) = slot {
            if let Some(first) = *slot {
                return Err(err(
                    &key(i, "role"),
                    format!("\"{}\"", c.role.name()),
                    format!(
                        "component[{first}] is already the {}: list one {} entry",
                        c.role.name(),
                        c.role.name()
                    ),
                ));
            }
            *slot = Some(i);
        }
        parts.push(part);
    }
    let (sphere, ballast) = every_role(&parts, sphere, ballast)?;
    Ok(Budget {
        parts,
        sphere,
        ballast,
        ballast_density_kg_m3,
    })
}

/// The pieces of component `i`: `count` of a fixed part (default 1), 1 for the sphere and the
/// ballast (the design says how many), which must not give one.
fn count_of(i: usize, c: &Component) -> Result<u32, FieldError> {
    match (c.role, c.count) {
        (Role::Fixed, None) => Ok(1),
        (Role::Fixed, Some(n)) if (1..=MAX_COUNT).contains(&n) => Ok(n as u32),
        (Role::Fixed, Some(n)) => Err(err(
            &key(i, "count"),
            n,
            format!("must be a whole number from 1 to {MAX_COUNT}"),
        )),
        (role, Some(n)) => Err(err(
            &key(i, "count"),
            n,
            format!(
                "must not be given for a {} (the design sets how many)",
                role.name()
            ),
        )),
        (_, None) => Ok(1),
    }
}

/// The ballast entry `i` resolved per kg of stack, with its material density in kg/m³: only
/// the density is given (the design sets the mass).
fn ballast_part(i: usize, c: &Component, rating: f64) -> Result<(Part, f64), FieldError> {
    for (field, v) in [
        ("weight_in_air_kg", c.weight_in_air_kg),
        ("weight_in_water_kg", c.weight_in_water_kg),
        ("displaced_volume_m3", c.displaced_volume_m3),
    ] {
        if let Some(v) = v {
            return Err(err(
                &key(i, field),
                fmt_value(v),
                "must not be given for the ballast: give its material's density_kg_m3 \
                 (the design sets its mass)",
            ));
        }
    }
    let rho_b = need(
        i,
        "density_kg_m3",
        c.density_kg_m3,
        "the weight-stack material's density, kg/m³",
    )?;
    range(
        &key(i, "density_kg_m3"),
        rho_b,
        Some((1100.0, true)),
        Some((25_000.0, false)),
        "kg/m³",
    )?;
    // Per kg of stack: volume 1/ρ_b; the weight in water is taken at the measured
    // density 1000 only for display, the model uses ρ_b itself.
    let part = Part {
        name: c.name.clone(),
        role: Role::Ballast,
        count: 1,
        weight_in_air_kg: 1.0,
        weight_in_water_kg: 1.0 - 1000.0 / rho_b,
        measured_in_density_kg_m3: 1000.0,
        displaced_volume_m3: 1.0 / rho_b,
        depth_rating_m: rating,
        dropped: true,
    };
    Ok((part, rho_b))
}

/// A fixed part or the sphere, entry `i`: weighed in air and in water (at a stated density),
/// its displaced volume given or `(air − water)/density`.
fn weighed_part(i: usize, c: &Component, count: u32, rating: f64) -> Result<Part, FieldError> {
    if let Some(v) = c.density_kg_m3 {
        return Err(err(
            &key(i, "density_kg_m3"),
            fmt_value(v),
            "is for the ballast only: give weight_in_air_kg and weight_in_water_kg",
        ));
    }
    let air = need(
        i,
        "weight_in_air_kg",
        c.weight_in_air_kg,
        "the weight in air of one piece, kg",
    )?;
    range(
        &key(i, "weight_in_air_kg"),
        air,
        Some((0.0, true)),
        Some((MAX_COMPONENT_KG, false)),
        "kg",
    )?;
    let water = need(
        i,
        "weight_in_water_kg",
        c.weight_in_water_kg,
        "the weight in water of one piece, kg (negative for buoyant parts)",
    )?;
    range(
        &key(i, "weight_in_water_kg"),
        water,
        Some((-MAX_COMPONENT_KG, false)),
        Some((air, false)),
        "kg (at most the weight in air)",
    )?;
    let rho = need(
        i,
        "measured_in_density_kg_m3",
        c.measured_in_density_kg_m3,
        "the density of the water the weight in water was measured in, kg/m³ \
         (1000 fresh, about 1025 sea water)",
    )?;
    density(&key(i, "measured_in_density_kg_m3"), rho)?;
    let volume = match c.displaced_volume_m3 {
        Some(v) => {
            range(
                &key(i, "displaced_volume_m3"),
                v,
                Some((0.0, false)),
                Some((100.0, false)),
                "m³",
            )?;
            v
        }
        None => (air - water) / rho,
    };
    if c.dropped && c.role == Role::Sphere {
        return Err(err(
            &key(i, "dropped"),
            "true",
            "a sphere is never dropped at release",
        ));
    }
    Ok(Part {
        name: c.name.clone(),
        role: c.role,
        count,
        weight_in_air_kg: air,
        weight_in_water_kg: water,
        measured_in_density_kg_m3: rho,
        displaced_volume_m3: volume,
        depth_rating_m: rating,
        dropped: c.dropped,
    })
}

/// The indices of the sphere and the ballast, once every role is present: at least one fixed
/// part (the frame), the sphere and the ballast.
fn every_role(
    parts: &[Part],
    sphere: Option<usize>,
    ballast: Option<usize>,
) -> Result<(usize, usize), FieldError> {
    let entries = || format!("{} entries", parts.len());
    if !parts.iter().any(|p| p.role == Role::Fixed) {
        return Err(err(
            "component",
            entries(),
            "must list the frame: at least one component with role = \"fixed\"",
        ));
    }
    let sphere = sphere.ok_or_else(|| {
        err(
            "component",
            entries(),
            "must list the flotation sphere: one component with role = \"sphere\"",
        )
    })?;
    let ballast = ballast.ok_or_else(|| {
        err(
            "component",
            entries(),
            "must list the weight stack's material: one component with role = \"ballast\" \
             and density_kg_m3",
        )
    })?;
    Ok((sphere, ballast))
}
