//! Scanned limbs (issue 13): how long a scan takes to become a limb surface, and what securing on
//! it costs against the analytic limb it was made from.
//!
//! * **loading** — the OpenLimbTT mean limb ([`Config::openlimb_stl`], 38 910 triangles, cropped
//!   as `openlimb-generic.ron` crops it) and a synthetic closed mesh of `h3-shank.ron`'s limb
//!   with [`SYNTHETIC_TRIANGLES`] triangles ([`SYNTHETIC_TRIANGLES_QUICK`] in a quick run), each
//!   timed per stage: reading the STL bytes, preparing (weld, clean, bodies, winding), fitting
//!   the segment frame and sampling the height field. Each stage's time is the best of
//!   [`LOAD_REPEATS`] (`LOAD_REPEATS_QUICK`) runs, the least disturbed by the other jobs on the
//!   machine. The target is on reading + preparing: ≤ 0.1 s for the OpenLimb limb,
//!   ≤ 1 s per 10⁶ triangles (pro rata for a quick run's smaller mesh).
//! * **securing** — each analytic scene of [`crate::bench::SCENES`], stripped of its load cases,
//!   spring curves and sensors, secured on its analytic limb and on a triangulated scan of the
//!   same limb ([`analytic_scan`]) at each fidelity (Fast, Balanced, Reference; a quick run
//!   stops at Balanced). Time = best of [`SECURE_REPEATS`] (`validate` + `secure`; the scan is
//!   loaded once beforehand, as the optimiser does), stopping early once the repeats have taken
//!   [`SECURE_BUDGET_S`]. Ratio `t_scan / t_analytic` against the target ≤ 2; peak
//!   difference `|p_scan / p_analytic − 1|` of the largest peak over the cuffs (≤ 0.5 %).
//! * **OpenLimb scene** — `openlimb-generic.ron` end to end (load the scan, validate, secure and
//!   every load case), when the caller gives it ([`Config::openlimb_scene`]).
//!
//! Wall times are reported, never asserted.

use super::{case_err, fidelity_name, peak_and_force, stripped, Config};
use crate::VerifyError;
use cuff_geometry::limb::scan::{Resolution as ScanResolution, ScanLimb, ZOrigin};
use cuff_geometry::limb::tessellate::{closed_mesh, rows_over, scan_mesh};
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{self, Axis, LengthUnit, MeshFormat, ScanMesh, SegmentFrame};
use cuff_geometry::shell_mesh::TriMesh;
use cuff_strap::scene::scan::{load_scan, LoadedScan};
use cuff_strap::scene::{
    parse_scene, validate, validate_with, AxisFile, LimbFile, Resolution, SceneFile, UnitsFile,
};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve as solve_scene;
use serde::Serialize;
use std::time::Instant;

/// Triangles of the synthetic scan (about; the mesh is a whole number of rows).
pub const SYNTHETIC_TRIANGLES: usize = 1_000_000;
/// Triangles of the synthetic scan in a quick run.
pub const SYNTHETIC_TRIANGLES_QUICK: usize = 250_000;
/// Runs of each loading stage (the best is reported).
pub const LOAD_REPEATS: usize = 5;
const LOAD_REPEATS_QUICK: usize = 3;
/// Runs of each securing solve (the best is reported), at most.
pub const SECURE_REPEATS: usize = 5;
const SECURE_REPEATS_QUICK: usize = 3;
/// A solve is repeated no more once its runs have taken this long (s).
pub const SECURE_BUDGET_S: f64 = 10.0;
const SECURE_BUDGET_QUICK_S: f64 = 1.0;

/// The read + prepare target for the OpenLimb limb (s).
pub const OPENLIMB_TARGET_S: f64 = 0.1;
/// The read + prepare target per million triangles (s).
pub const TARGET_S_PER_MILLION: f64 = 1.0;
/// The target on `t_scan / t_analytic` of a securing solve.
pub const SECURE_RATIO_TARGET: f64 = 2.0;
/// The largest peak difference between the scan and the analytic run expected.
pub const PEAK_DIFFERENCE_TARGET: f64 = 5e-3;

