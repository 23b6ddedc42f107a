//! Positions for the bridge: the live JSON's latitudes and longitudes against the truth of
//! synthetic whole dives (the generator knows where the lander really landed and surfaced),
//! null when the feed gives no geographic position, and the text's degrees and minutes.

mod common;

use lander::geo::LatLon;
use lander::live::session::{FixRecord, Session};
use lander::live::synth::{DivePlan, Plan, whole_dive};

/// Share of the fixes within `limit_m`, and the 90th percentile of the misses, m.
fn share_within(misses: &[f64], limit_m: f64) -> (f64, f64) {
    let mut sorted = misses.to_vec();
    sorted.sort_by(f64::total_cmp);
    let p90 = sorted
        .get((0.9 * sorted.len() as f64).ceil() as usize - 1)
        .copied()
        .unwrap_or(f64::NAN);
    let within = misses.iter().filter(|m| **m <= limit_m).count();
    (within as f64 / misses.len().max(1) as f64, p90)
}

/// The lander's JSON records of the feed of `plan`, through the library's session.
fn records(plan: &DivePlan) -> Vec<FixRecord> {
    let m = lander::mission::embedded();
    let feed = whole_dive(&m, plan).expect("dives");
    let mut s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    feed.lines()
        .filter_map(|l| s.line(l.as_bytes()).map(|r| s.record(&r)))
        .filter(|r| r.beacon == plan.beacon)
        .collect()
}

/// Where the lander of `plan` really landed and surfaced, and the leg times (landing,
/// lift-off, surfacing), s since the drop: the generator drifts it with the current only
/// while it moves through the water, from the ship's position at the drop.
fn truth(plan: &DivePlan) -> (LatLon, LatLon, f64, f64, f64) {
    let m = lander::mission::embedded();
    let tl = plan.timeline(&m).expect("dives");
    let (lat0, lon0) = plan.base.ship_start_deg;
    let origin = LatLon::new(lat0, lon0).expect("a position");
    let (ce, cn) = plan.base.current_m_s;
    let liftoff = tl.liftoff_s.expect("fires");
    let surfacing = tl.surfacing_s.expect("surfaces");
    let moving = tl.landing_s + (surfacing - liftoff);
    (
        origin.offset_m(ce * tl.landing_s, cn * tl.landing_s),
        origin.offset_m(ce * moving, cn * moving),
        tl.landing_s,
        liftoff,
        surfacing,
    )
}

/// The miss of a record's position `(lat, lon)` from `truth`, m; infinite when not given.
fn miss(lat: Option<f64>, lon: Option<f64>, truth: LatLon) -> f64 {
    match (lat, lon) {
        (Some(a), Some(o)) => LatLon::new(a, o).expect("valid").distance_m(truth),
        _ => f64::INFINITY,
    }
}

/// Checks the landing and surfacing predictions of `plan`'s dive after 40 % of each leg:
/// 90 % of the fixes within 100 m of the truth. Returns the shares and 90th percentiles.
fn check_dive(name: &str, plan: &DivePlan) -> [(f64, f64); 2] {
    let (landed, surfaced, landing_s, liftoff_s, surfacing_s) = truth(plan);
    let recs = records(plan);
    let t = |r: &FixRecord| r.t_s.unwrap_or(f64::NAN);
    let descent: Vec<f64> = recs
        .iter()
        .filter(|r| t(r) >= 0.4 * landing_s && t(r) <= landing_s)
        .map(|r| {
            miss(
                r.position.landing_latitude_deg,
                r.position.landing_longitude_deg,
                landed,
            )
        })
        .collect();
    let ascent_from = liftoff_s + 0.4 * (surfacing_s - liftoff_s);
    let ascent: Vec<f64> = recs
        .iter()
        .filter(|r| t(r) >= ascent_from && t(r) <= surfacing_s)
        .map(|r| {
            miss(
                r.position.surface_latitude_deg,
                r.position.surface_longitude_deg,
                surfaced,
            )
        })
        .collect();
    assert!(
        descent.len() > 100 && ascent.len() > 50,
        "{name}: too few fixes"
    );
    let shares = [share_within(&descent, 100.0), share_within(&ascent, 100.0)];
    eprintln!(
        "{name}: landing point within 100 m at {:.1} % of the fixes after 40 % of the descent \
         (p90 {:.0} m); surfacing point at {:.1} % after 40 % of the ascent (p90 {:.0} m)",
        100.0 * shares[0].0,
        shares[0].1,
        100.0 * shares[1].0,
        shares[1].1
    );
    shares
}

