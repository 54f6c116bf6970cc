//! Speed against accuracy (issue 7): the cases that `cuff bench` and `cargo bench` both run.
//!
//! The studies, each a list of rows with an error and a wall time:
//!
//! * **indentation** — every rung × {Fast, Balanced, Reference} on the finite-element cases of
//!   `fe_thin_layer.json` and on Hertz spheres; error `= max(|F/F_ref − 1|, |p/p_ref − 1|,
//!   |a/a_ref − 1|)` (force, peak pressure, contact half-width).
//! * **scenes** — each shipped scene, stripped of load cases, spring curves and sensors, × model
//!   × resolution (the presets and explicit `Cells` grids); error `= max(|peak/peak_ref − 1|,
//!   |F/F_ref − 1|)` against the same scene and model on the finest grid solved: `Reference`,
//!   unless its predicted time (the previous grid's, scaled by cells^1.2) exceeds the budget
//!   (30 s, 2 s in a quick run; a quick run stops at `Balanced`); time = median of 3 repeats
//!   of `validate` + `secure` (1 for the finest grid, a solve predicted over 2 s, a quick run).
//! * **optional blocks** — the same scene with none, each one, and all of its optional blocks.
//! * **scale** — a one-cuff Winkler scene at growing cell counts; time, peak resident memory
//!   (through the caller's [`MemoryProbe`]; the CLI's reads `VmHWM`, reset per case through
//!   `/proc/self/clear_refs`) and the fitted exponent `t ∝ Nᵅ`.
//! * **Winkler evaluation** — one [`cuff_foundation::ladder::winkler::cell_contact::evaluate`] (gaps, pressures, net
//!   force and Jacobian) on a large grid at a secured pose, in ns per cell.
//! * **sweep** — designs per second of the optimiser's sweep at the space's fidelity.
//! * **presets over a design space** — the secured peak of [`SPACE_DESIGNS`] Latin-hypercube
//!   designs of `h3-shank-space.ron` (seed [`SPACE_SEED`], the space's search ramp, no load
//!   cases) at each of [`SPACE_SIZES`], against the same design at the finest: the two shipped
//!   scenes alone are two points of a family whose contact patches vary much more.
//! * **scans** ([`scan_loading`], [`scan_securing`], [`scan_scene`]) — reading and preparing
//!   the OpenLimbTT limb and a synthetic 10⁶-triangle scan stage by stage; securing each scene
//!   on a triangulated scan of its analytic limb against the analytic limb, per fidelity; and
//!   `openlimb-generic.ron` end to end (see the `scan` module).
//! * **tissue** ([`tissue()`]) — the soft-tissue rung on `h3-shank-tissue.ron`: preparing each
//!   cross-section, the secured scene, and the FE case of `fe_tissue.json` solved directly
//!   beside the condensed rung (see the `tissue` module).
//! * **gait** ([`gait()`]) — a 10-cycle gait at 100 Hz on `h3-shank.ron`: the sequence's cost
//!   and its cost per step, with the sensor's `.asf` formatted (see the `gait` module).
//! * **population** ([`population_study`], `--study population` only) — one design on 100
//!   limbs, a shape-model population, and the robust search over 64 limbs.
//!
//! This module measures and formats; it never prints (progress goes through a callback) and
//! writes no files.

use crate::validate::parse_fe_cases;
use crate::VerifyError;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::winkler::cell_contact as winkler;
use cuff_foundation::ladder::{auto, Body, Indenter};
use cuff_foundation::{Fidelity as LadderFidelity, Model};
use cuff_optimise::space::DesignSpace;
use cuff_optimise::sweep::{plan, sweep_csv, Sampling, Shard};
use cuff_strap::scene::{cell_counts_for_size, parse_scene, validate, Dof, Resolution, SceneFile};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve as solve_scene;
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

mod gait;
mod indentation;
mod population;
mod report;
mod scale;
mod scan;
mod scenes;
mod space;
mod tissue;
mod tissue_loops;

