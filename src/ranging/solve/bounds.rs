//! The 95 % bounds of a fix (the fit's covariance and the bootstrap, the larger of each is
//! given) and the warnings about the ship's track (too few replies, a straight line, one side).

use nalgebra::Matrix2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{
    BoundsFrom, Ellipse, LocalFit, MAX_BOOTSTRAP, Observation, Settings, UNRESOLVED_M, fit,
    normal_matrix,
};
use crate::geo;

/// χ² of two degrees of freedom at 95 %: the 95 % ellipse is `sqrt(5.991·λ)` on the
/// covariance's eigenvalues λ.
const CHI2_2DOF_95: f64 = 5.991_464_547;

/// The 95 % bounds and their warnings.
pub(super) struct Bounds {
    /// The 95 % horizontal ellipse.
    pub ellipse: Ellipse,
    /// The 95 % half-width of the depth, m.
    pub depth95_m: f64,
    /// Where they come from.
    pub from: BoundsFrom,
    /// Unresolved position or depth, in words.
    pub warnings: Vec<String>,
}

/// The 95 % ellipse of a horizontal covariance (m²); `None` when not finite.
fn ellipse_of(c: Matrix2<f64>) -> Option<Ellipse> {
    let (a, b, d) = (c[(0, 0)], c[(0, 1)], c[(1, 1)]);
    if !(a.is_finite() && b.is_finite() && d.is_finite()) {
        return None;
    }
    let mean = (a + d) / 2.0;
    let half = ((a - d) / 2.0).hypot(b);
    let (l1, l2) = (mean + half, (mean - half).max(0.0));
    // Major-axis direction: angle from east of the eigenvector of l1.
    let theta = 0.5 * (2.0 * b).atan2(a - d);
    let azimuth_deg = (90.0 - theta.to_degrees()).rem_euclid(180.0);
    Some(Ellipse {
        semi_major_m: (CHI2_2DOF_95 * l1).sqrt().min(UNRESOLVED_M),
        semi_minor_m: (CHI2_2DOF_95 * l2).sqrt().min(UNRESOLVED_M),
        azimuth_deg,
    })
}

/// Bounds from the covariance σ²(GᵀG)⁻¹ and the bootstrap; the larger of each is given.
pub(super) fn bounds(
    kept: &[Observation],
    best: &LocalFit,
    v0: f64,
    tat_s: f64,
    settings: &Settings,
) -> Bounds {
    let unresolved = Ellipse {
        semi_major_m: UNRESOLVED_M,
        semi_minor_m: UNRESOLVED_M,
        azimuth_deg: 0.0,
    };
    let mut warnings = Vec::new();
    let dof = (kept.len().saturating_sub(4)).max(1) as f64;
    let sigma2 = best.residuals_s.iter().map(|r| r * r).sum::<f64>() / dof;
    let n = normal_matrix(kept, &best.m, tat_s);
    let (cov_ellipse, cov_depth) = match n.try_inverse() {
        Some(inv) => {
            let c = inv * sigma2;
            let h = Matrix2::new(c[(0, 0)], c[(0, 1)], c[(1, 0)], c[(1, 1)]);
            let zz = c[(2, 2)];
            let depth = if zz.is_finite() && zz >= 0.0 {
                (1.96 * zz.sqrt()).min(UNRESOLVED_M)
            } else {
                UNRESOLVED_M
            };
            (ellipse_of(h).unwrap_or(unresolved), depth)
        }
        None => (unresolved, UNRESOLVED_M),
    };
    let (mut ellipse, mut depth95_m, mut from) = (cov_ellipse, cov_depth, BoundsFrom::Covariance);
    if settings.bootstrap > 0 {
        let (boot_ellipse, boot_depth) = bootstrap(kept, best, v0, tat_s, settings);
        if boot_ellipse.semi_major_m >= ellipse.semi_major_m {
            ellipse = boot_ellipse;
            from = BoundsFrom::Bootstrap;
        }
        depth95_m = depth95_m.max(boot_depth);
    }
    if ellipse.semi_major_m >= UNRESOLVED_M {
        warnings.push("the horizontal position is not resolved by these ranges".into());
    }
    if depth95_m >= UNRESOLVED_M {
        warnings.push("the depth is not resolved by these ranges".into());
    }
    Bounds {
        ellipse,
        depth95_m,
        from,
        warnings,
    }
}

