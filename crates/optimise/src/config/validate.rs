//! Validation of a parsed design space against its base scene, in stages: the base scene, the
//! search settings, each parameter, the objective and the constraints (in
//! [`super::objective`]), and the solver.
//!
//! The ranges and why: see [`crate::config`].
//!
//! The bounds of a parameter are checked alone; a combination inside them can still give an
//! invalid scene, which evaluation reports as `Invalid` (see [`crate::space`]).

mod placement;
mod rectify;
mod targets;

use super::check::{Check, Range, M_PER_MM};
use super::{ParameterFile, SpaceFile, DEFAULT_MAX_EVALS, DEFAULT_SEED};
use crate::error::OptimiseError;
use crate::space::{DesignSpace, ParamKind, Parameter, SolverChoice};
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::{parse_scene, CuffFile, Resolution, SceneFile, MAX_CELLS_PER_DIRECTION};
use std::path::PathBuf;
use targets::{check_flares, straps_of, validate_choices};

/// Largest shell radius a space may ask for (mm).
pub const MAX_SHELL_RADIUS_MM: f64 = 1000.0;
/// Largest conformity offset, either sign (mm).
pub const MAX_CONFORMITY_OFFSET_MM: f64 = 1000.0;
/// Largest wrap angle (degrees): the shell needs a gap.
const MAX_WRAP_ANGLE_DEG: f64 = 359.0;
/// Largest foam layer thickness (mm).
pub const MAX_FOAM_THICKNESS_MM: f64 = 200.0;
/// Largest strap tension (N).
pub const MAX_STRAP_TENSION_N: f64 = 2000.0;
/// Largest number of tension ramp steps of the search.
pub const MAX_RAMP_STEPS: usize = 1000;
/// Largest swarm.
pub const MAX_PARTICLES: usize = 10_000;
/// Largest evaluation budget.
pub const MAX_EVALS: usize = 10_000_000;
/// Most designs a space may re-rank at the base scene's fidelity (each is a full solve there).
pub const MAX_RERANK: usize = 1000;

/// Validate a parsed design space against its base scene: `base_text` read from `base_path`
/// (see [`SpaceFile::base_path`]); `file` names the space in errors. A base scene on a scanned
/// limb needs [`validate_with_scan`].
pub fn validate(
    raw: &SpaceFile,
    file: &str,
    base_text: &str,
    base_path: PathBuf,
) -> Result<DesignSpace, OptimiseError> {
    validate_with_scan(raw, file, base_text, base_path, None)
}

