//! The planner driven by keys through its real event loop on a `TestBackend`: snapshots of the
//! screens, behaviour by keys, saving, quitting, and rendering at every small size.

use std::io;

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use lander::cli::tui::{MarkerArg, TuiArgs, build_app};
use lander::mission::{self, Design};
use lander::optimize::ParetoPoint;
use lander::physics;
use lander::tui::app::{BodyView, ChartMode, Mode};
use lander::tui::{self, App};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::style::Color;

/// The planner on the embedded default as `lander` opens it (with the shipped Pareto set),
/// without colour.
fn app() -> App {
    let args = TuiArgs {
        no_color: true,
        ..TuiArgs::default()
    };
    let mut a = build_app(&args).expect("embedded default loads");
    // A recovery file that a planner killed by a signal left in this user's state folder must
    // not steer these tests (the offer would take their first keys); it stays for the user.
    if matches!(a.mode, Mode::Recover { .. }) {
        a.mode = Mode::Normal;
    }
    a
}

/// A small Pareto set built from real steady evaluations (Eq. 11, 12) of feasible designs:
/// every feasible design is non-dominated here, since T and D both depend on v only.
fn fixture_set(depth_m: f64) -> Vec<ParetoPoint> {
    let m = mission::embedded();
    let mut out = Vec::new();
    for (spheres, ballast_kg, plate_area_m2) in [
        (6, 560.0, 1.2),
        (6, 500.0, 1.0),
        (5, 420.0, 1.1),
        (5, 392.0, 0.96),
        (5, 450.0, 0.9),
        (4, 380.0, 1.0),
        (4, 430.0, 0.85),
        (4, 520.0, 0.8),
    ] {
        let design = Design {
            spheres,
            ballast_kg,
            plate_area_m2,
        };
        let a = physics::assess(&lander::physics::Model::new(&m), &design, depth_m);
        if !a.feasible() {
            continue;
        }
        let s = a.steady;
        out.push(ParetoPoint {
            design,
            terminal_velocity_m_s: s.terminal_velocity_m_s.expect("sinks"),
            descent_time_h: s.descent_time_h.expect("sinks"),
            subsidence_mm: s.subsidence_mm.expect("sinks"),
        });
    }
    assert!(out.len() >= 5, "fixture keeps most designs: {}", out.len());
    out
}

/// The planner with no Pareto set (as when none can be made for a mission).
fn app_without_set() -> App {
    let mut a = app();
    a.pareto = None;
    a.recompute();
    a
}

/// The planner with a small fixture set instead of the shipped one.
fn app_with_set() -> App {
    let mut a = app();
    a.set_pareto(fixture_set(5133.0), 5133.0);
    a
}

fn key(code: KeyCode) -> io::Result<Event> {
    Ok(Event::Key(KeyEvent::new(code, KeyModifiers::NONE)))
}

fn chars(s: &str) -> Vec<io::Result<Event>> {
    s.chars().map(|c| key(KeyCode::Char(c))).collect()
}

fn ctrl_c() -> io::Result<Event> {
    Ok(Event::Key(KeyEvent::new(
        KeyCode::Char('c'),
        KeyModifiers::CONTROL,
    )))
}

/// Runs the real event loop on a `width`×`height` test terminal with `events`; returns the
/// final screen.
fn drive(app: &mut App, width: u16, height: u16, events: Vec<io::Result<Event>>) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("test terminal");
    tui::run(&mut terminal, app, events).expect("the loop runs");
    terminal.backend().buffer().clone()
}

/// The screen as text, one line per row, trailing blanks kept so the layout is visible.
fn text(buf: &Buffer) -> String {
    let area = buf.area;
    let mut out = String::new();
    for y in 0..area.height {
        let mut line = String::new();
        for x in 0..area.width {
            line.push_str(buf[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

#[test]
fn snapshot_main_80x24() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(screen.contains("READY"), "{screen}");
    insta::assert_snapshot!("main_80x24", screen);
}

#[test]
fn snapshot_main_80x24_without_pareto_set() {
    let mut a = app_without_set();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(screen.contains("no Pareto set yet"), "{screen}");
    insta::assert_snapshot!("main_80x24_no_pareto", screen);
}

#[test]
fn snapshot_main_120x40_both_charts() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 120, 40, chars("c")));
    assert_eq!(a.chart, ChartMode::Velocity);
    let screen2 = text(&drive(&mut a, 120, 40, chars("c")));
    assert_eq!(a.chart, ChartMode::Both);
    assert!(screen.contains("Velocity vs time"), "{screen}");
    assert!(screen2.contains("Velocity vs time") && screen2.contains("Depth vs time"));
    insta::assert_snapshot!("main_120x40_both", screen2);
}

#[test]
fn snapshot_main_120x40() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 120, 40, vec![]));
    insta::assert_snapshot!("main_120x40", screen);
}

#[test]
fn snapshot_help_overlay() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 80, 24, chars("?")));
    assert_eq!(a.mode, Mode::Help);
    // Generated from the binding table: every binding's help text is on the screen (the
    // recovery offer's keys are on the offer itself).
    for b in lander::tui::keys::BINDINGS
        .iter()
        .filter(|b| b.scope != lander::tui::keys::Scope::Recover)
    {
        assert!(screen.contains(b.help), "help lacks {:?}\n{screen}", b.help);
    }
    insta::assert_snapshot!("help_80x24", screen);
    // Any key of the help scope closes it.
    drive(&mut a, 80, 24, vec![key(KeyCode::Esc)]);
    assert_eq!(a.mode, Mode::Normal);
}

#[test]
fn snapshot_too_small() {
    let mut a = app();
    let screen = text(&drive(&mut a, 79, 24, vec![]));
    assert!(
        screen.contains("terminal too small (need 80×24)"),
        "{screen}"
    );
    let screen = text(&drive(&mut a, 60, 20, vec![]));
    insta::assert_snapshot!("too_small_60x20", screen);
}

#[test]
fn snapshot_failing_checks() {
    let mut a = app();
    // Spheres 5 → 7: the lander floats, so it never lands: every check fails.
    let mut keys = chars("j");
    keys.extend(chars("ll"));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.spheres, 7);
    assert_eq!(a.derived.assessment.failures(), 3);
    assert!(screen.contains("3 CHECKS FAIL"), "{screen}");
    assert!(screen.contains("✗ FAIL sinks"), "{screen}");
    assert!(screen.contains("! search"), "spheres flagged: {screen}");
    insta::assert_snapshot!("failing_checks_80x24", screen);
}

#[test]
fn changing_spheres_5_to_4_updates_checks_and_curve() {
    let mut a = app();
    let before = text(&drive(&mut a, 80, 24, vec![]));
    let t5 = a.derived.descent.outcome.landing_time_s().expect("lands");
    let series5 = a.derived.depth_series.clone();
    assert!(before.contains("2.46 ≤ 3.00 h"), "{before}");
    let after = text(&drive(&mut a, 80, 24, chars("jh")));
    assert_eq!(a.mission.design.spheres, 4);
    let t4 = a.derived.descent.outcome.landing_time_s().expect("lands");
    assert!(t4 < t5 - 60.0, "lands sooner: {t4} vs {t5}");
    assert_ne!(series5, a.derived.depth_series, "the curve follows");
    let want = a.derived.assessment.checks[1].value.expect("time");
    assert!(
        after.contains(&format!("{want:.2} ≤ 3.00 h")),
        "the time check follows ({want:.2}):\n{after}"
    );
    assert!(
        after.contains(&format!("lands {:.0} min", t4 / 60.0)),
        "{after}"
    );
    assert!(after.contains("* unsaved"), "{after}");
    assert_ne!(before, after);
}

