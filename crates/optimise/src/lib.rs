//! Design optimisation of cuffs: the outer loop over a scene.
//!
//! In the layering it sits on `cuff-strap` (a design is a scene, scored by solving it) and
//! under `cuff-population`, `cuff-verify` and the CLI.
//!
//! Entry points: [`config::parse`] then [`config::validate`] turn a design-space file into a
//! [`DesignSpace`]; [`optimise`] searches it ([`OptimiseOptions`] in, [`OptimiseResult`] out,
//! progress through a [`ProgressSink`], resumable from a [`Checkpoint`]); [`plan`] and
//! [`sweep_csv`] sweep it and [`merge`] joins the shards; [`evaluate`] scores one scene as
//! [`Metrics`]. Failures of a call are an [`OptimiseError`].
//!
//! Modules:
//!
//! * [`config`]: design-space files — which scene parameters vary (shell radius of curvature or
//!   its conformity offset from the limb, wrap angle, axial width, edge flare, foam layer
//!   thicknesses and materials, strap tension) and their bounds; parse → validate, errors
//!   naming the field, every number inside a physical range.
//! * [`space`]: the validated space, and how a design (a point of the unit cube) becomes a
//!   scene.
//! * [`objective`]: worst peak pressure and CoP shift over cuffs and load cases, weighted or as
//!   a Pareto front; constraints (no separation or slip, displacement, peak and strap skin
//!   pressure, an envelope) compared feasibility first.
//! * [`limits`]: optional objectives and constraints from the injury and comfort limits (P95,
//!   bone-surface pressure, tissue strain, the deep-tissue margin at the wear time, the area
//!   above discomfort onset).
//! * [`solvers`]: argmin's Nelder–Mead and particle swarm, evaluations in parallel on rayon,
//!   deterministic for any thread count, within an evaluation budget, with a progress hook and
//!   a resumable checkpoint.
//! * [`sweep`]: grid and Latin-hypercube sweeps, sharded across machines, merged byte for byte.
//!
//! Imports inside the crate run one way, with no circle (`a → b`: `a` uses `b`):
//!
//! ```text
//! limits                          uses nothing of the crate: the injury and comfort limits'
//!                                 measures and constraints
//! objective → limits
//! space    → objective
//! config   → space, objective     builds the DesignSpace; nothing else uses config
//! solvers  → space, objective
//! sweep    → space, objective, solvers (the swarm's uniform draw)
//! error    ← config, solvers, sweep
//! ```
//!
//! It sees only "parameters in, scores out": it calls `cuff-strap` to evaluate a scene and knows
//! nothing of terminals; it reads no files and writes none (the caller reads the space and its
//! base scene and hands over their texts). Not yet a parameter: a foam thickness profile around
//! the arc (the scene model has one thickness per layer).

#![warn(missing_docs)]

pub mod config;
mod error;
pub mod limits;
pub mod objective;
pub mod solvers;
pub mod space;
pub mod sweep;

pub use error::OptimiseError;
pub use limits::LimitConstraints;
pub use objective::{evaluate, Constraints, EvalStatus, Failure, Metrics, Objective, Weights};
pub use solvers::{
    optimise, BaseLimb, Checkpoint, Evaluator, OptimiseOptions, OptimiseResult, Progress,
    ProgressSink, Termination,
};
pub use space::{DesignSpace, Parameter, SolverChoice, Value};
pub use sweep::{merge, plan, sweep_csv, Plan, Sampling, Shard};
