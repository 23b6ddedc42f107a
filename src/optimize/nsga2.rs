//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002), generic over a [`Problem`].
//!
//! - **Constrained domination** (Deb 2000; Deb et al. 2002, Sec. VI): a feasible solution beats
//!   an infeasible one, of two infeasible ones the smaller total violation wins, of two feasible
//!   ones Pareto domination decides. It orders both the binary tournament and the survival.
//! - **Survival**: fronts of the constrained non-dominated sort are taken whole while they fit;
//!   the front that does not fit is thinned by crowding distance, one solution at a time with the
//!   neighbours' distances updated after each removal (the "improved pruning" of Kukkonen & Deb
//!   2006, which spreads a front more evenly than one truncation on stale distances). Exact
//!   duplicates in objective space count as crowding distance 0, so they go first.
//! - **Non-dominated sort**: the efficient sort of Zhang et al. 2015 (ENS) with a binary search
//!   over the fronts; with two objectives each test is one comparison against a front's last
//!   member, O(N log N) in all.
//! - **Variation**: simulated binary crossover (SBX, Deb & Agrawal 1995) and polynomial
//!   mutation, both in their bounded forms; integer variables are varied as reals and rounded,
//!   so they are whole in every individual ever evaluated or returned.
//! - **Determinism**: `rand_chacha::ChaCha8Rng` seeded from a `u64`, random numbers built from
//!   raw `u64`s, powers from the pure-Rust `libm` and no platform maths elsewhere: a seed gives
//!   bit-identical results on every machine.
//!
//! Every evaluated individual counts against the budget, the initial population included. The
//! hot loop allocates nothing: the population lives in flat arrays reused every generation.

use std::cmp::Ordering;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One decision variable: its bounds and whether it only takes whole values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Smallest value, in the variable's unit.
    pub lower: f64,
    /// Largest value, in the variable's unit.
    pub upper: f64,
    /// Whether the variable is an integer (rounded after every variation).
    pub integer: bool,
}

impl Variable {
    /// A real variable in `[lower, upper]`.
    pub fn real(lower: f64, upper: f64) -> Self {
        Variable {
            lower,
            upper,
            integer: false,
        }
    }

    /// An integer variable taking the whole values in `[lower, upper]`.
    pub fn integer(lower: f64, upper: f64) -> Self {
        Variable {
            lower,
            upper,
            integer: true,
        }
    }

    /// The bounds actually searched: for an integer variable, the whole values inside.
    fn searched(&self) -> (f64, f64) {
        if self.integer {
            (self.lower.ceil(), self.upper.floor())
        } else {
            (self.lower, self.upper)
        }
    }
}

/// A multi-objective problem: every objective is minimised, every constraint violation is a
/// number ≥ 0 that is 0 exactly when the constraint holds.
///
/// The objectives of a feasible solution must be finite; a solution with a non-finite objective
/// or a NaN violation is treated as infeasible with total violation +∞. The objectives of an
/// infeasible solution are never compared, so they may be anything.
pub trait Problem {
    /// The decision variables.
    fn variables(&self) -> &[Variable];
    /// How many objectives `evaluate` writes.
    fn objectives(&self) -> usize;
    /// How many constraint violations `evaluate` writes.
    fn constraints(&self) -> usize;
    /// Evaluates `x` (integer variables already whole): writes the objectives and the
    /// violations. Called once per individual; it should not allocate.
    fn evaluate(&self, x: &[f64], objectives: &mut [f64], violations: &mut [f64]);
}

/// Settings of a run. [`Settings::new`] fills the operators' parameters with the usual values
/// (pymoo's NSGA-II defaults, after Deb et al. 2002).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Population size (at least 4).
    pub population: usize,
    /// Evaluation budget, initial population included (at least 1).
    pub evaluations: usize,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// Probability that a pair of parents is crossed (SBX), in [0, 1]. Default 0.9.
    pub crossover_probability: f64,
    /// SBX distribution index η_c ≥ 0. Default 15.
    pub crossover_eta: f64,
    /// Polynomial-mutation distribution index η_m ≥ 0. Default 20.
    pub mutation_eta: f64,
    /// Probability that a variable is mutated, in [0, 1]; `None`: 1 / number of variables.
    pub mutation_probability: Option<f64>,
}

impl Settings {
    /// Settings with the given size, budget and seed and the default operator parameters.
    pub fn new(population: usize, evaluations: usize, seed: u64) -> Self {
        Settings {
            population,
            evaluations,
            seed,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
            mutation_probability: None,
        }
    }
}

