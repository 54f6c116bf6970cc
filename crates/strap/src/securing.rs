//! Securing-in: place the limb at first contact, ramp the strap tension, and solve the limb pose
//! equilibrium at every step (thesis ch. 8 steps 2–6, with the exact methods of DESIGN §2).
//!
//! ## First contact (exact)
//! The limb is moved rigidly along the straps' pull direction `d` (the unit net strap force at
//! the nominal pose) until it just touches: for every cell point `p` the translations `s` at
//! which `p` lies on the moved limb's surface solve `F(p − s d) = 1`, a quadratic with roots
//! `s₁ ≤ s₂` (see [`LimbSurface::entry_interval`]). If nothing overlaps at `s = 0` the limb is
//! placed at `s* = min{ s₁ ≥ 0 }` (the first cell it reaches); if the nominal limb already
//! overlaps the foam (limb wider than the cavity) it is backed out to `s* = min s₁` over the
//! overlapping cells, or, when the shell wraps round it so that no contact-free position exists,
//! left at `s = 0` with the initial overlap reported.
//!
//! ## Equilibrium
//! For each tension `T_k = T k / n` the free components of the generalised force on the limb
//!
//! ```text
//! r(q) = Σ_cuffs Q_foam(q) + Σ_straps Q_strap(q; T_k) = 0
//! ```
//!
//! are solved by Newton's method with the analytic Jacobian `∂r/∂q` (foam: [`winkler`], strap:
//! [`crate::routing`]), warm-started from the previous step, with a backtracking line search on
//! the scaled merit `½|r|²` (moments divided by a reference length) and a step cap of a fraction
//! of the foam thickness, so cells entering and leaving contact between iterates do not throw the
//! pose away. A free DOF with no stiffness and no load (e.g. twist of a circular limb) is
//! indeterminate and is held at its current value.

use crate::routing::{skin_pressure_pa, strap_load};
use crate::scene::Scene;
use cuff_foundation::pressure_field::{field_metrics, FieldMetrics};
use cuff_foundation::winkler;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Mat6, Vec2, Vec3, Vec6};
use cuff_geometry::pose::Pose;
use nalgebra::{DMatrix, DVector};

/// Reference length that turns moments into forces in the residual norm (m).
pub const MOMENT_ARM_M: f64 = 0.1;
/// Relative equilibrium tolerance on the scaled residual.
pub const RESIDUAL_REL_TOL: f64 = 1e-10;
/// Newton iterations allowed per tension step.
pub const MAX_NEWTON_ITERATIONS: usize = 100;
/// Capillary closing pressure used for the "area above" metric (Pa): 32 mmHg.
pub const CAPILLARY_PA: f64 = 4.3e3;

/// How the solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Every tension step reached equilibrium within tolerance.
    Converged,
    /// Newton stopped before reaching the tolerance (see the residual).
    MaxIterations,
    /// A strap anchor lies inside the limb outline: the strap cannot be routed.
    StrapUnroutable,
    /// The limb never reaches the foam along the pull direction.
    NoContact,
}

/// One tension step of the ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct RampStep {
    pub tension_fraction: f64,
    pub pose: Pose,
    pub residual_n: f64,
    pub iterations: usize,
    /// Per cuff: peak pressure (Pa) and normal-force sum (N).
    pub cuff_peak_pa: Vec<f64>,
    pub cuff_force_n: Vec<f64>,
}

/// One cuff's result.
#[derive(Debug, Clone, PartialEq)]
pub struct CuffResult {
    pub name: String,
    pub grid: CellGrid,
    pub pressures_pa: Vec<f64>,
    pub metrics: FieldMetrics,
    /// Generalised force of this cuff's foam on the limb.
    pub wrench: Vec6,
    /// Winkler modulus used (Pa/m).
    pub k_pa_per_m: f64,
    /// Largest foam compression over the layer stack thickness (dimensionless).
    pub max_strain: f64,
}

/// One strap's result.
#[derive(Debug, Clone, PartialEq)]
pub struct StrapResult {
    pub name: String,
    pub tension_n: f64,
    pub force_n: Vec3,
    pub wrench: Vec6,
    pub skin_pressure_pa: f64,
}

