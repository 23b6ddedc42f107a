//! Relocation from ranges: the survey parsers, the solver on generated surveys with real noise
//! (position, depth and sound speed recovered; the same survey as a deck-box recording; a
//! straight line and one side honest), the survey plan and its GPX route, and the command.

use assert_cmd::Command;
use lander::geo::{LatLon, M_PER_NM};
use lander::locate::plan;
use lander::locate::solve::{self, Settings};
use lander::locate::survey::{self, Layout};
use lander::locate::synth::{self, Pattern, SurveySpec};

/// The solver's settings for a generated survey (TAT and prior as a ship would give them).
fn settings() -> Settings {
    Settings {
        tat_ms: 13.0,
        sound_speed_m_s: 1500.0,
        bootstrap: 300,
        seed: 1,
        drop: None,
        depth_m: None,
        ship_motion: false,
    }
}

/// Horizontal distance between two fixes, m.
fn apart_m(a: LatLon, b: LatLon) -> f64 {
    a.distance_m(b)
}

#[test]
fn generated_surveys_are_located_in_both_layouts() {
    for seed in [1, 2, 3, 4] {
        let spec = SurveySpec {
            seed,
            lander_en_m: (-290.0 + 40.0 * seed as f64, -170.0 + 25.0 * seed as f64),
            ..SurveySpec::example()
        };
        let syn = synth::generate(&spec);
        let truth = spec.lander();
        for (layout, text) in [
            (Layout::Sio, synth::to_sio(&syn)),
            (Layout::Whoi, synth::to_whoi(&syn)),
        ] {
            assert_eq!(survey::detect(&text), Some(layout));
            let s = match layout {
                Layout::Sio => survey::parse_sio(&text).unwrap(),
                _ => survey::parse_whoi(&text).unwrap(),
            };
            assert_eq!(s.station, "SYN01");
            let sol = solve::locate(&s, &settings()).unwrap();
            let off = apart_m(sol.position, truth);
            assert!(off < 5.0, "seed {seed} {layout:?}: {off:.1} m off");
            assert!((sol.depth_m - spec.depth_m).abs() < 20.0, "{}", sol.depth_m);
            assert!(
                (sol.sound_speed_m_s - spec.sound_speed_m_s).abs() < 4.0,
                "{}",
                sol.sound_speed_m_s
            );
            assert!(sol.rms_ms < 4.0, "rms {}", sol.rms_ms);
            assert!(sol.removed.multipath > 0, "{:?}", sol.removed);
            assert!(sol.ellipse95.semi_major_m < 15.0);
            assert!(sol.warnings.is_empty(), "{:?}", sol.warnings);
        }
    }
}

#[test]
fn the_ship_moving_during_the_travel_time_is_modelled_on_request() {
    let spec = SurveySpec::example();
    let s = survey::parse_sio(&synth::to_sio(&synth::generate(&spec))).unwrap();
    let still = solve::locate(&s, &settings()).unwrap();
    let moving = solve::locate(
        &s,
        &Settings {
            ship_motion: true,
            ..settings()
        },
    )
    .unwrap();
    // The generator's replies come back to where the ship has moved: modelling it fits them
    // better.
    assert!(
        moving.rms_ms < still.rms_ms * 0.8,
        "{} vs {}",
        moving.rms_ms,
        still.rms_ms
    );
    assert!(apart_m(moving.position, spec.lander()) < 5.0);
}

#[test]
fn a_deck_box_recording_locates_where_the_survey_file_does() {
    let spec = SurveySpec::example();
    let syn = synth::generate(&spec);
    let from_file = solve::locate(
        &survey::parse_sio(&synth::to_sio(&syn)).unwrap(),
        &settings(),
    )
    .unwrap();
    let with_drop = Settings {
        drop: Some(spec.drop),
        ..settings()
    };
    // One recording with both streams, and the deck box and GPS as two files merged by time.
    let one = survey::recording_events(&synth::to_recording(&syn)).unwrap();
    let (deck, gps) = synth::to_recordings(&syn);
    let two = [
        survey::recording_events(&deck).unwrap(),
        survey::recording_events(&gps).unwrap(),
    ];
    for files in [vec![one], two.to_vec()] {
        let surveys = survey::merge_recording(&files).unwrap();
        assert_eq!(surveys.len(), 1);
        assert_eq!(surveys[0].station, "RNG12.00");
        let sol = solve::locate(&surveys[0], &with_drop).unwrap();
        let d = apart_m(sol.position, from_file.position);
        assert!(d < 2.0, "{d:.2} m from the survey file's fix");
        assert!((sol.depth_m - from_file.depth_m).abs() < 2.0);
        assert_eq!(sol.removed.no_reply, from_file.removed.no_reply);
    }
}

