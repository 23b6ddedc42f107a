//! What the deck can build: the buoyancy budget ([`budget`]), the inventory and its
//! buildable designs ([`inventory`]), the deck's checks ([`checks`]), the buildable Pareto set
//! ([`pareto`]), the station list ([`stations`]) and the cruise plan ([`cruise`]). Pure: no
//! I/O, no terminal; the CLI reads the files and writes the outputs.

pub mod budget;
pub mod checks;
pub mod inventory;
pub mod pareto;
pub mod schema2;
pub mod stations;

use crate::mission::validate::err;
use crate::mission::{FieldError, Mission};

/// Checks what mission validation ([`crate::mission::validate::deck_tables`]) cannot: that a
/// schema-2 mission's inventory builds at least one design in the search space (or the error
/// says what is missing). The loader runs it after the mission's own checks.
pub fn validate(m: &Mission) -> Result<(), FieldError> {
    let Some(inv) = &m.inventory else {
        return Ok(());
    };
    let stock = inv.check()?;
    if let Err(e) = inventory::space(inv, &stock, &m.search) {
        return Err(err("inventory", "(as listed)", e.to_string()));
    }
    Ok(())
}

/// The depth-rating safety factor of a mission (default 1).
pub fn safety_factor(m: &Mission) -> f64 {
    m.limits.depth_rating_safety_factor.unwrap_or(1.0)
}
pub mod migrate;

/// The deck's view of one design: its checks, its weight in air and, with an inventory, its
/// loading list (or why the deck cannot build it).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignDeck {
    /// Depth ratings, crane, surface lift.
    pub checks: Vec<checks::DeckCheck>,
    /// Weight in air of the whole lander, kg.
    pub weight_in_air_kg: f64,
    /// The pieces, one line per kind; `None` without an inventory or when it cannot build it.
    pub loading: Option<Vec<inventory::LoadingLine>>,
    /// Why there is no loading list although the mission has an inventory.
    pub not_buildable: Option<String>,
}

impl DesignDeck {
    /// Whether the deck is ready: every deck check passes on real figures (no placeholder
    /// depth rating) and, with an inventory, the inventory can build the design.
    pub fn feasible(&self) -> bool {
        self.checks.iter().all(checks::DeckCheck::holds) && self.not_buildable.is_none()
    }

    /// The deck's verdict line: `DECK READY: all 5 deck checks pass`, or what stops it.
    pub fn verdict(&self) -> String {
        let fails = self.checks.iter().filter(|c| !c.pass).count();
        let placeholders = self
            .checks
            .iter()
            .filter(|c| c.pass && c.placeholder)
            .count();
        let mut why = Vec::new();
        match fails {
            0 => {}
            1 => why.push("1 deck check fails".to_string()),
            n => why.push(format!("{n} deck checks fail")),
        }
        match placeholders {
            0 => {}
            1 => why.push("1 depth rating is a placeholder".to_string()),
            n => why.push(format!("{n} depth ratings are placeholders")),
        }
        if self.not_buildable.is_some() {
            why.push("the inventory cannot build it".to_string());
        }
        if why.is_empty() {
            format!("DECK READY: all {} deck checks pass", self.checks.len())
        } else {
            format!("DECK NOT READY: {}", why.join("; "))
        }
    }
}

/// The loading that builds `design` from the full inventory, if any.
pub fn loading_of(
    m: &Mission,
    design: &crate::mission::Design,
) -> Result<inventory::Loading, String> {
    let inv = m
        .inventory
        .as_ref()
        .ok_or("the mission has no [inventory]")?;
    let stock = inv.check().map_err(|e| e.to_string())?;
    let space = inventory::space(inv, &stock, &m.search)
        .map_err(|e| e.to_string())?
        .ok_or("the inventory's space is too large to look the design up")?;
    let found = space.spheres.contains(&design.spheres).then(|| {
        space.options.iter().position(|&(p, s)| {
            space.plate_areas_m2[p] == design.plate_area_m2
                && (space.plate_masses_kg[p] + space.stacks[s].mass_kg - design.ballast_kg).abs()
                    < 1e-9
        })
    });
    match found.flatten() {
        Some(o) => Ok(space.build(design.spheres, o).loading),
        None => Err(match space.nearest(design) {
            Some(b) => format!(
                "the inventory cannot build it; nearest buildable: {} spheres, {} kg, plate {} m²",
                b.design.spheres,
                crate::mission::validate::fmt_value(b.design.ballast_kg),
                crate::mission::validate::fmt_value(b.design.plate_area_m2)
            ),
            None => "the inventory cannot build it".to_string(),
        }),
    }
}

/// The deck's view of `design` at `depth_m`; `None` for a mission without a budget.
pub fn design_deck(
    m: &Mission,
    design: &crate::mission::Design,
    depth_m: f64,
) -> Option<DesignDeck> {
    let b = budget::check(&m.components).ok()?;
    let swl = m.ship.map(|s| s.safe_working_load_kg);
    let checks = checks::all(m, &b, design, depth_m, safety_factor(m), swl);
    let (loading, not_buildable) = match (&m.inventory, loading_of(m, design)) {
        (None, _) => (None, None),
        (Some(inv), Ok(l)) => (Some(l.lines(inv, &b.parts[b.sphere].name)), None),
        (Some(_), Err(why)) => (None, Some(why)),
    };
    Some(DesignDeck {
        checks,
        weight_in_air_kg: budget::weight_in_air_kg(&b, design.spheres, design.ballast_kg),
        loading,
        not_buildable,
    })
}

