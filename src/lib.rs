//! lander: plan the free-fall descent of a deep-sea benthic lander.
//!
//! Layers, each using only those below it (`docs/src/architecture.md`, kept by
//! `tests/layers.rs`): the faces ([`cli`], [`tui`], [`report`]) over the assembly ([`load`],
//! the live feed's sources) over the work ([`optimize`], [`calibrate`], [`deck`], …) over the
//! ship's data ([`ctd`]) over [`physics`] over plain data ([`mission`]). The core is pure;
//! the faces read files through [`load`], call it and present.

pub mod calibrate;
pub mod cli;
pub mod ctd;
pub mod deck;
pub mod divelog;
pub mod format;
pub mod fsutil;
pub mod geo;
pub mod html;
pub mod input;
pub mod live;
pub mod load;
pub mod locate;
pub mod messages;
pub mod mission;
pub mod montecarlo;
pub mod optimize;
pub mod physics;
pub mod plan;
pub mod ranging;
pub mod rebase;
pub mod report;
pub mod signals;
pub mod sweep;
pub mod tui;
