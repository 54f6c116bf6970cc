//! Objectives and constraints: how good a design is, and whether it is acceptable.
//!
//! A design is evaluated by securing the limb into it and solving its load cases
//! ([`cuff_strap::solve::solve`]). From that:
//!
//! * `P = max` over cuffs of the peak cell pressure, over the secured state and every load case;
//! * `C = max` over load cases and cuffs of `|Δ CoP|`, the centre-of-pressure shift from the
//!   secured state on the unrolled cuff;
//! * the scalar objective
//!   `J = w_P · P[kPa] + w_C · C[mm] + w_95 · P95[kPa] + w_B · B[kPa] + w_U · U + w_S · S[kPa]`,
//!   weights from the space file (`w_95`, `w_B`, `w_U`, `w_S` default
//!   0: the P95 and bone-surface pressures of [`crate::limits`], `U = max_cuffs p_peak / p̄_active`
//!   of the secured state, the least uniform cuff's peak over its own mean active pressure, and
//!   `S = Σ_cuffs p_peak` of the secured state, every cuff's own peak), or, in
//!   Pareto mode, the non-dominated set of `(P, C)` (`pareto_front`), `w_95`, `w_B` and `w_U`
//!   kept at the file's values. A design with `w_B > 0` and no
//!   cuff on the soft-tissue rung (no bone pressure) scores as violating one constraint.
//!
//! Constraints `g_i ≤ L_i`: no cuff separates and none slips under any load case, the limb's
//! displacement under load, the peak pressure and the strap skin pressure below thresholds, and
//! the shell's outer face inside an envelope round the limb axis, and the optional injury and
//! comfort limits of [`crate::limits`] (bone pressure, tissue strain, the deep-tissue margin,
//! the area above discomfort onset). Comparison is
//! *feasibility first* (Deb's rule): every feasible design beats every infeasible one; feasible
//! designs compare by `J`; infeasible ones by their total normalised violation
//! `V = Σ max(0, g_i / L_i − 1)` (+ 1 per separated or slipped cuff), which [`score`] encodes as
//! `INFEASIBLE_OFFSET + V`. A design whose scene is invalid or whose solve fails scores
//! `FAILED_SCORE`, worse than any infeasible design.
//!
//! **Units.** [`Metrics`] and [`Constraints`] are SI (Pa, m); the weights keep the file's units
//! (per kPa, per mm), so `score` converts `P` and `C` with [`kpa`] and [`mm`], the crate's only
//! conversions on the way out (the sweep CSV uses them too).

use crate::limits::LimitConstraints;
use cuff_foundation::stack::Stack;
use cuff_foundation::SolveStatus;
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::{validate_with, Scene, SceneFile};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve as solve_scene;
use cuff_strap::SceneError;
use serde::{Deserialize, Serialize};

/// Default peak-pressure limit (kPa): 45 kPa, the male thigh pressure-pain threshold over a
/// 20 cm² contact (89.3 ± 41.8 N ≈ 44.7 kPa; Kozinc, Babič & Šarabon, "Human pressure tolerance
/// and effects of different padding materials…", Appl Ergon 2021 93:103379), the upper
/// peak-pressure alarm of `docs/sources.md` §3. It is a pain-onset level, not a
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
pub(crate) const FAILED_SCORE: f64 = 1.0e9;

/// A pressure in kPa, for display and the objective's weights.
pub fn kpa(pa: f64) -> f64 {
    pa * 1e-3
}

/// A length in mm, for display and the objective's weights.
pub fn mm(m: f64) -> f64 {
    m * 1e3
}

/// The validated objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// `w_P`: weight of the worst peak pressure, per kPa (`0..=MAX_WEIGHT`).
    pub peak_weight: f64,
    /// `w_C`: weight of the worst CoP shift, per mm (`0..=MAX_WEIGHT`).
    pub cop_shift_weight: f64,
    /// `Some(n)`: Pareto mode with `n` weighted searches.
    pub pareto_points: Option<usize>,
    /// `w_95`: weight of the worst P95 pressure, per kPa (`0..=MAX_WEIGHT`, default 0).
    pub p95_weight: f64,
    /// `w_B`: weight of the largest bone-surface pressure, per kPa (`0..=MAX_WEIGHT`, default 0).
    pub bone_pressure_weight: f64,
    /// `w_U`: weight of the least uniform cuff's secured peak over its own mean active pressure,
    /// per unit of that ratio (`0..=MAX_WEIGHT`, default 0).
    pub peak_to_mean_weight: f64,
    /// `w_S`: weight of the sum over cuffs of each cuff's secured peak, per kPa
    /// (`0..=MAX_WEIGHT`, default 0).
    pub secured_peak_sum_weight: f64,
}

