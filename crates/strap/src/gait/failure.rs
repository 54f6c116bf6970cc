//! [`GaitFailure`]: why a gait sequence stopped early, with the step and the figures a caller
//! needs. `Display` gives the sentence the CLI reports.

use crate::error::{ContactFailure, RungError};
use cuff_foundation::SolveStatus;

/// What a fastener had paid out when the sequence stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct PaidOut {
    /// The strap's name.
    pub strap: String,
    /// Its pay-out so far \[m\] (> 0).
    pub payout_m: f64,
}

/// Why a gait sequence stopped before its last step.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum GaitFailure {
    /// A cuff's rung could not be set on the held copy of the scene (a prescribed DOF), before
    /// the first step.
    Rung(RungError),
    /// The step's pose equilibrium did not converge.
    Equilibrium {
        /// The step (from 1).
        step: usize,
        /// Its time \[s\].
        time_s: f64,
        /// How the equilibrium ended.
        status: SolveStatus,
        /// The force residual it reached \[N\].
        residual_n: f64,
        /// The contact or clamp failure behind it, when one ended it.
        contact: Option<ContactFailure>,
        /// The fasteners that had paid out by then.
        paid_out: Vec<PaidOut>,
    },
    /// The step converged but its pose could not be evaluated.
    Unevaluable {
        /// The step (from 1).
        step: usize,
    },
    /// Friction cannot carry the step's tangential load: the limb slides out of its cuffs.
    Slides {
        /// The step (from 1).
        step: usize,
        /// The axial force `F_z` \[N\].
        force_n: f64,
        /// The twisting moment `M_z` \[N·m\].
        moment_nm: f64,
    },
}

impl GaitFailure {
    /// The sequence's status: the equilibrium's, `ContactFailed` for a rung or a pose that
    /// cannot be evaluated, `MaxIterations` for a limb that slides.
    pub fn status(&self) -> SolveStatus {
        match self {
            GaitFailure::Rung(_) | GaitFailure::Unevaluable { .. } => SolveStatus::ContactFailed,
            GaitFailure::Equilibrium { status, .. } => *status,
            GaitFailure::Slides { .. } => SolveStatus::MaxIterations,
        }
    }
}

impl std::fmt::Display for GaitFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GaitFailure::Rung(e) => write!(f, "{e}"),
            GaitFailure::Equilibrium {
                step,
                time_s,
                status,
                residual_n,
                contact,
                paid_out,
            } => {
                write!(f, "step {step} (t = {time_s:.3} s): ")?;
                match contact {
                    Some(c) => write!(f, "{c}")?,
                    None => write!(
                        f,
                        "the pose equilibrium ended {} with residual {residual_n:.3e} N",
                        status.name()
                    )?,
                }
                if !paid_out.is_empty() {
                    let list: Vec<String> = paid_out
                        .iter()
                        .map(|p| format!("{} {:.2} mm", p.strap, p.payout_m * 1e3))
                        .collect();
                    write!(f, "; fasteners paid out so far: {} (a band that keeps paying out no longer holds the limb)", list.join(", "))?;
                }
                Ok(())
            }
            GaitFailure::Unevaluable { step } => {
                write!(f, "step {step}: the converged pose cannot be evaluated")
            }
            GaitFailure::Slides {
                step,
                force_n,
                moment_nm,
            } => write!(
                f,
                "step {step}: friction cannot carry the tangential load (F_z {force_n:.2} N, M_z {moment_nm:.3} N·m): the limb slides out of its cuffs"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_read_as_the_sentences_they_replace() {
        let eq = GaitFailure::Equilibrium {
            step: 7,
            time_s: 0.0625,
            status: SolveStatus::MaxIterations,
            residual_n: 0.01234,
            contact: None,
            paid_out: vec![PaidOut {
                strap: "upper".into(),
                payout_m: 1.5e-3,
            }],
        };
        assert_eq!(
            eq.to_string(),
            "step 7 (t = 0.062 s): the pose equilibrium ended MaxIterations with residual 1.234e-2 N; fasteners paid out so far: upper 1.50 mm (a band that keeps paying out no longer holds the limb)"
        );
        assert_eq!(eq.status(), SolveStatus::MaxIterations);
        let slides = GaitFailure::Slides {
            step: 3,
            force_n: 1.234,
            moment_nm: 0.5,
        };
        assert_eq!(slides.to_string(), "step 3: friction cannot carry the tangential load (F_z 1.23 N, M_z 0.500 N·m): the limb slides out of its cuffs");
        assert_eq!(slides.status(), SolveStatus::MaxIterations);
        assert_eq!(
            GaitFailure::Unevaluable { step: 2 }.to_string(),
            "step 2: the converged pose cannot be evaluated"
        );
    }
}