pub use gait::{gait, markdown_gait, GaitReport, GaitRow, GAIT_TARGET_S};
pub use indentation::{indentation, IndentRow};
pub use population::{
    markdown_population, population_study, PopulationBench, PopulationReport, PopulationRow,
    RobustRow, POPULATION_TARGET_S, ROBUST_TARGET_S,
};
pub use report::{csv, markdown};
pub use scale::{scale, winkler_eval, EvalRow, ScaleRow};
pub use scan::{
    analytic_scan, scan_loading, scan_scene, scan_securing, ScanLoadRow, ScanSceneRow,
    ScanSecureRow, LOAD_REPEATS, OPENLIMB_TARGET_S, PEAK_DIFFERENCE_TARGET, SCAN_CHORD_M,
    SCAN_OVERHANG_M, SCAN_ROW_M, SECURE_BUDGET_S, SECURE_RATIO_TARGET, SECURE_REPEATS,
    SYNTHETIC_TRIANGLES, SYNTHETIC_TRIANGLES_QUICK, TARGET_S_PER_MILLION,
};
pub use scenes::{
    fronts, optional_blocks, scenes, BlockRow, CellSize, FrontRow, SceneRow, SCENES, SCENE_MODELS,
    SCENE_SIZES, SCENE_SIZES_QUICK,
};
pub use space::{space_presets, sweep, SpaceRow, SweepRow, SPACE_DESIGNS, SPACE_SEED, SPACE_SIZES};
pub use tissue::{
    markdown_tissue, tissue, TissueFeRow, TissuePrepRow, TissueReport, TissueSceneRow,
    FE_RATIO_TARGET, PREPARE_TARGET_S, SECURE_TARGET_S, TISSUE_REPEATS, TISSUE_SCENE,
};
pub use tissue_loops::{
    TissueLoopRow, SCAN_SECURED_TARGET_S, SOFT_GAIT_STEPS, SOFT_GAIT_TARGET_S, WHOLE_SCENE_TARGET_S,
};

/// The scale study's memory probe, supplied by the caller so that the library reads no file (the
/// CLI reads Linux's `/proc/self`).
#[derive(Debug, Clone, Copy)]
pub struct MemoryProbe {
    /// Reset the peak-memory mark before a case; false when it cannot (the case then reports no
    /// peak).
    pub reset_peak: fn() -> bool,
    /// Peak resident memory since the reset (MiB), where the platform reports it.
    pub peak_mib: fn() -> Option<f64>,
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Config {
    /// A CI-sized run: fewer resolutions, `Balanced` as the scene reference, small scale cases.
    pub quick: bool,
    /// `(file name, RON text)` of the scenes of the studies, [`SCENES`] (the CLI embeds the
    /// shipped ones, or reads them from `--designs DIR`).
    pub scenes: Vec<(String, String)>,
    /// The validated design space of the sweep and space studies (`h3-shank-space.ron`).
    pub space: DesignSpace,
    /// The text of a `fe_thin_layer.json`-shaped reference (the embedded one by default:
    /// [`crate::validate::FE_THIN_LAYER_JSON`]).
    pub fe_reference_json: String,
    /// Where that text came from, for messages.
    pub fe_reference_name: String,
    /// How the scale study reads the process's peak memory; `None` leaves that column empty.
    pub memory: Option<MemoryProbe>,
    /// Threads for the sweep (the issue's target is stated on 2 cores).
    pub sweep_threads: usize,
    /// The binary STL (mm) of the OpenLimbTT mean limb
    /// (`designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl`, which the CLI embeds), for
    /// the scan studies; empty skips its rows.
    pub openlimb_stl: Vec<u8>,
    /// `(file name, RON text)` of a scene on that limb (`openlimb-generic.ron`), timed end to
    /// end; `None` skips it.
    pub openlimb_scene: Option<(String, String)>,
    /// `(file name, RON text)` of the soft-tissue scene of the tissue study
    /// ([`TISSUE_SCENE`]); `None` skips the study.
    pub tissue_scene: Option<(String, String)>,
    /// `(file name, RON text, cycle CSV text)` of the gait study's scene (`h3-shank.ron` and
    /// `gait/h3-cycle.csv`); `None` skips the study.
    pub gait_scene: Option<(String, String, String)>,
    /// A validated design space whose base has soft tissue (`h3-shank-tissue-space.ron`), for
    /// the tissue study's optimise row; `None` skips the row.
    pub tissue_space: Option<DesignSpace>,
}

/// A pool of `n` threads (`None` when the system refuses one: the caller runs on its own).
pub(crate) fn pool(n: usize) -> Option<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().ok()
}

