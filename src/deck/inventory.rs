//! The inventory: what is on deck — weights (mass each × count), plates (area and mass each)
//! and spheres — and the designs it can build. Pure: no I/O.
//!
//! A *buildable* design is `spheres` spheres on hand, one plate, and a weight stack of whole
//! weights on that plate; its ballast mass is the plate's mass plus the weights' (the plate is
//! the bottom of the weight stack, so it is part of the ballast and dropped with it). Only
//! designs inside the mission's search space count. The stack masses are enumerated once,
//! de-duplicated to the gram, each with the loading that uses the fewest pieces.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::mission::Design;
pub use crate::mission::inventory::{
    Inventory, MAX_KINDS, MAX_PIECES, PlateKind, Stock, WeightKind,
};
use crate::mission::schema::SearchSpace;
use crate::mission::validate::fmt_value;

/// Most distinct stack masses enumerated; above it the space is searched by NSGA-II over
/// piece counts instead.
pub const MAX_STACKS: usize = 200_000;

/// Which pieces make a design: the sphere count, the plate and how many of each weight.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct Loading {
    /// Spheres.
    pub spheres: u32,
    /// Index of the plate kind.
    pub plate: usize,
    /// Pieces of each weight kind, in inventory order.
    pub weights: Vec<u32>,
}

/// One line of a loading list.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadingLine {
    /// Pieces.
    pub count: u32,
    /// What, e.g. `25 kg weight`.
    pub item: String,
    /// Their mass in air, kg (spheres: 0, they are not part of the ballast).
    pub mass_kg: f64,
}

impl Loading {
    /// Total pieces of the weight stack (plate included).
    pub fn pieces(&self) -> u32 {
        1 + self.weights.iter().sum::<u32>()
    }

    /// The loading list, one line per kind of piece: spheres, plate, then the weights heaviest
    /// first.
    pub fn lines(&self, inventory: &Inventory, sphere_name: &str) -> Vec<LoadingLine> {
        let mut lines = vec![LoadingLine {
            count: self.spheres,
            item: sphere_name.to_string(),
            mass_kg: 0.0,
        }];
        if let Some(p) = inventory.plates.get(self.plate) {
            lines.push(LoadingLine {
                count: 1,
                item: p.label(),
                mass_kg: p.mass_kg,
            });
        }
        let mut order: Vec<usize> = (0..self.weights.len()).collect();
        order.sort_by(|&a, &b| {
            inventory.weights[b]
                .mass_kg
                .total_cmp(&inventory.weights[a].mass_kg)
                .then(a.cmp(&b))
        });
        for i in order {
            let n = self.weights[i];
            if n > 0 {
                let w = &inventory.weights[i];
                lines.push(LoadingLine {
                    count: n,
                    item: w.label(),
                    mass_kg: f64::from(n) * w.mass_kg,
                });
            }
        }
        lines
    }

    /// Takes this loading's weight stack out of `stock` (spheres come back); `None` if the
    /// stock does not hold it.
    pub fn take_from(&self, stock: &Stock) -> Option<Stock> {
        let mut s = stock.clone();
        if self.spheres > s.spheres {
            return None;
        }
        let plate = s.plates.get_mut(self.plate)?;
        *plate = plate.checked_sub(1)?;
        for (have, &used) in s.weights.iter_mut().zip(&self.weights) {
            *have = have.checked_sub(used)?;
        }
        Some(s)
    }
}

/// A weight-stack combination: its mass and the pieces of each weight kind.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    /// Mass of the weights, kg (without the plate).
    pub mass_kg: f64,
    /// Pieces of each weight kind.
    pub counts: Vec<u32>,
}

/// A design the deck can build and the pieces that make it.
#[derive(Debug, Clone, PartialEq)]
pub struct Buildable {
    /// The design.
    pub design: Design,
    /// Its pieces.
    pub loading: Loading,
}

/// Why the inventory builds nothing in the search space.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpaceError {
    /// Something is missing; the message says what.
    #[error("the inventory cannot build any design in the search space: {0}")]
    Nothing(String),
}

