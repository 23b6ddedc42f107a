//! What the screen holds: the mission being edited, which pane and field have the focus, what
//! the user is doing, the message line, and the terminal's size as the view measured it.

use ratatui::symbols::Marker;

use crate::divelog::DiveLog;
use crate::mission::load::Source;
use crate::mission::{Design, Mission};
use crate::optimize::ParetoPoint;
use crate::physics::{Assessment, Descent};
pub use crate::tui::action::Step;
use crate::tui::keys::Scope;

/// One of the four values in the design pane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Water depth at the site, m (`site.depth_m`).
    Depth,
    /// Number of flotation spheres (`design.spheres`).
    Spheres,
    /// Ballast mass, kg (`design.ballast_kg`).
    Ballast,
    /// Plate area, m² (`design.plate_area_m2`).
    Plate,
}

impl Field {
    /// The fields in screen order.
    pub const ALL: [Field; 4] = [Field::Depth, Field::Spheres, Field::Ballast, Field::Plate];

    /// Label in the design pane.
    pub fn label(self) -> &'static str {
        match self {
            Field::Depth => "Depth",
            Field::Spheres => "Spheres",
            Field::Ballast => "Ballast",
            Field::Plate => "Plate",
        }
    }

    /// Unit of the value.
    pub fn unit(self) -> &'static str {
        match self {
            Field::Depth => "m",
            Field::Spheres => "",
            Field::Ballast => "kg",
            Field::Plate => "m²",
        }
    }

    /// The key used in validation messages.
    pub fn key(self) -> &'static str {
        match self {
            Field::Depth => "depth_m",
            Field::Spheres => "spheres",
            Field::Ballast => "ballast_kg",
            Field::Plate => "plate_area_m2",
        }
    }

    /// The step of one key press, in the field's unit: depth 10 m, spheres 1, ballast 1 kg,
    /// plate 0.01 m²; coarse is ten steps, fine a tenth (spheres always move by one).
    pub fn step(self, step: Step) -> f64 {
        let base = match self {
            Field::Depth => 10.0,
            Field::Spheres => return 1.0,
            Field::Ballast => 1.0,
            Field::Plate => 0.01,
        };
        match step {
            Step::Fine => base / 10.0,
            Step::Normal => base,
            Step::Coarse => base * 10.0,
        }
    }

    pub(super) fn next(self) -> Field {
        match self {
            Field::Depth => Field::Spheres,
            Field::Spheres => Field::Ballast,
            Field::Ballast => Field::Plate,
            Field::Plate => Field::Depth,
        }
    }

    pub(super) fn prev(self) -> Field {
        match self {
            Field::Depth => Field::Plate,
            Field::Spheres => Field::Depth,
            Field::Ballast => Field::Spheres,
            Field::Plate => Field::Ballast,
        }
    }
}

/// Which pane has the focus.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pane {
    /// The design values.
    Design,
    /// The Pareto picker.
    Pareto,
}

/// Which descent curves are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartMode {
    /// Depth against time.
    Depth,
    /// Velocity against time.
    Velocity,
    /// Both, one above the other.
    Both,
}

/// What the right-hand side of the screen shows (`v` cycles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyView {
    /// The descent chart and the Pareto picker.
    Charts,
    /// The design map: a heat map over ballast × plate area (paper Figure 5).
    Map,
    /// The whole dive: ascent, surfacing, drift with a plan view, the Monte Carlo.
    Dive,
}

/// What the design map shades (`t` toggles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapQuantity {
    /// Steady descent time, h (Eq. 11).
    DescentTime,
    /// Subsidence, mm (Eq. 12).
    Subsidence,
}

impl MapQuantity {
    /// The name in the map's title.
    pub fn name(self) -> &'static str {
        match self {
            MapQuantity::DescentTime => "descent time",
            MapQuantity::Subsidence => "subsidence",
        }
    }

    /// The unit.
    pub fn unit(self) -> &'static str {
        match self {
            MapQuantity::DescentTime => "h",
            MapQuantity::Subsidence => "mm",
        }
    }

    /// The value of a cell, if it has one (it sinks).
    pub fn of(self, cell: &crate::sweep::Cell) -> Option<f64> {
        match self {
            MapQuantity::DescentTime => cell.descent_time_h,
            MapQuantity::Subsidence => cell.subsidence_mm,
        }
    }
}

