//! The live view of `lander live`: the planned and re-predicted descent with the fixes, the
//! plan view, the ETA, the drag scale, the alarms and the feed's health.
//!
//! [`LiveView`] holds the session and what the charts need; [`LiveView::handle`] takes the
//! feed's lines and the keys; [`view::render`] draws it (tested on a `TestBackend`). [`run`]
//! owns the real terminal: raw mode, alternate screen, restored on quit, on error, on a signal
//! and on panic (the planner's [`crate::tui::enter_terminal`] and its hook). The loop takes a
//! bounded batch of the feed's lines without waiting, then waits at most 50 ms for a key, so a
//! line never waits for a key nor a key for a line; it redraws when something changed and
//! once a second for the clocks.

pub mod view;

use std::sync::mpsc;
use std::time::{Duration, Instant};

use crossterm::event::{Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};

use crate::live::estimate::State;
use crate::live::nmea_udp::NmeaUdp;
use crate::live::record::LineFile;
use crate::live::sentence::OperatorEvent;
use crate::live::session::Session;
use crate::live::source::{Event, Feed, SourceSpec};
use crate::tui::Input;
use crate::tui::theme::Theme;

/// Most fixes kept for drawing (each of accepted and rejected); older ones are thinned.
pub const MAX_DRAWN: usize = 4000;

/// Which panes show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Panes {
    /// The depth chart and the plan view.
    #[default]
    Both,
    /// The depth chart only.
    Chart,
    /// The plan view only.
    Plan,
}

/// The live view's state.
#[derive(Debug)]
pub struct LiveView {
    /// The tracking.
    pub session: Session,
    /// The source in words.
    pub source: String,
    /// Accepted fixes: (t min, depth m).
    pub accepted: Vec<(f64, f64)>,
    /// Rejected fixes: (t min, depth m).
    pub rejected: Vec<(f64, f64)>,
    /// Track in the plan view: (east m, north m).
    pub track: Vec<(f64, f64)>,
    /// Wall clock of the last accepted fix.
    pub last_fix_at: Option<Instant>,
    /// Seconds since the last accepted fix (set by the caller's clock; tests fix it).
    pub last_fix_age_s: Option<f64>,
    /// Lines dropped by the feed.
    pub dropped: u64,
    /// Failed recording writes.
    pub record_errors: u64,
    /// The latest link news.
    pub status: Option<String>,
    /// Whether the feed has ended.
    pub ended: bool,
    /// Panes shown.
    pub panes: Panes,
    /// Help shown.
    pub help: bool,
    /// Quit asked.
    pub quit: bool,
    /// Colours.
    pub theme: Theme,
    /// The source is live (its silence raises the no-fix alarm by the wall clock).
    pub live: bool,
    /// Drawn points of the beacons not followed now: (accepted, rejected, track).
    pub others: std::collections::BTreeMap<String, Drawn>,
    /// An operator's event (a key) for the raw log, taken by the loop.
    pub event: Option<OperatorEvent>,
    /// The chart plotters' NMEA sender (`--nmea-out`), fed every report.
    pub nmea: Option<NmeaUdp>,
}

/// The points drawn for one beacon: accepted (t min, depth m), rejected, track (east, north m).
pub type Drawn = (Vec<(f64, f64)>, Vec<(f64, f64)>, Vec<(f64, f64)>);

impl LiveView {
    /// A view of `session` fed by `sources`.
    pub fn new(session: Session, sources: &[SourceSpec], color: bool) -> Self {
        LiveView {
            session,
            source: sources
                .iter()
                .map(SourceSpec::describe)
                .collect::<Vec<_>>()
                .join(" + "),
            accepted: Vec::new(),
            rejected: Vec::new(),
            track: Vec::new(),
            last_fix_at: None,
            last_fix_age_s: None,
            dropped: 0,
            record_errors: 0,
            status: None,
            ended: false,
            panes: Panes::Both,
            help: false,
            quit: false,
            theme: Theme::new(color),
            live: sources.iter().any(SourceSpec::is_live),
            others: std::collections::BTreeMap::new(),
            event: None,
            nmea: None,
        }
    }

