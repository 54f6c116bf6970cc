//! The result types of a scene solve: what [`crate::solve::solve`] returns, and nothing that
//! computes them (accessors only). Every choice is an enum here — the rung per cuff a
//! [`ModelChoice`] (the rung and its typed reason), a spring curve's axis a [`Dof`], every status
//! a [`SolveStatus`] — and strings appear only as names.

use crate::equilibrium::StrapMode;
use crate::friction::FrictionResult;
use crate::scene::Dof;
use cuff_fit::{FitError, PerfectlyCoupled, SpringModels};
use cuff_foundation::limits::MapLimits;
use cuff_foundation::pressure_field::FieldMetrics;
use cuff_foundation::{ModelChoice, SolveStatus};
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Vec2, Vec3, Vec6};
use cuff_geometry::pose::{Pose, DOF_NAMES};

/// The pose DOFs in the order of the pose vector `q` (`Dof::index` is the position).
pub(crate) const DOFS: [Dof; 6] = [Dof::X, Dof::Y, Dof::Z, Dof::TiltX, Dof::TiltY, Dof::TwistZ];

/// The name of a DOF as the outputs write it: `x`, `y`, `z`, `tilt_x`, `tilt_y`, `twist_z`.
pub fn dof_name(d: Dof) -> &'static str {
    DOF_NAMES[d.index()]
}

/// Whether a DOF is a rotation (rad) rather than a translation (m).
pub(crate) fn dof_is_rotation(d: Dof) -> bool {
    d.index() >= 3
}

/// One tension step of the ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct RampStep {
    /// The share of every strap's tension pulled at this step, `k / n`.
    pub tension_fraction: f64,
    /// The equilibrium pose at this step.
    pub pose: Pose,
    /// Max-norm of the scaled free residual at the step (N).
    pub residual_n: f64,
    /// Newton iterations of the step.
    pub iterations: usize,
    /// Per strap: end tensions `[T_A, T_B]` (N).
    pub strap_tensions_n: Vec<[f64; 2]>,
    /// Per cuff: peak pressure (Pa).
    pub cuff_peak_pa: Vec<f64>,
    /// Per cuff: normal-force sum `Σ p A` (N).
    pub cuff_force_n: Vec<f64>,
    /// Per cuff: active area fraction.
    pub cuff_active_fraction: Vec<f64>,
}

/// One cuff's result.
#[derive(Debug, Clone, PartialEq)]
pub struct CuffResult {
    /// The cuff's name in the scene.
    pub name: String,
    /// Its cell grid (with the edge flare applied).
    pub grid: CellGrid,
    /// Contact pressure per cell (Pa).
    pub pressures_pa: Vec<f64>,
    /// The pressure map's metrics.
    pub metrics: FieldMetrics,
    /// The map against the injury and comfort limits (area above each, worst margin), the
    /// deep-tissue-injury threshold at the scene's wear time.
    pub limits: MapLimits,
    /// Generalised force of this cuff's foam on the limb.
    pub wrench: Vec6,
    /// Winkler modulus used (Pa/m).
    pub k_pa_per_m: f64,
    /// Largest overlap (foam + tissue compression) over the cells (m).
    pub max_overlap_m: f64,
    /// Largest compression over the layer stack thickness (dimensionless).
    pub max_strain: f64,
    /// For a floating clamp shell: its in-plane offset from the mounted position (m).
    pub clamp_offset_m: Option<Vec2>,
    /// On the soft-tissue rung, the secured state's deep-tissue answers (`None` otherwise, and
    /// for load cases).
    pub deep_tissue: Option<DeepTissueResult>,
}

/// The tissue's own answers under a cuff on the soft-tissue rung, at the cuff's mid-plane
/// (limb frame, m and Pa).
#[derive(Debug, Clone, PartialEq)]
pub struct DeepTissueResult {
    /// Largest compressive normal stress on a bone's surface \[Pa\].
    pub bone_pressure_pa: f64,
    /// The bone it is on.
    pub bone: String,
    /// Where (x, y, z) \[m\].
    pub bone_pressure_at_m: Vec3,
    /// Largest compressive principal strain in the tissue (positive). No strain threshold is
    /// cited in this repository: it is reported without a pass/fail band (`docs/limits.md`).
    pub max_compressive_strain: f64,
    /// Where (x, y, z) \[m\].
    pub strain_at_m: Vec3,
}

