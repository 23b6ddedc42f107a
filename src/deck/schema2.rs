//! Mission schema 2: the buoyancy budget (`[[component]]`), the inventory (`[inventory]`) and
//! the ship (`[ship]`). Pure functions on the file's text.
//!
//! A schema-2 file lists the lander's parts instead of the schema-1 `[lander]` numbers; its
//! `[lander]` table keeps only `added_mass_kg` (a hydrodynamic figure, not a part). Loading
//! [`expand`]s the text: it checks the budget, reduces it to the schema-1 numbers
//! ([`super::budget::Equivalent`]) and inserts them into the text the schema is read from, so
//! the physics sees the same `Mission` either way. Every insertion is recorded, so a parse
//! error's byte offset maps back to the user's own text ([`Expanded::original_offset`]).

use serde::Deserialize;

use super::budget::{self, Component, Equivalent};
use crate::mission::FieldError;
pub use crate::mission::schema::SCHEMA_BUDGET;
pub use crate::mission::ship::{Ship, check as check_ship};
use crate::mission::validate::err;

/// The parts of a schema-2 file the expansion reads (everything else is left to the schema).
#[derive(Debug, Deserialize)]
struct Budgeted {
    #[serde(default)]
    component: Vec<Component>,
}

/// A schema-2 text with the budget's schema-1 numbers inserted.
#[derive(Debug, Clone, PartialEq)]
pub struct Expanded {
    /// The text to read the schema from.
    pub text: String,
    /// (byte offset in the original text, bytes inserted there), ascending.
    pub insertions: Vec<(usize, usize)>,
}

impl Expanded {
    /// The byte offset in the original text of byte `offset` of the expanded one (inside an
    /// insertion: the place it was inserted at).
    pub fn original_offset(&self, offset: usize) -> usize {
        let mut shift = 0;
        for &(at, len) in &self.insertions {
            let start = at + shift;
            if offset < start {
                break;
            }
            if offset < start + len {
                return at;
            }
            shift += len;
        }
        offset - shift
    }
}

/// Why a schema-2 text could not be expanded: a value with its key (tied to a line by the
/// caller), or a TOML problem at a byte offset of the original text.
#[derive(Debug, Clone, PartialEq)]
pub enum ExpandError {
    /// A value out of range or missing.
    Field(FieldError),
    /// The text does not fit the schema: message and byte offset in the original text.
    Parse(String, Option<usize>),
}

impl From<FieldError> for ExpandError {
    fn from(e: FieldError) -> Self {
        ExpandError::Field(e)
    }
}

const FROM_BUDGET_LANDER: [&str; 4] = [
    "frame_mass_kg",
    "frame_net_buoyancy_kg",
    "sphere_buoyancy_kg",
    "ballast_density_kg_m3",
];
const FROM_BUDGET_BUOYANCY: [&str; 3] = [
    "reference_density_kg_m3",
    "sphere_volume_m3",
    "frame_volume_m3",
];
const FROM_BUDGET_ASCENT: [&str; 2] = [
    "dropped_hardware_mass_kg",
    "dropped_hardware_weight_in_water_kg",
];

/// The byte offset just after the header line of table `name` (`[name]`), if it is one.
fn after_header(text: &str, doc: &toml_edit::Document<String>, name: &str) -> Option<usize> {
    let table = doc.get(name)?.as_table()?;
    let span = table.span()?;
    let rest = &text[span.start..];
    Some(span.start + rest.find('\n').map_or(rest.len(), |i| i + 1))
}

/// Expands a schema-2 text (module docs); `None` for any other schema (or a text that is not
/// TOML: the schema's own parse reports it).
pub fn expand(text: &str) -> Option<Result<Expanded, ExpandError>> {
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    if doc.get("schema")?.as_integer()? != i64::from(SCHEMA_BUDGET) {
        return None;
    }
    Some(expand_doc(text, &doc))
}

