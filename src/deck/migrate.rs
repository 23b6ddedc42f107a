//! `lander migrate`: rewrites a schema-1 mission as schema 2 (a buoyancy budget) keeping the
//! user's comments and layout (toml_edit). Pure: text in, text out; the CLI writes it.
//!
//! The schema-1 `[lander]` numbers become `[[component]]` entries whose comments move with
//! them: the frame (weight in air `frame_mass_kg`, in water `−frame_net_buoyancy_kg`), the
//! sphere (`−sphere_buoyancy_kg`) and the ballast (`ballast_density_kg_m3`). The density the
//! buoyancies hold at (`[buoyancy] reference_density_kg_m3`, default the environment's) becomes
//! each part's measured density, and the `[buoyancy]` volumes their displaced volumes, so the
//! migrated file predicts exactly what the original did. Hardware listed in `[ascent]` as
//! dropped becomes a fixed part with `dropped = true`, taken out of the frame.
//!
//! Schema 1 has no depth ratings and no weight in air for a sphere: the migrated file carries
//! placeholders for them (the site depth; the sphere's net buoyancy), each marked by a comment
//! that says so, to be replaced from the data sheets.

use toml_edit::{ArrayOfTables, DocumentMut, Item, Key, Table, value};

/// Why a file could not be migrated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct MigrateError {
    /// The file.
    pub file: String,
    /// What is wrong.
    pub message: String,
}

fn take(table: Option<&mut Table>, key: &str) -> Option<(f64, String)> {
    let (k, item) = table?.remove_entry(key)?;
    let v = item
        .as_float()
        .or_else(|| item.as_integer().map(|i| i as f64))?;
    let comment = k
        .leaf_decor()
        .prefix()
        .and_then(|p| p.as_str())
        .unwrap_or("")
        .to_string();
    Some((v, comment))
}

fn put(t: &mut Table, key: &str, item: Item, comment: &str) {
    let mut k = Key::new(key);
    if !comment.is_empty() {
        k.leaf_decor_mut().set_prefix(comment.to_string());
    }
    t.insert_formatted(&k, item);
}

fn number(doc: &DocumentMut, table: &str, key: &str) -> Option<f64> {
    let item = doc.get(table)?.get(key)?;
    item.as_float()
        .or_else(|| item.as_integer().map(|i| i as f64))
}

/// A number taken out of schema 1 with the comment written above its key.
type Taken = (f64, String);

/// The schema-1 numbers the budget is built from.
struct Schema1 {
    /// `site.depth_m`, m (0 if absent): the placeholder depth rating.
    site_depth_m: f64,
    /// `lander.frame_mass_kg`, kg.
    frame_mass: Taken,
    /// `lander.frame_net_buoyancy_kg`, kg.
    frame_b: Taken,
    /// `lander.sphere_buoyancy_kg`, kg.
    sphere_b: Taken,
    /// `lander.ballast_density_kg_m3`, kg/m^3.
    rho_b: Taken,
    /// `buoyancy.reference_density_kg_m3`, kg/m^3.
    rho_ref: Option<Taken>,
    /// `buoyancy.sphere_volume_m3`, m^3.
    v_sphere: Option<Taken>,
    /// `buoyancy.frame_volume_m3`, m^3.
    v_frame: Option<Taken>,
    /// `ascent.dropped_hardware_mass_kg`, kg.
    hw_mass: Option<Taken>,
    /// `ascent.dropped_hardware_weight_in_water_kg`, kg.
    hw_water: Option<Taken>,
    /// The density the buoyancies hold at, kg/m^3 (the reference density, else the environment's).
    rho: f64,
    /// The comment on every part's depth rating placeholder.
    placeholder: String,
}

/// Migrates the schema-1 mission `text` (already known to load) to schema 2; `file` names it.
pub fn migrate(text: &str, file: &str) -> Result<String, MigrateError> {
    let fail = |message: String| MigrateError {
        file: file.to_string(),
        message,
    };
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| fail(format!("not TOML: {}", e.message())))?;
    set_schema_2(&mut doc).map_err(fail)?;
    let s = take_schema_1(&mut doc).map_err(fail)?;
    let mut parts = ArrayOfTables::new();
    parts.push(frame_part(&s));
    if s.hw_mass.as_ref().map_or(0.0, |h| h.0) > 0.0 {
        parts.push(hardware_part(&s));
    }
    parts.push(sphere_part(&s));
    parts.push(ballast_part(&s));
    doc.insert("component", Item::ArrayOfTables(parts));
    Ok(doc.to_string())
}

