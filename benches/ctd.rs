//! CTD casts: reading and binning a long cast, and the planner's keystroke on a cast mission.
//!
//! `read_and_bin_70000_scans`: parse a generated 70 000-scan Sea-Bird cast (11 fixed-width
//! columns, conductivity only, so Practical Salinity is computed per scan by `SP_from_C`), keep
//! the downcast, despike, bin at 2 m and compute TEOS-10 per bin; target < 50 ms.
//! `parse_71325_scans_31_columns` and `read_and_bin_71325_scans_31_columns`: the same on a
//! 24 MB cast of 31 columns (20 of them voltages the profile never reads), the size of a long
//! SBE 9 cast with every channel exported; only the used columns are parsed, target < 50 ms
//! for the whole `lander ctd` process. `LANDER_WRITE_CAST=FILE` writes that cast to FILE (to
//! time `target/release/lander ctd FILE`).
//! `keystroke_cast_mission_120x40`: one design change and one 120×40 frame of the planner on a
//! mission whose water column is the North Pacific fixture cast (held below 196 m); target
//! < 2 ms. `keystroke_cast_seawater_mission_120x40`: the same on the sea-water mission with its
//! `[water]` replaced by the cast (so the keystroke also plans the dive and runs its Monte Carlo).
//!
//! `cargo bench --bench ctd -- --warm-up-time 1 --measurement-time 2`

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use lander::cli::tui::{TuiArgs, build_app};
use lander::ctd::{cnv, profile};
use lander::tui::app::{Action, Field, Step};
use lander::tui::view;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

/// A 24 Hz downcast to ~5000 dbar and part of the up-cast, `n` scans, deterministic, with
/// `voltages` more columns of unused channels before the flag.
fn generated_cast(n: usize, voltages: usize) -> Vec<u8> {
    let mut names: Vec<String> = [
        "scan: Scan Count",
        "timeS: Time, Elapsed [seconds]",
        "prDM: Pressure, Digiquartz [db]",
        "t090C: Temperature [ITS-90, deg C]",
        "t190C: Temperature, 2 [ITS-90, deg C]",
        "c0S/m: Conductivity [S/m]",
        "c1S/m: Conductivity, 2 [S/m]",
        "sbeox0V: Oxygen raw, SBE 43 [V]",
        "latitude: Latitude [deg]",
        "longitude: Longitude [deg]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    names.extend((0..voltages).map(|k| format!("v{k}: Voltage {k}")));
    names.push("flag: flag".into());
    let mut s = String::from(
        "* Sea-Bird SBE 9 Data File:\r\n* NMEA Latitude = 16 57.60 N\r\n* NMEA Longitude = 134 50.40 E\r\n",
    );
    let _ = write!(s, "# nquan = {}\r\n# nvalues = {n}\r\n", names.len());
    for (i, name) in names.iter().enumerate() {
        let _ = write!(s, "# name {i} = {name}\r\n");
    }
    s.push_str("# interval = seconds: 0.0416667\r\n# bad_flag = -9.990e-29\r\n*END*\r\n");
    let down = n * 9 / 10;
    let mut state = 0x2545_f491_u32;
    for i in 0..n {
        // xorshift noise, ±0.5 mK / ±0.05 mS/cm.
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let noise = f64::from(state % 1000) / 1000.0 - 0.5;
        let p = if i < down {
            5000.0 * i as f64 / down as f64
        } else {
            5000.0 * (1.0 - 0.5 * (i - down) as f64 / (n - down) as f64)
        };
        let t = 1.5 + 27.0 * (-p / 600.0).exp() + 0.001 * noise;
        let sp = 34.6 - 0.3 * (-p / 400.0).exp();
        let c = gsw::practical_salinity::c_from_sp(sp, t, p).unwrap_or(40.0) / 10.0 + 5e-4 * noise;
        let _ = write!(
            s,
            "{:11}{:11.3}{:11.3}{:11.4}{:11.4}{:11.6}{:11.6}{:11.4}{:11.5}{:11.5}",
            i + 1,
            i as f64 / 24.0,
            p,
            t,
            t + 0.0005,
            c,
            c,
            2.5,
            16.96,
            134.84,
        );
        for k in 0..voltages {
            let _ = write!(s, "{:11.4}", 0.1 * k as f64 + 0.01 * noise);
        }
        let _ = write!(s, "{:11.3e}\r\n", 0.0);
    }
    s.into_bytes()
}

fn bench(c: &mut Criterion) {
    let wide = generated_cast(71_325, 20);
    if let Some(path) = std::env::var_os("LANDER_WRITE_CAST") {
        std::fs::write(path, &wide).expect("write the generated cast");
    }
    c.bench_function("parse_71325_scans_31_columns", |b| {
        b.iter(|| cnv::parse(black_box(&wide)).expect("parses"));
    });
    c.bench_function("read_and_bin_71325_scans_31_columns", |b| {
        b.iter(|| {
            let cast = cnv::parse(black_box(&wide)).expect("parses");
            profile::process(&cast, &profile::Options::default()).expect("profile")
        });
    });
    let bytes = generated_cast(70_000, 0);
    let check = profile::process(
        &cnv::parse(&bytes).expect("generated cast parses"),
        &profile::Options::default(),
    )
    .expect("profile");
    assert!(check.max_pressure_dbar > 4999.0 && check.bins.len() > 2000);
    c.bench_function("parse_70000_scans", |b| {
        b.iter(|| cnv::parse(black_box(&bytes)).expect("parses"));
    });
    let parsed = cnv::parse(&bytes).expect("parses");
    c.bench_function("process_70000_scans", |b| {
        b.iter(|| profile::process(black_box(&parsed), &profile::Options::default()).expect("ok"));
    });
    c.bench_function("read_and_bin_70000_scans", |b| {
        b.iter(|| {
            let cast = cnv::parse(black_box(&bytes)).expect("parses");
            profile::process(&cast, &profile::Options::default()).expect("profile")
        });
    });

    let dir = tempfile::tempdir().expect("temp dir");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cast = dir.path().join("north-pacific-small.cnv");
    std::fs::copy(root.join("tests/data/ctd/north-pacific-small.cnv"), &cast).expect("copy");
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test terminal");
    let mut dir_sign = 1i8;
    for (label, base) in [
        (
            "keystroke_cast_mission_120x40",
            "missions/western-pacific-2021.toml",
        ),
        (
            "keystroke_cast_seawater_mission_120x40",
            "missions/western-pacific-2021-seawater.toml",
        ),
    ] {
        let text = std::fs::read_to_string(root.join(base)).expect("mission");
        let mut doc: toml_edit::DocumentMut = text.parse().expect("toml");
        let mut water = toml_edit::Table::new();
        water["model"] = toml_edit::value("cast");
        water["cast"] = toml_edit::value("north-pacific-small.cnv");
        doc["water"] = toml_edit::Item::Table(water);
        let mission = dir.path().join("cast.toml");
        std::fs::write(&mission, doc.to_string()).expect("write mission");
        let args = TuiArgs {
            mission: Some(mission),
            no_color: true,
            ..TuiArgs::default()
        };
        let mut app = build_app(&args).expect("cast mission");
        assert!(app.mission.water.cast_info.is_some());
        app.field = Field::Ballast;
        c.bench_function(label, |b| {
            b.iter(|| {
                dir_sign = -dir_sign;
                app.update(Action::Adjust(dir_sign, Step::Normal));
                terminal
                    .draw(|f| view::render(f, black_box(&app)))
                    .expect("draw");
            });
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
