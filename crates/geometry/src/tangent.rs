//! Tangent lines from an anchor point to an elliptical cross-section, for strap routing.
//!
//! A strap leaves its anchor `A` on a straight line and wraps the limb from the tangent point
//! `T` on. For an ellipse with centre `c` and semi-axes `a, b`, the affine map
//! `S = diag(1/a, 1/b)` takes the ellipse to the unit circle and preserves tangency and
//! orientation, so with `A' = S (A − c)`, `d² = |A'|²`, `s = √(d² − 1)`:
//!
//! ```text
//! T' = (A' + σ s J A') / d²,      T = c + S⁻¹ T',      σ = ±1 picks the side
//! ```
//!
//! (`J` rotates by +90°). The strap direction at the limb is `t = v / |v|` with `v = A − T`.
//! Derivatives with respect to the centre, `∂/∂c = −∂/∂D` with `D = A − c`:
//!
//! ```text
//! ∂T'/∂A' = (I + σ s J + σ J A' A'ᵀ / s) / d² − 2 (A' + σ s J A') A'ᵀ / d⁴
//! ∂v/∂D  = S⁻¹ (I − ∂T'/∂A') S,        ∂t/∂v = (I − t tᵀ) / |v|,     ∂T/∂c = ∂v/∂D
//! ```

use crate::math::{perp, Real, Vec2, REL_EPS};
use nalgebra::Matrix2;

/// Which way the strap goes round the limb after leaving the anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrapSense {
    /// Counter-clockwise about `+z` (increasing polar angle).
    CounterClockwise,
    /// Clockwise about `+z`.
    Clockwise,
}

/// A strap leg from an anchor to its tangent point on the limb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrapLeg {
    /// Tangent point on the limb outline (m).
    pub tangent_point: Vec2,
    /// Unit direction from the tangent point to the anchor: the pull on the limb.
    pub pull_dir: Vec2,
    /// `∂pull_dir/∂c`.
    pub d_pull_d_centre: Matrix2<Real>,
    /// `∂tangent_point/∂c`.
    pub d_point_d_centre: Matrix2<Real>,
}

/// The leg from `anchor` to the ellipse `(centre, a, b)` going round it in `sense`.
/// `None` when the anchor is on or inside the outline (no tangent exists).
pub fn strap_leg(
    anchor: Vec2,
    centre: Vec2,
    a: Real,
    b: Real,
    sense: WrapSense,
) -> Option<StrapLeg> {
    let s_mat = Matrix2::new(1.0 / a, 0.0, 0.0, 1.0 / b);
    let s_inv = Matrix2::new(a, 0.0, 0.0, b);
    let d_vec = anchor - centre;
    let ap = s_mat * d_vec;
    let d2 = ap.norm_squared();
    // on or within round-off of the outline there is no tangent to speak of
    if !(d2 > 1.0 + REL_EPS) {
        return None;
    }
    let s = (d2 - 1.0).sqrt();
    let jap = perp(ap);
    // The leg travels from A to T and then continues round the ellipse in `sense`. Travelling
    // counter-clockwise, the direction at T is J T', so (T' − A') must be parallel to J T'.
    // With T' = (A' + σ s J A')/d², (T' − A')·(J T') = −σ s / d² ... choose σ by the sign test.
    let candidate = |sigma: Real| (ap + sigma * s * jap) / d2;
    let want_ccw = matches!(sense, WrapSense::CounterClockwise);
    let sigma = {
        let tp = candidate(1.0);
        let along = (tp - ap).dot(&perp(tp));
        if (along > 0.0) == want_ccw {
            1.0
        } else {
            -1.0
        }
    };
    let tp = candidate(sigma);
    let tangent_point = centre + s_inv * tp;
    let v = anchor - tangent_point;
    let vn = v.norm();
    if !(vn > 0.0) {
        return None;
    }
    let pull_dir = v / vn;

    let j = Matrix2::new(0.0, -1.0, 1.0, 0.0);
    let outer = ap * ap.transpose();
    let f = ap + sigma * s * jap;
    let d_tp = (Matrix2::identity() + sigma * s * j + sigma * j * outer / s) / d2
        - 2.0 * f * ap.transpose() / (d2 * d2);
    let dv_dd = s_inv * (Matrix2::identity() - d_tp) * s_mat;
    let dt_dv = (Matrix2::identity() - pull_dir * pull_dir.transpose()) / vn;
    Some(StrapLeg {
        tangent_point,
        pull_dir,
        d_pull_d_centre: -(dt_dv * dv_dd),
        d_point_d_centre: dv_dd,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_tangent_is_perpendicular_to_radius() {
        let c = Vec2::new(0.01, -0.02);
        let r = 0.05;
        let a = Vec2::new(0.09, 0.04);
        for sense in [WrapSense::CounterClockwise, WrapSense::Clockwise] {
            let leg = strap_leg(a, c, r, r, sense).expect("outside");
            let radial = leg.tangent_point - c;
            assert!((radial.norm() - r).abs() < 1e-14);
            assert!(radial.dot(&leg.pull_dir).abs() < 1e-12);
            // continuing round in `sense` from T: the travel direction is −pull_dir
            let travel = -leg.pull_dir;
            let ccw = radial.perp(&travel) > 0.0;
            assert_eq!(ccw, sense == WrapSense::CounterClockwise);
        }
        assert!(strap_leg(Vec2::new(0.02, -0.02), c, r, r, WrapSense::Clockwise).is_none());
    }

    #[test]
    fn leg_derivatives_match_finite_differences() {
        let a = Vec2::new(-0.07, 0.05);
        let c = Vec2::new(0.003, -0.001);
        let (sa, sb) = (0.055, 0.045);
        let h = 1e-7;
        for sense in [WrapSense::CounterClockwise, WrapSense::Clockwise] {
            let leg = strap_leg(a, c, sa, sb, sense).expect("outside");
            for k in 0..2 {
                let mut dc = Vec2::zeros();
                dc[k] = h;
                let lp = strap_leg(a, c + dc, sa, sb, sense).expect("outside");
                let lm = strap_leg(a, c - dc, sa, sb, sense).expect("outside");
                let fd_t = (lp.pull_dir - lm.pull_dir) / (2.0 * h);
                let fd_p = (lp.tangent_point - lm.tangent_point) / (2.0 * h);
                for r in 0..2 {
                    assert!(
                        (fd_t[r] - leg.d_pull_d_centre[(r, k)]).abs() < 1e-6,
                        "pull {r}{k}"
                    );
                    assert!(
                        (fd_p[r] - leg.d_point_d_centre[(r, k)]).abs() < 1e-6,
                        "point {r}{k}"
                    );
                }
            }
        }
    }
}
