//! Does the mission's model agree with its own dive logs? When it misses a logged landing by
//! more than [`MISS_FRACTION`], every front end says so in one line naming the logged dive, with
//! the calibrated figure beside it, and shows the prediction of the calibrated model for the
//! design at hand next to the mission's own ([`beside`]): `simulate`, `check`, the pre-dive
//! sheet and the planner.
//!
//! Pure: the logs come in parsed. Each log is simulated with its own dive (the design and depth
//! of its `# dive:` line, else the mission's), so the verdict does not depend on the design
//! being planned. The calibrated figure is that of [`super::preferred_calibration`] over every
//! log (the drag scale, or the weight trim where it fits clearly better): two or three dozen
//! descent simulations per log, so front ends compute it once per mission (at load), not per
//! keystroke.

use super::compare;
use super::fit::{Dive, FitKind, Parameter};
use crate::divelog::DiveLog;
use crate::mission::{Design, Mission};
use crate::physics::{self, Assessment, Descent};

/// A model that misses a logged landing by more than this fraction is flagged.
pub const MISS_FRACTION: f64 = 0.10;

/// The calibrated model's figures for the flagged dive.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibratedFigure {
    /// The fit that gave them.
    pub fit: FitKind,
    /// The fitted value, in words (`drag scale 0.4507`, `weight trim +72.3 kg`).
    pub value: String,
    /// The calibrated model's landing for the logged dive, min.
    pub landing_min: f64,
    /// The calibrated model's RMS depth error at the logs' fixes, m.
    pub rms_m: f64,
    /// The parameter fitted (the first, for a two-parameter fit).
    pub parameter: Parameter,
    /// Its fitted value, in the parameter's unit ([`Parameter::unit`]).
    pub fitted_value: f64,
    /// The calibrated model: the mission with the fitted values, its water column built once
    /// here (through a TEOS-10 column that is most of a prediction's cost), so [`beside`]
    /// costs one assessment and one descent.
    pub model: physics::Model,
}

/// A model that misses one of its logs.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMiss {
    /// The log's name.
    pub log: String,
    /// The design of the logged dive (its `# dive:` line, else the mission's).
    pub log_design: Design,
    /// The water depth of the logged dive, m.
    pub log_depth_m: f64,
    /// The model's landing for the logged dive, min; `None` when it does not land.
    pub model_landing_min: Option<f64>,
    /// The landing the log shows, min.
    pub observed_landing_min: f64,
    /// (model − observed) / observed; infinite when the model does not land.
    pub miss_fraction: f64,
    /// The calibrated figure, when a fit succeeds.
    pub calibrated: Option<CalibratedFigure>,
}

impl LogMiss {
    /// The one line the command-line front ends and the sheet print.
    pub fn line(&self) -> String {
        let model = match self.model_landing_min {
            Some(t) => format!(
                "lands after {t:.1} min, the log after {:.1} ({:+.0} %)",
                self.observed_landing_min,
                self.miss_fraction * 100.0
            ),
            None => format!(
                "does not land, the log lands after {:.1} min",
                self.observed_landing_min
            ),
        };
        let calibrated = match &self.calibrated {
            Some(c) => format!(
                "calibrated ({}, `lander calibrate --fit {}`): {:.1} min",
                c.value,
                c.fit.name(),
                c.landing_min
            ),
            None => "no calibration fits the log".to_string(),
        };
        format!(
            "the model misses its dive log {} ({}): for that dive it {model}; {calibrated}",
            self.log,
            self.log_dive()
        )
    }

    /// The logged dive in words: `5 spheres, ballast 392.0 kg, plate 0.96 m², 5133 m`.
    pub fn log_dive(&self) -> String {
        let d = &self.log_design;
        format!(
            "{} spheres, ballast {:.1} kg, plate {:.2} m², {:.0} m",
            d.spheres, d.ballast_kg, d.plate_area_m2, self.log_depth_m
        )
    }

    /// Whether `design` at `depth_m` is the logged dive.
    pub fn is_log_dive(&self, design: &Design, depth_m: f64) -> bool {
        *design == self.log_design && depth_m == self.log_depth_m
    }

