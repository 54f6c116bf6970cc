//! Cuffs a space moves along the limb (`Axial`) must not reach one another: every design keeps
//! each such cuff's axial extent clear of every other cuff's.
//!
//! Cuff `i` sweeps the axial extent `[a_lo − w_max/2, a_hi + w_max/2]`, with `[a_lo, a_hi]` its
//! `Axial` bounds (its base `axial_mm` when not moved) and `w_max` its widest width (the
//! `Width` upper bound, else its base width). Two cuffs whose base extents already overlap (an
//! anchor shell and its floating clamp, facing apart) are left to the scene's own checks.

use super::Check;
use crate::error::OptimiseError;
use crate::space::{ParamKind, Parameter};
use cuff_strap::scene::SceneFile;

/// The extent cuff `c` can sweep in a design of the space (mm): `(low, high)`.
fn swept(parameters: &[Parameter], base: &SceneFile, c: usize) -> (f64, f64) {
    let cuff = &base.cuffs[c];
    let mut centre = (cuff.axial_mm, cuff.axial_mm);
    let mut width = cuff.width_mm;
    for p in parameters.iter().filter(|p| p.cuff == c) {
        match p.kind {
            ParamKind::Axial { lower_mm, upper_mm } => centre = (lower_mm, upper_mm),
            ParamKind::Width { upper_mm, .. } => width = width.max(upper_mm),
            _ => {}
        }
    }
    (centre.0 - 0.5 * width, centre.1 + 0.5 * width)
}

/// Refuse an `Axial` parameter whose cuff could overlap another cuff along the limb.
pub(super) fn check_placement(
    parameters: &[Parameter],
    base: &SceneFile,
    ck: &Check,
) -> Result<(), OptimiseError> {
    for (i, p) in parameters.iter().enumerate() {
        let ParamKind::Axial { lower_mm, upper_mm } = p.kind else {
            continue;
        };
        let (lo, hi) = swept(parameters, base, p.cuff);
        let mine = &base.cuffs[p.cuff];
        for (j, other) in base.cuffs.iter().enumerate().filter(|(j, _)| *j != p.cuff) {
            let apart = (mine.axial_mm - other.axial_mm).abs();
            if apart < 0.5 * (mine.width_mm + other.width_mm) {
                continue; // they overlap in the base scene already
            }
            let (olo, ohi) = swept(parameters, base, j);
            if lo < ohi && olo < hi {
                return Err(ck.err(
                    format!("parameters[{i}]"),
                    format!("{lower_mm}..{upper_mm} mm"),
                    format!(
                        "cuff {:?} would sweep {lo:.1}..{hi:.1} mm along the limb and cuff {:?} \
                         {olo:.1}..{ohi:.1} mm (centre bounds ± half the widest width): narrow \
                         the bounds so the cuffs cannot overlap",
                        mine.name, other.name
                    ),
                ));
            }
        }
    }
    Ok(())
}
