//! One station of a cruise: the buildable Pareto set at its depth from what is left on deck,
//! the design chosen from it (or the one its dive log states), the whole dive, the checks, the
//! Monte Carlo, and where to drop it and where it surfaces.

use super::{StationPlan, clock};
use crate::deck::budget::Budget;
use crate::deck::checks;
use crate::deck::inventory::{self, Inventory, Loading, Stock};
use crate::deck::pareto::{self, BuildablePoint, Context};
use crate::deck::stations::Station;
use crate::divelog::DiveLog;
use crate::mission::Design;
use crate::montecarlo;
use crate::physics::drift::Offset;
use crate::physics::{self, Model};
use crate::plan;

/// The loading that builds `design` from `stock`, if it can.
fn loading_in_stock(
    inv: &Inventory,
    stock: &Stock,
    search: &crate::mission::schema::SearchSpace,
    design: &Design,
) -> Option<Loading> {
    let space = inventory::space(inv, stock, search).ok()??;
    if !space.spheres.contains(&design.spheres) {
        return None;
    }
    let o = space.options.iter().position(|&(p, s)| {
        space.plate_areas_m2[p] == design.plate_area_m2
            && (space.plate_masses_kg[p] + space.stacks[s].mass_kg - design.ballast_kg).abs() < 1e-6
    })?;
    Some(space.build(design.spheres, o).loading)
}

/// The design and loading of station `s`: the one chosen from its buildable Pareto set, or,
/// with a dive log, the design the log states. Returns the point, the size of the Pareto set
/// and the warnings of why it cannot be loaded.
fn choose_point(
    ctx: &Context<'_>,
    stock: &Stock,
    s: &Station,
    log: Option<&DiveLog>,
) -> (Option<BuildablePoint>, usize, Vec<String>) {
    let mut warnings = Vec::new();
    let set = match pareto::pareto(ctx, stock) {
        Ok(set) => Some(set),
        Err(e) => {
            warnings.push(format!("cannot load: {e}"));
            None
        }
    };
    let chosen = set.as_ref().and_then(|set| {
        pareto::choose(set, s.target_descent_time_h).map(|i| set.points[i].clone())
    });
    let designs = set.as_ref().map_or(0, |x| x.points.len());
    if log.is_none() && set.as_ref().is_some_and(|x| x.points.is_empty()) {
        warnings.push(
            "cannot load: no design the deck has left passes every check at this depth".into(),
        );
    }
    match log {
        Some(log) => (
            Some(dived_point(ctx, stock, s, log, chosen)),
            designs,
            warnings,
        ),
        None => (chosen, designs, warnings),
    }
}

/// The point of a dived station: the design its log states, the planned one where it is
/// silent, with the loading that builds it from `stock` (no plate: pieces the inventory does
/// not list).
fn dived_point(
    ctx: &Context<'_>,
    stock: &Stock,
    s: &Station,
    log: &DiveLog,
    chosen: Option<BuildablePoint>,
) -> BuildablePoint {
    let (model, inv) = (ctx.model, ctx.inventory);
    let m = model.mission();
    let planned = chosen.as_ref().map_or(m.design, |p| p.point.design);
    let design = log.dive.apply(&planned);
    let loading = loading_in_stock(inv, stock, &m.search, &design)
        .or_else(|| {
            chosen
                .as_ref()
                .map(|p| p.loading.clone())
                .filter(|_| design == planned)
        })
        .unwrap_or(Loading {
            spheres: design.spheres,
            plate: usize::MAX,
            weights: vec![0; inv.weights.len()],
        });
    let ([t, d], _) = ctx.evaluate(&design);
    let v = physics::steady(model, &design, s.depth_m)
        .terminal_velocity_m_s
        .unwrap_or(0.0);
    BuildablePoint {
        point: crate::optimize::ParetoPoint {
            design,
            terminal_velocity_m_s: v,
            descent_time_h: t,
            subsidence_mm: d,
        },
        loading,
    }
}

/// A station's plan before its design is known: its position and depth, the depth ratings
/// and the warnings so far, no dive and no ship times.
fn unplanned(
    m: &crate::mission::Mission,
    s: &Station,
    ratings: Vec<checks::DeckCheck>,
) -> StationPlan {
    StationPlan {
        name: s.name.clone(),
        latitude_deg: s.latitude_deg,
        longitude_deg: s.longitude_deg,
        depth_m: s.depth_m,
        design: None,
        point: None,
        pareto_designs: 0,
        loading: Vec::new(),
        plan: None,
        assessment: None,
        deck_checks: ratings,
        descent_time_h: None,
        bottom_time_h: s.bottom_time_h.or(m.ascent.release_after_h),
        ascent_time_h: None,
        surfacing_time_h: None,
        drift_m: None,
        landing_drift_m: None,
        drop_latitude_deg: None,
        drop_longitude_deg: None,
        surface_latitude_deg: None,
        surface_longitude_deg: None,
        all_checks_pass: false,
        monte_carlo: None,
        transit_nm: 0.0,
        transit_h: 0.0,
        arrive_at_h: 0.0,
        drop_at_h: 0.0,
        surfaced_at_h: None,
        depart_at_h: None,
        drop_utc: None,
        dived: false,
        calibrated_from: Vec::new(),
        drag_scale: m.drag.scale,
        warnings: Vec::new(),
    }
}

