//! The planner's per-keystroke work and its start-up, measured on a `TestBackend`.
//!
//! `keystroke_120x40`: one design change (recompute the assessment and the descent series) and
//! one 120×40 frame rendered; target < 2 ms. `startup_to_first_frame`: load the embedded
//! mission and its dive log, take a 100-point Pareto set, draw the first 80×24 frame; target
//! < 100 ms.
//!
//! `cargo bench --bench tui -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use lander::cli::tui::{TuiArgs, build_app};
use lander::mission::{self, Design};
use lander::optimize::ParetoPoint;
use lander::physics;
use lander::tui::app::{Action, Field, Step};
use lander::tui::view;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;

/// A 100-point set of feasible designs from real steady evaluations, standing in for the
/// shipped set (same size as the optimiser's population).
fn pareto_set() -> Vec<ParetoPoint> {
    let m = mission::embedded();
    let mut out = Vec::new();
    'outer: for spheres in 4..=6 {
        for i in 0..=200 {
            let design = Design {
                spheres,
                ballast_kg: 370.0 + f64::from(i) * 1.05,
                plate_area_m2: 0.96,
            };
            let a = physics::assess(&m, &design, m.site.depth_m);
            if let (true, Some(v), Some(t), Some(d)) = (
                a.feasible(),
                a.steady.terminal_velocity_m_s,
                a.steady.descent_time_h,
                a.steady.subsidence_mm,
            ) && i % 3 == 0
            {
                out.push(ParetoPoint {
                    design,
                    terminal_velocity_m_s: v,
                    descent_time_h: t,
                    subsidence_mm: d,
                });
            }
            if out.len() == 100 {
                break 'outer;
            }
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let set = pareto_set();
    let args = TuiArgs {
        no_color: true,
        ..TuiArgs::default()
    };

    let mut app = build_app(&args).expect("embedded default");
    app.set_pareto(set.clone(), app.mission.site.depth_m);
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

    c.bench_function("startup_to_first_frame", |b| {
        b.iter(|| {
            let mut app = build_app(&args).expect("embedded default");
            app.set_pareto(black_box(set.clone()), app.mission.site.depth_m);
            let mut terminal = Terminal::new(TestBackend::new(80, 24)).expect("test terminal");
            terminal.draw(|f| view::render(f, &app)).expect("draw");
            black_box(terminal.backend().buffer().area.width)
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
