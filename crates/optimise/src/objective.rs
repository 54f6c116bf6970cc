//! Objectives and constraints: how good a design is, and whether it is acceptable.
//!
//! A design is evaluated by securing the limb into it and solving its load cases
//! ([`cuff_strap::solve::solve`]). From that:
//!
//! * `P = max` over cuffs of the peak cell pressure, over the secured state and every load case;
//! * `C = max` over load cases and cuffs of `|Δ CoP|`, the centre-of-pressure shift from the
//!   secured state on the unrolled cuff;
//! * the scalar objective `J = w_P · P[kPa] + w_C · C[mm]`, weights from the space file, or, in
//!   Pareto mode, the non-dominated set of `(P, C)` ([`pareto_front`]).
//!
//! Constraints `g_i ≤ L_i`: no cuff separates and none slips under any load case, the limb's
//! displacement under load, the peak pressure and the strap skin pressure below thresholds, and
//! the shell's outer face inside an envelope round the limb axis. Comparison is
//! *feasibility first* (Deb's rule): every feasible design beats every infeasible one; feasible
//! designs compare by `J`; infeasible ones by their total normalised violation
//! `V = Σ max(0, g_i / L_i − 1)` (+ 1 per separated or slipped cuff), which [`score`] encodes as
//! `INFEASIBLE_OFFSET + V`. A design whose scene is invalid or whose solve fails scores
//! `FAILED_SCORE`, worse than any infeasible design.

use crate::error::SpaceError;
use crate::space::Check;
use cuff_foundation::SolveStatus;
use cuff_strap::scene::{validate, Scene, SceneFile};
use cuff_strap::solve::solve as solve_scene;
use cuff_strap::solution::Solution;
use serde::{Deserialize, Serialize};

/// Default peak-pressure limit (kPa): 45 kPa, the male thigh pressure-pain threshold over a
/// 20 cm² contact (89.3 ± 41.8 N ≈ 44.7 kPa; Kozinc, Babič & Šarabon, "Human pressure tolerance
/// and effects of different padding materials…", Appl Ergon 2021 93:103379), the upper
/// peak-pressure alarm of `shared/reference/domain-facts.md` §3. It is a pain-onset level, not a
/// comfort level (the female mean is 17.3 kPa; 4.3 kPa / 32 mmHg is the sustained-mean capillary
/// limit): set a stricter limit for long wear.
pub const DEFAULT_MAX_PEAK_PRESSURE_KPA: f64 = 45.0;
/// Default strap skin-pressure limit (kPa): the same pain threshold (Kozinc et al. 2021, above).
pub const DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA: f64 = 45.0;
/// Default limit on the limb's displacement relative to the cuffs under a load case (mm).
/// **No source**: engineering judgement (misalignment of the order of a centimetre is where
/// Schiele & van der Helm 2009 report interaction forces growing); set it per device.
pub const DEFAULT_MAX_DISPLACEMENT_MM: f64 = 10.0;
/// Base of the score of a design that violates a constraint.
pub const INFEASIBLE_OFFSET: f64 = 1.0e6;
/// Score of a design whose scene is invalid or whose solve failed.
pub const FAILED_SCORE: f64 = 1.0e9;

/// The objective block as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Objective")]
pub struct ObjectiveFile {
    /// Weight of the worst peak pressure (per kPa), default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_weight: Option<f64>,
    /// Weight of the worst CoP shift (per mm), default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cop_shift_weight: Option<f64>,
    /// Pareto mode: this many weighted searches from pure peak to pure CoP shift, and the
    /// non-dominated set of everything evaluated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto_points: Option<usize>,
}

/// The validated objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    pub peak_weight: f64,
    pub cop_shift_weight: f64,
    /// `Some(n)`: Pareto mode with `n` weighted searches.
    pub pareto_points: Option<usize>,
}