/// [`validate`] with the scan the base scene's `limb: Scan(..)` names, loaded once by
/// [`cuff_strap::scene::scan::load_scan`] and shared by every design of the search.
pub fn validate_with_scan(
    raw: &SpaceFile,
    file: &str,
    base_text: &str,
    base_path: PathBuf,
    scan: Option<LoadedScan>,
) -> Result<DesignSpace, OptimiseError> {
    let base_file = base_path.display().to_string();
    let scene_error = |source: cuff_strap::SceneError| OptimiseError::Scene {
        space: file.to_string(),
        source: Box::new(source),
    };
    let base = parse_scene(base_text, &base_file).map_err(scene_error)?;
    let base_scene =
        cuff_strap::scene::validate_with(&without_gait(&base), &base_file, scan.as_ref())
            .map_err(scene_error)?;
    let ck = Check { file };
    let search_fidelity = validate_fidelity(raw.fidelity.unwrap_or(base.fidelity), &ck)?;
    if let Some(n) = raw.ramp_steps {
        ck.count("ramp_steps", n, 1..=MAX_RAMP_STEPS)?;
    }
    let parameters = validate_parameters(&raw.parameters, &base, &ck)?;
    check_flares(&parameters, &base, &base_scene, &ck)?;
    placement::check_placement(&parameters, &base, &ck)?;
    let objective = super::objective::validate_objective(raw.objective.as_ref(), &ck)?;
    let constraints =
        super::objective::validate_constraints((raw.constraints.as_ref(), "constraints"), &ck)?;
    let below_base = asks_below_base(raw.constraints.as_ref());
    super::objective::check_deep_tissue(
        &objective,
        (&constraints, below_base, "constraints"),
        &base_scene,
        &ck,
    )?;
    let solver = raw.solver.unwrap_or_default();
    if let SolverChoice::ParticleSwarm { particles: Some(n) } = solver {
        ck.count("solver.particles", n, 2..=MAX_PARTICLES)?;
    }
    let max_evals = ck.count(
        "max_evals",
        raw.max_evals.unwrap_or(DEFAULT_MAX_EVALS),
        1..=MAX_EVALS,
    )?;
    let rerank_best = match raw.rerank_best {
        Some(n) => ck.count("rerank_best", n, 1..=MAX_RERANK)?,
        None => 0,
    };
    let rerank_constraints =
        validate_rerank_constraints(raw, rerank_best, &objective, &base_scene, &ck)?;
    let mut fp = serde_json::to_string(raw).unwrap_or_default();
    fp.push_str(&serde_json::to_string(&base).unwrap_or_default());
    let mut space = DesignSpace {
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
        rerank_best,
        rerank_constraints,
        fingerprint: fnv1a_hex(fp.as_bytes()),
        scan,
    };
    if below_base {
        let field = "constraints.deep_tissue_below_base";
        let reference = base_deep_tissue(&space, &space.search_base(), field, &ck)?;
        space.constraints.limits.below_base = Some(reference);
    }
    if asks_below_base(raw.rerank_constraints.as_ref()) {
        let field = "rerank_constraints.deep_tissue_below_base";
        let reference = base_deep_tissue(&space, &space.confirm_base(), field, &ck)?;
        if let Some(c) = space.rerank_constraints.as_mut() {
            c.limits.below_base = Some(reference);
        }
    }
    Ok(space)
}

fn asks_below_base(c: Option<&super::ConstraintsFile>) -> bool {
    c.and_then(|c| c.deep_tissue_below_base).unwrap_or(false)
}

/// `rerank_constraints`, validated as `constraints` are (its deep-tissue reference is measured
/// after the space is built); refused without `rerank_best`.
fn validate_rerank_constraints(
    raw: &super::SpaceFile,
    rerank_best: usize,
    objective: &crate::objective::Objective,
    base_scene: &cuff_strap::scene::Scene,
    ck: &Check,
) -> Result<Option<crate::objective::Constraints>, OptimiseError> {
    let Some(file) = raw.rerank_constraints.as_ref() else {
        return Ok(None);
    };
    if rerank_best == 0 {
        return Err(ck.err(
            "rerank_constraints",
            true,
            "needs `rerank_best: N` (the designs they are applied to)".to_string(),
        ));
    }
    let section = "rerank_constraints";
    let c = super::objective::validate_constraints((Some(file), section), ck)?;
    let below = asks_below_base(Some(file));
    super::objective::check_deep_tissue(objective, (&c, below, section), base_scene, ck)?;
    Ok(Some(c))
}

/// The base design's per-cuff deep-tissue answers solved as `scene` (the base at the search's
/// fidelity, or at its own for the re-ranking), the reference of a `deep_tissue_below_base`
/// ([`crate::limits`]) at `field`: the base (on the soft-tissue rung, checked by
/// `check_deep_tissue`) must solve with a cuff on the rung.
fn base_deep_tissue(
    space: &DesignSpace,
    scene: &cuff_strap::scene::SceneFile,
    field: &str,
    ck: &Check,
) -> Result<crate::limits::CuffMeasures, OptimiseError> {
    let file = space.base_path.display().to_string();
    let m = crate::objective::evaluate(scene, &file, space.scan.as_ref());
    let solved = m.status == crate::objective::EvalStatus::Solved;
    let on_rung = m.per_cuff.bone_pressure_pa.iter().any(Option::is_some);
    if !(solved && on_rung) {
        return Err(ck.err(
            field,
            true,
            format!(
                "the base design must solve with a cuff on the soft-tissue rung to be the \
                 reference ({})",
                match &m.status {
                    crate::objective::EvalStatus::Solved => "no cuff is on the rung".to_string(),
                    crate::objective::EvalStatus::Invalid(e) => e.to_string(),
                    crate::objective::EvalStatus::Failed(f) => f.to_string(),
                }
            ),
        ));
    }
    Ok(m.per_cuff)
}