#[test]
fn typed_value_is_validated_and_not_applied_when_invalid() {
    let mut a = app();
    let mut keys = chars("jj");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("-3"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.ballast_kg, 392.0, "not applied");
    assert!(
        screen.contains("ballast_kg = -3: must be a finite number in [0.1, 100000] kg"),
        "{screen}"
    );
    let mut keys = vec![key(KeyCode::Backspace), key(KeyCode::Backspace)];
    keys.extend(chars("600"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.ballast_kg, 600.0);
    assert!(screen.contains("> Ballast  600.0 kg ! search"), "{screen}");
    assert!(
        a.derived.notes[0].contains("outside the search space 370–580 kg"),
        "allowed but flagged: {:?}",
        a.derived.notes
    );
}

#[test]
fn enter_on_a_pareto_point_loads_it() {
    let mut a = app_with_set();
    let set = a.pareto.clone().expect("set");
    let last = set.points.last().expect("points").design;
    let mut keys = vec![key(KeyCode::Tab), key(KeyCode::End), key(KeyCode::Enter)];
    keys.extend(chars("h"));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design, last);
    assert_eq!(a.pareto_cursor, set.points.len() - 2, "h moves the cursor");
    assert!(screen.contains("◆"), "{screen}");
    let (t, _) = a.derived.current_point.expect("sinks");
    assert!((t - set.points[set.points.len() - 1].descent_time_h).abs() < 1e-12);
    // Enter again loads the neighbour.
    drive(&mut a, 80, 24, vec![key(KeyCode::Enter)]);
    assert_eq!(a.mission.design, set.points[set.points.len() - 2].design);
}

#[test]
fn no_pareto_set_is_said_plainly_and_enter_loads_nothing() {
    let mut a = app_without_set();
    let design = a.mission.design;
    let screen = text(&drive(
        &mut a,
        80,
        24,
        vec![key(KeyCode::Tab), key(KeyCode::Enter)],
    ));
    assert_eq!(a.mission.design, design);
    assert!(screen.contains("no Pareto set yet"), "{screen}");
    assert!(!screen.contains("◆"), "no made-up points:\n{screen}");
}

#[test]
fn the_shipped_set_is_loaded_and_r_recomputes_it_for_a_new_depth() {
    let mut a = app();
    let shipped = a
        .pareto
        .clone()
        .expect("the embedded default has a shipped set");
    assert_eq!(shipped.points.len(), 100);
    assert_eq!(shipped.depth_m, 5133.0);
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(screen.contains("◆"), "cursor on the shipped set:\n{screen}");
    // Depth 5133 → 4133 m (coarse step down ten times): the set is stale until `r`.
    let keys = (0..10).map(|_| key(KeyCode::Char('H'))).collect();
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.site.depth_m, 4133.0);
    assert!(a.derived.pareto_stale);
    assert!(screen.contains("STALE"), "{screen}");
    let screen = text(&drive(&mut a, 80, 24, chars("r")));
    assert!(!a.derived.pareto_stale);
    assert!(!screen.contains("STALE"), "{screen}");
    let set = a.pareto.clone().expect("recomputed");
    assert_eq!(set.depth_m, 4133.0);
    // Every point is feasible at the new depth and its time follows Eq. 11 there.
    for p in &set.points {
        let s = physics::steady(&lander::physics::Model::new(&a.mission), &p.design, 4133.0);
        assert!((s.descent_time_h.expect("sinks") - p.descent_time_h).abs() < 1e-12);
        assert!(p.descent_time_h <= 3.0 && p.subsidence_mm <= 45.0);
    }
    assert!(
        screen.contains("Pareto set for 4133 m: 100 designs"),
        "{screen}"
    );
}

#[test]
fn depth_change_marks_the_set_stale() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 80, 24, chars("l")));
    assert_eq!(a.mission.site.depth_m, 5143.0);
    assert!(a.derived.pareto_stale);
    assert!(
        screen.contains("STALE: for 5133 m · r: new set"),
        "{screen}"
    );
}

const COMMENT: &str = "# The sea-trial configuration (Sec. 6; a row of Table 5).";

#[test]
fn save_writes_the_file_which_reloads_to_the_same_design_and_keeps_comments() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("mission.toml");
    std::fs::write(&path, mission::load::EMBEDDED_DEFAULT).expect("write");
    let args = TuiArgs {
        mission: Some(path.clone()),
        no_color: true,
        marker: MarkerArg::Braille,
        stations: None,
    };
    let mut a = build_app(&args).expect("loads");
    // The log path is relative to the file's folder and missing there: shown, not fatal.
    assert!(a.log_error.is_some());
    let mut keys = chars("jhjL");
    keys.extend(chars("s"));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(screen.contains("saved to"), "{screen}");
    assert!(!a.modified());
    let (m, _) = lander::load::mission(Some(&path)).expect("reloads");
    assert_eq!(m.design, a.mission.design);
    assert_eq!(m.design.spheres, 4);
    assert_eq!(m.design.ballast_kg, 402.0);
    let saved = std::fs::read_to_string(&path).expect("read");
    assert!(saved.contains(COMMENT), "comments kept");
    // Quitting now does not ask.
    drive(&mut a, 80, 24, chars("q"));
    assert!(a.should_quit());
}

#[test]
fn save_refuses_to_overwrite_a_file_changed_on_disk() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("mission.toml");
    std::fs::write(&path, mission::load::EMBEDDED_DEFAULT).expect("write");
    let args = TuiArgs {
        mission: Some(path.clone()),
        no_color: true,
        marker: MarkerArg::Braille,
        stations: None,
    };
    let mut a = build_app(&args).expect("loads");
    let edited = format!(
        "{}\n# edited by someone else\n",
        mission::load::EMBEDDED_DEFAULT
    );
    std::fs::write(&path, &edited).expect("write");
    let screen = text(&drive(&mut a, 80, 24, chars("jhs")));
    assert!(screen.contains("changed on disk"), "{screen}");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), edited);
    assert!(a.modified(), "still unsaved");
}

#[test]
fn save_of_the_embedded_default_asks_for_a_path() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("new.toml");
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("jhs")));
    assert!(matches!(a.mode, Mode::SavePath { .. }), "{screen}");
    assert!(screen.contains("Save mission as"), "{screen}");
    let mut keys = chars(&path.display().to_string());
    keys.push(key(KeyCode::Enter));
    drive(&mut a, 80, 24, keys);
    assert_eq!(a.mode, Mode::Normal);
    let (m, _) = lander::load::mission(Some(&path)).expect("reloads");
    assert_eq!(m.design.spheres, 4);
    assert!(
        std::fs::read_to_string(&path)
            .expect("read")
            .contains(COMMENT)
    );
    // Saving again goes to that file without asking.
    drive(&mut a, 80, 24, chars("ls"));
    assert_eq!(a.mode, Mode::Normal);
    let (m, _) = lander::load::mission(Some(&path)).expect("reloads");
    assert_eq!(m.design.spheres, 5);
}

#[test]
fn save_as_asks_before_overwriting_another_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let other = dir.path().join("other.toml");
    std::fs::write(&other, "precious").expect("write");
    let mut a = app();
    let mut keys = chars("S");
    keys.extend(chars(&other.display().to_string()));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(screen.contains("exists"), "{screen}");
    assert_eq!(std::fs::read_to_string(&other).expect("read"), "precious");
    drive(&mut a, 80, 24, vec![key(KeyCode::Enter)]);
    assert!(
        lander::load::mission(Some(&other)).is_ok(),
        "overwritten on the second Enter"
    );
}

