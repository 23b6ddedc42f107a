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

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod pool;
mod sort;
mod variation;

use pool::Pool;
use sort::Sorter;
use variation::{Random, mutate, sbx, tournament};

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

/// Smallest population accepted: the one range of [`crate::mission::validate::POPULATION`],
/// which the mission file and `--population` are checked against too.
pub const MIN_POPULATION: usize = crate::mission::validate::POPULATION.0;
/// Largest population accepted (two generations of it must fit in memory and in `u32`
/// indices); see [`MIN_POPULATION`].
pub const MAX_POPULATION: usize = crate::mission::validate::POPULATION.1;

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
    use std::cmp::Ordering;

    use super::variation::compare;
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
        // One population limit: what a mission file may ask for is what the optimiser runs.
        let (_, most) = crate::mission::validate::POPULATION;
        assert!(check(&Settings::new(most, 10, 1), &[Variable::real(0.0, 1.0)], 2).is_ok());
        assert_eq!(
            check(
                &Settings::new(most + 1, 10, 1),
                &[Variable::real(0.0, 1.0)],
                2
            ),
            Err(Nsga2Error::Population(most + 1))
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
