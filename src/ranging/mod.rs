//! The room the relocation shares: a survey's replies ([`Ping`], [`Survey`]), the one solver
//! for east, north, depth and the mean sound speed ([`solve`]) and the pattern the ship steams
//! ([`plan`]), used by `lander locate` (with its survey-file parsers) and by the live view's
//! relocation from the deck box's ranges alike. Pure: no I/O.

pub mod pings;
pub mod plan;
pub mod solve;

pub use pings::{Ping, Survey};
