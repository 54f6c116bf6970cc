//! The scene file as written: raw serde structs in the file's units (millimetres, kPa, degrees,
//! newtons), before any check. [`super::validate()`] turns them into the SI structs of
//! [`super::spec`]; nothing else reads them except the optimiser, which mutates them.
//!
//! Field names carry their units (`radius_mm`, `thickness_mm`, `width_mm`, `tension_n`,
//! `*_angle_deg`, `youngs_modulus_kpa`, `poisson`) so that external tools can edit scenes; they
//! are the RON format and must not be renamed.

mod shape;
use cuff_foundation::{Fidelity, Model};
use serde::{Deserialize, Serialize};
pub use shape::{
    BandFile, ReductionFile, ReliefAtFile, ReliefFile, ShapeFile, SideFile,
    DEFAULT_END_FLARE_LENGTH_MM, DEFAULT_WRAP_FLARE_LENGTH_MM,
};

/// A scene as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub struct SceneFile {
    /// The scene's name in reports (default: the file's name).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The limb segment the cuffs sit on.
    pub limb: LimbFile,
    /// The cuff shells with their foam, at least one.
    pub cuffs: Vec<CuffFile>,
    /// The straps that close the cuffs' open sides.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub straps: Vec<StrapFile>,
    /// The cell resolution on the foam surfaces (default `Balanced`).
    #[serde(default)]
    pub fidelity: Resolution,
    /// Tension ramp steps from 0 to the final tension (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_steps: Option<usize>,
    /// Foundation model for every cuff (default `Auto`); a cuff's own `model` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
    /// Which pose DOFs are free; default `[X, Y]`, plus `[TiltX, TiltY]` with two or more shells fixed to the exo.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free_dofs: Option<Vec<Dof>>,
    /// Joint centre the limb rotates about (e.g. the ankle), `(x, y, z)`; default the segment
    /// origin. Free translations then move the pivot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pivot_mm: Option<(f64, f64, f64)>,
    /// Foam–skin Coulomb friction coefficient for the tangential (axial, torsion) loads;
    /// default 0.5 (skin–textile range 0.3–0.9, Temel et al. 2022).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skin_friction: Option<f64>,
    /// How long the cuff is worn without relief (hours): the deep-tissue-injury threshold is
    /// stated for it (default [`DEFAULT_WEAR_TIME_H`](crate::scene::DEFAULT_WEAR_TIME_H),
    /// range (0, 24] h; `docs/limits.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wear_time_h: Option<f64>,
    /// External loads applied from the secured state, one solve each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub load_cases: Vec<LoadCaseFile>,
    /// Displacement sweeps of the secured interface, if wanted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring_curves: Option<SpringCurvesFile>,
    /// Pressure-sensor arrays placed on cuffs (e.g. a Tekscan 9811E, 16 × 6 sensels).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<SensorFile>,
    /// A load cycle applied step by step from the secured state, with memory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gait: Option<GaitFile>,
}

/// A gait sequence: `Gait(cycle: File("h3-cycle.csv") | Profile([..]), cycles: 10, rate_hz:
/// 100.0)`. The cycle gives the exoskeleton's action on the limb segment over one gait cycle as
/// keyframes (linear between them, the last one's time is the cycle's period); the sequence
/// repeats it `cycles` times at `rate_hz` steps per second, each step from the last one's state.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Gait")]
pub struct GaitFile {
    /// The cycle's keyframes: in a CSV file beside the scene, or written out.
    pub cycle: CycleFile,
    /// Repetitions of the cycle (default 10, as on the thesis' bench).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cycles: Option<usize>,
    /// Time steps per second (default 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// The cycle's forces act on the axis at this cuff's mid-plane (default: at `at_mm`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_cuff: Option<String>,
    /// Point the cycle's forces act at (default the segment origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_mm: Option<(f64, f64, f64)>,
    /// Carry the per-cell stick–slip state over from step to step (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_memory: Option<bool>,
    /// Let fasteners with a `holding_n` pay out above it (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strap_slip: Option<bool>,
    /// Use the layers' `viscous` branches (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<bool>,
    /// The limb segment's mass, for the coupling laws' MuJoCo export only (default 4.6 kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment_mass_kg: Option<f64>,
    /// Its inertia about the pivot, likewise (default 0.4 kg·m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment_inertia_kg_m2: Option<f64>,
    /// Pose DOFs the cycle prescribes instead of loading (e.g. `[TiltY]`: the exo's knee angle
    /// against a held limb): the keys' `offset_mm` / `angle_deg` (CSV: `offset_x_mm`..,
    /// `angle_x_deg`..) give the limb's pose in its cuffs from the secured state along them,
    /// and the sequence reports the force the exo needs there. Free in-plane DOFs only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prescribed: Option<Vec<Dof>>,
}