/// The discrete space of buildable designs: sphere counts × (plate, stack) pairs whose ballast
/// lies in the search space.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// Sphere counts on hand inside the search space, ascending.
    pub spheres: Vec<u32>,
    /// Plate areas by kind, m².
    pub plate_areas_m2: Vec<f64>,
    /// Plate masses by kind, kg.
    pub plate_masses_kg: Vec<f64>,
    /// Every distinct stack mass, ascending, with its fewest-piece loading.
    pub stacks: Vec<Stack>,
    /// (plate kind, stack index) pairs inside the search space, by ballast then plate area.
    pub options: Vec<(usize, usize)>,
}

impl Space {
    /// How many designs the space holds.
    pub fn len(&self) -> usize {
        self.spheres.len() * self.options.len()
    }

    /// Whether the space is empty (never, for a space [`space`] returns).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `i`-th design, sphere count slowest (0 ≤ i < len).
    pub fn get(&self, i: usize) -> Option<Buildable> {
        let n = self.options.len();
        if n == 0 {
            return None;
        }
        let spheres = *self.spheres.get(i / n)?;
        Some(self.build(spheres, i % n))
    }

    /// The design of `spheres` spheres and option `option`.
    pub fn build(&self, spheres: u32, option: usize) -> Buildable {
        let (plate, stack) = self.options[option];
        let s = &self.stacks[stack];
        Buildable {
            design: Design {
                spheres,
                ballast_kg: self.plate_masses_kg[plate] + s.mass_kg,
                plate_area_m2: self.plate_areas_m2[plate],
            },
            loading: Loading {
                spheres,
                plate,
                weights: s.counts.clone(),
            },
        }
    }

    /// Every design, sphere count slowest.
    pub fn designs(&self) -> impl Iterator<Item = Buildable> + '_ {
        self.spheres
            .iter()
            .flat_map(move |&n| (0..self.options.len()).map(move |o| self.build(n, o)))
    }

    /// The distinct ballast masses buildable with plate `plate`, ascending, kg.
    pub fn ballasts_with_plate(&self, plate: usize) -> Vec<f64> {
        self.options
            .iter()
            .filter(|(p, _)| *p == plate)
            .map(|&(p, s)| self.plate_masses_kg[p] + self.stacks[s].mass_kg)
            .collect()
    }

    /// The buildable design nearest `design` (sphere count first, then plate area, then
    /// ballast), if any.
    pub fn nearest(&self, design: &Design) -> Option<Buildable> {
        let n = *self
            .spheres
            .iter()
            .min_by_key(|&&n| (i64::from(n) - i64::from(design.spheres)).abs())?;
        let option = (0..self.options.len()).min_by(|&a, &b| {
            let key = |o: usize| {
                let (p, s) = self.options[o];
                let da = (self.plate_areas_m2[p] - design.plate_area_m2).abs();
                let db =
                    (self.plate_masses_kg[p] + self.stacks[s].mass_kg - design.ballast_kg).abs();
                (da, db)
            };
            let (ka, kb) = (key(a), key(b));
            ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })?;
        Some(self.build(n, option))
    }
}

/// Every distinct stack mass the `stock` of weights can make (the empty stack included), each
/// with the combination of fewest pieces; `None` if there are more than [`MAX_STACKS`].
pub fn stacks(inventory: &Inventory, stock: &Stock) -> Option<Vec<Stack>> {
    stacks_up_to(inventory, stock, f64::INFINITY)
}

