//! The check rows as printed, the calibrated model's column beside them, and their text lines.

use serde::Serialize;

use super::super::args::Resolved;
use crate::format::{TEXT_WIDTH, signed, with_unit as opt, wrap};
use crate::physics::{Assessment, Check};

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

    /// The calibrated model's line under a check line `mission_line`, its value and margin
    /// in the mission line's columns: `calibrated ✓           1.65 h            margin +1.35 h`.
    fn calibrated_line(&self, name: &str, mission_line: &str) -> Option<String> {
        let c = self.checks.iter().find(|c| c.name == name)?;
        let decimals = if c.name == "descent_time" { 2 } else { 1 };
        let mark = format!("  calibrated {} ", if c.pass { "✓" } else { "✗" });
        let head = format!(
            "{mark}{:>w$}",
            opt(c.value, decimals, c.unit),
            w = CHECK_VALUE_END.saturating_sub(mark.chars().count())
        );
        let margin_col = mission_line
            .find("margin")
            .map_or(0, |b| mission_line[..b].chars().count());
        let gap = margin_col.saturating_sub(head.chars().count()).max(1);
        Some(format!(
            "{head}{}margin {} {}",
            " ".repeat(gap),
            signed(c.margin, decimals),
            c.unit
        ))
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

    /// The lines after the summary line, indented and wrapped to [`TEXT_WIDTH`]: the
    /// [verdict sentence](Self::verdict_line) and, when one is shipped, the
    /// [calibrated mission](Self::shipped_line).
    pub fn footer_lines(&self) -> Vec<String> {
        let mut out = wrap(&self.verdict_line(), "  ", TEXT_WIDTH);
        if let Some(l) = self.shipped_line() {
            out.extend(wrap(&l, "  ", TEXT_WIDTH));
        }
        out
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

/// The column, in characters, where a check line's value ends (`✓ PASS  descent time ... 2.46 h`).
const CHECK_VALUE_END: usize = 39;

/// The check lines, each check's line followed by its calibrated model's line, e.g.
/// `✓ PASS  descent time   2.46 h <= 3.00 h   margin +0.54 h` and
/// `  calibrated ✓         1.65 h             margin +1.35 h`; with a calibrated column, heading
/// lines first saying which model gives the verdict and which is the calibrated one. The
/// lines, with the two spaces the callers put before each, keep to [`TEXT_WIDTH`].
pub fn check_lines_beside(
    checks: &[CheckRow],
    calibrated: Option<&CalibratedColumn>,
) -> Vec<String> {
    let Some(cal) = calibrated else {
        return check_lines(checks);
    };
    let mut out = wrap(
        &format!(
            "mission's model (gives the verdict); under each check, the model {}",
            cal.label
        ),
        "",
        TEXT_WIDTH - 2,
    );
    for c in checks {
        let line = check_line(c);
        let cal_line = cal.calibrated_line(c.name, &line);
        out.push(line);
        out.extend(floats_line(c));
        out.extend(cal_line);
    }
    out
}

/// The check lines, one per check, e.g. `✓ PASS  descent time   2.46 h <= 3.00 h   margin +0.54 h`.
/// A design that floats says so in words, on a line of its own under its check.
pub fn check_lines(checks: &[CheckRow]) -> Vec<String> {
    checks
        .iter()
        .flat_map(|c| std::iter::once(check_line(c)).chain(floats_line(c)))
        .collect()
}

/// One check's line: `✓ PASS  descent time   2.46 h <= 3.00 h   margin +0.54 h`.
fn check_line(c: &CheckRow) -> String {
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
    format!(
        "{mark} {word}  {label:<20} {:>10} {relation} {:<8} margin {} {}",
        opt(c.value, decimals, c.unit),
        format!("{:.decimals$} {}", c.limit, c.unit),
        signed(c.margin, decimals),
        c.unit
    )
}

/// Under a failed `sinks` check, the words for why: `        it floats: it will not sink`.
fn floats_line(c: &CheckRow) -> Option<String> {
    (c.name == "sinks" && !c.pass).then(|| format!("        {}", floats_words(c.value)))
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
