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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_loader_expands_schema_2_and_checks_what_the_deck_builds() {
        let m = parse(crate::deck::EMBEDDED_DECK, "deck.toml").expect("the shipped deck loads");
        assert_eq!(m.schema, crate::mission::schema::SCHEMA_BUDGET);
        assert!(!m.components.is_empty() && m.inventory.is_some());
        // The budget's numbers reach the schema: the same as schema 1 would write them.
        assert!(m.lander.frame_mass_kg > 0.0 && m.lander.sphere_buoyancy_kg > 0.0);
        // An inventory that cannot build any design in the search space is refused on loading
        // (the deck's enumeration), though each of its values is in range.
        let unbuildable = crate::deck::EMBEDDED_DECK
            .replacen("spheres_min = 4", "spheres_min = 7", 1)
            .replacen("spheres_max = 6", "spheres_max = 8", 1);
        assert_ne!(unbuildable, crate::deck::EMBEDDED_DECK);
        let m = crate::mission::parse(
            &schema2::expand(&unbuildable)
                .expect("schema 2")
                .expect("expands")
                .text,
            "deck.toml",
        );
        assert!(m.is_err(), "mission::parse leaves schema 2 to the loader");
        let e = parse(&unbuildable, "deck.toml").expect_err("7 spheres wanted, 6 on deck");
        assert!(e.to_string().contains("inventory"), "{e}");
        assert!(e.to_string().contains("search.spheres_min"), "{e}");
    }

    #[test]
    fn a_cast_mission_without_a_folder_names_its_cast() {
        let text = EMBEDDED_DEFAULT.replace(
            "[site]",
            "[water]\nmodel = \"cast\"\ncast = \"c.cnv\"\nlatitude_deg = 10.0\n\n[site]",
        );
        let e = parse(&text, "m.toml").expect_err("no folder to read the cast from");
        assert!(e.to_string().contains("water.cast"), "{e}");
        assert!(e.to_string().contains("c.cnv"), "{e}");
    }
}
