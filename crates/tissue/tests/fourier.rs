//! The cross-section's finite elements at an axial wavenumber `k > 0` against the bonded annulus
//! under a band pressure `p0 cos kz` in closed form (issue 14, "the Fourier-in-z model of a
//! uniform pressure band against the 2-D result at zero wavenumber").
//!
//! The annulus: a rigid core `a = 12 mm` bonded to tissue out to the skin `b = 50 mm`,
//! `E = 50 kPa`; every skin hat loaded with `q = p0` (the pressure is uniform round the skin, its
//! axial profile `cos kz` being the mode's). The FE's mode `k` has `u_x = a cos kz`,
//! `u_y = b cos kz`, `u_z = c sin kz`, the closed form `u_r = U(r) cos kz`, `u_z = W(r) sin kz`
//! (`tests/support/closed_form.rs` §2): the same convention, so the amplitudes compare directly.

mod support;

use cuff_tissue::TissueSection;
use support::closed_form::annulus_axial_mode;

const A_M: f64 = 0.012;
const B_M: f64 = 0.05;
const E_PA: f64 = support::fe::E_PA;
const P0_PA: f64 = 1000.0;

/// The skin's corner spacing of the meshes here \[m\] (midsides halve it).
const SPACING_M: f64 = 1e-3;

fn annulus(nu: f64) -> TissueSection {
    annulus_at(nu, SPACING_M)
}

fn annulus_at(nu: f64, spacing_m: f64) -> TissueSection {
    support::fe::annulus(A_M, B_M, nu, spacing_m)
}

/// The uniform skin pressure `p0` as a load vector: every hat at `q = p0`.
fn uniform_load(sec: &TissueSection) -> Vec<f64> {
    let mut f = vec![0.0; sec.n_free()];
    for j in 0..sec.skin_hats().nodes.len() {
        for (x, y) in f.iter_mut().zip(sec.hat_load(j)) {
            *x += P0_PA * y;
        }
    }
    f
}

/// The skin's displacement amplitudes of mode `k` per skin node: (radial, axial) \[m\].
fn skin_displacements(sec: &TissueSection, f: &[f64], k: f64) -> Vec<(f64, f64)> {
    let u = sec.nodal(&sec.factorise(k).expect("spd").solve(f));
    sec.skin_hats()
        .nodes
        .iter()
        .map(|&i| {
            let x = sec.mesh().nodes[i];
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            ((u[i][0] * x[0] + u[i][1] * x[1]) / r, u[i][2])
        })
        .collect()
}

/// The mean and the worst relative deviation of the skin's radial amplitude from `want`.
fn radial_error(skin: &[(f64, f64)], want: f64) -> (f64, f64) {
    let mean = skin.iter().map(|s| s.0).sum::<f64>() / skin.len() as f64;
    let worst = skin
        .iter()
        .map(|s| (s.0 / want - 1.0).abs())
        .fold(0.0, f64::max);
    (mean, worst)
}

/// The band wavenumbers checked, as `k b`, with the bounds on the 1 mm mesh: the worst relative
/// error of the skin's radial amplitude against `U(b)`, and the worst error of its axial
/// amplitude against `W(b)` relative to `|U(b)|` (the axial amplitude crosses zero as `kb`
/// grows, so it is measured on the radial scale). The bounds are about twice the largest
/// measured over ν = 0.3, 0.45 (the test's report). The error grows as `(kh)²`: the mode's
/// dilatation decays from the skin over `1/k` (5 mm at `kb = 10`) and the element's pressure is
/// one constant per element (first order), so the displacement converges at second order in
/// `kh`, with the corner nodes 1.5–2× worse than the midsides.
const BAND_CASES: [(f64, f64, f64); 5] = [
    (0.01, 1e-5, 1e-5),
    (0.1, 1e-5, 1e-5),
    (1.0, 3e-4, 1e-4),
    (3.0, 4e-3, 1.5e-3),
    (10.0, 4e-2, 1.5e-2),
];
/// The shortest band, `kb = 10`, on the 1 mm and the 0.5 mm mesh: the error must fall at least
/// as `h^1.3` (second order less the pre-asymptotic scatter: measured 1.4 for the worst node at
/// ν = 0.3, 0.25 mm giving 1.9 below it), so that the error of [`BAND_CASES`] is the mesh's.
const SHORT_BAND_MIN_ORDER: f64 = 1.3;

#[test]
fn the_shortest_band_converges_with_the_mesh() {
    let (nu, kb) = (0.45, 10.0);
    let k = kb / B_M;
    let want = annulus_axial_mode(A_M, B_M, E_PA, nu, k, P0_PA).u_r(B_M);
    let errors: Vec<f64> = [SPACING_M, 0.5 * SPACING_M]
        .iter()
        .map(|&h| {
            let sec = annulus_at(nu, h);
            radial_error(&skin_displacements(&sec, &uniform_load(&sec), k), want).1
        })
        .collect();
    let order = (errors[0] / errors[1]).log2();
    eprintln!(
        "ν {nu} kb {kb}: worst rel err {:.3e} at 1 mm, {:.3e} at 0.5 mm, order {order:.2}",
        errors[0], errors[1]
    );
    assert!(order >= SHORT_BAND_MIN_ORDER, "order {order:.2}");
}

