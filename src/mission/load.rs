//! A mission's TOML text: the embedded default, reading the schema from a text with every
//! error tied to a line, column and key, and [`Source`], a text with where it came from.
//! Pure: reading the file and the files it names (a cast, dive logs) and expanding schema 2
//! is the loader's (`load`, in the assembly layer above).

use super::error::{FieldError, Location, MissionError};
use super::schema::{Mission, SCHEMA_BUDGET};
use super::validate;

/// The shipped default mission (the paper's lander at the 2021 sea-trial site), built into the
/// binary so `lander` works from any directory.
pub const EMBEDDED_DEFAULT: &str = include_str!("../../missions/western-pacific-2021.toml");

/// The name under which the embedded default is reported in messages.
pub const EMBEDDED_NAME: &str = "<embedded default>";

/// Converts a byte offset in `text` to a 1-based (line, column), counting columns in characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// Finds the byte span of the value at a dotted key (`drag.plate_factor[1]` style) in TOML text.
pub fn key_span(text: &str, key: &str) -> Option<std::ops::Range<usize>> {
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    let mut item: &toml_edit::Item = doc.as_item();
    let mut span = None;
    for segment in key.split('.') {
        let (name, index) = match segment.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (segment, None),
        };
        item = item.get(name)?;
        span = item.span().or(span);
        if let Some(i) = index {
            if let Some(tables) = item.as_array_of_tables() {
                // `[[component]]` entries: the rest of the key lies inside the i-th table.
                let table = tables.get(i)?;
                let rest = key.split_once(&format!("{segment}.")).map(|(_, r)| r);
                return match rest {
                    Some(rest) => key_span_in(table, rest).or(table.span()).or(span),
                    None => table.span().or(span),
                };
            }
            let value = item.as_array()?.get(i)?;
            span = value.span().or(span);
            return span;
        }
    }
    span
}

/// The dotted key (`site.depth_m`, `drag.plate_factor[1]`) whose value holds byte `offset` of
/// TOML `text`: the innermost one, so a type error can name its key.
pub fn key_at(text: &str, offset: usize) -> Option<String> {
    fn walk(item: &toml_edit::Item, path: &str, offset: usize, best: &mut Option<String>) {
        if let Some(span) = item.span()
            && span.contains(&offset)
            && !path.is_empty()
        {
            *best = Some(path.to_string());
        }
        let join = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match item {
            toml_edit::Item::Table(t) => {
                for (k, v) in t.iter() {
                    walk(v, &join(k), offset, best);
                }
            }
            toml_edit::Item::Value(toml_edit::Value::InlineTable(t)) => {
                for (k, v) in t.iter() {
                    walk(&toml_edit::Item::Value(v.clone()), &join(k), offset, best);
                }
            }
            toml_edit::Item::Value(toml_edit::Value::Array(a)) => {
                for (i, v) in a.iter().enumerate() {
                    if v.span().is_some_and(|s| s.contains(&offset)) {
                        *best = Some(format!("{path}[{i}]"));
                    }
                }
            }
            toml_edit::Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    for (k, v) in t.iter() {
                        walk(v, &format!("{path}[{i}].{k}"), offset, best);
                    }
                }
            }
            _ => {}
        }
    }
    let Ok(doc) = toml_edit::Document::parse(text.to_string()) else {
        return key_on_line(text, offset);
    };
    let mut best = None;
    walk(doc.as_item(), "", offset, &mut best);
    best.or_else(|| key_on_line(text, offset))
}

