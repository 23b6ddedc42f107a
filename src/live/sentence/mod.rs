//! The sentence parser: one received line (bytes) to a [`Sentence`] or a counted [`Reject`].
//!
//! Pure: no I/O, no state. A line is at most [`MAX_LINE_BYTES`] long, UTF-8, and either an
//! NMEA-style sentence (`$` or `!`, comma-separated fields, an optional `*hh` checksum that is
//! checked when present) or a plain CSV row of the dive-log format (`time,depth_m`, see
//! [`crate::divelog`]). Layouts, with the source each is read from:
//!
//! - Kongsberg HiPAP/APOS `$PSIMSSB` — EIVA NaviPac driver notes and Tritech MicronNav manual
//!   0656-SOM-00001-07: `$PSIMSSB,hhmmss.ss,Tp,A|V,err,C|P|U|R|D,H|N|E,M|F|P,X,Y,depth,
//!   exp_accuracy,N|C|I|D|T|V,add1,add2*hh`. Geographic output (`D`) writes latitude and
//!   longitude as degrees-and-minutes with a hemisphere field after each, which shifts every later
//!   field by two (an OpenRVDAS-style sensor definition).
//! - Sonardyne Ranger 2 `$PSONLLD` — the GSO-soslab/whoi_ds driver `sonardyne_usbl.cpp`:
//!   `$PSONLLD,time,beacon,A|V,lat_deg,lon_deg,depth_m,semimajor_1sd,semiminor_1sd,dir_deg,
//!   depth_1sd,,,,*hh` (decimal degrees; beacon names may contain spaces).
//! - iXblue GAPS/Posidonia `$PTSAG` — ocean-perception/oplab_pipeline `parse_gaps.py` and the
//!   PosiView documentation: `$PTSAG,#frame,hhmmss.sss,dd,mm,yyyy,beacon,DDMM.MMMMM,N|S,
//!   DDDMM.MMMMM,E|W,F,calc_depth,flag,sensor_depth*hh`; field 11 `F` marks a valid fix, beacon 0
//!   is the ship itself.
//! - EvoLogics `$PEVOSSB` — EvoLogics/evins `src/role_nmea.erl`:
//!   `$PEVOSSB,UTC,TID,DID,CF,OP,Tr,X,Y,Z,Acc,RSSI,Integrity,A,B*hh`. Frames read here: `N`
//!   (north, east, down), `E` (east, north, up) relative to the transceiver, and `G` (latitude,
//!   longitude in decimal degrees, depth); `OP = V` is treated as not valid.
//! - The ship's `$--GGA` (NMEA 0183 position fix; quality 0 = invalid) and `$--HDT` (true
//!   heading), with any talker.

use std::fmt;

mod deck;
pub use deck::{OPERATOR_PREFIX, OperatorEvent, RangeReply, clock_s};
use deck::{operator, range_reply};

/// Longest line read, bytes (NMEA 0183 allows 82; proprietary sentences run longer).
pub const MAX_LINE_BYTES: usize = 512;

/// Where a lander fix's horizontal position is given.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Position {
    /// No horizontal position (a depth-only CSV row).
    None,
    /// Metres east and north of the ship's transducer.
    NorthUp {
        /// East of the transducer, m.
        east_m: f64,
        /// North of the transducer, m.
        north_m: f64,
    },
    /// Metres starboard and forward of the transducer: needs the ship's heading.
    HeadingUp {
        /// To starboard, m.
        starboard_m: f64,
        /// Forward, m.
        forward_m: f64,
    },
    /// Latitude and longitude, decimal degrees (north and east positive).
    Geographic {
        /// Latitude, degrees north.
        lat_deg: f64,
        /// Longitude, degrees east.
        lon_deg: f64,
    },
    /// UTM easting and northing, m (the zone is not in the sentence).
    Utm {
        /// Easting, m.
        easting_m: f64,
        /// Northing, m.
        northing_m: f64,
    },
}

/// When a fix holds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum FixTime {
    /// UTC time of day, s since midnight (0 ≤ t < 86 401, a leap second allowed).
    TimeOfDay(f64),
    /// Time since the drop, in the row's unit (a CSV row; the header sets the unit).
    SinceDrop(f64),
}

/// Which layout a fix came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum FixKind {
    /// Kongsberg `$PSIMSSB`.
    Psimssb,
    /// Sonardyne `$PSONLLD`.
    Psonlld,
    /// iXblue `$PTSAG`.
    Ptsag,
    /// EvoLogics `$PEVOSSB`.
    Pevossb,
    /// A `time,depth_m` CSV row.
    Csv,
    /// A deck box's slant range turned into a depth (with the ship's position).
    Range,
}

/// One position of the lander.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fix {
    /// The layout.
    pub kind: FixKind,
    /// Transponder or beacon name (empty for CSV).
    pub beacon: String,
    /// When.
    pub time: FixTime,
    /// Where, horizontally.
    pub position: Position,
    /// Depth below the surface, m (positive down).
    pub depth_m: f64,
    /// The system's own accuracy estimate (1 σ or expected accuracy), m, when it gives one.
    pub accuracy_m: Option<f64>,
}

