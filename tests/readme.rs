//! Figures in README.md are reproduced by the commands shown next to them.

mod common;

/// The block of README.md between a line starting with `first` and one starting with `last`.
fn readme_block(first: &str, last: &str) -> String {
    let readme = include_str!("../README.md");
    let lines: Vec<&str> = readme.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with(first))
        .expect("start line in README");
    let end = start
        + lines[start..]
            .iter()
            .position(|l| l.starts_with(last))
            .expect("end line in README");
    lines[start..=end].join("\n") + "\n"
}

#[test]
fn readme_simulate_capture_matches_the_command() {
    let (code, out, _) = common::run(&["simulate"]);
    assert_eq!(code, 0);
    let expected = readme_block("Mission   Western Pacific 2021", "READY:");
    let got: String = out
        .lines()
        .take_while(|l| !l.starts_with("warning"))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n";
    assert_eq!(got, expected);
}

#[test]
fn readme_sweep_capture_matches_the_command() {
    let (code, out, _) = common::run(&[
        "sweep", "--x", "ballast", "--y", "spheres", "--steps", "8,3",
    ]);
    assert_eq!(code, 0);
    let expected = readme_block(
        "Western Pacific 2021: sweep of ballast_kg × spheres",
        "21 of 24 cells",
    );
    assert_eq!(out, expected);
}
