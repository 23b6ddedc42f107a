//! Text input shared by every parser: what an echoed piece of input looks like in a message,
//! and the checks that tell a user what a CSV file is when it is not what we read. Pure.

/// Longest piece of input echoed in a message, in characters.
pub const ECHO_CHARS: usize = 40;

/// Longest message line built from input, in characters.
pub const LINE_CHARS: usize = 300;

/// Escapes control characters (`\t`, `\r`, `\u{1b}` …) so a message stays one clean line.
fn escaped(c: char, out: &mut String) {
    match c {
        '\t' => out.push_str("\\t"),
        '\r' => out.push_str("\\r"),
        '\n' => out.push_str("\\n"),
        c if c.is_control() || c == '\u{feff}' => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
        c => out.push(c),
    }
}

/// `text` for a message: control characters escaped, at most `max` characters, with `…` and
/// the full length when shortened.
fn shorten(text: &str, max: usize) -> String {
    let total = text.chars().count();
    let mut out = String::new();
    for c in text.chars().take(max) {
        escaped(c, &mut out);
    }
    if total > max {
        out.push_str(&format!("… ({total} characters)"));
    }
    out
}

/// A cell or value of the input as echoed in an error: escaped, at most [`ECHO_CHARS`].
pub fn echo(text: &str) -> String {
    shorten(text, ECHO_CHARS)
}

/// A message line that may quote input (a parser's own message): escaped, at most
/// [`LINE_CHARS`].
pub fn echo_line(text: &str) -> String {
    shorten(text, LINE_CHARS)
}

/// Strips a UTF-8 byte-order mark (some spreadsheets write one).
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Checks that `text` is comma-separated CSV with LF or CRLF line ends, and strips a byte-order
/// mark. `what` names the file's kind in messages (`dive log`, `drag table`). An error says what
/// the file looks like instead: CR-only line ends (classic Mac), or semicolons or tabs
/// between the fields of its first line.
pub fn csv_text<'a>(text: &'a str, what: &str) -> Result<&'a str, String> {
    let text = strip_bom(text);
    if text.contains('\r') && !text.contains('\n') {
        return Err(format!(
            "the {what}'s lines end in CR alone (classic Mac line ends); save it with LF or CRLF \
             line ends"
        ));
    }
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'));
    if let Some(line) = first
        && !line.contains(',')
    {
        for (sep, name) in [(';', "semicolon"), ('\t', "tab")] {
            if line.contains(sep) {
                return Err(format!(
                    "the {what} is {name}-separated (its header is `{}`); lander reads \
                     comma-separated CSV: export it with commas",
                    echo(line)
                ));
            }
        }
    }
    Ok(text)
}

/// One record of a CSV file: the 1-based line it starts on and its fields, trimmed.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// 1-based line number in the file.
    pub line: usize,
    /// The fields, trimmed (a quoted field may hold commas).
    pub fields: Vec<String>,
}

/// Reads comma-separated `text` into rows, the one CSV reader of every table the program reads
/// (dive logs, fit tables): [`csv_text`]'s checks first, then the `csv` crate, so a quoted
/// field (`"a, b"`) is one field. Blank lines and `#` comment lines are skipped; fields are
/// trimmed; rows may differ in length (the caller says what it expects). The number of rows is
/// bounded by the text, which the bounded reader limits. An error is the line (where known)
/// and what is wrong.
pub fn csv_rows(text: &str, what: &str) -> Result<Vec<Row>, (Option<usize>, String)> {
    let text = csv_text(text, what).map_err(|m| (None, m))?;
    csv_rows_delimited(text, what, b',')
}

