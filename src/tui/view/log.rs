//! The message log (`M`): the design's notes and the whole dive in full, then every message
//! shown this session, newest first, each wrapped at words — where a line too long for the
//! status bar or the Checks panel is read.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph};

use super::wrap_words;
use crate::tui::app::App;
use crate::tui::theme::{self, Theme};

/// The log's lines for an inner width of `width` columns.
pub fn lines(app: &App, width: usize, theme: Theme) -> Vec<Line<'static>> {
    let mut out = Vec::new();
    let section = |out: &mut Vec<Line<'static>>, title: &str| {
        if !out.is_empty() {
            out.push(Line::from(""));
        }
        out.push(Line::from(Span::styled(title.to_string(), theme.title())));
    };
    if !app.derived.notes.is_empty() {
        section(&mut out, "Design notes");
        for note in &app.derived.notes {
            for l in wrap_words(&format!("{} {note}", theme::FLAG_SYMBOL), width) {
                out.push(Line::from(Span::styled(l, theme.warn())));
            }
        }
    }
    section(&mut out, "Whole dive");
    for l in super::checks::dive_lines(app) {
        for w in wrap_words(&l, width) {
            out.push(Line::from(w));
        }
    }
    section(&mut out, "Dive logs and water");
    for l in wrap_words(&super::status_text(app), width) {
        out.push(Line::from(l));
    }
    section(&mut out, "Messages, newest first");
    if app.history.is_empty() {
        out.push(Line::from(Span::styled("none yet", theme.dim())));
    }
    for m in app.history.iter().rev() {
        let text = if m.error {
            format!("{} {}", theme::FAIL_SYMBOL, m.text)
        } else {
            format!("· {}", m.text)
        };
        let style = if m.error { theme.fail() } else { theme.text() };
        for l in wrap_words(&text, width) {
            out.push(Line::from(Span::styled(l, style)));
        }
    }
    out
}

/// Draws the log over `area`.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    frame.render_widget(Clear, area);
    let block = super::pane(" Messages · notes · whole dive ", true, theme)
        .title_bottom(Line::from(Span::styled(" Esc or M closes ", theme.dim())).centered());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let mut lines = lines(app, usize::from(inner.width), theme);
    let rows = usize::from(inner.height);
    if lines.len() > rows {
        // The oldest messages give way, and the last row says so.
        let cut = lines.len() - rows + 1;
        lines.truncate(rows.saturating_sub(1));
        lines.push(Line::from(Span::styled(
            format!("… {cut} older lines not shown"),
            theme.dim(),
        )));
    }
    frame.render_widget(Paragraph::new(lines), inner);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_keeps_words_whole() {
        assert_eq!(
            wrap_words("the quick brown fox", 9),
            vec!["the quick", "brown fox"]
        );
        assert_eq!(wrap_words("abcdefghij", 4), vec!["abcd", "efgh", "ij"]);
        assert_eq!(wrap_words("", 4), vec![""]);
        for l in wrap_words("a long sentence that wraps at words, never inside one", 12) {
            assert!(l.chars().count() <= 12, "{l}");
        }
    }
}
