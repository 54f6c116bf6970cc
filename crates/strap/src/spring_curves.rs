//! Depth-variable spring curves of the secured interface.
//!
//! From the secured pose `q_s`, with the straps fastened as elastic bands, the limb is displaced
//! along one free motion `b_k` at a time (`q = q_s + ξ b_k`, the other coordinates held: a
//! kinematic sweep that gives the interface's direct stiffness along that axis), carried past
//! separation on both sides. At each point:
//!
//! ```text
//! force      F(ξ) = b_kᵀ r(q)          restoring generalised force on the limb (N, or N·m)
//! stiffness  K(ξ) = −b_kᵀ J(q) b_k     tangent stiffness (N/m, or N·m/rad), analytic
//! ```
//!
//! so `F(0) = 0` at the secured state. Around zero both sides push (the foam and the preloaded
//! band: the thesis' two-sided precompression phase, ch. 7); past the foam's preload depth the
//! cuff separates, past the band's slack travel the strap goes slack, and one side acts alone.

use crate::equilibrium::{free_basis, Evaluation, Evaluator, MOMENT_ARM_M};
use crate::scene::{Dof, Scene, SpringCurveSpec};
use crate::solution::{dof_is_rotation, CurvePoint, Solution, SpringCurve, DOFS};
use cuff_geometry::math::{Mat6, Vec6};
use cuff_geometry::pose::Pose;

/// The default sweep runs this many times past the later phase change (separation or slack).
const SWEEP_PAST_PHASE_CHANGE: f64 = 1.5;
/// … but never compresses the thinnest foam past this share of its thickness.
const MAX_SWEEP_COMPRESSION: f64 = 0.9;
/// Smallest default sweep range (m).
const MIN_SWEEP_RANGE_M: f64 = 1e-6;
/// A rotation sweep's lever (cuff distance from the pivot) is at least this share of
/// [`MOMENT_ARM_M`].
const MIN_LEVER_SHARE: f64 = 0.1;

/// Sweep every free coordinate.
pub(crate) fn sweep_all(
    scene: &Scene,
    ev: &mut Evaluator,
    sol: &Solution,
    spec: &SpringCurveSpec,
) -> Vec<SpringCurve> {
    let (basis, _, _) = free_basis(&scene.free, &scene.pivot_m);
    let bands = sol.bands();
    let zero = Vec6::zeros();
    let depth = sol
        .cuffs
        .iter()
        .map(|c| c.max_overlap_m)
        .fold(0.0, f64::max);
    let slack = scene
        .straps
        .iter()
        .zip(&sol.straps)
        .map(|(s, r)| {
            r.end_tensions_n[0].min(r.end_tensions_n[1]) * r.length_m / s.axial_stiffness_n
        })
        .fold(0.0, f64::max);
    // default: 1.5× past the later of the two phase changes, but never compressing the foam
    // beyond 90 % of its thickness (a linear foundation means nothing past bottoming out)
    let travel = scene
        .cuffs
        .iter()
        .map(|c| c.foam.iter().map(|l| l.thickness_m).sum::<f64>())
        .fold(f64::INFINITY, f64::min)
        - depth;
    let range_m = spec.range_m.unwrap_or(
        (SWEEP_PAST_PHASE_CHANGE * depth.max(slack))
            .min(MAX_SWEEP_COMPRESSION * travel)
            .max(MIN_SWEEP_RANGE_M),
    );
    let lever = scene
        .cuffs
        .iter()
        .map(|c| (c.surface.z_centre_m - scene.pivot_m.z).abs())
        .fold(0.0, f64::max)
        .max(MOMENT_ARM_M * MIN_LEVER_SHARE);
    let axes: Vec<Dof> = DOFS.into_iter().filter(|d| scene.free[d.index()]).collect();
    let mut curves = Vec::with_capacity(axes.len());
    // one evaluation buffer for the whole sweep
    let mut e = Evaluation::with_capacity(scene.cuffs.len(), scene.straps.len());
    for (k, &axis) in axes.iter().enumerate() {
        let b: Vec6 = basis.column(k).into_owned();
        let range = if dof_is_rotation(axis) {
            spec.range_rad.unwrap_or(range_m / lever)
        } else {
            range_m
        };
        // validation (`spring_curves.points` in 5..=10001) makes `n − 1 ≥ 4`
        let n = spec.points;
        let mut points = Vec::with_capacity(n);
        for p in 0..n {
            let xi = -range + 2.0 * range * p as f64 / (n - 1) as f64;
            let pose = Pose {
                q: sol.pose.q + b * xi,
            };
            if !ev.evaluate_into(&pose, &bands, &zero, true, &mut e) {
                continue;
            }
            let j: Mat6 = e.jacobian;
            points.push(CurvePoint {
                displacement: xi,
                force: b.dot(&e.residual),
                stiffness: -(b.transpose() * j * b)[(0, 0)],
                cuff_force_n: (0..ev.grids.len())
                    .map(|ci| {
                        ev.pressures[ci]
                            .iter()
                            .zip(&ev.grids[ci].cells)
                            .map(|(p, c)| p * c.area_m2)
                            .sum()
                    })
                    .collect(),
                strap_tension_n: e
                    .straps
                    .iter()
                    .map(|s| s.end_tensions_n[0].max(s.end_tensions_n[1]))
                    .collect(),
            });
        }
        let first = |pred: &dyn Fn(&CurvePoint) -> bool, positive: bool| -> Option<f64> {
            let mut it: Vec<&CurvePoint> = points
                .iter()
                .filter(|p| {
                    if positive {
                        p.displacement > 0.0
                    } else {
                        p.displacement < 0.0
                    }
                })
                .collect();
            if !positive {
                it.reverse();
            }
            it.into_iter().find(|p| pred(p)).map(|p| p.displacement)
        };
        let sep = |p: &CurvePoint| p.cuff_force_n.iter().any(|f| *f <= 0.0);
        let slk = |p: &CurvePoint| p.strap_tension_n.iter().any(|t| *t <= 0.0);
        curves.push(SpringCurve {
            axis,
            cuff_separation: [first(&sep, true), first(&sep, false)],
            strap_slack: [first(&slk, true), first(&slk, false)],
            points,
        });
    }
    curves
}

/// The baseline models of [`cuff_fit`] fitted to a translational curve (SI).
pub fn fit_models(curve: &SpringCurve) -> Result<cuff_fit::SpringModels, cuff_fit::FitError> {
    cuff_fit::fit_all(&to_points(curve))
}

/// The curve as the fitters' points.
pub(crate) fn to_points(curve: &SpringCurve) -> Vec<cuff_fit::SpringPoint> {
    curve
        .points
        .iter()
        .map(|p| cuff_fit::SpringPoint {
            displacement_m: p.displacement,
            force_n: p.force,
            stiffness_n_per_m: p.stiffness,
        })
        .collect()
}