/// What a placeholder depth rating is, said beside it.
pub const PLACEHOLDER_NOTE: &str =
    "the site depth `lander migrate` wrote, not a rating: replace it from the data sheet";

/// The deck checks as text lines, like the paper's (`✓ PASS ...  margin +x unit`).
pub fn check_lines(d: &DesignDeck) -> Vec<String> {
    d.checks
        .iter()
        .map(|c| {
            let unit = c.kind.unit();
            let (mark, word) = match (c.pass, c.placeholder) {
                (false, _) => ("✗", "FAIL"),
                (true, true) => ("?", "PLACEHOLDER"),
                (true, false) => ("✓", "PASS"),
            };
            let rel = match c.kind {
                checks::DeckCheckKind::DepthRating => ">=",
                checks::DeckCheckKind::SafeWorkingLoad => "<=",
                checks::DeckCheckKind::SurfaceLift => ">",
            };
            let d = if unit == "m" { 0 } else { 1 };
            let line = format!(
                "  {mark} {word}  {}  {:.d$} {unit} {rel} {:.d$} {unit}   margin {:+.d$} {unit}",
                c.name, c.value, c.limit, c.margin
            );
            if c.placeholder {
                format!("{line}\n      ({PLACEHOLDER_NOTE})")
            } else {
                line
            }
        })
        .collect()
}

/// The loading list as text lines (`[ ] 13 × 25 kg steel weight  325.0 kg`).
pub fn loading_lines(lines: &[inventory::LoadingLine]) -> Vec<String> {
    lines
        .iter()
        .map(|l| {
            if l.mass_kg > 0.0 {
                format!("  [ ] {:>3} × {}  ({:.1} kg)", l.count, l.item, l.mass_kg)
            } else {
                format!("  [ ] {:>3} × {}", l.count, l.item)
            }
        })
        .collect()
}

/// The deck block of a text summary: the deck checks with their summary line, the weight in
/// air, and the loading list to check off (or why the inventory cannot build the design).
pub fn text_block(d: &DesignDeck) -> Vec<String> {
    let mut out = vec![String::new(), "Deck checks".to_string()];
    out.extend(check_lines(d));
    out.push(d.verdict());
    out.push(format!(
        "Weight in air             {:.1} kg",
        d.weight_in_air_kg
    ));
    if let Some(lines) = &d.loading {
        out.push(String::new());
        out.push("Loading list".to_string());
        out.extend(loading_lines(lines));
    }
    out
}

/// The deck checks as rows of the pre-dive sheet's check table (mark, name, value, limit,
/// margin, P(fail) — the Monte Carlo does not vary them: "—").
pub fn sheet_check_rows(d: &DesignDeck) -> Vec<[String; 6]> {
    d.checks
        .iter()
        .map(|c| {
            let unit = c.kind.unit();
            let (dec, rel) = match c.kind {
                checks::DeckCheckKind::DepthRating => (0, "≥"),
                checks::DeckCheckKind::SafeWorkingLoad => (1, "≤"),
                checks::DeckCheckKind::SurfaceLift => (1, ">"),
            };
            [
                match (c.pass, c.placeholder) {
                    (false, _) => "✗ FAIL",
                    (true, true) => "? PLACEHOLDER",
                    (true, false) => "✓ PASS",
                }
                .to_string(),
                if c.placeholder {
                    format!("{}: placeholder, {PLACEHOLDER_NOTE}", c.name)
                } else {
                    c.name.clone()
                },
                format!("{:.dec$} {unit}", c.value),
                format!("{rel} {:.dec$} {unit}", c.limit),
                format!("{:+.dec$} {unit}", c.margin),
                crate::format::MISSING.to_string(),
            ]
        })
        .collect()
}

/// The loading list as checklist rows of the pre-dive sheet: one line per kind of piece with
/// one box per piece to tick as it goes on.
pub fn sheet_loading_rows(d: &DesignDeck) -> Vec<(String, String)> {
    let Some(lines) = &d.loading else {
        return d
            .not_buildable
            .iter()
            .map(|w| (format!("Loading: {w}"), "resolved by: ________".to_string()))
            .collect();
    };
    lines
        .iter()
        .map(|l| {
            let what = if l.mass_kg > 0.0 {
                format!("Load {} × {} ({:.1} kg)", l.count, l.item, l.mass_kg)
            } else {
                format!("Load {} × {}", l.count, l.item)
            };
            let boxes = (0..l.count.min(100))
                .map(|_| "☐")
                .collect::<Vec<_>>()
                .join(" ");
            (what, boxes)
        })
        .collect()
}
pub mod cruise;
pub mod render;

/// The shipped deck mission (the paper's lander as a budget with an inventory), built into the
/// binary: `lander cruise` uses it when no mission is given.
pub const EMBEDDED_DECK: &str = include_str!("../../missions/western-pacific-2021-deck.toml");
/// The name under which the embedded deck mission is reported.
pub const EMBEDDED_DECK_NAME: &str = "<embedded deck mission>";
