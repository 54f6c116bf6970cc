//! The limb pose equilibrium: Newton's method on the free generalised coordinates.
//!
//! The generalised force on the limb is `r(q) = Σ_cuffs Q_foam(q) + Σ_straps Q_strap(q) + Q_ext`
//! (each `[F; M]` about the segment origin). Free motions are the columns of a basis `B`
//! (`q = q₀ + B ξ`): translations `e_i`, and rotations about the pivot `x_p`, `[x_p × e_j; e_j]`
//! (so `u(x) = θ × (x − x_p)`). Newton solves `Bᵀ r = 0` with `Bᵀ J B Δξ = −Bᵀ r` using the
//! analytic Jacobian `J = ∂r/∂q`, a step cap (a quarter of the thinnest foam, or that over
//! [`MOMENT_ARM_M`] in rotation) and a backtracking line search on the scaled merit `½|S Bᵀ r|²`
//! (`S` divides moments by [`MOMENT_ARM_M`]), so cells entering and leaving contact between
//! iterates cannot throw the pose away. A free coordinate with neither stiffness nor load
//! (e.g. the twist of a circular limb) is indeterminate and is held.

use crate::clamp::{solve_clamp, ClampFailure, ClampWarm};
use crate::routing::{strap_load, StrapLoad, Tensioning};
use crate::scene::Scene;
use cuff_foundation::ladder::cuff_contact::{CuffContact, CuffSolveSettings};
use cuff_foundation::ladder::winkler::cell_contact;
use cuff_foundation::material::Layer;
use cuff_foundation::overlap::overlap_field;
use cuff_foundation::Model;
use cuff_foundation::SolveStatus;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Mat6, Vec3, Vec6};
use cuff_geometry::pose::{wrench, Pose};
use nalgebra::{DMatrix, DVector};

/// Reference length that turns moments into forces in residual norms (m).
pub const MOMENT_ARM_M: f64 = 0.1;
/// Relative equilibrium tolerance on the scaled residual.
pub const RESIDUAL_REL_TOL: f64 = 1e-10;
/// Relative tolerance of the ladder's projected CG inside the pose loop.
pub const LADDER_PCG_TOL: f64 = 1e-12;
/// Equilibrium tolerance when a cuff is solved iteratively (its pressures carry the CG's
/// round-off).
pub const LADDER_RESIDUAL_REL_TOL: f64 = 1e-9;
/// Newton iterations allowed per solve.
pub const MAX_NEWTON_ITERATIONS: usize = 200;
/// The Newton step cap is a quarter of the thinnest foam, but never below this (m): rolling modes
/// of a non-conforming cuff need millimetre steps even on thin foam.
pub const MIN_STEP_CAP_M: f64 = 2e-3;

/// The straps' state for an evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum StrapMode {
    /// Being tightened: every strap pulled with this fraction of its tension.
    Ramp(f64),
    /// Fastened bands: per strap `(T_A⁰, T_B⁰, L₀)`.
    Fastened(Vec<(f64, f64, f64)>),
}

impl StrapMode {
    fn tensioning(&self, scene: &Scene, i: usize) -> Tensioning {
        match self {
            StrapMode::Ramp(frac) => Tensioning::Tightening {
                pulled_n: scene.straps[i].tension_n * frac,
            },
            StrapMode::Fastened(b) => Tensioning::Fastened {
                t_a0_n: b[i].0,
                t_b0_n: b[i].1,
                length0_m: b[i].2,
            },
        }
    }
}

/// The outcome of one equilibrium solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    pub status: SolveStatus,
    pub pose: Pose,
    /// Max-norm of the scaled free residual (N; moments over [`MOMENT_ARM_M`]).
    pub residual_n: f64,
    pub iterations: usize,
}

