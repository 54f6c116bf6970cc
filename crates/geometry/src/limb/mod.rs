//! The limb surface, in the limb segment frame (`z` along the segment axis, metres).
//!
//! A limb is one of two kinds, behind one type [`LimbSurface`]:
//! * [`analytic`]: a generalised cylinder of elliptical stations, linearly interpolated (its
//!   equations and accepted ranges are in that module);
//! * [`scan`]: a scanned skin, as a polar height field `r(θ, z)` sampled by ray casts from the
//!   segment axis and interpolated C¹ (bicubic), with the holes it bridged.
//!
//! ## The contract: what the solvers ask of a limb
//! Every query is in the limb frame, in SI, and cheap enough for the hot path (no allocation):
//!
//! | query | used by | returns |
//! |---|---|---|
//! | [`LimbSurface::length_m`] | scene, reporting | the segment's length (m) |
//! | [`LimbSurface::section_at`] | strap routing, scene | the cross-section at a height as an ellipse about the axis, with `da/dz`, `db/dz` (a scan's is the best-fit ellipse of its slice) |
//! | [`LimbSurface::radius_at`] | conforming shells, pictures | the distance from the axis to the skin in a direction, with its derivatives ([`PolarRadius`]) |
//! | [`LimbSurface::max_radius_towards`] | scene checks | the largest radius over a `z` interval in one direction |
//! | [`LimbSurface::point_query`] + [`LimbSurface::ray_gap_at`] | contact evaluation (hot) | the signed gap along a cell's normal and its exact derivatives ([`RayGap`]) |
//! | [`LimbSurface::ray_gap`] | tests, one-off queries | the two above in one call |
//! | [`LimbSurface::entry_interval`] | securing | the translations along a line at which the surface passes a point |
//!
//! Promises every implementation keeps: a gap is negative exactly when the point is inside the
//! limb ([`PointQuery::qc`] `< 0`); derivatives are those of the returned gap (checked by finite
//! differences); any finite query point gives an answer or `None`, never a panic; non-finite
//! ones give `None` or non-finite numbers, never a panic.
//!
//! The kinds are an enum with these methods dispatching by `match` (static dispatch, inlined on
//! the hot path), not a trait object. Nothing outside this folder depends on how a section is
//! represented except through [`Section`] (strap routing wraps the strap round it).

pub mod analytic;
pub mod bones;
pub mod scan;
pub mod tessellate;

pub use analytic::{
    AnalyticLimb, AnalyticQuery, Section, Station, MAX_LIMB_SIZE_M, MIN_LIMB_FEATURE_M,
};
pub use scan::{ScanLimb, ScanQuery};

use crate::error::GeometryError;
use crate::math::{Real, Vec2, Vec3};

/// The result of a gap query with its exact derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayGap {
    /// Signed gap along the ray in units of `|N_xy|` (metres for a unit in-plane normal);
    /// negative = overlap.
    pub gap_m: Real,
    /// `∂gap/∂P` (3D: the `z` part comes through the surface's axial slope).
    pub d_point: Vec3,
    /// `∂gap/∂N` (in-plane; `z` part zero).
    pub d_dir: Vec3,
}

/// The distance from the segment axis to the skin in one direction, with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarRadius {
    /// `r(θ, z)` (m).
    pub r_m: Real,
    /// `∂r/∂θ` (m per radian).
    pub dr_dtheta_m: Real,
    /// `∂r/∂z` (dimensionless).
    pub dr_dz: Real,
}

/// A limb surface of either kind (see the module docs for the contract).
#[derive(Debug, Clone, PartialEq)]
pub enum LimbSurface {
    /// Elliptical stations, linearly interpolated.
    Analytic(AnalyticLimb),
    /// A scanned skin's polar height field.
    Scan(std::sync::Arc<ScanLimb>),
}

/// What a gap query needs of the point alone, per kind (see [`LimbSurface::point_query`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointQuery {
    /// Of an analytic limb.
    Analytic(AnalyticQuery),
    /// Of a scanned limb.
    Scan(ScanQuery),
}

impl PointQuery {
    /// Negative exactly when the point is strictly inside the limb (the overlap test the fast
    /// paths make before paying for a root; its magnitude is kind-specific).
    #[inline]
    pub fn qc(&self) -> Real {
        match self {
            PointQuery::Analytic(q) => q.qc,
            PointQuery::Scan(q) => q.qc_m,
        }
    }
}

