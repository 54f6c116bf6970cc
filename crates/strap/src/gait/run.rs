//! The time loop of a gait sequence (see the parent module for the steps).

use super::energy::{band_energy, cuff_energy, trapezoid, ContactLedger};
use super::failure::{GaitFailure, PaidOut};
use super::fastener::payout;
use super::result::{
    GaitAxisFit, GaitCuff, GaitEnergy, GaitResult, GaitSensor, GaitStep, GaitStrap,
};
use super::stats;
use crate::equilibrium::{Evaluator, StrapMode, MOMENT_ARM_M};
use crate::friction::{self, FrictionMemory, FrictionPatch};
use crate::load_cases::shear_stiffness;
use crate::readout::CAPILLARY_PA;
use crate::scene::Dof;
use crate::scene::{GaitSpec, Scene};
use crate::solution::Solution;
use cuff_fit::{fit_damped, DampedSample};
use cuff_foundation::ladder::winkler::spring_law::SpringLaw;
use cuff_foundation::ladder::winkler::viscous::{ViscousBed, ViscousLayer};
use cuff_foundation::pressure_field::field_metrics;
use cuff_foundation::{Model, SolveStatus};
use cuff_geometry::math::{Vec3, Vec6};
use cuff_geometry::pose::Pose;
use cuff_sensors::sensor_sampling::SensorFootprint;

/// The damped coupling laws along the sequence's sagittal axes at the point `p` its forces act
/// at: the anterior displacement there, `u_x = t_x + θ_y p_z − θ_z p_y`, under the anterior force,
/// and the sagittal angle `θ_y` under the moment about `p`, `M_y − (p × F)_y` (restoring =
/// −applied, which the quasi-static interface balances).
fn fits(steps: &[GaitStep], rate_hz: f64, p: &Vec3) -> Vec<GaitAxisFit> {
    let series = |value: &dyn Fn(&GaitStep) -> f64, load: &dyn Fn(&GaitStep) -> f64| {
        let mut prev = 0.0;
        steps
            .iter()
            .map(|s| {
                let x = value(s);
                let v = (x - prev) * rate_hz;
                prev = x;
                DampedSample {
                    time_s: s.time_s,
                    displacement: x,
                    velocity: v,
                    force: -load(s),
                }
            })
            .collect::<Vec<_>>()
    };
    let u_x = |s: &GaitStep| s.offset_m.x + s.rotation_rad.y * p.z - s.rotation_rad.z * p.y;
    let m_p = |s: &GaitStep| {
        let w = s.applied + s.reaction;
        let f = Vec3::new(w[0], w[1], w[2]);
        w[4] - p.cross(&f).y
    };
    vec![
        GaitAxisFit {
            axis: Dof::X,
            models: fit_damped(&series(&u_x, &|s| s.applied[0] + s.reaction[0]), false),
        },
        GaitAxisFit {
            axis: Dof::TiltY,
            models: fit_damped(&series(&|s| s.rotation_rad.y, &m_p), true),
        },
    ]
}

/// What the ledger's trapezoids need of the last step.
struct Previous {
    /// The generalised force on the limb: applied plus the exo's reaction.
    load: Vec6,
    /// The limb's pose with the friction solve's slide and twist in its slots.
    q: Vec6,
    /// Per strap: its friction-held load and the pose of the body it loads.
    capstan: Vec<(Vec6, Vec6)>,
}

/// Everything a sequence carries from step to step.
struct Run<'s> {
    spec: &'s GaitSpec,
    /// Secured bands `(T_A⁰, T_B⁰, L₀)` per strap.
    bands0: Vec<(f64, f64, f64)>,
    /// Paid out per strap (m).
    payout_m: Vec<f64>,
    /// Per strap `EA / L₀` (N/m).
    k_n_per_m: Vec<f64>,
    pose: Pose,
    /// The pose of the step before (the predictor's second point).
    previous_pose: Pose,
    secured: Pose,
    friction: FrictionMemory,
    /// The last step's state, for the trapezoids.
    last: Previous,
    energy: GaitEnergy,
    stored0: f64,
    strap_force_n: f64,
    areas: Vec<Vec<f64>>,
    footprints: Vec<Option<SensorFootprint>>,
    steps: Vec<GaitStep>,
    sensors: Vec<GaitSensor>,
    notes: Vec<String>,
    contact: Option<ContactLedger>,
}

