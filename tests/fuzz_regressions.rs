//! Inputs that once crashed a fuzz target (`fuzz/regressions/TARGET/`) go through the same
//! parser as the target, here in the ordinary test suite: each must give a value or an error,
//! never a panic.

use std::path::PathBuf;

/// The kept inputs of one target.
fn inputs(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut out: Vec<(PathBuf, Vec<u8>)> = entries
        .flatten()
        .map(|e| e.path())
        .map(|p| {
            let bytes = std::fs::read(&p).expect("regression input readable");
            (p, bytes)
        })
        .collect();
    out.sort();
    out
}

#[test]
fn the_fit_table_that_broke_the_svd_is_refused() {
    let kept = inputs("fit_tables");
    assert!(!kept.is_empty(), "the SVD input is kept");
    for (path, bytes) in kept {
        let text = String::from_utf8_lossy(&bytes);
        let e = lander::calibrate::coeffs::fit_drag(&text, "t.csv")
            .expect_err("a velocity of 6.7e164 m/s is out of range");
        assert!(
            e.to_string().contains("velocity_m_s"),
            "{}: {e}",
            path.display()
        );
        let _ = lander::calibrate::coeffs::fit_plate(&text, "t.csv");
        let _ = lander::calibrate::coeffs::fit_added_mass(&text, "t.csv");
    }
}

#[test]
fn the_cast_with_a_non_ascii_month_parses_or_is_refused() {
    let kept = inputs("ctd");
    assert!(!kept.is_empty(), "the cast is kept");
    for (_, bytes) in kept {
        if let Ok(cast) = lander::ctd::cnv::parse(&bytes) {
            let _ = lander::ctd::profile::process(&cast, &lander::ctd::profile::Options::default());
        }
    }
}

#[test]
fn every_kept_input_of_the_text_parsers_parses_or_is_refused() {
    for (_, bytes) in inputs("mission") {
        let _ = lander::load::parse(&String::from_utf8_lossy(&bytes), "m.toml");
    }
    for (_, bytes) in inputs("divelog") {
        let _ = lander::divelog::parse(&String::from_utf8_lossy(&bytes), "d.csv");
    }
    for (_, bytes) in inputs("stations") {
        let _ = lander::deck::stations::parse(&String::from_utf8_lossy(&bytes), "s.csv");
    }
    for (_, bytes) in inputs("usbl") {
        for line in bytes.split(|b| *b == b'\n') {
            let _ = lander::live::sentence::parse(line);
        }
    }
}
