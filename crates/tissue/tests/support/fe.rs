//! The finite-element side of the annulus tests: a concentric bonded annulus meshed at a
//! spacing, and a skin pressure `p0 cos nθ` as a load vector (every hat at its node's value).

use cuff_tissue::{Material, MeshSettings, Outline, TissueSection};

/// Young's modulus of every annulus test \[Pa\].
pub const E_PA: f64 = 50e3;

/// A bone of radius `a` bonded inside a skin of radius `b` (concentric, m), `ν`, meshed at
/// `spacing` (m) on both, interior edges ≤ 4 spacings, 28°.
pub fn annulus(a: f64, b: f64, nu: f64, spacing: f64) -> TissueSection {
    let circle = |r: f64| Outline::Circle {
        centre_m: [0.0, 0.0],
        radius_m: r,
    };
    let s = MeshSettings {
        skin_spacing_m: spacing,
        bone_spacing_m: spacing,
        max_edge_m: 4.0 * spacing,
        min_angle_deg: 28.0,
    };
    let material = Material {
        youngs_modulus_pa: E_PA,
        poisson: nu,
    };
    TissueSection::new(&circle(b), &[circle(a)], material, &s).expect("mesh")
}

/// The free-dof load of the skin pressure `p0 cos nθ` \[Pa\] (`n = 0`: uniform).
pub fn cos_load(sec: &TissueSection, n: u32, p0: f64) -> Vec<f64> {
    let hats = sec.skin_hats();
    let mut f = vec![0.0; sec.n_free()];
    for j in 0..hats.nodes.len() {
        let q = p0 * (f64::from(n) * hats.angles_rad[j]).cos();
        for (x, y) in f.iter_mut().zip(sec.hat_load(j)) {
            *x += q * y;
        }
    }
    f
}
