//! Self-checks of the closed forms in `support::closed_form` before the finite elements are tested
//! against them: the Bessel functions against tabulated values and identities; each annulus
//! solution satisfies its boundary conditions, Hooke's law and equilibrium (by finite differences,
//! independent of the derivation) and reaches its known limits (Lamé written out here, the
//! confined-compression thin layer, the half-space, the long-wave plane-strain limit).
//!
//! Run with `--nocapture` to see the measured residuals.

mod support;

use support::closed_form::{annulus_axial_mode, annulus_mode, bessel, AnnulusAxialMode};

/// Boundary conditions hold to this, relative to p0 (stresses) or to the skin's displacement.
const BOUNDARY_TOL: f64 = 1e-12;
/// Equilibrium residual by finite differences of the stresses, relative to p0/b.
const EQUILIBRIUM_TOL: f64 = 1e-6;
/// Stresses from finite differences of the displacements (Hooke's law), relative to p0.
const HOOKE_TOL: f64 = 1e-8;
/// Bessel functions against reference values and identities, relative.
const BESSEL_TOL: f64 = 1e-13;
/// The long-wave axisymmetric answer against plane strain at kb = 1e-4, relative.
const LONG_WAVE_TOL: f64 = 1e-6;

const MODES: [u32; 5] = [0, 1, 2, 3, 6];
const POISSON: [f64; 4] = [0.3, 0.45, 0.49, 0.499];
/// (a, b) [m]: the shank (bone 12 mm, skin 50 mm), a thin and a thick layer
const GEOMETRIES: [(f64, f64); 3] = [(0.012, 0.05), (0.04, 0.05), (0.003, 0.05)];
const E_PA: f64 = 50e3;
const P0_PA: f64 = 1e3;

/// (λ, μ) written out here, independently of the module.
fn lame_pa(e_pa: f64, nu: f64) -> (f64, f64) {
    (
        e_pa * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        e_pa / (2.0 * (1.0 + nu)),
    )
}

/// Five-point central difference f'(r), error O(h⁴).
fn derivative(f: impl Fn(f64) -> f64, r: f64, h: f64) -> f64 {
    (f(r - 2.0 * h) - 8.0 * f(r - h) + 8.0 * f(r + h) - f(r + 2.0 * h)) / (12.0 * h)
}

/// The difference step at `r`: 1e-3 of the shortest length the field varies on (the layer, the
/// mode's wavelength `r/(n+1)` round the circle, the decay length `1/k` in depth). The five-point
/// stencil's truncation is then ~(1e-3)⁴ relative, and rounding (amplified by λ/μ = 499 at
/// ν = 0.499) stays far below the tolerances.
fn step(a: f64, b: f64, r: f64, n: u32, k: f64) -> f64 {
    let wavelength = r / f64::from(n + 1);
    let decay = if k > 0.0 { 1.0 / k } else { f64::INFINITY };
    1e-3 * (b - a).min(wavelength).min(decay)
}

/// Interior radii, away from the ends by more than a difference stencil.
fn interior(a: f64, b: f64) -> impl Iterator<Item = f64> {
    const SAMPLES: usize = 17;
    (0..SAMPLES).map(move |i| a + (b - a) * (i as f64 + 0.5) / SAMPLES as f64)
}

fn cases() -> impl Iterator<Item = (f64, f64, f64, u32)> {
    GEOMETRIES.into_iter().flat_map(|(a, b)| {
        POISSON
            .into_iter()
            .flat_map(move |nu| MODES.into_iter().map(move |n| (a, b, nu, n)))
    })
}

