//! Conjugate gradients restricted to a set of cells, and their preconditioners, shared by the
//! cuff grid's Pasternak active set and the tangent solves of [`super::cuff_contact`].
//!
//! For `M x = b` on the cells of a mask (`x = 0` elsewhere), `M` symmetric positive definite on
//! the masked cells, and a preconditioner `T ≈ M`: the textbook preconditioned CG (Hestenes &
//! Stiefel 1952; Saad, *Iterative Methods for Sparse Linear Systems*, 2003, alg. 9.1), stopped
//! when `‖r‖/‖b‖ <` [`MASKED_CG_TOLERANCE`] or after the caller's iteration budget.

/// Relative residual `‖r‖/‖b‖` at which the masked CG solves stop.
pub(crate) const MASKED_CG_TOLERANCE: f64 = 1e-11;

/// The vectors of one masked CG solve (residual, operator image, preconditioned residual,
/// search direction), owned by a caller that solves repeatedly so that a solve allocates
/// nothing once they have grown to the grid. Every entry is written before it is read.
#[derive(Debug, Clone, Default)]
pub(crate) struct CgWorkspace {
    r: Vec<f64>,
    ap: Vec<f64>,
    z: Vec<f64>,
    d: Vec<f64>,
}

/// Conjugate gradient for `M x = b` restricted to the cells where `mask` is true (`x = 0`
/// elsewhere), `M` applied by `apply(x, out)`; Jacobi preconditioner `diag`. Starts from `x`.
/// Returns (iterations, relative residual).
pub(crate) fn masked_cg(
    apply: impl FnMut(&[f64], &mut [f64]),
    diag: &dyn Fn(usize) -> f64,
    (mask, b, x): (&[bool], &[f64], &mut [f64]),
    max_iterations: usize,
    ws: &mut CgWorkspace,
) -> (usize, f64) {
    masked_pcg(
        apply,
        |r, z| jacobi(diag, mask, r, z),
        (mask, b, x),
        max_iterations,
        ws,
    )
}

/// Jacobi preconditioner on the cells of `mask`: `z_i = r_i / M_ii`, 0 elsewhere.
pub(crate) fn jacobi(diag: &dyn Fn(usize) -> f64, mask: &[bool], r: &[f64], z: &mut [f64]) {
    for i in 0..r.len() {
        z[i] = if mask[i] {
            r[i] / diag(i).max(f64::MIN_POSITIVE)
        } else {
            0.0
        };
    }
}

/// [`masked_cg`] with any symmetric positive definite preconditioner `precond(r, z)` (`z = 0`
/// off the mask). At most `max_iterations` iterations; running out returns the last
/// iterate's relative residual, which the callers report.
pub(crate) fn masked_pcg(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    mut precond: impl FnMut(&[f64], &mut [f64]),
    (mask, b, x): (&[bool], &[f64], &mut [f64]),
    max_iterations: usize,
    ws: &mut CgWorkspace,
) -> (usize, f64) {
    let n = b.len();
    for v in [&mut ws.r, &mut ws.ap, &mut ws.z, &mut ws.d] {
        v.resize(n, 0.0);
    }
    let CgWorkspace { r, ap, z, d } = ws;
    for i in 0..n {
        if !mask[i] {
            x[i] = 0.0;
        }
    }
    apply(x, ap);
    let mut bnorm = 0.0;
    for i in 0..n {
        r[i] = if mask[i] { b[i] - ap[i] } else { 0.0 };
        if mask[i] {
            bnorm += b[i] * b[i];
        }
    }
    let bnorm = bnorm.sqrt();
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return (0, 0.0);
    }
    precond(r, z);
    d.copy_from_slice(z);
    let mut rz: f64 = r.iter().zip(z.iter()).map(|(a, b)| a * b).sum();
    let mut rel = r.iter().map(|v| v * v).sum::<f64>().sqrt() / bnorm;
    for it in 0..max_iterations {
        if rel < MASKED_CG_TOLERANCE {
            return (it, rel);
        }
        apply(d, ap);
        let dad: f64 = (0..n).filter(|&i| mask[i]).map(|i| d[i] * ap[i]).sum();
        if dad.is_nan() || dad <= 0.0 {
            return (it, rel);
        }
        let alpha = rz / dad;
        for i in 0..n {
            if mask[i] {
                x[i] += alpha * d[i];
                r[i] -= alpha * ap[i];
            }
        }
        precond(r, z);
        let rz_new: f64 = r.iter().zip(z.iter()).map(|(a, b)| a * b).sum();
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            d[i] = z[i] + beta * d[i];
        }
        rel = r.iter().map(|v| v * v).sum::<f64>().sqrt() / bnorm;
    }
    (max_iterations, rel)
}
