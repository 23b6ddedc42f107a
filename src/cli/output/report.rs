//! The full report of one design, built from the core's results, and its one-row CSV.

use serde::Serialize;

use super::super::args::Resolved;
use super::{CalibratedColumn, CheckRow, VerdictKeys};
use crate::physics::{self, Assessment, Descent, Outcome};

/// The full result for one design.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Mission name.
    pub mission: String,
    /// Mission file, or `<embedded default>`.
    pub mission_file: String,
    /// Water depth, m.
    pub depth_m: f64,
    /// Sphere count.
    pub spheres: u32,
    /// Ballast, kg.
    pub ballast_kg: f64,
    /// Plate area, m².
    pub plate_area_m2: f64,
    /// Net weight in water, kg.
    pub net_weight_kg: f64,
    /// Net downward force, N.
    pub net_force_n: f64,
    /// Quadratic drag coefficient, N·s²/m².
    pub drag_quadratic_n_s2_m2: f64,
    /// Linear drag coefficient, N·s/m.
    pub drag_linear_n_s_m: f64,
    /// Terminal velocity, m/s (Appendix B).
    pub terminal_velocity_m_s: Option<f64>,
    /// Steady descent time, h (Eq. 11).
    pub descent_time_h: Option<f64>,
    /// Descent time simulated from rest, h.
    pub simulated_descent_time_h: Option<f64>,
    /// Velocity at touchdown, m/s.
    pub landing_velocity_m_s: Option<f64>,
    /// Subsidence, mm (Eq. 12).
    pub subsidence_mm: Option<f64>,
    /// How the simulated descent ended, in words.
    pub outcome: String,
    /// The three checks.
    pub checks: Vec<CheckRow>,
    /// Whether every check passes.
    pub feasible: bool,
    /// Reasons for care.
    pub warnings: Vec<String>,
    /// Integrator used for the simulated figures.
    pub integrator: &'static str,
    /// The water model: `constant 1000 kg/m³` or `TEOS-10 profile`.
    pub water_model: String,
    /// Water density at the surface, kg/m³.
    pub surface_density_kg_m3: f64,
    /// Water density at the seabed, kg/m³.
    pub seabed_density_kg_m3: f64,
    /// Net weight in water at the surface, kg (`net_weight_kg` is the least on the way down).
    pub surface_net_weight_kg: f64,
    /// Depth of the least net weight, m (the sinks check is taken there).
    pub min_net_weight_depth_m: f64,
    /// Net lift after release at the seabed, kg (spheres and frame less dropped hardware).
    pub ascent_lift_kg: f64,
    /// Terminal ascent velocity leaving the seabed, m/s; null if it does not rise.
    pub ascent_velocity_m_s: Option<f64>,
    /// Time from release to the surface, h; null if it does not rise.
    pub ascent_time_h: Option<f64>,
    /// Planned time on the seabed before release, h; null if none is planned.
    pub release_after_h: Option<f64>,
    /// Time from the drop to the surfacing, h (simulated landing + bottom time + ascent); null
    /// without a planned release.
    pub surfacing_time_h: Option<f64>,
    /// Distance of the landing point from the drop point, m; null without a current profile.
    pub landing_offset_m: Option<f64>,
    /// Bearing of the landing point from the drop point, degrees clockwise from north.
    pub landing_bearing_deg: Option<f64>,
    /// Distance of the surfacing point from the landing point, m.
    pub surfacing_offset_m: Option<f64>,
    /// Bearing of the surfacing point from the landing point, degrees clockwise from north.
    pub surfacing_bearing_deg: Option<f64>,
    /// Distance of the surfacing point from the drop point, m.
    pub surfacing_from_drop_m: Option<f64>,
    /// Bearing of the surfacing point from the drop point, degrees clockwise from north.
    pub surfacing_from_drop_bearing_deg: Option<f64>,
    /// The Monte Carlo over the declared uncertainties, when asked for (`--monte-carlo N`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<crate::montecarlo::MonteCarlo>,
    /// The deck's checks and loading list (schema-2 missions with a buoyancy budget).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deck: Option<crate::deck::DesignDeck>,
    /// The model calibrated to the mission's dive log, where the mission's model misses it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibrated: Option<CalibratedColumn>,
    /// The verdict: the checks and the Monte Carlo's failure probability against the limit
    /// (`verdict`, `verdict_line`, `failure_probability`, … in JSON).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub verdict: Option<VerdictKeys>,
}

/// Assesses and simulates the resolved design; a result that is not finite and physical is
/// refused ([`Assessment::sane`]).
pub fn build(
    r: &Resolved,
    reference: bool,
    sample_interval_s: f64,
) -> Result<(Report, Descent), super::super::CliError> {
    build_with(r, reference, sample_interval_s, None)
}

/// [`build`] with a planned time on the seabed before release, h (`None`: the mission's).
pub fn build_with(
    r: &Resolved,
    reference: bool,
    sample_interval_s: f64,
    release_after_h: Option<f64>,
) -> Result<(Report, Descent), super::super::CliError> {
    let model = physics::Model::new(&r.mission);
    let a = physics::assess(&model, &r.design, r.depth_m);
    a.sane().map_err(super::super::CliError::Usage)?;
    let descent = if reference {
        physics::simulate_reference(&model, &r.design, r.depth_m, sample_interval_s)
    } else {
        physics::simulate(&model, &r.design, r.depth_m, sample_interval_s)
    };
    let plan = crate::plan::plan(&model, &r.design, r.depth_m, release_after_h);
    Ok((report(r, &model, &a, &descent, &plan, reference), descent))
}

