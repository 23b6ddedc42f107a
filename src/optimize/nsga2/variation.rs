//! Variation: binary tournament under constrained domination, simulated binary crossover
//! (SBX, Deb & Agrawal 1995) and polynomial mutation in their bounded forms, on random numbers
//! built from raw `u64`s and powers from `libm`, so a seed gives the same run everywhere.

use std::cmp::Ordering;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::pool::Pool;
use super::sort::dominates;

/// The generator's uniform numbers and indices, built from raw `u64`s so that they do not
/// depend on any crate's sampling algorithm.
pub(super) struct Random(pub(super) ChaCha8Rng);

impl Random {
    /// Uniform in [0, 1) with 53 random bits.
    #[inline]
    pub(super) fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n (multiply-shift; the bias is below 2⁻⁵⁰ for any population).
    #[inline]
    pub(super) fn index(&mut self, n: usize) -> usize {
        ((u128::from(self.0.next_u64()) * n as u128) >> 64) as usize
    }
}

/// Deb's crowded comparison under constrained domination: `Less` when `a` is better. Of two
/// infeasible (or one infeasible) solutions the smaller total violation wins; of two feasible
/// ones the dominating one, else the one with the larger crowding distance.
pub(super) fn compare(pool: &Pool, a: usize, b: usize) -> Ordering {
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
pub(super) fn tournament(pool: &Pool, rng: &mut Random, n: usize) -> usize {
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
pub(super) fn pow_whole(x: f64, mut n: u32) -> f64 {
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
pub(super) fn power(x: f64, e: f64) -> f64 {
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
pub(super) fn root(x: f64, n: f64) -> f64 {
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
pub(super) fn sbx_beta(r: f64, alpha: f64, eta: f64) -> f64 {
    let base = if r <= 1.0 / alpha {
        r * alpha
    } else {
        1.0 / (2.0 - r * alpha)
    };
    root(base, eta + 1.0)
}

/// Bounded SBX on one variable of two children (in place).
pub(super) fn sbx(a: &mut f64, b: &mut f64, (lo, hi): (f64, f64), eta: f64, rng: &mut Random) {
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
pub(super) fn mutate(y: &mut f64, (lo, hi): (f64, f64), eta: f64, rng: &mut Random) {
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