/// Simulate the scene's gait from the secured state `sol` (`None` when the scene has none). A
/// cycle that prescribes DOFs runs on the scene with those DOFs held (an evaluator of its own,
/// its cuffs on the rungs the securing-in chose).
pub(crate) fn simulate(
    scene: &Scene,
    ev: &mut Evaluator,
    sol: &Solution,
    progress: &dyn Fn(usize, usize),
) -> Option<GaitResult> {
    let spec = scene.gait.as_ref()?;
    if !spec.prescribes() {
        return Some(run_on(scene, ev, sol, (spec, progress)));
    }
    let mut held = scene.clone();
    for (free, &p) in held.free.iter_mut().zip(&spec.prescribed) {
        *free &= !p;
    }
    let mut hev = Evaluator::new(&held);
    for (ci, choice) in ev.models.iter().enumerate() {
        if choice.model == Model::Winkler {
            continue;
        }
        if let Err(e) = hev.set_model(ci, choice.clone(), &sol.pose) {
            let mut run = Run::new(&held, &mut hev, sol, spec);
            run.notes.push(e.to_string());
            return Some(run.finish(&held, Some((0, GaitFailure::Rung(e)))));
        }
    }
    hev.clamps = ev.clamps.clone();
    Some(run_on(&held, &mut hev, sol, (spec, progress)))
}

/// The time loop on `scene` (the scene, or its held copy).
fn run_on(
    scene: &Scene,
    ev: &mut Evaluator,
    sol: &Solution,
    (spec, progress): (&GaitSpec, &dyn Fn(usize, usize)),
) -> GaitResult {
    let mut run = Run::new(scene, ev, sol, spec);
    let mut failure = None;
    for n in 1..=spec.steps() {
        progress(n, spec.steps());
        if let Err(f) = run.step(scene, ev, n) {
            failure = Some((n - 1, f));
            break;
        }
    }
    run.finish(scene, failure)
}

impl<'s> Run<'s> {
    fn new(scene: &Scene, ev: &mut Evaluator, sol: &Solution, spec: &'s GaitSpec) -> Self {
        let mut notes = Vec::new();
        for (ci, cuff) in scene.cuffs.iter().enumerate() {
            let winkler = ev.models[ci].model == Model::Winkler || cuff.is_floating();
            let linear = matches!(cuff.spring, SpringLaw::Linear { .. });
            if winkler && linear {
                let layers: Vec<ViscousLayer> = match (&cuff.viscous, spec.memory.viscosity) {
                    (Some(v), true) => v.clone(),
                    _ => cuff
                        .foam
                        .iter()
                        .chain(scene.tissue.iter())
                        .map(|&layer| ViscousLayer {
                            layer,
                            viscosity: None,
                        })
                        .collect(),
                };
                ev.beds[ci] = Some(ViscousBed::relaxed(&layers, &sol.cuffs[ci].pressures_pa));
            } else if let (Model::SoftTissue, Some(v), true) =
                (ev.models[ci].model, &cuff.viscous, spec.memory.viscosity)
            {
                // the foam's viscous stack in series with the tissue (the rung's foam modulus
                // becomes the step's `k̂`, its overlap less the unrecovered compression)
                ev.beds[ci] = Some(ViscousBed::relaxed(v, &sol.cuffs[ci].pressures_pa));
            } else if cuff.viscous.is_some() && spec.memory.viscosity {
                notes.push(format!(
                    "cuff {:?} is on the {:?} rung: its layers' viscous branches are not applied (the viscous bed is a Winkler one)",
                    cuff.name, ev.models[ci].model
                ));
            }
        }
        let areas: Vec<Vec<f64>> = ev
            .grids
            .iter()
            .map(|g| g.cells.iter().map(|c| c.area_m2).collect())
            .collect();
        let footprints = scene
            .sensors
            .iter()
            .map(|s| SensorFootprint::new(&s.placement, &ev.grids[s.cuff]).ok())
            .collect();
        let bands0 = match sol.bands() {
            StrapMode::Fastened(b) => b,
            StrapMode::Ramp(_) => Vec::new(),
        };
        let k_n_per_m = scene
            .straps
            .iter()
            .zip(&bands0)
            .map(|(s, b)| s.axial_stiffness_n / b.2)
            .collect();
        let mut run = Run {
            spec,
            k_n_per_m,
            payout_m: vec![0.0; bands0.len()],
            bands0,
            pose: sol.pose,
            previous_pose: sol.pose,
            secured: sol.pose,
            friction: FrictionMemory::new(
                &ev.grids.iter().map(|g| g.cells.len()).collect::<Vec<_>>(),
            ),
            last: Previous {
                load: Vec6::zeros(),
                q: sol.pose.q,
                capstan: Vec::new(),
            },
            energy: GaitEnergy::default(),
            stored0: 0.0,
            strap_force_n: sol.straps.iter().map(|s| s.force_n.norm()).sum(),
            areas,
            footprints,
            steps: Vec::with_capacity(spec.steps()),
            sensors: (0..scene.sensors.len())
                .map(|sensor| GaitSensor {
                    sensor,
                    frames_kpa: Vec::with_capacity(spec.steps()),
                })
                .collect(),
            notes,
            contact: None,
        };
        // the secured state: the equilibrium at no load, its stored energy the reference
        if let Some(e) = ev.evaluate(&sol.pose, &run.bands(), &Vec6::zeros()) {
            run.last.capstan = run.capstan(scene, ev, &e.straps);
            run.stored0 = run.stored(scene, ev, &e.straps, 0.0);
            run.contact = Some(ContactLedger::new(ev, &sol.pose, &e.cuff_wrenches));
        }
        run
    }

