//! The check rows as printed, the calibrated model's column beside them, and their text lines.

use serde::Serialize;

use super::super::args::Resolved;
use crate::format::{TEXT_WIDTH, signed, with_unit as opt, wrap};
use crate::montecarlo::MonteCarlo;
use crate::montecarlo::verdict::{self, Kind, Verdict};
use crate::physics::Check;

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
    /// Fraction of the verdict's Monte Carlo dives failing it, 0–1 (left out without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure_probability: Option<f64>,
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
            failure_probability: None,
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
    /// The calibrated model's verdict, with its own Monte Carlo (`ready`, `at_risk`, …).
    pub verdict: Kind,
    /// The calibrated model's verdict in words.
    pub verdict_line: String,
    /// Whether it differs from the mission's model's verdict (which is the one given).
    pub verdict_differs: bool,
    /// When it differs: which verdict is given and why, and the calibrated one.
    #[serde(skip)]
    follows: Option<String>,
}

impl CalibratedColumn {
    /// The column for `design` from the miss and the calibrated prediction beside it
    /// ([`crate::calibrate::miss::beside`]); `given` is the mission's model's verdict and
    /// `calibrated` the calibrated model's.
    pub fn new(
        miss: &crate::calibrate::miss::LogMiss,
        beside: &crate::calibrate::miss::Beside,
        given: &Verdict,
        calibrated: Verdict,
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
            verdict: calibrated.kind,
            verdict_differs: given.kind != calibrated.kind,
            follows: verdict::follows_line(given, &calibrated, &beside.label),
            verdict_line: calibrated.line,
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

    /// The sentence after the verdict: which verdict is given and why, and the calibrated
    /// model's where it differs; else that the calibrated model gives the same.
    pub fn follows_line(&self) -> String {
        self.follows.clone().unwrap_or_else(|| {
            format!(
                "The verdict follows the mission's model; the model {} gives the same verdict.",
                self.label
            )
        })
    }

    /// Where the calibrated mission is, when one is shipped: a line to print.
    pub fn shipped_line(&self) -> Option<String> {
        self.shipped_mission
            .map(|p| format!("calibrated mission shipped with lander: {p}"))
    }

    /// The lines after the summary line, indented and wrapped to [`TEXT_WIDTH`]: the
    /// [verdict sentence](Self::follows_line) and, when one is shipped, the
    /// [calibrated mission](Self::shipped_line).
    pub fn footer_lines(&self) -> Vec<String> {
        let mut out = wrap(&self.follows_line(), "  ", TEXT_WIDTH);
        if let Some(l) = self.shipped_line() {
            out.extend(wrap(&l, "  ", TEXT_WIDTH));
        }
        out
    }
}

/// The calibrated column for the resolved design, where `miss` has a calibration: the
/// calibrated prediction ([`crate::calibrate::miss::beside`]) and its verdict, with its own
/// Monte Carlo, beside `given`, the mission's model's verdict; `deck_ready` as for that one.
pub fn calibrated_column(
    r: &Resolved,
    miss: &crate::calibrate::miss::LogMiss,
    given: &Verdict,
    deck_ready: bool,
) -> Option<CalibratedColumn> {
    let beside = crate::calibrate::miss::beside(miss, &r.design, r.depth_m, 10.0)?;
    let model = &miss.calibrated.as_ref()?.model;
    let calibrated = verdict::judge_design(model, &r.design, r.depth_m, deck_ready, None);
    CalibratedColumn::new(
        miss,
        &beside,
        given,
        calibrated,
        crate::calibrate::miss::shipped_calibrated(&r.mission),
    )
}

/// The verdict of the resolved design by the mission's model, with the Monte Carlo `mc`, or
/// without one the verdict's own ([`verdict::monte_carlo`]); `deck_ready` true without a
/// buoyancy budget.
pub fn verdict_of(r: &Resolved, deck_ready: bool, mc: Option<&MonteCarlo>) -> Verdict {
    let model = crate::physics::Model::new(&r.mission);
    verdict::judge_design(&model, &r.design, r.depth_m, deck_ready, mc)
}

/// The check rows with each one's failure probability from `v`'s Monte Carlo.
pub fn with_probabilities(rows: &mut [CheckRow], v: &Verdict) {
    for row in rows {
        row.failure_probability = v.probability_of(row.name);
    }
}

/// The verdict's keys in a command's JSON, beside its checks.
#[derive(Debug, Clone, Serialize)]
pub struct VerdictKeys {
    /// `ready`, `at_risk`, `fails`, `never_lands`, `does_not_rise` or `deck_not_ready`.
    pub verdict: Kind,
    /// The verdict in words.
    pub verdict_line: String,
    /// Fraction of the Monte Carlo's dives in which some check fails; null without a Monte
    /// Carlo (no uncertainty declared).
    pub failure_probability: Option<f64>,
    /// The most a READY design may have (`limits.max_failure_probability`).
    pub max_failure_probability: f64,
    /// Fraction of the dives that do not rise after release.
    pub rises_failure_probability: Option<f64>,
    /// Samples of the verdict's Monte Carlo; null without one.
    pub verdict_samples: Option<usize>,
}

impl From<&Verdict> for VerdictKeys {
    fn from(v: &Verdict) -> Self {
        VerdictKeys {
            verdict: v.kind,
            verdict_line: v.line.clone(),
            failure_probability: v.failure_probability,
            max_failure_probability: v.max_failure_probability,
            rises_failure_probability: v.probability_of("rises"),
            verdict_samples: v.samples,
        }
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

/// The verdict's lines under the checks, wrapped to [`TEXT_WIDTH`]:
/// `AT RISK: the descent takes longer than 3 h in 49.4 % of dives (5 % allowed)`.
pub fn verdict_lines(v: &VerdictKeys) -> Vec<String> {
    wrap(&v.verdict_line, "", TEXT_WIDTH)
}
