//! The scene format: parse (RON via serde) → validate → SI structs.
//!
//! Field names carry their units (`radius_mm`, `thickness_mm`, `width_mm`, `tension_n`,
//! `*_angle_deg`, `youngs_modulus_kpa`, `poisson`) so external tools can edit scenes. Options may
//! be written bare (`tissue: Tissue(..)`, no `Some(..)`). Angles: the facing angle is measured in
//! the limb cross-section from `+x` (anterior) towards `+y`; 180° puts the shell behind the limb.
//!
//! ```ron
//! Scene(
//!     name: "one cuff",
//!     limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 55.0)]),
//!     cuffs: [Cuff(name: "upper", axial_mm: 300.0, width_mm: 40.0, shell_radius_mm: 70.0,
//!                  wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
//!                  foam: [(material: "EVA", thickness_mm: 5.0)])],
//!     straps: [Strap(cuff: "upper", width_mm: 40.0, tension_n: 39.2)],
//!     fidelity: Balanced,
//! )
//! ```

use crate::error::SceneError;
use cuff_foundation::ladder::nonlinear::{NonlinearLayer, SeriesStack, StressStrainLaw};
use cuff_foundation::ladder::winkler::spring_law::SpringLaw;
use cuff_foundation::material::Layer;
use cuff_foundation::material::{named_material, Material};
use cuff_foundation::stack::series_stiffness;
use cuff_foundation::{Fidelity, Model};
use cuff_geometry::cuff_grid::CuffSurface;
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_sensors::sensor_sampling::SensorPlacement;
use serde::{Deserialize, Serialize};
use std::path::Path;

// ---------------------------------------------------------------------------------------------
// Raw file structs (units at the edges)
// ---------------------------------------------------------------------------------------------

/// A scene as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub struct SceneFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub limb: LimbFile,
    pub cuffs: Vec<CuffFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub straps: Vec<StrapFile>,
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
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub load_cases: Vec<LoadCaseFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring_curves: Option<SpringCurvesFile>,
    /// Pressure-sensor arrays placed on cuffs (e.g. a Tekscan 9811E, 16 × 6 sensels).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<SensorFile>,
}

