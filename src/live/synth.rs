//! A synthetic USBL feed of one descent, for the shipped replay (`assets/live/`), the tests and
//! the benches. Pure and deterministic: the same [`Plan`] gives the same text on any machine.
//!
//! The lander follows the mission's own model at a true drag scale the mission does not know
//! ([`Plan::true_drag_scale`]; the sea trial's steady speed needed 0.556, DESIGN.md §2.2),
//! drifting with a uniform current; the ship drifts too and reports `$GPGGA`/`$HEHDT`. Each
//! fix is a north-up `$PSIMSSB` relative to the ship with Gaussian noise of
//! [`super::track::noise_floor_m`] in depth and position, and the feed carries what a real one
//! does: multipath outliers, status-V fixes, no-reply sentences with an error code, a corrupted
//! checksum and a line of garbage.

use rand::{Rng, SeedableRng};

pub mod sparse;
use rand_chacha::ChaCha8Rng;

use super::estimate::Nominal;
use super::sentence::with_checksum;
use super::track::{EARTH_RADIUS_M, noise_floor_m};
use crate::mission::Mission;

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// UTC time of the drop, s since midnight.
    pub drop_utc_s: f64,
    /// Seconds between fixes.
    pub fix_interval_s: f64,
    /// Seconds between the ship's position and heading sentences.
    pub ship_interval_s: f64,
    /// Drag scale the lander really has.
    pub true_drag_scale: f64,
    /// Time on the seabed after the landing, s.
    pub seabed_s: f64,
    /// Current toward the east and north, m/s.
    pub current_m_s: (f64, f64),
    /// Ship drift toward the east and north, m/s.
    pub ship_m_s: (f64, f64),
    /// Ship position at the drop, degrees (latitude, longitude).
    pub ship_start_deg: (f64, f64),
    /// Every n-th fix is a multipath outlier (0: none).
    pub outlier_every: usize,
    /// Random seed.
    pub seed: u64,
}

impl Plan {
    /// The shipped replay: the sea-trial design at its site, dropped at 23:20 UTC so the dive
    /// crosses midnight, a fix every 10 s.
    pub fn shipped() -> Self {
        Plan {
            drop_utc_s: 23.0 * 3600.0 + 20.0 * 60.0,
            fix_interval_s: 10.0,
            ship_interval_s: 10.0,
            true_drag_scale: 0.556,
            seabed_s: 600.0,
            current_m_s: (0.04, 0.03),
            ship_m_s: (-0.05, 0.1),
            ship_start_deg: (16.96, 134.84),
            outlier_every: 53,
            seed: 2021,
        }
    }

    /// The speed case: a three-hour descent with a fix and ship sentences every second.
    pub fn three_hours() -> Self {
        Plan {
            fix_interval_s: 1.0,
            ship_interval_s: 1.0,
            true_drag_scale: 1.35,
            seabed_s: 300.0,
            outlier_every: 211,
            ..Plan::shipped()
        }
    }
}

/// `hhmmss.ss` of a UTC time, s (wrapping at midnight).
fn hhmmss(t_s: f64) -> String {
    let centi = (t_s.rem_euclid(86_400.0) * 100.0).round() as u64 % 8_640_000;
    let s = centi / 100;
    format!(
        "{:02}{:02}{:02}.{:02}",
        s / 3600,
        s / 60 % 60,
        s % 60,
        centi % 100
    )
}

