//! Surface compliance of an elastic body in Fourier space: half-space, one bonded layer, and a
//! stack of bonded layers on a rigid base.
//!
//! # Equation
//!
//! For a normal pressure `p(x) = p̂ cos(ξx)` on the free surface (frictionless, no shear
//! traction) the normal surface displacement is `u(x) = û cos(ξx)` with
//!
//! ```text
//!     û(ξ) = g(ξ) p̂(ξ),      g(ξ) = 2 K(ξ) / (E*₁ |ξ|),      E*₁ = E₁ / (1 − ν₁²)
//! ```
//!
//! (`E*₁` of the top layer). `K = 1` is the Boussinesq half-space. For one layer of thickness `h`
//! bonded to a rigid base, with `κ = 3 − 4ν` and `t = |ξ| h` (DESIGN §2; Johnson, *Contact
//! Mechanics*, 1985, §5.9; the layer solution goes back to Burmister 1945):
//!
//! ```text
//!     K(t) = (2κ sinh 2t − 4t) / (2κ cosh 2t + 4t² + κ² + 1)
//! ```
//!
//! `K → 1` as `t → ∞` (half-space) and `g → h/M` as `t → 0`, `M = E(1−ν)/((1+ν)(1−2ν))`
//! the constrained modulus (Winkler). The same `g(|ξ|)` serves plane strain (1D transform) and
//! 3D/axisymmetric problems (2D transform, `|ξ|` the radial wavenumber): a normal load only
//! excites the in-plane (P-SV) field of the wave vector, which is the plane-strain problem.
//!
//! # Sign convention and units
//!
//! `z` points down into the body; `u` positive into the body; pressure positive in compression.
//! SI: `ξ` in rad/m, `g` in m/Pa (displacement per pressure amplitude), moduli in Pa.
//!
//! # Stacks: the propagator derivation
//!
//! In one isotropic layer (Lamé `λ, μ`), take `u_x = U(z) sin ξx`, `u_z = W(z) cos ξx`,
//! `τ_xz = T(z) sin ξx`, `σ_zz = S(z) cos ξx` (tension positive). Hooke's law gives
//! `T = μ(U' − ξW)`, `S = λξU + (λ+2μ)W'`; equilibrium gives `T' = ξ σ_xx`, `S' = −ξT` with
//! `σ_xx = (λ+2μ)ξU + λW'`. Eliminating `W'` from `σ_xx` and writing the state in the
//! dimensionless form `y = [ξU, ξW, T/μ, S/μ]` and depth `ζ = ξz`:
//!
//! ```text
//!     dy/dζ = B y,   B = ⎡  0   1   1   0 ⎤      m = μ/(λ+2μ) = (1−2ν)/(2(1−ν))
//!                        ⎢ −ρ   0   0   m ⎥      ρ = λ/(λ+2μ) = ν/(1−ν) = 1 − 2m
//!                        ⎢ 4(1−m) 0 0   ρ ⎥
//!                        ⎣  0   0  −1   0 ⎦
//! ```
//!
//! `B` has the eigenvalues `±1`, each with a Jordan block of size 2, so `(B² − I)² = 0` and
//! `exp(Bt)` is the cubic Hermite interpolant of `e^{λt}` at `λ = ±1`:
//!
//! ```text
//!     exp(Bt) = α I + β B + γ B² + δ B³,
//!     α = cosh t − t sinh t / 2,  β = (3 sinh t − t cosh t)/2,
//!     γ = t sinh t / 2,           δ = (t cosh t − sinh t)/2.
//! ```
//!
//! The layer's propagator from its bottom to its top is `Q = exp(−Bt)`, `t = ξh`. Write the
//! surface compliance of what lies below a level as `[ξU, ξW] = Y [T/μ, S/μ]` (a 2×2 matrix).
//! The rigid base is `Y = 0`. Through a layer, `y_top = Q y_bot` gives
//!
//! ```text
//!     Y_top = (Q₁₁ Y_bot + Q₁₂)(Q₂₁ Y_bot + Q₂₂)⁻¹         (Q_ij the 2×2 blocks of Q)
//! ```
//!
//! and across an interface from layer `i+1` (below) to layer `i` the traction scaling changes:
//! `Y_bot,i = (μ_i/μ_{i+1}) Y_top,i+1` (displacement and traction are continuous). On the free
//! surface `T = 0`, `S = −p`, so `ξW = −Y₂₂ p/μ₁` and `K = −Y₂₂/(1 − ν₁)`.
//! A common factor `e^{t}` of `Q` cancels in `Y_top`, so the code uses `e^{−t}Q`, whose entries
//! grow only like `t`: no overflow for thick layers (`t` is capped at `MAX_LAYER_T` = 40, beyond
//! which the layer below is invisible to `e^{−2t}`). One layer with `Y_bot = 0` reproduces the
//! closed form above; the unit tests check it, and that a stack of equal layers equals one layer
//! of the summed thickness.