/// The `table.key` of a `key = value` line holding byte `offset`, read from the text alone
/// (for a file the TOML editor cannot parse, e.g. one holding an integer above i64::MAX).
fn key_on_line(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let before = text.get(..offset)?;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let (key, _) = text[start..end].split_once('=')?;
    let key = key.trim().trim_matches('"');
    if key.is_empty() || key.contains(char::is_whitespace) {
        return None;
    }
    let table = before[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && !l.starts_with("[["))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

/// The span of a dotted key inside one table of an array of tables.
fn key_span_in(table: &toml_edit::Table, key: &str) -> Option<std::ops::Range<usize>> {
    let mut item = table.get(key.split('.').next()?)?;
    let mut span = item.span();
    for segment in key.split('.').skip(1) {
        item = item.get(segment)?;
        span = item.span().or(span);
    }
    span
}

/// A parser message on one line: its lines trimmed and joined with `; `.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Refuses an empty text: a mission needs its tables.
pub fn refuse_empty(text: &str, file: &str) -> Result<(), MissionError> {
    if text.trim().is_empty() {
        return Err(MissionError::Parse {
            location: Location {
                file: file.to_string(),
                line_column: None,
            },
            message: "the file is empty; a mission needs at least `schema = 1` and the tables \
                      [lander], [drag], [subsidence], [environment], [site], [design], [limits], \
                      [search], [simulation] (see missions/western-pacific-2021.toml)"
                .to_string(),
        });
    }
    Ok(())
}

/// Reads the schema from `source`, the text as the schema sees it (a schema-2 text after its
/// budget was expanded). `text` is the user's own text and `original_offset` maps a byte offset
/// of `source` back into it, so an error names the user's line, column and key.
pub fn decode(
    source: &str,
    text: &str,
    file: &str,
    original_offset: &dyn Fn(usize) -> usize,
) -> Result<Mission, MissionError> {
    toml::from_str(source).map_err(|e| {
        let message = crate::input::echo_line(&one_line(e.message()));
        let offset = e.span().map(|s| original_offset(s.start));
        MissionError::Parse {
            location: Location {
                file: file.to_string(),
                line_column: offset.map(|o| line_column(text, o)),
            },
            // A type error names its key (the parser gives only the place).
            message: match offset.and_then(|o| key_at(text, o)) {
                Some(key) if !message.contains(&key) => format!("{key}: {message}"),
                _ => message,
            },
        }
    })
}

/// Parses and validates a mission that needs nothing beyond its own text: schema 1, water not
/// from a cast. `file` names it in errors. A schema-2 text (its budget is expanded by the deck)
/// and a `model = "cast"` mission (its cast is read and processed) go through the loader (`load`),
/// the layer above, which every command uses.
pub fn parse(text: &str, file: &str) -> Result<Mission, MissionError> {
    refuse_empty(text, file)?;
    /// The one key read before the schema: which schema the text declares.
    #[derive(serde::Deserialize)]
    struct Declared {
        schema: Option<i64>,
    }
    let declared = toml::from_str::<Declared>(text).ok().and_then(|d| d.schema);
    if declared == Some(i64::from(SCHEMA_BUDGET)) {
        return Err(MissionError::Parse {
            location: Location {
                file: file.to_string(),
                line_column: None,
            },
            message: "schema 2 (a buoyancy budget) is read with its budget expanded: \
                      use lander::load::parse"
                .to_string(),
        });
    }
    let mission = decode(text, text, file, &|o| o)?;
    validate::mission(&mission).map_err(|e| locate(e, text, file))?;
    Ok(mission)
}

/// Ties a field error to the place of its key in `text`.
pub fn locate(e: FieldError, text: &str, file: &str) -> MissionError {
    MissionError::Invalid {
        location: Location {
            file: file.to_string(),
            line_column: key_span(text, &e.key).map(|s| line_column(text, s.start)),
        },
        key: e.key,
        value: e.value,
        allowed: e.allowed,
    }
}

/// The embedded default mission.
pub fn embedded() -> Mission {
    // The embedded file is checked by a unit test; a failure here is a build defect, not input.
    parse(EMBEDDED_DEFAULT, EMBEDDED_NAME).expect("the embedded default mission is valid")
}

/// Where a mission came from: its text and the name used for it in messages and on save.
#[derive(Debug, Clone)]
pub struct Source {
    /// The file path, or `None` for the embedded default.
    pub path: Option<std::path::PathBuf>,
    /// The TOML text as read.
    pub text: String,
}

impl Source {
    /// The name used in messages.
    pub fn display_name(&self) -> String {
        match &self.path {
            Some(p) => p.display().to_string(),
            None => EMBEDDED_NAME.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_schema_2_text_is_left_to_the_loader() {
        let text = EMBEDDED_DEFAULT.replacen("schema = 1", "schema = 2", 1);
        let e = parse(&text, "deck.toml").expect_err("schema 2 needs the expansion");
        assert!(e.to_string().contains("lander::load::parse"), "{e}");
        let e = parse("schema = 1\nname = \"x\"\n", "m.toml").expect_err("no tables");
        assert!(e.to_string().contains("missing field"), "{e}");
    }

    #[test]
    fn embedded_default_is_valid_and_is_the_sea_trial() {
        let m = parse(EMBEDDED_DEFAULT, EMBEDDED_NAME).expect("valid");
        assert_eq!(m.site.depth_m, 5133.0);
        assert_eq!(m.design.spheres, 5);
        assert_eq!(m.site.dive_logs.len(), 1);
    }

    #[test]
    fn line_column_counts_from_one_in_characters() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 6), (2, 1));
        assert_eq!(
            line_column(text, text.find('=').map_or(0, |i| i + 8)),
            (2, 4)
        );
    }

    #[test]
    fn key_span_finds_nested_keys_and_array_items() {
        let span = key_span(EMBEDDED_DEFAULT, "drag.plate_factor[2]").expect("found");
        assert_eq!(&EMBEDDED_DEFAULT[span], "14.29");
        let span = key_span(EMBEDDED_DEFAULT, "design.spheres").expect("found");
        assert_eq!(&EMBEDDED_DEFAULT[span], "5");
        assert!(key_span(EMBEDDED_DEFAULT, "design.nothing").is_none());
    }
}
