//! The pre-dive sheet: one self-contained, printable page (HTML, or Markdown) with the mission,
//! the site, the design, the predictions with their uncertainty, the checks, the ascent and
//! drift, the descent plot as inline SVG, and a checklist with blanks for the deck crew.
//!
//! Pure: [`prepare`] computes the figures, [`render`] turns them into text; the caller writes
//! the file (the CLI's `lander report`, the TUI's `e`). Every piece of text that comes from the
//! mission or the command line is escaped.

mod figures;
mod html;
mod markdown;
mod svg;

pub use html::escape_html;
pub use markdown::escape_markdown;
pub use svg::descent_svg;

use crate::calibrate::miss::{self, Beside, LogMiss};
use crate::divelog::DiveLog;
use crate::mission::Design;
use crate::montecarlo::verdict::{self, Nominal, Verdict};
use crate::montecarlo::{self, McError, MonteCarlo};
use crate::physics::{self, Assessment, Descent, Model};
use crate::plan::{self, DivePlan};

/// Page format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SheetFormat {
    /// A self-contained HTML page with print styles.
    #[default]
    Html,
    /// Markdown (the plot as inline SVG).
    Markdown,
}

/// Everything the sheet shows, computed once.
#[derive(Debug, Clone)]
pub struct Sheet {
    /// Mission name.
    pub mission_name: String,
    /// Mission file as given, or `<embedded default>`.
    pub mission_file: String,
    /// Fingerprint of the model parameters.
    pub fingerprint: String,
    /// Site name.
    pub site: String,
    /// Water model in words.
    pub water: String,
    /// Ship limits.
    pub max_descent_time_h: f64,
    /// Ship limits.
    pub max_subsidence_mm: f64,
    /// The design.
    pub design: Design,
    /// Seabed depth, m.
    pub depth_m: f64,
    /// Checks and warnings.
    pub assessment: Assessment,
    /// Descent, ascent, drift.
    pub plan: DivePlan,
    /// The simulated descent (the plot's nominal curve).
    pub descent: Descent,
    /// The Monte Carlo, if run.
    pub monte_carlo: Option<MonteCarlo>,
    /// The verdict by the mission's model, as `check` gives it ([`verdict::judge`], with the
    /// verdict's own Monte Carlo when the sheet's columns use other samples or seed).
    pub verdict: Verdict,
    /// The calibrated model's verdict on the design, when the calibrated column is shown.
    pub calibrated_verdict: Option<Verdict>,
    /// Further warnings the front end adds, printed with the checks' (e.g. the model missing
    /// its own dive log, [`crate::calibrate::miss`]).
    pub notes: Vec<String>,
    /// The deck's checks and loading list (schema-2 missions with a buoyancy budget).
    pub deck: Option<crate::deck::DesignDeck>,
    /// The mission's dive logs, for the plot: name and fixes (t s, depth m).
    pub logs: Vec<(String, Vec<(f64, f64)>)>,
    /// Where the mission's model misses one of its logs by more than 10 %: the miss.
    pub log_miss: Option<LogMiss>,
    /// The calibrated model's prediction for the design, shown beside the mission's.
    pub calibrated: Option<Beside>,
    /// The calibrated mission shipped with lander for this model, if any.
    pub shipped_calibrated: Option<&'static str>,
    /// Whether the mission declares no `[uncertainty]` (a Monte Carlo then repeats the nominal).
    pub no_uncertainty: bool,
    /// The planned drop point (`lander report --drop`, a cruise's station), for the landing
    /// and surfacing points in degrees and minutes.
    pub drop: Option<crate::geo::LatLon>,
}

impl Sheet {
    /// Adds the mission's dive `logs` (drawn on the descent plot) and, where the mission's
    /// model misses one (`miss`, from [`miss::check`], computed once per mission), the
    /// calibrated model's prediction for the sheet's design beside the mission's own.
    pub fn with_logs(
        mut self,
        mission: &crate::mission::Mission,
        logs: &[DiveLog],
        log_miss: Option<&LogMiss>,
    ) -> Self {
        self.logs = logs
            .iter()
            .map(|l| {
                (
                    l.name.clone(),
                    l.points.iter().map(|p| (p.t_s, p.depth_m)).collect(),
                )
            })
            .collect();
        if let Some(m) = log_miss {
            self.notes.insert(0, m.line());
            self.calibrated = miss::beside(m, &self.design, self.depth_m, 10.0);
            self.calibrated_verdict =
                self.calibrated
                    .as_ref()
                    .and(m.calibrated.as_ref())
                    .map(|c| {
                        verdict::judge_design(
                            &c.model,
                            &self.design,
                            self.depth_m,
                            self.deck_ready(),
                            None,
                        )
                    });
            self.shipped_calibrated = miss::shipped_calibrated(mission);
        }
        self.log_miss = log_miss.cloned();
        self
    }