/// The weights of one search's objective `J` (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// `w_P`, per kPa.
    pub peak: f64,
    /// `w_C`, per mm.
    pub cop_shift: f64,
    /// `w_95`, per kPa.
    pub p95: f64,
    /// `w_B`, per kPa.
    pub bone_pressure: f64,
    /// `w_U`, per unit of peak ÷ mean.
    pub peak_to_mean: f64,
    /// `w_S`, per kPa.
    pub secured_peak_sum: f64,
}

impl From<(f64, f64)> for Weights {
    /// `(w_P, w_C)`, the other weights 0.
    fn from((peak, cop_shift): (f64, f64)) -> Weights {
        Weights {
            peak,
            cop_shift,
            p95: 0.0,
            bone_pressure: 0.0,
            peak_to_mean: 0.0,
            secured_peak_sum: 0.0,
        }
    }
}

impl Objective {
    /// The file's weights.
    pub fn weights(&self) -> Weights {
        Weights {
            peak: self.peak_weight,
            cop_shift: self.cop_shift_weight,
            p95: self.p95_weight,
            bone_pressure: self.bone_pressure_weight,
            peak_to_mean: self.peak_to_mean_weight,
            secured_peak_sum: self.secured_peak_sum_weight,
        }
    }

    /// Weights of the searches: the file's, or in Pareto mode `n` with `(w_P, w_C)` evenly
    /// spaced from `(1, 0)` to `(0, 1)` (CoP weight per mm against peak per kPa), `w_95` and
    /// `w_B` the file's.
    pub(crate) fn search_weights(&self) -> Vec<Weights> {
        match self.pareto_points {
            None => vec![self.weights()],
            // config keeps `n ≥ 2`, so `n − 1 ≥ 1`
            Some(n) => (0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    Weights {
                        peak: 1.0 - t,
                        cop_shift: t,
                        ..self.weights()
                    }
                })
                .collect(),
        }
    }

    /// Whether the objective reads a measure of [`crate::limits`].
    pub(crate) fn uses_limits(&self) -> bool {
        self.p95_weight > 0.0 || self.bone_pressure_weight > 0.0 || self.peak_to_mean_weight > 0.0
    }
}

/// Validated constraints (display units, as in the file).
#[derive(Debug, Clone, PartialEq)]
pub struct Constraints {
    /// Limit on the worst peak cell pressure (Pa).
    pub max_peak_pressure_pa: f64,
    /// Limit on the largest strap skin pressure (Pa).
    pub max_strap_skin_pressure_pa: f64,
    /// Limit on the limb's displacement under a load case (m).
    pub max_displacement_m: f64,
    /// Envelope: limit on the shell's outer face's distance from the limb axis (m), if any.
    pub max_outer_extent_m: Option<f64>,
    /// A cuff may separate fully under a load case.
    pub allow_separation: bool,
    /// A cuff may slip under a load case.
    pub allow_slip: bool,
    /// Least share of a population's limbs the design must fit and hold (0: no constraint; a
    /// single solved limb has share 1).
    pub min_fitted_fraction: f64,
    /// The optional injury and comfort limits ([`crate::limits`]).
    pub limits: LimitConstraints,
}

