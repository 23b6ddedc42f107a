//! `lander calibrate`: fit the drag scale (and optionally the added mass) to a dive log and
//! write a calibrated mission that keeps the original's comments and records its provenance.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use serde::Serialize;

use super::args::{DesignArgs, Resolved};
use super::compare::load_log;
use super::{CliError, EXIT_OK};
use crate::calibrate::{self, Calibration, Dive, FitKind, Parameter, Provenance};
use crate::divelog::DiveLog;
use crate::mission::Design;

/// Output format of `calibrate` and the `fit-*` commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum TextJson {
    /// A readable summary.
    #[default]
    Text,
    /// One JSON document.
    Json,
}

/// What to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FitArg {
    /// The drag scale only.
    #[default]
    Drag,
    /// A net-weight correction only (`lander.weight_trim_kg`, kg).
    #[value(name = "weight-trim")]
    WeightTrim,
    /// The drag scale and the weight trim: needs dives at two or more net weights.
    #[value(name = "drag+weight-trim")]
    DragWeightTrim,
    /// The drag scale and the added mass.
    #[value(name = "drag+added-mass")]
    DragAddedMass,
}

impl From<FitArg> for FitKind {
    fn from(f: FitArg) -> Self {
        match f {
            FitArg::Drag => FitKind::Drag,
            FitArg::WeightTrim => FitKind::WeightTrim,
            FitArg::DragWeightTrim => FitKind::DragWeightTrim,
            FitArg::DragAddedMass => FitKind::DragAddedMass,
        }
    }
}

/// Arguments of `calibrate`.
#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// Mission and the design the log was recorded with (for a log whose `# dive:` line does
    /// not say; given here, it overrides the line).
    #[command(flatten)]
    pub design: DesignArgs,
    /// Dive log (CSV: `time_min` or `time_s`, then `depth_m`; a `# dive:` line may give the
    /// dive's design and depth). Repeat it to fit several dives together. Default: every
    /// `site.dive_logs` entry of the mission.
    #[arg(long, value_name = "FILE")]
    pub log: Vec<PathBuf>,
    /// What to fit.
    #[arg(long, value_enum, default_value_t = FitArg::Drag)]
    pub fit: FitArg,
    /// Write the calibrated mission here (the original's comments kept, a `[calibration]`
    /// table recording where the calibration came from). Nothing is written if the fit fails.
    #[arg(long, value_name = "OUT.toml")]
    pub write: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,

    /// Most Levenberg–Marquardt iterations (1-10000); a fit that needs more is refused.
    #[arg(long, value_name = "N", default_value_t = calibrate::fit::MAX_ITERATIONS, allow_negative_numbers = true, value_parser = super::values::iterations)]
    pub max_iterations: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TextJson::Text)]
    pub format: TextJson,
}

/// One fitted parameter in the JSON report.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// `drag scale`, `weight trim` or `added mass`.
    pub parameter: &'static str,
    /// The mission key it sets.
    pub key: &'static str,
    /// Value before.
    pub before: f64,
    /// Fitted value (as written).
    pub estimate: f64,
    /// Standard error, in the parameter's unit.
    pub std_error: f64,
}

/// One dive in the JSON report.
#[derive(Debug, Clone, Serialize)]
pub struct DiveReport {
    /// The log as named.
    pub log: String,
    /// Date from the log's dive line.
    pub date: Option<String>,
    /// Spheres of the dive's design.
    pub spheres: u32,
    /// Ballast of the dive's design, kg.
    pub ballast_kg: f64,
    /// Plate area of the dive's design, m².
    pub plate_area_m2: f64,
    /// Water depth of the dive, m.
    pub depth_m: f64,
    /// Fixes.
    pub fixes: usize,
    /// RMS error before, m.
    pub rms_before_m: f64,
    /// RMS error after, m.
    pub rms_after_m: f64,
    /// Model landing before, min.
    pub model_landing_before_min: Option<f64>,
    /// Model landing after, min.
    pub model_landing_after_min: Option<f64>,
    /// Observed landing, min.
    pub observed_landing_min: Option<f64>,
}

