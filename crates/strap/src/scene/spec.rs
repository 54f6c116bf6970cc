//! The validated scene in SI units (metres, pascals, radians, newtons): what the solvers read.
//! Every value here passed [`super::validate()`]'s ranges; nothing downstream re-checks or
//! converts.

use super::file::PulledEdge;
use cuff_foundation::ladder::nonlinear::StressStrainLaw;
use cuff_foundation::ladder::winkler::spring_law::SpringLaw;
use cuff_foundation::ladder::winkler::viscous::ViscousLayer;
use cuff_foundation::material::{Layer, Material};
use cuff_foundation::stack::Stack;
use cuff_foundation::{Fidelity, Model};
use cuff_geometry::conforming::ConformingSurface;
use cuff_geometry::cuff_grid::{CellGrid, CuffSurface};
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::{Vec3, Vec6};
use cuff_geometry::GeometryError;
use cuff_sensors::sensor_sampling::SensorPlacement;

/// The shape of a cuff's rigid shell.
#[derive(Debug, Clone, PartialEq)]
pub enum ShellShape {
    /// A circular-cylindrical arc of inner radius `radius_m`, mounted with its foam apex at the
    /// standoff outside the widest limb section under it (its foam surface is
    /// [`CuffSpec::surface`]).
    Arc {
        /// Inner radius of the rigid shell (m).
        radius_m: f64,
    },
    /// A custom shell that follows the limb: its foam surface is the skin offset by the standoff
    /// and the reliefs, about the limb axis ([`ConformingSurface`]); its inner face is that
    /// surface pushed out by the foam stack.
    Conforming(ConformingSurface),
}

/// A validated cuff.
#[derive(Debug, Clone, PartialEq)]
pub struct CuffSpec {
    /// Its unique name.
    pub name: String,
    /// The foam's contact surface: for an arc shell, mounted on the limb (the foam apex at the
    /// standoff); for a conforming shell, its equivalent arc (centred on the limb axis, radius
    /// the mean radius of the free-form foam surface), for what needs one radius.
    pub surface: CuffSurface,
    /// The shell's shape.
    pub shape: ShellShape,
    /// Shell wall thickness (m).
    pub shell_thickness_m: f64,
    /// The foam layers, the one touching the limb first.
    pub foam: Vec<Layer>,
    /// Winkler modulus of the foam stack in series with the limb tissue (Pa/m).
    pub k_pa_per_m: f64,
    /// The foundation model asked for.
    pub model: Model,
    /// The Winkler rung's pressure law (linear `k`, or the tabulated nonlinear stack).
    pub spring: SpringLaw,
    /// Axial edge flare radius (m); 0 for sharp edges.
    pub edge_flare_m: f64,
    /// Cells around the arc (≥ 1).
    pub n_arc: usize,
    /// Cells along the axis (≥ 1).
    pub n_axial: usize,
    /// For a floating clamp shell: the strap that presses it on (index into `Scene::straps`).
    /// `None` for a shell fixed to the exoskeleton.
    pub clamp_strap: Option<usize>,
    /// The foam layers and the limb's tissue layer as standard linear solids, when any of them
    /// has a `viscous` branch (used by gait sequences only).
    pub viscous: Option<Vec<ViscousLayer>>,
}

impl CuffSpec {
    /// The cell grid on the foam surface at the cuff's own cell counts.
    pub fn grid(&self) -> Result<CellGrid, GeometryError> {
        self.grid_with(self.n_arc, self.n_axial)
    }

    /// The cell grid on the foam surface at `n_arc × n_axial` cells: the circular grid of an arc
    /// shell, or the free-form grid of a conforming one.
    pub(crate) fn grid_with(
        &self,
        n_arc: usize,
        n_axial: usize,
    ) -> Result<CellGrid, GeometryError> {
        match &self.shape {
            ShellShape::Arc { .. } => self.surface.grid(n_arc, n_axial),
            ShellShape::Conforming(s) => s.grid(n_arc, n_axial),
        }
    }

    /// The conforming foam surface, if the shell is a conforming one.
    pub fn conforming(&self) -> Option<&ConformingSurface> {
        match &self.shape {
            ShellShape::Arc { .. } => None,
            ShellShape::Conforming(s) => Some(s),
        }
    }

    /// Inner radius of the rigid shell (m): an arc's own; for a conforming shell, that of its
    /// equivalent arc (the mean foam-surface radius plus the foam stack).
    pub fn shell_radius_m(&self) -> f64 {
        match &self.shape {
            ShellShape::Arc { radius_m } => *radius_m,
            ShellShape::Conforming(_) => self.surface.foam_radius_m + self.foam.thickness_m(),
        }
    }

    /// Whether the shell floats (a clamp pulled on by a strap) rather than being fixed to the exo.
    pub fn is_floating(&self) -> bool {
        self.clamp_strap.is_some()
    }
}

