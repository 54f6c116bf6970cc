//! Speed against accuracy (issue 7): the cases that `cuff bench` and `cargo bench` both run.
//!
//! Six studies, each a list of rows with an error and a wall time:
//!
//! * **indentation** — every rung × {Fast, Balanced, Reference} on the finite-element cases of
//!   `fe_thin_layer.json` and on Hertz spheres; error `= max(|F/F_ref − 1|, |p/p_ref − 1|,
//!   |a/a_ref − 1|)` (force, peak pressure, contact half-width).
//! * **scenes** — each shipped scene, stripped of load cases, spring curves and sensors, × model
//!   × resolution (the presets and explicit `Cells` grids); error `= max(|peak/peak_ref − 1|,
//!   |F/F_ref − 1|)` against the same scene and model on the finest grid solved: `Reference`,
//!   unless its predicted time (the previous grid's, scaled by cells^1.2) exceeds the budget
//!   ([`Config::scene_budget_s`]; a quick run stops at `Balanced`); time = median of 3 repeats
//!   of `validate` + `secure` (1 for the finest grid, a solve predicted over 2 s, a quick run).
//! * **optional blocks** — the same scene with none, each one, and all of its optional blocks.
//! * **scale** — a one-cuff Winkler scene at growing cell counts; time, peak resident memory
//!   (`VmHWM`, reset per case through `/proc/self/clear_refs`) and the fitted exponent `t ∝ Nᵅ`.
//! * **Winkler evaluation** — one [`cuff_foundation::winkler::evaluate`] (gaps, pressures, net
//!   force and Jacobian) on a large grid at a secured pose, in ns per cell.
//! * **sweep** — designs per second of the optimiser's sweep at the space's fidelity.
//! * **presets over a design space** — the secured peak of [`SPACE_DESIGNS`] Latin-hypercube
//!   designs of `h3-shank-space.ron` (seed [`SPACE_SEED`], the space's search ramp, no load
//!   cases) at each of [`SPACE_SIZES`], against the same design at the finest: the two shipped
//!   scenes alone are two points of a family whose contact patches vary much more.
//!
//! This module measures and formats; it never prints (progress goes through a callback) and
//! writes no files.

use crate::validate::parse_fe_cases;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{auto, Body, Indenter};
use cuff_foundation::winkler;
use cuff_foundation::{Fidelity as LadderFidelity, Model};
use cuff_optimise::space::DesignSpace;
use cuff_optimise::sweep::{plan, sweep_csv, Sampling, Shard};
use cuff_strap::scene::{cell_counts_for_size, parse_scene, validate, Dof, Resolution, SceneFile};
use cuff_strap::solve::solve as solve_scene;
use cuff_strap::solution::Solution;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why the bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("cannot read {path}: {reason}")]
    Input { path: String, reason: String },
    #[error("case {case}: {reason}")]
    Case { case: String, reason: String },
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Config {
    /// A CI-sized run: fewer resolutions, `Balanced` as the scene reference, small scale cases.
    pub quick: bool,
    /// Where `h3-shank.ron`, `custom-shank.ron` and `h3-shank-space.ron` are.
    pub designs_dir: PathBuf,
    /// The text of a `fe_thin_layer.json`-shaped reference (the embedded one by default:
    /// [`crate::validate::FE_THIN_LAYER_JSON`]).
    pub fe_reference_json: String,
    /// Where that text came from, for messages.
    pub fe_reference_name: String,
    /// Threads for the sweep (the target is stated on 2 cores).
    pub sweep_threads: usize,
}

impl Config {
    /// Longest predicted solve the scene study attempts (s); finer grids are skipped.
    pub fn scene_budget_s(&self) -> f64 {
        if self.quick {
            2.0
        } else {
            30.0
        }
    }
}

/// One indentation solve against its reference.
#[derive(Debug, Clone, Serialize)]
pub struct IndentRow {
    pub case: String,
    /// `FE` or `Hertz`.
    pub reference: String,
    /// The rung; `Auto→X` names the one `Auto` picked.
    pub model: String,
    pub fidelity: String,
    pub force_error: f64,
    pub peak_error: f64,
    pub width_error: f64,
    /// Largest of the three, absolute.
    pub error: f64,
    pub time_ms: f64,
    /// The finite-element solve's wall time, where the reference has one.
    pub fe_wall_s: Option<f64>,
    /// `fe_wall_s / time`.
    pub speedup_vs_fe: Option<f64>,
}

/// One scene solve against the same scene and model at the reference resolution.
#[derive(Debug, Clone, Serialize)]
pub struct SceneRow {
    pub scene: String,
    pub model: String,
    /// The rung each cuff was solved with (differs from `model` for `Auto`).
    pub models_used: String,
    pub resolution: String,
    pub reference_resolution: String,
    pub cells: usize,
    pub converged: bool,
    pub peak_kpa: f64,
    pub force_n: f64,
    pub peak_error: f64,
    pub force_error: f64,
    /// `max(|peak_error|, |force_error|)`.
    pub error: f64,
    /// Median over `repeats` of parse-free validate + solve.
    pub time_ms: f64,
    pub repeats: usize,
}

