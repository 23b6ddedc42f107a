//! Range checks on a parsed mission and on design overrides. Each check names the key and the
//! allowed range; the loader ties the key to a line and column in the file.

use super::error::FieldError;
pub use super::error::fmt_value;
pub(crate) use super::error::{err, range};
pub use super::limits::{MAX_DEPTH_M, MIN_DEPTH_M};
use super::schema::{Design, Mission};

/// Most flotation spheres accepted in a design.
pub const MAX_SPHERES: u32 = 1000;
/// Frame mass without the weight stack, kg: a benthic lander weighs tens of kg to tonnes.
pub const FRAME_MASS_KG: (f64, f64) = (1.0, 100_000.0);
/// Net buoyancy of the frame, kg of lift (negative: it weighs that much in water).
pub const BUOYANCY_KG: (f64, f64) = (-100_000.0, 100_000.0);
/// Net buoyancy of one flotation sphere, kg of lift (a 17-inch glass sphere: about 26 kg).
pub const SPHERE_BUOYANCY_KG: (f64, f64) = (0.0, 10_000.0);
/// Density of the weight-stack material, kg/m³: denser than brine, at most osmium's 22 590.
pub const BALLAST_DENSITY_KG_M3: (f64, f64) = (1_300.0, 22_600.0);
/// Added mass in heave, kg.
pub const ADDED_MASS_KG: (f64, f64) = (0.0, 1_000_000.0);
/// Largest quadratic drag coefficient, N·s²/m² (the paper's lander: 686.5).
pub const QUADRATIC_DRAG_N_S2_M2: f64 = 1_000_000.0;
/// Linear drag coefficients, N·s/m (the paper's: −0.3 and 0.5, Eq. 6, 7). The bound keeps the
/// heave equation from becoming stiff: with at most 1000 spheres, a drag scale of 10 and a
/// plate factor of 10 the linear term relaxes no faster than the mass allows a step of ~0.1 s.
pub const LINEAR_DRAG_N_S_M: (f64, f64) = (-100.0, 100.0);
/// Each plate-factor coefficient (the paper's: 9.92, −23.17, 14.29; Eq. 9, 10).
pub const PLATE_FACTOR_COEFFICIENT: (f64, f64) = (-1_000.0, 1_000.0);
/// Scale on every drag term (1 = the paper's model; the sea trial calibrates to about 0.5).
pub const DRAG_SCALE: (f64, f64) = (0.01, 10.0);
/// Slope of the subsidence law, mm per m/s (the paper's: 30.7, Eq. 12).
pub const SUBSIDENCE_SLOPE_MM_PER_M_S: (f64, f64) = (0.0, 10_000.0);
/// Subsidence (the law's intercept, the limit), mm (the paper's intercept: 2.65).
pub const SUBSIDENCE_MM: (f64, f64) = (0.0, 10_000.0);
/// Gravity, m/s²: Earth's surface gravity lies between 9.76 and 9.84 (the paper: 9.8).
pub const GRAVITY_M_S2: (f64, f64) = (9.7, 9.9);
/// Water density, kg/m³: fresh water at 40 °C (992) to dense brine (1250).
pub const WATER_DENSITY_KG_M3: (f64, f64) = (990.0, 1_250.0);
/// Time limit on the descent, h.
pub const MAX_DESCENT_TIME_H: (f64, f64) = (0.01, 1_000.0);
/// Step of the reference integrator, s (the paper's Simulink ode4: 0.02).
pub const REFERENCE_STEP_S: (f64, f64) = (1e-4, 10.0);
/// Relative tolerance of the adaptive integrator.
pub const TOLERANCE: (f64, f64) = (1e-14, 1e-3);
/// Longest simulated descent, h.
pub const MAX_SIMULATED_TIME_H: (f64, f64) = (0.01, 1_000.0);
/// Most steps the fixed-step reference integrator may take (`max_time_h·3600 / step`):
/// about 20 s of computing.
pub const MAX_REFERENCE_STEPS: f64 = 1e8;
/// Lightest ballast accepted, kg.
pub const MIN_BALLAST_KG: f64 = 0.1;
/// Heaviest ballast accepted, kg.
pub const MAX_BALLAST_KG: f64 = 100_000.0;
/// Smallest plate area accepted, m².
pub const MIN_PLATE_AREA_M2: f64 = 0.01;
/// Largest plate area accepted, m².
pub const MAX_PLATE_AREA_M2: f64 = 100.0;
/// NSGA-II population sizes accepted (the paper: 100).
pub const POPULATION: (usize, usize) = (4, 100_000);
/// NSGA-II evaluation budgets accepted (the paper: 10 000); at about 1 µs an evaluation the
/// largest runs for tens of seconds, in memory of two populations.
pub const EVALUATIONS: (usize, usize) = (1, 10_000_000);

