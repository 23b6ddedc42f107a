//! `lander compare`: the model's depth at every logged time against a dive log.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use serde::Serialize;

use super::args::{DesignArgs, Format, Resolved};
use super::{CliError, EXIT_OK, print};
use crate::calibrate::compare::{self, Comparison, FixError, SteadySegment, Window};
use crate::divelog::{self, DiveLog};

/// Arguments of `compare`.
#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// Mission and the design the log was recorded with.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Dive log (CSV: `time_min` or `time_s`, then `depth_m`). Default: the mission's first
    /// `site.dive_logs` entry.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Use this window (minutes since release, e.g. 6..70) for the observed steady speed
    /// instead of detecting the steady segment.
    #[arg(long, value_name = "MIN..MIN")]
    pub window: Option<Window>,
    /// Output format (csv: one row per log fix).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Reads a text file for a command, naming it in the error.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    let shown = path.display();
    if path.is_dir() {
        return Err(CliError::Usage(format!(
            "{shown}: is a folder, not a CSV file"
        )));
    }
    let bytes =
        crate::fsutil::read_limited(path).map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        CliError::Usage(format!(
            "{shown}: not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The log to use: `--log FILE`, or the mission's first dive log. Returns the log and its name
/// as the user or the mission gave it.
pub fn load_log(log: Option<&Path>, resolved: &Resolved) -> Result<(DiveLog, String), CliError> {
    match log {
        Some(path) => {
            let shown = path.display().to_string();
            let text = read_text(path)?;
            let log = divelog::parse(&text, &shown).map_err(|e| CliError::Usage(e.to_string()))?;
            Ok((log, shown))
        }
        None => {
            let Some(first) = resolved.mission.site.dive_logs.first() else {
                return Err(CliError::Usage(format!(
                    "no --log given and {} names no site.dive_logs; give --log FILE",
                    resolved.source.display_name()
                )));
            };
            let mut only_first = resolved.mission.clone();
            only_first.site.dive_logs.truncate(1);
            let logs = crate::load::dive_logs(&only_first, &resolved.source)
                .map_err(|e| CliError::Usage(e.to_string()))?;
            let log = logs.into_iter().next().ok_or_else(|| {
                CliError::Usage(format!("{first}: the mission's dive log could not be read"))
            })?;
            Ok((log, first.clone()))
        }
    }
}

/// What `compare` prints as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    /// Mission name.
    pub mission: String,
    /// Mission file, or `<embedded default>`.
    pub mission_file: String,
    /// The log as named.
    pub log: String,
    /// Number of fixes.
    pub fixes: usize,
    /// Water depth, m.
    pub depth_m: f64,
    /// RMS of model − log at the fixes, m.
    pub rms_error_m: f64,
    /// Largest |model − log|, m.
    pub max_error_m: f64,
    /// Time of the largest error, min.
    pub max_error_at_min: f64,
    /// Observed steady speed, m/s (null if no steady segment was found).
    pub observed_steady_velocity_m_s: Option<f64>,
    /// The segment it was measured over.
    pub steady_segment: Option<SteadySegment>,
    /// Model terminal velocity, m/s (Appendix B).
    pub model_terminal_velocity_m_s: Option<f64>,
    /// Observed landing estimate, min.
    pub observed_landing_min: Option<f64>,
    /// First fix on the seabed, min.
    pub observed_landing_by_min: Option<f64>,
    /// Model landing, min.
    pub model_landing_min: Option<f64>,
    /// Drag scale whose terminal velocity matches the observed steady speed.
    pub steady_match_drag_scale: Option<f64>,
    /// The mission's drag scale.
    pub drag_scale: f64,
    /// Every fix.
    pub points: Vec<FixError>,
}

/// Builds the report of a comparison.
pub fn report(r: &Resolved, log_name: &str, c: &Comparison) -> CompareReport {
    CompareReport {
        mission: r.mission.name.clone(),
        mission_file: r.source.display_name(),
        log: log_name.to_string(),
        fixes: c.fixes.len(),
        depth_m: r.depth_m,
        rms_error_m: c.rms_error_m,
        max_error_m: c.max_error_m,
        max_error_at_min: c.max_error_at_min,
        observed_steady_velocity_m_s: c.steady.map(|s| s.velocity_m_s),
        steady_segment: c.steady,
        model_terminal_velocity_m_s: c.model_terminal_velocity_m_s,
        observed_landing_min: c.observed_landing_min,
        observed_landing_by_min: c.observed_landing_by_min,
        model_landing_min: c.model_landing_min,
        steady_match_drag_scale: c.steady_match_drag_scale,
        drag_scale: r.mission.drag.scale,
        points: c.fixes.clone(),
    }
}

use crate::format::with_unit as opt;

/// Minutes to a tenth, without a trailing `.0`.
fn tenths(min: f64) -> f64 {
    (min * 10.0).round() / 10.0
}

/// The text rendering.
pub fn text(r: &CompareReport) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!("Mission        {} ({})", r.mission, r.mission_file));
    line(format!("Log            {} ({} fixes)", r.log, r.fixes));
    line(format!("Drag scale     {:?}", r.drag_scale));
    line(format!(
        "RMS error      {:.1} m (model - log at the {} fixes)",
        r.rms_error_m, r.fixes
    ));
    line(format!(
        "Largest error  {:.1} m at {:.1} min",
        r.max_error_m, r.max_error_at_min
    ));
    match &r.steady_segment {
        Some(s) => line(format!(
            "Steady speed   {:.3} m/s observed ({}-{} min, {} fixes, {}); model terminal {}",
            s.velocity_m_s,
            tenths(s.start_min),
            tenths(s.end_min),
            s.fixes,
            if s.detected { "detected" } else { "--window" },
            opt(r.model_terminal_velocity_m_s, 3, "m/s")
        )),
        None => line(format!(
            "Steady speed   no steady segment detected (give --window MIN..MIN); model terminal {}",
            opt(r.model_terminal_velocity_m_s, 3, "m/s")
        )),
    }
    line(format!(
        "Landing        observed {}{}; model {}",
        opt(r.observed_landing_min, 1, "min"),
        r.observed_landing_by_min
            .map(|b| format!(" (on the seabed by {b:.1} min)"))
            .unwrap_or_default(),
        opt(r.model_landing_min, 1, "min")
    ));
    if let Some(k) = r.steady_match_drag_scale {
        line(format!(
            "Drag scale matching the observed steady speed: {k:.3} (`lander calibrate` fits one to every fix)"
        ));
    }
    line(String::new());
    line(format!(
        "{:>8} {:>9} {:>9} {:>9}",
        "t min", "log m", "model m", "error m"
    ));
    for p in &r.points {
        line(format!(
            "{:>8.1} {:>9.1} {:>9.1} {:>+9.1}",
            p.t_min, p.log_depth_m, p.model_depth_m, p.error_m
        ));
    }
    out
}

/// One row per fix.
pub fn csv(r: &CompareReport) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["t_min", "log_depth_m", "model_depth_m", "error_m"])?;
    for p in &r.points {
        w.write_record([
            p.t_min.to_string(),
            p.log_depth_m.to_string(),
            p.model_depth_m.to_string(),
            p.error_m.to_string(),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Runs `compare`.
pub fn run(args: &CompareArgs) -> Result<ExitCode, CliError> {
    let resolved = args.design.resolve()?;
    let (log, name) = load_log(args.log.as_deref(), &resolved)?;
    let c = compare::compare(
        &resolved.mission,
        &resolved.design,
        resolved.depth_m,
        &log,
        args.window,
    )
    .map_err(|e| CliError::Usage(e.to_string()))?;
    let r = report(&resolved, &name, &c);
    let out = match args.format {
        Format::Text => text(&r),
        Format::Json => {
            serde_json::to_string_pretty(&r).map_err(|e| CliError::Output(e.to_string()))? + "\n"
        }
        Format::Csv => csv(&r).map_err(|e| CliError::Output(e.to_string()))?,
    };
    print(&out);
    Ok(ExitCode::from(EXIT_OK))
}
