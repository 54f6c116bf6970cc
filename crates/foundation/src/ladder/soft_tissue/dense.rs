//! [`DenseContact`]: `min ½ xᵀKx − bᵀx` over `x ≥ 0` for a dense symmetric positive definite
//! `K`, solved exactly by block principal pivoting (Júdice & Pires, *Comput. Oper. Res.* 21
//! (1994) 587–596), with Murty's single-pivot rule as the backup that makes it finite.
//!
//! # Method
//!
//! The LCP `λ = Kx − b`, `x ≥ 0`, `λ ≥ 0`, `xᵀλ = 0`. A split of the nodes into `F` (free:
//! `λ_F = 0`) and `G` (`x_G = 0`) fixes `x_F = K_FF⁻¹ b_F` (Cholesky) and `λ_G = K_GF x_F − b_G`.
//! The infeasible nodes `V = {i ∈ F: x_i < 0} ∪ {i ∈ G: λ_i < 0}` change sides, all at once
//! while their count falls (or for three tries after it stops falling), else only the last
//! of them (Murty); `V = ∅` is the solution. Warm-started from the last solve's `F`; a solve
//! whose `F` is the last one's reuses its factorisation, and the tangents
//! `K_FF dx_F = r_F` reuse it too.
//!
//! `K` positive definite makes the LCP's solution unique and the method finite; a budget
//! bounds it all the same, and the status says which way it ended.

use crate::SolveStatus;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::{factor, solve};
use faer::{Mat, Par};

/// Tries of a full exchange after the infeasible count stopped falling.
const FULL_EXCHANGE_TRIES: usize = 3;

/// How a [`DenseContact::solve`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DenseReport {
    /// Converged, or the budget ran out (the last iterate, clipped to `x ≥ 0`).
    pub status: SolveStatus,
    /// Pivoting passes (one Cholesky each, unless the set repeated the last one's).
    pub iterations: usize,
    /// `max(max_F |λ|, max_G (−λ)⁺)` over the scale given to the solve.
    pub residual: f64,
}

/// A dense contact LCP with its last split and factorisation (module docs).
pub(crate) struct DenseContact {
    n: usize,
    k: Vec<f64>,
    /// The last solve's free set.
    free: Vec<bool>,
    /// The factorised free set: its nodes and `L` (lower).
    factored: Option<(Vec<usize>, Mat<f64>)>,
    /// `λ = K x − b` of the last pass.
    lambda: Vec<f64>,
}

impl DenseContact {
    /// The problem with `k` (row-major `n × n`, symmetric positive definite).
    pub(crate) fn new(n: usize, k: Vec<f64>) -> Self {
        Self {
            n,
            k,
            free: vec![false; n],
            factored: None,
            lambda: vec![0.0; n],
        }
    }

    /// Change `K` in place by `change` (it must stay symmetric positive definite); the
    /// factorisation is dropped, the warm-start split kept.
    pub(crate) fn update_matrix(&mut self, change: impl FnOnce(&mut [f64])) {
        change(&mut self.k);
        self.factored = None;
    }

    /// `λ = K x − b` for `x` nonzero only on the nodes `idx` (values `xf`), into `self.lambda`:
    /// `Σ_j x_j K_j·` over those rows of `K` (symmetric), `|F| n` multiply-adds on contiguous rows.
    fn gaps(&mut self, idx: &[usize], xf: &[f64], b: &[f64]) {
        let n = self.n;
        self.lambda.clear();
        self.lambda.extend(b.iter().map(|v| -v));
        for (&j, &xj) in idx.iter().zip(xf) {
            if xj == 0.0 {
                continue;
            }
            let row = &self.k[j * n..(j + 1) * n];
            for (l, k) in self.lambda.iter_mut().zip(row) {
                *l += xj * k;
            }
        }
    }

