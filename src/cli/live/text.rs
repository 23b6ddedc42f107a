//! The text of `lander live --format text`: one line per fix, and the summary at the end of
//! input (also `lander import-track`'s).

use crate::format::{hms, since_drop};
use crate::live::estimate::State;
use crate::live::nmea_udp::NmeaUdp;
use crate::live::position;
use crate::live::session::{self, Report, Session, format_utc};

/// One readable line per fix (`--format text`).
pub fn text_line(s: &Session, r: &Report) -> String {
    let mut line = String::new();
    let fix = r.fix.as_ref();
    let origin = s.origin_of(&r.beacon);
    let dm = |e: Option<f64>, n: Option<f64>| {
        position::dm(origin, position::pair(e, n)).map_or_else(String::new, |p| format!(" {p}"))
    };
    line.push_str(
        &fix.and_then(|f| f.utc_s)
            .map_or_else(|| "--:--:--".into(), |u| format_utc(u)[..8].to_string()),
    );
    if let Some(t) = fix.and_then(|f| f.t_s) {
        line.push_str(&format!(" {}", since_drop(t)));
    }
    if !r.beacon.is_empty() {
        line.push_str(&format!(" {}", r.beacon));
    }
    if let Some(f) = fix {
        line.push_str(&format!(" {:7.1} m", f.depth_m));
        if let (Some(e), Some(n)) = (f.east_m, f.north_m) {
            line.push_str(&format!("  E {e:6.0} N {n:6.0}"));
        }
        line.push_str(&dm(f.east_m, f.north_m));
    }
    if let Some((_, why)) = &r.rejected {
        if r.before_drop {
            line.push_str(&format!("  · {why}"));
        } else {
            line.push_str(&format!("  ✗ rejected: {why}"));
        }
        return line;
    }
    line.push_str(&format!("  {}", r.state.word()));
    let e = &r.estimate;
    if let Some(eta) = e.eta_s {
        let now = fix.and_then(|f| f.t_s).unwrap_or(0.0);
        let down = matches!(
            r.state,
            State::Landed | State::Releasing | State::Ascending | State::Surfaced
        );
        let at = when(s, eta);
        if down {
            line.push_str(&format!("  landed {at}"));
        } else if eta >= now {
            line.push_str(&format!("  ETA {at} in {}", hms(eta - now)));
        } else {
            line.push_str(&format!("  ETA {at} overdue by {}", hms(now - eta)));
        }
        line.push_str(&band(s, e.eta_p5_s, e.eta_p95_s));
    } else if let Some(why) = e.withheld {
        line.push_str(&format!("  landing withheld ({why})"));
    }
    if let (Some(d), Some(sd)) = (e.drag_scale, e.drag_scale_sd) {
        let mark = if e.fitted { "" } else { " (mission)" };
        line.push_str(&format!("  drag {d:.3}±{sd:.4}{mark}"));
    }
    if let (Some(le), Some(ln)) = (e.landing_east_m, e.landing_north_m) {
        line.push_str(&format!("  lands E {le:.0} N {ln:.0}"));
        if let Some(el) = e.ellipse {
            line.push_str(&format!(" ±{:.0} m", el.semi_major_m));
        }
        line.push_str(&dm(e.landing_east_m, e.landing_north_m));
    }
    if let Some(t0) = e.liftoff_t_s {
        line.push_str(&format!("  lift-off T+{}", hms(t0)));
    } else if let Some(cmd) = e.release_cmd_t_s {
        line.push_str(&format!("  release sent T+{}", hms(cmd)));
    }
    if let Some(up) = e.eta_surface_s {
        let clock = when(s, up);
        let word = if r.state == State::Surfaced {
            "surfaced"
        } else {
            "surfaces"
        };
        line.push_str(&format!("  {word} {clock}"));
        line.push_str(&band(s, e.eta_surface_p5_s, e.eta_surface_p95_s));
        if let (Some(se), Some(sn)) = (e.surface_east_m, e.surface_north_m) {
            line.push_str(&format!(" at E {se:.0} N {sn:.0}"));
        }
        line.push_str(&dm(e.surface_east_m, e.surface_north_m));
    } else if r.state == State::Releasing && e.liftoff_t_s.is_none() {
        line.push_str("  surfacing unknown (no lift-off seen)");
    }
    if let Some(k) = e.ascent_scale {
        line.push_str(&format!("  ascent ×{k:.2}"));
    }
    for alarm in &r.alarms {
        line.push_str(&format!("  {}", alarm.describe()));
    }
    line
}

/// A time since the drop as the text shows it: UTC `HH:MM:SS` when the feed has UTC times,
/// else `T+H:MM:SS`.
fn when(s: &Session, t_s: f64) -> String {
    s.utc_of(t_s)
        .map_or_else(|| since_drop(t_s), |u| format_utc(u)[..8].to_string())
}

/// A p5-p95 band in the same time base as the time it follows ([`when`]); empty when there is
/// no band.
fn band(s: &Session, p5: Option<f64>, p95: Option<f64>) -> String {
    match (p5, p95) {
        (Some(p5), Some(p95)) if p95 > p5 => format!(" (p5-p95 {}-{})", when(s, p5), when(s, p95)),
        _ => String::new(),
    }
}

