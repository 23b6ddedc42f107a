//! CTD casts (Sea-Bird `.cnv`) in, a water column out: parse, process and use as a mission's
//! water.
//!
//! - [`cnv`]: the pure parser, bytes → [`cnv::Cast`] (header, columns, scans) or a
//!   [`cnv::CnvError`] naming the line.
//! - [`profile`]: the processing, cast → [`profile::Profile`]: keep the downcast, drop flagged
//!   and missing scans, remove spikes, bin in depth, TEOS-10 variables per bin.
//! - [`teos10`]: the TEOS-10 conversions `gsw` 0.2.3 lacks (`pt_from_t`, `ct_from_t`).
//! - [`water`]: missions with `[water] model = "cast"`: the cast as their water column.
//!
//! Everything here is pure (no I/O): the CLI and the mission loader read the file.

pub mod cnv;
pub mod profile;
pub mod teos10;
pub mod water;
