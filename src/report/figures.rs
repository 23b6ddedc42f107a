//! The sheet's figures as rows of text, shared by the HTML and the Markdown page.

use super::Sheet;
use crate::geo::format_dm;
use crate::montecarlo::Percentiles;
use crate::physics::CheckKind;

pub(super) use crate::format::with_unit as num;

fn band(p: Option<Percentiles>, decimals: usize) -> [String; 3] {
    match p {
        Some(q) => [
            format!("{:.decimals$}", q.p5),
            format!("{:.decimals$}", q.p50),
            format!("{:.decimals$}", q.p95),
        ],
        None => [
            crate::format::MISSING.into(),
            crate::format::MISSING.into(),
            crate::format::MISSING.into(),
        ],
    }
}

/// One prediction row.
pub(super) struct Row {
    /// What the figure is.
    pub label: String,
    /// The mission's model's value.
    pub nominal: String,
    /// The calibrated model's value (empty without a calibrated column).
    pub calibrated: String,
    /// The Monte Carlo's p5, p50, p95 (empty where the figure has none).
    pub band: [String; 3],
}

fn row(label: &str, nominal: String, calibrated: String, band: [String; 3]) -> Row {
    Row {
        label: label.to_string(),
        nominal,
        calibrated,
        band,
    }
}

/// The heading of the calibrated column, when there is one.
pub(super) fn calibrated_heading(s: &Sheet) -> Option<String> {
    s.calibrated.as_ref().map(|c| c.label.clone())
}

/// The heading of the Monte Carlo columns, when it ran.
pub(super) fn monte_carlo_heading(s: &Sheet) -> Option<String> {
    s.monte_carlo.as_ref().map(|m| {
        format!(
            "Monte Carlo p5 / p50 / p95 ({} samples, seed {})",
            m.samples, m.seed
        )
    })
}

/// What the Monte Carlo's columns mean when the mission declares no uncertainty, and how to
/// turn it off.
pub(super) fn monte_carlo_note(s: &Sheet) -> Option<String> {
    (s.monte_carlo.is_some() && s.no_uncertainty).then(|| {
        "The mission declares no [uncertainty]: every Monte Carlo sample is the nominal design \
         (`--monte-carlo 0` leaves the columns out)."
            .to_string()
    })
}

pub(super) fn predictions(s: &Sheet) -> Vec<Row> {
    let st = &s.assessment.steady;
    let mc = s.monte_carlo.as_ref();
    let cal = s.calibrated.as_ref();
    let cal_or =
        |f: &dyn Fn(&crate::calibrate::miss::Beside) -> String| cal.map_or_else(String::new, f);
    let landed = s.descent.outcome.landing_time_s().map(|t| t / 3600.0);
    let empty = || ["".to_string(), "".to_string(), "".to_string()];
    let from_rest = |d: &crate::physics::Descent| match d.outcome.landing_time_s() {
        Some(t) => format!("{:.2} h", t / 3600.0),
        None => d.outcome.describe(),
    };
    vec![
        row(
            "Least net weight in water",
            format!(
                "{:.2} kg at {:.0} m",
                st.net_weight_kg, s.plan.steady.min_net_weight_depth_m
            ),
            cal_or(&|c| format!("{:.2} kg", c.assessment.steady.net_weight_kg)),
            empty(),
        ),
        row(
            "Descent time, steady (Eq. 11)",
            num(st.descent_time_h, 2, "h"),
            cal_or(&|c| num(c.assessment.steady.descent_time_h, 2, "h")),
            empty(),
        ),
        row(
            "Descent time from rest",
            from_rest(&s.descent),
            cal_or(&|c| from_rest(&c.descent)),
            band(mc.and_then(|m| m.descent_time_h), 2),
        ),
        row(
            "Landing velocity",
            num(s.descent.outcome.landing_velocity_m_s(), 3, "m/s"),
            cal_or(&|c| num(c.descent.outcome.landing_velocity_m_s(), 3, "m/s")),
            band(mc.and_then(|m| m.landing_velocity_m_s), 3),
        ),
        row(
            "Subsidence (Eq. 12)",
            num(st.subsidence_mm, 1, "mm"),
            cal_or(&|c| num(c.assessment.steady.subsidence_mm, 1, "mm")),
            band(mc.and_then(|m| m.subsidence_mm), 1),
        ),
        row(
            "Ascent velocity",
            num(s.plan.ascent.velocity_m_s, 3, "m/s"),
            cal_or(&|_| "—".to_string()),
            empty(),
        ),
        row(
            "Ascent time",
            num(s.plan.ascent.time_h, 2, "h"),
            cal_or(&|_| "—".to_string()),
            band(mc.and_then(|m| m.ascent_time_h), 2),
        ),
        row(
            "Surfacing after the drop",
            match (s.plan.release_after_h, s.plan.surfacing_time_h(landed)) {
                (Some(r), Some(t)) => format!("{t:.2} h (released {r:.2} h after landing)"),
                (None, _) => "no release time planned".into(),
                _ => "—".into(),
            },
            cal_or(&|_| "—".to_string()),
            empty(),
        ),
    ]
}

/// One check row of the sheet.
pub(super) struct CheckRow {
    /// `✓ PASS`, `✗ FAIL` or `? PLACEHOLDER`.
    pub mark: String,
    /// The check.
    pub name: String,
    /// The design's value.
    pub value: String,
    /// The limit with its relation.
    pub limit: String,
    /// The signed margin.
    pub margin: String,
    /// The calibrated model's verdict and value (empty without a calibrated column; `—` for
    /// checks the calibration does not change).
    pub calibrated: String,
    /// The Monte Carlo's probability that it fails (`—` without one).
    pub p_fail: String,
}