impl Config {
    /// Longest predicted solve the scene study attempts (s); finer grids are skipped.
    pub(crate) fn scene_budget_s(&self) -> f64 {
        if self.quick {
            2.0
        } else {
            30.0
        }
    }
}

/// Everything measured.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// A quick (CI-sized) run.
    pub quick: bool,
    /// Logical cores of the machine; timings were taken while other jobs shared them.
    pub cores: usize,
    /// Study (a): indentation against FE and Hertz.
    pub indentation: Vec<IndentRow>,
    /// Study (b): scenes × model × resolution.
    pub scenes: Vec<SceneRow>,
    /// Where the presets sit on each scene model's front.
    pub fronts: Vec<FrontRow>,
    /// Study (c): the optional blocks.
    pub optional_blocks: Vec<BlockRow>,
    /// Study (d): the scale cases.
    pub scale: Vec<ScaleRow>,
    /// Least-squares `α` of `time ∝ cellsᵅ` over the scale rows.
    pub scale_exponent: f64,
    /// Study (e): one Winkler evaluation.
    pub winkler_eval: Vec<EvalRow>,
    /// Study (f): the sweep's throughput.
    pub sweep: SweepRow,
    /// Study (g): the sizes over designs of `h3-shank-space.ron`.
    pub space_presets: Vec<SpaceRow>,
    /// Designs of the sample and the reference size of study (g).
    pub space_designs: usize,
    /// The reference size of study (g).
    pub space_reference: String,
    /// Study (h): reading and preparing scans.
    pub scan_loading: Vec<ScanLoadRow>,
    /// Study (i): securing on a scan against its analytic limb.
    pub scan_securing: Vec<ScanSecureRow>,
    /// Study (j): a scanned-limb scene end to end.
    pub scan_scene: Option<ScanSceneRow>,
    /// Study (k): the soft-tissue rung's costs.
    pub tissue: Option<TissueReport>,
    /// Study (l): a gait sequence's cost.
    pub gait: Option<GaitReport>,
    /// Wall time of the whole run (s).
    pub total_seconds: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The `q`-quantile by nearest rank: the `⌈q n⌉`-th smallest (NaN for no values).
fn nearest_rank(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    // The cast saturates (NaN → 0) and the clamp keeps k in 1..=len; `get` answers NaN for no
    // values.
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len().max(1));
    v.get(k - 1).copied().unwrap_or(f64::NAN)
}

fn rel(value: f64, reference: f64) -> f64 {
    value / reference - 1.0
}

fn fidelity_name(f: Resolution) -> String {
    match f {
        Resolution::Fast => "Fast".into(),
        Resolution::Balanced => "Balanced".into(),
        Resolution::Reference => "Reference".into(),
        Resolution::Cells { arc, axial } => format!("Cells({arc}x{axial})"),
    }
}

fn ladder_fidelity_name(f: LadderFidelity) -> &'static str {
    f.name()
}

fn model_name(m: Model) -> &'static str {
    m.name()
}

/// The scene `file` of [`Config::scenes`], parsed, without its gait sequence.
fn read_scene(cfg: &Config, file: &str) -> Result<SceneFile, VerifyError> {
    let text = cfg
        .scenes
        .iter()
        .find(|(name, _)| name == file)
        .map(|(_, text)| text)
        .ok_or_else(|| VerifyError::Input {
            path: file.to_owned(),
            reason: "the bench was given no such scene".to_owned(),
        })?;
    let mut raw = parse_scene(text, file).map_err(|e| VerifyError::Case {
        case: file.into(),
        reason: e.to_string(),
    })?;
    // the static studies time the secured state and its load cases; the gait study has its own
    raw.gait = None;
    Ok(raw)
}