/// `DDMM.MMMMM,H` of a coordinate.
fn deg_min(value: f64, positive: char, negative: char, width: usize) -> String {
    let h = if value >= 0.0 { positive } else { negative };
    let v = value.abs();
    let d = v.floor();
    let m = (v - d) * 60.0;
    format!("{:0width$}{:08.5},{h}", d as u32, m, width = width)
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
    let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The feed of `plan` for the design of `mission` at its site depth; an error in words when the
/// design does not land.
pub fn feed(mission: &Mission, plan: &Plan) -> Result<String, String> {
    let nominal = Nominal::new(mission, &mission.design, mission.site.depth_m)?;
    let k = (nominal.drag_scale / plan.true_drag_scale).sqrt();
    let landing_s = nominal.landing_s / k;
    let end_s = landing_s + plan.seabed_s;
    let mut rng = ChaCha8Rng::seed_from_u64(plan.seed);
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line("# lander synthetic USBL feed (src/live/synth.rs); see assets/live/README.md".into());
    let (lat0, lon0) = plan.ship_start_deg;
    let ship_at = |t: f64| {
        let east = plan.ship_m_s.0 * t;
        let north = plan.ship_m_s.1 * t;
        (east, north)
    };
    let to_deg = |east: f64, north: f64| {
        (
            lat0 + (north / EARTH_RADIUS_M).to_degrees(),
            lon0 + (east / (EARTH_RADIUS_M * lat0.to_radians().cos())).to_degrees(),
        )
    };
    // Ship sentences from a little before the drop.
    let start = -plan.fix_interval_s.max(plan.ship_interval_s) * 2.0;
    let step = plan.fix_interval_s.min(plan.ship_interval_s);
    let n = ((end_s - start) / step).ceil() as usize;
    let ship_every = (plan.ship_interval_s / step).round().max(1.0) as usize;
    let fix_every = (plan.fix_interval_s / step).round().max(1.0) as usize;
    let mut fixes = 0usize;
    for i in 0..=n {
        let t = start + i as f64 * step;
        let utc = hhmmss(plan.drop_utc_s + t);
        let (se, sn) = ship_at(t.max(start));
        if i.is_multiple_of(ship_every) {
            let (lat, lon) = to_deg(se, sn);
            line(with_checksum(&format!(
                "GPGGA,{utc},{},{},1,12,0.8,8.0,M,0.0,M,,",
                deg_min(lat, 'N', 'S', 2),
                deg_min(lon, 'E', 'W', 3)
            )));
            let heading = 26.6 + 2.0 * normal(&mut rng);
            line(with_checksum(&format!(
                "HEHDT,{:.1},T",
                heading.rem_euclid(360.0)
            )));
        }
        // The transponder is heard from the release on (the first fix starts the dive).
        if !i.is_multiple_of(fix_every) || t < 0.0 {
            continue;
        }
        fixes += 1;
        let tt = t.clamp(0.0, landing_s);
        let depth = nominal.at(k * tt).0;
        let (le, ln) = (plan.current_m_s.0 * tt, plan.current_m_s.1 * tt);
        let sigma = noise_floor_m(depth);
        let mut z = depth + sigma * normal(&mut rng);
        let mut x = le - se + sigma * normal(&mut rng);
        let y = ln - sn + sigma * normal(&mut rng);
        let roll = rng.next_u64() % 1000;
        if plan.outlier_every > 0 && fixes.is_multiple_of(plan.outlier_every) {
            // Multipath: a longer path, deeper and farther out.
            z += 250.0 + 0.05 * depth;
            x += 150.0;
        }
        if roll < 4 {
            line(with_checksum(&format!(
                "PSIMSSB,{utc},B01,V,,C,N,M,,,,,N,,"
            )));
            continue;
        }
        if roll < 8 {
            line(with_checksum(&format!(
                "PSIMSSB,{utc},B01,A,NRy,C,N,F,0.000,0.000,0.000,20.000,T,0.003731,"
            )));
            continue;
        }
        let sentence = with_checksum(&format!(
            "PSIMSSB,{utc},B01,A,,C,N,M,{x:.2},{y:.2},{:.2},{:.2},N,,",
            z.max(0.0),
            sigma
        ));
        if roll == 9 {
            // A corrupted byte on the link: the checksum no longer matches.
            line(sentence.replacen(",B01,", ",B0!,", 1));
        } else if roll == 10 {
            line("\u{1b}[?25l garbage on the line".into());
        } else {
            line(sentence);
        }
    }
    Ok(out)
}

/// The lander's true descent: depth against time at time scale `k`, with a net weight that
/// changes linearly with depth by `weight_change` (relative, at the seabed), so the speed at
/// depth `z` is the nominal's times `k·√(1 + weight_change·z/H)` (speed ∝ √weight).
#[derive(Debug, Clone)]
pub struct TrueDescent {
    /// Time to reach `i` m, s.
    time_s: Vec<f64>,
    /// Landing time, s.
    pub landing_s: f64,
    /// Seabed, m.
    pub seabed_m: f64,
}

impl TrueDescent {
    /// The truth for `nominal` at time scale `k` and `weight_change`.
    pub fn new(nominal: &Nominal, k: f64, weight_change: f64) -> Self {
        let table = super::nominal::DepthTable::new(nominal);
        let h = nominal.seabed_m;
        let n = h.ceil() as usize;
        let mut time = Vec::with_capacity(n + 1);
        let mut t = 0.0;
        let mut last_a = 0.0;
        time.push(0.0);
        for i in 1..=n {
            let z = (i as f64).min(h);
            let a = table.at(z).0;
            let u = (z - 0.5) / h;
            t += (a - last_a) / (k * (1.0 + weight_change * u).max(0.05).sqrt());
            last_a = a;
            time.push(t);
        }
        TrueDescent {
            landing_s: t,
            time_s: time,
            seabed_m: h,
        }
    }

    /// Depth at `t_s` since the drop, m.
    pub fn depth_m(&self, t_s: f64) -> f64 {
        if t_s <= 0.0 {
            return 0.0;
        }
        let i = self.time_s.partition_point(|t| *t < t_s);
        if i >= self.time_s.len() {
            return self.seabed_m;
        }
        let (t0, t1) = (self.time_s[i - 1], self.time_s[i]);
        let u = if t1 > t0 { (t_s - t0) / (t1 - t0) } else { 1.0 };
        ((i - 1) as f64 + u).min(self.seabed_m)
    }
}

/// A second transponder in the water: a CTD rosette's beacon doing yo-yos near the ship.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rosette {
    /// Its beacon id.
    pub beacon: &'static str,
    /// Offset from the ship, m east.
    pub east_m: f64,
    /// Deepest point of each yo-yo, m.
    pub max_depth_m: f64,
    /// Winch speed, m/s.
    pub speed_m_s: f64,
    /// When it goes in, s after the lander's drop.
    pub start_s: f64,
}

