//! The checks of a cuff contact's inputs: its foam layers, its grid and its solver settings, each
//! failure naming the field and the valid range.

use super::{CuffSolveSettings, MAX_CELLS, SOLVER_TOLERANCE_RANGE};
use crate::material::Layer;
use crate::FoundationError;

pub(super) fn invalid(field: &str, value: f64, valid: &str) -> FoundationError {
    FoundationError::InvalidField {
        field: field.into(),
        value,
        valid: valid.into(),
    }
}

pub(super) fn check_layers(layers: &[Layer]) -> Result<(), FoundationError> {
    if layers.is_empty() {
        return Err(invalid(
            "layers",
            0.0,
            "at least one foam layer (top first) on the rigid shell",
        ));
    }
    for l in layers {
        if !(l.youngs_modulus_pa.is_finite() && l.youngs_modulus_pa > 0.0) {
            return Err(invalid(
                "layer.youngs_modulus",
                l.youngs_modulus_pa,
                "positive and finite [Pa]",
            ));
        }
        if !(l.poisson.is_finite() && l.poisson > -1.0 && l.poisson < 0.5) {
            return Err(invalid("layer.poisson", l.poisson, "in (−1, 0.5)"));
        }
        if !(l.thickness_m.is_finite() && l.thickness_m > 0.0) {
            return Err(invalid(
                "layer.thickness",
                l.thickness_m,
                "positive and finite [m]",
            ));
        }
    }
    Ok(())
}

/// The grid and the solver settings a cuff contact is built for, checked
/// (module docs of [`CuffContact::with_settings`]).
pub(super) fn check_grid(
    (n_arc, n_axial): (usize, usize),
    (ds, dz): (f64, f64),
    settings: &CuffSolveSettings,
) -> Result<usize, FoundationError> {
    if n_arc == 0 || n_axial == 0 {
        return Err(invalid(
            "grid cells",
            (n_arc * n_axial) as f64,
            "at least one cell around the arc and one along the axis",
        ));
    }
    let n = n_arc.saturating_mul(n_axial);
    if n > MAX_CELLS {
        return Err(invalid(
            "grid cells",
            n as f64,
            &format!("at most {MAX_CELLS} cells per cuff; use larger cells"),
        ));
    }
    for (field, v) in [("d_arc", ds), ("d_axial", dz)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(field, v, "a positive, finite cell size [m]"));
        }
    }
    if !(settings.tolerance.is_finite() && SOLVER_TOLERANCE_RANGE.contains(&settings.tolerance)) {
        return Err(invalid("tolerance", settings.tolerance, "in [1e-14, 1e-2]"));
    }
    if settings.max_iterations == 0 {
        return Err(invalid("max_iterations", 0.0, "at least 1"));
    }
    Ok(n)
}
