//! The scene format: RON text → raw file structs → validated SI structs.
//!
//! * [`file`](mod@file): the raw serde structs, as written (millimetres, kPa, degrees);
//! * [`parse`]: RON text → file structs, errors naming file:line:col and the field;
//! * [`validate`](mod@validate): file structs → [`spec`], the only place units convert and input is checked
//!   (its docs hold the table of accepted ranges);
//! * [`spec`]: the validated SI structs the solvers read.
//!
//! The library reads no files: a caller reads the text and calls [`Scene::from_str_named`].
//!
//! Field names carry their units (`radius_mm`, `thickness_mm`, `width_mm`, `tension_n`,
//! `*_angle_deg`, `youngs_modulus_kpa`, `poisson`) so external tools can edit scenes. Options may
//! be written bare (`tissue: (..)`, no `Some(..)`). Angles: the facing angle is measured in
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

// The crate gets `#![warn(missing_docs)]` once its other modules are documented; the scene is.
#![warn(missing_docs)]

pub mod file;
pub mod parse;
pub mod spec;
pub mod validate;

pub use file::{
    AxisFile, BandFile, BoneFile, BoneSectionFile, CuffFile, CycleFile, Dof, GaitFile, GaitKeyFile,
    LawFile, LayerFile, LimbFile, LoadCaseFile, PadFile, PulledEdge, ReductionFile, ReliefAtFile,
    ReliefFile, Resolution, SceneFile, SectionFile, SensorFile, ShapeFile, SideFile,
    SpringCurvesFile, StrapFile, TissueFile, UnitsFile, ViscousFile,
};
pub use parse::{field_near, parse_ron, parse_scene, to_ron, RonError};
pub use spec::{
    CuffSpec, Fastener, GaitKey, GaitMemory, GaitSpec, LoadCase, PadSpec, Scene, SensorSpec,
    ShellShape, SoftTissue, SpringCurveSpec, StrapSpec,
};
pub use validate::{
    cell_counts_for_size, gait::gait_csv_path, scan, validate, validate_inputs, validate_with,
    DEFAULT_SKIN_FRICTION, DEFAULT_STRAP_EA_N, DEFAULT_WEAR_TIME_H, MAX_CELLS_PER_DIRECTION,
    MAX_CELLS_TOTAL, SOLVE_PEAK_BYTES_PER_CELL,
};

use crate::error::SceneError;

impl Scene {
    /// Parse and validate scene text; `file` names it in errors (and names the scene when the
    /// text gives no `name`).
    pub fn from_str_named(text: &str, file: &str) -> Result<Scene, SceneError> {
        let raw = parse_scene(text, file)?;
        validate(&raw, file)
    }

    /// As [`Scene::from_str_named`], leaving out a gait sequence (for callers that want the
    /// secured state, the load cases and the spring curves only; a gait's cycle file is then
    /// not needed).
    pub fn from_str_static(text: &str, file: &str) -> Result<Scene, SceneError> {
        let mut raw = parse_scene(text, file)?;
        raw.gait = None;
        validate(&raw, file)
    }
}
