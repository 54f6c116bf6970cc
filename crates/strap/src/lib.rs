//! Straps and the scene solve: composes limb geometry and foam foundations into the securing-in
//! of a limb into its cuffs.
//!
//! * [`scene`]: the RON scene format — raw serde structs, then validation into SI structs (the
//!   only place units are converted).
//! * [`routing`]: a strap as a frictionless wrap over the limb's open side; its pull on the limb
//!   `T (t_A + t_B)` with the Jacobian, and its skin pressure `≈ T / (w R)`.
//! * [`securing`]: first-contact placement, the tension ramp and the Newton solve of the limb
//!   pose equilibrium.
//!
//! It knows geometry and foundations; it does not know optimisers, files or terminals, and never
//! prints.

pub mod error;
pub mod routing;
pub mod scene;
pub mod securing;

pub use error::SceneError;
