//! The layers of the code (DESIGN.md §1, `docs/src/architecture.md`), kept by a test that reads
//! `src/`.
//!
//! Every file of `src/` belongs to a module path (`src/live/track.rs` is `live::track`) and every
//! module path to a layer, by the longest entry of [`LAYERS`] that is a prefix of it. A file
//! refers to a module when its code or its doc comments name it by path (`crate::deck::budget`,
//! `super::track`, `use crate::{mission::Design, physics}`); text in string literals does not
//! count, and neither does code under `#[cfg(test)]` (tests may build their fixtures with any
//! layer). Two rules:
//!
//! 1. A file refers only to modules of its own layer or of a lower one.
//! 2. Sibling modules (the files or folders of one folder, and the top-level modules) do not
//!    refer to each other in a circle.

// Each test that reads `src/` uses a part of the shared reader.
#[allow(dead_code)]
mod source;

use source::{blank_literals, read_tree, strip_tests};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers from the top, each with the module paths it holds. This is the one place the
/// order is written in code; `docs/src/architecture.md` shows the same table (checked below).
const LAYERS: &[(&str, &[&str])] = &[
    ("faces", &["main", "cli", "tui", "report"]),
    (
        "assembly",
        &[
            "load",
            "signals",
            "live::source",
            "live::record",
            "live::nmea_udp",
        ],
    ),
    (
        "work",
        &[
            "optimize",
            "calibrate",
            "montecarlo",
            "sweep",
            "plan",
            "deck",
            "live",
            "live::estimate",
            "live::track",
            "live::session",
            "live::synth",
            "locate",
            "ranging",
        ],
    ),
    (
        "ship data",
        &["ctd", "live::sentence", "locate::survey", "ranging::pings"],
    ),
    ("physics", &["physics"]),
    (
        "data",
        &[
            "mission", "divelog", "fsutil", "input", "html", "messages", "format", "rebase", "geo",
        ],
    ),
];

/// Folders whose files still refer to each other in a circle, to be broken: every other folder
/// (and the top level) must have none, and each folder listed must still have one (so the list
/// only shrinks). None is left: a piece two siblings share lives in a leaf file below both
/// (`mission::tables`, `mission::limits`, `physics::column`, `physics::steady`, `tui::action`).
const CIRCLES_LEFT: &[&str] = &[];

/// A module path, `["live", "track"]`.
type ModPath = Vec<String>;

/// The layer index (0 = top) of a module path: the longest entry of [`LAYERS`] that is a prefix.
fn layer_of(path: &[String]) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (i, (_, modules)) in LAYERS.iter().enumerate() {
        for m in *modules {
            let segments: Vec<&str> = m.split("::").collect();
            let prefix = segments.len() <= path.len()
                && segments.iter().zip(path).all(|(a, b)| *a == b.as_str());
            if prefix && best.is_none_or(|(len, _)| segments.len() > len) {
                best = Some((segments.len(), i));
            }
        }
    }
    best.map(|(_, i)| i)
}

/// The module path of a file under `src/` (`live/track.rs` → `live::track`, `deck/mod.rs` →
/// `deck`); `None` for the crate root `lib.rs`.
fn module_of(relative: &str) -> Option<ModPath> {
    let no_ext = relative.strip_suffix(".rs")?;
    let mut segments: ModPath = no_ext.split('/').map(str::to_string).collect();
    if segments.last().is_some_and(|s| s == "mod") {
        segments.pop();
    }
    if segments == ["lib"] {
        return None;
    }
    Some(segments)
}

/// Expands a `use` tree (`crate::{a::b, c::{d, e}}`) into its full paths.
fn expand_use(tree: &str) -> Vec<String> {
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let mut parts = Vec::new();
    let (mut depth, mut last) = (0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[last..i]);
                last = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[last..]);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(expand_use)
        .map(|p| {
            if p == "self" {
                prefix.trim_end_matches("::").to_string()
            } else {
                format!("{prefix}{p}")
            }
        })
        .collect()
}

