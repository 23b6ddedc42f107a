//! The deck's speed targets: the exact buildable Pareto set of the example inventory (< 20 ms),
//! the same with every count at its maximum (10 000) and four weight kinds (the enumeration is
//! bounded by the ballast range, so it must not grow with the counts), and a 50-station cruise
//! in which every station is planned, with a 10 000-sample Monte Carlo per station (< 1 s),
//! against one station's Monte Carlo (`station_monte_carlo_10000`; target: the cruise at most
//! ten of them). The cruise's stations of one design share one Monte Carlo, read off at each
//! depth (`montecarlo::shared`); `cruise_50_stations_mc_10000_one_run_each` runs one per
//! station, as before, for comparison.

use criterion::{Criterion, criterion_group, criterion_main};
use lander::deck::{budget, cruise, pareto, stations};
use lander::physics::Model;

fn bench(c: &mut Criterion) {
    let m = lander::load::parse(lander::deck::EMBEDDED_DECK, "deck").expect("valid");
    let b = budget::check(&m.components).expect("budget");
    let inv = m.inventory.clone().expect("inventory");
    let stock = inv.check().expect("stock");
    let model = Model::new(&m);
    let ctx = pareto::Context::new(
        &model,
        &b,
        &inv,
        m.ship.map(|s| s.safe_working_load_kg),
        5133.0,
    );
    c.bench_function("buildable_pareto_exact", |bench| {
        bench.iter(|| pareto::pareto(&ctx, &stock).expect("set"))
    });

    // 50 stations from 3000 to 6000 m, 5 to 12 km apart, planned from an inventory big
    // enough for all of them (the shipped load-out × 20: 1600 × 25 kg, 600 × 5 kg, 140 plates);
    // the stacks stay on the seabed, so the stock shrinks station by station.
    let mut text = String::from("name,latitude,longitude,depth_m,bottom_time_h\n");
    let (mut lat, mut lon) = (16.0_f64, 134.84_f64);
    for i in 0..50u32 {
        let depth = 3000.0 + f64::from((i * 37) % 50) * 3000.0 / 49.0;
        text.push_str(&format!("S{i:02},{lat:.5},{lon:.5},{depth:.0},12\n"));
        let step_km = 5.0 + 7.0 * f64::from((i * 13) % 10) / 9.0;
        lat += step_km / 111.195 * 0.6;
        lon += step_km / 111.195 * 0.8 / lat.to_radians().cos();
    }
    let list = stations::parse(&text, "bench.csv").expect("stations");
    let mut big = m.clone();
    if let Some(inv) = big.inventory.as_mut() {
        for w in &mut inv.weights {
            w.count *= 20;
        }
        for p in &mut inv.plates {
            p.count *= 20;
        }
    }
    let options = cruise::Options {
        samples: 10_000,
        seed: 1,
        threads: 0,
        start_unix_s: None,
    };
    let mut huge = inv.clone();
    for w in &mut huge.weights {
        w.count = lander::deck::inventory::MAX_PIECES;
    }
    for (mass_kg, name) in [(10.0, "10 kg weight"), (1.0, "1 kg weight")] {
        huge.weights.push(lander::deck::inventory::WeightKind {
            name: Some(name.into()),
            mass_kg,
            count: lander::deck::inventory::MAX_PIECES,
        });
    }
    let huge_stock = huge.check().expect("stock");
    let huge_ctx = pareto::Context {
        inventory: &huge,
        ..ctx
    };
    c.bench_function("buildable_pareto_max_counts_four_kinds", |bench| {
        bench.iter(|| pareto::pareto(&huge_ctx, &huge_stock).expect("set"))
    });

    // One station's share: the Monte Carlo of 10 000 samples at 5133 m (the cruise runs 50).
    let design = m.design;
    let grid = model.grid(5133.0);
    let mc = lander::montecarlo::Options {
        samples: 10_000,
        seed: 1,
        threads: 0,
    };
    c.bench_function("station_monte_carlo_10000", |bench| {
        bench.iter(|| lander::montecarlo::run_on(&model, &design, &grid, &mc).expect("mc"))
    });
    let check = cruise::plan_cruise(&big, &list, &options).expect("cruise");
    assert!(
        check
            .stations
            .iter()
            .all(|s| s.design.is_some() && s.monte_carlo.is_some()),
        "the benchmark cruise must plan every station"
    );
    let mut group = c.benchmark_group("cruise");
    group.sample_size(10);
    group.bench_function("cruise_50_stations_mc_10000", |bench| {
        bench.iter(|| cruise::plan_cruise(&big, &list, &options).expect("cruise"))
    });
    let big_model = Model::new(&big);
    let planned: Vec<(lander::mission::Design, f64)> = check
        .stations
        .iter()
        .filter_map(|s| Some((s.design?, s.depth_m)))
        .collect();
    group.bench_function("cruise_50_stations_mc_10000_one_run_each", |bench| {
        bench.iter(|| {
            for (design, depth_m) in &planned {
                lander::montecarlo::run(&big_model, design, *depth_m, &mc).expect("mc");
            }
        })
    });
    // The same cruise without the Monte Carlo: the enumeration, the Pareto sets, the dives, the
    // ship's clock (what does not scale with the samples).
    let plan_only = cruise::Options {
        samples: 0,
        ..options
    };
    group.bench_function("cruise_50_stations_plan_only", |bench| {
        bench.iter(|| cruise::plan_cruise(&big, &list, &plan_only).expect("cruise"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
