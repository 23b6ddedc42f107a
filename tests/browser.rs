//! The pre-dive sheet is printed by the crew: print it in a real browser (headless Chromium) to
//! PDF and check the pages are A4, one page for a mission without a deck budget and two for one
//! with a budget and an inventory (the deck checks and the loading list), the descent plot is
//! drawn with its legend and every figure of the page is in the print.
//!
//! Needs `chromium` and poppler's `pdfinfo`, `pdftotext` and `pdftoppm` (`.ci/run` installs
//! them). Without them the test fails when `CI` is set and is skipped, saying why, otherwise.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a print may take before the browser is killed and the test fails, s.
const PRINT_BOUND_S: u64 = 180;

/// The first of `names` found on PATH.
fn on_path(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names.iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|dir| dir.join(name))
            .find(|p| p.is_file())
    })
}

/// The tools, or `None` after saying why they are missing (a failure under CI).
fn tools() -> Option<PathBuf> {
    let browser = std::env::var_os("LANDER_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| on_path(&["chromium", "chromium-browser", "google-chrome"]));
    let missing: Vec<&str> = [
        ("chromium", browser.is_some()),
        ("pdfinfo", on_path(&["pdfinfo"]).is_some()),
        ("pdftotext", on_path(&["pdftotext"]).is_some()),
        ("pdftoppm", on_path(&["pdftoppm"]).is_some()),
    ]
    .into_iter()
    .filter(|(_, found)| !found)
    .map(|(name, _)| name)
    .collect();
    if missing.is_empty() {
        return browser;
    }
    let reason = format!(
        "not found on PATH: {} (apt-get install chromium poppler-utils)",
        missing.join(", ")
    );
    if std::env::var_os("CI").is_some() {
        panic!("the browser test must run in CI: {reason}");
    }
    eprintln!("skipped: {reason}");
    None
}

/// Runs `cmd` to completion within [`PRINT_BOUND_S`]; returns its standard output.
fn run_bounded(mut cmd: Command, what: &str) -> Vec<u8> {
    let out_file = tempfile::NamedTempFile::new().expect("temp file");
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(out_file.reopen().expect("reopen"))
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{what} does not start: {e}"));
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            assert!(status.success(), "{what} failed: {status}");
            return std::fs::read(out_file.path()).expect("read output");
        }
        if start.elapsed() > Duration::from_secs(PRINT_BOUND_S) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what} did not finish within {PRINT_BOUND_S} s");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Prints `html` to `pdf` with headless Chromium (no network, a fresh profile).
fn print_to_pdf(browser: &Path, html: &Path, pdf: &Path) {
    let profile = tempfile::tempdir().expect("profile dir");
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--no-pdf-header-footer",
    ])
    .arg(format!("--user-data-dir={}", profile.path().display()))
    .arg(format!("--print-to-pdf={}", pdf.display()))
    .arg(format!("file://{}", html.display()));
    run_bounded(cmd, "chromium --print-to-pdf");
    assert!(pdf.is_file(), "chromium wrote no PDF");
}

fn tool(name: &str, args: &[&str]) -> String {
    let mut cmd = Command::new(name);
    cmd.args(args);
    String::from_utf8_lossy(&run_bounded(cmd, name)).into_owned()
}

/// Page sizes in points, from `pdfinfo -f 1 -l N`.
fn page_sizes(pdf: &str) -> Vec<(f64, f64)> {
    let info = tool("pdfinfo", &[pdf]);
    let pages: usize = info
        .lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .and_then(|n| n.trim().parse().ok())
        .expect("pdfinfo gives the page count");
    let per_page = tool("pdfinfo", &["-f", "1", "-l", &pages.to_string(), pdf]);
    per_page
        .lines()
        .filter(|l| l.starts_with("Page") && l.contains(" size:"))
        .map(|l| {
            let dims: Vec<f64> = l
                .split(':')
                .nth(1)
                .unwrap_or_default()
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            (dims[0], dims[1])
        })
        .collect()
}

/// The text of one page (1-based), whitespace removed, so wrapped cells still match.
fn page_text(pdf: &str, page: usize) -> String {
    let p = page.to_string();
    squash(&tool("pdftotext", &["-f", &p, "-l", &p, pdf, "-"]))
}