impl Objective {
    pub(crate) fn from_file(
        f: Option<&ObjectiveFile>,
        ck: &Check,
    ) -> Result<Objective, SpaceError> {
        let peak_weight = f.and_then(|f| f.peak_weight).unwrap_or(1.0);
        let cop_shift_weight = f.and_then(|f| f.cop_shift_weight).unwrap_or(0.0);
        for (name, w) in [
            ("objective.peak_weight", peak_weight),
            ("objective.cop_shift_weight", cop_shift_weight),
        ] {
            if !(w.is_finite() && w >= 0.0) {
                return Err(ck.err(name, w, "a weight must be finite and ≥ 0"));
            }
        }
        if peak_weight == 0.0 && cop_shift_weight == 0.0 {
            return Err(ck.err(
                "objective.peak_weight",
                0,
                "both weights are 0: nothing to minimise",
            ));
        }
        let pareto_points = f.and_then(|f| f.pareto_points);
        if let Some(n) = pareto_points {
            if !(2..=100).contains(&n) {
                return Err(ck.err("objective.pareto_points", n, "must lie in 2..=100"));
            }
        }
        Ok(Objective {
            peak_weight,
            cop_shift_weight,
            pareto_points,
        })
    }

    /// Weights `(w_P, w_C)` of the searches: the file's, or in Pareto mode `n` evenly spaced
    /// from `(1, 0)` to `(0, 1)` (CoP weight per mm against peak per kPa).
    pub fn search_weights(&self) -> Vec<(f64, f64)> {
        match self.pareto_points {
            None => vec![(self.peak_weight, self.cop_shift_weight)],
            Some(n) => (0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    (1.0 - t, t)
                })
                .collect(),
        }
    }
}

/// The constraints block as written; every limit is optional.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Constraints")]
pub struct ConstraintsFile {
    /// Default [`DEFAULT_MAX_PEAK_PRESSURE_KPA`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_peak_pressure_kpa: Option<f64>,
    /// Default [`DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_strap_skin_pressure_kpa: Option<f64>,
    /// Default [`DEFAULT_MAX_DISPLACEMENT_MM`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_displacement_mm: Option<f64>,
    /// Largest distance of the shell's outer face from the limb axis (mm); default no envelope.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_outer_extent_mm: Option<f64>,
    /// Allow a cuff to separate fully under a load case (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allow_separation: Option<bool>,
    /// Allow a cuff to slip under a load case (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allow_slip: Option<bool>,
}

/// Validated constraints (display units, as in the file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraints {
    pub max_peak_pressure_kpa: f64,
    pub max_strap_skin_pressure_kpa: f64,
    pub max_displacement_mm: f64,
    pub max_outer_extent_mm: Option<f64>,
    pub allow_separation: bool,
    pub allow_slip: bool,
}

impl Constraints {
    pub(crate) fn from_file(
        f: Option<&ConstraintsFile>,
        ck: &Check,
    ) -> Result<Constraints, SpaceError> {
        let d = ConstraintsFile::default();
        let f = f.unwrap_or(&d);
        let positive = |name: &str, v: f64| -> Result<f64, SpaceError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(ck.err(
                    format!("constraints.{name}"),
                    v,
                    "a limit must be finite and > 0",
                ))
            }
        };
        Ok(Constraints {
            max_peak_pressure_kpa: positive(
                "max_peak_pressure_kpa",
                f.max_peak_pressure_kpa
                    .unwrap_or(DEFAULT_MAX_PEAK_PRESSURE_KPA),
            )?,
            max_strap_skin_pressure_kpa: positive(
                "max_strap_skin_pressure_kpa",
                f.max_strap_skin_pressure_kpa
                    .unwrap_or(DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA),
            )?,
            max_displacement_mm: positive(
                "max_displacement_mm",
                f.max_displacement_mm.unwrap_or(DEFAULT_MAX_DISPLACEMENT_MM),
            )?,
            max_outer_extent_mm: match f.max_outer_extent_mm {
                Some(v) => Some(positive("max_outer_extent_mm", v)?),
                None => None,
            },
            allow_separation: f.allow_separation.unwrap_or(false),
            allow_slip: f.allow_slip.unwrap_or(false),
        })
    }

    /// Total normalised violation `V ≥ 0` of solved metrics (0: every constraint met).
    pub fn violation(&self, m: &Metrics) -> f64 {
        let excess = |g: f64, limit: f64| (g / limit - 1.0).max(0.0);
        let mut v = excess(m.worst_peak_pressure_kpa, self.max_peak_pressure_kpa)
            + excess(
                m.max_strap_skin_pressure_kpa,
                self.max_strap_skin_pressure_kpa,
            )
            + excess(m.max_displacement_mm, self.max_displacement_mm);
        if let Some(e) = self.max_outer_extent_mm {
            v += excess(m.max_outer_extent_mm, e);
        }
        if !self.allow_separation {
            v += m.separations as f64;
        }
        if !self.allow_slip {
            v += m.slips as f64;
        }
        v
    }

    /// Every constraint met by a solved design.
    pub fn met(&self, m: &Metrics) -> bool {
        m.status == EvalStatus::Solved && self.violation(m) == 0.0
    }
}

