//! The skin's compliance, condensed from the cross-section: for each axial wavenumber, the
//! weighted normal displacement of the skin under each of a set of "hat" tractions.
//!
//! # Hats
//!
//! The skin's nodes in order (corner, midside, corner, … counter-clockwise) each carry a hat
//! `φ_j`: piecewise linear in each boundary edge's parameter, 1 at the node, 0 at its
//! neighbours. A skin traction `q(s) = Σ_j q_j φ_j(s)` \[Pa\] pushes inward (along `−n`). Its
//! consistent nodal forces are `f_i = ∫ N_i φ_j (−n) ds` (5-point Gauss on each half-edge, exact
//! for the isoparametric edge's polynomial integrand up to its curvature).
//!
//! # Condensed compliance
//!
//! ```text
//!     H_ij(k) = ∫ φ_i w_j ds = b_iᵀ K(k)⁻¹ b_j          [m² / Pa]
//! ```
//!
//! `w_j` the inward normal displacement under hat `j`, `b_j` its load vector. `H` is symmetric
//! positive definite (Betti). A pressure field round the skin in the hat basis, `q`, has
//! weighted displacements `g = H q`.
//!
//! # Cells
//!
//! A cuff cell `c` covers the skin's angular interval `I_c`; its force per unit length `F_c`
//! is spread uniformly over `I_c` (`q_j = t_jc F_c / ℓ_c`, `t_jc` the fraction of hat `j`'s dual
//! interval inside `I_c`, `ℓ_c = Σ_j t_jc a_j`, `a_j = ∫ φ_j ds`), and its displacement is the
//! mean over `I_c`. So
//!
//! ```text
//!     u_c = Σ_d G_cd F_d,     G_cd = Σ_ij (t_ic/ℓ_c) H_ij (t_jd/ℓ_d)       [m per N/m]
//! ```
//!
//! symmetric, from cells' forces to their mean normal displacements.

use crate::error::{invalid, TissueError};
use crate::section::{Factorised, TissueSection};
use faer::Mat;
use rayon::prelude::*;

/// Gauss–Legendre nodes and weights on [−1, 1], 5 points.
const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The skin's hats: node, polar angle about the section's origin (unwrapped, increasing), and
/// the arc length each stands for.
#[derive(Debug, Clone)]
pub struct SkinHats {
    /// Mesh node of each hat, counter-clockwise round the skin.
    pub nodes: Vec<usize>,
    /// Polar angle of each hat's node \[rad\], increasing from the first (unwrapped).
    pub angles_rad: Vec<f64>,
    /// `a_j = ∫ φ_j ds` \[m\].
    pub weights_m: Vec<f64>,
}

/// The condensed skin compliance on a subset of hats at sampled wavenumbers (module docs).
#[derive(Debug, Clone)]
pub struct SkinCompliance {
    /// The hats used (indices into [`SkinHats`]), in order round the skin (counter-clockwise;
    /// the run may pass the first hat).
    pub hats: Vec<usize>,
    /// The sampled wavenumbers \[1/m\], increasing, the first 0.
    pub wavenumbers_per_m: Vec<f64>,
    /// `H(k)` per sample, row-major `hats × hats` \[m²/Pa\].
    pub matrices: Vec<Vec<f64>>,
}

/// The 1-D quadratic edge: position and derivative at `ξ ∈ [−1, 1]`; nodes at −1, 0, 1.
fn edge_point(x: &[[f64; 2]; 3], xi: f64) -> ([f64; 3], [f64; 2], [f64; 2]) {
    let n = [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)];
    let d = [xi - 0.5, -2.0 * xi, xi + 0.5];
    let mut p = [0.0; 2];
    let mut t = [0.0; 2];
    for a in 0..3 {
        for r in 0..2 {
            p[r] += n[a] * x[a][r];
            t[r] += d[a] * x[a][r];
        }
    }
    (n, p, t)
}

/// The three hats of an edge at `ξ`: corner a, midside, corner b.
fn edge_hats(xi: f64) -> [f64; 3] {
    [(-xi).max(0.0), 1.0 - xi.abs(), xi.max(0.0)]
}

