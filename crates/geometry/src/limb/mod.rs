//! The limb surface, in the limb segment frame (`z` along the segment axis, metres).
//!
//! Today the limb is analytic ([`analytic`], which holds its equations and accepted ranges): a generalised cylinder of elliptical stations,
//! linearly interpolated. A scanned limb (a mesh from a 3-D scan) comes next; it will live in
//! its own file beside `analytic.rs` and answer the same queries.
//!
//! ## The contract: what the solvers ask of a limb
//! Every query is in the limb frame, in SI, and cheap enough for the hot path (no allocation):
//!
//! | query | used by | returns |
//! |---|---|---|
//! | [`LimbSurface::length_m`] | scene, reporting | the segment's length (m) |
//! | [`LimbSurface::section_at`] | strap routing, scene | the cross-section at a height, with `da/dz`, `db/dz` |
//! | [`LimbSurface::max_radius_towards`] | scene checks | the largest radius over a `z` interval in one direction |
//! | [`LimbSurface::point_query`] + [`LimbSurface::ray_gap_at`] | contact evaluation (hot) | the signed gap along a cell's normal and its exact derivatives ([`RayGap`]) |
//! | [`LimbSurface::ray_gap`] | tests, one-off queries | the two above in one call |
//! | [`LimbSurface::entry_interval`] | securing | the translations along a line at which the surface passes a point |
//!
//! Promises every implementation keeps: a gap is negative exactly when the point is inside the
//! limb (`PointQuery::qc < 0`); derivatives are those of the returned gap (checked by finite
//! differences); any finite query point gives an answer or `None`, never a panic; non-finite
//! ones give `None` or non-finite numbers, never a panic.
//!
//! ## The seam for a scanned limb
//! When the scan lands, `LimbSurface` becomes an enum over the representations with these
//! methods dispatching by `match` (static dispatch, inlined on the hot path), not a trait
//! object; callers keep their code. Nothing outside this folder depends on how a section is
//! represented except through [`Section`] (strap routing wraps the strap round it), which a scan
//! must also provide, e.g. as the best-fit ellipse of its slice.

pub mod analytic;

pub use analytic::{
    LimbSurface, PointQuery, Section, Station, MAX_LIMB_SIZE_M, MIN_LIMB_FEATURE_M,
};

use crate::math::{Real, Vec3};

/// The result of a gap query with its exact derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayGap {
    /// Signed gap along the ray in units of `|N_xy|` (metres for a unit in-plane normal);
    /// negative = overlap.
    pub gap_m: Real,
    /// `∂gap/∂P` (3D: the `z` part comes through the interpolated semi-axes).
    pub d_point: Vec3,
    /// `∂gap/∂N` (in-plane; `z` part zero).
    pub d_dir: Vec3,
}
