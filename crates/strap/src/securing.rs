//! Securing-in: place the limb at first contact, ramp the strap tension, and solve the limb pose
//! equilibrium at every step (thesis ch. 8 steps 2–6, with the exact methods of DESIGN §2); then
//! climb the foundation ladder where the scene asks for it and read the secured state off. The
//! load cases and spring curves that start from it are [`crate::solve`](mod@crate::solve)'s next stages.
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
//! ## Ramp
//! For `T_k = T k / n`, `k = 1..n`, the pose equilibrium is solved by `Evaluator::equilibrate`,
//! warm-started from step `k − 1`. The secured state's end tensions and strap path lengths
//! become the fastened bands' preload (`T⁰`, `L₀`). The ramp has `ramp_steps` steps (bounded
//! by validation), each an equilibrium solve with its own budget; it stops at the first step
//! that does not converge and reports that step's status.
//!
//! [`LimbSurface::entry_interval`]: cuff_geometry::limb::LimbSurface::entry_interval

use crate::equilibrium::{ladder_layers, Evaluator, StrapMode};
use crate::readout::cuff_results;
use crate::routing::{
    anchors, clamp_strap_load, leg_enters_limb, skin_pressure_pa, strap_load, StrapLoad, Tensioning,
};
use crate::scene::{Scene, StrapSpec};
use crate::solution::{CuffResult, RampStep, Solution, StrapResult};
use cuff_foundation::ladder::auto::{
    choose_for_patch, choose_over_tissue, ContactPatch, ModelChoice,
};
use cuff_foundation::stack::Stack;
use cuff_foundation::Model;
use cuff_foundation::SolveStatus;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Vec2, Vec3, Vec6, TOUCH_M};
use cuff_geometry::pose::Pose;

pub use crate::readout::CAPILLARY_PA;

/// Slack in the test that a backed-out placement is free of every cell's overlap interval (m).
const PLACEMENT_SLACK_M: f64 = 1e-12;

/// A net strap pull (N) or summed facing direction below this has no direction.
const NO_DIRECTION: f64 = 1e-9;

/// An initial overlap above this share of the thinnest fixed foam means the limb does not fit.
const DOES_NOT_FIT_THICKNESSES: f64 = 0.5;

/// Where the limb starts: first contact along the pull.
struct Placement {
    pull_dir: Vec2,
    placement_m: Vec3,
    initial_overlap_m: f64,
    status: SolveStatus,
}

/// Where the ramp (and the ladder) left the limb.
struct Secured {
    pose: Pose,
    history: Vec<RampStep>,
    iterations: usize,
    status: SolveStatus,
}

