//! `lander report`: the pre-dive sheet for the deck crew, as one printable HTML (or Markdown)
//! file.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use super::args::DesignArgs;
use super::{CliError, EXIT_OK, print};
use crate::montecarlo;
use crate::report::{self, SheetFormat};

/// Format of the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum PageFormat {
    /// A self-contained, printable HTML page.
    #[default]
    Html,
    /// Markdown with the plot as inline SVG.
    Md,
}

/// Arguments of `report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    /// Mission and design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Write the sheet to this file (written whole or not at all). Omitted or `-`: standard
    /// output.
    #[arg(long, value_name = "FILE.html")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,

    /// Page format.
    #[arg(long, value_enum, default_value_t = PageFormat::Html)]
    pub format: PageFormat,
    /// Hours on the seabed before release (0-1000). Default: the mission's plan, if any.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub release_after: Option<f64>,
    /// Monte Carlo samples for the uncertainty columns (0-1000000; about 210 bytes of memory a
    /// sample, so at most about 210 MB; 10000 take about 25 ms). Default: 10000. `0` turns it
    /// off and leaves the columns out.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = super::values::samples_or_none)]
    pub monte_carlo: Option<usize>,
    /// Seed of the Monte Carlo.
    #[arg(long, value_name = "S", default_value_t = 1, allow_negative_numbers = true, value_parser = super::values::seed)]
    pub seed: u64,
    /// The planned drop point, LAT,LON in decimal degrees (north and east positive, e.g.
    /// 16.96,134.84): the sheet then gives the drop, landing and surfacing points in degrees
    /// and minutes.
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    pub drop: Option<String>,
}

/// Default number of Monte Carlo samples on the sheet.
const DEFAULT_SAMPLES: usize = 10_000;

/// Runs `report`.
pub fn run(args: &ReportArgs) -> Result<ExitCode, CliError> {
    if let Some(h) = args.release_after {
        crate::mission::dive::release_after("--release-after", h)
            .map_err(|e| CliError::Usage(e.to_string()))?;
    }
    let drop = args
        .drop
        .as_deref()
        .map(crate::geo::parse_lat_lon)
        .transpose()
        .map_err(|e| CliError::Usage(format!("--drop: {e}")))?;
    // Refuse an impossible output path before any work.
    if let Some(path) = &args.out {
        super::output::check_out("--out", path, args.force)?;
    }
    let r = args.design.resolve()?;
    let samples = args.monte_carlo.unwrap_or(DEFAULT_SAMPLES);
    let options = (samples > 0).then_some(montecarlo::Options {
        samples,
        seed: args.seed,
        threads: 0,
    });
    let sheet = report::prepare(
        &crate::physics::Model::new(&r.mission),
        &r.source.display_name(),
        &r.design,
        r.depth_m,
        args.release_after,
        options.as_ref(),
    )
    .map_err(|e| CliError::Usage(format!("--monte-carlo: {e}")))?;
    sheet.assessment.sane().map_err(CliError::Usage)?;
    let logs = super::calibrate::mission_logs(&r);
    let miss = crate::calibrate::miss::check(&r.mission, &logs);
    let sheet = sheet
        .with_logs(&r.mission, &logs, miss.as_ref())
        .with_drop(drop);
    let format = match args.format {
        PageFormat::Html => SheetFormat::Html,
        PageFormat::Md => SheetFormat::Markdown,
    };
    let page = report::render(&sheet, format);
    match &args.out {
        Some(path) => {
            super::output::write_out("--out", path, page.as_bytes(), args.force)?;
        }
        None => print(&page),
    }
    Ok(ExitCode::from(EXIT_OK))
}
