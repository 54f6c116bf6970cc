//! The soft-tissue rung's matrix on the nodal pressures of a cuff's grid: foam in series with
//! the tissue, in the Galerkin form of the cell-level contact problem restricted to the nodes'
//! piecewise-linear pressures ([`super::basis`]).
//!
//! # Equation
//!
//! Cells `(i, r)` (arc column `i`, axial row `r`), areas `A = w_i h`, pressures
//! `p = P x` (`P = Ψ_axial ⊗ Ψ_arc`, nodal pressures `x`), overlap `δ`. The cell-level energy
//! `½ pᵀ(A/k_f + A T A)p − δᵀ A p` restricted to `p = P x`:
//!
//! ```text
//!     min_{x ≥ 0}  ½ xᵀ K x − bᵀ x,    K = Pᵀ (A/k_f + A T A) P,    b = Pᵀ A δ
//!     T_ij(r − s) = (1/L) Σ_m G_ij(k_m) S(k_m) e^{i k_m (r − s) h},
//!     k_m = 2π m / L,   S(k) = sinc²(k h / 2)
//! ```
//!
//! `G_ij(k)` the tissue's cell compliance of wavenumber `k` (force per unit length on column
//! `j` to mean normal displacement of column `i`, [`cuff_tissue::CellCompliance`]), `S` the
//! axial mean over the source and the receiving row, `L` the axial period (the limb prismatic,
//! the cuff repeating every `L`, long enough that the repeats do not feel each other). The KKT
//! conditions `x ≥ 0`, `Kx − b ≥ 0`, `xᵀ(Kx − b) = 0` say: nodal pressure non-negative, the
//! node-weighted gap `Pᵀ A (u − δ)` non-negative, one of them zero (a mortar contact).
//!
//! # Forming `K`
//!
//! Separably: round the arc at each sampled wavenumber the tissue's compliance on the arc
//! nodes, `Ĝ = Ψ_arcᵀ W G(k_j) W Ψ_arc` (`W = diag w`; condensed from the section with the
//! nodes' own loads, [`cuff_tissue::TissueSection::condensed`]), interpolated to the bins (the
//! interpolation is linear, so it commutes);
//! along the axis the lag functions `T̂(λ) = Σ_m c_m(λ) Ĝ(k_m) S_m / L` by a cosine sum, and
//! `K_(c,a)(d,b) = Σ_λ Z_ab(λ) T̂_cd(λ)` with `Z_ab(λ) = Σ_{|r−s|=λ} ψ_a(r) h ψ_b(s) h`.

use super::basis::NodeBasis;
use crate::FoundationError;
use cuff_tissue::CellCompliance;

/// The dense matrix `K` (module docs), row-major `N × N`, nodes arc-fastest.
pub(crate) struct NodalMatrix {
    /// Nodes round the arc and along the axis.
    pub nodes_arc: usize,
    /// Nodes along the axis.
    pub nodes_axial: usize,
    /// `K` \[m³/Pa·m²… i.e. m⁴ per Pa\], row-major.
    pub k: Vec<f64>,
    /// The axial period `L` \[m\].
    pub period_m: f64,
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// The smallest `n' ≥ n` whose only factors are 2, 3 and 5.
fn smooth_size(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut x = m;
            for p in [2, 3, 5] {
                while x % p == 0 {
                    x /= p;
                }
            }
            x == 1
        })
        .unwrap_or(n)
}

/// The axial period \[m\] for `n_axial` rows `dz` long and at least `min_period_m`: the
/// smallest period of small factors in rows that is at least that and twice the grid (so that
/// the cuff never meets its own repeat).
pub fn axial_period_m(min_period_m: f64, dz: f64, n_axial: usize) -> f64 {
    smooth_size(((min_period_m / dz).ceil() as usize).max(2 * n_axial)) as f64 * dz
}

/// Each cell column's width for the separable areas `A_(i,r) ≈ w_i h`: its mean area over its
/// rows per row length \[m\] (areas arc-fastest, `n_arc × n_axial`).
pub fn column_widths(areas_m2: &[f64], (n_arc, n_axial): (usize, usize), dz: f64) -> Vec<f64> {
    (0..n_arc)
        .map(|i| (0..n_axial).map(|r| areas_m2[r * n_arc + i]).sum::<f64>() / (n_axial as f64 * dz))
        .collect()
}

