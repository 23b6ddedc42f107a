//! The checks pane: every check with its value, limit and margin, pass or fail as a symbol and
//! a word, the verdict (`READY`, `AT RISK` with the Monte Carlo's failure probability, or what
//! fails), then the design's flags in full.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::montecarlo::verdict::{self, Kind, Nominal, Verdict};
use crate::physics::{Check, CheckKind, Outcome};
use crate::tui::app::App;
use crate::tui::theme::{self, Theme};

use crate::format::fixed as fmt;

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
    // The net weight with digits enough to tell a bare pass from zero (three significant
    // digits, up to four decimals): `0.0312 > 0 kg`, never `0.0 > 0.0 kg`.
    let decimals = match (c.kind, c.value) {
        (CheckKind::Sinks, Some(v)) => significant_decimals(v, 3, 4).max(decimals),
        _ => decimals,
    };
    let limit = match c.kind {
        CheckKind::Sinks => format!("{:.1}", c.limit),
        _ => format!("{:.decimals$}", c.limit),
    };
    let margin = crate::format::signed(c.margin, decimals);
    let body = format!(
        "{} {relation} {limit} {unit}  margin {margin}",
        fmt(c.value, decimals),
    );
    // Indented by four, or by two when the extra digits need the room (the pane's 34 columns).
    let indent = if body.chars().count() + 4 <= 34 { 4 } else { 2 };
    (
        format!("{symbol} {word} {name}"),
        format!("{}{body}", " ".repeat(indent)),
    )
}

/// Decimals that show `v` with `digits` significant digits, at most `max`.
pub fn significant_decimals(v: f64, digits: i32, max: usize) -> usize {
    if v == 0.0 || !v.is_finite() {
        return 1;
    }
    let magnitude = v.abs().log10().floor() as i32;
    usize::try_from((digits - 1 - magnitude).max(0))
        .unwrap_or(0)
        .min(max)
}

/// When the lander sinks at the surface but does not reach the seabed (it stalls in denser
/// water, or the time limit ends first): what to tell the operator.
pub fn seabed_warning(app: &App) -> Option<String> {
    let limit_h = app.mission.simulation.max_time_h;
    match app.derived.descent.outcome {
        Outcome::Stalled { depth_m, .. } => Some(format!(
            "too light: stalls at {depth_m:.0} m, never reaches the seabed; add ballast"
        )),
        Outcome::TimedOut { depth_m, .. } => Some(format!(
            "too light: at {depth_m:.0} m when the {} h limit ends, not on the seabed",
            crate::tui::app::trim_number(limit_h, 0, 2)
        )),
        _ => None,
    }
}

/// The head line of a check with the Monte Carlo's probability that it fails, in the pane's
/// 34 columns: `✓ PASS descent time  P(fail)  3.1%`.
pub fn check_head_with_probability(c: &Check, p_fail: f64) -> String {
    let (symbol, word) = if c.pass {
        (theme::PASS_SYMBOL, "PASS")
    } else {
        (theme::FAIL_SYMBOL, "FAIL")
    };
    let name = match c.kind {
        CheckKind::Sinks => "sinks",
        CheckKind::DescentTime => "descent time",
        CheckKind::Subsidence => "subsidence",
    };
    format!("{symbol} {word} {name:<13}P(fail) {:>5.1}%", p_fail * 100.0)
}

/// Beside the verdict, where the model misses its dive log: whether the calibrated model's
/// checks pass for the design on screen, its figures, and whether that differs from the checks
/// of the model in use (whose verdict is the one shown above).
pub fn calibrated_lines(app: &App) -> Vec<String> {
    let d = &app.derived;
    let Some(c) = &d.calibrated else {
        return Vec::new();
    };
    let a = &c.assessment;
    // Its checks only: the calibrated model's own Monte Carlo is `check`'s and the sheet's.
    let verdict = if a.feasible() { "passes" } else { "fails" };
    let same = if c.verdict_differs(&d.assessment) {
        "(differs)"
    } else {
        "too"
    };
    let figures = match (a.steady.descent_time_h, a.steady.subsidence_mm) {
        (Some(t), Some(sub)) => format!("{t:.2} h · {sub:.1} mm"),
        _ if a.steady.net_weight_kg <= 0.0 => "floats".to_string(),
        _ => "does not land".to_string(),
    };
    let fit = d
        .log_miss
        .as_ref()
        .and_then(|m| m.calibrated.as_ref())
        .map_or_else(String::new, |f| {
            format!(
                " ({})",
                f.value
                    .replace("drag scale ", "drag ×")
                    .replace("weight trim ", "trim ")
            )
        });
    vec![
        format!("≈ calibrated: {verdict} {same}"),
        format!("  {figures}{fit}"),
    ]
}

