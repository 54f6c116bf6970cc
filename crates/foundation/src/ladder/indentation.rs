//! One indentation problem in SI, solved with a given rung of the ladder (or the one `Auto`
//! picks): the shared core of `cuff indent`, the validation suite and the bench. The case file
//! that describes it lives in `cuff-verify` (`indent_case`); this module knows no file format.

use super::elastic::kernel::Compliance;
use super::elastic::{self, Control};
use super::{auto, pasternak, winkler};
use super::{Body, Indenter};
use crate::FoundationError;
use crate::SolveStatus;
use crate::{Fidelity, Model};

/// A solved pressure distribution on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// Cell centres \[m\]: `x` from `−X` to `X` (plane strain) or ring radii `r ≥ 0`.
    pub positions_m: Vec<f64>,
    /// Cell pressures \[Pa\].
    pub pressure_pa: Vec<f64>,
    /// Cell widths (plane strain) or ring areas [m or m²].
    pub areas: Vec<f64>,
    /// Force [N/m in plane strain, N axisymmetric].
    pub force: f64,
    /// Largest cell pressure \[Pa\].
    pub p_max_pa: f64,
    /// Contact half-width or radius \[m\].
    pub contact_half_width_m: f64,
    /// Rigid approach \[m\].
    pub approach_m: f64,
    /// How the rung's solve ended.
    pub status: SolveStatus,
    /// Iterations of the rung's solver (1 for the explicit rungs).
    pub iterations: usize,
    /// The rung's residual: complementarity (elastic), Clarabel's primal/dual residual
    /// (Pasternak), the last relative update (nonlinear Pasternak), 0 for the explicit rungs.
    pub residual: f64,
}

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
            let (m, _) = auto::choose(indenter, body, *depth_m, *fidelity);
            solve_with(case, m)
        }
    }
}
