//! The constrained non-dominated sort (Zhang et al. 2015, ENS with a binary search over the
//! fronts) and the survival that thins the last front by crowding distance (Kukkonen & Deb
//! 2006), in scratch space reused every generation.

use std::cmp::Ordering;

use super::NONE;
use super::pool::Pool;

/// Pareto domination of `a` over `b` (all ≤, one <), objectives minimised.
#[inline]
pub(super) fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        strictly |= x < y;
    }
    strictly
}

/// Lexicographic order of objective vectors.
#[inline]
pub(super) fn lexicographic(a: &[f64], b: &[f64]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.total_cmp(y) {
            Ordering::Equal => {}
            other => return other,
        }
    }
    Ordering::Equal
}

/// Scratch space for sorting and survival, reused every generation.
#[derive(Default)]
pub(super) struct Sorter {
    pub(super) order: Vec<u32>,
    pub(super) keyed: Vec<(f64, u32)>,
    pub(super) fronts: Vec<Vec<u32>>,
    pub(super) nfronts: usize,
    pub(super) positions: Vec<u32>,
    pub(super) prev: Vec<u32>,
    pub(super) next: Vec<u32>,
    pub(super) ranges: Vec<f64>,
    pub(super) dist: Vec<f64>,
    pub(super) values: Vec<f64>,
    pub(super) touched: Vec<u32>,
    pub(super) alive: Vec<bool>,
    pub(super) duplicate: Vec<bool>,
    pub(super) heap: Vec<(f64, u32)>,
    pub(super) slot: Vec<u32>,
    pub(super) selected: Vec<u32>,
    pub(super) selected_crowd: Vec<f64>,
}

impl Sorter {
    pub(super) fn push_front(&mut self) -> usize {
        if self.nfronts == self.fronts.len() {
            self.fronts.push(Vec::new());
        }
        self.fronts[self.nfronts].clear();
        self.nfronts += 1;
        self.nfronts - 1
    }

    /// Whether some member of front `k` dominates individual `i` (all members precede `i` in
    /// lexicographic order, so only they can dominate it).
    pub(super) fn front_dominates(&self, pool: &Pool, k: usize, i: usize) -> bool {
        let front = &self.fronts[k];
        let fi = pool.f(i);
        if pool.no == 2 {
            // Along a front of two objectives the second one decreases, so its last member
            // dominates `i` whenever any member does.
            front
                .last()
                .is_some_and(|&j| dominates(pool.f(j as usize), fi))
        } else {
            front
                .iter()
                .rev()
                .any(|&j| dominates(pool.f(j as usize), fi))
        }
    }

