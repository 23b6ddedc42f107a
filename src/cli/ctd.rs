//! `lander ctd`: read a Sea-Bird `.cnv` cast and print what was read (text, JSON or CSV);
//! optionally write a mission that uses it.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use serde::Serialize;

use super::args::Format;
use super::{CliError, EXIT_OK};
use crate::ctd::cnv::{self, Cast};
use crate::ctd::profile::{self, Level, Options, Profile};

/// Arguments of `ctd`.
#[derive(Debug, Clone, Args)]
pub struct CtdArgs {
    /// The cast, a Sea-Bird `.cnv` file.
    #[arg(value_name = "FILE.cnv")]
    pub file: PathBuf,
    /// Output format: a summary at standard depths (text, json) or the binned profile (csv).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Bin spacing, m (0.1-100).
    #[arg(long, value_name = "M", default_value_t = profile::DEFAULT_BIN_M)]
    pub bin_m: f64,
    /// Mission to base `--write` on (default: the embedded default mission).
    #[arg(long, value_name = "FILE.toml")]
    pub mission: Option<PathBuf>,
    /// Write a mission that uses this cast (`[water] model = "cast"`) to this file.
    #[arg(long, value_name = "OUT.toml")]
    pub write: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
}

/// A cast read and processed, with the name to show.
#[derive(Debug, Clone)]
pub struct Read {
    /// The file's name as given.
    pub name: String,
    /// The parsed cast.
    pub cast: Cast,
    /// The processed profile.
    pub profile: Profile,
}

/// Reads and processes a cast file; errors name the file and line.
pub fn read(path: &Path, options: &Options) -> Result<Read, String> {
    let shown = path.display().to_string();
    let bytes = crate::fsutil::read_limited(path).map_err(|e| format!("{shown}: {e}"))?;
    analyse(&shown, &bytes, options)
}

/// Parses and processes cast bytes (pure); `name` prefixes the messages.
pub fn analyse(name: &str, bytes: &[u8], options: &Options) -> Result<Read, String> {
    let cast = cnv::parse(bytes).map_err(|e| format!("{name}: {e}"))?;
    let profile = profile::process(&cast, options).map_err(|e| format!("{name}: {e}"))?;
    Ok(Read {
        name: name.to_string(),
        cast,
        profile,
    })
}

/// The JSON summary.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// The file as given.
    pub file: &'a str,
    /// `** Ship:`.
    pub ship: Option<&'a str>,
    /// `** Station:`.
    pub station: Option<&'a str>,
    /// NMEA (or start) time, ISO 8601.
    pub time_utc: Option<&'a str>,
    /// Latitude used, degrees north.
    pub latitude_deg: f64,
    /// Whether it was assumed (the cast gives none).
    pub latitude_assumed: bool,
    /// Longitude, degrees east.
    pub longitude_deg: Option<f64>,
    /// Columns used: pressure, temperature, salinity or conductivity.
    pub columns: [&'a str; 3],
    /// Whether salinity came from conductivity (`SP_from_C`).
    pub salinity_from_conductivity: bool,
    /// Scans in the file.
    pub scans: usize,
    /// Scans in the bins.
    pub scans_kept: usize,
    /// Flagged scans.
    pub flagged: usize,
    /// Scans with a missing value.
    pub missing: usize,
    /// Scans outside the ocean's range.
    pub out_of_range: usize,
    /// Spikes removed.
    pub despiked: usize,
    /// Scans after the deepest (up-cast).
    pub upcast: usize,
    /// Scans above the surface.
    pub above_surface: usize,
    /// Deepest kept pressure, dbar.
    pub max_pressure_dbar: f64,
    /// Deepest kept depth, m.
    pub max_depth_m: f64,
    /// Bin spacing, m.
    pub bin_m: f64,
    /// Number of bins.
    pub bins: usize,
    /// Standard levels and the deepest bin.
    pub levels: Vec<Level>,
    /// What the reader warned about (also on standard error), e.g. a unit label that
    /// contradicts its column's name.
    pub warnings: &'a [String],
}

