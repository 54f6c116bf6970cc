//! A scanned limb: the skin of a prepared scan, in its segment frame, as a polar height field
//! `r(θ, z)` (the distance from the segment axis to the skin in direction `θ` at height `z`),
//! sampled by ray casts (`sample.rs`), its holes bridged ([`ScanHole`]), and interpolated C¹
//! (`grid.rs`).
//!
//! ## Gap along a cell's normal
//! As for the analytic limb, the ray `Q(t) = P + t N` is taken in the cross-section plane through
//! `P` (its small out-of-plane part neglected). The skin is the zero set of
//!
//! ```text
//! h(Q) = |Q| − r(θ_Q, z),   θ_Q = atan2(Q_y, Q_x),
//! ∇h(Q) = Q/|Q| − r_θ (−Q_y, Q_x)/|Q|²,   ∂h/∂z = −r_z,
//! ```
//! negative inside. The gap is the root `t₁` of `h(Q(t)) = 0` nearest the cell on the side the
//! point is on: behind the cell (`t₁ < 0`, an overlap) when `h(P) < 0`, ahead of it otherwise.
//! It is found by Newton's method from `t = −h(P)/(∇h·N)`, kept inside a bracket where `h`
//! changes sign (bisection when a step leaves it), at most `GAP_ITERATIONS` steps. Implicit
//! differentiation of `h(Q(t₁); z) = 0` with `h_t = ∇h(Q)·N` gives
//!
//! ```text
//! ∂t₁/∂P_xy = −∇h(Q)/h_t,   ∂t₁/∂N_xy = −t₁ ∇h(Q)/h_t,   ∂t₁/∂P_z = r_z(θ_Q, z)/h_t.
//! ```
//! A ray that never gets inside the skin (its closest approach to the axis is outside it, or
//! it points away), or that grazes it (`h_t ≥ 0`), has no gap.
//!
//! ## Section for strap routing
//! The strap wraps an ellipse about the axis: per row the least-squares fit of
//! `1/r² = α cos² θ + β sin² θ` to the row's samples, `a = α^{−1/2}`, `b = β^{−1/2}`, interpolated
//! linearly between rows as the analytic stations are.

mod grid;
mod holes;
mod phong;
mod sample;

pub use holes::ScanHole;

use crate::error::GeometryError;
use crate::limb::{PolarRadius, RayGap, Section};
use crate::math::{Real, Vec2, Vec3};
use crate::mesh::{PreparedScan, SegmentFrame};
use grid::PolarGrid;
use std::f64::consts::TAU;

/// The largest hole bridged under a cuff (m): its arc or axial extent (see [`ScanHole::size_m`]).
pub const MAX_BRIDGE_M: Real = 0.010;
/// The most Newton (or bisection) steps of one gap query.
pub(crate) const GAP_ITERATIONS: usize = 48;
/// A gap root is accepted when `|h| ≤` this (m).
const GAP_TOLERANCE_M: Real = 1e-13;
/// A Newton step shorter than this (m) ends the root search: the next would be ~`κ·step²`,
/// below 10⁻¹³ m for any skin curvature `κ` under 10³ m⁻¹, and the derivatives (of the point
/// before the step) are off by ~`κ·step`, 10⁻⁵ relative at most.
const NEWTON_CONVERGED_M: Real = 1e-8;
/// Samples of the line searched by [`ScanLimb::entry_interval`] (2–3 mm apart on a shank): a
/// line that clips the skin over less than that may be missed, as a grazing contact.
pub(crate) const ENTRY_SAMPLES: usize = 48;

/// How finely the height field samples the skin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Rays round the axis per row (16 to 4096).
    pub n_theta: usize,
    /// The largest row spacing (m); rows are spread evenly over the limb.
    pub dz_m: Real,
}

impl Default for Resolution {
    /// 256 rays per row (1.4°, 1.2 mm of arc at a 50 mm radius) and rows at most 1 mm apart.
    fn default() -> Self {
        Resolution {
            n_theta: 256,
            dz_m: 1e-3,
        }
    }
}

