//! The six-node (P2) isoparametric triangle for one axial Fourier mode of a prismatic body,
//! with an element-mean dilatation so that near-incompressible tissue does not lock.
//!
//! # Displacement of one mode
//!
//! For axial wavenumber `k` \[1/m\] the displacement is
//!
//! ```text
//!     u_x = a(x, y) cos kz,    u_y = b(x, y) cos kz,    u_z = c(x, y) sin kz,
//! ```
//!
//! so the strains are `cos kz` times `(a,x, b,y, k c, a,y + b,x)` (xx, yy, zz, xy) and `sin kz`
//! times `(c,x − k a, c,y − k b)` (xz, yz). The period-averaged energy of each is half its
//! amplitude's, a common factor dropped. `k = 0` is plane strain in `(a, b)` plus an antiplane
//! problem in `c`.
//!
//! # Energy, and why it does not lock
//!
//! `W = μ ε_dev : ε_dev + ½ κ (tr ε)²` with `μ = E/(2(1+ν))`, `κ = E/(3(1−2ν))`. The deviatoric
//! part is integrated exactly (6-point rule, degree 4); the volumetric part uses the element's
//! mean dilatation `θ̄ = (1/A_e) ∫ tr ε dA`, i.e. a discontinuous constant pressure per element
//! condensed out (the P2–P0 mixed element, inf–sup stable in 2-D: Boffi, Brezzi & Fortin,
//! *Mixed Finite Element Methods* (2013) §8.6). As `ν → ½` the element keeps its
//! `ℓ − 1` displacement modes free of the penalty, so the answer converges to the
//! incompressible one instead of stiffening without bound.
//!
//! Units: SI (m, Pa).

/// Dofs per node: `(a, b, c)`, the amplitudes of `u_x`, `u_y`, `u_z`.
pub(crate) const DOFS: usize = 3;
/// Dofs per element.
pub(crate) const EDOFS: usize = 6 * DOFS;

/// The 6-point, degree-4 rule on the reference triangle (Dunavant 1985): `(ξ, η, weight)`,
/// weights summing to ½ (the reference area).
pub(crate) fn quadrature() -> [(f64, f64, f64); 6] {
    let (a, wa) = (0.445_948_490_915_965, 0.223_381_589_678_011 * 0.5);
    let (b, wb) = (0.091_576_213_509_771, 0.109_951_743_655_322 * 0.5);
    [
        (a, a, wa),
        (1.0 - 2.0 * a, a, wa),
        (a, 1.0 - 2.0 * a, wa),
        (b, b, wb),
        (1.0 - 2.0 * b, b, wb),
        (b, 1.0 - 2.0 * b, wb),
    ]
}

/// Shape functions and their reference derivatives at `(ξ, η)`; nodes: corners 0, 1, 2 at
/// `(0,0)`, `(1,0)`, `(0,1)`, then the midsides of 0–1, 1–2, 2–0.
pub(crate) fn shape(xi: f64, eta: f64) -> ([f64; 6], [[f64; 2]; 6]) {
    let l1 = 1.0 - xi - eta;
    let (l2, l3) = (xi, eta);
    let n = [
        l1 * (2.0 * l1 - 1.0),
        l2 * (2.0 * l2 - 1.0),
        l3 * (2.0 * l3 - 1.0),
        4.0 * l1 * l2,
        4.0 * l2 * l3,
        4.0 * l3 * l1,
    ];
    // ∂L1 = (−1, −1), ∂L2 = (1, 0), ∂L3 = (0, 1)
    let d = [
        [1.0 - 4.0 * l1, 1.0 - 4.0 * l1],
        [4.0 * l2 - 1.0, 0.0],
        [0.0, 4.0 * l3 - 1.0],
        [4.0 * (l1 - l2), -4.0 * l2],
        [4.0 * l3, 4.0 * l2],
        [-4.0 * l3, 4.0 * (l1 - l3)],
    ];
    (n, d)
}

/// At one point of an element: shape values, physical gradients and `det J`.
pub(crate) struct PointBasis {
    pub n: [f64; 6],
    pub grad: [[f64; 2]; 6],
    pub det_j: f64,
}

/// The basis at `(ξ, η)` of the element with node coordinates `x`.
pub(crate) fn basis_at(x: &[[f64; 2]; 6], xi: f64, eta: f64) -> PointBasis {
    let (n, d) = shape(xi, eta);
    let mut j = [[0.0; 2]; 2]; // j[r][c] = ∂x_r/∂ξ_c
    for a in 0..6 {
        for r in 0..2 {
            for c in 0..2 {
                j[r][c] += x[a][r] * d[a][c];
            }
        }
    }
    let det_j = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = [
        [j[1][1] / det_j, -j[0][1] / det_j],
        [-j[1][0] / det_j, j[0][0] / det_j],
    ]; // inv[c][r] = ∂ξ_c/∂x_r
    let mut grad = [[0.0; 2]; 6];
    for a in 0..6 {
        for r in 0..2 {
            grad[a][r] = d[a][0] * inv[0][r] + d[a][1] * inv[1][r];
        }
    }
    PointBasis { n, grad, det_j }
}

/// The strain-amplitude rows at one point: `B[s][dof]` for the six strains
/// `(xx, yy, zz, xy, xz, yz)` (engineering shears) of mode `k` (module docs).
pub(crate) fn strain_rows(pb: &PointBasis, k: f64) -> [[f64; EDOFS]; 6] {
    let mut b = [[0.0; EDOFS]; 6];
    for a in 0..6 {
        let (nx, ny, kn) = (pb.grad[a][0], pb.grad[a][1], k * pb.n[a]);
        let (ia, ib, ic) = (DOFS * a, DOFS * a + 1, DOFS * a + 2);
        b[0][ia] = nx;
        b[1][ib] = ny;
        b[2][ic] = kn;
        b[3][ia] = ny;
        b[3][ib] = nx;
        b[4][ic] = nx;
        b[4][ia] = -kn;
        b[5][ic] = ny;
        b[5][ib] = -kn;
    }
    b
}

