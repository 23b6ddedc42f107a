//! The sheet's figures as rows of text, shared by the HTML and the Markdown page.

use super::Sheet;
use crate::montecarlo::Percentiles;
use crate::physics::CheckKind;

pub(super) fn num(value: Option<f64>, decimals: usize, unit: &str) -> String {
    match value {
        Some(v) => format!("{v:.decimals$} {unit}"),
        None => "—".to_string(),
    }
}

fn band(p: Option<Percentiles>, decimals: usize) -> [String; 3] {
    match p {
        Some(q) => [
            format!("{:.decimals$}", q.p5),
            format!("{:.decimals$}", q.p50),
            format!("{:.decimals$}", q.p95),
        ],
        None => ["—".into(), "—".into(), "—".into()],
    }
}

/// One prediction row: label, nominal, p5, p50, p95.
pub(super) type Row = (String, String, [String; 3]);

pub(super) fn predictions(s: &Sheet) -> Vec<Row> {
    let st = &s.assessment.steady;
    let mc = s.monte_carlo.as_ref();
    let landed = s.descent.outcome.landing_time_s().map(|t| t / 3600.0);
    let empty = || ["".to_string(), "".to_string(), "".to_string()];
    vec![
        (
            "Least net weight in water".into(),
            format!(
                "{:.2} kg at {:.0} m",
                st.net_weight_kg, s.plan.steady.min_net_weight_depth_m
            ),
            empty(),
        ),
        (
            "Descent time, steady (Eq. 11)".into(),
            num(st.descent_time_h, 2, "h"),
            empty(),
        ),
        (
            "Descent time from rest".into(),
            match landed {
                Some(t) => format!("{t:.2} h"),
                None => s.descent.outcome.describe(),
            },
            band(mc.and_then(|m| m.descent_time_h), 2),
        ),
        (
            "Landing velocity".into(),
            num(s.descent.outcome.landing_velocity_m_s(), 3, "m/s"),
            band(mc.and_then(|m| m.landing_velocity_m_s), 3),
        ),
        (
            "Subsidence (Eq. 12)".into(),
            num(st.subsidence_mm, 1, "mm"),
            band(mc.and_then(|m| m.subsidence_mm), 1),
        ),
        (
            "Ascent velocity".into(),
            num(s.plan.ascent.velocity_m_s, 3, "m/s"),
            empty(),
        ),
        (
            "Ascent time".into(),
            num(s.plan.ascent.time_h, 2, "h"),
            band(mc.and_then(|m| m.ascent_time_h), 2),
        ),
        (
            "Surfacing after the drop".into(),
            match (s.plan.release_after_h, s.plan.surfacing_time_h(landed)) {
                (Some(r), Some(t)) => format!("{t:.2} h (released {r:.2} h after landing)"),
                (None, _) => "no release time planned".into(),
                _ => "—".into(),
            },
            empty(),
        ),
    ]
}

/// One check row: mark, name, value, limit, margin, P(fail).
pub(super) fn checks(s: &Sheet) -> Vec<[String; 6]> {
    let f = s.monte_carlo.as_ref().map(|m| m.failure_probability);
    let mut rows: Vec<[String; 6]> = s
        .assessment
        .checks
        .iter()
        .map(|c| {
            let (decimals, name, rel) = match c.kind {
                CheckKind::Sinks => (1, "sinks (net weight in water)", ">"),
                CheckKind::DescentTime => (2, "descent time", "≤"),
                CheckKind::Subsidence => (1, "subsidence", "≤"),
            };
            let p = f.map(|f| match c.kind {
                CheckKind::Sinks => f.sinks,
                CheckKind::DescentTime => f.descent_time,
                CheckKind::Subsidence => f.subsidence,
            });
            [
                if c.pass { "✓ PASS" } else { "✗ FAIL" }.to_string(),
                name.to_string(),
                num(c.value, decimals, c.kind.unit()),
                format!("{rel} {:.decimals$} {}", c.limit, c.kind.unit()),
                c.margin.map_or("—".into(), |m| {
                    format!("{m:+.decimals$} {}", c.kind.unit())
                }),
                p.map_or("—".into(), |p| format!("{p:.3}")),
            ]
        })
        .collect();
    let a = &s.plan.ascent;
    rows.push([
        if a.rises() { "✓ PASS" } else { "✗ FAIL" }.to_string(),
        "rises after release (least lift)".to_string(),
        format!("{:.1} kg", a.min_lift_kg),
        "> 0.0 kg".to_string(),
        format!("{:+.1} kg", a.min_lift_kg),
        f.map_or("—".into(), |f| format!("{:.3}", f.rises)),
    ]);
    rows.extend(s.deck.iter().flat_map(crate::deck::sheet_check_rows));
    rows
}

/// The ascent sentence shared by both page formats.
pub(super) fn ascent_line(s: &Sheet) -> String {
    let a = &s.plan.ascent;
    format!(
        "After release: lift {:.1} kg, ascent {}, {} to the surface.",
        a.lift_at_seabed_kg,
        num(a.velocity_m_s, 3, "m/s"),
        num(a.time_h, 2, "h")
    )
}

pub(super) fn drift_lines(s: &Sheet) -> Vec<String> {
    match s.plan.drift {
        None => vec!["No current profile in the mission: drift not estimated.".to_string()],
        Some(d) => {
            let mut v = vec![format!(
                "Landing point: {:.0} m from the drop point, bearing {:03.0}°.",
                d.landing.distance_m(),
                d.landing.bearing_deg()
            )];
            if let (Some(up), Some(total)) = (d.surfacing, d.surfacing_from_drop()) {
                v.push(format!(
                    "Surfacing point: {:.0} m from the landing point, bearing {:03.0}° ({:.0} m, {:03.0}° from the drop point).",
                    up.distance_m(),
                    up.bearing_deg(),
                    total.distance_m(),
                    total.bearing_deg()
                ));
            }
            v
        }
    }
}

/// The crew's checklist: (item, blank to fill in).
pub(super) fn checklist(s: &Sheet) -> Vec<(String, String)> {
    let d = &s.design;
    let loading = s.deck.iter().flat_map(crate::deck::sheet_loading_rows);
    let mut items = vec![
        (
            format!(
                "Flotation spheres counted and secured (planned {})",
                d.spheres
            ),
            "counted: ______".into(),
        ),
        (
            format!("Ballast weighed (planned {:.1} kg)", d.ballast_kg),
            "weighed: ________ kg".into(),
        ),
        (
            format!("Plate area checked (planned {:.2} m²)", d.plate_area_m2),
            "measured: ______ m²".into(),
        ),
    ];
    items.extend(loading);
    items.extend([
        (
            "Acoustic release tested on deck".into(),
            "by: ____________".into(),
        ),
        (
            "Acoustic release armed".into(),
            "time (UTC): ________".into(),
        ),
        (
            "Release codes".into(),
            "enable: ________  release: ________".into(),
        ),
        ("Drop time (UTC)".into(), "____-__-__ __:__:__".into()),
        ("Drop position".into(), "lat ________  lon ________".into()),
        (
            "Sign-off".into(),
            "name: ______________  signature: ______________  date/time: ____________".into(),
        ),
    ]);
    items
}
