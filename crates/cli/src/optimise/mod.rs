//! `cuff optimise SPACE --out DIR [--max-evals N] [--threads N] [--checkpoint FILE]`: search a
//! design space for the best cuff and write it as a scene, pictures, spring curves and STL.
//!
//! With it: `cuff sweep` (`sweep`, the same design space sampled into a CSV) and the standoff
//! map of a conforming cuff (`standoff_plot`).

mod best_scene;
pub(crate) mod standoff_plot;
pub(crate) mod sweep;

use crate::common::output::{ensure_dir, slug, write_atomic, write_atomic_with};
use crate::common::threads::{in_pool, thread_pool};
use crate::common::units::{kpa, mm};
use crate::Failure;
use anyhow::{Context, Result};
use cuff_optimise::objective::metrics_of;
use cuff_optimise::solvers::resolve_solver;
use cuff_optimise::{
    optimise, Checkpoint, DesignSpace, Metrics, OptimiseOptions, OptimiseResult, Progress,
    ProgressSink, Value,
};
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::{to_ron, Scene, SceneFile};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve as solve_scene;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct OptimiseArgs {
    /// Design space (RON), e.g. designs/h3-shank-space.ron
    pub space: PathBuf,
    /// Folder for best.ron, summary.json, pictures, spring curves and STL
    #[arg(long, default_value = "out/optimise")]
    pub out: PathBuf,
    /// Evaluation budget (default: the space's max_evals)
    #[arg(long)]
    pub max_evals: Option<usize>,
    /// Worker threads for the evaluations (default: all cores); results do not depend on it
    #[arg(long)]
    pub threads: Option<usize>,
    /// Checkpoint of evaluated designs, resumed from when it exists (default DIR/checkpoint.json)
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Skip the PNG pictures
    #[arg(long)]
    pub no_pictures: bool,
    /// Skip report.html (before and after side by side, with the limb in 3-D)
    #[arg(long)]
    pub no_report: bool,
    /// Robust design: score every design on this population's limbs (its statistic of the worst
    /// peak and CoP shift over the limbs it fits and holds, at least its min_fitted share held)
    #[arg(long, value_name = "POP")]
    pub population: Option<PathBuf>,
    /// Search on this scene instead of the space's `base:` (another patient: the same space with
    /// another `limb:`); the space's cuff names must be in it
    #[arg(long, value_name = "SCENE")]
    pub base: Option<PathBuf>,
}

/// Read, parse and validate a design space and the base scene it names.
pub(crate) fn load_space(path: &Path) -> Result<DesignSpace, Failure> {
    load_space_on(path, None)
}

/// [`load_space`] on the scene `base` instead of the one the space names, when given.
pub(crate) fn load_space_on(path: &Path, base: Option<&Path>) -> Result<DesignSpace, Failure> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| input(format!("cannot read {}: {e}", p.display())))
    };
    let file = path.display().to_string();
    let raw = cuff_optimise::config::parse(&read(path)?, &file).map_err(input)?;
    let base_path = base.map_or_else(|| raw.base_path(path), Path::to_path_buf);
    let base_text = read(&base_path)?;
    let scan = crate::common::scan::load_for(&base_text, &base_path)?;
    let space = cuff_optimise::config::validate_with_scan(&raw, &file, &base_text, base_path, scan)
        .map_err(input)?;
    // the space leaves the base scene's gait out (the search never runs it): check the cycle
    // file it names now, before a search whose best.ron keeps it
    let base_file = space.base_path.display().to_string();
    crate::common::scan::validate_read(
        &space.base,
        &base_file,
        &space.base_path,
        space.scan.as_ref(),
    )?;
    Ok(space)
}

/// The progress bar (hidden when stderr is not a terminal) and the checkpoint writer.
struct Sink {
    bar: ProgressBar,
    checkpoint: PathBuf,
    write_error: std::sync::Mutex<Option<String>>,
}

