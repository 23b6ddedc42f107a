//! Drawing the live view. Layout at 80×24 (the smallest; larger terminals give the charts the
//! room):
//!
//! ```text
//! lander live · Western Pacific 2021 · replay …               descending
//! ┌ Landing ──────────────┐┌ Depth vs time ───────────────────────────────┐
//! │ETA 01:10:12 in 0:41:23││ ── plan ── fit ⠒ p5–p95 • fix █ rejected      │
//! │p5–p95 01:09–01:11     ││ ⠑⠢⢄                                          │
//! │drag 0.556±0.0005 fit  ││    ⠉⠢⢄⡀                                      │
//! │v 0.78 m/s  D 26.5 mm  │└──────────────────────────────────────────────┘
//! │lands E 261 N 206 ±20 m│┌ Plan view (m east, north of the drop) ───────┐
//! │16°57.713'N 134°50.546'E││ + drop • track █ landing ⠒ 95 % ellipse     │
//! ├ Alarms ───────────────┤│                                              │
//! │✓ none                 ││                                              │
//! ├ Feed ─────────────────┤│                                              │
//! │6.0 fixes/min  last 2 s││                                              │
//! └───────────────────────┘└──────────────────────────────────────────────┘
//!  q quit  d drop now  v panes  ? help
//! ```

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Borders, Chart, Clear, Dataset, GraphType, Paragraph, Wrap};

use super::{LiveView, Panes};
use crate::live::estimate::State;
use crate::live::position;
use crate::live::session::format_utc;
use crate::tui::theme::{FAIL_SYMBOL, PASS_SYMBOL, Theme};

/// Smallest terminal the view draws in.
pub const MIN_WIDTH: u16 = 80;
/// Smallest terminal height.
pub const MIN_HEIGHT: u16 = 24;
/// The keys, as the hint bar shows them (the same letters as the planner where they mean the
/// same: q quit, ? help, v view).
pub const KEYS: &[(&str, &str)] = &[
    ("q", "quit"),
    ("d", "drop now"),
    ("r", "release"),
    ("b", "beacon"),
    ("v", "panes"),
    ("?", "help"),
];

use crate::format::hms;

/// Draws the whole view.
pub fn render(frame: &mut Frame, app: &LiveView) {
    let area = frame.area();
    let theme = app.theme;
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let text = vec![
            Line::styled(
                format!("terminal too small (need {MIN_WIDTH}×{MIN_HEIGHT})"),
                theme.warn(),
            ),
            Line::from(format!(
                "now {}×{}; press q to quit",
                area.width, area.height
            )),
        ];
        frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
        return;
    }
    let [head, body, hints] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(10),
        Constraint::Length(1),
    ])
    .areas(area);
    header(frame, head, app);
    let [left, right] =
        Layout::horizontal([Constraint::Length(27), Constraint::Min(40)]).areas(body);
    side(frame, left, app);
    match app.panes {
        Panes::Both => {
            let [top, bottom] =
                Layout::vertical([Constraint::Percentage(55), Constraint::Percentage(45)])
                    .areas(right);
            depth_chart(frame, top, app);
            plan_view(frame, bottom, app);
        }
        Panes::Chart => depth_chart(frame, right, app),
        Panes::Plan => plan_view(frame, right, app),
    }
    let hint: Vec<Span> = KEYS
        .iter()
        .flat_map(|(k, what)| {
            [
                Span::styled(format!(" {k}"), theme.key()),
                Span::styled(format!(" {what} "), theme.dim()),
            ]
        })
        .collect();
    frame.render_widget(Paragraph::new(Line::from(hint)), hints);
    if app.help {
        help(frame, body, theme);
    }
}