/// A study case that could not be run, and why.
fn case_err(case: &str, e: impl std::fmt::Display) -> VerifyError {
    VerifyError::Case {
        case: case.to_owned(),
        reason: e.to_string(),
    }
}

fn stripped(raw: &SceneFile) -> SceneFile {
    let mut s = raw.clone();
    s.load_cases.clear();
    s.spring_curves = None;
    s.sensors.clear();
    s.gait = None;
    s
}

/// Validate and solve `raw` `repeats` times: (median seconds, last solution, cells).
fn timed_solve(
    raw: &SceneFile,
    file: &str,
    repeats: usize,
) -> Result<(f64, Solution, usize), VerifyError> {
    timed_solve_at(raw, file, None, repeats)
}

/// As [`timed_solve`], with every cuff's grid set from a cell size when one is given (the
/// presets' rule, [`cell_counts_for_size`]; a preset's own size goes through the preset).
fn timed_solve_at(
    raw: &SceneFile,
    file: &str,
    size: Option<CellSize>,
    repeats: usize,
) -> Result<(f64, Solution, usize), VerifyError> {
    let mut raw = raw.clone();
    let explicit = match size {
        Some(sz) => match sz.preset() {
            Some(f) => {
                raw.fidelity = f;
                None
            }
            None => Some(sz),
        },
        None => None,
    };
    let mut times = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let mut scene = validate(&raw, file).map_err(|e| VerifyError::Case {
            case: file.into(),
            reason: e.to_string(),
        })?;
        if let Some(sz) = explicit {
            for c in &mut scene.cuffs {
                (c.n_arc, c.n_axial) = cell_counts_for_size(&c.surface, sz.metres());
            }
            // an explicit grid is `Cells` to the model ladder (its Balanced tolerances)
            scene.fidelity = LadderFidelity::Balanced;
        }
        let sol = solve_scene(&scene);
        times.push(t.elapsed().as_secs_f64());
        last = Some((sol, scene.total_cells()));
    }
    let (sol, cells) = last.ok_or_else(|| VerifyError::Case {
        case: file.into(),
        reason: "no repeat ran".into(),
    })?;
    Ok((median(times), sol, cells))
}

fn peak_and_force(sol: &Solution) -> (f64, f64) {
    let peak = sol
        .cuffs
        .iter()
        .map(|c| c.metrics.peak_pa)
        .fold(0.0, f64::max);
    let force = sol.cuffs.iter().map(|c| c.metrics.normal_force_sum_n).sum();
    (peak, force)
}

/// Run every study.
pub fn run(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Report, VerifyError> {
    let start = Instant::now();
    let indentation = indentation(cfg, progress)?;
    let (scale_rows, scale_exponent) = scale(cfg, progress)?;
    let winkler_eval = winkler_eval(cfg, progress)?;
    let optional_blocks = optional_blocks(cfg, progress)?;
    let sweep = sweep(cfg, progress)?;
    let scenes = scenes(cfg, progress)?;
    let fronts = fronts(&scenes);
    let (space_presets, space_designs, space_reference) = space_presets(cfg, progress)?;
    let scan_loading = scan_loading(cfg, progress)?;
    let scan_securing = scan_securing(cfg, progress)?;
    let scan_scene = scan_scene(cfg, progress)?;
    let tissue = tissue(cfg, progress)?;
    let gait = gait(cfg, progress)?;
    Ok(Report {
        quick: cfg.quick,
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        indentation,
        scenes,
        fronts,
        optional_blocks,
        scale: scale_rows,
        scale_exponent,
        winkler_eval,
        space_presets,
        space_designs,
        space_reference,
        sweep,
        scan_loading,
        scan_securing,
        scan_scene,
        tissue,
        gait,
        total_seconds: start.elapsed().as_secs_f64(),
    })
}