use crate::ladder::Body;
use crate::material::{constrained_modulus, plane_strain_modulus, shear_modulus, Layer};

/// Beyond this `t = ξh` a layer hides everything below it (`e^{−2t}` < 1e−34).
pub(crate) const MAX_LAYER_T: f64 = 40.0;
/// Below this `t` the Hermite coefficient `δ = (t cosh t − sinh t)/2` is taken from its series
/// (the direct difference loses digits).
const SMALL_T_SERIES: f64 = 0.1;
/// Below this `t = ξh₁` the compliance is taken as its static limit `g(0) = Σ h/M` (the
/// correction is `O(t²)`, of order 1e-14 times the layer's `c₂`, see [`crate::ladder::auto`]).
pub(crate) const STATIC_LIMIT_T: f64 = 1e-7;

/// Closed-form `K(t)` of one layer bonded to a rigid base (module docs), written with
/// `e^{−2t}` factored out so it is finite for every `t ≥ 0`.
pub(crate) fn single_layer_k(t: f64, poisson: f64) -> f64 {
    let kappa = 3.0 - 4.0 * poisson;
    let t = t.abs();
    let e2 = (-2.0 * t).exp();
    // 2κ sinh 2t · e^{-2t} = κ(1 − e^{−4t});  2κ cosh 2t · e^{-2t} = κ(1 + e^{−4t}).
    let one_minus_e4 = -(-4.0 * t).exp_m1();
    let num = kappa * one_minus_e4 - 4.0 * t * e2;
    let den = kappa * (1.0 + e2 * e2) + (4.0 * t * t + kappa * kappa + 1.0) * e2;
    num / den
}

/// `e^{−t}` times the Hermite coefficients `(α, β, γ, δ)` of `exp(Bt)` (module docs).
fn scaled_hermite(t: f64) -> (f64, f64, f64, f64) {
    let em = (-t).exp();
    let e2 = (-2.0 * t).exp();
    let c = 0.5 * (1.0 + e2); // e^{-t} cosh t
    let s = -0.5 * (-2.0 * t).exp_m1(); // e^{-t} sinh t
    let alpha = c - 0.5 * t * s;
    let beta = 0.5 * (3.0 * s - t * c);
    let gamma = 0.5 * t * s;
    let delta = if t.abs() < SMALL_T_SERIES {
        // (t cosh t − sinh t)/2 = t³/6 + t⁵/60 + t⁷/1680 + t⁹/90720 + …
        let t2 = t * t;
        em * t * t2 * (1.0 / 6.0 + t2 * (1.0 / 60.0 + t2 * (1.0 / 1680.0 + t2 / 90720.0)))
    } else {
        0.5 * (t * c - s)
    };
    (alpha, beta, gamma, delta)
}

type M2 = [[f64; 2]; 2];
type M4 = [[f64; 4]; 4];

