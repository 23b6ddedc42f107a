//! The planner's per-keystroke work and its start-up, measured on a `TestBackend`.
//!
//! `keystroke_120x40`: one design change (recompute the assessment and the descent series) and
//! one 120×40 frame rendered; target < 2 ms. `keystroke_map_120x40`: the same with the design
//! map shown (its sweep redone at the panel's resolution). `keystroke_seawater_*`: on the
//! sea-water mission (TEOS-10 column, current, uncertainties), where a keystroke also plans the
//! whole dive and runs the per-keystroke Monte Carlo, with the charts or the whole-dive view;
//! these keystrokes go back and forth between two designs, so after the first two they are
//! served from the planner's per-design caches (`tui::app::cache`) and cost the frame; the
//! mission's dive log is missed by its model, so the calibrated column is drawn beside it (its
//! prediction kept per design too). Target for `keystroke_seawater_charts_120x40`: < 1 ms.
//! `keystroke_seawater_new_design_120x40`: a new design at almost every keystroke (a walk of
//! fine steps), everything computed afresh. `startup_to_first_frame`: load the embedded
//! mission, its dive log and its shipped Pareto set, draw the first 80×24 frame; target
//! < 100 ms. `recompute_pareto_set_for_new_depth`: the `r` key after a depth change (a full
//! NSGA-II run with the mission's settings).
//!
//! `cargo bench --bench tui -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use lander::cli::tui::{TuiArgs, build_app};
use lander::tui::app::{Action, Field, Step};
use lander::tui::view;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let args = TuiArgs {
        no_color: true,
        ..TuiArgs::default()
    };

    // build_app loads the shipped Pareto set, as `lander` does.
    let mut app = build_app(&args).expect("embedded default");
    assert!(app.pareto.is_some(), "the shipped set is loaded");
    app.field = Field::Ballast;
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test terminal");
    let mut dir = 1i8;
    c.bench_function("keystroke_120x40", |b| {
        b.iter(|| {
            dir = -dir;
            app.update(Action::Adjust(dir, Step::Normal));
            terminal
                .draw(|f| view::render(f, black_box(&app)))
                .expect("draw");
        });
    });

    // The same keystroke with the design map shown: the sweep over ballast × plate at the
    // panel's resolution (76 × 31 designs at 120×40) is redone and drawn.
    let mut map_app = build_app(&args).expect("embedded default");
    map_app.set_screen(view::screen(120, 40));
    map_app.update(Action::CycleView);
    assert!(
        matches!(map_app.derived.map, Some(Ok(_))),
        "the map is made"
    );
    map_app.field = Field::Ballast;
    c.bench_function("keystroke_map_120x40", |b| {
        b.iter(|| {
            dir = -dir;
            map_app.update(Action::Adjust(dir, Step::Normal));
            terminal
                .draw(|f| view::render(f, black_box(&map_app)))
                .expect("draw");
        });
    });

    // The whole dive on the sea-water mission: TEOS-10 column, current, uncertainties, so a
    // keystroke also plans the dive and runs the Monte Carlo (KEYSTROKE_SAMPLES samples) for
    // the band and the failure probabilities; drawn with the whole-dive view, then with the
    // charts (band on the descent curve).
    let seawater = TuiArgs {
        mission: Some(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("missions/western-pacific-2021-seawater.toml"),
        ),
        no_color: true,
        ..TuiArgs::default()
    };
    let mut dive_app = build_app(&seawater).expect("sea-water mission");
    assert!(matches!(dive_app.derived.monte_carlo, Some(Ok(_))));
    assert!(
        dive_app.derived.calibrated.is_some(),
        "the calibrated column is drawn beside the sea-water mission's model"
    );
    dive_app.field = Field::Ballast;
    c.bench_function("keystroke_seawater_charts_120x40", |b| {
        b.iter(|| {
            dir = -dir;
            dive_app.update(Action::Adjust(dir, Step::Normal));
            terminal
                .draw(|f| view::render(f, black_box(&dive_app)))
                .expect("draw");
        });
    });
    // A design never seen before at every keystroke: 200 fine steps (0.1 kg) up, then 200
    // down, so all but the first 16 steps after each turn miss the planner's per-design
    // caches (they keep 16 designs): the cost of computing everything afresh.
    let mut walk_app = build_app(&seawater).expect("sea-water mission");
    walk_app.field = Field::Ballast;
    let mut walked = 0usize;
    c.bench_function("keystroke_seawater_new_design_120x40", |b| {
        b.iter(|| {
            let step = if (walked / 200).is_multiple_of(2) {
                1
            } else {
                -1
            };
            walked += 1;
            walk_app.update(Action::Adjust(step, Step::Fine));
            terminal
                .draw(|f| view::render(f, black_box(&walk_app)))
                .expect("draw");
        });
    });

    dive_app.update(Action::CycleView);
    dive_app.update(Action::CycleView);
    c.bench_function("keystroke_seawater_dive_view_120x40", |b| {
        b.iter(|| {
            dir = -dir;
            dive_app.update(Action::Adjust(dir, Step::Normal));
            terminal
                .draw(|f| view::render(f, black_box(&dive_app)))
                .expect("draw");
        });
    });

    let mut recompute = build_app(&args).expect("embedded default");
    recompute.mission.site.depth_m = 4000.0;
    c.bench_function("recompute_pareto_set_for_new_depth", |b| {
        b.iter(|| recompute.update(Action::RecomputePareto));
    });

    c.bench_function("startup_to_first_frame", |b| {
        b.iter(|| {
            let app = build_app(black_box(&args)).expect("embedded default");
            let mut terminal = Terminal::new(TestBackend::new(80, 24)).expect("test terminal");
            terminal.draw(|f| view::render(f, &app)).expect("draw");
            black_box(terminal.backend().buffer().area.width)
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
