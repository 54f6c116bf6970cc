//! Validation of the space file's objective and constraints blocks (ranges in
//! [`crate::config`]'s table), with the optional injury and comfort objectives and limits of
//! [`crate::limits`]: each in its range, in SI, and the deep-tissue ones only over a base scene on
//! the soft-tissue rung.

use super::check::{Check, M_PER_MM, PA_PER_KPA};
use super::{ConstraintsFile, ObjectiveFile};
use crate::error::OptimiseError;
use crate::limits::LimitConstraints;
use crate::objective::{
    Constraints, Objective, DEFAULT_MAX_DISPLACEMENT_MM, DEFAULT_MAX_PEAK_PRESSURE_KPA,
    DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA,
};
use cuff_foundation::limits::DTI_SHORT_PA;
use cuff_strap::scene::Scene;

/// Largest objective weight (per kPa or per mm).
pub const MAX_WEIGHT: f64 = 100.0;
/// Largest Pareto-mode search count.
pub(crate) const MAX_PARETO_POINTS: usize = 100;
/// Largest pressure limit of a constraint (kPa).
pub const MAX_CONSTRAINT_PRESSURE_KPA: f64 = 1000.0;
/// Largest length limit of a constraint (mm).
pub const MAX_CONSTRAINT_LENGTH_MM: f64 = 1000.0;
/// Largest bone-surface pressure limit (kPa), as the other pressure limits.
const MAX_BONE_PRESSURE_KPA: f64 = MAX_CONSTRAINT_PRESSURE_KPA;

/// The objective block: weights in `[0, MAX_WEIGHT]`, not both 0; Pareto points in range.
pub(crate) fn validate_objective(
    f: Option<&ObjectiveFile>,
    ck: &Check,
) -> Result<Objective, OptimiseError> {
    let peak_weight = f.and_then(|f| f.peak_weight).unwrap_or(1.0);
    let cop_shift_weight = f.and_then(|f| f.cop_shift_weight).unwrap_or(0.0);
    for (name, w) in [
        ("objective.peak_weight", peak_weight),
        ("objective.cop_shift_weight", cop_shift_weight),
    ] {
        if !(w.is_finite() && (0.0..=MAX_WEIGHT).contains(&w)) {
            return Err(ck.err(
                name,
                w,
                format!("a weight must be finite and lie in [0, {MAX_WEIGHT}]"),
            ));
        }
    }
    let [p95_weight, bone_pressure_weight, peak_to_mean_weight, secured_peak_sum_weight] =
        validate_weights(f, ck)?;
    if peak_weight == 0.0
        && cop_shift_weight == 0.0
        && p95_weight == 0.0
        && bone_pressure_weight == 0.0
        && peak_to_mean_weight == 0.0
        && secured_peak_sum_weight == 0.0
    {
        return Err(ck.err(
            "objective.peak_weight",
            0,
            "all weights are 0: nothing to minimise",
        ));
    }
    let pareto_points = f.and_then(|f| f.pareto_points);
    if let Some(n) = pareto_points {
        ck.count("objective.pareto_points", n, 2..=MAX_PARETO_POINTS)?;
    }
    Ok(Objective {
        peak_weight,
        cop_shift_weight,
        pareto_points,
        p95_weight,
        bone_pressure_weight,
        peak_to_mean_weight,
        secured_peak_sum_weight,
    })
}

/// The constraints block: every limit finite and in `(0, max]`, defaults where absent, in SI.
pub(crate) fn validate_constraints(
    (f, section): (Option<&ConstraintsFile>, &str),
    ck: &Check,
) -> Result<Constraints, OptimiseError> {
    let d = ConstraintsFile::default();
    let f = f.unwrap_or(&d);
    let kpa = |name: &str, v: Option<f64>, default: f64| {
        let field = format!("{section}.{name}");
        ck.limit(
            &field,
            v.unwrap_or(default),
            MAX_CONSTRAINT_PRESSURE_KPA,
            "kPa",
        )
    };
    let mm = |name: &str, v: f64| {
        ck.limit(
            &format!("{section}.{name}"),
            v,
            MAX_CONSTRAINT_LENGTH_MM,
            "mm",
        )
    };
    Ok(Constraints {
        max_peak_pressure_pa: PA_PER_KPA
            * kpa(
                "max_peak_pressure_kpa",
                f.max_peak_pressure_kpa,
                DEFAULT_MAX_PEAK_PRESSURE_KPA,
            )?,
        max_strap_skin_pressure_pa: PA_PER_KPA
            * kpa(
                "max_strap_skin_pressure_kpa",
                f.max_strap_skin_pressure_kpa,
                DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA,
            )?,
        max_displacement_m: M_PER_MM
            * mm(
                "max_displacement_mm",
                f.max_displacement_mm.unwrap_or(DEFAULT_MAX_DISPLACEMENT_MM),
            )?,
        max_outer_extent_m: match f.max_outer_extent_mm {
            Some(v) => Some(M_PER_MM * mm("max_outer_extent_mm", v)?),
            None => None,
        },
        allow_separation: f.allow_separation.unwrap_or(false),
        allow_slip: f.allow_slip.unwrap_or(false),
        min_fitted_fraction: 0.0,
        limits: validate_limit_constraints(f, section, ck)?,
    })
}

