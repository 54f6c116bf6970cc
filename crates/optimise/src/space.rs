//! Design spaces: which parameters of a base scene vary, and within which bounds.
//!
//! A design space is a RON file that names a base scene (a path relative to the space file) and
//! lists the parameters to vary. Every parameter maps one optimiser coordinate `u ∈ [0, 1]` to a
//! scene value: continuous ones linearly, `v = lower + u (upper − lower)`; discrete ones (a foam
//! material from a list of `n` choices) by `index = min(⌊u n⌋, n − 1)`. The optimisers and the
//! sweeps therefore all work in the unit cube `[0, 1]^d`.
//!
//! ```ron
//! DesignSpace(
//!     base: "h3-shank.ron",
//!     fidelity: Fast,                  // optional: resolution of the search's evaluations
//!     ramp_steps: 3,                   // optional: tension ramp steps of the search's evaluations
//!     parameters: [
//!         ConformityOffset(cuff: "distal", lower_mm: 0.0, upper_mm: 20.0),
//!         WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: 200.0),
//!         Width(cuff: "distal", lower_mm: 30.0, upper_mm: 70.0),
//!         FoamThickness(cuff: "distal", layer: 0, lower_mm: 3.0, upper_mm: 12.0),
//!         FoamMaterial(cuff: "distal", layer: 0, choices: ["EVA", "Pelite", "PU_foam"]),
//!         StrapTension(cuff: "distal", lower_n: 20.0, upper_n: 60.0),
//!     ],
//!     objective: Objective(peak_weight: 1.0, cop_shift_weight: 0.5),
//!     constraints: Constraints(max_peak_pressure_kpa: 45.0),
//!     solver: Auto,                    // Auto | NelderMead | ParticleSwarm(particles: 16)
//!     seed: 1,
//!     max_evals: 200,
//! )
//! ```
//!
//! `ShellRadius` sets the shell's inner radius of curvature directly; `ConformityOffset` sets it
//! relative to the limb: `R_shell = ρ + h_foam + s + offset`, with `ρ` the limb's largest radius
//! under the cuff towards its facing direction, `h_foam` the (possibly varied) total foam
//! thickness and `s` the cuff's standoff, so offset 0 is a shell that conforms to the limb. A
//! foam thickness profile around the arc is not a parameter: the scene model has one thickness
//! per layer, not per arc position.

use crate::error::SpaceError;
use crate::objective::{Constraints, ConstraintsFile, Objective, ObjectiveFile};
use crate::solvers::SolverChoice;
use cuff_foundation::material::named_material;
use cuff_strap::scene::{parse_scene, validate, Resolution, Scene, SceneFile};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Default evaluation budget of an optimisation.
pub const DEFAULT_MAX_EVALS: usize = 200;
/// Default seed of the stochastic parts (particle swarm, Latin hypercube).
pub const DEFAULT_SEED: u64 = 1;

// ---------------------------------------------------------------------------------------------
// Raw file structs
// ---------------------------------------------------------------------------------------------

/// A design space as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "DesignSpace")]
pub struct SpaceFile {
    /// The base scene, relative to the space file's folder.
    pub base: String,
    /// Resolution of the search's evaluations (default: the base scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fidelity: Option<Resolution>,
    /// Tension ramp steps of the search's evaluations (default: the base scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_steps: Option<usize>,
    pub parameters: Vec<ParameterFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraints: Option<ConstraintsFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_evals: Option<usize>,
}

/// One varied parameter as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum ParameterFile {
    /// Inner radius of curvature of the shell.
    ShellRadius {
        cuff: String,
        lower_mm: f64,
        upper_mm: f64,
    },
    /// Shell radius relative to a conforming shell (see the module docs).
    ConformityOffset {
        cuff: String,
        lower_mm: f64,
        upper_mm: f64,
    },
    WrapAngle {
        cuff: String,
        lower_deg: f64,
        upper_deg: f64,
    },
    /// Axial width of the cuff.
    Width {
        cuff: String,
        lower_mm: f64,
        upper_mm: f64,
    },
    /// Radius of the flare rolling the cuff's axial edges away from the limb.
    EdgeFlare {
        cuff: String,
        lower_mm: f64,
        upper_mm: f64,
    },
    /// Thickness of one foam layer (0 = the layer touching the limb).
    FoamThickness {
        cuff: String,
        layer: usize,
        lower_mm: f64,
        upper_mm: f64,
    },
    /// Material of one foam layer, from a list of named materials (discrete).
    FoamMaterial {
        cuff: String,
        layer: usize,
        choices: Vec<String>,
    },
    /// Tension of every strap that closes this cuff.
    StrapTension {
        cuff: String,
        lower_n: f64,
        upper_n: f64,
    },
}

