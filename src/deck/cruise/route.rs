//! The order to dive a cruise's stations in: the open path through every station that steams
//! the least, from the best first station or from the ship's position. Pure.
//!
//! Distances are great circles between the stations ([`crate::geo::LatLon::distance_m`]); the
//! path is open (the ship does not come back). Up to [`EXACT_MAX`] stations the order is exact
//! (Held–Karp dynamic programming over subsets, M. Held and R. M. Karp, *J. SIAM* 10, 1962).
//! Above, a nearest-neighbour path from each of several first stations is improved by 2-opt
//! (reverse a stretch of the path; G. A. Croes, *Oper. Res.* 6, 1958) and or-opt (move a run of
//! one to three stations elsewhere, either way round; I. Or, 1976) until neither shortens it,
//! and the shortest result is kept.

use serde::Serialize;

use super::{CruiseError, M_PER_NM};
use crate::deck::stations::Station;
use crate::divelog::DiveLog;
use crate::geo::LatLon;

/// Most stations ordered exactly (Held–Karp: 2ⁿ·n² steps, 0.6 million at 12).
pub const EXACT_MAX: usize = 12;
/// Most stations `--order shortest` takes (the distance matrix holds n² numbers, and a lander
/// cruise of more stations would take years of ship time).
pub const MAX_ROUTE_STATIONS: usize = 1000;
/// Budget of the heuristic: first stations tried × n² stays under this many steps.
const WORK_STEPS: usize = 4_000_000;
/// Most improvement passes of one local search (each pass tries every move once).
const MAX_PASSES: usize = 1000;
/// A move is taken only if it shortens the path by more than this, m (no cycling on ties).
const MIN_GAIN_M: f64 = 1e-6;

/// Distances of an open-path problem: between stations, and from the start to each (all 0
/// when the path may start anywhere).
struct Costs {
    n: usize,
    between_m: Vec<f64>,
    start_m: Vec<f64>,
}

impl Costs {
    /// The costs of `points` from `from` (or from anywhere).
    fn new(points: &[LatLon], from: Option<LatLon>) -> Costs {
        let n = points.len();
        let mut between_m = vec![0.0; n * n];
        for i in 0..n {
            for j in (i + 1)..n {
                let d = points[i].distance_m(points[j]);
                between_m[i * n + j] = d;
                between_m[j * n + i] = d;
            }
        }
        let start_m = points
            .iter()
            .map(|p| from.map_or(0.0, |f| f.distance_m(*p)))
            .collect();
        Costs {
            n,
            between_m,
            start_m,
        }
    }

    /// Distance between stations `a` and `b`, m.
    #[inline]
    fn d(&self, a: usize, b: usize) -> f64 {
        self.between_m[a * self.n + b]
    }

    /// Distance from the path's element before position `i` to station `to` (the start when
    /// `i` is 0), m.
    #[inline]
    fn before(&self, path: &[usize], i: usize, to: usize) -> f64 {
        if i == 0 {
            self.start_m[to]
        } else {
            self.d(path[i - 1], to)
        }
    }

    /// Length of `path`, m (from the start, if any).
    fn length(&self, path: &[usize]) -> f64 {
        let Some(&first) = path.first() else {
            return 0.0;
        };
        self.start_m[first] + path.windows(2).map(|w| self.d(w[0], w[1])).sum::<f64>()
    }
}

/// The order the stations are dived in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Order {
    /// As in the station list.
    #[default]
    File,
    /// The order that steams the least ([`shortest_order`]).
    Shortest,
}

/// Where the cruise starts and in which order it dives the stations.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Route {
    /// The order.
    pub order: Order,
    /// The ship's position at the start (or its port); `None`: the clock starts at the first
    /// station.
    pub from: Option<crate::geo::LatLon>,
}

/// The stations of a list in the order of a [`Route`], with their dive logs and the path's
/// length.
pub(super) struct Ordered<'s> {
    /// The stations in the route's order.
    pub stations: Vec<Station>,
    /// Each one's dive log, if any.
    pub logs: Vec<Option<&'s DiveLog>>,
    /// The path through them in this order (from the start when given), nautical miles.
    pub route_nm: f64,
    /// The same in the list's own order, nautical miles.
    pub file_order_route_nm: f64,
}

/// The stations of `list` (and their dive logs, by index) in the order of `route`, with the
/// route's length in that order and in the list's, nautical miles. Refuses `shortest` on more
/// than [`MAX_ROUTE_STATIONS`] stations.
pub(super) fn ordered<'s>(
    list: &[Station],
    dives: &'s [Option<DiveLog>],
    route: &Route,
) -> Result<Ordered<'s>, CruiseError> {
    let points: Vec<LatLon> = list
        .iter()
        .map(|s| LatLon {
            latitude_deg: s.latitude_deg,
            longitude_deg: s.longitude_deg,
        })
        .collect();
    let file: Vec<usize> = (0..list.len()).collect();
    let order = match route.order {
        Order::File => file.clone(),
        Order::Shortest if list.len() > MAX_ROUTE_STATIONS => {
            return Err(CruiseError::Route(format!(
                "--order shortest takes at most {MAX_ROUTE_STATIONS} stations; the list has {}",
                list.len()
            )));
        }
        Order::Shortest => shortest_order(&points, route.from),
    };
    let nm = |o: &[usize]| length_m(&points, o, route.from) / M_PER_NM;
    Ok(Ordered {
        stations: order.iter().map(|&i| list[i].clone()).collect(),
        logs: order
            .iter()
            .map(|&i| dives.get(i).and_then(Option::as_ref))
            .collect(),
        route_nm: nm(&order),
        file_order_route_nm: nm(&file),
    })
}

