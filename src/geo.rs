//! Positions on the Earth, for the bridge: latitude and longitude to and from metres east and
//! north of a local origin, great-circle distances and bearings, degrees and decimal minutes as
//! mariners read them (`16°57.612'N 134°50.532'E`), and parsing of `LAT,LON` and of the
//! `D MM.MMMM H` fields of survey files and NMEA sentences. Pure: no I/O.
//!
//! The local frame is the tangent plane of a sphere of the IUGG mean radius at the origin
//! (equirectangular: east = R·Δλ·cos φ₀, north = R·Δφ). Over the few kilometres of a dive site
//! its error against the WGS-84 ellipsoid is below 0.5 % of the offset, well under the
//! metres-scale noise of a USBL fix or a GPS position; the same frame is used everywhere in
//! the program (live track, cruise, relocation), so positions agree with each other exactly.

use thiserror::Error;

/// Mean Earth radius, m (IUGG mean radius R₁ of the WGS-84 ellipsoid).
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;
/// Metres in a nautical mile (international definition, 1929).
pub const M_PER_NM: f64 = 1852.0;

/// A bad position.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeoError {
    /// A latitude outside ±90°.
    #[error("latitude {0} is outside -90 to 90 degrees")]
    Latitude(String),
    /// A longitude outside ±180°.
    #[error("longitude {0} is outside -180 to 180 degrees")]
    Longitude(String),
    /// Text that is not a position.
    #[error("{0}")]
    Syntax(String),
}

/// A position on the Earth, degrees (WGS-84 as GPS gives it; north and east positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatLon {
    /// Latitude, degrees north (−90 to 90).
    pub latitude_deg: f64,
    /// Longitude, degrees east (−180 to 180).
    pub longitude_deg: f64,
}

impl LatLon {
    /// A checked position: finite, latitude within ±90°, longitude within ±180°.
    pub fn new(latitude_deg: f64, longitude_deg: f64) -> Result<Self, GeoError> {
        if !latitude_deg.is_finite() || latitude_deg.abs() > 90.0 {
            return Err(GeoError::Latitude(format!("{latitude_deg}")));
        }
        if !longitude_deg.is_finite() || longitude_deg.abs() > 180.0 {
            return Err(GeoError::Longitude(format!("{longitude_deg}")));
        }
        Ok(LatLon {
            latitude_deg,
            longitude_deg,
        })
    }

    /// The point `east_m`, `north_m` from this one in its local tangent plane (the inverse of
    /// [`LatLon::en_of`]); the longitude is wrapped into −180…180°, the latitude held to ±90°.
    pub fn offset_m(self, east_m: f64, north_m: f64) -> LatLon {
        let cos_lat = self.latitude_deg.to_radians().cos().max(1e-9);
        let latitude_deg =
            (self.latitude_deg + (north_m / EARTH_RADIUS_M).to_degrees()).clamp(-90.0, 90.0);
        let longitude_deg = wrap_longitude_deg(
            self.longitude_deg + (east_m / (EARTH_RADIUS_M * cos_lat)).to_degrees(),
        );
        LatLon {
            latitude_deg,
            longitude_deg,
        }
    }

    /// Metres east and north of this point to `other`, in this point's tangent plane (the
    /// longitude difference taken the short way round, across the antimeridian too).
    pub fn en_of(self, other: LatLon) -> (f64, f64) {
        let dlon = wrap_longitude_deg(other.longitude_deg - self.longitude_deg);
        let east = EARTH_RADIUS_M * dlon.to_radians() * self.latitude_deg.to_radians().cos();
        let north = EARTH_RADIUS_M * (other.latitude_deg - self.latitude_deg).to_radians();
        (east, north)
    }

    /// Great-circle distance to `other`, m (haversine on the mean sphere).
    pub fn distance_m(self, other: LatLon) -> f64 {
        let (p1, p2) = (
            self.latitude_deg.to_radians(),
            other.latitude_deg.to_radians(),
        );
        let dp = p2 - p1;
        let dl = wrap_longitude_deg(other.longitude_deg - self.longitude_deg).to_radians();
        let a = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
        2.0 * EARTH_RADIUS_M * a.sqrt().min(1.0).asin()
    }

    /// Initial great-circle bearing to `other`, degrees clockwise from true north (0–360).
    pub fn bearing_deg(self, other: LatLon) -> f64 {
        let (p1, p2) = (
            self.latitude_deg.to_radians(),
            other.latitude_deg.to_radians(),
        );
        let dl = wrap_longitude_deg(other.longitude_deg - self.longitude_deg).to_radians();
        let y = dl.sin() * p2.cos();
        let x = p1.cos() * p2.sin() - p1.sin() * p2.cos() * dl.cos();
        azimuth_deg(y, x)
    }
}