// ---------------------------------------------------------------------------------------------
// Validated space
// ---------------------------------------------------------------------------------------------

/// What a validated parameter sets.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamKind {
    ShellRadius {
        lower_mm: f64,
        upper_mm: f64,
    },
    ConformityOffset {
        lower_mm: f64,
        upper_mm: f64,
    },
    WrapAngle {
        lower_deg: f64,
        upper_deg: f64,
    },
    Width {
        lower_mm: f64,
        upper_mm: f64,
    },
    EdgeFlare {
        lower_mm: f64,
        upper_mm: f64,
    },
    FoamThickness {
        layer: usize,
        lower_mm: f64,
        upper_mm: f64,
    },
    FoamMaterial {
        layer: usize,
        choices: Vec<String>,
    },
    StrapTension {
        straps: Vec<usize>,
        lower_n: f64,
        upper_n: f64,
    },
}

/// A validated parameter: its column name (`distal.wrap_angle_deg`), the cuff it acts on and
/// what it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub cuff: usize,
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
    pub fn is_discrete(&self) -> bool {
        matches!(self.kind, ParamKind::FoamMaterial { .. })
    }

    /// `(lower, upper)` of a continuous parameter.
    fn bounds(&self) -> Option<(f64, f64)> {
        match &self.kind {
            ParamKind::ShellRadius { lower_mm, upper_mm }
            | ParamKind::ConformityOffset { lower_mm, upper_mm }
            | ParamKind::Width { lower_mm, upper_mm }
            | ParamKind::EdgeFlare { lower_mm, upper_mm }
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
    pub fn value_at(&self, u: f64) -> Value {
        let u = clamp_unit(u);
        match &self.kind {
            ParamKind::FoamMaterial { choices, .. } => {
                let n = choices.len();
                let i = ((u * n as f64).floor() as usize).min(n - 1);
                Value::Choice(i, choices[i].clone())
            }
            _ => {
                let (lo, hi) = self.bounds().unwrap_or((0.0, 0.0));
                Value::Real(lo + u * (hi - lo))
            }
        }
    }

    /// Number of grid levels along this parameter for a grid of `n` points per axis: `n` for
    /// continuous parameters, every choice for discrete ones.
    pub fn grid_levels(&self, n: usize) -> usize {
        match &self.kind {
            ParamKind::FoamMaterial { choices, .. } => choices.len(),
            _ => n,
        }
    }

    /// Unit coordinate of level `i` of `levels`: the ends and even steps for continuous
    /// parameters (the middle for a single level), the middle of each choice's cell for discrete.
    pub fn grid_coordinate(&self, i: usize, levels: usize) -> f64 {
        if self.is_discrete() {
            (i as f64 + 0.5) / levels as f64
        } else if levels <= 1 {
            0.5
        } else {
            i as f64 / (levels - 1) as f64
        }
    }
}

/// A validated design space.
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
    pub parameters: Vec<Parameter>,
    pub objective: Objective,
    pub constraints: Constraints,
    pub solver: SolverChoice,
    pub seed: u64,
    pub max_evals: usize,
    /// A hash of the space and its base scene: a checkpoint must carry the same one.
    pub fingerprint: String,
}

fn clamp_unit(u: f64) -> f64 {
    if u.is_nan() {
        0.0
    } else {
        u.clamp(0.0, 1.0)
    }
}

