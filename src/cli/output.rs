//! What `simulate` and `check` print: one report built from the core's results, rendered as
//! text, JSON or CSV.

use serde::Serialize;

use super::args::Resolved;
use crate::physics::{self, Assessment, Check, Descent, Outcome};

/// One check as printed.
#[derive(Debug, Clone, Serialize)]
pub struct CheckRow {
    /// `sinks`, `descent_time` or `subsidence`.
    pub name: &'static str,
    /// The design's value; null when it does not exist.
    pub value: Option<f64>,
    /// The limit.
    pub limit: f64,
    /// Signed margin, positive inside.
    pub margin: Option<f64>,
    /// Whether it passes.
    pub pass: bool,
    /// Unit of value, limit and margin.
    pub unit: &'static str,
}

impl From<&Check> for CheckRow {
    fn from(c: &Check) -> Self {
        CheckRow {
            name: c.kind.name(),
            value: c.value,
            limit: c.limit,
            margin: c.margin,
            pass: c.pass,
            unit: c.kind.unit(),
        }
    }
}

/// The logged dive a calibration was made on.
#[derive(Debug, Clone, Serialize)]
pub struct LogDive {
    /// Sphere count.
    pub spheres: u32,
    /// Ballast, kg.
    pub ballast_kg: f64,
    /// Plate area, m².
    pub plate_area_m2: f64,
    /// Water depth, m.
    pub depth_m: f64,
}

/// The calibrated model's column: where the mission's model misses its own dive log by more
/// than 10 %, the model calibrated to that log ([`crate::calibrate::miss`]), for the log's
/// dive and for this design. The verdict stays the mission's model's.
#[derive(Debug, Clone, Serialize)]
pub struct CalibratedColumn {
    /// The column's heading (`calibrated to sea-trial-2021.csv, drag scale 0.4507`).
    pub label: String,
    /// The log's name.
    pub log: String,
    /// The dive the log recorded.
    pub log_dive: LogDive,
    /// The landing the log shows, min.
    pub observed_landing_min: f64,
    /// The mission's model's landing for the log's dive, min; null when it does not land.
    pub model_landing_min: Option<f64>,
    /// The calibrated model's landing for the log's dive, min.
    pub calibrated_landing_min: f64,
    /// The calibration (`drag`, `weight-trim`).
    pub fit: &'static str,
    /// The mission key fitted (`drag.scale`).
    pub parameter: &'static str,
    /// Its fitted value (dimensionless scale, or kg for the weight trim).
    pub value: f64,
    /// The calibrated model's RMS depth error at the log's fixes, m.
    pub rms_m: f64,
    /// The calibrated mission shipped with lander for this model, if any.
    pub shipped_mission: Option<&'static str>,
    /// Steady descent time of this design with the calibrated model, h (Eq. 11).
    pub descent_time_h: Option<f64>,
    /// Descent time from rest of this design with the calibrated model, h.
    pub simulated_descent_time_h: Option<f64>,
    /// Terminal velocity of this design with the calibrated model, m/s.
    pub terminal_velocity_m_s: Option<f64>,
    /// Subsidence of this design with the calibrated model, mm (Eq. 12).
    pub subsidence_mm: Option<f64>,
    /// The three checks with the calibrated model.
    pub checks: Vec<CheckRow>,
    /// Whether every check passes with the calibrated model.
    pub feasible: bool,
    /// Whether that differs from the mission's model's verdict (which is the one given).
    pub verdict_differs: bool,
}

