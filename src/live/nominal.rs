//! The mission's own dive on tables, for refits that cost microseconds: the descent on a
//! uniform time grid and on a uniform depth grid, and the ascent after the release.
//!
//! **Descent by depth.** `A(z)` is the nominal time to reach depth `z`, and
//! `B(z) = ∫₀ᶻ A′(ζ)·ζ/H dζ` with `H` the seabed depth. A lander whose speed at every depth is
//! the nominal's times `1/(a − b·z/H)` (the nominal's at `a = 1, b = 0`; a uniformly scaled drag
//! gives `b = 0`, a net weight that changes with depth — compressible flotation, denser deep
//! water — gives `b ≠ 0`) reaches depth `z` at `t(z) = a·A(z) − b·B(z)`: linear in `(a, b)`, so
//! the estimator fits both by weighted least squares without iterating.
//!
//! **Ascent.** `physics::ascent::simulate_ascent` from the seabed, tabulated as the height
//! risen against time since lift-off, with the current drift along it when the mission has a
//! current profile.

use crate::mission::{Design, Mission};

/// Interval of the nominal time tables, s.
pub const TABLE_DT_S: f64 = 1.0;
/// Interval of the nominal depth table, m.
pub const DEPTH_STEP_M: f64 = 1.0;

/// The mission's descent on a uniform time grid, for cheap refits.
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    /// Depth at `i·TABLE_DT_S`, m.
    depth_m: Vec<f64>,
    /// Velocity at `i·TABLE_DT_S`, m/s.
    velocity_m_s: Vec<f64>,
    /// Cumulative drift east along the descent (nominal time), m; empty without a current.
    drift_east_m: Vec<f64>,
    /// Cumulative drift north, m.
    drift_north_m: Vec<f64>,
    /// Nominal landing time, s.
    pub landing_s: f64,
    /// Nominal landing speed, m/s.
    pub landing_velocity_m_s: f64,
    /// Seabed depth, m.
    pub seabed_m: f64,
    /// The mission's drag scale.
    pub drag_scale: f64,
}

/// East and north components of the current at `depth_m` from a profile, m/s (linear in
/// depth per component, like [`crate::physics::drift`]); held constant past its ends.
fn current_at(spec: &crate::mission::dive::CurrentSpec, depth_m: f64) -> (f64, f64) {
    let d = &spec.depth_m;
    let comp = |i: usize| {
        let (s, c) = spec.toward_deg[i].to_radians().sin_cos();
        (spec.speed_m_s[i] * s, spec.speed_m_s[i] * c)
    };
    if d.is_empty() || spec.speed_m_s.len() != d.len() || spec.toward_deg.len() != d.len() {
        return (0.0, 0.0);
    }
    let i = d.partition_point(|z| *z <= depth_m);
    if i == 0 {
        return comp(0);
    }
    if i >= d.len() {
        return comp(d.len() - 1);
    }
    let (a, b) = (comp(i - 1), comp(i));
    let u = (depth_m - d[i - 1]) / (d[i] - d[i - 1]);
    (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1))
}

