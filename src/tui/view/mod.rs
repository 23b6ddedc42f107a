//! Drawing: free `render` functions, one file per panel, all reading [`App`] and writing a
//! frame. Nothing here changes state.
//!
//! The main screen at 80×24 (wider and taller terminals give the right column the extra room):
//!
//! ```text
//! ┌ title: lander · mission · depth · file · modified ─────────────────────────────┐
//! │┌ Design ──────────────────────┐┌ Depth vs time ────────────────────────────────┐│
//! ││> Depth   5133 m              ││ model curve, dive log, seabed, landing         ││
//! ││  Spheres    5                ││                                                ││
//! ││  ...                         │└────────────────────────────────────────────────┘│
//! │├ Checks ──────────────────────┤┌ Pareto ─────────────────────────────────────────┐│
//! ││ ✓ PASS ... / READY           ││ scatter T × D          │ the cursor's design     ││
//! │└──────────────────────────────┘└─────────────────────────────────────────────────┘│
//! │ message line                                                                      │
//! └ key hints ────────────────────────────────────────────────────────────────────────┘
//! ```
//!
//! `v` gives the whole right-hand column to the design map ([`map`]), then to the whole dive
//! ([`dive`]: ascent, surfacing, drift and its plan view, the Monte Carlo), instead of the
//! chart and the Pareto picker.

mod chart;
pub mod checks;
mod design;
pub mod dive;
mod help;
pub mod log;
pub mod map;
mod pareto;
mod stations;
mod too_small;

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};

use super::app::{Action, App, BodyView, Mode, Screen, trim_number};
use super::keys;
use super::theme::Theme;

/// Smallest terminal the main screen is drawn in, columns.
pub const MIN_WIDTH: u16 = 80;
/// Smallest terminal the main screen is drawn in, rows.
pub const MIN_HEIGHT: u16 = 24;
/// Width of the left column (design and checks), columns.
pub const LEFT_WIDTH: u16 = 36;

/// The terminal's size as the state needs it: whether the main screen fits and the design
/// map's grid. The event loop hands it to [`App::set_screen`] at start and on every resize.
pub fn screen(width: u16, height: u16) -> Screen {
    Screen {
        size: (width, height),
        fits: width >= MIN_WIDTH && height >= MIN_HEIGHT,
        map_grid: map::grid_dims(width, height),
    }
}

/// Draws the whole screen for `app`.
pub fn render(frame: &mut Frame, app: &App) {
    let area = frame.area();
    let theme = Theme::new(app.options.color);
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        too_small::render(frame, area, app, theme);
        return;
    }
    let [title, body, status, hints] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    render_title(frame, title, app, theme);
    let [left, right] =
        Layout::horizontal([Constraint::Length(LEFT_WIDTH), Constraint::Min(0)]).areas(body);
    let [design_area, checks_area] =
        Layout::vertical([Constraint::Length(8), Constraint::Min(0)]).areas(left);
    design::render(frame, design_area, app, theme);
    checks::render(frame, checks_area, app, theme);
    match app.view {
        BodyView::Charts => {
            let pareto_rows = if app.pareto.is_some() {
                (body.height * 2 / 5).max(9)
            } else {
                4
            };
            let [chart_area, pareto_area] =
                Layout::vertical([Constraint::Min(0), Constraint::Length(pareto_rows)])
                    .areas(right);
            chart::render(frame, chart_area, app, theme);
            pareto::render(frame, pareto_area, app, theme);
        }
        BodyView::Map => map::render(frame, right, app, theme),
        BodyView::Dive => dive::render(frame, right, app, theme),
    }
    render_status(frame, status, app, theme);
    render_hints(frame, hints, app, theme);
    match &app.mode {
        // The overlay may cover the title and the status line too: at 80×24 it needs every
        // row but the hints.
        Mode::Help => help::render(frame, title.union(body).union(status), theme),
        Mode::Log => log::render(frame, title.union(body).union(status), app, theme),
        Mode::EditValue { .. }
        | Mode::SavePath { .. }
        | Mode::SheetPath { .. }
        | Mode::ConfirmQuit
        | Mode::Recover { .. } => {
            render_prompt(frame, body, app, theme);
        }
        Mode::Stations { cursor } => stations::render(frame, body, app, *cursor, theme),
        Mode::Normal => {}
    }
}

/// A bordered block with a title, bold and coloured when `focused`.
pub(crate) fn pane<'a>(title: impl Into<Line<'a>>, focused: bool, theme: Theme) -> Block<'a> {
    Block::default()
        .borders(Borders::ALL)
        .border_style(theme.border(focused))
        .title(title)
        .title_style(theme.title())
}

