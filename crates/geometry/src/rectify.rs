//! Rectification of a conforming shell's foam surface: the standoff becomes a smooth field over
//! the cuff's `(θ, z)`, set by a few named controls, as an orthotist rectifies a positive model
//! (reductions rasped off over soft tissue, reliefs built up over bone, trim lines rolled).
//!
//! ## The field
//! The foam surface of [`crate::conforming`] is `R(θ, z) = r(θ, z) + s + ρ(θ, z) + f(θ, z)` with
//! `ρ` its reliefs and the rectification
//!
//! ```text
//! f(θ, z) = − Σ_j D_j A_j(θ) B_j(z)  +  F [q(e₊(θ)) + q(e₋(θ))]  +  F_z [q_z(h₊(z)) + q_z(h₋(z))]
//! ```
//!
//! **Reductions** (`j`): a press-in of depth `D_j` (positive: material taken off the positive
//! model, the surface moved **toward** the limb; negative: built up) over a sector of centre
//! `θ_j = φ_f + α_j`, span `S_j` and taper `τ_j`, and over an axial band `[a_j, b_j]` (offsets
//! from the mid-plane; either end may be open) with taper `τ_z`:
//!
//! ```text
//! A(θ) = σ(|wrap(θ − θ_j)| − S/2; τ),     B(z) = σ(a − ζ; τ_z) σ(ζ − b; τ_z),   ζ = z − z_c
//! σ(x; τ) = 1 for x ≤ −τ/2,   ½ (1 − sin(π x / τ)) for |x| < τ/2,   0 for x ≥ τ/2
//! σ'(x; τ) = −π/(2τ) cos(π x / τ) inside the taper, 0 outside
//! ```
//!
//! `σ` is C¹ (value and slope continuous at `x = ±τ/2`, where its slope vanishes) and
//! `σ(x) + σ(−x) = 1`: two reductions of equal depth meeting at a sector or band edge sum to a
//! uniform press-in, so "a reduction per band and side" tiles without ridges. The taper is centred
//! on the span's edge (half the depth there), so it needs `τ ≤ S` (a plateau of `S − τ` at full
//! depth) and `S + τ ≤ 2π` (the window does not meet itself behind the limb); an open band end
//! has no taper. `∂f/∂θ = −D A'(θ) B sign(wrap(θ − θ_j))`, `∂f/∂z = −D A B'(z)`.
//!
//! **Wrap flare** (the trim lines round the arc): the wrap's two edges `θ_± = φ_f ± W/2` roll
//! away from the limb by `F` over an arc length `L`:
//!
//! ```text
//! e₊ = r₊ (W/2 − δ),   e₋ = r₋ (W/2 + δ),   δ = wrap(θ − φ_f)
//! q(e) = (1 − e/L)²  for e < L,   0 beyond,        q'(e) = −2 (1 − e/L) / L
//! ```
//!
//! with `r_± = r(θ_±, z_c) + s` the unrectified surface's radius at each edge on the mid-plane
//! (so `e` is an arc length there). The roll is a parabola tangent to the surface at `e = L`
//! (C¹), lifting the edge by `F` at a slope `2F/L`: near a circle of radius `L²/(2F)`.
//! `∂f/∂θ = F (−r₊ q'(e₊) + r₋ q'(e₋))`.
//!
//! **End flare** (the trim lines at the cuff's two axial ends): the same roll along the axis, a
//! lift `F_z` over an axial length `L_z` from each end of the width `w`,
//!
//! ```text
//! h₊ = w/2 − ζ,   h₋ = w/2 + ζ,   q_z(h) = (1 − h/L_z)² for h < L_z, 0 beyond
//! ∂f/∂z = F_z (−q_z'(h₊) + q_z'(h₋))
//! ```
//!
//! Where the cuff's own axial `edge_flare` (`cuff_grid::apply_edge_flare`) is a circular roll no
//! larger than the shell is thick, the end flare is part of the surface, so it can be long and
//! shallow (the fold check bounds it: `L_z ≥ √(2 F_z T)`), as a technician flares a trim line
//! over a finger's width rather than rounding its edge.
//!
//! ## Printable
//! Where a rectified surface's offset folds is [`crate::fold`]'s.
//!
//! ## Where the tissue is thinnest
//! [`thinnest_tissue`] finds, over an arc of a limb's section at height `z`, the angle where the
//! skin-to-bone distance along the skin's inward in-plane normal
//! `d = −(r ê − r_θ ê⊥)/|r ê − r_θ ê⊥|` is least ([`tissue_thickness_m`]): sampled at fixed
//! steps, then refined by a fixed number of golden-section steps round the best sample.

