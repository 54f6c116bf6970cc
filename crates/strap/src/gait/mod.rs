//! Gait sequences: the scene's load cycle applied step by step from the secured state, every
//! step starting from the last one's state — the foam–skin stick–slip state and accumulated
//! slip (`friction::solve_with_memory`), the band paid out at each hook-and-loop
//! fastener (module `fastener`), the layers' dashpots (a viscous Winkler bed,
//! [`cuff_foundation::ladder::winkler::viscous`]). Quasi-static: no limb inertia (the thesis'
//! bench loads are the exoskeleton's action, given as the cycle's forces and moments).
//!
//! One step at time `t_{n+1} = (n+1)/rate`:
//!
//! 1. every viscous bed takes the step's law (`Δt` and its dashpots' state);
//! 2. the pose equilibrium under the cycle's load at `t_{n+1}`, from the last pose, with every
//!    band's pre-tension lowered by what it has paid out (Newton, as a load case);
//! 3. the step's pressures are read out (per cuff peak, mean, active area, CoP; sensors);
//! 4. the tangential load `(F_z, M_z)` goes to the stick–slip solve, from the last slide and
//!    twist and every cell's accumulated slip (or afresh with `friction_memory: false`);
//! 5. the dashpots advance (backward Euler) and each fastener pays out above its holding force
//!    (applied from the next step on);
//! 6. the energy ledger (module `energy`) adds the step's work, the stored energy and the losses.
//!
//! After the last step, the thesis' ch. 7 coupling laws with damping ([`cuff_fit::damped`]) are
//! fitted to the sequence along its sagittal axes (anterior offset, sagittal angle).
//!
//! The secured state is taken relaxed (the securing-in lasts longer than the dashpots'
//! relaxation times), nothing slipped and nothing paid out. A step whose equilibrium does not
//! converge, or whose tangential load friction cannot carry (the limb would slide out of its
//! cuffs), ends the sequence with its status and why.
//!
//! Viscous branches act on cuffs on the Winkler rung and on floating clamps (the viscous bed is
//! a Winkler one); a cuff on another rung is solved elastically and the result says so.

pub(crate) mod energy;
pub mod failure;
pub(crate) mod fastener;
pub mod result;
mod run;
pub(crate) mod stats;

pub use failure::{GaitFailure, PaidOut};
pub use result::{
    GaitAxisFit, GaitCuff, GaitCycle, GaitEnergy, GaitMemory, GaitResult, GaitSensor, GaitStep,
    GaitStrap,
};
pub(crate) use run::simulate;

/// A sensor's sequence as a pressure sequence (frame times the steps'), for a Tekscan recording
/// or the ch. 4 metrics; `Err` when its frames do not fit its grid (a sensor off its cuff's
/// foam leaves empty frames).
pub fn sensor_sequence(
    scene: &crate::scene::Scene,
    g: &GaitResult,
    s: &GaitSensor,
) -> Result<cuff_sensors::map_metrics::PressureSequence, cuff_sensors::SensorsError> {
    let frames = s
        .frames_kpa
        .iter()
        .zip(&g.steps)
        .map(|(f, step)| cuff_sensors::map_metrics::PressureFrame {
            time_s: Some(step.time_s),
            values_kpa: f.clone(),
        })
        .collect();
    cuff_sensors::map_metrics::PressureSequence::new(
        scene.sensors[s.sensor].placement.sensor_grid(),
        frames,
    )
}
