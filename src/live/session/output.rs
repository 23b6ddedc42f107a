//! What a session says: the JSON Lines record of each fix, the end-of-input summary and the
//! dive log's `# dive:` line.

use serde::Serialize;

use super::{Counts, Report, Role, Session, format_utc};
use crate::live::estimate::{Alarm, Estimate, State, Touchdown};
use crate::live::position::Positions;

impl Session {
    /// The end-of-input summary of the followed beacon, with a full calibration of its accepted
    /// fixes ([`crate::calibrate::calibrate`], the `lander calibrate` fit) as a cross-check.
    pub fn summary(&self) -> Summary {
        let e = self.estimator().estimate().clone();
        let kept = self.estimator().kept();
        let descent: Vec<_> = match self.estimator().touchdown() {
            Some(td) => kept.iter().filter(|p| p.t_s <= td.t_s + 1.0).collect(),
            None => kept.iter().collect(),
        };
        let calibrate = if descent.len() >= 3 {
            let step = descent
                .len()
                .div_ceil(crate::live::estimate::MAX_FIT_POINTS)
                .max(1);
            let mut points: Vec<crate::divelog::LogPoint> = descent
                .iter()
                .step_by(step)
                .map(|p| crate::divelog::LogPoint {
                    t_s: p.t_s,
                    depth_m: p.depth_m,
                })
                .collect();
            points.dedup_by(|a, b| a.t_s <= b.t_s);
            let log = crate::divelog::DiveLog {
                name: "the accepted fixes".into(),
                points,
                dive: crate::divelog::DiveInfo::default(),
            };
            Some(
                crate::calibrate::calibrate(
                    &self.mission,
                    &self.design,
                    self.depth_m,
                    &log,
                    crate::calibrate::FitKind::Drag,
                )
                .map(|c| c.drag_scale)
                .map_err(|e| e.to_string()),
            )
        } else {
            None
        };
        Summary {
            kind: "summary",
            beacon: self.beacon().map(str::to_string),
            lander: self.lander().map(str::to_string),
            lander_why: self.lander_why(),
            beacons: self
                .dives
                .iter()
                .map(|d| BeaconSummary {
                    beacon: d.beacon.clone(),
                    role: self.role(&d.beacon),
                    fixes: self.counts.by_beacon.get(&d.beacon).copied().unwrap_or(0),
                    accepted: d.estimator.kept().len() as u64,
                    state: d.estimator.state(),
                })
                .collect(),
            state: self.estimator().state(),
            drop_utc: self.track().drop_utc_s().map(format_utc),
            counts: self.counts.clone(),
            touchdown: self.estimator().touchdown().copied(),
            estimate: e.clone(),
            alarms: self
                .estimator()
                .alarms(self.estimator().last_fix_s())
                .iter()
                .map(Alarm::word)
                .collect(),
            placement: crate::live::relocate::hooks::placement(self.relocator()),
            calibrate_drag_scale: calibrate.as_ref().and_then(|r| r.as_ref().ok().copied()),
            calibrate_refused: calibrate.and_then(|r| r.err()),
            release_refused: self.release_refused.clone(),
            position: Positions::new(
                self.track().origin(),
                kept.iter().rev().find_map(|p| p.en),
                &e,
            ),
        }
    }

    /// The geographic origin (the drop point) of the east and north of beacon `id`'s track.
    pub fn origin_of(&self, id: &str) -> Option<crate::geo::LatLon> {
        self.dives
            .iter()
            .find(|d| d.beacon == id)
            .and_then(|d| d.track.origin())
    }

    /// The UTC time of day of `t_s` since the followed beacon's drop, s, when known.
    pub fn utc_of(&self, t_s: f64) -> Option<f64> {
        self.track()
            .drop_utc_s()
            .filter(|_| self.last_utc_s.is_some())
            .map(|d| (d + t_s).rem_euclid(86_400.0))
    }

    /// The `# dive:` line of a dive log of this session (the format `lander calibrate` reads
    /// for several dives, [`crate::divelog`]): the design and the site depth.
    pub fn dive_line(&self) -> String {
        format!(
            "{}spheres = {}, ballast_kg = {}, plate_area_m2 = {}, depth_m = {}",
            crate::divelog::DIVE_LINE_PREFIX.to_string() + " ",
            self.design.spheres,
            self.design.ballast_kg,
            self.design.plate_area_m2,
            self.depth_m
        )
    }