/// Length of the open path through `points` in `order` (from `from` when given), m.
pub fn length_m(points: &[LatLon], order: &[usize], from: Option<LatLon>) -> f64 {
    let mut total = 0.0;
    let mut here = from;
    for &i in order {
        if let Some(h) = here {
            total += h.distance_m(points[i]);
        }
        here = Some(points[i]);
    }
    total
}

/// The order of `points` (indices, each once) whose open path, from `from` when given,
/// is the shortest found: exact up to [`EXACT_MAX`] points, else the best of nearest-neighbour
/// paths improved by 2-opt and or-opt. The caller bounds the count by [`MAX_ROUTE_STATIONS`].
pub fn shortest_order(points: &[LatLon], from: Option<LatLon>) -> Vec<usize> {
    let c = Costs::new(points, from);
    if c.n <= 1 {
        return (0..c.n).collect();
    }
    if c.n <= EXACT_MAX {
        return held_karp(&c);
    }
    let starts = (WORK_STEPS / (c.n * c.n)).clamp(1, c.n);
    let mut best: Option<(f64, Vec<usize>)> = None;
    for k in 0..starts {
        let first = k * c.n / starts;
        let mut path = nearest_neighbour(&c, first);
        improve(&c, &mut path);
        let len = c.length(&path);
        if best.as_ref().is_none_or(|(b, _)| len < *b - MIN_GAIN_M) {
            best = Some((len, path));
        }
    }
    best.map_or_else(|| (0..c.n).collect(), |(_, p)| p)
}

/// The exact shortest open path (Held–Karp): `cost[mask][j]`, the shortest path from the start
/// through the stations of `mask` ending at `j`.
fn held_karp(c: &Costs) -> Vec<usize> {
    let n = c.n;
    let full = (1usize << n) - 1;
    let mut cost = vec![f64::INFINITY; (full + 1) * n];
    let mut parent = vec![usize::MAX; (full + 1) * n];
    for j in 0..n {
        cost[(1 << j) * n + j] = c.start_m[j];
    }
    for mask in 1..=full {
        for j in (0..n).filter(|j| mask & (1 << j) != 0) {
            let here = cost[mask * n + j];
            if !here.is_finite() {
                continue;
            }
            for k in (0..n).filter(|k| mask & (1 << k) == 0) {
                let next = mask | (1 << k);
                let via = here + c.d(j, k);
                if via < cost[next * n + k] {
                    cost[next * n + k] = via;
                    parent[next * n + k] = j;
                }
            }
        }
    }
    let mut end = 0;
    for j in 1..n {
        if cost[full * n + j] < cost[full * n + end] {
            end = j;
        }
    }
    let mut path = Vec::with_capacity(n);
    let (mut mask, mut j) = (full, end);
    while j != usize::MAX {
        path.push(j);
        let p = parent[mask * n + j];
        mask &= !(1 << j);
        j = p;
    }
    path.reverse();
    path
}

/// The nearest-neighbour path that starts at station `first`.
fn nearest_neighbour(c: &Costs, first: usize) -> Vec<usize> {
    let mut left: Vec<usize> = (0..c.n).filter(|&i| i != first).collect();
    let mut path = Vec::with_capacity(c.n);
    path.push(first);
    while !left.is_empty() {
        let here = path[path.len() - 1];
        let mut k = 0;
        for (i, &s) in left.iter().enumerate() {
            if c.d(here, s) < c.d(here, left[k]) {
                k = i;
            }
        }
        path.push(left.swap_remove(k));
    }
    path
}

/// Shortens `path` by 2-opt and or-opt moves until neither finds one (or [`MAX_PASSES`]).
fn improve(c: &Costs, path: &mut Vec<usize>) {
    for _ in 0..MAX_PASSES {
        let a = two_opt(c, path);
        let b = or_opt(c, path);
        if !a && !b {
            break;
        }
    }
}

/// One pass of 2-opt on the open path: reverse `path[i..=j]` wherever that shortens it (the
/// edge into `i` and the edge out of `j`, which the last station does not have, are replaced).
/// Returns whether any move was made.
fn two_opt(c: &Costs, path: &mut [usize]) -> bool {
    let n = path.len();
    let mut moved = false;
    for i in 0..n.saturating_sub(1) {
        for j in (i + 1)..n {
            let (a, b) = (path[i], path[j]);
            let out_old = if j + 1 < n { c.d(b, path[j + 1]) } else { 0.0 };
            let out_new = if j + 1 < n { c.d(a, path[j + 1]) } else { 0.0 };
            let old = c.before(path, i, a) + out_old;
            let new = c.before(path, i, b) + out_new;
            if new < old - MIN_GAIN_M {
                path[i..=j].reverse();
                moved = true;
            }
        }
    }
    moved
}

