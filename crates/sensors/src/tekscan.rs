//! Tekscan ASCII exports (`.asf` movie files and their `.csv` variant): reader and writer.
//!
//! ## The format (shared/reference/domain-facts.md §1)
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
//!   frames than were read ([`TekscanError::Truncated`]) or the file stops inside a line with no
//!   line ending, which may have cut the last number short ([`TekscanError::CutOffLine`]). A frame cut short is always
//!   [`TekscanError::TruncatedFrame`]. With the `@@` present, a frame count that disagrees with
//!   `START_FRAME`/`END_FRAME` is a warning, not an error. Non-blank text after `@@` is a warning.
//!
//! Line numbers in errors and warnings are 1-based, as an editor shows them.
//!
//! The library reads text and writes text; opening files is the caller's job.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::map_metrics::{MapMetricsError, PressureFrame, PressureSequence, SensorGrid};

/// Errors reading a Tekscan export, or converting a recording.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TekscanError {
    /// A required header key is absent.
    #[error("line {line}: header key {key} is missing (the header ends here); add `{key} <value>` above `ASCII_DATA @@`")]
    MissingKey { line: usize, key: &'static str },
    /// A header value does not parse.
    #[error("line {line}: header key {key} has value `{value}`, expected {expected}")]
    BadHeaderValue {
        line: usize,
        key: String,
        value: String,
        expected: &'static str,
    },
    /// A header unit is not one the reader knows.
    #[error("line {line}: header key {key} has unknown unit `{unit}`; known units: {known}")]
    UnknownUnit {
        line: usize,
        key: String,
        unit: String,
        known: &'static str,
    },
    /// A length needs a unit and has none.
    #[error("line {line}: header key {key} has no unit; write e.g. `{key} 5.08 mm`")]
    MissingUnit { line: usize, key: String },
    /// A header key appears twice.
    #[error("line {line}: header key {key} repeats the one on line {first_line}")]
    DuplicateKey {
        line: usize,
        key: String,
        first_line: usize,
    },
    /// The end-of-header marker never comes.
    #[error("line {line}: end of file before `ASCII_DATA @@`; is this a Tekscan ASCII export?")]
    MissingAsciiData { line: usize },
    /// A `Frame N` line whose N is not an integer.
    #[error("line {line}: `{text}` is not a frame header; expected `Frame <integer>`")]
    BadFrameHeader { line: usize, text: String },
    /// Something other than `Frame N` or `@@` where a frame should start.
    #[error("line {line}: expected `Frame N` or the closing `@@`, found `{text}`{hint}")]
    UnexpectedLine {
        line: usize,
        text: String,
        hint: &'static str,
    },
    /// A sensel value does not parse, or is negative / not finite.
    #[error("line {line}, column {column} (frame {frame}): value `{text}` is {reason}")]
    BadValue {
        line: usize,
        column: usize,
        frame: i64,
        text: String,
        reason: &'static str,
    },
    /// A data row has the wrong number of values.
    #[error("line {line} (frame {frame}): {found} values, COLS is {expected}")]
    WrongColumnCount {
        line: usize,
        frame: i64,
        expected: usize,
        found: usize,
    },
    /// A frame ends before its ROWS rows.
    #[error("line {line}: frame {frame} (starting line {frame_line}) ends after {found} of ROWS = {expected} rows")]
    TruncatedFrame {
        line: usize,
        frame_line: usize,
        frame: i64,
        expected: usize,
        found: usize,
    },
    /// The file ends without `@@` and with fewer frames than START_FRAME/END_FRAME promise.
    #[error("line {line}: file ends without the closing `@@` after {found} frames; START_FRAME/END_FRAME promise {expected}; the file looks truncated")]
    Truncated {
        line: usize,
        expected: usize,
        found: usize,
    },
    /// The file ends in the middle of a line, with no closing `@@`.
    #[error("line {line}: the file ends in the middle of this line, without the closing `@@`; the file looks truncated")]
    CutOffLine { line: usize },
    /// The data section holds no frame.
    #[error("line {line}: the data section holds no `Frame N` block")]
    NoFrames { line: usize },
    /// The recording is in raw counts, not a pressure unit.
    #[error("the recording is in raw sensor counts (UNITS {units}), not pressure; calibrate it in the Tekscan software and export in kPa, MPa, psi or mmHg")]
    Uncalibrated { units: String },
    /// The recording's grid or frames fail validation.
    #[error(transparent)]
    Map(#[from] MapMetricsError),
}

/// Something the reader accepted but the caller may want to know.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReadWarning {
    /// The closing `@@` is missing; the frames read are complete.
    MissingEndMarker { line: usize },
    /// The number of frames differs from `END_FRAME − START_FRAME + 1`.
    FrameCountMismatch {
        line: usize,
        expected: usize,
        found: usize,
    },
    /// Non-blank text after the closing `@@`, ignored.
    TrailingContent { line: usize },
}

