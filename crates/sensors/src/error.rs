//! The sensor crate's one error type: a Tekscan file that cannot be read, a sensel grid or a
//! recording that fails validation, a sensor that cannot be placed on a cuff, or two maps that
//! cannot be compared.
//!
//! Line numbers are 1-based, as an editor shows them; `line: 0` means the value did not come
//! from a file (a caller's [`crate::tekscan::SyntheticOptions`]).

use thiserror::Error;

/// Why a recording, a sensor placement or a comparison could not be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SensorsError {
    // --- Tekscan reader ---------------------------------------------------------------------
    /// A required header key is absent.
    #[error("line {line}: header key {key} is missing (the header ends here); add `{key} <value>` above `ASCII_DATA @@`")]
    MissingKey {
        /// Line of `ASCII_DATA @@`, where the header ends.
        line: usize,
        /// The missing key.
        key: &'static str,
    },
    /// A header value does not parse, or lies outside its physical range.
    #[error("line {line}: header key {key} has value `{value}`, expected {expected}")]
    BadHeaderValue {
        /// Line of the header key.
        line: usize,
        /// The key, canonical spelling.
        key: String,
        /// The value as written.
        value: String,
        /// What the value must be, with its range.
        expected: &'static str,
    },
    /// A header unit is not one the reader knows.
    #[error("line {line}: header key {key} has unknown unit `{unit}`; known units: {known}")]
    UnknownUnit {
        /// Line of the header key.
        line: usize,
        /// The key.
        key: String,
        /// The unit as written.
        unit: String,
        /// The units the reader knows.
        known: &'static str,
    },
    /// A length needs a unit and has none.
    #[error("line {line}: header key {key} has no unit; write e.g. `{key} 5.08 mm`")]
    MissingUnit {
        /// Line of the header key.
        line: usize,
        /// The key.
        key: String,
    },
    /// A header key appears twice.
    #[error("line {line}: header key {key} repeats the one on line {first_line}")]
    DuplicateKey {
        /// Line of the repeat.
        line: usize,
        /// The key, canonical spelling.
        key: String,
        /// Line of the first occurrence.
        first_line: usize,
    },
    /// The end-of-header marker never comes.
    #[error("line {line}: end of file before `ASCII_DATA @@`; is this a Tekscan ASCII export?")]
    MissingAsciiData {
        /// Last line of the file.
        line: usize,
    },
    /// A `Frame N` line whose N is not an integer in range.
    #[error(
        "line {line}: `{text}` is not a frame header; expected `Frame <integer>` with |N| ≤ {max}"
    )]
    BadFrameHeader {
        /// Line of the frame header.
        line: usize,
        /// The line as written, trimmed.
        text: String,
        /// Largest frame number accepted ([`crate::tekscan::MAX_FRAME_NUMBER`]).
        max: i64,
    },
    /// Something other than `Frame N` or `@@` where a frame should start.
    #[error("line {line}: expected `Frame N` or the closing `@@`, found `{text}`{hint}")]
    UnexpectedLine {
        /// The line.
        line: usize,
        /// The line as written, trimmed.
        text: String,
        /// A hint at the likely cause (may be empty).
        hint: &'static str,
    },
    /// A sensel value does not parse, or is negative, not finite or beyond the pressure range.
    #[error("line {line}, column {column} (frame {frame}): value `{text}` is {reason}")]
    BadValue {
        /// Line of the data row.
        line: usize,
        /// 1-based column within the row.
        column: usize,
        /// The N of the frame.
        frame: i64,
        /// The value as written.
        text: String,
        /// What is wrong with it, with the valid range.
        reason: &'static str,
    },
    /// A data row has the wrong number of values.
    #[error("line {line} (frame {frame}): {found} values, COLS is {expected}")]
    WrongColumnCount {
        /// Line of the data row.
        line: usize,
        /// The N of the frame.
        frame: i64,
        /// `COLS`.
        expected: usize,
        /// Values on the row.
        found: usize,
    },
    /// A frame ends before its ROWS rows.
    #[error("line {line}: frame {frame} (starting line {frame_line}) ends after {found} of ROWS = {expected} rows")]
    TruncatedFrame {
        /// Line where a row was expected.
        line: usize,
        /// Line of the `Frame N` header.
        frame_line: usize,
        /// The N of the frame.
        frame: i64,
        /// `ROWS`.
        expected: usize,
        /// Rows read.
        found: usize,
    },
    /// The file ends without `@@` and with fewer frames than START_FRAME/END_FRAME promise.
    #[error("line {line}: file ends without the closing `@@` after {found} frames; START_FRAME/END_FRAME promise {expected}; the file looks truncated")]
    Truncated {
        /// Last line of the file.
        line: usize,
        /// Frames promised.
        expected: usize,
        /// Frames read.
        found: usize,
    },
    /// The file ends in the middle of a line, with no closing `@@`.
    #[error("line {line}: the file ends in the middle of this line, without the closing `@@`; the file looks truncated")]
    CutOffLine {
        /// Last line of the file.
        line: usize,
    },
    /// The data section holds no frame.
    #[error("line {line}: the data section holds no `Frame N` block")]
    NoFrameBlock {
        /// Line of the closing `@@`, or the last line.
        line: usize,
    },
    /// The recording is in raw counts, not a pressure unit.
    #[error("the recording is in raw sensor counts (UNITS {units}), not pressure; calibrate it in the Tekscan software and export in kPa, MPa, psi or mmHg")]
    Uncalibrated {
        /// The unit, as the writer spells it.
        units: String,
    },

    // --- Sensel grids and pressure sequences ------------------------------------------------
    /// The grid has a zero dimension.
    #[error("sensor grid must have at least one row and one column, got {rows} × {cols}")]
    EmptyGrid {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A spacing or the sensel area is not a positive finite number.
    #[error("{what} must be a positive finite number, got {value}")]
    BadGeometry {
        /// The quantity, with its unit.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A frame holds the wrong number of sensels.
    #[error("frame {frame} holds {found} sensels, the {rows} × {cols} grid needs {expected}")]
    FrameSize {
        /// 0-based frame index.
        frame: usize,
        /// Grid rows.
        rows: usize,
        /// Grid columns.
        cols: usize,
        /// `rows × cols`.
        expected: usize,
        /// Sensels in the frame.
        found: usize,
    },
    /// A reading is NaN, infinite or negative.
    #[error(
        "frame {frame}, row {row}, column {col}: pressure {value} kPa is not a finite number ≥ 0 \
         (mask the sensel with None instead)"
    )]
    BadReading {
        /// 0-based frame index.
        frame: usize,
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
        /// The reading, kPa.
        value: f64,
    },
    /// A frame time is not finite.
    #[error("frame {frame}: time {value} s is not finite")]
    BadTime {
        /// 0-based frame index.
        frame: usize,
        /// The time, s.
        value: f64,
    },
    /// Every sensel of the grid is masked.
    #[error("every sensel of the grid is masked in frame {frame}; nothing to measure")]
    AllMasked {
        /// 0-based frame index.
        frame: usize,
    },
    /// The sequence has no frames.
    #[error("the recording has no frames")]
    NoFrames,
    /// The active threshold is not a finite number ≥ 0.
    #[error("active threshold must be a finite number ≥ 0 kPa, got {value}")]
    BadThreshold {
        /// The threshold, kPa.
        value: f64,
    },
    /// No sensel of any frame exceeds the threshold, so the pressure metrics are undefined.
    #[error(
        "no sensel exceeds the active threshold of {threshold_kpa} kPa in any of the {frames} \
         frames; lower the threshold or check the recording"
    )]
    NoActiveSensel {
        /// Frames in the sequence.
        frames: usize,
        /// The threshold, kPa.
        threshold_kpa: f64,
    },

    // --- A sensor on a cuff ------------------------------------------------------------------
    /// The sensor has no sensel.
    #[error("a sensor needs at least one row and one column, got {rows} × {cols}")]
    EmptySensor {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A placement number is not finite, or a pitch is not positive.
    #[error("sensor {what} must be {expected}, got {value}")]
    BadPlacement {
        /// The placement field.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The cell grid's counts disagree with its cells.
    #[error("cell grid of {n_arc} × {n_axial} cells holds {cells} cells; build it with CuffSurface::grid")]
    GridSize {
        /// Cells around the arc.
        n_arc: usize,
        /// Cells along the axis.
        n_axial: usize,
        /// Cells the grid holds.
        cells: usize,
    },
    /// The cell grid's cell size is not positive, or its cells are not in rows `Δz` apart with
    /// their centres increasing along each row.
    #[error("the cell grid is not a cuff's cell grid ({what}); build it with CuffSurface::grid or ConformingSurface::grid")]
    IrregularGrid {
        /// Which check failed.
        what: &'static str,
    },
    /// The map has the wrong number of pressures.
    #[error("the pressure map holds {found} values, its cell grid {expected} cells")]
    PressureCount {
        /// Cells of the grid.
        expected: usize,
        /// Pressures given.
        found: usize,
    },
    /// A cell pressure is NaN, infinite or negative.
    #[error("cell {cell}: pressure {value} Pa is not a finite number ≥ 0")]
    BadPressure {
        /// Cell index.
        cell: usize,
        /// The pressure, Pa.
        value: f64,
    },
    /// No sensel touches the foam surface.
    #[error(
        "the sensor centred at arc {arc_mm:.2} mm, axial {axial_mm:.2} mm lies entirely off the \
         foam surface (arc {arc_range_mm:.2?} mm, axial {axial_range_mm:.2?} mm); move its centre \
         onto the cuff"
    )]
    OffSurface {
        /// Sensor centre, arc coordinate (mm).
        arc_mm: f64,
        /// Sensor centre, axial coordinate (mm).
        axial_mm: f64,
        /// The foam surface's arc range (mm).
        arc_range_mm: [f64; 2],
        /// The foam surface's axial range (mm).
        axial_range_mm: [f64; 2],
    },
    /// A sequence needs at least one map.
    #[error("no pressure map to sample: give at least one frame")]
    NoMaps,

    // --- Simulated against measured ----------------------------------------------------------
    /// The two sequences lie on different sensel grids.
    #[error(
        "the sensor grids differ: simulated {simulated}, measured {measured}; place a sensor in \
         the scene with the recording's ROWS, COLS, ROW_SPACING and COL_SPACING"
    )]
    GridMismatch {
        /// The simulated grid, described.
        simulated: String,
        /// The measured grid, described.
        measured: String,
    },
}
