//! The ladder's rungs on the unrolled cuff grid (arc length × axial length): a 2D surface
//! compliance operator for the layered-elastic and half-space rungs, Pasternak/Vlasov as a
//! sparse QP on the same grid, and [`CuffContact`], the one entry point the scene solve calls.
//!
//! # Contact of a rigid limb on the foam (all rungs)
//!
//! Cells `i` of a regular `n_arc × n_axial` grid (arc-fastest, `i = j n_arc + i_arc`), sizes
//! `Δs × Δz`, areas `A_i`, rigid overlap `δ_i` [m] (positive where the undeformed foam surface
//! lies inside the limb). The foam surface deflection `u_i` (into the foam) must satisfy
//!
//! ```text
//!     u_i ≥ δ_i,    p_i ≥ 0,    p_i (u_i − δ_i) = 0.
//! ```
//!
//! * Winkler: `u_i = p_i/k`, so `p_i = k δ_i⁺`, `k = 1/Σ h/M` ([`super::winkler`]).
//! * Layered elastic / half-space: `u = C p` with the influence coefficients below; solved by
//!   the projected conjugate gradient of [`super::contact`] (Polonsky & Keer 1999) with
//!   `z_i = D − δ_i`, `D = max δ`, warm-started from the previous pressures.
//! * Pasternak: `min ½ wᵀ H w` subject to `w_i ≥ δ_i`, `H = diag(k A_i) + G L` (DESIGN §2);
//!   the multipliers are the cell forces, `p_i = λ_i / A_i`.
//!
//! # Influence coefficients `C(Δi, Δj)` [m/Pa]
//!
//! Displacement at the centre of a cell offset by `(x, y) = (Δi Δs, Δj Δz)` from a cell that
//! carries unit uniform pressure. The point-force response of the surface is
//! `c(r) = (1/2π) ∫₀^∞ g(ξ) J₀(ξr) ξ dξ = (1/(πE*)) ∫₀^∞ K(ξ) J₀(ξr) dξ` (`g = 2K/(E*ξ)`,
//! [`super::kernel`]). It is split into two closed-form parts and a smooth remainder:
//!
//! ```text
//!     c(r) = (1/(πE*)) [ 1/r − 1/√(r² + a²) ] + R(r),      a = 2 h₁ (top layer thickness)
//!     R(r) = (1/(πE*)) ∫₀^∞ (K(ξ) − 1 + e^{−aξ}) J₀(ξr) dξ
//! ```
//!
//! using `∫₀^∞ J₀(ξr) dξ = 1/r` and `∫₀^∞ e^{−aξ} J₀(ξr) dξ = 1/√(r² + a²)`. `K = 1` (the
//! half-space) leaves only `1/(πE* r)`: Boussinesq. Over a rectangle both closed-form parts
//! integrate exactly (Love 1929; Johnson, *Contact Mechanics* 1985, §3.2 eq. 3.25 for `a = 0`;
//! the `a > 0` primitive is the potential of a rectangular plate):
//!
//! ```text
//!     ∫∫ dx dy / √(x² + y² + a²) = [F_a]  (double difference over the corners),
//!     F_a(x, y) = x asinh(y/√(x²+a²)) + y asinh(x/√(y²+a²)) − a atan(xy / (a √(x²+y²+a²)))
//! ```
//!
//! Why not the plain half-space correction `g − g_hs`: it is smooth in `ξ`, but in real space it
//! tends to `−1/(πE* r)` far away (it must cancel the half-space tail of a bonded layer, whose
//! response decays exponentially), which a point-value or low-order cell quadrature cannot
//! carry for cells larger than the layer. Subtracting `1/√(r² + a²)` as well leaves a
//! remainder that is bounded and smooth at the origin and `O(a²/r³)` far away.
//!
//! The remainder's integrand is analytic on `[0, ∞)`, vanishes at `ξ = 0` (`K(0) = 0`) and
//! decays like `e^{−2ξh₁}`, so `R` is smooth everywhere (finite at `r = 0`) and varies on the
//! scale of `h₁`; it is tabulated once on `r ∈ [0, r_max]` by 8-point Gauss–Legendre panels
//! half an oscillation period wide and interpolated with 4-point Lagrange cubics. Its cell
//! integral is taken with 4 × 4 Gauss points per sub-cell, sub-cells no larger than `h₁`, so it
//! stays accurate even when cells are much larger than the layer (the thin-layer limit, where
//! the coefficient sum must reach `Σ h/M`). Beyond `r_cut = 50 b` (`b` total thickness) the
//! bonded layer's response has decayed like `e^{−0.7 r/b}` (the nearest pole of `g` at
//! `ν → ½`; faster for compressible layers) to below 1e-15 of the near field, and the
//! coefficient is set to zero. Error budget (asserted in the unit tests): the sum of all
//! coefficients reproduces `g(0) = Σ h/M` to 1e-7, also with cells 4–10 × the layer
//! thickness; summed along the axis the coefficients reproduce the plane-strain strip
//! coefficients of [`super::influence`] to 1e-6 of `C₀` (ν = 0.05, 0.3, 0.45); a table of half
//! the density interpolates the full one to 1e-4 of `R(0)` (so ≈ 6e-6 at the density used).
//! Collocation (displacement at the receiving cell's centre, not its average) is the usual BEM
//! choice and is what the Hertz check measures.
//!
//! # Free foam edges and the zero padding
//!
//! The grid is the whole foam; the elastic operator is applied as a **zero-padded** 2D FFT
//! convolution (padded sizes `≥ 2n − 1` in both directions, so the convolution is exactly
//! the aperiodic sum over the grid): no pressure is ever applied outside the grid. What lies
//! beyond the grid is *unloaded surface of the same layer*, not a cut face: the operator is the
//! compliance of a laterally unbounded layer loaded only on the grid. Where the contact ends
//! inside the foam this is exact. Where a contact runs into the foam's edge the model sees a
//! flat-punch edge, so the pressure *rises* in the last cells of a compressible layer (the
//! unloaded foam beyond is dragged down in shear) instead of the drop a truly cut,
//! laterally free foam would show; for a near-incompressible layer the squeeze-flow drop
//! over a few thicknesses dominates and the pressure falls towards the edge. The Pasternak
//! rung's free edge (no shear link across the boundary, the natural condition `G ∂w/∂n = 0` of
//! Vlasov's energy) models a cut foam: a uniform overlap gives `p = k δ` up to the edge.
//! Curvature of the cuff is neglected (flat unrolled layer): valid while the foam radius is
//! much larger than the layer thickness and the contact width.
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
//! # Tangent (pressure sensitivity)
//!
//! On a fixed contact set `A` (cells with `p > 0`): Winkler `dp = k 1[δ>0] v`; elastic
//! `C_AA dp_A = v_A` (CG with the same FFT operator), `dp = 0` off `A`; Pasternak
//! `dw_A = v_A`, `H_FF dw_F = −H_FA v_A`, `dp_A = (H dw)_A / A`. Exact except where a cell
//! enters or leaves the contact (a kink of `p(δ)`).
//!
//! Units: SI (m, Pa, N).