/// A longitude wrapped into −180…180°.
pub fn wrap_longitude_deg(longitude_deg: f64) -> f64 {
    let w = (longitude_deg + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 && longitude_deg > 0.0 {
        180.0
    } else {
        w
    }
}

/// The azimuth of a vector with `east` and `north` components, degrees clockwise from north
/// (0 ≤ azimuth < 360; 0 for a zero vector).
pub fn azimuth_deg(east: f64, north: f64) -> f64 {
    if east == 0.0 && north == 0.0 {
        return 0.0;
    }
    let a = east.atan2(north).to_degrees().rem_euclid(360.0);
    if a >= 360.0 { 0.0 } else { a }
}

/// Whole degrees and thousandths of a minute of `|value_deg|`, rounded once, so that 59.9996'
/// carries into the next degree instead of printing as 60.000'.
fn degrees_milliminutes(value_deg: f64) -> (u64, u64) {
    let total = (value_deg.abs() * 60_000.0).round() as u64;
    (total / 60_000, total % 60_000)
}

/// A latitude in degrees and decimal minutes, as mariners read it: `16°57.612'N`.
pub fn latitude_dm(latitude_deg: f64) -> String {
    let (d, mm) = degrees_milliminutes(latitude_deg);
    let h = if latitude_deg < 0.0 && mm + d > 0 {
        'S'
    } else {
        'N'
    };
    format!("{d}°{:02}.{:03}'{h}", mm / 1000, mm % 1000)
}

/// A longitude in degrees and decimal minutes: `134°50.532'E`.
pub fn longitude_dm(longitude_deg: f64) -> String {
    let (d, mm) = degrees_milliminutes(longitude_deg);
    let h = if longitude_deg < 0.0 && mm + d > 0 {
        'W'
    } else {
        'E'
    };
    format!("{d}°{:02}.{:03}'{h}", mm / 1000, mm % 1000)
}

/// A position in degrees and decimal minutes: `16°57.612'N 134°50.532'E`.
pub fn format_dm(p: LatLon) -> String {
    format!(
        "{} {}",
        latitude_dm(p.latitude_deg),
        longitude_dm(p.longitude_deg)
    )
}

/// `LAT,LON` in decimal degrees (`-6.29008,-131.90778`), as given on the command line; the
/// error names the allowed range.
pub fn parse_lat_lon(text: &str) -> Result<LatLon, GeoError> {
    let syntax = || {
        GeoError::Syntax(format!(
            "`{}` is not a position: give LAT,LON in decimal degrees (north and east positive), \
             e.g. -6.29008,-131.90778",
            text.escape_debug()
        ))
    };
    let (lat, lon) = text.split_once(',').ok_or_else(syntax)?;
    let lat: f64 = lat.trim().parse().map_err(|_| syntax())?;
    let lon: f64 = lon.trim().parse().map_err(|_| syntax())?;
    LatLon::new(lat, lon)
}

/// Which coordinate a degrees-and-minutes field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Latitude: hemisphere `N` or `S`, at most 90°.
    Latitude,
    /// Longitude: hemisphere `E` or `W`, at most 180°.
    Longitude,
}

