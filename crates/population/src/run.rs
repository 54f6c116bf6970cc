//! A population run: one design on every limb of a shard, in parallel, collected in limb order
//! (so the table does not depend on the thread count).

use crate::custom::custom_design;
use crate::evaluate::{evaluate_limb, LimbResult};
use crate::model::Population;
use crate::rectify::Rectify;
use cuff_optimise::Shard;
use cuff_strap::scene::{Resolution, SceneFile};
use rayon::prelude::*;

/// Limbs evaluated between progress reports.
const PROGRESS_CHUNK: usize = 16;

/// What a run evaluates.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// This run's part of the population.
    pub shard: Shard,
    /// Solve at this resolution instead of the design's.
    pub fidelity: Option<Resolution>,
    /// Also evaluate each of limbs `0..custom_limbs` with its own custom cuff.
    pub custom_limbs: usize,
    /// Rectify those custom cuffs, each by its own bounded search ([`crate::rectify`]); the
    /// searches run inside the limb loop, their results collected in limb order.
    pub rectify: Option<&'a Rectify>,
}

/// Evaluate `design` (named `file`) on the shard's limbs; `progress(done, total)` after every
/// chunk.
pub fn run(
    population: &Population,
    design: &SceneFile,
    file: &str,
    opts: RunOptions<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<LimbResult> {
    let custom = custom_design(design);
    let mine: Vec<usize> = (0..population.limbs)
        .filter(|&i| opts.shard.contains(i))
        .collect();
    let mut out = Vec::with_capacity(mine.len());
    for chunk in mine.chunks(PROGRESS_CHUNK) {
        let rows: Vec<LimbResult> = chunk
            .par_iter()
            .map(|&i| {
                let draw = population.draw(i);
                let c = (i < opts.custom_limbs).then_some(&custom);
                match (c, opts.rectify) {
                    (Some(c), Some(r)) => {
                        r.evaluate_limb(population, design, file, &draw, opts.fidelity, c)
                    }
                    _ => evaluate_limb(population, design, file, &draw, opts.fidelity, c),
                }
            })
            .collect();
        out.extend(rows);
        progress(out.len(), mine.len());
    }
    out
}