/// The NMEA-out line of the summary: what was sent where, and the failures.
pub(super) fn nmea_text(nmea: Option<&NmeaUdp>) -> String {
    let Some(n) = nmea else {
        return String::new();
    };
    let mut line = format!("\n  NMEA out: {} sentences to {}", n.sent(), n.describe());
    if n.errors() > 0 {
        line.push_str(&format!(
            "\n  {} NMEA sends failed (last: {})",
            n.errors(),
            n.last_error().unwrap_or("?")
        ));
    }
    line
}

/// The summary's lines on the dive: the state, the touchdown (or the predicted landing), the
/// lift-off (or the release command) and the surfacing.
fn dive_text(s: &session::Summary) -> String {
    let mut out = String::new();
    out.push_str(&format!("\n  state: {}", s.state.word()));
    if let Some(td) = &s.touchdown {
        out.push_str(&format!(
            "\n  touchdown T+{} at {:.0} m, {:.3} m/s, subsidence {:.1} mm (Eq. 12)",
            hms(td.t_s),
            td.depth_m,
            td.velocity_m_s,
            td.subsidence_mm
        ));
        if let (Some(e), Some(n)) = (td.east_m, td.north_m) {
            out.push_str(&format!(", E {e:.0} N {n:.0} m of the drop point"));
        }
    } else if let Some(eta) = s.estimate.eta_s {
        out.push_str(&format!("\n  predicted landing {}", since_drop(eta)));
    }
    if let Some(t0) = s.estimate.liftoff_t_s {
        out.push_str(&format!("\n  lift-off {}", since_drop(t0)));
        if let Some(k) = s.estimate.ascent_scale {
            out.push_str(&format!(", ascent ×{k:.3} the planned speed"));
        }
    } else if let Some(cmd) = s.estimate.release_cmd_t_s {
        out.push_str(&format!(
            "\n  release sent {}, no lift-off seen",
            since_drop(cmd)
        ));
    }
    if let Some(up) = s.estimate.eta_surface_s {
        let word = if s.state == State::Surfaced {
            "surfaced"
        } else {
            "predicted surfacing"
        };
        out.push_str(&format!("\n  {word} {}", since_drop(up)));
        if let (Some(e), Some(n)) = (s.estimate.surface_east_m, s.estimate.surface_north_m) {
            out.push_str(&format!(", E {e:.0} N {n:.0} m of the drop point"));
        }
    }
    out
}

/// The summary's lines on the beacons and their roles, when more than one was heard.
fn beacons_text(s: &session::Summary) -> String {
    let mut out = String::new();
    if s.beacons.len() > 1 {
        let list: Vec<String> = s
            .beacons
            .iter()
            .map(|b| {
                let role = match b.role {
                    session::Role::Lander => "the lander",
                    session::Role::Other => "position only",
                };
                format!(
                    "{} {} fixes ({} accepted, {}, {role})",
                    b.beacon,
                    b.fixes,
                    b.accepted,
                    b.state.word()
                )
            })
            .collect();
        out.push_str(&format!("\n  beacons: {}", list.join("; ")));
        if let Some(why) = &s.lander_why {
            out.push_str(&format!("\n  lander: {why}"));
        }
    }
    out
}

/// The end-of-input summary in words.
pub(super) fn summary_text(s: &session::Summary, dropped: u64, errors: u64) -> String {
    let c = &s.counts;
    let mut out = format!(
        "summary: {} lines, {} fixes ({} accepted, {} rejected, {} before the drop), {} ship sentences",
        c.lines, c.fixes, c.accepted, c.rejected, c.waiting, c.ship_sentences
    );
    let list = |m: &std::collections::BTreeMap<&str, u64>| {
        m.iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !c.rejected_by.is_empty() {
        out.push_str(&format!("\n  rejected: {}", list(&c.rejected_by)));
    }
    if !c.skipped.is_empty() {
        out.push_str(&format!("\n  skipped lines: {}", list(&c.skipped)));
    }
    out.push_str(&dive_text(s));
    let surfaced = s.state == State::Surfaced;
    out.push_str(&position::summary_text(
        &s.position,
        s.touchdown.is_some(),
        surfaced,
    ));
    out.push_str(&beacons_text(s));
    if !s.alarms.is_empty() {
        out.push_str(&format!("\n  alarms: {}", s.alarms.join(", ")));
    }
    if let Some(d) = s.estimate.drag_scale {
        out.push_str(&format!(
            "\n  drag scale {d:.4} (live fit){}",
            s.calibrate_drag_scale.map_or(String::new(), |c| format!(
                ", {c} (lander calibrate on the accepted fixes)"
            ))
        ));
    }
    if let Some(why) = &s.release_refused {
        out.push_str(&format!("\n  release command not used: {why}"));
    }
    if let Some(why) = &s.calibrate_refused {
        out.push_str(&format!("\n  calibration refused: {why}"));
    }
    if dropped > 0 {
        out.push_str(&format!(
            "\n  {dropped} lines dropped (the feed outran the display)"
        ));
    }
    if errors > 0 {
        out.push_str(&format!(
            "\n  {errors} recording writes failed (disk full?)"
        ));
    }
    out
}