/// The OpenLimb limb's frame and crop as `openlimb-generic.ron` gives them: anterior is the
/// file's −y, the axis is fitted, the crop (m) is from the skin's distal end.
const OPENLIMB_ANTERIOR: [f64; 3] = [0.0, -1.0, 0.0];
const OPENLIMB_CROP_M: (f64, f64) = (0.020, 0.200);
/// The scene whose limb the synthetic scan meshes.
const SYNTHETIC_SCENE: &str = "h3-shank.ron";

/// Chord error of an analytic limb's scan (m), as in the strap crate's parity test.
pub const SCAN_CHORD_M: f64 = 5e-5;
/// Row spacing of an analytic limb's scan (m).
pub const SCAN_ROW_M: f64 = 1e-3;
/// An analytic limb's scan runs this far past each end of the limb (m), so that the crop's end
/// rows are not on a cap.
pub const SCAN_OVERHANG_M: f64 = 0.02;

/// One scan read and prepared (study "loading").
#[derive(Debug, Clone, Serialize)]
pub struct ScanLoadRow {
    /// Which scan.
    pub scan: String,
    /// Triangles in the file.
    pub triangles: usize,
    /// Best wall time of each stage (s).
    pub read_s: f64,
    /// Welding, cleaning, bodies and winding (s).
    pub prepare_s: f64,
    /// The segment frame fit (s).
    pub frame_s: f64,
    /// The height field of the crop (s).
    pub height_field_s: f64,
    /// The sum of the four stages (s).
    pub total_s: f64,
    /// The target on read + prepare (s).
    pub target_s: f64,
    /// Whether read + prepare is within it.
    pub within_target: bool,
    /// Runs per stage.
    pub repeats: usize,
}

/// One scene at one fidelity on both limbs (study "securing").
#[derive(Debug, Clone, Serialize)]
pub struct ScanSecureRow {
    /// The scene file.
    pub scene: String,
    /// The fidelity preset.
    pub fidelity: String,
    /// Cells over every cuff (analytic limb).
    pub cells: usize,
    /// Best securing time on the analytic limb (ms).
    pub analytic_ms: f64,
    /// Best securing time on the scan (ms).
    pub scan_ms: f64,
    /// Of `analytic_ms`, the best `validate` alone (ms).
    pub analytic_validate_ms: f64,
    /// Of `scan_ms`, the best `validate` alone (ms; the scan itself was loaded before).
    pub scan_validate_ms: f64,
    /// `scan_ms / analytic_ms`.
    pub ratio: f64,
    /// Whether the ratio is within [`SECURE_RATIO_TARGET`].
    pub within_target: bool,
    /// The largest peak over the cuffs, analytic limb (kPa).
    pub analytic_peak_kpa: f64,
    /// The same on the scan (kPa).
    pub scan_peak_kpa: f64,
    /// `|p_scan / p_analytic − 1|`.
    pub peak_difference: f64,
    /// Whether the peak difference is within [`PEAK_DIFFERENCE_TARGET`].
    pub peak_within_target: bool,
    /// Whether both solves converged.
    pub converged: bool,
    /// Runs of the solve repeated fewest times.
    pub repeats: usize,
}

/// A scanned-limb scene end to end (study "OpenLimb scene").
#[derive(Debug, Clone, Serialize)]
pub struct ScanSceneRow {
    /// The scene file.
    pub scene: String,
    /// Loading the scan: read, prepare, frame, crop, height field (ms).
    pub load_ms: f64,
    /// Validating and solving the secured state and every load case (ms).
    pub solve_ms: f64,
    /// Both (ms).
    pub total_ms: f64,
    /// Load cases solved.
    pub load_cases: usize,
    /// The largest secured peak over the cuffs (kPa).
    pub peak_kpa: f64,
    /// Whether the secured state converged.
    pub converged: bool,
}

/// Run `f` `repeats` times (at least once; stop early once the runs took `budget_s`): the best
/// wall time (s), the runs made and the last value.
fn best_of<T>(
    repeats: usize,
    budget_s: f64,
    mut f: impl FnMut() -> Result<T, VerifyError>,
) -> Result<(f64, usize, T), VerifyError> {
    let mut best = f64::INFINITY;
    let mut spent = 0.0;
    let mut runs = 0;
    loop {
        let t = Instant::now();
        let value = f()?;
        let dt = t.elapsed().as_secs_f64();
        best = best.min(dt);
        spent += dt;
        runs += 1;
        if runs >= repeats.max(1) || spent >= budget_s {
            return Ok((best, runs, value));
        }
    }
}

