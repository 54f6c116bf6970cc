//! Foundation models: materials, layer stiffness, contact of the limb on a cuff's foam, and the
//! metrics of the resulting pressure field.
//!
//! This crate knows surfaces (from `cuff-geometry`) and materials, but nothing of straps, scenes
//! or files: callers hand it a limb surface, a cell grid and a pose, and get pressures and the
//! generalised force with its Jacobian back. It never prints.
//!
//! * [`material`]: linear elastic materials, the constrained modulus, the named-materials table.
//! * [`layers`]: bonded layers in series, `k = 1 / Σ h_i/M_i`.
//! * [`winkler`]: the explicit Winkler contact of a limb on a cuff's cells.
//! * [`pressure_field`]: peak, p95, mean active pressure, active area and centre of pressure.
//! * [`tekscan`]: Tekscan ASCII exports (`.asf`/`.csv`) read and written as text.
//! * [`map_metrics`]: the thesis' pressure-map metrics over a recording (sensel grids over time).
//! * [`sensor_sampling`]: a sensor array on a cuff: the simulated map averaged over each sensel.
//! * [`map_comparison`]: simulated vs measured maps: force, active area and CoP differences.

pub mod error;
pub mod ladder;
pub mod layers;
pub mod map_comparison;
pub mod map_metrics;
pub mod material;
pub mod overlap;
pub mod pressure_field;
pub mod sensor_sampling;
pub mod spring_law;
pub mod tekscan;
pub mod winkler;

pub use error::FoundationError;
