//! Mission files: TOML text -> a validated `Mission` or an error, never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The CLI refuses text that is not UTF-8 before parsing; the parser sees only `&str`.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(mission) = lander::load::parse(text, "fuzz.toml") {
        // A mission that validates has a fingerprint (every field is hashed).
        assert_eq!(mission.model_fingerprint().len(), 16);
    }
});
