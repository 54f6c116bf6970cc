//! How a solve ended: the one status type of every solver in the workspace (contact solves,
//! the scene's equilibrium, load cases, the optimiser's evaluations).
//!
//! "The call was wrong" is an `Err` of the crate's error enum; "the solver stopped without an
//! answer it can stand behind" is one of these inside an `Ok` result, next to the residual and
//! the iteration count, so a caller can always report what happened.

use serde::{Deserialize, Serialize};

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolveStatus {
    /// The tolerance was met.
    Converged,
    /// The iteration budget ran out first; the result is the last iterate (see the residual).
    MaxIterations,
    /// Nothing touches: the indenter or limb does not reach the foam (zero load, non-positive
    /// depth, or a limb that never meets the foam along the pull direction).
    NoContact,
    /// A strap anchor lies inside the limb outline: the strap cannot be routed.
    StrapUnroutable,
    /// The limb is wider than the cuff's cavity and the shell wraps round it, so it cannot be
    /// put in without compressing the foam by more than half its thickness.
    DoesNotFit,
    /// A foundation contact solve rejected its input, or a floating clamp's force balance failed.
    ContactFailed,
}

impl SolveStatus {
    /// The name as written in reports and JSON (`"Converged"`, `"MaxIterations"`, …).
    pub fn name(&self) -> &'static str {
        match self {
            SolveStatus::Converged => "Converged",
            SolveStatus::MaxIterations => "MaxIterations",
            SolveStatus::NoContact => "NoContact",
            SolveStatus::StrapUnroutable => "StrapUnroutable",
            SolveStatus::DoesNotFit => "DoesNotFit",
            SolveStatus::ContactFailed => "ContactFailed",
        }
    }

    /// Whether the solve reached its tolerance.
    pub fn is_converged(&self) -> bool {
        *self == SolveStatus::Converged
    }
}
