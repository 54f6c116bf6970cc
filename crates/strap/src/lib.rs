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
//! * [`solve`](mod@solve): the one pipeline, secure → load cases → spring curves → variability → model
//!   fits, returning a [`Solution`] ([`solution`]: the result types, no logic).
//! * [`sensor_maps`]: a scene's sensors read off a `Solution` (secured, then each load case).
//! * [`printable`]: each cuff's shell and foam insert as closed meshes, and the check that a
//!   design's shells can be meshed at all.
//! * [`gait`]: a gait sequence stepped from the secured state (stick–slip memory, fasteners,
//!   viscous foam).
//! * [`tissue`]: the tissue wing — [`tissue::rung`], a cuff's soft-tissue rung built from its
//!   scene (the limb's cross-section, meshed and condensed onto the skin), and
//!   [`tissue::thickness`], the tissue thickness under a cuff's cells and the peak pressure over
//!   bone.
//! * [`SceneError`]: the crate's one error.
//!
//! ## Module graph (code imports run one way, down this list)
//! ```text
//! solve          → securing, load_cases, spring_curves, equilibrium, solution, scene
//! securing       → readout, equilibrium, routing, solution, scene
//! load_cases     → readout, equilibrium, friction, solution, scene
//! spring_curves  → equilibrium, solution, scene
//! readout        → equilibrium, solution
//! sensor_maps    → solution, scene
//! printable      → scene
//! solution       → equilibrium (StrapMode, for Solution::bands), friction, scene (Dof)
//! equilibrium    → clamp, routing, scene
//! clamp          → routing, scene
//! routing        → scene
//! friction       → (nothing in the crate)
//! ```
//! `securing`, `load_cases` and `spring_curves` never import one another; the result types live
//! in `solution`, which imports none of the stages.
//!
//! ## Bounded run time
//! Every loop has a budget and ends with a status and its residual instead of continuing:
//!
//! | loop | budget |
//! |---|---|
//! | limb Newton ([`equilibrium`]) | [`equilibrium::MAX_NEWTON_ITERATIONS`] steps, [`equilibrium::MAX_LINE_SEARCH_HALVINGS`] trials each, [`equilibrium::MAX_VALLEY_CORRECTIONS`] corrections per trial, and [`equilibrium::MAX_FOUNDATION_EVALUATIONS_PER_SOLVE`] foundation evaluations in all |
//! | clamp Newton ([`clamp`]) | [`clamp::MAX_CLAMP_ITERATIONS`] steps and [`clamp::MAX_CLAMP_EVALUATIONS`] evaluations (plus one line search) |
//! | friction ([`friction`]) | [`friction::MAX_FRICTION_ITERATIONS`] steps, [`friction::MAX_FRICTION_LINE_SEARCH_HALVINGS`] trials each |
//! | ramp ([`securing`]) | `ramp_steps` solves (validated 1..=10000), stops at the first that fails |
//! | spring curves ([`spring_curves`]) | `points` evaluations per free DOF (validated 5..=10001), no iteration |
//!
//! The guarantee: an equilibrium solve costs at most 1000 foundation evaluations (plus the
//! clamp solves of its last evaluation; ≈ 3.4× the most a shipped solve uses, 295) and a clamp
//! solve at most 81 (50 plus one line search; ≈ 8× the shipped most, 10). With the slowest
//! shipped scene's counts (custom-clamp-shank at Balanced: 10 ramp steps, 7 load cases, 4 free
//! DOFs × 81 curve points, two clamps; ~1 s), an input on which every solve and every clamp
//! solve exhausts its budget costs at most ~8·10⁴ foundation evaluations of ~7000 cells each,
//! an estimated ~13 s on the machine where the shipped run takes ~1 s — about ten times it. A run's cost grows only with the counts the
//! scene asks for (ramp steps, load cases, curve points, cells), each bounded by validation.
//! Tolerances the arithmetic cannot reach are raised to their round-off floor instead of
//! iterated on: a fastened band's tension carries `~ε EA` of rounding
//! ([`routing::BAND_ROUNDOFF_PER_N`]), which is why a band of `EA ~ 10⁹ N` once never finished (its clamp's force balance asked for
//! 4·10⁻¹¹ N against a tension known to 10⁻⁷ N, so every clamp solve of the load cases and
//! spring curves ran its full 100 iterations of up to 30 halvings, inside every limb
//! line-search trial).
//!
//! It knows geometry and foundations; it does not know optimisers, files or terminals, and never
//! prints. In the layering it sits on `cuff-geometry`, `cuff-tissue`, `cuff-foundation`,
//! `cuff-sensors` and `cuff-fit`, and under `cuff-optimise`, `cuff-population`, `cuff-verify` and
//! the CLI.

#![warn(missing_docs)]

pub mod clamp;
pub mod equilibrium;
pub mod error;
pub mod friction;
pub mod gait;
pub mod load_cases;
pub mod printable;
mod readout;
pub mod routing;
pub mod scene;
pub mod securing;
pub mod sensor_maps;
pub mod solution;
pub mod solve;
pub mod spring_curves;
pub mod tissue;

pub use error::SceneError;
pub use solution::Solution;
pub use solve::solve;
