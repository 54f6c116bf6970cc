//! A floating clamp shell: a second rigid shell on the limb's open side, pressed on by the strap
//! that closes over it and touching the limb through its own foam (the thesis' custom two-shell
//! design, ch. 3).
//!
//! ## Model
//! The clamp is a rigid body with an in-plane offset `d` from its mounted position (its axial
//! position, tilt and roll are held by the strap wrapped round it). The limb is at pose `q`, so
//! relative to the clamp it sits at `q − D d` (`D` embeds `d` as a translation), and the clamp's
//! foam pushes the limb with the Winkler wrench `w(q − D d)`. The strap, anchored on the fixed
//! host shell, runs over the clamp's outer face and pulls the clamp with `S(d)`
//! ([`clamp_strap_load`]); it does not touch the limb. The clamp is in equilibrium when
//!
//! ```text
//! R(d; q) = S(d) − w_xy(q − D d) = 0,        K = ∂R/∂d = ∂S/∂d + J_xy,xy
//! ```
//!
//! (`J = ∂w/∂q`), solved for every limb pose by a damped Newton iteration on `d` (warm-started
//! from the last solve). The limb then feels the condensed load `W(q) = w(q − D d(q))`, whose
//! exact Jacobian follows from the implicit function theorem, `∂d/∂q = K⁻¹ J_xy,:`:
//!
//! ```text
//! ∂W/∂q = J − J_:,xy K⁻¹ J_xy,:
//! ```
//!
//! (the Schur complement: the limb sees the clamp foam and the strap band in series). The
//! limb's own Newton solve therefore keeps its size, and its Jacobian stays exact.
//!
//! When the clamp does not touch the limb and the strap still pulls, it is first moved along the
//! strap's pull to exact first contact (the per-cell quadratic of the limb placement). A slack
//! strap and no contact leave the clamp loose where it is: nothing acts on it.
//!
//! The clamp is solved on the Winkler rung (its own spring law, nonlinear layers included).

pub use crate::error::ClampFailure;
use crate::routing::{clamp_strap_load, ClampStrapLoad, Tensioning, BAND_ROUNDOFF_PER_N};
use crate::scene::Scene;
use cuff_foundation::ladder::winkler::cell_contact::{self, CellLaw, WinklerEval};
use cuff_foundation::stack::Stack;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Mat6, Vec2, Vec6};
use cuff_geometry::pose::Pose;
use nalgebra::{Matrix2x6, Matrix6x2};

/// Relative tolerance of the clamp's force balance (on the strap's tension scale).
pub(crate) const CLAMP_RESIDUAL_REL_TOL: f64 = 1e-12;
/// Newton iterations allowed per clamp solve.
pub const MAX_CLAMP_ITERATIONS: usize = 100;
/// Foundation evaluations allowed per clamp solve (line-search trials included): five times the
/// most a shipped scene's clamp solve uses (10), so only a solve that cannot converge meets it
/// (it then fails with `NotConverged` and its residual).
pub const MAX_CLAMP_EVALUATIONS: usize = 50;
/// Step halvings of the clamp's line search per iteration.
pub(crate) const MAX_CLAMP_LINE_SEARCH_HALVINGS: usize = 30;
/// Sufficient decrease of the squared residual per unit step (Armijo).
const ARMIJO_SLOPE: f64 = 1e-4;
/// A loose clamp pulled onto the limb is moved this share of its foam thickness past first
/// contact, so that it starts in contact.
const FIRST_CONTACT_PUSH_THICKNESSES: f64 = 1e-3;
/// The clamp's Newton step is capped at this share of its foam thickness …
const STEP_CAP_THICKNESSES: f64 = 0.25;
/// … but never below this (m).
const MIN_STEP_CAP_M: f64 = 0.5e-3;

/// The clamp in equilibrium at a limb pose.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ClampEval {
    /// The clamp foam's generalised force on the limb (N, N·m about the segment origin).
    pub wrench: Vec6,
    /// Its condensed Jacobian `∂W/∂q` (zero when not asked for).
    pub jacobian: Mat6,
    /// Largest overlap of the clamp's cells on the limb (m).
    pub max_overlap_m: f64,
    /// The strap's load on the clamp at its equilibrium offset.
    pub strap: ClampStrapLoad,
}