use std::f64::consts::PI;
use std::sync::Arc;

use clarabel::algebra::CscMatrix;
use rustfft::{num_complex::Complex, Fft, FftPlanner};

use super::auto::choose_for_layers;
use super::contact::{self, Control, PcgSettings};
use super::influence::ComplianceOperator;
use super::kernel::Compliance;
use super::pasternak::{lower_bounded_qp, vlasov_parameters};
use super::special::{bessel_j0, gauss_legendre};
use super::winkler::winkler_modulus;
use super::LadderError;
use crate::material::plane_strain_modulus;
use crate::material::Layer;
use crate::SolveStatus;
use crate::{Fidelity, Model};

/// Coefficients beyond this many total thicknesses are zero (module docs).
const REMAINDER_CUTOFF_THICKNESSES: f64 = 50.0;
/// The remainder is integrated up to `ξ h₁ = ` this (`e^{−40}` left).
const REMAINDER_XI_H: f64 = 20.0;
/// Table points per top-layer thickness.
const TABLE_POINTS_PER_THICKNESS: f64 = 16.0;
/// Largest remainder table.
const MAX_TABLE_POINTS: usize = 200_000;
/// Gauss points per sub-cell and direction for the remainder's cell integral.
const CELL_GAUSS: usize = 4;
/// Largest number of sub-cells per direction.
const MAX_SUBCELLS: usize = 16;
/// Largest grid the operator accepts (cells).
pub const MAX_CELLS: usize = 4_000_000;
/// Relative residual at which the tangent CG solves stop.
const TANGENT_TOLERANCE: f64 = 1e-11;
/// Link-stiffness ratio from which the Pasternak CGs use the line preconditioner (measured: at
/// 0.125 × 0.5 mm cells, ratio 16, it cut h3's Reference solve from 18.4 to 7.7 s).
const LINE_PRECONDITION_ANISOTROPY: f64 = 8.0;
/// Active-set passes of the Pasternak polishing.
const MAX_POLISH_PASSES: usize = 20;
/// Relative slack accepted when checking the polished Pasternak solution.
const POLISH_SLACK: f64 = 1e-9;

/// `F_a(x, y)` of the module docs (`a ≥ 0`), finite and continuous at `x = 0`, `y = 0`.
fn rect_primitive(x: f64, y: f64, a: f64) -> f64 {
    let tx = if x == 0.0 {
        0.0
    } else {
        x * (y / (x * x + a * a).sqrt()).asinh()
    };
    let ty = if y == 0.0 {
        0.0
    } else {
        y * (x / (y * y + a * a).sqrt()).asinh()
    };
    let ta = if a == 0.0 {
        0.0
    } else {
        a * (x * y / (a * (x * x + y * y + a * a).sqrt())).atan()
    };
    tx + ty - ta
}

/// `∫∫ dx' dy' / √(x'² + y'² + a²)` over `[x − hx, x + hx] × [y − hy, y + hy]`.
pub fn rect_integral(x: f64, y: f64, hx: f64, hy: f64, a: f64) -> f64 {
    rect_primitive(x + hx, y + hy, a)
        - rect_primitive(x - hx, y + hy, a)
        - rect_primitive(x + hx, y - hy, a)
        + rect_primitive(x - hx, y - hy, a)
}

/// The remainder `R(r)` of the module docs on a uniform table, with cubic interpolation.
struct RemainderTable {
    dr: f64,
    values: Vec<f64>,
}

impl RemainderTable {
    fn new(c: &Compliance, a: f64, h_top: f64, r_max: f64) -> Self {
        let e_star = c.e_star_top();
        let b = c.total_thickness();
        let dr = (h_top.min(r_max.max(f64::MIN_POSITIVE)) / TABLE_POINTS_PER_THICKNESS)
            .max(r_max / MAX_TABLE_POINTS as f64);
        let m = (r_max / dr).ceil() as usize + 4;
        let xi_max = REMAINDER_XI_H / h_top;
        let width = (PI / r_max.max(dr)).min(1.0 / b).min(1.0 / a);
        let panels = ((xi_max / width).ceil() as usize).max(1);
        let gl = gauss_legendre(8);
        let mut nodes = Vec::with_capacity(panels * gl.len());
        for pnl in 0..panels {
            let lo = pnl as f64 * width;
            for &(x, w) in &gl {
                let xi = lo + 0.5 * width * (x + 1.0);
                let f = c.k(xi) - 1.0 + (-a * xi).exp();
                let weight = 0.5 * width * w * f / (PI * e_star);
                if weight.is_finite() && weight != 0.0 {
                    nodes.push((xi, weight));
                }
            }
        }
        let values = (0..m)
            .map(|k| {
                let r = k as f64 * dr;
                nodes.iter().map(|&(xi, w)| w * bessel_j0(xi * r)).sum()
            })
            .collect();
        Self { dr, values }
    }

