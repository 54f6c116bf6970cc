//! Closed-form linear-elastic solutions of a tissue annulus bonded to a rigid core, the references
//! the finite elements of cuff-tissue are tested against (issue 14, "Reference and tests").
//!
//! # The problem
//! A linear isotropic annulus `a ≤ r ≤ b` (Young's modulus `E` [Pa], Poisson's ratio `ν` in
//! (−1, ½)) is bonded at `r = a` to a rigid core that does not move, and pressed at `r = b` by a
//! normal pressure (positive inward) with no shear traction:
//!
//! ```text
//!   u(a) = 0,    σ_rr(b) = −p,    σ_rt(b) = 0          (t = θ for the plane modes, z below)
//! ```
//!
//! Lamé's constants are `λ = Eν/((1+ν)(1−2ν))`, `μ = E/(2(1+ν))`; plane strain (`ε_zz = 0`) uses
//! the same λ, μ, and `κ = (λ+3μ)/(λ+μ) = 3 − 4ν` is the plane-strain Kolosov constant. A radial
//! displacement amplitude `U(b) < 0` means the skin moves inward, as it does under a positive `p0`.
//!
//! # 1. Plane strain, `p(θ) = p0 cos nθ` ([`annulus_mode`])
//! The displacement of mode `n` is `u_r = U(r) cos nθ`, `u_θ = V(r) sin nθ`. Its strains and
//! stresses (amplitudes of `cos nθ` for rr, θθ, zz and of `sin nθ` for rθ) are
//!
//! ```text
//!   ε_rr = U',   ε_θθ = (U + nV)/r,   γ_rθ = V' − V/r − nU/r,   tr = ε_rr + ε_θθ
//!   σ_rr = λ tr + 2μ ε_rr,   σ_θθ = λ tr + 2μ ε_θθ,   σ_rθ = μ γ_rθ,   σ_zz = λ tr
//! ```
//!
//! and equilibrium (Navier) reads, per amplitude,
//!
//! ```text
//!   σ_rr' + (σ_rr − σ_θθ)/r + n σ_rθ/r = 0,     σ_rθ' + 2 σ_rθ/r − n σ_θθ/r = 0.
//! ```
//!
//! Power laws `U = α r^m`, `V = β r^m` turn these into a 2×2 homogeneous system; after dividing by
//! `λ+μ` (so `(λ+2μ)/(λ+μ) = (κ+1)/2`, `μ/(λ+μ) = (κ−1)/2`) its two rows are
//!
//! ```text
//!   [(κ+1)(m²−1) − (κ−1)n²] α + 2n(m − κ) β = 0
//!   −2n(m + κ) α + [(κ−1)(m²−1) − (κ+1)n²] β = 0
//! ```
//!
//! whose determinant vanishes at Michell's four exponents `m = n+1, n−1, 1−n, −n−1`. The null
//! vectors (checked in both rows; written so that none is zero, not even at `κ = n+1`, i.e. n = 2
//! and ν = 0, where the first has no radial part) are
//!
//! ```text
//!   m = n+1:  (α, β) = (κ−1−n, κ+1+n)        m = n−1:  (α, β) = (1, −1)
//!   m = 1−n:  (α, β) = (κ−1+n, n−κ−1)        m = −n−1: (α, β) = (1, 1)
//! ```
//!
//! * `n ≥ 2`: the four exponents are distinct and give the four terms. They are evaluated as
//!   `(r/b)^m` for `m ≥ 0` and `(a/r)^{−m}` for `m < 0`, so every term is at most 1 on the annulus
//!   (no overflow or loss for large `n`; the scaling only rescales the unknowns).
//! * `n = 1`: the exponents are 2, 0, 0, −2; the double root 0 gives the rigid translation
//!   `(1, −1)` and one logarithmic term. Substituting `U = A ln r + B`, `V = C ln r + D` into the
//!   equilibrium equations, the `ln r` parts vanish only if `C = −A`, and the constant parts then
//!   need `B + D = −A/κ`; the term used is `U = κ ln(r/b)`, `V = −κ ln(r/b) − 1` (any other choice
//!   differs by a translation). It carries the net force the pressure `p0 cos θ` puts on the core:
//!   the x-force through every circle, `π r (σ_rr − σ_rθ)`, is `−π b p0`.
//! * `n = 0` (Lamé): `V` is absent (a torsion not loaded here) and `U = A r + B/r`.
//!
//! The coefficients of the terms solve the boundary conditions `U(a) = V(a) = 0`,
//! `σ_rr(b) = −p0`, `σ_rθ(b) = 0` (two of them for `n = 0`), a 4×4 (2×2) dense system solved by
//! LU with partial pivoting; the stress rows are scaled by `b/μ` so all rows are lengths.
//! Sources: J. H. Michell, Proc. London Math. Soc. 31 (1899) 100–124; J. R. Barber, *Elasticity*,
//! 3rd ed., §8.3 (the same solution written with an Airy function).
//!
//! # 2. Axisymmetric, `p(z) = p0 cos kz` ([`annulus_axial_mode`])
//! The same annulus, now a long tube pressed by a band pattern uniform round the circumference,
//! `u_r = U(r) cos kz`, `u_z = W(r) sin kz` (amplitudes of `cos kz` for rr, θθ, zz, of `sin kz`
//! for rz):
//!
//! ```text
//!   tr = U' + U/r + kW,   σ_rr = λ tr + 2μU',   σ_θθ = λ tr + 2μU/r,   σ_zz = λ tr + 2μkW,
//!   σ_rz = μ(W' − kU);    σ_rr' + (σ_rr − σ_θθ)/r + k σ_rz = 0,   σ_rz' + σ_rz/r − k σ_zz = 0.
//! ```
//!
//! With `x = kr`, four independent solutions come from potentials whose `r` part solves the
//! modified Bessel equation of order 0 (`f'' + f'/r − k²f = 0`, i.e. `I0(kr)`, `K0(kr)`):
//!
//! * Lamé's potential `u = ∇φ`, `φ = f(r) cos kz` harmonic (no dilatation, no rotation): with
//!   `f = I0` (divided by k) `U = I1(x)`, `W = −I0(x)`; with `f = K0` (divided by −k)
//!   `U = K1(x)`, `W = K0(x)`.
//! * Papkovich–Neuber `u = 4(1−ν)B − ∇(x·B)` with the harmonic vector `B = (∂h/∂x, ∂h/∂y, 0)`,
//!   `h = f(r) cos kz`, so `x·B = r ∂h/∂r` stays periodic in z. Using `(x I1)' = x I0` and
//!   `(x K1)' = −x K0`: with `f = I0` (divided by k) `U = 4(1−ν)I1 − xI0`, `W = xI1`, whose
//!   dilatation is `tr = 2k(1−2ν) I0` and rotation `−4k(1−ν) I1` (both equilibrium equations hold
//!   term by term); with `f = K0` (divided by −k) `U = 4(1−ν)K1 + xK0`, `W = xK1`.
//!
//! As `x → 0` both K-terms have `U ≈ 1/x`, so they are nearly parallel; the basis used replaces
//! the first by the exact combination `4(1−ν)·(K1, K0) − (4(1−ν)K1 + xK0, xK1) = (−xK0,
//! 4(1−ν)K0 − xK1)`, which stays well conditioned down to `kb ≈ 1e-8`. The I-terms are evaluated
//! as `e^{k(r−b)}·e^{−x}I(x)` and the K-terms as `e^{−k(r−a)}·e^{x}K(x)` (at most of order `kb`
//! on the annulus), with the exponentially scaled Bessel functions of [`bessel`]. The boundary
//! conditions `U(a) = W(a) = 0`, `σ_rr(b) = −p0`, `σ_rz(b) = 0` give a 4×4 system as above, its
//! stress rows scaled by `ℓ/μ`, `ℓ = b/(1 + kb)`.
//!
//! **The limit `k → 0` is plane strain.** The core holds `W(a) = 0`, so axial displacement must
//! shear the whole layer: axial equilibrium gives `σ_rz ~ k p0 b`, hence `W ~ k p0 b²/μ` and
//! `ε_zz = kW ~ (kb)² p0/μ → 0`. The long-wave limit is therefore the `n = 0` plane-strain Lamé
//! answer (not plane stress, nor generalized plane strain with a free `ε_zz`), with a relative
//! correction of order `(kb)²`; at `k = 0` exactly, [`annulus_axial_mode`] returns that Lamé
//! solution. Near incompressibility the approach is slow: the plane-strain answer is itself
//! ∝ `1 − 2ν` (an incompressible annulus on a rigid core cannot move in plane strain) while the
//! axial squeeze-flow a wave allows is not, so `U(b)/U_plane − 1 ≈ c (kb)²/(1 − 2ν)`, measured
//! `c ≈ 0.4` for a = 12 mm, b = 50 mm (0.015 for a thin layer a = 40 mm, 1.03 for a = 3 mm). (A core free to slide axially would give a different limit; the tissue is bonded.)
//! Sources: A. E. H. Love, *Mathematical Theory of Elasticity*, §188 (solutions of a cylinder in
//! Bessel functions); Barber, *Elasticity*, ch. 20 (Papkovich–Neuber).

