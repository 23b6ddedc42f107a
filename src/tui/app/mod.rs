//! The planner's state and everything that changes it, one question per file:
//!
//! - [`state`]: what the screen holds — the mission being edited, the focus, the mode, the
//!   message, the terminal's size as the view measured it ([`Screen`]), and the figures shown
//!   ([`Derived`], the design map), as plain types.
//! - [`derive`]: what follows from the design — [`App::recompute`], the one place every figure
//!   shown is computed; [`figures`]: one design's figures and the caches of them kept
//!   between keystrokes, on [`cache`]'s per-design store.
//! - [`update`]: what a key does — [`Action`] and [`App::update`], the model switch, typed
//!   values, the Pareto pick.
//! - [`write`]: what is written — saving into the mission file and the pre-dive sheet;
//!   [`recovery`]: what is kept when a signal ends the planner, and offered next time.
//!
//! Edits change the mission's design and site depth only. Data flows one way: the view reads
//! the state; the terminal's size reaches the state as input ([`App::set_screen`], measured by
//! `view::screen`), so nothing here imports the view.

pub mod cache;
pub mod deck;
pub mod derive;
pub mod figures;
pub mod recovery;
pub mod state;
pub mod update;
pub mod write;

pub use cache::PerDesign;
pub use figures::{Caches, Figures, KEYSTROKE_SAMPLES, MONTE_CARLO_SEED, SERIES_POINTS};
pub use state::{
    App, BodyView, ChartMode, Coefficients, Derived, DesignMap, Field, MapQuantity, Message, Mode,
    ModelChoice, Options, Pane, ParetoSet, Screen, Series, Step, trim_number,
};
pub use update::Action;
pub use write::SHEET_SAMPLES;

#[cfg(test)]
mod tests;