fn report(
    r: &Resolved,
    model: &physics::Model,
    a: &Assessment,
    d: &Descent,
    plan: &crate::plan::DivePlan,
    reference: bool,
) -> Report {
    let water = &plan.steady;
    let landing_h = d.outcome.landing_time_s().map(|t| t / 3600.0);
    let mut warnings: Vec<String> = a.warnings.iter().map(ToString::to_string).collect();
    if !matches!(d.outcome, Outcome::Landed { .. }) {
        warnings.push(format!("simulated descent: {}", d.outcome.describe()));
    }
    if let Some(deep) = crate::ctd::water::deep_water(&r.mission, &r.design, r.depth_m) {
        warnings.push(deep.warning());
    }
    if !plan.ascent.rises() {
        warnings.push(format!(
            "does not rise after release: least lift {:.1} kg at {:.0} m",
            plan.ascent.min_lift_kg, plan.ascent.min_lift_depth_m
        ));
    }
    let deck = crate::deck::design_deck(&r.mission, &r.design, r.depth_m);
    if let Some(why) = deck.as_ref().and_then(|d| d.not_buildable.as_ref()) {
        warnings.push(why.to_string());
    }
    Report {
        mission: r.mission.name.clone(),
        mission_file: r.source.display_name(),
        depth_m: r.depth_m,
        spheres: r.design.spheres,
        ballast_kg: r.design.ballast_kg,
        plate_area_m2: r.design.plate_area_m2,
        net_weight_kg: a.steady.net_weight_kg,
        net_force_n: a.steady.net_force_n,
        drag_quadratic_n_s2_m2: a.steady.drag.quadratic_n_s2_m2,
        drag_linear_n_s_m: a.steady.drag.linear_n_s_m,
        terminal_velocity_m_s: a.steady.terminal_velocity_m_s,
        descent_time_h: a.steady.descent_time_h,
        simulated_descent_time_h: d.outcome.landing_time_s().map(|t| t / 3600.0),
        landing_velocity_m_s: d.outcome.landing_velocity_m_s(),
        subsidence_mm: a.steady.subsidence_mm,
        outcome: d.outcome.describe(),
        checks: a.checks.iter().map(CheckRow::from).collect(),
        feasible: a.feasible(),
        warnings,
        integrator: if reference {
            "rk4-fixed-step"
        } else {
            "dormand-prince-5(4)"
        },
        water_model: model.column().describe(),
        surface_density_kg_m3: water.surface_density_kg_m3,
        seabed_density_kg_m3: water.seabed_density_kg_m3,
        surface_net_weight_kg: water.surface_net_weight_kg,
        min_net_weight_depth_m: water.min_net_weight_depth_m,
        ascent_lift_kg: plan.ascent.lift_at_seabed_kg,
        ascent_velocity_m_s: plan.ascent.velocity_m_s,
        ascent_time_h: plan.ascent.time_h,
        release_after_h: plan.release_after_h,
        surfacing_time_h: landing_h.and_then(|t| plan.surfacing_time_h(Some(t))),
        landing_offset_m: plan.drift.map(|d| d.landing.distance_m()),
        landing_bearing_deg: plan.drift.map(|d| d.landing.bearing_deg()),
        surfacing_offset_m: plan.drift.and_then(|d| d.surfacing).map(|o| o.distance_m()),
        surfacing_bearing_deg: plan
            .drift
            .and_then(|d| d.surfacing)
            .map(|o| o.bearing_deg()),
        surfacing_from_drop_m: plan
            .drift
            .and_then(|d| d.surfacing_from_drop())
            .map(|o| o.distance_m()),
        surfacing_from_drop_bearing_deg: plan
            .drift
            .and_then(|d| d.surfacing_from_drop())
            .map(|o| o.bearing_deg()),
        monte_carlo: None,
        deck,
        calibrated: None,
        verdict: None,
    }
}

fn csv_opt(value: Option<f64>) -> String {
    value.map_or_else(String::new, |v| v.to_string())
}

/// One-row CSV of the report's scalar figures and each check's margin and verdict.
pub fn csv(r: &Report) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "mission",
        "depth_m",
        "spheres",
        "ballast_kg",
        "plate_area_m2",
        "net_weight_kg",
        "net_force_n",
        "terminal_velocity_m_s",
        "descent_time_h",
        "simulated_descent_time_h",
        "landing_velocity_m_s",
        "subsidence_mm",
        "ascent_velocity_m_s",
        "ascent_time_h",
        "surfacing_time_h",
        "landing_offset_m",
        "landing_bearing_deg",
        "surfacing_offset_m",
        "feasible",
    ]
    .iter()
    .map(ToString::to_string)
    .collect();
    let mut row = vec![
        r.mission.clone(),
        r.depth_m.to_string(),
        r.spheres.to_string(),
        r.ballast_kg.to_string(),
        r.plate_area_m2.to_string(),
        r.net_weight_kg.to_string(),
        r.net_force_n.to_string(),
        csv_opt(r.terminal_velocity_m_s),
        csv_opt(r.descent_time_h),
        csv_opt(r.simulated_descent_time_h),
        csv_opt(r.landing_velocity_m_s),
        csv_opt(r.subsidence_mm),
        csv_opt(r.ascent_velocity_m_s),
        csv_opt(r.ascent_time_h),
        csv_opt(r.surfacing_time_h),
        csv_opt(r.landing_offset_m),
        csv_opt(r.landing_bearing_deg),
        csv_opt(r.surfacing_offset_m),
        r.feasible.to_string(),
    ];
    for c in &r.checks {
        header.push(format!("{}_margin_{}", c.name, c.unit));
        row.push(csv_opt(c.margin));
        header.push(format!("{}_pass", c.name));
        row.push(c.pass.to_string());
    }
    w.write_record(&header)?;
    w.write_record(&row)?;
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