/// Resolves a written path (`crate::a::b`, `super::x`, `self::y`, `child::z`) from module
/// `here` to an absolute module path; `None` for paths outside the crate.
fn resolve(written: &str, here: &[String], children: &BTreeSet<String>) -> Option<ModPath> {
    let segments: Vec<&str> = written
        .split("::")
        .map(|s| s.split(" as ").next().unwrap_or(s))
        .filter(|s| !s.is_empty() && *s != "*")
        .collect();
    let first = *segments.first()?;
    let (mut base, rest): (ModPath, &[&str]) = match first {
        "crate" => (Vec::new(), &segments[1..]),
        "self" => (here.to_vec(), &segments[1..]),
        "super" => {
            let mut base = here.to_vec();
            let mut k = 0;
            while segments.get(k) == Some(&"super") {
                base.pop();
                k += 1;
            }
            (base, &segments[k..])
        }
        name if children.contains(name) => (here.to_vec(), &segments[..]),
        _ => return None,
    };
    base.extend(rest.iter().map(|s| s.to_string()));
    Some(base)
}

/// One reference from a file to a module.
#[derive(Debug, Clone)]
struct Reference {
    line: usize,
    written: String,
    target: ModPath,
}

/// The references of one file's text, module `here`; `children` are the child modules the
/// file declares (a `mod.rs` may name them without `self::`).
fn references(code: &str, here: &[String], children: &BTreeSet<String>) -> Vec<Reference> {
    let line_of = |offset: usize| code[..offset].matches('\n').count() + 1;
    let mut found = Vec::new();
    let mut push = |offset: usize, written: String| {
        if let Some(target) = resolve(&written, here, children) {
            found.push(Reference {
                line: line_of(offset),
                written,
                target,
            });
        }
    };
    // `use` declarations (a line starting `use` or `pub … use`), which may group paths.
    let mut offset = 0;
    for line in code.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let trimmed = line.trim_start();
        let rest = trimmed
            .strip_prefix("pub ")
            .or_else(|| {
                trimmed
                    .strip_prefix("pub(")
                    .and_then(|r| r.split_once(") ").map(|(_, r)| r))
            })
            .unwrap_or(trimmed);
        let Some(tree) = rest.strip_prefix("use ") else {
            continue;
        };
        let from = start + (line.len() - tree.len());
        if let Some(end) = code[from..].find(';') {
            for path in expand_use(&code[from..from + end]) {
                push(start, path);
            }
        }
    }
    let bytes = code.as_bytes();
    // Paths written inline: `crate::x::y`, `super::z`, `self::w`, a child `name::v`.
    let is_ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < bytes.len() {
        if !is_ident(bytes[i]) || (i > 0 && (is_ident(bytes[i - 1]) || bytes[i - 1] == b':')) {
            i += 1;
            continue;
        }
        let mut j = i;
        loop {
            while j < bytes.len() && is_ident(bytes[j]) {
                j += 1;
            }
            if bytes[j..].starts_with(b"::") && bytes.get(j + 2).is_some_and(|&c| is_ident(c)) {
                j += 2;
            } else {
                break;
            }
        }
        let written = &code[i..j];
        if written.contains("::") {
            let first = written.split("::").next().unwrap_or("");
            if matches!(first, "crate" | "super" | "self") || children.contains(first) {
                push(i, written.to_string());
            }
        }
        i = j.max(i + 1);
    }
    // A path in a `use` is found twice (as a tree and inline): keep one.
    let mut seen = BTreeSet::new();
    found.retain(|r| seen.insert((r.line, r.written.clone())));
    found
}

/// One source file: its path under `src/`, its module path and its references.
struct File {
    relative: String,
    module: ModPath,
    references: Vec<Reference>,
}

/// Reads and analyses `files` (path under `src/`, text).
fn analyse(files: &[(String, String)]) -> Vec<File> {
    let mut test_only: BTreeSet<String> = BTreeSet::new();
    let mut parsed = Vec::new();
    for (relative, text) in files {
        let (code, tests) = strip_tests(&blank_literals(text));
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
        parsed.push((relative.clone(), code));
    }
    let modules: BTreeSet<ModPath> = files.iter().filter_map(|(r, _)| module_of(r)).collect();
    parsed
        .into_iter()
        .filter(|(r, _)| !test_only.contains(r))
        .filter_map(|(relative, code)| {
            let module = module_of(&relative)?;
            let children: BTreeSet<String> = modules
                .iter()
                .filter(|m| m.len() == module.len() + 1 && m.starts_with(&module))
                .map(|m| m[module.len()].clone())
                .collect();
            // The binary's `crate::` is not the library's; it sits on top anyway.
            let references = if relative == "main.rs" {
                Vec::new()
            } else {
                references(&code, &module, &children)
            };
            Some(File {
                relative,
                module,
                references,
            })
        })
        .collect()
}

