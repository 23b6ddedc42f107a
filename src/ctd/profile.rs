//! From a parsed cast to a binned profile with TEOS-10 variables.
//!
//! Steps, each counted so an operator sees what was thrown away:
//! 1. drop scans whose `flag` is non-zero (`flagged`), whose pressure, temperature or salinity
//!    is missing (`bad_flag`, `missing`) or outside the ocean's range (`out_of_range`:
//!    TEOS-10's −2.5–40 °C, 0–42 salinity, pressure ≤ 11 000 dbar); a scan above the surface
//!    (−100–0 dbar) is not judged by its temperature and salinity here (on deck the sensors
//!    read air) but counted in step 3;
//! 2. keep the downcast: from the first scan to the deepest one (`upcast` counts the rest);
//! 3. drop scans above the surface (`above_surface`: negative sea pressure — the CTD on deck);
//! 4. remove spikes (`despiked`): a scan whose temperature or salinity differs from the running
//!    median of the 7 scans centred on it (scan order; fewer at the ends) by more than max(8 σ, floor), σ the robust scale
//!    1.4826 × median absolute deviation of all those differences, floors 0.5 °C and 0.5
//!    (Sea-Bird's *Wild Edit* uses mean ± n·σ in blocks; the median is robust to the spike itself);
//! 5. bin by depth (`z = −gsw::z_from_p(p, latitude)`): bin k holds the scans within half a bin
//!    of k × `bin_m`; each bin is the mean of its scans' depth, pressure, temperature, salinity;
//! 6. per bin: S_A = Reference Salinity (see [`teos10::sa_from_sp`]), Θ by
//!    [`teos10::ct_from_t`], ρ by `gsw::rho`.

use serde::Serialize;

use super::cnv::{Cast, DEFAULT_LATITUDE_DEG, Scan};
use super::teos10;

/// Default bin spacing, m.
pub const DEFAULT_BIN_M: f64 = 2.0;
/// Allowed bin spacings, m.
pub const BIN_RANGE_M: (f64, f64) = (0.1, 100.0);
/// Deepest sea pressure accepted, dbar (the Challenger Deep is about 11 000 dbar).
pub const MAX_PRESSURE_DBAR: f64 = 11_000.0;
/// Half-width of the running median for spike removal, scans.
const SPIKE_HALF_WINDOW: usize = 3;
/// Spike threshold in robust standard deviations.
const SPIKE_SIGMAS: f64 = 8.0;
/// Smallest spike threshold for temperature, °C, and Practical Salinity.
const SPIKE_FLOOR: (f64, f64) = (0.5, 0.5);

/// Why a cast gives no profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    /// Line of the file the problem is at, 1-based (0: the cast as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            f.write_str(&self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for ProfileError {}

/// How to process a cast.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Bin spacing, m ([`BIN_RANGE_M`]).
    pub bin_m: f64,
    /// Latitude to use instead of the cast's, degrees north.
    pub latitude_deg: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            bin_m: DEFAULT_BIN_M,
            latitude_deg: None,
        }
    }
}

/// One level of the profile: a bin mean, or values interpolated at a standard depth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Level {
    /// Depth, m (positive down).
    pub depth_m: f64,
    /// Sea pressure, dbar.
    pub pressure_dbar: f64,
    /// In-situ temperature, °C (ITS-90).
    pub temperature_c: f64,
    /// Practical Salinity (PSS-78).
    pub practical_salinity: f64,
    /// Absolute Salinity, g/kg (Reference Salinity, see [`teos10::sa_from_sp`]).
    pub absolute_salinity_g_kg: f64,
    /// Conservative Temperature, °C.
    pub conservative_temperature_c: f64,
    /// In-situ density, kg/m³.
    pub density_kg_m3: f64,
}

