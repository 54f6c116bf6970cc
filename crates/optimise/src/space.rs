//! The validated design space: which parameters of a base scene vary, within which bounds, and
//! how a design — a point of the unit cube — becomes a scene.
//!
//! Every parameter maps one optimiser coordinate `u ∈ [0, 1]` to a scene value: continuous ones
//! linearly, `v = lower + u (upper − lower)`; discrete ones (a foam material from a list of `n`
//! choices) by `index = min(⌊u n⌋, n − 1)`. The optimisers and the sweeps therefore all work in
//! the unit cube `[0, 1]^d`; a coordinate outside it (or NaN) is clamped first.
//!
//! `ShellRadius` sets the shell's inner radius of curvature directly; `ConformityOffset` sets it
//! relative to the limb: `R_shell = ρ + h_foam + s + offset`, with `ρ` the limb's largest radius
//! under the cuff towards its facing direction, `h_foam` the (possibly varied) total foam
//! thickness and `s` the cuff's standoff, so offset 0 is a shell that conforms to the limb.
//!
//! **A design is applied to the millimetre file struct** ([`DesignSpace::design`]) and the
//! result validated again as a scene ([`crate::objective::evaluate`]): the space's validation
//! ([`crate::config`]) checks every bound against a physical range, but a combination inside
//! the bounds can still make an invalid scene (foam thicker than a small shell radius, a wide
//! cuff past the limb's end), which evaluation reports as [`crate::EvalStatus::Invalid`] with
//! the scene validation's reason.
//!
//! The rectification parameters of a conforming shell (`rectify`) set its `shape`: `Standoff`
//! its standoff (an arc shell's `standoff_mm`), `Reduction` the depth of the base cuff's
//! reduction over that side and band (`band` absent and `Whole` alike) — added with the default
//! span and tapers when it has none — `ReliefDepth` the depth of its relief `at` that place (added
//! with the parameter's radius), `WrapFlare` the wrap edges' lift, `EndFlare` the axial ends'.
//!
//! This module is built by [`crate::config`] and read by the solvers and the sweeps; it knows
//! neither.

use crate::objective::{Constraints, Objective};
use cuff_strap::scene::{BandFile, ReliefAtFile, Resolution, Scene, SceneFile, SideFile};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

mod rectify;

/// Which optimiser to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
pub enum SolverChoice {
    /// Nelder–Mead when every parameter is continuous, particle swarm otherwise.
    #[default]
    Auto,
    /// Nelder–Mead (continuous spaces; a discrete parameter is searched as its unit coordinate).
    NelderMead,
    /// Particle swarm; `particles` defaults to `max(8, 2 d)`.
    ParticleSwarm {
        /// Swarm size (`2..=MAX_PARTICLES`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        particles: Option<usize>,
    },
}