impl Rosette {
    /// Depth at `t_s` after the lander's drop, m (`None` before it goes in).
    fn depth_m(&self, t_s: f64) -> Option<f64> {
        let t = t_s - self.start_s;
        if t < 0.0 {
            return None;
        }
        let period = 2.0 * self.max_depth_m / self.speed_m_s;
        let phase = t.rem_euclid(period) * self.speed_m_s;
        Some(if phase <= self.max_depth_m {
            phase
        } else {
            2.0 * self.max_depth_m - phase
        })
    }
}

/// What to generate for a whole dive: descent, bottom, release, ascent, surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivePlan {
    /// The descent's feed settings (drop, intervals, true drag, current, ship, noise, seed).
    pub base: Plan,
    /// The lander's beacon id.
    pub beacon: &'static str,
    /// Net weight change at the seabed, relative (0: none).
    pub weight_change: f64,
    /// Time on the seabed before the release command, s.
    pub bottom_s: f64,
    /// From the command to the lift-off, s.
    pub release_delay_s: f64,
    /// Whether the release drops the weight.
    pub release_fires: bool,
    /// The true ascent speed over the mission's.
    pub true_ascent_scale: f64,
    /// Time at the surface after surfacing (or on the seabed after a failed command), s.
    pub after_s: f64,
    /// A second beacon, if any.
    pub rosette: Option<Rosette>,
}

