//! Simulated against measured pressure maps on one sensor grid: differences in total force,
//! active area and centre of pressure, per frame and on average.
//!
//! Both sides are [`PressureSequence`]s on the same sensel grid (same `rows × cols` and pitches
//! within [`SPACING_REL_TOL`]; a Tekscan recording becomes one with
//! [`crate::tekscan::TekscanRecording::to_sequence`]). Per frame `f`, with the active sensels
//! `A_f` (unmasked, `p > t`, as in [`crate::map_metrics`]):
//!
//! ```text
//! force          F_f = Σ_{i∈A_f} p_i a            (N; kPa · mm² = 10⁻³ N)
//! active area    n_f a (mm²) and n_f / N          (N unmasked sensels)
//! CoP            X_f = Σ p_i x_i / Σ p_i, Y_f likewise (mm, column = X, row = Y)
//! ```
//!
//! with `a` each side's own sensel area (`SENSEL_AREA` when the recording gives one, else the
//! pitch area `Δr Δc`). Differences are **simulated − measured**.
//!
//! Frames are paired by position (frame k with frame k) over the shorter sequence; the per-frame
//! differences and their mean absolute values run over those pairs. The *means* compare each
//! sequence's own average over all its frames (force and active area over every frame, a frame
//! without contact counting 0; CoP over contact frames), so they mean something when the two
//! sequences have different lengths (a 100 Hz recording against a handful of load cases).

use crate::SensorsError;
use serde::{Deserialize, Serialize};

use crate::map_metrics::{PressureFrame, PressureSequence, SensorGrid};

/// Two grids match when their pitches agree to this relative tolerance (a spacing written as
/// `0.508 cm` reads back as 5.08 mm only to rounding).
pub const SPACING_REL_TOL: f64 = 1e-6;

/// Newtons per (kPa · mm²).
const NEWTON_PER_KPA_MM2: f64 = 1e-3;

fn describe(g: &SensorGrid) -> String {
    format!(
        "{} rows × {} cols at {} mm (rows) × {} mm (cols)",
        g.rows, g.cols, g.row_spacing_mm, g.col_spacing_mm
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SPACING_REL_TOL * a.abs().max(b.abs())
}

/// `Ok` when two grids have the same rows, columns and pitches (the sensel area may differ).
pub fn check_grids(simulated: &SensorGrid, measured: &SensorGrid) -> Result<(), SensorsError> {
    if simulated.rows == measured.rows
        && simulated.cols == measured.cols
        && close(simulated.row_spacing_mm, measured.row_spacing_mm)
        && close(simulated.col_spacing_mm, measured.col_spacing_mm)
    {
        Ok(())
    } else {
        Err(SensorsError::GridMismatch {
            simulated: describe(simulated),
            measured: describe(measured),
        })
    }
}

/// The sensel area used for forces: `SENSEL_AREA` if known, else the pitch area (mm²).
pub(crate) fn force_area_mm2(grid: &SensorGrid) -> f64 {
    grid.sensel_area_mm2
        .unwrap_or(grid.row_spacing_mm * grid.col_spacing_mm)
}

/// Force, active area and CoP of one frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct FrameTotals {
    /// Sensels above the active threshold.
    pub active_sensels: usize,
    /// Active / unmasked sensels.
    pub active_fraction: f64,
    /// Area of the active sensels (mm²).
    pub active_area_mm2: f64,
    /// Force over the active sensels, `Σ p · a` (N).
    pub force_n: f64,
    /// `None` without contact.
    pub cop_mm: Option<[f64; 2]>,
}

/// The totals of one frame of a sequence on `grid`, active meaning `p > threshold_kpa`.
pub(crate) fn frame_totals(
    grid: &SensorGrid,
    frame: &PressureFrame,
    threshold_kpa: f64,
) -> FrameTotals {
    let (mut n, mut unmasked) = (0usize, 0usize);
    let (mut sp, mut spx, mut spy) = (0.0, 0.0, 0.0);
    for (i, v) in frame.values_kpa.iter().enumerate() {
        let Some(p) = *v else { continue };
        unmasked += 1;
        if p > threshold_kpa {
            let [x, y] = grid.sensel_centre_mm(i / grid.cols, i % grid.cols);
            n += 1;
            sp += p;
            spx += p * x;
            spy += p * y;
        }
    }
    let a = force_area_mm2(grid);
    FrameTotals {
        active_sensels: n,
        // a validated sequence has an unmasked sensel in every frame
        active_fraction: if unmasked > 0 {
            n as f64 / unmasked as f64
        } else {
            0.0
        },
        active_area_mm2: n as f64 * a,
        force_n: sp * a * NEWTON_PER_KPA_MM2,
        // every active p > threshold ≥ 0, so sp > 0 when n > 0
        cop_mm: (n > 0).then(|| [spx / sp, spy / sp]),
    }
}

