//! Writes a synthetic feed to standard output (see assets/live/README.md):
//! `cargo run --example live_feed -- shipped > assets/live/descent-2021.nmea`, and
//! - `whole-dive` (assets/live/whole-dive.nmea): descent, bottom, release, ascent, surface, with
//!   a CTD rosette's beacon beside the lander's;
//! - `no-release` (assets/live/no-release.nmea): the release command never lifts the lander;
//! - `deck-box` and `deck-gga` (assets/live/whole-dive-deckbox.log, whole-dive-gga.nmea): the
//!   whole dive as a deck box's range replies and the ship's GPS, two files to merge by time;
//! - `three-hours` and `four-hours`: the speed cases (not shipped).

use std::io::Write;

use lander::live::synth::{DivePlan, Plan, feed, whole_dive, whole_dive_ranges};
use lander::mission::live::{DEFAULT_SOUND_SPEED_M_S, DEFAULT_TURN_TIME_MS};

fn main() -> std::process::ExitCode {
    let which = std::env::args().nth(1).unwrap_or_else(|| "shipped".into());
    let m = lander::mission::embedded();
    let ranges = |part: usize| {
        whole_dive_ranges(
            &m,
            &DivePlan::shipped(),
            DEFAULT_SOUND_SPEED_M_S,
            DEFAULT_TURN_TIME_MS / 1000.0,
        )
        .map(|(deck, gga)| if part == 0 { deck } else { gga })
    };
    let text = match which.as_str() {
        "shipped" => feed(&m, &Plan::shipped()),
        "three-hours" => feed(&m, &Plan::three_hours()),
        "whole-dive" => whole_dive(&m, &DivePlan::shipped()),
        "no-release" => whole_dive(&m, &DivePlan::no_release()),
        "four-hours" => whole_dive(&m, &DivePlan::four_hours()),
        "deck-box" => ranges(0),
        "deck-gga" => ranges(1),
        other => {
            eprintln!(
                "live_feed: `{other}`: allowed shipped, whole-dive, no-release, deck-box, \
                 deck-gga, three-hours or four-hours"
            );
            return std::process::ExitCode::from(2);
        }
    };
    match text {
        Ok(text) => {
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("live_feed: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