    /// `R(r)`, `r ≥ 0`, by 4-point Lagrange interpolation (`R` is even in `r`).
    fn eval(&self, r: f64) -> f64 {
        let s = r / self.dr;
        let last = self.values.len() as isize - 1;
        let k = (s.floor() as isize).clamp(0, (last - 2).max(0));
        let t = s - k as f64;
        let at = |i: isize| -> f64 {
            let i = i.abs().min(last);
            self.values[i as usize]
        };
        let (f0, f1, f2, f3) = (at(k - 1), at(k), at(k + 1), at(k + 2));
        // Lagrange on nodes −1, 0, 1, 2.
        -f0 * t * (t - 1.0) * (t - 2.0) / 6.0 + f1 * (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
            - f2 * (t + 1.0) * t * (t - 2.0) / 2.0
            + f3 * (t + 1.0) * t * (t - 1.0) / 6.0
    }
}

/// Influence coefficients `C(Δi, Δj)` for `0 ≤ Δi < n_arc`, `0 ≤ Δj < n_axial`, stored
/// `Δj n_arc + Δi` [m/Pa] (module docs). The kernel is even in both offsets.
pub fn influence_coefficients(
    c: &Compliance,
    ds: f64,
    dz: f64,
    n_arc: usize,
    n_axial: usize,
) -> Vec<f64> {
    let e_star = c.e_star_top();
    let (hx, hy) = (0.5 * ds, 0.5 * dz);
    let mut out = vec![0.0; n_arc * n_axial];
    match c {
        Compliance::HalfSpace { .. } => {
            for dj in 0..n_axial {
                for di in 0..n_arc {
                    let (x, y) = (di as f64 * ds, dj as f64 * dz);
                    out[dj * n_arc + di] = rect_integral(x, y, hx, hy, 0.0) / (PI * e_star);
                }
            }
        }
        Compliance::Layered { layers } => {
            let h_top = layers.first().map(|l| l.thickness_m).unwrap_or(0.0);
            let b = c.total_thickness();
            let a = 2.0 * h_top;
            let r_cut = REMAINDER_CUTOFF_THICKNESSES * b;
            let diag = (((n_arc.max(1) - 1) as f64 * ds).powi(2)
                + ((n_axial.max(1) - 1) as f64 * dz).powi(2))
            .sqrt();
            let r_max = diag.min(r_cut) + ds.hypot(dz);
            let table = RemainderTable::new(c, a, h_top, r_max);
            let sub_s = ((ds / h_top).ceil() as usize).clamp(1, MAX_SUBCELLS);
            let sub_z = ((dz / h_top).ceil() as usize).clamp(1, MAX_SUBCELLS);
            let gl = gauss_legendre(CELL_GAUSS);
            let points = |h: f64, sub: usize| -> Vec<(f64, f64)> {
                let w_sub = 2.0 * h / sub as f64;
                let mut v = Vec::with_capacity(sub * gl.len());
                for k in 0..sub {
                    let lo = -h + k as f64 * w_sub;
                    for &(x, w) in &gl {
                        v.push((lo + 0.5 * w_sub * (x + 1.0), 0.5 * w_sub * w));
                    }
                }
                v
            };
            let qs = points(hx, sub_s);
            let qz = points(hy, sub_z);
            for dj in 0..n_axial {
                for di in 0..n_arc {
                    let (x, y) = (di as f64 * ds, dj as f64 * dz);
                    if x.hypot(y) > r_cut {
                        continue;
                    }
                    let closed = (rect_integral(x, y, hx, hy, 0.0)
                        - rect_integral(x, y, hx, hy, a))
                        / (PI * e_star);
                    let mut rem = 0.0;
                    for &(qy, wy) in &qz {
                        for &(qx, wx) in &qs {
                            rem += wx * wy * table.eval((x - qx).hypot(y - qy));
                        }
                    }
                    out[dj * n_arc + di] = closed + rem;
                }
            }
        }
    }
    out
}

/// Smallest `m ≥ n` whose prime factors are 2, 3, 5 and 7 (fast FFT sizes).
fn fast_len(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5, 7] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// The 2D compliance operator `u = C p` on an `n_arc × n_axial` grid, applied by a
/// zero-padded FFT convolution (row FFTs along the arc, then batched column FFTs).
pub struct GridOperator {
    n_arc: usize,
    n_axial: usize,
    /// Padded sizes.
    pa: usize,
    pz: usize,
    coeffs: Vec<f64>,
    /// Kernel spectrum in column-major (`[arc][axial]`) layout, scaled by `1/(pa pz)`; real
    /// because the kernel is even.
    spectrum: Vec<f64>,
    fwd_a: Arc<dyn Fft<f64>>,
    inv_a: Arc<dyn Fft<f64>>,
    fwd_z: Arc<dyn Fft<f64>>,
    inv_z: Arc<dyn Fft<f64>>,
    rows: Vec<Complex<f64>>,
    cols: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl GridOperator {
    /// Operator for the compliance `c` on cells `ds × dz` [m].
    pub fn new(c: &Compliance, ds: f64, dz: f64, n_arc: usize, n_axial: usize) -> Self {
        let coeffs = influence_coefficients(c, ds, dz, n_arc, n_axial);
        Self::from_coefficients(coeffs, n_arc, n_axial)
    }

    /// Operator for given quadrant coefficients `C(Δi, Δj)` (stored `Δj n_arc + Δi`).
    pub fn from_coefficients(coeffs: Vec<f64>, n_arc: usize, n_axial: usize) -> Self {
        let pa = fast_len(2 * n_arc - 1);
        let pz = fast_len(2 * n_axial - 1);
        let mut planner = FftPlanner::new();
        let fwd_a = planner.plan_fft_forward(pa);
        let inv_a = planner.plan_fft_inverse(pa);
        let fwd_z = planner.plan_fft_forward(pz);
        let inv_z = planner.plan_fft_inverse(pz);
        let scratch_len = [&fwd_a, &inv_a, &fwd_z, &inv_z]
            .iter()
            .map(|f| f.get_inplace_scratch_len())
            .max()
            .unwrap_or(0);
        let zero = Complex::new(0.0, 0.0);
        let mut op = Self {
            n_arc,
            n_axial,
            pa,
            pz,
            coeffs,
            spectrum: vec![0.0; pa * pz],
            fwd_a,
            inv_a,
            fwd_z,
            inv_z,
            rows: vec![zero; pz * pa],
            cols: vec![zero; pa * pz],
            scratch: vec![zero; scratch_len],
        };
        // The wrapped kernel on the full padded grid, rows of length pa.
        let wrap = |k: usize, n: usize, p: usize| -> Option<usize> {
            if k < n {
                Some(k)
            } else if k > p - n {
                Some(p - k)
            } else {
                None
            }
        };
        for kz in 0..pz {
            for ka in 0..pa {
                let v = match (wrap(ka, n_arc, pa), wrap(kz, n_axial, pz)) {
                    (Some(di), Some(dj)) => op.coeffs[dj * n_arc + di],
                    _ => 0.0,
                };
                op.rows[kz * pa + ka] = Complex::new(v, 0.0);
            }
        }
        op.fwd_a.process_with_scratch(&mut op.rows, &mut op.scratch);
        for kz in 0..pz {
            for ka in 0..pa {
                op.cols[ka * pz + kz] = op.rows[kz * pa + ka];
            }
        }
        op.fwd_z.process_with_scratch(&mut op.cols, &mut op.scratch);
        let scale = 1.0 / (pa * pz) as f64;
        for (s, v) in op.spectrum.iter_mut().zip(&op.cols) {
            *s = v.re * scale;
        }
        op.rows.truncate(n_axial * pa);
        op
    }

    /// `C(Δi, Δj)` for `|Δi| < n_arc`, `|Δj| < n_axial` [m/Pa].
    pub fn coefficient(&self, di: usize, dj: usize) -> f64 {
        self.coeffs[dj * self.n_arc + di]
    }

    /// `u ← C p` by the direct double sum (O(n²); for checks).
    pub fn apply_direct(&self, p: &[f64], u: &mut [f64]) {
        let (na, nz) = (self.n_arc, self.n_axial);
        for j in 0..nz {
            for i in 0..na {
                let mut s = 0.0;
                for jj in 0..nz {
                    for ii in 0..na {
                        s += self.coeffs[j.abs_diff(jj) * na + i.abs_diff(ii)] * p[jj * na + ii];
                    }
                }
                u[j * na + i] = s;
            }
        }
    }
}

impl ComplianceOperator for GridOperator {
    fn len(&self) -> usize {
        self.n_arc * self.n_axial
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        let (na, nz, pa, pz) = (self.n_arc, self.n_axial, self.pa, self.pz);
        let zero = Complex::new(0.0, 0.0);
        for j in 0..nz {
            let row = &mut self.rows[j * pa..(j + 1) * pa];
            for (i, v) in row.iter_mut().enumerate() {
                *v = if i < na {
                    Complex::new(p[j * na + i], 0.0)
                } else {
                    zero
                };
            }
        }
        self.fwd_a
            .process_with_scratch(&mut self.rows, &mut self.scratch);
        for ka in 0..pa {
            let col = &mut self.cols[ka * pz..(ka + 1) * pz];
            for (kz, v) in col.iter_mut().enumerate() {
                *v = if kz < nz {
                    self.rows[kz * pa + ka]
                } else {
                    zero
                };
            }
        }
        self.fwd_z
            .process_with_scratch(&mut self.cols, &mut self.scratch);
        for (v, s) in self.cols.iter_mut().zip(&self.spectrum) {
            *v *= *s;
        }
        self.inv_z
            .process_with_scratch(&mut self.cols, &mut self.scratch);
        for j in 0..nz {
            for ka in 0..pa {
                self.rows[j * pa + ka] = self.cols[ka * pz + j];
            }
        }
        self.inv_a
            .process_with_scratch(&mut self.rows, &mut self.scratch);
        for j in 0..nz {
            for i in 0..na {
                u[j * na + i] = self.rows[j * pa + i].re;
            }
        }
    }

