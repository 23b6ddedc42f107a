//! The header of a `.cnv` file: lines, text decoding, positions, times and `# name` lines,
//! read up to the `*END*` line into a [`Head`].

use super::{CnvError, Column, Header, Interval, MAX_COLUMNS, MAX_SCANS, fail};

/// Decodes one header line: UTF-8 when valid, else Latin-1 (each byte one code point).
pub(super) fn decode(bytes: &[u8]) -> String {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => bytes.iter().map(|&b| char::from(b)).collect(),
    }
}

/// Splits into lines (LF or CRLF), keeping whether the last line ended with a newline.
pub(super) fn lines(bytes: &[u8]) -> (Vec<&[u8]>, bool) {
    let mut out: Vec<&[u8]> = Vec::new();
    let mut start = 0;
    for end in memchr::memchr_iter(b'\n', bytes) {
        let l = &bytes[start..end];
        out.push(l.strip_suffix(b"\r").unwrap_or(l));
        start = end + 1;
    }
    let terminated = start == bytes.len() && !bytes.is_empty();
    if start < bytes.len() || bytes.is_empty() {
        let l = &bytes[start..];
        out.push(l.strip_suffix(b"\r").unwrap_or(l));
    }
    (out, terminated)
}

/// `DD MM.MM H` (NMEA header position: degrees, decimal minutes, hemisphere) in degrees;
/// also `DD MM.MMH` and decimal degrees with a hemisphere or sign.
pub(super) fn parse_position(
    text: &str,
    max_deg: f64,
    positive: char,
    negative: char,
) -> Option<f64> {
    let t = text.trim();
    let (body, sign) = match t.chars().last() {
        Some(c) if c.eq_ignore_ascii_case(&positive) => (&t[..t.len() - 1], 1.0),
        Some(c) if c.eq_ignore_ascii_case(&negative) => (&t[..t.len() - 1], -1.0),
        _ => (t, 1.0),
    };
    let parts: Vec<&str> = body.split_whitespace().collect();
    let deg = match parts.as_slice() {
        [d, m] => {
            let d: f64 = d.parse().ok()?;
            let m: f64 = m.parse().ok()?;
            if !(0.0..60.0).contains(&m) || d < 0.0 || d.fract() != 0.0 {
                return None;
            }
            d + m / 60.0
        }
        [d] => d.parse::<f64>().ok()?,
        _ => return None,
    };
    let v = sign * deg;
    (v.is_finite() && v.abs() <= max_deg).then_some(v)
}

/// `Jul 11 2012  14:25:43` → `2012-07-11T14:25:43Z`.
pub(super) fn parse_time(text: &str) -> Option<String> {
    const MONTHS: [&str; 12] = [
        "jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec",
    ];
    let body = text.split('[').next().unwrap_or("");
    let p: Vec<&str> = body.split_whitespace().collect();
    let [mon, day, year, time] = p.as_slice() else {
        return None;
    };
    let month = MONTHS
        .iter()
        .position(|m| mon.get(..3).is_some_and(|p| p.eq_ignore_ascii_case(m)))?
        + 1;
    let day: u32 = day.parse().ok()?;
    let year: u32 = year.parse().ok()?;
    let hms: Vec<u32> = time
        .split(':')
        .map(|v| v.parse().ok())
        .collect::<Option<_>>()?;
    let [h, mi, s] = hms.as_slice() else {
        return None;
    };
    let ok = (1..=31).contains(&day) && (1900..=2200).contains(&year) && *h < 24 && *mi < 60;
    (ok && *s < 61).then(|| format!("{year:04}-{month:02}-{day:02}T{h:02}:{mi:02}:{s:02}Z"))
}

/// `# name N = short: long [unit]`.
pub(super) fn parse_name(line_no: usize, rest: &str) -> Result<Column, CnvError> {
    let Some((n, def)) = rest.split_once('=') else {
        return fail(
            line_no,
            "`# name` line without `=` (want `# name N = short: long`)",
        );
    };
    let Ok(index) = n.trim().parse::<usize>() else {
        return fail(
            line_no,
            format!("`# name {}`: the column number is not an integer", n.trim()),
        );
    };
    let (short, long) = match def.split_once(':') {
        Some((s, l)) => (s.trim(), l.trim()),
        None => (def.trim(), ""),
    };
    if short.is_empty() {
        return fail(line_no, format!("`# name {index}` has no short name"));
    }
    let (long, unit) = match (long.rfind('['), long.ends_with(']')) {
        (Some(i), true) => (
            long[..i].trim().to_string(),
            Some(long[i + 1..long.len() - 1].trim().to_string()),
        ),
        _ => (long.to_string(), None),
    };
    Ok(Column {
        index,
        short: short.to_string(),
        long,
        unit,
    })
}

