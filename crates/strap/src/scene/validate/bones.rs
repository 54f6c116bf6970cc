//! The bones of an analytic limb: unique names, at least one section each, in increasing axial
//! order on the segment, dimensions in range, and each section inside the skin.

use super::check::section_axes;
use super::check::Check;
use super::{BONE_RADIUS_MM, POSITION_MM};
use crate::error::SceneError;
use crate::scene::file::{BoneFile, BoneSectionFile};
use cuff_geometry::limb::bones::{Bone, BoneSection, BoneShape};
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::Vec2;

/// Validate `bones` inside `skin` (an analytic limb of `length_mm`).
pub(crate) fn validate_bones(
    ck: &Check<'_>,
    bones: &[BoneFile],
    skin: &LimbSurface,
    length_mm: f64,
) -> Result<Vec<BoneShape>, SceneError> {
    let mut out: Vec<BoneShape> = Vec::with_capacity(bones.len());
    for (i, b) in bones.iter().enumerate() {
        let f = format!("limb.bones[{i}]");
        if b.name.trim().is_empty() || out.iter().any(|o| o.name() == b.name) {
            return Err(ck.err(
                format!("{f}.name"),
                format!("{:?}", b.name),
                "give each bone a unique name",
            ));
        }
        if b.sections.is_empty() {
            return Err(ck.err(format!("{f}.sections"), "[]", "give at least one section, e.g. (axial_mm: 0.0, centre_mm: (25.0, 0.0), radius_mm: 12.0)"));
        }
        let mut sections = Vec::with_capacity(b.sections.len());
        for (k, s) in b.sections.iter().enumerate() {
            let fs = format!("{f}.sections[{k}]");
            let previous = sections.last().map(|p: &BoneSection| p.z_m * 1e3);
            sections.push(validate_section(ck, &fs, s, skin, length_mm, previous)?);
        }
        let bone =
            Bone::new(&b.name, sections).map_err(|e| ck.err(f, "(sections)", e.to_string()))?;
        out.push(BoneShape::Sections(bone));
    }
    Ok(out)
}

/// One section: on the segment after the previous, centre and size in range, inside the skin.
fn validate_section(
    ck: &Check<'_>,
    f: &str,
    s: &BoneSectionFile,
    skin: &LimbSurface,
    length_mm: f64,
    previous_mm: Option<f64>,
) -> Result<BoneSection, SceneError> {
    let after = previous_mm.unwrap_or(f64::NEG_INFINITY);
    if !(s.axial_mm.is_finite()
        && s.axial_mm >= 0.0
        && s.axial_mm <= length_mm
        && s.axial_mm > after)
    {
        return Err(ck.err(
            format!("{f}.axial_mm"),
            s.axial_mm,
            format!("must lie on the segment, in [0, {length_mm}] mm, after the bone's previous section"),
        ));
    }
    let cx = ck.bounded(
        format!("{f}.centre_mm.0"),
        s.centre_mm.0,
        &POSITION_MM,
        "a position in the cross-section",
    )?;
    let cy = ck.bounded(
        format!("{f}.centre_mm.1"),
        s.centre_mm.1,
        &POSITION_MM,
        "a position in the cross-section",
    )?;
    let (a, b) = section_axes(ck, f, (s.radius_mm, s.semi_axes_mm), &BONE_RADIUS_MM)?;
    let (centre, z) = (Vec2::new(cx, cy) * 1e-3, s.axial_mm * 1e-3);
    // inside the skin: the bone's farthest point from the axis, |c| + max(a, b), within the
    // skin's radius toward its centre and its smallest radius (conservative for an ellipse)
    let skin_sec = skin.section_at(z);
    let reach = centre.norm() + a.max(b);
    let room = skin_sec
        .a_m
        .min(skin_sec.b_m)
        .max(skin.radius_at(centre.y.atan2(centre.x), z).r_m);
    // every number is in range (checked above), so `>=` is the negation of `<`; the tissue
    // mesh needs at least MIN_GAP_M of tissue over the bone
    let gap = cuff_tissue::mesh::MIN_GAP_M;
    if reach + gap >= room {
        return Err(ck.err(
            f,
            format!("centre ({}, {}) mm, size {} mm", s.centre_mm.0, s.centre_mm.1, a.max(b) * 1e3),
            format!("the bone must lie inside the skin with at least {:.1} mm of tissue over it: it reaches {:.1} mm from the axis where the skin is {:.1} mm", gap * 1e3, reach * 1e3, room * 1e3),
        ));
    }
    Ok(BoneSection {
        z_m: z,
        centre_m: centre,
        a_m: a,
        b_m: b,
    })
}
