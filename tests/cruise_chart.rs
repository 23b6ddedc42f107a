//! `lander cruise --format gpx` and `--format kml`: parsed back with a GPX library (the `gpx`
//! crate's reader) and an XML reader (quick-xml), the route's points are the JSON's drop points
//! in the planned order, named by station, with the drop times when the cruise has a start;
//! every station has its waypoint and placemark; `--out` writes the file whole.

mod common;

use common::run;
use quick_xml::events::Event;
use serde_json::Value;

const FIVE: &str = "assets/cruise/western-pacific-2021-stations.csv";
const FIFTY: &str = "assets/cruise/western-pacific-50-stations.csv";
const DECK: &str = "missions/western-pacific-2021-deck.toml";

/// The shipped five stations no deeper than the current profile reaches (5500 m).
fn five_within_the_current(dir: &tempfile::TempDir) -> String {
    let text = std::fs::read_to_string(FIVE)
        .unwrap()
        .replace(",5620,", ",5400,")
        .replace(",5980,", ",5450,");
    let p = dir.path().join("five.csv");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The deck mission with the sea-water mission's current profile, so the drop points lie
/// upstream of their stations.
fn deck_with_current(dir: &tempfile::TempDir) -> String {
    let deck = std::fs::read_to_string(DECK).unwrap();
    let sea = std::fs::read_to_string("missions/western-pacific-2021-seawater.toml").unwrap();
    let a = sea.find("\n[current]\n").unwrap() + 1;
    let b = a + sea[a..].find("\n[uncertainty]").unwrap();
    let text = deck.replacen(
        "\n[uncertainty]\n",
        &format!("\n{}\n\n[uncertainty]\n", &sea[a..b]),
        1,
    );
    let p = dir.path().join("deck-current.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn output(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert!(code == 0 || code == 1, "{args:?}: {err}");
    out
}

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    serde_json::from_str(&output(&a)).unwrap()
}

/// The planned stations' drop points of the JSON, in its order: (name, lat, lon, drop_utc).
fn drops(v: &Value) -> Vec<(String, f64, f64, Option<String>)> {
    v["stations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| !s["spheres"].is_null())
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_string(),
                s["drop_latitude_deg"].as_f64().unwrap(),
                s["drop_longitude_deg"].as_f64().unwrap(),
                s["drop_utc"].as_str().map(str::to_string),
            )
        })
        .collect()
}