use nalgebra::{DMatrix, DVector};

/// Lamé's constants of the isotropic tissue [Pa].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lame {
    /// λ = Eν/((1+ν)(1−2ν)) [Pa]
    pub lambda_pa: f64,
    /// μ = E/(2(1+ν)) [Pa], the shear modulus
    pub mu_pa: f64,
    /// Poisson's ratio ν
    pub nu: f64,
}

impl Lame {
    /// λ, μ from Young's modulus `e_pa` [Pa] and Poisson's ratio `nu` in (−1, ½).
    pub fn new(e_pa: f64, nu: f64) -> Self {
        assert!(
            e_pa > 0.0 && nu > -1.0 && nu < 0.5,
            "need E > 0 and ν in (−1, ½)"
        );
        Lame {
            lambda_pa: e_pa * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            mu_pa: e_pa / (2.0 * (1.0 + nu)),
            nu,
        }
    }

    /// The confined (oedometric, P-wave) modulus M = λ + 2μ = E(1−ν)/((1+ν)(1−2ν)) [Pa].
    pub fn confined_modulus_pa(&self) -> f64 {
        self.lambda_pa + 2.0 * self.mu_pa
    }

    /// The plane-strain Kolosov constant κ = 3 − 4ν.
    pub fn kappa(&self) -> f64 {
        3.0 - 4.0 * self.nu
    }
}