/// A `D MM.MMMM H` field (`6 17.5082 S`, `091 48.5609 W`, or `6°17.5082'S`) as signed decimal
/// degrees; minutes must be below 60 and the result within the axis's range.
pub fn parse_dm(text: &str, axis: Axis) -> Result<f64, GeoError> {
    let syntax = |why: &str| {
        GeoError::Syntax(format!(
            "`{}` is not a {}: {why} (expected degrees, decimal minutes and {}, e.g. `{}`)",
            text.escape_debug(),
            match axis {
                Axis::Latitude => "latitude",
                Axis::Longitude => "longitude",
            },
            match axis {
                Axis::Latitude => "N or S",
                Axis::Longitude => "E or W",
            },
            match axis {
                Axis::Latitude => "6 17.5082 S",
                Axis::Longitude => "131 54.2578 W",
            },
        ))
    };
    let cleaned: String = text
        .chars()
        .map(|c| if c == '°' || c == '\'' { ' ' } else { c })
        .collect();
    let t = cleaned.trim();
    let h = t.chars().last().ok_or_else(|| syntax("it is empty"))?;
    let sign = match (axis, h.to_ascii_uppercase()) {
        (Axis::Latitude, 'N') | (Axis::Longitude, 'E') => 1.0,
        (Axis::Latitude, 'S') | (Axis::Longitude, 'W') => -1.0,
        _ => return Err(syntax("no hemisphere letter at its end")),
    };
    let mut parts = t[..t.len() - h.len_utf8()].split_whitespace();
    let (Some(d), Some(m), None) = (parts.next(), parts.next(), parts.next()) else {
        return Err(syntax("it needs degrees and minutes apart"));
    };
    let d: u32 = d
        .parse()
        .map_err(|_| syntax("the degrees are not a whole number"))?;
    let m: f64 = m
        .parse()
        .map_err(|_| syntax("the minutes are not a number"))?;
    if !(0.0..60.0).contains(&m) {
        return Err(syntax("the minutes are not within 0 to 60"));
    }
    let value = sign * (f64::from(d) + m / 60.0);
    match axis {
        Axis::Latitude if value.abs() > 90.0 => Err(GeoError::Latitude(t.to_string())),
        Axis::Longitude if value.abs() > 180.0 => Err(GeoError::Longitude(t.to_string())),
        _ => Ok(value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_and_minutes_as_mariners_write_them() {
        assert_eq!(
            format_dm(LatLon::new(16.9602, 134.8422).unwrap()),
            "16°57.612'N 134°50.532'E"
        );
        assert_eq!(latitude_dm(-6.29162), "6°17.497'S");
        assert_eq!(longitude_dm(-131.91041), "131°54.625'W");
        // 59.9996' carries into the next degree.
        assert_eq!(latitude_dm(10.0 + 59.9996 / 60.0), "11°00.000'N");
        assert_eq!(latitude_dm(-0.0), "0°00.000'N");
    }

    #[test]
    fn survey_fields_parse_back() {
        let lat = parse_dm("6 17.5082 S", Axis::Latitude).unwrap();
        assert!((lat + (6.0 + 17.5082 / 60.0)).abs() < 1e-12);
        let lon = parse_dm("091 48.5609 W", Axis::Longitude).unwrap();
        assert!((lon + (91.0 + 48.5609 / 60.0)).abs() < 1e-12);
        assert!(parse_dm("6 17.5 E", Axis::Latitude).is_err());
        assert!(parse_dm("6 61.0 N", Axis::Latitude).is_err());
        assert!(parse_dm("95 1.0 N", Axis::Latitude).is_err());
        assert!(parse_dm("181 0.0 W", Axis::Longitude).is_err());
        assert!(parse_dm("", Axis::Latitude).is_err());
        assert!(parse_dm("6°17.5082'S", Axis::Latitude).is_ok());
    }

    #[test]
    fn command_line_positions_are_checked() {
        let p = parse_lat_lon("-6.29008,-131.90778").unwrap();
        assert_eq!(p.latitude_deg, -6.29008);
        assert!(matches!(parse_lat_lon("91,0"), Err(GeoError::Latitude(_))));
        assert!(matches!(
            parse_lat_lon("0,180.5"),
            Err(GeoError::Longitude(_))
        ));
        assert!(parse_lat_lon("nan,0").is_err());
        assert!(
            parse_lat_lon("12.5")
                .unwrap_err()
                .to_string()
                .contains("LAT,LON")
        );
    }

    #[test]
    fn local_offsets_round_trip_and_agree_with_great_circles() {
        let o = LatLon::new(-6.29008, -131.90778).unwrap();
        let p = o.offset_m(-291.2, -170.4);
        let (e, n) = o.en_of(p);
        assert!(
            (e + 291.2).abs() < 0.01 && (n + 170.4).abs() < 0.01,
            "{e} {n}"
        );
        let d = o.distance_m(p);
        assert!((d - (291.2f64.hypot(170.4))).abs() < 0.05, "{d}");
        let az = o.bearing_deg(p);
        assert!((az - azimuth_deg(-291.2, -170.4)).abs() < 0.01, "{az}");
        // One nautical mile of latitude is one minute of arc within 0.2 %.
        let north = LatLon::new(0.0, 0.0).unwrap().offset_m(0.0, M_PER_NM);
        assert!((north.latitude_deg * 60.0 - 1.0).abs() < 2e-3);
    }

    #[test]
    fn the_antimeridian_is_crossed_the_short_way() {
        let a = LatLon::new(10.0, 179.999).unwrap();
        let b = LatLon::new(10.0, -179.999).unwrap();
        let (e, _) = a.en_of(b);
        assert!(e > 0.0 && e < 500.0, "{e}");
        assert!(a.distance_m(b) < 500.0);
        let c = a.offset_m(1000.0, 0.0);
        assert!(c.longitude_deg < -179.0, "{c:?}");
        assert_eq!(wrap_longitude_deg(180.0), 180.0);
        assert_eq!(wrap_longitude_deg(-180.0), -180.0);
        assert_eq!(azimuth_deg(0.0, -1.0), 180.0);
        assert_eq!(azimuth_deg(-1.0, 0.0), 270.0);
    }
}
