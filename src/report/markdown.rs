//! The sheet as Markdown (the plot as inline SVG).

use std::fmt::Write as _;

use super::Sheet;
use super::figures::{ascent_line, checklist, checks, drift_lines, predictions};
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
    let mc_head = match &s.monte_carlo {
        Some(x) => format!("Monte Carlo ({} samples, seed {})", x.samples, x.seed),
        None => "no Monte Carlo".to_string(),
    };
    let _ = writeln!(
        m,
        "\n## Predictions\n\n| Figure | Nominal | p5 | p50 | p95 |\n|---|---|---|---|---|"
    );
    for (label, nominal, [a, b, c]) in predictions(s) {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} |",
            e(&label),
            e(&nominal),
            e(&a),
            e(&b),
            e(&c)
        );
    }
    let _ = writeln!(m, "\nPercentiles: {}.", e(&mc_head));
    m.push_str("\n## Checks\n\n| | Check | Value | Limit | Margin | P(fail) |\n|---|---|---|---|---|---|\n");
    for row in checks(s) {
        let cells: Vec<String> = row.iter().map(|c| e(c)).collect();
        let _ = writeln!(m, "| {} |", cells.join(" | "));
    }
    let ready = s.assessment.feasible() && s.plan.ascent.rises();
    let _ = writeln!(
        m,
        "\n**{}**\n",
        if ready {
            "READY: every check passes"
        } else {
            "NOT READY: a check fails"
        }
    );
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