fn expand_doc(text: &str, doc: &toml_edit::Document<String>) -> Result<Expanded, ExpandError> {
    let parsed: Budgeted = toml::from_str(text)
        .map_err(|e| ExpandError::Parse(e.message().to_string(), e.span().map(|s| s.start)))?;
    for (table, keys) in [
        ("lander", &FROM_BUDGET_LANDER[..]),
        ("buoyancy", &FROM_BUDGET_BUOYANCY[..]),
        ("ascent", &FROM_BUDGET_ASCENT[..]),
    ] {
        for k in keys {
            if doc.get(table).and_then(|t| t.get(k)).is_some() {
                return Err(err(
                    &format!("{table}.{k}"),
                    "(given)",
                    "comes from the [[component]] list in schema 2: remove it (or use schema = 1)",
                )
                .into());
            }
        }
    }
    if parsed.component.is_empty() {
        return Err(err(
            "component",
            "(none)",
            "schema 2 describes the lander as [[component]] entries (frame, sphere, ballast); \
             none are listed",
        )
        .into());
    }
    let b = budget::check(&parsed.component)?;
    let number = |table: &str, key: &str| {
        doc.get(table)
            .and_then(|t| t.get(key))
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
    };
    let rho_env = number("environment", "water_density_kg_m3").unwrap_or(1000.0);
    let constant_water = doc
        .get("water")
        .and_then(|w| w.get("model"))
        .and_then(|m| m.as_str())
        .is_none_or(|m| m == "constant");
    let density_uncertain = number("uncertainty", "water_density_kg_m3").is_some_and(|v| v != 0.0);
    // In constant water without a density uncertainty every V·(ρ − ρ_ref) term is zero: the
    // volumes change nothing, and leaving them out keeps the paper's closed form bit for bit.
    let volumes = !constant_water || density_uncertain;
    // With the volumes in play, the buoyancies hold at the density the parts were weighed in
    // when they share one (no conversion, so a migrated file is exact); else at the
    // environment's.
    let first = b.parts[b.sphere].measured_in_density_kg_m3;
    let shared = b
        .parts
        .iter()
        .filter(|p| p.role != budget::Role::Ballast)
        .all(|p| p.measured_in_density_kg_m3 == first);
    let rho_ref = if volumes && shared { first } else { rho_env };
    let e = Equivalent::of(&b, rho_ref);

    let lander_at = after_header(text, doc, "lander").ok_or_else(|| {
        ExpandError::Field(err(
            "lander",
            "(missing)",
            "schema 2 needs a [lander] table with added_mass_kg (kg, the added mass in heave)",
        ))
    })?;
    let mut blocks: Vec<(usize, String)> = vec![(
        lander_at,
        format!(
            "frame_mass_kg = {:?}\nframe_net_buoyancy_kg = {:?}\nsphere_buoyancy_kg = {:?}\n\
             ballast_density_kg_m3 = {:?}\n",
            e.frame_mass_kg, e.frame_net_buoyancy_kg, e.sphere_buoyancy_kg, e.ballast_density_kg_m3
        ),
    )];
    let mut table_block = |name: &str, body: String| match after_header(text, doc, name) {
        Some(at) => blocks.push((at, body)),
        None if doc.get(name).is_some() => {}
        None => blocks.push((text.len(), format!("\n[{name}]\n{body}"))),
    };
    if volumes {
        table_block(
            "buoyancy",
            format!(
                "reference_density_kg_m3 = {rho_ref:?}\nsphere_volume_m3 = {:?}\nframe_volume_m3 = {:?}\n",
                e.sphere_volume_m3, e.frame_volume_m3
            ),
        );
    }
    if e.dropped_hardware_mass_kg > 0.0 {
        table_block(
            "ascent",
            format!(
                "dropped_hardware_mass_kg = {:?}\ndropped_hardware_weight_in_water_kg = {:?}\n",
                e.dropped_hardware_mass_kg, e.dropped_hardware_weight_in_water_kg
            ),
        );
    }
    blocks.sort_by_key(|(at, _)| *at);
    let mut out = String::with_capacity(text.len() + 512);
    let mut insertions = Vec::new();
    let mut last = 0;
    for (at, body) in blocks {
        out.push_str(&text[last..at]);
        // A file without a final newline: the appended table starts on its own line.
        let body = if at == text.len() && !text.ends_with('\n') {
            format!("\n{body}")
        } else {
            body
        };
        out.push_str(&body);
        insertions.push((at, body.len()));
        last = at;
    }
    out.push_str(&text[last..]);
    Ok(Expanded {
        text: out,
        insertions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_back_across_insertions() {
        let e = Expanded {
            text: String::new(),
            insertions: vec![(10, 5), (20, 3)],
        };
        assert_eq!(e.original_offset(3), 3);
        assert_eq!(e.original_offset(12), 10);
        assert_eq!(e.original_offset(15), 10);
        assert_eq!(e.original_offset(24), 19);
        assert_eq!(e.original_offset(30), 22);
    }
}