/// The JSON summary of a read cast.
pub fn summary(r: &Read) -> Summary<'_> {
    let p = &r.profile;
    let h = &r.cast.header;
    Summary {
        file: &r.name,
        ship: h.ship.as_deref(),
        station: h.station.as_deref(),
        time_utc: h.time_utc.as_deref(),
        latitude_deg: p.latitude_deg,
        latitude_assumed: p.latitude_assumed,
        longitude_deg: p.longitude_deg,
        columns: [
            &r.cast.chosen.pressure,
            &r.cast.chosen.temperature,
            &r.cast.chosen.salinity,
        ],
        salinity_from_conductivity: r.cast.chosen.salinity_from_conductivity,
        scans: p.scans,
        scans_kept: p.scans_kept,
        flagged: p.flagged,
        missing: p.missing,
        out_of_range: p.out_of_range,
        despiked: p.despiked,
        upcast: p.upcast,
        above_surface: p.above_surface,
        max_pressure_dbar: p.max_pressure_dbar,
        max_depth_m: p.max_depth_m,
        bin_m: p.bin_m,
        bins: p.bins.len(),
        levels: p.standard_levels(),
        warnings: &r.cast.warnings,
    }
}

fn lat_lon(lat: f64, lon: Option<f64>) -> String {
    let ns = if lat < 0.0 { 'S' } else { 'N' };
    let mut s = format!("{:.4}°{ns}", lat.abs());
    if let Some(lon) = lon {
        let ew = if lon < 0.0 { 'W' } else { 'E' };
        s.push_str(&format!(" {:.4}°{ew}", lon.abs()));
    }
    s
}

/// The text summary.
pub fn text(r: &Read) -> String {
    let p = &r.profile;
    let h = &r.cast.header;
    let c = &r.cast.chosen;
    let mut out = String::new();
    out.push_str(&format!("Cast {}\n", r.name));
    let mut about = Vec::new();
    if let Some(s) = &h.ship {
        about.push(format!("ship {s}"));
    }
    if let Some(s) = &h.station {
        about.push(format!("station {s}"));
    }
    if let Some(t) = &h.time_utc {
        about.push(t.clone());
    }
    if !about.is_empty() {
        out.push_str(&format!("  {}\n", about.join(" · ")));
    }
    let source = if p.latitude_assumed {
        format!(
            "no position in the cast: latitude {} assumed",
            p.latitude_deg
        )
    } else {
        h.position_source.clone().unwrap_or_else(|| "given".into())
    };
    out.push_str(&format!(
        "  position {} ({source})\n",
        lat_lon(p.latitude_deg, p.longitude_deg)
    ));
    let its68 = if c.temperature.contains("68") {
        " (IPTS-68, converted to ITS-90)"
    } else {
        ""
    };
    let sal = if c.salinity_from_conductivity {
        format!("salinity from conductivity {} (SP_from_C)", c.salinity)
    } else {
        format!("salinity {}", c.salinity)
    };
    out.push_str(&format!(
        "  columns: pressure {}, temperature {}{its68}, {sal}\n",
        c.pressure, c.temperature
    ));
    out.push_str(&format!(
        "  scans {}: kept {}, flagged {}, missing {}, out of range {}, despiked {}, up-cast {}, above the surface {}\n",
        p.scans, p.scans_kept, p.flagged, p.missing, p.out_of_range, p.despiked, p.upcast, p.above_surface
    ));
    out.push_str(&format!(
        "  deepest {:.1} dbar = {:.1} m (line {}); {} bins of {} m\n",
        p.max_pressure_dbar,
        p.max_depth_m,
        p.deepest_line,
        p.bins.len(),
        p.bin_m
    ));
    out.push_str("\n   depth m    p dbar    t °C     S_P   S_A g/kg    Θ °C   ρ kg/m³\n");
    for l in p.standard_levels() {
        out.push_str(&format!(
            "  {:8.1}  {:8.1}  {:6.3}  {:6.3}  {:9.4}  {:6.3}  {:8.3}\n",
            l.depth_m,
            l.pressure_dbar,
            l.temperature_c,
            l.practical_salinity,
            l.absolute_salinity_g_kg,
            l.conservative_temperature_c,
            l.density_kg_m3
        ));
    }
    out
}

/// The binned profile as CSV.
pub fn csv(r: &Read) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let e = |e: csv::Error| format!("CSV: {e}");
    w.write_record([
        "depth_m",
        "pressure_dbar",
        "temperature_c",
        "practical_salinity",
        "absolute_salinity_g_kg",
        "conservative_temperature_c",
        "density_kg_m3",
    ])
    .map_err(e)?;
    for l in &r.profile.bins {
        w.write_record([
            format!("{:.3}", l.depth_m),
            format!("{:.3}", l.pressure_dbar),
            format!("{:.4}", l.temperature_c),
            format!("{:.4}", l.practical_salinity),
            format!("{:.4}", l.absolute_salinity_g_kg),
            format!("{:.4}", l.conservative_temperature_c),
            format!("{:.4}", l.density_kg_m3),
        ])
        .map_err(e)?;
    }
    let bytes = w.into_inner().map_err(|e| format!("CSV: {e}"))?;
    String::from_utf8(bytes).map_err(|e| format!("CSV: {e}"))
}

