//! Dive logs: time against depth from a real descent (CSV), used to overlay and judge the model.
//!
//! Format: optional `#` comment lines, then a header naming the time column with its unit
//! (`time_min` or `time_s`) and `depth_m`, then one row per fix. Parsing is pure (text in).
//!
//! A comment line `# dive: key = value, ...` before the header says which dive the log is of,
//! so logs of different designs can be fitted together (`lander calibrate --log A --log B`):
//! `spheres` (1–1000), `ballast_kg` (0–100 000), `plate_area_m2` (0–100), `depth_m` (0–11 000)
//! and `date` (free text without commas). Each key is optional; what a log leaves out is taken
//! from the mission.

/// The shipped sea-trial log (paper Table 6), embedded so the default mission has it anywhere.
pub const SEA_TRIAL_2021: &str = include_str!("../assets/logs/sea-trial-2021.csv");

/// Logs built into the binary, by the path the embedded default mission names them with.
pub const EMBEDDED_LOGS: &[(&str, &str)] = &[("../assets/logs/sea-trial-2021.csv", SEA_TRIAL_2021)];

/// Fewest fixes a log must have.
pub const MIN_POINTS: usize = 2;

/// Latest time a fix may have, s (1000 h: far longer than any descent, and the longest
/// simulation a mission allows).
pub const MAX_TIME_S: f64 = 3.6e6;

/// One fix of a dive log.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LogPoint {
    /// Time since release, s.
    pub t_s: f64,
    /// Depth, m.
    pub depth_m: f64,
}

/// A parsed dive log.
#[derive(Debug, Clone, PartialEq)]
pub struct DiveLog {
    /// Name shown in outputs (the file name).
    pub name: String,
    /// Fixes in time order.
    pub points: Vec<LogPoint>,
    /// The dive the log says it is of (its `# dive:` line); empty when it says nothing.
    pub dive: DiveInfo,
}

/// What a log's `# dive:` line says about its dive; `None` where it is silent.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct DiveInfo {
    /// Number of flotation spheres.
    pub spheres: Option<u32>,
    /// Ballast (weight-stack) mass, kg.
    pub ballast_kg: Option<f64>,
    /// Plate area, m².
    pub plate_area_m2: Option<f64>,
    /// Water depth at the site, m.
    pub depth_m: Option<f64>,
    /// Date of the dive (as written).
    pub date: Option<String>,
}

impl DiveInfo {
    /// `design` with the values this log states put in.
    pub fn apply(&self, design: &crate::mission::Design) -> crate::mission::Design {
        crate::mission::Design {
            spheres: self.spheres.unwrap_or(design.spheres),
            ballast_kg: self.ballast_kg.unwrap_or(design.ballast_kg),
            plate_area_m2: self.plate_area_m2.unwrap_or(design.plate_area_m2),
        }
    }
}

/// The prefix of the comment line that describes the dive.
pub const DIVE_LINE_PREFIX: &str = "dive:";

/// Parses the body of a `# dive:` line (after the prefix).
fn parse_dive_line(body: &str) -> Result<DiveInfo, String> {
    let mut info = DiveInfo::default();
    for part in body.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (key, value) = part
            .split_once('=')
            .map(|(k, v)| (k.trim(), v.trim()))
            .ok_or_else(|| format!("`{part}` in the dive line: expected key = value"))?;
        let number = |lo: f64, hi: f64, unit: &str| -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > lo && *v <= hi)
                .ok_or_else(|| {
                    format!("dive line: {key} = `{value}`: allowed range ({lo}, {hi}] {unit}")
                })
        };
        match key {
            "spheres" => {
                info.spheres = Some(
                    value
                        .parse::<u32>()
                        .ok()
                        .filter(|n| (1..=1000).contains(n))
                        .ok_or_else(|| {
                            format!("dive line: spheres = `{value}`: allowed 1 to 1000")
                        })?,
                );
            }
            "ballast_kg" => info.ballast_kg = Some(number(0.0, 100_000.0, "kg")?),
            "plate_area_m2" => info.plate_area_m2 = Some(number(0.0, 100.0, "m²")?),
            "depth_m" => info.depth_m = Some(number(0.0, 11_000.0, "m")?),
            "date" => info.date = Some(value.to_string()),
            other => {
                return Err(format!(
                    "dive line: unknown key `{other}`: allowed spheres, ballast_kg, \
                     plate_area_m2, depth_m and date"
                ));
            }
        }
    }
    Ok(info)
}

