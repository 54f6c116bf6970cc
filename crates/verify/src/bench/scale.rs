//! (d) Scale: the one-cuff Winkler scene at growing cell counts, and (e) one Winkler evaluation
//! in ns per cell.

use super::*;

/// Smallest time (ms) the scale fit takes the logarithm of (a case too quick to time).
const MIN_TIME_MS: f64 = 1e-6;

/// One scale case.
#[derive(Debug, Clone, Serialize)]
pub struct ScaleRow {
    /// Cells of the cuff grid.
    pub cells: usize,
    /// Cells around the arc.
    pub n_arc: usize,
    /// Cells along the axis.
    pub n_axial: usize,
    /// Whether the securing solve converged.
    pub converged: bool,
    /// Wall time of validate + secure (ms).
    pub time_ms: f64,
    /// Secured peak pressure (kPa).
    pub peak_kpa: f64,
    /// Peak resident memory of the process during this case (MiB), where Linux reports it.
    pub peak_rss_mib: Option<f64>,
}

/// Cost of one Winkler evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct EvalRow {
    /// Cells of the grid.
    pub cells: usize,
    /// Cells in contact at the secured pose.
    pub active_cells: usize,
    /// Threads of the evaluation.
    pub threads: usize,
    /// Evaluations timed.
    pub repeats: usize,
    /// Median wall time of one evaluation divided by the number of cells.
    pub ns_per_cell: f64,
    /// Median wall time of one evaluation divided by the number of cells in contact.
    pub ns_per_active_cell: f64,
}

/// The one-cuff scene of the scale and evaluation studies: the distal cuff of `h3-shank.ron`
/// with its strap, X and Y free, no optional block, Winkler.
fn one_cuff(cfg: &Config) -> Result<SceneFile, VerifyError> {
    let mut raw = stripped(&read_scene(cfg, SCENES[0])?);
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

/// (d) Scale: the one-cuff Winkler scene at growing cell counts.
pub fn scale(cfg: &Config, progress: &dyn Fn(&str)) -> Result<(Vec<ScaleRow>, f64), VerifyError> {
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
        let reset = cfg.memory.is_some_and(|m| (m.reset_peak)());
        let (t, sol, cells) = timed_solve(&raw, "one-cuff", 1)?;
        let (peak, _) = peak_and_force(&sol);
        rows.push(ScaleRow {
            cells,
            n_arc,
            n_axial,
            converged: sol.converged(),
            time_ms: t * 1e3,
            peak_kpa: peak * 1e-3,
            peak_rss_mib: if reset {
                cfg.memory.and_then(|m| (m.peak_mib)())
            } else {
                None
            },
        });
    }
    Ok((rows.clone(), fit_exponent(&rows)))
}

/// Least-squares slope of `ln t` against `ln N`.
pub(crate) fn fit_exponent(rows: &[ScaleRow]) -> f64 {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| ((r.cells as f64).ln(), r.time_ms.max(MIN_TIME_MS).ln()))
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
pub fn winkler_eval(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<EvalRow>, VerifyError> {
    progress("winkler evaluation");
    let mut raw = one_cuff(cfg)?;
    raw.fidelity = Resolution::Fast;
    let (_, sol, _) = timed_solve(&raw, "one-cuff", 1)?;
    let scene = validate(&raw, "one-cuff").map_err(|e| VerifyError::Case {
        case: "one-cuff".into(),
        reason: e.to_string(),
    })?;
    let cuff = scene.cuffs.first().ok_or_else(|| VerifyError::Case {
        case: "one-cuff".into(),
        reason: "no cuff".into(),
    })?;
    let (n_arc, n_axial) = if cfg.quick { (400, 250) } else { (1000, 250) };
    let grid = cuff
        .surface
        .grid(n_arc, n_axial)
        .map_err(|e| VerifyError::Case {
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
            .map_err(|e| VerifyError::Case {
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