#[test]
fn quitting_with_unsaved_changes_asks() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("jhq")));
    assert!(!a.should_quit());
    assert_eq!(a.mode, Mode::ConfirmQuit);
    assert!(screen.contains("Unsaved changes"), "{screen}");
    assert!(screen.contains("y quit, discard"), "{screen}");
    drive(&mut a, 80, 24, chars("n"));
    assert_eq!(a.mode, Mode::Normal);
    assert!(!a.should_quit());
    drive(&mut a, 80, 24, chars("qy"));
    assert!(a.should_quit());
}

#[test]
fn ctrl_c_quits_and_asks_once_when_unsaved() {
    let mut a = app();
    drive(&mut a, 80, 24, vec![ctrl_c()]);
    assert!(a.should_quit(), "nothing unsaved: quits at once");
    let mut a = app();
    let mut keys = chars("jh");
    keys.push(key(KeyCode::Enter)); // typing a value: Ctrl+C still works
    keys.push(ctrl_c());
    drive(&mut a, 80, 24, keys);
    assert_eq!(a.mode, Mode::ConfirmQuit);
    drive(&mut a, 80, 24, vec![ctrl_c()]);
    assert!(a.should_quit());
}

#[test]
fn no_panic_at_any_small_size() {
    let states: [fn() -> Vec<io::Result<Event>>; 10] = [
        || chars("vv"),
        || chars("e"),
        Vec::new,
        || chars("?"),
        || vec![key(KeyCode::Enter)],
        || chars("jhq"),
        || chars("cc"),
        || chars("v"),
        || chars("vt"),
        || chars("mv"),
    ];
    let mut sizes: Vec<(u16, u16)> = (1..=30)
        .flat_map(|w| (1..=10).map(move |h| (w, h)))
        .collect();
    sizes.extend([
        (79, 24),
        (80, 23),
        (80, 24),
        (81, 25),
        (100, 30),
        (200, 60),
        (300, 100),
    ]);
    for (w, h) in sizes {
        for keys in states {
            let mut a = app_with_set();
            let buf = drive(&mut a, w, h, keys());
            assert_eq!(buf.area.width, w);
        }
    }
}

#[test]
fn resize_redraws_at_the_new_size() {
    let mut a = app();
    let mut terminal = Terminal::new(TestBackend::new(60, 20)).expect("terminal");
    tui::run(&mut terminal, &mut a, vec![]).expect("runs");
    assert!(text(terminal.backend().buffer()).contains("too small"));
    terminal.backend_mut().resize(80, 24);
    tui::run(&mut terminal, &mut a, vec![Ok(Event::Resize(80, 24))]).expect("runs");
    let screen = text(terminal.backend().buffer());
    assert!(screen.contains("READY"), "{screen}");
}

#[test]
fn no_color_means_no_colour_and_the_selection_has_a_marker() {
    let mut a = app_with_set();
    let buf = drive(&mut a, 120, 40, vec![]);
    for cell in buf.content() {
        assert_eq!(cell.fg, Color::Reset, "{cell:?}");
        assert_eq!(cell.bg, Color::Reset, "{cell:?}");
    }
    assert!(text(&buf).contains("> Depth"));
    let args = TuiArgs::default();
    let mut a = build_app(&args).expect("loads");
    a.options.color = true;
    let buf = drive(&mut a, 120, 40, vec![]);
    let mut coloured = 0;
    for cell in buf.content() {
        for c in [cell.fg, cell.bg] {
            assert!(!matches!(c, Color::Rgb(..) | Color::Indexed(_)), "{c:?}");
            coloured += usize::from(c != Color::Reset);
        }
    }
    assert!(coloured > 0, "the default theme has colours");
}

#[test]
fn marker_option_changes_the_curve_glyphs() {
    let braille = |s: &str| s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c));
    let mut a = app();
    assert!(braille(&text(&drive(&mut a, 80, 24, vec![]))));
    let args = TuiArgs {
        no_color: true,
        marker: MarkerArg::Block,
        ..TuiArgs::default()
    };
    let mut a = build_app(&args).expect("loads");
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(!braille(&screen), "{screen}");
    assert!(screen.contains('█'), "{screen}");
}

#[test]
fn hint_bar_and_log_overlay_are_shown() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    let last = screen.lines().last().unwrap_or("");
    assert!(last.contains("? help") && last.contains("q quit"), "{last}");
    // The paper's model misses its own log's landing by 54 %: the status line says so and
    // names the logged dive, the chart title keeps the RMS (the design on screen is the log's).
    assert!(
        screen.contains(
            " ! 392 kg dive sea-trial-2021.csv: model 148, log 96 min; calibrated 99 (m)"
        ),
        "{screen}"
    );
    assert!(screen.contains("RMS 826 m"), "{screen}");
    assert!(!screen.contains("RMS 826 m on"), "{screen}");
    assert!(screen.contains("• dive log "), "{screen}");
    // Beside the verdict, the model calibrated to the log for the design on screen.
    assert!(screen.contains("≈ calibrated: passes too"), "{screen}");
    assert!(
        screen.contains("1.65 h · 29.1 mm (drag ×0.4507)"),
        "{screen}"
    );
}

#[test]
fn another_design_says_whose_dive_the_log_and_its_rms_are() {
    let mut a = app();
    a.mission.design.ballast_kg = 450.0;
    a.recompute();
    assert!(!a.derived.on_log_dive);
    assert_eq!(a.derived.logged.0.ballast_kg, 392.0);
    let screen = text(&drive(&mut a, 120, 40, vec![]));
    assert!(
        screen.contains("RMS 826 m on the 392.0 kg dive"),
        "{screen}"
    );
    assert!(screen.contains("• log 392 kg"), "{screen}");
    // The calibrated column follows the design on screen; the fit is not redone per keystroke.
    let beside = a.derived.calibrated.as_ref().expect("calibrated beside");
    assert_eq!(beside.assessment.design.ballast_kg, 450.0);
    let fitted = a.derived.log_miss.clone();
    a.mission.design.ballast_kg = 451.0;
    a.recompute();
    assert_eq!(a.derived.log_miss, fitted);
    // Back on the log's design the plain title returns.
    a.mission.design.ballast_kg = 392.0;
    a.recompute();
    assert!(a.derived.on_log_dive);
}

#[test]
fn the_calibrated_verdict_shows_when_it_would_differ() {
    // Through sea water the paper's model fails the descent time; calibrated to the log it
    // passes: the planner says the verdict would differ.
    let mut a = seawater_app();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(!a.derived.assessment.feasible());
    assert!(
        screen.contains("≈ calibrated: passes (differs)"),
        "{screen}"
    );
}

/// The title's model word and the simulated landing, min, on the screen.
fn title_and_landing(a: &App, screen: &str) -> (String, f64) {
    let title = screen.lines().next().unwrap_or("").to_string();
    let t = a.derived.descent.outcome.landing_time_s().expect("lands") / 60.0;
    (title, t)
}