/// A pressure-sensor array lying on a cuff's foam surface. Columns run along the arc (X) and
/// rows along the axis (Y) when `angle_deg` is 0; the array is centred at `(arc_mm, axial_mm)`
/// on the unrolled surface and turned by `angle_deg` (from the arc direction towards the axis).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Sensor")]
pub struct SensorFile {
    pub name: String,
    pub cuff: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    pub rows: usize,
    pub cols: usize,
    pub row_spacing_mm: f64,
    pub col_spacing_mm: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Limb")]
pub struct LimbFile {
    pub length_mm: f64,
    pub sections: Vec<SectionFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tissue: Option<LayerFile>,
}

/// One cross-section: `radius_mm` (circle) or `semi_axes_mm: (x, y)` (ellipse).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Section")]
pub struct SectionFile {
    pub axial_mm: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_axes_mm: Option<(f64, f64)>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Cuff")]
pub struct CuffFile {
    pub name: String,
    /// Axial position of the cuff's mid-plane along the segment.
    pub axial_mm: f64,
    pub width_mm: f64,
    /// Inner radius of curvature of the rigid shell (where the foam is bonded).
    pub shell_radius_mm: f64,
    pub wrap_angle_deg: f64,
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_kpa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    pub thickness_mm: f64,
    /// Compression law (default `Linear`): `Densifying(densification_strain: 0.8)`,
    /// `ExponentialTissue(stiffening: 8.0)` (initial modulus from `youngs_modulus_kpa`, `poisson`),
    /// or `Table(strain: [..], stress_kpa: [..])` (a confined-compression curve through 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub law: Option<LawFile>,
}

/// A layer's compression law as written in the file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub enum LawFile {
    Linear,
    Densifying {
        densification_strain: f64,
    },
    ExponentialTissue {
        stiffening: f64,
    },
    Table {
        strain: Vec<f64>,
        stress_kpa: Vec<f64>,
    },
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Strap")]
pub struct StrapFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Name of the cuff whose open side the strap closes.
    pub cuff: String,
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
    pub width_mm: f64,
    pub thickness_mm: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_kpa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
}

/// An external load on the limb segment, applied from the secured state.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "LoadCase")]
pub struct LoadCaseFile {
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
    X,
    Y,
    Z,
    TiltX,
    TiltY,
    TwistZ,
}

impl Dof {
    pub fn index(self) -> usize {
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

// ---------------------------------------------------------------------------------------------
// Validated scene (SI)
// ---------------------------------------------------------------------------------------------

/// Cell counts `(arc, axial)` of a cuff for a target cell size `(Δs, Δz)` (m): the sizes are
/// not exceeded, `n_arc = ⌈arc length / Δs⌉ ≥ 8`, `n_axial = ⌈width / Δz⌉ ≥ 2`.
pub fn cell_counts_for_size(surface: &CuffSurface, (ds, dz): (f64, f64)) -> (usize, usize) {
    (
        ((surface.arc_length_m() / ds).ceil() as usize).max(8),
        ((surface.width_m / dz).ceil() as usize).max(2),
    )
}

/// Default `EA` of a fastened strap (N per unit strain). **No source**: of the order of
/// 25–50 mm nylon webbing with hook-and-loop, engineering judgement; set it per strap.
pub const DEFAULT_STRAP_EA_N: f64 = 2000.0;
/// Default foam–skin friction coefficient: inside the skin–textile range 0.31–0.90 (static,
/// Temel et al., Tribol Lett 2022 70:1).
pub const DEFAULT_SKIN_FRICTION: f64 = 0.5;

/// Most cells along one direction of one cuff.
pub const MAX_CELLS_PER_DIRECTION: usize = 200_000;
/// Most cells in a whole scene (memory cap: ~100 bytes per cell, so about 1 GB).
pub const MAX_CELLS_TOTAL: usize = 10_000_000;

/// A validated cuff.
#[derive(Debug, Clone, PartialEq)]
pub struct CuffSpec {
    pub name: String,
    pub surface: CuffSurface,
    pub shell_radius_m: f64,
    pub shell_thickness_m: f64,
    pub foam: Vec<Layer>,
    /// Winkler modulus of the foam stack in series with the limb tissue (Pa/m).
    pub k_pa_per_m: f64,
    /// The foundation model asked for.
    pub model: Model,
    /// The Winkler rung's pressure law (linear `k`, or the tabulated nonlinear stack).
    pub spring: SpringLaw,
    /// Axial edge flare radius (m); 0 for sharp edges.
    pub edge_flare_m: f64,
    pub n_arc: usize,
    pub n_axial: usize,
    /// For a floating clamp shell: the strap that presses it on (index into `Scene::straps`).
    /// `None` for a shell fixed to the exoskeleton.
    pub clamp_strap: Option<usize>,
}

impl CuffSpec {
    /// Whether the shell floats (a clamp pulled on by a strap) rather than being fixed to the exo.
    pub fn is_floating(&self) -> bool {
        self.clamp_strap.is_some()
    }
}

/// A validated strap.
#[derive(Debug, Clone, PartialEq)]
pub struct StrapSpec {
    pub name: String,
    pub cuff: usize,
    pub width_m: f64,
    pub tension_n: f64,
    /// Strap–skin friction while tightening.
    pub friction: f64,
    pub pulled_edge: PulledEdge,
    /// `EA` of the fastened band (N).
    pub axial_stiffness_n: f64,
    pub pad: Option<PadSpec>,
    /// The floating clamp shell the strap closes over (index into `Scene::cuffs`), if any.
    pub clamp: Option<usize>,
}

/// A validated strap pad.
#[derive(Debug, Clone, PartialEq)]
pub struct PadSpec {
    pub width_m: f64,
    pub layer: Layer,
}

/// A validated load case: the generalised force `[F; x × F + M]` on the limb.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    pub name: String,
    pub force_n: cuff_geometry::math::Vec3,
    pub point_m: cuff_geometry::math::Vec3,
    pub moment_nm: cuff_geometry::math::Vec3,
}

impl LoadCase {
    pub fn wrench(&self) -> cuff_geometry::math::Vec6 {
        let m = self.point_m.cross(&self.force_n) + self.moment_nm;
        cuff_geometry::math::Vec6::new(
            self.force_n.x,
            self.force_n.y,
            self.force_n.z,
            m.x,
            m.y,
            m.z,
        )
    }
}

/// A validated sensor array on a cuff (SI; see [`SensorFile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    pub name: String,
    pub cuff: usize,
    /// Where it lies on the cuff's unrolled surface and its sensel layout.
    pub placement: SensorPlacement,
}

/// Validated spring-curve settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringCurveSpec {
    pub points: usize,
    pub range_m: Option<f64>,
    pub range_rad: Option<f64>,
}