/// Cell counts of a `Cells` fidelity within the scene's own limit.
fn validate_fidelity(f: Resolution, ck: &Check) -> Result<Resolution, OptimiseError> {
    if let Resolution::Cells { arc, axial } = f {
        let ok = |n: usize| (1..=MAX_CELLS_PER_DIRECTION).contains(&n);
        if !(ok(arc) && ok(axial)) {
            return Err(ck.err(
                "fidelity",
                format!("Cells(arc: {arc}, axial: {axial})"),
                format!("cell counts must lie in 1..={MAX_CELLS_PER_DIRECTION}"),
            ));
        }
    }
    Ok(f)
}

/// Every parameter, with the checks between them: at least one, no column twice, at most one
/// shell-radius parameter per cuff.
fn validate_parameters(
    raw: &[ParameterFile],
    base: &SceneFile,
    ck: &Check,
) -> Result<Vec<Parameter>, OptimiseError> {
    if raw.is_empty() {
        return Err(ck.err(
            "parameters",
            "[]",
            "empty design space: vary at least one parameter, e.g. \
             WrapAngle(cuff: \"distal\", lower_deg: 100.0, upper_deg: 200.0)",
        ));
    }
    let radius_kind = |k: &ParamKind| {
        matches!(
            k,
            ParamKind::ShellRadius { .. } | ParamKind::ConformityOffset { .. }
        )
    };
    let mut parameters: Vec<Parameter> = Vec::with_capacity(raw.len());
    for (i, p) in raw.iter().enumerate() {
        let f = format!("parameters[{i}]");
        let parameter = validate_parameter(&f, p, base, ck)?;
        if parameters.iter().any(|o| o.name == parameter.name) {
            return Err(ck.err(
                f,
                &parameter.name,
                "this parameter is already varied earlier in the list",
            ));
        }
        if radius_kind(&parameter.kind)
            && parameters
                .iter()
                .any(|o| o.cuff == parameter.cuff && radius_kind(&o.kind))
        {
            return Err(ck.err(
                f,
                &parameter.name,
                "ShellRadius and ConformityOffset both set the shell radius: vary one of them",
            ));
        }
        parameters.push(parameter);
    }
    Ok(parameters)
}

/// The cuff a parameter names.
fn cuff_of(p: &ParameterFile) -> &str {
    match p {
        ParameterFile::ShellRadius { cuff, .. }
        | ParameterFile::ConformityOffset { cuff, .. }
        | ParameterFile::WrapAngle { cuff, .. }
        | ParameterFile::Width { cuff, .. }
        | ParameterFile::Axial { cuff, .. }
        | ParameterFile::EdgeFlare { cuff, .. }
        | ParameterFile::FoamThickness { cuff, .. }
        | ParameterFile::FoamMaterial { cuff, .. }
        | ParameterFile::StrapTension { cuff, .. }
        | ParameterFile::Standoff { cuff, .. }
        | ParameterFile::Reduction { cuff, .. }
        | ParameterFile::ReliefDepth { cuff, .. }
        | ParameterFile::WrapFlare { cuff, .. }
        | ParameterFile::EndFlare { cuff, .. } => cuff,
    }
}