/// Evaluates the scene's forces, owning the cell grids and pressure buffers.
pub struct Evaluator<'a> {
    pub scene: &'a Scene,
    pub grids: Vec<CellGrid>,
    pub pressures: Vec<Vec<f64>>,
    /// Per cuff: the rung it is solved with and why.
    pub models: Vec<(Model, String)>,
    solvers: Vec<Option<Box<LadderCuff>>>,
    /// Set when a ladder contact solve rejected its input (a bug, reported as a status), or a
    /// floating clamp's force balance failed.
    pub contact_failure: Option<String>,
    /// Per cuff: a floating clamp's offset from its mounted position and the warm start of its
    /// next solve (unused for shells fixed to the exo).
    pub clamps: Vec<ClampWarm>,
    /// The evaluation a converged [`Self::equilibrate`] ended on, with its pose: the pressure
    /// buffers hold it, so a caller needing it need not evaluate again.
    pub last_converged: Option<(Pose, Evaluation)>,
    basis: DMatrix<f64>,
    /// `(BᵀB)⁻¹ Bᵀ`, to spread a Jacobian known on the free motions back to `q`.
    basis_pinv: DMatrix<f64>,
    scale: DVector<f64>,
    max_step_m: f64,
    tol_rel: f64,
}

/// A cuff solved on a rung above Winkler, with its workspaces.
struct LadderCuff {
    contact: CuffContact,
    overlap: Vec<f64>,
    d_overlap: Vec<Vec6>,
    areas: Vec<f64>,
    dirs: Vec<Vec<f64>>,
    sens: Vec<Vec<f64>>,
}

/// The ladder's stack for a cuff: its foam layers, then the limb's tissue layer (thin-layer
/// approximation: the tissue's compliance joins the stack rather than forming a second body).
pub fn ladder_layers(scene: &Scene, ci: usize) -> Vec<Layer> {
    scene.cuffs[ci]
        .foam
        .iter()
        .chain(scene.tissue.iter())
        .copied()
        .collect()
}

/// Everything evaluated at one pose.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub residual: Vec6,
    pub jacobian: Mat6,
    pub cuff_wrenches: Vec<Vec6>,
    pub max_overlaps_m: Vec<f64>,
    pub straps: Vec<StrapLoad>,
}

impl<'a> Evaluator<'a> {
    pub fn new(scene: &'a Scene) -> Self {
        let grids: Vec<CellGrid> = scene
            .cuffs
            .iter()
            .map(|c| {
                c.surface
                    .grid(c.n_arc, c.n_axial)
                    .expect("validated scene has a non-empty grid with positive sizes")
            })
            .collect();
        let mut grids = grids;
        for (g, c) in grids.iter_mut().zip(&scene.cuffs) {
            cuff_geometry::cuff_grid::apply_edge_flare(g, c.edge_flare_m);
        }
        let pressures = grids.iter().map(|g| vec![0.0; g.cells.len()]).collect();
        let (basis, scale) = free_basis(&scene.free, &scene.pivot_m);
        let min_foam = scene
            .cuffs
            .iter()
            .map(|c| c.foam.iter().map(|l| l.thickness_m).sum::<f64>())
            .fold(f64::INFINITY, f64::min);
        let basis_pinv = {
            let btb = basis.transpose() * &basis;
            btb.try_inverse()
                .map(|inv| inv * basis.transpose())
                .unwrap_or_else(|| basis.transpose())
        };
        let n = scene.cuffs.len();
        Evaluator {
            scene,
            grids,
            pressures,
            models: vec![
                (
                    Model::Winkler,
                    "Winkler: the explicit fast path".to_string()
                );
                n
            ],
            solvers: (0..n).map(|_| None).collect(),
            contact_failure: None,
            clamps: vec![ClampWarm::default(); n],
            last_converged: None,
            basis,
            basis_pinv,
            scale,
            max_step_m: (0.25 * min_foam).max(MIN_STEP_CAP_M),
            tol_rel: RESIDUAL_REL_TOL,
        }
    }

