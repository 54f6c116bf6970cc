//! The optimise crate's error type: what a design space, a checkpoint or a sweep file can get
//! wrong. Each variant names the file and the field and says how to fix it.

use std::path::PathBuf;

/// A design space, checkpoint or sweep input that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SpaceError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The RON text does not parse into a design space.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        file: String,
        line: usize,
        col: usize,
        message: String,
    },
    /// A value parsed but is out of range or refers to something that does not exist.
    #[error("{file}: {field} = {value}: {expected}")]
    Invalid {
        file: String,
        field: String,
        value: String,
        expected: String,
    },
    /// The base scene the space names is itself invalid.
    #[error("base scene of {space}: {source}")]
    Scene {
        space: String,
        source: cuff_strap::SceneError,
    },
    /// A checkpoint file does not belong to this design space or does not parse.
    #[error("checkpoint {file}: {message}")]
    Checkpoint { file: String, message: String },
    /// Sweep CSV files that cannot be merged (header mismatch, duplicate or missing rows).
    #[error("{file}: {message}")]
    Merge { file: String, message: String },
    /// A sweep request that cannot be satisfied (zero designs, bad shard).
    #[error("{field} = {value}: {expected}")]
    Sweep {
        field: String,
        value: String,
        expected: String,
    },
}

impl SpaceError {
    /// The dotted path of the offending field, when the error is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            SpaceError::Invalid { field, .. } | SpaceError::Sweep { field, .. } => Some(field),
            SpaceError::Scene { source, .. } => source.field(),
            _ => None,
        }
    }
}
