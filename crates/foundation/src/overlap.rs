//! The rigid overlap field of a limb on a cuff's foam surface, for the rungs of the ladder that
//! solve a contact problem over the whole grid (Pasternak, layered elastic, half-space).
//!
//! For cell `i`, `δ_i(q) = −gap_i(q)` with the analytic gap of
//! [`cuff_geometry::limb::LimbSurface::ray_gap`] (positive where the undeformed foam surface lies
//! inside the limb), and `∂δ_i/∂q = −chain_to_pose(...)` (see [`cuff_geometry::pose`]). Cells
//! whose normal ray cannot reach the limb get `δ = −∞`-like clearance ([`NO_CONTACT_M`]) and a
//! zero derivative.

use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::Vec6;
use cuff_geometry::pose::{chain_to_pose, Pose};

/// Overlap assigned to cells that cannot touch the limb (m): a clearance of one metre.
pub const NO_CONTACT_M: f64 = -1.0;

/// Fill `overlap_m[i] = δ_i` and, when given, `d_overlap[i] = ∂δ_i/∂q`, for the cells that
/// both buffers hold (the callers size them from the grid, one per cell).
pub fn overlap_field(
    limb: &LimbSurface,
    grid: &CellGrid,
    pose: &Pose,
    overlap_m: &mut [f64],
    mut d_overlap: Option<&mut [Vec6]>,
) {
    let n = overlap_m
        .len()
        .min(d_overlap.as_deref().map_or(usize::MAX, <[Vec6]>::len));
    for (i, cell) in grid.cells.iter().enumerate().take(n) {
        let p_l = pose.point_to_limb(&cell.centre);
        let n_l = pose.dir_to_limb(&cell.normal);
        match limb.ray_gap(&p_l, &n_l) {
            Some(g) => {
                overlap_m[i] = -g.gap_m;
                if let Some(d) = d_overlap.as_deref_mut() {
                    d[i] = -chain_to_pose(&cell.centre, &cell.normal, &g.d_point, &g.d_dir);
                }
            }
            None => {
                overlap_m[i] = NO_CONTACT_M;
                if let Some(d) = d_overlap.as_deref_mut() {
                    d[i] = Vec6::zeros();
                }
            }
        }
    }
}