fn header(frame: &mut Frame, area: Rect, app: &LiveView) {
    let theme = app.theme;
    let state = app.session.estimator().state();
    let word = match state {
        State::Landed => format!("{PASS_SYMBOL} landed"),
        State::Surfaced => format!("{PASS_SYMBOL} surfaced"),
        State::Stalled => "⚠ stalled".to_string(),
        s => s.word().to_string(),
    };
    let state_text = match app.session.beacon() {
        Some(b) if app.session.beacons().len() > 1 => format!("{b} {word}"),
        _ => word,
    };
    let room = (area.width as usize).saturating_sub(state_text.chars().count() + 1);
    let mut left = format!("lander live · {}", app.source);
    if let Some(s) = &app.status {
        left.push_str(&format!(" · {s}"));
    }
    let left = crate::tui::view::cut_words(&left, room);
    let pad = room.saturating_sub(left.chars().count());
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(left, theme.title()),
            Span::raw(" ".repeat(pad + 1)),
            Span::styled(
                state_text,
                if state == State::Stalled {
                    theme.fail()
                } else {
                    theme.text()
                },
            ),
        ])),
        area,
    );
}

/// ` in 0:12:03` before a predicted time, ` overdue 0:00:18` once it has passed.
fn in_or_overdue(eta_s: f64, now_s: f64) -> String {
    if eta_s >= now_s {
        format!(" in {}", hms(eta_s - now_s))
    } else {
        format!(" overdue {}", hms(now_s - eta_s))
    }
}

fn side(frame: &mut Frame, area: Rect, app: &LiveView) {
    let theme = app.theme;
    let s = &app.session;
    let e = s.estimator().estimate();
    let now = s.estimator().last_fix_s().unwrap_or(0.0);
    let origin = s.track().origin();
    let mut landing: Vec<Line> = Vec::new();
    let clock = |t: f64| {
        s.utc_of(t).map_or_else(
            || crate::format::since_drop(t),
            |u| format_utc(u)[..8].to_string(),
        )
    };
    if let Some(td) = s.estimator().touchdown() {
        landing.push(Line::styled(
            format!("landed {}", clock(td.t_s)),
            theme.pass(),
        ));
        landing.push(Line::from(format!(
            "T+{} at {:.0} m",
            hms(td.t_s),
            td.depth_m
        )));
        landing.push(Line::from(format!(
            "v {:.2} m/s  D {:.1} mm",
            td.velocity_m_s, td.subsidence_mm
        )));
    } else if !s.track().dropped() {
        landing.push(Line::styled("waiting for the drop", theme.warn()));
        landing.push(Line::styled("(d marks it now)", theme.dim()));
    } else if let Some(eta) = e.eta_s {
        landing.push(Line::from(vec![
            Span::styled("ETA ", theme.dim()),
            Span::styled(clock(eta), theme.title()),
            Span::raw(in_or_overdue(eta, now)),
        ]));
        if let (Some(p5), Some(p95)) = (e.eta_p5_s, e.eta_p95_s) {
            let short = |t: f64| {
                let c = clock(t);
                c.get(..5).map_or(c.clone(), str::to_string)
            };
            landing.push(Line::from(format!("p5–p95 {}–{}", short(p5), short(p95))));
        }
        if let (Some(v), Some(d)) = (e.landing_velocity_m_s, e.subsidence_mm) {
            landing.push(Line::from(format!("v {v:.2} m/s  D {d:.1} mm")));
        }
    }
    if let (Some(d), Some(sd)) = (e.drag_scale, e.drag_scale_sd) {
        let how = if e.fitted { "fit" } else { "plan" };
        landing.push(Line::from(format!("drag {d:.3}±{sd:.4} {how}")));
    }
    if let (Some(le), Some(ln)) = (e.landing_east_m, e.landing_north_m) {
        let r = e
            .ellipse
            .map_or(String::new(), |el| format!(" ±{:.0}", el.semi_major_m));
        landing.push(Line::from(format!("lands E{le:.0} N{ln:.0}{r} m")));
        if let Some(dm) = position::dm(origin, Some((le, ln))) {
            landing.push(Line::styled(dm, theme.title()));
        }
    }
    surfacing(&mut landing, app, &clock, now);
    if !app.following_lander() {
        // Another beacon (a CTD rosette's): its position only, no predictions.
        landing = vec![Line::styled("position only", theme.warn())];
        if let Some(l) = s.lander() {
            landing.push(Line::styled(format!("the lander is {l}"), theme.dim()));
        }
    }
    let alarms = app.alarms();
    let mut alarm_lines: Vec<Line> = alarms
        .iter()
        .map(|a| Line::styled(a.short(), theme.fail()))
        .collect();
    if alarm_lines.is_empty() {
        alarm_lines.push(Line::styled(format!("{PASS_SYMBOL} none"), theme.pass()));
    }
    let c = s.counts();
    let mut feed = vec![
        Line::from(format!("{:.1} fixes/min", app.fixes_per_min())),
        Line::from(format!("{} ok  {} rejected", c.accepted, c.rejected)),
        Line::from(match (app.last_fix_age_s, app.ended) {
            (_, true) => "feed ended".to_string(),
            (Some(a), _) => format!("last fix {a:.0} s ago"),
            (None, _) => "no fix yet".to_string(),
        }),
    ];
    if app.dropped > 0 {
        feed.push(Line::styled(
            format!("{} lines dropped", app.dropped),
            theme.warn(),
        ));
    }
    if let Some(n) = &app.nmea {
        feed.push(match n.errors() {
            0 => Line::from(format!("NMEA out {} sent", n.sent())),
            e => Line::styled(format!("{FAIL_SYMBOL} NMEA {e} sends failed"), theme.fail()),
        });
    }
    if app.record_errors > 0 {
        feed.push(Line::styled(
            format!("{FAIL_SYMBOL} {} writes failed", app.record_errors),
            theme.fail(),
        ));
    }
    let [a, b, c_area] = Layout::vertical([
        Constraint::Length(landing.len() as u16 + 2),
        Constraint::Length(alarm_lines.len().min(5) as u16 + 2),
        Constraint::Min(3),
    ])
    .areas(area);
    let block = |title: &'static str| {
        Block::default()
            .borders(Borders::ALL)
            .border_style(theme.border(false))
            .title(Span::styled(title, theme.title()))
    };
    frame.render_widget(Paragraph::new(landing).block(block(" Landing ")), a);
    frame.render_widget(
        Paragraph::new(alarm_lines)
            .wrap(Wrap { trim: true })
            .block(block(" Alarms ")),
        b,
    );
    frame.render_widget(Paragraph::new(feed).block(block(" Feed ")), c_area);
}