/// What one line is.
#[derive(Debug, Clone, PartialEq)]
pub enum Sentence {
    /// A lander fix.
    Fix(Fix),
    /// The ship's position (`$--GGA`, or `$PTSAG` of beacon 0).
    ShipPosition {
        /// UTC time of day, s, when the sentence has one.
        time_of_day_s: Option<f64>,
        /// Latitude, degrees north.
        lat_deg: f64,
        /// Longitude, degrees east.
        lon_deg: f64,
    },
    /// The ship's true heading (`$--HDT`), degrees clockwise from north in [0, 360).
    ShipHeading {
        /// Heading, degrees.
        heading_deg: f64,
    },
    /// A dive-log CSV header: the time column's unit in seconds (1 for `time_s`, 60 for
    /// `time_min`).
    CsvHeader {
        /// Seconds per unit of the time column.
        seconds_per_unit: f64,
    },
    /// A deck box's range reply (`RNG:`).
    Range(RangeReply),
    /// An operator's event written in a recording by `lander live` (`# lander: …`).
    Operator(OperatorEvent),
    /// A blank line or a `#` comment: nothing to count.
    Blank,
}

/// Why a line was skipped. Every reason has a short word ([`Reject::word`]) for counting.
#[derive(Debug, Clone, PartialEq)]
pub enum Reject {
    /// Longer than [`MAX_LINE_BYTES`].
    TooLong {
        /// Its length, bytes.
        bytes: usize,
    },
    /// Not UTF-8.
    InvalidUtf8,
    /// Neither a sentence nor a CSV row.
    NotASentence,
    /// A sentence this program does not read.
    OtherKind {
        /// Its address field (e.g. `GPRMC`).
        kind: String,
    },
    /// The `*hh` checksum does not match.
    BadChecksum {
        /// As received.
        given: String,
        /// As computed.
        computed: u8,
    },
    /// The system says the fix is not valid (status `V`, or PTSAG field 11 not `F`).
    NotValid,
    /// Status `A` with an error code and a zero position: no reply from the transponder.
    NoReply {
        /// The error code.
        code: String,
    },
    /// A field is missing or out of range.
    BadField {
        /// The sentence kind.
        kind: &'static str,
        /// 1-based field number after the address.
        field: usize,
        /// The field's name.
        name: &'static str,
        /// What was wrong and what is allowed.
        message: String,
    },
    /// A coordinate system or frame this program cannot place.
    Unsupported {
        /// What it is.
        what: String,
    },
}

impl Reject {
    /// The reason as one word, for counters and JSON.
    pub fn word(&self) -> &'static str {
        match self {
            Reject::TooLong { .. } => "too-long",
            Reject::InvalidUtf8 => "invalid-utf8",
            Reject::NotASentence => "not-a-sentence",
            Reject::OtherKind { .. } => "other-kind",
            Reject::BadChecksum { .. } => "bad-checksum",
            Reject::NotValid => "not-valid",
            Reject::NoReply { .. } => "no-reply",
            Reject::BadField { .. } => "bad-field",
            Reject::Unsupported { .. } => "unsupported",
        }
    }

    /// Whether the line was a lander fix sentence the system itself marked as no fix (it is
    /// still reported per fix, as rejected).
    pub fn is_fix_sentence(&self) -> bool {
        matches!(self, Reject::NotValid | Reject::NoReply { .. })
    }
}

impl fmt::Display for Reject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reject::TooLong { bytes } => {
                write!(
                    f,
                    "line of {bytes} bytes; at most {MAX_LINE_BYTES} are read"
                )
            }
            Reject::InvalidUtf8 => write!(f, "not UTF-8 text"),
            Reject::NotASentence => write!(f, "not a sentence or a time,depth_m row"),
            Reject::OtherKind { kind } => write!(f, "sentence {kind} is not read"),
            Reject::BadChecksum { given, computed } => {
                write!(
                    f,
                    "checksum *{given} does not match the line's {computed:02X}"
                )
            }
            Reject::NotValid => write!(f, "the system marks the fix not valid"),
            Reject::NoReply { code } => {
                write!(
                    f,
                    "status A with error code {code} and a zero position: no reply"
                )
            }
            Reject::BadField {
                kind,
                field,
                name,
                message,
            } => write!(f, "{kind} field {field} ({name}): {message}"),
            Reject::Unsupported { what } => write!(f, "{what} is not supported"),
        }
    }
}

/// Parses one line (without or with its `\r\n`).
pub fn parse(bytes: &[u8]) -> Result<Sentence, Reject> {
    if bytes.len() > MAX_LINE_BYTES {
        return Err(Reject::TooLong { bytes: bytes.len() });
    }
    let text = std::str::from_utf8(bytes).map_err(|_| Reject::InvalidUtf8)?;
    let line = text.trim_matches(|c: char| c.is_whitespace() || c == '\0');
    let line = line.trim_start_matches('\u{feff}');
    if line.is_empty() {
        return Ok(Sentence::Blank);
    }
    if line.starts_with('#') {
        return Ok(operator(line));
    }
    if let Some(at) = line.find("RNG:") {
        return range_reply(line, at);
    }
    if line.starts_with('$') || line.starts_with('!') {
        return nmea(line);
    }
    csv(line)
}

/// XOR of the bytes between the start marker and `*` (NMEA 0183 checksum).
pub fn checksum(body: &str) -> u8 {
    body.bytes().fold(0, |a, b| a ^ b)
}

/// A sentence's body with a correct checksum appended: `$body*hh`. For tests and generators.
pub fn with_checksum(body: &str) -> String {
    format!("${body}*{:02X}", checksum(body))
}