impl CalibratedColumn {
    /// The column for `design` from the miss and the calibrated prediction beside it
    /// ([`crate::calibrate::miss::beside`]); `mission` is the mission's model's assessment.
    pub fn new(
        miss: &crate::calibrate::miss::LogMiss,
        beside: &crate::calibrate::miss::Beside,
        mission_assessment: &Assessment,
        shipped_mission: Option<&'static str>,
    ) -> Option<Self> {
        let c = miss.calibrated.as_ref()?;
        let a = &beside.assessment;
        Some(CalibratedColumn {
            label: beside.label.clone(),
            log: miss.log.clone(),
            log_dive: LogDive {
                spheres: miss.log_design.spheres,
                ballast_kg: miss.log_design.ballast_kg,
                plate_area_m2: miss.log_design.plate_area_m2,
                depth_m: miss.log_depth_m,
            },
            observed_landing_min: miss.observed_landing_min,
            model_landing_min: miss.model_landing_min,
            calibrated_landing_min: c.landing_min,
            fit: c.fit.name(),
            parameter: c.parameter.key(),
            value: c.fitted_value,
            rms_m: c.rms_m,
            shipped_mission,
            descent_time_h: a.steady.descent_time_h,
            simulated_descent_time_h: beside.descent.outcome.landing_time_s().map(|t| t / 3600.0),
            terminal_velocity_m_s: a.steady.terminal_velocity_m_s,
            subsidence_mm: a.steady.subsidence_mm,
            checks: a.checks.iter().map(CheckRow::from).collect(),
            feasible: a.feasible(),
            verdict_differs: beside.verdict_differs(mission_assessment),
        })
    }

    /// The calibrated cell of a check line: `✓ 1.65 h  +1.35`.
    fn cell(&self, name: &str) -> String {
        let Some(c) = self.checks.iter().find(|c| c.name == name) else {
            return String::new();
        };
        let decimals = if c.name == "descent_time" { 2 } else { 1 };
        format!(
            "{} {}  margin {}",
            if c.pass { "✓" } else { "✗" },
            opt(c.value, decimals, c.unit),
            signed(c.margin, decimals)
        )
    }

    /// The verdict sentence after the summary line: the verdict is the mission's model's, and
    /// whether the calibrated model would give another.
    pub fn verdict_line(&self) -> String {
        let failed: Vec<&str> = self
            .checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| check_label(c.name))
            .collect();
        let calibrated = if failed.is_empty() {
            "READY".to_string()
        } else {
            format!("NOT READY ({} fails)", failed.join(", "))
        };
        format!(
            "verdict from the mission's model; calibrated model: {calibrated}{}",
            if self.verdict_differs {
                ": the verdict would differ"
            } else {
                ", the same verdict"
            }
        )
    }

    /// Where the calibrated mission is, when one is shipped: a line to print.
    pub fn shipped_line(&self) -> Option<String> {
        self.shipped_mission
            .map(|p| format!("calibrated mission shipped with lander: {p}"))
    }
}

/// The calibrated column for the resolved design, where `miss` has a calibration: the
/// calibrated prediction ([`crate::calibrate::miss::beside`]) beside `mission_assessment`.
pub fn calibrated_column(
    r: &Resolved,
    miss: &crate::calibrate::miss::LogMiss,
    mission_assessment: &Assessment,
) -> Option<CalibratedColumn> {
    let beside = crate::calibrate::miss::beside(miss, &r.design, r.depth_m, 10.0)?;
    CalibratedColumn::new(
        miss,
        &beside,
        mission_assessment,
        crate::calibrate::miss::shipped_calibrated(&r.mission),
    )
}

/// The words for a check's name in text output.
fn check_label(name: &str) -> &'static str {
    match name {
        "sinks" => "net weight in water",
        "descent_time" => "descent time",
        _ => "subsidence",
    }
}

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
}

/// Assesses and simulates the resolved design; a result that is not finite and physical is
/// refused ([`Assessment::sane`]).
pub fn build(
    r: &Resolved,
    reference: bool,
    sample_interval_s: f64,
) -> Result<(Report, Descent), super::CliError> {
    build_with(r, reference, sample_interval_s, None)
}

/// [`build`] with a planned time on the seabed before release, h (`None`: the mission's).
pub fn build_with(
    r: &Resolved,
    reference: bool,
    sample_interval_s: f64,
    release_after_h: Option<f64>,
) -> Result<(Report, Descent), super::CliError> {
    let model = physics::Model::new(&r.mission);
    let a = physics::assess(&model, &r.design, r.depth_m);
    a.sane().map_err(super::CliError::Usage)?;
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
    }
}

use crate::format::{signed, with_unit as opt};

