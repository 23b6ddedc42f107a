//! The loader: a [`Mission`] from its file and the files it names. It reads the file (bounded,
//! UTF-8), expands a schema-2 text's buoyancy budget into the schema's numbers
//! ([`crate::deck::schema2`]), reads and processes the CTD cast of a `model = "cast"` mission
//! ([`crate::ctd::water`]), validates the result ([`crate::mission::validate`] and the deck's
//! inventory check) and reads the mission's dive logs, paths relative to the mission file.
//!
//! This is the assembly layer: it stands above both the plain data of [`crate::mission`] and
//! the work layers that compute with it, so data flows one way. The faces (`cli`, `tui`) read
//! every mission through here.

use std::path::{Path, PathBuf};

use crate::deck::schema2::{self, ExpandError};
use crate::divelog::{self, DiveLog, LogError};
use crate::mission::dive::WaterModel;
use crate::mission::load::{EMBEDDED_DEFAULT, decode, line_column, locate, one_line, refuse_empty};
use crate::mission::{Location, Mission, MissionError, Source};

/// Parses and validates a mission from TOML `text`; `file` names it in errors. A mission
/// with `[water] model = "cast"` needs its cast file: use [`mission`] or [`parse_with`].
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
    refuse_empty(text, file)?;
    // Schema 2: the buoyancy budget becomes the `[lander]` numbers.
    let expanded = match schema2::expand(text) {
        Some(Ok(x)) => Some(x),
        Some(Err(ExpandError::Field(e))) => return Err(locate(e, text, file)),
        Some(Err(ExpandError::Parse(message, offset))) => {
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
    let mut mission = decode(source, text, file, &|o| {
        expanded.as_ref().map_or(o, |x| x.original_offset(o))
    })?;
    if mission.water.model == WaterModel::Cast {
        crate::ctd::water::fill(&mut mission, text, read_cast)
            .map_err(|e| locate(e, text, file))?;
    }
    crate::mission::validate::mission(&mission).map_err(|e| locate(e, text, file))?;
    crate::deck::validate(&mission).map_err(|e| locate(e, text, file))?;
    Ok(mission)
}

/// Reads a mission file's text, refusing folders and
/// files that are not UTF-8 text.
pub fn read(path: &Path) -> Result<Source, MissionError> {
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
pub fn cast_reader(base: Option<PathBuf>) -> impl Fn(&str) -> Result<Vec<u8>, String> {
    move |rel: &str| {
        let Some(base) = &base else {
            return Err(format!(
                "cannot read the cast {rel}: the embedded mission has no folder"
            ));
        };
        let path = base.join(rel);
        std::fs::read(&path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => {
                format!(
                    "{}: no such file (relative to the mission file)",
                    path.display()
                )
            }
            _ => format!("{}: cannot read: {e}", path.display()),
        })
    }
}

/// Loads a mission: the file at `path`, or the embedded default when `None`.
pub fn mission(path: Option<&Path>) -> Result<(Mission, Source), MissionError> {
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
        .and_then(Path::parent)
        .map(Path::to_path_buf);
    let read_cast = cast_reader(base);
    let mission = parse_with(&source.text, &source.display_name(), &read_cast)?;
    Ok((mission, source))
}

/// Reads the logs a mission names: paths relative to the mission file's folder, or, for the
/// embedded default, the logs built into the binary.
pub fn dive_logs(mission: &Mission, source: &Source) -> Result<Vec<DiveLog>, LogError> {
    mission
        .site
        .dive_logs
        .iter()
        .map(|rel| match &source.path {
            None => divelog::EMBEDDED_LOGS
                .iter()
                .find(|(p, _)| p == rel)
                .ok_or_else(|| LogError {
                    file: rel.clone(),
                    line: None,
                    message: "the embedded default names a log that is not built in".into(),
                })
                .and_then(|(p, text)| divelog::parse(text, p)),
            Some(mission_path) => {
                let path = mission_path.parent().unwrap_or(Path::new(".")).join(rel);
                let shown = path.display().to_string();
                let text = crate::fsutil::read_text(&path).map_err(|e| LogError {
                    file: shown.clone(),
                    line: None,
                    message: format!(
                        "cannot read the dive log named in {}: {}",
                        mission_path.display(),
                        e.strip_prefix(&format!("{shown}: ")).unwrap_or(&e)
                    ),
                })?;
                divelog::parse(&text, &shown)
            }
        })
        .collect()
}