/// Which coefficients the model uses: the mission file's, or the other side of the
/// calibration switch (`m`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    /// The mission file's own drag scale and added mass.
    Mission,
    /// The other set: calibrated on the first dive log for an uncalibrated mission, the
    /// pre-calibration (paper's) values for a calibrated one.
    Other,
}

/// The coefficients the calibration switch changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Scale on every drag term, dimensionless (`drag.scale`; 1 = the paper's Eq. 6, 7).
    pub drag_scale: f64,
    /// Added mass in heave, kg (`lander.added_mass_kg`; Table 3).
    pub added_mass_kg: f64,
    /// Net-weight correction, kg (`lander.weight_trim_kg`; 0 in the paper).
    pub weight_trim_kg: f64,
    /// Whether these come from a calibration on a dive log.
    pub calibrated: bool,
}

impl Coefficients {
    /// The coefficients `mission` uses.
    pub fn of(mission: &Mission) -> Self {
        Coefficients {
            drag_scale: mission.drag.scale,
            added_mass_kg: mission.lander.added_mass_kg,
            weight_trim_kg: mission.lander.weight_trim_kg,
            calibrated: mission.calibration.is_some(),
        }
    }

    /// How the title names the model: `paper`, `calibrated (drag ×0.45)`,
    /// `calibrated (trim +72.3 kg)` or `drag ×0.80`.
    pub fn label(&self) -> String {
        if self.calibrated && self.weight_trim_kg != 0.0 && self.drag_scale == 1.0 {
            format!("calibrated (trim {:+.1} kg)", self.weight_trim_kg)
        } else if self.calibrated {
            format!("calibrated (drag ×{:.2})", self.drag_scale)
        } else if self.drag_scale == 1.0 {
            "paper".to_string()
        } else {
            format!("drag ×{:.2}", self.drag_scale)
        }
    }

    /// One word for the set: `paper`, `calibrated` or `drag ×0.80`.
    pub fn short(&self) -> String {
        if self.calibrated {
            "calibrated".to_string()
        } else {
            self.label()
        }
    }

    pub(super) fn apply(&self, mission: &mut Mission) {
        mission.drag.scale = self.drag_scale;
        mission.lander.added_mass_kg = self.added_mass_kg;
        mission.lander.weight_trim_kg = self.weight_trim_kg;
    }
}

/// What the user is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    /// The main screen.
    Normal,
    /// The help overlay is open.
    Help,
    /// Typing an exact value for a field.
    EditValue {
        /// The field being typed.
        field: Field,
        /// What has been typed.
        input: String,
        /// Why the last submitted value was refused.
        error: Option<String>,
    },
    /// Typing the path to write the pre-dive sheet to.
    SheetPath {
        /// What has been typed (starts with the default path).
        input: String,
        /// Why the last submitted path was refused, or the overwrite question.
        error: Option<String>,
        /// The typed path exists and Enter was pressed once: a second Enter overwrites it.
        overwrite_armed: bool,
    },
    /// Typing the path to save to.
    SavePath {
        /// What has been typed.
        input: String,
        /// Why the last submitted path was refused, or the overwrite question.
        error: Option<String>,
        /// The typed path exists and Enter was pressed once: a second Enter overwrites it.
        overwrite_armed: bool,
        /// Quit after a successful save.
        quit_after: bool,
    },
    /// The message log is open.
    Log,
    /// Asked whether to quit with unsaved changes.
    ConfirmQuit,
    /// The station list is open; the cursor is on `cursor`.
    Stations {
        /// Index of the selected station.
        cursor: usize,
    },
    /// Offered the unsaved design a signal (or a lost terminal) left in a recovery file.
    Recover {
        /// The recovery file.
        path: std::path::PathBuf,
        /// Its design.
        design: Design,
        /// Its water depth, m.
        depth_m: f64,
    },
}

/// Display options from the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Chart marker (`--marker`).
    pub marker: Marker,
    /// Whether colours are used (false under `NO_COLOR` / `--no-color`).
    pub color: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            marker: Marker::Braille,
            color: true,
        }
    }
}

/// Messages kept in the log (`M`).
pub const HISTORY_LEN: usize = 100;

/// A one-line message under the panes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    /// The text.
    pub text: String,
    /// Whether it reports a problem.
    pub error: bool,
}

