//! One Monte Carlo for many stations: a cruise's stations with the same design share one pass
//! of each sample down the water column, read off at each station's depth, and stations whose
//! ascent is the same (the same spheres and plate: the ballast stays on the seabed) share one
//! pass up.
//!
//! **What is shared.** Every station's Monte Carlo draws the same samples (the seed and the
//! chunk streams of [`super::run_on`]), and a sample's descent to a station is the first part
//! of its descent to a deeper one. So per group the samples are evaluated once on a grid
//! through every depth the group reads (each station's seabed and its band depths, those of
//! its own grid), and each station's figures are its partial integrals there.
//!
//! **How close to a run per station.** The figures are the same integrals of the same
//! samples; only the quadrature nodes differ (composite Simpson, at most
//! [`crate::physics::column::GRID_SPACING_M`] apart, on the shared grid instead of the
//! station's own uniform one). Both are fourth-order accurate on a smooth integrand, so a
//! percentile moves by a relative 1e-6 at most (where the thermocline bends the integrand),
//! hundreds of times less than its own sampling noise (the standard error of a median of
//! 10 000 samples is about 1 % of the spread); a failure probability changes only if a sample
//! lies that close to a limit. The tests check both
//! against [`super::run`] station by station.

use super::{
    BAND_LEVELS, CHUNK, MAX_SAMPLES, McError, MonteCarlo, Options, Outcome, Prepared, draws,
    from_rest_s, in_chunks, inverse_speed, prepare, summarise,
};
use crate::mission::Design;
use crate::physics::Model;
use crate::physics::dive::DepthGrid;

/// One station's Monte Carlo: `design` at `depth_m` under `model`.
#[derive(Debug, Clone, Copy)]
pub struct Request<'a> {
    /// The model the station is planned with.
    pub model: &'a Model,
    /// Its design.
    pub design: Design,
    /// Its seabed depth, m.
    pub depth_m: f64,
}

/// A grid through the depths a group reads, and where each read-off is on it.
struct Stops {
    grid: DepthGrid,
    /// Per stop: its node and its end weight, m ([`DepthGrid::through`]).
    at: Vec<(usize, f64)>,
    /// The stops' depths, m, ascending.
    depths_m: Vec<f64>,
}

impl Stops {
    fn new(model: &Model, mut depths_m: Vec<f64>) -> Stops {
        depths_m.retain(|d| d.is_finite() && *d > 0.0);
        depths_m.sort_by(f64::total_cmp);
        depths_m.dedup();
        let (grid, at) = model.grid_through(&depths_m);
        Stops { grid, at, depths_m }
    }

    /// The stop at depth `d` (one of the depths it was built with).
    fn index(&self, d: f64) -> usize {
        self.depths_m
            .binary_search_by(|x| x.total_cmp(&d))
            .unwrap_or(0)
    }
}

/// Runs the Monte Carlo of every request (as [`super::run`] would, one by one), sharing the
/// work between requests with the same model and design, and between those with the same
/// ascent. Results in the order of `requests`.
pub fn run_many(requests: &[Request<'_>], options: &Options) -> Result<Vec<MonteCarlo>, McError> {
    let samples = options.samples;
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(McError::Samples(samples));
    }
    // A batch holds each of its stations' samples at once: at most what one run of
    // MAX_SAMPLES holds.
    let batch = (MAX_SAMPLES / samples).max(1);
    let mut out = Vec::with_capacity(requests.len());
    for part in requests.chunks(batch) {
        out.extend(run_batch(part, options));
    }
    Ok(out)
}

