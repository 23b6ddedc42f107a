//! The verdict on a design, one for every face (the planner, `check`, `simulate`, the sheet
//! and their JSON): READY only when every check passes *and* the Monte Carlo over the
//! mission's `[uncertainty]` fails a check in at most `limits.max_failure_probability` of the
//! dives (default 5 %); AT RISK when the checks pass but the dives fail more often than that;
//! otherwise what stops it (a check fails, it never lands, it does not rise, the deck is not
//! ready).
//!
//! Pure: the caller gives the nominal assessment, whether the simulated descent lands, whether
//! it rises after release, whether the deck is ready, and the Monte Carlo it ran
//! ([`monte_carlo`] runs the one every face uses: [`SAMPLES`] samples, seed [`SEED`]).

use serde::Serialize;

use super::{FailureProbability, MonteCarlo, Options};
use crate::mission::{Design, Mission};
use crate::physics::{Assessment, CheckKind, Model};

/// Samples of the Monte Carlo that decides the verdict of `check`, `simulate` and the sheet
/// (as the sheet's default columns: its binomial standard error at 5 % is 0.2 %).
pub const SAMPLES: usize = 10_000;
/// Seed of the verdict's Monte Carlo (the sheet's default seed, so both draw the same dives).
pub const SEED: u64 = 1;

/// What the verdict is, as the JSON's `verdict` key gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Every check passes and the dives fail at most as often as allowed.
    Ready,
    /// Every check passes, but the Monte Carlo's dives fail more often than allowed.
    AtRisk,
    /// A check fails for the nominal design.
    Fails,
    /// The checks pass but the simulated descent never reaches the seabed.
    NeverLands,
    /// It lands but does not rise after release.
    DoesNotRise,
    /// The design is sound but the deck cannot build or carry it.
    DeckNotReady,
}

impl Kind {
    /// The key's value in JSON: `ready`, `at_risk`, `fails`, …
    pub fn key(self) -> &'static str {
        match self {
            Kind::Ready => "ready",
            Kind::AtRisk => "at_risk",
            Kind::Fails => "fails",
            Kind::NeverLands => "never_lands",
            Kind::DoesNotRise => "does_not_rise",
            Kind::DeckNotReady => "deck_not_ready",
        }
    }

    /// The word an operator reads: `READY`, `AT RISK` or `NOT READY`.
    pub fn word(self) -> &'static str {
        match self {
            Kind::Ready => "READY",
            Kind::AtRisk => "AT RISK",
            _ => "NOT READY",
        }
    }
}

/// One way a dive can fail, with how often the Monte Carlo's dives fail it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Risk {
    /// `sinks`, `descent_time`, `subsidence` or `rises`.
    pub check: &'static str,
    /// Fraction of the dives failing it, 0–1.
    pub probability: f64,
}

/// The verdict on one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// What it is.
    pub kind: Kind,
    /// The sentence: `AT RISK: the descent takes longer than 3 h in 48.4 % of dives (5 %
    /// allowed)`.
    pub line: String,
    /// Fraction of the Monte Carlo's dives in which some check fails; null without a Monte
    /// Carlo (the mission declares no uncertainty).
    pub failure_probability: Option<f64>,
    /// The most that a READY design may have (`limits.max_failure_probability`), 0–1.
    pub max_failure_probability: f64,
    /// Samples of the Monte Carlo judged; null without one.
    pub samples: Option<usize>,
    /// Each way to fail that some dive shows, most frequent first.
    pub risks: Vec<Risk>,
}

/// What the verdict is judged on besides the Monte Carlo.
#[derive(Debug, Clone, Copy)]
pub struct Nominal<'a> {
    /// The nominal design's checks.
    pub assessment: &'a Assessment,
    /// Whether the simulated descent reaches the seabed.
    pub lands: bool,
    /// Whether it rises after release.
    pub rises: bool,
    /// Whether the deck is ready (true without a buoyancy budget).
    pub deck_ready: bool,
}

/// The verdict's Monte Carlo for `design` at `depth_m`: [`SAMPLES`] samples, seed [`SEED`];
/// `None` when the mission declares no uncertainty (every sample would be the nominal design).
pub fn monte_carlo(model: &Model, design: &Design, depth_m: f64) -> Option<MonteCarlo> {
    if model.mission().uncertainty.is_zero() {
        return None;
    }
    let options = Options {
        samples: SAMPLES,
        seed: SEED,
        threads: 0,
    };
    super::run(model, design, depth_m, &options).ok()
}

