//! `lander man [SUBCOMMAND] [--out FILE]`: the roff manual page generated from the clap
//! definitions, for `lander` itself or one subcommand (`lander-simulate(1)`, ...).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::CommandFactory;

use super::CliError;

/// Arguments of `lander man`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Read one with `lander man simulate | man -l -`, or install them:\n  \
    lander man --out ~/.local/share/man/man1/lander.1\n  \
    lander man simulate --out ~/.local/share/man/man1/lander-simulate.1"
)]
pub struct ManArgs {
    /// The subcommand whose page to print (default: the page of `lander` itself).
    pub subcommand: Option<String>,
    /// Write the page to FILE (atomically) instead of standard output; `-` is standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
}

/// The names of the subcommands that have a page.
pub fn subcommands() -> Vec<String> {
    super::Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect()
}

/// The roff page of `lander` (`None`) or of one subcommand; an unknown name is a usage error
/// that lists the known ones.
pub fn page(subcommand: Option<&str>) -> Result<String, CliError> {
    let mut cmd = super::Cli::command();
    // Building sets each subcommand's display name (`lander-simulate`), used as the page title.
    cmd.build();
    let cmd = match subcommand {
        None => cmd,
        Some(name) => cmd
            .find_subcommand(name)
            .map(|c| c.clone().version(super::version_text()))
            .ok_or_else(|| {
                CliError::Usage(format!(
                    "man: no subcommand `{}`; pages exist for: {}",
                    shorten(name),
                    subcommands().join(", ")
                ))
            })?,
    };
    let mut out = Vec::new();
    clap_mangen::Man::new(cmd)
        .render(&mut out)
        .map_err(|e| CliError::Output(format!("man: cannot render the page: {e}")))?;
    Ok(String::from_utf8_lossy(&out).into_owned())
}

/// At most 40 characters of user input, control characters escaped, for an error message.
fn shorten(s: &str) -> String {
    let escaped: String = s.chars().flat_map(char::escape_debug).collect();
    if escaped.chars().count() > 40 {
        escaped.chars().take(40).collect::<String>() + "…"
    } else {
        escaped
    }
}

/// Prints or writes the page.
pub fn run(args: &ManArgs) -> Result<ExitCode, CliError> {
    let text = page(args.subcommand.as_deref())?;
    match &args.out {
        Some(path) => {
            super::output::write_out("--out", path, text.as_bytes(), args.force)?;
        }
        None => super::print(&text),
    }
    Ok(ExitCode::from(super::EXIT_OK))
}