/// A simulated and a measured value and their difference, simulated − measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Difference {
    /// The simulated value.
    pub simulated: f64,
    /// The measured value.
    pub measured: f64,
    /// Simulated − measured.
    pub difference: f64,
}

impl Difference {
    fn of(simulated: f64, measured: f64) -> Self {
        Self {
            simulated,
            measured,
            difference: simulated - measured,
        }
    }
}

/// One pair of frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameComparison {
    /// Position of the pair in both sequences (0-based).
    pub index: usize,
    /// Total force (N).
    pub force_n: Difference,
    /// Active fraction (active / unmasked sensels).
    pub active_fraction: Difference,
    /// Active area (mm²).
    pub active_area_mm2: Difference,
    /// `[X, Y]` (mm); `None` when either frame has no contact.
    pub cop_mm: Option<[Difference; 2]>,
    /// `|CoP_sim − CoP_meas|` (mm); `None` when either frame has no contact.
    pub cop_distance_mm: Option<f64>,
}

/// The sequences' own averages compared, and the mean absolute per-frame differences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanComparison {
    /// Mean force over all frames of each sequence (N).
    pub force_n: Difference,
    /// Mean active fraction over all frames of each sequence.
    pub active_fraction: Difference,
    /// Mean active area over all frames of each sequence (mm²).
    pub active_area_mm2: Difference,
    /// Mean CoP over each sequence's contact frames (mm); `None` when either has none.
    pub cop_mm: Option<[Difference; 2]>,
    /// Mean over paired frames of `|ΔF|` (N).
    pub mean_abs_force_difference_n: f64,
    /// Mean over paired frames of `|Δ active fraction|`.
    pub mean_abs_active_fraction_difference: f64,
    /// Mean over paired frames with contact on both sides of the CoP distance (mm).
    pub mean_cop_distance_mm: Option<f64>,
    /// Largest CoP distance over those pairs (mm).
    pub max_cop_distance_mm: Option<f64>,
}

/// Everything [`compare`] reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Frames in the simulated sequence.
    pub frames_simulated: usize,
    /// Frames in the measured sequence.
    pub frames_measured: usize,
    /// Frames compared pair by pair: `min(frames_simulated, frames_measured)`.
    pub paired_frames: usize,
    /// The active threshold both sequences were measured with (kPa).
    pub active_threshold_kpa: f64,
    /// Sensel area used for the forces `[simulated, measured]` (mm²).
    pub sensel_area_mm2: [f64; 2],
    /// The paired frames, in order.
    pub per_frame: Vec<FrameComparison>,
    /// The sequences' averages compared.
    pub mean: MeanComparison,
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x;
        n += 1;
    }
    (n > 0).then(|| s / n as f64)
}

fn mean_cop(t: &[FrameTotals]) -> Option<[f64; 2]> {
    let x = mean(t.iter().filter_map(|f| f.cop_mm).map(|c| c[0]))?;
    let y = mean(t.iter().filter_map(|f| f.cop_mm).map(|c| c[1]))?;
    Some([x, y])
}

