//! The live estimate believes the sea: the paper's own 2021 log (twelve fixes minutes apart)
//! with every shipped mission, and generated sparse, noisy logs of landers the mission's model
//! gets wrong.

mod common;

use lander::live::estimate::FIT_NAMES;
use lander::live::session::Session;
use lander::live::synth::sparse::{SparsePlan, sparse_log};

const LOG: &str = "assets/logs/sea-trial-2021.csv";
const MISSIONS: [&str; 4] = [
    "missions/western-pacific-2021.toml",
    "missions/western-pacific-2021-calibrated.toml",
    "missions/western-pacific-2021-seawater.toml",
    "missions/western-pacific-2021-seawater-calibrated.toml",
];
/// The 2021 lander's landing, s since the drop: 62 m below the 95-min fix (5071 m) at the
/// log's mean speed after 70 min, 96.3 min (the figure the manual quotes).
const LANDED_2021_S: f64 = 96.3 * 60.0;

fn json_lines(out: &str) -> Vec<serde_json::Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn the_2021_log_with_every_shipped_mission() {
    for mission in MISSIONS {
        let (code, out, err) = common::run(&[
            "live", mission, "--replay", LOG, "--speed", "0", "--format", "json",
        ]);
        assert_eq!(code, 0, "{mission}: {err}");
        let lines = json_lines(&out);
        let fixes: Vec<_> = lines.iter().filter(|l| l["type"] == "fix").collect();
        assert_eq!(fixes.len(), 12, "{mission}");
        let rejected = fixes.iter().filter(|f| f["accepted"] == false).count();
        assert!(rejected <= 1, "{mission}: {rejected} of 12 rejected");
        let mut mismatch_at = None;
        for f in &fixes {
            let t = f["t_s"].as_f64().expect("t");
            let eta = f["eta_s"].as_f64().expect("eta");
            let err = (eta - LANDED_2021_S).abs() / LANDED_2021_S;
            eprintln!(
                "{mission} {:.0} min: {:+.1} %",
                t / 60.0,
                100.0 * (eta / LANDED_2021_S - 1.0)
            );
            if t >= 41.0 * 60.0 {
                assert!(
                    err < 0.06,
                    "{mission} at {} min: {:.1} %",
                    t / 60.0,
                    100.0 * err
                );
            }
            if t >= 55.0 * 60.0 {
                assert!(
                    err < 0.05,
                    "{mission} at {} min: {:.1} %",
                    t / 60.0,
                    100.0 * err
                );
            }
            let alarms = f["alarms"].as_array().expect("alarms");
            // Fixes minutes apart are the log's cadence, not a silence.
            assert!(
                !alarms.iter().any(|a| a == "no-fix"),
                "{mission} at {} min: {f}",
                t / 60.0
            );
            if mismatch_at.is_none() && alarms.iter().any(|a| a == "model-mismatch") {
                mismatch_at = Some(t);
            }
        }
        if mission.ends_with("seawater.toml") {
            let t = mismatch_at.unwrap_or_else(|| panic!("{mission}: no model-mismatch"));
            assert!(t <= 30.0 * 60.0, "{mission}: model-mismatch only at {t} s");
        }
        if mission.contains("calibrated") {
            assert_eq!(mismatch_at, None, "{mission}");
        }
    }
}

