//! The design map (the paper's Figure 5 for the site in hand): descent time or
//! subsidence over ballast (across) × plate area (up) at the current sphere count, one
//! character per swept design. Shade characters give the band (`░▒▓█`, lightest the smallest
//! value), `✗` a design that fails a check, `○` a Pareto design with this sphere count and `◆`
//! the current design, so nothing rests on colour.
//!
//! ```text
//! ┌ Map: descent time h · 5 spheres ─────────┐
//! │1.20  ▓▓▓▓▓▓▓▒▒▒▒▒▒░░░░░░░░░░░░░░░░░░░░░░│
//! │m²    ✗✗▓▓▓▓▓▓▒▒▒▒▒▒▒░░░░░░░░░░░░░░░░░░░░│
//! │plate ✗✗✗▓▓▓▓◆▓▒▒▒○▒▒▒▒░░░░░░░░░░░░░░░░░░│
//! │0.80  ✗✗✗✗█▓▓▓▓▓▓▓▒▒▒▒▒▒▒▒░░░░░░░░░░░░░░░│
//! │      370 kg        ballast        580 kg│
//! │░ 1.15–1.52 h  ▒ 1.52–1.89 h             │
//! │▓ 1.89–2.26 h  █ 2.26–2.63 h             │
//! │✗ fails a check ◆ this design ○ Pareto   │
//! └──────────────────────────────────────────┘
//! ```

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use crate::tui::app::{App, DesignMap, MapQuantity, trim_number};
use crate::tui::theme::{self, Theme};

/// Width of the plate-area labels left of the grid, columns.
pub const Y_LABEL_WIDTH: u16 = 6;
/// Rows of legend under the grid.
pub const LEGEND_ROWS: u16 = 3;
/// The shade of each band, lightest (smallest values) first.
pub const SHADES: [&str; 4] = ["░", "▒", "▓", "█"];
/// A design that fails a check.
pub const FAIL_CELL: &str = theme::FAIL_SYMBOL;
/// The current design.
pub const MARK: &str = "◆";
/// A design of the Pareto set with the current sphere count.
pub const PARETO_CELL: &str = "○";

/// The grid (columns × rows) the map gets in a `width` × `height` terminal: the right-hand
/// column beside the design and checks, less the border, labels and legend. At least 1 × 1.
pub fn grid_dims(width: u16, height: u16) -> (usize, usize) {
    let right = width.saturating_sub(super::LEFT_WIDTH);
    let body = height.saturating_sub(3);
    let cols = right.saturating_sub(2 + Y_LABEL_WIDTH);
    let rows = body.saturating_sub(2 + 1 + LEGEND_ROWS);
    (usize::from(cols.max(1)), usize::from(rows.max(1)))
}

/// Draws the design map into `area`.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let quantity = app.map_quantity;
    let title = Line::from(vec![
        Span::styled(format!(" Map: {} ", quantity.name()), theme.title()),
        Span::raw(format!(
            "{} · {} spheres ",
            quantity.unit(),
            app.mission.design.spheres
        )),
    ]);
    let block = super::pane(title, false, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let map = match &app.derived.map {
        Some(Ok(map)) => map,
        Some(Err(e)) => {
            frame.render_widget(
                Paragraph::new(format!("no map: {e}")).wrap(Wrap { trim: true }),
                inner,
            );
            return;
        }
        None => return,
    };
    let [grid_rows, x_labels, legend_area] = Layout::vertical([
        Constraint::Min(0),
        Constraint::Length(1),
        Constraint::Length(LEGEND_ROWS),
    ])
    .areas(inner);
    let [y_labels, grid] =
        Layout::horizontal([Constraint::Length(Y_LABEL_WIDTH), Constraint::Min(0)])
            .areas(grid_rows);
    render_grid(frame, grid, map, theme);
    render_y_labels(frame, y_labels, map, theme);
    render_x_labels(frame, x_labels, map, theme);
    frame.render_widget(
        Paragraph::new(legend(
            map,
            quantity,
            app.derived.pareto_stale,
            theme,
            legend_area.width,
        )),
        legend_area,
    );
}

