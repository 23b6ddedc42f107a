//! The station list of a cruise: a pure parser from text to stations or an error naming the
//! file, line and field.
//!
//! Two layouts are read:
//! - CSV with the header `name,latitude,longitude,depth_m` (any order) and the optional columns
//!   `bottom_time_h` and `target_descent_time_h`; latitude and longitude in decimal degrees
//!   (north and east positive).
//! - seaplan's semicolon export `Name;Lat;Lon;Type;Comment` with the depth in a further column
//!   whose header contains `depth` (m; the sixth column if none is named so). Decimal commas
//!   (`16,96`) are accepted there, as spreadsheets in many locales write them.

use std::collections::HashMap;

/// Most stations in a cruise.
pub const MAX_STATIONS: usize = 10_000;

/// One station of the cruise.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Station {
    /// Station name (unique in the list).
    pub name: String,
    /// Latitude, degrees north (−90 to 90).
    pub latitude_deg: f64,
    /// Longitude, degrees east (−180 to 360).
    pub longitude_deg: f64,
    /// Water depth, m (0 to 11 000).
    pub depth_m: f64,
    /// Planned time on the seabed, h; `None`: the mission's `ascent.release_after_h`.
    pub bottom_time_h: Option<f64>,
    /// Wanted descent time, h; `None`: the knee of the station's Pareto set.
    pub target_descent_time_h: Option<f64>,
    /// 1-based line in the file.
    pub line: usize,
}

/// A station list that cannot be used: the file, line, field, value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {field}{}: {allowed}", value.as_ref().map(|v| format!(" = '{v}'")).unwrap_or_default())]
pub struct StationError {
    /// The file as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// The column (or `header`).
    pub field: String,
    /// The value as written, if there is one.
    pub value: Option<String>,
    /// What is allowed.
    pub allowed: String,
}

#[derive(Clone, Copy)]
struct Columns {
    name: usize,
    lat: usize,
    lon: usize,
    depth: usize,
    bottom: Option<usize>,
    target: Option<usize>,
}

/// Builds the error for `file` at `line`, naming `field`, the `value` as written and what is allowed.
fn fail(
    file: &str,
    line: usize,
    field: &str,
    value: Option<&str>,
    allowed: String,
) -> StationError {
    StationError {
        file: file.to_string(),
        line,
        field: field.to_string(),
        value: value.map(str::to_string),
        allowed,
    }
}

/// Parses a station list (either layout) from `text`; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Vec<Station>, StationError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let (header_index, header_line) = find_header(text, file)?;
    let semicolon = header_line.contains(';');
    let delimiter = if semicolon { b';' } else { b',' };
    // The one CSV reader: it counts lines from the text (comment and blank lines included).
    let rows = crate::input::csv_rows_delimited(text, "station list", delimiter)
        .map_err(|(line, m)| fail(file, line.unwrap_or(header_index + 1), "row", None, m))?;
    let mut records = rows.into_iter();
    let header = match records.next() {
        Some(h) => h,
        None => {
            return Err(fail(
                file,
                header_index + 1,
                "header",
                None,
                "cannot read the header row".into(),
            ));
        }
    };
    let header_no = header.line;
    let header = csv::StringRecord::from(header.fields);
    let names: Vec<String> = header.iter().map(|h| h.trim().to_lowercase()).collect();
    let columns = if semicolon {
        seaplan_columns(&names, header_no, file)?
    } else {
        csv_columns(&names, header_no, file)?
    };
    let mut stations: Vec<Station> = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    for row in records {
        let line = row.line;
        let record = csv::StringRecord::from(row.fields);
        if record.iter().all(|f| f.trim().is_empty()) {
            continue;
        }
        if stations.len() >= MAX_STATIONS {
            return Err(fail(
                file,
                line,
                "row",
                None,
                format!("at most {MAX_STATIONS} stations"),
            ));
        }
        let row = Row {
            record: &record,
            header: &header,
            line,
            semicolon,
            file,
        };
        let station = row.station(columns, &seen)?;
        seen.insert(station.name.clone(), line);
        stations.push(station);
    }
    if stations.is_empty() {
        return Err(fail(
            file,
            header_no,
            "row",
            None,
            "no stations after the header".into(),
        ));
    }
    Ok(stations)
}