#[test]
fn a_band_pressure_cos_kz_gives_the_closed_form_skin_displacement() {
    for nu in [0.3, 0.45] {
        let sec = annulus(nu);
        let f = uniform_load(&sec);
        for (kb, radial_bound, axial_bound) in BAND_CASES {
            let k = kb / B_M;
            let exact = annulus_axial_mode(A_M, B_M, E_PA, nu, k, P0_PA);
            let skin = skin_displacements(&sec, &f, k);
            let (mean, worst) = radial_error(&skin, exact.u_r(B_M));
            let axial = skin
                .iter()
                .map(|s| (s.1 - exact.u_z(B_M)).abs() / exact.u_r(B_M).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "ν {nu} kb {kb}: U(b) {:.6e} m, FE mean {mean:.6e}, worst rel err {worst:.3e}; W(b) {:.4e}, worst axial err / |U| {axial:.3e}",
                exact.u_r(B_M),
                exact.u_z(B_M)
            );
            assert!(worst < radial_bound, "ν {nu} kb {kb}: radial {worst:e}");
            assert!(axial < axial_bound, "ν {nu} kb {kb}: axial {axial:e}");
        }
    }
}

/// The FE at `k = 0` against Lamé on the 1 mm mesh: the uniform pressure converges at O(h³)
/// (its dilatation is uniform, which the element's mean pressure holds exactly); measured
/// 1.9e-6 at ν = 0.3, and 2e-7 on the 0.5 mm mesh, where fe_annulus.rs asserts the 1e-6.
const LAME_BOUND: f64 = 4e-6;
/// How far the FE's `(U(k) − U(0))/U(0)` may lie from the closed form's, relative to the
/// closed form's: the FE's own error of `U` (~2e-6 here) is nearly the same at `k` and at 0 and
/// cancels in the ratio; measured 8e-6 (ν = 0.3) and 1.1e-5 (ν = 0.45) at every `kb`.
const LIMIT_SHIFT_BOUND: f64 = 1e-4;
/// How far `Δ(kb = 0.01)/Δ(kb = 0.001)` may lie from 100 (the `(kb)²` law): the next term,
/// `(kb)⁴`, moves it by ~1e-4 (measured 99.988, 99.987).
const QUADRATIC_LAW_BOUND: f64 = 1e-3;

/// The long-wave limit: the Fourier model's answer as `k → 0` is the 2-D plane-strain (`k = 0`)
/// answer, which is Lamé's. The relative difference `U(k)/U(0) − 1` is quadratic in `kb`
/// (`≈ c (kb)²/(1 − 2ν)`, closed_form.rs §2: the bonded core holds
/// `W(a) = 0` so the axial strain is second order), and the FE follows the closed form's.
/// Measured `c = (U(k)/U(0) − 1)(1 − 2ν)/(kb)²`: 0.095 at ν = 0.3, 0.298 at ν = 0.45 (the
/// `1/(1 − 2ν)` scaling is the near-incompressible one; closed_form.rs quotes `c ≈ 0.4` for this
/// annulus without its ν).
#[test]
fn at_zero_wavenumber_the_fourier_model_is_the_plane_strain_one() {
    for nu in [0.3, 0.45] {
        let sec = annulus(nu);
        let f = uniform_load(&sec);
        let plane = skin_displacements(&sec, &f, 0.0);
        let lame = annulus_axial_mode(A_M, B_M, E_PA, nu, 0.0, P0_PA).u_r(B_M);
        let (u0, worst0) = radial_error(&plane, lame);
        let axial0 = plane.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
        eprintln!(
            "ν {nu} k 0: FE mean {u0:.8e} m, Lamé {lame:.8e}, worst rel err {worst0:.3e}, |c| ≤ {axial0:.1e}"
        );
        assert!(worst0 < LAME_BOUND, "ν {nu}: plane strain {worst0:e}");
        // the axial (antiplane) amplitude is unloaded at k = 0
        assert!(axial0 < LAME_BOUND * lame.abs(), "ν {nu}: c = {axial0:e}");
        let mut shifts = Vec::new();
        for kb in [1e-3, 1e-2, 1e-1] {
            let k = kb / B_M;
            let (uk, _) = radial_error(&skin_displacements(&sec, &f, k), lame);
            let fe_shift = uk / u0 - 1.0;
            let cf_shift = annulus_axial_mode(A_M, B_M, E_PA, nu, k, P0_PA).u_r(B_M) / lame - 1.0;
            let c = fe_shift * (1.0 - 2.0 * nu) / (kb * kb);
            eprintln!(
                "ν {nu} kb {kb}: U(k)/U(0) − 1 FE {fe_shift:.4e}, closed form {cf_shift:.4e} (c = {c:.3}), rel diff {:.2e}",
                fe_shift / cf_shift - 1.0
            );
            assert!(
                (fe_shift / cf_shift - 1.0).abs() < LIMIT_SHIFT_BOUND,
                "ν {nu} kb {kb}: FE {fe_shift:e} against {cf_shift:e}"
            );
            shifts.push(fe_shift);
        }
        let ratio = shifts[1] / shifts[0];
        eprintln!("ν {nu}: Δ(0.01)/Δ(0.001) = {ratio:.3} (the (kb)² law: 100)");
        assert!(
            (ratio / 100.0 - 1.0).abs() < QUADRATIC_LAW_BOUND,
            "ν {nu}: {ratio}"
        );
    }
}
