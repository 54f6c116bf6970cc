//! Pressure-map metrics over time: the five interface metrics of the thesis (ch. 4.2.4), plus peak
//! and 95th-percentile pressure.
//!
//! A recording is a sequence of frames on a rectangular sensel grid (`rows × cols`, row-major).
//! Each sensel holds `Some(p)` with `p ≥ 0` in kPa, or `None` when it is masked (outside the
//! sensor outline, Tekscan's `B`). No NaN ever reaches the arithmetic: masked sensels are an
//! `Option`, and [`PressureSequence::new`] rejects non-finite and negative readings.
//!
//! ## Definitions (issue 6; chosen to compare with the thesis' MATLAB tables)
//!
//! Let `t` be the active threshold (kPa, default 0). In frame `f`, the *active* sensels are the
//! unmasked sensels with `p > t` (strictly greater); `A_f` is their set and `n_f = |A_f|`;
//! `N` is the number of unmasked sensels. *Contact frames* are those with `n_f ≥ 1`; every
//! per-frame quantity below is averaged over contact frames only, and every variance over time
//! is taken over contact frames only.
//!
//! - mean active pressure: `mean_f ( mean_{i∈A_f} p_i )`
//! - pressure variance: `mean_f ( var_{i∈A_f} p_i )` (kPa²)
//! - mean active fraction: `mean_f ( n_f / N )` (a fraction in [0, 1], not a percentage)
//! - active-fraction variance: `var_f ( n_f / N )`
//! - CoP variance: `[var_f X_f, var_f Y_f]` (mm²), with the centre of pressure over the active
//!   sensels `X_f = Σ p_i x_i / Σ p_i`, `Y_f = Σ p_i y_i / Σ p_i`. Column = X, row = Y; sensel
//!   `(r, c)` sits at `x = (c + ½)·COL_SPACING`, `y = (r + ½)·ROW_SPACING` (its centre).
//! - peak and p95 pressure: over all active sensel readings of all frames pooled.
//!
//! `var` is the sample variance `Σ (v − v̄)² / (n − 1)`, as MATLAB's `var`; a single value
//! (one active sensel in a frame, or one contact frame) gives variance 0, as MATLAB does.
//!
//! The percentile follows MATLAB's `prctile` (Statistics Toolbox): for `n` sorted values
//! `v_1 ≤ … ≤ v_n`, `v_k` is the `100 (k − ½) / n`-th percentile, percentiles in between are
//! linearly interpolated, and below the first / above the last the extreme value is taken.
//!
//! Per-frame total force, when the sensel area is known, is `F_f = Σ_{i∈A_f} p_i · a` with
//! `a` the sensel area: kPa · mm² = 10⁻³ N.
//!
//! Frames with no active sensel still appear in the per-frame series (active fraction 0, no CoP),
//! so a user who wants the active fraction averaged over *all* frames can take it from there.

use crate::SensorsError;
use cuff_foundation::stats::{mean, prctile_sorted, sample_variance};
use serde::{Deserialize, Serialize};

/// Newtons per (kPa · mm²).
const NEWTON_PER_KPA_MM2: f64 = 1e-3;

/// Geometry of a rectangular sensel grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorGrid {
    /// Number of sensel rows (Y direction).
    pub rows: usize,
    /// Number of sensel columns (X direction).
    pub cols: usize,
    /// Centre-to-centre distance between rows, mm.
    pub row_spacing_mm: f64,
    /// Centre-to-centre distance between columns, mm.
    pub col_spacing_mm: f64,
    /// Area of one sensel, mm²; `None` when unknown (then no force is reported).
    pub sensel_area_mm2: Option<f64>,
}

impl SensorGrid {
    /// Number of sensels, `rows × cols`.
    pub fn len(&self) -> usize {
        self.rows * self.cols
    }

    /// True when the grid has no sensel.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Centre of sensel `(row, col)` in mm: `[x, y] = [(col + ½)·col_spacing, (row + ½)·row_spacing]`.
    pub(crate) fn sensel_centre_mm(&self, row: usize, col: usize) -> [f64; 2] {
        [
            (col as f64 + 0.5) * self.col_spacing_mm,
            (row as f64 + 0.5) * self.row_spacing_mm,
        ]
    }

    /// Sensor outline `[width, height]` in mm (`cols·col_spacing`, `rows·row_spacing`).
    pub fn extent_mm(&self) -> [f64; 2] {
        [
            self.cols as f64 * self.col_spacing_mm,
            self.rows as f64 * self.row_spacing_mm,
        ]
    }