/// One strap's result.
#[derive(Debug, Clone, PartialEq)]
pub struct StrapResult {
    /// The strap's name in the scene.
    pub name: String,
    /// Tension at the pulled end (N).
    pub tension_n: f64,
    /// End tensions `[T_A, T_B]` (N).
    pub end_tensions_n: [f64; 2],
    /// Net force `T_A t_A + T_B t_B` (N).
    pub force_n: Vec3,
    /// Generalised force on the limb (zero over a clamp, whose foam carries it).
    pub wrench: Vec6,
    /// Turning angle over the limb or clamp (rad).
    pub wrap_angle_rad: f64,
    /// Path length anchor to anchor (m).
    pub length_m: f64,
    /// Skin pressure under the strap (or its pad) `T_max / (w R)` (Pa); 0 for a strap over a
    /// clamp shell, which does not touch the skin.
    pub skin_pressure_pa: f64,
    /// The floating clamp shell the strap closes over (its cuff's name); `force_n` then acts on
    /// the clamp, not the limb.
    pub clamp: Option<String>,
    /// Over a clamp: whether a straight leg from an anchor to the clamp passes through the limb's
    /// outline, i.e. the strap would press on the skin there, which the model leaves out.
    pub leg_on_skin: bool,
}

/// One cuff under one load case.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCaseCuff {
    /// The cuff's state under the load.
    pub result: CuffResult,
    /// CoP shift from the secured state `[arc, axial]` (m); `None` when either has no contact.
    pub cop_shift_m: Option<[f64; 2]>,
    /// The cuff lost contact entirely.
    pub separated: bool,
    /// Share of its friction capacity the cuff uses, `Σ A |τ| / (μ Σ A p)`.
    pub friction_utilisation: f64,
    /// Area fraction of the contact at the slip limit.
    pub slip_area_fraction: f64,
    /// Friction cannot hold the tangential load: the cuff migrates.
    pub slipped: bool,
}

/// One load case's result.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCaseResult {
    /// The load case's name in the scene.
    pub name: String,
    /// How the pose equilibrium under the load ended.
    pub status: SolveStatus,
    /// Max-norm of the scaled free residual (N).
    pub residual_n: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// The loaded pose.
    pub pose: Pose,
    /// Limb displacement relative to the secured state (m).
    pub displacement_m: Vec3,
    /// Limb rotation relative to the secured state (rad).
    pub rotation_rad: Vec3,
    /// Per cuff.
    pub cuffs: Vec<LoadCaseCuff>,
    /// End tensions per strap `[T_A, T_B]` (N).
    pub strap_tensions_n: Vec<[f64; 2]>,
    /// The tangential (stick–slip) solve.
    pub friction: FrictionResult,
    /// The generalised force applied.
    pub applied: Vec6,
}

/// A load case whose limb could not be evaluated where its pose solve ended (a strap anchor
/// inside the limb, a contact solve that failed): no forces or maps to report, only why.
#[derive(Debug, Clone, PartialEq)]
pub struct UnsolvedLoadCase {
    /// The load case's name in the scene.
    pub name: String,
    /// How its pose solve ended (`StrapUnroutable`, `ContactFailed`, …).
    pub status: SolveStatus,
    /// The contact or clamp failure behind a `ContactFailed`.
    pub contact_failure: Option<crate::error::ContactFailure>,
}

/// Across-load-case variability of one cuff (thesis ch. 4 metrics over load cases).
#[derive(Debug, Clone, PartialEq)]
pub struct Variability {
    /// Sample variance of the CoP `[arc, axial]` over the load cases where the cuff has contact (m²).
    pub cop_variance_m2: [f64; 2],
    /// Sample variance of the active-area fraction over all load cases.
    pub active_area_variance: f64,
}

/// One point of a spring curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// Displacement from the secured state (m, or rad).
    pub displacement: f64,
    /// Restoring force (N, or N·m).
    pub force: f64,
    /// Tangent stiffness (N/m, or N·m/rad).
    pub stiffness: f64,
    /// Per cuff: normal-force sum (N).
    pub cuff_force_n: Vec<f64>,
    /// Per strap: larger end tension (N).
    pub strap_tension_n: Vec<f64>,
}

/// A displacement sweep along one free coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringCurve {
    /// The free DOF swept.
    pub axis: Dof,
    /// The sweep's points, in increasing displacement.
    pub points: Vec<CurvePoint>,
    /// Smallest positive / largest negative displacement at which a cuff has lost all contact.
    pub cuff_separation: [Option<f64>; 2],
    /// Smallest positive / largest negative displacement at which a strap has gone slack.
    pub strap_slack: [Option<f64>; 2],
}

