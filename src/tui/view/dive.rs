//! The whole dive: descent, ascent after release, the surfacing time with the
//! mission's planned bottom time, the drift as numbers and as a small plan view (drop `D`,
//! landing `L`, surfacing `S`, north up), and the Monte Carlo's percentiles and failure
//! probabilities. What the mission does not declare (no current, no uncertainty, no bottom
//! time) is said in words, never shown as zeros.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine};
use ratatui::widgets::{Block, Paragraph, Wrap};

use crate::montecarlo::Percentiles;
use crate::physics::Outcome;
use crate::physics::drift::Offset;
use crate::tui::app::App;
use crate::tui::theme::Theme;

/// The drop point on the plan view.
pub const DROP: &str = "D";
/// The landing point on the plan view.
pub const LANDING: &str = "L";
/// The surfacing point on the plan view.
pub const SURFACING: &str = "S";

fn range(p: &Option<Percentiles>, decimals: usize, unit: &str) -> String {
    match p {
        Some(p) => format!(
            "{:.decimals$} / {:.decimals$} / {:.decimals$} {unit}",
            p.p5, p.p50, p.p95
        ),
        None => "— (no sample lands)".to_string(),
    }
}

/// The figures as text lines (label column of 9).
pub fn lines(app: &App, theme: Theme) -> Vec<Line<'static>> {
    let d = &app.derived;
    let plan = &d.plan;
    let row = |label: &str, text: String| {
        Line::from(vec![
            Span::styled(format!("{label:<9}"), theme.title()),
            Span::raw(text),
        ])
    };
    let mut out = Vec::new();
    out.push(row(
        "descent",
        match d.descent.outcome {
            Outcome::Landed {
                time_s,
                velocity_m_s,
            } => format!("lands {:.2} h at {velocity_m_s:.3} m/s", time_s / 3600.0),
            other => super::chart::outcome_short(&other),
        },
    ));
    out.push(row(
        "ascent",
        match (plan.ascent.velocity_m_s, plan.ascent.time_h) {
            _ if d.descent.outcome.landing_time_s().is_none() => "none: it never lands".to_string(),
            (Some(v), Some(t)) => format!("{v:.3} m/s, {t:.2} h to the surface"),
            _ => format!(
                "does not rise: least lift {:.1} kg at {:.0} m",
                plan.ascent.min_lift_kg, plan.ascent.min_lift_depth_m
            ),
        },
    ));
    let landing_h = d.descent.outcome.landing_time_s().map(|t| t / 3600.0);
    match plan.release_after_h {
        Some(h) => {
            out.push(row("bottom", format!("{h:.2} h on the seabed (planned)")));
            out.push(row(
                "surfaces",
                match plan.surfacing_time_h(landing_h) {
                    Some(t) => format!("{t:.2} h after the drop"),
                    None => "never: it does not land or rise".to_string(),
                },
            ));
        }
        None => out.push(row("surfaces", "none: no bottom time planned".to_string())),
    }
    let offset = |o: &Offset| format!("{:.0} m toward {:03.0}°", o.distance_m(), o.bearing_deg());
    match &plan.drift {
        Some(dr) => {
            out.push(row("drift", format!("lands {}", offset(&dr.landing))));
            out.push(row(
                "",
                match dr.surfacing_from_drop() {
                    Some(s) => format!("surfaces {}", offset(&s)),
                    None => "surfaces never: it does not rise".to_string(),
                },
            ));
        }
        None if app.mission.current.depth_m.is_empty() => {
            out.push(row("drift", "none: no [current] profile".to_string()))
        }
        None => out.push(row("drift", "none: it does not land".to_string())),
    }
    match &d.monte_carlo {
        None => out.push(row("uncert.", "none: no [uncertainty] table".to_string())),
        Some(Err(e)) => out.push(row("uncert.", format!("no Monte Carlo: {e}"))),
        Some(Ok(mc)) => {
            out.push(Line::from(Span::styled(
                format!("Monte Carlo, {} samples: p5 / p50 / p95", mc.samples),
                theme.title(),
            )));
            out.push(row("descent", range(&mc.descent_time_h, 2, "h")));
            out.push(row("landing", range(&mc.landing_velocity_m_s, 3, "m/s")));
            out.push(row("subsid.", range(&mc.subsidence_mm, 1, "mm")));
            out.push(row("ascent", range(&mc.ascent_time_h, 2, "h")));
            let p = &mc.failure_probability;
            out.push(row(
                "P(fail)",
                format!(
                    "sinks {:.1}%  time {:.1}%",
                    p.sinks * 100.0,
                    p.descent_time * 100.0
                ),
            ));
            out.push(row(
                "",
                format!(
                    "subsidence {:.1}%  rises {:.1}%",
                    p.subsidence * 100.0,
                    p.rises * 100.0
                ),
            ));
        }
    }
    out
}

