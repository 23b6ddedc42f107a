//! The `lander` binary: parse arguments and dispatch; no logic lives here.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = lander::cli::Cli::parse();
    match lander::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("lander: error: {e}");
            ExitCode::from(lander::cli::EXIT_BAD_INPUT)
        }
    }
}
