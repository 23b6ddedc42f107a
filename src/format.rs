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

/// The width, in characters, every line of the text output keeps to: an 80-column terminal.
pub const TEXT_WIDTH: usize = 80;

/// `text` broken at spaces into lines of at most `width` characters (counted as chars), the
/// first starting with `indent`, the others with `indent` and two more spaces. A word longer
/// than a line (a long path) stays whole on its own line. A non-breaking space (`\u{a0}`, as
/// in `5133\u{a0}m`) keeps a number with its unit and prints as a plain space.
pub fn wrap(text: &str, indent: &str, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut line = indent.to_string();
    let mut empty = true;
    let cont = format!("{indent}  ");
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        if !empty && line.chars().count() + 1 + word.chars().count() > width {
            out.push(std::mem::replace(&mut line, cont.clone()));
            empty = true;
        }
        if !empty {
            line.push(' ');
        }
        line.push_str(word);
        empty = false;
    }
    out.push(line);
    out.into_iter().map(|l| l.replace('\u{a0}', " ")).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn wrap_keeps_to_the_width_and_every_word() {
        let text = "verdict from the mission's model; calibrated model: NOT READY (subsidence fails): the verdict would differ";
        let lines = super::wrap(text, "  ", 80);
        assert!(lines.len() > 1);
        assert!(lines.iter().all(|l| l.chars().count() <= 80), "{lines:?}");
        assert!(lines[1].starts_with("    ") && !lines[1].starts_with("     "));
        let words: Vec<&str> = lines.iter().flat_map(|l| l.split_whitespace()).collect();
        assert_eq!(words, text.split_whitespace().collect::<Vec<_>>());
        assert_eq!(super::wrap("short", "", 80), vec!["short".to_string()]);
        assert_eq!(
            super::wrap("depth 5133\u{a0}m", "", 10),
            vec!["depth".to_string(), "  5133 m".to_string()]
        );
    }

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
