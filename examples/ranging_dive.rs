//! Writes a synthetic ranging dive to standard output: the deck box's `RNG:` replies, the
//! ship's `$GPGGA` and the operator's release line of a whole dive, merged by time, with the
//! ship steaming the relocation survey round the drop point while the lander is on the seabed
//! ([`lander::live::relocate::synth::RangingDive::example`]):
//! `cargo run --example ranging_dive -- [whole|late] [SEED]`, with
//! - `whole` (the default): from the drop to five minutes after the surfacing;
//! - `late`: the view started during the survey (the lander already on the seabed);
//! - SEED the noise's seed (default 2024).
//!
//! Follow it with `lander live --replay FILE --speed 0` and the mission the generator tracks it
//! with: the embedded one with a uniform current of 4.5 cm/s toward the north-east (the true
//! current 10 % stronger); the truth is printed on standard error.

use std::io::Write;

use lander::live::relocate::synth::{self, RangingDive};

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut spec = RangingDive::example();
    if let Some(seed) = args.get(1) {
        match seed.parse() {
            Ok(s) => spec.seed = s,
            Err(_) => {
                eprintln!("ranging_dive: seed `{seed}`: give a whole number");
                return std::process::ExitCode::from(2);
            }
        }
    }
    let m = lander::mission::embedded();
    let whole = match synth::generate(&m, &spec) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("ranging_dive: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    let feed = match args.first().map_or("whole", String::as_str) {
        "whole" => whole,
        "late" => {
            spec.feed_from_s = whole.truth.landing_s + spec.survey_after_landing_s + 300.0;
            match synth::generate(&m, &spec) {
                Ok(f) => f,
                Err(e) => {
                    eprintln!("ranging_dive: {e}");
                    return std::process::ExitCode::from(2);
                }
            }
        }
        other => {
            eprintln!("ranging_dive: `{other}`: allowed whole or late");
            return std::process::ExitCode::from(2);
        }
    };
    eprintln!("ranging_dive: truth {:?}", feed.truth);
    let _ = std::io::stdout().lock().write_all(feed.text.as_bytes());
    std::process::ExitCode::SUCCESS
}
