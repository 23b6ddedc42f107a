//! The descent charts: depth against time and velocity against time (one or both), with the
//! seabed, the landing time and the landing velocity marked and the mission's dive logs
//! overlaid.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};

use crate::physics::Outcome;
use crate::tui::app::{App, ChartMode};
use crate::tui::theme::Theme;

/// How the Monte Carlo band is named in the legend (its points are drawn as dots).
pub const BAND_SYMBOL: &str = "⠒";

/// The marker for dive-log fixes: a dot, or a block when the curves are drawn with dots.
fn log_marker(curve: Marker) -> Marker {
    if curve == Marker::Dot {
        Marker::Block
    } else {
        Marker::Dot
    }
}

fn log_symbol(curve: Marker) -> &'static str {
    if curve == Marker::Dot { "█" } else { "•" }
}

/// Draws the chart pane (one or two charts) into `area`.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    match app.chart {
        ChartMode::Depth => depth(frame, area, app, theme),
        ChartMode::Velocity => velocity(frame, area, app, theme),
        ChartMode::Both if area.height < 2 * MIN_CHART_ROWS => {
            // Two charts here would leave the lower one a row or two of plot: the depth chart
            // and a note saying what it takes.
            let [top, note] =
                Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(area);
            depth(frame, top, app, theme);
            let text = super::cut_words(
                &format!(
                    " both charts need {} rows here (a taller terminal); c: velocity alone",
                    2 * MIN_CHART_ROWS
                ),
                usize::from(note.width),
            );
            frame.render_widget(
                ratatui::widgets::Paragraph::new(Span::styled(text, theme.warn())),
                note,
            );
        }
        ChartMode::Both => {
            let [top, bottom] =
                Layout::vertical([Constraint::Percentage(55), Constraint::Percentage(45)])
                    .areas(area);
            depth(frame, top, app, theme);
            velocity(frame, bottom, app, theme);
        }
    }
}

/// Fewest rows of one chart: borders, the time labels and six rows of plot.
pub const MIN_CHART_ROWS: u16 = 9;

/// The first of `titles` (each a list of parts) that fits in a pane `width` columns wide.
fn fit_title<'a>(titles: Vec<Vec<Span<'a>>>, width: u16) -> Vec<Span<'a>> {
    let room = usize::from(width).saturating_sub(2);
    let fits = |t: &Vec<Span>| t.iter().map(Span::width).sum::<usize>() <= room;
    let last = titles.last().cloned().unwrap_or_default();
    titles.into_iter().find(fits).unwrap_or(last)
}

fn time_axis<'a>(app: &App, theme: Theme) -> Axis<'a> {
    let t = app.derived.t_max_min;
    Axis::default().bounds([0.0, t]).style(theme.dim()).labels({
        // A short axis gets a decimal, so its middle never reads the same as its ends.
        let d = if t < 10.0 { 1 } else { 0 };
        vec![
            Line::from("0"),
            Line::from(format!("{:.d$}", t / 2.0)),
            Line::from(format!("{t:.d$} min")),
        ]
    })
}

/// Whether the dive log is drawn: only on a chart of its own dive's depth (within 1 %), so a
/// station of another depth never shows a log that runs past its seabed.
pub fn log_shown(app: &App) -> bool {
    let site_m = app.mission.site.depth_m;
    !app.derived.log_depth.is_empty() && (app.derived.logged.1 - site_m).abs() <= 0.01 * site_m
}

