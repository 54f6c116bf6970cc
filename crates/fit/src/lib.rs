//! Baseline interface models fitted to one axis of a spring curve (thesis ch. 6–7), so a
//! multibody-simulator user can pick one and see what each one misses.
//!
//! This crate knows force–displacement points and nothing else: not the limb, the cuff, the
//! strap or a file. `cuff-strap` hands it the spring curves it swept and keeps the fits in its
//! solution, so the physics is finished before anything is formatted.
//!
//! ## Input and sign convention
//! A spring curve is a displacement sweep of the secured limb along one axis:
//! [`SpringPoint`]s `(x, F, K)` with `x` the limb displacement from the secured state (m, `x = 0`
//! secured), `F` the *restoring* force on the limb along the axis (N, opposite in sign to `x`,
//! `F(0) = 0`) and `K` the tangent stiffness (N/m). The fits use `x` and `F` only; `K` is checked
//! to be finite and otherwise left to the caller (its sign convention is the curve maker's).
//! Points may come in any order; they are sorted by `x`.
//!
//! Side 1 is the side a positive displacement pushes into (it resists `x > 0`), side 2 the
//! opposite side (it resists `x < 0`). In a cuff one side is the shell's foam and the other the
//! strap band (or a clamp shell); which is which depends on the axis.
//!
//! ## Models
//! **Linear elasto-gap spring** (thesis eq. 6.2 / 7.1 without the damper `b`, Fig. 6.1):
//! `F_int = k (x_exo − x_user)`, two compression-only springs of the same `k` that switch on at
//! the centre line — here the secured position — with no gap and no preload. Since one of the
//! two is always in compression, the pair is the plain linear spring through the origin:
//!
//! ```text
//! F(x) = −k x,        k = −Σ xᵢFᵢ / Σ xᵢ²        (least squares over the whole curve)
//! ```
//!
//! **Precompression series model** (thesis eq. 7.2–7.3): two opposing linear springs `k₁`, `k₂`
//! preloaded by the strap to static depths `x_static1`, `x_static2`, with equal preload
//! `P = k₁ x_static1 = k₂ x_static2` so that the secured state is in equilibrium. Each spring
//! pushes only while compressed:
//!
//! ```text
//! F(x) = −k₁ (x_static1 + x)⁺ + k₂ (x_static2 − x)⁺
//!      = −(k₁ + k₂) x            for −x_static1 ≤ x ≤ x_static2   (two-sided, in series; 7.2)
//!      = −P − k₁ x               for x > x_static2                (side 2 has separated)
//!      =  P − k₂ x               for x < −x_static1               (side 1 has separated)
//! ```
//!
//! With an applied load `ΣF = −F`, eq. 7.2 reads `Δx = (ΣF − k₁ x_static1 + k₂ x_static2) /
//! (k₁ + k₂)`, i.e. `Δx = ΣF / (k₁ + k₂)` at equal preloads. The unloading side separates when the
//! displacement uses up its preload depth: at `x = x_static2` for a positive load, where
//! `ΣF = k₂ x_static2 + k₁ x_static2 = P + k₁ x_static2` (eq. 7.3), and mirror-wise at
//! `x = −x_static1` with `ΣF = −(P + k₂ x_static1)`.
//!
//! Fit: the model is linear in `(k₁, k₂, P)` once every point is assigned to a phase (left
//! one-sided, two-sided, right one-sided). Every assignment of contiguous phases over the sorted
//! points is solved by linear least squares (O(1) each from prefix sums), the solutions whose
//! breakpoints `−P/k₁`, `P/k₂` fall where their assignment put them are kept, and the one with
//! the smallest residual wins; a few reassign-and-resolve steps then settle a breakpoint that
//! sits exactly on a sample. This is the exact least-squares fit of the piecewise model — no
//! stiffness-jump threshold, no descent from a guess — and it recovers noiseless curves to
//! round-off. One observed separation suffices: `k₁ + k₂` comes from the two-sided phase.
//!
//! **Hunt–Crossley-type power law** (elastic part of the Hunt–Crossley family, thesis §6 and
//! ref. \[173\]) on a one-sided branch beyond a separation, where one side alone acts:
//!
//! ```text
//! |F| = k δⁿ,   δ = s (x − x₀) > 0,   F = −s k δⁿ      (s = +1 right branch, −1 left branch)
//! ```
//!
//! `δ` is the indentation of the side that still acts, measured from `x₀`, where that side
//! itself would be unloaded (its contact origin). `δ` is *not* measured from the separation
//! point: there the acting side still carries the preload plus the load (eq. 7.3), so a power law
//! through zero at the separation cannot pass through the curve. `x₀` is fitted with `k` and `n`
//! (for the precompression model's linear branch the fit returns `n = 1`, `k = k₁`,
//! `x₀ = −x_static1`). Fit: log-space least squares over a grid of `x₀` for a start, then
//! Levenberg–Marquardt on `(ln k, n, ln δ_near)` with the residual in newtons.
//! The branch starts at a given displacement (in [`fit_all`], the precompression model's
//! separation displacement on that side); on a curve whose springs are themselves nonlinear the
//! fitted separation is approximate, and points just inside it are fitted as one-sided.
//!
//! **Perfectly coupled (rigid)** (thesis §6.1, eq. 6.1): the limb follows the exoskeleton
//! rigidly. Under a quasi-static segment load `L` along the axis the interaction force is the
//! full load `L` at zero relative displacement, carried by the side the load pushes into, with
//! no securing force. In statics the net force is therefore right; what it misses is the
//! displacement and the preload each side keeps carrying, which is why it underestimates the peak
//! force on the user (thesis §7.3). [`perfectly_coupled`] reports both against the curve and the
//! fitted precompression model. It has no force–displacement curve, so no residual in newtons.
//!
//! Residuals: RMS of `F_model(xᵢ) − Fᵢ` in newtons, over the whole curve (linear,
//! precompression) or over the branch the power law describes (plus, for comparison, over the
//! whole curve as a one-sided contact).