/// Finds the header: the first line that is neither blank nor a `#` comment, with its 0-based index.
fn find_header<'t>(text: &'t str, file: &str) -> Result<(usize, &'t str), StationError> {
    text.lines()
        .enumerate()
        .find(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .ok_or_else(|| {
            fail(
                file,
                1,
                "header",
                None,
                "the file is empty; expected the header `name,latitude,longitude,depth_m` \
                 (or seaplan's `Name;Lat;Lon;Type;Comment;Depth`)"
                    .into(),
            )
        })
}

/// The position of the first lower-case header name among `wanted`.
fn find_column(names: &[String], wanted: &[&str]) -> Option<usize> {
    names.iter().position(|n| wanted.contains(&n.as_str()))
}

/// The columns of seaplan's semicolon layout, from the lower-cased header `names` on line `header_no`.
fn seaplan_columns(
    names: &[String],
    header_no: usize,
    file: &str,
) -> Result<Columns, StationError> {
    let need = |wanted: &[&str], what: &str| {
        find_column(names, wanted).ok_or_else(|| {
            fail(
                file,
                header_no,
                what,
                None,
                format!(
                    "column missing: seaplan's layout is `Name;Lat;Lon;Type;Comment` with the \
                     depth in a further column (header has: {})",
                    names.join(";")
                ),
            )
        })
    };
    let name = need(&["name"], "Name")?;
    let lat = need(&["lat", "latitude"], "Lat")?;
    let lon = need(&["lon", "long", "longitude"], "Lon")?;
    let depth = names
        .iter()
        .position(|n| n.contains("depth"))
        .or(if names.len() > 5 { Some(5) } else { None })
        .ok_or_else(|| {
            fail(
                file,
                header_no,
                "Depth",
                None,
                "column missing: add the station depth (m) as a column after Comment".into(),
            )
        })?;
    Ok(Columns {
        name,
        lat,
        lon,
        depth,
        bottom: find_column(names, &["bottom_time_h"]),
        target: find_column(names, &["target_descent_time_h"]),
    })
}

/// The columns of the CSV layout, from the lower-cased header `names` on line `header_no`.
fn csv_columns(names: &[String], header_no: usize, file: &str) -> Result<Columns, StationError> {
    let need = |wanted: &str| {
        find_column(names, &[wanted]).ok_or_else(|| {
            fail(
                file,
                header_no,
                wanted,
                None,
                format!(
                    "column missing: the header must name name,latitude,longitude,depth_m \
                     (optional bottom_time_h, target_descent_time_h); it has: {}",
                    names.join(",")
                ),
            )
        })
    };
    Ok(Columns {
        name: need("name")?,
        lat: need("latitude")?,
        lon: need("longitude")?,
        depth: need("depth_m")?,
        bottom: find_column(names, &["bottom_time_h"]),
        target: find_column(names, &["target_descent_time_h"]),
    })
}

/// One non-blank data row with what is needed to read its fields and name them in errors.
struct Row<'a> {
    record: &'a csv::StringRecord,
    header: &'a csv::StringRecord,
    line: usize,
    semicolon: bool,
    file: &'a str,
}

impl Row<'_> {
    /// The trimmed field in column `i` (empty if the row is short).
    fn field(&self, i: usize) -> &str {
        self.record.get(i).map(str::trim).unwrap_or("")
    }

    /// The header label of column `i`, as written, for errors.
    fn label(&self, i: usize) -> String {
        self.header.get(i).map(str::trim).unwrap_or("?").to_string()
    }

    /// The number in column `i`, required and in [`lo`, `hi`] `unit` (decimal commas in seaplan's layout).
    fn number(&self, i: usize, lo: f64, hi: f64, unit: &str) -> Result<f64, StationError> {
        let raw = self.field(i);
        if raw.is_empty() {
            return Err(fail(
                self.file,
                self.line,
                &self.label(i),
                None,
                format!("is empty: give a number in [{lo}, {hi}] {unit}"),
            ));
        }
        let text = if self.semicolon {
            raw.replace(',', ".")
        } else {
            raw.to_string()
        };
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && (lo..=hi).contains(&v) => Ok(v),
            Ok(_) => Err(fail(
                self.file,
                self.line,
                &self.label(i),
                Some(raw),
                format!("must be a number in [{lo}, {hi}] {unit}"),
            )),
            Err(_) => Err(fail(
                self.file,
                self.line,
                &self.label(i),
                Some(raw),
                format!("is not a number: give {unit} in [{lo}, {hi}]"),
            )),
        }
    }

    /// The optional time in column `i`, h in [0, `hi`]; `None` if there is no such column or it is empty.
    fn optional(&self, i: Option<usize>, hi: f64) -> Result<Option<f64>, StationError> {
        match i {
            Some(i) if !self.field(i).is_empty() => self.number(i, 0.0, hi, "h").map(Some),
            _ => Ok(None),
        }
    }

    /// The station name: not empty, printable, and not in `seen` (name to first line).
    fn name(&self, column: usize, seen: &HashMap<String, usize>) -> Result<String, StationError> {
        let name = self.field(column).to_string();
        if name.is_empty() {
            return Err(fail(
                self.file,
                self.line,
                &self.label(column),
                None,
                "is empty: every station needs a name".into(),
            ));
        }
        if name.chars().any(char::is_control) {
            // The name is shown in tables, sheets and the planner: no terminal control codes.
            return Err(fail(
                self.file,
                self.line,
                &self.label(column),
                Some(&name),
                "holds control characters: names are printable text".into(),
            ));
        }
        if let Some(first) = seen.get(&name) {
            return Err(fail(
                self.file,
                self.line,
                &self.label(column),
                Some(&name),
                format!("duplicate station name (first on line {first}): names must be unique"),
            ));
        }
        Ok(name)
    }

    /// The water depth in column `i`, m, greater than 0 and at most the mission's deepest.
    fn depth(&self, i: usize) -> Result<f64, StationError> {
        let d = self.number(i, 0.0, crate::mission::validate::MAX_DEPTH_M, "m")?;
        if d <= 0.0 {
            return Err(fail(
                self.file,
                self.line,
                &self.label(i),
                Some(self.field(i)),
                "must be a depth greater than 0 m".into(),
            ));
        }
        Ok(d)
    }

    /// The station in this row, its fields checked in the order name, position, depth, times.
    fn station(
        &self,
        columns: Columns,
        seen: &HashMap<String, usize>,
    ) -> Result<Station, StationError> {
        let name = self.name(columns.name, seen)?;
        Ok(Station {
            latitude_deg: self.number(columns.lat, -90.0, 90.0, "degrees north")?,
            longitude_deg: self.number(columns.lon, -180.0, 360.0, "degrees east")?,
            depth_m: self.depth(columns.depth)?,
            bottom_time_h: self.optional(columns.bottom, 1000.0)?,
            target_descent_time_h: self.optional(columns.target, 48.0)?,
            name,
            line: self.line,
        })
    }
}