/// The binary STL (mm) of `limb` meshed with `n_theta` columns over `rows_m`.
fn stl_of(
    limb: &LimbSurface,
    n_theta: usize,
    rows_m: &[f64],
    case: &str,
) -> Result<Vec<u8>, VerifyError> {
    stl_bytes(closed_mesh(limb, n_theta, rows_m), case)
}

/// A mesh as binary STL bytes (mm).
fn stl_bytes(mesh: ScanMesh, case: &str) -> Result<Vec<u8>, VerifyError> {
    let vertices: Vec<[f64; 3]> = mesh.vertices.iter().map(|v| (*v).into()).collect();
    TriMesh::from_parts(vertices, mesh.triangles)
        .to_stl_bytes_mm()
        .map_err(|e| case_err(case, e))
}

/// The scan scene of the analytic scene `raw` (file `name`): its limb meshed with chord error
/// [`SCAN_CHORD_M`], rows [`SCAN_ROW_M`] apart and [`SCAN_OVERHANG_M`] past each end, as binary
/// STL bytes (mm, in the limb's own frame), and `raw` with its limb replaced by a
/// `Scan(axis: Auto, ..)` of those bytes cropped back to the limb's length.
pub fn analytic_scan(raw: &SceneFile, name: &str) -> Result<(SceneFile, Vec<u8>), VerifyError> {
    let scene = validate(raw, name).map_err(|e| case_err(name, e))?;
    let length = scene.limb.length_m();
    let mesh = scan_mesh(&scene.limb, SCAN_CHORD_M, SCAN_ROW_M, SCAN_OVERHANG_M);
    let stl = stl_bytes(mesh, name)?;
    let mut out = raw.clone();
    out.limb = LimbFile::Scan {
        file: "limb.stl".into(),
        units: UnitsFile::Mm,
        scale: None,
        anterior: (1.0, 0.0, 0.0),
        axis: AxisFile::Auto,
        // Auto puts the origin at the mesh's distal end, the overhang below the limb's z = 0
        crop_mm: Some((SCAN_OVERHANG_M * 1e3, (SCAN_OVERHANG_M + length) * 1e3)),
        tissue: raw.limb.tissue().cloned(),
    };
    Ok((out, stl))
}

/// Time each loading stage of the STL `bytes` (mm) best of `repeats`: (read, prepare, frame,
/// height field) seconds and the triangles read.
fn load_stages(
    bytes: &[u8],
    anterior: Vec3,
    crop_m: (f64, f64),
    repeats: usize,
    case: &str,
) -> Result<([f64; 4], usize), VerifyError> {
    let (read_s, _, raw) = best_of(repeats, f64::INFINITY, || {
        mesh::read_stl(bytes, LengthUnit::Mm).map_err(|e| case_err(case, e))
    })?;
    let (prepare_s, _, scan) = best_of(repeats, f64::INFINITY, || {
        mesh::prepare(&raw, MeshFormat::Stl).map_err(|e| case_err(case, e))
    })?;
    let (frame_s, _, frame) = best_of(repeats, f64::INFINITY, || {
        SegmentFrame::fit(&scan, Axis::Auto, anterior).map_err(|e| case_err(case, e))
    })?;
    let (height_field_s, _, _) = best_of(repeats, f64::INFINITY, || {
        ScanLimb::from_scan(
            &scan,
            &frame,
            crop_m,
            ZOrigin::CropStart,
            false,
            ScanResolution::default(),
        )
        .map_err(|e| case_err(case, e))
    })?;
    Ok((
        [read_s, prepare_s, frame_s, height_field_s],
        raw.triangles.len(),
    ))
}

fn load_row(
    scan: String,
    stages: [f64; 4],
    triangles: usize,
    target_s: f64,
    repeats: usize,
) -> ScanLoadRow {
    let [read_s, prepare_s, frame_s, height_field_s] = stages;
    ScanLoadRow {
        scan,
        triangles,
        read_s,
        prepare_s,
        frame_s,
        height_field_s,
        total_s: stages.iter().sum(),
        target_s,
        within_target: read_s + prepare_s <= target_s,
        repeats,
    }
}

