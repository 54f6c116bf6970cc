//! The loops that need the soft limb (issue 23, point 3), each beside the same job on the rigid
//! limb (the scene with its `tissue` block removed: the skin is then rigid under the foam):
//!
//! * **whole scene** — `h3-shank-tissue.ron` as shipped: securing, its load cases, spring
//!   curves and sensor, at Balanced (target ≤ 5 s);
//! * **scan secured** — the OpenLimbTT mean limb of [`Config::openlimb_scene`] with tissue over
//!   the scan's own bones (E 50 kPa, ν 0.45, as `h3-shank-tissue.ron`), load cases, curves and
//!   sensors stripped, secured at Balanced (target ≤ 1 s; the scan's loading is not counted);
//! * **gait** — the same scene without load cases, curves and sensor, its cuffs' foam given the
//!   viscous branch of `h3-shank.ron`'s (the same EVA), walking `h3-shank.ron`'s gait block
//!   (10 cycles, 4 500 steps at 100 Hz; one cycle in a quick run) at Balanced (target ≤ 30 s for
//!   4 500 steps; a quick run reports the per-step cost times 4 500).
//!
//! * **optimise** — [`Config::tissue_space`] (`h3-shank-tissue-space.ron`: the parameters of
//!   `h3-shank-space.ron` on `h3-shank-tissue.ron`) searched with its own budget (200
//!   evaluations) at its fidelity (Fast) on 2 threads; a quick run stops at 40 evaluations (the swarm's first 28 and a step) and
//!   reports the time per evaluation times 200 (target ≤ 2 min for 200). The rigid limb's
//!   search is the same space on the base with its tissue removed.
//!
//! Wall times are reported, never asserted.

use super::{case_err, fidelity_name, stripped, Config};
use crate::VerifyError;
use cuff_foundation::SolveStatus;
use cuff_optimise::{optimise, DesignSpace, EvalStatus, OptimiseOptions};
use cuff_strap::scene::scan::load_scan;
use cuff_strap::scene::{
    parse_scene, validate_inputs, validate_with, LimbFile, Resolution, SceneFile, TissueFile,
};
use cuff_strap::solve::solve as solve_scene;
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// The target on the whole shipped tissue scene at Balanced (s).
pub const WHOLE_SCENE_TARGET_S: f64 = 5.0;
/// The target on securing the OpenLimbTT scan with tissue at Balanced (s).
pub const SCAN_SECURED_TARGET_S: f64 = 1.0;
/// The target on 200 evaluations of a space whose base has soft tissue (s).
pub const SOFT_OPTIMISE_TARGET_S: f64 = 120.0;
/// Evaluations the optimise target is stated for.
pub const SOFT_OPTIMISE_EVALS: usize = 200;
/// The target on a 4 500-step gait sequence on the soft limb at Balanced (s).
pub const SOFT_GAIT_TARGET_S: f64 = 30.0;
/// Steps the gait target is stated for.
pub const SOFT_GAIT_STEPS: usize = 4500;

/// One loop on the soft limb beside the rigid one.
#[derive(Debug, Clone, Serialize)]
pub struct TissueLoopRow {
    /// What was run.
    pub job: String,
    /// Fidelity.
    pub fidelity: String,
    /// On the soft limb: wall time (ms), scaled to the target's size where the run was smaller.
    pub soft_ms: f64,
    /// On the rigid limb, the same (ms).
    pub rigid_ms: f64,
    /// `soft / rigid`.
    pub ratio: f64,
    /// Gait steps run (0 for a scene without a sequence).
    pub steps: usize,
    /// Whether every solve converged (and the sequence ran to its end) on the soft limb.
    pub converged: bool,
    /// The target (ms).
    pub target_ms: f64,
}

/// The scene with its tissue block removed (the rigid limb).
fn rigid(raw: &SceneFile) -> SceneFile {
    let mut r = raw.clone();
    match &mut r.limb {
        LimbFile::Limb { tissue, .. } | LimbFile::Scan { tissue, .. } => *tissue = None,
    }
    r
}

/// `validate` + `solve` once: seconds, converged (and the sequence, if any, to its end), steps.
fn run(raw: &SceneFile, file: &str, csv: Option<&str>) -> Result<(f64, bool, usize), VerifyError> {
    let t = Instant::now();
    let scene = validate_inputs(raw, file, None, csv).map_err(|e| case_err(file, e))?;
    let sol = solve_scene(&scene);
    let s = t.elapsed().as_secs_f64();
    let (walked, steps) = match &sol.gait {
        Some(g) => (g.status == SolveStatus::Converged, g.steps.len()),
        None => (true, 0),
    };
    Ok((s, sol.converged() && walked, steps))
}

