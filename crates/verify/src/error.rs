//! The verification crate's one error type: a case file, a reference or a design that cannot be
//! used, a bench case that cannot be set up, or a ladder solve that refused its input.

use cuff_foundation::FoundationError;
use thiserror::Error;

/// Why an indentation case, a reference set or a validation run could not be used.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum VerifyError {
    /// A field is outside its valid range. `field` is the name as written in the case file.
    #[error("`{field}` = {value} is invalid: it must be {valid}")]
    InvalidField {
        /// The field as written in the case file.
        field: String,
        /// The offending value.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// The case file could not be parsed at all: where (1-based, as RON counts) and why.
    #[error("could not parse the indentation case: line {line}, column {column}: {message}")]
    Parse {
        /// The line of the first character RON could not read.
        line: usize,
        /// Its column.
        column: usize,
        /// What RON expected there.
        message: String,
    },
    /// The reference data could not be understood.
    #[error("could not read the reference data `{source_name}`: {reason}")]
    Reference {
        /// Where the data came from (a file name, or `built-in`).
        source_name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A design the bench needs is missing or cannot be read.
    #[error("cannot read {path}: {reason}")]
    Input {
        /// The design's file name or path.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A bench case could not be set up or solved.
    #[error("case {case}: {reason}")]
    Case {
        /// The case (a scene file name, or a study's name for it).
        case: String,
        /// What went wrong.
        reason: String,
    },
    /// The ladder refused the case.
    #[error(transparent)]
    Ladder(#[from] FoundationError),
    /// The tissue cross-section could not be built.
    #[error(transparent)]
    Tissue(#[from] cuff_tissue::TissueError),
}

/// Why the robust search could not run: preparing its limbs, or the search itself.
#[derive(Debug, Error)]
pub enum RobustError {
    /// The population's limbs could not be prepared for the robust evaluator.
    #[error(transparent)]
    Population(#[from] cuff_population::PopulationError),
    /// The search refused its space or options.
    #[error(transparent)]
    Optimise(#[from] cuff_optimise::OptimiseError),
}
