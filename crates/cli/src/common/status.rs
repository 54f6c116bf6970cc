//! How a solve's status reads in every output (the summary, the gait block, `cuff compare`).

use cuff_foundation::SolveStatus;

/// The status in words, with what to look at when it is not converged.
pub fn status_name(s: SolveStatus) -> &'static str {
    match s {
        SolveStatus::Converged => "converged",
        SolveStatus::MaxIterations => "not converged: Newton iteration limit reached",
        SolveStatus::StrapUnroutable => {
            "strap cannot be routed: an anchor lies inside the limb outline"
        }
        SolveStatus::NoContact => {
            "no contact: the limb never reaches the foam along the strap's pull"
        }
        SolveStatus::DoesNotFit => {
            "does not fit: the limb is wider than the cuff's cavity and the shell wraps round it (see initial_overlap_mm)"
        }
        SolveStatus::ContactFailed => "foundation contact solve failed (see contact_failure)",
    }
}