#![warn(missing_docs)]


use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// One sample of a spring curve along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpringPoint {
    /// Limb displacement from the secured state along the axis (m).
    pub displacement_m: f64,
    /// Restoring force on the limb along the axis (N); opposite in sign to the displacement.
    pub force_n: f64,
    /// Tangent stiffness at this displacement (N/m).
    pub stiffness_n_per_m: f64,
}

/// Which one-sided branch: beyond the positive or the negative separation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// `x > 0`: side 1 acts alone after side 2 separates.
    Positive,
    /// `x < 0`: side 2 acts alone after side 1 separates.
    Negative,
}

impl Side {
    /// `+1` or `−1`.
    pub fn sign(self) -> f64 {
        match self {
            Side::Positive => 1.0,
            Side::Negative => -1.0,
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Positive => "positive",
            Side::Negative => "negative",
        })
    }
}

/// Why a curve cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Too few distinct displacements for the model's parameters.
    #[error(
        "the curve has {points} distinct displacements; the {model} fit needs at least {needed}: \
         sample the sweep more finely"
    )]
    TooShort {
        model: &'static str,
        points: usize,
        needed: usize,
    },
    /// A value is NaN or infinite.
    #[error("spring-curve point {index}: {field} = {value} is not finite")]
    NonFinite {
        index: usize,
        field: &'static str,
        value: f64,
    },
    /// The force does not vary along the curve: nothing pushes.
    #[error(
        "the force is constant along the curve (span {force_span_n} N): no spring acts, \
         check that the limb touches the cuff"
    )]
    Flat { force_span_n: f64 },
    /// The curve has no preloaded two-sided phase around the secured state.
    #[error("no two-sided (preloaded) phase around x = 0: {reason}")]
    NoTwoSidedPhase { reason: String },
    /// The curve never leaves the two-sided phase, so `k₁` and `k₂` cannot be told apart.
    #[error(
        "the curve is one straight line from {x_min_m} m to {x_max_m} m: neither side separates; \
         carry the sweep past separation"
    )]
    NoSeparation { x_min_m: f64, x_max_m: f64 },
    /// The one-sided branch cannot carry a power-law fit.
    #[error("power law on the {side} branch: {reason}")]
    PowerLawBranch { side: Side, reason: String },
    /// The segment load is not finite.
    #[error("segment load {load_n} N is not finite")]
    InvalidLoad { load_n: f64 },
}

/// Thesis eq. 7.1 without damping: `F = −k x` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearElastoGapFit {
    /// Spring constant (N/m).
    pub k_n_per_m: f64,
    /// RMS of `F_model − F` over the curve (N).
    pub rms_residual_n: f64,
}

impl LinearElastoGapFit {
    /// Restoring force at displacement `x_m` (N).
    pub fn force_n(&self, x_m: f64) -> f64 {
        -self.k_n_per_m * x_m
    }
}

/// Thesis eq. 7.2–7.3: two opposing preloaded springs in series until one separates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrecompressionFit {
    /// Stiffness of side 1, which resists positive displacement (N/m).
    pub k1_n_per_m: f64,
    /// Stiffness of side 2, which resists negative displacement (N/m).
    pub k2_n_per_m: f64,
    /// Static (preload) depth of side 1 (m): `P / k₁`.
    pub x_static1_m: f64,
    /// Static (preload) depth of side 2 (m): `P / k₂`.
    pub x_static2_m: f64,
    /// Preload each side carries at the secured state (N): `k₁ x_static1 = k₂ x_static2`.
    pub preload_n: f64,
    /// Stiffness of the two-sided phase (N/m): `k₁ + k₂`.
    pub two_sided_stiffness_n_per_m: f64,
    /// Displacement at which side 2 separates under a positive load (m): `x_static2`.
    pub separation_positive_m: f64,
    /// Displacement at which side 1 separates under a negative load (m): `−x_static1`.
    pub separation_negative_m: f64,
    /// Load at the positive separation (N): `P + k₁ x_static2` (eq. 7.3).
    pub separation_load_positive_n: f64,
    /// Load at the negative separation (N): `−(P + k₂ x_static1)`.
    pub separation_load_negative_n: f64,
    /// RMS of `F_model − F` over the curve (N).
    pub rms_residual_n: f64,
}