    /// The calibrated column's heading: `calibrated to sea-trial-2021.csv, drag scale 0.4507`.
    pub fn calibrated_label(&self) -> Option<String> {
        self.calibrated
            .as_ref()
            .map(|c| format!("calibrated to {}, {}", self.log, c.value))
    }

    /// A shorter line for the planner's 80 columns (72 characters for a log name of 18, a
    /// three-digit ballast and landing times).
    pub fn short_line(&self) -> String {
        let model = self
            .model_landing_min
            .map_or_else(|| "no landing".to_string(), |t| format!("{t:.0}"));
        let calibrated = self.calibrated.as_ref().map_or_else(String::new, |c| {
            format!("; calibrated {:.0}", c.landing_min)
        });
        format!(
            "{:.0} kg dive {}: model {model}, log {:.0} min{calibrated}",
            self.log_design.ballast_kg, self.log, self.observed_landing_min
        )
    }
}

/// The calibrated model's prediction for one design, to show beside the mission's own.
#[derive(Debug, Clone, PartialEq)]
pub struct Beside {
    /// The column's heading ([`LogMiss::calibrated_label`]).
    pub label: String,
    /// The calibrated model's checks and steady figures (Eq. 11, 12, 14-16).
    pub assessment: Assessment,
    /// The calibrated model's descent from rest (Eq. 3).
    pub descent: Descent,
}

impl Beside {
    /// Whether the calibrated model's verdict (every check passes, or not) differs from
    /// `mission`'s, the mission's model's assessment of the same design.
    pub fn verdict_differs(&self, mission: &Assessment) -> bool {
        self.assessment.feasible() != mission.feasible()
    }

    /// The calibrated landing from rest, min; `None` when it does not land.
    pub fn landing_min(&self) -> Option<f64> {
        self.descent.outcome.landing_time_s().map(|t| t / 60.0)
    }
}

/// The calibrated model's prediction for `design` at `depth_m`, sampled every
/// `sample_interval_s` s: one assessment and one descent simulation, so cheap enough for every
/// keystroke (the fit itself is in [`check`], done once per mission and logs). `None` when no
/// calibration fits the logs.
pub fn beside(
    miss: &LogMiss,
    design: &Design,
    depth_m: f64,
    sample_interval_s: f64,
) -> Option<Beside> {
    let c = miss.calibrated.as_ref()?;
    let (assessment, descent) = predict(&c.model, design, depth_m, sample_interval_s);
    Some(Beside {
        label: miss.calibrated_label()?,
        assessment,
        descent,
    })
}

/// The calibrated model's (`model`, a [`CalibratedFigure::model`]) checks and descent for
/// `design` at `depth_m`, sampled every `sample_interval_s` s: what [`beside`] shows, without
/// its heading, so a front end can keep it per design (it depends on nothing else).
pub fn predict(
    model: &physics::Model,
    design: &Design,
    depth_m: f64,
    sample_interval_s: f64,
) -> (Assessment, Descent) {
    (
        physics::assess(model, design, depth_m),
        physics::simulate(model, design, depth_m, sample_interval_s),
    )
}

/// Calibrated missions shipped with lander in `missions/`: the model fingerprint of the
/// mission each was calibrated from, and its path. Kept current by a test that loads them.
pub const SHIPPED_CALIBRATED: [(&str, &str); 2] = [
    (
        "1591718359add2af",
        "missions/western-pacific-2021-calibrated.toml",
    ),
    (
        "43922bab62e6a701",
        "missions/western-pacific-2021-seawater-calibrated.toml",
    ),
];

/// The shipped calibrated mission made from `mission`'s model, if there is one.
pub fn shipped_calibrated(mission: &Mission) -> Option<&'static str> {
    let fingerprint = mission.model_fingerprint();
    SHIPPED_CALIBRATED
        .iter()
        .find(|(f, _)| *f == fingerprint)
        .map(|(_, path)| *path)
}

