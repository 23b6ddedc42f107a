//! The cruise page's timeline: hour ticks along the whole cruise, a step that keeps them
//! readable, and a legend naming every colour the bars use.

mod common;

use common::run;

/// The timeline's SVG of the cruise page `lander cruise LIST ARGS --out page.html` writes.
fn timeline(list: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("cruise.html");
    let mut args = vec!["cruise", list, "--monte-carlo", "0", "--out"];
    args.push(page.to_str().unwrap());
    args.extend_from_slice(extra);
    let (code, _, err) = run(&args);
    assert!(code == 0 || code == 1, "{err}");
    let html = std::fs::read_to_string(&page).unwrap();
    let a = html.find("<svg").expect("a timeline");
    let b = a + html[a..].find("</svg>").unwrap();
    html[a..b].to_string()
}

/// The numbers of the tick labels (`<text …>12 h</text>`), in order.
fn tick_hours(svg: &str) -> Vec<f64> {
    svg.split("text-anchor=\"middle\">")
        .skip(1)
        .filter_map(|t| t.split(" h</text>").next()?.parse().ok())
        .collect()
}

#[test]
fn the_timeline_has_hour_ticks_over_the_whole_cruise_and_a_legend() {
    for (list, extra) in [
        ("assets/cruise/western-pacific-2021-stations.csv", vec![]),
        ("assets/cruise/western-pacific-50-stations.csv", vec![]),
        (
            "assets/cruise/western-pacific-2021-stations.csv",
            vec!["--order", "shortest", "--from", "14.6,132.9"],
        ),
    ] {
        let svg = timeline(list, &extra);
        let hours = tick_hours(&svg);
        assert!(hours.len() >= 4 && hours.len() <= 13, "{hours:?}");
        assert_eq!(hours[0], 0.0);
        let step = hours[1] - hours[0];
        assert!(step >= 1.0);
        assert!(hours.windows(2).all(|w| (w[1] - w[0] - step).abs() < 1e-9));
        assert_eq!(
            svg.matches("class=\"tick\"").count(),
            hours.len(),
            "a line for each tick"
        );
        // The ticks reach the end of the cruise: the last within one step of its total.
        let total: f64 = {
            let (code, out, _) = run(&[
                &["cruise", list, "--monte-carlo", "0", "--format", "json"][..],
                &extra[..],
            ]
            .concat());
            assert!(code == 0 || code == 1);
            let v: serde_json::Value = serde_json::from_str(&out).unwrap();
            v["total_time_h"].as_f64().unwrap()
        };
        let last = *hours.last().unwrap();
        assert!(
            last <= total + 1e-6 && total - last < step,
            "{last} {total} {step}"
        );
        // A legend entry for every colour a bar is drawn in.
        let legend = svg.matches("class=\"legend\"").count();
        assert_eq!(legend, 5);
        for colour in svg
            .split("<rect ")
            .skip(1)
            .filter_map(|r| r.split("fill=\"").nth(1)?.split('"').next())
        {
            assert!(
                svg.split("class=\"legend\"")
                    .skip(1)
                    .any(|l| l.contains(colour)),
                "{colour} has no legend entry"
            );
        }
        for word in ["steaming", "descent", "bottom", "ascent", "recovery"] {
            assert!(svg.contains(word), "{word}");
        }
    }
}
