//! Sensor arrays of a scene (`sensors: [Sensor(..)]`): the simulated maps sampled onto their
//! sensels (by `cuff_strap::sensor_maps`), written as synthetic Tekscan recordings, and their
//! thesis metrics for summary.json.
//!
//! Frames: 1 = the secured state, then one per load case in scene order; values in kPa.

use crate::common::output::slug;
use cuff_sensors::map_metrics::{self, MapMetrics, MetricsSettings, PressureSequence};
use cuff_sensors::tekscan::{self, SyntheticOptions, TekscanRecording};
use cuff_strap::scene::{Scene, SensorSpec};
use cuff_strap::sensor_maps::{frame_names, sequence};
use cuff_strap::solution::Solution;
use serde::Serialize;
use std::fmt::Write as _;

/// One sensor in summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct SensorSummary {
    pub name: String,
    pub cuff: String,
    /// The synthetic recording in the output folder.
    pub file: String,
    pub rows: usize,
    pub cols: usize,
    pub row_spacing_mm: f64,
    pub col_spacing_mm: f64,
    /// Centre `[arc, axial]` on the cuff's unrolled foam surface (mm).
    pub centre_mm: [f64; 2],
    pub angle_deg: f64,
    /// Sensels off the foam (masked, `B` in the file).
    pub masked_sensels: usize,
    /// What each frame is: `secured`, then the load cases.
    pub frames: Vec<String>,
    /// The thesis metrics, keys as `cuff metrics --json`; `None` when no sensel is loaded.
    pub metrics: Option<MapMetrics>,
    /// Why there are no metrics.
    pub note: Option<String>,
}

/// A sensor's synthetic recording and its summary.
pub struct SensorOutput {
    pub file: String,
    pub asf: String,
    pub summary: SensorSummary,
}

/// `sensor_<name>.asf`
pub fn file_name(s: &SensorSpec) -> String {
    format!("sensor_{}.asf", slug(&s.name))
}

/// The synthetic recording of a sampled sequence, with the scene, sensor and frames named in
/// its COMMENTS line.
pub fn recording(
    scene: &Scene,
    s: &SensorSpec,
    seq: &PressureSequence,
    frames: &[String],
) -> Result<TekscanRecording, String> {
    let frames = frames
        .iter()
        .enumerate()
        .map(|(k, f)| format!("{} = {f}", k + 1))
        .collect::<Vec<_>>()
        .join("; ");
    synthetic(scene, s, seq, &frames, None)
}

/// The synthetic recording of `seq` on sensor `s`, its COMMENTS line naming the scene, the
/// sensor and `frames` (what the frames are), frames `seconds_per_frame` apart when given.
pub(crate) fn synthetic(
    scene: &Scene,
    s: &SensorSpec,
    seq: &PressureSequence,
    frames: &str,
    seconds_per_frame: Option<f64>,
) -> Result<TekscanRecording, String> {
    let comment = format!(
        "synthetic recording written by cuff; scene {:?}; sensor {:?} on cuff {:?}; frames: {frames}",
        scene.name, s.name, scene.cuffs[s.cuff].name,
    )
    // one header line: no commas (CSV field separator) and no line breaks
    .chars()
    .map(|ch| match ch {
        ',' => ';',
        c if c.is_control() => ' ',
        c => c,
    })
    .collect::<String>();
    let options = SyntheticOptions {
        seconds_per_frame,
        other: vec![
            (
                "SENSOR_TYPE".to_owned(),
                format!("cuff-{}x{}", s.placement.rows, s.placement.cols),
            ),
            ("COMMENTS:".to_owned(), comment),
        ],
        ..SyntheticOptions::default()
    };
    TekscanRecording::from_sequence(seq, &options).map_err(|e| format!("sensor {:?}: {e}", s.name))
}

/// Every sensor's recording and summary.
pub fn outputs(scene: &Scene, sol: &Solution) -> Result<Vec<SensorOutput>, String> {
    let frames = frame_names(sol);
    let mut out = Vec::with_capacity(scene.sensors.len());
    for s in &scene.sensors {
        let seq = sequence(s, sol).map_err(|e| e.to_string())?;
        let rec = recording(scene, s, &seq, &frames)?;
        let (metrics, note) = match map_metrics::compute(&seq, &MetricsSettings::default()) {
            Ok(r) => (Some(r.metrics), None),
            Err(e) => (None, Some(e.to_string())),
        };
        let masked = seq.frames()[0]
            .values_kpa
            .iter()
            .filter(|v| v.is_none())
            .count();
        let file = file_name(s);
        out.push(SensorOutput {
            asf: tekscan::write(&rec),
            summary: SensorSummary {
                name: s.name.clone(),
                cuff: scene.cuffs[s.cuff].name.clone(),
                file: file.clone(),
                rows: s.placement.rows,
                cols: s.placement.cols,
                row_spacing_mm: s.placement.row_spacing_m * 1e3,
                col_spacing_mm: s.placement.col_spacing_m * 1e3,
                centre_mm: [s.placement.centre_m[0] * 1e3, s.placement.centre_m[1] * 1e3],
                angle_deg: s.placement.angle_rad.to_degrees(),
                masked_sensels: masked,
                frames: frames.clone(),
                metrics,
                note,
            },
            file,
        });
    }
    Ok(out)
}

/// A few lines for the terminal summary of `cuff run`.
pub fn render_text(sensors: &[SensorSummary]) -> String {
    let mut o = String::new();
    if sensors.is_empty() {
        return o;
    }
    let _ = writeln!(o);
    for s in sensors {
        match &s.metrics {
            Some(m) => {
                let _ = writeln!(
                    o,
                    "sensor {} on {} ({} × {}, {} frames → {}): mean active {:.2} kPa, peak {:.2} kPa, active {:.1} %, CoP variance {:.3}, {:.3} mm²",
                    s.name,
                    s.cuff,
                    s.rows,
                    s.cols,
                    m.frames,
                    s.file,
                    m.mean_active_pressure_kpa,
                    m.peak_pressure_kpa,
                    100.0 * m.mean_active_fraction,
                    m.cop_variance_mm2[0],
                    m.cop_variance_mm2[1]
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "sensor {} on {} → {}: no metrics: {}",
                    s.name,
                    s.cuff,
                    s.file,
                    s.note.as_deref().unwrap_or("no contact")
                );
            }
        }
    }
    o
}
