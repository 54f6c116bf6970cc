//! The Pasternak QP on the cuff grid, `min ½ wᵀ H w` subject to `w_i ≥ δ_i`
//! ([`super::grid`]): a primal–dual active-set iteration warm-started from the previous
//! contact set, with Clarabel's interior point as the fallback (its answer polished by the same
//! iteration). The multipliers are the cell forces, `p_i = λ_i / A_i`. Units: SI.

use super::grid::PasternakGrid;
use super::lower_bounded_qp;
use crate::ladder::cg::{masked_pcg, CgWorkspace};
use crate::FoundationError;
use crate::SolveStatus;

/// Active-set passes of the Pasternak polishing.
const MAX_POLISH_PASSES: usize = 20;
/// Relative slack accepted when checking the polished Pasternak solution.
const POLISH_SLACK: f64 = 1e-9;

/// The vectors of the active-set iteration, owned by the cuff contact so that a warm-started
/// solve allocates nothing once they have grown to the grid. `active`, `w` and `hw` hold the
/// answer of the last [`pasternak_active_set`]: the contact set, `w` and `λ = H w`.
#[derive(Debug, Clone, Default)]
pub(crate) struct ActiveSetWorkspace {
    active: Vec<bool>,
    free: Vec<bool>,
    w: Vec<f64>,
    hw: Vec<f64>,
    w_start: Vec<f64>,
    rhs: Vec<f64>,
    w_f: Vec<f64>,
    cg: CgWorkspace,
    line: Vec<f64>,
}

impl ActiveSetWorkspace {
    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.w,
            &mut self.hw,
            &mut self.w_start,
            &mut self.rhs,
            &mut self.w_f,
        ] {
            v.resize(n, 0.0);
        }
        self.active.resize(n, false);
        self.free.resize(n, false);
    }
}

/// How an active-set iteration that settled got there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Settled {
    /// CG iterations over all passes.
    cg_iterations: usize,
    /// The last pass's CG ran out of its budget; its relative residual.
    cg_exhausted: Option<f64>,
}

/// Primal–dual active-set iteration for the Pasternak QP from the contact set in `ws.active`:
/// per pass, `w_A = δ_A` and `H_FF w_F = −H_FA δ_A` (line-preconditioned CG, started from `w0`
/// on the free cells, at most `100 n` iterations), `λ = H w`; cells with `λ_i < 0` leave the
/// set, free cells with `w_i < δ_i` join it. `H` is an M-matrix, for which this iteration
/// converges in finitely many passes (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13 (2003)
/// 865). Once no cell changes, `w`, `λ` and the set are in `ws`; `None` after
/// [`MAX_POLISH_PASSES`].
fn pasternak_active_set(
    grid: &PasternakGrid,
    (overlap, areas): (&[f64], &[f64]),
    slacks: (f64, f64),
    w0: &[f64],
    ws: &mut ActiveSetWorkspace,
) -> Option<Settled> {
    let n = overlap.len();
    let (slack, f_slack) = slacks;
    ws.resize(n);
    let budget = 100 * n.max(10);
    let ActiveSetWorkspace {
        active,
        free,
        w,
        hw,
        w_start,
        rhs,
        w_f,
        cg,
        line,
    } = ws;
    let mut cg_iterations = 0;
    w_start.copy_from_slice(w0); // each pass starts its CG from the last pass's deflection
    for _ in 0..MAX_POLISH_PASSES {
        for i in 0..n {
            free[i] = !active[i];
            w[i] = if active[i] { overlap[i] } else { 0.0 };
        }
        grid.apply(areas, w, hw);
        for i in 0..n {
            rhs[i] = if free[i] { -hw[i] } else { 0.0 };
            w_f[i] = if free[i] { w_start[i] } else { 0.0 };
        }
        let (its, rel) = masked_pcg(
            |x, y| grid.apply(areas, x, y),
            |r, z| grid.line_precondition(areas, (free, r, z), line),
            (free, rhs, w_f),
            budget,
            cg,
        );
        cg_iterations += its;
        for i in 0..n {
            if free[i] {
                w[i] = w_f[i];
            }
        }
        w_start.copy_from_slice(w);
        grid.apply(areas, w, hw);
        let mut changed = false;
        for i in 0..n {
            if active[i] && hw[i] < -f_slack {
                active[i] = false;
                changed = true;
            } else if !active[i] && overlap[i] > 0.0 && w[i] < overlap[i] - slack {
                active[i] = true;
                changed = true;
            }
        }
        if !changed {
            return Some(Settled {
                cg_iterations,
                cg_exhausted: (its >= budget).then_some(rel),
            });
        }
    }
    None
}

