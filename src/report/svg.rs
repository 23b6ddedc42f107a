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

/// Width of the plot, px.
const W: f64 = 640.0;
/// Height of the plot, px.
const H: f64 = 190.0;
/// Margin left of the axes (depth labels), px.
const LEFT: f64 = 60.0;
/// Margin right of the axes, px.
const RIGHT: f64 = 20.0;
/// Margin above the axes, px.
const TOP: f64 = 20.0;
/// Margin below the axes (time labels), px.
const BOTTOM: f64 = 40.0;
/// Colour of the seabed line.
const SEABED_COLOUR: &str = "#8c6d31";
/// Fill of the Monte Carlo band (and its opacity 0.6).
const BAND_COLOUR: &str = "#9ecae1";

/// The frame of the plot: the time and depth it spans, and their mapping to pixels.
struct Plot {
    /// Time at the right edge, min (positive).
    t_max_min: f64,
    /// Depth at the bottom edge, m (positive).
    depth_m: f64,
}

impl Plot {
    /// The frame for the sheet: as long as the latest of the descent, the band's 95th
    /// percentile, the calibrated descent and the logs' last fixes; as deep as the site.
    fn of(s: &Sheet) -> Plot {
        let mut t_max_min = s.descent.samples.last().map_or(0.0, |p| p.t_s / 60.0);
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
        let depth_m = if s.depth_m > 0.0 { s.depth_m } else { 1.0 };
        Plot { t_max_min, depth_m }
    }

    /// The x pixel of a time, min (clamped to the frame).
    fn x(&self, t_min: f64) -> f64 {
        LEFT + (t_min / self.t_max_min).clamp(0.0, 1.0) * (W - LEFT - RIGHT)
    }

    /// The y pixel of a depth, m (clamped to the frame).
    fn y(&self, z_m: f64) -> f64 {
        TOP + (z_m / self.depth_m).clamp(0.0, 1.0) * (H - TOP - BOTTOM)
    }

    /// The points of a descent as `x,y` pairs, at most about 400 (the last always kept).
    fn polyline(&self, samples: &[crate::physics::Sample]) -> String {
        let stride = (samples.len() / 400).max(1);
        let mut pts: Vec<String> = samples
            .iter()
            .step_by(stride)
            .map(|p| format!("{:.1},{:.1}", self.x(p.t_s / 60.0), self.y(p.depth_m)))
            .collect();
        if let Some(last) = samples.last()
            && !(samples.len() - 1).is_multiple_of(stride)
        {
            pts.push(format!(
                "{:.1},{:.1}",
                self.x(last.t_s / 60.0),
                self.y(last.depth_m)
            ));
        }
        pts.join(" ")
    }
}

/// The descent plot: depth (down) against time in minutes, the simulated descent, the Monte
/// Carlo's 5–95 % band if there is one, the calibrated model's descent and the dive logs' fixes
/// when the sheet has them, the seabed, and a legend. Self-contained SVG.
pub fn descent_svg(s: &Sheet) -> String {
    let plot = Plot::of(s);
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {W} {H}\" width=\"{W}\" height=\"{H}\" role=\"img\" aria-label=\"Depth against time\">"
    );
    svg.push_str("<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"white\"/>");
    axes(&mut svg, &plot);
    band(&mut svg, s, &plot);
    let _ = write!(
        svg,
        "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"{SEABED_COLOUR}\" stroke-width=\"2\"/>",
        plot.y(plot.depth_m),
        W - RIGHT
    );
    descents(&mut svg, s, &plot);
    logs(&mut svg, s, &plot);
    legend(&mut svg, &legend_entries(s));
    svg.push_str("</svg>");
    svg
}