    fn diagonal(&self, _i: usize) -> f64 {
        self.coeffs.first().copied().unwrap_or(0.0)
    }
}

/// Pasternak `H = diag(k A) + G L` on the grid (module docs), as a matrix-free operator.
#[derive(Debug, Clone)]
struct PasternakGrid {
    n_arc: usize,
    n_axial: usize,
    k: f64,
    /// Link stiffnesses `G Δz/Δs` (arc) and `G Δs/Δz` (axial) [N/m].
    link_arc: f64,
    link_axial: f64,
}

impl PasternakGrid {
    /// `out ← H w` for cell areas `areas`.
    fn apply(&self, areas: &[f64], w: &[f64], out: &mut [f64]) {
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
    fn diag(&self, areas: &[f64], c: usize) -> f64 {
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
    fn line_precondition(&self, areas: &[f64], mask: &[bool], r: &[f64], z: &mut [f64]) {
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
        let mut c_prime = vec![0.0; len];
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
    fn upper_csc(&self, areas: &[f64], scale: f64) -> CscMatrix<f64> {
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

/// Conjugate gradient for `M x = b` restricted to the cells where `mask` is true (`x = 0`
/// elsewhere), `M` applied by `apply(x, out)`; Jacobi preconditioner `diag`. Starts from `x`.
/// Returns (iterations, relative residual).
fn masked_cg(
    apply: impl FnMut(&[f64], &mut [f64]),
    diag: &dyn Fn(usize) -> f64,
    mask: &[bool],
    b: &[f64],
    x: &mut [f64],
    max_iterations: usize,
) -> (usize, f64) {
    masked_pcg(
        apply,
        |r, z| jacobi(diag, mask, r, z),
        mask,
        b,
        x,
        max_iterations,
    )
}

/// Jacobi preconditioner on the cells of `mask`: `z_i = r_i / M_ii`, 0 elsewhere.
fn jacobi(diag: &dyn Fn(usize) -> f64, mask: &[bool], r: &[f64], z: &mut [f64]) {
    for i in 0..r.len() {
        z[i] = if mask[i] {
            r[i] / diag(i).max(f64::MIN_POSITIVE)
        } else {
            0.0
        };
    }
}

/// [`masked_cg`] with any symmetric positive definite preconditioner `precond(r, z)` (`z = 0`
/// off the mask).
fn masked_pcg(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    precond: impl Fn(&[f64], &mut [f64]),
    mask: &[bool],
    b: &[f64],
    x: &mut [f64],
    max_iterations: usize,
) -> (usize, f64) {
    let n = b.len();
    let mut r = vec![0.0; n];
    let mut ap = vec![0.0; n];
    for i in 0..n {
        if !mask[i] {
            x[i] = 0.0;
        }
    }
    apply(x, &mut ap);
    let mut bnorm = 0.0;
    for i in 0..n {
        r[i] = if mask[i] { b[i] - ap[i] } else { 0.0 };
        if mask[i] {
            bnorm += b[i] * b[i];
        }
    }
    let bnorm = bnorm.sqrt();
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return (0, 0.0);
    }
    let mut z = vec![0.0; n];
    precond(&r, &mut z);
    let mut d = z.clone();
    let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
    let mut rel = r.iter().map(|v| v * v).sum::<f64>().sqrt() / bnorm;
    for it in 0..max_iterations {
        if rel < TANGENT_TOLERANCE {
            return (it, rel);
        }
        apply(&d, &mut ap);
        let dad: f64 = (0..n).filter(|&i| mask[i]).map(|i| d[i] * ap[i]).sum();
        if dad.is_nan() || dad <= 0.0 {
            return (it, rel);
        }
        let alpha = rz / dad;
        for i in 0..n {
            if mask[i] {
                x[i] += alpha * d[i];
                r[i] -= alpha * ap[i];
            }
        }
        precond(&r, &mut z);
        let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            d[i] = z[i] + beta * d[i];
        }
        rel = r.iter().map(|v| v * v).sum::<f64>().sqrt() / bnorm;
    }
    (max_iterations, rel)
}

/// The rung [`super::auto`]'s validity rules pick for a foam stack (top first) under a contact
/// patch whose narrower in-plane dimension is `contact_width_m` [m] (full width: the rules use
/// the half-width), with the reason in words. A width that is not positive and finite selects
/// `LayeredElastic`.
pub fn auto_model(layers: &[Layer], contact_width_m: f64, fidelity: Fidelity) -> (Model, String) {
    let (m, reason) = choose_for_layers(layers, 0.5 * contact_width_m, fidelity);
    let model = match m {
        Model::Auto => Model::LayeredElastic,
        m => m,
    };
    (model, reason)
}

/// Settings of a cuff solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuffSolveSettings {
    /// Relative tolerance of the elastic projected CG (`Σ A|Δp| / Σ A p`; default 1e-8, range
    /// 1e-14..1e-2).
    pub tolerance: f64,
    /// Iteration cap of the elastic projected CG and the tangent CG solves (default 5000).
    pub max_iterations: usize,
}

impl Default for CuffSolveSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            max_iterations: 5000,
        }
    }
}

/// How a cuff solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuffSolveReport {
    pub model: Model,
    pub status: SolveStatus,
    pub iterations: usize,
    /// Complementarity residual relative to the largest overlap (elastic: max |gap| on the
    /// contact set and max penetration outside it; Pasternak: the same on the polished
    /// solution, or Clarabel's primal/dual residual when polishing was not accepted;
    /// Winkler: 0).
    pub residual: f64,
    /// Cells with `p > 0`.
    pub n_active: usize,
    /// `Σ A_i p_i` [N].
    pub force_n: f64,
}

enum Rung {
    Winkler { k: f64 },
    Pasternak(PasternakGrid),
    Elastic(Box<GridOperator>),
}

/// Contact of a rigid limb on one cuff's foam grid, for one rung of the ladder. Built once per
/// cuff (influence coefficients, FFT plans, workspaces); [`CuffContact::solve`] is called per
/// pose and warm-starts from the previous pressures.
pub struct CuffContact {
    model: Model,
    n_arc: usize,
    n_axial: usize,
    rung: Rung,
    settings: CuffSolveSettings,
    /// Pressures of the last solve [Pa].
    last_pressure: Vec<f64>,
    /// Areas of the last solve [m²].
    last_areas: Vec<f64>,
    /// Overlap of the last solve [m].
    last_overlap: Vec<f64>,
    /// Pasternak: the foam surface deflection `w` of the last solve [m] and the last tangent
    /// solutions `dw` per direction, the CG starting points of the next ones.
    last_deflection: Vec<f64>,
    last_tangents: Vec<Vec<f64>>,
}

