//! The population's summary, computed from the per-limb rows alone (so merged shards give the
//! unsharded run's summary): the share fitted, the spread of every figure over the fitted
//! limbs, the worst-served limbs with their parameters, and the cost of genericity.

use crate::evaluate::{LimbResult, Outcome};
use crate::model::{percentile, Population, Statistic};
use crate::table::ratios;
use cuff_strap::scene::{Resolution, SceneFile};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What was run: written into `summary.json` and checked equal across merged shards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The population's name.
    pub population: String,
    /// Its file as named.
    pub population_file: String,
    /// The design scene's name.
    pub design: String,
    /// Its file as named.
    pub design_file: String,
    /// How limbs are drawn, in words.
    pub model: String,
    /// The seed.
    pub seed: u64,
    /// The population's size.
    pub limbs: usize,
    /// The resolution the limbs were solved at.
    pub fidelity: String,
    /// The statistic of the robust objective.
    pub statistic: Statistic,
    /// The least share fitted a robust design needs.
    pub min_fitted: f64,
    /// The custom cuffs were evaluated on limbs `0..custom_limbs`.
    pub custom_limbs: usize,
    /// The per-limb parameters' names.
    pub parameters: Vec<String>,
    /// The cuffs' names.
    pub cuffs: Vec<String>,
    /// How the custom cuffs were rectified, when they were (absent: skin copies).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rectify: Option<RectifyMeta>,
}

/// How a run rectified its custom cuffs ([`crate::rectify`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RectifyMeta {
    /// The design space's file as named.
    pub space_file: String,
    /// Evaluations per limb, at most.
    pub max_evals: usize,
    /// The space's seed; limb `i` searches with `seed + i`.
    pub seed: u64,
    /// The space's parameter names (the `rectified_*` columns).
    pub parameters: Vec<String>,
}

impl Population {
    /// What a run of `design` (read from `design_file`) on this population at `fidelity` is,
    /// with custom cuffs on its first `custom_limbs` limbs (at most all of them).
    pub fn meta(
        &self,
        design: &SceneFile,
        design_file: &str,
        fidelity: Resolution,
        custom_limbs: usize,
    ) -> Meta {
        Meta {
            population: self.name.clone(),
            population_file: self.file.clone(),
            design: design
                .name
                .clone()
                .unwrap_or_else(|| design_file.to_string()),
            design_file: design_file.to_string(),
            model: self.describe(),
            seed: self.seed,
            limbs: self.limbs,
            fidelity: format!("{fidelity:?}"),
            statistic: self.statistic,
            min_fitted: self.min_fitted,
            custom_limbs: custom_limbs.min(self.limbs),
            parameters: self.parameter_names(),
            cuffs: design.cuffs.iter().map(|c| c.name.clone()).collect(),
            rectify: None,
        }
    }
}

/// The spread of a figure over limbs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Limbs it is taken over.
    pub n: usize,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
    /// Mean.
    pub mean: f64,
}

impl Spread {
    /// The spread of `v` (`None` when empty).
    pub fn of(v: &[f64]) -> Option<Spread> {
        Some(Spread {
            n: v.len(),
            p50: percentile(v, 0.5)?,
            p95: percentile(v, 0.95)?,
            max: percentile(v, 1.0)?,
            mean: Statistic::Mean.of(v)?,
        })
    }
}

/// A limb named in the summary, with what a maker needs to look at it again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Served {
    /// Its index.
    pub limb_index: usize,
    /// Its group.
    pub group: String,
    /// Its parameters by name.
    pub parameters: BTreeMap<String, f64>,
    /// Its girth at each cuff (mm).
    pub girth_mm: BTreeMap<String, Option<f64>>,
    /// What happened.
    pub outcome: Outcome,
    /// Its worst peak pressure (kPa), when solved.
    pub worst_peak_kpa: Option<f64>,
    /// Its worst CoP shift (mm), when solved.
    pub worst_cop_shift_mm: Option<f64>,
    /// Why, when not fitted.
    pub reason: String,
}

/// Both designs on the limbs of the custom subsample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Genericity {
    /// Limbs evaluated with their own custom cuff.
    pub limbs: usize,
    /// Of those, held by the generic design, and by the custom one.
    pub generic_fitted: usize,
    /// Held by their custom cuff.
    pub custom_fitted: usize,
    /// Held by both (the ratios are over these).
    pub both_fitted: usize,
    /// Custom / generic worst peak pressure.
    pub peak_ratio: Option<Spread>,
    /// Custom / generic worst CoP shift.
    pub cop_shift_ratio: Option<Spread>,
    /// The custom cuffs' worst peak (kPa) over the limbs they hold.
    pub custom_worst_peak_kpa: Option<Spread>,
    /// The generic design's worst peak (kPa) over the same subsample's limbs it holds.
    pub generic_worst_peak_kpa: Option<Spread>,
    /// Share of the limbs both hold whose custom peak is lower.
    pub custom_better_peak_share: Option<f64>,
    /// The rectified custom cuffs against their skin copies, when the run rectified them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rectified: Option<RectifiedSummary>,
}

