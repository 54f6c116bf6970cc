//! Where a conforming surface's offset folds: the printable check of a rectified shell
//! ([`crate::rectify`]).
//!
//! The shell is the foam surface offset outward by `T = h_foam .. h_foam + t_shell`; an offset
//! folds where `1 + T κ ≤ 0` for a curvature `κ` of the surface (negative: concave seen from the
//! shell). [`tightest_fold`] samples the signed curvatures of the section curve `θ ↦ R ê` and of
//! the axial curve `z ↦ (R, z)`,
//!
//! ```text
//! κ_θ = (R² + 2 R_θ² − R R_θθ) / (R² + R_θ²)^{3/2},      κ_z = −R_zz / (1 + R_z²)^{3/2}
//! ```
//!
//! (`R_θθ`, `R_zz` central differences of the exact first derivatives), and names the place
//! where a control makes the surface fold: `κ T < −1` there, and `κ` below the unrectified
//! surface's (skin + standoff) own, so a groove of the scan itself is not blamed on a control.
//! The mesh-level check of [`crate::freeform_solid`] (every offset triangle keeps its
//! orientation) guards the STL as before.

use crate::conforming::ConformingSurface;
use crate::limb::PolarRadius;
use crate::math::Real;

/// Step of the central differences behind `R_θθ` (rad).
const FD_THETA_RAD: Real = 1e-4;
/// Step of the central differences behind `R_zz` (m).
const FD_Z_M: Real = 1e-5;
/// Lattice of [`tightest_fold`]: samples round the wrap and along the width.
const FOLD_SAMPLES: (usize, usize) = (241, 25);
/// A curvature below the unrectified surface's by less than this (1/m) is the skin's own.
const CURVATURE_TOL_PER_M: Real = 1e-3;

/// Which curve of the surface folds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoldDirection {
    /// The section curve round the arc.
    Around,
    /// The curve along the axis.
    Along,
}

/// Where a control makes the surface's offset fold (see [`tightest_fold`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldSite {
    /// Angle from the cuff's facing (rad).
    pub arc_rad: Real,
    /// Offset from the mid-plane (m).
    pub axial_m: Real,
    /// Radius of curvature of the concave curve there, `1/|κ|` (m).
    pub radius_m: Real,
    /// Which curve.
    pub direction: FoldDirection,
}

/// The signed curvatures `(κ_θ, κ_z)` (module docs) of the surface `radius` at `(θ, z)`.
fn curvatures(radius: &dyn Fn(Real, Real) -> PolarRadius, theta: Real, z: Real) -> (Real, Real) {
    let p = radius(theta, z);
    let (h, k) = (FD_THETA_RAD, FD_Z_M);
    let r_tt = (radius(theta + h, z).dr_dtheta_m - radius(theta - h, z).dr_dtheta_m) / (2.0 * h);
    let r_zz = (radius(theta, z + k).dr_dz - radius(theta, z - k).dr_dz) / (2.0 * k);
    let (r, rt, rz) = (p.r_m, p.dr_dtheta_m, p.dr_dz);
    let k_theta = (r * r + 2.0 * rt * rt - r * r_tt) / (r * r + rt * rt).powf(1.5);
    let k_z = -r_zz / (1.0 + rz * rz).powf(1.5);
    (k_theta, k_z)
}

/// The place of tightest concave curvature where the rectified `surface` (reliefs and
/// rectification) folds under an offset of `offset_m` while the unrectified one (skin plus
/// standoff) does not fold as tightly (module docs); `None` when nowhere.
pub fn tightest_fold(surface: &ConformingSurface, offset_m: Real) -> Option<FoldSite> {
    let shaped = |t: Real, z: Real| surface.radius_at(t, z);
    let bare = |t: Real, z: Real| {
        let p = surface.limb.radius_at(t, z);
        PolarRadius {
            r_m: p.r_m + surface.standoff_m,
            ..p
        }
    };
    let (na, nz) = FOLD_SAMPLES;
    let (theta0, _) = surface.edge_angles();
    let mut worst: Option<FoldSite> = None;
    for j in 0..nz {
        let axial = surface.width_m * (j as Real / (nz - 1) as Real - 0.5);
        let z = surface.z_centre_m + axial;
        for i in 0..na {
            let theta = theta0 + surface.wrap_rad * i as Real / (na - 1) as Real;
            let (kt, kz) = curvatures(&shaped, theta, z);
            let (bt, bz) = curvatures(&bare, theta, z);
            for (k, b, direction) in [
                (kt, bt, FoldDirection::Around),
                (kz, bz, FoldDirection::Along),
            ] {
                let folds = 1.0 + offset_m * k <= 0.0 && k < b - CURVATURE_TOL_PER_M;
                if folds && worst.is_none_or(|w| 1.0 / -k < w.radius_m) {
                    worst = Some(FoldSite {
                        arc_rad: theta - surface.facing_rad,
                        axial_m: axial,
                        radius_m: 1.0 / -k,
                        direction,
                    });
                }
            }
        }
    }
    worst
}
