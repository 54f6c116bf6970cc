//! Verification: the engine against independent references, and its speed against its
//! accuracy.
//!
//! This crate owns the reference data (embedded from `reference/`, so the binary needs no file
//! beside it) and the indentation case file; it runs the library crates below it and formats
//! their answers as rows and tables. It never prints, and reads no files of its own: the CLI
//! reads files (or embeds the shipped designs) and hands their text, or the validated design
//! space, in. Peak memory comes through the caller's [`bench::MemoryProbe`].
//!
//! * [`indent_case`]: the `IndentCase` file (RON), its validation, SI conversion and solve.
//! * [`tissue`]: the soft-tissue rung against its finite-element reference, and solved directly.
//! * [`validate`]: the built-in suite against Hertz and the finite-element references.
//! * [`bench`](mod@bench): speed against accuracy, the studies `cuff bench` and `cargo bench` share.

#![warn(missing_docs)]

pub mod bench;
pub mod error;
pub mod indent_case;
pub mod tissue;
pub mod validate;

pub use error::{RobustError, VerifyError};
