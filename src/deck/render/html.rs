//! The cruise's printable HTML: the summary page (the table of stations, where to drop and
//! where each lander surfaces, the shortfall, the timeline) and each station's pre-dive sheet.

use std::fmt::Write as _;

use super::{h, p_fail};
use crate::deck::cruise::Cruise;
use crate::html::escape_html;

/// The timeline as inline SVG: one bar per station on the ship's clock (transit, deployment,
/// descent, bottom, ascent, recovery).
pub fn timeline_svg(c: &Cruise) -> String {
    let total = c
        .stations
        .iter()
        .filter_map(|s| s.depart_at_h.or(s.surfaced_at_h).or(Some(s.drop_at_h)))
        .fold(0.0_f64, f64::max)
        .max(1.0);
    let row = 22.0;
    let (left, width) = (140.0, 600.0);
    let bottom = 10.0 + row * c.stations.len() as f64;
    let height = bottom + 58.0;
    let x = |t: f64| left + width * t / total;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0}\" height=\"{height:.0}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n",
        left + width + 20.0
    );
    hour_ticks(&mut svg, total, (left, width), bottom);
    for (i, s) in c.stations.iter().enumerate() {
        let y = 10.0 + row * i as f64;
        let _ = writeln!(
            svg,
            "<text x=\"4\" y=\"{:.1}\">{}</text>",
            y + 13.0,
            escape_html(&s.name)
        );
        let t0 = s.drop_at_h;
        let on_station = (s.design.is_some()).then_some(c.station_overhead_h / 2.0);
        let mut t = s.arrive_at_h - s.transit_h;
        for (dt, colour, what) in [
            (Some(s.transit_h), "#cccccc", "transit"),
            (on_station, "#44aa99", "deployment"),
        ] {
            if let Some(dt) = dt.filter(|&x| x > 0.0) {
                let _ = writeln!(
                    svg,
                    "<rect x=\"{:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"16\" fill=\"{colour}\"><title>{what} {dt:.2} h</title></rect>",
                    x(t),
                    (x(t + dt) - x(t)).max(0.5)
                );
            }
            t += dt.unwrap_or(0.0);
        }
        let parts = [
            (s.descent_time_h, "#4477aa", "descent"),
            (
                s.bottom_time_h.filter(|_| s.design.is_some()),
                "#999999",
                "bottom",
            ),
            (s.ascent_time_h, "#ee7733", "ascent"),
            (
                on_station.filter(|_| s.surfaced_at_h.is_some()),
                "#44aa99",
                "recovery",
            ),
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
    legend(&mut svg, 4.0, bottom + 46.0);
    svg.push_str("</svg>");
    svg
}

/// The colours of the timeline's parts and what each means, in the legend's order.
const PARTS: [(&str, &str); 5] = [
    ("#cccccc", "steaming"),
    ("#44aa99", "deployment, recovery"),
    ("#4477aa", "descent"),
    ("#999999", "bottom"),
    ("#ee7733", "ascent"),
];

/// Hours between the timeline's ticks: the first of 1, 2, 3, 6, 12 h, then whole multiples of a
/// day, that keeps the axis to at most 12 ticks over `total_h`.
pub(super) fn tick_step_h(total_h: f64) -> f64 {
    for step in [1.0, 2.0, 3.0, 6.0, 12.0, 24.0, 48.0] {
        if total_h / step <= 12.0 {
            return step;
        }
    }
    (total_h / 12.0 / 24.0).ceil() * 24.0
}

/// Writes the hour ticks under the bars, with a faint line up through them and the hours from
/// the start (`left`, `width`: the plot's x and width in px; `bottom`: the bars' foot, px).
fn hour_ticks(svg: &mut String, total_h: f64, (left, width): (f64, f64), bottom: f64) {
    let step = tick_step_h(total_h);
    let _ = writeln!(
        svg,
        "<line x1=\"{left}\" y1=\"{bottom:.1}\" x2=\"{:.1}\" y2=\"{bottom:.1}\" stroke=\"#000\"/>",
        left + width
    );
    let mut k = 0.0;
    while k * step <= total_h + 1e-9 {
        let t = k * step;
        let xt = left + width * t / total_h;
        let _ = writeln!(
            svg,
            "<line class=\"tick\" x1=\"{xt:.1}\" y1=\"6\" x2=\"{xt:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>\
             <line x1=\"{xt:.1}\" y1=\"{bottom:.1}\" x2=\"{xt:.1}\" y2=\"{:.1}\" stroke=\"#000\"/>\
             <text x=\"{xt:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{t:.0} h</text>",
            bottom,
            bottom + 4.0,
            bottom + 16.0
        );
        k += 1.0;
    }
    let _ = writeln!(
        svg,
        "<text x=\"{left}\" y=\"{:.1}\">hours from the start ({step:.0} h a tick)</text>",
        bottom + 30.0
    );
}

/// Writes the legend: a swatch and a word for each part of a bar, from `left` at height `y`.
fn legend(svg: &mut String, left: f64, y: f64) {
    let mut at = left;
    for (colour, what) in PARTS {
        let _ = writeln!(
            svg,
            "<g class=\"legend\"><rect x=\"{at:.1}\" y=\"{:.1}\" width=\"12\" height=\"12\" \
             fill=\"{colour}\" stroke=\"#888\"/><text x=\"{:.1}\" y=\"{y:.1}\">{what}</text></g>",
            y - 10.0,
            at + 16.0
        );
        at += 16.0 + 6.2 * what.len() as f64 + 12.0;
    }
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
    stations_table(&mut o, c);
    positions_table(&mut o, c);
    if !c.shortfall.is_empty() {
        o.push_str("<h2>Shortfall: bring these besides the inventory</h2>\n<ul>\n");
        for s in &c.shortfall {
            let _ = writeln!(o, "<li>{} × {}</li>", s.count, escape_html(&s.item));
        }
        o.push_str("</ul>\n");
    }
    let _ = writeln!(
        o,
        "<h2>Timeline</h2>\n<p>Ship time from the start{}: {} h; transit at {} kn, {} h on each station besides the dive.</p>",
        c.start_utc
            .as_ref()
            .map_or(String::new(), |u| format!(" ({})", escape_html(u))),
        h(c.total_time_h),
        crate::mission::validate::fmt_value(c.speed_kn),
        crate::mission::validate::fmt_value(c.station_overhead_h)
    );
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

/// Writes the table of stations (design, dive and ship times, checks) to `o`.
fn stations_table(o: &mut String, c: &Cruise) {
    o.push_str("<table>\n<tr><th>#</th><th>station</th><th>depth m</th><th>spheres</th><th>ballast kg</th><th>plate m²</th><th>descent h</th><th>bottom h</th><th>ascent h</th><th>transit nm</th><th>transit h</th><th>drop at h</th><th>surfaced at h</th><th>checks</th><th>P(fail) largest</th></tr>\n");
    for (i, s) in c.stations.iter().enumerate() {
        let d = s.design;
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{}</td><td>{:.0}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{:.2}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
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
            s.transit_nm,
            s.transit_h,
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
}

/// Writes the table of where to drop each lander and where it surfaces to `o`.
fn positions_table(o: &mut String, c: &Cruise) {
    o.push_str("</table>\n<h2>Where to drop, where it surfaces</h2>\n<table>\n<tr><th>station</th><th>station position</th><th>drop at</th><th>drift down m</th><th>surfaces at</th><th>from the drop m</th><th>drag scale</th><th>learned from</th></tr>\n");
    let pos = |lat: Option<f64>, lon: Option<f64>| match (lat, lon) {
        (Some(a), Some(b)) => super::dm(a, b),
        _ => "—".to_string(),
    };
    for s in &c.stations {
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape_html(&s.name),
            pos(Some(s.latitude_deg), Some(s.longitude_deg)),
            pos(s.drop_latitude_deg, s.drop_longitude_deg),
            s.landing_drift_m.map_or("—".into(), |d| format!("{d:.0}")),
            pos(s.surface_latitude_deg, s.surface_longitude_deg),
            s.drift_m.map_or("—".into(), |d| format!("{d:.0}")),
            crate::mission::validate::fmt_value(s.drag_scale),
            if s.calibrated_from.is_empty() {
                "—".to_string()
            } else {
                escape_html(&s.calibrated_from.join(", "))
            }
        );
    }
    o.push_str("</table>\n");
}
