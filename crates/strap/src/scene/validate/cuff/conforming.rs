//! A conforming shell: `shape: Conforming(standoff_mm, relief: [Relief(..)])`, its numbers in
//! range, as the free-form foam surface about the limb axis
//! ([`cuff_geometry::conforming::ConformingSurface`]).
//!
//! Beyond each field's range: a relief's centre lies on the cuff (its arc angle within the
//! wrap, its axial offset within the width), and neither the standoff nor a loaded relief (with
//! the standoff) presses deeper than the foam stack, `s + min(D, 0) > −Σ h_foam`: deeper, and the
//! shell itself would stand in the skin.

use super::super::check::Check;
use super::super::limb::LimbSpec;
use super::super::{MAX_RELIEFS, RELIEF_DEPTH_MM, RELIEF_RADIUS_MM, STANDOFF_MM};
use super::CuffSite;
use crate::error::SceneError;
use crate::scene::file::{CuffFile, ReliefFile, ShapeFile};
use crate::scene::spec::ShellShape;
use cuff_geometry::conforming::{ConformingSurface, Relief};
use cuff_geometry::cuff_grid::CuffSurface;

/// The conforming shell of cuff `f` (its equivalent arc and its shape).
pub(super) fn conforming_shell(
    ck: &Check<'_>,
    f: &str,
    c: &CuffFile,
    shape: &ShapeFile,
    limb: &LimbSpec,
    at: &CuffSite,
) -> Result<(CuffSurface, ShellShape), SceneError> {
    let ShapeFile::Conforming {
        standoff_mm,
        relief,
    } = shape;
    if let Some(s) = c.standoff_mm {
        return Err(ck.err(
            format!("{f}.standoff_mm"),
            s,
            "a conforming shell's standoff is written in its shape: Conforming(standoff_mm: ..)",
        ));
    }
    let g = format!("{f}.shape");
    let foam_mm = at.foam_thickness_m * 1e3;
    let standoff_m = ck.bounded(
        format!("{g}.standoff_mm"),
        *standoff_mm,
        &STANDOFF_MM,
        "must be a finite length in mm",
    )? * 1e-3;
    if *standoff_mm <= -foam_mm {
        return Err(ck.err(
            format!("{g}.standoff_mm"),
            standoff_mm,
            format!("a negative standoff may press less than the foam stack ({foam_mm} mm) into the skin, or the shell would stand in it"),
        ));
    }
    if relief.len() > MAX_RELIEFS {
        return Err(ck.err(
            format!("{g}.relief"),
            relief.len(),
            format!("at most {MAX_RELIEFS} reliefs"),
        ));
    }
    let mut reliefs = Vec::with_capacity(relief.len());
    for (k, r) in relief.iter().enumerate() {
        let h = format!("{g}.relief[{k}]");
        reliefs.push(validate_relief(ck, &h, r, *standoff_mm, c, foam_mm)?);
    }
    let surface = ConformingSurface {
        limb: limb.surface.clone(),
        standoff_m,
        reliefs,
        facing_rad: at.facing_rad,
        wrap_rad: at.wrap_rad,
        z_centre_m: at.z_centre_m,
        width_m: at.width_m,
    };
    surface
        .check()
        .map_err(|e| ck.err(g.clone(), "Conforming(..)", e.to_string()))?;
    Ok((surface.equivalent_arc(), ShellShape::Conforming(surface)))
}

/// One relief `h` (`cuffs[i].shape.relief[k]`): centre on the cuff, radius and depth in range,
/// a load no deeper (with the standoff) than the foam stack.
fn validate_relief(
    ck: &Check<'_>,
    h: &str,
    r: &ReliefFile,
    standoff_mm: f64,
    c: &CuffFile,
    foam_mm: f64,
) -> Result<Relief, SceneError> {
    let half_wrap = 0.5 * c.wrap_angle_deg;
    if !(r.arc_deg.is_finite() && r.arc_deg.abs() <= half_wrap) {
        return Err(ck.err(
            format!("{h}.arc_deg"),
            r.arc_deg,
            format!("the relief's centre must lie on the shell: within ±{half_wrap} degrees of its facing (half its wrap)"),
        ));
    }
    let half_width = 0.5 * c.width_mm;
    if !(r.axial_mm.is_finite() && r.axial_mm.abs() <= half_width) {
        return Err(ck.err(
            format!("{h}.axial_mm"),
            r.axial_mm,
            format!("the relief's centre must lie on the shell: within ±{half_width} mm of its mid-plane (half its width)"),
        ));
    }
    let radius_m = ck.length_mm(format!("{h}.radius_mm"), r.radius_mm, &RELIEF_RADIUS_MM)?;
    let depth_m = ck.bounded(
        format!("{h}.depth_mm"),
        r.depth_mm,
        &RELIEF_DEPTH_MM,
        "must be a finite length in mm",
    )? * 1e-3;
    if standoff_mm + r.depth_mm.min(0.0) <= -foam_mm {
        return Err(ck.err(
            format!("{h}.depth_mm"),
            r.depth_mm,
            format!("a loaded relief may press less than the foam stack ({foam_mm} mm, less the standoff {standoff_mm} mm) into the skin, or the shell would stand in it"),
        ));
    }
    Ok(Relief {
        arc_rad: r.arc_deg.to_radians(),
        axial_m: r.axial_mm * 1e-3,
        radius_m,
        depth_m,
    })
}