pub(crate) fn positive(key: &str, value: f64, unit: &str) -> Result<(), FieldError> {
    range(key, value, Some((0.0, true)), None, unit)
}

pub(crate) fn non_negative(key: &str, value: f64, unit: &str) -> Result<(), FieldError> {
    range(key, value, Some((0.0, false)), None, unit)
}

/// Checks a water depth, m: [[`MIN_DEPTH_M`], [`MAX_DEPTH_M`]].
pub fn depth(key: &str, depth_m: f64) -> Result<(), FieldError> {
    range(
        key,
        depth_m,
        Some((MIN_DEPTH_M, false)),
        Some((MAX_DEPTH_M, false)),
        "m",
    )
}

/// Checks a sphere count: 1 to [`MAX_SPHERES`].
pub fn spheres(key: &str, spheres: u32) -> Result<(), FieldError> {
    if (1..=MAX_SPHERES).contains(&spheres) {
        Ok(())
    } else {
        Err(err(
            key,
            spheres,
            format!("must be a whole number from 1 to {MAX_SPHERES}"),
        ))
    }
}

/// Checks a ballast mass, kg: [[`MIN_BALLAST_KG`], [`MAX_BALLAST_KG`]].
pub fn ballast(key: &str, ballast_kg: f64) -> Result<(), FieldError> {
    range(
        key,
        ballast_kg,
        Some((MIN_BALLAST_KG, false)),
        Some((MAX_BALLAST_KG, false)),
        "kg",
    )
}

/// Checks a plate area, m²: [[`MIN_PLATE_AREA_M2`], [`MAX_PLATE_AREA_M2`]].
pub fn plate_area(key: &str, plate_area_m2: f64) -> Result<(), FieldError> {
    range(
        key,
        plate_area_m2,
        Some((MIN_PLATE_AREA_M2, false)),
        Some((MAX_PLATE_AREA_M2, false)),
        "m²",
    )
}

/// Checks an NSGA-II population size: [`POPULATION`].
pub fn population(key: &str, population: usize) -> Result<(), FieldError> {
    whole(key, population, POPULATION, "")
}

/// Checks an NSGA-II evaluation budget: [`EVALUATIONS`].
pub fn evaluations(key: &str, evaluations: usize) -> Result<(), FieldError> {
    whole(key, evaluations, EVALUATIONS, "")
}

/// Checks a whole number against an inclusive range.
pub fn whole(
    key: &str,
    value: usize,
    (lo, hi): (usize, usize),
    unit: &str,
) -> Result<(), FieldError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(err(
            key,
            value,
            format!(
                "must be a whole number from {lo} to {hi}{}",
                if unit.is_empty() {
                    String::new()
                } else {
                    format!(" {unit}")
                }
            ),
        ))
    }
}

/// Checks a design's three variables, reporting keys under `prefix` (e.g. `design.`).
pub fn design(prefix: &str, design: &Design) -> Result<(), FieldError> {
    spheres(&format!("{prefix}spheres"), design.spheres)?;
    ballast(&format!("{prefix}ballast_kg"), design.ballast_kg)?;
    plate_area(&format!("{prefix}plate_area_m2"), design.plate_area_m2)
}