/// Whether a design could be solved.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum EvalStatus {
    /// Secured, every load case converged.
    Solved,
    /// The scene of the design is invalid (e.g. the foam is thicker than the shell radius).
    Invalid(String),
    /// The securing-in or a load case did not converge (the solver's status).
    Failed(String),
}

impl EvalStatus {
    /// A short word for CSV columns.
    pub fn word(&self) -> &'static str {
        match self {
            EvalStatus::Solved => "solved",
            EvalStatus::Invalid(_) => "invalid",
            EvalStatus::Failed(_) => "failed",
        }
    }
}

/// What an evaluation measured (display units; zeros when not solved).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub status: EvalStatus,
    /// Worst peak cell pressure over cuffs, the secured state and every load case.
    pub worst_peak_pressure_kpa: f64,
    /// Peak pressure of the secured state alone (no load).
    pub secured_peak_pressure_kpa: f64,
    /// Worst CoP shift over load cases and cuffs.
    pub worst_cop_shift_mm: f64,
    /// Largest strap skin pressure.
    pub max_strap_skin_pressure_kpa: f64,
    /// Largest limb displacement relative to the secured state over the load cases.
    pub max_displacement_mm: f64,
    /// Largest distance of a shell's outer face from the limb axis.
    pub max_outer_extent_mm: f64,
    /// Cuffs that separated fully, counted over load cases.
    pub separations: usize,
    /// Cuffs that slipped, counted over load cases.
    pub slips: usize,
}

impl Metrics {
    fn unsolved(status: EvalStatus) -> Metrics {
        Metrics {
            status,
            worst_peak_pressure_kpa: 0.0,
            secured_peak_pressure_kpa: 0.0,
            worst_cop_shift_mm: 0.0,
            max_strap_skin_pressure_kpa: 0.0,
            max_displacement_mm: 0.0,
            max_outer_extent_mm: 0.0,
            separations: 0,
            slips: 0,
        }
    }
}

/// The score the optimisers minimise (see the module docs): `J` when feasible,
/// `INFEASIBLE_OFFSET + V` when a constraint is violated, `FAILED_SCORE` when unsolved.
pub fn score(m: &Metrics, c: &Constraints, weights: (f64, f64)) -> f64 {
    if m.status != EvalStatus::Solved {
        return FAILED_SCORE;
    }
    let v = c.violation(m);
    if v > 0.0 {
        INFEASIBLE_OFFSET + v
    } else {
        weights.0 * m.worst_peak_pressure_kpa + weights.1 * m.worst_cop_shift_mm
    }
}

/// The solver status as a word (its variant name), robust to new variants.
fn status_word(s: SolveStatus) -> String {
    format!("{s:?}")
}

