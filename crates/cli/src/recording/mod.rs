//! The commands on a measured Tekscan recording: `cuff metrics` (the thesis' pressure-map
//! metrics of an export, `metrics`) and `cuff compare` (a scene's simulated sensor against a
//! recording, `compare`).

pub(crate) mod compare;
pub(crate) mod metrics;
