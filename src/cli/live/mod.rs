//! `lander live`: follow the lander on the USBL feed and re-predict its landing; and
//! `lander import-track`: a recorded feed to a dive log with the same parser and filter.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::RecvTimeoutError;
use std::time::{Duration, Instant};

use clap::{ArgGroup, Args, ValueEnum};

use super::args::DesignArgs;
use super::{CliError, EXIT_OK};
use crate::live::estimate::State;
use crate::live::nmea_udp::NmeaUdp;
use crate::live::record::{DiveLog, Recording};
use crate::live::sentence::OperatorEvent;
use crate::live::session::{self, Report, Session, format_utc, parse_drop_time};
use crate::live::source::{self, Event, LineSplitter, SourceSpec};

mod text;
pub use text::text_line;
use text::{nmea_text, summary_text};

/// How `live` shows the dive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum LiveFormat {
    /// The terminal live view (text when standard output is not a terminal).
    #[default]
    Tui,
    /// One JSON object per fix (JSON Lines), a summary object at the end of input.
    Json,
    /// One readable line per fix.
    Text,
}

/// Slowest `--speed` but 0: a hundredth of real time (a 4-hour dive in 17 days; slower never
/// moves on a watch's time scale).
pub const MIN_SPEED: f64 = 0.01;
/// Fastest `--speed`: a 4-hour dive in 0.14 s, faster than any display (0 is "at once").
pub const MAX_SPEED: f64 = 100_000.0;

/// Where the feed comes from: one source, or a deck box on `--serial` with the ship's GGA on
/// `--udp` or `--tcp`.
#[derive(Debug, Clone, Args)]
#[command(group(ArgGroup::new("source").required(true).multiple(true)
    .args(["udp", "tcp", "serial", "follow", "replay"])))]
pub struct SourceArgs {
    /// Listen for UDP datagrams on ADDR:PORT (e.g. 127.0.0.1:4001).
    #[arg(long, value_name = "ADDR:PORT")]
    pub udp: Option<String>,
    /// Connect to a TCP server at HOST:PORT; reconnects with back-off when the link drops.
    #[arg(long, value_name = "HOST:PORT")]
    pub tcp: Option<String>,
    /// Read a serial device (e.g. /dev/ttyUSB0).
    #[arg(long, value_name = "DEVICE")]
    pub serial: Option<PathBuf>,
    /// Baud rate of --serial (50-4000000).
    #[arg(long, value_name = "N", default_value_t = 9600)]
    pub baud: u32,
    /// Follow a file another program appends to.
    #[arg(long, value_name = "FILE")]
    pub follow: Option<PathBuf>,
    /// Replay recorded feeds at --speed times real time from their own timestamps; several
    /// files (a deck box's log and the ship's GPS log) are merged by time.
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub replay: Vec<PathBuf>,
    /// Speed of --replay: 1 real time, 0 as fast as possible (0, or 0.01-100000).
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub speed: f64,
}

impl SourceArgs {
    /// The sources, checked.
    pub fn spec(&self) -> Result<Vec<SourceSpec>, CliError> {
        if !(self.speed == 0.0 || (MIN_SPEED..=MAX_SPEED).contains(&self.speed)) {
            return Err(CliError::Usage(format!(
                "--speed {}: must be 0 (as fast as possible) or from {MIN_SPEED} to {MAX_SPEED} \
                 times real time",
                self.speed
            )));
        }
        if !(50..=4_000_000).contains(&self.baud) {
            return Err(CliError::Usage(format!(
                "--baud {}: must be from 50 to 4000000",
                self.baud
            )));
        }
        let mut specs = Vec::new();
        if let Some(d) = &self.serial {
            specs.push(SourceSpec::Serial {
                device: d.clone(),
                baud: self.baud,
            });
        }
        if let Some(a) = &self.udp {
            specs.push(SourceSpec::Udp(a.clone()));
        }
        if let Some(a) = &self.tcp {
            specs.push(SourceSpec::Tcp(a.clone()));
        }
        if let Some(p) = &self.follow {
            specs.push(SourceSpec::Follow(p.clone()));
        }
        if !self.replay.is_empty() {
            specs.push(SourceSpec::Replay {
                paths: self.replay.clone(),
                speed: self.speed,
            });
        }
        let combined =
            specs.len() == 2 && self.serial.is_some() && (self.udp.is_some() || self.tcp.is_some());
        if specs.is_empty() {
            return Err(CliError::Usage(
                "give a source: --udp, --tcp, --serial, --follow or --replay".into(),
            ));
        }
        if specs.len() > 1 && !combined {
            return Err(CliError::Usage(
                "give one source, or --serial (the deck box) with --udp or --tcp (the ship's GGA); \
                 --replay takes several files"
                    .into(),
            ));
        }
        Ok(specs)
    }
}