use crate::error::GeometryError;
use crate::limb::bones::{tissue_thickness_m, BoneShape};
use crate::limb::{LimbSurface, PolarRadius};
use crate::math::{Real, Vec2, Vec3};
use std::f64::consts::{PI, TAU};

/// Golden-section steps of [`thinnest_tissue`] (the bracket shrinks by 0.618 each step).
const GOLDEN_STEPS: usize = 40;

/// An axial band of a reduction: offsets from the cuff's mid-plane (m), `None` an open end (the
/// band runs past the cuff's edge there), and the taper `τ_z` of its closed ends (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialBand {
    /// Lower (distal) end `a`, or open.
    pub from_m: Option<Real>,
    /// Upper (proximal) end `b`, or open.
    pub to_m: Option<Real>,
    /// Taper `τ_z` of the closed ends (m, > 0).
    pub taper_m: Real,
}

impl AxialBand {
    /// The whole width: both ends open (the unit tests' band).
    #[cfg(test)]
    pub(crate) const WHOLE: AxialBand = AxialBand {
        from_m: None,
        to_m: None,
        taper_m: 1.0,
    };

    /// `B(ζ)` and `B'(ζ)` at the offset `ζ` from the mid-plane (module docs).
    pub fn weight(&self, zeta: Real) -> (Real, Real) {
        let (lo, dlo) = self
            .from_m
            .map_or((1.0, 0.0), |a| smooth_step(a - zeta, self.taper_m));
        let (hi, dhi) = self
            .to_m
            .map_or((1.0, 0.0), |b| smooth_step(zeta - b, self.taper_m));
        (lo * hi, -dlo * hi + lo * dhi)
    }
}

/// A reduction: a press-in over a sector and an axial band (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduction {
    /// Centre of the sector from the cuff's facing, `α` (rad, counter-clockwise).
    pub arc_rad: Real,
    /// Span `S` of the sector (rad), in `(0, 2π]`.
    pub span_rad: Real,
    /// Taper `τ` round the arc (rad), in `(0, S]` with `S + τ ≤ 2π`.
    pub taper_rad: Real,
    /// The axial band.
    pub band: AxialBand,
    /// Depth `D` (m): positive moves the surface toward the limb.
    pub depth_m: Real,
}

impl Reduction {
    /// `A(θ) B(z)` with its derivatives (in a [`PolarRadius`]), for a cuff facing `facing_rad`
    /// with mid-plane `z_centre_m`.
    pub fn window(&self, theta: Real, z: Real, facing_rad: Real, z_centre_m: Real) -> PolarRadius {
        let delta = wrap_pi(theta - facing_rad - self.arc_rad);
        let (a, da) = smooth_step(delta.abs() - 0.5 * self.span_rad, self.taper_rad);
        let (b, db) = self.band.weight(z - z_centre_m);
        PolarRadius {
            r_m: a * b,
            dr_dtheta_m: da * delta.signum() * b,
            dr_dz: a * db,
        }
    }
}

/// The flare of the wrap's edges: lift `F` over the arc length `L` (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrapFlare {
    /// Lift `F` of each wrap edge away from the limb (m, ≥ 0).
    pub lift_m: Real,
    /// Arc length `L` over which it rolls (m, > 0).
    pub length_m: Real,
}

impl WrapFlare {
    /// `q(e)` and `q'(e)` at the arc length `e` from an edge.
    pub fn profile(&self, e_m: Real) -> (Real, Real) {
        if !(e_m < self.length_m) {
            return (0.0, 0.0);
        }
        let t = 1.0 - e_m / self.length_m;
        (t * t, -2.0 * t / self.length_m)
    }
}

