//! Monte Carlo over the mission's declared uncertainties (`[uncertainty]`): percentiles of the
//! descent time, landing velocity, subsidence and ascent time, and how often each check fails.
//!
//! **Errors drawn.** Each sample draws five independent standard normals `z₁…z₅`: the drag
//! scale `× (1 + σ_d·z₁)` (descent and ascent), the added mass `× (1 + σ_a·z₂)`, the spheres'
//! total net buoyancy `+ σ_s·√N·z₃` kg (N independent spheres), the ballast mass `+ σ_b·z₄`
//! kg (its weight in water and its inertia), and the water density `+ σ_ρ·z₅` kg/m³ over the
//! whole column. Factors are floored at 1 % so a drag or mass never turns negative.
//!
//! **Evaluation.** A full ODE per sample is too slow for 10 000 samples in 50 ms, so each
//! sample is the quasi-steady passage of [`crate::physics::dive::passage`]: the lander moves at
//! its local terminal velocity (quadratic and linear drag) everywhere except the start-up lag.
//! The time constant τ = M/(D_q·v) ≈ 7 s is tiny against hours of descent, so the landing
//! velocity is the seabed's terminal velocity; the integration tests check this against the
//! full simulation. Each sample's checks: sinks (net weight positive all the way down),
//! descent time from rest ≤ limit, subsidence at the landing velocity ≤ limit, and *rises*
//! (lift positive all the way up after release). A sample that does not land fails the time
//! and subsidence checks too and is left out of the landing percentiles.
//!
//! **Reproducible.** Samples are drawn in chunks of [`CHUNK`]; chunk `c` uses
//! `ChaCha8Rng::seed_from_u64(seed)` on stream `c`, so a seed gives the same samples on any
//! machine and for any thread count (the chunks are only shared out among threads).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::mission::Design;
use crate::physics::ascent;
use crate::physics::dive::{self, DepthGrid, WeightLaw};
use crate::physics::{Model, lander};

pub mod shared;
pub mod verdict;

/// Samples per random stream.
pub const CHUNK: usize = 256;
/// Most samples accepted: a run holds every sample's figures ([`BYTES_PER_SAMPLE`]), so the
/// largest stays near 200 MB.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Memory a run needs per sample, bytes (the sample's figures and one column of them).
pub const BYTES_PER_SAMPLE: usize = std::mem::size_of::<Outcome>() + 8;
/// Depth levels of the arrival-time band (every 5 % of the seabed depth, surface included).
pub const BAND_LEVELS: usize = 21;
/// Smallest factor a drawn drag scale or added mass is floored at.
const MIN_FACTOR: f64 = 0.01;

/// How to run the Monte Carlo.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Number of samples, 1 to [`MAX_SAMPLES`].
    pub samples: usize,
    /// Random seed.
    pub seed: u64,
    /// Worker threads; 0 uses every available core. The result does not depend on it.
    pub threads: usize,
}

/// Why a Monte Carlo could not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum McError {
    /// Zero or too many samples.
    #[error("samples = {0}: must be a whole number from 1 to {MAX_SAMPLES}")]
    Samples(usize),
}

/// The 5th, 50th and 95th percentiles of a figure (linear interpolation between order
/// statistics).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Percentiles {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// The fraction of samples failing each check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FailureProbability {
    /// Net weight not positive somewhere on the way down.
    pub sinks: f64,
    /// Descent time over the limit (or no landing).
    pub descent_time: f64,
    /// Subsidence over the limit (or no landing).
    pub subsidence: f64,
    /// Lift not positive somewhere on the way up after release.
    pub rises: f64,
    /// Any of the four above: the fraction of dives in which at least one check fails.
    pub any: f64,
}

/// Arrival time at one depth: the band around the descent curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandPoint {
    /// Depth, m.
    pub depth_m: f64,
    /// Time from the drop to this depth, s, over the samples that land.
    pub time_s: Percentiles,
}