/// Pressure unit of a recording's values in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PressureUnit {
    MPa,
    KPa,
    Pa,
    Psi,
    MmHg,
    Mbar,
    Bar,
    NPerCm2,
    /// Uncalibrated sensor counts (typically 0–255).
    Raw,
}

const PRESSURE_UNITS: &str = "MPa, kPa, Pa, psi, mmHg, mbar, bar, N/cm2, raw";
const LENGTH_UNITS: &str = "mm, cm, m, in, millimeters, milimeters, millimetres, inches";
const AREA_UNITS: &str = "mm2, cm2, m2, in2 (or a bare number in m²)";

impl PressureUnit {
    /// kPa per unit; `None` for raw counts.
    pub fn kpa_per_unit(self) -> Option<f64> {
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
    pub rows: usize,
    pub cols: usize,
    pub row_spacing_mm: f64,
    pub col_spacing_mm: f64,
    pub sensel_area_mm2: Option<f64>,
    /// The unit the file's values were in (values in [`TekscanFrame::values`] are kPa unless Raw).
    pub units: PressureUnit,
    pub seconds_per_frame: Option<f64>,
    /// Noise threshold, raw counts.
    pub noise_threshold: Option<f64>,
    pub start_frame: Option<i64>,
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

/// How to label a synthetic recording built by [`TekscanRecording::from_sequence`].
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticOptions {
    /// Unit to write the values in (not Raw). Default kPa.
    pub units: PressureUnit,
    /// Frame interval, s (`SECONDS_PER_FRAME`); `None` leaves it out.
    pub seconds_per_frame: Option<f64>,
    /// Number of the first frame (`START_FRAME`). Default 1.
    pub start_frame: i64,
    /// Extra header lines, `(KEY, value)`, e.g. `("SENSOR_TYPE", "9811E")`.
    pub other: Vec<(String, String)>,
}

impl Default for SyntheticOptions {
    fn default() -> Self {
        Self {
            units: PressureUnit::KPa,
            seconds_per_frame: None,
            start_frame: 1,
            other: vec![(
                "COMMENTS:".to_owned(),
                "synthetic recording written by cuff".to_owned(),
            )],
        }
    }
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

    /// The frames as a validated pressure sequence in kPa; [`TekscanError::Uncalibrated`] for raw
    /// counts.
    pub fn to_sequence(&self) -> Result<PressureSequence, TekscanError> {
        if !self.is_calibrated() {
            return Err(TekscanError::Uncalibrated {
                units: self.header.units.as_str().to_owned(),
            });
        }
        self.to_sequence_any_unit()
    }

    /// The frames as a sequence whatever the unit: for a raw recording the "kPa" values are
    /// counts. Active area and CoP are still meaningful; pressure metrics are then in counts.
    pub fn to_sequence_any_unit(&self) -> Result<PressureSequence, TekscanError> {
        let frames = self
            .frames
            .iter()
            .map(|f| PressureFrame {
                time_s: f.time_s,
                values_kpa: f.values.clone(),
            })
            .collect();
        Ok(PressureSequence::new(self.header.grid(), frames)?)
    }

    /// A synthetic recording of a pressure sequence (e.g. a simulated load-case sequence), to be
    /// written with [`write`]. Frames are numbered from `options.start_frame`; their times follow
    /// `options.seconds_per_frame` (the sequence's own times are not written).
    pub fn from_sequence(
        sequence: &PressureSequence,
        options: &SyntheticOptions,
    ) -> Result<Self, TekscanError> {
        if options.units == PressureUnit::Raw {
            return Err(TekscanError::Uncalibrated {
                units: options.units.as_str().to_owned(),
            });
        }
        if let Some(spf) = options.seconds_per_frame {
            if !(spf.is_finite() && spf > 0.0) {
                return Err(TekscanError::BadHeaderValue {
                    line: 0,
                    key: "SECONDS_PER_FRAME".to_owned(),
                    value: spf.to_string(),
                    expected: "a positive number of seconds",
                });
            }
        }
        let grid = sequence.grid();
        let n = sequence.frames().len() as i64;
        let frames = sequence
            .frames()
            .iter()
            .enumerate()
            .map(|(k, f)| TekscanFrame {
                number: options.start_frame + k as i64,
                time_s: options.seconds_per_frame.map(|spf| k as f64 * spf),
                extra_fields: Vec::new(),
                values: f.values_kpa.clone(),
            })
            .collect();
        Ok(Self {
            header: TekscanHeader {
                rows: grid.rows,
                cols: grid.cols,
                row_spacing_mm: grid.row_spacing_mm,
                col_spacing_mm: grid.col_spacing_mm,
                sensel_area_mm2: grid.sensel_area_mm2,
                units: options.units,
                seconds_per_frame: options.seconds_per_frame,
                noise_threshold: None,
                start_frame: Some(options.start_frame),
                end_frame: Some(options.start_frame + n - 1),
                mirror_row: false,
                mirror_col: false,
                other: options.other.clone(),
            },
            frames,
            warnings: Vec::new(),
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Reader

/// Read a Tekscan export from bytes (invalid UTF-8, e.g. Latin-1 comments, is replaced by U+FFFD).
pub fn parse_bytes(bytes: &[u8]) -> Result<TekscanRecording, TekscanError> {
    parse(&String::from_utf8_lossy(bytes))
}

/// Read a Tekscan export from text.
pub fn parse(text: &str) -> Result<TekscanRecording, TekscanError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // (1-based line number, line without its line ending)
    let lines: Vec<(usize, &str)> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .collect();
    // A final newline leaves one empty piece; it is not a line.
    let last_line = match text.ends_with('\n') {
        true => lines.len().saturating_sub(1),
        false => lines.len(),
    };
    let lines = &lines[..last_line];

    // An unterminated, non-blank last line may have been cut short.
    let cut_off = !text.ends_with('\n') && lines.last().is_some_and(|(_, l)| !l.trim().is_empty());

    let (header, data_start) = parse_header(lines, last_line)?;
    let mut warnings = Vec::new();
    let frames = parse_frames(
        &header,
        &lines[data_start..],
        last_line,
        cut_off,
        &mut warnings,
    )?;
    Ok(TekscanRecording {
        header,
        frames,
        warnings,
    })
}

/// Split a header line into the key as written (e.g. `COMMENTS:`) and the value.
fn split_header_line(line: &str) -> (&str, &str) {
    let line = line.trim();
    let cut = line
        .find(|c: char| c.is_whitespace() || c == ',')
        .unwrap_or(line.len());
    let value = line[cut..]
        .trim_start_matches(|c: char| c.is_whitespace() || c == ',')
        .trim_end_matches(|c: char| c.is_whitespace() || c == ',');
    (&line[..cut], value)
}

struct RawEntry {
    line: usize,
    value: String,
}

fn parse_header(
    lines: &[(usize, &str)],
    last_line: usize,
) -> Result<(TekscanHeader, usize), TekscanError> {
    let mut known: Vec<(&'static str, RawEntry)> = Vec::new();
    let mut other = Vec::new();
    let mut end = None;
    for (idx, &(line, text)) in lines.iter().enumerate() {
        if text.trim().is_empty() {
            continue;
        }
        let (raw_key, value) = split_header_line(text);
        let value = value.to_owned();
        let key = raw_key.trim_end_matches(':').to_ascii_uppercase();
        if key == "ASCII_DATA" {
            end = Some((idx, line));
            break;
        }
        let canonical = match key.as_str() {
            "ROWS" => "ROWS",
            "COLS" => "COLS",
            "ROW_SPACING" => "ROW_SPACING",
            "COL_SPACING" => "COL_SPACING",
            "SENSEL_AREA" => "SENSEL_AREA",
            "UNITS" => "UNITS",
            "SECONDS_PER_FRAME" => "SECONDS_PER_FRAME",
            "NOISE_THRESHOLD" | "NOISE_TRESHOLD" => "NOISE_THRESHOLD",
            "START_FRAME" => "START_FRAME",
            "END_FRAME" => "END_FRAME",
            "MIRROR_ROW" => "MIRROR_ROW",
            "MIRROR_COL" => "MIRROR_COL",
            _ => {
                // Kept as written (with its colon) so the writer reproduces it.
                other.push((raw_key.to_owned(), value));
                continue;
            }
        };
        if let Some((_, first)) = known.iter().find(|(k, _)| *k == canonical) {
            return Err(TekscanError::DuplicateKey {
                line,
                key: canonical.to_owned(),
                first_line: first.line,
            });
        }
        known.push((canonical, RawEntry { line, value }));
    }
    let Some((end_idx, end_line)) = end else {
        return Err(TekscanError::MissingAsciiData { line: last_line });
    };
    let get = |k: &str| known.iter().find(|(kk, _)| *kk == k).map(|(_, e)| e);
    let require = |k: &'static str| {
        get(k).ok_or(TekscanError::MissingKey {
            line: end_line,
            key: k,
        })
    };

    let rows = parse_count(require("ROWS")?, "ROWS")?;
    let cols = parse_count(require("COLS")?, "COLS")?;
    let row_spacing_mm = parse_length_mm(require("ROW_SPACING")?, "ROW_SPACING")?;
    let col_spacing_mm = parse_length_mm(require("COL_SPACING")?, "COL_SPACING")?;
    let sensel_area_mm2 = get("SENSEL_AREA").map(parse_area_mm2).transpose()?;
    let units = match get("UNITS") {
        None => PressureUnit::Raw,
        Some(e) => PressureUnit::parse(&e.value).ok_or_else(|| TekscanError::UnknownUnit {
            line: e.line,
            key: "UNITS".to_owned(),
            unit: e.value.clone(),
            known: PRESSURE_UNITS,
        })?,
    };
    let seconds_per_frame = get("SECONDS_PER_FRAME")
        .map(|e| {
            parse_number(e, "SECONDS_PER_FRAME", "a positive number of seconds").and_then(|v| {
                positive_or(e, "SECONDS_PER_FRAME", v, "a positive number of seconds")
            })
        })
        .transpose()?;
    let noise_threshold = get("NOISE_THRESHOLD")
        .map(|e| parse_number(e, "NOISE_THRESHOLD", "a number of raw counts"))
        .transpose()?;
    let start_frame = get("START_FRAME")
        .map(|e| parse_int(e, "START_FRAME"))
        .transpose()?;
    let end_frame = get("END_FRAME")
        .map(|e| parse_int(e, "END_FRAME"))
        .transpose()?;
    if let (Some(s), Some(e), Some(entry)) = (start_frame, end_frame, get("END_FRAME")) {
        if e < s {
            return Err(TekscanError::BadHeaderValue {
                line: entry.line,
                key: "END_FRAME".to_owned(),
                value: entry.value.clone(),
                expected: "an integer ≥ START_FRAME",
            });
        }
    }
    let mirror_row = get("MIRROR_ROW")
        .map(|e| parse_flag(e, "MIRROR_ROW"))
        .transpose()?
        .unwrap_or(false);
    let mirror_col = get("MIRROR_COL")
        .map(|e| parse_flag(e, "MIRROR_COL"))
        .transpose()?
        .unwrap_or(false);

    Ok((
        TekscanHeader {
            rows,
            cols,
            row_spacing_mm,
            col_spacing_mm,
            sensel_area_mm2,
            units,
            seconds_per_frame,
            noise_threshold,
            start_frame,
            end_frame,
            mirror_row,
            mirror_col,
            other,
        },
        end_idx + 1,
    ))
}

fn bad(e: &RawEntry, key: &str, expected: &'static str) -> TekscanError {
    TekscanError::BadHeaderValue {
        line: e.line,
        key: key.to_owned(),
        value: e.value.clone(),
        expected,
    }
}

fn parse_count(e: &RawEntry, key: &str) -> Result<usize, TekscanError> {
    match e.value.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(bad(e, key, "a positive integer")),
    }
}

fn parse_int(e: &RawEntry, key: &str) -> Result<i64, TekscanError> {
    e.value
        .trim()
        .parse::<i64>()
        .map_err(|_| bad(e, key, "an integer"))
}

fn parse_flag(e: &RawEntry, key: &str) -> Result<bool, TekscanError> {
    match e.value.trim() {
        "0" => Ok(false),
        "1" => Ok(true),
        _ => Err(bad(e, key, "0 or 1")),
    }
}

fn parse_number(e: &RawEntry, key: &str, expected: &'static str) -> Result<f64, TekscanError> {
    match e.value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(e, key, expected)),
    }
}

fn positive_or(
    e: &RawEntry,
    key: &str,
    v: f64,
    expected: &'static str,
) -> Result<f64, TekscanError> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(bad(e, key, expected))
    }
}

