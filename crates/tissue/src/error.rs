//! The crate's one error.

use thiserror::Error;

/// What can go wrong building or solving a tissue cross-section.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TissueError {
    /// A value outside its valid range.
    #[error("{field} = {value}: {valid}")]
    InvalidField {
        /// The field, as the caller names it.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// Outlines that cannot bound a tissue region (a bone outside the skin, bones touching).
    #[error("tissue cross-section: {0}")]
    Geometry(String),
    /// The mesher gave no usable mesh.
    #[error("tissue mesh: {0}")]
    Mesh(String),
    /// The stiffness of one axial wavenumber could not be factorised.
    #[error("tissue stiffness at axial wavenumber {wavenumber_per_m} 1/m: {reason}")]
    Factorisation {
        /// The axial wavenumber `k` \[1/m\].
        wavenumber_per_m: f64,
        /// The factoriser's message.
        reason: String,
    },
}

pub(crate) fn invalid(field: &str, value: f64, valid: &str) -> TissueError {
    TissueError::InvalidField {
        field: field.into(),
        value,
        valid: valid.into(),
    }
}