/// The compliance of cell columns `cells` (force per unit length to mean displacement, one
/// column per cell of `arc`) moved onto `arc`'s nodes: `Ψᵀ W G(k_j) W Ψ` at each sample, with
/// the columns' widths `widths` (`W = diag w`).
pub fn on_arc_nodes(
    cells: &CellCompliance,
    arc: &NodeBasis,
    widths: &[f64],
) -> Result<CellCompliance, FoundationError> {
    let (n, m) = (cells.n, arc.nodes);
    if arc.cells() != n || widths.len() != n {
        return Err(FoundationError::InvalidField {
            field: "cells".into(),
            value: n as f64,
            valid: format!("one basis cell and one width per tissue column ({n})"),
        });
    }
    let matrices = cells
        .matrices
        .iter()
        .map(|g| {
            // gw = G W Ψ (n × m), sparse in Ψ: two nodes per cell
            let mut gw = vec![0.0; n * m];
            for (j, w) in arc.weights.iter().enumerate() {
                for &(node, v) in w.iter().filter(|(_, v)| *v != 0.0) {
                    let s = v * widths[j];
                    for i in 0..n {
                        gw[i * m + node] += g[i * n + j] * s;
                    }
                }
            }
            let mut out = vec![0.0; m * m];
            for (i, w) in arc.weights.iter().enumerate() {
                for &(node, v) in w.iter().filter(|(_, v)| *v != 0.0) {
                    let s = v * widths[i];
                    let row = &gw[i * m..(i + 1) * m];
                    for (o, x) in out[node * m..(node + 1) * m].iter_mut().zip(row) {
                        *o += s * x;
                    }
                }
            }
            out
        })
        .collect();
    CellCompliance::from_samples(
        cells.wavenumbers_per_m.clone(),
        cells.length_m(),
        m,
        matrices,
    )
    .map_err(|e| FoundationError::InvalidField {
        field: "tissue".into(),
        value: m as f64,
        valid: e.to_string(),
    })
}

/// The lag functions `T̂(λ)` for `λ = 0 .. n_axial − 1` rows, `m × m` each.
fn lag_functions(
    tissue: &CellCompliance,
    samples: &[Vec<f64>],
    m: usize,
    (n_axial, dz, period): (usize, f64, f64),
) -> Vec<Vec<f64>> {
    let n_fft = (period / dz).round() as usize;
    let half = n_fft / 2;
    let mut lags = vec![vec![0.0; m * m]; n_axial];
    let mut bin = vec![0.0; m * m];
    for mm in 0..=half {
        let k = std::f64::consts::TAU * mm as f64 / period;
        let s = sinc(0.5 * k * dz).powi(2) / period;
        bin.iter_mut().for_each(|v| *v = 0.0);
        for (j, w) in tissue.weights(k) {
            for (b, g) in bin.iter_mut().zip(&samples[j]) {
                *b += w * s * g;
            }
        }
        // the real, even spectrum: bins m and n_fft − m are equal
        let mult = if mm == 0 || 2 * mm == n_fft { 1.0 } else { 2.0 };
        for (lag, t) in lags.iter_mut().enumerate() {
            let c = mult * (std::f64::consts::TAU * (mm * lag) as f64 / n_fft as f64).cos();
            for (x, b) in t.iter_mut().zip(&bin) {
                *x += c * b;
            }
        }
    }
    lags
}