/// The result of a Monte Carlo run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarlo {
    /// Samples drawn.
    pub samples: usize,
    /// Seed used.
    pub seed: u64,
    /// Samples that reach the seabed.
    pub landed: usize,
    /// Descent time from rest, h (samples that land).
    pub descent_time_h: Option<Percentiles>,
    /// Landing velocity, m/s.
    pub landing_velocity_m_s: Option<Percentiles>,
    /// Subsidence, mm (Eq. 12).
    pub subsidence_mm: Option<Percentiles>,
    /// Ascent time from release to the surface, h (samples that rise).
    pub ascent_time_h: Option<Percentiles>,
    /// Probability that each check fails.
    pub failure_probability: FailureProbability,
    /// Arrival-time percentiles every 5 % of the depth (samples that land).
    pub band: Vec<BandPoint>,
}

/// Everything a sample needs, computed once per run.
struct Prepared<'a> {
    grid: &'a DepthGrid,
    band_nodes: [usize; BAND_LEVELS],
    g: f64,
    descent: WeightLaw,
    ascent: WeightLaw,
    drag: lander::DragCoefficients,
    ascent_drag: lander::DragCoefficients,
    rigid_mass_kg: f64,
    added_mass_kg: f64,
    ascent_rigid_mass_kg: f64,
    ascent_added_mass_kg: f64,
    ballast_density_kg_m3: f64,
    sigma: [f64; 5],
    spheres_sqrt: f64,
    slope: f64,
    intercept: f64,
    max_time_s: f64,
    max_subsidence_mm: f64,
}

/// One sample's figures; NaN where they do not exist.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    sinks: bool,
    descent_time_s: f64,
    landing_velocity_m_s: f64,
    ascent_time_s: f64,
    band_s: [f64; BAND_LEVELS],
}

impl Default for Outcome {
    fn default() -> Self {
        Outcome {
            sinks: false,
            descent_time_s: f64::NAN,
            landing_velocity_m_s: f64::NAN,
            ascent_time_s: f64::NAN,
            band_s: [f64::NAN; BAND_LEVELS],
        }
    }
}

/// A standard normal pair by the Box–Muller transform from two uniform draws.
#[inline]
fn normal_pair(rng: &mut ChaCha8Rng) -> (f64, f64) {
    // Uniforms in (0, 1]: 53 random bits, shifted away from 0 for the logarithm.
    let u1 = ((rng.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64);
    let u2 = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    let r = (-2.0 * u1.ln()).sqrt();
    let a = std::f64::consts::TAU * u2;
    (r * a.cos(), r * a.sin())
}

/// The draws of chunk `chunk` under `seed`, sample by sample: five standard normals
/// `[z₁…z₅]` from three Box–Muller pairs of `ChaCha8Rng::seed_from_u64(seed)` on stream
/// `chunk` (the last pair's second value unused).
fn draws(seed: u64, chunk: usize) -> impl Iterator<Item = [f64; 5]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(chunk as u64);
    std::iter::repeat_with(move || {
        let (a, b) = normal_pair(&mut rng);
        let (c, d) = normal_pair(&mut rng);
        let (e, _) = normal_pair(&mut rng);
        [a, b, c, d, e]
    })
}

/// Time from rest to reach a depth whose steady passage takes `steady_s`, s, for a start-up
/// time constant `tau_s` = M/(D_q·v_t): the closed form of a constant-force start,
/// z = v_t·τ·ln cosh(t/τ), gives t = τ·acosh(exp(steady/τ)) = steady + τ·ln(1 + sqrt(1 −
/// e^(−2·steady/τ))). It is 0 at the surface and steady + τ·ln 2 once the transient is over
/// (a few τ, seconds here).
///
/// Past [`TRANSIENT_OVER`] time constants e^(−2·steady/τ) is below half an ulp of 1, so the
/// bracket is exactly 2 and the value exactly steady + τ·ln 2: taken without the `exp` and
/// `ln` calls (the same bits, many times faster when `exp` underflows).
fn from_rest_s(steady_s: f64, tau_s: f64) -> f64 {
    if tau_s > 0.0 && steady_s.is_finite() {
        let x = 2.0 * steady_s / tau_s;
        if x > TRANSIENT_OVER {
            steady_s + tau_s * std::f64::consts::LN_2
        } else {
            steady_s + tau_s * (1.0 + (1.0 - (-x).exp()).max(0.0).sqrt()).ln()
        }
    } else {
        steady_s
    }
}

