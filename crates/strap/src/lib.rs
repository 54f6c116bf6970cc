//! Straps and the scene solve: composes limb geometry and foam foundations into the securing-in
//! of a limb into its cuffs.
//!
//! * [`scene`]: the RON scene format — raw serde structs, then validation into SI structs (the
//!   only place units are converted).
//! * [`routing`]: a strap over the limb's open side — capstan friction while tightening, an
//!   elastic band once fastened; its load `T_A t_A + T_B t_B` with the Jacobian; skin pressure.
//! * [`clamp`]: a floating clamp shell pressed on by its strap, condensed onto the limb's pose.
//! * [`equilibrium`]: the Newton solve of the limb pose equilibrium on the free DOFs.
//! * [`securing`]: first-contact placement and the tension ramp; then what the scene names:
//! * [`load_cases`]: gait loads on the secured limb, per-cuff metrics, CoP shift, separation;
//! * [`friction`]: stick–slip friction under axial and torsional loads (cuff migration);
//! * [`spring_curves`]: displacement sweeps of the secured interface (depth-variable springs).
//!
//! It knows geometry and foundations; it does not know optimisers, files or terminals, and never
//! prints.

pub mod clamp;
pub mod equilibrium;
pub mod error;
pub mod friction;
pub mod load_cases;
pub mod routing;
pub mod scene;
pub mod securing;
pub mod spring_curves;

pub use error::SceneError;
