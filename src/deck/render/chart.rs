//! The cruise for a chart plotter or a globe: a GPX 1.1 document (written with the `gpx`
//! crate) and a KML 2.2 document (written with quick-xml). Pure: the plan in, the document out.
//!
//! Both carry, in the planned order, the stations, the drop points (where the lander is let
//! go so it lands on its station, [`StationPlan::drop_latitude_deg`]) and the predicted
//! surfacing points; a station that cannot be planned has no drop or surfacing point and is not
//! on the route (the ship does not steam there). Positions are rounded to a millionth of a
//! degree (0.11 m of latitude), as in the JSON. Times, when the cruise has a start time, are
//! the ship's clock ([`StationPlan::drop_at_h`], [`StationPlan::surfaced_at_h`]) from that
//! start, to the second.

use super::super::cruise::{Cruise, Order, StationPlan, parse_utc};

/// Decimal places of a position, degrees (a millionth of a degree, as in the JSON).
const POSITION_DECIMALS: i32 = 6;

/// `x` rounded to [`POSITION_DECIMALS`].
fn round_deg(x: f64) -> f64 {
    let scale = 10f64.powi(POSITION_DECIMALS);
    (x * scale).round() / scale
}

/// One point of the chart: where, its name and what it is.
#[derive(Debug, Clone, PartialEq)]
struct Mark {
    latitude_deg: f64,
    longitude_deg: f64,
    name: String,
    description: String,
    /// Seconds since 1970-01-01 00:00 UTC, when the cruise has a start time.
    unix_s: Option<i64>,
}

/// A time on the ship's clock (`h` hours from the start) as seconds since 1970, when the
/// cruise has a start time.
fn at(start_unix_s: Option<i64>, h: Option<f64>) -> Option<i64> {
    Some(start_unix_s? + (h? * 3600.0).round() as i64)
}

/// What the chart shows of a cruise.
#[derive(Debug, Clone, PartialEq)]
struct Chart {
    title: String,
    description: String,
    start: Option<Mark>,
    stations: Vec<Mark>,
    drops: Vec<Mark>,
    surfacings: Vec<Mark>,
    /// The ship's track: the start, then each planned station's drop point and surfacing
    /// point, `lon,lat,0` as KML writes them.
    track: Vec<String>,
}

/// A station's depth and plan in words, for its description.
fn station_words(s: &StationPlan) -> String {
    match s.design {
        Some(d) => format!(
            "{:.0} m deep; {} spheres, {} kg ballast, {} m2 plate",
            s.depth_m,
            d.spheres,
            crate::mission::validate::fmt_value(d.ballast_kg),
            crate::mission::validate::fmt_value(d.plate_area_m2)
        ),
        None => format!(
            "{:.0} m deep; not planned: {}",
            s.depth_m,
            s.warnings.first().map_or("no design", String::as_str)
        ),
    }
}

/// The chart of a cruise: every station in the planned order, and the drop and surfacing
/// points of those planned.
fn chart(c: &Cruise) -> Chart {
    let start_unix_s = c.start_utc.as_deref().and_then(parse_utc);
    let order = match c.order {
        Order::File => "file order",
        Order::Shortest => "shortest order",
    };
    let mut out = Chart {
        title: format!("lander cruise: {}", c.mission),
        description: format!(
            "{} stations in {order}, {:.1} nm steaming at {} kn; lander {}",
            c.stations.len(),
            c.steaming_nm,
            crate::mission::validate::fmt_value(c.speed_kn),
            env!("CARGO_PKG_VERSION")
        ),
        start: None,
        stations: Vec::with_capacity(c.stations.len()),
        drops: Vec::new(),
        surfacings: Vec::new(),
        track: Vec::new(),
    };
    if let (Some(lat), Some(lon)) = (c.from_latitude_deg, c.from_longitude_deg) {
        out.start = Some(Mark {
            latitude_deg: round_deg(lat),
            longitude_deg: round_deg(lon),
            name: "Start".into(),
            description: "the ship's position at the start".into(),
            unix_s: start_unix_s,
        });
        out.track.extend(out.start.iter().map(kml_coordinates));
    }
    for (i, s) in c.stations.iter().enumerate() {
        out.stations.push(Mark {
            latitude_deg: round_deg(s.latitude_deg),
            longitude_deg: round_deg(s.longitude_deg),
            name: s.name.clone(),
            description: format!("station {} of the cruise, {}", i + 1, station_words(s)),
            unix_s: None,
        });
        if s.design.is_none() {
            continue;
        }
        if let (Some(lat), Some(lon)) = (s.drop_latitude_deg, s.drop_longitude_deg) {
            out.drops.push(Mark {
                latitude_deg: round_deg(lat),
                longitude_deg: round_deg(lon),
                name: s.name.clone(),
                description: format!(
                    "drop for {} at {:.2} h{}",
                    s.name,
                    s.drop_at_h,
                    s.drop_utc
                        .as_ref()
                        .map_or(String::new(), |t| format!(" ({t})"))
                ),
                unix_s: at(start_unix_s, Some(s.drop_at_h)),
            });
            out.track.extend(out.drops.last().map(kml_coordinates));
        }
        if let (Some(lat), Some(lon)) = (s.surface_latitude_deg, s.surface_longitude_deg) {
            out.surfacings.push(Mark {
                latitude_deg: round_deg(lat),
                longitude_deg: round_deg(lon),
                name: format!("{} surfacing", s.name),
                description: format!(
                    "predicted surfacing of the lander of {} at {} h",
                    s.name,
                    super::h(s.surfaced_at_h)
                ),
                unix_s: at(start_unix_s, s.surfaced_at_h),
            });
            out.track.extend(out.surfacings.last().map(kml_coordinates));
        }
    }
    out
}

