//! `lander check`: the constraint checks, with an exit code for scripts.

use std::process::ExitCode;

use clap::Args;
use serde::Serialize;

use super::args::{DesignArgs, Format};
use super::output::{self, CheckRow};
use super::{CliError, EXIT_CHECK_FAILED, EXIT_OK, print};
use crate::physics;

/// Arguments of `check`.
#[derive(Debug, Clone, Args)]
pub struct CheckArgs {
    /// Mission and design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Serialize)]
struct CheckReport<'a> {
    mission: &'a str,
    depth_m: f64,
    spheres: u32,
    ballast_kg: f64,
    plate_area_m2: f64,
    checks: &'a [CheckRow],
    feasible: bool,
    #[serde(flatten)]
    verdict: output::VerdictKeys,
    warnings: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    deck: Option<crate::deck::DesignDeck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    calibrated: Option<output::CalibratedColumn>,
}

/// Runs `check`: the checks, then the Monte Carlo over the mission's uncertainties; exit 0
/// when the design is READY, 1 when a check fails or it is AT RISK (or not ready otherwise).
pub fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    let r = args.design.resolve()?;
    // The log-miss line is the first of the warnings (all on standard error, and in JSON).
    let miss = super::calibrate::log_miss(&r);
    let a = physics::assess(&physics::Model::new(&r.mission), &r.design, r.depth_m);
    a.sane().map_err(CliError::Usage)?;
    let mut rows: Vec<CheckRow> = a.checks.iter().map(CheckRow::from).collect();
    let mut warnings: Vec<String> = miss.iter().map(|m| m.line()).collect();
    warnings.extend(a.warnings.iter().map(ToString::to_string));
    if let Some(d) = crate::ctd::water::deep_water(&r.mission, &r.design, r.depth_m) {
        warnings.push(d.warning());
    }
    let deck = crate::deck::design_deck(&r.mission, &r.design, r.depth_m);
    if let Some(why) = deck.as_ref().and_then(|d| d.not_buildable.as_ref()) {
        warnings.push(why.to_string());
    }
    let deck_ready = deck.as_ref().is_none_or(crate::deck::DesignDeck::feasible);
    let feasible = a.feasible() && deck_ready;
    let verdict = output::verdict_of(&r, deck_ready, None);
    output::with_probabilities(&mut rows, &verdict);
    let calibrated = miss
        .as_ref()
        .and_then(|m| output::calibrated_column(&r, m, &verdict, deck_ready));
    crate::messages::warnings(&warnings);
    let report = CheckReport {
        mission: &r.mission.name,
        depth_m: r.depth_m,
        spheres: r.design.spheres,
        ballast_kg: r.design.ballast_kg,
        plate_area_m2: r.design.plate_area_m2,
        checks: &rows,
        feasible,
        verdict: output::VerdictKeys::from(&verdict),
        warnings,
        deck,
        calibrated,
    };
    let text = match args.format {
        Format::Text => text(&report),
        Format::Json => {
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
                + "\n"
        }
        Format::Csv => csv(&rows)?,
    };
    print(&text);
    Ok(ExitCode::from(if verdict.ready() {
        EXIT_OK
    } else {
        EXIT_CHECK_FAILED
    }))
}

/// The text of `check`: the design, the check lines (the calibrated model's under each), the
/// verdict, which model it follows, and the deck's block.
fn text(report: &CheckReport<'_>) -> String {
    let head = format!(
        "{}: {} spheres, ballast {:.1}\u{a0}kg, plate {:.2}\u{a0}m², depth\u{a0}{:.0}\u{a0}m",
        report.mission, report.spheres, report.ballast_kg, report.plate_area_m2, report.depth_m
    );
    let mut lines = crate::format::wrap(&head, "", crate::format::TEXT_WIDTH);
    lines.extend(
        output::check_lines_beside(report.checks, report.calibrated.as_ref())
            .into_iter()
            .map(|l| format!("  {l}")),
    );
    lines.extend(output::verdict_lines(&report.verdict));
    if let Some(c) = &report.calibrated {
        lines.extend(c.footer_lines());
    }
    if let Some(d) = &report.deck {
        lines.extend(crate::deck::text_block(d));
    }
    let mut s = String::new();
    for l in lines {
        s.push_str(&l);
        s.push('\n');
    }
    s
}

/// The checks as CSV: one row per check with its failure probability (empty without a Monte
/// Carlo).
fn csv(rows: &[CheckRow]) -> Result<String, CliError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| CliError::Output(e.to_string());
    w.write_record([
        "name",
        "value",
        "limit",
        "margin",
        "pass",
        "unit",
        "failure_probability",
    ])
    .map_err(io)?;
    let opt = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for c in rows {
        w.write_record([
            c.name.to_string(),
            opt(c.value),
            c.limit.to_string(),
            opt(c.margin),
            c.pass.to_string(),
            c.unit.to_string(),
            opt(c.failure_probability),
        ])
        .map_err(io)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::Output(e.into_error().to_string()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