/// A processed cast.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Latitude used, degrees north.
    pub latitude_deg: f64,
    /// Whether the latitude was assumed ([`DEFAULT_LATITUDE_DEG`]): the cast gives none.
    pub latitude_assumed: bool,
    /// Longitude, degrees east, if the cast gives one.
    pub longitude_deg: Option<f64>,
    /// Scans in the file.
    pub scans: usize,
    /// Scans in the bins.
    pub scans_kept: usize,
    /// Scans with a non-zero flag.
    pub flagged: usize,
    /// Scans with a missing (`bad_flag`) value.
    pub missing: usize,
    /// Scans outside the ocean's range.
    pub out_of_range: usize,
    /// Scans after the deepest one.
    pub upcast: usize,
    /// Spikes removed.
    pub despiked: usize,
    /// Scans above the surface (negative pressure).
    pub above_surface: usize,
    /// Deepest kept pressure, dbar.
    pub max_pressure_dbar: f64,
    /// Deepest kept depth, m.
    pub max_depth_m: f64,
    /// Line of the deepest scan.
    pub deepest_line: usize,
    /// Bin spacing, m.
    pub bin_m: f64,
    /// The bins, shallow to deep (depths strictly increasing).
    pub bins: Vec<Level>,
}

/// Standard depths for summaries, m (World Ocean Atlas standard levels, abridged).
pub const STANDARD_DEPTHS_M: [f64; 30] = [
    0.0, 10.0, 20.0, 30.0, 50.0, 75.0, 100.0, 125.0, 150.0, 200.0, 250.0, 300.0, 400.0, 500.0,
    600.0, 700.0, 800.0, 1000.0, 1200.0, 1500.0, 1750.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0,
    4500.0, 5000.0, 5500.0, 6000.0,
];