/// The axes, their ticks by index (at most [`MAX_TICKS`] whatever the scale: a sum of tiny
/// steps never ends) and their labels.
fn axes(svg: &mut String, plot: &Plot) {
    let _ = write!(
        svg,
        "<g stroke=\"#444\" stroke-width=\"1\" fill=\"none\"><line x1=\"{LEFT}\" y1=\"{TOP}\" x2=\"{LEFT}\" y2=\"{:.1}\"/><line x1=\"{LEFT}\" y1=\"{TOP}\" x2=\"{:.1}\" y2=\"{TOP}\"/></g>",
        H - BOTTOM,
        W - RIGHT
    );
    svg.push_str("<g font-family=\"sans-serif\" font-size=\"11\" fill=\"#222\">");
    let dt = tick_step(plot.t_max_min, 6.0);
    for t in (0..=MAX_TICKS)
        .map(|k| k as f64 * dt)
        .take_while(|t| *t <= plot.t_max_min * (1.0 + 1e-9))
    {
        let _ = write!(
            svg,
            "<line x1=\"{0:.1}\" y1=\"{TOP}\" x2=\"{0:.1}\" y2=\"{1:.1}\" stroke=\"#ddd\"/><text x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{3}</text>",
            plot.x(t),
            H - BOTTOM,
            H - BOTTOM + 14.0,
            t
        );
    }
    let dz = tick_step(plot.depth_m, 5.0);
    for z in (0..=MAX_TICKS)
        .map(|k| k as f64 * dz)
        .take_while(|z| *z <= plot.depth_m * (1.0 + 1e-9))
    {
        let _ = write!(
            svg,
            "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#ddd\"/><text x=\"{2:.1}\" y=\"{3:.1}\" text-anchor=\"end\">{4}</text>",
            plot.y(z),
            W - RIGHT,
            LEFT - 4.0,
            plot.y(z) + 4.0,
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
}

/// Whether the sheet has a Monte Carlo band to draw (two rows at least).
fn has_band(s: &Sheet) -> bool {
    s.monte_carlo.as_ref().is_some_and(|m| m.band.len() >= 2)
}

/// The Monte Carlo's 5–95 % band of time at each depth, as a polygon, if there is one.
fn band(svg: &mut String, s: &Sheet, plot: &Plot) {
    let Some(mc) = s.monte_carlo.as_ref().filter(|_| has_band(s)) else {
        return;
    };
    let mut pts: Vec<String> = mc
        .band
        .iter()
        .map(|b| format!("{:.1},{:.1}", plot.x(b.time_s.p5 / 60.0), plot.y(b.depth_m)))
        .collect();
    pts.extend(mc.band.iter().rev().map(|b| {
        format!(
            "{:.1},{:.1}",
            plot.x(b.time_s.p95 / 60.0),
            plot.y(b.depth_m)
        )
    }));
    let _ = write!(
        svg,
        "<polygon class=\"band\" points=\"{}\" fill=\"{BAND_COLOUR}\" fill-opacity=\"0.6\" stroke=\"none\"><title>Monte Carlo 5-95 %</title></polygon>",
        pts.join(" ")
    );
}

/// The calibrated model's descent (dashed, below) and the mission's model's.
fn descents(svg: &mut String, s: &Sheet, plot: &Plot) {
    if let Some(c) = &s.calibrated {
        let _ = write!(
            svg,
            "<polyline class=\"calibrated\" points=\"{}\" fill=\"none\" stroke=\"{CALIBRATED_COLOUR}\" stroke-width=\"2\" stroke-dasharray=\"6 4\"><title>{}</title></polyline>",
            plot.polyline(&c.descent.samples),
            super::escape_html(&c.label)
        );
    }
    let _ = write!(
        svg,
        "<polyline class=\"descent\" points=\"{}\" fill=\"none\" stroke=\"{MODEL_COLOUR}\" stroke-width=\"2\"><title>simulated descent</title></polyline>",
        plot.polyline(&s.descent.samples)
    );
}

/// Each dive log's fixes as open circles (at most [`MAX_LOG_FIXES`] a log).
fn logs(svg: &mut String, s: &Sheet, plot: &Plot) {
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
                plot.x(t_s / 60.0),
                plot.y(z)
            );
        }
        svg.push_str("</g>");
    }
}

/// The legend's rows in the order drawn, each (symbol as SVG, text): the mission's model, the
/// calibrated model, each log (with the design it dived, when the sheet compared it), the band
/// and the seabed.
fn legend_entries(s: &Sheet) -> Vec<(String, String)> {
    let mut legend: Vec<(String, String)> = vec![(
        format!(
            "<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"{MODEL_COLOUR}\" stroke-width=\"2\"/>"
        ),
        "mission's model".to_string(),
    )];
    if let Some(c) = &s.calibrated {
        legend.push((
            format!("<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"{CALIBRATED_COLOUR}\" stroke-width=\"2\" stroke-dasharray=\"6 4\"/>"),
            c.label.clone(),
        ));
    }
    for (name, _) in &s.logs {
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
    if has_band(s) {
        legend.push((
            format!("<rect x=\"0\" y=\"-5\" width=\"18\" height=\"10\" fill=\"{BAND_COLOUR}\" fill-opacity=\"0.6\"/>"),
            "Monte Carlo 5–95 %".to_string(),
        ));
    }
    legend.push((
        format!("<line x1=\"0\" y1=\"0\" x2=\"18\" y2=\"0\" stroke=\"{SEABED_COLOUR}\" stroke-width=\"2\"/>"),
        "seabed".to_string(),
    ));
    legend
}

/// The legend box in the top right corner, where a descent (deep late) never is.
fn legend(svg: &mut String, legend: &[(String, String)]) {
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