/// Draws the whole-dive panel into `area`: the figures, then the plan view when there is a
/// drift to draw.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let block = super::pane(Span::styled(" Whole dive ", theme.title()), false, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let text = lines(app, theme);
    let Some(drift) = app.derived.plan.drift else {
        frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: false }), inner);
        return;
    };
    let rows = u16::try_from(text.len()).unwrap_or(u16::MAX);
    let [top, bottom] =
        Layout::vertical([Constraint::Length(rows), Constraint::Min(0)]).areas(inner);
    frame.render_widget(Paragraph::new(text), top);
    plan_view(
        frame,
        bottom,
        drift.landing,
        drift.surfacing_from_drop(),
        theme,
    );
}

/// The plan view: drop at the centre, north up, east right, equal scale both ways (a cell is
/// about twice as tall as wide).
fn plan_view(
    frame: &mut Frame,
    area: Rect,
    landing: Offset,
    surfacing: Option<Offset>,
    theme: Theme,
) {
    if area.height < 3 || area.width < 12 {
        return;
    }
    let [canvas_area, caption] =
        Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(area);
    let points = [Some(landing), surfacing];
    let extent = points
        .iter()
        .flatten()
        .map(|o| o.east_m.abs().max(o.north_m.abs()))
        .fold(1.0_f64, f64::max)
        * 1.25;
    // Metres per column and per row equal: a row is about two columns tall.
    let aspect = f64::from(canvas_area.width) / (2.0 * f64::from(canvas_area.height.max(1)));
    let (xb, yb) = if aspect >= 1.0 {
        ([-extent * aspect, extent * aspect], [-extent, extent])
    } else {
        ([-extent, extent], [-extent / aspect, extent / aspect])
    };
    let marker = Modifier::BOLD;
    let canvas = Canvas::default()
        .block(Block::default())
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(|ctx| {
            ctx.draw(&CanvasLine::new(
                0.0,
                0.0,
                landing.east_m,
                landing.north_m,
                theme.model(),
            ));
            if let Some(s) = surfacing {
                ctx.draw(&CanvasLine::new(
                    landing.east_m,
                    landing.north_m,
                    s.east_m,
                    s.north_m,
                    theme.front(),
                ));
            }
            ctx.layer();
            ctx.print(
                0.0,
                0.0,
                Span::styled(DROP, theme.title().add_modifier(marker)),
            );
            ctx.print(
                landing.east_m,
                landing.north_m,
                Span::styled(LANDING, theme.title().add_modifier(marker)),
            );
            if let Some(s) = surfacing {
                ctx.print(
                    s.east_m,
                    s.north_m,
                    Span::styled(SURFACING, theme.title().add_modifier(marker)),
                );
            }
        });
    frame.render_widget(canvas, canvas_area);
    frame.render_widget(
        Paragraph::new(Span::styled(
            format!("D drop L land S surface, N up, ±{:.0} m", yb[1]),
            theme.dim(),
        )),
        caption,
    );
}
