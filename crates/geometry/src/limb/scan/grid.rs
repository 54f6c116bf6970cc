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
//! `r ≤ s_min + (5/4)² (s_max − s_min)` over its 16 samples: [`PolarGrid::row_bound_m`] gives
//! this bound per row band, which lets a point far outside the skin skip the interpolation.

use crate::math::Real;
use std::f64::consts::TAU;

/// Samples of `r(θ, z)` on a regular grid (see the module docs).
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
    /// `s[j * n_theta + i]` (m).
    pub samples: Vec<Real>,
    /// Per row band `j` (`z ∈ [zⱼ, zⱼ₊₁]`): an upper bound of `r` there (module docs).
    bounds: Vec<Real>,
}

/// The value and the derivatives of the interpolant at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GridValue {
    pub r: Real,
    pub dr_dtheta: Real,
    pub dr_dz: Real,
}

/// Catmull–Rom weights at `t ∈ [0, 1)`.
#[inline]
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
#[inline]
fn weight_slopes(t: Real) -> [Real; 4] {
    let t2 = t * t;
    [
        0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
        0.5 * (9.0 * t2 - 10.0 * t),
        0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
        0.5 * (3.0 * t2 - 2.0 * t),
    ]
}

/// Largest `Σ|cₖ|` of the weights, squared for the tensor product.
const OVERSHOOT: Real = 1.5625;

impl PolarGrid {
    /// A grid over the given samples (`n_theta ≥ 4`, `n_z ≥ 2`, `samples.len() = n_theta n_z`,
    /// checked by the caller that sampled them).
    pub fn new(n_theta: usize, n_z: usize, z0_m: Real, dz_m: Real, samples: Vec<Real>) -> Self {
        let mut g = PolarGrid {
            n_theta,
            n_z,
            z0_m,
            dz_m,
            samples,
            bounds: Vec::new(),
        };
        g.bounds = (0..n_z - 1).map(|j| g.band_bound(j)).collect();
        g
    }

    fn row(&self, j: isize) -> &[Real] {
        // clamped into 0..n_z: the end rows repeat beyond the grid
        let j = j.clamp(0, self.n_z as isize - 1) as usize;
        &self.samples[j * self.n_theta..(j + 1) * self.n_theta]
    }

    fn band_bound(&self, j: usize) -> Real {
        let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
        for l in -1..=2 {
            for &s in self.row(j as isize + l) {
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        lo + OVERSHOOT * (hi - lo)
    }

    /// Height of the last row (m).
    pub fn z_last_m(&self) -> Real {
        self.z0_m + (self.n_z - 1) as Real * self.dz_m
    }

    /// The row band holding `z` and the fraction across it, `z` clamped to the grid.
    #[inline]
    fn locate_z(&self, z: Real) -> (usize, Real, bool) {
        let v = (z - self.z0_m) / self.dz_m;
        let top = (self.n_z - 1) as Real;
        if !(v > 0.0) {
            return (0, 0.0, true); // below the grid, or NaN: the first row
        }
        if v >= top {
            return (self.n_z - 2, 1.0, true);
        }
        let j = (v.floor() as usize).min(self.n_z - 2);
        (j, v - j as Real, false)
    }

    /// An upper bound of `r` at height `z` (any `θ`).
    #[inline]
    pub fn row_bound_m(&self, z: Real) -> Real {
        self.bounds[self.locate_z(z).0]
    }

    /// The sample column and fraction of `θ` (any real `θ`, wrapped).
    #[inline]
    fn locate_theta(&self, theta: Real) -> (usize, Real) {
        let u = theta.rem_euclid(TAU) / TAU * self.n_theta as Real;
        let i = if u.is_finite() { u.floor() as usize } else { 0 };
        let i = i.min(self.n_theta - 1);
        (i, (u - i as Real).clamp(0.0, 1.0))
    }

    /// `r(θ, z)` only.
    #[inline]
    pub fn value(&self, theta: Real, z: Real) -> Real {
        let (i, t) = self.locate_theta(theta);
        let (j, w, _) = self.locate_z(z);
        let (ct, cw) = (weights(t), weights(w));
        let mut r = 0.0;
        for (l, cl) in cw.iter().enumerate() {
            let row = self.row(j as isize + l as isize - 1);
            r += cl * self.across(row, i, &ct);
        }
        r
    }

    /// `Σₖ cₖ s[i + k]` round one row (periodic).
    #[inline]
    fn across(&self, row: &[Real], i: usize, c: &[Real; 4]) -> Real {
        let n = self.n_theta;
        // i < n, so i + n − 1 + k for k ≤ 3 stays below 3n: `% n` is in bounds
        (0..4).map(|k| c[k] * row[(i + n - 1 + k) % n]).sum()
    }

    /// `r(θ, z)` with its derivatives.
    #[inline]
    pub fn eval(&self, theta: Real, z: Real) -> GridValue {
        let (i, t) = self.locate_theta(theta);
        let (j, w, clamped) = self.locate_z(z);
        let (ct, dct) = (weights(t), weight_slopes(t));
        let (cw, dcw) = (weights(w), weight_slopes(w));
        let (mut r, mut rt, mut rz) = (0.0, 0.0, 0.0);
        for l in 0..4 {
            let row = self.row(j as isize + l as isize - 1);
            let (a, da) = (self.across(row, i, &ct), self.across(row, i, &dct));
            r += cw[l] * a;
            rt += cw[l] * da;
            rz += dcw[l] * a;
        }
        let d_theta = TAU / self.n_theta as Real;
        GridValue {
            r,
            dr_dtheta: rt / d_theta,
            dr_dz: if clamped { 0.0 } else { rz / self.dz_m },
        }
    }
}
