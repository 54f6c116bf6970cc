//! Pressure-sensor arrays: Tekscan recordings read and written as text, the thesis' pressure-map
//! metrics over a recording, a simulated cuff map sampled onto a sensor array, and simulated
//! against measured maps.
//!
//! This crate knows sensel grids and the simulated cell grid of a cuff (from `cuff-geometry`),
//! but nothing of straps, scenes or files on disk: the CLI hands it text and gets text back. It
//! works in the units the sensors report (mm, kPa) at its edges, as the Tekscan format does.
//! In the layering it sits on `cuff-geometry` and `cuff-foundation` and under `cuff-strap`.
//!
//! Entry points: [`TekscanRecording`](tekscan::TekscanRecording) (parse, write, turn into a
//! [`PressureSequence`](map_metrics::PressureSequence)); the metrics of a sequence in
//! [`map_metrics`]; a [`SensorPlacement`](sensor_sampling::SensorPlacement) and its
//! [`SensorFootprint`](sensor_sampling::SensorFootprint) to sample a cuff's simulated map onto
//! a sensor array ([`sample_sequence`](sensor_sampling::sample_sequence) over a gait);
//! [`compare`](map_comparison::compare) for simulated against measured.
//!
//! * [`tekscan`]: Tekscan ASCII exports (`.asf`/`.csv`) parsed from and written to text.
//! * [`map_metrics`]: the thesis' pressure-map metrics over a recording (sensel grids over time).
//! * [`sensor_sampling`]: a sensor array on a cuff: the simulated map averaged over each sensel.
//! * [`map_comparison`]: simulated vs measured maps: force, active area and CoP differences.
//! * [`SensorsError`]: the one error type of the crate.

#![warn(missing_docs, unreachable_pub)]

mod error;
pub mod map_comparison;
pub mod map_metrics;
pub mod sensor_sampling;
pub mod tekscan;

pub use error::SensorsError;