/// The whole dive in three lines: ascent, surfacing, drift; what is missing said in words.
pub fn dive_lines(app: &App) -> Vec<String> {
    let d = &app.derived;
    let plan = &d.plan;
    let lands = d.descent.outcome.landing_time_s().is_some();
    let ascent = match (plan.ascent.velocity_m_s, plan.ascent.time_h) {
        _ if !lands => "ascent: none, it never lands".to_string(),
        (Some(v), Some(t)) => format!("ascent {v:.3} m/s, {t:.2} h up"),
        _ => format!(
            "ascent: does not rise (lift {:.1} kg)",
            plan.ascent.min_lift_kg
        ),
    };
    let landing_h = d.descent.outcome.landing_time_s().map(|t| t / 3600.0);
    let surfacing = match (plan.release_after_h, plan.surfacing_time_h(landing_h)) {
        (_, Some(t)) => format!("surfaces {t:.2} h after the drop"),
        (None, _) => "surfacing: no bottom time planned".to_string(),
        (Some(_), None) => "surfacing: never".to_string(),
    };
    let drift = match &plan.drift {
        Some(dr) => format!(
            "drift: lands {:.0} m toward {:03.0}°",
            dr.landing.distance_m(),
            dr.landing.bearing_deg()
        ),
        None if app.mission.current.depth_m.is_empty() => {
            "drift: no current in the mission".to_string()
        }
        None => "drift: none, it does not land".to_string(),
    };
    vec![ascent, surfacing, drift]
}

/// The summary: `READY` or `N CHECKS FAIL`.
pub fn summary(failures: usize) -> String {
    match failures {
        0 => "READY · all checks pass".to_string(),
        1 => "1 CHECK FAILS".to_string(),
        n => format!("{n} CHECKS FAIL"),
    }
}

/// The planner's verdict on the design on screen ([`verdict::judge`]): its checks, whether it
/// lands and rises, whether the deck is ready, and the keystroke's Monte Carlo.
pub fn planner_verdict(app: &App) -> Verdict {
    let d = &app.derived;
    let m = &app.mission;
    let deck_ready = crate::deck::design_deck(m, &m.design, m.site.depth_m)
        .as_ref()
        .is_none_or(crate::deck::DesignDeck::feasible);
    let nominal = Nominal {
        assessment: &d.assessment,
        lands: d.descent.outcome.landing_time_s().is_some(),
        rises: d.plan.ascent.rises(),
        deck_ready,
    };
    let mc = match &d.monte_carlo {
        Some(Ok(mc)) => Some(mc),
        _ => None,
    };
    verdict::judge(m, nominal, mc)
}

/// The verdict's line: `✓ READY · P(fail) 1.2% ≤ 5%`; `✗ AT RISK: the descent takes longer
/// than 3 h in 48.4 % of dives (5 % allowed)` (the pane wraps it); or what stops it
/// (`✗ 1 CHECK FAILS`, `✗ NOT READY · never lands`, …).
pub fn verdict_line(v: &Verdict, failures: usize) -> String {
    let limit = format!("{}%", trim_percent(v.max_failure_probability));
    let p = v.failure_probability.map(|p| format!("{:.1}%", p * 100.0));
    match (v.kind, p) {
        (Kind::Ready, Some(p)) => format!("{} READY · P(fail) {p} ≤ {limit}", theme::PASS_SYMBOL),
        (Kind::Ready, None) => format!("{} {}", theme::PASS_SYMBOL, summary(0)),
        // The sentence `check` and the sheet give (wrapped to the pane): what fails how often.
        (Kind::AtRisk, _) => format!("{} {}", theme::FAIL_SYMBOL, v.headline()),
        (Kind::Fails, _) => format!("{} {}", theme::FAIL_SYMBOL, summary(failures)),
        (Kind::NeverLands, _) => format!("{} NOT READY · never lands", theme::FAIL_SYMBOL),
        (Kind::DoesNotRise, _) => format!("{} NOT READY · does not rise", theme::FAIL_SYMBOL),
        (Kind::DeckNotReady, _) => format!("{} NOT READY · deck not ready", theme::FAIL_SYMBOL),
    }
}

