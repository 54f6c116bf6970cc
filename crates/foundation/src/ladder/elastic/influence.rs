//! Real-space influence coefficients of a surface compliance, and the operators that apply them.
//!
//! # Equation
//!
//! Piecewise-constant pressure `p_j` on cells; displacement at the centre of cell `i`:
//! `u_i = Σ_j C_ij p_j` (non-periodic: nothing outside the grid is loaded).
//!
//! **Plane strain, strips of width `Δ`.** `C_ij = C_{|i−j|}` (Toeplitz) with
//! `C_k = F((k+½)Δ) − F((k−½)Δ)` and `F(y) = (1/π) ∫₀^∞ g(ξ) sin(ξy)/ξ dξ`, the displacement
//! of the half-line load. `g(ξ)` (see [`super::kernel`]) is split as
//!
//! ```text
//!     g(ξ) = (2/E*) tanh(ξb)/ξ + r(ξ),      b = total thickness
//! ```
//!
//! whose first part has the closed form (Gradshteyn & Ryzhik 4.116,
//! `(1/π)∫₀^∞ tanh(ξb)/ξ cos(ξx) dξ = (1/π) ln coth(π|x|/4b)`):
//! `F_∞(y) = (8b/(π²E*)) Λ(πy/4b)`, `Λ(z) = ∫₀^z ln coth u du` ([`crate::ladder::special`]). The
//! remainder `r` is even, analytic and decays like `e^{−2ξh₁}`, so the trapezoid rule in `ξ` is
//! spectrally accurate; its aliasing period `P = 2π/dξ` is taken as 64 total thicknesses, and
//! beyond `28` thicknesses the remainder's half-line response has reached its limit `r(0)/2`.
//! The plane-strain **half-space** has no displacement datum (the log kernel); it is used only
//! load-controlled, with `F(y) = −(2/(πE*)) (y ln(y/L) − y)` and a datum length `L` ten times
//! the grid, which keeps the matrix positive definite and does not change the pressures.
//!
//! **Axisymmetric, rings `[jΔr, (j+1)Δr]`.** Half-space part in closed form (uniform pressure
//! on a disc of radius `c`, Johnson 1985 eq. 3.42):
//! `u(r) = 4pc E(r/c)/(πE*)` for `r < c`, `u(r) = 4pr [E(c/r) − (1 − c²/r²) K(c/r)]/(πE*)` for
//! `r > c`; a ring is the difference of two discs. For layers add the Hankel integral of the
//! remainder `(2/E*)(K(ξ) − 1)/ξ`:
//! `ΔC_ij = (2/E*) ∫₀^∞ (K(ξ) − 1)/ξ · J₀(ξr_i) [c J₁(ξc)]_{c_j}^{c_{j+1}} dξ`, smooth and
//! exponentially decaying, by 8-point Gauss–Legendre panels one oscillation period wide.
//!
//! Units: `C` in m/Pa, cells in m.