impl Constraints {
    /// Total normalised violation `V ≥ 0` of solved metrics (0: every constraint met).
    pub fn violation(&self, m: &Metrics) -> f64 {
        let excess = |g: f64, limit: f64| (g / limit - 1.0).max(0.0);
        let mut v = excess(m.worst_peak_pressure_pa, self.max_peak_pressure_pa)
            + excess(
                m.max_strap_skin_pressure_pa,
                self.max_strap_skin_pressure_pa,
            )
            + excess(m.max_displacement_m, self.max_displacement_m);
        if let Some(e) = self.max_outer_extent_m {
            v += excess(m.max_outer_extent_m, e);
        }
        if !self.allow_separation {
            v += m.separations as f64;
        }
        if !self.allow_slip {
            v += m.slips as f64;
        }
        if m.fitted_fraction < self.min_fitted_fraction {
            v += 1.0 - m.fitted_fraction / self.min_fitted_fraction;
        }
        let deeper = self
            .limits
            .below_base
            .as_ref()
            .map_or(0.0, |base| m.per_cuff.excess_over(base));
        v + self.limits.violation(&m.limit_measures()) + deeper
    }

    /// Every constraint met by a solved design.
    pub fn met(&self, m: &Metrics) -> bool {
        // exact: `V` is a sum of `max(0, ·)` terms and counts, exactly 0 when nothing is violated
        m.status == EvalStatus::Solved && self.violation(m) == 0.0
    }
}

/// Whether a design could be solved.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum EvalStatus {
    /// Secured, every load case converged.
    Solved,
    /// The scene of the design is invalid (e.g. the foam is thicker than the shell radius): the
    /// scene validation's error (`Display` gives its message).
    Invalid(SceneError),
    /// The securing-in or a load case did not converge, or the limb is not held.
    Failed(Failure),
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

/// Why a valid design could not be solved. `Display` gives the sentence the CLI reports.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Failure {
    /// Securing the limb into the cuffs ended with this solver status.
    Securing(SolveStatus),
    /// Securing converged but the limb is not held (no tension or no contact).
    NotHeld,
    /// Some load cases could not be evaluated at all.
    LoadCasesMissing {
        /// Load cases evaluated.
        evaluated: usize,
        /// Load cases in the scene.
        total: usize,
    },
    /// A load case ended with this solver status.
    LoadCase {
        /// The load case's name.
        name: String,
        /// How its solve ended.
        status: SolveStatus,
    },
}

impl Failure {
    /// The solver status behind the failure, when a solve ended early.
    pub fn status(&self) -> Option<SolveStatus> {
        match self {
            Failure::Securing(s) | Failure::LoadCase { status: s, .. } => Some(*s),
            Failure::NotHeld | Failure::LoadCasesMissing { .. } => None,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Securing(s) => write!(f, "{s:?}"),
            Failure::NotHeld => f.write_str("the limb is not held (no tension or no contact)"),
            Failure::LoadCasesMissing { evaluated, total } => write!(
                f,
                "{} of {total} load cases could not be evaluated",
                total.saturating_sub(*evaluated)
            ),
            Failure::LoadCase { name, status } => write!(f, "load case {name:?}: {status:?}"),
        }
    }
}

/// What an evaluation measured (SI; zeros when not solved).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Whether the design was solved.
    pub status: EvalStatus,
    /// Worst peak cell pressure over cuffs, the secured state and every load case.
    pub worst_peak_pressure_pa: f64,
    /// Peak pressure of the secured state alone (no load).
    pub secured_peak_pressure_pa: f64,
    /// The sum over cuffs of each cuff's secured peak (absent in older checkpoints: 0).
    #[serde(default)]
    pub secured_peak_sum_pa: f64,
    /// Worst CoP shift over load cases and cuffs.
    pub worst_cop_shift_m: f64,
    /// Largest strap skin pressure.
    pub max_strap_skin_pressure_pa: f64,
    /// Largest limb displacement relative to the secured state over the load cases.
    pub max_displacement_m: f64,
    /// Largest distance of a shell's outer face from the limb axis.
    pub max_outer_extent_m: f64,
    /// Cuffs that separated fully, counted over load cases.
    pub separations: usize,
    /// Cuffs that slipped, counted over load cases.
    pub slips: usize,
    /// Share of the limbs evaluated that the design fits and holds: 1 for one solved limb, a
    /// population's share for a robust evaluation (absent in older checkpoints: 1).
    #[serde(default = "one")]
    pub fitted_fraction: f64,
    /// Worst P95 cell pressure over cuffs, the secured state and every load case (absent in
    /// older checkpoints: 0).
    #[serde(default)]
    pub worst_p95_pressure_pa: f64,
    /// Largest share of a cuff's surface above the discomfort onset, over the secured state and
    /// every load case.
    #[serde(default)]
    pub max_area_above_discomfort_fraction: f64,
    /// Largest bone-surface pressure of the cuffs on the soft-tissue rung (secured state);
    /// `None` when no cuff is on it.
    #[serde(default)]
    pub max_bone_pressure_pa: Option<f64>,
    /// Largest compressive tissue strain, likewise.
    #[serde(default)]
    pub max_tissue_strain: Option<f64>,
    /// Smallest margin of a bone-surface pressure to the deep-tissue-injury threshold at the
    /// scene's wear time, likewise (negative when exceeded).
    #[serde(default)]
    pub min_dti_margin_pa: Option<f64>,
    /// Largest secured peak over its own mean active pressure over the cuffs (absent in older
    /// checkpoints: 0).
    #[serde(default)]
    pub max_peak_to_mean: f64,
    /// Per cuff, the secured peak, its ratio to the mean and the soft-tissue rung's answers
    /// (older checkpoints: `cuff_deep_tissue`, or absent: none).
    #[serde(default, alias = "cuff_deep_tissue")]
    pub per_cuff: crate::limits::CuffMeasures,
    /// Largest secured pressure on a cuff's trim line (absent in older checkpoints: 0).
    #[serde(default)]
    pub max_trim_line_pressure_pa: f64,
}