    /// The JSON Lines record of a report.
    pub fn record(&self, r: &Report) -> FixRecord {
        let e = &r.estimate;
        let fix = r.fix.as_ref();
        let utc = |t: Option<f64>| t.and_then(|t| r.utc_of(t)).map(format_utc);
        FixRecord {
            kind: "fix",
            beacon: r.beacon.clone(),
            role: r.role,
            utc: fix.and_then(|f| f.utc_s).map(format_utc),
            t_s: fix.and_then(|f| f.t_s),
            depth_m: fix.map(|f| f.depth_m),
            east_m: fix.and_then(|f| f.east_m),
            north_m: fix.and_then(|f| f.north_m),
            slant_range_m: r.slant_range_m,
            accepted: fix.is_some_and(|f| f.accepted()),
            before_drop: r.before_drop,
            rejected_because: r.rejected.as_ref().map(|(_, m)| m.clone()),
            rejected_word: r.rejected.as_ref().map(|(w, _)| *w),
            state: r.state,
            estimate: e.clone(),
            eta_utc: utc(e.eta_s),
            eta_surface_utc: utc(e.eta_surface_s),
            alarms: r.alarms.iter().map(Alarm::word).collect(),
            position: Positions::new(
                self.origin_of(&r.beacon),
                fix.and_then(|f| crate::live::position::pair(f.east_m, f.north_m)),
                e,
            ),
            placement: crate::live::relocate::hooks::placement(self.relocator()),
        }
    }
}

/// One JSON Lines object per fix (`--format json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixRecord {
    /// `fix`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The beacon (transponder) id; `RNG<kHz>` for a deck box's release.
    pub beacon: String,
    /// `lander` (predictions, checks, alarms) or `other` (a position only).
    pub role: Role,
    /// UTC time of the fix, `HH:MM:SS.ss`.
    pub utc: Option<String>,
    /// Time since the drop, s.
    pub t_s: Option<f64>,
    /// Depth, m.
    pub depth_m: Option<f64>,
    /// East of the drop point, m.
    pub east_m: Option<f64>,
    /// North of the drop point, m.
    pub north_m: Option<f64>,
    /// Slant range of a deck-box reply, m.
    pub slant_range_m: Option<f64>,
    /// Whether the fix was used.
    pub accepted: bool,
    /// Heard before the drop (shown, not used; `rejected_word` is `before-drop`).
    pub before_drop: bool,
    /// Why not, in words.
    pub rejected_because: Option<String>,
    /// Why not, one word.
    pub rejected_word: Option<&'static str>,
    /// `waiting|descending|landed|releasing|ascending|surfaced|stalled`.
    pub state: State,
    /// The estimate after the fix ([`Estimate`]: the drag scale, the landing and surfacing
    /// times with their bands, points and ellipses, the release and lift-off), its fields as
    /// keys.
    #[serde(flatten)]
    pub estimate: Estimate,
    /// Predicted landing, UTC.
    pub eta_utc: Option<String>,
    /// Predicted surfacing, UTC.
    pub eta_surface_utc: Option<String>,
    /// Alarm words.
    pub alarms: Vec<&'static str>,
    /// The same positions in degrees (the ellipses stay in metres).
    #[serde(flatten)]
    pub position: Positions,
    /// What the deck box's relocation found.
    #[serde(flatten)]
    pub placement: crate::live::relocate::hooks::Placement,
}

/// The object printed at the end of input.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// `summary`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The followed beacon.
    pub beacon: Option<String>,
    /// The lander's beacon.
    pub lander: Option<String>,
    /// Why that beacon is the lander (named, or recognised by its descent).
    pub lander_why: Option<String>,
    /// Every beacon heard.
    pub beacons: Vec<BeaconSummary>,
    /// Final state.
    pub state: State,
    /// UTC time of the drop.
    pub drop_utc: Option<String>,
    /// Everything counted.
    pub counts: Counts,
    /// The touchdown, when seen.
    pub touchdown: Option<Touchdown>,
    /// The last estimate ([`Estimate`]), its fields as keys.
    #[serde(flatten)]
    pub estimate: Estimate,
    /// Alarm words at the last fix.
    pub alarms: Vec<&'static str>,
    /// What the deck box's relocation found.
    #[serde(flatten)]
    pub placement: crate::live::relocate::hooks::Placement,
    /// Drag scale `lander calibrate` fits to the accepted descent fixes.
    pub calibrate_drag_scale: Option<f64>,
    /// Why that calibration was refused.
    pub calibrate_refused: Option<String>,
    /// Why the release command was not used (one before the touchdown: a mid-water release).
    pub release_refused: Option<String>,
    /// The drop, the lander's last placed fix, the landing and the surfacing points in degrees.
    #[serde(flatten)]
    pub position: Positions,
}

/// One beacon in the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeaconSummary {
    /// The id.
    pub beacon: String,
    /// Its role.
    pub role: Role,
    /// Fixes heard.
    pub fixes: u64,
    /// Fixes accepted.
    pub accepted: u64,
    /// Its state.
    pub state: State,
}