use rustfft::{num_complex::Complex, Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

use super::kernel::{Compliance, STATIC_LIMIT_T};
use crate::ladder::special::{bessel_j0, bessel_j1, elliptic_ke, gauss_legendre, ln_coth_integral};

/// Aliasing period of the remainder quadrature, in total thicknesses.
const REMAINDER_PERIOD_THICKNESSES: f64 = 64.0;
/// Beyond this distance (in total thicknesses) the remainder's half-line response is its limit.
const REMAINDER_CUTOFF_THICKNESSES: f64 = 28.0;
/// The remainder is integrated up to `ξ h₁ = ` this (`e^{−40}` left).
const REMAINDER_XI_H: f64 = 20.0;
/// Datum length of the plane-strain half-space log kernel, in grid lengths.
const LOG_DATUM_GRID_LENGTHS: f64 = 10.0;
/// Below this many cells a Toeplitz product is done directly.
const DIRECT_TOEPLITZ_BELOW: usize = 48;

/// The half-line load response `F(y)` of the layered remainder at `y_m = (m+½)Δ`, `m < n`.
fn remainder_half_line(c: &Compliance, dx: f64, n: usize) -> Vec<f64> {
    let e_star = c.e_star_top();
    let b = c.total_thickness();
    let h_top = match c {
        Compliance::Layered { layers } => layers.first().map(|l| l.thickness_m).unwrap_or(b),
        Compliance::HalfSpace { .. } => b,
    };
    let r = |xi: f64| -> f64 {
        if xi * h_top < STATIC_LIMIT_T {
            c.static_compliance() - 2.0 * b / e_star
        } else {
            c.g(xi) - 2.0 * (xi * b).tanh() / (e_star * xi)
        }
    };
    let r0 = r(0.0);
    let y_cut = REMAINDER_CUTOFF_THICKNESSES * b;
    let d_xi = 2.0 * PI / (REMAINDER_PERIOD_THICKNESSES * b);
    let xi_max = REMAINDER_XI_H / h_top;
    // xi_max / d_xi = REMAINDER_XI_H · PERIOD · b / (2π h₁): finite for validated layers
    // (the cast saturates, never wraps)
    let m_xi = ((xi_max / d_xi).ceil() as usize).max(8);
    let n_inner = (0..n)
        .take_while(|&m| (m as f64 + 0.5) * dx < y_cut)
        .count();
    let mut f = vec![0.0; n];
    for (m, v) in f.iter_mut().enumerate() {
        let y = (m as f64 + 0.5) * dx;
        *v = if m < n_inner { 0.5 * r0 * y } else { 0.5 * r0 };
    }
    if n_inner > 0 {
        for k in 1..=m_xi {
            let xi = k as f64 * d_xi;
            let w = r(xi) / xi;
            if w == 0.0 || !w.is_finite() {
                continue;
            }
            // sin(ξ(m+½)Δ) by complex rotation, re-seeded every 64 steps.
            let step = Complex::from_polar(1.0, xi * dx);
            let mut z = Complex::from_polar(1.0, 0.5 * xi * dx);
            for (m, v) in f.iter_mut().enumerate().take(n_inner) {
                if m % 64 == 0 {
                    z = Complex::from_polar(1.0, xi * (m as f64 + 0.5) * dx);
                }
                *v += w * z.im;
                z *= step;
            }
        }
        for v in f.iter_mut().take(n_inner) {
            *v *= d_xi / PI;
        }
    }
    f
}

/// Plane-strain influence coefficients `C_k`, `k = 0..n`, for strips of width `dx` [m/Pa].
pub(crate) fn plane_strain_coefficients(c: &Compliance, dx: f64, n: usize) -> Vec<f64> {
    let e_star = c.e_star_top();
    let edge_f: Vec<f64> = match c {
        Compliance::HalfSpace { e_star_pa } => {
            let l = LOG_DATUM_GRID_LENGTHS * dx * n.max(1) as f64;
            (0..n)
                .map(|m| {
                    let y = (m as f64 + 0.5) * dx;
                    -(2.0 / (PI * e_star_pa)) * (y * (y / l).ln() - y)
                })
                .collect()
        }
        Compliance::Layered { .. } => {
            let b = c.total_thickness();
            let rem = remainder_half_line(c, dx, n);
            (0..n)
                .map(|m| {
                    let y = (m as f64 + 0.5) * dx;
                    let f_inf = 8.0 * b / (PI * PI * e_star) * ln_coth_integral(PI * y / (4.0 * b));
                    f_inf + rem[m]
                })
                .collect()
        }
    };
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        out.push(if k == 0 {
            2.0 * edge_f[0]
        } else {
            edge_f[k] - edge_f[k - 1]
        });
    }
    out
}

/// Half-space displacement at radius `r` under unit pressure on a disc of radius `c`, times
/// `πE*/4` (Johnson eq. 3.42).
fn disc_response_scaled(r: f64, c: f64) -> f64 {
    if c <= 0.0 {
        0.0
    } else if r < c {
        c * elliptic_ke(r / c).1
    } else {
        let k = c / r;
        let (kk, ee) = elliptic_ke(k);
        r * (ee - (1.0 - k * k) * kk)
    }
}