impl ProgressSink for Sink {
    fn progress(&self, p: &Progress) {
        self.bar.set_length(p.max_evals as u64);
        self.bar.set_position(p.evaluations as u64);
        let search = if p.searches > 1 {
            format!("search {}/{} ", p.search + 1, p.searches)
        } else {
            String::new()
        };
        let state = if p.best_feasible {
            "feasible"
        } else {
            "infeasible"
        };
        self.bar.set_message(format!(
            "{search}best score {:.3} ({state}, worst peak {:.1} kPa)",
            p.best_score,
            kpa(p.best_peak_pa)
        ));
    }
    fn checkpoint(&self, c: &Checkpoint) {
        if let Err(e) = write_atomic(&self.checkpoint, c.to_json().as_bytes()) {
            if let Ok(mut w) = self.write_error.lock() {
                *w = Some(format!("{e:#}"));
            }
        }
    }
}

#[derive(Debug, Serialize)]
pub struct DesignSummary {
    pub worst_peak_pressure_kpa: f64,
    pub worst_cop_shift_mm: f64,
    pub constraints_met: bool,
    pub status: String,
    pub secured_peak_pressure_kpa: f64,
    pub max_strap_skin_pressure_kpa: f64,
    pub max_displacement_mm: f64,
    pub max_outer_extent_mm: f64,
    pub separations: usize,
    pub slips: usize,
    /// Per cuff at the secured state: peak pressure (kPa) and active area fraction.
    pub cuffs: Vec<CuffLine>,
}

#[derive(Debug, Serialize)]
pub struct CuffLine {
    pub name: String,
    pub peak_pressure_kpa: f64,
    pub active_area_fraction: f64,
    pub contact_force_n: f64,
}

#[derive(Debug, Serialize)]
pub struct ParameterLine {
    pub name: String,
    pub before: serde_json::Value,
    pub after: serde_json::Value,
}

#[derive(Debug, Serialize)]
pub struct OptimiseSummary {
    pub space: String,
    pub base_scene: String,
    pub solver: String,
    pub termination: String,
    /// Evaluations the search asked for, designs solved in this run, designs from the checkpoint.
    pub evaluations: usize,
    pub solved: usize,
    pub resumed_from_checkpoint: usize,
    pub max_evals: usize,
    pub search_fidelity: String,
    /// At the base scene's own fidelity (what `cuff run best.ron` reports), its
    /// `constraints_met` under the constraints that apply there (`rerank_constraints`, if set).
    pub before: DesignSummary,
    pub after: DesignSummary,
    /// The same two designs as the search saw them (search fidelity).
    pub search_before: DesignSummary,
    pub search_after: DesignSummary,
    pub best_score: f64,
    /// With `rerank_best`: the search's best designs solved again at the base scene's fidelity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rerank: Option<RerankLine>,
    pub parameters: Vec<ParameterLine>,
    /// Pareto mode: the non-dominated feasible designs (worst peak kPa, worst CoP shift mm).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub pareto_front: Vec<[f64; 2]>,
    /// With `--population`: the search scored designs on the population; the base and best
    /// designs on all of its limbs (the folders population_before/ and population_after/).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<RobustLine>,
    pub wall_seconds: f64,
}

/// The re-ranking of the search's best designs at the base scene's fidelity.
#[derive(Debug, Serialize)]
pub struct RerankLine {
    pub designs: usize,
    /// 1 = the search's own best.
    pub chosen_rank: usize,
    pub fidelity: String,
    pub score: f64,
    pub search_best_score: f64,
    pub constraints_met: bool,
}

fn rerank_line(space: &DesignSpace, result: &OptimiseResult) -> Option<RerankLine> {
    result.rerank.as_ref().map(|r| RerankLine {
        designs: r.designs,
        chosen_rank: r.chosen_rank + 1,
        fidelity: format!("{:?}", space.base.fidelity),
        score: r.score,
        search_best_score: r.search_best_score,
        constraints_met: r.feasible,
    })
}

/// A robust search's population, and the base and best designs on it.
#[derive(Debug, Serialize)]
pub struct RobustLine {
    pub population: String,
    pub statistic: String,
    pub min_fitted: f64,
    /// Limbs each design of the search was scored on.
    pub search_limbs: usize,
    pub limbs: usize,
    pub before: cuff_population::Summary,
    pub after: cuff_population::Summary,
}