/// `Z_ab(λ)` as sparse lists per node pair: `(λ, weight)`, `a`-major.
fn axial_pairs(axial: &NodeBasis, dz: f64) -> Vec<Vec<(usize, f64)>> {
    let mz = axial.nodes;
    let mut support: Vec<Vec<(usize, f64)>> = vec![Vec::new(); mz];
    for (r, w) in axial.weights.iter().enumerate() {
        for &(a, v) in w {
            if v != 0.0 {
                support[a].push((r, v * dz));
            }
        }
    }
    let n = axial.cells();
    let mut out = vec![Vec::new(); mz * mz];
    let mut acc = vec![0.0; n];
    for a in 0..mz {
        for b in 0..mz {
            acc.iter_mut().for_each(|v| *v = 0.0);
            for &(r, va) in &support[a] {
                for &(s, vb) in &support[b] {
                    acc[r.abs_diff(s)] += va * vb;
                }
            }
            out[a * mz + b] = acc
                .iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(l, v)| (l, *v))
                .collect();
        }
    }
    out
}

impl NodalMatrix {
    /// `K` (module docs) for the tissue's compliance on the arc nodes `tissue` (`Ĝ(k_j)`,
    /// `arc.nodes` square), the bases `arc` and `axial`, cell areas `areas_m2` (grid order,
    /// arc-fastest), rows `dz` long, foam modulus `k_f` \[Pa/m\] (`∞`: a rigid cuff), period at
    /// least `min_period_m`.
    pub(crate) fn new(
        tissue: &CellCompliance,
        (arc, axial): (&NodeBasis, &NodeBasis),
        areas_m2: &[f64],
        dz: f64,
        foam_modulus_pa_per_m: f64,
        min_period_m: f64,
    ) -> Self {
        let n_axial = axial.cells();
        let (ma, mz) = (arc.nodes, axial.nodes);
        let period = axial_period_m(min_period_m, dz, n_axial);
        let lags = lag_functions(tissue, &tissue.matrices, ma, (n_axial, dz, period));
        let pairs = axial_pairs(axial, dz);
        let n = ma * mz;
        let mut k = vec![0.0; n * n];
        for a in 0..mz {
            for b in 0..mz {
                for &(lag, z) in &pairs[a * mz + b] {
                    let t = &lags[lag];
                    for c in 0..ma {
                        let row =
                            &mut k[(a * ma + c) * n + b * ma..(a * ma + c) * n + (b + 1) * ma];
                        for (o, x) in row.iter_mut().zip(&t[c * ma..(c + 1) * ma]) {
                            *o += z * x;
                        }
                    }
                }
            }
        }
        add_foam(&mut k, (arc, axial), areas_m2, foam_modulus_pa_per_m);
        Self {
            nodes_arc: ma,
            nodes_axial: mz,
            k,
            period_m: period,
        }
    }

    /// Nodes.
    pub(crate) fn len(&self) -> usize {
        self.nodes_arc * self.nodes_axial
    }
}

/// `K += Pᵀ (A / k_f) P` (nothing for a rigid cuff).
fn add_foam(k: &mut [f64], bases: (&NodeBasis, &NodeBasis), areas: &[f64], k_f: f64) {
    add_foam_compliance(k, bases, areas, foam_compliance(k_f));
}

/// The foam's compliance `1 / k_f` \[m/Pa\] (0 for a rigid cuff, `k_f` not positive finite).
pub(crate) fn foam_compliance(k_f: f64) -> f64 {
    if k_f.is_finite() && k_f > 0.0 {
        1.0 / k_f
    } else {
        0.0
    }
}

/// `K += Pᵀ (A c) P` for a foam compliance (change) `c` \[m/Pa\] of either sign: a viscous
/// foam's step law stiffens it (`c = 1/k̂ − 1/k_f < 0`).
pub(crate) fn add_foam_compliance(
    k: &mut [f64],
    (arc, axial): (&NodeBasis, &NodeBasis),
    areas: &[f64],
    compliance: f64,
) {
    if compliance == 0.0 {
        return;
    }
    let (n_arc, ma) = (arc.cells(), arc.nodes);
    let n = ma * axial.nodes;
    for (r, wz) in axial.weights.iter().enumerate() {
        for (i, wa) in arc.weights.iter().enumerate() {
            let c = areas[r * n_arc + i] * compliance;
            for &(a, va) in wz {
                for &(s, vs) in wa {
                    for &(b, vb) in wz {
                        for &(t, vt) in wa {
                            k[(a * ma + s) * n + b * ma + t] += c * va * vs * vb * vt;
                        }
                    }
                }
            }
        }
    }
}
