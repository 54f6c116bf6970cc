//! The skin compliance moved onto a cuff's cells, and interpolated between the sampled axial
//! wavenumbers.
//!
//! # Cells
//!
//! Each cell column `c` (one per arc position of a cuff grid) covers the skin's polar-angle
//! interval `[θ_lo, θ_hi]`; its force acts along the cuff's normal, at angle `β_c` to the
//! skin's, and its overlap is measured along that normal, so (module docs of [`crate::skin`])
//!
//! ```text
//!     G_cd(k) = cos β_c cos β_d Σ_ij (t_ic/ℓ_c) H_ij(k) (t_jd/ℓ_d)       [m per N/m]
//! ```
//!
//! (the tangential part of an oblique force is dropped: second order in `β`, and `β` is
//! largest at a contact's edges, where the pressure vanishes).
//!
//! # Wavenumbers
//!
//! `H(k)` is smooth in `k`; it is sampled at `k_j` equally spaced in `s = ln(1 + k ℓ)` (`ℓ` a
//! length of the section, its skin radius), and `G(k)` between samples is the cubic Lagrange
//! interpolant in `s` through the four nearest samples.

use crate::error::{invalid, TissueError};
use crate::skin::{SkinCompliance, SkinHats};

/// A cell column's place on the skin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkinCell {
    /// Start of its polar-angle interval on the skin \[rad\] (same branch as the hats').
    pub theta_lo_rad: f64,
    /// End of the interval \[rad\], `> theta_lo_rad`.
    pub theta_hi_rad: f64,
    /// `cos β`, the cosine of the angle between the cuff's normal and the skin's.
    pub cos_beta: f64,
}

/// `G(k)` on a cuff's cell columns at the sampled wavenumbers (module docs).
#[derive(Debug, Clone)]
pub struct CellCompliance {
    /// The sampled wavenumbers \[1/m\].
    pub wavenumbers_per_m: Vec<f64>,
    /// The interpolation variable `s_j = ln(1 + k_j ℓ)`.
    s: Vec<f64>,
    /// `ℓ` \[m\].
    length_m: f64,
    /// Cell columns.
    pub n: usize,
    /// `G(k_j)` row-major `n × n` \[m per N/m\].
    pub matrices: Vec<Vec<f64>>,
}

/// `n` wavenumbers from 0 to `k_max` equally spaced in `ln(1 + k ℓ)`.
pub fn wavenumber_samples(length_m: f64, k_max_per_m: f64, n: usize) -> Vec<f64> {
    let s_max = (1.0 + k_max_per_m * length_m).ln();
    (0..n)
        .map(|j| ((s_max * j as f64 / (n - 1).max(1) as f64).exp() - 1.0) / length_m)
        .collect()
}

/// The first axial bins of a period `L` sampled exactly by [`wavenumber_samples_on_bins`]:
/// where a thick, near-incompressible tissue's compliance changes fastest (`kR` ≲ 2).
pub const EXACT_BINS: usize = 4;

/// `n` wavenumbers for a grid of axial period `period_m`: its first [`EXACT_BINS`] bins
/// `2πm/L` exactly (there `G(k)` is no interpolation at all), then `n − EXACT_BINS` equally
/// spaced in `ln(1 + k ℓ)` from the next bin to `k_max`.
pub fn wavenumber_samples_on_bins(
    period_m: f64,
    length_m: f64,
    k_max_per_m: f64,
    n: usize,
) -> Vec<f64> {
    let bin = |m: usize| std::f64::consts::TAU * m as f64 / period_m;
    let exact = EXACT_BINS.min(n.saturating_sub(2));
    let mut ks: Vec<f64> = (0..exact).map(bin).collect();
    let (s0, s1) = (
        (1.0 + bin(exact) * length_m).ln(),
        (1.0 + k_max_per_m.max(bin(exact)) * length_m).ln(),
    );
    let rest = n - exact;
    ks.extend((0..rest).map(|j| {
        let s = s0 + (s1 - s0) * j as f64 / (rest - 1).max(1) as f64;
        (s.exp() - 1.0) / length_m
    }));
    ks
}

/// The interval each of a row of points `x` (at least two, monotone either way) stands for:
/// between the midpoints to its neighbours, the ends extended by half a step; `(lo, hi)` with
/// `lo < hi` whichever way the row runs.
pub fn midpoint_intervals(x: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let prev = if i == 0 { 2.0 * x[0] - x[1] } else { x[i - 1] };
            let next = if i + 1 == n {
                2.0 * x[n - 1] - x[n - 2]
            } else {
                x[i + 1]
            };
            let (a, b) = (0.5 * (prev + x[i]), 0.5 * (x[i] + next));
            (a.min(b), a.max(b))
        })
        .collect()
}

/// The fraction of `[a, b]` inside `[lo, hi]`.
fn covered(a: f64, b: f64, lo: f64, hi: f64) -> f64 {
    ((b.min(hi) - a.max(lo)).max(0.0)) / (b - a)
}