/// Where a gait cycle's keyframes are.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub enum CycleFile {
    /// A CSV file, relative to the scene's folder: a header line naming the columns `time_s`
    /// and any of `force_x_n, force_y_n, force_z_n, moment_x_nm, moment_y_nm, moment_z_nm`
    /// (absent ones are zero), then one keyframe per line; lines starting with `#` are comments.
    File(String),
    /// Keyframes written in the scene.
    Profile(Vec<GaitKeyFile>),
}

/// One keyframe of a gait cycle: the load on the limb at time `t_s`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Key")]
pub struct GaitKeyFile {
    /// Time within the cycle, increasing from 0; the last key's is the period.
    pub t_s: f64,
    /// Force on the limb `(x, y, z)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_n: Option<(f64, f64, f64)>,
    /// Moment on the limb `(x, y, z)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment_nm: Option<(f64, f64, f64)>,
    /// The limb's translation in its cuffs from the secured state along prescribed DOFs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset_mm: Option<(f64, f64, f64)>,
    /// The limb's rotation in its cuffs from the secured state about prescribed DOFs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<(f64, f64, f64)>,
}

/// A layer's viscous branch (standard linear solid): a Maxwell element of modulus
/// `modulus_ratio × E` and relaxation time `relaxation_s` beside the layer's elastic spring.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Viscous")]
pub struct ViscousFile {
    /// The Maxwell branch's modulus over the layer's (long-time) modulus, ≥ 0.
    pub modulus_ratio: f64,
    /// Its relaxation time `τ = η / E₁`.
    pub relaxation_s: f64,
}

/// A pressure-sensor array lying on a cuff's foam surface. Columns run along the arc (X) and
/// rows along the axis (Y) when `angle_deg` is 0; the array is centred at `(arc_mm, axial_mm)`
/// on the unrolled surface and turned by `angle_deg` (from the arc direction towards the axis).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Sensor")]
pub struct SensorFile {
    /// A unique name (it names the recording `sensor_<name>.asf`).
    pub name: String,
    /// The cuff whose foam surface it lies on.
    pub cuff: String,
    /// Centre along the unrolled arc from the cuff's facing direction (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_mm: Option<f64>,
    /// Centre along the axis from the cuff's mid-plane (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_mm: Option<f64>,
    /// Turn of the array from the arc direction towards the axis (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Sensel rows.
    pub rows: usize,
    /// Sensel columns.
    pub cols: usize,
    /// Pitch between rows.
    pub row_spacing_mm: f64,
    /// Pitch between columns.
    pub col_spacing_mm: f64,
}

/// The limb segment: `Limb(..)`, a generalised cylinder along `z` through its cross-sections,
/// or `Scan(..)`, a scanned skin read from a mesh file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum LimbFile {
    /// A generalised cylinder along `z` through its cross-sections.
    Limb {
        /// Segment length along `z` from 0.
        length_mm: f64,
        /// Cross-sections in increasing `axial_mm`, at least one.
        sections: Vec<SectionFile>,
        /// The soft tissue: with `bones`, the material between skin and bones (no
        /// `thickness_mm`: it is the skin-to-bone distance); without, a layer of `thickness_mm`
        /// in series with every cuff's foam.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tissue: Option<TissueFile>,
        /// Bones inside the limb (reported as the tissue thickness under each cell).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        bones: Vec<BoneFile>,
    },
    /// A scanned limb: its largest body is the skin (the rest are reported).
    Scan {
        /// The mesh (STL, OBJ or PLY, by its extension), relative to the scene file.
        file: String,
        /// The length unit of the file's coordinates.
        units: UnitsFile,
        /// A factor on the file's coordinates before `units` apply (default 1): a shape model's
        /// normalised mesh, in fractions of a reference length, is read at full size with
        /// `units: Mm, scale: <that length in mm>` (OpenLimbTT: 380.8).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        scale: Option<f64>,
        /// A direction toward the front of the limb, in the file's coordinates (any length;
        /// projected normal to the axis).
        anterior: (f64, f64, f64),
        /// How the segment axis is found (default `Auto`).
        #[serde(default)]
        axis: AxisFile,
        /// The part of the skin that is the segment, `(from, to)` in mm along the axis from
        /// the distal landmark (`Landmarks`) or the skin's distal end (`Auto`); default the
        /// whole skin.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        crop_mm: Option<(f64, f64)>,
        /// The soft tissue, as for `Limb(..)`: the scan's bone bodies, when it has any, make it
        /// the material between skin and bones (no `thickness_mm`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tissue: Option<TissueFile>,
    },
}

