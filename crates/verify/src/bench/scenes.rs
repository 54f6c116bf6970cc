//! (b) Scenes × model × resolution, where the presets sit on each front, and (c) the optional
//! blocks.

use super::*;

/// One scene solve against the same scene and model at the reference resolution.
#[derive(Debug, Clone, Serialize)]
pub struct SceneRow {
    /// The scene's file name.
    pub scene: String,
    /// The model asked for.
    pub model: String,
    /// The rung each cuff was solved with (differs from `model` for `Auto`).
    pub models_used: String,
    /// The resolution solved.
    pub resolution: String,
    /// The resolution the errors are measured against.
    pub reference_resolution: String,
    /// Cells over all cuffs.
    pub cells: usize,
    /// Whether the securing solve converged.
    pub converged: bool,
    /// Secured peak pressure over the cuffs (kPa).
    pub peak_kpa: f64,
    /// Sum of the cuffs' normal forces (N).
    pub force_n: f64,
    /// `peak/peak_ref − 1`.
    pub peak_error: f64,
    /// `F/F_ref − 1`.
    pub force_error: f64,
    /// `max(|peak_error|, |force_error|)`.
    pub error: f64,
    /// Median over `repeats` of parse-free validate + solve.
    pub time_ms: f64,
    /// Repeats timed.
    pub repeats: usize,
}

/// The cost of one optional block of a scene.
#[derive(Debug, Clone, Serialize)]
pub struct BlockRow {
    /// The scene's file name.
    pub scene: String,
    /// The resolution solved.
    pub resolution: String,
    /// `none`, `load_cases`, `spring_curves`, `sensors` or `all`.
    pub blocks: String,
    /// Wall time of validate + solve (ms).
    pub time_ms: f64,
    /// `time_ms` minus the time of the scene with no optional block.
    pub extra_ms: f64,
}

/// Where each preset sits on a scene model's front.
#[derive(Debug, Clone, Serialize)]
pub struct FrontRow {
    /// The scene's file name.
    pub scene: String,
    /// The model.
    pub model: String,
    /// The quickest resolution within 10 % of the reference (and its time).
    pub quickest_within_10pct: String,
    /// The quickest resolution within 2 %.
    pub quickest_within_2pct: String,
    /// The resolutions on the Pareto front (no other point both quicker and more accurate).
    pub pareto: Vec<String>,
}

/// Relative tolerance within which a cell size is a preset's size.
const PRESET_SIZE_REL_TOL: f64 = 1e-9;

/// A resolution of the scene study: a target cell size, applied to every cuff of a scene by the
/// presets' rule (so that one size means the same on cuffs of different arc length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSize {
    /// Cell size around the arc (mm).
    pub arc_mm: f64,
    /// Cell size along the axis (mm).
    pub axial_mm: f64,
}

impl CellSize {
    /// A cell size of `arc_mm × axial_mm`.
    pub const fn new(arc_mm: f64, axial_mm: f64) -> Self {
        CellSize { arc_mm, axial_mm }
    }
    pub(crate) fn metres(self) -> (f64, f64) {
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
            f.cell_size_m().is_some_and(|(a, b)| {
                (a - ds).abs() <= PRESET_SIZE_REL_TOL * a
                    && (b - dz).abs() <= PRESET_SIZE_REL_TOL * b
            })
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
pub fn scenes(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<SceneRow>, VerifyError> {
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
        let base = stripped(&read_scene(cfg, file)?);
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
                let used: Vec<&str> = sol.models.iter().map(|c| c.model.name()).collect();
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
pub fn optional_blocks(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<Vec<BlockRow>, VerifyError> {
    let file = SCENES[0];
    let full = read_scene(cfg, file)?;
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
