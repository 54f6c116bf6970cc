//! The verification crate's error type: a case file or a reference that cannot be used, or a
//! ladder solve that refused its input.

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
    /// The case file could not be parsed at all (RON's message names line and column).
    #[error("could not parse the indentation case: {0}")]
    Parse(String),
    /// The reference data could not be understood.
    #[error("could not read the reference data `{source_name}`: {reason}")]
    Reference {
        /// Where the data came from (a file name, or `built-in`).
        source_name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The ladder refused the case.
    #[error(transparent)]
    Ladder(#[from] FoundationError),
}