impl PrecompressionFit {
    fn from_params(k1: f64, k2: f64, preload: f64, rms_residual_n: f64) -> Self {
        let x_static1_m = preload / k1;
        let x_static2_m = preload / k2;
        PrecompressionFit {
            k1_n_per_m: k1,
            k2_n_per_m: k2,
            x_static1_m,
            x_static2_m,
            preload_n: preload,
            two_sided_stiffness_n_per_m: k1 + k2,
            separation_positive_m: x_static2_m,
            separation_negative_m: -x_static1_m,
            separation_load_positive_n: preload + k1 * x_static2_m,
            separation_load_negative_n: -(preload + k2 * x_static1_m),
            rms_residual_n,
        }
    }

    /// Restoring force at displacement `x_m` (N): `−k₁ (x_s1 + x)⁺ + k₂ (x_s2 − x)⁺`.
    pub fn force_n(&self, x_m: f64) -> f64 {
        let [f1, f2] = self.side_forces_n(x_m);
        f2 - f1
    }

    /// Compressive force each side exerts at displacement `x_m` (N): `[k₁ (x_s1 + x)⁺,
    /// k₂ (x_s2 − x)⁺]`.
    pub fn side_forces_n(&self, x_m: f64) -> [f64; 2] {
        [
            self.k1_n_per_m * (self.x_static1_m + x_m).max(0.0),
            self.k2_n_per_m * (self.x_static2_m - x_m).max(0.0),
        ]
    }

    /// Displacement at which the model balances an applied load `load_n` along +x (m): eq. 7.2
    /// inside the two-sided phase, the acting spring alone beyond separation.
    pub fn displacement_m(&self, load_n: f64) -> f64 {
        let k = self.two_sided_stiffness_n_per_m;
        if load_n > self.separation_load_positive_n {
            (load_n - self.preload_n) / self.k1_n_per_m
        } else if load_n < self.separation_load_negative_n {
            (load_n + self.preload_n) / self.k2_n_per_m
        } else {
            load_n / k
        }
    }
}

/// `F = −s k δⁿ`, `δ = s (x − x₀)`, on one one-sided branch (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerLawFit {
    pub side: Side,
    /// Coefficient `k` (N/mⁿ).
    pub k_n_per_m_pow_n: f64,
    /// Exponent `n` (1 for a linear spring, 1.5 for Hertz).
    pub n: f64,
    /// Contact origin `x₀`, where the acting side is unloaded and `δ = 0` (m).
    pub contact_origin_m: f64,
    /// The branch holds the points with `s (x − branch_from) ≥ 0` (m).
    pub branch_from_m: f64,
    /// Number of curve points on the branch.
    pub branch_points: usize,
    /// RMS of `F_model − F` over the branch (N).
    pub rms_residual_n: f64,
    /// RMS of `F_model − F` over the whole curve, the power law used alone as a one-sided
    /// contact (`F = 0` where `δ ≤ 0`) (N).
    pub rms_residual_curve_n: f64,
}

impl PowerLawFit {
    /// Restoring force at displacement `x_m` (N); zero where `δ ≤ 0`.
    pub fn force_n(&self, x_m: f64) -> f64 {
        let s = self.side.sign();
        let delta = s * (x_m - self.contact_origin_m);
        if delta > 0.0 {
            -s * self.k_n_per_m_pow_n * delta.powf(self.n)
        } else {
            0.0
        }
    }
}

/// The rigid model under one segment load, and what it misses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerfectlyCoupled {
    /// Applied segment load along +x (N).
    pub load_n: f64,
    /// Interaction force of the rigid model: the full load (N).
    pub interaction_force_n: f64,
    /// Relative displacement of the rigid model: zero (m).
    pub displacement_m: f64,
    /// Force on the side the load pushes into, rigid model: `|L|` (N).
    pub loaded_side_force_n: f64,
    /// Force on the other side, rigid model: zero, no securing force (N).
    pub unloaded_side_force_n: f64,
    /// Displacement at which the curve's restoring force balances the load, interpolated; `None`
    /// when the load is beyond the curve's range (m).
    pub curve_displacement_m: Option<f64>,
    /// Displacement of the precompression model under the load (m).
    pub precompression_displacement_m: f64,
    /// Force on the loaded side, precompression model (N).
    pub precompression_loaded_side_force_n: f64,
    /// Force on the other side, precompression model (N).
    pub precompression_unloaded_side_force_n: f64,
    /// Preload the rigid model leaves out (N).
    pub missed_preload_n: f64,
    /// How much the rigid model underestimates the loaded side's force (N): the other side's
    /// force, which the loaded side must also balance.
    pub missed_peak_force_n: f64,
}

/// Every baseline model fitted to one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpringModels {
    /// Number of curve points fitted.
    pub points: usize,
    pub linear_elasto_gap: LinearElastoGapFit,
    pub precompression: PrecompressionFit,
    /// Power law beyond the positive separation; `None` when fewer than
    /// [`MIN_POINTS_POWER_LAW`] restoring points lie there.
    pub power_law_positive: Option<PowerLawFit>,
    /// Power law beyond the negative separation; `None` as above.
    pub power_law_negative: Option<PowerLawFit>,
}

