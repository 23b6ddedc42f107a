//! The README and the manual (`docs/src`) never drift from the program:
//!
//! - every ```` ```console ```` block (`$ lander ARGS` then its output) is run and compared;
//! - every planner screen (a ```` ```text ```` block after `<!-- screen: ... -->`) is rendered
//!   on a `TestBackend` through the real event loop and compared;
//! - the README's picture `assets/planner-80x24.svg` is the real 80×24 screen, with colours;
//! - `docs/src/mission-reference.md` is generated from the shipped missions and the validator;
//! - every relative link and anchor in `docs/src` and README.md resolves;
//! - every figure quoted in prose comes from the command that prints it, and is what it
//!   prints now. A line of its own defines a figure, `<!-- figure NAME: lander ARGS :: LABEL
//!   -->` (on one line): the first number (or `h:mm:ss` time) after the first `LABEL` in the
//!   output of `lander ARGS`, run in a copy of the repository's files like the console blocks
//!   (`LABEL #2`: the second figure after it). The prose quotes it as
//!   `<!--f NAME-->66.85<!--/f-->`, as often as it likes; the comments do not show on the page,
//!   and the inline ones hold no `--`, which CommonMark before 0.31 does not allow in an inline
//!   comment. Every
//!   chapter's figures are checked here, those of chapters checked elsewhere too. A figure no
//!   command prints (a paper's constant, a limit the text sets, a benchmark) is written plainly.
//!
//! `LANDER_BLESS=1 cargo test --test docs` rewrites everything that drifted.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use lander::cli::tui::{TuiArgs, build_app};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};

/// The repository root.
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Whether to rewrite stale files instead of failing.
fn bless() -> bool {
    std::env::var_os("LANDER_BLESS").is_some_and(|v| v == "1")
}

/// Compares `path` (relative to the root) with `want`; rewrites it when blessing.
fn check_file(path: &str, want: &str) {
    let full = root().join(path);
    let have = std::fs::read_to_string(&full).unwrap_or_default();
    if have == want {
        return;
    }
    if bless() {
        std::fs::write(&full, want).expect("rewrite the stale file");
        eprintln!("blessed {path}");
        return;
    }
    let line = have
        .lines()
        .zip(want.lines())
        .position(|(a, b)| a != b)
        .unwrap_or_else(|| have.lines().count().min(want.lines().count()));
    panic!(
        "{path} is stale (first difference at line {}):\n  file: {:?}\n  now:  {:?}\n\
         regenerate with: LANDER_BLESS=1 cargo test --test docs",
        line + 1,
        have.lines().nth(line).unwrap_or("<end>"),
        want.lines().nth(line).unwrap_or("<end>"),
    );
}

/// README.md and every chapter of the manual, as paths relative to the root.
fn documents() -> Vec<String> {
    let mut out = vec!["README.md".to_string()];
    let mut chapters: Vec<String> = std::fs::read_dir(root().join("docs/src"))
        .expect("docs/src exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/src/{n}"))
        .collect();
    chapters.sort();
    out.extend(chapters);
    out
}

/// Chapters whose outputs their own tests check (tests/ctd_docs.rs, tests/calibration_dives.rs,
/// tests/deck_docs.rs, the live tests), in their own conventions: links only here.
const CHECKED_ELSEWHERE: &[&str] = &[
    "docs/src/ctd.md",
    "docs/src/calibration.md",
    "docs/src/deck.md",
    "docs/src/live.md",
];

/// The documents whose command outputs and screens this file checks.
fn checked_documents() -> Vec<String> {
    documents()
        .into_iter()
        .filter(|d| !CHECKED_ELSEWHERE.contains(&d.as_str()))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Console blocks
// ---------------------------------------------------------------------------------------------

/// Splits a shell-like command line into words (double and single quotes, no expansion).
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut any = false;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => cur.push(c),
            (None, '"' | '\'') => {
                quote = Some(c);
                any = true;
            }
            (None, '#') if !any && cur.is_empty() => break,
            (None, c) if c.is_whitespace() => {
                if any || !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                any = false;
            }
            (None, c) => cur.push(c),
        }
    }
    if any || !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A copy of the files commands in the manual read (missions, assets, test tables), so that
/// commands that write (`calibrate --write`, `report --out`) change nothing in the repository.
fn sandbox() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    for sub in ["missions", "assets", "tests/data", "docs/examples"] {
        copy_dir(&root().join(sub), &dir.path().join(sub));
    }
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create sandbox folder");
    for entry in std::fs::read_dir(from).expect("read folder").flatten() {
        let path = entry.path();
        let target = to.join(entry.file_name());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).expect("copy into sandbox");
        }
    }
}

/// What a command prints (standard output, then standard error), as the manual shows it.
fn run_in(dir: &Path, args: &[String]) -> Vec<String> {
    let out = common::lander()
        .args(args)
        .current_dir(dir)
        .env("COLUMNS", "100")
        .output()
        .expect("lander runs");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    text.lines().map(|l| l.trim_end().to_string()).collect()
}

