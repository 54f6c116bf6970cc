//! Deterministic sweeps of a design space, shardable across machines.
//!
//! * **Grid** `n`: every combination of `n` evenly spaced levels per continuous parameter (both
//!   bounds included; one level is the middle) and every choice of each discrete one. Design
//!   `i` is the mixed-radix number whose first parameter varies slowest.
//! * **Latin hypercube** `n`, seed `S`: for each parameter an independent random permutation
//!   `π` of the `n` strata, design `i` at `(π(i) + r) / n` with `r ∈ [0, 1)`; all draws from
//!   Xoshiro256++ seeded with `S`, generated for the whole plan in one fixed order, so a design's
//!   coordinates do not depend on which shard asks for it.
//! * **Shard** `K/N` (1-based): the designs `i` with `i mod N = K − 1`.
//!
//! A sweep writes one CSV row per design, `design_index, <parameters>, <metrics>`, with fixed
//! float formatting ([`FLOAT_DECIMALS`] decimals), sorted by `design_index`. [`merge`] checks
//! that the headers agree, sorts by `design_index`, rejects duplicates and gaps, and writes the
//! same bytes: merging the shards of a sweep reproduces the unsharded CSV exactly, whatever the
//! thread counts.

use crate::error::OptimiseError;
use crate::objective::{evaluate, kpa, mm, score, Metrics};
use crate::space::{DesignSpace, Value};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use std::fmt::Write as _;

/// Decimals of every float in a sweep CSV.
pub const FLOAT_DECIMALS: usize = 6;
/// Largest number of designs a sweep plan may hold.
pub(crate) const MAX_DESIGNS: usize = 100_000_000;
/// Designs evaluated between progress reports.
pub(crate) const PROGRESS_CHUNK: usize = 64;

/// How designs are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Every combination of this many levels per continuous parameter.
    Grid(usize),
    /// A Latin hypercube.
    Lhs {
        /// Designs (`1..=MAX_DESIGNS`).
        samples: usize,
        /// Seed of its draws.
        seed: u64,
    },
}

/// Which part of the plan this run evaluates (`index` is 1-based, `index ≤ count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 1.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parse `K/N`.
    pub fn parse(s: &str) -> Result<Shard, OptimiseError> {
        let err = || OptimiseError::Sweep {
            field: "--shard".into(),
            value: s.to_string(),
            expected: "K/N with 1 ≤ K ≤ N, e.g. 2/4".into(),
        };
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let index: usize = k.trim().parse().map_err(|_| err())?;
        let count: usize = n.trim().parse().map_err(|_| err())?;
        if count == 0 || index == 0 || index > count {
            return Err(err());
        }
        Ok(Shard { index, count })
    }

    /// True when design `design` belongs to this shard.
    pub fn contains(&self, design: usize) -> bool {
        // the fields are public: a hand-built `Shard { count: 0, .. }` holds nothing
        self.count > 0 && design % self.count == self.index.wrapping_sub(1)
    }
}

/// A sweep plan: the unit points of every design.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// One unit point per design, by design index.
    pub points: Vec<Vec<f64>>,
}

