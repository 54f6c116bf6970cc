//! The foundation crate's one error type: what a caller got wrong when asking for a material,
//! a layer stack, an indentation or a cuff contact, said so they can fix it.
//!
//! "The call was wrong" is an `Err(FoundationError)`; "the solver stopped early" is a
//! [`crate::SolveStatus`] inside an `Ok` result, next to its residual.

/// What a caller got wrong when asking for a material, a stack, an indentation or a contact.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FoundationError {
    /// A named material that the table does not hold.
    #[error("unknown material {name:?}; known materials: {known}")]
    UnknownMaterial {
        /// The name asked for.
        name: String,
        /// The names the table holds, comma-separated.
        known: String,
    },
    /// A modulus or thickness that must be positive was not.
    #[error("{what} must be positive and finite, got {value}")]
    NonPositive {
        /// The quantity (e.g. "layer thickness").
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A layer stack with no layers has no stiffness.
    #[error("a foam stack needs at least one layer")]
    EmptyStack,
    /// A field is outside its valid range. `field` is the name as written in the case file.
    #[error("`{field}` = {value} is invalid: it must be {valid}")]
    InvalidField {
        /// The field's name.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A model was asked for a body or indenter it cannot represent.
    #[error("model {model} cannot solve this case: {reason}")]
    Unsupported {
        /// The rung asked for.
        model: String,
        /// Why it cannot, and what to use instead.
        reason: String,
    },
    /// The contact grew past what the indenter geometry can carry (e.g. past a sphere's equator).
    #[error("the contact reached the edge of the indenter ({reason}); use a larger radius or a smaller depth")]
    ContactBeyondIndenter {
        /// Where the contact went.
        reason: String,
    },
    /// A convex sub-problem could not be solved (the solver's own status is quoted).
    #[error("the {what} solve failed: {status}")]
    SolverFailed {
        /// The sub-problem.
        what: String,
        /// The solver's status, as it reports it.
        status: String,
    },
}
