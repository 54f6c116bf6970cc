//! The deep-tissue answers (bone-surface pressure, largest compressive strain) against the
//! bonded annulus in closed form.

mod support;
use cuff_tissue::{MidPlaneField, TissueSection};
use support::closed_form::annulus_mode;
use support::fe::{annulus, cos_load};

/// A bonded annulus `a..b` under `p0 cos nθ` (hat loads), its plane-strain field as one mode.
fn field(n: u32, nu: f64, spacing: f64) -> (TissueSection, MidPlaneField) {
    let sec = annulus(0.012, 0.05, nu, spacing);
    let f = cos_load(&sec, n, 1000.0);
    let u = sec.nodal(&sec.factorise(0.0).expect("spd").solve(&f));
    let zero = vec![[0.0; 3]; u.len()];
    (
        sec,
        MidPlaneField {
            wavenumber_per_m: 0.0,
            cos_part: u,
            sin_part: zero,
        },
    )
}

/// Recovered stresses converge at first order with the P0 pressure: the bound is the
/// measured error at this mesh with a margin, the order is checked between two meshes.
#[test]
fn the_bone_pressure_of_a_bonded_annulus_is_lames_and_michells() {
    for (n, nu) in [(0u32, 0.45), (1, 0.45), (2, 0.3)] {
        let exact = annulus_mode(0.012, 0.05, 50e3, nu, n, 1000.0);
        let want = -exact.sigma_rr(0.012);
        let mut errs = Vec::new();
        for spacing in [2e-3, 1e-3] {
            let (sec, f) = field(n, nu, spacing);
            let d = sec.deep_tissue(&[f]);
            let e = (d.bone_pressure_pa / want - 1.0).abs();
            eprintln!("n {n} nu {nu} spacing {spacing}: bone pressure {:.2} Pa, exact {want:.2} Pa, err {e:.2e}; strain {:.4e} at {:?}", d.bone_pressure_pa, d.max_compressive_strain, d.strain_at_m);
            errs.push(e);
            // the peak of −σ_rr cos nθ on the bone is at θ = 0 (n ≥ 1) or anywhere (n = 0)
            if n > 0 {
                assert!(
                    d.bone_pressure_at_m[1].abs() < 2.0 * spacing,
                    "{:?}",
                    d.bone_pressure_at_m
                );
            }
        }
        assert!(errs[1] < 0.02, "n {n}: {errs:?}");
        assert!(
            errs[1] < errs[0] || errs[1] < 1e-4,
            "n {n}: no convergence {errs:?}"
        );
    }
}

/// Under a uniform pressure the annulus is compressed radially: at the skin
/// `ε_rr = du/dr`, the largest compression in the section, from Lamé (`u = A r + B/r`).
#[test]
fn the_largest_compressive_strain_of_a_bonded_annulus_is_lames() {
    let (a, b, nu) = (0.012, 0.05, 0.45);
    let exact = annulus_mode(a, b, 50e3, nu, 0, 1000.0);
    // ε_rr = du/dr, ε_θθ = u/r: both compressive; the most negative principal value is
    // attained where |ε_rr| is largest (at the bone, r = a, where u = 0 and du/dr is steepest)
    let h = 1e-7;
    let want = (0..=200)
        .map(|i| a + (b - a) * i as f64 / 200.0)
        .map(|r| {
            let rr = (exact.u_r((r + h).min(b)) - exact.u_r((r - h).max(a)))
                / ((r + h).min(b) - (r - h).max(a));
            let tt = exact.u_r(r) / r;
            -rr.min(tt)
        })
        .fold(0.0, f64::max);
    let (sec, f) = field(0, nu, 1e-3);
    let d = sec.deep_tissue(&[f]);
    let e = (d.max_compressive_strain / want - 1.0).abs();
    eprintln!(
        "strain {:.5e} exact {want:.5e} err {e:.2e} at {:?}",
        d.max_compressive_strain, d.strain_at_m
    );
    assert!(e < 0.01, "{e}");
}