fn design_summary(m: &Metrics, space: &DesignSpace, sol: Option<&Solution>) -> DesignSummary {
    DesignSummary {
        worst_peak_pressure_kpa: kpa(m.worst_peak_pressure_pa),
        worst_cop_shift_mm: mm(m.worst_cop_shift_m),
        // solved at the base scene's fidelity (`sol`): the constraints that apply there
        constraints_met: match sol {
            Some(_) => space.reported_constraints().met(m),
            None => space.constraints.met(m),
        },
        status: match &m.status {
            cuff_optimise::EvalStatus::Solved => "solved".into(),
            cuff_optimise::EvalStatus::Invalid(w) => format!("invalid: {w}"),
            cuff_optimise::EvalStatus::Failed(w) => format!("failed: {w}"),
        },
        secured_peak_pressure_kpa: kpa(m.secured_peak_pressure_pa),
        max_strap_skin_pressure_kpa: kpa(m.max_strap_skin_pressure_pa),
        max_displacement_mm: mm(m.max_displacement_m),
        max_outer_extent_mm: mm(m.max_outer_extent_m),
        separations: m.separations,
        slips: m.slips,
        cuffs: sol
            .map(|s| {
                s.cuffs
                    .iter()
                    .map(|c| CuffLine {
                        name: c.name.clone(),
                        peak_pressure_kpa: kpa(c.metrics.peak_pa),
                        active_area_fraction: c.metrics.active_area_fraction,
                        contact_force_n: c.metrics.normal_force_sum_n,
                    })
                    .collect()
            })
            .unwrap_or_default(),
    }
}

fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::Real(x) => serde_json::json!(x),
        Value::Choice(_, name) => serde_json::json!(name),
    }
}

fn input(e: impl std::fmt::Display) -> Failure {
    Failure::Input(e.to_string())
}

/// Validate and solve a scene at its own fidelity (for before/after pictures and STL); files it
/// names (a gait cycle) are beside the base scene at `base_path`. Its gait sequence is checked
/// but not run: no objective, constraint or picture of the optimiser reads it.
fn solve_raw(
    raw: &SceneFile,
    file: &str,
    base_path: &Path,
    scan: Option<&LoadedScan>,
) -> Result<(Scene, Solution), Failure> {
    let mut scene = crate::common::scan::validate_read(raw, file, base_path, scan)?;
    scene.gait = None;
    let sol = solve_scene(&scene);
    Ok((scene, sol))
}

