//! The printable solids of a scene's cuffs: each cuff's rigid shell and foam insert as closed,
//! outward triangle meshes (what `cuff run --stl` and `cuff optimise` write), and the check that
//! a design can be made at all.
//!
//! An arc shell is meshed to [`DEFAULT_CHORD_TOLERANCE_M`] by
//! [`cuff_meshes`](cuff_geometry::shell_mesh::cuff_meshes). A conforming (free-form) shell's foam
//! surface is sampled every [`FREEFORM_SPACING_M`]; the insert is its offsets `[0, h]` and the
//! shell `[h, h + t]` (`h` the foam stack, `t` the shell), and
//! [`cuff_solids`](cuff_geometry::freeform_solid::cuff_solids) refuses an offset that folds any
//! quad of that sampling. The scene's validation checks folds on a coarser lattice (and forgives
//! a groove the scan itself has), so a valid scene can still be one the mesher refuses:
//! [`check_printable`] is that refusal as a [`SceneError`], for a search that must only keep
//! designs it can write.

use crate::scene::{CuffSpec, Scene};
use crate::SceneError;
use cuff_geometry::shell_mesh::{TriMesh, DEFAULT_CHORD_TOLERANCE_M};
use cuff_geometry::GeometryError;

/// The node spacing of a free-form shell's printable solid (m): 0.5 mm, finer than a printer's
/// nozzle, so the facets follow a scan's 1 mm height field.
pub const FREEFORM_SPACING_M: f64 = 5e-4;

/// A cuff's printable solids.
#[derive(Debug, Clone)]
pub struct CuffSolids {
    /// The rigid shell.
    pub shell: TriMesh,
    /// The foam insert.
    pub foam: TriMesh,
}

/// `(shell, foam)` of a conforming cuff (module docs).
fn conforming_solids(
    surface: &cuff_geometry::conforming::ConformingSurface,
    c: &CuffSpec,
) -> Result<CuffSolids, GeometryError> {
    use cuff_foundation::stack::Stack;
    use cuff_geometry::freeform_solid::{cuff_solids, SurfacePatch};
    let arc = surface.mean_radius_m() * surface.wrap_rad;
    let n_arc = ((arc / FREEFORM_SPACING_M).ceil() as usize).max(8);
    let n_axial = ((surface.width_m / FREEFORM_SPACING_M).ceil() as usize).max(2);
    let nodes = surface.nodes(n_arc, n_axial)?;
    let patch = SurfacePatch::new(
        nodes.n_arc_nodes,
        nodes.n_axial_nodes,
        nodes.points,
        nodes.normals_out,
    )?;
    let solids = cuff_solids(&patch, c.foam.thickness_m(), c.shell_thickness_m)?;
    Ok(CuffSolids {
        shell: solids.shell,
        foam: solids.foam,
    })
}

/// The printable solids of cuff `c` (module docs).
pub fn cuff_solids(c: &CuffSpec) -> Result<CuffSolids, GeometryError> {
    match c.conforming() {
        Some(surface) => conforming_solids(surface, c),
        None => {
            let (shell, foam) = cuff_geometry::shell_mesh::cuff_meshes(
                &c.surface,
                c.shell_radius_m(),
                c.shell_thickness_m,
                c.edge_flare_m,
                DEFAULT_CHORD_TOLERANCE_M,
            )?;
            Ok(CuffSolids { shell, foam })
        }
    }
}

/// Every conforming cuff of `scene` (read from `file`) can be meshed as its printable solids;
/// else the first that cannot, as `cuffs[i].shape` with the mesher's reason. Arc shells are
/// not meshed here: their validation already bounds everything their mesher checks.
pub fn check_printable(scene: &Scene, file: &str) -> Result<(), SceneError> {
    for (i, c) in scene.cuffs.iter().enumerate() {
        if let Some(surface) = c.conforming() {
            conforming_solids(surface, c).map_err(|e| SceneError::Invalid {
                file: file.to_string(),
                field: format!("cuffs[{i}].shape"),
                value: "Conforming(..)".to_string(),
                expected: format!(
                    "a shell the STL mesher can make (cuff {:?}): {e}; lengthen the control's \
                     taper or radius, or thin the foam",
                    c.name
                ),
            })?;
        }
    }
    Ok(())
}