fn nmea(line: &str) -> Result<Sentence, Reject> {
    let inner = &line[1..];
    let body = match inner.rfind('*') {
        Some(star) => {
            let given = inner[star + 1..].trim();
            let body = &inner[..star];
            let computed = checksum(body);
            let ok = given.len() == 2 && u8::from_str_radix(given, 16).is_ok_and(|g| g == computed);
            if !ok {
                return Err(Reject::BadChecksum {
                    given: given.chars().take(8).collect(),
                    computed,
                });
            }
            body
        }
        None => inner,
    };
    let fields: Vec<&str> = body.split(',').collect();
    let address = fields[0];
    let rest = &fields[1..];
    if address.len() == 5 && address.is_ascii() {
        match &address[2..] {
            "GGA" => return gga(rest),
            "HDT" => return hdt(rest),
            _ => {}
        }
    }
    match address {
        "PSIMSSB" => psimssb(rest),
        "PSONLLD" => psonlld(rest),
        "PTSAG" => ptsag(rest),
        "PEVOSSB" => pevossb(rest),
        a if !a.is_empty() && a.len() <= 10 && a.bytes().all(|b| b.is_ascii_alphanumeric()) => {
            Err(Reject::OtherKind { kind: a.into() })
        }
        _ => Err(Reject::NotASentence),
    }
}

/// Reads the fields of one sentence kind, naming the field in errors.
struct Fields<'a> {
    kind: &'static str,
    f: &'a [&'a str],
}

impl<'a> Fields<'a> {
    fn bad(&self, i: usize, name: &'static str, message: String) -> Reject {
        Reject::BadField {
            kind: self.kind,
            field: i + 1,
            name,
            message,
        }
    }

    fn text(&self, i: usize, name: &'static str) -> Result<&'a str, Reject> {
        self.f
            .get(i)
            .map(|s| s.trim())
            .ok_or_else(|| self.bad(i, name, "missing".into()))
    }

    fn number(&self, i: usize, name: &'static str, lo: f64, hi: f64) -> Result<f64, Reject> {
        let s = self.text(i, name)?;
        let v: f64 = s
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| self.bad(i, name, format!("`{}` is not a number", short(s))))?;
        if !(lo..=hi).contains(&v) {
            return Err(self.bad(i, name, format!("{v} is outside {lo} to {hi}")));
        }
        Ok(v)
    }

    fn optional(
        &self,
        i: usize,
        name: &'static str,
        lo: f64,
        hi: f64,
    ) -> Result<Option<f64>, Reject> {
        match self.f.get(i).map(|s| s.trim()) {
            None | Some("") => Ok(None),
            Some(_) => self.number(i, name, lo, hi).map(Some),
        }
    }

    fn time(&self, i: usize) -> Result<f64, Reject> {
        let s = self.text(i, "time")?;
        time_of_day_s(s)
            .ok_or_else(|| self.bad(i, "time", format!("`{}` is not hhmmss[.ss] UTC", short(s))))
    }

    /// Degrees-and-minutes (`DDMM.MMMM` or `DDDMM.MMMM`) with the hemisphere in the next field.
    fn deg_min(
        &self,
        i: usize,
        name: &'static str,
        positive: char,
        negative: char,
    ) -> Result<f64, Reject> {
        let s = self.text(i, name)?;
        let h = self.text(i + 1, "hemisphere")?;
        let max = if positive == 'N' { 90.0 } else { 180.0 };
        let value: f64 = s
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                self.bad(
                    i,
                    name,
                    format!("`{}` is not degrees and minutes", short(s)),
                )
            })?;
        let degrees = (value / 100.0).floor();
        let minutes = value - 100.0 * degrees;
        if minutes >= 60.0 {
            return Err(self.bad(i, name, format!("{minutes} minutes: must be below 60")));
        }
        let d = degrees + minutes / 60.0;
        if d > max {
            return Err(self.bad(i, name, format!("{d} degrees is outside 0 to {max}")));
        }
        match h.chars().next() {
            Some(c) if c == positive && h.len() == 1 => Ok(d),
            Some(c) if c == negative && h.len() == 1 => Ok(-d),
            _ => Err(self.bad(
                i + 1,
                "hemisphere",
                format!("`{}`: allowed {positive} or {negative}", short(h)),
            )),
        }
    }
}

/// At most 16 characters of a field, for messages.
fn short(s: &str) -> String {
    let mut out: String = s.chars().take(16).collect();
    if s.chars().count() > 16 {
        out.push('…');
    }
    out
}

/// `hhmmss[.sss]` to seconds since midnight; `None` if it is not a time of day.
pub fn time_of_day_s(s: &str) -> Option<f64> {
    let (whole, frac) = match s.split_once('.') {
        Some((w, f)) => (w, f),
        None => (s, ""),
    };
    if whole.len() != 6 || !whole.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    if !frac.bytes().all(|b| b.is_ascii_digit()) || frac.len() > 9 {
        return None;
    }
    let n = |a: usize| whole[a..a + 2].parse::<u32>().ok();
    let (h, m, sec) = (n(0)?, n(2)?, n(4)?);
    if h > 23 || m > 59 || sec > 60 {
        return None;
    }
    let fraction = if frac.is_empty() {
        0.0
    } else {
        format!("0.{frac}").parse::<f64>().ok()?
    };
    Some(f64::from(h * 3600 + m * 60 + sec) + fraction)
}

