//! `lander simulate`: assess a design and simulate its descent.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::args::{DesignArgs, Format};
use super::{CliError, EXIT_OK, output};
use crate::montecarlo;
use crate::physics::Descent;

/// Arguments of `simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Mission and design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write the descent series to this CSV file (t_s,depth_m,velocity_m_s); `-` writes it to
    /// standard output (the summary then goes to standard error).
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,

    /// Seconds between trace samples (the touchdown is always the last row). At least
    /// `simulation.max_time_h`·3600 / 1000000 s (0.1728 s for the default mission's 48 h), so a
    /// trace holds at most a million rows: 24 MB in memory.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub trace_interval: f64,
    /// Use the fixed-step RK4 reference integrator at the mission's step (0.02 s, the paper's
    /// Simulink ode4) instead of the adaptive one. Slower; same answer to 1e-6.
    #[arg(long)]
    pub reference: bool,
    /// Hours on the seabed before the weight stack is released (0-1000). Default: the mission's
    /// `ascent.release_after_h`, if any. Gives the surfacing time after the drop.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub release_after: Option<f64>,
    /// Run a Monte Carlo of N samples (1-1000000; about 210 bytes of memory a sample, so at
    /// most about 210 MB) over the mission's `[uncertainty]` table:
    /// percentiles of descent time, landing velocity, subsidence and ascent time, and the
    /// probability that each check fails.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = super::values::samples)]
    pub monte_carlo: Option<usize>,
    /// Seed of the Monte Carlo (same seed, same result on any machine and thread count).
    #[arg(long, value_name = "S", default_value_t = 1, allow_negative_numbers = true, value_parser = super::values::seed)]
    pub seed: u64,
}

impl SimulateArgs {
    /// `simulate` on the embedded default mission with default options.
    pub fn default_mission() -> Self {
        SimulateArgs {
            design: DesignArgs {
                mission: None,
                depth: None,
                spheres: None,
                ballast: None,
                plate: None,
            },
            format: Format::Text,
            trace: None,
            trace_interval: 1.0,
            reference: false,
            release_after: None,
            monte_carlo: None,
            seed: 1,
            force: false,
        }
    }
}

/// The descent series as CSV (`t_s,depth_m,velocity_m_s`).
pub fn trace_csv(descent: &Descent) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["t_s", "depth_m", "velocity_m_s"])?;
    for s in &descent.samples {
        w.write_record([
            s.t_s.to_string(),
            s.depth_m.to_string(),
            s.velocity_m_s.to_string(),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs) -> Result<ExitCode, CliError> {
    if !(args.trace_interval.is_finite() && args.trace_interval > 0.0) {
        return Err(CliError::Usage(format!(
            "--trace-interval = {}: must be a finite number of seconds > 0",
            args.trace_interval
        )));
    }
    if let Some(h) = args.release_after {
        crate::mission::dive::release_after("--release-after", h)
            .map_err(|e| CliError::Usage(e.to_string()))?;
    }
    if let Some(path) = &args.trace {
        output::check_out("--trace", path, args.force)?;
    }
    let resolved = args.design.resolve()?;
    let max_time_s = resolved.mission.simulation.max_time_h * 3600.0;
    let shortest_s = max_time_s / crate::physics::descent::MAX_SAMPLES as f64;
    if args.trace_interval < shortest_s {
        return Err(CliError::Usage(format!(
            "--trace-interval = {}: must be at least {} s with this mission's \
             simulation.max_time_h = {} h (a trace holds at most {} samples)",
            crate::mission::validate::fmt_value(args.trace_interval),
            crate::mission::validate::fmt_value(shortest_s),
            crate::mission::validate::fmt_value(resolved.mission.simulation.max_time_h),
            crate::physics::descent::MAX_SAMPLES
        )));
    }
    // The log-miss line is the first of the warnings (all on standard error, and in JSON).
    let miss = super::calibrate::log_miss(&resolved);
    let (mut report, descent) = output::build_with(
        &resolved,
        args.reference,
        args.trace_interval,
        args.release_after,
    )?;
    if let Some(samples) = args.monte_carlo {
        let options = montecarlo::Options {
            samples,
            seed: args.seed,
            threads: 0,
        };
        let model = crate::physics::Model::new(&resolved.mission);
        let meter = output::Progress::new("Monte Carlo samples");
        let mc = montecarlo::run_with_progress(
            &model,
            &resolved.design,
            &model.grid(resolved.depth_m),
            &options,
            &|done, total| meter.tick(done, total),
        )
        .map_err(|e| CliError::Usage(format!("--monte-carlo: {e}")))?;
        meter.finish();
        if resolved.mission.uncertainty.is_zero() {
            report.warnings.push(
                "Monte Carlo: the mission declares no [uncertainty]; every sample is the \
                 nominal design"
                    .to_string(),
            );
        }
        report.monte_carlo = Some(mc);
    }
    // The verdict takes the Monte Carlo asked for, else runs its own.
    let deck_ready = report
        .deck
        .as_ref()
        .is_none_or(crate::deck::DesignDeck::feasible);
    let verdict = output::verdict_of(&resolved, deck_ready, report.monte_carlo.as_ref());
    output::with_probabilities(&mut report.checks, &verdict);
    if let Some(m) = &miss {
        report.calibrated = output::calibrated_column(&resolved, m, &verdict, deck_ready);
    }
    report.verdict = Some(output::VerdictKeys::from(&verdict));
    let mut to_stderr = false;
    if let Some(path) = &args.trace {
        let csv = trace_csv(&descent).map_err(|e| CliError::Output(e.to_string()))?;
        to_stderr = output::write_out("--trace", path, csv.as_bytes(), args.force)?;
    }
    report.warnings.splice(0..0, miss.iter().map(|m| m.line()));
    let text = match args.format {
        Format::Text => output::text(&report),
        Format::Json => {
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
                + "\n"
        }
        Format::Csv => output::csv(&report).map_err(|e| CliError::Output(e.to_string()))?,
    };
    output::summary(&text, to_stderr);
    crate::messages::warnings(&report.warnings);
    Ok(ExitCode::from(EXIT_OK))
}
