//! The cruise plan as text, CSV, JSON, GPX and KML for the chart, and one printable HTML (a
//! pre-dive sheet per station and a summary page with the timeline). Pure: values in, text out.

mod chart;
mod html;

use std::fmt::Write as _;

pub use chart::{ChartError, gpx, kml};
pub use html::{html, timeline_svg};

use super::cruise::{Cruise, StationPlan};
use crate::montecarlo::MonteCarlo;

/// Binomial standard error of a failure fraction `p` from `n` samples: `sqrt(p(1−p)/n)`; with
/// no failure seen, the rule-of-three 95 % upper bound `3/n` is what `0 ± x` should be read as.
pub fn standard_error(p: f64, n: usize) -> f64 {
    if n == 0 {
        return f64::NAN;
    }
    (p * (1.0 - p) / n as f64).sqrt()
}

/// The largest failure probability of a station's Monte Carlo and its check.
pub fn worst_failure(mc: &MonteCarlo) -> (&'static str, f64) {
    let f = mc.failure_probability;
    [
        ("sinks", f.sinks),
        ("descent_time", f.descent_time),
        ("subsidence", f.subsidence),
        ("rises", f.rises),
    ]
    .into_iter()
    .fold(("sinks", f.sinks), |a, b| if b.1 > a.1 { b } else { a })
}

/// A position in degrees and decimal minutes (`16°57.612'N 134°50.532'E`), as the bridge reads
/// it.
pub fn dm(latitude_deg: f64, longitude_deg: f64) -> String {
    crate::geo::format_dm(crate::geo::LatLon {
        latitude_deg,
        longitude_deg,
    })
}

/// Hours with two decimals, or the missing mark.
pub(super) fn h(v: Option<f64>) -> String {
    crate::format::fixed(v, 2)
}

/// The largest Monte Carlo failure probability of a station with its standard error, for a
/// table cell.
pub(super) fn p_fail(s: &StationPlan) -> String {
    match &s.monte_carlo {
        Some(mc) => {
            let (name, p) = worst_failure(mc);
            if p == 0.0 {
                format!(
                    "0 (< {:.4}, {} samples)",
                    3.0 / mc.samples as f64,
                    mc.samples
                )
            } else {
                format!("{p:.4} ± {:.4} ({name})", standard_error(p, mc.samples))
            }
        }
        None => crate::format::MISSING.to_string(),
    }
}

/// The plan as a table for a person, with each station's loading list and warnings, the
/// inventory used and the timeline's total.
pub fn text(c: &Cruise, inventory: &super::inventory::Inventory) -> String {
    let mut o = String::new();
    table_text(&mut o, c);
    for (i, s) in c.stations.iter().enumerate() {
        station_text(&mut o, i, s);
    }
    inventory_text(&mut o, c, inventory);
    totals_text(&mut o, c);
    o
}

/// Writes the cruise's title line and the table of stations, one a row, to `o`.
fn table_text(o: &mut String, c: &Cruise) {
    let _ = writeln!(
        o,
        "Cruise  {} · {} stations · weight stacks {}",
        c.mission,
        c.stations.len(),
        if c.weights_recovered {
            "recovered"
        } else {
            "stay on the seabed"
        }
    );
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:<3} {:<12} {:>6} {:>5} {:>3} {:>7} {:>5} {:>6} {:>6} {:>6} {:>7} {:>7}  {:<6} P(fail) largest",
        "#",
        "station",
        "depth",
        "nm",
        "N",
        "ballast",
        "plate",
        "desc h",
        "bot h",
        "asc h",
        "surf h",
        "drop at",
        "checks"
    );
    for (i, s) in c.stations.iter().enumerate() {
        let (n, b, a) = s.design.map_or(
            (
                crate::format::MISSING.into(),
                crate::format::MISSING.into(),
                crate::format::MISSING.into(),
            ),
            |d| {
                (
                    d.spheres.to_string(),
                    format!("{:.1}", d.ballast_kg),
                    format!("{:.2}", d.plate_area_m2),
                )
            },
        );
        let checks = if s.design.is_none() {
            "—"
        } else if s.all_checks_pass {
            "✓ all"
        } else {
            "✗ FAIL"
        };
        let _ = writeln!(
            o,
            "{:<3} {:<12} {:>6.0} {:>5.1} {:>3} {:>7} {:>5} {:>6} {:>6} {:>6} {:>7} {:>7}  {:<6} {}",
            i + 1,
            s.name,
            s.depth_m,
            s.transit_nm,
            n,
            b,
            a,
            h(s.descent_time_h),
            h(s.bottom_time_h),
            h(s.ascent_time_h),
            h(s.surfacing_time_h),
            h(Some(s.drop_at_h)),
            checks,
            p_fail(s)
        );
    }
}