/// The symbol and style of cell (`ix`, `iy`).
fn cell_span(map: &DesignMap, ix: usize, iy: usize, theme: Theme) -> Span<'static> {
    if map.mark == Some((ix, iy)) {
        return Span::styled(
            MARK,
            theme
                .color_style(theme.current())
                .add_modifier(Modifier::BOLD),
        );
    }
    if map.pareto_cells.binary_search(&(ix, iy)).is_ok() {
        return Span::styled(PARETO_CELL, theme.color_style(theme.cursor()));
    }
    let cell = map.sweep.cell(ix, iy);
    match map.quantity.of(cell) {
        Some(v) if cell.failed.none() => {
            let band = map.band(v);
            Span::styled(SHADES[band], theme.color_style(theme.band(band)))
        }
        _ => Span::styled(FAIL_CELL, theme.fail()),
    }
}

fn render_grid(frame: &mut Frame, area: Rect, map: &DesignMap, theme: Theme) {
    let nx = map.sweep.x.values.len().min(usize::from(area.width));
    let ny = map.sweep.y.values.len();
    let rows = ny.min(usize::from(area.height));
    // The top row is the largest plate area.
    let lines: Vec<Line> = (0..rows)
        .map(|r| {
            let iy = ny - 1 - r;
            Line::from(
                (0..nx)
                    .map(|ix| cell_span(map, ix, iy, theme))
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    frame.render_widget(Paragraph::new(lines), area);
}

fn render_y_labels(frame: &mut Frame, area: Rect, map: &DesignMap, theme: Theme) {
    let values = &map.sweep.y.values;
    let (Some(lo), Some(hi)) = (values.first(), values.last()) else {
        return;
    };
    let rows = usize::from(area.height).min(values.len());
    let mut labels = vec![String::new(); rows];
    let mut put = |row: usize, text: String| {
        if let Some(l) = labels.get_mut(row)
            && l.is_empty()
        {
            *l = text;
        }
    };
    put(0, trim_number(*hi, 2, 2));
    put(rows.saturating_sub(1), trim_number(*lo, 2, 2));
    put(1, "m²".to_string());
    put(rows / 2, "plate".to_string());
    let lines: Vec<Line> = labels
        .into_iter()
        .map(|l| Line::from(Span::styled(l, theme.dim())))
        .collect();
    frame.render_widget(Paragraph::new(lines), area);
}

fn render_x_labels(frame: &mut Frame, area: Rect, map: &DesignMap, theme: Theme) {
    let values = &map.sweep.x.values;
    let (Some(lo), Some(hi)) = (values.first(), values.last()) else {
        return;
    };
    let width = usize::from(area.width.saturating_sub(Y_LABEL_WIDTH))
        .min(values.len())
        .max(1);
    let left = format!("{} kg", trim_number(*lo, 0, 1));
    let right = format!("{} kg", trim_number(*hi, 0, 1));
    let middle = "ballast";
    let used = left.chars().count() + right.chars().count() + middle.len();
    let text = if used + 2 <= width {
        let gap = width - used;
        format!(
            "{left}{}{middle}{}{right}",
            " ".repeat(gap / 2),
            " ".repeat(gap - gap / 2)
        )
    } else {
        format!("{left} … {right}")
    };
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::raw(" ".repeat(usize::from(Y_LABEL_WIDTH))),
            Span::styled(text, theme.dim()),
        ])),
        area,
    );
}

