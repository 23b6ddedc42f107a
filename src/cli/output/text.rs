//! The text summary of `simulate`: the report's figures, the calibrated model beside them,
//! the checks and the Monte Carlo.

use super::{CalibratedColumn, Report, check_lines_beside, verdict_lines};
use crate::format::{TEXT_WIDTH, with_unit as opt, wrap};

/// The text summary of `simulate`: the header, the figures, the calibrated model beside them,
/// the checks and their verdict, the deck and the Monte Carlo.
pub fn text(r: &Report) -> String {
    let mut lines = header_lines(r);
    lines.push(String::new());
    lines.extend(row_lines(&figure_rows(r)));
    if let Some(c) = &r.calibrated {
        lines.push(String::new());
        lines.extend(beside_table(r, c));
    }
    lines.push(String::new());
    lines.push("Checks".to_string());
    lines.extend(
        check_lines_beside(&r.checks, r.calibrated.as_ref())
            .into_iter()
            .map(|l| format!("  {l}")),
    );
    if let Some(v) = &r.verdict {
        lines.extend(verdict_lines(v));
    }
    if let Some(c) = &r.calibrated {
        lines.extend(c.footer_lines());
    }
    if let Some(deck) = &r.deck {
        lines.extend(crate::deck::text_block(deck));
    }
    if let Some(mc) = &r.monte_carlo {
        lines.extend(monte_carlo_lines(mc));
    }
    let mut out = String::new();
    for l in lines {
        out.push_str(&l);
        out.push('\n');
    }
    out
}

/// The mission, depth and design lines; a long mission name or path goes on under itself, so
/// that the lines keep to the width.
fn header_lines(r: &Report) -> Vec<String> {
    let mut out: Vec<String> = wrap(
        &format!("{} ({})", r.mission, r.mission_file),
        "",
        TEXT_WIDTH - 10,
    )
    .into_iter()
    .enumerate()
    .map(|(i, l)| {
        format!(
            "{:<10}{}",
            if i == 0 { "Mission" } else { "" },
            l.trim_start()
        )
    })
    .collect();
    out.push(format!("Depth     {:.0} m", r.depth_m));
    out.push(format!(
        "Design    {} spheres, ballast {:.1} kg, plate {:.2} m²",
        r.spheres, r.ballast_kg, r.plate_area_m2
    ));
    out
}

/// Whether the water's density or the net weight changes on the way down (a cast or a
/// density profile): the figures then say where they hold.
fn varying(r: &Report) -> bool {
    r.surface_density_kg_m3 != r.seabed_density_kg_m3 || r.surface_net_weight_kg != r.net_weight_kg
}

/// The figures as (label, value) rows: the water and net weight, then the descent, the ascent,
/// the surfacing and the drift.
fn figure_rows(r: &Report) -> Vec<(&'static str, String)> {
    let mut rows = weight_rows(r);
    rows.extend(descent_rows(r));
    rows.extend(surfacing_rows(r));
    rows
}

/// The water and the net weight in it.
fn weight_rows(r: &Report) -> Vec<(&'static str, String)> {
    let mut rows = Vec::new();
    if varying(r) {
        rows.push((
            "Water",
            format!(
                "{}, {:.2} kg/m³ at the surface, {:.2} at the seabed",
                r.water_model, r.surface_density_kg_m3, r.seabed_density_kg_m3
            ),
        ));
        rows.push((
            "Net weight at the surface",
            format!("{:.2} kg", r.surface_net_weight_kg),
        ));
        rows.push((
            "Least net weight",
            format!(
                "{:.2} kg ({:.1} N down) at {:.0} m",
                r.net_weight_kg, r.net_force_n, r.min_net_weight_depth_m
            ),
        ));
    } else {
        rows.push((
            "Net weight in water",
            format!("{:.2} kg ({:.1} N down)", r.net_weight_kg, r.net_force_n),
        ));
    }
    rows
}

/// Drag, terminal velocity, descent times, landing velocity, subsidence and the ascent.
fn descent_rows(r: &Report) -> Vec<(&'static str, String)> {
    let varying = varying(r);
    vec![
        (
            "Drag",
            format!(
                "{:.1} N·s²/m² · v²  {:+.2} N·s/m · v",
                r.drag_quadratic_n_s2_m2, r.drag_linear_n_s_m
            ),
        ),
        (
            if varying {
                "Terminal velocity, seabed"
            } else {
                "Terminal velocity"
            },
            opt(r.terminal_velocity_m_s, 3, "m/s"),
        ),
        (
            "Descent time (steady)",
            format!(
                "{}  ({})",
                opt(r.descent_time_h, 2, "h"),
                if varying {
                    "Eq. 11 over the column"
                } else {
                    "Eq. 11"
                }
            ),
        ),
        (
            "Descent time (from rest)",
            format!(
                "{}  ({})",
                opt(r.simulated_descent_time_h, 2, "h"),
                r.outcome
            ),
        ),
        ("Landing velocity", opt(r.landing_velocity_m_s, 3, "m/s")),
        (
            "Subsidence",
            format!("{}  (Eq. 12)", opt(r.subsidence_mm, 1, "mm")),
        ),
        (
            "Ascent after release",
            match (r.ascent_velocity_m_s, r.ascent_time_h) {
                (Some(v), Some(t)) => format!(
                    "{v:.3} m/s, {t:.2} h to the surface (lift {:.1} kg)",
                    r.ascent_lift_kg
                ),
                _ => format!(
                    "does not rise: lift {:.1} kg after release",
                    r.ascent_lift_kg
                ),
            },
        ),
    ]
}