impl LimbFile {
    /// The analytic limb's written length (mm); `None` for a scan (its length comes from the
    /// file and the crop).
    pub fn length_mm(&self) -> Option<f64> {
        match self {
            LimbFile::Limb { length_mm, .. } => Some(*length_mm),
            LimbFile::Scan { .. } => None,
        }
    }

    /// The tissue block, of either kind of limb.
    pub fn tissue(&self) -> Option<&TissueFile> {
        match self {
            LimbFile::Limb { tissue, .. } | LimbFile::Scan { tissue, .. } => tissue.as_ref(),
        }
    }
}

/// A bone inside an analytic limb: named sections in increasing `axial_mm`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Bone")]
pub struct BoneFile {
    /// A unique name (`"tibia"`).
    pub name: String,
    /// Its sections, at least one.
    pub sections: Vec<BoneSectionFile>,
}

/// One section of a bone: its centre in the cross-section and `radius_mm` or `semi_axes_mm`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "BoneSection")]
pub struct BoneSectionFile {
    /// Position along the segment.
    pub axial_mm: f64,
    /// Centre `(x, y)` in the cross-section (`x` anterior).
    pub centre_mm: (f64, f64),
    /// Radius of a circular section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_mm: Option<f64>,
    /// Semi-axes `(x, y)` of an elliptical section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_axes_mm: Option<(f64, f64)>,
}

/// The length unit of a scan file's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum UnitsFile {
    /// Millimetres.
    Mm,
    /// Metres.
    M,
    /// Inches.
    In,
}

/// How a scan's segment axis is found.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub enum AxisFile {
    /// The principal axis of the skin through its section centroids, from its narrower end.
    #[default]
    Auto,
    /// Through two landmarks in the file's coordinates (mm), e.g. ankle and knee centres.
    Landmarks {
        /// The distal landmark; the cuffs' `axial_mm` count from it.
        distal_mm: (f64, f64, f64),
        /// The proximal landmark.
        proximal_mm: (f64, f64, f64),
    },
}

/// One cross-section: `radius_mm` (circle) or `semi_axes_mm: (x, y)` (ellipse).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Section")]
pub struct SectionFile {
    /// Position along the segment.
    pub axial_mm: f64,
    /// Radius of a circular section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_mm: Option<f64>,
    /// Semi-axes `(x, y)` of an elliptical section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_axes_mm: Option<(f64, f64)>,
}

/// A rigid cuff shell with its foam lining.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Cuff")]
pub struct CuffFile {
    /// A unique name.
    pub name: String,
    /// Axial position of the cuff's mid-plane along the segment.
    pub axial_mm: f64,
    /// Axial width of the shell and its foam.
    pub width_mm: f64,
    /// Inner radius of curvature of a circular-arc shell (where the foam is bonded). Give this
    /// or `shape`, not both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shell_radius_mm: Option<f64>,
    /// A free-form shell instead of a circular arc: `Conforming(standoff_mm: 0.0, relief: [..])`.
    /// Give this or `shell_radius_mm`, not both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeFile>,
    /// Angle the shell wraps round the limb, centred on its facing direction.
    pub wrap_angle_deg: f64,
    /// Direction of the shell's centre in the cross-section, from `+x` towards `+y`.
    pub facing_angle_deg: f64,
    /// Clearance of the foam apex from the nominal limb surface when mounted (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub standoff_mm: Option<f64>,
    /// Shell wall thickness (default 4 mm); the strap anchors on its outer face.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shell_thickness_mm: Option<f64>,
    /// Radius of the flare that rolls the shell's and foam's axial edges away from the limb
    /// (default 0: sharp edges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_flare_mm: Option<f64>,
    /// Foam layers, the one touching the limb first.
    pub foam: Vec<LayerFile>,
    /// Foundation model for this cuff (overrides the scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
}

