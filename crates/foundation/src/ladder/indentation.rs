//! One indentation problem in SI, solved with a given rung of the ladder (or the one `Auto`
//! picks): the shared core of `cuff indent`, the validation suite and the bench. The case file
//! that describes it lives in `cuff-verify` (`indent_case`); this module knows no file format.

use super::elastic::kernel::Compliance;
use super::elastic::{self, Control};
use super::{auto, pasternak, winkler};
use super::{Body, Indenter};
use crate::FoundationError;
use crate::{Fidelity, Model};

pub use super::solved::Solved;

/// A validated case in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidCase {
    /// The rigid indenter.
    pub indenter: Indenter,
    /// The indented body.
    pub body: Body,
    /// Depth of the indenter's lowest point below the undeformed surface \[m\].
    pub depth_m: f64,
    /// The rung to solve with, or `Auto`.
    pub model: Model,
    /// The accuracy preset.
    pub fidelity: Fidelity,
}

/// Solve a validated case with a given rung (not `Auto`), returning the raw grid solution.
pub fn solve_with(case: &ValidCase, model: Model) -> Result<Solved, FoundationError> {
    let ValidCase {
        indenter,
        body,
        depth_m,
        fidelity,
        ..
    } = case;
    match model {
        Model::Winkler => winkler::solve(indenter, body, *depth_m, *fidelity),
        Model::Pasternak => pasternak::solve(indenter, body, *depth_m, *fidelity),
        Model::LayeredElastic | Model::HalfSpace => {
            let compliance = match (model, body) {
                (Model::HalfSpace, Body::BondedLayers(_)) => {
                    let (e, nu) = body.top_material();
                    Compliance::of_body(&Body::HalfSpace {
                        youngs_modulus_pa: e,
                        poisson: nu,
                    })
                }
                (Model::LayeredElastic, Body::HalfSpace { .. }) => {
                    return Err(FoundationError::Unsupported {
                        model: "LayeredElastic".into(),
                        reason: "the body is a half-space; use model HalfSpace".into(),
                    })
                }
                _ => Compliance::of_body(body),
            };
            let guess = match indenter {
                Indenter::Sphere { .. } if matches!(compliance, Compliance::HalfSpace { .. }) => {
                    // Hertz sinks in: a ≈ √(Rδ), not the overlap √(2Rδ).
                    (indenter.radius_m() * depth_m).sqrt()
                }
                _ => indenter.overlap_half_width(*depth_m),
            };
            elastic::solve(
                indenter,
                &compliance,
                Control::Depth {
                    approach_m: *depth_m,
                },
                *fidelity,
                guess,
            )
        }
        Model::SoftTissue => Err(FoundationError::Unsupported {
            model: "SoftTissue".into(),
            reason: "the soft-tissue rung is a limb's tissue over its bones, not an indented foam body: use it in a scene with bones and a tissue block".into(),
        }),
        Model::Auto => {
            let m = auto::choose(indenter, body, *depth_m, *fidelity).model;
            solve_with(case, m)
        }
    }
}