impl SpringModels {
    /// The rigid model under `load_n`, compared with `curve` and the fitted precompression model.
    pub fn perfectly_coupled(
        &self,
        curve: &[SpringPoint],
        load_n: f64,
    ) -> Result<PerfectlyCoupled, FitError> {
        perfectly_coupled(curve, &self.precompression, load_n)
    }
}

/// Distinct displacements the linear fit needs.
pub const MIN_POINTS_LINEAR: usize = 2;
/// Distinct displacements the precompression fit needs (three parameters, two phases seen).
pub const MIN_POINTS_PRECOMPRESSION: usize = 5;
/// Points a one-sided branch needs for the power law (three parameters plus one).
pub const MIN_POINTS_POWER_LAW: usize = 4;

/// Relative spread (of the largest |F|) below which the force counts as constant.
const FLAT_REL_TOL: f64 = 1e-12;
/// Relative force (of the largest |F|) a point next to x = 0 must restore with to count as pushed.
const RESTORING_REL_TOL: f64 = 1e-9;
/// Relative distance (of the displacement scale) within which two displacements are one, and a
/// breakpoint counts as on its phase boundary.
const X_REL_TOL: f64 = 1e-9;
/// Smallest eigenvalue ratio of a scaled normal matrix that still counts as full rank.
const RANK_REL_TOL: f64 = 1e-10;
/// Smallest relative size of a fitted spring or preload (see `positive`).
const PARAM_REL_TOL: f64 = 1e-9;
/// Relative distance (of the two-sided phase's width) a sample must lie beyond a breakpoint to
/// show that the side has separated.
const SEPARATION_REL_TOL: f64 = 1e-6;
/// Relative RMS (of the largest |F|) under which a straight line counts as the whole curve.
const STRAIGHT_REL_TOL: f64 = 1e-6;

/// The curve sorted by displacement, with its scales.
struct Prepared {
    x: Vec<f64>,
    f: Vec<f64>,
    x_scale: f64,
    f_scale: f64,
}