impl DivePlan {
    /// The shipped whole dive: the sea-trial descent, 40 min on the bottom, the release, the
    /// ascent a little slower than planned, 5 min at the surface, and a CTD rosette's beacon
    /// doing yo-yos 300 m east of the ship. A fix of each beacon every 20 s.
    pub fn shipped() -> Self {
        DivePlan {
            base: Plan {
                fix_interval_s: 20.0,
                ship_interval_s: 20.0,
                outlier_every: 61,
                seed: 2022,
                ..Plan::shipped()
            },
            beacon: "B01",
            weight_change: 0.0,
            bottom_s: 2400.0,
            release_delay_s: 90.0,
            release_fires: true,
            true_ascent_scale: 0.93,
            after_s: 300.0,
            rosette: Some(Rosette {
                beacon: "B07",
                east_m: 300.0,
                max_depth_m: 1500.0,
                speed_m_s: 1.0,
                start_s: 1200.0,
            }),
        }
    }

    /// The same dive with a release that never fires (40 min watched after the command), one
    /// beacon.
    pub fn no_release() -> Self {
        DivePlan {
            release_fires: false,
            after_s: 2400.0,
            rosette: None,
            base: Plan {
                seed: 2023,
                ..DivePlan::shipped().base
            },
            ..DivePlan::shipped()
        }
    }

    /// The speed case: four hours with two beacons, each heard every 2 s, ship sentences every
    /// 2 s (about 28 000 lines).
    pub fn four_hours() -> Self {
        DivePlan {
            base: Plan {
                fix_interval_s: 2.0,
                ship_interval_s: 2.0,
                true_drag_scale: 0.556,
                outlier_every: 211,
                seed: 4,
                ..Plan::shipped()
            },
            bottom_s: 3600.0,
            after_s: 60.0,
            ..DivePlan::shipped()
        }
    }

    /// The moments of the dive, s since the drop.
    pub fn timeline(&self, mission: &Mission) -> Result<Timeline, String> {
        let nominal = Nominal::new(mission, &mission.design, mission.site.depth_m)?;
        let ascent =
            super::nominal::NominalAscent::new(mission, &mission.design, mission.site.depth_m)?;
        let k = (nominal.drag_scale / self.base.true_drag_scale).sqrt();
        let descent = TrueDescent::new(&nominal, k, self.weight_change);
        let landing_s = descent.landing_s;
        let release_cmd_s = landing_s + self.bottom_s;
        let liftoff_s = self
            .release_fires
            .then_some(release_cmd_s + self.release_delay_s);
        let surfacing_s = liftoff_s.map(|l| l + ascent.surface_s / self.true_ascent_scale);
        let end_s = surfacing_s.unwrap_or(release_cmd_s) + self.after_s;
        Ok(Timeline {
            landing_s,
            release_cmd_s,
            liftoff_s,
            surfacing_s,
            end_s,
            descent,
            ascent,
        })
    }
}

/// The true moments of a generated dive, s since the drop, and its motion.
#[derive(Debug, Clone)]
pub struct Timeline {
    /// Landing.
    pub landing_s: f64,
    /// Release command.
    pub release_cmd_s: f64,
    /// Lift-off (`None`: the release never fires).
    pub liftoff_s: Option<f64>,
    /// Surfacing.
    pub surfacing_s: Option<f64>,
    /// End of the feed.
    pub end_s: f64,
    descent: TrueDescent,
    ascent: super::nominal::NominalAscent,
}

impl Timeline {
    /// The lander's true depth at `t_s`, m, for a true ascent scale `ka`.
    pub fn depth_m(&self, t_s: f64, ka: f64) -> f64 {
        match self.liftoff_s {
            Some(l) if t_s > l => {
                (self.descent.seabed_m - self.ascent.at(ka * (t_s - l)).0).max(0.0)
            }
            _ => self.descent.depth_m(t_s),
        }
    }

    /// Time the lander spends moving through the water up to `t_s` (drift applies then), s.
    fn moving_s(&self, t_s: f64) -> f64 {
        let t = t_s.max(0.0);
        let down = t.min(self.landing_s);
        let up = self.liftoff_s.map_or(0.0, |l| (t - l).max(0.0));
        down + up
    }
}