/// Largest depth a fix may report, m (the deepest ocean with margin).
const MAX_DEPTH_M: f64 = 12_000.0;
/// Largest horizontal offset from the transducer, m (USBL ranges are a few km; margin).
const MAX_OFFSET_M: f64 = 50_000.0;
/// UTM coordinate bounds, m (easting within a zone, northing up to the pole).
const MAX_UTM_M: f64 = 10_000_000.0;

fn psimssb(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "PSIMSSB", f };
    let time = r.time(0)?;
    let beacon = r.text(1, "transponder")?.to_string();
    let status = r.text(2, "status")?;
    let error = r.text(3, "error code")?;
    let coord = r.text(4, "coordinate system")?;
    let orient = r.text(5, "orientation")?;
    match status {
        "A" => {}
        "V" => return Err(Reject::NotValid),
        s => {
            return Err(r.bad(2, "status", format!("`{}`: allowed A or V", short(s))));
        }
    }
    // Geographic output writes a hemisphere after each coordinate: later fields shift by two.
    let geographic_dm = coord == "D" && matches!(r.text(8, "hemisphere"), Ok("N" | "S"));
    let shift = if geographic_dm { 2 } else { 0 };
    let depth_m = r.number(9 + shift, "depth", -100.0, MAX_DEPTH_M)?;
    let accuracy_m = r.optional(10 + shift, "expected accuracy", 0.0, 1e5)?;
    let position = match (coord, orient) {
        ("D", _) if geographic_dm => {
            let lat = r.deg_min(7, "latitude", 'N', 'S')?;
            let lon = r.deg_min(9, "longitude", 'E', 'W')?;
            Position::Geographic {
                lat_deg: lat,
                lon_deg: lon,
            }
        }
        ("D", _) => Position::Geographic {
            lat_deg: r.number(7, "latitude", -90.0, 90.0)?,
            lon_deg: r.number(8, "longitude", -180.0, 180.0)?,
        },
        ("C", "N") => Position::NorthUp {
            east_m: r.number(7, "X", -MAX_OFFSET_M, MAX_OFFSET_M)?,
            north_m: r.number(8, "Y", -MAX_OFFSET_M, MAX_OFFSET_M)?,
        },
        ("C", "H") => Position::HeadingUp {
            starboard_m: r.number(7, "X", -MAX_OFFSET_M, MAX_OFFSET_M)?,
            forward_m: r.number(8, "Y", -MAX_OFFSET_M, MAX_OFFSET_M)?,
        },
        ("U", _) => Position::Utm {
            easting_m: r.number(7, "X", 0.0, MAX_UTM_M)?,
            northing_m: r.number(8, "Y", 0.0, MAX_UTM_M)?,
        },
        ("C", o) => {
            return Err(Reject::Unsupported {
                what: format!("PSIMSSB Cartesian orientation `{}`", short(o)),
            });
        }
        (c, _) => {
            return Err(Reject::Unsupported {
                what: format!("PSIMSSB coordinate system `{}`", short(c)),
            });
        }
    };
    if !error.is_empty() {
        let zero = depth_m == 0.0
            && match position {
                Position::NorthUp { east_m, north_m } => east_m == 0.0 && north_m == 0.0,
                Position::HeadingUp {
                    starboard_m,
                    forward_m,
                } => starboard_m == 0.0 && forward_m == 0.0,
                _ => false,
            };
        if zero {
            return Err(Reject::NoReply { code: short(error) });
        }
    }
    Ok(Sentence::Fix(Fix {
        kind: FixKind::Psimssb,
        beacon,
        time: FixTime::TimeOfDay(time),
        position,
        depth_m,
        accuracy_m,
    }))
}

fn psonlld(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "PSONLLD", f };
    let time = r.time(0)?;
    let beacon = r.text(1, "beacon")?.to_string();
    match r.text(2, "status")? {
        "A" => {}
        "V" => return Err(Reject::NotValid),
        s => return Err(r.bad(2, "status", format!("`{}`: allowed A or V", short(s)))),
    }
    let lat_deg = r.number(3, "latitude", -90.0, 90.0)?;
    let lon_deg = r.number(4, "longitude", -180.0, 180.0)?;
    let depth_m = r.number(5, "depth", -100.0, MAX_DEPTH_M)?;
    let accuracy_m = r.optional(6, "semi-major axis", 0.0, 1e5)?;
    Ok(Sentence::Fix(Fix {
        kind: FixKind::Psonlld,
        beacon,
        time: FixTime::TimeOfDay(time),
        position: Position::Geographic { lat_deg, lon_deg },
        depth_m,
        accuracy_m,
    }))
}

fn ptsag(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "PTSAG", f };
    let time = r.time(1)?;
    r.number(2, "day", 1.0, 31.0)?;
    r.number(3, "month", 1.0, 12.0)?;
    r.number(4, "year", 1980.0, 2200.0)?;
    let beacon = r.text(5, "beacon")?.to_string();
    let lat_deg = r.deg_min(6, "latitude", 'N', 'S')?;
    let lon_deg = r.deg_min(8, "longitude", 'E', 'W')?;
    if r.text(10, "validity")? != "F" {
        return Err(Reject::NotValid);
    }
    if beacon == "0" {
        return Ok(Sentence::ShipPosition {
            time_of_day_s: Some(time),
            lat_deg,
            lon_deg,
        });
    }
    let depth_m = match r.optional(11, "computed depth", -100.0, MAX_DEPTH_M)? {
        Some(d) => d,
        None => r.number(13, "sensor depth", -100.0, MAX_DEPTH_M)?,
    };
    Ok(Sentence::Fix(Fix {
        kind: FixKind::Ptsag,
        beacon,
        time: FixTime::TimeOfDay(time),
        position: Position::Geographic { lat_deg, lon_deg },
        depth_m,
        accuracy_m: None,
    }))
}