/// The verdict of `model` on `design` at `depth_m`, from its nominal checks, its simulated
/// descent (does it land), its ascent (does it rise) and the Monte Carlo `mc`, or, without
/// one, the verdict's own ([`monte_carlo`]). `deck_ready`: whether the deck is ready (true
/// without a buoyancy budget). Costs one assessment, one descent, one ascent and, without
/// `mc`, a Monte Carlo of [`SAMPLES`] (about 25 ms).
pub fn judge_design(
    model: &Model,
    design: &Design,
    depth_m: f64,
    deck_ready: bool,
    mc: Option<&MonteCarlo>,
) -> Verdict {
    let assessment = crate::physics::assess(model, design, depth_m);
    let lands = crate::physics::simulate(model, design, depth_m, 10.0)
        .outcome
        .landing_time_s()
        .is_some();
    let rises = crate::physics::ascent::ascent(model, design, depth_m).rises();
    let own = match mc {
        Some(_) => None,
        None => monte_carlo(model, design, depth_m),
    };
    let nominal = Nominal {
        assessment: &assessment,
        lands,
        rises,
        deck_ready,
    };
    judge(model.mission(), nominal, mc.or(own.as_ref()))
}

/// The verdict for the `nominal` design of `mission` with the Monte Carlo `mc` (if run).
pub fn judge(mission: &Mission, nominal: Nominal<'_>, mc: Option<&MonteCarlo>) -> Verdict {
    let limit = mission.limits.failure_probability_limit();
    let risks = mc.map_or_else(Vec::new, |m| risks(&m.failure_probability));
    let p_any = mc.map(|m| m.failure_probability.any);
    let failed: Vec<&'static str> = nominal
        .assessment
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| check_words(c.kind))
        .collect();
    let (kind, line) = if !failed.is_empty() {
        let n = failed.len();
        (
            Kind::Fails,
            format!(
                "NOT READY: {n} check{} fail{} ({})",
                if n == 1 { "" } else { "s" },
                if n == 1 { "s" } else { "" },
                failed.join(", ")
            ),
        )
    } else if !nominal.lands {
        (
            Kind::NeverLands,
            "NOT READY: the checks pass but it never reaches the seabed".to_string(),
        )
    } else if !nominal.rises {
        (
            Kind::DoesNotRise,
            "NOT READY: it does not rise after release".to_string(),
        )
    } else if !nominal.deck_ready {
        (
            Kind::DeckNotReady,
            "NOT READY: the checks pass but the deck is not ready".to_string(),
        )
    } else {
        match p_any {
            Some(p) if p > limit => (Kind::AtRisk, at_risk_line(mission, p, limit, &risks)),
            Some(p) => (
                Kind::Ready,
                ready_line(p, limit, mc.map_or(0, |m| m.samples)),
            ),
            None => (
                Kind::Ready,
                "READY: all checks pass (the mission declares no uncertainty)".to_string(),
            ),
        }
    };
    Verdict {
        kind,
        line,
        failure_probability: p_any,
        max_failure_probability: limit,
        samples: mc.map(|m| m.samples),
        risks,
    }
}

impl Verdict {
    /// Whether the design may go: READY.
    pub fn ready(&self) -> bool {
        self.kind == Kind::Ready
    }

    /// The sentence without the list of each way to fail: for an AT RISK design that fails in
    /// more than one way, `AT RISK: a check fails in 52.0 % of dives (5 % allowed)`; otherwise
    /// [`Verdict::line`] whole.
    pub fn headline(&self) -> &str {
        match self.line.split_once("allowed): ") {
            Some((head, _)) => &self.line[..head.len() + "allowed)".len()],
            None => &self.line,
        }
    }

    /// The fraction of the Monte Carlo's dives failing `check` (`sinks`, `descent_time`,
    /// `subsidence`, `rises`); 0 where no dive fails it, null without a Monte Carlo.
    pub fn probability_of(&self, check: &str) -> Option<f64> {
        self.samples?;
        Some(
            self.risks
                .iter()
                .find(|r| r.check == check)
                .map_or(0.0, |r| r.probability),
        )
    }
}

/// Where the model calibrated to a dive log (`label`: `calibrated to sea-trial-2021.csv, drag
/// scale 0.4507`) judges the design otherwise: which verdict is given and why, and the other
/// one. `None` when both give the same verdict.
pub fn follows_line(given: &Verdict, calibrated: &Verdict, label: &str) -> Option<String> {
    (given.kind != calibrated.kind).then(|| {
        format!(
            "This verdict follows the mission's model, the one the mission file declares; the \
             model {label}, fitted to one logged dive and not adopted by the mission, would \
             give {}.",
            calibrated.line
        )
    })
}