    /// Solve cuff `ci` with `model` from now on (built once: influence coefficients, plans).
    pub fn set_model(&mut self, ci: usize, model: Model, reason: String) -> Result<(), String> {
        self.models[ci] = (model, reason);
        if model == Model::Winkler {
            self.solvers[ci] = None;
            return Ok(());
        }
        let g = &self.grids[ci];
        let settings = CuffSolveSettings {
            tolerance: LADDER_PCG_TOL,
            ..CuffSolveSettings::default()
        };
        let contact = CuffContact::with_settings(
            model,
            &ladder_layers(self.scene, ci),
            g.n_arc,
            g.n_axial,
            g.d_arc_m,
            g.d_axial_m,
            settings,
        )
        .map_err(|e| format!("cuff {:?}: {e}", self.scene.cuffs[ci].name))?;
        let n = g.cells.len();
        let m = self.basis.ncols();
        self.solvers[ci] = Some(Box::new(LadderCuff {
            contact,
            overlap: vec![0.0; n],
            d_overlap: vec![Vec6::zeros(); n],
            areas: g.cells.iter().map(|c| c.area_m2).collect(),
            dirs: vec![vec![0.0; n]; m],
            sens: Vec::new(),
        }));
        // iterative contact solves carry round-off of their own tolerance
        self.tol_rel = LADDER_RESIDUAL_REL_TOL;
        Ok(())
    }

    /// Forces at `pose`; `None` when a strap cannot be routed.
    pub fn evaluate(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        external: &Vec6,
    ) -> Option<Evaluation> {
        self.evaluate_opts(pose, mode, external, true)
    }

