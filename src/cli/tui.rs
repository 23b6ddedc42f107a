//! `lander tui [MISSION]` (and `lander` with no subcommand): open the planner's terminal UI.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use ratatui::symbols::Marker;

use super::{CliError, EXIT_OK};
use crate::tui::{App, Options};

/// Chart marker, for fonts without Braille.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum MarkerArg {
    /// Braille dots (2×4 per cell, the finest).
    #[default]
    Braille,
    /// One dot per cell.
    Dot,
    /// One full block per cell.
    Block,
    /// Half blocks (1×2 per cell).
    Halfblock,
}

impl From<MarkerArg> for Marker {
    fn from(m: MarkerArg) -> Self {
        match m {
            MarkerArg::Braille => Marker::Braille,
            MarkerArg::Dot => Marker::Dot,
            MarkerArg::Block => Marker::Block,
            MarkerArg::Halfblock => Marker::HalfBlock,
        }
    }
}

/// Arguments of `tui`.
#[derive(Debug, Clone, Args, Default)]
pub struct TuiArgs {
    /// Mission file (TOML). Omitted: the embedded default (the paper's lander at the 2021
    /// western-Pacific sea-trial site).
    #[arg(value_name = "MISSION")]
    pub mission: Option<PathBuf>,
    /// No colours at all (also when the NO_COLOR environment variable is set and not empty).
    #[arg(long)]
    pub no_color: bool,
    /// Marker for the charts.
    #[arg(long, value_enum, default_value_t = MarkerArg::Braille)]
    pub marker: MarkerArg,
    /// A cruise's station list (as for `lander cruise`): `o` opens it, Enter loads a station's
    /// depth and the design planned for it (the mission needs a budget and an inventory).
    #[arg(long, value_name = "STATIONS.csv")]
    pub stations: Option<PathBuf>,
}

/// The planner's display options given before any subcommand: `lander --marker dot` and
/// `lander --no-color` work as `lander tui --marker dot` does.
#[derive(Debug, Clone, Copy, Args, Default)]
pub struct DisplayArgs {
    /// No colours in the planner (also when the NO_COLOR environment variable is set and not
    /// empty).
    #[arg(long = "no-color")]
    pub no_color: bool,
    /// Marker for the planner's charts.
    #[arg(long, value_enum)]
    pub marker: Option<MarkerArg>,
}

impl DisplayArgs {
    /// `tui`'s arguments with these applied: `--no-color` given either place counts, and a
    /// marker given after `tui` wins over one given before.
    pub fn apply(&self, mut args: TuiArgs) -> TuiArgs {
        args.no_color |= self.no_color;
        if args.marker == MarkerArg::default()
            && let Some(m) = self.marker
        {
            args.marker = m;
        }
        args
    }
}

/// Whether colours are allowed: not with `--no-color`, nor with a non-empty `NO_COLOR`
/// (<https://no-color.org>).
pub fn colors_allowed(no_color_flag: bool, no_color_env: Option<&std::ffi::OsStr>) -> bool {
    !no_color_flag && no_color_env.is_none_or(|v| v.is_empty())
}

/// Loads the mission and its dive logs into a planner (no terminal involved).
pub fn build_app(args: &TuiArgs) -> Result<App, CliError> {
    let (mission, source) = crate::load::mission(args.mission.as_deref())?;
    let logs = crate::load::dive_logs(&mission, &source).map_err(|e| e.to_string());
    let options = Options {
        marker: args.marker.into(),
        color: colors_allowed(args.no_color, std::env::var_os("NO_COLOR").as_deref()),
    };
    let mut app = App::new(mission, source, logs, options);
    // The shipped set when it belongs to this mission, otherwise computed now (about 5 ms).
    app.recompute_pareto();
    if app.pareto.is_some() {
        app.message = None;
    }
    if let Some(path) = &args.stations {
        let plan = super::cruise::plan_for_tui(path, &app.mission)?;
        app.set_stations(&plan);
    }
    // Temporary files of interrupted writes by lander processes that are gone, where `s`
    // and `e` write.
    let folder = match app.source.path.as_deref().and_then(std::path::Path::parent) {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    crate::fsutil::remove_stale_temps(&folder);
    // The unsaved design a signal left behind, if any: offered before anything else.
    app.offer_recovery();
    Ok(app)
}

/// Runs `tui`: loads the mission (bad input is reported first), then needs a terminal on
/// standard output.
pub fn run(args: &TuiArgs) -> Result<ExitCode, CliError> {
    let mut app = build_app(args)?;
    if !std::io::stdout().is_terminal() {
        return Err(CliError::Usage(
            "standard output is not a terminal: `lander tui` needs one; use `lander simulate` for text output"
                .to_string(),
        ));
    }
    let exit = crate::tui::run_terminal(&mut app).map_err(|e| CliError::Output(e.to_string()))?;
    // The terminal is restored; standard error may be gone with it (SIGHUP): never panic.
    let say = |text: String| {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "lander: {text}");
    };
    let why = match (exit.signal, &exit.error) {
        (Some(sig), _) => format!("ended by {}", crate::signals::name(sig)),
        // The error itself is printed by the caller.
        (None, Some(_)) => "the terminal failed".to_string(),
        (None, None) => "ended".to_string(),
    };
    match &exit.recovery {
        Some(Ok(path)) => say(format!(
            "{why}; the unsaved design is kept in {} and offered when the mission is opened again",
            path.display()
        )),
        Some(Err(e)) => say(format!("{why}; the unsaved design could not be kept: {e}")),
        None if exit.signal.is_some() => say(why),
        None => {}
    }
    if let Some(sig) = exit.signal {
        crate::signals::finish(sig);
    }
    if let Some(e) = exit.error {
        return Err(CliError::Output(e.to_string()));
    }
    Ok(ExitCode::from(EXIT_OK))
}

/// `lander` with no subcommand: the planner on the embedded default in a terminal; otherwise
/// (scripts, pipes) what `lander simulate` prints, and a one-line hint on standard error.
pub fn run_default(display: &DisplayArgs) -> Result<ExitCode, CliError> {
    if std::io::stdout().is_terminal() {
        return run(&display.apply(TuiArgs::default()));
    }
    let code = super::simulate::run(&super::simulate::SimulateArgs::default_mission())?;
    crate::messages::hint(
        "run `lander` in a terminal for the interactive planner; `lander --help` lists the commands",
    );
    Ok(code)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_color_rules() {
        assert!(colors_allowed(false, None));
        assert!(colors_allowed(false, Some(std::ffi::OsStr::new(""))));
        assert!(!colors_allowed(false, Some(std::ffi::OsStr::new("1"))));
        assert!(!colors_allowed(true, None));
    }
}
