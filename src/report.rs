//! The pre-dive sheet: one self-contained, printable page (HTML, or Markdown) with the mission,
//! the site, the design, the predictions with their uncertainty, the checks, the ascent and
//! drift, the descent plot as inline SVG, and a checklist with blanks for the deck crew.
//!
//! Pure: [`prepare`] computes the figures, [`render`] turns them into text; the caller writes
//! the file (the CLI's `lander report`, the TUI's `e`). Every piece of text that comes from the
//! mission or the command line is escaped.

use std::fmt::Write as _;

use crate::mission::Design;
use crate::montecarlo::{self, McError, MonteCarlo, Percentiles};
use crate::physics::{self, Assessment, CheckKind, Descent, Model};
use crate::plan::{self, DivePlan};

/// Page format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SheetFormat {
    /// A self-contained HTML page with print styles.
    #[default]
    Html,
    /// Markdown (the plot as inline SVG).
    Markdown,
}

/// Everything the sheet shows, computed once.
#[derive(Debug, Clone)]
pub struct Sheet {
    /// Mission name.
    pub mission_name: String,
    /// Mission file as given, or `<embedded default>`.
    pub mission_file: String,
    /// Fingerprint of the model parameters.
    pub fingerprint: String,
    /// Site name.
    pub site: String,
    /// Water model in words.
    pub water: String,
    /// Ship limits.
    pub max_descent_time_h: f64,
    /// Ship limits.
    pub max_subsidence_mm: f64,
    /// The design.
    pub design: Design,
    /// Seabed depth, m.
    pub depth_m: f64,
    /// Checks and warnings.
    pub assessment: Assessment,
    /// Descent, ascent, drift.
    pub plan: DivePlan,
    /// The simulated descent (the plot's nominal curve).
    pub descent: Descent,
    /// The Monte Carlo, if run.
    pub monte_carlo: Option<MonteCarlo>,
    /// Further warnings the front end adds, printed with the checks' (e.g. the model missing
    /// its own dive log, [`crate::calibrate::miss`]).
    pub notes: Vec<String>,
    /// The deck's checks and loading list (schema-2 missions with a buoyancy budget).
    pub deck: Option<crate::deck::DesignDeck>,
}

/// Computes the sheet's figures for `design` at `depth_m`: the assessment, the dive plan with
/// `release_after_h` (default the mission's), the simulated descent, and a Monte Carlo when
/// `monte_carlo` is given. Costs about one descent simulation plus the Monte Carlo.
pub fn prepare(
    model: &Model,
    mission_file: &str,
    design: &Design,
    depth_m: f64,
    release_after_h: Option<f64>,
    monte_carlo: Option<&montecarlo::Options>,
) -> Result<Sheet, McError> {
    let mission = model.mission();
    let mc = match monte_carlo {
        Some(o) => Some(montecarlo::run(model, design, depth_m, o)?),
        None => None,
    };
    Ok(Sheet {
        mission_name: mission.name.clone(),
        mission_file: mission_file.to_string(),
        fingerprint: mission.model_fingerprint(),
        site: mission.site.name.clone(),
        water: model.column().describe(),
        max_descent_time_h: mission.limits.max_descent_time_h,
        max_subsidence_mm: mission.limits.max_subsidence_mm,
        design: *design,
        depth_m,
        assessment: physics::assess(model, design, depth_m),
        plan: plan::plan(model, design, depth_m, release_after_h),
        descent: physics::simulate(model, design, depth_m, 10.0),
        monte_carlo: mc,
        notes: Vec::new(),
        deck: crate::deck::design_deck(mission, design, depth_m),
    })
}

pub use crate::html::escape_html;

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

use crate::format::with_unit as num;

fn band(p: Option<Percentiles>, decimals: usize) -> [String; 3] {
    match p {
        Some(q) => [
            format!("{:.decimals$}", q.p5),
            format!("{:.decimals$}", q.p50),
            format!("{:.decimals$}", q.p95),
        ],
        None => [
            crate::format::MISSING.into(),
            crate::format::MISSING.into(),
            crate::format::MISSING.into(),
        ],
    }
}

/// One prediction row: label, nominal, p5, p50, p95.
type Row = (String, String, [String; 3]);

