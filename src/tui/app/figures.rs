//! The figures of one design under the model in use, and what the planner keeps of them
//! between keystrokes ([`Caches`], built on [`PerDesign`]).

use super::cache::PerDesign;
use crate::mission::{Design, Mission};
use crate::physics;

/// Chart points: (t min, value).
pub type Series = Vec<(f64, f64)>;

/// Points wanted in the descent series (the sample interval is chosen to give about this many).
pub const SERIES_POINTS: f64 = 300.0;
/// Monte Carlo samples per keystroke (the band and the failure probabilities), when the
/// mission declares uncertainties. The pre-dive sheet uses
/// [`SHEET_SAMPLES`](super::SHEET_SAMPLES).
pub const KEYSTROKE_SAMPLES: usize = 500;
/// Seed of every Monte Carlo the planner runs (as `lander report`'s default).
pub const MONTE_CARLO_SEED: u64 = 1;

/// What one design gives under the model in use: the figures a keystroke would otherwise
/// recompute (the steady checks, the descent and its series, the whole dive, the Monte Carlo
/// and its band), kept per design in [`Caches`].
#[derive(Debug, Clone)]
pub struct Figures {
    /// The steady assessment with the three checks (Eq. 11, 12, 14-16).
    pub assessment: physics::Assessment,
    /// The series' sample interval, s (about [`SERIES_POINTS`] over the expected descent).
    pub sample_interval_s: f64,
    /// The simulated descent from rest (Eq. 3).
    pub descent: physics::Descent,
    /// Depth against time: (t min, −depth m).
    pub depth_series: Series,
    /// Velocity against time, zero from the landing on: (t min, v m/s).
    pub velocity_series: Series,
    /// The whole dive: ascent, surfacing, drift.
    pub plan: crate::plan::DivePlan,
    /// The Monte Carlo over the declared uncertainties ([`KEYSTROKE_SAMPLES`] samples).
    pub monte_carlo: Option<Result<crate::montecarlo::MonteCarlo, String>>,
    /// Its arrival-time band: the 5th and the 95th percentile (t min, −depth m).
    pub band: (Series, Series),
}

impl Figures {
    /// Computes the figures of `mission`'s design at its site depth with `model` (built from
    /// `mission`).
    fn compute(model: &physics::Model, mission: &Mission) -> Figures {
        let design = mission.design;
        let depth_m = mission.site.depth_m;
        let assessment = physics::assess(model, &design, depth_m);
        let expected_s = assessment
            .steady
            .descent_time_h
            .map_or(mission.simulation.max_time_h * 3600.0, |h| h * 3600.0);
        let sample_interval_s = (expected_s / SERIES_POINTS).max(1e-3);
        let descent = physics::simulate(model, &design, depth_m, sample_interval_s);
        let depth_series: Series = descent
            .samples
            .iter()
            .map(|s| (s.t_s / 60.0, -s.depth_m))
            .collect();
        let mut velocity_series: Series = descent
            .samples
            .iter()
            .map(|s| (s.t_s / 60.0, s.velocity_m_s))
            .collect();
        // On the seabed the lander stands still: the curve drops to zero at the landing and
        // goes no further.
        if let Some(t_s) = descent.outcome.landing_time_s() {
            velocity_series.retain(|p| p.0 <= t_s / 60.0);
            velocity_series.push((t_s / 60.0, 0.0));
        }
        // One depth grid for the whole dive and the Monte Carlo.
        let grid = model.grid(depth_m);
        let plan = crate::plan::plan_on(model, &design, &grid, None);
        let monte_carlo = (!mission.uncertainty.is_zero()).then(|| {
            crate::montecarlo::run_on(
                model,
                &design,
                &grid,
                &crate::montecarlo::Options {
                    samples: KEYSTROKE_SAMPLES,
                    seed: MONTE_CARLO_SEED,
                    threads: 0,
                },
            )
            .map_err(|e| e.to_string())
        });
        let band = match &monte_carlo {
            Some(Ok(mc)) => mc
                .band
                .iter()
                .filter(|b| b.time_s.p95.is_finite())
                .map(|b| {
                    (
                        (b.time_s.p5 / 60.0, -b.depth_m),
                        (b.time_s.p95 / 60.0, -b.depth_m),
                    )
                })
                .unzip(),
            _ => (Vec::new(), Vec::new()),
        };
        Figures {
            assessment,
            sample_interval_s,
            descent,
            depth_series,
            velocity_series,
            plan,
            monte_carlo,
            band,
        }
    }
}

/// What the planner keeps between keystrokes, each keyed by all it depends on (see
/// [`PerDesign`]): the model in use built once per model (its density table), the model's
/// [`Figures`] per design, and the calibrated model's prediction per design. A new per-design
/// figure (e.g. a larger Monte Carlo for a verdict) gets its own [`PerDesign`] here.
#[derive(Debug, Clone, Default)]
pub struct Caches {
    /// The physics model of the mission in use, reused while its water stays the same.
    model: Option<physics::Model>,
    /// The model's figures per design and depth.
    pub figures: PerDesign<(), Figures>,
    /// The calibrated model's checks and descent per design, depth and sample interval (its
    /// bits).
    pub calibrated: PerDesign<u64, (physics::Assessment, physics::Descent)>,
}

impl Caches {
    /// The figures of `mission`'s design at its depth, computed on the first request.
    pub fn figures(&mut self, mission: &Mission) -> &Figures {
        let Caches { model, figures, .. } = self;
        figures.get_or_insert_with(mission, &mission.design, mission.site.depth_m, (), || {
            let built = match model.take() {
                Some(m) => m.with_mission(mission),
                None => physics::Model::new(mission),
            };
            let f = Figures::compute(&built, mission);
            *model = Some(built);
            f
        })
    }

    /// The calibrated column beside the model in use for `design` at `depth_m` (what
    /// [`crate::calibrate::miss::beside`] gives), its prediction kept per design.
    pub fn calibrated(
        &mut self,
        miss: &crate::calibrate::miss::LogMiss,
        design: &Design,
        depth_m: f64,
        sample_interval_s: f64,
    ) -> Option<crate::calibrate::miss::Beside> {
        let c = miss.calibrated.as_ref()?;
        let label = miss.calibrated_label()?;
        let (assessment, descent) = self
            .calibrated
            .get_or_insert_with(
                c.model.mission(),
                design,
                depth_m,
                sample_interval_s.to_bits(),
                || crate::calibrate::miss::predict(&c.model, design, depth_m, sample_interval_s),
            )
            .clone();
        Some(crate::calibrate::miss::Beside {
            label,
            assessment,
            descent,
        })
    }
}