/// The surfacing lines of the side pane, once a release is known or the lander rises.
fn surfacing(lines: &mut Vec<Line>, app: &LiveView, clock: &dyn Fn(f64) -> String, now: f64) {
    let theme = app.theme;
    let e = app.session.estimator().estimate();
    if let Some(cmd) = e.release_cmd_t_s
        && e.liftoff_t_s.is_none()
    {
        lines.push(Line::from(format!("release sent {}", clock(cmd))));
    }
    if let Some(t0) = e.liftoff_t_s {
        lines.push(Line::from(format!("lift-off {}", clock(t0))));
    }
    let Some(eta) = e.eta_surface_s else {
        return;
    };
    if app.session.estimator().state() == State::Surfaced {
        lines.push(Line::styled(
            format!("surfaced {}", clock(eta)),
            theme.pass(),
        ));
    } else {
        lines.push(Line::from(vec![
            Span::styled("up ", theme.dim()),
            Span::styled(clock(eta), theme.title()),
            Span::raw(in_or_overdue(eta, now)),
        ]));
        if let (Some(p5), Some(p95)) = (e.eta_surface_p5_s, e.eta_surface_p95_s) {
            let short = |t: f64| {
                let c = clock(t);
                c.get(..5).map_or(c.clone(), str::to_string)
            };
            lines.push(Line::from(format!("p5–p95 {}–{}", short(p5), short(p95))));
        }
    }
    if let Some(k) = e.ascent_scale {
        lines.push(Line::from(format!("ascent ×{k:.2} plan")));
    }
    if let (Some(se), Some(sn)) = (e.surface_east_m, e.surface_north_m) {
        let r = e
            .surface_ellipse
            .map_or(String::new(), |el| format!(" ±{:.0}", el.semi_major_m));
        lines.push(Line::from(format!("up at E{se:.0} N{sn:.0}{r} m")));
        if let Some(dm) = position::dm(app.session.track().origin(), Some((se, sn))) {
            lines.push(Line::styled(dm, theme.title()));
        }
    }
}

