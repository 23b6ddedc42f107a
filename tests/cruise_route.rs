//! `lander cruise --order shortest`: the order that steams the least, checked against an
//! independent search written here (random restarts of 2-opt and or-opt on whole-path
//! lengths) and against brute force on small lists, on the shipped station lists and on
//! scattered ones, with and without a start position.

mod common;

use common::run;
use lander::deck::cruise::route;
use lander::geo::LatLon;
use serde_json::Value;

const FIVE: &str = "assets/cruise/western-pacific-2021-stations.csv";
const FIFTY: &str = "assets/cruise/western-pacific-50-stations.csv";

/// Length of the open path through `pts` in `order`, from `from` when given, m (the
/// haversine written out here, not the library's).
fn path_m(pts: &[LatLon], order: &[usize], from: Option<LatLon>) -> f64 {
    let hav = |a: LatLon, b: LatLon| {
        let (p1, p2) = (a.latitude_deg.to_radians(), b.latitude_deg.to_radians());
        let dl = (b.longitude_deg - a.longitude_deg).to_radians();
        let h = ((p2 - p1) / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
        2.0 * 6_371_008.8 * h.sqrt().min(1.0).asin()
    };
    let mut total = 0.0;
    let mut here = from;
    for &i in order {
        if let Some(h) = here {
            total += hav(h, pts[i]);
        }
        here = Some(pts[i]);
    }
    total
}

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants), uniform in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The best order found by random restarts of first-improvement 2-opt and or-opt, on the
/// open path written as a closed tour through a dummy node 0 (the start: its edge out costs
/// the distance from the start position, or nothing; the edge back into it costs nothing).
fn independent_best(pts: &[LatLon], from: Option<LatLon>, restarts: usize) -> f64 {
    let n = pts.len();
    let one = |a: LatLon, b: LatLon| path_m(&[a, b], &[0, 1], None);
    // dd[a][b]: directed cost between tour nodes (0 the dummy, k + 1 station k).
    let mut dd = vec![vec![0.0; n + 1]; n + 1];
    for a in 0..n {
        dd[0][a + 1] = from.map_or(0.0, |f| one(f, pts[a]));
        for b in 0..n {
            dd[a + 1][b + 1] = one(pts[a], pts[b]);
        }
    }
    let len = |t: &[usize]| {
        (0..t.len())
            .map(|i| dd[t[i]][t[(i + 1) % t.len()]])
            .sum::<f64>()
    };
    let mut rng = Lcg(42);
    let mut best = f64::INFINITY;
    for _ in 0..restarts {
        let mut t: Vec<usize> = (0..=n).collect();
        for i in (2..=n).rev() {
            let j = 1 + (rng.next() * i as f64) as usize;
            t.swap(i, j.min(i));
        }
        let m = t.len();
        loop {
            let mut better = false;
            // 2-opt: reverse t[i..=j] inside the stations (the dummy stays at 0).
            for i in 1..m {
                for j in (i + 1)..m {
                    let (a, b, c, d) = (t[i - 1], t[i], t[j], t[(j + 1) % m]);
                    let delta = dd[a][c] + dd[b][d] - dd[a][b] - dd[c][d];
                    if delta < -1e-6 {
                        t[i..=j].reverse();
                        better = true;
                    }
                }
            }
            // Or-opt: move t[i..i+seg] between two other neighbours, either way round.
            for seg in 1..=3usize {
                let mut i = 1;
                while i + seg <= m {
                    let (p, s0, s1, q) = (t[i - 1], t[i], t[i + seg - 1], t[(i + seg) % m]);
                    let out = dd[p][s0] + dd[s1][q] - dd[p][q];
                    let mut done = false;
                    for k in 0..m {
                        if (i - 1..i + seg).contains(&k) {
                            continue;
                        }
                        let (x, y) = (t[k], t[(k + 1) % m]);
                        for rev in [false, true] {
                            let (h, e) = if rev { (s1, s0) } else { (s0, s1) };
                            let add = dd[x][h] + dd[e][y] - dd[x][y];
                            if add - out < -1e-6 && !done {
                                let run: Vec<usize> = t.drain(i..i + seg).collect();
                                let at = t.iter().position(|&z| z == x).unwrap() + 1;
                                let run: Vec<usize> = if rev {
                                    run.into_iter().rev().collect()
                                } else {
                                    run
                                };
                                t.splice(at..at, run);
                                done = true;
                                better = true;
                            }
                        }
                        if done {
                            break;
                        }
                    }
                    i += 1;
                }
            }
            // Keep the dummy first.
            let z = t.iter().position(|&x| x == 0).unwrap();
            t.rotate_left(z);
            if !better {
                break;
            }
        }
        let order: Vec<usize> = t[1..].iter().map(|&k| k - 1).collect();
        let whole = path_m(pts, &order, from);
        assert!((whole - len(&t)).abs() < 1e-3, "the tour is the path");
        best = best.min(whole);
    }
    best
}

