//! The Pasternak rung on the unrolled cuff grid: `H = diag(k A_i) + G L` as a matrix-free
//! operator, its line preconditioner and its upper triangle for Clarabel. The QP it poses is
//! solved in [`super::active_set`].
//!
//! # Pasternak on the grid
//!
//! `L` is the stiffness of `∫ (∇w)² dA` with forward differences on the links of the 5-point
//! stencil: an arc link between neighbours carries `G Δz/Δs`, an axial link `G Δs/Δz`. Links
//! that would cross the grid's boundary do not exist: the free (zero normal derivative) edge.
//! Constraints are only written for cells with `δ_i > 0`: `H` is an M-matrix, so `w = H⁻¹λ ≥ 0`
//! and bounds `w_i ≥ δ_i ≤ 0` are never active. After Clarabel the active set is polished:
//! `w_A = δ_A`, `H_FF w_F = −H_FA δ_A` by Jacobi-preconditioned CG, `λ = H w`, kept when it
//! satisfies `λ_A ≥ 0`, `w_F ≥ δ_F` (exact complementarity).
//!
//! Units: SI (m, Pa, N/m).

use clarabel::algebra::CscMatrix;

use crate::ladder::cg::jacobi;

/// Link-stiffness ratio from which the Pasternak CGs use the line preconditioner (measured: at
/// 0.125 × 0.5 mm cells, ratio 16, it cut h3's Reference solve from 18.4 to 7.7 s).
const LINE_PRECONDITION_ANISOTROPY: f64 = 8.0;

/// Pasternak `H = diag(k A) + G L` on the grid (module docs), as a matrix-free operator.
#[derive(Debug, Clone)]
pub(crate) struct PasternakGrid {
    pub(crate) n_arc: usize,
    pub(crate) n_axial: usize,
    pub(crate) k: f64,
    /// Link stiffnesses `G Δz/Δs` (arc) and `G Δs/Δz` (axial) [N/m].
    pub(crate) link_arc: f64,
    pub(crate) link_axial: f64,
}

impl PasternakGrid {
    /// `out ← H w` for cell areas `areas`.
    pub(crate) fn apply(&self, areas: &[f64], w: &[f64], out: &mut [f64]) {
        let (na, nz) = (self.n_arc, self.n_axial);
        for j in 0..nz {
            for i in 0..na {
                let c = j * na + i;
                let mut v = self.k * areas[c] * w[c];
                if i > 0 {
                    v += self.link_arc * (w[c] - w[c - 1]);
                }
                if i + 1 < na {
                    v += self.link_arc * (w[c] - w[c + 1]);
                }
                if j > 0 {
                    v += self.link_axial * (w[c] - w[c - na]);
                }
                if j + 1 < nz {
                    v += self.link_axial * (w[c] - w[c + na]);
                }
                out[c] = v;
            }
        }
    }

    /// Diagonal of `H`.
    pub(crate) fn diag(&self, areas: &[f64], c: usize) -> f64 {
        let (na, nz) = (self.n_arc, self.n_axial);
        let (i, j) = (c % na, c / na);
        let links = (i > 0) as usize + (i + 1 < na) as usize;
        let axial = (j > 0) as usize + (j + 1 < nz) as usize;
        self.k * areas[c] + links as f64 * self.link_arc + axial as f64 * self.link_axial
    }

