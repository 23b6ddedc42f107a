//! What `simulate` and `check` print: one report built from the core's results, rendered as
//! text, JSON or CSV; and the one writer of every command's output file.
//!
//! - [`checks`]: the check rows, the calibrated model's column and their text lines;
//! - [`report`]: the full report of one design and its CSV row;
//! - [`text`]: the report as text;
//! - [`write`]: writing output files and printing summaries.

mod checks;
mod report;
mod text;
mod write;

pub use checks::{
    CalibratedColumn, CheckRow, LogDive, VerdictKeys, calibrated_column, check_lines,
    check_lines_beside, floats_words, verdict_lines, verdict_of, with_probabilities,
};
pub use report::{Report, build, build_with, csv};
pub use text::{beside_table, monte_carlo_lines, text};
pub use write::{Progress, check_out, mission_for, summary, write_out};
