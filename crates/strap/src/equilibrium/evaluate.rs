//! `r(q)` and `J(q)`: every cuff's foam (Winkler, a ladder rung, or a floating clamp condensed
//! onto the limb) and every strap at one pose, into reused buffers.
//!
//! A ladder cuff's Jacobian comes from its pressure sensitivities along the free motions:
//! `J B = Σ_cells A [n; x × n] ∂p/∂ξ`, spread back to `q` by `J = (J B) B⁺`.

use super::{Evaluator, LadderCuff, StrapMode};
use crate::clamp::{solve_clamp, ClampFailure};
use crate::error::{ContactFailure, RungError, TissueRungError};
use crate::routing::{strap_load, StrapLoad};
use crate::scene::Scene;
use cuff_foundation::ladder::winkler::cell_contact::{self as winkler, CellLaw};
use cuff_foundation::ladder::winkler::viscous::ViscousBed;
use cuff_foundation::overlap::overlap_field;
use cuff_foundation::FoundationError;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Mat6, Vec3, Vec6};
use cuff_geometry::pose::{wrench, Pose};
use rayon::prelude::*;

/// Everything evaluated at one pose.
#[derive(Debug, Clone, Default)]
pub struct Evaluation {
    /// Generalised force on the limb `r(q)` (N, N·m about the segment origin).
    pub residual: Vec6,
    /// `J = ∂r/∂q` (zero when the evaluation skipped it).
    pub jacobian: Mat6,
    /// Per cuff: its foam's generalised force on the limb.
    pub cuff_wrenches: Vec<Vec6>,
    /// Per cuff: the largest overlap over its cells (m).
    pub max_overlaps_m: Vec<f64>,
    /// Per strap: its load (over a clamp: on the clamp, with a zero wrench on the limb).
    pub straps: Vec<StrapLoad>,
}

impl Evaluation {
    /// Empty buffers sized for `n_cuffs` cuffs and `n_straps` straps.
    pub(crate) fn with_capacity(n_cuffs: usize, n_straps: usize) -> Self {
        Evaluation {
            residual: Vec6::zeros(),
            jacobian: Mat6::zeros(),
            cuff_wrenches: Vec::with_capacity(n_cuffs),
            max_overlaps_m: Vec::with_capacity(n_cuffs),
            straps: Vec::with_capacity(n_straps),
        }
    }
}

/// Why an evaluation could not be completed.
enum Unevaluable {
    /// A strap cannot be routed (an anchor inside the limb outline).
    Unroutable,
    /// A contact or clamp solve failed (the reason is in `contact_failure`).
    Failed,
}

impl<'a> Evaluator<'a> {
    /// Forces at `pose`; `None` when a strap cannot be routed or a contact solve failed.
    pub fn evaluate(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        external: &Vec6,
    ) -> Option<Evaluation> {
        self.evaluate_opts(pose, mode, external, true)
    }

    /// As [`Self::evaluate`]; `jacobian = false` skips the foam's Jacobian (line-search trials).
    pub(crate) fn evaluate_opts(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        external: &Vec6,
        jacobian: bool,
    ) -> Option<Evaluation> {
        let mut out = Evaluation::with_capacity(self.scene.cuffs.len(), self.scene.straps.len());
        self.evaluate_into(pose, mode, external, jacobian, &mut out)
            .then_some(out)
    }

    /// As [`Self::evaluate_opts`], into `out`'s buffers (no allocation once they have grown);
    /// false when a strap cannot be routed or a contact solve failed.
    pub(crate) fn evaluate_into(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        external: &Vec6,
        jacobian: bool,
        out: &mut Evaluation,
    ) -> bool {
        out.residual = *external;
        out.jacobian = Mat6::zeros();
        out.cuff_wrenches.clear();
        out.max_overlaps_m.clear();
        out.straps.clear();
        self.clamp_loads.iter_mut().for_each(|l| *l = None);
        let mut ladder = self.ladder_cuffs(pose, jacobian).into_iter();
        for ci in 0..self.scene.cuffs.len() {
            let solved = ladder.next().flatten();
            let done = if self.scene.cuffs[ci].clamp_strap.is_some() {
                self.add_clamp(ci, pose, mode, jacobian, out)
            } else if let Some(r) = solved {
                match r {
                    Ok((w, j, max_overlap)) => {
                        out.residual += w;
                        out.jacobian += j;
                        out.cuff_wrenches.push(w);
                        out.max_overlaps_m.push(max_overlap);
                        Ok(())
                    }
                    Err(e) => {
                        self.contact_failure = Some(e.into());
                        Err(Unevaluable::Failed)
                    }
                }
            } else {
                self.add_winkler_cuff(ci, pose, jacobian, out);
                Ok(())
            };
            if done.is_err() {
                return false;
            }
        }
        self.add_straps(pose, mode, out).is_ok()
    }

