//! What is on deck as the mission file writes it (schema 2, `[inventory]`): weights (mass
//! each × count), plates (area and mass each) and spheres, and the check that turns the table
//! into the pieces on hand ([`Stock`]). Plain data and validation; the designs an inventory
//! can build are enumerated in `deck::inventory`.

use serde::{Deserialize, Serialize};

use super::FieldError;
use super::error::{err, fmt_value, range};

/// Most kinds of weight or plate in an inventory.
pub const MAX_KINDS: usize = 100;
/// Most pieces of one kind.
pub const MAX_PIECES: i64 = 10_000;
fn one() -> i64 {
    1
}

/// One kind of weight: `count` pieces of `mass_kg` each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightKind {
    /// Label on deck (default `"<mass> kg weight"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Mass of one piece in air, kg.
    pub mass_kg: f64,
    /// Pieces on board.
    pub count: i64,
}

/// One kind of plate (the bottom of the weight stack).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateKind {
    /// Label on deck (default `"plate <area> m²"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Bottom area, m².
    pub area_m2: f64,
    /// Mass in air, kg (part of the ballast).
    pub mass_kg: f64,
    /// Pieces on board (default 1).
    #[serde(default = "one")]
    pub count: i64,
}

/// The `[inventory]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inventory {
    /// Flotation spheres on board.
    pub spheres: i64,
    /// Weights, `[[inventory.weight]]`.
    #[serde(default, rename = "weight")]
    pub weights: Vec<WeightKind>,
    /// Plates, `[[inventory.plate]]`.
    #[serde(default, rename = "plate")]
    pub plates: Vec<PlateKind>,
    /// Whether the weight stack comes back after a dive (default false: it stays on the
    /// seabed, so a cruise uses up the weights and plates).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub weights_recovered: bool,
}

impl WeightKind {
    /// The label shown in loading lists.
    pub fn label(&self) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| format!("{} kg weight", fmt_value(self.mass_kg)))
    }
}

impl PlateKind {
    /// The label shown in loading lists.
    pub fn label(&self) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| format!("plate {} m²", fmt_value(self.area_m2)))
    }
}

/// Pieces on hand: spheres, and a count per weight kind and per plate kind.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Stock {
    /// Spheres.
    pub spheres: u32,
    /// Per weight kind, in inventory order.
    pub weights: Vec<u32>,
    /// Per plate kind, in inventory order.
    pub plates: Vec<u32>,
}

fn count(key: &str, n: i64) -> Result<u32, FieldError> {
    if (0..=MAX_PIECES).contains(&n) {
        Ok(n as u32)
    } else {
        Err(err(
            key,
            n,
            format!("must be a whole number from 0 to {MAX_PIECES}"),
        ))
    }
}

impl Inventory {
    /// Checks every value (counts whole and not negative, masses and areas positive) and
    /// returns the full stock.
    pub fn check(&self) -> Result<Stock, FieldError> {
        let spheres = count("inventory.spheres", self.spheres)?;
        for (what, n) in [("weight", self.weights.len()), ("plate", self.plates.len())] {
            if n > MAX_KINDS {
                return Err(err(
                    &format!("inventory.{what}"),
                    format!("{n} entries"),
                    format!("at most {MAX_KINDS} kinds"),
                ));
            }
        }
        let mut weights = Vec::with_capacity(self.weights.len());
        for (i, w) in self.weights.iter().enumerate() {
            range(
                &format!("inventory.weight[{i}].mass_kg"),
                w.mass_kg,
                Some((0.0, true)),
                Some((10_000.0, false)),
                "kg",
            )?;
            weights.push(count(&format!("inventory.weight[{i}].count"), w.count)?);
        }
        let mut plates = Vec::with_capacity(self.plates.len());
        for (i, p) in self.plates.iter().enumerate() {
            range(
                &format!("inventory.plate[{i}].area_m2"),
                p.area_m2,
                Some((0.0, true)),
                Some((100.0, false)),
                "m²",
            )?;
            range(
                &format!("inventory.plate[{i}].mass_kg"),
                p.mass_kg,
                Some((0.0, false)),
                Some((10_000.0, false)),
                "kg",
            )?;
            plates.push(count(&format!("inventory.plate[{i}].count"), p.count)?);
        }
        Ok(Stock {
            spheres,
            weights,
            plates,
        })
    }
}
