//! lander: plan the free-fall descent of a deep-sea benthic lander.
//!
//! The core ([`mission`], [`physics`]) is pure; [`cli`] reads files, calls it and presents.

pub mod calibrate;
pub mod cli;
pub mod ctd;
pub mod deck;
pub mod divelog;
pub mod format;
pub mod fsutil;
pub mod input;
pub mod live;
pub mod messages;
pub mod mission;
pub mod montecarlo;
pub mod optimize;
pub mod physics;
pub mod plan;
pub mod rebase;
pub mod report;
pub mod signals;
pub mod sweep;
pub mod tui;
