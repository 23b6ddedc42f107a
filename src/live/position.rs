//! Latitude and longitude of the live positions, for the bridge: the lander, its predicted
//! landing point and its predicted surfacing point, from the estimator's metres east and north
//! of the drop point and the track's geographic origin (the ship's GPS at the drop). Pure: the
//! one place the live view turns its local frame into degrees ([`crate::geo::LatLon::offset_m`],
//! the inverse of the track's equirectangular frame).

use serde::Serialize;

use super::estimate::Estimate;
use crate::geo::{self, LatLon};

/// Decimal places of a degree kept in JSON: 1e-7° is 1.1 cm of latitude, far below a fix's
/// metres of noise, and keeps the float noise of the conversion out of the records.
const JSON_DEGREE_DECIMALS: i32 = 7;

/// The position `east_m`, `north_m` of `origin`, when the origin and both offsets are known.
pub fn lat_lon(origin: Option<LatLon>, en: Option<(f64, f64)>) -> Option<LatLon> {
    let (origin, (east_m, north_m)) = (origin?, en?);
    (east_m.is_finite() && north_m.is_finite()).then(|| origin.offset_m(east_m, north_m))
}

/// Both offsets of a pair of options, when both are known.
pub fn pair(east_m: Option<f64>, north_m: Option<f64>) -> Option<(f64, f64)> {
    Some((east_m?, north_m?))
}

/// The position in degrees and decimal minutes (`16°57.612'N 134°50.532'E`), when known.
pub fn dm(origin: Option<LatLon>, en: Option<(f64, f64)>) -> Option<String> {
    lat_lon(origin, en).map(geo::format_dm)
}

/// Degrees rounded to [`JSON_DEGREE_DECIMALS`].
fn rounded_deg(value_deg: f64) -> f64 {
    let scale = 10f64.powi(JSON_DEGREE_DECIMALS);
    (value_deg * scale).round() / scale
}

/// The latitude and the longitude of a position as rounded JSON numbers, or two nulls.
fn split(p: Option<LatLon>) -> (Option<f64>, Option<f64>) {
    match p {
        Some(p) => (
            Some(rounded_deg(p.latitude_deg)),
            Some(rounded_deg(p.longitude_deg)),
        ),
        None => (None, None),
    }
}

/// The live positions in decimal degrees (north and east positive, WGS-84 as the ship's GPS
/// gives them), each `null` in JSON when not known; flattened into the live JSON records.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Positions {
    /// The drop point (the origin of every east and north), degrees north.
    pub drop_latitude_deg: Option<f64>,
    /// The drop point, degrees east.
    pub drop_longitude_deg: Option<f64>,
    /// The lander (this fix, or the last placed fix in the summary), degrees north.
    pub latitude_deg: Option<f64>,
    /// The lander, degrees east.
    pub longitude_deg: Option<f64>,
    /// The predicted (or observed) landing point, degrees north.
    pub landing_latitude_deg: Option<f64>,
    /// The landing point, degrees east.
    pub landing_longitude_deg: Option<f64>,
    /// The predicted (or observed) surfacing point, degrees north.
    pub surface_latitude_deg: Option<f64>,
    /// The surfacing point, degrees east.
    pub surface_longitude_deg: Option<f64>,
}

impl Positions {
    /// The positions of the lander at `lander_en` and of the estimate's landing and surfacing
    /// points, all metres east and north of `origin`.
    pub fn new(origin: Option<LatLon>, lander_en: Option<(f64, f64)>, e: &Estimate) -> Self {
        let (drop_latitude_deg, drop_longitude_deg) = split(origin);
        let (latitude_deg, longitude_deg) = split(lat_lon(origin, lander_en));
        let landing = pair(e.landing_east_m, e.landing_north_m);
        let (landing_latitude_deg, landing_longitude_deg) = split(lat_lon(origin, landing));
        let surface = pair(e.surface_east_m, e.surface_north_m);
        let (surface_latitude_deg, surface_longitude_deg) = split(lat_lon(origin, surface));
        Positions {
            drop_latitude_deg,
            drop_longitude_deg,
            latitude_deg,
            longitude_deg,
            landing_latitude_deg,
            landing_longitude_deg,
            surface_latitude_deg,
            surface_longitude_deg,
        }
    }