/// A displacement pair and its radial derivatives at one radius: (U, U', V, V') for the plane
/// modes, (U, U', W, W') for the axial mode [m, –].
#[derive(Clone, Copy, Debug, Default)]
struct Amplitudes {
    u: f64,
    du: f64,
    v: f64,
    dv: f64,
}

impl Amplitudes {
    fn scaled(self, c: f64) -> Self {
        Amplitudes {
            u: c * self.u,
            du: c * self.du,
            v: c * self.v,
            dv: c * self.dv,
        }
    }

    fn plus(self, o: Self) -> Self {
        Amplitudes {
            u: self.u + o.u,
            du: self.du + o.du,
            v: self.v + o.v,
            dv: self.dv + o.dv,
        }
    }
}

/// Stress amplitudes at one radius [Pa]: normal ones of `cos`, the shear one of `sin`.
#[derive(Clone, Copy, Debug)]
struct Stresses {
    rr: f64,
    tt: f64,
    zz: f64,
    shear: f64,
}

/// The radial shape of a Michell term: `g = (r/r_ref)^m` (`g' = m g/r`), or `g = ln(r/b)`.
#[derive(Clone, Copy, Debug)]
enum Shape {
    Power { exponent: i32, r_ref_m: f64 },
    LogOverOuter { b_m: f64 },
}

/// One Michell term `U = α g(r) + U0`, `V = β g(r) + V0` (the constants only in the n = 1 log).
#[derive(Clone, Copy, Debug)]
struct MichellTerm {
    alpha: f64,
    beta: f64,
    u0: f64,
    v0: f64,
    shape: Shape,
}

impl MichellTerm {
    fn power(alpha: f64, beta: f64, exponent: i32, a_m: f64, b_m: f64) -> Self {
        // (r/b)^m for growing terms, (a/r)^{-m} for decaying ones: both ≤ 1 on [a, b]
        let r_ref_m = if exponent >= 0 { b_m } else { a_m };
        MichellTerm {
            alpha,
            beta,
            u0: 0.0,
            v0: 0.0,
            shape: Shape::Power { exponent, r_ref_m },
        }
    }

    fn at(&self, r_m: f64) -> Amplitudes {
        let (g, dg) = match self.shape {
            Shape::Power { exponent, r_ref_m } => {
                let g = (r_m / r_ref_m).powi(exponent);
                (g, f64::from(exponent) * g / r_m)
            }
            Shape::LogOverOuter { b_m } => ((r_m / b_m).ln(), 1.0 / r_m),
        };
        Amplitudes {
            u: self.alpha * g + self.u0,
            du: self.alpha * dg,
            v: self.beta * g + self.v0,
            dv: self.beta * dg,
        }
    }
}