/// Why a log could not be read; each names the file, the line and the column where it applies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct LogError {
    /// The file.
    pub file: String,
    /// 1-based line, where one applies.
    pub line: Option<usize>,
    /// What is wrong and what is allowed.
    pub message: String,
}

/// Parses a dive log from CSV `text` ([`crate::input::csv_rows`]); `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<DiveLog, LogError> {
    let fail = |line: Option<usize>, message: String| LogError {
        file: file.to_string(),
        line,
        message,
    };
    let rows = crate::input::csv_rows(text, "dive log").map_err(|(l, m)| fail(l, m))?;
    let dive = dive_info(text).map_err(|(l, m)| fail(Some(l), m))?;
    let mut rows = rows.into_iter();
    let header = rows.next().ok_or_else(|| {
        fail(
            None,
            "no header: expected `time_min,depth_m` or `time_s,depth_m`".into(),
        )
    })?;
    let columns = Columns::of(&header.fields).map_err(|m| fail(Some(header.line), m))?;
    let mut points: Vec<LogPoint> = Vec::new();
    for row in rows {
        let p = columns
            .point(&row.fields, points.last())
            .map_err(|m| fail(Some(row.line), m))?;
        points.push(p);
    }
    if points.len() < MIN_POINTS {
        return Err(fail(
            None,
            format!("{} fixes; a log needs at least {MIN_POINTS}", points.len()),
        ));
    }
    Ok(DiveLog {
        name: file.rsplit('/').next().unwrap_or(file).to_string(),
        points,
        dive,
    })
}

/// What the log's `# dive:` comment line (before the header) says; at most one such line. An
/// error is its line and what is wrong.
fn dive_info(text: &str) -> Result<DiveInfo, (usize, String)> {
    let mut dive = DiveInfo::default();
    let mut dive_line: Option<usize> = None;
    for (line, comment) in crate::input::leading_comments(text) {
        let Some(body) = comment.strip_prefix(DIVE_LINE_PREFIX) else {
            continue;
        };
        if let Some(first) = dive_line {
            return Err((
                line,
                format!("a second dive line (the first is line {first}): give one"),
            ));
        }
        dive = parse_dive_line(body).map_err(|m| (line, m))?;
        dive_line = Some(line);
    }
    Ok(dive)
}

/// The columns of a log's header: where time and depth are, and the time unit.
struct Columns {
    /// The header's names, trimmed.
    names: Vec<String>,
    /// Index of the time column.
    time: usize,
    /// Index of `depth_m`.
    depth: usize,
    /// Seconds per unit of the time column (60 for `time_min`).
    scale_s: f64,
}

impl Columns {
    /// Reads the header: `time_min` or `time_s`, and `depth_m`, each once, nothing else.
    fn of(names: &[String]) -> Result<Columns, String> {
        let echo = crate::input::echo;
        if let Some((i, c)) = names
            .iter()
            .enumerate()
            .find(|(i, c)| names[..*i].contains(c))
        {
            return Err(format!("column {} `{}` appears twice", i + 1, echo(c)));
        }
        let has = |n: &str| names.iter().any(|c| c == n);
        if has("time_min") && has("time_s") {
            return Err("both `time_min` and `time_s`: declare one time column".into());
        }
        let (mut time, mut depth, mut scale_s) = (None, None, 1.0);
        for (i, c) in names.iter().enumerate() {
            match c.as_str() {
                "time_min" => {
                    time = Some(i);
                    scale_s = 60.0;
                }
                "time_s" => time = Some(i),
                "depth_m" => depth = Some(i),
                other if other.starts_with("time") => {
                    return Err(format!(
                        "column `{}`: the time unit must be declared as `time_min` or `time_s`",
                        echo(other)
                    ));
                }
                other => {
                    return Err(format!(
                        "unknown column `{}`: allowed columns are time_min or time_s, and depth_m",
                        echo(other)
                    ));
                }
            }
        }
        let time = time.ok_or_else(|| {
            "no time column: add `time_min` or `time_s` (the unit must be declared)".to_string()
        })?;
        let depth = depth.ok_or_else(|| "no `depth_m` column".to_string())?;
        Ok(Columns {
            names: names.to_vec(),
            time,
            depth,
            scale_s,
        })
    }