/// The dives `logs` record, with the mission's design and site depth where a log is silent.
pub fn dives_of<'a>(mission: &Mission, logs: &'a [DiveLog]) -> Vec<Dive<'a>> {
    logs.iter()
        .map(|log| Dive {
            design: log.dive.apply(&mission.design),
            depth_m: log.dive.depth_m.unwrap_or(mission.site.depth_m),
            log,
        })
        .collect()
}

/// The first of `logs` whose landing the mission's model misses by more than
/// [`MISS_FRACTION`], with the calibrated figure; `None` when the model agrees with every log
/// that shows a landing (or there are none).
pub fn check(mission: &Mission, logs: &[DiveLog]) -> Option<LogMiss> {
    let dives = dives_of(mission, logs);
    let (k, cmp) = dives.iter().enumerate().find_map(|(k, d)| {
        let c = compare::compare(mission, &d.design, d.depth_m, d.log, None).ok()?;
        let observed = c.observed_landing_min?;
        let off = match c.model_landing_min {
            Some(m) => ((m - observed) / observed).abs() > MISS_FRACTION,
            None => true,
        };
        off.then_some((k, c))
    })?;
    let observed_landing_min = cmp.observed_landing_min?;
    let miss_fraction = cmp.model_landing_min.map_or(f64::INFINITY, |m| {
        (m - observed_landing_min) / observed_landing_min
    });
    let calibrated = super::preferred_calibration(mission, &dives)
        .ok()
        .and_then(|c| {
            let p = c.fit.fitted()[0];
            let value = match p {
                Parameter::WeightTrim => format!("weight trim {:+.1} kg", c.value(p)),
                _ => format!("{} {}", p.name(), c.value(p)),
            };
            Some(CalibratedFigure {
                fit: c.fit,
                value,
                landing_min: c.dives.get(k)?.after.model_landing_min?,
                rms_m: c.rms_after_m(),
                parameter: p,
                fitted_value: c.value(p),
                model: physics::Model::new(&c.mission),
            })
        });
    Some(LogMiss {
        log: dives[k].log.name.clone(),
        log_design: dives[k].design,
        log_depth_m: dives[k].depth_m,
        model_landing_min: cmp.model_landing_min,
        observed_landing_min,
        miss_fraction,
        calibrated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::divelog::{self, SEA_TRIAL_2021};
    use crate::mission::embedded;

    fn sea_trial() -> DiveLog {
        divelog::parse(SEA_TRIAL_2021, "sea-trial-2021.csv").expect("shipped log")
    }

    #[test]
    fn the_paper_model_misses_the_sea_trial_and_says_by_how_much() {
        let m = embedded();
        let miss = check(&m, &[sea_trial()]).expect("the paper is 54 % slow");
        assert_eq!(miss.log, "sea-trial-2021.csv");
        assert!(
            (miss.miss_fraction - 0.54).abs() < 0.02,
            "{}",
            miss.miss_fraction
        );
        let c = miss.calibrated.as_ref().expect("a fit succeeds");
        assert!(
            (c.landing_min - 96.3).abs() / 96.3 < 0.05,
            "{}",
            c.landing_min
        );
        let line = miss.line();
        assert!(
            line.starts_with(
                "the model misses its dive log sea-trial-2021.csv (5 spheres, ballast 392.0 kg, \
                 plate 0.96 m², 5133 m): for that dive it lands after 147.9 min, the log after \
                 96.3 (+54 %); calibrated ("
            ),
            "{line}"
        );
        assert_eq!(
            miss.short_line(),
            "392 kg dive sea-trial-2021.csv: model 148, log 96 min; calibrated 99"
        );
        assert!(
            line.contains(
                "calibrated (drag scale 0.4507, `lander calibrate --fit drag`): 99.3 min"
            ),
            "{line}"
        );
    }

    #[test]
    fn a_calibrated_model_is_not_flagged_and_neither_is_no_log() {
        let mut m = embedded();
        m.drag.scale = 0.4507;
        assert_eq!(check(&m, &[sea_trial()]), None);
        assert_eq!(check(&embedded(), &[]), None);
    }
}