/// What the header says, checked: columns sorted and numbered 0..n, `# nquan` agreeing.
#[derive(Debug, Default)]
pub(super) struct Head {
    /// The `*`/`**` header, its position filled from the NMEA or the user header.
    pub header: Header,
    /// Every `# name` column, by index.
    pub columns: Vec<Column>,
    /// `# nvalues` and its line.
    pub nvalues: Option<(usize, usize)>,
    /// `# bad_flag`.
    pub bad_flag: Option<f64>,
    /// `# interval`.
    pub interval: Option<Interval>,
    /// Line of `*END*`, 1-based.
    pub end_line: usize,
    nquan: Option<(usize, usize)>,
    start_time: Option<String>,
    user_lat: Option<f64>,
    user_lon: Option<f64>,
}

/// Reads the header lines up to `*END*` and checks what they declare.
pub(super) fn read(all: &[&[u8]]) -> Result<Head, CnvError> {
    let mut head = Head::default();
    let mut end_line = None;
    for (i, raw) in all.iter().enumerate() {
        let no = i + 1;
        let text = decode(raw);
        let t = text.trim_end();
        if t == "*END*" {
            end_line = Some(no);
            break;
        }
        if let Some(rest) = t.strip_prefix("**") {
            head.user_line(rest);
        } else if let Some(rest) = t.strip_prefix('*') {
            head.instrument_line(no, rest)?;
        } else if let Some(rest) = t.strip_prefix('#') {
            head.configuration_line(no, rest.trim_start())?;
        } else if !t.trim().is_empty() {
            let shown: String = t.chars().take(40).collect();
            return fail(
                no,
                format!(
                    "`{shown}` is not a header line (`*`, `**` or `#`): no line `*END*` ends the header before it"
                ),
            );
        }
    }
    let Some(end_line) = end_line else {
        return fail(
            all.len(),
            "no line `*END*` ends the header: the file is not a complete Sea-Bird .cnv",
        );
    };
    head.end_line = end_line;
    head.finish()?;
    Ok(head)
}

impl Head {
    /// `** key: value` (ship, station, cruise, a typed position).
    fn user_line(&mut self, rest: &str) {
        let (k, v) = rest.split_once(':').unwrap_or((rest, ""));
        let v = v.trim().to_string();
        match k.trim().to_ascii_lowercase().as_str() {
            "ship" | "vessel" => self.header.ship = Some(v),
            "station" => self.header.station = Some(v),
            "cruise" => self.header.cruise = Some(v),
            "latitude" | "lat" => self.user_lat = parse_position(&v, 90.0, 'N', 'S'),
            "longitude" | "lon" => self.user_lon = parse_position(&v, 180.0, 'E', 'W'),
            _ => {}
        }
    }

    /// `* key = value` (the instrument, the file name, the NMEA position and time).
    fn instrument_line(&mut self, no: usize, rest: &str) -> Result<(), CnvError> {
        let header = &mut self.header;
        if header.instrument.is_none() {
            header.instrument = Some(rest.trim().trim_end_matches(':').to_string());
        }
        let Some((k, v)) = rest.split_once('=') else {
            return Ok(());
        };
        let v = v.trim();
        match k.trim() {
            "FileName" => header.file_name = Some(v.to_string()),
            "NMEA Latitude" => {
                header.latitude_deg =
                    Some(parse_position(v, 90.0, 'N', 'S').ok_or_else(|| CnvError {
                        line: no,
                        message: format!(
                            "NMEA Latitude `{v}` is not `DD MM.MM N|S` (0–90°, minutes < 60)"
                        ),
                    })?);
            }
            "NMEA Longitude" => {
                header.longitude_deg =
                    Some(parse_position(v, 180.0, 'E', 'W').ok_or_else(|| CnvError {
                        line: no,
                        message: format!(
                            "NMEA Longitude `{v}` is not `DDD MM.MM E|W` (0–180°, minutes < 60)"
                        ),
                    })?);
            }
            "NMEA UTC (Time)" => header.time_utc = parse_time(v),
            _ => {}
        }
        Ok(())
    }

