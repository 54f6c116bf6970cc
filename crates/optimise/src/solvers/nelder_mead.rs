//! Nelder–Mead (`argmin::solver::neldermead`) over the unit cube, for continuous spaces.
//!
//! The simplex starts at the given point with steps of [`SIMPLEX_STEP`] of each range
//! (inwards at a bound): `x0`, and `x0 ± SIMPLEX_STEP e_i`. The search stops when the standard
//! deviation of the simplex's scores falls below [`SIMPLEX_SD_TOLERANCE`], or at the budget.

use super::{argmin_error, Budgeted, Cost, Observer, SearchEnd};
use crate::error::OptimiseError;
use argmin::core::observers::ObserverMode;
use argmin::core::{Executor, IterState, State};
use argmin::solver::neldermead::NelderMead;

/// Initial simplex step, as a fraction of each parameter's range.
pub const SIMPLEX_STEP: f64 = 0.25;
/// Nelder–Mead stops when the standard deviation of the simplex's scores falls below this.
pub const SIMPLEX_SD_TOLERANCE: f64 = 1.0e-6;

/// argmin's name of the solver.
pub(crate) const NAME: &str = "Nelder-Mead method";

/// Initial simplex round the base point: `x0`, and `x0 ± SIMPLEX_STEP e_i` (inwards).
pub(crate) fn simplex(x0: &[f64]) -> Vec<Vec<f64>> {
    let mut s = vec![x0.to_vec()];
    for (i, &x) in x0.iter().enumerate() {
        let mut v = x0.to_vec();
        v[i] = if x + SIMPLEX_STEP <= 1.0 {
            x + SIMPLEX_STEP
        } else {
            x - SIMPLEX_STEP
        };
        s.push(v);
    }
    s
}

/// One Nelder–Mead search from `start` until `budget_end` evaluations have been asked for
/// (`None`: not even the initial simplex fits in the budget).
pub(crate) fn run(
    cost: Cost<'_>,
    observer: Option<Observer>,
    start: &[f64],
    budget_end: usize,
    max_iters: u64,
) -> Result<Option<SearchEnd>, OptimiseError> {
    let log = cost.log.clone();
    let d = start.len();
    let vertices = simplex(start);
    if super::lock(&log).requested + vertices.len() > budget_end {
        return Ok(None);
    }
    // the initial simplex in parallel: NelderMead's own init then reads the log
    cost.batch(&vertices);
    super::lock(&log).requested -= vertices.len();
    let nm = NelderMead::new(vertices)
        .with_sd_tolerance(SIMPLEX_SD_TOLERANCE)
        .map_err(argmin_error)?;
    let solver = Budgeted {
        inner: nm,
        log,
        max_evals: budget_end,
        // a step evaluates at most reflection, expansion or contraction, and a shrink of d + 1
        per_iteration: d + 2,
    };
    let mut ex = Executor::new(cost, solver)
        .configure(|s: IterState<Vec<f64>, (), (), (), (), f64>| s.max_iters(max_iters));
    if let Some(o) = observer {
        ex = ex.add_observer(o, ObserverMode::Always);
    }
    let res = ex.run().map_err(argmin_error)?;
    Ok(Some(SearchEnd::of(
        NAME,
        res.state().get_termination_reason(),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplex_steps_inwards_at_the_upper_bound() {
        let s = simplex(&[0.5, 0.9]);
        assert_eq!(s.len(), 3);
        assert_eq!(s[1], vec![0.75, 0.9]);
        assert!((s[2][1] - 0.65).abs() < 1e-15);
    }
}