/// Writes station `i`'s details to `o`: its loading list, failed checks, ship times, drift,
/// drag scale and warnings.
fn station_text(o: &mut String, i: usize, s: &StationPlan) {
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{} {} ({}, {:.0} m): {}",
        i + 1,
        s.name,
        dm(s.latitude_deg, s.longitude_deg),
        s.depth_m,
        match s.design {
            Some(_) => format!("{} buildable designs in its Pareto set", s.pareto_designs),
            None => "NOT PLANNED".to_string(),
        }
    );
    for l in super::loading_lines(&s.loading) {
        let _ = writeln!(o, "{l}");
    }
    for ch in s.deck_checks.iter().filter(|c| !c.pass) {
        let _ = writeln!(
            o,
            "  ✗ {} margin {:+.1} {}",
            ch.name,
            ch.margin,
            ch.kind.unit()
        );
    }
    if let Some(a) = &s.assessment {
        for ch in a.checks.iter().filter(|c| !c.pass) {
            let _ = writeln!(o, "  ✗ {} fails", ch.kind.name());
        }
    }
    if s.design.is_some() {
        let _ = writeln!(
            o,
            "  ship: {:.1} nm in {:.2} h, drop at {:.2} h{}, surfaces at {} h, leaves at {} h",
            s.transit_nm,
            s.transit_h,
            s.drop_at_h,
            s.drop_utc
                .as_ref()
                .map_or(String::new(), |u| format!(" ({u})")),
            h(s.surfaced_at_h),
            h(s.depart_at_h)
        );
    }
    if let (Some(lat), Some(lon), true) = (
        s.drop_latitude_deg,
        s.drop_longitude_deg,
        s.design.is_some(),
    ) {
        let Some(d) = s.landing_drift_m else {
            // No current profile: it drops, lands and surfaces on the station.
            let _ = writeln!(
                o,
                "  drop and surface at {} (no current profile: on the station)",
                dm(lat, lon)
            );
            return station_learning(o, s);
        };
        let _ = writeln!(
            o,
            "  drop at {}: drifts {d:.0} m on the way down and lands on the station",
            dm(lat, lon)
        );
        if let (Some(lat), Some(lon)) = (s.surface_latitude_deg, s.surface_longitude_deg) {
            let _ = writeln!(
                o,
                "  surfaces at {}{}",
                dm(lat, lon),
                s.drift_m
                    .map_or(String::new(), |d| format!(", {d:.0} m from the drop"))
            );
        }
    }
    station_learning(o, s);
}

/// Writes what a station's plan learned from the dives (its drag scale) and its warnings to
/// `o`.
fn station_learning(o: &mut String, s: &StationPlan) {
    if s.dived || !s.calibrated_from.is_empty() {
        let _ = writeln!(
            o,
            "  {}drag scale {} ({})",
            if s.dived { "dived; " } else { "" },
            crate::mission::validate::fmt_value(s.drag_scale),
            if s.calibrated_from.is_empty() {
                "the mission's: no dive before it".to_string()
            } else {
                format!("calibrated on {}", s.calibrated_from.join(", "))
            }
        );
    }
    for w in &s.warnings {
        let _ = writeln!(o, "  warning: {w}");
    }
}

/// Writes the inventory at start and end, the shortfall and the pieces no stock can load to `o`.
fn inventory_text(o: &mut String, c: &Cruise, inventory: &super::inventory::Inventory) {
    let _ = writeln!(o);
    let _ = writeln!(o, "Inventory (start → end)");
    let _ = writeln!(
        o,
        "  spheres {} → {}",
        c.stock_start.spheres, c.stock_end.spheres
    );
    for (i, p) in inventory.plates.iter().enumerate() {
        let _ = writeln!(
            o,
            "  {} {} → {}",
            p.label(),
            c.stock_start.plates.get(i).copied().unwrap_or(0),
            c.stock_end.plates.get(i).copied().unwrap_or(0)
        );
    }
    for (i, w) in inventory.weights.iter().enumerate() {
        let _ = writeln!(
            o,
            "  {} {} → {}",
            w.label(),
            c.stock_start.weights.get(i).copied().unwrap_or(0),
            c.stock_end.weights.get(i).copied().unwrap_or(0)
        );
    }
    if let Some(i) = c.first_unloadable {
        let _ = writeln!(
            o,
            "warning: the deck cannot load station {} ({}): {}",
            i + 1,
            c.stations[i].name,
            c.stations[i].warnings.first().map_or("", String::as_str)
        );
    }
    if !c.shortfall.is_empty() {
        let _ = writeln!(o);
        let _ = writeln!(
            o,
            "Shortfall: bring these besides the inventory to load every station{}",
            if c.shortfall_verified {
                ""
            } else {
                " (not confirmed: planning with them added still changed the loadings)"
            }
        );
        for s in &c.shortfall {
            let _ = writeln!(o, "  {:>5} × {}", s.count, s.item);
        }
    }
    if !c.unloadable_with_any_stock.is_empty() {
        let _ = writeln!(
            o,
            "warning: no amount of these pieces loads {}: no design of them passes every check there",
            c.unloadable_with_any_stock.join(", ")
        );
    }
}