/// Arguments of `live`.
#[derive(Debug, Clone, Args)]
pub struct LiveArgs {
    /// Mission and the design on its way down.
    #[command(flatten)]
    pub design: DesignArgs,
    /// The feed.
    #[command(flatten)]
    pub source: SourceArgs,
    /// UTC time of the drop, HH:MM:SS. Default: the first fix within 10 m of the surface (or
    /// `d` in the live view).
    #[arg(long, value_name = "HH:MM:SS")]
    pub drop_time: Option<String>,
    /// UTC time the release command was sent, HH:MM:SS (or `r` in the live view). Default:
    /// none; the lift-off is then found from the fixes alone.
    #[arg(long, value_name = "HH:MM:SS")]
    pub release_at: Option<String>,
    /// The lander's beacon (transponder) id, e.g. B01 or RNG12.00 for a deck box's release on
    /// 12 kHz. Default: `[live] beacon`, else the beacon that descends like the mission.
    #[arg(long, value_name = "ID")]
    pub beacon: Option<String>,
    /// Record every raw line and every accepted fix (a dive log) in this folder; an existing
    /// recording is never overwritten (a new name is chosen).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// With --record: append to the existing recording instead of starting a new one.
    #[arg(long, requires = "record")]
    pub append: bool,
    /// Output.
    #[arg(long, value_enum, default_value_t = LiveFormat::Tui)]
    pub format: LiveFormat,
    /// No colours in the live view (also with a non-empty NO_COLOR).
    #[arg(long)]
    pub no_color: bool,
    /// Send the lander, its predicted landing point and its predicted surfacing point to a
    /// chart plotter as NMEA 0183 (`TLL` targets 1-3, a `WPL` waypoint `LANDER UP`), by UDP to
    /// HOST:PORT; may be given up to 16 times.
    #[arg(long, value_name = "HOST:PORT")]
    pub nmea_out: Vec<String>,
}

/// Arguments of `import-track`.
#[derive(Debug, Clone, Args)]
pub struct ImportTrackArgs {
    /// The recorded feed (any of the sentences `lander live` reads).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Mission and the design of the dive.
    #[command(flatten)]
    pub design: DesignArgs,
    /// UTC time of the drop, HH:MM:SS. Default: the first fix within 10 m of the surface.
    #[arg(long, value_name = "HH:MM:SS")]
    pub drop_time: Option<String>,
    /// The dive log to write (CSV, time_s,depth_m).
    #[arg(long, value_name = "LOG.csv")]
    pub out: PathBuf,
    /// Replace an output file even if it is read-only.
    #[arg(long)]
    pub force: bool,
    /// Output of the summary (text or json).
    #[arg(long, value_enum, default_value_t = super::args::Format::Text)]
    pub format: super::args::Format,
}

/// A session for the resolved mission and drop time.
fn session(design: &DesignArgs, drop_time: Option<&str>) -> Result<Session, CliError> {
    let r = design.resolve()?;
    let drop = drop_time
        .map(parse_drop_time)
        .transpose()
        .map_err(CliError::Usage)?;
    Session::new(&r.mission, &r.design, r.depth_m, drop).map_err(CliError::Usage)
}

/// The header comments of a dive log written from a feed: what it is, the drop, and the
/// `# dive:` line (design and site) that `lander calibrate` reads for several dives.
fn header(s: &Session, what: &str) -> Vec<String> {
    vec![
        format!("lander {what}: accepted USBL fixes of one descent"),
        s.dive_line(),
        format!(
            "{}{}",
            crate::live::record::DROP_HEADER.trim_start_matches("# "),
            s.track()
                .drop_utc_s()
                .map_or(crate::live::record::DROP_UNKNOWN.into(), format_utc)
        ),
        "depths above the surface are written as 0".into(),
    ]
}

/// The raw log, the dive log with its write-error count, and a second handle on the raw log for
/// the operator's events, when `--record DIR` is given; the command line's drop and release go
/// in the raw log first, so every follower of the recording sees them.
type Opened = (
    Option<crate::live::record::LineFile>,
    Option<crate::live::record::DiveLog>,
    Option<crate::live::record::LineFile>,
);

