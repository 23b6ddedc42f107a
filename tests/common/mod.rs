//! Helpers shared by the integration tests.
#![allow(dead_code)]

use assert_cmd::Command;

/// The `lander` binary under test, with no colour and a fixed terminal width.
pub fn lander() -> Command {
    let mut cmd = Command::cargo_bin("lander").expect("binary builds");
    cmd.env("NO_COLOR", "1");
    cmd
}

/// Runs `lander` with `args`, returning (exit code, stdout, stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = lander().args(args).output().expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The embedded default mission's text.
pub fn default_text() -> &'static str {
    lander::mission::load::EMBEDDED_DEFAULT
}