/// The check lines, one per check, e.g. `✓ PASS  descent time   2.46 h <= 3.00 h   margin +0.54 h`;
/// with a calibrated column, a heading line first and the calibrated model's cell on each.
pub fn check_lines_beside(
    checks: &[CheckRow],
    calibrated: Option<&CalibratedColumn>,
) -> Vec<String> {
    let lines = check_lines(checks);
    let Some(cal) = calibrated else {
        return lines;
    };
    let width = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let pad = |l: &str| format!("{l}{}", " ".repeat(width - l.chars().count()));
    let mut out = vec![format!(
        "{}  │ {}",
        pad("mission's model (gives the verdict)"),
        cal.label
    )];
    out.extend(
        checks
            .iter()
            .zip(&lines)
            .map(|(c, l)| format!("{}  │ {}", pad(l), cal.cell(c.name))),
    );
    out
}

/// The check lines, one per check, e.g. `✓ PASS  descent time   2.46 h <= 3.00 h   margin +0.54 h`.
/// A design that floats says so in words.
pub fn check_lines(checks: &[CheckRow]) -> Vec<String> {
    checks
        .iter()
        .map(|c| {
            let (mark, word) = if c.pass {
                ("✓", "PASS")
            } else {
                ("✗", "FAIL")
            };
            let decimals = if c.name == "descent_time" { 2 } else { 1 };
            let (label, relation) = match c.name {
                "sinks" => ("net weight in water", ">"),
                "descent_time" => ("descent time", "<="),
                _ => ("subsidence", "<="),
            };
            let line = format!(
                "{mark} {word}  {label:<20} {:>10} {relation} {:<8} margin {} {}",
                opt(c.value, decimals, c.unit),
                format!("{:.decimals$} {}", c.limit, c.unit),
                signed(c.margin, decimals),
                c.unit
            );
            if c.name == "sinks" && !c.pass {
                format!("{line}: {}", floats_words(c.value))
            } else {
                line
            }
        })
        .collect()
}

/// What a failed sinks check means, in words: `it floats: it will not sink`.
pub fn floats_words(net_weight_kg: Option<f64>) -> &'static str {
    match net_weight_kg {
        Some(0.0) => "neutral: it will not sink",
        _ => "it floats: it will not sink",
    }
}

/// One line summarising the checks: `READY: all 3 checks pass` or `NOT READY: 2 checks fail`.
pub fn summary_line(checks: &[CheckRow]) -> String {
    let failed = checks.iter().filter(|c| !c.pass).count();
    match failed {
        0 => format!("READY: all {} checks pass", checks.len()),
        1 => "NOT READY: 1 check fails".to_string(),
        n => format!("NOT READY: {n} checks fail"),
    }
}

