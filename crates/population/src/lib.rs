//! Populations of limbs: one cuff design evaluated on many people.
//!
//! A maker sells one generic cuff to many users; an orthotist makes one cuff for one limb. This
//! crate draws a seeded, deterministic population of limbs and evaluates a design on each.
//!
//! * [`draw`]: per-limb seeded generators (a limb is the same whichever shard asks for it).
//! * [`config`]: population files (RON) → a validated [`Population`] ([`model`]).
//! * [`shape_model`]: a statistical shape model in vertex correspondence (OpenLimbTT): a limb
//!   is the mean mesh plus, per mode, its score times the offset to that side's ±2 SD mesh
//!   (piecewise linear: the files are not symmetric about the mean).
//! * [`limb`]: limb `i`'s draw and the design's scene on it (an anthropometric limb scales the
//!   design's analytic limb to drawn girths; a shape-model limb replaces its scan).
//! * [`evaluate`]: one design on one limb — fitted, loose, not held, does not fit — and its
//!   figures; [`custom`]: the limb's own conforming cuff; [`rectify`]: that cuff rectified on
//!   the limb by a bounded search over a design space; [`run`](mod@run): a shard of the
//!   population.
//! * [`table`]: the per-limb CSV, parsed back and merged across shards; [`summary`]: the
//!   share fitted, percentiles, worst-served limbs, the cost of genericity, from the rows alone.
//! * [`robust`]: a design scored on the population (a percentile of the worst peak and CoP
//!   shift, the share fitted as a constraint), plugged into the optimiser as its evaluator.
//!
//! Imports run one way: `draw, error ← model ← config, limb ← evaluate ← rectify ← run, robust`;
//! `table ← summary`.
//!
//! The crate reads no files: the caller reads the population file and the data files it names
//! and hands over their bytes. In the workspace's layering it sits on `cuff-strap` and
//! `cuff-optimise` (a design is a scene; the robust score is an optimiser's evaluator) and under
//! `cuff-verify` and the CLI.
//!
//! ## Entry points
//! * [`Population`]: a validated population file ([`config`]), with [`PopulationError`] for
//!   what is wrong in it.
//! * [`run`](fn@run) with [`RunOptions`]: a shard of the population, one [`LimbResult`] per limb
//!   ([`evaluate_limb`] for one); [`table`] writes and merges the rows, [`Summary`] reads them.
//! * [`Robust`]: a design scored on the population, the optimiser's evaluator.

#![warn(missing_docs, unreachable_pub)]

pub mod config;
pub mod custom;
pub mod draw;
mod error;
pub mod evaluate;
pub mod limb;
pub mod model;
pub mod rectify;
pub mod robust;
pub mod run;
pub mod shape_model;
pub mod summary;
pub mod table;

pub use error::PopulationError;
pub use evaluate::{
    evaluate_limb, CustomKind, Evaluation, Figures, LimbResult, Outcome, Rectified,
};
pub use limb::{Draw, DrawKind, PreparedLimb};
pub use model::{percentile, Population, Statistic};
pub use rectify::Rectify;
pub use robust::{aggregate, Robust};
pub use run::{run, RunOptions};
pub use summary::{Genericity, Meta, RectifiedSummary, RectifyMeta, Served, Spread, Summary};
