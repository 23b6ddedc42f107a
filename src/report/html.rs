//! The sheet as a self-contained HTML page with print styles.

use std::fmt::Write as _;

use super::Sheet;
use super::figures::{ascent_line, checklist, checks, drift_lines, predictions};
use super::svg::descent_svg;

/// Escapes text for HTML element content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The HTML page.
pub(super) fn html(s: &Sheet) -> String {
    let e = escape_html;
    let mut h = String::new();
    let title = format!("Pre-dive sheet: {}", s.mission_name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n\
         body {{ font-family: sans-serif; font-size: 11pt; margin: 1.5em; color: #111; }}\n\
         h1 {{ font-size: 16pt; margin-bottom: 0.2em; }} h2 {{ font-size: 12.5pt; border-bottom: 1px solid #999; margin-top: 1.2em; }}\n\
         table {{ border-collapse: collapse; margin: 0.4em 0; }} td, th {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; }}\n\
         td.num {{ text-align: right; font-variant-numeric: tabular-nums; }} .fail {{ font-weight: bold; }}\n\
         .checklist td {{ height: 2em; }} .box {{ font-size: 14pt; }} .small {{ color: #555; font-size: 9pt; }}\n\
         @media print {{ body {{ margin: 0; }} h2 {{ break-after: avoid; }} table, svg {{ break-inside: avoid; }} }}\n\
         @page {{ size: A4; margin: 15mm; }}\n\
         </style>\n</head>\n<body>\n",
        e(&title)
    );
    let _ = writeln!(h, "<h1>{}</h1>", e(&title));
    let _ = writeln!(
        h,
        "<p class=\"small\">Mission file {} · model fingerprint {} · lander {}</p>",
        e(&s.mission_file),
        e(&s.fingerprint),
        env!("CARGO_PKG_VERSION")
    );
    h.push_str("<h2>Site and design</h2>\n<table>\n");
    let d = &s.design;
    for (k, v) in [
        ("Site", s.site.clone()),
        ("Water depth", format!("{:.0} m", s.depth_m)),
        ("Water", s.water.clone()),
        ("Flotation spheres", format!("{}", d.spheres)),
        ("Ballast (weight stack)", format!("{:.1} kg", d.ballast_kg)),
        ("Plate area", format!("{:.2} m²", d.plate_area_m2)),
    ] {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", e(k), e(&v));
    }
    h.push_str("</table>\n<h2>Predictions</h2>\n<table>\n");
    let mc_head = match &s.monte_carlo {
        Some(m) => format!(
            "Monte Carlo, {} samples, seed {}: p5 / p50 / p95",
            m.samples, m.seed
        ),
        None => "no Monte Carlo".to_string(),
    };
    let _ = writeln!(
        h,
        "<tr><th>Figure</th><th>Nominal</th><th colspan=\"3\">{}</th></tr>",
        e(&mc_head)
    );
    for (label, nominal, [a, b, c]) in predictions(s) {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            e(&label),
            e(&nominal),
            e(&a),
            e(&b),
            e(&c)
        );
    }
    h.push_str("</table>\n<h2>Checks</h2>\n<table>\n<tr><th></th><th>Check</th><th>Value</th><th>Limit</th><th>Margin</th><th>P(fail)</th></tr>\n");
    for row in checks(s) {
        let class = if row[0].contains("FAIL") {
            " class=\"fail\""
        } else {
            ""
        };
        let _ = write!(h, "<tr{class}>");
        for (i, cell) in row.iter().enumerate() {
            let num_class = if i >= 2 { " class=\"num\"" } else { "" };
            let _ = write!(h, "<td{num_class}>{}</td>", e(cell));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    let ready = s.assessment.feasible() && s.plan.ascent.rises();
    let _ = writeln!(
        h,
        "<p><strong>{}</strong></p>",
        if ready {
            "READY: every check passes"
        } else {
            "NOT READY: a check fails"
        }
    );
    if !s.assessment.warnings.is_empty() || !s.notes.is_empty() {
        h.push_str("<ul>\n");
        for w in &s.assessment.warnings {
            let _ = writeln!(h, "<li>warning: {}</li>", e(&w.to_string()));
        }
        for n in &s.notes {
            let _ = writeln!(h, "<li>warning: {}</li>", e(n));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("<h2>Ascent and drift</h2>\n<ul>\n");
    let _ = writeln!(h, "<li>{}</li>", e(&ascent_line(s)));
    for l in drift_lines(s) {
        let _ = writeln!(h, "<li>{}</li>", e(&l));
    }
    h.push_str("</ul>\n<h2>Descent</h2>\n");
    h.push_str(&descent_svg(s));
    h.push_str("\n<p class=\"small\">Simulated descent from rest (line)");
    if s.monte_carlo.is_some() {
        h.push_str(", Monte Carlo 5–95 % band (shaded)");
    }
    h.push_str(", seabed (brown).</p>\n<h2>Deck checklist</h2>\n<table class=\"checklist\">\n");
    for (item, blank) in checklist(s) {
        let _ = writeln!(
            h,
            "<tr><td class=\"box\">☐</td><td>{}</td><td>{}</td></tr>",
            e(&item),
            e(&blank)
        );
    }
    h.push_str("</table>\n</body>\n</html>\n");
    h
}
