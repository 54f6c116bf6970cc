//! Objectives and constraints from the injury and comfort limits (`cuff_foundation::limits`,
//! `docs/limits.md`): what a design's solve gives for them, and how far a design is from the
//! limits a space sets. All optional: a space that names none scores as before.
//!
//! Measured per design (`measure`, SI):
//!
//! * `P95 = max` over cuffs of the 95th-percentile cell pressure, over the secured state and
//!   every load case;
//! * `A_dis = max` over cuffs, secured state and load cases, of the share of the cuff's surface
//!   above the discomfort onset (13.7 kPa);
//! * `U = max` over cuffs of the secured state's peak over its own mean active pressure, the
//!   map's uniformity (1 for a uniform map; 0 when no cuff touches);
//! * `T = max` over cuffs of the secured pressure on the trim line (the outer ring of a cuff's
//!   cells: its wrap edges and axial ends), where an edge that bears concentrates pressure;
//! * on the soft-tissue rung (secured state; `None` when no cuff is on it): the largest
//!   bone-surface pressure `B`, the largest compressive tissue strain `ε`, and the smallest
//!   margin `m = P_DTI(t_wear) − B` to the deep-tissue-injury threshold at the scene's wear time.
//!
//! Constraints `g ≤ L` add to the violation `V` of `crate::Constraints::violation`:
//! `(B / L − 1)⁺`, `(ε / L − 1)⁺` and `(U / L − 1)⁺` as the other limits do; `(L − m)⁺ / max(L, 1 kPa)` for the
//! margin (a limit of 0 kPa is allowed: "never above the threshold", each kPa short counting 1);
//! `(A_dis − L)⁺ / max(L, 1 %)` for the share (0 % is allowed likewise), `(T − L)⁺ / max(L, 1 kPa)`
//! for the trim lines (0 kPa: edges that bear nothing). A deep-tissue limit on a
//! design with no cuff on the soft-tissue rung (the measure is missing) adds 1: a design is
//! never feasible for lack of a measure.
//!
//! **No deeper than the base** (`deep_tissue_below_base`): per cuff `i`, the design's
//! bone-surface pressure `B_i` and largest compressive strain `ε_i` against the base design's
//! `B_i⁰`, `ε_i⁰` (the skin copy, for a rectification space), measured once at validation at the
//! search's fidelity (in `rerank_constraints`, at the base scene's own): `V += Σ_i (B_i / B_i⁰ − 1)⁺ + (ε_i / ε_i⁰ − 1)⁺`, 1 for a cuff the base has
//! on the rung and the design does not. The orthotist's rule that a rectification moves load off
//! bone and deep tissue, not onto it; no threshold to cite, the patient's own skin copy is the
//! reference.

use cuff_foundation::limits::Limit;
use cuff_strap::scene::Scene;
use cuff_strap::solution::Solution;
use serde::{Deserialize, Serialize};

/// The scale of a margin's violation (Pa): each kPa short of a 0 kPa limit counts 1.
pub(crate) const MARGIN_VIOLATION_SCALE_PA: f64 = 1e3;
/// The scale of an area share's violation: each 1 % above a 0 % limit counts 1.
pub(crate) const SHARE_VIOLATION_SCALE: f64 = 0.01;

/// Per cuff (in the scene's order), the secured state's measures the done-when of a
/// rectification reads: the skin peak, its ratio to the cuff's own mean active pressure
/// (`None` for a cuff that does not touch), and the soft-tissue rung's deep-tissue answers
/// (`None` for a cuff not on the rung).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CuffMeasures {
    /// Secured skin peak \[Pa\] (absent in older checkpoints: none).
    #[serde(default)]
    pub secured_peak_pa: Vec<Option<f64>>,
    /// Secured peak over mean active pressure (absent in older checkpoints: none).
    #[serde(default)]
    pub peak_to_mean: Vec<Option<f64>>,
    /// Bone-surface pressure \[Pa\].
    pub bone_pressure_pa: Vec<Option<f64>>,
    /// Largest compressive tissue strain.
    pub tissue_strain: Vec<Option<f64>>,
}