    /// `# name N = ...` and `# key = value` (column count, scan count, bad flag, interval).
    fn configuration_line(&mut self, no: usize, rest: &str) -> Result<(), CnvError> {
        if let Some(r) = rest.strip_prefix("name ") {
            if self.columns.len() >= MAX_COLUMNS {
                return fail(no, format!("more than {MAX_COLUMNS} `# name` lines"));
            }
            let c = parse_name(no, r)?;
            if self.columns.iter().any(|o| o.index == c.index) {
                return fail(no, format!("`# name {}` is declared twice", c.index));
            }
            self.columns.push(c);
            return Ok(());
        }
        let Some((k, v)) = rest.split_once('=') else {
            return Ok(());
        };
        let v = v.trim();
        match k.trim() {
            "nquan" => match v.parse::<usize>() {
                Ok(n) if (1..=MAX_COLUMNS).contains(&n) => self.nquan = Some((n, no)),
                _ => {
                    return fail(
                        no,
                        format!("`# nquan = {v}`: want a column count 1–{MAX_COLUMNS}"),
                    );
                }
            },
            "nvalues" => match v.parse::<usize>() {
                Ok(n) if n <= MAX_SCANS => self.nvalues = Some((n, no)),
                _ => {
                    return fail(
                        no,
                        format!("`# nvalues = {v}`: want a scan count 0–{MAX_SCANS}"),
                    );
                }
            },
            "bad_flag" => match v.parse::<f64>() {
                Ok(b) if b.is_finite() => self.bad_flag = Some(b),
                _ => return fail(no, format!("`# bad_flag = {v}` is not a number")),
            },
            "interval" => {
                if let Some((u, x)) = v.split_once(':')
                    && let Ok(x) = x.trim().parse::<f64>()
                {
                    self.interval = Some(Interval {
                        unit: u.trim().to_string(),
                        value: x,
                    });
                }
            }
            "start_time" => self.start_time = parse_time(v),
            _ => {}
        }
        Ok(())
    }

    /// After `*END*`: the columns numbered 0..n as `# nquan` says, the time and the position.
    fn finish(&mut self) -> Result<(), CnvError> {
        let end_line = self.end_line;
        let columns = &mut self.columns;
        if columns.is_empty() {
            return fail(
                end_line,
                "no `# name N = short: long` lines: the columns are unknown",
            );
        }
        columns.sort_by_key(|c| c.index);
        let n = columns.len();
        if let Some((q, qline)) = self.nquan
            && q != n
        {
            return fail(
                qline,
                format!("`# nquan = {q}` but {n} `# name` lines are given"),
            );
        }
        if let Some(c) = columns.iter().enumerate().find(|(i, c)| c.index != *i) {
            return fail(
                end_line,
                format!(
                    "`# name` numbers are not 0..{}: column {} is missing",
                    n - 1,
                    c.0
                ),
            );
        }
        let header = &mut self.header;
        if header.time_utc.is_none() {
            header.time_utc = self.start_time.take();
        }
        if header.latitude_deg.is_none()
            && let (Some(a), Some(o)) = (self.user_lat, self.user_lon)
        {
            header.latitude_deg = Some(a);
            header.longitude_deg = Some(o);
            header.position_source = Some("user header".to_string());
        } else if header.latitude_deg.is_some() {
            header.position_source = Some("NMEA header".to_string());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_times_parse() {
        let lat = parse_position("28 50.98 N", 90.0, 'N', 'S').expect("lat");
        assert!((lat - (28.0 + 50.98 / 60.0)).abs() < 1e-12);
        let lon = parse_position("090 30.00 W", 180.0, 'E', 'W').expect("lon");
        assert!((lon + 90.5).abs() < 1e-12);
        assert_eq!(parse_position("28 75.00 N", 90.0, 'N', 'S'), None);
        assert_eq!(parse_position("95 00.00 N", 90.0, 'N', 'S'), None);
        assert_eq!(
            parse_time("Jul 11 2012  14:25:43").as_deref(),
            Some("2012-07-11T14:25:43Z")
        );
        assert_eq!(
            parse_time("Jul 12 2013 12:59:29 [NMEA time, first data scan]").as_deref(),
            Some("2013-07-12T12:59:29Z")
        );
        assert_eq!(parse_time("sometime"), None);
        assert_eq!(parse_time("éé 11 2012 14:25:43"), None);
    }

    #[test]
    fn name_lines_give_short_long_and_unit() {
        let c = parse_name(5, "3 = c0S/m: Conductivity [S/m]").expect("ok");
        assert_eq!(
            (
                c.index,
                c.short.as_str(),
                c.long.as_str(),
                c.unit.as_deref()
            ),
            (3, "c0S/m", "Conductivity", Some("S/m"))
        );
        let f = parse_name(5, "29 = flag:  0.000e+00").expect("ok");
        assert_eq!((f.short.as_str(), f.unit), ("flag", None));
        assert!(parse_name(7, "x = a: b").is_err());
    }
}