/// Rule 1: every reference to a module of a higher layer, as `file:line (layer) → path (layer)`;
/// also every file no layer holds.
fn layer_violations(files: &[File]) -> Vec<String> {
    let mut out = Vec::new();
    for f in files {
        let Some(own) = layer_of(&f.module) else {
            out.push(format!(
                "src/{}: no layer holds module {}",
                f.relative,
                f.module.join("::")
            ));
            continue;
        };
        for r in &f.references {
            if r.target.is_empty() {
                continue;
            }
            if let Some(to) = layer_of(&r.target)
                && to < own
            {
                out.push(format!(
                    "src/{}:{} ({}) refers to {} ({})",
                    f.relative, r.line, LAYERS[own].0, r.written, LAYERS[to].0
                ));
            }
        }
    }
    out.sort();
    out
}

/// Rule 2: every circle among sibling modules, as `parent: a → b → … → a` (`crate` for the
/// top-level modules).
fn sibling_cycles(files: &[File]) -> Vec<String> {
    let modules: BTreeSet<ModPath> = files.iter().map(|f| f.module.clone()).collect();
    let is_module = |parent: &[String], name: &str| {
        modules
            .iter()
            .any(|m| m.len() > parent.len() && m.starts_with(parent) && m[parent.len()] == name)
    };
    // parent → (child → children it refers to)
    let mut graphs: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in files {
        for r in &f.references {
            let common = f
                .module
                .iter()
                .zip(&r.target)
                .take_while(|(a, b)| a == b)
                .count();
            if common >= f.module.len() || common >= r.target.len() {
                continue; // to an ancestor or a descendant, not a sibling
            }
            let parent = &f.module[..common];
            let (a, b) = (&f.module[common], &r.target[common]);
            if is_module(parent, b) {
                graphs
                    .entry(parent.to_vec())
                    .or_default()
                    .entry(a.clone())
                    .or_default()
                    .insert(b.clone());
            }
        }
    }
    let mut out = Vec::new();
    for (parent, graph) in &graphs {
        let mut reported: BTreeSet<BTreeSet<String>> = BTreeSet::new();
        for start in graph.keys() {
            if let Some(cycle) = cycle_through(graph, start) {
                let members: BTreeSet<String> = cycle.iter().cloned().collect();
                if reported.insert(members) {
                    let name = if parent.is_empty() {
                        "crate".to_string()
                    } else {
                        parent.join("::")
                    };
                    out.push(format!("{name}: {}", cycle.join(" → ")));
                }
            }
        }
    }
    out
}

/// A shortest circle from `start` back to itself, if any (breadth first).
fn cycle_through(graph: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut previous: BTreeMap<String, String> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start.to_string()]);
    while let Some(node) = queue.pop_front() {
        for next in graph.get(&node).into_iter().flatten() {
            if next == start {
                let mut path = vec![start.to_string()];
                let mut at = node.clone();
                while at != start {
                    path.push(at.clone());
                    at = previous[&at].clone();
                }
                path.push(start.to_string());
                let n = path.len();
                path[1..n - 1].reverse();
                return Some(path);
            }
            if !previous.contains_key(next) && next != start {
                previous.insert(next.clone(), node.clone());
                queue.push_back(next.clone());
            }
        }
    }
    None
}

fn source() -> Vec<File> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    read_tree(&root, &root, &mut files);
    assert!(files.len() > 50, "read {} files from src/", files.len());
    analyse(&files)
}

#[test]
fn no_module_refers_to_a_higher_layer() {
    let files = source();
    let violations = layer_violations(&files);
    assert!(
        violations.is_empty(),
        "{} references go up a layer (order: {}):\n{}",
        violations.len(),
        LAYERS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(" > "),
        violations.join("\n")
    );
}