/// 2·steady/τ beyond which e^(−2·steady/τ) < 2⁻⁵⁴ (half an ulp of 1): 54·ln 2 ≈ 37.4, with
/// a margin.
const TRANSIENT_OVER: f64 = 40.0;

/// 1/v for the terminal velocity under force `f` with drag `q·v² + l·v`.
#[inline]
fn inverse_speed(f: f64, q: f64, l: f64) -> f64 {
    (l + (l * l + 4.0 * q * f).sqrt()) / (2.0 * f)
}

impl Prepared<'_> {
    /// The descent of the sample drawn as `z`: its weight law, quadratic and linear drag,
    /// inertia (kg) and water density offset (kg/m³).
    #[inline]
    fn descent_of(&self, z: [f64; 5]) -> (WeightLaw, f64, f64, f64, f64) {
        let [sd, sa, ss, sb, sr] = self.sigma;
        let k_drag = (1.0 + sd * z[0]).max(MIN_FACTOR);
        let k_added = (1.0 + sa * z[1]).max(MIN_FACTOR);
        let d_buoyancy = ss * self.spheres_sqrt * z[2];
        let d_ballast = sb * z[3];
        let d_rho = sr * z[4];
        let law = WeightLaw {
            base_kg: self.descent.base_kg + d_ballast - d_buoyancy,
            per_density_m3: self.descent.per_density_m3 - d_ballast / self.ballast_density_kg_m3,
            per_depth_kg_m: self.descent.per_depth_kg_m,
        };
        let (q, l) = (
            self.drag.quadratic_n_s2_m2 * k_drag,
            self.drag.linear_n_s_m * k_drag,
        );
        let mass = self.rigid_mass_kg + d_ballast + self.added_mass_kg * k_added;
        (law, q, l, mass, d_rho)
    }

    /// The ascent of the sample drawn as `z`: its lift law, quadratic and linear drag and
    /// inertia (kg).
    #[inline]
    fn ascent_of(&self, z: [f64; 5]) -> (WeightLaw, f64, f64, f64) {
        let [sd, sa, ss, _, _] = self.sigma;
        let k_drag = (1.0 + sd * z[0]).max(MIN_FACTOR);
        let k_added = (1.0 + sa * z[1]).max(MIN_FACTOR);
        let d_buoyancy = ss * self.spheres_sqrt * z[2];
        let up = WeightLaw {
            base_kg: self.ascent.base_kg + d_buoyancy,
            ..self.ascent
        };
        let (qa, la) = (
            self.ascent_drag.quadratic_n_s2_m2 * k_drag,
            self.ascent_drag.linear_n_s_m * k_drag,
        );
        let mass_a = self.ascent_rigid_mass_kg + self.ascent_added_mass_kg * k_added;
        (up, qa, la, mass_a)
    }

    fn evaluate(&self, z: [f64; 5]) -> Outcome {
        let (law, q, l, mass, d_rho) = self.descent_of(z);
        let grid = self.grid;
        let n = grid.depth_m.len();
        let h3 = grid.weight_m[0];
        let mut out = Outcome::default();
        // Descent: one pass for the sinks check, the time integral and the band.
        let mut sum = 0.0;
        let mut level = 0;
        let mut sinks = true;
        let mut last_f = f64::NAN;
        for i in 0..n {
            let f = self.g * law.at(grid.density_kg_m3[i] + d_rho, grid.depth_m[i]);
            if f.is_nan() || f <= 0.0 {
                sinks = false;
                break;
            }
            let inv = inverse_speed(f, q, l);
            sum += grid.weight_m[i] * inv;
            if level < BAND_LEVELS && self.band_nodes[level] == i {
                // Simpson's partial sum up to an even node counts that node once, not twice.
                // At the surface no distance has been covered yet.
                out.band_s[level] = if i == 0 {
                    0.0
                } else if i + 1 == n {
                    sum
                } else {
                    sum - h3 * inv
                };
                level += 1;
            }
            last_f = f;
        }
        out.sinks = sinks;
        if sinks && q > 0.0 {
            let f0 = self.g * law.at(grid.density_kg_m3[0] + d_rho, 0.0);
            let tau_s = mass / (q / inverse_speed(f0, q, l));
            out.descent_time_s = from_rest_s(sum, tau_s);
            for b in &mut out.band_s {
                *b = from_rest_s(*b, tau_s);
            }
            out.landing_velocity_m_s = 1.0 / inverse_speed(last_f, q, l);
        }
        // Ascent from the seabed.
        let (up, qa, la, mass_a) = self.ascent_of(z);
        let mut sum = 0.0;
        let mut rises = qa > 0.0;
        let mut bottom_f = f64::NAN;
        for i in 0..n {
            let f = self.g * up.at(grid.density_kg_m3[i] + d_rho, grid.depth_m[i]);
            if f.is_nan() || f <= 0.0 {
                rises = false;
                break;
            }
            sum += grid.weight_m[i] * inverse_speed(f, qa, la);
            bottom_f = f;
        }
        if rises {
            let lag = mass_a / (qa / inverse_speed(bottom_f, qa, la)) * std::f64::consts::LN_2;
            out.ascent_time_s = sum + lag;
        }
        out
    }

    fn run_chunk(&self, seed: u64, chunk: usize, out: &mut [Outcome]) {
        for (o, z) in out.iter_mut().zip(draws(seed, chunk)) {
            *o = self.evaluate(z);
        }
    }
}