impl Nominal {
    /// The mission's descent of `design` to `depth_m`; an error in words when it does not land.
    pub fn new(mission: &Mission, design: &Design, depth_m: f64) -> Result<Self, String> {
        let model = crate::physics::Model::new(mission);
        let descent = crate::physics::simulate(&model, design, depth_m, TABLE_DT_S);
        let crate::physics::Outcome::Landed {
            time_s,
            velocity_m_s,
        } = descent.outcome
        else {
            return Err(format!(
                "the mission's design {}: there is no descent to fit the fixes to",
                descent.outcome.describe()
            ));
        };
        let n = (time_s / TABLE_DT_S).ceil() as usize + 1;
        let samples = &descent.samples;
        let mut depth = Vec::with_capacity(n);
        let mut velocity = Vec::with_capacity(n);
        let mut j = 0;
        for i in 0..n {
            let t = (i as f64 * TABLE_DT_S).min(time_s);
            depth.push(crate::calibrate::compare::depth_at_m(samples, t).min(depth_m));
            while j + 1 < samples.len() && samples[j + 1].t_s <= t {
                j += 1;
            }
            let v = match (samples.get(j), samples.get(j + 1)) {
                (Some(a), Some(b)) if b.t_s > a.t_s => {
                    let u = (t - a.t_s) / (b.t_s - a.t_s);
                    a.velocity_m_s + u * (b.velocity_m_s - a.velocity_m_s)
                }
                (Some(a), _) => a.velocity_m_s,
                _ => 0.0,
            };
            velocity.push(v);
        }
        let (mut de, mut dn) = (Vec::new(), Vec::new());
        if !mission.current.depth_m.is_empty() {
            de.reserve(n);
            dn.reserve(n);
            let (mut e, mut no) = (0.0, 0.0);
            for &z in &depth {
                de.push(e);
                dn.push(no);
                let (u, w) = current_at(&mission.current, z);
                e += u * TABLE_DT_S;
                no += w * TABLE_DT_S;
            }
        }
        Ok(Nominal {
            depth_m: depth,
            velocity_m_s: velocity,
            drift_east_m: de,
            drift_north_m: dn,
            landing_s: time_s,
            landing_velocity_m_s: velocity_m_s,
            seabed_m: depth_m,
            drag_scale: mission.drag.scale,
        })
    }

    /// Index and fraction of nominal time `t0` in the table.
    fn locate(&self, t0: f64) -> Option<(usize, f64)> {
        let x = t0 / TABLE_DT_S;
        if x.is_nan() || x <= 0.0 {
            return None;
        }
        let i = x.floor() as usize;
        if i + 1 >= self.depth_m.len() {
            return None;
        }
        Some((i, x - i as f64))
    }

    /// Depth (m) and velocity (m/s) at nominal time `t0`: rest at the surface before, the seabed
    /// after the landing.
    pub fn at(&self, t0: f64) -> (f64, f64) {
        match self.locate(t0) {
            Some((i, u)) => (
                self.depth_m[i] + u * (self.depth_m[i + 1] - self.depth_m[i]),
                self.velocity_m_s[i] + u * (self.velocity_m_s[i + 1] - self.velocity_m_s[i]),
            ),
            None if t0 <= 0.0 || t0.is_nan() => (0.0, 0.0),
            None => (self.seabed_m, 0.0),
        }
    }

    /// Cumulative current drift at nominal time `t0`, m east and north; `None` without a profile.
    pub fn drift_at(&self, t0: f64) -> Option<(f64, f64)> {
        let last = self.drift_east_m.len().checked_sub(1)?;
        let (e, n) = match self.locate(t0) {
            Some((i, u)) => (
                self.drift_east_m[i] + u * (self.drift_east_m[i + 1] - self.drift_east_m[i]),
                self.drift_north_m[i] + u * (self.drift_north_m[i + 1] - self.drift_north_m[i]),
            ),
            None if t0 <= 0.0 => (0.0, 0.0),
            None => (self.drift_east_m[last], self.drift_north_m[last]),
        };
        Some((e, n))
    }

    /// The descent at time scale `k` (drag scale `s₀/k²`) as `(t_s, depth_m)` about every
    /// `step_s` seconds, from the drop to the landing (for charts).
    pub fn curve(&self, k: f64, step_s: f64) -> Vec<(f64, f64)> {
        if k.is_nan() || k <= 0.0 || step_s.is_nan() || step_s <= 0.0 {
            return Vec::new();
        }
        let end = self.landing_s / k;
        let n = ((end / step_s).ceil() as usize).min(10_000);
        let mut out: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * step_s;
                (t, self.at(k * t).0)
            })
            .collect();
        out.push((end, self.seabed_m));
        out
    }
}