impl TissueSection {
    /// The skin's hats (module docs).
    pub fn skin_hats(&self) -> SkinHats {
        let mesh = self.mesh();
        let mut nodes = Vec::with_capacity(2 * mesh.skin.len());
        let mut weights = vec![0.0; 2 * mesh.skin.len()];
        let n_e = mesh.skin.len();
        for (e, edge) in mesh.skin.iter().enumerate() {
            nodes.push(edge.nodes[0]);
            nodes.push(edge.nodes[1]);
            let x = edge.nodes.map(|i| mesh.nodes[i]);
            for sign in [-1.0, 1.0] {
                for (g, w) in GAUSS5 {
                    let xi = sign * 0.5 * (1.0 + g);
                    let (_, _, t) = edge_point(&x, xi);
                    let ds = 0.5 * w * (t[0] * t[0] + t[1] * t[1]).sqrt();
                    let h = edge_hats(xi);
                    weights[2 * e] += h[0] * ds;
                    weights[2 * e + 1] += h[1] * ds;
                    weights[(2 * e + 2) % (2 * n_e)] += h[2] * ds;
                }
            }
        }
        let mut angles: Vec<f64> = nodes
            .iter()
            .map(|&n| mesh.nodes[n][1].atan2(mesh.nodes[n][0]))
            .collect();
        for i in 1..angles.len() {
            while angles[i] < angles[i - 1] {
                angles[i] += std::f64::consts::TAU;
            }
        }
        SkinHats {
            nodes,
            angles_rad: angles,
            weights_m: weights,
        }
    }

    /// The free-dof load vector of hat `j` (a unit inward traction shaped `φ_j`).
    pub fn hat_load(&self, j: usize) -> Vec<f64> {
        self.hat_load_along(j, None)
    }

    /// The free-dof load vector of hat `j`: a unit traction shaped `φ_j` along the unit
    /// vector `direction` (in the section's plane), or along the inward normal when `None`.
    pub fn hat_load_along(&self, j: usize, direction: Option<[f64; 2]>) -> Vec<f64> {
        let mesh = self.mesh();
        let n_e = mesh.skin.len();
        let mut f = vec![0.0; self.n_free()];
        // hat j lives on edge j/2 (and, for a corner, on the edge before)
        let edges: Vec<(usize, usize)> = if j % 2 == 1 {
            vec![(j / 2, 1)]
        } else {
            vec![(j / 2, 0), ((j / 2 + n_e - 1) % n_e, 2)]
        };
        for (e, slot) in edges {
            let edge = &mesh.skin[e];
            let x = edge.nodes.map(|i| mesh.nodes[i]);
            for sign in [-1.0, 1.0] {
                for (g, w) in GAUSS5 {
                    let xi = sign * 0.5 * (1.0 + g);
                    let (n, _, t) = edge_point(&x, xi);
                    let hat = edge_hats(xi)[slot];
                    if hat == 0.0 {
                        continue;
                    }
                    // outward normal of a counter-clockwise boundary: (t_y, −t_x)/|t|; the
                    // traction is −n, and ds = |t| dξ, so the force density is (−t_y, t_x) dξ
                    let scale = 0.5 * w * hat;
                    for (a, &na) in n.iter().enumerate() {
                        let node = edge.nodes[a];
                        let along = match direction {
                            None => [-t[1], t[0]],
                            Some(d) => {
                                let len = (t[0] * t[0] + t[1] * t[1]).sqrt();
                                [d[0] * len, d[1] * len]
                            }
                        };
                        for (c, v) in [(0, along[0]), (1, along[1])] {
                            if let Some(d) = self.dof(node, c) {
                                f[d] += scale * na * v;
                            }
                        }
                    }
                }
            }
        }
        f
    }

    /// Every factorisation of `wavenumbers_per_m`, in parallel (each its own; the result does
    /// not depend on the thread count): the cost of a section, paid once and kept for the
    /// condensations and the deep-tissue answers of the same section.
    pub fn factorise_all(&self, wavenumbers_per_m: &[f64]) -> Result<Vec<Factorised>, TissueError> {
        wavenumbers_per_m
            .par_iter()
            .map(|&k| self.factorise(k))
            .collect()
    }