/// Why a run could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Nsga2Error {
    /// The population is too small for tournaments and crowding, or too large to hold.
    #[error("population = {0}: must be from {MIN_POPULATION} to {MAX_POPULATION}")]
    Population(usize),
    /// The budget is empty.
    #[error("evaluations = 0: must be at least 1")]
    Evaluations,
    /// The problem has no variables or no objectives.
    #[error("the problem has no {0}")]
    Empty(&'static str),
    /// A variable's bounds are not finite, reversed, or hold no whole value.
    #[error("variable {index}: bounds [{lower}, {upper}] {reason}")]
    Bounds {
        /// Index of the variable.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// An operator parameter is out of range.
    #[error("{name} = {value}: {allowed}")]
    Parameter {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// One evaluated individual.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Decision variables (integer ones whole).
    pub x: Vec<f64>,
    /// Objective values (minimised).
    pub objectives: Vec<f64>,
    /// Constraint violations as the problem wrote them.
    pub violations: Vec<f64>,
    /// Total violation: the sum of the positive violations (+∞ for NaN or a non-finite
    /// objective); 0 means feasible.
    pub total_violation: f64,
}

impl Solution {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.total_violation == 0.0
    }
}

/// How far a run has got, reported after the initial population and after each generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Individuals evaluated so far.
    pub evaluations: usize,
    /// The budget.
    pub budget: usize,
    /// Generations completed.
    pub generation: usize,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The final population, best front first.
    pub population: Vec<Solution>,
    /// Its feasible non-dominated solutions without exact duplicates, in lexicographic order of
    /// the objectives (first objective ascending). Empty when no feasible solution was found.
    pub front: Vec<Solution>,
    /// Individuals evaluated (equals the budget).
    pub evaluations: usize,
    /// Generations after the initial population.
    pub generations: usize,
}

impl Outcome {
    /// The solution with the least total violation in the final population (elitist survival
    /// keeps the least violation ever found): a feasible one if any was found.
    pub fn least_violation(&self) -> Option<&Solution> {
        self.population
            .iter()
            .min_by(|a, b| a.total_violation.total_cmp(&b.total_violation))
    }
}

const NONE: u32 = u32::MAX;

/// Smallest population accepted.
pub const MIN_POPULATION: usize = 4;
/// Largest population accepted (two generations of it must fit in memory and in `u32`
/// indices).
pub const MAX_POPULATION: usize = 1_000_000;

/// A population in flat arrays: individual `i` owns `x[i*nv..]`, `f[i*no..]`, `g[i*nc..]`.
struct Pool {
    nv: usize,
    no: usize,
    nc: usize,
    x: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    cv: Vec<f64>,
    crowd: Vec<f64>,
    len: usize,
}

impl Pool {
    fn new(capacity: usize, nv: usize, no: usize, nc: usize) -> Self {
        Pool {
            nv,
            no,
            nc,
            x: vec![0.0; capacity * nv],
            f: vec![0.0; capacity * no],
            g: vec![0.0; capacity * nc],
            cv: vec![0.0; capacity],
            crowd: vec![0.0; capacity],
            len: 0,
        }
    }

    #[inline]
    fn f(&self, i: usize) -> &[f64] {
        &self.f[i * self.no..(i + 1) * self.no]
    }

    /// Copies individual `i` of `src` into slot `dst`.
    fn copy_from(&mut self, dst: usize, src: &Pool, i: usize) {
        let (nv, no, nc) = (self.nv, self.no, self.nc);
        self.x[dst * nv..(dst + 1) * nv].copy_from_slice(&src.x[i * nv..(i + 1) * nv]);
        self.f[dst * no..(dst + 1) * no].copy_from_slice(&src.f[i * no..(i + 1) * no]);
        self.g[dst * nc..(dst + 1) * nc].copy_from_slice(&src.g[i * nc..(i + 1) * nc]);
        self.cv[dst] = src.cv[i];
    }

    /// Evaluates slot `i` and sets its total violation.
    fn evaluate<P: Problem + ?Sized>(&mut self, problem: &P, i: usize) {
        let (nv, no, nc) = (self.nv, self.no, self.nc);
        let f = &mut self.f[i * no..(i + 1) * no];
        let g = &mut self.g[i * nc..(i + 1) * nc];
        problem.evaluate(&self.x[i * nv..(i + 1) * nv], f, g);
        let mut cv = 0.0;
        for &v in g.iter() {
            cv += if v.is_nan() {
                f64::INFINITY
            } else {
                v.max(0.0)
            };
        }
        if cv == 0.0 && f.iter().any(|v| !v.is_finite()) {
            cv = f64::INFINITY;
        }
        self.cv[i] = cv;
    }

    fn solution(&self, i: usize) -> Solution {
        let (nv, no, nc) = (self.nv, self.no, self.nc);
        Solution {
            x: self.x[i * nv..(i + 1) * nv].to_vec(),
            objectives: self.f[i * no..(i + 1) * no].to_vec(),
            violations: self.g[i * nc..(i + 1) * nc].to_vec(),
            total_violation: self.cv[i],
        }
    }
}