/// The nominal descent by depth: `A(z)` and `B(z)` (module docs) every [`DEPTH_STEP_M`].
#[derive(Debug, Clone, PartialEq)]
pub struct DepthTable {
    /// Nominal time to reach `i·DEPTH_STEP_M`, s.
    time_s: Vec<f64>,
    /// `B` at `i·DEPTH_STEP_M`, s.
    weighted_s: Vec<f64>,
    /// Seabed depth `H`, m.
    seabed_m: f64,
}

impl DepthTable {
    /// The table of `nominal`'s descent.
    pub fn new(nominal: &Nominal) -> Self {
        let seabed = nominal.seabed_m;
        let n = (seabed / DEPTH_STEP_M).ceil() as usize + 1;
        let mut time = Vec::with_capacity(n);
        let mut j = 0usize;
        let depth = &nominal.depth_m;
        for i in 0..n {
            let z = (i as f64 * DEPTH_STEP_M).min(seabed);
            while j + 1 < depth.len() && depth[j + 1] < z {
                j += 1;
            }
            let t = match (depth.get(j), depth.get(j + 1)) {
                (Some(&a), Some(&b)) if b > a => {
                    (j as f64 + ((z - a) / (b - a)).clamp(0.0, 1.0)) * TABLE_DT_S
                }
                _ => j as f64 * TABLE_DT_S,
            };
            time.push(t.min(nominal.landing_s));
        }
        if let Some(last) = time.last_mut() {
            *last = nominal.landing_s;
        }
        let mut weighted = Vec::with_capacity(n);
        let mut b = 0.0;
        weighted.push(0.0);
        for i in 1..n {
            let mid = (i as f64 - 0.5) * DEPTH_STEP_M;
            b += (time[i] - time[i - 1]) * (mid / seabed).min(1.0);
            weighted.push(b);
        }
        DepthTable {
            time_s: time,
            weighted_s: weighted,
            seabed_m: seabed,
        }
    }

    /// `(A(z), B(z))`, s; held at the seabed's below it and at 0 above the surface.
    pub fn at(&self, depth_m: f64) -> (f64, f64) {
        let x = (depth_m / DEPTH_STEP_M).clamp(0.0, (self.time_s.len() - 1) as f64);
        if x.is_nan() {
            return (0.0, 0.0);
        }
        let i = (x.floor() as usize).min(self.time_s.len().saturating_sub(2));
        let u = x - i as f64;
        let lerp = |v: &[f64]| v[i] + u * (v[(i + 1).min(v.len() - 1)] - v[i]);
        (lerp(&self.time_s), lerp(&self.weighted_s))
    }

    /// Seabed depth, m.
    pub fn seabed_m(&self) -> f64 {
        self.seabed_m
    }

    /// Depths of the table with their `(A, B)`, about every `step_m` (for charts).
    pub fn rows(&self, step_m: f64) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let every = ((step_m / DEPTH_STEP_M).round() as usize).max(1);
        let last = self.time_s.len() - 1;
        (0..=last)
            .filter(move |i| i % every == 0 || *i == last)
            .map(move |i| {
                (
                    (i as f64 * DEPTH_STEP_M).min(self.seabed_m),
                    self.time_s[i],
                    self.weighted_s[i],
                )
            })
    }
}

/// The mission's ascent from the seabed: height risen against time since lift-off.
#[derive(Debug, Clone, PartialEq)]
pub struct NominalAscent {
    /// Height above the seabed at `i·TABLE_DT_S` after lift-off, m.
    height_m: Vec<f64>,
    /// Upward speed at `i·TABLE_DT_S`, m/s.
    velocity_m_s: Vec<f64>,
    /// Cumulative current drift east along the ascent, m; empty without a current profile.
    drift_east_m: Vec<f64>,
    /// North, m.
    drift_north_m: Vec<f64>,
    /// Time from lift-off to the surface, s.
    pub surface_s: f64,
    /// Seabed depth, m.
    pub seabed_m: f64,
}