/// The rectification controls of a conforming shell beyond its standoff and reliefs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rectification {
    /// Press-ins over sectors and bands, summed.
    pub reductions: Vec<Reduction>,
    /// The wrap edges' flare, if any.
    pub wrap_flare: Option<WrapFlare>,
    /// The axial ends' flare, if any: the same roll, `length_m` along the axis.
    pub end_flare: Option<WrapFlare>,
}

/// What the field needs of the cuff: facing, wrap, mid-plane and the radii at the wrap edges.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FieldFrame {
    pub(crate) facing_rad: Real,
    pub(crate) wrap_rad: Real,
    pub(crate) z_centre_m: Real,
    /// `(r₋, r₊)`: the unrectified surface's radius at `φ_f ∓ W/2` on the mid-plane.
    pub(crate) edge_radii_m: (Real, Real),
    /// Half the cuff's width `w/2`.
    pub(crate) half_width_m: Real,
}

impl Rectification {
    /// True when it changes nothing.
    pub fn is_empty(&self) -> bool {
        self.reductions.is_empty() && self.wrap_flare.is_none() && self.end_flare.is_none()
    }

    /// Check its numbers: every value finite, spans and tapers as the module docs need.
    pub fn check(&self) -> Result<(), GeometryError> {
        for r in &self.reductions {
            for (what, v) in [
                ("reduction arc angle", r.arc_rad),
                ("reduction depth", r.depth_m),
                ("reduction band end", r.band.from_m.unwrap_or(0.0)),
                ("reduction band end", r.band.to_m.unwrap_or(0.0)),
            ] {
                finite(what, v)?;
            }
            positive("reduction span", r.span_rad)?;
            positive("reduction taper", r.taper_rad)?;
            positive("reduction band taper", r.band.taper_m)?;
            if !(r.taper_rad <= r.span_rad && r.span_rad + r.taper_rad <= TAU) {
                return Err(GeometryError::NonPositive {
                    what: "reduction span less its taper (and 2π less span and taper)",
                    value: (r.span_rad - r.taper_rad).min(TAU - r.span_rad - r.taper_rad),
                });
            }
            if let (Some(a), Some(b)) = (r.band.from_m, r.band.to_m) {
                if !(b - a >= r.band.taper_m) {
                    return Err(GeometryError::NonPositive {
                        what: "reduction band length less its taper",
                        value: b - a - r.band.taper_m,
                    });
                }
            }
        }
        if let Some(w) = &self.wrap_flare {
            finite("wrap flare lift", w.lift_m)?;
            positive("wrap flare length", w.length_m)?;
        }
        if let Some(w) = &self.end_flare {
            finite("end flare lift", w.lift_m)?;
            positive("end flare length", w.length_m)?;
        }
        Ok(())
    }

    /// `f(θ, z)` with its derivatives (module docs).
    pub(crate) fn offset_at(&self, frame: &FieldFrame, theta: Real, z: Real) -> PolarRadius {
        let mut out = PolarRadius {
            r_m: 0.0,
            dr_dtheta_m: 0.0,
            dr_dz: 0.0,
        };
        for r in &self.reductions {
            let w = r.window(theta, z, frame.facing_rad, frame.z_centre_m);
            out.r_m -= r.depth_m * w.r_m;
            out.dr_dtheta_m -= r.depth_m * w.dr_dtheta_m;
            out.dr_dz -= r.depth_m * w.dr_dz;
        }
        if let Some(fl) = &self.wrap_flare {
            let delta = wrap_pi(theta - frame.facing_rad);
            let (r_lo, r_hi) = frame.edge_radii_m;
            let (q_hi, dq_hi) = fl.profile(r_hi * (0.5 * frame.wrap_rad - delta));
            let (q_lo, dq_lo) = fl.profile(r_lo * (0.5 * frame.wrap_rad + delta));
            out.r_m += fl.lift_m * (q_hi + q_lo);
            out.dr_dtheta_m += fl.lift_m * (-r_hi * dq_hi + r_lo * dq_lo);
        }
        if let Some(fl) = &self.end_flare {
            let zeta = z - frame.z_centre_m;
            let (q_hi, dq_hi) = fl.profile(frame.half_width_m - zeta);
            let (q_lo, dq_lo) = fl.profile(frame.half_width_m + zeta);
            out.r_m += fl.lift_m * (q_hi + q_lo);
            out.dr_dz += fl.lift_m * (-dq_hi + dq_lo);
        }
        out
    }
}