/// A validated scene in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub limb: LimbSurface,
    pub tissue: Option<Layer>,
    pub cuffs: Vec<CuffSpec>,
    pub straps: Vec<StrapSpec>,
    pub fidelity: Fidelity,
    pub ramp_steps: usize,
    /// Free pose DOFs `[x, y, z, θx, θy, θz]`.
    pub free: [bool; 6],
    /// Centre the rotations act about (m).
    pub pivot_m: cuff_geometry::math::Vec3,
    pub skin_friction: f64,
    pub load_cases: Vec<LoadCase>,
    pub spring_curves: Option<SpringCurveSpec>,
    pub sensors: Vec<SensorSpec>,
}

impl Scene {
    /// Read, parse and validate a scene file.
    pub fn from_path(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scene::from_str_named(&text, &path.display().to_string())
    }

    /// Parse and validate scene text; `file` names it in errors.
    pub fn from_str_named(text: &str, file: &str) -> Result<Scene, SceneError> {
        let raw = parse_scene(text, file)?;
        validate(&raw, file)
    }

    /// Total cell count over all cuffs.
    pub fn total_cells(&self) -> usize {
        self.cuffs.iter().map(|c| c.n_arc * c.n_axial).sum()
    }
}

/// Write a raw scene back as RON (bare options, unset fields left out), e.g. an optimised design.
pub fn to_ron(raw: &SceneFile) -> Result<String, ron::Error> {
    let cfg = ron::ser::PrettyConfig::default()
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME)
        .struct_names(true);
    ron::ser::to_string_pretty(raw, cfg)
}

/// Parse RON text into the raw scene (implicit `Some`).
pub fn parse_scene(text: &str, file: &str) -> Result<SceneFile, SceneError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<SceneFile>(text)
        .map_err(|e| {
            let (line, col) = (e.span.start.line, e.span.start.col);
            let mut message = e.code.to_string();
            if let Some(field) = field_near(text, line, col) {
                if !message.contains(&format!("`{field}`")) {
                    message = format!("{message} (in field `{field}`)");
                }
            }
            SceneError::Parse {
                file: file.to_string(),
                line,
                col,
                message,
            }
        })
}

/// The `name:` field whose value starts before `(line, col)` on that line, if any: so that
/// "Expected float" can say which field it was reading.
pub fn field_near(text: &str, line: usize, col: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let upto: String = l.chars().take(col.saturating_sub(1)).collect();
    let colon = upto.rfind(':')?;
    let name: String = upto[..colon]
        .trim_end()
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!name.is_empty()).then_some(name)
}

struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn err(
        &self,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            file: self.file.to_string(),
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
    /// A finite, strictly positive length in mm → metres.
    fn positive_mm(&self, field: impl Into<String>, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() && v > 0.0 {
            Ok(v * 1e-3)
        } else {
            Err(self.err(field, v, "must be a positive length in mm (> 0)"))
        }
    }
    fn material(&self, field: &str, l: &LayerFile) -> Result<Material, SceneError> {
        let named = match &l.material {
            Some(name) => Some(named_material(name).map_err(|e| {
                self.err(
                    format!("{field}.material"),
                    format!("{name:?}"),
                    e.to_string(),
                )
            })?),
            None => None,
        };
        let e_pa = match (l.youngs_modulus_kpa, named) {
            (Some(e), _) => {
                if !(e.is_finite() && e > 0.0) {
                    return Err(self.err(format!("{field}.youngs_modulus_kpa"), e, "must be a positive modulus in kPa (> 0)"));
                }
                e * 1e3
            }
            (None, Some(m)) => m.material.youngs_modulus_pa,
            (None, None) => {
                return Err(self.err(field, "(no material)", "give `material: \"EVA\"` (or another named material) or both `youngs_modulus_kpa` and `poisson`"))
            }
        };
        let nu = match (l.poisson, named) {
            (Some(nu), _) => nu,
            (None, Some(m)) => m.material.poisson,
            (None, None) => {
                return Err(self.err(
                    format!("{field}.poisson"),
                    "(missing)",
                    "give `poisson` in (-1, 0.5) with `youngs_modulus_kpa`",
                ))
            }
        };
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(self.err(format!("{field}.poisson"), nu, "Poisson's ratio must lie in (-1, 0.5): ν ≥ 0.5 is incompressible and cannot act as a foam layer"));
        }
        Ok(Material {
            youngs_modulus_pa: e_pa,
            poisson: nu,
        })
    }
    /// The layer's nonlinear law, `None` when linear. Initial moduli are the constrained modulus
    /// `M` of the layer's `E`, `ν` (a bonded layer is laterally confined).
    fn law(
        &self,
        field: &str,
        l: &LayerFile,
        layer: &Layer,
    ) -> Result<Option<StressStrainLaw>, SceneError> {
        let m = layer.constrained_modulus_pa();
        let law = match &l.law {
            None | Some(LawFile::Linear) => return Ok(None),
            Some(LawFile::Densifying {
                densification_strain,
            }) => StressStrainLaw::FoamDensification {
                modulus_pa: m,
                densification_strain: *densification_strain,
            },
            Some(LawFile::ExponentialTissue { stiffening }) => StressStrainLaw::ExponentialTissue {
                initial_modulus_pa: m,
                stiffening: *stiffening,
            },
            Some(LawFile::Table { strain, stress_kpa }) => StressStrainLaw::Table {
                strain: strain.clone(),
                stress_pa: stress_kpa.iter().map(|s| s * 1e3).collect(),
            },
        };
        law.validate().map_err(|e| {
            self.err(
                format!("{field}.law"),
                format!("{:?}", l.law),
                e.to_string(),
            )
        })?;
        Ok(Some(law))
    }

    fn layer(&self, field: &str, l: &LayerFile) -> Result<Layer, SceneError> {
        let material = self.material(field, l)?;
        let thickness_m = self.positive_mm(format!("{field}.thickness_mm"), l.thickness_mm)?;
        Ok(Layer {
            youngs_modulus_pa: material.youngs_modulus_pa,
            poisson: material.poisson,
            thickness_m,
        })
    }
}

