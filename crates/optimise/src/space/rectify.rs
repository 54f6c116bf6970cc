//! How a rectification parameter's value lands in (and is read from) a cuff of the file
//! struct (see the [`super`] module docs).

use super::ParamKind;
use cuff_strap::scene::{BandFile, CuffFile, ReductionFile, ReliefFile, ShapeFile};

/// The same band: `None` and `Whole` are both the whole width.
fn same_band(a: Option<BandFile>, b: Option<BandFile>) -> bool {
    let whole = |x: Option<BandFile>| x.unwrap_or(BandFile::Whole);
    whole(a) == whole(b)
}

/// The reduction of `reductions` over `kind`'s side and band, written by side.
fn reduction_index(reductions: &[ReductionFile], kind: &ParamKind) -> Option<usize> {
    let ParamKind::Reduction { side, band, .. } = kind else {
        return None;
    };
    reductions.iter().position(|r| {
        r.side == Some(*side)
            && same_band(r.band, *band)
            && r.axial_from_mm.is_none()
            && r.axial_to_mm.is_none()
    })
}

/// Set the value `x` (mm) of a rectification parameter on `cuff`; other kinds are left alone.
pub(super) fn set(cuff: &mut CuffFile, kind: &ParamKind, x: f64) {
    if let (ParamKind::Standoff { .. }, None) = (kind, &cuff.shape) {
        cuff.standoff_mm = Some(x);
        return;
    }
    // the config checks the other kinds name a conforming cuff
    let Some(ShapeFile::Conforming {
        standoff_mm,
        relief,
        reduction,
        wrap_flare_mm,
        end_flare_mm,
        ..
    }) = &mut cuff.shape
    else {
        return;
    };
    match kind {
        ParamKind::Standoff { .. } => *standoff_mm = x,
        ParamKind::WrapFlare { .. } => *wrap_flare_mm = x,
        ParamKind::EndFlare { .. } => *end_flare_mm = x,
        ParamKind::Reduction { side, band, .. } => match reduction_index(reduction, kind) {
            Some(i) => reduction[i].depth_mm = x,
            None => reduction.push(ReductionFile {
                side: Some(*side),
                arc_deg: None,
                span_deg: None,
                taper_deg: None,
                band: *band,
                axial_from_mm: None,
                axial_to_mm: None,
                taper_mm: None,
                depth_mm: x,
            }),
        },
        ParamKind::ReliefDepth { at, radius_mm, .. } => {
            match relief.iter_mut().find(|r| r.at.as_ref() == Some(at)) {
                Some(r) => r.depth_mm = x,
                None => relief.push(ReliefFile {
                    at: Some(at.clone()),
                    arc_deg: None,
                    axial_mm: None,
                    radius_mm: *radius_mm,
                    depth_mm: x,
                }),
            }
        }
        _ => {}
    }
}

/// The base cuff's own value (mm) of a rectification parameter: 0 where it has no such control.
pub(super) fn get(cuff: &CuffFile, kind: &ParamKind) -> f64 {
    let Some(ShapeFile::Conforming {
        standoff_mm,
        relief,
        reduction,
        wrap_flare_mm,
        end_flare_mm,
        ..
    }) = &cuff.shape
    else {
        return match kind {
            ParamKind::Standoff { .. } => cuff.standoff_mm.unwrap_or(0.0),
            _ => 0.0,
        };
    };
    match kind {
        ParamKind::Standoff { .. } => *standoff_mm,
        ParamKind::WrapFlare { .. } => *wrap_flare_mm,
        ParamKind::EndFlare { .. } => *end_flare_mm,
        ParamKind::Reduction { .. } => {
            reduction_index(reduction, kind).map_or(0.0, |i| reduction[i].depth_mm)
        }
        ParamKind::ReliefDepth { at, .. } => relief
            .iter()
            .find(|r| r.at.as_ref() == Some(at))
            .map_or(0.0, |r| r.depth_mm),
        _ => 0.0,
    }
}
