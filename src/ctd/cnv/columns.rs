//! Which columns a cast is read from, and how their values become the profile's units.
//!
//! Columns are found by Sea-Bird's short names (*Seasoft V2: SBE Data Processing*, "Variable
//! names"), whose last letters give the unit (`prDM` dbar, `prDE` psi, `t090C` ITS-90 °C,
//! `c0mS/cm` mS/cm). The long label usually repeats the unit in brackets
//! (`Pressure, Digiquartz [db]`); where the two disagree, the label wins — it is what the
//! processing software wrote next to the numbers — and the cast carries a warning saying so.

use super::{Chosen, Column, DBAR_PER_M_FRESH, DBAR_PER_PSI, M_PER_FT};

/// How one used column's values are turned into the profile's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Convert {
    /// Multiply (pressure in psi, depth in ft, conductivity in mS/cm, ...).
    Scale(f64),
    /// IPTS-68 → ITS-90 (`t90 = t68/1.00024`, Saunders 1990, as `gsw::t90_from_t68`).
    Its68,
    /// °F → °C on the given scale (`true`: IPTS-68, converted on).
    Fahrenheit(bool),
}

impl Convert {
    /// The value in the profile's unit.
    pub(super) fn apply(self, v: f64) -> f64 {
        match self {
            Convert::Scale(k) => v * k,
            Convert::Its68 => gsw::conversions::t90_from_t68(v),
            Convert::Fahrenheit(its68) => {
                let c = (v - 32.0) / 1.8;
                if its68 {
                    gsw::conversions::t90_from_t68(c)
                } else {
                    c
                }
            }
        }
    }
}

/// What the vertical coordinate column holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Vertical {
    /// Sea pressure (after the scale), dbar.
    Pressure,
    /// Salt-water depth (after the scale), m: pressure by `gsw::p_from_z`.
    SaltDepth,
    /// Fresh-water depth (after the scale), m: pressure = 0.980665 dbar/m × depth.
    FreshDepth,
}

impl Vertical {
    /// Sea pressure, dbar, from the converted value; `latitude_deg` for salt-water depth.
    pub(super) fn pressure_dbar(self, v: f64, latitude_deg: f64) -> f64 {
        match self {
            Vertical::Pressure => v,
            Vertical::FreshDepth => v * DBAR_PER_M_FRESH,
            Vertical::SaltDepth if v.is_finite() && v >= -5.0 => {
                gsw::conversions::p_from_z(-v, latitude_deg, None, None).unwrap_or(f64::NAN)
            }
            Vertical::SaltDepth => f64::NAN,
        }
    }
}

/// The columns a cast is read from (0-based indices) and their conversions.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Plan {
    /// Pressure or depth column.
    pub pressure: usize,
    /// What it holds.
    pub vertical: Vertical,
    /// Its conversion to dbar or m.
    pub pressure_convert: Convert,
    /// Temperature column.
    pub temperature: usize,
    /// Its conversion to ITS-90 °C.
    pub temperature_convert: Convert,
    /// Salinity or conductivity column.
    pub salinity: usize,
    /// Scale of conductivity to S/m (1 for salinity).
    pub conductivity_scale: f64,
    /// Whether `salinity` is conductivity (Practical Salinity by `SP_from_C`).
    pub from_conductivity: bool,
    /// The `flag` column.
    pub flag: Option<usize>,
    /// Per-scan `latitude` and `longitude` columns, both or neither.
    pub position: Option<(usize, usize)>,
    /// The names of the chosen columns, for the cast.
    pub chosen: Chosen,
}

fn find<'a>(columns: &'a [Column], names: &[&str]) -> Option<&'a Column> {
    names
        .iter()
        .find_map(|n| columns.iter().find(|c| c.short == *n))
}

fn long_starts(c: &Column, word: &str) -> bool {
    c.long
        .trim()
        .to_ascii_lowercase()
        .starts_with(&word.to_ascii_lowercase())
}

/// The unit in a column's label, lower case with blanks squeezed (`its-90, deg c`).
fn label(c: &Column) -> Option<String> {
    let u = c.unit.as_deref()?;
    Some(
        u.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_ascii_lowercase(),
    )
}