    /// Takes one line of the feed; returns the followed beacon's accepted descent fix
    /// (t s, depth m) for the dive-log recording.
    pub fn line(&mut self, bytes: &[u8]) -> Option<(f64, f64)> {
        let report = self.session.line(bytes)?;
        if let Some(n) = self.nmea.as_mut() {
            n.report(&self.session, &report);
        }
        let fix = report.fix.as_ref()?;
        let t = fix.t_s?;
        let point = (t / 60.0, fix.depth_m);
        if self.session.beacon() != Some(report.beacon.as_str()) {
            let d = self.others.entry(report.beacon.clone()).or_default();
            if fix.accepted() {
                push_bounded(&mut d.0, point);
                if let (Some(e), Some(n)) = (fix.east_m, fix.north_m) {
                    push_bounded(&mut d.2, (e, n));
                }
            } else if report.rejected.is_some() && !report.before_drop {
                push_bounded(&mut d.1, point);
            }
            return None;
        }
        if fix.accepted() {
            push_bounded(&mut self.accepted, point);
            if let (Some(e), Some(n)) = (fix.east_m, fix.north_m) {
                push_bounded(&mut self.track, (e, n));
            }
            self.last_fix_at = Some(Instant::now());
            self.last_fix_age_s = Some(0.0);
            let descent = matches!(report.state, State::Descending | State::Stalled);
            return descent.then_some((t, fix.depth_m));
        }
        if report.rejected.is_some() && !report.before_drop {
            push_bounded(&mut self.rejected, point);
        }
        None
    }

    /// Takes a key; true when the view changed.
    pub fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) -> bool {
        if self.help {
            self.help = false;
            return true;
        }
        match code {
            KeyCode::Char('q') | KeyCode::Esc => self.quit = true,
            KeyCode::Char('c') if modifiers.contains(KeyModifiers::CONTROL) => self.quit = true,
            KeyCode::Char('?') => self.help = true,
            KeyCode::Char('v') => {
                self.panes = match self.panes {
                    Panes::Both => Panes::Chart,
                    Panes::Chart => Panes::Plan,
                    Panes::Plan => Panes::Both,
                }
            }
            KeyCode::Char('d') => match self.session.drop_now() {
                Some(ev) => self.event = Some(ev),
                None => {
                    self.status = Some("d: the drop is known already (or no time seen yet)".into());
                }
            },
            KeyCode::Char('r') => match self.session.release_now() {
                Some(ev) => {
                    self.status = Some("release command noted".into());
                    self.event = Some(ev);
                }
                None => {
                    self.status =
                        Some("r: a release was noted already (or no time seen yet)".into());
                }
            },
            KeyCode::Char('b') => self.next_beacon(),
            _ => return false,
        }
        true
    }

    /// Follows the next beacon heard, keeping each beacon's drawn points.
    pub fn next_beacon(&mut self) {
        let before = self.session.beacon().map(str::to_string);
        let Some(now) = self.session.cycle_beacon().map(str::to_string) else {
            self.status = Some("b: no beacon heard yet".into());
            return;
        };
        if before.as_deref() == Some(now.as_str()) {
            self.status = Some(format!("b: {now} is the only beacon heard"));
            return;
        }
        let mine = (
            std::mem::take(&mut self.accepted),
            std::mem::take(&mut self.rejected),
            std::mem::take(&mut self.track),
        );
        if let Some(b) = before {
            self.others.insert(b, mine);
        }
        let (a, r, t) = self.others.remove(&now).unwrap_or_default();
        (self.accepted, self.rejected, self.track) = (a, r, t);
        self.status = Some(format!("following beacon {now}"));
    }

    /// The wall-clock age of the last fix, updated; true when the shown second changed.
    pub fn tick(&mut self) -> bool {
        let age = self.last_fix_at.map(|t| t.elapsed().as_secs_f64());
        let changed = age.map(f64::floor) != self.last_fix_age_s.map(f64::floor);
        self.last_fix_age_s = age;
        changed
    }

    /// The alarms now: the session's at the last fix, with the wall-clock no-fix alarm of a
    /// live source.
    pub fn alarms(&self) -> Vec<crate::live::estimate::Alarm> {
        if !self.following_lander() {
            return Vec::new();
        }
        let est = self.session.estimator();
        let last = est.last_fix_s();
        let now = match (self.live, last, self.last_fix_age_s) {
            (true, Some(t), Some(age)) => Some(t + age),
            _ => last,
        };
        est.alarms(now)
    }

    /// Whether the followed beacon is the lander's (another's has no predictions or alarms).
    pub fn following_lander(&self) -> bool {
        self.session
            .beacon()
            .is_none_or(|b| self.session.role(b) == crate::live::session::Role::Lander)
    }

    /// Fixes per minute over the last ten minutes of the feed's own time.
    pub fn fixes_per_min(&self) -> f64 {
        let Some(&(last, _)) = self.accepted.last() else {
            return 0.0;
        };
        let from = last - 10.0;
        let n = self
            .accepted
            .iter()
            .rev()
            .take_while(|p| p.0 > from)
            .count();
        let span = (last - self.accepted.first().map_or(last, |p| p.0)).clamp(1.0, 10.0);
        n as f64 / span
    }

    /// Whether the lander is down (nothing more to predict until the release).
    pub fn landed(&self) -> bool {
        matches!(
            self.session.estimator().state(),
            State::Landed | State::Releasing
        )
    }
}