/// Each cell's weights on the window of hats `used` (indices into `hats`, in order round the
/// skin), `t_jc cos β_c / ℓ_c` (module docs), sparse: `(position in `used`, weight)`. The
/// cells' angles are on the branch of the first hat used, every cell within their span.
pub fn transfer(
    used: &[usize],
    hats: &SkinHats,
    cells: &[SkinCell],
) -> Result<Vec<Vec<(usize, f64)>>, TissueError> {
    let m = used.len();
    // dual intervals of the hats used, by angle
    // the hats' angles in their order, unwrapped (the run may pass the first hat)
    let mut ang: Vec<f64> = used.iter().map(|&h| hats.angles_rad[h]).collect();
    for j in 1..m {
        while ang[j] <= ang[j - 1] {
            ang[j] += std::f64::consts::TAU;
        }
    }
    let duals = midpoint_intervals(&ang);
    let dual = |j: usize| duals[j];
    let (span_lo, span_hi) = (dual(0).0, dual(m - 1).1);
    let mut t = vec![vec![0.0; m]; cells.len()]; // t[c][j] / ℓ_c
    for (c, cell) in cells.iter().enumerate() {
        if !(cell.theta_lo_rad >= span_lo
            && cell.theta_hi_rad <= span_hi
            && cell.theta_hi_rad > cell.theta_lo_rad)
        {
            return Err(invalid(
                "cell angle",
                cell.theta_lo_rad,
                &format!("within the skin hats' span [{span_lo}, {span_hi}] rad"),
            ));
        }
        let mut ell = 0.0;
        for (j, tj) in t[c].iter_mut().enumerate() {
            let (lo, hi) = dual(j);
            let f = covered(lo, hi, cell.theta_lo_rad, cell.theta_hi_rad);
            *tj = f;
            ell += f * hats.weights_m[used[j]];
        }
        for v in t[c].iter_mut() {
            *v *= cell.cos_beta / ell;
        }
    }
    Ok(t.iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(j, v)| (j, *v))
                .collect()
        })
        .collect())
}

impl SkinCompliance {
    /// Each cell's weights on the hats used, `t_jc cos β_c / ℓ_c` (module docs), sparse:
    /// `(position in the hats used, weight)`; the cells as for [`SkinCompliance::on_cells`].
    pub fn transfer(
        &self,
        hats: &SkinHats,
        cells: &[SkinCell],
    ) -> Result<Vec<Vec<(usize, f64)>>, TissueError> {
        transfer(&self.hats, hats, cells)
    }

    /// `G(k_j)` on `cells` (module docs); `hats` the section's [`SkinHats`], `length_m` the
    /// interpolation length `ℓ`. The cells' angles are on the branch of the first hat used
    /// (the hats' angles unwrapped from it), and every cell must lie within their span.
    pub fn on_cells(
        &self,
        hats: &SkinHats,
        cells: &[SkinCell],
        length_m: f64,
    ) -> Result<CellCompliance, TissueError> {
        let m = self.hats.len();
        let rows = self.transfer(hats, cells)?;
        let n = cells.len();
        let matrices = self
            .matrices
            .iter()
            .map(|h| {
                // G = T H Tᵀ with T sparse in j (a cell meets a few hats)
                let mut g = vec![0.0; n * n];
                for c in 0..n {
                    for d in 0..=c {
                        let mut s = 0.0;
                        for &(i, ti) in &rows[c] {
                            for &(j, tj) in &rows[d] {
                                s += ti * h[i * m + j] * tj;
                            }
                        }
                        g[c * n + d] = s;
                        g[d * n + c] = s;
                    }
                }
                g
            })
            .collect();
        Ok(CellCompliance {
            wavenumbers_per_m: self.wavenumbers_per_m.clone(),
            s: self
                .wavenumbers_per_m
                .iter()
                .map(|k| (1.0 + k * length_m).ln())
                .collect(),
            length_m,
            n,
            matrices,
        })
    }
}

impl CellCompliance {
    /// The compliance from its samples: `n × n` matrices (row-major) at `wavenumbers_per_m`
    /// (increasing, at least one), interpolated in `ln(1 + k ℓ)` with `ℓ = length_m`.
    pub fn from_samples(
        wavenumbers_per_m: Vec<f64>,
        length_m: f64,
        n: usize,
        matrices: Vec<Vec<f64>>,
    ) -> Result<Self, TissueError> {
        if wavenumbers_per_m.is_empty()
            || wavenumbers_per_m.len() != matrices.len()
            || matrices.iter().any(|m| m.len() != n * n)
            || !(length_m.is_finite() && length_m > 0.0)
        {
            return Err(invalid(
                "samples",
                matrices.len() as f64,
                "one n × n matrix per wavenumber, at least one, and a positive length",
            ));
        }
        Ok(Self {
            s: wavenumbers_per_m
                .iter()
                .map(|k| (1.0 + k * length_m).ln())
                .collect(),
            wavenumbers_per_m,
            length_m,
            n,
            matrices,
        })
    }

    /// The interpolation length `ℓ` \[m\].
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// `G(k)` by cubic Lagrange interpolation in `s` (module docs) into `out` (`n × n`);
    /// `k` beyond the last sample takes the last sample's matrix.
    pub fn at(&self, k: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        for (a, wa) in self.weights(k) {
            for (o, g) in out.iter_mut().zip(&self.matrices[a]) {
                *o += wa * g;
            }
        }
    }

    /// The interpolation weights of [`CellCompliance::at`] at `k`: `(sample, weight)`.
    pub fn weights(&self, k: f64) -> Vec<(usize, f64)> {
        let s = (1.0 + k.abs() * self.length_m).ln();
        let ns = self.s.len();
        if ns == 1 || s >= self.s[ns - 1] {
            return vec![(ns - 1, 1.0)];
        }
        let i = self
            .s
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(ns - 2);
        let lo = i.saturating_sub(1).min(ns.saturating_sub(4));
        let idx: Vec<usize> = (lo..(lo + 4).min(ns)).collect();
        idx.iter()
            .map(|&a| {
                let w = idx
                    .iter()
                    .filter(|&&b| b != a)
                    .map(|&b| (s - self.s[b]) / (self.s[a] - self.s[b]))
                    .product();
                (a, w)
            })
            .collect()
    }
}