/// [`csv_rows`] with another field delimiter (seaplan's station lists use `;`) and without the
/// comma checks of [`csv_text`]; a byte-order mark is stripped.
pub fn csv_rows_delimited(
    text: &str,
    what: &str,
    delimiter: u8,
) -> Result<Vec<Row>, (Option<usize>, String)> {
    let text = strip_bom(text);
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    // The crate's own record positions count from where the previous record ended (before
    // skipped comment and blank lines), so the lines are counted here, from byte offsets.
    let bytes = text.as_bytes();
    let (mut at, mut line) = (0usize, 1usize);
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        while at < bytes.len() {
            let rest = &bytes[at..];
            let len = rest
                .iter()
                .position(|&b| b == b'\n')
                .map_or(rest.len(), |i| i + 1);
            let l = rest[..len].trim_ascii_end();
            if !(l.is_empty() || l[0] == b'#') {
                break;
            }
            at += len;
            line += 1;
        }
        let start = line;
        let more = reader.read_record(&mut record).map_err(|e| {
            let why = match e.kind() {
                csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
                _ => format!("cannot read the {what}: {}", echo_line(&e.to_string())),
            };
            (Some(start), why)
        })?;
        if !more {
            break;
        }
        let end = (reader.position().byte() as usize).clamp(at, bytes.len());
        line += bytes[at..end].iter().filter(|&&b| b == b'\n').count();
        at = end;
        let blank = record.iter().all(str::is_empty);
        // A comment line indented by blanks (`  # note`) is a comment too.
        let comment = record.get(0).is_some_and(|f| f.starts_with('#'));
        if blank || comment {
            continue;
        }
        rows.push(Row {
            line: start,
            fields: record.iter().map(str::to_string).collect(),
        });
    }
    Ok(rows)
}

/// The comment lines of `text` before its first row of data (the header), each with its 1-based
/// line and its text after `#`, trimmed: where files put what they say about themselves
/// (`# dive: spheres = 5`).
pub fn leading_comments(text: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    for (i, l) in strip_bom(text).lines().enumerate() {
        let l = l.trim();
        if l.is_empty() {
            continue;
        }
        let Some(comment) = l.strip_prefix('#') else {
            break;
        };
        out.push((i + 1, comment.trim()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_keep_lines_and_quoted_commas() {
        let text =
            "# a comment\n\ntime_s , depth_m\n  # indented comment\n\"1\",\"2\"\n\"a, b\",3\n";
        let rows = csv_rows(text, "log").expect("reads");
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0].line, 3);
        assert_eq!(rows[0].fields, ["time_s", "depth_m"]);
        assert_eq!(rows[1].line, 5);
        assert_eq!(rows[1].fields, ["1", "2"]);
        assert_eq!(rows[2].fields, ["a, b", "3"]);
        assert_eq!(rows[2].line, 6);
        let rows = csv_rows("h,d\n# c\n\n1,2\n\"x\ny\",3\n4,5", "log").expect("reads");
        let lines: Vec<usize> = rows.iter().map(|r| r.line).collect();
        assert_eq!(lines, [1, 4, 5, 7]);
        assert_eq!(
            leading_comments("# x\n #  dive: a = 1\nh\n# late\n"),
            [(1, "x"), (2, "dive: a = 1")]
        );
    }

    #[test]
    fn echo_shortens_and_escapes() {
        assert_eq!(echo("0.96"), "0.96");
        assert_eq!(echo("a\tb\u{1b}[31m"), "a\\tb\\u{1b}[31m");
        let long = "x".repeat(1_000_000);
        let e = echo(&long);
        assert!(e.len() < 80, "{e}");
        assert!(e.ends_with("(1000000 characters)"), "{e}");
    }

    #[test]
    fn csv_shapes_are_named() {
        assert_eq!(csv_text("\u{feff}a,b\n1,2\n", "log"), Ok("a,b\n1,2\n"));
        let e = csv_text("time_s;depth_m\n0;0\n", "dive log").unwrap_err();
        assert!(e.contains("semicolon-separated"), "{e}");
        let e = csv_text("# c\ntime_s\tdepth_m\n0\t0\n", "dive log").unwrap_err();
        assert!(e.contains("tab-separated"), "{e}");
        let e = csv_text("time_s,depth_m\r0,0\r10,5\r", "dive log").unwrap_err();
        assert!(e.contains("CR alone"), "{e}");
        assert!(csv_text("time_s,depth_m\r\n0,0\r\n", "dive log").is_ok());
    }
}
