//! The optional `[live]` table: settings of `lander live`. Plain data and its
//! validation; the live tracker reads it, nothing in the model does (it is not part of the
//! mission's fingerprint).

use serde::{Deserialize, Serialize};

use super::error::{FieldError, range};

/// Default `no_fix_alarm_s`, s: a USBL pings every few seconds; a minute of silence is news.
pub const DEFAULT_NO_FIX_ALARM_S: f64 = 60.0;

/// Default `release_alarm_s`, s: a release that has not lifted the lander five minutes after
/// the command has failed or was not heard.
pub const DEFAULT_RELEASE_ALARM_S: f64 = 300.0;
/// Default `surfacing_radius_m`, m: about a nautical mile, what a recovery boat sees.
pub const DEFAULT_SURFACING_RADIUS_M: f64 = 2000.0;
/// Default `turn_time_ms`, ms: an acoustic release's turn-around (ob_inst_survey's default,
/// EdgeTech 8011M-type releases).
pub const DEFAULT_TURN_TIME_MS: f64 = 12.5;
/// Default sound speed for slant ranges without a cast, m/s (ob_inst_survey's default).
pub const DEFAULT_SOUND_SPEED_M_S: f64 = 1500.0;

/// Settings of the live tracker (`[live]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LiveSpec {
    /// Raise the `no-fix` alarm after this long without an accepted fix, s (1–3600).
    pub no_fix_alarm_s: f64,
    /// Raise the `outside-radius` alarm when the predicted landing point lies farther than this
    /// from the drop point, m (1–100 000). Absent: no such alarm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing_radius_m: Option<f64>,
    /// The lander's beacon (transponder) id; absent: the one whose fixes descend like the
    /// mission's model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beacon: Option<String>,
    /// Raise `not-rising` when the lander has not left the seabed this long after the release
    /// command, s (10–7200).
    pub release_alarm_s: f64,
    /// Raise `surfacing-far` when the predicted surfacing point lies farther than this from
    /// the ship, m (1–100 000).
    pub surfacing_radius_m: f64,
    /// The release's turn-around time, subtracted from a deck box's two-way travel time, ms
    /// (0–1000).
    pub turn_time_ms: f64,
    /// Sound speed for slant ranges, m/s (1400–1600). Absent: the harmonic mean over depth
    /// from the mission's cast when it has one, else 1500.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sound_speed_m_s: Option<f64>,
}

impl Default for LiveSpec {
    fn default() -> Self {
        LiveSpec {
            no_fix_alarm_s: DEFAULT_NO_FIX_ALARM_S,
            landing_radius_m: None,
            beacon: None,
            release_alarm_s: DEFAULT_RELEASE_ALARM_S,
            surfacing_radius_m: DEFAULT_SURFACING_RADIUS_M,
            turn_time_ms: DEFAULT_TURN_TIME_MS,
            sound_speed_m_s: None,
        }
    }
}

/// Checks the `[live]` table, naming the key and the allowed range.
pub fn validate(spec: &LiveSpec) -> Result<(), FieldError> {
    range(
        "live.no_fix_alarm_s",
        spec.no_fix_alarm_s,
        Some((1.0, false)),
        Some((3600.0, false)),
        "s",
    )?;
    if let Some(r) = spec.landing_radius_m {
        range(
            "live.landing_radius_m",
            r,
            Some((1.0, false)),
            Some((100_000.0, false)),
            "m",
        )?;
    }
    range(
        "live.release_alarm_s",
        spec.release_alarm_s,
        Some((10.0, false)),
        Some((7200.0, false)),
        "s",
    )?;
    range(
        "live.surfacing_radius_m",
        spec.surfacing_radius_m,
        Some((1.0, false)),
        Some((100_000.0, false)),
        "m",
    )?;
    range(
        "live.turn_time_ms",
        spec.turn_time_ms,
        Some((0.0, false)),
        Some((1000.0, false)),
        "ms",
    )?;
    if let Some(c) = spec.sound_speed_m_s {
        range(
            "live.sound_speed_m_s",
            c,
            Some((1400.0, false)),
            Some((1600.0, false)),
            "m/s",
        )?;
    }
    if let Some(b) = &spec.beacon
        && (b.trim().is_empty() || b.len() > 64)
    {
        return Err(FieldError {
            key: "live.beacon".into(),
            value: format!("\"{b}\""),
            allowed: "a beacon id of 1 to 64 characters".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mission_reads_and_checks_its_live_table() {
        let base = crate::mission::load::EMBEDDED_DEFAULT;
        let text = format!("{base}\n[live]\nno_fix_alarm_s = 30\nlanding_radius_m = 800\n");
        let m = crate::mission::parse(&text, "m.toml").expect("valid");
        assert_eq!(m.live.no_fix_alarm_s, 30.0);
        assert_eq!(m.live.landing_radius_m, Some(800.0));
        let text = format!(
            "{base}\n[live]\nbeacon = \"B01\"\nrelease_alarm_s = 600\nturn_time_ms = 10\nsound_speed_m_s = 1490\nsurfacing_radius_m = 3000\n"
        );
        let m = crate::mission::parse(&text, "m.toml").expect("valid");
        assert_eq!(m.live.beacon.as_deref(), Some("B01"));
        assert_eq!(m.live.release_alarm_s, 600.0);
        assert_eq!(m.live.sound_speed_m_s, Some(1490.0));
        for (key, value) in [
            ("release_alarm_s", "5"),
            ("turn_time_ms", "-1"),
            ("sound_speed_m_s", "340"),
            ("surfacing_radius_m", "0"),
            ("beacon", "\"\""),
        ] {
            let bad = format!("{base}\n[live]\n{key} = {value}\n");
            let e = crate::mission::parse(&bad, "m.toml").expect_err(key);
            assert!(e.to_string().contains(&format!("live.{key}")), "{e}");
        }
        let bad = format!("{base}\n[live]\nno_fix_alarm_s = 0\n");
        let e = crate::mission::parse(&bad, "m.toml").expect_err("out of range");
        assert!(e.to_string().contains("live.no_fix_alarm_s"), "{e}");
        let m = crate::mission::parse(base, "m.toml").expect("valid");
        assert_eq!(m.live, LiveSpec::default());
    }
}
