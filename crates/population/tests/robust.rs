//! The point of a robust search: on a population, the design chosen for its P95 serves the
//! worst-served 5 % better than the design chosen for the one base limb.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::{optimise, DesignSpace, Evaluator, OptimiseOptions, Shard};
use cuff_population::{run, Population, Robust, RunOptions, Summary};
use cuff_strap::scene::{parse_scene, SceneFile};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

fn designs(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../designs/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("shipped file")
}

fn space() -> DesignSpace {
    let text = designs("h3-shank-space.ron");
    let raw = parse(&text, "h3-shank-space.ron").expect("space parses");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/h3-shank.ron");
    validate(&raw, "h3-shank-space.ron", &designs("h3-shank.ron"), base).expect("valid space")
}

/// The shipped population with its robust subsample cut to `robust` limbs (to keep CI short).
fn population(robust: usize) -> Population {
    let text = designs("shank-population.ron")
        .replace("robust_limbs: 64,", &format!("robust_limbs: {robust},"));
    let raw = cuff_population::config::parse(&text, "shank-population.ron").expect("parses");
    cuff_population::config::validate(&raw, "shank-population.ron", &BTreeMap::new())
        .expect("valid")
}

/// A design on the whole population, summarised.
fn on_population(pop: &Population, space: &DesignSpace, point: &[f64]) -> Summary {
    summarise(pop, &space.search_design(point), "h3-shank.ron")
}

/// `run` on every limb of `pop`, summarised.
fn summarise(pop: &Population, design: &SceneFile, file: &str) -> Summary {
    let opts = RunOptions {
        shard: Shard::ALL,
        fidelity: None,
        custom_limbs: 0,
        rectify: None,
    };
    let rows = run(pop, design, file, opts, &|_, _| {});
    let meta = pop.meta(design, file, design.fidelity, 0);
    Summary::new(meta, &rows)
}

/// The robust score of a design is the population run's statistic over the same limbs. On 8
/// OpenLimbTT shape-model limbs (meshes built and scans loaded, as `cuff population` does), the
/// `Robust` evaluator's fitted share equals the run's, and its worst peak and CoP shift the run's
/// P95 over the fitted limbs, to 1e-12.
#[test]
fn the_robust_score_is_the_population_runs_statistic_on_a_shape_model() {
    let text = designs("openlimb-population.ron").replace("limbs: 40,", "limbs: 8,");
    let raw = cuff_population::config::parse(&text, "openlimb-population.ron").expect("parses");
    let data: BTreeMap<String, Vec<u8>> = cuff_population::config::data_files(&raw)
        .into_iter()
        .map(|name| {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../designs")
                .join(&name);
            (name, std::fs::read(path).expect("shipped mesh"))
        })
        .collect();
    let pop =
        cuff_population::config::validate(&raw, "openlimb-population.ron", &data).expect("valid");
    let file = "openlimb-generic.ron";
    let design = parse_scene(&designs(file), file).expect("design parses");
    let robust = Robust::new(&pop, &design, file).expect("limbs prepared");
    assert_eq!(robust.limbs(), 8);
    let m = robust.evaluate(&design);
    let s = summarise(&pop, &design, file);
    println!(
        "8 shape-model limbs: fitted {} (run {}), P95 worst peak {:.2} kPa, CoP shift {:.2} mm",
        m.fitted_fraction,
        s.fitted_fraction,
        m.worst_peak_pressure_pa * 1e-3,
        m.worst_cop_shift_m * 1e3
    );
    assert!(s.fitted_fraction > 0.0, "some limbs fitted");
    assert_eq!(m.fitted_fraction.to_bits(), s.fitted_fraction.to_bits());
    for (robust, key) in [
        (m.worst_peak_pressure_pa * 1e-3, "worst_peak_pressure_kpa"),
        (m.worst_cop_shift_m * 1e3, "worst_cop_shift_mm"),
    ] {
        let p95 = s.figures[key].p95;
        assert!(
            (robust - p95).abs() <= 1e-12 * p95.abs(),
            "{key}: robust {robust} vs run {p95}"
        );
    }
}

/// Both searches get 100 evaluations; the robust one scores each design on 32 limbs. On all
/// 100 limbs, the robust design's P95 worst peak must be lower than the single-limb optimum's,
/// and it must fit and hold at least the population's `min_fitted` share (0.9).
#[test]
fn the_robust_design_serves_the_worst_five_percent_better_than_the_single_limb_optimum() {
    let budget = Some(100);
    let single_space = space();
    let single = optimise(
        &single_space,
        &OptimiseOptions {
            max_evals: budget,
            ..Default::default()
        },
    )
    .expect("single-limb search");
    let pop = population(32);
    let mut robust_space = space();
    pop.make_robust(&mut robust_space);
    let eval = Robust::new(&pop, &robust_space.base, "h3-shank.ron").expect("limbs prepared");
    assert_eq!(eval.limbs(), 32);
    let robust = optimise(
        &robust_space,
        &OptimiseOptions {
            max_evals: budget,
            evaluator: Some(Arc::new(eval)),
            ..Default::default()
        },
    )
    .expect("robust search");
    let s = on_population(&pop, &single_space, &single.best_point);
    let r = on_population(&pop, &robust_space, &robust.best_point);
    let p95 = |x: &Summary| x.figures["worst_peak_pressure_kpa"].p95;
    println!(
        "on {} limbs: single-limb optimum P95 worst peak {:.2} kPa (fitted {:.0} %), robust {:.2} kPa (fitted {:.0} %)",
        pop.limbs,
        p95(&s),
        100.0 * s.fitted_fraction,
        p95(&r),
        100.0 * r.fitted_fraction
    );
    assert!(
        p95(&r) < p95(&s),
        "robust {} vs single {}",
        p95(&r),
        p95(&s)
    );
    assert!(r.fitted_fraction >= pop.min_fitted);
    // the search's best holds the share it was asked to on its 32 limbs (the budget of 100
    // evaluations is too small to bring its P95 under the 45 kPa limit: not asserted)
    assert!(robust.best.fitted_fraction >= pop.min_fitted);
}