    /// Line preconditioner `z = T⁻¹ r` on the cells of `mask`: `T` keeps `H_FF`'s diagonal and
    /// its couplings along the grid direction with the stiffer links (arc when
    /// `G Δz/Δs ≥ G Δs/Δz`), so each line of free cells is a tridiagonal system solved exactly
    /// (Thomas). Block-diagonal and SPD (`H` is a diagonally dominant M-matrix), it removes the
    /// stiff direction from the CG's condition number: on anisotropic cells (0.125 × 0.5 mm)
    /// that is most of it.
    /// Below [`LINE_PRECONDITION_ANISOTROPY`] it is plain Jacobi (the line sweeps cost more
    /// than they save: h3 Pasternak at 2 × 5 and 1 × 1.25 mm cells ran as fast or faster).
    /// `scratch` holds the Thomas sweep's coefficients (any contents; it is resized to a line,
    /// and every entry is written before it is read).
    pub(crate) fn line_precondition(
        &self,
        areas: &[f64],
        (mask, r, z): (&[bool], &[f64], &mut [f64]),
        scratch: &mut Vec<f64>,
    ) {
        let (na, nz) = (self.n_arc, self.n_axial);
        let ratio = self.link_arc.max(self.link_axial)
            / self.link_arc.min(self.link_axial).max(f64::MIN_POSITIVE);
        if ratio < LINE_PRECONDITION_ANISOTROPY {
            jacobi(&|c| self.diag(areas, c), mask, r, z);
            return;
        }
        let along_arc = self.link_arc >= self.link_axial;
        let (lines, len, link) = if along_arc {
            (nz, na, self.link_arc)
        } else {
            (na, nz, self.link_axial)
        };
        let cell = |line: usize, k: usize| {
            if along_arc {
                line * na + k
            } else {
                k * na + line
            }
        };
        scratch.resize(len, 0.0);
        let c_prime = &mut scratch[..];
        for line in 0..lines {
            // forward sweep over the line; a masked-out cell breaks it into independent segments
            let mut prev_free = false;
            for k in 0..len {
                let c = cell(line, k);
                if !mask[c] {
                    z[c] = 0.0;
                    prev_free = false;
                    continue;
                }
                let a = if prev_free { -link } else { 0.0 };
                let b = self.diag(areas, c);
                let next_free = k + 1 < len && mask[cell(line, k + 1)];
                let cu = if next_free { -link } else { 0.0 };
                let (cp_prev, zp_prev) = if prev_free {
                    (c_prime[k - 1], z[cell(line, k - 1)])
                } else {
                    (0.0, 0.0)
                };
                let m = b - a * cp_prev;
                c_prime[k] = cu / m;
                z[c] = (r[c] - a * zp_prev) / m;
                prev_free = true;
            }
            // back substitution
            for k in (0..len.saturating_sub(1)).rev() {
                let c = cell(line, k);
                if mask[c] && mask[cell(line, k + 1)] {
                    z[c] -= c_prime[k] * z[cell(line, k + 1)];
                }
            }
        }
    }

    /// Upper triangle of `H / scale` in CSC form (columns in cell order).
    pub(crate) fn upper_csc(&self, areas: &[f64], scale: f64) -> CscMatrix<f64> {
        let (na, n) = (self.n_arc, self.n_arc * self.n_axial);
        let mut colptr = Vec::with_capacity(n + 1);
        let mut rowval = Vec::with_capacity(3 * n);
        let mut nzval = Vec::with_capacity(3 * n);
        colptr.push(0);
        for c in 0..n {
            let (i, j) = (c % na, c / na);
            if j > 0 {
                rowval.push(c - na);
                nzval.push(-self.link_axial / scale);
            }
            if i > 0 {
                rowval.push(c - 1);
                nzval.push(-self.link_arc / scale);
            }
            rowval.push(c);
            nzval.push(self.diag(areas, c) / scale);
            colptr.push(rowval.len());
        }
        CscMatrix::new(n, n, colptr, rowval, nzval)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A Pasternak grid of `na × nz` cells `ds × dz` with `k = 2e8 Pa/m` and shear `g` (N/m).
    pub(crate) fn pasternak_grid(na: usize, nz: usize, ds: f64, dz: f64, g: f64) -> PasternakGrid {
        PasternakGrid {
            n_arc: na,
            n_axial: nz,
            k: 2e8,
            link_arc: g * dz / ds,
            link_axial: g * ds / dz,
        }
    }

    #[test]
    fn line_preconditioner_solves_each_masked_line_exactly() {
        for (ds, dz) in [(0.125e-3, 0.5e-3), (0.5e-3, 0.125e-3)] {
            let (na, nz) = (17, 9);
            let grid = pasternak_grid(na, nz, ds, dz, 800.0);
            let n = na * nz;
            let areas = vec![ds * dz; n];
            let mask: Vec<bool> = (0..n).map(|c| (c * 7) % 5 != 0).collect();
            let r: Vec<f64> = (0..n).map(|c| ((c * 13) % 11) as f64 - 4.5).collect();
            let mut z = vec![f64::NAN; n];
            grid.line_precondition(&areas, (&mask, &r, &mut z), &mut Vec::new());
            let along_arc = grid.link_arc >= grid.link_axial;
            let link = grid.link_arc.max(grid.link_axial);
            for c in 0..n {
                if !mask[c] {
                    assert_eq!(z[c], 0.0);
                    continue;
                }
                let (i, j) = (c % na, c / na);
                let neighbours: Vec<usize> = if along_arc {
                    [(i > 0).then(|| c - 1), (i + 1 < na).then(|| c + 1)]
                        .into_iter()
                        .flatten()
                        .collect()
                } else {
                    [(j > 0).then(|| c - na), (j + 1 < nz).then(|| c + na)]
                        .into_iter()
                        .flatten()
                        .collect()
                };
                let mut tz = grid.diag(&areas, c) * z[c];
                for m in neighbours {
                    if mask[m] {
                        tz -= link * z[m];
                    }
                }
                assert!(
                    (tz - r[c]).abs() < 1e-12 * 5.0,
                    "cell {c}: T z = {tz}, r = {}",
                    r[c]
                );
            }
        }
    }
}