/// Every distinct stack mass up to `max_kg` the `stock` of weights can make (the empty stack
/// always), each with the combination of fewest pieces (then the fewest of the first kinds);
/// `None` if there are more than [`MAX_STACKS`].
///
/// A bounded knapsack over masses, one weight kind after the other: the partial sums are keyed
/// by their mass in grams (the de-duplication) and a partial sum over `max_kg` is dropped, as
/// adding whole weights (all heavier than 0 kg) only makes it heavier. The work is at most
/// (distinct masses up to `max_kg`) × (pieces of one kind that fit under `max_kg`) per kind, so
/// it follows the ballast range and the number of kinds, not the count of each kind. Below the
/// bound the result is exactly the unbounded enumeration's.
pub fn stacks_up_to(inventory: &Inventory, stock: &Stock, max_kg: f64) -> Option<Vec<Stack>> {
    // Keyed by mass in grams, holding (pieces, counts, exact mass). A key above `limit_g`
    // cannot be merged with one at or below the bound, so dropping it changes nothing there.
    let limit_g = if max_kg.is_finite() {
        (max_kg.max(0.0) * 1000.0).ceil() as i64 + 1
    } else {
        i64::MAX
    };
    let kinds = inventory.weights.len().min(stock.weights.len());
    let mut sums: BTreeMap<i64, (u32, Vec<u32>, f64)> = BTreeMap::new();
    sums.insert(0, (0, vec![0; kinds], 0.0));
    for i in 0..kinds {
        let mass = inventory.weights[i].mass_kg;
        let have = stock.weights[i];
        if have == 0 || mass <= 0.0 {
            continue;
        }
        let mut next = BTreeMap::new();
        for (pieces, counts, kg) in sums.values() {
            for k in 0..=have {
                let total = kg + f64::from(k) * mass;
                let grams = (total * 1000.0).round() as i64;
                if grams > limit_g {
                    break;
                }
                let mut c = counts.clone();
                c[i] = k;
                let candidate = (pieces + k, c, total);
                match next.get(&grams) {
                    Some((p, old, _)) if (*p, old) <= (candidate.0, &candidate.1) => {}
                    _ => {
                        next.insert(grams, candidate);
                    }
                }
                if next.len() > MAX_STACKS {
                    return None;
                }
            }
        }
        sums = next;
    }
    Some(
        sums.into_values()
            .filter(|(_, _, kg)| *kg <= max_kg || *kg == 0.0)
            .map(|(_, counts, mass_kg)| Stack { mass_kg, counts })
            .collect(),
    )
}

/// The mass of every weight in `stock`, kg.
pub fn weights_total_kg(inventory: &Inventory, stock: &Stock) -> f64 {
    inventory
        .weights
        .iter()
        .zip(&stock.weights)
        .fold(0.0, |acc, (w, &n)| acc + f64::from(n) * w.mass_kg)
}

