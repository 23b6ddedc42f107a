//! The command line: one file per subcommand, each a thin shell over the core.

pub mod args;
pub mod buildable;
pub mod calibrate;
pub mod check;
pub mod compare;
pub mod completions;
pub mod cruise;
pub mod ctd;
pub mod fit;
pub mod live;
pub mod locate;
pub mod man;
pub mod migrate;
pub mod optimize;
pub mod output;
pub mod report;
pub mod simulate;
pub mod sweep;
pub mod tui;
pub mod values;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::mission::MissionError;

/// Exit code for success.
pub const EXIT_OK: u8 = 0;
/// Exit code when a constraint check fails (`check`).
pub const EXIT_CHECK_FAILED: u8 = 1;
/// Exit code for bad input (mission file, arguments, output path).
pub const EXIT_BAD_INPUT: u8 = 2;

/// Why a command could not run. Every variant is bad input (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The mission file is unusable.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// A command-line value is out of range.
    #[error("{0}")]
    Usage(String),
    /// An output file could not be written.
    #[error("{0}")]
    Output(String),
}

/// Plan the free-fall descent of a deep-sea benthic lander.
///
/// Without a subcommand, opens the planner (`tui`) on the embedded default mission; when
/// standard output is not a terminal, prints what `simulate` prints instead.
#[derive(Debug, Parser)]
#[command(name = "lander", version = version_text(), about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The planner's display options, also taken before a subcommand (`lander --no-color`).
    #[command(flatten)]
    pub display: tui::DisplayArgs,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    // Listed as a dive goes: plan it, at sea, after the dive, the deck, tooling.
    /// Open the deck-side planner, a terminal UI: edit the design, see the descent and the
    /// checks, pick from the Pareto set, save.
    Tui(tui::TuiArgs),
    /// Assess a design and simulate its descent from rest to the seabed.
    Simulate(simulate::SimulateArgs),
    /// Print the constraint checks; exit 0 if all pass, 1 if any fails, 2 on bad input.
    Check(check::CheckArgs),
    /// Map descent time and subsidence over two design variables (paper Figures 5 and 6).
    Sweep(sweep::SweepArgs),
    /// Compute the Pareto set of descent time against subsidence (NSGA-II) and measure it
    /// against the exact front; exit 1 if no design is feasible, 2 on bad input.
    Optimize(optimize::OptimizeArgs),
    /// Write the pre-dive sheet: predictions with uncertainty, checks, ascent, drift, the
    /// descent plot and the deck crew's checklist (HTML or Markdown).
    Report(report::ReportArgs),
    /// Read a CTD cast (Sea-Bird .cnv): what was kept, and temperature, salinity and density
    /// at standard depths; optionally write a mission that uses it.
    Ctd(ctd::CtdArgs),
    /// Follow the lander on the ship's USBL feed and re-predict its landing (live view, or
    /// JSON Lines / text per fix).
    Live(live::LiveArgs),
    /// Turn a recorded USBL feed into a dive log (time_s,depth_m) with the live parser and filter.
    ImportTrack(live::ImportTrackArgs),
    /// Find the lander on the seabed from a relocation survey's ranges (SIO, WHOI or the deck
    /// box's RNG: recordings): position, depth, sound speed, 95 % bounds, drift; or plan the
    /// survey to steam (--plan, GPX for the chart plotter).
    Locate(locate::LocateArgs),
    /// Compare the model's descent with a dive log: RMS and largest error, steady speed, landing.
    Compare(compare::CompareArgs),
    /// Fit the model to dive logs and write a calibrated mission: the drag scale, the weight
    /// trim, both (from dives at two or more net weights) or the drag scale and the added mass.
    Calibrate(calibrate::CalibrateArgs),
    /// Fit drag = quadratic·v|v| + linear·v to a velocity_m_s,force_n table (Eq. 6/7 form).
    FitDrag(fit::FitDragArgs),
    /// Fit the plate factor c0 + c1·A + c2·A² to a plate_area_m2,drag_factor table (Eq. 9).
    FitPlate(fit::FitArgs),
    /// Fit the added mass F_diff = M_A·a to an acceleration_m_s2,force_difference_n table (Table 3).
    FitAddedMass(fit::FitArgs),
    /// Plan a cruise of stations with what is on deck: a buildable design, its loading list,
    /// times, drift, checks and failure probabilities per station; the inventory used.
    Cruise(cruise::CruiseArgs),
    /// Rewrite a schema-1 mission as schema 2 (a buoyancy budget), keeping its comments.
    Migrate(migrate::MigrateArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(completions::CompletionsArgs),
    /// Print or write the manual page (roff) of lander or of one subcommand.
    Man(man::ManArgs),
}

/// What `lander --version` prints after the name: the version and the model fingerprint of
/// the embedded default mission (so a sheet or a Pareto file can be matched to a binary).
pub fn version_text() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        let mission = crate::mission::load::embedded();
        format!(
            "{} (embedded mission: {}, model fingerprint {})",
            env!("CARGO_PKG_VERSION"),
            mission.name,
            mission.model_fingerprint()
        )
    })
}

/// Runs the parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Tui(a)) => tui::run(&cli.display.apply(a)),
        Some(Command::Compare(a)) => compare::run(&a),
        Some(Command::Calibrate(a)) => calibrate::run(&a),
        Some(Command::FitDrag(a)) => fit::run_drag(&a),
        Some(Command::FitPlate(a)) => fit::run_plate(&a),
        Some(Command::FitAddedMass(a)) => fit::run_added_mass(&a),
        Some(Command::Optimize(a)) => optimize::run(&a),
        Some(Command::Report(a)) => report::run(&a),
        Some(Command::Completions(a)) => completions::run(&a),
        Some(Command::Man(a)) => man::run(&a),
        Some(Command::Ctd(a)) => ctd::run(&a),
        Some(Command::Cruise(a)) => cruise::run(&a),
        Some(Command::Migrate(a)) => migrate::run(&a),
        Some(Command::Live(a)) => live::run(&a),
        Some(Command::ImportTrack(a)) => live::run_import(&a),
        Some(Command::Locate(a)) => locate::run(&a),
        None => tui::run_default(&cli.display),
    }
}

/// Writes `text` to standard output, treating a closed pipe (`| head`) as success.
pub fn print(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
