//! The optional mission tables for the whole dive, as plain types: the water column, how
//! buoyancy changes with it, the ascent after release, the current, the declared uncertainties
//! and what the loader read from a cast. Their checks are in the `dive` module; this file names
//! no other module of `mission`, so the schema and the checks can both use it.
//!
//! Every table and every key is optional (`#[serde(default)]`): a mission without them is the
//! paper's model (fresh water of `environment.water_density_kg_m3`, buoyancies constant).

use serde::{Deserialize, Serialize};

/// Which water model the descent uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaterModel {
    /// One density everywhere: `environment.water_density_kg_m3` (the paper's 1000 kg/m³).
    #[default]
    Constant,
    /// In-situ density from a temperature and salinity profile by TEOS-10 (`gsw`, 75-term
    /// polynomial, Roquet et al. 2015), pressure from depth and latitude by `gsw::p_from_z`.
    Teos10,
    /// The profile of a CTD cast (`cast = "PATH.cnv"`, relative to the mission file), read by
    /// the mission loader (`ctd::water`, a layer above) into the same TEOS-10 table as `teos10`.
    Cast,
}

/// How the profile's salinity is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SalinityScale {
    /// TEOS-10 Absolute Salinity S_A, g/kg (used as given).
    #[default]
    Absolute,
    /// Practical Salinity S_P (PSS-78), converted to Reference Salinity S_R = `gsw::sr_from_sp`
    /// and used as S_A (the Absolute Salinity Anomaly, ≤ 0.03 g/kg in the open Pacific, is
    /// neglected: `gsw` 0.2.3 has no S_A look-up table).
    Practical,
}

/// How the profile's temperature is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TemperatureScale {
    /// TEOS-10 Conservative Temperature Θ, °C (used as given).
    #[default]
    Conservative,
    /// Potential temperature θ referenced to the surface, °C (ITS-90), converted with
    /// `gsw::ct_from_pt`. In-situ temperature is not accepted (`gsw` 0.2.3 cannot convert it).
    Potential,
}

/// The water column (`[water]`). With `model = "teos10"` the three profile arrays give depth,
/// salinity and temperature at the same points, from the surface (0 m) to at least the seabed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WaterSpec {
    /// `constant` or `teos10`.
    pub model: WaterModel,
    /// Latitude of the site, degrees north (−90 to 90); TEOS-10 pressure from depth needs it.
    pub latitude_deg: f64,
    /// Scale of `salinity`.
    pub salinity_scale: SalinityScale,
    /// Scale of `temperature_c`.
    pub temperature_scale: TemperatureScale,
    /// Profile depths, m, strictly increasing from 0 to at least the seabed.
    pub depth_m: Vec<f64>,
    /// Salinity at each depth: g/kg (absolute) or PSS-78 (practical).
    pub salinity: Vec<f64>,
    /// Temperature at each depth, °C: conservative or potential.
    pub temperature_c: Vec<f64>,
    /// `model = "cast"`: the Sea-Bird `.cnv` file, relative to the mission file's folder.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cast: Option<String>,
    /// What the loader read from the cast (not in the file; filled by `ctd::water` on loading).
    #[serde(skip)]
    pub cast_info: Option<CastInfo>,
}

/// How the net buoyancies of `[lander]` change with water density and depth (`[buoyancy]`).
///
/// The paper's buoyancies are net values (lift minus weight) measured in water of one density.
/// In water of density ρ a part of displaced volume V has net buoyancy `B + V·(ρ − ρ_ref)`;
/// the weight stack's weight in water `m_b·(1 − ρ/ρ_b)` changes by itself. Volumes default to 0
/// (buoyancy constant, as in the paper).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BuoyancySpec {
    /// Density at which the net buoyancies in `[lander]` hold, kg/m³. Default:
    /// `environment.water_density_kg_m3`. The per-part densities below override it.
    pub reference_density_kg_m3: Option<f64>,
    /// Density at which `lander.sphere_buoyancy_kg` holds, kg/m³ (glass-sphere makers quote
    /// net buoyancy in sea water). Default: `reference_density_kg_m3`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sphere_reference_density_kg_m3: Option<f64>,
    /// Density at which `lander.frame_net_buoyancy_kg` holds, kg/m³ (a water-tank test is
    /// usually fresh water). Default: `reference_density_kg_m3`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame_reference_density_kg_m3: Option<f64>,
    /// Density at which the weight stack's weight in water per kg in air, `1 − ρ_w/ρ_b`
    /// (Appendix B; ρ_w = `environment.water_density_kg_m3`, ρ_b = `lander.ballast_density_kg_m3`),
    /// holds, kg/m³: set it when that fraction was weighed in other water (a stack weighed in
    /// sea water). The stack then displaces `m_b·ρ_w/(ρ_b·ρ_ref)` m³. Default: ρ_w, so
    /// `ballast_density_kg_m3` is the material density (the old meaning, which the single
    /// `reference_density_kg_m3` never changed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ballast_reference_density_kg_m3: Option<f64>,
    /// Volume of water one flotation sphere displaces, m³.
    pub sphere_volume_m3: f64,
    /// Volume of water the frame (without the weight stack) displaces, m³.
    pub frame_volume_m3: f64,
    /// Gain of one sphere's net buoyancy with depth, kg per 1000 m (negative: it loses lift).
    pub sphere_gain_kg_per_km: f64,
}

