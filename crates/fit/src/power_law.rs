//! Hunt–Crossley-type power law on a one-sided branch (thesis §6, ref. \[173\]):
//!
//! ```text
//! |F| = k δⁿ,   δ = s (x − x₀) > 0,   F = −s k δⁿ      (s = +1 right branch, −1 left branch)
//! ```
//!
//! fitted by log-space least squares over a fixed grid of contact origins for a start, then a
//! bounded Levenberg–Marquardt on `(ln k, n, ln δ_near)` with the residual in newtons.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::prepare::{count_distinct, prepare, rms, X_REL_TOL};
use crate::{FitError, Side, SpringPoint, MIN_POINTS_POWER_LAW};
use cuff_foundation::SolveStatus;

/// `F = −s k δⁿ`, `δ = s (x − x₀)`, on one one-sided branch (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerLawFit {
    /// The branch fitted.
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
    /// Whether Levenberg–Marquardt converged or used up [`LM_MAX_ITERATIONS`]; written to JSON
    /// only when it did not converge.
    #[serde(
        default = "crate::converged",
        skip_serializing_if = "crate::is_converged"
    )]
    pub status: SolveStatus,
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

/// Contact-origin grid of the start: `e^u` (the gap from the nearest branch point to `x₀`, in
/// branch spans) runs geometrically over this range.
const ORIGIN_GRID_SPANS: [f64; 2] = [1e-4, 1e4];
/// Intervals of the contact-origin grid (61 points).
const ORIGIN_GRID_INTERVALS: usize = 60;
/// Outer Levenberg–Marquardt iterations before the fit reports [`SolveStatus::MaxIterations`].
pub const LM_MAX_ITERATIONS: usize = 500;
/// Damping increases tried per outer iteration before the fit counts as stalled (converged).
const LM_MAX_DAMPING_TRIES: usize = 20;
/// Initial Levenberg–Marquardt damping, relative to the diagonal of `JᵀJ`.
const LM_INITIAL_DAMPING: f64 = 1e-3;
/// Smallest damping kept after a successful step.
const LM_MIN_DAMPING: f64 = 1e-12;
/// Damping divisor after a successful step.
const LM_DAMPING_DECREASE: f64 = 3.0;
/// Damping factor after a failed step.
const LM_DAMPING_INCREASE: f64 = 4.0;
/// Damping factor when the damped normal matrix is not positive definite.
const LM_DAMPING_INCREASE_SINGULAR: f64 = 10.0;
/// Floor of a diagonal entry of `JᵀJ` in the damping (keeps a zero column damped).
const LM_DIAGONAL_FLOOR: f64 = 1e-300;
/// Floor of the SSE the relative gain is measured against (a perfect fit has SSE 0).
const LM_SSE_FLOOR: f64 = 1e-300;
/// Relative SSE gain below which a step counts as no progress.
const LM_GAIN_REL_TOL: f64 = 1e-16;
/// Step length (in the scaled parameters) below which a step counts as no progress.
const LM_STEP_TOL: f64 = 1e-14;
/// Bounds on `u = ln(gap / span)` during the iteration (`e^u` from 4·10⁻¹⁸ to 5·10⁸ spans).
const LM_U_BOUNDS: [f64; 2] = [-40.0, 20.0];

/// The scaled branch: `d = s (x − x_near)/span ∈ [0, 1]`, `y' = y / y_scale`; the model is
/// `y' = K (d + e^u)^n` with parameters `(ln K, n, u)`.
struct ScaledBranch {
    d: Vec<f64>,
    y: Vec<f64>,
}

impl ScaledBranch {
    fn sse(&self, [ln_k, n, u]: [f64; 3]) -> f64 {
        let e = u.exp();
        self.d
            .iter()
            .zip(&self.y)
            .map(|(&di, &yi)| (yi - (ln_k + n * (di + e).ln()).exp()).powi(2))
            .sum()
    }