/// The bootstrap: `settings.bootstrap` fits on resampled replies (ChaCha8 seeded by
/// `settings.seed`); the 95 % ellipse of their horizontal spread and the half-width of the
/// central 95 % of their depths, m.
fn bootstrap(
    kept: &[Observation],
    best: &LocalFit,
    v0: f64,
    tat_s: f64,
    settings: &Settings,
) -> (Ellipse, f64) {
    let runs = settings.bootstrap.min(MAX_BOOTSTRAP);
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut sample = vec![kept[0]; kept.len()];
    let mut fits: Vec<[f64; 4]> = Vec::with_capacity(runs);
    for _ in 0..runs {
        for s in sample.iter_mut() {
            *s = kept[rng.random_range(0..kept.len())];
        }
        if let Ok(f) = fit(&sample, best.m, v0, tat_s) {
            fits.push(f.m);
        }
    }
    if fits.len() < 2 {
        return (
            Ellipse {
                semi_major_m: UNRESOLVED_M,
                semi_minor_m: UNRESOLVED_M,
                azimuth_deg: 0.0,
            },
            UNRESOLVED_M,
        );
    }
    let k = fits.len() as f64;
    let (me, mn) = (
        fits.iter().map(|f| f[0]).sum::<f64>() / k,
        fits.iter().map(|f| f[1]).sum::<f64>() / k,
    );
    let mut c = Matrix2::zeros();
    for f in &fits {
        let (de, dn) = (f[0] - me, f[1] - mn);
        c += Matrix2::new(de * de, de * dn, de * dn, dn * dn);
    }
    c /= k - 1.0;
    let mut depths: Vec<f64> = fits.iter().map(|f| f[2]).collect();
    depths.sort_by(f64::total_cmp);
    let q = |p: f64| depths[((p * (k - 1.0)).round() as usize).min(depths.len() - 1)];
    let depth95 = ((q(0.975) - q(0.025)) / 2.0).min(UNRESOLVED_M);
    let ellipse = ellipse_of(c).unwrap_or(Ellipse {
        semi_major_m: UNRESOLVED_M,
        semi_minor_m: UNRESOLVED_M,
        azimuth_deg: 0.0,
    });
    (ellipse, depth95)
}

/// Warnings about the ship's track as seen from the fit: too few replies, a straight line, all
/// from one side.
pub(super) fn geometry_warnings(kept: &[Observation], best: &LocalFit) -> Vec<String> {
    let mut w = Vec::new();
    if kept.len() < 10 {
        w.push(format!(
            "only {} replies: the bounds are rough (a survey has 30 or more)",
            kept.len()
        ));
    }
    let k = kept.len() as f64;
    let (me, mn) = (
        kept.iter().map(|o| o.east_m).sum::<f64>() / k,
        kept.iter().map(|o| o.north_m).sum::<f64>() / k,
    );
    let mut c = Matrix2::zeros();
    for o in kept {
        let (de, dn) = (o.east_m - me, o.north_m - mn);
        c += Matrix2::new(de * de, de * dn, de * dn, dn * dn) / k;
    }
    let (a, b, d) = (c[(0, 0)], c[(0, 1)], c[(1, 1)]);
    let half = ((a - d) / 2.0).hypot(b);
    let (l1, l2) = ((a + d) / 2.0 + half, ((a + d) / 2.0 - half).max(0.0));
    if l2.sqrt() < 0.05 * l1.sqrt() || l2.sqrt() < 20.0 {
        w.push(
            "the ship's track is a straight line: the position across it is not resolved \
             (steam a circle round the site)"
                .into(),
        );
    }
    let mut az: Vec<f64> = kept
        .iter()
        .map(|o| geo::azimuth_deg(o.east_m - best.m[0], o.north_m - best.m[1]))
        .collect();
    az.sort_by(f64::total_cmp);
    let mut gap = 360.0 - (az[az.len() - 1] - az[0]);
    for p in az.windows(2) {
        gap = f64::max(gap, p[1] - p[0]);
    }
    if gap > 180.0 {
        w.push(format!(
            "all replies come from one side of the site (a gap of {gap:.0}° in azimuth): the \
             position is poorly fixed"
        ));
    }
    w
}
