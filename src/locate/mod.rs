//! Finding an instrument on the seabed from the deck box's ranges (a relocation survey): the
//! survey files (SIO and WHOI layouts, the program's own `RNG:` + GGA recordings) parsed into
//! pings ([`survey`], ship data), the solver and the survey pattern of [`crate::ranging`]
//! (re-exported as [`solve`] and [`plan`]) and a generator of surveys and ranging feeds with
//! real noise ([`synth`]). Pure: no I/O.
//!
//! Method after Russell, Eilon & Mosher (2019), *OBSrange: a new tool for the precise remote
//! location of ocean-bottom seismometers*, Seismol. Res. Lett. 90(4) 1627–1641.

pub use crate::ranging::{plan, solve};
pub mod survey;
pub mod synth;
