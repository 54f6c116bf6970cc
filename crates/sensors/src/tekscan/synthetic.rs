//! Synthetic recordings: a pressure sequence (e.g. a simulated load-case sequence) labelled as a
//! Tekscan recording, to be written with [`super::write()`].

use super::{
    PressureUnit, TekscanFrame, TekscanHeader, TekscanRecording, MAX_FRAME_NUMBER,
    MAX_SECONDS_PER_FRAME,
};
use crate::map_metrics::PressureSequence;
use crate::SensorsError;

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
    /// A synthetic recording of a pressure sequence (e.g. a simulated load-case sequence), to be
    /// written with [`write`]. Frames are numbered from `options.start_frame`; their times follow
    /// `options.seconds_per_frame` (the sequence's own times are not written).
    pub fn from_sequence(
        sequence: &PressureSequence,
        options: &SyntheticOptions,
    ) -> Result<Self, SensorsError> {
        if options.units == PressureUnit::Raw {
            return Err(SensorsError::Uncalibrated {
                units: options.units.as_str().to_owned(),
            });
        }
        if let Some(spf) = options.seconds_per_frame {
            // Same range as the reader's, so the written file reads back.
            if !(spf > 0.0 && spf <= MAX_SECONDS_PER_FRAME) {
                return Err(SensorsError::BadHeaderValue {
                    line: 0,
                    key: "SECONDS_PER_FRAME".to_owned(),
                    value: spf.to_string(),
                    expected: "a number of seconds in (0, 86400]",
                });
            }
        }
        let grid = sequence.grid();
        // A frame count beyond MAX_FRAME_NUMBER is refused below, so the conversion saturates
        // only for counts that are refused anyway.
        let n = i64::try_from(sequence.frames().len()).unwrap_or(i64::MAX);
        if options.start_frame.unsigned_abs() > MAX_FRAME_NUMBER.unsigned_abs()
            || n.unsigned_abs()
                > MAX_FRAME_NUMBER.unsigned_abs() - options.start_frame.unsigned_abs()
        {
            return Err(SensorsError::BadHeaderValue {
                line: 0,
                key: "START_FRAME".to_owned(),
                value: options.start_frame.to_string(),
                expected: "a frame number such that every frame number is within ±1000000000",
            });
        }
        let frames = sequence
            .frames()
            .iter()
            .enumerate()
            .map(|(k, f)| TekscanFrame {
                // k < n ≤ MAX_FRAME_NUMBER (checked above): the cast and the sum stay in range.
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
