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
    warnings: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    deck: Option<crate::deck::DesignDeck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    calibrated: Option<output::CalibratedColumn>,
}

/// Runs `check`: exit 0 when every check passes, 1 when any fails.
pub fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    let r = args.design.resolve()?;
    // The log-miss line is the first of the warnings (all on standard error, and in JSON).
    let miss = super::calibrate::log_miss(&r);
    let a = physics::assess(&physics::Model::new(&r.mission), &r.design, r.depth_m);
    a.sane().map_err(CliError::Usage)?;
    let calibrated = miss
        .as_ref()
        .and_then(|m| output::calibrated_column(&r, m, &a));
    let rows: Vec<CheckRow> = a.checks.iter().map(CheckRow::from).collect();
    let mut warnings: Vec<String> = miss.iter().map(|m| m.line()).collect();
    warnings.extend(a.warnings.iter().map(ToString::to_string));
    if let Some(d) = crate::ctd::water::deep_water(&r.mission, &r.design, r.depth_m) {
        warnings.push(d.warning());
    }
    let deck = crate::deck::design_deck(&r.mission, &r.design, r.depth_m);
    if let Some(why) = deck.as_ref().and_then(|d| d.not_buildable.as_ref()) {
        warnings.push(why.to_string());
    }
    let feasible = a.feasible() && deck.as_ref().is_none_or(crate::deck::DesignDeck::feasible);
    crate::messages::warnings(&warnings);
    let text = match args.format {
        Format::Text => {
            let mut s = format!(
                "{}: {} spheres, ballast {:.1} kg, plate {:.2} m², depth {:.0} m\n",
                r.mission.name,
                r.design.spheres,
                r.design.ballast_kg,
                r.design.plate_area_m2,
                r.depth_m
            );
            for l in output::check_lines_beside(&rows, calibrated.as_ref()) {
                s.push_str(&format!("  {l}\n"));
            }
            s.push_str(&output::summary_line(&rows));
            s.push('\n');
            if let Some(c) = &calibrated {
                s.push_str(&format!("  {}\n", c.verdict_line()));
                if let Some(l) = c.shipped_line() {
                    s.push_str(&format!("  {l}\n"));
                }
            }
            if let Some(d) = &deck {
                for l in crate::deck::text_block(d) {
                    s.push_str(&l);
                    s.push('\n');
                }
            }
            s
        }
        Format::Json => {
            let report = CheckReport {
                mission: &r.mission.name,
                depth_m: r.depth_m,
                spheres: r.design.spheres,
                ballast_kg: r.design.ballast_kg,
                plate_area_m2: r.design.plate_area_m2,
                checks: &rows,
                feasible,
                warnings,
                deck,
                calibrated,
            };
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
                + "\n"
        }
        Format::Csv => {
            let mut w = csv::Writer::from_writer(Vec::new());
            let io = |e: csv::Error| CliError::Output(e.to_string());
            w.write_record(["name", "value", "limit", "margin", "pass", "unit"])
                .map_err(io)?;
            for c in &rows {
                w.write_record([
                    c.name.to_string(),
                    c.value.map_or_else(String::new, |v| v.to_string()),
                    c.limit.to_string(),
                    c.margin.map_or_else(String::new, |v| v.to_string()),
                    c.pass.to_string(),
                    c.unit.to_string(),
                ])
                .map_err(io)?;
            }
            let bytes = w
                .into_inner()
                .map_err(|e| CliError::Output(e.into_error().to_string()))?;
            String::from_utf8_lossy(&bytes).into_owned()
        }
    };
    print(&text);
    Ok(ExitCode::from(if feasible {
        EXIT_OK
    } else {
        EXIT_CHECK_FAILED
    }))
}