    /// Sets the planned drop point, so the sheet gives the drop, landing and surfacing points
    /// in degrees and minutes.
    pub fn with_drop(mut self, drop: Option<crate::geo::LatLon>) -> Self {
        self.drop = drop;
        self
    }

    /// Whether the design is READY by the mission's model: every check passes, it lands and
    /// rises, the deck (if the mission has a budget) is ready, and the Monte Carlo's dives fail
    /// at most as often as the mission allows.
    pub fn ready(&self) -> bool {
        self.verdict.ready()
    }

    /// Whether the deck is ready for the design (true without a buoyancy budget).
    fn deck_ready(&self) -> bool {
        self.deck
            .as_ref()
            .is_none_or(crate::deck::DesignDeck::feasible)
    }
}

/// Computes the sheet's figures for `design` at `depth_m`: the assessment, the dive plan with
/// `release_after_h` (default the mission's), the simulated descent, and a Monte Carlo when
/// `monte_carlo` is given, and the verdict. Costs about one descent simulation plus the Monte
/// Carlo, and the verdict's Monte Carlo ([`verdict::SAMPLES`], about 25 ms) when the sheet's
/// is not that one.
pub fn prepare(
    model: &Model,
    mission_file: &str,
    design: &Design,
    depth_m: f64,
    release_after_h: Option<f64>,
    monte_carlo: Option<&montecarlo::Options>,
) -> Result<Sheet, McError> {
    let mission = model.mission();
    let mc = match monte_carlo {
        Some(o) => Some(montecarlo::run(model, design, depth_m, o)?),
        None => None,
    };
    let assessment = physics::assess(model, design, depth_m);
    let plan = plan::plan(model, design, depth_m, release_after_h);
    let descent = physics::simulate(model, design, depth_m, 10.0);
    let deck = crate::deck::design_deck(mission, design, depth_m);
    // The verdict's Monte Carlo is `check`'s: the sheet's own when it is that one.
    let same = mc
        .as_ref()
        .filter(|m| m.samples == verdict::SAMPLES && m.seed == verdict::SEED);
    let own = match same {
        Some(_) => None,
        None => verdict::monte_carlo(model, design, depth_m),
    };
    let nominal = Nominal {
        assessment: &assessment,
        lands: descent.outcome.landing_time_s().is_some(),
        rises: plan.ascent.rises(),
        deck_ready: deck.as_ref().is_none_or(crate::deck::DesignDeck::feasible),
    };
    let verdict = verdict::judge(
        mission,
        nominal,
        (!mission.uncertainty.is_zero())
            .then_some(same.or(own.as_ref()))
            .flatten(),
    );
    Ok(Sheet {
        mission_name: mission.name.clone(),
        mission_file: mission_file.to_string(),
        fingerprint: mission.model_fingerprint(),
        site: mission.site.name.clone(),
        water: model.column().describe(),
        max_descent_time_h: mission.limits.max_descent_time_h,
        max_subsidence_mm: mission.limits.max_subsidence_mm,
        design: *design,
        depth_m,
        assessment,
        plan,
        descent,
        monte_carlo: mc,
        verdict,
        calibrated_verdict: None,
        notes: Vec::new(),
        deck,
        logs: Vec::new(),
        log_miss: None,
        calibrated: None,
        shipped_calibrated: None,
        no_uncertainty: mission.uncertainty.is_zero(),
        drop: None,
    })
}

/// Renders the sheet as text in `format`.
pub fn render(sheet: &Sheet, format: SheetFormat) -> String {
    match format {
        SheetFormat::Html => html::html(sheet),
        SheetFormat::Markdown => markdown::markdown(sheet),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_escape_covers_the_five_characters() {
        assert_eq!(
            escape_html("<a href=\"x\">Tom & 'Jerry'</a>"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;"
        );
    }

    #[test]
    fn markdown_escape_keeps_tables_intact() {
        assert_eq!(escape_markdown("a|b *c* <d>"), "a\\|b \\*c\\* &lt;d&gt;");
        assert_eq!(escape_markdown("two\nlines"), "two lines");
    }
}