/// Axisymmetric ring influence matrix (row-major `n × n`, `C[i n + j]`) for rings of width `dr`.
pub(crate) fn axisymmetric_matrix(c: &Compliance, dr: f64, n: usize) -> Vec<f64> {
    let e_star = c.e_star_top();
    let mut m = vec![0.0; n * n];
    let scale = 4.0 / (PI * e_star);
    for i in 0..n {
        let r = (i as f64 + 0.5) * dr;
        let mut prev = 0.0;
        for j in 0..n {
            let next = disc_response_scaled(r, (j as f64 + 1.0) * dr);
            m[i * n + j] = scale * (next - prev);
            prev = next;
        }
    }
    if let Compliance::Layered { layers } = c {
        let h_top = layers.first().map(|l| l.thickness_m).unwrap_or(0.0);
        let h_tot = c.total_thickness();
        let xi_max = REMAINDER_XI_H / h_top;
        let reach = 2.0 * n as f64 * dr;
        let width = (2.0 * PI / reach).min(1.0 / h_tot);
        // finite for validated layers and a grid of n ≥ 1 rings (the cast saturates)
        let panels = ((xi_max / width).ceil() as usize).max(1);
        let gl = gauss_legendre(8);
        let mut nodes = Vec::with_capacity(panels * gl.len());
        for p in 0..panels {
            let a = p as f64 * width;
            for &(x, w) in &gl {
                let xi = a + 0.5 * width * (x + 1.0);
                let weight = 0.5 * width * w * (2.0 / e_star) * (c.k(xi) - 1.0) / xi;
                if weight.is_finite() && weight != 0.0 {
                    nodes.push((xi, weight));
                }
            }
        }
        let nq = nodes.len();
        // J0(ξ_q r_i) weighted, and ring transforms [c J1(ξc)] differences.
        let mut a_mat = vec![0.0; nq * n];
        let mut b_mat = vec![0.0; nq * n];
        for (q, &(xi, w)) in nodes.iter().enumerate() {
            let mut prev = 0.0;
            for j in 0..n {
                let r = (j as f64 + 0.5) * dr;
                a_mat[q * n + j] = w * bessel_j0(xi * r);
                let e = (j as f64 + 1.0) * dr;
                let next = e * bessel_j1(xi * e);
                b_mat[q * n + j] = next - prev;
                prev = next;
            }
        }
        for q in 0..nq {
            let arow = &a_mat[q * n..(q + 1) * n];
            let brow = &b_mat[q * n..(q + 1) * n];
            for i in 0..n {
                let ai = arow[i];
                let row = &mut m[i * n..(i + 1) * n];
                for (mij, bj) in row.iter_mut().zip(brow) {
                    *mij += ai * bj;
                }
            }
        }
    }
    m
}

/// A linear compliance operator `u = C p`.
pub(crate) trait ComplianceOperator {
    /// Number of cells.
    fn len(&self) -> usize;
    /// `u ← C p`.
    fn apply(&mut self, p: &[f64], u: &mut [f64]);
    /// The diagonal `C_ii` (a preconditioning and starting scale).
    fn diagonal(&self, i: usize) -> f64;
}

/// Forward plan, inverse plan, and the kernel's spectrum (scaled by 1/size).
type FftPlans = (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>, Vec<Complex<f64>>);

/// Symmetric Toeplitz operator applied by a zero-padded (non-periodic) FFT convolution.
pub(crate) struct ToeplitzOperator {
    coeffs: Vec<f64>,
    fft: Option<FftPlans>,
    buf: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl ToeplitzOperator {
    /// Operator for `C_ij = coeffs[|i − j|]`.
    pub(crate) fn new(coeffs: Vec<f64>) -> Self {
        let n = coeffs.len();
        if n < DIRECT_TOEPLITZ_BELOW {
            return Self {
                coeffs,
                fft: None,
                buf: Vec::new(),
                scratch: Vec::new(),
            };
        }
        let size = (2 * n).next_power_of_two();
        let mut planner = FftPlanner::new();
        let fwd = planner.plan_fft_forward(size);
        let inv = planner.plan_fft_inverse(size);
        let mut spec = vec![Complex::new(0.0, 0.0); size];
        spec[0] = Complex::new(coeffs[0], 0.0);
        for k in 1..n {
            spec[k] = Complex::new(coeffs[k], 0.0);
            spec[size - k] = Complex::new(coeffs[k], 0.0);
        }
        let scratch_len = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        let mut scratch = vec![Complex::new(0.0, 0.0); scratch_len];
        fwd.process_with_scratch(&mut spec, &mut scratch);
        let inv_n = 1.0 / size as f64;
        for s in spec.iter_mut() {
            *s *= inv_n;
        }
        Self {
            coeffs,
            fft: Some((fwd, inv, spec)),
            buf: vec![Complex::new(0.0, 0.0); size],
            scratch,
        }
    }
}

impl ComplianceOperator for ToeplitzOperator {
    fn len(&self) -> usize {
        self.coeffs.len()
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        let n = self.coeffs.len();
        match &self.fft {
            None => {
                for (i, ui) in u.iter_mut().enumerate().take(n) {
                    *ui = (0..n).map(|j| self.coeffs[i.abs_diff(j)] * p[j]).sum();
                }
            }
            Some((fwd, inv, spec)) => {
                for v in self.buf.iter_mut() {
                    *v = Complex::new(0.0, 0.0);
                }
                for (b, &pj) in self.buf.iter_mut().zip(p) {
                    *b = Complex::new(pj, 0.0);
                }
                fwd.process_with_scratch(&mut self.buf, &mut self.scratch);
                for (b, s) in self.buf.iter_mut().zip(spec) {
                    *b *= s;
                }
                inv.process_with_scratch(&mut self.buf, &mut self.scratch);
                for (ui, b) in u.iter_mut().zip(&self.buf) {
                    *ui = b.re;
                }
            }
        }
    }