/// The soft-gait scene: `tissue` stripped, its cuffs' foam that of `gait_base`'s cuff of the same
/// name (with its viscous branch), `gait_base`'s gait block with `cycles`.
fn soft_gait(
    tissue: &SceneFile,
    gait_base: &SceneFile,
    cycles: usize,
) -> Result<SceneFile, VerifyError> {
    let mut raw = stripped(tissue);
    for c in &mut raw.cuffs {
        let twin = gait_base
            .cuffs
            .iter()
            .find(|g| g.name == c.name)
            .ok_or_else(|| {
                case_err(
                    "soft gait",
                    format!("no cuff {:?} in the gait scene", c.name),
                )
            })?;
        c.foam = twin.foam.clone();
    }
    let mut gait = gait_base
        .gait
        .clone()
        .ok_or_else(|| case_err("soft gait", "the gait scene has no gait block"))?;
    gait.cycles = Some(cycles);
    raw.gait = Some(gait);
    raw.fidelity = Resolution::Balanced;
    Ok(raw)
}

/// The loops' rows (module docs); empty without both [`Config::tissue_scene`] and
/// [`Config::gait_scene`].
pub fn tissue_loops(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<Vec<TissueLoopRow>, VerifyError> {
    let (Some((file, text)), Some((gfile, gtext, csv))) = (&cfg.tissue_scene, &cfg.gait_scene)
    else {
        return Ok(Vec::new());
    };
    let tissue = parse_scene(text, file).map_err(|e| case_err(file, e))?;
    let gait_base = parse_scene(gtext, gfile).map_err(|e| case_err(gfile, e))?;
    let mut rows = Vec::new();
    let mut whole = tissue.clone();
    whole.fidelity = Resolution::Balanced;
    let (soft, ok, _) = run(&whole, file, None)?;
    let (hard, _, _) = run(&rigid(&whole), file, None)?;
    progress(&format!("tissue: whole scene Balanced: {:.1} s", soft));
    rows.push(TissueLoopRow {
        job: format!("{file} whole (load cases, spring curves, sensor)"),
        fidelity: fidelity_name(Resolution::Balanced),
        soft_ms: soft * 1e3,
        rigid_ms: hard * 1e3,
        ratio: soft / hard,
        steps: 0,
        converged: ok,
        target_ms: WHOLE_SCENE_TARGET_S * 1e3,
    });
    if let Some(row) = scan_row(cfg, &tissue)? {
        progress(&format!(
            "tissue: scan secured Balanced: {:.2} s",
            row.soft_ms * 1e-3
        ));
        rows.push(row);
    }
    let cycles = if cfg.quick { 1 } else { 10 };
    let walk = soft_gait(&tissue, &gait_base, cycles)?;
    let (soft, ok, steps) = run(&walk, file, Some(csv))?;
    let (hard, _, hard_steps) = run(&rigid(&walk), file, Some(csv))?;
    // per step, scaled to the target's 4 500 (the securing-in is included, once)
    let scale = |s: f64, n: usize| s * SOFT_GAIT_STEPS as f64 / n.max(1) as f64;
    progress(&format!(
        "tissue: soft gait {steps} steps Balanced: {:.1} s",
        soft
    ));
    rows.push(TissueLoopRow {
        job: format!("gait on {file}, viscous foam ({steps} steps run)"),
        fidelity: fidelity_name(Resolution::Balanced),
        soft_ms: scale(soft, steps) * 1e3,
        rigid_ms: scale(hard, hard_steps) * 1e3,
        ratio: scale(soft, steps) / scale(hard, hard_steps),
        steps,
        converged: ok,
        target_ms: SOFT_GAIT_TARGET_S * 1e3,
    });
    if let Some(row) = optimise_row(cfg)? {
        progress(&format!(
            "tissue: optimise {} evaluations: {:.1} s",
            SOFT_OPTIMISE_EVALS,
            row.soft_ms * 1e-3
        ));
        rows.push(row);
    }
    Ok(rows)
}

/// The space of [`Config::tissue_space`] searched on the soft limb and on its base with the
/// tissue removed: seconds per [`SOFT_OPTIMISE_EVALS`] evaluations; `None` without the space.
fn optimise_row(cfg: &Config) -> Result<Option<TissueLoopRow>, VerifyError> {
    let Some(space) = &cfg.tissue_space else {
        return Ok(None);
    };
    let mut hard = space.clone();
    hard.base = rigid(&space.base);
    hard.base_scene = validate_inputs(&hard.base, &space.file, None, None)
        .map_err(|e| case_err(&space.file, e))?;
    let evals = if cfg.quick { 40 } else { SOFT_OPTIMISE_EVALS };
    let search = |s: &DesignSpace| -> Result<(f64, usize), VerifyError> {
        let opts = OptimiseOptions {
            max_evals: Some(evals),
            ..Default::default()
        };
        let t = Instant::now();
        let r = match super::pool(2) {
            Some(p) => p.install(|| optimise(s, &opts)),
            None => optimise(s, &opts),
        }
        .map_err(|e| case_err(&s.file, e))?;
        let per_eval = t.elapsed().as_secs_f64() / r.evaluations.max(1) as f64;
        let feasible = r
            .checkpoint
            .evaluations
            .iter()
            .filter(|e| e.metrics.status == EvalStatus::Solved)
            .count();
        Ok((per_eval * SOFT_OPTIMISE_EVALS as f64, feasible))
    };
    let (soft, solved) = search(space)?;
    let (rigid_s, _) = search(&hard)?;
    Ok(Some(TissueLoopRow {
        job: format!(
            "cuff optimise {} ({} evaluations run, {solved} solved)",
            space.file, evals
        ),
        fidelity: fidelity_name(space.search_fidelity),
        soft_ms: soft * 1e3,
        rigid_ms: rigid_s * 1e3,
        ratio: soft / rigid_s,
        steps: 0,
        converged: solved > 0,
        target_ms: SOFT_OPTIMISE_TARGET_S * 1e3,
    }))
}

/// The OpenLimbTT scan secured with the tissue block of `tissue` over its own bones, beside the
/// rigid scan; `None` without [`Config::openlimb_scene`].
fn scan_row(cfg: &Config, tissue: &SceneFile) -> Result<Option<TissueLoopRow>, VerifyError> {
    let Some((name, text)) = &cfg.openlimb_scene else {
        return Ok(None);
    };
    let mut raw = stripped(&parse_scene(text, name).map_err(|e| case_err(name, e))?);
    raw.fidelity = Resolution::Balanced;
    let block: Option<TissueFile> = tissue.limb.tissue().cloned();
    let mut soft = raw.clone();
    if let LimbFile::Scan { tissue, .. } = &mut soft.limb {
        *tissue = block;
    }
    let secure = |r: &SceneFile| -> Result<(f64, bool), VerifyError> {
        // the scan loaded for this limb entry (its key holds the tissue block), not timed
        let loaded = load_scan(r, name, &cfg.openlimb_stl).map_err(|e| case_err(name, e))?;
        let t = Instant::now();
        let scene = validate_with(r, name, Some(&loaded)).map_err(|e| case_err(name, e))?;
        let ok = solve_scene(&scene).converged();
        Ok((t.elapsed().as_secs_f64(), ok))
    };
    let (s, ok) = secure(&soft)?;
    let (h, _) = secure(&rigid(&soft))?;
    Ok(Some(TissueLoopRow {
        job: format!("{name} with tissue over its bones, secured"),
        fidelity: fidelity_name(Resolution::Balanced),
        soft_ms: s * 1e3,
        rigid_ms: h * 1e3,
        ratio: s / h,
        steps: 0,
        converged: ok,
        target_ms: SCAN_SECURED_TARGET_S * 1e3,
    }))
}

/// The loops' table (Markdown).
pub fn markdown_tissue_loops(s: &mut String, rows: &[TissueLoopRow]) {
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n### Soft tissue: the loops, soft limb beside rigid limb (gait times per {SOFT_GAIT_STEPS} steps)\n"
    );
    let _ = writeln!(
        s,
        "| job | fidelity | soft limb s | rigid limb s | soft / rigid | converged | target s | |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---|---:|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {:.2} | {:.1}× | {} | {:.0} | {} |",
            r.job,
            r.fidelity,
            r.soft_ms * 1e-3,
            r.rigid_ms * 1e-3,
            r.ratio,
            r.converged,
            r.target_ms * 1e-3,
            if r.soft_ms <= r.target_ms {
                "pass"
            } else {
                "not met"
            }
        );
    }
}
