//! `cuff sweep SPACE (--grid N | --lhs N --seed S) [--shard K/N] --out FILE.csv`: evaluate a
//! deterministic sample of a design space, one CSV row per design.

use crate::common::output::{ensure_dir, write_atomic};
use crate::Failure;
use cuff_optimise::{plan, sweep_csv, Sampling, Shard};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("sampling").required(true).args(["grid", "lhs"])))]
pub struct SweepArgs {
    /// Design space (RON), e.g. designs/h3-shank-space.ron
    pub space: PathBuf,
    /// Full grid: N levels per continuous parameter (bounds included), every choice of a discrete one
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
    /// Latin hypercube of N designs (with --seed)
    #[arg(long, value_name = "N", requires = "seed")]
    pub lhs: Option<usize>,
    /// Seed of the Latin hypercube
    #[arg(long)]
    pub seed: Option<u64>,
    /// Evaluate only shard K of N (1-based): designs with design_index mod N = K - 1
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// CSV file to write
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores); the CSV does not depend on it
    #[arg(long)]
    pub threads: Option<usize>,
}

pub fn run(args: &SweepArgs) -> Result<i32, Failure> {
    let t0 = Instant::now();
    let space = crate::optimise::load_space(&args.space)?;
    let sampling = match (args.grid, args.lhs, args.seed) {
        (Some(n), None, _) => Sampling::Grid(n),
        (None, Some(n), Some(seed)) => Sampling::Lhs { samples: n, seed },
        _ => {
            return Err(Failure::Input(
                "give --grid N, or --lhs N with --seed S".into(),
            ))
        }
    };
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(|e| Failure::Input(e.to_string()))?,
        None => Shard::ALL,
    };
    let plan = plan(&space, sampling).map_err(|e| Failure::Input(e.to_string()))?;
    let pool = crate::common::threads::thread_pool(args.threads)?;
    let mine = (0..plan.points.len())
        .filter(|&i| shard.contains(i))
        .count();
    let bar = ProgressBar::new(mine as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} designs  {per_sec}  eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    let csv = crate::common::threads::in_pool(pool.as_ref(), || {
        sweep_csv(&space, &plan, shard, &progress)
    });
    bar.finish_and_clear();
    if let Some(dir) = args.out.parent() {
        if !dir.as_os_str().is_empty() {
            ensure_dir(dir).map_err(Failure::Output)?;
        }
    }
    write_atomic(&args.out, csv.as_bytes()).map_err(Failure::Output)?;
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{mine} of {} designs (shard {}/{}) in {secs:.2} s ({:.1} designs/s); wrote {}",
        plan.points.len(),
        shard.index,
        shard.count,
        mine as f64 / secs.max(1e-9),
        args.out.display()
    );
    Ok(0)
}
