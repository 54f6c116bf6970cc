//! The printable STL of every cuff (`--stl` of `cuff run`, and `cuff optimise`'s best design):
//! the shell and the foam insert in mm, a free-form shell's solids sampled from its foam surface.

use crate::common::output::slug;
use cuff_geometry::shell_mesh::TriMesh;
use cuff_strap::scene::Scene;

/// The node spacing of a free-form shell's printable solid (m): 0.5 mm, finer than a printer's
/// nozzle, so the facets follow the scan's 1 mm height field.
const FREEFORM_SPACING_M: f64 = 5e-4;

/// `(shell, foam)` of a conforming cuff: its foam surface sampled every
/// [`FREEFORM_SPACING_M`], the foam insert its offsets `[0, h]` and the shell `[h, h + t]`.
fn conforming_solids(
    surface: &cuff_geometry::conforming::ConformingSurface,
    c: &cuff_strap::scene::CuffSpec,
) -> Result<(TriMesh, TriMesh), cuff_geometry::GeometryError> {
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
    Ok((solids.shell, solids.foam))
}

/// `(file name, binary STL in mm)` of every cuff's shell and foam insert.
pub(crate) fn stl_files(scene: &Scene) -> std::result::Result<Vec<(String, Vec<u8>)>, String> {
    use cuff_geometry::shell_mesh::{cuff_meshes, DEFAULT_CHORD_TOLERANCE_M};
    let mut files = Vec::with_capacity(2 * scene.cuffs.len());
    for c in &scene.cuffs {
        let err =
            |e: cuff_geometry::GeometryError| format!("cuff {:?}: cannot mesh it: {e}", c.name);
        let (shell, foam) = match c.conforming() {
            Some(surface) => conforming_solids(surface, c).map_err(err)?,
            None => cuff_meshes(
                &c.surface,
                c.shell_radius_m(),
                c.shell_thickness_m,
                c.edge_flare_m,
                DEFAULT_CHORD_TOLERANCE_M,
            )
            .map_err(err)?,
        };
        let name = slug(&c.name);
        files.push((
            format!("shell_{name}.stl"),
            shell.to_stl_bytes_mm().map_err(err)?,
        ));
        files.push((
            format!("foam_{name}.stl"),
            foam.to_stl_bytes_mm().map_err(err)?,
        ));
    }
    Ok(files)
}