/// What `calibrate` prints as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrateReport {
    /// Mission name.
    pub mission: String,
    /// Mission file, or `<embedded default>`.
    pub mission_file: String,
    /// The log(s) as named (several joined with ` + `).
    pub log: String,
    /// Fixes fitted, over every dive.
    pub fixes: usize,
    /// `drag`, `weight-trim`, `drag+weight-trim` or `drag+added-mass`.
    pub fit: &'static str,
    /// Every fitted parameter: before, estimate, standard error.
    pub estimates: Vec<Estimate>,
    /// Correlation between the two fitted parameters (two-parameter fits), else null.
    pub correlation: Option<f64>,
    /// Fitted drag scale (as written), dimensionless.
    pub drag_scale: f64,
    /// Drag scale before.
    pub drag_scale_before: f64,
    /// Standard error of the drag scale (0 when not fitted).
    pub drag_scale_std_error: f64,
    /// Added mass after, kg (fitted, or unchanged).
    pub added_mass_kg: f64,
    /// Added mass before, kg.
    pub added_mass_before_kg: f64,
    /// Standard error of the added mass, kg (null when not fitted).
    pub added_mass_std_error_kg: Option<f64>,
    /// Weight trim after, kg (fitted, or unchanged).
    pub weight_trim_kg: f64,
    /// Weight trim before, kg.
    pub weight_trim_before_kg: f64,
    /// Standard error of the weight trim, kg (null when not fitted).
    pub weight_trim_std_error_kg: Option<f64>,
    /// RMS depth error before, m, over every fix.
    pub rms_before_m: f64,
    /// RMS depth error with the values as written, m, over every fix.
    pub rms_after_m: f64,
    /// rms_before / rms_after.
    pub improvement_factor: f64,
    /// Largest error before, m (first dive).
    pub max_error_before_m: f64,
    /// Largest error after, m (first dive).
    pub max_error_after_m: f64,
    /// Model landing before, min (first dive).
    pub model_landing_before_min: Option<f64>,
    /// Model landing after, min (first dive).
    pub model_landing_after_min: Option<f64>,
    /// Observed landing, min (first dive).
    pub observed_landing_min: Option<f64>,
    /// Terminal velocity before, m/s (first dive).
    pub model_terminal_velocity_before_m_s: Option<f64>,
    /// Terminal velocity after, m/s (first dive).
    pub model_terminal_velocity_after_m_s: Option<f64>,
    /// Observed steady speed, m/s (first dive).
    pub observed_steady_velocity_m_s: Option<f64>,
    /// Every dive fitted.
    pub dives: Vec<DiveReport>,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Always true (a fit that does not converge is an error).
    pub converged: bool,
    /// Condition number of the normal matrix scaled to unit diagonal.
    pub condition_number: f64,
    /// The calibrated mission file written, if any.
    pub written: Option<String>,
    /// Reasons for care (also printed on standard error).
    pub warnings: Vec<String>,
}

fn report(p: &Prepared, written: Option<String>) -> CalibrateReport {
    let r = &p.resolved;
    let c = &p.calibration;
    CalibrateReport {
        mission: r.mission.name.clone(),
        mission_file: r.source.display_name(),
        log: p.log_name.clone(),
        fixes: c.fixes(),
        fit: c.fit.name(),
        estimates: c
            .fit
            .fitted()
            .iter()
            .zip(&c.std_errors)
            .map(|(q, se)| Estimate {
                parameter: q.name(),
                key: q.key(),
                before: q.get(&r.mission),
                estimate: c.value(*q),
                std_error: *se,
            })
            .collect(),
        correlation: c.correlation,
        drag_scale: c.drag_scale,
        drag_scale_before: c.drag_scale_before,
        drag_scale_std_error: c.std_error(Parameter::DragScale).unwrap_or(0.0),
        added_mass_kg: c.added_mass_kg,
        added_mass_before_kg: c.added_mass_before_kg,
        added_mass_std_error_kg: c.std_error(Parameter::AddedMass),
        weight_trim_kg: c.weight_trim_kg,
        weight_trim_before_kg: c.weight_trim_before_kg,
        weight_trim_std_error_kg: c.std_error(Parameter::WeightTrim),
        rms_before_m: c.rms_before_m(),
        rms_after_m: c.rms_after_m(),
        improvement_factor: c.rms_before_m() / c.rms_after_m().max(1e-300),
        max_error_before_m: c.before.max_error_m,
        max_error_after_m: c.after.max_error_m,
        model_landing_before_min: c.before.model_landing_min,
        model_landing_after_min: c.after.model_landing_min,
        observed_landing_min: c.after.observed_landing_min,
        model_terminal_velocity_before_m_s: c.before.model_terminal_velocity_m_s,
        model_terminal_velocity_after_m_s: c.after.model_terminal_velocity_m_s,
        observed_steady_velocity_m_s: c.after.steady.map(|s| s.velocity_m_s),
        dives: c
            .dives
            .iter()
            .zip(&p.logs)
            .map(|(d, (log, name))| DiveReport {
                log: name.clone(),
                date: log.dive.date.clone(),
                spheres: d.design.spheres,
                ballast_kg: d.design.ballast_kg,
                plate_area_m2: d.design.plate_area_m2,
                depth_m: d.depth_m,
                fixes: d.before.fixes.len(),
                rms_before_m: d.before.rms_error_m,
                rms_after_m: d.after.rms_error_m,
                model_landing_before_min: d.before.model_landing_min,
                model_landing_after_min: d.after.model_landing_min,
                observed_landing_min: d.after.observed_landing_min,
            })
            .collect(),
        iterations: c.iterations,
        converged: true,
        condition_number: c.condition_number,
        written,
        warnings: Vec::new(),
    }
}