fn open_recording(a: &LiveArgs, s: &Session, release: Option<f64>) -> Result<Opened, CliError> {
    Ok(match &a.record {
        Some(dir) => {
            let mut r =
                Recording::open(dir, a.append, &header(s, "live")).map_err(CliError::Usage)?;
            // What the operator said on the command line goes in the raw log first, so every
            // follower of the recording sees it.
            let drop = a.drop_time.as_deref().map(parse_drop_time).transpose();
            if let Ok(Some(t)) = drop {
                r.raw.write_line(OperatorEvent::Drop(t).line().as_bytes());
            }
            if let Some(t) = release {
                r.raw
                    .write_line(OperatorEvent::Release(t).line().as_bytes());
            }
            let events = r.raw.try_clone().map_err(CliError::Usage)?;
            (Some(r.raw), Some(DiveLog::new(r.log)), Some(events))
        }
        None => (None, None, None),
    })
}

/// The session of `lander live`'s options: the mission, the drop, the lander's beacon and the
/// release command (returned too, for the recording).
fn live_session(a: &LiveArgs) -> Result<(Session, Option<f64>), CliError> {
    let mut s = session(&a.design, a.drop_time.as_deref())?;
    let release = a
        .release_at
        .as_deref()
        .map(|t| {
            parse_drop_time(t)
                .map_err(|e| CliError::Usage(e.replace("--drop-time", "--release-at")))
        })
        .transpose()?;
    if let Some(b) = &a.beacon
        && (b.trim().is_empty() || b.len() > 64)
    {
        return Err(CliError::Usage(format!(
            "--beacon `{b}`: a beacon id of 1 to 64 characters"
        )));
    }
    s.set_beacon(a.beacon.clone());
    if let Some(t) = release {
        s.release_at(t);
    }
    Ok((s, release))
}

/// The wall-clock no-fix alarm of a live source, as a line of `format`.
fn silence_line(format: LiveFormat, age_s: f64, limit_s: f64) -> String {
    match format {
        LiveFormat::Json => serde_json::json!({
            "type": "alarm", "alarms": ["no-fix"], "last_fix_age_s": age_s,
        })
        .to_string(),
        _ => format!("⚠ no fix for {age_s:.0} s (limit {limit_s:.0} s)"),
    }
}

/// The dive log's share of a report: the drop line once known, and the lander's accepted
/// descent fixes.
fn record_fix(log: &mut DiveLog, s: &Session, report: &Report) {
    log.drop_known(s.track().drop_utc_s().map(format_utc).as_deref());
    if let Some(f) = report.fix.as_ref()
        && f.accepted()
        && s.beacon() == Some(report.beacon.as_str())
        && matches!(report.state, State::Descending | State::Stalled)
        && let Some(t) = f.t_s
    {
        log.fix(t, f.depth_m);
    }
}

/// The end-of-input summary of `lander live` in `format`, with the feed's and the recording's
/// and the NMEA output's counts.
fn summary_out(
    format: LiveFormat,
    s: &Session,
    dropped: u64,
    errors: u64,
    nmea: Option<&NmeaUdp>,
) -> String {
    let summary = s.summary();
    match format {
        LiveFormat::Json => {
            let mut v = serde_json::to_value(&summary).unwrap_or_default();
            if let Some(m) = v.as_object_mut() {
                m.insert("dropped_lines".into(), dropped.into());
                m.insert("record_write_errors".into(), errors.into());
                if let Some(n) = nmea {
                    m.insert("nmea_sent".into(), n.sent().into());
                    m.insert("nmea_send_errors".into(), n.errors().into());
                }
            }
            v.to_string()
        }
        _ => summary_text(&summary, dropped, errors) + &nmea_text(nmea),
    }
}

