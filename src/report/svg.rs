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
