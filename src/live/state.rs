//! What the dive is doing and what the crew must look at: the [`State`] words, the [`Alarm`]s
//! (each a word and a symbol, never colour alone) and the 95 % error [`Ellipse`].

/// χ² with two degrees of freedom at 95 % (error ellipse).
pub const CHI2_2_95: f64 = 5.991_464_5;

/// What the lander is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    /// Not yet dropped (no drop time known).
    Waiting,
    /// On its way down.
    Descending,
    /// On the seabed.
    Landed,
    /// The release command was sent; the lander has not left the seabed yet.
    Releasing,
    /// Rising after the release.
    Ascending,
    /// Back at the surface.
    Surfaced,
    /// Stopped above the seabed (or the seabed is shallower than the mission says).
    Stalled,
}

impl State {
    /// The state's word.
    pub fn word(self) -> &'static str {
        match self {
            State::Waiting => "waiting",
            State::Descending => "descending",
            State::Landed => "landed",
            State::Releasing => "releasing",
            State::Ascending => "ascending",
            State::Surfaced => "surfaced",
            State::Stalled => "stalled",
        }
    }
}

/// Something the crew must look at. Each has a word and a symbol (never colour alone).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "alarm", rename_all = "kebab-case")]
pub enum Alarm {
    /// No accepted fix for longer than the mission allows.
    NoFix {
        /// Time since the last accepted fix, s.
        age_s: f64,
        /// The mission's limit, s.
        limit_s: f64,
    },
    /// The descent stopped above the seabed.
    Stalled {
        /// Where, m.
        depth_m: f64,
    },
    /// The (predicted or observed) landing speed gives a subsidence over the limit.
    LandingSpeed {
        /// Subsidence, mm (Eq. 12).
        subsidence_mm: f64,
        /// The limit, mm.
        limit_mm: f64,
    },
    /// The predicted landing lies outside the mission's radius of the drop point.
    OutsideRadius {
        /// Distance from the drop point, m.
        distance_m: f64,
        /// The radius, m.
        radius_m: f64,
    },
    /// The predicted descent time exceeds the mission's limit.
    DescentTime {
        /// Predicted descent time, s.
        eta_s: f64,
        /// The limit, s.
        limit_s: f64,
    },
    /// No lift-off within the allowed time after the release command.
    NotRising {
        /// Time since the command, s.
        since_s: f64,
        /// The limit (`[live] release_alarm_s`), s.
        limit_s: f64,
    },
    /// The refitted ascent is slower than planned by more than [`SLOW_ASCENT_RATIO`].
    SlowAscent {
        /// Refitted ascent time over the planned one.
        ratio: f64,
    },
    /// The fitted landing time left the mission's own p5–p95: the model and the sea disagree.
    ModelMismatch {
        /// Fitted landing time over the mission's.
        time_ratio: f64,
    },
    /// The predicted surfacing point lies farther from the ship than `[live] surfacing_radius_m`.
    SurfacingFar {
        /// Distance from the ship, m.
        distance_m: f64,
        /// The radius, m.
        radius_m: f64,
    },
}

/// `slow-ascent` when the refitted ascent takes this much longer than planned (20 % slower).
pub const SLOW_ASCENT_RATIO: f64 = 1.2;

impl Alarm {
    /// The alarm's word.
    pub fn word(&self) -> &'static str {
        match self {
            Alarm::NoFix { .. } => "no-fix",
            Alarm::Stalled { .. } => "stalled",
            Alarm::LandingSpeed { .. } => "landing-speed",
            Alarm::OutsideRadius { .. } => "outside-radius",
            Alarm::DescentTime { .. } => "descent-time",
            Alarm::NotRising { .. } => "not-rising",
            Alarm::SlowAscent { .. } => "slow-ascent",
            Alarm::SurfacingFar { .. } => "surfacing-far",
            Alarm::ModelMismatch { .. } => "model-mismatch",
        }
    }

    /// The alarm's symbol: `⚠` for the feed and the motion, `✗` for a broken limit.
    pub fn symbol(&self) -> &'static str {
        match self {
            Alarm::NoFix { .. }
            | Alarm::Stalled { .. }
            | Alarm::NotRising { .. }
            | Alarm::SlowAscent { .. }
            | Alarm::ModelMismatch { .. } => "⚠",
            _ => "✗",
        }
    }

    /// Symbol, word and the one figure, in at most 25 columns (the live view's side pane).
    pub fn short(&self) -> String {
        let s = self.symbol();
        let w = self.word();
        match *self {
            Alarm::NoFix { age_s, limit_s } => format!("{s} {w} {age_s:.0} s >{limit_s:.0}"),
            Alarm::Stalled { depth_m } => format!("{s} {w} at {depth_m:.0} m"),
            Alarm::LandingSpeed { subsidence_mm, .. } => format!("{s} {w} {subsidence_mm:.1} mm"),
            Alarm::OutsideRadius { distance_m, .. } => format!("{s} {w} {distance_m:.0} m"),
            Alarm::DescentTime { eta_s, .. } => format!("{s} {w} {:.2} h", eta_s / 3600.0),
            Alarm::NotRising { since_s, .. } => format!("{s} {w} {since_s:.0} s"),
            Alarm::SlowAscent { ratio } => format!("{s} {w} ×{ratio:.2}"),
            Alarm::SurfacingFar { distance_m, .. } => format!("{s} {w} {distance_m:.0} m"),
            Alarm::ModelMismatch { time_ratio } => {
                format!("{s} {w} {}", mismatch_factor(time_ratio))
            }
        }
    }

    /// Symbol, word and figures, for people.
    pub fn describe(&self) -> String {
        let s = self.symbol();
        match *self {
            Alarm::NoFix { age_s, limit_s } => {
                format!("{s} no fix for {age_s:.0} s (limit {limit_s:.0} s)")
            }
            Alarm::Stalled { depth_m } => format!("{s} stalled at {depth_m:.0} m"),
            Alarm::LandingSpeed {
                subsidence_mm,
                limit_mm,
            } => format!("{s} landing speed: subsidence {subsidence_mm:.1} > {limit_mm:.0} mm"),
            Alarm::OutsideRadius {
                distance_m,
                radius_m,
            } => format!("{s} outside radius: lands {distance_m:.0} m > {radius_m:.0} m out"),
            Alarm::DescentTime { eta_s, limit_s } => format!(
                "{s} descent time {:.2} h > {:.2} h",
                eta_s / 3600.0,
                limit_s / 3600.0
            ),
            Alarm::NotRising { since_s, limit_s } => format!(
                "{s} not rising {since_s:.0} s after the release command (limit {limit_s:.0} s)"
            ),
            Alarm::SlowAscent { ratio } => format!(
                "{s} slow ascent: {ratio:.2} × the planned ascent time (limit {SLOW_ASCENT_RATIO})"
            ),
            Alarm::SurfacingFar {
                distance_m,
                radius_m,
            } => format!("{s} surfacing far: {distance_m:.0} m > {radius_m:.0} m from the ship"),
            Alarm::ModelMismatch { time_ratio } => format!(
                "{s} the dive runs {} than the mission's model: recalibrate after the dive",
                mismatch_words(time_ratio)
            ),
        }
    }
}

