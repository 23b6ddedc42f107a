//! The checks of the optional mission tables for the whole dive (the types are in
//! [`super::tables`], re-exported here): every value is checked with its key and allowed range.

use super::error::{FieldError, err, fmt_value, range};
use super::limits::MAX_DEPTH_M;
use super::schema::Mission;
pub use super::tables::{
    AscentSpec, BuoyancySpec, CastInfo, CurrentSpec, SALINITY_RANGE, SalinityScale,
    TEMPERATURE_RANGE_C, TemperatureScale, UncertaintySpec, WaterModel, WaterSpec,
};

/// Checks a depth profile's depths under `key`: at least two points, the first 0, strictly
/// increasing, the last reaching `seabed_m` and no deeper than the deepest ocean.
pub fn profile_depths(key: &str, depths: &[f64], seabed_m: f64) -> Result<(), FieldError> {
    if depths.len() < 2 {
        return Err(err(
            key,
            format!("{depths:?}"),
            "must list at least two depths, m, from 0 (the surface) to the seabed",
        ));
    }
    for (i, &z) in depths.iter().enumerate() {
        let k = format!("{key}[{i}]");
        range(&k, z, Some((0.0, false)), Some((MAX_DEPTH_M, false)), "m")?;
        if i == 0 && z != 0.0 {
            return Err(err(
                &k,
                fmt_value(z),
                "must be 0: the profile starts at the surface",
            ));
        }
        if i > 0 && z <= depths[i - 1] {
            return Err(err(
                &k,
                fmt_value(z),
                format!(
                    "must be greater than {key}[{}] = {}: depths in increasing order",
                    i - 1,
                    fmt_value(depths[i - 1])
                ),
            ));
        }
    }
    reaches(key, depths, seabed_m)
}

/// Checks that the profile under `key` reaches `seabed_m`.
fn reaches(key: &str, depths: &[f64], seabed_m: f64) -> Result<(), FieldError> {
    let last = depths.len().saturating_sub(1);
    match depths.last() {
        Some(&z) if z >= seabed_m => Ok(()),
        Some(&z) => Err(err(
            &format!("{key}[{last}]"),
            fmt_value(z),
            format!(
                "must reach the seabed: the deepest point must be at least {} m",
                fmt_value(seabed_m)
            ),
        )),
        None => Err(err(key, "[]", "must list depths from 0 to the seabed")),
    }
}

fn same_length(key: &str, values: &[f64], depth_key: &str, n: usize) -> Result<(), FieldError> {
    if values.len() == n {
        Ok(())
    } else {
        Err(err(
            key,
            format!("{} values", values.len()),
            format!("must have one value per depth in {depth_key} ({n})"),
        ))
    }
}

/// Checks that every profile in `m` covers a descent to `depth_m`; `key` names the depth (e.g.
/// `--depth`) in the message.
pub fn covers_depth(key: &str, m: &Mission, depth_m: f64) -> Result<(), FieldError> {
    if m.water.model == WaterModel::Teos10 {
        let deepest = m.water.depth_m.last().copied().unwrap_or(0.0);
        if depth_m > deepest {
            return Err(err(
                key,
                fmt_value(depth_m),
                format!(
                    "is deeper than the water profile (water.depth_m reaches {} m): extend it",
                    fmt_value(deepest)
                ),
            ));
        }
    }
    if let Some(&deepest) = m.current.depth_m.last()
        && depth_m > deepest
    {
        return Err(err(
            key,
            fmt_value(depth_m),
            format!(
                "is deeper than the current profile (current.depth_m reaches {} m): extend it",
                fmt_value(deepest)
            ),
        ));
    }
    Ok(())
}

