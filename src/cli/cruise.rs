//! `lander cruise`: plan a list of stations with what is on deck.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::args::Format;
use super::{CliError, EXIT_OK};
use crate::deck::{self, cruise, render, stations};
use crate::mission;
use crate::physics::Model;
use crate::report::{self, SheetFormat};

/// Arguments of `cruise`.
#[derive(Debug, Clone, Args)]
pub struct CruiseArgs {
    /// Station list: CSV `name,latitude,longitude,depth_m[,bottom_time_h,target_descent_time_h]`
    /// or seaplan's `Name;Lat;Lon;Type;Comment;Depth`.
    #[arg(value_name = "STATIONS.csv")]
    pub stations: PathBuf,
    /// Mission file with a buoyancy budget and an inventory (schema 2). Omitted: the shipped
    /// missions/western-pacific-2021-deck.toml.
    #[arg(value_name = "MISSION")]
    pub mission: Option<PathBuf>,
    /// Output format of the table.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Also write one printable HTML: a summary page with the timeline, then each station's
    /// pre-dive sheet (written whole or not at all).
    #[arg(long, value_name = "cruise.html")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
    /// Monte Carlo samples per station (0-10000000; 0: none).
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub monte_carlo: usize,
    /// Seed of the Monte Carlo.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
}

fn read_text(path: &std::path::Path) -> Result<String, CliError> {
    let name = path.display();
    if path.is_dir() {
        return Err(CliError::Usage(format!(
            "{name}: is a folder, not a station list"
        )));
    }
    crate::fsutil::read_text(path).map_err(CliError::Usage)
}

/// Runs `cruise`.
pub fn run(args: &CruiseArgs) -> Result<ExitCode, CliError> {
    if args.monte_carlo > crate::montecarlo::MAX_SAMPLES {
        return Err(CliError::Usage(format!(
            "--monte-carlo = {}: must be a whole number from 0 to {}",
            args.monte_carlo,
            crate::montecarlo::MAX_SAMPLES
        )));
    }
    if let Some(out) = &args.out {
        super::output::check_out("--out", out, args.force)?;
    }
    let file = args.stations.display().to_string();
    let list = stations::parse(&read_text(&args.stations)?, &file)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let (m, mission_file) = match &args.mission {
        Some(p) => {
            let (m, src) = crate::load::mission(Some(p))?;
            (m, src.display_name())
        }
        None => (
            crate::load::parse(deck::EMBEDDED_DECK, deck::EMBEDDED_DECK_NAME)?,
            deck::EMBEDDED_DECK_NAME.to_string(),
        ),
    };
    let options = cruise::Options {
        samples: args.monte_carlo,
        seed: args.seed,
        threads: 0,
    };
    let plan = cruise::plan_cruise(&m, &list, &options).map_err(|e| match e {
        cruise::CruiseError::Mission(why) => CliError::Usage(format!("{mission_file}: {why}")),
        station @ cruise::CruiseError::Station { .. } => {
            CliError::Usage(format!("{file}:{station}"))
        }
    })?;
    let inventory = m.inventory.clone().unwrap_or(deck::inventory::Inventory {
        spheres: 0,
        weights: Vec::new(),
        plates: Vec::new(),
        weights_recovered: false,
    });
    let text = match args.format {
        Format::Text => render::text(&plan, &inventory),
        Format::Json => {
            serde_json::to_string_pretty(&plan).map_err(|e| CliError::Output(e.to_string()))? + "\n"
        }
        Format::Csv => render::csv(&plan).map_err(|e| CliError::Output(e.to_string()))?,
    };
    let mut to_stderr = false;
    if let Some(out) = &args.out {
        let mut sheets = Vec::new();
        for s in &plan.stations {
            let Some(design) = s.design else { continue };
            let mut station_mission = m.clone();
            station_mission.site.name = format!(
                "{} ({:.4}°N {:.4}°E)",
                s.name, s.latitude_deg, s.longitude_deg
            );
            station_mission.site.depth_m = s.depth_m;
            let model = Model::new(&station_mission);
            let mc = (args.monte_carlo > 0).then_some(crate::montecarlo::Options {
                samples: args.monte_carlo,
                seed: args.seed,
                threads: 0,
            });
            let sheet = report::prepare(
                &model,
                &mission_file,
                &design,
                s.depth_m,
                s.bottom_time_h,
                mc.as_ref(),
            )
            .map_err(|e| CliError::Usage(e.to_string()))?;
            sheets.push(report::render(&sheet, SheetFormat::Html));
        }
        to_stderr = super::output::write_out(
            "--out",
            out,
            render::html(&plan, &sheets).as_bytes(),
            args.force,
        )?;
    }
    super::output::summary(&text, to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}

/// Reads and plans a station list for the planner (no Monte Carlo): bad input as for `cruise`.
pub fn plan_for_tui(
    path: &std::path::Path,
    m: &mission::Mission,
) -> Result<cruise::Cruise, CliError> {
    let file = path.display().to_string();
    let list =
        stations::parse(&read_text(path)?, &file).map_err(|e| CliError::Usage(e.to_string()))?;
    let options = cruise::Options {
        samples: 0,
        seed: 1,
        threads: 0,
    };
    cruise::plan_cruise(m, &list, &options).map_err(|e| match e {
        cruise::CruiseError::Mission(why) => CliError::Usage(format!("--stations: {why}")),
        station @ cruise::CruiseError::Station { .. } => {
            CliError::Usage(format!("{file}:{station}"))
        }
    })
}
