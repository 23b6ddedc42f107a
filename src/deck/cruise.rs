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

use serde::Serialize;

use super::budget::{self, Budget};
use super::checks::{self, DeckCheck};
use super::inventory::{self, Inventory, Loading, LoadingLine, Stock};
use super::pareto::{self, BuildablePoint, Context};
use super::stations::{self, Station};
use crate::calibrate::{self, Dive, FitKind, FitOptions};
use crate::divelog::DiveLog;
use crate::mission::{Design, Mission};
use crate::montecarlo::{self, MonteCarlo};
use crate::physics::drift::Offset;
use crate::physics::{self, Assessment, Model};
use crate::plan::{self, DivePlan};

/// Metres in a nautical mile (international definition).
pub const M_PER_NM: f64 = 1852.0;
/// Mean Earth radius, m (IUGG), for moving a position by a few hundred metres.
const EARTH_RADIUS_M: f64 = 6_371_008.8;
/// Most passes of the shortfall search (each re-plans the loading of every station).
const SHORTFALL_PASSES: usize = 8;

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
    /// previous lander surfaced (or the previous station), nautical miles (0 for the first).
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
    /// Ship time from the start (at the first station) to leaving the last, h.
    pub total_time_h: Option<f64>,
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

/// Plans `stations` with `mission`, learning from `dives`: a dive log per station (by index,
/// missing or `None`: not dived yet). Each station is planned with the drag scale calibrated on
/// the logs of the stations before it.
pub fn plan_cruise_with_dives(
    mission: &Mission,
    stations: &[Station],
    dives: &[Option<DiveLog>],
    options: &Options,
) -> Result<Cruise, CruiseError> {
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
    let stock_start = inv
        .check()
        .map_err(|e| CruiseError::Mission(e.to_string()))?;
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
    let ship = mission.ship.unwrap_or(super::schema2::Ship {
        safe_working_load_kg: f64::INFINITY,
        speed_kn: None,
        station_overhead_h: None,
    });
    let (speed_kn, overhead_h) = (ship.speed_kn(), ship.station_overhead_h());
    let mut learned = vec![Learned {
        from: Vec::new(),
        model: Model::new(mission),
    }];
    let mut logged: Vec<(Design, f64, &DiveLog)> = Vec::new();
    let mut station_model = Vec::with_capacity(stations.len());
    let mut fixed: Vec<Option<Loading>> = Vec::with_capacity(stations.len());
    let mut dived: Vec<bool> = Vec::with_capacity(stations.len());
    let mut stock = stock_start.clone();
    let mut out: Vec<StationPlan> = Vec::with_capacity(stations.len());
    let mut first_unloadable = None;
    let mut clock_h = Some(0.0);
    let mut here: Option<(f64, f64)> = None;
    for (i, s) in stations.iter().enumerate() {
        let current = learned.len() - 1;
        let log = dives.get(i).and_then(Option::as_ref);
        let mut p = plan_station(&learned[current].model, &b, inv, &stock, s, log, options);
        p.calibrated_from = learned[current].from.clone();
        station_model.push(current);
        dived.push(log.is_some());
        fixed.push(
            log.and(p.point.as_ref().map(|x| x.loading.clone()))
                .filter(|l| l.plate != usize::MAX),
        );
        match &p.point {
            Some(point) => {
                if let Some(left) = point.loading.take_from(&stock) {
                    if !inv.weights_recovered {
                        stock = left;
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
                if first_unloadable.is_none() {
                    first_unloadable = Some(i);
                }
            }
        }
        // The ship's clock: steam from where the last lander surfaced to this drop point.
        let target = (
            p.drop_latitude_deg.unwrap_or(s.latitude_deg),
            p.drop_longitude_deg.unwrap_or(s.longitude_deg),
        );
        p.transit_nm = here.map_or(0.0, |from| {
            stations::great_circle_m(from, target) / M_PER_NM
        });
        p.transit_h = p.transit_nm / speed_kn;
        here = Some(
            p.surface_latitude_deg
                .zip(p.surface_longitude_deg)
                .unwrap_or(target),
        );
        if let Some(t) = clock_h {
            p.arrive_at_h = t + p.transit_h;
            if p.design.is_some() {
                p.drop_at_h = p.arrive_at_h + overhead_h / 2.0;
                p.surfaced_at_h = p.surfacing_time_h.map(|d| p.drop_at_h + d);
                p.depart_at_h = p.surfaced_at_h.map(|x| x + overhead_h / 2.0);
            } else {
                // Not dived: the ship passes through.
                p.drop_at_h = p.arrive_at_h;
                p.depart_at_h = Some(p.arrive_at_h);
            }
            p.drop_utc = options
                .start_unix_s
                .map(|s0| utc_text(s0 + (p.drop_at_h * 3600.0).round() as i64));
        }
        clock_h = p.depart_at_h;
        // Learn from this station's dive for the ones after it.
        if let (Some(log), Some(design)) = (log, p.design) {
            let depth = log.dive.depth_m.unwrap_or(s.depth_m);
            logged.push((design, depth, log));
            let set: Vec<Dive<'_>> = logged
                .iter()
                .map(|&(design, depth_m, log)| Dive {
                    design,
                    depth_m,
                    log,
                })
                .collect();
            match calibrate::calibrate_dives(mission, &set, FitKind::Drag, FitOptions::default()) {
                Ok(c) => {
                    let mut from = learned[current].from.clone();
                    from.push(s.name.clone());
                    learned.push(Learned {
                        from,
                        model: Model::new(&c.mission),
                    });
                }
                Err(e) => p.warnings.push(format!(
                    "the calibration on the dives so far was refused ({e}): later stations keep \
                     the drag scale {}",
                    learned[current].model.mission().drag.scale
                )),
            }
        } else if log.is_some() {
            p.warnings
                .push("its dive log is not used: the station has no design to fit".into());
        }
        out.push(p);
    }
    let all_planned = out.iter().all(|p| p.design.is_some() && p.all_checks_pass);
    let (shortfall, unloadable_with_any_stock, shortfall_verified) = if first_unloadable.is_some() {
        let walk = Walk {
            budget: &b,
            inventory: inv,
            stations,
            models: learned.iter().map(|l| &l.model).collect(),
            station_model: &station_model,
            fixed: &fixed,
            dived: &dived,
        };
        walk.shortfall(&stock_start)
    } else {
        (Vec::new(), Vec::new(), true)
    };
    Ok(Cruise {
        mission: mission.name.clone(),
        stations: out,
        first_unloadable,
        stock_start,
        stock_end: stock,
        weights_recovered: inv.weights_recovered,
        total_time_h: clock_h,
        start_utc: options.start_unix_s.map(utc_text),
        speed_kn,
        station_overhead_h: overhead_h,
        all_planned,
        shortfall,
        unloadable_with_any_stock,
        shortfall_verified,
    })
}

/// What the shortfall search needs: the stations, the model each was planned with and the
/// loadings fixed by a dive log.
struct Walk<'a> {
    budget: &'a Budget,
    inventory: &'a Inventory,
    stations: &'a [Station],
    models: Vec<&'a Model>,
    station_model: &'a [usize],
    fixed: &'a [Option<Loading>],
    dived: &'a [bool],
}

impl Walk<'_> {
    /// The loading chosen at station `i` from `stock`, as the cruise chooses it.
    fn choose(&self, i: usize, stock: &Stock) -> Option<Loading> {
        if let Some(l) = &self.fixed[i] {
            return Some(l.clone());
        }
        let model = self.models[self.station_model[i]];
        let s = &self.stations[i];
        let swl = model.mission().ship.map(|x| x.safe_working_load_kg);
        let ctx = Context::new(model, self.budget, self.inventory, swl, s.depth_m);
        let set = pareto::pareto(&ctx, stock).ok()?;
        pareto::choose(&set, s.target_descent_time_h).map(|k| set.points[k].loading.clone())
    }

    /// `stock` with enough of every kind for any one design of the search space.
    fn topped_up(&self, stock: &Stock) -> Stock {
        let search = &self.models[0].mission().search;
        let mut s = stock.clone();
        s.spheres = s.spheres.max(search.spheres_max);
        for (n, w) in s.weights.iter_mut().zip(&self.inventory.weights) {
            let enough = (search.ballast_max_kg / w.mass_kg).ceil().clamp(0.0, 1e6) as u32;
            *n = n.saturating_add(enough);
        }
        for n in &mut s.plates {
            *n = n.saturating_add(1);
        }
        s
    }

    /// The pieces to add to `start` so that every station loads: walk the cruise, and where a
    /// station cannot be loaded, load it from a topped-up stock and add what it took beyond the
    /// stock; repeat from the start with the additions until a walk adds nothing (the additions
    /// change which designs the earlier stations can build, so the first walk's answer is
    /// checked by the next). Returns the items, the stations nothing can load and whether the
    /// last walk loaded every other station without additions.
    fn shortfall(&self, start: &Stock) -> (Vec<ShortfallItem>, Vec<String>, bool) {
        let mut extra = Stock {
            spheres: 0,
            weights: vec![0; start.weights.len()],
            plates: vec![0; start.plates.len()],
        };
        let mut impossible = Vec::new();
        let mut verified = false;
        for _ in 0..SHORTFALL_PASSES {
            let mut stock = add(start, &extra);
            let mut added = false;
            impossible.clear();
            for i in 0..self.stations.len() {
                if self.dived[i] && self.fixed[i].is_none() {
                    // Dived with pieces the inventory does not list: nothing to load.
                    continue;
                }
                let chosen = self.choose(i, &stock);
                let loading = match chosen.filter(|l| l.take_from(&stock).is_some()) {
                    Some(l) => l,
                    None => match self.choose(i, &self.topped_up(&stock)) {
                        Some(l) => {
                            let need = deficit(&stock, &l);
                            extra = add(&extra, &need);
                            stock = add(&stock, &need);
                            added = true;
                            l
                        }
                        None => {
                            impossible.push(self.stations[i].name.clone());
                            continue;
                        }
                    },
                };
                if !self.inventory.weights_recovered
                    && let Some(left) = loading.take_from(&stock)
                {
                    stock = left;
                }
            }
            if !added {
                verified = true;
                break;
            }
        }
        let sphere = &self.budget.parts[self.budget.sphere].name;
        let mut items = Vec::new();
        if extra.spheres > 0 {
            items.push(ShortfallItem {
                item: sphere.clone(),
                count: extra.spheres,
            });
        }
        for (n, p) in extra.plates.iter().zip(&self.inventory.plates) {
            if *n > 0 {
                items.push(ShortfallItem {
                    item: p.label(),
                    count: *n,
                });
            }
        }
        for (n, w) in extra.weights.iter().zip(&self.inventory.weights) {
            if *n > 0 {
                items.push(ShortfallItem {
                    item: w.label(),
                    count: *n,
                });
            }
        }
        (items, impossible, verified)
    }
}

