//! The result types of a gait sequence (no logic): one [`GaitStep`] per time step, the per-cycle
//! figures the thesis reports (angle-offset RMSE and range, ch. 3), the energy balance per
//! cycle, each sensor's sampled sequence and the damped coupling laws fitted to the sequence.

use crate::scene::Dof;
pub use crate::scene::GaitMemory;
use cuff_fit::{DampedModels, FitError};
use cuff_foundation::SolveStatus;
use cuff_geometry::math::{Vec3, Vec6};

/// One cuff at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitCuff {
    /// Peak contact pressure (Pa).
    pub peak_pa: f64,
    /// Mean pressure over the cells in contact (Pa).
    pub mean_active_pa: f64,
    /// Share of the foam surface in contact.
    pub active_fraction: f64,
    /// Centre of pressure `[arc, axial]` on the unrolled foam (m); `None` without contact.
    pub cop_m: Option<[f64; 2]>,
    /// Normal-force sum `Σ p A` (N).
    pub force_n: f64,
}

/// One strap at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitStrap {
    /// End tensions `[T_A, T_B]` (N).
    pub tension_n: [f64; 2],
    /// Band paid out at the fastener since the secured state (m, ≥ 0, never decreasing).
    pub payout_m: f64,
    /// The band's path length anchor to anchor (m).
    pub length_m: f64,
}

/// Energies since the secured state, summed to the end of a step (J).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GaitEnergy {
    /// Work of the applied loads (trapezoidal rule over the steps).
    pub work_j: f64,
    /// Work of the fastened bands' friction-held end-tension difference (see the module docs
    /// of `crate::gait::energy`).
    pub capstan_work_j: f64,
    /// The contact forces' direction term `W_n` (see `crate::gait::energy::ContactLedger`):
    /// what the foam took in beyond the work of the forces the rungs apply along its normal.
    pub direction_work_j: f64,
    /// Stored elastic energy (foam and tissue springs and Maxwell branches, shear springs,
    /// bands) minus the secured state's.
    pub stored_j: f64,
    /// Dissipated by foam–skin friction slip.
    pub friction_j: f64,
    /// Dissipated by band paying out at the fasteners.
    pub strap_j: f64,
    /// Dissipated in the layers' dashpots.
    pub viscous_j: f64,
}

impl GaitEnergy {
    /// Total dissipated.
    pub fn dissipated_j(&self) -> f64 {
        self.friction_j + self.strap_j + self.viscous_j
    }
    /// `W + W_capstan + W_n − ΔU − D`: zero up to the time discretisation.
    pub fn imbalance_j(&self) -> f64 {
        self.work_j + self.capstan_work_j + self.direction_work_j
            - self.stored_j
            - self.dissipated_j()
    }
}

/// One time step of the sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitStep {
    /// Time from the start of the sequence (s).
    pub time_s: f64,
    /// The gait cycle it belongs to (0-based).
    pub cycle: usize,
    /// The generalised force applied on the limb `[F; M]` about the segment origin.
    pub applied: Vec6,
    /// Along prescribed DOFs, the generalised force the exo supplies to hold the limb's pose
    /// there (zero elsewhere, and without a prescription).
    pub reaction: Vec6,
    /// How the step's pose equilibrium ended.
    pub status: SolveStatus,
    /// Its residual (N, moments over the reference arm).
    pub residual_n: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Limb translation relative to the shells, from the secured state (m).
    pub offset_m: Vec3,
    /// Limb rotation relative to the shells, from the secured state (rad); `y` is the sagittal
    /// (knee-angle) offset.
    pub rotation_rad: Vec3,
    /// Accumulated axial slide of the limb in its cuffs (m): cuff migration.
    pub migration_m: f64,
    /// Accumulated twist of the limb in its cuffs (rad).
    pub migration_rad: f64,
    /// Per cuff.
    pub cuffs: Vec<GaitCuff>,
    /// Per strap.
    pub straps: Vec<GaitStrap>,
    /// Energies since the secured state.
    pub energy: GaitEnergy,
}

/// One gait cycle's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitCycle {
    /// Cycle index (0-based).
    pub cycle: usize,
    /// RMS of the sagittal angle offset over the cycle (rad), the thesis' "quality of fit".
    pub angle_rmse_rad: f64,
    /// Max − min of the sagittal angle offset over the cycle (rad).
    pub angle_range_rad: f64,
    /// RMS of the in-plane limb–shell offset `|(x, y)|` over the cycle (m).
    pub offset_rmse_m: f64,
    /// Max − min of the anterior (x) offset over the cycle (m).
    pub offset_range_m: f64,
    /// Energies over this cycle alone (end minus start).
    pub energy: GaitEnergy,
    /// Sum of `|dW|` over the cycle's steps (J): the scale of the energy balance.
    pub gross_work_j: f64,
}

/// One sensor's sampled sequence: one frame per step, one value per sensel (kPa, `None` off
/// the foam).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSensor {
    /// Index into `scene.sensors`.
    pub sensor: usize,
    /// Frames, one per step.
    pub frames_kpa: Vec<Vec<Option<f64>>>,
}

/// The damped coupling laws fitted along one axis of the sequence at the point its forces act
/// at: the limb's displacement (or angle) there from the secured state, its backward-difference
/// velocity, and the interface's restoring force (or moment about that point), which in the
/// quasi-static sequence balances the applied load.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitAxisFit {
    /// The axis: `X` (anterior displacement at the load point, N) or `TiltY` (sagittal angle,
    /// N·m about the load point).
    pub axis: Dof,
    /// The fits (SI), or why they could not be made.
    pub models: Result<DampedModels, FitError>,
}

/// A whole gait sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitResult {
    /// Steps per second.
    pub rate_hz: f64,
    /// Cycles simulated.
    pub cycles: usize,
    /// Steps per cycle.
    pub steps_per_cycle: usize,
    /// The memories carried.
    pub memory: GaitMemory,
    /// Converged when every step converged; else the first failing step's status.
    pub status: SolveStatus,
    /// The first step that did not converge (the sequence stops there).
    pub failed_step: Option<usize>,
    /// Why it failed (`Display` gives the sentence).
    pub failure: Option<super::failure::GaitFailure>,
    /// The steps (up to the failure).
    pub steps: Vec<GaitStep>,
    /// Per complete cycle.
    pub cycle_stats: Vec<GaitCycle>,
    /// Per cuff: sample variance of the CoP `[arc, axial]` over the steps with contact (m²).
    pub cop_variance_m2: Vec<[f64; 2]>,
    /// Per sensor of the scene.
    pub sensors: Vec<GaitSensor>,
    /// What the sequence could not model as asked, in words (e.g. a viscous cuff on a rung
    /// other than Winkler).
    pub notes: Vec<String>,
    /// The damped coupling laws fitted to the sequence, per axis.
    pub fits: Vec<GaitAxisFit>,
    /// The limb segment's mass (kg) and inertia about the pivot (kg·m²) the exports map
    /// stiffness and damping with (MuJoCo's contact `solref`).
    pub segment: (f64, f64),
}
