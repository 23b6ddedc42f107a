//! The cruise: a list of stations planned one after the other with what is on deck. Pure.
//!
//! For each station, in order: the buildable Pareto set at its depth from what is left on deck
//! ([`super::pareto`]), the design chosen from it (the one nearest the station's target descent
//! time, else the knee), its loading list, the whole dive ([`crate::plan`]: descent, bottom
//! time, ascent, surfacing, drift), every check (the paper's three, the ascent and the deck's),
//! and the Monte Carlo's failure probabilities over the mission's `[uncertainty]`. Unless the
//! inventory says the weights are recovered, the chosen weight stack stays on the seabed and is
//! taken off the stock; a station the remaining stock cannot load gets a warning (and no
//! design), and the cruise's [`Shortfall`] says which pieces would let every station be loaded.
//!
//! The ship's clock starts at the first station: on each station half the `[ship]
//! station_overhead_h` goes to deployment before the drop and half to recovery after the
//! surfacing; between stations the ship steams from where the lander surfaced to the next drop
//! point along the great circle at `[ship] speed_kn`.
//!
//! With a current profile the lander lands downstream of where it is dropped: each station's
//! drop point is put upstream by the descent's drift, so the lander lands on the station, and
//! the surfacing point follows from the ascent's drift.
//!
//! With dive logs of stations already dived ([`plan_cruise_with_dives`]), each later station is
//! planned with the drag scale calibrated on every log so far ([`crate::calibrate`], the
//! multi-dive fit), and a dived station uses the design its log states (else the planned one)
//! and takes that loading out of the stock.

mod clock;
pub mod json;
pub mod route;
mod shortfall;
mod station;

use serde::Serialize;

pub use clock::{moved, parse_utc, utc_text};
pub use route::{Order, Route};

use super::budget::{self, Budget};
use super::checks::DeckCheck;
use super::inventory::{Inventory, Loading, LoadingLine, Stock};
use super::pareto::BuildablePoint;
use super::stations::{self, Station};
use crate::calibrate::{self, Dive, FitKind, FitOptions};
use crate::divelog::DiveLog;
use crate::mission::{Design, Mission};
use crate::montecarlo::MonteCarlo;
use crate::physics::{Assessment, Model};
use crate::plan::DivePlan;

/// Metres in a nautical mile (international definition).
pub const M_PER_NM: f64 = 1852.0;

/// How to plan a cruise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Monte Carlo samples per station (0: none).
    pub samples: usize,
    /// Monte Carlo seed (the same for every station).
    pub seed: u64,
    /// Worker threads for the Monte Carlo (0: every core).
    pub threads: usize,
    /// Start of the ship's clock (at the first station), seconds since 1970-01-01 00:00 UTC;
    /// `None`: times are given in hours from the start only.
    pub start_unix_s: Option<i64>,
}

/// Why a cruise cannot be planned: the mission has no budget or inventory, or a station lies
/// outside what the mission's profiles cover.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CruiseError {
    /// The mission lacks a table the cruise needs.
    #[error("{0}")]
    Mission(String),
    /// The stations cannot be put in the asked order.
    #[error("{0}")]
    Route(String),
    /// A station cannot be planned with this mission (line, field and why).
    #[error("line {line}: {field} = {value}: {why}")]
    Station {
        /// 1-based line of the station.
        line: usize,
        /// The field.
        field: String,
        /// Its value.
        value: String,
        /// Why.
        why: String,
    },
}

