//! The shortfall: which pieces to bring besides the inventory so that every station of a
//! cruise can be loaded, found by walking the cruise with the models it was planned with.

use super::ShortfallItem;
use crate::deck::budget::Budget;
use crate::deck::inventory::{Inventory, Loading, Stock};
use crate::deck::pareto::{self, Context};
use crate::deck::stations::Station;
use crate::physics::Model;

/// Most passes of the shortfall search (each re-plans the loading of every station).
const SHORTFALL_PASSES: usize = 8;

/// What the shortfall search needs: the stations, the model each was planned with and the
/// loadings fixed by a dive log.
pub(super) struct Walk<'a> {
    pub(super) budget: &'a Budget,
    pub(super) inventory: &'a Inventory,
    pub(super) stations: &'a [Station],
    pub(super) models: Vec<&'a Model>,
    pub(super) station_model: &'a [usize],
    pub(super) fixed: &'a [Option<Loading>],
    pub(super) dived: &'a [bool],
}

impl Walk<'_> {
    /// The loading chosen at station `i` from `stock`, as the cruise chooses it.
    fn choose(&self, i: usize, stock: &Stock) -> Option<Loading> {
        if let Some(l) = &self.fixed[i] {
            return Some(l.clone());
        }
        let model = self.models[self.station_model[i]];
        let s = &self.stations[i];
        let swl = model.mission().ship.map(|x| x.safe_working_load_kg);
        let ctx = Context::new(model, self.budget, self.inventory, swl, s.depth_m);
        let set = pareto::pareto(&ctx, stock).ok()?;
        pareto::choose(&set, s.target_descent_time_h).map(|k| set.points[k].loading.clone())
    }

    /// `stock` with enough of every kind for any one design of the search space.
    fn topped_up(&self, stock: &Stock) -> Stock {
        let search = &self.models[0].mission().search;
        let mut s = stock.clone();
        s.spheres = s.spheres.max(search.spheres_max);
        for (n, w) in s.weights.iter_mut().zip(&self.inventory.weights) {
            let enough = (search.ballast_max_kg / w.mass_kg).ceil().clamp(0.0, 1e6) as u32;
            *n = n.saturating_add(enough);
        }
        for n in &mut s.plates {
            *n = n.saturating_add(1);
        }
        s
    }

    /// The pieces to add to `start` so that every station loads: walk the cruise, and where a
    /// station cannot be loaded, load it from a topped-up stock and add what it took beyond the
    /// stock; repeat from the start with the additions until a walk adds nothing (the additions
    /// change which designs the earlier stations can build, so the first walk's answer is
    /// checked by the next). Returns the items, the stations nothing can load and whether the
    /// last walk loaded every other station without additions.
    pub(super) fn shortfall(&self, start: &Stock) -> (Vec<ShortfallItem>, Vec<String>, bool) {
        let mut extra = Stock {
            spheres: 0,
            weights: vec![0; start.weights.len()],
            plates: vec![0; start.plates.len()],
        };
        let mut impossible = Vec::new();
        let mut verified = false;
        for _ in 0..SHORTFALL_PASSES {
            let mut stock = add(start, &extra);
            let mut added = false;
            impossible.clear();
            for i in 0..self.stations.len() {
                if self.dived[i] && self.fixed[i].is_none() {
                    // Dived with pieces the inventory does not list: nothing to load.
                    continue;
                }
                let chosen = self.choose(i, &stock);
                let loading = match chosen.filter(|l| l.take_from(&stock).is_some()) {
                    Some(l) => l,
                    None => match self.choose(i, &self.topped_up(&stock)) {
                        Some(l) => {
                            let need = deficit(&stock, &l);
                            extra = add(&extra, &need);
                            stock = add(&stock, &need);
                            added = true;
                            l
                        }
                        None => {
                            impossible.push(self.stations[i].name.clone());
                            continue;
                        }
                    },
                };
                if !self.inventory.weights_recovered
                    && let Some(left) = loading.take_from(&stock)
                {
                    stock = left;
                }
            }
            if !added {
                verified = true;
                break;
            }
        }
        let sphere = &self.budget.parts[self.budget.sphere].name;
        let mut items = Vec::new();
        if extra.spheres > 0 {
            items.push(ShortfallItem {
                item: sphere.clone(),
                count: extra.spheres,
            });
        }
        for (n, p) in extra.plates.iter().zip(&self.inventory.plates) {
            if *n > 0 {
                items.push(ShortfallItem {
                    item: p.label(),
                    count: *n,
                });
            }
        }
        for (n, w) in extra.weights.iter().zip(&self.inventory.weights) {
            if *n > 0 {
                items.push(ShortfallItem {
                    item: w.label(),
                    count: *n,
                });
            }
        }
        (items, impossible, verified)
    }
}

/// `a` and `b` together.
fn add(a: &Stock, b: &Stock) -> Stock {
    Stock {
        spheres: a.spheres.saturating_add(b.spheres),
        weights: a
            .weights
            .iter()
            .zip(&b.weights)
            .map(|(x, y)| x.saturating_add(*y))
            .collect(),
        plates: a
            .plates
            .iter()
            .zip(&b.plates)
            .map(|(x, y)| x.saturating_add(*y))
            .collect(),
    }
}

/// What `loading` needs beyond `stock`.
fn deficit(stock: &Stock, loading: &Loading) -> Stock {
    let mut d = Stock {
        spheres: loading.spheres.saturating_sub(stock.spheres),
        weights: vec![0; stock.weights.len()],
        plates: vec![0; stock.plates.len()],
    };
    for (k, (have, used)) in stock.weights.iter().zip(&loading.weights).enumerate() {
        d.weights[k] = used.saturating_sub(*have);
    }
    if let Some(&have) = stock.plates.get(loading.plate) {
        d.plates[loading.plate] = u32::from(have == 0);
    }
    d
}