/// `a` and `b` together.
fn add(a: &Stock, b: &Stock) -> Stock {
    Stock {
        spheres: a.spheres.saturating_add(b.spheres),
        weights: a
            .weights
            .iter()
            .zip(&b.weights)
            .map(|(x, y)| x.saturating_add(*y))
            .collect(),
        plates: a
            .plates
            .iter()
            .zip(&b.plates)
            .map(|(x, y)| x.saturating_add(*y))
            .collect(),
    }
}

/// What `loading` needs beyond `stock`.
fn deficit(stock: &Stock, loading: &Loading) -> Stock {
    let mut d = Stock {
        spheres: loading.spheres.saturating_sub(stock.spheres),
        weights: vec![0; stock.weights.len()],
        plates: vec![0; stock.plates.len()],
    };
    for (k, (have, used)) in stock.weights.iter().zip(&loading.weights).enumerate() {
        d.weights[k] = used.saturating_sub(*have);
    }
    if let Some(&have) = stock.plates.get(loading.plate) {
        d.plates[loading.plate] = u32::from(have == 0);
    }
    d
}

/// `YYYY-MM-DDTHH:MMZ` of a time in seconds since 1970-01-01 00:00 UTC (proleptic Gregorian
/// calendar; days to civil date by the era arithmetic of H. Hinnant's `civil_from_days`).
pub fn utc_text(unix_s: i64) -> String {
    let days = unix_s.div_euclid(86_400);
    let secs = unix_s.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}Z",
        secs / 3600,
        (secs % 3600) / 60
    )
}