/// The plane-strain stresses of mode `n` from (U, U', V, V') at `r` (equations of §1).
fn plane_stresses(lame: &Lame, n: f64, r_m: f64, d: Amplitudes) -> Stresses {
    let e_rr = d.du;
    let e_tt = (d.u + n * d.v) / r_m;
    let gamma = d.dv - d.v / r_m - n * d.u / r_m;
    let tr = e_rr + e_tt;
    Stresses {
        rr: lame.lambda_pa * tr + 2.0 * lame.mu_pa * e_rr,
        tt: lame.lambda_pa * tr + 2.0 * lame.mu_pa * e_tt,
        zz: lame.lambda_pa * tr,
        shear: lame.mu_pa * gamma,
    }
}

/// The Michell terms of mode `n` (§1): two for n = 0, four otherwise.
fn michell_terms(n: u32, kappa: f64, a_m: f64, b_m: f64) -> Vec<MichellTerm> {
    let p = |alpha, beta, m| MichellTerm::power(alpha, beta, m, a_m, b_m);
    match n {
        0 => vec![p(1.0, 0.0, 1), p(1.0, 0.0, -1)],
        1 => vec![
            p(kappa - 2.0, kappa + 2.0, 2),
            p(1.0, -1.0, 0),
            MichellTerm {
                alpha: kappa,
                beta: -kappa,
                u0: 0.0,
                v0: -1.0,
                shape: Shape::LogOverOuter { b_m },
            },
            p(1.0, 1.0, -2),
        ],
        _ => {
            let nf = f64::from(n);
            let m = i32::try_from(n).expect("mode number fits an i32");
            vec![
                p(kappa - 1.0 - nf, kappa + 1.0 + nf, m + 1),
                p(1.0, -1.0, m - 1),
                p(kappa - 1.0 + nf, nf - kappa - 1.0, 1 - m),
                p(1.0, 1.0, -m - 1),
            ]
        }
    }
}

/// Solves `Σ_j c_j row_i(term_j) = rhs_i` by LU with partial pivoting.
fn solve_dense(rows: &[Vec<f64>], rhs: &[f64]) -> Vec<f64> {
    let size = rhs.len();
    let matrix = DMatrix::from_fn(size, size, |i, j| rows[i][j]);
    let solution = matrix
        .lu()
        .solve(&DVector::from_column_slice(rhs))
        .expect("the boundary-condition matrix of the annulus is regular");
    solution.iter().copied().collect()
}

/// Mode `n` of the plane-strain annulus on a rigid core under `σ_rr(b) = −p0 cos nθ` (§1).
#[derive(Clone, Debug)]
pub struct AnnulusMode {
    n: u32,
    a_m: f64,
    b_m: f64,
    lame: Lame,
    terms: Vec<MichellTerm>,
    coefficients_m: Vec<f64>,
}

/// Solves mode `n` of the bonded annulus `a_m ≤ r ≤ b_m` [m] of Young's modulus `e_pa` [Pa] and
/// Poisson's ratio `nu` (plane strain) under the pressure `p0_pa·cos nθ` [Pa] at `r = b_m`.
///
/// Checked (tests/closed_form_selfcheck.rs) for n = 0, 1, 2, 3, 6 at ν = 0.3…0.499; n = 0 also
/// at ν = −0.5, 0, 0.4999; n = 2, 3 where κ = n + 1; n = 50, 200 against the half-space. (A
/// one-off run found the boundary residuals below 1e-12 up to n = 1000.)
pub fn annulus_mode(a_m: f64, b_m: f64, e_pa: f64, nu: f64, n: u32, p0_pa: f64) -> AnnulusMode {
    assert!(0.0 < a_m && a_m < b_m, "need 0 < a < b");
    let lame = Lame::new(e_pa, nu);
    let terms = michell_terms(n, lame.kappa(), a_m, b_m);
    let nf = f64::from(n);
    let stress_scale = b_m / lame.mu_pa;
    let columns: Vec<(Amplitudes, Stresses)> = terms
        .iter()
        .map(|t| (t.at(a_m), plane_stresses(&lame, nf, b_m, t.at(b_m))))
        .collect();
    let row = |f: &dyn Fn(&(Amplitudes, Stresses)) -> f64| columns.iter().map(f).collect();
    let (rows, rhs): (Vec<Vec<f64>>, Vec<f64>) = if n == 0 {
        (
            vec![row(&|c| c.0.u), row(&|c| c.1.rr * stress_scale)],
            vec![0.0, -p0_pa * stress_scale],
        )
    } else {
        (
            vec![
                row(&|c| c.0.u),
                row(&|c| c.0.v),
                row(&|c| c.1.rr * stress_scale),
                row(&|c| c.1.shear * stress_scale),
            ],
            vec![0.0, 0.0, -p0_pa * stress_scale, 0.0],
        )
    };
    let coefficients_m = solve_dense(&rows, &rhs);
    AnnulusMode {
        n,
        a_m,
        b_m,
        lame,
        terms,
        coefficients_m,
    }
}

