//! [`Solved`]: what every rung's indentation solve returns, below both the rungs and the
//! dispatcher that calls them ([`super::indentation`]), so that neither imports the other's.

use crate::SolveStatus;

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
