//! The Newton solve of `Bᵀ r(q₀ + B ξ) = 0` (see the parent module): reduced systems on stack
//! `6 × 6` matrices (the free basis padded with zero columns; a sub-system is solved with the
//! identity on its unused diagonal, which leaves its LU factors and solution unchanged), three
//! reused evaluation buffers, and bounded loops.

use super::{
    Equilibrium, Evaluation, Evaluator, StrapMode, BAND_ROUNDOFF_PER_N,
    MAX_FOUNDATION_EVALUATIONS_PER_SOLVE, MAX_LINE_SEARCH_HALVINGS, MAX_NEWTON_ITERATIONS,
    MAX_VALLEY_CORRECTIONS, MIN_FORCE_SCALE_N, MOMENT_ARM_M,
};
use cuff_foundation::SolveStatus;
use cuff_geometry::math::{Mat6, Vec3, Vec6};
use cuff_geometry::pose::Pose;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// Sufficient decrease of the merit per unit step (Armijo).
const ARMIJO_SLOPE: f64 = 1e-4;
/// A free coordinate whose Jacobian row and column stay below this share of the largest entry
/// (and whose residual is within tolerance) is indeterminate and held.
const INDETERMINATE_STIFFNESS_SHARE: f64 = 1e-12;
/// Singular values below this are dropped by the SVD fallback of a singular Newton system.
const SVD_CUTOFF: f64 = 1e-14;
/// Eigen-directions of the reduced Jacobian above this share of the largest are "stiff".
const STIFF_EIGEN_SHARE: f64 = 1e-2;
/// The valley correction stops once the stiff residual is this share of the whole.
const VALLEY_FLOOR_SHARE: f64 = 1e-3;
/// Guard against dividing by a zero step length.
const TINY: f64 = 1e-300;

/// One correction of `onto_valley` on the reduced system.
enum ValleyStep {
    /// Nothing (more) to correct.
    Done,
    /// The stiff sub-system is singular: no correction possible.
    Singular,
    /// The correction `Δξ` on the free coordinates (zero past them).
    Step(Vec6),
}

/// Newton corrections restricted to the stiff eigen-directions of the `M × M` reduced system
/// `jr ξ = −rr` (the top-left of the padded `6 × 6`), on exactly `M`-sized matrices.
macro_rules! valley_step {
    ($m:literal, $jr6:expr, $rr6:expr) => {{
        let jr = SMatrix::<f64, $m, $m>::from_fn(|r, c| $jr6[(r, c)]);
        let rr = SVector::<f64, $m>::from_fn(|r, _| $rr6[r]);
        let sym = (jr + jr.transpose()) * 0.5;
        let eig = sym.symmetric_eigen();
        let lmax = eig.eigenvalues.amax();
        let mut stiff = [0usize; $m];
        let mut ns = 0;
        for i in 0..$m {
            if eig.eigenvalues[i].abs() > STIFF_EIGEN_SHARE * lmax {
                stiff[ns] = i;
                ns += 1;
            }
        }
        if lmax.is_nan() || lmax <= 0.0 || ns == $m {
            ValleyStep::Done // no soft mode: the plain Newton step already did this
        } else {
            // the stiff eigenvectors, padded with zero columns
            let vs = SMatrix::<f64, $m, $m>::from_fn(|r, c| {
                if c < ns {
                    eig.eigenvectors[(r, stiff[c])]
                } else {
                    0.0
                }
            });
            let rs = vs.transpose() * rr;
            if rs.amax() <= VALLEY_FLOOR_SHARE * rr.amax() {
                ValleyStep::Done // on the floor already
            } else {
                let mut a = vs.transpose() * jr * vs;
                for i in ns..$m {
                    a[(i, i)] = 1.0;
                }
                match a.lu().solve(&(-rs)) {
                    Some(x) => {
                        let d = vs * x;
                        ValleyStep::Step(Vec6::from_fn(|r, _| if r < $m { d[r] } else { 0.0 }))
                    }
                    None => ValleyStep::Singular,
                }
            }
        }
    }};
}

/// The pose's round-off the residual is judged against \[m\] (module code at its use).
const POSE_ROUNDOFF_M: f64 = 1e-15;

impl<'a> Evaluator<'a> {
    /// The solve's absolute tolerance on the scaled residual: relative to `force_scale_n`, but
    /// never below the round-off of the fastened bands (see [`BAND_ROUNDOFF_PER_N`]).
    fn tolerance(&self, mode: &StrapMode, force_scale_n: f64) -> f64 {
        let tol = self.tol_rel * force_scale_n.max(MIN_FORCE_SCALE_N);
        match mode {
            StrapMode::Ramp(_) => tol,
            StrapMode::Fastened(_) => {
                let ea: f64 = self.scene.straps.iter().map(|s| s.axial_stiffness_n).sum();
                tol.max(BAND_ROUNDOFF_PER_N * ea)
            }
        }
    }

