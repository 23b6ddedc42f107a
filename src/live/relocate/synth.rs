//! Synthetic ranging dives for the tests and the shipped example: a whole dive (the
//! mission's descent at a drag it does not know, the seabed, the release, the ascent) as a
//! deck box hears it, with the ship steaming the relocation survey ([`crate::ranging::plan`]:
//! circle and radial legs) round the drop point while the lander is on the seabed. One text
//! of `RNG:` replies, the ship's `$GPGGA` and the operator's release line, merged by time, with
//! what a real feed has: timing noise, GPS noise, no-replies, late multipath replies, the
//! release's turn-around time, the ship moving during each travel time, and silence once the
//! rising lander's transducer is near the surface. Pure and deterministic (ChaCha8).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geo::LatLon;
use crate::live::sentence::{OperatorEvent, with_checksum};
use crate::live::synth::{DivePlan, Timeline};
use crate::mission::Mission;

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct RangingDive {
    /// The dive's moments (descent drag, release, ascent speed; its `bottom_s` is stretched to
    /// cover the survey) and the drop's UTC time.
    pub dive: DivePlan,
    /// Where the lander is dropped (the ship's position then).
    pub drop: LatLon,
    /// The true current, east and north, m/s (uniform with depth).
    pub current_m_s: (f64, f64),
    /// The current the mission is told, over the true one.
    pub mission_current_ratio: f64,
    /// The ship's drift while waiting, east and north, m/s.
    pub ship_drift_m_s: (f64, f64),
    /// The ship's speed on the survey, m/s.
    pub ship_speed_m_s: f64,
    /// Time on the seabed before the survey starts, s.
    pub survey_after_landing_s: f64,
    /// Seconds between interrogations.
    pub ping_interval_s: f64,
    /// Seconds between GGA fixes.
    pub gga_interval_s: f64,
    /// Timing noise (1 σ), ms.
    pub twtt_noise_ms: f64,
    /// GPS noise (1 σ) per axis, m.
    pub gps_noise_m: f64,
    /// Fraction of interrogations without a reply.
    pub no_reply_fraction: f64,
    /// Fraction of replies arriving late by a multipath (20–600 ms).
    pub multipath_fraction: f64,
    /// The release's turn-around time, ms.
    pub tat_ms: f64,
    /// The true mean sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// On the way up the release answers only below this depth, m (at the surface its
    /// transducer lies in the surface layer, out of the ship's reach).
    pub silent_above_m: f64,
    /// The feed starts this long after the drop, s (a view started late; negative: before).
    pub feed_from_s: f64,
    /// Random seed.
    pub seed: u64,
}

impl RangingDive {
    /// The shipped example: the sea-trial design at its site, dropped at 21:00 UTC, a ping every
    /// 30 s, GGA every 2 s, 1.5 ms timing noise, 2 m GPS noise, 8 % no replies, 3 % multipath,
    /// 13 ms TAT, a true current of 5 cm/s toward the north-east that the mission puts 10 %
    /// weaker, the survey at 8 kn starting 10 min after the landing.
    pub fn example() -> Self {
        let mut dive = DivePlan::shipped();
        dive.base.drop_utc_s = 21.0 * 3600.0;
        dive.rosette = None;
        RangingDive {
            dive,
            drop: LatLon {
                latitude_deg: 16.96,
                longitude_deg: 134.84,
            },
            current_m_s: (0.035, 0.035),
            mission_current_ratio: 0.9,
            ship_drift_m_s: (-0.05, 0.1),
            ship_speed_m_s: 4.1,
            survey_after_landing_s: 600.0,
            ping_interval_s: 30.0,
            gga_interval_s: 2.0,
            twtt_noise_ms: 1.5,
            gps_noise_m: 2.0,
            no_reply_fraction: 0.08,
            multipath_fraction: 0.03,
            tat_ms: 13.0,
            sound_speed_m_s: 1507.0,
            silent_above_m: 15.0,
            feed_from_s: 0.0,
            seed: 2024,
        }
    }

    /// The mission to track this dive with: `base` with a uniform current profile of the
    /// current it is told.
    pub fn mission(&self, base: &Mission) -> Mission {
        let mut m = base.clone();
        let (e, n) = self.current_m_s;
        let speed = e.hypot(n) * self.mission_current_ratio;
        let toward = crate::geo::azimuth_deg(e, n);
        let bottom = (m.site.depth_m + 500.0).max(1000.0);
        m.current.depth_m = vec![0.0, bottom];
        m.current.speed_m_s = vec![speed, speed];
        m.current.toward_deg = vec![toward, toward];
        m
    }
}