/// One pass of or-opt: move a run of one to three stations to the best other place in the
/// path, either way round, wherever that shortens it. Returns whether any move was made.
fn or_opt(c: &Costs, path: &mut Vec<usize>) -> bool {
    let mut moved = false;
    for len in 1..=3usize {
        let mut i = 0;
        while i + len <= path.len() && path.len() > len {
            if let Some((at, reversed)) = best_insertion(c, path, i, len) {
                let run: Vec<usize> = path.drain(i..i + len).collect();
                let at = if at > i { at - len } else { at };
                let run = if reversed {
                    run.into_iter().rev().collect()
                } else {
                    run
                };
                path.splice(at..at, run);
                moved = true;
            }
            i += 1;
        }
    }
    moved
}

/// Where to put the run `path[i..i+len]` instead (the index before which it goes in the
/// path as it is now, and whether reversed), if anywhere shortens the path.
fn best_insertion(c: &Costs, path: &[usize], i: usize, len: usize) -> Option<(usize, bool)> {
    let n = path.len();
    let (first, last) = (path[i], path[i + len - 1]);
    let next = (i + len < n).then(|| path[i + len]);
    // Taking the run out joins its neighbours.
    let out_cost = next.map_or(0.0, |x| c.d(last, x));
    let joined = match next {
        Some(x) => c.before(path, i, x),
        None => 0.0,
    };
    let removed = c.before(path, i, first) + out_cost - joined;
    let mut best: Option<(f64, usize, bool)> = None;
    // Put it before position `at` (in the path without the run: between `at-1` and `at`).
    for at in (0..=n).filter(|&at| at < i || at > i + len) {
        let prev = if at == 0 { None } else { Some(path[at - 1]) };
        let after = (at < n).then(|| path[at]);
        let link = |x: Option<usize>, s: usize| match x {
            Some(p) => c.d(p, s),
            None => c.start_m[s],
        };
        let base = match (prev, after) {
            (Some(p), Some(a)) => c.d(p, a),
            (None, Some(a)) => c.start_m[a],
            (_, None) => 0.0,
        };
        for reversed in [false, true] {
            let (head, tail) = if reversed {
                (last, first)
            } else {
                (first, last)
            };
            let added = link(prev, head) + after.map_or(0.0, |a| c.d(tail, a)) - base;
            let gain = removed - added;
            if gain > MIN_GAIN_M && best.is_none_or(|(g, _, _)| gain > g) {
                best = Some((gain, at, reversed));
            }
        }
    }
    best.map(|(_, at, reversed)| (at, reversed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(latitude_deg: f64, longitude_deg: f64) -> LatLon {
        LatLon {
            latitude_deg,
            longitude_deg,
        }
    }

    /// Every order of `n` indices (Heap's algorithm), for brute force.
    fn permutations(n: usize) -> Vec<Vec<usize>> {
        fn go(k: usize, a: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
            if k <= 1 {
                out.push(a.clone());
                return;
            }
            for i in 0..k {
                go(k - 1, a, out);
                let j = if k.is_multiple_of(2) { i } else { 0 };
                a.swap(j, k - 1);
            }
        }
        let mut out = Vec::new();
        go(n, &mut (0..n).collect(), &mut out);
        out
    }

    #[test]
    fn the_exact_order_is_the_brute_force_best_with_and_without_a_start() {
        let pts: Vec<LatLon> = (0..7)
            .map(|i| {
                let x = f64::from(i);
                p(16.0 + (x * 1.7).sin() * 0.4, 134.0 + (x * 2.3).cos() * 0.5)
            })
            .collect();
        for from in [None, Some(p(15.5, 133.5))] {
            let best = permutations(pts.len())
                .into_iter()
                .map(|o| length_m(&pts, &o, from))
                .fold(f64::INFINITY, f64::min);
            let order = shortest_order(&pts, from);
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..pts.len()).collect::<Vec<_>>());
            assert!((length_m(&pts, &order, from) - best).abs() < 1e-6);
        }
    }

    #[test]
    fn stations_on_a_line_given_shuffled_come_out_in_line() {
        let idx = [5usize, 2, 9, 0, 14, 7, 11, 3, 13, 1, 8, 12, 4, 10, 6];
        let pts: Vec<LatLon> = idx
            .iter()
            .map(|&i| p(10.0, 120.0 + i as f64 * 0.1))
            .collect();
        let order = shortest_order(&pts, None);
        let line: f64 = (0..14)
            .map(|i| {
                p(10.0, 120.0 + f64::from(i) * 0.1)
                    .distance_m(p(10.0, 120.0 + f64::from(i + 1) * 0.1))
            })
            .sum();
        let got = length_m(&pts, &order, None);
        assert!((got - line).abs() < 1.0, "{got} vs {line}");
    }
}