/// A layer: a named `material`, or explicit `youngs_modulus_kpa` and `poisson` (explicit values
/// override the named ones), and its `thickness_mm`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Layer")]
pub struct LayerFile {
    /// A named material (`"EVA"`, `"PU_foam"`, ...: `cuff_foundation::material`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Young's modulus, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_kpa: Option<f64>,
    /// Poisson's ratio, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// Layer thickness.
    pub thickness_mm: f64,
    /// Compression law (default `Linear`): `Densifying(densification_strain: 0.8)`,
    /// `ExponentialTissue(stiffening: 8.0)` (initial modulus from `youngs_modulus_kpa`, `poisson`),
    /// or `Table(strain: [..], stress_kpa: [..])` (a confined-compression curve through 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<LawFile>,
    /// Its viscous branch in a gait sequence (linear layers only), e.g.
    /// `viscous: (modulus_ratio: 0.5, relaxation_s: 0.2)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous: Option<ViscousFile>,
}

/// The limb's soft tissue as written: a named `material`, or explicit `youngs_modulus_kpa` and
/// `poisson` (explicit values override the named ones), as for a [`LayerFile`], and its law.
///
/// Its `thickness_mm` depends on the limb: **with bones** (an analytic limb's `bones` or a scan's
/// bone bodies) the block is the material only, e.g. `tissue: (youngs_modulus_kpa: 50.0,
/// poisson: 0.45)`, and must not give a thickness, which is the skin-to-bone distance;
/// **without bones** it is a uniform layer in series with every cuff's foam and needs
/// `thickness_mm`.
///
/// Its RON name stays `Layer`, as before it had a type of its own, so `tissue: Layer(..)` reads
/// as it did (`tissue: (..)` is the usual spelling).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Layer")]
pub struct TissueFile {
    /// A named material (`"soft_tissue"`, ...: `cuff_foundation::material`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Young's modulus, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_kpa: Option<f64>,
    /// Poisson's ratio, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// The layer's thickness: required without bones, refused with them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_mm: Option<f64>,
    /// Compression law (default `Linear`), as for a [`LayerFile`]; with bones `Linear`,
    /// `ExponentialTissue(..)` or `Table(..)` (`Densifying` is a foam's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<LawFile>,
    /// Its viscous branch in a gait sequence (a linear tissue layer without bones only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous: Option<ViscousFile>,
}

/// A layer's compression law as written in the file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub enum LawFile {
    /// Linear elastic (the constrained modulus of `E`, `ν`).
    Linear,
    /// A foam that stiffens without bound as its strain nears `densification_strain`.
    Densifying {
        /// The strain at which the cells are fully collapsed, in (0, 1].
        densification_strain: f64,
    },
    /// Soft tissue stiffening exponentially with strain.
    ExponentialTissue {
        /// The exponent's rate, in (0, 100).
        stiffening: f64,
    },
    /// A measured confined-compression curve through the origin.
    Table {
        /// Compressive strains, strictly increasing.
        strain: Vec<f64>,
        /// The stress at each strain, strictly increasing.
        stress_kpa: Vec<f64>,
    },
}

/// A strap closing a cuff's open side.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Strap")]
pub struct StrapFile {
    /// Its name in reports (default `strap <cuff>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Name of the cuff whose open side the strap closes.
    pub cuff: String,
    /// Band width.
    pub width_mm: f64,
    /// Tension pulled at the buckle end when fastening.
    pub tension_n: f64,
    /// Strap–skin friction coefficient while tightening (capstan), default 0 (frictionless).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Which end the clinician pulls: `Ccw` (the edge at facing + wrap/2, default) or `Cw`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulled_edge: Option<PulledEdge>,
    /// Axial stiffness of the fastened band `EA` (N per unit strain), default 2000 N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_stiffness_n: Option<f64>,
    /// A foam pad under the strap on the skin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad: Option<PadFile>,
    /// Name of a floating clamp shell (another cuff, facing the open side) that this strap
    /// closes over instead of the skin: the strap presses the shell onto the limb through the
    /// shell's own foam (the thesis' custom two-shell design).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clamp: Option<String>,
    /// In a gait sequence: the tension at the hook-and-loop fastener (the pulled end) above
    /// which the band pays out and stays longer (default: it never slips).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub holding_n: Option<f64>,
    /// Pay-out speed per newton above `holding_n` (default: rate-independent, the band pays
    /// out at once until the fastener's tension is back at `holding_n`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payout_mm_per_s_per_n: Option<f64>,
}

