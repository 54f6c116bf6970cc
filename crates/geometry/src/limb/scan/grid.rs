//! A polar height field `r(θ, z)` on a regular grid, interpolated C¹ by bicubic Catmull–Rom
//! patches: periodic in `θ`, held constant beyond the first and last row in `z`.
//!
//! With samples `s[j][i] = r(θᵢ, zⱼ)`, `θᵢ = i Δθ` (`Δθ = 2π / n_θ`, `i` taken mod `n_θ`) and
//! `zⱼ = z₀ + j Δz`, a point with `u = θ/Δθ = i + t` and `v = (z − z₀)/Δz = j + w` gets
//!
//! ```text
//! r = Σₖ Σₗ cₖ(t) cₗ(w) s[j+l][i+k],     k, l ∈ {−1, 0, 1, 2},
//! c₋₁ = (−t³ + 2t² − t)/2,  c₀ = (3t³ − 5t² + 2)/2,  c₁ = (−3t³ + 4t² + t)/2,  c₂ = (t³ − t²)/2,
//! ∂r/∂θ = Σ cₖ'(t) cₗ(w) s / Δθ,     ∂r/∂z = Σ cₖ(t) cₗ'(w) s / Δz,
//! ```
//! the cubic Hermite interpolant with central-difference slopes: it passes through every sample
//! and its value and first derivatives are continuous across patch edges (C¹). Rows beyond the
//! grid in `z` are the end rows repeated (so the slope at an end row is a one-sided half
//! difference), and `z` outside `[z₀, z_last]` is clamped with `∂r/∂z = 0`, as the analytic
//! limb holds its end sections.
//!
//! **Bound.** The weights sum to 1 and `Σ |cₖ| ≤ 5/4`, so on a patch
//! `r ≤ s_min + (5/4)² (s_max − s_min)` over its 16 samples: `PolarGrid::bound_at_m` gives
//! this bound per row band and angular sector (64 sectors of a pseudo-angle
//! `y/(|x| + |y|)` folded by quadrant, found without `atan2`), which lets a point outside the
//! skin by more than the bound's margin skip the angle and the interpolation.

use crate::math::Real;
use std::f64::consts::TAU;

/// Samples of `r(θ, z)` on a regular grid (see the module docs), stored padded: one ghost
/// column before and two after each row (the periodic wrap) and one ghost row before and after
/// (the end rows repeated), so a patch's 4 × 4 samples are four contiguous runs of four.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PolarGrid {
    /// Samples round the axis per row.
    pub n_theta: usize,
    /// Rows along the axis (≥ 2).
    pub n_z: usize,
    /// Height of the first row (m).
    pub z0_m: Real,
    /// Row spacing (m).
    pub dz_m: Real,
    /// `(n_z + 2) × (n_theta + 3)` padded samples (m).
    padded: Vec<Real>,
    /// `n_theta / 2π`, `1 / Δz`.
    per_rad: Real,
    per_m: Real,
    /// Mid-angle, cosine and sine of each sector.
    centres: [(Real, Real, Real); SECTORS],
    /// Per row band `j` (`z ∈ [zⱼ, zⱼ₊₁]`) and angular sector `k` (of [`SECTORS`], by
    /// pseudo-angle): an upper bound of `r` there (module docs), `bounds[j * SECTORS + k]`.
    bounds: Vec<Real>,
    /// Per row band: the largest of its sectors' bounds.
    band_max: Vec<Real>,
}

/// Angular sectors of the bound table.
const SECTORS: usize = 64;

/// The mid-angle of each pseudo-angle sector, with its cosine and sine.
fn sector_centres() -> [(Real, Real, Real); SECTORS] {
    std::array::from_fn(|k| {
        let (a0, a1) = (
            angle_of_pseudo(4.0 * k as Real / SECTORS as Real),
            angle_of_pseudo(4.0 * (k + 1) as Real / SECTORS as Real),
        );
        let mid = 0.5 * (a0 + a1);
        (mid, mid.cos(), mid.sin())
    })
}

/// `atan(x)` for `|x| ≤ 0.07` by its series to `x¹⁵` (remainder below `x¹⁷/17 < 2·10⁻²¹`).
#[inline(always)]
pub(crate) fn small_atan(x: Real) -> Real {
    let x2 = x * x;
    let mut s = 1.0 / 15.0;
    for k in [13.0, 11.0, 9.0, 7.0, 5.0, 3.0] {
        s = 1.0 / k - x2 * s;
    }
    x * (1.0 - x2 * s)
}

/// The sector of the pseudo-angle `p` (a NaN gives sector 0 through the saturating cast).
#[inline(always)]
fn sector(p: Real) -> usize {
    ((p * (SECTORS as Real / 4.0)) as usize).min(SECTORS - 1)
}

