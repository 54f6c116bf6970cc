//! The optimiser on the shipped H3 design space, determinism across thread counts, checkpoint
//! resume, shard/merge byte equality, and bad design spaces.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::objective::{evaluate, kpa, mm};
use cuff_optimise::{
    merge, optimise, plan, sweep_csv, Checkpoint, DesignSpace, OptimiseError, OptimiseOptions,
    Sampling, Shard, SolverChoice, Termination,
};
use cuff_strap::scene::{parse_scene, to_ron};
use std::path::{Path, PathBuf};

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// Read a space file and its base scene (the library reads no files).
fn load(path: &Path) -> Result<DesignSpace, OptimiseError> {
    let file = path.display().to_string();
    let raw = parse(&std::fs::read_to_string(path).expect("space file"), &file)?;
    let base_path = raw.base_path(path);
    let base_text = std::fs::read_to_string(&base_path).expect("base scene");
    validate(&raw, &file, &base_text, base_path)
}

fn h3_space() -> DesignSpace {
    load(&designs().join("h3-shank-space.ron")).expect("shipped space is valid")
}

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("thread pool")
}

#[test]
fn h3_space_optimiser_cuts_worst_peak_by_a_fifth_within_200_evaluations_meeting_every_constraint() {
    let space = h3_space();
    assert!(space.dimension() >= 6);
    let r = optimise(&space, &OptimiseOptions::default()).expect("optimise runs");
    assert!(r.evaluations <= 200, "{} evaluations", r.evaluations);
    let before = kpa(r.before.worst_peak_pressure_pa);
    let after = kpa(r.best.worst_peak_pressure_pa);
    eprintln!(
        "search (Fast): worst peak {before:.2} -> {after:.2} kPa in {} evaluations; CoP shift {:.2} -> {:.2} mm",
        r.evaluations,
        mm(r.before.worst_cop_shift_m),
        mm(r.best.worst_cop_shift_m)
    );
    assert!(
        r.best_feasible,
        "best design violates a constraint: {:?}",
        r.best
    );
    assert!(after <= 0.8 * before, "{before} -> {after} kPa");
    // and as `cuff run best.ron` sees it, at the base scene's own (Balanced) fidelity
    let base_file = space.base_path.display().to_string();
    let b = evaluate(&space.base, &base_file, None);
    let a = evaluate(&r.best_design, "best.ron", None);
    eprintln!(
        "Balanced: worst peak {:.2} -> {:.2} kPa",
        kpa(b.worst_peak_pressure_pa),
        kpa(a.worst_peak_pressure_pa)
    );
    assert!(space.constraints.met(&a), "best at Balanced: {a:?}");
    assert!(a.worst_peak_pressure_pa <= 0.8 * b.worst_peak_pressure_pa);
    // best.ron round-trips into the same design
    let text = to_ron(&r.best_design).expect("serialises");
    let back = parse_scene(&text, "best.ron").expect("best.ron parses");
    assert_eq!(to_ron(&back).expect("serialises"), text);
}

/// A small swarm on the H3 space: enough iterations to exercise the solver, cheap to repeat.
fn small_swarm() -> DesignSpace {
    let mut space = h3_space();
    space.solver = SolverChoice::ParticleSwarm { particles: Some(6) };
    space
}

