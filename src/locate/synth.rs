//! Synthetic relocation surveys with the noise a real one has, for the shipped examples, the
//! tests and the benches: the ship steams a pattern (the [`super::plan`] circle and radial legs
//! round the drop point, a straight line, or an arc on one side) while the deck box pings a
//! lander that drifted from the drop point; the replies carry Gaussian timing noise, gaps (no
//! reply), late multipath arrivals and the release's turn-around time, the GPS its own noise,
//! and the ship moves during each travel time. Written in the SIO and WHOI layouts and as the
//! program's own `RNG:` + `$GPGGA` recording. Pure and deterministic: a spec gives the same text
//! on every machine (ChaCha8).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geo::LatLon;
use crate::live::sentence::with_checksum;

/// The track the ship steams, relative to the drop point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pattern {
    /// The survey plan for the depth ([`super::plan::plan`]): circle, then radial legs.
    Plan,
    /// A straight line of `length_m` through the point `offset_m` east of the drop, heading north.
    Line {
        /// Length, m.
        length_m: f64,
        /// East of the drop point, m.
        offset_m: f64,
    },
    /// A quarter circle of the plan's radius on the north-east side only.
    OneSide,
}

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveySpec {
    /// Site name written in the header.
    pub station: String,
    /// The drop point (the frame's origin).
    pub drop: LatLon,
    /// Where the lander really is, east and north of the drop point, m.
    pub lander_en_m: (f64, f64),
    /// Its real depth, m.
    pub depth_m: f64,
    /// The real mean sound speed, m/s.
    pub sound_speed_m_s: f64,
    /// The release's turn-around time, ms.
    pub tat_ms: f64,
    /// The ship's track.
    pub pattern: Pattern,
    /// Ship speed, m/s.
    pub ship_speed_m_s: f64,
    /// Seconds between interrogations (whole seconds).
    pub ping_interval_s: u32,
    /// UTC time of day of the first interrogation, whole seconds.
    pub start_utc_s: u32,
    /// Timing noise (1 σ), ms.
    pub twtt_noise_ms: f64,
    /// GPS noise (1 σ) per axis, m.
    pub gps_noise_m: f64,
    /// Fraction of interrogations without a reply.
    pub no_reply_fraction: f64,
    /// Fraction of replies arriving late by a multipath (20–600 ms).
    pub multipath_fraction: f64,
    /// Random seed.
    pub seed: u64,
}

impl SurveySpec {
    /// A survey at 4800 m like the ones in OBSrange's examples: the plan's circle and legs at
    /// 8 kn, a ping every 40 s, 1.5 ms timing noise, 2 m GPS noise, 12 % no replies, 4 %
    /// multipath; the lander 290 m west and 170 m south of the drop point, 13 ms TAT.
    pub fn example() -> Self {
        SurveySpec {
            station: "SYN01".into(),
            drop: LatLon {
                latitude_deg: -6.29,
                longitude_deg: -131.9,
            },
            lander_en_m: (-290.0, -170.0),
            depth_m: 4750.0,
            sound_speed_m_s: 1506.0,
            tat_ms: 13.0,
            pattern: Pattern::Plan,
            ship_speed_m_s: 4.1,
            ping_interval_s: 40,
            start_utc_s: 21 * 3600 + 16 * 60,
            twtt_noise_ms: 1.5,
            gps_noise_m: 2.0,
            no_reply_fraction: 0.12,
            multipath_fraction: 0.04,
            seed: 24,
        }
    }

    /// Where the lander really is.
    pub fn lander(&self) -> LatLon {
        self.drop.offset_m(self.lander_en_m.0, self.lander_en_m.1)
    }
}

/// One interrogation of a synthetic survey.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthPing {
    /// UTC time of day of the interrogation, whole seconds.
    pub sent_utc_s: u32,
    /// The ship's GPS fix at the interrogation (with its noise).
    pub ship: LatLon,
    /// Two-way travel time, s; `None` for no reply.
    pub twtt_s: Option<f64>,
}

/// A synthetic survey: its pings and the ship's GPS fixes once a second.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthetic {
    /// What it was made from.
    pub spec: SurveySpec,
    /// The interrogations.
    pub pings: Vec<SynthPing>,
    /// GPS fixes at every whole second from the first interrogation: (UTC s, position).
    pub gps: Vec<(u32, LatLon)>,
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

/// The ship's track, metres east and north of the drop point.
fn track(spec: &SurveySpec) -> Vec<(f64, f64)> {
    let r = super::plan::radius_m(spec.depth_m);
    match spec.pattern {
        Pattern::Plan => super::plan::plan(spec.drop, spec.depth_m)
            .points
            .iter()
            .map(|p| (p.east_m, p.north_m))
            .collect(),
        Pattern::Line { length_m, offset_m } => {
            vec![(offset_m, -length_m / 2.0), (offset_m, length_m / 2.0)]
        }
        Pattern::OneSide => (0..=9)
            .map(|k| {
                let a = (k as f64 * 10.0).to_radians();
                (r * a.sin(), r * a.cos())
            })
            .collect(),
    }
}

