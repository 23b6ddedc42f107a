//! The size of the code, kept by a test that reads `src/` (the standards in
//! `docs/src/architecture.md`, Conventions): no function over [`FUNCTION_TARGET`] lines and no
//! file over [`FILE_TARGET`] non-test lines, and none over the hard limits
//! [`FUNCTION_LIMIT`] and [`FILE_LIMIT`] at all.
//!
//! A file's lines are those holding anything but white space (comments count), outside code
//! under `#[cfg(test)]`; files that only tests compile (`#[cfg(test)] mod tests;`) do not
//! count. A function's lines are every line from its `fn` to its closing brace; the doc comment
//! and attributes above it do not count. The lists below
//! name what is over today, in files whose owners bring them under; each entry must still be
//! over its limit, so the lists only shrink.

// Each test that reads `src/` uses a part of the shared reader.
#[allow(dead_code)]
mod source;

use source::{blank_code, read_tree, strip_tests, text_without_tests};
use std::collections::BTreeSet;
use std::path::Path;

/// The most lines a function should have.
const FUNCTION_TARGET: usize = 100;
/// The most lines a function may have at all.
const FUNCTION_LIMIT: usize = 150;
/// The most non-test lines a file should have.
const FILE_TARGET: usize = 600;
/// The most non-test lines a file may have at all.
const FILE_LIMIT: usize = 800;

/// Functions over [`FUNCTION_TARGET`] today (`path under src/::name`), to be split.
const LONG_FUNCTIONS: &[&str] = &[
    "calibrate/fit/judge.rs::judge",
    "calibrate/fit/mod.rs::calibrate_dives",
    "ctd/profile.rs::process",
    "deck/inventory.rs::space",
    "deck/schema2.rs::expand_doc",
    "optimize/front.rs::of",
    "optimize/nsga2/mod.rs::run",
    "optimize/nsga2/sort.rs::select_front",
    "optimize/pareto_file.rs::row",
    "optimize/pareto_file.rs::parse",
    "report/html.rs::html",
    "report/markdown.rs::markdown",
    "tui/app/update.rs::update",
    "tui/live/view.rs::side",
    "tui/live/view.rs::depth_chart",
    "tui/view/mod.rs::render_prompt",
];
/// Functions over [`FUNCTION_LIMIT`] today, to be split first.
const OVERLONG_FUNCTIONS: &[&str] = &[];
/// Files over [`FILE_TARGET`] non-test lines today, to be split.
const LONG_FILES: &[&str] = &[
    "live/estimate/mod.rs",
    "live/sentence/mod.rs",
    "live/source.rs",
    "tui/app/state.rs",
];
/// Files over [`FILE_LIMIT`] non-test lines today, to be split first.
const OVERLONG_FILES: &[&str] = &[];

/// One function: where it is and how many lines it holds.
#[derive(Debug)]
struct Function {
    /// `path under src/::name`.
    id: String,
    /// Its first line in the file.
    line: usize,
    /// Lines from `fn` to the closing brace.
    lines: usize,
}

/// Whether `c` may be part of an identifier.
fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// The lines of `text` that hold anything but white space.
fn counted_lines(text: &str) -> usize {
    text.lines().filter(|l| !l.trim().is_empty()).count()
}

/// The end (exclusive) of the body of the function whose name ends at `from`: the brace that
/// closes its first `{` outside parentheses and brackets; `None` for a declaration without a
/// body (`fn f();` in a trait).
fn body_end(code: &[u8], from: usize) -> Option<usize> {
    let mut nesting = 0usize;
    let mut j = from;
    while j < code.len() {
        match code[j] {
            b'(' | b'[' => nesting += 1,
            b')' | b']' => nesting = nesting.saturating_sub(1),
            b';' if nesting == 0 => return None,
            b'{' if nesting == 0 => break,
            _ => {}
        }
        j += 1;
    }
    let mut depth = 0usize;
    for (k, &c) in code.iter().enumerate().skip(j) {
        match c {
            b'{' => depth += 1,
            b'}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return Some(k + 1);
                }
            }
            _ => {}
        }
    }
    None
}

/// Every function with a body in `code` (literals, comments and test code blanked), named
/// `relative::name`.
fn functions(relative: &str, code: &str) -> Vec<Function> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(p) = code[i..].find("fn") {
        let at = i + p;
        i = at + 2;
        let starts_word = at == 0 || !is_ident(b[at - 1]);
        let spaced = b.get(at + 2).is_some_and(|c| c.is_ascii_whitespace());
        if !starts_word || !spaced {
            continue;
        }
        let name_start = at + 2 + code[at + 2..].len() - code[at + 2..].trim_start().len();
        let name_end = (name_start..b.len())
            .find(|&k| !is_ident(b[k]))
            .unwrap_or(b.len());
        if name_end == name_start {
            continue;
        }
        if let Some(end) = body_end(b, name_end) {
            out.push(Function {
                id: format!("{relative}::{}", &code[name_start..name_end]),
                line: code[..at].matches('\n').count() + 1,
                lines: code[at..end].matches('\n').count() + 1,
            });
        }
    }
    out
}

/// One file of `src/` that is not test-only.
struct Source {
    /// Path under `src/`.
    relative: String,
    /// The code with literals, comments and test items blanked.
    code: String,
    /// The text with the test items blanked.
    text: String,
}

