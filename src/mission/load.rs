//! Parsing a mission from TOML text, with every error tied to a line and column.

use super::error::{FieldError, Location, MissionError};
use super::schema::Mission;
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

fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Parses and validates a mission from TOML `text`; `file` names it in errors. A mission
/// with `[water] model = "cast"` needs its cast file: use [`load`] or [`parse_with`].
pub fn parse(text: &str, file: &str) -> Result<Mission, MissionError> {
    parse_with(text, file, &|path: &str| {
        Err(format!(
            "cannot read the cast {path}: the mission was not loaded from a file"
        ))
    })
}

/// Like [`parse`]; `read_cast` gives the bytes of the CTD cast a `model = "cast"` mission
/// names (the path as written in the mission), so parsing itself stays pure.
pub fn parse_with(
    text: &str,
    file: &str,
    read_cast: &dyn Fn(&str) -> Result<Vec<u8>, String>,
) -> Result<Mission, MissionError> {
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
    // Schema 2: the buoyancy budget becomes the `[lander]` numbers (crate::deck::schema2).
    let expanded = match crate::deck::schema2::expand(text) {
        Some(Ok(x)) => Some(x),
        Some(Err(crate::deck::schema2::ExpandError::Field(e))) => {
            return Err(locate(e, text, file));
        }
        Some(Err(crate::deck::schema2::ExpandError::Parse(message, offset))) => {
            return Err(MissionError::Parse {
                location: Location {
                    file: file.to_string(),
                    line_column: offset.map(|o| line_column(text, o)),
                },
                message: one_line(&message),
            });
        }
        None => None,
    };
    let source = expanded.as_ref().map_or(text, |x| x.text.as_str());
    let mission: Mission = toml::from_str(source).map_err(|e| {
        let message = crate::input::echo_line(&one_line(e.message()));
        let offset = e.span().map(|s| {
            expanded
                .as_ref()
                .map_or(s.start, |x| x.original_offset(s.start))
        });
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
    })?;
    let mut mission = mission;
    if mission.water.model == super::dive::WaterModel::Cast {
        crate::ctd::water::fill(&mut mission, text, read_cast)
            .map_err(|e| locate(e, text, file))?;
    }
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

/// Reads a mission file's text (I/O is kept here, outside the pure core), refusing folders and
/// files that are not UTF-8 text.
pub fn read(path: &std::path::Path) -> Result<Source, MissionError> {
    let file = path.display().to_string();
    let read_err = |reason: String| MissionError::Read {
        file: file.clone(),
        reason,
    };
    if path.is_dir() {
        return Err(read_err(
            "is a folder, not a mission file (give a .toml file)".to_string(),
        ));
    }
    let bytes = crate::fsutil::read_limited(path).map_err(read_err)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        MissionError::Parse {
            location: Location {
                file: file.clone(),
                line_column: None,
            },
            message: format!(
                "not UTF-8 text (invalid byte at offset {offset}); a mission file is TOML text"
            ),
        }
    })?;
    Ok(Source {
        path: Some(path.to_path_buf()),
        text,
    })
}

/// Reads the CTD cast a `model = "cast"` mission names, relative to `base` (the mission file's
/// folder; `None` for the embedded default, which has none): the I/O half of [`parse_with`].
pub fn cast_reader(base: Option<std::path::PathBuf>) -> impl Fn(&str) -> Result<Vec<u8>, String> {
    move |rel: &str| {
        let Some(base) = &base else {
            return Err(format!(
                "cannot read the cast {rel}: the embedded mission has no folder"
            ));
        };
        let path = base.join(rel);
        crate::fsutil::read_limited(&path).map_err(|e| match e.as_str() {
            "no such file" => {
                format!(
                    "{}: no such file (relative to the mission file)",
                    path.display()
                )
            }
            _ => format!("{}: {e}", path.display()),
        })
    }
}

/// Loads a mission: the file at `path`, or the embedded default when `None`.
pub fn load(path: Option<&std::path::Path>) -> Result<(Mission, Source), MissionError> {
    let source = match path {
        Some(p) => read(p)?,
        None => Source {
            path: None,
            text: EMBEDDED_DEFAULT.to_string(),
        },
    };
    let base = source
        .path
        .as_deref()
        .and_then(std::path::Path::parent)
        .map(std::path::Path::to_path_buf);
    let read_cast = cast_reader(base);
    let mission = parse_with(&source.text, &source.display_name(), &read_cast)?;
    Ok((mission, source))
}

#[cfg(test)]
mod tests {
    use super::*;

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