/// Study "loading": the OpenLimb limb and the synthetic scan (module docs).
pub fn scan_loading(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<Vec<ScanLoadRow>, VerifyError> {
    let repeats = if cfg.quick {
        LOAD_REPEATS_QUICK
    } else {
        LOAD_REPEATS
    };
    let mut rows = Vec::new();
    if !cfg.openlimb_stl.is_empty() {
        progress("scan loading: OpenLimbTT mean limb");
        let [x, y, z] = OPENLIMB_ANTERIOR;
        let (stages, triangles) = load_stages(
            &cfg.openlimb_stl,
            Vec3::new(x, y, z),
            OPENLIMB_CROP_M,
            repeats,
            "OpenLimbTT mean limb",
        )?;
        rows.push(load_row(
            "OpenLimbTT mean limb".into(),
            stages,
            triangles,
            OPENLIMB_TARGET_S,
            repeats,
        ));
    }
    let wanted = if cfg.quick {
        SYNTHETIC_TRIANGLES_QUICK
    } else {
        SYNTHETIC_TRIANGLES
    };
    let name = format!("synthetic ({SYNTHETIC_SCENE} limb)");
    progress(&format!("scan loading: {name}, {wanted} triangles"));
    let scene = validate(&super::read_scene(cfg, SYNTHETIC_SCENE)?, SYNTHETIC_SCENE)
        .map_err(|e| case_err(SYNTHETIC_SCENE, e))?;
    let length = scene.limb.length_m();
    // 2 n (rows − 1) triangles between the rows and 2 n in the end caps: 2 n · rows in all
    let n_theta = ((wanted as f64).sqrt().round() as usize).max(8);
    let n_rows = (wanted / (2 * n_theta)).max(2);
    let stl = stl_of(
        &scene.limb,
        n_theta,
        &rows_over(length, SCAN_OVERHANG_M, n_rows),
        &name,
    )?;
    let crop = (SCAN_OVERHANG_M, SCAN_OVERHANG_M + length);
    let (stages, triangles) = load_stages(&stl, Vec3::x(), crop, repeats, &name)?;
    let target = TARGET_S_PER_MILLION * triangles as f64 / 1e6;
    rows.push(load_row(name, stages, triangles, target, repeats));
    Ok(rows)
}

/// A securing solve timed, best of the study's repeats.
struct Secured {
    /// Best `validate` + `secure` (s).
    total_s: f64,
    /// Best `validate` alone (s).
    validate_s: f64,
    runs: usize,
    solution: Solution,
    cells: usize,
}

/// Validate (with the loaded scan, if any) and secure `raw`, best of the study's repeats.
fn timed_secure(
    cfg: &Config,
    raw: &SceneFile,
    name: &str,
    loaded: Option<&LoadedScan>,
) -> Result<Secured, VerifyError> {
    let (repeats, budget) = if cfg.quick {
        (SECURE_REPEATS_QUICK, SECURE_BUDGET_QUICK_S)
    } else {
        (SECURE_REPEATS, SECURE_BUDGET_S)
    };
    let mut validate_s = f64::INFINITY;
    let (total_s, runs, (solution, cells)) = best_of(repeats, budget, || {
        let t = Instant::now();
        let scene = validate_with(raw, name, loaded).map_err(|e| case_err(name, e))?;
        validate_s = validate_s.min(t.elapsed().as_secs_f64());
        Ok((solve_scene(&scene), scene.total_cells()))
    })?;
    Ok(Secured {
        total_s,
        validate_s,
        runs,
        solution,
        cells,
    })
}

fn converged(sol: &Solution) -> bool {
    sol.status == cuff_foundation::SolveStatus::Converged
}

/// Study "securing": every scene of the bench on its analytic limb and its scan, per fidelity
/// (module docs).
pub fn scan_securing(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<Vec<ScanSecureRow>, VerifyError> {
    let fidelities: &[Resolution] = if cfg.quick {
        &[Resolution::Fast, Resolution::Balanced]
    } else {
        &[
            Resolution::Fast,
            Resolution::Balanced,
            Resolution::Reference,
        ]
    };
    let mut rows = Vec::new();
    for (name, _) in &cfg.scenes {
        let raw = stripped(&super::read_scene(cfg, name)?);
        let (scan_raw, stl) = analytic_scan(&raw, name)?;
        let loaded = load_scan(&scan_raw, name, &stl).map_err(|e| case_err(name, e))?;
        for &fidelity in fidelities {
            progress(&format!(
                "scan securing: {name} {}",
                fidelity_name(fidelity)
            ));
            let (mut analytic_raw, mut scan_fid) = (raw.clone(), scan_raw.clone());
            analytic_raw.fidelity = fidelity;
            scan_fid.fidelity = fidelity;
            let a = timed_secure(cfg, &analytic_raw, name, None)?;
            let s = timed_secure(cfg, &scan_fid, name, Some(&loaded))?;
            let (pa, _) = peak_and_force(&a.solution);
            let (ps, _) = peak_and_force(&s.solution);
            let ratio = s.total_s / a.total_s;
            rows.push(ScanSecureRow {
                scene: name.clone(),
                fidelity: fidelity_name(fidelity),
                cells: a.cells,
                analytic_ms: a.total_s * 1e3,
                scan_ms: s.total_s * 1e3,
                analytic_validate_ms: a.validate_s * 1e3,
                scan_validate_ms: s.validate_s * 1e3,
                ratio,
                within_target: ratio <= SECURE_RATIO_TARGET,
                analytic_peak_kpa: pa * 1e-3,
                scan_peak_kpa: ps * 1e-3,
                peak_difference: (ps / pa - 1.0).abs(),
                peak_within_target: (ps / pa - 1.0).abs() <= PEAK_DIFFERENCE_TARGET,
                converged: converged(&a.solution) && converged(&s.solution),
                repeats: a.runs.min(s.runs),
            });
        }
    }
    Ok(rows)
}

/// Study "OpenLimb scene": [`Config::openlimb_scene`] end to end on [`Config::openlimb_stl`],
/// once; `None` when the caller gave no such scene.
pub fn scan_scene(
    cfg: &Config,
    progress: &dyn Fn(&str),
) -> Result<Option<ScanSceneRow>, VerifyError> {
    let Some((name, text)) = &cfg.openlimb_scene else {
        return Ok(None);
    };
    progress(&format!("scan scene: {name}"));
    let t = Instant::now();
    let raw = parse_scene(text, name).map_err(|e| case_err(name, e))?;
    let loaded = load_scan(&raw, name, &cfg.openlimb_stl).map_err(|e| case_err(name, e))?;
    let load_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let scene = validate_with(&raw, name, Some(&loaded)).map_err(|e| case_err(name, e))?;
    let sol = solve_scene(&scene);
    let solve_s = t.elapsed().as_secs_f64();
    Ok(Some(ScanSceneRow {
        scene: name.clone(),
        load_ms: load_s * 1e3,
        solve_ms: solve_s * 1e3,
        total_ms: (load_s + solve_s) * 1e3,
        load_cases: sol.load_cases.len(),
        peak_kpa: peak_and_force(&sol).0 * 1e-3,
        converged: converged(&sol),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How closely the loaded scan's crop lands on the analytic limb's ends (m).
    const CROP_M: f64 = 1e-9;

    #[test]
    fn best_of_runs_at_least_once_at_most_repeats_and_stops_at_the_budget() {
        let mut calls = 0;
        let (_, runs, last) = best_of(4, f64::INFINITY, || {
            calls += 1;
            Ok(calls)
        })
        .expect("runs");
        assert_eq!((runs, last, calls), (4, 4, 4));
        let (_, runs, _) = best_of(0, f64::INFINITY, || Ok(())).expect("runs");
        assert_eq!(runs, 1);
        let (_, runs, _) = best_of(10, 0.0, || Ok(())).expect("runs");
        assert_eq!(runs, 1, "a zero budget is spent by the first run");
    }

    #[test]
    fn the_analytic_scan_of_h3_loads_as_a_limb_of_the_same_length() {
        let name = "h3-shank.ron";
        let mut raw =
            parse_scene(include_str!("../../../../designs/h3-shank.ron"), name).expect("parses");
        raw.gait = None;
        let length = validate(&raw, name).expect("valid").limb.length_m();
        let (scan_raw, stl) = analytic_scan(&raw, name).expect("meshes");
        let loaded = load_scan(&scan_raw, name, &stl).expect("loads");
        let (from, to) = loaded.limb.z_range_m();
        assert!(
            from.abs() <= CROP_M,
            "the crop starts at the limb's z = 0: {from}"
        );
        assert!((to - length).abs() <= CROP_M, "{to} against {length}");
        assert_eq!(loaded.report.bodies.len(), 1, "one closed body");
    }
}