/// `2.6× faster` or `1.8× slower` for a fitted over nominal landing time `time_ratio`.
fn mismatch_words(time_ratio: f64) -> String {
    if time_ratio < 1.0 {
        format!("{:.1}× faster", 1.0 / time_ratio.max(1e-6))
    } else {
        format!("{time_ratio:.1}× slower")
    }
}

/// `×2.6 fast` or `×1.8 slow`, short.
fn mismatch_factor(time_ratio: f64) -> String {
    if time_ratio < 1.0 {
        format!("×{:.1} fast", 1.0 / time_ratio.max(1e-6))
    } else {
        format!("×{time_ratio:.1} slow")
    }
}

/// A 95 % error ellipse, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Ellipse {
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Direction of the major axis, degrees clockwise from north in [0, 180).
    pub bearing_deg: f64,
}

impl Ellipse {
    /// The 95 % ellipse of a 2×2 covariance `[[ee, en], [en, nn]]`, m².
    pub fn from_covariance(ee: f64, en: f64, nn: f64) -> Self {
        let mean = 0.5 * (ee + nn);
        let d = (0.25 * (ee - nn) * (ee - nn) + en * en).sqrt();
        let (l1, l2) = ((mean + d).max(0.0), (mean - d).max(0.0));
        // Major-axis direction: angle from east of the eigenvector, to a bearing from north.
        let angle_from_east = 0.5 * (2.0 * en).atan2(ee - nn);
        let bearing = (90.0 - angle_from_east.to_degrees()).rem_euclid(180.0);
        Ellipse {
            semi_major_m: (CHI2_2_95 * l1).sqrt(),
            semi_minor_m: (CHI2_2_95 * l2).sqrt(),
            bearing_deg: bearing,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_axes_and_bearing() {
        let e = Ellipse::from_covariance(4.0, 0.0, 1.0);
        assert!((e.semi_major_m - (CHI2_2_95 * 4.0).sqrt()).abs() < 1e-9);
        assert!((e.bearing_deg - 90.0).abs() < 1e-9, "{}", e.bearing_deg);
        let n = Ellipse::from_covariance(1.0, 0.0, 9.0);
        assert!(n.bearing_deg.abs() < 1e-9 || (n.bearing_deg - 180.0).abs() < 1e-9);
    }

    #[test]
    fn every_alarm_has_a_word_a_symbol_and_a_short_form() {
        let all = [
            Alarm::NoFix {
                age_s: 61.0,
                limit_s: 60.0,
            },
            Alarm::Stalled { depth_m: 1500.0 },
            Alarm::LandingSpeed {
                subsidence_mm: 50.0,
                limit_mm: 45.0,
            },
            Alarm::OutsideRadius {
                distance_m: 900.0,
                radius_m: 800.0,
            },
            Alarm::DescentTime {
                eta_s: 12000.0,
                limit_s: 10800.0,
            },
            Alarm::NotRising {
                since_s: 400.0,
                limit_s: 300.0,
            },
            Alarm::SlowAscent { ratio: 1.35 },
            Alarm::SurfacingFar {
                distance_m: 2500.0,
                radius_m: 2000.0,
            },
        ];
        let mut words: Vec<&str> = all.iter().map(Alarm::word).collect();
        words.dedup();
        assert_eq!(words.len(), all.len());
        for a in &all {
            assert!(a.short().chars().count() <= 25, "{}", a.short());
            assert!(a.describe().starts_with(a.symbol()), "{}", a.describe());
        }
        for (s, w) in [
            (State::Releasing, "releasing"),
            (State::Ascending, "ascending"),
            (State::Surfaced, "surfaced"),
        ] {
            assert_eq!(s.word(), w);
            assert_eq!(serde_json::to_value(s).expect("json"), w);
        }
    }
}
