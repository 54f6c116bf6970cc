//! One reduction `cuffs[i].shape.reduction[k]` and the wrap flare, their numbers in range, as
//! the controls of [`cuff_geometry::rectify`]:
//!
//! * the sector: exactly one of `side` (Anterior 0°, Medial 90°, Posterior 180°, Lateral 270°
//!   in the limb frame) or `arc_deg` (its centre from the facing); `span_deg` in (0, 360]
//!   (default 90); `taper_deg` in [1, span] with span + taper ≤ 360 (default min(30, span)); the
//!   sector, with its taper, must reach onto the wrap;
//! * the band: exactly one of `band` (`Whole`, or a third of the width: `Distal`, `Middle`,
//!   `Proximal`) or `axial_from_mm`/`axial_to_mm` (each within ±width/2, from < to; an end left
//!   out or on the cuff's edge is open); `taper_mm` in [0.001, band length] (default
//!   min(10 mm, band length));
//! * `depth_mm` in [−100, 100] (positive takes material off); how deep it may press with the
//!   others is [`super::printable`]'s.
//!
//! The flares: `wrap_flare_mm` / `end_flare_mm` (the lift) in [0, 50] mm,
//! `wrap_flare_length_mm` / `end_flare_length_mm` in [0.001, 1000] mm and no longer than half the
//! wrap's arc on the mid-plane / half the cuff's width.

use super::super::super::check::{Bound, Check};
use super::super::super::RELIEF_DEPTH_MM;
use super::super::CuffSite;
use crate::error::SceneError;
use crate::scene::file::{
    BandFile, CuffFile, ReductionFile, DEFAULT_END_FLARE_LENGTH_MM, DEFAULT_WRAP_FLARE_LENGTH_MM,
};
use cuff_geometry::rectify::{AxialBand, Reduction, WrapFlare};

/// A reduction's span (degrees).
const SPAN_DEG: Bound = Bound::positive(360.0, "degrees");
/// Default span: a side, a quarter of the limb (degrees).
const DEFAULT_SPAN_DEG: f64 = 90.0;
/// Default taper round the arc (degrees), at most the span.
const DEFAULT_TAPER_DEG: f64 = 30.0;
/// The narrowest taper round the arc (degrees): a sharper step is no C¹ blend at any mesh.
const MIN_TAPER_DEG: f64 = 1.0;
/// Default taper along the axis (mm), at most the band's length.
const DEFAULT_TAPER_MM: f64 = 10.0;
/// The shortest taper along the axis (mm).
const MIN_TAPER_MM: f64 = 1e-3;
/// The wrap flare's lift (mm).
const WRAP_FLARE_MM: Bound = Bound::closed(0.0, 50.0, "mm");
/// The wrap flare's length (mm).
const WRAP_FLARE_LENGTH_MM: Bound = Bound::closed(1e-3, 1000.0, "mm");

/// One reduction `h` (module docs).
pub(super) fn validate_reduction(
    ck: &Check<'_>,
    h: &str,
    r: &ReductionFile,
    c: &CuffFile,
    at: &CuffSite,
) -> Result<Reduction, SceneError> {
    let span_deg = ck.bounded(
        format!("{h}.span_deg"),
        r.span_deg.unwrap_or(DEFAULT_SPAN_DEG),
        &SPAN_DEG,
        "must be an angle in degrees",
    )?;
    let taper_deg = r.taper_deg.unwrap_or(DEFAULT_TAPER_DEG.min(span_deg));
    let top = span_deg.min(360.0 - span_deg);
    if !(taper_deg >= MIN_TAPER_DEG && taper_deg <= top) {
        return Err(ck.err(
            format!("{h}.taper_deg"),
            taper_deg,
            format!("the taper must lie in [{MIN_TAPER_DEG}, {top}] degrees: at least {MIN_TAPER_DEG}° (a smooth blend), at most the span ({span_deg}°), and span + taper at most 360°"),
        ));
    }
    let arc_deg = sector_centre(ck, h, r, at.facing_rad.to_degrees())?;
    let reach = 0.5 * (span_deg + taper_deg);
    let half_wrap = 0.5 * c.wrap_angle_deg;
    // both finite (their ranges)
    if arc_deg.abs() - reach >= half_wrap {
        let field = if r.side.is_some() { "side" } else { "arc_deg" };
        return Err(ck.err(
            format!("{h}.{field}"),
            format!("{:.1}° from the facing", arc_deg),
            format!("the reduction's sector (±{reach}° with its taper) must reach onto the shell, which spans ±{half_wrap}° of its facing"),
        ));
    }
    let band = axial_band(ck, h, r, c.width_mm)?;
    let depth_mm = ck.bounded(
        format!("{h}.depth_mm"),
        r.depth_mm,
        &RELIEF_DEPTH_MM,
        "must be a finite length in mm (positive takes material off)",
    )?;
    Ok(Reduction {
        arc_rad: arc_deg.to_radians(),
        span_rad: span_deg.to_radians(),
        taper_rad: taper_deg.to_radians(),
        band,
        depth_m: depth_mm * 1e-3,
    })
}