/// The most rows of a height field.
pub(crate) const MAX_ROWS: usize = 20_000;

/// A scanned limb surface (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ScanLimb {
    grid: PolarGrid,
    /// Best-fit semi-axes `(a, b)` per row (m).
    sections: Vec<(Real, Real)>,
    holes: Vec<ScanHole>,
    /// The scan height of the limb's `z = 0` (m).
    origin_height_m: Real,
}

/// Where a scanned limb's `z = 0` is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ZOrigin {
    /// At the first row kept (the crop's start, after any trimming).
    CropStart,
    /// At this scan height along the frame's `z` (m): 0 is the frame's origin (a landmark).
    Height(Real),
}

/// The shortest crop accepted (m).
pub(crate) const MIN_LENGTH_M: Real = 0.01;

/// What a gap query needs of the point alone: `h(P)` and, when it was evaluated, `∇h` and
/// `r_z` there, so the root's first Newton step costs no second evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanQuery {
    /// `h(P) = |P_xy| − r(θ_P, z)` (m), or a positive lower bound of it far outside the skin.
    pub qc_m: Real,
    /// `∇h(P)` and `r_z` at `P`; `None` when `P` was outside the field's bound.
    at: Option<(Vec2, Real)>,
}

impl ScanLimb {
    /// The skin of `scan` between the heights `heights_m = (from, to)` along `frame.z` (from
    /// `frame.origin`), sampled at `res`; the limb's `z` is the height less the `origin`'s.
    /// With `trim_ends`, rows at the ends that meet no skin or are not star-shaped (a cap, a
    /// cut) are dropped rather than refused, so the span may shrink ([`Self::z_range_m`]).
    pub fn from_scan(
        scan: &PreparedScan,
        frame: &SegmentFrame,
        heights_m: (Real, Real),
        origin: ZOrigin,
        trim_ends: bool,
        res: Resolution,
    ) -> Result<Self, GeometryError> {
        let (from, to) = heights_m;
        let length = to - from;
        if !(MIN_LENGTH_M..=crate::mesh::LIMB_MAX_M).contains(&length) {
            return Err(GeometryError::LengthOutOfRange {
                what: "scanned limb length (crop)",
                value_m: length,
                min_m: MIN_LENGTH_M,
                max_m: crate::mesh::LIMB_MAX_M,
            });
        }
        let n_theta = res.n_theta.clamp(16, 4096);
        let n_z = (((length / res.dz_m).ceil() as usize) + 1).clamp(2, MAX_ROWS);
        let dz = length / (n_z - 1) as Real;
        let rows: Vec<Real> = (0..n_z).map(|j| from + j as Real * dz).collect();
        let sampled = sample::sample(scan, frame, n_theta, &rows, trim_ends)?;
        let (j0, j1) = sampled.kept;
        if j1 < j0 + 1 {
            return Err(GeometryError::SkinDegenerate {
                why: "fewer than two rows of the crop meet the skin",
            });
        }
        let first = rows[j0];
        let z0 = match origin {
            ZOrigin::CropStart => 0.0,
            ZOrigin::Height(h) => first - h,
        };
        let grid = PolarGrid::new(n_theta, j1 + 1 - j0, z0, dz, sampled.samples);
        let sections = (0..grid.n_z).map(|j| fit_ellipse(&grid, j)).collect();
        let mut holes = sampled.holes;
        // the hole heights were sampled in scan heights: shift them into the limb's z
        for h in &mut holes {
            h.z_range_m = (h.z_range_m.0 - first + z0, h.z_range_m.1 - first + z0);
        }
        Ok(ScanLimb {
            grid,
            sections,
            holes,
            origin_height_m: first - z0,
        })
    }

    /// The scan height (along the frame's `z`, from its origin) of the limb's `z = 0` (m).
    pub fn origin_height_m(&self) -> Real {
        self.origin_height_m
    }

    /// The holes bridged, in grid order.
    pub fn holes(&self) -> &[ScanHole] {
        &self.holes
    }

