//! The data lines after `*END*`: fields sliced by width, only the used columns parsed.
//!
//! Sea-Bird writes every value right-aligned in 11 characters, so a wide negative value can
//! touch its neighbour (`213.881-5507.15344`: `    213.881` and `-5507.15344`). A file is read
//! as fixed-width when its first data line is `n` fields of one width, each value ending at
//! its field's right edge; then each line of that length is cut at the field edges and only
//! the columns the profile uses are parsed. Lines of another length, and files that are not
//! fixed-width (hand-edited, uneven blanks), are split on whitespace and must hold exactly
//! `n` values. Columns that are not used are not parsed.

use super::columns::Plan;
use super::header::decode;
use super::number::{number, numeric_bytes};
use super::{CnvError, Column, MAX_SCANS, Scan, fail};
use crate::ctd::teos10;

/// How the fields of a line are found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Layout {
    /// Fields of this many bytes each (lines of `n × width` bytes, trailing blanks aside).
    Fixed(usize),
    /// Values separated by blanks.
    Blanks,
}

/// The width Sea-Bird writes every value in, characters.
const SEABIRD_WIDTH: usize = 11;

/// The layout of a file from its first data line: fixed width when the line is `n` fields of
/// equal width and every value ends at its field's right edge.
fn layout(first: &[u8], n: usize) -> Layout {
    let line = first.trim_ascii_end();
    if n == 0 || line.is_empty() || !line.len().is_multiple_of(n) {
        return Layout::Blanks;
    }
    let w = line.len() / n;
    let edges_hold_values = (1..=n).all(|k| !line[k * w - 1].is_ascii_whitespace());
    if w >= 2 && edges_hold_values {
        Layout::Fixed(w)
    } else {
        Layout::Blanks
    }
}

/// Splits a data line into exactly `n` fields on whitespace; failing that, into `n` fields of
/// `width` characters when the line has that length (touching values). Err: the count found.
fn blank_fields<'a>(
    line: &'a [u8],
    n: usize,
    width: usize,
    out: &mut Vec<&'a [u8]>,
) -> Result<(), usize> {
    out.clear();
    out.extend(
        line.split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty()),
    );
    if out.len() == n {
        return Ok(());
    }
    let found = out.len();
    let trimmed = line.trim_ascii_end();
    if found < n && trimmed.len() == n * width {
        out.clear();
        out.extend(trimmed.chunks(width).map(<[u8]>::trim_ascii));
        if out.iter().all(|t| !t.is_empty()) {
            return Ok(());
        }
    }
    Err(found)
}

/// What the data lines give: the scans and the first sane per-scan position.
pub(super) struct Data {
    /// The scans in file order.
    pub scans: Vec<Scan>,
    /// Latitude and longitude (degrees north, east in −180–180) of the first scan with both.
    pub column_position: Option<(f64, f64)>,
}

/// What the scans need from the header.
pub(super) struct Context<'a> {
    /// The columns, by index.
    pub columns: &'a [Column],
    /// Line of `*END*`, 1-based.
    pub end_line: usize,
    /// Whether the file's last line ends with a newline.
    pub terminated: bool,
    /// `# bad_flag`.
    pub bad_flag: Option<f64>,
    /// Latitude to turn salt-water depth into pressure, degrees north.
    pub depth_latitude_deg: f64,
}

