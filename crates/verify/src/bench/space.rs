//! (f) Sweep throughput and (g) the presets over a design-space sample.

use super::*;

/// Smallest sweep time (s) the throughput divides by.
const MIN_SWEEP_S: f64 = 1e-9;

/// Sweep throughput.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    /// The space's file name.
    pub space: String,
    /// The fidelity the sweep ran at.
    pub fidelity: String,
    /// Designs evaluated.
    pub designs: usize,
    /// Threads of the sweep.
    pub threads: usize,
    /// Wall time of the sweep (s).
    pub seconds: f64,
    /// `designs / seconds`.
    pub designs_per_second: f64,
}

/// One cell size over the design-space sample (study g).
#[derive(Debug, Clone, Serialize)]
pub struct SpaceRow {
    /// The cell size, labelled.
    pub size: String,
    /// Designs that converged at this size and at the reference size.
    pub designs: usize,
    /// Largest, 90th-percentile (nearest rank) and median `|peak / peak_ref − 1|` over them.
    pub worst_error: f64,
    /// 90th-percentile (nearest rank) error.
    pub p90_error: f64,
    /// Median error.
    pub median_error: f64,
    /// Median solve time (`secure`, ms).
    pub median_ms: f64,
}

/// (f) Designs per second of the optimiser's sweep (LHS, seed 1) over `h3-shank-space.ron`.
pub fn sweep(cfg: &Config, progress: &dyn Fn(&str)) -> Result<SweepRow, VerifyError> {
    progress("sweep: h3-shank-space.ron");
    let space = &cfg.space;
    let designs = if cfg.quick { 16 } else { 256 };
    let p = plan(
        space,
        Sampling::Lhs {
            samples: designs,
            seed: 1,
        },
    )
    .map_err(|e| VerifyError::Case {
        case: "sweep plan".into(),
        reason: e.to_string(),
    })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.sweep_threads.max(1))
        .build()
        .map_err(|e| VerifyError::Case {
            case: "thread pool".into(),
            reason: e.to_string(),
        })?;
    let t = Instant::now();
    let csv = pool.install(|| sweep_csv(space, &p, Shard { index: 1, count: 1 }, &|_, _| {}));
    let seconds = t.elapsed().as_secs_f64();
    let evaluated = csv.lines().count().saturating_sub(1);
    Ok(SweepRow {
        space: "h3-shank-space.ron".into(),
        fidelity: fidelity_name(space.search_fidelity),
        designs: evaluated,
        threads: cfg.sweep_threads.max(1),
        seconds,
        designs_per_second: evaluated as f64 / seconds.max(MIN_SWEEP_S),
    })
}

/// Designs of study (g).
pub const SPACE_DESIGNS: usize = 24;
/// Seed of the Latin hypercube of study (g).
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
) -> Result<(Vec<SpaceRow>, usize, String), VerifyError> {
    progress("presets over h3-shank-space.ron");
    let space = &cfg.space;
    let (designs, sizes): (usize, &[CellSize]) = if cfg.quick {
        (4, &SCENE_SIZES_QUICK)
    } else {
        (SPACE_DESIGNS, &SPACE_SIZES)
    };
    let p = plan(
        space,
        Sampling::Lhs {
            samples: designs,
            seed: SPACE_SEED,
        },
    )
    .map_err(|e| VerifyError::Case {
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