impl SpringCurve {
    /// Whether the axis is a rotation (displacements in rad, forces in N·m).
    pub fn rotational(&self) -> bool {
        dof_is_rotation(self.axis)
    }
    /// The axis as the outputs name it (see [`dof_name`]).
    pub fn axis_name(&self) -> &'static str {
        dof_name(self.axis)
    }
}

/// The perfectly coupled (rigid) model under one load case's force along a curve's axis.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidComparison {
    /// The load case's name.
    pub load_case: String,
    /// The comparison of the rigid model with the fitted precompression model.
    pub comparison: PerfectlyCoupled,
}

/// The baseline spring models fitted to one translational spring curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringModelFit {
    /// The curve's axis.
    pub axis: Dof,
    /// The fits (SI), or why they could not be made.
    pub models: Result<SpringModels, FitError>,
    /// Per load case with a force along the axis: the perfectly coupled model under it (empty
    /// when the fit failed).
    pub perfectly_coupled: Vec<RigidComparison>,
}

/// Everything the scene asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// How the securing-in ended.
    pub status: SolveStatus,
    /// False when nothing holds the limb (no tension, or no contact force).
    pub held: bool,
    /// Max-norm of the free generalised-force residual, moments over the reference arm (N).
    pub residual_n: f64,
    /// Newton iterations summed over the ramp.
    pub iterations: usize,
    /// Unit pull direction used for placement (in-plane).
    pub pull_dir: Vec2,
    /// First-contact translation from the nominal pose (m).
    pub placement_m: Vec3,
    /// Overlap already present at placement when the limb could not be backed out (m).
    pub initial_overlap_m: f64,
    /// Secured pose.
    pub pose: Pose,
    /// Per cuff, at the secured pose.
    pub cuffs: Vec<CuffResult>,
    /// Per strap, at the secured pose (empty when a strap could not be routed).
    pub straps: Vec<StrapResult>,
    /// The tension ramp, one entry per step solved.
    pub history: Vec<RampStep>,
    /// The scene's load cases, solved from the secured state.
    pub load_cases: Vec<LoadCaseResult>,
    /// The scene's load cases that could not be evaluated at all (not in `load_cases`).
    pub unsolved_load_cases: Vec<UnsolvedLoadCase>,
    /// Per cuff, across the load cases (empty without load cases).
    pub variability: Vec<Variability>,
    /// The scene's spring curves.
    pub spring_curves: Vec<SpringCurve>,
    /// Per translational spring curve: the baseline models fitted to it.
    pub spring_models: Vec<SpringModelFit>,
    /// Per cuff: the foundation rung used and why.
    pub models: Vec<ModelChoice>,
    /// Why a ladder contact solve failed, when the status says so.
    pub contact_failure: Option<crate::error::ContactFailure>,
    /// The scene's gait sequence, when it has one and the securing-in converged.
    pub gait: Option<crate::gait::GaitResult>,
}

impl CuffResult {
    /// The largest pressure on the cuff's trim line (its outer ring of cells,
    /// [`cuff_geometry::cuff_grid::CellGrid::on_trim_line`]) \[Pa\]; equal to the map's peak when
    /// the peak is on an edge.
    pub fn trim_line_peak_pa(&self) -> f64 {
        self.pressures_pa
            .iter()
            .enumerate()
            .filter(|&(k, _)| self.grid.on_trim_line(k))
            .map(|(_, &p)| p)
            .fold(0.0, f64::max)
    }
}

impl DeepTissueResult {
    /// The bone-surface pressure's margin to the deep-tissue-injury threshold after
    /// `wear_time_s` (Pa): negative when exceeded.
    pub fn dti_margin_pa(&self, wear_time_s: f64) -> f64 {
        cuff_foundation::limits::dti_margin_pa(self.bone_pressure_pa, wear_time_s)
    }
}

impl Solution {
    /// Whether the securing-in converged.
    pub fn converged(&self) -> bool {
        self.status == SolveStatus::Converged
    }
    /// Limb displacement from first contact (m).
    pub fn displacement_m(&self) -> Vec3 {
        self.pose.translation() - self.placement_m
    }
    /// The fastened bands' preload `(T_A⁰, T_B⁰, L₀)` per strap.
    pub fn bands(&self) -> StrapMode {
        StrapMode::Fastened(
            self.straps
                .iter()
                .map(|s| (s.end_tensions_n[0], s.end_tensions_n[1], s.length_m))
                .collect(),
        )
    }
}
