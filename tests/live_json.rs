//! The live JSON records are built from the estimator's own `Estimate`: the keys stay the
//! ones the records had when they repeated its fields one by one, and the record's estimate is
//! the estimator's, field for field.

mod common;

use std::collections::BTreeSet;

/// The keys of a fix record before its estimate was built from the estimator's type.
const FIX_KEYS: [&str; 45] = [
    "accepted",
    "alarms",
    "ascent_scale",
    "beacon",
    "before_drop",
    "depth_m",
    "drag_scale",
    "drag_scale_sd",
    "drop_latitude_deg",
    "drop_longitude_deg",
    "east_m",
    "ellipse",
    "eta_p5_s",
    "eta_p95_s",
    "eta_s",
    "eta_surface_p5_s",
    "eta_surface_p95_s",
    "eta_surface_s",
    "eta_surface_utc",
    "eta_utc",
    "fitted",
    "landing_east_m",
    "landing_latitude_deg",
    "landing_longitude_deg",
    "landing_north_m",
    "landing_velocity_m_s",
    "latitude_deg",
    "liftoff_t_s",
    "longitude_deg",
    "north_m",
    "rejected_because",
    "rejected_word",
    "release_cmd_t_s",
    "role",
    "slant_range_m",
    "state",
    "subsidence_mm",
    "surface_east_m",
    "surface_ellipse",
    "surface_latitude_deg",
    "surface_longitude_deg",
    "surface_north_m",
    "t_s",
    "type",
    "utc",
];

/// The keys of the summary before.
const SUMMARY_KEYS: [&str; 39] = [
    "alarms",
    "ascent_scale",
    "beacon",
    "beacons",
    "calibrate_drag_scale",
    "calibrate_refused",
    "counts",
    "drag_scale",
    "drag_scale_sd",
    "drop_latitude_deg",
    "drop_longitude_deg",
    "drop_utc",
    "dropped_lines",
    "eta_p5_s",
    "eta_p95_s",
    "eta_s",
    "eta_surface_p5_s",
    "eta_surface_p95_s",
    "eta_surface_s",
    "lander",
    "lander_why",
    "landing_east_m",
    "landing_latitude_deg",
    "landing_longitude_deg",
    "landing_north_m",
    "latitude_deg",
    "liftoff_t_s",
    "longitude_deg",
    "record_write_errors",
    "release_cmd_t_s",
    "release_refused",
    "rms_m",
    "state",
    "surface_east_m",
    "surface_latitude_deg",
    "surface_longitude_deg",
    "surface_north_m",
    "touchdown",
    "type",
];

/// Keys the one definition adds: the estimate's fields the records did not repeat before.
const FIX_ADDED: [&str; 1] = ["rms_m"];
const SUMMARY_ADDED: [&str; 5] = [
    "ellipse",
    "fitted",
    "landing_velocity_m_s",
    "subsidence_mm",
    "surface_ellipse",
];
/// Keys of the relocation from the deck box's ranges, in every record and the summary.
const LOCATED: [&str; 6] = [
    "located",
    "located_depth_m",
    "located_ellipse95",
    "located_replies",
    "located_rms_ms",
    "located_sound_speed_m_s",
];

fn set<'a>(keys: impl IntoIterator<Item = &'a str>) -> BTreeSet<String> {
    keys.into_iter().map(str::to_string).collect()
}

#[test]
fn the_records_keep_their_keys() {
    let (code, out, err) = common::run(&[
        "live",
        "--replay",
        "assets/live/whole-dive.nmea",
        "--speed",
        "0",
        "--format",
        "json",
        "--release-at",
        "01:50:17",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    let (summary, fixes) = lines.split_last().expect("lines");
    for f in fixes {
        let keys = set(f.as_object().expect("an object").keys().map(String::as_str));
        assert_eq!(
            keys,
            set(FIX_KEYS.into_iter().chain(FIX_ADDED).chain(LOCATED)),
            "{f}"
        );
    }
    let keys = set(summary
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str));
    assert_eq!(
        keys,
        set(SUMMARY_KEYS.into_iter().chain(SUMMARY_ADDED).chain(LOCATED))
    );
}

#[test]
fn a_records_estimate_is_the_estimators() {
    let m = lander::mission::embedded();
    let mut s =
        lander::live::session::Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let text = std::fs::read_to_string("assets/live/descent-2021.nmea").expect("feed");
    let mut checked = 0;
    for line in text.lines() {
        let Some(r) = s.line(line.as_bytes()) else {
            continue;
        };
        let record = serde_json::to_value(s.record(&r)).expect("json");
        let estimate = serde_json::to_value(&r.estimate).expect("json");
        for (k, v) in estimate.as_object().expect("an object") {
            assert_eq!(&record[k], v, "{k}");
        }
        checked += usize::from(r.estimate.eta_s.is_some());
    }
    assert!(checked > 500, "{checked}");
}