/// Compare a simulated with a measured sequence (definitions in the module docs).
pub fn compare(
    simulated: &PressureSequence,
    measured: &PressureSequence,
    active_threshold_kpa: f64,
) -> Result<Comparison, SensorsError> {
    let t = active_threshold_kpa;
    if !(t.is_finite() && t >= 0.0) {
        return Err(SensorsError::BadThreshold { value: t });
    }
    check_grids(simulated.grid(), measured.grid())?;
    let totals = |s: &PressureSequence| -> Vec<FrameTotals> {
        s.frames()
            .iter()
            .map(|f| frame_totals(s.grid(), f, t))
            .collect()
    };
    let (ts, tm) = (totals(simulated), totals(measured));
    let per_frame: Vec<FrameComparison> = ts
        .iter()
        .zip(&tm)
        .enumerate()
        .map(|(index, (s, m))| {
            let cop = match (s.cop_mm, m.cop_mm) {
                (Some(a), Some(b)) => Some((a, b)),
                _ => None,
            };
            FrameComparison {
                index,
                force_n: Difference::of(s.force_n, m.force_n),
                active_fraction: Difference::of(s.active_fraction, m.active_fraction),
                active_area_mm2: Difference::of(s.active_area_mm2, m.active_area_mm2),
                cop_mm: cop.map(|(a, b)| [Difference::of(a[0], b[0]), Difference::of(a[1], b[1])]),
                cop_distance_mm: cop.map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])),
            }
        })
        .collect();
    // Both sequences hold ≥ 1 frame (PressureSequence::new), so the means exist.
    let avg = |v: &[FrameTotals], f: fn(&FrameTotals) -> f64| mean(v.iter().map(f)).unwrap_or(0.0);
    let m = MeanComparison {
        force_n: Difference::of(avg(&ts, |f| f.force_n), avg(&tm, |f| f.force_n)),
        active_fraction: Difference::of(
            avg(&ts, |f| f.active_fraction),
            avg(&tm, |f| f.active_fraction),
        ),
        active_area_mm2: Difference::of(
            avg(&ts, |f| f.active_area_mm2),
            avg(&tm, |f| f.active_area_mm2),
        ),
        cop_mm: match (mean_cop(&ts), mean_cop(&tm)) {
            (Some(a), Some(b)) => Some([Difference::of(a[0], b[0]), Difference::of(a[1], b[1])]),
            _ => None,
        },
        mean_abs_force_difference_n: mean(per_frame.iter().map(|p| p.force_n.difference.abs()))
            .unwrap_or(0.0),
        mean_abs_active_fraction_difference: mean(
            per_frame.iter().map(|p| p.active_fraction.difference.abs()),
        )
        .unwrap_or(0.0),
        mean_cop_distance_mm: mean(per_frame.iter().filter_map(|p| p.cop_distance_mm)),
        max_cop_distance_mm: per_frame
            .iter()
            .filter_map(|p| p.cop_distance_mm)
            .reduce(f64::max),
    };
    Ok(Comparison {
        frames_simulated: ts.len(),
        frames_measured: tm.len(),
        paired_frames: per_frame.len(),
        active_threshold_kpa: t,
        sensel_area_mm2: [
            force_area_mm2(simulated.grid()),
            force_area_mm2(measured.grid()),
        ],
        per_frame,
        mean: m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    fn seq(rows: usize, cols: usize, frames: Vec<Vec<Option<f64>>>) -> PressureSequence {
        let grid = SensorGrid {
            rows,
            cols,
            row_spacing_mm: 2.0,
            col_spacing_mm: 1.0,
            sensel_area_mm2: None,
        };
        let frames = frames
            .into_iter()
            .map(|values_kpa| PressureFrame {
                time_s: None,
                values_kpa,
            })
            .collect();
        match PressureSequence::new(grid, frames) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn hand_computed_differences() {
        // 1 × 2 grid, pitch 2 mm (rows) × 1 mm (cols): sensel area 2 mm², centres x = 0.5, 1.5.
        // simulated: [10, 0] → F = 10·2·1e-3 = 0.02 N, 1 of 2 active, CoP x 0.5
        // measured:  [5, 5]  → F = 0.02 N, 2 of 2 active, CoP x 1.0
        let s = seq(
            1,
            2,
            vec![vec![Some(10.0), Some(0.0)], vec![Some(1.0), None]],
        );
        let m = seq(1, 2, vec![vec![Some(5.0), Some(5.0)]]);
        let c = match compare(&s, &m, 0.0) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        };
        assert_eq!(
            (c.frames_simulated, c.frames_measured, c.paired_frames),
            (2, 1, 1)
        );
        let f = &c.per_frame[0];
        assert!(f.force_n.difference.abs() < TOL);
        assert!((f.active_fraction.difference - (0.5 - 1.0)).abs() < TOL);
        assert!((f.active_area_mm2.difference - (2.0 - 4.0)).abs() < TOL);
        assert!((f.cop_distance_mm.unwrap_or(f64::NAN) - 0.5).abs() < TOL);
        // means over each side's own frames: simulated force (0.02 + 0.002)/2 = 0.011 N;
        // its second frame has 1 unmasked sensel, active → fraction (0.5 + 1)/2 = 0.75
        assert!((c.mean.force_n.simulated - 0.011).abs() < TOL);
        assert!((c.mean.active_fraction.simulated - 0.75).abs() < TOL);
        assert!((c.mean.mean_abs_active_fraction_difference - 0.5).abs() < TOL);
    }

    #[test]
    fn grids_must_match() {
        let s = seq(1, 2, vec![vec![Some(1.0), Some(0.0)]]);
        let m = seq(2, 1, vec![vec![Some(1.0), Some(0.0)]]);
        assert!(matches!(
            compare(&s, &m, 0.0),
            Err(SensorsError::GridMismatch { .. })
        ));
    }
}
