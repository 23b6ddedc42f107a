//! What follows from the design: everything the screen shows, computed in one place
//! ([`App::recompute`]) from the mission's design and depth, the model in use, the dive logs,
//! the Pareto set and the map's resolution.

use super::figures::{Caches, Figures};
use super::state::{
    App, BodyView, Coefficients, Derived, DesignMap, MapQuantity, ModelChoice, ParetoSet, Screen,
    Series, trim_number,
};
use crate::divelog::DiveLog;
use crate::mission::{Design, Mission};
use crate::optimize::ParetoPoint;
use crate::physics;

impl DesignMap {
    /// Sweeps `mission` (its design's sphere count, the site depth) over its search space's
    /// ballast and plate ranges on an `nx` × `ny` grid.
    pub fn new(
        mission: &Mission,
        pareto: Option<&ParetoSet>,
        quantity: MapQuantity,
        (nx, ny): (usize, usize),
    ) -> Result<DesignMap, String> {
        use crate::sweep::{self, Axis, Variable};
        let clamp = |n: usize| n.clamp(1, sweep::MAX_STEPS);
        let xr = Variable::Ballast.default_range(mission);
        let yr = Variable::Plate.default_range(mission);
        let x = Axis::new("x", Variable::Ballast, xr, clamp(nx)).map_err(|e| e.to_string())?;
        let y = Axis::new("y", Variable::Plate, yr, clamp(ny)).map_err(|e| e.to_string())?;
        let design = mission.design;
        let sweep = sweep::sweep(
            &physics::Model::new(mission),
            &design,
            mission.site.depth_m,
            x,
            y,
        )
        .map_err(|e| e.to_string())?;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in sweep
            .cells
            .iter()
            .filter(|c| c.failed.none())
            .filter_map(|c| quantity.of(c))
        {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            // Nothing feasible: bands over every value there is.
            for v in sweep.cells.iter().filter_map(|c| quantity.of(c)) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 0.0);
        }
        let edges = std::array::from_fn(|k| lo + (hi - lo) * k as f64 / 4.0);
        let cell_of = |d: &Design| {
            let at = |v: f64, (a, b): (f64, f64), n: usize| {
                if !(a..=b).contains(&v) {
                    return None;
                }
                let t = if b > a { (v - a) / (b - a) } else { 0.0 };
                Some(((t * (n.saturating_sub(1)) as f64).round() as usize).min(n - 1))
            };
            Some((
                at(d.ballast_kg, xr, sweep.x.values.len())?,
                at(d.plate_area_m2, yr, sweep.y.values.len())?,
            ))
        };
        let mark = cell_of(&design);
        let mut pareto_cells: Vec<(usize, usize)> = pareto
            .map(|p| {
                p.points
                    .iter()
                    .filter(|q| q.design.spheres == design.spheres)
                    .filter_map(|q| cell_of(&q.design))
                    .collect()
            })
            .unwrap_or_default();
        pareto_cells.sort_unstable();
        pareto_cells.dedup();
        Ok(DesignMap {
            sweep,
            quantity,
            edges,
            mark,
            pareto_cells,
        })
    }

    /// The band (0 to 3) of `value`.
    pub fn band(&self, value: f64) -> usize {
        (1..4).filter(|&k| value >= self.edges[k]).count()
    }
}

impl App {
    /// Provides the Pareto set computed for water depth `depth_m`: this is where the shipped or
    /// a recomputed set is plugged in. The points are sorted by descent time and the cursor put
    /// on the point nearest the current design.
    pub fn set_pareto(&mut self, mut points: Vec<ParetoPoint>, depth_m: f64) {
        points.retain(|p| p.descent_time_h.is_finite() && p.subsidence_mm.is_finite());
        points.sort_by(|a, b| a.descent_time_h.total_cmp(&b.descent_time_h));
        self.pareto = Some(ParetoSet {
            points,
            depth_m,
            model: self.model,
        });
        self.recompute();
        self.pareto_cursor = self.nearest_pareto_point().unwrap_or(0);
    }