impl NominalAscent {
    /// The mission's ascent of `design` from `depth_m`; an error in words when it does not
    /// reach the surface.
    pub fn new(mission: &Mission, design: &Design, depth_m: f64) -> Result<Self, String> {
        let model = crate::physics::Model::new(mission);
        let sim = crate::physics::ascent::simulate_ascent(&model, design, depth_m, TABLE_DT_S);
        let crate::physics::Outcome::Landed { time_s, .. } = sim.outcome else {
            return Err(format!(
                "the mission's design after release {}: there is no ascent to fit the fixes to",
                sim.outcome.describe()
            ));
        };
        let n = (time_s / TABLE_DT_S).ceil() as usize + 1;
        let samples = &sim.samples;
        let (mut height, mut velocity) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut j = 0usize;
        for i in 0..n {
            let t = (i as f64 * TABLE_DT_S).min(time_s);
            while j + 1 < samples.len() && samples[j + 1].t_s <= t {
                j += 1;
            }
            let (z, v) = match (samples.get(j), samples.get(j + 1)) {
                (Some(a), Some(b)) if b.t_s > a.t_s => {
                    let u = (t - a.t_s) / (b.t_s - a.t_s);
                    (
                        a.depth_m + u * (b.depth_m - a.depth_m),
                        a.velocity_m_s + u * (b.velocity_m_s - a.velocity_m_s),
                    )
                }
                (Some(a), _) => (a.depth_m, a.velocity_m_s),
                _ => (depth_m, 0.0),
            };
            height.push((depth_m - z).clamp(0.0, depth_m));
            velocity.push((-v).max(0.0));
        }
        if let Some(h) = height.last_mut() {
            *h = depth_m;
        }
        let (mut de, mut dn) = (Vec::new(), Vec::new());
        if !mission.current.depth_m.is_empty() {
            let (mut e, mut no) = (0.0, 0.0);
            for &h in &height {
                de.push(e);
                dn.push(no);
                let (u, w) = current_at(&mission.current, depth_m - h);
                e += u * TABLE_DT_S;
                no += w * TABLE_DT_S;
            }
        }
        Ok(NominalAscent {
            height_m: height,
            velocity_m_s: velocity,
            drift_east_m: de,
            drift_north_m: dn,
            surface_s: time_s,
            seabed_m: depth_m,
        })
    }

    /// Height risen (m) and upward speed (m/s) at `t0` s after lift-off on the nominal clock.
    pub fn at(&self, t0: f64) -> (f64, f64) {
        let x = t0 / TABLE_DT_S;
        if x.is_nan() || x <= 0.0 {
            return (0.0, self.velocity_m_s.first().copied().unwrap_or(0.0));
        }
        let i = x.floor() as usize;
        if i + 1 >= self.height_m.len() {
            return (self.seabed_m, 0.0);
        }
        let u = x - i as f64;
        (
            self.height_m[i] + u * (self.height_m[i + 1] - self.height_m[i]),
            self.velocity_m_s[i] + u * (self.velocity_m_s[i + 1] - self.velocity_m_s[i]),
        )
    }

    /// Cumulative drift at `t0` after lift-off on the nominal clock, m; `None` without a
    /// current profile.
    pub fn drift_at(&self, t0: f64) -> Option<(f64, f64)> {
        let last = self.drift_east_m.len().checked_sub(1)?;
        let x = (t0 / TABLE_DT_S).clamp(0.0, last as f64);
        let i = (x.floor() as usize).min(last.saturating_sub(1));
        let u = x - i as f64;
        let j = (i + 1).min(last);
        Some((
            self.drift_east_m[i] + u * (self.drift_east_m[j] - self.drift_east_m[i]),
            self.drift_north_m[i] + u * (self.drift_north_m[j] - self.drift_north_m[i]),
        ))
    }

    /// Upward speed leaving the seabed, m/s (the terminal ascent speed).
    pub fn start_velocity_m_s(&self) -> f64 {
        self.velocity_m_s.iter().copied().fold(0.0, f64::max)
    }
}