impl AnnulusMode {
    fn amplitudes(&self, r_m: f64) -> Amplitudes {
        self.terms
            .iter()
            .zip(&self.coefficients_m)
            .fold(Amplitudes::default(), |acc, (t, c)| {
                acc.plus(t.at(r_m).scaled(*c))
            })
    }

    fn stresses(&self, r_m: f64) -> Stresses {
        plane_stresses(&self.lame, f64::from(self.n), r_m, self.amplitudes(r_m))
    }

    /// The mode number n.
    pub fn n(&self) -> u32 {
        self.n
    }

    /// The core's radius a [m].
    pub fn inner_radius_m(&self) -> f64 {
        self.a_m
    }

    /// The skin's radius b [m].
    pub fn outer_radius_m(&self) -> f64 {
        self.b_m
    }

    /// The material's λ, μ.
    pub fn lame(&self) -> Lame {
        self.lame
    }

    /// U(r) [m]: `u_r = U cos nθ` (negative at b under a positive p0: inward).
    pub fn u_r(&self, r_m: f64) -> f64 {
        self.amplitudes(r_m).u
    }

    /// V(r) [m]: `u_θ = V sin nθ` (zero for n = 0).
    pub fn u_theta(&self, r_m: f64) -> f64 {
        self.amplitudes(r_m).v
    }

    /// Amplitude of `σ_rr = S cos nθ` [Pa]; `σ_rr(a)` is the normal stress on the bone.
    pub fn sigma_rr(&self, r_m: f64) -> f64 {
        self.stresses(r_m).rr
    }

    /// Amplitude of `σ_rθ = S sin nθ` [Pa].
    pub fn sigma_rtheta(&self, r_m: f64) -> f64 {
        self.stresses(r_m).shear
    }

    /// Amplitude of `σ_θθ = S cos nθ` [Pa].
    pub fn sigma_thetatheta(&self, r_m: f64) -> f64 {
        self.stresses(r_m).tt
    }

    /// Amplitude of the plane-strain `σ_zz = ν(σ_rr + σ_θθ) = S cos nθ` [Pa].
    pub fn sigma_zz(&self, r_m: f64) -> f64 {
        self.stresses(r_m).zz
    }
}

/// The four Bessel solutions of §2, in the order they are stored.
#[derive(Clone, Copy, Debug)]
enum LoveTerm {
    /// ∇(I0(kr) cos kz)/k: U = I1, W = −I0
    PotentialI,
    /// Papkovich–Neuber with I0: U = 4(1−ν)I1 − xI0, W = xI1
    PapkovichI,
    /// Papkovich–Neuber with K0: U = 4(1−ν)K1 + xK0, W = xK1
    PapkovichK,
    /// 4(1−ν)·(K1, K0) − PapkovichK: U = −xK0, W = 4(1−ν)K0 − xK1
    CombinedK,
}

const LOVE_TERMS: [LoveTerm; 4] = [
    LoveTerm::PotentialI,
    LoveTerm::PapkovichI,
    LoveTerm::PapkovichK,
    LoveTerm::CombinedK,
];

/// Mode `k` of the axisymmetric annulus on a rigid core under `σ_rr(b) = −p0 cos kz` (§2).
#[derive(Clone, Debug)]
pub struct AnnulusAxialMode {
    body: AxialBody,
}

#[derive(Clone, Debug)]
enum AxialBody {
    /// k = 0: the plane-strain Lamé solution (the limit k → 0, see §2)
    PlaneStrain(AnnulusMode),
    Bessel {
        a_m: f64,
        b_m: f64,
        k_per_m: f64,
        lame: Lame,
        coefficients_m: [f64; 4],
    },
}

