//! The population crate's one error type: what a population file, its data files, a design it
//! is applied to or a per-limb table can get wrong. Each variant names the file and the field
//! (or the line and column) and says what is expected.

/// A population input that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PopulationError {
    /// The RON text does not parse into a population.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        /// The population file's name.
        file: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        col: usize,
        /// What is wrong there.
        message: String,
    },
    /// A value parsed but is out of range or inconsistent.
    #[error("{file}: {field} = {value}: {expected}")]
    Invalid {
        /// The population file's name.
        file: String,
        /// Dotted path of the field (`model.groups[0].girths[1].sd_mm`).
        field: String,
        /// The value as written.
        value: String,
        /// What is expected instead.
        expected: String,
    },
    /// A data file the population names (a shape model's mesh) cannot be used.
    #[error("{file}: {message}")]
    Data {
        /// The data file as named in the population file.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    /// The design cannot carry this population's limbs (e.g. a shape model on an analytic limb).
    #[error("{design}: {message}")]
    Design {
        /// The design scene's name.
        design: String,
        /// Why, and what would do.
        message: String,
    },
    /// The rectification of the custom cuffs cannot run: its design space does not fit the
    /// design's custom cuff, or its budget is out of range (the message names the file and
    /// field).
    #[error("{message}")]
    Rectify {
        /// What is wrong, with the space file and its field.
        message: String,
    },
    /// A per-limb table (a shard's CSV) cannot be read or merged.
    #[error("{file}: {message}")]
    Table {
        /// The table's file name.
        file: String,
        /// What is wrong, with the line.
        message: String,
    },
}
