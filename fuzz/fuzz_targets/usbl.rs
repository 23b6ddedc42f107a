//! USBL and GNSS sentences and deck-box range replies (`lander live`): each line -> a sentence
//! or a reason to skip it, never a panic; an accepted fix has a finite depth, a range reply a
//! finite, positive travel time.
#![no_main]

use lander::live::sentence::{self, Sentence};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for line in data.split(|b| *b == b'\n') {
        match sentence::parse(line) {
            Ok(Sentence::Fix(fix)) => assert!(fix.depth_m.is_finite(), "{fix:?}"),
            Ok(Sentence::Range(r)) => {
                assert!(
                    r.two_way_s.is_none_or(|t| t.is_finite() && t > 0.0),
                    "{r:?}"
                );
                assert!(r.time_of_day_s.is_finite());
            }
            _ => {}
        }
    }
});