#[test]
fn m_switches_to_the_calibrated_model_and_back() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    let (title, t_paper) = title_and_landing(&a, &screen);
    assert!(title.ends_with("model: paper"), "{title}");
    let t_check_paper = a.derived.assessment.checks[1].value.expect("time");
    let rms_paper = a.derived.log_rms_m[0];
    assert!((rms_paper - 826.4).abs() < 1.0, "paper RMS {rms_paper}");
    let compare = lander::calibrate::log_rms_m(&a.mission, &a.mission.design, 5133.0, &a.logs[0]);
    assert!(
        (rms_paper - compare).abs() < 0.1,
        "`lander compare`'s {compare}"
    );

    let screen = text(&drive(&mut a, 80, 24, chars("m")));
    let (title, t_cal) = title_and_landing(&a, &screen);
    assert!(title.ends_with("model: calibrated (drag ×0.45)"), "{title}");
    // Calibrated on the sea-trial log: the lander lands near the logged ~100 min.
    assert!(
        (95.0..110.0).contains(&t_cal),
        "calibrated landing {t_cal} min"
    );
    assert!(t_cal < t_paper - 30.0);
    assert!(
        screen.contains(&format!("lands {t_cal:.0} min")),
        "the chart title follows:\n{screen}"
    );
    let t_check_cal = a.derived.assessment.checks[1].value.expect("time");
    assert!(t_check_cal < t_check_paper);
    assert!(
        screen.contains(&format!("{t_check_cal:.2} ≤ 3.00 h")),
        "the time check follows ({t_check_cal:.2}):\n{screen}"
    );
    let rms_cal = a.derived.log_rms_m[0];
    assert!(rms_cal * 5.0 < rms_paper, "RMS {rms_cal} vs {rms_paper}");
    assert!(
        screen.contains(&format!("log RMS {rms_cal:.0} m (paper: 826 m)")),
        "both predictions are told:\n{screen}"
    );
    assert!(
        a.derived.pareto_stale,
        "the set was made with the paper's model"
    );
    assert!(screen.contains("STALE: other model"), "{screen}");
    let map = text(&drive(&mut a, 80, 24, chars("v")));
    assert!(map.contains("○ stale set"), "the map says so too:\n{map}");
    drive(&mut a, 80, 24, chars("vv"));
    assert!(!a.modified(), "switching the model is not an edit");
    insta::assert_snapshot!("calibrated_model_80x24", screen);

    // `r` makes a set with the calibrated model.
    drive(&mut a, 80, 24, chars("r"));
    assert!(!a.derived.pareto_stale);
    let set = a.pareto.clone().expect("a set for the calibrated model");
    for p in set.points.iter().take(5) {
        let s = physics::steady(
            &lander::physics::Model::new(&a.model_mission),
            &p.design,
            5133.0,
        );
        assert!((s.descent_time_h.expect("sinks") - p.descent_time_h).abs() < 1e-12);
    }
    // The calibrated model follows design edits too; m again gives the paper's back.
    drive(&mut a, 80, 24, chars("jh"));
    let t4_cal = a.derived.descent.outcome.landing_time_s().expect("lands");
    let screen = text(&drive(&mut a, 80, 24, chars("m")));
    let (title, _) = title_and_landing(&a, &screen);
    assert!(title.ends_with("model: paper"), "{title}");
    let t4_paper = a.derived.descent.outcome.landing_time_s().expect("lands");
    assert!(t4_cal < t4_paper);
    assert!(
        (a.derived.log_rms_m[0] - rms_paper).abs() < 1e-9,
        "as flown"
    );
}

#[test]
fn a_calibrated_mission_switches_to_the_papers_coefficients() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions/western-pacific-2021-calibrated.toml");
    let args = TuiArgs {
        mission: Some(path),
        no_color: true,
        ..TuiArgs::default()
    };
    let mut a = build_app(&args).expect("the calibrated mission loads");
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    let (title, t_cal) = title_and_landing(&a, &screen);
    assert!(title.ends_with("model: calibrated (drag ×0.45)"), "{title}");
    let screen = text(&drive(&mut a, 80, 24, chars("m")));
    let (title, t_paper) = title_and_landing(&a, &screen);
    assert!(title.ends_with("model: paper"), "{title}");
    assert!(t_paper > t_cal + 30.0, "{t_paper} vs {t_cal}");
    assert_eq!(a.model_mission.drag.scale, 1.0);
}

#[test]
fn m_without_a_dive_log_says_why_and_keeps_the_model() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("mission.toml");
    std::fs::write(&path, mission::load::EMBEDDED_DEFAULT).expect("write");
    let args = TuiArgs {
        mission: Some(path),
        no_color: true,
        ..TuiArgs::default()
    };
    let mut a = build_app(&args).expect("loads");
    let screen = text(&drive(&mut a, 80, 24, chars("m")));
    assert!(
        screen.contains("model not switched: no dive log to calibrate on"),
        "{screen}"
    );
    assert!(
        screen
            .lines()
            .next()
            .unwrap_or("")
            .ends_with("model: paper")
    );
}

/// Row and column (in characters) of the first `symbol` on the screen.
fn find(screen: &str, symbol: char) -> Option<(usize, usize)> {
    screen
        .lines()
        .enumerate()
        .find_map(|(r, l)| l.chars().position(|c| c == symbol).map(|c| (r, c)))
}

#[test]
fn snapshot_design_map_80x24() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("v")));
    assert_eq!(a.view, BodyView::Map);
    assert!(
        screen.contains("Map: descent time h · 5 spheres"),
        "{screen}"
    );
    for legend in [
        "░ ",
        "▒ ",
        "▓ ",
        "█ ",
        "✗ fails a check",
        "◆ this design",
        "○ Pareto",
    ] {
        assert!(screen.contains(legend), "{legend:?} missing:\n{screen}");
    }
    assert!(
        screen.contains("370 kg") && screen.contains("580 kg"),
        "{screen}"
    );
    // The checks stay in view beside the map.
    assert!(screen.contains("READY"), "{screen}");
    insta::assert_snapshot!("design_map_80x24", screen);

    let screen = text(&drive(&mut a, 80, 24, chars("t")));
    assert!(screen.contains("Map: subsidence mm"), "{screen}");
    insta::assert_snapshot!("design_map_subsidence_80x24", screen);
    let screen = text(&drive(&mut a, 80, 24, chars("v")));
    assert!(
        screen.contains("Whole dive"),
        "v goes on to the dive: {screen}"
    );
    let screen = text(&drive(&mut a, 80, 24, chars("v")));
    assert!(screen.contains("Depth vs time"), "and back: {screen}");
}

#[test]
fn the_map_is_a_sweep_of_the_search_space_at_the_panel_resolution() {
    let mut a = app();
    drive(&mut a, 120, 40, chars("v"));
    let map = a.derived.map.clone().expect("shown").expect("made");
    let (nx, ny) = lander::tui::view::map::grid_dims(120, 40);
    assert_eq!(
        (map.sweep.x.values.len(), map.sweep.y.values.len()),
        (nx, ny)
    );
    assert_eq!(map.sweep.x.values[0], 370.0);
    assert_eq!(map.sweep.x.values[nx - 1], 580.0);
    assert_eq!(map.sweep.y.values[ny - 1], 1.2);
    // Every cell is the steady model of its design (paper Eq. 11, 12, checks 14-16).
    let m = &a.model_mission;
    for (iy, &plate) in map.sweep.y.values.iter().enumerate().step_by(7) {
        for (ix, &ballast) in map.sweep.x.values.iter().enumerate().step_by(11) {
            let d = Design {
                spheres: 5,
                ballast_kg: ballast,
                plate_area_m2: plate,
            };
            let want = physics::assess(&lander::physics::Model::new(m), &d, 5133.0);
            let cell = map.sweep.cell(ix, iy);
            assert_eq!(cell.descent_time_h, want.steady.descent_time_h);
            assert_eq!(cell.failed.none(), want.feasible(), "{d:?}");
        }
    }
    // Some designs fail (light ballast with a large plate is too slow), most pass.
    let failing = map.sweep.cells.iter().filter(|c| !c.failed.none()).count();
    assert!(
        failing > 0 && failing < map.sweep.cells.len() / 2,
        "{failing}"
    );
    // The shipped set's 5-sphere designs are drawn on it.
    let fives = a
        .pareto
        .as_ref()
        .expect("set")
        .points
        .iter()
        .filter(|p| p.design.spheres == 5)
        .count();
    assert!(fives > 0 && !map.pareto_cells.is_empty());
    // A smaller terminal gets a coarser map, recomputed on resize.
    drive(&mut a, 80, 24, vec![Ok(Event::Resize(80, 24))]);
    let small = a.derived.map.clone().expect("shown").expect("made");
    assert_eq!(
        small.sweep.x.values.len(),
        lander::tui::view::map::grid_dims(80, 24).0
    );
}