/// Pressures and complementarity residual (relative to the largest overlap) of an active-set
/// solution.
fn active_set_pressures(
    overlap: &[f64],
    areas: &[f64],
    d_max: f64,
    (w, hw, active): (&[f64], &[f64], &[bool]),
    pressures: &mut [f64],
) -> f64 {
    let mut residual: f64 = 0.0;
    for i in 0..overlap.len() {
        pressures[i] = if active[i] {
            hw[i].max(0.0) / areas[i]
        } else {
            0.0
        };
        let r = if active[i] {
            (w[i] - overlap[i]).abs()
        } else {
            (overlap[i] - w[i]).max(0.0)
        };
        residual = residual.max(r);
    }
    residual / d_max
}

/// The Pasternak QP on the grid (module docs). The active-set iteration runs first, from the
/// contact set of the previous solve (`previous` pressures; the pose Newton's next solve differs
/// by a few cells) or else from `δ > 0`: O(N) per pass, so the cost grows like the CG's. Only if
/// it does not settle does Clarabel's interior point solve it, followed by the same iteration
/// from its answer (polishing). Returns (status, iterations, residual) and writes the pressures.
pub(crate) fn pasternak_solve(
    grid: &PasternakGrid,
    (overlap, areas, d_max): (&[f64], &[f64], f64),
    previous: &[f64],
    deflection: &mut [f64],
    pressures: &mut [f64],
    ws: &mut ActiveSetWorkspace,
) -> Result<(SolveStatus, usize, f64), FoundationError> {
    let n = overlap.len();
    let slack = POLISH_SLACK * d_max;
    // the force scale of the slack on λ: the stiffest cell fully compressed
    let f_scale = (0..n)
        .map(|i| grid.diag(areas, i) * overlap[i].max(0.0))
        .fold(0.0, f64::max);
    let warm = previous
        .iter()
        .zip(overlap)
        .any(|(p, d)| *p > 0.0 && *d > 0.0);
    ws.resize(n);
    for i in 0..n {
        ws.active[i] = overlap[i] > 0.0 && (!warm || previous[i] > 0.0);
    }
    let settled = pasternak_active_set(
        grid,
        (overlap, areas),
        (slack, POLISH_SLACK * f_scale.max(f64::MIN_POSITIVE)),
        deflection,
        ws,
    );
    if let Some(end) = settled {
        if ws.active.iter().any(|&a| a) {
            let residual = active_set_pressures(
                overlap,
                areas,
                d_max,
                (&ws.w, &ws.hw, &ws.active),
                pressures,
            );
            deflection.copy_from_slice(&ws.w);
            return Ok(match end.cg_exhausted {
                None => (SolveStatus::Converged, end.cg_iterations, residual),
                Some(rel) => (
                    SolveStatus::MaxIterations,
                    end.cg_iterations,
                    residual.max(rel),
                ),
            });
        }
    }
    deflection.iter_mut().for_each(|v| *v = 0.0);
    pasternak_interior_point(grid, (overlap, areas, d_max), pressures, ws)
}

/// The fallback of [`pasternak_solve`]: Clarabel's interior point, polished by the active-set
/// iteration from its answer.
fn pasternak_interior_point(
    grid: &PasternakGrid,
    (overlap, areas, d_max): (&[f64], &[f64], f64),
    pressures: &mut [f64],
    ws: &mut ActiveSetWorkspace,
) -> Result<(SolveStatus, usize, f64), FoundationError> {
    let n = overlap.len();
    let slack = POLISH_SLACK * d_max;
    let a_ref = areas.iter().cloned().fold(f64::INFINITY, f64::min);
    let scale = grid.k * a_ref;
    let p_mat = grid.upper_csc(areas, scale);
    let q = vec![0.0; n];
    let rows: Vec<usize> = (0..n).filter(|&i| overlap[i] > 0.0).collect();
    let bounds: Vec<f64> = rows.iter().map(|&j| overlap[j] / d_max).collect();
    let (solver, mut status) = lower_bounded_qp(&p_mat, &q, &rows, &bounds, "cuff Pasternak QP")?;
    let iterations = solver.info.iterations as usize;
    let mut forces = vec![0.0; n];
    for (c, &j) in rows.iter().enumerate() {
        forces[j] = solver.solution.z[c] * scale * d_max;
    }
    let w_ipm: Vec<f64> = solver.solution.x.iter().map(|x| x * d_max).collect();
    let f_max = forces.iter().cloned().fold(0.0, f64::max);
    // Polish: pick the active set by which of the complementary pair (slack, multiplier) is
    // relatively smaller, solve it exactly, and swap violators (the active-set iteration
    // started from the interior-point answer).
    ws.resize(n);
    for i in 0..n {
        ws.active[i] = overlap[i] > 0.0
            && forces[i] / f_max.max(f64::MIN_POSITIVE) > (w_ipm[i] - overlap[i]) / d_max;
    }
    let polished = pasternak_active_set(
        grid,
        (overlap, areas),
        (slack, POLISH_SLACK * f_max.max(f64::MIN_POSITIVE)),
        &w_ipm,
        ws,
    );
    let residual = match polished {
        Some(_) if f_max > 0.0 => active_set_pressures(
            overlap,
            areas,
            d_max,
            (&ws.w, &ws.hw, &ws.active),
            pressures,
        ),
        _ => {
            for i in 0..n {
                pressures[i] = (forces[i] / areas[i]).max(0.0);
            }
            if status == SolveStatus::Converged && f_max <= 0.0 {
                status = SolveStatus::NoContact;
            }
            solver.info.res_primal.max(solver.info.res_dual)
        }
    };
    Ok((status, iterations, residual))
}