/// The buildable space of `stock` inside `search`, or what is missing when it is empty.
/// `None` inside `Ok` never happens; too many stack masses give `Ok(None)`.
pub fn space(
    inventory: &Inventory,
    stock: &Stock,
    search: &SearchSpace,
) -> Result<Option<Space>, SpaceError> {
    let spheres: Vec<u32> = (search.spheres_min..=search.spheres_max.min(stock.spheres)).collect();
    if spheres.is_empty() {
        return Err(SpaceError::Nothing(format!(
            "it needs at least {} spheres (search.spheres_min) and {} are on hand (inventory.spheres)",
            search.spheres_min, stock.spheres
        )));
    }
    let plates: Vec<usize> = (0..inventory.plates.len().min(stock.plates.len()))
        .filter(|&p| stock.plates[p] > 0)
        .filter(|&p| {
            (search.plate_area_min_m2..=search.plate_area_max_m2)
                .contains(&inventory.plates[p].area_m2)
        })
        .collect();
    if plates.is_empty() {
        let have: Vec<String> = (0..inventory.plates.len())
            .filter(|&p| stock.plates.get(p).is_some_and(|&n| n > 0))
            .map(|p| format!("{} m²", fmt_value(inventory.plates[p].area_m2)))
            .collect();
        return Err(SpaceError::Nothing(format!(
            "no plate with an area in {}–{} m² (search.plate_area_*) is on hand; plates on hand: {}",
            fmt_value(search.plate_area_min_m2),
            fmt_value(search.plate_area_max_m2),
            if have.is_empty() {
                "none".to_string()
            } else {
                have.join(", ")
            }
        )));
    }
    // Only stacks that fit on the lightest plate under the ballast ceiling can be loaded.
    let lightest_plate = plates
        .iter()
        .map(|&p| inventory.plates[p].mass_kg)
        .fold(f64::INFINITY, f64::min);
    let Some(stacks) = stacks_up_to(inventory, stock, search.ballast_max_kg - lightest_plate)
    else {
        return Ok(None);
    };
    let mut options = Vec::new();
    for (s, stack) in stacks.iter().enumerate() {
        for &p in &plates {
            let ballast = inventory.plates[p].mass_kg + stack.mass_kg;
            if (search.ballast_min_kg..=search.ballast_max_kg).contains(&ballast) {
                options.push((p, s));
            }
        }
    }
    if options.is_empty() {
        let heaviest = weights_total_kg(inventory, stock);
        let heaviest_plate = plates
            .iter()
            .map(|&p| inventory.plates[p].mass_kg)
            .fold(0.0, f64::max);
        let most = heaviest_plate + heaviest;
        let why = if most < search.ballast_min_kg {
            format!(
                "the heaviest stack it can make is {} kg (plate and every weight on hand), \
                 {} kg short of search.ballast_min_kg = {} kg: bring more weights",
                fmt_value(most),
                fmt_value(search.ballast_min_kg - most),
                fmt_value(search.ballast_min_kg)
            )
        } else if lightest_plate > search.ballast_max_kg {
            format!(
                "the lightest plate alone ({} kg) is over search.ballast_max_kg = {} kg",
                fmt_value(lightest_plate),
                fmt_value(search.ballast_max_kg)
            )
        } else {
            format!(
                "no combination of the weights on hand lands in {}–{} kg (search.ballast_*): \
                 bring smaller weights",
                fmt_value(search.ballast_min_kg),
                fmt_value(search.ballast_max_kg)
            )
        };
        return Err(SpaceError::Nothing(why));
    }
    options.sort_by(|&(pa, sa), &(pb, sb)| {
        let ba = inventory.plates[pa].mass_kg + stacks[sa].mass_kg;
        let bb = inventory.plates[pb].mass_kg + stacks[sb].mass_kg;
        ba.total_cmp(&bb).then(
            inventory.plates[pa]
                .area_m2
                .total_cmp(&inventory.plates[pb].area_m2),
        )
    });
    Ok(Some(Space {
        spheres,
        plate_areas_m2: inventory.plates.iter().map(|p| p.area_m2).collect(),
        plate_masses_kg: inventory.plates.iter().map(|p| p.mass_kg).collect(),
        stacks,
        options,
    }))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn example() -> Inventory {
        Inventory {
            spheres: 6,
            weights: vec![
                WeightKind {
                    name: None,
                    mass_kg: 25.0,
                    count: 12,
                },
                WeightKind {
                    name: None,
                    mass_kg: 5.0,
                    count: 6,
                },
            ],
            plates: vec![
                PlateKind {
                    name: None,
                    area_m2: 0.8,
                    mass_kg: 60.0,
                    count: 2,
                },
                PlateKind {
                    name: None,
                    area_m2: 0.96,
                    mass_kg: 72.0,
                    count: 2,
                },
                PlateKind {
                    name: None,
                    area_m2: 1.2,
                    mass_kg: 90.0,
                    count: 1,
                },
            ],
            weights_recovered: false,
        }
    }

    fn search() -> SearchSpace {
        crate::mission::embedded().search
    }

    #[test]
    fn stacks_are_distinct_sums_with_fewest_pieces() {
        let inv = example();
        let stock = inv.check().unwrap();
        let s = stacks(&inv, &stock).unwrap();
        // 0..=330 kg in 5 kg steps.
        assert_eq!(s.len(), 67);
        let fifty = s.iter().find(|x| x.mass_kg == 50.0).unwrap();
        assert_eq!(fifty.counts, vec![2, 0]);
        let thirty = s.iter().find(|x| x.mass_kg == 30.0).unwrap();
        assert_eq!(thirty.counts, vec![1, 1]);
    }

    #[test]
    fn space_holds_only_designs_in_the_search_space() {
        let inv = example();
        let stock = inv.check().unwrap();
        let sp = space(&inv, &stock, &search()).unwrap().unwrap();
        assert_eq!(sp.spheres, vec![4, 5, 6]);
        assert!(!sp.is_empty());
        for b in sp.designs() {
            assert!(search().contains(&b.design), "{:?}", b.design);
            let lines = b.loading.lines(&inv, "sphere");
            let mass: f64 = lines.iter().map(|l| l.mass_kg).sum();
            assert!((mass - b.design.ballast_kg).abs() < 1e-9);
            assert!(b.loading.take_from(&stock).is_some());
        }
        assert_eq!(sp.designs().count(), sp.len());
        assert_eq!(sp.get(sp.len() - 1), sp.designs().last());
    }

    #[test]
    fn nothing_buildable_says_what_is_missing() {
        let mut inv = example();
        inv.spheres = 3;
        let e = space(&inv, &inv.check().unwrap(), &search()).unwrap_err();
        assert!(e.to_string().contains("at least 4 spheres"), "{e}");
        let mut inv = example();
        inv.weights[0].count = 2;
        let e = space(&inv, &inv.check().unwrap(), &search()).unwrap_err();
        assert!(e.to_string().contains("bring more weights"), "{e}");
        let mut inv = example();
        for p in &mut inv.plates {
            p.area_m2 = 2.0;
        }
        let e = space(&inv, &inv.check().unwrap(), &search()).unwrap_err();
        assert!(e.to_string().contains("no plate"), "{e}");
    }

    #[test]
    fn taking_a_stack_uses_up_the_weights() {
        let inv = example();
        let stock = inv.check().unwrap();
        let l = Loading {
            spheres: 5,
            plate: 2,
            weights: vec![12, 0],
        };
        let after = l.take_from(&stock).unwrap();
        assert_eq!(after.weights, vec![0, 6]);
        assert_eq!(after.plates, vec![2, 2, 0]);
        assert_eq!(l.take_from(&after), None);
    }

    /// The enumeration as it was before it was bounded: every stack mass of the whole stock.
    fn stacks_unbounded(inventory: &Inventory, stock: &Stock) -> Vec<Stack> {
        let kinds = inventory.weights.len();
        let mut sums: BTreeMap<i64, (u32, Vec<u32>, f64)> = BTreeMap::new();
        sums.insert(0, (0, vec![0; kinds], 0.0));
        for i in 0..kinds {
            let mass = inventory.weights[i].mass_kg;
            let have = stock.weights[i];
            if have == 0 {
                continue;
            }
            let mut next = BTreeMap::new();
            for (pieces, counts, kg) in sums.values() {
                for k in 0..=have {
                    let total = kg + f64::from(k) * mass;
                    let grams = (total * 1000.0).round() as i64;
                    let mut c = counts.clone();
                    c[i] = k;
                    let candidate = (pieces + k, c, total);
                    match next.get(&grams) {
                        Some((p, old, _)) if (*p, old) <= (candidate.0, &candidate.1) => {}
                        _ => {
                            next.insert(grams, candidate);
                        }
                    }
                }
            }
            sums = next;
        }
        sums.into_values()
            .map(|(_, counts, mass_kg)| Stack { mass_kg, counts })
            .collect()
    }

    /// The designs of the space the unbounded way: every stack on every eligible plate,
    /// filtered by the search space, in the space's order.
    fn designs_unbounded(inv: &Inventory, stock: &Stock, s: &SearchSpace) -> Vec<Buildable> {
        let all = stacks_unbounded(inv, stock);
        let mut options = Vec::new();
        for (i, st) in all.iter().enumerate() {
            for (p, plate) in inv.plates.iter().enumerate() {
                let ballast = plate.mass_kg + st.mass_kg;
                if stock.plates[p] > 0
                    && (s.plate_area_min_m2..=s.plate_area_max_m2).contains(&plate.area_m2)
                    && (s.ballast_min_kg..=s.ballast_max_kg).contains(&ballast)
                {
                    options.push((p, i, ballast));
                }
            }
        }
        options.sort_by(|a, b| {
            a.2.total_cmp(&b.2)
                .then(inv.plates[a.0].area_m2.total_cmp(&inv.plates[b.0].area_m2))
        });
        let spheres: Vec<u32> = (s.spheres_min..=s.spheres_max.min(stock.spheres)).collect();
        let (all, options) = (&all, &options);
        spheres
            .iter()
            .flat_map(|&n| {
                options.iter().map(move |&(p, i, ballast)| Buildable {
                    design: Design {
                        spheres: n,
                        ballast_kg: ballast,
                        plate_area_m2: inv.plates[p].area_m2,
                    },
                    loading: Loading {
                        spheres: n,
                        plate: p,
                        weights: all[i].counts.clone(),
                    },
                })
            })
            .collect()
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Bounding the enumeration by the ballast range changes no buildable design, no
        /// loading and no stack mass below the bound.
        #[test]
        fn bounded_enumeration_equals_the_unbounded_one(
            weights in proptest::collection::vec((1u32..=6000, 0i64..=12), 0..=3),
            plates in proptest::collection::vec((0u32..=8, 0u32..=1200, 0i64..=2), 1..=3),
            spheres in 3i64..=7,
            bound in 0u32..=800,
        ) {
            let inv = Inventory {
                spheres,
                weights: weights
                    .iter()
                    .map(|&(g, count)| WeightKind {
                        name: None,
                        // A quarter-kilogram grid with odd grams mixed in.
                        mass_kg: f64::from(g) / 200.0 + if g % 7 == 0 { 0.013 } else { 0.0 },
                        count,
                    })
                    .collect(),
                plates: plates
                    .iter()
                    .map(|&(a, kg, count)| PlateKind {
                        name: None,
                        area_m2: 0.75 + 0.06 * f64::from(a),
                        mass_kg: f64::from(kg) / 10.0,
                        count,
                    })
                    .collect(),
                weights_recovered: false,
            };
            let stock = inv.check().unwrap();
            let max_kg = f64::from(bound) / 2.0;
            let all = stacks_unbounded(&inv, &stock);
            let below: Vec<Stack> = all.iter().filter(|s| s.mass_kg <= max_kg).cloned().collect();
            proptest::prop_assert_eq!(stacks_up_to(&inv, &stock, max_kg).unwrap(), below);
            proptest::prop_assert_eq!(stacks(&inv, &stock).unwrap(), all);
            let s = search();
            let old = designs_unbounded(&inv, &stock, &s);
            match space(&inv, &stock, &s) {
                Ok(Some(sp)) => {
                    let new: Vec<Buildable> = sp.designs().collect();
                    proptest::prop_assert_eq!(new, old);
                }
                Ok(None) => proptest::prop_assert!(false, "space too large"),
                Err(_) => proptest::prop_assert!(old.is_empty()),
            }
        }
    }

    #[test]
    fn the_space_of_the_largest_counts_is_the_space_of_what_fits_the_ballast_range() {
        let mut inv = example();
        for w in &mut inv.weights {
            w.count = MAX_PIECES;
        }
        inv.weights.push(WeightKind {
            name: None,
            mass_kg: 1.0,
            count: MAX_PIECES,
        });
        inv.weights.push(WeightKind {
            name: None,
            mass_kg: 2.5,
            count: MAX_PIECES,
        });
        let stock = inv.check().unwrap();
        let sp = space(&inv, &stock, &search()).unwrap().unwrap();
        // Every half kilogram from 0 to 580 - 60 kg (the lightest plate) but 0.5 and 1.5 kg,
        // each once.
        assert_eq!(sp.stacks.len(), 1041 - 2);
        assert_eq!(sp.stacks.last().unwrap().mass_kg, 520.0);
        // As many as the ballast range needs, not as the stock holds: 100 kg as 4 × 25 kg.
        let hundred = sp.stacks.iter().find(|s| s.mass_kg == 100.0).unwrap();
        assert_eq!(hundred.counts, vec![4, 0, 0, 0]);
        let e = {
            let mut few = example();
            few.weights[0].count = 2;
            space(&few, &few.check().unwrap(), &search()).unwrap_err()
        };
        // 90 kg plate + 2 × 25 + 6 × 5 kg = 170 kg: 200 kg short of 370 kg.
        assert!(e.to_string().contains("is 170 kg"), "{e}");
        assert!(e.to_string().contains("200 kg short"), "{e}");
    }

    #[test]
    fn negative_counts_are_refused() {
        let mut inv = example();
        inv.weights[1].count = -1;
        assert_eq!(inv.check().unwrap_err().key, "inventory.weight[1].count");
    }
}
