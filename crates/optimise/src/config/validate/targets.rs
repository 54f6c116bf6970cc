//! What a parameter acts on, checked against the base scene: a foam material choice list, the
//! straps that close a cuff, and every edge flare's bound against the cuff's narrowest width and
//! its shell thickness.

use super::{Check, M_PER_MM};
use crate::error::OptimiseError;
use crate::space::{ParamKind, Parameter};
use cuff_foundation::material::named_material;
use cuff_strap::scene::{Scene, SceneFile};

/// Every design keeps each edge flare under half its cuff's width and under the shell
/// thickness (the scene's rule `r < min(W/2, t)`): the flare's upper bound must stay under half
/// the narrowest width the space allows that cuff and under its shell thickness.
pub(super) fn check_flares(
    parameters: &[Parameter],
    base: &SceneFile,
    base_scene: &Scene,
    ck: &Check,
) -> Result<(), OptimiseError> {
    for (i, p) in parameters.iter().enumerate() {
        let ParamKind::EdgeFlare { upper_mm, .. } = p.kind else {
            continue;
        };
        let narrowest_mm = parameters
            .iter()
            .find_map(|o| match o.kind {
                ParamKind::Width { lower_mm, .. } if o.cuff == p.cuff => Some(lower_mm),
                _ => None,
            })
            // `p.cuff` indexes both: the validated scene keeps the file's cuffs in order
            .unwrap_or(base.cuffs[p.cuff].width_mm);
        let shell_m = base_scene
            .cuffs
            .get(p.cuff)
            .map_or(f64::INFINITY, |c| c.shell_thickness_m);
        if upper_mm >= 0.5 * narrowest_mm || upper_mm * M_PER_MM >= shell_m {
            return Err(ck.err(
                format!("parameters[{i}].upper_mm"),
                upper_mm,
                format!(
                    "the flare radius must stay under half the narrowest width ({narrowest_mm} \
                     mm) and under the shell thickness ({} mm): the shell's edge rolls round it",
                    shell_m / M_PER_MM
                ),
            ));
        }
    }
    Ok(())
}

/// A foam material choice list: not empty, every name known, none twice.
pub(super) fn validate_choices(
    f: &str,
    choices: &[String],
    ck: &Check,
) -> Result<(), OptimiseError> {
    if choices.is_empty() {
        return Err(ck.err(
            format!("{f}.choices"),
            "[]",
            "empty choice list: give at least one named material, e.g. \
             [\"EVA\", \"Pelite\", \"PU_foam\"]",
        ));
    }
    for (j, m) in choices.iter().enumerate() {
        named_material(m)
            .map_err(|e| ck.err(format!("{f}.choices[{j}]"), format!("{m:?}"), e.to_string()))?;
        if choices[..j].iter().any(|o| o == m) {
            return Err(ck.err(
                format!("{f}.choices[{j}]"),
                format!("{m:?}"),
                "listed twice",
            ));
        }
    }
    Ok(())
}

/// The straps that close cuff `cuff_name` (at least one).
pub(super) fn straps_of(
    f: &str,
    cuff_name: &str,
    base: &SceneFile,
    ck: &Check,
) -> Result<Vec<usize>, OptimiseError> {
    let straps: Vec<usize> = base
        .straps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.cuff == cuff_name)
        .map(|(k, _)| k)
        .collect();
    if straps.is_empty() {
        return Err(ck.err(
            format!("{f}.cuff"),
            format!("{cuff_name:?}"),
            "no strap closes this cuff in the base scene",
        ));
    }
    Ok(straps)
}