#[test]
fn swarm_results_are_identical_for_one_and_two_threads_and_resume_from_a_checkpoint() {
    let space = small_swarm();
    let opts = OptimiseOptions {
        max_evals: Some(30),
        ..Default::default()
    };
    let one = pool(1)
        .install(|| optimise(&space, &opts))
        .expect("1 thread");
    let two = pool(2)
        .install(|| optimise(&space, &opts))
        .expect("2 threads");
    assert_eq!(one.evaluations, 30);
    let ron1 = to_ron(&one.best_design).expect("ron");
    assert_eq!(ron1, to_ron(&two.best_design).expect("ron"));
    assert_eq!(one.checkpoint.to_json(), two.checkpoint.to_json());

    // interrupted after 12 designs: resuming retraces the same search and ends in the same place
    let mut partial = one.checkpoint.clone();
    partial.evaluations.truncate(12);
    let text = partial.to_json();
    let resumed_cp = Checkpoint::from_json(&text, "cp.json", &space).expect("checkpoint parses");
    let resumed = pool(2)
        .install(|| {
            optimise(
                &space,
                &OptimiseOptions {
                    max_evals: Some(30),
                    resume: Some(resumed_cp),
                    sink: None,
                    evaluator: None,
                },
            )
        })
        .expect("resumed run");
    assert_eq!(resumed.resumed, 12);
    assert_eq!(resumed.solved, one.checkpoint.evaluations.len() - 12);
    assert_eq!(to_ron(&resumed.best_design).expect("ron"), ron1);
    assert_eq!(resumed.checkpoint.to_json(), one.checkpoint.to_json());

    // a checkpoint of another space is refused
    let mut other = small_swarm();
    other.fingerprint = "0000000000000000".into();
    let err = Checkpoint::from_json(&text, "cp.json", &other).expect_err("foreign checkpoint");
    assert!(err.to_string().contains("another design space"), "{err}");
}

#[test]
fn nelder_mead_on_a_continuous_space_is_thread_count_independent() {
    let base = designs().join("h3-shank.ron");
    let text = format!(
        r#"DesignSpace(base: {base:?}, fidelity: Fast, solver: NelderMead, max_evals: 24,
            parameters: [
                ConformityOffset(cuff: "distal", lower_mm: 0.0, upper_mm: 25.0),
                WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: 180.0),
                StrapTension(cuff: "distal", lower_n: 20.0, upper_n: 60.0),
            ])"#
    );
    let space = space_from_text(&text).expect("valid space");
    let opts = OptimiseOptions::default();
    let one = pool(1)
        .install(|| optimise(&space, &opts))
        .expect("1 thread");
    let two = pool(2)
        .install(|| optimise(&space, &opts))
        .expect("2 threads");
    assert_eq!(one.solver, "Nelder-Mead method");
    assert!(one.evaluations <= 24);
    assert_eq!(one.checkpoint.to_json(), two.checkpoint.to_json());
    assert_eq!(
        to_ron(&one.best_design).expect("ron"),
        to_ron(&two.best_design).expect("ron")
    );
    assert!(
        one.best_score
            <= cuff_optimise::objective::score(&one.before, &space.constraints, (1.0, 0.0))
    );
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_byte_for_byte_at_any_thread_count() {
    let space = h3_space();
    let p = plan(
        &space,
        Sampling::Lhs {
            samples: 10,
            seed: 7,
        },
    )
    .expect("plan");
    let none = |_: usize, _: usize| {};
    let whole = pool(2).install(|| sweep_csv(&space, &p, Shard::ALL, &none));
    let whole_1 = pool(1).install(|| sweep_csv(&space, &p, Shard::ALL, &none));
    assert_eq!(whole, whole_1);
    assert_eq!(whole.lines().count(), 11);
    let shards: Vec<(String, String)> = [3, 1, 2]
        .iter()
        .map(|&k| {
            let csv =
                pool(1).install(|| sweep_csv(&space, &p, Shard { index: k, count: 3 }, &none));
            (format!("shard{k}.csv"), csv)
        })
        .collect();
    assert_eq!(merge(&shards).expect("merges"), whole);
    // a missing shard is caught
    let err = merge(&shards[..2]).expect_err("gap");
    assert!(err.to_string().contains("missing"), "{err}");
}

