//! Writing values back into a mission's TOML text while keeping the user's comments, layout and
//! every key this program does not touch (toml_edit). The caller writes the text atomically.

use toml_edit::{DocumentMut, Item, Value};

use super::schema::Design;

/// Why an edit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct SaveError {
    /// The file being edited.
    pub file: String,
    /// What went wrong.
    pub message: String,
}

/// An edit of one value at a dotted key.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// A float value, e.g. `design.ballast_kg`.
    Float(&'static str, f64),
    /// An integer value, e.g. `design.spheres`.
    Integer(&'static str, i64),
    /// A string value.
    Text(&'static str, String),
    /// An array of floats, e.g. `drag.plate_factor`.
    FloatArray(&'static str, Vec<f64>),
    /// A comment that records why a value changed: at a value's key, a trailing comment on the
    /// value's line (replacing any trailing comment there); at a table's key, the comment lines
    /// just above its header, one per line of the text (replacing only the table's own header
    /// comment). The key must exist (make the value edit first); no leading `#` in the text.
    Note(&'static str, String),
}

/// Puts `text` on one line as a TOML comment (newlines would end the comment early).
fn comment_line(text: &str) -> String {
    let one: String = text
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect();
    format!("# {}", one.trim())
}

fn note(doc: &mut DocumentMut, key: &str, text: &str, file: &str) -> Result<(), SaveError> {
    let missing = || SaveError {
        file: file.to_string(),
        message: format!("cannot annotate {key}: no such key"),
    };
    let mut item = doc.as_item_mut();
    for part in key.split('.') {
        item = item.get_mut(part).ok_or_else(missing)?;
    }
    match item {
        Item::Value(v) => {
            v.decor_mut().set_suffix(format!(" {}", comment_line(text)));
            Ok(())
        }
        Item::Table(t) => {
            let lines: Vec<String> = text.lines().map(comment_line).collect();
            t.decor_mut()
                .set_prefix(format!("\n{}\n", lines.join("\n")));
            Ok(())
        }
        _ => Err(missing()),
    }
}

fn put(doc: &mut DocumentMut, key: &str, new: Value, file: &str) -> Result<(), SaveError> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let leaf = parts.pop().unwrap_or(key);
    let mut table = doc.as_table_mut();
    for part in parts {
        let entry = table.entry(part).or_insert_with(toml_edit::table);
        table = entry.as_table_mut().ok_or_else(|| SaveError {
            file: file.to_string(),
            message: format!("`{part}` is not a table, cannot set {key}"),
        })?;
    }
    match table.get_mut(leaf) {
        Some(Item::Value(old)) => {
            // Keep the comment and spacing around the old value.
            let decor = old.decor().clone();
            *old = new;
            *old.decor_mut() = decor;
        }
        _ => {
            table.insert(leaf, Item::Value(new));
        }
    }
    Ok(())
}

/// Applies `edits` to TOML `text`, keeping its comments and layout; `file` names it in errors.
pub fn apply(text: &str, edits: &[Edit], file: &str) -> Result<String, SaveError> {
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| SaveError {
        file: file.to_string(),
        message: format!("cannot edit, the file no longer parses: {}", e.message()),
    })?;
    for edit in edits {
        match edit {
            Edit::Float(k, v) => put(&mut doc, k, Value::from(*v), file)?,
            Edit::Integer(k, v) => put(&mut doc, k, Value::from(*v), file)?,
            Edit::Text(k, v) => put(&mut doc, k, Value::from(v.as_str()), file)?,
            Edit::FloatArray(k, v) => {
                let array: toml_edit::Array = v.iter().copied().collect();
                put(&mut doc, k, Value::Array(array), file)?
            }
            Edit::Note(k, text) => note(&mut doc, k, text, file)?,
        }
    }
    Ok(doc.to_string())
}

/// The edits that store a design and a site depth.
pub fn design_edits(design: &Design, depth_m: f64) -> Vec<Edit> {
    vec![
        Edit::Float("site.depth_m", depth_m),
        Edit::Integer("design.spheres", i64::from(design.spheres)),
        Edit::Float("design.ballast_kg", design.ballast_kg),
        Edit::Float("design.plate_area_m2", design.plate_area_m2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load::{EMBEDDED_DEFAULT, parse};

    #[test]
    fn design_edit_keeps_comments_and_round_trips() {
        let design = Design {
            spheres: 4,
            ballast_kg: 510.25,
            plate_area_m2: 0.83,
        };
        let text =
            apply(EMBEDDED_DEFAULT, &design_edits(&design, 4000.0), "m.toml").expect("edits");
        assert!(text.contains("# The sea-trial configuration (Sec. 6; a row of Table 5)."));
        assert!(
            text.contains("# Added mass in heave, kg (Table 3, mean of the three CFD ramp runs).")
        );
        let m = parse(&text, "m.toml").expect("still a valid mission");
        assert_eq!(m.design, design);
        assert_eq!(m.site.depth_m, 4000.0);
        // Nothing else changed.
        let original = parse(EMBEDDED_DEFAULT, "orig").expect("default");
        assert_eq!(m.drag, original.drag);
        assert_eq!(text.lines().count(), EMBEDDED_DEFAULT.lines().count());
    }

    #[test]
    fn notes_and_arrays_keep_the_rest() {
        let edits = [
            Edit::Float("drag.scale", 0.5),
            Edit::Note("drag.scale", "calibrated\nfrom a log".into()),
            Edit::FloatArray("drag.plate_factor", vec![1.0, 2.0, 3.0]),
            Edit::Text("calibration.log", "x.csv".into()),
            Edit::Note("calibration", "Where the calibration came from.".into()),
        ];
        let text = apply(EMBEDDED_DEFAULT, &edits, "m.toml").expect("edits");
        assert!(
            text.contains("scale = 0.5 # calibrated from a log\n"),
            "{text}"
        );
        assert!(text.contains("plate_factor = [1.0, 2.0, 3.0]"), "{text}");
        assert!(
            text.contains("\n# Where the calibration came from.\n[calibration]\nlog = \"x.csv\"")
        );
        // The comments above the changed values stay.
        assert!(text.contains("# Overall scale on every drag term, dimensionless."));
        let e = apply(
            EMBEDDED_DEFAULT,
            &[Edit::Note("drag.nope", "x".into())],
            "m.toml",
        )
        .unwrap_err();
        assert!(e.message.contains("drag.nope"), "{e}");
    }

    #[test]
    fn broken_text_is_an_error_not_a_loss() {
        let e = apply(
            "design = [",
            &[Edit::Integer("design.spheres", 3)],
            "x.toml",
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("x.toml: cannot edit"), "{e}");
    }
}