    fn validate(&self) -> Result<(), SensorsError> {
        if self.rows == 0 || self.cols == 0 {
            return Err(SensorsError::EmptyGrid {
                rows: self.rows,
                cols: self.cols,
            });
        }
        positive("row spacing (mm)", self.row_spacing_mm)?;
        positive("column spacing (mm)", self.col_spacing_mm)?;
        if let Some(a) = self.sensel_area_mm2 {
            positive("sensel area (mm²)", a)?;
        }
        Ok(())
    }
}

fn positive(what: &'static str, value: f64) -> Result<(), SensorsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SensorsError::BadGeometry { what, value })
    }
}

/// One pressure map: `rows × cols` readings in kPa, row-major; `None` = masked sensel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PressureFrame {
    /// Time of the frame in seconds from the start of the recording, when known.
    pub time_s: Option<f64>,
    /// Readings, row-major (`index = row · cols + col`), kPa.
    pub values_kpa: Vec<Option<f64>>,
}

/// A validated sequence of pressure frames on one grid.
///
/// Built only through [`PressureSequence::new`], so every frame has `rows × cols` readings,
/// all finite and ≥ 0, and the grid geometry is positive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PressureSequence {
    grid: SensorGrid,
    frames: Vec<PressureFrame>,
}

impl PressureSequence {
    /// Validate a grid and its frames.
    pub fn new(grid: SensorGrid, frames: Vec<PressureFrame>) -> Result<Self, SensorsError> {
        grid.validate()?;
        if frames.is_empty() {
            return Err(SensorsError::NoFrames);
        }
        let expected = grid.len();
        for (f, frame) in frames.iter().enumerate() {
            if frame.values_kpa.len() != expected {
                return Err(SensorsError::FrameSize {
                    frame: f,
                    rows: grid.rows,
                    cols: grid.cols,
                    expected,
                    found: frame.values_kpa.len(),
                });
            }
            if let Some(t) = frame.time_s {
                if !t.is_finite() {
                    return Err(SensorsError::BadTime { frame: f, value: t });
                }
            }
            let mut unmasked = 0usize;
            for (i, v) in frame.values_kpa.iter().enumerate() {
                if let Some(p) = *v {
                    if !(p.is_finite() && p >= 0.0) {
                        return Err(SensorsError::BadReading {
                            frame: f,
                            row: i / grid.cols,
                            col: i % grid.cols,
                            value: p,
                        });
                    }
                    unmasked += 1;
                }
            }
            if unmasked == 0 {
                return Err(SensorsError::AllMasked { frame: f });
            }
        }
        Ok(Self { grid, frames })
    }

    /// The sensel grid.
    pub fn grid(&self) -> &SensorGrid {
        &self.grid
    }

    /// The frames, in recording order.
    pub fn frames(&self) -> &[PressureFrame] {
        &self.frames
    }
}

/// Settings of the metrics computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MetricsSettings {
    /// A sensel is active when its pressure is strictly greater than this, kPa.
    /// Default 0; valid range: finite, ≥ 0.
    pub active_threshold_kpa: f64,
}

impl Default for MetricsSettings {
    fn default() -> Self {
        Self {
            active_threshold_kpa: 0.0,
        }
    }
}

/// The recording-level metrics. Field names are the `cuff metrics --json` keys (issue 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMetrics {
    /// Number of frames in the recording (all of them, with or without contact).
    pub frames: usize,
    /// Mean over contact frames of the mean active-sensel pressure, kPa.
    pub mean_active_pressure_kpa: f64,
    /// Mean over contact frames of the sample variance of active-sensel pressures, kPa².
    pub pressure_variance_kpa2: f64,
    /// Mean over contact frames of the active fraction (active / unmasked sensels), in [0, 1].
    pub mean_active_fraction: f64,
    /// Sample variance over contact frames of the active fraction.
    pub active_fraction_variance: f64,
    /// Sample variances over contact frames of the CoP `[X, Y]`, mm².
    pub cop_variance_mm2: [f64; 2],
    /// Largest active reading of the recording, kPa.
    pub peak_pressure_kpa: f64,
    /// 95th percentile (MATLAB `prctile`) of all active readings pooled, kPa.
    pub p95_pressure_kpa: f64,
}

/// Per-frame values, for plotting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameSample {
    /// Position of the frame in the sequence (0-based).
    pub index: usize,
    /// Frame time, s, when the recording gives it.
    pub time_s: Option<f64>,
    /// Number of active sensels.
    pub active_sensels: usize,
    /// Active sensels / unmasked sensels.
    pub active_fraction: f64,
    /// Mean active pressure of this frame, kPa (`None` without contact).
    pub mean_active_pressure_kpa: Option<f64>,
    /// Largest reading of this frame among active sensels, kPa (`None` without contact).
    pub peak_pressure_kpa: Option<f64>,
    /// Σ p·a over active sensels, N (`None` without contact or without a sensel area).
    pub total_force_n: Option<f64>,
    /// Centre of pressure `[x, y]`, mm (`None` without contact).
    pub cop_mm: Option<[f64; 2]>,
}

