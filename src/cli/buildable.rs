//! `lander optimize --buildable`: the Pareto set of the designs the deck can build, each with
//! its loading list.

use std::process::ExitCode;

use super::args::Format;
use super::{CliError, EXIT_CHECK_FAILED, EXIT_OK};
use crate::deck::{self, budget, pareto};
use crate::mission::Mission;
use crate::optimize::nsga2::Settings;
use crate::physics::Model;

/// The options of `lander optimize` the buildable search reads.
#[derive(Debug, Clone, Copy)]
pub struct BuildableArgs<'a> {
    /// `--target-time`, h: also report the buildable design nearest to it.
    pub target_time: Option<f64>,
    /// `--format`.
    pub format: Format,
    /// `--out`: where the CSV of the set goes.
    pub out: Option<&'a std::path::PathBuf>,
    /// `--force`: replace a read-only `--out`.
    pub force: bool,
}

/// Runs the buildable search on `mission` (its site depth already overridden by `--depth`).
pub fn run(
    args: &BuildableArgs<'_>,
    mission: &Mission,
    file: &str,
    settings: &Settings,
) -> Result<ExitCode, CliError> {
    let b = budget::check(&mission.components).map_err(|e| {
        CliError::Usage(format!(
            "{file}: --buildable needs a buoyancy budget ([[component]], schema 2): {e}"
        ))
    })?;
    let inv = mission.inventory.as_ref().ok_or_else(|| {
        CliError::Usage(format!("{file}: --buildable needs an [inventory] table"))
    })?;
    let stock = inv.check().map_err(|e| CliError::Usage(e.to_string()))?;
    let mut m = mission.clone();
    m.search.population = settings.population;
    m.search.evaluations = settings.evaluations;
    m.search.seed = settings.seed;
    let model = Model::new(&m);
    let ctx = pareto::Context::new(
        &model,
        &b,
        inv,
        m.ship.map(|s| s.safe_working_load_kg),
        m.site.depth_m,
    );
    let set = pareto::pareto(&ctx, &stock).map_err(|e| CliError::Usage(format!("{file}: {e}")))?;
    let knee = pareto::choose(&set, None);
    let target = args.target_time.and_then(|t| pareto::choose(&set, Some(t)));
    let sphere = &b.parts[b.sphere].name;
    let view = View {
        mission: &m,
        set: &set,
        inv,
        sphere,
        knee,
        target,
        target_time: args.target_time,
    };
    let text = match args.format {
        Format::Json => json(&view)?,
        Format::Csv => csv(&set, inv, sphere).map_err(|e| CliError::Output(e.to_string()))?,
        Format::Text => text(&view),
    };
    let mut to_stderr = false;
    if let Some(out) = args.out {
        let body = csv(&set, inv, sphere).map_err(|e| CliError::Output(e.to_string()))?;
        to_stderr = super::output::write_out("--out", out, body.as_bytes(), args.force)?;
    }
    super::output::summary(&text, to_stderr);
    Ok(ExitCode::from(if set.points.is_empty() {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    }))
}

/// What the buildable search found, as the outputs show it.
struct View<'a> {
    /// The mission with the command line's settings.
    mission: &'a Mission,
    /// The buildable Pareto set.
    set: &'a pareto::BuildableSet,
    /// The inventory the designs are built from.
    inv: &'a deck::inventory::Inventory,
    /// The sphere's name in the budget.
    sphere: &'a str,
    /// The knee point's index in the set.
    knee: Option<usize>,
    /// The index of the design nearest `--target-time`.
    target: Option<usize>,
    /// `--target-time`, h.
    target_time: Option<f64>,
}

/// The set as JSON: every design with its loading list, the knee and the target's design.
fn json(v: &View<'_>) -> Result<String, CliError> {
    let j = serde_json::json!({
        "mission": v.mission.name,
        "depth_m": v.mission.site.depth_m,
        "method": v.set.method,
        "buildable_designs": v.set.designs,
        "knee": v.knee,
        "nearest_target_time": v.target,
        "points": v.set.points.iter().map(|p| serde_json::json!({
            "spheres": p.point.design.spheres,
            "ballast_kg": p.point.design.ballast_kg,
            "plate_area_m2": p.point.design.plate_area_m2,
            "terminal_velocity_m_s": p.point.terminal_velocity_m_s,
            "descent_time_h": p.point.descent_time_h,
            "subsidence_mm": p.point.subsidence_mm,
            "loading": p.loading.lines(v.inv, v.sphere),
        })).collect::<Vec<_>>(),
    });
    Ok(serde_json::to_string_pretty(&j).map_err(|e| CliError::Output(e.to_string()))? + "\n")
}