/// `YYYY-MM-DD` of the generated dive's day `day` (0 the drop's), from 2021-01-14.
fn date(day: i64) -> String {
    format!("2021-01-{:02}", 14 + day.clamp(-13, 17))
}

/// The whole dive's USBL feed (`$PSIMSSB` fixes of the lander and the rosette, the ship's
/// `$GPGGA` and `$HEHDT`).
pub fn whole_dive(mission: &Mission, plan: &DivePlan) -> Result<String, String> {
    let tl = plan.timeline(mission)?;
    let p = &plan.base;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let mut out = String::new();
    out.push_str(
        "# lander synthetic whole-dive USBL feed (src/live/synth.rs); see assets/live/README.md\n",
    );
    let (lat0, lon0) = p.ship_start_deg;
    let step = p.fix_interval_s.min(p.ship_interval_s);
    let start = -2.0 * step;
    let n = ((tl.end_s - start) / step).ceil() as usize;
    let ship_every = (p.ship_interval_s / step).round().max(1.0) as usize;
    let fix_every = (p.fix_interval_s / step).round().max(1.0) as usize;
    let mut fixes = 0usize;
    for i in 0..=n {
        let t = start + i as f64 * step;
        let utc = hhmmss(p.drop_utc_s + t);
        let (se, sn) = (p.ship_m_s.0 * t, p.ship_m_s.1 * t);
        if i.is_multiple_of(ship_every) {
            let lat = lat0 + (sn / EARTH_RADIUS_M).to_degrees();
            let lon = lon0 + (se / (EARTH_RADIUS_M * lat0.to_radians().cos())).to_degrees();
            out.push_str(&with_checksum(&format!(
                "GPGGA,{utc},{},{},1,12,0.8,8.0,M,0.0,M,,",
                deg_min(lat, 'N', 'S', 2),
                deg_min(lon, 'E', 'W', 3)
            )));
            out.push('\n');
            let heading = 26.6 + 2.0 * normal(&mut rng);
            out.push_str(&with_checksum(&format!(
                "HEHDT,{:.1},T",
                heading.rem_euclid(360.0)
            )));
            out.push('\n');
        }
        if !i.is_multiple_of(fix_every) || t < 0.0 {
            continue;
        }
        fixes += 1;
        let depth = tl.depth_m(t, plan.true_ascent_scale);
        let moving = tl.moving_s(t);
        let (le, ln) = (p.current_m_s.0 * moving, p.current_m_s.1 * moving);
        let sigma = noise_floor_m(depth);
        let mut z = depth + sigma * normal(&mut rng);
        let mut x = le - se + sigma * normal(&mut rng);
        let y = ln - sn + sigma * normal(&mut rng);
        if p.outlier_every > 0 && fixes.is_multiple_of(p.outlier_every) {
            z += 250.0 + 0.05 * depth;
            x += 150.0;
        }
        let roll = rng.next_u64() % 1000;
        if roll < 5 {
            out.push_str(&with_checksum(&format!(
                "PSIMSSB,{utc},{},A,NRy,C,N,F,0.000,0.000,0.000,20.000,T,0.003731,",
                plan.beacon
            )));
        } else {
            out.push_str(&with_checksum(&format!(
                "PSIMSSB,{utc},{},A,,C,N,M,{x:.2},{y:.2},{:.2},{sigma:.2},N,,",
                plan.beacon,
                z.max(0.0)
            )));
        }
        out.push('\n');
        if let Some(r) = plan.rosette
            && let Some(rz) = r.depth_m(t)
        {
            let s = noise_floor_m(rz);
            out.push_str(&with_checksum(&format!(
                "PSIMSSB,{utc},{},A,,C,N,M,{:.2},{:.2},{:.2},{s:.2},N,,",
                r.beacon,
                r.east_m + s * normal(&mut rng),
                s * normal(&mut rng),
                (rz + s * normal(&mut rng)).max(0.0)
            )));
            out.push('\n');
        }
    }
    Ok(out)
}