pub fn run(args: &OptimiseArgs) -> Result<i32, Failure> {
    let t0 = Instant::now();
    let mut space = load_space_on(&args.space, args.base.as_deref())?;
    let population = match &args.population {
        Some(p) => Some(crate::population::load_population(p)?),
        None => None,
    };
    if let Some(pop) = &population {
        pop.make_robust(&mut space);
    }
    if args.max_evals == Some(0) {
        return Err(Failure::Input("--max-evals = 0: give at least 1".into()));
    }
    let checkpoint_path = args
        .checkpoint
        .clone()
        .unwrap_or_else(|| args.out.join("checkpoint.json"));
    let resume = read_checkpoint(&checkpoint_path, &space)?;
    let pool = thread_pool(args.threads)?;
    ensure_dir(&args.out).map_err(Failure::Output)?;
    if let Some(dir) = checkpoint_path.parent() {
        if !dir.as_os_str().is_empty() {
            ensure_dir(dir).map_err(Failure::Output)?;
        }
    }
    let max_evals = args.max_evals.unwrap_or(space.max_evals);
    let sink = progress_sink(max_evals, &checkpoint_path);
    let evaluator = match &population {
        Some(pop) => {
            let base_file = space.base_path.display().to_string();
            let make = || cuff_population::Robust::new(pop, &space.base, &base_file);
            let robust = in_pool(pool.as_ref(), make).map_err(input)?;
            Some(Arc::new(robust) as Arc<dyn cuff_optimise::Evaluator>)
        }
        None => None,
    };
    let opts = OptimiseOptions {
        max_evals: args.max_evals,
        resume,
        sink: Some(sink.clone()),
        evaluator,
    };
    let result = in_pool(pool.as_ref(), || optimise(&space, &opts)).map_err(input)?;
    sink.bar.finish_and_clear();
    if let Some(e) = sink.write_error.lock().ok().and_then(|w| w.clone()) {
        return Err(Failure::Output(anyhow::anyhow!("checkpoint: {e}")));
    }
    // the final checkpoint (the observer's last one precedes the last batch's bookkeeping)
    write_atomic(&checkpoint_path, result.checkpoint.to_json().as_bytes())
        .map_err(Failure::Output)?;

    let base_file = space.base_path.display().to_string();
    let ((scene_b, sol_b), (scene_a, sol_a)) =
        in_pool(pool.as_ref(), || solve_before_after(&space, &result))?;
    let m_b = metrics_of(&scene_b, &sol_b);
    let m_a = metrics_of(&scene_a, &sol_a);
    let (parameters, pareto_front) = (parameter_lines(&space, &result), pareto_front(&result));
    let summary = OptimiseSummary {
        space: args.space.display().to_string(),
        base_scene: base_file,
        solver: result.solver.clone(),
        termination: result.termination.to_string(),
        evaluations: result.evaluations,
        solved: result.solved,
        resumed_from_checkpoint: result.resumed,
        max_evals,
        search_fidelity: format!("{:?}", space.search_fidelity),
        before: design_summary(&m_b, &space, Some(&sol_b)),
        after: design_summary(&m_a, &space, Some(&sol_a)),
        search_before: design_summary(&result.before, &space, None),
        search_after: design_summary(&result.best, &space, None),
        best_score: result.best_score,
        rerank: rerank_line(&space, &result),
        parameters,
        pareto_front,
        population: match &population {
            Some(pop) => Some(robust_line(
                pop,
                &space,
                &result,
                &args.out,
                (!args.no_pictures, !args.no_report),
                pool.as_ref(),
            )?),
            None => None,
        },
        wall_seconds: t0.elapsed().as_secs_f64(),
    };
    if !args.no_report {
        let before = crate::run::summary::design_view(&scene_b, &sol_b);
        let after = crate::run::summary::design_view(&scene_a, &sol_a);
        crate::report::write_optimise(&args.out, &summary, &before, &after)
            .map_err(Failure::Output)?;
    } else {
        crate::report::remove_stale(&args.out).map_err(Failure::Output)?;
    }
    write_outputs(
        &args.out,
        &space,
        &result,
        (&scene_b, &sol_b),
        (&scene_a, &sol_a),
        &summary,
        !args.no_pictures,
    )
    .map_err(Failure::Output)?;
    print_summary(&summary, &space, &result);
    println!("\nwrote {}", args.out.join("summary.json").display());
    let met = match &summary.population {
        // the robust search's own constraints (the share fitted among them)
        Some(_) => summary.search_after.constraints_met,
        None => summary.after.constraints_met,
    };
    Ok(if met { 0 } else { 1 })
}

/// The base scene and the best design solved at the base scene's own fidelity.
#[allow(clippy::type_complexity)]
fn solve_before_after(
    space: &DesignSpace,
    result: &OptimiseResult,
) -> Result<((Scene, Solution), (Scene, Solution)), Failure> {
    let base_file = space.base_path.display().to_string();
    let scan = space.scan.as_ref();
    let before = solve_raw(&space.base, &base_file, &space.base_path, scan)?;
    let after = solve_raw(&result.best_design, "best.ron", &space.base_path, scan)?;
    Ok((before, after))
}

/// The checkpoint at `path` when there is one, checked against `space`.
fn read_checkpoint(path: &Path, space: &DesignSpace) -> Result<Option<Checkpoint>, Failure> {
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read {}: {e}", path.display())))?;
    Checkpoint::from_json(&text, &path.display().to_string(), space)
        .map(Some)
        .map_err(input)
}

/// The progress bar over `max_evals` evaluations, checkpointing to `checkpoint`.
fn progress_sink(max_evals: usize, checkpoint: &Path) -> Arc<Sink> {
    let bar = ProgressBar::new(max_evals as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} evaluations  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    Arc::new(Sink {
        bar,
        checkpoint: checkpoint.to_path_buf(),
        write_error: std::sync::Mutex::new(None),
    })
}

/// Each parameter at the base design and at the best one.
fn parameter_lines(space: &DesignSpace, result: &OptimiseResult) -> Vec<ParameterLine> {
    space
        .parameters
        .iter()
        .zip(space.values(&space.base_point()))
        .zip(space.values(&result.best_point))
        .map(|((p, b), a)| ParameterLine {
            name: p.name.clone(),
            before: value_json(&b),
            after: value_json(&a),
        })
        .collect()
}