    fn diagonal(&self, _i: usize) -> f64 {
        self.coeffs.first().copied().unwrap_or(0.0)
    }
}

/// Dense operator (row-major), for the axisymmetric ring matrix.
pub(crate) struct DenseOperator {
    n: usize,
    m: Vec<f64>,
}

impl DenseOperator {
    /// Operator for the row-major `n × n` matrix `m`.
    pub(crate) fn new(n: usize, m: Vec<f64>) -> Self {
        Self { n, m }
    }
}

impl ComplianceOperator for DenseOperator {
    fn len(&self) -> usize {
        self.n
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        for (i, ui) in u.iter_mut().enumerate().take(self.n) {
            let row = &self.m[i * self.n..(i + 1) * self.n];
            *ui = row.iter().zip(p).map(|(a, b)| a * b).sum();
        }
    }

    fn diagonal(&self, i: usize) -> f64 {
        self.m[i * self.n + i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ladder::Layer;
    use crate::material::plane_strain_modulus;

    #[test]
    fn toeplitz_fft_equals_direct() {
        let coeffs: Vec<f64> = (0..100).map(|k| 1.0 / (1.0 + k as f64)).collect();
        let p: Vec<f64> = (0..100).map(|k| ((k * 7) % 13) as f64).collect();
        let mut op = ToeplitzOperator::new(coeffs.clone());
        let mut u = vec![0.0; 100];
        op.apply(&p, &mut u);
        for i in 0..100usize {
            let d: f64 = (0..100usize).map(|j| coeffs[i.abs_diff(j)] * p[j]).sum();
            assert!((u[i] - d).abs() < 1e-12 * d.abs().max(1.0));
        }
    }

    #[test]
    fn thin_layer_coefficients_tend_to_winkler() {
        // A layer much thinner than a cell: C_0 → h/M, the rest → 0.
        let layers = vec![Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
            thickness_m: 1e-5,
        }];
        let c = Compliance::Layered { layers };
        let coeffs = plane_strain_coefficients(&c, 1e-3, 20);
        let w = c.static_compliance();
        assert!((coeffs[0] / w - 1.0).abs() < 0.01, "{} vs {w}", coeffs[0]);
        assert!(coeffs[3].abs() < 1e-3 * w);
    }

    #[test]
    fn uniform_pressure_on_wide_strip_gives_h_over_m() {
        // Uniform pressure over many thicknesses: the centre settles by p h / M.
        let (e, nu, h) = (1e6, 0.3, 0.005);
        let c = Compliance::Layered {
            layers: vec![Layer {
                youngs_modulus_pa: e,
                poisson: nu,
                thickness_m: h,
            }],
        };
        let n = 801;
        let dx = 0.5e-3; // 400 mm wide strip
        let coeffs = plane_strain_coefficients(&c, dx, n);
        let centre: f64 = (0..n).map(|j| coeffs[(n / 2).abs_diff(j)]).sum::<f64>();
        let want = c.static_compliance();
        assert!((centre / want - 1.0).abs() < 1e-6, "{centre} vs {want}");
    }

    #[test]
    fn axisymmetric_half_space_uniform_disc_centre() {
        // Uniform pressure on a disc of radius a: centre displacement 2 p a / E*.
        let e_star = plane_strain_modulus(1e6, 0.3);
        let c = Compliance::HalfSpace { e_star_pa: e_star };
        let n = 50;
        let dr = 1e-3 / n as f64;
        let m = axisymmetric_matrix(&c, dr, n);
        let u0: f64 = (0..n).map(|j| m[j]).sum();
        // Ring 0 is evaluated at r = dr/2, not 0: compare with the exact value there.
        let want = 4.0 / (PI * e_star) * 1e-3 * elliptic_ke(0.5 * dr / 1e-3).1;
        assert!((u0 / want - 1.0).abs() < 1e-12);
    }

    #[test]
    fn axisymmetric_thick_layer_tends_to_half_space() {
        let (e, nu) = (1e6, 0.3);
        let thick = Compliance::Layered {
            layers: vec![Layer {
                youngs_modulus_pa: e,
                poisson: nu,
                thickness_m: 10.0,
            }],
        };
        let hs = Compliance::HalfSpace {
            e_star_pa: plane_strain_modulus(e, nu),
        };
        let n = 30;
        let dr = 1e-4;
        let a = axisymmetric_matrix(&thick, dr, n);
        let b = axisymmetric_matrix(&hs, dr, n);
        for i in 0..n * n {
            assert!(
                (a[i] - b[i]).abs() < 2e-3 * b[0],
                "{i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }
}