/// The legend in `width` columns: the four bands with their ranges (one line when every value
/// is the same, a sentence when nothing on the map sinks), then the symbols (the Pareto set
/// called stale when it was made for another depth or model), in fewer words when narrow.
pub fn legend(
    map: &DesignMap,
    quantity: MapQuantity,
    stale: bool,
    theme: Theme,
    width: u16,
) -> Vec<Line<'static>> {
    let decimals = match quantity {
        MapQuantity::DescentTime => 2,
        MapQuantity::Subsidence => 1,
    };
    let unit = quantity.unit();
    let band = |k: usize| {
        [
            Span::styled(SHADES[k], theme.color_style(theme.band(k))),
            Span::raw(format!(
                " {:.decimals$}–{:.decimals$} {unit}  ",
                map.edges[k],
                map.edges[k + 1]
            )),
        ]
    };
    let any_value = map.sweep.cells.iter().any(|c| quantity.of(c).is_some());
    let mut lines = if !any_value {
        vec![
            Line::from(Span::styled(
                super::cut_words("no design here sinks: nothing to shade", usize::from(width)),
                theme.fail(),
            )),
            Line::from(""),
        ]
    } else if map.edges[0] == map.edges[4] {
        vec![
            Line::from(vec![
                Span::styled(SHADES[0], theme.color_style(theme.band(0))),
                Span::raw(format!(" all {:.decimals$} {unit}", map.edges[0])),
            ]),
            Line::from(""),
        ]
    } else {
        vec![
            Line::from([band(0), band(1)].concat()),
            Line::from([band(2), band(3)].concat()),
        ]
    };
    let symbols = |fails: &'static str, mark: &'static str, set: &'static str| {
        Line::from(vec![
            Span::styled(FAIL_CELL, theme.fail()),
            Span::raw(fails),
            Span::styled(MARK, theme.color_style(theme.current())),
            Span::raw(mark),
            Span::styled(PARETO_CELL, theme.color_style(theme.cursor())),
            Span::raw(set),
        ])
    };
    let mark = |long: bool| match (map.mark.is_some(), long) {
        (true, _) => " this design ",
        (false, true) => " design off map ",
        (false, false) => " off map ",
    };
    let set = |long: bool| match (stale, long) {
        (false, _) => " Pareto",
        (true, true) => " stale set",
        (true, false) => " stale",
    };
    let candidates = [
        symbols(" fails a check ", mark(true), set(true)),
        symbols(" fails ", mark(true), set(true)),
        symbols(" fails ", mark(false), set(false)),
    ];
    let fitting = candidates
        .iter()
        .find(|l| l.width() <= usize::from(width))
        .unwrap_or(&candidates[2])
        .clone();
    lines.push(fitting);
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission;

    #[test]
    fn grid_dims_fill_the_right_column() {
        // 80×24: 44 columns beside the left panes, less borders and labels; 21 body rows less
        // borders, the x labels and the legend.
        assert_eq!(grid_dims(80, 24), (36, 15));
        assert_eq!(grid_dims(120, 40), (76, 31));
        assert_eq!(grid_dims(1, 1), (1, 1), "never zero");
    }

    #[test]
    fn bands_split_the_feasible_range_in_four() {
        let m = mission::embedded();
        let map = DesignMap::new(&m, None, MapQuantity::DescentTime, (30, 9)).expect("map");
        let feasible: Vec<f64> = map
            .sweep
            .cells
            .iter()
            .filter(|c| c.failed.none())
            .filter_map(|c| c.descent_time_h)
            .collect();
        let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(map.edges[0], lo);
        assert!((map.edges[4] - hi).abs() < 1e-12);
        assert_eq!(map.band(lo), 0);
        assert_eq!(map.band(hi), 3);
        assert_eq!(map.band((map.edges[1] + map.edges[2]) / 2.0), 1);
        // The sea-trial design (5, 392 kg, 0.96 m²) is on the map, near 392 kg.
        let (ix, _) = map.mark.expect("on the map");
        let x = map.sweep.x.values[ix];
        assert!((x - 392.0).abs() <= 210.0 / 29.0 / 2.0 + 1e-9, "{x}");
    }
}