/// Great-circle distance between two positions, m (haversine on a sphere of the mean Earth
/// radius 6 371 008.8 m, IUGG).
pub fn distance_m(a: &Station, b: &Station) -> f64 {
    great_circle_m(
        (a.latitude_deg, a.longitude_deg),
        (b.latitude_deg, b.longitude_deg),
    )
}

/// Great-circle distance between two (degrees north, degrees east) positions, m (haversine on
/// a sphere of the mean Earth radius 6 371 008.8 m, IUGG).
pub fn great_circle_m(a: (f64, f64), b: (f64, f64)) -> f64 {
    const R_M: f64 = 6_371_008.8;
    let (p1, p2) = (a.0.to_radians(), b.0.to_radians());
    let dp = p2 - p1;
    let dl = (b.1 - a.1).to_radians();
    let h = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * R_M * h.sqrt().min(1.0).asin()
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "name,latitude,longitude,depth_m,bottom_time_h\nA,16.96,134.84,5133,2\nB,17.1,134.9,4000,\n";

    #[test]
    fn reads_the_csv_layout() {
        let s = parse(CSV, "s.csv").unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].depth_m, 5133.0);
        assert_eq!(s[0].bottom_time_h, Some(2.0));
        assert_eq!(s[1].bottom_time_h, None);
        assert_eq!(s[1].line, 3);
    }

    #[test]
    fn reads_seaplans_layout_with_decimal_commas() {
        let t = "Name;Lat;Lon;Type;Comment;Depth [m]\nL1;16,96;134,84;Lander;first;5133\n";
        let s = parse(t, "s.txt").unwrap();
        assert_eq!(s[0].latitude_deg, 16.96);
        assert_eq!(s[0].depth_m, 5133.0);
    }

    #[test]
    fn bad_rows_name_file_line_and_field() {
        let e = parse("name,latitude,longitude,depth_m\nA,1,2,deep\n", "s.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.csv:2: depth_m = 'deep': is not a number: give m in [0, 11000]"
        );
        let e = parse("name,latitude,depth_m\nA,1,2\n", "s.csv").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.csv:1: longitude: column missing"),
            "{e}"
        );
        let e = parse(
            "name,latitude,longitude,depth_m\nA,1,2,3\nA,1,2,3\n",
            "s.csv",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("s.csv:3: name = 'A': duplicate station name (first on line 2)"),
            "{e}"
        );
        let e = parse("name,latitude,longitude,depth_m\nA,91,2,3\n", "s.csv").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.csv:2: latitude = '91': must be a number in [-90, 90]"),
            "{e}"
        );
        let e = parse("", "s.csv").unwrap_err();
        assert!(e.to_string().contains("empty"), "{e}");
    }

    #[test]
    fn distance_of_one_degree_of_latitude() {
        let s = parse(CSV, "s.csv").unwrap();
        let mut b = s[0].clone();
        b.latitude_deg += 1.0;
        assert!((distance_m(&s[0], &b) - 111_195.0).abs() < 1.0);
    }
}
