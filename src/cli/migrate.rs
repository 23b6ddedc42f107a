//! `lander migrate`: rewrite a schema-1 mission as schema 2 (a buoyancy budget), keeping its
//! comments.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{CliError, EXIT_OK, print};

/// Arguments of `migrate`.
#[derive(Debug, Clone, Args)]
pub struct MigrateArgs {
    /// The schema-1 mission file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write the schema-2 file here (whole or not at all). Omitted: standard output.
    #[arg(long, value_name = "OUT")]
    pub write: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
}

/// Runs `migrate`: the file must load; the migrated text must load too before it is written.
pub fn run(args: &MigrateArgs) -> Result<ExitCode, CliError> {
    let (_, source) = crate::load::mission(Some(&args.file))?;
    let name = source.display_name();
    let text = crate::deck::migrate::migrate(&source.text, &name)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    crate::load::parse(&text, &format!("{name} (migrated)"))?;
    match &args.write {
        Some(out) => {
            let text = super::output::mission_for(&text, &source, out);
            super::output::write_out("--write", out, text.as_bytes(), args.force)?;
        }
        None => print(&text),
    }
    Ok(ExitCode::from(EXIT_OK))
}