impl CuffMeasures {
    /// The answers of a solve.
    pub(crate) fn of(sol: &Solution) -> CuffMeasures {
        let deep = |f: fn(&cuff_strap::solution::DeepTissueResult) -> f64| {
            sol.cuffs
                .iter()
                .map(|c| c.deep_tissue.as_ref().map(f))
                .collect()
        };
        let maps = || sol.cuffs.iter().map(|c| &c.metrics);
        CuffMeasures {
            secured_peak_pa: maps().map(|m| Some(m.peak_pa)).collect(),
            peak_to_mean: maps()
                .map(|m| (m.mean_active_pa > 0.0).then(|| m.peak_pa / m.mean_active_pa))
                .collect(),
            bone_pressure_pa: deep(|d| d.bone_pressure_pa),
            tissue_strain: deep(|d| d.max_compressive_strain),
        }
    }

    /// `Σ_i (x_i / x_i⁰ − 1)⁺` over both measures and every cuff the base `reference` has on the
    /// rung (1 where this design has no value there): the module docs' "no deeper than the base".
    pub fn excess_over(&self, reference: &CuffMeasures) -> f64 {
        let sum = |mine: &[Option<f64>], base: &[Option<f64>]| -> f64 {
            base.iter()
                .enumerate()
                .filter_map(|(i, b)| b.map(|b| (i, b)))
                .map(|(i, b)| match mine.get(i).copied().flatten() {
                    Some(x) if b > 0.0 => (x / b - 1.0).max(0.0),
                    Some(x) => f64::from(u8::from(x > b)),
                    None => 1.0,
                })
                .sum()
        };
        sum(&self.bone_pressure_pa, &reference.bone_pressure_pa)
            + sum(&self.tissue_strain, &reference.tissue_strain)
    }
}

/// The optional limits of a space (SI); `None` sets no constraint.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LimitConstraints {
    /// Limit on the largest bone-surface pressure \[Pa\].
    pub max_bone_pressure_pa: Option<f64>,
    /// Limit on the largest compressive tissue strain (no source: the user's choice).
    pub max_tissue_strain: Option<f64>,
    /// Least margin of the bone-surface pressure to the DTI threshold at the wear time \[Pa\].
    pub min_dti_margin_pa: Option<f64>,
    /// Limit on the share of a cuff's surface above the discomfort onset (0–1).
    pub max_area_above_discomfort_fraction: Option<f64>,
    /// Limit on a cuff's secured peak over its own mean active pressure (≥ 1; no source: a
    /// uniformity the user asks for).
    pub max_peak_to_mean: Option<f64>,
    /// "No deeper than the base" (module docs): the base design's per-cuff answers, which no
    /// cuff of a design may exceed.
    pub below_base: Option<CuffMeasures>,
    /// Limit on the pressure the cuffs' trim lines bear, secured \[Pa\] (no source: the user's
    /// choice; 0 asks for edges that carry nothing).
    pub max_trim_line_pressure_pa: Option<f64>,
}

impl LimitConstraints {
    /// Whether any limit is set.
    pub fn any(&self) -> bool {
        self.max_bone_pressure_pa.is_some()
            || self.max_tissue_strain.is_some()
            || self.min_dti_margin_pa.is_some()
            || self.max_area_above_discomfort_fraction.is_some()
            || self.max_peak_to_mean.is_some()
            || self.below_base.is_some()
            || self.max_trim_line_pressure_pa.is_some()
    }

    /// Whether a limit needs the soft-tissue rung's deep-tissue measures.
    pub fn needs_deep_tissue(&self) -> bool {
        self.max_bone_pressure_pa.is_some()
            || self.max_tissue_strain.is_some()
            || self.min_dti_margin_pa.is_some()
            || self.below_base.is_some()
    }