    /// As [`Self::evaluate`]; `jacobian = false` skips the foam's Jacobian (line-search trials).
    pub fn evaluate_opts(
        &mut self,
        pose: &Pose,
        mode: &StrapMode,
        external: &Vec6,
        jacobian: bool,
    ) -> Option<Evaluation> {
        let mut r = *external;
        let mut j = Mat6::zeros();
        let mut cuff_wrenches = Vec::with_capacity(self.scene.cuffs.len());
        let mut max_overlaps = Vec::with_capacity(self.scene.cuffs.len());
        // filled only when a clamp is solved (no allocation otherwise)
        let mut clamp_loads: Vec<Option<StrapLoad>> = Vec::new();
        for (ci, cuff) in self.scene.cuffs.iter().enumerate() {
            if let Some(si) = cuff.clamp_strap {
                let c = match solve_clamp(
                    self.scene,
                    ci,
                    &self.grids[ci],
                    &mut self.pressures[ci],
                    &mut self.clamps[ci],
                    pose,
                    mode.tensioning(self.scene, si),
                    jacobian,
                ) {
                    Ok(c) => c,
                    Err(ClampFailure::Unroutable) => return None,
                    Err(e) => {
                        self.contact_failure = Some(format!("clamp {:?}: {e}", cuff.name));
                        return None;
                    }
                };
                r += c.wrench;
                j += c.jacobian;
                cuff_wrenches.push(c.wrench);
                max_overlaps.push(c.max_overlap_m);
                let s = &c.strap;
                if clamp_loads.is_empty() {
                    clamp_loads.resize(self.scene.straps.len(), None);
                }
                clamp_loads[si] = Some(StrapLoad {
                    wrench: Vec6::zeros(),
                    jacobian: Mat6::zeros(),
                    force_n: Vec3::new(s.force_n.x, s.force_n.y, 0.0),
                    tangent_points: s.contact_points,
                    end_tensions_n: s.end_tensions_n,
                    wrap_angle_rad: s.wrap_angle_rad,
                    length_m: s.length_m,
                });
                continue;
            }
            let Some(l) = self.solvers[ci].as_deref_mut() else {
                let e = cell_contact::evaluate_with(
                    &self.scene.limb,
                    &self.grids[ci],
                    &cuff.spring,
                    pose,
                    &mut self.pressures[ci],
                    jacobian,
                );
                r += e.wrench;
                j += e.jacobian;
                cuff_wrenches.push(e.wrench);
                max_overlaps.push(e.max_overlap_m);
                continue;
            };
            let grid = &self.grids[ci];
            overlap_field(
                &self.scene.limb,
                grid,
                pose,
                &mut l.overlap,
                jacobian.then_some(&mut l.d_overlap[..]),
            );
            if let Err(e) = l
                .contact
                .solve(&l.overlap, &l.areas, &mut self.pressures[ci])
            {
                self.contact_failure = Some(format!("cuff {:?}: {e}", cuff.name));
                return None;
            }
            let p = &self.pressures[ci];
            let mut w = Vec6::zeros();
            for (c, &pi) in grid.cells.iter().zip(p) {
                if pi > 0.0 {
                    w += wrench(&c.centre, &c.normal) * (pi * c.area_m2);
                }
            }
            r += w;
            cuff_wrenches.push(w);
            max_overlaps.push(l.overlap.iter().copied().fold(f64::NEG_INFINITY, f64::max));
            if jacobian {
                // ∂p/∂ξ for every free motion, then J B = Σ A [n; x × n] ∂p/∂ξ and J = (J B) B⁺
                let b = &self.basis;
                for (col, dir) in l.dirs.iter_mut().enumerate() {
                    for (i, d) in l.d_overlap.iter().enumerate() {
                        dir[i] = (0..6).map(|k| b[(k, col)] * d[k]).sum();
                    }
                }
                if let Err(e) = l.contact.pressure_sensitivity(&l.dirs, &mut l.sens) {
                    self.contact_failure = Some(format!("cuff {:?}: {e}", cuff.name));
                    return None;
                }
                let mut jb = DMatrix::<f64>::zeros(6, b.ncols());
                for (col, dp) in l.sens.iter().enumerate() {
                    let mut acc = Vec6::zeros();
                    for (c, &dpi) in grid.cells.iter().zip(dp) {
                        if dpi != 0.0 {
                            acc += wrench(&c.centre, &c.normal) * (dpi * c.area_m2);
                        }
                    }
                    jb.set_column(col, &acc);
                }
                let full = jb * &self.basis_pinv;
                j += Mat6::from_iterator(full.iter().copied());
            }
        }
        let mut straps = Vec::with_capacity(self.scene.straps.len());
        for (si, s) in self.scene.straps.iter().enumerate() {
            if let Some(load) = clamp_loads.get_mut(si).and_then(Option::take) {
                // over a clamp: it loads the clamp, whose foam (above) passes it to the limb
                straps.push(load);
                continue;
            }
            let load = strap_load(
                &self.scene.limb,
                &self.scene.cuffs[s.cuff],
                s,
                mode.tensioning(self.scene, si),
                pose,
            )?;
            r += load.wrench;
            j += load.jacobian;
            straps.push(load);
        }
        Some(Evaluation {
            residual: r,
            jacobian: j,
            cuff_wrenches,
            max_overlaps_m: max_overlaps,
            straps,
        })
    }

    /// Scaled free residual `S Bᵀ r`.
    pub fn reduced(&self, r: &Vec6) -> DVector<f64> {
        let rr = self.basis.transpose() * DVector::from_column_slice(r.as_slice());
        rr.component_mul(&self.scale)
    }

    /// Max-norm of the scaled free residual.
    pub fn residual_norm(&self, r: &Vec6) -> f64 {
        self.reduced(r).amax()
    }

