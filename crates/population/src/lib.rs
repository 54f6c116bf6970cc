//! Populations of limbs: one cuff design evaluated on many people.
//!
//! A maker sells one generic cuff to many users; an orthotist makes one cuff for one limb. This
//! crate draws a seeded, deterministic population of limbs and evaluates a design on each.
//!
//! * [`draw`]: per-limb seeded generators (a limb is the same whichever shard asks for it).
//! * [`shape_model`]: a statistical shape model in vertex correspondence (OpenLimbTT): a limb
//!   is the mean mesh plus mode scores × mode offsets.
//!
//! The crate reads no files: the caller reads the population file and the data files it names
//! and hands over their bytes.

#![warn(missing_docs)]

pub mod draw;
pub mod error;
pub mod shape_model;

pub use error::PopulationError;