fn predictions(s: &Sheet) -> Vec<Row> {
    let st = &s.assessment.steady;
    let mc = s.monte_carlo.as_ref();
    let landed = s.descent.outcome.landing_time_s().map(|t| t / 3600.0);
    let empty = || ["".to_string(), "".to_string(), "".to_string()];
    vec![
        (
            "Least net weight in water".into(),
            format!(
                "{:.2} kg at {:.0} m",
                st.net_weight_kg, s.plan.steady.min_net_weight_depth_m
            ),
            empty(),
        ),
        (
            "Descent time, steady (Eq. 11)".into(),
            num(st.descent_time_h, 2, "h"),
            empty(),
        ),
        (
            "Descent time from rest".into(),
            match landed {
                Some(t) => format!("{t:.2} h"),
                None => s.descent.outcome.describe(),
            },
            band(mc.and_then(|m| m.descent_time_h), 2),
        ),
        (
            "Landing velocity".into(),
            num(s.descent.outcome.landing_velocity_m_s(), 3, "m/s"),
            band(mc.and_then(|m| m.landing_velocity_m_s), 3),
        ),
        (
            "Subsidence (Eq. 12)".into(),
            num(st.subsidence_mm, 1, "mm"),
            band(mc.and_then(|m| m.subsidence_mm), 1),
        ),
        (
            "Ascent velocity".into(),
            num(s.plan.ascent.velocity_m_s, 3, "m/s"),
            empty(),
        ),
        (
            "Ascent time".into(),
            num(s.plan.ascent.time_h, 2, "h"),
            band(mc.and_then(|m| m.ascent_time_h), 2),
        ),
        (
            "Surfacing after the drop".into(),
            match (s.plan.release_after_h, s.plan.surfacing_time_h(landed)) {
                (Some(r), Some(t)) => format!("{t:.2} h (released {r:.2} h after landing)"),
                (None, _) => "no release time planned".into(),
                _ => crate::format::MISSING.into(),
            },
            empty(),
        ),
    ]
}

/// One check row: mark, name, value, limit, margin, P(fail).
fn checks(s: &Sheet) -> Vec<[String; 6]> {
    let f = s.monte_carlo.as_ref().map(|m| m.failure_probability);
    let mut rows: Vec<[String; 6]> = s
        .assessment
        .checks
        .iter()
        .map(|c| {
            let (decimals, name, rel) = match c.kind {
                CheckKind::Sinks => (1, "sinks (net weight in water)", ">"),
                CheckKind::DescentTime => (2, "descent time", "≤"),
                CheckKind::Subsidence => (1, "subsidence", "≤"),
            };
            let p = f.map(|f| match c.kind {
                CheckKind::Sinks => f.sinks,
                CheckKind::DescentTime => f.descent_time,
                CheckKind::Subsidence => f.subsidence,
            });
            [
                if c.pass { "✓ PASS" } else { "✗ FAIL" }.to_string(),
                name.to_string(),
                num(c.value, decimals, c.kind.unit()),
                format!("{rel} {:.decimals$} {}", c.limit, c.kind.unit()),
                c.margin.map_or(crate::format::MISSING.into(), |m| {
                    format!("{m:+.decimals$} {}", c.kind.unit())
                }),
                p.map_or(crate::format::MISSING.into(), |p| format!("{p:.3}")),
            ]
        })
        .collect();
    let a = &s.plan.ascent;
    rows.push([
        if a.rises() { "✓ PASS" } else { "✗ FAIL" }.to_string(),
        "rises after release (least lift)".to_string(),
        format!("{:.1} kg", a.min_lift_kg),
        "> 0.0 kg".to_string(),
        format!("{:+.1} kg", a.min_lift_kg),
        f.map_or(crate::format::MISSING.into(), |f| format!("{:.3}", f.rises)),
    ]);
    rows.extend(s.deck.iter().flat_map(crate::deck::sheet_check_rows));
    rows
}

/// The ascent sentence shared by both page formats.
fn ascent_line(s: &Sheet) -> String {
    let a = &s.plan.ascent;
    format!(
        "After release: lift {:.1} kg, ascent {}, {} to the surface.",
        a.lift_at_seabed_kg,
        num(a.velocity_m_s, 3, "m/s"),
        num(a.time_h, 2, "h")
    )
}