#[test]
fn bessel_functions_match_tabulated_values() {
    // (x, I0, I1, K0, K1): A&S Table 9.8 to its printed digits; here the doubles nearest a
    // 40-digit arbitrary-precision evaluation (mpmath 1.3)
    let table = [
        (
            0.001,
            1.0000002500000156,
            0.0005000000625000026,
            7.023688800562382,
            999.9962381560856,
        ),
        (
            0.1,
            1.0025015629340956,
            0.050062526047092694,
            2.427069024702017,
            9.853844780870606,
        ),
        (
            1.0,
            1.2660658777520084,
            0.565159103992485,
            0.42102443824070834,
            0.6019072301972346,
        ),
        (
            5.0,
            27.239871823604446,
            24.335642142450528,
            0.0036910983340425942,
            0.004044613445452165,
        ),
        (
            20.0,
            43558282.559553534,
            42454973.38512777,
            5.741237815336525e-10,
            5.883057969557038e-10,
        ),
        (
            50.0,
            2.9325537838493362e20,
            2.903078590103557e20,
            3.4101677497894956e-23,
            3.4441022267175555e-23,
        ),
        (
            200.0,
            2.0396871734097245e85,
            2.034581549332063e85,
            1.2256819797765334e-88,
            1.2287423734729859e-88,
        ),
    ];
    let mut worst = 0.0_f64;
    for (x, i0, i1, k0, k1) in table {
        for (name, got, want) in [
            ("I0", bessel::i0(x), i0),
            ("I1", bessel::i1(x), i1),
            ("K0", bessel::k0(x), k0),
            ("K1", bessel::k1(x), k1),
        ] {
            let rel = (got / want - 1.0).abs();
            worst = worst.max(rel);
            assert!(
                rel < BESSEL_TOL,
                "{name}({x}) = {got:e}, want {want:e} (rel {rel:e})"
            );
        }
    }
    println!("Bessel functions against the table: worst relative error {worst:.1e}");
}

#[test]
fn bessel_wronskian_holds_from_tiny_to_large_arguments() {
    // A&S 9.6.15: I0 K1 + I1 K0 = 1/x; the scaled forms' exponentials cancel
    let mut worst = 0.0_f64;
    for i in 0..=120 {
        let x = 10f64.powf(-6.0 + 9.0 * f64::from(i) / 120.0);
        let w = bessel::i0_scaled(x) * bessel::k1_scaled(x)
            + bessel::i1_scaled(x) * bessel::k0_scaled(x);
        let rel = (w * x - 1.0).abs();
        worst = worst.max(rel);
        assert!(rel < BESSEL_TOL, "Wronskian at x = {x:e}: x·W = {}", w * x);
    }
    println!("Wronskian, x in [1e-6, 1e3]: worst relative error {worst:.1e}");
}

#[test]
fn bessel_i_series_and_expansion_agree_where_they_hand_over() {
    let mut worst = 0.0_f64;
    for i in 0..=40 {
        let x = 20.0 + f64::from(i);
        for order in 0..=1 {
            let series = bessel::i_scaled_series(order, x);
            let expansion = bessel::i_scaled_asymptotic(order, x);
            let rel = (series / expansion - 1.0).abs();
            worst = worst.max(rel);
            assert!(
                rel < BESSEL_TOL,
                "I{order}({x}): series {series:e}, expansion {expansion:e}"
            );
        }
    }
    println!("I series against expansion, x in [20, 60]: worst relative difference {worst:.1e}");
}

#[test]
fn plane_modes_meet_their_boundary_conditions() {
    let mut worst = 0.0_f64;
    for (a, b, nu, n) in cases() {
        let mode = annulus_mode(a, b, E_PA, nu, n, P0_PA);
        let skin = mode.u_r(b).abs().max(mode.u_theta(b).abs());
        let residuals = [
            mode.u_r(a) / skin,
            mode.u_theta(a) / skin,
            (mode.sigma_rr(b) + P0_PA) / P0_PA,
            mode.sigma_rtheta(b) / P0_PA,
        ];
        for r in residuals {
            worst = worst.max(r.abs());
            assert!(
                r.abs() < BOUNDARY_TOL,
                "n = {n}, ν = {nu}, a = {a}: {residuals:?}"
            );
        }
        assert!(
            mode.u_r(b) < 0.0,
            "n = {n}, ν = {nu}: the skin moves inward under the pressure"
        );
    }
    println!("plane modes, boundary conditions: worst relative residual {worst:.1e}");
}

#[test]
fn plane_modes_are_in_equilibrium_by_finite_differences() {
    let mut worst = 0.0_f64;
    for (a, b, nu, n) in cases() {
        let mode = annulus_mode(a, b, E_PA, nu, n, P0_PA);
        let nf = f64::from(n);
        for r in interior(a, b) {
            let h = step(a, b, r, n, 0.0);
            let (rr, tt, rt) = (
                mode.sigma_rr(r),
                mode.sigma_thetatheta(r),
                mode.sigma_rtheta(r),
            );
            let radial = derivative(|s| mode.sigma_rr(s), r, h) + (rr - tt) / r + nf * rt / r;
            let hoop = derivative(|s| mode.sigma_rtheta(s), r, h) + 2.0 * rt / r - nf * tt / r;
            for res in [radial, hoop] {
                let rel = res.abs() / (P0_PA / b);
                worst = worst.max(rel);
                assert!(
                    rel < EQUILIBRIUM_TOL,
                    "n = {n}, ν = {nu}, a = {a}, r = {r}: {rel:e}"
                );
            }
        }
    }
    println!("plane modes, Navier residual by differences: worst {worst:.1e} of p0/b");
}

