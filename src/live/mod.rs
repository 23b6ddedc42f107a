//! Live tracking of the whole dive: follow the lander on the ship's USBL feed or the deck box's
//! ranges, re-predict its landing, then its lift-off and surfacing.
//!
//! ```text
//! source threads ──lines──► [raw log] ──► sentence::parse ──► Track ──► Estimator ──► view
//!  (udp/tcp/serial/          every line    pure, counted     per beacon:  refit, ETA,   json/text/
//!   follow/replay)           recorded      rejections        drop, outliers  ascent, alarms  tui
//! ```
//!
//! [`sentence`] is the pure parser (ship data); [`track`], [`estimate`] (with [`nominal`],
//! [`place`], [`ascent`], [`state`]), [`range`] and [`session::Session`] are the pure work;
//! [`source`] and [`record`] are the thin I/O shells. For the bridge, [`position`] gives the
//! positions in degrees and [`nmea_out`] the chart plotters' sentences (pure), which
//! [`nmea_udp`] sends (a thin shell).

pub mod ascent;
pub mod estimate;
pub mod nmea_out;
pub mod nmea_udp;
pub mod nominal;
pub mod place;
pub mod position;
pub mod record;
pub mod relocate;
pub mod sentence;
pub mod session;
pub mod sound;
pub mod source;
pub mod state;
pub mod synth;
pub mod track;