#[test]
fn eight_pings_along_a_straight_line_are_not_a_confident_fix() {
    for offset_m in [500.0, -290.0, 0.0] {
        let spec = SurveySpec {
            pattern: Pattern::Line {
                length_m: 3000.0,
                offset_m,
            },
            ping_interval_s: 100,
            no_reply_fraction: 0.0,
            multipath_fraction: 0.0,
            ..SurveySpec::example()
        };
        let s = survey::parse_sio(&synth::to_sio(&synth::generate(&spec))).unwrap();
        assert_eq!(s.pings.len(), 8);
        match solve::locate(&s, &settings()) {
            Ok(sol) => {
                assert!(
                    sol.warnings.iter().any(|w| w.contains("straight line")),
                    "{:?}",
                    sol.warnings
                );
                assert!(sol.ellipse95.semi_major_m >= 50.0, "{:?}", sol.ellipse95);
            }
            Err(e) => assert!(e.to_string().contains("replies"), "{e}"),
        }
    }
}

#[test]
fn replies_from_one_side_say_so_and_widen_the_ellipse() {
    let spec = SurveySpec {
        pattern: Pattern::OneSide,
        ping_interval_s: 30,
        ..SurveySpec::example()
    };
    let s = survey::parse_sio(&synth::to_sio(&synth::generate(&spec))).unwrap();
    let sol = solve::locate(&s, &settings()).unwrap();
    assert!(
        sol.warnings.iter().any(|w| w.contains("one side")),
        "{:?}",
        sol.warnings
    );
    assert!(sol.ellipse95.semi_major_m > 20.0, "{:?}", sol.ellipse95);
}

#[test]
fn too_few_replies_are_refused() {
    let spec = SurveySpec {
        ping_interval_s: 900,
        no_reply_fraction: 0.0,
        multipath_fraction: 0.0,
        ..SurveySpec::example()
    };
    let s = survey::parse_sio(&synth::to_sio(&synth::generate(&spec))).unwrap();
    assert!(s.pings.len() < solve::MIN_PINGS, "{}", s.pings.len());
    let e = solve::locate(&s, &settings()).unwrap_err();
    assert!(matches!(e, solve::LocateError::TooFewPings { .. }), "{e}");
}

#[test]
fn the_bootstrap_is_seeded() {
    let s = survey::parse_sio(&synth::to_sio(&synth::generate(&SurveySpec::example()))).unwrap();
    let a = solve::locate(&s, &settings()).unwrap();
    let b = solve::locate(&s, &settings()).unwrap();
    let c = solve::locate(
        &s,
        &Settings {
            seed: 2,
            ..settings()
        },
    )
    .unwrap();
    assert_eq!(a, b);
    assert_ne!(a.depth95_m, c.depth95_m);
}

/// The largest gap in azimuth between the route's points as seen from the site, degrees.
fn largest_gap_deg(p: &plan::SurveyPlan) -> f64 {
    let mut az: Vec<f64> = p
        .points
        .iter()
        .filter(|w| w.east_m.hypot(w.north_m) > 1.0)
        .map(|w| lander::geo::azimuth_deg(w.east_m, w.north_m))
        .collect();
    az.sort_by(f64::total_cmp);
    let mut gap = 360.0 - (az[az.len() - 1] - az[0]);
    for w in az.windows(2) {
        gap = f64::max(gap, w[1] - w[0]);
    }
    gap
}

#[test]
fn the_plan_goes_all_the_way_round_at_a_radius_that_follows_the_depth() {
    let site = LatLon::new(-6.29, -131.9).unwrap();
    for (depth_m, lo_nm, hi_nm) in [(5000.0, 0.5, 1.25), (2000.0, 0.2, 0.75)] {
        let p = plan::plan(site, depth_m);
        let far_nm = p
            .points
            .iter()
            .map(|w| site.distance_m(LatLon::new(w.latitude_deg, w.longitude_deg).unwrap()))
            .fold(0.0, f64::max)
            / M_PER_NM;
        assert!(
            (lo_nm..=hi_nm).contains(&far_nm),
            "{depth_m} m: {far_nm} NM"
        );
        assert!(largest_gap_deg(&p) <= 45.0, "{}", largest_gap_deg(&p));
        // Radial legs: the route passes over the site.
        assert!(p.points.iter().any(|w| w.east_m.hypot(w.north_m) < 1.0));
    }
    assert!(plan::radius_m(500.0) < plan::radius_m(2000.0));
    assert!(plan::radius_m(2000.0) < plan::radius_m(5000.0));
}

