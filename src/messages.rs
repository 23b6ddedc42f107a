//! The one voice of the program: every diagnostic goes to standard error as one line starting
//! `lander: ` then `error: `, `warning: ` or `hint: `; what a command wrote is reported the same
//! way everywhere (`lander: wrote PATH`); progress of a long run is one meter. Control
//! characters of the message (echoed input: `\u{1b}[31m`, NUL) are escaped here, at the
//! boundary, so no message can drive the operator's terminal.
//!
//! The `line` functions are pure (they build the text, for tests and for JSON `warnings`); the
//! others print it.

use std::fmt::Display;
use std::io::Write as _;
use std::path::Path;

/// What a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// The command could not do what was asked.
    Error,
    /// The command did it, but something deserves care.
    Warning,
    /// A suggestion of what to do next.
    Hint,
}

impl Level {
    /// The word after `lander: `.
    pub fn word(self) -> &'static str {
        match self {
            Level::Error => "error",
            Level::Warning => "warning",
            Level::Hint => "hint",
        }
    }
}

/// `text` with every control character but the line feed escaped (`\u{1b}`, `\t`, `\r`); a line
/// feed inside a message starts an indented continuation line, so each line stays one
/// recognisable piece of the same message.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\n  "),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() || c == '\u{feff}' => {
                out.push_str(&format!("\\u{{{:x}}}", c as u32));
            }
            c => out.push(c),
        }
    }
    out
}

/// The message line for `level`: `lander: error: …`, escaped ([`escape`]), no line end.
pub fn line(level: Level, message: impl Display) -> String {
    let text = message.to_string();
    let text = text.trim_end_matches('\n');
    format!("lander: {}: {}", level.word(), escape(text))
}

/// The line that reports a written file: `lander: wrote PATH` (then `: detail` when given).
pub fn wrote_line(path: &Path, detail: Option<&str>) -> String {
    let shown = escape(&path.display().to_string());
    match detail {
        Some(d) => format!("lander: wrote {shown}: {}", escape(d)),
        None => format!("lander: wrote {shown}"),
    }
}

/// Writes one line to standard error; a closed standard error is ignored (nothing else to say).
fn to_stderr(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}").and_then(|()| err.flush());
}

/// Prints `lander: error: MESSAGE` on standard error.
pub fn error(message: impl Display) {
    to_stderr(&line(Level::Error, message));
}

/// Prints `lander: warning: MESSAGE` on standard error.
pub fn warning(message: impl Display) {
    to_stderr(&line(Level::Warning, message));
}

/// Prints `lander: hint: MESSAGE` on standard error.
pub fn hint(message: impl Display) {
    to_stderr(&line(Level::Hint, message));
}

/// Prints every warning of `warnings` ([`warning`]).
pub fn warnings<T: Display>(warnings: &[T]) {
    for w in warnings {
        warning(w);
    }
}

/// Prints `lander: wrote PATH` on standard error: every command that writes a file says so the
/// same way (standard output keeps the command's own output). Nothing for `-` (the document
/// itself went to standard output).
pub fn wrote(path: &Path) {
    if !crate::fsutil::is_stdout(path) {
        to_stderr(&wrote_line(path, None));
    }
}

/// [`wrote`] with what was written (`1200 fixes`).
pub fn wrote_with(path: &Path, detail: &str) {
    if !crate::fsutil::is_stdout(path) {
        to_stderr(&wrote_line(path, Some(detail)));
    }
}

/// Prints `lander: MESSAGE` on standard error: the state of a long-running command (a link
/// connected, a source reconnecting), neither an error nor a warning.
pub fn status(message: impl Display) {
    to_stderr(&format!("lander: {}", escape(&message.to_string())));
}

/// Progress of a long run on standard error: nothing for the first second, then a line
/// `lander: WHAT done/total (p %), t s` at most every second off a terminal and every 0.2 s on
/// one (there `\r`-updated). Safe to call from several threads.
pub struct Progress {
    what: &'static str,
    start: std::time::Instant,
    last_ms: std::sync::atomic::AtomicU64,
    terminal: bool,
}