#[test]
fn grid_and_lhs_plans_are_deterministic_and_cover_the_bounds() {
    let space = h3_space();
    let g = plan(&space, Sampling::Grid(2)).expect("grid");
    // 12 continuous parameters (incl. the two edge flares) at 2 levels, 2 materials of 3 choices
    assert_eq!(g.points.len(), 4096 * 9);
    assert!(g.points[0][..8].iter().all(|&u| u == 0.0));
    assert!(g.points.last().expect("points")[..8]
        .iter()
        .all(|&u| u == 1.0));
    let a = plan(
        &space,
        Sampling::Lhs {
            samples: 20,
            seed: 3,
        },
    )
    .expect("lhs");
    let b = plan(
        &space,
        Sampling::Lhs {
            samples: 20,
            seed: 3,
        },
    )
    .expect("lhs");
    assert_eq!(a, b);
    assert_ne!(
        a,
        plan(
            &space,
            Sampling::Lhs {
                samples: 20,
                seed: 4
            }
        )
        .expect("lhs")
    );
    // one design per stratum in every dimension
    for j in 0..space.dimension() {
        let mut strata: Vec<usize> = a.points.iter().map(|p| (p[j] * 20.0) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..20).collect::<Vec<_>>());
    }
}

fn space_from_text(text: &str) -> Result<DesignSpace, OptimiseError> {
    let raw = parse(text, "test-space.ron")?;
    let base_path = PathBuf::from(&raw.base);
    let base_text = std::fs::read_to_string(&base_path).expect("base scene");
    validate(&raw, "test-space.ron", &base_text, base_path)
}

