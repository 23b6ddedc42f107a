//! The Pareto CSV: `#` provenance lines, a header, one design per row.
//!
//! ```text
//! # lander Pareto set: descent time against subsidence, made by `lander optimize`
//! # mission: Western Pacific 2021
//! # model_fingerprint: 0123456789abcdef
//! # seed: 1
//! # population: 100
//! # evaluations: 10000
//! # version: lander 0.1.0
//! spheres,ballast_kg,plate_area_m2,terminal_velocity_m_s,descent_time_h,subsidence_mm
//! 4,579.1,0.81,1.3788,1.0341,44.98
//! ```
//!
//! Loading checks every row (a clear message naming the line, column and field) and checks the
//! provenance against the mission: a set made for another mission, or for another model of the
//! same mission (any constant, the depth, a limit or the search space changed), is refused.
//! Numbers are written in Rust's shortest round-trip form, so a file is byte-identical for the
//! same run on every machine.

use super::{ParetoPoint, ParetoSet, Provenance, point_of};
use crate::mission::{Design, Mission};

/// The header row.
pub const HEADER: &str =
    "spheres,ballast_kg,plate_area_m2,terminal_velocity_m_s,descent_time_h,subsidence_mm";

/// The column names, in order.
pub const COLUMNS: [&str; 6] = [
    "spheres",
    "ballast_kg",
    "plate_area_m2",
    "terminal_velocity_m_s",
    "descent_time_h",
    "subsidence_mm",
];

/// Relative tolerance when a row's figures are checked against the model.
pub const MODEL_TOLERANCE: f64 = 1e-9;

/// Path, inside the repository, of the set shipped for the embedded default mission.
pub const SHIPPED_DEFAULT_PATH: &str = "assets/pareto/western-pacific-2021.csv";

/// The shipped sets: (path in the repository, contents), built into the binary. Each
/// `assets/pareto/NAME.csv` is made by `lander optimize missions/NAME.toml --out …` and
/// tested against a fresh run (`tests/optimize.rs`).
pub const SHIPPED: &[(&str, &str)] = &[
    (
        SHIPPED_DEFAULT_PATH,
        include_str!("../../assets/pareto/western-pacific-2021.csv"),
    ),
    (
        "assets/pareto/western-pacific-2021-calibrated.csv",
        include_str!("../../assets/pareto/western-pacific-2021-calibrated.csv"),
    ),
    (
        "assets/pareto/western-pacific-2021-seawater.csv",
        include_str!("../../assets/pareto/western-pacific-2021-seawater.csv"),
    ),
    (
        "assets/pareto/western-pacific-2021-deck.csv",
        include_str!("../../assets/pareto/western-pacific-2021-deck.csv"),
    ),
];

/// Why a Pareto CSV could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParetoFileError {
    /// The file could not be read.
    #[error("{file}: {reason}")]
    Read {
        /// The path given.
        file: String,
        /// What went wrong.
        reason: String,
    },
    /// A line is malformed or disagrees with the model.
    #[error("{file}:{line}{}: {message}", column.map_or(String::new(), |c| format!(":{c}")))]
    Row {
        /// The path given.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based character column, when the problem is one field.
        column: Option<usize>,
        /// What is wrong, naming the field.
        message: String,
    },
    /// The provenance is missing or belongs to another mission or model.
    #[error("{file}: {message}")]
    Provenance {
        /// The path given.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// The CSV text of `set`: provenance comments, header, one row per point.
pub fn to_csv(set: &ParetoSet) -> String {
    let p = &set.provenance;
    let mut s = String::new();
    s.push_str("# lander Pareto set: descent time against subsidence, made by `lander optimize`\n");
    s.push_str(&format!("# mission: {}\n", p.mission));
    s.push_str(&format!("# model_fingerprint: {}\n", p.model_fingerprint));
    s.push_str(&format!("# seed: {}\n", p.seed));
    s.push_str(&format!("# population: {}\n", p.population));
    s.push_str(&format!("# evaluations: {}\n", p.evaluations));
    s.push_str(&format!("# version: {}\n", p.version));
    s.push_str(HEADER);
    s.push('\n');
    for q in &set.points {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            q.design.spheres,
            q.design.ballast_kg,
            q.design.plate_area_m2,
            q.terminal_velocity_m_s,
            q.descent_time_h,
            q.subsidence_mm
        ));
    }
    s
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= MODEL_TOLERANCE * a.abs().max(b.abs()).max(1e-300)
}

