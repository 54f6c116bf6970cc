//! Soft tissue over bone (issue 14, "Speed"): what the soft-tissue rung costs, against the
//! issue's targets.
//!
//! * **preparation** — each distinct cross-section of `h3-shank-tissue.ron` (the distal and the
//!   proximal cuff's, at the cuff's mid-height: `cuff_strap::tissue::rung::section_outlines`)
//!   at Fast, Balanced and Reference: meshing ([`TissueSection::new`]), then the condensation
//!   onto the skin hats of the cuff's wrap (inward normals) at the fidelity's sampled
//!   wavenumbers ([`wavenumber_samples`] up to the grid's axial Nyquist, `wavenumber_count`),
//!   each its own factorisation, multi-RHS solve and product `H = Bᵀ X`
//!   ([`TissueSection::skin_compliance_along`], wavenumbers in parallel). Target ≤ 1 s per
//!   section (a quick run leaves Reference out). Where it goes: the same condensation once
//!   more on one thread, and its factorisations and multi-RHS solves timed alone; the product
//!   is the rest. Beside it, the product over the loads' nonzeros only (what it could cost).
//! * **secured scene** — `h3-shank-tissue.ron` stripped of load cases, spring curves and
//!   sensors, `validate` + `secure` at Fast and Balanced (target ≤ 0.5 s at Balanced), beside
//!   the same scene on the Winkler rung (the ramp every rung starts from) and the preparation
//!   of its sections measured above: the soft-tissue rung's own contact solve is the rest.
//! * **FE side by side** — the FE reference case of `fe_tissue.json` (plane strain) solved by
//!   the condensed rung ([`solve_tissue_case_costed`]) and by the direct finite-element contact
//!   solve of the same discretisation ([`solve_tissue_case_direct`]), at Fast and Balanced.
//!   Ratios `t_direct / t_condensed` in total and without the one-time preparation (mesh,
//!   assembly; for the condensed rung also the condensation) on either side (target ≥ 1000).
//!
//! Time is the best of [`TISSUE_REPEATS`] runs (one in a quick run). Wall times are
//! reported, never asserted.

use super::tissue_loops::{markdown_tissue_loops, tissue_loops, TissueLoopRow};
use super::{case_err, fidelity_name, model_name, peak_and_force, stripped, Config};
use crate::tissue::direct::{solve_tissue_case_direct, DirectCost};
use crate::tissue::fe::{builtin_tissue_case, solve_tissue_case_costed, CondensedCost};
use crate::VerifyError;
use cuff_foundation::ladder::soft_tissue::mesh_settings;
use cuff_foundation::{Fidelity, Model};
use cuff_strap::scene::{parse_scene, validate, Resolution, Scene, SceneFile};
use cuff_strap::solve::solve as solve_scene;
use cuff_strap::tissue::rung::{section_outlines, wavenumber_count};
use cuff_tissue::{wavenumber_samples, TissueSection};
use faer::Mat;
use serde::Serialize;
use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;
use std::time::Instant;

/// Runs of each timing (the best is reported), one in a quick run.
pub const TISSUE_REPEATS: usize = 3;
/// The issue's target on preparing one cross-section (s).
pub const PREPARE_TARGET_S: f64 = 1.0;
/// The issue's target on the secured `h3-shank-tissue` solve at Balanced (s).
pub const SECURE_TARGET_S: f64 = 0.5;
/// The issue's target on `t_FE / t_condensed`.
pub const FE_RATIO_TARGET: f64 = 1000.0;
/// The scene of the study.
pub const TISSUE_SCENE: &str = "h3-shank-tissue.ron";

/// One cross-section prepared at one fidelity.
#[derive(Debug, Clone, Serialize)]
pub struct TissuePrepRow {
    /// Which cuff's section, and its height (mm).
    pub section: String,
    /// The fidelity.
    pub fidelity: String,
    /// Mesh nodes.
    pub nodes: usize,
    /// Free dofs (3 per node off the bones).
    pub dofs: usize,
    /// Skin hats condensed onto.
    pub hats: usize,
    /// Wavenumbers sampled.
    pub wavenumbers: usize,
    /// Meshing and the symbolic analysis (ms).
    pub mesh_ms: f64,
    /// The condensation at every wavenumber, in parallel (ms).
    pub condense_ms: f64,
    /// Both (ms).
    pub total_ms: f64,
    /// The condensation on one thread (ms).
    pub serial_ms: f64,
    /// Of it, the factorisations (ms).
    pub factorise_ms: f64,
    /// Of it, the multi-RHS solves (ms).
    pub rhs_solve_ms: f64,
    /// The rest: the hats' loads and the product `H = Bᵀ X` (ms).
    pub product_ms: f64,
    /// The same product over `B`'s nonzeros only (each hat's load touches a few nodes), every
    /// wavenumber (ms): what the product could cost.
    pub sparse_product_ms: f64,
    /// Whether `total_ms` is within [`PREPARE_TARGET_S`].
    pub within_target: bool,
}

