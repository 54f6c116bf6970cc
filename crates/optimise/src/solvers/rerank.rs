//! Re-ranking a search's best designs at the base scene's own fidelity (`rerank_best: N`).
//!
//! A search evaluates at its own fidelity (Fast, say) to be quick. The base scene's fidelity,
//! what `cuff run best.ron` reports, gives figures a few per cent apart (on the soft scan, a
//! cuff's peak over its mean moves by up to 4 % between Fast and Balanced), so a limit met at
//! one can be missed at the other. With `rerank_best: N` the N best distinct designs of the
//! search, by score at the search's fidelity (ties to the one asked for first), are solved again
//! at the base scene's fidelity and ramp (no spring curves, sensors or gait, as in the search),
//! and the best of them there under the same score, feasibility first (ties to the better
//! ranked), is the result. With `rerank_constraints` the designs re-solved must meet those
//! instead (a `deep_tissue_below_base` there against the base design solved at the base
//! scene's fidelity): a search can explore under cheap limits and the result answer the full
//! ones where they are reported.

use super::{Evaluated, Evaluator};
use crate::objective::{score, Weights};
use crate::space::DesignSpace;
use rayon::prelude::*;

/// What the re-ranking found.
#[derive(Debug, Clone, PartialEq)]
pub struct Rerank {
    /// Designs solved again.
    pub designs: usize,
    /// The rank of the design chosen among the search's best (0: the search's own best).
    pub chosen_rank: usize,
    /// Its score at the base scene's fidelity.
    pub score: f64,
    /// The score of the search's own best there.
    pub search_best_score: f64,
    /// Whether the design chosen meets every constraint at the base scene's fidelity.
    pub feasible: bool,
}

/// The index into `order` of the design chosen, and what was found (`None` when nothing was
/// evaluated).
pub(crate) fn rerank(
    space: &DesignSpace,
    eval: &dyn Evaluator,
    order: &[Evaluated],
    weights: Weights,
) -> Option<(usize, Rerank)> {
    let at_search = |i: usize| score(&order[i].metrics, &space.constraints, weights);
    let mut ranked: Vec<(f64, usize)> = (0..order.len()).map(|i| (at_search(i), i)).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    ranked.truncate(space.rerank_best);
    // `ranked` holds indices into `order`
    let again: Vec<_> = ranked
        .par_iter()
        .map(|&(_, i)| eval.evaluate(&space.confirm_design(&order[i].point)))
        .collect();
    let scores: Vec<f64> = again
        .iter()
        .map(|m| score(m, space.reported_constraints(), weights))
        .collect();
    let chosen_rank = (0..scores.len()).min_by(|&a, &b| scores[a].total_cmp(&scores[b]))?;
    Some((
        ranked[chosen_rank].1,
        Rerank {
            designs: ranked.len(),
            chosen_rank,
            score: scores[chosen_rank],
            search_best_score: scores[0],
            feasible: space.reported_constraints().met(&again[chosen_rank]),
        },
    ))
}
