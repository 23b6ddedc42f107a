//! `lander fit-drag`, `fit-plate`, `fit-added-mass`: refit the paper's coefficients from CFD or
//! tank tables (Eq. 6/7, Eq. 9, Table 3) and optionally write them into a mission.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use serde::Serialize;

use super::args::Format;
use super::compare::read_text;
use super::{CliError, EXIT_OK};
use crate::calibrate::coeffs::{self, DragTarget, LinearFit};
use crate::mission::save;

/// Arguments shared by the `fit-*` commands.
#[derive(Debug, Clone, Args)]
pub struct FitArgs {
    /// The table (CSV with a header; `#` comment lines allowed).
    #[arg(value_name = "FILE.csv")]
    pub file: PathBuf,
    /// Write the fitted coefficients into this mission file (comments kept, each changed value
    /// annotated). Nothing is written if the fit fails.
    #[arg(long, value_name = "OUT.toml")]
    pub write: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
    /// The mission to start from when writing. Default: the embedded default.
    #[arg(long, value_name = "M", requires = "write")]
    pub mission: Option<PathBuf>,
    /// Output format (csv: one row per table row with the fitted value and residual).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Which drag coefficients `fit-drag` replaces when writing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum TargetArg {
    /// The lander's (Eq. 6).
    #[default]
    Lander,
    /// One sphere's (Eq. 7).
    Sphere,
}

/// Arguments of `fit-drag`.
#[derive(Debug, Clone, Args)]
pub struct FitDragArgs {
    /// Table, mission and format.
    #[command(flatten)]
    pub common: FitArgs,
    /// Which coefficients the fit replaces when writing.
    #[arg(long, value_enum, default_value_t = TargetArg::Lander)]
    pub target: TargetArg,
}

/// One table row beside the fit.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The table's x value (velocity m/s, plate area m², acceleration m/s²).
    pub x: f64,
    /// The table's y value (force N, drag factor, force difference N).
    pub y: f64,
    /// The fitted y.
    pub fitted: f64,
    /// y − fitted.
    pub residual: f64,
}

fn rows(x: &[f64], y: &[f64], fit: &LinearFit) -> Vec<Row> {
    x.iter()
        .zip(y)
        .zip(fit.fitted.iter().zip(&fit.residuals))
        .map(|((x, y), (f, r))| Row {
            x: *x,
            y: *y,
            fitted: *f,
            residual: *r,
        })
        .collect()
}

/// What a fit prints as JSON: the named coefficients, R², the rows.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// The table file.
    pub file: String,
    /// The model fitted, in words.
    pub model: &'static str,
    /// Coefficients by name (fit-drag: `quadratic`, `linear`; fit-plate: `c0`, `c1`, `c2`;
    /// fit-added-mass: `added_mass_kg`), flattened into the JSON object.
    #[serde(flatten)]
    pub coefficients: serde_json::Map<String, serde_json::Value>,
    /// Coefficient of determination.
    pub r_squared: f64,
    /// RMS of the residuals, in y's unit.
    pub rms_residual: f64,
    /// Condition number of the column-scaled design matrix.
    pub condition_number: f64,
    /// Column names of x and y.
    pub columns: [&'static str; 2],
    /// Every row with its fitted value and residual.
    pub rows: Vec<Row>,
    /// Extra figures (e.g. the drag at 1 m/s).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The mission written, if any.
    pub written: Option<String>,
}

fn coefficient_map(pairs: &[(&str, f64)]) -> serde_json::Map<String, serde_json::Value> {
    pairs
        .iter()
        .map(|(k, v)| ((*k).to_string(), serde_json::json!(v)))
        .collect()
}

fn text(r: &FitReport, names: &[(&str, &str)]) -> String {
    let mut out = format!(
        "Table        {} ({} rows)\nModel        {}\n",
        r.file,
        r.rows.len(),
        r.model
    );
    for (key, unit) in names {
        let v = r
            .coefficients
            .get(*key)
            .and_then(serde_json::Value::as_f64)
            .unwrap_or(f64::NAN);
        out.push_str(&format!("  {key:<14} {v:.6} {unit}\n"));
    }
    out.push_str(&format!(
        "R²           {:.6}\nRMS residual {:.4}\n",
        r.r_squared, r.rms_residual
    ));
    for n in &r.notes {
        out.push_str(n);
        out.push('\n');
    }
    out.push_str(&format!(
        "\n{:>12} {:>12} {:>12} {:>12}\n",
        r.columns[0], r.columns[1], "fitted", "residual"
    ));
    for row in &r.rows {
        out.push_str(&format!(
            "{:>12.4} {:>12.4} {:>12.4} {:>+12.4}\n",
            row.x, row.y, row.fitted, row.residual
        ));
    }
    out
}

