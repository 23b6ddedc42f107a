//! `lander live` on a deck box's ranges with a relocation survey on the seabed (the generator
//! in `lander::live::relocate::synth`): the landing point from the ranges, depths on the way up
//! from it, the surfacing point and time, and a feed that starts with the lander already down.

use lander::live::relocate::synth::{self, RangingDive, RangingFeed};
use lander::live::sentence::Sentence;
use lander::live::session::{FixRecord, Session, Summary};
use lander::live::state::State;

/// Every line of `feed` through a session (`drop_utc_s` as `--drop-time`): the fix records and
/// the summary.
fn replay(feed: &RangingFeed, drop_utc_s: Option<f64>) -> (Vec<FixRecord>, Summary) {
    let (records, summary, _) = replay_states(feed, drop_utc_s);
    (records, summary)
}

/// As [`replay`], with the state after every `RNG:` line too.
fn replay_states(
    feed: &RangingFeed,
    drop_utc_s: Option<f64>,
) -> (Vec<FixRecord>, Summary, Vec<State>) {
    let m = &feed.mission;
    let mut s = Session::new(m, &m.design, m.site.depth_m, drop_utc_s).expect("lands");
    let mut records = Vec::new();
    let mut states = Vec::new();
    for line in feed.text.lines() {
        let report = s.line(line.as_bytes());
        if line.contains("RNG:") {
            states.push(s.estimator().state());
        }
        if let Some(r) = report {
            records.push(s.record(&r));
        }
    }
    (records, s.summary(), states)
}

fn generated(spec: &RangingDive) -> RangingFeed {
    synth::generate(&lander::mission::embedded(), spec).expect("the example dive rises")
}

#[test]
fn a_whole_dive_is_located_on_the_seabed_and_brought_home() {
    let feed = generated(&RangingDive::example());
    let truth = &feed.truth;
    let (records, summary, ranges) = replay_states(&feed, None);
    // The landing point from the ranges, within 10 m.
    let landing = summary.position.landing().expect("a landing point");
    let miss = landing.distance_m(truth.landing);
    assert!(miss < 10.0, "landing {miss:.1} m from the truth");
    assert!(summary.placement.located_ellipse95.is_some());
    // The surfacing point within 150 m at 90 % of the fixes after 40 % of the ascent.
    let from = truth.liftoff_s + 0.4 * (truth.surfacing_s - truth.liftoff_s);
    let late: Vec<&FixRecord> = records
        .iter()
        .filter(|r| r.t_s.is_some_and(|t| t >= from && t <= truth.surfacing_s))
        .collect();
    assert!(late.len() >= 20, "{} fixes late in the ascent", late.len());
    let near = late
        .iter()
        .filter(|r| {
            r.position
                .surface()
                .is_some_and(|p| p.distance_m(truth.surface) < 150.0)
        })
        .count();
    eprintln!(
        "landing {miss:.1} m off; surfacing point within 150 m at {near} of {} fixes",
        late.len()
    );
    assert!(
        near * 10 >= late.len() * 9,
        "{near} of {} within 150 m",
        late.len()
    );
    // Surfaced, within 3 minutes of the truth, declared no later than 3 minutes after it.
    assert_eq!(summary.state, State::Surfaced, "{:?}", summary.counts);
    let t = summary.estimate.eta_surface_s.expect("a surfacing time");
    assert!(
        (t - truth.surfacing_s).abs() < 180.0,
        "surfaced at {t:.0} s, truly {:.0} s",
        truth.surfacing_s
    );
    // The feed's clock at the line that first says surfaced (a no-reply has no fix time).
    let declared_tod = feed
        .text
        .lines()
        .filter_map(|l| match lander::live::sentence::parse(l.as_bytes()) {
            Ok(Sentence::Range(r)) => Some(r.time_of_day_s),
            _ => None,
        })
        .zip(ranges.iter())
        .find(|(_, state)| **state == State::Surfaced)
        .map(|(tod, _)| tod)
        .expect("a reply line says surfaced");
    let declared = (declared_tod - truth.drop_utc_s).rem_euclid(86_400.0);
    eprintln!(
        "surfaced at {t:.0} s (declared at {declared:.0} s), truly at {:.0} s; lift-off {:?} s (truly {:.0} s), ascent scale {:?}",
        truth.surfacing_s,
        summary.estimate.liftoff_t_s,
        truth.liftoff_s,
        summary.estimate.ascent_scale
    );
    assert!(
        declared - truth.surfacing_s < 180.0 && declared >= t,
        "declared at {declared:.0} s"
    );
    // Every record names where it landed once it is located.
    let located = records
        .iter()
        .position(|r| r.placement.located_replies.is_some())
        .expect("located");
    assert!(
        records[located..]
            .iter()
            .all(|r| r.position.landing_latitude_deg.is_some())
    );
}

#[test]
fn a_feed_that_starts_on_the_seabed_is_landed_and_located() {
    let mut spec = RangingDive::example();
    let full = generated(&spec);
    // The view started during the survey: no descent, no drop time.
    spec.feed_from_s = full.truth.landing_s + spec.survey_after_landing_s + 300.0;
    let feed = generated(&spec);
    let (records, summary) = replay(&feed, None);
    assert!(
        records.iter().any(|r| r.state == State::Landed),
        "landed at some point"
    );
    let landing = summary.position.landing().expect("a landing point");
    assert!(landing.distance_m(feed.truth.landing) < 10.0);
    assert!(summary.drop_utc.is_some(), "a drop time is implied");
    // With --drop-time the drop is the one given, and the lander is landed too.
    let (records, summary) = replay(&feed, Some(feed.truth.drop_utc_s));
    assert!(records.iter().any(|r| r.state == State::Landed));
    let landing = summary.position.landing().expect("a landing point");
    assert!(landing.distance_m(feed.truth.landing) < 10.0);
    assert_eq!(
        summary.drop_utc.as_deref(),
        Some(lander::live::session::format_utc(feed.truth.drop_utc_s).as_str())
    );
}

#[test]
fn a_relocation_survey_replayed_as_ranges_is_a_landed_lander() {
    use lander::locate::synth::{self as survey_synth, SurveySpec};
    let spec = SurveySpec::example();
    let text = survey_synth::to_recording(&survey_synth::generate(&spec));
    let mut m = lander::mission::embedded();
    m.site.depth_m = 4800.0;
    let mut s = Session::new(&m, &m.design, m.site.depth_m, None).expect("lands");
    let mut waiting = 0;
    let mut last = None;
    for line in text.lines() {
        if let Some(r) = s.line(line.as_bytes()) {
            waiting += usize::from(r.before_drop);
            last = Some(r.state);
        }
    }
    assert_eq!(last, Some(State::Landed));
    let summary = s.summary();
    let landing = summary.position.landing().expect("located");
    assert!(landing.distance_m(spec.lander()) < 10.0);
    assert!(
        waiting < s.counts().ranges as usize / 2,
        "{waiting} before the drop"
    );
}
