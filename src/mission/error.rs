//! Errors from reading and checking a mission, each naming the file, the place and what is
//! allowed, and the helpers every check builds them with ([`range`], [`fmt_value`]).

use std::fmt;

/// Where a problem is: a file (or the embedded default), and a 1-based line and column if known.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// File path as the user gave it, or `<embedded default>`.
    pub file: String,
    /// 1-based line and column, when the problem points into the file.
    pub line_column: Option<(usize, usize)>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line_column {
            Some((line, column)) => write!(f, "{}:{line}:{column}", self.file),
            None => write!(f, "{}", self.file),
        }
    }
}

/// Why a mission could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissionError {
    /// The file could not be read (missing, a folder, no permission).
    #[error("{file}: {reason}")]
    Read {
        /// The path given.
        file: String,
        /// What went wrong, in words.
        reason: String,
    },
    /// The file is not valid TOML or does not fit the schema (unknown key, wrong type, missing key).
    #[error("{location}: {message}")]
    Parse {
        /// Where.
        location: Location,
        /// What the parser said, on one line.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("{location}: {key} = {value}: {allowed}")]
    Invalid {
        /// Where.
        location: Location,
        /// Dotted key, e.g. `lander.frame_mass_kg`, or a command-line flag such as `--depth`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

/// A value outside its allowed range, before it is tied to a file location.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// Dotted key in the mission file.
    pub key: String,
    /// The value as given.
    pub value: String,
    /// What is allowed, e.g. "must be a finite number in (0, 11000] m".
    pub allowed: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.allowed)
    }
}

impl std::error::Error for FieldError {}

/// A number as echoed in messages: short whatever its size (`1e308`, `5e-324`, `0.96`).
pub fn fmt_value(value: f64) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else if value.is_infinite() {
        if value > 0.0 { "inf" } else { "-inf" }.to_string()
    } else if value != 0.0 && !(1e-4..1e9).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        let plain = format!("{value}");
        if plain.len() > 24 {
            format!("{value:.6e}")
        } else {
            plain
        }
    }
}

pub(crate) fn err(key: &str, value: impl ToString, allowed: impl Into<String>) -> FieldError {
    FieldError {
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// Checks that `value` is finite and lies in the interval described by `lo`/`hi`.
/// `lo_open`/`hi_open` make that end exclusive; `None` leaves it unbounded.
pub(crate) fn range(
    key: &str,
    value: f64,
    lo: Option<(f64, bool)>,
    hi: Option<(f64, bool)>,
    unit: &str,
) -> Result<(), FieldError> {
    let lo_ok = lo.is_none_or(|(l, open)| if open { value > l } else { value >= l });
    let hi_ok = hi.is_none_or(|(h, open)| if open { value < h } else { value <= h });
    if value.is_finite() && lo_ok && hi_ok {
        return Ok(());
    }
    let left = match lo {
        Some((l, true)) => format!("({}", fmt_value(l)),
        Some((l, false)) => format!("[{}", fmt_value(l)),
        None => "(-inf".to_string(),
    };
    let right = match hi {
        Some((h, true)) => format!("{})", fmt_value(h)),
        Some((h, false)) => format!("{}]", fmt_value(h)),
        None => "inf)".to_string(),
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(err(
        key,
        fmt_value(value),
        format!("must be a finite number in {left}, {right}{unit}"),
    ))
}