/// What really happened, for the tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Truth {
    /// The drop's UTC time of day, s.
    pub drop_utc_s: f64,
    /// Landing, s since the drop.
    pub landing_s: f64,
    /// Where it landed.
    pub landing: LatLon,
    /// Its depth below the transducer, m.
    pub depth_m: f64,
    /// Lift-off, s since the drop.
    pub liftoff_s: f64,
    /// Surfacing, s since the drop.
    pub surfacing_s: f64,
    /// Where it surfaced.
    pub surface: LatLon,
}

/// A generated feed and its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct RangingFeed {
    /// The lines, merged by time.
    pub text: String,
    /// What happened.
    pub truth: Truth,
    /// The mission to track it with ([`RangingDive::mission`]).
    pub mission: Mission,
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
    let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A uniform deviate in [0, 1).
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// `DDMM.MMMMM,H` of a coordinate.
fn deg_min(value: f64, positive: char, negative: char, width: usize) -> String {
    let h = if value >= 0.0 { positive } else { negative };
    let total = (value.abs() * 60.0 * 1e5).round() / 1e5;
    let d = (total / 60.0).floor();
    format!("{:0width$}{:08.5},{h}", d as u32, total - 60.0 * d)
}

/// `hhmmss.ss` of a UTC time, s.
fn hhmmss(t_s: f64) -> String {
    let c = (t_s.rem_euclid(86_400.0) * 100.0).round() as u64 % 8_640_000;
    format!(
        "{:02}{:02}{:02}.{:02}",
        c / 360_000,
        c / 6000 % 60,
        c / 100 % 60,
        c % 100
    )
}

/// The logger's stamp of a UTC time (days counted from 2026-04-20), s.
fn stamp(t_s: f64) -> String {
    let day = (t_s / 86_400.0).floor() as i64;
    let c = (t_s.rem_euclid(86_400.0) * 1e6).round() as u64;
    format!(
        "2026-04-{:02} {:02}:{:02}:{:02}.{:06}",
        20 + day.clamp(-19, 10),
        c / 3_600_000_000,
        c / 60_000_000 % 60,
        c / 1_000_000 % 60,
        c % 1_000_000
    )
}

/// The ship's path: drifting at the drop point, then (from `start_s`) the survey at `speed`,
/// then back at the drop point, drifting.
struct ShipPath {
    drift: (f64, f64),
    start_s: f64,
    speed: f64,
    legs: Vec<(f64, f64)>,
    end_s: f64,
}

impl ShipPath {
    fn new(spec: &RangingDive, depth_m: f64, start_s: f64) -> Self {
        let drift = spec.ship_drift_m_s;
        let from = (drift.0 * start_s, drift.1 * start_s);
        let plan = crate::ranging::plan::plan(spec.drop, depth_m);
        let mut legs = vec![from];
        legs.extend(plan.points.iter().map(|p| (p.east_m, p.north_m)));
        legs.push((0.0, 0.0));
        let len: f64 = legs
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .sum();
        let speed = spec.ship_speed_m_s.max(0.5);
        ShipPath {
            drift,
            start_s,
            speed,
            legs,
            end_s: start_s + len / speed,
        }
    }

    /// East and north of the drop point at `t_s` since the drop, m.
    fn at(&self, t_s: f64) -> (f64, f64) {
        if t_s <= self.start_s {
            return (self.drift.0 * t_s, self.drift.1 * t_s);
        }
        if t_s >= self.end_s {
            let d = t_s - self.end_s;
            return (self.drift.0 * d, self.drift.1 * d);
        }
        let mut left = (t_s - self.start_s) * self.speed;
        for w in self.legs.windows(2) {
            let len = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            if left <= len && len > 0.0 {
                let f = left / len;
                return (
                    w[0].0 + f * (w[1].0 - w[0].0),
                    w[0].1 + f * (w[1].1 - w[0].1),
                );
            }
            left -= len;
        }
        (0.0, 0.0)
    }
}

