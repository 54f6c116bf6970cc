//! A conforming shell: `shape: Conforming(standoff_mm, relief: [..], reduction: [..],
//! wrap_flare_mm, wrap_flare_length_mm, end_flare_mm, end_flare_length_mm)`, its numbers in range, as the free-form foam surface
//! about the limb axis ([`cuff_geometry::conforming::ConformingSurface`]) with its
//! rectification ([`cuff_geometry::rectify`]).
//!
//! The stages: the standoff (here), each relief ([`relief`]: its centre on the cuff, or found
//! at a named bone or the thinnest tissue), each reduction and the wrap flare ([`reduction`]),
//! then the printable checks on the whole surface ([`printable`]): no place pressed deeper than
//! the foam stack and the tissue there allow, no fold of the shell's offset. Neither the
//! standoff nor a loaded relief (with the standoff) presses deeper than the foam stack,
//! `s + min(D, 0) > −Σ h_foam`: deeper, and the shell itself would stand in the skin.

mod printable;
mod reduction;
use reduction::Flare;
mod relief;

use super::super::check::Check;
use super::super::limb::LimbSpec;
use super::super::{MAX_RELIEFS, STANDOFF_MM};
use super::CuffSite;
use crate::error::SceneError;
use crate::scene::file::{CuffFile, ShapeFile};
use crate::scene::spec::ShellShape;
use cuff_geometry::conforming::ConformingSurface;
use cuff_geometry::cuff_grid::CuffSurface;
use cuff_geometry::rectify::Rectification;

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
        reduction,
        wrap_flare_mm,
        wrap_flare_length_mm,
        end_flare_mm,
        end_flare_length_mm,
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
    for (name, n) in [("relief", relief.len()), ("reduction", reduction.len())] {
        if n > MAX_RELIEFS {
            return Err(ck.err(
                format!("{g}.{name}"),
                n,
                format!("at most {MAX_RELIEFS} of them"),
            ));
        }
    }
    let mut reliefs = Vec::with_capacity(relief.len());
    for (k, r) in relief.iter().enumerate() {
        let h = format!("{g}.relief[{k}]");
        reliefs.push(relief::validate_relief(
            ck,
            &h,
            r,
            *standoff_mm,
            c,
            limb,
            at,
        )?);
    }
    let mut reductions = Vec::with_capacity(reduction.len());
    for (k, r) in reduction.iter().enumerate() {
        let h = format!("{g}.reduction[{k}]");
        reductions.push(reduction::validate_reduction(ck, &h, r, c, at)?);
    }
    let skin_at_facing = limb.surface.radius_at(at.facing_rad, at.z_centre_m).r_m + standoff_m;
    let wrap_flare = reduction::validate_flare(
        ck,
        &g,
        Flare::Wrap,
        (*wrap_flare_mm, *wrap_flare_length_mm),
        0.5 * at.wrap_rad * skin_at_facing,
    )?;
    let end_flare = reduction::validate_flare(
        ck,
        &g,
        Flare::End,
        (*end_flare_mm, *end_flare_length_mm),
        0.5 * at.width_m,
    )?;
    let surface = ConformingSurface {
        limb: limb.surface.clone(),
        standoff_m,
        reliefs,
        rectification: Rectification {
            reductions,
            wrap_flare,
            end_flare,
        },
        facing_rad: at.facing_rad,
        wrap_rad: at.wrap_rad,
        z_centre_m: at.z_centre_m,
        width_m: at.width_m,
    };
    surface
        .check()
        .map_err(|e| ck.err(g.clone(), "Conforming(..)", e.to_string()))?;
    if !(surface.reliefs.is_empty() && surface.rectification.is_empty()) {
        printable::check_press_in(ck, &g, &surface, limb, at)?;
        printable::check_folds(ck, &g, &surface, at)?;
    }
    Ok((surface.equivalent_arc(), ShellShape::Conforming(surface)))
}
