//! Tekscan ASCII exports (`.asf` movie files and their `.csv` variant): reader and writer.
//!
//! ## The format (docs/sources.md §1)
//!
//! ```text
//! DATA_TYPE MOVIE                  header: `KEY value [unit]`, split at the first space
//! SENSOR_TYPE 9811E                (a comma also separates, as in CSV exports)
//! ROWS 16
//! COLS 6
//! ROW_SPACING 0.508 cm
//! ...
//! ASCII_DATA @@                    end of header
//! Frame 1                          one block per frame; CSV exports add fields after N
//! 0,0,1.25,B,0,0                   ROWS lines of COLS comma-separated values, `B` = masked
//! ...
//!                                  blank lines between blocks
//! @@                               end of data
//! ```
//!
//! ## What the reader does
//!
//! - Header keys are looked up by name (case-insensitive, a trailing `:` ignored), so the old
//!   and new header layouts both read. Unknown keys are kept verbatim in
//!   [`TekscanHeader::other`] and otherwise ignored. A key given twice is an error.
//! - Required keys: `ROWS`, `COLS`, `ROW_SPACING`, `COL_SPACING` (a unit is required:
//!   `mm`, `cm`, `m`, `in`, `millimeters`, `milimeters`, `millimetres`, `inches`).
//! - Optional keys: `SENSEL_AREA` (`mm2`, `cm2`, `m2`, `in2`, or a bare number in m²),
//!   `UNITS` (`MPa`, `kPa`, `Pa`, `psi`, `mmHg`, `mbar`, `bar`, `N/cm2`, or `raw`; missing
//!   means raw counts), `SECONDS_PER_FRAME`, `NOISE_THRESHOLD` (or `NOISE_TRESHOLD`),
//!   `START_FRAME`/`END_FRAME`, `MIRROR_ROW`/`MIRROR_COL` (`0`/`1`, recorded, not applied).
//! - Pressures are normalised to kPa. Raw counts stay raw and the recording says so
//!   ([`TekscanHeader::units`] is [`PressureUnit::Raw`]); [`TekscanRecording::to_sequence`]
//!   then refuses, so counts never pass for kPa.
//! - Windows (`\r\n`) line endings and a UTF-8 byte-order mark are accepted; trailing commas on
//!   data rows (CSV padding) are dropped. Values must be finite and ≥ 0.
//! - Frame time: the first field after `Frame N` when it is a number (CSV exports), else
//!   `(N − START_FRAME) · SECONDS_PER_FRAME` (START_FRAME defaulting to the first frame's N),
//!   else unknown.
//! - The closing `@@`: when it is missing and the last frame is complete, the frames are kept and
//!   [`ReadWarning::MissingEndMarker`] is recorded, unless `START_FRAME`/`END_FRAME` promise more
//!   frames than were read ([`SensorsError::Truncated`]) or the file stops inside a line with no
//!   line ending, which may have cut the last number short ([`SensorsError::CutOffLine`]). A frame cut short is always
//!   [`SensorsError::TruncatedFrame`]. With the `@@` present, a frame count that disagrees with
//!   `START_FRAME`/`END_FRAME` is a warning, not an error. Non-blank text after `@@` is a warning.
//!
//! Line numbers in errors and warnings are 1-based, as an editor shows them.
//!
//! The library reads text and writes text; opening files is the caller's job.

mod read;
mod synthetic;
mod write;

pub use read::{parse, parse_bytes};
pub use synthetic::SyntheticOptions;
pub use write::write;

use serde::{Deserialize, Serialize};

use crate::map_metrics::{PressureFrame, PressureSequence, SensorGrid};
use crate::SensorsError;

// Physical ranges of what a file may say. Anything outside is a typo or a corrupt file, not a
// recording: the largest Tekscan arrays have a few hundred rows or columns, their sensels are
// 0.2–50 mm apart, and the stiffest calibrated sensors read up to ~200 MPa.

