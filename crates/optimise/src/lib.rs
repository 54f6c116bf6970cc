//! Design optimisation of cuffs: the outer loop over a scene.
//!
//! This crate will hold design spaces (which scene parameters vary — shell radius of curvature,
//! wrap angle, axial width, edge flare, foam layer thicknesses and materials, strap tension — and
//! their bounds), objectives (peak pressure and centre-of-pressure shift over cuffs and load
//! cases, weighted or as a Pareto front) and constraints (no separation or slip, displacement,
//! pressure thresholds, an envelope), solved through argmin's optimisers with evaluations in
//! parallel on rayon, and deterministic sweeps that shard across CI machines. It sees only
//! "parameters in, scores out": it calls `cuff-strap` to evaluate a scene and knows nothing of
//! files or terminals.
//!
//! Nothing is implemented yet (issue 5 builds it); the crate exists so the layering
//! `geometry → foundation → strap → optimise → cli` is in place from the start.
