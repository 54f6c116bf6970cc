//! Precompression series model (thesis eq. 7.2–7.3): two opposing preloaded linear springs,
//!
//! ```text
//! F(x) = −k₁ (x_static1 + x)⁺ + k₂ (x_static2 − x)⁺,   P = k₁ x_static1 = k₂ x_static2
//! ```
//!
//! fitted exactly by least squares over every contiguous phase assignment (left one-sided,
//! two-sided, right one-sided), then a bounded number of reassign-and-resolve steps (see the
//! crate docs).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::linear::fit_linear_elasto_gap;
use crate::prepare::{
    check_flat, check_two_sided, prepare, rms, PARAM_REL_TOL, RANK_REL_TOL, SEPARATION_REL_TOL,
    STRAIGHT_REL_TOL, X_REL_TOL,
};
use crate::{FitError, SpringPoint, MIN_POINTS_PRECOMPRESSION};
use cuff_foundation::SolveStatus;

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
    /// Whether the reassign steps settled or used up [`REASSIGN_MAX_STEPS`]; written to JSON
    /// only when they did not settle.
    #[serde(
        default = "crate::converged",
        skip_serializing_if = "crate::is_converged"
    )]
    pub status: SolveStatus,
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
            status: SolveStatus::Converged,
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

    /// Callers pass `a ≤ b ≤ n`; the prefix vectors hold n + 1 entries.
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

/// Reassign-and-resolve steps after the exhaustive search before the fit reports
/// [`SolveStatus::MaxIterations`] (each step strictly lowers the SSE over finitely many
/// assignments, so it ends on its own; the budget only bounds the time).
pub const REASSIGN_MAX_STEPS: usize = 32;

/// The curve in scaled variables with its prefix sums.
struct Scaled<'a> {
    xs: &'a [f64],
    ys: &'a [f64],
    pre: Prefix,
    yy_total: f64,
}

impl Scaled<'_> {
    /// Every contiguous assignment with at least two two-sided points, solved; the consistent
    /// one with the smallest SSE, else the candidate with the smallest true SSE.
    fn best_assignment(&self) -> Option<Theta> {
        let (xs, ys, tol) = (self.xs, self.ys, X_REL_TOL);
        let n = xs.len();
        let mut best: Option<(Theta, f64)> = None;
        let mut positive_candidates: Vec<Theta> = Vec::new();
        // −Q/K₁ < 0 < Q/K₂: no point at x ≥ 0 is left one-sided, none at x ≤ 0 right one-sided.
        let a_max = xs.iter().filter(|&&x| x < -tol).count();
        let b_min = xs.iter().filter(|&&x| x <= tol).count();
        // n ≥ MIN_POINTS_PRECOMPRESSION (checked by `prepare`), so `n − 1` does not wrap; within
        // the loops a < n and 2 ≤ a + 2 ≤ b ≤ n, so `xs[a]`, `xs[b − 1]` are in bounds.
        for a in 0..=a_max.min(n - 1) {
            for b in (a + 2).max(b_min)..=n {
                let Some((theta, sse)) = solve_assignment(&self.pre, self.yy_total, a, b, n) else {
                    continue;
                };
                if !positive(&theta) || !separation_observed(&theta, xs) {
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
        // No assignment agrees with its own breakpoints (the optimum sits on a sample, or
        // noise): take the candidate with the smallest true residual.
        if best.is_none() {
            for theta in positive_candidates {
                let sse = true_sse(&theta, xs, ys);
                if best.as_ref().is_none_or(|(_, s)| sse < *s) {
                    best = Some((theta, sse));
                }
            }
        }
        best.map(|(theta, _)| theta)
    }

    /// Reassign and resolve: settles breakpoints that sit on a sample. At most
    /// [`REASSIGN_MAX_STEPS`] steps.
    fn reassign(&self, mut theta: Theta) -> (Theta, SolveStatus) {
        let (xs, ys) = (self.xs, self.ys);
        let n = xs.len();
        let mut sse = true_sse(&theta, xs, ys);
        for _ in 0..REASSIGN_MAX_STEPS {
            let (a, b) = implied_assignment(&theta, xs, X_REL_TOL);
            let Some((next, _)) = solve_assignment(&self.pre, self.yy_total, a, b, n) else {
                return (theta, SolveStatus::Converged);
            };
            if !positive(&next) || !separation_observed(&next, xs) {
                return (theta, SolveStatus::Converged);
            }
            let next_sse = true_sse(&next, xs, ys);
            if next_sse >= sse {
                return (theta, SolveStatus::Converged);
            }
            theta = next;
            sse = next_sse;
        }
        (theta, SolveStatus::MaxIterations)
    }
}

/// The thesis' precompression series model (eq. 7.2–7.3), exact piecewise least squares.
pub fn fit_precompression(curve: &[SpringPoint]) -> Result<PrecompressionFit, FitError> {
    let p = prepare(curve, "precompression", MIN_POINTS_PRECOMPRESSION)?;
    check_flat(&p)?;
    check_two_sided(&p)?;
    // A straight line through the secured state never separates: k₁ and k₂ cannot be told apart.
    let line = fit_linear_elasto_gap(curve)?;
    if line.rms_residual_n <= STRAIGHT_REL_TOL * p.f_scale {
        // `prepare` guarantees at least MIN_POINTS_PRECOMPRESSION points: both ends exist.
        return Err(FitError::NoSeparation {
            x_min_m: p.x[0],
            x_max_m: p.x[p.x.len() - 1],
        });
    }
    let xs: Vec<f64> = p.x.iter().map(|x| x / p.x_scale).collect();
    let ys: Vec<f64> = p.f.iter().map(|f| f / p.f_scale).collect();
    let pre = Prefix::new(&xs, &ys);
    let yy_total = pre.yy[xs.len()];
    let scaled = Scaled {
        xs: &xs,
        ys: &ys,
        pre,
        yy_total,
    };
    let Some(theta) = scaled.best_assignment() else {
        return Err(FitError::NoTwoSidedPhase {
            reason: "no stiffer phase around x = 0 with a separation on either side fits the \
                     curve with positive k1, k2 and preload"
                .to_string(),
        });
    };
    let (theta, status) = scaled.reassign(theta);
    let k1 = theta[0] * p.f_scale / p.x_scale;
    let k2 = theta[1] * p.f_scale / p.x_scale;
    let preload = theta[2] * p.f_scale;
    let model = PrecompressionFit::from_params(k1, k2, preload, 0.0);
    let rms_residual_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| model.force_n(x) - f));
    Ok(PrecompressionFit {
        rms_residual_n,
        status,
        ..model
    })
}