/// The text summary of `simulate`.
pub fn text(r: &Report) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!("Mission   {} ({})", r.mission, r.mission_file));
    line(format!("Depth     {:.0} m", r.depth_m));
    line(format!(
        "Design    {} spheres, ballast {:.1} kg, plate {:.2} m²",
        r.spheres, r.ballast_kg, r.plate_area_m2
    ));
    line(String::new());
    let varying = r.surface_density_kg_m3 != r.seabed_density_kg_m3
        || r.surface_net_weight_kg != r.net_weight_kg;
    let mut rows = Vec::new();
    if varying {
        rows.push((
            "Water",
            format!(
                "{}, {:.2} kg/m³ at the surface, {:.2} at the seabed",
                r.water_model, r.surface_density_kg_m3, r.seabed_density_kg_m3
            ),
        ));
        rows.push((
            "Net weight at the surface",
            format!("{:.2} kg", r.surface_net_weight_kg),
        ));
        rows.push((
            "Least net weight",
            format!(
                "{:.2} kg ({:.1} N down) at {:.0} m",
                r.net_weight_kg, r.net_force_n, r.min_net_weight_depth_m
            ),
        ));
    } else {
        rows.push((
            "Net weight in water",
            format!("{:.2} kg ({:.1} N down)", r.net_weight_kg, r.net_force_n),
        ));
    }
    rows.extend([
        (
            "Drag",
            format!(
                "{:.1} N·s²/m² · v²  {:+.2} N·s/m · v",
                r.drag_quadratic_n_s2_m2, r.drag_linear_n_s_m
            ),
        ),
        (
            if varying {
                "Terminal velocity, seabed"
            } else {
                "Terminal velocity"
            },
            opt(r.terminal_velocity_m_s, 3, "m/s"),
        ),
        (
            "Descent time (steady)",
            format!(
                "{}  ({})",
                opt(r.descent_time_h, 2, "h"),
                if varying {
                    "Eq. 11 over the column"
                } else {
                    "Eq. 11"
                }
            ),
        ),
        (
            "Descent time (from rest)",
            format!(
                "{}  ({})",
                opt(r.simulated_descent_time_h, 2, "h"),
                r.outcome
            ),
        ),
        ("Landing velocity", opt(r.landing_velocity_m_s, 3, "m/s")),
        (
            "Subsidence",
            format!("{}  (Eq. 12)", opt(r.subsidence_mm, 1, "mm")),
        ),
        (
            "Ascent after release",
            match (r.ascent_velocity_m_s, r.ascent_time_h) {
                (Some(v), Some(t)) => format!(
                    "{v:.3} m/s, {t:.2} h to the surface (lift {:.1} kg)",
                    r.ascent_lift_kg
                ),
                _ => format!(
                    "does not rise: lift {:.1} kg after release",
                    r.ascent_lift_kg
                ),
            },
        ),
    ]);
    if let Some(h) = r.release_after_h {
        rows.push((
            "Surfaces",
            match r.surfacing_time_h {
                Some(t) => format!("{t:.2} h after the drop ({h:.2} h on the seabed)"),
                None => crate::format::MISSING.to_string(),
            },
        ));
    }
    if let (Some(d), Some(b)) = (r.landing_offset_m, r.landing_bearing_deg) {
        rows.push((
            "Drift",
            format!("lands {d:.0} m from the drop, bearing {b:03.0}°"),
        ));
        if let (Some(d), Some(b), Some(dd), Some(bd)) = (
            r.surfacing_offset_m,
            r.surfacing_bearing_deg,
            r.surfacing_from_drop_m,
            r.surfacing_from_drop_bearing_deg,
        ) {
            rows.push((
                "",
                format!(
                    "surfaces {d:.0} m from the landing, bearing {b:03.0}° ({dd:.0} m, {bd:03.0}° from the drop)"
                ),
            ));
        }
    }
    for (label, value) in rows {
        line(format!("{label:<26}{value}"));
    }
    if let Some(c) = &r.calibrated {
        line(String::new());
        for l in beside_table(r, c) {
            line(l);
        }
    }
    line(String::new());
    line("Checks".to_string());
    for l in check_lines_beside(&r.checks, r.calibrated.as_ref()) {
        line(format!("  {l}"));
    }
    line(summary_line(&r.checks));
    if let Some(c) = &r.calibrated {
        line(format!("  {}", c.verdict_line()));
        if let Some(l) = c.shipped_line() {
            line(format!("  {l}"));
        }
    }
    if let Some(deck) = &r.deck {
        for l in crate::deck::text_block(deck) {
            line(l);
        }
    }
    if let Some(mc) = &r.monte_carlo {
        for l in monte_carlo_lines(mc) {
            line(l);
        }
    }
    out
}

/// The mission's model and the calibrated one side by side: the figures that change with the
/// calibration, and the verdict of each.
pub fn beside_table(r: &Report, c: &CalibratedColumn) -> Vec<String> {
    let rows = [
        (
            "Terminal velocity",
            opt(r.terminal_velocity_m_s, 3, "m/s"),
            opt(c.terminal_velocity_m_s, 3, "m/s"),
        ),
        (
            "Descent time (steady)",
            opt(r.descent_time_h, 2, "h"),
            opt(c.descent_time_h, 2, "h"),
        ),
        (
            "Descent time (from rest)",
            opt(r.simulated_descent_time_h, 2, "h"),
            opt(c.simulated_descent_time_h, 2, "h"),
        ),
        (
            "Subsidence",
            opt(r.subsidence_mm, 1, "mm"),
            opt(c.subsidence_mm, 1, "mm"),
        ),
        (
            "Log's dive, landing",
            c.model_landing_min
                .map_or_else(|| "does not land".to_string(), |t| format!("{t:.1} min")),
            format!(
                "{:.1} min (the log: {:.1} min)",
                c.calibrated_landing_min, c.observed_landing_min
            ),
        ),
    ];
    let mut out = vec![format!(
        "{:<26}{:<20}{}",
        "Prediction", "mission's model", c.label
    )];
    out.extend(
        rows.iter()
            .map(|(label, a, b)| format!("{label:<26}{a:<20}{b}")),
    );
    let d = &c.log_dive;
    out.push(format!(
        "{:<26}(the log's dive: {} spheres, ballast {:.1} kg, plate {:.2} m², {:.0} m)",
        "", d.spheres, d.ballast_kg, d.plate_area_m2, d.depth_m
    ));
    out
}