    /// The bands with their pay-outs: the pre-tension lowered by `EA s / L₀`.
    fn bands(&self) -> StrapMode {
        StrapMode::Fastened(
            self.bands0
                .iter()
                .zip(&self.payout_m)
                .zip(&self.k_n_per_m)
                .map(|((&(ta, tb, l0), &s), &k)| (ta - k * s, tb - k * s, l0))
                .collect(),
        )
    }

    /// Per strap: its friction-held load and the pose of the body it loads (the limb's `q`, or
    /// a clamp's in-plane offset).
    fn capstan(
        &self,
        scene: &Scene,
        ev: &Evaluator,
        loads: &[crate::routing::StrapLoad],
    ) -> Vec<(Vec6, Vec6)> {
        scene
            .straps
            .iter()
            .zip(loads)
            .map(|(s, l)| {
                let x = match s.clamp {
                    Some(ci) => {
                        let d = ev.clamps[ci].offset_m;
                        Vec6::new(d.x, d.y, 0.0, 0.0, 0.0, 0.0)
                    }
                    None => self.pose.q,
                };
                (l.capstan, x)
            })
            .collect()
    }

    /// Stored energy at the evaluator's state, with the shear springs' `shear_j` (J).
    fn stored(
        &self,
        scene: &Scene,
        ev: &Evaluator,
        loads: &[crate::routing::StrapLoad],
        shear_j: f64,
    ) -> f64 {
        let foam: f64 = (0..scene.cuffs.len())
            .map(|ci| cuff_energy(ev, ci, &self.areas[ci]))
            .sum();
        let bands: f64 = scene
            .straps
            .iter()
            .enumerate()
            .zip(loads)
            .map(|((j, s), l)| band_energy(s, self.bands0[j], self.payout_m[j], l.length_m))
            .sum();
        foam + bands + shear_j
    }