/// Takes the label's reading where it is known and differs from the name's, with a warning
/// naming both; `show` names a reading for the message.
fn agree<T: PartialEq + Copy>(
    c: &Column,
    by_name: T,
    by_label: Option<T>,
    show: fn(T) -> &'static str,
    warnings: &mut Vec<String>,
) -> T {
    match by_label {
        Some(l) if l != by_name => {
            warnings.push(format!(
                "column {} (`# name {}`): its name means {} but its label says [{}]: read as {}, as the label says",
                c.short,
                c.index,
                show(by_name),
                c.unit.as_deref().unwrap_or(""),
                show(l)
            ));
            l
        }
        _ => by_name,
    }
}

/// A vertical unit: what the column holds and its scale to dbar or m.
#[derive(Debug, Clone, Copy, PartialEq)]
enum VUnit {
    Dbar,
    Psi,
    Depth(Vertical, bool),
}

impl VUnit {
    fn show(self) -> &'static str {
        match self {
            VUnit::Dbar => "dbar",
            VUnit::Psi => "psi",
            VUnit::Depth(Vertical::FreshDepth, false) => "m of fresh water",
            VUnit::Depth(Vertical::FreshDepth, true) => "ft of fresh water",
            VUnit::Depth(_, false) => "m of salt water",
            VUnit::Depth(_, true) => "ft of salt water",
        }
    }

    fn convert(self) -> (Vertical, Convert) {
        match self {
            VUnit::Dbar => (Vertical::Pressure, Convert::Scale(1.0)),
            VUnit::Psi => (Vertical::Pressure, Convert::Scale(DBAR_PER_PSI)),
            VUnit::Depth(v, ft) => (v, Convert::Scale(if ft { M_PER_FT } else { 1.0 })),
        }
    }

    /// A pressure label (`db`, `dbar`, `decibars`, `psi`, `psia`).
    fn pressure_label(c: &Column) -> Option<VUnit> {
        match label(c)?.as_str() {
            "db" | "dbar" | "dbars" | "decibar" | "decibars" => Some(VUnit::Dbar),
            "psi" | "psia" => Some(VUnit::Psi),
            _ => None,
        }
    }

    /// A depth label (`salt water, m`, `fresh water, ft`).
    fn depth_label(c: &Column) -> Option<VUnit> {
        let l = label(c)?;
        let (water, len) = l.rsplit_once(',')?;
        let v = match water.trim() {
            "salt water" => Vertical::SaltDepth,
            "fresh water" => Vertical::FreshDepth,
            _ => return None,
        };
        match len.trim() {
            "m" => Some(VUnit::Depth(v, false)),
            "ft" | "feet" => Some(VUnit::Depth(v, true)),
            _ => None,
        }
    }
}

/// The pressure (or depth) column: `prDM`, `prdM`, `prSM`, `prM`, ... (dbar; `...E` in psi),
/// any other `pr...M`/`pr...E` whose long name starts with "Pressure"; else `depSM`, `depFM`
/// (m) or `depSF`, `depFF` (ft).
fn choose_vertical<'a>(
    columns: &'a [Column],
    warnings: &mut Vec<String>,
) -> Option<(&'a Column, Vertical, Convert)> {
    const DBAR: [&str; 5] = ["prDM", "prdM", "prSM", "prM", "pr50M"];
    const PSI: [&str; 5] = ["prDE", "prdE", "prSE", "prE", "pr50E"];
    let by_name = if let Some(c) = find(columns, &DBAR) {
        Some((c, VUnit::Dbar))
    } else if let Some(c) = find(columns, &PSI) {
        Some((c, VUnit::Psi))
    } else if let Some(c) = columns.iter().find(|c| {
        c.short.starts_with("pr")
            && (c.short.ends_with('M') || c.short.ends_with('E'))
            && long_starts(c, "pressure")
    }) {
        let u = if c.short.ends_with('E') {
            VUnit::Psi
        } else {
            VUnit::Dbar
        };
        Some((c, u))
    } else {
        [
            ("depSM", VUnit::Depth(Vertical::SaltDepth, false)),
            ("depFM", VUnit::Depth(Vertical::FreshDepth, false)),
            ("depSF", VUnit::Depth(Vertical::SaltDepth, true)),
            ("depFF", VUnit::Depth(Vertical::FreshDepth, true)),
        ]
        .into_iter()
        .find_map(|(name, u)| find(columns, &[name]).map(|c| (c, u)))
    };
    let (c, u) = by_name?;
    let from_label = match u {
        VUnit::Depth(..) => VUnit::depth_label(c),
        _ => VUnit::pressure_label(c),
    };
    let (v, k) = agree(c, u, from_label, VUnit::show, warnings).convert();
    Some((c, v, k))
}