/// The rectified custom cuffs against the skin copies they started from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RectifiedSummary {
    /// Limbs whose search found a design scoring better than the skin copy.
    pub rectified: usize,
    /// Limbs where nothing scored better: their custom cuff is the skin copy.
    pub skin_copy: usize,
    /// Limbs whose search could not run.
    pub not_searched: usize,
    /// Limbs held by their skin copy.
    pub skin_copy_fitted: usize,
    /// The skin copies' worst peak (kPa) over the limbs they hold.
    pub skin_copy_worst_peak_kpa: Option<Spread>,
    /// Custom (rectified) / skin-copy worst peak over the limbs both hold.
    pub rectified_peak_ratio: Option<Spread>,
    /// Evaluations per limb's search.
    pub evaluations: Option<Spread>,
}

/// The summary of a population run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// What was run.
    pub run: Meta,
    /// Limbs in the table.
    pub evaluated: usize,
    /// Limbs per outcome.
    pub outcomes: BTreeMap<String, usize>,
    /// Share of the evaluated limbs the cuffs fit (secured).
    pub fits_fraction: f64,
    /// Share they fit and hold: the fitted share.
    pub fitted_fraction: f64,
    /// Spread of each figure over the fitted limbs.
    pub figures: BTreeMap<String, Spread>,
    /// Spread of the girth at each cuff over all limbs built.
    pub girth_mm: BTreeMap<String, Spread>,
    /// The robust objective's statistic of the worst peak (kPa) and the worst CoP shift (mm).
    pub robust: BTreeMap<String, f64>,
    /// The fitted limbs with the highest worst peak, worst first (at most [`WORST_SERVED`]).
    pub worst_served: Vec<Served>,
    /// The limbs not fitted, by index (at most [`MAX_UNFITTED_LISTED`]).
    pub not_fitted: Vec<Served>,
    /// The cost of genericity, when custom cuffs were evaluated.
    pub genericity: Option<Genericity>,
}

/// One figure of a limb's [`crate::Figures`].
type Figure = fn(&crate::Figures) -> f64;

/// How many worst-served limbs the summary names.
pub const WORST_SERVED: usize = 5;
/// How many unfitted limbs it lists.
pub const MAX_UNFITTED_LISTED: usize = 20;

fn served(meta: &Meta, r: &LimbResult) -> Served {
    Served {
        limb_index: r.index,
        group: r.group.clone(),
        parameters: meta
            .parameters
            .iter()
            .cloned()
            .zip(r.parameters.iter().copied())
            .collect(),
        girth_mm: meta
            .cuffs
            .iter()
            .cloned()
            .zip(r.girth_mm.iter().copied())
            .collect(),
        outcome: r.generic.outcome,
        worst_peak_kpa: r.generic.figures.map(|f| f.worst_peak_kpa),
        worst_cop_shift_mm: r.generic.figures.map(|f| f.cop_shift_mm),
        reason: r.generic.reason.clone(),
    }
}

impl Summary {
    /// The summary of `rows` (any order) run as `meta` says.
    pub fn new(meta: Meta, rows: &[LimbResult]) -> Summary {
        let mut rows: Vec<&LimbResult> = rows.iter().collect();
        rows.sort_by_key(|r| r.index);
        let n = rows.len();
        let mut outcomes = BTreeMap::new();
        for r in &rows {
            *outcomes
                .entry(r.generic.outcome.word().to_string())
                .or_insert(0) += 1;
        }
        let fitted: Vec<&LimbResult> = rows
            .iter()
            .copied()
            .filter(|r| r.generic.outcome.holds())
            .collect();
        let share = |k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
        let fits = rows.iter().filter(|r| r.generic.outcome.fits()).count();
        let figure = |f: fn(&crate::Figures) -> f64| -> Vec<f64> {
            fitted
                .iter()
                .filter_map(|r| r.generic.figures.as_ref().map(f))
                .collect()
        };
        let columns: [(&str, Figure); 5] = [
            ("worst_peak_pressure_kpa", |f| f.worst_peak_kpa),
            ("worst_cop_shift_mm", |f| f.cop_shift_mm),
            ("max_displacement_mm", |f| f.displacement_mm),
            ("secured_peak_pressure_kpa", |f| f.secured_peak_kpa),
            ("max_strap_skin_pressure_kpa", |f| f.strap_skin_kpa),
        ];
        let figures = columns
            .iter()
            .filter_map(|(name, f)| Spread::of(&figure(*f)).map(|s| (name.to_string(), s)))
            .collect();
        let girth_mm = meta
            .cuffs
            .iter()
            .enumerate()
            .filter_map(|(k, c)| {
                let v: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.girth_mm.get(k).copied().flatten())
                    .collect();
                Spread::of(&v).map(|s| (c.clone(), s))
            })
            .collect();
        let mut robust = BTreeMap::new();
        if let Some(p) = meta.statistic.of(&figure(|f| f.worst_peak_kpa)) {
            robust.insert("worst_peak_pressure_kpa".to_string(), p);
        }
        if let Some(c) = meta.statistic.of(&figure(|f| f.cop_shift_mm)) {
            robust.insert("worst_cop_shift_mm".to_string(), c);
        }
        let mut by_peak = fitted.clone();
        by_peak.sort_by(|a, b| {
            let p = |r: &LimbResult| r.generic.figures.map_or(0.0, |f| f.worst_peak_kpa);
            p(b).total_cmp(&p(a)).then(a.index.cmp(&b.index))
        });
        let worst_served = by_peak
            .iter()
            .take(WORST_SERVED)
            .map(|r| served(&meta, r))
            .collect();
        let not_fitted = rows
            .iter()
            .filter(|r| !r.generic.outcome.holds())
            .take(MAX_UNFITTED_LISTED)
            .map(|r| served(&meta, r))
            .collect();
        let genericity = (meta.custom_limbs > 0).then(|| genericity(&rows));
        Summary {
            evaluated: n,
            outcomes,
            fits_fraction: share(fits),
            fitted_fraction: share(fitted.len()),
            figures,
            girth_mm,
            robust,
            worst_served,
            not_fitted,
            genericity,
            run: meta,
        }
    }
}