    /// Solve the pose equilibrium from `start` (see the module docs).
    pub fn equilibrate(
        &mut self,
        start: Pose,
        mode: &StrapMode,
        external: &Vec6,
        force_scale_n: f64,
    ) -> Equilibrium {
        let tol = self.tol_rel * force_scale_n.max(1e-6);
        self.last_converged = None;
        let mut pose = start;
        let mut iterations = 0;
        // an accepted full step's trial evaluation (with its Jacobian) is the next iterate's
        let mut cached: Option<Evaluation> = None;
        loop {
            let evaluated = match cached.take() {
                Some(e) => Some(e),
                None => self.evaluate(&pose, mode, external),
            };
            let Some(ev) = evaluated else {
                let status = if self.contact_failure.is_some() {
                    SolveStatus::ContactFailed
                } else {
                    SolveStatus::StrapUnroutable
                };
                return Equilibrium {
                    status,
                    pose,
                    residual_n: f64::INFINITY,
                    iterations,
                };
            };
            let rs = self.reduced(&ev.residual);
            let norm = rs.amax();
            if norm <= tol {
                self.last_converged = Some((pose, ev));
                return Equilibrium {
                    status: SolveStatus::Converged,
                    pose,
                    residual_n: norm,
                    iterations,
                };
            }
            if iterations >= MAX_NEWTON_ITERATIONS {
                return Equilibrium {
                    status: SolveStatus::MaxIterations,
                    pose,
                    residual_n: norm,
                    iterations,
                };
            }
            iterations += 1;
            let Some(mut dq) = self.newton_step(&ev.residual, &ev.jacobian, tol) else {
                return Equilibrium {
                    status: SolveStatus::MaxIterations,
                    pose,
                    residual_n: norm,
                    iterations,
                };
            };
            // A stable interface makes the Newton step go with the unbalanced force
            // (`rᵀ Δq = −rᵀ J⁻¹ r > 0` for negative-definite `J`). A step against it means the
            // linearisation has lost its stiffness (a limb touching nothing but a strap whose
            // capstan pull weakens as the limb leaves): move with the force instead, towards
            // the shells that will hold it.
            let rq = DVector::from_column_slice(ev.residual.as_slice());
            let dqv = DVector::from_column_slice(dq.as_slice());
            if rq.dot(&dqv) < 0.0 {
                let along = &self.basis * (self.basis.transpose() * &rq);
                if along.norm() > 0.0 {
                    dq = Vec6::from_column_slice(along.as_slice()) * (1.0 / along.norm());
                }
            }
            dq *= self.cap(&dq);
            let m0 = 0.5 * rs.norm_squared();
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let trial = Pose {
                    q: pose.q + dq * alpha,
                };
                // the full step is usually accepted: evaluate it with the Jacobian so the next
                // iteration need not evaluate the same pose again
                let full = alpha == 1.0;
                if let Some(et) = self.evaluate_opts(&trial, mode, external, full) {
                    let target = (1.0 - 1e-4 * alpha) * m0;
                    if 0.5 * self.reduced(&et.residual).norm_squared() <= target {
                        pose = trial;
                        accepted = true;
                        if full {
                            cached = Some(et);
                        }
                        break;
                    }
                    // Second-order correction: a soft mode (the limb rolling in a
                    // non-conforming shell) follows a curved valley that a straight step
                    // leaves; Newton steps restricted to the stiff directions bring the trial
                    // point back onto the valley floor before the merit is judged.
                    if let Some((p2, m2)) = self.onto_valley(trial, mode, external) {
                        if m2 <= target {
                            pose = p2;
                            accepted = true;
                            break;
                        }
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                // a tiny step anyway, so a kink in the merit cannot stall the iteration
                pose = Pose {
                    q: pose.q + dq * alpha,
                };
            }
        }
    }

    /// Up to a few Newton corrections restricted to the stiff eigen-directions of the reduced
    /// Jacobian (eigenvalues above 1 % of the largest); returns the corrected pose and its merit.
    fn onto_valley(
        &mut self,
        start: Pose,
        mode: &StrapMode,
        external: &Vec6,
    ) -> Option<(Pose, f64)> {
        let mut pose = start;
        let mut merit = f64::INFINITY;
        for _ in 0..8 {
            let e = self.evaluate(&pose, mode, external)?;
            let b = &self.basis;
            let jr = b.transpose() * DMatrix::from_column_slice(6, 6, e.jacobian.as_slice()) * b;
            let rr = b.transpose() * DVector::from_column_slice(e.residual.as_slice());
            merit = 0.5 * rr.component_mul(&self.scale).norm_squared();
            let sym = (&jr + jr.transpose()) * 0.5;
            let eig = sym.clone().symmetric_eigen();
            let lmax = eig.eigenvalues.amax();
            if !(lmax > 0.0) {
                break;
            }
            let stiff: Vec<usize> = (0..eig.eigenvalues.len())
                .filter(|&i| eig.eigenvalues[i].abs() > 1e-2 * lmax)
                .collect();
            if stiff.len() == rr.len() {
                break; // no soft mode: the plain Newton step already did this
            }
            let vs = DMatrix::from_fn(rr.len(), stiff.len(), |r, c| {
                eig.eigenvectors[(r, stiff[c])]
            });
            let rs = vs.transpose() * &rr;
            if rs.amax() <= 1e-3 * rr.amax() {
                break; // on the floor already
            }
            let a = (vs.transpose() * &jr * &vs).lu().solve(&(-rs))?;
            let dq_red = &vs * a;
            let dq = Vec6::from_column_slice((b * dq_red).as_slice());
            pose = Pose {
                q: pose.q + dq * self.cap(&dq),
            };
        }
        let e = self.evaluate(&pose, mode, external)?;
        let m = 0.5 * self.reduced(&e.residual).norm_squared();
        Some((pose, m.min(merit.max(m))))
    }

    /// Factor ≤ 1 that brings a pose step within the step cap.
    fn cap(&self, dq: &Vec6) -> f64 {
        let t_norm = Vec3::new(dq[0], dq[1], dq[2]).norm();
        let r_norm = Vec3::new(dq[3], dq[4], dq[5]).norm();
        (self.max_step_m / t_norm.max(1e-300))
            .min(self.max_step_m / MOMENT_ARM_M / r_norm.max(1e-300))
            .min(1.0)
    }

    fn newton_step(&self, r: &Vec6, j: &Mat6, tol: f64) -> Option<Vec6> {
        let b = &self.basis;
        let jr = b.transpose() * DMatrix::from_column_slice(6, 6, j.as_slice()) * b;
        let rr = b.transpose() * DVector::from_column_slice(r.as_slice());
        let jmax = jr.amax().max(1e-300);
        let idx: Vec<usize> = (0..rr.len())
            .filter(|&i| {
                let stiff = jr.row(i).amax().max(jr.column(i).amax());
                stiff > 1e-12 * jmax || (rr[i] * self.scale[i]).abs() > tol
            })
            .collect();
        let n = idx.len();
        if n == 0 {
            return Some(Vec6::zeros());
        }
        let a = DMatrix::from_fn(n, n, |p, q| jr[(idx[p], idx[q])]);
        let rhs = DVector::from_fn(n, |p, _| -rr[idx[p]]);
        let x = a
            .clone()
            .lu()
            .solve(&rhs)
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .or_else(|| a.svd(true, true).solve(&rhs, 1e-14).ok())?;
        let mut xi = DVector::zeros(rr.len());
        for (p, &i) in idx.iter().enumerate() {
            xi[i] = x[p];
        }
        let dq = b * xi;
        Some(Vec6::from_column_slice(dq.as_slice()))
    }
}

/// Basis of the free motions and the residual scale of each (1 for forces, 1/L for moments).
pub fn free_basis(free: &[bool; 6], pivot: &Vec3) -> (DMatrix<f64>, DVector<f64>) {
    let mut cols: Vec<Vec6> = Vec::new();
    let mut scale = Vec::new();
    for i in 0..3 {
        if free[i] {
            let mut c = Vec6::zeros();
            c[i] = 1.0;
            cols.push(c);
            scale.push(1.0);
        }
    }
    for j in 0..3 {
        if free[3 + j] {
            let mut e = Vec3::zeros();
            e[j] = 1.0;
            let t = pivot.cross(&e);
            cols.push(Vec6::new(t.x, t.y, t.z, e.x, e.y, e.z));
            scale.push(1.0 / MOMENT_ARM_M);
        }
    }
    let basis = DMatrix::from_fn(6, cols.len(), |r, c| cols[c][r]);
    (basis, DVector::from_vec(scale))
}