#[test]
fn the_plan_is_a_gpx_route_that_parses_back() {
    use quick_xml::Reader;
    use quick_xml::events::Event;
    let site = LatLon::new(16.96, 134.84).unwrap();
    let p = plan::plan(site, 5000.0);
    let text = plan::gpx(&p, "survey <ST01> & co");
    assert!(
        text.contains("<name>survey &lt;ST01&gt; &amp; co</name>"),
        "{text}"
    );
    let mut reader = Reader::from_str(&text);
    let (mut in_rte, mut points, mut names) = (false, Vec::new(), Vec::new());
    let mut path: Vec<String> = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                if name == "gpx" {
                    let v = e.try_get_attribute("version").unwrap().unwrap();
                    assert_eq!(v.value.as_ref(), b"1.1");
                }
                if name == "rte" {
                    in_rte = true;
                }
                if name == "rtept" {
                    let num = |k: &str| -> f64 {
                        let a = e.try_get_attribute(k).unwrap().unwrap();
                        std::str::from_utf8(&a.value).unwrap().parse().unwrap()
                    };
                    points.push((num("lat"), num("lon")));
                }
                path.push(name);
            }
            Event::Text(t) if path.ends_with(&["rtept".to_string(), "name".to_string()]) => {
                names.push(t.decode().unwrap().into_owned());
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(in_rte);
    assert_eq!(points.len(), p.points.len());
    assert_eq!(names.first().map(String::as_str), Some("C000"));
    assert!(names.contains(&"SITE".to_string()));
    for ((lat, lon), w) in points.iter().zip(&p.points) {
        assert!((lat - w.latitude_deg).abs() < 1e-6 && (lon - w.longitude_deg).abs() < 1e-6);
    }
}

#[test]
fn bad_survey_lines_name_their_line_and_the_allowed_range() {
    let sio = "Site: X\nDrop Point (Latitude):  -6.29\nDrop Point (Longitude): -131.9\n\
               ==========\n 6372 msec. Lat: 6 17.5082 S  Lon: 131 54.2578 W  Alt: 1 Time(UTC): 2018:110:21:16:00\n\
               0 msec. Lat: 6 17.5082 S  Lon: 131 54.2578 W  Alt: 1 Time(UTC): 2018:110:21:16:00\n";
    let e = survey::parse_sio(sio).unwrap_err();
    assert_eq!(e.line, 6);
    assert!(e.to_string().contains("above 0"), "{e}");
    let neg = sio.replace("\n0 msec", "\n-5 msec");
    assert!(
        survey::parse_sio(&neg)
            .unwrap_err()
            .to_string()
            .contains("line 6")
    );
    let garbled = sio.replace("\n0 msec. Lat", "\n6372 msec. Lot");
    let e = survey::parse_sio(&garbled).unwrap_err();
    assert_eq!(e.line, 6, "{e}");
    let bad_drop = sio.replace("-6.29", "-96.29");
    let e = survey::parse_sio(&bad_drop).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(e.to_string().contains("-90 to 90"), "{e}");
    let whoi = "# Drop-Point Latitude:  01 35.6114 N\n\
                2023-04-06 05:10:05,  2329,  3106, 01 35.6648 N, 091 48.5082 W, 05:10:03.00, 84.1\n\
                2023-04-06 05:10:25,  2329,  3106, 01 75.6648 N, 091 48.5082 W, 05:10:23.00, 84.1\n";
    let e = survey::parse_whoi(whoi).unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.to_string().contains("0 to 60"), "{e}");
    let rec = "$GPGGA,211600.00,0616.55671,S,13154.00022,W,1,12,0.8,14.2,M,0.0,M,,*68\n\
               2026-04-20 21:16:06.7 RNG: TX = 12.00 RX = 12.00 TIME = -1\n";
    let e = survey::recording_events(rec).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(e.to_string().contains("(0, 30] s"), "{e}");
}

#[test]
fn operator_rejected_whoi_pings_are_counted_not_used() {
    let syn = synth::generate(&SurveySpec::example());
    let text = synth::to_whoi(&syn);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let first_ping = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    lines[first_ping].push_str(" *");
    let s = survey::parse_whoi(&lines.join("\n")).unwrap();
    let sol = solve::locate(&s, &settings()).unwrap();
    assert_eq!(sol.removed.operator, 1);
}