/// A pseudo-angle in `[0, 4)`, increasing with the polar angle of `(x, y)` (one unit per
/// quadrant), without a transcendental function: `y/(|x| + |y|)` folded by quadrant.
#[inline(always)]
fn pseudo_angle(x: Real, y: Real) -> Real {
    let p = y / (x.abs() + y.abs());
    if x < 0.0 {
        2.0 - p
    } else if y < 0.0 {
        4.0 + p
    } else {
        p
    }
}

/// The polar angle (rad, in `[0, 2π]`) of pseudo-angle `p ∈ [0, 4]`.
fn angle_of_pseudo(p: Real) -> Real {
    let q = p.floor().min(3.0);
    let f = p - q;
    // within a quadrant: f = sin φ / (|cos φ| + sin φ) for the turn φ past the quadrant's start
    q * std::f64::consts::FRAC_PI_2 + f.atan2(1.0 - f)
}

/// The value and the derivatives of the interpolant at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GridValue {
    pub r: Real,
    pub dr_dtheta: Real,
    pub dr_dz: Real,
}

/// Catmull–Rom weights at `t ∈ [0, 1]`.
#[inline(always)]
fn weights(t: Real) -> [Real; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// Derivatives of the weights with respect to `t`.
#[inline(always)]
fn weight_slopes(t: Real) -> [Real; 4] {
    let t2 = t * t;
    [
        0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
        0.5 * (9.0 * t2 - 10.0 * t),
        0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
        0.5 * (3.0 * t2 - 2.0 * t),
    ]
}

#[inline(always)]
fn dot4(c: &[Real; 4], s: &[Real]) -> Real {
    c[0] * s[0] + c[1] * s[1] + c[2] * s[2] + c[3] * s[3]
}

/// Largest `Σ|cₖ|` of the weights, squared for the tensor product.
const OVERSHOOT: Real = 1.5625;

impl PolarGrid {
    /// A grid over `samples[j * n_theta + i]` (`n_theta ≥ 4`, `n_z ≥ 2`,
    /// `samples.len() = n_theta n_z`, checked by the caller that sampled them).
    pub(super) fn new(
        n_theta: usize,
        n_z: usize,
        z0_m: Real,
        dz_m: Real,
        samples: Vec<Real>,
    ) -> Self {
        let w = n_theta + 3;
        let mut padded = Vec::with_capacity(w * (n_z + 2));
        for jp in 0..n_z + 2 {
            // ghost rows repeat the end rows
            let j = jp.saturating_sub(1).min(n_z - 1);
            let row = &samples[j * n_theta..(j + 1) * n_theta];
            padded.push(row[n_theta - 1]);
            padded.extend_from_slice(row);
            padded.push(row[0]);
            padded.push(row[1]);
        }
        let mut g = PolarGrid {
            n_theta,
            n_z,
            z0_m,
            dz_m,
            padded,
            per_rad: n_theta as Real / TAU,
            per_m: 1.0 / dz_m,
            centres: sector_centres(),
            bounds: Vec::new(),
            band_max: Vec::new(),
        };
        g.bounds = (0..n_z - 1)
            .flat_map(|j| (0..SECTORS).map(move |k| (j, k)))
            .map(|(j, k)| g.band_bound(j, k))
            .collect();
        g.band_max = g
            .bounds
            .chunks(SECTORS)
            .map(|b| b.iter().fold(0.0, |m: Real, &x| m.max(x)))
            .collect();
        g
    }

    /// Row `j`'s samples (no ghosts).
    pub(super) fn row(&self, j: usize) -> &[Real] {
        let w = self.n_theta + 3;
        &self.padded[(j + 1) * w + 1..(j + 1) * w + 1 + self.n_theta]
    }

    /// The four padded rows of band `j` from column `i − 1`: `[row j−1 .. row j+2]`.
    #[inline(always)]
    fn patch(&self, i: usize, j: usize) -> [&[Real]; 4] {
        let w = self.n_theta + 3;
        // padded row j holds row j − 1, padded column i holds column i − 1: j + 3 ≤ n_z, i + 3 ≤ w
        let at = |l: usize| &self.padded[(j + l) * w + i..(j + l) * w + i + 4];
        [at(0), at(1), at(2), at(3)]
    }

    /// The bound of band `j`, sector `k`: over the samples its patches can reach (two columns
    /// beyond the sector's angles each way, the band's four rows).
    fn band_bound(&self, j: usize, k: usize) -> Real {
        let n = self.n_theta as isize;
        let col = |p: Real| (angle_of_pseudo(p) * self.per_rad).floor() as isize;
        let (c0, c1) = (
            col(4.0 * k as Real / SECTORS as Real) - 2,
            col(4.0 * (k + 1) as Real / SECTORS as Real) + 2,
        );
        let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
        for l in 0..4 {
            let row = self.row((j + l).saturating_sub(1).min(self.n_z - 1));
            for c in c0..=c1 {
                // rem_euclid: in 0..n for any c
                let s = row[c.rem_euclid(n) as usize];
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        lo + OVERSHOOT * (hi - lo)
    }

    /// Height of the last row (m).
    pub(crate) fn z_last_m(&self) -> Real {
        self.z0_m + (self.n_z - 1) as Real * self.dz_m
    }

    /// The row band holding `z` and the fraction across it, `z` clamped to the grid.
    #[inline(always)]
    fn locate_z(&self, z: Real) -> (usize, Real, bool) {
        let v = (z - self.z0_m) * self.per_m;
        let top = (self.n_z - 1) as Real;
        if !(v > 0.0) {
            return (0, 0.0, true); // below the grid, or NaN: the first row
        }
        if v >= top {
            return (self.n_z - 2, 1.0, true);
        }
        let j = (v as usize).min(self.n_z - 2);
        (j, v - j as Real, false)
    }

    /// An upper bound of `r` at height `z`, any `θ` (the largest of its band's sectors).
    #[inline]
    pub(crate) fn row_bound_m(&self, z: Real) -> Real {
        self.band_max[self.locate_z(z).0]
    }

    /// An upper bound of `r` at the point `(x, y, z)`'s height and direction, found without
    /// its polar angle (by pseudo-angle sector).
    #[inline(always)]
    pub(crate) fn bound_at_m(&self, x: Real, y: Real, z: Real) -> Real {
        let j = self.locate_z(z).0;
        self.bounds[j * SECTORS + sector(pseudo_angle(x, y))]
    }

    /// The polar angle of `(x, y)` (rad, in about `(−0.07, 2π + 0.07)`): its sector's
    /// mid-angle `φ` plus `atan` of the turn from it, `(c × q)/(c · q)` with `c = (cos φ, sin φ)`,
    /// at most `tan(π/32) < 0.07` (a pseudo-angle sector spans at most 2π/32 rad): the series
    /// of [`small_atan`], without `atan2`. `atan2` for the origin and non-finite points.
    #[inline(always)]
    pub(super) fn angle(&self, x: Real, y: Real) -> Real {
        let (phi, c, s) = self.centres[sector(pseudo_angle(x, y))];
        let (cross, dot) = (c * y - s * x, c * x + s * y);
        if dot > 0.0 && cross.abs() <= 0.07 * dot {
            phi + small_atan(cross / dot)
        } else {
            y.atan2(x)
        }
    }

    /// The sample column and fraction of `θ`, for `θ` in `(−2π, 4π)` (what `atan2` and a small
    /// turn from it give); anything else, NaN included, is wrapped the slow way.
    #[inline(always)]
    fn locate_theta(&self, theta: Real) -> (usize, Real) {
        let n = self.n_theta as Real;
        let mut u = theta * self.per_rad;
        if u < 0.0 {
            u += n;
        } else if u >= n {
            u -= n;
        }
        if !(0.0..n).contains(&u) {
            u = (theta.rem_euclid(TAU) * self.per_rad).clamp(0.0, n);
            if !u.is_finite() {
                u = 0.0;
            }
        }
        let i = (u as usize).min(self.n_theta - 1);
        (i, (u - i as Real).clamp(0.0, 1.0))
    }

    /// `r(θ, z)` only.
    #[inline]
    pub(super) fn value(&self, theta: Real, z: Real) -> Real {
        let (i, t) = self.locate_theta(theta);
        let (j, w, _) = self.locate_z(z);
        let (ct, cw) = (weights(t), weights(w));
        let p = self.patch(i, j);
        cw[0] * dot4(&ct, p[0])
            + cw[1] * dot4(&ct, p[1])
            + cw[2] * dot4(&ct, p[2])
            + cw[3] * dot4(&ct, p[3])
    }

    /// `r(θ, z)` with its derivatives.
    #[inline]
    pub(super) fn eval(&self, theta: Real, z: Real) -> GridValue {
        let (i, t) = self.locate_theta(theta);
        let (j, w, clamped) = self.locate_z(z);
        let (ct, dct) = (weights(t), weight_slopes(t));
        let (cw, dcw) = (weights(w), weight_slopes(w));
        let p = self.patch(i, j);
        let (mut r, mut rt, mut rz) = (0.0, 0.0, 0.0);
        for l in 0..4 {
            let (a, da) = (dot4(&ct, p[l]), dot4(&dct, p[l]));
            r += cw[l] * a;
            rt += cw[l] * da;
            rz += dcw[l] * a;
        }
        GridValue {
            r,
            dr_dtheta: rt * self.per_rad,
            dr_dz: if clamped { 0.0 } else { rz * self.per_m },
        }
    }
}