/// The sector's centre from the facing (degrees, in (−180, 180]): `side` or `arc_deg`.
fn sector_centre(
    ck: &Check<'_>,
    h: &str,
    r: &ReductionFile,
    facing_deg: f64,
) -> Result<f64, SceneError> {
    let wrap180 = |a: f64| {
        let w = (a + 180.0).rem_euclid(360.0) - 180.0;
        if w <= -180.0 {
            w + 360.0
        } else {
            w
        }
    };
    match (r.side, r.arc_deg) {
        (Some(_), Some(a)) => Err(ck.err(
            format!("{h}.arc_deg"),
            a,
            "give either side (Anterior, Posterior, Medial, Lateral) or arc_deg, not both",
        )),
        (None, None) => Err(ck.err(
            format!("{h}.side"),
            "(missing)",
            "give side: Anterior | Posterior | Medial | Lateral, or arc_deg (the sector's centre from the facing)",
        )),
        (Some(side), None) => Ok(wrap180(side.angle_deg() - facing_deg)),
        (None, Some(a)) if a.is_finite() && a.abs() <= 180.0 => Ok(a),
        (None, Some(a)) => Err(ck.err(
            format!("{h}.arc_deg"),
            a,
            "the sector's centre must lie within ±180 degrees of the facing",
        )),
    }
}

/// The axial band (offsets from the mid-plane, m) and its taper (module docs).
fn axial_band(
    ck: &Check<'_>,
    h: &str,
    r: &ReductionFile,
    width_mm: f64,
) -> Result<AxialBand, SceneError> {
    let half = 0.5 * width_mm;
    let third = width_mm / 6.0;
    let explicit = r.axial_from_mm.is_some() || r.axial_to_mm.is_some();
    let (from, to) = match (r.band, explicit) {
        (Some(_), true) => {
            return Err(ck.err(
                format!("{h}.band"),
                format!("{:?}", r.band),
                "give either band or axial_from_mm/axial_to_mm, not both",
            ))
        }
        (None | Some(BandFile::Whole), false) => (None, None),
        (Some(BandFile::Distal), false) => (None, Some(-third)),
        (Some(BandFile::Middle), false) => (Some(-third), Some(third)),
        (Some(BandFile::Proximal), false) => (Some(third), None),
        (None, true) => {
            let end = |name: &str, v: Option<f64>| -> Result<Option<f64>, SceneError> {
                match v {
                    None => Ok(None),
                    Some(x) if x.is_finite() && x.abs() < half => Ok(Some(x)),
                    Some(x) if x.abs() == half => Ok(None), // on the edge: open
                    Some(x) => Err(ck.err(
                        format!("{h}.{name}"),
                        x,
                        format!("the band must lie on the cuff: within ±{half} mm of its mid-plane (half its width)"),
                    )),
                }
            };
            let (a, b) = (
                end("axial_from_mm", r.axial_from_mm)?,
                end("axial_to_mm", r.axial_to_mm)?,
            );
            // both finite (checked just above)
            if a.unwrap_or(-half) >= b.unwrap_or(half) {
                return Err(ck.err(
                    format!("{h}.axial_to_mm"),
                    b.unwrap_or(half),
                    format!(
                        "the band's upper end must lie above its lower end ({} mm)",
                        a.unwrap_or(-half)
                    ),
                ));
            }
            (a, b)
        }
    };
    let length = to.unwrap_or(half) - from.unwrap_or(-half);
    let taper_mm = r.taper_mm.unwrap_or(DEFAULT_TAPER_MM.min(length));
    if !(taper_mm >= MIN_TAPER_MM && taper_mm <= length) {
        return Err(ck.err(
            format!("{h}.taper_mm"),
            taper_mm,
            format!("the axial taper must lie in [{MIN_TAPER_MM}, {length}] mm: at most the band's length on the cuff"),
        ));
    }
    Ok(AxialBand {
        from_m: from.map(|x| x * 1e-3),
        to_m: to.map(|x| x * 1e-3),
        taper_m: taper_mm * 1e-3,
    })
}

/// Which trim line a flare rolls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::scene::validate) enum Flare {
    /// The wrap's two edges, round the arc (`wrap_flare_mm`).
    Wrap,
    /// The cuff's two axial ends (`end_flare_mm`).
    End,
}

impl Flare {
    /// The field's stem in the file, its default length and what its roll must fit in.
    fn words(self) -> (&'static str, f64, &'static str) {
        match self {
            Flare::Wrap => (
                "wrap_flare",
                DEFAULT_WRAP_FLARE_LENGTH_MM,
                "half the wrap's arc on the mid-plane",
            ),
            Flare::End => (
                "end_flare",
                DEFAULT_END_FLARE_LENGTH_MM,
                "half the cuff's width",
            ),
        }
    }
}

/// The flare `(lift, length)` of shape `g` at trim line `which`, `None` without lift; `half_m`
/// is the room it must roll in (half the wrap's arc on the mid-plane, or half the width).
pub(super) fn validate_flare(
    ck: &Check<'_>,
    g: &str,
    which: Flare,
    (lift_mm, length_mm): (f64, Option<f64>),
    half_m: f64,
) -> Result<Option<WrapFlare>, SceneError> {
    let (stem, default_mm, room) = which.words();
    let lift_mm = ck.bounded(
        format!("{g}.{stem}_mm"),
        lift_mm,
        &WRAP_FLARE_MM,
        "the edges' lift must be a length in mm",
    )?;
    let length_m = ck.length_mm(
        format!("{g}.{stem}_length_mm"),
        length_mm.unwrap_or(default_mm),
        &WRAP_FLARE_LENGTH_MM,
    )?;
    if lift_mm == 0.0 {
        return Ok(None);
    }
    // the length is in its range; the room is a finite radius times half a valid wrap, or half
    // a valid width
    if length_m > half_m {
        return Err(ck.err(
            format!("{g}.{stem}_length_mm"),
            length_m * 1e3,
            format!(
                "the flare's roll must fit within {room} ({:.1} mm)",
                half_m * 1e3
            ),
        ));
    }
    Ok(Some(WrapFlare {
        lift_m: lift_mm * 1e-3,
        length_m,
    }))
}