/// A Pareto set as held by the planner: its points sorted by descent time (the front from
/// fastest to slowest) and the water depth it was computed for, m.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoSet {
    /// The points, fastest descent first.
    pub points: Vec<ParetoPoint>,
    /// Water depth the set was computed for, m (descent time scales with it, Eq. 11).
    pub depth_m: f64,
    /// The model the set was computed with.
    pub model: ModelChoice,
}

pub use super::figures::Series;

/// The terminal's size as the view measures it (`view::screen`): the state takes it as input
/// and never asks the view, so data flows one way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Screen {
    /// Columns × rows.
    pub size: (u16, u16),
    /// Whether the main screen fits (otherwise the "terminal too small" screen is shown).
    pub fits: bool,
    /// Cells of the design map at this size: ballast columns × plate rows.
    pub map_grid: (usize, usize),
}

impl Default for Screen {
    /// The smallest main screen, 80×24, until the view measures the terminal.
    fn default() -> Self {
        Screen {
            size: (80, 24),
            fits: true,
            map_grid: (36, 15),
        }
    }
}

/// The planner.
#[derive(Debug, Clone)]
pub struct App {
    /// The mission; the design pane edits `design` and `site.depth_m`.
    pub mission: Mission,
    /// Which coefficients the model uses (`m` switches).
    pub model: ModelChoice,
    /// The coefficients in use (the chosen side of the switch).
    pub coefficients: Coefficients,
    /// The other side of the switch, made on the first `m` (calibrating takes a few ms); the
    /// error says why there is none.
    pub other_model: Option<Result<Coefficients, String>>,
    /// The mission with the chosen model's coefficients: what every figure is computed with.
    /// Its design and depth follow `mission`'s in [`App::recompute`].
    pub model_mission: Mission,
    /// The design and depth the mission was loaded with: the dive its logs recorded.
    pub logged: (Design, f64),
    /// Where the mission came from (its text is what saving edits).
    pub source: Source,
    /// Dive logs named by the mission.
    pub logs: Vec<DiveLog>,
    /// Why the dive logs could not be read, if they could not.
    pub log_error: Option<String>,
    /// The Pareto set, `None` until one is provided (see [`App::set_pareto`]).
    pub pareto: Option<ParetoSet>,
    /// Index of the Pareto cursor in `pareto.points`.
    pub pareto_cursor: usize,
    /// Display options.
    pub options: Options,
    /// The focused pane.
    pub focus: Pane,
    /// The selected field of the design pane.
    pub field: Field,
    /// Which curves the chart shows.
    pub chart: ChartMode,
    /// What the right-hand side shows.
    pub view: BodyView,
    /// What the design map shades.
    pub map_quantity: MapQuantity,
    /// The terminal's size as the view measured it (the map's resolution follows it).
    pub screen: Screen,
    /// What the user is doing.
    pub mode: Mode,
    /// The message line.
    pub message: Option<Message>,
    /// Every message shown, oldest first (at most [`HISTORY_LEN`]).
    pub history: std::collections::VecDeque<Message>,
    /// The design and depth as last saved or loaded.
    pub(super) saved: (Design, f64),
    /// Set when the app should end.
    pub(super) quit: bool,
    /// While the terminal is too small: `q` or Ctrl+C was pressed once with unsaved changes,
    /// so the next press quits without saving.
    pub small_quit_armed: bool,
    /// Saving was asked for a design that fails a check: the same key again saves it.
    pub save_failing_armed: bool,
    /// Everything shown, derived from the mission.
    pub derived: Derived,
    /// The cruise's stations (`--stations`), each with the design planned for it.
    pub stations: Vec<StationEntry>,
    /// What [`App::recompute`] keeps between keystrokes, keyed by what it depends on.
    pub caches: super::figures::Caches,
}

