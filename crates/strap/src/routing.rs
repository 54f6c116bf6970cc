//! A strap as a frictionless wrap over the limb's open side.
//!
//! The strap is anchored on the outer face of the cuff's shell at both arc edges,
//! `A, B = c + (R_s + t_shell)(cos φ_±, sin φ_±)`, leaves each anchor on a straight line tangent
//! to the limb's cross-section in the cuff's mid-plane and wraps the limb's open side. Without
//! friction the tension `T` is the same everywhere, so the strap's load on the limb is the two
//! end tensions applied at the tangent points (the wrap's distributed capstan load
//! `dN = 2 T sin(dΦ/2)` integrates to exactly this):
//!
//! ```text
//! F_strap = T (t_A + t_B),     t = unit vector from tangent point to anchor
//! M_strap = Σ_legs (x_T × T t)  about the segment origin
//! ```
//!
//! The limb's centre in the cuff plane moves with the pose as `c(q) = (t_x + θ_y z_c, t_y − θ_x z_c)`
//! (the in-plane part of `u = t + θ × z_c ẑ`), which is how the Jacobian enters. Skin pressure
//! under the strap: a band of width `w` wrapped on radius `R` presses `p ≈ T / (w R)` (Laplace's
//! law for a membrane; `R` = radius of curvature of the outline at the open side's middle).

use crate::scene::{CuffSpec, StrapSpec};
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::{Mat6, Vec2, Vec3, Vec6};
use cuff_geometry::pose::{wrench, Pose};
use cuff_geometry::tangent::{strap_leg, WrapSense};
use nalgebra::{Matrix2x6, Matrix3x6};

/// The load of one strap on the limb at a pose.
#[derive(Debug, Clone, PartialEq)]
pub struct StrapLoad {
    /// `[F; M]` on the limb (N, N·m).
    pub wrench: Vec6,
    /// `∂wrench/∂q`.
    pub jacobian: Mat6,
    /// Net force `T (t_A + t_B)` (N).
    pub force_n: Vec3,
    /// Tangent points where the strap meets the limb (m, in the cuff plane).
    pub tangent_points: [Vec2; 2],
}

/// The two anchor points of a cuff's strap: `(A, B)` at the `+W/2` and `−W/2` edges.
pub fn anchors(cuff: &CuffSpec) -> (Vec2, Vec2) {
    let r = cuff.shell_radius_m + cuff.shell_thickness_m;
    let (lo, hi) = cuff.surface.edge_angles();
    let c = cuff.surface.centre_m;
    (
        c + Vec2::new(hi.cos(), hi.sin()) * r,
        c + Vec2::new(lo.cos(), lo.sin()) * r,
    )
}

/// `∂c/∂q` for the limb centre in the plane `z = z_c`.
fn centre_jacobian(z_c: f64) -> Matrix2x6<f64> {
    let mut m = Matrix2x6::zeros();
    m[(0, 0)] = 1.0;
    m[(1, 1)] = 1.0;
    m[(0, 4)] = z_c;
    m[(1, 3)] = -z_c;
    m
}

/// The strap's load for tension `tension_n` at `pose`. `None` when an anchor lies inside the
/// limb outline (the strap cannot be routed).
pub fn strap_load(
    limb: &LimbSurface,
    cuff: &CuffSpec,
    tension_n: f64,
    pose: &Pose,
) -> Option<StrapLoad> {
    let z_c = cuff.surface.z_centre_m;
    let sec = limb.section_at(z_c);
    let centre = {
        let u = pose.displacement_at(&Vec3::new(0.0, 0.0, z_c));
        Vec2::new(u.x, u.y)
    };
    let (a, b) = anchors(cuff);
    let dc_dq = centre_jacobian(z_c);
    let mut w = Vec6::zeros();
    let mut jac = Mat6::zeros();
    let mut force = Vec3::zeros();
    let mut pts = [Vec2::zeros(); 2];
    for (k, (anchor, sense)) in [(a, WrapSense::CounterClockwise), (b, WrapSense::Clockwise)]
        .into_iter()
        .enumerate()
    {
        let leg = strap_leg(anchor, centre, sec.a_m, sec.b_m, sense)?;
        pts[k] = leg.tangent_point;
        let x = Vec3::new(leg.tangent_point.x, leg.tangent_point.y, z_c);
        let f = Vec3::new(leg.pull_dir.x, leg.pull_dir.y, 0.0) * tension_n;
        force += f;
        w += wrench(&x, &f);
        // ∂F/∂q and ∂x/∂q (both in-plane), then ∂(x × F)/∂q = ∂x × F + x × ∂F
        let df: Matrix3x6<f64> = {
            let d2 = leg.d_pull_d_centre * dc_dq * tension_n;
            Matrix3x6::from_rows(&[
                d2.row(0).into_owned(),
                d2.row(1).into_owned(),
                nalgebra::RowVector6::zeros(),
            ])
        };
        let dx: Matrix3x6<f64> = {
            let d2 = leg.d_point_d_centre * dc_dq;
            Matrix3x6::from_rows(&[
                d2.row(0).into_owned(),
                d2.row(1).into_owned(),
                nalgebra::RowVector6::zeros(),
            ])
        };
        for j in 0..6 {
            let dfj = Vec3::new(df[(0, j)], df[(1, j)], df[(2, j)]);
            let dxj = Vec3::new(dx[(0, j)], dx[(1, j)], dx[(2, j)]);
            let dm = dxj.cross(&f) + x.cross(&dfj);
            jac[(0, j)] += dfj.x;
            jac[(1, j)] += dfj.y;
            jac[(2, j)] += dfj.z;
            jac[(3, j)] += dm.x;
            jac[(4, j)] += dm.y;
            jac[(5, j)] += dm.z;
        }
    }
    Some(StrapLoad {
        wrench: w,
        jacobian: jac,
        force_n: force,
        tangent_points: pts,
    })
}

/// Skin pressure under the strap `T / (w R)` (Pa), `R` = outline curvature radius at the middle
/// of the open side.
pub fn skin_pressure_pa(
    limb: &LimbSurface,
    cuff: &CuffSpec,
    strap: &StrapSpec,
    tension_n: f64,
) -> f64 {
    let sec = limb.section_at(cuff.surface.z_centre_m);
    let r = sec.curvature_radius_towards(cuff.surface.facing_rad + std::f64::consts::PI);
    tension_n / (strap.width_m * r)
}
