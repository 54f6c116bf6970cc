//! The tissue under a cuff's cells when the limb has bones (issue 14, item 3's thickness map):
//! the skin point each cell faces and the distance from it to the nearest bone along the cell's
//! normal, and the peak pressure over bone (tissue thinner than [`OVER_BONE_M`]) and elsewhere.
//!
//! The skin point of a cell at `P` (limb frame, at the solved pose) with normal `N` is
//! `S = P + g N`, `g` the gap along the normal ([`LimbSurface::ray_gap`]); the thickness is
//! [`tissue_thickness_m`] from `S` along `N`'s in-plane direction.
//!
//! [`LimbSurface::ray_gap`]: cuff_geometry::limb::LimbSurface::ray_gap

use crate::scene::Scene;
use crate::solution::CuffResult;
use cuff_geometry::limb::bones::tissue_thickness_m;
use cuff_geometry::math::{Vec2, Vec3};
use cuff_geometry::pose::Pose;

/// Tissue thinner than this lies "over bone" (m): 15 mm, the default threshold.
pub const OVER_BONE_M: f64 = 0.015;

/// The tissue thickness (m) under each cell of `cuff` at `pose` (`None` for a cell whose normal
/// meets no skin or no bone); `None` altogether when the scene has no bones.
pub fn tissue_under_cells(
    scene: &Scene,
    cuff: &CuffResult,
    pose: &Pose,
) -> Option<Vec<Option<f64>>> {
    let shift = cuff
        .clamp_offset_m
        .map_or(Vec3::zeros(), |d| Vec3::new(d.x, d.y, 0.0));
    tissue_under_grid(scene, &cuff.grid, pose, shift)
}

/// [`tissue_under_cells`] for the cells of `grid` shifted by `shift` (a floating clamp's
/// offset) at `pose`.
pub(crate) fn tissue_under_grid(
    scene: &Scene,
    grid: &cuff_geometry::cuff_grid::CellGrid,
    pose: &Pose,
    shift: Vec3,
) -> Option<Vec<Option<f64>>> {
    if scene.bones.is_empty() {
        return None;
    }
    let thickness = |c: &cuff_geometry::cuff_grid::Cell| {
        let p = pose.point_to_limb(&(c.centre + shift));
        let n = pose.dir_to_limb(&c.normal);
        let g = scene.limb.ray_gap(&p, &n)?;
        let d = Vec2::new(n.x, n.y).try_normalize(0.0)?;
        tissue_thickness_m(&scene.bones, &(p + n * g.gap_m), d)
    };
    Some(grid.cells.iter().map(thickness).collect())
}

/// `(peak over bone, peak elsewhere)` (Pa) of `pressures_pa` on cells of thickness `tissue`
/// ([`tissue_under_cells`]): over bone where the tissue is thinner than [`OVER_BONE_M`].
pub fn peaks_over_bone(tissue: &[Option<f64>], pressures_pa: &[f64]) -> (f64, f64) {
    let (mut over, mut elsewhere) = (0.0f64, 0.0f64);
    for (t, &p) in tissue.iter().zip(pressures_pa) {
        match t {
            Some(t) if *t < OVER_BONE_M => over = over.max(p),
            _ => elsewhere = elsewhere.max(p),
        }
    }
    (over, elsewhere)
}
