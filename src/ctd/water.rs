//! Missions that take their water from a CTD cast (`[water] model = "cast"`).
//!
//! The mission loader reads the cast file (I/O stays in the loader) and hands its bytes to
//! [`fill`], which parses and processes them (pure) and writes the profile into the mission's
//! `[water]` as Absolute Salinity and Conservative Temperature at the bin depths — the same
//! TEOS-10 table the physics already builds for `model = "teos10"` (`physics::water`).
//!
//! A cast that stops above the seabed holds its deepest temperature and salinity below (the
//! density still grows with pressure there); [`deep_water`] says where the cast stops and how
//! much the landing time would change were that deep water 0.05 kg/m³ denser.

use std::path::Path;

use super::cnv;
use super::profile::{self, Options};
pub use crate::mission::dive::CastInfo;
use crate::mission::dive::{SalinityScale, TemperatureScale, WaterModel};
use crate::mission::validate::err;
use crate::mission::{Design, FieldError, Mission};
use crate::physics::{self, Model, Outcome};

/// Depth to which a cast's deepest values are held, m (the deepest ocean trench, ~11 000 m),
/// so any seabed the mission allows lies inside the profile.
pub const HOLD_TO_M: f64 = 11_000.0;
/// The density change of the held deep water the warning reports the effect of, kg/m³.
pub const DEEP_DENSITY_STEP_KG_M3: f64 = 0.05;

/// Whether the mission text sets `water.latitude_deg` itself.
fn mission_gives(text: &str, key: &str) -> bool {
    toml_edit::Document::parse(text.to_string())
        .ok()
        .and_then(|d| d.get("water").and_then(|w| w.get(key)).map(|_| ()))
        .is_some()
}

/// Fills `mission.water` from the cast it names. `text` is the mission's TOML (to see which
/// keys it sets), `read` returns the bytes of the cast at a path as written in the mission
/// (the loader resolves it against the mission file's folder). Errors name `water.cast`.
pub fn fill(
    mission: &mut Mission,
    text: &str,
    read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
) -> Result<(), FieldError> {
    let Some(path) = mission.water.cast.clone() else {
        return Err(err(
            "water.model",
            "\"cast\"",
            "needs `cast = \"PATH.cnv\"` (a Sea-Bird .cnv file, relative to the mission file)",
        ));
    };
    for key in ["depth_m", "salinity", "temperature_c"] {
        if mission_gives(text, key) {
            return Err(err(
                &format!("water.{key}"),
                "…",
                "not with model = \"cast\": the cast gives the profile (remove it, or use model = \"teos10\")",
            ));
        }
    }
    let given_latitude = mission_gives(text, "latitude_deg").then_some(mission.water.latitude_deg);
    if let Some(l) = given_latitude
        && !(l.is_finite() && l.abs() <= 90.0)
    {
        return Err(err(
            "water.latitude_deg",
            l,
            "must be in −90–90 degrees north",
        ));
    }
    let bytes = read(&path).map_err(|e| err("water.cast", &path, e))?;
    let options = Options {
        bin_m: profile::DEFAULT_BIN_M,
        latitude_deg: given_latitude,
    };
    let cast = cnv::parse(&bytes).map_err(|e| err("water.cast", &path, format!("{path}: {e}")))?;
    let p = profile::process(&cast, &options)
        .map_err(|e| err("water.cast", &path, format!("{path}: {e}")))?;
    let w = &mut mission.water;
    w.latitude_deg = p.latitude_deg;
    w.salinity_scale = SalinityScale::Absolute;
    w.temperature_scale = TemperatureScale::Conservative;
    w.depth_m.clear();
    w.salinity.clear();
    w.temperature_c.clear();
    let first = p.bins[0];
    if first.depth_m > 0.0 {
        w.depth_m.push(0.0);
        w.salinity.push(first.absolute_salinity_g_kg);
        w.temperature_c.push(first.conservative_temperature_c);
    }
    for b in &p.bins {
        w.depth_m.push(b.depth_m);
        w.salinity.push(b.absolute_salinity_g_kg);
        w.temperature_c.push(b.conservative_temperature_c);
    }
    let last = p.bins[p.bins.len() - 1];
    let deepest = (last.absolute_salinity_g_kg, last.conservative_temperature_c);
    // Hold the deepest values: one node just below the cast (where a perturbation of the deep
    // water starts) and one at HOLD_TO_M.
    for z in [last.depth_m + 1.0, HOLD_TO_M] {
        if z > last.depth_m {
            w.depth_m.push(z);
            w.salinity.push(deepest.0);
            w.temperature_c.push(deepest.1);
        }
    }
    let name = Path::new(&path)
        .file_name()
        .map_or_else(|| path.clone(), |n| n.to_string_lossy().into_owned());
    w.cast_info = Some(CastInfo {
        path,
        name,
        stops_at_m: last.depth_m,
        max_pressure_dbar: p.max_pressure_dbar,
        scans_kept: p.scans_kept,
        scans: p.scans,
        latitude_from_cast: given_latitude.is_none(),
        deepest,
    });
    Ok(())
}