fn names(v: &Value) -> Vec<String> {
    v["stations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect()
}

/// Checks a GPX document against the cruise's JSON: one route of the drop points in order,
/// named, timed when the cruise has a start; a waypoint per station and per surfacing point.
fn check_gpx(text: &str, v: &Value) {
    let doc = gpx::read(text.as_bytes()).expect("a GPX library reads it");
    assert_eq!(doc.version, gpx::GpxVersion::Gpx11);
    assert_eq!(doc.routes.len(), 1);
    let want = drops(v);
    assert!(!want.is_empty());
    let route = &doc.routes[0].points;
    assert_eq!(route.len(), want.len());
    for (p, (name, lat, lon, utc)) in route.iter().zip(&want) {
        assert_eq!(p.name.as_deref(), Some(name.as_str()));
        assert!(
            (p.point().y() - lat).abs() < 1e-9,
            "{name}: {} {lat}",
            p.point().y()
        );
        assert!((p.point().x() - lon).abs() < 1e-9, "{name}");
        match (utc, p.time) {
            (Some(u), Some(t)) => {
                let t: time::OffsetDateTime = t.into();
                let minute = format!(
                    "{:04}-{:02}-{:02}T{:02}:{:02}Z",
                    t.year(),
                    u8::from(t.month()),
                    t.day(),
                    t.hour(),
                    t.minute()
                );
                // The JSON's minute is the drop time's, rounded down or to the nearest.
                let got = lander::deck::cruise::parse_utc(&minute).unwrap();
                let said = lander::deck::cruise::parse_utc(u).unwrap();
                assert!((got - said).abs() <= 60, "{name}: {minute} vs {u}");
            }
            (None, None) => {}
            other => panic!("{name}: drop time {other:?}"),
        }
    }
    for n in names(v) {
        assert!(
            doc.waypoints.iter().any(|w| w.name.as_deref() == Some(&n)),
            "no waypoint {n}"
        );
    }
    let planned = want.len();
    let surfacing = doc
        .waypoints
        .iter()
        .filter(|w| w.name.as_deref().is_some_and(|n| n.ends_with(" surfacing")))
        .count();
    assert_eq!(surfacing, planned);
}

/// A KML placemark's name and its `coordinates` text.
type Placemark = (String, String);

/// The placemarks of a KML document: (name, `coordinates` text) of each, and the route's
/// `LineString` coordinates (lat, lon). Text is gathered whole, entity references resolved.
fn kml_placemarks(text: &str) -> (Vec<Placemark>, Vec<(f64, f64)>) {
    let mut r = quick_xml::Reader::from_str(text);
    let mut path: Vec<String> = Vec::new();
    let mut marks = Vec::new();
    let mut line = Vec::new();
    let (mut name, mut coords, mut buf) = (String::new(), String::new(), String::new());
    let mut saw_kml = false;
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                if tag == "kml" {
                    saw_kml = e
                        .attributes()
                        .any(|a| a.unwrap().value.as_ref() == b"http://www.opengis.net/kml/2.2");
                }
                if tag == "Placemark" {
                    name.clear();
                    coords.clear();
                }
                buf.clear();
                path.push(tag);
            }
            Event::Text(t) => buf.push_str(&t.decode().unwrap()),
            Event::GeneralRef(g) => match g.resolve_char_ref().unwrap() {
                Some(c) => buf.push(c),
                None => buf
                    .push_str(quick_xml::escape::resolve_xml_entity(&g.decode().unwrap()).unwrap()),
            },
            Event::End(e) => {
                let n = path.len();
                match e.name().as_ref() {
                    b"Placemark" => marks.push((name.clone(), coords.clone())),
                    b"name" if n >= 2 && path[n - 2] == "Placemark" => name = buf.clone(),
                    b"coordinates" => {
                        if path.iter().any(|p| p == "LineString") {
                            line = buf
                                .split_whitespace()
                                .map(|c| {
                                    let mut it = c.split(',').map(|x| x.parse::<f64>().unwrap());
                                    let lon = it.next().unwrap();
                                    (it.next().unwrap(), lon)
                                })
                                .collect();
                        }
                        coords = buf.trim().to_string();
                    }
                    _ => {}
                }
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(saw_kml, "a KML 2.2 document");
    (marks, line)
}

fn check_kml(text: &str, v: &Value) {
    let (marks, line) = kml_placemarks(text);
    let want = drops(v);
    for s in v["stations"].as_array().unwrap() {
        let n = s["name"].as_str().unwrap();
        let c = format!(
            "{},{},0",
            s["longitude_deg"].as_f64().unwrap(),
            s["latitude_deg"].as_f64().unwrap()
        );
        assert!(
            marks.iter().any(|(m, cc)| m == n && *cc == c),
            "no placemark {n} at {c}"
        );
    }
    let dropped: Vec<&(String, String)> = marks
        .iter()
        .filter(|(m, c)| want.iter().any(|w| &w.0 == m) && !c.is_empty())
        .collect();
    assert!(dropped.len() >= want.len() * 2, "stations and drop points");
    assert!(marks.iter().any(|(m, _)| m == "Route"));
    // The route's line goes through every drop point in the planned order.
    let mut at = 0;
    for (name, lat, lon, _) in &want {
        let k = line[at..]
            .iter()
            .position(|(a, b)| (a - lat).abs() < 1e-9 && (b - lon).abs() < 1e-9)
            .unwrap_or_else(|| panic!("{name}'s drop point on the route after point {at}"));
        at += k + 1;
    }
}

#[test]
fn gpx_and_kml_of_the_shipped_cruise_read_back_as_the_plan() {
    let dir = tempfile::tempdir().unwrap();
    let current = deck_with_current(&dir);
    let five = five_within_the_current(&dir);
    for extra in [
        vec![FIVE],
        vec![
            five.as_str(),
            current.as_str(),
            "--start",
            "2021-06-01T06:30",
        ],
        vec![
            five.as_str(),
            current.as_str(),
            "--order",
            "shortest",
            "--from",
            "14.6,132.9",
            "--start",
            "2021-06-01T06:30",
        ],
        vec![FIFTY, "--order", "shortest"],
    ] {
        let mut args = vec!["cruise"];
        args.extend(&extra);
        args.extend(["--monte-carlo", "0"]);
        let v = json(&args);
        let mut g = args.clone();
        g.extend(["--format", "gpx"]);
        check_gpx(&output(&g), &v);
        let mut k = args.clone();
        k.extend(["--format", "kml"]);
        check_kml(&output(&k), &v);
    }
}

#[test]
fn with_a_current_the_route_is_the_drop_points_not_the_stations() {
    let dir = tempfile::tempdir().unwrap();
    let current = deck_with_current(&dir);
    let five = five_within_the_current(&dir);
    let args = [
        "cruise",
        five.as_str(),
        current.as_str(),
        "--monte-carlo",
        "0",
    ];
    let v = json(&args);
    let doc = gpx::read(output(&[&args[..], &["--format", "gpx"]].concat()).as_bytes()).unwrap();
    let mut moved = 0;
    for p in &doc.routes[0].points {
        let s = v["stations"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["name"].as_str() == p.name.as_deref())
            .unwrap();
        let d = lander::geo::LatLon {
            latitude_deg: p.point().y(),
            longitude_deg: p.point().x(),
        }
        .distance_m(lander::geo::LatLon {
            latitude_deg: s["latitude_deg"].as_f64().unwrap(),
            longitude_deg: s["longitude_deg"].as_f64().unwrap(),
        });
        if d > 50.0 {
            moved += 1;
        }
    }
    assert!(moved > 0, "the current puts the drop points upstream");
}

#[test]
fn out_writes_the_gpx_or_kml_whole_and_the_table_to_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    for (format, file) in [("gpx", "cruise.gpx"), ("kml", "cruise.kml")] {
        let path = dir.path().join(file);
        let p = path.to_str().unwrap();
        let (code, out, err) = run(&[
            "cruise",
            FIVE,
            "--monte-carlo",
            "0",
            "--format",
            format,
            "--out",
            p,
        ]);
        assert!(code == 0 || code == 1, "{err}");
        assert!(out.contains("Ship time:"), "{out}");
        assert!(err.contains("wrote"), "{err}");
        let text = std::fs::read_to_string(&path).unwrap();
        let v = json(&["cruise", FIVE, "--monte-carlo", "0"]);
        if format == "gpx" {
            check_gpx(&text, &v);
        } else {
            check_kml(&text, &v);
        }
        // No temporary file left beside it.
        let left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n != "cruise.gpx" && n != "cruise.kml")
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }
}

#[test]
fn station_names_with_markup_are_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("s.csv");
    std::fs::write(
        &list,
        "name,latitude,longitude,depth_m\nA<&>\"B,16.96,134.84,5133\n",
    )
    .unwrap();
    let l = list.to_str().unwrap();
    let v = json(&["cruise", l, "--monte-carlo", "0"]);
    let g = output(&["cruise", l, "--monte-carlo", "0", "--format", "gpx"]);
    check_gpx(&g, &v);
    let k = output(&["cruise", l, "--monte-carlo", "0", "--format", "kml"]);
    check_kml(&k, &v);
    assert!(k.contains("A&lt;&amp;&gt;"), "{k}");
}
