//! `lander cruise`: plan a list of stations with what is on deck, with the ship's time between
//! them, what to bring when the deck cannot load them all, and what the dives so far teach.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{CliError, EXIT_CHECK_FAILED, EXIT_OK};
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
    /// Output format: the table (text, json, csv), or the route for a chart plotter (gpx: GPX
    /// 1.1 with the drop points as a route and the stations and surfacing points as waypoints)
    /// or for Google Earth (kml).
    #[arg(long, value_enum, default_value_t = CruiseFormat::Text)]
    pub format: CruiseFormat,
    /// Also write one printable HTML: a summary page with the timeline, then each station's
    /// pre-dive sheet. With --format gpx or kml: write the GPX or KML there instead, and the
    /// text table to standard output. Written whole or not at all.
    #[arg(long, value_name = "cruise.html")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
    /// Monte Carlo samples per station (0-1000000; 0: none).
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub monte_carlo: usize,
    /// Seed of the Monte Carlo.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Start of the ship's clock at the first station, UTC `YYYY-MM-DDTHH:MM` (years
    /// 1970-2200); the drops are then also given as UTC times.
    #[arg(long, value_name = "TIME")]
    pub start: Option<String>,
    /// The order to dive the stations in: as in the list, or the one that steams the least
    /// (exact up to 12 stations, at most 1000).
    #[arg(long, value_enum, default_value_t = OrderArg::File)]
    pub order: OrderArg,
    /// The ship's position (or port) at the start, `LAT,LON` in decimal degrees (north and
    /// east positive): the ship steams from there to the first station, and `--order
    /// shortest` starts there.
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    pub from: Option<String>,
    /// Folder of dive logs named after their station (`ST00.csv`, the CSV `lander live
    /// --record` writes, with its `# dive:` line): the stations dived so far are calibrated on
    /// and the rest planned with what they teach.
    #[arg(long, value_name = "DIR")]
    pub dives: Option<PathBuf>,
}

/// The values of `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CruiseFormat {
    /// A readable summary for a person.
    Text,
    /// One JSON document.
    Json,
    /// CSV with a header row, one station a row.
    Csv,
    /// GPX 1.1 for a chart plotter: the drop points as a route, stations and surfacing points
    /// as waypoints.
    Gpx,
    /// KML for Google Earth: placemarks of the stations, drop and surfacing points, the route
    /// as a line.
    Kml,
}

/// The values of `--order`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OrderArg {
    /// As in the station list.
    File,
    /// The order that steams the least, from the best first station or from `--from`.
    Shortest,
}

/// Most dive logs read from `--dives` (one per station at most).
const MAX_DIVE_LOGS: usize = stations::MAX_STATIONS;

/// The dive log of each station found in `dir` (`<station name>.csv`), by station index.
fn read_dives(
    dir: &std::path::Path,
    list: &[stations::Station],
) -> Result<Vec<Option<crate::divelog::DiveLog>>, CliError> {
    let shown = dir.display();
    if !dir.is_dir() {
        return Err(CliError::Usage(format!(
            "--dives {shown}: not a folder (give the folder holding the dive logs, named after their station, e.g. ST00.csv)"
        )));
    }
    let mut out = Vec::with_capacity(list.len().min(MAX_DIVE_LOGS));
    for s in list.iter().take(MAX_DIVE_LOGS) {
        let path = dir.join(format!("{}.csv", s.name));
        if !path.is_file() {
            out.push(None);
            continue;
        }
        let name = path.display().to_string();
        let bytes = crate::fsutil::read_limited(&path)
            .map_err(|e| CliError::Usage(format!("{name}: {e}")))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| CliError::Usage(format!("{name}: not UTF-8 text")))?;
        let log =
            crate::divelog::parse(&text, &name).map_err(|e| CliError::Usage(e.to_string()))?;
        out.push(Some(log));
    }
    Ok(out)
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
    let start_unix_s = match &args.start {
        Some(text) => Some(cruise::parse_utc(text).ok_or_else(|| {
            CliError::Usage(format!(
                "--start = '{}': expected a UTC time YYYY-MM-DDTHH:MM (years 1970-2200)",
                crate::input::echo(text)
            ))
        })?),
        None => None,
    };
    let dives = match &args.dives {
        Some(dir) => read_dives(dir, &list)?,
        None => Vec::new(),
    };
    let options = cruise::Options {
        samples: args.monte_carlo,
        seed: args.seed,
        threads: 0,
        start_unix_s,
    };
    let plan = plan_routed(args, &m, &list, &dives, &options, (&file, &mission_file))?;
    let inventory = m.inventory.clone().unwrap_or(deck::inventory::Inventory {
        spheres: 0,
        weights: Vec::new(),
        plates: Vec::new(),
        weights_recovered: false,
    });
    let output = |e: &dyn std::fmt::Display| CliError::Output(e.to_string());
    let chart = match args.format {
        CruiseFormat::Gpx => Some(render::gpx(&plan).map_err(|e| output(&e))?),
        CruiseFormat::Kml => Some(render::kml(&plan).map_err(|e| output(&e))?),
        _ => None,
    };
    let text = match args.format {
        CruiseFormat::Json => cruise::json::to_json(&plan).map_err(|e| output(&e))?,
        CruiseFormat::Csv => render::csv(&plan).map_err(|e| output(&e))?,
        CruiseFormat::Gpx | CruiseFormat::Kml if args.out.is_none() => {
            chart.clone().unwrap_or_default()
        }
        _ => render::text(&plan, &inventory),
    };
    let to_stderr = match (&args.out, chart) {
        (Some(out), Some(doc)) => {
            super::output::write_out("--out", out, doc.as_bytes(), args.force)?
        }
        (Some(out), None) => write_html(args, out, &m, &mission_file, &plan)?,
        (None, _) => false,
    };
    super::output::summary(&text, to_stderr);
    // Like `check`: 1 when a station has no design or its design fails a check.
    Ok(ExitCode::from(if plan.all_planned {
        EXIT_OK
    } else {
        EXIT_CHECK_FAILED
    }))
}

