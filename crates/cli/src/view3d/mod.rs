//! The secured pressure painted on the limb's skin: `pressure_3d.png` (the limb from the front
//! and from behind) and `limb_pressure.vtp` (the painted skin for ParaView).
//!
//! ## The skin mesh ([`surface`])
//! A `(θ, z)` grid in the limb segment frame, `θᵢ = 2π i / n_θ` (`n_θ` = 180) and rings
//! `z_j = z_lo + j (z_hi − z_lo) / n_z` at most 2 mm apart, with vertices
//!
//! ```text
//! p(θ, z) = (r(θ, z) cos θ, r(θ, z) sin θ, z),   r = the distance from the axis to the skin
//! ```
//!
//! Each `(θ, z)` quad is split into two triangles wound counter-clockwise in `(θ, z)`, so their
//! normals `∂p/∂θ × ∂p/∂z` point out of the skin; each end is closed by a fan to its axis point,
//! wound so its normal points along `∓z`. The mesh is a closed, outward solid: its signed
//! volume `Σ a · (b × c) / 6` over the triangles is the limb's volume (positive).
//!
//! ## The pressure at a vertex ([`paint`])
//! Each cuff cell's centre is carried into the limb frame by the secured pose,
//! `c_limb = c − t − θ × c` (the pose shifted by a floating clamp's offset), and seen from the
//! limb axis as `(φ, z) = (atan2(c_y, c_x), c_z)`. A cuff's cells form rows (one per axial index)
//! whose angles are unwrapped along the arc. A vertex `(θ, z)` takes the pressure of the cell
//! nearest it in angle within the row nearest it in height, if it lies inside the cuff's
//! footprint: within the rows' span extended by half a row spacing at each end, and within its
//! row's angular span extended by half a cell spacing at each end (nearest-cell lookup already
//! keeps an inner vertex within half a spacing of its cell). Binary search makes this
//! `O(V log n)` per cuff. Elsewhere the pressure is 0 and the cuff index −1. The cells' own
//! angles are used, not the shell's parametrisation, so any shell shape paints correctly.
//!
//! The vertex values are cell values, so the vertices' peak is at most the cells' peak, equal
//! when a vertex falls in the peak cell; otherwise it is the pressure of a cell within half a
//! vertex spacing plus half a cell of the peak cell (the tests check both).
//!
//! ## The picture ([`png`])
//! Orthographic views with `z` up: a point `p` lands on the screen at `(p · r̂, p_z)` with
//! depth `p · v̂`, `v̂` the unit vector towards the viewer and `r̂ = −v̂ × ẑ` screen-right. The
//! anterior view has `v̂ = +x` (screen right `+y`, the person's left in the right-handed frame
//! with `x` anterior and `z` proximal); the posterior view `v̂ = −x`. Only triangles facing the
//! viewer (`n · v̂ > 0`) are drawn, far to near (the painter's algorithm, by centroid depth),
//! each flat-shaded by Lambert's law `s = s₀ + (1 − s₀) max(0, n̂ · l̂)` with the light `l̂`
//! from the viewer's side, above and left. The triangles are filled into a pixel canvas of the
//! plotting area (a pixel whose centre lies in the triangle is painted), so neighbours meet
//! without the seams of anti-aliased polygon edges, and the canvas is copied into the chart
//! whose axes give the scale in mm. A pixel's colour is the pressure map's colour (light grey
//! where nothing presses) times `s`, of the pressure of the cell over the pixel's point of the
//! skin: `(θ, z) = Σ w_k (θ_k, z_k)` with the pixel's barycentric weights `w_k` in its triangle
//! (exact: an orthographic view maps a flat triangle affinely), looked up as for a vertex. So
//! the picture shows the cells themselves at pixel resolution; the vertices' values (the
//! `.vtp`'s field, which a viewer interpolates) sample the same lookup on the 2 mm mesh.

pub(crate) mod paint;
mod png;
pub(crate) mod surface;
mod vtp;

use crate::common::output::{write_atomic, write_atomic_with};
use anyhow::Result;
use cuff_strap::scene::Scene;
use cuff_strap::solution::Solution;
use std::path::Path;

/// The file names this module writes.
pub(crate) const PNG_FILE: &str = "pressure_3d.png";
pub(crate) const VTP_FILE: &str = "limb_pressure.vtp";

/// Write `limb_pressure.vtp` and, with `pictures`, `pressure_3d.png` into `dir`, each
/// atomically.
pub(crate) fn write(dir: &Path, scene: &Scene, sol: &Solution, pictures: bool) -> Result<()> {
    let mesh = surface::LimbMesh::of_limb(&scene.limb);
    let painter = paint::Painter::new(sol);
    let field = paint::paint(&mesh, &painter);
    let names: Vec<String> = sol.cuffs.iter().map(|c| c.name.clone()).collect();
    write_atomic(
        &dir.join(VTP_FILE),
        vtp::vtp_text(&mesh, &field, &scene.name, &names).as_bytes(),
    )?;
    if pictures {
        let peak_kpa = sol
            .cuffs
            .iter()
            .map(|c| c.metrics.peak_pa)
            .fold(0.0, f64::max)
            * 1e-3;
        let title = format!(
            "{}: pressure on the limb, secured (peak {peak_kpa:.1} kPa)",
            scene.name
        );
        write_atomic_with(&dir.join(PNG_FILE), |tmp| {
            png::pressure_3d(tmp, &mesh, &painter, peak_kpa, &title)
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