/// What a clamp solve leaves for the next one: the offset, and the pose and `∂d/∂q = K⁻¹ J_d,:`
/// it was found at, so the next solve starts from the linear prediction
/// `d + (∂d/∂q)(q − q_last)` (exact while the contact set holds).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ClampWarm {
    /// The clamp's offset from its mounted position (m).
    pub offset_m: Vec2,
    last: Option<(Vec6, Matrix2x6<f64>)>,
}

/// The limb pose relative to a clamp at offset `d`.
pub(crate) fn relative_pose(pose: &Pose, d: Vec2) -> Pose {
    let mut q = pose.q;
    q[0] -= d.x;
    q[1] -= d.y;
    Pose { q }
}

/// How far a clamp must move along the unit pull `n` (limb at `rel` relative to it) until its
/// first cell touches the limb (the per-cell quadratic of the limb placement); `None` if never.
fn first_contact_along(scene: &Scene, grid: &CellGrid, rel: &Pose, n: Vec2) -> Option<f64> {
    let s = grid
        .cells
        .iter()
        .filter_map(|c| scene.limb.entry_interval(&rel.point_to_limb(&c.centre), -n))
        .filter(|&(s1, _)| s1 >= 0.0)
        .map(|(s1, _)| s1)
        .fold(f64::INFINITY, f64::min);
    s.is_finite().then_some(s)
}

/// The clamp in equilibrium at offset `d`: its wrench on the limb, the condensed Jacobian
/// `J − J_:,xy K⁻¹ J_xy,:` (when asked for), and the warm start of the next solve.
fn condense(
    e: WinklerEval,
    s: ClampStrapLoad,
    d: Vec2,
    pose: &Pose,
    warm: &mut ClampWarm,
    jacobian: bool,
) -> ClampEval {
    let k = s.stiffness_n_per_m + e.jacobian.fixed_view::<2, 2>(0, 0);
    let j_rows: Matrix2x6<f64> = e.jacobian.fixed_view::<2, 6>(0, 0).into_owned();
    let k_inv = k.try_inverse();
    warm.offset_m = d;
    warm.last = k_inv.map(|ki| (pose.q, ki * j_rows));
    let jac = match (jacobian, k_inv) {
        (true, Some(ki)) => {
            let j_cols: Matrix6x2<f64> = e.jacobian.fixed_view::<6, 2>(0, 0).into_owned();
            e.jacobian - j_cols * ki * j_rows
        }
        (true, None) => e.jacobian,
        (false, _) => Mat6::zeros(),
    };
    ClampEval {
        wrench: e.wrench,
        jacobian: jac,
        max_overlap_m: e.max_overlap_m,
        strap: s,
    }
}