/// The Monte Carlo block of the text summary.
pub fn monte_carlo_lines(mc: &crate::montecarlo::MonteCarlo) -> Vec<String> {
    let p = |x: Option<crate::montecarlo::Percentiles>, decimals: usize, unit: &str| match x {
        Some(q) => format!(
            "{:.decimals$} / {:.decimals$} / {:.decimals$} {unit}",
            q.p5, q.p50, q.p95
        ),
        None => crate::format::MISSING.to_string(),
    };
    let f = &mc.failure_probability;
    vec![
        String::new(),
        format!(
            "Monte Carlo               {} samples, seed {}, {} land (p5 / p50 / p95)",
            mc.samples, mc.seed, mc.landed
        ),
        format!("  descent time            {}", p(mc.descent_time_h, 2, "h")),
        format!(
            "  landing velocity        {}",
            p(mc.landing_velocity_m_s, 3, "m/s")
        ),
        format!("  subsidence              {}", p(mc.subsidence_mm, 1, "mm")),
        format!("  ascent time             {}", p(mc.ascent_time_h, 2, "h")),
        format!(
            "  P(fail)                 sinks {:.3}, descent time {:.3}, subsidence {:.3}, rises {:.3}",
            f.sinks, f.descent_time, f.subsidence, f.rises
        ),
    ]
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

/// The one writer of every command's output file: writes the document to `path` given with
/// `flag` (`-`: standard output), atomically and safely ([`crate::fsutil::write_atomic_with`];
/// a read-only target needs `force`), and reports it (`lander: wrote PATH`,
/// [`crate::messages::wrote`]). Returns whether it went to standard output, so the caller can
/// send its summary to standard error instead and keep the document clean.
pub fn write_out(
    flag: &str,
    path: &std::path::Path,
    bytes: &[u8],
    force: bool,
) -> Result<bool, super::CliError> {
    crate::fsutil::write_atomic_with(path, bytes, crate::fsutil::WriteOptions { force })
        .map_err(|e| super::CliError::Output(format!("{flag} {e}")))?;
    crate::messages::wrote(path);
    Ok(crate::fsutil::is_stdout(path))
}

/// The text of a mission read from `source`, to be written to `out`: its relative paths
/// (`site.dive_logs`, `water.cast`) rewritten for `out`'s folder ([`crate::rebase::rebase`]), so
/// a copy written elsewhere still finds its files. Unchanged for standard output and for the
/// embedded default (its logs are built in).
pub fn mission_for(
    text: &str,
    source: &crate::mission::load::Source,
    out: &std::path::Path,
) -> String {
    match &source.path {
        Some(from) if !crate::fsutil::is_stdout(out) => crate::rebase::rebase(
            text,
            &crate::rebase::folder_of(from),
            &crate::rebase::folder_of(out),
        ),
        _ => text.to_string(),
    }
}

/// Checks before any work that `path` given with `flag` can be written ([`write_out`]).
pub fn check_out(flag: &str, path: &std::path::Path, force: bool) -> Result<(), super::CliError> {
    crate::fsutil::check_target(path, crate::fsutil::WriteOptions { force })
        .map(|_| ())
        .map_err(|e| super::CliError::Output(format!("{flag} {e}")))
}

/// Prints a command's summary: on standard output, or on standard error when the document
/// itself went to standard output.
pub fn summary(text: &str, to_stderr: bool) {
    if to_stderr {
        eprint!("{text}");
    } else {
        super::print(text);
    }
}

pub use crate::messages::Progress;
