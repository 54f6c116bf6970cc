//! Foundation models: materials, layer stiffness, contact of the limb on a cuff's foam, and the
//! metrics of the resulting pressure field.
//!
//! This crate knows surfaces (from `cuff-geometry`) and materials, but nothing of straps, scenes
//! or files: callers hand it a limb surface, a cell grid and a pose, and get pressures and the
//! generalised force with its Jacobian back. It never prints.
//!
//! * [`material`]: linear elastic materials, the constrained modulus, the named-materials table.
//! * [`material`] / [`stack`]: the one `Layer` with its moduli; bonded layers in series, `k = 1 / Σ h_i/M_i`.
//! * [`ladder`]: the contact ladder (Winkler, Pasternak, elastic, nonlinear, auto) for
//!   indentation and on a cuff's cells; [`ladder::winkler::cell_contact`] is the explicit
//!   Winkler contact of a limb on a cuff's cells, the scene solve's hot path.
//! * [`overlap`]: the rigid overlap field of a limb on a cuff's cells.
//! * [`model`]: the rung choice [`Model`] and the accuracy preset [`Fidelity`];
//!   [`status`]: how a solve ended, [`SolveStatus`]; [`error`]: the crate's one error,
//!   [`FoundationError`].
//! * [`stats`]: mean, sample variance and MATLAB-convention percentiles.
//! * [`pressure_field`]: peak, p95, mean active pressure, active area and centre of pressure.
//! * [`limits`]: the injury and comfort thresholds (capillary closing, discomfort and pain
//!   onset, the deep-tissue-injury pressure–time threshold) and a map's area above and margin
//!   to each.

#![warn(missing_docs)]

pub mod error;
pub mod ladder;
pub mod limits;
pub mod material;
pub mod model;
pub mod overlap;
pub mod pressure_field;
pub mod stack;
pub mod stats;
pub mod status;

pub use error::FoundationError;
pub use ladder::auto::{ChoiceReason, ModelChoice};
pub use model::{Fidelity, Model};
pub use status::SolveStatus;