fn mat4_mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn mat2_mul(a: &M2, b: &M2) -> M2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

fn mat2_inv(a: &M2) -> Option<M2> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    Some([
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ])
}

/// The dimensionless layer matrix `B(ν)` of the module docs.
fn layer_b(poisson: f64) -> M4 {
    let m = (1.0 - 2.0 * poisson) / (2.0 * (1.0 - poisson));
    let rho = 1.0 - 2.0 * m;
    [
        [0.0, 1.0, 1.0, 0.0],
        [-rho, 0.0, 0.0, m],
        [4.0 * (1.0 - m), 0.0, 0.0, rho],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

/// `e^{−t} exp(−B t)`: the scaled bottom-to-top propagator of one layer.
fn scaled_propagator_up(poisson: f64, t: f64) -> M4 {
    let b = layer_b(poisson);
    let b2 = mat4_mul(&b, &b);
    let b3 = mat4_mul(&b2, &b);
    let (alpha, beta, gamma, delta) = scaled_hermite(t);
    let mut q = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            let id = if i == j { 1.0 } else { 0.0 };
            // exp(−Bt): the odd coefficients change sign.
            q[i][j] = alpha * id - beta * b[i][j] + gamma * b2[i][j] - delta * b3[i][j];
        }
    }
    q
}

/// `K(ξ)` of a stack of layers (top first) bonded to a rigid base, by the propagator recursion.
/// Returns `None` only if a 2×2 inverse is singular (not seen for physical inputs).
pub(crate) fn stack_k(layers: &[Layer], xi: f64) -> Option<f64> {
    let xi = xi.abs();
    let mut y: M2 = [[0.0; 2]; 2]; // rigid base
    let mut mu_below: Option<f64> = None;
    for layer in layers.iter().rev() {
        let mu = shear_modulus(layer.youngs_modulus_pa, layer.poisson);
        if let Some(mu_b) = mu_below {
            let f = mu / mu_b;
            for row in y.iter_mut() {
                for v in row.iter_mut() {
                    *v *= f;
                }
            }
        }
        let t = (xi * layer.thickness_m).min(MAX_LAYER_T);
        let q = scaled_propagator_up(layer.poisson, t);
        let q11 = [[q[0][0], q[0][1]], [q[1][0], q[1][1]]];
        let q12 = [[q[0][2], q[0][3]], [q[1][2], q[1][3]]];
        let q21 = [[q[2][0], q[2][1]], [q[3][0], q[3][1]]];
        let q22 = [[q[2][2], q[2][3]], [q[3][2], q[3][3]]];
        let a = mat2_mul(&q11, &y);
        let b = mat2_mul(&q21, &y);
        let num = [
            [a[0][0] + q12[0][0], a[0][1] + q12[0][1]],
            [a[1][0] + q12[1][0], a[1][1] + q12[1][1]],
        ];
        let den = [
            [b[0][0] + q22[0][0], b[0][1] + q22[0][1]],
            [b[1][0] + q22[1][0], b[1][1] + q22[1][1]],
        ];
        y = mat2_mul(&num, &mat2_inv(&den)?);
        mu_below = Some(mu);
    }
    let top = layers.first()?;
    Some(-y[1][1] / (1.0 - top.poisson))
}

/// Surface compliance of a body in Fourier space.
#[derive(Debug, Clone, PartialEq)]
pub enum Compliance {
    /// Boussinesq half-space, `K = 1`.
    HalfSpace {
        /// Plane-strain modulus `E*` \[Pa\].
        e_star_pa: f64,
    },
    /// Layers bonded to a rigid base (top first). One layer uses the closed form.
    Layered {
        /// The layers, top first.
        layers: Vec<Layer>,
    },
}