use crate::format::fixed as opt;

/// The text rendering.
pub fn text(r: &CalibrateReport) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!("Mission      {} ({})", r.mission, r.mission_file));
    line(format!("Log          {} ({} fixes)", r.log, r.fixes));
    if r.dives.len() > 1 {
        for d in &r.dives {
            line(format!(
                "  dive       {}{}: {} spheres, {} kg, {} m², {} m; RMS {:.1} -> {:.1} m; lands {} -> {} min, observed {}",
                d.log,
                d.date
                    .as_ref()
                    .map(|s| format!(" ({s})"))
                    .unwrap_or_default(),
                d.spheres,
                d.ballast_kg,
                d.plate_area_m2,
                d.depth_m,
                d.rms_before_m,
                d.rms_after_m,
                opt(d.model_landing_before_min, 1),
                opt(d.model_landing_after_min, 1),
                opt(d.observed_landing_min, 1)
            ));
        }
    }
    line(format!(
        "Fit          {} by Levenberg-Marquardt: converged in {} iterations, condition number {:.3}",
        r.fit, r.iterations, r.condition_number
    ));
    if r.fit == "drag" || r.fit == "drag+added-mass" {
        line(format!(
            "Drag scale   {:?} -> {:?} (standard error {:.4})",
            r.drag_scale_before, r.drag_scale, r.drag_scale_std_error
        ));
    } else if let Some(e) = r.estimates.iter().find(|e| e.key == "drag.scale") {
        line(format!(
            "Drag scale   {:?} -> {:?} (standard error {:.4})",
            e.before, e.estimate, e.std_error
        ));
    }
    if let Some(se) = r.added_mass_std_error_kg {
        line(format!(
            "Added mass   {:?} -> {:?} kg (standard error {se:.0} kg)",
            r.added_mass_before_kg, r.added_mass_kg
        ));
    }
    if let Some(se) = r.weight_trim_std_error_kg {
        line(format!(
            "Weight trim  {:+.1} -> {:+.1} kg (standard error {se:.1} kg)",
            r.weight_trim_before_kg, r.weight_trim_kg
        ));
    }
    if let Some(rho) = r.correlation {
        line(format!("Correlation  {rho:+.3} between the two estimates"));
    }
    line(format!(
        "RMS error    {:.1} -> {:.1} m ({:.1}x smaller); largest {:.1} -> {:.1} m",
        r.rms_before_m,
        r.rms_after_m,
        r.improvement_factor,
        r.max_error_before_m,
        r.max_error_after_m
    ));
    line(format!(
        "Terminal     {} -> {} m/s; observed steady {} m/s",
        opt(r.model_terminal_velocity_before_m_s, 3),
        opt(r.model_terminal_velocity_after_m_s, 3),
        opt(r.observed_steady_velocity_m_s, 3)
    ));
    line(format!(
        "Landing      model {} -> {} min; observed {} min",
        opt(r.model_landing_before_min, 1),
        opt(r.model_landing_after_min, 1),
        opt(r.observed_landing_min, 1)
    ));
    if r.written.is_none() {
        line("Not written  (give --write OUT.toml to save the calibrated mission)".into());
    }
    out
}