    /// One fix from a row's fields: finite numbers, time within [`MAX_TIME_S`] and after the
    /// `previous` fix, depth within the deepest sea.
    fn point(&self, cells: &[String], previous: Option<&LogPoint>) -> Result<LogPoint, String> {
        let echo = crate::input::echo;
        let fmt = crate::mission::validate::fmt_value;
        if cells.len() != self.names.len() {
            return Err(format!(
                "{} fields, the header has {}",
                cells.len(),
                self.names.len()
            ));
        }
        let number = |col: usize, name: &str| -> Result<f64, String> {
            cells[col]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{name} = `{}` is not a finite number", echo(&cells[col])))
        };
        let time_name = &self.names[self.time];
        let t = number(self.time, time_name)?;
        let depth_m = number(self.depth, "depth_m")?;
        let t_s = t * self.scale_s;
        if !(0.0..=MAX_TIME_S).contains(&t_s) {
            return Err(format!(
                "{time_name} = {}: must be from 0 to {} ({} h)",
                fmt(t),
                fmt(MAX_TIME_S / self.scale_s),
                fmt(MAX_TIME_S / 3600.0)
            ));
        }
        let max_depth_m = crate::mission::validate::MAX_DEPTH_M;
        if !(0.0..=max_depth_m).contains(&depth_m) {
            return Err(format!(
                "depth_m = {}: must be from 0 to {} m (depth is positive down)",
                fmt(depth_m),
                fmt(max_depth_m)
            ));
        }
        if let Some(prev) = previous
            && t_s <= prev.t_s
        {
            return Err(format!(
                "{time_name} = {}: times must increase (previous row is {})",
                fmt(t),
                fmt(prev.t_s / self.scale_s)
            ));
        }
        Ok(LogPoint { t_s, depth_m })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_trial_log_parses_in_seconds() {
        let log = parse(SEA_TRIAL_2021, "sea-trial-2021.csv").expect("shipped log parses");
        assert_eq!(log.points.len(), 12);
        assert_eq!(
            log.points[1],
            LogPoint {
                t_s: 120.0,
                depth_m: 88.0
            }
        );
        assert_eq!(log.points.last().map(|p| p.depth_m), Some(5133.0));
        // Its dive line says which dive it is.
        assert_eq!(log.dive.spheres, Some(5));
        assert_eq!(log.dive.ballast_kg, Some(392.0));
        assert_eq!(log.dive.plate_area_m2, Some(0.96));
        assert_eq!(log.dive.depth_m, Some(5133.0));
        assert_eq!(log.dive.date.as_deref(), Some("2021-01"));
    }

    #[test]
    fn bad_logs_name_the_line() {
        let e = parse("time_min,depth_m\n0,0\n5,10\n4,20\n", "x.csv").unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("increase"), "{e}");
        let e = parse("time_min,depth_m\n0,0\n5,-1\n", "x.csv").unwrap_err();
        assert!(e.message.contains("depth_m = -1"), "{e}");
        let e = parse("time,depth_m\n0,0\n", "x.csv").unwrap_err();
        assert!(e.message.contains("unit"), "{e}");
        let e = parse("time_s,depth_m,temp_c\n0,0,1\n", "x.csv").unwrap_err();
        assert!(e.message.contains("temp_c"), "{e}");
        let e = parse("time_s,depth_m\n0,0\n", "x.csv").unwrap_err();
        assert!(e.message.contains("at least"), "{e}");
        let e = parse("time_min,time_s,depth_m\n0,0,0\n1,60,1\n", "x.csv").unwrap_err();
        assert!(e.message.contains("declare one time column"), "{e}");
        let e = parse("time_s,depth_m,depth_m\n0,0,0\n", "x.csv").unwrap_err();
        assert_eq!(e.to_string(), "x.csv:1: column 3 `depth_m` appears twice");
        let bom = parse("\u{feff}time_s,depth_m\n0,0\n10,5\n", "x.csv").expect("a BOM is fine");
        assert_eq!(bom.points.len(), 2);
        let e = parse("# dive: spheres = 0\ntime_s,depth_m\n0,0\n1,1\n", "x.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.csv:1: dive line: spheres = `0`: allowed 1 to 1000"
        );
        let e = parse("# dive: colour = red\ntime_s,depth_m\n0,0\n1,1\n", "x.csv").unwrap_err();
        assert!(e.message.contains("unknown key `colour`"), "{e}");
        let e = parse("# dive: depth_m\ntime_s,depth_m\n0,0\n1,1\n", "x.csv").unwrap_err();
        assert!(e.message.contains("expected key = value"), "{e}");
        let e = parse(
            "# dive: ballast_kg = 1\n# dive: ballast_kg = 2\ntime_s,depth_m\n0,0\n1,1\n",
            "x.csv",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(2));
        let e = parse("# only a comment\n", "x.csv").unwrap_err();
        assert!(e.message.contains("header"), "{e}");
        assert_eq!(
            e.to_string(),
            "x.csv: no header: expected `time_min,depth_m` or `time_s,depth_m`"
        );
    }
}