/// The ascent after the acoustic release drops the weight stack (`[ascent]`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AscentSpec {
    /// Mass in air of the hardware dropped with the weight stack besides the ballast (e.g. the
    /// bearing bracket), kg. It is part of `lander.frame_mass_kg` and of the frame's buoyancy.
    pub dropped_hardware_mass_kg: f64,
    /// Weight in water of that hardware at the reference density, kg (positive: it sinks).
    pub dropped_hardware_weight_in_water_kg: f64,
    /// Added mass in heave without the weight stack, kg. Default: `lander.added_mass_kg`.
    pub added_mass_kg: Option<f64>,
    /// Scale on the descent's drag coefficients for the ascent, dimensionless (the paper has no
    /// CFD of the ascent; 1 keeps the same drag model). Default 1.
    pub drag_scale: Option<f64>,
    /// Planned time on the seabed before the release, h. `--release-after` overrides it.
    pub release_after_h: Option<f64>,
}

/// A current profile (`[current]`): speed and the direction the water flows toward at each
/// depth, from the surface to at least the seabed. Empty: no current.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurrentSpec {
    /// Profile depths, m, strictly increasing from 0 to at least the seabed.
    pub depth_m: Vec<f64>,
    /// Current speed at each depth, m/s.
    pub speed_m_s: Vec<f64>,
    /// Direction the current flows toward, degrees clockwise from true north.
    pub toward_deg: Vec<f64>,
}

/// Declared uncertainties (`[uncertainty]`), each one standard deviation of an independent
/// normal error. Zero: exact.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UncertaintySpec {
    /// Relative standard deviation of the drag scale (0.1 = 10 %).
    pub drag_scale_rel: f64,
    /// Relative standard deviation of the added mass.
    pub added_mass_rel: f64,
    /// Standard deviation of each sphere's net buoyancy, kg (spheres independent).
    pub sphere_buoyancy_kg: f64,
    /// Standard deviation of the ballast mass, kg.
    pub ballast_kg: f64,
    /// Standard deviation of the water density, kg/m³ (an offset of the whole column).
    pub water_density_kg_m3: f64,
}

impl UncertaintySpec {
    /// Whether every declared uncertainty is zero.
    pub fn is_zero(&self) -> bool {
        *self == UncertaintySpec::default()
    }
}

/// TEOS-10's range for Absolute (or Practical) Salinity, g/kg: the 75-term density polynomial's
/// published check range.
pub const SALINITY_RANGE: (f64, f64) = (0.0, 42.0);
/// TEOS-10's range for Conservative (or potential) Temperature, °C, as for salinity.
pub const TEMPERATURE_RANGE_C: (f64, f64) = (-2.0, 40.0);

/// What the loader read from a cast, kept with the mission's `[water]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CastInfo {
    /// The path as written in the mission (`cast = "..."`).
    pub path: String,
    /// The file name, for short displays.
    pub name: String,
    /// Depth of the deepest bin, m: the cast's data stops here.
    pub stops_at_m: f64,
    /// Deepest pressure of the cast, dbar.
    pub max_pressure_dbar: f64,
    /// Scans in the bins.
    pub scans_kept: usize,
    /// Scans in the file.
    pub scans: usize,
    /// Whether the latitude came from the cast (else from the mission).
    pub latitude_from_cast: bool,
    /// Absolute Salinity (g/kg) and Conservative Temperature (°C) held below the cast.
    pub deepest: (f64, f64),
}