/// Points of the descent at time scale `k` (t min, −depth m).
fn curve(app: &LiveView, k: f64) -> Vec<(f64, f64)> {
    app.session
        .estimator()
        .nominal()
        .curve(k, 30.0)
        .into_iter()
        .map(|(t, z)| (t / 60.0, -z))
        .collect()
}

/// Whether the descent was fitted to fixes.
fn e_fitted(app: &LiveView) -> bool {
    app.session.estimator().estimate().fitted
}

fn depth_chart(frame: &mut Frame, area: Rect, app: &LiveView) {
    let theme = app.theme;
    let est = app.session.estimator();
    let nominal = est.nominal();
    let k = est.time_scale();
    let planned = curve(app, 1.0);
    let mut fitted: Vec<(f64, f64)> = if e_fitted(app) {
        est.descent_curve(25.0)
            .into_iter()
            .map(|(t, z)| (t / 60.0, -z))
            .collect()
    } else {
        curve(app, k)
    };
    fitted.extend(
        est.ascent_curve(30.0)
            .into_iter()
            .map(|(t, z)| (t / 60.0, -z)),
    );
    let e = est.estimate();
    // The band: the descent at the p5 and p95 landing times.
    let mut band: Vec<(f64, f64)> = match (e.eta_p5_s, e.eta_p95_s, e.fitted) {
        (Some(p5), Some(p95), true) if p5 > 0.0 && p95 > 0.0 => {
            let mut b = curve(app, nominal.landing_s / p5);
            b.extend(curve(app, nominal.landing_s / p95));
            b
        }
        _ => Vec::new(),
    };
    if !app.following_lander() {
        // Another beacon's fixes only: no fit, no band.
        fitted.clear();
        band.clear();
    }
    let accepted: Vec<(f64, f64)> = app.accepted.iter().map(|&(t, z)| (t, -z)).collect();
    let rejected: Vec<(f64, f64)> = app.rejected.iter().map(|&(t, z)| (t, -z)).collect();
    let t_max = planned
        .last()
        .map_or(1.0, |p| p.0)
        .max(fitted.last().map_or(1.0, |p| p.0))
        .max(accepted.last().map_or(0.0, |p| p.0))
        .max(1.0);
    let seabed = nominal.seabed_m;
    let datasets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.color_style(Color::DarkGray))
            .data(&planned),
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Scatter)
            .style(theme.color_style(theme.band_line()))
            .data(&band),
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.color_style(theme.model()))
            .data(&fitted),
        Dataset::default()
            .marker(Marker::Dot)
            .graph_type(GraphType::Scatter)
            .style(theme.color_style(theme.log()))
            .data(&accepted),
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(theme.color_style(Color::Red))
            .data(&rejected),
    ];
    let title = Line::from(vec![
        Span::styled(" Depth ", theme.title()),
        Span::styled("⠤ plan ", theme.dim()),
        Span::styled("⠶ fit ", theme.color_style(theme.model())),
        Span::styled("⠒ p5–p95 ", theme.color_style(theme.band_line())),
        Span::styled("• fix ", theme.color_style(theme.log())),
        Span::styled("█ rejected ", theme.color_style(Color::Red)),
    ]);
    let chart = Chart::new(datasets)
        .block(
            Block::default()
                .borders(Borders::ALL)
                .border_style(theme.border(false))
                .title(title),
        )
        .x_axis(
            Axis::default()
                .bounds([0.0, t_max])
                .style(theme.dim())
                .labels(vec![
                    Line::from("0"),
                    Line::from(format!("{:.0}", t_max / 2.0)),
                    Line::from(format!("{t_max:.0} min")),
                ]),
        )
        .y_axis(
            Axis::default()
                .bounds([-seabed * 1.02, 0.0])
                .style(theme.dim())
                .labels(vec![
                    Line::from(format!("{seabed:.0}")),
                    Line::from(format!("{:.0}", seabed / 2.0)),
                    Line::from("0 m"),
                ]),
        );
    frame.render_widget(chart, area);
}