    /// Solve the pose equilibrium from `start` (see the module docs). Ends in at most
    /// [`MAX_NEWTON_ITERATIONS`] iterations and [`MAX_FOUNDATION_EVALUATIONS_PER_SOLVE`]
    /// foundation evaluations, with [`SolveStatus::MaxIterations`] and the residual reached.
    pub(crate) fn equilibrate(
        &mut self,
        start: Pose,
        mode: &StrapMode,
        external: &Vec6,
        force_scale_n: f64,
    ) -> Equilibrium {
        let tol = self.tolerance(mode, force_scale_n);
        let work_end = self
            .work
            .saturating_add(MAX_FOUNDATION_EVALUATIONS_PER_SOLVE);
        self.last_converged = None;
        let (nc, ns) = (self.scene.cuffs.len(), self.scene.straps.len());
        let mut cur = Evaluation::with_capacity(nc, ns);
        let mut trial = Evaluation::with_capacity(nc, ns);
        let mut valley = Evaluation::with_capacity(nc, ns);
        let mut pose = start;
        let mut iterations = 0;
        // an accepted full step's trial evaluation (with its Jacobian) is the next iterate's
        let mut cached = false;
        loop {
            if !cached && !self.evaluate_into(&pose, mode, external, true, &mut cur) {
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
            }
            cached = false;
            let rs = self.reduced(&cur.residual);
            let norm = rs.amax();
            // a residual below what rounding the pose itself makes of it is converged: a stiff
            // contact (a thin, stiff liner: 10¹¹ N/m) turns the 1e-17 m a pose's coordinates
            // carry into 10⁻⁸ N summed over its cells
            let floor = POSE_ROUNDOFF_M * cur.jacobian.amax();
            if norm <= tol.max(floor) {
                self.last_converged = Some((pose, cur));
                return Equilibrium {
                    status: SolveStatus::Converged,
                    pose,
                    residual_n: norm,
                    iterations,
                };
            }
            let stopped = Equilibrium {
                status: SolveStatus::MaxIterations,
                pose,
                residual_n: norm,
                iterations,
            };
            if iterations >= MAX_NEWTON_ITERATIONS || self.work >= work_end {
                return stopped;
            }
            iterations += 1;
            let Some(dq) = self.newton_step(&cur.residual, &cur.jacobian, tol) else {
                return Equilibrium {
                    iterations,
                    ..stopped
                };
            };
            let dq = self.downhill(&cur.residual, dq);
            let m0 = 0.5 * rs.norm_squared();
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..MAX_LINE_SEARCH_HALVINGS {
                let trial_pose = Pose {
                    q: pose.q + dq * alpha,
                };
                // the full step is usually accepted: evaluate it with the Jacobian so the next
                // iteration need not evaluate the same pose again
                let full = alpha == 1.0;
                if self.evaluate_into(&trial_pose, mode, external, full, &mut trial) {
                    let target = (1.0 - ARMIJO_SLOPE * alpha) * m0;
                    if 0.5 * self.reduced(&trial.residual).norm_squared() <= target {
                        pose = trial_pose;
                        accepted = true;
                        if full {
                            std::mem::swap(&mut cur, &mut trial);
                            cached = true;
                        }
                        break;
                    }
                    // Second-order correction: a soft mode (the limb rolling in a
                    // non-conforming shell) follows a curved valley that a straight step
                    // leaves; Newton steps restricted to the stiff directions bring the trial
                    // point back onto the valley floor before the merit is judged.
                    if let Some((p2, m2)) =
                        self.onto_valley(trial_pose, mode, external, &mut valley)
                    {
                        if m2 <= target {
                            pose = p2;
                            accepted = true;
                            break;
                        }
                    }
                }
                if self.work >= work_end {
                    break;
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

    /// The capped Newton step, turned to go with the unbalanced force when it goes against it.
    ///
    /// A stable interface makes the Newton step go with the unbalanced force
    /// (`rᵀ Δq = −rᵀ J⁻¹ r > 0` for negative-definite `J`). A step against it means the
    /// linearisation has lost its stiffness (a limb touching nothing but a strap whose capstan
    /// pull weakens as the limb leaves): move with the force instead, towards the shells that
    /// will hold it.
    fn downhill(&self, r: &Vec6, mut dq: Vec6) -> Vec6 {
        if r.dot(&dq) < 0.0 {
            let along = self.basis * (self.basis.transpose() * r);
            if along.norm() > 0.0 {
                dq = along * (1.0 / along.norm());
            }
        }
        dq * self.cap(&dq)
    }

    /// Up to [`MAX_VALLEY_CORRECTIONS`] Newton corrections restricted to the stiff
    /// eigen-directions of the reduced Jacobian (eigenvalues above [`STIFF_EIGEN_SHARE`] of the
    /// largest); returns the corrected pose and its merit.
    fn onto_valley(
        &mut self,
        start: Pose,
        mode: &StrapMode,
        external: &Vec6,
        e: &mut Evaluation,
    ) -> Option<(Pose, f64)> {
        let mut pose = start;
        let mut merit = f64::INFINITY;
        for _ in 0..MAX_VALLEY_CORRECTIONS {
            if !self.evaluate_into(&pose, mode, external, true, e) {
                return None;
            }
            let b = &self.basis;
            let jr = b.transpose() * e.jacobian * b;
            let rr = b.transpose() * e.residual;
            merit = 0.5 * rr.component_mul(&self.scale).norm_squared();
            let step = match self.n_free {
                1 => valley_step!(1, jr, rr),
                2 => valley_step!(2, jr, rr),
                3 => valley_step!(3, jr, rr),
                4 => valley_step!(4, jr, rr),
                5 => valley_step!(5, jr, rr),
                6 => valley_step!(6, jr, rr),
                _ => ValleyStep::Done, // validation frees one to six DOFs
            };
            let dq = match step {
                ValleyStep::Done => break,
                ValleyStep::Singular => return None,
                ValleyStep::Step(d) => self.basis * d,
            };
            pose = Pose {
                q: pose.q + dq * self.cap(&dq),
            };
        }
        if !self.evaluate_into(&pose, mode, external, true, e) {
            return None;
        }
        let m = 0.5 * self.reduced(&e.residual).norm_squared();
        Some((pose, m.min(merit.max(m))))
    }

    /// Factor ≤ 1 that brings a pose step within the step cap.
    fn cap(&self, dq: &Vec6) -> f64 {
        let t_norm = Vec3::new(dq[0], dq[1], dq[2]).norm();
        let r_norm = Vec3::new(dq[3], dq[4], dq[5]).norm();
        (self.max_step_m / t_norm.max(TINY))
            .min(self.max_step_m / MOMENT_ARM_M / r_norm.max(TINY))
            .min(1.0)
    }

    /// The Newton step `Δq = B Δξ` with `Bᵀ J B Δξ = −Bᵀ r` on the determinate coordinates;
    /// `None` when even the SVD cannot solve it.
    fn newton_step(&self, r: &Vec6, j: &Mat6, tol: f64) -> Option<Vec6> {
        let b = &self.basis;
        let jr = b.transpose() * j * b;
        let rr = b.transpose() * r;
        let jmax = jr.amax().max(TINY);
        let mut idx = [0usize; 6];
        let mut n = 0;
        for i in 0..self.n_free {
            let stiff = jr.row(i).amax().max(jr.column(i).amax());
            if stiff > INDETERMINATE_STIFFNESS_SHARE * jmax || (rr[i] * self.scale[i]).abs() > tol {
                idx[n] = i;
                n += 1;
            }
        }
        if n == 0 {
            return Some(Vec6::zeros());
        }
        let mut a = Mat6::identity();
        let mut rhs = Vec6::zeros();
        for p in 0..n {
            rhs[p] = -rr[idx[p]];
            for q in 0..n {
                a[(p, q)] = jr[(idx[p], idx[q])];
            }
        }
        let x = match a
            .lu()
            .solve(&rhs)
            .filter(|x| x.iter().all(|v| v.is_finite()))
        {
            Some(x) => x,
            None => {
                // singular: the least-squares step (rare; the only allocation of the solve)
                let ad = DMatrix::from_fn(n, n, |p, q| a[(p, q)]);
                let bd = DVector::from_fn(n, |p, _| rhs[p]);
                let xd = ad.svd(true, true).solve(&bd, SVD_CUTOFF).ok()?;
                Vec6::from_fn(|p, _| if p < n { xd[p] } else { 0.0 })
            }
        };
        let mut xi = Vec6::zeros();
        for (p, &i) in idx[..n].iter().enumerate() {
            xi[i] = x[p];
        }
        Some(b * xi)
    }
}
