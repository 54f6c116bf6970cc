//! The energy ledger of a gait sequence: what the loads did, what is stored, what was lost.
//!
//! ```text
//! W + W_c + W_n = ΔU + D_friction + D_strap + D_viscous      (each D ≥ 0)
//! W   = Σ ½ (Q_n + Q_{n+1}) · (q_{n+1} − q_n)                 (the applied loads, trapezoidal)
//! W_c = Σ ½ (C_n + C_{n+1}) · (x_{n+1} − x_n)                 (the bands' friction-held part)
//! ```
//!
//! `q` is the limb's pose with the tangential slide and twist of the friction solve in its `z`
//! and twist slots; `C` each band's friction-held load ([`crate::routing::StrapLoad::capstan`])
//! and `x` the pose of the body it loads (the limb, or a floating clamp's in-plane offset).
//! The fastened band `T = T⁰ + EA (L − L₀ − s)/L₀` (pay-out `s`) splits into the conservative
//! `T̄ (w_A + w_B)` with `T̄` the mean end tension, of energy `EA/(2L₀) ⟨L − L_n⟩₊²`,
//! `L_n = L₀ (1 − T̄⁰/EA) + s`, and the rest, `½ (T_A − T_B)(w_A − w_B)`, held by strap–skin
//! friction (not a potential), whose work is `W_c`. `W_n` is the contact forces' direction
//! term ([`ContactLedger`]).
//!
//! Stored `U`: every cuff's foam (a viscous bed's springs and Maxwell branches; a Winkler
//! spring's `∫ p dδ`; a ladder rung's `½ Σ A p δ`, linear elasticity), the shear springs of the
//! friction solve, and the bands. The balance holds to the time discretisation (backward Euler
//! states, trapezoidal work).

use crate::equilibrium::Evaluator;
use crate::scene::StrapSpec;
use cuff_geometry::math::Vec6;

/// A fastened band's stored energy at path length `length_m` with `payout_m` paid out, from
/// its secured end tensions and length `(T_A⁰, T_B⁰, L₀)` (J).
pub(crate) fn band_energy(
    strap: &StrapSpec,
    (t_a0, t_b0, l0): (f64, f64, f64),
    payout_m: f64,
    length_m: f64,
) -> f64 {
    let ea = strap.axial_stiffness_n;
    let natural = l0 * (1.0 - 0.5 * (t_a0 + t_b0) / ea) + payout_m;
    let stretch = (length_m - natural).max(0.0);
    0.5 * ea / l0 * stretch * stretch
}

/// Cuff `ci`'s foam energy at the evaluator's current pressures (J).
pub(crate) fn cuff_energy(ev: &Evaluator, ci: usize, areas_m2: &[f64]) -> f64 {
    let p = &ev.pressures[ci];
    if let Some(bed) = &ev.beds[ci] {
        let foam = bed.stored_energy(areas_m2);
        let Some(overlap) = ev.ladder_overlaps(ci) else {
            return foam;
        };
        // the tissue in series: ½ pᵀ A T A p = ½ Σ A p (δ − δ_f − p/k̂) at the mortar solution
        // (its KKT conditions give xᵀ K x = xᵀ b), δ_f and k̂ the step's
        let k_hat = bed.step_modulus_pa_per_m();
        let tissue: f64 = p
            .iter()
            .zip(overlap)
            .zip(bed.unrecovered_m())
            .zip(areas_m2)
            .filter(|(((&pi, _), _), _)| pi > 0.0)
            .map(|(((&pi, &d), &f), &a)| 0.5 * a * pi * (d - f - pi / k_hat))
            .sum();
        return foam + tissue;
    }
    if let Some(overlap) = ev.ladder_overlaps(ci) {
        return p
            .iter()
            .zip(overlap)
            .zip(areas_m2)
            .filter(|((&pi, _), _)| pi > 0.0)
            .map(|((&pi, &d), &a)| 0.5 * a * pi * d.max(0.0))
            .sum();
    }
    let spring = &ev.scene.cuffs[ci].spring;
    p.iter()
        .zip(areas_m2)
        .filter(|(&pi, _)| pi > 0.0)
        .map(|(&pi, &a)| a * spring.energy(spring.compression_at(pi)))
        .sum()
}