/// Solve floating cuff `ci` (its grid, pressure buffer and warm-start offset) at limb `pose`;
/// `work` counts the clamp's foundation evaluations (at most [`MAX_CLAMP_EVALUATIONS`] plus one
/// line search, `MAX_CLAMP_LINE_SEARCH_HALVINGS + 1`).
///
/// The force-balance tolerance is [`CLAMP_RESIDUAL_REL_TOL`] of the strap's tension, but never
/// below the round-off of a fastened band's tension, `16 ε EA` (see
/// [`BAND_ROUNDOFF_PER_N`]): a band of absurd stiffness cannot be balanced
/// more finely than its tension is known.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_clamp(
    scene: &Scene,
    (ci, law): (usize, &dyn CellLaw),
    grid: &CellGrid,
    pressures: &mut [f64],
    warm: &mut ClampWarm,
    pose: &Pose,
    tensioning: Tensioning,
    jacobian: bool,
    work: &mut usize,
) -> Result<ClampEval, ClampFailure> {
    let clamp = &scene.cuffs[ci];
    // the evaluator calls this for floating cuffs only, which validation gives a clamp strap
    let Some(si) = clamp.clamp_strap else {
        return Err(ClampFailure::Unroutable);
    };
    let strap = &scene.straps[si];
    let host = &scene.cuffs[strap.cuff];
    let thickness: f64 = clamp.foam.thickness_m();
    let cap = (STEP_CAP_THICKNESSES * thickness).max(MIN_STEP_CAP_M);
    let tol = match tensioning {
        Tensioning::Tightening { .. } => CLAMP_RESIDUAL_REL_TOL * strap.tension_n.max(1.0),
        Tensioning::Fastened { .. } => (CLAMP_RESIDUAL_REL_TOL * strap.tension_n.max(1.0))
            .max(BAND_ROUNDOFF_PER_N * strap.axial_stiffness_n),
    };

    // foundation evaluations of this solve (added to `work` when it ends)
    let evals = std::cell::Cell::new(0usize);
    let eval =
        |d: Vec2, pressures: &mut [f64]| -> Result<(WinklerEval, ClampStrapLoad), ClampFailure> {
            evals.set(evals.get() + 1);
            let s = clamp_strap_load(host, clamp, strap, tensioning, d)
                .ok_or(ClampFailure::Unroutable)?;
            let e = cell_contact::evaluate_with(
                &scene.limb,
                grid,
                law,
                &relative_pose(pose, d),
                pressures,
                true,
            );
            Ok((e, s))
        };
    let residual =
        |e: &WinklerEval, s: &ClampStrapLoad| s.force_n - Vec2::new(e.wrench[0], e.wrench[1]);

    let mut d = warm.offset_m;
    if let Some((q0, dd_dq)) = &warm.last {
        d += dd_dq * (pose.q - q0);
    }
    let mut current = eval(d, pressures)?;
    if current.0.max_overlap_m <= 0.0 && current.1.force_n.norm() > 0.0 {
        // loose but pulled: move to first contact along the pull, then a hair further
        let n = current.1.force_n.normalize();
        let s = first_contact_along(scene, grid, &relative_pose(pose, d), n)
            .ok_or(ClampFailure::NoContact)?;
        d += n * (s + FIRST_CONTACT_PUSH_THICKNESSES * thickness);
        current = eval(d, pressures)?;
    }

    let mut iterations = 0;
    loop {
        let (e, s) = &current;
        let r = residual(e, s);
        if r.amax() <= tol {
            break;
        }
        if e.max_overlap_m <= 0.0 && s.force_n.norm() <= tol {
            break; // slack strap, no contact: the clamp is loose and nothing acts on it
        }
        if iterations >= MAX_CLAMP_ITERATIONS || evals.get() >= MAX_CLAMP_EVALUATIONS {
            *work += evals.get();
            warm.offset_m = d;
            warm.last = None;
            return Err(ClampFailure::NotConverged {
                residual_n: r.amax(),
                iterations,
            });
        }
        iterations += 1;
        let k = s.stiffness_n_per_m + e.jacobian.fixed_view::<2, 2>(0, 0);
        let mut step = match k.try_inverse() {
            Some(ki) => -(ki * r),
            None => Vec2::zeros(),
        };
        if !(step.iter().all(|v| v.is_finite()) && step.norm() > 0.0) {
            // singular: follow the unbalanced force a little
            step = r.normalize() * cap;
        }
        step *= (cap / step.norm()).min(1.0);
        let m0 = r.norm_squared();
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..MAX_CLAMP_LINE_SEARCH_HALVINGS {
            let trial = d + step * alpha;
            let t = eval(trial, pressures)?;
            if residual(&t.0, &t.1).norm_squared() <= (1.0 - ARMIJO_SLOPE * alpha) * m0 {
                accepted = Some((trial, t));
                break;
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((trial, t)) => {
                d = trial;
                current = t;
            }
            None => {
                d += step * alpha;
                current = eval(d, pressures)?;
            }
        }
    }
    *work += evals.get();
    let (e, s) = current;
    Ok(condense(e, s, d, pose, warm, jacobian))
}