/// Metrics plus the per-frame series they came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapReport {
    /// The recording-level metrics.
    pub metrics: MapMetrics,
    /// Number of frames with at least one active sensel (the frames the averages run over).
    pub contact_frames: usize,
    /// The threshold used, kPa.
    pub active_threshold_kpa: f64,
    /// One sample per frame, in order.
    pub series: Vec<FrameSample>,
}

/// Compute the metrics of a sequence (definitions in the module documentation).
pub fn compute(
    sequence: &PressureSequence,
    settings: &MetricsSettings,
) -> Result<MapReport, SensorsError> {
    let t = settings.active_threshold_kpa;
    if !(t.is_finite() && t >= 0.0) {
        return Err(SensorsError::BadThreshold { value: t });
    }
    let grid = &sequence.grid;
    let mut series = Vec::with_capacity(sequence.frames.len());
    let mut frame_means = Vec::new();
    let mut frame_vars = Vec::new();
    let mut fractions = Vec::new();
    let mut cop_x = Vec::new();
    let mut cop_y = Vec::new();
    let mut pooled = Vec::new();
    let mut active = Vec::with_capacity(grid.len());

    for (index, frame) in sequence.frames.iter().enumerate() {
        active.clear();
        let mut unmasked = 0usize;
        let (mut sum_p, mut sum_px, mut sum_py) = (0.0, 0.0, 0.0);
        for (i, v) in frame.values_kpa.iter().enumerate() {
            let Some(p) = *v else { continue };
            unmasked += 1;
            if p > t {
                let [x, y] = grid.sensel_centre_mm(i / grid.cols, i % grid.cols);
                sum_p += p;
                sum_px += p * x;
                sum_py += p * y;
                active.push(p);
            }
        }
        // `unmasked ≥ 1` is guaranteed by PressureSequence::new.
        let fraction = active.len() as f64 / unmasked as f64;
        let mut sample = FrameSample {
            index,
            time_s: frame.time_s,
            active_sensels: active.len(),
            active_fraction: fraction,
            mean_active_pressure_kpa: None,
            peak_pressure_kpa: None,
            total_force_n: None,
            cop_mm: None,
        };
        if !active.is_empty() {
            let mean = mean(&active);
            // sum_p > 0 because every active p > t ≥ 0.
            let cop = [sum_px / sum_p, sum_py / sum_p];
            frame_means.push(mean);
            frame_vars.push(sample_variance(&active));
            fractions.push(fraction);
            cop_x.push(cop[0]);
            cop_y.push(cop[1]);
            pooled.extend_from_slice(&active);
            sample.mean_active_pressure_kpa = Some(mean);
            sample.peak_pressure_kpa = active.iter().copied().reduce(f64::max);
            sample.total_force_n = grid.sensel_area_mm2.map(|a| sum_p * a * NEWTON_PER_KPA_MM2);
            sample.cop_mm = Some(cop);
        }
        series.push(sample);
    }

    if pooled.is_empty() {
        return Err(SensorsError::NoActiveSensel {
            frames: sequence.frames.len(),
            threshold_kpa: t,
        });
    }
    pooled.sort_by(f64::total_cmp);
    let peak = pooled[pooled.len() - 1];
    let metrics = MapMetrics {
        frames: sequence.frames.len(),
        mean_active_pressure_kpa: mean(&frame_means),
        pressure_variance_kpa2: mean(&frame_vars),
        mean_active_fraction: mean(&fractions),
        active_fraction_variance: sample_variance(&fractions),
        cop_variance_mm2: [sample_variance(&cop_x), sample_variance(&cop_y)],
        peak_pressure_kpa: peak,
        p95_pressure_kpa: prctile_sorted(&pooled, 95.0),
    };
    Ok(MapReport {
        metrics,
        contact_frames: frame_means.len(),
        active_threshold_kpa: t,
        series,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threshold_is_strict() {
        let grid = SensorGrid {
            rows: 1,
            cols: 2,
            row_spacing_mm: 1.0,
            col_spacing_mm: 1.0,
            sensel_area_mm2: None,
        };
        let seq = PressureSequence::new(
            grid,
            vec![PressureFrame {
                time_s: None,
                values_kpa: vec![Some(5.0), Some(6.0)],
            }],
        );
        let Ok(seq) = seq else {
            panic!("valid sequence rejected: {seq:?}")
        };
        let settings = MetricsSettings {
            active_threshold_kpa: 5.0,
        };
        match compute(&seq, &settings) {
            Ok(r) => assert_eq!(r.series[0].active_sensels, 1),
            Err(e) => panic!("{e}"),
        }
    }
}