/// Largest `ROWS` or `COLS` accepted (the largest Tekscan arrays have ~200 rows; 4096 leaves
/// room for stitched arrays and bounds the memory a header can ask for).
pub const MAX_SENSEL_COUNT_PER_SIDE: usize = 4096;
/// Spacing range accepted for `ROW_SPACING`/`COL_SPACING`, mm: 1 µm to 1 m (sensels are
/// 0.2–50 mm apart; beyond these bounds the number is a unit typo).
pub const SPACING_RANGE_MM: [f64; 2] = [1e-3, 1e3];
/// Largest `SENSEL_AREA` accepted, mm² (one square metre; sensels are < 25 cm²).
pub const MAX_SENSEL_AREA_MM2: f64 = 1e6;
/// Largest value accepted in a data row after conversion to kPa (or raw counts): 10⁶ kPa = 1 GPa,
/// five times the range of the stiffest Tekscan sensor; raw counts are ≤ 255 (8-bit) or 65535.
pub const MAX_VALUE_KPA: f64 = 1e6;
/// Largest `SECONDS_PER_FRAME` accepted, s (one day per frame).
pub const MAX_SECONDS_PER_FRAME: f64 = 86_400.0;
/// Largest |N| of `Frame N`, `START_FRAME`, `END_FRAME` accepted (a recording of 10⁹ frames is
/// ten years at 4 frames/s); keeps frame arithmetic far from `i64` overflow.
pub const MAX_FRAME_NUMBER: i64 = 1_000_000_000;
/// Largest `NOISE_THRESHOLD` accepted, raw counts (any sensor's count range is below this).
pub const MAX_NOISE_THRESHOLD: f64 = 1e6;

/// Something the reader accepted but the caller may want to know.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReadWarning {
    /// The closing `@@` is missing; the frames read are complete.
    MissingEndMarker {
        /// Last line of the file.
        line: usize,
    },
    /// The number of frames differs from `END_FRAME − START_FRAME + 1`.
    FrameCountMismatch {
        /// Line of the closing `@@` (or the last line).
        line: usize,
        /// `END_FRAME − START_FRAME + 1`.
        expected: usize,
        /// Frames read.
        found: usize,
    },
    /// Non-blank text after the closing `@@`, ignored.
    TrailingContent {
        /// First non-blank line after `@@`.
        line: usize,
    },
}

/// Pressure unit of a recording's values in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PressureUnit {
    /// Megapascal.
    MPa,
    /// Kilopascal.
    KPa,
    /// Pascal.
    Pa,
    /// Pound-force per square inch.
    Psi,
    /// Millimetre of mercury (conventional).
    MmHg,
    /// Millibar.
    Mbar,
    /// Bar.
    Bar,
    /// Newton per square centimetre.
    NPerCm2,
    /// Uncalibrated sensor counts (typically 0–255).
    Raw,
}

impl PressureUnit {
    /// kPa per unit; `None` for raw counts.
    pub(crate) fn kpa_per_unit(self) -> Option<f64> {
        Some(match self {
            PressureUnit::MPa => 1000.0,
            PressureUnit::KPa => 1.0,
            PressureUnit::Pa => 1e-3,
            // 1 psi = 6894.757293168361 Pa (exact from 1 lbf / in²).
            PressureUnit::Psi => 6.894_757_293_168_361,
            // 1 mmHg = 133.322387415 Pa (conventional).
            PressureUnit::MmHg => 0.133_322_387_415,
            PressureUnit::Mbar => 0.1,
            PressureUnit::Bar => 100.0,
            PressureUnit::NPerCm2 => 10.0,
            PressureUnit::Raw => return None,
        })
    }

    /// The spelling the writer uses for `UNITS`.
    pub fn as_str(self) -> &'static str {
        match self {
            PressureUnit::MPa => "MPa",
            PressureUnit::KPa => "kPa",
            PressureUnit::Pa => "Pa",
            PressureUnit::Psi => "psi",
            PressureUnit::MmHg => "mmHg",
            PressureUnit::Mbar => "mbar",
            PressureUnit::Bar => "bar",
            PressureUnit::NPerCm2 => "N/cm2",
            PressureUnit::Raw => "raw",
        }
    }

    fn parse(text: &str) -> Option<Self> {
        let t = text.trim().to_ascii_lowercase();
        Some(match t.as_str() {
            "mpa" => PressureUnit::MPa,
            "kpa" => PressureUnit::KPa,
            "pa" => PressureUnit::Pa,
            "psi" => PressureUnit::Psi,
            "mmhg" | "mm hg" => PressureUnit::MmHg,
            "mbar" | "millibar" | "millibars" => PressureUnit::Mbar,
            "bar" => PressureUnit::Bar,
            "n/cm2" | "n/cm^2" | "n/cm²" => PressureUnit::NPerCm2,
            "" | "raw" | "raw sum" | "raw counts" | "none" => PressureUnit::Raw,
            _ => return None,
        })
    }
}

