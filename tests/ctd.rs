//! The Sea-Bird `.cnv` parser and the cast processing, on fixtures derived
//! from real casts (tests/data/ctd/README.md) and hand-made variants and error cases.

use lander::ctd::cnv::{self, CnvError};
use lander::ctd::profile::{self, Options};

fn fixture(name: &str) -> Vec<u8> {
    let path = format!("{}/tests/data/ctd/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(path).expect("fixture")
}

fn parse_err(bytes: &[u8]) -> CnvError {
    cnv::parse(bytes).expect_err("must be refused")
}

/// Replaces the first occurrence of `from` in `bytes`.
fn edit(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    let f = from.as_bytes();
    let i = bytes
        .windows(f.len())
        .position(|w| w == f)
        .unwrap_or_else(|| panic!("`{from}` not in fixture"));
    [&bytes[..i], to.as_bytes(), &bytes[i + f.len()..]].concat()
}

#[test]
fn gulf_of_mexico_crlf_conductivity_fixed_width_and_upcast() {
    let cast = cnv::parse(&fixture("gulf-of-mexico-small.cnv")).expect("parses");
    assert_eq!(cast.columns.len(), 30);
    assert_eq!(cast.chosen.pressure, "prDM");
    assert_eq!(cast.chosen.temperature, "t090C");
    assert_eq!(cast.chosen.salinity, "c0S/m");
    assert!(cast.chosen.salinity_from_conductivity);
    assert_eq!(cast.chosen.flag.as_deref(), Some("flag"));
    let lat = cast.header.latitude_deg.expect("NMEA latitude");
    assert!((lat - (28.0 + 50.98 / 60.0)).abs() < 1e-9);
    assert!((cast.header.longitude_deg.expect("lon") + 90.5).abs() < 1e-9);
    assert_eq!(
        cast.header.time_utc.as_deref(),
        Some("2012-07-11T14:25:43Z")
    );
    let interval = cast.interval.as_ref().expect("interval");
    assert_eq!(interval.unit, "seconds");
    assert!((interval.value - 0.0416667).abs() < 1e-12);
    assert_eq!(cast.bad_flag, Some(-9.99e-29));
    assert_eq!(Some(cast.scans.len()), cast.nvalues);
    // A fixed-width line whose values touch (`213.881-5507.15344`) still gives 30 columns:
    // its temperature is the -90 °C spike of the original.
    assert!(cast.scans.iter().any(|s| s.temperature_c < -90.0));

    let p = profile::process(&cast, &Options::default()).expect("profile");
    // The rows whose values touch are surface scans read in fixed width: about −1 dbar, the
    // sensors reading air (−90 °C). They count above the surface, none out of range.
    let text = fixture("gulf-of-mexico-small.cnv");
    let touching: Vec<u32> = text
        .split(|&b| b == b'\n')
        .enumerate()
        .skip(cast.end_line)
        .filter(|(_, l)| {
            l.windows(3)
                .any(|w| w[0].is_ascii_digit() && w[1] == b'-' && w[2].is_ascii_digit())
        })
        .map(|(i, _)| u32::try_from(i + 1).expect("line"))
        .collect();
    assert_eq!(touching.len(), 7, "{touching:?}");
    for line in &touching {
        let sc = cast.scans.iter().find(|s| s.line == *line).expect("scan");
        assert!(
            (-1.1..-0.6).contains(&sc.pressure_dbar) && sc.temperature_c < -30.0,
            "{sc:?}"
        );
    }
    assert_eq!(p.out_of_range, 0, "surface scans are above the surface");
    assert!(p.above_surface >= touching.len());
    assert!(p.upcast > 10, "the up-cast is dropped: {}", p.upcast);
    assert!(p.above_surface > 10, "deck scans: {}", p.above_surface);
    assert!(
        (p.max_pressure_dbar - 17.154).abs() < 0.5,
        "{}",
        p.max_pressure_dbar
    );
    assert_eq!(
        p.scans,
        p.scans_kept
            + p.flagged
            + p.missing
            + p.out_of_range
            + p.upcast
            + p.despiked
            + p.above_surface
    );
    // Surface water of the northern Gulf in July: warm (29–30 °C), fresh from the Mississippi.
    let top = p.bins[0];
    assert!(
        top.temperature_c > 28.0 && top.temperature_c < 31.0,
        "{top:?}"
    );
    assert!(
        top.practical_salinity > 25.0 && top.practical_salinity < 36.0,
        "{top:?}"
    );
    assert!(p.bins.windows(2).all(|w| w[1].depth_m > w[0].depth_m));
}

#[test]
fn north_pacific_latin1_its68_two_sensor_pairs() {
    let bytes = fixture("north-pacific-small.cnv");
    assert!(bytes.contains(&0xE9), "the fixture keeps its Latin-1 byte");
    let cast = cnv::parse(&bytes).expect("parses");
    assert_eq!(cast.columns[9].short, "sigma-é00");
    assert_eq!(cast.chosen.temperature, "t068C");
    assert_eq!(cast.chosen.salinity, "sal00");
    assert!(!cast.chosen.salinity_from_conductivity);
    assert_eq!(cast.header.ship.as_deref(), Some("KM"));
    assert_eq!(cast.header.station.as_deref(), Some("18"));
    // ITS-68 converted: the first scan's t068C is 19.7225.
    let s0 = cast.scans[0];
    assert!((s0.temperature_c - 19.7225 / 1.00024).abs() < 1e-9);
    assert!((s0.practical_salinity - 33.4538).abs() < 1e-9);
    let p = profile::process(&cast, &Options::default()).expect("profile");
    assert_eq!((p.flagged, p.despiked, p.upcast), (0, 0, 0));
    assert_eq!(p.scans_kept, cast.scans.len());
    // The cast's own potential temperature column (potemp090C, Sea-Bird's EOS-80) agrees with
    // TEOS-10's θ to a few mK; density grows with depth.
    let deep = *p.bins.last().expect("bins");
    assert!(deep.pressure_dbar > 190.0);
    assert!(deep.density_kg_m3 > p.bins[0].density_kg_m3 + 3.0);
    let levels = p.standard_levels();
    assert_eq!(levels[0].depth_m, 0.0);
    assert!(levels.iter().any(|l| l.depth_m == 100.0));
}

#[test]
fn psi_pressure_secondary_sensors_flags_bad_flag_and_a_ship_named_endeavour() {
    let cast = cnv::parse(&fixture("variant-psi-t190C-c1mScm.cnv")).expect("parses");
    assert_eq!(cast.header.ship.as_deref(), Some("R/V Endeavour"));
    assert_eq!(
        cast.end_line, 18,
        "only the exact `*END*` line ends the header"
    );
    assert_eq!(cast.chosen.pressure, "prDE");
    assert_eq!(cast.chosen.salinity, "c1mS/cm");
    assert_eq!(cast.header.position_source.as_deref(), Some("user header"));
    let np = cnv::parse(&fixture("north-pacific-small.cnv")).expect("parses");
    // psi → dbar reproduces the original's prDM; the missing temperature is NaN.
    assert_eq!(cast.scans.len(), np.scans.len());
    for (a, b) in cast.scans.iter().zip(&np.scans) {
        assert!(
            (a.pressure_dbar - b.pressure_dbar).abs() < 2e-3,
            "{a:?} {b:?}"
        );
    }
    assert!(cast.scans[10].temperature_c.is_nan());
    assert!(cast.scans[20].flagged);
    let p = profile::process(&cast, &Options::default()).expect("profile");
    assert_eq!(p.flagged, 1);
    assert_eq!(p.missing, 1);
    let nb = profile::process(&np, &Options::default()).expect("profile");
    // SP_from_C on the secondary pair (c1, t1) reproduces Sea-Bird's sal11 of the original.
    let np_text = String::from_utf8_lossy(&fixture("north-pacific-small.cnv")).into_owned();
    let sal11: Vec<f64> = np_text
        .split_once("*END*")
        .expect("end")
        .1
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .nth(16)
                .expect("sal11")
                .parse()
                .expect("number")
        })
        .collect();
    for (s, want) in cast.scans.iter().zip(&sal11) {
        if s.temperature_c.is_finite() {
            assert!(
                (s.practical_salinity - want).abs() < 0.005,
                "{s:?} vs {want}"
            );
        }
    }
    assert!(nb.bins.len() >= p.bins.len());
}