    /// Constrained non-dominated sort of the pool into `fronts[..nfronts]`: the feasible
    /// solutions' Pareto fronts, then the infeasible ones grouped by equal total violation.
    pub(super) fn sort(&mut self, pool: &Pool) {
        self.nfronts = 0;
        // Sort on a copy of the first objective; the others only break its ties.
        self.keyed.clear();
        self.keyed.extend(
            (0..pool.len as u32)
                .filter(|&i| pool.cv[i as usize] == 0.0)
                .map(|i| (pool.f(i as usize)[0], i)),
        );
        self.keyed.sort_unstable_by(|a, b| {
            a.0.total_cmp(&b.0).then_with(|| {
                lexicographic(pool.f(a.1 as usize), pool.f(b.1 as usize)).then(a.1.cmp(&b.1))
            })
        });
        self.order.clear();
        self.order.extend(self.keyed.iter().map(|k| k.1));
        let order = std::mem::take(&mut self.order);
        for &i in &order {
            // "Dominated by front k" holds for every k below the answer and for none from it.
            let (mut lo, mut hi) = (0, self.nfronts);
            while lo < hi {
                let mid = (lo + hi) / 2;
                if self.front_dominates(pool, mid, i as usize) {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            if lo == self.nfronts {
                self.push_front();
            }
            self.fronts[lo].push(i);
        }
        self.order = order;

        self.order.clear();
        self.order
            .extend((0..pool.len as u32).filter(|&i| pool.cv[i as usize] != 0.0));
        self.order.sort_unstable_by(|&a, &b| {
            pool.cv[a as usize]
                .total_cmp(&pool.cv[b as usize])
                .then(a.cmp(&b))
        });
        let mut last = f64::NAN;
        for r in 0..self.order.len() {
            let i = self.order[r];
            let cv = pool.cv[i as usize];
            if r == 0 || cv.total_cmp(&last) != Ordering::Equal {
                self.push_front();
                last = cv;
            }
            let k = self.nfronts - 1;
            self.fronts[k].push(i);
        }
    }

    /// Crowding distance of position `p` of the front being thinned (`m` objectives).
    pub(super) fn distance(&self, m: usize, p: usize) -> f64 {
        if self.duplicate[p] {
            return 0.0;
        }
        let n = self.duplicate.len();
        let mut d = 0.0;
        for j in 0..m {
            if self.ranges[j] <= 0.0 {
                continue;
            }
            let (a, b) = (self.prev[j * n + p], self.next[j * n + p]);
            if a == NONE || b == NONE {
                return f64::INFINITY;
            }
            d += (self.values[b as usize * m + j] - self.values[a as usize * m + j])
                / self.ranges[j];
        }
        d
    }

    /// Restores the heap of (crowding distance, position) below index `i`, smaller distance
    /// first, then lower position. A distance only grows when a neighbour goes, so an updated
    /// entry only ever moves down.
    pub(super) fn sift_down(&mut self, mut i: usize) {
        let n = self.heap.len();
        let before = |x: (f64, u32), y: (f64, u32)| x.0 < y.0 || (x.0 == y.0 && x.1 < y.1);
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut least = i;
            if l < n && before(self.heap[l], self.heap[least]) {
                least = l;
            }
            if r < n && before(self.heap[r], self.heap[least]) {
                least = r;
            }
            if least == i {
                return;
            }
            self.heap.swap(i, least);
            self.slot[self.heap[i].1 as usize] = i as u32;
            self.slot[self.heap[least].1 as usize] = least as u32;
            i = least;
        }
    }

    /// Removes and returns the position with the least crowding distance.
    pub(super) fn pop_least(&mut self) -> u32 {
        let top = self.heap[0].1;
        let last = self.heap.len() - 1;
        self.heap.swap(0, last);
        self.heap.pop();
        if !self.heap.is_empty() {
            self.slot[self.heap[0].1 as usize] = 0;
            self.sift_down(0);
        }
        top
    }

    /// Appends `front` to the selection, removing `remove` of its members by crowding distance
    /// (least crowded-apart first, neighbours' distances updated after each removal).
    pub(super) fn select_front(&mut self, pool: &Pool, front: &[u32], remove: usize) {
        let n = front.len();
        if n == 0 {
            return;
        }
        if pool.cv[front[0] as usize] != 0.0 {
            // Infeasible members of one front share their total violation: keep the first.
            for &i in &front[..n - remove] {
                self.selected.push(i);
                self.selected_crowd.push(0.0);
            }
            return;
        }
        let m = pool.no;
        self.prev.clear();
        self.prev.resize(m * n, NONE);
        self.next.clear();
        self.next.resize(m * n, NONE);
        self.ranges.clear();
        for j in 0..m {
            self.positions.clear();
            if j == 0 {
                // The front is in lexicographic order, so already sorted by objective 0.
                self.positions.extend(0..n as u32);
            } else if m == 2 {
                // Along a front of two objectives the second one falls as the first rises
                // (members with equal vectors aside): the reverse order sorts it.
                self.positions.extend((0..n as u32).rev());
            } else {
                self.keyed.clear();
                self.keyed
                    .extend((0..n as u32).map(|p| (pool.f(front[p as usize] as usize)[j], p)));
                self.keyed
                    .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                self.positions.extend(self.keyed.iter().map(|k| k.1));
            }
            let first = pool.f(front[self.positions[0] as usize] as usize)[j];
            let last = pool.f(front[self.positions[n - 1] as usize] as usize)[j];
            self.ranges.push(last - first);
            for r in 0..n {
                let p = self.positions[r] as usize;
                if r > 0 {
                    self.prev[j * n + p] = self.positions[r - 1];
                }
                if r + 1 < n {
                    self.next[j * n + p] = self.positions[r + 1];
                }
            }
        }
        self.duplicate.clear();
        self.duplicate.extend(
            (0..n).map(|p| p > 0 && pool.f(front[p] as usize) == pool.f(front[p - 1] as usize)),
        );
        self.values.clear();
        for &i in front {
            self.values.extend_from_slice(pool.f(i as usize));
        }
        self.dist.clear();
        for p in 0..n {
            let d = self.distance(m, p);
            self.dist.push(d);
        }
        self.alive.clear();
        self.alive.resize(n, true);
        if remove > 0 {
            self.heap.clear();
            self.heap
                .extend(self.dist.iter().enumerate().map(|(p, &d)| (d, p as u32)));
            self.slot.clear();
            self.slot.extend(0..n as u32);
            for i in (0..n / 2).rev() {
                self.sift_down(i);
            }
            for _ in 0..remove.min(n) {
                let p = self.pop_least() as usize;
                self.alive[p] = false;
                for j in 0..m {
                    let (a, b) = (self.prev[j * n + p], self.next[j * n + p]);
                    if a != NONE {
                        self.next[j * n + a as usize] = b;
                    }
                    if b != NONE {
                        self.prev[j * n + b as usize] = a;
                    }
                }
                // Update each neighbour once (with two objectives both lists hold the same two).
                self.touched.clear();
                for j in 0..m {
                    for q in [self.prev[j * n + p], self.next[j * n + p]] {
                        if q != NONE && !self.touched.contains(&q) {
                            self.touched.push(q);
                            let d = self.distance(m, q as usize);
                            self.dist[q as usize] = d;
                            let at = self.slot[q as usize] as usize;
                            self.heap[at].0 = d;
                            self.sift_down(at);
                        }
                    }
                }
            }
        }
        for (p, &i) in front.iter().enumerate() {
            if self.alive[p] {
                self.selected.push(i);
                self.selected_crowd.push(self.dist[p]);
            }
        }
    }

    /// Selects `keep` individuals of `pool` (constrained fronts whole, the last one thinned)
    /// into `selected`, with their crowding distances.
    pub(super) fn survive(&mut self, pool: &Pool, keep: usize) {
        self.sort(pool);
        self.selected.clear();
        self.selected_crowd.clear();
        for k in 0..self.nfronts {
            let room = keep - self.selected.len();
            if room == 0 {
                break;
            }
            let front = std::mem::take(&mut self.fronts[k]);
            self.select_front(pool, &front, front.len().saturating_sub(room));
            self.fronts[k] = front;
        }
    }
}