fn genericity(rows: &[&LimbResult]) -> Genericity {
    let sub: Vec<&LimbResult> = rows
        .iter()
        .copied()
        .filter(|r| r.custom.is_some())
        .collect();
    let custom_held = |r: &&&LimbResult| r.custom.as_ref().is_some_and(|c| c.outcome.holds());
    let pairs: Vec<(f64, f64)> = sub.iter().filter_map(|r| ratios(r)).collect();
    let peak: Vec<f64> = pairs
        .iter()
        .map(|p| p.0)
        .filter(|x| x.is_finite())
        .collect();
    let cop: Vec<f64> = pairs
        .iter()
        .map(|p| p.1)
        .filter(|x| x.is_finite())
        .collect();
    let custom_peaks: Vec<f64> = sub
        .iter()
        .filter(custom_held)
        .filter_map(|r| {
            r.custom
                .as_ref()
                .and_then(|c| c.figures)
                .map(|f| f.worst_peak_kpa)
        })
        .collect();
    let generic_peaks: Vec<f64> = sub
        .iter()
        .filter(|r| r.generic.outcome.holds())
        .filter_map(|r| r.generic.figures.map(|f| f.worst_peak_kpa))
        .collect();
    Genericity {
        limbs: sub.len(),
        generic_fitted: sub.iter().filter(|r| r.generic.outcome.holds()).count(),
        custom_fitted: sub.iter().filter(custom_held).count(),
        both_fitted: pairs.len(),
        peak_ratio: Spread::of(&peak),
        cop_shift_ratio: Spread::of(&cop),
        custom_worst_peak_kpa: Spread::of(&custom_peaks),
        generic_worst_peak_kpa: Spread::of(&generic_peaks),
        custom_better_peak_share: (!peak.is_empty())
            .then(|| peak.iter().filter(|&&x| x < 1.0).count() as f64 / peak.len() as f64),
        rectified: rectified_summary(&sub),
    }
}

/// The rectified custom cuffs of `sub` against their skin copies (`None` unless rectified).
fn rectified_summary(sub: &[&LimbResult]) -> Option<RectifiedSummary> {
    let rect: Vec<(&LimbResult, &crate::Rectified)> = sub
        .iter()
        .filter_map(|r| r.rectified.as_ref().map(|x| (*r, x)))
        .collect();
    if rect.is_empty() {
        return None;
    }
    let count = |k: crate::CustomKind| rect.iter().filter(|(_, x)| x.kind == k).count();
    let held = |e: &crate::Evaluation| e.outcome.holds().then_some(e.figures).flatten();
    let skin_peaks: Vec<f64> = rect
        .iter()
        .filter_map(|(_, x)| held(&x.skin_copy).map(|f| f.worst_peak_kpa))
        .collect();
    let ratio: Vec<f64> = rect
        .iter()
        .filter_map(|(r, x)| {
            let c = held(r.custom.as_ref()?)?;
            let s = held(&x.skin_copy)?;
            (s.worst_peak_kpa > 0.0).then(|| c.worst_peak_kpa / s.worst_peak_kpa)
        })
        .filter(|x| x.is_finite())
        .collect();
    let evals: Vec<f64> = rect.iter().map(|(_, x)| x.evaluations as f64).collect();
    Some(RectifiedSummary {
        rectified: count(crate::CustomKind::Rectified),
        skin_copy: count(crate::CustomKind::SkinCopy),
        not_searched: count(crate::CustomKind::NotSearched),
        skin_copy_fitted: skin_peaks.len(),
        skin_copy_worst_peak_kpa: Spread::of(&skin_peaks),
        rectified_peak_ratio: Spread::of(&ratio),
        evaluations: Spread::of(&evals),
    })
}