/// One data row of a Pareto CSV (`line` at `line_no`), checked: its fields, the search space,
/// the figures the model gives its design and the mission's limits.
fn row(
    file: &str,
    mission: &Mission,
    physics_model: &crate::physics::Model,
    line_no: usize,
    line: &str,
) -> Result<ParetoPoint, ParetoFileError> {
    let row_err = |line: usize, column: Option<usize>, message: String| ParetoFileError::Row {
        file: file.to_string(),
        line,
        column,
        message,
    };
    let fields: Vec<&str> = line.split(',').collect();
    if fields.len() != COLUMNS.len() {
        return Err(row_err(
            line_no,
            None,
            format!(
                "{} fields; expected {} ({})",
                fields.len(),
                COLUMNS.len(),
                COLUMNS.join(",")
            ),
        ));
    }
    let mut columns = [0usize; 6];
    let mut at = 1;
    for (c, f) in fields.iter().enumerate() {
        columns[c] = at;
        at += f.chars().count() + 1;
    }
    let bad = |c: usize, why: &str| {
        row_err(
            line_no,
            Some(columns[c]),
            format!("{} = '{}': {why}", COLUMNS[c], fields[c].trim()),
        )
    };
    let spheres: u32 = fields[0]
        .trim()
        .parse()
        .map_err(|_| bad(0, "must be a whole number of spheres"))?;
    let mut v = [0.0f64; 5];
    for c in 1..6 {
        v[c - 1] = fields[c]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(c, "must be a finite number"))?;
    }
    let design = Design {
        spheres,
        ballast_kg: v[0],
        plate_area_m2: v[1],
    };
    let s = &mission.search;
    if !(s.spheres_min..=s.spheres_max).contains(&spheres) {
        return Err(bad(
            0,
            &format!(
                "outside the search space {}-{}",
                s.spheres_min, s.spheres_max
            ),
        ));
    }
    if !(s.ballast_min_kg..=s.ballast_max_kg).contains(&v[0]) {
        return Err(bad(
            1,
            &format!(
                "outside the search space [{}, {}] kg",
                s.ballast_min_kg, s.ballast_max_kg
            ),
        ));
    }
    if !(s.plate_area_min_m2..=s.plate_area_max_m2).contains(&v[1]) {
        return Err(bad(
            2,
            &format!(
                "outside the search space [{}, {}] m²",
                s.plate_area_min_m2, s.plate_area_max_m2
            ),
        ));
    }
    let Some(model) = point_of(physics_model, design) else {
        return Err(bad(1, "this design does not sink in this mission's model"));
    };
    for (c, (got, want)) in [
        (3, (v[2], model.terminal_velocity_m_s)),
        (4, (v[3], model.descent_time_h)),
        (5, (v[4], model.subsidence_mm)),
    ] {
        if !close(got, want) {
            return Err(bad(c, &format!("the model gives {want} for this design")));
        }
    }
    if model.descent_time_h > mission.limits.max_descent_time_h {
        return Err(bad(
            4,
            &format!("exceeds the limit {} h", mission.limits.max_descent_time_h),
        ));
    }
    if model.subsidence_mm > mission.limits.max_subsidence_mm {
        return Err(bad(
            5,
            &format!("exceeds the limit {} mm", mission.limits.max_subsidence_mm),
        ));
    }
    Ok(ParetoPoint {
        design,
        terminal_velocity_m_s: v[2],
        descent_time_h: v[3],
        subsidence_mm: v[4],
    })
}