/// Build the plan of a sampling over a space.
pub fn plan(space: &DesignSpace, sampling: Sampling) -> Result<Plan, OptimiseError> {
    let d = space.dimension();
    match sampling {
        Sampling::Grid(n) => {
            if n == 0 {
                return Err(OptimiseError::Sweep {
                    field: "--grid".into(),
                    value: "0".into(),
                    expected: "give at least 1 level per parameter".into(),
                });
            }
            let levels: Vec<usize> = space.parameters.iter().map(|p| p.grid_levels(n)).collect();
            let total = levels
                .iter()
                .try_fold(1usize, |acc, &l| acc.checked_mul(l))
                .filter(|&t| t <= MAX_DESIGNS)
                .ok_or_else(|| OptimiseError::Sweep {
                    field: "--grid".into(),
                    value: n.to_string(),
                    expected: format!(
                        "{n} levels over {d} parameters is more than {MAX_DESIGNS} designs: \
                         use fewer levels or --lhs"
                    ),
                })?;
            let points = (0..total)
                .map(|i| {
                    let mut rest = i;
                    // `levels` has one entry per parameter, each ≥ 1 (`n ≥ 1`, and config
                    // rejects an empty choice list), so the indexing and `%` cannot panic
                    let mut digits = vec![0usize; d];
                    for j in (0..d).rev() {
                        digits[j] = rest % levels[j];
                        rest /= levels[j];
                    }
                    space
                        .parameters
                        .iter()
                        .zip(&digits)
                        .zip(&levels)
                        .map(|((p, &k), &l)| p.grid_coordinate(k, l))
                        .collect()
                })
                .collect();
            Ok(Plan { points })
        }
        Sampling::Lhs { samples, seed } => {
            if samples == 0 || samples > MAX_DESIGNS {
                return Err(OptimiseError::Sweep {
                    field: "--lhs".into(),
                    value: samples.to_string(),
                    expected: format!("must lie in 1..={MAX_DESIGNS}"),
                });
            }
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let mut columns: Vec<Vec<f64>> = Vec::with_capacity(d);
            for _ in 0..d {
                let mut perm: Vec<usize> = (0..samples).collect();
                // Fisher–Yates with an unbiased bounded draw
                for i in (1..samples).rev() {
                    // `j ≤ i`, a `usize` already: the cast back is exact
                    let j = bounded(&mut rng, i as u64 + 1) as usize;
                    perm.swap(i, j);
                }
                let col = perm
                    .iter()
                    .map(|&s| (s as f64 + unit(&mut rng)) / samples as f64)
                    .collect();
                columns.push(col);
            }
            // every column holds `samples` strata
            let points = (0..samples)
                .map(|i| columns.iter().map(|c| c[i]).collect())
                .collect();
            Ok(Plan { points })
        }
    }
}

/// A uniform draw in `[0, 1)` (the swarm's draw).
fn unit(rng: &mut Xoshiro256PlusPlus) -> f64 {
    crate::solvers::particle_swarm::uniform(rng)
}

/// Draws [`bounded`] makes before it gives up rejecting. A draw is rejected with probability
/// `(2⁶⁴ mod n) / 2⁶⁴ < n / 2⁶⁴ ≤ 6·10⁻¹² ` for `n ≤ MAX_DESIGNS`, so 16 rejections in a row
/// (probability below 10⁻¹⁸⁰) never happen in practice; the budget only bounds the loop.
const BOUNDED_DRAW_BUDGET: usize = 16;

/// Uniform integer in `0..n` (`n ≥ 1`) by rejection (no modulo bias), within
/// [`BOUNDED_DRAW_BUDGET`] draws (then the last draw's remainder, biased by at most `n / 2⁶⁴`).
fn bounded(rng: &mut Xoshiro256PlusPlus, n: u64) -> u64 {
    let n = n.max(1);
    let zone = u64::MAX - (u64::MAX % n);
    let mut x = rng.next_u64();
    for _ in 1..BOUNDED_DRAW_BUDGET {
        if x < zone {
            break;
        }
        x = rng.next_u64();
    }
    x % n
}

/// Metric columns of a sweep CSV.
pub(crate) const METRIC_COLUMNS: [&str; 11] = [
    "status",
    "feasible",
    "score",
    "worst_peak_pressure_kpa",
    "secured_peak_pressure_kpa",
    "worst_cop_shift_mm",
    "max_strap_skin_pressure_kpa",
    "max_displacement_mm",
    "max_outer_extent_mm",
    "separations",
    "slips",
];

/// Metric columns added after [`METRIC_COLUMNS`] when the space's objective or constraints read
/// the injury and comfort limits ([`crate::limits`]); a deep-tissue column is empty for a design
/// with no cuff on the soft-tissue rung. Spaces that read none keep their CSV byte for byte.
pub(crate) const LIMIT_COLUMNS: [&str; 6] = [
    "worst_p95_pressure_kpa",
    "max_area_above_discomfort_pct",
    "max_bone_pressure_kpa",
    "max_tissue_strain",
    "min_dti_margin_kpa",
    "max_trim_line_pressure_kpa",
];

/// Per-cuff columns after [`LIMIT_COLUMNS`], each `<cuff>.<column>` for every cuff of the base
/// scene: the secured state's measures of a rectification's done-when
/// ([`crate::limits::CuffMeasures`]); empty where a design has none.
pub(crate) const CUFF_COLUMNS: [&str; 4] = [
    "secured_peak_kpa",
    "peak_to_mean",
    "bone_pressure_kpa",
    "tissue_strain",
];