fn prepare(
    curve: &[SpringPoint],
    model: &'static str,
    needed: usize,
) -> Result<Prepared, FitError> {
    for (index, p) in curve.iter().enumerate() {
        for (field, value) in [
            ("displacement_m", p.displacement_m),
            ("force_n", p.force_n),
            ("stiffness_n_per_m", p.stiffness_n_per_m),
        ] {
            if !value.is_finite() {
                return Err(FitError::NonFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    let mut pts: Vec<(f64, f64)> = curve
        .iter()
        .map(|p| (p.displacement_m, p.force_n))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let x: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let f: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let x_scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let f_scale = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let distinct = count_distinct(&x, x_scale);
    if distinct < needed {
        return Err(FitError::TooShort {
            model,
            points: distinct,
            needed,
        });
    }
    Ok(Prepared {
        x,
        f,
        x_scale,
        f_scale,
    })
}

/// Distinct values of a sorted slice, `X_REL_TOL · scale` apart.
fn count_distinct(sorted: &[f64], scale: f64) -> usize {
    let tol = X_REL_TOL * scale;
    let mut count = 0;
    let mut last = f64::NEG_INFINITY;
    for &v in sorted {
        if count == 0 || v - last > tol {
            count += 1;
            last = v;
        }
    }
    count
}

fn check_flat(p: &Prepared) -> Result<(), FitError> {
    let (lo, hi) =
        p.f.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
    let span = hi - lo;
    if span <= FLAT_REL_TOL * p.f_scale {
        return Err(FitError::Flat { force_span_n: span });
    }
    Ok(())
}

/// Both sides of the secured state must be sampled and pushed back.
fn check_two_sided(p: &Prepared) -> Result<(), FitError> {
    let tol_x = X_REL_TOL * p.x_scale;
    let tol_f = RESTORING_REL_TOL * p.f_scale;
    let neg = p.x.iter().rposition(|&v| v < -tol_x);
    let pos = p.x.iter().position(|&v| v > tol_x);
    let (Some(i_neg), Some(i_pos)) = (neg, pos) else {
        return Err(FitError::NoTwoSidedPhase {
            reason: format!(
                "the displacements run from {} m to {} m; the curve must cover both sides of the \
                 secured state",
                p.x[0],
                p.x[p.x.len() - 1]
            ),
        });
    };
    for (i, side) in [(i_neg, "negative"), (i_pos, "positive")] {
        // Restoring: F opposite to x.
        if -p.x[i].signum() * p.f[i] <= tol_f {
            return Err(FitError::NoTwoSidedPhase {
                reason: format!(
                    "at x = {} m, the {side} sample nearest the secured state, the force is {} N: \
                     nothing pushes back on that side, so the limb is not preloaded between two \
                     sides (a one-sided contact is the elasto-gap model)",
                    p.x[i], p.f[i]
                ),
            });
        }
    }
    Ok(())
}

fn rms(residuals: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = residuals.fold((0.0, 0usize), |(s, n), r| (s + r * r, n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

/// Linear elasto-gap spring through the secured state, `F = −k x` (thesis eq. 7.1, no damper).
pub fn fit_linear_elasto_gap(curve: &[SpringPoint]) -> Result<LinearElastoGapFit, FitError> {
    let p = prepare(curve, "linear elasto-gap", MIN_POINTS_LINEAR)?;
    check_flat(&p)?;
    // Scaled sums keep the ratio well conditioned whatever the units' magnitudes.
    let (sxf, sxx) = p.x.iter().zip(&p.f).fold((0.0, 0.0), |(a, b), (&x, &f)| {
        let xs = x / p.x_scale;
        (a + xs * f, b + xs * xs)
    });
    if sxx <= 0.0 {
        return Err(FitError::TooShort {
            model: "linear elasto-gap",
            points: 1,
            needed: MIN_POINTS_LINEAR,
        });
    }
    let k = -(sxf / sxx) / p.x_scale;
    let fit = LinearElastoGapFit {
        k_n_per_m: k,
        rms_residual_n: 0.0,
    };
    let rms_residual_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| fit.force_n(x) - f));
    Ok(LinearElastoGapFit {
        rms_residual_n,
        ..fit
    })
}

/// Prefix sums over the sorted, scaled points for the phase-assignment least squares.
struct Prefix {
    n: Vec<f64>,
    x: Vec<f64>,
    xx: Vec<f64>,
    xy: Vec<f64>,
    y: Vec<f64>,
    yy: Vec<f64>,
}

/// Sums of one group `[a, b)`.
#[derive(Clone, Copy, Default)]
struct Sums {
    n: f64,
    x: f64,
    xx: f64,
    xy: f64,
    y: f64,
}

impl Prefix {
    fn new(xs: &[f64], ys: &[f64]) -> Self {
        let mut p = Prefix {
            n: vec![0.0],
            x: vec![0.0],
            xx: vec![0.0],
            xy: vec![0.0],
            y: vec![0.0],
            yy: vec![0.0],
        };
        for (&x, &y) in xs.iter().zip(ys) {
            let last = p.n.len() - 1;
            p.n.push(p.n[last] + 1.0);
            p.x.push(p.x[last] + x);
            p.xx.push(p.xx[last] + x * x);
            p.xy.push(p.xy[last] + x * y);
            p.y.push(p.y[last] + y);
            p.yy.push(p.yy[last] + y * y);
        }
        p
    }

    fn sums(&self, a: usize, b: usize) -> Sums {
        Sums {
            n: self.n[b] - self.n[a],
            x: self.x[b] - self.x[a],
            xx: self.xx[b] - self.xx[a],
            xy: self.xy[b] - self.xy[a],
            y: self.y[b] - self.y[a],
        }
    }
}

/// Scaled precompression parameters `(K₁, K₂, Q)`: the model in scaled variables is
/// `Y = −K₁ (Q/K₁ + X)⁺ + K₂ (Q/K₂ − X)⁺`.
type Theta = Vector3<f64>;

fn model_y(theta: &Theta, x: f64) -> f64 {
    let (k1, k2, q) = (theta[0], theta[1], theta[2]);
    -k1 * (q / k1 + x).max(0.0) + k2 * (q / k2 - x).max(0.0)
}

fn true_sse(theta: &Theta, xs: &[f64], ys: &[f64]) -> f64 {
    xs.iter()
        .zip(ys)
        .map(|(&x, &y)| (model_y(theta, x) - y).powi(2))
        .sum()
}

/// Least squares for the assignment left `[0, a)`, two-sided `[a, b)`, right `[b, n)`.
/// Rows: left `(0, −X, 1)`, two-sided `(−X, −X, 0)`, right `(−X, 0, −1)`.
/// Returns `(θ, SSE of the assignment)` when the normal matrix has full rank.
fn solve_assignment(
    pre: &Prefix,
    yy_total: f64,
    a: usize,
    b: usize,
    n: usize,
) -> Option<(Theta, f64)> {
    let l = pre.sums(0, a);
    let m = pre.sums(a, b);
    let r = pre.sums(b, n);
    let mat = Matrix3::new(
        m.xx + r.xx,
        m.xx,
        r.x,
        m.xx,
        m.xx + l.xx,
        -l.x,
        r.x,
        -l.x,
        l.n + r.n,
    );
    let rhs = Vector3::new(-m.xy - r.xy, -m.xy - l.xy, l.y - r.y);
    let eig = mat.symmetric_eigenvalues();
    let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e.abs()))
    });
    if hi.is_nan() || hi <= 0.0 || lo <= RANK_REL_TOL * hi {
        return None;
    }
    let theta = mat.cholesky()?.solve(&rhs);
    let sse = (yy_total - 2.0 * theta.dot(&rhs) + theta.dot(&(mat * theta))).max(0.0);
    theta.iter().all(|v| v.is_finite()).then_some((theta, sse))
}

/// `K₁, K₂` and `Q` clearly positive: each spring at least `PARAM_REL_TOL` of their sum, the
/// preload at least `PARAM_REL_TOL` of the largest |F| (round-off on a straight curve is not a
/// second spring).
fn positive(theta: &Theta) -> bool {
    let k = theta[0] + theta[1];
    theta[0] > PARAM_REL_TOL * k && theta[1] > PARAM_REL_TOL * k && theta[2] > PARAM_REL_TOL
}

/// At least one sample lies clearly outside the two-sided phase: a separation is observed, not
/// placed on the curve's last sample.
fn separation_observed(theta: &Theta, xs: &[f64]) -> bool {
    let bm = -theta[2] / theta[0];
    let bp = theta[2] / theta[1];
    let margin = SEPARATION_REL_TOL * (bp - bm);
    xs.iter().any(|&x| x < bm - margin || x > bp + margin)
}

/// The phase assignment `θ` itself implies: `(a, b)` = (points left of `−Q/K₁`, points up to
/// `Q/K₂`).
fn implied_assignment(theta: &Theta, xs: &[f64], tol: f64) -> (usize, usize) {
    let bm = -theta[2] / theta[0];
    let bp = theta[2] / theta[1];
    let a = xs.iter().filter(|&&x| x < bm - tol).count();
    let b = xs.iter().filter(|&&x| x <= bp + tol).count();
    (a, b.max(a))
}

/// The thesis' precompression series model (eq. 7.2–7.3), exact piecewise least squares.
pub fn fit_precompression(curve: &[SpringPoint]) -> Result<PrecompressionFit, FitError> {
    let p = prepare(curve, "precompression", MIN_POINTS_PRECOMPRESSION)?;
    check_flat(&p)?;
    check_two_sided(&p)?;
    // A straight line through the secured state never separates: k₁ and k₂ cannot be told apart.
    let line = fit_linear_elasto_gap(curve)?;
    if line.rms_residual_n <= STRAIGHT_REL_TOL * p.f_scale {
        return Err(FitError::NoSeparation {
            x_min_m: p.x[0],
            x_max_m: p.x[p.x.len() - 1],
        });
    }
    let xs: Vec<f64> = p.x.iter().map(|x| x / p.x_scale).collect();
    let ys: Vec<f64> = p.f.iter().map(|f| f / p.f_scale).collect();
    let n = xs.len();
    let pre = Prefix::new(&xs, &ys);
    let yy_total = pre.yy[n];
    let tol = X_REL_TOL;

    // Every contiguous assignment with at least two two-sided points.
    let mut best: Option<(Theta, f64)> = None;
    let mut positive_candidates: Vec<Theta> = Vec::new();
    // −Q/K₁ < 0 < Q/K₂: no point at x ≥ 0 is left one-sided, none at x ≤ 0 right one-sided.
    let a_max = xs.iter().filter(|&&x| x < -tol).count();
    let b_min = xs.iter().filter(|&&x| x <= tol).count();
    for a in 0..=a_max.min(n - 1) {
        for b in (a + 2).max(b_min)..=n {
            let Some((theta, sse)) = solve_assignment(&pre, yy_total, a, b, n) else {
                continue;
            };
            if !positive(&theta) || !separation_observed(&theta, &xs) {
                continue;
            }
            let bm = -theta[2] / theta[0];
            let bp = theta[2] / theta[1];
            let consistent = (a == 0 || xs[a - 1] <= bm + tol)
                && xs[a] >= bm - tol
                && xs[b - 1] <= bp + tol
                && (b == n || xs[b] >= bp - tol);
            if consistent {
                if best.as_ref().is_none_or(|(_, s)| sse < *s) {
                    best = Some((theta, sse));
                }
            } else {
                positive_candidates.push(theta);
            }
        }
    }
    // No assignment agrees with its own breakpoints (the optimum sits on a sample, or noise):
    // take the candidate with the smallest true residual.
    if best.is_none() {
        for theta in positive_candidates {
            let sse = true_sse(&theta, &xs, &ys);
            if best.as_ref().is_none_or(|(_, s)| sse < *s) {
                best = Some((theta, sse));
            }
        }
    }
    let Some((mut theta, _)) = best else {
        return Err(FitError::NoTwoSidedPhase {
            reason: "no stiffer phase around x = 0 with a separation on either side fits the \
                     curve with positive k1, k2 and preload"
                .to_string(),
        });
    };
    // Reassign and resolve: settles breakpoints that sit on a sample.
    let mut sse = true_sse(&theta, &xs, &ys);
    for _ in 0..32 {
        let (a, b) = implied_assignment(&theta, &xs, tol);
        let Some((next, _)) = solve_assignment(&pre, yy_total, a, b, n) else {
            break;
        };
        if !positive(&next) || !separation_observed(&next, &xs) {
            break;
        }
        let next_sse = true_sse(&next, &xs, &ys);
        if next_sse >= sse {
            break;
        }
        theta = next;
        sse = next_sse;
    }
    let k1 = theta[0] * p.f_scale / p.x_scale;
    let k2 = theta[1] * p.f_scale / p.x_scale;
    let preload = theta[2] * p.f_scale;
    let model = PrecompressionFit::from_params(k1, k2, preload, 0.0);
    let rms_residual_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| model.force_n(x) - f));
    Ok(PrecompressionFit {
        rms_residual_n,
        ..model
    })
}

