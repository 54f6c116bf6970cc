//! The elastic rungs' surface compliance on the unrolled cuff grid (arc length × axial
//! length): influence coefficients of a layered or half-space body on rectangular cells, and
//! [`GridOperator`], which applies them by a zero-padded 2D FFT. The contact it serves is in
//! [`crate::ladder::cuff_contact`].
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
//!
//! Units: SI (m, Pa).

use std::f64::consts::PI;
use std::sync::Arc;

use rustfft::{num_complex::Complex, Fft, FftPlanner};

use super::influence::ComplianceOperator;
use super::kernel::Compliance;
use crate::ladder::special::{bessel_j0, gauss_legendre};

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
pub(crate) fn rect_integral(x: f64, y: f64, hx: f64, hy: f64, a: f64) -> f64 {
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
        // dr ≥ r_max / MAX_TABLE_POINTS, so m ≤ MAX_TABLE_POINTS + 5 (and m ≥ 4, which eval
        // relies on); r_max is finite: the grid's diagonal for checked cell sizes and counts
        let m = (r_max / dr).ceil() as usize + 4;
        let xi_max = REMAINDER_XI_H / h_top;
        let width = (PI / r_max.max(dr)).min(1.0 / b).min(1.0 / a);
        // finite for validated layers and a checked grid (the cast saturates, never wraps)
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
        // the table has ≥ 4 values (new); k is clamped into it and `at` folds negative
        // offsets (R is even) and caps the rest, so every index is in range (a NaN r gives 0)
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
pub(crate) fn influence_coefficients(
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
pub(crate) struct GridOperator {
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
    /// Operator for the compliance `c` on cells `ds × dz` \[m\].
    pub(crate) fn new(c: &Compliance, ds: f64, dz: f64, n_arc: usize, n_axial: usize) -> Self {
        let coeffs = influence_coefficients(c, ds, dz, n_arc, n_axial);
        Self::from_coefficients(coeffs, n_arc, n_axial)
    }

    /// Operator for given quadrant coefficients `C(Δi, Δj)` (stored `Δj n_arc + Δi`).
    pub(crate) fn from_coefficients(coeffs: Vec<f64>, n_arc: usize, n_axial: usize) -> Self {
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

    /// `u ← C p` by the direct double sum (O(n²); the FFT's check).
    #[cfg(test)]
    pub(crate) fn apply_direct(&self, p: &[f64], u: &mut [f64]) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Layer;

    fn layer(e: f64, nu: f64, h: f64) -> Layer {
        Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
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
            let strip = crate::ladder::elastic::influence::plane_strain_coefficients(&c, ds, na);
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