/// Whether a space's CSV carries [`LIMIT_COLUMNS`] and [`CUFF_COLUMNS`].
fn has_limit_columns(space: &DesignSpace) -> bool {
    space.objective.uses_limits() || space.constraints.limits.any()
}

/// The CSV header of a space's sweep.
pub fn header(space: &DesignSpace) -> String {
    let mut h = String::from("design_index");
    for n in space.names() {
        h.push(',');
        h.push_str(&n);
    }
    let limits: &[&str] = if has_limit_columns(space) {
        &LIMIT_COLUMNS
    } else {
        &[]
    };
    for m in METRIC_COLUMNS.iter().chain(limits) {
        h.push(',');
        h.push_str(m);
    }
    if has_limit_columns(space) {
        for c in &space.base_scene.cuffs {
            for m in CUFF_COLUMNS {
                let _ = write!(h, ",{}.{m}", c.name);
            }
        }
    }
    h
}

fn fmt_f(x: f64) -> String {
    format!("{x:.prec$}", prec = FLOAT_DECIMALS)
}

/// One CSV row (no newline).
pub fn row(space: &DesignSpace, index: usize, point: &[f64], m: &Metrics) -> String {
    let mut r = index.to_string();
    for v in space.values(point) {
        r.push(',');
        match v {
            Value::Real(x) => r.push_str(&fmt_f(x)),
            Value::Choice(_, name) => r.push_str(&name),
        }
    }
    let w = space.objective.weights();
    let _ = write!(
        r,
        ",{},{},{},{},{},{},{},{},{},{},{}",
        m.status.word(),
        u8::from(space.constraints.met(m)),
        fmt_f(score(m, &space.constraints, w)),
        fmt_f(kpa(m.worst_peak_pressure_pa)),
        fmt_f(kpa(m.secured_peak_pressure_pa)),
        fmt_f(mm(m.worst_cop_shift_m)),
        fmt_f(kpa(m.max_strap_skin_pressure_pa)),
        fmt_f(mm(m.max_displacement_m)),
        fmt_f(mm(m.max_outer_extent_m)),
        m.separations,
        m.slips
    );
    if has_limit_columns(space) {
        let opt = |x: Option<f64>, f: fn(f64) -> f64| x.map_or(String::new(), |v| fmt_f(f(v)));
        let _ = write!(
            r,
            ",{},{},{},{},{},{}",
            fmt_f(kpa(m.worst_p95_pressure_pa)),
            fmt_f(100.0 * m.max_area_above_discomfort_fraction),
            opt(m.max_bone_pressure_pa, kpa),
            opt(m.max_tissue_strain, |x| x),
            opt(m.min_dti_margin_pa, kpa),
            fmt_f(kpa(m.max_trim_line_pressure_pa))
        );
        let c = &m.per_cuff;
        let at = |v: &[Option<f64>], i: usize| v.get(i).copied().flatten();
        for i in 0..space.base_scene.cuffs.len() {
            let _ = write!(
                r,
                ",{},{},{},{}",
                opt(at(&c.secured_peak_pa, i), kpa),
                opt(at(&c.peak_to_mean, i), |x| x),
                opt(at(&c.bone_pressure_pa, i), kpa),
                opt(at(&c.tissue_strain, i), |x| x)
            );
        }
    }
    r
}