#[test]
fn the_map_mark_moves_with_ballast_and_the_map_follows_spheres() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("vjj")));
    assert_eq!(a.field, lander::tui::app::Field::Ballast);
    let mark = a.derived.map.clone().expect("shown").expect("made").mark;
    let (row, col) = find(&screen, '◆').expect("the current design is on the map");
    // Ballast 392 → 492 kg (coarse step up ten times): the mark moves right, same row.
    let keys = (0..10).map(|_| key(KeyCode::Char('L'))).collect();
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.ballast_kg, 492.0);
    let moved = a.derived.map.clone().expect("shown").expect("made").mark;
    let (row2, col2) = find(&screen, '◆').expect("still on the map");
    assert_eq!(row2, row);
    assert!(col2 > col + 10, "{col} → {col2}");
    assert!(moved.expect("on").0 > mark.expect("on").0);
    // Ballast beyond the search space: the mark leaves the map and the legend says so.
    let keys = (0..10).map(|_| key(KeyCode::Char('L'))).collect();
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(screen.contains("◆ design off map"), "{screen}");
    // Four spheres: the title and the sweep follow.
    let before = a.derived.map.clone();
    let screen = text(&drive(&mut a, 80, 24, chars("kh")));
    assert_eq!(a.mission.design.spheres, 4);
    assert!(screen.contains("· 4 spheres"), "{screen}");
    assert_ne!(before, a.derived.map);
}

#[test]
fn tab_in_the_map_view_keeps_the_design_pane() {
    let mut a = app();
    let screen = text(&drive(
        &mut a,
        80,
        24,
        vec![
            key(KeyCode::Tab),
            Ok(Event::Key(KeyEvent::new(
                KeyCode::Char('v'),
                KeyModifiers::NONE,
            ))),
            key(KeyCode::Tab),
        ],
    ));
    assert_eq!(a.focus, lander::tui::app::Pane::Design);
    assert!(screen.contains("v shows it again"), "{screen}");
}

/// The planner on the shipped sea-water mission (TEOS-10 water, a current, uncertainties and a
/// planned bottom time), without colour.
fn seawater_app() -> App {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions/western-pacific-2021-seawater.toml");
    let args = TuiArgs {
        mission: Some(path),
        no_color: true,
        ..TuiArgs::default()
    };
    build_app(&args).expect("the sea-water mission loads")
}

#[test]
fn snapshot_whole_dive_with_every_table_80x24() {
    // Three rows more than 80×24: the calibrated model's two lines beside the verdict take
    // the rows of the whole dive there (the dive view, `v`, shows it at 80×24).
    let mut a = seawater_app();
    let screen = text(&drive(&mut a, 80, 27, vec![]));
    let mc = a
        .derived
        .monte_carlo
        .clone()
        .expect("declared")
        .expect("runs");
    assert_eq!(mc.samples, lander::tui::app::KEYSTROKE_SAMPLES);
    // The failure probabilities beside the checks, the whole dive under them.
    let p = mc.failure_probability;
    assert!(
        screen.contains(&format!(
            "descent time P(fail) {:>5.1}%",
            p.descent_time * 100.0
        )),
        "{screen}"
    );
    assert!(screen.contains("rises        P(fail)"), "{screen}");
    let plan = &a.derived.plan;
    let up = plan.ascent.time_h.expect("rises");
    assert!(screen.contains(&format!("{up:.2} h up")), "{screen}");
    let landing_h = a.derived.descent.outcome.landing_time_s().expect("lands") / 3600.0;
    let surfaces = plan.surfacing_time_h(Some(landing_h)).expect("planned");
    assert!(
        (surfaces - (landing_h + 2.0 + up)).abs() < 1e-9,
        "landing + the mission's 2 h on the seabed + the ascent"
    );
    assert!(
        screen.contains(&format!("surfaces {surfaces:.2} h after the drop")),
        "{screen}"
    );
    let drift = plan.drift.expect("a current profile");
    assert!(
        screen.contains(&format!("lands {:.0} m toward", drift.landing.distance_m())),
        "{screen}"
    );
    // The band around the descent curve.
    assert!(
        !a.derived.band.0.is_empty() && screen.contains("p5–p95"),
        "{screen}"
    );
    for (lo, hi) in a.derived.band.0.iter().zip(&a.derived.band.1) {
        assert!(lo.0 <= hi.0 && lo.1 == hi.1, "{lo:?} {hi:?}");
    }
    // The RMS is of the curve drawn: through the sea-water column the model is slower still.
    assert!(a.derived.log_rms_m[0] > 900.0, "{}", a.derived.log_rms_m[0]);
    insta::assert_snapshot!("seawater_main_80x27", screen);

    let screen = text(&drive(&mut a, 80, 24, chars("vv")));
    assert_eq!(a.view, BodyView::Dive);
    for want in [
        "Whole dive",
        "bottom   2.00 h on the seabed (planned)",
        "Monte Carlo, 500 samples: p5 / p50 / p95",
        "D drop L land S surface",
    ] {
        assert!(screen.contains(want), "{want:?} missing:\n{screen}");
    }
    // The plan view under the figures: the drop, landing and surfacing points.
    let plan_rows: Vec<String> = screen
        .lines()
        .skip(12)
        .map(|l| l.chars().skip(37).collect::<String>())
        .filter(|l| !l.contains("D drop"))
        .collect();
    for point in ['D', 'L', 'S'] {
        assert!(
            plan_rows.iter().any(|l| l.contains(point)),
            "{point} missing from the plan view:\n{screen}"
        );
    }
    insta::assert_snapshot!("whole_dive_seawater_80x24", screen);
}

#[test]
fn snapshot_whole_dive_without_the_optional_tables() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("vv")));
    assert!(a.derived.monte_carlo.is_none() && a.derived.plan.drift.is_none());
    for want in [
        "surfaces none: no bottom time planned",
        "drift    none: no [current] profile",
        "uncert.  none: no [uncertainty] table",
        // The checks pane gives its last rows to the calibrated model beside the verdict (the
        // whole dive is in the view beside it).
        "≈ calibrated: passes too",
    ] {
        assert!(screen.contains(want), "{want:?} missing:\n{screen}");
    }
    assert!(
        !screen.contains("P(fail)"),
        "no made-up probabilities:\n{screen}"
    );
    insta::assert_snapshot!("whole_dive_embedded_80x24", screen);
}

/// Keys that clear a prompt's `n` characters.
fn backspaces(n: usize) -> Vec<io::Result<Event>> {
    (0..n).map(|_| key(KeyCode::Backspace)).collect()
}