#[cfg(test)]
mod tests {
    use super::super::grid::tests::pasternak_grid;
    use super::*;

    #[test]
    fn pasternak_active_set_matches_the_interior_point_and_its_warm_start() {
        // a rolled, off-centre indentation of a 40 × 24 grid: a curved contact patch
        let (na, nz, ds, dz) = (40, 24, 1e-3, 1.25e-3);
        let grid = pasternak_grid(na, nz, ds, dz, 40.0);
        let n = na * nz;
        let areas = vec![ds * dz; n];
        let overlap: Vec<f64> = (0..n)
            .map(|c| {
                let (x, z) = ((c % na) as f64 * ds - 0.017, (c / na) as f64 * dz - 0.012);
                0.4e-3 - x * x / 0.1 - z * z / 0.3 + 2e-3 * x
            })
            .collect();
        let d_max = overlap.iter().cloned().fold(0.0, f64::max);
        let (mut fast, mut ipm) = (vec![0.0; n], vec![0.0; n]);
        let (st, _, res) = pasternak_solve(
            &grid,
            (&overlap, &areas, d_max),
            &vec![0.0; n],
            &mut vec![0.0; n],
            &mut fast,
            &mut ActiveSetWorkspace::default(),
        )
        .expect("a valid QP");
        assert_eq!(st, SolveStatus::Converged);
        assert!(res < 1e-9, "complementarity {res}");
        // the interior point with polishing (the fallback) on the same problem
        let (st, _, _) = pasternak_interior_point(
            &grid,
            (&overlap, &areas, d_max),
            &mut ipm,
            &mut ActiveSetWorkspace::default(),
        )
        .expect("a valid QP");
        assert_eq!(st, SolveStatus::Converged);
        let p_max = fast.iter().cloned().fold(0.0, f64::max);
        for i in 0..n {
            assert!(
                (fast[i] - ipm[i]).abs() < 1e-9 * p_max,
                "cell {i}: active set {} vs interior point {}",
                fast[i],
                ipm[i]
            );
        }
        // a real patch: some cells in contact, some not
        assert!(fast.iter().any(|&p| p > 0.0) && fast.contains(&0.0));
        // a warm start from these pressures on a slightly moved overlap settles to the same
        // answer as a cold start
        let moved: Vec<f64> = overlap.iter().map(|d| d + 0.02e-3).collect();
        let d2 = moved.iter().cloned().fold(0.0, f64::max);
        let (mut warm, mut cold) = (vec![0.0; n], vec![0.0; n]);
        let mut w_last = vec![0.0; n];
        pasternak_solve(
            &grid,
            (&overlap, &areas, d_max),
            &vec![0.0; n],
            &mut w_last,
            &mut warm,
            &mut ActiveSetWorkspace::default(),
        )
        .expect("a valid QP");
        pasternak_solve(
            &grid,
            (&moved, &areas, d2),
            &fast,
            &mut w_last,
            &mut warm,
            &mut ActiveSetWorkspace::default(),
        )
        .expect("a valid QP");
        pasternak_solve(
            &grid,
            (&moved, &areas, d2),
            &vec![0.0; n],
            &mut vec![0.0; n],
            &mut cold,
            &mut ActiveSetWorkspace::default(),
        )
        .expect("a valid QP");
        for i in 0..n {
            assert!((warm[i] - cold[i]).abs() < 1e-9 * p_max);
        }
    }
}
