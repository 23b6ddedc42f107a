//! The cruise plan as text, CSV, JSON and one printable HTML (a pre-dive sheet per station and
//! a summary page with the timeline). Pure: values in, text out.

use std::fmt::Write as _;

use super::cruise::{Cruise, StationPlan};
use crate::html::escape_html;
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

fn h(v: Option<f64>) -> String {
    crate::format::fixed(v, 2)
}

fn p_fail(s: &StationPlan) -> String {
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
        "{:<3} {:<12} {:>6} {:>3} {:>7} {:>5} {:>6} {:>6} {:>6} {:>7} {:>7}  {:<6} P(fail) largest",
        "#",
        "station",
        "depth",
        "N",
        "ballast",
        "plate",
        "desc h",
        "bot h",
        "asc h",
        "surf h",
        "at h",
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
            "{:<3} {:<12} {:>6.0} {:>3} {:>7} {:>5} {:>6} {:>6} {:>6} {:>7} {:>7}  {:<6} {}",
            i + 1,
            s.name,
            s.depth_m,
            n,
            b,
            a,
            h(s.descent_time_h),
            h(s.bottom_time_h),
            h(s.ascent_time_h),
            h(s.surfacing_time_h),
            h(s.surfaced_at_h),
            checks,
            p_fail(s)
        );
    }
    for (i, s) in c.stations.iter().enumerate() {
        let _ = writeln!(o);
        let _ = writeln!(
            o,
            "{} {} ({:.4}°N {:.4}°E, {:.0} m): {}",
            i + 1,
            s.name,
            s.latitude_deg,
            s.longitude_deg,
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
        if let Some(d) = s.drift_m {
            let _ = writeln!(o, "  drift: surfaces {d:.0} m from the drop");
        }
        for w in &s.warnings {
            let _ = writeln!(o, "  warning: {w}");
        }
    }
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
    match c.total_time_h {
        Some(t) => {
            let _ = writeln!(
                o,
                "Ship time, first drop to last surfacing: {t:.2} h (dives back to back, no transit)"
            );
        }
        None => {
            let _ = writeln!(
                o,
                "Ship time: not known (a station has no design or no planned bottom time)"
            );
        }
    }
    o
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
        "drop_at_h",
        "surfaced_at_h",
        "drift_m",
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
            s.drop_at_h.to_string(),
            o(s.surfaced_at_h),
            o(s.drift_m),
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

/// The timeline as inline SVG: one bar per station (descent, bottom, ascent) on the ship's
/// clock.
pub fn timeline_svg(c: &Cruise) -> String {
    let total = c
        .stations
        .iter()
        .filter_map(|s| s.surfaced_at_h.or(Some(s.drop_at_h)))
        .fold(0.0_f64, f64::max)
        .max(1.0);
    let row = 22.0;
    let (left, width) = (140.0, 600.0);
    let height = row * c.stations.len() as f64 + 40.0;
    let x = |t: f64| left + width * t / total;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0}\" height=\"{height:.0}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n",
        left + width + 20.0
    );
    for (i, s) in c.stations.iter().enumerate() {
        let y = 10.0 + row * i as f64;
        let _ = writeln!(
            svg,
            "<text x=\"4\" y=\"{:.1}\">{}</text>",
            y + 13.0,
            escape_html(&s.name)
        );
        let t0 = s.drop_at_h;
        let parts = [
            (s.descent_time_h, "#4477aa", "descent"),
            (
                s.bottom_time_h.filter(|_| s.design.is_some()),
                "#999999",
                "bottom",
            ),
            (s.ascent_time_h, "#ee7733", "ascent"),
        ];
        let mut t = t0;
        for (dt, colour, what) in parts {
            if let Some(dt) = dt {
                let _ = writeln!(
                    svg,
                    "<rect x=\"{:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"16\" fill=\"{colour}\"><title>{what} {dt:.2} h</title></rect>",
                    x(t),
                    (x(t + dt) - x(t)).max(0.5)
                );
                t += dt;
            }
        }
        if s.design.is_none() {
            let _ = writeln!(
                svg,
                "<text x=\"{:.1}\" y=\"{:.1}\">not planned</text>",
                x(t0),
                y + 13.0
            );
        }
    }
    let y = 10.0 + row * c.stations.len() as f64 + 14.0;
    let _ = writeln!(
        svg,
        "<text x=\"{left}\" y=\"{y:.1}\">0 h</text><text x=\"{:.1}\" y=\"{y:.1}\" text-anchor=\"end\">{total:.1} h</text>",
        left + width
    );
    svg.push_str("</svg>");
    svg
}

/// One printable HTML: the cruise summary page (table and timeline), then `sheets` — each
/// station's pre-dive sheet as the face that calls this rendered it (`report::render`) — one page
/// each.
pub fn html(c: &Cruise, sheets: &[String]) -> String {
    let style = sheets
        .first()
        .and_then(|s| {
            let a = s.find("<style>")? + "<style>".len();
            let b = s.find("</style>")?;
            s.get(a..b).map(str::to_string)
        })
        .unwrap_or_default();
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Cruise plan: {}</title>\n<style>{style}\n\
         section.page {{ page-break-after: always; break-after: page; }}\n</style>\n</head>\n<body>\n",
        escape_html(&c.mission)
    );
    let _ = writeln!(
        o,
        "<section class=\"page\">\n<h1>Cruise plan: {}</h1>\n<p>{} stations; weight stacks {}.</p>",
        escape_html(&c.mission),
        c.stations.len(),
        if c.weights_recovered {
            "recovered"
        } else {
            "stay on the seabed"
        }
    );
    o.push_str("<table>\n<tr><th>#</th><th>station</th><th>depth m</th><th>spheres</th><th>ballast kg</th><th>plate m²</th><th>descent h</th><th>bottom h</th><th>ascent h</th><th>drop at h</th><th>surfaced at h</th><th>checks</th><th>P(fail) largest</th></tr>\n");
    for (i, s) in c.stations.iter().enumerate() {
        let d = s.design;
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{}</td><td>{:.0}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            i + 1,
            escape_html(&s.name),
            s.depth_m,
            d.map_or(crate::format::MISSING.into(), |d| d.spheres.to_string()),
            d.map_or(crate::format::MISSING.into(), |d| format!(
                "{:.1}",
                d.ballast_kg
            )),
            d.map_or(crate::format::MISSING.into(), |d| format!(
                "{:.2}",
                d.plate_area_m2
            )),
            h(s.descent_time_h),
            h(s.bottom_time_h),
            h(s.ascent_time_h),
            s.drop_at_h,
            h(s.surfaced_at_h),
            if d.is_none() {
                "not planned"
            } else if s.all_checks_pass {
                "✓ all pass"
            } else {
                "✗ FAIL"
            },
            escape_html(&p_fail(s))
        );
    }
    o.push_str("</table>\n<h2>Timeline (dives back to back)</h2>\n");
    o.push_str(&timeline_svg(c));
    o.push('\n');
    for s in &c.stations {
        for w in &s.warnings {
            let _ = writeln!(
                o,
                "<p>warning ({}): {}</p>",
                escape_html(&s.name),
                escape_html(w)
            );
        }
    }
    o.push_str("</section>\n");
    for sheet in sheets {
        let body = sheet
            .find("<body>")
            .and_then(|a| {
                let b = sheet.rfind("</body>")?;
                sheet.get(a + "<body>".len()..b)
            })
            .unwrap_or(sheet);
        let _ = writeln!(o, "<section class=\"page\">{body}</section>");
    }
    o.push_str("</body>\n</html>\n");
    o
}