/// Whether `actual` matches `expected`, where a line `...` stands for any number of lines.
fn matches(expected: &[String], actual: &[String]) -> bool {
    match expected.iter().position(|l| l == "...") {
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

/// The expected output rewritten from `actual`, keeping the shape of `expected`: the lines
/// before its first `...` and after its last as many as it had, and each excerpt between two
/// `...` found again by its first line's label (the text before its first digit).
fn blessed(expected: &[String], actual: &[String]) -> Vec<String> {
    let segments: Vec<&[String]> = expected.split(|l| l == "...").collect();
    if segments.len() == 1 {
        return actual.to_vec();
    }
    let (head, tail) = (segments[0].len(), segments[segments.len() - 1].len());
    if head + tail > actual.len() {
        return actual.to_vec();
    }
    let mut out = actual[..head].to_vec();
    let mut at = head;
    let end = actual.len() - tail;
    for seg in &segments[1..segments.len() - 1] {
        out.push("...".into());
        let Some(first) = seg.first() else { continue };
        // The label before the first figure, which a drift of the figures leaves alone.
        let key: String = first.chars().take_while(|c| !c.is_ascii_digit()).collect();
        if let Some(i) = actual[at..end].iter().position(|l| l.starts_with(&key)) {
            let from = at + i;
            let to = (from + seg.len()).min(end);
            out.extend_from_slice(&actual[from..to]);
            at = to;
        }
    }
    out.push("...".into());
    out.extend_from_slice(&actual[end..]);
    out
}

/// Checks (or blesses) every console block of one document.
fn check_console_blocks(doc: &str) -> usize {
    let text = std::fs::read_to_string(root().join(doc)).expect("document readable");
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut out: Vec<String> = Vec::new();
    let mut failures = Vec::new();
    let mut commands = 0;
    let mut i = 0;
    while i < lines.len() {
        out.push(lines[i].clone());
        if lines[i].trim() != "```console" {
            i += 1;
            continue;
        }
        i += 1;
        let dir = sandbox();
        // One block: `$ ` lines and the output under each, up to the closing fence.
        while i < lines.len() && lines[i].trim() != "```" {
            let cmd = lines[i].clone();
            out.push(cmd.clone());
            i += 1;
            let mut expected = Vec::new();
            while i < lines.len() && lines[i].trim() != "```" && !lines[i].starts_with("$ ") {
                expected.push(lines[i].clone());
                i += 1;
            }
            let Some(command) = cmd.strip_prefix("$ ") else {
                failures.push(format!("{doc}: console line is not a command: {cmd:?}"));
                out.extend(expected);
                continue;
            };
            let argv = words(command);
            if argv.first().map(String::as_str) != Some("lander") {
                failures.push(format!("{doc}: only `lander` commands are run: {cmd:?}"));
                out.extend(expected);
                continue;
            }
            commands += 1;
            let actual = run_in(dir.path(), &argv[1..]);
            if matches(&expected, &actual) {
                out.extend(expected);
            } else {
                let at = expected
                    .iter()
                    .zip(&actual)
                    .position(|(a, b)| a != b)
                    .unwrap_or(expected.len().min(actual.len()));
                failures.push(format!(
                    "{doc}: `{command}` drifted at output line {}:\n  doc: {:?}\n  now: {:?}",
                    at + 1,
                    expected.get(at).map_or("<end>", String::as_str),
                    actual.get(at).map_or("<end>", String::as_str),
                ));
                out.extend(blessed(&expected, &actual));
            }
        }
        if i < lines.len() {
            out.push(lines[i].clone());
        }
        i += 1;
    }
    finish(doc, &text, out, failures);
    commands
}

/// Rewrites `doc` with `out` when blessing, or fails with every difference.
fn finish(doc: &str, text: &str, out: Vec<String>, failures: Vec<String>) {
    if failures.is_empty() {
        return;
    }
    if bless() {
        let mut new = out.join("\n");
        if text.ends_with('\n') {
            new.push('\n');
        }
        std::fs::write(root().join(doc), new).expect("rewrite document");
        eprintln!("blessed {doc}");
        return;
    }
    panic!(
        "{}\nregenerate with: LANDER_BLESS=1 cargo test --test docs",
        failures.join("\n")
    );
}

#[test]
fn every_command_output_in_the_readme_and_the_manual_is_what_the_program_prints() {
    let mut total = 0;
    for doc in checked_documents() {
        total += check_console_blocks(&doc);
    }
    assert!(
        total >= 10,
        "only {total} commands shown: the tour lost its outputs"
    );
}

// ---------------------------------------------------------------------------------------------
// Planner screens
// ---------------------------------------------------------------------------------------------

/// One screen to render: a mission (or the embedded default), keys, a size.
#[derive(Debug, Default)]
struct ScreenSpec {
    mission: Option<String>,
    keys: Vec<Event>,
    width: u16,
    height: u16,
}

/// Parses `tui [MISSION]; keys: vv; size: 80x24` (the text of a `<!-- screen: ... -->` marker).
fn screen_spec(spec: &str) -> ScreenSpec {
    let mut out = ScreenSpec {
        width: 80,
        height: 24,
        ..ScreenSpec::default()
    };
    for part in spec.split(';').map(str::trim) {
        if let Some(k) = part.strip_prefix("keys:") {
            out.keys = keys(k.trim());
        } else if let Some(s) = part.strip_prefix("size:") {
            let (w, h) = s.trim().split_once('x').expect("size: WxH");
            out.width = w.parse().expect("width");
            out.height = h.parse().expect("height");
        } else if let Some(m) = part.strip_prefix("tui") {
            let m = m.trim();
            out.mission = (!m.is_empty()).then(|| m.to_string());
        } else {
            panic!("unknown screen spec part {part:?}");
        }
    }
    out
}

/// Key events from `vv<Tab><Enter>`-style text.
fn keys(text: &str) -> Vec<Event> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        let (code, len) = if c == '<' {
            let end = rest.find('>').expect("closing >");
            let code = match &rest[1..end] {
                "Tab" => KeyCode::Tab,
                "Enter" => KeyCode::Enter,
                "Esc" => KeyCode::Esc,
                "Up" => KeyCode::Up,
                "Down" => KeyCode::Down,
                "Left" => KeyCode::Left,
                "Right" => KeyCode::Right,
                other => panic!("unknown key <{other}>"),
            };
            (code, end + 1)
        } else {
            (KeyCode::Char(c), c.len_utf8())
        };
        out.push(Event::Key(KeyEvent::new(code, KeyModifiers::NONE)));
        rest = &rest[len..];
    }
    out
}

/// The planner's screen after `spec`'s keys, through the real event loop.
fn render(spec: &ScreenSpec, no_color: bool) -> Buffer {
    let args = TuiArgs {
        mission: spec.mission.as_ref().map(PathBuf::from),
        no_color,
        ..TuiArgs::default()
    };
    let mut app = build_app(&args).expect("mission loads");
    // A recovery file in this user's state folder (a planner ended by a signal) would be
    // offered first: the manual shows a fresh start.
    if matches!(app.mode, lander::tui::app::Mode::Recover { .. }) {
        app.mode = lander::tui::app::Mode::Normal;
    }
    let mut terminal =
        Terminal::new(TestBackend::new(spec.width, spec.height)).expect("test terminal");
    let events: Vec<std::io::Result<Event>> = spec.keys.iter().cloned().map(Ok).collect();
    lander::tui::run(&mut terminal, &mut app, events).expect("the loop runs");
    terminal.backend().buffer().clone()
}

/// A buffer as text, trailing blanks cut.
fn buffer_text(buf: &Buffer) -> Vec<String> {
    (0..buf.area.height)
        .map(|y| {
            let line: String = (0..buf.area.width).map(|x| buf[(x, y)].symbol()).collect();
            line.trim_end().to_string()
        })
        .collect()
}

#[test]
fn every_planner_screen_in_the_readme_and_the_manual_is_the_real_screen() {
    let mut screens = 0;
    for doc in checked_documents() {
        let text = std::fs::read_to_string(root().join(&doc)).expect("readable");
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        let mut out = Vec::new();
        let mut failures = Vec::new();
        let mut i = 0;
        while i < lines.len() {
            out.push(lines[i].clone());
            let spec = lines[i]
                .trim()
                .strip_prefix("<!-- screen:")
                .and_then(|s| s.strip_suffix("-->"));
            i += 1;
            let Some(spec) = spec else { continue };
            assert_eq!(
                lines.get(i).map(|l| l.trim()),
                Some("```text"),
                "{doc}: a screen marker must be followed by a ```text block"
            );
            out.push(lines[i].clone());
            i += 1;
            let start = i;
            while i < lines.len() && lines[i].trim() != "```" {
                i += 1;
            }
            let shown = &lines[start..i];
            let now = buffer_text(&render(&screen_spec(spec), true));
            screens += 1;
            if shown != now.as_slice() {
                let at = shown
                    .iter()
                    .zip(&now)
                    .position(|(a, b)| a != b)
                    .unwrap_or(0);
                failures.push(format!(
                    "{doc}: screen `{}` drifted at row {}:\n  doc: {:?}\n  now: {:?}",
                    spec.trim(),
                    at + 1,
                    shown.get(at).map_or("<end>", String::as_str),
                    now.get(at).map_or("<end>", String::as_str),
                ));
            }
            out.extend(now);
        }
        finish(&doc, &text, out, failures);
    }
    assert!(screens >= 2, "only {screens} screens shown");
}

