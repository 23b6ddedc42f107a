//! `lander locate`: find the lander on the seabed from a relocation survey's ranges (SIO and
//! WHOI survey files, the program's own `RNG:` + GGA recordings), or plan the survey to steam
//! (`--plan`). A thin shell over [`crate::locate`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use serde_json::json;

use super::{CliError, EXIT_CHECK_FAILED, EXIT_OK};
use crate::geo::{self, LatLon, M_PER_NM};
use crate::locate::plan::{self, SurveyPlan};
use crate::locate::solve::{self, BoundsFrom, Settings, Solution};
use crate::locate::survey::{self, Layout, Survey};

/// Output format of `locate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum LocateFormat {
    /// A readable summary, positions in degrees and decimal minutes.
    #[default]
    Text,
    /// JSON Lines: one object per survey (with `--plan`: one document).
    Json,
    /// A GPX 1.1 route for a chart plotter (`--plan` only).
    Gpx,
}

/// Arguments of `locate`.
#[derive(Debug, Clone, Args)]
pub struct LocateArgs {
    /// Survey files: SIO or WHOI layout (one survey each), or recordings of the deck box's RNG:
    /// lines and the ship's GGA (one file, or two merged by time; one survey per release).
    #[arg(value_name = "FILE", required_unless_present = "plan")]
    pub files: Vec<PathBuf>,
    /// Output format (gpx with --plan only).
    #[arg(long, value_enum, default_value_t = LocateFormat::Text)]
    pub format: LocateFormat,
    /// Turn-around time of the release, ms (0-1000). Default: the file's, else 13.
    #[arg(long, value_name = "MS", allow_negative_numbers = true, value_parser = tat_ms)]
    pub tat_ms: Option<f64>,
    /// Starting and prior mean sound speed, m/s (1400-1600). Default: 1500.
    #[arg(long, value_name = "M_S", allow_negative_numbers = true, value_parser = sound_speed)]
    pub sound_speed: Option<f64>,
    /// Bootstrap runs for the 95 % bounds (0-100000; 0: the covariance only).
    #[arg(long, value_name = "N", default_value_t = 1000, value_parser = bootstrap)]
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    #[arg(long, value_name = "S", default_value_t = 1, value_parser = super::values::seed)]
    pub seed: u64,
    /// Drop point, LAT,LON in decimal degrees (default: the file's header).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true, value_parser = position)]
    pub drop: Option<LatLon>,
    /// Depth at the site, m (1-11000): the fit's first guess, or the plan's depth.
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = depth)]
    pub depth: Option<f64>,
    /// Model the ship's motion during each travel time (its positions are taken as those at the
    /// interrogation; the velocity from the neighbouring pings).
    #[arg(long)]
    pub ship_motion: bool,
    /// Print the survey to steam instead: a circle with a radius that follows the depth, then
    /// radial legs (needs --at and --depth).
    #[arg(long, conflicts_with = "files")]
    pub plan: bool,
    /// Where the lander is thought to be, LAT,LON in decimal degrees (with --plan).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true, value_parser = position, requires = "plan")]
    pub at: Option<LatLon>,
    /// Write the output to this file (atomically) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
}

/// A number in `lo..=hi` with its unit, in the program's words.
fn number_in(text: &str, lo: f64, hi: f64, unit: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("must be a number from {lo} to {hi} {unit}")),
    }
}

/// `--tat-ms`: 0 to 1000 ms.
fn tat_ms(text: &str) -> Result<f64, String> {
    number_in(text, 0.0, 1000.0, "ms")
}

/// `--sound-speed`: [`solve::SOUND_SPEED_RANGE_M_S`].
fn sound_speed(text: &str) -> Result<f64, String> {
    let (lo, hi) = solve::SOUND_SPEED_RANGE_M_S;
    number_in(text, lo, hi, "m/s")
}

/// `--depth`: 1 to 11000 m.
fn depth(text: &str) -> Result<f64, String> {
    number_in(text, 1.0, plan::DEPTH_RANGE_M.1, "m")
}

/// `--bootstrap`: 0 to [`solve::MAX_BOOTSTRAP`] runs.
fn bootstrap(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n <= solve::MAX_BOOTSTRAP => Ok(n),
        _ => Err(format!(
            "must be a whole number from 0 to {} runs",
            solve::MAX_BOOTSTRAP
        )),
    }
}

/// `--drop`, `--at`: a position (latitude within ±90°, longitude within ±180°).
fn position(text: &str) -> Result<LatLon, String> {
    geo::parse_lat_lon(text).map_err(|e| e.to_string())
}

