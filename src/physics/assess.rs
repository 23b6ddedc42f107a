//! The steady-state assessment of a design: terminal velocity, descent time, subsidence and the
//! paper's three constraint checks (Eq. 14-16) with signed margins.

use super::lander;
use super::model::{Kind, Model};
pub use super::steady::{Steady, paper_steady, subsidence_mm};
use crate::mission::Design;

/// Which constraint a check is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// Net weight in water is positive (Eq. 14).
    Sinks,
    /// Steady descent time within the limit (Eq. 15).
    DescentTime,
    /// Subsidence within the limit (Eq. 16).
    Subsidence,
}

impl CheckKind {
    /// Name used in JSON and CSV.
    pub fn name(self) -> &'static str {
        match self {
            CheckKind::Sinks => "sinks",
            CheckKind::DescentTime => "descent_time",
            CheckKind::Subsidence => "subsidence",
        }
    }

    /// Unit of the value, limit and margin.
    pub fn unit(self) -> &'static str {
        match self {
            CheckKind::Sinks => "kg",
            CheckKind::DescentTime => "h",
            CheckKind::Subsidence => "mm",
        }
    }
}

/// One constraint check. The margin is signed: positive passes, negative fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// Which constraint.
    pub kind: CheckKind,
    /// The design's value (net weight in water in kg, time in h, subsidence in mm); `None` when
    /// it does not exist (a lander that floats has no descent time).
    pub value: Option<f64>,
    /// The limit: 0 kg (sinks: value must exceed it), max time h, max subsidence mm.
    pub limit: f64,
    /// Signed distance to the limit in the value's unit, positive inside.
    pub margin: Option<f64>,
    /// Whether the check passes.
    pub pass: bool,
}

/// A reason to treat a result with care, not a failure.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// The plate area lies outside the range the plate-factor fit covers (Eq. 9).
    PlateOutsideFit {
        /// The design's plate area, m².
        plate_area_m2: f64,
        /// Fit range, m².
        min_m2: f64,
        /// Fit range, m².
        max_m2: f64,
    },
    /// The design lies outside the mission's search space.
    OutsideSearchSpace,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::PlateOutsideFit {
                plate_area_m2,
                min_m2,
                max_m2,
            } => write!(
                f,
                "plate area {plate_area_m2} m² is outside the drag fit's range {min_m2}-{max_m2} m² \
                 (Eq. 9): the drag is extrapolated"
            ),
            Warning::OutsideSearchSpace => {
                write!(f, "design is outside the mission's search space")
            }
        }
    }
}

/// Steady figures of `design` at water depth `depth_m` in the model's water. For the paper's
/// model (constant density and buoyancy) this is the closed form of [`paper_steady`] and does
/// not allocate; with a water profile or depth-dependent buoyancy it is the column integral of
/// [`super::dive`] (`net_weight_kg` the minimum over the descent, time `∫dz/v_t(z)`, velocity
/// and subsidence at the seabed), using the model's density table.
pub fn steady(model: &Model, design: &Design, depth_m: f64) -> Steady {
    match model.kind() {
        Kind::Paper => paper_steady(model.mission(), design, depth_m),
        Kind::Column => {
            super::dive::steady_in(model.mission(), design, depth_m, model.column()).steady
        }
    }
}

/// A design assessed against the mission's limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// The design.
    pub design: Design,
    /// The water depth used, m.
    pub depth_m: f64,
    /// The steady figures.
    pub steady: Steady,
    /// Sinks, descent time, subsidence, in that order.
    pub checks: [Check; 3],
    /// Reasons for care.
    pub warnings: Vec<Warning>,
}

impl Assessment {
    /// Whether every check passes.
    pub fn feasible(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// How many checks fail.
    pub fn failures(&self) -> usize {
        self.checks.iter().filter(|c| !c.pass).count()
    }

    /// Whether every figure is finite and physical: a terminal velocity of at most
    /// [`super::descent::MAX_SPEED_M_S`], a positive descent time and a subsidence of at least
    /// 0 mm. The error says which figure is not, for a front end to refuse the result with.
    pub fn sane(&self) -> Result<(), String> {
        let s = &self.steady;
        let fmt = crate::mission::validate::fmt_value;
        let figures = [
            ("net weight in water", Some(s.net_weight_kg), "kg"),
            ("quadratic drag", Some(s.drag.quadratic_n_s2_m2), "N·s²/m²"),
            ("linear drag", Some(s.drag.linear_n_s_m), "N·s/m"),
            ("terminal velocity", s.terminal_velocity_m_s, "m/s"),
            ("descent time", s.descent_time_h, "h"),
            ("subsidence", s.subsidence_mm, "mm"),
        ];
        for (name, value, unit) in figures {
            if let Some(v) = value
                && !v.is_finite()
            {
                return Err(format!("the model gives a {name} of {} {unit}", fmt(v)));
            }
        }
        let max = super::descent::MAX_SPEED_M_S;
        if let Some(v) = s.terminal_velocity_m_s
            && !(v > 0.0 && v <= max)
        {
            return Err(format!(
                "the model gives a terminal velocity of {} m/s, outside (0, {max}] m/s: not a \
                 free-falling lander (check the drag coefficients, drag.scale and the masses)",
                fmt(v)
            ));
        }
        if let Some(d) = s.subsidence_mm
            && d < 0.0
        {
            return Err(format!(
                "the model gives a negative subsidence, {} mm",
                fmt(d)
            ));
        }
        Ok(())
    }
}

fn upper_check(kind: CheckKind, value: Option<f64>, limit: f64) -> Check {
    let margin = value.map(|v| limit - v);
    Check {
        kind,
        value,
        limit,
        margin,
        pass: margin.is_some_and(|m| m >= 0.0),
    }
}

/// Assesses `design` at `depth_m`: steady figures, the three checks and the warnings.
pub fn assess(model: &Model, design: &Design, depth_m: f64) -> Assessment {
    let mission = model.mission();
    let steady = steady(model, design, depth_m);
    let sinks = Check {
        kind: CheckKind::Sinks,
        value: Some(steady.net_weight_kg),
        limit: 0.0,
        margin: Some(steady.net_weight_kg),
        pass: steady.net_weight_kg > 0.0,
    };
    let time = upper_check(
        CheckKind::DescentTime,
        steady.descent_time_h,
        mission.limits.max_descent_time_h,
    );
    let sub = upper_check(
        CheckKind::Subsidence,
        steady.subsidence_mm,
        mission.limits.max_subsidence_mm,
    );
    let mut warnings = Vec::new();
    if !lander::plate_area_in_fit(mission, design.plate_area_m2) {
        warnings.push(Warning::PlateOutsideFit {
            plate_area_m2: design.plate_area_m2,
            min_m2: mission.drag.plate_fit_min_m2,
            max_m2: mission.drag.plate_fit_max_m2,
        });
    }
    if !mission.search.contains(design) {
        warnings.push(Warning::OutsideSearchSpace);
    }
    Assessment {
        design: *design,
        depth_m,
        steady,
        checks: [sinks, time, sub],
        warnings,
    }
}