#[test]
fn every_file_excerpt_in_the_manual_is_in_the_file() {
    let mut excerpts = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(root().join(&doc)).expect("readable");
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let Some(file) = line
                .trim()
                .strip_prefix("<!-- excerpt:")
                .and_then(|s| s.strip_suffix("-->"))
            else {
                continue;
            };
            let file = file.trim();
            let content = std::fs::read_to_string(root().join(file))
                .unwrap_or_else(|e| panic!("{doc}: excerpt of {file}: {e}"));
            let have: BTreeSet<&str> = content.lines().map(str::trim_end).collect();
            excerpts += 1;
            for shown in lines[i + 2..]
                .iter()
                .take_while(|l| l.trim() != "```")
                .filter(|l| l.trim() != "...")
            {
                assert!(
                    have.contains(shown.trim_end()),
                    "{doc}: `{shown}` is not a line of {file}"
                );
            }
        }
    }
    assert!(excerpts >= 1, "no file excerpts checked");
}

// ---------------------------------------------------------------------------------------------
// Figures in prose
// ---------------------------------------------------------------------------------------------

/// The start of a figure's definition, a line of its own:
/// `<!-- figure NAME: lander ARGS :: LABEL -->`.
const FIGURE_DEFINITION: &str = "<!-- figure ";
/// The start of a figure's use in prose: `<!--f NAME-->66.85<!--/f-->`.
const FIGURE_USE: &str = "<!--f ";
/// The end of a figure's use.
const FIGURE_USE_END: &str = "<!--/f-->";

/// One figure quoted in prose: the command whose output gives it, the label it follows there,
/// and the byte ranges of its uses in the document (`<!--f NAME-->VALUE<!--/f-->`).
#[derive(Debug, PartialEq)]
struct Figure {
    name: String,
    argv: Vec<String>,
    label: String,
    uses: Vec<std::ops::Range<usize>>,
}

/// The definition on one line, as (name, argv after `lander`, label), or a message.
fn figure_definition(line: &str) -> Result<(String, Vec<String>, String), String> {
    let inner = line
        .trim()
        .strip_prefix(FIGURE_DEFINITION)
        .and_then(|l| l.strip_suffix("-->"))
        .ok_or("a figure definition is one line `<!-- figure NAME: lander ARGS :: LABEL -->`")?;
    let (name, rest) = inner
        .split_once(": ")
        .ok_or("a figure definition needs `NAME: `")?;
    let (command, label) = rest
        .trim_end()
        .split_once(" :: ")
        .ok_or("a figure definition needs `COMMAND :: LABEL`")?;
    let argv = words(command);
    let plain = !name.is_empty()
        && !name.contains("--")
        && !name.ends_with('-')
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
    if !plain {
        return Err(format!(
            "figure name {name:?}: lower-case letters, digits and single -"
        ));
    }
    if argv.first().map(String::as_str) != Some("lander") || label.is_empty() {
        return Err("a figure comes from a `lander` command and a label".into());
    }
    Ok((name.to_string(), argv[1..].to_vec(), label.to_string()))
}

/// Every figure of `text` with its uses, or a message naming the first fault: a malformed
/// definition, a name defined twice, a use of no figure defined, a figure never used.
fn figures(text: &str) -> Result<Vec<Figure>, String> {
    let mut out: Vec<Figure> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if !line.trim_start().starts_with(FIGURE_DEFINITION) {
            continue;
        }
        let (name, argv, label) =
            figure_definition(line).map_err(|e| format!("line {}: {e}", i + 1))?;
        if out.iter().any(|f| f.name == name) {
            return Err(format!("line {}: figure {name} is defined twice", i + 1));
        }
        out.push(Figure {
            name,
            argv,
            label,
            uses: Vec::new(),
        });
    }
    let mut from = 0;
    while let Some(p) = text[from..].find(FIGURE_USE) {
        let at = from + p + FIGURE_USE.len();
        let line = text[..at].matches('\n').count() + 1;
        let (name, rest) = text[at..]
            .split_once("-->")
            .ok_or(format!("line {line}: a figure's use without its `-->`"))?;
        let start = at + name.len() + "-->".len();
        let end = rest.find(FIGURE_USE_END).map(|e| start + e).ok_or(format!(
            "line {line}: a figure's use without its `{FIGURE_USE_END}`"
        ))?;
        let f = out
            .iter_mut()
            .find(|f| f.name == name)
            .ok_or(format!("line {line}: no figure {name:?} is defined here"))?;
        f.uses.push(start..end);
        from = end + FIGURE_USE_END.len();
    }
    if let Some(f) = out.iter().find(|f| f.uses.is_empty()) {
        return Err(format!("figure {} is defined but never used", f.name));
    }
    Ok(out)
}

/// The figure that follows the first `label` in `output`: a number (`66.85`, `-3`, `+0.54`)
/// or a time (`1:36:05`), the first on the rest of the label's line, or the N-th when the label
/// ends in ` #N` (`Descent time #2`: the second figure after `Descent time`).
fn figure_after(output: &[String], label: &str) -> Option<String> {
    let (label, nth) = match label.rsplit_once(" #") {
        Some((l, n)) if n.parse::<usize>().is_ok_and(|n| n >= 1) => (l, n.parse().ok()?),
        _ => (label, 1),
    };
    let line = output.iter().find(|l| l.contains(label))?;
    let rest = &line[line.find(label)? + label.len()..];
    let chars: Vec<char> = rest.chars().collect();
    let mut at = 0;
    let mut found = None;
    for _ in 0..nth {
        let (start, end) = next_figure(&chars, at)?;
        found = Some(chars[start..end].iter().collect());
        at = end;
    }
    found
}

/// The character range of the first figure in `chars` from `from`: digits joined by `.` or
/// `:`, with a sign when one stands right before.
fn next_figure(chars: &[char], from: usize) -> Option<(usize, usize)> {
    // A sign stands before a digit and after no letter or digit (`4-70` is a range).
    let start = (from..chars.len()).find(|&i| {
        chars[i].is_ascii_digit()
            || (matches!(chars[i], '+' | '-' | '−')
                && chars.get(i + 1).is_some_and(char::is_ascii_digit)
                && (i == 0 || !chars[i - 1].is_alphanumeric()))
    })?;
    let mut end = start + 1;
    while end < chars.len() {
        let joins =
            matches!(chars[end], '.' | ':') && chars.get(end + 1).is_some_and(char::is_ascii_digit);
        if chars[end].is_ascii_digit() || joins {
            end += 1;
        } else {
            break;
        }
    }
    Some((start, end))
}