/// The secured scene at one fidelity.
#[derive(Debug, Clone, Serialize)]
pub struct TissueSceneRow {
    /// The fidelity.
    pub fidelity: String,
    /// The rungs used, per cuff.
    pub models_used: String,
    /// Cells over the cuffs.
    pub cells: usize,
    /// `validate` + `secure` (ms).
    pub total_ms: f64,
    /// The same on the Winkler rung (ms).
    pub winkler_ms: f64,
    /// Preparing the scene's sections (the preparation study's rows, summed; ms).
    pub prepare_ms: f64,
    /// `total − winkler − prepare`: the soft-tissue rung's contact solves (ms).
    pub tissue_solve_ms: f64,
    /// Newton iterations of the solve (ramp and the rung's re-solve).
    pub newton_iterations: usize,
    /// Newton iterations of the same on the Winkler rung (the ramp alone).
    pub winkler_newton_iterations: usize,
    /// The largest secured peak (kPa).
    pub peak_kpa: f64,
    /// Whether the solve converged.
    pub converged: bool,
    /// The target, when the fidelity has one (ms).
    pub target_ms: Option<f64>,
}

/// The FE case solved both ways at one fidelity.
#[derive(Debug, Clone, Serialize)]
pub struct TissueFeRow {
    /// The fidelity.
    pub fidelity: String,
    /// Mesh nodes.
    pub nodes: usize,
    /// The direct solve: total (ms).
    pub direct_ms: f64,
    /// Its preparation: mesh, assembly (ms).
    pub direct_prepare_ms: f64,
    /// Its numeric factorisations (ms).
    pub direct_factorise_ms: f64,
    /// The direct solve's work.
    pub direct: DirectCost,
    /// The condensed solve: total (ms).
    pub condensed_ms: f64,
    /// Its preparation: mesh, condensations (ms).
    pub condensed_prepare_ms: f64,
    /// The condensed solve's work.
    pub condensed: CondensedCost,
    /// `t_direct / t_condensed`, in total.
    pub ratio: f64,
    /// The same without either side's preparation.
    pub ratio_solve: f64,
    /// Per contact solve, without preparation.
    pub ratio_per_contact_solve: f64,
    /// Travel (mm): direct, condensed.
    pub travel_mm: (f64, f64),
    /// Peak (kPa): direct, condensed.
    pub peak_kpa: (f64, f64),
}

/// Everything the study measured.
#[derive(Debug, Clone, Serialize)]
pub struct TissueReport {
    /// Preparation per section and fidelity.
    pub prepare: Vec<TissuePrepRow>,
    /// The secured scene.
    pub scene: Vec<TissueSceneRow>,
    /// The FE case both ways.
    pub fe: Vec<TissueFeRow>,
    /// The loops on the soft limb beside the rigid one.
    pub loops: Vec<TissueLoopRow>,
    /// Runs per timing.
    pub repeats: usize,
}

/// The best of `repeats` runs of `f` (s) and its last value.
fn best<T>(
    repeats: usize,
    mut f: impl FnMut() -> Result<T, VerifyError>,
) -> Result<(f64, T), VerifyError> {
    let mut t_best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let v = f()?;
        t_best = t_best.min(t.elapsed().as_secs_f64());
        last = Some(v);
    }
    last.map(|v| (t_best, v))
        .ok_or_else(|| case_err("tissue", "no run"))
}

fn ladder_fidelity(f: Resolution) -> Fidelity {
    match f {
        Resolution::Fast => Fidelity::Fast,
        Resolution::Reference => Fidelity::Reference,
        _ => Fidelity::Balanced,
    }
}

/// The scene's skin hats under cuff `ci`'s wrap, in order round the skin.
fn wrap_hats(hats: &cuff_tissue::SkinHats, facing: f64, wrap: f64) -> Vec<usize> {
    let n = hats.angles_rad.len();
    let inside = |j: usize| {
        let d = (hats.angles_rad[j] - facing + PI).rem_euclid(TAU) - PI;
        d.abs() <= 0.5 * wrap
    };
    let Some(outside) = (0..n).find(|&j| !inside(j)) else {
        return (0..n).collect();
    };
    (1..=n)
        .map(|s| (outside + s) % n)
        .filter(|&j| inside(j))
        .collect()
}

