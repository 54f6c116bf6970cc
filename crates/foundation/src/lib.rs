//! Foundation models: the contact of a limb on a cuff's foam (the model ladder from Winkler to
//! the elastic half-space and the soft-tissue rung), the layers and materials it is made of, and
//! the metrics and injury limits of the pressure it gives.
//!
//! In the layering it sits above `cuff-geometry` (limb surfaces, cuff cell grids, poses) and
//! `cuff-tissue` (the tissue's compliance condensed onto the skin) and below `cuff-sensors`,
//! `cuff-fit` and `cuff-strap`. It knows nothing of straps, scenes or files: callers hand it a
//! limb surface, a cell grid and a pose, and get pressures and the generalised force with its
//! Jacobian back. SI throughout; it reads no files and never prints.
//!
//! # Entry points
//!
//! * [`CuffContact`](ladder::cuff_contact::CuffContact): any rung of the ladder on a cuff's
//!   unrolled foam grid, with the pressure's response to the pose (the tangent an equilibrium
//!   solve needs); the rung for a stack comes from [`auto_model`](ladder::auto::auto_model).
//! * [`cell_contact::evaluate`](ladder::winkler::cell_contact::evaluate): the explicit Winkler
//!   contact of a limb on a cuff's cells, the scene solve's hot path.
//! * [`solve_with`](ladder::indentation::solve_with): one indentation problem
//!   ([`ValidCase`](ladder::indentation::ValidCase): a rigid [`Indenter`](ladder::Indenter) on
//!   a [`Body`](ladder::Body)) on a given rung; [`ladder::auto`] picks the rung a fidelity needs.
//! * [`Layer`](material::Layer) and [`Stack`](stack::Stack): the one layer type with its
//!   moduli, and bonded layers in series, `k = 1 / Σ h_i/M_i`;
//!   [`named_material`](material::named_material) looks up the named cuff materials.
//! * [`overlap_field`](overlap::overlap_field): the rigid overlap of a limb on a cuff's cells.
//! * [`field_metrics`](pressure_field::field_metrics): peak, p95, mean active pressure, active
//!   area and centre of pressure of a map.
//! * [`map_limits`](limits::map_limits): a map's area above and margin to each injury and
//!   comfort threshold of [`limits`] (capillary closing, discomfort and pain onset, the
//!   deep-tissue-injury pressure–time threshold).
//! * [`stats`]: mean, sample variance and MATLAB-convention percentiles.
//! * The types every crate above shares: the rung choice [`Model`], the accuracy preset
//!   [`Fidelity`], how a solve ended, [`SolveStatus`], and the crate's one error,
//!   [`FoundationError`].
//!
//! # Modules
//!
//! * [`ladder`]: the rungs (Winkler, Pasternak, elastic, nonlinear, soft tissue), each opening
//!   with its equation, for indentation and on a cuff's cells.
//! * [`material`] / [`stack`]: linear elastic materials and layers; the series stack.
//! * [`overlap`], [`pressure_field`], [`limits`], [`stats`]: the field a contact solves from
//!   and the measures of the field it gives.

#![warn(missing_docs, unreachable_pub)]

mod error;
pub mod ladder;
pub mod limits;
pub mod material;
mod model;
pub mod overlap;
pub mod pressure_field;
pub mod stack;
pub mod stats;
mod status;

pub use error::FoundationError;
pub use ladder::auto::{ChoiceReason, ModelChoice};
pub use model::{Fidelity, Model};
pub use status::SolveStatus;