#[test]
fn live_positions_are_within_100_m_of_where_the_lander_landed_and_surfaced() {
    let shipped = DivePlan::shipped();
    let other = DivePlan {
        base: Plan {
            current_m_s: (-0.06, 0.02),
            ship_m_s: (0.08, -0.03),
            ship_start_deg: (-6.29, -131.9),
            seed: 77,
            ..shipped.base
        },
        rosette: None,
        ..shipped
    };
    for (name, plan) in [("shipped whole dive", shipped), ("south-west dive", other)] {
        let [landing, surfacing] = check_dive(name, &plan);
        assert!(landing.0 >= 0.9, "{name}: landing {landing:?}");
        assert!(surfacing.0 >= 0.9, "{name}: surfacing {surfacing:?}");
    }
}

#[test]
fn each_fix_gives_the_lander_in_degrees_consistent_with_its_metres() {
    let plan = DivePlan::shipped();
    let (lat0, lon0) = plan.base.ship_start_deg;
    let origin = LatLon::new(lat0, lon0).expect("a position");
    let recs = records(&plan);
    let placed: Vec<_> = recs.iter().filter(|r| r.east_m.is_some()).collect();
    assert!(placed.len() > 500, "{}", placed.len());
    for r in placed {
        let p = &r.position;
        assert_eq!(
            (p.drop_latitude_deg, p.drop_longitude_deg),
            (Some(lat0), Some(lon0))
        );
        let at = LatLon::new(p.latitude_deg.expect("lat"), p.longitude_deg.expect("lon"))
            .expect("valid");
        let (e, n) = origin.en_of(at);
        // Rounded to 1e-7 degrees: within 2 cm of the metres.
        assert!(
            (e - r.east_m.unwrap()).abs() < 0.02 && (n - r.north_m.unwrap()).abs() < 0.02,
            "{e} {n} vs {r:?}"
        );
    }
}

#[test]
fn without_the_ships_gps_the_degrees_are_null_and_the_text_gives_degrees_and_minutes() {
    // The 2021 log is depths and times only: no position in degrees anywhere.
    let (code, out, err) = common::run(&[
        "live",
        "--speed",
        "0",
        "--format",
        "json",
        "--replay",
        "assets/logs/sea-trial-2021.csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert!(lines.len() > 5);
    for key in [
        "latitude_deg",
        "longitude_deg",
        "landing_latitude_deg",
        "surface_longitude_deg",
        "drop_latitude_deg",
    ] {
        assert!(lines.iter().all(|v| v[key].is_null()), "{key}");
        assert!(lines.iter().all(|v| v.get(key).is_some()), "{key} missing");
    }
    // The shipped whole dive in text: the surfacing line in degrees and minutes.
    let (code, out, err) = common::run(&[
        "live",
        "--speed",
        "0",
        "--format",
        "text",
        "--replay",
        "assets/live/whole-dive.nmea",
    ]);
    assert_eq!(code, 0, "{err}");
    let line = out
        .lines()
        .find(|l| l.starts_with("  surfacing point "))
        .unwrap_or_else(|| panic!("no surfacing point line:\n{out}"));
    let dm = line.trim_start_matches("  surfacing point ").trim();
    let (lat, lon) = dm.split_once(' ').expect("two coordinates");
    let lat = lander::geo::parse_dm(lat, lander::geo::Axis::Latitude).expect("latitude");
    let lon = lander::geo::parse_dm(lon, lander::geo::Axis::Longitude).expect("longitude");
    let (_, surfaced, ..) = truth(&DivePlan::shipped());
    let at = LatLon::new(lat, lon).expect("valid");
    assert!(at.distance_m(surfaced) < 100.0, "{line}");
    assert!(line.chars().count() <= 80, "{line}");
    for want in [
        "\n  drop point      16°57.600'N 134°50.400'E\n",
        "\n  landing point   16°57.704'N 134°50.546'E\n",
    ] {
        assert!(out.contains(want), "{want} not in {out}");
    }
}

/// The screen of `v` at `w`×`h`, one string per row.
fn draw(v: &lander::tui::live::LiveView, w: u16, h: u16) -> Vec<String> {
    use ratatui::{Terminal, backend::TestBackend};
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("terminal");
    t.draw(|f| lander::tui::live::view::render(f, v))
        .expect("draws");
    let buf = t.backend().buffer().clone();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol().to_string()).collect())
        .collect()
}

