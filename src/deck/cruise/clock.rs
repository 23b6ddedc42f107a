//! The ship's clock and positions of a cruise: UTC times to and from text, and a position moved
//! by a drift offset.

use crate::physics::drift::Offset;

/// Mean Earth radius, m (IUGG), for moving a position by a few hundred metres.
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// `YYYY-MM-DDTHH:MMZ` of a time in seconds since 1970-01-01 00:00 UTC (proleptic Gregorian
/// calendar; days to civil date by the era arithmetic of H. Hinnant's `civil_from_days`).
pub fn utc_text(unix_s: i64) -> String {
    let days = unix_s.div_euclid(86_400);
    let secs = unix_s.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}Z",
        secs / 3600,
        (secs % 3600) / 60
    )
}

/// Seconds since 1970-01-01 00:00 UTC of `YYYY-MM-DDTHH:MM[:SS][Z]` (UTC, years 1970–2200);
/// `None` if the text is not such a time.
pub fn parse_utc(text: &str) -> Option<i64> {
    let t = text.trim().trim_end_matches('Z');
    let (date, time) = t.split_once('T').or_else(|| t.split_once(' '))?;
    let mut d = date.split('-').map(|x| x.parse::<i64>().ok());
    let (year, month, day) = (d.next()??, d.next()??, d.next()??);
    if d.next().is_some() {
        return None;
    }
    let mut c = time.split(':').map(|x| x.parse::<i64>().ok());
    let (hour, minute) = (c.next()??, c.next()??);
    let second = c.next().map_or(Some(0), |x| x)?;
    if c.next().is_some()
        || !(1970..=2200).contains(&year)
        || !(1..=12).contains(&month)
        || !(0..24).contains(&hour)
        || !(0..60).contains(&minute)
        || !(0..60).contains(&second)
    {
        return None;
    }
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let month_days = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !(1..=month_days[(month - 1) as usize]).contains(&day) {
        return None;
    }
    // Days from civil (the inverse of `utc_text`'s conversion).
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some(days * 86_400 + hour * 3600 + minute * 60 + second)
}

/// A position moved by `offset`, (degrees north, degrees east) on a sphere of the mean Earth
/// radius (a local flat-Earth step, exact to well under a metre over a few kilometres).
pub fn moved(latitude_deg: f64, longitude_deg: f64, offset: &Offset) -> (f64, f64) {
    let m_per_deg = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let lat = latitude_deg + offset.north_m / m_per_deg;
    let cos = latitude_deg.to_radians().cos().max(1e-6);
    let lon = longitude_deg + offset.east_m / (m_per_deg * cos);
    (lat, lon)
}