#[test]
fn every_figure_marked_in_the_readme_and_the_manual_is_what_the_program_prints() {
    let dir = sandbox();
    let mut outputs: BTreeMap<Vec<String>, Vec<String>> = BTreeMap::new();
    let mut marked = 0;
    let (mut drifted, mut missing) = (Vec::new(), Vec::new());
    for doc in documents() {
        let text = std::fs::read_to_string(root().join(&doc)).expect("readable");
        let found = figures(&text).unwrap_or_else(|e| panic!("{doc}: {e}"));
        let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
        for f in &found {
            marked += f.uses.len();
            let output = outputs
                .entry(f.argv.clone())
                .or_insert_with(|| run_in(dir.path(), &f.argv));
            let command = format!(
                "figure {}: `lander {}` after {:?}",
                f.name,
                f.argv.join(" "),
                f.label
            );
            let Some(now) = figure_after(output, &f.label) else {
                missing.push(format!("{doc}: {command} prints no figure"));
                continue;
            };
            for used in &f.uses {
                let shown = &text[used.clone()];
                if shown != now {
                    drifted.push(format!(
                        "{doc}: {command} prints {now}, the text says {shown}"
                    ));
                    edits.push((used.clone(), now.clone()));
                }
            }
        }
        if bless() && !edits.is_empty() {
            // From the end, so that a rewritten figure does not move the ones before it.
            edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
            let mut new = text.clone();
            for (range, now) in edits {
                new.replace_range(range, &now);
            }
            std::fs::write(root().join(&doc), new).expect("rewrite document");
            eprintln!("blessed {doc}");
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
    assert!(
        bless() || drifted.is_empty(),
        "{}\nregenerate with: LANDER_BLESS=1 cargo test --test docs",
        drifted.join("\n")
    );
    assert!(marked >= 10, "only {marked} figures marked in prose");
}

#[test]
fn the_figure_reader_finds_definitions_uses_and_figures() {
    let text = "<!-- figure six: lander simulate --spheres 6 :: Descent time -->\n\n\
                barely (<!--f six-->63.76<!--/f--> h, again <!--f six-->63.76<!--/f-->)\n";
    let found = figures(text).expect("well formed");
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].argv, ["simulate", "--spheres", "6"]);
    assert_eq!(found[0].label, "Descent time");
    assert_eq!(found[0].uses.len(), 2);
    assert_eq!(&text[found[0].uses[1].clone()], "63.76");
    for bad in [
        "<!-- figure six: lander x -->\n<!--f six-->1<!--/f-->",
        "<!-- figure six: ls :: a -->\n<!--f six-->1<!--/f-->",
        "<!-- figure Six: lander x :: a -->\n<!--f Six-->1<!--/f-->",
        "<!-- figure six: lander x :: a -->\n<!--f six-->1",
        "<!-- figure six: lander x :: a -->\nno use",
        "<!-- figure six: lander x :: a -->\n<!--f six-->1<!--/f--> <!--f seven-->2<!--/f-->",
        "<!-- figure six: lander x :: a -->\n<!-- figure six: lander y :: b -->\n<!--f six-->1<!--/f-->",
    ] {
        assert!(figures(bad).is_err(), "{bad}");
    }
    let out: Vec<String> = [
        "Descent time (steady)     66.85 h  (Eq. 11)",
        "  margin +0.54 h, lands 1:36:05, fixes 4-70 min.",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    assert_eq!(figure_after(&out, "(steady)").as_deref(), Some("66.85"));
    assert_eq!(figure_after(&out, "margin").as_deref(), Some("+0.54"));
    assert_eq!(figure_after(&out, "lands").as_deref(), Some("1:36:05"));
    assert_eq!(figure_after(&out, "Eq.").as_deref(), Some("11"));
    assert_eq!(figure_after(&out, "(steady) #2").as_deref(), Some("11"));
    assert_eq!(figure_after(&out, "(steady) #3"), None);
    assert_eq!(figure_after(&out, "fixes #2").as_deref(), Some("70"));
    assert_eq!(figure_after(&out, "nowhere"), None);
}

/// `HH:MM:SS` of a time of day, s since midnight (any day), rounded to the second.
fn clock(t_s: f64) -> String {
    let s = t_s.rem_euclid(86_400.0).round() as u64 % 86_400;
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// The shipped whole-dive feed does not hold the release command (a USBL feed has no such
/// sentence), so the manual gives its time, to be typed as `--release-at`: it is the feed
/// generator's (`examples/live_feed.rs whole-dive`, `DivePlan::shipped` on the embedded
/// mission), and the drop and the landing beside it too.
#[test]
fn the_manual_gives_the_whole_dive_feeds_release_time_from_the_generator() {
    let mission = lander::mission::embedded();
    let plan = lander::live::synth::DivePlan::shipped();
    let timeline = plan
        .timeline(&mission)
        .expect("the shipped dive has a timeline");
    let drop_s = plan.base.drop_utc_s;
    let (drop, landing, release) = (
        clock(drop_s),
        clock(drop_s + timeline.landing_s),
        clock(drop_s + timeline.release_cmd_s),
    );
    for doc in ["assets/live/README.md", "docs/src/live.md"] {
        let text = std::fs::read_to_string(root().join(doc)).expect("readable");
        for (what, want) in [
            ("the release", format!("--release-at {release}")),
            ("the landing", format!("landed at {landing}")),
            ("the drop", drop.clone()),
        ] {
            assert!(
                text.contains(&want),
                "{doc} should give {what} of the shipped whole dive as `{want}` (the generator's)"
            );
        }
    }
    // Typed as the manual gives it, the replay takes the command at that time.
    let (code, out, err) = common::run(&[
        "live",
        "--replay",
        "assets/live/whole-dive.nmea",
        "--release-at",
        &release,
        "--speed",
        "0",
        "--format",
        "text",
    ]);
    assert_eq!(code, 0, "{err}");
    let since_drop_s = (timeline.release_cmd_s).round() as u64;
    let sent = format!(
        "release sent T+{}:{:02}:{:02}",
        since_drop_s / 3600,
        since_drop_s / 60 % 60,
        since_drop_s % 60
    );
    assert!(out.contains(&sent), "the replay does not say `{sent}`");
}

// ---------------------------------------------------------------------------------------------
// The README's picture
// ---------------------------------------------------------------------------------------------

/// The colour a terminal with the common xterm palette shows for `c`; `None` is the default.
fn rgb(c: Color) -> Option<&'static str> {
    Some(match c {
        Color::Reset => return None,
        Color::Black => "#000000",
        Color::Red => "#cd3131",
        Color::Green => "#0dbc79",
        Color::Yellow => "#e5e510",
        Color::Blue => "#2472c8",
        Color::Magenta => "#bc3fbc",
        Color::Cyan => "#11a8cd",
        Color::Gray => "#e5e5e5",
        Color::DarkGray => "#666666",
        Color::LightRed => "#f14c4c",
        Color::LightGreen => "#23d18b",
        Color::LightYellow => "#f5f543",
        Color::LightBlue => "#3b8eea",
        Color::LightMagenta => "#d670d6",
        Color::LightCyan => "#29b8db",
        Color::White => "#ffffff",
        // The theme uses only the 16 named colours (DESIGN.md §4); anything else shows plainly.
        Color::Rgb(..) | Color::Indexed(_) => "#cccccc",
    })
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The screen as SVG: one `<text>` per run of cells of one style, stretched to the cell grid
/// so that any monospace font lines up; background runs as rectangles.
fn svg(buf: &Buffer) -> String {
    const CELL_W: f64 = 9.0;
    const CELL_H: f64 = 18.0;
    const BG: &str = "#1e1e1e";
    const FG: &str = "#d4d4d4";
    let (w, h) = (buf.area.width, buf.area.height);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" role="img" aria-label="the lander planner at 80x24">"#,
        f64::from(w) * CELL_W,
        f64::from(h) * CELL_H,
        f64::from(w) * CELL_W,
        f64::from(h) * CELL_H
    );
    let _ = writeln!(
        out,
        r#"<rect width="100%" height="100%" fill="{BG}"/>
<g font-family="DejaVu Sans Mono, Menlo, Consolas, monospace" font-size="15" >"#
    );
    for y in 0..h {
        let mut x = 0;
        while x < w {
            let cell = &buf[(x, y)];
            let style = (cell.fg, cell.bg, cell.modifier);
            let start = x;
            while x < w {
                let c = &buf[(x, y)];
                if (c.fg, c.bg, c.modifier) != style {
                    break;
                }
                x += 1;
            }
            let (mut fg, mut bg) = (rgb(style.0).unwrap_or(FG), rgb(style.1));
            if style.2.contains(Modifier::REVERSED) {
                let old_fg = fg;
                fg = bg.unwrap_or(BG);
                bg = Some(old_fg);
            }
            let (px, py) = (f64::from(start) * CELL_W, f64::from(y) * CELL_H);
            let len = f64::from(x - start) * CELL_W;
            if let Some(bg) = bg {
                let _ = writeln!(
                    out,
                    r#"<rect x="{px}" y="{py}" width="{len}" height="{CELL_H}" fill="{bg}"/>"#
                );
            }
            let weight = if style.2.contains(Modifier::BOLD) {
                r#" font-weight="bold""#
            } else {
                ""
            };
            // One element per word, stretched to its cells: spaces never collapse or drift.
            let cells: Vec<&str> = (start..x).map(|cx| buf[(cx, y)].symbol()).collect();
            let mut i = 0;
            while i < cells.len() {
                if cells[i].trim().is_empty() {
                    i += 1;
                    continue;
                }
                let from = i;
                while i < cells.len() && !cells[i].trim().is_empty() {
                    i += 1;
                }
                let word: String = cells[from..i].concat();
                let wx = f64::from(start) * CELL_W + from as f64 * CELL_W;
                let _ = writeln!(
                    out,
                    r#"<text x="{wx}" y="{}" fill="{fg}"{weight} textLength="{}" lengthAdjust="spacingAndGlyphs">{}</text>"#,
                    py + CELL_H * 0.78,
                    (i - from) as f64 * CELL_W,
                    xml_escape(&word)
                );
            }
        }
    }
    out.push_str("</g>\n</svg>\n");
    out
}

#[test]
fn the_readme_picture_is_the_real_planner_at_80x24_in_colour() {
    let spec = ScreenSpec {
        width: 80,
        height: 24,
        ..ScreenSpec::default()
    };
    let buf = render(&spec, false);
    let picture = svg(&buf);
    // The picture is of the real screen: the title, the checks and some colour are in it.
    let screen = buffer_text(&buf).join("\n");
    assert!(screen.contains("Western Pacific 2021") && screen.contains("READY"));
    assert!(picture.contains(">Western<") && picture.contains(">READY<"));
    assert!(picture.contains(rgb(Color::Green).expect("named colour")));
    check_file("assets/planner-80x24.svg", &picture);
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README");
    assert!(
        readme.contains("assets/planner-80x24.svg"),
        "README shows the picture"
    );
}

// ---------------------------------------------------------------------------------------------
// Mission-file reference
// ---------------------------------------------------------------------------------------------

/// One key of the mission file as the shipped missions and the validator describe it.
struct KeyDoc {
    table: String,
    key: String,
    example: String,
    comment: String,
    required: bool,
    default: String,
    allowed: String,
    shipped_in: String,
}

/// The comment lines directly above an item (the `#` stripped), joined.
fn comment_of(decor: &toml_edit::Decor) -> String {
    let prefix = decor
        .prefix()
        .and_then(|p| p.as_str())
        .unwrap_or_default()
        .to_string();
    // Only the paragraph of comment lines right above the key (a file header stays out).
    let lines: Vec<&str> = prefix.lines().map(str::trim).collect();
    let start = lines
        .iter()
        .rposition(|l| !l.starts_with('#') || l.trim_start_matches('#').trim().is_empty())
        .map_or(0, |i| i + 1);
    lines[start..]
        .iter()
        .filter_map(|l| l.strip_prefix('#'))
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ")
}

/// What a key without a comment in any shipped mission means: the file's own header keys, the
/// record `lander calibrate --write` leaves (written without comments) and the deck's inventory.
/// A key with neither a comment nor a note here fails the generator: every key is described.
fn uncommented_note(table: &str, key: &str) -> Option<&'static str> {
    Some(match (table, key) {
        ("", "schema") => "Version of the mission-file format.",
        ("", "name") => "The mission's name, shown in every output and on the pre-dive sheet.",
        ("calibration", "log") => {
            "The dive log the calibration was fitted to (a path relative to the mission file; several dives: `site.dive_logs`)."
        }
        ("calibration", "fit") => {
            "What was fitted: `drag-scale`, `drag-scale+added-mass`, `weight-trim` or `drag-scale+weight-trim`."
        }
        ("calibration", "base_mission") => {
            "The mission the calibration started from, as named on the command line."
        }
        ("calibration", "base_fingerprint") => {
            "Fingerprint of the base mission's model parameters: says which model the calibration corrects."
        }
        ("calibration", "command") => "The command that wrote this calibration, to redo it.",
        ("calibration", "fixes") => "How many fixes of the log the fit used.",
        ("calibration", "drag_scale_before") => "`drag.scale` before the fit.",
        ("calibration", "added_mass_before_kg") => "`lander.added_mass_kg` before the fit.",
        ("calibration", "rms_before_m") => {
            "RMS depth residual of the base model against the log's fixes, before the fit."
        }
        ("calibration", "weight_trim_before_kg") => "`lander.weight_trim_kg` before the fit.",
        ("calibration", "rms_after_m") => {
            "RMS depth residual of the calibrated model against the log's fixes."
        }
        ("inventory", "spheres") => {
            "Flotation spheres on board: designs with more are not buildable."
        }
        ("inventory.weight[]", "name") => {
            "A kind of weight on board, named as the loading list names it (unique)."
        }
        ("inventory.weight[]", "mass_kg") => "Mass in air of one weight of this kind.",
        ("inventory.weight[]", "count") => "How many weights of this kind are on board.",
        ("inventory.plate[]", "name") => {
            "A ballast plate on board, named as the loading list names it (unique)."
        }
        ("inventory.plate[]", "area_m2") => {
            "The plate's area (the design's plate area is one of these)."
        }
        ("inventory.plate[]", "mass_kg") => {
            "Mass in air of one plate of this kind (counts toward the ballast)."
        }
        ("inventory.plate[]", "count") => "How many plates of this kind are on board.",
        _ => return None,
    })
}