/// [`run_many`] on requests whose samples fit in memory together.
fn run_batch(requests: &[Request<'_>], options: &Options) -> Vec<MonteCarlo> {
    let samples = options.samples;
    // The draws, once for every group: the streams of a run per station.
    let mut z = vec![[0.0; 5]; samples];
    in_chunks(&mut z, CHUNK, options.threads, &|c, buf| {
        for (o, d) in buf.iter_mut().zip(draws(options.seed, c)) {
            *o = d;
        }
    });
    let grids: Vec<DepthGrid> = requests.iter().map(|r| r.model.grid(r.depth_m)).collect();
    let preps: Vec<Prepared<'_>> = requests
        .iter()
        .zip(&grids)
        .map(|(r, g)| prepare(r.model, &r.design, g))
        .collect();
    let ascent_s = ascents(requests, &preps, &z, options.threads);
    let mut out: Vec<Option<MonteCarlo>> = vec![None; requests.len()];
    let mut done = vec![false; requests.len()];
    for first in 0..requests.len() {
        if done[first] {
            continue;
        }
        let group: Vec<usize> = (first..requests.len())
            .filter(|&j| {
                std::ptr::eq(requests[j].model, requests[first].model)
                    && requests[j].design == requests[first].design
            })
            .collect();
        for &j in &group {
            done[j] = true;
        }
        let outcomes = descents(
            requests[first].model,
            &group,
            &preps,
            &z,
            &ascent_s,
            options.threads,
        );
        for (&j, o) in group.iter().zip(&outcomes) {
            out[j] = Some(summarise(&preps[j], o, options));
        }
    }
    out.into_iter().flatten().collect()
}

/// Every request's ascent time of every sample, s (NaN where it does not rise): `[r][s]`.
fn ascents(
    requests: &[Request<'_>],
    preps: &[Prepared<'_>],
    z: &[[f64; 5]],
    threads: usize,
) -> Vec<Vec<f64>> {
    let samples = z.len();
    let mut out = vec![Vec::new(); requests.len()];
    // What a sample's ascent depends on besides the model: its law, drag, inertia.
    let key = |p: &Prepared| {
        [
            p.ascent.base_kg,
            p.ascent.per_density_m3,
            p.ascent.per_depth_kg_m,
            p.ascent_drag.quadratic_n_s2_m2,
            p.ascent_drag.linear_n_s_m,
            p.ascent_rigid_mass_kg,
            p.ascent_added_mass_kg,
            p.spheres_sqrt,
        ]
        .map(f64::to_bits)
    };
    let mut done = vec![false; requests.len()];
    for first in 0..requests.len() {
        if done[first] {
            continue;
        }
        let group: Vec<usize> = (first..requests.len())
            .filter(|&j| {
                std::ptr::eq(requests[j].model, requests[first].model)
                    && key(&preps[j]) == key(&preps[first])
            })
            .collect();
        for &j in &group {
            done[j] = true;
        }
        let stops = Stops::new(
            requests[first].model,
            group.iter().map(|&j| preps[j].grid.seabed_m()).collect(),
        );
        let m = stops.at.len();
        let p = &preps[first];
        // Sample-major: the sample's ascent time from each stop.
        let mut times = vec![f64::NAN; samples * m];
        in_chunks(&mut times, CHUNK * m.max(1), threads, &|c, buf| {
            for (s, row) in buf.chunks_mut(m.max(1)).enumerate() {
                ascent_row(p, &stops, z[c * CHUNK + s], row);
            }
        });
        for &j in &group {
            let k = stops.index(preps[j].grid.seabed_m());
            out[j] = (0..samples).map(|s| times[s * m + k]).collect();
        }
    }
    out
}

/// One sample's ascent time, s, from each stop of `stops` (NaN where it does not rise).
fn ascent_row(p: &Prepared, stops: &Stops, z: [f64; 5], row: &mut [f64]) {
    let (up, qa, la, mass_a) = p.ascent_of(z);
    let d_rho = p.sigma[4] * z[4];
    let grid = &stops.grid;
    let mut sum = 0.0;
    let mut next = 0;
    if qa <= 0.0 {
        return;
    }
    for i in 0..grid.depth_m.len() {
        let f = p.g * up.at(grid.density_kg_m3[i] + d_rho, grid.depth_m[i]);
        if f.is_nan() || f <= 0.0 {
            // No rise from here or below.
            return;
        }
        let inv = inverse_speed(f, qa, la);
        while next < stops.at.len() && stops.at[next].0 == i {
            let lag = mass_a / (qa / inverse_speed(f, qa, la)) * std::f64::consts::LN_2;
            row[next] = sum + stops.at[next].1 * inv + lag;
            next += 1;
        }
        sum += grid.weight_m[i] * inv;
    }
}

/// The outcomes of the requests of `group` (one model and design): `[station][sample]`.
fn descents(
    model: &Model,
    group: &[usize],
    preps: &[Prepared<'_>],
    z: &[[f64; 5]],
    ascent_s: &[Vec<f64>],
    threads: usize,
) -> Vec<Vec<Outcome>> {
    let samples = z.len();
    let p = &preps[group[0]];
    // Each station's seabed and band depths (the nodes of its own grid).
    let mut depths = Vec::new();
    for &j in group {
        let q = &preps[j];
        depths.push(q.grid.seabed_m());
        depths.extend(q.band_nodes.iter().map(|&n| q.grid.depth_m[n]));
    }
    let stops = Stops::new(model, depths);
    // Per station: the stop of its seabed and of each band level (None: the surface).
    let read: Vec<(usize, [Option<usize>; BAND_LEVELS])> = group
        .iter()
        .map(|&j| {
            let q = &preps[j];
            let bands = std::array::from_fn(|k| {
                let d = q.grid.depth_m[q.band_nodes[k]];
                (d > 0.0).then(|| stops.index(d))
            });
            (stops.index(q.grid.seabed_m()), bands)
        })
        .collect();
    let m = group.len();
    let mut rows = vec![Outcome::default(); samples * m];
    in_chunks(&mut rows, CHUNK * m, threads, &|c, buf| {
        let mut partial = vec![f64::NAN; stops.at.len()];
        let mut f_at = vec![f64::NAN; stops.at.len()];
        for (s, row) in buf.chunks_mut(m).enumerate() {
            let sample = c * CHUNK + s;
            let (tau_s, q, l) = descent_row(p, &stops, z[sample], &mut partial, &mut f_at);
            for ((o, &(seabed, bands)), &j) in row.iter_mut().zip(&read).zip(group) {
                *o = Outcome {
                    ascent_time_s: ascent_s[j][sample],
                    ..Outcome::default()
                };
                o.sinks = !partial[seabed].is_nan();
                if o.sinks && q > 0.0 {
                    o.descent_time_s = from_rest_s(partial[seabed], tau_s);
                    o.landing_velocity_m_s = 1.0 / inverse_speed(f_at[seabed], q, l);
                    for (b, stop) in o.band_s.iter_mut().zip(bands) {
                        *b = from_rest_s(stop.map_or(0.0, |k| partial[k]), tau_s);
                    }
                }
            }
        }
    });
    (0..m)
        .map(|k| (0..samples).map(|s| rows[s * m + k]).collect())
        .collect()
}

/// One sample's descent: the time integral down to each stop, s (NaN at and below the first
/// node where it stops sinking), and the net force at each stop, N. Returns the start-up time
/// constant, s, and the sample's quadratic and linear drag.
fn descent_row(
    p: &Prepared,
    stops: &Stops,
    z: [f64; 5],
    partial: &mut [f64],
    f_at: &mut [f64],
) -> (f64, f64, f64) {
    let (law, q, l, mass, d_rho) = p.descent_of(z);
    let grid = &stops.grid;
    partial.fill(f64::NAN);
    let mut sum = 0.0;
    let mut next = 0;
    for i in 0..grid.depth_m.len() {
        let f = p.g * law.at(grid.density_kg_m3[i] + d_rho, grid.depth_m[i]);
        if f.is_nan() || f <= 0.0 {
            break;
        }
        let inv = inverse_speed(f, q, l);
        while next < stops.at.len() && stops.at[next].0 == i {
            partial[next] = sum + stops.at[next].1 * inv;
            f_at[next] = f;
            next += 1;
        }
        sum += grid.weight_m[i] * inv;
    }
    let f0 = p.g * law.at(grid.density_kg_m3[0] + d_rho, 0.0);
    let tau_s = mass / (q / inverse_speed(f0, q, l));
    (tau_s, q, l)
}
