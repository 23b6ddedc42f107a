//! Relocation-survey files (`lander locate`): any bytes through the SIO, WHOI and deck-box
//! recording parsers give pings or an error naming a line, never a panic; a parsed ping has a
//! finite, positive travel time and a position on the globe; a parsed survey through the solver
//! (a few bootstrap runs) gives a fix with finite figures or an error, never a panic.
#![no_main]

use lander::locate::solve::{self, Settings};
use lander::locate::survey::{self, Survey};
use libfuzzer_sys::fuzz_target;

fn check(s: &Survey) {
    for p in &s.pings {
        assert!(p.twtt_s.is_finite() && p.twtt_s > 0.0, "{p:?}");
        assert!(p.time_s.is_finite(), "{p:?}");
        assert!(
            p.ship.latitude_deg.abs() <= 90.0 && p.ship.longitude_deg.abs() <= 180.0,
            "{p:?}"
        );
    }
    let settings = Settings {
        tat_ms: 13.0,
        sound_speed_m_s: 1500.0,
        bootstrap: 8,
        seed: 1,
        drop: None,
        depth_m: None,
        ship_motion: true,
    };
    if let Ok(fix) = solve::locate(s, &settings) {
        assert!(fix.depth_m.is_finite() && fix.east_m.is_finite() && fix.north_m.is_finite());
        assert!(fix.rms_ms.is_finite(), "{fix:?}");
    }
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = survey::detect(&text);
    if let Ok(s) = survey::parse_sio(&text) {
        check(&s);
    }
    if let Ok(s) = survey::parse_whoi(&text) {
        check(&s);
    }
    if let Ok(events) = survey::recording_events(&text) {
        // The same recording as one file and as two (merged by time).
        let half = events.len() / 2;
        let two = vec![events[..half].to_vec(), events[half..].to_vec()];
        for files in [vec![events.clone()], two] {
            if let Ok(surveys) = survey::merge_recording(&files) {
                surveys.iter().for_each(check);
            }
        }
    }
});