/// The plan of one station.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationPlan {
    /// Station name.
    pub name: String,
    /// Latitude, degrees north.
    pub latitude_deg: f64,
    /// Longitude, degrees east.
    pub longitude_deg: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// The chosen design (`spheres`, `ballast_kg`, `plate_area_m2` beside `name` in JSON);
    /// `None` if the deck cannot load any feasible design here.
    #[serde(flatten)]
    pub design: Option<Design>,
    /// Its steady figures and pieces.
    #[serde(skip)]
    pub point: Option<BuildablePoint>,
    /// Designs in this station's buildable Pareto set.
    pub pareto_designs: usize,
    /// The loading list.
    pub loading: Vec<LoadingLine>,
    /// The whole dive.
    #[serde(skip)]
    pub plan: Option<DivePlan>,
    /// The paper's three checks.
    #[serde(skip)]
    pub assessment: Option<Assessment>,
    /// The deck's checks (ratings, crane, surface lift).
    pub deck_checks: Vec<DeckCheck>,
    /// Descent time from rest, h (quasi-steady).
    pub descent_time_h: Option<f64>,
    /// Planned bottom time, h.
    pub bottom_time_h: Option<f64>,
    /// Ascent time, h.
    pub ascent_time_h: Option<f64>,
    /// Drop to surfacing, h.
    pub surfacing_time_h: Option<f64>,
    /// Distance of the surfacing point from the drop, m (with a current profile).
    pub drift_m: Option<f64>,
    /// Distance the lander drifts on its way down, from the drop to the landing, m (with a
    /// current profile).
    pub landing_drift_m: Option<f64>,
    /// Where to drop it so it lands on the station, degrees north (the station without a
    /// current profile).
    pub drop_latitude_deg: Option<f64>,
    /// Where to drop it, degrees east.
    pub drop_longitude_deg: Option<f64>,
    /// Where it surfaces, degrees north.
    pub surface_latitude_deg: Option<f64>,
    /// Where it surfaces, degrees east.
    pub surface_longitude_deg: Option<f64>,
    /// Whether every check passes.
    pub all_checks_pass: bool,
    /// The Monte Carlo.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarlo>,
    /// Great-circle distance the ship steams to this station's drop point from where the
    /// previous lander surfaced, nautical miles (0 for the first, and for a station that is
    /// not planned: the ship does not go there).
    pub transit_nm: f64,
    /// Its time at `[ship] speed_kn`, h.
    pub transit_h: f64,
    /// Ship time on arrival, h from the start.
    pub arrive_at_h: f64,
    /// Ship time at the drop, h from the start (after half the station overhead).
    pub drop_at_h: f64,
    /// Ship time at the surfacing, h from the start.
    pub surfaced_at_h: Option<f64>,
    /// Ship time when it leaves the station (lander back on deck), h from the start.
    pub depart_at_h: Option<f64>,
    /// The drop as a UTC time (`YYYY-MM-DDTHH:MMZ`) when the cruise has a start time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drop_utc: Option<String>,
    /// Whether a dive log of this station was read (the design is the one it was dived with).
    pub dived: bool,
    /// The dive logs (station names) the plan's calibration learned from, in cruise order;
    /// empty: the mission as given.
    pub calibrated_from: Vec<String>,
    /// The drag scale the station was planned with, dimensionless.
    pub drag_scale: f64,
    /// Why the station is not planned or needs care.
    pub warnings: Vec<String>,
}

/// A planned cruise.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cruise {
    /// Mission name.
    pub mission: String,
    /// The stations in order.
    pub stations: Vec<StationPlan>,
    /// Index of the first station the stock cannot load, if any.
    pub first_unloadable: Option<usize>,
    /// What was on deck at the start.
    pub stock_start: Stock,
    /// What is left after the last station.
    pub stock_end: Stock,
    /// Whether the weight stacks come back.
    pub weights_recovered: bool,
    /// Ship time from the start (at the first station dived, or the ship's start position) to
    /// leaving the last station dived, h: `steaming_h` + `on_station_h`. `None` when a dive
    /// does not surface or has no bottom time.
    pub total_time_h: Option<f64>,
    /// Great-circle distance steamed between the stations dived (from where each lander
    /// surfaced to the next drop point), nautical miles; stations not planned are not
    /// steamed to.
    pub steaming_nm: f64,
    /// Its time at `speed_kn`, h.
    pub steaming_h: f64,
    /// Ship time on the stations dived (deployment, the dive, recovery), h.
    pub on_station_h: Option<f64>,
    /// The start as a UTC time, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_utc: Option<String>,
    /// The ship's transit speed, knots.
    pub speed_kn: f64,
    /// Ship time on station besides the dive, h.
    pub station_overhead_h: f64,
    /// Whether every station has a design that passes every check.
    pub all_planned: bool,
    /// Pieces to bring besides the inventory so that every station can be loaded (empty when
    /// it already can).
    pub shortfall: Vec<ShortfallItem>,
    /// Stations no amount of the inventory's kinds of pieces can load (no design of them
    /// passes the checks at that depth), by name.
    pub unloadable_with_any_stock: Vec<String>,
    /// Whether planning again with the shortfall added loads every other station (the search
    /// stops after a few passes).
    pub shortfall_verified: bool,
    /// The order the stations are dived in (`file` or `shortest`).
    pub order: Order,
    /// The ship's start position, degrees north, when given (`--from`).
    pub from_latitude_deg: Option<f64>,
    /// The ship's start position, degrees east.
    pub from_longitude_deg: Option<f64>,
    /// The path through every station in this order, station to station (from the start
    /// position when given), nautical miles: what the order was chosen on.
    pub route_nm: f64,
    /// The same path in the list's own order, nautical miles.
    pub file_order_route_nm: f64,
}