/// FNV-1a 64-bit hash, as 16 hex digits (stable across runs and platforms).
pub(crate) fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl DesignSpace {
    /// Read, parse and validate a design space and its base scene.
    pub fn from_path(path: &Path) -> Result<DesignSpace, SpaceError> {
        let text = std::fs::read_to_string(path).map_err(|source| SpaceError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let file = path.display().to_string();
        let raw = parse_space(&text, &file)?;
        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let base_path = dir.join(&raw.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|source| SpaceError::Io {
            path: base_path.clone(),
            source,
        })?;
        let base_file = base_path.display().to_string();
        let base = parse_scene(&base_text, &base_file).map_err(|source| SpaceError::Scene {
            space: file.clone(),
            source,
        })?;
        validate_space(&raw, &file, base, base_path)
    }

    /// Number of optimiser coordinates.
    pub fn dimension(&self) -> usize {
        self.parameters.len()
    }

    /// True when a parameter is discrete.
    pub fn has_discrete(&self) -> bool {
        self.parameters.iter().any(Parameter::is_discrete)
    }

    /// Column names of the parameters, in order.
    pub fn names(&self) -> Vec<String> {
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
    pub fn design(&self, u: &[f64]) -> SceneFile {
        let mut raw = self.base.clone();
        let values = self.values(u);
        // everything but the conformity offset first: it depends on the foam and the width
        for (p, v) in self.parameters.iter().zip(&values) {
            let cuff = &mut raw.cuffs[p.cuff];
            match (&p.kind, v) {
                (ParamKind::ShellRadius { .. }, Value::Real(x)) => cuff.shell_radius_mm = *x,
                (ParamKind::WrapAngle { .. }, Value::Real(x)) => cuff.wrap_angle_deg = *x,
                (ParamKind::Width { .. }, Value::Real(x)) => cuff.width_mm = *x,
                (ParamKind::EdgeFlare { .. }, Value::Real(x)) => cuff.edge_flare_mm = Some(*x),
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
                _ => {}
            }
        }
        for (p, v) in self.parameters.iter().zip(&values) {
            if let (ParamKind::ConformityOffset { .. }, Value::Real(x)) = (&p.kind, v) {
                let conforming = self.conforming_radius_mm(&raw, p.cuff);
                raw.cuffs[p.cuff].shell_radius_mm = conforming + x;
            }
        }
        raw
    }

    /// The design at unit point `u` as the search evaluates it: at the search fidelity and
    /// without spring curves (they are not part of any objective or constraint).
    pub fn search_design(&self, u: &[f64]) -> SceneFile {
        self.for_search(self.design(u))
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
        raw.spring_curves = None;
        raw
    }

    /// Shell radius of a shell conforming to the limb under cuff `ci` of `raw` (mm):
    /// `ρ + h_foam + s`.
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
    /// the list maps to the first choice).
    pub fn base_point(&self) -> Vec<f64> {
        let raw = &self.base;
        self.parameters
            .iter()
            .map(|p| {
                let c = &raw.cuffs[p.cuff];
                let v = match &p.kind {
                    ParamKind::ShellRadius { .. } => c.shell_radius_mm,
                    ParamKind::ConformityOffset { .. } => {
                        c.shell_radius_mm - self.conforming_radius_mm(raw, p.cuff)
                    }
                    ParamKind::WrapAngle { .. } => c.wrap_angle_deg,
                    ParamKind::Width { .. } => c.width_mm,
                    ParamKind::EdgeFlare { .. } => c.edge_flare_mm.unwrap_or(0.0),
                    ParamKind::FoamThickness { layer, .. } => c.foam[*layer].thickness_mm,
                    ParamKind::StrapTension { straps, .. } => straps
                        .first()
                        .map(|&s| raw.straps[s].tension_n)
                        .unwrap_or(0.0),
                    ParamKind::FoamMaterial { layer, choices } => {
                        let norm = |s: &str| s.to_ascii_lowercase().replace(['-', ' '], "_");
                        let i = c.foam[*layer]
                            .material
                            .as_deref()
                            .and_then(|m| choices.iter().position(|x| norm(x) == norm(m)))
                            .unwrap_or(0);
                        return (i as f64 + 0.5) / choices.len() as f64;
                    }
                };
                let (lo, hi) = p.bounds().unwrap_or((0.0, 1.0));
                clamp_unit((v - lo) / (hi - lo))
            })
            .collect()
    }
}

// ---------------------------------------------------------------------------------------------
// Parse and validate
// ---------------------------------------------------------------------------------------------

/// Parse RON text into the raw design space (implicit `Some`); `file` names it in errors.
pub fn parse_space(text: &str, file: &str) -> Result<SpaceFile, SpaceError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<SpaceFile>(text)
        .map_err(|e| {
            let (line, col) = (e.span.start.line, e.span.start.col);
            let mut message = e.code.to_string();
            if let Some(field) = field_near(text, line, col) {
                if !message.contains(&format!("`{field}`")) {
                    message = format!("{message} (in field `{field}`)");
                }
            }
            if message.contains("variant") {
                message = format!(
                    "{message}; the parameters are ShellRadius, ConformityOffset, WrapAngle, \
                     Width, EdgeFlare, FoamThickness, FoamMaterial, StrapTension"
                );
            }
            SpaceError::Parse {
                file: file.to_string(),
                line,
                col,
                message,
            }
        })
}

use cuff_strap::scene::field_near;

pub(crate) struct Check<'a> {
    pub file: &'a str,
}