/// Checks the file says `schema = 1` and rewrites it as 2, keeping its decoration.
fn set_schema_2(doc: &mut DocumentMut) -> Result<(), String> {
    match doc.get("schema").and_then(Item::as_integer) {
        Some(1) => {}
        Some(2) => return Err("is already schema 2".into()),
        other => {
            return Err(format!(
                "schema = {}: only schema-1 files can be migrated",
                other.map_or("(missing)".to_string(), |v| v.to_string())
            ));
        }
    }
    if let Some(v) = doc.get_mut("schema").and_then(Item::as_value_mut) {
        let decor = v.decor().clone();
        *v = 2.into();
        *v.decor_mut() = decor;
    }
    Ok(())
}

/// Takes `keys` out of `table` in `doc`, removing the table if that leaves it empty.
fn take_all<const N: usize>(
    doc: &mut DocumentMut,
    table: &str,
    keys: [&str; N],
) -> [Option<Taken>; N] {
    let taken = match doc.get_mut(table).and_then(Item::as_table_mut) {
        Some(t) => keys.map(|k| take(Some(t), k)),
        None => [(); N].map(|_| None),
    };
    if doc
        .get(table)
        .and_then(Item::as_table)
        .is_some_and(Table::is_empty)
    {
        doc.remove(table);
    }
    taken
}

/// Takes the schema-1 numbers out of `doc` (`[lander]` ones are required).
fn take_schema_1(doc: &mut DocumentMut) -> Result<Schema1, String> {
    let env_rho = number(doc, "environment", "water_density_kg_m3").unwrap_or(1000.0);
    let site_depth_m = number(doc, "site", "depth_m").unwrap_or(0.0);
    let lander = doc.get_mut("lander").and_then(Item::as_table_mut);
    let mut lander = lander.ok_or("has no [lander] table")?.clone();
    let mut need = |k: &str| {
        take(Some(&mut lander), k).ok_or_else(|| format!("lander.{k} is missing or not a number"))
    };
    let frame_mass = need("frame_mass_kg")?;
    let frame_b = need("frame_net_buoyancy_kg")?;
    let sphere_b = need("sphere_buoyancy_kg")?;
    let rho_b = need("ballast_density_kg_m3")?;
    doc["lander"] = Item::Table(lander);
    let [rho_ref, v_sphere, v_frame] = take_all(
        doc,
        "buoyancy",
        [
            "reference_density_kg_m3",
            "sphere_volume_m3",
            "frame_volume_m3",
        ],
    );
    let [hw_mass, hw_water] = take_all(
        doc,
        "ascent",
        [
            "dropped_hardware_mass_kg",
            "dropped_hardware_weight_in_water_kg",
        ],
    );
    let rho = rho_ref.as_ref().map_or(env_rho, |r| r.0);
    let placeholder = format!(
        "# PLACEHOLDER written by `lander migrate` (schema 1 has no depth ratings): the site \
         depth, {site_depth_m} m. Replace it with the part's rated depth, m.\n"
    );
    Ok(Schema1 {
        site_depth_m,
        frame_mass,
        frame_b,
        sphere_b,
        rho_b,
        rho_ref,
        v_sphere,
        v_frame,
        hw_mass,
        hw_water,
        rho,
        placeholder,
    })
}

/// The dropped hardware's weight in air and in water, kg (0 when schema 1 lists none).
fn hardware_kg(s: &Schema1) -> (f64, f64) {
    (
        s.hw_mass.as_ref().map_or(0.0, |h| h.0),
        s.hw_water.as_ref().map_or(0.0, |h| h.0),
    )
}

