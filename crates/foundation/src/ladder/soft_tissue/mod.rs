//! The soft-tissue rung: the limb's tissue between skin and bones as a continuous elastic body
//! (finite elements of the cross-section, `cuff-tissue`), with the cuff's foam a local
//! (Winkler) layer in series.
//!
//! # Equation
//!
//! The bones are rigid and move with the limb's pose; the tissue is bonded to them; the skin
//! is loaded by the cuff's contact pressure along the cuff's normal. On a cuff's cells
//! (`grid`):
//!
//! ```text
//!     u_i = p_i / k_f + Σ_j G_ij A_j p_j ,     u_i ≥ δ_i,   p_i ≥ 0,   p_i (u_i − δ_i) = 0,
//! ```
//!
//! `δ` the rigid overlap of the limb's undeformed skin on the foam, `G` the tissue's
//! compliance condensed onto the cells (Fourier in the axis, `cuff_tissue::CellCompliance`).
//! On a cuff grid ([`grid`]) the pressure is piecewise linear between nodes a few cells apart
//! ([`basis`]) and the contact conditions hold node by node in the weak (mortar) sense: the
//! Galerkin matrix of foam and tissue on the nodes ([`galerkin`]) is dense and small, and its
//! LCP is solved exactly (`dense`). A map cannot alternate from cell to cell: a cell's
//! pressure is its nodes' blend. In plane strain ([`plane_strain`]) the cells are one row,
//! `G = G(k = 0)` per unit length, solved by the projected CG of the elastic rungs.
//!
//! Assumptions, stated: the stretch of limb under a cuff is prismatic (its mid-height
//! cross-section); each cuff feels its own pressure through the tissue, not its neighbours'
//! (their cross-coupling is left out); small strain, linear tissue; the tangential part of a
//! force oblique to the skin is dropped (`cuff_tissue::cells`).

pub mod basis;
pub(crate) mod dense;
pub mod galerkin;
pub mod grid;
pub mod plane_strain;

pub(crate) use grid::TissueGrid;

use crate::Fidelity;
use cuff_tissue::MeshSettings;

/// The nodes' spacing at each fidelity \[m\] (arc, axial): the scale the pressure is resolved
/// on (piecewise linear between nodes, [`basis`]); a grid whose cells are coarser has a node
/// at every cell.
pub fn node_spacing_m(fidelity: Fidelity) -> (f64, f64) {
    match fidelity {
        Fidelity::Fast => (4e-3, 5e-3),
        Fidelity::Balanced => (2.5e-3, 3e-3),
        Fidelity::Reference => (1.25e-3, 1.5e-3),
    }
}

/// The cross-section's mesh at each fidelity: corner spacing along the skin (midsides halve
/// it), along the bones, the largest interior edge, 25° smallest angle.
pub fn mesh_settings(fidelity: Fidelity) -> MeshSettings {
    let skin = match fidelity {
        Fidelity::Fast => 4e-3,
        Fidelity::Balanced => 2e-3,
        Fidelity::Reference => 1e-3,
    };
    MeshSettings {
        skin_spacing_m: skin,
        bone_spacing_m: 1.5 * skin,
        max_edge_m: 5.0 * skin,
        min_angle_deg: 25.0,
    }
}
