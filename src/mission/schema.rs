//! The mission file's schema: every model constant, the site, the design, the limits and the
//! search space. Field names carry their unit; the shipped file documents each constant's source.

use serde::{Deserialize, Serialize};

/// The schema version this program reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// The schema version with a buoyancy budget (`[[component]]`, `[inventory]`, `[ship]`).
pub const SCHEMA_BUDGET: u32 = 2;

/// A whole mission: the lander's model, where it goes, what it carries and what is acceptable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// Schema version of the file (`schema = 1`).
    pub schema: u32,
    /// Human-readable mission name, shown in every output.
    pub name: String,
    /// Masses and buoyancies of the lander.
    pub lander: LanderSpec,
    /// Hydrodynamic drag model.
    pub drag: DragSpec,
    /// Empirical subsidence law.
    pub subsidence: SubsidenceSpec,
    /// Gravity and water.
    pub environment: Environment,
    /// The drop site.
    pub site: Site,
    /// The configuration to assess.
    pub design: Design,
    /// Constraint limits (paper Eq. 14-16).
    pub limits: Limits,
    /// Decision space and optimiser settings (paper Sec. 5).
    pub search: SearchSpace,
    /// Integrator settings.
    pub simulation: SimulationSpec,
    /// Where this mission's calibration came from (written by `lander calibrate`); absent in an
    /// uncalibrated mission.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<CalibrationRecord>,
    /// The water column (optional; default the constant `environment.water_density_kg_m3`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub water: super::tables::WaterSpec,
    /// How buoyancy changes with density and depth (optional; default constant, the paper).
    #[serde(default, skip_serializing_if = "is_default")]
    pub buoyancy: super::tables::BuoyancySpec,
    /// The ascent after release (optional; default: only the weight stack is dropped).
    #[serde(default, skip_serializing_if = "is_default")]
    pub ascent: super::tables::AscentSpec,
    /// The current profile (optional; default none).
    #[serde(default, skip_serializing_if = "is_default")]
    pub current: super::tables::CurrentSpec,
    /// Declared uncertainties for the Monte Carlo (optional; default none).
    #[serde(default, skip_serializing_if = "is_default")]
    pub uncertainty: super::tables::UncertaintySpec,
    /// The buoyancy budget (schema 2, `[[component]]`); empty in schema 1. Loading reduces it
    /// to the `[lander]` numbers (the schema-2 expansion, in the deck layer above).
    #[serde(default, rename = "component", skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<super::budget::Component>,
    /// What is on deck (schema 2, `[inventory]`): weights, plates, spheres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inventory: Option<super::inventory::Inventory>,
    /// The ship (schema 2, `[ship]`): the crane's safe working load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ship: Option<super::ship::Ship>,
    /// Settings of the live tracker (optional; see [`super::live`]).
    #[serde(default, skip_serializing_if = "is_default")]
    pub live: super::live::LiveSpec,
}

/// Provenance of a calibration from a dive log (the `[calibration]` table `lander calibrate`
/// writes). It records where the mission's fitted values came from; the model uses the fitted
/// values themselves (`drag.scale`, `lander.added_mass_kg`), never this table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationRecord {
    /// The dive log fitted (its name as given, relative paths as the mission names them).
    pub log: String,
    /// What was fitted: `drag`, `weight-trim`, `drag+weight-trim` or `drag+added-mass` (a
    /// [`FitKind`]'s name).
    pub fit: String,
    /// The mission calibrated (file path or `<embedded default>`) and its name.
    pub base_mission: String,
    /// [`Mission::model_fingerprint`] of the mission before calibration.
    pub base_fingerprint: String,
    /// The command that made this calibration.
    pub command: String,
    /// Number of log fixes fitted.
    pub fixes: usize,
    /// Drag scale before calibration, dimensionless.
    pub drag_scale_before: f64,
    /// Added mass before calibration, kg.
    pub added_mass_before_kg: f64,
    /// Weight trim before calibration, kg (absent: 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub weight_trim_before_kg: f64,
    /// RMS depth error at the log's fixes before calibration, m.
    pub rms_before_m: f64,
    /// RMS depth error at the log's fixes with the calibrated values as written, m.
    pub rms_after_m: f64,
}

