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

use super::super::elastic::influence::ComplianceOperator;
use cuff_tissue::CellCompliance;
use rustfft::{num_complex::Complex, Fft, FftPlanner};
use std::sync::Arc;

/// The soft-tissue rung's operator on a cuff grid (module docs).
pub struct TissueGrid {
    n_arc: usize,
    n_axial: usize,
    n_fft: usize,
    /// `1/k_f` \[m/Pa\].
    foam_compliance: f64,
    /// `G(k_m) S(k_m) / L` for `m = 0 ..= n_fft/2`, row-major `n_arc²` each.
    bins: Vec<Vec<f64>>,
    /// The cell areas the tissue's forces are formed with \[m²\].
    areas: Vec<f64>,
    /// The real-space self compliance of each arc column `Σ_m` of the bins' diagonals.
    self_tissue: Vec<f64>,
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
    /// The operator for cells of `n_arc` columns (the order of `tissue`'s cells) by `n_axial`
    /// rows of axial size `dz` \[m\], areas `ds·dz` until [`TissueGrid::set_areas`], foam
    /// modulus `k_f` \[Pa/m\] (`∞` for a rigid cuff), period at least `min_period_m`.
    pub fn new(
        tissue: &CellCompliance,
        n_axial: usize,
        (ds, dz): (f64, f64),
        foam_modulus_pa_per_m: f64,
        min_period_m: f64,
    ) -> Self {
        let n_arc = tissue.n;
        let n_fft = ((min_period_m / dz).ceil() as usize)
            .max(2 * n_axial)
            .next_power_of_two();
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
            n_fft,
            foam_compliance: 1.0 / foam_modulus_pa_per_m,
            bins,
            areas: vec![ds * dz; n_arc * n_axial],
            self_tissue,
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

    /// The axial period `L` \[m\] the grid repeats at.
    pub fn period_m(&self, dz: f64) -> f64 {
        self.n_fft as f64 * dz
    }

    /// The tissue part alone, `u = G (A p)` (no foam).
    pub fn apply_tissue(&mut self, p: &[f64], u: &mut [f64]) {
        let (na, nz, nf) = (self.n_arc, self.n_axial, self.n_fft);
        let zero = Complex::new(0.0, 0.0);
        for c in 0..na {
            let row = &mut self.buf[c * nf..(c + 1) * nf];
            for (a, v) in row.iter_mut().enumerate() {
                *v = if a < nz {
                    let i = a * na + c;
                    Complex::new(self.areas[i] * p[i], 0.0)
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
            for a in 0..nz {
                u[a * na + c] = row[a].re;
            }
        }
    }
}

impl ComplianceOperator for TissueGrid {
    fn len(&self) -> usize {
        self.n_arc * self.n_axial
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        self.apply_tissue(p, u);
        for (ui, pi) in u.iter_mut().zip(p) {
            *ui += self.foam_compliance * pi;
        }
    }

    fn diagonal(&self, i: usize) -> f64 {
        self.foam_compliance + self.areas[i] * self.self_tissue[i % self.n_arc]
    }
}