    /// The condensed compliance of the load vectors `loads` (free dofs, sparse: `(dof, value)`)
    /// at each factorisation: `C_ij = b_iᵀ K(k)⁻¹ b_j`, row-major `m × m` per factorisation,
    /// symmetrised (Betti). With `b` a cuff's nodal loads this is the Galerkin compliance on
    /// its nodes directly: one solve per node, not per skin hat.
    pub fn condensed(&self, facts: &[Factorised], loads: &[Vec<(usize, f64)>]) -> Vec<Vec<f64>> {
        facts.par_iter().map(|fact| fact.condense(loads)).collect()
    }

    /// The condensed compliance `H(k)` on `hats` at each of `wavenumbers_per_m` (module docs),
    /// the wavenumbers in parallel (each its own factorisation; the result does not depend on
    /// the thread count).
    pub fn skin_compliance(
        &self,
        hats: &[usize],
        wavenumbers_per_m: &[f64],
    ) -> Result<SkinCompliance, TissueError> {
        self.skin_compliance_along(hats, None, wavenumbers_per_m)
    }

    /// [`TissueSection::skin_compliance`] with each hat's traction (and the displacement read)
    /// along its own unit vector `directions[i]` (a cuff's normal where it meets the skin), or
    /// the inward normal when `None`: `H_ij = b_iᵀ K⁻¹ b_j` with `b_j` that directed load.
    pub fn skin_compliance_along(
        &self,
        hats: &[usize],
        directions: Option<&[[f64; 2]]>,
        wavenumbers_per_m: &[f64],
    ) -> Result<SkinCompliance, TissueError> {
        if let Some(d) = directions {
            if d.len() != hats.len()
                || d.iter().any(|v| {
                    (v[0] * v[0] + v[1] * v[1] - 1.0).abs() >= 1e-9
                        || !v.iter().all(|x| x.is_finite())
                })
            {
                return Err(invalid(
                    "directions",
                    d.len() as f64,
                    "one unit vector per hat",
                ));
            }
        }
        let n_hats = 2 * self.mesh().skin.len();
        let mut sorted = hats.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        if hats.len() < 2 || sorted.len() != hats.len() || sorted[sorted.len() - 1] >= n_hats {
            return Err(invalid(
                "hats",
                hats.len() as f64,
                &format!("at least two distinct indices below {n_hats}, in order round the skin"),
            ));
        }
        let loads: Vec<Vec<f64>> = hats
            .iter()
            .enumerate()
            .map(|(i, &j)| self.hat_load_along(j, directions.map(|d| d[i])))
            .collect();
        let support: Vec<Vec<(usize, f64)>> = loads
            .iter()
            .map(|b| {
                b.iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .map(|(r, v)| (r, *v))
                    .collect()
            })
            .collect();
        let matrices: Result<Vec<Vec<f64>>, TissueError> = wavenumbers_per_m
            .par_iter()
            .map(|&k| {
                let fact = self.factorise(k)?;
                let n = self.n_free();
                let mut x = Mat::from_fn(n, loads.len(), |i, j| loads[j][i]);
                fact.solve_in_place(&mut x);
                let m = loads.len();
                let mut h = vec![0.0; m * m];
                // a hat's load touches the few dofs of its edges: H_ij = Σ_{r ∈ b_i} b_i[r] X_rj
                for (i, b) in support.iter().enumerate() {
                    for j in 0..m {
                        h[i * m + j] = b.iter().map(|&(r, v)| v * x[(r, j)]).sum();
                    }
                }
                // symmetrise the rounding
                for i in 0..m {
                    for j in 0..i {
                        let s = 0.5 * (h[i * m + j] + h[j * m + i]);
                        h[i * m + j] = s;
                        h[j * m + i] = s;
                    }
                }
                Ok(h)
            })
            .collect();
        Ok(SkinCompliance {
            hats: hats.to_vec(),
            wavenumbers_per_m: wavenumbers_per_m.to_vec(),
            matrices: matrices?,
        })
    }
}