/// Plans station `s` with `model` from what is left on deck (`stock`), or with the design of
/// its dive log.
pub(super) fn plan_station(
    model: &Model,
    b: &Budget,
    inv: &Inventory,
    stock: &Stock,
    s: &Station,
    log: Option<&DiveLog>,
) -> StationPlan {
    let m = model.mission();
    let swl = m.ship.map(|x| x.safe_working_load_kg);
    let ctx = Context::new(model, b, inv, swl, s.depth_m);
    let (chosen, designs, warnings) = choose_point(&ctx, stock, s, log);
    let ratings = checks::depth_ratings(b, s.depth_m, crate::deck::safety_factor(m));
    let mut base = unplanned(m, s, ratings.clone());
    base.pareto_designs = designs;
    base.dived = log.is_some();
    base.warnings = warnings;
    for r in ratings.iter().filter(|r| !r.pass) {
        base.warnings.push(format!(
            "{} {:.0} m is below the site depth × safety factor {:.0} m",
            r.name, r.value, r.limit
        ));
    }
    let Some(point) = chosen else {
        return base;
    };
    dive_station(&mut base, model, b, inv, s, point);
    base
}

/// Fills `base` with the dive of `point` at station `s`: the whole dive, every check, the
/// loading list, and the drop and surfacing points (the Monte Carlo comes after the last
/// station, [`super::Voyage::monte_carlo`]).
fn dive_station(
    base: &mut StationPlan,
    model: &Model,
    b: &Budget,
    inv: &Inventory,
    s: &Station,
    point: BuildablePoint,
) {
    let m = model.mission();
    let swl = m.ship.map(|x| x.safe_working_load_kg);
    let design = point.point.design;
    let grid = model.grid(s.depth_m);
    let dive = plan::plan_on(model, &design, &grid, base.bottom_time_h);
    let assessment = physics::assess(model, &design, s.depth_m);
    let deck = checks::all(m, b, &design, s.depth_m, crate::deck::safety_factor(m), swl);
    let surfacing = dive.surfacing_time_h(None);
    base.all_checks_pass =
        assessment.feasible() && dive.ascent.rises() && deck.iter().all(|c| c.pass);
    base.design = Some(design);
    base.loading = if point.loading.plate == usize::MAX {
        Vec::new()
    } else {
        point.loading.lines(inv, &b.parts[b.sphere].name)
    };
    base.descent_time_h = dive.landing_time_h();
    base.ascent_time_h = dive.ascent.time_h;
    base.surfacing_time_h = surfacing;
    // Drop upstream by the descent's drift so that it lands on the station.
    let landing = dive.drift.map_or(Offset::default(), |d| d.landing);
    let (drop_lat, drop_lon) = clock::moved(
        s.latitude_deg,
        s.longitude_deg,
        &Offset {
            east_m: -landing.east_m,
            north_m: -landing.north_m,
        },
    );
    base.drop_latitude_deg = Some(drop_lat);
    base.drop_longitude_deg = Some(drop_lon);
    base.landing_drift_m = dive.drift.map(|d| d.landing.distance_m());
    if let Some(up) = dive.drift.and_then(|d| d.surfacing_from_drop()) {
        let (lat, lon) = clock::moved(drop_lat, drop_lon, &up);
        base.surface_latitude_deg = Some(lat);
        base.surface_longitude_deg = Some(lon);
        base.drift_m = Some(up.distance_m());
    } else if dive.drift.is_none() && dive.ascent.rises() {
        base.surface_latitude_deg = Some(s.latitude_deg);
        base.surface_longitude_deg = Some(s.longitude_deg);
    }
    base.deck_checks = deck;
    base.assessment = Some(assessment);
    base.plan = Some(dive);
    base.point = Some(point);
}

impl super::Voyage<'_> {
    /// The Monte Carlo of every station with a design, once every station is planned: one
    /// run for all the stations of one design and model, read off at each one's depth
    /// ([`montecarlo::shared`]; the same figures as a run per station, to the quadrature).
    pub(super) fn monte_carlo(&mut self) {
        if self.options.samples == 0 {
            return;
        }
        let o = montecarlo::Options {
            samples: self.options.samples,
            seed: self.options.seed,
            threads: self.options.threads,
        };
        let planned: Vec<usize> = (0..self.out.len())
            .filter(|&i| self.out[i].design.is_some())
            .collect();
        let requests: Vec<montecarlo::shared::Request<'_>> = planned
            .iter()
            .filter_map(|&i| {
                Some(montecarlo::shared::Request {
                    model: &self.learned[self.station_model[i]].model,
                    design: self.out[i].design?,
                    depth_m: self.out[i].depth_m,
                })
            })
            .collect();
        if let Ok(runs) = montecarlo::shared::run_many(&requests, &o) {
            for (i, mc) in planned.into_iter().zip(runs) {
                self.out[i].monte_carlo = Some(mc);
            }
        }
    }
}