    /// `(z_first, z_last)` of the field (m).
    pub fn z_range_m(&self) -> (Real, Real) {
        (self.grid.z0_m, self.grid.z_last_m())
    }

    /// The segment's length (m).
    pub fn length_m(&self) -> Real {
        self.grid.z_last_m() - self.grid.z0_m
    }

    /// `Ok` unless a hole larger than [`MAX_BRIDGE_M`] meets the region `z ∈ [z0, z1]`,
    /// `θ ∈ [θ0, θ1]` (angles counter-clockwise, `θ1 ≥ θ0`, any turn).
    pub fn check_cover(&self, z: (Real, Real), theta: (Real, Real)) -> Result<(), GeometryError> {
        let span = theta.1 - theta.0;
        let within = |a: Real| span >= TAU || (a - theta.0).rem_euclid(TAU) <= span;
        for h in self.holes.iter().filter(|h| h.size_m > MAX_BRIDGE_M) {
            let (t0, t1) = h.theta_range_rad;
            let hole_span = (t1 - t0).rem_euclid(TAU);
            let meets_theta =
                within(t0) || within(t1) || (theta.0 - t0).rem_euclid(TAU) <= hole_span;
            let meets_z = h.z_range_m.0 <= z.1 && h.z_range_m.1 >= z.0;
            if meets_theta && meets_z {
                return Err(GeometryError::ScanHoleUnderCuff {
                    size_m: h.size_m,
                    z_from_m: h.z_range_m.0,
                    z_to_m: h.z_range_m.1,
                    theta_from_deg: t0.to_degrees(),
                    theta_to_deg: t1.to_degrees(),
                    max_bridge_m: MAX_BRIDGE_M,
                });
            }
        }
        Ok(())
    }

    /// The best-fit ellipse at `z` (module docs), linear between rows, constant beyond them.
    pub fn section_at(&self, z: Real) -> Section {
        let g = &self.grid;
        let v = (z - g.z0_m) / g.dz_m;
        let last = self.sections.len() - 1;
        let constant = |(a_m, b_m): (Real, Real)| Section {
            a_m,
            b_m,
            da_dz: 0.0,
            db_dz: 0.0,
        };
        if !(v > 0.0) {
            return constant(self.sections[0]);
        }
        if v >= last as Real {
            return constant(self.sections[last]);
        }
        // 0 < v < last, so j ≤ last − 1 and j + 1 ≤ last
        let j = (v.floor() as usize).min(last - 1);
        let (w, (a0, b0), (a1, b1)) = (v - j as Real, self.sections[j], self.sections[j + 1]);
        Section {
            a_m: a0 + w * (a1 - a0),
            b_m: b0 + w * (b1 - b0),
            da_dz: (a1 - a0) / g.dz_m,
            db_dz: (b1 - b0) / g.dz_m,
        }
    }

    /// `r(θ, z)` with its derivatives.
    #[inline]
    pub fn radius_at(&self, theta: Real, z: Real) -> PolarRadius {
        let v = self.grid.eval(theta, z);
        PolarRadius {
            r_m: v.r,
            dr_dtheta_m: v.dr_dtheta,
            dr_dz: v.dr_dz,
        }
    }

    /// Largest `r(φ, z)` over `z ∈ [z0, z1]`: at the ends and at every row between.
    pub fn max_radius_towards(&self, z0: Real, z1: Real, phi: Real) -> Real {
        let g = &self.grid;
        let mut r = g.value(phi, z0).max(g.value(phi, z1));
        for j in 0..g.n_z {
            let z = g.z0_m + j as Real * g.dz_m;
            if z > z0 && z < z1 {
                r = r.max(g.value(phi, z));
            }
        }
        r
    }

    /// `h(P)` (module docs), skipping the interpolation when `|P_xy|` exceeds the field's bound.
    #[inline]
    pub fn point_query(&self, p: &Vec3) -> ScanQuery {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let bound = self.grid.bound_at_m(p.x, p.y, p.z);
        if rho > bound {
            return ScanQuery {
                qc_m: rho - bound,
                at: None,
            };
        }
        let theta = self.grid.angle(p.x, p.y);
        let (h, g, r_z) = self.level_at(Vec2::new(p.x, p.y), theta, p.z);
        ScanQuery {
            qc_m: h,
            at: Some((g, r_z)),
        }
    }

