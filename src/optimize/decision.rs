//! Choosing a design from a Pareto set (after pymoo's decision-making helpers): the knee point,
//! and the designs nearest a target descent time or subsidence.

use super::ParetoPoint;

/// Index of the knee point: with both objectives normalised to [0, 1] over the set, the point
/// farthest from the straight line through the set's two end points, on the side of the ideal
/// point (where a small loss in one objective buys the most in the other). `None` for an empty
/// set; with one or two points (or a straight front) the one of shortest descent time.
pub fn knee(points: &[ParetoPoint]) -> Option<usize> {
    let first = points.first()?;
    let (mut t0, mut t1, mut d0, mut d1) = (
        first.descent_time_h,
        first.descent_time_h,
        first.subsidence_mm,
        first.subsidence_mm,
    );
    for p in points {
        t0 = t0.min(p.descent_time_h);
        t1 = t1.max(p.descent_time_h);
        d0 = d0.min(p.subsidence_mm);
        d1 = d1.max(p.subsidence_mm);
    }
    let nz = |x: f64| if x > 0.0 { x } else { 1.0 };
    let norm = |p: &ParetoPoint| {
        (
            (p.descent_time_h - t0) / nz(t1 - t0),
            (p.subsidence_mm - d0) / nz(d1 - d0),
        )
    };
    // End points: shortest time (ties: least subsidence) and longest time.
    let by_time = |a: &&ParetoPoint, b: &&ParetoPoint| {
        a.descent_time_h
            .total_cmp(&b.descent_time_h)
            .then(a.subsidence_mm.total_cmp(&b.subsidence_mm))
    };
    let a = norm(points.iter().min_by(by_time)?);
    let b = norm(points.iter().max_by(by_time)?);
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let mut best: Option<(f64, usize)> = None;
    for (i, p) in points.iter().enumerate() {
        let q = norm(p);
        // Signed distance (times |u|) below the line a→b, toward the ideal (0, 0).
        let below = ux * (a.1 - q.1) - uy * (a.0 - q.0);
        if best.is_none_or(|(d, _)| below > d) {
            best = Some((below, i));
        }
    }
    let (d, i) = best?;
    if d > 0.0 {
        Some(i)
    } else {
        points
            .iter()
            .enumerate()
            .min_by(|x, y| by_time(&x.1, &y.1))
            .map(|(i, _)| i)
    }
}

/// Indices of up to `count` points nearest `value` by `key`, nearest first (ties: lower index).
fn nearest(points: &[ParetoPoint], count: usize, key: impl Fn(&ParetoPoint) -> f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| key(&points[a]).total_cmp(&key(&points[b])).then(a.cmp(&b)));
    order.truncate(count);
    order
}

/// Indices of up to `count` designs whose descent time is nearest `target_h` (h), nearest first.
pub fn nearest_time(points: &[ParetoPoint], target_h: f64, count: usize) -> Vec<usize> {
    nearest(points, count, |p| (p.descent_time_h - target_h).abs())
}

/// Indices of up to `count` designs whose subsidence is nearest `target_mm` (mm), nearest first.
pub fn nearest_subsidence(points: &[ParetoPoint], target_mm: f64, count: usize) -> Vec<usize> {
    nearest(points, count, |p| (p.subsidence_mm - target_mm).abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::Design;

    fn pts(v: &[(f64, f64)]) -> Vec<ParetoPoint> {
        v.iter()
            .map(|&(t, d)| ParetoPoint {
                design: Design {
                    spheres: 5,
                    ballast_kg: 400.0,
                    plate_area_m2: 1.0,
                },
                terminal_velocity_m_s: 1.0,
                descent_time_h: t,
                subsidence_mm: d,
            })
            .collect()
    }

    #[test]
    fn knee_of_an_l_shaped_front_is_its_corner() {
        let p = pts(&[(1.0, 10.0), (1.1, 3.0), (1.2, 2.0), (2.0, 1.5), (3.0, 1.0)]);
        // Normalised distances below the chord x + y = 1: 0.728 for (1.1, 3), 0.789 for (1.2, 2).
        assert_eq!(knee(&p), Some(2));
        // Order does not matter.
        let mut q = p.clone();
        q.swap(0, 2);
        assert_eq!(knee(&q), Some(0));
    }

    #[test]
    fn knee_of_small_or_straight_sets() {
        assert_eq!(knee(&[]), None);
        assert_eq!(knee(&pts(&[(2.0, 3.0)])), Some(0));
        assert_eq!(knee(&pts(&[(2.0, 1.0), (1.0, 3.0)])), Some(1));
        assert_eq!(knee(&pts(&[(3.0, 1.0), (1.0, 3.0), (2.0, 2.0)])), Some(1));
    }

    #[test]
    fn knee_of_the_exact_front_is_where_the_slope_is_minus_one() {
        // D = k/T + c normalised over [T0, T1]: the knee maximises the distance to the chord.
        let m = crate::mission::embedded();
        let f = super::super::front::ExactFront::of(&m).unwrap();
        let samples = f.sample(2001);
        let p = pts(&samples);
        let i = knee(&p).unwrap();
        let ((t0, d0), (t1, d1)) = f.extremes();
        // On the chord's tangent point: dD/dT = (d1 − d0)/(t1 − t0) = −k/T² → T = √(k·Δt/|Δd|).
        let k = 30.7 * 5133.0 / 3600.0;
        let t_knee = (k * (t1 - t0) / (d0 - d1)).sqrt();
        assert!(
            (p[i].descent_time_h - t_knee).abs() < 2e-3,
            "{} vs {t_knee}",
            p[i].descent_time_h
        );
    }

    #[test]
    fn nearest_targets() {
        let p = pts(&[(1.0, 40.0), (1.5, 30.0), (2.0, 25.0), (2.5, 20.0)]);
        assert_eq!(nearest_time(&p, 1.6, 2), vec![1, 2]);
        assert_eq!(nearest_time(&p, 9.0, 1), vec![3]);
        assert_eq!(nearest_subsidence(&p, 26.0, 3), vec![2, 1, 3]);
        assert_eq!(nearest_time(&p, 1.75, 2), vec![1, 2]); // tie: lower index first
        assert!(nearest_time(&[], 2.0, 3).is_empty());
    }
}
