//! Deck speed targets: the exact buildable Pareto set of the example inventory (< 20 ms)
//! and a 50-station cruise with a 10 000-sample Monte Carlo per station (< 1 s on two cores).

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

    // 50 stations between 3000 and 6000 m around the 2021 site, weights recovered so every
    // station has the full inventory (the worst case: a full search at each).
    let mut text = String::from("name,latitude,longitude,depth_m,bottom_time_h\n");
    for i in 0..50 {
        let depth = 3000.0 + 60.0 * f64::from(i);
        text.push_str(&format!(
            "S{i:02},{:.2},134.84,{depth},12\n",
            16.0 + 0.04 * f64::from(i)
        ));
    }
    let list = stations::parse(&text, "bench.csv").expect("stations");
    let mut recovered = m.clone();
    if let Some(inv) = recovered.inventory.as_mut() {
        inv.weights_recovered = true;
    }
    let options = cruise::Options {
        samples: 10_000,
        seed: 1,
        threads: 0,
    };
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
    let mut group = c.benchmark_group("cruise");
    group.sample_size(10);
    group.bench_function("cruise_50_stations_mc_10000", |bench| {
        bench.iter(|| cruise::plan_cruise(&recovered, &list, &options).expect("cruise"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