/// Split `"5.08 mm"` or `"5.08mm"` into the number and the (possibly empty) unit.
fn split_number_unit<'a>(
    e: &'a RawEntry,
    key: &str,
    expected: &'static str,
) -> Result<(f64, &'a str), TekscanError> {
    let v = e.value.trim();
    let cut = v
        .find(|c: char| c.is_whitespace())
        .or_else(|| {
            v.find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E')
                .filter(|&i| i > 0)
        })
        .unwrap_or(v.len());
    let number = v[..cut].trim();
    let unit = v[cut..].trim();
    match number.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok((x, unit)),
        _ => Err(bad(e, key, expected)),
    }
}

fn parse_length_mm(e: &RawEntry, key: &str) -> Result<f64, TekscanError> {
    let (x, unit) = split_number_unit(e, key, "a positive length with a unit, e.g. `5.08 mm`")?;
    let mm_per_unit = match unit.to_ascii_lowercase().as_str() {
        "" => {
            return Err(TekscanError::MissingUnit {
                line: e.line,
                key: key.to_owned(),
            })
        }
        "mm" | "millimeters" | "milimeters" | "millimetres" | "millimeter" | "millimetre" => 1.0,
        "cm" | "centimeters" | "centimetres" => 10.0,
        "m" | "meters" | "metres" => 1000.0,
        "in" | "inch" | "inches" => 25.4,
        _ => {
            return Err(TekscanError::UnknownUnit {
                line: e.line,
                key: key.to_owned(),
                unit: unit.to_owned(),
                known: LENGTH_UNITS,
            })
        }
    };
    Ok(x * mm_per_unit)
}