/// Prepare cuff `ci`'s section of `scene` as the rung does (module docs), timed.
fn prepare_row(
    scene: &Scene,
    ci: usize,
    fidelity: Resolution,
    repeats: usize,
) -> Result<TissuePrepRow, VerifyError> {
    let cuff = &scene.cuffs[ci];
    let name = format!("{} ({:.0} mm)", cuff.name, cuff.surface.z_centre_m * 1e3);
    let tissue = scene
        .soft_tissue
        .as_ref()
        .ok_or_else(|| case_err(TISSUE_SCENE, "the scene has no soft tissue"))?;
    let material = tissue.material;
    let (skin, bones) =
        section_outlines(scene, cuff.surface.z_centre_m).map_err(|e| case_err(&name, e))?;
    let settings = mesh_settings(scene.fidelity);
    let (mesh_s, section) = best(repeats, || {
        TissueSection::new(&skin, &bones, material, &settings).map_err(VerifyError::from)
    })?;
    let hats = section.skin_hats();
    let window = wrap_hats(&hats, cuff.surface.facing_rad, cuff.surface.wrap_rad);
    let d_axial = cuff.surface.width_m / cuff.n_axial as f64;
    let ks = wavenumber_samples(
        skin.perimeter_m() / TAU,
        PI / d_axial,
        wavenumber_count(scene.fidelity),
    );
    let (condense_s, _) = best(repeats, || {
        section
            .skin_compliance_along(&window, None, &ks)
            .map_err(VerifyError::from)
    })?;
    // where it goes: once on one thread, its factorisations and multi-RHS solves alone
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| case_err(&name, e))?;
    let t = Instant::now();
    pool.install(|| section.skin_compliance_along(&window, None, &ks))?;
    let serial_s = t.elapsed().as_secs_f64();
    let loads: Vec<Vec<f64>> = window.iter().map(|&j| section.hat_load(j)).collect();
    let sparse: Vec<Vec<(usize, f64)>> = loads
        .iter()
        .map(|b| {
            b.iter()
                .enumerate()
                .filter(|(_, x)| **x != 0.0)
                .map(|(r, &x)| (r, x))
                .collect()
        })
        .collect();
    let (mut factorise_s, mut rhs_solve_s, mut sparse_product_s) = (0.0, 0.0, 0.0);
    let mut checksum = 0.0;
    for &k in &ks {
        let t = Instant::now();
        let fact = section.factorise(k)?;
        factorise_s += t.elapsed().as_secs_f64();
        let mut x = Mat::from_fn(section.n_free(), loads.len(), |i, j| loads[j][i]);
        let t = Instant::now();
        fact.solve_in_place(&mut x);
        rhs_solve_s += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let m = sparse.len();
        let mut h = vec![0.0; m * m];
        for (i, bi) in sparse.iter().enumerate() {
            for j in 0..m {
                h[i * m + j] = bi.iter().map(|&(r, v)| v * x[(r, j)]).sum();
            }
        }
        sparse_product_s += t.elapsed().as_secs_f64();
        checksum += h[0];
    }
    if !checksum.is_finite() {
        return Err(case_err(&name, "the condensed compliance is not finite"));
    }
    let total_s = mesh_s + condense_s;
    Ok(TissuePrepRow {
        section: name,
        fidelity: fidelity_name(fidelity),
        nodes: section.mesh().nodes.len(),
        dofs: section.n_free(),
        hats: window.len(),
        wavenumbers: ks.len(),
        mesh_ms: mesh_s * 1e3,
        condense_ms: condense_s * 1e3,
        total_ms: total_s * 1e3,
        serial_ms: serial_s * 1e3,
        factorise_ms: factorise_s * 1e3,
        rhs_solve_ms: rhs_solve_s * 1e3,
        product_ms: (serial_s - factorise_s - rhs_solve_s) * 1e3,
        sparse_product_ms: sparse_product_s * 1e3,
        within_target: total_s <= PREPARE_TARGET_S,
    })
}

/// `validate` + `solve` of `raw`, best of `repeats`: seconds and the solution.
fn secure(
    raw: &SceneFile,
    repeats: usize,
) -> Result<(f64, cuff_strap::solution::Solution, usize), VerifyError> {
    let (t, (sol, cells)) = best(repeats, || {
        let scene = validate(raw, TISSUE_SCENE).map_err(|e| case_err(TISSUE_SCENE, e))?;
        let cells = scene.total_cells();
        Ok((solve_scene(&scene), cells))
    })?;
    Ok((t, sol, cells))
}