/// The top line: program, mission, depth, the file `s` writes and the modified mark on the
/// left, the model in use on the right. The model, the depth and the file are always shown;
/// when the line is short the program's name goes first, then the mission's name is
/// shortened, then the file's folder.
fn render_title(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let depth = format!("{} m", app.value_text(super::app::Field::Depth));
    // The file `s` writes: as given when it is a short relative path, otherwise its name.
    let file = match app.source.path.as_deref() {
        Some(p) if p.is_relative() && p.as_os_str().len() <= 30 => p.display().to_string(),
        Some(p) => p.file_name().map_or_else(
            || p.display().to_string(),
            |n| format!("…/{}", n.to_string_lossy()),
        ),
        None => app.source.display_name(),
    };
    let short_file = file.clone();
    let name = app.mission.name.as_str();
    // The left part: [lander ·] [name ·] [depth ·] file [· * unsaved].
    let left = |with_lander: bool, name: Option<&str>, with_depth: bool, file: &str| {
        let mut spans = Vec::new();
        if with_lander {
            spans.push(Span::styled(" lander", theme.title()));
            spans.push(Span::raw(" ·"));
        }
        let mut parts: Vec<String> = Vec::new();
        parts.extend(name.map(str::to_string));
        if with_depth {
            parts.push(depth.clone());
        }
        parts.push(file.to_string());
        spans.push(Span::raw(format!(" {}", parts.join(" · "))));
        if app.modified() {
            spans.push(Span::styled(" · * unsaved", theme.warn()));
        }
        spans
    };
    let width = |spans: &[Span]| spans.iter().map(Span::width).sum::<usize>();
    let models = [
        format!("model: {} ", app.derived.model_label),
        format!("model: {} ", app.derived.coefficients.short()),
    ];
    let mut chosen = None;
    'models: for model in &models {
        let room = usize::from(area.width).saturating_sub(model.chars().count() + 1);
        // The mission's name cut at a word to what is left beside the rest, if a few
        // characters remain.
        let bare = width(&left(false, Some(""), true, &file));
        let keep = room.saturating_sub(bare);
        let short_name = (keep >= 8).then(|| cut_words(name, keep));
        let candidates = [
            Some(left(true, Some(name), true, &file)),
            Some(left(false, Some(name), true, &file)),
            short_name
                .as_deref()
                .map(|n| left(false, Some(n), true, &file)),
            Some(left(false, None, true, &file)),
            Some(left(false, None, true, &short_file)),
            Some(left(false, None, false, &short_file)),
        ];
        for c in candidates.into_iter().flatten() {
            if width(&c) <= room {
                chosen = Some((c, model.clone(), room));
                break 'models;
            }
        }
    }
    let (mut spans, model, room) = chosen.unwrap_or_else(|| {
        let model = models[1].clone();
        let room = usize::from(area.width).saturating_sub(model.chars().count() + 1);
        (left(false, None, false, &short_file), model, room)
    });
    let used = width(&spans);
    spans.push(Span::raw(" ".repeat(room.saturating_sub(used) + 1)));
    spans.push(Span::styled(model, theme.dim()));
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// What the message line says when there is no message: the dive logs and the water.
pub fn status_text(app: &App) -> String {
    let log = match (&app.log_error, app.logs.as_slice()) {
        (Some(e), _) => format!("dive log not loaded: {e}"),
        (None, []) => "no dive log named by the mission".to_string(),
        (None, logs) => format!(
            "log {}",
            logs.iter()
                .zip(&app.derived.log_rms_m)
                .map(|(l, rms)| {
                    let last_min = l.points.last().map_or(0.0, |p| p.t_s / 60.0);
                    format!(
                        "{}: {} fixes to {last_min:.0} min, RMS {rms:.0} m{}",
                        l.name,
                        l.points.len(),
                        chart::whose_dive(app)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        ),
    };
    let water = match app.mission.water.model {
        crate::mission::dive::WaterModel::Constant => format!(
            "water {} kg/m³",
            app.mission.environment.water_density_kg_m3
        ),
        crate::mission::dive::WaterModel::Teos10 => "water TEOS-10".to_string(),
        crate::mission::dive::WaterModel::Cast => crate::ctd::water::status(&app.mission),
    };
    if app.mission.water.model == crate::mission::dive::WaterModel::Cast {
        // The cast first: where it stops matters more than the log's RMS.
        format!("{water} · {log}")
    } else {
        format!("{log} · {water}")
    }
}

/// `text` in `width` columns: whole when it fits, otherwise cut at a word with a pointer to
/// the log, where it is in full.
fn fit_status(text: &str, width: usize) -> String {
    const MORE: &str = " (M: in full)";
    if Span::raw(text).width() <= width {
        text.to_string()
    } else {
        format!(
            "{}{MORE}",
            cut_words(text, width.saturating_sub(MORE.len()))
        )
    }
}

/// The message line: the last message, or what the model and the logs are.
fn render_status(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let width = usize::from(area.width);
    let line = match &app.message {
        Some(m) if m.error => Line::from(vec![
            Span::styled(format!(" {} ", super::theme::FAIL_SYMBOL), theme.fail()),
            Span::styled(fit_status(&m.text, width.saturating_sub(3)), theme.fail()),
        ]),
        Some(m) => Line::from(Span::raw(format!(
            " {}",
            fit_status(&m.text, width.saturating_sub(1))
        ))),
        // The model misses its own dive log: that is what the operator must see first.
        None if app.derived.log_miss.is_some() => {
            let miss = app.derived.log_miss.as_ref().map(|m| m.short_line());
            Line::from(Span::styled(
                format!(
                    " {} {}",
                    super::theme::FLAG_SYMBOL,
                    fit_status(
                        &format!("{} (m)", miss.unwrap_or_default()),
                        width.saturating_sub(3)
                    )
                ),
                theme.warn(),
            ))
        }
        None => Line::from(Span::styled(
            format!(
                " {}",
                fit_status(&status_text(app), width.saturating_sub(1))
            ),
            theme.dim(),
        )),
    };
    frame.render_widget(Paragraph::new(line), area);
}

/// The key-hint bar, from the binding table for the current context. Help and quit are
/// always shown; other entries that do not fit are left off from the end.
fn render_hints(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let entry_width = |b: &keys::Binding| {
        b.hint_keys.chars().count() + b.hint.map_or(0, |w| w.chars().count()) + 3
    };
    let all = keys::hints(app.scope());
    let essential = |b: &keys::Binding| {
        keys::triggers(b, Action::ToggleHelp) || keys::triggers(b, Action::Quit)
    };
    let mut budget = usize::from(area.width).saturating_sub(
        all.iter()
            .filter(|b| essential(b))
            .map(|b| entry_width(b))
            .sum(),
    );
    let mut shown = Vec::new();
    for b in &all {
        if essential(b) {
            shown.push(*b);
        } else if entry_width(b) <= budget {
            budget -= entry_width(b);
            shown.push(*b);
        } else {
            budget = 0;
        }
    }
    let spans: Vec<Span> = shown
        .iter()
        .flat_map(|b| {
            [
                Span::raw(" "),
                Span::styled(b.hint_keys, theme.key()),
                Span::raw(format!(" {} ", b.hint.unwrap_or(""))),
            ]
        })
        .collect();
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// `text` when it fits in `width` columns; otherwise its longest start that ends at a word
/// boundary, followed by `…` (a single word longer than `width` is cut where it must be).
pub fn cut_words(text: &str, width: usize) -> String {
    let cw = |c: char| Span::raw(c.to_string()).width();
    if Span::raw(text).width() <= width {
        return text.to_string();
    }
    let room = width.saturating_sub(1);
    let mut best = None;
    let mut used = 0;
    for (i, c) in text.char_indices() {
        used += cw(c);
        if used > room {
            break;
        }
        let next = text[i + c.len_utf8()..].chars().next();
        if next.is_none_or(char::is_whitespace) && !c.is_whitespace() {
            best = Some(i + c.len_utf8());
        }
    }
    let head = match best {
        Some(end) => text[..end]
            .trim_end_matches([' ', '·', ',', ';', ':'])
            .to_string(),
        None => {
            // One long word: cut where it must be.
            let mut w = 0;
            text.chars()
                .take_while(|c| {
                    w += cw(*c);
                    w <= room
                })
                .collect()
        }
    };
    format!("{head}…")
}

/// A centred rectangle of at most `width`×`height` inside `area`.
pub(crate) fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// `text` broken at spaces into lines of at most `width` columns (a word longer than that is
/// broken where it must be).
pub fn wrap_words(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let w = |s: &str| Span::raw(s.to_string()).width();
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let mut word = word.to_string();
        loop {
            let sep = usize::from(!line.is_empty());
            if w(&line) + sep + w(&word) <= width {
                if sep == 1 {
                    line.push(' ');
                }
                line.push_str(&word);
                break;
            }
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
                continue;
            }
            // A word longer than the line: break it.
            let mut head = String::new();
            let mut rest = word.chars();
            for c in rest.by_ref() {
                if w(&head) + w(&c.to_string()) > width {
                    lines.push(std::mem::take(&mut head));
                    head.push(c);
                    break;
                }
                head.push(c);
            }
            word = head + &rest.collect::<String>();
            if w(&word) <= width {
                line = word;
                break;
            }
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// The prompt box: typing a value, typing a path, or the quit question.
fn render_prompt(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let mut lines: Vec<Line> = Vec::new();
    let title;
    match &app.mode {
        Mode::EditValue {
            field,
            input,
            error,
        } => {
            title = format!(" Type {} ", field.label().to_lowercase());
            let unit = field.unit();
            lines.push(Line::from(vec![
                Span::raw(format!("{} ", field.label())),
                Span::styled(format!("{input}_"), theme.title()),
                Span::raw(format!(" {unit}")),
            ]));
            lines.push(Line::from(Span::styled(
                format!("now {} {unit}", app.value_text(*field)),
                theme.dim(),
            )));
            if let Some(e) = error {
                lines.push(Line::from(Span::styled(
                    format!("{} {e}", super::theme::FAIL_SYMBOL),
                    theme.fail(),
                )));
            }
        }
        Mode::SheetPath { input, error, .. } => {
            title = " Write the pre-dive sheet (HTML) ".to_string();
            lines.push(Line::from(vec![
                Span::raw("Path "),
                Span::styled(format!("{input}_"), theme.title()),
            ]));
            lines.push(Line::from(Span::styled(
                format!("for the design shown, model: {}", app.derived.model_label),
                theme.dim(),
            )));
            lines.push(Line::from(Span::styled(
                "a relative path starts in the folder lander was started in",
                theme.dim(),
            )));
            if let Some(e) = error {
                lines.push(Line::from(Span::styled(
                    format!("{} {e}", super::theme::FAIL_SYMBOL),
                    theme.fail(),
                )));
            }
        }
        Mode::SavePath { input, error, .. } => {
            title = " Save mission as ".to_string();
            lines.push(Line::from(vec![
                Span::raw("Path "),
                Span::styled(format!("{input}_"), theme.title()),
            ]));
            lines.push(Line::from(Span::styled(
                "relative to the folder lander was started in; comments are kept",
                theme.dim(),
            )));
            if let Some(e) = error {
                lines.push(Line::from(Span::styled(
                    format!("{} {e}", super::theme::FAIL_SYMBOL),
                    theme.fail(),
                )));
            }
        }
        Mode::Recover {
            path,
            design,
            depth_m,
        } => {
            title = " Unsaved design found ".to_string();
            lines.push(Line::from(
                "lander was ended last time with this design unsaved:",
            ));
            lines.push(Line::from(format!(
                "depth {} m · {} spheres · ballast {} kg · plate {} m²",
                trim_number(*depth_m, 0, 2),
                design.spheres,
                trim_number(design.ballast_kg, 1, 3),
                trim_number(design.plate_area_m2, 2, 4),
            )));
            lines.push(Line::from(Span::styled(
                format!("kept in {}", path.display()),
                theme.dim(),
            )));
        }
        _ => {
            title = " Unsaved changes ".to_string();
            lines.push(Line::from(
                "The design or depth differs from what was last saved. Quit anyway?",
            ));
        }
    }
    let width = 70u16.min(area.width);
    let inner = usize::from(width.saturating_sub(2)).max(1);
    // Rows once wrapped (a word-wrapped line may take one more row than its width says).
    let rows: usize = lines
        .iter()
        .map(|l| match l.width() {
            0 => 1,
            w if w <= inner => 1,
            w => w.div_ceil(inner) + 1,
        })
        .sum();
    let height = u16::try_from(rows + 4).unwrap_or(u16::MAX);
    let rect = centered(area, width, height);
    frame.render_widget(Clear, rect);
    let hint_line: Vec<Span> = keys::hints(app.scope())
        .into_iter()
        .flat_map(|b| {
            [
                Span::styled(b.hint_keys, theme.key()),
                Span::raw(format!(" {}   ", b.hint.unwrap_or(""))),
            ]
        })
        .collect();
    lines.push(Line::from(""));
    lines.push(Line::from(hint_line));
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(pane(title, true, theme)),
        rect,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_words_ends_on_a_word_and_says_there_is_more() {
        assert_eq!(cut_words("short", 10), "short");
        assert_eq!(
            cut_words("Western Pacific 2021, sea water", 20),
            "Western Pacific…"
        );
        assert_eq!(cut_words("a · b · c", 6), "a · b…");
        assert_eq!(cut_words("unbreakable", 5), "unbr…");
        assert!(Span::raw(cut_words("Western Pacific 2021", 9)).width() <= 9);
    }

    #[test]
    fn the_states_default_screen_is_the_smallest_main_screen() {
        assert_eq!(Screen::default(), screen(MIN_WIDTH, MIN_HEIGHT));
        assert!(!screen(MIN_WIDTH - 1, MIN_HEIGHT).fits);
        assert!(!screen(MIN_WIDTH, MIN_HEIGHT - 1).fits);
    }
}