fn parse_area_mm2(e: &RawEntry) -> Result<f64, TekscanError> {
    let key = "SENSEL_AREA";
    let (x, unit) = split_number_unit(e, key, "a positive area, e.g. `0.258 cm2`")?;
    let unit: String = unit
        .to_ascii_lowercase()
        .chars()
        .filter(|c| !matches!(c, '^' | ' '))
        .collect();
    let mm2_per_unit = match unit.as_str() {
        // A bare number is in m² (seen as e.g. `1.2e-05`).
        "" | "m2" | "m²" | "sqm" => 1e6,
        "mm2" | "mm²" | "sqmm" => 1.0,
        "cm2" | "cm²" | "sqcm" => 100.0,
        "in2" | "in²" | "sqin" => 645.16,
        _ => {
            return Err(TekscanError::UnknownUnit {
                line: e.line,
                key: key.to_owned(),
                unit,
                known: AREA_UNITS,
            })
        }
    };
    Ok(x * mm2_per_unit)
}

fn is_frame_line(t: &str) -> bool {
    t.get(..5).is_some_and(|w| w.eq_ignore_ascii_case("frame"))
}

fn is_end_marker(t: &str) -> bool {
    t.trim_end_matches(',') == "@@"
}

fn parse_frames(
    header: &TekscanHeader,
    lines: &[(usize, &str)],
    last_line: usize,
    cut_off: bool,
    warnings: &mut Vec<ReadWarning>,
) -> Result<Vec<TekscanFrame>, TekscanError> {
    let scale = header.units.kpa_per_unit().unwrap_or(1.0);
    let mut frames: Vec<TekscanFrame> = Vec::new();
    let mut i = 0;
    let mut end_line = None;
    while i < lines.len() {
        let (line, raw) = lines[i];
        let t = raw.trim();
        if t.is_empty() {
            i += 1;
            continue;
        }
        if is_end_marker(t) {
            end_line = Some(line);
            i += 1;
            break;
        }
        if !is_frame_line(t) {
            let hint = if frames.is_empty() {
                ""
            } else {
                " (a data row here means the previous frame has more rows than ROWS)"
            };
            return Err(TekscanError::UnexpectedLine {
                line,
                text: t.to_owned(),
                hint,
            });
        }
        let (number, extra_fields) = parse_frame_header(line, t)?;
        let frame_line = line;
        i += 1;
        let mut values = Vec::with_capacity(header.rows * header.cols);
        for r in 0..header.rows {
            let truncated = |line| TekscanError::TruncatedFrame {
                line,
                frame_line,
                frame: number,
                expected: header.rows,
                found: r,
            };
            // The end of the file counts as the line after the last one.
            let Some(&(l, text)) = lines.get(i) else {
                return Err(truncated(last_line + 1));
            };
            let t = text.trim();
            if t.is_empty() || is_frame_line(t) || is_end_marker(t) {
                return Err(truncated(l));
            }
            parse_row(l, text, number, header.cols, scale, &mut values)?;
            i += 1;
        }
        frames.push(TekscanFrame {
            number,
            time_s: None,
            extra_fields,
            values,
        });
    }
    if frames.is_empty() {
        return Err(TekscanError::NoFrames {
            line: end_line.unwrap_or(last_line),
        });
    }
    // Only reached with lines left over when the loop stopped at the closing `@@`.
    if let Some(&(line, _)) = lines[i..].iter().find(|(_, raw)| !raw.trim().is_empty()) {
        warnings.push(ReadWarning::TrailingContent { line });
    }
    let promised = match (header.start_frame, header.end_frame) {
        (Some(s), Some(e)) => usize::try_from(e - s + 1).ok(),
        _ => None,
    };
    match end_line {
        Some(line) => {
            if let Some(expected) = promised.filter(|&p| p != frames.len()) {
                warnings.push(ReadWarning::FrameCountMismatch {
                    line,
                    expected,
                    found: frames.len(),
                });
            }
        }
        None => {
            if cut_off {
                return Err(TekscanError::CutOffLine { line: last_line });
            }
            if let Some(expected) = promised.filter(|&p| p > frames.len()) {
                return Err(TekscanError::Truncated {
                    line: last_line,
                    expected,
                    found: frames.len(),
                });
            }
            warnings.push(ReadWarning::MissingEndMarker { line: last_line });
            if let Some(expected) = promised.filter(|&p| p != frames.len()) {
                warnings.push(ReadWarning::FrameCountMismatch {
                    line: last_line,
                    expected,
                    found: frames.len(),
                });
            }
        }
    }
    // Frame times: elapsed-time field if numeric, else from SECONDS_PER_FRAME.
    let first = header
        .start_frame
        .unwrap_or_else(|| frames.first().map_or(0, |f| f.number));
    for f in &mut frames {
        let elapsed = f
            .extra_fields
            .first()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|v| v.is_finite());
        f.time_s = elapsed.or_else(|| {
            header
                .seconds_per_frame
                .map(|spf| (f.number - first) as f64 * spf)
        });
    }
    Ok(frames)
}

