//! The sound speed for a deck box's slant ranges: the harmonic mean over depth of the mission's
//! water column, `c̄ = L / ∫₀ᴸ dz/c(z)` (a ping's one-way time over the depth is `∫ dz/c`), with
//! `c` by TEOS-10 (`gsw::sound_speed`, the 75-term polynomial of Roquet et al. 2015, from
//! Absolute Salinity, Conservative Temperature and pressure by `gsw::p_from_z`). A slanted
//! path samples the same layers, so the vertical mean is what ob_inst_survey-style ranging
//! needs.

use crate::mission::Mission;
use crate::mission::dive::{SalinityScale, TemperatureScale, WaterModel};

/// Depth step of the integral, m.
const STEP_M: f64 = 10.0;

/// The harmonic-mean sound speed from the surface to `depth_m`, m/s, when the mission's water
/// is a profile (`teos10` or a cast); `None` for constant water or a profile TEOS-10 refuses.
pub fn harmonic_mean_m_s(mission: &Mission, depth_m: f64) -> Option<f64> {
    let w = &mission.water;
    if w.model == WaterModel::Constant || w.depth_m.len() < 2 || depth_m.is_nan() || depth_m <= 0.0
    {
        return None;
    }
    let n = (depth_m / STEP_M).ceil().clamp(1.0, 2000.0) as usize;
    let dz = depth_m / n as f64;
    let mut slowness = 0.0;
    for i in 0..n {
        let z = (i as f64 + 0.5) * dz;
        let j = w
            .depth_m
            .partition_point(|d| *d <= z)
            .clamp(1, w.depth_m.len() - 1);
        let (z0, z1) = (w.depth_m[j - 1], w.depth_m[j]);
        let u = if z1 > z0 {
            ((z - z0) / (z1 - z0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let lerp = |v: &[f64]| v.get(j - 1).zip(v.get(j)).map(|(a, b)| a + u * (b - a));
        let (s, t) = (lerp(&w.salinity)?, lerp(&w.temperature_c)?);
        let sa = match w.salinity_scale {
            SalinityScale::Absolute => s,
            SalinityScale::Practical => gsw::conversions::sr_from_sp(s),
        };
        let ct = match w.temperature_scale {
            TemperatureScale::Conservative => t,
            TemperatureScale::Potential => gsw::conversions::ct_from_pt(sa, t).ok()?,
        };
        let p = gsw::conversions::p_from_z(-z, w.latitude_deg, None, None).ok()?;
        let c = gsw::volume::sound_speed(sa, ct, p).ok()?;
        if !(1300.0..=1700.0).contains(&c) {
            return None;
        }
        slowness += dz / c;
    }
    Some(depth_m / slowness)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_profile_gives_a_sound_speed_of_the_ocean() {
        let mut m = crate::mission::embedded();
        assert_eq!(harmonic_mean_m_s(&m, 5133.0), None);
        m.water.model = WaterModel::Teos10;
        m.water.latitude_deg = 17.0;
        m.water.depth_m = vec![0.0, 200.0, 1000.0, 6000.0];
        m.water.salinity = vec![34.8, 34.9, 34.5, 34.7];
        m.water.temperature_c = vec![28.0, 18.0, 4.5, 1.5];
        let c = harmonic_mean_m_s(&m, 5133.0).expect("a profile");
        // Western Pacific profiles average 1490–1510 m/s over 5 km (warm top, fast deep water).
        assert!((1480.0..1520.0).contains(&c), "{c}");
        let shallow = harmonic_mean_m_s(&m, 100.0).expect("a profile");
        assert!(shallow > 1530.0, "warm surface water is fast: {shallow}");
    }
}