/// Solves the bonded annulus `a_m ≤ r ≤ b_m` [m] (Young's modulus `e_pa` [Pa], Poisson's ratio
/// `nu`) as a 3-D axisymmetric body under the pressure `p0_pa·cos(k z)` [Pa] at `r = b_m`, axial
/// wavenumber `k_per_m` ≥ 0 [1/m]; `u_z` is `W(r) sin kz` and `σ_rz(b) = 0`.
///
/// Checked for `kb` from 1e-6 to 1e3 (boundary residuals ≤ 1e-12 up to kb = 100; above, the
/// stresses round at ~eps·(λ/μ)·kb, 1.6e-12 at kb = 1e3 and ν = 0.499; a one-off run found
/// kb = 1e-8 exact to rounding and kb = 1e5 at 1e-11). At `k = 0` it is the
/// plane-strain Lamé mode, which small `k` approaches as `c (kb)²/(1 − 2ν)` (module docs, §2).
pub fn annulus_axial_mode(
    a_m: f64,
    b_m: f64,
    e_pa: f64,
    nu: f64,
    k_per_m: f64,
    p0_pa: f64,
) -> AnnulusAxialMode {
    assert!(
        k_per_m >= 0.0 && k_per_m.is_finite(),
        "need a wavenumber k ≥ 0"
    );
    if k_per_m == 0.0 {
        let plane = annulus_mode(a_m, b_m, e_pa, nu, 0, p0_pa);
        return AnnulusAxialMode {
            body: AxialBody::PlaneStrain(plane),
        };
    }
    assert!(0.0 < a_m && a_m < b_m, "need 0 < a < b");
    let lame = Lame::new(e_pa, nu);
    let stress_scale = b_m / (1.0 + k_per_m * b_m) / lame.mu_pa;
    let at_a = love_amplitudes(a_m, b_m, k_per_m, nu, a_m);
    let at_b = love_amplitudes(a_m, b_m, k_per_m, nu, b_m);
    let s_b: Vec<Stresses> = at_b
        .iter()
        .map(|d| axial_stresses(&lame, k_per_m, b_m, *d))
        .collect();
    let rows = vec![
        at_a.iter().map(|d| d.u).collect(),
        at_a.iter().map(|d| d.v).collect(),
        s_b.iter().map(|s| s.rr * stress_scale).collect(),
        s_b.iter().map(|s| s.shear * stress_scale).collect(),
    ];
    let rhs = [0.0, 0.0, -p0_pa * stress_scale, 0.0];
    let c = solve_dense(&rows, &rhs);
    AnnulusAxialMode {
        body: AxialBody::Bessel {
            a_m,
            b_m,
            k_per_m,
            lame,
            coefficients_m: [c[0], c[1], c[2], c[3]],
        },
    }
}

/// (U, U', W, W') of the four terms of §2 at `r`, with the I-terms scaled by `e^{−kb}` and the
/// K-terms by `e^{ka}`.
fn love_amplitudes(a_m: f64, b_m: f64, k: f64, nu: f64, r_m: f64) -> [Amplitudes; 4] {
    let x = k * r_m;
    let grow = (k * (r_m - b_m)).exp();
    let decay = (-k * (r_m - a_m)).exp();
    let (i0, i1) = (grow * bessel::i0_scaled(x), grow * bessel::i1_scaled(x));
    let (k0, k1) = (decay * bessel::k0_scaled(x), decay * bessel::k1_scaled(x));
    let c = 4.0 * (1.0 - nu);
    LOVE_TERMS.map(|term| match term {
        LoveTerm::PotentialI => Amplitudes {
            u: i1,
            du: k * (i0 - i1 / x),
            v: -i0,
            dv: -k * i1,
        },
        LoveTerm::PapkovichI => Amplitudes {
            u: c * i1 - x * i0,
            du: k * (c * (i0 - i1 / x) - i0 - x * i1),
            v: x * i1,
            dv: k * x * i0,
        },
        LoveTerm::PapkovichK => Amplitudes {
            u: c * k1 + x * k0,
            du: k * (-c * (k0 + k1 / x) + k0 - x * k1),
            v: x * k1,
            dv: -k * x * k0,
        },
        LoveTerm::CombinedK => Amplitudes {
            u: -x * k0,
            du: -k * (k0 - x * k1),
            v: c * k0 - x * k1,
            dv: k * (x * k0 - c * k1),
        },
    })
}

/// The axisymmetric stresses from (U, U', W, W') at `r` (equations of §2).
fn axial_stresses(lame: &Lame, k: f64, r_m: f64, d: Amplitudes) -> Stresses {
    let tr = d.du + d.u / r_m + k * d.v;
    Stresses {
        rr: lame.lambda_pa * tr + 2.0 * lame.mu_pa * d.du,
        tt: lame.lambda_pa * tr + 2.0 * lame.mu_pa * d.u / r_m,
        zz: lame.lambda_pa * tr + 2.0 * lame.mu_pa * k * d.v,
        shear: lame.mu_pa * (d.dv - k * d.u),
    }
}