/// A validated strap.
#[derive(Debug, Clone, PartialEq)]
pub struct StrapSpec {
    /// Its name in reports.
    pub name: String,
    /// The cuff it is anchored on (index into `Scene::cuffs`; a shell fixed to the exo).
    pub cuff: usize,
    /// Band width (m).
    pub width_m: f64,
    /// Tension pulled at the buckle end when fastening (N, ≥ 0).
    pub tension_n: f64,
    /// Strap–skin friction while tightening.
    pub friction: f64,
    /// Which end is pulled.
    pub pulled_edge: PulledEdge,
    /// `EA` of the fastened band (N).
    pub axial_stiffness_n: f64,
    /// A foam pad under the strap on the skin.
    pub pad: Option<PadSpec>,
    /// The floating clamp shell the strap closes over (index into `Scene::cuffs`), if any.
    pub clamp: Option<usize>,
    /// Its hook-and-loop fastener's slip law in gait sequences (`None`: it never slips).
    pub fastener: Option<Fastener>,
}

/// A hook-and-loop fastener that pays out above its holding force (a Bingham-type law at the
/// pulled end): `ṡ = c ⟨T − T_hold⟩₊`, or, rate-independent (`c = ∞`), `T ≤ T_hold` at once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fastener {
    /// Holding force `T_hold` (N).
    pub holding_n: f64,
    /// Pay-out speed per newton over it, `c` (m/(s·N)); `None` is rate-independent.
    pub payout_m_per_s_per_n: Option<f64>,
}

/// A validated gait sequence: keyframes of one cycle, repeated.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSpec {
    /// Keyframes `(t, F, M)` in increasing time from 0; the last one's time is the period.
    pub keys: Vec<GaitKey>,
    /// Repetitions of the cycle.
    pub cycles: usize,
    /// Steps per second.
    pub rate_hz: f64,
    /// Steps per cycle (`period · rate`, an integer by validation).
    pub steps_per_cycle: usize,
    /// Point the keyframes' forces act at (m).
    pub point_m: Vec3,
    /// Which memories carry over from step to step.
    pub memory: GaitMemory,
    /// The limb segment's mass (kg), for the coupling laws' MuJoCo export only (the sequence
    /// is quasi-static).
    pub segment_mass_kg: f64,
    /// Its inertia about the pivot (kg·m²), likewise.
    pub segment_inertia_kg_m2: f64,
    /// The pose DOFs the keys prescribe (`[x, y, z, θx, θy, θz]`; only free in-plane ones).
    pub prescribed: [bool; 6],
}

/// One keyframe of a gait cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitKey {
    /// Time within the cycle (s).
    pub t_s: f64,
    /// Force on the limb (N).
    pub force_n: Vec3,
    /// Moment on the limb (N·m).
    pub moment_nm: Vec3,
    /// The limb's pose in its cuffs from the secured state `[t; θ]` (m, rad), used along the
    /// prescribed DOFs only (zero elsewhere).
    pub pose: Vec6,
}

/// Which memories a gait sequence carries from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GaitMemory {
    /// Per-cell stick–slip state and accumulated slip carry over (else each step's tangential
    /// solve starts afresh, as a load case's does).
    pub friction: bool,
    /// Fasteners with a holding force pay out above it.
    pub strap_slip: bool,
    /// The layers' viscous branches act.
    pub viscosity: bool,
}

impl GaitSpec {
    /// The cycle's period (s).
    pub fn period_s(&self) -> f64 {
        self.keys.last().map_or(0.0, |k| k.t_s)
    }

    /// Total steps of the sequence.
    pub fn steps(&self) -> usize {
        self.cycles * self.steps_per_cycle
    }

    /// The generalised force `[F; x × F + M]` about the segment origin at time `t_s` of the
    /// sequence (the cycle repeated; linear between keyframes).
    pub fn wrench_at(&self, t_s: f64) -> Vec6 {
        let (a, b, u) = self.segment(t_s);
        let f = a.force_n + (b.force_n - a.force_n) * u;
        let m = a.moment_nm + (b.moment_nm - a.moment_nm) * u;
        let mm = self.point_m.cross(&f) + m;
        Vec6::new(f.x, f.y, f.z, mm.x, mm.y, mm.z)
    }

    /// The prescribed pose offset `[t; θ]` from the secured state at time `t_s` (linear between
    /// keyframes, zero along DOFs that are not prescribed).
    pub fn pose_at(&self, t_s: f64) -> Vec6 {
        let (a, b, u) = self.segment(t_s);
        let p = a.pose + (b.pose - a.pose) * u;
        Vec6::from_fn(|i, _| if self.prescribed[i] { p[i] } else { 0.0 })
    }

    /// Whether the keys prescribe any DOF.
    pub fn prescribes(&self) -> bool {
        self.prescribed.iter().any(|&p| p)
    }