/// The chart's legend, the longest that fits in a pane `width` columns wide: the model, the
/// Monte Carlo band, the log (whose dive, when another design is on screen; that it is not
/// drawn, when it is of another depth) and the marks; shortened from the end, so it is never
/// cut mid-word (`── model ⠒ p5–p95 • log │ landing`, `── model ⠒ p5–p95 5133 m log
/// hidden`).
fn legend<'a>(app: &App, theme: Theme, what: &str, width: u16) -> Vec<Span<'a>> {
    let model = Span::styled(" ── model ".to_string(), theme.color_style(theme.model()));
    let band = !app.derived.band.0.is_empty();
    let band_span = (band && what == "dive log").then(|| {
        Span::styled(
            format!("{BAND_SYMBOL} p5–p95 "),
            theme.color_style(theme.band_line()),
        )
    });
    // A log of another depth is not drawn: said so, with its depth, where it fits.
    let hidden = !app.derived.log_depth.is_empty() && !log_shown(app);
    let log = |long: bool| {
        if hidden {
            let depth = format!("{:.0} m log", app.derived.logged.1);
            let why = if long { "not drawn" } else { "hidden" };
            return Some(Span::styled(
                format!("{depth} {why} "),
                theme.color_style(theme.log()),
            ));
        }
        log_shown(app).then(|| {
            // Whose dive the log is, when another design is on screen.
            let what = if !app.derived.on_log_dive && long {
                format!(
                    "log {} kg",
                    crate::tui::app::trim_number(app.derived.logged.0.ballast_kg, 0, 1)
                )
            } else if band || !long {
                "log".to_string()
            } else {
                what.to_string()
            };
            Span::styled(
                format!("{} {what} ", log_symbol(app.options.marker)),
                theme.color_style(theme.log()),
            )
        })
    };
    let marks = |words: &'static str| Span::styled(words, theme.color_style(theme.mark()));
    let variants: Vec<Vec<Span<'a>>> = [
        (true, Some("│ seabed, landing ")),
        (true, Some("│ landing ")),
        (false, Some("│ landing ")),
        (false, None),
    ]
    .into_iter()
    .map(|(long, mark)| {
        let mut v = vec![model.clone()];
        v.extend(band_span.clone());
        v.extend(log(long));
        v.extend(mark.map(marks));
        v
    })
    .chain(std::iter::once(vec![model.clone()]))
    .collect();
    fit_title(variants, width)
}

/// Whose dive the log is, when it is not the design on screen: ` (392 kg dive)`.
pub fn whose_dive(app: &App) -> String {
    let d = &app.derived;
    if d.on_log_dive {
        String::new()
    } else {
        format!(
            " ({} kg dive)",
            crate::tui::app::trim_number(d.logged.0.ballast_kg, 1, 3)
        )
    }
}

/// A few words on how the descent ended, for a chart title.
pub fn outcome_short(o: &Outcome) -> String {
    match *o {
        Outcome::Landed { time_s, .. } => format!("lands {:.0} min", time_s / 60.0),
        Outcome::DoesNotSink => "floats: never lands".to_string(),
        Outcome::Stalled { depth_m, .. } => format!("stalls at {depth_m:.0} m"),
        Outcome::TimedOut { depth_m, .. } => format!("at {depth_m:.0} m at the time limit"),
        Outcome::GaveUp { depth_m, .. } => format!("not integrable past {depth_m:.0} m"),
    }
}

/// The same in fewer words, for a narrow title.
pub fn outcome_shorter(o: &Outcome) -> String {
    match *o {
        Outcome::DoesNotSink => "floats".to_string(),
        Outcome::TimedOut { depth_m, .. } => format!("{depth_m:.0} m at time limit"),
        other => outcome_short(&other),
    }
}

/// The landing time, min, and velocity, m/s, when the lander lands.
fn landing(app: &App) -> Option<(f64, f64)> {
    let o = app.derived.descent.outcome;
    Some((o.landing_time_s()? / 60.0, o.landing_velocity_m_s()?))
}