/// Parses a Pareto CSV `text` (named `file` in messages) and checks it against `mission`:
/// provenance (mission name and model fingerprint), every row's fields, that each design lies in
/// the search space, meets the limits and has the figures the model gives it.
pub fn parse(text: &str, file: &str, mission: &Mission) -> Result<ParetoSet, ParetoFileError> {
    let row_err = |line: usize, column: Option<usize>, message: String| ParetoFileError::Row {
        file: file.to_string(),
        line,
        column,
        message,
    };
    let prov_err = |message: String| ParetoFileError::Provenance {
        file: file.to_string(),
        message,
    };
    let mut meta: Vec<(String, String, usize)> = Vec::new();
    let mut header_seen = false;
    let mut rows: Vec<(usize, &str)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            if header_seen {
                return Err(row_err(
                    line_no,
                    Some(1),
                    "comment after the header: provenance lines come first".to_string(),
                ));
            }
            if let Some((k, v)) = comment.trim().split_once(": ") {
                meta.push((k.trim().to_string(), v.trim().to_string(), line_no));
            }
            continue;
        }
        if !header_seen {
            if line.trim() != HEADER {
                return Err(row_err(
                    line_no,
                    Some(1),
                    format!("header is `{}`; expected `{HEADER}`", line.trim()),
                ));
            }
            header_seen = true;
            continue;
        }
        rows.push((line_no, line));
    }
    if !header_seen {
        return Err(prov_err(format!(
            "no header row: a Pareto CSV has `#` provenance lines, then `{HEADER}`"
        )));
    }
    let get = |key: &str| -> Result<(&str, usize), ParetoFileError> {
        meta.iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, v, l)| (v.as_str(), *l))
            .ok_or_else(|| prov_err(format!("provenance line `# {key}: ...` is missing")))
    };
    let number = |key: &str| -> Result<u64, ParetoFileError> {
        let (v, line) = get(key)?;
        v.parse::<u64>().map_err(|_| {
            row_err(
                line,
                None,
                format!("provenance {key} = '{v}': must be a whole number"),
            )
        })
    };
    let provenance = Provenance {
        mission: get("mission")?.0.to_string(),
        model_fingerprint: get("model_fingerprint")?.0.to_string(),
        seed: number("seed")?,
        population: number("population")? as usize,
        evaluations: number("evaluations")? as usize,
        version: get("version")?.0.to_string(),
    };
    let fingerprint = mission.model_fingerprint();
    if provenance.mission != mission.name {
        return Err(prov_err(format!(
            "this Pareto set belongs to another mission: '{}' (model {}), not '{}' (model {}); \
             compute one for this mission with `lander optimize MISSION --out FILE.csv`",
            provenance.mission, provenance.model_fingerprint, mission.name, fingerprint
        )));
    }
    if provenance.model_fingerprint != fingerprint {
        return Err(prov_err(format!(
            "this Pareto set was computed for another model of mission '{}' (model {}; the \
             mission's is now {}: a constant, the depth, a limit or the search space changed); \
             recompute it with `lander optimize MISSION --out FILE.csv`",
            mission.name, provenance.model_fingerprint, fingerprint
        )));
    }

    let physics_model = crate::physics::Model::new(mission);
    let mut points = Vec::with_capacity(rows.len());
    for (line_no, line) in rows {
        points.push(row(file, mission, &physics_model, line_no, line)?);
    }
    if points.is_empty() {
        return Err(prov_err(
            "the set has no designs (no rows after the header)".to_string(),
        ));
    }
    Ok(ParetoSet { points, provenance })
}

/// Reads and checks the Pareto CSV at `path` against `mission` (the one I/O function here).
pub fn load(path: &std::path::Path, mission: &Mission) -> Result<ParetoSet, ParetoFileError> {
    let file = path.display().to_string();
    let read = |reason: String| ParetoFileError::Read {
        file: file.clone(),
        reason,
    };
    if path.is_dir() {
        return Err(read("is a folder, not a Pareto CSV".to_string()));
    }
    let bytes = crate::fsutil::read_limited(path).map_err(read)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| read("not UTF-8 text; a Pareto CSV is text".into()))?;
    parse(&text, &file, mission)
}

