//! Unit tests of the state, its derivation and the actions.

use crossterm::event::{Event, KeyCode, KeyEvent, KeyEventKind};

use super::*;
use crate::load;
use crate::optimize::ParetoPoint;
use crate::physics;

fn app() -> App {
    let (m, s) = load::mission(None).expect("embedded default");
    let logs = load::dive_logs(&m, &s).map_err(|e| e.to_string());
    App::new(m, s, logs, Options::default())
}

#[test]
fn only_input_and_resize_ask_for_a_redraw() {
    use crossterm::event::{KeyEventState, KeyModifiers};
    let mut a = app();
    assert!(!a.handle_event(&Event::FocusGained));
    assert!(!a.handle_event(&Event::Paste("x".into())));
    assert!(a.handle_event(&Event::Resize(80, 24)));
    let release = KeyEvent {
        code: KeyCode::Char('j'),
        modifiers: KeyModifiers::NONE,
        kind: KeyEventKind::Release,
        state: KeyEventState::NONE,
    };
    assert!(!a.handle_event(&Event::Key(release)));
    assert_eq!(a.field, Field::Depth, "a key release does nothing");
    let press = KeyEvent::new(KeyCode::Char('j'), KeyModifiers::NONE);
    assert!(a.handle_event(&Event::Key(press)));
    assert_eq!(a.field, Field::Spheres);
}

#[test]
fn trim_number_keeps_minimum_decimals() {
    assert_eq!(trim_number(392.0, 1, 3), "392.0");
    assert_eq!(trim_number(392.25, 1, 3), "392.25");
    assert_eq!(trim_number(5133.0, 0, 2), "5133");
    assert_eq!(trim_number(0.96, 2, 4), "0.96");
    assert_eq!(trim_number(0.965, 2, 4), "0.965");
}

#[test]
fn steps_are_the_documented_ones_and_do_not_drift() {
    let mut a = app();
    a.field = Field::Plate;
    for _ in 0..7 {
        a.update(Action::Adjust(1, Step::Normal));
    }
    assert_eq!(a.mission.design.plate_area_m2, 1.03);
    a.update(Action::Adjust(-1, Step::Fine));
    assert_eq!(a.mission.design.plate_area_m2, 1.029);
    a.field = Field::Depth;
    a.update(Action::Adjust(-1, Step::Coarse));
    assert_eq!(a.mission.site.depth_m, 5033.0);
    a.field = Field::Ballast;
    a.update(Action::Adjust(1, Step::Coarse));
    assert_eq!(a.mission.design.ballast_kg, 402.0);
    a.field = Field::Spheres;
    a.update(Action::Adjust(1, Step::Coarse));
    assert_eq!(a.mission.design.spheres, 6);
}

#[test]
fn adjusting_out_of_range_is_refused_with_the_rule() {
    let mut a = app();
    a.field = Field::Spheres;
    for _ in 0..10 {
        a.update(Action::Adjust(-1, Step::Normal));
    }
    assert_eq!(a.mission.design.spheres, 1);
    let m = a.message.clone().expect("a message");
    assert!(m.error && m.text.contains("1 to 1000"), "{m:?}");
    // Outside the search space is allowed but flagged.
    assert_eq!(a.derived.flags[1], Some("search"));
    assert!(a.derived.notes[0].contains("4–6"), "{:?}", a.derived.notes);
}

#[test]
fn derived_follows_the_design() {
    let mut a = app();
    let t5 = a.derived.assessment.steady.descent_time_h.expect("sinks");
    let landed5 = a.derived.descent.outcome.landing_time_s().expect("lands");
    assert!(!a.modified());
    a.field = Field::Spheres;
    a.update(Action::Adjust(-1, Step::Normal));
    assert!(a.modified());
    let t4 = a.derived.assessment.steady.descent_time_h.expect("sinks");
    let landed4 = a.derived.descent.outcome.landing_time_s().expect("lands");
    assert!(t4 < t5 && landed4 < landed5, "fewer spheres sink faster");
    let n = a.derived.depth_series.len();
    assert!((200..=400).contains(&n), "{n} samples");
    assert_eq!(a.derived.log_depth.len(), 12, "sea-trial log overlaid");
    a.update(Action::Adjust(1, Step::Normal));
    assert!(!a.modified(), "back to the saved design");
}