    /// `h`, `∇h` and `r_z` at the in-plane point `q` of polar angle `theta`.
    #[inline(always)]
    fn level_at(&self, q: Vec2, theta: Real, z: Real) -> (Real, Vec2, Real) {
        let rho = q.norm();
        let inv = 1.0 / rho; // one division for ∇h's two terms
        let v = self.grid.eval(theta, z);
        let grad = q * inv - Vec2::new(-q.y, q.x) * (v.dr_dtheta * inv * inv);
        (rho - v.r, grad, v.dr_dz)
    }

    /// [`Self::level_at`] with the angle found from `q`.
    #[inline]
    fn level(&self, q: Vec2, z: Real) -> (Real, Vec2, Real) {
        self.level_at(q, self.grid.angle(q.x, q.y), z)
    }

    /// The gap from `p` along `n` (module docs), from the [`ScanQuery`] of the same `p`.
    pub fn ray_gap_at(&self, pq: &ScanQuery, p: &Vec3, n: &Vec3) -> Option<RayGap> {
        let (pxy, nxy) = (Vec2::new(p.x, p.y), Vec2::new(n.x, n.y));
        let nn2 = nxy.norm_squared();
        if !(nn2 > 0.0) || !pq.qc_m.is_finite() {
            return None;
        }
        let (mut a, mut b) = if pq.qc_m < 0.0 {
            // inside: the exit behind the cell, beyond which |Q| exceeds every radius
            let far = -(pxy.norm() + self.grid.row_bound_m(p.z)) / nn2.sqrt();
            (far, 0.0)
        } else {
            // outside: the entry before the closest approach to the axis, if that is inside
            let tc = -pxy.dot(&nxy) / nn2;
            if !(tc > 0.0) || !(self.level(pxy + nxy * tc, p.z).0 < 0.0) {
                return None;
            }
            (0.0, tc)
        };
        // h, ∇h, r_z at P: from the query when it evaluated them
        let (mut h, mut g, mut r_z) = match pq.at {
            Some((g, r_z)) => (pq.qc_m, g, r_z),
            None => self.level(pxy, p.z),
        };
        // invariant: h(a) > 0 ≥ h(b) (a outside, b inside), in either order along the ray
        let mut t = 0.0;
        for _ in 0..GAP_ITERATIONS {
            if !h.is_finite() {
                return None; // the ray passes through the axis itself
            }
            if h.abs() <= GAP_TOLERANCE_M {
                break;
            }
            if h > 0.0 {
                a = t;
            } else {
                b = t;
            }
            let next = safeguarded_step(t, h, g.dot(&nxy), a, b);
            let step = next - t;
            t = next;
            if step.abs() <= NEWTON_CONVERGED_M {
                // quadratic convergence: t is exact to ~κ step², below round-off; the
                // derivatives of the previous point differ by ~κ step (relative ~1e-8)
                break;
            }
            let q = pxy + nxy * t;
            (h, g, r_z) = self.level(q, p.z);
        }
        gap_with_derivatives(g, r_z, nxy, t)
    }