    /// The violation these limits add (module docs); 0 when every one is met.
    pub fn violation(&self, m: &LimitMeasures) -> f64 {
        let excess = |g: Option<f64>, limit: Option<f64>| match (g, limit) {
            (_, None) => 0.0,
            (None, Some(_)) => 1.0,
            (Some(g), Some(l)) => (g / l - 1.0).max(0.0),
        };
        let mut v = excess(m.max_bone_pressure_pa, self.max_bone_pressure_pa)
            + excess(m.max_tissue_strain, self.max_tissue_strain)
            + excess(Some(m.max_peak_to_mean), self.max_peak_to_mean);
        if let Some(l) = self.min_dti_margin_pa {
            v += match m.min_dti_margin_pa {
                None => 1.0,
                Some(g) => (l - g).max(0.0) / l.max(MARGIN_VIOLATION_SCALE_PA),
            };
        }
        if let Some(l) = self.max_area_above_discomfort_fraction {
            let g = m.max_area_above_discomfort_fraction;
            v += (g - l).max(0.0) / l.max(SHARE_VIOLATION_SCALE);
        }
        if let Some(l) = self.max_trim_line_pressure_pa {
            let g = m.max_trim_line_pressure_pa;
            v += (g - l).max(0.0) / l.max(MARGIN_VIOLATION_SCALE_PA);
        }
        v
    }
}

/// The limit measures of a solved design (module docs; SI). `crate::Metrics` holds them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LimitMeasures {
    /// `P95` \[Pa\].
    pub worst_p95_pressure_pa: f64,
    /// `A_dis` (0–1).
    pub max_area_above_discomfort_fraction: f64,
    /// `U` (secured state).
    pub max_peak_to_mean: f64,
    /// `B` \[Pa\]; `None` when no cuff is on the soft-tissue rung.
    pub max_bone_pressure_pa: Option<f64>,
    /// `ε`; likewise.
    pub max_tissue_strain: Option<f64>,
    /// `m` \[Pa\]; likewise.
    pub min_dti_margin_pa: Option<f64>,
    /// `T` \[Pa\] (secured state).
    pub max_trim_line_pressure_pa: f64,
}

