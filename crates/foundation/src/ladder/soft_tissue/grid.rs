//! `TissueGrid`: the soft-tissue rung on a cuff's `n_arc × n_axial` cell grid — nodal
//! pressures ([`super::basis`]), the Galerkin matrix of foam in series with the tissue
//! ([`super::galerkin`]) and its exact contact solve (`super::dense`).
//!
//! # Equation
//!
//! Cell pressures `p = P x` from nodal pressures `x ≥ 0`; the node-weighted gap
//! `Pᵀ A (u − δ) = K x − b ≥ 0`, `b = Pᵀ A δ`, complementary to `x` (module docs of
//! [`super::galerkin`]). The tangent on the contact set `F` of the last solve:
//! `K_FF dx_F = (Pᵀ A v)_F`, `dp = P dx`. A cell's force is `A_i p_i`, so the cuff's force is
//! `Σ_j x_j Σ_i P_ij A_i`: the same number whichever way it is summed.

use super::basis::NodeBasis;
use super::dense::DenseContact;
use super::galerkin::{add_foam_compliance, foam_compliance, NodalMatrix};
use crate::SolveStatus;
use cuff_tissue::CellCompliance;

/// Most nodes a cuff's rung is formed on: a dense `N × N` matrix (`8 N²` bytes, 72 MB here)
/// factorised on its contact set. Grids that would need more get wider node spacings
/// ([`node_spacing`]).
pub const MAX_NODES: usize = 3000;

/// Most pivoting passes of one contact solve (each a Cholesky of the contact set): a warm start
/// takes 1–3, a cold one under 20 on the shipped scenes; beyond it the solve stops with
/// [`SolveStatus::MaxIterations`] and its residual.
pub(crate) const MAX_PASSES: usize = 200;

/// The node spacing in cells (arc, axial) for a grid of `n_arc × n_axial` cells asked to
/// have a node every `want` cells: `want`, widened along the axis first (then round the arc)
/// until the nodes number at most [`MAX_NODES`].
pub fn node_spacing((n_arc, n_axial): (usize, usize), want: (usize, usize)) -> (usize, usize) {
    let (mut sa, mut sz) = (want.0.max(1), want.1.max(1));
    let count =
        |sa: usize, sz: usize| NodeBasis::new(n_arc, sa).nodes * NodeBasis::new(n_axial, sz).nodes;
    while count(sa, sz) > MAX_NODES {
        if NodeBasis::new(n_axial, sz).nodes > 2 && sz * 2 <= sa * 8 {
            sz += 1;
        } else if NodeBasis::new(n_arc, sa).nodes > 2 {
            sa += 1;
        } else {
            sz += 1;
        }
    }
    (sa, sz)
}

/// The soft-tissue rung's operator and solver on a cuff grid (module docs).
pub(crate) struct TissueGrid {
    arc: NodeBasis,
    axial: NodeBasis,
    contact: DenseContact,
    period_m: f64,
    /// `b` and the nodal solution of the last solve.
    b: Vec<f64>,
    x: Vec<f64>,
    /// `Σ_i P_ij A_i` per node \[m²\] (the residual's scale).
    node_area: Vec<f64>,
    /// The cells' areas the rung was built with \[m²\].
    areas_m2: Vec<f64>,
    /// The foam compliance `1 / k_f` in `K` now \[m/Pa\] (0: a rigid cuff).
    foam_compliance: f64,
}

impl TissueGrid {
    /// The rung for the tissue's compliance on the arc nodes `tissue` of a grid of `n_arc`
    /// columns by `n_axial` rows `dz` long, a node every `spacing` cells (arc, axial), cell
    /// areas `areas_m2`, foam modulus `k_f` \[Pa/m\] (`∞`: a rigid cuff), the limb repeating no
    /// sooner than `min_period_m`. `tissue.n` is the arc basis's node count.
    pub(crate) fn new(
        tissue: &CellCompliance,
        (n_arc, n_axial, dz): (usize, usize, f64),
        spacing: (usize, usize),
        areas_m2: &[f64],
        foam_modulus_pa_per_m: f64,
        min_period_m: f64,
    ) -> Self {
        let arc = NodeBasis::new(n_arc, spacing.0);
        let axial = NodeBasis::new(n_axial, spacing.1);
        let m = NodalMatrix::new(
            tissue,
            (&arc, &axial),
            areas_m2,
            dz,
            foam_modulus_pa_per_m,
            min_period_m,
        );
        let n = m.len();
        let mut grid = Self {
            contact: DenseContact::new(n, m.k),
            period_m: m.period_m,
            b: vec![0.0; n],
            x: vec![0.0; n],
            node_area: vec![0.0; n],
            areas_m2: areas_m2.to_vec(),
            foam_compliance: foam_compliance(foam_modulus_pa_per_m),
            arc,
            axial,
        };
        let mut w = vec![0.0; n];
        grid.restrict(areas_m2, &vec![1.0; areas_m2.len()], &mut w);
        grid.node_area = w;
        grid
    }