/// Runs `lander ctd`.
pub fn run(a: &CtdArgs) -> Result<ExitCode, CliError> {
    let options = Options {
        bin_m: a.bin_m,
        latitude_deg: None,
    };
    if let Some(out) = &a.write {
        super::output::check_out("--write", out, a.force)?;
    }
    let r = read(&a.file, &options).map_err(CliError::Usage)?;
    for w in &r.cast.warnings {
        crate::messages::warning(format!("{}: {w}", r.name));
    }
    if let Some(out) = &a.write {
        write_mission(a, &r, out)?;
    }
    // With `--write -` the mission is the standard output: the summary goes to standard error.
    let to_stderr = a.write.as_deref().is_some_and(crate::fsutil::is_stdout);
    let shown = match a.format {
        Format::Text => text(&r),
        Format::Json => {
            serde_json::to_string_pretty(&summary(&r))
                .map_err(|e| CliError::Usage(e.to_string()))?
                + "\n"
        }
        Format::Csv => csv(&r).map_err(CliError::Usage)?,
    };
    super::output::summary(&shown, to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}

/// `to` relative to the folder `from_dir` (both made absolute first), e.g. `../casts/a.cnv`.
fn relative(to: &Path, from_dir: &Path) -> Result<PathBuf, String> {
    let abs = |p: &Path| {
        std::fs::canonicalize(p).map_err(|e| format!("{}: cannot resolve: {e}", p.display()))
    };
    let (to, from) = (abs(to)?, abs(from_dir)?);
    let t: Vec<_> = to.components().collect();
    let f: Vec<_> = from.components().collect();
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    Ok(out)
}

/// The text of `base` (a mission's TOML) with its `[water]` table replaced by one that uses
/// the cast at `cast_rel` (a path relative to the new mission's folder, `/`-separated).
pub fn cast_mission_text(
    base: &str,
    base_name: &str,
    cast_rel: &str,
    r: &Read,
) -> Result<String, String> {
    let mut doc: toml_edit::DocumentMut = base
        .parse()
        .map_err(|e| format!("{base_name}: not TOML: {e}"))?;
    let mut water = toml_edit::Table::new();
    water["model"] = toml_edit::value("cast");
    water["cast"] = toml_edit::value(cast_rel);
    let p = &r.profile;
    let name = Path::new(&r.name)
        .file_name()
        .map_or_else(|| r.name.clone(), |n| n.to_string_lossy().into_owned());
    let note = format!(
        "Water column from the CTD cast {name} (written by `lander ctd --write`): in-situ density \
         by TEOS-10 from its binned downcast ({} bins of {} m, {} of {} scans kept). The cast \
         stops at {:.0} m; below it, its deepest temperature and salinity are held. Latitude \
         from the cast ({:.4}°) unless latitude_deg is given here.",
        p.bins.len(),
        p.bin_m,
        p.scans_kept,
        p.scans,
        p.bins[p.bins.len() - 1].depth_m,
        p.latitude_deg
    );
    let mut prefix = String::from("\n");
    let mut line = String::from("#");
    for word in note.split_whitespace() {
        if line.len() + word.len() + 1 > 96 {
            prefix.push_str(&line);
            prefix.push('\n');
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(word);
    }
    prefix.push_str(&line);
    prefix.push('\n');
    water.decor_mut().set_prefix(prefix);
    doc["water"] = toml_edit::Item::Table(water);
    Ok(doc.to_string())
}

/// `--write`: a mission that uses the cast, checked by loading it before it is written.
fn write_mission(a: &CtdArgs, r: &Read, out: &Path) -> Result<(), CliError> {
    let (_, source) = crate::load::mission(a.mission.as_deref())?;
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(CliError::Output(format!(
            "{}: folder {} does not exist",
            out.display(),
            dir.display()
        )));
    }
    let rel = relative(&a.file, &dir).map_err(CliError::Usage)?;
    let rel = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/");
    // The base mission's dive logs follow the copy; the cast's path is made relative to `out`.
    let base = super::output::mission_for(&source.text, &source, out);
    let text =
        cast_mission_text(&base, &source.display_name(), &rel, r).map_err(CliError::Usage)?;
    let shown = out.display().to_string();
    let cast_bytes = crate::fsutil::read_limited(&a.file)
        .map_err(|e| CliError::Usage(format!("{}: {e}", a.file.display())))?;
    crate::load::parse_with(&text, &shown, &|_| Ok(cast_bytes.clone()))?;
    super::output::write_out("--write", out, text.as_bytes(), a.force).map(|_| ())
}