fn ordered(key_lo: &str, lo: f64, key_hi: &str, hi: f64) -> Result<(), FieldError> {
    if lo < hi {
        Ok(())
    } else {
        Err(err(
            key_hi,
            fmt_value(hi),
            format!("must be greater than {key_lo} = {}", fmt_value(lo)),
        ))
    }
}

/// Checks every value of a parsed mission; the first problem found is returned.
pub fn mission(m: &Mission) -> Result<(), FieldError> {
    if m.schema != super::schema::SCHEMA_VERSION && m.schema != super::schema::SCHEMA_BUDGET {
        return Err(err(
            "schema",
            m.schema,
            format!(
                "this program reads schema {} and {} (with a buoyancy budget)",
                super::schema::SCHEMA_VERSION,
                super::schema::SCHEMA_BUDGET
            ),
        ));
    }
    printable_names(m)?;
    if m.name.trim().is_empty() {
        return Err(err("name", "\"\"", "must not be empty"));
    }
    lander(m)?;
    drag(m)?;
    subsidence_and_environment(m)?;
    site_design_and_limits(m)?;
    search(m)?;
    simulation(m)?;
    if let Some(c) = &m.calibration {
        calibration(c)?;
    }
    super::live::validate(&m.live)?;
    super::dive::validate(m)?;
    deck_tables(m)
}

/// Checks that `v` is finite and lies in the closed interval `[lo, hi]`.
fn within(key: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), FieldError> {
    range(key, v, Some((lo, false)), Some((hi, false)), unit)
}

/// Checks `[lander]`: masses, buoyancies, the ballast density, the added mass, the trim.
fn lander(m: &Mission) -> Result<(), FieldError> {
    let l = &m.lander;
    within("lander.frame_mass_kg", l.frame_mass_kg, FRAME_MASS_KG, "kg")?;
    within(
        "lander.frame_net_buoyancy_kg",
        l.frame_net_buoyancy_kg,
        BUOYANCY_KG,
        "kg",
    )?;
    within(
        "lander.sphere_buoyancy_kg",
        l.sphere_buoyancy_kg,
        SPHERE_BUOYANCY_KG,
        "kg",
    )?;
    within(
        "lander.ballast_density_kg_m3",
        l.ballast_density_kg_m3,
        BALLAST_DENSITY_KG_M3,
        "kg/m³ (denser than sea water, at most osmium's)",
    )?;
    within("lander.added_mass_kg", l.added_mass_kg, ADDED_MASS_KG, "kg")?;
    let trim = super::schema::MAX_WEIGHT_TRIM_KG;
    range(
        "lander.weight_trim_kg",
        l.weight_trim_kg,
        Some((-trim, false)),
        Some((trim, false)),
        "kg",
    )?;
    Ok(())
}

/// Checks `[drag]`: the coefficients, the plate factor and its fit range, the scale.
fn drag(m: &Mission) -> Result<(), FieldError> {
    let d = &m.drag;
    within(
        "drag.lander_quadratic_n_s2_m2",
        d.lander_quadratic_n_s2_m2,
        (1.0, QUADRATIC_DRAG_N_S2_M2),
        "N·s²/m²",
    )?;
    within(
        "drag.lander_linear_n_s_m",
        d.lander_linear_n_s_m,
        LINEAR_DRAG_N_S_M,
        "N·s/m",
    )?;
    within(
        "drag.sphere_quadratic_n_s2_m2",
        d.sphere_quadratic_n_s2_m2,
        (0.0, QUADRATIC_DRAG_N_S2_M2),
        "N·s²/m²",
    )?;
    within(
        "drag.sphere_linear_n_s_m",
        d.sphere_linear_n_s_m,
        LINEAR_DRAG_N_S_M,
        "N·s/m",
    )?;
    for (i, c) in d.plate_factor.iter().enumerate() {
        within(
            &format!("drag.plate_factor[{i}]"),
            *c,
            PLATE_FACTOR_COEFFICIENT,
            "",
        )?;
    }
    plate_area("drag.plate_fit_min_m2", d.plate_fit_min_m2)?;
    plate_area("drag.plate_fit_max_m2", d.plate_fit_max_m2)?;
    ordered(
        "drag.plate_fit_min_m2",
        d.plate_fit_min_m2,
        "drag.plate_fit_max_m2",
        d.plate_fit_max_m2,
    )?;
    within("drag.scale", d.scale, DRAG_SCALE, "")?;
    Ok(())
}