#[test]
fn plane_mode_stresses_follow_from_their_displacements() {
    let mut worst = 0.0_f64;
    for (a, b, nu, n) in cases() {
        let mode = annulus_mode(a, b, E_PA, nu, n, P0_PA);
        let (lambda, mu) = lame_pa(E_PA, nu);
        let nf = f64::from(n);
        for r in interior(a, b) {
            let h = step(a, b, r, n, 0.0);
            let (u, v) = (mode.u_r(r), mode.u_theta(r));
            let e_rr = derivative(|s| mode.u_r(s), r, h);
            let e_tt = (u + nf * v) / r;
            let gamma = derivative(|s| mode.u_theta(s), r, h) - v / r - nf * u / r;
            let tr = e_rr + e_tt;
            let pairs = [
                (mode.sigma_rr(r), lambda * tr + 2.0 * mu * e_rr),
                (mode.sigma_thetatheta(r), lambda * tr + 2.0 * mu * e_tt),
                (mode.sigma_rtheta(r), mu * gamma),
                (
                    mode.sigma_zz(r),
                    nu * (mode.sigma_rr(r) + mode.sigma_thetatheta(r)),
                ),
            ];
            for (got, want) in pairs {
                let rel = (got - want).abs() / P0_PA;
                worst = worst.max(rel);
                assert!(
                    rel < HOOKE_TOL,
                    "n = {n}, ν = {nu}, r = {r}: {got} vs {want}"
                );
            }
        }
    }
    println!(
        "plane modes, stresses against Hooke of differenced displacements: worst {worst:.1e} of p0"
    );
}

/// Lamé's bonded annulus written out: `U = A(r − a²/r)`,
/// `A = −p0 (1+ν)(1−2ν) / (E (1 + (1−2ν) a²/b²))`, `σ_rr(a) = −2(1−ν) p0 / (1 + (1−2ν) a²/b²)`.
fn lame_by_hand(a: f64, b: f64, e: f64, nu: f64, p0: f64) -> (f64, f64) {
    let rho2 = (a / b).powi(2);
    let amplitude = -p0 * (1.0 + nu) * (1.0 - 2.0 * nu) / (e * (1.0 + (1.0 - 2.0 * nu) * rho2));
    let u_b = amplitude * (b - a * a / b);
    let sigma_a = -2.0 * (1.0 - nu) * p0 / (1.0 + (1.0 - 2.0 * nu) * rho2);
    (u_b, sigma_a)
}

#[test]
fn mode_zero_is_lames_solution() {
    let mut worst = 0.0_f64;
    for (a, b) in GEOMETRIES {
        for nu in POISSON.into_iter().chain([0.0, -0.5, 0.4999]) {
            let mode = annulus_mode(a, b, E_PA, nu, 0, P0_PA);
            let (u_b, sigma_a) = lame_by_hand(a, b, E_PA, nu, P0_PA);
            for (got, want) in [(mode.u_r(b), u_b), (mode.sigma_rr(a), sigma_a)] {
                let rel = (got / want - 1.0).abs();
                worst = worst.max(rel);
                assert!(
                    rel < BOUNDARY_TOL,
                    "ν = {nu}, a = {a}: {got:e} vs Lamé {want:e}"
                );
            }
        }
    }
    println!("n = 0 against Lamé by hand: worst relative difference {worst:.1e}");
}

#[test]
fn thin_annulus_tends_to_confined_compression() {
    // u(b) = −p0 h/M · R with R − 1 = (2μ/M − ½) h/b + O((h/b)²), |O(..)| ≤ 2 (h/b)² for
    // h/b ≤ 0.1 (expanding Lamé's u(b) in ε = h/b: R = (1 − ε/2)/(1 − 2sε + sε²), s = μ/M)
    let b = 0.05;
    for nu in POISSON {
        let (lambda, mu) = lame_pa(E_PA, nu);
        let m = lambda + 2.0 * mu;
        let first_order = 2.0 * mu / m - 0.5;
        for eps in [0.1, 1e-2, 1e-3] {
            let h = eps * b;
            let mode = annulus_mode(b - h, b, E_PA, nu, 0, P0_PA);
            let confined = -P0_PA * h / m;
            let deviation = mode.u_r(b) / confined - 1.0;
            let beyond_first = (deviation - first_order * eps).abs();
            assert!(
                beyond_first <= 2.0 * eps * eps,
                "ν = {nu}, h/b = {eps}: R − 1 = {deviation:e}, first order {:e}",
                first_order * eps
            );
            println!("thin layer ν = {nu}, h/b = {eps:e}: u(b)/(−p0 h/M) − 1 = {deviation:.3e}");
        }
    }
}