/// A temperature unit: IPTS-68 or ITS-90, °F or °C.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TUnit {
    its68: bool,
    fahrenheit: bool,
}

impl TUnit {
    fn show(self) -> &'static str {
        match (self.its68, self.fahrenheit) {
            (false, false) => "ITS-90 °C",
            (true, false) => "IPTS-68 °C",
            (false, true) => "ITS-90 °F",
            (true, true) => "IPTS-68 °F",
        }
    }

    /// `ITS-90, deg C`, `ITS-68, deg C` (Sea-Bird's spelling of IPTS-68), `IPTS-68, deg F`.
    fn from_label(c: &Column) -> Option<TUnit> {
        let l = label(c)?;
        let (scale, deg) = l.split_once(',')?;
        let its68 = match scale.trim() {
            "its-90" | "its90" => false,
            "its-68" | "ipts-68" | "its68" | "ipts68" => true,
            _ => return None,
        };
        let fahrenheit = match deg.trim() {
            "deg c" | "°c" => false,
            "deg f" | "°f" => true,
            _ => return None,
        };
        Some(TUnit { its68, fahrenheit })
    }

    fn convert(self) -> Convert {
        match (self.fahrenheit, self.its68) {
            (true, scale) => Convert::Fahrenheit(scale),
            (false, true) => Convert::Its68,
            (false, false) => Convert::Scale(1.0),
        }
    }
}

/// The temperature column: `t090C`, `t068C`, `t190C`, `t168C`, `tv290C` (°C; `...F` in °F),
/// any other `t...90C`/`t...68C` whose long name starts with "Temperature". Returns the sensor
/// digit (0 primary, 1 secondary) to pair the conductivity with.
fn choose_temperature<'a>(
    columns: &'a [Column],
    warnings: &mut Vec<String>,
) -> Option<(&'a Column, Convert, u8)> {
    const NAMES: [&str; 10] = [
        "t090C", "t068C", "t190C", "t168C", "tv290C", "t090F", "t068F", "t190F", "t168F", "tv290F",
    ];
    let c = find(columns, &NAMES).or_else(|| {
        columns.iter().find(|c| {
            c.short.starts_with('t')
                && ["90C", "68C", "90F", "68F"]
                    .iter()
                    .any(|e| c.short.ends_with(e))
                && long_starts(c, "temperature")
        })
    })?;
    let by_name = TUnit {
        its68: c.short.contains("68"),
        fahrenheit: c.short.ends_with('F'),
    };
    let unit = agree(c, by_name, TUnit::from_label(c), TUnit::show, warnings);
    let sensor = u8::from(c.short.as_bytes().get(1) == Some(&b'1'));
    Some((c, unit.convert(), sensor))
}

/// Conductivity units and their scale to S/m.
const CONDUCTIVITY: [(&str, f64); 3] = [("S/m", 1.0), ("mS/cm", 0.1), ("uS/cm", 1e-4)];

/// The conductivity unit a label states, as an index into [`CONDUCTIVITY`].
fn conductivity_label(c: &Column) -> Option<usize> {
    let l = label(c)?.replace('µ', "u");
    CONDUCTIVITY
        .iter()
        .position(|(u, _)| u.eq_ignore_ascii_case(&l))
}

/// Salinity `sal00`/`sal11` (any `sal..` whose long name starts with "Salinity"), else
/// conductivity `c0S/m`, `c0mS/cm`, `c0uS/cm` (and `c1...`), the temperature's sensor first.
/// Returns the column, the scale to S/m for conductivity, and whether it is conductivity.
fn choose_salinity<'a>(
    columns: &'a [Column],
    sensor: u8,
    warnings: &mut Vec<String>,
) -> Option<(&'a Column, f64, bool)> {
    if let Some(c) = find(columns, &["sal00", "sal11"]).or_else(|| {
        columns
            .iter()
            .find(|c| c.short.starts_with("sal") && long_starts(c, "salinity"))
    }) {
        return Some((c, 1.0, false));
    }
    let order = if sensor == 1 { ["1", "0"] } else { ["0", "1"] };
    for s in order {
        for (i, (unit, _)) in CONDUCTIVITY.iter().enumerate() {
            if let Some(c) = find(columns, &[format!("c{s}{unit}").as_str()]) {
                let show = |i: usize| match i {
                    0 => "S/m",
                    1 => "mS/cm",
                    _ => "µS/cm",
                };
                let u = agree(c, i, conductivity_label(c), show, warnings);
                return Some((c, CONDUCTIVITY[u].1, true));
            }
        }
    }
    None
}

