//! Study "population" (issue 16's speed targets, on 2 cores): one design on 100 limbs at Fast
//! (target ≤ 5 s), on 1 and 2 threads; a shape-model population (mesh synthesis and scan
//! loading per limb included); and the robust search of `h3-shank-space.ron` over 64 limbs
//! (target ≤ 2 min).

use crate::error::RobustError;
use cuff_optimise::space::DesignSpace;
use cuff_optimise::{optimise, OptimiseOptions, Shard};
use cuff_population::{run, Population, Robust, RunOptions};
use cuff_strap::scene::{LimbFile, Resolution, SceneFile, TissueFile};
use serde::Serialize;
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

/// The issue's target for 100 limbs × one design at Fast (s).
pub const POPULATION_TARGET_S: f64 = 5.0;
/// Its target for the robust search over 64 limbs (s).
pub const ROBUST_TARGET_S: f64 = 120.0;
/// Issue 23's target for the shape model's 40 limbs on the soft limb at the design's fidelity (s).
pub const SOFT_POPULATION_TARGET_S: f64 = 60.0;
/// The soft limb's tissue over the scan's own bones (E, ν): `h3-shank-tissue.ron`'s.
const SOFT_TISSUE: (f64, f64) = (50.0, 0.45);

/// What the study runs.
pub struct PopulationBench {
    /// An anthropometric population and its design `(file, scene)`.
    pub anthropometric: (Population, String, SceneFile),
    /// A shape-model population and its design, if any.
    pub shape_model: Option<(Population, String, SceneFile)>,
    /// The space of the robust search (its base is the anthropometric design).
    pub space: DesignSpace,
    /// A CI-sized run: 20 limbs, a 32-evaluation search over 8 limbs.
    pub quick: bool,
}

/// One population run.
#[derive(Debug, Clone, Serialize)]
pub struct PopulationRow {
    /// What was run.
    pub case: String,
    /// Limbs.
    pub limbs: usize,
    /// Worker threads.
    pub threads: usize,
    /// Wall time (s).
    pub wall_s: f64,
    /// Per limb (ms).
    pub per_limb_ms: f64,
    /// Share fitted.
    pub fitted_fraction: f64,
    /// The target it is held to (s), scaled to 100 limbs for the anthropometric run.
    pub target_s: Option<f64>,
}

/// The robust search's figures.
#[derive(Debug, Clone, Serialize)]
pub struct RobustRow {
    /// Limbs each design is scored on.
    pub limbs: usize,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Wall time (s), preparing the limbs included.
    pub wall_s: f64,
    /// Limb solves per second.
    pub solves_per_s: f64,
    /// Within [`ROBUST_TARGET_S`].
    pub within_target: bool,
    /// Why the search could not run, if it could not (serialised as its message).
    #[serde(serialize_with = "message")]
    pub error: Option<Arc<RobustError>>,
}

/// An optional error as its message (the report's JSON keeps a string or null).
fn message<S: serde::Serializer>(e: &Option<Arc<RobustError>>, s: S) -> Result<S::Ok, S::Error> {
    match e {
        Some(e) => s.collect_str(e),
        None => s.serialize_none(),
    }
}

/// The study's report.
#[derive(Debug, Clone, Serialize)]
pub struct PopulationReport {
    /// The population runs.
    pub runs: Vec<PopulationRow>,
    /// The robust search.
    pub robust: RobustRow,
}

fn timed_run(
    pop: &Population,
    file: &str,
    design: &SceneFile,
    (limbs, threads): (usize, usize),
    fidelity: Option<Resolution>,
) -> (f64, f64) {
    let mut p = pop.clone();
    p.limbs = limbs;
    let opts = RunOptions {
        shard: Shard::ALL,
        fidelity,
        custom_limbs: 0,
        rectify: None,
    };
    let t = Instant::now();
    let go = || run(&p, design, file, opts, &|_, _| {});
    let rows = match super::pool(threads) {
        Some(pl) => pl.install(go),
        None => go(),
    };
    let fitted = rows.iter().filter(|r| r.generic.outcome.holds()).count();
    (
        t.elapsed().as_secs_f64(),
        fitted as f64 / rows.len().max(1) as f64,
    )
}

