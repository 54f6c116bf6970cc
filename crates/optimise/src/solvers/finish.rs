//! The end of a run: the best design over everything evaluated under the file's weights (or the
//! re-ranked choice at the base scene's fidelity, [`super::rerank`]) and, in Pareto mode, the
//! feasible non-dominated set.

use super::{file_weights, rerank, Checkpoint, Evaluator, Log, OptimiseResult, SearchEnd};
use crate::error::OptimiseError;
use crate::objective::{kpa, mm, pareto_front, score, Metrics};
use crate::space::DesignSpace;

/// The result: the best design under the file's weights over everything evaluated (the first
/// one wins ties) and, in Pareto mode, the feasible non-dominated set.
pub(super) fn finish(
    space: &DesignSpace,
    eval: &dyn Evaluator,
    l: &Log,
    before: Metrics,
    last_end: Option<SearchEnd>,
    (max_evals, per_iteration): (usize, usize),
) -> Result<OptimiseResult, OptimiseError> {
    let mut best: Option<(f64, usize)> = None;
    for (i, e) in l.order.iter().enumerate() {
        let s = score(&e.metrics, &space.constraints, file_weights(space));
        if best.is_none_or(|(b, _)| s < b) {
            best = Some((s, i));
        }
    }
    let (Some((best_score, bi)), Some(end)) = (best, last_end) else {
        return Err(OptimiseError::Sweep {
            field: "max_evals".into(),
            value: max_evals.to_string(),
            expected: format!(
                "too small to start the search: it needs at least {per_iteration} evaluations"
            ),
        });
    };
    // below, `i` runs over `0..l.order.len()` and `k` over indices into `pts`, one per
    // entry of `feasible`
    let pareto = if space.objective.pareto_points.is_some() {
        let feasible: Vec<usize> = (0..l.order.len())
            .filter(|&i| space.constraints.met(&l.order[i].metrics))
            .collect();
        let pts: Vec<(f64, f64)> = feasible
            .iter()
            .map(|&i| {
                let m = &l.order[i].metrics;
                (kpa(m.worst_peak_pressure_pa), mm(m.worst_cop_shift_m))
            })
            .collect();
        pareto_front(&pts)
            .into_iter()
            .map(|k| feasible[k])
            .collect()
    } else {
        Vec::new()
    };
    // the re-ranked choice, if asked for (`rerank` returns an index into `order`)
    let rerank = (space.rerank_best > 0)
        .then(|| rerank::rerank(space, eval, &l.order, file_weights(space)))
        .flatten();
    let (bi, best_score) = match &rerank {
        Some((i, _)) => {
            let s = score(
                &l.order[*i].metrics,
                &space.constraints,
                file_weights(space),
            );
            (*i, s)
        }
        None => (bi, best_score),
    };
    // `bi` indexes `order` (found in it above)
    let best_point = l.order[bi].point.clone();
    let best_metrics = l.order[bi].metrics.clone();
    Ok(OptimiseResult {
        solver: end.solver.to_string(),
        termination: end.termination,
        best_design: space.design(&best_point),
        best_point,
        best_feasible: space.constraints.met(&best_metrics),
        best: best_metrics,
        best_score,
        before_feasible: space.constraints.met(&before),
        before,
        evaluations: l.requested,
        solved: l.solved,
        resumed: l.resumed,
        pareto,
        checkpoint: Checkpoint {
            fingerprint: space.fingerprint.clone(),
            evaluations: l.order.clone(),
        },
        rerank: rerank.map(|(_, r)| r),
    })
}