fn drift_lines(s: &Sheet) -> Vec<String> {
    match s.plan.drift {
        None => vec!["No current profile in the mission: drift not estimated.".to_string()],
        Some(d) => {
            let mut v = vec![format!(
                "Landing point: {:.0} m from the drop point, bearing {:03.0}°.",
                d.landing.distance_m(),
                d.landing.bearing_deg()
            )];
            if let (Some(up), Some(total)) = (d.surfacing, d.surfacing_from_drop()) {
                v.push(format!(
                    "Surfacing point: {:.0} m from the landing point, bearing {:03.0}° ({:.0} m, {:03.0}° from the drop point).",
                    up.distance_m(),
                    up.bearing_deg(),
                    total.distance_m(),
                    total.bearing_deg()
                ));
            }
            v
        }
    }
}

/// A "nice" tick step (1, 2 or 5 × 10ⁿ) for about `ticks` ticks over `span`.
fn tick_step(span: f64, ticks: f64) -> f64 {
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / ticks;
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let k = if r <= 1.0 {
        1.0
    } else if r <= 2.0 {
        2.0
    } else if r <= 5.0 {
        5.0
    } else {
        10.0
    };
    k * mag
}

/// Most ticks along an axis of the plot.
const MAX_TICKS: usize = 12;

/// The descent plot: depth (down) against time in minutes, the simulated descent, the Monte
/// Carlo's 5–95 % band if there is one, and the seabed. Self-contained SVG.
pub fn descent_svg(s: &Sheet) -> String {
    const W: f64 = 640.0;
    const H: f64 = 300.0;
    const LEFT: f64 = 60.0;
    const RIGHT: f64 = 20.0;
    const TOP: f64 = 20.0;
    const BOTTOM: f64 = 40.0;
    let samples = &s.descent.samples;
    let mut t_max_min = samples.last().map_or(0.0, |p| p.t_s / 60.0);
    if let Some(mc) = &s.monte_carlo
        && let Some(last) = mc.band.last()
    {
        t_max_min = t_max_min.max(last.time_s.p95 / 60.0);
    }
    if !(t_max_min.is_finite() && t_max_min > 0.0) {
        t_max_min = 1.0;
    }
    let depth = if s.depth_m > 0.0 { s.depth_m } else { 1.0 };
    let x = |t_min: f64| LEFT + (t_min / t_max_min).clamp(0.0, 1.0) * (W - LEFT - RIGHT);
    let y = |z: f64| TOP + (z / depth).clamp(0.0, 1.0) * (H - TOP - BOTTOM);
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {W} {H}\" width=\"{W}\" height=\"{H}\" role=\"img\" aria-label=\"Depth against time\">"
    );
    svg.push_str("<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"white\"/>");
    // Axes and ticks.
    let _ = write!(
        svg,
        "<g stroke=\"#444\" stroke-width=\"1\" fill=\"none\"><line x1=\"{LEFT}\" y1=\"{TOP}\" x2=\"{LEFT}\" y2=\"{:.1}\"/><line x1=\"{LEFT}\" y1=\"{TOP}\" x2=\"{:.1}\" y2=\"{TOP}\"/></g>",
        H - BOTTOM,
        W - RIGHT
    );
    svg.push_str("<g font-family=\"sans-serif\" font-size=\"11\" fill=\"#222\">");
    // Ticks by index, at most a dozen whatever the scale (a sum of tiny steps never ends).
    let dt = tick_step(t_max_min, 6.0);
    for t in (0..=MAX_TICKS)
        .map(|k| k as f64 * dt)
        .take_while(|t| *t <= t_max_min * (1.0 + 1e-9))
    {
        let _ = write!(
            svg,
            "<line x1=\"{0:.1}\" y1=\"{TOP}\" x2=\"{0:.1}\" y2=\"{1:.1}\" stroke=\"#ddd\"/><text x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{3}</text>",
            x(t),
            H - BOTTOM,
            H - BOTTOM + 14.0,
            t
        );
    }
    let dz = tick_step(depth, 5.0);
    for z in (0..=MAX_TICKS)
        .map(|k| k as f64 * dz)
        .take_while(|z| *z <= depth * (1.0 + 1e-9))
    {
        let _ = write!(
            svg,
            "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#ddd\"/><text x=\"{2:.1}\" y=\"{3:.1}\" text-anchor=\"end\">{4}</text>",
            y(z),
            W - RIGHT,
            LEFT - 4.0,
            y(z) + 4.0,
            z
        );
    }
    let _ = write!(
        svg,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">time since drop (min)</text><text x=\"14\" y=\"{:.1}\" transform=\"rotate(-90 14 {:.1})\" text-anchor=\"middle\">depth (m)</text></g>",
        (LEFT + W - RIGHT) / 2.0,
        H - 6.0,
        (TOP + H - BOTTOM) / 2.0,
        (TOP + H - BOTTOM) / 2.0
    );
    // Band.
    if let Some(mc) = &s.monte_carlo
        && mc.band.len() >= 2
    {
        let mut pts: Vec<String> = mc
            .band
            .iter()
            .map(|b| format!("{:.1},{:.1}", x(b.time_s.p5 / 60.0), y(b.depth_m)))
            .collect();
        pts.extend(
            mc.band
                .iter()
                .rev()
                .map(|b| format!("{:.1},{:.1}", x(b.time_s.p95 / 60.0), y(b.depth_m))),
        );
        let _ = write!(
            svg,
            "<polygon class=\"band\" points=\"{}\" fill=\"#9ecae1\" fill-opacity=\"0.6\" stroke=\"none\"><title>Monte Carlo 5-95 %</title></polygon>",
            pts.join(" ")
        );
    }
    // Seabed.
    let _ = write!(
        svg,
        "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#8c6d31\" stroke-width=\"2\"/>",
        y(depth),
        W - RIGHT
    );
    // Nominal descent, at most ~400 points.
    let stride = (samples.len() / 400).max(1);
    let mut pts: Vec<String> = samples
        .iter()
        .step_by(stride)
        .map(|p| format!("{:.1},{:.1}", x(p.t_s / 60.0), y(p.depth_m)))
        .collect();
    if let Some(last) = samples.last()
        && !(samples.len() - 1).is_multiple_of(stride)
    {
        pts.push(format!("{:.1},{:.1}", x(last.t_s / 60.0), y(last.depth_m)));
    }
    let _ = write!(
        svg,
        "<polyline class=\"descent\" points=\"{}\" fill=\"none\" stroke=\"#08519c\" stroke-width=\"2\"><title>simulated descent</title></polyline>",
        pts.join(" ")
    );
    svg.push_str("</svg>");
    svg
}