/// The command recorded in a calibrated file: what reproduces it (without --write/--format).
pub fn canonical_command(args: &CalibrateArgs) -> String {
    let mut parts = vec!["lander calibrate".to_string()];
    let d = &args.design;
    if let Some(m) = &d.mission {
        parts.push(m.display().to_string());
    }
    for (flag, v) in [
        ("--depth", d.depth.map(|v| v.to_string())),
        ("--spheres", d.spheres.map(|v| v.to_string())),
        ("--ballast", d.ballast.map(|v| v.to_string())),
        ("--plate", d.plate.map(|v| v.to_string())),
    ] {
        if let Some(v) = v {
            parts.push(format!("{flag} {v}"));
        }
    }
    for log in &args.log {
        parts.push(format!("--log {}", log.display()));
    }
    parts.push(format!("--fit {}", FitKind::from(args.fit).name()));
    if args.max_iterations != calibrate::fit::MAX_ITERATIONS {
        parts.push(format!("--max-iterations {}", args.max_iterations));
    }
    parts.join(" ")
}

/// A calibration ready to print and write.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The mission and design calibrated.
    pub resolved: Resolved,
    /// The log(s) as named (several joined with ` + `).
    pub log_name: String,
    /// Every log with its name as given.
    pub logs: Vec<(DiveLog, String)>,
    /// The fit.
    pub calibration: Calibration,
    /// The calibrated mission file's text.
    pub text: String,
}

/// The logs to fit: every `--log`, or every `site.dive_logs` entry of the mission, each with
/// its name as given.
fn load_logs(
    args: &CalibrateArgs,
    resolved: &Resolved,
) -> Result<Vec<(DiveLog, String)>, CliError> {
    if args.log.is_empty() {
        if resolved.mission.site.dive_logs.is_empty() {
            return Err(CliError::Usage(format!(
                "no --log given and {} names no site.dive_logs; give --log FILE",
                resolved.source.display_name()
            )));
        }
        let logs = crate::load::dive_logs(&resolved.mission, &resolved.source)
            .map_err(|e| CliError::Usage(e.to_string()))?;
        return Ok(logs
            .into_iter()
            .zip(resolved.mission.site.dive_logs.iter().cloned())
            .collect());
    }
    args.log
        .iter()
        .map(|path| load_log(Some(path), resolved))
        .collect()
}

/// The dive a log is of: the mission's design and depth, what the log's `# dive:` line says,
/// then what the command line gives (which wins); checked like the mission's own values.
fn dive_of(
    args: &CalibrateArgs,
    resolved: &Resolved,
    log: &DiveLog,
    name: &str,
) -> Result<(Design, f64), CliError> {
    let m = &resolved.mission;
    let d = &args.design;
    let stated = log.dive.apply(&m.design);
    let design = Design {
        spheres: d.spheres.unwrap_or(stated.spheres),
        ballast_kg: d.ballast.unwrap_or(stated.ballast_kg),
        plate_area_m2: d.plate.unwrap_or(stated.plate_area_m2),
    };
    let depth_m = d.depth.or(log.dive.depth_m).unwrap_or(m.site.depth_m);
    let bad = |e: crate::mission::FieldError| CliError::Usage(format!("{name}: the dive's {e}"));
    crate::mission::validate::design_in_mission("dive.", m, &design).map_err(bad)?;
    crate::mission::dive::covers_depth("dive.depth_m", m, depth_m).map_err(bad)?;
    Ok((design, depth_m))
}