#[test]
fn no_sibling_modules_refer_to_each_other_in_a_circle() {
    let cycles = sibling_cycles(&source());
    let folder = |c: &String| {
        c.split_once(": ")
            .map_or(String::new(), |(f, _)| f.to_string())
    };
    let new: Vec<&String> = cycles
        .iter()
        .filter(|c| !CIRCLES_LEFT.contains(&folder(c).as_str()))
        .collect();
    assert!(
        new.is_empty(),
        "sibling modules in a circle:\n{}",
        new.iter()
            .map(|c| c.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    for f in CIRCLES_LEFT {
        assert!(
            cycles.iter().any(|c| folder(c) == *f),
            "{f} has no circle left: take it off CIRCLES_LEFT"
        );
    }
}

#[test]
fn the_architecture_chapter_shows_the_same_layers() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/src/architecture.md");
    let doc = std::fs::read_to_string(&path).expect("docs/src/architecture.md");
    let start = doc
        .find("<!-- layers -->")
        .expect("the chapter marks its layer table");
    let end = doc.find("<!-- /layers -->").expect("and its end");
    let rows: Vec<(String, Vec<String>)> = doc[start..end]
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|-") && !l.starts_with("| Layer"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let modules = cells
                .get(1)
                .unwrap_or(&"")
                .split('`')
                .skip(1)
                .step_by(2)
                .map(str::to_string)
                .collect();
            (cells[0].to_string(), modules)
        })
        .collect();
    let expected: Vec<(String, Vec<String>)> = LAYERS
        .iter()
        .map(|(n, ms)| (n.to_string(), ms.iter().map(|m| m.to_string()).collect()))
        .collect();
    assert_eq!(
        rows, expected,
        "the chapter's layer table and LAYERS differ"
    );
}

#[test]
fn every_top_level_module_has_a_layer() {
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs"))
        .expect("src/lib.rs");
    for line in lib.lines() {
        if let Some(name) = line
            .strip_prefix("pub mod ")
            .and_then(|l| l.strip_suffix(';'))
        {
            assert!(
                layer_of(&[name.to_string()]).is_some(),
                "no layer holds `{name}`"
            );
        }
    }
}

/// The analysis itself, on a made-up tree that breaks both rules.
#[test]
fn the_checks_catch_a_made_up_violation_and_circle() {
    let files: Vec<(String, String)> = [
        ("lib.rs", "pub mod mission;\npub mod deck;\n"),
        (
            "mission/mod.rs",
            "pub mod schema;\npub mod dive;\npub use schema::Mission;\n",
        ),
        (
            "mission/schema.rs",
            "use crate::{deck::budget::Component, mission::dive};\n\
             pub struct Mission { pub c: Vec<Component> }\n\
             fn f() -> &'static str { \"crate::report::x\" }\n",
        ),
        (
            "mission/dive.rs",
            "/// Filled by [`crate::ctd::water`].\npub struct W;\n\
             fn g() { let _ = super::schema::Mission::default; let _ = '\"'; }\n\
             #[cfg(test)]\nmod tests { use crate::report::render; }\n",
        ),
        ("deck/mod.rs", "pub mod budget;\n"),
        (
            "deck/budget.rs",
            "use crate::mission::Mission;\npub struct Component;\n",
        ),
    ]
    .iter()
    .map(|(p, t)| (p.to_string(), t.to_string()))
    .collect();
    let analysed = analyse(&files);
    let violations = layer_violations(&analysed);
    assert_eq!(violations.len(), 2, "{violations:#?}");
    assert!(
        violations[0]
            .starts_with("src/mission/dive.rs:1 (data) refers to crate::ctd::water (ship data)"),
        "{violations:#?}"
    );
    assert!(
        violations[1].starts_with(
            "src/mission/schema.rs:1 (data) refers to crate::deck::budget::Component (work)"
        ),
        "{violations:#?}"
    );
    let cycles = sibling_cycles(&analysed);
    assert_eq!(
        cycles,
        vec![
            "crate: deck → mission → deck".to_string(),
            "mission: dive → schema → dive".to_string()
        ]
    );
}
