//! [`TissueGrid`]: the soft-tissue rung's compliance on a cuff's `n_arc × n_axial` cell grid,
//! the foam's springs in series with the tissue condensed from its cross-section.
//!
//! # Equation
//!
//! Cells `(c, a)` (arc column `c`, axial row `a`, arc-fastest), areas `A`, pressures `p`:
//!
//! ```text
//!     u_(c,a) = p_(c,a) / k_f  +  Σ_(d,b) G_cd(z_a − z_b) A_(d,b) p_(d,b)
//!     G_cd(z) = (1/L) Σ_m G_cd(k_m) S(k_m) e^{i k_m z},   k_m = 2π m / L,   S(k) = sinc²(k Δz/2)
//! ```
//!
//! `k_f = 1/Σ h/M` the foam's Winkler modulus (DESIGN §2; a local layer in series, within
//! 0.3 % of the FE for thin foam on a rigid limb), `G_cd(k)` the tissue's cell compliance of
//! wavenumber `k` ([`cuff_tissue::CellCompliance`]: force per unit length along the axis to
//! mean normal displacement), `S` the axial mean over the source and the receiving cell, `L`
//! the axial period: the limb is prismatic and the cuff repeats every `L`, chosen long enough
//! (≥ the cuff's width plus four skin radii) that the repeats do not feel each other.
//!
//! Applied by a zero-padded FFT along the axis of each column, a dense `n_arc × n_arc`
//! product per wavenumber (real input: the bins `m` and `L/Δz − m` are conjugate), and the
//! inverse FFT. `A C = A/k_f + A G A` is symmetric, as the projected CG needs.
//!
//! # Tissue blocks
//!
//! The tissue is smooth on the scale of a cell (the foam's springs carry the local detail), so
//! its part may be formed on blocks of cells: `b_s` columns (the tissue's `CellCompliance`
//! columns are the blocks) by `b_z` rows. A block's force is the sum of its cells' forces and
//! each cell takes its block's displacement, `G_fine = Rᵀ G_block R` with `R` the 0/1
//! aggregation: still symmetric, `(b_s b_z)²` fewer products per application. `b = 1` is the
//! cell-level operator.

use super::super::elastic::influence::ComplianceOperator;
use cuff_tissue::CellCompliance;
use rustfft::{num_complex::Complex, Fft, FftPlanner};
use std::sync::Arc;

/// The soft-tissue rung's operator on a cuff grid (module docs).
pub struct TissueGrid {
    /// Block columns and rows.
    n_arc: usize,
    n_axial: usize,
    /// Cell columns and rows.
    cells_arc: usize,
    cells_axial: usize,
    /// The block column of each cell column, and the rows per block.
    column_of: Vec<usize>,
    rows_per_block: usize,
    n_fft: usize,
    /// `1/k_f` \[m/Pa\].
    foam_compliance: f64,
    /// `G(k_m) S(k_m) / L` for `m = 0 ..= n_fft/2`, row-major `n_arc²` each.
    bins: Vec<Vec<f64>>,
    /// The cell areas the tissue's forces are formed with \[m²\].
    areas: Vec<f64>,
    /// The real-space self compliance of each block column `Σ_m` of the bins' diagonals.
    self_tissue: Vec<f64>,
    /// Block forces and displacements.
    block_force: Vec<f64>,
    block_u: Vec<f64>,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    buf: Vec<Complex<f64>>,
    spec: Vec<Complex<f64>>,
    column: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

impl TissueGrid {
    /// The operator for `column_of.len()` cell columns (cell column `i` in the tissue's block
    /// column `column_of[i]`) by `n_axial` rows of axial size `dz` \[m\] in blocks of
    /// `rows_per_block` rows (which must divide `n_axial`), areas `ds·dz` until
    /// [`TissueGrid::set_areas`], foam modulus `k_f` \[Pa/m\] (`∞` for a rigid cuff), period at
    /// least `min_period_m`.
    pub fn new(
        tissue: &CellCompliance,
        (column_of, rows_per_block): (&[usize], usize),
        n_axial: usize,
        (ds, dz): (f64, f64),
        foam_modulus_pa_per_m: f64,
        min_period_m: f64,
    ) -> Self {
        let cells_arc = column_of.len();
        let cells_axial = n_axial;
        let n_axial = cells_axial / rows_per_block;
        let dz = dz * rows_per_block as f64;
        let n_arc = tissue.n;
        let n_fft = fft_rows(min_period_m, dz, n_axial);
        let period = n_fft as f64 * dz;
        let mut g = vec![0.0; n_arc * n_arc];
        let bins: Vec<Vec<f64>> = (0..=n_fft / 2)
            .map(|m| {
                let k = std::f64::consts::TAU * m as f64 / period;
                tissue.at(k, &mut g);
                let s = sinc(0.5 * k * dz).powi(2) / period;
                g.iter().map(|v| v * s).collect()
            })
            .collect();
        let self_tissue = (0..n_arc)
            .map(|c| {
                (0..n_fft)
                    .map(|m| bins[m.min(n_fft - m)][c * n_arc + c])
                    .sum()
            })
            .collect();
        let mut planner = FftPlanner::new();
        let fwd = planner.plan_fft_forward(n_fft);
        let inv = planner.plan_fft_inverse(n_fft);
        let scratch_len = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        Self {
            n_arc,
            n_axial,
            cells_arc,
            cells_axial,
            column_of: column_of.to_vec(),
            rows_per_block,
            n_fft,
            foam_compliance: 1.0 / foam_modulus_pa_per_m,
            bins,
            areas: vec![ds * dz / rows_per_block as f64; cells_arc * cells_axial],
            self_tissue,
            block_force: vec![0.0; n_arc * n_axial],
            block_u: vec![0.0; n_arc * n_axial],
            fwd,
            inv,
            buf: vec![Complex::new(0.0, 0.0); n_arc * n_fft],
            spec: vec![Complex::new(0.0, 0.0); n_arc],
            column: vec![Complex::new(0.0, 0.0); n_arc],
            scratch: vec![Complex::new(0.0, 0.0); scratch_len],
        }
    }

