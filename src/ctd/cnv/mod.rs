//! The Sea-Bird `.cnv` parser: bytes → [`Cast`] or a [`CnvError`] naming the line.
//!
//! Layout (Sea-Bird *Seasoft V2: SBE Data Processing* manual, "Data file formats"):
//!
//! ```text
//! * Sea-Bird SBE 9 Data File:              instrument header: `* key = value`
//! * NMEA Latitude = 28 50.98 N             NMEA position and time
//! ** Ship: KM                              user header: `** key: value`
//! # nquan = 22                             configuration: `# key = value`
//! # name 0 = scan: Scan Count              `# name N = short: long [unit]`
//! # bad_flag = -9.990e-29
//! *END*                                    exactly this line ends the header
//!       6256      2.000    19.7225 ...     scans, fixed-width (11 characters) or whitespace-separated
//! ```
//!
//! Columns are found by their short names (never by position), and converted to sea pressure
//! in dbar, in-situ temperature on ITS-90 in °C and Practical Salinity (PSS-78), computed from
//! conductivity with TEOS-10's `SP_from_C` when the cast has no salinity column. Lines end in
//! LF or CRLF; header text may be UTF-8 or Latin-1 (Sea-Bird writes the Windows code page).

use std::fmt;

mod columns;
mod header;
mod number;
mod scans;

/// Why a `.cnv` file could not be read. `line` is 1-based (0: the file as a whole).
#[derive(Debug, Clone, PartialEq)]
pub struct CnvError {
    /// Line of the file the problem is on, 1-based; 0 when it concerns the whole file.
    pub line: usize,
    /// What is wrong and, where it helps, what is allowed.
    pub message: String,
}

impl fmt::Display for CnvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            f.write_str(&self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for CnvError {}

pub(super) fn fail<T>(line: usize, message: impl Into<String>) -> Result<T, CnvError> {
    Err(CnvError {
        line,
        message: message.into(),
    })
}

/// A column declared by a `# name N = short: long [unit]` line.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Position N, 0-based.
    pub index: usize,
    /// Sea-Bird short name (`prDM`, `t090C`, `c0S/m`, ...).
    pub short: String,
    /// Long name without the unit (`Pressure, Digiquartz`).
    pub long: String,
    /// Unit in brackets, if given (`db`, `ITS-90, deg C`).
    pub unit: Option<String>,
}

/// What the `*` and `**` header lines say.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// First header line (`Sea-Bird SBE 9 Data File:`).
    pub instrument: Option<String>,
    /// `* FileName = ...`.
    pub file_name: Option<String>,
    /// `** Ship:`.
    pub ship: Option<String>,
    /// `** Station:`.
    pub station: Option<String>,
    /// `** Cruise:`.
    pub cruise: Option<String>,
    /// Latitude, degrees north: NMEA header, else `** Latitude:`, else the first scan's
    /// `latitude` column.
    pub latitude_deg: Option<f64>,
    /// Longitude, degrees east, found like the latitude.
    pub longitude_deg: Option<f64>,
    /// Where the position came from (`NMEA header`, `user header`, `latitude/longitude columns`).
    pub position_source: Option<String>,
    /// NMEA UTC time, or `# start_time`, as ISO 8601 (`2012-07-11T14:25:43Z`).
    pub time_utc: Option<String>,
}

/// `# interval = unit: value` (`seconds: 0.0416667`, `decibars: 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    /// `seconds`, `decibars`, `meters`, ...
    pub unit: String,
    /// Spacing in that unit.
    pub value: f64,
}

/// Which columns were used, by short name, and how they were converted.
#[derive(Debug, Clone, PartialEq)]
pub struct Chosen {
    /// Pressure (`prDM`) or depth (`depSM`) column.
    pub pressure: String,
    /// Temperature column (`t090C`, `t068C` converted to ITS-90).
    pub temperature: String,
    /// Salinity column (`sal00`) or conductivity column (`c0S/m`, salinity by `SP_from_C`).
    pub salinity: String,
    /// Whether salinity was computed from conductivity.
    pub salinity_from_conductivity: bool,
    /// The `flag` column, if any.
    pub flag: Option<String>,
}