/// Pull direction: unit net strap force at the nominal pose (unit tensions), else the cuffs'
/// mean facing direction, else the first cuff's.
fn pull_direction(scene: &Scene) -> Vec2 {
    let mut f = Vec2::zeros();
    // `s.cuff` and `s.clamp` are indices into `scene.cuffs` resolved by validation
    for s in &scene.straps {
        if let Some(ci) = s.clamp {
            // over a clamp: the clamp pushes the limb the way the strap pulls the clamp
            let host = &scene.cuffs[s.cuff];
            let unit = Tensioning::Tightening { pulled_n: 1.0 };
            if let Some(load) = clamp_strap_load(host, &scene.cuffs[ci], s, unit, Vec2::zeros()) {
                f += load.force_n;
            }
            continue;
        }
        if let Some(load) = strap_load(
            &scene.limb,
            &scene.cuffs[s.cuff],
            s,
            Tensioning::Tightening { pulled_n: 1.0 },
            &Pose::default(),
        ) {
            f += Vec2::new(load.force_n.x, load.force_n.y);
        }
    }
    if f.norm() > NO_DIRECTION {
        return f.normalize();
    }
    let facing: Vec2 = scene.cuffs.iter().map(|c| c.surface.facing_dir()).sum();
    if facing.norm() > NO_DIRECTION {
        facing.normalize()
    } else {
        // validation rejects a scene without cuffs, so `cuffs[0]` exists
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
    // floating clamps are placed on the limb by their own solve
    let fixed = || {
        grids
            .iter()
            .zip(&scene.cuffs)
            .filter(|(_, c)| !c.is_floating())
            .map(|(g, _)| g)
    };
    for g in fixed() {
        for c in &g.cells {
            if let Some((s1, s2)) = scene.limb.entry_interval(&c.centre, d) {
                intervals.push((s1, s2));
                // a cell on the limb surface (a conforming shell) has a root at s = 0 that
                // round-off may put either side: within TOUCH_M (geometry::math, 1 nm) it touches,
                // it does not overlap
                if s2 <= TOUCH_M {
                    continue; // the limb moves away from it
                }
                if s1 >= -TOUCH_M {
                    s_ahead = s_ahead.min(s1.max(0.0));
                } else {
                    overlapping = true;
                    s_back = s_back.min(s1);
                }
            }
        }
    }
    if !overlapping {
        return s_ahead.is_finite().then_some((s_ahead, 0.0));
    }
    let free = intervals
        .iter()
        .all(|&(s1, s2)| !(s1 < s_back - PLACEMENT_SLACK_M && s_back + PLACEMENT_SLACK_M < s2));
    if free {
        Some((s_back, 0.0))
    } else {
        // Wrapped in: stay at the nominal pose with the overlap that is already there.
        let pose = Pose::default();
        let mut max_overlap: f64 = 0.0;
        for g in fixed() {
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

/// A ramp step's record of one cuff: peak pressure (Pa), `Σ p A` (N) and active area fraction,
/// as [`field_metrics`] defines them, without the percentile's sort.
fn step_summary(grid: &CellGrid, pressures_pa: &[f64]) -> (f64, f64, f64) {
    let (mut peak, mut force, mut active, mut total) = (0.0f64, 0.0, 0.0, 0.0);
    for (c, &p) in grid.cells.iter().zip(pressures_pa) {
        total += c.area_m2;
        if p > 0.0 {
            peak = peak.max(p);
            force += p * c.area_m2;
            active += c.area_m2;
        }
    }
    let fraction = if total > 0.0 { active / total } else { 0.0 };
    (peak, force, fraction)
}

/// The rung for cuff `ci`: the scene's explicit choice, or for `Auto` the rule of
/// [`cuff_foundation::ladder::auto`] for what the Winkler ramp found: the tissue under the cuff
/// on a limb with soft tissue over bone ([`choose_over_tissue`]), else the contact patch's
/// narrower dimension and its margin to the foam's free edge ([`choose_for_patch`]).
fn choose_model(scene: &Scene, ev: &Evaluator, ci: usize, pose: &Pose) -> ModelChoice {
    if scene.cuffs[ci].is_floating() {
        return ModelChoice::floating_clamp();
    }
    let foam = scene.cuffs[ci].foam.thickness_m();
    match scene.cuffs[ci].model {
        Model::Auto if scene.soft_tissue.is_some() => {
            let thinnest =
                crate::tissue::tissue_under_grid(scene, &ev.grids[ci], pose, Vec3::zeros())
                    .map(|t| t.iter().flatten().fold(f64::INFINITY, |m, &x| m.min(x)))
                    .unwrap_or(f64::INFINITY);
            let nonlinear = scene.soft_tissue.as_ref().is_some_and(|t| t.law.is_some());
            choose_over_tissue(thinnest, foam, nonlinear)
        }
        Model::Auto => choose_for_patch(
            &ladder_layers(scene, ci),
            foam,
            contact_patch(&ev.grids[ci], &ev.pressures[ci]),
            scene.fidelity,
        ),
        m => ModelChoice::asked(m),
    }
}

/// The Winkler contact patch of a cuff's pressures on its grid: its narrower dimension and its
/// margin to the foam's free edge; `None` when nothing touches.
fn contact_patch(g: &CellGrid, pressures_pa: &[f64]) -> Option<ContactPatch> {
    let (mut s0, mut s1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (c, &p) in g.cells.iter().zip(pressures_pa) {
        if p > 0.0 {
            s0 = s0.min(c.arc_m);
            s1 = s1.max(c.arc_m);
            z0 = z0.min(c.axial_m);
            z1 = z1.max(c.axial_m);
        }
    }
    if !s0.is_finite() {
        return None;
    }
    let half_arc = 0.5 * g.d_arc_m * g.n_arc as f64;
    let half_ax = 0.5 * g.d_axial_m * g.n_axial as f64;
    Some(ContactPatch {
        width_m: (s1 - s0 + g.d_arc_m).min(z1 - z0 + g.d_axial_m),
        edge_margin_m: (half_arc - s1.max(-s0) - 0.5 * g.d_arc_m)
            .min(half_ax - z1.max(-z0) - 0.5 * g.d_axial_m),
    })
}

/// First contact along the pull direction, and whether the limb fits at all.
fn place(scene: &Scene, ev: &Evaluator) -> Placement {
    let pull_dir = pull_direction(scene);
    let (placement_m, initial_overlap_m, mut status) =
        match first_contact(scene, &ev.grids, pull_dir) {
            Some((s, ov)) => (
                Vec3::new(pull_dir.x * s, pull_dir.y * s, 0.0),
                ov,
                SolveStatus::Converged,
            ),
            None => (Vec3::zeros(), 0.0, SolveStatus::NoContact),
        };
    let thinnest = scene
        .cuffs
        .iter()
        .filter(|c| !c.is_floating())
        .map(|c| c.foam.thickness_m())
        .fold(f64::INFINITY, f64::min);
    if initial_overlap_m > DOES_NOT_FIT_THICKNESSES * thinnest {
        status = SolveStatus::DoesNotFit;
    }
    Placement {
        pull_dir,
        placement_m,
        initial_overlap_m,
        status,
    }
}

/// The tension ramp from the placement: one equilibrium per step, warm-started by a secant
/// predictor; stops at the first step that does not converge.
fn ramp(scene: &Scene, ev: &mut Evaluator, start: &Placement, force_scale: f64) -> Secured {
    let mut pose = Pose::from_translation(start.placement_m);
    let mut history: Vec<RampStep> = Vec::with_capacity(scene.ramp_steps);
    let mut iterations = 0;
    let mut status = start.status;
    let no_load = Vec6::zeros();
    if status != SolveStatus::Converged {
        return Secured {
            pose,
            history,
            iterations,
            status,
        };
    }
    for k in 1..=scene.ramp_steps {
        let frac = k as f64 / scene.ramp_steps as f64;
        let mode = StrapMode::Ramp(frac);
        // Secant predictor: q_k⁰ = q_{k−1} + (q_{k−1} − q_{k−2}) once two steps are known
        // (the first step starts from contact and is not on the smooth branch).
        let predicted = match history.len() {
            n if n >= 2 => Pose {
                q: pose.q * 2.0 - history[n - 2].pose.q,
            },
            _ => pose,
        };
        let eq = ev.equilibrate(predicted, &mode, &no_load, force_scale);
        iterations += eq.iterations;
        pose = eq.pose;
        status = eq.status;
        // the step's record needs forces and pressures, not the Jacobian
        if let Some(e) = ev.evaluate_opts(&pose, &mode, &no_load, false) {
            let mut step = RampStep {
                tension_fraction: frac,
                pose,
                residual_n: eq.residual_n,
                iterations: eq.iterations,
                strap_tensions_n: e.straps.iter().map(|s| s.end_tensions_n).collect(),
                cuff_peak_pa: Vec::with_capacity(scene.cuffs.len()),
                cuff_force_n: Vec::with_capacity(scene.cuffs.len()),
                cuff_active_fraction: Vec::with_capacity(scene.cuffs.len()),
            };
            for (grid, pressures) in ev.grids.iter().zip(&ev.pressures) {
                let (peak, force, fraction) = step_summary(grid, pressures);
                step.cuff_peak_pa.push(peak);
                step.cuff_force_n.push(force);
                step.cuff_active_fraction.push(fraction);
            }
            history.push(step);
        }
        if status != SolveStatus::Converged {
            break;
        }
    }
    Secured {
        pose,
        history,
        iterations,
        status,
    }
}

/// The ladder: per cuff, the rung asked for, or for `Auto` the lowest rung valid for the contact
/// the Winkler ramp found; rungs above Winkler re-solve the secured state from the Winkler pose
/// (frictionless normal contact is path-independent, so the ramp need not be repeated).
fn climb_ladder(scene: &Scene, ev: &mut Evaluator, secured: &mut Secured, force_scale: f64) {
    if secured.status != SolveStatus::Converged {
        return;
    }
    let frac = secured.history.last().map_or(0.0, |h| h.tension_fraction);
    let mut upgraded = false;
    for ci in 0..scene.cuffs.len() {
        let choice = choose_model(scene, ev, ci, &secured.pose);
        if choice.model != Model::Winkler {
            if let Err(e) = ev.set_model(ci, choice, &secured.pose) {
                ev.contact_failure = Some(e.into());
                secured.status = SolveStatus::ContactFailed;
                return;
            }
            upgraded = true;
        } else {
            ev.models[ci] = choice;
        }
    }
    if upgraded {
        let mode = StrapMode::Ramp(frac);
        let eq = ev.equilibrate(secured.pose, &mode, &Vec6::zeros(), force_scale);
        secured.iterations += eq.iterations;
        secured.pose = eq.pose;
        secured.status = eq.status;
        reaim_tissue(scene, ev, secured, force_scale);
    }
}

/// Re-aim passes of the soft-tissue rung: rebuilds at the pose found. One suffices: on
/// h3-shank-tissue the first moves the secured limb 1.2 mm (of 11.5), a second 0.06 mm more,
/// a third 0.01 mm.
const REAIM_PASSES: usize = 1;
/// A pass has settled when the limb moved less than this \[m\].
const REAIM_SETTLED_M: f64 = 0.05e-3;

/// The soft-tissue rung places each cell on the skin (which skin point it faces, along which
/// normal) at the pose it is built; the tissue lets the limb sink millimetres further, so the
/// rung is rebuilt at the pose found and the secured state re-solved, until the limb moves
/// less than [`REAIM_SETTLED_M`] (at most [`REAIM_PASSES`] passes).
fn reaim_tissue(scene: &Scene, ev: &mut Evaluator, secured: &mut Secured, force_scale: f64) {
    let tissue: Vec<usize> = (0..scene.cuffs.len())
        .filter(|&ci| ev.models[ci].model == Model::SoftTissue)
        .collect();
    let frac = secured.history.last().map_or(0.0, |h| h.tension_fraction);
    for _ in 0..REAIM_PASSES {
        if tissue.is_empty() || secured.status != SolveStatus::Converged {
            return;
        }
        let before = secured.pose;
        for &ci in &tissue {
            let choice = ev.models[ci].clone();
            if let Err(e) = ev.set_model(ci, choice, &secured.pose) {
                ev.contact_failure = Some(e.into());
                secured.status = SolveStatus::ContactFailed;
                return;
            }
        }
        let eq = ev.equilibrate(
            secured.pose,
            &StrapMode::Ramp(frac),
            &Vec6::zeros(),
            force_scale,
        );
        secured.iterations += eq.iterations;
        secured.pose = eq.pose;
        secured.status = eq.status;
        if (secured.pose.translation() - before.translation()).norm() < REAIM_SETTLED_M {
            return;
        }
    }
}

/// One strap's result from its load at the secured pose.
fn strap_result(
    scene: &Scene,
    s: &StrapSpec,
    l: &StrapLoad,
    pose: &Pose,
    frac: f64,
) -> StrapResult {
    StrapResult {
        name: s.name.clone(),
        tension_n: s.tension_n * frac,
        end_tensions_n: l.end_tensions_n,
        force_n: l.force_n,
        wrench: l.wrench,
        wrap_angle_rad: l.wrap_angle_rad,
        length_m: l.length_m,
        // over a clamp the strap does not touch the skin
        skin_pressure_pa: match s.clamp {
            Some(_) => 0.0,
            None => skin_pressure_pa(
                &scene.limb,
                &scene.cuffs[s.cuff],
                s,
                l.end_tensions_n[0].max(l.end_tensions_n[1]),
            ),
        },
        clamp: s.clamp.map(|ci| scene.cuffs[ci].name.clone()),
        leg_on_skin: s.clamp.is_some() && {
            let host = &scene.cuffs[s.cuff];
            let (pa, pb) = anchors(host);
            let z = host.surface.z_centre_m;
            leg_enters_limb(&scene.limb, z, pose, pa, l.tangent_points[0])
                || leg_enters_limb(&scene.limb, z, pose, pb, l.tangent_points[1])
        },
    }
}

/// The final evaluation at the secured pose (full tension, or where the ramp stopped): cuffs,
/// straps and residual; a strap that cannot be routed there makes the status so.
fn read_secured(
    scene: &Scene,
    ev: &mut Evaluator,
    secured: &mut Secured,
) -> (Vec<CuffResult>, Vec<StrapResult>, f64) {
    let frac = secured.history.last().map_or(0.0, |h| h.tension_fraction);
    let pose = secured.pose;
    match ev.evaluate(&pose, &StrapMode::Ramp(frac), &Vec6::zeros()) {
        Some(e) => {
            let mut cuffs = cuff_results(ev, &e.cuff_wrenches, &e.max_overlaps_m);
            for (ci, c) in cuffs.iter_mut().enumerate() {
                if let Some((d, z)) = ev.deep_tissue(ci) {
                    c.deep_tissue = Some(deep_result(scene, &d, z));
                }
            }
            let straps = scene
                .straps
                .iter()
                .zip(&e.straps)
                .map(|(s, l)| strap_result(scene, s, l, &pose, frac))
                .collect();
            (cuffs, straps, ev.residual_norm(&e.residual))
        }
        None => {
            secured.status = SolveStatus::StrapUnroutable;
            let zeros: Vec<Vec6> = vec![Vec6::zeros(); scene.cuffs.len()];
            let overlaps = vec![0.0; scene.cuffs.len()];
            for p in &mut ev.pressures {
                p.iter_mut().for_each(|x| *x = 0.0);
            }
            (
                cuff_results(ev, &zeros, &overlaps),
                Vec::new(),
                f64::INFINITY,
            )
        }
    }
}

/// The deep-tissue answers in the limb frame, the bone named.
fn deep_result(
    scene: &Scene,
    d: &cuff_tissue::DeepTissue,
    z: f64,
) -> crate::solution::DeepTissueResult {
    crate::solution::DeepTissueResult {
        bone_pressure_pa: d.bone_pressure_pa,
        bone: scene
            .bones
            .get(d.bone)
            .map_or_else(String::new, |b| b.name().to_string()),
        bone_pressure_at_m: Vec3::new(d.bone_pressure_at_m[0], d.bone_pressure_at_m[1], z),
        max_compressive_strain: d.max_compressive_strain,
        strain_at_m: Vec3::new(d.strain_at_m[0], d.strain_at_m[1], z),
    }
}

/// Secure the limb into the scene's cuffs: placement, ramp, ladder and the secured state (the
/// first stage of [`crate::solve::solve`]; load cases and spring curves are left empty).
pub(crate) fn secure(scene: &Scene, ev: &mut Evaluator) -> Solution {
    let total_tension: f64 = scene.straps.iter().map(|s| s.tension_n).sum();
    let force_scale = 2.0 * total_tension;
    let placement = place(scene, ev);
    let mut secured = ramp(scene, ev, &placement, force_scale);
    climb_ladder(scene, ev, &mut secured, force_scale);
    let (cuffs, straps, residual_n) = read_secured(scene, ev, &mut secured);
    let contact: f64 = cuffs.iter().map(|c| c.metrics.normal_force_sum_n).sum();
    let status = secured.status;
    let held = status == SolveStatus::Converged && total_tension > 0.0 && contact > 0.0;
    Solution {
        status,
        held,
        residual_n,
        iterations: secured.iterations,
        pull_dir: placement.pull_dir,
        placement_m: placement.placement_m,
        initial_overlap_m: placement.initial_overlap_m,
        pose: secured.pose,
        cuffs,
        straps,
        history: secured.history,
        load_cases: Vec::new(),
        unsolved_load_cases: Vec::new(),
        variability: Vec::new(),
        spring_curves: Vec::new(),
        spring_models: Vec::new(),
        models: ev.models.clone(),
        contact_failure: ev.contact_failure.clone(),
        gait: None,
    }
}