    /// A cuff on the Winkler rung: the explicit spring law.
    fn add_winkler_cuff(&mut self, ci: usize, pose: &Pose, jacobian: bool, out: &mut Evaluation) {
        let scene = self.scene;
        let law: &dyn CellLaw = match &self.beds[ci] {
            Some(bed) => bed,
            None => &scene.cuffs[ci].spring,
        };
        let e = winkler::evaluate_in(
            &scene.limb,
            &self.grids[ci],
            (law, pose),
            &mut self.pressures[ci],
            jacobian,
            &mut self.chunk_sums[ci],
        );
        self.work += 1;
        out.residual += e.wrench;
        out.jacobian += e.jacobian;
        out.cuff_wrenches.push(e.wrench);
        out.max_overlaps_m.push(e.max_overlap_m);
    }

    /// A floating clamp: its own force balance at this limb pose, condensed onto the limb; its
    /// strap's load is kept for [`Self::add_straps`].
    fn add_clamp(
        &mut self,
        ci: usize,
        pose: &Pose,
        mode: &StrapMode,
        jacobian: bool,
        out: &mut Evaluation,
    ) -> Result<(), Unevaluable> {
        let scene = self.scene;
        let cuff = &scene.cuffs[ci];
        let Some(si) = cuff.clamp_strap else {
            return Ok(()); // called for floating cuffs only
        };
        let law: &dyn CellLaw = match &self.beds[ci] {
            Some(bed) => bed,
            None => &cuff.spring,
        };
        let solved = solve_clamp(
            scene,
            (ci, law),
            &self.grids[ci],
            &mut self.pressures[ci],
            &mut self.clamps[ci],
            pose,
            mode.tensioning(scene, si),
            jacobian,
            &mut self.work,
        );
        let c = match solved {
            Ok(c) => c,
            Err(ClampFailure::Unroutable) => return Err(Unevaluable::Unroutable),
            Err(e) => {
                self.contact_failure = Some(ContactFailure::Clamp {
                    cuff: cuff.name.clone(),
                    failure: e,
                });
                return Err(Unevaluable::Failed);
            }
        };
        out.residual += c.wrench;
        out.jacobian += c.jacobian;
        out.cuff_wrenches.push(c.wrench);
        out.max_overlaps_m.push(c.max_overlap_m);
        let s = &c.strap;
        self.clamp_loads[si] = Some(StrapLoad {
            wrench: Vec6::zeros(),
            jacobian: Mat6::zeros(),
            force_n: Vec3::new(s.force_n.x, s.force_n.y, 0.0),
            tangent_points: s.contact_points,
            end_tensions_n: s.end_tensions_n,
            wrap_angle_rad: s.wrap_angle_rad,
            length_m: s.length_m,
            capstan: Vec6::new(s.capstan_n.x, s.capstan_n.y, 0.0, 0.0, 0.0, 0.0),
        });
        Ok(())
    }

    /// Every ladder cuff at `pose`, in parallel (each cuff's solve is its own: its contact,
    /// its pressures), their results in cuff order; `None` for the other cuffs.
    fn ladder_cuffs(&mut self, pose: &Pose, jacobian: bool) -> Vec<Option<LadderResult>> {
        let scene = self.scene;
        let basis = (&self.basis, &self.basis_pinv);
        let out: Vec<Option<LadderResult>> = self
            .solvers
            .par_iter_mut()
            .zip(self.pressures.par_iter_mut())
            .zip(self.grids.par_iter())
            .zip(self.beds.par_iter())
            .zip(scene.cuffs.par_iter())
            .map(|((((solver, p), grid), bed), cuff)| {
                let l = solver
                    .as_deref_mut()
                    .filter(|_| cuff.clamp_strap.is_none())?;
                let r = ladder_cuff(scene, (grid, l, p, bed.as_ref()), basis, pose, jacobian)
                    .map_err(|e| RungError {
                        cuff: cuff.name.clone(),
                        source: TissueRungError::Contact(e),
                    });
                Some(r)
            })
            .collect();
        self.work += out.iter().flatten().count();
        out
    }

