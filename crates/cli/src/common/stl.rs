//! The printable STL of every cuff (`--stl` of `cuff run`, and `cuff optimise`'s best design):
//! the shell and the foam insert in mm, as [`cuff_strap::printable`] meshes them.

use crate::common::output::slug;
use cuff_strap::scene::Scene;

/// `(file name, binary STL in mm)` of every cuff's shell and foam insert.
pub(crate) fn stl_files(scene: &Scene) -> std::result::Result<Vec<(String, Vec<u8>)>, String> {
    let mut files = Vec::with_capacity(2 * scene.cuffs.len());
    for c in &scene.cuffs {
        let err =
            |e: cuff_geometry::GeometryError| format!("cuff {:?}: cannot mesh it: {e}", c.name);
        let cuff_strap::printable::CuffSolids { shell, foam } =
            cuff_strap::printable::cuff_solids(c).map_err(err)?;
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