fn csv_rows(r: &FitReport) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([r.columns[0], r.columns[1], "fitted", "residual"])?;
    for row in &r.rows {
        w.write_record([
            row.x.to_string(),
            row.y.to_string(),
            row.fitted.to_string(),
            row.residual.to_string(),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Applies `edits` to the starting mission and writes it to `out` after checking it loads.
fn write_mission(args: &FitArgs, out: &Path, edits: &[save::Edit]) -> Result<String, CliError> {
    let (_, source) = crate::load::mission(args.mission.as_deref())?;
    let shown = out.display().to_string();
    let text =
        save::apply(&source.text, edits, &shown).map_err(|e| CliError::Usage(e.to_string()))?;
    let text = super::output::mission_for(&text, &source, out);
    crate::load::parse(&text, &shown).map_err(|e| {
        CliError::Usage(format!(
            "the fitted coefficients do not make a valid mission: {e}"
        ))
    })?;
    super::output::write_out("--write", out, text.as_bytes(), args.force)?;
    Ok(shown)
}

fn finish(
    args: &FitArgs,
    mut r: FitReport,
    names: &[(&str, &str)],
    edits: impl FnOnce(&str) -> Vec<save::Edit>,
    command: &str,
) -> Result<ExitCode, CliError> {
    if let Some(out) = &args.write {
        let why = format!(
            "fitted by `lander {command} {}` (R² = {:.6}, {} rows)",
            r.file,
            r.r_squared,
            r.rows.len()
        );
        r.written = Some(write_mission(args, out, &edits(&why))?);
    }
    let text_out = match args.format {
        Format::Text => text(&r, names),
        Format::Json => {
            serde_json::to_string_pretty(&r).map_err(|e| CliError::Output(e.to_string()))? + "\n"
        }
        Format::Csv => csv_rows(&r).map_err(|e| CliError::Output(e.to_string()))?,
    };
    // With `--write -` the mission is the standard output: the summary goes to standard error.
    let to_stderr = args.write.as_deref().is_some_and(crate::fsutil::is_stdout);
    super::output::summary(&text_out, to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}

fn rms(v: &[f64]) -> f64 {
    crate::calibrate::compare::rms(v.iter().copied())
}

fn bad(e: coeffs::CoeffError) -> CliError {
    CliError::Usage(e.to_string())
}

/// Runs `fit-drag`.
pub fn run_drag(args: &FitDragArgs) -> Result<ExitCode, CliError> {
    let a = &args.common;
    let shown = a.file.display().to_string();
    let f = coeffs::fit_drag(&read_text(&a.file)?, &shown).map_err(bad)?;
    let r = FitReport {
        file: shown,
        model: "F = quadratic·v|v| + linear·v (Eq. 6/7 form), N with v in m/s",
        coefficients: coefficient_map(&[
            ("quadratic", f.quadratic_n_s2_m2),
            ("linear", f.linear_n_s_m),
        ]),
        r_squared: f.fit.r_squared,
        rms_residual: rms(&f.fit.residuals),
        condition_number: f.fit.condition_number,
        columns: coeffs::DRAG_COLUMNS,
        rows: rows(&f.velocity_m_s, &f.force_n, &f.fit),
        notes: vec![format!("Drag at 1 m/s {:.2} N", f.force_at_n(1.0))],
        written: None,
    };
    let target = match args.target {
        TargetArg::Lander => DragTarget::Lander,
        TargetArg::Sphere => DragTarget::Sphere,
    };
    finish(
        a,
        r,
        &[("quadratic", "N·s²/m²"), ("linear", "N·s/m")],
        |why| coeffs::drag_edits(&f, target, why),
        "fit-drag",
    )
}

/// Runs `fit-plate`.
pub fn run_plate(a: &FitArgs) -> Result<ExitCode, CliError> {
    let shown = a.file.display().to_string();
    let f = coeffs::fit_plate(&read_text(&a.file)?, &shown).map_err(bad)?;
    let [c0, c1, c2] = f.coefficients;
    let r = FitReport {
        file: shown,
        model: "f(A) = c0 + c1·A + c2·A² (Eq. 9), A in m²",
        coefficients: coefficient_map(&[("c0", c0), ("c1", c1), ("c2", c2)]),
        r_squared: f.fit.r_squared,
        rms_residual: rms(&f.fit.residuals),
        condition_number: f.fit.condition_number,
        columns: coeffs::PLATE_COLUMNS,
        rows: rows(&f.plate_area_m2, &f.drag_factor, &f.fit),
        notes: vec![format!(
            "Fitted range {}-{} m² (written as drag.plate_fit_min_m2/max_m2)",
            f.area_min_m2, f.area_max_m2
        )],
        written: None,
    };
    finish(
        a,
        r,
        &[("c0", ""), ("c1", "1/m²"), ("c2", "1/m⁴")],
        |why| coeffs::plate_edits(&f, why),
        "fit-plate",
    )
}

/// Runs `fit-added-mass`.
pub fn run_added_mass(a: &FitArgs) -> Result<ExitCode, CliError> {
    let shown = a.file.display().to_string();
    let f = coeffs::fit_added_mass(&read_text(&a.file)?, &shown).map_err(bad)?;
    let r = FitReport {
        file: shown,
        model: "F_diff = M_A·a (Table 3's method), N with a in m/s²",
        coefficients: coefficient_map(&[("added_mass_kg", f.added_mass_kg)]),
        r_squared: f.fit.r_squared,
        rms_residual: rms(&f.fit.residuals),
        condition_number: f.fit.condition_number,
        columns: coeffs::ADDED_MASS_COLUMNS,
        rows: rows(&f.acceleration_m_s2, &f.force_difference_n, &f.fit),
        notes: Vec::new(),
        written: None,
    };
    finish(
        a,
        r,
        &[("added_mass_kg", "kg")],
        |why| coeffs::added_mass_edits(&f, why),
        "fit-added-mass",
    )
}
