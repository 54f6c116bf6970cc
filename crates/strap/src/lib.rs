//! Straps and the scene solve: composes limb geometry and foam foundations into the securing-in
//! of a limb into its cuffs.
//!
//! * [`scene`]: the RON scene format — raw serde structs, then validation into SI structs (the
//!   only place units are converted).
//! * [`routing`]: a strap over the limb's open side — capstan friction while tightening, an
//!   elastic band once fastened; its load `T_A t_A + T_B t_B` with the Jacobian; skin pressure.
//! * [`clamp`]: a floating clamp shell pressed on by its strap, condensed onto the limb's pose.
//! * [`equilibrium`]: the forces and Jacobian at a pose (`evaluate`) and the Newton solve of the
//!   limb pose equilibrium on the free DOFs (`newton`).
//! * [`securing`]: first-contact placement, the tension ramp and the foundation ladder;
//! * [`load_cases`]: gait loads on the secured limb, per-cuff metrics, CoP shift, separation;
//! * [`friction`]: stick–slip friction under axial and torsional loads (cuff migration);
//! * [`spring_curves`]: displacement sweeps of the secured interface (depth-variable springs).
//! * [`solve`]: the one pipeline, secure → load cases → spring curves → variability → model
//!   fits, returning a [`Solution`] ([`solution`]: the result types, no logic).
//!
//! ## Module graph (imports run one way, downwards)
//! ```text
//! solve ──► securing ──► readout ──► equilibrium ──► clamp ──► routing ──► scene
//!   │  ├──► load_cases ─┘    │           │   └──────────────────────┘
//!   │  └──► spring_curves ───┘           │
//!   └──► solution ──► friction           └──► (equilibrium::StrapMode ◄── solution)
//! ```
//! `solution` holds the result types and imports only `equilibrium::StrapMode` (for
//! [`Solution::bands`]), `friction::FrictionResult` and `scene::Dof`; nothing it imports
//! imports it back. `securing`, `load_cases` and `spring_curves` never import one another.
//!
//! ## Bounded run time
//! Every loop has a budget and ends with a status instead of continuing: the limb's Newton
//! ([`equilibrium::MAX_NEWTON_ITERATIONS`], line search [`equilibrium::MAX_LINE_SEARCH_HALVINGS`],
//! valley corrections [`equilibrium::MAX_VALLEY_CORRECTIONS`], and at most
//! [`equilibrium::MAX_FOUNDATION_EVALUATIONS_PER_SOLVE`] foundation evaluations per solve), the
//! clamp's Newton ([`clamp::MAX_CLAMP_ITERATIONS`], [`clamp::MAX_CLAMP_LINE_SEARCH_HALVINGS`]),
//! the friction Newton ([`friction::MAX_FRICTION_ITERATIONS`]), the ramp (`ramp_steps`) and the
//! spring-curve sweeps (`points`, no iteration). A run therefore does at most
//! `(ramp_steps + 1 + load cases) · MAX_FOUNDATION_EVALUATIONS_PER_SOLVE` foundation
//! evaluations in its equilibrium solves (plus one clamp solve's
//! `2 + MAX_CLAMP_ITERATIONS · 31` each, and `points` evaluations per swept axis), each costing
//! the scene's cell count; at the shipped scenes' sizes and counts that bounds a run at about
//! ten times the slowest shipped scene at the same fidelity. Tolerances the arithmetic cannot
//! reach are raised to the round-off floor rather than iterated on (a fastened band's tension,
//! [`routing::BAND_ROUNDOFF_PER_N`]).
//!
//! It knows geometry and foundations; it does not know optimisers, files or terminals, and never
//! prints.

pub mod clamp;
pub mod equilibrium;
pub mod error;
pub mod friction;
pub mod load_cases;
mod readout;
pub mod routing;
pub mod scene;
pub mod securing;
pub mod solution;
pub mod solve;
pub mod spring_curves;

pub use error::SceneError;
pub use solution::Solution;
pub use solve::solve;