/// The Pareto front's (worst peak kPa, worst CoP shift mm), empty outside Pareto mode.
fn pareto_front(result: &OptimiseResult) -> Vec<[f64; 2]> {
    result
        .pareto
        .iter()
        .map(|&i| {
            let m = &result.checkpoint.evaluations[i].metrics;
            [kpa(m.worst_peak_pressure_pa), mm(m.worst_cop_shift_m)]
        })
        .collect()
}

/// The base and best designs on every limb of the population, at the search's fidelity,
/// written to DIR/population_before/ and DIR/population_after/.
fn robust_line(
    pop: &cuff_population::Population,
    space: &DesignSpace,
    result: &OptimiseResult,
    out: &Path,
    (pictures, page): (bool, bool),
    pool: Option<&rayon::ThreadPool>,
) -> Result<RobustLine, Failure> {
    let file = space.base_path.display().to_string();
    let opts = cuff_population::RunOptions {
        shard: cuff_optimise::Shard::ALL,
        fidelity: None,
        custom_limbs: 0,
        rectify: None,
    };
    let mut summaries = Vec::with_capacity(2);
    for (tag, design) in [
        ("before", space.search_base()),
        ("after", space.search_design(&result.best_point)),
    ] {
        let go = || cuff_population::run(pop, &design, &file, opts, &|_, _| {});
        let rows = in_pool(pool, go);
        let mut meta = pop.meta(&design, &file, space.search_fidelity, 0);
        meta.design = format!("{} ({tag})", meta.design);
        let report = crate::population::files::Report::new(meta, rows);
        let dir = out.join(format!("population_{tag}"));
        crate::population::files::write_population(&dir, &report, pictures, page)
            .map_err(Failure::Output)?;
        summaries.push(report.summary);
    }
    let after = summaries
        .pop()
        .ok_or_else(|| input("no population summary"))?;
    let before = summaries
        .pop()
        .ok_or_else(|| input("no population summary"))?;
    Ok(RobustLine {
        population: pop.name.clone(),
        statistic: pop.statistic.word().to_string(),
        min_fitted: pop.min_fitted,
        search_limbs: pop.robust_limbs,
        limbs: pop.limbs,
        before,
        after,
    })
}

fn print_summary(s: &OptimiseSummary, space: &DesignSpace, r: &OptimiseResult) {
    let (choice, _) = resolve_solver(space);
    println!(
        "{} ({choice:?}): {} evaluations ({} run here, {} from the checkpoint), {}; {:.1} s",
        s.solver, s.evaluations, s.solved, s.resumed_from_checkpoint, s.termination, s.wall_seconds
    );
    println!(
        "{:<10} {:>16} {:>18} {:>16}",
        "", "worst peak kPa", "worst CoP shift mm", "constraints met"
    );
    for (name, d) in [("before", &s.before), ("after", &s.after)] {
        println!(
            "{:<10} {:>16.2} {:>18.2} {:>16}",
            name, d.worst_peak_pressure_kpa, d.worst_cop_shift_mm, d.constraints_met
        );
    }
    for (name, d) in [("before", &s.before), ("after", &s.after)] {
        if d.status != "solved" {
            println!("{name}: {}", d.status);
        }
    }
    if let Some(rr) = &s.rerank {
        println!(
            "re-ranked the search's best {} at {}: chose its #{} (score {:.2} there; its #1 \
             {:.2}), constraints met: {}",
            rr.designs,
            rr.fidelity,
            rr.chosen_rank,
            rr.score,
            rr.search_best_score,
            rr.constraints_met
        );
    }
    if s.after.status != "solved" {
        println!("no design of the search solved: nothing to compare");
    } else if s.before.worst_peak_pressure_kpa > 0.0 {
        println!(
            "worst peak pressure {:+.1} %",
            100.0 * (s.after.worst_peak_pressure_kpa / s.before.worst_peak_pressure_kpa - 1.0)
        );
    }
    if let Some(p) = &s.population {
        println!(
            "robust search on {} ({} of its {} limbs per design; {} over the limbs fitted, at least {:.0} % fitted):",
            p.population,
            p.search_limbs,
            p.limbs,
            p.statistic,
            100.0 * p.min_fitted
        );
        println!(
            "{:<10} {:>10} {:>16} {:>16} {:>16}",
            "", "fitted %", "P95 peak kPa", "max peak kPa", "P95 CoP mm"
        );
        for (name, d) in [("before", &p.before), ("after", &p.after)] {
            let f = |k: &str| d.figures.get(k).copied();
            println!(
                "{:<10} {:>10.1} {:>16.2} {:>16.2} {:>16.2}",
                name,
                100.0 * d.fitted_fraction,
                f("worst_peak_pressure_kpa").map_or(f64::NAN, |x| x.p95),
                f("worst_peak_pressure_kpa").map_or(f64::NAN, |x| x.max),
                f("worst_cop_shift_mm").map_or(f64::NAN, |x| x.p95)
            );
        }
    }
    for p in &s.parameters {
        println!("  {:<32} {} -> {}", p.name, p.before, p.after);
    }
    if !r.pareto.is_empty() {
        println!(
            "Pareto front: {} designs (summary.json pareto_front)",
            r.pareto.len()
        );
    }
}