#[test]
fn the_live_view_shows_the_landing_and_surfacing_points_in_degrees_at_80x24() {
    let m = lander::mission::embedded();
    let plan = DivePlan::shipped();
    let feed = whole_dive(&m, &plan).expect("dives");
    let s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let spec = lander::live::source::SourceSpec::Replay {
        paths: vec!["whole-dive.nmea".into()],
        speed: 0.0,
    };
    let mut v = lander::tui::live::LiveView::new(s, &[spec], false);
    let (_, _, _, liftoff_s, surfacing_s) = truth(&plan);
    let mut lines = feed.lines();
    // Half-way up: the most lines the side pane ever holds.
    for l in lines.by_ref() {
        v.line(l.as_bytes());
        if v.session
            .track()
            .now_s()
            .is_some_and(|t| t > 0.5 * (liftoff_s + surfacing_s))
        {
            break;
        }
    }
    v.last_fix_age_s = Some(0.0);
    let e = v.session.estimator().estimate().clone();
    let origin = v
        .session
        .track()
        .origin()
        .expect("the ship's GPS at the drop");
    let landing = lander::geo::format_dm(
        origin.offset_m(e.landing_east_m.unwrap(), e.landing_north_m.unwrap()),
    );
    let up = lander::geo::format_dm(
        origin.offset_m(e.surface_east_m.unwrap(), e.surface_north_m.unwrap()),
    );
    let screen = draw(&v, 80, 24);
    let text = screen.join("\n");
    for want in [landing.as_str(), up.as_str(), "up at E", "lands E", "Feed"] {
        assert!(text.contains(want), "{want} missing:\n{text}");
    }
    assert!(screen.iter().all(|r| r.chars().count() == 80));
    // At the end, surfaced: the surfacing point still in degrees and minutes.
    for l in lines {
        v.line(l.as_bytes());
    }
    let e = v.session.estimator().estimate().clone();
    let up = lander::geo::format_dm(
        origin.offset_m(e.surface_east_m.unwrap(), e.surface_north_m.unwrap()),
    );
    let text = draw(&v, 80, 24).join("\n");
    assert!(text.contains("surfaced") && text.contains(&up), "{text}");
}

#[test]
fn the_sheet_gives_the_drop_landing_and_surfacing_points_in_degrees_and_minutes() {
    let mission = "missions/western-pacific-2021-seawater.toml";
    let run = |format: &str| {
        let (code, out, err) = common::run(&[
            "report",
            mission,
            "--format",
            format,
            "--monte-carlo",
            "0",
            "--drop",
            "-6.29008,-131.90778",
        ]);
        assert_eq!(code, 0, "{err}");
        out
    };
    let md = run("md");
    let drop = LatLon::new(-6.29008, -131.90778).unwrap();
    assert!(
        md.contains("- Drop point (planned): 6°17.405'S 131°54.467'W."),
        "{md}"
    );
    assert!(md.contains("Drop position (planned 6°17.405'S 131°54.467'W)"));
    // Each point's degrees and minutes agree with its distance and bearing from the drop.
    for prefix in ["- Landing point: ", "- Surfacing point: "] {
        let line = md
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no {prefix} line"));
        let (words, dm) = line.rsplit_once(": ").expect("a position after the metres");
        let dm = dm.trim_end_matches('.');
        let (lat, lon) = dm.split_once(' ').expect("two coordinates");
        let at = LatLon::new(
            lander::geo::parse_dm(lat, lander::geo::Axis::Latitude).expect("lat"),
            lander::geo::parse_dm(lon, lander::geo::Axis::Longitude).expect("lon"),
        )
        .unwrap();
        // "N m, B° from the drop point": the landing line says it first, the surfacing line
        // in brackets.
        let from_drop = words
            .rsplit_once('(')
            .map_or(words.trim_start_matches(prefix), |(_, b)| b);
        let metres: f64 = from_drop
            .split(" m")
            .next()
            .and_then(|m| m.trim().parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        let bearing: f64 = from_drop
            .split("bearing ")
            .nth(1)
            .or_else(|| from_drop.split(", ").nth(1))
            .and_then(|b| b.split('°').next())
            .and_then(|b| b.trim().parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        // Three decimals of a minute are 1.85 m; the metres are rounded to 1 m.
        assert!((drop.distance_m(at) - metres).abs() < 3.0, "{line}");
        assert!((drop.bearing_deg(at) - bearing).abs() < 1.0, "{line}");
    }
    // The manual's excerpt of this very page is what it says.
    let manual = std::fs::read_to_string("docs/src/sheet.md").expect("the sheet chapter");
    let shown = manual
        .split("```text\n- Drop point (planned)")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .map(|rest| format!("- Drop point (planned){rest}"))
        .expect("the manual shows the sheet's position lines");
    for line in shown.lines() {
        assert!(
            md.lines().any(|l| l == line),
            "manual: `{line}` not on the sheet"
        );
    }
    let html = run("html");
    assert!(html.contains("Drop point (planned): 6°17.405&#39;S 131°54.467&#39;W."));
    // Without --drop the sheet has no degrees; a bad one is refused with the range.
    let (code, out, _) = common::run(&["report", mission, "--format", "md", "--monte-carlo", "0"]);
    assert_eq!(code, 0);
    assert!(!out.contains("Drop point (planned)") && !out.contains("°S"));
    let (code, _, err) = common::run(&["report", "--drop", "12.5,190", "--monte-carlo", "0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--drop") && err.contains("-180 to 180"),
        "{err}"
    );
}
