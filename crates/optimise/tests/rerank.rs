//! `rerank_best: N`: after the search (at its own fidelity), its N best designs are solved again
//! at the base scene's fidelity and the best there is the result. Checked against a brute-force
//! re-solve of the search's log: the same N designs, the same scores, the same choice.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::objective::{evaluate, score};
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
    let mut ranked: Vec<(f64, usize)> = log
        .iter()
        .enumerate()
        .map(|(i, e)| (score(&e.metrics, &s.constraints, w), i))
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let again: Vec<f64> = ranked[..4]
        .iter()
        .map(|&(_, i)| {
            let m = evaluate(&s.confirm_design(&log[i].point), "design", None);
            score(&m, &s.constraints, w)
        })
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
    assert_eq!(r.best_point, log[ranked[k].1].point);
    assert_eq!(
        r.best_score, ranked[k].0,
        "best_score stays the search fidelity's"
    );
    // without it, the search's own best
    let plain = optimise(&space("").expect("valid"), &OptimiseOptions::default()).expect("runs");
    assert!(plain.rerank.is_none());
    assert_eq!(plain.best_point, log[ranked[0].1].point);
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
