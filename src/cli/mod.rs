//! The command line: one file per subcommand, each a thin shell over the core.

pub mod args;
pub mod check;
pub mod optimize;
pub mod output;
pub mod simulate;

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
/// Without a subcommand, assesses the embedded default mission's design.
#[derive(Debug, Parser)]
#[command(name = "lander", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Assess a design and simulate its descent from rest to the seabed.
    Simulate(simulate::SimulateArgs),
    /// Print the constraint checks; exit 0 if all pass, 1 if any fails, 2 on bad input.
    Check(check::CheckArgs),
    /// Compute the Pareto set of descent time against subsidence (NSGA-II) and measure it
    /// against the exact front; exit 1 if no design is feasible, 2 on bad input.
    Optimize(optimize::OptimizeArgs),
}

/// Runs the parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Optimize(a)) => optimize::run(&a),
        None => simulate::run(&simulate::SimulateArgs::default_mission()),
    }
}

/// Writes `text` to standard output, treating a closed pipe (`| head`) as success.
pub fn print(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
