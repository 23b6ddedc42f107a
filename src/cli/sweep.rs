//! `lander sweep`: a grid over two design variables (the paper's Figures 5 and 6 for any site).

use std::process::ExitCode;

use clap::Args;
use serde::Serialize;

use super::args::{DesignArgs, Format};
use super::{CliError, EXIT_OK, print};
use crate::physics::CheckKind;
use crate::sweep::{self, Axis, Sweep, Variable};

/// Arguments of `sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Mission and the design the other variables come from.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Variable along the horizontal axis.
    #[arg(long, value_enum)]
    pub x: Variable,
    /// Variable along the vertical axis.
    #[arg(long, value_enum)]
    pub y: Variable,
    /// Grid size `NX,NY` (1-10000 each, at most 250000 cells in all: memory stays under about
    /// 50 MB). Sphere axes use whole numbers only, at most N of them.
    /// Default per variable: ballast 8 (30 kg apart over the paper's range), plate 9 (0.05 m²),
    /// spheres every whole number, depth 11.
    #[arg(long, value_name = "NX,NY")]
    pub steps: Option<String>,
    /// Range of the x variable `LO..HI`. Default: the mission's search space (depth: half to
    /// one and a half times the site depth).
    #[arg(long, value_name = "LO..HI")]
    pub x_range: Option<String>,
    /// Range of the y variable `LO..HI`. Default as for --x-range.
    #[arg(long, value_name = "LO..HI")]
    pub y_range: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Default step count for a variable's axis (round spacings over the paper's ranges).
fn default_steps(v: Variable) -> usize {
    match v {
        Variable::Ballast => 8,
        Variable::Plate => 9,
        Variable::Spheres => sweep::MAX_STEPS,
        Variable::Depth => 11,
    }
}

fn parse_steps(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "--steps = {}: must be two whole numbers `NX,NY`, each from 1 to {}",
            crate::input::echo(text),
            sweep::MAX_STEPS
        ))
    };
    let (a, b) = text.split_once(',').ok_or_else(bad)?;
    let n = |s: &str| s.trim().parse::<usize>().map_err(|_| bad());
    let (nx, ny) = (n(a)?, n(b)?);
    if !(1..=sweep::MAX_STEPS).contains(&nx) || !(1..=sweep::MAX_STEPS).contains(&ny) {
        return Err(bad());
    }
    if nx * ny > sweep::MAX_CELLS {
        return Err(CliError::Usage(format!(
            "--steps = {text}: {} cells; a sweep has at most {} (NX·NY), so memory stays \
             under about 50 MB",
            nx * ny,
            sweep::MAX_CELLS
        )));
    }
    Ok((nx, ny))
}

fn parse_range(flag: &str, text: &str) -> Result<(f64, f64), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "{flag} = {}: must be `LO..HI` with finite numbers, LO below HI",
            crate::input::echo(text)
        ))
    };
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let n = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    Ok((n(a)?, n(b)?))
}

#[derive(Serialize)]
struct JsonCell {
    x: f64,
    y: f64,
    terminal_velocity_m_s: Option<f64>,
    descent_time_h: Option<f64>,
    subsidence_mm: Option<f64>,
    feasible: bool,
    failed: Vec<&'static str>,
}

#[derive(Serialize)]
struct JsonSweep<'a> {
    mission: &'a str,
    x: &'a Axis,
    y: &'a Axis,
    x_key: &'static str,
    y_key: &'static str,
    base: crate::mission::Design,
    base_depth_m: f64,
    cells: Vec<JsonCell>,
}

fn cells_json(s: &Sweep) -> Vec<JsonCell> {
    let mut out = Vec::with_capacity(s.cells.len());
    for (iy, &y) in s.y.values.iter().enumerate() {
        for (ix, &x) in s.x.values.iter().enumerate() {
            let c = s.cell(ix, iy);
            out.push(JsonCell {
                x,
                y,
                terminal_velocity_m_s: c.terminal_velocity_m_s,
                descent_time_h: c.descent_time_h,
                subsidence_mm: c.subsidence_mm,
                feasible: c.failed.none(),
                failed: c.failed.kinds().map(CheckKind::name).collect(),
            });
        }
    }
    out
}