#[test]
fn mode_one_passes_the_pressures_net_force_to_the_core() {
    // the x-force through the circle r, ∫(σ_rr cos θ − σ_rθ sin θ) r dθ = π r (S_rr − S_rθ),
    // is the pressure's −π b p0 at every r (the ln r term carries it)
    let mut worst = 0.0_f64;
    for (a, b) in GEOMETRIES {
        for nu in POISSON {
            let mode = annulus_mode(a, b, E_PA, nu, 1, P0_PA);
            for r in interior(a, b).chain([a, b]) {
                let force = r * (mode.sigma_rr(r) - mode.sigma_rtheta(r));
                let rel = (force / (-b * P0_PA) - 1.0).abs();
                worst = worst.max(rel);
                assert!(
                    rel < BOUNDARY_TOL,
                    "ν = {nu}, a = {a}, r = {r}: {force} vs {}",
                    -b * P0_PA
                );
            }
        }
    }
    println!("n = 1 force through every circle: worst relative difference {worst:.1e}");
}

#[test]
fn plane_mode_with_kolosov_constant_n_plus_one_is_regular() {
    // n = 2, ν = 0 makes κ = n + 1, where the r^{n+1} term has no radial part
    for n in [2, 3] {
        let nu = (3.0 - f64::from(n + 1)) / 4.0;
        let (a, b) = GEOMETRIES[0];
        let mode = annulus_mode(a, b, E_PA, nu, n, P0_PA);
        let skin = mode.u_r(b).abs();
        assert!(
            mode.u_r(a).abs() / skin < BOUNDARY_TOL && mode.u_theta(a).abs() / skin < BOUNDARY_TOL
        );
        assert!(((mode.sigma_rr(b) + P0_PA) / P0_PA).abs() < BOUNDARY_TOL);
        assert!((mode.sigma_rtheta(b) / P0_PA).abs() < BOUNDARY_TOL);
    }
}

#[test]
fn high_modes_tend_to_the_half_space() {
    // a surface pressure p0 cos(x n/b) on a half-space: U = −(1−ν) p0 b/(μ n); the curvature
    // correction is O(1/n)
    let (a, b) = GEOMETRIES[0];
    for nu in POISSON {
        let (_, mu) = lame_pa(E_PA, nu);
        for n in [50_u32, 200] {
            let mode = annulus_mode(a, b, E_PA, nu, n, P0_PA);
            let half_space = -(1.0 - nu) * P0_PA * b / (mu * f64::from(n));
            let rel = mode.u_r(b) / half_space - 1.0;
            println!("n = {n}, ν = {nu}: U(b)/half-space − 1 = {rel:.3e}");
            assert!(rel.abs() < 1.0 / f64::from(n), "n = {n}, ν = {nu}: {rel:e}");
        }
    }
}

/// kb values for the axisymmetric checks. (At kb = 1e3 the boundary residual of σ_rr reaches
/// 1.6e-12 at ν = 0.499: forming λ tr + 2μU' from terms of size (λ/μ)·kb·p0 rounds at
/// eps·499·kb; the solution is fine, see short_axial_waves_tend_to_the_half_space.)
const WAVENUMBERS_KB: [f64; 7] = [1e-6, 1e-2, 0.1, 1.0, 3.0, 10.0, 100.0];

fn axial_cases() -> impl Iterator<Item = (f64, f64, f64, f64)> {
    GEOMETRIES.into_iter().flat_map(|(a, b)| {
        POISSON
            .into_iter()
            .flat_map(move |nu| WAVENUMBERS_KB.into_iter().map(move |kb| (a, b, nu, kb / b)))
    })
}

fn axial(a: f64, b: f64, nu: f64, k: f64) -> AnnulusAxialMode {
    annulus_axial_mode(a, b, E_PA, nu, k, P0_PA)
}