/// Study "tissue" (module docs); `None` when the caller gave no [`Config::tissue_scene`].
pub fn tissue(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Option<TissueReport>, VerifyError> {
    let Some((file, text)) = &cfg.tissue_scene else {
        return Ok(None);
    };
    let repeats = if cfg.quick { 1 } else { TISSUE_REPEATS };
    let base = stripped(&parse_scene(text, file).map_err(|e| case_err(file, e))?);
    let mut prepare = Vec::new();
    // Reference takes tens of seconds per section: left out of a quick run
    let fidelities: &[Resolution] = if cfg.quick {
        &[Resolution::Fast, Resolution::Balanced]
    } else {
        &[
            Resolution::Fast,
            Resolution::Balanced,
            Resolution::Reference,
        ]
    };
    for &fidelity in fidelities {
        let mut raw = base.clone();
        raw.fidelity = fidelity;
        let scene = validate(&raw, file).map_err(|e| case_err(file, e))?;
        for ci in 0..scene.cuffs.len() {
            let row = prepare_row(&scene, ci, fidelity, repeats)?;
            progress(&format!(
                "tissue: prepare {} {}: {:.0} ms",
                row.section, row.fidelity, row.total_ms
            ));
            prepare.push(row);
        }
    }
    let mut scene_rows = Vec::new();
    for fidelity in [Resolution::Fast, Resolution::Balanced] {
        let mut raw = base.clone();
        raw.fidelity = fidelity;
        let (t, sol, cells) = secure(&raw, repeats)?;
        raw.model = Some(Model::Winkler);
        let (t_w, sol_w, _) = secure(&raw, repeats)?;
        let prepare_s: f64 = prepare
            .iter()
            .filter(|r| r.fidelity == fidelity_name(fidelity))
            .map(|r| r.total_ms * 1e-3)
            .sum();
        let used: Vec<&str> = sol.models.iter().map(|c| model_name(c.model)).collect();
        progress(&format!(
            "tissue: secured {} {}: {:.0} ms",
            file,
            fidelity_name(fidelity),
            t * 1e3
        ));
        scene_rows.push(TissueSceneRow {
            fidelity: fidelity_name(fidelity),
            models_used: used.join("+"),
            cells,
            total_ms: t * 1e3,
            winkler_ms: t_w * 1e3,
            prepare_ms: prepare_s * 1e3,
            tissue_solve_ms: (t - t_w - prepare_s) * 1e3,
            newton_iterations: sol.iterations,
            winkler_newton_iterations: sol_w.iterations,
            peak_kpa: peak_and_force(&sol).0 * 1e-3,
            converged: sol.converged(),
            target_ms: (ladder_fidelity(fidelity) == Fidelity::Balanced)
                .then_some(SECURE_TARGET_S * 1e3),
        });
    }
    let fe = fe_rows(repeats, progress)?;
    let loops = tissue_loops(cfg, progress)?;
    Ok(Some(TissueReport {
        prepare,
        scene: scene_rows,
        fe,
        loops,
        repeats,
    }))
}

/// The FE case both ways at Fast and Balanced (module docs).
fn fe_rows(repeats: usize, progress: &dyn Fn(&str)) -> Result<Vec<TissueFeRow>, VerifyError> {
    let case = builtin_tissue_case()?;
    let mut rows = Vec::new();
    for fidelity in [Fidelity::Fast, Fidelity::Balanced] {
        let pick = |a: f64, b: f64| a < b;
        let mut direct: Option<(f64, _, DirectCost)> = None;
        let mut condensed: Option<(f64, _, CondensedCost)> = None;
        for _ in 0..repeats.max(1) {
            let t = Instant::now();
            let (a, c) = solve_tissue_case_direct(&case, fidelity)?;
            let dt = t.elapsed().as_secs_f64();
            if direct.as_ref().is_none_or(|d| pick(dt, d.0)) {
                direct = Some((dt, a, c));
            }
            let t = Instant::now();
            let (a, c) = solve_tissue_case_costed(&case, fidelity)?;
            let dt = t.elapsed().as_secs_f64();
            if condensed.as_ref().is_none_or(|d| pick(dt, d.0)) {
                condensed = Some((dt, a, c));
            }
        }
        let (Some((td, ad, cd)), Some((tc, ac, cc))) = (direct, condensed) else {
            return Err(case_err(&case.case, "no run"));
        };
        progress(&format!(
            "tissue: FE case {}: direct {:.0} ms, condensed {:.0} ms",
            fidelity.name(),
            td * 1e3,
            tc * 1e3
        ));
        let per = |s: f64, n: usize| s / n.max(1) as f64;
        rows.push(TissueFeRow {
            fidelity: fidelity.name().into(),
            nodes: ad.mesh_nodes,
            direct_ms: td * 1e3,
            direct_prepare_ms: cd.prepare_s * 1e3,
            direct_factorise_ms: cd.factorise_s * 1e3,
            direct: cd,
            condensed_ms: tc * 1e3,
            condensed_prepare_ms: cc.prepare_s * 1e3,
            condensed: cc,
            ratio: td / tc,
            ratio_solve: cd.solve_s / cc.solve_s,
            ratio_per_contact_solve: per(cd.solve_s, cd.contact_solves)
                / per(cc.solve_s, cc.contact_solves),
            travel_mm: (ad.travel_mm, ac.travel_mm),
            peak_kpa: (ad.p_max_kpa, ac.p_max_kpa),
        });
    }
    Ok(rows)
}

fn verdict(within: bool) -> &'static str {
    if within {
        "pass"
    } else {
        "over"
    }
}

