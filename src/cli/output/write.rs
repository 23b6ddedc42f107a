//! The one writer of every command's output file, and where a command's summary goes.

/// The one writer of every command's output file: writes the document to `path` given with
/// `flag` (`-`: standard output), atomically and safely ([`crate::fsutil::write_atomic_with`];
/// a read-only target needs `force`), and reports it (`lander: wrote PATH`,
/// [`crate::messages::wrote`]). Returns whether it went to standard output, so the caller can
/// send its summary to standard error instead and keep the document clean.
pub fn write_out(
    flag: &str,
    path: &std::path::Path,
    bytes: &[u8],
    force: bool,
) -> Result<bool, super::super::CliError> {
    crate::fsutil::write_atomic_with(path, bytes, crate::fsutil::WriteOptions { force })
        .map_err(|e| super::super::CliError::Output(format!("{flag} {e}")))?;
    crate::messages::wrote(path);
    Ok(crate::fsutil::is_stdout(path))
}

/// The text of a mission read from `source`, to be written to `out`: its relative paths
/// (`site.dive_logs`, `water.cast`) rewritten for `out`'s folder ([`crate::rebase::rebase`]), so
/// a copy written elsewhere still finds its files. Unchanged for standard output and for the
/// embedded default (its logs are built in).
pub fn mission_for(
    text: &str,
    source: &crate::mission::load::Source,
    out: &std::path::Path,
) -> String {
    match &source.path {
        Some(from) if !crate::fsutil::is_stdout(out) => crate::rebase::rebase(
            text,
            &crate::rebase::folder_of(from),
            &crate::rebase::folder_of(out),
        ),
        _ => text.to_string(),
    }
}

/// Checks before any work that `path` given with `flag` can be written ([`write_out`]).
pub fn check_out(
    flag: &str,
    path: &std::path::Path,
    force: bool,
) -> Result<(), super::super::CliError> {
    crate::fsutil::check_target(path, crate::fsutil::WriteOptions { force })
        .map(|_| ())
        .map_err(|e| super::super::CliError::Output(format!("{flag} {e}")))
}

/// Prints a command's summary: on standard output, or on standard error when the document
/// itself went to standard output.
pub fn summary(text: &str, to_stderr: bool) {
    if to_stderr {
        eprint!("{text}");
    } else {
        super::super::print(text);
    }
}

pub use crate::messages::Progress;
