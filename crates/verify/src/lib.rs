//! Verification: the engine against independent references, and its speed against its
//! accuracy.
//!
//! This crate owns the reference data (embedded from `reference/`, so the binary needs no file
//! beside it) and the indentation case file; it runs the library crates below it and formats
//! their answers as rows and tables. It never prints, and reads no files of its own: the CLI
//! reads files (or embeds the shipped designs) and hands their text, or the validated design
//! space, in. Peak memory comes through the caller's [`bench::MemoryProbe`].
//!
//! In the layering it sits above every library crate (it runs `cuff-foundation`, `cuff-tissue`,
//! `cuff-strap`, `cuff-sensors`, `cuff-optimise` and `cuff-population`) and under the CLI alone.
//!
//! * [`indent_case`]: the `IndentCase` file (RON), its validation, SI conversion and solve.
//! * [`tissue`]: the soft-tissue rung against its finite-element reference, and solved directly.
//! * [`validate`]: the built-in suite against Hertz and the finite-element references.
//! * [`tissue::fe`]: the soft-tissue rung against the plane-strain finite-element reference of
//!   tissue over an eccentric bone (`fe_tissue.json`); [`tissue::direct`]: that case solved as
//!   an FE package does (full stiffness, no condensation), what the condensed rung saves.
//! * [`bench`](mod@bench): speed against accuracy, the studies `cuff bench` and `cargo bench` share.
//! * [`VerifyError`]: the crate's one error.

#![warn(missing_docs)]

pub mod bench;
mod error;
pub mod indent_case;
pub mod tissue;
pub mod validate;

pub use error::{RobustError, VerifyError};
