//! The population in flat arrays: decision variables, objectives, violations, crowding.

use super::{Problem, Solution};

/// A population in flat arrays: individual `i` owns `x[i*nv..]`, `f[i*no..]`, `g[i*nc..]`.
pub(super) struct Pool {
    pub(super) nv: usize,
    pub(super) no: usize,
    pub(super) nc: usize,
    pub(super) x: Vec<f64>,
    pub(super) f: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) cv: Vec<f64>,
    pub(super) crowd: Vec<f64>,
    pub(super) len: usize,
}

impl Pool {
    pub(super) fn new(capacity: usize, nv: usize, no: usize, nc: usize) -> Self {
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
    pub(super) fn f(&self, i: usize) -> &[f64] {
        &self.f[i * self.no..(i + 1) * self.no]
    }

    /// Copies individual `i` of `src` into slot `dst`.
    pub(super) fn copy_from(&mut self, dst: usize, src: &Pool, i: usize) {
        let (nv, no, nc) = (self.nv, self.no, self.nc);
        self.x[dst * nv..(dst + 1) * nv].copy_from_slice(&src.x[i * nv..(i + 1) * nv]);
        self.f[dst * no..(dst + 1) * no].copy_from_slice(&src.f[i * no..(i + 1) * no]);
        self.g[dst * nc..(dst + 1) * nc].copy_from_slice(&src.g[i * nc..(i + 1) * nc]);
        self.cv[dst] = src.cv[i];
    }

    /// Evaluates slot `i` and sets its total violation.
    pub(super) fn evaluate<P: Problem + ?Sized>(&mut self, problem: &P, i: usize) {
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

    pub(super) fn solution(&self, i: usize) -> Solution {
        let (nv, no, nc) = (self.nv, self.no, self.nc);
        Solution {
            x: self.x[i * nv..(i + 1) * nv].to_vec(),
            objectives: self.f[i * no..(i + 1) * no].to_vec(),
            violations: self.g[i * nc..(i + 1) * nc].to_vec(),
            total_violation: self.cv[i],
        }
    }
}