fn pevossb(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "PEVOSSB", f };
    let time = r.time(0)?;
    let beacon = r.text(1, "TID")?.to_string();
    let frame = r.text(3, "CF")?;
    match r.text(4, "OP")? {
        "T" => {}
        "V" => return Err(Reject::NotValid),
        s => return Err(r.bad(4, "OP", format!("`{}`: allowed T or V", short(s)))),
    }
    let x = r.number(6, "X", -MAX_OFFSET_M, MAX_OFFSET_M)?;
    let y = r.number(7, "Y", -MAX_OFFSET_M, MAX_OFFSET_M)?;
    let z = r.number(8, "Z", -MAX_DEPTH_M, MAX_DEPTH_M)?;
    let accuracy_m = r.optional(9, "Acc", 0.0, 1e5)?;
    let (position, depth_m) = match frame {
        "N" => (
            Position::NorthUp {
                east_m: y,
                north_m: x,
            },
            z,
        ),
        "E" => (
            Position::NorthUp {
                east_m: x,
                north_m: y,
            },
            -z,
        ),
        "G" => {
            if !(-90.0..=90.0).contains(&x) || !(-180.0..=180.0).contains(&y) {
                return Err(r.bad(6, "X", "latitude and longitude out of range".into()));
            }
            (
                Position::Geographic {
                    lat_deg: x,
                    lon_deg: y,
                },
                z,
            )
        }
        other => {
            return Err(Reject::Unsupported {
                what: format!("PEVOSSB frame `{}`", short(other)),
            });
        }
    };
    if !(-100.0..=MAX_DEPTH_M).contains(&depth_m) {
        return Err(r.bad(
            8,
            "Z",
            format!("depth {depth_m} m is outside -100 to {MAX_DEPTH_M}"),
        ));
    }
    Ok(Sentence::Fix(Fix {
        kind: FixKind::Pevossb,
        beacon,
        time: FixTime::TimeOfDay(time),
        position,
        depth_m,
        accuracy_m,
    }))
}

fn gga(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "GGA", f };
    let time = r.time(0)?;
    let quality = r.text(5, "quality")?;
    if quality.is_empty() || quality == "0" {
        return Err(Reject::NotValid);
    }
    let lat_deg = r.deg_min(1, "latitude", 'N', 'S')?;
    let lon_deg = r.deg_min(3, "longitude", 'E', 'W')?;
    Ok(Sentence::ShipPosition {
        time_of_day_s: Some(time),
        lat_deg,
        lon_deg,
    })
}

fn hdt(f: &[&str]) -> Result<Sentence, Reject> {
    let r = Fields { kind: "HDT", f };
    let h = r.text(0, "heading")?;
    if h.is_empty() {
        return Err(Reject::NotValid);
    }
    let heading_deg = r.number(0, "heading", 0.0, 360.0)?;
    Ok(Sentence::ShipHeading {
        heading_deg: heading_deg.rem_euclid(360.0),
    })
}

/// A CSV row `time,depth_m` (two numbers) or the dive-log header naming the time unit.
fn csv(line: &str) -> Result<Sentence, Reject> {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    if cells.len() != 2 {
        return Err(Reject::NotASentence);
    }
    match (cells[0], cells[1]) {
        ("time_s", "depth_m") => {
            return Ok(Sentence::CsvHeader {
                seconds_per_unit: 1.0,
            });
        }
        ("time_min", "depth_m") => {
            return Ok(Sentence::CsvHeader {
                seconds_per_unit: 60.0,
            });
        }
        _ => {}
    }
    let num = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(t), Some(depth_m)) = (num(cells[0]), num(cells[1])) else {
        return Err(Reject::NotASentence);
    };
    let r = Fields {
        kind: "CSV",
        f: &cells,
    };
    if !(0.0..=1e7).contains(&t) {
        return Err(r.bad(0, "time", format!("{t} is outside 0 to 1e7")));
    }
    if !(-100.0..=MAX_DEPTH_M).contains(&depth_m) {
        return Err(r.bad(
            1,
            "depth_m",
            format!("{depth_m} is outside -100 to {MAX_DEPTH_M}"),
        ));
    }
    Ok(Sentence::Fix(Fix {
        kind: FixKind::Csv,
        beacon: String::new(),
        time: FixTime::SinceDrop(t),
        position: Position::None,
        depth_m,
        accuracy_m: None,
    }))
}

