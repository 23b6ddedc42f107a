//! What a key asks the planner to do ([`Action`]) and how big an adjustment is ([`Step`]): the
//! words the binding table (`keys`) and the app (`app`) share. A leaf of `tui`, so the key
//! table can name actions and the app can look keys up without a circle; `app` re-exports both.

/// The size of an adjustment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// A tenth of a step.
    Fine,
    /// One step.
    Normal,
    /// Ten steps.
    Coarse,
}

/// What a key asks the app to do. Produced from the binding table (`keys::lookup`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Quit, asking first if there are unsaved changes.
    Quit,
    /// Ctrl+C: quit; with unsaved changes ask, and at that question quit without saving.
    Interrupt,
    /// Open or close the help overlay.
    ToggleHelp,
    /// Open or close the message log: every message in full, the design's notes and the
    /// whole dive.
    ToggleLog,
    /// Focus the next pane.
    FocusNext,
    /// Focus the previous pane.
    FocusPrev,
    /// Previous field / faster Pareto point.
    Up,
    /// Next field / slower Pareto point.
    Down,
    /// Pareto cursor to the first point.
    First,
    /// Pareto cursor to the last point.
    Last,
    /// Change the selected field by `dir` (−1 or +1) steps of the given size.
    Adjust(i8, Step),
    /// Start typing an exact value for the selected field.
    StartEdit,
    /// Load the Pareto point under the cursor into the design.
    Pick,
    /// Cycle the chart mode.
    CycleChart,
    /// Switch the model between the mission's coefficients and the calibrated (or paper's) set.
    ToggleModel,
    /// Cycle the right-hand view: charts and Pareto, design map, whole dive.
    CycleView,
    /// Write the pre-dive sheet for the current design (asks for the path).
    WriteSheet,
    /// Toggle what the design map shades: descent time or subsidence.
    ToggleMapQuantity,
    /// Recompute the Pareto set for the current depth (NSGA-II with the mission's settings).
    RecomputePareto,
    /// Save into the mission file (asks a path for the embedded default).
    Save,
    /// Save to a new file.
    SaveAs,
    /// A character typed into a prompt.
    Input(char),
    /// Delete the last typed character.
    Backspace,
    /// Submit the prompt.
    Submit,
    /// Leave the prompt or question without changing anything.
    Cancel,
    /// Quit without saving (at the question).
    QuitDiscard,
    /// Save, then quit (at the question).
    SaveAndQuit,
    /// Open the station list (a cruise given with `--stations`).
    OpenStations,
    /// Load the design kept in the recovery file (at the offer) and remove the file.
    Restore,
    /// Remove the recovery file without loading it (at the offer).
    Discard,
}
