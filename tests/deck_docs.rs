//! The command output shown in docs/src/deck.md is what the commands print.

mod common;

/// The fenced block of docs/src/deck.md that starts with `$ <command>`: (args, output).
fn block(command: &str) -> (Vec<String>, String) {
    let doc = include_str!("../docs/src/deck.md");
    let start = doc
        .find(&format!("$ lander {command}"))
        .expect("command in deck.md");
    let rest = &doc[start..];
    let end = rest.find("```").expect("end of block");
    let body = &rest[..end];
    let (first, out) = body.split_once('\n').expect("output");
    let args = first
        .trim_start_matches("$ lander ")
        .split_whitespace()
        .map(str::to_string)
        .collect();
    (args, out.to_string())
}

fn assert_block(command: &str) {
    let (args, expected) = block(command);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (_, out, err) = common::run(&args);
    assert_eq!(
        out,
        expected,
        "docs/src/deck.md drifted from `lander {}` ({err})",
        args.join(" ")
    );
}

#[test]
fn deck_chapter_cruise_output_matches_the_command() {
    assert_block("cruise");
}

#[test]
fn deck_chapter_check_output_matches_the_command() {
    assert_block("check");
}

/// Whether `actual` matches `expected`, where a line `...` stands for any number of lines.
fn matches(expected: &[&str], actual: &[&str]) -> bool {
    match expected.iter().position(|l| *l == "...") {
        None => expected == actual,
        Some(i) => {
            let (head, rest) = (&expected[..i], &expected[i + 1..]);
            if actual.len() < head.len() || actual[..head.len()] != *head {
                return false;
            }
            let tail = &actual[head.len()..];
            (0..=tail.len()).any(|skip| matches(rest, &tail[skip..]))
        }
    }
}

/// Every ```` ```console ```` block of docs/src/deck.md: `$ lander ARGS` and its output, where a
/// line `...` stands for any number of lines (the timeline, the shortfall, the learning loop).
#[test]
fn deck_chapter_console_blocks_match_the_commands() {
    let doc = include_str!("../docs/src/deck.md");
    let mut blocks = 0;
    let mut rest = doc;
    while let Some(at) = rest.find("```console\n") {
        let body = &rest[at + "```console\n".len()..];
        let end = body.find("```").expect("end of block");
        let (first, expected) = body[..end].split_once('\n').expect("command and output");
        let args: Vec<&str> = first
            .strip_prefix("$ lander ")
            .expect("a lander command")
            .split_whitespace()
            .collect();
        let (_, out, err) = common::run(&args);
        let expected: Vec<&str> = expected.lines().map(str::trim_end).collect();
        let actual: Vec<&str> = out.lines().map(str::trim_end).collect();
        assert!(
            matches(&expected, &actual),
            "docs/src/deck.md drifted from `{first}` ({err}):\n{out}"
        );
        blocks += 1;
        rest = &body[end..];
    }
    assert!(blocks >= 3, "only {blocks} console blocks");
}