/// Largest distance from the limb axis of cuff `ci`'s shell outer face (m): the maximum of
/// `|c + R_o u(θ)|` over the arc `θ ∈ [φ − W/2, φ + W/2]`, reached at an arc end or where
/// `u(θ)` points along the shell centre `c`.
pub fn outer_extent_m(scene: &Scene, ci: usize) -> f64 {
    let cuff = &scene.cuffs[ci];
    let s = &cuff.surface;
    let r_o = cuff.shell_radius_m + cuff.shell_thickness_m;
    let c = s.centre_m;
    let at =
        |theta: f64| (c + cuff_geometry::math::Vec2::new(theta.cos(), theta.sin()) * r_o).norm();
    let half = 0.5 * s.wrap_rad;
    let mut best = at(s.facing_rad - half).max(at(s.facing_rad + half));
    if c.norm() > 0.0 {
        let tc = c.y.atan2(c.x);
        let d = (tc - s.facing_rad + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        if d.abs() <= half {
            best = best.max(at(tc));
        }
    } else {
        best = best.max(r_o);
    }
    best
}

/// Metrics of a solved scene.
pub fn metrics_of(scene: &Scene, sol: &Solution) -> Metrics {
    if !sol.converged() || !sol.held {
        let why = if sol.converged() {
            "the limb is not held (no tension or no contact)".to_string()
        } else {
            status_word(sol.status)
        };
        return Metrics::unsolved(EvalStatus::Failed(why));
    }
    if sol.load_cases.len() != scene.load_cases.len() {
        return Metrics::unsolved(EvalStatus::Failed(format!(
            "{} of {} load cases could not be evaluated",
            scene.load_cases.len() - sol.load_cases.len(),
            scene.load_cases.len()
        )));
    }
    if let Some(lc) = sol
        .load_cases
        .iter()
        .find(|l| l.status != SolveStatus::Converged)
    {
        return Metrics::unsolved(EvalStatus::Failed(format!(
            "load case {:?}: {}",
            lc.name,
            status_word(lc.status)
        )));
    }
    let secured_peak = sol
        .cuffs
        .iter()
        .map(|c| c.metrics.peak_pa)
        .fold(0.0, f64::max);
    let mut peak = secured_peak;
    let mut cop: f64 = 0.0;
    let mut disp: f64 = 0.0;
    let mut separations = 0;
    let mut slips = 0;
    for lc in &sol.load_cases {
        disp = disp.max(lc.displacement_m.norm());
        for c in &lc.cuffs {
            peak = peak.max(c.result.metrics.peak_pa);
            if let Some([a, z]) = c.cop_shift_m {
                cop = cop.max(a.hypot(z));
            }
            separations += usize::from(c.separated);
            slips += usize::from(c.slipped);
        }
    }
    let strap = sol
        .straps
        .iter()
        .map(|s| s.skin_pressure_pa)
        .fold(0.0, f64::max);
    let extent = (0..scene.cuffs.len())
        .map(|ci| outer_extent_m(scene, ci))
        .fold(0.0, f64::max);
    Metrics {
        status: EvalStatus::Solved,
        worst_peak_pressure_kpa: peak * 1e-3,
        secured_peak_pressure_kpa: secured_peak * 1e-3,
        worst_cop_shift_mm: cop * 1e3,
        max_strap_skin_pressure_kpa: strap * 1e-3,
        max_displacement_mm: disp * 1e3,
        max_outer_extent_mm: extent * 1e3,
        separations,
        slips,
    }
}

/// Validate and solve a design's scene; an invalid scene is a status, not an error.
pub fn evaluate(raw: &SceneFile, file: &str) -> Metrics {
    match validate(raw, file) {
        Ok(scene) => metrics_of(&scene, &solve_scene(&scene)),
        Err(e) => Metrics::unsolved(EvalStatus::Invalid(e.to_string())),
    }
}

/// Indices of the non-dominated points of `points` (minimising both coordinates), sorted by
/// the first coordinate, then the second, then the index. Equal points are all kept.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let dominates =
        |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| !points.iter().any(|&q| dominates(q, points[i])))
        .collect();
    front.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
            .then(a.cmp(&b))
    });
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_keeps_only_non_dominated_points() {
        let p = [(1.0, 5.0), (2.0, 2.0), (3.0, 3.0), (5.0, 1.0), (2.0, 2.0)];
        assert_eq!(pareto_front(&p), vec![0, 1, 4, 3]);
    }

    #[test]
    fn feasibility_first_ordering() {
        let c = Constraints {
            max_peak_pressure_kpa: 45.0,
            max_strap_skin_pressure_kpa: 45.0,
            max_displacement_mm: 10.0,
            max_outer_extent_mm: None,
            allow_separation: false,
            allow_slip: false,
        };
        let mut m = Metrics::unsolved(EvalStatus::Solved);
        m.worst_peak_pressure_kpa = 40.0;
        let feasible = score(&m, &c, (1.0, 0.0));
        assert_eq!(feasible, 40.0);
        m.worst_peak_pressure_kpa = 90.0; // violation 1.0
        let over = score(&m, &c, (1.0, 0.0));
        assert_eq!(over, INFEASIBLE_OFFSET + 1.0);
        m.worst_peak_pressure_kpa = 40.0;
        m.separations = 1;
        assert_eq!(score(&m, &c, (1.0, 0.0)), INFEASIBLE_OFFSET + 1.0);
        let failed = Metrics::unsolved(EvalStatus::Failed("x".into()));
        assert_eq!(score(&failed, &c, (1.0, 0.0)), FAILED_SCORE);
        assert!(feasible < over && over < FAILED_SCORE);
    }
}