fn depth(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let d = &app.derived;
    let depth_m = app.mission.site.depth_m;
    let seabed = [(0.0, -depth_m), (d.t_max_min, -depth_m)];
    let land = landing(app);
    let land_line = land.map(|(t, _)| [(t, 0.0), (t, -depth_m)]);
    let mut sets = vec![
        Dataset::default()
            .graph_type(GraphType::Line)
            .marker(app.options.marker)
            .style(theme.color_style(theme.mark()))
            .data(&seabed),
    ];
    if let Some(l) = &land_line {
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Line)
                .marker(app.options.marker)
                .style(theme.color_style(theme.mark()))
                .data(l),
        );
    }
    // The band first: a later dataset covers an earlier one cell by cell.
    for edge in [&d.band.0, &d.band.1] {
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Scatter)
                .marker(app.options.marker)
                .style(theme.color_style(theme.band_line()))
                .data(edge),
        );
    }
    sets.push(
        Dataset::default()
            .graph_type(GraphType::Line)
            .marker(app.options.marker)
            .style(theme.color_style(theme.model()))
            .data(&d.depth_series),
    );
    sets.push(
        Dataset::default()
            .graph_type(GraphType::Scatter)
            .marker(log_marker(app.options.marker))
            .style(theme.color_style(theme.log()))
            .data(if log_shown(app) { &d.log_depth } else { &[] }),
    );
    // The longest title that fits; the RMS only when it fits (the status line has it too).
    let o = &d.descent.outcome;
    let head = Span::styled(" Depth vs time ", theme.title());
    let mut titles = Vec::new();
    // The RMS belongs to the logged dive: said so when another design is on screen.
    if let Some(rms) = d.log_rms_m.first().filter(|_| log_shown(app)) {
        titles.push(vec![
            head.clone(),
            Span::raw(format!(
                "· {} · RMS {rms:.0} m{}",
                outcome_short(o),
                if d.on_log_dive {
                    String::new()
                } else {
                    format!(
                        " on the{}",
                        whose_dive(app).trim_end_matches(')').replace(" (", " ")
                    )
                }
            )),
        ]);
    }
    titles.push(vec![
        head.clone(),
        Span::raw(format!("· {} ", outcome_short(o))),
    ]);
    titles.push(vec![head, Span::raw(format!("· {} ", outcome_shorter(o)))]);
    titles.push(vec![
        Span::styled(" Depth ", theme.title()),
        Span::raw(format!("· {} ", outcome_shorter(o))),
    ]);
    let title = fit_title(titles, area.width);
    let chart =
        Chart::new(sets)
            .block(super::pane(Line::from(title), false, theme).title_bottom(
                Line::from(legend(app, theme, "dive log", area.width)).right_aligned(),
            ))
            .x_axis(time_axis(app, theme))
            .y_axis(
                Axis::default()
                    .bounds([-depth_m * 1.04, 0.0])
                    .style(theme.dim())
                    .labels(vec![
                        Line::from(format!("{depth_m:.0} m")),
                        Line::from(format!("{:.0}", depth_m / 2.0)),
                        Line::from("0"),
                    ]),
            )
            .legend_position(None);
    frame.render_widget(chart, area);
}

fn velocity(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let d = &app.derived;
    let land = landing(app);
    // The landing velocity up to the landing only: after it the lander stands still.
    let land_v = land.map(|(t, v)| [(0.0, v), (t, v)]);
    let land_t = land.map(|(t, _)| [(t, 0.0), (t, d.v_max_m_s)]);
    let mut sets = Vec::new();
    for marks in [&land_v, &land_t].into_iter().flatten() {
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Line)
                .marker(app.options.marker)
                .style(theme.color_style(theme.mark()))
                .data(marks),
        );
    }
    sets.push(
        Dataset::default()
            .graph_type(GraphType::Line)
            .marker(app.options.marker)
            .style(theme.color_style(theme.model()))
            .data(&d.velocity_series),
    );
    sets.push(
        Dataset::default()
            .graph_type(GraphType::Scatter)
            .marker(log_marker(app.options.marker))
            .style(theme.color_style(theme.log()))
            .data(if log_shown(app) { &d.log_velocity } else { &[] }),
    );
    let o = &d.descent.outcome;
    let what = |short: bool| match land {
        Some((_, v)) => format!("· lands at {v:.3} m/s "),
        None if short => format!("· {} ", outcome_shorter(o)),
        None => format!("· {} ", outcome_short(o)),
    };
    let title = fit_title(
        vec![
            vec![
                Span::styled(" Velocity vs time ", theme.title()),
                Span::raw(what(false)),
            ],
            vec![
                Span::styled(" Velocity vs time ", theme.title()),
                Span::raw(what(true)),
            ],
            vec![
                Span::styled(" Velocity ", theme.title()),
                Span::raw(what(true)),
            ],
        ],
        area.width,
    );
    let v = d.v_max_m_s;
    let chart = Chart::new(sets)
        .block(super::pane(Line::from(title), false, theme).title_bottom(
            Line::from(legend(app, theme, "dive log mean", area.width)).right_aligned(),
        ))
        .x_axis(time_axis(app, theme))
        .y_axis(
            Axis::default()
                .bounds([0.0, v])
                .style(theme.dim())
                .labels(vec![
                    Line::from("0"),
                    Line::from(format!("{:.2}", v / 2.0)),
                    Line::from(format!("{v:.2} m/s")),
                ]),
        )
        .legend_position(None);
    frame.render_widget(chart, area);
}