#[test]
fn e_writes_the_pre_dive_sheet_of_the_design_shown() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("sheet.html");
    let mut a = app();
    // Spheres 5 → 4, ballast 392 → 402 kg, then the calibrated model.
    let screen = text(&drive(&mut a, 80, 24, chars("jhjLme")));
    let default = a.default_sheet_path().display().to_string();
    assert_eq!(default, "pre-dive-western-pacific-2021.html");
    assert!(screen.contains("Write the pre-dive sheet"), "{screen}");
    assert!(screen.contains(&format!("Path {default}_")), "{screen}");
    let mut keys = backspaces(default.len());
    keys.extend(chars(&path.display().to_string()));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mode, Mode::Normal, "{screen}");
    assert!(screen.contains("wrote the pre-dive sheet to"), "{screen}");
    let page = std::fs::read_to_string(&path).expect("written");
    assert!(page.starts_with("<!DOCTYPE html>"), "{}", &page[..40]);
    assert!(page.contains("Ballast (weight stack)") && page.contains("402.0 kg"));
    assert!(page.contains("planned 4)"), "spheres on the checklist");
    // The figures of the calibrated model for this design.
    let t = a.derived.descent.outcome.landing_time_s().expect("lands") / 3600.0;
    let steady = a.derived.assessment.steady.descent_time_h.expect("sinks");
    assert!(
        page.contains(&format!("{steady:.2} h")),
        "steady time {steady:.2}"
    );
    let paper = physics::steady(
        &lander::physics::Model::new(&a.mission),
        &a.mission.design,
        5133.0,
    )
    .descent_time_h
    .expect("sinks");
    assert!(
        steady < paper - 0.3,
        "the calibrated model's, not the paper's"
    );
    assert!((t - steady).abs() < 0.05);
    // Asked before overwriting; a missing folder is refused and nothing is written.
    let mut keys = chars("e");
    keys.extend(backspaces(default.len()));
    keys.extend(chars(&path.display().to_string()));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(screen.contains("exists: Enter again"), "{screen}");
    let mut keys = backspaces(path.display().to_string().len());
    let missing = dir.path().join("no-such-folder/sheet.html");
    keys.extend(chars(&missing.display().to_string()));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(screen.contains("does not exist"), "{screen}");
    assert!(!missing.exists());
    drive(&mut a, 80, 24, vec![key(KeyCode::Esc)]);
    assert_eq!(a.mode, Mode::Normal);
}

#[test]
fn e_is_the_sheet_and_enter_still_types_a_value() {
    let mut a = app();
    drive(&mut a, 80, 24, chars("e"));
    assert!(matches!(a.mode, Mode::SheetPath { .. }), "{:?}", a.mode);
    drive(&mut a, 80, 24, vec![key(KeyCode::Esc), key(KeyCode::Enter)]);
    assert!(matches!(a.mode, Mode::EditValue { .. }), "{:?}", a.mode);
    // Beside a mission file, the sheet goes into its folder.
    let b = seawater_app();
    let want = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions/pre-dive-western-pacific-2021-sea-water.html");
    assert_eq!(b.default_sheet_path(), want);
}

#[test]
fn readme_lists_every_binding() {
    // The manual's key chapter (the README links to it).
    let readme = include_str!("../docs/src/keys.md");
    for b in lander::tui::keys::BINDINGS {
        assert!(
            readme.contains(b.label) && readme.contains(b.help),
            "README lacks `{}` / {:?}",
            b.label,
            b.help
        );
    }
}

#[test]
fn readme_capture_is_the_current_80x24_screen() {
    // The manual's planner chapter (the README shows the same screen as a picture).
    let readme = include_str!("../docs/src/planner.md");
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, vec![]));
    assert!(
        readme.contains(&screen),
        "README's 80×24 capture is out of date; the screen is now:\n{screen}"
    );
}

mod cli {
    use assert_cmd::Command;
    use predicates::prelude::*;

    fn lander() -> Command {
        Command::cargo_bin("lander").expect("binary")
    }

    #[test]
    fn bare_lander_without_a_terminal_prints_the_assessment_and_a_hint() {
        let simulate = lander().arg("simulate").output().expect("runs");
        let out = lander().output().expect("runs");
        assert!(out.status.success());
        assert_eq!(out.stdout, simulate.stdout, "what `lander simulate` prints");
        let stderr = String::from_utf8_lossy(&out.stderr);
        // The hint, and the warning that the paper's model misses its dive log (as `simulate`).
        assert_eq!(stderr.lines().count(), 2, "{stderr}");
        assert!(
            stderr.starts_with("lander: warning: the model misses its dive log"),
            "{stderr}"
        );
        assert!(
            stderr
                .lines()
                .last()
                .is_some_and(|l| l.starts_with("lander: hint: run `lander` in a terminal")),
            "{stderr}"
        );
    }

    #[test]
    fn tui_without_a_terminal_is_bad_input() {
        lander()
            .arg("tui")
            .assert()
            .code(2)
            .stderr(predicate::str::contains("not a terminal"));
    }

