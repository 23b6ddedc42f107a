//! `lander optimize`: the Pareto set of descent time against subsidence (NSGA-II), measured
//! against the exact front, with the knee point and the designs nearest a target.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use serde::Serialize;

use super::args::Format;
use super::{CliError, EXIT_CHECK_FAILED, EXIT_OK};
use crate::mission::{self, Mission, validate};
use crate::optimize::front::ExactFront;
use crate::optimize::metrics::{self, Metrics};
use crate::optimize::nsga2::{Progress, Settings};
use crate::optimize::{
    self, OptimizeError, ParetoPoint, ParetoSet, decision, pareto_file, settings_of,
};

/// How many designs are listed for a target.
const TARGET_COUNT: usize = 3;

/// Arguments of `optimize`.
#[derive(Debug, Clone, Args)]
pub struct OptimizeArgs {
    /// Mission file (TOML). Omitted: the embedded default (the paper's lander at the 2021
    /// western-Pacific sea-trial site).
    #[arg(value_name = "MISSION")]
    pub mission: Option<PathBuf>,
    /// Population size (4-100000). Default: the mission's `search.population` (paper: 100).
    #[arg(long, value_name = "P", allow_negative_numbers = true, value_parser = super::values::population)]
    pub population: Option<usize>,
    /// Evaluation budget, initial population included (1-10000000; the largest runs for tens
    /// of seconds in the memory of two populations, about 150 bytes a member). Default: the
    /// mission's `search.evaluations` (paper: 10 000). Progress on standard error.
    #[arg(long, value_name = "E", allow_negative_numbers = true, value_parser = super::values::evaluations)]
    pub evaluations: Option<usize>,
    /// Random seed; the same seed gives the same set on every machine. Default: the mission's
    /// `search.seed`.
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = super::values::seed)]
    pub seed: Option<u64>,
    /// Water depth, m (1-11000). Default: the mission's site depth.
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = super::values::depth)]
    pub depth: Option<f64>,
    /// Write the set to this CSV file (with provenance comments), atomically; nothing is written
    /// when the run fails. `-` writes it to standard output (the summary then goes to
    /// standard error).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,

    /// Use this precomputed Pareto CSV instead of running the optimiser; it must belong to the
    /// mission (name and model fingerprint).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["population", "evaluations", "seed"])]
    pub from: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// List the designs whose descent time is nearest this, h (> 0).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub target_time: Option<f64>,
    /// List the designs whose subsidence is nearest this, mm (> 0).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub target_subsidence: Option<f64>,
    /// Search only the designs the mission's `[inventory]` can build (schema 2): the Pareto set
    /// over the discrete space, exact by enumeration when it is small, NSGA-II when not; each
    /// design with its loading list.
    #[arg(long, conflicts_with = "from")]
    pub buildable: bool,
}

/// One design as printed (the CSV columns).
#[derive(Debug, Clone, Serialize)]
struct Row {
    spheres: u32,
    ballast_kg: f64,
    plate_area_m2: f64,
    terminal_velocity_m_s: f64,
    descent_time_h: f64,
    subsidence_mm: f64,
}

impl From<&ParetoPoint> for Row {
    fn from(p: &ParetoPoint) -> Self {
        Row {
            spheres: p.design.spheres,
            ballast_kg: p.design.ballast_kg,
            plate_area_m2: p.design.plate_area_m2,
            terminal_velocity_m_s: p.terminal_velocity_m_s,
            descent_time_h: p.descent_time_h,
            subsidence_mm: p.subsidence_mm,
        }
    }
}

#[derive(Debug, Serialize)]
struct Target {
    target: f64,
    unit: &'static str,
    nearest: Vec<Row>,
}

#[derive(Debug, Serialize)]
struct FrontSummary {
    t_min_h: f64,
    t_max_h: f64,
    subsidence_at_t_min_mm: f64,
    subsidence_at_t_max_mm: f64,
    segments_h: Vec<(f64, f64)>,
}

#[derive(Debug, Serialize)]
struct Report {
    mission: String,
    mission_file: String,
    model_fingerprint: String,
    depth_m: f64,
    source: String,
    front: Vec<Row>,
    hypervolume: Option<f64>,
    hypervolume_exact: Option<f64>,
    hypervolume_ratio: Option<f64>,
    igd: Option<f64>,
    spread: Option<f64>,
    exact_front: Option<FrontSummary>,
    /// Why there is no exact front, when there is none.
    exact_front_note: Option<String>,
    knee: Option<Row>,
    target_time: Option<Target>,
    target_subsidence: Option<Target>,
    population: usize,
    evaluations: usize,
    seed: u64,
    version: String,
    elapsed_ms: f64,
}