/// Seconds since 1970-01-01 00:00 UTC of `YYYY-MM-DDTHH:MM[:SS][Z]` (UTC, years 1970–2200);
/// `None` if the text is not such a time.
pub fn parse_utc(text: &str) -> Option<i64> {
    let t = text.trim().trim_end_matches('Z');
    let (date, time) = t.split_once('T').or_else(|| t.split_once(' '))?;
    let mut d = date.split('-').map(|x| x.parse::<i64>().ok());
    let (year, month, day) = (d.next()??, d.next()??, d.next()??);
    if d.next().is_some() {
        return None;
    }
    let mut c = time.split(':').map(|x| x.parse::<i64>().ok());
    let (hour, minute) = (c.next()??, c.next()??);
    let second = c.next().map_or(Some(0), |x| x)?;
    if c.next().is_some()
        || !(1970..=2200).contains(&year)
        || !(1..=12).contains(&month)
        || !(0..24).contains(&hour)
        || !(0..60).contains(&minute)
        || !(0..60).contains(&second)
    {
        return None;
    }
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let month_days = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !(1..=month_days[(month - 1) as usize]).contains(&day) {
        return None;
    }
    // Days from civil (the inverse of `utc_text`'s conversion).
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some(days * 86_400 + hour * 3600 + minute * 60 + second)
}