    #[test]
    fn tui_reports_a_bad_mission_or_marker() {
        lander()
            .args(["tui", "no-such-mission.toml"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(
                "no-such-mission.toml: no such file",
            ));
        lander()
            .args(["tui", "--marker", "sparkle"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("braille"));
    }
}

#[test]
fn help_columns_never_run_together() {
    let mut a = app_with_set();
    let buf = drive(&mut a, 80, 24, chars("?"));
    // Inner rows of the overlay (row 0 is its top border, row 21 the bottom one): a
    // two-column gutter at x = 39, 40 between the halves.
    for y in 1..21 {
        for x in [39u16, 40] {
            assert_eq!(
                buf[(x, y)].symbol(),
                " ",
                "row {y} has text in the gutter:\n{}",
                text(&buf)
            );
        }
    }
}

fn alt(c: char) -> io::Result<Event> {
    Ok(Event::Key(KeyEvent::new(
        KeyCode::Char(c),
        KeyModifiers::ALT,
    )))
}

#[test]
fn while_too_small_only_q_and_ctrl_c_act_and_a_prompt_keeps_its_text() {
    let mut a = app();
    let depth = a.mission.site.depth_m;
    drive(&mut a, 60, 20, chars("lvjce?"));
    assert_eq!(a.mission.site.depth_m, depth, "depth not moved");
    assert_eq!(a.view, BodyView::Charts, "view not changed");
    assert_eq!(a.chart, ChartMode::Depth);
    assert_eq!(a.mode, Mode::Normal);
    assert!(!a.modified(), "not marked unsaved");

    // A typing box open when the terminal shrinks keeps its text.
    let mut keys = vec![key(KeyCode::Enter)];
    keys.extend(chars("45"));
    drive(&mut a, 80, 24, keys);
    drive(&mut a, 60, 20, chars("12"));
    drive(
        &mut a,
        60,
        20,
        vec![key(KeyCode::Backspace), key(KeyCode::Enter)],
    );
    match &a.mode {
        Mode::EditValue { input, .. } => assert_eq!(input, "45"),
        m => panic!("still typing, got {m:?}"),
    }
    assert_eq!(a.mission.site.depth_m, depth);

    // q quits when nothing is unsaved.
    let mut b = app();
    drive(&mut b, 60, 20, chars("q"));
    assert!(b.should_quit());
    // With unsaved changes the first q asks on the small screen, the second quits.
    let mut c = app();
    drive(&mut c, 80, 24, chars("l"));
    let screen = text(&drive(&mut c, 60, 20, chars("q")));
    assert!(!c.should_quit());
    assert!(screen.contains("q again"), "{screen}");
    drive(&mut c, 60, 20, vec![ctrl_c()]);
    assert!(c.should_quit());
}

#[test]
fn esc_and_the_next_key_in_one_read_are_esc_then_the_key() {
    let mut a = app();
    // Typing a value, Esc then j arrive together as Alt+j: the prompt is left, j moves on.
    drive(
        &mut a,
        80,
        24,
        vec![key(KeyCode::Enter), key(KeyCode::Char('7')), alt('j')],
    );
    assert_eq!(a.mode, Mode::Normal, "Esc left the prompt");
    assert_eq!(
        a.field,
        lander::tui::app::Field::Spheres,
        "then j moved down"
    );
    assert_eq!(a.mission.site.depth_m, 5133.0, "nothing typed was applied");
    // A bound Alt key keeps its meaning (Alt+→ is the fine step).
    let mut b = app();
    drive(
        &mut b,
        80,
        24,
        vec![Ok(Event::Key(KeyEvent::new(
            KeyCode::Right,
            KeyModifiers::ALT,
        )))],
    );
    assert_eq!(b.mission.site.depth_m, 5134.0);
}

#[test]
fn an_empty_enter_says_nothing_changed() {
    let mut a = app();
    let screen = text(&drive(
        &mut a,
        80,
        24,
        vec![key(KeyCode::Enter), key(KeyCode::Enter)],
    ));
    assert_eq!(a.mode, Mode::Normal);
    assert!(
        screen.contains("nothing typed: depth unchanged at 5133 m"),
        "{screen}"
    );
}

#[test]
fn a_refused_huge_number_is_echoed_short() {
    let mut a = app();
    let mut keys = vec![key(KeyCode::Enter)];
    keys.extend(chars("1e90"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    let Mode::EditValue { error: Some(e), .. } = &a.mode else {
        panic!("refused: {:?}", a.mode)
    };
    assert!(e.contains("= 1e90:"), "{e}");
    assert!(!e.contains("0000000000"), "{e}");
    assert!(screen.contains("1e90"), "{screen}");
    // Typed garbage is echoed short too.
    let mut b = app();
    let mut keys = vec![key(KeyCode::Enter)];
    keys.extend(chars(&"x".repeat(200)));
    keys.push(key(KeyCode::Enter));
    drive(&mut b, 80, 24, keys);
    let Mode::EditValue { error: Some(e), .. } = &b.mode else {
        panic!("refused: {:?}", b.mode)
    };
    assert!(e.chars().count() < 60, "{e}");
}

#[test]
fn a_pareto_point_is_loaded_and_saved_at_the_operators_resolution() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("m.toml");
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/missions/western-pacific-2021.toml"
        ),
        &path,
    )
    .expect("copy");
    let mut a = build_app(&TuiArgs {
        mission: Some(path.clone()),
        no_color: true,
        ..TuiArgs::default()
    })
    .expect("loads");
    let design = Design {
        spheres: 5,
        ballast_kg: 413.123_456_789,
        plate_area_m2: 0.891_667_601_456_611_5,
    };
    let st = physics::steady(&lander::physics::Model::new(&a.mission), &design, 5133.0);
    a.set_pareto(
        vec![ParetoPoint {
            design,
            terminal_velocity_m_s: st.terminal_velocity_m_s.expect("sinks"),
            descent_time_h: st.descent_time_h.expect("sinks"),
            subsidence_mm: st.subsidence_mm.expect("sinks"),
        }],
        5133.0,
    );
    let screen = text(&drive(
        &mut a,
        80,
        24,
        vec![key(KeyCode::Tab), key(KeyCode::Enter)],
    ));
    assert_eq!(a.mission.design.ballast_kg, 413.1);
    assert_eq!(a.mission.design.plate_area_m2, 0.892);
    assert!(screen.contains("0.892 m²"), "{screen}");
    assert!(!screen.contains("0.89166"), "{screen}");
    drive(&mut a, 80, 24, chars("s"));
    let saved = std::fs::read_to_string(&path).expect("saved");
    assert!(saved.contains("plate_area_m2 = 0.892"), "{saved}");
    assert!(saved.contains("ballast_kg = 413.1"), "{saved}");
}

#[test]
fn display_options_work_before_any_subcommand() {
    use clap::Parser;
    use lander::cli::Cli;
    let cli = Cli::try_parse_from(["lander", "--marker", "dot", "--no-color"]).expect("parses");
    assert!(cli.command.is_none());
    let args = cli.display.apply(TuiArgs::default());
    assert_eq!(args.marker, MarkerArg::Dot);
    assert!(args.no_color);
    // Before `tui` too; an option after `tui` wins.
    let cli = Cli::try_parse_from(["lander", "--marker", "block", "tui", "--marker", "dot"])
        .expect("parses");
    let Some(lander::cli::Command::Tui(tui_args)) = cli.command else {
        panic!("tui")
    };
    assert_eq!(cli.display.apply(tui_args).marker, MarkerArg::Dot);
    assert!(Cli::try_parse_from(["lander", "--marker", "nope"]).is_err());
}

#[test]
fn the_header_names_the_file_s_writes_and_no_color_marks_one_pane() {
    let mut a = app_with_set();
    let screen = text(&drive(&mut a, 80, 24, chars("l")));
    let title = screen.lines().next().expect("title");
    assert!(title.contains("<embedded default>"), "{title}");
    assert!(title.contains("unsaved"), "{title}");
    // Without colour exactly one `>` marks where the keys go.
    let count = |s: &str| s.matches("│> ").count() + s.matches("> ◆").count();
    assert_eq!(count(&screen), 1, "{screen}");
    let screen = text(&drive(&mut a, 80, 24, vec![key(KeyCode::Tab)]));
    assert_eq!(count(&screen), 1, "{screen}");
    assert!(screen.contains("│· Depth"), "{screen}");
}

#[test]
fn saving_a_failing_design_asks_first() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("m.toml");
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/missions/western-pacific-2021.toml"
        ),
        &path,
    )
    .expect("copy");
    let original = std::fs::read_to_string(&path).expect("read");
    let mut a = build_app(&TuiArgs {
        mission: Some(path.clone()),
        no_color: true,
        ..TuiArgs::default()
    })
    .expect("loads");
    // Six spheres at 392 kg: too slow for the time limit.
    let mut keys = chars("jl");
    keys.push(key(KeyCode::Char('s')));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert!(a.derived.assessment.failures() > 0, "the design fails");
    assert_eq!(
        std::fs::read_to_string(&path).expect("read"),
        original,
        "not saved yet"
    );
    assert!(screen.contains("s again saves it anyway"), "{screen}");
    // Another key in between withdraws the question.
    drive(&mut a, 80, 24, chars("js"));
    assert_eq!(std::fs::read_to_string(&path).expect("read"), original);
    drive(&mut a, 80, 24, chars("s"));
    assert!(
        std::fs::read_to_string(&path)
            .expect("read")
            .contains("spheres = 6")
    );
}