/// One line of the shortfall: how many more of an inventory item.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ShortfallItem {
    /// The inventory's name of the item (the sphere component's name for spheres).
    pub item: String,
    /// Pieces more than on board.
    pub count: u32,
}

/// Plans `stations` with `mission` (schema 2 with a budget and an inventory).
pub fn plan_cruise(
    mission: &Mission,
    stations: &[Station],
    options: &Options,
) -> Result<Cruise, CruiseError> {
    plan_cruise_with_dives(mission, stations, &[], options)
}

/// One calibration in use: the logs it learned from and the model it gives.
struct Learned {
    from: Vec<String>,
    model: Model,
}

/// The checked budget, the inventory and its stock of `mission`, which a cruise needs.
fn deck_of(mission: &Mission) -> Result<(Budget, &Inventory, Stock), CruiseError> {
    let b = budget::check(&mission.components).map_err(|e| {
        CruiseError::Mission(format!(
            "the mission needs a valid buoyancy budget ([[component]], schema 2): {e}"
        ))
    })?;
    let inv = mission.inventory.as_ref().ok_or_else(|| {
        CruiseError::Mission(
            "the mission has no [inventory]: a cruise plans the designs the deck can build".into(),
        )
    })?;
    let stock = inv
        .check()
        .map_err(|e| CruiseError::Mission(e.to_string()))?;
    Ok((b, inv, stock))
}

/// Checks that the mission's profiles cover every station's depth and that every bottom time
/// is one the mission accepts.
fn check_stations(mission: &Mission, stations: &[Station]) -> Result<(), CruiseError> {
    for s in stations {
        crate::mission::dive::covers_depth("depth_m", mission, s.depth_m).map_err(|e| {
            CruiseError::Station {
                line: s.line,
                field: "depth_m".into(),
                value: crate::mission::validate::fmt_value(s.depth_m),
                why: e.allowed,
            }
        })?;
        if let Some(h) = s.bottom_time_h {
            crate::mission::dive::release_after("bottom_time_h", h).map_err(|e| {
                CruiseError::Station {
                    line: s.line,
                    field: "bottom_time_h".into(),
                    value: e.value,
                    why: e.allowed,
                }
            })?;
        }
    }
    Ok(())
}

/// A cruise being planned station by station: what is on deck, the ship's clock and position,
/// and what the dives so far taught.
struct Voyage<'a> {
    mission: &'a Mission,
    budget: &'a Budget,
    inventory: &'a Inventory,
    options: &'a Options,
    speed_kn: f64,
    overhead_h: f64,
    learned: Vec<Learned>,
    logged: Vec<(Design, f64, &'a DiveLog)>,
    station_model: Vec<usize>,
    fixed: Vec<Option<Loading>>,
    dived: Vec<bool>,
    stock: Stock,
    out: Vec<StationPlan>,
    first_unloadable: Option<usize>,
    clock_h: Option<f64>,
    here: Option<(f64, f64)>,
    steaming_nm: f64,
    steaming_h: f64,
    on_station_h: f64,
}