#[test]
fn typed_values_are_validated() {
    let mut a = app();
    a.field = Field::Ballast;
    a.update(Action::StartEdit);
    for c in "-5".chars() {
        a.update(Action::Input(c));
    }
    a.update(Action::Submit);
    match &a.mode {
        Mode::EditValue { error: Some(e), .. } => {
            assert!(
                e.contains("ballast_kg") && e.contains("100000] kg") && e.contains("= -5:"),
                "{e}"
            )
        }
        m => panic!("still editing with an error, got {m:?}"),
    }
    assert_eq!(a.mission.design.ballast_kg, 392.0);
    a.update(Action::Backspace);
    a.update(Action::Backspace);
    for c in "450.5".chars() {
        a.update(Action::Input(c));
    }
    a.update(Action::Submit);
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.mission.design.ballast_kg, 450.5);
}

#[test]
fn stale_when_depth_differs_from_the_set() {
    let mut a = app();
    assert!(!a.derived.pareto_stale, "no set, nothing stale");
    let d = a.mission.design;
    let st = physics::steady(&crate::physics::Model::new(&a.mission), &d, 5133.0);
    a.set_pareto(
        vec![ParetoPoint {
            design: d,
            terminal_velocity_m_s: st.terminal_velocity_m_s.unwrap_or(0.0),
            descent_time_h: st.descent_time_h.unwrap_or(0.0),
            subsidence_mm: st.subsidence_mm.unwrap_or(0.0),
        }],
        5133.0,
    );
    assert!(!a.derived.pareto_stale);
    a.field = Field::Depth;
    a.update(Action::Adjust(1, Step::Normal));
    assert!(a.derived.pareto_stale);
}

/// The planner on the shipped sea-water mission: TEOS-10 water, uncertainties, a dive log the
/// model misses (so the calibrated column is shown).
fn seawater_app() -> App {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions/western-pacific-2021-seawater.toml");
    let (m, s) = load::mission(Some(&path)).expect("the sea-water mission loads");
    let logs = load::dive_logs(&m, &s).map_err(|e| e.to_string());
    App::new(m, s, logs, Options::default())
}

/// What `app` shows when nothing is kept from before.
fn derived_afresh(app: &App) -> Derived {
    let mut fresh = app.clone();
    fresh.caches = Caches::default();
    fresh.recompute();
    fresh.derived
}

#[test]
fn a_design_shown_again_comes_from_the_cache_and_equals_a_fresh_computation() {
    let mut a = seawater_app();
    assert!(
        a.derived.calibrated.is_some(),
        "the calibrated column is shown"
    );
    assert!(matches!(a.derived.monte_carlo, Some(Ok(_))));
    a.field = Field::Ballast;
    let first = a.derived.clone();
    a.update(Action::Adjust(1, Step::Normal));
    let heavier = a.derived.clone();
    assert_ne!(
        heavier.descent, first.descent,
        "another design, another descent"
    );
    assert_eq!(heavier, derived_afresh(&a));
    a.update(Action::Adjust(-1, Step::Normal));
    assert_eq!(a.derived, first, "back to the first design");
    assert_eq!(a.derived, derived_afresh(&a));
    assert_eq!(a.caches.figures.len(), 2, "two designs seen, two kept");
    assert_eq!(a.caches.calibrated.len(), 2);
    // Switching the model empties the model's figures: what is shown is the other model's.
    a.update(Action::ToggleModel);
    assert_eq!(a.caches.figures.len(), 1);
    assert_ne!(a.derived.descent, first.descent);
    assert_eq!(a.derived, derived_afresh(&a));
}
