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

use crate::mission::Design;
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
    /// Further warnings the front end adds, printed with the checks' (e.g. the model missing
    /// its own dive log, [`crate::calibrate::miss`]).
    pub notes: Vec<String>,
    /// The deck's checks and loading list (schema-2 missions with a buoyancy budget).
    pub deck: Option<crate::deck::DesignDeck>,
}

/// Computes the sheet's figures for `design` at `depth_m`: the assessment, the dive plan with
/// `release_after_h` (default the mission's), the simulated descent, and a Monte Carlo when
/// `monte_carlo` is given. Costs about one descent simulation plus the Monte Carlo.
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
        assessment: physics::assess(model, design, depth_m),
        plan: plan::plan(model, design, depth_m, release_after_h),
        descent: physics::simulate(model, design, depth_m, 10.0),
        monte_carlo: mc,
        notes: Vec::new(),
        deck: crate::deck::design_deck(mission, design, depth_m),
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