    /// Log-space least squares over a geometric grid of contact origins: the start with the
    /// smallest true SSE, `None` when no grid point gives a finite fit.
    fn grid_start(&self) -> Option<([f64; 3], f64)> {
        let mut start: Option<([f64; 3], f64)> = None;
        let [lo, hi] = ORIGIN_GRID_SPANS;
        let grid = ORIGIN_GRID_INTERVALS;
        for g in 0..=grid {
            let u = lo.ln() + (hi / lo).ln() * g as f64 / grid as f64;
            let e = u.exp();
            let (mut sl, mut sy, mut sll, mut sly) = (0.0, 0.0, 0.0, 0.0);
            for (&di, &yi) in self.d.iter().zip(&self.y) {
                let l = (di + e).ln();
                let ly = yi.ln();
                sl += l;
                sy += ly;
                sll += l * l;
                sly += l * ly;
            }
            let m = self.d.len() as f64;
            let den = m * sll - sl * sl;
            if den.is_nan() || den.abs() < f64::MIN_POSITIVE {
                continue;
            }
            let n_exp = (m * sly - sl * sy) / den;
            let ln_k = (sy - n_exp * sl) / m;
            let sse = self.sse([ln_k, n_exp, u]);
            if sse.is_finite() && start.as_ref().is_none_or(|(_, b)| sse < *b) {
                start = Some(([ln_k, n_exp, u], sse));
            }
        }
        start
    }

    /// Levenberg–Marquardt on `(ln K, n, u)` from `params`, at most [`LM_MAX_ITERATIONS`] outer
    /// iterations of at most [`LM_MAX_DAMPING_TRIES`] damping tries each.
    fn levenberg_marquardt(&self, mut params: [f64; 3], mut sse: f64) -> ([f64; 3], SolveStatus) {
        let mut lambda = LM_INITIAL_DAMPING;
        for _ in 0..LM_MAX_ITERATIONS {
            let [ln_k, n_exp, u] = params;
            let e = u.exp();
            let mut jtj = Matrix3::zeros();
            let mut jtr = Vector3::zeros();
            for (&di, &yi) in self.d.iter().zip(&self.y) {
                let delta = di + e;
                let model = (ln_k + n_exp * delta.ln()).exp();
                let r = model - yi;
                let j = Vector3::new(model, model * delta.ln(), model * n_exp * e / delta);
                jtj += j * j.transpose();
                jtr += j * r;
            }
            let mut improved = false;
            for _ in 0..LM_MAX_DAMPING_TRIES {
                let mut damped = jtj;
                for i in 0..3 {
                    damped[(i, i)] += lambda * jtj[(i, i)].max(LM_DIAGONAL_FLOOR);
                }
                let Some(chol) = damped.cholesky() else {
                    lambda *= LM_DAMPING_INCREASE_SINGULAR;
                    continue;
                };
                let step = chol.solve(&(-jtr));
                let trial = [
                    ln_k + step[0],
                    n_exp + step[1],
                    (u + step[2]).clamp(LM_U_BOUNDS[0], LM_U_BOUNDS[1]),
                ];
                let trial_sse = self.sse(trial);
                if trial_sse.is_finite() && trial_sse < sse {
                    let gain = sse - trial_sse;
                    params = trial;
                    sse = trial_sse;
                    lambda = (lambda / LM_DAMPING_DECREASE).max(LM_MIN_DAMPING);
                    improved =
                        gain > LM_GAIN_REL_TOL * sse.max(LM_SSE_FLOOR) && step.norm() > LM_STEP_TOL;
                    break;
                }
                lambda *= LM_DAMPING_INCREASE;
            }
            if !improved {
                return (params, SolveStatus::Converged);
            }
        }
        (params, SolveStatus::MaxIterations)
    }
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
    // `bx` holds at least MIN_POINTS_POWER_LAW distinct points (checked above): the indexing is
    // in bounds and `span` > 0.
    let d: Vec<f64> = bx.iter().map(|&x| s * (x - x_near) / span).collect();
    let y: Vec<f64> = branch.iter().map(|b| b.1 / y_scale).collect();

    let scaled = ScaledBranch { d, y };
    let Some((params, sse)) = scaled.grid_start() else {
        return Err(FitError::PowerLawBranch {
            side,
            reason: "no contact origin gives a finite log-space fit".to_string(),
        });
    };
    let (params, status) = scaled.levenberg_marquardt(params, sse);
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
        status,
    };
    let rms_residual_n = rms(branch.iter().map(|&(x, yv)| fit.force_n(x) + s * yv));
    let rms_residual_curve_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| fit.force_n(x) - f));
    Ok(PowerLawFit {
        rms_residual_n,
        rms_residual_curve_n,
        ..fit
    })
}