/// The cost of one optional block of a scene.
#[derive(Debug, Clone, Serialize)]
pub struct BlockRow {
    pub scene: String,
    pub resolution: String,
    /// `none`, `load_cases`, `spring_curves`, `sensors` or `all`.
    pub blocks: String,
    pub time_ms: f64,
    /// `time_ms` minus the time of the scene with no optional block.
    pub extra_ms: f64,
}

/// One scale case.
#[derive(Debug, Clone, Serialize)]
pub struct ScaleRow {
    pub cells: usize,
    pub n_arc: usize,
    pub n_axial: usize,
    pub converged: bool,
    pub time_ms: f64,
    pub peak_kpa: f64,
    /// Peak resident memory of the process during this case (MiB), where Linux reports it.
    pub peak_rss_mib: Option<f64>,
}

/// Cost of one Winkler evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct EvalRow {
    pub cells: usize,
    pub active_cells: usize,
    pub threads: usize,
    pub repeats: usize,
    /// Median wall time of one evaluation divided by the number of cells.
    pub ns_per_cell: f64,
    pub ns_per_active_cell: f64,
}

/// Sweep throughput.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    pub space: String,
    pub fidelity: String,
    pub designs: usize,
    pub threads: usize,
    pub seconds: f64,
    pub designs_per_second: f64,
}

/// One cell size over the design-space sample (study g).
#[derive(Debug, Clone, Serialize)]
pub struct SpaceRow {
    pub size: String,
    /// Designs that converged at this size and at the reference size.
    pub designs: usize,
    /// Largest, 90th-percentile (nearest rank) and median `|peak / peak_ref − 1|` over them.
    pub worst_error: f64,
    pub p90_error: f64,
    pub median_error: f64,
    /// Median solve time (`secure`, ms).
    pub median_ms: f64,
}

/// Where each preset sits on a scene model's front.
#[derive(Debug, Clone, Serialize)]
pub struct FrontRow {
    pub scene: String,
    pub model: String,
    /// The quickest resolution within 10 % of the reference (and its time).
    pub quickest_within_10pct: String,
    /// The quickest resolution within 2 %.
    pub quickest_within_2pct: String,
    /// The resolutions on the Pareto front (no other point both quicker and more accurate).
    pub pareto: Vec<String>,
}

/// Everything measured.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub quick: bool,
    /// Logical cores of the machine; timings were taken while other jobs shared them.
    pub cores: usize,
    pub indentation: Vec<IndentRow>,
    pub scenes: Vec<SceneRow>,
    pub fronts: Vec<FrontRow>,
    pub optional_blocks: Vec<BlockRow>,
    pub scale: Vec<ScaleRow>,
    /// Least-squares `α` of `time ∝ cellsᵅ` over the scale rows.
    pub scale_exponent: f64,
    pub winkler_eval: Vec<EvalRow>,
    pub sweep: SweepRow,
    /// Study (g): the sizes over designs of `h3-shank-space.ron`.
    pub space_presets: Vec<SpaceRow>,
    /// Designs of the sample and the reference size of study (g).
    pub space_designs: usize,
    pub space_reference: String,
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
    match m {
        Model::Auto => "Auto",
        Model::Winkler => "Winkler",
        Model::Pasternak => "Pasternak",
        Model::LayeredElastic => "LayeredElastic",
        Model::HalfSpace => "HalfSpace",
    }
}