    pub(super) fn nearest_pareto_point(&self) -> Option<usize> {
        let set = self.pareto.as_ref()?;
        let (t, _) = self.derived.current_point?;
        set.points
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1.descent_time_h - t)
                    .abs()
                    .total_cmp(&(b.1.descent_time_h - t).abs())
            })
            .map(|(i, _)| i)
    }

    /// Recomputes everything shown from the mission: the assessment, the descent series, the
    /// flags, the Pareto overlay and the modified mark. The only place derived state is set.
    pub fn recompute(&mut self) {
        self.model_mission.design = self.mission.design;
        self.model_mission.site.depth_m = self.mission.site.depth_m;
        // The logged dive's RMS changes only with the model: kept from the last recompute
        // unless the model was switched.
        let (log_rms_m, log_miss) = if self.derived.coefficients == self.coefficients {
            (
                std::mem::take(&mut self.derived.log_rms_m),
                self.derived.log_miss.take(),
            )
        } else {
            (
                Self::log_rms(&self.model_mission, &self.logs, self.logged),
                Self::log_miss(&self.model_mission, &self.logs, self.logged),
            )
        };
        self.derived = Self::derive(
            (&self.model_mission, &mut self.caches),
            &self.logs,
            self.pareto.as_ref(),
            self.saved,
            (log_rms_m, log_miss, self.logged),
            (self.model, self.coefficients),
            (self.view == BodyView::Map).then_some((self.map_quantity, self.screen.map_grid)),
        );
    }

    /// Tells the app the terminal's size as the view measured it (`view::screen`, at start
    /// and on every resize): the design map's resolution follows it.
    pub fn set_screen(&mut self, screen: Screen) {
        if screen.fits {
            self.small_quit_armed = false;
        }
        if self.screen != screen {
            let regrid = self.screen.map_grid != screen.map_grid;
            self.screen = screen;
            if regrid && self.view == BodyView::Map {
                self.recompute();
            }
        }
    }

    /// Per dive log, the RMS depth error at its fixes of `mission`'s model for the logged dive
    /// (`logged` design and depth), m. Simulated through the mission's water column (as the
    /// curve is), so the figure belongs to the model drawn; for the paper's water it is
    /// `calibrate::log_rms_m`'s.
    pub(super) fn log_rms(mission: &Mission, logs: &[DiveLog], logged: (Design, f64)) -> Vec<f64> {
        if logs.is_empty() {
            return Vec::new();
        }
        use crate::calibrate::compare::{MODEL_SAMPLE_INTERVAL_S, depth_at_m, rms};
        let flown = physics::simulate(
            &physics::Model::new(mission),
            &logged.0,
            logged.1,
            MODEL_SAMPLE_INTERVAL_S,
        );
        logs.iter()
            .map(|log| {
                rms(log
                    .points
                    .iter()
                    .map(|p| depth_at_m(&flown.samples, p.t_s) - p.depth_m))
            })
            .collect()
    }

    /// Whether `mission`'s model misses one of `logs` for the logged dive (`logged` design and
    /// depth, where a log does not state its own) by more than 10 % in landing time.
    pub(super) fn log_miss(
        mission: &Mission,
        logs: &[DiveLog],
        logged: (Design, f64),
    ) -> Option<crate::calibrate::miss::LogMiss> {
        if logs.is_empty() {
            return None;
        }
        let mut flown = mission.clone();
        flown.design = logged.0;
        flown.site.depth_m = logged.1;
        crate::calibrate::miss::check(&flown, logs)
    }

    /// Everything shown, from `mission` (the file's mission with the chosen model's
    /// coefficients); the per-design figures come from `caches` when this design was seen
    /// under this model before.
    pub(super) fn derive(
        (mission, caches): (&Mission, &mut Caches),
        logs: &[DiveLog],
        pareto: Option<&ParetoSet>,
        saved: (Design, f64),
        (log_rms_m, log_miss, logged): (
            Vec<f64>,
            Option<crate::calibrate::miss::LogMiss>,
            (Design, f64),
        ),
        (model, coefficients): (ModelChoice, Coefficients),
        map: Option<(MapQuantity, (usize, usize))>,
    ) -> Derived {
        let design = mission.design;
        let depth_m = mission.site.depth_m;
        let Figures {
            assessment,
            sample_interval_s,
            descent,
            depth_series,
            velocity_series,
            plan,
            monte_carlo,
            band,
        } = caches.figures(mission).clone();
        let (log_depth, log_velocity) = log_series(logs);
        let calibrated = log_miss
            .as_ref()
            .and_then(|m| caches.calibrated(m, &design, depth_m, sample_interval_s));
        // The logged dive is the log's own where its `# dive:` line says so.
        let logged = log_miss
            .as_ref()
            .map_or(logged, |m| (m.log_design, m.log_depth_m));
        let t_end = depth_series
            .iter()
            .chain(&log_depth)
            .chain(&band.1)
            .map(|p| p.0)
            .fold(0.0_f64, f64::max);
        let t_max_min = if t_end > 0.0 { t_end * 1.05 } else { 1.0 };
        let v_end = velocity_series
            .iter()
            .chain(&log_velocity)
            .map(|p| p.1)
            .fold(0.0_f64, f64::max);
        let v_max_m_s = if v_end > 0.0 { v_end * 1.15 } else { 1.0 };

        let (notes, flags) = search_notes(mission, &design);

        let current_point = match (
            assessment.steady.descent_time_h,
            assessment.steady.subsidence_mm,
        ) {
            (Some(t), Some(d)) => Some((t, d)),
            _ => None,
        };
        let front = pareto.map_or_else(Vec::new, |p| {
            p.points
                .iter()
                .map(|q| (q.descent_time_h, q.subsidence_mm))
                .collect()
        });
        Derived {
            modified: (design, depth_m) != saved,
            pareto_stale: pareto.is_some_and(|p| p.depth_m != depth_m || p.model != model),
            assessment,
            descent,
            sample_interval_s,
            depth_series,
            velocity_series,
            log_depth,
            log_velocity,
            log_rms_m,
            log_miss,
            calibrated,
            on_log_dive: (design, depth_m) == logged,
            logged,
            model_label: coefficients.label(),
            coefficients,
            map: map.map(|(quantity, dims)| DesignMap::new(mission, pareto, quantity, dims)),
            plan,
            monte_carlo,
            band,
            t_max_min,
            v_max_m_s,
            flags,
            notes,
            front,
            current_point,
        }
    }
}