    /// The keyframes around `t_s` (the cycle repeated) and the share of the way between them.
    fn segment(&self, t_s: f64) -> (&GaitKey, &GaitKey, f64) {
        let period = self.period_s();
        let t = if period > 0.0 {
            t_s.rem_euclid(period)
        } else {
            0.0
        };
        let j = self
            .keys
            .partition_point(|k| k.t_s <= t)
            .clamp(1, self.keys.len() - 1);
        let (a, b) = (&self.keys[j - 1], &self.keys[j]);
        let span = b.t_s - a.t_s;
        let u = if span > 0.0 {
            ((t - a.t_s) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a, b, u)
    }
}

/// A validated strap pad.
#[derive(Debug, Clone, PartialEq)]
pub struct PadSpec {
    /// Pad width (m).
    pub width_m: f64,
    /// Its material and thickness.
    pub layer: Layer,
}

/// A validated load case: the generalised force `[F; x × F + M]` on the limb.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// Its unique name.
    pub name: String,
    /// Force on the limb (N).
    pub force_n: Vec3,
    /// Where the force acts (m, segment frame).
    pub point_m: Vec3,
    /// Moment on the limb (N·m).
    pub moment_nm: Vec3,
}

impl LoadCase {
    /// The wrench `[F; x × F + M]` about the segment origin.
    pub fn wrench(&self) -> Vec6 {
        let m = self.point_m.cross(&self.force_n) + self.moment_nm;
        Vec6::new(
            self.force_n.x,
            self.force_n.y,
            self.force_n.z,
            m.x,
            m.y,
            m.z,
        )
    }
}

/// A validated sensor array on a cuff (SI; see [`super::SensorFile`]). Its footprint was
/// checked against the cuff's cell grid: at least part of it lies on the foam.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// Its unique name.
    pub name: String,
    /// The cuff it lies on (index into `Scene::cuffs`).
    pub cuff: usize,
    /// Where it lies on the cuff's unrolled surface and its sensel layout.
    pub placement: SensorPlacement,
}

/// Validated spring-curve settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringCurveSpec {
    /// Points per sweep (odd).
    pub points: usize,
    /// Translation half-range (m); `None` for the automatic range.
    pub range_m: Option<f64>,
    /// Rotation half-range (rad); `None` for the automatic range.
    pub range_rad: Option<f64>,
}

/// The soft tissue between the skin and the bones of a limb with bones (issue 14): its material
/// only; its thickness at a skin point is the skin-to-bone distance there
/// ([`crate::tissue::tissue_under_cells`]). It is continuous round the limb and bonded to the
/// bones, not a layer of the foam stack: [`Scene::tissue`] is `None` when this is given.
#[derive(Debug, Clone, PartialEq)]
pub struct SoftTissue {
    /// Its `E` (Pa) and `ν`, each in the layer range, with `ν` up to the tissue section's
    /// [`cuff_tissue::section::MAX_POISSON`] (near-incompressible tissue, ν = 0.45–0.49, is
    /// accepted).
    pub material: Material,
    /// Its compression law when not linear: `ExponentialTissue` or `Table`, whose initial
    /// modulus (the exponential law's; the table's own slope) is given, as for a layer, as the
    /// confined-compression modulus `M = E (1 − ν) / ((1 + ν)(1 − 2ν))` of `E`, `ν`. `None`
    /// for linear tissue.
    pub law: Option<StressStrainLaw>,
}

/// A validated scene in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Its name in reports.
    pub name: String,
    /// The limb surface.
    pub limb: LimbSurface,
    /// The limb's soft-tissue layer of a limb without bones, if given (in series with every
    /// cuff's foam); `None` with bones, where the tissue is [`Scene::soft_tissue`].
    pub tissue: Option<Layer>,
    /// The soft tissue between skin and bones, when the limb has bones and a `tissue` block;
    /// its thickness is the skin-to-bone distance.
    pub soft_tissue: Option<SoftTissue>,
    /// Bones inside the limb (empty when the scene names none).
    pub bones: Vec<cuff_geometry::limb::bones::BoneShape>,
    /// The cuffs, in file order.
    pub cuffs: Vec<CuffSpec>,
    /// The straps, in file order.
    pub straps: Vec<StrapSpec>,
    /// The accuracy target of the solves.
    pub fidelity: Fidelity,
    /// Tension ramp steps (≥ 1).
    pub ramp_steps: usize,
    /// Free pose DOFs `[x, y, z, θx, θy, θz]`.
    pub free: [bool; 6],
    /// Centre the rotations act about (m).
    pub pivot_m: Vec3,
    /// Foam–skin Coulomb friction coefficient (> 0).
    pub skin_friction: f64,
    /// How long the cuff is worn without relief (s, > 0): the deep-tissue-injury threshold
    /// (`cuff_foundation::limits::dti_threshold_pa`) is taken at it.
    pub wear_time_s: f64,
    /// The load cases, in file order.
    pub load_cases: Vec<LoadCase>,
    /// The spring-curve sweeps, if asked for.
    pub spring_curves: Option<SpringCurveSpec>,
    /// The sensor arrays, in file order.
    pub sensors: Vec<SensorSpec>,
    /// The gait sequence, if the scene has one.
    pub gait: Option<GaitSpec>,
}

impl Scene {
    /// Total cell count over all cuffs.
    pub fn total_cells(&self) -> usize {
        self.cuffs.iter().map(|c| c.n_arc * c.n_axial).sum()
    }
}