#[test]
fn depth_only_cast_with_position_columns_and_a_spike() {
    let cast = cnv::parse(&fixture("variant-depSM-tv290C-sal11.cnv")).expect("parses");
    assert_eq!(cast.chosen.pressure, "depSM");
    assert_eq!(cast.chosen.temperature, "tv290C");
    assert_eq!(cast.chosen.salinity, "sal11");
    assert_eq!(
        cast.header.position_source.as_deref(),
        Some("latitude/longitude columns")
    );
    assert!((cast.header.latitude_deg.expect("lat") - 39.2705).abs() < 1e-9);
    let p = profile::process(&cast, &Options::default()).expect("profile");
    assert_eq!(p.despiked, 1, "the +4 °C scan");
    // Depth → pressure → depth round trip at the cast's latitude.
    let last = cast.scans.last().expect("scans");
    let z = -gsw::conversions::z_from_p(last.pressure_dbar, 39.2705, 0.0, 0.0);
    assert!((z - p.max_depth_m).abs() < 1e-6, "{z} vs {}", p.max_depth_m);
}

#[test]
fn binning_spacing_changes_the_bin_count() {
    let cast = cnv::parse(&fixture("north-pacific-small.cnv")).expect("parses");
    let fine = profile::process(
        &cast,
        &Options {
            bin_m: 4.0,
            latitude_deg: None,
        },
    )
    .expect("ok");
    let coarse = profile::process(
        &cast,
        &Options {
            bin_m: 20.0,
            latitude_deg: None,
        },
    )
    .expect("ok");
    assert!(fine.bins.len() > 3 * coarse.bins.len());
    assert_eq!(fine.scans_kept, coarse.scans_kept);
    let e = profile::process(
        &cast,
        &Options {
            bin_m: 0.0,
            latitude_deg: None,
        },
    )
    .expect_err("zero spacing");
    assert!(e.message.contains("0.1–100 m"), "{e}");
}