impl AnnulusAxialMode {
    fn amplitudes(&self, r_m: f64) -> Amplitudes {
        match &self.body {
            AxialBody::PlaneStrain(plane) => plane.amplitudes(r_m),
            AxialBody::Bessel {
                a_m,
                b_m,
                k_per_m,
                lame,
                coefficients_m,
            } => love_amplitudes(*a_m, *b_m, *k_per_m, lame.nu, r_m)
                .iter()
                .zip(coefficients_m)
                .fold(Amplitudes::default(), |acc, (d, c)| acc.plus(d.scaled(*c))),
        }
    }

    fn stresses(&self, r_m: f64) -> Stresses {
        match &self.body {
            AxialBody::PlaneStrain(plane) => {
                let s = plane.stresses(r_m);
                Stresses { shear: 0.0, ..s }
            }
            AxialBody::Bessel { k_per_m, lame, .. } => {
                axial_stresses(lame, *k_per_m, r_m, self.amplitudes(r_m))
            }
        }
    }

    /// The axial wavenumber k [1/m].
    pub fn wavenumber_per_m(&self) -> f64 {
        match &self.body {
            AxialBody::PlaneStrain(_) => 0.0,
            AxialBody::Bessel { k_per_m, .. } => *k_per_m,
        }
    }

    /// U(r) [m]: `u_r = U cos kz` (negative at b under a positive p0: inward).
    pub fn u_r(&self, r_m: f64) -> f64 {
        self.amplitudes(r_m).u
    }

    /// W(r) [m]: `u_z = W sin kz` (zero at k = 0).
    pub fn u_z(&self, r_m: f64) -> f64 {
        match &self.body {
            AxialBody::PlaneStrain(_) => 0.0,
            AxialBody::Bessel { .. } => self.amplitudes(r_m).v,
        }
    }

    /// Amplitude of `σ_rr = S cos kz` [Pa]; `σ_rr(a)` is the normal stress on the bone.
    pub fn sigma_rr(&self, r_m: f64) -> f64 {
        self.stresses(r_m).rr
    }

    /// Amplitude of `σ_θθ = S cos kz` [Pa].
    pub fn sigma_thetatheta(&self, r_m: f64) -> f64 {
        self.stresses(r_m).tt
    }

    /// Amplitude of `σ_zz = S cos kz` [Pa].
    pub fn sigma_zz(&self, r_m: f64) -> f64 {
        self.stresses(r_m).zz
    }

    /// Amplitude of `σ_rz = S sin kz` [Pa].
    pub fn sigma_rz(&self, r_m: f64) -> f64 {
        self.stresses(r_m).shear
    }
}

pub mod bessel {
    //! Modified Bessel functions of orders 0 and 1, to about 1e-15 relative for `x > 0`.
    //!
    //! * `I_ν`, `x ≤ 25`: the power series (A&S 9.6.10)
    //!   `I_ν(x) = Σ_j (x²/4)^j (x/2)^ν / (j! (j+ν)!)`, every term positive, so no cancellation.
    //! * `I_ν`, `x > 25`: the large-argument expansion (A&S 9.7.1), with `μ = 4ν²`,
    //!   `e^{−x} I_ν(x) ≈ (2πx)^{−½} Σ_j t_j`, `t_0 = 1`, `t_j = −t_{j−1} (μ − (2j−1)²)/(8 j x)`,
    //!   summed until the terms stop decreasing or drop below 1e-17; the smallest term at x = 25 is
    //!   ~e^{−50}, and the neglected exponentially small part is `e^{−2x}` relative.
    //! * `K_ν`, every `x > 0`: the integral (A&S 9.6.24) `e^{x} K_ν(x) = ∫_0^∞ e^{−x(cosh t − 1)}
    //!   cosh νt dt` by the trapezoidal rule, which converges geometrically for this analytic,
    //!   double-exponentially decaying integrand (Trefethen & Weideman, SIAM Rev. 56 (2014)). Its
    //!   error is the integrand's Fourier transform at `2π/h`: ~`e^{−π²/h}` for small x and, where
    //!   the integrand is a Gaussian of width `x^{−½}`, `~e^{−2π²/(x h²)}`; `h = min(0.1, 0.5/√x)`
    //!   keeps both below e^{−78}. `cosh t − 1` is evaluated as `2 sinh²(t/2)`; the positive terms
    //!   are summed with Neumaier's compensation.
    //!
    //! The `*_scaled` forms are `e^{−x} I_ν(x)` and `e^{x} K_ν(x)`, finite for every x; the plain
    //! ones overflow above x ≈ 700 (I) or underflow (K), as the functions do.