    /// The landing point, when known.
    pub fn landing(&self) -> Option<LatLon> {
        LatLon::new(self.landing_latitude_deg?, self.landing_longitude_deg?).ok()
    }

    /// The surfacing point, when known.
    pub fn surface(&self) -> Option<LatLon> {
        LatLon::new(self.surface_latitude_deg?, self.surface_longitude_deg?).ok()
    }

    /// The lander, when known.
    pub fn lander(&self) -> Option<LatLon> {
        LatLon::new(self.latitude_deg?, self.longitude_deg?).ok()
    }

    /// The drop point, when known.
    pub fn drop(&self) -> Option<LatLon> {
        LatLon::new(self.drop_latitude_deg?, self.drop_longitude_deg?).ok()
    }
}

/// The end-of-input summary's position lines in degrees and decimal minutes, labels aligned:
/// the drop point, the landing point (`predicted` until `landed`) and the surfacing point
/// (`predicted` until `surfaced`), each after a newline and two spaces; empty when none is
/// known. At most 52 columns.
pub fn summary_text(p: &Positions, landed: bool, surfaced: bool) -> String {
    let landing = if landed {
        "landing point"
    } else {
        "predicted landing point"
    };
    let surface = if surfaced {
        "surfacing point"
    } else {
        "predicted surfacing point"
    };
    let rows: Vec<(&str, LatLon)> = [
        ("drop point", p.drop()),
        (landing, p.landing()),
        (surface, p.surface()),
    ]
    .into_iter()
    .filter_map(|(what, at)| Some((what, at?)))
    .collect();
    let width = rows.iter().map(|(w, _)| w.len()).max().unwrap_or(0);
    rows.iter()
        .map(|(what, at)| format!("\n  {what:<width$} {}", geo::format_dm(*at)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_degrees_and_unknowns_stay_unknown() {
        let o = LatLon::new(16.9602, 134.8422).ok();
        let e = Estimate {
            landing_east_m: Some(430.0),
            landing_north_m: Some(323.0),
            surface_east_m: Some(600.0),
            surface_north_m: None,
            ..Estimate::default()
        };
        let p = Positions::new(o, Some((-1852.0, 0.0)), &e);
        assert_eq!(p.drop_latitude_deg, Some(16.9602));
        let landing = p.landing().expect("landing known");
        let (east, north) = o.unwrap().en_of(landing);
        assert!((east - 430.0).abs() < 0.05 && (north - 323.0).abs() < 0.05);
        // Half the surfacing point is unknown: both its coordinates are.
        assert_eq!(
            (p.surface_latitude_deg, p.surface_longitude_deg),
            (None, None)
        );
        // A nautical mile west at 17°N is 1/cos(17°) minutes of longitude.
        let west = p.lander().expect("lander known");
        let minutes = (west.longitude_deg - 134.8422) * 60.0;
        assert!((minutes + 1.0 / 16.9602f64.to_radians().cos()).abs() < 2e-3);
        // Rounded to 1e-7 degrees.
        let lat = p.landing_latitude_deg.unwrap();
        assert_eq!(lat, (lat * 1e7).round() / 1e7);
        // No origin: nothing in degrees.
        assert_eq!(
            Positions::new(None, Some((1.0, 1.0)), &e),
            Positions::default()
        );
        assert_eq!(lat_lon(o, Some((f64::NAN, 0.0))), None);
        assert_eq!(
            dm(o, Some((0.0, 0.0))).as_deref(),
            Some("16°57.612'N 134°50.532'E")
        );
        // The summary's lines, aligned; the unknown surfacing point left out.
        assert_eq!(
            summary_text(&p, true, false),
            "\n  drop point    16°57.612'N 134°50.532'E\n  landing point 16°57.786'N 134°50.775'E"
        );
        assert_eq!(summary_text(&Positions::default(), true, true), "");
    }
}
