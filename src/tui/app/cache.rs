//! Figures kept per design, so that a keystroke back to a design seen a moment ago (the arrow
//! pressed one way, then the other) or a key that changes no design computes nothing again.
//!
//! Everything the planner shows follows from the mission (the `derive` module computes it); a cache
//! here is keyed by all that its value depends on — the model (the whole mission but its
//! design and site depth), the design, the depth and an extra key for anything else the
//! computation takes — so what is shown is the same as without it, only sooner.

use std::collections::VecDeque;

use crate::mission::{Design, Mission};

/// Designs a [`PerDesign`] keeps by default: the last few dozen keystrokes' worth.
pub const DESIGNS: usize = 16;

/// Results for the last [`capacity`](PerDesign::new) designs under one model, the most
/// recently used first: a descent, a Monte Carlo, a calibrated column, whatever the planner
/// computes for a design and a depth. `K` is the extra key (a sample interval, a sample count;
/// `()` when none). A change of the model empties the cache; beyond the capacity the least
/// recently used design is dropped.
///
/// Reuse: give a new per-design figure its own `PerDesign` beside the others in
/// `Caches` (in the `figures` module) and ask it with
/// `cache.get_or_insert_with(&model_mission, &design, depth_m, extra, || compute())`.
#[derive(Debug, Clone)]
pub struct PerDesign<K, V> {
    /// The mission the entries were computed with; its design and depth are not part of the
    /// model (each entry has its own).
    model: Option<Box<Mission>>,
    /// (design, depth m, extra key, value), most recently used first.
    entries: VecDeque<(Design, f64, K, V)>,
    /// Most entries kept.
    capacity: usize,
}

impl<K: PartialEq, V> Default for PerDesign<K, V> {
    /// An empty cache of [`DESIGNS`] designs.
    fn default() -> Self {
        PerDesign::new(DESIGNS)
    }
}

impl<K: PartialEq, V> PerDesign<K, V> {
    /// An empty cache that keeps at most `capacity` designs (at least one).
    pub fn new(capacity: usize) -> Self {
        PerDesign {
            model: None,
            entries: VecDeque::new(),
            capacity: capacity.max(1),
        }
    }

    /// Designs held now.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Forgets every entry.
    pub fn clear(&mut self) {
        self.entries.clear();
        self.model = None;
    }

    /// The value for `design` at `depth_m` (and `extra`) under `model`, made by `make` when it
    /// is not held. `model`'s own design and site depth are ignored: the model is the rest of
    /// the mission, and any change to it (coefficients, water, uncertainties, limits) drops
    /// every entry. Keys compare with `==`, so a NaN key is never found (made each time).
    pub fn get_or_insert_with(
        &mut self,
        model: &Mission,
        design: &Design,
        depth_m: f64,
        extra: K,
        make: impl FnOnce() -> V,
    ) -> &V {
        if !self.same_model(model) {
            self.entries.clear();
            self.model = Some(Box::new(model.clone()));
        }
        let found = self
            .entries
            .iter()
            .position(|(d, z, k, _)| d == design && *z == depth_m && *k == extra);
        match found {
            Some(0) => {}
            Some(i) => {
                if let Some(e) = self.entries.remove(i) {
                    self.entries.push_front(e);
                }
            }
            None => {
                let value = make();
                self.entries.truncate(self.capacity - 1);
                self.entries.push_front((*design, depth_m, extra, value));
            }
        }
        // Never empty here: a hit is at the front, a miss was just put there.
        &self.entries[0].3
    }

    /// Whether `model` is the mission the entries were made with, design and depth aside.
    fn same_model(&mut self, model: &Mission) -> bool {
        let Some(held) = self.model.as_mut() else {
            return false;
        };
        held.design = model.design;
        held.site.depth_m = model.site.depth_m;
        **held == *model
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::embedded;
    use std::cell::Cell;

    #[test]
    fn a_design_seen_before_is_not_made_again_and_another_is() {
        let m = embedded();
        let made = Cell::new(0);
        let mut cache: PerDesign<(), f64> = PerDesign::new(4);
        let ask = |cache: &mut PerDesign<(), f64>, ballast_kg: f64| {
            let design = Design {
                ballast_kg,
                ..m.design
            };
            *cache.get_or_insert_with(&m, &design, m.site.depth_m, (), || {
                made.set(made.get() + 1);
                ballast_kg * 2.0
            })
        };
        assert_eq!(ask(&mut cache, 392.0), 784.0);
        assert_eq!(ask(&mut cache, 393.0), 786.0);
        assert_eq!(ask(&mut cache, 392.0), 784.0);
        assert_eq!(made.get(), 2, "the third call is held");
        assert_eq!(cache.len(), 2);
    }

    #[test]
    fn the_least_recently_used_design_goes_first() {
        let m = embedded();
        let mut cache: PerDesign<(), usize> = PerDesign::new(2);
        let d = |b: f64| Design {
            ballast_kg: b,
            ..m.design
        };
        let z = m.site.depth_m;
        cache.get_or_insert_with(&m, &d(1.0), z, (), || 1);
        cache.get_or_insert_with(&m, &d(2.0), z, (), || 2);
        // Using 1 again makes 2 the oldest: a third design drops 2, not 1.
        cache.get_or_insert_with(&m, &d(1.0), z, (), || 10);
        cache.get_or_insert_with(&m, &d(3.0), z, (), || 3);
        assert_eq!(cache.len(), 2);
        assert_eq!(*cache.get_or_insert_with(&m, &d(1.0), z, (), || 100), 1);
        assert_eq!(*cache.get_or_insert_with(&m, &d(2.0), z, (), || 20), 20);
    }

    #[test]
    fn depth_extra_key_and_model_each_part_of_the_key() {
        let m = embedded();
        let mut cache: PerDesign<u32, &str> = PerDesign::default();
        let (d, z) = (m.design, m.site.depth_m);
        assert_eq!(*cache.get_or_insert_with(&m, &d, z, 1, || "a"), "a");
        assert_eq!(*cache.get_or_insert_with(&m, &d, z + 10.0, 1, || "b"), "b");
        assert_eq!(*cache.get_or_insert_with(&m, &d, z, 2, || "c"), "c");
        assert_eq!(*cache.get_or_insert_with(&m, &d, z, 1, || "x"), "a");
        // The mission's own design and depth are not the model: moving them keeps the entries.
        let mut moved = m.clone();
        moved.design.ballast_kg += 50.0;
        moved.site.depth_m = 4000.0;
        assert_eq!(*cache.get_or_insert_with(&moved, &d, z, 1, || "y"), "a");
        // Another drag scale is another model: everything is made again.
        let mut other = m.clone();
        other.drag.scale = 0.45;
        assert_eq!(*cache.get_or_insert_with(&other, &d, z, 1, || "d"), "d");
        assert_eq!(cache.len(), 1);
        assert_eq!(*cache.get_or_insert_with(&m, &d, z, 1, || "e"), "e");
        cache.clear();
        assert!(cache.is_empty());
        assert_eq!(*cache.get_or_insert_with(&m, &d, f64::NAN, 1, || "f"), "f");
        assert_eq!(*cache.get_or_insert_with(&m, &d, f64::NAN, 1, || "g"), "g");
    }
}