/// The whole dive as a deck box hears it: range replies every 20 s (the lander's release on
/// 12 kHz, now and then the rosette's on 11.5 kHz), with no-replies and late multipath
/// replies, and the ship's `$GPGGA` every 10 s in a second file. Two-way travel times at
/// `sound_speed_m_s` and `turn_time_s`.
pub fn whole_dive_ranges(
    mission: &Mission,
    plan: &DivePlan,
    sound_speed_m_s: f64,
    turn_time_s: f64,
) -> Result<(String, String), String> {
    let tl = plan.timeline(mission)?;
    let p = &plan.base;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed ^ 0x5eed);
    let (mut deck, mut gga) = (String::new(), String::new());
    let (lat0, lon0) = p.ship_start_deg;
    let ping_s = 20.0;
    let n = (tl.end_s / 10.0).ceil() as usize;
    let mut pings = 0usize;
    for i in 0..=n {
        let t = i as f64 * 10.0 - 20.0;
        let tod = p.drop_utc_s + t;
        let (se, sn) = (p.ship_m_s.0 * t, p.ship_m_s.1 * t);
        let lat = lat0 + (sn / EARTH_RADIUS_M).to_degrees();
        let lon = lon0 + (se / (EARTH_RADIUS_M * lat0.to_radians().cos())).to_degrees();
        gga.push_str(&with_checksum(&format!(
            "GPGGA,{},{},{},1,12,0.8,8.0,M,0.0,M,,",
            hhmmss(tod),
            deg_min(lat, 'N', 'S', 2),
            deg_min(lon, 'E', 'W', 3)
        )));
        gga.push('\n');
        if t < 0.0 || (t / ping_s).fract().abs() > 1e-9 {
            continue;
        }
        pings += 1;
        // The logger's stamp comes a little after the ping.
        let stamp_tod = tod + 0.25;
        let day = (stamp_tod / 86_400.0).floor() as i64;
        let c = (stamp_tod.rem_euclid(86_400.0) * 1e6).round() as u64;
        let stamp = format!(
            "{} {:02}:{:02}:{:02}.{:06}",
            date(day),
            c / 3_600_000_000,
            c / 60_000_000 % 60,
            c / 1_000_000 % 60,
            c % 1_000_000
        );
        let moving = tl.moving_s(t);
        let (le, ln) = (p.current_m_s.0 * moving, p.current_m_s.1 * moving);
        let depth = tl.depth_m(t, plan.true_ascent_scale);
        let slant = (depth * depth + (le - se).powi(2) + (ln - sn).powi(2)).sqrt();
        let mut two_way = 2.0 * slant / sound_speed_m_s + turn_time_s + 0.002 * normal(&mut rng);
        let roll = rng.next_u64() % 100;
        let time = if roll < 3 {
            "--.---".to_string()
        } else {
            if pings.is_multiple_of(37) {
                two_way += 0.3 + 0.5 * (rng.next_u64() % 100) as f64 / 100.0;
            }
            format!("{two_way:.4}")
        };
        deck.push_str(&format!(
            "{stamp} RNG: TX = 12.00 RX = 12.00 TIME = {time}\n"
        ));
        if let Some(r) = plan.rosette
            && let Some(rz) = r.depth_m(t)
            && pings.is_multiple_of(5)
        {
            let rs = (rz * rz + r.east_m * r.east_m).sqrt();
            let tw = 2.0 * rs / sound_speed_m_s + turn_time_s + 0.002 * normal(&mut rng);
            deck.push_str(&format!(
                "{stamp} RNG: TX = 12.00 RX = 11.50 TIME = {tw:.4}\n"
            ));
        }
    }
    Ok((deck, gga))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinates_and_times_format_like_nmea() {
        assert_eq!(hhmmss(36912.25), "101512.25");
        assert_eq!(hhmmss(86_400.0 + 1.0), "000001.00");
        assert_eq!(deg_min(16.96, 'N', 'S', 2), "1657.60000,N");
        assert_eq!(deg_min(-134.84, 'E', 'W', 3), "13450.40000,W");
    }
}
