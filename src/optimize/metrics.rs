//! Quality of an approximate front against the exact one: hypervolume (and its ratio to the
//! exact front's), inverted generational distance (IGD) and Deb's spread Δ.
//!
//! Points are (descent time h, subsidence mm), both minimised. The hypervolume's reference point
//! is the mission's limits (T_max, D_max), so it is in h·mm. IGD and spread are measured in the
//! objective space normalised by the exact front's extent (T and D each divided by the front's
//! range), so that hours and millimetres weigh alike; both are dimensionless.

use super::ParetoPoint;
use super::front::ExactFront;

/// Number of points of the exact front's sampling used for IGD.
pub const IGD_SAMPLES: usize = 10_000;

/// Hypervolume of a 2-D point set (both objectives minimised) with `reference`: the area of the
/// union of the boxes between each point and the reference. Points outside the box add nothing.
pub fn hypervolume_2d(points: &[(f64, f64)], reference: (f64, f64)) -> f64 {
    let mut inside: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0 < reference.0 && p.1 < reference.1)
        .collect();
    inside.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut level = reference.1;
    let mut area = 0.0;
    for (x, y) in inside {
        if y < level {
            area += (reference.0 - x) * (level - y);
            level = y;
        }
    }
    area
}

/// Normalised Euclidean distance between two points (plain square root: the normalised
/// differences are far from overflow, and `hypot` costs several times more).
#[inline]
fn distance(a: (f64, f64), b: (f64, f64), scale: (f64, f64)) -> f64 {
    let (x, y) = ((a.0 - b.0) / scale.0, (a.1 - b.1) / scale.1);
    (x * x + y * y).sqrt()
}

/// IGD: the mean, over `reference_set`, of the distance to the nearest point of `points`, in
/// the space scaled by `scale` (each objective divided by its entry). `None` for empty input.
pub fn igd(points: &[(f64, f64)], reference_set: &[(f64, f64)], scale: (f64, f64)) -> Option<f64> {
    if points.is_empty() || reference_set.is_empty() {
        return None;
    }
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    for &r in reference_set {
        // Points sorted by the first objective: search outwards from r's position and stop
        // once the first objective alone is farther than the best distance found.
        let start = sorted.partition_point(|p| p.0 < r.0);
        let mut best = f64::INFINITY;
        for p in sorted[start..].iter() {
            if (p.0 - r.0) / scale.0 >= best {
                break;
            }
            best = best.min(distance(*p, r, scale));
        }
        for p in sorted[..start].iter().rev() {
            if (r.0 - p.0) / scale.0 >= best {
                break;
            }
            best = best.min(distance(*p, r, scale));
        }
        total += best;
    }
    Some(total / reference_set.len() as f64)
}

/// Deb's spread Δ (Deb et al. 2002, Eq. 1): with the points sorted by the first objective,
/// d_i the distances between neighbours, d̄ their mean and d_f, d_l the distances from the
/// exact front's extremes to the set's end points,
/// Δ = (d_f + d_l + Σ|d_i − d̄|) / (d_f + d_l + (N − 1)·d̄). 0 for an ideal, evenly spread set
/// that reaches both extremes. `None` with fewer than two points.
pub fn spread(
    points: &[(f64, f64)],
    extremes: ((f64, f64), (f64, f64)),
    scale: (f64, f64),
) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
    let gaps: Vec<f64> = sorted
        .windows(2)
        .map(|w| distance(w[0], w[1], scale))
        .collect();
    let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let d_f = distance(extremes.0, sorted[0], scale);
    let d_l = distance(extremes.1, sorted[sorted.len() - 1], scale);
    let deviation: f64 = gaps.iter().map(|d| (d - mean).abs()).sum();
    let denominator = d_f + d_l + gaps.len() as f64 * mean;
    Some(if denominator > 0.0 {
        (d_f + d_l + deviation) / denominator
    } else {
        0.0
    })
}

/// Every measure of a set against the exact front.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Hypervolume of the set, h·mm, reference (T_max, D_max) from the limits.
    pub hypervolume: f64,
    /// Hypervolume of the exact front with the same reference, h·mm.
    pub hypervolume_exact: f64,
    /// `hypervolume / hypervolume_exact` (1 is the whole exact front; 100 points reach about
    /// 0.993 on the paper's mission).
    pub hypervolume_ratio: f64,
    /// IGD against [`IGD_SAMPLES`] points of the exact front, normalised space.
    pub igd: Option<f64>,
    /// Deb's spread Δ, normalised space.
    pub spread: Option<f64>,
}