/// Which end of a strap is pulled while fastening.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum PulledEdge {
    /// The anchor at the cuff edge `facing + wrap/2`.
    #[default]
    Ccw,
    /// The anchor at the cuff edge `facing − wrap/2`.
    Cw,
}

/// A foam pad under a strap.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Pad")]
pub struct PadFile {
    /// Pad width across the strap.
    pub width_mm: f64,
    /// Pad thickness.
    pub thickness_mm: f64,
    /// A named material (as for a foam layer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Young's modulus, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_kpa: Option<f64>,
    /// Poisson's ratio, overriding the named material's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
}

/// An external load on the limb segment, applied from the secured state.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "LoadCase")]
pub struct LoadCaseFile {
    /// A unique, non-empty name.
    pub name: String,
    /// Force on the limb `(x, y, z)`: x anterior, z along the segment (proximal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_n: Option<(f64, f64, f64)>,
    /// Point of application; default the segment origin. Or use `at_cuff`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_mm: Option<(f64, f64, f64)>,
    /// Apply the force on the axis at this cuff's mid-plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_cuff: Option<String>,
    /// Moment on the limb `(x, y, z)`; a flexion moment in the sagittal plane is about `y`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment_nm: Option<(f64, f64, f64)>,
}

/// Spring curves from the secured state (displacement sweeps per free DOF).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "SpringCurves")]
pub struct SpringCurvesFile {
    /// Points per sweep (odd, so zero is one of them), default 81.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
    /// Sweep half-range (mm for translations, degrees for rotations); default: past both
    /// separations, 2.5× the larger of the foam preload depth and the strap's slack travel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_mm: Option<f64>,
    /// Half-range of the rotation sweeps (degrees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_deg: Option<f64>,
}

/// A scene's resolution as written in its `fidelity` field: a [`Fidelity`] preset (its cell
/// size on the foam surface and its accuracy target), or explicit cell counts per cuff (solved
/// with the Balanced tolerances).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
pub enum Resolution {
    /// [`Fidelity::Fast`].
    Fast,
    /// [`Fidelity::Balanced`].
    #[default]
    Balanced,
    /// [`Fidelity::Reference`].
    Reference,
    /// `arc × axial` cells on every cuff.
    Cells {
        /// Cells around the arc.
        arc: usize,
        /// Cells along the axis.
        axial: usize,
    },
}

impl Resolution {
    /// The accuracy target: the preset's, or Balanced for explicit cells.
    pub fn fidelity(self) -> Fidelity {
        match self {
            Resolution::Fast => Fidelity::Fast,
            Resolution::Reference => Fidelity::Reference,
            Resolution::Balanced | Resolution::Cells { .. } => Fidelity::Balanced,
        }
    }

    /// The preset's target cell size `(arc, axial)` in m ([`Fidelity::cuff_cell_size_m`]), or
    /// `None` for explicit cells.
    pub fn cell_size_m(self) -> Option<(f64, f64)> {
        match self {
            Resolution::Cells { .. } => None,
            preset => Some(preset.fidelity().cuff_cell_size_m()),
        }
    }
}

/// A pose degree of freedom of the limb.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum Dof {
    /// Translation along `x` (anterior).
    X,
    /// Translation along `y`.
    Y,
    /// Translation along the segment axis `z`.
    Z,
    /// Rotation about `x`.
    TiltX,
    /// Rotation about `y` (flexion in the sagittal plane).
    TiltY,
    /// Rotation about the segment axis `z`.
    TwistZ,
}

impl Dof {
    /// Its index in the pose vector `[x, y, z, θx, θy, θz]`.
    pub(crate) fn index(self) -> usize {
        match self {
            Dof::X => 0,
            Dof::Y => 1,
            Dof::Z => 2,
            Dof::TiltX => 3,
            Dof::TiltY => 4,
            Dof::TwistZ => 5,
        }
    }
}