fn invalid(field: &str, value: f64, valid: &str) -> LadderError {
    LadderError::InvalidField {
        field: field.into(),
        value,
        valid: valid.into(),
    }
}

fn check_layers(layers: &[Layer]) -> Result<(), LadderError> {
    if layers.is_empty() {
        return Err(invalid(
            "layers",
            0.0,
            "at least one foam layer (top first) on the rigid shell",
        ));
    }
    for l in layers {
        if !(l.youngs_modulus_pa.is_finite() && l.youngs_modulus_pa > 0.0) {
            return Err(invalid(
                "layer.youngs_modulus",
                l.youngs_modulus_pa,
                "positive and finite [Pa]",
            ));
        }
        if !(l.poisson.is_finite() && l.poisson > -1.0 && l.poisson < 0.5) {
            return Err(invalid("layer.poisson", l.poisson, "in (−1, 0.5)"));
        }
        if !(l.thickness_m.is_finite() && l.thickness_m > 0.0) {
            return Err(invalid(
                "layer.thickness",
                l.thickness_m,
                "positive and finite [m]",
            ));
        }
    }
    Ok(())
}

impl CuffContact {
    /// Build the contact of `model` (a rung, not `Auto`) for foam `layers` (top first, bonded to the rigid shell)
    /// on an `n_arc × n_axial` grid of `ds × dz` cells [m]. `HalfSpace` uses the top layer's
    /// `E`, `ν` as a half-space.
    pub fn new(
        model: Model,
        layers: &[Layer],
        n_arc: usize,
        n_axial: usize,
        ds: f64,
        dz: f64,
    ) -> Result<Self, LadderError> {
        Self::with_settings(
            model,
            layers,
            n_arc,
            n_axial,
            ds,
            dz,
            CuffSolveSettings::default(),
        )
    }