fn read_scene(dir: &Path, file: &str) -> Result<SceneFile, BenchError> {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).map_err(|e| BenchError::Input {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    parse_scene(&text, file).map_err(|e| BenchError::Case {
        case: file.into(),
        reason: e.to_string(),
    })
}

fn stripped(raw: &SceneFile) -> SceneFile {
    let mut s = raw.clone();
    s.load_cases.clear();
    s.spring_curves = None;
    s.sensors.clear();
    s
}

/// Validate and solve `raw` `repeats` times: (median seconds, last solution, cells).
fn timed_solve(
    raw: &SceneFile,
    file: &str,
    repeats: usize,
) -> Result<(f64, Solution, usize), BenchError> {
    timed_solve_at(raw, file, None, repeats)
}

/// As [`timed_solve`], with every cuff's grid set from a cell size when one is given (the
/// presets' rule, [`cell_counts_for_size`]; a preset's own size goes through the preset).
fn timed_solve_at(
    raw: &SceneFile,
    file: &str,
    size: Option<CellSize>,
    repeats: usize,
) -> Result<(f64, Solution, usize), BenchError> {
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
        let mut scene = validate(&raw, file).map_err(|e| BenchError::Case {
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
    let (sol, cells) = last.ok_or_else(|| BenchError::Case {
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

/// (a) Indentation: every rung × fidelity against FE and Hertz.
pub fn indentation(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<IndentRow>, BenchError> {
    let fe_cases = parse_fe_cases(&cfg.fe_reference_json, &cfg.fe_reference_name).map_err(|e| {
        BenchError::Input {
            path: cfg.fe_reference_name.clone(),
            reason: e.to_string(),
        }
    })?;
    // The FE wall times are not part of `FeCase`: read them beside it.
    let fe_wall: Vec<Option<f64>> =
        serde_json::from_str::<serde_json::Value>(&cfg.fe_reference_json)
            .ok()
            .and_then(|v| v.get("cases").and_then(|c| c.as_array()).cloned())
            .map(|cases| {
                cases
                    .iter()
                    .map(|c| c.get("fe_wall_s").and_then(|x| x.as_f64()))
                    .collect()
            })
            .unwrap_or_default();
    let fidelities: &[LadderFidelity] = if cfg.quick {
        &[LadderFidelity::Fast, LadderFidelity::Balanced]
    } else {
        &[
            LadderFidelity::Fast,
            LadderFidelity::Balanced,
            LadderFidelity::Reference,
        ]
    };
    let models = [
        Model::Winkler,
        Model::Pasternak,
        Model::LayeredElastic,
        Model::HalfSpace,
        Model::Auto,
    ];
    let repeats = if cfg.quick { 1 } else { 3 };
    // (case name, reference label, validated case builder input, reference (F, p, a), FE wall)
    struct Ref {
        name: String,
        label: &'static str,
        indenter: Indenter,
        body: Body,
        depth_m: f64,
        force: f64,
        p_max: f64,
        half_width: f64,
        fe_wall_s: Option<f64>,
    }
    let mut refs = Vec::new();
    for (i, fe) in fe_cases.iter().enumerate() {
        if cfg.quick && i % 4 != 0 {
            continue;
        }
        let case = fe.as_case(Model::Auto, LadderFidelity::Balanced);
        refs.push(Ref {
            name: fe.name.clone(),
            label: "FE",
            indenter: case.indenter,
            body: case.body,
            depth_m: fe.depth_m,
            force: fe.force_per_length_n_per_m,
            p_max: fe.p_max_pa,
            half_width: fe.contact_half_width_m,
            fe_wall_s: fe_wall.get(i).copied().flatten(),
        });
    }
    // Hertz spheres on half-spaces (Johnson §4.2): a = √(Rδ), F = 4/3 E* √R δ^{3/2},
    // p₀ = 3F/(2πa²), E* = E/(1 − ν²).
    for (name, r, d, e, nu) in [
        (
            "hertz_sphere_R100_d1_nu0.30",
            0.1_f64,
            1e-3_f64,
            1e6_f64,
            0.3_f64,
        ),
        ("hertz_sphere_R20_d0.2_nu0.45", 0.02, 2e-4, 2e5, 0.45),
    ] {
        let e_star: f64 = e / (1.0 - nu * nu);
        let a = (r * d).sqrt();
        let f = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
        refs.push(Ref {
            name: name.into(),
            label: "Hertz",
            indenter: Indenter::Sphere { radius_m: r },
            body: Body::HalfSpace {
                youngs_modulus_pa: e,
                poisson: nu,
            },
            depth_m: d,
            force: f,
            p_max: 1.5 * f / (std::f64::consts::PI * a * a),
            half_width: a,
            fe_wall_s: None,
        });
    }
    let mut rows = Vec::new();
    for r in &refs {
        progress(&format!("indentation: {}", r.name));
        for &fid in fidelities {
            for &model in &models {
                let case = ValidCase {
                    indenter: r.indenter,
                    body: r.body.clone(),
                    depth_m: r.depth_m,
                    model,
                    fidelity: fid,
                };
                let mut times = Vec::new();
                let mut solved = None;
                for _ in 0..repeats {
                    let t = Instant::now();
                    let s = solve_with(&case, model);
                    times.push(t.elapsed().as_secs_f64());
                    solved = Some(s);
                }
                // A rung that does not apply to the body (a layer rung on a half-space) is not
                // a point of the trade: skip it.
                let Some(Ok(s)) = solved else { continue };
                let label = if model == Model::Auto {
                    let (m, _) = auto::choose(&case.indenter, &case.body, case.depth_m, fid);
                    format!("Auto→{}", m.name())
                } else {
                    model.name().to_string()
                };
                let fe_err = rel(s.force, r.force);
                let pe = rel(s.p_max_pa, r.p_max);
                let we = rel(s.contact_half_width_m, r.half_width);
                let t = median(times);
                rows.push(IndentRow {
                    case: r.name.clone(),
                    reference: r.label.into(),
                    model: label,
                    fidelity: ladder_fidelity_name(fid).into(),
                    force_error: fe_err,
                    peak_error: pe,
                    width_error: we,
                    error: fe_err.abs().max(pe.abs()).max(we.abs()),
                    time_ms: t * 1e3,
                    fe_wall_s: r.fe_wall_s,
                    speedup_vs_fe: r.fe_wall_s.map(|w| w / t.max(1e-9)),
                });
            }
        }
    }
    Ok(rows)
}

/// The resolutions of the scene study, coarse to fine.
/// A resolution of the scene study: a target cell size, applied to every cuff of a scene by the
/// presets' rule (so that one size means the same on cuffs of different arc length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSize {
    pub arc_mm: f64,
    pub axial_mm: f64,
}

impl CellSize {
    pub const fn new(arc_mm: f64, axial_mm: f64) -> Self {
        CellSize { arc_mm, axial_mm }
    }
    fn metres(self) -> (f64, f64) {
        (self.arc_mm * 1e-3, self.axial_mm * 1e-3)
    }
    /// The preset whose cell size this is, if any.
    pub fn preset(self) -> Option<Resolution> {
        let (ds, dz) = self.metres();
        [
            Resolution::Fast,
            Resolution::Balanced,
            Resolution::Reference,
        ]
        .into_iter()
        .find(|&f| {
            f.cell_size_m()
                .is_some_and(|(a, b)| (a - ds).abs() <= 1e-9 * a && (b - dz).abs() <= 1e-9 * b)
        })
    }
    /// `2×5 mm`, with the preset's name when it is one (`2×5 mm (Balanced)`).
    pub fn label(self) -> String {
        let size = format!("{}×{} mm", self.arc_mm, self.axial_mm);
        match self.preset() {
            Some(f) => format!("{size} ({})", fidelity_name(f)),
            None => size,
        }
    }
}

/// The cell sizes (arc × axial, mm) of the scene study, coarse to fine; the finest is the
/// reference. They span the presets (the table marks which size is which preset) so that the
/// presets can be chosen from the measured front.
pub const SCENE_SIZES: [CellSize; 9] = [
    CellSize::new(8.0, 20.0),
    CellSize::new(6.0, 15.0),
    CellSize::new(4.0, 10.0),
    CellSize::new(3.0, 7.5),
    CellSize::new(2.0, 5.0),
    CellSize::new(1.0, 2.5),
    CellSize::new(0.5, 2.0),
    CellSize::new(1.0, 1.25),
    CellSize::new(0.125, 0.5),
];

/// The quick run's sizes (its reference is the finest of them).
pub const SCENE_SIZES_QUICK: [CellSize; 3] = [
    CellSize::new(4.0, 10.0),
    CellSize::new(2.0, 5.0),
    CellSize::new(1.0, 1.25),
];

fn scene_resolutions(quick: bool) -> &'static [CellSize] {
    if quick {
        &SCENE_SIZES_QUICK
    } else {
        &SCENE_SIZES
    }
}

/// The models of the scene study.
pub const SCENE_MODELS: [Model; 5] = [
    Model::Winkler,
    Model::Pasternak,
    Model::LayeredElastic,
    Model::HalfSpace,
    Model::Auto,
];

/// The shipped scenes of the studies.
pub const SCENES: [&str; 2] = ["h3-shank.ron", "custom-shank.ron"];

/// (b) Scenes × model × resolution against the same model's reference-resolution solve.
pub fn scenes(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<SceneRow>, BenchError> {
    let resolutions = scene_resolutions(cfg.quick);
    let finest = *resolutions.last().unwrap_or(&CellSize::new(0.125, 0.5));
    let scenes: &[&str] = if cfg.quick { &SCENES[..1] } else { &SCENES };
    let models: &[Model] = if cfg.quick {
        &[Model::Winkler, Model::Auto]
    } else {
        &SCENE_MODELS
    };
    let mut rows = Vec::new();
    for &file in scenes {
        let base = stripped(&read_scene(&cfg.designs_dir, file)?);
        for &model in models {
            // Coarse to fine; a grid whose predicted time (the last one's, scaled by cells^1.2)
            // exceeds the budget is skipped, and the finest grid solved is the reference.
            let mut results = Vec::new();
            let mut last: Option<(f64, usize)> = None;
            for &res in resolutions {
                let mut raw = base.clone();
                raw.model = Some(model);
                let cells_next = validate(&raw, file)
                    .map(|s| {
                        s.cuffs
                            .iter()
                            .map(|c| {
                                let (a, z) = cell_counts_for_size(&c.surface, res.metres());
                                a * z
                            })
                            .sum()
                    })
                    .unwrap_or(usize::MAX);
                let mut predicted = 0.0;
                if let Some((t_last, c_last)) = last {
                    predicted = t_last * (cells_next as f64 / c_last as f64).powf(1.2);
                    if predicted > cfg.scene_budget_s() {
                        progress(&format!(
                            "scenes: {file} {} {}: skipped (predicted {predicted:.0} s)",
                            model_name(model),
                            res.label()
                        ));
                        break;
                    }
                }
                // Long solves and the finest grid are timed once; the rest take a median of 3.
                let repeats = if cfg.quick || res == finest || predicted > 2.0 {
                    1
                } else {
                    3
                };
                let (t, sol, cells) = timed_solve_at(&raw, file, Some(res), repeats)?;
                progress(&format!(
                    "scenes: {file} {} {}: {cells} cells, {:.3} s",
                    model_name(model),
                    res.label(),
                    t
                ));
                last = Some((t, cells));
                let (peak, force) = peak_and_force(&sol);
                let used: Vec<&str> = sol.models.iter().map(|(m, _)| m.name()).collect();
                results.push((
                    res,
                    t,
                    cells,
                    sol.converged(),
                    peak,
                    force,
                    used.join("+"),
                    repeats,
                ));
            }
            let Some(&(ref_res, _, _, _, p_ref, f_ref, _, _)) = results.last() else {
                continue;
            };
            for (res, t, cells, conv, peak, force, used, repeats) in results {
                let pe = rel(peak, p_ref);
                let fe = rel(force, f_ref);
                rows.push(SceneRow {
                    scene: file.into(),
                    model: model_name(model).into(),
                    models_used: used,
                    resolution: res.label(),
                    reference_resolution: ref_res.label(),
                    cells,
                    converged: conv,
                    peak_kpa: peak * 1e-3,
                    force_n: force,
                    peak_error: pe,
                    force_error: fe,
                    error: pe.abs().max(fe.abs()),
                    time_ms: t * 1e3,
                    repeats,
                });
            }
        }
    }
    Ok(rows)
}

/// Where the presets sit on each scene model's front.
pub fn fronts(rows: &[SceneRow]) -> Vec<FrontRow> {
    let mut out = Vec::new();
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let k = (r.scene.clone(), r.model.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (scene, model) in keys {
        let pts: Vec<&SceneRow> = rows
            .iter()
            .filter(|r| r.scene == scene && r.model == model)
            .collect();
        let quickest = |tol: f64| {
            pts.iter()
                .filter(|r| r.error <= tol)
                .min_by(|a, b| a.time_ms.total_cmp(&b.time_ms))
                .map(|r| format!("{} ({:.1} ms)", r.resolution, r.time_ms))
                .unwrap_or_else(|| "none".into())
        };
        let pareto = pts
            .iter()
            .filter(|a| {
                !pts.iter().any(|b| {
                    b.time_ms <= a.time_ms
                        && b.error <= a.error
                        && (b.time_ms < a.time_ms || b.error < a.error)
                })
            })
            .map(|r| r.resolution.clone())
            .collect();
        out.push(FrontRow {
            quickest_within_10pct: quickest(0.10),
            quickest_within_2pct: quickest(0.02),
            pareto,
            scene,
            model,
        });
    }
    out
}

/// (c) The same scene with and without each optional block.
pub fn optional_blocks(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<BlockRow>, BenchError> {
    let file = SCENES[0];
    let full = read_scene(&cfg.designs_dir, file)?;
    let res = if cfg.quick {
        Resolution::Fast
    } else {
        Resolution::Balanced
    };
    let repeats = if cfg.quick { 1 } else { 3 };
    let none = stripped(&full);
    let mut variants = vec![("none", none.clone())];
    let mut v = none.clone();
    v.load_cases = full.load_cases.clone();
    variants.push(("load_cases", v));
    let mut v = none.clone();
    v.spring_curves = full.spring_curves.clone();
    variants.push(("spring_curves", v));
    let mut v = none.clone();
    v.sensors = full.sensors.clone();
    variants.push(("sensors", v));
    variants.push(("all", full.clone()));
    let mut rows: Vec<BlockRow> = Vec::new();
    for (name, mut raw) in variants {
        progress(&format!("optional blocks: {file} {name}"));
        raw.fidelity = res;
        let (t, _, _) = timed_solve(&raw, file, repeats)?;
        let base = rows.first().map(|r| r.time_ms).unwrap_or(t * 1e3);
        rows.push(BlockRow {
            scene: file.into(),
            resolution: fidelity_name(res),
            blocks: name.into(),
            time_ms: t * 1e3,
            extra_ms: t * 1e3 - base,
        });
    }
    Ok(rows)
}

/// The one-cuff scene of the scale and evaluation studies: the distal cuff of `h3-shank.ron`
/// with its strap, X and Y free, no optional block, Winkler.
fn one_cuff(cfg: &Config) -> Result<SceneFile, BenchError> {
    let mut raw = stripped(&read_scene(&cfg.designs_dir, SCENES[0])?);
    raw.cuffs.truncate(1);
    let keep = raw
        .cuffs
        .first()
        .map(|c| c.name.clone())
        .unwrap_or_default();
    raw.straps.retain(|s| s.cuff == keep);
    raw.free_dofs = Some(vec![Dof::X, Dof::Y]);
    raw.model = Some(Model::Winkler);
    raw.name = Some("one cuff (bench)".into());
    Ok(raw)
}

/// Peak resident memory (`VmHWM`) of this process in MiB, where Linux reports it.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Reset the peak-RSS mark (Linux: writing 5 to `/proc/self/clear_refs`); false when it cannot.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// (d) Scale: the one-cuff Winkler scene at growing cell counts.
pub fn scale(cfg: &Config, progress: &dyn Fn(&str)) -> Result<(Vec<ScaleRow>, f64), BenchError> {
    let base = one_cuff(cfg)?;
    let grids: &[(usize, usize)] = if cfg.quick {
        &[(100, 10), (200, 50)]
    } else {
        &[(200, 50), (632, 158), (2000, 500)]
    };
    let mut rows = Vec::new();
    for &(n_arc, n_axial) in grids {
        progress(&format!("scale: {} cells", n_arc * n_axial));
        let mut raw = base.clone();
        raw.fidelity = Resolution::Cells {
            arc: n_arc,
            axial: n_axial,
        };
        let reset = reset_peak_rss();
        let (t, sol, cells) = timed_solve(&raw, "one-cuff", 1)?;
        let (peak, _) = peak_and_force(&sol);
        rows.push(ScaleRow {
            cells,
            n_arc,
            n_axial,
            converged: sol.converged(),
            time_ms: t * 1e3,
            peak_kpa: peak * 1e-3,
            peak_rss_mib: if reset { peak_rss_mib() } else { None },
        });
    }
    Ok((rows.clone(), fit_exponent(&rows)))
}

/// Least-squares slope of `ln t` against `ln N`.
pub fn fit_exponent(rows: &[ScaleRow]) -> f64 {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| ((r.cells as f64).ln(), r.time_ms.max(1e-6).ln()))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return f64::NAN;
    }
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// (e) One Winkler evaluation on a large grid at the secured pose, with every thread and one.
pub fn winkler_eval(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<EvalRow>, BenchError> {
    progress("winkler evaluation");
    let mut raw = one_cuff(cfg)?;
    raw.fidelity = Resolution::Fast;
    let (_, sol, _) = timed_solve(&raw, "one-cuff", 1)?;
    let scene = validate(&raw, "one-cuff").map_err(|e| BenchError::Case {
        case: "one-cuff".into(),
        reason: e.to_string(),
    })?;
    let cuff = scene.cuffs.first().ok_or_else(|| BenchError::Case {
        case: "one-cuff".into(),
        reason: "no cuff".into(),
    })?;
    let (n_arc, n_axial) = if cfg.quick { (400, 250) } else { (1000, 250) };
    let grid = cuff
        .surface
        .grid(n_arc, n_axial)
        .map_err(|e| BenchError::Case {
            case: "one-cuff".into(),
            reason: e.to_string(),
        })?;
    let mut pressures = vec![0.0; grid.cells.len()];
    let repeats = if cfg.quick { 5 } else { 21 };
    let threads_all = rayon::current_num_threads();
    let mut rows = Vec::new();
    for threads in [threads_all, 1] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| BenchError::Case {
                case: "thread pool".into(),
                reason: e.to_string(),
            })?;
        let (t, active) = pool.install(|| {
            let mut times = Vec::with_capacity(repeats);
            let mut active = 0;
            for _ in 0..repeats {
                let t = Instant::now();
                let e = winkler::evaluate(
                    &scene.limb,
                    &grid,
                    cuff.k_pa_per_m,
                    &sol.pose,
                    &mut pressures,
                );
                times.push(t.elapsed().as_secs_f64());
                active = e.n_active;
            }
            (median(times), active)
        });
        let cells = grid.cells.len();
        rows.push(EvalRow {
            cells,
            active_cells: active,
            threads,
            repeats,
            ns_per_cell: t * 1e9 / cells as f64,
            ns_per_active_cell: t * 1e9 / active.max(1) as f64,
        });
    }
    Ok(rows)
}

/// (f) Designs per second of the optimiser's sweep (LHS, seed 1) over `h3-shank-space.ron`.
pub fn sweep(cfg: &Config, progress: &dyn Fn(&str)) -> Result<SweepRow, BenchError> {
    let path = cfg.designs_dir.join("h3-shank-space.ron");
    progress("sweep: h3-shank-space.ron");
    let space = DesignSpace::from_path(&path).map_err(|e| BenchError::Input {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let designs = if cfg.quick { 16 } else { 256 };
    let p = plan(
        &space,
        Sampling::Lhs {
            samples: designs,
            seed: 1,
        },
    )
    .map_err(|e| BenchError::Case {
        case: "sweep plan".into(),
        reason: e.to_string(),
    })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.sweep_threads.max(1))
        .build()
        .map_err(|e| BenchError::Case {
            case: "thread pool".into(),
            reason: e.to_string(),
        })?;
    let t = Instant::now();
    let csv = pool.install(|| sweep_csv(&space, &p, Shard { index: 1, count: 1 }, &|_, _| {}));
    let seconds = t.elapsed().as_secs_f64();
    let evaluated = csv.lines().count().saturating_sub(1);
    Ok(SweepRow {
        space: "h3-shank-space.ron".into(),
        fidelity: fidelity_name(space.search_fidelity),
        designs: evaluated,
        threads: cfg.sweep_threads.max(1),
        seconds,
        designs_per_second: evaluated as f64 / seconds.max(1e-9),
    })
}

/// Designs of study (g), and the seed of their Latin hypercube.
pub const SPACE_DESIGNS: usize = 24;
pub const SPACE_SEED: u64 = 7;

/// The cell sizes of study (g), coarse to fine; the finest is its reference.
pub const SPACE_SIZES: [CellSize; 9] = [
    CellSize::new(8.0, 20.0),
    CellSize::new(4.0, 10.0),
    CellSize::new(3.0, 7.5),
    CellSize::new(2.0, 5.0),
    CellSize::new(1.0, 2.5),
    CellSize::new(0.5, 2.0),
    CellSize::new(1.0, 1.25),
    CellSize::new(0.5, 1.25),
    CellSize::new(0.125, 0.5),
];

/// (g) Cell sizes over a sample of the design space (see the module docs).
pub fn space_presets(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<(Vec<SpaceRow>, usize, String), BenchError> {
    let path = cfg.designs_dir.join("h3-shank-space.ron");
    progress("presets over h3-shank-space.ron");
    let space = DesignSpace::from_path(&path).map_err(|e| BenchError::Input {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    let (designs, sizes): (usize, &[CellSize]) = if cfg.quick {
        (4, &SCENE_SIZES_QUICK)
    } else {
        (SPACE_DESIGNS, &SPACE_SIZES)
    };
    let p = plan(
        &space,
        Sampling::Lhs {
            samples: designs,
            seed: SPACE_SEED,
        },
    )
    .map_err(|e| BenchError::Case {
        case: "space plan".into(),
        reason: e.to_string(),
    })?;
    // per size: (|error|, ms) of every design that converged there and at the reference
    let mut per_size: Vec<Vec<(f64, f64)>> = vec![Vec::new(); sizes.len()];
    for u in &p.points {
        let mut raw = space.search_design(u);
        raw.load_cases.clear();
        raw.sensors.clear();
        let mut solved = Vec::with_capacity(sizes.len());
        for &sz in sizes {
            let (t, sol, _) = match timed_solve_at(&raw, "design", Some(sz), 1) {
                Ok(r) => r,
                Err(_) => break, // a design the space cannot build: left out
            };
            let (peak, _) = peak_and_force(&sol);
            solved.push((sol.converged(), peak, t * 1e3));
        }
        let Some(&(true, p_ref, _)) = solved.last().filter(|_| solved.len() == sizes.len()) else {
            continue;
        };
        for (k, &(conv, peak, ms)) in solved.iter().enumerate() {
            if conv {
                per_size[k].push((rel(peak, p_ref).abs(), ms));
            }
        }
    }
    let rows = sizes
        .iter()
        .zip(per_size)
        .map(|(sz, v)| SpaceRow {
            size: sz.label(),
            designs: v.len(),
            worst_error: v.iter().map(|x| x.0).fold(0.0, f64::max),
            p90_error: nearest_rank(v.iter().map(|x| x.0).collect(), 0.9),
            median_error: median(v.iter().map(|x| x.0).collect()),
            median_ms: median(v.iter().map(|x| x.1).collect()),
        })
        .collect();
    let reference = sizes.last().map(|s| s.label()).unwrap_or_default();
    Ok((rows, designs, reference))
}

/// Run every study.
pub fn run(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Report, BenchError> {
    let start = Instant::now();
    let indentation = indentation(cfg, progress)?;
    let (scale_rows, scale_exponent) = scale(cfg, progress)?;
    let winkler_eval = winkler_eval(cfg, progress)?;
    let optional_blocks = optional_blocks(cfg, progress)?;
    let sweep = sweep(cfg, progress)?;
    let scenes = scenes(cfg, progress)?;
    let fronts = fronts(&scenes);
    let (space_presets, space_designs, space_reference) = space_presets(cfg, progress)?;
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
        total_seconds: start.elapsed().as_secs_f64(),
    })
}

fn pct(x: f64) -> String {
    format!("{:+.2} %", 100.0 * x)
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "—".into())
}

/// The report as Markdown tables.
pub fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Measured on {} cores shared with other jobs (timings under load){}.\n",
        r.cores,
        if r.quick { "; quick run" } else { "" }
    );
    let _ = writeln!(
        s,
        "### Scenes: error against the same model on its finest grid solved (`ref`)\n"
    );
    let _ = writeln!(s, "| scene | model | rung | resolution | ref | cells | solve ms | peak kPa | peak err | force err | converged |");
    let _ = writeln!(s, "|---|---|---|---|---|---:|---:|---:|---:|---:|---|");
    for x in &r.scenes {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.1} | {:.2} | {} | {} | {} |",
            x.scene,
            x.model,
            x.models_used,
            x.resolution,
            x.reference_resolution,
            x.cells,
            x.time_ms,
            x.peak_kpa,
            pct(x.peak_error),
            pct(x.force_error),
            if x.converged { "yes" } else { "NO" }
        );
    }
    let _ = writeln!(s, "\n### Presets on each front\n");
    let _ = writeln!(
        s,
        "| scene | model | quickest within 10 % | quickest within 2 % | Pareto front |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for f in &r.fronts {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            f.scene,
            f.model,
            f.quickest_within_10pct,
            f.quickest_within_2pct,
            f.pareto.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "\n### Presets over {} designs of h3-shank-space.ron (|peak error| against {})\n",
        r.space_designs, r.space_reference
    );
    let _ = writeln!(
        s,
        "| cell size | designs | worst | 90th percentile | median | median ms |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for x in &r.space_presets {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} % | {:.2} % | {:.2} % | {:.1} |",
            x.size,
            x.designs,
            100.0 * x.worst_error,
            100.0 * x.p90_error,
            100.0 * x.median_error,
            x.median_ms
        );
    }
    let _ = writeln!(s, "\n### Indentation: error against FE / Hertz\n");
    let _ = writeln!(s, "| case | ref | model | fidelity | force err | peak err | width err | max err | ms | × faster than FE |");
    let _ = writeln!(s, "|---|---|---|---|---:|---:|---:|---:|---:|---:|");
    for x in &r.indentation {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} % | {:.2} | {} |",
            x.case,
            x.reference,
            x.model,
            x.fidelity,
            pct(x.force_error),
            pct(x.peak_error),
            pct(x.width_error),
            100.0 * x.error,
            x.time_ms,
            opt(x.speedup_vs_fe, 0)
        );
    }
    let _ = writeln!(s, "\n### Pay only for what the scene names\n");
    let _ = writeln!(
        s,
        "| scene | resolution | optional blocks | ms | extra ms |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---:|");
    for x in &r.optional_blocks {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} | {:+.1} |",
            x.scene, x.resolution, x.blocks, x.time_ms, x.extra_ms
        );
    }
    let _ = writeln!(
        s,
        "\n### Scale (one cuff, Winkler): time ∝ cells^{:.2}\n",
        r.scale_exponent
    );
    let _ = writeln!(
        s,
        "| cells | grid | solve ms | µs per cell | peak kPa | peak RSS MiB | converged |"
    );
    let _ = writeln!(s, "|---:|---|---:|---:|---:|---:|---|");
    for x in &r.scale {
        let _ = writeln!(
            s,
            "| {} | {}×{} | {:.1} | {:.2} | {:.2} | {} | {} |",
            x.cells,
            x.n_arc,
            x.n_axial,
            x.time_ms,
            x.time_ms * 1e3 / x.cells as f64,
            x.peak_kpa,
            opt(x.peak_rss_mib, 0),
            if x.converged { "yes" } else { "NO" }
        );
    }
    let _ = writeln!(
        s,
        "\n### Winkler evaluation (gaps, pressures, force, Jacobian)\n"
    );
    let _ = writeln!(
        s,
        "| cells | in contact | threads | ns per cell | ns per contacted cell |"
    );
    let _ = writeln!(s, "|---:|---:|---:|---:|---:|");
    for x in &r.winkler_eval {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} | {:.1} |",
            x.cells, x.active_cells, x.threads, x.ns_per_cell, x.ns_per_active_cell
        );
    }
    let w = &r.sweep;
    let _ = writeln!(s, "\n### Sweep\n");
    let _ = writeln!(
        s,
        "| space | fidelity | designs | threads | s | designs/s |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|");
    let _ = writeln!(
        s,
        "| {} | {} | {} | {} | {:.2} | {:.1} |",
        w.space, w.fidelity, w.designs, w.threads, w.seconds, w.designs_per_second
    );
    let _ = writeln!(s, "\nWhole bench: {:.1} s.", r.total_seconds);
    s
}