/// One scan, converted. Missing values (`bad_flag`) are NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scan {
    /// Line of the file, 1-based.
    pub line: u32,
    /// Sea pressure, dbar.
    pub pressure_dbar: f64,
    /// In-situ temperature, °C (ITS-90).
    pub temperature_c: f64,
    /// Practical Salinity (PSS-78).
    pub practical_salinity: f64,
    /// The `flag` column is non-zero.
    pub flagged: bool,
}

/// A parsed cast: header, columns and scans in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Cast {
    /// The `*`/`**` header.
    pub header: Header,
    /// Every `# name` column.
    pub columns: Vec<Column>,
    /// The columns used.
    pub chosen: Chosen,
    /// `# bad_flag`.
    pub bad_flag: Option<f64>,
    /// `# interval`.
    pub interval: Option<Interval>,
    /// `# nvalues`.
    pub nvalues: Option<usize>,
    /// Line of `*END*`, 1-based.
    pub end_line: usize,
    /// The scans.
    pub scans: Vec<Scan>,
    /// What the reader noticed but read through (a column whose label contradicts its name).
    pub warnings: Vec<String>,
}

/// The most scans a file may hold (a 24 Hz cast of 11 000 m at 0.3 m/s has about 900 000).
pub const MAX_SCANS: usize = 2_000_000;
/// The most columns a file may declare.
pub const MAX_COLUMNS: usize = 500;
/// Latitude assumed to turn depth into pressure when the cast gives none, degrees north.
pub const DEFAULT_LATITUDE_DEG: f64 = 45.0;
/// 1 psi in dbar (6894.757 Pa, NIST SP 811).
const DBAR_PER_PSI: f64 = 0.689_475_7;
/// 1 ft in m (exact).
const M_PER_FT: f64 = 0.3048;
/// Fresh-water depth → pressure, dbar per m: ρ g / 10⁴ Pa with ρ = 1000 kg/m³ and
/// g = 9.80665 m/s² (Sea-Bird's definition of `depFM`).
const DBAR_PER_M_FRESH: f64 = 0.980_665;

/// Parses a Sea-Bird `.cnv` file. Pure: the caller reads the bytes and names the file.
pub fn parse(bytes: &[u8]) -> Result<Cast, CnvError> {
    let (all, terminated) = header::lines(bytes);
    let header::Head {
        mut header,
        columns,
        nvalues,
        bad_flag,
        interval,
        end_line,
        ..
    } = header::read(&all)?;
    let mut warnings = Vec::new();
    let plan = columns::choose(&columns, &mut warnings).map_err(|message| CnvError {
        line: end_line,
        message,
    })?;
    let cx = scans::Context {
        columns: &columns,
        end_line,
        terminated,
        bad_flag,
        depth_latitude_deg: header.latitude_deg.unwrap_or(DEFAULT_LATITUDE_DEG),
    };
    let data = scans::read(&all[end_line..], &cx, &plan)?;
    let scans = data.scans;
    if let Some((nv, nvline)) = nvalues
        && scans.len() < nv
    {
        return fail(
            all.len(),
            format!(
                "the file ends after {} scans but `# nvalues = {nv}` (line {nvline}) promises {nv}: the cast is truncated",
                scans.len()
            ),
        );
    }
    match scans.len() {
        0 => return fail(end_line, "no scans after `*END*`"),
        1 => {
            return fail(
                end_line + 1,
                "a cast of one scan is not a profile (want at least two depths)",
            );
        }
        _ => {}
    }
    if header.latitude_deg.is_none()
        && let Some((a, o)) = data.column_position
    {
        header.latitude_deg = Some(a);
        header.longitude_deg = Some(o);
        header.position_source = Some("latitude/longitude columns".to_string());
    }
    Ok(Cast {
        header,
        columns,
        chosen: plan.chosen,
        bad_flag,
        interval,
        nvalues: nvalues.map(|v| v.0),
        end_line,
        scans,
        warnings,
    })
}
