//! What a key does: the [`Action`]s the binding table produces and [`App::update`], which
//! applies them — moving the focus, adjusting and typing values, loading a Pareto point,
//! switching the model and the views. Saving and the sheet are in [`super::write`].

use crossterm::event::{Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::state::{
    App, BodyView, ChartMode, Coefficients, Field, MapQuantity, Mode, ModelChoice, Pane, Step,
    round_micro, trim_number,
};
use crate::mission::validate;
pub use crate::tui::action::Action;
use crate::tui::keys::{self, Scope};

impl App {
    /// Provides the Pareto set for the mission as it stands (its current depth): the shipped set
    /// when it belongs to this mission, otherwise a fresh NSGA-II run with the mission's
    /// settings (about 5 ms). Says on the message line what happened.
    pub fn recompute_pareto(&mut self) {
        if self.has_inventory() {
            return self.recompute_buildable_pareto();
        }
        let depth_m = self.mission.site.depth_m;
        match crate::optimize::set_for(&self.model_mission) {
            Ok(set) => {
                let n = set.points.len();
                self.set_pareto(set.points, depth_m);
                self.info(format!(
                    "Pareto set for {} m: {n} designs",
                    trim_number(depth_m, 0, 2)
                ));
            }
            Err(e) => {
                self.error(format!("no Pareto set: {e}"));
            }
        }
    }

    /// Checks `value` for `field` with the mission's validation rules and applies it.
    fn try_set(&mut self, field: Field, value: f64) -> Result<(), String> {
        // A refused value is echoed short (`1e90`, not 91 digits).
        let shown = |mut e: crate::mission::FieldError| {
            e.value = short_value(value);
            e.to_string()
        };
        let mut design = self.mission.design;
        match field {
            Field::Depth => {
                validate::depth(field.key(), value).map_err(shown)?;
                self.mission.site.depth_m = value;
                self.recompute();
                return Ok(());
            }
            Field::Spheres => {
                if value.fract() != 0.0 || !(0.0..=f64::from(u32::MAX)).contains(&value) {
                    return Err(format!(
                        "spheres = {}: must be a whole number from 1 to {}",
                        short_value(value),
                        validate::MAX_SPHERES
                    ));
                }
                // Whole and within u32 (checked above).
                let n = value as u32;
                validate::spheres(field.key(), n).map_err(|e| e.to_string())?;
                design.spheres = n;
            }
            Field::Ballast => {
                validate::ballast(field.key(), value).map_err(shown)?;
                design.ballast_kg = value;
            }
            Field::Plate => {
                validate::plate_area(field.key(), value).map_err(shown)?;
                design.plate_area_m2 = value;
            }
        }
        validate::design_in_mission("", &self.mission, &design).map_err(shown)?;
        self.mission.design = design;
        self.recompute();
        Ok(())
    }

    fn parse_typed(field: Field, text: &str) -> Result<f64, String> {
        let t = short_text(text.trim());
        match field {
            Field::Spheres => text.trim().parse::<u32>().map(f64::from).map_err(|_| {
                format!(
                    "spheres = `{t}`: must be a whole number from 1 to {}",
                    validate::MAX_SPHERES
                )
            }),
            _ => text
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("{} = `{t}`: not a number", field.key())),
        }
    }

    /// Handles one terminal event; returns whether the screen must be redrawn.
    pub fn handle_event(&mut self, event: &Event) -> bool {
        match event {
            Event::Key(k) if k.kind != KeyEventKind::Release => {
                self.handle_key(k);
                true
            }
            // The size itself reaches the app measured by the view (`App::set_screen`).
            Event::Resize(..) => true,
            _ => false,
        }
    }

    /// Handles one key press through the binding table.
    pub fn handle_key(&mut self, key: &KeyEvent) {
        if !self.screen.fits {
            self.handle_key_too_small(key);
            return;
        }
        let scope = self.scope();
        // Over a slow link an Esc and the next key arrive in one read and are parsed as
        // Alt+key. Where Alt+key means nothing, it is what editors over ssh take it for: Esc,
        // then the key.
        if key.modifiers.contains(KeyModifiers::ALT)
            && matches!(key.code, KeyCode::Char(_))
            && keys::lookup(scope, key).is_none()
        {
            self.handle_key(&KeyEvent::new(KeyCode::Esc, KeyModifiers::NONE));
            let mut plain = *key;
            plain.modifiers.remove(KeyModifiers::ALT);
            self.handle_key(&plain);
            return;
        }
        match keys::lookup(scope, key) {
            Some(action) => self.update(action),
            None => {
                if scope == Scope::Prompt
                    && let KeyCode::Char(c) = key.code
                    && !key.modifiers.intersects(KeyModifiers::CONTROL)
                {
                    self.update(Action::Input(c));
                }
            }
        }
    }

    /// While the terminal is too small for the main screen nothing hidden may change: only
    /// `q` and Ctrl+C act. Without unsaved changes they quit; with them the first press asks
    /// (the too-small screen says so) and the second quits without saving. A prompt open
    /// at that moment keeps what was typed.
    fn handle_key_too_small(&mut self, key: &KeyEvent) {
        let quit_key = match key.code {
            KeyCode::Char('c') => key.modifiers.contains(KeyModifiers::CONTROL),
            KeyCode::Char('q') => !key
                .modifiers
                .intersects(KeyModifiers::CONTROL | KeyModifiers::ALT),
            _ => false,
        };
        if !quit_key {
            return;
        }
        if !self.modified() || self.small_quit_armed {
            self.quit = true;
        } else {
            self.small_quit_armed = true;
        }
    }

    /// Applies one action.
    pub fn update(&mut self, action: Action) {
        if matches!(self.mode, Mode::Normal) {
            self.message = None;
        }
        // The question "save a failing design?" is answered by the same key right away.
        let failing_armed = std::mem::take(&mut self.save_failing_armed);
        if self.station_update(action) {
            return;
        }
        match action {
            Action::Interrupt => {
                if self.mode == Mode::ConfirmQuit || !self.modified() {
                    self.quit = true;
                } else {
                    self.mode = Mode::ConfirmQuit;
                }
            }
            Action::Quit => {
                if self.modified() {
                    self.mode = Mode::ConfirmQuit;
                } else {
                    self.quit = true;
                }
            }
            Action::QuitDiscard => self.quit = true,
            Action::SaveAndQuit => {
                if self.confirm_failing(failing_armed, "s") {
                    self.mode = Mode::Normal;
                    self.save(true);
                }
            }
            Action::ToggleHelp => {
                self.mode = if matches!(self.mode, Mode::Help | Mode::Log) {
                    Mode::Normal
                } else {
                    Mode::Help
                };
            }
            Action::ToggleLog => {
                self.mode = if self.mode == Mode::Log {
                    Mode::Normal
                } else {
                    Mode::Log
                };
            }
            Action::FocusNext
            | Action::FocusPrev
            | Action::Up
            | Action::Down
            | Action::First
            | Action::Last => self.navigate(action),
            Action::Adjust(dir, _)
                if self.has_inventory() && matches!(self.field, Field::Ballast | Field::Plate) =>
            {
                self.step_buildable(self.field, dir);
            }
            Action::Adjust(dir, step) => {
                let field = self.field;
                let value = round_micro(self.value(field) + f64::from(dir) * field.step(step));
                if let Err(e) = self.try_set(field, value) {
                    self.error(format!("not changed: {e}"));
                }
            }
            Action::StartEdit => {
                self.mode = Mode::EditValue {
                    field: self.field,
                    input: String::new(),
                    error: None,
                };
            }
            Action::Pick => self.pick(),
            Action::CycleChart => self.cycle_chart(),
            Action::RecomputePareto => self.recompute_pareto(),
            Action::ToggleModel => self.toggle_model(),
            Action::CycleView => self.cycle_view(),
            Action::ToggleMapQuantity => self.toggle_map_quantity(),
            Action::WriteSheet => {
                self.mode = Mode::SheetPath {
                    input: self.default_sheet_path().display().to_string(),
                    error: None,
                    overwrite_armed: false,
                };
            }
            Action::Save => {
                if self.confirm_failing(failing_armed, "s") {
                    self.save(false);
                }
            }
            Action::SaveAs => {
                if self.confirm_failing(failing_armed, "S") {
                    self.ask_path(false);
                }
            }
            Action::Input(c) => self.edit_text(Some(c)),
            Action::Backspace => self.edit_text(None),
            Action::Cancel => {
                if let Mode::Recover { path, .. } = &self.mode {
                    let kept = format!("kept {}: it is offered again next time", path.display());
                    self.info(kept);
                }
                self.mode = Mode::Normal;
            }
            Action::Restore => self.restore_recovery(),
            Action::Discard => self.discard_recovery(),
            // Only on the main screen (handled by `station_update`).
            Action::OpenStations => {}
            Action::Submit => self.submit(),
        }
    }

    /// Focus and cursor moves: Tab between panes, up and down a pane, to its first or last row.
    fn navigate(&mut self, action: Action) {
        match action {
            Action::FocusNext | Action::FocusPrev if self.view != BodyView::Charts => {
                self.focus = Pane::Design;
                self.info("the Pareto pane is hidden in this view: v shows it again");
            }
            Action::FocusNext | Action::FocusPrev => {
                self.focus = match self.focus {
                    Pane::Design => Pane::Pareto,
                    Pane::Pareto => Pane::Design,
                };
            }
            Action::Up => match self.focus {
                Pane::Design => self.field = self.field.prev(),
                Pane::Pareto => self.pareto_cursor = self.pareto_cursor.saturating_sub(1),
            },
            Action::Down => match self.focus {
                Pane::Design => self.field = self.field.next(),
                Pane::Pareto => {
                    let n = self.pareto.as_ref().map_or(0, |p| p.points.len());
                    self.pareto_cursor = (self.pareto_cursor + 1).min(n.saturating_sub(1));
                }
            },
            Action::First => self.pareto_cursor = 0,
            Action::Last => {
                let n = self.pareto.as_ref().map_or(0, |p| p.points.len());
                self.pareto_cursor = n.saturating_sub(1);
            }
            _ => {}
        }
    }

    /// The chart cycles depth → velocity → both.
    fn cycle_chart(&mut self) {
        self.chart = match self.chart {
            ChartMode::Depth => ChartMode::Velocity,
            ChartMode::Velocity => ChartMode::Both,
            ChartMode::Both => ChartMode::Depth,
        };
    }

    /// The body cycles charts → design map → whole dive.
    fn cycle_view(&mut self) {
        self.view = match self.view {
            BodyView::Charts => BodyView::Map,
            BodyView::Map => BodyView::Dive,
            BodyView::Dive => BodyView::Charts,
        };
        if self.view != BodyView::Charts {
            self.focus = Pane::Design;
        }
        self.recompute();
    }

    /// The design map shades descent time or subsidence.
    fn toggle_map_quantity(&mut self) {
        self.map_quantity = match self.map_quantity {
            MapQuantity::DescentTime => MapQuantity::Subsidence,
            MapQuantity::Subsidence => MapQuantity::DescentTime,
        };
        self.recompute();
        if self.view != BodyView::Map {
            self.info(format!(
                "the design map will shade {}: v opens it",
                self.map_quantity.name()
            ));
        }
    }

    /// Typing in a prompt: `Some(c)` appends, `None` deletes the last character.
    fn edit_text(&mut self, c: Option<char>) {
        let edit = |input: &mut String| match c {
            Some(c) => input.push(c),
            None => {
                input.pop();
            }
        };
        match &mut self.mode {
            Mode::EditValue { input, error, .. } => {
                edit(input);
                *error = None;
            }
            Mode::SavePath {
                input,
                error,
                overwrite_armed,
                ..
            }
            | Mode::SheetPath {
                input,
                error,
                overwrite_armed,
            } => {
                edit(input);
                *error = None;
                *overwrite_armed = false;
            }
            _ => {}
        }
    }

    /// The other side of the calibration switch: for a calibrated mission the values it had
    /// before ([`crate::calibrate::uncalibrated`]); otherwise the drag scale fitted to the
    /// first dive log for the design and depth the mission was loaded with.
    fn make_other_model(&self) -> Result<Coefficients, String> {
        if let Some(before) = crate::calibrate::uncalibrated(&self.mission) {
            return Ok(Coefficients::of(&before));
        }
        let Some(log) = self.logs.first() else {
            return Err(match &self.log_error {
                Some(e) => format!("no dive log to calibrate on ({e})"),
                None => "no dive log to calibrate on: the mission names none".to_string(),
            });
        };
        let mut flown = self.mission.clone();
        flown.design = self.logged.0;
        flown.site.depth_m = self.logged.1;
        crate::calibrate::calibrated_mission(&flown, log)
            .map(|m| Coefficients {
                calibrated: true,
                ..Coefficients::of(&m)
            })
            .map_err(|e| format!("calibration on {} failed: {e}", log.name))
    }

    /// `m`: switches the model between the mission's coefficients and the other set, and says
    /// on the message line how each predicts the logged dive.
    fn toggle_model(&mut self) {
        if self.other_model.is_none() {
            self.other_model = Some(self.make_other_model());
        }
        let other = match &self.other_model {
            Some(Ok(c)) => *c,
            Some(Err(e)) => {
                let e = e.clone();
                self.error(format!("model not switched: {e}"));
                return;
            }
            None => return,
        };
        let before_rms = self.derived.log_rms_m.first().copied();
        let before = self.coefficients.short();
        let mut model_mission = self.mission.clone();
        (self.model, self.coefficients) = match self.model {
            ModelChoice::Mission => {
                other.apply(&mut model_mission);
                model_mission.calibration = None;
                (ModelChoice::Other, other)
            }
            ModelChoice::Other => (ModelChoice::Mission, Coefficients::of(&self.mission)),
        };
        self.model_mission = model_mission;
        self.recompute();
        let landing = match self.derived.descent.outcome.landing_time_s() {
            Some(t) => format!("lands {:.0} min", t / 60.0),
            None => "does not land".to_string(),
        };
        let rms = match (self.derived.log_rms_m.first(), before_rms) {
            (Some(now), Some(was)) => {
                format!(" · log RMS {now:.0} m ({before}: {was:.0} m)")
            }
            _ => String::new(),
        };
        self.info(format!(
            "model: {} · {landing}{rms}",
            self.derived.model_label
        ));
    }

    fn pick(&mut self) {
        let Some(set) = &self.pareto else {
            self.error("no Pareto set yet: nothing to load");
            return;
        };
        let Some(point) = set.points.get(self.pareto_cursor).copied() else {
            self.error("the Pareto set is empty");
            return;
        };
        let n = set.points.len();
        // At the resolution the operator sets values (the fine step: 0.1 kg, 0.001 m²), so
        // what is shown is what is saved.
        let design = crate::mission::Design {
            spheres: point.design.spheres,
            ballast_kg: round_to(point.design.ballast_kg, Field::Ballast.step(Step::Fine)),
            plate_area_m2: round_to(point.design.plate_area_m2, Field::Plate.step(Step::Fine)),
        };
        match validate::design_in_mission("", &self.mission, &design) {
            Ok(()) => {
                self.mission.design = design;
                self.recompute();
                self.info(format!(
                    "loaded Pareto point {}/{n}: {} spheres, {} kg, {} m²",
                    self.pareto_cursor + 1,
                    design.spheres,
                    self.value_text(Field::Ballast),
                    self.value_text(Field::Plate),
                ));
            }
            Err(e) => self.error(format!("not loaded: {e}")),
        }
    }

    fn submit(&mut self) {
        match self.mode.clone() {
            Mode::SheetPath {
                input,
                overwrite_armed,
                ..
            } => self.submit_sheet(input, overwrite_armed),
            Mode::EditValue { field, input, .. } => {
                if input.trim().is_empty() {
                    self.mode = Mode::Normal;
                    self.info(format!(
                        "nothing typed: {} unchanged at {} {}",
                        field.label().to_lowercase(),
                        self.value_text(field),
                        field.unit()
                    ));
                    return;
                }
                match Self::parse_typed(field, &input).and_then(|v| self.try_set(field, v)) {
                    Ok(()) => {
                        self.mode = Mode::Normal;
                        self.info(format!(
                            "{} set to {} {}",
                            field.label(),
                            self.value_text(field),
                            field.unit()
                        ));
                    }
                    Err(e) => {
                        self.mode = Mode::EditValue {
                            field,
                            input,
                            error: Some(e),
                        };
                    }
                }
            }
            Mode::SavePath {
                input,
                overwrite_armed,
                quit_after,
                ..
            } => self.submit_save_path(input, overwrite_armed, quit_after),
            _ => {}
        }
    }
}

/// `value` rounded to a multiple of `step` (a power of ten), without binary noise
/// (`0.8916676014566115` to the 0.001 step gives `0.892`).
pub fn round_to(value: f64, step: f64) -> f64 {
    let decimals = (-step.log10()).round().max(0.0) as i32;
    let scale = 10f64.powi(decimals);
    let r = (value / step).round() * step;
    ((r * scale).round()) / scale
}

/// A number for a message: plain when short, in exponent form when it would take more than
/// a dozen characters (`1e90`, not 91 digits).
pub fn short_value(v: f64) -> String {
    let plain = format!("{v}");
    if plain.chars().count() <= 12 {
        plain
    } else {
        format!("{v:e}")
    }
}

/// Most characters of typed text echoed in a message.
pub const ECHO_CHARS: usize = 16;

/// Typed text for a message, at most [`ECHO_CHARS`] characters (then `…`).
pub fn short_text(text: &str) -> String {
    if text.chars().count() <= ECHO_CHARS {
        text.to_string()
    } else {
        let head: String = text.chars().take(ECHO_CHARS - 1).collect();
        format!("{head}…")
    }
}