/// `lander` with arguments.
fn lander() -> Command {
    Command::cargo_bin("lander").unwrap()
}

#[test]
fn the_command_gives_the_listed_json_keys_per_survey() {
    let dir = tempfile::tempdir().unwrap();
    let syn = synth::generate(&SurveySpec::example());
    let a = dir.path().join("a.txt");
    let b = dir.path().join("b.txt");
    std::fs::write(&a, synth::to_sio(&syn)).unwrap();
    std::fs::write(&b, synth::to_whoi(&syn)).unwrap();
    let out = lander()
        .args(["locate", "--format", "json", "--bootstrap", "100"])
        .arg(&a)
        .arg(&b)
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for v in &lines {
        for key in [
            "station",
            "latitude_deg",
            "longitude_deg",
            "depth_m",
            "sound_speed_m_s",
            "tat_ms",
            "east_m",
            "north_m",
            "drift_m",
            "drift_azimuth_deg",
            "rms_ms",
            "pings_used",
            "pings_removed",
            "depth95_m",
            "warnings",
        ] {
            assert!(v.get(key).is_some(), "{key} missing in {v}");
        }
        for key in ["semi_major_m", "semi_minor_m", "azimuth_deg"] {
            assert!(v["ellipse95"][key].is_number(), "{v}");
        }
        let drift = v["drift_m"].as_f64().unwrap();
        assert!((drift - 290f64.hypot(170.0)).abs() < 6.0, "{drift}");
        let az = v["drift_azimuth_deg"].as_f64().unwrap();
        assert!(
            (az - lander::geo::azimuth_deg(-290.0, -170.0)).abs() < 2.0,
            "{az}"
        );
    }
}

#[test]
fn the_command_refuses_bad_values_and_unfixable_surveys() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("s.txt");
    let spec = SurveySpec {
        ping_interval_s: 900,
        no_reply_fraction: 0.0,
        multipath_fraction: 0.0,
        ..SurveySpec::example()
    };
    std::fs::write(&f, synth::to_sio(&synth::generate(&spec))).unwrap();
    let out = lander().arg("locate").arg(&f).assert().code(1);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("lander: error:") && err.contains("at least 5"),
        "{err}"
    );
    let out = lander()
        .arg("locate")
        .arg(&f)
        .args(["--drop", "95,10"])
        .assert()
        .code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(err.contains("-90 to 90"), "{err}");
    lander()
        .arg("locate")
        .arg(&f)
        .args(["--sound-speed", "900"])
        .assert()
        .code(2);
    let junk = dir.path().join("junk.txt");
    std::fs::write(&junk, "hello\nworld\n").unwrap();
    let out = lander().arg("locate").arg(&junk).assert().code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("junk.txt") && err.contains("not a survey"),
        "{err}"
    );
}

#[test]
fn the_plan_command_writes_a_gpx_file_where_told() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("survey.gpx");
    lander()
        .args([
            "locate",
            "--plan",
            "--at",
            "-6.29,-131.9",
            "--depth",
            "4800",
        ])
        .args(["--format", "gpx", "--out"])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("<?xml") && text.contains("<rtept lat=\"-6.27"),
        "{text}"
    );
    let o = lander()
        .args(["locate", "--plan", "--at", "-6.29,-131.9"])
        .assert()
        .code(2);
    let err = String::from_utf8(o.get_output().stderr.clone()).unwrap();
    assert!(err.contains("--depth"), "{err}");
}

#[test]
fn shipped_surveys_are_current() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/locate");
    let plan = synth::generate(&SurveySpec::example());
    let line = synth::generate(&SurveySpec {
        pattern: Pattern::Line {
            length_m: 3000.0,
            offset_m: 500.0,
        },
        ping_interval_s: 100,
        no_reply_fraction: 0.0,
        multipath_fraction: 0.0,
        ..SurveySpec::example()
    });
    let (deck, gps) = synth::to_recordings(&plan);
    for (name, want) in [
        ("syn01-sio.txt", synth::to_sio(&plan)),
        ("syn01-whoi.txt", synth::to_whoi(&plan)),
        ("syn01-deckbox.log", deck),
        ("syn01-gga.nmea", gps),
        ("syn01-line-sio.txt", synth::to_sio(&line)),
    ] {
        let path = root.join(name);
        if std::env::var_os("LANDER_REGENERATE").is_some_and(|v| v == "1") {
            std::fs::write(&path, &want).unwrap();
        }
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            have == want,
            "assets/locate/{name} is stale: LANDER_REGENERATE=1 cargo test --test locate shipped_surveys_are_current"
        );
    }
}