/// The secured state.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub status: SolveStatus,
    /// False when nothing holds the limb (no tension, or no contact force).
    pub held: bool,
    /// Max-norm of the free generalised-force residual, moments over [`MOMENT_ARM_M`] (N).
    pub residual_n: f64,
    /// Newton iterations summed over the ramp.
    pub iterations: usize,
    /// Unit pull direction used for placement (in-plane).
    pub pull_dir: Vec2,
    /// First-contact translation from the nominal pose (m).
    pub placement_m: Vec3,
    /// Overlap already present at placement when the limb could not be backed out (m).
    pub initial_overlap_m: f64,
    /// Final pose.
    pub pose: Pose,
    pub cuffs: Vec<CuffResult>,
    pub straps: Vec<StrapResult>,
    pub history: Vec<RampStep>,
}

impl Solution {
    pub fn converged(&self) -> bool {
        self.status == SolveStatus::Converged
    }
    /// Limb displacement from first contact (m).
    pub fn displacement_m(&self) -> Vec3 {
        self.pose.translation() - self.placement_m
    }
}

struct Workspace {
    grids: Vec<CellGrid>,
    pressures: Vec<Vec<f64>>,
}

/// Generalised force on the limb and its Jacobian at `pose` for strap tensions scaled by `frac`.
fn residual(scene: &Scene, ws: &mut Workspace, pose: &Pose, frac: f64) -> Option<(Vec6, Mat6)> {
    let mut r = Vec6::zeros();
    let mut j = Mat6::zeros();
    for (ci, cuff) in scene.cuffs.iter().enumerate() {
        let e = winkler::evaluate(
            &scene.limb,
            &ws.grids[ci],
            cuff.k_pa_per_m,
            pose,
            &mut ws.pressures[ci],
        );
        r += e.wrench;
        j += e.jacobian;
    }
    for s in &scene.straps {
        let load = strap_load(&scene.limb, &scene.cuffs[s.cuff], s.tension_n * frac, pose)?;
        r += load.wrench;
        j += load.jacobian;
    }
    Some((r, j))
}

fn scale_vec() -> Vec6 {
    Vec6::new(
        1.0,
        1.0,
        1.0,
        1.0 / MOMENT_ARM_M,
        1.0 / MOMENT_ARM_M,
        1.0 / MOMENT_ARM_M,
    )
}

fn scaled_norm(r: &Vec6, free: &[bool; 6]) -> f64 {
    let s = scale_vec();
    (0..6)
        .filter(|&i| free[i])
        .map(|i| (r[i] * s[i]).abs())
        .fold(0.0, f64::max)
}

fn merit(r: &Vec6, free: &[bool; 6]) -> f64 {
    let s = scale_vec();
    0.5 * (0..6)
        .filter(|&i| free[i])
        .map(|i| (r[i] * s[i]).powi(2))
        .sum::<f64>()
}

/// Pull direction: unit net strap force at the nominal pose (unit tensions), else the cuffs'
/// mean facing direction, else the first cuff's.
fn pull_direction(scene: &Scene) -> Vec2 {
    let mut f = Vec2::zeros();
    for s in &scene.straps {
        if let Some(load) = strap_load(&scene.limb, &scene.cuffs[s.cuff], 1.0, &Pose::default()) {
            f += Vec2::new(load.force_n.x, load.force_n.y);
        }
    }
    if f.norm() > 1e-9 {
        return f.normalize();
    }
    let facing: Vec2 = scene.cuffs.iter().map(|c| c.surface.facing_dir()).sum();
    if facing.norm() > 1e-9 {
        facing.normalize()
    } else {
        scene.cuffs[0].surface.facing_dir()
    }
}

/// Exact first-contact translation along `d` (see module docs): `(s*, initial overlap)` or
/// `None` when no cell is ever reached.
fn first_contact(scene: &Scene, grids: &[CellGrid], d: Vec2) -> Option<(f64, f64)> {
    let mut s_ahead = f64::INFINITY; // min s₁ over cells entered at s ≥ 0
    let mut s_back = f64::INFINITY; // min s₁ over cells overlapping at s = 0
    let mut overlapping = false;
    let mut intervals = Vec::new();
    for g in grids {
        for c in &g.cells {
            if let Some((s1, s2)) = scene.limb.entry_interval(&c.centre, d) {
                intervals.push((s1, s2));
                if s1 >= 0.0 {
                    s_ahead = s_ahead.min(s1);
                } else if s2 > 0.0 {
                    overlapping = true;
                    s_back = s_back.min(s1);
                }
            }
        }
    }
    if !overlapping {
        return s_ahead.is_finite().then_some((s_ahead, 0.0));
    }
    // Backed out to s_back: is that position contact-free for every cell?
    let eps = 1e-12;
    let free = intervals
        .iter()
        .all(|&(s1, s2)| !(s1 < s_back - eps && s_back + eps < s2));
    if free {
        Some((s_back, 0.0))
    } else {
        // Wrapped in: stay at the nominal pose with the overlap that is already there.
        let pose = Pose::default();
        let mut max_overlap: f64 = 0.0;
        for g in grids {
            for c in &g.cells {
                if let Some(gap) = scene
                    .limb
                    .ray_gap(&pose.point_to_limb(&c.centre), &c.normal)
                {
                    max_overlap = max_overlap.max(-gap.gap_m);
                }
            }
        }
        Some((0.0, max_overlap))
    }
}