fn one() -> f64 {
    1.0
}

impl Metrics {
    /// The measures of [`crate::limits`] it holds.
    pub(crate) fn limit_measures(&self) -> crate::limits::LimitMeasures {
        crate::limits::LimitMeasures {
            worst_p95_pressure_pa: self.worst_p95_pressure_pa,
            max_area_above_discomfort_fraction: self.max_area_above_discomfort_fraction,
            max_peak_to_mean: self.max_peak_to_mean,
            max_bone_pressure_pa: self.max_bone_pressure_pa,
            max_tissue_strain: self.max_tissue_strain,
            min_dti_margin_pa: self.min_dti_margin_pa,
            max_trim_line_pressure_pa: self.max_trim_line_pressure_pa,
        }
    }

    /// The metrics of a design that could not be solved (zeros, nothing fitted).
    pub fn unsolved(status: EvalStatus) -> Metrics {
        Metrics {
            status,
            worst_peak_pressure_pa: 0.0,
            secured_peak_pressure_pa: 0.0,
            secured_peak_sum_pa: 0.0,
            worst_cop_shift_m: 0.0,
            max_strap_skin_pressure_pa: 0.0,
            max_displacement_m: 0.0,
            max_outer_extent_m: 0.0,
            separations: 0,
            slips: 0,
            fitted_fraction: 0.0,
            worst_p95_pressure_pa: 0.0,
            max_area_above_discomfort_fraction: 0.0,
            max_bone_pressure_pa: None,
            max_tissue_strain: None,
            min_dti_margin_pa: None,
            max_peak_to_mean: 0.0,
            per_cuff: crate::limits::CuffMeasures::default(),
            max_trim_line_pressure_pa: 0.0,
        }
    }
}

/// The score the optimisers minimise (see the module docs): `J` when feasible,
/// `INFEASIBLE_OFFSET + V` when a constraint is violated, `FAILED_SCORE` when unsolved.
pub fn score(m: &Metrics, c: &Constraints, weights: impl Into<Weights>) -> f64 {
    let w: Weights = weights.into();
    if m.status != EvalStatus::Solved {
        return FAILED_SCORE;
    }
    // a bone-pressure weight on a design without one: as one violated constraint
    let missing = w.bone_pressure > 0.0 && m.max_bone_pressure_pa.is_none();
    let v = c.violation(m) + f64::from(u8::from(missing));
    if v > 0.0 {
        INFEASIBLE_OFFSET + v
    } else {
        w.peak * kpa(m.worst_peak_pressure_pa)
            + w.cop_shift * mm(m.worst_cop_shift_m)
            + w.p95 * kpa(m.worst_p95_pressure_pa)
            + w.bone_pressure * kpa(m.max_bone_pressure_pa.unwrap_or(0.0))
            + w.peak_to_mean * m.max_peak_to_mean
            + w.secured_peak_sum * kpa(m.secured_peak_sum_pa)
    }
}