/// Keys the validator accepts that no shipped mission holds, each shown on a copy of a shipped
/// mission with the key added: (base mission, table, the key's line with its comment).
const UNSHIPPED: &[(&str, &str, &str)] = &[
    (
        "western-pacific-2021.toml",
        "live",
        "# Raise the `no-fix` alarm of `lander live` after this long without an accepted fix.\nno_fix_alarm_s = 60.0\n\
         # Raise the `outside-radius` alarm when the predicted landing point lies farther than this\n\
         # from the drop point (left out: no such alarm).\nlanding_radius_m = 2000.0\n",
    ),
    (
        "western-pacific-2021-seawater.toml",
        "buoyancy",
        "# Density at which `lander.sphere_buoyancy_kg` holds (glass-sphere makers quote sea water,\n\
         # e.g. 1025); left out: `reference_density_kg_m3`.\nsphere_reference_density_kg_m3 = 1025.0\n",
    ),
    (
        "western-pacific-2021.toml",
        "water",
        "model = \"cast\"\n\
         # With `model = \"cast\"`: the CTD cast that is the water column, a Sea-Bird .cnv file\n\
         # relative to the mission file (`lander ctd CAST --write` writes such a mission).\n\
         cast = \"casts/north-pacific.cnv\"\n",
    ),
];