/// Solve the free DOFs of `j Δq = −r`, dropping DOFs with no stiffness and no load.
fn newton_step(r: &Vec6, j: &Mat6, free: &[bool; 6], tol: f64) -> Option<Vec6> {
    let jmax = j.amax().max(1e-300);
    let s = scale_vec();
    let idx: Vec<usize> = (0..6)
        .filter(|&i| free[i])
        .filter(|&i| {
            let stiff = j.row(i).amax().max(j.column(i).amax());
            stiff > 1e-12 * jmax || (r[i] * s[i]).abs() > tol
        })
        .collect();
    let n = idx.len();
    if n == 0 {
        return Some(Vec6::zeros());
    }
    let a = DMatrix::from_fn(n, n, |p, q| j[(idx[p], idx[q])]);
    let b = DVector::from_fn(n, |p, _| -r[idx[p]]);
    let x = a
        .clone()
        .lu()
        .solve(&b)
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .or_else(|| {
            // singular: least-squares via SVD
            a.svd(true, true).solve(&b, 1e-14).ok()
        })?;
    let mut dq = Vec6::zeros();
    for (p, &i) in idx.iter().enumerate() {
        dq[i] = x[p];
    }
    Some(dq)
}

/// Secure the limb into the scene's cuffs.
pub fn secure(scene: &Scene) -> Solution {
    let grids: Vec<CellGrid> = scene
        .cuffs
        .iter()
        .map(|c| {
            c.surface
                .grid(c.n_arc, c.n_axial)
                .expect("validated scene has a non-empty grid with positive sizes")
        })
        .collect();
    let pressures = grids.iter().map(|g| vec![0.0; g.cells.len()]).collect();
    let mut ws = Workspace { grids, pressures };

    let pull_dir = pull_direction(scene);
    let total_tension: f64 = scene.straps.iter().map(|s| s.tension_n).sum();
    let force_scale = (2.0 * total_tension).max(1e-6);
    let tol = RESIDUAL_REL_TOL * force_scale;
    let min_foam = scene
        .cuffs
        .iter()
        .map(|c| c.foam.iter().map(|l| l.thickness_m).sum::<f64>())
        .fold(f64::INFINITY, f64::min);
    let max_step_m = 0.25 * min_foam;
    let max_step_rad = max_step_m / MOMENT_ARM_M;

    let (placement, initial_overlap, mut status) = match first_contact(scene, &ws.grids, pull_dir) {
        Some((s, ov)) => (
            Vec3::new(pull_dir.x * s, pull_dir.y * s, 0.0),
            ov,
            SolveStatus::Converged,
        ),
        None => (Vec3::zeros(), 0.0, SolveStatus::NoContact),
    };
    let mut pose = Pose::from_translation(placement);
    let mut history = Vec::with_capacity(scene.ramp_steps);
    let mut total_iters = 0;

    if status == SolveStatus::Converged {
        'ramp: for k in 1..=scene.ramp_steps {
            let frac = k as f64 / scene.ramp_steps as f64;
            let mut iters = 0;
            let mut last_residual;
            loop {
                let Some((r, j)) = residual(scene, &mut ws, &pose, frac) else {
                    status = SolveStatus::StrapUnroutable;
                    break 'ramp;
                };
                last_residual = scaled_norm(&r, &scene.free);
                if last_residual <= tol {
                    break;
                }
                if iters >= MAX_NEWTON_ITERATIONS {
                    status = SolveStatus::MaxIterations;
                    break 'ramp;
                }
                iters += 1;
                let Some(mut dq) = newton_step(&r, &j, &scene.free, tol) else {
                    status = SolveStatus::MaxIterations;
                    break 'ramp;
                };
                // cap the step
                let t_norm = (dq[0].powi(2) + dq[1].powi(2) + dq[2].powi(2)).sqrt();
                let r_norm = (dq[3].powi(2) + dq[4].powi(2) + dq[5].powi(2)).sqrt();
                let cap = (max_step_m / t_norm.max(1e-300))
                    .min(max_step_rad / r_norm.max(1e-300))
                    .min(1.0);
                dq *= cap;
                // backtracking line search on the merit
                let m0 = merit(&r, &scene.free);
                let mut alpha = 1.0;
                let mut accepted = false;
                for _ in 0..30 {
                    let trial = Pose {
                        q: pose.q + dq * alpha,
                    };
                    if let Some((rt, _)) = residual(scene, &mut ws, &trial, frac) {
                        if merit(&rt, &scene.free) <= (1.0 - 1e-4 * alpha) * m0 {
                            pose = trial;
                            accepted = true;
                            break;
                        }
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    // take a small step anyway so a kink in the merit cannot stall the iteration
                    pose = Pose {
                        q: pose.q + dq * alpha,
                    };
                }
            }
            total_iters += iters;
            let mut peaks = Vec::with_capacity(scene.cuffs.len());
            let mut forces = Vec::with_capacity(scene.cuffs.len());
            for (ci, g) in ws.grids.iter().enumerate() {
                let p = &ws.pressures[ci];
                peaks.push(p.iter().copied().fold(0.0, f64::max));
                forces.push(g.cells.iter().zip(p).map(|(c, p)| c.area_m2 * p).sum());
            }
            history.push(RampStep {
                tension_fraction: frac,
                pose,
                residual_n: last_residual,
                iterations: iters,
                cuff_peak_pa: peaks,
                cuff_force_n: forces,
            });
        }
    }

    // Final evaluation at the final pose (full tension, or where the ramp stopped).
    let frac = history.last().map(|h| h.tension_fraction).unwrap_or(0.0);
    let mut cuffs = Vec::with_capacity(scene.cuffs.len());
    for (ci, cuff) in scene.cuffs.iter().enumerate() {
        let e = winkler::evaluate(
            &scene.limb,
            &ws.grids[ci],
            cuff.k_pa_per_m,
            &pose,
            &mut ws.pressures[ci],
        );
        let metrics = field_metrics(&ws.grids[ci], &ws.pressures[ci], CAPILLARY_PA);
        let thickness: f64 = cuff
            .foam
            .iter()
            .chain(scene.tissue.iter())
            .map(|l| l.thickness_m)
            .sum();
        let max_strain = (e.max_overlap_m.max(0.0)) / thickness;
        cuffs.push(CuffResult {
            name: cuff.name.clone(),
            grid: ws.grids[ci].clone(),
            pressures_pa: ws.pressures[ci].clone(),
            metrics,
            wrench: e.wrench,
            k_pa_per_m: cuff.k_pa_per_m,
            max_strain,
        });
    }
    let mut straps = Vec::with_capacity(scene.straps.len());
    let mut r_total: Vec6 = cuffs.iter().map(|c| c.wrench).sum();
    for s in &scene.straps {
        let t = s.tension_n * frac;
        let cuff = &scene.cuffs[s.cuff];
        let (force, w) = match strap_load(&scene.limb, cuff, t, &pose) {
            Some(l) => (l.force_n, l.wrench),
            None => (Vec3::zeros(), Vec6::zeros()),
        };
        r_total += w;
        straps.push(StrapResult {
            name: s.name.clone(),
            tension_n: t,
            force_n: force,
            wrench: w,
            skin_pressure_pa: skin_pressure_pa(&scene.limb, cuff, s, t),
        });
    }
    let residual_n = scaled_norm(&r_total, &scene.free);
    let contact: f64 = cuffs.iter().map(|c| c.metrics.normal_force_sum_n).sum();
    let held = status == SolveStatus::Converged && total_tension > 0.0 && contact > 0.0;
    Solution {
        status,
        held,
        residual_n,
        iterations: total_iters,
        pull_dir,
        placement_m: placement,
        initial_overlap_m: initial_overlap,
        pose,
        cuffs,
        straps,
        history,
    }
}
