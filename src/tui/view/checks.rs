//! The checks pane: every check with its value, limit and margin, pass or fail as a symbol and
//! a word, one summary line (`READY` or `N CHECKS FAIL`), then the design's flags in full.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use crate::physics::{Check, CheckKind};
use crate::tui::app::App;
use crate::tui::theme::{self, Theme};

fn fmt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.decimals$}"))
}

/// The two lines of one check: verdict and name, then value, limit and margin.
pub fn check_lines(c: &Check) -> (String, String) {
    let (symbol, word) = if c.pass {
        (theme::PASS_SYMBOL, "PASS")
    } else {
        (theme::FAIL_SYMBOL, "FAIL")
    };
    let (name, relation, decimals) = match c.kind {
        CheckKind::Sinks => ("sinks (net weight in water)", ">", 1),
        CheckKind::DescentTime => ("descent time (Eq. 11)", "≤", 2),
        CheckKind::Subsidence => ("subsidence (Eq. 12)", "≤", 1),
    };
    let unit = c.kind.unit();
    let margin = c
        .margin
        .map_or_else(|| "—".to_string(), |m| format!("{m:+.decimals$}"));
    (
        format!("{symbol} {word} {name}"),
        format!(
            "    {} {relation} {:.decimals$} {unit}  margin {margin}",
            fmt(c.value, decimals),
            c.limit
        ),
    )
}

/// The summary: `READY` or `N CHECKS FAIL`.
pub fn summary(failures: usize) -> String {
    match failures {
        0 => "READY · all checks pass".to_string(),
        1 => "1 CHECK FAILS".to_string(),
        n => format!("{n} CHECKS FAIL"),
    }
}

/// Draws the checks pane into `area`.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let a = &app.derived.assessment;
    let mut lines = Vec::new();
    for c in &a.checks {
        let (head, detail) = check_lines(c);
        let style = if c.pass { theme.pass() } else { theme.fail() };
        lines.push(Line::from(Span::styled(head, style)));
        lines.push(Line::from(Span::raw(detail)));
    }
    let failures = a.failures();
    let style = if failures == 0 {
        theme.pass().add_modifier(ratatui::style::Modifier::BOLD)
    } else {
        theme.fail()
    };
    let mark = if failures == 0 {
        theme::PASS_SYMBOL
    } else {
        theme::FAIL_SYMBOL
    };
    lines.push(Line::from(Span::styled(
        format!("{mark} {}", summary(failures)),
        style,
    )));
    for note in &app.derived.notes {
        lines.push(Line::from(Span::styled(
            format!("{} {note}", theme::FLAG_SYMBOL),
            theme.warn(),
        )));
    }
    let block = super::pane(" Checks ", false, theme);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block),
        area,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_words() {
        assert_eq!(summary(0), "READY · all checks pass");
        assert_eq!(summary(2), "2 CHECKS FAIL");
        assert_eq!(summary(1), "1 CHECK FAILS");
    }

    #[test]
    fn a_failing_check_says_fail_in_words() {
        let c = Check {
            kind: CheckKind::DescentTime,
            value: Some(3.5),
            limit: 3.0,
            margin: Some(-0.5),
            pass: false,
        };
        let (head, detail) = check_lines(&c);
        assert_eq!(head, "✗ FAIL descent time (Eq. 11)");
        assert_eq!(detail, "    3.50 ≤ 3.00 h  margin -0.50");
    }
}
