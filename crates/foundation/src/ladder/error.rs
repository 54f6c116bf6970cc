//! Errors of the model ladder: what the caller got wrong, said so they can fix it.
//!
//! "The call was wrong" is an `Err(LadderError)`; "the solver stopped early" is a
//! [`crate::SolveStatus`] inside an `Ok` result.

use thiserror::Error;

/// Everything that can make an indentation experiment refuse to run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LadderError {
    /// A field is outside its valid range. `field` is the name as written in the case file.
    #[error("`{field}` = {value} is invalid: it must be {valid}")]
    InvalidField {
        field: String,
        value: f64,
        valid: String,
    },
    /// A model was asked for a body or indenter it cannot represent.
    #[error("model {model} cannot solve this case: {reason}")]
    Unsupported { model: String, reason: String },
    /// The contact grew past what the indenter geometry can carry (e.g. past a sphere's equator).
    #[error("the contact reached the edge of the indenter ({reason}); use a larger radius or a smaller depth")]
    ContactBeyondIndenter { reason: String },
    /// A convex sub-problem could not be solved (the solver's own status is quoted).
    #[error("the {what} solve failed: {status}")]
    SolverFailed { what: String, status: String },
}
