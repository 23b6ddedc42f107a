//! The relocation survey to steam: a circle round the site with a radius that follows the depth,
//! then two radial legs (in to the site and out again at right angles) whose spread of
//! horizontal distances separates the depth from the sound speed; as points and a GPX 1.1
//! route for a chart plotter. Pure: no I/O.
//!
//! Radius guidance (Russell, Eilon & Mosher 2019, *OBSrange*, SRL 90(4), §"Survey geometry"):
//! 0.25 NM at 500 m, 0.5 NM at 2000 m, 0.75–1 NM at 5000 m; linear between, proportional to the
//! depth beyond 5000 m (0.875 NM there, the middle of the range), 0.2 NM at the least.

use crate::geo::{self, LatLon, M_PER_NM};

/// Shallowest and deepest site a plan is made for, m.
pub const DEPTH_RANGE_M: (f64, f64) = (10.0, 11_000.0);
/// Degrees between the points of the circle.
pub const CIRCLE_STEP_DEG: f64 = 30.0;

/// The published radius guidance: (depth m, radius NM).
const RADIUS_NM_AT_DEPTH: [(f64, f64); 3] = [(500.0, 0.25), (2000.0, 0.5), (5000.0, 0.875)];

/// One point of the route.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Waypoint {
    /// Short name for the plotter (`C030`: circle at 030°; `SITE`; `R090`: end of the leg).
    pub name: String,
    /// What to do there.
    pub description: String,
    /// Latitude, degrees.
    pub latitude_deg: f64,
    /// Longitude, degrees.
    pub longitude_deg: f64,
    /// East of the site, m.
    pub east_m: f64,
    /// North of the site, m.
    pub north_m: f64,
}

/// A survey plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyPlan {
    /// Where the instrument is thought to be.
    pub site: LatLon,
    /// Its depth, m.
    pub depth_m: f64,
    /// Radius of the circle, m.
    pub radius_m: f64,
    /// The route, in steaming order.
    pub points: Vec<Waypoint>,
}

impl SurveyPlan {
    /// Length of the route, m.
    pub fn length_m(&self) -> f64 {
        self.points
            .windows(2)
            .map(|w| (w[1].east_m - w[0].east_m).hypot(w[1].north_m - w[0].north_m))
            .sum()
    }
}

/// The circle's radius for a site `depth_m` deep, m (see the module's documentation).
pub fn radius_m(depth_m: f64) -> f64 {
    let t = RADIUS_NM_AT_DEPTH;
    let nm = if depth_m <= t[0].0 {
        t[0].1 * depth_m / t[0].0
    } else if depth_m >= t[2].0 {
        t[2].1 * depth_m / t[2].0
    } else {
        let i = if depth_m < t[1].0 { 0 } else { 1 };
        let f = (depth_m - t[i].0) / (t[i + 1].0 - t[i].0);
        t[i].1 + f * (t[i + 1].1 - t[i].1)
    };
    nm.max(0.2) * M_PER_NM
}

/// The plan for a site at `site`, `depth_m` deep (`depth_m` within [`DEPTH_RANGE_M`], checked
/// by the caller): the circle clockwise from north, in to the site, out to the east.
pub fn plan(site: LatLon, depth_m: f64) -> SurveyPlan {
    let r = radius_m(depth_m);
    let mut points = Vec::new();
    let mut push = |name: String, description: String, east_m: f64, north_m: f64| {
        let p = site.offset_m(east_m, north_m);
        points.push(Waypoint {
            name,
            description,
            latitude_deg: p.latitude_deg,
            longitude_deg: p.longitude_deg,
            east_m,
            north_m,
        });
    };
    let steps = (360.0 / CIRCLE_STEP_DEG).round() as usize;
    for k in 0..=steps {
        let az = k as f64 * CIRCLE_STEP_DEG;
        let (e, n) = (r * az.to_radians().sin(), r * az.to_radians().cos());
        let what = if k == 0 {
            "start of the circle: range continuously, steam clockwise".to_string()
        } else if k == steps {
            "circle closed: turn in toward the site".to_string()
        } else {
            format!("circle at {az:03.0}°")
        };
        push(format!("C{az:03.0}"), what, e, n);
    }
    push(
        "SITE".into(),
        "over the site: end of the inbound radial leg, turn out to the east".into(),
        0.0,
        0.0,
    );
    push(
        "R090".into(),
        "end of the outbound radial leg: survey complete".into(),
        r,
        0.0,
    );
    SurveyPlan {
        site,
        depth_m,
        radius_m: r,
        points,
    }
}

/// The plan as a GPX 1.1 document with one route (`rte`, named `rtept`s), written with
/// quick-xml so names and descriptions are escaped.
pub fn gpx(plan: &SurveyPlan, name: &str) -> String {
    use quick_xml::Writer;
    use quick_xml::events::{BytesDecl, BytesText, Event};
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let text = |s: &str| BytesText::new(s).into_owned();
    let result: std::io::Result<()> = (|| {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("gpx")
            .with_attributes([
                ("version", "1.1"),
                ("creator", "lander locate --plan"),
                ("xmlns", "http://www.topografix.com/GPX/1/1"),
            ])
            .write_inner_content(|w| {
                w.create_element("rte").write_inner_content(|w| {
                    w.create_element("name").write_text_content(text(name))?;
                    w.create_element("desc").write_text_content(text(&format!(
                        "relocation survey: circle of {:.2} NM round {} ({:.0} m deep), then radial legs",
                        plan.radius_m / M_PER_NM,
                        geo::format_dm(plan.site),
                        plan.depth_m
                    )))?;
                    for p in &plan.points {
                        let (lat, lon) =
                            (format!("{:.6}", p.latitude_deg), format!("{:.6}", p.longitude_deg));
                        w.create_element("rtept")
                            .with_attributes([("lat", lat.as_str()), ("lon", lon.as_str())])
                            .write_inner_content(|w| {
                                w.create_element("name").write_text_content(text(&p.name))?;
                                w.create_element("desc")
                                    .write_text_content(text(&p.description))?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
                Ok(())
            })?;
        Ok(())
    })();
    // Writing into a Vec cannot fail; keep whatever was written if it ever did.
    let _ = result;
    let mut out = String::from_utf8(w.into_inner()).unwrap_or_default();
    out.push('\n');
    out
}