/// Power law `F = −s k δⁿ`, `δ = s (x − x₀)`, on the points of `curve` with
/// `s (x − branch_from_m) ≥ 0` (the one-sided branch on `side`).
pub fn fit_power_law(
    curve: &[SpringPoint],
    side: Side,
    branch_from_m: f64,
) -> Result<PowerLawFit, FitError> {
    let p = prepare(curve, "power law", MIN_POINTS_POWER_LAW)?;
    if !branch_from_m.is_finite() {
        return Err(FitError::PowerLawBranch {
            side,
            reason: format!("branch start {branch_from_m} m is not finite"),
        });
    }
    let s = side.sign();
    let tol_x = X_REL_TOL * p.x_scale;
    let mut branch: Vec<(f64, f64)> =
        p.x.iter()
            .zip(&p.f)
            .filter(|(&x, _)| s * (x - branch_from_m) >= -tol_x)
            .map(|(&x, &f)| (x, -s * f))
            .collect();
    // Nearest the secured state first.
    branch.sort_by(|a, b| (s * a.0).total_cmp(&(s * b.0)));
    let bx: Vec<f64> = branch.iter().map(|b| b.0).collect();
    let mut sorted_bx = bx.clone();
    sorted_bx.sort_by(f64::total_cmp);
    let distinct = count_distinct(&sorted_bx, p.x_scale);
    if distinct < MIN_POINTS_POWER_LAW {
        return Err(FitError::PowerLawBranch {
            side,
            reason: format!(
                "{distinct} distinct displacements beyond {branch_from_m} m; the fit needs \
                 {MIN_POINTS_POWER_LAW}: carry the sweep further past separation"
            ),
        });
    }
    if let Some(&(x, y)) = branch.iter().find(|b| b.1 <= 0.0) {
        return Err(FitError::PowerLawBranch {
            side,
            reason: format!(
                "at x = {x} m the force is {} N, which does not push the limb back: a \
                 compression branch restores at every point",
                -s * y
            ),
        });
    }
    let x_near = bx[0];
    let span = s * (bx[bx.len() - 1] - x_near);
    let y_scale = branch.iter().fold(0.0_f64, |m, b| m.max(b.1));
    // Scaled: d = s (x − x_near)/span ∈ [0, 1], δ' = d + e^u, y' = y / y_scale = K δ'^n.
    let d: Vec<f64> = bx.iter().map(|&x| s * (x - x_near) / span).collect();
    let y: Vec<f64> = branch.iter().map(|b| b.1 / y_scale).collect();

    let sse_of = |ln_k: f64, n: f64, u: f64| -> f64 {
        let e = u.exp();
        d.iter()
            .zip(&y)
            .map(|(&di, &yi)| (yi - (ln_k + n * (di + e).ln()).exp()).powi(2))
            .sum()
    };
    // Start: log-space least squares over a geometric grid of contact origins.
    let mut start: Option<([f64; 3], f64)> = None;
    let grid = 60;
    for g in 0..=grid {
        let u = (1e-4_f64).ln() + (1e4_f64 / 1e-4).ln() * g as f64 / grid as f64;
        let e = u.exp();
        let (mut sl, mut sy, mut sll, mut sly) = (0.0, 0.0, 0.0, 0.0);
        for (&di, &yi) in d.iter().zip(&y) {
            let l = (di + e).ln();
            let ly = yi.ln();
            sl += l;
            sy += ly;
            sll += l * l;
            sly += l * ly;
        }
        let m = d.len() as f64;
        let den = m * sll - sl * sl;
        if den.is_nan() || den.abs() < f64::MIN_POSITIVE {
            continue;
        }
        let n_exp = (m * sly - sl * sy) / den;
        let ln_k = (sy - n_exp * sl) / m;
        let sse = sse_of(ln_k, n_exp, u);
        if sse.is_finite() && start.as_ref().is_none_or(|(_, b)| sse < *b) {
            start = Some(([ln_k, n_exp, u], sse));
        }
    }
    let Some((mut params, mut sse)) = start else {
        return Err(FitError::PowerLawBranch {
            side,
            reason: "no contact origin gives a finite log-space fit".to_string(),
        });
    };
    // Levenberg–Marquardt on (ln K, n, u).
    let mut lambda = 1e-3;
    for _ in 0..500 {
        let [ln_k, n_exp, u] = params;
        let e = u.exp();
        let mut jtj = Matrix3::zeros();
        let mut jtr = Vector3::zeros();
        for (&di, &yi) in d.iter().zip(&y) {
            let delta = di + e;
            let model = (ln_k + n_exp * delta.ln()).exp();
            let r = model - yi;
            let j = Vector3::new(model, model * delta.ln(), model * n_exp * e / delta);
            jtj += j * j.transpose();
            jtr += j * r;
        }
        let mut improved = false;
        for _ in 0..20 {
            let mut damped = jtj;
            for i in 0..3 {
                damped[(i, i)] += lambda * jtj[(i, i)].max(1e-300);
            }
            let Some(chol) = damped.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let step = chol.solve(&(-jtr));
            let trial = [
                ln_k + step[0],
                n_exp + step[1],
                (u + step[2]).clamp(-40.0, 20.0),
            ];
            let trial_sse = sse_of(trial[0], trial[1], trial[2]);
            if trial_sse.is_finite() && trial_sse < sse {
                let gain = sse - trial_sse;
                params = trial;
                sse = trial_sse;
                lambda = (lambda / 3.0).max(1e-12);
                improved = gain > 1e-16 * sse.max(1e-300) && step.norm() > 1e-14;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    let [ln_k, n_exp, u] = params;
    let k = y_scale * ln_k.exp() / span.powf(n_exp);
    let contact_origin_m = x_near - s * u.exp() * span;
    if !(k.is_finite()
        && k > 0.0
        && n_exp.is_finite()
        && n_exp > 0.0
        && contact_origin_m.is_finite())
    {
        return Err(FitError::PowerLawBranch {
            side,
            reason: format!(
                "the fit ran to k = {k} N/m^n, n = {n_exp}, x0 = {contact_origin_m} m: the branch \
                 is not a power law of the acting side's indentation"
            ),
        });
    }
    let fit = PowerLawFit {
        side,
        k_n_per_m_pow_n: k,
        n: n_exp,
        contact_origin_m,
        branch_from_m,
        branch_points: branch.len(),
        rms_residual_n: 0.0,
        rms_residual_curve_n: 0.0,
    };
    let rms_residual_n = rms(branch.iter().map(|&(x, yv)| fit.force_n(x) + s * yv));
    let rms_residual_curve_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| fit.force_n(x) - f));
    Ok(PowerLawFit {
        rms_residual_n,
        rms_residual_curve_n,
        ..fit
    })
}

/// The rigid (perfectly coupled) model under a segment load `load_n` along +x, against the curve
/// and the fitted precompression model.
pub fn perfectly_coupled(
    curve: &[SpringPoint],
    precompression: &PrecompressionFit,
    load_n: f64,
) -> Result<PerfectlyCoupled, FitError> {
    if !load_n.is_finite() {
        return Err(FitError::InvalidLoad { load_n });
    }
    let p = prepare(curve, "perfectly coupled", MIN_POINTS_LINEAR)?;
    let x_model = precompression.displacement_m(load_n);
    let [f1, f2] = precompression.side_forces_n(x_model);
    let (loaded, unloaded) = if load_n >= 0.0 { (f1, f2) } else { (f2, f1) };
    Ok(PerfectlyCoupled {
        load_n,
        interaction_force_n: load_n,
        displacement_m: 0.0,
        loaded_side_force_n: load_n.abs(),
        unloaded_side_force_n: 0.0,
        curve_displacement_m: balance_on_curve(&p, load_n),
        precompression_displacement_m: x_model,
        precompression_loaded_side_force_n: loaded,
        precompression_unloaded_side_force_n: unloaded,
        missed_preload_n: precompression.preload_n,
        missed_peak_force_n: loaded - load_n.abs(),
    })
}

/// First displacement outward from the secured state, in the load's direction, where
/// `F(x) + L = 0`, by linear interpolation between samples.
fn balance_on_curve(p: &Prepared, load_n: f64) -> Option<f64> {
    let g: Vec<f64> = p.f.iter().map(|f| f + load_n).collect();
    let n = p.x.len();
    // Start at the sample nearest x = 0.
    let i0 = (0..n).min_by(|&i, &j| p.x[i].abs().total_cmp(&p.x[j].abs()))?;
    if g[i0] == 0.0 {
        return Some(p.x[i0]);
    }
    let step = |i: usize| -> Option<usize> {
        if load_n >= 0.0 {
            (i + 1 < n).then_some(i + 1)
        } else {
            i.checked_sub(1)
        }
    };
    let mut i = i0;
    while let Some(j) = step(i) {
        if g[i] == 0.0 {
            return Some(p.x[i]);
        }
        if g[i].signum() != g[j].signum() {
            let t = g[i] / (g[i] - g[j]);
            return Some(p.x[i] + t * (p.x[j] - p.x[i]));
        }
        i = j;
    }
    (g[i] == 0.0).then_some(p.x[i])
}

/// Every baseline model: linear elasto-gap, precompression, and the power law on each one-sided
/// branch beyond the precompression model's separations that has enough points.
pub fn fit_all(curve: &[SpringPoint]) -> Result<SpringModels, FitError> {
    let precompression = fit_precompression(curve)?;
    let linear_elasto_gap = fit_linear_elasto_gap(curve)?;
    let power_law_positive =
        fit_power_law(curve, Side::Positive, precompression.separation_positive_m).ok();
    let power_law_negative =
        fit_power_law(curve, Side::Negative, precompression.separation_negative_m).ok();
    Ok(SpringModels {
        points: curve.len(),
        linear_elasto_gap,
        precompression,
        power_law_positive,
        power_law_negative,
    })
}