/// Validate a raw scene into SI.
pub fn validate(raw: &SceneFile, file: &str) -> Result<Scene, SceneError> {
    let ck = Check { file };
    let length_m = ck.positive_mm("limb.length_mm", raw.limb.length_mm)?;
    if raw.limb.sections.is_empty() {
        return Err(ck.err(
            "limb.sections",
            "[]",
            "give at least one cross-section, e.g. (axial_mm: 0.0, radius_mm: 55.0)",
        ));
    }
    let mut stations = Vec::with_capacity(raw.limb.sections.len());
    for (i, s) in raw.limb.sections.iter().enumerate() {
        let f = format!("limb.sections[{i}]");
        if !(s.axial_mm.is_finite() && s.axial_mm >= 0.0 && s.axial_mm <= raw.limb.length_mm) {
            return Err(ck.err(
                format!("{f}.axial_mm"),
                s.axial_mm,
                format!("must lie on the segment, in [0, {}] mm", raw.limb.length_mm),
            ));
        }
        if let Some(prev) = i.checked_sub(1).map(|j| &raw.limb.sections[j]) {
            if !(s.axial_mm > prev.axial_mm) {
                return Err(ck.err(
                    format!("{f}.axial_mm"),
                    s.axial_mm,
                    format!(
                        "sections must be in increasing axial order (previous at {} mm)",
                        prev.axial_mm
                    ),
                ));
            }
        }
        let (a, b) = match (s.radius_mm, s.semi_axes_mm) {
            (Some(r), None) => {
                let r = ck.positive_mm(format!("{f}.radius_mm"), r)?;
                (r, r)
            }
            (None, Some((a, b))) => (
                ck.positive_mm(format!("{f}.semi_axes_mm.0"), a)?,
                ck.positive_mm(format!("{f}.semi_axes_mm.1"), b)?,
            ),
            _ => {
                return Err(ck.err(
                    f,
                    "(radius)",
                    "give exactly one of `radius_mm` or `semi_axes_mm: (x, y)`",
                ))
            }
        };
        stations.push(Station {
            z_m: s.axial_mm * 1e-3,
            a_m: a,
            b_m: b,
        });
    }
    let limb = LimbSurface::new(length_m, stations)
        .map_err(|e| ck.err("limb", "(sections)", e.to_string()))?;
    let tissue = match &raw.limb.tissue {
        Some(t) => Some(ck.layer("limb.tissue", t)?),
        None => None,
    };
    let tissue_law = match (&raw.limb.tissue, &tissue) {
        (Some(t), Some(layer)) => ck.law("limb.tissue", t, layer)?,
        _ => None,
    };

    if raw.cuffs.is_empty() {
        return Err(ck.err("cuffs", "[]", "give at least one cuff"));
    }
    let mut cuffs: Vec<CuffSpec> = Vec::with_capacity(raw.cuffs.len());
    for (i, c) in raw.cuffs.iter().enumerate() {
        let f = format!("cuffs[{i}]");
        if c.name.trim().is_empty() {
            return Err(ck.err(format!("{f}.name"), "\"\"", "give the cuff a name"));
        }
        if cuffs.iter().any(|o| o.name == c.name) {
            return Err(ck.err(
                format!("{f}.name"),
                format!("{:?}", c.name),
                "cuff names must be unique",
            ));
        }
        let width_m = ck.positive_mm(format!("{f}.width_mm"), c.width_mm)?;
        let shell_radius_m = ck.positive_mm(format!("{f}.shell_radius_mm"), c.shell_radius_mm)?;
        let shell_thickness_m = ck.positive_mm(
            format!("{f}.shell_thickness_mm"),
            c.shell_thickness_mm.unwrap_or(4.0),
        )?;
        if !(c.wrap_angle_deg.is_finite() && c.wrap_angle_deg > 0.0 && c.wrap_angle_deg < 360.0) {
            return Err(ck.err(
                format!("{f}.wrap_angle_deg"),
                c.wrap_angle_deg,
                "must lie in (0, 360) degrees",
            ));
        }
        if !c.facing_angle_deg.is_finite() {
            return Err(ck.err(
                format!("{f}.facing_angle_deg"),
                c.facing_angle_deg,
                "must be a finite angle in degrees",
            ));
        }
        let standoff_m = match c.standoff_mm {
            Some(s) if !s.is_finite() => {
                return Err(ck.err(
                    format!("{f}.standoff_mm"),
                    s,
                    "must be a finite length in mm",
                ))
            }
            Some(s) => s * 1e-3,
            None => 0.0,
        };
        let z0 = c.axial_mm - 0.5 * c.width_mm;
        let z1 = c.axial_mm + 0.5 * c.width_mm;
        if !(c.axial_mm.is_finite() && z0 >= 0.0 && z1 <= raw.limb.length_mm) {
            return Err(ck.err(
                format!("{f}.axial_mm"),
                c.axial_mm,
                format!(
                    "the cuff ({z0} to {z1} mm) must lie on the limb segment [0, {}] mm",
                    raw.limb.length_mm
                ),
            ));
        }
        if c.foam.is_empty() {
            return Err(ck.err(
                format!("{f}.foam"),
                "[]",
                "give at least one foam layer, e.g. (material: \"EVA\", thickness_mm: 5.0)",
            ));
        }
        let mut foam = Vec::with_capacity(c.foam.len());
        for (j, l) in c.foam.iter().enumerate() {
            foam.push(ck.layer(&format!("{f}.foam[{j}]"), l)?);
        }
        let foam_thickness: f64 = foam.iter().map(|l| l.thickness_m).sum();
        let foam_radius_m = shell_radius_m - foam_thickness;
        if !(foam_radius_m > 0.0) {
            return Err(ck.err(
                format!("{f}.shell_radius_mm"),
                c.shell_radius_mm,
                format!(
                    "must exceed the total foam thickness ({} mm)",
                    foam_thickness * 1e3
                ),
            ));
        }
        let k_pa_per_m = series_stiffness(foam.iter().chain(tissue.iter()))
            .map_err(|e| ck.err(format!("{f}.foam"), "(stack)", e.to_string()))?;
        let mut laws = Vec::with_capacity(foam.len());
        for (j, (lf, layer)) in c.foam.iter().zip(&foam).enumerate() {
            laws.push(ck.law(&format!("{f}.foam[{j}]"), lf, layer)?);
        }
        let model = c.model.or(raw.model).unwrap_or_default();
        let spring = if laws.iter().any(|l| l.is_some()) || tissue_law.is_some() {
            if !matches!(model, Model::Auto | Model::Winkler) {
                return Err(ck.err(format!("{f}.model"), format!("{model:?}"), "nonlinear layer laws are solved on the Winkler rung in scenes: use model Winkler or Auto"));
            }
            let as_nonlinear = |layer: &Layer, law: &Option<StressStrainLaw>| NonlinearLayer {
                law: law.clone().unwrap_or(StressStrainLaw::Linear {
                    modulus_pa: layer.constrained_modulus_pa(),
                }),
                thickness_m: layer.thickness_m,
            };
            let mut layers: Vec<NonlinearLayer> = foam
                .iter()
                .zip(&laws)
                .map(|(l, law)| as_nonlinear(l, law))
                .collect();
            if let Some(t) = &tissue {
                layers.push(as_nonlinear(t, &tissue_law));
            }
            let total: f64 = layers.iter().map(|l| l.thickness_m).sum();
            SpringLaw::from_stack(&SeriesStack { layers }, total)
        } else {
            SpringLaw::Linear { k_pa_per_m }
        };
        let edge_flare_m = match c.edge_flare_mm {
            None => 0.0,
            Some(r) if r.is_finite() && r >= 0.0 && r < 0.5 * c.width_mm && r < c.shell_thickness_mm.unwrap_or(4.0) => r * 1e-3,
            Some(r) => {
                return Err(ck.err(
                    format!("{f}.edge_flare_mm"),
                    r,
                    format!("the flare radius must lie in [0, {}) mm: under half the width and under the shell thickness (the shell's edge rolls round it)", (0.5 * c.width_mm).min(c.shell_thickness_mm.unwrap_or(4.0))),
                ))
            }
        };
        let facing_rad = c.facing_angle_deg.to_radians();
        let wrap_rad = c.wrap_angle_deg.to_radians();
        // Mount: the foam apex sits `standoff` outside the widest limb section under the cuff.
        let rho = limb.max_radius_towards(z0 * 1e-3, z1 * 1e-3, facing_rad);
        let dir = cuff_geometry::math::Vec2::new(facing_rad.cos(), facing_rad.sin());
        let surface = CuffSurface {
            centre_m: dir * (rho + standoff_m - foam_radius_m),
            foam_radius_m,
            facing_rad,
            wrap_rad,
            z_centre_m: c.axial_mm * 1e-3,
            width_m,
        };
        let (n_arc, n_axial) = match raw.fidelity {
            Resolution::Cells { arc, axial } => (arc, axial),
            preset => cell_counts_for_size(&surface, preset.fidelity().cuff_cell_size_m()),
        };
        for (name, n) in [("arc", n_arc), ("axial", n_axial)] {
            if n == 0 || n > MAX_CELLS_PER_DIRECTION {
                return Err(ck.err(
                    format!("fidelity.Cells.{name}"),
                    n,
                    format!("cell counts must lie in 1..={MAX_CELLS_PER_DIRECTION}"),
                ));
            }
        }
        cuffs.push(CuffSpec {
            name: c.name.clone(),
            surface,
            shell_radius_m,
            shell_thickness_m,
            foam,
            k_pa_per_m,
            model,
            spring,
            edge_flare_m,
            n_arc,
            n_axial,
            clamp_strap: None,
        });
    }
    let total: usize = cuffs.iter().map(|c| c.n_arc * c.n_axial).sum();
    if total > MAX_CELLS_TOTAL {
        return Err(ck.err("fidelity", total, format!("the scene would need {total} cells; the memory cap is {MAX_CELLS_TOTAL} (about 1 GB): use fewer cells")));
    }

    let mut straps: Vec<StrapSpec> = Vec::with_capacity(raw.straps.len());
    for (i, s) in raw.straps.iter().enumerate() {
        let f = format!("straps[{i}]");
        let cuff = cuffs.iter().position(|c| c.name == s.cuff).ok_or_else(|| {
            ck.err(
                format!("{f}.cuff"),
                format!("{:?}", s.cuff),
                format!(
                    "no cuff of that name; cuffs: {}",
                    cuffs
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        let width_m = ck.positive_mm(format!("{f}.width_mm"), s.width_mm)?;
        if !(s.tension_n.is_finite() && s.tension_n >= 0.0) {
            return Err(ck.err(
                format!("{f}.tension_n"),
                s.tension_n,
                "strap tension must be ≥ 0 N",
            ));
        }
        let friction = s.friction.unwrap_or(0.0);
        if !(friction.is_finite() && (0.0..=3.0).contains(&friction)) {
            return Err(ck.err(
                format!("{f}.friction"),
                friction,
                "a strap friction coefficient must lie in [0, 3]",
            ));
        }
        let axial_stiffness_n = s.axial_stiffness_n.unwrap_or(DEFAULT_STRAP_EA_N);
        if !(axial_stiffness_n.is_finite() && axial_stiffness_n > 0.0) {
            return Err(ck.err(
                format!("{f}.axial_stiffness_n"),
                axial_stiffness_n,
                "the band's axial stiffness EA must be > 0 N",
            ));
        }
        let pad = match &s.pad {
            Some(p) => {
                let width_m = ck.positive_mm(format!("{f}.pad.width_mm"), p.width_mm)?;
                let lf = LayerFile {
                    material: p.material.clone(),
                    youngs_modulus_kpa: p.youngs_modulus_kpa,
                    poisson: p.poisson,
                    thickness_mm: p.thickness_mm,
                    law: None,
                };
                Some(PadSpec {
                    width_m,
                    layer: ck.layer(&format!("{f}.pad"), &lf)?,
                })
            }
            None => None,
        };
        let clamp = match &s.clamp {
            None => None,
            Some(name) => {
                let field = format!("{f}.clamp");
                let ci = cuffs.iter().position(|c| &c.name == name).ok_or_else(|| {
                    ck.err(
                        &field,
                        format!("{name:?}"),
                        "no cuff of that name: name the floating clamp shell's cuff",
                    )
                })?;
                if ci == cuff {
                    return Err(ck.err(
                        &field,
                        format!("{name:?}"),
                        "the clamp must be another cuff than the one the strap is anchored on",
                    ));
                }
                if let Some(other) = cuffs[ci].clamp_strap {
                    return Err(ck.err(
                        &field,
                        format!("{name:?}"),
                        format!(
                            "that clamp is already closed by strap {:?}: one strap per clamp",
                            straps[other].name
                        ),
                    ));
                }
                if s.pad.is_some() {
                    return Err(ck.err(format!("{f}.pad"), "(pad)", "a strap over a clamp shell does not touch the skin: remove the pad (the clamp's foam is the pad)"));
                }
                if !matches!(cuffs[ci].model, Model::Auto | Model::Winkler) {
                    return Err(ck.err(format!("cuffs[{ci}].model"), format!("{:?}", cuffs[ci].model), "a floating clamp shell is solved on the Winkler rung: use model Winkler or Auto"));
                }
                cuffs[ci].clamp_strap = Some(i);
                Some(ci)
            }
        };
        straps.push(StrapSpec {
            name: s
                .name
                .clone()
                .unwrap_or_else(|| format!("strap {}", cuffs[cuff].name)),
            cuff,
            width_m,
            tension_n: s.tension_n,
            friction,
            pulled_edge: s.pulled_edge.unwrap_or_default(),
            axial_stiffness_n,
            pad,
            clamp,
        });
    }

    for (i, s) in straps.iter().enumerate() {
        if cuffs[s.cuff].is_floating() {
            return Err(ck.err(
                format!("straps[{i}].cuff"),
                format!("{:?}", cuffs[s.cuff].name),
                "that cuff is a floating clamp shell: anchor the strap on a shell fixed to the exo",
            ));
        }
    }

    let ramp_steps = raw.ramp_steps.unwrap_or(10);
    if !(1..=10_000).contains(&ramp_steps) {
        return Err(ck.err("ramp_steps", ramp_steps, "must lie in 1..=10000"));
    }
    let mut free = [false; 6];
    match &raw.free_dofs {
        Some(list) => {
            if list.is_empty() {
                return Err(ck.err("free_dofs", "[]", "free at least one DOF, e.g. [X, Y]"));
            }
            for d in list {
                free[d.index()] = true;
            }
        }
        None => {
            free[0] = true;
            free[1] = true;
            if cuffs.iter().filter(|c| !c.is_floating()).count() >= 2 {
                free[3] = true;
                free[4] = true;
            }
        }
    }
    let pivot_m = match raw.pivot_mm {
        Some((x, y, z)) if [x, y, z].iter().all(|v| v.is_finite()) => {
            cuff_geometry::math::Vec3::new(x, y, z) * 1e-3
        }
        Some(p) => {
            return Err(ck.err("pivot_mm", format!("{p:?}"), "must be a finite point in mm"))
        }
        None => cuff_geometry::math::Vec3::zeros(),
    };
    let skin_friction = raw.skin_friction.unwrap_or(DEFAULT_SKIN_FRICTION);
    if !(skin_friction.is_finite() && skin_friction > 0.0 && skin_friction <= 3.0) {
        return Err(ck.err(
            "skin_friction",
            skin_friction,
            "the foam–skin friction coefficient must lie in (0, 3]",
        ));
    }
    let mut load_cases: Vec<LoadCase> = Vec::with_capacity(raw.load_cases.len());
    for (i, l) in raw.load_cases.iter().enumerate() {
        let f = format!("load_cases[{i}]");
        let v3 = |field: &str,
                  v: Option<(f64, f64, f64)>,
                  scale: f64|
         -> Result<cuff_geometry::math::Vec3, SceneError> {
            let (x, y, z) = v.unwrap_or((0.0, 0.0, 0.0));
            if [x, y, z].iter().all(|c| c.is_finite()) {
                Ok(cuff_geometry::math::Vec3::new(x, y, z) * scale)
            } else {
                Err(ck.err(
                    format!("{f}.{field}"),
                    format!("({x}, {y}, {z})"),
                    "must be finite",
                ))
            }
        };
        if l.name.trim().is_empty() || load_cases.iter().any(|o| o.name == l.name) {
            return Err(ck.err(
                format!("{f}.name"),
                format!("{:?}", l.name),
                "give each load case a unique, non-empty name",
            ));
        }
        let point_m = match (&l.at_cuff, l.at_mm) {
            (Some(_), Some(_)) => {
                return Err(ck.err(
                    format!("{f}.at_cuff"),
                    "(both)",
                    "give `at_cuff` or `at_mm`, not both",
                ))
            }
            (Some(name), None) => {
                let c = cuffs.iter().find(|c| &c.name == name).ok_or_else(|| {
                    ck.err(
                        format!("{f}.at_cuff"),
                        format!("{name:?}"),
                        "no cuff of that name",
                    )
                })?;
                cuff_geometry::math::Vec3::new(0.0, 0.0, c.surface.z_centre_m)
            }
            (None, p) => v3("at_mm", p, 1e-3)?,
        };
        load_cases.push(LoadCase {
            name: l.name.clone(),
            force_n: v3("force_n", l.force_n, 1.0)?,
            point_m,
            moment_nm: v3("moment_nm", l.moment_nm, 1.0)?,
        });
    }
    let spring_curves = match &raw.spring_curves {
        Some(sc) => {
            let points = sc.points.unwrap_or(81);
            if !(5..=10_001).contains(&points) {
                return Err(ck.err("spring_curves.points", points, "must lie in 5..=10001"));
            }
            let range_m = match sc.range_mm {
                Some(r) => Some(ck.positive_mm("spring_curves.range_mm", r)?),
                None => None,
            };
            let range_rad = match sc.range_deg {
                Some(r) if r.is_finite() && r > 0.0 && r < 90.0 => Some(r.to_radians()),
                Some(r) => {
                    return Err(ck.err("spring_curves.range_deg", r, "must lie in (0, 90) degrees"))
                }
                None => None,
            };
            Some(SpringCurveSpec {
                points: points | 1,
                range_m,
                range_rad,
            })
        }
        None => None,
    };
    let mut sensors: Vec<SensorSpec> = Vec::with_capacity(raw.sensors.len());
    for (i, se) in raw.sensors.iter().enumerate() {
        let f = format!("sensors[{i}]");
        let cuff = cuffs
            .iter()
            .position(|c| c.name == se.cuff)
            .ok_or_else(|| {
                ck.err(
                    format!("{f}.cuff"),
                    format!("{:?}", se.cuff),
                    "no cuff of that name",
                )
            })?;
        if se.name.trim().is_empty() || sensors.iter().any(|o| o.name == se.name) {
            return Err(ck.err(
                format!("{f}.name"),
                format!("{:?}", se.name),
                "give each sensor a unique, non-empty name",
            ));
        }
        for (name, n) in [("rows", se.rows), ("cols", se.cols)] {
            if !(1..=1024).contains(&n) {
                return Err(ck.err(
                    format!("{f}.{name}"),
                    n,
                    "sensel counts must lie in 1..=1024",
                ));
            }
        }
        let row_spacing_m = ck.positive_mm(format!("{f}.row_spacing_mm"), se.row_spacing_mm)?;
        let col_spacing_m = ck.positive_mm(format!("{f}.col_spacing_mm"), se.col_spacing_mm)?;
        let finite = |field: &str, v: Option<f64>| -> Result<f64, SceneError> {
            let v = v.unwrap_or(0.0);
            if v.is_finite() {
                Ok(v)
            } else {
                Err(ck.err(format!("{f}.{field}"), v, "must be finite"))
            }
        };
        sensors.push(SensorSpec {
            name: se.name.clone(),
            cuff,
            placement: SensorPlacement {
                centre_m: [
                    finite("arc_mm", se.arc_mm)? * 1e-3,
                    finite("axial_mm", se.axial_mm)? * 1e-3,
                ],
                angle_rad: finite("angle_deg", se.angle_deg)?.to_radians(),
                rows: se.rows,
                cols: se.cols,
                row_spacing_m,
                col_spacing_m,
            },
        });
    }
    Ok(Scene {
        name: raw.name.clone().unwrap_or_else(|| file.to_string()),
        limb,
        tissue,
        cuffs,
        straps,
        fidelity: raw.fidelity.fidelity(),
        ramp_steps,
        free,
        pivot_m,
        skin_friction,
        load_cases,
        spring_curves,
        sensors,
    })
}
