//! The soft-tissue rung against its finite-element reference, the verification crate's one home
//! of the tissue (its speed study, `bench::tissue`, sits with the other studies of
//! [`crate::bench`], whose timing and report helpers it shares).
//!
//! * [`fe`]: the plane-strain reference case of tissue over an eccentric bone, solved by the
//!   condensed rung (`reference/fe_tissue.json`).
//! * [`direct`]: the same case solved as a finite-element package would (the full stiffness,
//!   refactorised per contact iteration), the side-by-side measure of what condensation saves.

pub mod direct;
pub mod fe;
