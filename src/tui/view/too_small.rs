//! The screen shown when the terminal is smaller than 80×24.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Wrap};

use super::{MIN_HEIGHT, MIN_WIDTH};
use crate::tui::theme::Theme;

/// Draws the "terminal too small" notice into `area`, at any size down to 1×1.
pub fn render(frame: &mut Frame, area: Rect, theme: Theme) {
    let lines = vec![
        Line::styled(
            format!("terminal too small (need {MIN_WIDTH}×{MIN_HEIGHT})"),
            theme.warn(),
        ),
        Line::from(format!("now {}×{}", area.width, area.height)),
        Line::styled("enlarge it, or press q to quit", theme.dim()),
    ];
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }), area);
}
