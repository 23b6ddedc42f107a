//! The cruise at sea scale: the exit status, the shortfall, the ship's clock, the drop point
//! upstream of the station and the plan that learns from the dives so far.

mod common;

use common::run;
use lander::deck::cruise;
use lander::deck::stations::great_circle_m;
use lander::mission::{Design, Mission};
use serde_json::Value;

const STATIONS: &str = "assets/cruise/western-pacific-2021-stations.csv";
const DECK: &str = "missions/western-pacific-2021-deck.toml";

fn deck_text() -> String {
    std::fs::read_to_string(DECK).unwrap()
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// `lander ARGS` as JSON with its exit status.
fn json(args: &[&str]) -> (i32, Value) {
    let (code, out, err) = run(args);
    assert!(code == 0 || code == 1, "{err}");
    (code, serde_json::from_str(&out).expect("JSON"))
}

/// A list of `n` stations from 3000 to 6000 m, 5 to 12 km apart (the same walk as the
/// benchmark's).
fn long_list(n: u32) -> String {
    let mut text = String::from("name,latitude,longitude,depth_m,bottom_time_h\n");
    let (mut lat, mut lon) = (16.0_f64, 134.84_f64);
    for i in 0..n {
        let depth = 3000.0 + f64::from((i * 37) % 50) * 3000.0 / 49.0;
        text.push_str(&format!("S{i:02},{lat:.5},{lon:.5},{depth:.0},12\n"));
        let step_km = 5.0 + 7.0 * f64::from((i * 13) % 10) / 9.0;
        lat += step_km / 111.195 * 0.6;
        lon += step_km / 111.195 * 0.8 / lat.to_radians().cos();
    }
    text
}

/// `text` with the inventory count of `item` raised by `more`.
fn with_more(text: &str, item: &str, more: u64) -> String {
    let at = text
        .find(&format!("name = \"{item}\""))
        .unwrap_or_else(|| panic!("{item} in the mission"));
    let rest = &text[at..];
    let c = rest.find("count = ").unwrap() + "count = ".len();
    let end = rest[c..].find('\n').unwrap() + c;
    let n: u64 = rest[c..end].trim().parse().unwrap();
    format!("{}{}{}", &text[..at + c], n + more, &rest[end..])
}

#[test]
fn a_cruise_exits_1_when_a_station_cannot_be_planned_and_0_when_every_one_is() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = run(&["cruise", STATIONS, "--monte-carlo", "0"]);
    assert_eq!(code, 0, "{err}");
    let list = write(&dir, "fifty.csv", &long_list(50));
    let (code, out, _) = run(&["cruise", &list, "--monte-carlo", "0"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("NOT PLANNED"), "{out}");
    assert!(out.contains("stations are not planned"), "{out}");
}

#[test]
fn the_shortfall_names_the_inventorys_items_and_with_it_every_station_is_planned() {
    let dir = tempfile::tempdir().unwrap();
    let list = write(&dir, "fifty.csv", &long_list(50));
    let (code, v) = json(&["cruise", &list, "--monte-carlo", "0", "--format", "json"]);
    assert_eq!(code, 1);
    assert_eq!(v["all_planned"], false);
    let short = v["shortfall"].as_array().unwrap();
    assert!(!short.is_empty());
    assert_eq!(v["shortfall_verified"], true);
    let text = deck_text();
    let mut more = text.clone();
    for s in short {
        let item = s["item"].as_str().unwrap();
        let count = s["count"].as_u64().unwrap();
        assert!(count > 0);
        // Every item is one of the inventory's own names.
        assert!(text.contains(&format!("name = \"{item}\"")), "{item}");
        more = with_more(&more, item, count);
    }
    assert!(short.iter().any(|s| s["item"] == "25 kg steel weight"));
    // The text says the same.
    let (_, out, _) = run(&["cruise", &list, "--monte-carlo", "0"]);
    assert!(out.contains("Shortfall: bring these"), "{out}");
    for s in short {
        let line = format!("{:>5} × {}", s["count"], s["item"].as_str().unwrap());
        assert!(out.contains(&line), "{line} in {out}");
    }
    // With the shortfall on board every station is planned and nothing more is asked.
    let mission = write(&dir, "more.toml", &more);
    let (code, v) = json(&[
        "cruise",
        &list,
        &mission,
        "--monte-carlo",
        "0",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["all_planned"], true);
    assert_eq!(v["shortfall"].as_array().unwrap().len(), 0);
    assert!(
        v["stations"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| !s["spheres"].is_null())
    );
}

#[test]
fn the_ship_steams_between_stations_along_great_circles() {
    let dir = tempfile::tempdir().unwrap();
    let (code, v) = json(&[
        "cruise",
        STATIONS,
        "--monte-carlo",
        "0",
        "--format",
        "json",
        "--start",
        "2021-01-10T06:00",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["speed_kn"], 10.0);
    assert_eq!(v["station_overhead_h"], 2.0);
    assert_eq!(v["start_utc"], "2021-01-10T06:00Z");
    let st = v["stations"].as_array().unwrap();
    assert_eq!(st[0]["transit_nm"], 0.0);
    assert_eq!(st[0]["drop_at_h"], 1.0);
    assert_eq!(st[0]["drop_utc"], "2021-01-10T07:00Z");
    let f = |s: &Value, k: &str| s[k].as_f64().unwrap();
    let mut last = 0.0;
    for w in st.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let nm = great_circle_m(
            (f(a, "latitude_deg"), f(a, "longitude_deg")),
            (f(b, "latitude_deg"), f(b, "longitude_deg")),
        ) / 1852.0;
        // JSON gives nautical miles to 3 decimals and hours to 4.
        assert!((f(b, "transit_nm") - nm).abs() < 6e-4, "{nm} {b}");
        assert!((f(b, "transit_h") - nm / 10.0).abs() < 2e-4);
        // Leave the last station, steam, then an hour to deploy before the drop.
        assert!((f(b, "arrive_at_h") - f(a, "depart_at_h") - f(b, "transit_h")).abs() < 2e-4);
        assert!((f(b, "drop_at_h") - f(b, "arrive_at_h") - 1.0).abs() < 2e-4);
        // The lander's dive: descent, bottom time and ascent.
        let dive = f(b, "descent_time_h") + f(b, "bottom_time_h") + f(b, "ascent_time_h");
        assert!((f(b, "surfaced_at_h") - f(b, "drop_at_h") - dive).abs() < 3e-4);
        last = f(b, "depart_at_h");
    }
    assert!(f(&st[1], "transit_nm") > 10.0);
    assert!((f(&v, "total_time_h") - last).abs() < 1e-12);
    // A slower ship takes longer; an impossible speed is refused naming the key and range.
    let slow = write(
        &dir,
        "slow.toml",
        &deck_text()
            .replace("speed_kn = 10.0", "speed_kn = 5.0")
            .replace("station_overhead_h = 2.0", "station_overhead_h = 0.0"),
    );
    let (_, s) = json(&[
        "cruise",
        STATIONS,
        &slow,
        "--monte-carlo",
        "0",
        "--format",
        "json",
    ]);
    let transit: f64 = st.iter().map(|s| f(s, "transit_h")).sum();
    assert!((f(&s, "total_time_h") - (f(&v, "total_time_h") + transit - 10.0)).abs() < 1e-3);
    let bad = write(
        &dir,
        "bad.toml",
        &deck_text().replace("speed_kn = 10.0", "speed_kn = 400.0"),
    );
    let (code, _, err) = run(&["cruise", STATIONS, &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("ship.speed_kn"), "{err}");
    assert!(err.contains("40"), "{err}");
    let (code, _, err) = run(&["cruise", STATIONS, "--start", "2021-13-01T00:00"]);
    assert_eq!(code, 2);
    assert!(err.contains("--start"), "{err}");
    // The HTML timeline draws the transit.
    let html = dir.path().join("c.html");
    let (code, _, err) = run(&[
        "cruise",
        STATIONS,
        "--monte-carlo",
        "0",
        "--out",
        html.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(html).unwrap();
    assert!(html.contains("<title>transit "), "transit bars");
    assert!(html.contains("<th>transit nm</th>"));
}

#[test]
fn utc_times_round_trip() {
    for text in [
        "1970-01-01T00:00",
        "2021-01-10T06:00",
        "2024-02-29T23:59",
        "2100-03-01T12:30",
    ] {
        let s = cruise::parse_utc(text).unwrap();
        assert_eq!(cruise::utc_text(s), format!("{text}Z"));
    }
    assert_eq!(cruise::parse_utc("2021-01-10T06:00Z"), Some(1_610_258_400));
    assert_eq!(cruise::parse_utc("2023-02-29T00:00"), None);
    assert_eq!(cruise::parse_utc("yesterday"), None);
}

/// The deck mission with the sea-water mission's current profile (to 5500 m).
fn deck_with_current() -> Mission {
    lander::load::parse(&deck_with_current_text(), "deck-current.toml").unwrap()
}

fn deck_with_current_text() -> String {
    let sea = std::fs::read_to_string("missions/western-pacific-2021-seawater.toml").unwrap();
    let a = sea.find("\n[current]\n").unwrap() + 1;
    let b = a + sea[a..].find("\n[uncertainty]").unwrap();
    deck_text().replacen(
        "\n[uncertainty]\n",
        &format!("\n{}\n\n[uncertainty]\n", &sea[a..b]),
        1,
    )
}

#[test]
fn with_a_current_the_drop_point_is_upstream_so_the_lander_lands_on_the_station() {
    let m = deck_with_current();
    let text = "name,latitude,longitude,depth_m\nA,16.96,134.84,5133\nB,17.2,134.95,4410\n";
    let list = lander::deck::stations::parse(text, "s.csv").unwrap();
    let options = cruise::Options {
        samples: 0,
        seed: 1,
        threads: 1,
        start_unix_s: None,
    };
    let c = cruise::plan_cruise(&m, &list, &options).unwrap();
    let model = lander::physics::Model::new(&m);
    for (p, s) in c.stations.iter().zip(&list) {
        let design: Design = p.design.unwrap();
        let (lat, lon) = (p.drop_latitude_deg.unwrap(), p.drop_longitude_deg.unwrap());
        let drift = p.landing_drift_m.unwrap();
        // Westward current: a few hundred metres, dropped east of the station.
        assert!((100.0..1000.0).contains(&drift), "{drift}");
        assert!(lon > s.longitude_deg);
        assert!(
            (great_circle_m((lat, lon), (s.latitude_deg, s.longitude_deg)) - drift).abs() < 0.5
        );
        // Dropped there, the model's own drift lands it on the station.
        let dive = lander::plan::plan(&model, &design, s.depth_m, None);
        let landing = dive.drift.unwrap().landing;
        let (at_lat, at_lon) = cruise::moved(lat, lon, &landing);
        let miss = great_circle_m((at_lat, at_lon), (s.latitude_deg, s.longitude_deg));
        assert!(miss < 0.5, "lands {miss} m from the station");
        // It surfaces downstream of the drop by the whole dive's drift.
        let up = great_circle_m(
            (lat, lon),
            (
                p.surface_latitude_deg.unwrap(),
                p.surface_longitude_deg.unwrap(),
            ),
        );
        assert!((up - p.drift_m.unwrap()).abs() < 0.5);
    }
    // The ship steams from where the first lander surfaced to the second drop point.
    let a = &c.stations[0];
    let b = &c.stations[1];
    let nm = great_circle_m(
        (
            a.surface_latitude_deg.unwrap(),
            a.surface_longitude_deg.unwrap(),
        ),
        (b.drop_latitude_deg.unwrap(), b.drop_longitude_deg.unwrap()),
    ) / 1852.0;
    assert!((b.transit_nm - nm).abs() < 1e-9);
    let json = serde_json::to_value(&c).unwrap();
    for k in [
        "drop_latitude_deg",
        "drop_longitude_deg",
        "landing_drift_m",
        "drift_m",
        "surface_latitude_deg",
        "surface_longitude_deg",
    ] {
        assert!(json["stations"][0][k].is_f64(), "{k}");
    }
    // The printable plan gives both positions, on the summary and on the station's sheet.
    let dir = tempfile::tempdir().unwrap();
    let mission = write(&dir, "current.toml", &deck_with_current_text());
    let list = write(&dir, "s.csv", text);
    let html = dir.path().join("c.html");
    let (code, out, err) = run(&[
        "cruise",
        &list,
        &mission,
        "--monte-carlo",
        "0",
        "--out",
        html.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let a = &c.stations[0];
    let dm = |lat: Option<f64>, lon: Option<f64>| {
        lander::geo::format_dm(lander::geo::LatLon {
            latitude_deg: lat.unwrap(),
            longitude_deg: lon.unwrap(),
        })
    };
    // The text gives both in degrees and decimal minutes, as the bridge reads them.
    let drop_dm = format!("drop at {}", dm(a.drop_latitude_deg, a.drop_longitude_deg));
    let up_dm = format!(
        "surfaces at {}",
        dm(a.surface_latitude_deg, a.surface_longitude_deg)
    );
    assert!(out.contains(&drop_dm), "{drop_dm} in {out}");
    assert!(out.contains(&up_dm), "{up_dm} in {out}");

    let html = std::fs::read_to_string(html).unwrap();
    assert!(html.contains("<th>drop at</th>"));
    // The station's pre-dive sheet names the drop point in its site line.
    assert!(
        html.contains(&format!("{} (", lander::html::escape_html(&drop_dm))),
        "drop point on the sheet"
    );
}

/// A descent log of `design` to `depth_m` by the model with drag scale `scale`: a fix every
/// 3 min, with the `# dive:` line.
fn generated_log(base: &Mission, design: Design, depth_m: f64, scale: f64) -> String {
    let mut m = base.clone();
    m.drag.scale = scale;
    let times: Vec<f64> = (0..=60).map(|i| f64::from(i) * 180.0).collect();
    let blank = lander::divelog::DiveLog {
        name: "g".into(),
        points: times
            .iter()
            .map(|&t_s| lander::divelog::LogPoint { t_s, depth_m: 0.0 })
            .collect(),
        dive: Default::default(),
    };
    let depths = lander::calibrate::compare::model_depths_m(&m, &design, depth_m, &blank);
    let mut out = format!(
        "# Generated by tests/deck_cruise.rs with drag scale {scale}\n\
         # dive: spheres = {}, ballast_kg = {}, plate_area_m2 = {}, depth_m = {depth_m}\n\
         time_s,depth_m\n",
        design.spheres, design.ballast_kg, design.plate_area_m2
    );
    for (t, z) in times.iter().zip(depths) {
        out.push_str(&format!("{t},{z:.2}\n"));
    }
    out
}

fn design_of(s: &Value) -> Design {
    Design {
        spheres: s["spheres"].as_u64().unwrap() as u32,
        ballast_kg: s["ballast_kg"].as_f64().unwrap(),
        plate_area_m2: s["plate_area_m2"].as_f64().unwrap(),
    }
}

#[test]
fn the_plan_learns_dive_by_dive() {
    let dir = tempfile::tempdir().unwrap();
    let dives = dir.path().join("dives");
    std::fs::create_dir(&dives).unwrap();
    let dives_arg = dives.to_str().unwrap();
    let base = lander::load::parse(&deck_text(), DECK).unwrap();
    let args = |extra: &[&str]| {
        let mut a = vec!["cruise", STATIONS, "--monte-carlo", "0", "--format", "json"];
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let call = |a: Vec<String>| {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        json(&a).1
    };
    let before = call(args(&[]));
    let st = before["stations"].as_array().unwrap();
    let truth = 0.6;
    // The first station dived with a design other than planned (one 25 kg weight less) in
    // water whose drag is 0.6 of the model's.
    let mut first = design_of(&st[0]);
    first.ballast_kg -= 25.0;
    std::fs::write(
        dives.join("WP21-01.csv"),
        generated_log(&base, first, 5133.0, truth),
    )
    .unwrap();
    let one = call(args(&["--dives", dives_arg]));
    let s1 = one["stations"].as_array().unwrap();
    assert_eq!(s1[0]["dived"], true);
    assert_eq!(s1[0]["calibrated_from"].as_array().unwrap().len(), 0);
    assert_eq!(s1[0]["drag_scale"], 1.0);
    assert_eq!(design_of(&s1[0]), first, "the design it was dived with");
    for s in &s1[1..] {
        assert_eq!(s["dived"], false);
        assert_eq!(s["calibrated_from"], serde_json::json!(["WP21-01"]));
        let k = s["drag_scale"].as_f64().unwrap();
        assert!((k - truth).abs() < 0.006, "recovered drag scale {k}");
    }
    // Less drag: the later stations are replanned with other designs.
    assert!(
        (1..5).any(|i| design_of(&s1[i]) != design_of(&st[i])),
        "{one}"
    );
    // What the first dive used came out of the stock: one 25 kg weight fewer than planned.
    let count = |s: &Value, item: &str| {
        s["loading"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|l| l["item"] == item)
            .map(|l| l["count"].as_u64().unwrap())
            .sum::<u64>()
    };
    let heavy = "25 kg steel weight";
    assert_eq!(count(&s1[0], heavy) + 1, count(&st[0], heavy));
    let used = one["stock_start"]["weights"][0].as_u64().unwrap()
        - one["stock_end"]["weights"][0].as_u64().unwrap();
    assert_eq!(used, s1.iter().map(|s| count(s, heavy)).sum::<u64>());
    // The second dive too: the later stations learn from both.
    let second = design_of(&s1[1]);
    std::fs::write(
        dives.join("WP21-02.csv"),
        generated_log(&base, second, 4410.0, truth),
    )
    .unwrap();
    let two = call(args(&["--dives", dives_arg]));
    let s2 = two["stations"].as_array().unwrap();
    assert_eq!(s2[1]["calibrated_from"], serde_json::json!(["WP21-01"]));
    assert_eq!(
        s2[2]["calibrated_from"],
        serde_json::json!(["WP21-01", "WP21-02"])
    );
    let k = s2[4]["drag_scale"].as_f64().unwrap();
    assert!((k - truth).abs() < 0.006, "{k}");
    // The text says which dives each plan learned from.
    let (_, out, _) = run(&[
        "cruise",
        STATIONS,
        "--monte-carlo",
        "0",
        "--dives",
        dives_arg,
    ]);
    assert!(out.contains("calibrated on WP21-01, WP21-02"), "{out}");
    assert!(out.contains("dived; drag scale 1"), "{out}");
    // A folder that is not one is refused.
    let (code, _, err) = run(&["cruise", STATIONS, "--dives", "no/such/dir"]);
    assert_eq!(code, 2);
    assert!(err.contains("--dives"), "{err}");
}

#[test]
fn check_and_buildable_take_every_count_at_its_maximum_and_four_weight_kinds() {
    let dir = tempfile::tempdir().unwrap();
    let text = deck_text()
        .replace("count = 80", "count = 10000")
        .replace("count = 30", "count = 10000")
        .replace(
            "[[inventory.plate]]\nname = \"plate 0.80 m2\"",
            "[[inventory.weight]]\nname = \"10 kg steel weight\"\nmass_kg = 10.0\ncount = 10000\n\n\
             [[inventory.weight]]\nname = \"1 kg steel weight\"\nmass_kg = 1.0\ncount = 10000\n\n\
             [[inventory.plate]]\nname = \"plate 0.80 m2\"",
        );
    assert_eq!(text.matches("count = 10000").count(), 4);
    let mission = write(&dir, "big.toml", &text);
    let (code, out, err) = run(&["check", &mission]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = run(&["optimize", &mission, "--buildable", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // Exact: the ballast range holds 211 whole kilograms (370-580 kg) per plate, whatever the
    // counts.
    assert_eq!(v["method"], "exact");
    let designs = v["buildable_designs"].as_u64().unwrap();
    assert_eq!(designs, 3 * 3 * 211);
    // The loading uses the fewest pieces: never more 1 kg weights than needed below 5 kg.
    for p in v["points"].as_array().unwrap() {
        for l in p["loading"].as_array().unwrap() {
            if l["item"] == "1 kg steel weight" {
                assert!(l["count"].as_u64().unwrap() < 5, "{l}");
            }
        }
    }
}

#[test]
fn ship_time_is_steaming_plus_time_on_station_and_unplanned_stations_are_not_steamed_to() {
    let fifty = "assets/cruise/western-pacific-50-stations.csv";
    let (code, v) = json(&["cruise", fifty, "--monte-carlo", "0", "--format", "json"]);
    assert_eq!(
        code, 1,
        "most of the fifty cannot be loaded from the shipped deck"
    );
    let f = |s: &Value, k: &str| s[k].as_f64().unwrap();
    let st = v["stations"].as_array().unwrap();
    let planned: Vec<&Value> = st.iter().filter(|s| !s["spheres"].is_null()).collect();
    assert!(
        planned.len() >= 2 && planned.len() < st.len(),
        "{}",
        planned.len()
    );
    // Not planned: the ship does not go there.
    for s in st.iter().filter(|s| s["spheres"].is_null()) {
        assert_eq!(f(s, "transit_nm"), 0.0, "{s}");
        assert_eq!(f(s, "transit_h"), 0.0, "{s}");
    }
    // Between the stations dived it steams from where one lander surfaced to the next drop.
    for w in planned.windows(2) {
        let nm = great_circle_m(
            (
                f(w[0], "surface_latitude_deg"),
                f(w[0], "surface_longitude_deg"),
            ),
            (f(w[1], "drop_latitude_deg"), f(w[1], "drop_longitude_deg")),
        ) / 1852.0;
        assert!((f(w[1], "transit_nm") - nm).abs() < 1e-3, "{nm} {}", w[1]);
    }
    let steaming_h: f64 = st.iter().map(|s| f(s, "transit_h")).sum();
    let on_station_h: f64 = planned
        .iter()
        .map(|s| f(s, "depart_at_h") - f(s, "arrive_at_h"))
        .sum();
    let total = f(&v, "total_time_h");
    assert!((f(&v, "steaming_h") - steaming_h).abs() < 1e-3);
    assert!((f(&v, "on_station_h") - on_station_h).abs() < 1e-3);
    assert!(
        (total - (steaming_h + on_station_h)).abs() < 0.05 * total,
        "{total} vs {steaming_h} + {on_station_h}"
    );
    // Each dived station: the overhead and the dive.
    for s in &planned {
        let dive = f(s, "surfacing_time_h") + f(&v, "station_overhead_h");
        assert!((f(s, "depart_at_h") - f(s, "arrive_at_h") - dive).abs() < 1e-3);
    }
    let (_, out, _) = run(&["cruise", fifty, "--monte-carlo", "0"]);
    assert!(
        out.contains(&format!(
            "Ship time: {total:.2} h ({:.1} d) = steaming {:.2} h",
            total / 24.0,
            f(&v, "steaming_h")
        )),
        "{out}"
    );
}

#[test]
fn the_monte_carlo_range_in_the_help_is_the_one_accepted() {
    let (code, out, _) = run(&["cruise", "--help"]);
    assert_eq!(code, 0);
    let max = lander::montecarlo::MAX_SAMPLES;
    assert!(out.contains(&format!("(0-{max}; 0: none)")), "{out}");
    let over = (max + 1).to_string();
    let (code, _, err) = run(&["cruise", STATIONS, "--monte-carlo", &over]);
    assert_eq!(code, 2);
    assert!(err.contains(&format!("from 0 to {max}")), "{err}");
}

#[test]
fn json_numbers_carry_no_float_noise() {
    let (_, out, _) = run(&[
        "cruise",
        STATIONS,
        "--monte-carlo",
        "200",
        "--format",
        "json",
    ]);
    // No number has more decimals than the finest quantity (degrees, to 6).
    let mut digits = 0;
    let mut after_point = false;
    for ch in out.chars() {
        if ch == '.' {
            after_point = true;
            digits = 0;
        } else if ch.is_ascii_digit() && after_point {
            digits += 1;
            assert!(digits <= 6, "a number with more than 6 decimals in {out}");
        } else {
            after_point = false;
        }
    }
    let v: Value = serde_json::from_str(&out).unwrap();
    let margin = &v["stations"][0]["deck_checks"][0]["margin"];
    assert_eq!(
        margin
            .to_string()
            .split('.')
            .nth(1)
            .map_or(0, str::len)
            .min(1),
        1
    );
    assert!(!margin.to_string().contains("99999"), "{margin}");
}