/// The study's tables (Markdown).
pub fn markdown_tissue(s: &mut String, r: &TissueReport) {
    let _ = writeln!(
        s,
        "\n### Soft tissue: preparing a cross-section of {TISSUE_SCENE} (best of {}; target ≤ {PREPARE_TARGET_S} s)\n",
        r.repeats
    );
    let _ = writeln!(s, "| section | fidelity | nodes | dofs | hats | k samples | mesh ms | condense ms (2 threads) | total ms | | 1 thread: factorise ms | RHS solves ms | product ms | sparse product ms |");
    let _ = writeln!(
        s,
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"
    );
    for x in &r.prepare {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {} | {:.1} | {:.1} | {:.1} | {:.1} |",
            x.section,
            x.fidelity,
            x.nodes,
            x.dofs,
            x.hats,
            x.wavenumbers,
            x.mesh_ms,
            x.condense_ms,
            x.total_ms,
            verdict(x.within_target),
            x.factorise_ms,
            x.rhs_solve_ms,
            x.product_ms,
            x.sparse_product_ms
        );
    }
    let _ = writeln!(
        s,
        "\n### Soft tissue: {TISSUE_SCENE} secured (no load cases, curves, sensors; target ≤ {SECURE_TARGET_S} s at Balanced)\n"
    );
    let _ = writeln!(s, "| fidelity | rungs | cells | total ms | | Winkler ramp ms | section preparation ms | tissue contact solves ms | Newton its (Winkler) | peak kPa | converged |");
    let _ = writeln!(s, "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---|");
    for x in &r.scene {
        let mark = x.target_ms.map_or("", |t| verdict(x.total_ms <= t));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.0} | {} | {:.0} | {:.0} | {:.0} | {} ({}) | {:.3} | {} |",
            x.fidelity,
            x.models_used,
            x.cells,
            x.total_ms,
            mark,
            x.winkler_ms,
            x.prepare_ms,
            x.tissue_solve_ms,
            x.newton_iterations,
            x.winkler_newton_iterations,
            x.peak_kpa,
            x.converged
        );
    }
    let _ = writeln!(
        s,
        "\n### Soft tissue: the FE case (fe_tissue.json, plane strain), direct FE contact solve vs the condensed rung (target ≥ {FE_RATIO_TARGET}×)\n"
    );
    let _ = writeln!(s, "| fidelity | nodes | dofs | direct ms (prep) | contact solves | factorisations (ms) | condensed ms (prep) | passes | contact solves | PCG its | direct / condensed | without prep | per contact solve | travel mm direct / condensed | peak kPa |");
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
    );
    for x in &r.fe {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} ({:.1}) | {} | {} ({:.1}) | {:.1} ({:.1}) | {} | {} | {} | {:.3}× | {:.2}× | {:.1}× | {:.5} / {:.5} | {:.5} / {:.5} |",
            x.fidelity,
            x.nodes,
            x.direct.dofs,
            x.direct_ms,
            x.direct_prepare_ms,
            x.direct.contact_solves,
            x.direct.factorisations,
            x.direct_factorise_ms,
            x.condensed_ms,
            x.condensed_prepare_ms,
            x.condensed.passes,
            x.condensed.contact_solves,
            x.condensed.pcg_iterations,
            x.ratio,
            x.ratio_solve,
            x.ratio_per_contact_solve,
            x.travel_mm.0,
            x.travel_mm.1,
            x.peak_kpa.0,
            x.peak_kpa.1
        );
    }
    markdown_tissue_loops(s, &r.loops);
}