    /// One step (see the parent module); `Err((status, why))` ends the sequence.
    fn step(&mut self, scene: &Scene, ev: &mut Evaluator, n: usize) -> Result<(), GaitFailure> {
        let dt = 1.0 / self.spec.rate_hz;
        let t = n as f64 * dt;
        let applied = self.spec.wrench_at(t);
        for bed in ev.beds.iter_mut().flatten() {
            bed.begin_step(dt);
        }
        let mode = self.bands();
        let target = self.spec.pose_at(t);
        // where an evaluation is a contact solve (a cuff above the Winkler rung), Newton starts
        // from the linear predictor `q_n + (q_n − q_{n−1})` on the free DOFs: the cycle is
        // smooth at its rate, so it reaches the same tolerance in about half the iterations
        // (1.1 against 2.0 per step on the soft shank); Winkler-only scenes start from `q_n`
        let mut start = self.pose;
        if ev.models.iter().any(|c| c.model != Model::Winkler) {
            for i in 0..6 {
                if scene.free[i] && !self.spec.prescribed[i] {
                    start.q[i] += self.pose.q[i] - self.previous_pose.q[i];
                }
            }
        }
        for (i, &p) in self.spec.prescribed.iter().enumerate() {
            if p {
                start.q[i] = self.secured.q[i] + target[i];
            }
        }
        let f = Vec3::new(applied[0], applied[1], applied[2]);
        let m = Vec3::new(applied[3], applied[4], applied[5]);
        let scale = self.strap_force_n + f.norm() + m.norm() / MOMENT_ARM_M;
        let eq = ev.equilibrate(start, &mode, &applied, scale);
        if eq.status != SolveStatus::Converged {
            return Err(self.failure(scene, ev, &eq, n, t));
        }
        let e = match ev.last_converged.take() {
            Some((pose, e)) if pose == eq.pose => e,
            _ => ev
                .evaluate(&eq.pose, &mode, &applied)
                .ok_or(GaitFailure::Unevaluable { step: n })?,
        };
        self.previous_pose = self.pose;
        self.pose = eq.pose;
        // along a prescribed DOF the exo supplies what the limb's balance lacks
        let reaction = Vec6::from_fn(|i, _| {
            if self.spec.prescribed[i] {
                -e.residual[i]
            } else {
                0.0
            }
        });
        let load = applied + reaction;
        let cuffs = self.read_cuffs(scene, ev);
        self.sample_sensors(scene, ev);
        let (slide, shear_j) = self.tangential(scene, ev, (applied[2], applied[5]), n)?;
        for (ci, bed) in ev.beds.iter_mut().enumerate() {
            if let Some(bed) = bed {
                self.energy.viscous_j += bed.commit(&ev.pressures[ci], &self.areas[ci]);
            }
        }
        let straps = self.pay_out(scene, &e.straps, dt);
        // the ledger: the limb's pose with the friction solve's slide and twist in its slots
        let mut q = self.pose.q;
        q[2] += slide.0;
        q[5] += slide.1;
        self.energy.work_j += trapezoid(&self.last.load, &load, &self.last.q, &q);
        let capstan = self.capstan(scene, ev, &e.straps);
        for ((c0, y0), (c1, y1)) in self.last.capstan.iter().zip(&capstan) {
            self.energy.capstan_work_j += trapezoid(c0, c1, y0, y1);
        }
        self.last = Previous { load, q, capstan };
        if let Some(c) = self.contact.as_mut() {
            self.energy.direction_work_j += c.step(ev, &self.pose, &e.cuff_wrenches, &self.areas);
        }
        self.energy.stored_j = self.stored(scene, ev, &e.straps, shear_j) - self.stored0;
        let off = self.pose.translation() - self.secured.translation();
        self.steps.push(GaitStep {
            time_s: t,
            cycle: (n - 1) / self.spec.steps_per_cycle,
            applied,
            reaction,
            status: eq.status,
            residual_n: eq.residual_n,
            iterations: eq.iterations,
            offset_m: Vec3::new(off.x, off.y, slide.0),
            rotation_rad: {
                let r = self.pose.rotation() - self.secured.rotation();
                Vec3::new(r.x, r.y, slide.1)
            },
            migration_m: slide.0,
            migration_rad: slide.1,
            cuffs,
            straps,
            energy: self.energy,
        });
        Ok(())
    }

    /// Why step `n` (at `t` s) ended the sequence: the contact failure, or the equilibrium's
    /// status and residual, with what the fasteners had paid out.
    fn failure(
        &self,
        scene: &Scene,
        ev: &Evaluator,
        eq: &crate::equilibrium::Equilibrium,
        n: usize,
        t: f64,
    ) -> GaitFailure {
        GaitFailure::Equilibrium {
            step: n,
            time_s: t,
            status: eq.status,
            residual_n: eq.residual_n,
            contact: ev.contact_failure.clone(),
            paid_out: scene
                .straps
                .iter()
                .zip(&self.payout_m)
                .filter(|(_, &s)| s > 0.0)
                .map(|(st, &s)| PaidOut {
                    strap: st.name.clone(),
                    payout_m: s,
                })
                .collect(),
        }
    }

    /// Per cuff: the step's pressure-map figures.
    fn read_cuffs(&self, scene: &Scene, ev: &Evaluator) -> Vec<GaitCuff> {
        (0..scene.cuffs.len())
            .map(|ci| {
                let m = field_metrics(&ev.grids[ci], &ev.pressures[ci], CAPILLARY_PA);
                GaitCuff {
                    peak_pa: m.peak_pa,
                    mean_active_pa: m.mean_active_pa,
                    active_fraction: m.active_area_fraction,
                    cop_m: m.cop_m,
                    force_n: m.normal_force_sum_n,
                }
            })
            .collect()
    }

