//! Does the mission's model agree with its own dive logs? When it misses a logged landing by
//! more than [`MISS_FRACTION`], every front end says so in one line with the calibrated figure
//! beside it: `simulate`, `check`, the pre-dive sheet and the planner.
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
use crate::mission::Mission;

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
}

/// A model that misses one of its logs.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMiss {
    /// The log's name.
    pub log: String,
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
            "the model misses its dive log {}: it {model}; {calibrated}",
            self.log
        )
    }

    /// A shorter line for the planner's 80 columns (70 characters for a log name of 18).
    pub fn short_line(&self) -> String {
        let model = self
            .model_landing_min
            .map_or_else(|| "no landing".to_string(), |t| format!("lands {t:.0}"));
        let calibrated = self.calibrated.as_ref().map_or_else(String::new, |c| {
            format!("; calibrated {:.0}", c.landing_min)
        });
        format!(
            "model misses {}: {model} vs {:.0} min{calibrated}",
            self.log, self.observed_landing_min
        )
    }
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
            })
        });
    Some(LogMiss {
        log: dives[k].log.name.clone(),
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
                "the model misses its dive log sea-trial-2021.csv: it lands after 147.9 min, \
                 the log after 96.3 (+54 %); calibrated ("
            ),
            "{line}"
        );
        assert_eq!(
            miss.short_line(),
            "model misses sea-trial-2021.csv: lands 148 vs 96 min; calibrated 99"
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
