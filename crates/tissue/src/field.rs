//! What the tissue itself carries under a cuff: the pressure on the bone's surface and the
//! largest compressive strain, with their places, from nodal displacement amplitudes.
//!
//! # Strains and stresses at the cuff's mid-plane
//!
//! A load `∝ cos k(z − z_b)` gives `u_x = a cos φ`, `u_y = b cos φ`, `u_z = c sin φ`,
//! `φ = k(z₀ − z_b)` at the plane `z₀`. So at `z₀` the normal strains and `γ_xy` are those of
//! the amplitudes loaded with the cosine weights `Σ_b F_b cos φ_b`, and `γ_xz`, `γ_yz` those of
//! the amplitudes loaded with the sine weights ([`MidPlaneField`]: `cos_part`, `sin_part`,
//! summed over the wavenumbers). Stress: `σ = 2μ ε_dev + κ θ̄ I` with `θ̄` the element's mean
//! dilatation (its condensed pressure, [`crate::element`]).
//!
//! * Bone pressure: `−σ_nn` on the bone's surface (normal out of the bone), at three Gauss
//!   points of every bone edge: compressive positive (the deep-tissue load near bone, which the
//!   skin's pressure understates).
//! * Compressive strain: the most negative principal value of the 3-D strain tensor at the
//!   elements' quadrature points, reported as a positive number.

use crate::element::{self, moduli, DOFS};
use crate::section::TissueSection;

/// One wavenumber's contribution at the mid-plane: nodal amplitudes of the cosine- and
/// sine-weighted loads \[m\].
#[derive(Debug, Clone)]
pub struct MidPlaneField {
    /// The wavenumber \[1/m\].
    pub wavenumber_per_m: f64,
    /// `[a, b, c]` per node of the cosine-weighted load.
    pub cos_part: Vec<[f64; 3]>,
    /// `[a, b, c]` per node of the sine-weighted load.
    pub sin_part: Vec<[f64; 3]>,
}

/// The deep-tissue answers (module docs), SI, positions in the section's frame \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeepTissue {
    /// Largest compressive normal stress on a bone's surface \[Pa\] (0 when none).
    pub bone_pressure_pa: f64,
    /// Where it is.
    pub bone_pressure_at_m: [f64; 2],
    /// Which bone (index into the section's bones).
    pub bone: usize,
    /// Largest compressive principal strain in the tissue (positive; 0 when none).
    pub max_compressive_strain: f64,
    /// Where it is.
    pub strain_at_m: [f64; 2],
}

/// The six strains `(xx, yy, zz, xy, xz, yz)` (engineering shears) at `(ξ, η)` of element `e`.
fn strains(
    sec: &TissueSection,
    e: usize,
    (xi, eta): (f64, f64),
    modes: &[MidPlaneField],
) -> ([f64; 6], f64) {
    let mesh = sec.mesh();
    let nodes = mesh.elements[e];
    let x = mesh.element_nodes(&nodes);
    let pb = element::basis_at(&x, xi, eta);
    let mut s = [0.0; 6];
    for m in modes {
        let b = element::strain_rows(&pb, m.wavenumber_per_m);
        for (a, &node) in nodes.iter().enumerate() {
            for c in 0..DOFS {
                let d = a * DOFS + c;
                for (r, sr) in s.iter_mut().enumerate().take(4) {
                    *sr += b[r][d] * m.cos_part[node][c];
                }
                for (r, sr) in s.iter_mut().enumerate().skip(4) {
                    *sr += b[r][d] * m.sin_part[node][c];
                }
            }
        }
    }
    (s, pb.det_j)
}

/// The element's mean dilatation `θ̄` of the summed cosine parts.
fn mean_dilatation(sec: &TissueSection, e: usize, modes: &[MidPlaneField]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (xi, eta, w) in element::quadrature() {
        let (s, det) = strains(sec, e, (xi, eta), modes);
        num += w * det * (s[0] + s[1] + s[2]);
        den += w * det;
    }
    num / den
}