/// The point `s_m` along the polyline `track` (held at its end).
fn along(track: &[(f64, f64)], s_m: f64) -> (f64, f64) {
    let mut left = s_m.max(0.0);
    for w in track.windows(2) {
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
    track.last().copied().unwrap_or((0.0, 0.0))
}

/// Length of a polyline, m.
fn length_m(track: &[(f64, f64)]) -> f64 {
    track
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// Generates the survey of `spec`.
pub fn generate(spec: &SurveySpec) -> Synthetic {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let path = track(spec);
    let speed = spec.ship_speed_m_s.max(0.1);
    let duration_s = (length_m(&path) / speed).ceil().min(86_000.0) as u32;
    let ship_en = |t_s: f64| along(&path, t_s * speed);
    let gps: Vec<(u32, LatLon)> = (0..=duration_s + 20)
        .map(|k| {
            let (e, n) = ship_en(f64::from(k));
            let p = spec.drop.offset_m(
                e + spec.gps_noise_m * normal(&mut rng),
                n + spec.gps_noise_m * normal(&mut rng),
            );
            (spec.start_utc_s + k, p)
        })
        .collect();
    let (le, ln) = spec.lander_en_m;
    let dist =
        |(e, n): (f64, f64)| ((e - le).powi(2) + (n - ln).powi(2) + spec.depth_m.powi(2)).sqrt();
    let mut pings = Vec::new();
    let step = spec.ping_interval_s.max(1);
    for k in (0..=duration_s).step_by(step as usize) {
        let t0 = f64::from(k);
        let out = dist(ship_en(t0));
        // The reply comes back to where the ship is then: iterate on the travel time.
        let mut twtt = 2.0 * out / spec.sound_speed_m_s;
        for _ in 0..3 {
            twtt = (out + dist(ship_en(t0 + twtt))) / spec.sound_speed_m_s;
        }
        twtt += spec.tat_ms / 1000.0 + spec.twtt_noise_ms / 1000.0 * normal(&mut rng);
        let reply = uniform(&mut rng) >= spec.no_reply_fraction;
        if uniform(&mut rng) < spec.multipath_fraction {
            twtt += 0.02 + 0.58 * uniform(&mut rng);
        }
        pings.push(SynthPing {
            sent_utc_s: spec.start_utc_s + k,
            ship: gps[k as usize].1,
            twtt_s: reply.then_some(twtt),
        });
    }
    Synthetic {
        spec: spec.clone(),
        pings,
        gps,
    }
}

/// Whole degrees and minutes to `decimals` places of `|value|`, rounded once (carrying 60').
fn deg_minutes(value: f64, decimals: i32) -> (u64, f64) {
    let scale = 10f64.powi(decimals);
    let total = (value.abs() * 60.0 * scale).round();
    let per_degree = 60.0 * scale;
    (
        (total / per_degree).floor() as u64,
        (total % per_degree) / scale,
    )
}

/// `D MM.MMMM H` as the SIO and WHOI layouts write a coordinate (`6 17.5082 S`), degrees
/// zero-padded to `width`.
fn dm_field(value: f64, positive: char, negative: char, width: usize) -> String {
    let (d, m) = deg_minutes(value, 4);
    let h = if value < 0.0 { negative } else { positive };
    format!("{d:0width$} {m:07.4} {h}")
}

/// `hh:mm:ss` of a UTC time of day, s.
fn clock(t_s: u32) -> String {
    let t = t_s % 86_400;
    format!("{:02}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
}

/// Date of the synthetic surveys.
const DATE: &str = "2026-04-20";
/// Day of year of [`DATE`].
const DAY_OF_YEAR: u32 = 110;

/// The survey in the SIO layout (CRLF line ends, as the SIO program writes them).
pub fn to_sio(s: &Synthetic) -> String {
    let spec = &s.spec;
    let mut lines = vec![
        format!(
            "Ranging data taken on:  {DATE} {}.000000",
            clock(spec.start_utc_s)
        ),
        "Cruise:                 synthetic".into(),
        format!("Site:                   {}", spec.station),
        "Instrument:             ".into(),
        format!("Drop Point (Latitude):  {:.5}", spec.drop.latitude_deg),
        format!("Drop Point (Longitude): {:.5}", spec.drop.longitude_deg),
        format!("Depth (meters):         {:.0}", spec.depth_m),
        "Comment:                generated by lander's locate::synth".into(),
        "=".repeat(50),
        String::new(),
    ];
    for p in &s.pings {
        match p.twtt_s {
            None => {
                lines.push("Event skipped - Timeout or Badly formatted data was received".into())
            }
            Some(t) => {
                let day = DAY_OF_YEAR + p.sent_utc_s / 86_400;
                lines.push(format!(
                    " {:.0} msec. Lat: {}  Lon: {}  Alt: 14.20 Time(UTC): 2026:{day:03}:{}",
                    t * 1000.0,
                    dm_field(p.ship.latitude_deg, 'N', 'S', 1),
                    dm_field(p.ship.longitude_deg, 'E', 'W', 1),
                    clock(p.sent_utc_s)
                ));
            }
        }
    }
    let mut out = lines.join("\r\n");
    out.push_str("\r\n");
    out
}

/// The survey in the WHOI layout (replies only; the range in metres at 1500 m/s without the
/// TAT removed, as the deck box prints it).
pub fn to_whoi(s: &Synthetic) -> String {
    let spec = &s.spec;
    let mut out = format!(
        "# Instrument:           {}\n# Drop-Point Latitude:  {}\n# Drop-Point Longitude: {}\n\
         # Drop-Point Depth (m): {:.0}\n# TAT:                  {:.0} ms\n\
         # Speed of Sound:       1500 m/s\n#{}\n\
         # Sys date time utc, rng m,rng ms,    latitude  ,    longitude  , GPS time, heading\n",
        spec.station,
        dm_field(spec.drop.latitude_deg, 'N', 'S', 2),
        dm_field(spec.drop.longitude_deg, 'E', 'W', 3),
        spec.depth_m,
        spec.tat_ms,
        "=".repeat(78)
    );
    let mut last: Option<LatLon> = None;
    for p in &s.pings {
        let heading = last.map_or(0.0, |l| l.bearing_deg(p.ship));
        last = Some(p.ship);
        let Some(t) = p.twtt_s else { continue };
        out.push_str(&format!(
            "{DATE} {}, {:5.0}, {:5.0}, {}, {}, {}.00, {heading:.1}\n",
            clock(p.sent_utc_s),
            t * 1500.0 / 2.0,
            t * 1000.0,
            dm_field(p.ship.latitude_deg, 'N', 'S', 2),
            dm_field(p.ship.longitude_deg, 'E', 'W', 3),
            clock(p.sent_utc_s),
        ));
    }
    out
}

/// Seconds between the `$GPGGA` lines of a recording (the survey files take the GPS fix of
/// the interrogation's second).
pub const GGA_EVERY_S: u32 = 2;

/// `$GPGGA` of a GPS fix at `t_s`.
fn gga(t_s: u32, p: LatLon) -> String {
    let nmea = |v: f64, pos: char, neg: char, width: usize| {
        let (d, m) = deg_minutes(v, 5);
        let h = if v < 0.0 { neg } else { pos };
        format!("{d:0width$}{m:08.5},{h}")
    };
    let t = t_s % 86_400;
    with_checksum(&format!(
        "GPGGA,{:02}{:02}{:02}.00,{},{},1,12,0.8,14.2,M,0.0,M,,",
        t / 3600,
        t / 60 % 60,
        t % 60,
        nmea(p.latitude_deg, 'N', 'S', 2),
        nmea(p.longitude_deg, 'E', 'W', 3)
    ))
}

/// `RNG:` line of one interrogation, stamped by the logger when the reply arrived (or when the
/// deck box gave up, 10 s after the interrogation).
fn rng_line(p: &SynthPing) -> (f64, String) {
    let (at_s, time) = match p.twtt_s {
        Some(t) => (f64::from(p.sent_utc_s) + t, format!("{t:.4}")),
        None => (f64::from(p.sent_utc_s) + 10.0, "--.---".into()),
    };
    let micros = (at_s * 1e6).round() as u64;
    let secs = (micros / 1_000_000) as u32;
    let line = format!(
        "{DATE} {}.{:06} RNG: TX = 12.00 RX = 12.00 TIME = {time}",
        clock(secs),
        micros % 1_000_000
    );
    (at_s, line)
}

/// The deck box's `RNG:` lines and the GPS's `$GPGGA` lines as two recorded files.
pub fn to_recordings(s: &Synthetic) -> (String, String) {
    let mut deck = String::new();
    for p in &s.pings {
        deck.push_str(&rng_line(p).1);
        deck.push('\n');
    }
    let mut gps = String::new();
    for (t, p) in s.gps.iter().filter(|(t, _)| t % GGA_EVERY_S == 0) {
        gps.push_str(&gga(*t, *p));
        gps.push('\n');
    }
    (deck, gps)
}

/// The deck box's and the GPS's lines merged by time into one recording, as `lander live`
/// records a feed that carries both.
pub fn to_recording(s: &Synthetic) -> String {
    let mut lines: Vec<(f64, String)> = s.pings.iter().map(rng_line).collect();
    lines.extend(
        s.gps
            .iter()
            .filter(|(t, _)| t % GGA_EVERY_S == 0)
            .map(|(t, p)| (f64::from(*t), gga(*t, *p))),
    );
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = String::new();
    for (_, l) in lines {
        out.push_str(&l);
        out.push('\n');
    }
    out
}