impl CheckRow {
    /// Whether the row is a failure.
    pub fn fails(&self) -> bool {
        self.mark.contains("FAIL")
    }
}

pub(super) fn checks(s: &Sheet) -> Vec<CheckRow> {
    let f = s.monte_carlo.as_ref().map(|m| m.failure_probability);
    let cal = s.calibrated.as_ref();
    let dash = || {
        if cal.is_some() {
            "—".to_string()
        } else {
            String::new()
        }
    };
    let mut rows: Vec<CheckRow> = s
        .assessment
        .checks
        .iter()
        .enumerate()
        .map(|(k, c)| {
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
            let calibrated = cal.map_or_else(String::new, |b| {
                let cc = &b.assessment.checks[k];
                format!(
                    "{} {} ({})",
                    if cc.pass { "✓" } else { "✗" },
                    num(cc.value, decimals, c.kind.unit()),
                    cc.margin.map_or("—".into(), |m| format!("{m:+.decimals$}"))
                )
            });
            let value = num(c.value, decimals, c.kind.unit());
            CheckRow {
                mark: if c.pass { "✓ PASS" } else { "✗ FAIL" }.to_string(),
                name: if c.kind == CheckKind::Sinks && !c.pass {
                    "sinks (net weight in water): it floats, it will not sink".to_string()
                } else {
                    name.to_string()
                },
                value,
                limit: format!("{rel} {:.decimals$} {}", c.limit, c.kind.unit()),
                margin: c.margin.map_or("—".into(), |m| {
                    format!("{m:+.decimals$} {}", c.kind.unit())
                }),
                calibrated,
                p_fail: p.map_or("—".into(), |p| format!("{p:.3}")),
            }
        })
        .collect();
    let a = &s.plan.ascent;
    rows.push(CheckRow {
        mark: if a.rises() { "✓ PASS" } else { "✗ FAIL" }.to_string(),
        name: "rises after release (least lift)".to_string(),
        value: format!("{:.1} kg", a.min_lift_kg),
        limit: "> 0.0 kg".to_string(),
        margin: format!("{:+.1} kg", a.min_lift_kg),
        calibrated: dash(),
        p_fail: f.map_or("—".into(), |f| format!("{:.3}", f.rises)),
    });
    rows.extend(s.deck.iter().flat_map(crate::deck::sheet_check_rows).map(
        |[mark, name, value, limit, margin, p_fail]| CheckRow {
            mark,
            name,
            value,
            limit,
            margin,
            calibrated: dash(),
            p_fail,
        },
    ));
    rows
}

/// The verdict line, as `check` gives it: `READY: all checks pass; a check fails in 1.2 % of
/// dives (5 % allowed)`, `AT RISK: …`, `NOT READY: …`.
pub(super) fn verdict(s: &Sheet) -> String {
    s.verdict.line.clone()
}

/// Under the verdict, with a calibrated column: which model the verdict follows and why, and
/// the calibrated model's verdict where it is another one (as `check` says it).
pub(super) fn follows(s: &Sheet) -> Option<String> {
    let c = s.calibrated.as_ref()?;
    let cal = s.calibrated_verdict.as_ref()?;
    Some(
        crate::montecarlo::verdict::follows_line(&s.verdict, cal, &c.label).unwrap_or_else(|| {
            format!(
                "The verdict follows the mission's model; the model {} gives the same \
                     verdict.",
                c.label
            )
        }),
    )
}

/// The line that points to the shipped calibrated mission, when there is one.
pub(super) fn shipped_line(s: &Sheet) -> Option<String> {
    s.calibrated.as_ref()?;
    s.shipped_calibrated
        .map(|p| format!("The calibrated mission is shipped with lander: {p}."))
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

/// The drift sentences: the landing and surfacing points from the drop point, and with a
/// planned drop point ([`Sheet::drop`]) each in degrees and decimal minutes.
pub(super) fn drift_lines(s: &Sheet) -> Vec<String> {
    let at = |e: f64, n: f64| {
        s.drop.map_or_else(String::new, |p| {
            format!(": {}", format_dm(p.offset_m(e, n)))
        })
    };
    let mut v: Vec<String> = s
        .drop
        .map(|p| format!("Drop point (planned): {}.", format_dm(p)))
        .into_iter()
        .collect();
    match s.plan.drift {
        None => v.push("No current profile in the mission: drift not estimated.".to_string()),
        Some(d) => {
            v.push(format!(
                "Landing point: {:.0} m from the drop point, bearing {:03.0}°{}.",
                d.landing.distance_m(),
                d.landing.bearing_deg(),
                at(d.landing.east_m, d.landing.north_m)
            ));
            if let (Some(up), Some(total)) = (d.surfacing, d.surfacing_from_drop()) {
                v.push(format!(
                    "Surfacing point: {:.0} m from the landing point, bearing {:03.0}° ({:.0} m, {:03.0}° from the drop point){}.",
                    up.distance_m(),
                    up.bearing_deg(),
                    total.distance_m(),
                    total.bearing_deg(),
                    at(total.east_m, total.north_m)
                ));
            }
        }
    }
    v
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
        (
            s.drop.map_or_else(
                || "Drop position".into(),
                |p| format!("Drop position (planned {})", format_dm(p)),
            ),
            "lat ________  lon ________".into(),
        ),
        (
            "Sign-off".into(),
            "name: ______________  signature: ______________  date/time: ____________".into(),
        ),
    ]);
    items
}