impl Compliance {
    /// The compliance of a validated body.
    pub(crate) fn of_body(body: &Body) -> Self {
        match body {
            Body::HalfSpace {
                youngs_modulus_pa,
                poisson,
            } => Compliance::HalfSpace {
                e_star_pa: plane_strain_modulus(*youngs_modulus_pa, *poisson),
            },
            Body::BondedLayers(layers) => Compliance::Layered {
                layers: layers.clone(),
            },
        }
    }

    /// `E*` of the surface material (top layer) \[Pa\].
    pub(crate) fn e_star_top(&self) -> f64 {
        match self {
            Compliance::HalfSpace { e_star_pa } => *e_star_pa,
            Compliance::Layered { layers } => layers
                .first()
                .map(|l| plane_strain_modulus(l.youngs_modulus_pa, l.poisson))
                .unwrap_or(f64::NAN),
        }
    }

    /// `K(ξ)` (dimensionless).
    pub fn k(&self, xi: f64) -> f64 {
        match self {
            Compliance::HalfSpace { .. } => 1.0,
            Compliance::Layered { layers } => {
                if layers.len() == 1 {
                    single_layer_k(xi * layers[0].thickness_m, layers[0].poisson)
                } else {
                    stack_k(layers, xi).unwrap_or(f64::NAN)
                }
            }
        }
    }

    /// `g(ξ) = 2K/(E*₁ ξ)` [m/Pa]; for layers `g(0) = Σ h_i/M_i`, for the half-space `+∞`.
    pub fn g(&self, xi: f64) -> f64 {
        let xi = xi.abs();
        match self {
            Compliance::HalfSpace { e_star_pa } => 2.0 / (e_star_pa * xi),
            Compliance::Layered { layers } => {
                let h_top = layers.first().map(|l| l.thickness_m).unwrap_or(0.0);
                if xi * h_top < STATIC_LIMIT_T {
                    self.static_compliance()
                } else {
                    2.0 * self.k(xi) / (self.e_star_top() * xi)
                }
            }
        }
    }

    /// Zero-wavenumber compliance `Σ h_i/M_i` [m/Pa] (the Winkler limit); `+∞` for a half-space.
    pub(crate) fn static_compliance(&self) -> f64 {
        match self {
            Compliance::HalfSpace { .. } => f64::INFINITY,
            Compliance::Layered { layers } => layers
                .iter()
                .map(|l| l.thickness_m / constrained_modulus(l.youngs_modulus_pa, l.poisson))
                .sum(),
        }
    }