fn write_outputs(
    dir: &Path,
    space: &DesignSpace,
    result: &OptimiseResult,
    before: (&Scene, &Solution),
    after: (&Scene, &Solution),
    summary: &OptimiseSummary,
    pictures: bool,
) -> Result<()> {
    // the summary last, the old one gone before the first new file lands
    crate::common::output::begin_outputs(dir, "summary.json")?;
    let mut best = result.best_design.clone();
    best_scene::rebase_scan(dir, space, &mut best);
    let ron = to_ron(&best).context("serialising best.ron")?;
    write_atomic(&dir.join("best.ron"), ron.as_bytes())?;
    best_scene::copy_gait_cycle(dir, space, &result.best_design)?;
    // every evaluated design, in the order the search asked for it, as sweep rows
    let mut csv = cuff_optimise::sweep::header(space);
    csv.push('\n');
    for (i, e) in result.checkpoint.evaluations.iter().enumerate() {
        csv.push_str(&cuff_optimise::sweep::row(space, i, &e.point, &e.metrics));
        csv.push('\n');
    }
    write_atomic(&dir.join("evaluations.csv"), csv.as_bytes())?;
    match crate::common::stl::stl_files(after.0) {
        Ok(files) => {
            for (file, bytes) in files {
                write_atomic(&dir.join(file), &bytes)?;
            }
        }
        Err(e) => anyhow::bail!("the best design cannot be meshed: {e}"),
    }
    if pictures {
        for (tag, (scene, sol)) in [("before", before), ("after", after)] {
            for c in &sol.cuffs {
                let title = format!(
                    "{} {tag} — {}: peak {:.1} kPa, {:.0} % active",
                    scene.name,
                    c.name,
                    kpa(c.metrics.peak_pa),
                    100.0 * c.metrics.active_area_fraction
                );
                let path = dir.join(format!("pressure_{tag}_{}.png", slug(&c.name)));
                write_atomic_with(&path, |tmp| {
                    crate::common::plot::pressure_map(tmp, c, &title)
                })?;
            }
            for c in scene.cuffs.iter() {
                let Some(surface) = c.conforming() else {
                    continue;
                };
                let title = format!("{} {tag} — {}: standoff from the skin", scene.name, c.name);
                let path = dir.join(format!("standoff_{tag}_{}.png", slug(&c.name)));
                write_atomic_with(&path, |tmp| {
                    crate::optimise::standoff_plot::standoff_map(tmp, surface, &title)
                })?;
            }
        }
    }
    let (scene, sol) = after;
    if !sol.spring_curves.is_empty() {
        crate::common::curves::write_spring_files(dir, &scene.name, &sol.spring_curves)?;
        if pictures {
            let title = format!("{} (optimised) — spring curves", scene.name);
            write_atomic_with(&dir.join("spring_curves.png"), |tmp| {
                crate::common::curves::spring_png(tmp, &sol.spring_curves, &title)
            })?;
        }
    }
    let json = serde_json::to_string_pretty(summary).context("serialising the summary")?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}