/// The eigenvalues of the symmetric 3 × 3 `[[a, d, e], [d, b, f], [e, f, c]]`, smallest first
/// (trigonometric solution of the characteristic cubic).
pub(crate) fn symmetric_eigenvalues(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> [f64; 3] {
    let p1 = d * d + e * e + f * f;
    let q = (a + b + c) / 3.0;
    let p2 = (a - q).powi(2) + (b - q).powi(2) + (c - q).powi(2) + 2.0 * p1;
    if p2 <= 1e-300 {
        return [q; 3];
    }
    let p = (p2 / 6.0).sqrt();
    let (ba, bb, bc) = ((a - q) / p, (b - q) / p, (c - q) / p);
    let (bd, be, bf) = (d / p, e / p, f / p);
    let det = ba * (bb * bc - bf * bf) - bd * (bd * bc - bf * be) + be * (bd * bf - bb * be);
    let phi = (0.5 * det).clamp(-1.0, 1.0).acos() / 3.0;
    let l1 = q + 2.0 * p * phi.cos();
    let l3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    [l3, 3.0 * q - l1 - l3, l1]
}

/// The reference coordinates along side `(i, j)` of an element at parameter `s ∈ [0, 1]` from
/// corner `i` to corner `j`.
fn side_point(i: usize, j: usize, s: f64) -> (f64, f64) {
    let corner = |k: usize| match k {
        0 => (0.0, 0.0),
        1 => (1.0, 0.0),
        _ => (0.0, 1.0),
    };
    let (p, q) = (corner(i), corner(j));
    (p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1))
}

impl TissueSection {
    /// The bone pressure and the largest compressive strain at the mid-plane of `modes`
    /// (module docs).
    pub fn deep_tissue(&self, modes: &[MidPlaneField]) -> DeepTissue {
        let (mu, kappa) = moduli(self.material().youngs_modulus_pa, self.material().poisson);
        let mesh = self.mesh();
        let mut out = DeepTissue {
            bone_pressure_pa: 0.0,
            bone_pressure_at_m: [0.0; 2],
            bone: 0,
            max_compressive_strain: 0.0,
            strain_at_m: [0.0; 2],
        };
        let point = |e: usize, (xi, eta): (f64, f64)| {
            let x = mesh.element_nodes(&mesh.elements[e]);
            let pb = element::basis_at(&x, xi, eta);
            let mut p = [0.0; 2];
            for (a, xa) in x.iter().enumerate() {
                p[0] += pb.n[a] * xa[0];
                p[1] += pb.n[a] * xa[1];
            }
            p
        };
        for e in 0..mesh.elements.len() {
            for (xi, eta, _) in element::quadrature() {
                let (s, _) = strains(self, e, (xi, eta), modes);
                let l = symmetric_eigenvalues(s[0], s[1], s[2], 0.5 * s[3], 0.5 * s[4], 0.5 * s[5]);
                if -l[0] > out.max_compressive_strain {
                    out.max_compressive_strain = -l[0];
                    out.strain_at_m = point(e, (xi, eta));
                }
            }
        }
        for (bi, edges) in mesh.bones.iter().enumerate() {
            for edge in edges {
                let e = edge.element;
                let el = mesh.elements[e];
                let (Some(i), Some(j)) = (
                    el[..3].iter().position(|&n| n == edge.nodes[0]),
                    el[..3].iter().position(|&n| n == edge.nodes[2]),
                ) else {
                    continue;
                };
                let theta = mean_dilatation(self, e, modes);
                for g in [0.112_701_665_379_258_3, 0.5, 0.887_298_334_620_741_7] {
                    let rc = side_point(i, j, g);
                    let (s, _) = strains(self, e, rc, modes);
                    let tr = s[0] + s[1] + s[2];
                    // in-plane stress (xx, yy, xy) from the deviatoric strain and θ̄
                    let sxx = 2.0 * mu * (s[0] - tr / 3.0) + kappa * theta;
                    let syy = 2.0 * mu * (s[1] - tr / 3.0) + kappa * theta;
                    let sxy = mu * s[3];
                    // the bone's outward normal: from the edge's tangent (bone outlines run
                    // counter-clockwise, so the outward normal is (t_y, −t_x))
                    let (a, b) = (mesh.nodes[edge.nodes[0]], mesh.nodes[edge.nodes[2]]);
                    let t = [b[0] - a[0], b[1] - a[1]];
                    let len = (t[0] * t[0] + t[1] * t[1]).sqrt();
                    let n = [t[1] / len, -t[0] / len];
                    let snn = n[0] * n[0] * sxx + 2.0 * n[0] * n[1] * sxy + n[1] * n[1] * syy;
                    if -snn > out.bone_pressure_pa {
                        out.bone_pressure_pa = -snn;
                        out.bone_pressure_at_m = point(e, rc);
                        out.bone = bi;
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_symmetric_matrix() {
        // diag(1, 2, 3) rotated: eigenvalues unchanged
        let l = symmetric_eigenvalues(2.0, 2.0, 2.0, 1.0, 0.0, 0.0);
        assert!(
            (l[0] - 1.0).abs() < 1e-12 && (l[1] - 2.0).abs() < 1e-12 && (l[2] - 3.0).abs() < 1e-12,
            "{l:?}"
        );
        let l = symmetric_eigenvalues(-1.0, 0.5, 0.5, 0.0, 0.0, 0.0);
        assert!((l[0] + 1.0).abs() < 1e-12 && (l[2] - 0.5).abs() < 1e-12);
    }
}