/// Runs `locate`.
pub fn run(a: &LocateArgs) -> Result<ExitCode, CliError> {
    if a.plan {
        return run_plan(a);
    }
    if a.format == LocateFormat::Gpx {
        return Err(CliError::Usage(
            "--format gpx is for --plan; a survey's result is text or json".into(),
        ));
    }
    let surveys = read_surveys(&a.files)?;
    let mut out = String::new();
    let mut failed = false;
    for (name, s) in &surveys {
        let settings = Settings {
            tat_ms: a.tat_ms.or(s.tat_ms).unwrap_or(13.0),
            sound_speed_m_s: a.sound_speed.unwrap_or(1500.0),
            bootstrap: a.bootstrap,
            seed: a.seed,
            drop: a.drop,
            depth_m: a.depth,
            ship_motion: a.ship_motion,
        };
        match solve::locate(s, &settings) {
            Ok(sol) => {
                let station = if s.station.is_empty() {
                    name.clone()
                } else {
                    s.station.clone()
                };
                match a.format {
                    LocateFormat::Json => {
                        out.push_str(&json_of(&station, &sol).to_string());
                        out.push('\n');
                    }
                    _ => out.push_str(&text_of(&station, &sol, a.bootstrap)),
                }
            }
            Err(e) => {
                failed = true;
                crate::messages::error(format!("{name}: {e}"));
            }
        }
    }
    emit(a, &out)?;
    Ok(ExitCode::from(if failed {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    }))
}

/// Writes `text` to `--out` or standard output.
fn emit(a: &LocateArgs, text: &str) -> Result<(), CliError> {
    match &a.out {
        Some(path) => {
            super::output::write_out("--out", path, text.as_bytes(), a.force)?;
        }
        None => super::print(text),
    }
    Ok(())
}

/// The surveys of `files`, each with the name it is reported under: an SIO or WHOI file is
/// one survey, all recordings together are merged by time (one survey per release).
fn read_surveys(files: &[PathBuf]) -> Result<Vec<(String, Survey)>, CliError> {
    let mut out = Vec::new();
    let mut recordings = Vec::new();
    let mut recording_names = Vec::new();
    for path in files {
        let name = path.display().to_string();
        let text = read(path)?;
        let fail = |e: survey::SurveyError| CliError::Usage(format!("{name}: {e}"));
        match survey::detect(&text) {
            Some(Layout::Sio) => out.push((name.clone(), survey::parse_sio(&text).map_err(fail)?)),
            Some(Layout::Whoi) => {
                out.push((name.clone(), survey::parse_whoi(&text).map_err(fail)?))
            }
            Some(Layout::Recording) => {
                recordings.push(survey::recording_events(&text).map_err(fail)?);
                recording_names.push(name);
            }
            None => {
                return Err(CliError::Usage(format!(
                    "{name}: not a survey: expected the SIO layout (`6372 msec. Lat: …`), the \
                     WHOI layout (`# Drop-Point Latitude: …` and comma-separated pings) or a \
                     recording of the deck box's `RNG:` lines with the ship's GGA"
                )));
            }
        }
    }
    if !recordings.is_empty() {
        let joined = recording_names.join(" + ");
        let merged = survey::merge_recording(&recordings)
            .map_err(|e| CliError::Usage(format!("{joined}: {e}")))?;
        out.extend(merged.into_iter().map(|s| (joined.clone(), s)));
    }
    Ok(out)
}

/// The text of a survey file, read with the one bounded reader.
fn read(path: &Path) -> Result<String, CliError> {
    let name = path.display();
    let bytes =
        crate::fsutil::read_limited(path).map_err(|e| CliError::Usage(format!("{name}: {e}")))?;
    let text = String::from_utf8_lossy(&bytes);
    Ok(crate::input::strip_bom(&text).to_string())
}

/// `v` rounded to `decimals` places (for JSON).
fn round(v: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    (v * s).round() / s
}

/// The JSON object of one located survey.
pub fn json_of(station: &str, s: &Solution) -> serde_json::Value {
    let drift = s.from_drop.then(|| s.east_m.hypot(s.north_m));
    let removed: serde_json::Map<String, serde_json::Value> = s
        .removed
        .reasons()
        .into_iter()
        .map(|(k, n)| (k.to_string(), json!(n)))
        .collect();
    json!({
        "station": station,
        "latitude_deg": round(s.position.latitude_deg, 6),
        "longitude_deg": round(s.position.longitude_deg, 6),
        "depth_m": round(s.depth_m, 1),
        "sound_speed_m_s": round(s.sound_speed_m_s, 1),
        "tat_ms": s.tat_ms,
        "east_m": s.from_drop.then(|| round(s.east_m, 1)),
        "north_m": s.from_drop.then(|| round(s.north_m, 1)),
        "drift_m": drift.map(|d| round(d, 1)),
        "drift_azimuth_deg": s.from_drop.then(|| round(geo::azimuth_deg(s.east_m, s.north_m), 1)),
        "rms_ms": round(s.rms_ms, 2),
        "pings_used": s.pings_used,
        "pings_removed": s.removed.total() - s.removed.no_reply,
        "removed_by_reason": removed,
        "ellipse95": {
            "semi_major_m": round(s.ellipse95.semi_major_m, 1),
            "semi_minor_m": round(s.ellipse95.semi_minor_m, 1),
            "azimuth_deg": round(s.ellipse95.azimuth_deg, 0),
        },
        "depth95_m": round(s.depth95_m, 1),
        "warnings": s.warnings,
    })
}