/// The mission parsed for a probe; a `model = "cast"` mission reads the North Pacific fixture
/// cast whatever path it names.
fn probe_parse(text: &str) -> Result<lander::mission::Mission, lander::mission::MissionError> {
    lander::load::parse_with(text, "probe.toml", &|_| {
        std::fs::read(root().join("tests/data/ctd/north-pacific-small.cnv"))
            .map_err(|e| e.to_string())
    })
}

/// The unit a key's name declares (DESIGN.md §3: units in names), or `—`.
fn unit_of(key: &str) -> &'static str {
    const SUFFIXES: &[(&str, &str)] = &[
        ("_n_s2_m2", "N·s²/m²"),
        ("_n_s_m", "N·s/m"),
        ("_mm_per_m_s", "mm per m/s"),
        ("_kg_per_km", "kg per 1000 m"),
        ("_kg_m3", "kg/m³"),
        ("_m_s2", "m/s²"),
        ("_m_s", "m/s"),
        ("_m2", "m²"),
        ("_m3", "m³"),
        ("_kg", "kg"),
        ("_mm", "mm"),
        ("_deg", "degrees"),
        ("_rel", "relative (fraction of the value)"),
        ("_c", "°C"),
        ("_h", "h"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    // `spheres_min`, `spheres_max`: bounds of what the rest of the name says (no key is in
    // minutes: durations are in s or h).
    let key = key
        .strip_suffix("_min")
        .or_else(|| key.strip_suffix("_max"))
        .unwrap_or(key);
    SUFFIXES
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or("—", |(_, u)| u)
}

/// The text of a TOML value as written, without its decoration.
fn value_text(item: &toml_edit::Item) -> String {
    // An array of tables (`[[component]]`) is shown by its first entry's keys.
    let Some(v) = item.as_value() else {
        return "(a list of tables)".to_string();
    };
    let mut v = v.clone();
    v.decor_mut().clear();
    let s = v.to_string();
    let s = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if s.chars().count() > 40 {
        let end = match s.chars().next() {
            Some('[') => "…]",
            Some('"') => "…\"",
            _ => "…",
        };
        s.chars().take(37).collect::<String>() + end
    } else {
        s
    }
}

/// The first message about `key` when `text` is parsed, if the mission is refused.
fn refusal(text: &str, key: &str) -> Option<Result<String, String>> {
    match probe_parse(text) {
        Ok(_) => None,
        Err(lander::mission::MissionError::Invalid {
            key: k, allowed, ..
        }) if k == key || k.ends_with(&format!(".{}", key.rsplit('.').next().unwrap_or(key))) => {
            Some(Ok(allowed))
        }
        Err(e) => Some(Err(e.to_string())),
    }
}

/// The table at a dotted path (`inventory.weight[]`: the first table of an array of tables).
fn table_mut<'a>(
    doc: &'a mut toml_edit::DocumentMut,
    table: &str,
) -> Option<&'a mut dyn toml_edit::TableLike> {
    let mut cur: &mut dyn toml_edit::TableLike = doc.as_table_mut();
    if table.is_empty() {
        return Some(cur);
    }
    for seg in table.split('.') {
        let next = match seg.strip_suffix("[]") {
            Some(name) => cur
                .get_mut(name)?
                .as_array_of_tables_mut()?
                .get_mut(0)
                .map(|t| t as &mut dyn toml_edit::TableLike)?,
            None => cur.get_mut(seg)?.as_table_like_mut()?,
        };
        cur = next;
    }
    Some(cur)
}

/// The mission text with `table.key` set to `value` (parsed as a TOML value).
fn with_value(doc: &toml_edit::DocumentMut, table: &str, key: &str, value: &str) -> String {
    let mut d = doc.clone();
    let v: toml_edit::Value = value.parse().expect("probe value");
    if let Some(t) = table_mut(&mut d, table) {
        t.insert(key, toml_edit::Item::Value(v));
    }
    d.to_string()
}

/// What the validator allows for a key: the message it gives for values far out of any range.
fn allowed(doc: &toml_edit::DocumentMut, table: &str, key: &str, item: &toml_edit::Item) -> String {
    let dotted = if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}").replace("[]", "")
    };
    let probes: &[&str] = match item.as_value() {
        Some(toml_edit::Value::Float(_)) => &["-1e300", "1e300", "0.0"],
        Some(toml_edit::Value::Integer(_)) => &["-1", "0", "9223372036854775807"],
        Some(toml_edit::Value::String(_)) => &["\"?\""],
        Some(toml_edit::Value::Array(_)) => &["[]", "[-1e300]"],
        _ => &[],
    };
    let mut said = Vec::new();
    for probe in probes {
        match refusal(&with_value(doc, table, key, probe), &dotted) {
            Some(Ok(a)) if !said.contains(&a) => said.push(a),
            Some(Ok(_)) => {}
            Some(Err(message)) => {
                // A schema error (wrong type, unknown variant): keep what it says is expected.
                if let Some(expected) = message.split("expected ").nth(1) {
                    let e = format!("expected {}", expected.trim_end_matches('.'));
                    if !said.contains(&e) {
                        said.push(e);
                    }
                }
            }
            None => {}
        }
    }
    if said.is_empty() {
        "any value of its type".into()
    } else {
        said.join("; ")
    }
}