/// The report as CSV files `(file name, contents)`.
pub fn csv(r: &Report) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut s = String::from(
        "case,reference,model,fidelity,force_error,peak_error,width_error,error,time_ms,fe_wall_s,speedup_vs_fe\n",
    );
    for x in &r.indentation {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6},{},{}",
            x.case,
            x.reference,
            x.model,
            x.fidelity,
            x.force_error,
            x.peak_error,
            x.width_error,
            x.error,
            x.time_ms,
            opt(x.fe_wall_s, 3),
            opt(x.speedup_vs_fe, 1)
        );
    }
    out.push(("bench_indentation.csv".into(), s));
    let mut s = String::from(
        "scene,model,models_used,resolution,reference_resolution,cells,converged,peak_kpa,force_n,peak_error,force_error,error,time_ms,repeats\n",
    );
    for x in &r.scenes {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{:.6},{:.6},{:.6e},{:.6e},{:.6e},{:.3},{}",
            x.scene,
            x.model,
            x.models_used,
            x.resolution,
            x.reference_resolution,
            x.cells,
            x.converged,
            x.peak_kpa,
            x.force_n,
            x.peak_error,
            x.force_error,
            x.error,
            x.time_ms,
            x.repeats
        );
    }
    out.push(("bench_scenes.csv".into(), s));
    let mut s = String::from("scene,resolution,blocks,time_ms,extra_ms\n");
    for x in &r.optional_blocks {
        let _ = writeln!(
            s,
            "{},{},{},{:.3},{:.3}",
            x.scene, x.resolution, x.blocks, x.time_ms, x.extra_ms
        );
    }
    out.push(("bench_optional_blocks.csv".into(), s));
    let mut s = String::from("cells,n_arc,n_axial,converged,time_ms,peak_kpa,peak_rss_mib\n");
    for x in &r.scale {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.3},{:.6},{}",
            x.cells,
            x.n_arc,
            x.n_axial,
            x.converged,
            x.time_ms,
            x.peak_kpa,
            opt(x.peak_rss_mib, 1)
        );
    }
    out.push(("bench_scale.csv".into(), s));
    let mut s = String::from("cells,active_cells,threads,repeats,ns_per_cell,ns_per_active_cell\n");
    for x in &r.winkler_eval {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.3},{:.3}",
            x.cells, x.active_cells, x.threads, x.repeats, x.ns_per_cell, x.ns_per_active_cell
        );
    }
    out.push(("bench_winkler_eval.csv".into(), s));
    let mut s = String::from("size,designs,worst_error,p90_error,median_error,median_ms\n");
    for x in &r.space_presets {
        let _ = writeln!(
            s,
            "{},{},{:.6e},{:.6e},{:.6e},{:.3}",
            x.size, x.designs, x.worst_error, x.p90_error, x.median_error, x.median_ms
        );
    }
    out.push(("bench_space_presets.csv".into(), s));
    let w = &r.sweep;
    out.push((
        "bench_sweep.csv".into(),
        format!(
            "space,fidelity,designs,threads,seconds,designs_per_second\n{},{},{},{},{:.3},{:.3}\n",
            w.space, w.fidelity, w.designs, w.threads, w.seconds, w.designs_per_second
        ),
    ));
    out
}
