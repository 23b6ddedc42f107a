//! Errors from reading and checking a mission, each naming the file, the place and what is allowed.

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