/// Evaluate the shard's designs of a plan in parallel (collected in design order) and return
/// the CSV. `progress(done, total)` is called after every chunk of designs.
pub fn sweep_csv(
    space: &DesignSpace,
    plan: &Plan,
    shard: Shard,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> String {
    let indices: Vec<usize> = (0..plan.points.len())
        .filter(|&i| shard.contains(i))
        .collect();
    let file = space.base_path.display().to_string();
    let mut out = header(space);
    out.push('\n');
    let total = indices.len();
    let mut done = 0;
    for chunk in indices.chunks(PROGRESS_CHUNK) {
        let rows: Vec<String> = chunk
            .par_iter()
            // `i` was drawn from `0..plan.points.len()`
            .map(|&i| {
                let m = evaluate(
                    &space.search_design(&plan.points[i]),
                    &file,
                    space.scan.as_ref(),
                );
                row(space, i, &plan.points[i], &m)
            })
            .collect();
        for r in rows {
            out.push_str(&r);
            out.push('\n');
        }
        done += chunk.len();
        progress(done, total);
    }
    out
}

/// Merge sweep CSVs (`(file name, text)`): headers must match; rows are sorted by
/// `design_index`; duplicates and gaps (a missing shard) are errors.
pub fn merge(files: &[(String, String)]) -> Result<String, OptimiseError> {
    merge_rows(files, "design_index")
}

/// [`merge`] for any sharded table whose first column is `index_column` (a population's
/// `limb_index`).
pub fn merge_rows(files: &[(String, String)], index_column: &str) -> Result<String, OptimiseError> {
    let Some((first_name, first)) = files.first() else {
        return Err(OptimiseError::Merge {
            file: "(none)".into(),
            message: "give at least one CSV file to merge".into(),
        });
    };
    let head = first.lines().next().unwrap_or_default().to_string();
    if !head.starts_with(index_column) {
        return Err(OptimiseError::Merge {
            file: first_name.clone(),
            message: format!("not a sharded table: its header does not start with {index_column}"),
        });
    }
    let mut rows: Vec<(usize, &str, &str)> = Vec::new();
    for (name, text) in files {
        let mut lines = text.lines();
        let h = lines.next().unwrap_or_default();
        if h != head {
            return Err(OptimiseError::Merge {
                file: name.clone(),
                message: format!(
                    "its header differs from {first_name}'s (another design space?):\n  {h}\n  {head}"
                ),
            });
        }
        for (ln, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let idx = line
                .split(',')
                .next()
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or_else(|| OptimiseError::Merge {
                    file: name.clone(),
                    message: format!("line {}: no {index_column} in {line:?}", ln + 2),
                })?;
            rows.push((idx, line, name));
        }
    }
    rows.sort_by_key(|r| r.0);
    // windows of two: `w[0]` and `w[1]` exist
    for w in rows.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(OptimiseError::Merge {
                file: w[1].2.to_string(),
                message: format!(
                    "{index_column} {} appears twice (also in {}): the same shard given twice?",
                    w[1].0, w[0].2
                ),
            });
        }
    }
    for (expect, r) in rows.iter().enumerate() {
        if r.0 != expect {
            return Err(OptimiseError::Merge {
                file: r.2.to_string(),
                message: format!(
                    "{index_column} {expect} is missing (next is {}): is a shard missing?",
                    r.0
                ),
            });
        }
    }
    let mut out = head;
    out.push('\n');
    for r in rows {
        out.push_str(r.1);
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parse_and_membership() {
        let s = Shard::parse("2/3").expect("valid shard");
        assert_eq!(s, Shard { index: 2, count: 3 });
        assert!(s.contains(1) && s.contains(4) && !s.contains(0));
        for bad in ["0/3", "4/3", "1/0", "x/2", "3"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn merge_rejects_gaps_duplicates_and_header_mismatch() {
        let a = ("a".to_string(), "design_index,x\n0,1\n2,3\n".to_string());
        let b = ("b".to_string(), "design_index,x\n1,2\n".to_string());
        assert_eq!(
            merge(&[b.clone(), a.clone()]).expect("merges"),
            "design_index,x\n0,1\n1,2\n2,3\n"
        );
        assert!(merge(std::slice::from_ref(&a)).is_err()); // 1 missing
        assert!(merge(&[a.clone(), b.clone(), b.clone()]).is_err());
        let c = ("c".to_string(), "design_index,y\n1,2\n".to_string());
        assert!(merge(&[a, c]).is_err());
    }

    #[test]
    fn bounded_draws_stay_below_n_and_an_empty_hand_built_shard_holds_nothing() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for n in [1, 2, 3, 7, 1000, MAX_DESIGNS as u64] {
            for _ in 0..100 {
                assert!(bounded(&mut rng, n) < n);
            }
        }
        assert_eq!(bounded(&mut rng, 0), 0);
        let empty = Shard { index: 0, count: 0 };
        assert!(!(0..10).any(|i| empty.contains(i)));
    }
}
