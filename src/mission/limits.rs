//! The water depths a mission accepts, m: shared by the validation of a mission and of its
//! depth profiles (the `validate` module re-exports them).

/// Deepest water depth accepted, m (the deepest ocean is about 10 935 m).
pub const MAX_DEPTH_M: f64 = 11_000.0;
/// Shallowest water depth accepted, m (a lander needs water to fall through).
pub const MIN_DEPTH_M: f64 = 1.0;
