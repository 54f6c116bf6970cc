//! Point preparation shared by every model: the curve checked finite, sorted by displacement,
//! its scales, and the checks a model needs (enough distinct points, a force that varies, both
//! sides of the secured state pushed back); and the tolerances these and the fits use.

use crate::{FitError, SpringPoint};

/// Relative spread (of the largest |F|) below which the force counts as constant.
pub(crate) const FLAT_REL_TOL: f64 = 1e-12;
/// Relative force (of the largest |F|) a point next to x = 0 must restore with to count as pushed.
pub(crate) const RESTORING_REL_TOL: f64 = 1e-9;
/// Relative distance (of the displacement scale) within which two displacements are one, and a
/// breakpoint counts as on its phase boundary.
pub(crate) const X_REL_TOL: f64 = 1e-9;
/// Smallest eigenvalue ratio of a scaled normal matrix that still counts as full rank.
pub(crate) const RANK_REL_TOL: f64 = 1e-10;
/// Smallest relative size of a fitted spring or preload (see `positive`).
pub(crate) const PARAM_REL_TOL: f64 = 1e-9;
/// Relative distance (of the two-sided phase's width) a sample must lie beyond a breakpoint to
/// show that the side has separated.
pub(crate) const SEPARATION_REL_TOL: f64 = 1e-6;
/// Relative RMS (of the largest |F|) under which a straight line counts as the whole curve.
pub(crate) const STRAIGHT_REL_TOL: f64 = 1e-6;

/// The curve sorted by displacement, with its scales.
pub(crate) struct Prepared {
    pub(crate) x: Vec<f64>,
    pub(crate) f: Vec<f64>,
    pub(crate) x_scale: f64,
    pub(crate) f_scale: f64,
}

pub(crate) fn prepare(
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
pub(crate) fn count_distinct(sorted: &[f64], scale: f64) -> usize {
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

pub(crate) fn check_flat(p: &Prepared) -> Result<(), FitError> {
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
///
/// `p` comes from [`prepare`], which refuses curves with fewer distinct displacements than the
/// model needs (≥ 2): `p.x` is never empty, so its first and last elements exist.
pub(crate) fn check_two_sided(p: &Prepared) -> Result<(), FitError> {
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

pub(crate) fn rms(residuals: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = residuals.fold((0.0, 0usize), |(s, n), r| (s + r * r, n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}