/// Checks the `[water]` and `[buoyancy]` tables.
pub fn validate(m: &Mission) -> Result<(), FieldError> {
    let w = &m.water;
    if w.model == WaterModel::Cast && w.cast_info.is_none() {
        return Err(err(
            "water.cast",
            w.cast.clone().unwrap_or_default(),
            "model = \"cast\" needs `cast = \"PATH.cnv\"` and the mission loaded from its file"
                .to_string(),
        ));
    }
    if w.model != WaterModel::Cast
        && let Some(c) = &w.cast
    {
        return Err(err(
            "water.cast",
            c,
            "only with model = \"cast\" (set it, or remove cast)".to_string(),
        ));
    }
    if w.model != WaterModel::Constant {
        range(
            "water.latitude_deg",
            w.latitude_deg,
            Some((-90.0, false)),
            Some((90.0, false)),
            "degrees north",
        )?;
        profile_depths("water.depth_m", &w.depth_m, m.site.depth_m)?;
        let n = w.depth_m.len();
        same_length("water.salinity", &w.salinity, "water.depth_m", n)?;
        same_length("water.temperature_c", &w.temperature_c, "water.depth_m", n)?;
        let (s_lo, s_hi) = SALINITY_RANGE;
        let (t_lo, t_hi) = TEMPERATURE_RANGE_C;
        let s_unit = match w.salinity_scale {
            SalinityScale::Absolute => "g/kg (TEOS-10 range)",
            SalinityScale::Practical => "(practical salinity, TEOS-10 range)",
        };
        for (i, &s) in w.salinity.iter().enumerate() {
            range(
                &format!("water.salinity[{i}]"),
                s,
                Some((s_lo, false)),
                Some((s_hi, false)),
                s_unit,
            )?;
        }
        for (i, &t) in w.temperature_c.iter().enumerate() {
            range(
                &format!("water.temperature_c[{i}]"),
                t,
                Some((t_lo, false)),
                Some((t_hi, false)),
                "°C (TEOS-10 range)",
            )?;
        }
    }
    let b = &m.buoyancy;
    for (key, value) in [
        (
            "buoyancy.reference_density_kg_m3",
            b.reference_density_kg_m3,
        ),
        (
            "buoyancy.sphere_reference_density_kg_m3",
            b.sphere_reference_density_kg_m3,
        ),
        (
            "buoyancy.frame_reference_density_kg_m3",
            b.frame_reference_density_kg_m3,
        ),
        (
            "buoyancy.ballast_reference_density_kg_m3",
            b.ballast_reference_density_kg_m3,
        ),
    ] {
        if let Some(rho) = value {
            range(key, rho, Some((0.0, true)), Some((2000.0, false)), "kg/m³")?;
        }
    }
    for (key, v) in [
        ("buoyancy.sphere_volume_m3", b.sphere_volume_m3),
        ("buoyancy.frame_volume_m3", b.frame_volume_m3),
    ] {
        range(key, v, Some((0.0, false)), Some((100.0, false)), "m³")?;
    }
    range(
        "buoyancy.sphere_gain_kg_per_km",
        b.sphere_gain_kg_per_km,
        Some((-100.0, false)),
        Some((100.0, false)),
        "kg per 1000 m",
    )?;
    validate_ascent(m)
}

/// Checks a planned time on the seabed before release, h: [0, 1000].
pub fn release_after(key: &str, hours: f64) -> Result<(), FieldError> {
    range(key, hours, Some((0.0, false)), Some((1000.0, false)), "h")
}

fn validate_ascent(m: &Mission) -> Result<(), FieldError> {
    let a = &m.ascent;
    range(
        "ascent.dropped_hardware_mass_kg",
        a.dropped_hardware_mass_kg,
        Some((0.0, false)),
        Some((m.lander.frame_mass_kg, true)),
        "kg (less than lander.frame_mass_kg)",
    )?;
    range(
        "ascent.dropped_hardware_weight_in_water_kg",
        a.dropped_hardware_weight_in_water_kg,
        None,
        Some((a.dropped_hardware_mass_kg, false)),
        "kg (at most ascent.dropped_hardware_mass_kg: its volume cannot be negative)",
    )?;
    if let Some(v) = a.added_mass_kg {
        range("ascent.added_mass_kg", v, Some((0.0, false)), None, "kg")?;
    }
    if let Some(v) = a.drag_scale {
        range(
            "ascent.drag_scale",
            v,
            Some((0.0, true)),
            Some((100.0, false)),
            "",
        )?;
    }
    if let Some(v) = a.release_after_h {
        release_after("ascent.release_after_h", v)?;
    }
    validate_current(m)?;
    validate_uncertainty(m)
}

fn validate_uncertainty(m: &Mission) -> Result<(), FieldError> {
    let u = &m.uncertainty;
    for (key, v, hi, unit) in [
        (
            "uncertainty.drag_scale_rel",
            u.drag_scale_rel,
            1.0,
            "(a fraction of the drag scale)",
        ),
        (
            "uncertainty.added_mass_rel",
            u.added_mass_rel,
            1.0,
            "(a fraction of the added mass)",
        ),
        (
            "uncertainty.sphere_buoyancy_kg",
            u.sphere_buoyancy_kg,
            100.0,
            "kg per sphere",
        ),
        ("uncertainty.ballast_kg", u.ballast_kg, 1000.0, "kg"),
        (
            "uncertainty.water_density_kg_m3",
            u.water_density_kg_m3,
            100.0,
            "kg/m³",
        ),
    ] {
        range(key, v, Some((0.0, false)), Some((hi, false)), unit)?;
    }
    Ok(())
}

fn validate_current(m: &Mission) -> Result<(), FieldError> {
    let c = &m.current;
    if c.depth_m.is_empty() && c.speed_m_s.is_empty() && c.toward_deg.is_empty() {
        return Ok(());
    }
    profile_depths("current.depth_m", &c.depth_m, m.site.depth_m)?;
    let n = c.depth_m.len();
    same_length("current.speed_m_s", &c.speed_m_s, "current.depth_m", n)?;
    same_length("current.toward_deg", &c.toward_deg, "current.depth_m", n)?;
    for (i, &v) in c.speed_m_s.iter().enumerate() {
        range(
            &format!("current.speed_m_s[{i}]"),
            v,
            Some((0.0, false)),
            Some((10.0, false)),
            "m/s",
        )?;
    }
    for (i, &v) in c.toward_deg.iter().enumerate() {
        range(
            &format!("current.toward_deg[{i}]"),
            v,
            Some((0.0, false)),
            Some((360.0, true)),
            "degrees clockwise from north",
        )?;
    }
    Ok(())
}