/// Whether the key may be left out, and what it is then (from the parsed mission as JSON). A
/// key the mission's JSON leaves out when it is at its default (`weight_trim_kg` at 0) shows
/// that default: the mission without the key is the mission with the key at its type's zero.
fn default_of(doc: &toml_edit::DocumentMut, table: &str, key: &str) -> (bool, String) {
    let mut d = doc.clone();
    if let Some(t) = table_mut(&mut d, table) {
        t.remove(key);
    }
    let json = |m: &lander::mission::Mission| serde_json::to_value(m).ok();
    match probe_parse(&d.to_string()) {
        Err(_) => (true, String::new()),
        Ok(m) => {
            let mut v = json(&m);
            for seg in table.split('.').filter(|s| !s.is_empty()) {
                v = match seg.strip_suffix("[]") {
                    Some(name) => v.and_then(|v| v.get(name).and_then(|a| a.get(0)).cloned()),
                    None => v.and_then(|v| v.get(seg).cloned()),
                };
            }
            let shown = match v.as_ref().and_then(|v| v.get(key)) {
                Some(serde_json::Value::Null) => "none".to_string(),
                Some(v) => v.to_string(),
                None => ["0.0", "0", "false", "\"\""]
                    .into_iter()
                    .find(|zero| {
                        probe_parse(&with_value(&d, table, key, zero))
                            .is_ok_and(|z| json(&z) == json(&m))
                    })
                    .map_or_else(|| "none".to_string(), str::to_string),
            };
            (false, shown)
        }
    }
}

/// Every table of a mission with its keys (values only), depth first; an array of tables is
/// described by its first table (`component[]`).
type TableItems = Vec<(String, String, Vec<(String, toml_edit::Item, String)>)>;

fn walk(path: &str, table: &dyn toml_edit::TableLike, note: String, out: &mut TableItems) {
    let mut items = Vec::new();
    let mut nested = Vec::new();
    for (k, item) in table.iter() {
        let decor = table
            .key(k)
            .map(|k| k.leaf_decor().clone())
            .unwrap_or_default();
        let dotted = if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        };
        if item.is_value() {
            items.push((k.to_string(), item.clone(), comment_of(&decor)));
        } else if let Some(t) = item.as_table() {
            nested.push((
                dotted,
                t as &dyn toml_edit::TableLike,
                comment_of(t.decor()),
            ));
        } else if let Some(first) = item.as_array_of_tables().and_then(|a| a.get(0)) {
            nested.push((
                format!("{dotted}[]"),
                first as &dyn toml_edit::TableLike,
                comment_of(first.decor()),
            ));
        }
    }
    if !items.is_empty() || path.is_empty() {
        out.push((path.to_string(), note, items));
    }
    for (p, t, n) in nested {
        walk(&p, t, n, out);
    }
}

/// The reference chapter, generated.
fn mission_reference() -> String {
    let mut missions: Vec<PathBuf> = std::fs::read_dir(root().join("missions"))
        .expect("missions/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    // The embedded default first: its values are the examples; the others add their tables.
    missions.sort_by_key(|p| {
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
        (name.as_deref() != Some("western-pacific-2021.toml"), name)
    });
    let mission_count = missions.len();
    // Every key of every shipped mission, first described where it first appears; the
    // probes run on the mission that has the key (a table's keys only make sense together).
    let mut keys: BTreeMap<(usize, String, String), KeyDoc> = BTreeMap::new();
    let mut table_order: Vec<String> = vec![String::new()];
    let mut table_notes: BTreeMap<String, String> = BTreeMap::new();
    let mut seen: BTreeSet<(String, String)> = BTreeSet::new();
    let mut sources: Vec<(String, String)> = missions
        .iter()
        .map(|path| {
            let file = format!(
                "missions/{}",
                path.file_name().expect("name").to_string_lossy()
            );
            (
                file,
                std::fs::read_to_string(path).expect("mission readable"),
            )
        })
        .collect();
    for (base, table, lines) in UNSHIPPED {
        let text = std::fs::read_to_string(root().join("missions").join(base)).expect("base");
        let mut doc: toml_edit::DocumentMut = text.parse().expect("TOML");
        let add: toml_edit::DocumentMut = format!("[{table}]\n{lines}").parse().expect("TOML");
        let added = add[table].as_table().expect("table").clone();
        match doc.get_mut(table).and_then(toml_edit::Item::as_table_mut) {
            Some(t) => {
                for (k, item) in added.iter() {
                    t.insert(k, item.clone());
                    if let (Some(mut key), Some(from)) = (t.key_mut(k), added.key(k)) {
                        *key.leaf_decor_mut() = from.leaf_decor().clone();
                    }
                }
            }
            None => doc[table] = toml_edit::Item::Table(added),
        }
        sources.push((
            format!("no shipped mission; shown on a copy of missions/{base}"),
            doc.to_string(),
        ));
    }
    for (file, text) in &sources {
        let file = file.clone();
        let doc: toml_edit::DocumentMut = text.parse().expect("shipped mission is TOML");
        let mut visit = |table: &str, items: Vec<(String, toml_edit::Item, String)>| {
            if !table_order.iter().any(|t| t == table) {
                table_order.push(table.to_string());
            }
            let order = table_order
                .iter()
                .position(|t| t == table)
                .expect("just pushed");
            // A comment above several keys describes each of them.
            let mut last: Option<(String, String)> = None;
            for (idx, (key, item, comment)) in items.into_iter().enumerate() {
                let comment = if !comment.is_empty() {
                    last = Some((key.clone(), comment.clone()));
                    comment
                } else if let Some((first, said)) = &last {
                    let dotted = if table.is_empty() {
                        first.clone()
                    } else {
                        format!("{table}.{first}")
                    };
                    format!("(Described together with `{dotted}`.) {said}")
                } else {
                    let known = seen.contains(&(table.to_string(), key.clone()));
                    match uncommented_note(table, &key) {
                        Some(note) => note.to_string(),
                        None if known => String::new(),
                        None => panic!(
                            "{file}: `{table}.{key}` has no comment and no note in tests/docs.rs"
                        ),
                    }
                };
                if !seen.insert((table.to_string(), key.clone())) {
                    if let Some(k) = keys.values_mut().find(|k| k.table == table && k.key == key)
                        && file.starts_with("missions/")
                        && !k.shipped_in.contains(&file)
                    {
                        k.shipped_in.push_str(", ");
                        k.shipped_in.push_str(&file);
                    }
                    continue;
                }
                let (required, default) = default_of(&doc, table, &key);
                keys.insert(
                    (order, format!("{idx:04}"), key.clone()),
                    KeyDoc {
                        table: table.to_string(),
                        key: key.clone(),
                        example: value_text(&item),
                        comment,
                        required,
                        default,
                        allowed: allowed(&doc, table, &key, &item),
                        shipped_in: file.clone(),
                    },
                );
            }
        };
        let mut tables = TableItems::new();
        walk("", doc.as_table(), String::new(), &mut tables);
        for (name, note, items) in tables {
            table_notes.entry(name.clone()).or_insert(note);
            visit(&name, items);
        }
    }

    let mut out = String::from(
        "# Mission-file reference\n\n\
         <!-- GENERATED by tests/docs.rs from missions/*.toml and the validator: do not edit;\n\
         regenerate with LANDER_BLESS=1 cargo test --test docs -->\n\n\
         A mission is a TOML file. This page lists every key that appears in a shipped mission\n\
         (`missions/*.toml`), table by table: what it means and where its value comes from (the\n\
         comment above it in the shipped file, units in the key's name), whether it may be left\n\
         out and what it is then, and the values the program accepts (what the validator says\n\
         when a value is out of range). Unknown keys are errors: a typo is never ignored. Keys\n\
         shipped only in `missions/western-pacific-2021-deck.toml` belong to `schema = 2`\n\
         missions, the deck's components and inventory (see [the deck](deck.md)).\n",
    );
    let mut current: Option<String> = None;
    for k in keys.values() {
        if current.as_deref() != Some(&k.table) {
            current = Some(k.table.clone());
            if k.table.is_empty() {
                out.push_str("\n## Top level\n\n");
            } else {
                match k.table.strip_suffix("[]") {
                    Some(aot) => {
                        let _ = write!(out, "\n## `[[{aot}]]` (each entry)\n\n");
                    }
                    None => {
                        let _ = write!(out, "\n## `[{}]`\n\n", k.table);
                    }
                }
                if let Some(note) = table_notes.get(&k.table).filter(|n| !n.is_empty()) {
                    let _ = writeln!(out, "{note}\n");
                }
            }
        }
        // A comment that covers several keys is written once, above the first.
        let meaning = k.comment.replace('|', "\\|");
        let _ = write!(
            out,
            "### `{}`\n\n{}\n\n- unit: {}\n- example: `{}` ({})\n- {}\n- accepted: {}\n\n",
            if k.table.is_empty() {
                k.key.clone()
            } else {
                format!("{}.{}", k.table, k.key)
            },
            meaning,
            unit_of(&k.key),
            k.example,
            if k.shipped_in.matches("missions/").count() == mission_count {
                "every shipped mission".to_string()
            } else {
                k.shipped_in.clone()
            },
            if k.required {
                "required".to_string()
            } else {
                format!("optional; left out: `{}`", k.default)
            },
            k.allowed.replace('|', "\\|"),
        );
    }
    out
}

#[test]
fn the_mission_reference_is_generated_from_the_shipped_missions_and_the_validator() {
    let reference = mission_reference();
    for key in [
        "lander.frame_mass_kg",
        "drag.plate_factor",
        "site.depth_m",
        "water.model",
        "uncertainty.drag_scale_rel",
        "calibration.fit",
    ] {
        assert!(reference.contains(&format!("### `{key}`")), "{key} missing");
    }
    check_file("docs/src/mission-reference.md", &reference);
}

// ---------------------------------------------------------------------------------------------
// Links
// ---------------------------------------------------------------------------------------------

/// The anchor mdBook gives a heading: lower case, alphanumerics, `-` for spaces, `_` kept.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            c if c.is_alphanumeric() || c == '_' || c == '-' => Some(c),
            ' ' => Some('-'),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file (its headings, outside code blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut fence = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
        }
        if !fence && line.starts_with('#') {
            let heading = line.trim_start_matches('#');
            let base = anchor(heading);
            let mut a = base.clone();
            let mut n = 1;
            while out.contains(&a) {
                a = format!("{base}-{n}");
                n += 1;
            }
            out.insert(a);
        }
    }
    out
}

