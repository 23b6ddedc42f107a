//! Trust from field data: the model against dive logs ([`compare`]), calibration of the drag
//! scale and added mass from a log ([`fit`]), and refits of the paper's coefficients from CFD or
//! tank tables ([`coeffs`]: Eq. 6/7, Eq. 9, Table 3). Pure: text and values in, values out.
//!
//! For the TUI: [`compare::log_rms_m`] gives the RMS error of a mission's descent against a
//! log, [`compare::model_depths_m`] the model's depth at each fix, [`calibrated_mission`] the
//! mission with its drag scale fitted to a log, and [`uncalibrated`] the paper's values back
//! from a calibrated file.

pub mod coeffs;
pub mod compare;
pub mod fit;
pub mod miss;

pub use compare::{Comparison, Window, compare, log_rms_m};
pub use fit::{
    Calibration, Dive, DiveFit, FitError, FitKind, FitOptions, Parameter, calibrate,
    calibrate_dives, calibrate_with,
};

use crate::divelog::DiveLog;
use crate::mission::save::{self, Edit, SaveError};
use crate::mission::schema::CalibrationRecord;
use crate::mission::{Design, Mission};

/// Why a comparison or calibration could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// The comparison itself failed (a bad window).
    #[error(transparent)]
    Compare(#[from] compare::CompareError),
    /// The fit was refused.
    #[error(transparent)]
    Fit(#[from] FitError),
}

/// The weight trim is preferred to the drag scale only when it fits the logs with an RMS error
/// lower by more than this fraction (otherwise the drag scale, DESIGN.md §2 item 2).
pub const PREFER_TRIM_RMS_FRACTION: f64 = 0.05;

/// The one-parameter calibration the logs prefer: the drag scale, unless the weight trim fits
/// them clearly better (RMS lower by more than [`PREFER_TRIM_RMS_FRACTION`]). With one dive the
/// two cannot be told apart ([`fit`] module docs), so this picks the one whose shape follows
/// the log: through a water column the paper's small net weight falls with depth and a drag
/// fit keeps it small, so the model slows where the 2021 log speeds up; a trim makes the
/// weight large against its change. Used by the planner's calibration switch and the
/// "model misses its log" line ([`miss`]).
pub fn preferred_calibration(
    mission: &Mission,
    dives: &[Dive<'_>],
) -> Result<Calibration, CalibrationError> {
    let options = FitOptions::default();
    let drag = calibrate_dives(mission, dives, FitKind::Drag, options);
    let trim = calibrate_dives(mission, dives, FitKind::WeightTrim, options);
    match (drag, trim) {
        (Ok(d), Ok(t)) => Ok(
            if t.rms_after_m() < (1.0 - PREFER_TRIM_RMS_FRACTION) * d.rms_after_m() {
                t
            } else {
                d
            },
        ),
        (Ok(d), Err(_)) => Ok(d),
        (Err(_), Ok(t)) => Ok(t),
        (Err(e), Err(_)) => Err(e),
    }
}

/// The mission calibrated on `log` (the mission's own design and site depth) with the
/// [`preferred_calibration`]: what the TUI switches to when the operator asks for the
/// calibrated prediction.
pub fn calibrated_mission(mission: &Mission, log: &DiveLog) -> Result<Mission, CalibrationError> {
    let dive = Dive {
        design: mission.design,
        depth_m: mission.site.depth_m,
        log,
    };
    preferred_calibration(mission, &[dive]).map(|c| c.mission)
}

/// For a calibrated mission (one with a `[calibration]` table), the mission with the values it
/// had before calibration (`drag.scale`, `lander.added_mass_kg` from the table) and without the
/// table: the other side of the TUI's switch when the loaded file is the calibrated one.
/// `None` for an uncalibrated mission.
pub fn uncalibrated(mission: &Mission) -> Option<Mission> {
    let record = mission.calibration.as_ref()?;
    let mut m = mission.clone();
    m.drag.scale = record.drag_scale_before;
    m.lander.added_mass_kg = record.added_mass_before_kg;
    m.lander.weight_trim_kg = record.weight_trim_before_kg;
    m.calibration = None;
    Some(m)
}

/// Where a calibration came from, as recorded in the calibrated file.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The calibrated mission's file (or `<embedded default>`).
    pub base_file: String,
    /// The log as the user named it (or as the mission names it).
    pub log: String,
    /// The command that made the calibration.
    pub command: String,
}

/// The `[calibration]` record for `calibration` of `base`.
pub fn record(
    base: &Mission,
    calibration: &Calibration,
    provenance: &Provenance,
) -> CalibrationRecord {
    CalibrationRecord {
        log: provenance.log.clone(),
        fit: calibration.fit.name().to_string(),
        base_mission: format!("{} ({})", base.name, provenance.base_file),
        base_fingerprint: base.model_fingerprint(),
        command: provenance.command.clone(),
        fixes: calibration.fixes(),
        drag_scale_before: calibration.drag_scale_before,
        added_mass_before_kg: calibration.added_mass_before_kg,
        weight_trim_before_kg: calibration.weight_trim_before_kg,
        rms_before_m: round_tenth(calibration.rms_before_m()),
        rms_after_m: round_tenth(calibration.rms_after_m()),
    }
}

/// Rounds to one decimal (the nearest double to the decimal, so files print it plainly).
fn round_tenth(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// The name a calibrated mission gets: the base name with ` (calibrated)`, once.
pub fn calibrated_name(name: &str) -> String {
    if name.ends_with("(calibrated)") {
        name.to_string()
    } else {
        format!("{name} (calibrated)")
    }
}

/// The calibrated mission file: `base_text` (the mission calibrated, `file` names it in errors)
/// with the fitted values, a comment beside each, the new name and a `[calibration]` provenance
/// table; every other line and comment kept.
pub fn calibrated_text(
    base_text: &str,
    file: &str,
    base: &Mission,
    calibration: &Calibration,
    provenance: &Provenance,
) -> Result<String, SaveError> {
    let rec = record(base, calibration, provenance);
    let mut edits = vec![Edit::Text("name", calibrated_name(&base.name))];
    for p in calibration.fit.fitted() {
        let before = p.get(base);
        let after = calibration.value(*p);
        edits.push(Edit::Float(p.key(), after));
        edits.push(Edit::Note(
            p.key(),
            format!(
                "calibrated by `{}` on {}: RMS {:.1} -> {:.1} m; was {before:?}",
                provenance.command, provenance.log, rec.rms_before_m, rec.rms_after_m,
            ),
        ));
    }
    edits.extend([
        Edit::Text("calibration.log", rec.log),
        Edit::Text("calibration.fit", rec.fit),
        Edit::Text("calibration.base_mission", rec.base_mission),
        Edit::Text("calibration.base_fingerprint", rec.base_fingerprint),
        Edit::Text("calibration.command", rec.command),
        Edit::Integer("calibration.fixes", rec.fixes as i64),
        Edit::Float("calibration.drag_scale_before", rec.drag_scale_before),
        Edit::Float("calibration.added_mass_before_kg", rec.added_mass_before_kg),
    ]);
    if rec.weight_trim_before_kg != 0.0
        || calibration
            .fit
            .fitted()
            .contains(&fit::Parameter::WeightTrim)
    {
        edits.push(Edit::Float(
            "calibration.weight_trim_before_kg",
            rec.weight_trim_before_kg,
        ));
    }
    edits.extend([
        Edit::Float("calibration.rms_before_m", rec.rms_before_m),
        Edit::Float("calibration.rms_after_m", rec.rms_after_m),
        Edit::Note(
            "calibration",
            "Where this mission's calibration came from, written by `lander calibrate`.\n\
             The model uses drag.scale, lander.added_mass_kg and lander.weight_trim_kg; this \
             table only records them."
                .into(),
        ),
    ]);
    save::apply(base_text, &edits, file)
}

/// What to calibrate: a mission's design at a depth against a log.
#[derive(Debug, Clone, Copy)]
pub struct Job<'a> {
    /// The mission calibrated.
    pub mission: &'a Mission,
    /// The design the log was recorded with.
    pub design: Design,
    /// Water depth of the logged dive, m.
    pub depth_m: f64,
    /// The log.
    pub log: &'a DiveLog,
    /// What to fit.
    pub fit: FitKind,
    /// Iteration settings.
    pub options: FitOptions,
}

/// Calibrates `job` and returns the calibration with the calibrated file's text (made from
/// `base_text`, the mission's text; `file` names it): the library path behind
/// `lander calibrate --write`, and the one the test that keeps the shipped calibrated mission
/// current calls. `reload` reads a mission text back (the loader's `load::parse_with`,
/// with the mission's cast): the calibrated text must load back as the fitted model.
pub fn calibrate_to_text(
    base_text: &str,
    file: &str,
    job: &Job<'_>,
    provenance: &Provenance,
    reload: &dyn Fn(&str) -> Result<Mission, String>,
) -> Result<(Calibration, String), String> {
    let dive = Dive {
        design: job.design,
        depth_m: job.depth_m,
        log: job.log,
    };
    calibrate_dives_to_text(
        base_text,
        file,
        job.mission,
        &[dive],
        job.fit,
        job.options,
        provenance,
        reload,
    )
}

/// Like [`calibrate_to_text`] for several dives fitted together (`lander calibrate --log A
/// --log B`).
#[allow(clippy::too_many_arguments)]
pub fn calibrate_dives_to_text(
    base_text: &str,
    file: &str,
    mission: &Mission,
    dives: &[Dive<'_>],
    fit: FitKind,
    options: FitOptions,
    provenance: &Provenance,
    reload: &dyn Fn(&str) -> Result<Mission, String>,
) -> Result<(Calibration, String), String> {
    let c = calibrate_dives(mission, dives, fit, options).map_err(|e| e.to_string())?;
    let text =
        calibrated_text(base_text, file, mission, &c, provenance).map_err(|e| e.to_string())?;
    // The file must load back as the calibrated mission before anyone writes it.
    let reloaded = reload(&text)?;
    if reloaded.drag != c.mission.drag || reloaded.lander != c.mission.lander {
        return Err(format!(
            "{file}: the calibrated text does not load back as the fitted model"
        ));
    }
    Ok((c, text))
}
