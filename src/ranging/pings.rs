//! A survey's replies as the solver takes them: where the ship was, when, and the travel
//! time. Ship data: what the survey files and the deck box give, parsed.

use crate::geo::LatLon;

/// One reply of the instrument: where the ship was when it interrogated, and the travel time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ping {
    /// 1-based line of the reply in its file.
    pub line: usize,
    /// When, s, on the file's own time base (SIO: since the start of the year; WHOI and
    /// recordings: since midnight of the first day); only the order and spacing matter.
    pub time_s: f64,
    /// The ship's GPS position at the interrogation.
    pub ship: LatLon,
    /// Two-way travel time, s, the instrument's turn-around time included.
    pub twtt_s: f64,
    /// The operator marked the ping as bad (WHOI `*`).
    pub operator_rejected: bool,
}

/// A parsed survey: what its header says and its pings.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// Site or instrument name (empty when the file gives none).
    pub station: String,
    /// Drop point from the header.
    pub drop: Option<LatLon>,
    /// Drop-point depth from the header, m.
    pub depth_m: Option<f64>,
    /// Turn-around time from the header, ms.
    pub tat_ms: Option<f64>,
    /// Sound speed from the header, m/s.
    pub sound_speed_m_s: Option<f64>,
    /// The replies, in file order.
    pub pings: Vec<Ping>,
    /// Interrogations without a reply.
    pub no_reply: usize,
    /// Replies with no GPS fix within `locate::survey::MAX_GPS_GAP_S` (recordings only).
    pub no_position: usize,
}
