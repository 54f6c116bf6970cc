//! One relief `cuffs[i].shape.relief[k]`: its centre on the cuff — written as `arc_deg`, or
//! found `at` a named bone or the thinnest tissue under the cuff's wrap
//! ([`cuff_geometry::rectify::thinnest_tissue`]) on its `axial_mm` (default the mid-plane) —
//! a bone named as the limb names it, a scan's body also by its short name (`"body 3"`) —
//! its radius and depth in range, a load no deeper (with the standoff) than the foam stack.

use super::super::super::check::Check;
use super::super::super::limb::LimbSpec;
use super::super::super::{RELIEF_DEPTH_MM, RELIEF_RADIUS_MM};
use super::super::CuffSite;
use crate::error::SceneError;
use crate::scene::file::{CuffFile, ReliefAtFile, ReliefFile};
use cuff_geometry::conforming::Relief;
use cuff_geometry::limb::bones::BoneShape;
use cuff_geometry::rectify::thinnest_tissue;

/// Samples round the wrap of the thinnest-tissue search before its refinement (≈ 0.5° on a
/// 180° wrap).
const TISSUE_SEARCH_SAMPLES: usize = 360;

/// One relief `h` (module docs).
pub(super) fn validate_relief(
    ck: &Check<'_>,
    h: &str,
    r: &ReliefFile,
    standoff_mm: f64,
    c: &CuffFile,
    limb: &LimbSpec,
    at: &CuffSite,
) -> Result<Relief, SceneError> {
    let half_width = 0.5 * c.width_mm;
    let axial_mm = r.axial_mm.unwrap_or(0.0);
    if !(axial_mm.is_finite() && axial_mm.abs() <= half_width) {
        return Err(ck.err(
            format!("{h}.axial_mm"),
            axial_mm,
            format!("the relief's centre must lie on the shell: within ±{half_width} mm of its mid-plane (half its width)"),
        ));
    }
    let arc_rad = match (&r.at, r.arc_deg) {
        (Some(_), Some(a)) => {
            return Err(ck.err(
                format!("{h}.arc_deg"),
                a,
                "give either arc_deg or at (a place found on the limb), not both",
            ))
        }
        (None, None) => {
            return Err(ck.err(
                format!("{h}.arc_deg"),
                "(missing)",
                "give arc_deg (from the facing) or at: Bone(\"tibia\") / ThinnestTissue",
            ))
        }
        (None, Some(a)) => arc_on_wrap(ck, h, a, c)?,
        (Some(place), None) => found_arc(ck, h, place, limb, at, axial_mm * 1e-3)?,
    };
    let radius_m = ck.length_mm(format!("{h}.radius_mm"), r.radius_mm, &RELIEF_RADIUS_MM)?;
    let depth_m = ck.bounded(
        format!("{h}.depth_mm"),
        r.depth_mm,
        &RELIEF_DEPTH_MM,
        "must be a finite length in mm",
    )? * 1e-3;
    let foam_mm = at.foam_thickness_m * 1e3;
    if standoff_mm + r.depth_mm.min(0.0) <= -foam_mm {
        return Err(ck.err(
            format!("{h}.depth_mm"),
            r.depth_mm,
            format!("a loaded relief may press less than the foam stack ({foam_mm} mm, less the standoff {standoff_mm} mm) into the skin, or the shell would stand in it"),
        ));
    }
    Ok(Relief {
        arc_rad,
        axial_m: axial_mm * 1e-3,
        radius_m,
        depth_m,
    })
}

/// A written `arc_deg` within the wrap, in radians.
fn arc_on_wrap(ck: &Check<'_>, h: &str, arc_deg: f64, c: &CuffFile) -> Result<f64, SceneError> {
    let half_wrap = 0.5 * c.wrap_angle_deg;
    if !(arc_deg.is_finite() && arc_deg.abs() <= half_wrap) {
        return Err(ck.err(
            format!("{h}.arc_deg"),
            arc_deg,
            format!("the relief's centre must lie on the shell: within ±{half_wrap} degrees of its facing (half its wrap)"),
        ));
    }
    Ok(arc_deg.to_radians())
}

/// Whether a bone called `full` is the one the file calls `wanted`: its name, or a scan body's
/// name without its triangle count (`"body 3"` for `"body 3 (7362 triangles)"`).
fn names(full: &str, wanted: &str) -> bool {
    full == wanted
        || full
            .strip_prefix(wanted)
            .is_some_and(|rest| rest.starts_with(" ("))
}

/// The arc angle from the facing (rad) where the tissue over the named bone (or any bone) is
/// thinnest under the wrap, on the plane `axial_m` from the mid-plane.
fn found_arc(
    ck: &Check<'_>,
    h: &str,
    place: &ReliefAtFile,
    limb: &LimbSpec,
    at: &CuffSite,
    axial_m: f64,
) -> Result<f64, SceneError> {
    let field = format!("{h}.at");
    let written = match place {
        ReliefAtFile::Bone(name) => format!("Bone({name:?})"),
        ReliefAtFile::ThinnestTissue => "ThinnestTissue".to_string(),
    };
    if limb.bones.is_empty() {
        return Err(ck.err(
            field,
            written,
            "the limb has no bones to place the relief by: give the limb `bones: [..]` (or a scan with bone bodies), or place the relief by arc_deg",
        ));
    }
    let bones: Vec<BoneShape> = match place {
        ReliefAtFile::ThinnestTissue => limb.bones.clone(),
        ReliefAtFile::Bone(name) => {
            let named: Vec<BoneShape> = limb
                .bones
                .iter()
                .filter(|b| names(b.name(), name))
                .cloned()
                .collect();
            if named.is_empty() {
                let known: Vec<String> = limb
                    .bones
                    .iter()
                    .map(|b| format!("{:?}", b.name()))
                    .collect();
                return Err(ck.err(
                    field,
                    written,
                    format!(
                        "the limb has no bone of that name; its bones are {}",
                        known.join(", ")
                    ),
                ));
            }
            named
        }
    };
    let half = 0.5 * at.wrap_rad;
    let theta = (at.facing_rad - half, at.facing_rad + half);
    let z = at.z_centre_m + axial_m;
    match thinnest_tissue(&limb.surface, &bones, theta, z, TISSUE_SEARCH_SAMPLES) {
        Some((t, _)) => Ok(t - at.facing_rad),
        None => Err(ck.err(
            field,
            written,
            "no ray from the skin under the cuff's wrap meets that bone there: place the relief by arc_deg, or face the cuff over the bone",
        )),
    }
}
