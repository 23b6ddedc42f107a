//! The sheet as Markdown (the plot as inline SVG).

use std::fmt::Write as _;

use super::Sheet;
use super::figures::{
    ascent_line, calibrated_heading, checklist, checks, drift_lines, follows, monte_carlo_heading,
    monte_carlo_note, predictions, shipped_line, verdict,
};
use super::svg::descent_svg;

/// Escapes text for Markdown (table cells included): punctuation Markdown acts on is
/// backslash-escaped and `<`, `>`, `&` become HTML entities.
pub fn escape_markdown(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' | '`' | '*' | '_' | '[' | ']' | '|' | '#' | '!' => {
                out.push('\\');
                out.push(c);
            }
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\n' | '\r' => out.push(' '),
            _ => out.push(c),
        }
    }
    out
}

/// The Markdown page.
pub(super) fn markdown(s: &Sheet) -> String {
    let e = escape_markdown;
    let mut m = String::new();
    let _ = writeln!(m, "# Pre-dive sheet: {}\n", e(&s.mission_name));
    let _ = writeln!(
        m,
        "Mission file {} · model fingerprint {} · lander {}\n",
        e(&s.mission_file),
        e(&s.fingerprint),
        env!("CARGO_PKG_VERSION")
    );
    // The verdict first, as big as the title: it is what the deck reads first.
    let _ = writeln!(m, "# {}\n", e(&verdict(s)));
    if let Some(f) = follows(s) {
        let _ = writeln!(m, "{}\n", e(&f));
    }
    let d = &s.design;
    m.push_str("## Site and design\n\n| | |\n|---|---|\n");
    for (k, v) in [
        ("Site", s.site.clone()),
        ("Water depth", format!("{:.0} m", s.depth_m)),
        ("Water", s.water.clone()),
        ("Flotation spheres", format!("{}", d.spheres)),
        ("Ballast (weight stack)", format!("{:.1} kg", d.ballast_kg)),
        ("Plate area", format!("{:.2} m²", d.plate_area_m2)),
    ] {
        let _ = writeln!(m, "| {} | {} |", e(k), e(&v));
    }
    let cal_head = calibrated_heading(s);
    let mc_head = monte_carlo_heading(s);
    let mut head = vec!["Figure".to_string(), "Mission's model".to_string()];
    head.extend(cal_head.iter().map(|c| e(c)));
    if mc_head.is_some() {
        head.extend(["p5", "p50", "p95"].map(String::from));
    }
    let _ = writeln!(
        m,
        "\n## Predictions\n\n| {} |\n|{}",
        head.join(" | "),
        "---|".repeat(head.len())
    );
    for r in predictions(s) {
        let mut cells = vec![e(&r.label), e(&r.nominal)];
        if cal_head.is_some() {
            cells.push(e(&r.calibrated));
        }
        if mc_head.is_some() {
            cells.extend(r.band.iter().map(|c| e(c)));
        }
        let _ = writeln!(m, "| {} |", cells.join(" | "));
    }
    if let Some(h) = &mc_head {
        let _ = writeln!(m, "\nPercentiles: {}.", e(h));
    }
    if let Some(n) = monte_carlo_note(s) {
        let _ = writeln!(m, "\n{}", e(&n));
    }
    let mut head: Vec<String> = ["", "Check", "Value", "Limit", "Margin"]
        .map(String::from)
        .to_vec();
    if cal_head.is_some() {
        head.push("Calibrated".into());
    }
    if mc_head.is_some() {
        head.push("P(fail)".into());
    }
    let _ = writeln!(
        m,
        "\n## Checks\n\n| {} |\n|{}",
        head.join(" | "),
        "---|".repeat(head.len())
    );
    for row in checks(s) {
        let mut cells = vec![
            e(&row.mark),
            e(&row.name),
            e(&row.value),
            e(&row.limit),
            e(&row.margin),
        ];
        if cal_head.is_some() {
            cells.push(e(&row.calibrated));
        }
        if mc_head.is_some() {
            cells.push(e(&row.p_fail));
        }
        let _ = writeln!(m, "| {} |", cells.join(" | "));
    }
    m.push('\n');
    if let Some(l) = shipped_line(s) {
        let _ = writeln!(m, "{}\n", e(&l));
    }
    for w in &s.assessment.warnings {
        let _ = writeln!(m, "- warning: {}", e(&w.to_string()));
    }
    for n in &s.notes {
        let _ = writeln!(m, "- warning: {}", e(n));
    }
    let _ = writeln!(m, "\n## Ascent and drift\n\n- {}", e(&ascent_line(s)));
    for l in drift_lines(s) {
        let _ = writeln!(m, "- {}", e(&l));
    }
    m.push_str("\n## Descent\n\n");
    m.push_str(&descent_svg(s));
    m.push_str("\n\n## Deck checklist\n\n");
    for (item, blank) in checklist(s) {
        // The blanks are this program's own text: underscores stay underscores.
        let _ = writeln!(m, "- [ ] {}: `{}`", e(&item), blank);
    }
    m
}