/// Percentiles of `values` (reordered in place); `None` if empty.
pub fn percentiles(values: &mut [f64]) -> Option<Percentiles> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    // The percentiles in increasing order: each selection only searches what lies above the
    // one before, which the previous selection left there (the k-th smallest value is the
    // same whatever order the slice was left in). `last`: the order statistic selected last
    // and the value just above it.
    let mut last: Option<(usize, f64, f64)> = None;
    let mut at = |p: f64| {
        let x = p * (n - 1) as f64;
        let k = x.floor() as usize;
        let (lo, hi) = match last {
            Some((j, lo, hi)) if j >= k => (lo, hi),
            _ => {
                let from = last.map_or(0, |(j, _, _)| j + 1);
                let (_, lo, right) =
                    values[from..].select_nth_unstable_by(k - from, f64::total_cmp);
                let lo = *lo;
                let hi = right.iter().copied().min_by(f64::total_cmp).unwrap_or(lo);
                (lo, hi)
            }
        };
        last = Some((k, lo, hi));
        lo + (x - k as f64) * (hi - lo)
    };
    let p5 = at(0.05);
    let p50 = at(0.5);
    let p95 = at(0.95);
    Some(Percentiles { p5, p50, p95 })
}

/// Everything a sample of `design` on `grid` needs from `model`, computed once.
fn prepare<'a>(model: &Model, design: &Design, grid: &'a DepthGrid) -> Prepared<'a> {
    let mission = model.mission();
    let u = &mission.uncertainty;
    let intervals = grid.depth_m.len().saturating_sub(1);
    let mut band_nodes = [0usize; BAND_LEVELS];
    for (k, node) in band_nodes.iter_mut().enumerate() {
        let half = (k as f64 / (BAND_LEVELS - 1) as f64 * intervals as f64 / 2.0).round();
        *node = (half as usize * 2).min(intervals);
    }
    Prepared {
        grid,
        band_nodes,
        g: mission.environment.gravity_m_s2,
        descent: dive::descent_law(mission, design),
        ascent: ascent::ascent_law(mission, design),
        drag: lander::drag_coefficients(mission, design),
        ascent_drag: ascent::ascent_drag(mission, design),
        rigid_mass_kg: lander::rigid_body_mass_kg(mission, design),
        added_mass_kg: mission.lander.added_mass_kg,
        ascent_rigid_mass_kg: mission.lander.frame_mass_kg
            - mission.ascent.dropped_hardware_mass_kg,
        ascent_added_mass_kg: mission
            .ascent
            .added_mass_kg
            .unwrap_or(mission.lander.added_mass_kg),
        ballast_density_kg_m3: 1.0 / dive::ballast_volume_m3_per_kg(mission),
        sigma: [
            u.drag_scale_rel,
            u.added_mass_rel,
            u.sphere_buoyancy_kg,
            u.ballast_kg,
            u.water_density_kg_m3,
        ],
        spheres_sqrt: f64::from(design.spheres).sqrt(),
        slope: mission.subsidence.slope_mm_per_m_s,
        intercept: mission.subsidence.intercept_mm,
        max_time_s: mission.limits.max_descent_time_h * 3600.0,
        max_subsidence_mm: mission.limits.max_subsidence_mm,
    }
}