fn squash(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The text of every element `<tag ...>text</tag>` in `html` whose opening tag starts with
/// `open` (e.g. `<td class="num"`), tags inside removed.
fn texts(html: &str, open: &str, close: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find(open) {
        let after = &rest[i + open.len()..];
        let Some(gt) = after.find('>') else { break };
        let body = &after[gt + 1..];
        let Some(end) = body.find(close) else { break };
        let mut text = String::new();
        let mut in_tag = false;
        for c in body[..end].chars() {
            match c {
                '<' => in_tag = true,
                '>' => in_tag = false,
                c if !in_tag => text.push(c),
                _ => {}
            }
        }
        let text = unescape(text.trim());
        if !text.is_empty() {
            out.push(text);
        }
        rest = &body[end..];
    }
    out
}

/// Pixels of a page, rendered at 40 dpi, that are clearly blue (the descent line and its band).
fn blue_pixels(pdf: &str, page: usize, dir: &Path) -> usize {
    let p = page.to_string();
    let stem = dir.join("page");
    let stem_text = stem.to_str().expect("utf-8 path");
    tool(
        "pdftoppm",
        &[
            "-f",
            &p,
            "-l",
            &p,
            "-r",
            "40",
            "-singlefile",
            pdf,
            stem_text,
        ],
    );
    let ppm = std::fs::read(dir.join("page.ppm")).expect("pdftoppm wrote page.ppm");
    // Binary PPM: "P6", width, height, maxval (whitespace separated), then RGB bytes.
    let mut fields = 0;
    let mut i = 0;
    while fields < 4 {
        while ppm[i].is_ascii_whitespace() {
            i += 1;
        }
        while !ppm[i].is_ascii_whitespace() {
            i += 1;
        }
        fields += 1;
    }
    ppm[i + 1..]
        .chunks_exact(3)
        .filter(|px| {
            let (r, g, b) = (i32::from(px[0]), i32::from(px[1]), i32::from(px[2]));
            b - r > 40 && b > g
        })
        .count()
}

/// Writes the sheet of `mission` with `lander report`, prints it and checks the print: A4,
/// `want_pages` pages.
fn check_sheet(browser: &Path, mission: &str, want_pages: usize) {
    let dir = tempfile::tempdir().expect("temp dir");
    let html = dir.path().join("sheet.html");
    let pdf = dir.path().join("sheet.pdf");
    let out = common::lander()
        .args(["report", mission, "--out"])
        .arg(&html)
        .output()
        .expect("lander runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    print_to_pdf(browser, &html, &pdf);
    let pdf_text = pdf.to_str().expect("utf-8 temp path");

    // A4 pages (595.28 × 841.89 pt; Chromium rounds to whole pixels), as many as promised.
    let sizes = page_sizes(pdf_text);
    assert_eq!(
        sizes.len(),
        want_pages,
        "{mission}: {} pages, want {want_pages}",
        sizes.len()
    );
    for (n, (w, h)) in sizes.iter().enumerate() {
        assert!(
            (w - 595.28).abs() < 2.0 && (h - 841.89).abs() < 2.0,
            "{mission}: page {} is {w} × {h} pt, not A4",
            n + 1
        );
    }
    let pages: Vec<String> = (1..=sizes.len()).map(|p| page_text(pdf_text, p)).collect();
    let all = pages.concat();

    // Every figure of the page is printed: each number cell, heading, check and plot label.
    let page = std::fs::read_to_string(&html).expect("sheet written");
    let mut figures = texts(&page, "<td class=\"num\"", "</td>");
    figures.extend(texts(&page, "<h2", "</h2>"));
    figures.extend(texts(&page, "<text", "</text>"));
    assert!(
        figures.len() > 30,
        "{mission}: only {} figures",
        figures.len()
    );
    for f in &figures {
        assert!(
            all.contains(&squash(f)),
            "{mission}: `{f}` is on the page but not in the print"
        );
    }

    // The plot is drawn, whole, on one page with its axes and caption.
    let plot_page = pages
        .iter()
        .position(|p| p.contains(&squash("time since drop (min)")))
        .expect("the plot's time axis is printed");
    for label in ["depth (m)", "mission's model", "seabed"] {
        assert!(
            pages[plot_page].contains(&squash(label)),
            "{mission}: `{label}` is not on the plot's page"
        );
    }
    let blue = blue_pixels(pdf_text, plot_page + 1, dir.path());
    assert!(
        blue > 300,
        "{mission}: the descent curve is not drawn ({blue} blue pixels at 40 dpi)"
    );

    // The deck checklist is not split across pages.
    let list_page = pages
        .iter()
        .position(|p| p.contains("Deckchecklist"))
        .expect("checklist printed");
    assert!(
        pages[list_page].contains("Sign-off"),
        "{mission}: the checklist is split"
    );
}

#[test]
fn the_pre_dive_sheet_prints_on_a4_with_its_plot_and_every_figure() {
    let Some(browser) = tools() else { return };
    check_sheet(&browser, "missions/western-pacific-2021.toml", 1);
    check_sheet(&browser, "missions/western-pacific-2021-seawater.toml", 1);
    check_sheet(&browser, "missions/western-pacific-2021-deck.toml", 2);
}

#[test]
fn the_default_sheet_prints_the_log_and_the_calibrated_column_on_its_one_page() {
    let Some(browser) = tools() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let html = dir.path().join("sheet.html");
    let pdf = dir.path().join("sheet.pdf");
    let out = common::lander()
        .args(["report", "--out"])
        .arg(&html)
        .output()
        .expect("lander runs");
    assert!(out.status.success());
    print_to_pdf(&browser, &html, &pdf);
    let pdf_text = pdf.to_str().expect("utf-8 temp path");
    assert_eq!(page_sizes(pdf_text).len(), 1);
    let page = page_text(pdf_text, 1);
    for words in [
        "calibrated to sea-trial-2021.csv, drag scale 0.4507",
        "dive log sea-trial-2021.csv (5 spheres, 392.0 kg dive)",
        "Monte Carlo p5 / p50 / p95",
        "samples, seed 1)",
        "Deck checklist",
        "Sign-off",
    ] {
        assert!(page.contains(&squash(words)), "`{words}` is not printed");
    }
}

#[test]
fn the_figure_extractor_reads_cells_and_strips_tags() {
    let html = r#"<td class="num">7.6 kg</td><td class="num"> </td><td class="num">&gt; <b>0.0</b> kg</td>"#;
    assert_eq!(
        texts(html, "<td class=\"num\"", "</td>"),
        vec!["7.6 kg", "> 0.0 kg"]
    );
    assert_eq!(squash(" a b\nc "), "abc");
}