/// The frame part: schema 1's frame less the dropped hardware, with the budget's heading.
fn frame_part(s: &Schema1) -> Table {
    let (hw_mass_kg, hw_water_kg) = hardware_kg(s);
    let rho_comment = match &s.rho_ref {
        Some((_, c)) if !c.is_empty() => c.clone(),
        _ => "# Density the weight in water holds at, kg/m^3 (schema 1's reference density).\n"
            .to_string(),
    };
    let mut frame = Table::new();
    frame.decor_mut().set_prefix(
        "\n# The buoyancy budget (schema 2), migrated from the schema-1 [lander] numbers.\n",
    );
    put(&mut frame, "name", value("frame"), "");
    put(&mut frame, "role", value("fixed"), "");
    put(
        &mut frame,
        "weight_in_air_kg",
        value(s.frame_mass.0 - hw_mass_kg),
        &s.frame_mass.1,
    );
    put(
        &mut frame,
        "weight_in_water_kg",
        value(-s.frame_b.0 - hw_water_kg),
        &s.frame_b.1,
    );
    put(
        &mut frame,
        "measured_in_density_kg_m3",
        value(s.rho),
        &rho_comment,
    );
    if let Some((v, c)) = &s.v_frame {
        put(&mut frame, "displaced_volume_m3", value(*v), c);
    } else {
        put(
            &mut frame,
            "displaced_volume_m3",
            value(0.0),
            "# Schema 1 had no frame volume (constant buoyancy): 0 keeps its predictions.\n",
        );
    }
    put(
        &mut frame,
        "depth_rating_m",
        value(s.site_depth_m),
        &s.placeholder,
    );
    frame
}

/// The hardware dropped at release, as a fixed part with `dropped = true`.
fn hardware_part(s: &Schema1) -> Table {
    let (hw_mass_kg, hw_water_kg) = hardware_kg(s);
    let mut hw = Table::new();
    put(&mut hw, "name", value("hardware dropped at release"), "");
    put(&mut hw, "role", value("fixed"), "");
    put(
        &mut hw,
        "weight_in_air_kg",
        value(hw_mass_kg),
        s.hw_mass.as_ref().map_or("", |h| h.1.as_str()),
    );
    put(
        &mut hw,
        "weight_in_water_kg",
        value(hw_water_kg),
        s.hw_water.as_ref().map_or("", |h| h.1.as_str()),
    );
    put(&mut hw, "measured_in_density_kg_m3", value(s.rho), "");
    put(
        &mut hw,
        "displaced_volume_m3",
        value((hw_mass_kg - hw_water_kg) / s.rho),
        "",
    );
    put(
        &mut hw,
        "depth_rating_m",
        value(s.site_depth_m),
        &s.placeholder,
    );
    put(&mut hw, "dropped", value(true), "");
    hw
}

/// The flotation sphere, its weight in air a marked placeholder.
fn sphere_part(s: &Schema1) -> Table {
    let mut sphere = Table::new();
    put(&mut sphere, "name", value("flotation sphere"), "");
    put(&mut sphere, "role", value("sphere"), "");
    put(
        &mut sphere,
        "weight_in_air_kg",
        value(s.sphere_b.0.max(0.001)),
        "# PLACEHOLDER written by `lander migrate` (schema 1 has no weight in air of a sphere):\n\
         # replace it with the data sheet's, kg. It counts only in the weight in air (crane check).\n",
    );
    put(
        &mut sphere,
        "weight_in_water_kg",
        value(-s.sphere_b.0),
        &s.sphere_b.1,
    );
    put(&mut sphere, "measured_in_density_kg_m3", value(s.rho), "");
    put(
        &mut sphere,
        "displaced_volume_m3",
        value(s.v_sphere.as_ref().map_or(0.0, |v| v.0)),
        s.v_sphere.as_ref().map_or("", |v| v.1.as_str()),
    );
    put(
        &mut sphere,
        "depth_rating_m",
        value(s.site_depth_m),
        &s.placeholder,
    );
    sphere
}

/// The ballast weight stack, of schema 1's ballast density.
fn ballast_part(s: &Schema1) -> Table {
    let mut ballast = Table::new();
    put(&mut ballast, "name", value("weight stack"), "");
    put(&mut ballast, "role", value("ballast"), "");
    put(&mut ballast, "density_kg_m3", value(s.rho_b.0), &s.rho_b.1);
    put(
        &mut ballast,
        "depth_rating_m",
        value(11000.0),
        "# Solid metal: no depth limit in the ocean.\n",
    );
    ballast
}