#[test]
fn refuses_a_file_without_end_or_names_or_columns() {
    let np = fixture("north-pacific-small.cnv");
    let e = parse_err(&edit(&np, "*END*", "*ENDX"));
    assert!(e.message.contains("no line `*END*`"), "{e}");
    let no_names: Vec<u8> = String::from_utf8_lossy(&np)
        .lines()
        .filter(|l| !l.starts_with("# name") && !l.starts_with("# nquan"))
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes();
    assert!(parse_err(&no_names).message.contains("no `# name"));
    let e = parse_err(&edit(&np, "= prDM:", "= xxDM:"));
    assert!(e.message.contains("no pressure"), "{e}");
    let e = parse_err(&edit(
        &edit(&np, "= t068C:", "= x068C:"),
        "= t168C:",
        "= x168C:",
    ));
    assert!(e.message.contains("no temperature"), "{e}");
    let v = fixture("variant-depSM-tv290C-sal11.cnv");
    let e = parse_err(&edit(&v, "= sal11:", "= xal11:"));
    assert!(e.message.contains("nor conductivity"), "{e}");
    assert!(e.line > 0);
}

#[test]
fn refuses_truncated_short_and_textual_data_with_the_line() {
    let np = fixture("north-pacific-small.cnv");
    // Cut mid-line.
    let cut = &np[..np.len() - 40];
    let e = parse_err(cut);
    assert!(e.message.contains("truncated"), "{e}");
    assert_eq!(e.line, String::from_utf8_lossy(cut).lines().count());
    // Cut at a line end: fewer scans than `# nvalues` promises.
    let text = String::from_utf8_lossy(&np).into_owned();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.truncate(lines.len() - 3);
    let e = parse_err((lines.join("\n") + "\n").as_bytes());
    assert!(
        e.message.contains("truncated") && e.message.contains("nvalues"),
        "{e}"
    );
    // A line with fewer columns than nquan.
    let e = parse_err(&edit(&np, "    33.4538    23.6564", ""));
    assert!(e.message.contains("fewer than the 22 columns"), "{e}");
    assert!(e.line > 40, "{e}");
    // Text in a number column, named.
    let e = parse_err(&edit(&np, "19.7225", "abcdefg"));
    assert!(
        e.message.contains("(t068C)") && e.message.contains("abcdefg"),
        "{e}"
    );
}