/// Pushes `p`, dropping every other old point when full (memory stays bounded).
fn push_bounded(v: &mut Vec<(f64, f64)>, p: (f64, f64)) {
    if v.len() >= MAX_DRAWN {
        let mut i = 0;
        v.retain(|_| {
            i += 1;
            i % 2 == 1
        });
    }
    v.push(p);
}

/// Runs the live view on the real terminal until `q`, a signal or a lost terminal.
pub fn run(
    session: Session,
    feed: Feed,
    spec: &[SourceSpec],
    mut log: Option<crate::live::record::DiveLog>,
    mut events: Option<LineFile>,
    color: bool,
    nmea: Option<NmeaUdp>,
) -> Result<(), String> {
    let mut app = LiveView::new(session, spec, color);
    app.nmea = nmea;
    let mut terminal = crate::tui::enter_terminal().map_err(|e| e.to_string())?;
    let (inputs, subscription) = match crate::tui::terminal_inputs() {
        Ok(i) => i,
        Err(e) => {
            crate::tui::restore_terminal();
            return Err(e.to_string());
        }
    };
    let mut result = Ok(());
    let mut dirty = true;
    loop {
        if dirty {
            if let Err(e) = terminal.draw(|f| view::render(f, &app)) {
                result = Err(e.to_string());
                break;
            }
            dirty = false;
        }
        // The feed first, a bounded batch, never waiting on it.
        let mut batch = 0;
        while batch < 2000 {
            match feed.rx.try_recv() {
                Ok(Event::Line(bytes)) => {
                    let fix = app.line(&bytes);
                    if let Some(log) = log.as_mut() {
                        let drop = app.session.track().drop_utc_s();
                        log.drop_known(drop.map(crate::live::session::format_utc).as_deref());
                        if let Some((t, depth)) = fix {
                            log.fix(t, depth);
                        }
                    }
                    dirty = true;
                }
                Ok(Event::Status(s)) => {
                    app.status = Some(s);
                    dirty = true;
                }
                Ok(Event::End) => {
                    app.ended = true;
                    app.status = Some("end of the replay".into());
                    dirty = true;
                }
                Err(_) => break,
            }
            batch += 1;
        }
        // Then the keys, waiting a little only when the feed is quiet.
        let wait = if batch == 0 { POLL } else { Duration::ZERO };
        match inputs.recv_timeout(wait) {
            Ok(Ok(Input::Terminal(TermEvent::Key(k)))) if k.kind == KeyEventKind::Press => {
                dirty |= app.key(k.code, k.modifiers);
            }
            Ok(Ok(Input::Terminal(TermEvent::Resize(..)))) => {
                let _ = terminal.autoresize();
                dirty = true;
            }
            Ok(Ok(Input::Signal(_))) => break,
            Ok(Err(e)) => {
                result = Err(e.to_string());
                break;
            }
            Ok(Ok(_)) | Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        app.dropped = feed.dropped();
        app.record_errors = log.as_ref().map_or(0, crate::live::record::DiveLog::errors);
        if let (Some(ev), Some(events)) = (app.event.take(), events.as_mut()) {
            events.write_line(ev.line().as_bytes());
        }
        dirty |= app.tick();
        if app.quit {
            break;
        }
    }
    crate::tui::restore_terminal();
    drop(subscription);
    result
}

/// How long the loop waits for a key when the feed is quiet.
const POLL: Duration = Duration::from_millis(50);
