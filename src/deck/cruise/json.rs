//! The cruise as JSON, every number rounded to the precision of its quantity: the unit in a
//! key's name (`_deg`, `_m`, `_h`, …) says what it measures, and a figure is given no finer
//! than that quantity is known or useful, so binary float noise (`1353.6999999999998`) never
//! reaches a reader. Pure.

use serde_json::Value;

use super::Cruise;

/// Decimal places kept for a number under `key`: by the unit its name ends with, or for the
/// unitless figures by what they are. `None`: a count or an identifier, left as it is.
///
/// - `_deg`: 6 (a millionth of a degree, 0.11 m of latitude);
/// - `_nm`: 3 (2 m); `_kn`: 2;
/// - `_h`: 4 (0.36 s); `_s`: 1;
/// - `_m_s`: 4 (0.1 mm/s); `_mm`: 2; `_m2`: 3; `_m`: 1 (10 cm); `_kg`: 2 (10 g);
/// - the deck checks' `value`, `limit` and `margin` (m or kg): 1;
/// - failure probabilities: 6 (one sample in the largest Monte Carlo, 10⁶ samples);
/// - `drag_scale`: 6.
fn decimals(key: &str) -> Option<i32> {
    const BY_SUFFIX: [(&str, i32); 10] = [
        ("_deg", 6),
        ("_nm", 3),
        ("_kn", 2),
        ("_m_s", 4),
        ("_h", 4),
        ("_s", 1),
        ("_mm", 2),
        ("_m2", 3),
        ("_m", 1),
        ("_kg", 2),
    ];
    if let Some(&(_, d)) = BY_SUFFIX.iter().find(|(s, _)| key.ends_with(s)) {
        return Some(d);
    }
    match key {
        "value" | "limit" | "margin" => Some(1),
        "sinks" | "descent_time" | "subsidence" | "rises" => Some(6),
        "drag_scale" => Some(6),
        _ => None,
    }
}

/// `x` rounded to `d` decimal places (the nearest double to the decimal, so it prints short).
fn round_to(x: f64, d: i32) -> f64 {
    let scale = 10f64.powi(d);
    let r = (x * scale).round() / scale;
    if r.is_finite() { r } else { x }
}

/// Rounds every float in `v` by the key it is found under (`key`); percentiles (`p5`, `p50`,
/// `p95`) and array items take the key of the figure they belong to.
fn round_value(v: &mut Value, key: &str) {
    match v {
        Value::Object(map) => {
            for (k, item) in map.iter_mut() {
                let inherits = matches!(k.as_str(), "p5" | "p50" | "p95");
                round_value(item, if inherits { key } else { k });
            }
        }
        Value::Array(items) => {
            for item in items {
                round_value(item, key);
            }
        }
        Value::Number(n) if n.is_f64() => {
            if let (Some(x), Some(d)) = (n.as_f64(), decimals(key))
                && let Some(r) = serde_json::Number::from_f64(round_to(x, d))
            {
                *n = r;
            }
        }
        _ => {}
    }
}

/// The cruise as pretty-printed JSON (one object, a newline at the end), numbers rounded to
/// the precision of their quantity.
pub fn to_json(c: &Cruise) -> Result<String, serde_json::Error> {
    let mut v = serde_json::to_value(c)?;
    round_value(&mut v, "");
    Ok(serde_json::to_string_pretty(&v)? + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_by_the_unit_of_their_key() {
        let mut v = serde_json::json!({
            "margin": 1353.6999999999998,
            "descent_time_h": {"p5": 1.7631908260691775, "p50": 2.0, "p95": 3.123456789},
            "band": [{"depth_m": 249.17475728155338, "time_s": {"p5": 283.66814242126105}}],
            "failure_probability": {"sinks": 0.12345678},
            "latitude_deg": 16.960_000_3,
            "samples": 10000,
        });
        round_value(&mut v, "");
        assert_eq!(v["margin"], 1353.7);
        assert_eq!(v["descent_time_h"]["p5"], 1.7632);
        assert_eq!(v["descent_time_h"]["p95"], 3.1235);
        assert_eq!(v["band"][0]["depth_m"], 249.2);
        assert_eq!(v["band"][0]["time_s"]["p5"], 283.7);
        assert_eq!(v["failure_probability"]["sinks"], 0.123457);
        assert_eq!(v["latitude_deg"], 16.96);
        assert_eq!(v["samples"], 10000);
    }
}
