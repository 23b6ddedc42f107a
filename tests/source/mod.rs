//! Reading `src/` as text for the tests that check the code's shape (`tests/layers.rs`, the
//! layers; `tests/house_size.rs`, the lengths of functions and files): string literals and,
//! on request, comments blanked with byte offsets kept; `#[cfg(test)]` items blanked; every
//! `.rs` file of a tree.

use std::path::Path;

/// The text with the contents of string and character literals blanked (comments kept), so a
/// path inside a message is not taken for a reference. Byte offsets are kept.
pub fn blank_literals(text: &str) -> String {
    blank(text, false)
}

/// The text with string and character literals and comments blanked, so braces inside them do
/// not count when items are matched. Byte offsets are kept.
pub fn blank_code(text: &str) -> String {
    blank(text, true)
}

/// Blanks the contents of literals and, with `comments`, of comments too.
fn blank(text: &str, comments: bool) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let clear = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                let start = i;
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                if comments {
                    clear(&mut out, start, i);
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let start = i;
                let mut depth = 0;
                while i < b.len() {
                    if b[i..].starts_with(b"/*") {
                        depth += 1;
                        i += 2;
                    } else if b[i..].starts_with(b"*/") {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
                if comments {
                    clear(&mut out, start, i.min(b.len()));
                }
            }
            b'r' if (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#'))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                let mut j = i + 1;
                let mut hashes = 0;
                while b.get(j) == Some(&b'#') {
                    hashes += 1;
                    j += 1;
                }
                if b.get(j) != Some(&b'"') {
                    i += 1;
                    continue;
                }
                let close: Vec<u8> = std::iter::once(b'"')
                    .chain(std::iter::repeat_n(b'#', hashes))
                    .collect();
                let start = j + 1;
                let end = b[start..]
                    .windows(close.len())
                    .position(|w| w == close.as_slice())
                    .map_or(b.len(), |p| start + p);
                clear(&mut out, start, end);
                i = (end + close.len()).min(b.len());
            }
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < b.len() && b[j] != b'"' {
                    j += if b[j] == b'\\' { 2 } else { 1 };
                }
                let end = j.min(b.len());
                clear(&mut out, start, end);
                i = end + 1;
            }
            b'\'' => {
                // A character literal ('a', '\n', '"'), not a lifetime ('a).
                let rest = &text[i + 1..];
                let mut chars = rest.char_indices();
                match chars.next() {
                    Some((_, '\\')) => {
                        let end = rest[1..].find('\'').map_or(b.len(), |p| i + 2 + p);
                        clear(&mut out, i + 1, end);
                        i = end + 1;
                    }
                    Some((_, c)) if rest[c.len_utf8()..].starts_with('\'') => {
                        let end = i + 1 + c.len_utf8();
                        clear(&mut out, i + 1, end);
                        i = end + 1;
                    }
                    _ => i += 1,
                }
            }
            _ => i += 1,
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The end (exclusive) of the item starting at `from`: its matching `}` or its `;`.
fn item_end(code: &[u8], from: usize) -> usize {
    let mut depth = 0usize;
    for (j, &c) in code.iter().enumerate().skip(from) {
        match c {
            b'{' => depth += 1,
            b'}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return j + 1;
                }
            }
            b';' if depth == 0 => return j + 1,
            _ => {}
        }
    }
    code.len()
}

/// The byte ranges of the `#[cfg(test)]` items of `code` (literals blanked), and the names of
/// child modules declared under `#[cfg(test)]` as files (`#[cfg(test)] mod tests;`).
fn test_items(code: &str) -> (Vec<(usize, usize)>, Vec<String>) {
    let mut ranges = Vec::new();
    let mut test_files = Vec::new();
    let mut from = 0;
    while let Some(p) = code[from..].find("#[cfg(test)]") {
        let start = from + p;
        let end = item_end(code.as_bytes(), start);
        let item = &code[start..end];
        if item.ends_with(';')
            && let Some(name) = item.split_whitespace().skip_while(|w| *w != "mod").nth(1)
        {
            test_files.push(name.trim_end_matches(';').to_string());
        }
        ranges.push((start, end));
        from = end;
    }
    (ranges, test_files)
}

/// `text` with the bytes of `ranges` blanked (line breaks kept).
fn blank_ranges(text: &str, ranges: &[(usize, usize)]) -> String {
    let mut out = text.as_bytes().to_vec();
    for &(start, end) in ranges {
        for c in &mut out[start..end] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// `code` with every `#[cfg(test)]` item blanked, and the names of child modules declared
/// under `#[cfg(test)]` as files (`#[cfg(test)] mod tests;`).
pub fn strip_tests(code: &str) -> (String, Vec<String>) {
    let (ranges, test_files) = test_items(code);
    (blank_ranges(code, &ranges), test_files)
}

/// The original `text` with the `#[cfg(test)]` items of `code` (the same text with literals
/// and comments blanked, offsets kept) blanked: what a reader sees of the non-test code.
pub fn text_without_tests(text: &str, code: &str) -> String {
    blank_ranges(text, &test_items(code).0)
}

/// Every `.rs` file under `dir`, as (path relative to `root`, text).
pub fn read_tree(root: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            read_tree(root, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let relative = path
                .strip_prefix(root)
                .expect("under src/")
                .to_string_lossy()
                .replace('\\', "/");
            let text = std::fs::read_to_string(&path).expect("a source file is UTF-8");
            out.push((relative, text));
        }
    }
}