/// Checks `[subsidence]` and `[environment]`.
fn subsidence_and_environment(m: &Mission) -> Result<(), FieldError> {
    within(
        "subsidence.slope_mm_per_m_s",
        m.subsidence.slope_mm_per_m_s,
        SUBSIDENCE_SLOPE_MM_PER_M_S,
        "mm/(m/s) (subsidence grows with landing speed)",
    )?;
    within(
        "subsidence.intercept_mm",
        m.subsidence.intercept_mm,
        SUBSIDENCE_MM,
        "mm (subsidence is never negative)",
    )?;

    within(
        "environment.gravity_m_s2",
        m.environment.gravity_m_s2,
        GRAVITY_M_S2,
        "m/s² (Earth's surface gravity)",
    )?;
    within(
        "environment.water_density_kg_m3",
        m.environment.water_density_kg_m3,
        WATER_DENSITY_KG_M3,
        "kg/m³ (fresh water to brine)",
    )?;
    Ok(())
}

/// Checks the site depth, the design against the mission and `[limits]`.
fn site_design_and_limits(m: &Mission) -> Result<(), FieldError> {
    depth("site.depth_m", m.site.depth_m)?;
    design_in_mission("design.", m, &m.design)?;
    within(
        "limits.max_descent_time_h",
        m.limits.max_descent_time_h,
        MAX_DESCENT_TIME_H,
        "h",
    )?;
    range(
        "limits.max_subsidence_mm",
        m.limits.max_subsidence_mm,
        Some((0.0, true)),
        Some((SUBSIDENCE_MM.1, false)),
        "mm",
    )?;
    if let Some(p) = m.limits.max_failure_probability {
        within(
            "limits.max_failure_probability",
            p,
            (0.0, 1.0),
            "(a fraction of dives: 0.05 is 5 %)",
        )?;
    }
    Ok(())
}

/// Checks `[search]`: ordered bounds, the optimiser's settings, a positive plate factor over
/// the plate range.
fn search(m: &Mission) -> Result<(), FieldError> {
    let s = &m.search;
    spheres("search.spheres_min", s.spheres_min)?;
    spheres("search.spheres_max", s.spheres_max)?;
    if s.spheres_min > s.spheres_max {
        return Err(err(
            "search.spheres_max",
            s.spheres_max,
            format!("must be at least search.spheres_min = {}", s.spheres_min),
        ));
    }
    ballast("search.ballast_min_kg", s.ballast_min_kg)?;
    ballast("search.ballast_max_kg", s.ballast_max_kg)?;
    ordered(
        "search.ballast_min_kg",
        s.ballast_min_kg,
        "search.ballast_max_kg",
        s.ballast_max_kg,
    )?;
    plate_area("search.plate_area_min_m2", s.plate_area_min_m2)?;
    plate_area("search.plate_area_max_m2", s.plate_area_max_m2)?;
    ordered(
        "search.plate_area_min_m2",
        s.plate_area_min_m2,
        "search.plate_area_max_m2",
        s.plate_area_max_m2,
    )?;
    population("search.population", s.population)?;
    evaluations("search.evaluations", s.evaluations)?;
    for a in [s.plate_area_min_m2, s.plate_area_max_m2] {
        if m.drag.plate_factor_at(a) <= 0.0 {
            return Err(err(
                "drag.plate_factor",
                format!("{:?}", m.drag.plate_factor),
                format!(
                    "gives a plate factor of {} at the search space's plate area {} m²; it must \
                     be positive over search.plate_area_min_m2..search.plate_area_max_m2",
                    fmt_value(m.drag.plate_factor_at(a)),
                    fmt_value(a)
                ),
            ));
        }
    }
    Ok(())
}