/// The effect of the water below a cast that stops above the seabed.
#[derive(Debug, Clone, PartialEq)]
pub struct DeepWater {
    /// The cast's file name.
    pub name: String,
    /// Where the cast stops, m.
    pub stops_at_m: f64,
    /// The seabed, m.
    pub seabed_m: f64,
    /// Landing time with the deepest values held, s (None: does not land).
    pub landing_s: Option<f64>,
    /// Landing time were the held water [`DEEP_DENSITY_STEP_KG_M3`] denser, s.
    pub landing_denser_s: Option<f64>,
}

fn landing_s(mission: &Mission, design: &Design, depth_m: f64) -> Option<f64> {
    let model = Model::new(mission);
    match physics::simulate(&model, design, depth_m, 60.0).outcome {
        Outcome::Landed { time_s, .. } => Some(time_s),
        _ => None,
    }
}

/// For a cast mission whose cast stops above `depth_m` (the seabed): the landing time of
/// `design` as planned and with the held deep water 0.05 kg/m³ denser (its Absolute Salinity
/// raised by 0.05 / (∂ρ/∂S_A) at the cast's deepest point, `gsw::rho_first_derivatives`).
/// None for other missions or a cast that reaches the seabed.
pub fn deep_water(mission: &Mission, design: &Design, depth_m: f64) -> Option<DeepWater> {
    let info = mission.water.cast_info.as_ref()?;
    if mission.water.model != WaterModel::Cast || depth_m <= info.stops_at_m {
        return None;
    }
    let (sa, ct) = info.deepest;
    let (drho_dsa, _, _) =
        gsw::volume::rho_first_derivatives(sa, ct, info.max_pressure_dbar.max(0.0)).ok()?;
    if !(drho_dsa.is_finite() && drho_dsa > 0.0) {
        return None;
    }
    let dsa = DEEP_DENSITY_STEP_KG_M3 / drho_dsa;
    let mut denser = mission.clone();
    let w = &mut denser.water;
    for (z, s) in w.depth_m.iter().zip(w.salinity.iter_mut()) {
        if *z > info.stops_at_m {
            *s += dsa;
        }
    }
    Some(DeepWater {
        name: info.name.clone(),
        stops_at_m: info.stops_at_m,
        seabed_m: depth_m,
        landing_s: landing_s(mission, design, depth_m),
        landing_denser_s: landing_s(&denser, design, depth_m),
    })
}

impl DeepWater {
    /// One line for people: where the cast stops and what denser deep water would do.
    pub fn warning(&self) -> String {
        let effect = match (self.landing_s, self.landing_denser_s) {
            (Some(a), Some(b)) => format!(
                "were that water {DEEP_DENSITY_STEP_KG_M3} kg/m³ denser the landing would move by {:+.1} s ({:.2} → {:.2} min)",
                b - a,
                a / 60.0,
                b / 60.0
            ),
            (Some(a), None) => format!(
                "were that water {DEEP_DENSITY_STEP_KG_M3} kg/m³ denser the lander would not land (now {:.1} min)",
                a / 60.0
            ),
            _ => "the design does not land as planned".to_string(),
        };
        format!(
            "cast {} stops at {:.0} m, above the {:.0} m seabed: its deepest temperature and salinity are held below; {effect}",
            self.name, self.stops_at_m, self.seabed_m
        )
    }
}

/// Short status for the planner: `cast NAME to X m` (or `water TEOS-10` without a cast).
pub fn status(mission: &Mission) -> String {
    match &mission.water.cast_info {
        Some(c) if mission.site.depth_m > c.stops_at_m => {
            format!("cast {} stops {:.0} m, held below", c.name, c.stops_at_m)
        }
        Some(c) => format!("cast {} to {:.0} m", c.name, c.stops_at_m),
        None => "water TEOS-10".to_string(),
    }
}
