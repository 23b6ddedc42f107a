//! Drift in the current: where the lander lands relative to the drop point, and where it
//! surfaces relative to the landing point.
//!
//! **Assumption.** The lander moves horizontally with the water at its depth: its horizontal
//! drag is large and its horizontal inertia relaxes in seconds, so it does not slip through the
//! water sideways (the vertical motion is the heave model's). Then the offset is
//! `∫ u(z(t)) dt = ∫ u(z) / v(z) dz` over the passage, with `u` the current vector and `v` the
//! quasi-steady vertical speed ([`super::dive::passage`]), plus `u` at the start times the
//! start-up lag. The current is interpolated linearly in depth in east and north components
//! (not in speed and direction, which would turn through the wrong way round).

use super::dive::{DepthGrid, WeightLaw};
use super::lander::DragCoefficients;
use super::water::interpolate;
use crate::mission::dive::CurrentSpec;

/// The current's east and north components on a depth grid's nodes, m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentGrid {
    /// Eastward component at each node, m/s.
    pub east_m_s: Vec<f64>,
    /// Northward component at each node, m/s.
    pub north_m_s: Vec<f64>,
}

impl CurrentGrid {
    /// The current of `spec` on `grid`'s nodes; `None` if the mission has no current profile.
    pub fn new(spec: &CurrentSpec, grid: &DepthGrid) -> Option<Self> {
        if spec.depth_m.is_empty() {
            return None;
        }
        let east: Vec<f64> = spec
            .speed_m_s
            .iter()
            .zip(&spec.toward_deg)
            .map(|(s, d)| s * d.to_radians().sin())
            .collect();
        let north: Vec<f64> = spec
            .speed_m_s
            .iter()
            .zip(&spec.toward_deg)
            .map(|(s, d)| s * d.to_radians().cos())
            .collect();
        let (mut he, mut hn) = (0, 0);
        Some(CurrentGrid {
            east_m_s: grid
                .depth_m
                .iter()
                .map(|&z| interpolate(&spec.depth_m, &east, z, &mut he))
                .collect(),
            north_m_s: grid
                .depth_m
                .iter()
                .map(|&z| interpolate(&spec.depth_m, &north, z, &mut hn))
                .collect(),
        })
    }
}

/// A horizontal offset, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Offset {
    /// Eastward, m.
    pub east_m: f64,
    /// Northward, m.
    pub north_m: f64,
}

impl Offset {
    /// Distance, m.
    pub fn distance_m(&self) -> f64 {
        self.east_m.hypot(self.north_m)
    }

    /// Bearing, degrees clockwise from true north in [0, 360) (0 for no offset).
    pub fn bearing_deg(&self) -> f64 {
        if self.distance_m() == 0.0 {
            return 0.0;
        }
        self.east_m
            .atan2(self.north_m)
            .to_degrees()
            .rem_euclid(360.0)
    }

    /// The sum of two offsets.
    pub fn plus(&self, other: &Offset) -> Offset {
        Offset {
            east_m: self.east_m + other.east_m,
            north_m: self.north_m + other.north_m,
        }
    }
}

/// The drift of one dive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    /// Landing point relative to the drop point.
    pub landing: Offset,
    /// Surfacing point relative to the landing point; `None` if it does not rise.
    pub surfacing: Option<Offset>,
}

impl Drift {
    /// Surfacing point relative to the drop point.
    pub fn surfacing_from_drop(&self) -> Option<Offset> {
        self.surfacing.map(|s| s.plus(&self.landing))
    }
}