fn parse_frame_header(line: usize, t: &str) -> Result<(i64, Vec<String>), TekscanError> {
    let mut fields = t[5..].split(',');
    let number = fields
        .next()
        .map(str::trim)
        .and_then(|n| n.parse::<i64>().ok())
        .ok_or_else(|| TekscanError::BadFrameHeader {
            line,
            text: t.to_owned(),
        })?;
    let mut extra: Vec<String> = fields.map(|f| f.trim().to_owned()).collect();
    while extra.last().is_some_and(|f| f.is_empty()) {
        extra.pop();
    }
    Ok((number, extra))
}

fn parse_row(
    line: usize,
    text: &str,
    frame: i64,
    cols: usize,
    scale: f64,
    out: &mut Vec<Option<f64>>,
) -> Result<(), TekscanError> {
    let mut fields: Vec<&str> = text.split(',').map(str::trim).collect();
    // CSV padding: drop empty fields past COLS.
    while fields.len() > cols && fields.last().is_some_and(|f| f.is_empty()) {
        fields.pop();
    }
    if fields.len() != cols {
        return Err(TekscanError::WrongColumnCount {
            line,
            frame,
            expected: cols,
            found: fields.len(),
        });
    }
    for (c, f) in fields.iter().enumerate() {
        if f.eq_ignore_ascii_case("b") {
            out.push(None);
            continue;
        }
        let bad = |reason| TekscanError::BadValue {
            line,
            column: c + 1,
            frame,
            text: (*f).to_owned(),
            reason,
        };
        let v: f64 = f.parse().map_err(|_| bad("not a number (or `B`)"))?;
        if !v.is_finite() {
            return Err(bad("not finite"));
        }
        if v < 0.0 {
            return Err(bad("negative"));
        }
        out.push(Some(v * scale));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Writer

/// Write a recording in the `.asf` layout: header (known keys in the new-layout order, then the
/// other keys in their order), `ASCII_DATA @@`, `Frame N` blocks separated by blank lines,
/// closing `@@`. Values are written in the header's unit with Rust's shortest round-trip
/// formatting, so kPa recordings read back bit for bit. Lines end with `\n`.
pub fn write(recording: &TekscanRecording) -> String {
    let h = &recording.header;
    let mut s = String::new();
    // `fmt::Write` for String never fails; the results are ignored deliberately.
    let _ = writeln!(s, "ROWS {}", h.rows);
    let _ = writeln!(s, "COLS {}", h.cols);
    let _ = writeln!(s, "ROW_SPACING {} mm", h.row_spacing_mm);
    let _ = writeln!(s, "COL_SPACING {} mm", h.col_spacing_mm);
    if let Some(a) = h.sensel_area_mm2 {
        let _ = writeln!(s, "SENSEL_AREA {a} mm2");
    }
    if let Some(n) = h.noise_threshold {
        let _ = writeln!(s, "NOISE_THRESHOLD {n}");
    }
    if let Some(spf) = h.seconds_per_frame {
        let _ = writeln!(s, "SECONDS_PER_FRAME {spf}");
    }
    if let Some(v) = h.start_frame {
        let _ = writeln!(s, "START_FRAME {v}");
    }
    if let Some(v) = h.end_frame {
        let _ = writeln!(s, "END_FRAME {v}");
    }
    let _ = writeln!(s, "UNITS {}", h.units.as_str());
    let _ = writeln!(s, "MIRROR_ROW {}", u8::from(h.mirror_row));
    let _ = writeln!(s, "MIRROR_COL {}", u8::from(h.mirror_col));
    for (k, v) in &h.other {
        if v.is_empty() {
            let _ = writeln!(s, "{k}");
        } else {
            let _ = writeln!(s, "{k} {v}");
        }
    }
    let _ = writeln!(s, "ASCII_DATA @@");
    let per_unit = h.units.kpa_per_unit().unwrap_or(1.0);
    for f in &recording.frames {
        let _ = write!(s, "Frame {}", f.number);
        for x in &f.extra_fields {
            let _ = write!(s, ",{x}");
        }
        s.push('\n');
        for row in f.values.chunks(h.cols.max(1)) {
            for (c, v) in row.iter().enumerate() {
                if c > 0 {
                    s.push(',');
                }
                match v {
                    None => s.push('B'),
                    Some(p) => {
                        let _ = write!(s, "{}", p / per_unit);
                    }
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }
    s.push_str("@@\n");
    s
}
