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

/// `text` without the manual's figure marks `<!--f NAME-->` and `<!--/f-->` (the docs test
/// checks each marked figure against its command; other tests compare the bare text).
#[allow(dead_code)]
pub fn without_figure_marks(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    loop {
        let next = [rest.find("<!--f "), rest.find("<!--/f-->")]
            .into_iter()
            .flatten()
            .min();
        let Some(i) = next else { break };
        out.push_str(&rest[..i]);
        match rest[i..].find("-->") {
            Some(j) => rest = &rest[i + j + 3..],
            None => {
                rest = &rest[i..];
                break;
            }
        }
    }
    out.push_str(rest);
    out
}
