//! Geometry of the limb and the cuff: surfaces, cell grids, frames and exact geometric queries.
//!
//! **What it is for.** Every other cuff crate asks this one where things are: where the limb's
//! surface lies along a cuff cell's normal (with exact derivatives), where a cuff's foam cells
//! sit, how a limb pose maps cuff points into the limb frame, where a strap leaves the limb, and
//! the printable solids of a cuff. It is the bottom of the layering (beside `cuff-tissue`;
//! `foundation` ← `sensors`, `fit` ← `strap` ← `optimise` ← `population` ← `verify` ← `cli`
//! build on it) and depends on no other cuff crate.
//!
//! **What it must not know.** Shapes only, no physics: no materials, stiffness, forces, strap
//! tension or friction; no scene files, units other than SI, or file paths (it builds STL bytes
//! but never writes them); no printing.
//!
//! Everything is in SI (metres, radians) in the limb segment frame of DESIGN §2: `z` along the
//! segment axis (proximal), `x` anterior, `y = z × x`.
//!
//! # Entry points
//!
//! * [`LimbSurface`](limb::LimbSurface): the limb's skin (analytic stations or a scan,
//!   [`ScanLimb`](limb::ScanLimb)) and the gap, radius and section queries the solvers make of
//!   it; [`BoneShape`](limb::bones::BoneShape) the bones inside it.
//! * [`CuffSurface`](cuff_grid::CuffSurface) → [`CellGrid`](cuff_grid::CellGrid): a cuff's
//!   foam surface and the cells the contact is solved on; a custom cuff's is a
//!   [`ConformingSurface`](conforming::ConformingSurface), rectified by [`rectify`].
//! * [`Pose`](pose::Pose): the limb's small-displacement pose, with
//!   [`chain_to_pose`](pose::chain_to_pose) and [`wrench`](pose::wrench) for the generalised
//!   force.
//! * [`strap_leg`](tangent::strap_leg): where a strap leaves the limb towards an anchor.
//! * [`cuff_meshes`](shell_mesh::cuff_meshes) and [`cuff_solids`](freeform_solid::cuff_solids):
//!   a cuff's printable shell and foam insert as closed [`TriMesh`](shell_mesh::TriMesh)es.
//! * [`read_stl`](mesh::read_stl) / [`read_obj`](mesh::read_obj) /
//!   [`read_ply`](mesh::read_ply) and [`prepare`](mesh::prepare): a scanned limb mesh from
//!   bytes, cleaned and framed for a [`ScanLimb`](limb::ScanLimb).
//! * [`GeometryError`]: the crate's one error.
//!
//! # Modules
//!
//! * [`math`]: `Real`, vector aliases and the named tolerances every crate uses.
//! * [`limb`]: the limb surface — today a generalised cylinder (circle or ellipse per axial
//!   station, linearly interpolated) — and the queries the solvers need of it.
//! * [`cuff_grid`]: the cell grid on a cuff's foam surface (around the arc × along the axis).
//! * [`conforming`]: a custom cuff's free-form foam surface (the limb offset by a standoff and
//!   shaped by reliefs) and the cell grid on it.
//! * [`rectify`]: rectification of a conforming surface — reductions over sectors and bands,
//!   the wrap edges' flare, and where the tissue over bone is thinnest.
//! * [`fold`]: where a conforming surface's offset (the shell's outer face) folds.
//! * [`pose`]: the small-displacement pose of the limb relative to the exo segment.
//! * [`tangent`]: tangent lines from an anchor point to an elliptical cross-section (strap
//!   routing), with derivatives.
//! * [`shell_mesh`]: closed triangle meshes (STL) of a cuff's shell and foam insert.
//! * [`freeform_solid`]: closed solids between two offsets of a sampled surface patch (a
//!   conforming cuff's foam insert and shell), with an independent volume integral.
//! * [`mesh`]: scanned limb meshes read from STL, OBJ or PLY bytes (the caller reads the file),
//!   welded, cleaned, split into bodies, wound outward, with their holes found.
//!
//! ## Panics and loops
//! Library code does not panic on any input: constructors reject non-finite or out-of-range
//! values with a [`GeometryError`], and each remaining index says in a comment which check keeps
//! it in bounds. There is no iterative (convergence) loop in this crate: every loop runs over a
//! count fixed before it starts (stations, cells, or mesh segments, at most
//! [`cuff_grid::MAX_CELLS`] and 2²⁰ per circle; a scan's triangles, at most
//! [`mesh::MAX_SCAN_TRIANGLES`], each visited a fixed number of times; a surface patch's samples,
//! at most [`freeform_solid::MAX_PATCH_SAMPLES`]).

#![warn(missing_docs, unreachable_pub)]
// `!(x > 0.0)` is how this crate sends a NaN to the reject branch (a NaN fails every
// comparison); `x <= 0.0` would let it through. Each negated comparison is such a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod conforming;
pub mod cuff_grid;
mod error;
pub mod fold;
pub mod freeform_solid;
pub mod limb;
pub mod math;
pub mod mesh;
pub mod pose;
pub mod rectify;
pub mod shell_mesh;
pub mod tangent;

pub use error::GeometryError;