/// The shortest path by trying every order (Heap's algorithm).
fn brute_force(pts: &[LatLon], from: Option<LatLon>) -> f64 {
    fn go(k: usize, a: &mut Vec<usize>, f: &mut dyn FnMut(&[usize])) {
        if k <= 1 {
            f(a);
            return;
        }
        for i in 0..k {
            go(k - 1, a, f);
            let j = if k.is_multiple_of(2) { i } else { 0 };
            a.swap(j, k - 1);
        }
    }
    let mut best = f64::INFINITY;
    go(pts.len(), &mut (0..pts.len()).collect(), &mut |o| {
        best = best.min(path_m(pts, o, from));
    });
    best
}

fn scattered(n: usize, seed: u64) -> Vec<LatLon> {
    let mut rng = Lcg(seed);
    (0..n)
        .map(|_| LatLon {
            latitude_deg: 15.0 + 2.0 * rng.next(),
            longitude_deg: 133.0 + 2.0 * rng.next(),
        })
        .collect()
}

fn is_permutation(order: &[usize], n: usize) -> bool {
    let mut s = order.to_vec();
    s.sort_unstable();
    s == (0..n).collect::<Vec<_>>()
}

const SHIP: LatLon = LatLon {
    latitude_deg: 14.6,
    longitude_deg: 132.9,
};

#[test]
fn on_eight_or_fewer_stations_the_order_is_the_best_of_all_orders() {
    for (n, seed) in [(2, 1), (5, 2), (7, 3), (8, 4), (8, 5)] {
        let pts = scattered(n, seed);
        for from in [None, Some(SHIP)] {
            let order = route::shortest_order(&pts, from);
            assert!(is_permutation(&order, n));
            let got = path_m(&pts, &order, from);
            let best = brute_force(&pts, from);
            assert!((got - best).abs() < 1e-3, "{n} stations: {got} vs {best} m");
        }
    }
}

#[test]
fn on_fifty_scattered_stations_it_is_within_two_percent_of_an_independent_search() {
    for seed in [7, 8] {
        let pts = scattered(50, seed);
        for from in [None, Some(SHIP)] {
            let order = route::shortest_order(&pts, from);
            assert!(is_permutation(&order, 50));
            let got = path_m(&pts, &order, from);
            let best = independent_best(&pts, from, 20);
            assert!(got <= best * 1.02, "{got} m against {best} m");
            // And far shorter than the scattered list's own order.
            let file: Vec<usize> = (0..50).collect();
            assert!(got < 0.5 * path_m(&pts, &file, from));
        }
    }
}

/// The stations' positions of a `cruise --format json` output, in its order, and the route
/// it reports.
fn positions(v: &Value) -> Vec<LatLon> {
    v["stations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| LatLon {
            latitude_deg: s["latitude_deg"].as_f64().unwrap(),
            longitude_deg: s["longitude_deg"].as_f64().unwrap(),
        })
        .collect()
}

fn cruise(list: &str, extra: &[&str]) -> Value {
    let mut args = vec!["cruise", list, "--monte-carlo", "0", "--format", "json"];
    args.extend_from_slice(extra);
    let (code, out, err) = run(&args);
    assert!(code == 0 || code == 1, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn the_shipped_lists_in_the_shortest_order_cover_every_station_and_steam_the_least() {
    for (list, n) in [(FIVE, 5), (FIFTY, 50)] {
        let file = cruise(list, &[]);
        let file_pts = positions(&file);
        for from in [None, Some("14.6,132.9")] {
            let mut extra = vec!["--order", "shortest"];
            if let Some(f) = from {
                extra.extend(["--from", f]);
            }
            let v = cruise(list, &extra);
            assert_eq!(v["order"], "shortest");
            let pts = positions(&v);
            assert_eq!(pts.len(), n);
            // Every station once: the JSON lists them in the new order.
            let names: Vec<&str> = v["stations"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["name"].as_str().unwrap())
                .collect();
            let mut sorted = names.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), n);
            let start = from.map(|f| lander::geo::parse_lat_lon(f).unwrap());
            let in_order: Vec<usize> = (0..n).collect();
            let got = path_m(&pts, &in_order, start);
            let reported = v["route_nm"].as_f64().unwrap() * 1852.0;
            assert!((got - reported).abs() < 2.0, "{got} vs {reported}");
            let best = if n <= 8 {
                brute_force(&file_pts, start)
            } else {
                independent_best(&file_pts, start, 20)
            };
            if n <= 8 {
                assert!((got - best).abs() < 1e-3 * best, "{got} vs {best}");
            } else {
                assert!(got <= best * 1.02, "{got} vs {best}");
            }
            let file_m = v["file_order_route_nm"].as_f64().unwrap() * 1852.0;
            assert!((file_m - path_m(&file_pts, &in_order, start)).abs() < 2.0);
            // The ship starts at the position given.
            if from.is_some() {
                assert!(v["stations"][0]["transit_nm"].as_f64().unwrap() > 0.0);
                assert_eq!(v["from_latitude_deg"], 14.6);
            } else {
                assert_eq!(v["stations"][0]["transit_nm"], 0.0);
            }
        }
    }
}

