//! The text summary of `simulate`: the report's figures, the calibrated model beside them,
//! the checks and the Monte Carlo.

use super::{CalibratedColumn, Report, check_lines_beside, summary_line};
use crate::format::{TEXT_WIDTH, with_unit as opt, wrap};

/// The text summary of `simulate`.
pub fn text(r: &Report) -> String {
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    // A long mission name or path goes on under itself, so that the lines keep to the width.
    for (i, l) in wrap(
        &format!("{} ({})", r.mission, r.mission_file),
        "",
        TEXT_WIDTH - 10,
    )
    .into_iter()
    .enumerate()
    {
        line(format!(
            "{:<10}{}",
            if i == 0 { "Mission" } else { "" },
            l.trim_start()
        ));
    }
    line(format!("Depth     {:.0} m", r.depth_m));
    line(format!(
        "Design    {} spheres, ballast {:.1} kg, plate {:.2} m²",
        r.spheres, r.ballast_kg, r.plate_area_m2
    ));
    line(String::new());
    let varying = r.surface_density_kg_m3 != r.seabed_density_kg_m3
        || r.surface_net_weight_kg != r.net_weight_kg;
    let mut rows = Vec::new();
    if varying {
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
    rows.extend([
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
    ]);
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
    // A value wider than the column goes on, under itself, on the next lines.
    for (label, value) in rows {
        if value.chars().count() <= TEXT_WIDTH - 26 {
            line(format!("{label:<26}{value}"));
            continue;
        }
        for (i, l) in wrap(&value, "", TEXT_WIDTH - 26).into_iter().enumerate() {
            line(format!(
                "{:<26}{}",
                if i == 0 { label } else { "" },
                l.trim_start()
            ));
        }
    }
    if let Some(c) = &r.calibrated {
        line(String::new());
        for l in beside_table(r, c) {
            line(l);
        }
    }
    line(String::new());
    line("Checks".to_string());
    for l in check_lines_beside(&r.checks, r.calibrated.as_ref()) {
        line(format!("  {l}"));
    }
    line(summary_line(&r.checks));
    if let Some(c) = &r.calibrated {
        for l in c.footer_lines() {
            line(l);
        }
    }
    if let Some(deck) = &r.deck {
        for l in crate::deck::text_block(deck) {
            line(l);
        }
    }
    if let Some(mc) = &r.monte_carlo {
        for l in monte_carlo_lines(mc) {
            line(l);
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
