//! Live descent tracking: follow the lander on the ship's USBL feed and re-predict
//! its landing.
//!
//! ```text
//! source thread ──lines──► [raw log] ──► sentence::parse ──► Track ──► Estimator ──► view
//!  (udp/tcp/serial/          every line    pure, counted     drop time,   refit, ETA,   json/text/
//!   follow/replay)           recorded      rejections        outliers     landing, alarms  tui
//! ```
//!
//! [`sentence`], [`track`] and [`estimate`] are pure; [`session::Session`] ties them together
//! for one stream; [`source`] and [`record`] are the thin I/O shells.

pub mod estimate;
pub mod record;
pub mod sentence;
pub mod session;
pub mod source;
pub mod synth;
pub mod track;