impl Progress {
    /// A meter for `what` (e.g. `Monte Carlo`).
    pub fn new(what: &'static str) -> Self {
        use std::io::IsTerminal;
        Progress {
            what,
            start: std::time::Instant::now(),
            last_ms: std::sync::atomic::AtomicU64::new(0),
            terminal: std::io::stderr().is_terminal(),
        }
    }

    /// Reports `done` of `total`.
    pub fn tick(&self, done: usize, total: usize) {
        self.tick_with(done, total, String::new);
    }

    /// Reports `done` of `total` with a detail after the percentage (`generation 12`), built
    /// only when a line is shown.
    pub fn tick_with(&self, done: usize, total: usize, detail: impl FnOnce() -> String) {
        use std::sync::atomic::Ordering;
        let now_ms = self.start.elapsed().as_millis() as u64;
        let last = self.last_ms.load(Ordering::Relaxed);
        let every_ms = if self.terminal { 200 } else { 1000 };
        if now_ms < 1000 || now_ms < last + every_ms {
            return;
        }
        if self
            .last_ms
            .compare_exchange(last, now_ms, Ordering::Relaxed, Ordering::Relaxed)
            .is_err()
        {
            return;
        }
        let detail = detail();
        let detail = if detail.is_empty() {
            String::new()
        } else {
            format!(", {detail}")
        };
        let line = progress_line(self.what, done, total, &detail, now_ms);
        let mut err = std::io::stderr().lock();
        let _ = if self.terminal {
            write!(err, "\r{line}")
        } else {
            writeln!(err, "{line}")
        };
        let _ = err.flush();
    }

    /// Ends the line on a terminal if anything was shown.
    pub fn finish(&self) {
        if self.terminal && self.last_ms.load(std::sync::atomic::Ordering::Relaxed) > 0 {
            to_stderr("");
        }
    }
}

/// One progress line ([`Progress`]).
fn progress_line(what: &str, done: usize, total: usize, detail: &str, now_ms: u64) -> String {
    format!(
        "lander: {what} {done}/{total} ({:.0} %){detail}, {:.1} s (Ctrl+C stops)",
        100.0 * done as f64 / total.max(1) as f64,
        now_ms as f64 / 1000.0
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_level_has_the_prefix_and_controls_are_escaped() {
        assert_eq!(line(Level::Error, "bad"), "lander: error: bad");
        assert_eq!(line(Level::Warning, "w\n"), "lander: warning: w");
        assert_eq!(line(Level::Hint, "h"), "lander: hint: h");
        let l = line(Level::Error, "`\u{1}\u{1b}[31mred\u{7}` x\0y");
        assert!(!l.chars().any(|c| c.is_control()), "{l:?}");
        assert!(l.contains("\\u{1b}[31mred\\u{7}"), "{l}");
        assert!(l.contains("x\\u{0}y"), "{l}");
        assert_eq!(line(Level::Error, "a\nb"), "lander: error: a\n  b");
    }

    #[test]
    fn written_files_are_reported_one_way() {
        assert_eq!(
            wrote_line(Path::new("out/x.toml"), None),
            "lander: wrote out/x.toml"
        );
        assert_eq!(
            wrote_line(Path::new("t.csv"), Some("12 fixes")),
            "lander: wrote t.csv: 12 fixes"
        );
        assert_eq!(
            wrote_line(Path::new("a\u{1b}b"), None),
            "lander: wrote a\\u{1b}b"
        );
    }

    #[test]
    fn progress_lines_have_the_prefix() {
        let l = progress_line("optimize", 50, 200, ", generation 3", 1500);
        assert_eq!(
            l,
            "lander: optimize 50/200 (25 %), generation 3, 1.5 s (Ctrl+C stops)"
        );
    }
}