impl<'a> Voyage<'a> {
    /// Plans station `i` (`s`, dived if `log` is given) after the ones before it.
    fn station(&mut self, i: usize, s: &Station, log: Option<&'a DiveLog>) {
        let current = self.learned.len() - 1;
        let mut p = station::plan_station(
            &self.learned[current].model,
            self.budget,
            self.inventory,
            &self.stock,
            s,
            log,
        );
        p.calibrated_from = self.learned[current].from.clone();
        self.station_model.push(current);
        self.dived.push(log.is_some());
        self.fixed.push(
            log.and(p.point.as_ref().map(|x| x.loading.clone()))
                .filter(|l| l.plate != usize::MAX),
        );
        self.take_stock(i, &mut p);
        self.steam(&mut p, s);
        self.learn(&mut p, s, log);
        self.out.push(p);
    }

    /// Takes station `i`'s loading off the stock (unless the weights are recovered).
    fn take_stock(&mut self, i: usize, p: &mut StationPlan) {
        match &p.point {
            Some(point) => {
                if let Some(left) = point.loading.take_from(&self.stock) {
                    if !self.inventory.weights_recovered {
                        self.stock = left;
                    }
                } else {
                    p.warnings.push(
                        "the design it was dived with cannot be built from what is left on deck: \
                         the stock is not changed"
                            .into(),
                    );
                }
            }
            None => {
                if self.first_unloadable.is_none() {
                    self.first_unloadable = Some(i);
                }
            }
        }
    }

    /// The ship's clock: steam from where the last lander surfaced (or the ship's start
    /// position) to this drop point, deploy, dive, recover. A station without a design is not
    /// steamed to: the ship stays where it is and the clock does not move.
    fn steam(&mut self, p: &mut StationPlan, s: &Station) {
        if p.design.is_none() {
            if let Some(t) = self.clock_h {
                p.arrive_at_h = t;
                p.drop_at_h = t;
                p.depart_at_h = Some(t);
            }
            return;
        }
        let target = (
            p.drop_latitude_deg.unwrap_or(s.latitude_deg),
            p.drop_longitude_deg.unwrap_or(s.longitude_deg),
        );
        p.transit_nm = self.here.map_or(0.0, |from| {
            stations::great_circle_m(from, target) / M_PER_NM
        });
        p.transit_h = p.transit_nm / self.speed_kn;
        self.here = Some(
            p.surface_latitude_deg
                .zip(p.surface_longitude_deg)
                .unwrap_or(target),
        );
        self.steaming_nm += p.transit_nm;
        self.steaming_h += p.transit_h;
        let Some(t) = self.clock_h else {
            return;
        };
        let overhead_h = self.overhead_h;
        p.arrive_at_h = t + p.transit_h;
        p.drop_at_h = p.arrive_at_h + overhead_h / 2.0;
        p.surfaced_at_h = p.surfacing_time_h.map(|d| p.drop_at_h + d);
        p.depart_at_h = p.surfaced_at_h.map(|x| x + overhead_h / 2.0);
        p.drop_utc = self
            .options
            .start_unix_s
            .map(|s0| utc_text(s0 + (p.drop_at_h * 3600.0).round() as i64));
        self.on_station_h += p.depart_at_h.map_or(0.0, |d| d - p.arrive_at_h);
        self.clock_h = p.depart_at_h;
    }

    /// Learns from this station's dive (a log and a design) for the stations after it: the
    /// multi-dive drag calibration on every log so far.
    fn learn(&mut self, p: &mut StationPlan, s: &Station, log: Option<&'a DiveLog>) {
        let current = self.learned.len() - 1;
        let (Some(log), Some(design)) = (log, p.design) else {
            if log.is_some() {
                p.warnings
                    .push("its dive log is not used: the station has no design to fit".into());
            }
            return;
        };
        let depth = log.dive.depth_m.unwrap_or(s.depth_m);
        self.logged.push((design, depth, log));
        let set: Vec<Dive<'_>> = self
            .logged
            .iter()
            .map(|&(design, depth_m, log)| Dive {
                design,
                depth_m,
                log,
            })
            .collect();
        match calibrate::calibrate_dives(self.mission, &set, FitKind::Drag, FitOptions::default()) {
            Ok(c) => {
                let mut from = self.learned[current].from.clone();
                from.push(s.name.clone());
                self.learned.push(Learned {
                    from,
                    model: Model::new(&c.mission),
                });
            }
            Err(e) => p.warnings.push(format!(
                "the calibration on the dives so far was refused ({e}): later stations keep \
                 the drag scale {}",
                self.learned[current].model.mission().drag.scale
            )),
        }
    }
}