fn positive(flag: &str, value: Option<f64>, unit: &str) -> Result<(), CliError> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(CliError::Usage(format!(
            "{flag} = {v}: must be a finite number > 0 {unit}"
        ))),
        _ => Ok(()),
    }
}

fn summary(front: &ExactFront) -> FrontSummary {
    let ((t0, d0), (t1, d1)) = front.extremes();
    FrontSummary {
        t_min_h: t0,
        t_max_h: t1,
        subsidence_at_t_min_mm: d0,
        subsidence_at_t_max_mm: d1,
        segments_h: front.time_segments_h(),
    }
}

fn row_text(i: usize, p: &ParetoPoint) -> String {
    format!(
        "{i:>4}  {:>7}  {:>10.2}  {:>8.4}  {:>6.4}  {:>6.4}  {:>6.2}\n",
        p.design.spheres,
        p.design.ballast_kg,
        p.design.plate_area_m2,
        p.terminal_velocity_m_s,
        p.descent_time_h,
        p.subsidence_mm
    )
}

const TABLE_HEAD: &str = "   #  spheres  ballast kg  plate m²   v m/s     T h    D mm\n";

fn text(r: &Report, set: &ParetoSet, m: &Mission) -> String {
    let mut s = format!(
        "{} · depth {} m · {} · {} designs\n",
        r.mission,
        r.depth_m,
        r.source,
        set.points.len()
    );
    s.push_str(TABLE_HEAD);
    for (i, p) in set.points.iter().enumerate() {
        s.push_str(&row_text(i + 1, p));
    }
    if let Some(f) = &r.exact_front {
        s.push_str(&format!(
            "exact front: T {:.4}-{:.4} h, D = {}·{}/(3600·T) + {} mm ({:.2}-{:.2} mm)\n",
            f.t_min_h,
            f.t_max_h,
            m.subsidence.slope_mm_per_m_s,
            r.depth_m,
            m.subsidence.intercept_mm,
            f.subsidence_at_t_max_mm,
            f.subsidence_at_t_min_mm
        ));
    }
    if let Some(note) = &r.exact_front_note {
        s.push_str(&format!("exact front: {note}\n"));
    }
    if let (Some(hv), Some(hx), Some(ratio)) =
        (r.hypervolume, r.hypervolume_exact, r.hypervolume_ratio)
    {
        s.push_str(&format!(
            "hypervolume {hv:.5} h·mm of the exact front's {hx:.5} (ratio {ratio:.5}), reference \
             ({} h, {} mm)\n",
            m.limits.max_descent_time_h, m.limits.max_subsidence_mm
        ));
    }
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.5}"));
    s.push_str(&format!(
        "IGD {} · spread {} (normalised objective space)\n",
        opt(r.igd),
        opt(r.spread)
    ));
    let design = |p: &Row| {
        format!(
            "{} spheres, ballast {:.2} kg, plate {:.4} m²: T {:.4} h, D {:.2} mm",
            p.spheres, p.ballast_kg, p.plate_area_m2, p.descent_time_h, p.subsidence_mm
        )
    };
    if let Some(k) = &r.knee {
        s.push_str(&format!("knee point: {}\n", design(k)));
    }
    for t in [&r.target_time, &r.target_subsidence].into_iter().flatten() {
        s.push_str(&format!("nearest {} {}:\n", t.target, t.unit));
        for p in &t.nearest {
            s.push_str(&format!("  {}\n", design(p)));
        }
    }
    s.push_str(&format!(
        "{} evaluations, population {}, seed {}, {:.1} ms\n",
        r.evaluations, r.population, r.seed, r.elapsed_ms
    ));
    s
}