/// The right-hand column of rows `rows` (x ≥ 36).
fn right_column(buf: &Buffer, rows: std::ops::Range<u16>) -> String {
    let mut out = String::new();
    for y in rows {
        for x in 36..buf.area.width {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}

#[test]
fn the_pareto_title_fits_and_its_axes_are_never_negative() {
    let mut a = app();
    let buf = drive(&mut a, 80, 24, chars("l"));
    let screen = text(&buf);
    assert!(
        screen.contains("STALE: for 5133 m · r: new set ─┐"),
        "{screen}"
    );
    // A design that barely sinks: a very slow descent far right of the front.
    let mut keys = chars("jj");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("330.02"));
    keys.push(key(KeyCode::Enter));
    let buf = drive(&mut a, 80, 24, keys);
    let t = a.derived.current_point.expect("sinks").0;
    assert!(t > 50.0, "a slow design: {t} h");
    let pareto = right_column(&buf, 13..22);
    let negative = pareto
        .as_bytes()
        .windows(2)
        .any(|w| w[0] == b'-' && w[1].is_ascii_digit());
    assert!(!negative, "a negative axis value:\n{pareto}");
}

#[test]
fn both_charts_at_24_rows_say_they_need_a_taller_terminal_and_titles_fit() {
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("cc")));
    assert_eq!(a.chart, ChartMode::Both);
    assert!(screen.contains("both charts need 18 rows here"), "{screen}");
    assert!(
        !screen.contains("Velocity vs time"),
        "no squeezed chart:\n{screen}"
    );
    // With rows enough both are drawn.
    let screen = text(&drive(&mut a, 80, 40, vec![]));
    assert!(screen.contains("Velocity vs time"), "{screen}");

    // At the time limit the chart title is shortened by design, not cut.
    let mut b = app();
    b.mission.simulation.max_time_h = 1.0;
    b.model_mission.simulation.max_time_h = 1.0;
    b.recompute();
    let screen = text(&drive(&mut b, 80, 24, vec![]));
    let title = screen.lines().nth(1).expect("chart title row");
    assert!(title.contains("m at time limit ─"), "{title}");
}

#[test]
fn the_velocity_curve_stops_at_the_landing() {
    let a = app();
    let d = &a.derived;
    let t_land = d.descent.outcome.landing_time_s().expect("lands") / 60.0;
    let last = d.velocity_series.last().expect("a curve");
    assert_eq!(*last, (t_land, 0.0), "drops to zero at the landing");
    assert!(d.velocity_series.iter().all(|p| p.0 <= t_land));
}

#[test]
fn the_map_legend_fits_and_an_empty_map_says_so() {
    // Off the map (ballast beyond the search space) with a stale set (depth changed).
    let mut a = app();
    let mut keys = chars("ljj");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("600"));
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("v"));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.view, BodyView::Map);
    let legend = screen
        .lines()
        .find(|l| l.contains("stale"))
        .expect("the symbols line");
    assert!(
        legend.contains("off map") && legend.contains("stale") && legend.ends_with('│'),
        "{legend}"
    );
    assert!(!legend.contains("stale s│"), "{legend}");

    // Twenty spheres: nothing on the map sinks, and no bands of 0.00–0.00 h.
    let mut keys = chars("k");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("20"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.spheres, 20);
    assert!(screen.contains("no design here sinks"), "{screen}");
    assert!(!screen.contains("0.00–0.00"), "{screen}");
}

#[test]
fn a_bare_pass_of_sinks_shows_its_digits_and_a_lander_that_never_lands_is_not_ready() {
    let mut a = app();
    let mut keys = chars("jj");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("330.05"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    let net = a.derived.assessment.steady.net_weight_kg;
    assert!(net > 0.0 && net < 0.1, "a bare pass: {net} kg");
    assert!(
        screen.contains(&format!("{net:.4} > 0.0 kg  margin +{net:.4}")),
        "{screen}"
    );
    assert!(a.derived.descent.outcome.landing_time_s().is_none());
    assert!(!screen.contains("READY · all checks pass"), "{screen}");
    assert!(screen.contains("too light"), "{screen}");

    // Every check passes, yet the time limit ends before the seabed: not ready.
    let mut b = app();
    b.mission.simulation.max_time_h = 1.0;
    b.model_mission.simulation.max_time_h = 1.0;
    b.recompute();
    let screen = text(&drive(&mut b, 80, 24, vec![]));
    assert_eq!(b.derived.assessment.failures(), 0);
    assert!(screen.contains("NOT READY · never lands"), "{screen}");
    assert!(screen.contains("too light: at"), "{screen}");
}

/// The checks pane's rows (the left column under the design pane), trimmed and joined by
/// spaces: a wrapped sentence reads whole.
fn checks_pane_words(screen: &str) -> String {
    screen
        .lines()
        .skip(9)
        .map(|l| l.chars().skip(1).take(34).collect::<String>())
        .collect::<Vec<_>>()
        .join(" ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn a_design_whose_checks_pass_but_whose_dives_often_fail_is_at_risk_in_the_planner() {
    // The sea-water mission at 412 kg: 2.99 h of 3, but about half the dives take longer.
    let mut a = seawater_app();
    let mut keys = chars("jj");
    keys.push(key(KeyCode::Enter));
    keys.extend(chars("412"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.design.ballast_kg, 412.0);
    assert_eq!(a.derived.assessment.failures(), 0, "every check passes");
    let v = lander::tui::view::checks::planner_verdict(&a);
    assert_eq!(
        v.kind,
        lander::montecarlo::verdict::Kind::AtRisk,
        "{}",
        v.line
    );
    let p = v.failure_probability.expect("a Monte Carlo");
    assert!(p > 0.05, "{p}");
    let sentence = format!(
        "✗ AT RISK: the descent takes longer than 3 h in {:.1} % of dives (5 % allowed)",
        p * 100.0
    );
    assert!(checks_pane_words(&screen).contains(&sentence), "{screen}");
    assert!(!screen.contains("READY"), "{screen}");
    for l in screen.lines() {
        assert!(l.chars().count() <= 80, "{l}");
    }
}

#[test]
fn a_dive_log_of_another_depth_is_not_drawn() {
    // The planner at a 3050 m station: the mission's log is of its 5133 m dive.
    let mut a = seawater_app();
    let before = text(&drive(&mut a, 80, 24, vec![]));
    assert!(before.contains("• log"), "{before}");
    let mut keys = vec![key(KeyCode::Enter)];
    keys.extend(chars("3050"));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut a, 80, 24, keys));
    assert_eq!(a.mission.site.depth_m, 3050.0);
    assert!(!screen.contains("• log"), "{screen}");
    assert!(!screen.contains('•'), "no log fix drawn:\n{screen}");
    assert!(!screen.contains("RMS"), "{screen}");
    assert!(screen.contains("5133 m log hidden"), "{screen}");
}

#[test]
fn long_lines_are_cut_at_words_and_read_in_full_in_the_log() {
    // Seven spheres: every check fails and flags pile up in the Checks panel.
    let mut a = app();
    let screen = text(&drive(&mut a, 80, 24, chars("jll")));
    assert!(screen.contains("more: M shows all"), "{screen}");
    let log = text(&drive(&mut a, 80, 24, chars("M")));
    assert_eq!(a.mode, Mode::Log);
    for l in lander::tui::view::checks::dive_lines(&a) {
        assert!(log.contains(&l), "{l} not in the log:\n{log}");
    }
    assert!(log.contains("outside the search space"), "{log}");
    drive(&mut a, 80, 24, vec![key(KeyCode::Esc)]);
    assert_eq!(a.mode, Mode::Normal);

    // A message longer than the status line: cut at a word, pointing to the log.
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir
        .path()
        .join("a-mission-saved-with-a-rather-long-name.toml");
    let mut b = app();
    let mut keys = chars("S");
    keys.extend(chars(&path.display().to_string()));
    keys.push(key(KeyCode::Enter));
    let screen = text(&drive(&mut b, 80, 24, keys));
    let message = b.message.clone().expect("a message");
    assert!(message.text.chars().count() > 80, "{message:?}");
    let status = screen.lines().nth(22).expect("status row");
    assert!(status.contains("(M: in full)"), "{status}");
    assert!(status.starts_with(" saved to"), "{status}");
    let log = text(&drive(&mut b, 80, 24, chars("M")));
    assert!(log.contains("Messages, newest first"), "{log}");
    assert!(
        log.contains("relative to that folder"),
        "the end of the message is in the log:\n{log}"
    );
}