/// `σ(x; τ)` and `σ'(x; τ)` (module docs): 1 below the taper, 0 above, C¹ between.
pub(crate) fn smooth_step(x: Real, tau: Real) -> (Real, Real) {
    if !(x > -0.5 * tau) {
        (1.0, 0.0)
    } else if !(x < 0.5 * tau) {
        (0.0, 0.0)
    } else {
        let phase = PI * x / tau;
        (0.5 * (1.0 - phase.sin()), -PI / (2.0 * tau) * phase.cos())
    }
}

/// The skin point at `(θ, z)` and its inward in-plane unit normal (module docs).
pub(crate) fn skin_inward(limb: &LimbSurface, theta: Real, z: Real) -> (Vec3, Vec2) {
    let p = limb.radius_at(theta, z);
    let (s, c) = theta.sin_cos();
    let out = Vec2::new(c, s) * p.r_m - Vec2::new(-s, c) * p.dr_dtheta_m;
    let n = out.try_normalize(0.0).unwrap_or(Vec2::new(c, s));
    (Vec3::new(c * p.r_m, s * p.r_m, z), -n)
}

/// The skin-to-bone distance at `(θ, z)` along the skin's inward normal, `None` when the ray
/// meets no bone.
pub fn tissue_at(limb: &LimbSurface, bones: &[BoneShape], theta: Real, z: Real) -> Option<Real> {
    let (p, d) = skin_inward(limb, theta, z);
    tissue_thickness_m(bones, &p, d)
}

/// The angle in `[θ₀, θ₁]` at height `z` where the tissue over `bones` is thinnest, and that
/// thickness (module docs): `samples + 1` even samples, then golden-section steps round the
/// best. `None` when no sample's ray meets a bone.
pub fn thinnest_tissue(
    limb: &LimbSurface,
    bones: &[BoneShape],
    (theta0, theta1): (Real, Real),
    z: Real,
    samples: usize,
) -> Option<(Real, Real)> {
    let n = samples.max(1);
    let step = (theta1 - theta0) / n as Real;
    let at = |t: Real| tissue_at(limb, bones, t, z);
    let (mut best_t, mut best) = (theta0, None::<Real>);
    for i in 0..=n {
        let t = theta0 + step * i as Real;
        if let Some(d) = at(t) {
            if best.is_none_or(|b| d < b) {
                (best_t, best) = (t, Some(d));
            }
        }
    }
    let mut best = best?;
    let (mut a, mut b) = ((best_t - step).max(theta0), (best_t + step).min(theta1));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let inf = Real::INFINITY;
    for _ in 0..GOLDEN_STEPS {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        let (fc, fd) = (at(c).unwrap_or(inf), at(d).unwrap_or(inf));
        if fc < fd {
            b = d;
        } else {
            a = c;
        }
        for (t, f) in [(c, fc), (d, fd)] {
            if f < best {
                (best_t, best) = (t, f);
            }
        }
    }
    Some((best_t, best))
}

/// `a` brought into `(−π, π]`.
pub(crate) fn wrap_pi(a: Real) -> Real {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// `Ok` when `value` is finite and positive, else [`GeometryError::NonPositive`] naming `what`.
fn positive(what: &'static str, value: Real) -> Result<(), GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::NonPositive { what, value })
    }
}

/// `Ok` when `value` is finite, else [`GeometryError::NotFinite`] naming `what`.
fn finite(what: &'static str, value: Real) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NotFinite { what, value })
    }
}

#[cfg(test)]
mod tests;