    /// Total thickness \[m\] (`+∞` for a half-space).
    pub(crate) fn total_thickness(&self) -> f64 {
        match self {
            Compliance::HalfSpace { .. } => f64::INFINITY,
            Compliance::Layered { layers } => layers.iter().map(|l| l.thickness_m).sum(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REL: f64 = 1e-10;

    fn layer(e: f64, nu: f64, h: f64) -> Layer {
        Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
        }
    }

    fn naive_single_k(t: f64, nu: f64) -> f64 {
        let kappa = 3.0 - 4.0 * nu;
        (2.0 * kappa * (2.0 * t).sinh() - 4.0 * t)
            / (2.0 * kappa * (2.0 * t).cosh() + 4.0 * t * t + kappa * kappa + 1.0)
    }

    #[test]
    fn closed_form_matches_naive_formula() {
        for &nu in &[0.0, 0.05, 0.3, 0.45, 0.499] {
            for &t in &[1e-4, 0.01, 0.3, 1.0, 3.0, 10.0] {
                let a = single_layer_k(t, nu);
                let b = naive_single_k(t, nu);
                assert!(
                    (a - b).abs() <= REL * b.abs().max(1e-300),
                    "nu {nu} t {t}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn closed_form_limits() {
        for &nu in &[0.0, 0.3, 0.49] {
            assert!((single_layer_k(200.0, nu) - 1.0).abs() < 1e-12);
            // g → h/M as t → 0.
            let (e, h) = (1e6, 0.005);
            let c = Compliance::Layered {
                layers: vec![layer(e, nu, h)],
            };
            let xi = 1e-4 / h; // g M/h − 1 ≈ ν(4ν−1)t²/(3(1−ν)(1−2ν))
            let g = 2.0 * single_layer_k(xi * h, nu) / (plane_strain_modulus(e, nu) * xi);
            let winkler = h / constrained_modulus(e, nu);
            assert!(
                (g / winkler - 1.0).abs() < 1e-5,
                "nu {nu}: {g} vs {winkler}"
            );
            assert!((c.g(0.0) / winkler - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn propagator_stack_of_one_equals_closed_form() {
        for &nu in &[0.0, 0.05, 0.3, 0.45, 0.499] {
            for &t in &[1e-5, 1e-3, 0.05, 0.5, 2.0, 8.0, 30.0, 1000.0] {
                let k1 = stack_k(&[layer(1e6, nu, 1.0)], t).unwrap_or(f64::NAN);
                let k0 = single_layer_k(t, nu);
                assert!(
                    (k1 - k0).abs() <= 1e-9 * k0.abs() + 1e-15,
                    "nu {nu} t {t}: stack {k1} closed {k0}"
                );
            }
        }
    }

    #[test]
    fn stack_of_equal_layers_equals_one_thick_layer() {
        for &nu in &[0.1, 0.3, 0.45] {
            let one = [layer(2e5, nu, 0.006)];
            let three = [
                layer(2e5, nu, 0.001),
                layer(2e5, nu, 0.002),
                layer(2e5, nu, 0.003),
            ];
            for &xi in &[1.0, 50.0, 300.0, 2000.0, 1e5] {
                let a = stack_k(&one, xi).unwrap_or(f64::NAN);
                let b = stack_k(&three, xi).unwrap_or(f64::NAN);
                assert!(
                    (a - b).abs() < 1e-9 * a.abs() + 1e-14,
                    "xi {xi}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn stack_static_limit_is_series_springs() {
        let layers = vec![layer(1e6, 0.3, 0.004), layer(3e4, 0.45, 0.01)];
        let c = Compliance::Layered {
            layers: layers.clone(),
        };
        let xi = 1e-4;
        let k = stack_k(&layers, xi).unwrap_or(f64::NAN);
        let g = 2.0 * k / (c.e_star_top() * xi);
        assert!((g / c.static_compliance() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn stiff_base_layer_makes_stack_stiffer_than_soft_layer_alone_on_soft() {
        // A soft top on a stiffer second layer is stiffer than the soft material throughout.
        let soft = [layer(1e5, 0.3, 0.004), layer(1e5, 0.3, 0.004)];
        let stiff_below = [layer(1e5, 0.3, 0.004), layer(1e7, 0.3, 0.004)];
        for &xi in &[10.0, 100.0, 500.0] {
            let a = stack_k(&soft, xi).unwrap_or(f64::NAN);
            let b = stack_k(&stiff_below, xi).unwrap_or(f64::NAN);
            assert!(b < a, "xi {xi}: {b} !< {a}");
        }
    }

    #[test]
    fn hermite_propagator_is_the_matrix_exponential() {
        // exp(−Bt) exp(Bt) = I checks the Hermite coefficients.
        for &nu in &[0.0, 0.3, 0.49] {
            for &t in &[0.01, 0.7, 3.0] {
                let q = scaled_propagator_up(nu, t); // e^{-t} exp(-Bt)
                let p = scaled_propagator_up(nu, -t); // e^{t} exp(Bt)
                let i = mat4_mul(&q, &p);
                for (r, row) in i.iter().enumerate() {
                    for (c, v) in row.iter().enumerate() {
                        let want = if r == c { 1.0 } else { 0.0 };
                        assert!((v - want).abs() < 1e-9, "nu {nu} t {t} ({r},{c}) = {v}");
                    }
                }
            }
        }
    }
}