/// What a calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FitKind {
    /// Only the drag scale (`drag.scale`).
    #[default]
    Drag,
    /// Only the net-weight trim (`lander.weight_trim_kg`).
    WeightTrim,
    /// The drag scale and the weight trim: needs dives at two or more net weights.
    DragWeightTrim,
    /// The drag scale and the added mass (`lander.added_mass_kg`).
    DragAddedMass,
}

impl FitKind {
    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            FitKind::Drag => "drag",
            FitKind::WeightTrim => "weight-trim",
            FitKind::DragWeightTrim => "drag+weight-trim",
            FitKind::DragAddedMass => "drag+added-mass",
        }
    }
}

impl std::str::FromStr for FitKind {
    type Err = String;

    /// Parses `drag`, `weight-trim`, `drag+weight-trim` or `drag+added-mass`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "drag" => Ok(FitKind::Drag),
            "weight-trim" => Ok(FitKind::WeightTrim),
            "drag+weight-trim" => Ok(FitKind::DragWeightTrim),
            "drag+added-mass" => Ok(FitKind::DragAddedMass),
            other => Err(format!(
                "`{other}`: allowed fits are drag, weight-trim, drag+weight-trim and drag+added-mass"
            )),
        }
    }
}

/// Whether a value equals its type's default (an optional table left out).
pub(crate) fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// Masses and buoyancies of the lander (paper Sec. 2.1, Table 3, Appendix B).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LanderSpec {
    /// Frame mass without the weight stack, kg.
    pub frame_mass_kg: f64,
    /// Net buoyancy of the frame without the weight stack, kg of lift (weight in water −85 kg).
    pub frame_net_buoyancy_kg: f64,
    /// Net buoyancy of one flotation sphere, kg of lift.
    pub sphere_buoyancy_kg: f64,
    /// Density of the weight-stack material, kg/m³.
    pub ballast_density_kg_m3: f64,
    /// Added mass in heave, kg (Table 3).
    pub added_mass_kg: f64,
    /// Net-weight correction on the way down, kg (positive: the lander is heavier than its
    /// budget says), added to the net weight in water at every depth. Not a paper figure: it is
    /// what `lander calibrate --fit weight-trim` fits to dive logs. Range [-1000, 1000] kg;
    /// default 0 (left out of files and fingerprints when 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub weight_trim_kg: f64,
}

/// Whether a value is exactly 0 (an optional correction left out).
pub(crate) fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

/// Largest net-weight correction a mission accepts, kg (either sign): more than a tonne would
/// say the budget is not this lander's.
pub const MAX_WEIGHT_TRIM_KG: f64 = 1000.0;

/// Drag model: the lander's drag scaled by the plate factor plus each sphere's (Eq. 6, 7, 9, 10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    /// Quadratic drag coefficient of the lander, N·s²/m² (Eq. 6).
    pub lander_quadratic_n_s2_m2: f64,
    /// Linear drag coefficient of the lander, N·s/m (Eq. 6).
    pub lander_linear_n_s_m: f64,
    /// Quadratic drag coefficient of one sphere, N·s²/m² (Eq. 7).
    pub sphere_quadratic_n_s2_m2: f64,
    /// Linear drag coefficient of one sphere, N·s/m (Eq. 7).
    pub sphere_linear_n_s_m: f64,
    /// Plate factor polynomial `[c0, c1, c2]`, f(A) = c0 + c1·A + c2·A², A in m² (Eq. 9, 10).
    /// Exactly three coefficients: a fourth is refused, not ignored.
    #[serde(deserialize_with = "exactly_three")]
    pub plate_factor: [f64; 3],
    /// Smallest plate area the plate-factor fit covers, m².
    pub plate_fit_min_m2: f64,
    /// Largest plate area the plate-factor fit covers, m².
    pub plate_fit_max_m2: f64,
    /// Scale on every drag term, dimensionless (1 = the paper's model; calibration changes it).
    pub scale: f64,
}

/// Reads a list of exactly three numbers (TOML would otherwise drop the extra elements of a
/// fixed-size array silently).
fn exactly_three<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| {
        serde::de::Error::custom(format!(
            "plate_factor has {} coefficients; it must have exactly 3, [c0, c1, c2] of \
             f(A) = c0 + c1·A + c2·A²",
            v.len()
        ))
    })
}