/// The notes and per-field flags (`search`, `fit`) of a design outside the search space or
/// the drag fit; flags in the design pane's field order (depth, spheres, ballast, plate).
fn search_notes(mission: &Mission, design: &Design) -> (Vec<String>, [Option<&'static str>; 4]) {
    let s = &mission.search;
    let fit = (mission.drag.plate_fit_min_m2, mission.drag.plate_fit_max_m2);
    let spheres_ok = (s.spheres_min..=s.spheres_max).contains(&design.spheres);
    let ballast_ok = (s.ballast_min_kg..=s.ballast_max_kg).contains(&design.ballast_kg);
    let plate_in_search =
        (s.plate_area_min_m2..=s.plate_area_max_m2).contains(&design.plate_area_m2);
    let plate_in_fit = physics::lander::plate_area_in_fit(mission, design.plate_area_m2);
    let mut notes = Vec::new();
    if !spheres_ok {
        notes.push(format!(
            "spheres {} outside the search space {}–{}",
            design.spheres, s.spheres_min, s.spheres_max
        ));
    }
    if !ballast_ok {
        notes.push(format!(
            "ballast {} kg outside the search space {}–{} kg",
            trim_number(design.ballast_kg, 1, 3),
            s.ballast_min_kg,
            s.ballast_max_kg
        ));
    }
    if !plate_in_search {
        notes.push(format!(
            "plate {} m² outside the search space {}–{} m²",
            trim_number(design.plate_area_m2, 2, 4),
            s.plate_area_min_m2,
            s.plate_area_max_m2
        ));
    }
    if !plate_in_fit {
        notes.push(format!(
            "plate {} m² outside the drag fit {}–{} m²: drag extrapolated (Eq. 9)",
            trim_number(design.plate_area_m2, 2, 4),
            fit.0,
            fit.1
        ));
    }
    let plate_flag = match (plate_in_search, plate_in_fit) {
        (true, true) => None,
        (false, true) => Some("search"),
        (true, false) => Some("fit"),
        (false, false) => Some("search, fit"),
    };
    let flags = [
        None,
        (!spheres_ok).then_some("search"),
        (!ballast_ok).then_some("search"),
        plate_flag,
    ];
    (notes, flags)
}

/// The logs' fixes as chart points: depth (min, −m) and the velocity between fixes (min, m/s).
fn log_series(logs: &[DiveLog]) -> (Series, Series) {
    let mut log_depth = Vec::new();
    let mut log_velocity = Vec::new();
    for log in logs {
        log_depth.extend(log.points.iter().map(|p| (p.t_s / 60.0, -p.depth_m)));
        log_velocity.extend(log.points.windows(2).map(|w| {
            let dt = w[1].t_s - w[0].t_s;
            (
                (w[0].t_s + w[1].t_s) / 120.0,
                (w[1].depth_m - w[0].depth_m) / dt,
            )
        }));
    }
    (log_depth, log_velocity)
}
