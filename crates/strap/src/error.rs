//! The strap crate's error type: everything a scene can get wrong.

/// A scene that cannot be used, with where and how to fix it. Serialisable, so that a
/// design's invalid scene can be kept in an optimisation checkpoint.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum SceneError {
    /// The RON text does not parse into a scene.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        /// The scene's file name, as given.
        file: String,
        /// Line of the error (from 1).
        line: usize,
        /// Column of the error (from 1).
        col: usize,
        /// What RON expected, with the field it was reading.
        message: String,
    },
    /// A value parsed but is physically impossible or out of range.
    #[error("{file}: {field} = {value}: {expected}")]
    Invalid {
        /// The scene's file name, as given.
        file: String,
        /// The dotted path of the field, e.g. `cuffs[0].foam[1].poisson`.
        field: String,
        /// The value as written.
        value: String,
        /// What is expected instead, with the valid range.
        expected: String,
    },
    /// A sensor array does not lie on its cuff's foam (or the cuff's cell grid cannot be built).
    #[error("sensor {sensor:?} on cuff {cuff:?}: {reason}")]
    Placement {
        /// The scene's file name, as given.
        file: String,
        /// The sensor's field, e.g. `sensors[0]`.
        field: String,
        /// The sensor's name.
        sensor: String,
        /// The cuff's name.
        cuff: String,
        /// Why it does not fit.
        reason: String,
    },
}

impl SceneError {
    /// The dotted path of the offending field, when the error is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            SceneError::Invalid { field, .. } | SceneError::Placement { field, .. } => Some(field),
            SceneError::Parse { .. } => None,
        }
    }
}

/// Why a cuff's soft-tissue rung could not be built at a pose (the scene is valid; the rung's
/// geometry or its tissue's numbers are not usable there).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TissueRungError {
    /// The scene has no soft tissue over bones.
    #[error("the soft-tissue rung needs bones and a `tissue` block in the limb")]
    NoSoftTissue,
    /// A scanned bone's section at the cuff's mid-height is not star-shaped about its centre.
    #[error("the scan's bone `{bone}` has no section star-shaped about its centre at the cuff's mid-height ({height_mm:.1} mm)")]
    BoneSection {
        /// The bone's name.
        bone: String,
        /// The section's height (mm, limb frame).
        height_mm: f64,
    },
    /// A cell column's normal runs along the limb axis: it has no direction in the section.
    #[error("cell column {column}'s normal runs along the limb axis")]
    NormalAlongAxis {
        /// The column (round the arc, from 0).
        column: usize,
    },
    /// Fewer than two cell columns face the skin along their normals.
    #[error("{facing} of the cuff's {columns} cell columns face the skin along their normals; the soft-tissue rung needs at least two (the cuff round the limb)")]
    ColumnsOffSkin {
        /// Columns whose normal meets the skin.
        facing: usize,
        /// Columns in all.
        columns: usize,
    },
    /// The cuff's cells cover the whole skin outline.
    #[error("the cuff wraps the whole limb: the soft-tissue rung takes cuffs that leave part of the skin free")]
    WrapsWholeLimb,
    /// The cross-section could not be meshed, factorised or condensed.
    #[error("the tissue at {height_mm:.1} mm: {source}")]
    Section {
        /// The section's height (mm, limb frame).
        height_mm: f64,
        /// What the tissue crate said.
        source: cuff_tissue::TissueError,
    },
    /// The rung's contact could not be formed.
    #[error("{0}")]
    Contact(#[from] cuff_foundation::FoundationError),
}

/// A cuff whose rung could not be set: its name and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cuff {cuff:?}: {source}")]
pub struct RungError {
    /// The cuff's name.
    pub cuff: String,
    /// Why.
    pub source: TissueRungError,
}

/// Why a cuff's contact could not be evaluated at a pose (the solve then ends `ContactFailed`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactFailure {
    /// A ladder rung could not be built, or its contact solve was called wrongly.
    #[error("{0}")]
    Rung(#[from] RungError),
    /// A floating clamp's own force balance failed.
    #[error("clamp {cuff:?}: {failure}")]
    Clamp {
        /// The clamp cuff's name.
        cuff: String,
        /// How its balance failed.
        failure: ClampFailure,
    },
}

/// Why a clamp solve failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ClampFailure {
    /// The strap cannot be routed from the host's anchors over the clamp.
    Unroutable,
    /// The strap pulls but the clamp can never reach the limb.
    NoContact,
    /// Newton stopped with this force residual (N).
    NotConverged {
        /// The force residual reached (N).
        residual_n: f64,
        /// Newton iterations taken.
        iterations: usize,
    },
}

impl std::fmt::Display for ClampFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ClampFailure::Unroutable => write!(f, "the strap cannot be routed over the clamp"),
            ClampFailure::NoContact => write!(f, "the clamp never reaches the limb"),
            ClampFailure::NotConverged {
                residual_n,
                iterations,
            } => write!(
                f,
                "the clamp's force balance did not converge: residual {residual_n:.3e} N after {iterations} iterations"
            ),
        }
    }
}
