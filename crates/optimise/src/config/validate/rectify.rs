//! The rectification parameters of a conforming cuff (`docs/rectification.md`): `Standoff`,
//! `Reduction` (a side and band's depth), `ReliefDepth` (at a bone or the thinnest tissue) and
//! `WrapFlare` and `EndFlare`, their bounds checked against the scene's own ranges (see [`crate::config`]).

use super::super::ParameterFile;
use super::{Check, Range};
use crate::error::OptimiseError;
use crate::space::ParamKind;
use cuff_strap::scene::{BandFile, CuffFile, ReliefAtFile, ShapeFile, SideFile};

/// Largest standoff either way (mm): the scene's range.
const MAX_STANDOFF_MM: f64 = 100.0;
/// Largest reduction or relief depth either way (mm): the scene's range.
const MAX_DEPTH_MM: f64 = 100.0;
/// Largest relief radius (mm): the scene's range.
const MAX_RELIEF_RADIUS_MM: f64 = 1000.0;
/// Largest wrap flare lift (mm): the scene's range.
const MAX_WRAP_FLARE_MM: f64 = 50.0;

/// What a rectification parameter `p` (field prefix `f`) of `cuff` sets, and its column suffix.
pub(super) fn rectify_kind(
    f: &str,
    p: &ParameterFile,
    cuff: &CuffFile,
    ck: &Check,
) -> Result<(ParamKind, String), OptimiseError> {
    let conforming = || {
        match &cuff.shape {
        Some(ShapeFile::Conforming { relief, .. }) => Ok(relief),
        None => Err(ck.err(
            format!("{f}.cuff"),
            format!("{:?}", cuff.name),
            "that cuff's shell is a circular arc: reductions, reliefs and the wrap flare belong to a conforming shell (shape: Conforming(..))",
        )),
    }
    };
    let depth = Range::closed(-MAX_DEPTH_MM, MAX_DEPTH_MM);
    Ok(match p {
        ParameterFile::Standoff {
            lower_mm, upper_mm, ..
        } => {
            let range = Range::closed(-MAX_STANDOFF_MM, MAX_STANDOFF_MM);
            ck.bounds(f, "mm", (*lower_mm, *upper_mm), range)?;
            let kind = ParamKind::Standoff {
                lower_mm: *lower_mm,
                upper_mm: *upper_mm,
            };
            (kind, "standoff_mm".to_string())
        }
        ParameterFile::Reduction {
            side,
            band,
            lower_mm,
            upper_mm,
            ..
        } => {
            conforming()?;
            ck.bounds(f, "mm", (*lower_mm, *upper_mm), depth)?;
            let kind = ParamKind::Reduction {
                side: *side,
                band: *band,
                lower_mm: *lower_mm,
                upper_mm: *upper_mm,
            };
            (kind, format!("reduction_{}_mm", place_name(*side, *band)))
        }
        ParameterFile::ReliefDepth {
            at,
            radius_mm,
            lower_mm,
            upper_mm,
            ..
        } => {
            let reliefs = conforming()?;
            ck.bounds(f, "mm", (*lower_mm, *upper_mm), depth)?;
            let own = reliefs.iter().find(|r| r.at.as_ref() == Some(at));
            let radius_mm = match (radius_mm, own) {
                (Some(r), _) if r.is_finite() && *r > 0.0 && *r <= MAX_RELIEF_RADIUS_MM => *r,
                (Some(r), _) => {
                    return Err(ck.err(
                        format!("{f}.radius_mm"),
                        r,
                        format!("a relief's radius must lie in (0, {MAX_RELIEF_RADIUS_MM}] mm"),
                    ))
                }
                (None, Some(own)) => own.radius_mm,
                (None, None) => {
                    return Err(ck.err(
                        format!("{f}.radius_mm"),
                        "(missing)",
                        "the base cuff has no relief there: give the new relief's radius_mm",
                    ))
                }
            };
            let kind = ParamKind::ReliefDepth {
                at: at.clone(),
                radius_mm,
                lower_mm: *lower_mm,
                upper_mm: *upper_mm,
            };
            (kind, format!("relief_{}_depth_mm", at_name(at)))
        }
        ParameterFile::WrapFlare {
            lower_mm, upper_mm, ..
        }
        | ParameterFile::EndFlare {
            lower_mm, upper_mm, ..
        } => {
            conforming()?;
            let range = Range::closed(0.0, MAX_WRAP_FLARE_MM);
            ck.bounds(f, "mm", (*lower_mm, *upper_mm), range)?;
            let (lower_mm, upper_mm) = (*lower_mm, *upper_mm);
            match p {
                ParameterFile::WrapFlare { .. } => (
                    ParamKind::WrapFlare { lower_mm, upper_mm },
                    "wrap_flare_mm".to_string(),
                ),
                _ => (
                    ParamKind::EndFlare { lower_mm, upper_mm },
                    "end_flare_mm".to_string(),
                ),
            }
        }
        _ => unreachable_kind(f, ck)?,
    })
}

/// Not a rectification parameter: the caller's match sends only those here.
fn unreachable_kind(f: &str, ck: &Check) -> Result<(ParamKind, String), OptimiseError> {
    Err(ck.err(f, "?", "not a rectification parameter"))
}

/// `posterior`, `posterior_distal`: a reduction's place in a column name.
fn place_name(side: SideFile, band: Option<BandFile>) -> String {
    let side = format!("{side:?}").to_ascii_lowercase();
    match band {
        None | Some(BandFile::Whole) => side,
        Some(b) => format!("{side}_{}", format!("{b:?}").to_ascii_lowercase()),
    }
}

/// `tibia`, `thinnest`: a relief's place in a column name (letters, digits and `_` only).
fn at_name(at: &ReliefAtFile) -> String {
    match at {
        ReliefAtFile::Bone(name) => name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect(),
        ReliefAtFile::ThinnestTissue => "thinnest".to_string(),
    }
}