/// Trapezoidal work of a generalised force between two states.
pub(crate) fn trapezoid(f0: &Vec6, f1: &Vec6, x0: &Vec6, x1: &Vec6) -> f64 {
    0.5 * (f0 + f1).dot(&(x1 - x0))
}

/// The contact forces' direction term `W_n` of the ledger. A cuff's foam pushes each cell along
/// its foam normal `n` (`f = p A n`, the rungs' convention), while the cell's compression `δ`
/// is measured along that normal to the limb's surface, whose own normal differs off the
/// contact's centre; so `f` is not the gradient of the foam's energy and the work the limb does
/// on the foam through `f` falls short of `Σ ½ (p + p⁺) A (δ⁺ − δ)`, what the foam stores and
/// dissipates. `W_n` is that difference; it vanishes for a limb that fits its shell.
pub(crate) struct ContactLedger {
    overlap: Vec<Vec<f64>>,
    pressure: Vec<Vec<f64>>,
    wrench: Vec<Vec6>,
    limb_q: Vec6,
    clamp_d: Vec<cuff_geometry::math::Vec2>,
    /// The step's overlaps, swapped with the last step's cuff by cuff (no allocation per step).
    next: Vec<Vec<f64>>,
}

impl ContactLedger {
    /// The ledger's state at the evaluator's current pressures, the limb at `pose` and the
    /// cuffs' wrenches `wrenches`.
    pub(crate) fn new(ev: &Evaluator, pose: &cuff_geometry::pose::Pose, wrenches: &[Vec6]) -> Self {
        let mut l = ContactLedger {
            overlap: ev.grids.iter().map(|g| vec![0.0; g.cells.len()]).collect(),
            pressure: ev.pressures.clone(),
            wrench: wrenches.to_vec(),
            limb_q: pose.q,
            clamp_d: ev.clamps.iter().map(|c| c.offset_m).collect(),
            next: ev.grids.iter().map(|g| vec![0.0; g.cells.len()]).collect(),
        };
        for ci in 0..ev.grids.len() {
            overlaps(ev, ci, pose, &mut l.overlap[ci]);
        }
        l
    }

    /// `ΔW_n` of a step to the evaluator's current state (limb at `pose`, cuff wrenches
    /// `wrenches`), the cells' areas `areas`; the state moves on.
    pub(crate) fn step(
        &mut self,
        ev: &Evaluator,
        pose: &cuff_geometry::pose::Pose,
        wrenches: &[Vec6],
        areas: &[Vec<f64>],
    ) -> f64 {
        let mut w_n = 0.0;
        for ci in 0..ev.grids.len() {
            let next = &mut self.next[ci];
            overlaps(ev, ci, pose, next);
            let p1 = &ev.pressures[ci];
            let cells: f64 = (0..next.len())
                .map(|i| {
                    0.5 * (self.pressure[ci][i] + p1[i])
                        * (next[i].max(0.0) - self.overlap[ci][i].max(0.0))
                        * areas[ci][i]
                })
                .sum();
            let w = 0.5 * (self.wrench[ci] + wrenches[ci]);
            // done on the foam: by the limb, −w·Δq; by a floating clamp, +w_xy·Δd
            let mut forces = -w.dot(&(pose.q - self.limb_q));
            if ev.scene.cuffs[ci].is_floating() {
                let dd = ev.clamps[ci].offset_m - self.clamp_d[ci];
                forces += w[0] * dd.x + w[1] * dd.y;
                self.clamp_d[ci] = ev.clamps[ci].offset_m;
            }
            w_n += cells - forces;
            std::mem::swap(&mut self.overlap[ci], next);
            self.pressure[ci].copy_from_slice(p1);
            self.wrench[ci] = wrenches[ci];
        }
        self.limb_q = pose.q;
        w_n
    }
}

/// Cuff `ci`'s signed overlap per cell with the limb at `pose` (relative to a floating clamp's
/// current offset).
fn overlaps(ev: &Evaluator, ci: usize, pose: &cuff_geometry::pose::Pose, out: &mut [f64]) {
    let rel = if ev.scene.cuffs[ci].is_floating() {
        crate::clamp::relative_pose(pose, ev.clamps[ci].offset_m)
    } else {
        *pose
    };
    cuff_foundation::overlap::overlap_field(&ev.scene.limb, &ev.grids[ci], &rel, out, None);
}