/// One parameter (field prefix `f`): its cuff, its bounds or choices, its column name.
fn validate_parameter(
    f: &str,
    p: &ParameterFile,
    base: &SceneFile,
    ck: &Check,
) -> Result<Parameter, OptimiseError> {
    let cuff_name = cuff_of(p);
    let ci = base
        .cuffs
        .iter()
        .position(|c| c.name == cuff_name)
        .ok_or_else(|| {
            let names: Vec<&str> = base.cuffs.iter().map(|c| c.name.as_str()).collect();
            ck.err(
                format!("{f}.cuff"),
                format!("{cuff_name:?}"),
                format!(
                    "no cuff of that name in the base scene; cuffs: {}",
                    names.join(", ")
                ),
            )
        })?;
    // `ci` was found in `base.cuffs` just above
    let cuff = &base.cuffs[ci];
    let radial = matches!(
        p,
        ParameterFile::ShellRadius { .. } | ParameterFile::ConformityOffset { .. }
    );
    if radial && cuff.shape.is_some() {
        return Err(ck.err(
            format!("{f}.cuff"),
            format!("{cuff_name:?}"),
            "that cuff's shell is conforming (shape: Conforming): it has no shell radius to vary",
        ));
    }
    let (kind, suffix) = parameter_kind(f, p, cuff, base, ck)?;
    Ok(Parameter {
        name: format!("{}.{suffix}", csv_safe(cuff_name)),
        cuff: ci,
        kind,
    })
}

/// What parameter `p` (field prefix `f`) of cuff `cuff` sets, with its bounds or choices
/// checked, and the column name's suffix.
fn parameter_kind(
    f: &str,
    p: &ParameterFile,
    cuff: &CuffFile,
    base: &SceneFile,
    ck: &Check,
) -> Result<(ParamKind, String), OptimiseError> {
    let cuff_name = cuff.name.as_str();
    let check_layer = |layer: usize| -> Result<(), OptimiseError> {
        let n = cuff.foam.len();
        if layer < n {
            return Ok(());
        }
        Err(ck.err(
            format!("{f}.layer"),
            layer,
            format!(
                "cuff {cuff_name:?} has {n} foam layer(s): use 0..={}",
                n.saturating_sub(1)
            ),
        ))
    };
    Ok(match p {
        ParameterFile::ShellRadius { .. }
        | ParameterFile::ConformityOffset { .. }
        | ParameterFile::WrapAngle { .. }
        | ParameterFile::Width { .. }
        | ParameterFile::Axial { .. }
        | ParameterFile::EdgeFlare { .. } => shell_kind(f, p, cuff, base, ck)?,
        ParameterFile::FoamThickness {
            layer,
            lower_mm,
            upper_mm,
            ..
        } => {
            check_layer(*layer)?;
            let b = (*lower_mm, *upper_mm);
            ck.bounds(f, "mm", b, Range::open(0.0, MAX_FOAM_THICKNESS_MM))?;
            let (lower_mm, upper_mm) = b;
            let kind = ParamKind::FoamThickness {
                layer: *layer,
                lower_mm,
                upper_mm,
            };
            (kind, format!("foam{layer}.thickness_mm"))
        }
        ParameterFile::FoamMaterial { layer, choices, .. } => {
            check_layer(*layer)?;
            validate_choices(f, choices, ck)?;
            let kind = ParamKind::FoamMaterial {
                layer: *layer,
                choices: choices.clone(),
            };
            (kind, format!("foam{layer}.material"))
        }
        ParameterFile::StrapTension {
            lower_n, upper_n, ..
        } => {
            let b = (*lower_n, *upper_n);
            ck.bounds(f, "n", b, Range::closed(0.0, MAX_STRAP_TENSION_N))?;
            let straps = straps_of(f, cuff_name, base, ck)?;
            let (lower_n, upper_n) = b;
            let kind = ParamKind::StrapTension {
                straps,
                lower_n,
                upper_n,
            };
            (kind, "strap_tension_n".to_string())
        }
        ParameterFile::Standoff { .. }
        | ParameterFile::Reduction { .. }
        | ParameterFile::ReliefDepth { .. }
        | ParameterFile::WrapFlare { .. }
        | ParameterFile::EndFlare { .. } => rectify::rectify_kind(f, p, cuff, ck)?,
    })
}