/// Chooses the columns to read, or says which kind is missing (listing the columns there are).
pub(super) fn choose(columns: &[Column], warnings: &mut Vec<String>) -> Result<Plan, String> {
    let names = |want: &str| -> String {
        let have: Vec<&str> = columns.iter().map(|c| c.short.as_str()).collect();
        format!("no {want} column (have: {})", have.join(", "))
    };
    let Some((pcol, vertical, pressure_convert)) = choose_vertical(columns, warnings) else {
        return Err(names(
            "pressure (prDM, prdM, prSM, prM, prE, prDE ...) or depth (depSM, depFM)",
        ));
    };
    let Some((tcol, temperature_convert, sensor)) = choose_temperature(columns, warnings) else {
        return Err(names(
            "temperature (t090C, t190C, tv290C, t068C, t168C ...)",
        ));
    };
    let Some((scol, conductivity_scale, from_c)) = choose_salinity(columns, sensor, warnings)
    else {
        return Err(names(
            "salinity (sal00, sal11) nor conductivity (c0S/m, c0mS/cm, c1S/m ...)",
        ));
    };
    let fcol = columns.iter().find(|c| c.short == "flag");
    let lat = find(columns, &["latitude", "lat"]).map(|c| c.index);
    let lon = find(columns, &["longitude", "lon"]).map(|c| c.index);
    Ok(Plan {
        pressure: pcol.index,
        vertical,
        pressure_convert,
        temperature: tcol.index,
        temperature_convert,
        salinity: scol.index,
        conductivity_scale,
        from_conductivity: from_c,
        flag: fcol.map(|c| c.index),
        position: lat.zip(lon),
        chosen: Chosen {
            pressure: pcol.short.clone(),
            temperature: tcol.short.clone(),
            salinity: scol.short.clone(),
            salinity_from_conductivity: from_c,
            flag: fcol.map(|c| c.short.clone()),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn col(index: usize, short: &str, unit: Option<&str>) -> Column {
        Column {
            index,
            short: short.into(),
            long: String::new(),
            unit: unit.map(str::to_string),
        }
    }

    #[test]
    fn a_label_that_disagrees_with_the_name_wins_with_a_warning() {
        let mut w = Vec::new();
        let prde_db = [col(0, "prDE", Some("db"))];
        let (_, v, k) = choose_vertical(&prde_db, &mut w).expect("pressure");
        assert_eq!((v, k), (Vertical::Pressure, Convert::Scale(1.0)));
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("prDE") && w[0].contains("psi") && w[0].contains("[db]"));
        // Agreeing or unknown labels say nothing.
        w.clear();
        let (_, _, k) = choose_vertical(&[col(0, "prDE", Some("psi"))], &mut w).expect("p");
        assert_eq!(k, Convert::Scale(DBAR_PER_PSI));
        let (_, _, k) = choose_vertical(&[col(0, "prDM", Some("bar-ish"))], &mut w).expect("p");
        assert_eq!(k, Convert::Scale(1.0));
        assert!(w.is_empty(), "{w:?}");
        // Depth, temperature and conductivity follow the same rule.
        let (_, v, k) =
            choose_vertical(&[col(0, "depSM", Some("fresh water, ft"))], &mut w).expect("d");
        assert_eq!((v, k), (Vertical::FreshDepth, Convert::Scale(M_PER_FT)));
        let (_, k, _) =
            choose_temperature(&[col(0, "t090C", Some("ITS-68, deg C"))], &mut w).expect("t");
        assert_eq!(k, Convert::Its68);
        let (_, k, _) = choose_salinity(&[col(0, "c0S/m", Some("mS/cm"))], 0, &mut w).expect("c");
        assert_eq!(k, 0.1);
        assert_eq!(w.len(), 3, "{w:?}");
    }
}