    /// Form the tissue's forces with these cell areas \[m²\] (one per cell).
    pub fn set_areas(&mut self, areas_m2: &[f64]) {
        self.areas.copy_from_slice(areas_m2);
    }

    /// The axial period `L` \[m\] the grid of cells `dz` long repeats at.
    pub fn period_m(&self, dz: f64) -> f64 {
        self.n_fft as f64 * dz * self.rows_per_block as f64
    }

    /// The tissue part alone, `u = Rᵀ G R (A p)` (no foam).
    pub fn apply_tissue(&mut self, p: &[f64], u: &mut [f64]) {
        let (na, nz, nf) = (self.n_arc, self.n_axial, self.n_fft);
        self.block_force.iter_mut().for_each(|f| *f = 0.0);
        for a in 0..self.cells_axial {
            let row = (a / self.rows_per_block) * na;
            for i in 0..self.cells_arc {
                let k = a * self.cells_arc + i;
                self.block_force[row + self.column_of[i]] += self.areas[k] * p[k];
            }
        }
        let zero = Complex::new(0.0, 0.0);
        for c in 0..na {
            let row = &mut self.buf[c * nf..(c + 1) * nf];
            for (a, v) in row.iter_mut().enumerate() {
                *v = if a < nz {
                    Complex::new(self.block_force[a * na + c], 0.0)
                } else {
                    zero
                };
            }
            self.fwd.process_with_scratch(row, &mut self.scratch);
        }
        for m in 0..=nf / 2 {
            let g = &self.bins[m];
            for (d, v) in self.column.iter_mut().enumerate() {
                *v = self.buf[d * nf + m];
            }
            for (c, s) in self.spec.iter_mut().enumerate() {
                let gr = &g[c * na..(c + 1) * na];
                *s = gr
                    .iter()
                    .zip(&self.column)
                    .fold(zero, |acc, (&w, &x)| acc + x * w);
            }
            for (c, s) in self.spec.iter().enumerate() {
                self.buf[c * nf + m] = *s;
                if m != 0 && m != nf - m {
                    self.buf[c * nf + nf - m] = s.conj();
                }
            }
        }
        for c in 0..na {
            let row = &mut self.buf[c * nf..(c + 1) * nf];
            self.inv.process_with_scratch(row, &mut self.scratch);
            for (a, v) in row.iter().enumerate().take(nz) {
                self.block_u[a * na + c] = v.re;
            }
        }
        for a in 0..self.cells_axial {
            let row = (a / self.rows_per_block) * na;
            for i in 0..self.cells_arc {
                u[a * self.cells_arc + i] = self.block_u[row + self.column_of[i]];
            }
        }
    }
}

/// The FFT's rows for blocks `dz` long, `n_axial` of them: a size of small factors (rustfft
/// is fastest there) at least the period and twice the grid (so the cuff never meets its own
/// repeat).
fn fft_rows(min_period_m: f64, dz: f64, n_axial: usize) -> usize {
    smooth_size(((min_period_m / dz).ceil() as usize).max(2 * n_axial))
}

/// The axial period \[m\] a [`TissueGrid`] of `n_axial` cells `dz` long in blocks of
/// `rows_per_block` rows takes for `min_period_m` (its wavenumbers are `2πm` over it).
pub fn axial_period_m(min_period_m: f64, dz: f64, n_axial: usize, rows_per_block: usize) -> f64 {
    let dzb = dz * rows_per_block as f64;
    fft_rows(min_period_m, dzb, n_axial / rows_per_block) as f64 * dzb
}

/// The smallest `n' ≥ n` whose factors are 2, 3 and 5.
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

impl ComplianceOperator for TissueGrid {
    fn len(&self) -> usize {
        self.cells_arc * self.cells_axial
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        self.apply_tissue(p, u);
        for (ui, pi) in u.iter_mut().zip(p) {
            *ui += self.foam_compliance * pi;
        }
    }

    fn diagonal(&self, i: usize) -> f64 {
        self.foam_compliance + self.areas[i] * self.self_tissue[self.column_of[i % self.cells_arc]]
    }
}
