//! Mission files, the bottom layer: the schema and its plain types (the lander, the water, the
//! deck's budget, inventory and ship, a cast's summary), validation with precise errors, the
//! embedded default. Pure and feature-free: the code that computes with these types lives in
//! the layers above, and reading a mission's files (the loader) in `load`, the assembly layer.

pub mod budget;
pub mod dive;
pub mod error;
pub mod inventory;
pub mod limits;
pub mod live;
pub mod load;
pub mod save;
pub mod schema;
pub mod ship;
pub mod tables;
pub mod validate;

pub use error::{FieldError, Location, MissionError};
pub use load::{Source, embedded, parse};
pub use schema::{Design, Mission};

impl Mission {
    /// A 64-bit FNV-1a fingerprint of every model parameter that changes a prediction or the
    /// optimisation (everything but the name, the site's name, the design and the optimiser's
    /// settings), as 16 hex digits. Files derived from a mission carry it as provenance. The
    /// optional `[water]`, `[buoyancy]`, `[ascent]` and `[current]` tables count only when
    /// present, so a paper mission keeps its fingerprint; `[uncertainty]` never counts.
    pub fn model_fingerprint(&self) -> String {
        // The failure-probability threshold judges a Monte Carlo; it changes no prediction and
        // no Pareto set, so it stays out of the fingerprint.
        let limits = schema::Limits {
            max_failure_probability: None,
            ..self.limits.clone()
        };
        let mut model = serde_json::json!({
            "lander": self.lander,
            "drag": self.drag,
            "subsidence": self.subsidence,
            "environment": self.environment,
            "depth_m": self.site.depth_m,
            "limits": limits,
            "search": {
                "spheres": [self.search.spheres_min, self.search.spheres_max],
                "ballast_kg": [self.search.ballast_min_kg, self.search.ballast_max_kg],
                "plate_area_m2": [self.search.plate_area_min_m2, self.search.plate_area_max_m2],
            },
        });
        // The dive tables join the fingerprint only when present, so a paper mission's
        // fingerprint (and every file derived from it) stays what it was.
        if let Some(map) = model.as_object_mut() {
            if !schema::is_default(&self.water) {
                map.insert("water".into(), serde_json::json!(self.water));
            }
            if !schema::is_default(&self.buoyancy) {
                map.insert("buoyancy".into(), serde_json::json!(self.buoyancy));
            }
            if !schema::is_default(&self.ascent) {
                map.insert("ascent".into(), serde_json::json!(self.ascent));
            }
            if !schema::is_default(&self.current) {
                map.insert("current".into(), serde_json::json!(self.current));
            }
        }
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for byte in model.to_string().bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{hash:016x}")
    }
}