/// A position moved by `offset`, (degrees north, degrees east) on a sphere of the mean Earth
/// radius (a local flat-Earth step, exact to well under a metre over a few kilometres).
pub fn moved(latitude_deg: f64, longitude_deg: f64, offset: &Offset) -> (f64, f64) {
    let m_per_deg = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let lat = latitude_deg + offset.north_m / m_per_deg;
    let cos = latitude_deg.to_radians().cos().max(1e-6);
    let lon = longitude_deg + offset.east_m / (m_per_deg * cos);
    (lat, lon)
}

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

fn plan_station(
    model: &Model,
    b: &Budget,
    inv: &Inventory,
    stock: &Stock,
    s: &Station,
    log: Option<&DiveLog>,
    options: &Options,
) -> StationPlan {
    let m = model.mission();
    let swl = m.ship.map(|x| x.safe_working_load_kg);
    let ctx = Context::new(model, b, inv, swl, s.depth_m);
    let mut warnings = Vec::new();
    let set = match pareto::pareto(&ctx, stock) {
        Ok(set) => Some(set),
        Err(e) => {
            warnings.push(format!("cannot load: {e}"));
            None
        }
    };
    let mut chosen = set.as_ref().and_then(|set| {
        pareto::choose(set, s.target_descent_time_h).map(|i| set.points[i].clone())
    });
    if log.is_none() && set.as_ref().is_some_and(|x| x.points.is_empty()) {
        warnings.push(
            "cannot load: no design the deck has left passes every check at this depth".into(),
        );
    }
    if let Some(log) = log {
        // Dived: the design its log states, the planned one where it is silent.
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
        chosen = Some(BuildablePoint {
            point: crate::optimize::ParetoPoint {
                design,
                terminal_velocity_m_s: v,
                descent_time_h: t,
                subsidence_mm: d,
            },
            loading,
        });
    }
    let ratings = checks::depth_ratings(b, s.depth_m, super::safety_factor(m));
    let mut base = StationPlan {
        name: s.name.clone(),
        latitude_deg: s.latitude_deg,
        longitude_deg: s.longitude_deg,
        depth_m: s.depth_m,
        design: None,
        point: None,
        pareto_designs: set.as_ref().map_or(0, |x| x.points.len()),
        loading: Vec::new(),
        plan: None,
        assessment: None,
        deck_checks: ratings.clone(),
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
        dived: log.is_some(),
        calibrated_from: Vec::new(),
        drag_scale: m.drag.scale,
        warnings,
    };
    for r in ratings.iter().filter(|r| !r.pass) {
        base.warnings.push(format!(
            "{} {:.0} m is below the site depth × safety factor {:.0} m",
            r.name, r.value, r.limit
        ));
    }
    let Some(point) = chosen else {
        return base;
    };
    let design = point.point.design;
    let grid = model.grid(s.depth_m);
    let dive = plan::plan_on(model, &design, &grid, base.bottom_time_h);
    let assessment = physics::assess(model, &design, s.depth_m);
    let deck = checks::all(m, b, &design, s.depth_m, super::safety_factor(m), swl);
    let mc = if options.samples > 0 {
        let o = montecarlo::Options {
            samples: options.samples,
            seed: options.seed,
            threads: options.threads,
        };
        montecarlo::run_on(model, &design, &grid, &o).ok()
    } else {
        None
    };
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
    let (drop_lat, drop_lon) = moved(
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
        let (lat, lon) = moved(drop_lat, drop_lon, &up);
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
    base.monte_carlo = mc;
    base.point = Some(point);
    base
}