fn csv_text(s: &Sweep) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        s.x.variable.key(),
        s.y.variable.key(),
        "terminal_velocity_m_s",
        "descent_time_h",
        "subsidence_mm",
        "feasible",
        "failed",
    ])?;
    let o = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for c in cells_json(s) {
        w.write_record([
            c.x.to_string(),
            c.y.to_string(),
            o(c.terminal_velocity_m_s),
            o(c.descent_time_h),
            o(c.subsidence_mm),
            c.feasible.to_string(),
            c.failed.join(";"),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

fn axis_label(v: Variable, value: f64) -> String {
    match v {
        Variable::Ballast => format!("{value:.0}"),
        Variable::Plate => format!("{value:.2}"),
        Variable::Spheres => format!("{value:.0}"),
        Variable::Depth => format!("{value:.0}"),
    }
}

/// One text table of `quantity` ("descent time (h)" or "subsidence (mm)"); failing cells carry
/// the initials of the checks they fail (S sinks, T time, D subsidence).
fn table(
    s: &Sweep,
    title: &str,
    pick: impl Fn(&sweep::Cell) -> Option<f64>,
    decimals: usize,
) -> String {
    let mut out = format!(
        "{title}: rows {} (y), columns {} (x)\n",
        s.y.variable.key(),
        s.x.variable.key()
    );
    let mut header = format!("{:>6}", "");
    for &x in &s.x.values {
        header.push_str(&format!("{:>6} ", axis_label(s.x.variable, x)));
    }
    out.push_str(header.trim_end());
    out.push('\n');
    for (iy, &y) in s.y.values.iter().enumerate() {
        let mut row = format!("{:>6}", axis_label(s.y.variable, y));
        for ix in 0..s.x.values.len() {
            let c = s.cell(ix, iy);
            let value = crate::format::fixed(pick(c), decimals);
            // A lander that does not sink fails everything; "S" says it all.
            let flags: String = if c.failed.has(CheckKind::Sinks) {
                "S".to_string()
            } else {
                c.failed
                    .kinds()
                    .map(|k| {
                        if k == CheckKind::DescentTime {
                            'T'
                        } else {
                            'D'
                        }
                    })
                    .collect()
            };
            row.push_str(&format!("{value:>6}{flags:<1}"));
        }
        out.push_str(row.trim_end());
        out.push('\n');
    }
    out
}

fn text(s: &Sweep, mission: &crate::mission::Mission) -> String {
    let b = &s.base;
    let mut out = format!(
        "{}: sweep of {} × {}\nother variables: {} spheres, ballast {:.1} kg, plate {:.2} m², depth {:.0} m\n\n",
        mission.name,
        s.x.variable.key(),
        s.y.variable.key(),
        b.spheres,
        b.ballast_kg,
        b.plate_area_m2,
        s.base_depth_m
    );
    out.push_str(&table(
        s,
        "Descent time (h, Eq. 11)",
        |c| c.descent_time_h,
        2,
    ));
    out.push('\n');
    out.push_str(&table(s, "Subsidence (mm, Eq. 12)", |c| c.subsidence_mm, 1));
    let feasible = s.cells.iter().filter(|c| c.failed.none()).count();
    out.push_str(&format!(
        "\nMarks: S does not sink, T descent time > {:.2} h, D subsidence > {:.1} mm.\n\
         {feasible} of {} cells pass every check.\n",
        mission.limits.max_descent_time_h,
        mission.limits.max_subsidence_mm,
        s.cells.len()
    ));
    out
}

/// Runs `sweep`.
pub fn run(args: &SweepArgs) -> Result<ExitCode, CliError> {
    let (nx, ny) = match &args.steps {
        Some(t) => parse_steps(t)?,
        None => (default_steps(args.x), default_steps(args.y)),
    };
    let r = args.design.resolve()?;
    let x_range = match &args.x_range {
        Some(t) => parse_range("--x-range", t)?,
        None => args.x.default_range(&r.mission),
    };
    let y_range = match &args.y_range {
        Some(t) => parse_range("--y-range", t)?,
        None => args.y.default_range(&r.mission),
    };
    let usage = |e: sweep::SweepError| CliError::Usage(e.to_string());
    if args.x == args.y {
        return Err(usage(sweep::SweepError::SameVariable(args.x.key())));
    }
    let x = Axis::new("--x", args.x, x_range, nx).map_err(usage)?;
    let y = Axis::new("--y", args.y, y_range, ny).map_err(usage)?;
    let s = sweep::sweep(
        &crate::physics::Model::new(&r.mission),
        &r.design,
        r.depth_m,
        x,
        y,
    )
    .map_err(usage)?;
    let out = match args.format {
        Format::Text => text(&s, &r.mission),
        Format::Csv => csv_text(&s).map_err(|e| CliError::Output(e.to_string()))?,
        Format::Json => {
            let doc = JsonSweep {
                mission: &r.mission.name,
                x: &s.x,
                y: &s.y,
                x_key: s.x.variable.key(),
                y_key: s.y.variable.key(),
                base: s.base,
                base_depth_m: s.base_depth_m,
                cells: cells_json(&s),
            };
            serde_json::to_string_pretty(&doc).map_err(|e| CliError::Output(e.to_string()))? + "\n"
        }
    };
    print(&out);
    Ok(ExitCode::from(EXIT_OK))
}
