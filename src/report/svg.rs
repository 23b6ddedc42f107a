//! The descent plot as self-contained SVG.

use std::fmt::Write as _;

use super::Sheet;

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

/// Colour of the mission's model's descent.
const MODEL_COLOUR: &str = "#08519c";
/// Colour of the calibrated model's descent (dashed).
const CALIBRATED_COLOUR: &str = "#d95f02";
/// Colour of the dive logs' fixes (open circles).
const LOG_COLOUR: &str = "#222222";
/// Width of the legend box, px.
const LEGEND_WIDTH: f64 = 290.0;
/// Most fixes drawn per log (a log is bounded by its reader; this keeps the page small).
const MAX_LOG_FIXES: usize = 2000;

/// Most ticks along an axis of the plot.
const MAX_TICKS: usize = 12;

/// The descent plot: depth (down) against time in minutes, the simulated descent, the Monte
/// Carlo's 5–95 % band if there is one, the calibrated model's descent and the dive logs' fixes
/// when the sheet has them, the seabed, and a legend. Self-contained SVG.
pub fn descent_svg(s: &Sheet) -> String {
    const W: f64 = 640.0;
    const H: f64 = 190.0;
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
    if let Some(c) = &s.calibrated
        && let Some(last) = c.descent.samples.last()
    {
        t_max_min = t_max_min.max(last.t_s / 60.0);
    }
    for (_, fixes) in &s.logs {
        if let Some(&(t_s, _)) = fixes.last() {
            t_max_min = t_max_min.max(t_s / 60.0);
        }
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
    let polyline = |samples: &[crate::physics::Sample]| {
        // At most ~400 points.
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
        pts.join(" ")
    };
    let mut legend: Vec<(String, String)> = Vec::new();
    if let Some(c) = &s.calibrated {
        let _ = write!(
            svg,
            "<polyline class=\"calibrated\" points=\"{}\" fill=\"none\" stroke=\"{CALIBRATED_COLOUR}\" stroke-width=\"2\" stroke-dasharray=\"6 4\"><title>{}</title></polyline>",
            polyline(&c.descent.samples),
            super::escape_html(&c.label)
        );
    }
    let _ = write!(
        svg,
        "<polyline class=\"descent\" points=\"{}\" fill=\"none\" stroke=\"{MODEL_COLOUR}\" stroke-width=\"2\"><title>simulated descent</title></polyline>",
        polyline(samples)
    );
    legend.push((
        format!("<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"{MODEL_COLOUR}\" stroke-width=\"2\"/>"),
        "mission's model".to_string(),
    ));
    if let Some(c) = &s.calibrated {
        legend.push((
            format!("<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"{CALIBRATED_COLOUR}\" stroke-width=\"2\" stroke-dasharray=\"6 4\"/>"),
            c.label.clone(),
        ));
    }
    for (name, fixes) in &s.logs {
        let _ = write!(
            svg,
            "<g class=\"log\" fill=\"none\" stroke=\"{LOG_COLOUR}\" stroke-width=\"1.5\"><title>dive log {}</title>",
            super::escape_html(name)
        );
        for &(t_s, z) in fixes.iter().take(MAX_LOG_FIXES) {
            let _ = write!(
                svg,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\"/>",
                x(t_s / 60.0),
                y(z)
            );
        }
        svg.push_str("</g>");
        let whose = match &s.log_miss {
            Some(m) if m.log == *name => format!(
                " ({} spheres, {:.1} kg dive)",
                m.log_design.spheres, m.log_design.ballast_kg
            ),
            _ => String::new(),
        };
        legend.push((
            format!("<circle cx=\"9\" cy=\"0\" r=\"3\" fill=\"none\" stroke=\"{LOG_COLOUR}\" stroke-width=\"1.5\"/>"),
            format!("dive log {name}{whose}"),
        ));
    }
    if s.monte_carlo.as_ref().is_some_and(|m| m.band.len() >= 2) {
        legend.push((
            "<rect x=\"0\" y=\"-5\" width=\"18\" height=\"10\" fill=\"#9ecae1\" fill-opacity=\"0.6\"/>".to_string(),
            "Monte Carlo 5–95 %".to_string(),
        ));
    }
    legend.push((
        "<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"#8c6d31\" stroke-width=\"2\"/>"
            .to_string(),
        "seabed".to_string(),
    ));
    // The legend in the top right corner, where a descent (deep late) never is.
    let lx = W - RIGHT - LEGEND_WIDTH;
    let _ = write!(
        svg,
        "<g class=\"legend\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#222\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{LEGEND_WIDTH}\" height=\"{:.1}\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#bbb\"/>",
        lx - 4.0,
        TOP + 4.0,
        legend.len() as f64 * 14.0 + 6.0
    );
    for (k, (symbol, text)) in legend.iter().enumerate() {
        let ly = TOP + 14.0 + k as f64 * 14.0;
        let _ = write!(
            svg,
            "<g transform=\"translate({lx:.1} {ly:.1})\">{symbol}</g><text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            lx + 24.0,
            ly + 3.5,
            super::escape_html(text)
        );
    }
    svg.push_str("</g>");
    svg.push_str("</svg>");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(148.0, 6.0), 50.0);
        assert_eq!(tick_step(5133.0, 5.0), 2000.0);
        assert_eq!(tick_step(0.0, 5.0), 1.0);
    }
}