/// Why a chart document could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ChartError(String);

/// A GPX waypoint of a mark.
fn waypoint(m: &Mark, symbol: &str) -> gpx::Waypoint {
    let mut w = gpx::Waypoint::new(geo_point(m));
    w.name = Some(m.name.clone());
    w.description = Some(m.description.clone());
    w.symbol = Some(symbol.into());
    w.time = m
        .unix_s
        .and_then(|t| time::OffsetDateTime::from_unix_timestamp(t).ok())
        .map(gpx::Time::from);
    w
}

/// The mark's position as the `gpx` crate takes it (x east, y north).
fn geo_point(m: &Mark) -> geo_types::Point<f64> {
    geo_types::Point::new(m.longitude_deg, m.latitude_deg)
}

/// The cruise as GPX 1.1: a waypoint (`wpt`) for the start (with `--from`), each station and
/// each predicted surfacing point, and one route (`rte`) whose points (`rtept`) are the drop
/// points in the planned order, named by station, with the drop times when the cruise has a
/// start time.
pub fn gpx(c: &Cruise) -> Result<String, ChartError> {
    let ch = chart(c);
    let mut doc = gpx::Gpx {
        version: gpx::GpxVersion::Gpx11,
        creator: Some(format!("lander {}", env!("CARGO_PKG_VERSION"))),
        metadata: Some(gpx::Metadata {
            name: Some(ch.title.clone()),
            description: Some(ch.description.clone()),
            ..gpx::Metadata::default()
        }),
        ..gpx::Gpx::default()
    };
    doc.waypoints
        .extend(ch.start.iter().map(|m| waypoint(m, "Flag")));
    doc.waypoints
        .extend(ch.stations.iter().map(|m| waypoint(m, "Waypoint")));
    doc.waypoints
        .extend(ch.surfacings.iter().map(|m| waypoint(m, "Buoy")));
    doc.routes.push(gpx::Route {
        name: Some(ch.title),
        description: Some(format!(
            "drop points in the planned order; {}",
            ch.description
        )),
        points: ch.drops.iter().map(|m| waypoint(m, "Diamond")).collect(),
        ..gpx::Route::default()
    });
    let mut out = Vec::new();
    gpx::write(&doc, &mut out).map_err(|e| ChartError(format!("GPX: {e}")))?;
    let mut text = String::from_utf8(out).map_err(|e| ChartError(format!("GPX: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// KML's `lon,lat,0` of a mark.
fn kml_coordinates(m: &Mark) -> String {
    format!("{},{},0", m.longitude_deg, m.latitude_deg)
}

/// `YYYY-MM-DDTHH:MM:SSZ` of seconds since 1970.
fn iso_time(unix_s: i64) -> String {
    let minute = super::super::cruise::utc_text(unix_s);
    format!(
        "{}:{:02}Z",
        minute.trim_end_matches('Z'),
        unix_s.rem_euclid(60)
    )
}

/// Writes one KML `Placemark` of a point.
fn kml_point<W: std::io::Write>(
    w: &mut quick_xml::Writer<W>,
    m: &Mark,
    style: &str,
) -> std::io::Result<()> {
    use quick_xml::events::BytesText;
    w.create_element("Placemark").write_inner_content(|w| {
        w.create_element("name")
            .write_text_content(BytesText::new(&m.name))?;
        w.create_element("description")
            .write_text_content(BytesText::new(&m.description))?;
        if let Some(t) = m.unix_s {
            w.create_element("TimeStamp").write_inner_content(|w| {
                w.create_element("when")
                    .write_text_content(BytesText::new(&iso_time(t)))?;
                Ok(())
            })?;
        }
        w.create_element("styleUrl")
            .write_text_content(BytesText::new(&format!("#{style}")))?;
        w.create_element("Point").write_inner_content(|w| {
            w.create_element("coordinates")
                .write_text_content(BytesText::new(&kml_coordinates(m)))?;
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

/// Writes a KML `Folder` of point placemarks.
fn kml_folder<W: std::io::Write>(
    w: &mut quick_xml::Writer<W>,
    name: &str,
    marks: &[Mark],
    style: &str,
) -> std::io::Result<()> {
    use quick_xml::events::BytesText;
    w.create_element("Folder").write_inner_content(|w| {
        w.create_element("name")
            .write_text_content(BytesText::new(name))?;
        for m in marks {
            kml_point(w, m, style)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes the KML styles: one icon colour per kind of point, and the route's line.
fn kml_styles<W: std::io::Write>(w: &mut quick_xml::Writer<W>) -> std::io::Result<()> {
    use quick_xml::events::BytesText;
    // KML colours are aabbggrr.
    for (id, colour) in [
        ("station", "ff00ffff"),
        ("drop", "ff0000ff"),
        ("surfacing", "ff00ff00"),
        ("start", "ffffffff"),
    ] {
        w.create_element("Style")
            .with_attribute(("id", id))
            .write_inner_content(|w| {
                w.create_element("IconStyle").write_inner_content(|w| {
                    w.create_element("color")
                        .write_text_content(BytesText::new(colour))?;
                    Ok(())
                })?;
                Ok(())
            })?;
    }
    w.create_element("Style")
        .with_attribute(("id", "route"))
        .write_inner_content(|w| {
            w.create_element("LineStyle").write_inner_content(|w| {
                w.create_element("color")
                    .write_text_content(BytesText::new("ffff7f00"))?;
                w.create_element("width")
                    .write_text_content(BytesText::new("2"))?;
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
}

/// The cruise as KML 2.2: folders of placemarks for the stations, the drop points and the
/// predicted surfacing points, and the ship's route as a `LineString` (from the start when
/// given, each drop point then its surfacing point, in the planned order).
pub fn kml(c: &Cruise) -> Result<String, ChartError> {
    use quick_xml::events::{BytesDecl, BytesText, Event};
    let ch = chart(c);
    let mut w = quick_xml::Writer::new_with_indent(Vec::new(), b' ', 2);
    let result: std::io::Result<()> = (|| {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("kml")
            .with_attribute(("xmlns", "http://www.opengis.net/kml/2.2"))
            .write_inner_content(|w| {
                w.create_element("Document").write_inner_content(|w| {
                    w.create_element("name")
                        .write_text_content(BytesText::new(&ch.title))?;
                    w.create_element("description")
                        .write_text_content(BytesText::new(&ch.description))?;
                    kml_styles(w)?;
                    if let Some(s) = &ch.start {
                        kml_point(w, s, "start")?;
                    }
                    kml_folder(w, "Stations", &ch.stations, "station")?;
                    kml_folder(w, "Drop points", &ch.drops, "drop")?;
                    kml_folder(w, "Surfacing points", &ch.surfacings, "surfacing")?;
                    w.create_element("Placemark").write_inner_content(|w| {
                        w.create_element("name")
                            .write_text_content(BytesText::new("Route"))?;
                        w.create_element("styleUrl")
                            .write_text_content(BytesText::new("#route"))?;
                        w.create_element("LineString").write_inner_content(|w| {
                            w.create_element("tessellate")
                                .write_text_content(BytesText::new("1"))?;
                            w.create_element("coordinates")
                                .write_text_content(BytesText::new(&ch.track.join(" ")))?;
                            Ok(())
                        })?;
                        Ok(())
                    })?;
                    Ok(())
                })?;
                Ok(())
            })?;
        Ok(())
    })();
    result.map_err(|e| ChartError(format!("KML: {e}")))?;
    let mut text =
        String::from_utf8(w.into_inner()).map_err(|e| ChartError(format!("KML: {e}")))?;
    text.push('\n');
    Ok(text)
}