/// The surfacing time and the drift of the landing and surfacing points, where known.
fn surfacing_rows(r: &Report) -> Vec<(&'static str, String)> {
    let mut rows = Vec::new();
    if let Some(h) = r.release_after_h {
        rows.push((
            "Surfaces",
            match r.surfacing_time_h {
                Some(t) => format!("{t:.2} h after the drop ({h:.2} h on the seabed)"),
                None => crate::format::MISSING.to_string(),
            },
        ));
    }
    if let (Some(d), Some(b)) = (r.landing_offset_m, r.landing_bearing_deg) {
        rows.push((
            "Drift",
            format!("lands {d:.0} m from the drop, bearing {b:03.0}°"),
        ));
        if let (Some(d), Some(b), Some(dd), Some(bd)) = (
            r.surfacing_offset_m,
            r.surfacing_bearing_deg,
            r.surfacing_from_drop_m,
            r.surfacing_from_drop_bearing_deg,
        ) {
            rows.push((
                "",
                format!("surfaces {d:.0} m from the landing, bearing {b:03.0}°"),
            ));
            rows.push(("", format!("({dd:.0} m, {bd:03.0}° from the drop)")));
        }
    }
    rows
}

/// The rows as lines, labels in a column of 26; a value wider than its column goes on, under
/// itself, on the next lines.
fn row_lines(rows: &[(&str, String)]) -> Vec<String> {
    let mut out = Vec::new();
    for (label, value) in rows {
        if value.chars().count() <= TEXT_WIDTH - 26 {
            out.push(format!("{label:<26}{value}"));
            continue;
        }
        for (i, l) in wrap(value, "", TEXT_WIDTH - 26).into_iter().enumerate() {
            out.push(format!(
                "{:<26}{}",
                if i == 0 { label } else { "" },
                l.trim_start()
            ));
        }
    }
    out
}

/// The mission's model and the calibrated one side by side: the figures that change with the
/// calibration, and the verdict of each.
pub fn beside_table(r: &Report, c: &CalibratedColumn) -> Vec<String> {
    let rows = [
        (
            "Terminal velocity",
            opt(r.terminal_velocity_m_s, 3, "m/s"),
            opt(c.terminal_velocity_m_s, 3, "m/s"),
        ),
        (
            "Descent time (steady)",
            opt(r.descent_time_h, 2, "h"),
            opt(c.descent_time_h, 2, "h"),
        ),
        (
            "Descent time (from rest)",
            opt(r.simulated_descent_time_h, 2, "h"),
            opt(c.simulated_descent_time_h, 2, "h"),
        ),
        (
            "Subsidence",
            opt(r.subsidence_mm, 1, "mm"),
            opt(c.subsidence_mm, 1, "mm"),
        ),
        (
            "Log's dive, landing",
            c.model_landing_min
                .map_or_else(|| "does not land".to_string(), |t| format!("{t:.1} min")),
            format!(
                "{:.1} min (the log: {:.1} min)",
                c.calibrated_landing_min, c.observed_landing_min
            ),
        ),
    ];
    let d = &c.log_dive;
    let mut out = wrap(
        &format!(
            "Beside the mission's model: the model {}, for the log's dive: {} spheres, ballast {:.1}\u{a0}kg, plate {:.2}\u{a0}m², {:.0}\u{a0}m",
            c.label, d.spheres, d.ballast_kg, d.plate_area_m2, d.depth_m
        ),
        "",
        TEXT_WIDTH,
    );
    out.push(format!(
        "{:<26}{:<20}{}",
        "Prediction", "mission's model", "calibrated"
    ));
    out.extend(
        rows.iter()
            .map(|(label, a, b)| format!("{label:<26}{a:<20}{b}")),
    );
    out
}

/// The Monte Carlo block of the text summary.
pub fn monte_carlo_lines(mc: &crate::montecarlo::MonteCarlo) -> Vec<String> {
    let p = |x: Option<crate::montecarlo::Percentiles>, decimals: usize, unit: &str| match x {
        Some(q) => format!(
            "{:.decimals$} / {:.decimals$} / {:.decimals$} {unit}",
            q.p5, q.p50, q.p95
        ),
        None => crate::format::MISSING.to_string(),
    };
    let f = &mc.failure_probability;
    vec![
        String::new(),
        format!(
            "Monte Carlo               {} samples, seed {}, {} land (p5 / p50 / p95)",
            mc.samples, mc.seed, mc.landed
        ),
        format!("  descent time            {}", p(mc.descent_time_h, 2, "h")),
        format!(
            "  landing velocity        {}",
            p(mc.landing_velocity_m_s, 3, "m/s")
        ),
        format!("  subsidence              {}", p(mc.subsidence_mm, 1, "mm")),
        format!("  ascent time             {}", p(mc.ascent_time_h, 2, "h")),
        format!(
            "  P(fail)                 sinks {:.3}, descent time {:.3}, subsidence {:.3}, rises {:.3}",
            f.sinks, f.descent_time, f.subsidence, f.rises
        ),
    ]
}