    /// Every strap's load: routed over the limb, or the load its clamp's solve left.
    fn add_straps(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        out: &mut Evaluation,
    ) -> Result<(), Unevaluable> {
        let scene = self.scene;
        // `clamp_loads` has one entry per strap (built with the evaluator); `s.cuff` is an index
        // into `scene.cuffs` that validation resolved from the strap's cuff name
        for (si, s) in scene.straps.iter().enumerate() {
            if let Some(load) = self.clamp_loads[si].take() {
                // over a clamp: it loads the clamp, whose foam passes it to the limb
                out.straps.push(load);
                continue;
            }
            let load = strap_load(
                &scene.limb,
                &scene.cuffs[s.cuff],
                s,
                mode.tensioning(scene, si),
                pose,
            )
            .ok_or(Unevaluable::Unroutable)?;
            out.residual += load.wrench;
            out.jacobian += load.jacobian;
            out.straps.push(load);
        }
        Ok(())
    }
}

/// A ladder cuff's contribution at one pose: `(wrench, Jacobian, largest overlap)`, or why its
/// contact solve failed.
type LadderResult = Result<(Vec6, Mat6, f64), RungError>;

/// A cuff on a ladder rung: overlap field, contact solve, and (for the Jacobian) the pressure
/// sensitivities along the free motions `basis = (B, B⁺)`; a failure is a wrong call to the
/// contact (lengths, non-finite values).
fn ladder_cuff(
    scene: &Scene,
    (grid, l, pressures, bed): (&CellGrid, &mut LadderCuff, &mut [f64], Option<&ViscousBed>),
    (basis, basis_pinv): (&Mat6, &Mat6),
    pose: &Pose,
    jacobian: bool,
) -> Result<(Vec6, Mat6, f64), FoundationError> {
    overlap_field(
        &scene.limb,
        grid,
        pose,
        &mut l.overlap,
        jacobian.then_some(&mut l.d_overlap[..]),
    );
    let max_overlap = l.overlap.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let overlap = match bed {
        Some(bed) => {
            // a viscous foam over the tissue: the step law `p = k̂ ⟨δ − δ_f⟩₊` in series
            l.contact
                .set_tissue_foam_modulus(bed.step_modulus_pa_per_m());
            l.shifted.clear();
            l.shifted.extend(
                l.overlap
                    .iter()
                    .zip(bed.unrecovered_m())
                    .map(|(d, f)| d - f),
            );
            &l.shifted
        }
        None => &l.overlap,
    };
    l.contact.solve(overlap, &l.areas, pressures)?;
    let mut w = Vec6::zeros();
    for (c, &pi) in grid.cells.iter().zip(pressures.iter()) {
        if pi > 0.0 {
            w += wrench(&c.centre, &c.normal) * (pi * c.area_m2);
        }
    }
    if !jacobian {
        return Ok((w, Mat6::zeros(), max_overlap));
    }
    // ∂p/∂ξ for every free motion, then J B = Σ A [n; x × n] ∂p/∂ξ and J = (J B) B⁺
    for (col, dir) in l.dirs.iter_mut().enumerate() {
        for (i, d) in l.d_overlap.iter().enumerate() {
            dir[i] = (0..6).map(|k| basis[(k, col)] * d[k]).sum();
        }
    }
    l.contact.pressure_sensitivity(&l.dirs, &mut l.sens)?;
    let mut jb = Mat6::zeros();
    for (col, dp) in l.sens.iter().enumerate() {
        let mut acc = Vec6::zeros();
        for (c, &dpi) in grid.cells.iter().zip(dp) {
            if dpi != 0.0 {
                acc += wrench(&c.centre, &c.normal) * (dpi * c.area_m2);
            }
        }
        jb.set_column(col, &acc);
    }
    Ok((w, jb * basis_pinv, max_overlap))
}