fn plan_view(frame: &mut Frame, area: Rect, app: &LiveView) {
    let theme = app.theme;
    let e = app.session.estimator().estimate();
    let landing: Vec<(f64, f64)> = e
        .landing_east_m
        .zip(e.landing_north_m)
        .into_iter()
        .collect();
    let ellipse: Vec<(f64, f64)> = match (landing.first(), e.ellipse) {
        (Some(&(x, y)), Some(el)) => (0..=48)
            .map(|i| {
                let a = f64::from(i) / 48.0 * std::f64::consts::TAU;
                let (u, v) = (el.semi_major_m * a.cos(), el.semi_minor_m * a.sin());
                // The major axis points along the bearing (clockwise from north).
                let b = el.bearing_deg.to_radians();
                (x + u * b.sin() + v * b.cos(), y + u * b.cos() - v * b.sin())
            })
            .collect(),
        _ => Vec::new(),
    };
    // Extent: everything drawn, square-ish, at least 100 m.
    let mut r: f64 = 50.0;
    for &(x, y) in app.track.iter().chain(&landing).chain(&ellipse) {
        r = r.max(x.abs()).max(y.abs());
    }
    let r = r * 1.1;
    let aspect = (f64::from(area.width.saturating_sub(8)) / 2.0)
        / f64::from(area.height.saturating_sub(3)).max(1.0);
    let rx = r * aspect.max(1.0);
    let cross = r / 15.0;
    let drop_h = [(-cross, 0.0), (cross, 0.0)];
    let drop_v = [(0.0, -cross), (0.0, cross)];
    let datasets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.color_style(theme.mark()))
            .data(&drop_h),
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.color_style(theme.mark()))
            .data(&drop_v),
        Dataset::default()
            .marker(Marker::Dot)
            .graph_type(GraphType::Scatter)
            .style(theme.color_style(theme.log()))
            .data(&app.track),
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.color_style(theme.band_line()))
            .data(&ellipse),
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(theme.color_style(theme.model()))
            .data(&landing),
    ];
    let title = Line::from(vec![
        Span::styled(" Plan m ", theme.title()),
        Span::styled("+ drop ", theme.color_style(theme.mark())),
        Span::styled("• track ", theme.color_style(theme.log())),
        Span::styled("█ landing ", theme.color_style(theme.model())),
        Span::styled("⠒ 95 % ", theme.color_style(theme.band_line())),
    ]);
    let chart = Chart::new(datasets)
        .block(
            Block::default()
                .borders(Borders::ALL)
                .border_style(theme.border(false))
                .title(title),
        )
        .x_axis(
            Axis::default()
                .bounds([-rx, rx])
                .style(theme.dim())
                .labels(vec![
                    Line::from(format!("W{rx:.0}")),
                    Line::from("0"),
                    Line::from(format!("E{rx:.0}")),
                ]),
        )
        .y_axis(
            Axis::default()
                .bounds([-r, r])
                .style(theme.dim())
                .labels(vec![
                    Line::from(format!("S{r:.0}")),
                    Line::from("0"),
                    Line::from(format!("N{r:.0}")),
                ]),
        );
    frame.render_widget(chart, area);
}

fn help(frame: &mut Frame, area: Rect, theme: Theme) {
    let w = 50.min(area.width);
    let h = 12.min(area.height);
    let rect = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!("{k:>3}  "), theme.key()),
                Span::raw(*what),
            ])
        })
        .collect();
    lines.push(Line::from(""));
    lines.push(Line::styled(
        "Alarms: ⚠ feed or motion, ✗ a limit broken.",
        theme.dim(),
    ));
    lines.push(Line::styled("Any key closes this help.", theme.dim()));
    frame.render_widget(Clear, rect);
    frame.render_widget(
        Paragraph::new(lines).wrap(Wrap { trim: true }).block(
            Block::default()
                .borders(Borders::ALL)
                .title(Span::styled(" Keys ", theme.title())),
        ),
        rect,
    );
}
