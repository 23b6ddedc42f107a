//! Writes a synthetic relocation survey to standard output (see assets/locate/README.md):
//! `cargo run --example locate_survey -- LAYOUT [PATTERN] [SEED]`, with
//! - LAYOUT `sio`, `whoi`, `recording` (the deck box's `RNG:` lines and the ship's `$GPGGA` in
//!   one file), `deck` or `gps` (the same as two files to merge by time);
//! - PATTERN `plan` (the survey plan's circle and radial legs, the default), `line` (eight pings
//!   on a straight line 500 m east of the drop point) or `one-side` (a quarter circle);
//! - SEED the noise's seed (default 24).
//!
//! The lander is 290 m west and 170 m south of the drop point at 4750 m, the sound speed
//! 1506 m/s, the TAT 13 ms, with 1.5 ms timing noise, 2 m GPS noise, 12 % no replies and 4 %
//! multipath ([`lander::locate::synth::SurveySpec::example`]).

use std::io::Write;

use lander::locate::synth::{self, Pattern, SurveySpec};

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let layout = args.first().map_or("sio", String::as_str);
    let mut spec = SurveySpec::example();
    match args.get(1).map_or("plan", String::as_str) {
        "plan" => {}
        "line" => {
            spec.pattern = Pattern::Line {
                length_m: 3000.0,
                offset_m: 500.0,
            };
            spec.ping_interval_s = 100;
            spec.no_reply_fraction = 0.0;
            spec.multipath_fraction = 0.0;
        }
        "one-side" => {
            spec.pattern = Pattern::OneSide;
            spec.ping_interval_s = 30;
        }
        other => {
            eprintln!("locate_survey: pattern `{other}`: allowed plan, line or one-side");
            return std::process::ExitCode::from(2);
        }
    }
    if let Some(seed) = args.get(2) {
        match seed.parse() {
            Ok(s) => spec.seed = s,
            Err(_) => {
                eprintln!("locate_survey: seed `{seed}`: a whole number from 0 to 2^64-1");
                return std::process::ExitCode::from(2);
            }
        }
    }
    let survey = synth::generate(&spec);
    let text = match layout {
        "sio" => synth::to_sio(&survey),
        "whoi" => synth::to_whoi(&survey),
        "recording" => synth::to_recording(&survey),
        "deck" => synth::to_recordings(&survey).0,
        "gps" => synth::to_recordings(&survey).1,
        other => {
            eprintln!("locate_survey: layout `{other}`: allowed sio, whoi, recording, deck or gps");
            return std::process::ExitCode::from(2);
        }
    };
    let mut out = std::io::stdout().lock();
    if out.write_all(text.as_bytes()).is_err() {
        return std::process::ExitCode::from(1);
    }
    std::process::ExitCode::SUCCESS
}
