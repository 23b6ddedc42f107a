//! The `lander` binary: parse arguments and dispatch; no logic lives here.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match lander::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                e.exit();
            }
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return ExitCode::from(lander::cli::EXIT_BAD_INPUT);
            }
            lander::messages::error(lander::cli::values::one_line(&e));
            return ExitCode::from(lander::cli::EXIT_BAD_INPUT);
        }
    };
    // TERM, HUP and INT remove the temporary files of writes in progress before the process
    // ends (the planner takes them over to restore the terminal and keep unsaved edits).
    if let Err(e) = lander::signals::install() {
        lander::messages::warning(e);
    }
    match lander::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            lander::messages::error(e);
            ExitCode::from(lander::cli::EXIT_BAD_INPUT)
        }
    }
}