/// Metres east/west or north/south of a signed offset: `291.2 m W`.
fn signed_m(v: f64, positive: char, negative: char) -> String {
    format!(
        "{:.1} m {}",
        v.abs(),
        if v < 0.0 { negative } else { positive }
    )
}

/// The text block of one located survey.
pub fn text_of(station: &str, s: &Solution, runs: usize) -> String {
    let mut t = format!(
        "{station}: {}  depth {:.1} m ± {:.1} m (95 %)\n",
        geo::format_dm(s.position),
        s.depth_m,
        s.depth95_m
    );
    if s.from_drop {
        t.push_str(&format!(
            "  from the drop point {}: {}, {}; drift {:.1} m toward {:03.0}°\n",
            geo::format_dm(s.origin),
            signed_m(s.east_m, 'E', 'W'),
            signed_m(s.north_m, 'N', 'S'),
            s.east_m.hypot(s.north_m),
            geo::azimuth_deg(s.east_m, s.north_m)
        ));
    }
    t.push_str(&format!(
        "  sound speed {:.1} m/s, TAT {} ms (fixed); RMS {:.2} ms on {} replies\n",
        s.sound_speed_m_s, s.tat_ms, s.rms_ms, s.pings_used
    ));
    let from = match s.bounds_from {
        BoundsFrom::Bootstrap => format!("bootstrap of {runs} runs"),
        BoundsFrom::Covariance if runs > 0 => "covariance, wider than the bootstrap".into(),
        BoundsFrom::Covariance => "covariance".into(),
    };
    t.push_str(&format!(
        "  95 % ellipse {:.1} × {:.1} m, major axis {:03.0}° ({from})\n",
        s.ellipse95.semi_major_m, s.ellipse95.semi_minor_m, s.ellipse95.azimuth_deg
    ));
    let reasons = s.removed.reasons();
    if !reasons.is_empty() {
        let list: Vec<String> = reasons.iter().map(|(k, n)| format!("{n} {k}")).collect();
        t.push_str(&format!("  removed: {}\n", list.join(", ")));
    }
    for w in &s.warnings {
        t.push_str(&format!("  warning: {w}\n"));
    }
    t
}

/// `locate --plan`: the survey pattern round `--at` for `--depth`.
fn run_plan(a: &LocateArgs) -> Result<ExitCode, CliError> {
    let (Some(at), Some(depth_m)) = (a.at, a.depth) else {
        return Err(CliError::Usage(
            "--plan needs --at LAT,LON (where the lander is thought to be) and --depth M".into(),
        ));
    };
    let p = plan::plan(at, depth_m);
    let text = match a.format {
        LocateFormat::Gpx => plan::gpx(&p, "relocation survey"),
        LocateFormat::Json => format!("{}\n", plan_json(&p)),
        LocateFormat::Text => plan_text(&p),
    };
    emit(a, &text)?;
    Ok(ExitCode::from(EXIT_OK))
}

/// The plan as one JSON document.
fn plan_json(p: &SurveyPlan) -> serde_json::Value {
    let points: Vec<serde_json::Value> = p
        .points
        .iter()
        .map(|w| {
            json!({
                "name": w.name,
                "description": w.description,
                "latitude_deg": round(w.latitude_deg, 6),
                "longitude_deg": round(w.longitude_deg, 6),
                "east_m": round(w.east_m, 1),
                "north_m": round(w.north_m, 1),
            })
        })
        .collect();
    json!({
        "latitude_deg": round(p.site.latitude_deg, 6),
        "longitude_deg": round(p.site.longitude_deg, 6),
        "depth_m": p.depth_m,
        "radius_m": round(p.radius_m, 1),
        "radius_nm": round(p.radius_m / M_PER_NM, 3),
        "length_nm": round(p.length_m() / M_PER_NM, 2),
        "points": points,
    })
}

/// The plan as a table for the bridge.
fn plan_text(p: &SurveyPlan) -> String {
    let mut t = format!(
        "Relocation survey round {} ({:.0} m deep): circle of {:.2} NM ({:.0} m), then radial \
         legs; {:.1} NM in all\n",
        geo::format_dm(p.site),
        p.depth_m,
        p.radius_m / M_PER_NM,
        p.radius_m,
        p.length_m() / M_PER_NM
    );
    for w in &p.points {
        let at = LatLon {
            latitude_deg: w.latitude_deg,
            longitude_deg: w.longitude_deg,
        };
        t.push_str(&format!(
            "  {:<5} {}  {}\n",
            w.name,
            geo::format_dm(at),
            w.description
        ));
    }
    t
}