#[test]
fn axial_modes_meet_their_boundary_conditions() {
    let mut worst = 0.0_f64;
    for (a, b, nu, k) in axial_cases() {
        let mode = axial(a, b, nu, k);
        let skin = mode.u_r(b).abs().max(mode.u_z(b).abs());
        let residuals = [
            mode.u_r(a) / skin,
            mode.u_z(a) / skin,
            (mode.sigma_rr(b) + P0_PA) / P0_PA,
            mode.sigma_rz(b) / P0_PA,
        ];
        for r in residuals {
            worst = worst.max(r.abs());
            assert!(
                r.abs() < BOUNDARY_TOL,
                "kb = {}, ν = {nu}, a = {a}: {residuals:?}",
                k * b
            );
        }
        assert!(
            mode.u_r(b) < 0.0,
            "kb = {}, ν = {nu}: the skin moves inward",
            k * b
        );
    }
    println!("axial modes, boundary conditions: worst relative residual {worst:.1e}");
}

#[test]
fn axial_modes_are_in_equilibrium_by_finite_differences() {
    let mut worst = 0.0_f64;
    for (a, b, nu, k) in axial_cases() {
        let mode = axial(a, b, nu, k);
        for r in interior(a, b) {
            let h = step(a, b, r, 0, k);
            let (rr, tt, zz, rz) = (
                mode.sigma_rr(r),
                mode.sigma_thetatheta(r),
                mode.sigma_zz(r),
                mode.sigma_rz(r),
            );
            let radial = derivative(|s| mode.sigma_rr(s), r, h) + (rr - tt) / r + k * rz;
            let axial = derivative(|s| mode.sigma_rz(s), r, h) + rz / r - k * zz;
            for res in [radial, axial] {
                let rel = res.abs() / (P0_PA / b);
                worst = worst.max(rel);
                assert!(
                    rel < EQUILIBRIUM_TOL,
                    "kb = {}, ν = {nu}, a = {a}, r = {r}: {rel:e}",
                    k * b
                );
            }
        }
    }
    println!("axial modes, Navier residual by differences: worst {worst:.1e} of p0/b");
}

#[test]
fn axial_mode_stresses_follow_from_their_displacements() {
    let mut worst = 0.0_f64;
    for (a, b, nu, k) in axial_cases() {
        let mode = axial(a, b, nu, k);
        let (lambda, mu) = lame_pa(E_PA, nu);
        for r in interior(a, b) {
            let h = step(a, b, r, 0, k);
            let (u, w) = (mode.u_r(r), mode.u_z(r));
            let e_rr = derivative(|s| mode.u_r(s), r, h);
            let (e_tt, e_zz) = (u / r, k * w);
            let gamma = derivative(|s| mode.u_z(s), r, h) - k * u;
            let tr = e_rr + e_tt + e_zz;
            let pairs = [
                (mode.sigma_rr(r), lambda * tr + 2.0 * mu * e_rr),
                (mode.sigma_thetatheta(r), lambda * tr + 2.0 * mu * e_tt),
                (mode.sigma_zz(r), lambda * tr + 2.0 * mu * e_zz),
                (mode.sigma_rz(r), mu * gamma),
            ];
            for (got, want) in pairs {
                let rel = (got - want).abs() / P0_PA;
                worst = worst.max(rel);
                assert!(
                    rel < HOOKE_TOL,
                    "kb = {}, ν = {nu}, r = {r}: {got} vs {want}",
                    k * b
                );
            }
        }
    }
    println!(
        "axial modes, stresses against Hooke of differenced displacements: worst {worst:.1e} of p0"
    );
}

/// The long-wave check's kb: the brief's 1e-4, except for ν = 0.499, where the plane-strain
/// answer itself is small (∝ 1 − 2ν: an incompressible annulus on a rigid core cannot move in
/// plane strain) while the axial squeeze-flow the wave allows is not, so the relative correction
/// ≈ c (kb)²/(1 − 2ν) (c ≈ 0.002–1.03 over the geometries here) is 1.9e-6 at kb = 1e-4 and 1.9e-8 at kb = 1e-5.
fn long_wave_kb(nu: f64) -> f64 {
    if nu < 0.495 {
        1e-4
    } else {
        1e-5
    }
}