/// Checks `[simulation]`, including the most steps the reference integrator could take.
fn simulation(m: &Mission) -> Result<(), FieldError> {
    let sim = &m.simulation;
    within(
        "simulation.reference_step_s",
        sim.reference_step_s,
        REFERENCE_STEP_S,
        "s",
    )?;
    within("simulation.tolerance", sim.tolerance, TOLERANCE, "")?;
    within(
        "simulation.max_time_h",
        sim.max_time_h,
        MAX_SIMULATED_TIME_H,
        "h",
    )?;
    let reference_steps = sim.max_time_h * 3600.0 / sim.reference_step_s;
    if reference_steps > MAX_REFERENCE_STEPS {
        return Err(err(
            "simulation.reference_step_s",
            fmt_value(sim.reference_step_s),
            format!(
                "with simulation.max_time_h = {} h the reference integrator could take {:.3e} \
                 steps; the most is {:.0e}: use a step of at least {} s or a shorter max_time_h",
                fmt_value(sim.max_time_h),
                reference_steps,
                MAX_REFERENCE_STEPS,
                fmt_value(sim.max_time_h * 3600.0 / MAX_REFERENCE_STEPS)
            ),
        ));
    }
    Ok(())
}

/// Checks a mission's deck tables: schema 1 has none; in schema 2 the budget, the inventory's
/// values, the ship and the depth-rating safety factor. Whether the inventory builds a design
/// in the search space takes the deck's enumeration, so the loader checks that on top.
pub fn deck_tables(m: &Mission) -> Result<(), FieldError> {
    let deck = !m.components.is_empty() || m.inventory.is_some() || m.ship.is_some();
    if m.schema != super::schema::SCHEMA_BUDGET {
        if deck {
            let key = if !m.components.is_empty() {
                "component"
            } else if m.inventory.is_some() {
                "inventory"
            } else {
                "ship"
            };
            return Err(err(
                key,
                "(given)",
                "needs schema = 2 (a buoyancy budget); `lander migrate` rewrites a schema-1 file",
            ));
        }
        if let Some(f) = m.limits.depth_rating_safety_factor {
            return Err(err(
                "limits.depth_rating_safety_factor",
                f,
                "needs schema = 2 (component depth ratings)",
            ));
        }
        return Ok(());
    }
    super::budget::check(&m.components)?;
    unique_names(m)?;
    if let Some(f) = m.limits.depth_rating_safety_factor {
        range(
            "limits.depth_rating_safety_factor",
            f,
            Some((1.0, false)),
            Some((10.0, false)),
            "",
        )?;
    }
    if let Some(ship) = &m.ship {
        super::ship::check(ship)?;
    }
    if let Some(inv) = &m.inventory {
        inv.check()?;
    }
    Ok(())
}

/// Checks the `[calibration]` provenance table.
pub fn calibration(c: &super::schema::CalibrationRecord) -> Result<(), FieldError> {
    if c.fit.parse::<super::schema::FitKind>().is_err() {
        return Err(err(
            "calibration.fit",
            format!("\"{}\"", c.fit),
            "must be \"drag\", \"weight-trim\", \"drag+weight-trim\" or \"drag+added-mass\"",
        ));
    }
    if c.log.trim().is_empty() {
        return Err(err(
            "calibration.log",
            "\"\"",
            "must name the dive log fitted",
        ));
    }
    if c.fixes < 2 {
        return Err(err("calibration.fixes", c.fixes, "must be at least 2"));
    }
    positive("calibration.drag_scale_before", c.drag_scale_before, "")?;
    non_negative(
        "calibration.added_mass_before_kg",
        c.added_mass_before_kg,
        "kg",
    )?;
    non_negative("calibration.rms_before_m", c.rms_before_m, "m")?;
    non_negative("calibration.rms_after_m", c.rms_after_m, "m")?;
    Ok(())
}