/// Marks spikes in `x` (scan order): |x − running median| > max(k σ, floor).
fn spikes(x: &[f64], floor: f64, out: &mut [bool]) {
    let n = x.len();
    let mut resid = Vec::with_capacity(n);
    let mut buf = [0.0f64; 2 * SPIKE_HALF_WINDOW + 1];
    for i in 0..n {
        // Symmetric window, shrinking at the ends (an even or lopsided window would take a
        // steep but smooth gradient for a spike; the first and last scans are not tested).
        let h = SPIKE_HALF_WINDOW.min(i).min(n - 1 - i);
        let win = &mut buf[..2 * h + 1];
        win.copy_from_slice(&x[i - h..=i + h]);
        // Insertion sort: at most 7 values.
        for a in 1..win.len() {
            let mut b = a;
            while b > 0 && win[b - 1] > win[b] {
                win.swap(b - 1, b);
                b -= 1;
            }
        }
        resid.push(x[i] - win[h]);
    }
    let mut abs: Vec<f64> = resid.iter().map(|r| r.abs()).collect();
    // The median absolute residual by selection (O(n)); upper median for an even count.
    let mid = abs.len() / 2;
    let mad = if abs.is_empty() {
        0.0
    } else {
        *abs.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let sigma = 1.4826 * mad;
    let threshold = (SPIKE_SIGMAS * sigma).max(floor);
    for (o, r) in out.iter_mut().zip(&resid) {
        if r.abs() > threshold {
            *o = true;
        }
    }
}

/// TEOS-10 variables at one point.
fn level(
    depth_m: f64,
    pressure_dbar: f64,
    temperature_c: f64,
    practical_salinity: f64,
) -> Result<Level, teos10::Teos10Error> {
    let sa = teos10::sa_from_sp(practical_salinity);
    let ct = teos10::ct_from_t(sa, temperature_c, pressure_dbar)?;
    let rho = teos10::density_kg_m3(sa, ct, pressure_dbar)?;
    Ok(Level {
        depth_m,
        pressure_dbar,
        temperature_c,
        practical_salinity,
        absolute_salinity_g_kg: sa,
        conservative_temperature_c: ct,
        density_kg_m3: rho,
    })
}

/// Step 1: the scans that may be used, and the count of each reason the others are not.
struct Sorted {
    /// Indices of the usable scans, in order.
    valid: Vec<usize>,
    flagged: usize,
    missing: usize,
    out_of_range: usize,
}

/// Step 1 of the processing. A scan above the surface (a finite sea pressure between −100
/// and 0 dbar) is kept here whatever its temperature and salinity read (a CTD on deck reads
/// air, −90 °C spikes and all); step 3 counts it above the surface.
fn sort(scans: &[Scan]) -> Sorted {
    let (mut flagged, mut missing, mut out_of_range) = (0, 0, 0);
    let mut valid: Vec<usize> = Vec::with_capacity(scans.len());
    for (i, s) in scans.iter().enumerate() {
        let p = s.pressure_dbar;
        if s.flagged {
            flagged += 1;
        } else if p.is_finite() && (-100.0..0.0).contains(&p) {
            valid.push(i);
        } else if !(p.is_finite()
            && s.temperature_c.is_finite()
            && s.practical_salinity.is_finite())
        {
            missing += 1;
        } else if !(-100.0..=MAX_PRESSURE_DBAR).contains(&p)
            || s.temperature_c < teos10::T_RANGE_C.0
            || s.temperature_c > teos10::T_RANGE_C.1
            || s.practical_salinity < 0.0
            || s.practical_salinity > teos10::SA_RANGE_G_KG.1
        {
            out_of_range += 1;
        } else {
            valid.push(i);
        }
    }
    Sorted {
        valid,
        flagged,
        missing,
        out_of_range,
    }
}

/// Step 5: per-bin sums of depth, pressure, temperature, salinity and count, and the deepest
/// scan kept (pressure, depth, line).
struct Binned {
    sums: Vec<[f64; 5]>,
    deepest: (f64, f64, usize),
}

/// Step 5 of the processing on the kept scans (`kept`, indices into `scans`).
fn bin_sums(
    scans: &[Scan],
    kept: &[usize],
    bin: f64,
    latitude_deg: f64,
) -> Result<Binned, ProfileError> {
    let mut sums: Vec<[f64; 5]> = Vec::new();
    let mut deepest = (f64::NEG_INFINITY, 0.0, 0usize);
    for &i in kept {
        let sc = &scans[i];
        let z = -gsw::conversions::z_from_p(sc.pressure_dbar, latitude_deg, 0.0, 0.0);
        if !(z.is_finite() && z >= -1.0) {
            return Err(ProfileError {
                line: sc.line as usize,
                message: format!("no depth for {} dbar", sc.pressure_dbar),
            });
        }
        let z = z.max(0.0);
        let b = (z / bin).round() as usize;
        if sums.len() <= b {
            sums.resize(b + 1, [0.0; 5]);
        }
        let e = &mut sums[b];
        e[0] += z;
        e[1] += sc.pressure_dbar;
        e[2] += sc.temperature_c;
        e[3] += sc.practical_salinity;
        e[4] += 1.0;
        if sc.pressure_dbar > deepest.0 {
            deepest = (sc.pressure_dbar, z, sc.line as usize);
        }
    }
    Ok(Binned { sums, deepest })
}

/// Processes a parsed cast into a binned profile (see the module documentation).
pub fn process(cast: &Cast, options: &Options) -> Result<Profile, ProfileError> {
    let err = |line: usize, message: String| ProfileError { line, message };
    let (lo, hi) = BIN_RANGE_M;
    if !(options.bin_m.is_finite() && options.bin_m >= lo && options.bin_m <= hi) {
        return Err(err(
            0,
            format!("bin spacing {} m is outside {lo}–{hi} m", options.bin_m),
        ));
    }
    let (latitude_deg, latitude_assumed) = match (options.latitude_deg, cast.header.latitude_deg) {
        (Some(l), _) | (None, Some(l)) => (l, false),
        (None, None) => (DEFAULT_LATITUDE_DEG, true),
    };
    if !(latitude_deg.is_finite() && latitude_deg.abs() <= 90.0) {
        return Err(err(
            0,
            format!("latitude {latitude_deg}° is outside −90–90°"),
        ));
    }
    let scans = &cast.scans;
    let Sorted {
        mut valid,
        flagged,
        missing,
        out_of_range,
    } = sort(scans);
    let Some(&first) = valid.first() else {
        return Err(err(
            0,
            format!(
                "no usable scan: {flagged} flagged, {missing} with a missing value, {out_of_range} outside the ocean's range"
            ),
        ));
    };
    if valid.len() < 2 {
        return Err(err(
            scans[first].line as usize,
            "only one usable scan: a cast of one scan is not a profile".to_string(),
        ));
    }
    // Deepest valid scan (the first of equal maxima).
    let mut deepest = first;
    for &i in &valid {
        if scans[i].pressure_dbar > scans[deepest].pressure_dbar {
            deepest = i;
        }
    }
    let p_first = scans[first].pressure_dbar;
    if scans[deepest].pressure_dbar <= p_first {
        return Err(err(
            scans[first].line as usize,
            format!(
                "pressures never increase from the first usable scan ({p_first} dbar): no downcast"
            ),
        ));
    }
    let upcast = valid.iter().filter(|&&i| i > deepest).count();
    valid.retain(|&i| i <= deepest);
    let before = valid.len();
    valid.retain(|&i| scans[i].pressure_dbar >= 0.0);
    let above_surface = before - valid.len();

    let t: Vec<f64> = valid.iter().map(|&i| scans[i].temperature_c).collect();
    let s: Vec<f64> = valid.iter().map(|&i| scans[i].practical_salinity).collect();
    let mut spike = vec![false; valid.len()];
    spikes(&t, SPIKE_FLOOR.0, &mut spike);
    spikes(&s, SPIKE_FLOOR.1, &mut spike);
    let despiked = spike.iter().filter(|&&b| b).count();

    let bin = options.bin_m;
    let kept: Vec<usize> = valid
        .iter()
        .zip(&spike)
        .filter(|(_, s)| !**s)
        .map(|(&i, _)| i)
        .collect();
    let Binned {
        sums,
        deepest: deepest_kept,
    } = bin_sums(scans, &kept, bin, latitude_deg)?;
    let kept = kept.len();
    let mut bins = Vec::new();
    for e in sums.iter().filter(|e| e[4] > 0.0) {
        let n = e[4];
        let (z, p, tc, sp) = (e[0] / n, e[1] / n, e[2] / n, e[3] / n);
        let l =
            level(z, p, tc, sp).map_err(|e| err(0, format!("at {z:.1} m ({p:.1} dbar): {e}")))?;
        bins.push(l);
    }
    if bins.len() < 2 {
        return Err(err(
            scans[deepest].line as usize,
            format!(
                "the downcast fills only {} bin of {bin} m: not a profile (a smaller --bin-m, or a deeper cast)",
                bins.len()
            ),
        ));
    }
    Ok(Profile {
        latitude_deg,
        latitude_assumed,
        longitude_deg: cast.header.longitude_deg,
        scans: scans.len(),
        scans_kept: kept,
        flagged,
        missing,
        out_of_range,
        upcast,
        despiked,
        above_surface,
        max_pressure_dbar: deepest_kept.0,
        max_depth_m: deepest_kept.1,
        deepest_line: deepest_kept.2,
        bin_m: bin,
        bins,
    })
}

impl Profile {
    /// The profile at `depth_m`: temperature, salinity and pressure interpolated linearly in
    /// depth between bins (held above the first and below the last), TEOS-10 variables
    /// computed there.
    pub fn at(&self, depth_m: f64) -> Result<Level, teos10::Teos10Error> {
        let b = &self.bins;
        let i = b.partition_point(|l| l.depth_m < depth_m);
        let (t, s, p) = if i == 0 {
            let l = &b[0];
            (l.temperature_c, l.practical_salinity, l.pressure_dbar)
        } else if i >= b.len() {
            let l = &b[b.len() - 1];
            (l.temperature_c, l.practical_salinity, l.pressure_dbar)
        } else {
            let (a, c) = (&b[i - 1], &b[i]);
            let u = (depth_m - a.depth_m) / (c.depth_m - a.depth_m);
            let lerp = |x: f64, y: f64| x + u * (y - x);
            (
                lerp(a.temperature_c, c.temperature_c),
                lerp(a.practical_salinity, c.practical_salinity),
                lerp(a.pressure_dbar, c.pressure_dbar),
            )
        };
        let p = if depth_m <= b[0].depth_m || i >= b.len() {
            gsw::conversions::p_from_z(-depth_m, self.latitude_deg, None, None)
                .unwrap_or(p)
                .max(0.0)
        } else {
            p
        };
        level(depth_m, p, t, s)
    }

    /// The standard levels within the cast, then its deepest bin.
    pub fn standard_levels(&self) -> Vec<Level> {
        let deepest = self.bins[self.bins.len() - 1];
        let mut out: Vec<Level> = STANDARD_DEPTHS_M
            .iter()
            .filter(|&&d| d < deepest.depth_m)
            .filter_map(|&d| self.at(d).ok())
            .collect();
        out.push(deepest);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_median_marks_a_lone_spike_only() {
        let mut x: Vec<f64> = (0..50).map(|i| 20.0 - 0.05 * f64::from(i)).collect();
        x[20] = -5.0;
        let mut out = vec![false; x.len()];
        spikes(&x, 0.1, &mut out);
        assert_eq!(out.iter().filter(|&&b| b).count(), 1);
        assert!(out[20]);
    }
}