#[test]
fn long_axial_waves_tend_to_plane_strain_not_plane_stress() {
    for (a, b) in GEOMETRIES {
        for nu in POISSON {
            let (u_plane, sigma_plane) = lame_by_hand(a, b, E_PA, nu, P0_PA);
            // plane stress (σ_zz = 0) is plane strain with E* = E(1+2ν)/(1+ν)², ν* = ν/(1+ν)
            let (u_stress, _) = lame_by_hand(
                a,
                b,
                E_PA * (1.0 + 2.0 * nu) / (1.0 + nu).powi(2),
                nu / (1.0 + nu),
                P0_PA,
            );
            let kb = long_wave_kb(nu);
            let mode = axial(a, b, nu, kb / b);
            let rel_u = (mode.u_r(b) / u_plane - 1.0).abs();
            let rel_sigma = (mode.sigma_rr(a) / sigma_plane - 1.0).abs();
            assert!(
                rel_u < LONG_WAVE_TOL && rel_sigma < LONG_WAVE_TOL,
                "kb = {kb:e}, ν = {nu}, a = {a}: {rel_u:e} {rel_sigma:e}"
            );
            // ε_zz = kW → 0 like (kb)² p0/μ (the bonded core anchors u_z): not plane stress
            let (_, mu) = lame_pa(E_PA, nu);
            let strain_zz = interior(a, b)
                .map(|r| (mode.wavenumber_per_m() * mode.u_z(r)).abs())
                .fold(0.0, f64::max);
            assert!(
                strain_zz < LONG_WAVE_TOL * P0_PA / mu,
                "ν = {nu}, a = {a}: ε_zz {strain_zz:e}"
            );
            let off_plane_stress = (mode.u_r(b) / u_stress - 1.0).abs();
            assert!(
                off_plane_stress > 1e3 * LONG_WAVE_TOL,
                "ν = {nu}: {off_plane_stress:e}"
            );
            println!(
                "kb = {kb:e}, ν = {nu}, a = {a}: U(b) vs plane strain {rel_u:.1e}, σ_rr(a) {rel_sigma:.1e}, \
                 max|ε_zz|·μ/p0 {:.1e}, vs plane stress {off_plane_stress:.2e}",
                strain_zz * mu / P0_PA
            );
        }
    }
}

#[test]
fn long_wave_error_falls_as_the_square_of_the_wavenumber() {
    // U(b)/U_plane − 1 ≈ c (kb)²/(1 − 2ν), c ≈ 0.002 (thin) … 1.03 (thick), see long_wave_kb
    for (a, b) in GEOMETRIES {
        for nu in POISSON {
            let (u_plane, _) = lame_by_hand(a, b, E_PA, nu, P0_PA);
            let error = |kb: f64| axial(a, b, nu, kb / b).u_r(b) / u_plane - 1.0;
            let (coarse, fine) = (error(1e-2), error(1e-3));
            let ratio = coarse / fine;
            let c = fine * (1.0 - 2.0 * nu) / 1e-6;
            println!(
                "a = {a}, ν = {nu}: U(b) error {coarse:.3e} at kb = 1e-2, {fine:.3e} at 1e-3 \
                 (ratio {ratio:.2}), c = error·(1−2ν)/(kb)² = {c:.3}"
            );
            assert!(
                (90.0..110.0).contains(&ratio),
                "ν = {nu}: error ratio {ratio}"
            );
            assert!(0.0 < c && c < 2.0, "ν = {nu}, a = {a}: c = {c}");
        }
    }
}

#[test]
fn zero_wavenumber_is_the_plane_strain_mode() {
    let (a, b) = GEOMETRIES[0];
    for nu in POISSON {
        let mode = axial(a, b, nu, 0.0);
        let plane = annulus_mode(a, b, E_PA, nu, 0, P0_PA);
        for r in interior(a, b).chain([a, b]) {
            assert_eq!(mode.u_r(r), plane.u_r(r));
            assert_eq!(mode.sigma_rr(r), plane.sigma_rr(r));
            assert_eq!(mode.u_z(r), 0.0);
            assert_eq!(mode.sigma_rz(r), 0.0);
        }
    }
}

#[test]
fn short_axial_waves_tend_to_the_half_space() {
    // the skin under p0 cos kz on a half-space: U = −(1−ν) p0/(μ k); curvature adds O(1/kb)
    let (a, b) = (0.025, 0.05);
    for nu in POISSON {
        let (_, mu) = lame_pa(E_PA, nu);
        for kb in [100.0, 1000.0] {
            let k = kb / b;
            let half_space = -(1.0 - nu) * P0_PA / (mu * k);
            let rel = axial(a, b, nu, k).u_r(b) / half_space - 1.0;
            println!("kb = {kb}, ν = {nu}: U(b)/half-space − 1 = {rel:.3e}");
            assert!(rel.abs() < 1.0 / kb, "kb = {kb}, ν = {nu}: {rel:e}");
        }
    }
}