/// The files of `src/` without the test-only ones.
fn non_test_sources() -> Vec<Source> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    read_tree(&root, &root, &mut files);
    assert!(files.len() > 50, "read {} files from src/", files.len());
    let mut test_only = BTreeSet::new();
    let mut stripped = Vec::new();
    for (relative, text) in files {
        let blanked = blank_code(&text);
        let (code, tests) = strip_tests(&blanked);
        let dir = match relative.rsplit_once('/') {
            Some((d, "mod.rs")) => format!("{d}/"),
            Some((d, f)) => format!("{d}/{}/", f.trim_end_matches(".rs")),
            None if relative == "lib.rs" || relative == "main.rs" => String::new(),
            None => format!("{}/", relative.trim_end_matches(".rs")),
        };
        for t in tests {
            test_only.insert(format!("{dir}{t}.rs"));
            test_only.insert(format!("{dir}{t}/mod.rs"));
        }
        stripped.push(Source {
            text: text_without_tests(&text, &blanked),
            relative,
            code,
        });
    }
    stripped.retain(|s| !test_only.contains(&s.relative));
    stripped
}

/// The entries over `limit` that `allowed` does not list, and the listed ones that are not over
/// it (to be taken off the list), each as `name (N lines)`.
fn judge(
    measured: &[(String, usize, String)],
    limit: usize,
    allowed: &[&str],
) -> (Vec<String>, Vec<String>) {
    let over: Vec<&(String, usize, String)> =
        measured.iter().filter(|(_, n, _)| *n > limit).collect();
    let unlisted = over
        .iter()
        .filter(|(id, _, _)| !allowed.contains(&id.as_str()))
        .map(|(id, n, at)| format!("{id} ({n} lines, {at})"))
        .collect();
    let stale = allowed
        .iter()
        .filter(|a| !over.iter().any(|(id, _, _)| id == *a))
        .map(|a| a.to_string())
        .collect();
    (unlisted, stale)
}

/// Fails with every entry over `limit` that `allowed` does not list, and every listed entry no
/// longer over it.
fn check(what: &str, measured: &[(String, usize, String)], limit: usize, allowed: &[&str]) {
    let (unlisted, stale) = judge(measured, limit, allowed);
    assert!(
        unlisted.is_empty(),
        "{} {what} over {limit} lines: split them\n{}",
        unlisted.len(),
        unlisted.join("\n")
    );
    assert!(
        stale.is_empty(),
        "no longer over {limit} lines, take them off the list: {}",
        stale.join(", ")
    );
}

/// Every function of `src/` as (id, lines, `src/PATH:LINE`).
fn measured_functions() -> Vec<(String, usize, String)> {
    non_test_sources()
        .iter()
        .flat_map(|s| {
            functions(&s.relative, &s.code).into_iter().map(move |f| {
                let at = format!("src/{}:{}", s.relative, f.line);
                (f.id, f.lines, at)
            })
        })
        .collect()
}

/// Every file of `src/` as (path under `src/`, non-test lines, `src/PATH`).
fn measured_files() -> Vec<(String, usize, String)> {
    non_test_sources()
        .into_iter()
        .map(|s| {
            let n = counted_lines(&s.text);
            let at = format!("src/{}", s.relative);
            (s.relative, n, at)
        })
        .collect()
}

#[test]
fn no_function_is_over_the_target_or_the_limit() {
    let measured = measured_functions();
    assert!(measured.len() > 500, "found {} functions", measured.len());
    check("functions", &measured, FUNCTION_LIMIT, OVERLONG_FUNCTIONS);
    check("functions", &measured, FUNCTION_TARGET, LONG_FUNCTIONS);
}

#[test]
fn no_file_is_over_the_target_or_the_limit() {
    let measured = measured_files();
    check("files", &measured, FILE_LIMIT, OVERLONG_FILES);
    check("files", &measured, FILE_TARGET, LONG_FILES);
}

/// The measure itself, on a made-up file: a test module, a trait declaration, braces in
/// strings and comments, a function-pointer type and a nested function.
#[test]
fn the_measure_counts_what_it_should() {
    let text = "/// Doc.\npub fn outer(x: [u8; 2]) -> u8 {\n    // a { in a comment\n\n    let s = \"}\";\n    fn inner() {}\n    x[0]\n}\n\
                trait T {\n    fn declared(&self);\n}\n\
                struct S {\n    f: fn(u8) -> u8,\n}\n\
                #[cfg(test)]\nmod tests {\n    fn long_test() {\n        let _ = 1;\n    }\n}\n";
    let (code, _) = strip_tests(&blank_code(text));
    let found = functions("x.rs", &code);
    let summary: Vec<(String, usize, usize)> = found
        .iter()
        .map(|f| (f.id.clone(), f.line, f.lines))
        .collect();
    assert_eq!(
        summary,
        vec![
            ("x.rs::outer".to_string(), 2, 7),
            ("x.rs::inner".to_string(), 6, 1),
        ]
    );
    assert_eq!(
        counted_lines(&text_without_tests(text, &blank_code(text))),
        13
    );
    let measured = vec![
        ("a".to_string(), 120, String::new()),
        ("b".to_string(), 90, String::new()),
    ];
    let (unlisted, stale) = judge(&measured, 100, &["b"]);
    assert_eq!(unlisted, vec!["a (120 lines, )".to_string()]);
    assert_eq!(stale, vec!["b".to_string()]);
}