/// The header of a recording, with lengths in mm, areas in mm².
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TekscanHeader {
    /// Sensel rows (`ROWS`), 1 to [`MAX_SENSEL_COUNT_PER_SIDE`].
    pub rows: usize,
    /// Sensel columns (`COLS`), 1 to [`MAX_SENSEL_COUNT_PER_SIDE`].
    pub cols: usize,
    /// Row pitch (mm), within [`SPACING_RANGE_MM`].
    pub row_spacing_mm: f64,
    /// Column pitch (mm), within [`SPACING_RANGE_MM`].
    pub col_spacing_mm: f64,
    /// Sensel area (mm²), up to [`MAX_SENSEL_AREA_MM2`]; `None` when the header gives none.
    pub sensel_area_mm2: Option<f64>,
    /// The unit the file's values were in (values in [`TekscanFrame::values`] are kPa unless Raw).
    pub units: PressureUnit,
    /// `SECONDS_PER_FRAME` (s), up to [`MAX_SECONDS_PER_FRAME`].
    pub seconds_per_frame: Option<f64>,
    /// Noise threshold, raw counts.
    pub noise_threshold: Option<f64>,
    /// `START_FRAME`, within ±[`MAX_FRAME_NUMBER`].
    pub start_frame: Option<i64>,
    /// `END_FRAME`, ≥ `START_FRAME`, within ±[`MAX_FRAME_NUMBER`].
    pub end_frame: Option<i64>,
    /// `MIRROR_ROW` flag as recorded; the reader does not flip the data.
    pub mirror_row: bool,
    /// `MIRROR_COL` flag as recorded; the reader does not flip the data.
    pub mirror_col: bool,
    /// Every other header line, `(KEY, value)` in file order, value verbatim (e.g.
    /// `SENSOR_TYPE`, `COMMENTS`).
    pub other: Vec<(String, String)>,
}

impl TekscanHeader {
    /// The sensel grid this header describes.
    pub fn grid(&self) -> SensorGrid {
        SensorGrid {
            rows: self.rows,
            cols: self.cols,
            row_spacing_mm: self.row_spacing_mm,
            col_spacing_mm: self.col_spacing_mm,
            sensel_area_mm2: self.sensel_area_mm2,
        }
    }

    /// Value of an unknown/other header key, looked up case-insensitively and ignoring a
    /// trailing `:` (`"COMMENTS"` finds `COMMENTS:`).
    pub fn other_value(&self, key: &str) -> Option<&str> {
        let key = key.trim_end_matches(':');
        self.other
            .iter()
            .find(|(k, _)| k.trim_end_matches(':').eq_ignore_ascii_case(key))
            .map(|(_, v)| v.as_str())
    }
}

/// One frame of a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TekscanFrame {
    /// The N of `Frame N`.
    pub number: i64,
    /// Seconds from the start of the recording, when known (see the module docs).
    pub time_s: Option<f64>,
    /// Fields after `Frame N` on the frame line (CSV exports), verbatim, trimmed.
    pub extra_fields: Vec<String>,
    /// `rows × cols` values row-major: kPa, or raw counts when the header's units are Raw;
    /// `None` = `B` (masked sensel).
    pub values: Vec<Option<f64>>,
}

/// A whole recording: header, frames and what the reader tolerated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TekscanRecording {
    header: TekscanHeader,
    frames: Vec<TekscanFrame>,
    warnings: Vec<ReadWarning>,
}

impl TekscanRecording {
    /// The header.
    pub fn header(&self) -> &TekscanHeader {
        &self.header
    }

    /// The frames in file order.
    pub fn frames(&self) -> &[TekscanFrame] {
        &self.frames
    }

    /// What the reader tolerated (empty for a clean file).
    pub fn warnings(&self) -> &[ReadWarning] {
        &self.warnings
    }

    /// True when the values are pressures (kPa), false for raw counts.
    pub fn is_calibrated(&self) -> bool {
        self.header.units != PressureUnit::Raw
    }

    /// The frames as a validated pressure sequence in kPa; [`SensorsError::Uncalibrated`] for raw
    /// counts.
    pub fn to_sequence(&self) -> Result<PressureSequence, SensorsError> {
        if !self.is_calibrated() {
            return Err(SensorsError::Uncalibrated {
                units: self.header.units.as_str().to_owned(),
            });
        }
        self.to_sequence_any_unit()
    }

    /// The frames as a sequence whatever the unit: for a raw recording the "kPa" values are
    /// counts. Active area and CoP are still meaningful; pressure metrics are then in counts.
    pub fn to_sequence_any_unit(&self) -> Result<PressureSequence, SensorsError> {
        let frames = self
            .frames
            .iter()
            .map(|f| PressureFrame {
                time_s: f.time_s,
                values_kpa: f.values.clone(),
            })
            .collect();
        PressureSequence::new(self.header.grid(), frames)
    }
}