/// Pareto domination of `a` over `b` (all ≤, one <), objectives minimised.
#[inline]
fn dominates(a: &[f64], b: &[f64]) -> bool {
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
fn lexicographic(a: &[f64], b: &[f64]) -> Ordering {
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
struct Sorter {
    order: Vec<u32>,
    keyed: Vec<(f64, u32)>,
    fronts: Vec<Vec<u32>>,
    nfronts: usize,
    positions: Vec<u32>,
    prev: Vec<u32>,
    next: Vec<u32>,
    ranges: Vec<f64>,
    dist: Vec<f64>,
    values: Vec<f64>,
    touched: Vec<u32>,
    alive: Vec<bool>,
    duplicate: Vec<bool>,
    heap: Vec<(f64, u32)>,
    slot: Vec<u32>,
    selected: Vec<u32>,
    selected_crowd: Vec<f64>,
}

impl Sorter {
    fn push_front(&mut self) -> usize {
        if self.nfronts == self.fronts.len() {
            self.fronts.push(Vec::new());
        }
        self.fronts[self.nfronts].clear();
        self.nfronts += 1;
        self.nfronts - 1
    }

    /// Whether some member of front `k` dominates individual `i` (all members precede `i` in
    /// lexicographic order, so only they can dominate it).
    fn front_dominates(&self, pool: &Pool, k: usize, i: usize) -> bool {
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
    fn sort(&mut self, pool: &Pool) {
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
    fn distance(&self, m: usize, p: usize) -> f64 {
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
    fn sift_down(&mut self, mut i: usize) {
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
    fn pop_least(&mut self) -> u32 {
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
    fn select_front(&mut self, pool: &Pool, front: &[u32], remove: usize) {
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
    fn survive(&mut self, pool: &Pool, keep: usize) {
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

/// The generator's uniform numbers and indices, built from raw `u64`s so that they do not
/// depend on any crate's sampling algorithm.
struct Random(ChaCha8Rng);

impl Random {
    /// Uniform in [0, 1) with 53 random bits.
    #[inline]
    fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n (multiply-shift; the bias is below 2⁻⁵⁰ for any population).
    #[inline]
    fn index(&mut self, n: usize) -> usize {
        ((u128::from(self.0.next_u64()) * n as u128) >> 64) as usize
    }
}

/// Deb's crowded comparison under constrained domination: `Less` when `a` is better. Of two
/// infeasible (or one infeasible) solutions the smaller total violation wins; of two feasible
/// ones the dominating one, else the one with the larger crowding distance.
fn compare(pool: &Pool, a: usize, b: usize) -> Ordering {
    let (ca, cb) = (pool.cv[a], pool.cv[b]);
    if ca > 0.0 || cb > 0.0 {
        ca.total_cmp(&cb)
    } else if dominates(pool.f(a), pool.f(b)) {
        Ordering::Less
    } else if dominates(pool.f(b), pool.f(a)) {
        Ordering::Greater
    } else {
        pool.crowd[b].total_cmp(&pool.crowd[a])
    }
}

/// Binary tournament: two random individuals, the better by [`compare`], ties by a coin.
fn tournament(pool: &Pool, rng: &mut Random, n: usize) -> usize {
    let a = rng.index(n);
    let b = rng.index(n);
    match compare(pool, a, b) {
        Ordering::Less => a,
        Ordering::Greater => b,
        Ordering::Equal => {
            if rng.unit() < 0.5 {
                a
            } else {
                b
            }
        }
    }
}

/// x^n for a whole n by square-and-multiply: a fixed sequence of IEEE multiplications, so
/// the same on every machine, and much cheaper than a general power.
#[inline]
fn pow_whole(x: f64, mut n: u32) -> f64 {
    let (mut base, mut acc) = (x, 1.0);
    while n > 0 {
        if n & 1 == 1 {
            acc *= base;
        }
        base *= base;
        n >>= 1;
    }
    acc
}

/// x^e: by [`pow_whole`] when e is a whole number up to 64, else the pure-Rust `libm::pow`
/// (the same on every machine).
#[inline]
fn power(x: f64, e: f64) -> f64 {
    if e.fract() == 0.0 && (0.0..=64.0).contains(&e) {
        pow_whole(x, e as u32)
    } else if e.fract() == 0.0 && (-64.0..0.0).contains(&e) {
        1.0 / pow_whole(x, (-e) as u32)
    } else {
        libm::pow(x, e)
    }
}

/// x^(1/n): by repeated square roots (correctly rounded, so the same on every machine) when n
/// is 2, 4, 8, 16 or 32, else `libm::pow`.
#[inline]
fn root(x: f64, n: f64) -> f64 {
    match n {
        2.0 | 4.0 | 8.0 | 16.0 | 32.0 => {
            let mut y = x;
            let mut k = n;
            while k > 1.0 {
                y = y.sqrt();
                k *= 0.5;
            }
            y
        }
        _ => libm::pow(x, 1.0 / n),
    }
}

/// The spread factor β_q of bounded SBX for a uniform `r` and α = 2 − β^−(η+1).
#[inline]
fn sbx_beta(r: f64, alpha: f64, eta: f64) -> f64 {
    let base = if r <= 1.0 / alpha {
        r * alpha
    } else {
        1.0 / (2.0 - r * alpha)
    };
    root(base, eta + 1.0)
}

/// Bounded SBX on one variable of two children (in place).
fn sbx(a: &mut f64, b: &mut f64, (lo, hi): (f64, f64), eta: f64, rng: &mut Random) {
    let (y1, y2) = if *a < *b { (*a, *b) } else { (*b, *a) };
    let span = y2 - y1;
    if span <= 1e-14 {
        return;
    }
    let r = rng.unit();
    let beta = 1.0 + 2.0 * (y1 - lo) / span;
    let alpha = 2.0 - power(beta, -(eta + 1.0));
    let c1 = 0.5 * ((y1 + y2) - sbx_beta(r, alpha, eta) * span);
    let beta = 1.0 + 2.0 * (hi - y2) / span;
    let alpha = 2.0 - power(beta, -(eta + 1.0));
    let c2 = 0.5 * ((y1 + y2) + sbx_beta(r, alpha, eta) * span);
    let (c1, c2) = (c1.clamp(lo, hi), c2.clamp(lo, hi));
    if rng.unit() < 0.5 {
        (*a, *b) = (c2, c1);
    } else {
        (*a, *b) = (c1, c2);
    }
}

/// Bounded polynomial mutation of one variable (in place).
fn mutate(y: &mut f64, (lo, hi): (f64, f64), eta: f64, rng: &mut Random) {
    let span = hi - lo;
    if span <= 0.0 {
        return;
    }
    let r = rng.unit();
    let delta = if r < 0.5 {
        let xy = 1.0 - (*y - lo) / span;
        let val = 2.0 * r + (1.0 - 2.0 * r) * power(xy, eta + 1.0);
        root(val, eta + 1.0) - 1.0
    } else {
        let xy = 1.0 - (hi - *y) / span;
        let val = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * power(xy, eta + 1.0);
        1.0 - root(val, eta + 1.0)
    };
    *y = (*y + delta * span).clamp(lo, hi);
}

fn check(settings: &Settings, variables: &[Variable], objectives: usize) -> Result<(), Nsga2Error> {
    if !(MIN_POPULATION..=MAX_POPULATION).contains(&settings.population) {
        return Err(Nsga2Error::Population(settings.population));
    }
    if settings.evaluations == 0 {
        return Err(Nsga2Error::Evaluations);
    }
    if variables.is_empty() {
        return Err(Nsga2Error::Empty("variables"));
    }
    if objectives == 0 {
        return Err(Nsga2Error::Empty("objectives"));
    }
    for (index, v) in variables.iter().enumerate() {
        let bad = |reason| Nsga2Error::Bounds {
            index,
            lower: v.lower,
            upper: v.upper,
            reason,
        };
        if !(v.lower.is_finite() && v.upper.is_finite()) {
            return Err(bad("must be finite"));
        }
        if v.lower > v.upper {
            return Err(bad("are reversed: the lower bound exceeds the upper"));
        }
        let (lo, hi) = v.searched();
        if lo > hi {
            return Err(bad("hold no whole number"));
        }
        if v.integer && (lo < -9.0e15 || hi > 9.0e15) {
            return Err(bad("exceed the whole numbers a float holds exactly"));
        }
    }
    let probability = |name, value: f64| {
        if (0.0..=1.0).contains(&value) {
            Ok(())
        } else {
            Err(Nsga2Error::Parameter {
                name,
                value,
                allowed: "must be a probability in [0, 1]",
            })
        }
    };
    probability("crossover_probability", settings.crossover_probability)?;
    if let Some(p) = settings.mutation_probability {
        probability("mutation_probability", p)?;
    }
    for (name, value) in [
        ("crossover_eta", settings.crossover_eta),
        ("mutation_eta", settings.mutation_eta),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(Nsga2Error::Parameter {
                name,
                value,
                allowed: "must be a finite number >= 0",
            });
        }
    }
    Ok(())
}

/// Runs NSGA-II on `problem`, calling `progress` after the initial population and after every
/// generation.
pub fn run<P: Problem + ?Sized>(
    problem: &P,
    settings: &Settings,
    mut progress: impl FnMut(Progress),
) -> Result<Outcome, Nsga2Error> {
    let variables = problem.variables();
    let (nv, no, nc) = (variables.len(), problem.objectives(), problem.constraints());
    check(settings, variables, no)?;
    let bounds: Vec<(f64, f64)> = variables.iter().map(Variable::searched).collect();
    let n = settings.population;
    let budget = settings.evaluations;
    let eta_c = settings.crossover_eta;
    let eta_m = settings.mutation_eta;
    let p_mutation = settings.mutation_probability.unwrap_or(1.0 / nv as f64);
    let repair = |x: &mut [f64]| {
        for (v, (var, &(lo, hi))) in x.iter_mut().zip(variables.iter().zip(&bounds)) {
            if var.integer {
                *v = v.round().clamp(lo, hi);
            }
        }
    };

    let mut rng = Random(ChaCha8Rng::seed_from_u64(settings.seed));
    // Room for parents, a full brood and one spare child when the brood is odd.
    let mut pool = Pool::new(2 * n + 1, nv, no, nc);
    let mut next = Pool::new(2 * n + 1, nv, no, nc);
    let mut sorter = Sorter::default();

    let initial = n.min(budget);
    for i in 0..initial {
        for (v, (var, &(lo, hi))) in pool.x[i * nv..(i + 1) * nv]
            .iter_mut()
            .zip(variables.iter().zip(&bounds))
        {
            *v = if var.integer {
                lo + rng.index((hi - lo) as usize + 1) as f64
            } else {
                lo + rng.unit() * (hi - lo)
            };
        }
        pool.evaluate(problem, i);
    }
    pool.len = initial;
    let mut evaluations = initial;
    let mut generations = 0;
    let survive = |pool: &mut Pool, next: &mut Pool, sorter: &mut Sorter| {
        sorter.survive(pool, n.min(pool.len));
        for (slot, (&i, &d)) in sorter
            .selected
            .iter()
            .zip(&sorter.selected_crowd)
            .enumerate()
        {
            next.copy_from(slot, pool, i as usize);
            next.crowd[slot] = d;
        }
        next.len = sorter.selected.len();
        std::mem::swap(pool, next);
    };
    survive(&mut pool, &mut next, &mut sorter);
    progress(Progress {
        evaluations,
        budget,
        generation: 0,
    });

    while evaluations < budget {
        let brood = n.min(budget - evaluations);
        let parents = pool.len;
        for k in (0..brood).step_by(2) {
            let (p1, p2) = (
                tournament(&pool, &mut rng, parents),
                tournament(&pool, &mut rng, parents),
            );
            let (c1, c2) = (parents + k, parents + k + 1);
            pool.x.copy_within(p1 * nv..(p1 + 1) * nv, c1 * nv);
            pool.x.copy_within(p2 * nv..(p2 + 1) * nv, c2 * nv);
            let (head, tail) = pool.x.split_at_mut(c2 * nv);
            let (x1, x2) = (&mut head[c1 * nv..], &mut tail[..nv]);
            if rng.unit() < settings.crossover_probability {
                for v in 0..nv {
                    if rng.unit() < 0.5 {
                        sbx(&mut x1[v], &mut x2[v], bounds[v], eta_c, &mut rng);
                    }
                }
            }
            for x in [&mut *x1, &mut *x2] {
                for v in 0..nv {
                    if rng.unit() < p_mutation {
                        mutate(&mut x[v], bounds[v], eta_m, &mut rng);
                    }
                }
                repair(x);
            }
            pool.evaluate(problem, c1);
            if k + 1 < brood {
                pool.evaluate(problem, c2);
            }
        }
        pool.len = parents + brood;
        evaluations += brood;
        survive(&mut pool, &mut next, &mut sorter);
        generations += 1;
        progress(Progress {
            evaluations,
            budget,
            generation: generations,
        });
    }

    sorter.sort(&pool);
    let mut front: Vec<Solution> = Vec::new();
    if sorter.nfronts > 0 {
        for &i in &sorter.fronts[0] {
            let i = i as usize;
            if pool.cv[i] != 0.0 {
                break;
            }
            let s = pool.solution(i);
            // Equal designs have equal objectives, so they sit together in this order.
            let twin = front
                .iter()
                .rev()
                .take_while(|o| o.objectives == s.objectives)
                .any(|o| o.x == s.x);
            if !twin {
                front.push(s);
            }
        }
    }
    Ok(Outcome {
        population: (0..pool.len).map(|i| pool.solution(i)).collect(),
        front,
        evaluations,
        generations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool_of(points: &[(&[f64], f64)]) -> Pool {
        let no = points[0].0.len();
        let mut p = Pool::new(points.len(), 1, no, 1);
        for (i, (f, cv)) in points.iter().enumerate() {
            p.f[i * no..(i + 1) * no].copy_from_slice(f);
            p.cv[i] = *cv;
        }
        p.len = points.len();
        p
    }

    fn fronts(pool: &Pool) -> Vec<Vec<u32>> {
        let mut s = Sorter::default();
        s.sort(pool);
        s.fronts[..s.nfronts].to_vec()
    }

    #[test]
    fn feasible_beats_infeasible_whatever_the_objectives() {
        // 0 is infeasible but would dominate 1 on objectives; 1 is feasible.
        let pool = pool_of(&[(&[0.0, 0.0], 0.5), (&[5.0, 5.0], 0.0)]);
        assert_eq!(fronts(&pool), vec![vec![1], vec![0]]);
    }

    #[test]
    fn infeasible_ranked_by_total_violation_with_ties_sharing_a_front() {
        let pool = pool_of(&[
            (&[0.0, 0.0], 2.0),
            (&[9.0, 9.0], 0.1),
            (&[1.0, 1.0], 2.0),
            (&[3.0, 3.0], 1.0),
        ]);
        assert_eq!(fronts(&pool), vec![vec![1], vec![3], vec![0, 2]]);
    }

    #[test]
    fn feasible_sorted_into_pareto_fronts() {
        let pool = pool_of(&[
            (&[1.0, 4.0], 0.0),
            (&[2.0, 2.0], 0.0),
            (&[3.0, 3.0], 0.0), // dominated by 1
            (&[4.0, 1.0], 0.0),
            (&[4.0, 4.0], 0.0), // dominated by 2
            (&[2.0, 2.0], 0.0), // duplicate of 1: same front
        ]);
        assert_eq!(fronts(&pool), vec![vec![0, 1, 5, 3], vec![2], vec![4]]);
    }

    #[test]
    fn three_objective_sort_checks_every_member() {
        let pool = pool_of(&[
            (&[1.0, 5.0, 5.0], 0.0),
            (&[5.0, 1.0, 5.0], 0.0),
            (&[5.0, 5.0, 1.0], 0.0),
            (&[6.0, 2.0, 6.0], 0.0), // dominated by 1 only
        ]);
        assert_eq!(fronts(&pool), vec![vec![0, 1, 2], vec![3]]);
    }

    #[test]
    fn tournament_applies_constrained_domination() {
        // 0 feasible, 1 infeasible (small), 2 infeasible (large), 3 feasible but dominated by 0,
        // 4 feasible, not dominated by 0, least crowded.
        let mut pool = pool_of(&[
            (&[1.0, 1.0], 0.0),
            (&[0.0, 0.0], 0.1),
            (&[0.0, 0.0], 3.0),
            (&[2.0, 2.0], 0.0),
            (&[0.5, 3.0], 0.0),
        ]);
        pool.crowd[3] = f64::INFINITY; // crowding must not override domination
        pool.crowd[4] = 2.0;
        pool.crowd[0] = 1.0;
        assert_eq!(compare(&pool, 0, 1), Ordering::Less); // feasible beats infeasible
        assert_eq!(compare(&pool, 2, 1), Ordering::Greater); // smaller violation wins
        assert_eq!(compare(&pool, 3, 0), Ordering::Greater); // domination beats crowding
        assert_eq!(compare(&pool, 4, 0), Ordering::Less); // non-dominated: crowding decides
        assert_eq!(compare(&pool, 3, 4), Ordering::Less); // neither dominates: 3 is less crowded
        assert_eq!(compare(&pool, 1, 1), Ordering::Equal);
        // The tournament returns the winner of the pair it drew: with 25 equally likely ordered
        // pairs, i wins with probability (1 + 2·#beaten(i))/25. 0 beats 1, 2, 3; 1 beats 2;
        // 3 beats 1, 2, 4 (crowding); 4 beats 0, 1, 2.
        let mut rng = Random(ChaCha8Rng::seed_from_u64(7));
        let mut wins = [0usize; 5];
        let draws = 5000;
        for _ in 0..draws {
            wins[tournament(&pool, &mut rng, 5)] += 1;
        }
        for (i, beaten) in [3usize, 1, 0, 3, 3].into_iter().enumerate() {
            let expected = draws as f64 * (1 + 2 * beaten) as f64 / 25.0;
            // Four standard deviations.
            let sd = (expected * (1.0 - expected / draws as f64)).sqrt();
            assert!((wins[i] as f64 - expected).abs() < 4.0 * sd, "{wins:?}");
        }
    }

    #[test]
    fn survival_keeps_feasible_over_infeasible_and_extremes_of_the_last_front() {
        let pool = pool_of(&[
            (&[0.0, 0.0], 1.0),
            (&[1.0, 5.0], 0.0),
            (&[2.0, 4.0], 0.0),
            (&[2.1, 3.9], 0.0),
            (&[5.0, 1.0], 0.0),
            (&[9.0, 9.0], 0.0),
        ]);
        let mut s = Sorter::default();
        s.survive(&pool, 3);
        let mut kept = s.selected.clone();
        kept.sort_unstable();
        // The infeasible one and the dominated one go; of the crowded pair one goes.
        assert_eq!(kept.len(), 3);
        assert!(kept.contains(&1) && kept.contains(&4));
        assert!(!kept.contains(&0) && !kept.contains(&5));
        s.survive(&pool, 5);
        assert!(s.selected.contains(&5) && !s.selected.contains(&0));
        s.survive(&pool, 6);
        assert!(s.selected.contains(&0));
    }

    #[test]
    fn duplicates_are_thinned_first() {
        let pool = pool_of(&[
            (&[0.0, 4.0], 0.0),
            (&[1.0, 3.0], 0.0),
            (&[2.0, 2.0], 0.0),
            (&[2.0, 2.0], 0.0),
            (&[4.0, 0.0], 0.0),
        ]);
        let mut s = Sorter::default();
        s.survive(&pool, 4);
        assert_eq!(s.selected, vec![0, 1, 2, 4]);
    }

    /// Thinning from scratch: recompute every crowding distance over the members left, drop the
    /// smallest (ties: first position), repeat. The ranges stay those of the whole front.
    fn thin_naively(pool: &Pool, front: &[u32], remove: usize) -> Vec<u32> {
        let (n, m) = (front.len(), pool.no);
        let f = |p: usize, j: usize| pool.f(front[p] as usize)[j];
        let ranges: Vec<f64> = (0..m)
            .map(|j| {
                let v: Vec<f64> = (0..n).map(|p| f(p, j)).collect();
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().copied().fold(f64::INFINITY, f64::min)
            })
            .collect();
        let mut alive: Vec<usize> = (0..n).collect();
        for _ in 0..remove {
            let mut dist = vec![0.0; n];
            for &p in &alive {
                let mut d = 0.0;
                for (j, &range) in ranges.iter().enumerate() {
                    if range <= 0.0 {
                        continue;
                    }
                    let mut order = alive.clone();
                    order.sort_by(|&a, &b| f(a, j).total_cmp(&f(b, j)).then(a.cmp(&b)));
                    let r = order.iter().position(|&q| q == p).unwrap();
                    if r == 0 || r + 1 == order.len() {
                        d = f64::INFINITY;
                        break;
                    }
                    d += (f(order[r + 1], j) - f(order[r - 1], j)) / range;
                }
                dist[p] = d;
            }
            let worst = *alive
                .iter()
                .min_by(|&&a, &&b| dist[a].total_cmp(&dist[b]).then(a.cmp(&b)))
                .unwrap();
            alive.retain(|&p| p != worst);
        }
        alive.iter().map(|&p| front[p]).collect()
    }

    #[test]
    fn incremental_thinning_matches_thinning_from_scratch() {
        let mut rng = Random(ChaCha8Rng::seed_from_u64(5));
        for (m, n, remove) in [
            (2usize, 40usize, 20usize),
            (3, 30, 12),
            (3, 12, 9),
            (4, 25, 10),
        ] {
            // Points on the simplex x1 + … + xm = 1: mutually non-dominated.
            let mut pts: Vec<Vec<f64>> = Vec::new();
            for _ in 0..n {
                let mut v: Vec<f64> = (0..m).map(|_| -rng.unit().max(1e-12).ln()).collect();
                let sum: f64 = v.iter().sum();
                v.iter_mut().for_each(|x| *x /= sum);
                pts.push(v);
            }
            let refs: Vec<(&[f64], f64)> = pts.iter().map(|v| (v.as_slice(), 0.0)).collect();
            let pool = pool_of(&refs);
            let mut s = Sorter::default();
            s.sort(&pool);
            assert_eq!(s.nfronts, 1);
            let front = s.fronts[0].clone();
            s.selected.clear();
            s.selected_crowd.clear();
            s.select_front(&pool, &front, remove);
            assert_eq!(s.selected, thin_naively(&pool, &front, remove), "m = {m}");
        }
    }

    /// A small constrained problem (Deb's CONSTR): x1 in [0.1, 1], x2 in [0, 5].
    struct Constr;
    impl Problem for Constr {
        fn variables(&self) -> &[Variable] {
            const V: [Variable; 2] = [
                Variable {
                    lower: 0.1,
                    upper: 1.0,
                    integer: false,
                },
                Variable {
                    lower: 0.0,
                    upper: 5.0,
                    integer: false,
                },
            ];
            &V
        }
        fn objectives(&self) -> usize {
            2
        }
        fn constraints(&self) -> usize {
            2
        }
        fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
            f[0] = x[0];
            f[1] = (1.0 + x[1]) / x[0];
            g[0] = (6.0 - (x[1] + 9.0 * x[0])).max(0.0);
            g[1] = (1.0 + x[1] - 9.0 * x[0]).max(0.0);
        }
    }

    #[test]
    fn solves_constr_feasibly_and_deterministically() {
        let s = Settings::new(40, 4000, 3);
        let a = run(&Constr, &s, |_| {}).unwrap();
        let b = run(&Constr, &s, |_| {}).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.evaluations, 4000);
        assert!(a.front.len() >= 30);
        for p in &a.front {
            assert!(p.feasible());
            // CONSTR's front: f2 = (1 + max(0, 6 − 9·f1)) / f1; every point on or near it.
            let x1 = p.objectives[0];
            let lower = (1.0 + (6.0 - 9.0 * x1).max(0.0)) / x1;
            assert!(p.objectives[1] >= lower - 1e-9);
            assert!(p.objectives[1] <= lower * 1.05 + 0.05, "{p:?}");
        }
    }

    struct IntegerOnly;
    impl Problem for IntegerOnly {
        fn variables(&self) -> &[Variable] {
            const V: [Variable; 2] = [
                Variable {
                    lower: -2.5,
                    upper: 7.5,
                    integer: true,
                },
                Variable {
                    lower: 0.0,
                    upper: 1.0,
                    integer: false,
                },
            ];
            &V
        }
        fn objectives(&self) -> usize {
            2
        }
        fn constraints(&self) -> usize {
            0
        }
        fn evaluate(&self, x: &[f64], f: &mut [f64], _g: &mut [f64]) {
            assert_eq!(x[0].fract(), 0.0, "fractional integer variable {}", x[0]);
            f[0] = x[0] + x[1];
            f[1] = -x[0] + x[1] * x[1];
        }
    }

    #[test]
    fn integer_variables_are_whole_everywhere() {
        let out = run(&IntegerOnly, &Settings::new(10, 1001, 9), |_| {}).unwrap();
        assert_eq!(out.evaluations, 1001);
        for s in out.population.iter().chain(&out.front) {
            assert_eq!(s.x[0].fract(), 0.0);
            assert!((-2.0..=7.0).contains(&s.x[0]));
        }
    }

    #[test]
    fn budget_counts_every_evaluation() {
        use std::cell::Cell;
        struct Counting(Cell<usize>);
        impl Problem for Counting {
            fn variables(&self) -> &[Variable] {
                const V: [Variable; 1] = [Variable {
                    lower: 0.0,
                    upper: 1.0,
                    integer: false,
                }];
                &V
            }
            fn objectives(&self) -> usize {
                2
            }
            fn constraints(&self) -> usize {
                0
            }
            fn evaluate(&self, x: &[f64], f: &mut [f64], _g: &mut [f64]) {
                self.0.set(self.0.get() + 1);
                f[0] = x[0];
                f[1] = 1.0 - x[0];
            }
        }
        for (pop, budget) in [(4, 1), (4, 3), (5, 17), (10, 100), (7, 8)] {
            let p = Counting(Cell::new(0));
            let mut last = 0;
            let out = run(&p, &Settings::new(pop, budget, 1), |g| last = g.evaluations).unwrap();
            assert_eq!(p.0.get(), budget);
            assert_eq!(out.evaluations, budget);
            assert_eq!(last, budget);
            assert!(out.population.len() <= pop);
        }
    }

    #[test]
    fn bad_settings_and_bounds_are_refused() {
        assert_eq!(
            run(&Constr, &Settings::new(3, 10, 1), |_| {}),
            Err(Nsga2Error::Population(3))
        );
        assert_eq!(
            run(&Constr, &Settings::new(4, 0, 1), |_| {}),
            Err(Nsga2Error::Evaluations)
        );
        let vars = [Variable::real(2.0, 1.0)];
        assert!(matches!(
            check(&Settings::new(4, 4, 1), &vars, 2),
            Err(Nsga2Error::Bounds { index: 0, .. })
        ));
        let vars = [Variable::integer(1.2, 1.8)];
        let e = check(&Settings::new(4, 4, 1), &vars, 2).unwrap_err();
        assert!(e.to_string().contains("no whole number"), "{e}");
        let vars = [Variable::real(0.0, f64::INFINITY)];
        assert!(check(&Settings::new(4, 4, 1), &vars, 2).is_err());
    }

    #[test]
    fn different_seeds_give_different_runs() {
        let a = run(&Constr, &Settings::new(20, 400, 1), |_| {}).unwrap();
        let b = run(&Constr, &Settings::new(20, 400, 2), |_| {}).unwrap();
        assert_ne!(a.front, b.front);
    }
}