/// Run the study (module docs); `progress` hears each case.
pub fn population_study(b: &PopulationBench, progress: &dyn Fn(&str)) -> PopulationReport {
    let mut runs = Vec::new();
    let (pop, file, design) = &b.anthropometric;
    let limbs = if b.quick { 20 } else { 100 };
    for threads in [1, 2] {
        progress(&format!(
            "{limbs} limbs of {} on {threads} threads",
            pop.name
        ));
        let (wall, fitted) = timed_run(pop, file, design, (limbs, threads), Some(Resolution::Fast));
        runs.push(PopulationRow {
            case: format!("{file} × {}", pop.name),
            limbs,
            threads,
            wall_s: wall,
            per_limb_ms: 1e3 * wall / limbs as f64,
            fitted_fraction: fitted,
            target_s: (threads == 2).then_some(POPULATION_TARGET_S * limbs as f64 / 100.0),
        });
    }
    if let Some((pop, file, design)) = &b.shape_model {
        // the rigid limb beside: the design's tissue removed, at Fast
        let limbs = if b.quick { 4 } else { 20 };
        let mut rigid = design.clone();
        if let LimbFile::Scan { tissue, .. } = &mut rigid.limb {
            *tissue = None;
        }
        progress(&format!("{limbs} rigid limbs of {} on 2 threads", pop.name));
        let (wall, fitted) = timed_run(pop, file, &rigid, (limbs, 2), Some(Resolution::Fast));
        runs.push(PopulationRow {
            case: format!("{file}, rigid limb (no tissue) × {} (Fast)", pop.name),
            limbs,
            threads: 2,
            wall_s: wall,
            per_limb_ms: 1e3 * wall / limbs as f64,
            fitted_fraction: fitted,
            target_s: None,
        });
        // the soft limb: tissue over each limb's own bones (the design's, or h3-shank-tissue's
        // when it has none), at the design's fidelity
        let limbs = if b.quick { 4 } else { pop.limbs };
        let mut soft = design.clone();
        if let LimbFile::Scan { tissue, .. } = &mut soft.limb {
            tissue.get_or_insert(TissueFile {
                material: None,
                youngs_modulus_kpa: Some(SOFT_TISSUE.0),
                poisson: Some(SOFT_TISSUE.1),
                thickness_mm: None,
                law: None,
                viscous: None,
            });
        }
        progress(&format!("{limbs} soft limbs of {} on 2 threads", pop.name));
        let (wall, fitted) = timed_run(pop, file, &soft, (limbs, 2), None);
        runs.push(PopulationRow {
            case: format!(
                "{file}, tissue over its bones × {} ({:?})",
                pop.name, soft.fidelity
            ),
            limbs,
            threads: 2,
            wall_s: wall,
            per_limb_ms: 1e3 * wall / limbs as f64,
            fitted_fraction: fitted,
            target_s: Some(SOFT_POPULATION_TARGET_S * limbs as f64 / 40.0),
        });
    }
    let mut space = b.space.clone();
    pop.make_robust(&mut space);
    let robust_limbs = if b.quick { 8 } else { 64 };
    let mut p = pop.clone();
    p.robust_limbs = robust_limbs.min(p.limbs);
    progress(&format!("robust search over {} limbs", p.robust_limbs));
    let t = Instant::now();
    let go = || -> Result<usize, RobustError> {
        let eval = Robust::new(&p, &space.base, file)?;
        let opts = OptimiseOptions {
            max_evals: b.quick.then_some(32),
            evaluator: Some(Arc::new(eval)),
            ..Default::default()
        };
        Ok(optimise(&space, &opts)?.solved)
    };
    let result = match super::pool(2) {
        Some(pl) => pl.install(go),
        None => go(),
    };
    let (solved, error) = match result {
        Ok(n) => (n, None),
        Err(e) => (0, Some(Arc::new(e))),
    };
    let wall = t.elapsed().as_secs_f64();
    PopulationReport {
        runs,
        robust: RobustRow {
            limbs: p.robust_limbs,
            evaluations: solved,
            wall_s: wall,
            solves_per_s: (solved * p.robust_limbs) as f64 / wall.max(1e-9),
            within_target: error.is_none() && wall <= ROBUST_TARGET_S,
            error,
        },
    }
}

/// The study as Markdown tables.
pub fn markdown_population(md: &mut String, r: &PopulationReport) {
    let _ = writeln!(md, "## Populations (issue 16)\n");
    let _ = writeln!(
        md,
        "| case | limbs | threads | wall s | per limb ms | fitted % | target s |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|");
    for x in &r.runs {
        let target = x.target_s.map_or("-".to_string(), |t| {
            format!("{t:.1} ({})", if x.wall_s <= t { "met" } else { "missed" })
        });
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {:.1} | {:.1} | {target} |",
            x.case,
            x.limbs,
            x.threads,
            x.wall_s,
            x.per_limb_ms,
            100.0 * x.fitted_fraction
        );
    }
    let b = &r.robust;
    let _ = writeln!(
        md,
        "\nrobust search of h3-shank-space.ron over {} limbs: {} designs in {:.1} s ({:.0} limb solves/s; target {ROBUST_TARGET_S} s: {})",
        b.limbs,
        b.evaluations,
        b.wall_s,
        b.solves_per_s,
        if b.within_target { "met" } else { "missed" }
    );
    if let Some(e) = &b.error {
        let _ = writeln!(md, "\nthe robust search could not run: {e}");
    }
}