/// Every `](target)` link of a Markdown file outside code, with its line.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut fence = false;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence {
            continue;
        }
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(end) = after.find(')') else { break };
            out.push((n + 1, after[..end].to_string()));
            rest = &after[end..];
        }
    }
    out
}

#[test]
fn every_relative_link_and_anchor_in_the_manual_and_readme_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for doc in documents() {
        let path = root().join(&doc);
        let text = std::fs::read_to_string(&path).expect("readable");
        for (line, target) in links(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let (file, frag) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let dest = if file.is_empty() {
                path.clone()
            } else {
                path.parent().expect("folder").join(file)
            };
            if !dest.exists() {
                broken.push(format!("{doc}:{line}: {target}: no such file"));
                continue;
            }
            if let Some(frag) = frag {
                let dest_text = std::fs::read_to_string(&dest).unwrap_or_default();
                if !anchors(&dest_text).contains(frag) {
                    broken.push(format!("{doc}:{line}: {target}: no heading #{frag}"));
                }
            }
        }
    }
    // SUMMARY.md lists every chapter, and every chapter is in it.
    let summary = std::fs::read_to_string(root().join("docs/src/SUMMARY.md")).expect("SUMMARY");
    let listed: BTreeSet<String> = links(&summary).into_iter().map(|(_, t)| t).collect();
    for doc in documents()
        .into_iter()
        .filter(|d| d.starts_with("docs/src/"))
    {
        let name = doc.trim_start_matches("docs/src/").to_string();
        if name != "SUMMARY.md" && !listed.contains(&name) {
            broken.push(format!("{doc}: not listed in docs/src/SUMMARY.md"));
        }
    }
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
    assert!(checked >= 10, "only {checked} links checked");
}

#[test]
fn the_link_checker_finds_headings_and_links() {
    let text = "# The model\n## Known gaps (paper)\n```\n# not a heading\n```\nsee [x](a.md#b) and [y](#the-model)\n";
    let a = anchors(text);
    assert!(
        a.contains("the-model") && a.contains("known-gaps-paper"),
        "{a:?}"
    );
    assert!(!a.contains("not-a-heading"));
    assert_eq!(
        links(text),
        vec![(6, "a.md#b".to_string()), (6, "#the-model".to_string())]
    );
}

#[test]
fn the_output_matcher_skips_lines_only_at_an_ellipsis() {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    assert!(matches(&s(&["a", "...", "d"]), &s(&["a", "b", "c", "d"])));
    assert!(matches(&s(&["a", "..."]), &s(&["a"])));
    assert!(!matches(&s(&["a", "...", "d"]), &s(&["a", "b"])));
    assert!(!matches(&s(&["a", "b"]), &s(&["a", "c"])));
    assert_eq!(
        blessed(&s(&["x", "...", "y"]), &s(&["a", "b", "c", "d"])),
        s(&["a", "...", "d"])
    );
    assert_eq!(
        blessed(&s(&["...", "c 1", "..."]), &s(&["a", "b", "c 2", "d"])),
        s(&["...", "c 2", "..."])
    );
    assert_eq!(
        words("lander report --out 'a b.html'"),
        s(&["lander", "report", "--out", "a b.html"])
    );
}