/// The UTC time of day a line carries, s, without judging the rest of it: what a replay paces
/// itself by. CSV rows give their time since the drop in the row's unit.
pub fn timestamp_s(bytes: &[u8]) -> Option<f64> {
    match parse(bytes) {
        Ok(Sentence::Fix(f)) => Some(match f.time {
            FixTime::TimeOfDay(t) | FixTime::SinceDrop(t) => t,
        }),
        Ok(Sentence::ShipPosition { time_of_day_s, .. }) => time_of_day_s,
        Ok(Sentence::Range(r)) => Some(r.time_of_day_s),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fix(line: &str) -> Fix {
        match parse(line.as_bytes()) {
            Ok(Sentence::Fix(f)) => f,
            other => panic!("{line}: {other:?}"),
        }
    }

    fn reject(line: &[u8]) -> Reject {
        match parse(line) {
            Err(r) => r,
            Ok(s) => panic!("{}: accepted as {s:?}", String::from_utf8_lossy(line)),
        }
    }

    #[test]
    fn deck_box_ranges_and_operator_events() {
        let r = parse(b"2021-01-14 23:41:07.250000 RNG: TX = 12.00 RX = 12.00 TIME = 6.8375")
            .expect("a range");
        assert_eq!(
            r,
            Sentence::Range(RangeReply {
                time_of_day_s: 23.0 * 3600.0 + 41.0 * 60.0 + 7.25,
                tx_khz: 12.0,
                rx_khz: 12.0,
                two_way_s: Some(6.8375),
            })
        );
        let Sentence::Range(n) =
            parse(b"2021-01-14 23:41:27.250000 RNG: TX = 12.00 RX = 11.50 TIME = --.---")
                .expect("a no-reply")
        else {
            panic!("not a range")
        };
        assert_eq!(n.two_way_s, None);
        assert_eq!(n.beacon(), "RNG11.50");
        for bad in [
            "RNG: TX = 12.00 RX = 12.00 TIME = 6.8",
            "2021-01-14 23:41:07 RNG: TX = 12.00 RX = 12.00 TIME = -1",
            "2021-01-14 23:41:07 RNG: TX = 500 RX = 12.00 TIME = 6.8",
            "2021-01-14 23:41:07 RNG: TX 12.00",
        ] {
            let e = reject(bad.as_bytes());
            assert_eq!(e.word(), "bad-field", "{bad}: {e}");
            assert!(e.to_string().starts_with("RNG field"), "{e}");
        }
        assert_eq!(
            timestamp_s(b"2021-01-14 00:00:05.5 RNG: TX = 12 RX = 12 TIME = 1"),
            Some(5.5)
        );
        let ev = OperatorEvent::Release(86_399.5);
        assert_eq!(ev.line(), "# lander: release-at 23:59:59.50");
        assert_eq!(parse(ev.line().as_bytes()), Ok(Sentence::Operator(ev)));
        assert_eq!(
            parse(b"# lander: drop-at 10:00:00"),
            Ok(Sentence::Operator(OperatorEvent::Drop(36_000.0)))
        );
        assert_eq!(parse(b"# lander synthetic feed"), Ok(Sentence::Blank));
        assert_eq!(clock_s("24:00:00"), None);
        assert_eq!(clock_s("1:00:00"), None);
    }

    #[test]
    fn time_of_day_reads_hhmmss_with_fractions() {
        assert_eq!(time_of_day_s("000000"), Some(0.0));
        assert_eq!(time_of_day_s("235959.5"), Some(86399.5));
        assert_eq!(time_of_day_s("120000.25"), Some(43200.25));
        assert_eq!(time_of_day_s("240000"), None);
        assert_eq!(time_of_day_s("1200"), None);
        assert_eq!(time_of_day_s("12:00:00"), None);
        assert_eq!(time_of_day_s("120060"), Some(43260.0), "a leap second");
        assert_eq!(time_of_day_s("126000"), None);
    }

    #[test]
    fn psimssb_north_up_with_checksum() {
        let line = with_checksum("PSIMSSB,101512.25,B01,A,,C,N,M,-12.500,40.250,1234.5,3.20,N,,");
        let f = fix(&line);
        assert_eq!(f.beacon, "B01");
        assert_eq!(f.time, FixTime::TimeOfDay(36912.25));
        assert_eq!(
            f.position,
            Position::NorthUp {
                east_m: -12.5,
                north_m: 40.25
            }
        );
        assert_eq!(f.depth_m, 1234.5);
        assert_eq!(f.accuracy_m, Some(3.2));
    }

    #[test]
    fn a_bad_checksum_rejects_the_line() {
        let good = with_checksum("PSIMSSB,101512.25,B01,A,,C,N,M,-12.5,40.2,1234.5,3.2,N,,");
        let bad = good.replace("1234.5", "1934.5");
        assert!(matches!(reject(bad.as_bytes()), Reject::BadChecksum { .. }));
        let truncated = format!("{}*4", &good[..good.len() - 3]);
        assert_eq!(reject(truncated.as_bytes()).word(), "bad-checksum");
    }

    #[test]
    fn psimssb_variants() {
        // Three decimals and a travel time in the additional value; no checksum.
        let f = fix("$PSIMSSB,180554.432,M44,A,,C,N,M,-61.300,39.017,34.026,0.072,T,0.050576,");
        assert_eq!(f.beacon, "M44");
        assert_eq!(f.depth_m, 34.026);
        // Status A with an error code and a zero position: no reply.
        let r = reject(
            with_checksum(
                "PSIMSSB,083733.036,M17,A,NRy,C,N,F,0.000,0.000,0.000,20.000,T,0.003731,",
            )
            .as_bytes(),
        );
        assert_eq!(r, Reject::NoReply { code: "NRy".into() });
        assert!(r.is_fix_sentence());
        // Geographic degrees-and-minutes with hemispheres: later fields shift by two.
        let f = fix("$PSIMSSB,121826.836,M21,A,,D,N,F,1814.33567,N,06847.28996,W,812.5,20.000,N,,");
        let Position::Geographic { lat_deg, lon_deg } = f.position else {
            panic!("{f:?}")
        };
        assert!((lat_deg - (18.0 + 14.33567 / 60.0)).abs() < 1e-12);
        assert!((lon_deg + (68.0 + 47.28996 / 60.0)).abs() < 1e-12);
        assert_eq!(f.depth_m, 812.5);
        assert_eq!(f.accuracy_m, Some(20.0));
        // Heading-up Cartesian.
        let f = fix("$PSIMSSB,102449.231,M23,A,,C,H,M,-100.10,50.50,200.20,1.436,N,,");
        assert_eq!(
            f.position,
            Position::HeadingUp {
                starboard_m: -100.1,
                forward_m: 50.5
            }
        );
        // UTM.
        let f = fix("$PSIMSSB,102449.231,M23,A,,U,N,F,512345.5,1876543.25,2200.0,5.0,N,,");
        assert_eq!(
            f.position,
            Position::Utm {
                easting_m: 512345.5,
                northing_m: 1876543.25
            }
        );
        // Status V, polar, bad status.
        assert_eq!(
            reject(b"$PSIMSSB,102449.231,M23,V,,C,N,M,1,2,3,1,N,,"),
            Reject::NotValid
        );
        assert_eq!(
            reject(b"$PSIMSSB,102449.231,M23,A,,P,N,M,1,2,3,1,N,,").word(),
            "unsupported"
        );
        let r = reject(b"$PSIMSSB,102449.231,M23,Q,,C,N,M,1,2,3,1,N,,");
        assert_eq!(
            r.to_string(),
            "PSIMSSB field 3 (status): `Q`: allowed A or V"
        );
        let r = reject(b"$PSIMSSB,102449.231,M23,A,,C,N,M,1,2,deep,1,N,,");
        assert_eq!(
            r.to_string(),
            "PSIMSSB field 10 (depth): `deep` is not a number"
        );
        let r = reject(b"$PSIMSSB,102449.231,M23,A,,C,N,M,1,2,20000,1,N,,");
        assert!(r.to_string().contains("outside -100 to 12000"), "{r}");
        let r = reject(b"$PSIMSSB,992449.231,M23,A,,C,N,M,1,2,3,1,N,,");
        assert!(r.to_string().contains("hhmmss"), "{r}");
        let r = reject(b"$PSIMSSB,102449.231,M23,A");
        assert!(r.to_string().contains("missing"), "{r}");
    }

    #[test]
    fn psonlld_beacon_name_with_a_space() {
        let line = with_checksum(
            "PSONLLD,170004.53,ALVIN 914,A,28.8114807,-87.80925696,1951.156,13.96,13.96,0.00,2.62,,,,",
        );
        let f = fix(&line);
        assert_eq!(f.beacon, "ALVIN 914");
        assert_eq!(
            f.position,
            Position::Geographic {
                lat_deg: 28.8114807,
                lon_deg: -87.80925696
            }
        );
        assert_eq!(f.depth_m, 1951.156);
        assert_eq!(f.accuracy_m, Some(13.96));
        let v = with_checksum("PSONLLD,170004.53,ALVIN 914,V,,,,,,,,,,,");
        assert_eq!(reject(v.as_bytes()), Reject::NotValid);
    }

    #[test]
    fn ptsag_fix_and_ship() {
        let f = fix(&with_checksum(
            "PTSAG,#00123,101500.125,15,12,2026,2,1657.60000,N,13450.40000,E,F,3012.5,1,3010.0",
        ));
        assert_eq!(f.kind, FixKind::Ptsag);
        assert_eq!(f.beacon, "2");
        assert_eq!(f.depth_m, 3012.5);
        let Position::Geographic { lat_deg, lon_deg } = f.position else {
            panic!()
        };
        assert!((lat_deg - (16.0 + 57.6 / 60.0)).abs() < 1e-12);
        assert!((lon_deg - (134.0 + 50.4 / 60.0)).abs() < 1e-12);
        let ship = parse(
            with_checksum("PTSAG,#00124,101500.125,15,12,2026,0,1657.60000,S,13450.40000,W,F,,0,")
                .as_bytes(),
        );
        assert!(
            matches!(ship, Ok(Sentence::ShipPosition { lat_deg, lon_deg, .. }) if lat_deg < 0.0 && lon_deg < 0.0),
            "{ship:?}"
        );
        let invalid = with_checksum(
            "PTSAG,#00125,101500.125,15,12,2026,2,1657.60000,N,13450.40000,E,X,3012.5,1,3010.0",
        );
        assert_eq!(reject(invalid.as_bytes()), Reject::NotValid);
        let bad_month = with_checksum(
            "PTSAG,#00125,101500.125,15,13,2026,2,1657.60000,N,13450.40000,E,F,3012.5,1,3010.0",
        );
        assert!(reject(bad_month.as_bytes()).to_string().contains("month"));
    }

    #[test]
    fn pevossb_frames() {
        let f = fix(&with_checksum(
            "PEVOSSB,101500.00,2,1,N,T,F,30.0,-20.0,1500.0,4.5,-60,90,0,0",
        ));
        assert_eq!(
            f.position,
            Position::NorthUp {
                east_m: -20.0,
                north_m: 30.0
            }
        );
        assert_eq!(f.depth_m, 1500.0);
        assert_eq!(f.accuracy_m, Some(4.5));
        let f = fix(&with_checksum(
            "PEVOSSB,101500.00,2,1,E,T,F,30.0,-20.0,-1500.0,4.5,-60,90,0,0",
        ));
        assert_eq!(f.depth_m, 1500.0);
        assert_eq!(
            f.position,
            Position::NorthUp {
                east_m: 30.0,
                north_m: -20.0
            }
        );
        let v = with_checksum("PEVOSSB,101500.00,2,1,N,V,F,30.0,-20.0,1500.0,4.5,-60,90,0,0");
        assert_eq!(reject(v.as_bytes()), Reject::NotValid);
        let t = with_checksum("PEVOSSB,101500.00,2,1,T,T,F,30.0,-20.0,1500.0,4.5,-60,90,0,0");
        assert_eq!(reject(t.as_bytes()).word(), "unsupported");
    }

    #[test]
    fn ship_sentences() {
        let gga = with_checksum("GPGGA,101500.00,1657.6000,N,13450.4000,E,1,12,0.8,12.0,M,0.0,M,,");
        match parse(gga.as_bytes()) {
            Ok(Sentence::ShipPosition {
                time_of_day_s,
                lat_deg,
                lon_deg,
            }) => {
                assert_eq!(time_of_day_s, Some(36900.0));
                assert!((lat_deg - 16.96).abs() < 1e-12);
                assert!((lon_deg - 134.84).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        let invalid = with_checksum("GNGGA,101500.00,1657.6000,N,13450.4000,E,0,0,,,M,,M,,");
        assert_eq!(reject(invalid.as_bytes()), Reject::NotValid);
        assert_eq!(
            parse(with_checksum("HEHDT,271.5,T").as_bytes()),
            Ok(Sentence::ShipHeading { heading_deg: 271.5 })
        );
        assert_eq!(
            parse(b"$INHDT,360.0,T"),
            Ok(Sentence::ShipHeading { heading_deg: 0.0 })
        );
        assert_eq!(reject(b"$INHDT,,T"), Reject::NotValid);
        assert_eq!(reject(b"$INHDT,400,T").word(), "bad-field");
        assert_eq!(
            reject(with_checksum("GPRMC,101500.00,A").as_bytes()),
            Reject::OtherKind {
                kind: "GPRMC".into()
            }
        );
    }

    #[test]
    fn csv_rows_and_headers() {
        assert_eq!(
            parse(b"time_min,depth_m"),
            Ok(Sentence::CsvHeader {
                seconds_per_unit: 60.0
            })
        );
        assert_eq!(
            parse(b"time_s, depth_m\r\n"),
            Ok(Sentence::CsvHeader {
                seconds_per_unit: 1.0
            })
        );
        let f = fix("120,88");
        assert_eq!(f.time, FixTime::SinceDrop(120.0));
        assert_eq!(f.depth_m, 88.0);
        assert_eq!(f.position, Position::None);
        assert_eq!(parse(b"# a comment"), Ok(Sentence::Blank));
        assert_eq!(parse(b"   \r\n"), Ok(Sentence::Blank));
        assert_eq!(reject(b"-5,10").word(), "bad-field");
        assert_eq!(reject(b"12,x"), Reject::NotASentence);
        assert_eq!(reject(b"1,2,3"), Reject::NotASentence);
    }

    #[test]
    fn garbage_is_counted_never_fatal() {
        assert_eq!(reject(&[0xff, 0xfe, b'$', b'P']), Reject::InvalidUtf8);
        let long = vec![b'A'; 100_000];
        assert_eq!(reject(&long), Reject::TooLong { bytes: 100_000 });
        assert_eq!(reject(b"hello world"), Reject::NotASentence);
        assert_eq!(reject(b"$"), Reject::NotASentence);
        assert_eq!(
            reject(b"$,,,,*"),
            Reject::BadChecksum {
                given: String::new(),
                computed: 0
            }
        );
        assert_eq!(reject("$PSIMSSB,é".as_bytes()).word(), "bad-field");
        for junk in [
            &b"$$$$"[..],
            b"*",
            b",",
            b"$PSIMSSB",
            b"$GPGGA,",
            b"\x00\x01\x02",
        ] {
            let _ = parse(junk); // any answer, never a panic
        }
    }

    #[test]
    fn replay_timestamps() {
        assert_eq!(
            timestamp_s(b"$PSIMSSB,000010.5,B1,A,,C,N,M,1,2,3,1,N,,"),
            Some(10.5)
        );
        assert_eq!(
            timestamp_s(b"$GPGGA,000011,1657.6,N,13450.4,E,1,9,1,0,M,0,M,,"),
            Some(11.0)
        );
        assert_eq!(timestamp_s(b"30,12"), Some(30.0));
        assert_eq!(timestamp_s(b"$HEHDT,10,T"), None);
    }

    proptest::proptest! {
        #[test]
        fn any_bytes_parse_without_panic(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..600)) {
            let _ = parse(&bytes);
        }

        #[test]
        fn any_printable_sentence_parses_without_panic(s in "\\$[A-Z]{5},[0-9.,A-Z*-]{0,80}") {
            let _ = parse(s.as_bytes());
        }
    }
}