#[test]
fn refuses_one_scan_and_pressures_that_never_increase() {
    let v = String::from_utf8(fixture("variant-depSM-tv290C-sal11.cnv")).expect("ascii");
    let (head, data) = v.split_once("*END*\n").expect("end");
    let rows: Vec<&str> = data.lines().collect();
    let one = format!("{head}*END*\n{}\n", rows[0]);
    let e = parse_err(one.as_bytes());
    assert!(e.message.contains("one scan"), "{e}");
    let reversed: Vec<&str> = rows.iter().rev().copied().collect();
    let up = format!("{head}*END*\n{}\n", reversed.join("\n"));
    let cast = cnv::parse(up.as_bytes()).expect("parses");
    let e = profile::process(&cast, &Options::default()).expect_err("an up-cast only");
    assert!(e.message.contains("never increase"), "{e}");
    assert!(e.line > 0);
}

#[test]
fn a_pressure_label_that_contradicts_the_name_is_taken_with_a_warning() {
    // Sea-Bird's `prDE` is psi, but a label `[db]` (python-ctd's press-pass-prDE.cnv: read as
    // psi, its 14.975 dbar would be 10.3) says the numbers are dbar: take the label, warn.
    let psi = fixture("variant-psi-t190C-c1mScm.cnv");
    let as_psi = cnv::parse(&psi).expect("parses");
    assert!(as_psi.warnings.is_empty(), "{:?}", as_psi.warnings);
    let db = edit(
        &psi,
        "= prDE: Pressure, Digiquartz [psi]",
        "= prDE: Pressure, Strain Gauge [db]",
    );
    let as_db = cnv::parse(&db).expect("parses");
    assert_eq!(as_db.warnings.len(), 1, "{:?}", as_db.warnings);
    let w = &as_db.warnings[0];
    assert!(
        w.contains("prDE") && w.contains("psi") && w.contains("[db]"),
        "{w}"
    );
    for (a, b) in as_db.scans.iter().zip(&as_psi.scans) {
        let raw = b.pressure_dbar / 0.689_475_7;
        assert!(
            (a.pressure_dbar - raw).abs() <= 1e-9 * raw.abs().max(1.0),
            "{a:?}"
        );
    }
    // The python-ctd value itself.
    let row = "     14.975    21.5897     6.0707  0.000e+00";
    let text = String::from_utf8(db.clone()).expect("ascii");
    let (head, _) = text.split_once("*END*").expect("end");
    let small = format!("{head}*END*\n{row}\n{}\n", row.replace("14.975", "15.975"))
        .replace("# nvalues", "# nvalues_was");
    let cast = cnv::parse(small.as_bytes()).expect("two scans");
    assert!(
        (cast.scans[0].pressure_dbar - 14.975).abs() < 1e-12,
        "{:?}",
        cast.scans[0]
    );
}

#[test]
fn only_the_used_columns_are_read() {
    // The North Pacific cast is fixed-width; its column 5 (sbeox0Mm/Kg) is not used, so text
    // there is not read, while the same text in the temperature column is refused.
    let np = fixture("north-pacific-small.cnv");
    let text = String::from_utf8_lossy(&np).into_owned();
    let first = text
        .split_once("*END*")
        .expect("end")
        .1
        .lines()
        .find(|l| !l.trim().is_empty())
        .expect("a data line")
        .to_string();
    let oxygen = &first[44..55];
    assert!(oxygen.trim().parse::<f64>().is_ok(), "`{oxygen}`");
    let unused = edit(
        &np,
        &first,
        &format!("{}{:>11}{}", &first[..44], "n/a", &first[55..]),
    );
    let a = cnv::parse(&unused).expect("an unused column is not read");
    let b = cnv::parse(&np).expect("parses");
    assert_eq!(a.scans, b.scans);
    let used = edit(
        &np,
        &first,
        &format!("{}{:>11}{}", &first[..22], "n/a", &first[33..]),
    );
    let e = parse_err(&used);
    assert!(e.message.contains("(t068C)"), "{e}");
}
