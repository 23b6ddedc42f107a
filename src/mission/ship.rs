//! The ship as the mission file writes it (schema 2, `[ship]`) and its check.

use serde::{Deserialize, Serialize};

use super::FieldError;
use super::error::range;

/// The `[ship]` table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ship {
    /// Safe working load of the crane or A-frame that lifts the lander over the side, kg.
    pub safe_working_load_kg: f64,
}

/// Checks the `[ship]` table.
pub fn check(ship: &Ship) -> Result<(), FieldError> {
    range(
        "ship.safe_working_load_kg",
        ship.safe_working_load_kg,
        Some((0.0, true)),
        Some((1_000_000.0, false)),
        "kg",
    )
}