/// The shipped set made for `mission`, if one matches it (same name and model fingerprint).
/// `None` means: compute one with [`super::optimize`] (milliseconds).
pub fn shipped_for(mission: &Mission) -> Option<ParetoSet> {
    SHIPPED
        .iter()
        .find_map(|(path, text)| parse(text, path, mission).ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_set(m: &Mission) -> ParetoSet {
        crate::optimize::optimize(m, &crate::optimize::nsga2::Settings::new(8, 200, 4), |_| {})
            .unwrap()
    }

    #[test]
    fn round_trips() {
        let m = crate::mission::embedded();
        let set = small_set(&m);
        let text = to_csv(&set);
        let back = parse(&text, "x.csv", &m).unwrap();
        assert_eq!(back, set);
        assert_eq!(to_csv(&back), text);
    }

    #[test]
    fn bad_rows_name_line_column_and_field() {
        let m = crate::mission::embedded();
        let text = to_csv(&small_set(&m));
        let lines: Vec<&str> = text.lines().collect();
        let row = lines[8];
        let f: Vec<&str> = row.split(',').collect();
        let with = |new_row: String| {
            let mut l = lines.clone();
            l[8] = &new_row;
            parse(&(l.join("\n") + "\n"), "set.csv", &m)
                .unwrap_err()
                .to_string()
        };
        let e = with(format!("5.5,{}", f[1..].join(",")));
        assert!(e.starts_with("set.csv:9:1: spheres = '5.5'"), "{e}");
        let col = f[0].len() + f[1].len() + 3;
        let e = with(format!("{},{},abc,{}", f[0], f[1], f[3..].join(",")));
        assert!(
            e.starts_with(&format!("set.csv:9:{col}: plate_area_m2 = 'abc'")),
            "{e}"
        );
        let e = with(format!("{},{}", f[0], f[1]));
        assert!(e.contains("set.csv:9: 2 fields; expected 6"), "{e}");
        let e = with(format!(
            "{},{},{},{},{},{}",
            f[0], f[1], f[2], f[3], f[4], 1.0
        ));
        assert!(
            e.contains("subsidence_mm = '1'") && e.contains("the model gives"),
            "{e}"
        );
        let e = with(format!("{},{},{}", f[0], "9999", f[2..].join(",")));
        assert!(
            e.contains("ballast_kg = '9999': outside the search space"),
            "{e}"
        );
    }

    #[test]
    fn another_mission_or_model_is_refused_plainly() {
        let m = crate::mission::embedded();
        let text = to_csv(&small_set(&m));
        let mut other = m.clone();
        other.name = "Mariana 2030".to_string();
        let e = parse(&text, "set.csv", &other).unwrap_err().to_string();
        assert!(
            e.contains("belongs to another mission: 'Western Pacific 2021'"),
            "{e}"
        );
        let mut deeper = m.clone();
        deeper.site.depth_m = 6000.0;
        let e = parse(&text, "set.csv", &deeper).unwrap_err().to_string();
        assert!(
            e.contains("another model of mission 'Western Pacific 2021'"),
            "{e}"
        );
        let e = parse(&text.replace("# seed: 4\n", ""), "set.csv", &m).unwrap_err();
        assert!(e.to_string().contains("`# seed: ...` is missing"), "{e}");
        let e = parse("# mission: x\n", "set.csv", &m).unwrap_err();
        assert!(e.to_string().contains("no header row"), "{e}");
    }

    #[test]
    fn shipped_set_matches_only_its_mission() {
        let m = crate::mission::embedded();
        let set = shipped_for(&m).expect("a shipped set for the embedded mission");
        assert!(set.points.len() >= 90);
        let mut deeper = m.clone();
        deeper.site.depth_m = 6000.0;
        assert_eq!(shipped_for(&deeper), None);
    }
}