/// A fraction as a percentage without trailing zeros: `5`, `2.5`.
fn trim_percent(p: f64) -> String {
    let s = format!("{:.2}", p * 100.0);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Draws the checks pane into `area`.
pub fn render(frame: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let a = &app.derived.assessment;
    let mc = match &app.derived.monte_carlo {
        Some(Ok(mc)) => Some(mc),
        _ => None,
    };
    let mut lines = Vec::new();
    for c in &a.checks {
        let (mut head, detail) = check_lines(c);
        if let Some(mc) = mc {
            let p = &mc.failure_probability;
            let p_fail = match c.kind {
                CheckKind::Sinks => p.sinks,
                CheckKind::DescentTime => p.descent_time,
                CheckKind::Subsidence => p.subsidence,
            };
            head = check_head_with_probability(c, p_fail);
        }
        let style = if c.pass { theme.pass() } else { theme.fail() };
        lines.push(Line::from(Span::styled(head, style)));
        lines.push(Line::from(Span::raw(detail)));
    }
    if let Some(mc) = mc {
        let p = mc.failure_probability.rises;
        let rises = app.derived.plan.ascent.rises();
        let (symbol, word) = if rises {
            (theme::PASS_SYMBOL, "PASS")
        } else {
            (theme::FAIL_SYMBOL, "FAIL")
        };
        lines.push(Line::from(Span::styled(
            format!("{symbol} {word} {:<13}P(fail) {:>5.1}%", "rises", p * 100.0),
            if rises { theme.pass() } else { theme.fail() },
        )));
    }
    let verdict = planner_verdict(app);
    let style = if verdict.ready() {
        theme.pass().add_modifier(ratatui::style::Modifier::BOLD)
    } else {
        theme.fail()
    };
    lines.push(Line::from(Span::styled(
        verdict_line(&verdict, a.failures()),
        style,
    )));
    let warning = seabed_warning(app);
    if let Some(w) = warning {
        lines.push(Line::from(Span::styled(
            format!("{} {w}", theme::FLAG_SYMBOL),
            theme.warn(),
        )));
    }
    for l in calibrated_lines(app) {
        lines.push(Line::from(Span::styled(l, theme.warn())));
    }

    for note in &app.derived.notes {
        lines.push(Line::from(Span::styled(
            format!("{} {note}", theme::FLAG_SYMBOL),
            theme.warn(),
        )));
    }
    // The whole dive after the flags: a flag explains what was just typed, and the whole dive
    // is also in the dive view (v) when the flags take its rows.
    for l in dive_lines(app) {
        lines.push(Line::from(Span::raw(l)));
    }
    let block = super::pane(" Checks ", false, theme);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    frame.render_widget(
        Paragraph::new(fit_rows(lines, inner.width, inner.height, theme)),
        inner,
    );
}

/// `lines` wrapped at words into `width` columns; when more rows than `height` result, the
/// last row says how many more there are and where to read them (the log, `M`).
pub fn fit_rows(
    lines: Vec<Line<'static>>,
    width: u16,
    height: u16,
    theme: Theme,
) -> Vec<Line<'static>> {
    let mut rows: Vec<Line<'static>> = Vec::new();
    for line in lines {
        let style = line.spans.first().map(|s| s.style).unwrap_or_default();
        let text: String = line.spans.iter().map(|s| s.content.as_ref()).collect();
        if Span::raw(text.clone()).width() <= usize::from(width) {
            rows.push(line);
            continue;
        }
        let indent = text.len() - text.trim_start().len();
        let text = text.trim_start();
        for (i, w) in super::wrap_words(text, usize::from(width).saturating_sub(2 + indent))
            .into_iter()
            .enumerate()
        {
            // Continuation rows indented under the text.
            let lead = if i == 0 { indent } else { indent + 2 };
            let w = format!("{}{w}", " ".repeat(lead));
            rows.push(Line::from(Span::styled(w, style)));
        }
    }
    let height = usize::from(height);
    if rows.len() > height {
        let hidden = rows.len() - height + 1;
        rows.truncate(height.saturating_sub(1));
        rows.push(Line::from(Span::styled(
            format!("… {hidden} more: M shows all"),
            theme.warn(),
        )));
    }
    rows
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
