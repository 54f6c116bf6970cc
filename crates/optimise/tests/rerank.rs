//! `rerank_best: N`: after the search (at its own fidelity), its N best designs are solved again
//! at the base scene's fidelity and the best there is the result. Checked against a brute-force
//! re-solve of the search's log: the same N designs, the same scores, the same choice.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::objective::{evaluate, score, Metrics};
use cuff_optimise::{optimise, DesignSpace, OptimiseError, OptimiseOptions};
use std::path::{Path, PathBuf};

fn space(extra: &str) -> Result<DesignSpace, OptimiseError> {
    let base_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/h3-shank.ron");
    let text = format!(
        "DesignSpace(base: {base_path:?}, fidelity: Fast, ramp_steps: 3, parameters: [\
         StrapTension(cuff: \"distal\", lower_n: 20.0, upper_n: 60.0), \
         Width(cuff: \"distal\", lower_mm: 30.0, upper_mm: 60.0)], \
         constraints: Constraints(max_peak_pressure_kpa: 1000.0, max_displacement_mm: 50.0), \
         solver: NelderMead, max_evals: 12{extra})"
    );
    let raw = parse(&text, "rerank.ron")?;
    let base = std::fs::read_to_string(&base_path).expect("base scene");
    validate(&raw, "rerank.ron", &base, PathBuf::from(base_path))
}

#[test]
fn the_best_designs_are_re_solved_at_the_base_fidelity_and_the_best_there_kept() {
    let s = space(", rerank_best: 4").unwrap_or_else(|e| panic!("{e}"));
    assert_ne!(
        s.search_fidelity, s.base.fidelity,
        "the test needs two fidelities"
    );
    let r = optimise(&s, &OptimiseOptions::default()).expect("runs");
    let rr = r.rerank.clone().expect("re-ranked");
    assert_eq!(rr.designs, 4);
    // brute force: rank the log by its search score, re-solve the first four at the base's
    // fidelity, keep the least
    let w = s.objective.weights();
    let log = &r.checkpoint.evaluations;
    let solved = re_solved(&s, &r, 4);
    let again: Vec<f64> = solved
        .iter()
        .map(|(_, m)| score(m, &s.constraints, w))
        .collect();
    let (k, best) = again
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .expect("four");
    assert_eq!(rr.chosen_rank, k);
    assert_eq!(rr.score, *best);
    assert_eq!(rr.search_best_score, again[0]);
    assert!(rr.score <= rr.search_best_score);
    let chosen = &log[solved[k].0];
    assert_eq!(r.best_point, chosen.point);
    assert_eq!(
        r.best_score,
        score(&chosen.metrics, &s.constraints, w),
        "best_score stays the search fidelity's"
    );
    // without it, the search's own best
    let plain = optimise(&space("").expect("valid"), &OptimiseOptions::default()).expect("runs");
    assert!(plain.rerank.is_none());
    assert_eq!(plain.best_point, log[solved[0].0].point);
}

#[test]
fn a_rerank_count_out_of_range_is_refused_naming_it() {
    for n in ["0", "1001"] {
        let e = space(&format!(", rerank_best: {n}"))
            .expect_err(n)
            .to_string();
        assert!(e.contains("rerank_best") && e.contains("1..=1000"), "{e}");
    }
}

/// The search's best `n` (by search score, ties to the first evaluated), each as its index in
/// the log and solved again at the base scene's fidelity.
fn re_solved(
    s: &DesignSpace,
    r: &cuff_optimise::OptimiseResult,
    n: usize,
) -> Vec<(usize, Metrics)> {
    let w = s.objective.weights();
    let log = &r.checkpoint.evaluations;
    let mut ranked: Vec<(f64, usize)> = log
        .iter()
        .enumerate()
        .map(|(i, e)| (score(&e.metrics, &s.constraints, w), i))
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    ranked[..n]
        .iter()
        .map(|&(_, i)| {
            (
                i,
                evaluate(&s.confirm_design(&log[i].point), "design", None),
            )
        })
        .collect()
}

#[test]
fn rerank_constraints_are_what_the_re_solved_designs_must_meet() {
    let plain = space(", rerank_best: 6").expect("valid");
    let r = optimise(&plain, &OptimiseOptions::default()).expect("runs");
    let again = re_solved(&plain, &r, 6);
    // a peak limit at the re-solved designs' second least worst peak: two of the six meet it
    let mut peaks: Vec<f64> = again
        .iter()
        .map(|(_, m)| m.worst_peak_pressure_pa)
        .collect();
    peaks.sort_by(f64::total_cmp);
    let limit_kpa = peaks[1] / 1e3 * (1.0 + 1e-9);
    let s = space(&format!(
        ", rerank_best: 6, rerank_constraints: Constraints(max_peak_pressure_kpa: {limit_kpa}, \
         max_displacement_mm: 50.0)"
    ))
    .expect("valid");
    let rc = s.reported_constraints();
    assert_eq!(rc.max_peak_pressure_pa, limit_kpa * 1e3);
    let rr = optimise(&s, &OptimiseOptions::default()).expect("runs");
    let got = rr.rerank.clone().expect("re-ranked");
    // brute force under the re-ranking's constraints: feasible first, then the least score
    let w = s.objective.weights();
    let scores: Vec<f64> = again.iter().map(|(_, m)| score(m, rc, w)).collect();
    let k = (0..6)
        .min_by(|&a, &b| scores[a].total_cmp(&scores[b]))
        .expect("six");
    assert_eq!(got.chosen_rank, k);
    assert!(
        got.feasible && rc.met(&again[k].1),
        "two of the six meet the limit"
    );
    assert!(again[k].1.worst_peak_pressure_pa <= limit_kpa * 1e3);
    assert_eq!(
        again.iter().filter(|(_, m)| rc.met(m)).count(),
        2,
        "the limit lets two through"
    );
    assert_eq!(rr.best_point, r.checkpoint.evaluations[again[k].0].point);
}

#[test]
fn rerank_constraints_are_refused_naming_their_field() {
    let cases = [
        (
            ", rerank_constraints: Constraints(max_peak_pressure_kpa: 50.0)",
            "rerank_constraints",
            "rerank_best",
        ),
        (
            ", rerank_best: 2, rerank_constraints: Constraints(max_peak_to_mean: 0.5)",
            "rerank_constraints.max_peak_to_mean",
            "0.5",
        ),
        (
            ", rerank_best: 2, rerank_constraints: Constraints(deep_tissue_below_base: true)",
            "rerank_constraints.deep_tissue_below_base",
            "soft-tissue rung",
        ),
    ];
    for (extra, field, says) in cases {
        let e = space(extra).expect_err(extra).to_string();
        assert!(e.contains(field) && e.contains(says), "{extra}: {e}");
    }
}