/// The lander east, north and depth at `t_s` since the drop, m.
fn lander_at(tl: &Timeline, spec: &RangingDive, t_s: f64) -> (f64, f64, f64) {
    let t = t_s.max(0.0);
    let up = tl.liftoff_s.map_or(0.0, |l| (t - l).max(0.0));
    let moving = t.min(tl.landing_s) + up;
    let (ce, cn) = spec.current_m_s;
    let z = tl.depth_m(t, spec.dive.true_ascent_scale);
    (ce * moving, cn * moving, z)
}

/// Generates the feed of `spec` for the design of `base` at its site depth; an error in words
/// when the design does not land or does not rise.
pub fn generate(base: &Mission, spec: &RangingDive) -> Result<RangingFeed, String> {
    let mission = spec.mission(base);
    let mut plan = spec.dive;
    let first = plan.timeline(&mission)?;
    let depth = mission.site.depth_m;
    let path = ShipPath::new(spec, depth, first.landing_s + spec.survey_after_landing_s);
    plan.bottom_s = path.end_s - first.landing_s + 300.0;
    let tl = plan.timeline(&mission)?;
    let (Some(liftoff_s), Some(surfacing_s)) = (tl.liftoff_s, tl.surfacing_s) else {
        return Err("the dive's release never fires: no ascent to range".into());
    };
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let drop_utc = plan.base.drop_utc_s;
    let mut lines: Vec<(f64, String)> = Vec::new();
    let start = spec.feed_from_s;
    let n_gga = ((tl.end_s - start) / spec.gga_interval_s.max(0.5)).ceil() as usize;
    for i in 0..=n_gga {
        let t = start + i as f64 * spec.gga_interval_s;
        let (e, n) = path.at(t);
        let p = spec.drop.offset_m(
            e + spec.gps_noise_m * normal(&mut rng),
            n + spec.gps_noise_m * normal(&mut rng),
        );
        let gga = with_checksum(&format!(
            "GPGGA,{},{},{},1,12,0.8,8.0,M,0.0,M,,",
            hhmmss(drop_utc + t),
            deg_min(p.latitude_deg, 'N', 'S', 2),
            deg_min(p.longitude_deg, 'E', 'W', 3)
        ));
        lines.push((drop_utc + t, gga));
    }
    let n_ping = ((tl.end_s - start) / spec.ping_interval_s.max(1.0)).ceil() as usize;
    for i in 0..=n_ping {
        let t = (start / spec.ping_interval_s).ceil() * spec.ping_interval_s
            + i as f64 * spec.ping_interval_s;
        if t > tl.end_s {
            break;
        }
        let (le, ln, z) = lander_at(&tl, spec, t);
        let dist = |(e, n): (f64, f64)| ((e - le).powi(2) + (n - ln).powi(2) + z * z).sqrt();
        let out = dist(path.at(t));
        let mut twtt = 2.0 * out / spec.sound_speed_m_s;
        for _ in 0..3 {
            twtt = (out + dist(path.at(t + twtt))) / spec.sound_speed_m_s;
        }
        twtt += spec.tat_ms / 1000.0 + spec.twtt_noise_ms / 1000.0 * normal(&mut rng);
        let rising = tl.liftoff_s.is_some_and(|l| t > l);
        let heard = !rising || z >= spec.silent_above_m;
        let replies = heard && uniform(&mut rng) >= spec.no_reply_fraction;
        if uniform(&mut rng) < spec.multipath_fraction {
            twtt += 0.02 + 0.58 * uniform(&mut rng);
        }
        let (at, time) = if replies {
            (drop_utc + t + twtt, format!("{twtt:.4}"))
        } else {
            (drop_utc + t + 0.5, "--.---".to_string())
        };
        lines.push((
            at,
            format!("{} RNG: TX = 12.00 RX = 12.00 TIME = {time}", stamp(at)),
        ));
    }
    let release = drop_utc + tl.release_cmd_s;
    if tl.release_cmd_s >= start {
        lines.push((release, OperatorEvent::Release(release).line()));
    }
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut text = String::new();
    for (_, l) in lines {
        text.push_str(&l);
        text.push('\n');
    }
    let (le, ln, _) = lander_at(&tl, spec, tl.landing_s);
    let (se, sn, _) = lander_at(&tl, spec, surfacing_s);
    Ok(RangingFeed {
        text,
        truth: Truth {
            drop_utc_s: drop_utc,
            landing_s: tl.landing_s,
            landing: spec.drop.offset_m(le, ln),
            depth_m: depth,
            liftoff_s,
            surfacing_s,
            surface: spec.drop.offset_m(se, sn),
        },
        mission,
    })
}