/// Plans `stations` with `mission`, learning from `dives`: a dive log per station (by index,
/// missing or `None`: not dived yet). Each station is planned with the drag scale calibrated on
/// the logs of the stations before it.
pub fn plan_cruise_with_dives(
    mission: &Mission,
    stations: &[Station],
    dives: &[Option<DiveLog>],
    options: &Options,
) -> Result<Cruise, CruiseError> {
    plan_cruise_routed(mission, stations, dives, options, &Route::default())
}

/// Plans `stations` with `mission` in the order of `route` (from its start position when
/// given), learning from `dives` (a dive log per station of the list, by index): the stock and
/// the learning follow the route's order.
pub fn plan_cruise_routed(
    mission: &Mission,
    list: &[Station],
    dives: &[Option<DiveLog>],
    options: &Options,
    route: &Route,
) -> Result<Cruise, CruiseError> {
    let (b, inv, stock_start) = deck_of(mission)?;
    check_stations(mission, list)?;
    let route::Ordered {
        stations,
        logs,
        route_nm,
        file_order_route_nm,
    } = route::ordered(list, dives, route)?;
    let stations = stations.as_slice();
    let ship = mission.ship.unwrap_or(super::schema2::Ship {
        safe_working_load_kg: f64::INFINITY,
        speed_kn: None,
        station_overhead_h: None,
    });
    let mut v = Voyage {
        mission,
        budget: &b,
        inventory: inv,
        options,
        speed_kn: ship.speed_kn(),
        overhead_h: ship.station_overhead_h(),
        learned: vec![Learned {
            from: Vec::new(),
            model: Model::new(mission),
        }],
        logged: Vec::new(),
        station_model: Vec::with_capacity(stations.len()),
        fixed: Vec::with_capacity(stations.len()),
        dived: Vec::with_capacity(stations.len()),
        stock: stock_start.clone(),
        out: Vec::with_capacity(stations.len()),
        first_unloadable: None,
        clock_h: Some(0.0),
        here: route.from.map(|p| (p.latitude_deg, p.longitude_deg)),
        steaming_nm: 0.0,
        steaming_h: 0.0,
        on_station_h: 0.0,
    };
    for (i, (s, log)) in stations.iter().zip(logs).enumerate() {
        v.station(i, s, log);
    }
    v.monte_carlo();
    let all_planned = v
        .out
        .iter()
        .all(|p| p.design.is_some() && p.all_checks_pass);
    let (shortfall, unloadable_with_any_stock, shortfall_verified) = if v.first_unloadable.is_some()
    {
        let walk = shortfall::Walk {
            budget: &b,
            inventory: inv,
            stations,
            models: v.learned.iter().map(|l| &l.model).collect(),
            station_model: &v.station_model,
            fixed: &v.fixed,
            dived: &v.dived,
        };
        walk.shortfall(&stock_start)
    } else {
        (Vec::new(), Vec::new(), true)
    };
    Ok(Cruise {
        mission: mission.name.clone(),
        stations: v.out,
        first_unloadable: v.first_unloadable,
        stock_start,
        stock_end: v.stock,
        weights_recovered: inv.weights_recovered,
        total_time_h: v.clock_h,
        steaming_nm: v.steaming_nm,
        steaming_h: v.steaming_h,
        on_station_h: v.clock_h.map(|_| v.on_station_h),
        start_utc: options.start_unix_s.map(utc_text),
        speed_kn: v.speed_kn,
        station_overhead_h: v.overhead_h,
        all_planned,
        shortfall,
        unloadable_with_any_stock,
        shortfall_verified,
        order: route.order,
        from_latitude_deg: route.from.map(|p| p.latitude_deg),
        from_longitude_deg: route.from.map(|p| p.longitude_deg),
        route_nm,
        file_order_route_nm,
    })
}
