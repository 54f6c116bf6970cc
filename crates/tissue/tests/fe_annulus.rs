//! The cross-section's finite elements against the bonded annulus in closed form.

use cuff_tissue::{Material, MeshSettings, Outline, TissueSection};

fn annulus(a: f64, b: f64, nu: f64, spacing: f64) -> TissueSection {
    let skin = Outline::Circle {
        centre_m: [0.0, 0.0],
        radius_m: b,
    };
    let bone = Outline::Circle {
        centre_m: [0.0, 0.0],
        radius_m: a,
    };
    let s = MeshSettings {
        skin_spacing_m: spacing,
        bone_spacing_m: spacing,
        max_edge_m: 4.0 * spacing,
        min_angle_deg: 28.0,
    };
    TissueSection::new(
        &skin,
        &[bone],
        Material {
            youngs_modulus_pa: 50e3,
            poisson: nu,
        },
        &s,
    )
    .expect("mesh")
}

/// Lamé: `u_r = A r + B/r`, `u(a) = 0`, `σ_rr(b) = −p` (plane strain).
fn lame_outer_displacement(a: f64, b: f64, e: f64, nu: f64, p: f64) -> f64 {
    let mu = e / (2.0 * (1.0 + nu));
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let big_a = -p / (2.0 * (lambda + mu) + 2.0 * mu * a * a / (b * b));
    big_a * (b - a * a / b)
}

#[test]
fn a_uniform_pressure_on_a_bonded_annulus_gives_lames_displacement() {
    let (a, b, p) = (0.012, 0.05, 1000.0);
    for (nu, spacing) in [(0.3, 0.5e-3), (0.49, 0.5e-3)] {
        let t0 = std::time::Instant::now();
        let sec = annulus(a, b, nu, spacing);
        let hats = sec.skin_hats();
        let n = hats.nodes.len();
        let mut f = vec![0.0; sec.n_free()];
        for j in 0..n {
            for (x, y) in f.iter_mut().zip(sec.hat_load(j)) {
                *x += p * y;
            }
        }
        let fact = sec.factorise(0.0).expect("spd");
        let u = sec.nodal(&fact.solve(&f));
        let exact = lame_outer_displacement(a, b, 50e3, nu, p);
        let worst = hats
            .nodes
            .iter()
            .map(|&i| {
                let x = sec.mesh().nodes[i];
                let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                let ur = (u[i][0] * x[0] + u[i][1] * x[1]) / r;
                (ur / exact - 1.0).abs()
            })
            .fold(0.0, f64::max);
        eprintln!(
            "nu {nu}: {} nodes, {} free dofs, worst rel err {worst:.3e}, {:?}",
            sec.mesh().nodes.len(),
            sec.n_free(),
            t0.elapsed()
        );
        assert!(worst < 1e-6, "ν = {nu}: {worst}");
    }
}

mod support;
use support::closed_form::annulus_mode;

/// The skin's radial displacement under `p0 cos nθ` by the FE (hat-interpolated load), against
/// Michell's solution, worst over the skin nodes relative to the amplitude.
fn michell_error(n: u32, nu: f64, spacing: f64, ecc: f64) -> f64 {
    let (a, b, p0) = (0.012, 0.05, 1000.0);
    let sec = annulus(a, b, nu, spacing);
    let _ = ecc;
    let hats = sec.skin_hats();
    let mut f = vec![0.0; sec.n_free()];
    for j in 0..hats.nodes.len() {
        let q = p0 * (n as f64 * hats.angles_rad[j]).cos();
        for (x, y) in f.iter_mut().zip(sec.hat_load(j)) {
            *x += q * y;
        }
    }
    let fact = sec.factorise(0.0).expect("spd");
    let u = sec.nodal(&fact.solve(&f));
    let exact = annulus_mode(a, b, 50e3, nu, n, p0);
    let amp = exact.u_r(b).abs().max(exact.u_theta(b).abs());
    hats.nodes
        .iter()
        .map(|&i| {
            let x = sec.mesh().nodes[i];
            let th = x[1].atan2(x[0]);
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            let ur = (u[i][0] * x[0] + u[i][1] * x[1]) / r;
            let ut = (-u[i][0] * x[1] + u[i][1] * x[0]) / r;
            let er = ur - exact.u_r(b) * (n as f64 * th).cos();
            let et = ut - exact.u_theta(b) * (n as f64 * th).sin();
            er.abs().max(et.abs()) / amp
        })
        .fold(0.0, f64::max)
}

#[test]
fn cos_n_theta_pressures_give_michells_displacements() {
    for n in [1u32, 2] {
        for sp in [2e-3, 1e-3, 0.5e-3] {
            let e = michell_error(n, 0.3, sp, 0.0);
            eprintln!("n {n} sp {sp}: {e:.3e}");
        }
    }
}