/// What a validated parameter sets, and its bounds (in the unit its name carries).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamKind {
    /// Inner radius of curvature of the shell (mm).
    ShellRadius {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Shell radius relative to a conforming shell (mm, see the module docs).
    ConformityOffset {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Wrap angle of the shell (degrees).
    WrapAngle {
        /// Lower bound (degrees).
        lower_deg: f64,
        /// Upper bound (degrees).
        upper_deg: f64,
    },
    /// Axial width of the cuff (mm).
    Width {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// The cuff's mid-plane along the limb, `axial_mm` (mm).
    Axial {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Radius of the flare rolling the cuff's axial edges away from the limb (mm).
    EdgeFlare {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Thickness of foam layer `layer` (mm).
    FoamThickness {
        /// The layer (0 = the one touching the limb); `< ` the cuff's layer count.
        layer: usize,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Material of foam layer `layer`, one of `choices` (discrete).
    FoamMaterial {
        /// The layer (0 = the one touching the limb); `< ` the cuff's layer count.
        layer: usize,
        /// Named materials, at least one, each known to `named_material`.
        choices: Vec<String>,
    },
    /// Tension of every strap that closes the cuff (N).
    StrapTension {
        /// Indices of those straps in the base scene (at least one).
        straps: Vec<usize>,
        /// Lower bound (N).
        lower_n: f64,
        /// Upper bound (N).
        upper_n: f64,
    },
    /// Standoff of the foam surface from the skin (mm).
    Standoff {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Depth of a conforming shell's reduction over `side` and `band` (mm, see the module docs).
    Reduction {
        /// The side.
        side: SideFile,
        /// The band (`None`: the whole width).
        band: Option<BandFile>,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Depth of a conforming shell's relief found `at` a bone or the thinnest tissue (mm).
    ReliefDepth {
        /// Where.
        at: ReliefAtFile,
        /// Radius of the relief when the design adds it (mm).
        radius_mm: f64,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Lift of a conforming shell's wrap edges (mm).
    WrapFlare {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Lift of a conforming shell's axial ends (mm).
    EndFlare {
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
}

/// A validated parameter: its column name (`distal.wrap_angle_deg`), the cuff it acts on and
/// what it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Column name: the cuff's name, a dot, what is set with its unit.
    pub name: String,
    /// Index of the cuff in the base scene (validated `<` its cuff count).
    pub cuff: usize,
    /// What it sets, and its bounds.
    pub kind: ParamKind,
}

/// The value of one parameter at a design point.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A continuous value, in the unit the parameter's name carries.
    Real(f64),
    /// A discrete choice: the index and the material name.
    Choice(usize, String),
}

impl Parameter {
    /// True for discrete (choice) parameters.
    pub(crate) fn is_discrete(&self) -> bool {
        matches!(self.kind, ParamKind::FoamMaterial { .. })
    }

    /// `(lower, upper)` of a continuous parameter.
    pub(crate) fn bounds(&self) -> Option<(f64, f64)> {
        match &self.kind {
            ParamKind::ShellRadius { lower_mm, upper_mm }
            | ParamKind::ConformityOffset { lower_mm, upper_mm }
            | ParamKind::Width { lower_mm, upper_mm }
            | ParamKind::Axial { lower_mm, upper_mm }
            | ParamKind::EdgeFlare { lower_mm, upper_mm }
            | ParamKind::Standoff { lower_mm, upper_mm }
            | ParamKind::WrapFlare { lower_mm, upper_mm }
            | ParamKind::EndFlare { lower_mm, upper_mm }
            | ParamKind::Reduction {
                lower_mm, upper_mm, ..
            }
            | ParamKind::ReliefDepth {
                lower_mm, upper_mm, ..
            }
            | ParamKind::FoamThickness {
                lower_mm, upper_mm, ..
            } => Some((*lower_mm, *upper_mm)),
            ParamKind::WrapAngle {
                lower_deg,
                upper_deg,
            } => Some((*lower_deg, *upper_deg)),
            ParamKind::StrapTension {
                lower_n, upper_n, ..
            } => Some((*lower_n, *upper_n)),
            ParamKind::FoamMaterial { .. } => None,
        }
    }

    /// The value at unit coordinate `u` (clamped to `[0, 1]`).
    pub(crate) fn value_at(&self, u: f64) -> Value {
        let u = clamp_unit(u);
        match &self.kind {
            ParamKind::FoamMaterial { choices, .. } => {
                // `u ∈ [0, 1]` and `n ≥ 1` (config rejects an empty choice list), so the cast
                // sees a finite value in `[0, n]` and `min` keeps the index below `n`.
                let n = choices.len().max(1);
                let i = ((u * n as f64).floor() as usize).min(n - 1);
                let name = choices.get(i).cloned().unwrap_or_default();
                Value::Choice(i, name)
            }
            _ => {
                let (lo, hi) = self.bounds().unwrap_or((0.0, 0.0));
                Value::Real(lo + u * (hi - lo))
            }
        }
    }

    /// Number of grid levels along this parameter for a grid of `n` points per axis: `n` for
    /// continuous parameters, every choice for discrete ones.
    pub(crate) fn grid_levels(&self, n: usize) -> usize {
        match &self.kind {
            ParamKind::FoamMaterial { choices, .. } => choices.len(),
            _ => n,
        }
    }

    /// Unit coordinate of level `i` of `levels`: the ends and even steps for continuous
    /// parameters (the middle for a single level), the middle of each choice's cell for discrete.
    pub(crate) fn grid_coordinate(&self, i: usize, levels: usize) -> f64 {
        if self.is_discrete() {
            (i as f64 + 0.5) / levels as f64
        } else if levels <= 1 {
            0.5
        } else {
            i as f64 / (levels - 1) as f64
        }
    }
}

/// A validated design space (built by [`crate::config::validate`]).
#[derive(Debug, Clone)]
pub struct DesignSpace {
    /// The space file's name, for messages.
    pub file: String,
    /// Where the base scene was read from.
    pub base_path: PathBuf,
    /// The base scene as written (its own fidelity, spring curves and all).
    pub base: SceneFile,
    /// The base scene validated at its own fidelity.
    pub base_scene: Scene,
    /// Resolution of the search's evaluations.
    pub search_fidelity: Resolution,
    /// Tension ramp steps of the search's evaluations (`None`: the base scene's).
    pub search_ramp_steps: Option<usize>,
    /// The varied parameters, in the file's order (at least one).
    pub parameters: Vec<Parameter>,
    /// What the search minimises.
    pub objective: Objective,
    /// What a design must meet.
    pub constraints: Constraints,
    /// Which optimiser.
    pub solver: SolverChoice,
    /// Seed of the stochastic parts (particle swarm, Latin hypercube).
    pub seed: u64,
    /// Evaluation budget of an optimisation (`1..=MAX_EVALS`).
    pub max_evals: usize,
    /// Designs re-ranked at the base scene's fidelity after the search (0: none;
    /// `crate::solvers` `rerank`).
    pub rerank_best: usize,
    /// What a re-ranked design must meet at the base scene's fidelity (`None`: `constraints`).
    pub rerank_constraints: Option<Constraints>,
    /// A hash of the space and its base scene: a checkpoint must carry the same one.
    pub fingerprint: String,
    /// The scanned limb of the base scene, loaded once (`None` for an analytic limb).
    pub scan: Option<cuff_strap::scene::scan::LoadedScan>,
}

/// `u` clamped to `[0, 1]`, NaN to 0.
pub(crate) fn clamp_unit(u: f64) -> f64 {
    if u.is_nan() {
        0.0
    } else {
        u.clamp(0.0, 1.0)
    }
}

/// Material names compared loosely: case, `-` and ` ` against `_`.
fn same_material(a: &str, b: &str) -> bool {
    let norm = |s: &str| s.to_ascii_lowercase().replace(['-', ' '], "_");
    norm(a) == norm(b)
}

impl DesignSpace {
    /// Number of optimiser coordinates.
    pub fn dimension(&self) -> usize {
        self.parameters.len()
    }

    /// True when a parameter is discrete.
    pub fn has_discrete(&self) -> bool {
        self.parameters.iter().any(Parameter::is_discrete)
    }

    /// Column names of the parameters, in order.
    pub(crate) fn names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// Parameter values at a unit point.
    pub fn values(&self, u: &[f64]) -> Vec<Value> {
        self.parameters
            .iter()
            .zip(u)
            .map(|(p, &x)| p.value_at(x))
            .collect()
    }

    /// The scene of the design at unit point `u`, at the base scene's own fidelity and with its
    /// spring curves: what `best.ron` holds.
    ///
    /// Indexing: `p.cuff`, a foam `layer` and the `straps` of a parameter were checked against
    /// the base scene by [`crate::config::validate`], and `raw` is a clone of that scene.
    pub fn design(&self, u: &[f64]) -> SceneFile {
        let mut raw = self.base.clone();
        let values = self.values(u);
        // everything but the conformity offset first: it depends on the foam and the width
        for (p, v) in self.parameters.iter().zip(&values) {
            let cuff = &mut raw.cuffs[p.cuff];
            match (&p.kind, v) {
                (ParamKind::ShellRadius { .. }, Value::Real(x)) => cuff.shell_radius_mm = Some(*x),
                (ParamKind::WrapAngle { .. }, Value::Real(x)) => cuff.wrap_angle_deg = *x,
                (ParamKind::Width { .. }, Value::Real(x)) => cuff.width_mm = *x,
                (ParamKind::Axial { .. }, Value::Real(x)) => cuff.axial_mm = *x,
                (ParamKind::EdgeFlare { .. }, Value::Real(x)) => {
                    // a flare under the printable minimum is no flare (it cannot be meshed)
                    let min_mm = cuff_geometry::shell_mesh::MIN_FEATURE_M * 1e3;
                    cuff.edge_flare_mm = Some(if *x < min_mm { 0.0 } else { *x });
                }
                (ParamKind::FoamThickness { layer, .. }, Value::Real(x)) => {
                    cuff.foam[*layer].thickness_mm = *x
                }
                (ParamKind::FoamMaterial { layer, .. }, Value::Choice(_, name)) => {
                    let l = &mut cuff.foam[*layer];
                    l.material = Some(name.clone());
                    l.youngs_modulus_kpa = None;
                    l.poisson = None;
                }
                (ParamKind::StrapTension { straps, .. }, Value::Real(x)) => {
                    for &s in straps {
                        raw.straps[s].tension_n = *x;
                    }
                }
                (kind, Value::Real(x)) => rectify::set(cuff, kind, *x),
                _ => {}
            }
        }
        for (p, v) in self.parameters.iter().zip(&values) {
            if let (ParamKind::ConformityOffset { .. }, Value::Real(x)) = (&p.kind, v) {
                let conforming = self.conforming_radius_mm(&raw, p.cuff);
                raw.cuffs[p.cuff].shell_radius_mm = Some(conforming + x);
            }
        }
        raw
    }

    /// The design at unit point `u` as the search evaluates it: at the search fidelity and
    /// without spring curves, sensors or a gait sequence (they are not part of any objective or
    /// constraint; `best.ron` keeps them).
    pub fn search_design(&self, u: &[f64]) -> SceneFile {
        self.for_search(self.design(u))
    }

    /// The scene of the design at unit point `u` as the re-ranking solves it: the base scene's
    /// own fidelity and ramp, without spring curves, sensors or gait (as in the search).
    pub fn confirm_design(&self, u: &[f64]) -> SceneFile {
        without_outputs(self.design(u))
    }

    /// The base scene as the re-ranking evaluates it: its own fidelity, no spring curves,
    /// sensors or gait.
    pub fn confirm_base(&self) -> SceneFile {
        without_outputs(self.base.clone())
    }

    /// The constraints a design must meet at the base scene's fidelity, where `cuff run` reports
    /// it: the re-ranking's (`rerank_constraints`), else the search's.
    pub fn reported_constraints(&self) -> &Constraints {
        self.rerank_constraints
            .as_ref()
            .unwrap_or(&self.constraints)
    }

    /// The base scene as the search evaluates it.
    pub fn search_base(&self) -> SceneFile {
        self.for_search(self.base.clone())
    }

    fn for_search(&self, mut raw: SceneFile) -> SceneFile {
        raw.fidelity = self.search_fidelity;
        if self.search_ramp_steps.is_some() {
            raw.ramp_steps = self.search_ramp_steps;
        }
        without_outputs(raw)
    }

    /// Shell radius of a shell conforming to the limb under cuff `ci` of `raw` (mm):
    /// `ρ + h_foam + s`. `ci` is a validated cuff index (see [`DesignSpace::design`]).
    fn conforming_radius_mm(&self, raw: &SceneFile, ci: usize) -> f64 {
        let c = &raw.cuffs[ci];
        let z0 = (c.axial_mm - 0.5 * c.width_mm) * 1e-3;
        let z1 = (c.axial_mm + 0.5 * c.width_mm) * 1e-3;
        let rho_mm =
            self.base_scene
                .limb
                .max_radius_towards(z0, z1, c.facing_angle_deg.to_radians())
                * 1e3;
        let foam_mm: f64 = c.foam.iter().map(|l| l.thickness_mm).sum();
        rho_mm + foam_mm + c.standoff_mm.unwrap_or(0.0)
    }

    /// The base scene's own values as a unit point (clamped into the bounds; a material not in
    /// the list maps to the first choice). Indexing as in [`DesignSpace::design`].
    pub fn base_point(&self) -> Vec<f64> {
        let raw = &self.base;
        self.parameters
            .iter()
            .map(|p| {
                let c = &raw.cuffs[p.cuff];
                let v = match &p.kind {
                    // a conforming shell (no radius) reads as the circular one that conforms
                    ParamKind::ShellRadius { .. } => c
                        .shell_radius_mm
                        .unwrap_or_else(|| self.conforming_radius_mm(raw, p.cuff)),
                    ParamKind::ConformityOffset { .. } => c
                        .shell_radius_mm
                        .map_or(0.0, |r| r - self.conforming_radius_mm(raw, p.cuff)),
                    ParamKind::WrapAngle { .. } => c.wrap_angle_deg,
                    ParamKind::Width { .. } => c.width_mm,
                    ParamKind::Axial { .. } => c.axial_mm,
                    ParamKind::EdgeFlare { .. } => c.edge_flare_mm.unwrap_or(0.0),
                    ParamKind::FoamThickness { layer, .. } => c.foam[*layer].thickness_mm,
                    ParamKind::StrapTension { straps, .. } => straps
                        .first()
                        .map(|&s| raw.straps[s].tension_n)
                        .unwrap_or(0.0),
                    kind @ (ParamKind::Standoff { .. }
                    | ParamKind::Reduction { .. }
                    | ParamKind::ReliefDepth { .. }
                    | ParamKind::WrapFlare { .. }
                    | ParamKind::EndFlare { .. }) => rectify::get(c, kind),
                    ParamKind::FoamMaterial { layer, choices } => {
                        let i = c.foam[*layer]
                            .material
                            .as_deref()
                            .and_then(|m| choices.iter().position(|x| same_material(x, m)))
                            .unwrap_or(0);
                        return (i as f64 + 0.5) / choices.len() as f64;
                    }
                };
                // lower < upper: config rejects empty and reversed bounds
                let (lo, hi) = p.bounds().unwrap_or((0.0, 1.0));
                clamp_unit((v - lo) / (hi - lo))
            })
            .collect()
    }
}

/// A design's scene as an evaluation solves it: no spring curves, sensors or gait (the search
/// and the re-ranking score the secured state and the load cases only).
fn without_outputs(mut raw: SceneFile) -> SceneFile {
    raw.spring_curves = None;
    raw.sensors.clear();
    raw.gait = None;
    raw
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_coordinates_map_to_bounds_and_choices_clamped_and_nan_safe() {
        let choice = Parameter {
            name: "c.foam0.material".into(),
            cuff: 0,
            kind: ParamKind::FoamMaterial {
                layer: 0,
                choices: vec!["EVA".into(), "Pelite".into()],
            },
        };
        assert_eq!(choice.value_at(0.0), Value::Choice(0, "EVA".into()));
        assert_eq!(choice.value_at(0.5), Value::Choice(1, "Pelite".into()));
        assert_eq!(choice.value_at(1.0), Value::Choice(1, "Pelite".into()));
        assert_eq!(choice.value_at(f64::NAN), Value::Choice(0, "EVA".into()));
        let width = Parameter {
            name: "c.width_mm".into(),
            cuff: 0,
            kind: ParamKind::Width {
                lower_mm: 30.0,
                upper_mm: 60.0,
            },
        };
        assert_eq!(width.value_at(0.5), Value::Real(45.0));
        assert_eq!(width.value_at(7.0), Value::Real(60.0));
        assert_eq!(width.value_at(-1.0), Value::Real(30.0));
        assert!(same_material("PU-foam", "pu_foam"));
    }
}