/// Shear and bulk moduli `(μ, κ)` of `E` \[Pa\], `ν`.
pub(crate) fn moduli(youngs_modulus_pa: f64, poisson: f64) -> (f64, f64) {
    (
        youngs_modulus_pa / (2.0 * (1.0 + poisson)),
        youngs_modulus_pa / (3.0 * (1.0 - 2.0 * poisson)),
    )
}

/// The element stiffness (row-major `EDOFS × EDOFS`) of mode `k` for nodes `x` (module docs).
pub(crate) fn stiffness(x: &[[f64; 2]; 6], k: f64, mu: f64, kappa: f64) -> Vec<f64> {
    let mut ke = vec![0.0; EDOFS * EDOFS];
    let mut mean_div = [0.0; EDOFS];
    let mut area = 0.0;
    for (xi, eta, w) in quadrature() {
        let pb = basis_at(x, xi, eta);
        let wd = w * pb.det_j;
        let b = strain_rows(&pb, k);
        area += wd;
        // deviatoric normal block 2μ(I − 11ᵀ/3), shear block μ
        let tr: Vec<f64> = (0..EDOFS).map(|d| b[0][d] + b[1][d] + b[2][d]).collect();
        for (d, t) in tr.iter().enumerate() {
            mean_div[d] += wd * t;
        }
        for p in 0..EDOFS {
            for q in 0..EDOFS {
                let normal: f64 = (0..3).map(|s| b[s][p] * b[s][q]).sum();
                let shear: f64 = (3..6).map(|s| b[s][p] * b[s][q]).sum();
                ke[p * EDOFS + q] += wd * (2.0 * mu * (normal - tr[p] * tr[q] / 3.0) + mu * shear);
            }
        }
    }
    for p in 0..EDOFS {
        for q in 0..EDOFS {
            ke[p * EDOFS + q] += kappa * mean_div[p] * mean_div[q] / area;
        }
    }
    ke
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(x: [[f64; 2]; 3]) -> [[f64; 2]; 6] {
        let mid = |a: [f64; 2], b: [f64; 2]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        [
            x[0],
            x[1],
            x[2],
            mid(x[0], x[1]),
            mid(x[1], x[2]),
            mid(x[2], x[0]),
        ]
    }

    #[test]
    fn shape_functions_are_a_partition_of_unity_and_reproduce_quadratics() {
        let x = straight([[0.1, 0.0], [1.3, 0.2], [0.4, 0.9]]);
        for (xi, eta, _) in quadrature() {
            let pb = basis_at(&x, xi, eta);
            let s: f64 = pb.n.iter().sum();
            assert!((s - 1.0).abs() < 1e-14);
            // f = x² + 3xy: ∇f = (2x + 3y, 3x) reproduced exactly
            let f = |p: [f64; 2]| p[0] * p[0] + 3.0 * p[0] * p[1];
            let pt = [
                (0..6).map(|a| pb.n[a] * x[a][0]).sum::<f64>(),
                (0..6).map(|a| pb.n[a] * x[a][1]).sum::<f64>(),
            ];
            let gx: f64 = (0..6).map(|a| pb.grad[a][0] * f(x[a])).sum();
            let gy: f64 = (0..6).map(|a| pb.grad[a][1] * f(x[a])).sum();
            assert!((gx - (2.0 * pt[0] + 3.0 * pt[1])).abs() < 1e-12);
            assert!((gy - 3.0 * pt[0]).abs() < 1e-12);
        }
    }

    #[test]
    fn rigid_motions_carry_no_energy_and_stretch_gives_the_exact_energy() {
        let x = straight([[0.0, 0.0], [0.02, 0.001], [0.004, 0.015]]);
        let (mu, kappa) = moduli(50e3, 0.45);
        let ke = stiffness(&x, 0.0, mu, kappa);
        let energy = |u: &[f64]| -> f64 {
            (0..EDOFS)
                .map(|p| {
                    (0..EDOFS)
                        .map(|q| u[p] * ke[p * EDOFS + q] * u[q])
                        .sum::<f64>()
                })
                .sum::<f64>()
                * 0.5
        };
        // translation in x, y and z, and an in-plane rotation
        for mode in 0..4 {
            let u: Vec<f64> = (0..6)
                .flat_map(|a| match mode {
                    0 => [1.0, 0.0, 0.0],
                    1 => [0.0, 1.0, 0.0],
                    2 => [0.0, 0.0, 1.0],
                    _ => [-x[a][1], x[a][0], 0.0],
                })
                .collect();
            assert!(energy(&u) < 1e-9 * mu, "mode {mode}: {}", energy(&u));
        }
        // u_x = ε x (plane strain): W = ½ (λ + 2μ) ε² A
        let eps = 1e-3;
        let u: Vec<f64> = (0..6).flat_map(|a| [eps * x[a][0], 0.0, 0.0]).collect();
        let area = 0.5 * (0.02 * 0.015 - 0.004 * 0.001);
        let lambda = kappa - 2.0 * mu / 3.0;
        let exact = 0.5 * (lambda + 2.0 * mu) * eps * eps * area;
        assert!((energy(&u) / exact - 1.0).abs() < 1e-12);
    }
}