/// The set as text: one row a design with its pieces, the knee and the target, and their
/// loading lists.
fn text(v: &View<'_>) -> String {
    let mut o = format!(
        "Buildable Pareto set: {} · {:.0} m · {} designs ({}, {} buildable)\n",
        v.mission.name,
        v.mission.site.depth_m,
        v.set.points.len(),
        match v.set.method {
            pareto::Method::Exact => "exact by enumeration",
            pareto::Method::Nsga2 => "NSGA-II",
        },
        v.set.designs
    );
    o.push_str("mark       N  ballast kg  plate m²  T h    D mm   loading\n");
    for (i, p) in v.set.points.iter().enumerate() {
        let mark = match (Some(i) == v.knee, Some(i) == v.target) {
            (true, true) => "knee,tgt",
            (true, false) => "knee",
            (false, true) => "target",
            (false, false) => "",
        };
        let pieces: Vec<String> = p
            .loading
            .lines(v.inv, v.sphere)
            .iter()
            .skip(1)
            .map(|l| format!("{}×{}", l.count, l.item))
            .collect();
        o.push_str(&format!(
            "{mark:<8}  {:>2}  {:>10.1}  {:>8.2}  {:.3}  {:>5.2}  {}\n",
            p.point.design.spheres,
            p.point.design.ballast_kg,
            p.point.design.plate_area_m2,
            p.point.descent_time_h,
            p.point.subsidence_mm,
            pieces.join(", ")
        ));
    }
    let summary = |i: usize| {
        let p = &v.set.points[i].point;
        format!(
            "{} spheres, ballast {:.1} kg, plate {:.2} m²: T {:.3} h, D {:.2} mm",
            p.design.spheres,
            p.design.ballast_kg,
            p.design.plate_area_m2,
            p.descent_time_h,
            p.subsidence_mm
        )
    };
    o.push('\n');
    if let Some(k) = v.knee {
        o.push_str(&format!("knee point: {}\n", summary(k)));
    }
    if let (Some(t), Some(i)) = (v.target_time, v.target) {
        o.push_str(&format!("nearest {t} h: {}\n", summary(i)));
    } else if let Some(t) = v.target_time {
        o.push_str(&format!("nearest {t} h: no buildable design\n"));
    }
    let mut lists = Vec::new();
    lists.extend(v.knee.map(|k| ("Knee design loading list", k)));
    lists.extend(
        v.target
            .filter(|&t| Some(t) != v.knee)
            .map(|t| ("Target design loading list", t)),
    );
    for (title, i) in lists {
        o.push_str(&format!("\n{title}\n"));
        for l in deck::loading_lines(&v.set.points[i].loading.lines(v.inv, v.sphere)) {
            o.push_str(&l);
            o.push('\n');
        }
    }
    o
}

fn csv(
    set: &pareto::BuildableSet,
    inv: &deck::inventory::Inventory,
    sphere: &str,
) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "spheres",
        "ballast_kg",
        "plate_area_m2",
        "terminal_velocity_m_s",
        "descent_time_h",
        "subsidence_mm",
        "loading",
    ])?;
    for p in &set.points {
        let l: Vec<String> = p
            .loading
            .lines(inv, sphere)
            .iter()
            .map(|l| format!("{} x {}", l.count, l.item))
            .collect();
        w.write_record([
            p.point.design.spheres.to_string(),
            p.point.design.ballast_kg.to_string(),
            p.point.design.plate_area_m2.to_string(),
            p.point.terminal_velocity_m_s.to_string(),
            p.point.descent_time_h.to_string(),
            p.point.subsidence_mm.to_string(),
            l.join("; "),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