    /// [`CuffContact::new`] with explicit solver settings.
    pub fn with_settings(
        model: Model,
        layers: &[Layer],
        n_arc: usize,
        n_axial: usize,
        ds: f64,
        dz: f64,
        settings: CuffSolveSettings,
    ) -> Result<Self, LadderError> {
        check_layers(layers)?;
        if n_arc == 0 || n_axial == 0 {
            return Err(invalid(
                "grid cells",
                (n_arc * n_axial) as f64,
                "at least one cell around the arc and one along the axis",
            ));
        }
        let n = n_arc.saturating_mul(n_axial);
        if n > MAX_CELLS {
            return Err(invalid(
                "grid cells",
                n as f64,
                &format!("at most {MAX_CELLS} cells per cuff; use larger cells"),
            ));
        }
        for (field, v) in [("d_arc", ds), ("d_axial", dz)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(field, v, "a positive, finite cell size [m]"));
            }
        }
        if !(settings.tolerance.is_finite() && (1e-14..=1e-2).contains(&settings.tolerance)) {
            return Err(invalid("tolerance", settings.tolerance, "in [1e-14, 1e-2]"));
        }
        if settings.max_iterations == 0 {
            return Err(invalid("max_iterations", 0.0, "at least 1"));
        }
        let rung = match model {
            Model::Auto => {
                return Err(LadderError::Unsupported {
                    model: "Auto".into(),
                    reason: "a cuff contact is built for a rung; resolve Auto first (auto_model)"
                        .into(),
                })
            }
            Model::Winkler => Rung::Winkler {
                k: winkler_modulus(layers),
            },
            Model::Pasternak => {
                let (k, g_s) = vlasov_parameters(layers);
                Rung::Pasternak(PasternakGrid {
                    n_arc,
                    n_axial,
                    k,
                    link_arc: g_s * dz / ds,
                    link_axial: g_s * ds / dz,
                })
            }
            Model::LayeredElastic => {
                let c = Compliance::Layered {
                    layers: layers.to_vec(),
                };
                Rung::Elastic(Box::new(GridOperator::new(&c, ds, dz, n_arc, n_axial)))
            }
            Model::HalfSpace => {
                let top = layers[0];
                let c = Compliance::HalfSpace {
                    e_star_pa: plane_strain_modulus(top.youngs_modulus_pa, top.poisson),
                };
                Rung::Elastic(Box::new(GridOperator::new(&c, ds, dz, n_arc, n_axial)))
            }
        };
        Ok(Self {
            model,
            n_arc,
            n_axial,
            rung,
            settings,
            last_pressure: vec![0.0; n],
            last_areas: vec![0.0; n],
            last_overlap: vec![0.0; n],
            last_deflection: vec![0.0; n],
            last_tangents: Vec::new(),
        })
    }

    /// The rung this contact solves.
    pub fn model(&self) -> Model {
        self.model
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.n_arc * self.n_axial
    }

    /// True for a grid without cells (never, after a successful [`CuffContact::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Forget the warm start (the next solve starts cold).
    pub fn reset(&mut self) {
        self.last_pressure.iter_mut().for_each(|v| *v = 0.0);
        self.last_deflection.iter_mut().for_each(|v| *v = 0.0);
        self.last_tangents.clear();
    }

    fn check_field(&self, what: &str, v: &[f64], positive: bool) -> Result<(), LadderError> {
        let n = self.len();
        if v.len() != n {
            return Err(invalid(
                what,
                v.len() as f64,
                &format!("one value per cell ({n} cells)"),
            ));
        }
        if let Some(&bad) = v
            .iter()
            .find(|x| !x.is_finite() || (positive && **x <= 0.0))
        {
            return Err(invalid(
                what,
                bad,
                if positive {
                    "positive and finite in every cell"
                } else {
                    "finite in every cell"
                },
            ));
        }
        Ok(())
    }

    /// Pressures [Pa] for the overlap field `overlap_m` [m] on cells of area `areas_m2` [m²]
    /// (module docs), warm-started from the previous call. `Err` only for a wrong call
    /// (lengths, non-finite values, non-positive areas); a solver that stops early is a status.
    pub fn solve(
        &mut self,
        overlap_m: &[f64],
        areas_m2: &[f64],
        pressures_pa: &mut [f64],
    ) -> Result<CuffSolveReport, LadderError> {
        self.check_field("overlap", overlap_m, false)?;
        self.check_field("areas", areas_m2, true)?;
        let n = self.len();
        if pressures_pa.len() != n {
            return Err(invalid(
                "pressures",
                pressures_pa.len() as f64,
                &format!("one value per cell ({n} cells)"),
            ));
        }
        self.last_areas.copy_from_slice(areas_m2);
        self.last_overlap.copy_from_slice(overlap_m);
        let d_max = overlap_m.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let model = self.model;
        let mut report = CuffSolveReport {
            model,
            status: SolveStatus::NoContact,
            iterations: 0,
            residual: 0.0,
            n_active: 0,
            force_n: 0.0,
        };
        if d_max <= 0.0 {
            pressures_pa.iter_mut().for_each(|p| *p = 0.0);
            self.last_pressure.iter_mut().for_each(|p| *p = 0.0);
            return Ok(report);
        }
        match &mut self.rung {
            Rung::Winkler { k } => {
                for (p, &d) in pressures_pa.iter_mut().zip(overlap_m) {
                    *p = *k * d.max(0.0);
                }
                report.status = SolveStatus::Converged;
                report.iterations = 1;
            }
            Rung::Elastic(op) => {
                let profile: Vec<f64> = overlap_m.iter().map(|d| d_max - d).collect();
                let sol = contact::solve_from(
                    op.as_mut(),
                    areas_m2,
                    &profile,
                    Control::Depth { approach_m: d_max },
                    PcgSettings {
                        tolerance: self.settings.tolerance,
                        max_iterations: self.settings.max_iterations,
                    },
                    Some(&self.last_pressure),
                );
                pressures_pa.copy_from_slice(&sol.pressure);
                report.status = sol.status;
                report.iterations = sol.iterations;
                report.residual = sol.residual;
            }
            Rung::Pasternak(grid) => {
                let (status, iterations, residual) = pasternak_solve(
                    grid,
                    overlap_m,
                    areas_m2,
                    d_max,
                    &self.last_pressure,
                    &mut self.last_deflection,
                    pressures_pa,
                )?;
                report.status = status;
                report.iterations = iterations;
                report.residual = residual;
            }
        }
        self.last_pressure.copy_from_slice(pressures_pa);
        report.n_active = pressures_pa.iter().filter(|&&p| p > 0.0).count();
        report.force_n = areas_m2
            .iter()
            .zip(pressures_pa.iter())
            .map(|(a, p)| a * p)
            .sum();
        if report.n_active == 0 {
            report.status = SolveStatus::NoContact;
        }
        Ok(report)
    }

    /// Tangent of the last [`CuffContact::solve`]: for each overlap-derivative field in
    /// `directions` (one per pose DOF, `∂δ_i/∂q_k`), the pressure response `∂p/∂q_k` [Pa per
    /// unit of `q_k`] on the fixed contact set of that solve (module docs), written into `out`
    /// (resized to one field per cell). The caller forms `∂F/∂q_k = Σ A_i n_i ∂p_i/∂q_k`.
    pub fn pressure_sensitivity(
        &mut self,
        directions: &[Vec<f64>],
        out: &mut Vec<Vec<f64>>,
    ) -> Result<(), LadderError> {
        let n = self.len();
        for d in directions {
            self.check_field("direction", d, false)?;
        }
        out.resize(directions.len(), Vec::new());
        if self.last_tangents.len() != directions.len() {
            self.last_tangents = vec![vec![0.0; n]; directions.len()];
        }
        let active: Vec<bool> = self.last_pressure.iter().map(|&p| p > 0.0).collect();
        let max_it = self.settings.max_iterations;
        for ((v, dp), start) in directions
            .iter()
            .zip(out.iter_mut())
            .zip(self.last_tangents.iter_mut())
        {
            dp.clear();
            dp.resize(n, 0.0);
            match &mut self.rung {
                Rung::Winkler { k } => {
                    for i in 0..n {
                        if self.last_overlap[i] > 0.0 {
                            dp[i] = *k * v[i];
                        }
                    }
                }
                Rung::Elastic(op) => {
                    let c0 = op.diagonal(0);
                    let mut tmp = vec![0.0; n];
                    for i in 0..n {
                        if active[i] {
                            dp[i] = v[i] / c0;
                        }
                    }
                    masked_cg(
                        |x, y| {
                            op.apply(x, &mut tmp);
                            y.copy_from_slice(&tmp);
                        },
                        &|_| c0,
                        &active,
                        v,
                        dp,
                        max_it,
                    );
                }
                Rung::Pasternak(grid) => {
                    // dw_A = v_A; H_FF dw_F = −H_FA v_A; dp_A = (H dw)_A / A.
                    let areas = &self.last_areas;
                    let free: Vec<bool> = active.iter().map(|a| !a).collect();
                    let mut w_a = vec![0.0; n];
                    for i in 0..n {
                        if active[i] {
                            w_a[i] = v[i];
                        }
                    }
                    let mut hw = vec![0.0; n];
                    grid.apply(areas, &w_a, &mut hw);
                    let rhs: Vec<f64> =
                        (0..n).map(|i| if free[i] { -hw[i] } else { 0.0 }).collect();
                    // warm start: the last solve's tangent along this direction
                    let w_f = start;
                    masked_pcg(
                        |x, y| grid.apply(areas, x, y),
                        |r, z| grid.line_precondition(areas, &free, r, z),
                        &free,
                        &rhs,
                        w_f,
                        max_it,
                    );
                    let dw: Vec<f64> = (0..n).map(|i| w_a[i] + w_f[i]).collect();
                    grid.apply(areas, &dw, &mut hw);
                    for i in 0..n {
                        if active[i] {
                            dp[i] = hw[i] / areas[i];
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// Primal–dual active-set iteration for the Pasternak QP from the contact set `active`: per
/// pass, `w_A = δ_A` and `H_FF w_F = −H_FA δ_A` (Jacobi-preconditioned CG, started from `w0` on
/// the free cells), `λ = H w`; cells with `λ_i < 0` leave the set, free cells with `w_i < δ_i`
/// join it. `H` is an M-matrix, for which this iteration converges in finitely many passes
/// (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13 (2003) 865). Returns `(w, λ, active, CG
/// iterations)` once no cell changes, `None` after [`MAX_POLISH_PASSES`].
fn pasternak_active_set(
    grid: &PasternakGrid,
    overlap: &[f64],
    areas: &[f64],
    slacks: (f64, f64),
    mut active: Vec<bool>,
    w0: &[f64],
) -> Option<(Vec<f64>, Vec<f64>, Vec<bool>, usize)> {
    let n = overlap.len();
    let (slack, f_slack) = slacks;
    let mut w = vec![0.0; n];
    let mut hw = vec![0.0; n];
    let mut cg_iterations = 0;
    let mut w_start = w0.to_vec(); // each pass starts its CG from the last pass's deflection
    for _ in 0..MAX_POLISH_PASSES {
        let free: Vec<bool> = active.iter().map(|a| !a).collect();
        for i in 0..n {
            w[i] = if active[i] { overlap[i] } else { 0.0 };
        }
        grid.apply(areas, &w, &mut hw);
        let rhs: Vec<f64> = (0..n).map(|i| if free[i] { -hw[i] } else { 0.0 }).collect();
        let mut w_f: Vec<f64> = (0..n)
            .map(|i| if free[i] { w_start[i] } else { 0.0 })
            .collect();
        let (its, _) = masked_pcg(
            |x, y| grid.apply(areas, x, y),
            |r, z| grid.line_precondition(areas, &free, r, z),
            &free,
            &rhs,
            &mut w_f,
            100 * n.max(10),
        );
        cg_iterations += its;
        for i in 0..n {
            if free[i] {
                w[i] = w_f[i];
            }
        }
        w_start.copy_from_slice(&w);
        grid.apply(areas, &w, &mut hw);
        let mut changed = false;
        for i in 0..n {
            if active[i] && hw[i] < -f_slack {
                active[i] = false;
                changed = true;
            } else if !active[i] && overlap[i] > 0.0 && w[i] < overlap[i] - slack {
                active[i] = true;
                changed = true;
            }
        }
        if !changed {
            return Some((w, hw, active, cg_iterations));
        }
    }
    None
}

/// Pressures and complementarity residual (relative to the largest overlap) of an active-set
/// solution.
fn active_set_pressures(
    overlap: &[f64],
    areas: &[f64],
    d_max: f64,
    (w, hw, active): (&[f64], &[f64], &[bool]),
    pressures: &mut [f64],
) -> f64 {
    let mut residual: f64 = 0.0;
    for i in 0..overlap.len() {
        pressures[i] = if active[i] {
            hw[i].max(0.0) / areas[i]
        } else {
            0.0
        };
        let r = if active[i] {
            (w[i] - overlap[i]).abs()
        } else {
            (overlap[i] - w[i]).max(0.0)
        };
        residual = residual.max(r);
    }
    residual / d_max
}

/// The Pasternak QP on the grid (module docs). The active-set iteration runs first, from the
/// contact set of the previous solve (`previous` pressures; the pose Newton's next solve differs
/// by a few cells) or else from `δ > 0`: O(N) per pass, so the cost grows like the CG's. Only if
/// it does not settle does Clarabel's interior point solve it, followed by the same iteration
/// from its answer (polishing). Returns (status, iterations, residual) and writes the pressures.
fn pasternak_solve(
    grid: &PasternakGrid,
    overlap: &[f64],
    areas: &[f64],
    d_max: f64,
    previous: &[f64],
    deflection: &mut [f64],
    pressures: &mut [f64],
) -> Result<(SolveStatus, usize, f64), LadderError> {
    let n = overlap.len();
    let slack = POLISH_SLACK * d_max;
    // the force scale of the slack on λ: the stiffest cell fully compressed
    let f_scale = (0..n)
        .map(|i| grid.diag(areas, i) * overlap[i].max(0.0))
        .fold(0.0, f64::max);
    let warm = previous
        .iter()
        .zip(overlap)
        .any(|(p, d)| *p > 0.0 && *d > 0.0);
    let start: Vec<bool> = (0..n)
        .map(|i| overlap[i] > 0.0 && (!warm || previous[i] > 0.0))
        .collect();
    if let Some((w, hw, active, its)) = pasternak_active_set(
        grid,
        overlap,
        areas,
        (slack, POLISH_SLACK * f_scale.max(f64::MIN_POSITIVE)),
        start,
        deflection,
    ) {
        if active.iter().any(|&a| a) {
            let residual =
                active_set_pressures(overlap, areas, d_max, (&w, &hw, &active), pressures);
            deflection.copy_from_slice(&w);
            return Ok((SolveStatus::Converged, its, residual));
        }
    }
    deflection.iter_mut().for_each(|v| *v = 0.0);
    pasternak_interior_point(grid, overlap, areas, d_max, pressures)
}

/// The fallback of [`pasternak_solve`]: Clarabel's interior point, polished by the active-set
/// iteration from its answer.
fn pasternak_interior_point(
    grid: &PasternakGrid,
    overlap: &[f64],
    areas: &[f64],
    d_max: f64,
    pressures: &mut [f64],
) -> Result<(SolveStatus, usize, f64), LadderError> {
    let n = overlap.len();
    let slack = POLISH_SLACK * d_max;
    let a_ref = areas.iter().cloned().fold(f64::INFINITY, f64::min);
    let scale = grid.k * a_ref;
    let p_mat = grid.upper_csc(areas, scale);
    let q = vec![0.0; n];
    let rows: Vec<usize> = (0..n).filter(|&i| overlap[i] > 0.0).collect();
    let bounds: Vec<f64> = rows.iter().map(|&j| overlap[j] / d_max).collect();
    let (solver, mut status) = lower_bounded_qp(&p_mat, &q, &rows, &bounds, "cuff Pasternak QP")?;
    let iterations = solver.info.iterations as usize;
    let mut forces = vec![0.0; n];
    for (c, &j) in rows.iter().enumerate() {
        forces[j] = solver.solution.z[c] * scale * d_max;
    }
    let w_ipm: Vec<f64> = solver.solution.x.iter().map(|x| x * d_max).collect();
    let f_max = forces.iter().cloned().fold(0.0, f64::max);
    // Polish: pick the active set by which of the complementary pair (slack, multiplier) is
    // relatively smaller, solve it exactly, and swap violators (the active-set iteration
    // started from the interior-point answer).
    let active: Vec<bool> = (0..n)
        .map(|i| {
            overlap[i] > 0.0
                && forces[i] / f_max.max(f64::MIN_POSITIVE) > (w_ipm[i] - overlap[i]) / d_max
        })
        .collect();
    let polished = pasternak_active_set(
        grid,
        overlap,
        areas,
        (slack, POLISH_SLACK * f_max.max(f64::MIN_POSITIVE)),
        active,
        &w_ipm,
    );
    let residual = match polished {
        Some((w, hw, active, _)) if f_max > 0.0 => {
            active_set_pressures(overlap, areas, d_max, (&w, &hw, &active), pressures)
        }
        _ => {
            for i in 0..n {
                pressures[i] = (forces[i] / areas[i]).max(0.0);
            }
            if status == SolveStatus::Converged && f_max <= 0.0 {
                status = SolveStatus::NoContact;
            }
            solver.info.res_primal.max(solver.info.res_dual)
        }
    };
    Ok((status, iterations, residual))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(e: f64, nu: f64, h: f64) -> Layer {
        Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
        }
    }

    /// A Pasternak grid of `na × nz` cells `ds × dz` with `k = 2e8 Pa/m` and shear `g` (N/m).
    fn pasternak_grid(na: usize, nz: usize, ds: f64, dz: f64, g: f64) -> PasternakGrid {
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
            grid.line_precondition(&areas, &mask, &r, &mut z);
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

    #[test]
    fn pasternak_active_set_matches_the_interior_point_and_its_warm_start() {
        // a rolled, off-centre indentation of a 40 × 24 grid: a curved contact patch
        let (na, nz, ds, dz) = (40, 24, 1e-3, 1.25e-3);
        let grid = pasternak_grid(na, nz, ds, dz, 40.0);
        let n = na * nz;
        let areas = vec![ds * dz; n];
        let overlap: Vec<f64> = (0..n)
            .map(|c| {
                let (x, z) = ((c % na) as f64 * ds - 0.017, (c / na) as f64 * dz - 0.012);
                0.4e-3 - x * x / 0.1 - z * z / 0.3 + 2e-3 * x
            })
            .collect();
        let d_max = overlap.iter().cloned().fold(0.0, f64::max);
        let (mut fast, mut ipm) = (vec![0.0; n], vec![0.0; n]);
        let (st, _, res) = pasternak_solve(
            &grid,
            &overlap,
            &areas,
            d_max,
            &vec![0.0; n],
            &mut vec![0.0; n],
            &mut fast,
        )
        .unwrap();
        assert_eq!(st, SolveStatus::Converged);
        assert!(res < 1e-9, "complementarity {res}");
        // the interior point with polishing (the fallback) on the same problem
        let (st, _, _) =
            pasternak_interior_point(&grid, &overlap, &areas, d_max, &mut ipm).unwrap();
        assert_eq!(st, SolveStatus::Converged);
        let p_max = fast.iter().cloned().fold(0.0, f64::max);
        for i in 0..n {
            assert!(
                (fast[i] - ipm[i]).abs() < 1e-9 * p_max,
                "cell {i}: active set {} vs interior point {}",
                fast[i],
                ipm[i]
            );
        }
        // a real patch: some cells in contact, some not
        assert!(fast.iter().any(|&p| p > 0.0) && fast.iter().any(|&p| p == 0.0));
        // a warm start from these pressures on a slightly moved overlap settles to the same
        // answer as a cold start
        let moved: Vec<f64> = overlap.iter().map(|d| d + 0.02e-3).collect();
        let d2 = moved.iter().cloned().fold(0.0, f64::max);
        let (mut warm, mut cold) = (vec![0.0; n], vec![0.0; n]);
        let mut w_last = vec![0.0; n];
        pasternak_solve(
            &grid,
            &overlap,
            &areas,
            d_max,
            &vec![0.0; n],
            &mut w_last,
            &mut warm,
        )
        .unwrap();
        pasternak_solve(&grid, &moved, &areas, d2, &fast, &mut w_last, &mut warm).unwrap();
        pasternak_solve(
            &grid,
            &moved,
            &areas,
            d2,
            &vec![0.0; n],
            &mut vec![0.0; n],
            &mut cold,
        )
        .unwrap();
        for i in 0..n {
            assert!((warm[i] - cold[i]).abs() < 1e-9 * p_max);
        }
    }

    #[test]
    fn rect_primitive_is_the_double_antiderivative() {
        // ∂²F_a/∂x∂y = 1/√(x²+y²+a²) by central differences.
        for &a in &[0.0, 0.3, 2.0] {
            for &(x, y) in &[(0.7, 1.1), (-0.4, 0.9), (2.5, -3.0)] {
                let h = 1e-4;
                let f = |x, y| rect_primitive(x, y, a);
                let d = (f(x + h, y + h) - f(x - h, y + h) - f(x + h, y - h) + f(x - h, y - h))
                    / (4.0 * h * h);
                let want = 1.0 / (x * x + y * y + a * a).sqrt();
                assert!(
                    (d / want - 1.0).abs() < 1e-6,
                    "a {a} ({x},{y}): {d} vs {want}"
                );
            }
        }
    }

    #[test]
    fn square_centre_is_loves_value() {
        // Centre of a square of side s under unit pressure: (4/π) ln(1+√2) s / E*.
        let e_star = 1e6;
        let c = Compliance::HalfSpace { e_star_pa: e_star };
        let s = 1e-3;
        let coeffs = influence_coefficients(&c, s, s, 1, 1);
        let want = 4.0 / PI * (1.0 + 2f64.sqrt()).ln() * s / e_star;
        assert!((coeffs[0] / want - 1.0).abs() < 1e-14);
    }

    #[test]
    fn remainder_table_interpolates_the_hankel_integral() {
        let c = Compliance::Layered {
            layers: vec![layer(1e6, 0.3, 0.005)],
        };
        let t = RemainderTable::new(&c, 0.01, 0.005, 0.1);
        let scale = t.values[0].abs();
        // A table of half the density, interpolated at the dropped nodes.
        let half = RemainderTable {
            dr: t.dr * 2.0,
            values: t.values.iter().step_by(2).cloned().collect(),
        };
        for k in (1..t.values.len() - 8).step_by(7) {
            if k % 2 == 1 {
                let err = (half.eval(k as f64 * t.dr) - t.values[k]).abs();
                assert!(err < 1e-4 * scale, "k {k}: {err} vs {scale}");
            }
        }
    }

    #[test]
    fn fft_operator_equals_direct_sum() {
        let c = Compliance::Layered {
            layers: vec![layer(3e5, 0.35, 0.004)],
        };
        let (na, nz) = (13, 7);
        let mut op = GridOperator::new(&c, 0.7e-3, 1.9e-3, na, nz);
        let p: Vec<f64> = (0..na * nz).map(|k| ((k * 37) % 11) as f64 - 3.0).collect();
        let mut u = vec![0.0; na * nz];
        let mut v = vec![0.0; na * nz];
        op.apply(&p, &mut u);
        op.apply_direct(&p, &mut v);
        let scale = v.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..na * nz {
            assert!(
                (u[i] - v[i]).abs() < 1e-12 * scale,
                "{i}: {} vs {}",
                u[i],
                v[i]
            );
        }
    }

    #[test]
    fn coefficient_sum_is_the_static_compliance() {
        // Σ over the whole plane of C = g(0) = h/M, including cells larger than the layer.
        for &(h, ds, dz) in &[(0.005, 1e-3, 2e-3), (0.5e-3, 2e-3, 5e-3)] {
            let c = Compliance::Layered {
                layers: vec![layer(1e6, 0.3, h)],
            };
            let (na, nz) = (
                ((60.0 * h / ds).ceil() as usize).max(8),
                ((60.0 * h / dz).ceil() as usize).max(8),
            );
            let k = influence_coefficients(&c, ds, dz, na, nz);
            let mut s = 0.0;
            for dj in 0..nz {
                for di in 0..na {
                    let m = (if di > 0 { 2.0 } else { 1.0 }) * (if dj > 0 { 2.0 } else { 1.0 });
                    s += m * k[dj * na + di];
                }
            }
            let want = c.static_compliance();
            assert!(
                (s / want - 1.0).abs() < 1e-5,
                "h {h} ds {ds}: {s} vs {want}"
            );
        }
    }

    #[test]
    fn axial_sums_are_the_plane_strain_strip_coefficients() {
        // A uniform load along the axis is plane strain: Σ_Δj C(Δi, Δj) = C_Δi of the strip.
        for &nu in &[0.05, 0.3, 0.45] {
            let c = Compliance::Layered {
                layers: vec![layer(1e6, nu, 0.005)],
            };
            let (ds, dz, na) = (0.25e-3, 2e-3, 60);
            let nz = 200; // 400 mm ≫ the 5 mm layer
            let k = influence_coefficients(&c, ds, dz, na, nz);
            let strip = super::super::influence::plane_strain_coefficients(&c, ds, na);
            for di in [0, 1, 7, 30, 59] {
                let s: f64 = (0..nz)
                    .map(|dj| (if dj > 0 { 2.0 } else { 1.0 }) * k[dj * na + di])
                    .sum();
                assert!(
                    (s - strip[di]).abs() < 1e-6 * strip[0],
                    "ν {nu} Δi {di}: {s} vs {}",
                    strip[di]
                );
            }
        }
    }

    #[test]
    fn fast_len_is_smooth_and_not_smaller() {
        for n in 1..600 {
            let m = fast_len(n);
            assert!(m >= n && m < 2 * n + 8);
        }
        assert_eq!(fast_len(543), 560);
    }
}