/// Runs `optimize`: exit 0 with a set, 1 when the search space holds no feasible design.
pub fn run(args: &OptimizeArgs) -> Result<ExitCode, CliError> {
    if let Some(path) = &args.out {
        super::output::check_out("--out", path, args.force)?;
    }
    let (mut mission, source) = crate::load::mission(args.mission.as_deref())?;
    let usage = |e: mission::FieldError| CliError::Usage(e.to_string());
    if let Some(d) = args.depth {
        validate::depth("--depth", d).map_err(usage)?;
        mission.site.depth_m = d;
    }
    let settings = settings_for(args, &mission)?;
    if args.buildable {
        let options = super::buildable::BuildableArgs {
            target_time: args.target_time,
            format: args.format,
            out: args.out.as_ref(),
            force: args.force,
        };
        return super::buildable::run(&options, &mission, &source.display_name(), &settings);
    }
    let start = Instant::now();
    let (set, source_text) = match the_set(args, &mission, &settings, &source.display_name())? {
        Ok(found) => found,
        Err(code) => return Ok(code),
    };
    let elapsed_ms = start.elapsed().as_secs_f64() * 1e3;
    let report = report_of(
        args,
        &mission,
        source.display_name(),
        &set,
        source_text,
        elapsed_ms,
    );
    let csv = pareto_file::to_csv(&set);
    let mut to_stderr = false;
    if let Some(path) = &args.out {
        to_stderr = super::output::write_out("--out", path, csv.as_bytes(), args.force)?;
    }
    let out = match args.format {
        Format::Text => text(&report, &set, &mission),
        Format::Json => {
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
                + "\n"
        }
        Format::Csv => csv,
    };
    super::output::summary(&out, to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}

/// The optimiser's settings: the mission's, with the command line's population, evaluations
/// and seed (clap's value parsers hold them within the mission's ranges); also checks the
/// targets.
fn settings_for(args: &OptimizeArgs, mission: &Mission) -> Result<Settings, CliError> {
    let mut settings: Settings = settings_of(mission);
    if let Some(p) = args.population {
        settings.population = p;
    }
    if let Some(e) = args.evaluations {
        settings.evaluations = e;
    }
    if let Some(s) = args.seed {
        settings.seed = s;
    }
    positive("--target-time", args.target_time, "h")?;
    positive("--target-subsidence", args.target_subsidence, "mm")?;
    Ok(settings)
}

/// The Pareto set and where it came from (`--from FILE` or a fresh NSGA-II run with its
/// progress on standard error); `Err(exit code)` when no design is feasible (the least
/// violation said on standard error, exit 1).
fn the_set(
    args: &OptimizeArgs,
    mission: &Mission,
    settings: &Settings,
    mission_name: &str,
) -> Result<Result<(ParetoSet, String), ExitCode>, CliError> {
    if let Some(path) = &args.from {
        let set = pareto_file::load(path, mission).map_err(|e| CliError::Usage(e.to_string()))?;
        return Ok(Ok((set, format!("set from {}", path.display()))));
    }
    let meter = crate::messages::Progress::new("optimize: evaluations");
    let result = optimize::optimize(mission, settings, |p: Progress| {
        meter.tick_with(p.evaluations, p.budget, || {
            format!("generation {}", p.generation)
        });
    });
    meter.finish();
    match result {
        Ok(set) => {
            let from = format!(
                "NSGA-II {} × {}, seed {}",
                settings.population, settings.evaluations, settings.seed
            );
            Ok(Ok((set, from)))
        }
        Err(OptimizeError::Infeasible(least)) => {
            crate::messages::error(format!("{mission_name}: {least}"));
            Ok(Err(ExitCode::from(EXIT_CHECK_FAILED)))
        }
        Err(OptimizeError::Settings(e)) => Err(CliError::Usage(format!("{mission_name}: {e}"))),
    }
}

/// The report of a set: its rows, its measure against the exact front (when the mission has
/// one), the knee and the designs nearest the targets, and its provenance.
fn report_of(
    args: &OptimizeArgs,
    mission: &Mission,
    mission_file: String,
    set: &ParetoSet,
    source: String,
    elapsed_ms: f64,
) -> Report {
    let exact_result = ExactFront::of(mission);
    let exact_front_note = exact_result.as_ref().err().map(ToString::to_string);
    let exact = exact_result.ok();
    let reference = (
        mission.limits.max_descent_time_h,
        mission.limits.max_subsidence_mm,
    );
    let measured: Option<Metrics> = exact
        .as_ref()
        .map(|f| metrics::measure(&set.points, f, reference));
    let pick = |idx: Vec<usize>| idx.iter().map(|&i| Row::from(&set.points[i])).collect();
    Report {
        mission: mission.name.clone(),
        mission_file,
        model_fingerprint: set.provenance.model_fingerprint.clone(),
        depth_m: mission.site.depth_m,
        source,
        front: set.points.iter().map(Row::from).collect(),
        hypervolume: measured.map(|m| m.hypervolume),
        hypervolume_exact: measured.map(|m| m.hypervolume_exact),
        hypervolume_ratio: measured.map(|m| m.hypervolume_ratio),
        igd: measured.and_then(|m| m.igd),
        spread: measured.and_then(|m| m.spread),
        exact_front: exact.as_ref().map(summary),
        exact_front_note,
        knee: decision::knee(&set.points).map(|i| Row::from(&set.points[i])),
        target_time: args.target_time.map(|t| Target {
            target: t,
            unit: "h",
            nearest: pick(decision::nearest_time(&set.points, t, TARGET_COUNT)),
        }),
        target_subsidence: args.target_subsidence.map(|t| Target {
            target: t,
            unit: "mm",
            nearest: pick(decision::nearest_subsidence(&set.points, t, TARGET_COUNT)),
        }),
        population: set.provenance.population,
        evaluations: set.provenance.evaluations,
        seed: set.provenance.seed,
        version: set.provenance.version.clone(),
        elapsed_ms,
    }
}
