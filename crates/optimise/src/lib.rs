//! Design optimisation of cuffs: the outer loop over a scene.
//!
//! * [`space`]: design spaces — which scene parameters vary (shell radius of curvature or its
//!   conformity offset from the limb, wrap angle, axial width, foam layer thicknesses and
//!   materials, strap tension) and their bounds; parse → validate, errors naming the field.
//! * [`objective`]: worst peak pressure and CoP shift over cuffs and load cases, weighted or as
//!   a Pareto front; constraints (no separation or slip, displacement, peak and strap skin
//!   pressure, an envelope) compared feasibility first.
//! * [`solvers`]: argmin's Nelder–Mead and particle swarm, evaluations in parallel on rayon,
//!   deterministic for any thread count, with a progress hook and a resumable checkpoint.
//! * [`sweep`]: grid and Latin-hypercube sweeps, sharded across machines, merged byte for byte.
//!
//! It sees only "parameters in, scores out": it calls `cuff-strap` to evaluate a scene and knows
//! nothing of terminals; it reads the space and base scene it is pointed at and writes no files.
//! Not yet a parameter: a foam thickness profile around the arc (the scene model has one
//! thickness per layer) and the shell's edge flare (scenes do not carry one yet).

pub mod error;
pub mod objective;
pub mod solvers;
pub mod space;
pub mod sweep;

pub use error::SpaceError;
pub use objective::{evaluate, Constraints, EvalStatus, Metrics, Objective};
pub use solvers::{
    optimise, Checkpoint, OptimiseOptions, OptimiseResult, Progress, ProgressSink, SolverChoice,
};
pub use space::{DesignSpace, Parameter, Value};
pub use sweep::{merge, plan, sweep_csv, Plan, Sampling, Shard};