/// Runs `lander live`.
pub fn run(a: &LiveArgs) -> Result<ExitCode, CliError> {
    let spec = a.source.spec()?;
    let (mut s, release) = live_session(a)?;
    let (raw, mut log, mut events) = open_recording(a, &s, release)?;
    let mut nmea = (!a.nmea_out.is_empty())
        .then(|| NmeaUdp::open(&a.nmea_out))
        .transpose()
        .map_err(CliError::Usage)?;
    let feed = source::start_all(&spec, raw).map_err(CliError::Usage)?;
    let format = match a.format {
        LiveFormat::Tui if std::io::stdout().is_terminal() => {
            let color =
                super::tui::colors_allowed(a.no_color, std::env::var_os("NO_COLOR").as_deref());
            return crate::tui::live::run(s, feed, &spec, log, events.take(), color, nmea)
                .map(|()| ExitCode::from(EXIT_OK))
                .map_err(|e| CliError::Output(format!("live view: {e}")));
        }
        LiveFormat::Tui => LiveFormat::Text,
        f => f,
    };
    // SIGINT, SIGTERM or SIGHUP end the input: the summary is still printed.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let stop_flag = stop.clone();
    let _subscription = crate::signals::subscribe(move |_| {
        stop_flag.store(true, std::sync::atomic::Ordering::Relaxed);
    })
    .ok();
    let mut out = std::io::stdout().lock();
    let live = spec.iter().any(SourceSpec::is_live);
    let mut last_accepted = Instant::now();
    let mut silence_reported = false;
    loop {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            break;
        }
        let event = match feed.rx.recv_timeout(Duration::from_millis(500)) {
            Ok(e) => e,
            Err(RecvTimeoutError::Timeout) => {
                if live
                    && !silence_reported
                    && s.track().dropped()
                    && s.estimator().touchdown().is_none()
                {
                    let age = last_accepted.elapsed().as_secs_f64();
                    let limit = s.estimator().no_fix_limit_s();
                    if age > limit {
                        silence_reported = true;
                        if writeln!(out, "{}", silence_line(format, age, limit)).is_err() {
                            break;
                        }
                    }
                }
                continue;
            }
            Err(RecvTimeoutError::Disconnected) => break,
        };
        match event {
            Event::Line(bytes) => {
                let Some(report) = s.line(&bytes) else {
                    continue;
                };
                if let Some(n) = nmea.as_mut() {
                    n.report(&s, &report);
                }
                if let Some(log) = log.as_mut() {
                    record_fix(log, &s, &report);
                }
                if report.fix.as_ref().is_some_and(|f| f.accepted()) {
                    last_accepted = Instant::now();
                    silence_reported = false;
                }
                // With --beacon the text is the lander's alone; JSON says each role.
                if a.beacon.is_some()
                    && format == LiveFormat::Text
                    && report.role != session::Role::Lander
                {
                    continue;
                }
                let line = match format {
                    LiveFormat::Json => serde_json::to_string(&s.record(&report))
                        .unwrap_or_else(|e| format!("{{\"type\":\"error\",\"error\":\"{e}\"}}")),
                    _ => text_line(&s, &report),
                };
                if writeln!(out, "{line}").is_err() {
                    break;
                }
            }
            Event::Status(m) => crate::messages::status(m),
            Event::End => break,
        }
    }
    let errors = log.as_ref().map_or(0, DiveLog::errors);
    let text = summary_out(format, &s, feed.dropped(), errors, nmea.as_ref());
    let _ = writeln!(out, "{text}").and_then(|()| out.flush());
    Ok(ExitCode::from(EXIT_OK))
}

/// Runs `lander import-track`.
pub fn run_import(a: &ImportTrackArgs) -> Result<ExitCode, CliError> {
    let mut s = session(&a.design, a.drop_time.as_deref())?;
    let shown = a.file.display().to_string();
    let bytes = crate::fsutil::read_limited(&a.file)
        .map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
    let mut rows = Vec::new();
    let mut take = |s: &mut Session, line: &[u8]| {
        if let Some(f) = s.line(line).and_then(|r| r.fix)
            && f.accepted()
            && let Some(t) = f.t_s
        {
            rows.push(format!("{t:.2},{:.2}", f.depth_m.max(0.0)));
        }
        true
    };
    let mut split = LineSplitter::default();
    split.push(&bytes, |l| take(&mut s, l));
    split.finish(|l| take(&mut s, l));
    let mut text: String = header(&s, &format!("import-track {shown}"))
        .iter()
        .map(|h| format!("# {h}\n"))
        .collect();
    text.push_str("time_s,depth_m\n");
    for r in &rows {
        text.push_str(r);
        text.push('\n');
    }
    let out_shown = a.out.display().to_string();
    crate::divelog::parse(&text, &out_shown).map_err(|e| {
        CliError::Usage(format!(
            "{shown}: no dive log written: {} (accepted fixes: {})",
            e.message,
            rows.len()
        ))
    })?;
    let to_stderr = crate::fsutil::is_stdout(&a.out);
    crate::fsutil::write_atomic_with(
        &a.out,
        text.as_bytes(),
        crate::fsutil::WriteOptions { force: a.force },
    )
    .map_err(|e| CliError::Output(format!("--out {e}")))?;
    crate::messages::wrote_with(&a.out, &format!("{} fixes", rows.len()));
    let summary = s.summary();
    let report = match a.format {
        super::args::Format::Json => {
            let mut v = serde_json::to_value(&summary).unwrap_or_default();
            if let Some(m) = v.as_object_mut() {
                m.insert("out".into(), out_shown.clone().into());
            }
            v.to_string()
        }
        _ => summary_text(&summary, 0, 0),
    };
    super::output::summary(&format!("{report}\n"), to_stderr);
    Ok(ExitCode::from(EXIT_OK))
}