impl LimbSurface {
    /// An analytic limb of length `length_m` through `stations` (see [`AnalyticLimb::new`]).
    pub fn new(length_m: Real, stations: Vec<Station>) -> Result<Self, GeometryError> {
        AnalyticLimb::new(length_m, stations).map(LimbSurface::Analytic)
    }

    /// The segment's length (m).
    pub fn length_m(&self) -> Real {
        match self {
            LimbSurface::Analytic(l) => l.length_m(),
            LimbSurface::Scan(l) => l.length_m(),
        }
    }

    /// The axial span the limb's surface is defined over, `(z_first, z_last)` (m): `(0, L)` for
    /// an analytic limb, the crop's heights from the distal origin for a scan.
    pub fn z_range_m(&self) -> (Real, Real) {
        match self {
            LimbSurface::Analytic(l) => (0.0, l.length_m()),
            LimbSurface::Scan(l) => l.z_range_m(),
        }
    }

    /// `Ok` unless the surface has a hole too large to bridge in the region `z ∈ [z0, z1]`,
    /// `θ ∈ [θ0, θ1]` (see [`ScanLimb::check_cover`]); an analytic limb has none.
    pub fn check_cover(&self, z: (Real, Real), theta: (Real, Real)) -> Result<(), GeometryError> {
        match self {
            LimbSurface::Analytic(_) => Ok(()),
            LimbSurface::Scan(l) => l.check_cover(z, theta),
        }
    }

    /// The cross-section at height `z`, as an ellipse about the axis.
    #[inline]
    pub fn section_at(&self, z: Real) -> Section {
        match self {
            LimbSurface::Analytic(l) => l.section_at(z),
            LimbSurface::Scan(l) => l.section_at(z),
        }
    }

    /// Distance from the axis to the skin in direction `theta` at height `z`.
    #[inline]
    pub fn radius_at(&self, theta: Real, z: Real) -> PolarRadius {
        match self {
            LimbSurface::Analytic(l) => l.radius_at(theta, z),
            LimbSurface::Scan(l) => l.radius_at(theta, z),
        }
    }

    /// Largest distance from the axis to the surface over `z ∈ [z0, z1]` in direction `phi`.
    pub fn max_radius_towards(&self, z0: Real, z1: Real, phi: Real) -> Real {
        match self {
            LimbSurface::Analytic(l) => l.max_radius_towards(z0, z1, phi),
            LimbSurface::Scan(l) => l.max_radius_towards(z0, z1, phi),
        }
    }

    /// Gap from the limb-frame point `p` along the limb-frame direction `n`; `None` when the ray
    /// cannot reach the limb.
    pub fn ray_gap(&self, p: &Vec3, n: &Vec3) -> Option<RayGap> {
        self.ray_gap_at(&self.point_query(p), p, n)
    }

    /// The part of a gap query that depends on the point alone.
    #[inline]
    pub fn point_query(&self, p: &Vec3) -> PointQuery {
        match self {
            LimbSurface::Analytic(l) => PointQuery::Analytic(l.point_query(p)),
            LimbSurface::Scan(l) => PointQuery::Scan(l.point_query(p)),
        }
    }

    /// [`Self::ray_gap`] from a [`PointQuery`] of the same `p` (and the same limb).
    #[inline]
    pub fn ray_gap_at(&self, pq: &PointQuery, p: &Vec3, n: &Vec3) -> Option<RayGap> {
        match (self, pq) {
            (LimbSurface::Analytic(l), PointQuery::Analytic(q)) => l.ray_gap_at(q, p, n),
            (LimbSurface::Scan(l), PointQuery::Scan(q)) => l.ray_gap_at(q, p, n),
            // a query of the other kind of limb: recompute it rather than misread it
            _ => self.ray_gap(p, n),
        }
    }

    /// Translations `s₁ ≤ s₂` along the in-plane unit direction `d` at which the limb surface,
    /// moved by `s d`, passes through `p`; between them `p` is inside the moved limb.
    pub fn entry_interval(&self, p: &Vec3, d: Vec2) -> Option<(Real, Real)> {
        match self {
            LimbSurface::Analytic(l) => l.entry_interval(p, d),
            LimbSurface::Scan(l) => l.entry_interval(p, d),
        }
    }
}