/// Runs the Monte Carlo for `design` at `depth_m` in the mission's water.
pub fn run(
    model: &Model,
    design: &Design,
    depth_m: f64,
    options: &Options,
) -> Result<MonteCarlo, McError> {
    run_on(model, design, &model.grid(depth_m), options)
}

/// [`run`] on a depth grid built beforehand.
pub fn run_on(
    model: &Model,
    design: &Design,
    grid: &DepthGrid,
    options: &Options,
) -> Result<MonteCarlo, McError> {
    run_with_progress(model, design, grid, options, &|_, _| {})
}

/// [`run_on`], calling `progress(samples_done, samples)` after every chunk (from the worker
/// threads, so it must be cheap: a front end prints at most a line a second).
pub fn run_with_progress(
    model: &Model,
    design: &Design,
    grid: &DepthGrid,
    options: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<MonteCarlo, McError> {
    let samples = options.samples;
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(McError::Samples(samples));
    }
    let p = prepare(model, design, grid);
    let seed = options.seed;
    // One buffer for every sample, filled in place chunk by chunk: which thread runs a chunk
    // does not matter, its stream is fixed by its index. Memory: BYTES_PER_SAMPLE a sample.
    let mut outcomes = vec![Outcome::default(); samples];
    let done = std::sync::atomic::AtomicUsize::new(0);
    in_chunks(&mut outcomes, CHUNK, options.threads, &|c, buf| {
        p.run_chunk(seed, c, buf);
        let n = buf.len();
        let so_far = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
        progress(so_far, samples);
    });
    Ok(summarise(&p, &outcomes, options))
}

/// Calls `work(c, chunk)` on every chunk of `per_chunk` items of `buf` (the last may be
/// shorter), shared out among `threads` threads (0: every core), each chunk once. Which thread
/// runs a chunk does not matter when `work` depends only on `c` and the chunk.
fn in_chunks<T: Send>(
    buf: &mut [T],
    per_chunk: usize,
    threads: usize,
    work: &(dyn Fn(usize, &mut [T]) + Sync),
) {
    let chunks = buf.len().div_ceil(per_chunk.max(1));
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    }
    .clamp(1, chunks.max(1));
    let queue = std::sync::Mutex::new(buf.chunks_mut(per_chunk.max(1)).enumerate());
    let worker = || {
        loop {
            let next = match queue.lock() {
                Ok(mut it) => it.next(),
                Err(_) => None,
            };
            let Some((c, chunk)) = next else { break };
            work(c, chunk);
        }
    };
    std::thread::scope(|s| {
        // A worker the OS refuses is simply not there: this thread does its share.
        let handles: Vec<_> = (1..threads)
            .filter_map(|_| std::thread::Builder::new().spawn_scoped(s, worker).ok())
            .collect();
        worker();
        for h in handles {
            let _ = h.join();
        }
    });
}