/// Plans the cruise in the order `--order` and from `--from` asks (`names`: the station
/// list's and the mission's names for the errors).
fn plan_routed(
    args: &CruiseArgs,
    m: &mission::Mission,
    list: &[stations::Station],
    dives: &[Option<crate::divelog::DiveLog>],
    options: &cruise::Options,
    (file, mission_file): (&str, &str),
) -> Result<cruise::Cruise, CliError> {
    let route = cruise::Route {
        order: match args.order {
            OrderArg::File => cruise::Order::File,
            OrderArg::Shortest => cruise::Order::Shortest,
        },
        from: match &args.from {
            Some(text) => Some(crate::geo::parse_lat_lon(text).map_err(|e| {
                CliError::Usage(format!("--from = '{}': {e}", crate::input::echo(text)))
            })?),
            None => None,
        },
    };
    cruise::plan_cruise_routed(m, list, dives, options, &route).map_err(|e| match e {
        cruise::CruiseError::Mission(why) => CliError::Usage(format!("{mission_file}: {why}")),
        cruise::CruiseError::Route(why) => CliError::Usage(format!("{file}: {why}")),
        station @ cruise::CruiseError::Station { .. } => {
            CliError::Usage(format!("{file}:{station}"))
        }
    })
}

/// Writes the cruise's printable HTML to `out`: the summary page, then each planned station's
/// pre-dive sheet with the drag scale it was planned with. Returns whether the table must go
/// to standard error (the HTML went to standard output).
fn write_html(
    args: &CruiseArgs,
    out: &std::path::Path,
    m: &mission::Mission,
    mission_file: &str,
    plan: &cruise::Cruise,
) -> Result<bool, CliError> {
    let mut sheets = Vec::new();
    for s in &plan.stations {
        let Some(design) = s.design else { continue };
        let mut station_mission = m.clone();
        station_mission.site.name = format!(
            "{} ({})",
            s.name,
            render::dm(s.latitude_deg, s.longitude_deg)
        );
        if let (Some(lat), Some(lon)) = (s.drop_latitude_deg, s.drop_longitude_deg) {
            let upstream = s
                .landing_drift_m
                .map_or(String::new(), |d| format!(" ({d:.0} m upstream)"));
            station_mission
                .site
                .name
                .push_str(&format!(" · drop at {}{upstream}", render::dm(lat, lon)));
            if let (Some(lat), Some(lon)) = (s.surface_latitude_deg, s.surface_longitude_deg) {
                station_mission
                    .site
                    .name
                    .push_str(&format!(" · surfaces at {}", render::dm(lat, lon)));
            }
        }
        // The drag scale this station was planned with (calibrated on the dives so far).
        station_mission.drag.scale = s.drag_scale;
        station_mission.site.depth_m = s.depth_m;
        let model = Model::new(&station_mission);
        let mc = (args.monte_carlo > 0).then_some(crate::montecarlo::Options {
            samples: args.monte_carlo,
            seed: args.seed,
            threads: 0,
        });
        let sheet = report::prepare(
            &model,
            mission_file,
            &design,
            s.depth_m,
            s.bottom_time_h,
            mc.as_ref(),
        )
        .map_err(|e| CliError::Usage(e.to_string()))?;
        sheets.push(report::render(&sheet, SheetFormat::Html));
    }
    super::output::write_out(
        "--out",
        out,
        render::html(plan, &sheets).as_bytes(),
        args.force,
    )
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
        start_unix_s: None,
    };
    cruise::plan_cruise(m, &list, &options).map_err(|e| match e {
        cruise::CruiseError::Mission(why) => CliError::Usage(format!("--stations: {why}")),
        cruise::CruiseError::Route(why) => CliError::Usage(format!("{file}: {why}")),
        station @ cruise::CruiseError::Station { .. } => {
            CliError::Usage(format!("{file}:{station}"))
        }
    })
}
