//! Arguments shared by the subcommands: the mission, design overrides and the output format.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::CliError;
use crate::mission::{self, Design, Mission, validate};

/// Output format of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// A readable summary for a person.
    #[default]
    Text,
    /// One JSON document.
    Json,
    /// CSV with a header row.
    Csv,
}

/// The mission and the design to work on.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    /// Mission file (TOML). Omitted: the embedded default (the paper's lander at the 2021
    /// western-Pacific sea-trial site).
    #[arg(value_name = "MISSION")]
    pub mission: Option<PathBuf>,
    /// Water depth, m (1-11000). Default: the mission's site depth.
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = super::values::depth)]
    pub depth: Option<f64>,
    /// Number of flotation spheres (1-1000). Default: the mission's design.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = super::values::spheres)]
    pub spheres: Option<u32>,
    /// Ballast (weight-stack) mass, kg (0.1-100000). Default: the mission's design.
    #[arg(long, value_name = "KG", allow_negative_numbers = true, value_parser = super::values::ballast)]
    pub ballast: Option<f64>,
    /// Plate (weight-stack bottom) area, m² (0.01-100). Default: the mission's design.
    #[arg(long, value_name = "M2", allow_negative_numbers = true, value_parser = super::values::plate)]
    pub plate: Option<f64>,
}

/// A mission with the command line's overrides applied and checked.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The mission as loaded.
    pub mission: Mission,
    /// Where it came from.
    pub source: mission::load::Source,
    /// The design to assess.
    pub design: Design,
    /// The water depth to use, m.
    pub depth_m: f64,
}

impl DesignArgs {
    /// Loads the mission and applies the overrides, validating them as the file's values are.
    pub fn resolve(&self) -> Result<Resolved, CliError> {
        let (mission, source) = crate::load::mission(self.mission.as_deref())?;
        let mut design = mission.design;
        let mut depth_m = mission.site.depth_m;
        let bad = |e: mission::FieldError| CliError::Usage(e.to_string());
        if let Some(d) = self.depth {
            validate::depth("--depth", d).map_err(bad)?;
            mission::dive::covers_depth("--depth", &mission, d).map_err(bad)?;
            depth_m = d;
        }
        if let Some(n) = self.spheres {
            validate::spheres("--spheres", n).map_err(bad)?;
            design.spheres = n;
        }
        if let Some(b) = self.ballast {
            validate::ballast("--ballast", b).map_err(bad)?;
            design.ballast_kg = b;
        }
        if let Some(p) = self.plate {
            validate::plate_area("--plate", p).map_err(bad)?;
            design.plate_area_m2 = p;
        }
        validate::design_in_mission("--", &mission, &design).map_err(|mut e| {
            e.key = e.key.replace("--plate_area_m2", "--plate");
            bad(e)
        })?;
        Ok(Resolved {
            mission,
            source,
            design,
            depth_m,
        })
    }
}
