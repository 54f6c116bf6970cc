//! The optimise crate's one error type: what a design space, a checkpoint, a sweep request or
//! the optimiser itself can get wrong. Each variant names the file and the field (or the line
//! and column) and says how to fix it.

/// A design space, checkpoint or sweep input that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OptimiseError {
    /// The RON text does not parse into a design space.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        /// The space file's name.
        file: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        col: usize,
        /// What is wrong there.
        message: String,
    },
    /// A value parsed but is out of range or refers to something that does not exist.
    #[error("{file}: {field} = {value}: {expected}")]
    Invalid {
        /// The space file's name.
        file: String,
        /// Dotted path of the field (`parameters[2].lower_mm`).
        field: String,
        /// The value as written.
        value: String,
        /// What is expected instead.
        expected: String,
    },
    /// The base scene the space names is itself invalid.
    #[error("base scene of {space}: {source}")]
    Scene {
        /// The space file's name.
        space: String,
        /// The scene's own error (boxed: it is several times the size of the other variants).
        source: Box<cuff_strap::SceneError>,
    },
    /// A checkpoint file does not belong to this design space or does not parse.
    #[error("checkpoint {file}: {message}")]
    Checkpoint {
        /// The checkpoint file's name.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    /// Sweep CSV files that cannot be merged (header mismatch, duplicate or missing rows).
    #[error("{file}: {message}")]
    Merge {
        /// The CSV file's name.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    /// A sweep or search request that cannot be satisfied (zero designs, bad shard, a budget
    /// too small to start).
    #[error("{field} = {value}: {expected}")]
    Sweep {
        /// The option (`--grid`, `--shard`, `max_evals`).
        field: String,
        /// Its value.
        value: String,
        /// What is expected instead.
        expected: String,
    },
    /// argmin rejected the search's setup (a bug rather than bad input).
    #[error("solver = argmin: the optimiser failed: {message}")]
    Solver {
        /// argmin's message.
        message: String,
    },
}

impl OptimiseError {
    /// The dotted path of the offending field, when the error is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            OptimiseError::Invalid { field, .. } | OptimiseError::Sweep { field, .. } => {
                Some(field)
            }
            OptimiseError::Scene { source, .. } => source.field(),
            _ => None,
        }
    }
}
