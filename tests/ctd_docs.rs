//! The command output shown in docs/src/ctd.md is what the commands print.

mod common;

const CHAPTER: &str = include_str!("../docs/src/ctd.md");

/// The output in the chapter's code block after `<!-- output: MARKER -->`: the lines after the
/// last `$ ` command line, up to the closing fence.
fn shown(marker: &str) -> String {
    let start = CHAPTER
        .find(&format!("<!-- output: {marker} -->"))
        .unwrap_or_else(|| panic!("marker {marker} in docs/src/ctd.md"));
    let block = &CHAPTER[start..];
    let body = block
        .split_once("```text\n")
        .expect("code block")
        .1
        .split_once("```")
        .expect("closing fence")
        .0;
    let lines: Vec<&str> = body.lines().collect();
    let last_cmd = lines
        .iter()
        .rposition(|l| l.starts_with("$ "))
        .expect("a command line");
    lines[last_cmd + 1..].join("\n") + "\n"
}

#[test]
fn ctd_summary_in_the_chapter_is_current() {
    let (code, out, err) = common::run(&["ctd", "tests/data/ctd/north-pacific-small.cnv"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out,
        shown("lander ctd tests/data/ctd/north-pacific-small.cnv")
    );
}

#[test]
fn cast_mission_check_in_the_chapter_is_current() {
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/ctd/north-pacific-small.cnv"
        ),
        dir.path().join("north-pacific-small.cnv"),
    )
    .expect("copy");
    let run_in = |args: &[&str]| {
        let out = common::lander()
            .current_dir(dir.path())
            .args(args)
            .output()
            .expect("runs");
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned()
                + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (code, _) = run_in(&["ctd", "north-pacific-small.cnv", "--write", "cast.toml"]);
    assert_eq!(code, 0);
    let (code, out) = run_in(&["check", "cast.toml"]);
    assert_eq!(code, 0);
    assert_eq!(out, shown("lander check cast.toml"));
}