#[test]
fn the_text_says_what_the_shortest_order_saves_and_the_stock_follows_the_new_order() {
    let (_, out, _) = run(&["cruise", FIVE, "--monte-carlo", "0", "--order", "shortest"]);
    let v = cruise(FIVE, &["--order", "shortest"]);
    let (route_nm, file_nm) = (
        v["route_nm"].as_f64().unwrap(),
        v["file_order_route_nm"].as_f64().unwrap(),
    );
    assert!(file_nm - route_nm > 30.0, "{file_nm} {route_nm}");
    let line = format!(
        "Order: shortest, {route_nm:.1} nm station to station against {file_nm:.1} nm in file order: {:.1} nm and {:.2} h less at 10 kn",
        file_nm - route_nm,
        (file_nm - route_nm) / 10.0
    );
    assert!(out.contains(&line), "{line} in {out}");
    // The stock is taken station by station in the new order: the first station dived gets
    // the pick of the whole deck, so it is the file order's plan of that station only by luck;
    // what the stations used adds up to what left the deck.
    let used: u64 = v["stations"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["loading"].as_array().unwrap().iter())
        .filter(|l| l["item"] == "25 kg steel weight")
        .map(|l| l["count"].as_u64().unwrap())
        .sum();
    let left = v["stock_start"]["weights"][0].as_u64().unwrap()
        - v["stock_end"]["weights"][0].as_u64().unwrap();
    assert_eq!(used, left);
    let first = &v["stations"][0];
    let alone = {
        let dir = tempfile::tempdir().unwrap();
        let name = first["name"].as_str().unwrap();
        let text = std::fs::read_to_string(FIVE).unwrap();
        let header = text.lines().next().unwrap();
        let row = text.lines().find(|l| l.starts_with(name)).unwrap();
        let p = dir.path().join("one.csv");
        std::fs::write(&p, format!("{header}\n{row}\n")).unwrap();
        cruise(p.to_str().unwrap(), &[])
    };
    // Planned first, it is planned as if alone on a full deck.
    assert_eq!(first["ballast_kg"], alone["stations"][0]["ballast_kg"]);
    assert_eq!(first["spheres"], alone["stations"][0]["spheres"]);
}

#[test]
fn a_bad_start_position_is_refused_naming_the_option_and_range() {
    for bad in ["95,10", "10", "north,east", "10,200"] {
        let (code, _, err) = run(&["cruise", FIVE, "--from", bad]);
        assert_eq!(code, 2, "{bad}");
        assert!(err.contains("--from"), "{err}");
        assert!(err.contains("lander: error:"), "{err}");
    }
    let (_, _, err) = run(&["cruise", FIVE, "--from", "95,10"]);
    assert!(err.contains("-90 to 90"), "{err}");
}

#[test]
fn the_help_gives_the_limits_the_code_keeps_and_too_many_stations_are_refused() {
    let (code, out, _) = run(&["cruise", "--help"]);
    assert_eq!(code, 0);
    let help = out.split_whitespace().collect::<Vec<_>>().join(" ");
    let said = format!(
        "(exact up to {} stations, at most {})",
        route::EXACT_MAX,
        route::MAX_ROUTE_STATIONS
    );
    assert!(help.contains(&said), "{said} in {help}");
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("many.csv");
    let mut text = String::from("name,latitude,longitude,depth_m\n");
    for i in 0..=route::MAX_ROUTE_STATIONS {
        let x = i as f64;
        text.push_str(&format!(
            "S{i},{:.4},{:.4},4000\n",
            16.0 + (x * 0.37).sin(),
            134.0 + (x * 0.71).cos()
        ));
    }
    std::fs::write(&list, text).unwrap();
    let l = list.to_str().unwrap();
    let (code, _, err) = run(&["cruise", l, "--monte-carlo", "0", "--order", "shortest"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("at most {}", route::MAX_ROUTE_STATIONS)),
        "{err}"
    );
    assert!(err.contains("many.csv"), "{err}");
}
