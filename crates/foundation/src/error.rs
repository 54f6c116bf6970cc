//! The foundation crate's error type (for the skeleton's materials and Winkler contact).

/// What a caller got wrong when asking for a material or a contact evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FoundationError {
    /// A named material that the table does not hold.
    #[error("unknown material {name:?}; known materials: {known}")]
    UnknownMaterial { name: String, known: String },
    /// Poisson's ratio outside the range where the constrained modulus exists.
    #[error("Poisson's ratio {value} is outside (-1, 0.5): a foam layer bonded to a shell needs -1 < ν < 0.5")]
    PoissonOutOfRange { value: f64 },
    /// A modulus or thickness that must be positive was not.
    #[error("{what} must be positive and finite, got {value}")]
    NonPositive { what: &'static str, value: f64 },
    /// A layer stack with no layers has no stiffness.
    #[error("a foam stack needs at least one layer")]
    EmptyStack,
}