/// `[w_95, w_B, w_U, w_S]`: each finite in `[0, MAX_WEIGHT]`, default 0.
pub(crate) fn validate_weights(
    f: Option<&ObjectiveFile>,
    ck: &Check,
) -> Result<[f64; 4], OptimiseError> {
    let weight = |name: &str, w: Option<f64>| {
        let w = w.unwrap_or(0.0);
        if w.is_finite() && (0.0..=MAX_WEIGHT).contains(&w) {
            Ok(w)
        } else {
            Err(ck.err(
                format!("objective.{name}"),
                w,
                format!("a weight must be finite and lie in [0, {MAX_WEIGHT}]"),
            ))
        }
    };
    Ok([
        weight("p95_weight", f.and_then(|f| f.p95_weight))?,
        weight(
            "bone_pressure_weight",
            f.and_then(|f| f.bone_pressure_weight),
        )?,
        weight("peak_to_mean_weight", f.and_then(|f| f.peak_to_mean_weight))?,
        weight(
            "secured_peak_sum_weight",
            f.and_then(|f| f.secured_peak_sum_weight),
        )?,
    ])
}

/// A finite `value` of `{section}.{name}` in `[lo, hi]` (`lo_open`: `(lo, hi]`).
fn in_range(
    (ck, section): (&Check, &str),
    name: &str,
    value: f64,
    (lo, hi, lo_open): (f64, f64, bool),
    unit: &str,
) -> Result<f64, OptimiseError> {
    let above = if lo_open { value > lo } else { value >= lo };
    if value.is_finite() && above && value <= hi {
        return Ok(value);
    }
    let open = if lo_open { '(' } else { '[' };
    Err(ck.err(
        format!("{section}.{name}"),
        value,
        format!("must be finite and lie in {open}{lo}, {hi}]{unit}"),
    ))
}

/// The limits of [`LimitConstraints`], each in its range, in SI.
pub(crate) fn validate_limit_constraints(
    f: &ConstraintsFile,
    section: &str,
    ck: &Check,
) -> Result<LimitConstraints, OptimiseError> {
    let at = (ck, section);
    let bone = match f.max_bone_pressure_kpa {
        Some(v) => Some(
            PA_PER_KPA
                * ck.limit(
                    &format!("{section}.max_bone_pressure_kpa"),
                    v,
                    MAX_BONE_PRESSURE_KPA,
                    "kPa",
                )?,
        ),
        None => None,
    };
    let strain = match f.max_tissue_strain {
        Some(v) => Some(in_range(at, "max_tissue_strain", v, (0.0, 1.0, true), "")?),
        None => None,
    };
    let dti_max_kpa = DTI_SHORT_PA / PA_PER_KPA;
    let margin = match f.min_dti_margin_kpa {
        Some(v) => Some(
            PA_PER_KPA
                * in_range(
                    at,
                    "min_dti_margin_kpa",
                    v,
                    (0.0, dti_max_kpa, false),
                    " kPa",
                )?,
        ),
        None => None,
    };
    let share = match f.max_area_above_discomfort_pct {
        Some(v) => Some(
            0.01 * in_range(
                at,
                "max_area_above_discomfort_pct",
                v,
                (0.0, 100.0, false),
                " %",
            )?,
        ),
        None => None,
    };
    let uniformity = match f.max_peak_to_mean {
        Some(v) => Some(in_range(
            at,
            "max_peak_to_mean",
            v,
            (1.0, 1000.0, false),
            "",
        )?),
        None => None,
    };
    let trim = match f.max_trim_line_pressure_kpa {
        Some(v) => Some(
            PA_PER_KPA
                * in_range(
                    at,
                    "max_trim_line_pressure_kpa",
                    v,
                    (0.0, MAX_CONSTRAINT_PRESSURE_KPA, false),
                    " kPa",
                )?,
        ),
        None => None,
    };
    Ok(LimitConstraints {
        max_bone_pressure_pa: bone,
        max_tissue_strain: strain,
        min_dti_margin_pa: margin,
        max_area_above_discomfort_fraction: share,
        max_peak_to_mean: uniformity,
        below_base: None, // measured on the base by `validate` when asked for
        max_trim_line_pressure_pa: trim,
    })
}

/// A deep-tissue objective or limit (`below_base`: `deep_tissue_below_base` asked for, in the
/// constraints block `section`) needs a base scene whose limb has bones and a `tissue` block
/// (the soft-tissue rung); the error names the first such field.
pub(crate) fn check_deep_tissue(
    objective: &Objective,
    (constraints, below_base, section): (&Constraints, bool, &str),
    base: &Scene,
    ck: &Check,
) -> Result<(), OptimiseError> {
    if base.soft_tissue.is_some() {
        return Ok(());
    }
    let l = &constraints.limits;
    let asked = [
        (
            "objective.bone_pressure_weight".to_string(),
            objective.bone_pressure_weight > 0.0,
        ),
        (
            format!("{section}.max_bone_pressure_kpa"),
            l.max_bone_pressure_pa.is_some(),
        ),
        (
            format!("{section}.max_tissue_strain"),
            l.max_tissue_strain.is_some(),
        ),
        (
            format!("{section}.min_dti_margin_kpa"),
            l.min_dti_margin_pa.is_some(),
        ),
        (format!("{section}.deep_tissue_below_base"), below_base),
    ];
    match asked.iter().find(|(_, on)| *on) {
        Some((field, _)) => Err(ck.err(
            field.as_str(),
            "set",
            "a deep-tissue measure needs a base scene on the soft-tissue rung: a limb with bones \
             and a `tissue` block (e.g. designs/h3-shank-tissue.ron)",
        )),
        None => Ok(()),
    }
}
