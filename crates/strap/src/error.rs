//! The strap crate's error type: everything a scene file can get wrong.

use std::path::PathBuf;

/// A scene that cannot be used, with where and how to fix it.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("cannot read scene file {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The RON text does not parse into a scene.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        file: String,
        line: usize,
        col: usize,
        message: String,
    },
    /// A value parsed but is physically impossible or out of range.
    #[error("{file}: {field} = {value}: {expected}")]
    Invalid {
        file: String,
        field: String,
        value: String,
        expected: String,
    },
}

impl SceneError {
    /// The dotted path of the offending field, when the error is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            SceneError::Invalid { field, .. } => Some(field),
            _ => None,
        }
    }
}