fn summarise(p: &Prepared, outcomes: &[Outcome], options: &Options) -> MonteCarlo {
    let n = outcomes.len();
    let (mut f_sinks, mut f_time, mut f_sub, mut f_rise) = (0usize, 0usize, 0usize, 0usize);
    let mut f_any = 0usize;
    for o in outcomes {
        let before = f_sinks + f_time + f_sub + f_rise;
        if !o.sinks {
            f_sinks += 1;
        }
        if o.descent_time_s.is_finite() {
            let d = p.slope * o.landing_velocity_m_s + p.intercept;
            if o.descent_time_s > p.max_time_s {
                f_time += 1;
            }
            if d > p.max_subsidence_mm {
                f_sub += 1;
            }
        } else {
            f_time += 1;
            f_sub += 1;
        }
        if !o.ascent_time_s.is_finite() {
            f_rise += 1;
        }
        if f_sinks + f_time + f_sub + f_rise > before {
            f_any += 1;
        }
    }
    // One column at a time through one reused buffer (8 bytes a sample).
    let mut column: Vec<f64> = Vec::with_capacity(n);
    let landed_percentiles = |column: &mut Vec<f64>, f: &dyn Fn(&Outcome) -> f64| {
        column.clear();
        column.extend(
            outcomes
                .iter()
                .filter(|o| o.descent_time_s.is_finite())
                .map(f),
        );
        percentiles(column)
    };
    let descent_time_h = landed_percentiles(&mut column, &|o| o.descent_time_s / 3600.0);
    let landing_velocity_m_s = landed_percentiles(&mut column, &|o| o.landing_velocity_m_s);
    let subsidence_mm = landed_percentiles(&mut column, &|o| {
        p.slope * o.landing_velocity_m_s + p.intercept
    });
    let landed = outcomes
        .iter()
        .filter(|o| o.descent_time_s.is_finite())
        .count();
    column.clear();
    column.extend(
        outcomes
            .iter()
            .filter(|o| o.ascent_time_s.is_finite())
            .map(|o| o.ascent_time_s / 3600.0),
    );
    let ascent_time_h = percentiles(&mut column);
    let mut band = Vec::with_capacity(BAND_LEVELS);
    if landed > 0 {
        for (k, &node) in p.band_nodes.iter().enumerate() {
            column.clear();
            column.extend(
                outcomes
                    .iter()
                    .filter(|o| o.descent_time_s.is_finite())
                    .map(|o| o.band_s[k]),
            );
            if let Some(t) = percentiles(&mut column) {
                band.push(BandPoint {
                    depth_m: p.grid.depth_m[node],
                    time_s: t,
                });
            }
        }
    }
    let frac = |k: usize| k as f64 / n as f64;
    MonteCarlo {
        samples: n,
        seed: options.seed,
        landed,
        descent_time_h,
        landing_velocity_m_s,
        subsidence_mm,
        ascent_time_h,
        failure_probability: FailureProbability {
            sinks: frac(f_sinks),
            descent_time: frac(f_time),
            subsidence: frac(f_sub),
            rises: frac(f_rise),
            any: frac(f_any),
        },
        band,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_rest_past_the_transient_is_the_full_formula_bit_for_bit() {
        let full = |steady: f64, tau: f64| {
            steady + tau * (1.0 + (1.0 - (-2.0 * steady / tau).exp()).max(0.0).sqrt()).ln()
        };
        for tau in [0.5, 7.0, 31.0] {
            for k in 0..2000 {
                let steady = tau * TRANSIENT_OVER / 2.0 * (1.0 + f64::from(k) * 0.37);
                assert_eq!(
                    from_rest_s(steady, tau).to_bits(),
                    full(steady, tau).to_bits()
                );
            }
            // Below it the full formula is taken.
            assert_eq!(from_rest_s(tau, tau), full(tau, tau));
        }
    }
}