/// Everything `calibrate` does short of writing and printing: load, fit and build the
/// calibrated file's text (the path the shipped calibrated missions are checked against).
pub fn prepare(args: &CalibrateArgs) -> Result<Prepared, CliError> {
    let resolved = args.design.resolve()?;
    let logs = load_logs(args, &resolved)?;
    let mut dives_at = Vec::with_capacity(logs.len());
    for (log, name) in &logs {
        dives_at.push(dive_of(args, &resolved, log, name)?);
    }
    let dives: Vec<Dive<'_>> = logs
        .iter()
        .zip(&dives_at)
        .map(|((log, _), (design, depth_m))| Dive {
            design: *design,
            depth_m: *depth_m,
            log,
        })
        .collect();
    let log_name = logs
        .iter()
        .map(|(_, n)| n.as_str())
        .collect::<Vec<_>>()
        .join(" + ");
    let provenance = Provenance {
        base_file: resolved.source.display_name(),
        log: log_name.clone(),
        command: canonical_command(args),
    };
    let out_name = args.write.as_ref().map_or_else(
        || resolved.source.display_name(),
        |p| p.display().to_string(),
    );
    let (calibration, text) = calibrate::calibrate_dives_to_text(
        &resolved.source.text,
        &out_name,
        &resolved.mission,
        &dives,
        args.fit.into(),
        calibrate::FitOptions {
            max_iterations: args.max_iterations,
        },
        &provenance,
        &|text: &str| {
            let read_cast = crate::load::cast_reader(
                resolved
                    .source
                    .path
                    .as_deref()
                    .and_then(std::path::Path::parent)
                    .map(std::path::Path::to_path_buf),
            );
            crate::load::parse_with(text, &out_name, &read_cast).map_err(|e| e.to_string())
        },
    )
    .map_err(CliError::Usage)?;
    drop(dives);
    Ok(Prepared {
        resolved,
        log_name,
        logs,
        calibration,
        text,
    })
}

/// The mission's `site.dive_logs` are relative to its folder; a calibrated copy that cannot
/// find them from its own (the embedded default's logs are built in) is still valid, but
/// says so: the warning, if any.
fn logs_do_not_resolve(path: &std::path::Path, text: &str) -> Option<String> {
    let shown = path.display().to_string();
    let m = crate::load::parse(text, &shown).ok()?;
    let source = crate::mission::load::Source {
        path: Some(path.to_path_buf()),
        text: text.to_string(),
    };
    crate::load::dive_logs(&m, &source).err().map(|e| {
        format!(
            "{shown}: its site.dive_logs do not resolve from its folder ({e}); \
             edit the paths or write it beside the original"
        )
    })
}

/// Runs `calibrate`.
pub fn run(args: &CalibrateArgs) -> Result<ExitCode, CliError> {
    if let Some(path) = &args.write {
        super::output::check_out("--write", path, args.force)?;
    }
    let p = prepare(args)?;
    let mut to_stderr = false;
    let mut warnings = Vec::new();
    let written = match &args.write {
        Some(path) => {
            let text = super::output::mission_for(&p.text, &p.resolved.source, path);
            if super::output::write_out("--write", path, text.as_bytes(), args.force)? {
                to_stderr = true;
            } else {
                warnings.extend(logs_do_not_resolve(path, &text));
            }
            Some(path.display().to_string())
        }
        None => None,
    };
    crate::messages::warnings(&warnings);
    let mut r = report(&p, written);
    r.warnings = warnings;
    let out = match args.format {
        TextJson::Text => text(&r),
        TextJson::Json => {
            serde_json::to_string_pretty(&r).map_err(|e| CliError::Output(e.to_string()))? + "\n"
        }
    };
    super::output::summary(&out, to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}

/// Whether the resolved mission's model misses one of its own `site.dive_logs` by more than
/// [`calibrate::miss::MISS_FRACTION`] in landing time ([`calibrate::miss::check`]). Logs that
/// cannot be read are passed over here (`lander compare` reports them).
pub fn log_miss(resolved: &Resolved) -> Option<calibrate::miss::LogMiss> {
    calibrate::miss::check(&resolved.mission, &mission_logs(resolved))
}

/// The resolved mission's `site.dive_logs`, read; none when it names none or one cannot be
/// read (`lander compare` reports that).
pub fn mission_logs(resolved: &Resolved) -> Vec<crate::divelog::DiveLog> {
    if resolved.mission.site.dive_logs.is_empty() {
        return Vec::new();
    }
    crate::load::dive_logs(&resolved.mission, &resolved.source).unwrap_or_default()
}

/// Prints [`log_miss`]'s line as a warning on standard error (standard output keeps the
/// report, so JSON and captures stay as they are).
pub fn warn_log_miss(resolved: &Resolved) {
    if let Some(miss) = log_miss(resolved) {
        warn_miss(&miss);
    }
}

/// Prints `miss`'s line as a warning on standard error.
pub fn warn_miss(miss: &calibrate::miss::LogMiss) {
    crate::messages::warning(miss.line());
}