/// The crew's checklist: (item, blank to fill in).
fn checklist(s: &Sheet) -> Vec<(String, String)> {
    let d = &s.design;
    let loading = s.deck.iter().flat_map(crate::deck::sheet_loading_rows);
    let mut items = vec![
        (
            format!(
                "Flotation spheres counted and secured (planned {})",
                d.spheres
            ),
            "counted: ______".into(),
        ),
        (
            format!("Ballast weighed (planned {:.1} kg)", d.ballast_kg),
            "weighed: ________ kg".into(),
        ),
        (
            format!("Plate area checked (planned {:.2} m²)", d.plate_area_m2),
            "measured: ______ m²".into(),
        ),
    ];
    items.extend(loading);
    items.extend([
        (
            "Acoustic release tested on deck".into(),
            "by: ____________".into(),
        ),
        (
            "Acoustic release armed".into(),
            "time (UTC): ________".into(),
        ),
        (
            "Release codes".into(),
            "enable: ________  release: ________".into(),
        ),
        ("Drop time (UTC)".into(), "____-__-__ __:__:__".into()),
        ("Drop position".into(), "lat ________  lon ________".into()),
        (
            "Sign-off".into(),
            "name: ______________  signature: ______________  date/time: ____________".into(),
        ),
    ]);
    items
}

fn html(s: &Sheet) -> String {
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

fn markdown(s: &Sheet) -> String {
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

/// Renders the sheet as text in `format`.
pub fn render(sheet: &Sheet, format: SheetFormat) -> String {
    match format {
        SheetFormat::Html => html(sheet),
        SheetFormat::Markdown => markdown(sheet),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_escape_covers_the_five_characters() {
        assert_eq!(
            escape_html("<a href=\"x\">Tom & 'Jerry'</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;"
        );
    }

    #[test]
    fn markdown_escape_keeps_tables_intact() {
        assert_eq!(escape_markdown("a|b *c* <d>"), "a\\|b \\*c\\* &lt;d&gt;");
        assert_eq!(escape_markdown("two\nlines"), "two lines");
    }

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(148.0, 6.0), 50.0);
        assert_eq!(tick_step(5133.0, 5.0), 2000.0);
        assert_eq!(tick_step(0.0, 5.0), 1.0);
    }
}