/// The lattice `(around, along)` over which a conforming shell's outer extent is sampled.
const CONFORMING_EXTENT_NODES: (usize, usize) = (128, 4);

/// Largest distance from the limb axis of cuff `ci`'s shell outer face (m): the maximum of
/// `|c + R_o u(θ)|` over the arc `θ ∈ [φ − W/2, φ + W/2]`, reached at an arc end or where
/// `u(θ)` points along the shell centre `c`.
pub(crate) fn outer_extent_m(scene: &Scene, ci: usize) -> f64 {
    // `ci < scene.cuffs.len()`: the one caller, `metrics_of`, iterates over the cuffs
    let cuff = &scene.cuffs[ci];
    let s = &cuff.surface;
    if let Some(shape) = cuff.conforming() {
        // a free-form shell: the largest of its outer face over a lattice of its surface
        let out = cuff.foam.thickness_m() + cuff.shell_thickness_m;
        return shape
            .nodes(CONFORMING_EXTENT_NODES.0, CONFORMING_EXTENT_NODES.1)
            .map_or(f64::NAN, |n| {
                n.points
                    .iter()
                    .zip(&n.normals_out)
                    .map(|(p, d)| (p + d * out).xy().norm())
                    .fold(0.0, f64::max)
            });
    }
    let r_o = cuff.shell_radius_m() + cuff.shell_thickness_m;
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
    if !sol.converged() {
        return Metrics::unsolved(EvalStatus::Failed(Failure::Securing(sol.status)));
    }
    if !sol.held {
        return Metrics::unsolved(EvalStatus::Failed(Failure::NotHeld));
    }
    if let Some(lc) = sol.unsolved_load_cases.first() {
        return Metrics::unsolved(EvalStatus::Failed(Failure::LoadCase {
            name: lc.name.clone(),
            status: lc.status,
        }));
    }
    if sol.load_cases.len() != scene.load_cases.len() {
        return Metrics::unsolved(EvalStatus::Failed(Failure::LoadCasesMissing {
            evaluated: sol.load_cases.len(),
            total: scene.load_cases.len(),
        }));
    }
    if let Some(lc) = sol
        .load_cases
        .iter()
        .find(|l| l.status != SolveStatus::Converged)
    {
        return Metrics::unsolved(EvalStatus::Failed(Failure::LoadCase {
            name: lc.name.clone(),
            status: lc.status,
        }));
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
    let limits = crate::limits::measure(scene, sol);
    Metrics {
        status: EvalStatus::Solved,
        worst_peak_pressure_pa: peak,
        secured_peak_pressure_pa: secured_peak,
        secured_peak_sum_pa: sol.cuffs.iter().map(|c| c.metrics.peak_pa).sum(),
        worst_cop_shift_m: cop,
        max_strap_skin_pressure_pa: strap,
        max_displacement_m: disp,
        max_outer_extent_m: extent,
        separations,
        slips,
        fitted_fraction: 1.0,
        worst_p95_pressure_pa: limits.worst_p95_pressure_pa,
        max_area_above_discomfort_fraction: limits.max_area_above_discomfort_fraction,
        max_bone_pressure_pa: limits.max_bone_pressure_pa,
        max_tissue_strain: limits.max_tissue_strain,
        min_dti_margin_pa: limits.min_dti_margin_pa,
        max_peak_to_mean: limits.max_peak_to_mean,
        per_cuff: crate::limits::CuffMeasures::of(sol),
        max_trim_line_pressure_pa: limits.max_trim_line_pressure_pa,
    }
}

/// Validate and solve a design's scene (on `scan`, the base scene's loaded scan, if its limb is
/// one); an invalid scene, or one whose conforming shells the STL mesher refuses, is a status,
/// not an error. A gait sequence is left out: no objective
/// or constraint reads it (and its cycle file is the caller's to read).
pub fn evaluate(raw: &SceneFile, file: &str, scan: Option<&LoadedScan>) -> Metrics {
    let mut raw = raw.clone();
    raw.gait = None;
    // a design the STL mesher cannot make is no design: the search must only keep shells it
    // can write (the scene's fold check is coarser than the mesher's; `cuff_strap::printable`)
    let scene = validate_with(&raw, file, scan)
        .and_then(|scene| cuff_strap::printable::check_printable(&scene, file).map(|()| scene));
    match scene {
        Ok(scene) => metrics_of(&scene, &solve_scene(&scene)),
        Err(e) => Metrics::unsolved(EvalStatus::Invalid(e)),
    }
}

/// Indices of the non-dominated points of `points` (minimising both coordinates), sorted by
/// the first coordinate, then the second, then the index. Equal points are all kept.
pub(crate) fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let dominates =
        |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
    // every index below is drawn from `0..points.len()`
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
            max_peak_pressure_pa: 45.0e3,
            max_strap_skin_pressure_pa: 45.0e3,
            max_displacement_m: 10.0e-3,
            max_outer_extent_m: None,
            allow_separation: false,
            allow_slip: false,
            min_fitted_fraction: 0.0,
            limits: LimitConstraints::default(),
        };
        let mut m = Metrics::unsolved(EvalStatus::Solved);
        m.worst_peak_pressure_pa = 40.0e3;
        let feasible = score(&m, &c, (1.0, 0.0));
        assert_eq!(feasible, 40.0);
        m.worst_peak_pressure_pa = 90.0e3; // violation 1.0
        let over = score(&m, &c, (1.0, 0.0));
        assert_eq!(over, INFEASIBLE_OFFSET + 1.0);
        m.worst_peak_pressure_pa = 40.0e3;
        m.separations = 1;
        assert_eq!(score(&m, &c, (1.0, 0.0)), INFEASIBLE_OFFSET + 1.0);
        let failed = Metrics::unsolved(EvalStatus::Failed(Failure::NotHeld));
        assert_eq!(score(&failed, &c, (1.0, 0.0)), FAILED_SCORE);
        assert!(feasible < over && over < FAILED_SCORE);
    }

    #[test]
    fn failure_messages_read_as_the_strings_they_replace() {
        let cases = [
            (
                Failure::Securing(SolveStatus::MaxIterations),
                "MaxIterations",
            ),
            (
                Failure::NotHeld,
                "the limb is not held (no tension or no contact)",
            ),
            (
                Failure::LoadCasesMissing {
                    evaluated: 1,
                    total: 3,
                },
                "2 of 3 load cases could not be evaluated",
            ),
            (
                Failure::LoadCase {
                    name: "sit".into(),
                    status: SolveStatus::NoContact,
                },
                "load case \"sit\": NoContact",
            ),
        ];
        for (f, text) in cases {
            assert_eq!(f.to_string(), text);
        }
        assert_eq!(Failure::NotHeld.status(), None);
        assert_eq!(
            Failure::Securing(SolveStatus::DoesNotFit).status(),
            Some(SolveStatus::DoesNotFit)
        );
    }

    #[test]
    fn every_failure_status_round_trips_through_a_checkpoint() {
        for status in [
            SolveStatus::Converged,
            SolveStatus::MaxIterations,
            SolveStatus::StrapUnroutable,
            SolveStatus::NoContact,
            SolveStatus::DoesNotFit,
            SolveStatus::ContactFailed,
        ] {
            let m = Metrics::unsolved(EvalStatus::Failed(Failure::LoadCase {
                name: "x".into(),
                status,
            }));
            let json = serde_json::to_string(&m).expect("serialises");
            let back: Metrics = serde_json::from_str(&json).expect("parses");
            assert_eq!(back, m, "{json}");
        }
        let bad = r#"{"Securing":"Sideways"}"#;
        assert!(serde_json::from_str::<Failure>(bad).is_err());
    }

    #[test]
    fn an_invalid_design_keeps_its_scene_error_through_a_checkpoint() {
        let e = SceneError::Invalid {
            file: "d.ron".into(),
            field: "cuffs[0].foam[0].thickness_mm".into(),
            value: "80".into(),
            expected: "thinner than the shell radius".into(),
        };
        let m = Metrics::unsolved(EvalStatus::Invalid(e.clone()));
        assert_eq!(m.status.word(), "invalid");
        let json = serde_json::to_string(&m).expect("serialises");
        assert!(json.contains("cuffs[0].foam[0].thickness_mm"), "{json}");
        let back: Metrics = serde_json::from_str(&json).expect("parses");
        assert_eq!(back.status, EvalStatus::Invalid(e));
    }
}