/// Subsidence law D = slope·v + intercept (Eq. 12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubsidenceSpec {
    /// Slope, mm per m/s of landing speed.
    pub slope_mm_per_m_s: f64,
    /// Intercept, mm.
    pub intercept_mm: f64,
}

/// Gravity and water properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Gravitational acceleration, m/s².
    pub gravity_m_s2: f64,
    /// Water density, kg/m³.
    pub water_density_kg_m3: f64,
}

/// The drop site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Site name or position.
    pub name: String,
    /// Water depth, m.
    pub depth_m: f64,
    /// Dive logs from this site (CSV, `time_min`/`time_s` and `depth_m`), paths relative to the
    /// mission file's folder; overlaid on the predicted descent.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dive_logs: Vec<String>,
}

/// A configuration of the lander: the three decision variables of the paper (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Number of flotation spheres.
    pub spheres: u32,
    /// Mass of the weight stack (ballast), kg.
    pub ballast_kg: f64,
    /// Bottom area of the weight stack (plate), m².
    pub plate_area_m2: f64,
}

/// Constraint limits (Eq. 15, 16).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Longest acceptable descent, h.
    pub max_descent_time_h: f64,
    /// Deepest acceptable subsidence, mm.
    pub max_subsidence_mm: f64,
    /// Factor on the site depth every component's depth rating must reach, dimensionless
    /// (schema 2; default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_rating_safety_factor: Option<f64>,
    /// Largest acceptable fraction of dives, by the Monte Carlo over `[uncertainty]`, in which
    /// some check fails; a design whose checks all pass is READY only at or below it, else AT
    /// RISK (dimensionless, 0–1; default
    /// [`DEFAULT_MAX_FAILURE_PROBABILITY`](Limits::DEFAULT_MAX_FAILURE_PROBABILITY)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_failure_probability: Option<f64>,
}

impl Limits {
    /// The failure probability a READY design may have when the mission does not say: 5 %
    /// of dives, the usual one-in-twenty risk accepted for a single deployment.
    pub const DEFAULT_MAX_FAILURE_PROBABILITY: f64 = 0.05;

    /// The mission's largest acceptable failure probability, or the default.
    pub fn failure_probability_limit(&self) -> f64 {
        self.max_failure_probability
            .unwrap_or(Self::DEFAULT_MAX_FAILURE_PROBABILITY)
    }
}

/// Decision space and optimiser settings (Sec. 5, Appendix B).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpace {
    /// Fewest spheres.
    pub spheres_min: u32,
    /// Most spheres.
    pub spheres_max: u32,
    /// Lightest ballast, kg.
    pub ballast_min_kg: f64,
    /// Heaviest ballast, kg.
    pub ballast_max_kg: f64,
    /// Smallest plate, m².
    pub plate_area_min_m2: f64,
    /// Largest plate, m².
    pub plate_area_max_m2: f64,
    /// NSGA-II population size.
    pub population: usize,
    /// NSGA-II evaluation budget.
    pub evaluations: usize,
    /// Random seed of the optimiser.
    pub seed: u64,
}

/// Integrator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Fixed step of the reference RK4 integrator, s (Simulink ode4 at 0.02 s, Sec. 4).
    pub reference_step_s: f64,
    /// Relative tolerance of the adaptive integrator, dimensionless.
    pub tolerance: f64,
    /// Longest descent simulated before giving up, h.
    pub max_time_h: f64,
}

impl DragSpec {
    /// The plate factor f(A) = c0 + c1·A + c2·A², dimensionless, at plate area `plate_area_m2`
    /// in m² (paper Eq. 9, 10): what `plate_factor` means.
    pub fn plate_factor_at(&self, plate_area_m2: f64) -> f64 {
        let [c0, c1, c2] = self.plate_factor;
        c0 + plate_area_m2 * (c1 + plate_area_m2 * c2)
    }
}

impl SearchSpace {
    /// Whether `design` lies inside the decision space.
    pub fn contains(&self, design: &Design) -> bool {
        (self.spheres_min..=self.spheres_max).contains(&design.spheres)
            && (self.ballast_min_kg..=self.ballast_max_kg).contains(&design.ballast_kg)
            && (self.plate_area_min_m2..=self.plate_area_max_m2).contains(&design.plate_area_m2)
    }
}
