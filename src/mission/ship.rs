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
    /// Transit speed between stations, knots (default [`DEFAULT_SPEED_KN`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kn: Option<f64>,
    /// Ship time on station besides the dive itself, h: deployment before the drop and
    /// recovery after the surfacing, half each (default [`DEFAULT_STATION_OVERHEAD_H`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station_overhead_h: Option<f64>,
}

/// Transit speed without `[ship] speed_kn`, knots (a typical research vessel's economical
/// cruising speed).
pub const DEFAULT_SPEED_KN: f64 = 10.0;
/// Slowest and fastest `[ship] speed_kn`, knots (a drifting ship to a fast patrol vessel).
pub const SPEED_RANGE_KN: (f64, f64) = (0.5, 40.0);
/// Ship time on station without `[ship] station_overhead_h`, h (ASSUMED: an hour to deploy and
/// an hour to find and recover the lander).
pub const DEFAULT_STATION_OVERHEAD_H: f64 = 2.0;
/// Longest `[ship] station_overhead_h`, h.
pub const MAX_STATION_OVERHEAD_H: f64 = 48.0;

impl Ship {
    /// The transit speed, knots.
    pub fn speed_kn(&self) -> f64 {
        self.speed_kn.unwrap_or(DEFAULT_SPEED_KN)
    }

    /// The ship time on station besides the dive, h.
    pub fn station_overhead_h(&self) -> f64 {
        self.station_overhead_h
            .unwrap_or(DEFAULT_STATION_OVERHEAD_H)
    }
}

/// Checks the `[ship]` table.
pub fn check(ship: &Ship) -> Result<(), FieldError> {
    range(
        "ship.safe_working_load_kg",
        ship.safe_working_load_kg,
        Some((0.0, true)),
        Some((1_000_000.0, false)),
        "kg",
    )?;
    if let Some(v) = ship.speed_kn {
        range(
            "ship.speed_kn",
            v,
            Some((SPEED_RANGE_KN.0, false)),
            Some((SPEED_RANGE_KN.1, false)),
            "kn",
        )?;
    }
    if let Some(v) = ship.station_overhead_h {
        range(
            "ship.station_overhead_h",
            v,
            Some((0.0, false)),
            Some((MAX_STATION_OVERHEAD_H, false)),
            "h",
        )?;
    }
    Ok(())
}