#[test]
fn model_mismatch_says_what_to_do_in_text() {
    let (code, out, err) = common::run(&[
        "live",
        "missions/western-pacific-2021-seawater.toml",
        "--replay",
        LOG,
        "--speed",
        "0",
        "--format",
        "text",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("faster than the mission's model: recalibrate after the dive")
            || out.contains("model-mismatch"),
        "{out}"
    );
}

/// One sparse log through a session: per accepted fix its fraction of the descent, the
/// estimate's, the one-scale fit's and the two-point rule's relative landing-ETA errors; and
/// the fixes rejected.
fn sparse_errors(mission: &lander::mission::Mission, seed: u64) -> (Vec<[f64; 4]>, usize) {
    let log = sparse_log(mission, &SparsePlan::sparse(seed)).expect("lands");
    let mut s = Session::new(mission, &mission.design, mission.site.depth_m, None).expect("lands");
    let mut out = Vec::new();
    let mut rejected = 0;
    let mut last_two: Vec<(f64, f64)> = Vec::new();
    for line in log.text.lines() {
        let Some(r) = s.line(line.as_bytes()) else {
            continue;
        };
        let Some(fix) = r.fix.as_ref() else { continue };
        if !fix.accepted() {
            rejected += 1;
            continue;
        }
        let t = fix.t_s.expect("t");
        last_two.push((t, fix.depth_m));
        if last_two.len() > 2 {
            last_two.remove(0);
        }
        if r.state != lander::live::estimate::State::Descending || last_two.len() < 2 {
            continue;
        }
        let truth = log.landing_s;
        let eta = r.estimate.eta_s.expect("eta");
        let one = s.estimator().landing_by_fit_s()[0];
        let ((t0, z0), (t1, z1)) = (last_two[0], last_two[1]);
        let two_point = if z1 > z0 {
            t1 + (log.seabed_m - z1) * (t1 - t0) / (z1 - z0)
        } else {
            f64::INFINITY
        };
        let rel = |x: f64| (x - truth).abs() / truth;
        out.push([t / truth, rel(eta), rel(one), rel(two_point)]);
    }
    (out, rejected)
}

/// The fraction of `errors` below `limit`.
fn share_within(errors: &[f64], limit: f64) -> f64 {
    errors.iter().filter(|e| **e < limit).count() as f64 / errors.len().max(1) as f64
}

#[test]
fn sparse_noisy_logs_of_a_mis_modelled_lander() {
    let paper = lander::mission::embedded();
    let (seawater, _) = lander::load::mission(Some(std::path::Path::new(MISSIONS[2])))
        .expect("the sea-water mission loads");
    let (mut mid, mut late, mut rejected) = (Vec::new(), Vec::new(), 0);
    let (mut ours, mut one_scale, mut two_point) = (Vec::new(), Vec::new(), Vec::new());
    for (mission, name) in [(&paper, "paper"), (&seawater, "sea-water")] {
        for seed in 0..4u64 {
            let (errors, r) = sparse_errors(mission, 4000 + seed);
            rejected += r;
            for e in &errors {
                eprintln!(
                    "{name} seed {seed}: {:.0} % of the descent: {:.1} % (one-scale {:.1} %, two-point {:.1} %)",
                    100.0 * e[0],
                    100.0 * e[1],
                    100.0 * e[2],
                    100.0 * e[3]
                );
                if (0.40..0.55).contains(&e[0]) {
                    mid.push(e[1]);
                } else if e[0] >= 0.55 {
                    late.push(e[1]);
                }
                if e[0] >= 0.40 {
                    ours.push(e[1]);
                    one_scale.push(e[2]);
                    two_point.push(e[3]);
                }
            }
        }
    }
    assert!(
        late.len() >= 16 && mid.len() >= 4,
        "{} {}",
        late.len(),
        mid.len()
    );
    assert!(rejected <= 2, "{rejected} good fixes rejected over 8 logs");
    let late_share = share_within(&late, 0.03);
    let mid_share = share_within(&mid, 0.06);
    assert!(
        late_share >= 0.9,
        "within 3 % after 55 %: {:.0} %",
        100.0 * late_share
    );
    assert!(
        mid_share >= 0.9,
        "within 6 % at 40-55 %: {:.0} %",
        100.0 * mid_share
    );
    // Never worse than the one-scale fit or the watch's two-point rule (mean error after 40 %).
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let two: Vec<f64> = two_point.iter().map(|e| e.min(10.0)).collect();
    assert!(
        mean(&ours) <= mean(&one_scale) + 0.002,
        "{} vs {}",
        mean(&ours),
        mean(&one_scale)
    );
    assert!(
        mean(&ours) <= mean(&two),
        "{} vs {}",
        mean(&ours),
        mean(&two)
    );
    assert_eq!(FIT_NAMES.len(), 3);
}