    /// Every sensor's frame at the step (an empty frame when it lies off its cuff's foam).
    fn sample_sensors(&mut self, scene: &Scene, ev: &Evaluator) {
        for (s, out) in scene.sensors.iter().zip(self.sensors.iter_mut()) {
            let frame = self.footprints[out.sensor]
                .as_ref()
                .and_then(|fp| fp.sample_kpa(&ev.pressures[s.cuff]).ok())
                .unwrap_or_default();
            out.frames_kpa.push(frame);
        }
    }

    /// The tangential solve: `((w, θ), shear energy)`, with memory or afresh.
    fn tangential(
        &mut self,
        scene: &Scene,
        ev: &Evaluator,
        load: (f64, f64),
        n: usize,
    ) -> Result<((f64, f64), f64), GaitFailure> {
        let patches: Vec<FrictionPatch> = (0..scene.cuffs.len())
            .map(|ci| FrictionPatch {
                grid: &ev.grids[ci],
                pressures_pa: &ev.pressures[ci],
                k_t_pa_per_m: shear_stiffness(scene, ci),
            })
            .collect();
        let (holds, slide, stored) = if self.spec.memory.friction {
            let m = friction::solve_with_memory(
                &patches,
                scene.skin_friction,
                load,
                &mut self.friction,
            );
            self.energy.friction_j += m.dissipated_j;
            (
                m.result.holds,
                (m.result.axial_slide_m, m.result.twist_rad),
                m.stored_j,
            )
        } else {
            let r = friction::solve(&patches, scene.skin_friction, load.0, load.1);
            (r.holds, (r.axial_slide_m, r.twist_rad), 0.0)
        };
        if !holds {
            return Err(GaitFailure::Slides {
                step: n,
                force_n: load.0,
                moment_nm: load.1,
            });
        }
        Ok((slide, stored))
    }

    /// Each fastener's pay-out over the step (applied from the next step on); the straps' state.
    fn pay_out(
        &mut self,
        scene: &Scene,
        loads: &[crate::routing::StrapLoad],
        dt: f64,
    ) -> Vec<GaitStrap> {
        scene
            .straps
            .iter()
            .enumerate()
            .zip(loads)
            .map(|((j, s), l)| {
                if let (Some(f), true) = (&s.fastener, self.spec.memory.strap_slip) {
                    let t = l.end_tensions_n[0].max(l.end_tensions_n[1]);
                    let (ds, t_after) = payout(f, t, self.k_n_per_m[j], dt);
                    self.payout_m[j] += ds;
                    // what the band's energy (its mean tension's) falls by at the pose, by the
                    // trapezoidal rule as the work; the pulled end's higher tension is the
                    // strap–skin friction's share (see `energy`)
                    let mean = 0.5 * (l.end_tensions_n[0] + l.end_tensions_n[1]);
                    self.energy.strap_j += (mean - 0.5 * (t - t_after)) * ds;
                }
                GaitStrap {
                    tension_n: l.end_tensions_n,
                    payout_m: self.payout_m[j],
                    length_m: l.length_m,
                }
            })
            .collect()
    }

    /// The result, with the per-cycle figures.
    fn finish(self, scene: &Scene, failure: Option<(usize, GaitFailure)>) -> GaitResult {
        let (status, failed_step, why) = match failure {
            Some((n, f)) => (f.status(), Some(n), Some(f)),
            None => (SolveStatus::Converged, None, None),
        };
        GaitResult {
            rate_hz: self.spec.rate_hz,
            cycles: self.spec.cycles,
            steps_per_cycle: self.spec.steps_per_cycle,
            memory: self.spec.memory,
            status,
            failed_step,
            failure: why,
            cycle_stats: stats::cycles(&self.steps, self.spec.steps_per_cycle),
            cop_variance_m2: stats::cop_variance(&self.steps, scene.cuffs.len()),
            fits: fits(&self.steps, self.spec.rate_hz, &self.spec.point_m),
            steps: self.steps,
            sensors: self.sensors,
            notes: self.notes,
            segment: (self.spec.segment_mass_kg, self.spec.segment_inertia_kg_m2),
        }
    }
}