/// Writes the ship time of the whole cruise (steaming plus time on station) and how many
/// stations are not planned to `o`.
fn totals_text(o: &mut String, c: &Cruise) {
    route_text(o, c);
    let dived = c.stations.iter().filter(|s| s.design.is_some()).count();
    match (c.total_time_h, c.on_station_h) {
        (Some(t), Some(on)) => {
            let _ = writeln!(
                o,
                "Ship time{}: {t:.2} h ({:.1} d) = steaming {:.2} h ({:.1} nm at {} kn) + {on:.2} h \
                 on {dived} stations (the dives and {} h each besides)",
                c.start_utc
                    .as_ref()
                    .map_or(String::new(), |u| format!(" from {u}")),
                t / 24.0,
                c.steaming_h,
                c.steaming_nm,
                crate::mission::validate::fmt_value(c.speed_kn),
                crate::mission::validate::fmt_value(c.station_overhead_h)
            );
        }
        _ => {
            let _ = writeln!(
                o,
                "Ship time: not known (a station's dive does not surface or has no planned bottom time)"
            );
        }
    }
    if !c.all_planned {
        let n = c
            .stations
            .iter()
            .filter(|s| s.design.is_none() || !s.all_checks_pass)
            .count();
        let skipped = c.stations.len() - dived;
        let _ = writeln!(
            o,
            "{n} of {} stations are not planned (no design, or a check fails){}",
            c.stations.len(),
            if skipped > 0 {
                format!("; the ship does not steam to the {skipped} without a design")
            } else {
                String::new()
            }
        );
    }
}

/// Writes where the ship starts (with `--from`) and, for the shortest order, what it saves
/// over the list's own order to `o`.
fn route_text(o: &mut String, c: &Cruise) {
    if let (Some(lat), Some(lon)) = (c.from_latitude_deg, c.from_longitude_deg) {
        let _ = writeln!(o, "Start: the ship at {}", dm(lat, lon));
    }
    if c.order == super::cruise::Order::Shortest {
        let saved_nm = c.file_order_route_nm - c.route_nm;
        let _ = writeln!(
            o,
            "Order: shortest, {:.1} nm station to station against {:.1} nm in file order: \
             {saved_nm:.1} nm and {:.2} h less at {} kn",
            c.route_nm,
            c.file_order_route_nm,
            saved_nm / c.speed_kn,
            crate::mission::validate::fmt_value(c.speed_kn)
        );
    }
}

/// The plan as CSV, one station a row.
pub fn csv(c: &Cruise) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "name",
        "latitude",
        "longitude",
        "depth_m",
        "spheres",
        "ballast_kg",
        "plate_area_m2",
        "descent_time_h",
        "bottom_time_h",
        "ascent_time_h",
        "surfacing_time_h",
        "transit_nm",
        "transit_h",
        "drop_at_h",
        "surfaced_at_h",
        "drift_m",
        "landing_drift_m",
        "drop_latitude",
        "drop_longitude",
        "surface_latitude",
        "surface_longitude",
        "drag_scale",
        "calibrated_from",
        "all_checks_pass",
        "p_fail_sinks",
        "p_fail_descent_time",
        "p_fail_subsidence",
        "p_fail_rises",
        "samples",
        "loading",
    ])?;
    let o = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    for s in &c.stations {
        let f = s.monte_carlo.as_ref().map(|m| m.failure_probability);
        let loading: Vec<String> = s
            .loading
            .iter()
            .map(|l| format!("{} x {}", l.count, l.item))
            .collect();
        w.write_record([
            s.name.clone(),
            s.latitude_deg.to_string(),
            s.longitude_deg.to_string(),
            s.depth_m.to_string(),
            s.design.map_or(String::new(), |d| d.spheres.to_string()),
            o(s.design.map(|d| d.ballast_kg)),
            o(s.design.map(|d| d.plate_area_m2)),
            o(s.descent_time_h),
            o(s.bottom_time_h),
            o(s.ascent_time_h),
            o(s.surfacing_time_h),
            s.transit_nm.to_string(),
            s.transit_h.to_string(),
            s.drop_at_h.to_string(),
            o(s.surfaced_at_h),
            o(s.drift_m),
            o(s.landing_drift_m),
            o(s.drop_latitude_deg),
            o(s.drop_longitude_deg),
            o(s.surface_latitude_deg),
            o(s.surface_longitude_deg),
            s.drag_scale.to_string(),
            s.calibrated_from.join("; "),
            s.all_checks_pass.to_string(),
            o(f.map(|f| f.sinks)),
            o(f.map(|f| f.descent_time)),
            o(f.map(|f| f.subsidence)),
            o(f.map(|f| f.rises)),
            s.monte_carlo
                .as_ref()
                .map_or(String::new(), |m| m.samples.to_string()),
            loading.join("; "),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
