//! The sheet as a self-contained HTML page with print styles.

use std::fmt::Write as _;

pub use crate::html::escape_html;

use super::Sheet;
use super::figures::{
    ascent_line, calibrated_heading, checklist, checks, drift_lines, follows, monte_carlo_heading,
    monte_carlo_note, predictions, shipped_line, verdict,
};
use super::svg::descent_svg;

/// The HTML page.
pub(super) fn html(s: &Sheet) -> String {
    let e = escape_html;
    let mut h = String::new();
    let title = format!("Pre-dive sheet: {}", s.mission_name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n\
         body {{ font-family: sans-serif; font-size: 10pt; margin: 1.5em; color: #111; }}\n\
         h1, .verdict {{ font-size: 15pt; margin: 0 0 0.1em 0; }} .verdict {{ font-weight: bold; margin: 0.3em 0 0.1em 0; }} h2 {{ font-size: 11pt; border-bottom: 1px solid #999; margin: 0.8em 0 0.25em 0; }}\n\
         p, ul {{ margin: 0.25em 0; }} ul {{ padding-left: 1.4em; }}\n\
         table {{ border-collapse: collapse; margin: 0.2em 0; width: 100%; }} td, th {{ border: 1px solid #bbb; padding: 0.1em 0.4em; text-align: left; }}\n\
         td.num {{ text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }} .fail {{ font-weight: bold; }}\n\
         .checklist td {{ height: 1.2em; }} td:first-child {{ white-space: nowrap; }} .box {{ font-size: 10pt; width: 1.2em; }} .small {{ color: #555; font-size: 8.5pt; }}\n\
         svg {{ width: 100%; height: auto; display: block; }}\n\
         @media print {{ body {{ margin: 0; font-size: 8.5pt; }} h2 {{ break-after: avoid; margin: 0.5em 0 0.2em 0; }} .verdict + p, .verdict + div {{ margin-top: 0.1em; }} table, svg {{ break-inside: avoid; }} }}\n\
         @page {{ size: A4; margin: 12mm; }}\n\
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
    // The verdict first, as big as the title: it is what the deck reads first.
    let _ = writeln!(
        h,
        "<p class=\"verdict {}\">{}</p>",
        s.verdict.kind.key(),
        e(&verdict(s))
    );
    if let Some(f) = follows(s) {
        let _ = writeln!(h, "<p>{}</p>", e(&f));
    }
    h.push_str("<h2>Site and design</h2>\n<table>\n");
    let d = &s.design;
    let pairs = [
        ("Site", s.site.clone()),
        ("Flotation spheres", format!("{}", d.spheres)),
        ("Water depth", format!("{:.0} m", s.depth_m)),
        ("Ballast (weight stack)", format!("{:.1} kg", d.ballast_kg)),
        ("Water", s.water.clone()),
        ("Plate area", format!("{:.2} m²", d.plate_area_m2)),
    ];
    for pair in pairs.chunks(2) {
        h.push_str("<tr>");
        for (k, v) in pair {
            let _ = write!(h, "<th>{}</th><td>{}</td>", e(k), e(v));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n<h2>Predictions</h2>\n<table>\n");
    let cal_head = calibrated_heading(s);
    let mc_head = monte_carlo_heading(s);
    h.push_str("<tr><th>Figure</th><th>Mission's model</th>");
    if let Some(c) = &cal_head {
        let _ = write!(h, "<th>{}</th>", e(c));
    }
    if let Some(m) = &mc_head {
        let _ = write!(h, "<th colspan=\"3\">{}</th>", e(m));
    }
    h.push_str("</tr>\n");
    for r in predictions(s) {
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"num\">{}</td>",
            e(&r.label),
            e(&r.nominal)
        );
        if cal_head.is_some() {
            let _ = write!(h, "<td class=\"num cal\">{}</td>", e(&r.calibrated));
        }
        if mc_head.is_some() {
            for c in &r.band {
                let _ = write!(h, "<td class=\"num\">{}</td>", e(c));
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n<h2>Checks</h2>\n<table>\n<tr><th></th><th>Check</th><th>Value</th><th>Limit</th><th>Margin</th>");
    if cal_head.is_some() {
        h.push_str("<th>Calibrated</th>");
    }
    if mc_head.is_some() {
        h.push_str("<th>P(fail)</th>");
    }
    h.push_str("</tr>\n");
    for row in checks(s) {
        let class = if row.fails() { " class=\"fail\"" } else { "" };
        let _ = write!(
            h,
            "<tr{class}><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>",
            e(&row.mark),
            e(&row.name),
            e(&row.value),
            e(&row.limit),
            e(&row.margin)
        );
        if cal_head.is_some() {
            let _ = write!(h, "<td class=\"num cal\">{}</td>", e(&row.calibrated));
        }
        if mc_head.is_some() {
            let _ = write!(h, "<td class=\"num\">{}</td>", e(&row.p_fail));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    if let Some(l) = shipped_line(s) {
        let _ = writeln!(h, "<p class=\"small\">{}</p>", e(&l));
    }
    if let Some(n) = monte_carlo_note(s) {
        let _ = writeln!(h, "<p class=\"small\">{}</p>", e(&n));
    }
    if !s.assessment.warnings.is_empty() || !s.notes.is_empty() {
        h.push_str("<ul class=\"small\">\n");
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
    h.push_str("\n<h2>Deck checklist</h2>\n<table class=\"checklist\">\n");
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