    /// `s₁ ≤ s₂` with `p` inside the limb moved by `s d` between them (contract in
    /// [`crate::limb`]): the first and last sign change of `h(p − s d)` along the chord of the
    /// field's bounding circle, found on `ENTRY_SAMPLES` samples (a point beyond its sector's
    /// bound is outside without an evaluation) and refined by safeguarded Newton steps
    /// (`dh/ds = −∇h·d`).
    pub fn entry_interval(&self, p: &Vec3, d: Vec2) -> Option<(Real, Real)> {
        let pxy = Vec2::new(p.x, p.y);
        let bound = self.grid.row_bound_m(p.z);
        let along = pxy.dot(&d);
        let perp2 = pxy.norm_squared() - along * along;
        if !(d.norm_squared() > 0.0) || !(perp2 < bound * bound) {
            return None;
        }
        let half = (bound * bound - perp2).sqrt();
        let inside = |s: Real| {
            let q = pxy - d * s;
            q.norm() <= self.grid.bound_at_m(q.x, q.y, p.z) && self.level(q, p.z).0 < 0.0
        };
        let s_at = |k: usize| along - half + 2.0 * half * k as Real / ENTRY_SAMPLES as Real;
        // the chord's ends lie on the bounding circle, outside the skin
        let first = (1..ENTRY_SAMPLES).find(|&k| inside(s_at(k)))?;
        let last = (first..ENTRY_SAMPLES).rev().find(|&k| inside(s_at(k)))?;
        let s1 = self.line_root(pxy, d, p.z, s_at(first - 1), s_at(first));
        let s2 = self.line_root(pxy, d, p.z, s_at(last + 1), s_at(last));
        Some((s1, s2))
    }

    /// The root of `h(p − s d)` between `out` (outside) and `inn` (inside), by Newton steps
    /// kept in the bracket (bisection when one leaves it), at most `GAP_ITERATIONS`.
    fn line_root(&self, pxy: Vec2, d: Vec2, z: Real, mut out: Real, mut inn: Real) -> Real {
        let mut s = 0.5 * (out + inn);
        for _ in 0..GAP_ITERATIONS {
            let (h, g, _) = self.level(pxy - d * s, z);
            if !h.is_finite() || h.abs() <= GAP_TOLERANCE_M {
                break;
            }
            if h > 0.0 {
                out = s;
            } else {
                inn = s;
            }
            let next = safeguarded_step(s, h, -g.dot(&d), out, inn);
            let step = next - s;
            s = next;
            if step.abs() <= NEWTON_CONVERGED_M * 1e-2 {
                break;
            }
        }
        s
    }
}

/// The root `t` with the derivatives of the module docs from `∇h`, `r_z` there; `None` when
/// the ray grazes (`h_t ≥ 0`).
#[inline]
fn gap_with_derivatives(g: Vec2, r_z: Real, nxy: Vec2, t: Real) -> Option<RayGap> {
    let ht = g.dot(&nxy);
    if !(ht < 0.0) || !t.is_finite() {
        return None;
    }
    let k = -1.0 / ht;
    Some(RayGap {
        gap_m: t,
        d_point: Vec3::new(g.x * k, g.y * k, -r_z * k),
        d_dir: Vec3::new(g.x * k * t, g.y * k * t, 0.0),
    })
}

/// A Newton step from `t` with `h`, `h'`: `t − h/h'`, or the middle of the bracket `[a, b]`
/// (either order) if the step leaves it or is not finite.
fn safeguarded_step(t: Real, h: Real, dh: Real, a: Real, b: Real) -> Real {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    let next = t - h / dh;
    if next > lo && next < hi {
        next
    } else {
        0.5 * (a + b)
    }
}

/// The least-squares ellipse of row `j` (module docs); a circle of the mean radius if the fit
/// is not an ellipse.
fn fit_ellipse(g: &PolarGrid, j: usize) -> (Real, Real) {
    let row = g.row(j);
    let (mut s11, mut s12, mut s22, mut y1, mut y2, mut mean) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &r) in row.iter().enumerate() {
        let th = TAU * i as Real / g.n_theta as Real;
        let (c2, s2, w) = (th.cos().powi(2), th.sin().powi(2), 1.0 / (r * r));
        s11 += c2 * c2;
        s12 += c2 * s2;
        s22 += s2 * s2;
        y1 += c2 * w;
        y2 += s2 * w;
        mean += r / g.n_theta as Real;
    }
    let det = s11 * s22 - s12 * s12;
    let alpha = (y1 * s22 - y2 * s12) / det;
    let beta = (s11 * y2 - s12 * y1) / det;
    if alpha > 0.0 && beta > 0.0 && alpha.is_finite() && beta.is_finite() {
        (alpha.sqrt().recip(), beta.sqrt().recip())
    } else {
        (mean, mean)
    }
}