/// Checks a design against a mission: its own ranges, and that the drag model gives the design
/// a positive quadratic drag coefficient (otherwise no terminal velocity exists).
pub fn design_in_mission(prefix: &str, m: &Mission, d: &Design) -> Result<(), FieldError> {
    design(prefix, d)?;
    let dr = &m.drag;
    let quadratic_n_s2_m2 = dr.scale
        * (dr.lander_quadratic_n_s2_m2 * dr.plate_factor_at(d.plate_area_m2)
            + dr.sphere_quadratic_n_s2_m2 * f64::from(d.spheres));
    if quadratic_n_s2_m2 > 0.0 && quadratic_n_s2_m2.is_finite() {
        Ok(())
    } else {
        Err(err(
            &format!("{prefix}plate_area_m2"),
            fmt_value(d.plate_area_m2),
            format!(
                "gives a quadratic drag coefficient of {} N·s²/m² with this mission's drag model; \
                 it must be positive (check drag.plate_factor)",
                fmt_value(quadratic_n_s2_m2)
            ),
        ))
    }
}
/// The first repeat in `labels`: its index and the index of the entry it repeats.
fn repeated<'a>(labels: impl Iterator<Item = &'a str>) -> Option<(usize, usize)> {
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, label) in labels.enumerate() {
        if let Some(&first) = seen.get(label) {
            return Some((i, first));
        }
        seen.insert(label, i);
    }
    None
}

/// Refuses a kind of inventory piece (`table` = `inventory.weight` or `inventory.plate`)
/// listed twice under one label.
fn one_kind_each(table: &str, labels: &[String]) -> Result<(), FieldError> {
    match repeated(labels.iter().map(String::as_str)) {
        None => Ok(()),
        Some((i, first)) => Err(err(
            &format!("{table}[{i}].name"),
            crate::input::echo(&labels[i]),
            format!(
                "{table}[{first}] is {} already: list each kind once (add up the counts) \
                 or name them apart",
                crate::input::echo(&labels[first])
            ),
        )),
    }
}

/// Refuses two components, two weights or two plates of one name: their loading lines and
/// messages could not be told apart. An unnamed weight or plate goes by its label
/// (`25 kg weight`), so two unnamed kinds of one size are a repeat too.
fn unique_names(m: &Mission) -> Result<(), FieldError> {
    let names: Vec<String> = m
        .components
        .iter()
        .map(|c| c.name.trim().to_string())
        .collect();
    if let Some((i, first)) = repeated(names.iter().map(String::as_str)) {
        return Err(err(
            &format!("component[{i}].name"),
            crate::input::echo(&names[i]),
            format!("component[{first}] has this name already: give each component its own name"),
        ));
    }
    let Some(inv) = &m.inventory else {
        return Ok(());
    };
    let weights: Vec<String> = inv.weights.iter().map(|w| w.label()).collect();
    one_kind_each("inventory.weight", &weights)?;
    let plates: Vec<String> = inv.plates.iter().map(|p| p.label()).collect();
    one_kind_each("inventory.plate", &plates)
}

/// Refuses a name holding control characters (an escape sequence, a bell): names are shown
/// in every output, the planner and the sheet, where such bytes would drive the terminal.
fn printable_names(m: &Mission) -> Result<(), FieldError> {
    let mut names: Vec<(String, &str)> = vec![
        ("name".to_string(), m.name.as_str()),
        ("site.name".to_string(), m.site.name.as_str()),
    ];
    for (i, c) in m.components.iter().enumerate() {
        names.push((format!("component[{i}].name"), c.name.as_str()));
    }
    if let Some(inv) = &m.inventory {
        for (i, w) in inv.weights.iter().enumerate() {
            if let Some(n) = &w.name {
                names.push((format!("inventory.weight[{i}].name"), n.as_str()));
            }
        }
        for (i, p) in inv.plates.iter().enumerate() {
            if let Some(n) = &p.name {
                names.push((format!("inventory.plate[{i}].name"), n.as_str()));
            }
        }
    }
    for (key, name) in names {
        if name.chars().any(char::is_control) {
            return Err(err(
                &key,
                crate::input::echo(name),
                "must be printable text (no control characters)",
            ));
        }
    }
    Ok(())
}