/// Measures `points` against the exact `front` with `reference` = (T_max h, D_max mm).
pub fn measure(points: &[ParetoPoint], front: &ExactFront, reference: (f64, f64)) -> Metrics {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.descent_time_h, p.subsidence_mm))
        .collect();
    let hypervolume = hypervolume_2d(&pts, reference);
    let hypervolume_exact = front.hypervolume(reference);
    let scale = front.scale();
    Metrics {
        hypervolume,
        hypervolume_exact,
        hypervolume_ratio: if hypervolume_exact > 0.0 {
            hypervolume / hypervolume_exact
        } else {
            0.0
        },
        igd: igd(&pts, &front.sample(IGD_SAMPLES), scale),
        spread: spread(&pts, front.extremes(), scale),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hypervolume_of_a_staircase_by_hand() {
        let pts = [(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)];
        // Columns: [1,2]×[3,4] = 1, [2,3]×[2,4] = 2, [3,4]×[1,4] = 3.
        assert_eq!(hypervolume_2d(&pts, (4.0, 4.0)), 6.0);
        // Order, duplicates, dominated points and points outside do not matter.
        let more = [
            (3.0, 1.0),
            (2.5, 2.5),
            (1.0, 3.0),
            (2.0, 2.0),
            (2.0, 2.0),
            (5.0, 0.0),
            (0.5, 4.0),
        ];
        assert_eq!(hypervolume_2d(&more, (4.0, 4.0)), 6.0);
        assert_eq!(hypervolume_2d(&[], (4.0, 4.0)), 0.0);
        assert_eq!(hypervolume_2d(&[(0.0, 0.0)], (2.0, 3.0)), 6.0);
    }

    #[test]
    fn igd_by_hand() {
        let reference = [(0.0, 1.0), (1.0, 0.0)];
        // One point at (0, 0): distance 1 to both.
        assert_eq!(igd(&[(0.0, 0.0)], &reference, (1.0, 1.0)), Some(1.0));
        // The reference itself: 0.
        assert_eq!(igd(&reference, &reference, (1.0, 1.0)), Some(0.0));
        // Scaling: the first objective doubled in units, halved by the scale.
        let r2 = [(0.0, 1.0), (2.0, 0.0)];
        assert_eq!(igd(&[(0.0, 0.0)], &r2, (2.0, 1.0)), Some(1.0));
        // Three points, nearest by brute force.
        let pts: [(f64, f64); 3] = [(0.1, 0.9), (0.6, 0.3), (2.0, 2.0)];
        let refs = [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)];
        let brute = refs
            .iter()
            .map(|r| {
                pts.iter()
                    .map(|p| (p.0 - r.0).hypot(p.1 - r.1))
                    .fold(f64::INFINITY, f64::min)
            })
            .sum::<f64>()
            / 3.0;
        assert!((igd(&pts, &refs, (1.0, 1.0)).unwrap() - brute).abs() < 1e-15);
        assert_eq!(igd(&[], &refs, (1.0, 1.0)), None);
    }

    #[test]
    fn spread_by_hand() {
        let ext = ((0.0, 1.0), (1.0, 0.0));
        // Evenly spaced and reaching both ends: 0.
        let even = [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)];
        assert!(spread(&even, ext, (1.0, 1.0)).unwrap().abs() < 1e-15);
        // Uneven gaps: d = [√2·0.1, √2·0.9], mean √2·0.5; Σ|d − d̄| = √2·0.8; Δ = 0.8/1.
        let uneven = [(0.0, 1.0), (0.1, 0.9), (1.0, 0.0)];
        assert!((spread(&uneven, ext, (1.0, 1.0)).unwrap() - 0.8).abs() < 1e-12);
        // Missing the ends: d_f = d_l = √2·0.25, gap √2·0.5 → Δ = 0.5/1.0.
        let short = [(0.25, 0.75), (0.75, 0.25)];
        assert!((spread(&short, ext, (1.0, 1.0)).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(spread(&[(0.5, 0.5)], ext, (1.0, 1.0)), None);
    }

    #[test]
    fn dense_exact_samples_score_near_perfect() {
        let m = crate::mission::embedded();
        let f = ExactFront::of(&m).unwrap();
        let r = (m.limits.max_descent_time_h, m.limits.max_subsidence_mm);
        let pts = f.sample(2000);
        let hv = hypervolume_2d(&pts, r);
        let ratio = hv / f.hypervolume(r);
        assert!(ratio > 0.999 && ratio <= 1.0, "{ratio}");
        assert!(igd(&pts, &f.sample(IGD_SAMPLES), f.scale()).unwrap() < 1e-3);
        assert!(spread(&pts, f.extremes(), f.scale()).unwrap() < 0.02);
    }
}
