//! The optional `[live]` table: settings of `lander live`. Plain data and its
//! validation; the live tracker reads it, nothing in the model does (it is not part of the
//! mission's fingerprint).

use serde::{Deserialize, Serialize};

use super::error::FieldError;
use super::validate::range;

/// Default `no_fix_alarm_s`, s: a USBL pings every few seconds; a minute of silence is news.
pub const DEFAULT_NO_FIX_ALARM_S: f64 = 60.0;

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
}

impl Default for LiveSpec {
    fn default() -> Self {
        LiveSpec {
            no_fix_alarm_s: DEFAULT_NO_FIX_ALARM_S,
            landing_radius_m: None,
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
        let bad = format!("{base}\n[live]\nno_fix_alarm_s = 0\n");
        let e = crate::mission::parse(&bad, "m.toml").expect_err("out of range");
        assert!(e.to_string().contains("live.no_fix_alarm_s"), "{e}");
        let m = crate::mission::parse(base, "m.toml").expect("valid");
        assert_eq!(m.live, LiveSpec::default());
    }
}
