//! Robust evaluation: a design scored on a population's limbs instead of one.
//!
//! Each design of a search is put on every limb of the subsample (the population's first
//! `robust_limbs`, each prepared once: its limb block and its loaded scan), solved, and the
//! per-limb metrics are reduced to one [`Metrics`]: over the limbs the design fits and holds,
//! the population's statistic `S` (P95, max or mean) of each figure — `S(P_i)` for the worst
//! peak, `S(C_i)` for the CoP shift, likewise the displacement, the strap skin pressure and the
//! secured peak — and the share fitted, which the search's `min_fitted_fraction` constraint
//! holds at the population's `min_fitted`. The objective is then the space's own,
//! `J = w_P S(P) + w_C S(C)`, feasibility first.

use crate::error::PopulationError;
use crate::evaluate::{for_population, load, one_line, Outcome};
use crate::limb::PreparedLimb;
use crate::model::{Population, Statistic};
use cuff_optimise::limits::CuffMeasures;
use cuff_optimise::{evaluate, DesignSpace, EvalStatus, Evaluator, Failure, Metrics};
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::SceneFile;
use rayon::prelude::*;

impl Population {
    /// Make `space` a robust search on this population: the share of limbs fitted must reach
    /// `min_fitted`, and the space's fingerprint names the population, so that a checkpoint
    /// resumes only the same robust search. Score it with [`Robust`].
    pub fn make_robust(&self, space: &mut DesignSpace) {
        space.constraints.min_fitted_fraction = self.min_fitted;
        space.fingerprint = format!("{}|population {}", space.fingerprint, self.fingerprint);
    }
}

/// A population's limbs ready to score designs.
pub struct Robust {
    limbs: Vec<(PreparedLimb, Option<LoadedScan>)>,
    statistic: Statistic,
    file: String,
}

impl Robust {
    /// Prepare the first `population.robust_limbs` limbs for variants of `design` (named `file`;
    /// scans are loaded here, once). A limb whose scan cannot be loaded is refused (it could not
    /// carry any variant).
    pub fn new(
        population: &Population,
        design: &SceneFile,
        file: &str,
    ) -> Result<Robust, PopulationError> {
        let limbs = (0..population.robust_limbs)
            .into_par_iter()
            .map(|i| {
                let draw = population.draw(i);
                let mut p = population.prepare(design, file, &draw)?;
                let scene = for_population(p.apply(design), None);
                let scan = load(&p, &scene, file).map_err(|e| PopulationError::Design {
                    design: file.to_string(),
                    message: format!(
                        "limb {i}: its scan cannot be loaded: {}",
                        one_line(&e.to_string())
                    ),
                })?;
                // the mesh's bytes are in the loaded scan now (2 MB an OpenLimbTT limb)
                p.mesh = None;
                Ok((p, scan))
            })
            .collect::<Result<Vec<_>, PopulationError>>()?;
        Ok(Robust {
            limbs,
            statistic: population.statistic,
            file: file.to_string(),
        })
    }

    /// How many limbs each design is scored on.
    pub fn limbs(&self) -> usize {
        self.limbs.len()
    }

    /// The design's metrics on each limb, in limb order.
    pub(crate) fn per_limb(&self, design: &SceneFile) -> Vec<Metrics> {
        self.limbs
            .par_iter()
            .map(|(p, scan)| {
                let scene = for_population(p.apply(design), None);
                evaluate(&scene, &self.file, scan.as_ref())
            })
            .collect()
    }
}

impl Evaluator for Robust {
    fn evaluate(&self, design: &SceneFile) -> Metrics {
        aggregate(&self.per_limb(design), self.statistic)
    }
}

/// Reduce per-limb metrics to the robust ones (module docs). With no limb fitted: the first
/// limb's failure, with a fitted share of 0.
pub fn aggregate(per_limb: &[Metrics], statistic: Statistic) -> Metrics {
    let fitted: Vec<&Metrics> = per_limb
        .iter()
        .filter(|m| Outcome::of(m).0.holds())
        .collect();
    let share = if per_limb.is_empty() {
        0.0
    } else {
        fitted.len() as f64 / per_limb.len() as f64
    };
    if fitted.is_empty() {
        let status = per_limb
            .first()
            .map_or(EvalStatus::Failed(Failure::NotHeld), |m| match m.status {
                EvalStatus::Solved => EvalStatus::Failed(Failure::NotHeld),
                ref s => s.clone(),
            });
        return Metrics::unsolved(status);
    }
    let s = |f: fn(&Metrics) -> f64| {
        let v: Vec<f64> = fitted.iter().map(|m| f(m)).collect();
        statistic.of(&v).unwrap_or(0.0)
    };
    // a deep-tissue measure only when every fitted limb has it
    let opt = |f: fn(&Metrics) -> Option<f64>| {
        let v: Option<Vec<f64>> = fitted.iter().map(|m| f(m)).collect();
        v.and_then(|v| statistic.of(&v))
    };
    Metrics {
        status: EvalStatus::Solved,
        worst_peak_pressure_pa: s(|m| m.worst_peak_pressure_pa),
        secured_peak_pressure_pa: s(|m| m.secured_peak_pressure_pa),
        secured_peak_sum_pa: s(|m| m.secured_peak_sum_pa),
        worst_cop_shift_m: s(|m| m.worst_cop_shift_m),
        max_strap_skin_pressure_pa: s(|m| m.max_strap_skin_pressure_pa),
        max_displacement_m: s(|m| m.max_displacement_m),
        max_outer_extent_m: fitted
            .iter()
            .map(|m| m.max_outer_extent_m)
            .fold(0.0, f64::max),
        separations: 0,
        slips: 0,
        fitted_fraction: share,
        worst_p95_pressure_pa: s(|m| m.worst_p95_pressure_pa),
        max_area_above_discomfort_fraction: s(|m| m.max_area_above_discomfort_fraction),
        max_bone_pressure_pa: opt(|m| m.max_bone_pressure_pa),
        max_tissue_strain: opt(|m| m.max_tissue_strain),
        // smaller is worse: the statistic of the negated margins, negated back
        min_dti_margin_pa: opt(|m| m.min_dti_margin_pa.map(|x| -x)).map(|x| -x),
        max_peak_to_mean: s(|m| m.max_peak_to_mean),
        per_cuff: per_cuff_statistic(&fitted, statistic),
        max_trim_line_pressure_pa: s(|m| m.max_trim_line_pressure_pa),
    }
}

/// Per cuff, the statistic over the fitted limbs of each of its measures; `None` where some
/// fitted limb has none (a cuff off the soft-tissue rung, or not touching).
fn per_cuff_statistic(fitted: &[&Metrics], statistic: Statistic) -> CuffMeasures {
    let cuffs = fitted
        .iter()
        .map(|m| m.per_cuff.secured_peak_pa.len())
        .max()
        .unwrap_or(0);
    let of = |pick: fn(&CuffMeasures) -> &Vec<Option<f64>>| -> Vec<Option<f64>> {
        (0..cuffs)
            .map(|i| {
                let v: Option<Vec<f64>> = fitted
                    .iter()
                    .map(|m| pick(&m.per_cuff).get(i).copied().flatten())
                    .collect();
                v.and_then(|v| statistic.of(&v))
            })
            .collect()
    };
    CuffMeasures {
        secured_peak_pa: of(|d| &d.secured_peak_pa),
        peak_to_mean: of(|d| &d.peak_to_mean),
        bone_pressure_pa: of(|d| &d.bone_pressure_pa),
        tissue_strain: of(|d| &d.tissue_strain),
    }
}