/// Formats `v` with at least `min` and at most `max` decimals, dropping trailing zeros beyond
/// `min`.
pub fn trim_number(v: f64, min: usize, max: usize) -> String {
    let mut s = format!("{v:.max$}");
    if max > min && s.contains('.') {
        let keep = s.find('.').map_or(s.len(), |dot| dot + 1 + min);
        while s.len() > keep && s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    s
}

pub(super) fn round_micro(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

impl App {
    /// A planner on `mission` from `source`, with its dive logs (or why they failed) and no
    /// Pareto set.
    pub fn new(
        mission: Mission,
        source: Source,
        logs: Result<Vec<DiveLog>, String>,
        options: Options,
    ) -> Self {
        let (logs, log_error) = match logs {
            Ok(l) => (l, None),
            Err(e) => (Vec::new(), Some(e)),
        };
        let saved = (mission.design, mission.site.depth_m);
        let mut caches = super::figures::Caches::default();
        let derived = Self::derive(
            (&mission, &mut caches),
            &logs,
            None,
            saved,
            (
                Self::log_rms(&mission, &logs, saved),
                Self::log_miss(&mission, &logs, saved),
                saved,
            ),
            (ModelChoice::Mission, Coefficients::of(&mission)),
            None,
        );
        App {
            model: ModelChoice::Mission,
            coefficients: Coefficients::of(&mission),
            other_model: None,
            model_mission: mission.clone(),
            logged: saved,
            mission,
            source,
            logs,
            log_error,
            pareto: None,
            pareto_cursor: 0,
            options,
            focus: Pane::Design,
            field: Field::Depth,
            chart: ChartMode::Depth,
            view: BodyView::Charts,
            map_quantity: MapQuantity::DescentTime,
            screen: Screen::default(),
            mode: Mode::Normal,
            message: None,
            history: std::collections::VecDeque::new(),
            saved,
            quit: false,
            small_quit_armed: false,
            save_failing_armed: false,
            derived,
            stations: Vec::new(),
            caches,
        }
    }

    /// Whether the app has been asked to end.
    pub fn should_quit(&self) -> bool {
        self.quit
    }

    /// Whether the design or depth differs from the saved one.
    pub fn modified(&self) -> bool {
        self.derived.modified
    }

    /// The key context: which bindings apply now.
    pub fn scope(&self) -> Scope {
        match self.mode {
            Mode::Normal => match self.focus {
                Pane::Design => Scope::Design,
                Pane::Pareto => Scope::Pareto,
            },
            Mode::Help | Mode::Log => Scope::Help,
            Mode::EditValue { .. } | Mode::SavePath { .. } | Mode::SheetPath { .. } => {
                Scope::Prompt
            }
            Mode::ConfirmQuit => Scope::Confirm,
            // The list moves and picks like the Pareto pane (↑↓, Enter); `o` closes it.
            Mode::Stations { .. } => Scope::Pareto,
            Mode::Recover { .. } => Scope::Recover,
        }
    }

    /// The value of `field` in the mission.
    pub fn value(&self, field: Field) -> f64 {
        match field {
            Field::Depth => self.mission.site.depth_m,
            Field::Spheres => f64::from(self.mission.design.spheres),
            Field::Ballast => self.mission.design.ballast_kg,
            Field::Plate => self.mission.design.plate_area_m2,
        }
    }

    /// The value of `field` as shown, without unit.
    pub fn value_text(&self, field: Field) -> String {
        let v = self.value(field);
        match field {
            Field::Depth => trim_number(v, 0, 2),
            Field::Spheres => format!("{v:.0}"),
            Field::Ballast => trim_number(v, 1, 3),
            Field::Plate => trim_number(v, 2, 4),
        }
    }

    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.say(text.into(), false);
    }

    pub(super) fn error(&mut self, text: impl Into<String>) {
        self.say(text.into(), true);
    }

    /// Shows a message on the message line and keeps it in the log (the last
    /// [`HISTORY_LEN`]), where a message too long for the line is read in full.
    fn say(&mut self, text: String, error: bool) {
        let m = Message { text, error };
        if self.history.len() >= HISTORY_LEN {
            self.history.pop_front();
        }
        self.history.push_back(m.clone());
        self.message = Some(m);
    }
}

/// The design map as shown: the sweep over ballast (columns) × plate area (rows) at the current
/// sphere count, depth and model, the shading bands, and where the current design and the
/// Pareto set's designs with that sphere count fall.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMap {
    /// The sweep: x = ballast, kg; y = plate area, m² (row 0 the smallest).
    pub sweep: crate::sweep::Sweep,
    /// What is shaded.
    pub quantity: MapQuantity,
    /// Band edges in the quantity's unit, increasing: band `k` is `edges[k]..edges[k+1]`,
    /// over the values of the cells that pass every check.
    pub edges: [f64; 5],
    /// The current design's cell (column, row), if it lies on the map.
    pub mark: Option<(usize, usize)>,
    /// Cells of the Pareto set's designs with the current sphere count.
    pub pareto_cells: Vec<(usize, usize)>,
}

