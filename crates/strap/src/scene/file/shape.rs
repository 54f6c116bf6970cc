//! A conforming shell's shape as written: its standoff, reliefs, reductions and wrap and end flares
//! (`docs/rectification.md`; validated in `validate::cuff::conforming`).

use serde::{Deserialize, Serialize};

/// A free-form shell's shape as written in the file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub enum ShapeFile {
    /// The shell follows the limb: its foam surface is the skin offset by `standoff_mm` (and the
    /// reliefs, reductions and wrap flare: `docs/rectification.md`), its inner face that surface
    /// pushed out by the foam stack.
    Conforming {
        /// Clearance of the foam surface from the skin (negative presses into it); default 0.
        #[serde(default)]
        standoff_mm: f64,
        /// Reliefs (positive depth) and loads (negative depth) of the surface; default none.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        relief: Vec<ReliefFile>,
        /// Press-ins over a side or sector and an axial band; default none.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        reduction: Vec<ReductionFile>,
        /// Lift of the wrap's two edges (the trim lines round the arc) away from the limb;
        /// default 0 (no flare).
        #[serde(default, skip_serializing_if = "is_zero")]
        wrap_flare_mm: f64,
        /// Arc length from each wrap edge over which it rolls (default
        /// [`DEFAULT_WRAP_FLARE_LENGTH_MM`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        wrap_flare_length_mm: Option<f64>,
        /// Lift of the cuff's two axial ends (the trim lines across the limb) away from it;
        /// default 0 (no flare).
        #[serde(default, skip_serializing_if = "is_zero")]
        end_flare_mm: f64,
        /// Axial length from each end over which it rolls (default
        /// [`DEFAULT_END_FLARE_LENGTH_MM`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        end_flare_length_mm: Option<f64>,
    },
}

impl ShapeFile {
    /// A conforming shell with only a standoff: the skin copy (no relief, reduction or flare).
    pub fn conforming(standoff_mm: f64) -> ShapeFile {
        ShapeFile::Conforming {
            standoff_mm,
            relief: Vec::new(),
            reduction: Vec::new(),
            wrap_flare_mm: 0.0,
            wrap_flare_length_mm: None,
            end_flare_mm: 0.0,
            end_flare_length_mm: None,
        }
    }
}

/// Default arc length of a wrap flare's roll (mm).
pub const DEFAULT_WRAP_FLARE_LENGTH_MM: f64 = 15.0;

/// Default axial length of an end flare's roll (mm).
pub const DEFAULT_END_FLARE_LENGTH_MM: f64 = 15.0;

/// `true` for 0 (a default that need not be written).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A smooth bump of a conforming shell's foam surface (`½ (1 + cos(π d / radius))` profile),
/// centred at `arc_deg`/`axial_mm`, or `at` a named bone or the thinnest tissue under the cuff.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Relief")]
pub struct ReliefFile {
    /// Where its centre lies round the arc, found on the limb: `Bone("tibia")` or
    /// `ThinnestTissue`. Give this or `arc_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<ReliefAtFile>,
    /// Angle of its centre from the cuff's facing direction (counter-clockwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_deg: Option<f64>,
    /// Axial offset of its centre from the cuff's mid-plane (default 0: on it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_mm: Option<f64>,
    /// Radius of the bump on the unrolled surface.
    pub radius_mm: f64,
    /// Depth at its centre: positive pushes the shell out (away from the limb), negative in.
    pub depth_mm: f64,
}

/// Where a relief's centre is found round the arc.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize, Serialize)]
pub enum ReliefAtFile {
    /// Where the skin-to-bone distance to this bone (by name) is least under the cuff.
    Bone(String),
    /// Where the skin-to-bone distance to any bone is least under the cuff.
    ThinnestTissue,
}

/// A press-in of a conforming shell's foam surface over a side or sector and an axial band,
/// with cosine tapers (`½ (1 − sin(π x / taper))` across each edge).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Reduction")]
pub struct ReductionFile {
    /// A side of the limb (its sector centred there, `span_deg` wide). Give this or `arc_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<SideFile>,
    /// The sector's centre from the cuff's facing direction (counter-clockwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arc_deg: Option<f64>,
    /// The sector's span (default 90°: a side).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_deg: Option<f64>,
    /// The taper round the arc, centred on each sector edge (default min(30°, span)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper_deg: Option<f64>,
    /// A third of the cuff's width (default `Whole`). Give this or `axial_from_mm`/`axial_to_mm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band: Option<BandFile>,
    /// The band's lower (distal) end from the cuff's mid-plane (default the cuff's edge).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_from_mm: Option<f64>,
    /// The band's upper (proximal) end from the cuff's mid-plane (default the cuff's edge).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_to_mm: Option<f64>,
    /// The taper along the axis, centred on each band end inside the cuff (default
    /// min(10 mm, band length)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper_mm: Option<f64>,
    /// Depth: positive takes material off (the surface moves toward the limb), negative adds.
    pub depth_mm: f64,
}

/// A side of the limb in its frame (`x` anterior, `y` medial as the load cases name it; a
/// mirrored limb swaps medial and lateral: give `arc_deg` there).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum SideFile {
    /// `+x`: 0°.
    Anterior,
    /// `+y`: 90°.
    Medial,
    /// `−x`: 180°.
    Posterior,
    /// `−y`: 270°.
    Lateral,
}

impl SideFile {
    /// Its direction in the limb frame (degrees from `+x` towards `+y`).
    pub fn angle_deg(self) -> f64 {
        match self {
            SideFile::Anterior => 0.0,
            SideFile::Medial => 90.0,
            SideFile::Posterior => 180.0,
            SideFile::Lateral => 270.0,
        }
    }
}

/// A third of a cuff's width, or all of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum BandFile {
    /// The whole width.
    Whole,
    /// The distal third (lowest `z`).
    Distal,
    /// The middle third.
    Middle,
    /// The proximal third.
    Proximal,
}
