//! The live view on a `TestBackend`: drawn from the shipped replay at 80×24, with and without
//! colour, and the capture in docs/src/live.md kept current.

use lander::live::session::Session;
use lander::live::source::SourceSpec;
use lander::tui::live::{LiveView, Panes, view};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

const REPLAY: &str = "assets/live/descent-2021.nmea";

/// The view after the first `lines` lines of the shipped replay.
fn view_after(lines: usize, color: bool) -> LiveView {
    let m = lander::mission::embedded();
    let s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let spec = SourceSpec::Replay {
        paths: vec![REPLAY.into()],
        speed: 0.0,
    };
    let mut v = LiveView::new(s, &[spec], color);
    let text = std::fs::read_to_string(REPLAY).expect("replay");
    for l in text.lines().take(lines) {
        v.line(l.as_bytes());
    }
    // A replay has no wall clock: show the age as zero.
    v.last_fix_age_s = Some(0.0);
    v
}

fn draw(v: &LiveView, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("terminal");
    t.draw(|f| view::render(f, v)).expect("draws");
    let buf = t.backend().buffer().clone();
    (0..h)
        .map(|y| {
            (0..w)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect::<String>()
                .trim_end()
                .to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn mid_descent_at_80x24_shows_everything_essential() {
    let v = view_after(1000, false);
    let screen = draw(&v, 80, 24);
    for want in [
        "lander live",
        "descending",
        "ETA",
        "p5–p95",
        "drag 0.55",
        "lands E",
        "Alarms",
        "none",
        "fixes/min",
        "rejected",
        "Depth",
        "Plan",
        "q quit",
        "d drop now",
    ] {
        assert!(screen.contains(want), "{want} missing:\n{screen}");
    }
}

#[test]
fn landed_and_too_small_and_help() {
    let mut v = view_after(usize::MAX, true);
    let screen = draw(&v, 100, 30);
    assert!(screen.contains("✓ landed"), "{screen}");
    assert!(screen.contains("landed 01:10"), "{screen}");
    let small = draw(&v, 60, 20);
    assert!(small.contains("terminal too small (need 80×24)"), "{small}");
    v.key(
        crossterm::event::KeyCode::Char('?'),
        crossterm::event::KeyModifiers::NONE,
    );
    assert!(draw(&v, 80, 24).contains("Any key closes this help."));
    v.key(
        crossterm::event::KeyCode::Char('x'),
        crossterm::event::KeyModifiers::NONE,
    );
    v.key(
        crossterm::event::KeyCode::Char('v'),
        crossterm::event::KeyModifiers::NONE,
    );
    assert_eq!(v.panes, Panes::Chart);
    assert!(!draw(&v, 80, 24).contains("Plan m"));
    v.key(
        crossterm::event::KeyCode::Char('q'),
        crossterm::event::KeyModifiers::NONE,
    );
    assert!(v.quit);
}

#[test]
fn docs_capture_is_current() {
    let v = view_after(1000, false);
    let screen = draw(&v, 80, 24);
    let doc = std::fs::read_to_string("docs/src/live.md").expect("chapter");
    let start = doc
        .find("<!-- live-view capture -->\n```text\n")
        .expect("capture marker");
    let body_start = start + "<!-- live-view capture -->\n```text\n".len();
    let end = body_start + doc[body_start..].find("\n```").expect("end of capture");
    if std::env::var_os("LANDER_BLESS").is_some() {
        let new = format!("{}{}{}", &doc[..body_start], screen, &doc[end..]);
        std::fs::write("docs/src/live.md", new).expect("writes");
        return;
    }
    assert!(
        doc[body_start..end] == screen,
        "docs/src/live.md capture is stale; LANDER_BLESS=1 cargo test --test live_view:\n{screen}"
    );
}

#[test]
fn whole_dive_shows_the_surfacing_and_b_follows_the_other_beacon() {
    let m = lander::mission::embedded();
    let s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let spec = SourceSpec::Replay {
        paths: vec!["assets/live/whole-dive.nmea".into()],
        speed: 0.0,
    };
    let mut v = LiveView::new(s, &[spec], false);
    let text = std::fs::read_to_string("assets/live/whole-dive.nmea").expect("feed");
    let lines: Vec<&str> = text.lines().collect();
    // Two thirds in: rising, with the surfacing predicted.
    let at = lines.len() * 5 / 6;
    for l in &lines[..at] {
        v.line(l.as_bytes());
    }
    v.last_fix_age_s = Some(0.0);
    let screen = draw(&v, 80, 24);
    for want in [
        "B01 ascending",
        "lift-off",
        "up ",
        "ascent ×0.9",
        "up at E",
        "r release",
        "b beacon",
    ] {
        assert!(screen.contains(want), "{want} missing:\n{screen}");
    }
    let key = |v: &mut LiveView, c: char| {
        v.key(
            crossterm::event::KeyCode::Char(c),
            crossterm::event::KeyModifiers::NONE,
        )
    };
    // r after the lift-off is still noted (the command time), and recorded as an event.
    key(&mut v, 'r');
    let ev = v.event.take().expect("an event for the raw log");
    assert!(
        ev.line().starts_with("# lander: release-at "),
        "{}",
        ev.line()
    );
    key(&mut v, 'r');
    assert!(v.event.is_none(), "a second release is refused");
    key(&mut v, 'b');
    assert_eq!(v.session.beacon(), Some("B07"));
    let screen = draw(&v, 80, 24);
    assert!(screen.contains("B07"), "{screen}");
    assert!(!v.accepted.is_empty(), "the rosette's own fixes are drawn");
    key(&mut v, 'b');
    assert_eq!(v.session.beacon(), Some("B01"));
    for l in &lines[at..] {
        v.line(l.as_bytes());
    }
    let screen = draw(&v, 80, 24);
    assert!(screen.contains("surfaced"), "{screen}");
}
