//! The strap crate's error type: everything a scene can get wrong.

/// A scene that cannot be used, with where and how to fix it.
#[derive(Debug, thiserror::Error)]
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