/// [`parameter_kind`] of a parameter of the shell's own geometry: its radius, conformity, wrap,
/// width or edge flare.
fn shell_kind(
    f: &str,
    p: &ParameterFile,
    cuff: &CuffFile,
    base: &SceneFile,
    ck: &Check,
) -> Result<(ParamKind, String), OptimiseError> {
    Ok(match p {
        ParameterFile::ShellRadius {
            lower_mm, upper_mm, ..
        } => {
            let b = (*lower_mm, *upper_mm);
            ck.bounds(f, "mm", b, Range::open(0.0, MAX_SHELL_RADIUS_MM))?;
            let (lower_mm, upper_mm) = b;
            (
                ParamKind::ShellRadius { lower_mm, upper_mm },
                "shell_radius_mm".to_string(),
            )
        }
        ParameterFile::ConformityOffset {
            lower_mm, upper_mm, ..
        } => {
            let b = (*lower_mm, *upper_mm);
            let m = MAX_CONFORMITY_OFFSET_MM;
            ck.bounds(f, "mm", b, Range::closed(-m, m))?;
            let (lower_mm, upper_mm) = b;
            let kind = ParamKind::ConformityOffset { lower_mm, upper_mm };
            (kind, "conformity_offset_mm".to_string())
        }
        ParameterFile::WrapAngle {
            lower_deg,
            upper_deg,
            ..
        } => {
            let b = (*lower_deg, *upper_deg);
            ck.bounds(f, "deg", b, Range::open(0.0, MAX_WRAP_ANGLE_DEG))?;
            let (lower_deg, upper_deg) = b;
            (
                ParamKind::WrapAngle {
                    lower_deg,
                    upper_deg,
                },
                "wrap_angle_deg".to_string(),
            )
        }
        ParameterFile::Width {
            lower_mm, upper_mm, ..
        } => {
            let b = (*lower_mm, *upper_mm);
            // a scanned limb's length is only known once loaded: the scene's own check then
            // refuses a cuff wider than its crop
            let length_mm = base.limb.length_mm().unwrap_or(f64::INFINITY);
            ck.bounds(f, "mm", b, Range::open(0.0, length_mm))?;
            let (lower_mm, upper_mm) = b;
            (
                ParamKind::Width { lower_mm, upper_mm },
                "width_mm".to_string(),
            )
        }
        ParameterFile::Axial {
            lower_mm, upper_mm, ..
        } => {
            let b = (*lower_mm, *upper_mm);
            // as the width: on a scan, the scene's own check refuses a cuff off its crop
            let length_mm = base.limb.length_mm().unwrap_or(f64::INFINITY);
            ck.bounds(f, "mm", b, Range::closed(0.0, length_mm))?;
            let (lower_mm, upper_mm) = b;
            (
                ParamKind::Axial { lower_mm, upper_mm },
                "axial_mm".to_string(),
            )
        }
        ParameterFile::EdgeFlare {
            lower_mm, upper_mm, ..
        } => {
            let b = (*lower_mm, *upper_mm);
            ck.bounds(f, "mm", b, Range::closed(0.0, 0.5 * cuff.width_mm))?;
            // a non-zero flare under the printable minimum cannot be meshed as a shell: the
            // search would find a best design it cannot write (mutation campaign, issue 27)
            let min_mm = cuff_geometry::shell_mesh::MIN_FEATURE_M * 1e3;
            if *upper_mm < min_mm {
                return Err(ck.err(
                    format!("{f}.upper_mm"),
                    *upper_mm,
                    format!("a flare range must reach the printable minimum of {min_mm} mm (0 is no flare)"),
                ));
            }
            let (lower_mm, upper_mm) = b;
            (
                ParamKind::EdgeFlare { lower_mm, upper_mm },
                "edge_flare_mm".to_string(),
            )
        }
        // parameter_kind sends only the shell's parameters here
        _ => {
            return Err(ck.err(
                f.to_string(),
                "?",
                "not a parameter of the shell's geometry",
            ))
        }
    })
}

/// FNV-1a 64-bit hash, as 16 hex digits (stable across runs and platforms): what a checkpoint's
/// fingerprint is made of.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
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

/// The base scene without its gait sequence: the space needs its geometry, and the search never
/// runs a sequence (see `DesignSpace::search_design`); the cycle file is the CLI's to read.
fn without_gait(base: &cuff_strap::scene::SceneFile) -> cuff_strap::scene::SceneFile {
    let mut b = base.clone();
    b.gait = None;
    b
}