#[test]
fn bad_design_spaces_are_errors_that_name_the_field() {
    let base = designs().join("h3-shank.ron");
    let with = |params: &str, extra: &str| {
        format!("DesignSpace(base: {base:?}, parameters: [{params}], {extra})")
    };
    let wrap = r#"WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: 180.0)"#;
    let cases: Vec<(String, &str)> = vec![
        (with("", ""), "parameters"),
        (
            with(
                r#"WrapAngle(cuff: "distal", lower_deg: 190.0, upper_deg: 150.0)"#,
                "",
            ),
            "parameters[0].lower_deg",
        ),
        (
            with(
                r#"Width(cuff: "distal", lower_mm: 40.0, upper_mm: 40.0)"#,
                "",
            ),
            "parameters[0].upper_mm",
        ),
        (
            with(
                &format!(r#"{wrap}, Width(cuff: "ankle", lower_mm: 30.0, upper_mm: 50.0)"#),
                "",
            ),
            "parameters[1].cuff",
        ),
        (
            with(
                r#"FoamThickness(cuff: "distal", layer: 3, lower_mm: 3.0, upper_mm: 9.0)"#,
                "",
            ),
            "parameters[0].layer",
        ),
        (
            with(r#"FoamMaterial(cuff: "distal", layer: 0, choices: [])"#, ""),
            "parameters[0].choices",
        ),
        (
            with(
                r#"FoamMaterial(cuff: "distal", layer: 0, choices: ["EVA", "cork"])"#,
                "",
            ),
            "parameters[0].choices[1]",
        ),
        (
            with(
                r#"StrapTension(cuff: "distal", lower_n: -5.0, upper_n: 50.0)"#,
                "",
            ),
            "parameters[0].lower_n",
        ),
        (
            with(
                &format!(
                    r#"{wrap}, ShellRadius(cuff: "distal", lower_mm: 60.0, upper_mm: 80.0), ConformityOffset(cuff: "distal", lower_mm: 0.0, upper_mm: 9.0)"#
                ),
                "",
            ),
            "parameters[2]",
        ),
        (
            with(wrap, "constraints: Constraints(max_peak_pressure_kpa: 0.0)"),
            "constraints.max_peak_pressure_kpa",
        ),
        (
            with(wrap, "objective: Objective(peak_weight: -1.0)"),
            "objective.peak_weight",
        ),
        (with(wrap, "max_evals: 0"), "max_evals"),
        (with(wrap, "ramp_steps: 0"), "ramp_steps"),
    ];
    for (text, field) in &cases {
        let err = space_from_text(text).expect_err(field);
        assert_eq!(err.field(), Some(*field), "{err}");
        assert!(err.to_string().contains(field), "{err}");
    }
    // an unknown parameter is a parse error that names it and lists the known ones
    let err = space_from_text(&with(
        r#"Curvature(cuff: "distal", lower_mm: 1.0, upper_mm: 2.0)"#,
        "",
    ))
    .expect_err("unknown parameter");
    let msg = err.to_string();
    assert!(
        msg.contains("Curvature") && msg.contains("ConformityOffset"),
        "{msg}"
    );
    // a misspelt bound
    let err = space_from_text(&with(
        r#"Width(cuff: "distal", lower_mm: 30.0, upper: 50.0)"#,
        "",
    ))
    .expect_err("unknown field");
    assert!(err.to_string().contains("upper"), "{err}");
}

#[test]
fn the_readme_design_space_example_is_valid() {
    let readme = std::fs::read_to_string(designs().join("../README.md")).expect("README");
    let start = readme
        .find("```ron\nDesignSpace(")
        .expect("a DesignSpace block in the README")
        + "```ron\n".len();
    let end = start + readme[start..].find("```").expect("block end");
    let raw = parse(&readme[start..end], "README.md").expect("README space parses");
    let base_path = designs().join(&raw.base);
    let base_text = std::fs::read_to_string(&base_path).expect("base scene");
    let space = validate(&raw, "README.md", &base_text, base_path).expect("README space is valid");
    assert_eq!(space.dimension(), 8);
    assert!(space.has_discrete());
}

#[test]
fn pareto_mode_reports_only_feasible_non_dominated_designs() {
    let mut space = h3_space();
    space.objective.pareto_points = Some(2);
    let r = optimise(
        &space,
        &OptimiseOptions {
            max_evals: Some(60),
            ..Default::default()
        },
    )
    .expect("pareto run");
    assert!(!r.pareto.is_empty(), "no front");
    let ev = &r.checkpoint.evaluations;
    let pts: Vec<(f64, f64)> = r
        .pareto
        .iter()
        .map(|&i| {
            (
                ev[i].metrics.worst_peak_pressure_pa,
                ev[i].metrics.worst_cop_shift_m,
            )
        })
        .collect();
    // sorted by peak, and along the front a lower peak costs a larger CoP shift
    for w in pts.windows(2) {
        assert!(w[0].0 <= w[1].0 && w[0].1 >= w[1].1, "{pts:?}");
    }
    // no feasible evaluated design dominates a front member
    for &i in &r.pareto {
        assert!(space.constraints.met(&ev[i].metrics));
        let (p, c) = (
            ev[i].metrics.worst_peak_pressure_pa,
            ev[i].metrics.worst_cop_shift_m,
        );
        for e in ev.iter().filter(|e| space.constraints.met(&e.metrics)) {
            let (q, d) = (
                e.metrics.worst_peak_pressure_pa,
                e.metrics.worst_cop_shift_m,
            );
            assert!(
                !(q <= p && d <= c && (q < p || d < c)),
                "({q}, {d}) dominates ({p}, {c})"
            );
        }
    }
}

#[test]
fn numbers_outside_their_physical_range_are_rejected_with_the_range_in_the_message() {
    let base = designs().join("h3-shank.ron");
    let with = |params: &str, extra: &str| {
        format!("DesignSpace(base: {base:?}, parameters: [{params}], {extra})")
    };
    let wrap = r#"WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: 180.0)"#;
    let cases: Vec<(String, &str, &str)> = vec![
        (
            with(
                r#"ShellRadius(cuff: "distal", lower_mm: 60.0, upper_mm: 1e6)"#,
                "",
            ),
            "parameters[0].upper_mm",
            "≤ 1000 mm",
        ),
        (
            with(
                r#"ConformityOffset(cuff: "distal", lower_mm: -1e6, upper_mm: 5.0)"#,
                "",
            ),
            "parameters[0].lower_mm",
            "≥ -1000 mm",
        ),
        (
            with(
                r#"WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: inf)"#,
                "",
            ),
            "parameters[0].upper_deg",
            "finite",
        ),
        (
            with(
                r#"FoamThickness(cuff: "distal", layer: 0, lower_mm: 3.0, upper_mm: 1e4)"#,
                "",
            ),
            "parameters[0].upper_mm",
            "≤ 200 mm",
        ),
        (
            with(
                r#"StrapTension(cuff: "distal", lower_n: 20.0, upper_n: 1e9)"#,
                "",
            ),
            "parameters[0].upper_n",
            "≤ 2000 n",
        ),
        (
            with(wrap, "objective: Objective(peak_weight: 1e9)"),
            "objective.peak_weight",
            "[0, 100]",
        ),
        (
            with(
                r#"EdgeFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 5.0)"#,
                "",
            ),
            "parameters[0].upper_mm",
            "shell thickness (5 mm)",
        ),
        (
            // a non-zero flare under 1 µm cannot be meshed as a shell (mutation campaign)
            with(
                r#"EdgeFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 4.5e-6)"#,
                "",
            ),
            "parameters[0].upper_mm",
            "printable minimum of 0.001 mm",
        ),
        (
            with(
                r#"Width(cuff: "distal", lower_mm: 8.0, upper_mm: 60.0), EdgeFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 4.5)"#,
                "",
            ),
            "parameters[1].upper_mm",
            "narrowest width (8 mm)",
        ),
        (
            with(wrap, "constraints: Constraints(max_displacement_mm: 1e6)"),
            "constraints.max_displacement_mm",
            "[0.001, 1000] mm",
        ),
        (
            with(
                wrap,
                "constraints: Constraints(max_strap_skin_pressure_kpa: 1e15)",
            ),
            "constraints.max_strap_skin_pressure_kpa",
            "[0.001, 1000] kPa",
        ),
        (
            with(wrap, "constraints: Constraints(max_outer_extent_mm: -90.0)"),
            "constraints.max_outer_extent_mm",
            "[0.001, 1000] mm",
        ),
        (with(wrap, "ramp_steps: 1000000"), "ramp_steps", "1..=1000"),
        (
            with(wrap, "fidelity: Cells(arc: 0, axial: 8)"),
            "fidelity",
            "1..=",
        ),
        (
            with(wrap, "solver: ParticleSwarm(particles: 1)"),
            "solver.particles",
            "2..=10000",
        ),
        (
            with(wrap, "max_evals: 1000000000"),
            "max_evals",
            "1..=10000000",
        ),
        (
            with(wrap, "objective: Objective(pareto_points: 1)"),
            "objective.pareto_points",
            "2..=100",
        ),
    ];
    for (text, field, range) in &cases {
        let err = space_from_text(text).expect_err(field);
        assert_eq!(err.field(), Some(*field), "{err}");
        assert!(err.to_string().contains(range), "{field}: {err}");
    }
}

#[test]
fn a_budget_too_small_for_a_second_swarm_iteration_ends_with_the_budget_status() {
    let space = h3_space();
    let (_, particles) = cuff_optimise::solvers::resolve_solver(&space);
    let max_evals = particles + 1;
    let opts = OptimiseOptions {
        max_evals: Some(max_evals),
        ..OptimiseOptions::default()
    };
    let r = pool(2).install(|| optimise(&space, &opts)).expect("runs");
    assert_eq!(r.termination, Termination::Budget { max_evals });
    assert_eq!(
        r.termination.status(),
        cuff_foundation::SolveStatus::MaxIterations
    );
    assert_eq!(
        r.termination.to_string(),
        format!("evaluation budget ({max_evals} evaluations)")
    );
    assert!(r.evaluations <= max_evals, "{}", r.evaluations);
}