impl Check<'_> {
    pub fn err(
        &self,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> SpaceError {
        SpaceError::Invalid {
            file: self.file.to_string(),
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// Finite bounds with `lower < upper`, inside `[min, max]` (`open_min`: lower must exceed
    /// `min` rather than equal it).
    #[allow(clippy::too_many_arguments)]
    fn bounds(
        &self,
        field: &str,
        unit: &str,
        lower: f64,
        upper: f64,
        min: f64,
        max: f64,
        open_min: bool,
    ) -> Result<(), SpaceError> {
        let lo_name = format!("{field}.lower_{unit}");
        let hi_name = format!("{field}.upper_{unit}");
        if !lower.is_finite() {
            return Err(self.err(lo_name, lower, "must be a finite number"));
        }
        if !upper.is_finite() {
            return Err(self.err(hi_name, upper, "must be a finite number"));
        }
        if lower > upper {
            return Err(self.err(
                lo_name,
                lower,
                format!("the lower bound exceeds the upper bound ({upper} {unit}): swap them"),
            ));
        }
        if lower == upper {
            return Err(self.err(
                hi_name,
                upper,
                format!(
                    "empty bounds: lower = upper = {upper} {unit}; give a range, or set the value \
                     in the base scene and drop the parameter"
                ),
            ));
        }
        let below = if open_min { lower <= min } else { lower < min };
        if below {
            let rel = if open_min { ">" } else { "≥" };
            return Err(self.err(lo_name, lower, format!("must be {rel} {min} {unit}")));
        }
        if upper > max {
            return Err(self.err(hi_name, upper, format!("must be ≤ {max} {unit}")));
        }
        Ok(())
    }
}

/// Validate a raw design space against its (already parsed) base scene.
pub fn validate_space(
    raw: &SpaceFile,
    file: &str,
    base: SceneFile,
    base_path: PathBuf,
) -> Result<DesignSpace, SpaceError> {
    let ck = Check { file };
    let base_file = base_path.display().to_string();
    let base_scene = validate(&base, &base_file).map_err(|source| SpaceError::Scene {
        space: file.to_string(),
        source,
    })?;
    let search_fidelity = raw.fidelity.unwrap_or(base.fidelity);
    if let Resolution::Cells { arc, axial } = search_fidelity {
        if arc == 0 || axial == 0 {
            return Err(ck.err(
                "fidelity",
                format!("Cells(arc: {arc}, axial: {axial})"),
                "cell counts must be ≥ 1",
            ));
        }
    }
    if let Some(n) = raw.ramp_steps {
        if !(1..=10_000).contains(&n) {
            return Err(ck.err("ramp_steps", n, "must lie in 1..=10000"));
        }
    }
    if raw.parameters.is_empty() {
        return Err(ck.err(
            "parameters",
            "[]",
            "empty design space: vary at least one parameter, e.g. \
             WrapAngle(cuff: \"distal\", lower_deg: 100.0, upper_deg: 200.0)",
        ));
    }
    let cuff_names: Vec<&str> = base.cuffs.iter().map(|c| c.name.as_str()).collect();
    let mut parameters: Vec<Parameter> = Vec::with_capacity(raw.parameters.len());
    for (i, p) in raw.parameters.iter().enumerate() {
        let f = format!("parameters[{i}]");
        let cuff_name = match p {
            ParameterFile::ShellRadius { cuff, .. }
            | ParameterFile::ConformityOffset { cuff, .. }
            | ParameterFile::WrapAngle { cuff, .. }
            | ParameterFile::Width { cuff, .. }
            | ParameterFile::EdgeFlare { cuff, .. }
            | ParameterFile::FoamThickness { cuff, .. }
            | ParameterFile::FoamMaterial { cuff, .. }
            | ParameterFile::StrapTension { cuff, .. } => cuff,
        };
        let ci = cuff_names
            .iter()
            .position(|n| *n == cuff_name)
            .ok_or_else(|| {
                ck.err(
                    format!("{f}.cuff"),
                    format!("{cuff_name:?}"),
                    format!(
                        "no cuff of that name in the base scene; cuffs: {}",
                        cuff_names.join(", ")
                    ),
                )
            })?;
        let n_layers = base.cuffs[ci].foam.len();
        let check_layer = |layer: usize| -> Result<(), SpaceError> {
            if layer >= n_layers {
                Err(ck.err(
                    format!("{f}.layer"),
                    layer,
                    format!(
                        "cuff {cuff_name:?} has {n_layers} foam layer(s): use 0..={}",
                        n_layers.saturating_sub(1)
                    ),
                ))
            } else {
                Ok(())
            }
        };
        let (kind, suffix) = match p {
            ParameterFile::ShellRadius {
                lower_mm, upper_mm, ..
            } => {
                ck.bounds(&f, "mm", *lower_mm, *upper_mm, 0.0, 1e4, true)?;
                (
                    ParamKind::ShellRadius {
                        lower_mm: *lower_mm,
                        upper_mm: *upper_mm,
                    },
                    "shell_radius_mm".to_string(),
                )
            }
            ParameterFile::ConformityOffset {
                lower_mm, upper_mm, ..
            } => {
                ck.bounds(&f, "mm", *lower_mm, *upper_mm, -1e4, 1e4, false)?;
                (
                    ParamKind::ConformityOffset {
                        lower_mm: *lower_mm,
                        upper_mm: *upper_mm,
                    },
                    "conformity_offset_mm".to_string(),
                )
            }
            ParameterFile::WrapAngle {
                lower_deg,
                upper_deg,
                ..
            } => {
                ck.bounds(&f, "deg", *lower_deg, *upper_deg, 0.0, 359.0, true)?;
                (
                    ParamKind::WrapAngle {
                        lower_deg: *lower_deg,
                        upper_deg: *upper_deg,
                    },
                    "wrap_angle_deg".to_string(),
                )
            }
            ParameterFile::Width {
                lower_mm, upper_mm, ..
            } => {
                ck.bounds(
                    &f,
                    "mm",
                    *lower_mm,
                    *upper_mm,
                    0.0,
                    base.limb.length_mm,
                    true,
                )?;
                (
                    ParamKind::Width {
                        lower_mm: *lower_mm,
                        upper_mm: *upper_mm,
                    },
                    "width_mm".to_string(),
                )
            }
            ParameterFile::EdgeFlare {
                lower_mm, upper_mm, ..
            } => {
                let c = &base.cuffs[ci];
                ck.bounds(&f, "mm", *lower_mm, *upper_mm, 0.0, 0.5 * c.width_mm, false)?;
                (
                    ParamKind::EdgeFlare {
                        lower_mm: *lower_mm,
                        upper_mm: *upper_mm,
                    },
                    "edge_flare_mm".to_string(),
                )
            }
            ParameterFile::FoamThickness {
                layer,
                lower_mm,
                upper_mm,
                ..
            } => {
                check_layer(*layer)?;
                ck.bounds(&f, "mm", *lower_mm, *upper_mm, 0.0, 1e3, true)?;
                (
                    ParamKind::FoamThickness {
                        layer: *layer,
                        lower_mm: *lower_mm,
                        upper_mm: *upper_mm,
                    },
                    format!("foam{layer}.thickness_mm"),
                )
            }
            ParameterFile::FoamMaterial { layer, choices, .. } => {
                check_layer(*layer)?;
                if choices.is_empty() {
                    return Err(ck.err(
                        format!("{f}.choices"),
                        "[]",
                        "empty choice list: give at least one named material, e.g. \
                         [\"EVA\", \"Pelite\", \"PU_foam\"]",
                    ));
                }
                for (j, m) in choices.iter().enumerate() {
                    named_material(m).map_err(|e| {
                        ck.err(format!("{f}.choices[{j}]"), format!("{m:?}"), e.to_string())
                    })?;
                    if choices[..j].iter().any(|o| o == m) {
                        return Err(ck.err(
                            format!("{f}.choices[{j}]"),
                            format!("{m:?}"),
                            "listed twice",
                        ));
                    }
                }
                (
                    ParamKind::FoamMaterial {
                        layer: *layer,
                        choices: choices.clone(),
                    },
                    format!("foam{layer}.material"),
                )
            }
            ParameterFile::StrapTension {
                lower_n, upper_n, ..
            } => {
                ck.bounds(&f, "n", *lower_n, *upper_n, 0.0, 1e4, false)?;
                let straps: Vec<usize> = base
                    .straps
                    .iter()
                    .enumerate()
                    .filter(|(_, s)| s.cuff == *cuff_name)
                    .map(|(k, _)| k)
                    .collect();
                if straps.is_empty() {
                    return Err(ck.err(
                        format!("{f}.cuff"),
                        format!("{cuff_name:?}"),
                        "no strap closes this cuff in the base scene",
                    ));
                }
                (
                    ParamKind::StrapTension {
                        straps,
                        lower_n: *lower_n,
                        upper_n: *upper_n,
                    },
                    "strap_tension_n".to_string(),
                )
            }
        };
        let name = format!("{}.{suffix}", csv_safe(cuff_name));
        if parameters.iter().any(|o| o.name == name) {
            return Err(ck.err(
                f.to_string(),
                &name,
                "this parameter is already varied earlier in the list",
            ));
        }
        let radius_kind = |k: &ParamKind| {
            matches!(
                k,
                ParamKind::ShellRadius { .. } | ParamKind::ConformityOffset { .. }
            )
        };
        if radius_kind(&kind)
            && parameters
                .iter()
                .any(|o| o.cuff == ci && radius_kind(&o.kind))
        {
            return Err(ck.err(
                f.to_string(),
                &name,
                "ShellRadius and ConformityOffset both set the shell radius: vary one of them",
            ));
        }
        parameters.push(Parameter {
            name,
            cuff: ci,
            kind,
        });
    }
    let objective = Objective::from_file(raw.objective.as_ref(), &ck)?;
    let constraints = Constraints::from_file(raw.constraints.as_ref(), &ck)?;
    let solver = raw.solver.unwrap_or_default();
    if let SolverChoice::ParticleSwarm { particles: Some(n) } = solver {
        if !(2..=10_000).contains(&n) {
            return Err(ck.err("solver.particles", n, "must lie in 2..=10000"));
        }
    }
    let max_evals = raw.max_evals.unwrap_or(DEFAULT_MAX_EVALS);
    if !(1..=10_000_000).contains(&max_evals) {
        return Err(ck.err("max_evals", max_evals, "must lie in 1..=10000000"));
    }
    let mut fp = serde_json::to_string(raw).unwrap_or_default();
    fp.push_str(&serde_json::to_string(&base).unwrap_or_default());
    Ok(DesignSpace {
        file: file.to_string(),
        base_path,
        base,
        base_scene,
        search_fidelity,
        search_ramp_steps: raw.ramp_steps,
        parameters,
        objective,
        constraints,
        solver,
        seed: raw.seed.unwrap_or(DEFAULT_SEED),
        max_evals,
        fingerprint: fnv1a_hex(fp.as_bytes()),
    })
}

/// A cuff name fit for a CSV header: commas, quotes and whitespace become `_`.
fn csv_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c == ',' || c == '"' || c.is_whitespace() {
                '_'
            } else {
                c
            }
        })
        .collect()
}