/// Everything the screen shows, derived from the mission in [`App::recompute`].
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// The steady assessment with the three checks (Eq. 11, 12, 14-16).
    pub assessment: Assessment,
    /// The simulated descent from rest (Eq. 3).
    pub descent: Descent,
    /// The sample interval used for the series, s.
    pub sample_interval_s: f64,
    /// Model depth against time: (t min, −depth m), depth plotted downward.
    pub depth_series: Vec<(f64, f64)>,
    /// Model velocity against time: (t min, v m/s).
    pub velocity_series: Vec<(f64, f64)>,
    /// Dive-log fixes: (t min, −depth m).
    pub log_depth: Vec<(f64, f64)>,
    /// Dive-log mean velocity between consecutive fixes: (t min at the midpoint, v m/s).
    pub log_velocity: Vec<(f64, f64)>,
    /// Per dive log, the model's RMS depth error at its fixes, m, for the design and depth the
    /// mission was loaded with (the dive the log recorded), with the model in use.
    pub log_rms_m: Vec<f64>,
    /// Whether the model in use misses a dive log's landing by more than 10 %, with the
    /// calibrated figure ([`crate::calibrate::miss`]); like `log_rms_m` it changes only with
    /// the model, so it is computed at load and on `m`, never per keystroke.
    pub log_miss: Option<crate::calibrate::miss::LogMiss>,
    /// Beside the model in use, where it misses a dive log: the model calibrated to the logs
    /// for the design on screen ([`crate::calibrate::miss::beside`]; the fit itself is in
    /// `log_miss`, so a keystroke costs one assessment and one descent more).
    pub calibrated: Option<crate::calibrate::miss::Beside>,
    /// The dive the logs recorded (the design and depth the mission was loaded with, or a
    /// log's own `# dive:` line): the RMS figures and the log-miss line are about it.
    pub logged: (Design, f64),
    /// Whether the design and depth on screen are the logged dive's.
    pub on_log_dive: bool,
    /// The model in use, as the title names it (`paper`, `calibrated (drag ×0.45)`).
    pub model_label: String,
    /// The coefficients everything here was computed with.
    pub coefficients: Coefficients,
    /// The design map when it is shown (or why it cannot be made).
    pub map: Option<Result<DesignMap, String>>,
    /// The whole dive: ascent, surfacing (with the mission's planned bottom time), drift.
    pub plan: crate::plan::DivePlan,
    /// The Monte Carlo over the mission's declared uncertainties ([`KEYSTROKE_SAMPLES`](super::KEYSTROKE_SAMPLES)
    /// samples); `None` when the mission declares none.
    pub monte_carlo: Option<Result<crate::montecarlo::MonteCarlo, String>>,
    /// The Monte Carlo's arrival-time band around the descent curve: (t min, −depth m) of the
    /// 5th and of the 95th percentile at each band depth.
    pub band: (Series, Series),
    /// Time axis end, min (covers the model and the logs).
    pub t_max_min: f64,
    /// Velocity axis end, m/s.
    pub v_max_m_s: f64,
    /// Per field (in [`Field::ALL`] order), a short flag when the value lies outside the
    /// search space (`search`) or the plate-factor fit (`fit`).
    pub flags: [Option<&'static str>; 4],
    /// The flags in full, one sentence each.
    pub notes: Vec<String>,
    /// Whether the design or depth differs from what was last saved or loaded.
    pub modified: bool,
    /// Whether the Pareto set was computed for another depth than the site's now, or with the
    /// other model.
    pub pareto_stale: bool,
    /// The Pareto set's points as (descent time h, subsidence mm).
    pub front: Vec<(f64, f64)>,
    /// The current design as (descent time h, subsidence mm), if it sinks.
    pub current_point: Option<(f64, f64)>,
}

/// One station of the cruise as the planner holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct StationEntry {
    /// Station name.
    pub name: String,
    /// Depth, m.
    pub depth_m: f64,
    /// The design the cruise plan chose for it (`None`: the deck cannot load it).
    pub design: Option<crate::mission::Design>,
}