/// Reads the data lines (`data`, the lines after `*END*`).
pub(super) fn read(data: &[&[u8]], cx: &Context, plan: &Plan) -> Result<Data, CnvError> {
    let n = cx.columns.len();
    if data.len() > MAX_SCANS {
        return fail(
            cx.end_line + MAX_SCANS + 1,
            format!("more than {MAX_SCANS} scans"),
        );
    }
    let first = data.iter().find(|l| !l.trim_ascii().is_empty());
    let layout = first.map_or(Layout::Blanks, |l| layout(l, n));
    let width = match layout {
        Layout::Fixed(w) => w,
        Layout::Blanks => SEABIRD_WIDTH,
    };
    let mut out = Data {
        scans: Vec::with_capacity(data.len()),
        column_position: None,
    };
    let mut toks: Vec<&[u8]> = Vec::with_capacity(n);
    for (k, raw) in data.iter().enumerate() {
        let no = cx.end_line + 1 + k;
        if raw.trim_ascii().is_empty() {
            continue;
        }
        let line = raw.trim_ascii_end();
        let sliced = match layout {
            Layout::Fixed(w) if line.len() == n * w => {
                let field = |c: usize| line[c * w..(c + 1) * w].trim_ascii();
                row(cx, plan, no, &field, &mut out).is_ok()
            }
            _ => false,
        };
        if sliced {
            continue;
        }
        if let Err(found) = blank_fields(raw, n, width, &mut toks) {
            let last = k + 1 == data.len();
            let more = if found > n { "more" } else { "fewer" };
            let why = if last && !cx.terminated && found < n {
                "; the file ends mid-line: the cast is truncated"
            } else {
                ""
            };
            return fail(
                no,
                format!("{found} values, {more} than the {n} columns `# nquan` declares{why}"),
            );
        }
        row(cx, plan, no, &|c: usize| toks[c], &mut out)?;
    }
    Ok(out)
}

/// Converts one scan from its fields (`field(c)`: column c's text) and appends it.
fn row<'a>(
    cx: &Context,
    plan: &Plan,
    no: usize,
    field: &dyn Fn(usize) -> &'a [u8],
    out: &mut Data,
) -> Result<(), CnvError> {
    let is_missing = |v: f64| {
        cx.bad_flag
            .is_some_and(|b| v == b || (v - b).abs() <= 1e-6 * b.abs())
    };
    let get = |c: usize| -> Result<f64, CnvError> {
        let tok = field(c);
        match number(tok).filter(|_| numeric_bytes(tok)) {
            Some(v) => Ok(if is_missing(v) { f64::NAN } else { v }),
            None => {
                let shown: String = decode(tok).chars().take(20).collect();
                fail(
                    no,
                    format!(
                        "column {} ({}): `{shown}` is not a number",
                        c + 1,
                        cx.columns[c].short
                    ),
                )
            }
        }
    };
    let v = plan.pressure_convert.apply(get(plan.pressure)?);
    let pressure_dbar = plan.vertical.pressure_dbar(v, cx.depth_latitude_deg);
    let temperature_c = plan.temperature_convert.apply(get(plan.temperature)?);
    let s = get(plan.salinity)?;
    let practical_salinity = if !plan.from_conductivity {
        s
    } else if s.is_finite() && temperature_c.is_finite() && pressure_dbar.is_finite() {
        teos10::sp_from_c(
            s * plan.conductivity_scale,
            temperature_c,
            pressure_dbar.max(0.0),
        )
        .unwrap_or(f64::NAN)
    } else {
        f64::NAN
    };
    let flagged = match plan.flag {
        Some(c) => {
            let f = get(c)?;
            f.is_finite() && f != 0.0
        }
        None => false,
    };
    if out.column_position.is_none()
        && let Some((a, o)) = plan.position
    {
        let (a, o) = (get(a)?, get(o)?);
        if a.is_finite() && a.abs() <= 90.0 && o.is_finite() && o.abs() <= 360.0 {
            out.column_position = Some((a, if o > 180.0 { o - 360.0 } else { o }));
        }
    }
    out.scans.push(Scan {
        line: u32::try_from(no).unwrap_or(u32::MAX),
        pressure_dbar,
        temperature_c,
        practical_salinity,
        flagged,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_width_fields_split_touching_values() {
        let line = b"    213.881-5507.15344       1.00";
        assert_eq!(layout(line, 3), Layout::Fixed(11));
        let mut out = Vec::new();
        blank_fields(line, 3, 11, &mut out).expect("fixed width");
        assert_eq!(out, vec![&b"213.881"[..], b"-5507.15344", b"1.00"]);
        assert_eq!(blank_fields(b"1 2", 3, 11, &mut out), Err(2));
        // A short line of another width is not split by position.
        assert_eq!(blank_fields(b"    1.0   2.0", 3, 11, &mut out), Err(2));
        // Values that do not end at the field edges: not fixed-width.
        assert_eq!(layout(b"1.0  2.0  3.0 ", 3), Layout::Blanks);
        assert_eq!(layout(b"  1.0  2.0 3.0", 2), Layout::Blanks);
    }
}