/// The ways to fail that some dive shows, most frequent first.
fn risks(f: &FailureProbability) -> Vec<Risk> {
    let mut out: Vec<Risk> = [
        ("sinks", f.sinks),
        ("descent_time", f.descent_time),
        ("subsidence", f.subsidence),
        ("rises", f.rises),
    ]
    .into_iter()
    .filter(|(_, p)| *p > 0.0)
    .map(|(check, probability)| Risk { check, probability })
    .collect();
    out.sort_by(|a, b| b.probability.total_cmp(&a.probability));
    out
}

/// A check's name in words: `descent time`.
fn check_words(kind: CheckKind) -> &'static str {
    match kind {
        CheckKind::Sinks => "net weight in water",
        CheckKind::DescentTime => "descent time",
        CheckKind::Subsidence => "subsidence",
    }
}

/// A fraction as a percentage with one decimal: `48.4 %`.
pub fn percent(p: f64) -> String {
    format!("{:.1} %", p * 100.0)
}

/// A limit as a percentage with no more decimals than it needs: `5 %`, `2.5 %`.
fn limit_percent(p: f64) -> String {
    let s = format!("{:.2}", p * 100.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} %")
}

/// A number with no trailing zeros: `3`, `2.5`.
fn trim(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// What failing `risk` means for a dive, without its frequency: `the descent takes longer
/// than 3 h`.
fn risk_words(mission: &Mission, check: &str) -> String {
    match check {
        "sinks" => "it does not sink".to_string(),
        "descent_time" => format!(
            "the descent takes longer than {} h",
            trim(mission.limits.max_descent_time_h)
        ),
        "subsidence" => format!(
            "it sinks deeper than {} mm into the seabed",
            trim(mission.limits.max_subsidence_mm)
        ),
        _ => "it does not rise after release".to_string(),
    }
}

/// `AT RISK: the descent takes longer than 3 h in 48.4 % of dives (5 % allowed)`; with more
/// than one way to fail, how often any fails, then each.
fn at_risk_line(mission: &Mission, p_any: f64, limit: f64, risks: &[Risk]) -> String {
    let allowed = format!("({} allowed)", limit_percent(limit));
    match risks {
        [one] => format!(
            "AT RISK: {} in {} of dives {allowed}",
            risk_words(mission, one.check),
            percent(p_any)
        ),
        _ => {
            let each: Vec<String> = risks
                .iter()
                .map(|r| {
                    format!(
                        "{} in {}",
                        risk_words(mission, r.check),
                        percent(r.probability)
                    )
                })
                .collect();
            format!(
                "AT RISK: a check fails in {} of dives {allowed}: {}",
                percent(p_any),
                each.join(", ")
            )
        }
    }
}

/// `READY: all checks pass; a check fails in 1.2 % of dives (5 % allowed)`, or, when none of
/// the `samples` dives fails, `READY: all checks pass, and in all 10000 dives drawn (5 %
/// allowed to fail)`.
fn ready_line(p_any: f64, limit: f64, samples: usize) -> String {
    if p_any == 0.0 {
        format!(
            "READY: all checks pass, and in all {samples} dives drawn ({} allowed to fail)",
            limit_percent(limit)
        )
    } else {
        format!(
            "READY: all checks pass; a check fails in {} of dives ({} allowed)",
            percent(p_any),
            limit_percent(limit)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{self, Model};

    fn mission() -> Mission {
        crate::mission::embedded()
    }

    fn judge_with(m: &Mission, f: FailureProbability) -> Verdict {
        let model = Model::new(m);
        let a = physics::assess(&model, &m.design, m.site.depth_m);
        let mc = MonteCarlo {
            samples: 1000,
            seed: 1,
            landed: 1000,
            descent_time_h: None,
            landing_velocity_m_s: None,
            subsidence_mm: None,
            ascent_time_h: None,
            failure_probability: f,
            band: Vec::new(),
        };
        let nominal = Nominal {
            assessment: &a,
            lands: true,
            rises: true,
            deck_ready: true,
        };
        judge(m, nominal, Some(&mc))
    }

    fn fp(descent_time: f64, subsidence: f64, any: f64) -> FailureProbability {
        FailureProbability {
            sinks: 0.0,
            descent_time,
            subsidence,
            rises: 0.0,
            any,
        }
    }

    #[test]
    fn a_passing_design_that_fails_often_is_at_risk() {
        let v = judge_with(&mission(), fp(0.484, 0.0, 0.484));
        assert_eq!(v.kind, Kind::AtRisk);
        assert_eq!(
            v.line,
            "AT RISK: the descent takes longer than 3 h in 48.4 % of dives (5 % allowed)"
        );
        assert!(!v.ready());
        assert_eq!(v.headline(), v.line);
        assert_eq!(v.probability_of("descent_time"), Some(0.484));
        assert_eq!(v.probability_of("sinks"), Some(0.0));
    }

    #[test]
    fn at_the_threshold_it_is_ready_and_above_it_at_risk() {
        let at = judge_with(&mission(), fp(0.05, 0.0, 0.05));
        assert_eq!(at.kind, Kind::Ready, "{}", at.line);
        assert_eq!(
            at.line,
            "READY: all checks pass; a check fails in 5.0 % of dives (5 % allowed)"
        );
        let above = judge_with(&mission(), fp(0.051, 0.0, 0.051));
        assert_eq!(above.kind, Kind::AtRisk);
    }

    #[test]
    fn two_small_risks_add_up_past_the_threshold() {
        let v = judge_with(&mission(), fp(0.04, 0.03, 0.07));
        assert_eq!(v.kind, Kind::AtRisk);
        assert_eq!(
            v.line,
            "AT RISK: a check fails in 7.0 % of dives (5 % allowed): the descent takes longer \
             than 3 h in 4.0 %, it sinks deeper than 45 mm into the seabed in 3.0 %"
        );
        assert_eq!(
            v.headline(),
            "AT RISK: a check fails in 7.0 % of dives (5 % allowed)"
        );
    }

    #[test]
    fn the_mission_key_moves_the_threshold() {
        let mut m = mission();
        m.limits.max_failure_probability = Some(0.5);
        let v = judge_with(&m, fp(0.484, 0.0, 0.484));
        assert_eq!(v.kind, Kind::Ready);
        assert!(v.line.ends_with("(50 % allowed)"), "{}", v.line);
        assert_eq!(v.max_failure_probability, 0.5);
    }

    #[test]
    fn a_failing_check_comes_before_the_risk() {
        let mut m = mission();
        m.design.ballast_kg = 330.0;
        let v = judge_with(&m, fp(0.9, 0.0, 0.9));
        assert_eq!(v.kind, Kind::Fails);
        assert!(
            v.line.starts_with("NOT READY: 1 check fails ("),
            "{}",
            v.line
        );
    }

    #[test]
    fn without_uncertainty_the_checks_decide() {
        let m = mission();
        let model = Model::new(&m);
        let a = physics::assess(&model, &m.design, m.site.depth_m);
        let nominal = Nominal {
            assessment: &a,
            lands: true,
            rises: false,
            deck_ready: true,
        };
        assert_eq!(judge(&m, nominal, None).kind, Kind::DoesNotRise);
        let ok = Nominal {
            rises: true,
            ..nominal
        };
        let v = judge(&m, ok, None);
        assert_eq!(v.kind, Kind::Ready);
        assert_eq!(v.failure_probability, None);
        assert_eq!(v.probability_of("descent_time"), None);
    }

    #[test]
    fn a_differing_calibrated_verdict_is_named_with_the_reason() {
        let at_risk = judge_with(&mission(), fp(0.484, 0.0, 0.484));
        let ready = judge_with(&mission(), fp(0.0, 0.0, 0.0));
        assert_eq!(follows_line(&at_risk, &at_risk, "calibrated"), None);
        let line = follows_line(&at_risk, &ready, "calibrated to x.csv, drag scale 0.45")
            .expect("verdicts differ");
        assert!(
            line.starts_with("This verdict follows the mission's model"),
            "{line}"
        );
        assert!(
            line.ends_with(
                "calibrated to x.csv, drag scale 0.45, fitted to one logged dive and not \
                 adopted by the mission, would give READY: all checks pass, and in all 1000 \
                 dives drawn (5 % allowed to fail)."
            ),
            "{line}"
        );
    }

    #[test]
    fn keys_and_words() {
        assert_eq!(Kind::AtRisk.key(), "at_risk");
        assert_eq!(Kind::DeckNotReady.key(), "deck_not_ready");
        assert_eq!(Kind::AtRisk.word(), "AT RISK");
        assert_eq!(Kind::Fails.word(), "NOT READY");
        assert_eq!(limit_percent(0.025), "2.5 %");
        assert_eq!(percent(0.4844), "48.4 %");
    }
}