/// The measures of the module docs over the secured state and every load case.
pub(crate) fn measure(scene: &Scene, sol: &Solution) -> LimitMeasures {
    let maps = sol.cuffs.iter().chain(
        sol.load_cases
            .iter()
            .flat_map(|l| l.cuffs.iter().map(|c| &c.result)),
    );
    let (mut p95, mut share): (f64, f64) = (0.0, 0.0);
    for c in maps {
        p95 = p95.max(c.metrics.p95_pa);
        share = share.max(c.limits.get(Limit::DiscomfortOnset).area_above_fraction);
    }
    let deep: Vec<_> = sol
        .cuffs
        .iter()
        .filter_map(|c| c.deep_tissue.as_ref())
        .collect();
    let fold = |f: &dyn Fn(&cuff_strap::solution::DeepTissueResult) -> f64,
                pick: fn(f64, f64) -> f64| {
        deep.iter().map(|d| f(d)).reduce(pick)
    };
    let uniformity = sol
        .cuffs
        .iter()
        .filter(|c| c.metrics.mean_active_pa > 0.0)
        .map(|c| c.metrics.peak_pa / c.metrics.mean_active_pa)
        .fold(0.0, f64::max);
    LimitMeasures {
        worst_p95_pressure_pa: p95,
        max_area_above_discomfort_fraction: share,
        max_peak_to_mean: uniformity,
        max_bone_pressure_pa: fold(&|d| d.bone_pressure_pa, f64::max),
        max_tissue_strain: fold(&|d| d.max_compressive_strain, f64::max),
        min_dti_margin_pa: fold(&|d| d.dti_margin_pa(scene.wear_time_s), f64::min),
        max_trim_line_pressure_pa: sol
            .cuffs
            .iter()
            .map(|c| c.trim_line_peak_pa())
            .fold(0.0, f64::max),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved() -> LimitMeasures {
        LimitMeasures::default()
    }

    #[test]
    fn no_limit_no_violation_whatever_the_measures() {
        let mut m = solved();
        m.max_bone_pressure_pa = Some(1e9);
        m.min_dti_margin_pa = Some(-1e9);
        m.max_area_above_discomfort_fraction = 1.0;
        assert_eq!(LimitConstraints::default().violation(&m), 0.0);
        assert!(!LimitConstraints::default().any());
    }

    #[test]
    fn each_limit_counts_its_normalised_excess() {
        let mut m = solved();
        m.max_bone_pressure_pa = Some(30e3);
        m.max_tissue_strain = Some(0.4);
        m.min_dti_margin_pa = Some(-2e3);
        m.max_area_above_discomfort_fraction = 0.25;
        let bone = LimitConstraints {
            max_bone_pressure_pa: Some(20e3),
            ..Default::default()
        };
        assert!((bone.violation(&m) - 0.5).abs() < 1e-12); // 30 / 20 − 1
        let strain = LimitConstraints {
            max_tissue_strain: Some(0.5),
            ..Default::default()
        };
        assert_eq!(strain.violation(&m), 0.0); // 0.4 ≤ 0.5: met
        let margin = LimitConstraints {
            min_dti_margin_pa: Some(0.0),
            ..Default::default()
        };
        assert!((margin.violation(&m) - 2.0).abs() < 1e-12); // 2 kPa short of 0, per kPa
        let margin5 = LimitConstraints {
            min_dti_margin_pa: Some(5e3),
            ..Default::default()
        };
        assert!((margin5.violation(&m) - 7.0 / 5.0).abs() < 1e-12); // 7 kPa short of 5 kPa
        let share = LimitConstraints {
            max_area_above_discomfort_fraction: Some(0.2),
            ..Default::default()
        };
        assert!((share.violation(&m) - 0.25).abs() < 1e-12); // (0.25 − 0.2) / 0.2
        m.max_area_above_discomfort_fraction = 0.2;
        assert_eq!(share.violation(&m), 0.0);
        m.max_peak_to_mean = 2.5;
        let uniform = LimitConstraints {
            max_peak_to_mean: Some(2.0),
            ..Default::default()
        };
        assert!((uniform.violation(&m) - 0.25).abs() < 1e-12); // 2.5 / 2 − 1
        m.max_peak_to_mean = 1.9;
        assert_eq!(uniform.violation(&m), 0.0);
        m.max_trim_line_pressure_pa = 3e3;
        let free = LimitConstraints {
            max_trim_line_pressure_pa: Some(0.0),
            ..Default::default()
        };
        assert!((free.violation(&m) - 3.0).abs() < 1e-12); // 3 kPa above 0, per kPa
        let trim2 = LimitConstraints {
            max_trim_line_pressure_pa: Some(2e3),
            ..Default::default()
        };
        assert!((trim2.violation(&m) - 0.5).abs() < 1e-12); // (3 − 2) / 2
        assert!(free.any() && !free.needs_deep_tissue());
    }

    #[test]
    fn a_deep_tissue_limit_without_the_measure_is_violated() {
        let m = solved(); // no cuff on the soft-tissue rung: every deep measure None
        for c in [
            LimitConstraints {
                max_bone_pressure_pa: Some(20e3),
                ..Default::default()
            },
            LimitConstraints {
                max_tissue_strain: Some(0.3),
                ..Default::default()
            },
            LimitConstraints {
                min_dti_margin_pa: Some(0.0),
                ..Default::default()
            },
        ] {
            assert!(c.needs_deep_tissue());
            assert_eq!(c.violation(&m), 1.0, "{c:?}");
        }
    }
}