/// The horizontal offset during a quasi-steady passage driven by `g·law` against `drag`,
/// downward from the surface or, with `upward`, from the seabed; `None` if it does not get
/// through. The vertical speed is the same as [`super::dive::passage`]'s.
#[allow(clippy::too_many_arguments)]
pub fn passage_offset(
    law: &WeightLaw,
    grid: &DepthGrid,
    current: &CurrentGrid,
    gravity_m_s2: f64,
    drag: &DragCoefficients,
    mass_kg: f64,
    upward: bool,
) -> Option<Offset> {
    let (q, l) = (drag.quadratic_n_s2_m2, drag.linear_n_s_m);
    if q.is_nan() || q <= 0.0 {
        return None;
    }
    let mut east = 0.0;
    let mut north = 0.0;
    let n = grid.depth_m.len();
    let mut start_speed = f64::NAN;
    for i in 0..n {
        let f = gravity_m_s2 * law.at(grid.density_kg_m3[i], grid.depth_m[i]);
        if f.is_nan() || f <= 0.0 {
            return None;
        }
        let inv_v = (l + (l * l + 4.0 * q * f).sqrt()) / (2.0 * f);
        if (upward && i + 1 == n) || (!upward && i == 0) {
            start_speed = 1.0 / inv_v;
        }
        east += grid.weight_m[i] * current.east_m_s[i] * inv_v;
        north += grid.weight_m[i] * current.north_m_s[i] * inv_v;
    }
    let s = if upward { n.checked_sub(1)? } else { 0 };
    let lag_s = mass_kg / (q * start_speed) * std::f64::consts::LN_2;
    Some(Offset {
        east_m: east + lag_s * current.east_m_s[s],
        north_m: north + lag_s * current.north_m_s[s],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::embedded;
    use crate::physics::{dive, lander, water};

    fn spec(speed: f64, toward: f64) -> CurrentSpec {
        CurrentSpec {
            depth_m: vec![0.0, 6000.0],
            speed_m_s: vec![speed, speed],
            toward_deg: vec![toward, toward],
        }
    }

    #[test]
    fn uniform_current_carries_the_lander_speed_times_time() {
        let m = embedded();
        let grid = dive::DepthGrid::new(&water::column(&m), 5133.0);
        let c = CurrentGrid::new(&spec(0.1, 90.0), &grid).expect("current");
        let law = dive::descent_law(&m, &m.design);
        let drag = lander::drag_coefficients(&m, &m.design);
        let mass = lander::total_mass_kg(&m, &m.design);
        let g = m.environment.gravity_m_s2;
        let o = passage_offset(&law, &grid, &c, g, &drag, mass, false).expect("lands");
        let t = dive::passage(&law, &grid, g, &drag, mass, 0.0, false)
            .expect("lands")
            .time_s;
        assert!((o.east_m - 0.1 * t).abs() < 1e-6 * t, "{o:?} vs {t}");
        assert!(o.north_m.abs() < 1e-9);
        assert!((o.bearing_deg() - 90.0).abs() < 1e-9);
    }

    #[test]
    fn components_interpolate_not_directions() {
        // East at the surface, west at 1000 m: halfway the current is zero, not north.
        let s = CurrentSpec {
            depth_m: vec![0.0, 1000.0],
            speed_m_s: vec![1.0, 1.0],
            toward_deg: vec![90.0, 270.0],
        };
        let m = embedded();
        let grid = dive::DepthGrid::new(&water::column(&m), 1000.0);
        let c = CurrentGrid::new(&s, &grid).expect("current");
        let mid = grid.depth_m.len() / 2;
        assert!(c.east_m_s[mid].abs() < 1e-12 && c.north_m_s[mid].abs() < 1e-12);
    }

    #[test]
    fn bearings_are_clockwise_from_north() {
        let o = |e: f64, n: f64| Offset {
            east_m: e,
            north_m: n,
        };
        assert!((o(0.0, 1.0).bearing_deg() - 0.0).abs() < 1e-12);
        assert!((o(1.0, 0.0).bearing_deg() - 90.0).abs() < 1e-12);
        assert!((o(0.0, -1.0).bearing_deg() - 180.0).abs() < 1e-12);
        assert!((o(-1.0, 0.0).bearing_deg() - 270.0).abs() < 1e-12);
        assert_eq!(o(0.0, 0.0).bearing_deg(), 0.0);
    }
}