    /// Where the I series hands over to the large-argument expansion.
    pub const I_SERIES_LIMIT: f64 = 25.0;
    /// A term this small relative to the running sum ends a series or the trapezoid.
    const SERIES_TAIL: f64 = 1e-17;
    /// At most this many terms of any sum (the trapezoid needs ~7000 at x = 1e-300).
    const MAX_TERMS: usize = 100_000;

    /// e^{−x} I_ν(x) by the power series (accurate for every x ≥ 0; slow for large x).
    pub fn i_scaled_series(order: u32, x: f64) -> f64 {
        assert!(order <= 1 && x >= 0.0, "orders 0 and 1, x ≥ 0");
        let q = 0.25 * x * x;
        let mut term = if order == 0 { 1.0 } else { 0.5 * x };
        let mut sum = term;
        for j in 1..MAX_TERMS {
            let jf = j as f64;
            term *= q / (jf * (jf + f64::from(order)));
            sum += term;
            if term <= SERIES_TAIL * sum {
                break;
            }
        }
        sum * (-x).exp()
    }

    /// e^{−x} I_ν(x) by the large-argument expansion (accurate for x ≳ 20).
    pub fn i_scaled_asymptotic(order: u32, x: f64) -> f64 {
        assert!(order <= 1 && x > 0.0, "orders 0 and 1, x > 0");
        let mu = 4.0 * f64::from(order * order);
        let mut term = 1.0_f64;
        let mut sum = 1.0_f64;
        for j in 1..MAX_TERMS {
            let odd = (2 * j - 1) as f64;
            let next = -term * (mu - odd * odd) / (8.0 * j as f64 * x);
            if next.abs() >= term.abs() {
                break;
            }
            term = next;
            sum += term;
            if term.abs() <= SERIES_TAIL * sum.abs() {
                break;
            }
        }
        sum / (2.0 * std::f64::consts::PI * x).sqrt()
    }

    fn i_scaled(order: u32, x: f64) -> f64 {
        if x <= I_SERIES_LIMIT {
            i_scaled_series(order, x)
        } else {
            i_scaled_asymptotic(order, x)
        }
    }

    /// e^{x} K_ν(x), x > 0, by the trapezoidal rule on A&S 9.6.24.
    fn k_scaled(order: u32, x: f64) -> f64 {
        assert!(
            order <= 1 && x > 0.0 && x.is_finite(),
            "orders 0 and 1, 0 < x < ∞"
        );
        let nu = f64::from(order);
        let h = (0.5 / x.sqrt()).min(0.1);
        // Neumaier's compensated sum; the t = 0 point has weight ½
        let (mut sum, mut compensation) = (0.5_f64, 0.0_f64);
        for j in 1..MAX_TERMS {
            let t = j as f64 * h;
            let half = (0.5 * t).sinh();
            let term = (-2.0 * x * half * half).exp() * (nu * t).cosh();
            let next = sum + term;
            compensation += if sum.abs() >= term.abs() {
                (sum - next) + term
            } else {
                (term - next) + sum
            };
            sum = next;
            // past the integrand's peak (x cosh t ≥ ν) and negligible
            if term <= SERIES_TAIL * sum && x * t.cosh() >= nu {
                break;
            }
        }
        h * (sum + compensation)
    }

    /// e^{−x} I0(x), x ≥ 0.
    pub fn i0_scaled(x: f64) -> f64 {
        i_scaled(0, x)
    }

    /// e^{−x} I1(x), x ≥ 0.
    pub fn i1_scaled(x: f64) -> f64 {
        i_scaled(1, x)
    }

    /// e^{x} K0(x), x > 0.
    pub fn k0_scaled(x: f64) -> f64 {
        k_scaled(0, x)
    }

    /// e^{x} K1(x), x > 0.
    pub fn k1_scaled(x: f64) -> f64 {
        k_scaled(1, x)
    }

    /// I0(x), x ≥ 0.
    pub fn i0(x: f64) -> f64 {
        i0_scaled(x) * x.exp()
    }

    /// I1(x), x ≥ 0.
    pub fn i1(x: f64) -> f64 {
        i1_scaled(x) * x.exp()
    }

    /// K0(x), x > 0.
    pub fn k0(x: f64) -> f64 {
        k0_scaled(x) * (-x).exp()
    }

    /// K1(x), x > 0.
    pub fn k1(x: f64) -> f64 {
        k1_scaled(x) * (-x).exp()
    }
}
