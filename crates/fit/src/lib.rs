//! Baseline interface models fitted to one axis of a spring curve (thesis ch. 6–7), so a
//! multibody-simulator user can pick one and see what each one misses.
//!
//! This crate knows force–displacement points (and displacement–velocity–force series) and
//! nothing else: not the limb, the cuff, the strap or a file. `cuff-strap` hands it the spring
//! curves it swept and keeps the fits in its solution, so the physics is finished before
//! anything is formatted. In the layering it sits on `cuff-foundation` (for [`SolveStatus`]
//! alone) and under `cuff-strap`; it reads no files and never prints.
//!
//! ## Entry points
//! * [`fit_all`]: every baseline model of one axis' [`SpringPoint`] curve, as [`SpringModels`]
//!   ([`fit_linear_elasto_gap`], [`fit_precompression`], [`fit_power_law`] one by one), and
//!   [`perfectly_coupled`] for the rigid model under a load.
//! * [`fit_damped`]: the laws with damping of a [`DampedSample`] series, as [`DampedModels`].
//! * [`export`]: those laws as OpenSim forces, MuJoCo parameters and a JSON/CSV table.
//! * [`FitError`]: the crate's one error.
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
//!
//! ## Laws with damping, and their exports
//! [`damped`] fits the thesis' ch. 7 laws *with damping* to a time series of one axis
//! ([`DampedSample`]s `(t, x, v, F)` from a gait sequence): the linear spring–damper
//! `F = −k x − b v` (eq. 7.1), the precompression spring–damper (eq. 7.2–7.3 plus `−b v`) and
//! Hunt–Crossley per side `F_s = −s k δⁿ (1 + λ δ̇)`; [`fit_damped`] returns all three with their
//! RMS error, R² and NRMSE. [`export`] writes them as text for multibody users: OpenSim forces
//! ([`export::opensim`]), MuJoCo joint and contact parameters with the mapping documented
//! ([`export::mujoco`]), and a JSON/CSV table ([`export::table`]). The equations and the
//! fitting methods are in those modules' docs.

#![warn(missing_docs, unreachable_pub)]

mod coupled;
pub mod damped;
mod error;
pub mod export;
mod linear;
mod power_law;
mod precompression;
mod prepare;

pub use coupled::{perfectly_coupled, PerfectlyCoupled};
pub use damped::{
    fit_damped, fit_hunt_crossley, fit_linear_spring_damper, fit_precompression_damper,
    DampedModel, DampedModels, DampedSample, FitQuality, HuntCrossleyFit, HuntCrossleySide,
    LinearSpringDamperFit, OffsetSpringDamperFit, PrecompressionDamperFit, UnfittedModel,
};
pub use error::FitError;
pub use linear::{fit_linear_elasto_gap, LinearElastoGapFit};
pub use power_law::{fit_power_law, PowerLawFit, LM_MAX_ITERATIONS};
pub use precompression::{fit_precompression, PrecompressionFit, REASSIGN_MAX_STEPS};

use cuff_foundation::SolveStatus;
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

/// Whether a serialised fit's status may be left out: a converged fit's JSON is as before,
/// and only a fit whose iteration budget ran out (`MaxIterations`) says so.
pub(crate) fn is_converged(s: &SolveStatus) -> bool {
    s.is_converged()
}

/// The status a fit read back without one has: converged.
pub(crate) fn converged() -> SolveStatus {
    SolveStatus::Converged
}

/// Every baseline model fitted to one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpringModels {
    /// Number of curve points fitted.
    pub points: usize,
    /// The linear elasto-gap spring.
    pub linear_elasto_gap: LinearElastoGapFit,
    /// The precompression series model.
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
