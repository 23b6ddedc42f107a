//! How values are shown to a person, written once: a missing value (a design that does not
//! sink has no descent time) and a duration as `h:mm:ss`. Pure.

/// What a missing value shows as, everywhere (text, tables, the planner, the sheet).
pub const MISSING: &str = "—";

/// `v` with `decimals` decimals, or [`MISSING`].
pub fn fixed(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| MISSING.to_string(), |v| format!("{v:.decimals$}"))
}

/// `v` with `decimals` decimals and its unit (`2.46 h`), or [`MISSING`].
pub fn with_unit(v: Option<f64>, decimals: usize, unit: &str) -> String {
    v.map_or_else(|| MISSING.to_string(), |v| format!("{v:.decimals$} {unit}"))
}

/// `v` with its sign and `decimals` decimals (`+0.54`), or [`MISSING`].
pub fn signed(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| MISSING.to_string(), |v| format!("{v:+.decimals$}"))
}

/// `h:mm:ss` of a duration or a time from an epoch, s, rounded to the second; a negative one
/// (a fix before the drop) keeps its minus sign (`-0:01:05`).
pub fn hms(t_s: f64) -> String {
    if !t_s.is_finite() {
        return MISSING.to_string();
    }
    let sign = if t_s.round() < 0.0 { "-" } else { "" };
    let t = t_s.abs().round() as u64;
    format!("{sign}{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
}

/// A time since the drop as `T+h:mm:ss`, or `T-h:mm:ss` before it (a fix before the drop time).
pub fn since_drop(t_s: f64) -> String {
    let text = hms(t_s);
    match text.strip_prefix('-') {
        Some(before) => format!("T-{before}"),
        None => format!("T+{text}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_values_look_the_same() {
        assert_eq!(fixed(None, 2), "—");
        assert_eq!(with_unit(None, 2, "h"), "—");
        assert_eq!(signed(None, 1), "—");
        assert_eq!(fixed(Some(2.456), 2), "2.46");
        assert_eq!(with_unit(Some(2.456), 1, "h"), "2.5 h");
        assert_eq!(signed(Some(0.54), 2), "+0.54");
    }

    #[test]
    fn hms_keeps_the_sign() {
        assert_eq!(hms(3725.4), "1:02:05");
        assert_eq!(hms(-65.0), "-0:01:05");
        assert_eq!(hms(-0.2), "0:00:00");
        assert_eq!(hms(f64::NAN), "—");
        assert_eq!(since_drop(65.0), "T+0:01:05");
        assert_eq!(since_drop(-65.0), "T-0:01:05");
    }
}