    /// The axial period `L` \[m\].
    pub(crate) fn period_m(&self) -> f64 {
        self.period_m
    }

    /// Put the foam modulus `k` \[Pa/m\] into `K` in place of the present one (a viscous
    /// foam's step law, `super::super::winkler::viscous`): `K += Pᵀ A (1/k − 1/k_f) P`. The
    /// next solve refactorises; a modulus equal to the present one changes nothing.
    pub(crate) fn set_foam_modulus(&mut self, k_pa_per_m: f64) {
        let c = foam_compliance(k_pa_per_m);
        let change = c - self.foam_compliance;
        if change == 0.0 {
            return;
        }
        let (arc, axial, areas) = (&self.arc, &self.axial, &self.areas_m2);
        self.contact
            .update_matrix(|k| add_foam_compliance(k, (arc, axial), areas, change));
        self.foam_compliance = c;
    }

    /// `out = Pᵀ (A ⊙ y)`, separably: round the arc row by row (`t = (A ⊙ y) Ψ_arc`, two
    /// weights per cell), then along the axis (`out = Ψ_axialᵀ t`, contiguous rows of `t`).
    fn restrict(&self, areas: &[f64], y: &[f64], out: &mut [f64]) {
        let (n_arc, ma) = (self.arc.cells(), self.arc.nodes);
        let mut row = vec![0.0; ma];
        out.iter_mut().for_each(|v| *v = 0.0);
        for (r, wz) in self.axial.weights.iter().enumerate() {
            row.iter_mut().for_each(|v| *v = 0.0);
            for (i, wa) in self.arc.weights.iter().enumerate() {
                let k = r * n_arc + i;
                let f = areas[k] * y[k];
                row[wa[0].0] += wa[0].1 * f;
                row[wa[1].0] += wa[1].1 * f;
            }
            for &(a, va) in wz {
                if va == 0.0 {
                    continue;
                }
                for (o, v) in out[a * ma..(a + 1) * ma].iter_mut().zip(&row) {
                    *o += va * v;
                }
            }
        }
    }

    /// `p = P x`, separably: along the axis first (a row of nodal values per cell row), then
    /// round the arc (two weights per cell).
    fn prolong(&self, x: &[f64], p: &mut [f64]) {
        let (n_arc, ma) = (self.arc.cells(), self.arc.nodes);
        let mut row = vec![0.0; ma];
        for (r, wz) in self.axial.weights.iter().enumerate() {
            row.iter_mut().for_each(|v| *v = 0.0);
            for &(a, va) in wz {
                if va == 0.0 {
                    continue;
                }
                for (o, v) in row.iter_mut().zip(&x[a * ma..(a + 1) * ma]) {
                    *o += va * v;
                }
            }
            for (i, wa) in self.arc.weights.iter().enumerate() {
                p[r * n_arc + i] = wa[0].1 * row[wa[0].0] + wa[1].1 * row[wa[1].0];
            }
        }
    }

    /// Pressures for the overlap `overlap_m` on cells of `areas_m2` (the areas the rung was
    /// built with), `d_max` the largest overlap: (status, passes, residual relative to
    /// `d_max`).
    pub(crate) fn solve(
        &mut self,
        (overlap_m, areas_m2, d_max): (&[f64], &[f64], f64),
        max_iterations: usize,
        pressures_pa: &mut [f64],
    ) -> (SolveStatus, usize, f64) {
        let mut b = std::mem::take(&mut self.b);
        self.restrict(areas_m2, overlap_m, &mut b);
        // per node, the gap's mean over its cells relative to the deepest overlap
        let scale: Vec<f64> = self.node_area.iter().map(|a| a * d_max).collect();
        let mut x = std::mem::take(&mut self.x);
        let r = self
            .contact
            .solve(&b, &scale, max_iterations.min(MAX_PASSES), &mut x);
        self.prolong(&x, pressures_pa);
        self.b = b;
        self.x = x;
        (r.status, r.iterations, r.residual)
    }

    /// The pressure responses `dp` to the overlap changes `vs` on the last solve's contact set, all
    /// at once, into `dps` (one per change, each one value per cell).
    pub(crate) fn tangents(&mut self, areas_m2: &[f64], vs: &[Vec<f64>], dps: &mut [Vec<f64>]) {
        let n = self.b.len();
        let rhs: Vec<Vec<f64>> = vs
            .iter()
            .map(|v| {
                let mut r = vec![0.0; n];
                self.restrict(areas_m2, v, &mut r);
                r
            })
            .collect();
        let mut dx = vec![vec![0.0; n]; vs.len()];
        self.contact.tangents(&rhs, &mut dx);
        for (x, dp) in dx.iter().zip(dps.iter_mut()) {
            self.prolong(x, dp);
        }
    }
}