    /// Factorise `K_FF` for the free nodes `idx` (kept when it is the factored set already);
    /// false when `K_FF` is not numerically positive definite.
    fn factorise(&mut self, idx: &[usize]) -> bool {
        if self.factored.as_ref().is_some_and(|(f, _)| f == idx) {
            return true;
        }
        let m = idx.len();
        let mut l = Mat::from_fn(m, m, |r, c| self.k[idx[r] * self.n + idx[c]]);
        let mut buf = MemBuffer::new(factor::cholesky_in_place_scratch::<f64>(
            m,
            Par::Seq,
            Default::default(),
        ));
        let ok = factor::cholesky_in_place(
            l.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .is_ok();
        self.factored = ok.then(|| (idx.to_vec(), l));
        ok
    }

    /// `K_FF⁻¹ r_F` on the factored set, in place on `r` (indexed by the set's order).
    fn back_solve(&self, r: &mut [f64]) {
        let Some((_, l)) = &self.factored else {
            return;
        };
        let mut rhs = Mat::from_fn(r.len(), 1, |i, _| r[i]);
        cholesky_solve(l, &mut rhs);
        for (i, v) in r.iter_mut().enumerate() {
            *v = rhs[(i, 0)];
        }
    }

    /// `x` for `b` (module docs) within `max_iterations` passes; `scale` turns the residual
    /// into a relative one (per node: `λ_i / scale_i`).
    pub(crate) fn solve(
        &mut self,
        b: &[f64],
        scale: &[f64],
        max_iterations: usize,
        x: &mut [f64],
    ) -> DenseReport {
        let n = self.n;
        // b's largest entry sets the scale of what rounding can make of a zero
        let b_max = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let x_max = b_max
            / (0..n)
                .map(|i| self.k[i * n + i])
                .fold(f64::INFINITY, f64::min);
        let (tol_x, tol_gap) = (1e-12 * x_max, 1e-12 * b_max);
        if !self.free.iter().any(|&f| f) {
            for (f, &bi) in self.free.iter_mut().zip(b) {
                *f = bi > 0.0;
            }
        }
        let (mut best, mut tries) = (usize::MAX, FULL_EXCHANGE_TRIES);
        for it in 1..=max_iterations {
            let idx: Vec<usize> = (0..n).filter(|&i| self.free[i]).collect();
            if !self.factorise(&idx) {
                // rounding made K_FF indefinite (never for a positive definite K): stop
                return self.stopped(b, scale, x, it, SolveStatus::MaxIterations);
            }
            let mut xf: Vec<f64> = idx.iter().map(|&i| b[i]).collect();
            self.back_solve(&mut xf);
            x.iter_mut().for_each(|v| *v = 0.0);
            for (&i, &v) in idx.iter().zip(&xf) {
                x[i] = v;
            }
            self.gaps(&idx, &xf, b);
            let mut bad = Vec::new();
            for i in 0..n {
                let infeasible = if self.free[i] {
                    x[i] < -tol_x
                } else {
                    self.lambda[i] < -tol_gap
                };
                if infeasible {
                    bad.push(i);
                }
            }
            if bad.is_empty() {
                return self.stopped(b, scale, x, it, SolveStatus::Converged);
            }
            let exchange_all = if bad.len() < best {
                best = bad.len();
                tries = FULL_EXCHANGE_TRIES;
                true
            } else if tries > 0 {
                tries -= 1;
                true
            } else {
                false
            };
            if exchange_all {
                for &i in &bad {
                    self.free[i] = !self.free[i];
                }
            } else if let Some(&i) = bad.last() {
                self.free[i] = !self.free[i];
            }
        }
        self.stopped(b, scale, x, max_iterations, SolveStatus::MaxIterations)
    }

    /// Clip, measure and report.
    fn stopped(
        &mut self,
        b: &[f64],
        scale: &[f64],
        x: &mut [f64],
        iterations: usize,
        status: SolveStatus,
    ) -> DenseReport {
        // a converged pass's λ is that of x already (nothing to clip beyond rounding); else
        // recompute it for the clipped iterate
        if status != SolveStatus::Converged || x.iter().any(|&v| v < 0.0) {
            x.iter_mut().for_each(|v| *v = v.max(0.0));
            let idx: Vec<usize> = (0..self.n).filter(|&i| x[i] > 0.0).collect();
            let xf: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
            self.gaps(&idx, &xf, b);
        }
        let mut residual: f64 = 0.0;
        for i in 0..self.n {
            let l = self.lambda[i] / scale[i];
            let r = if x[i] > 0.0 { l.abs() } else { (-l).max(0.0) };
            residual = residual.max(r);
        }
        for (f, &v) in self.free.iter_mut().zip(x.iter()) {
            *f = v > 0.0;
        }
        DenseReport {
            status,
            iterations,
            residual,
        }
    }

    /// The tangents on the last solve's free set, one per right-hand side in `rs` (one blocked
    /// solve): `dx_F = K_FF⁻¹ r_F`, `dx = 0` elsewhere.
    pub(crate) fn tangents(&mut self, rs: &[Vec<f64>], dxs: &mut [Vec<f64>]) {
        dxs.iter_mut()
            .for_each(|d| d.iter_mut().for_each(|v| *v = 0.0));
        let idx: Vec<usize> = (0..self.n).filter(|&i| self.free[i]).collect();
        if idx.is_empty() || rs.is_empty() || !self.factorise(&idx) {
            return;
        }
        let Some((_, l)) = &self.factored else {
            return;
        };
        let mut rhs = Mat::from_fn(idx.len(), rs.len(), |i, c| rs[c][idx[i]]);
        cholesky_solve(l, &mut rhs);
        for (c, dx) in dxs.iter_mut().enumerate() {
            for (i, &node) in idx.iter().enumerate() {
                dx[node] = rhs[(i, c)];
            }
        }
    }
}

/// `rhs ← (L Lᵀ)⁻¹ rhs` for the Cholesky factor `l` (every column at once).
fn cholesky_solve(l: &Mat<f64>, rhs: &mut Mat<f64>) {
    let (m, k) = (rhs.nrows(), rhs.ncols());
    solve::solve_in_place(
        l.as_ref(),
        rhs.as_mut(),
        Par::Seq,
        MemStack::new(&mut MemBuffer::new(solve::solve_in_place_scratch::<f64>(
            m,
            k,
            Par::Seq,
        ))),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small SPD matrix with positive entries (a compliance's pattern).
    fn compliance(n: usize) -> Vec<f64> {
        let mut k = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                k[i * n + j] = 1.0 / (1.0 + (i as f64 - j as f64).abs());
            }
            k[i * n + i] += 0.5;
        }
        k
    }

    #[test]
    fn the_solution_satisfies_the_complementarity_conditions() {
        let n = 40;
        let k = compliance(n);
        // a curved overlap: positive in the middle, negative at the ends
        let b: Vec<f64> = (0..n)
            .map(|i| 1.0 - ((i as f64 - 19.5) / 12.0).powi(2))
            .collect();
        let mut dc = DenseContact::new(n, k.clone());
        let mut x = vec![0.0; n];
        let r = dc.solve(&b, &vec![1.0; n], 100, &mut x);
        assert_eq!(r.status, SolveStatus::Converged);
        assert!(r.residual < 1e-10, "{r:?}");
        for i in 0..n {
            let l: f64 = (0..n).map(|j| k[i * n + j] * x[j]).sum::<f64>() - b[i];
            assert!(
                x[i] >= 0.0 && l > -1e-10 && (x[i] * l).abs() < 1e-10,
                "{i}: {} {l}",
                x[i]
            );
        }
        assert!(x.iter().any(|&v| v > 0.0) && x.iter().any(|&v| v == 0.0));
        // a warm start from the solution is one pass with the same factorisation
        let again = dc.solve(&b, &vec![1.0; n], 100, &mut x);
        assert_eq!(again.iterations, 1);
    }

    #[test]
    fn the_tangent_is_the_derivative_on_a_fixed_set() {
        let n = 30;
        let k = compliance(n);
        let b: Vec<f64> = (0..n)
            .map(|i| 1.0 - ((i as f64 - 14.5) / 9.0).powi(2))
            .collect();
        let v: Vec<f64> = (0..n).map(|i| 0.3 + 0.01 * i as f64).collect();
        let mut dc = DenseContact::new(n, k.clone());
        let (mut x0, mut x1) = (vec![0.0; n], vec![0.0; n]);
        dc.solve(&b, &vec![1.0; n], 100, &mut x0);
        let mut dxs = vec![vec![0.0; n]];
        dc.tangents(std::slice::from_ref(&v), &mut dxs);
        let dx = &dxs[0];
        let h = 1e-6;
        let bh: Vec<f64> = b.iter().zip(&v).map(|(a, c)| a + h * c).collect();
        let mut other = DenseContact::new(n, k);
        other.solve(&bh, &vec![1.0; n], 100, &mut x1);
        for i in 0..n {
            let fd = (x1[i] - x0[i]) / h;
            assert!(
                (fd - dx[i]).abs() < 1e-5 * (1.0 + dx[i].abs()),
                "{i}: {fd} {}",
                dx[i]
            );
        }
    }
}
