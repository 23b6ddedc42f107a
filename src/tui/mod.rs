//! The deck-side planner: a terminal UI over the core. [`app`] holds the state, its
//! derivation and its one update function, [`keys`] the one binding table, [`view`] draws,
//! [`theme`] colours.
//!
//! The event loop [`run_inputs`] is generic over the ratatui backend and the input source, so
//! tests drive the real loop with key events on a `TestBackend` ([`run`]); [`run_terminal`]
//! sets up and always restores the real terminal, and keeps unsaved edits in a recovery file
//! when a signal or a lost terminal ends the planner.

pub mod action;
pub mod app;
pub mod keys;
pub mod live;
pub mod theme;
pub mod view;

use std::io;
use std::path::PathBuf;
use std::sync::mpsc;

use crossterm::event::{self, Event};
use ratatui::Terminal;
use ratatui::backend::Backend;

pub use app::{Action, App, Options};

/// Why the planner stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    /// Reading terminal events failed.
    #[error("terminal input: {0}")]
    Input(#[from] io::Error),
    /// Drawing to the terminal failed.
    #[error("terminal output: {0}")]
    Output(String),
}

/// What the event loop reacts to: the terminal's events and the signals that end the process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Input {
    /// A key, a resize, ...
    Terminal(Event),
    /// SIGTERM, SIGHUP or SIGINT arrived (see [`crate::signals`]).
    Signal(i32),
}

/// How the event loop ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The user quit.
    Quit,
    /// The input ran out (a test's events, or the terminal's input closed).
    InputEnded,
    /// A signal arrived.
    Signal(i32),
}

/// Runs the planner on terminal events (see [`run_inputs`]).
pub fn run<B, E>(terminal: &mut Terminal<B>, app: &mut App, events: E) -> Result<Ended, TuiError>
where
    B: Backend,
    E: IntoIterator<Item = io::Result<Event>>,
{
    run_inputs(
        terminal,
        app,
        events.into_iter().map(|e| e.map(Input::Terminal)),
    )
}

/// Runs the planner: draws, then for each input updates the app and redraws when something
/// changed (input or resize), until the app quits, a signal arrives or `inputs` ends. Nothing
/// is drawn while waiting. The terminal's size reaches the app measured by the view.
pub fn run_inputs<B, I>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    inputs: I,
) -> Result<Ended, TuiError>
where
    B: Backend,
    I: IntoIterator<Item = io::Result<Input>>,
{
    let draw = |terminal: &mut Terminal<B>, app: &App| {
        terminal
            .draw(|f| view::render(f, app))
            .map(|_| ())
            .map_err(|e| TuiError::Output(e.to_string()))
    };
    if let Ok(size) = terminal.size() {
        app.set_screen(view::screen(size.width, size.height));
    }
    draw(terminal, app)?;
    for input in inputs {
        let event = match input? {
            Input::Signal(sig) => return Ok(Ended::Signal(sig)),
            Input::Terminal(event) => event,
        };
        if let Event::Resize(width, height) = event {
            terminal
                .autoresize()
                .map_err(|e| TuiError::Output(e.to_string()))?;
            app.set_screen(view::screen(width, height));
        }
        let redraw = app.handle_event(&event);
        if app.should_quit() {
            return Ok(Ended::Quit);
        }
        if redraw {
            draw(terminal, app)?;
        }
    }
    Ok(Ended::InputEnded)
}

/// Terminal events, read blocking from crossterm (so nothing runs while the user is idle).
pub fn terminal_events() -> impl Iterator<Item = io::Result<Event>> {
    std::iter::repeat_with(event::read)
}

/// The terminal's events and the ending signals on one channel: a thread reads the terminal
/// (blocking, so nothing runs while the user is idle; it stops at the first read error, which
/// it passes on), and the signal thread ([`crate::signals`]) sends what arrives. Other
/// sources can be added by cloning the sender.
pub fn terminal_inputs() -> Result<
    (
        mpsc::Receiver<io::Result<Input>>,
        crate::signals::Subscription,
    ),
    TuiError,
> {
    let (tx, rx) = mpsc::channel();
    let signal_tx = tx.clone();
    let subscription = crate::signals::subscribe(move |sig| {
        let _ = signal_tx.send(Ok(Input::Signal(sig)));
    })
    .map_err(TuiError::Output)?;
    std::thread::Builder::new()
        .name("terminal input".into())
        .spawn(move || {
            loop {
                let event = event::read();
                let failed = event.is_err();
                if tx.send(event.map(Input::Terminal)).is_err() || failed {
                    break;
                }
            }
        })
        .map_err(TuiError::Input)?;
    Ok((rx, subscription))
}

/// How [`run_terminal`] ended.
#[derive(Debug)]
pub struct Exit {
    /// The signal that ended the planner, if one did.
    pub signal: Option<i32>,
    /// Where the unsaved design was kept when the planner did not end by quitting (or why it
    /// could not be kept); `None` when there was nothing to keep.
    pub recovery: Option<Result<PathBuf, String>>,
    /// The error that ended the planner, if one did.
    pub error: Option<TuiError>,
}

/// Puts the terminal in raw mode on the alternate screen (no mouse capture), with a panic hook
/// that restores it ([`restore_terminal`]) before the panic message is printed.
pub fn enter_terminal() -> Result<ratatui::DefaultTerminal, TuiError> {
    match ratatui::try_init() {
        Ok(t) => {
            let previous = std::panic::take_hook();
            std::panic::set_hook(Box::new(move |info| {
                restore_terminal();
                previous(info);
            }));
            Ok(t)
        }
        Err(e) => {
            // Raw mode may already be on when entering the alternate screen failed.
            restore_terminal();
            Err(e.into())
        }
    }
}

/// Leaves raw mode and the alternate screen and shows the cursor; failures are ignored (the
/// terminal may be gone, as after SIGHUP).
pub fn restore_terminal() {
    ratatui::restore();
    let _ = crossterm::execute!(io::stdout(), crossterm::cursor::Show);
}

/// Runs the planner on the real terminal: raw mode and the alternate screen, no mouse
/// capture, and the terminal restored on quit, on error, on a signal (TERM, HUP, INT) and on
/// panic (ratatui's panic hook). Ctrl+C arrives as a key in raw mode and quits through the
/// binding table. Ended any other way than by quitting (a signal, a lost terminal), the
/// unsaved design is first kept in the recovery file ([`App::write_recovery`]).
pub fn run_terminal(app: &mut App) -> Result<Exit, TuiError> {
    let mut terminal = enter_terminal()?;
    // After raw mode is on: the input thread's first read must see the raw terminal.
    let (inputs, subscription) = match terminal_inputs() {
        Ok(i) => i,
        Err(e) => {
            restore_terminal();
            return Err(e);
        }
    };
    let result = run_inputs(&mut terminal, app, inputs);
    let recovery = match result {
        Ok(Ended::Quit) => None,
        _ => app.write_recovery(),
    };
    restore_terminal();
    drop(subscription);
    Ok(match result {
        Ok(ended) => Exit {
            signal: match ended {
                Ended::Signal(sig) => Some(sig),
                _ => None,
            },
            recovery,
            error: None,
        },
        Err(e) => Exit {
            signal: None,
            recovery,
            error: Some(e),
        },
    })
}
